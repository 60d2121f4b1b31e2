"""FIRE 2.0 relaxation: numba kernel = NumPy twin, and the relaxed state is a minimum."""

import numpy as np
import pytest

from micro.contact import SimilarityLaw
from micro.history import empty_history
from micro.kernels import INFO_ENERGY, INFO_SIZE
from micro.packing import bcc, jittered
from micro.relax import NEIGHBOUR_SKIN_REL, evaluate, fire_relax, fire_relax_reference, relax

D = 50e-6
LAW = SimilarityLaw(530e6, 3.0)


def _run(kernel, pk, tol, max_iter, law=LAW, history=None):
    pos = np.array(pk.positions)
    forces, stress, info = np.zeros((pk.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
    out = kernel(pos, pk.radii, pk.cell, pk.material, int(law.kind),
                 np.ascontiguousarray(law.params, dtype=np.float64),
                 empty_history() if history is None else history, (tol, 0.0, max_iter, NEIGHBOUR_SKIN_REL),
                 forces, stress, info)
    return out, pos, stress, info


def test_numba_fire_equals_numpy_twin():
    # a jittered BCC that rearranges (~200 iterations to 1e-8)
    pk = jittered(bcc(2, D).scaled_to_alpha(1.2), 0.01 * D, seed=3)
    (it_n, ok_n, f_n, _), pos_n, s_n, info_n = _run(fire_relax, pk, 1e-8, 400)
    (it_r, ok_r, f_r, _), pos_r, s_r, info_r = _run(fire_relax_reference, pk, 1e-8, 400)
    assert it_n == it_r and ok_n == ok_r
    d = pos_n - pos_r
    d -= np.round(d / pk.cell) * pk.cell
    assert np.max(np.abs(d)) < 1e-9 * D
    np.testing.assert_allclose(s_n, s_r, rtol=1e-7, atol=1e-9 * np.max(np.abs(s_r)))
    np.testing.assert_allclose(info_n[INFO_ENERGY], info_r[INFO_ENERGY], rtol=1e-7)


def test_relaxed_disordered_packing_is_a_minimum_not_a_saddle():
    # E(x + eps d) - E(x) ~ eps f.d + eps^2/2 d.H.d: with f ~ 0 it is >= 0 for any d only
    # at a minimum (a saddle, where FIRE without the half step back may stop, has d < 0)
    pk = jittered(bcc(3, D).scaled_to_alpha(1.3), 0.01 * D, seed=5)
    res = relax(pk, LAW, force_tol_rel=1e-9)
    assert res.converged and res.max_force <= 1e-9 * res.mean_contact_force
    rng = np.random.default_rng(0)
    e0 = res.energy
    for _ in range(20):
        d = rng.normal(size=(pk.n, 3))
        d *= 1e-4 * D / np.max(np.abs(d))
        for sign in (1.0, -1.0):
            moved = res.packing.replace(positions=np.mod(res.packing.positions + sign * d,
                                                         pk.cell))
            _, _, info = evaluate(moved, LAW)
            assert info[INFO_ENERGY] > e0


def test_verlet_list_loses_no_contact_while_particles_travel_far():
    # overlapping random gas (linear law): particles travel many skins during the
    # relaxation, so the list is rebuilt many times; the final state of the list-based
    # FIRE must equal a fresh all-contacts evaluation at the final positions
    from micro.contact import LinearLaw
    from micro.packing import Packing
    from micro.relax import NEIGHBOUR_SKIN_REL

    rng = np.random.default_rng(7)
    n, d = 300, 1e-4
    cell = np.full(3, (n * np.pi / 6 * d**3 / 0.70) ** (1 / 3))
    pk = Packing(rng.uniform(0, cell[0], (n, 3)), np.full(n, 0.5 * d), cell,
                 np.zeros(n, np.int64), ("solid",))
    law = LinearLaw(k=1.0)
    res = relax(pk, law, force_tol_rel=1e-6, max_iter=50_000)
    moved = res.packing.positions - pk.positions
    moved -= np.round(moved / cell) * cell
    assert np.max(np.linalg.norm(moved, axis=1)) > 5 * NEIGHBOUR_SKIN_REL * d
    forces, stress, info = evaluate(res.packing, law)
    np.testing.assert_allclose(stress, res.stress, rtol=1e-12, atol=1e-12 * np.max(np.abs(stress)))
    assert int(info[1]) == res.n_contacts and res.n_contacts > n
    assert np.max(np.linalg.norm(forces, axis=1)) == pytest.approx(res.max_force, rel=1e-9)
