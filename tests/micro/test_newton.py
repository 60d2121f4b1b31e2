"""The trust-region Newton relaxation (micro/newton.py) and its kernels."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from micro import packing as pk
from micro.closed_form import lattice_pressure_closed_form
from micro.contact import HertzLaw, LinearLaw, SimilarityLaw
from micro.hessian import PairList, evaluate_contacts, hessian_matrix, law_of, particles_of
from micro.kernels import pair_list
from micro.newton import (
    NewtonOptions,
    newton_relax,
    rattlers,
    smallest_eigenvalue,
    steihaug_pcg,
)
from micro.newton_kernels import energy_change, energy_change_reference
from micro.relax import fire_relax, force_floor, relax

D = 2.0e-5
LAW = SimilarityLaw(kappa=530e6, m=3.0)


def _polydisperse_bcc(cells=3, alpha=1.36, seed=7):
    base = pk.bcc(cells=cells, diameter=D).scaled_to_alpha(alpha)
    rng = np.random.default_rng(seed)
    radii = base.radii * rng.uniform(0.95, 1.05, base.n)
    return pk.jittered(base.replace(radii=radii), 0.01 * D, seed=seed + 1)


# ------------------------------------------------------------------ kernels
@pytest.mark.parametrize("law", [LAW, HertzLaw(E=200e9, nu=0.3), LinearLaw(k=1e5)],
                         ids=["similarity", "hertz", "linear"])
def test_energy_change_equals_the_difference_of_energies_and_is_accurate_when_small(law):
    p = _polydisperse_bcc()
    rng = np.random.default_rng(3)
    pi, pj, sh, npairs = pair_list(np.array(p.positions), p.radii, p.cell, 0.2 * D)[:4]
    pairs = PairList(pi, pj, sh, np.array([npairs], np.int64))
    parts, claw = particles_of(p), law_of(law)
    big = rng.uniform(-1, 1, (p.n, 3)) * 0.02 * D  # opens and closes some contacts
    ref = energy_change_reference(p, law, big)
    assert energy_change(parts, claw, pairs, big) == pytest.approx(ref, rel=1e-10)
    # a tiny step: the plain difference loses digits, the per-contact sum does not; it
    # must match the first-order change g . s = -f . s to O(|s|^2)
    _, forces, _, info = evaluate_contacts(p, law)
    tiny = rng.standard_normal((p.n, 3)) * 1e-9 * D
    first_order = -float(np.vdot(forces, tiny))
    H = hessian_matrix(evaluate_contacts(p, law)[0], p.n)
    second = 0.5 * float(tiny.reshape(-1) @ (H @ tiny.reshape(-1)))
    dE = energy_change(parts, claw, pairs, tiny)
    assert dE == pytest.approx(first_order + second, rel=1e-6)


def test_steihaug_cg_solves_a_positive_definite_system_and_stops_on_negative_curvature():
    rng = np.random.default_rng(0)
    n = 20
    Q = np.linalg.qr(rng.standard_normal((3 * n, 3 * n)))[0]
    lam = np.linspace(1.0, 50.0, 3 * n)
    A = Q @ np.diag(lam) @ Q.T
    g = rng.standard_normal((n, 3))

    def hv(v):
        return (A @ v.reshape(-1)).reshape(n, 3)

    def ident(r):
        return r.copy()

    s, hs, k, status, snorm = steihaug_pcg(hv, g, ident, 1e6, 1e-12, 0.0, 500)
    assert status == "converged"
    np.testing.assert_allclose(s.reshape(-1), -np.linalg.solve(A, g.reshape(-1)), rtol=1e-8)
    np.testing.assert_allclose(hs, hv(s), rtol=1e-10, atol=1e-12)
    assert snorm == pytest.approx(np.linalg.norm(s), rel=1e-8)
    # a small radius: the step ends on the boundary, with the model decreasing
    s, hs, k, status, snorm = steihaug_pcg(hv, g, ident, 0.01, 1e-12, 0.0, 500)
    assert status == "boundary" and np.linalg.norm(s) == pytest.approx(0.01, rel=1e-10)
    assert np.vdot(g, s) + 0.5 * np.vdot(s, hs) < 0.0
    # indefinite: negative curvature found, the step goes to the boundary
    A = Q @ np.diag(np.linspace(-1.0, 50.0, 3 * n)) @ Q.T
    s, hs, k, status, snorm = steihaug_pcg(hv, g, ident, 10.0, 1e-12, 0.0, 500)
    assert status in ("negative curvature", "boundary")
    assert np.linalg.norm(s) == pytest.approx(10.0, rel=1e-10)
    assert np.vdot(g, s) + 0.5 * np.vdot(s, hs) < 0.0


def test_rattlers_are_removed_repeatedly():
    # a chain end with one contact makes its neighbour drop below 4 as well
    law = LinearLaw(k=1.0)
    cell = np.full(3, 20 * D)
    x = np.array([[5, 5, 5], [5.9, 5, 5], [6.8, 5, 5]]) * D
    p = pk.Packing(x, np.full(3, 0.5 * D), cell)
    c = evaluate_contacts(p, law)[0]
    assert int(c.count[0]) == 2
    assert rattlers(c, 3).tolist() == [True, True, True]


# ------------------------------------------------------------------ solver
def test_newton_restores_a_jittered_fcc_to_the_closed_form_pressure():
    p = pk.jittered(pk.fcc(2, D).scaled_to_alpha(1.2), 0.01 * D, seed=2)
    res, rep = newton_relax(p, LAW, force_tol_rel=1e-9)
    assert res.converged and not rep.fell_back
    assert rep.reason == "force tolerance, minimum proven" and rep.lambda_min > 0.0
    assert res.max_force <= 1e-9 * res.mean_contact_force
    assert res.pressure == pytest.approx(lattice_pressure_closed_form("fcc", LAW, D, 1.2),
                                         rel=1e-9)
    assert res.coordination == pytest.approx(12.0)


def _polydisperse_fcc():
    base = pk.fcc(3, D).scaled_to_alpha(1.3)
    radii = base.radii * np.random.default_rng(1).uniform(0.95, 1.05, base.n)
    return pk.jittered(base.replace(radii=radii), 0.01 * D, seed=3)


@pytest.mark.parametrize("preconditioner", ["jacobi", "amg", "none"])
def test_newton_equals_fire_on_a_packing_with_one_basin(preconditioner):
    # radii +-5 % on compressed FCC sites, jittered: FIRE and Newton, each to 1e-9, land
    # in the same minimum whatever the preconditioner (the trust region's metric)
    p = _polydisperse_fcc()
    fire = relax(p, LAW, force_tol_rel=1e-9)
    res, rep = newton_relax(p, LAW, force_tol_rel=1e-9,
                            options=NewtonOptions(preconditioner=preconditioner))
    assert res.converged and not rep.fell_back and rep.lambda_min > 0.0
    assert res.pressure == pytest.approx(fire.pressure, rel=1e-6)
    np.testing.assert_allclose(res.stress, fire.stress, rtol=0,
                               atol=1e-6 * abs(fire.pressure))
    assert res.energy == pytest.approx(fire.energy, rel=1e-9)
    assert res.n_contacts == fire.n_contacts
    assert rep.iterations < fire.iterations / 10


def test_newton_lands_in_fires_minimum_on_a_compressed_polydisperse_bcc():
    # BCC sites rearrange under pressure (several minima); the default Euclidean trust
    # region follows FIRE's path into the same one (same energy to 1e-9, p to 1e-6),
    # where a preconditioned metric need not (docs/model/newton.md "Which minimum")
    for alpha in (1.40, 1.36):
        p = _polydisperse_bcc(alpha=alpha)
        fire = relax(p, LAW, force_tol_rel=1e-9)
        res, rep = newton_relax(p, LAW, force_tol_rel=1e-9)
        assert res.converged and not rep.fell_back and rep.lambda_min > 0.0
        assert res.energy == pytest.approx(fire.energy, rel=1e-9)
        assert res.pressure == pytest.approx(fire.pressure, rel=1e-6)


def test_newton_escapes_the_saddle_of_a_perfect_bcc_lattice():
    # the perfect BCC under pressure is a stationary point but not a minimum (8 central
    # contacts, docs/model/dem.md): zero forces, so only the eigenvalue check can see it
    p = pk.bcc(2, D).scaled_to_alpha(1.2)
    res, rep = newton_relax(p, LAW, force_tol_rel=1e-8)
    assert rep.escapes >= 1
    assert res.converged and rep.lambda_min > 0.0 and not rep.fell_back
    fire_lattice = relax(p, LAW)
    assert res.energy < 0.9 * fire_lattice.energy


@pytest.mark.parametrize("dense_dof", [0, None], ids=["lanczos", "dense"])
def test_the_eigenvalue_check_finds_the_saddle_and_its_direction(dense_dof):
    p = pk.bcc(2, D).scaled_to_alpha(1.2)
    c = evaluate_contacts(p, LAW)[0]
    k_mean = float(np.mean(c.stiffness[:int(c.count[0])]))
    lam, vec, ratt, res, it = smallest_eigenvalue(c, p.n, 1e-7 * k_mean, dense_dof=dense_dof)
    dense = np.linalg.eigvalsh(hessian_matrix(c, p.n).toarray())
    assert lam < 0.0 and not ratt.any()
    assert lam >= dense[0] - 1e-9 * k_mean  # a Ritz value bounds lambda_min from above
    assert lam == pytest.approx(dense[0], rel=1e-6)
    H = hessian_matrix(c, p.n)
    u = vec.reshape(-1) / np.linalg.norm(vec)
    assert float(u @ (H @ u)) == pytest.approx(lam, rel=1e-6)
    assert abs(u.reshape(-1, 3).sum(axis=0)).max() < 1e-9  # no translation in it


def test_lanczos_converges_to_the_smallest_eigenvalue_of_a_relaxed_disordered_packing():
    # 432 particles (1 296 degrees of freedom): Lanczos against the dense spectrum
    p = pk.jittered(pk.bcc(cells=6, diameter=D).scaled_to_alpha(1.42), 0.01 * D, seed=1)
    res, _ = newton_relax(p, LAW, force_tol_rel=1e-8)
    c = evaluate_contacts(res.packing, LAW)[0]
    k_mean = float(np.mean(c.stiffness[:int(c.count[0])]))
    lam, vec, ratt, resid, steps = smallest_eigenvalue(c, p.n, 1e-7 * k_mean, dense_dof=0)
    keep = np.flatnonzero(~ratt)
    dof = (3 * keep[:, None] + np.arange(3)).reshape(-1)
    dense = np.linalg.eigvalsh(hessian_matrix(c, p.n).toarray()[np.ix_(dof, dof)])
    lam_ref = dense[3]  # after the three translations
    assert lam_ref > 0.0 and 0 < steps <= 2000
    assert resid < 0.5 * lam
    assert lam == pytest.approx(lam_ref, rel=1e-6)


def test_newton_matches_fire_on_hertz_and_linear_laws():
    p = _polydisperse_bcc(seed=11)
    for law in (HertzLaw(E=200e9, nu=0.3), LinearLaw(k=1e5)):
        fire = relax(p, law, force_tol_rel=1e-9)
        res, rep = newton_relax(p, law, force_tol_rel=1e-9)
        assert res.converged and not rep.fell_back
        assert res.energy == pytest.approx(fire.energy, rel=1e-9)
        assert res.pressure == pytest.approx(fire.pressure, rel=1e-6)


def test_newton_reports_non_convergence_when_told_not_to_fall_back():
    p = _polydisperse_bcc()
    res, rep = newton_relax(p, LAW, force_tol_rel=1e-9, max_iter=1,
                            options=NewtonOptions(fallback=False))
    assert not res.converged and not rep.fell_back and "max_iter" in rep.reason
    res, rep = newton_relax(p, LAW, force_tol_rel=1e-9, max_iter=1, fire=fire_relax)
    assert res.converged and rep.fell_back and rep.fire_iterations > 0


def test_newton_rejects_bad_input():
    p = _polydisperse_bcc()
    with pytest.raises(ValueError, match="force_tol_rel"):
        newton_relax(p, LAW, force_tol_rel=0.0)
    with pytest.raises(ValueError, match="preconditioner"):
        NewtonOptions(preconditioner="ilu")
    with pytest.raises(ValueError, match="max_iter"):
        newton_relax(p, LAW, max_iter=-1)
    with pytest.raises(ValueError, match="material"):
        newton_relax(p.replace(material=np.ones(p.n, np.int64), material_names=("a", "b")),
                     LAW)


def test_relax_with_solver_newton_returns_the_newton_minimum():
    p = _polydisperse_fcc()
    res_n, _ = newton_relax(p, LAW, force_tol_rel=1e-9)
    res = relax(p, LAW, force_tol_rel=1e-9, solver="newton")
    assert res.converged and res.energy == res_n.energy
    np.testing.assert_array_equal(res.packing.positions, res_n.packing.positions)
    with pytest.raises(ValueError, match="solver"):
        relax(p, LAW, solver="lbfgs")


def test_a_packing_without_contacts_is_converged_at_once():
    p = pk.bcc(2, D).scaled_to_alpha(2.0)
    res, rep = newton_relax(p, LAW)
    assert res.converged and res.n_contacts == 0 and rep.iterations == 0
    assert math.isnan(rep.lambda_min)
    assert force_floor(LAW, p.radii, 1e-6) > 0.0


def test_trace_logs_every_outer_iteration_and_the_eigenvalue_check():
    p = _polydisperse_bcc()
    log = []
    res, rep = newton_relax(p, LAW, force_tol_rel=1e-8, fire=fire_relax, trace=log.append)
    steps = [d for d in log if d["event"] == "iteration"]
    assert res.converged and len(steps) == rep.iterations > 0
    assert [d["iteration"] for d in steps] == list(range(1, rep.iterations + 1))
    # the energy before an accepted step is above the energy before the next one
    for a, b in itertools.pairwise(steps):
        assert b["energy"] < a["energy"] if a["accepted"] else b["energy"] == a["energy"]
    assert all(d["max_force"] > d["tolerance"] for d in steps)
    checks = [d for d in log if d["event"] == "eigenvalue"]
    assert len(checks) == 1 + rep.escapes and checks[-1]["lambda_min"] == rep.lambda_min
