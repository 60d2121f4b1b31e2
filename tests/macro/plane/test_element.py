"""The Q4 element (macro.plane.element) inside the force pass (macro.plane.kernels).

Claims: the centre gradient reproduces any linear field exactly and the hourglass vector
is orthogonal to it; a linear displacement field on a distorted patch gives one stress
in every element and zero force at the interior nodes (patch test, plane strain and
axisymmetric, with hourglass control on); the nodal forces are the derivative of the
stored energy V0 W(F) + k_h |q|^2 / 2 (finite differences); a rigid rotation of a
stressed plastic element rotates its stress (objectivity of the 2D finite-strain J2);
the stable-step bound holds against the element's exact highest frequency.
"""

import math

import numpy as np
import pytest

from macro.material.build import material_point
from macro.material.library import ElasticMaterial, get_material
from macro.plane import kernels
from macro.plane.bodies import Body
from macro.plane.element import element_geometry
from macro.plane.mesh import QuadMesh
from macro.plane.solver import PlaneSimulation

ELASTIC = material_point(ElasticMaterial(name="e", rho=2000.0, E=50e9, nu=0.3))


def _patch(shift=(0.0, 0.0)):
    """A 2 x 2 patch of unit square size with the centre node moved off (0.5, 0.5)."""
    X = np.array([[0, 0], [0.5, 0], [1, 0], [0, 0.5], [0.62, 0.41], [1, 0.5], [0, 1],
                  [0.5, 1], [1, 1]], dtype=float) * 0.01 + np.asarray(shift)
    X[1, 1] += 0.0007  # distort boundary nodes too
    X[5, 0] -= 0.0009
    conn = np.array([[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]])
    return QuadMesh(X=X, conn=conn)


def _sim(mesh, point=ELASTIC, geometry="plane_strain", **kw):
    body = Body("b", mesh, point, **kw)
    return PlaneSimulation([body], geometry=geometry)


def test_centre_gradient_is_exact_for_linear_fields_and_gamma_is_orthogonal():
    mesh = _patch()
    b0, V0, gam, Rc, G0, mratio = element_geometry(mesh.X, mesh.conn, False)
    A = np.array([[1.1, 0.3], [-0.2, 0.9]])
    x = mesh.X @ A.T + np.array([0.4, -0.1])
    for e in range(mesh.elements):
        P = x[mesh.conn[e]]
        F = np.array([[P[:, 0] @ b0[e, :4], P[:, 0] @ b0[e, 4:]],
                      [P[:, 1] @ b0[e, :4], P[:, 1] @ b0[e, 4:]]])
        assert np.allclose(F, A, rtol=0, atol=1e-13)
        assert abs(gam[e].sum()) < 1e-14
        assert np.allclose(gam[e] @ mesh.X[mesh.conn[e]], 0.0, atol=1e-17)
    assert np.all(mratio >= 1.0)


def test_patch_test_linear_field_gives_uniform_stress_and_no_interior_force():
    mesh = _patch()
    sim = _sim(mesh, hourglass=0.1)
    A = np.array([[0.995, 0.004], [0.003, 1.002]])
    sim.nodes.x[:] = mesh.X @ A.T
    status = np.zeros(4, dtype=np.int64)
    kernels.force_pass(0.0, *sim._containers(), status)
    assert status[0] == 0
    sig = sim.elements.sig
    assert np.allclose(sig, sig[0], rtol=1e-12, atol=1e-12 * np.abs(sig).max())
    f = sim.nodes.f
    assert np.abs(sim.elements.hg[:, :2]).max() <= 1e-12 * np.abs(f).max()  # q = 0
    assert np.abs(f[4]).max() <= 1e-12 * np.abs(f).max()  # the interior node


@pytest.mark.parametrize("r0", [0.002, 0.05])
def test_axisymmetric_patch_uniform_strain_gives_uniform_stress_and_equilibrium(r0):
    """u_r = a r, u_z = b z: uniform strains (a, b, a), so one stress everywhere with
    s_rr = s_tt, which satisfies d s_rr/dr + (s_rr - s_tt)/r = 0: the interior node
    carries no force up to the one-point quadrature of the hoop term, O((h / r)^2)."""
    mesh = _patch((r0, 0.0))
    sim = _sim(mesh, geometry="axisymmetric", hourglass=0.1)
    sim.nodes.x[:] = mesh.X * np.array([1.003, 0.996])
    status = np.zeros(4, dtype=np.int64)
    kernels.force_pass(0.0, *sim._containers(), status)
    sig = sim.elements.sig
    assert np.allclose(sig, sig[0], rtol=1e-12, atol=1e-12 * np.abs(sig).max())
    assert sig[0, 0] == pytest.approx(sig[0, 2], rel=1e-12)
    f = sim.nodes.f
    ratio = np.abs(f[4]).max() / np.abs(f).max()
    h_over_r = 0.005 / (r0 + 0.005)
    assert ratio <= 0.5 * h_over_r ** 2


def _energy(sim, x, point):
    """V0 W(F) + k_h |q|^2/2 of every element by NumPy (Hencky W from the eigenvalues of
    C, k_h frozen at the value of the force pass)."""
    lam, mu = point.params[0], point.params[1]
    m = sim.mesh
    total = 0.0
    for e in range(m.conn.shape[0]):
        P = x[m.conn[e]]
        F = np.eye(3)
        F[0, 0] = P[:, 0] @ m.b0[e, :4]
        F[0, 1] = P[:, 0] @ m.b0[e, 4:]
        F[1, 0] = P[:, 1] @ m.b0[e, :4]
        F[1, 1] = P[:, 1] @ m.b0[e, 4:]
        if m.axisym:
            F[2, 2] = P[:, 0].mean() / m.Rc[e]
        w = np.linalg.eigvalsh(F.T @ F)
        eps = 0.5 * np.log(w)
        W = 0.5 * lam * eps.sum() ** 2 + mu * eps @ eps
        q = m.gam[e] @ P
        kh = sim.elements.hg[e, 0] / sim.elements.hg[e, 2] if sim.elements.hg[e, 2] else 0.0
        total += m.V0[e] * W + 0.5 * kh * q @ q
    return total


@pytest.mark.parametrize("geometry", ["plane_strain", "axisymmetric"])
def test_nodal_forces_are_minus_the_energy_gradient(geometry):
    rng = np.random.default_rng(3)
    mesh = _patch((0.003, 0.0))
    sim = _sim(mesh, geometry=geometry, hourglass=0.1)
    x = mesh.X + 4e-4 * rng.standard_normal(mesh.X.shape)  # includes hourglass modes
    sim.nodes.x[:] = x
    status = np.zeros(4, dtype=np.int64)
    kernels.force_pass(0.0, *sim._containers(), status)
    f = sim.nodes.f.copy()
    # freeze k_h (it depends on c and rho of the state) for the finite difference
    h = 1e-9
    for node in (0, 4, 8):
        for k in range(2):
            xp, xm = x.copy(), x.copy()
            xp[node, k] += h
            xm[node, k] -= h
            dW = (_energy(sim, xp, ELASTIC) - _energy(sim, xm, ELASTIC)) / (2 * h)
            assert -dW == pytest.approx(f[node, k], rel=2e-6, abs=1e-6 * np.abs(f).max())


def test_rigid_rotation_of_a_plastic_element_rotates_its_stress():
    """One copper element compressed and sheared into the plastic range, then rotated
    rigidly by 90 degrees in 50 steps: sigma -> Q sigma Q^T and eps_p unchanged (the
    artificial viscosity off: a finite rotation increment has a symmetric part of
    order dtheta^2 / dt, which the rate form of Eq. 42 sees as a strain rate)."""
    X = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float) * 1e-3
    mesh = QuadMesh(X=X, conn=np.array([[0, 1, 2, 3]]))
    pt = material_point(get_material("copper_kamoulakos"))
    sims = [_sim(mesh, point=pt, viscosity=0.0, bulk_viscosity=(0.0, 0.0)) for _ in range(2)]
    dt = 1e-8
    A = np.array([[1.0, 0.08], [0.0, 0.93]])
    status = np.zeros(4, dtype=np.int64)
    n1, n2 = 40, 50
    for sim, rotate in zip(sims, (False, True), strict=True):
        for k in range(1, n1 + n2 + 1):
            s = min(k, n1) / n1
            Ak = np.eye(2) + s * (A - np.eye(2))
            th = 0.5 * math.pi * max(k - n1, 0) / n2 if rotate else 0.0
            Q = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
            sim.nodes.x[:] = X @ (Q @ Ak).T
            kernels.force_pass(dt, *sim._containers(), status)
            assert status[0] == 0
    ref, rot = (s.elements.sig[0] for s in sims)
    assert sims[0].elements.state[0, 5] > 0.02  # plastic
    S = np.array([[ref[0], ref[3]], [ref[3], ref[1]]])
    R = np.array([[rot[0], rot[3]], [rot[3], rot[1]]])
    Q = np.array([[0.0, -1.0], [1.0, 0.0]])
    assert np.allclose(R, Q @ S @ Q.T, rtol=0, atol=1e-9 * np.abs(S).max())
    assert rot[2] == pytest.approx(ref[2], rel=1e-9)
    assert sims[1].elements.state[0, 5] == pytest.approx(sims[0].elements.state[0, 5],
                                                         rel=1e-12)


@pytest.mark.parametrize("shape", ["square", "flat", "skew"])
@pytest.mark.parametrize("geometry", ["plane_strain", "axisymmetric"])
def test_stable_step_bound_is_above_the_exact_highest_frequency(shape, geometry):
    """omega_bound^2 = 4 c^2 (b.b + 1/(4 r^2)) mratio >= the largest eigenvalue of
    M^-1 K of one free elastic element (K by central differences of the forces)."""
    X = {"square": [[0, 0], [1, 0], [1, 1], [0, 1]],
         "flat": [[0, 0], [1, 0], [1, 0.2], [0, 0.2]],
         "skew": [[0, 0], [1, 0.1], [1.4, 1.0], [0.2, 0.8]]}[shape]
    X = np.array(X, dtype=float) * 1e-3 + (np.array([0.5e-3, 0]) if geometry ==
                                            "axisymmetric" else 0.0)
    mesh = QuadMesh(X=X, conn=np.array([[0, 1, 2, 3]]))
    sim = _sim(mesh, geometry=geometry, hourglass=0.05)
    status = np.zeros(4, dtype=np.int64)
    kernels.force_pass(0.0, *sim._containers(), status)
    w2_bound = sim.nodes.omega2.max()
    h = 1e-10
    K = np.zeros((8, 8))
    for j in range(8):
        cols = []
        for sgn in (1, -1):
            sim.nodes.x[:] = X
            sim.nodes.x.reshape(-1)[j] += sgn * h
            kernels.force_pass(0.0, *sim._containers(), status)
            cols.append(sim.nodes.f.reshape(-1).copy())
        K[:, j] = -(cols[0] - cols[1]) / (2 * h)
    m = np.repeat(sim.nodes.mass, 2)
    w2 = np.max(np.abs(np.linalg.eigvals(K / m[:, None])))
    assert w2 <= w2_bound * (1 + 1e-6)
    assert w2 >= 0.25 * w2_bound  # and not absurdly conservative
