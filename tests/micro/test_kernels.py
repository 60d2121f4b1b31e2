"""DEM kernels: forces = -grad U, virial = -dU/dV, Newton's third law, numba == NumPy."""

import numpy as np
import pytest

from micro import kernels_reference as ref
from micro.contact import HertzLaw, LinearLaw, SimilarityLaw
from micro.kernels import (
    INFO_CONTACTS,
    INFO_ENERGY,
    INFO_SIZE,
    cell_list_shape,
    contact_forces,
)
from micro.packing import Packing, bcc, binary, jittered, lattice

D = 50e-6
LAW = SimilarityLaw(530e6, 3.0)


def _run(fn, pk, law):
    f = np.zeros((pk.n, 3))
    s = np.zeros(6)
    info = np.zeros(INFO_SIZE)
    fn(np.array(pk.positions), pk.radii, pk.cell, pk.material, law.kind, law.params, f, s, info)
    return f, s, info


def _energy(pos, pk, law):
    return _run(contact_forces, pk.replace(positions=np.mod(pos, pk.cell)), law)[2][INFO_ENERGY]


def _compressed_jittered(cells=2, alpha=1.25, amp=0.02, seed=0):
    return jittered(bcc(cells, D).scaled_to_alpha(alpha), amp * D, seed)


@pytest.mark.parametrize("law", [LAW, HertzLaw(200e9, 0.3), LinearLaw(1e5)],
                         ids=["similarity", "hertz", "linear"])
def test_forces_are_minus_energy_gradient(law):
    pk = _compressed_jittered()
    f, _, info = _run(contact_forces, pk, law)
    assert info[INFO_CONTACTS] > 0
    h = 1e-9 * D
    rng = np.random.default_rng(0)
    for i in rng.choice(pk.n, 4, replace=False):
        for k in range(3):
            p1 = np.array(pk.positions)
            p2 = np.array(pk.positions)
            p1[i, k] += h
            p2[i, k] -= h
            g = (_energy(p1, pk, law) - _energy(p2, pk, law)) / (2 * h)
            assert -g == pytest.approx(f[i, k], rel=1e-5, abs=1e-6 * np.abs(f).max())


def test_newton_third_law():
    pk = _compressed_jittered(3, 1.1, 0.03, 5)
    f, _, _ = _run(contact_forces, pk, LAW)
    assert np.abs(f.sum(axis=0)).max() < 1e-12 * np.abs(f).max() * pk.n


def _affine(pk, F):
    """Packing under the affine map x -> F x (F diagonal, 3 stretches)."""
    cell = pk.cell * F
    return pk.replace(positions=np.mod(pk.positions * F, cell), cell=cell)


def test_virial_pressure_and_stress_equal_energy_derivatives():
    pk = _compressed_jittered(2, 1.15, 0.02, 1)
    _, s, info = _run(contact_forces, pk, LAW)
    V = pk.volume
    # hydrostatic: p = -dU/dV
    eps = 1e-6
    Up = _run(contact_forces, _affine(pk, np.full(3, (1 + eps) ** (1 / 3))), LAW)[2][INFO_ENERGY]
    Um = _run(contact_forces, _affine(pk, np.full(3, (1 - eps) ** (1 / 3))), LAW)[2][INFO_ENERGY]
    p_fd = -(Up - Um) / (2 * eps * V)
    assert -(s[0] + s[1] + s[2]) / 3 == pytest.approx(p_fd, rel=1e-6)
    assert p_fd > 0
    # each normal component: sigma_kk = (1/V) dU/d eps_kk
    for k in range(3):
        e = np.ones(3)
        e[k] += eps
        Up = _run(contact_forces, _affine(pk, e), LAW)[2][INFO_ENERGY]
        e[k] -= 2 * eps
        Um = _run(contact_forces, _affine(pk, e), LAW)[2][INFO_ENERGY]
        assert s[k] == pytest.approx((Up - Um) / (2 * eps * V), rel=1e-6)


def _random_small(seed, n=12):
    rng = np.random.default_rng(seed)
    cell = rng.uniform(1.2, 2.5, 3) * D
    pos = rng.uniform(0, 1, (n, 3)) * cell
    radii = rng.uniform(0.3, 0.5, n) * D
    mat = rng.integers(0, 2, n)
    return Packing(pos, radii, cell, mat, ("Ni", "Al"))


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("law", [SimilarityLaw((530e6, 2e8), 3.0), HertzLaw((200e9, 70e9), 0.3),
                                 LinearLaw((1e5, 3e4))], ids=["similarity", "hertz", "linear"])
def test_numba_equals_reference_small_cells(seed, law):
    pk = _random_small(seed)
    fa, sa, ia = _run(contact_forces, pk, law)
    fb, sb, ib = _run(ref.contact_forces, pk, law)
    scale = np.abs(fb).max()
    assert np.allclose(fa, fb, rtol=0, atol=1e-12 * scale)
    assert np.allclose(sa, sb, rtol=1e-12, atol=1e-12 * np.abs(sb).max())
    assert np.allclose(ia, ib, rtol=1e-12)


@pytest.mark.jit
def test_numba_equals_reference_cell_list_path():
    pk = binary(80, 0.55, 0.4, D, seed=3).scaled_to_alpha(1.5)
    pk = jittered(pk, 0.05 * D, 2)
    assert np.all(cell_list_shape(pk.cell, 2 * pk.radii.max()) >= 3)
    law = SimilarityLaw((530e6, 2e8), 3.0)
    fa, sa, ia = _run(contact_forces, pk, law)
    fb, sb, ib = _run(ref.contact_forces, pk, law)
    assert ia[INFO_CONTACTS] > 20
    assert np.allclose(fa, fb, rtol=0, atol=1e-12 * np.abs(fb).max())
    assert np.allclose(sa, sb, rtol=1e-11)
    assert np.allclose(ia, ib, rtol=1e-11)


@pytest.mark.parametrize("kind", ["sc", "bcc", "fcc"])
def test_lattice_results_independent_of_number_of_cells(kind):
    out = []
    for c in (1, 2, 3, 4):
        pk = lattice(kind, c, D).scaled_to_alpha(0.92)
        f, s, info = _run(contact_forces, pk, LAW)
        out.append((-(s[:3].sum()) / 3, info[INFO_ENERGY] / pk.n, 2 * info[INFO_CONTACTS] / pk.n))
        assert np.abs(f).max() < 1e-9 * info[INFO_ENERGY] / D
    out = np.array(out)
    assert np.allclose(out, out[0], rtol=1e-12)


@pytest.mark.parametrize("m", [0.3, 1.0, 3.0, 20.0])
def test_power_cache_series_equals_pow_to_round_off(m):
    # the list kernel updates x^(1/(2m)) by a binomial series while x moved by less than
    # SERIES_MAX_REL_CHANGE since its last pow (m >= 1/2; m = 0.3 always calls pow): after moves below and above that bound,
    # a warm cache must give what a cold one (pow everywhere) gives, to round-off
    from micro.kernels import SERIES_MAX_REL_CHANGE, pair_forces, pair_list

    law = SimilarityLaw(530e6, m)
    pk = jittered(bcc(3, D).scaled_to_alpha(1.3), 0.01 * D, seed=4)
    first = np.array(pk.positions)
    lst = pair_list(first, pk.radii, pk.cell, 0.1 * D)
    warm = lst
    rng = np.random.default_rng(1)
    overlap = 0.01 * D  # typical overlap at alpha 1.3; moves of 1e-8 D .. 1e-4 D
    for scale in (1e-8, 1e-6, 1e-5, 1e-4):
        pos = first + rng.uniform(-1, 1, first.shape) * scale * D
        outs = []
        for pairs in (warm, lst._replace(cache=np.zeros_like(lst.cache))):
            f, s, info = np.zeros((pk.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
            pair_forces(pos, pk.radii, pk.cell, pk.material, law.kind, law.params, pairs,
                        f, s, info)
            outs.append((f, s, info))
        (fw, sw, iw), (fc, sc, ic) = outs
        assert np.max(np.abs(fw - fc)) <= 1e-14 * np.max(np.abs(fc))
        np.testing.assert_allclose(sw, sc, rtol=1e-14, atol=1e-14 * np.max(np.abs(sc)))
        np.testing.assert_allclose(iw, ic, rtol=1e-14)
    # the last moves (1e-4 D against overlaps ~1e-2 D) exceed the series bound: pow again
    assert 1e-4 * D / overlap > SERIES_MAX_REL_CHANGE


@pytest.mark.parametrize("law", [SimilarityLaw((530e6, 2e8), 3.0), HertzLaw((200e9, 70e9), 0.3),
                                 LinearLaw((1e5, 3e4))], ids=["similarity", "hertz", "linear"])
def test_list_kernel_equals_its_numpy_twin(law):
    # micro.kernels.pair_forces over a skinned Verlet list (entries beyond contact included)
    # against micro.kernels_reference.pair_forces, the same signature in NumPy
    from micro.kernels import pair_forces, pair_list

    pk = _random_small(7)
    pos = np.array(pk.positions)
    lst = pair_list(pos, pk.radii, pk.cell, 0.2 * D)
    out = []
    for fn in (pair_forces, ref.pair_forces):
        f, s, info = np.zeros((pk.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
        fn(pos, pk.radii, pk.cell, pk.material, law.kind, law.params, lst, f, s, info)
        out.append((f, s, info))
    (fa, sa, ia), (fb, sb, ib) = out
    assert ib[INFO_CONTACTS] > 0 and lst.n_pairs > ib[INFO_CONTACTS]
    assert np.allclose(fa, fb, rtol=0, atol=1e-12 * np.abs(fb).max())
    assert np.allclose(sa, sb, rtol=1e-12, atol=1e-12 * np.abs(sb).max())
    assert np.allclose(ia, ib, rtol=1e-12)
