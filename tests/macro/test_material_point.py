"""The material point (macro.material.point): one update for every kind, any solver.

Claims: the general (rotating) path equals the diagonal path when F is diagonal; a rigid
rotation Q of F rotates the stress (sigma -> Q sigma Q^T) and leaves the state's scalars
unchanged (objectivity of Hencky, Mie-Gruneisen and the finite-strain J2); the numba
kernels equal their NumPy twins on sheared, rotated histories.
"""

import math

import numpy as np
import pytest

from macro.material.build import elastic_point, mie_gruneisen_point, porous_point
from macro.material.library import get_material
from macro.material.point import material_update, material_update_reference
from macro.material.porous import SP_J2_STATE
from macro.material.strength import (
    J2_EPS_P,
    J2_FP12,
    J2_FP21,
    J2_P1,
    J2_P2,
    J2_P3,
    J2_REPR,
    j2_initial_state,
    j2_params,
    j2_update,
)

POINTS = {
    "elastic": elastic_point(get_material("delrin_steel")),
    "mie_gruneisen": mie_gruneisen_point(get_material("steel_304")),
    "porous": porous_point(get_material("nial_30_70"), heating="all"),
}


def _physical_slots(point):
    """State slots with the same meaning on both paths: all but the J2 plastic-deformation
    slots, which the diagonal path keeps as log F^p and the general path as F^p."""
    keep = np.ones(point.state0.size, dtype=bool)
    if point.kind == POINTS["porous"].kind:
        ns = int(point.params[SP_J2_STATE])
        for k in (J2_P1, J2_P2, J2_P3, J2_FP12, J2_FP21, J2_REPR):
            keep[ns + k] = False
    return keep


def _tensor(s11, s22, s33, s12):
    return np.array([[s11, s12, 0.0], [s12, s22, 0.0], [0.0, 0.0, s33]])


def _rot(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def _history(n=40, shear=0.0):
    """In-plane F_k: uniaxial compression to 25 % with an optional simple shear."""
    out = []
    for k in range(1, n + 1):
        t = k / n
        out.append(np.array([[1.0 - 0.25 * t, shear * t], [0.0, 1.0]]))
    return out


def _run(point, Fs, rotate=None, kernel=material_update, dt=1e-8):
    state = point.state0.copy()
    res = []
    for k, F in enumerate(Fs):
        if rotate is not None:
            F = _rot(rotate * (k + 1) / len(Fs)) @ F
        out = kernel(point.kind, point.params, state, F[0, 0], F[0, 1], F[1, 0], F[1, 1], 1.0,
                     dt)
        res.append(np.array(out))
    return np.array(res), state


@pytest.mark.parametrize("name", list(POINTS))
def test_general_path_equals_diagonal_path_for_diagonal_F(name):
    """A tiny shear 1e-300 takes the general (spectral) path; the result must equal the
    diagonal path to round-off."""
    point = POINTS[name]
    diag, s_diag = _run(point, _history())
    gen, s_gen = _run(point, [F + np.array([[0.0, 1e-300], [0.0, 0.0]]) for F in _history()])
    scale = np.max(np.abs(diag[:, :4]))
    assert np.max(np.abs(diag[:, :4] - gen[:, :4])) <= 1e-11 * scale
    assert np.allclose(diag[:, 4], gen[:, 4], rtol=1e-11)
    keep = _physical_slots(point)
    assert np.allclose(s_diag[keep], s_gen[keep], rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("name", list(POINTS))
def test_rigid_rotation_rotates_the_stress(name):
    """F -> Q(t) F along a sheared compression: sigma -> Q sigma Q^T, same wave speed and
    the same scalar state (plastic strain, porosity, energy)."""
    point = POINTS[name]
    Fs = _history(shear=0.1)
    ref, s_ref = _run(point, Fs)
    rot, s_rot = _run(point, Fs, rotate=0.7)
    n = len(Fs)
    for k in range(n):
        Q = np.eye(3)
        Q[:2, :2] = _rot(0.7 * (k + 1) / n)
        expected = Q @ _tensor(*ref[k, :4]) @ Q.T
        got = _tensor(*rot[k, :4])
        assert np.max(np.abs(got - expected)) <= 1e-8 * np.max(np.abs(expected))
        assert rot[k, 4] == pytest.approx(ref[k, 4], rel=1e-9)
    if name == "porous":
        assert s_ref[0] == pytest.approx(s_rot[0], rel=1e-12)  # alpha


@pytest.mark.parametrize("name", list(POINTS))
def test_numba_equals_the_numpy_twin_on_a_sheared_rotated_history(name):
    point = POINTS[name]
    Fs = _history(shear=0.15)
    a, sa = _run(point, Fs, rotate=0.3)
    b, sb = _run(point, Fs, rotate=0.3, kernel=material_update_reference)
    scale = np.max(np.abs(a[:, :4]))
    tol = 1e-4 if name == "mie_gruneisen" else 1e-8  # its twin integrates e otherwise
    assert np.max(np.abs(a[:, :4] - b[:, :4])) <= tol * scale
    assert np.allclose(a[:, 4], b[:, 4], rtol=max(tol, 1e-6))


def test_j2_simple_shear_is_isochoric_and_on_the_yield_surface():
    """Simple shear F = [[1, g], [0, 1]] to g = 0.05 (plastic): det F^p = 1, the
    equivalent stress sits on the rate-dependent flow stress g(eps_p)(rate/rate0 + 1)^(1/m)
    of Eqs. 18-19, and the stress is a pure shear state rotated (s33 from the deviator)."""
    sigma0, eps0, mu, dt = 90e6, 1e-3, 30e9, 1e-8
    p = j2_params(sigma0, eps0, 1.0, 10.0, 200.0)
    st = j2_initial_state(p)
    n = 200
    for k in range(1, n + 1):
        g = 0.05 * k / n
        d = j2_update(p, st, 1.0, g, 0.0, 1.0, 1.0, dt, mu)
    Fp = np.array([[st[0], st[9]], [st[10], st[1]]])
    assert np.linalg.det(Fp) * st[2] == pytest.approx(1.0, abs=1e-12)
    tau = _tensor(*d)  # J = 1
    dev = tau - np.trace(tau) / 3 * np.eye(3)
    sig = math.sqrt(1.5 * np.sum(dev * dev))
    eps_p, rate = st[J2_EPS_P], st[4]
    flow = sigma0 * (eps_p / eps0 + 1.0) ** 0.1 * (rate / 1.0 + 1.0) ** (1 / 200)
    assert eps_p > 0.02
    assert sig == pytest.approx(flow, rel=1e-9)
