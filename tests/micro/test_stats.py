"""Packing statistics: kernels = twins, identities, lattice closed forms, extxyz frames."""

import numpy as np
import pytest

from micro import stats, stats_reference
from micro.closed_form import touching_alpha
from micro.compress import CompressionCurve, CompressionProtocol, compress
from micro.contact import SimilarityLaw, SimilarityPlasticLaw
from micro.frames import read_frames
from micro.history import empty_history, pair_list_with_history
from micro.packing import bcc, jittered, random_packing
from micro.relax import relax

D = 50e-6
LAW = SimilarityLaw(530e6, 3.0)


def _table(fn, pk, law, hist=None):
    pos = np.array(pk.positions)
    pl = pair_list_with_history(pos, pk.radii, pk.cell, pk.material, int(law.kind), law.params,
                                0.1 * D,
                                empty_history() if hist is None else hist)
    return fn(pos, pk.radii, pk.cell, pk.material, int(law.kind), law.params, pl)


@pytest.mark.parametrize("law", [LAW, SimilarityPlasticLaw(530e6, 3.0)], ids=["elastic", "plastic"])
def test_stats_kernels_equal_their_twins(law):
    res = relax(jittered(bcc(2, D).scaled_to_alpha(1.3), 0.02 * D, 1), law)
    pk = res.packing.scaled_to_alpha(1.3005)  # unloads some plastic contacts
    a = _table(stats.contact_table, pk, law, res.history)
    b = _table(stats_reference.contact_table, pk, law, res.history)
    for x, y in zip(a, b, strict=True):
        assert np.allclose(x, y, rtol=1e-13, atol=0)
    ci, cj, cf, cr = a
    assert np.allclose(stats.fabric_tensor(cr), stats_reference.fabric_tensor(cr), rtol=1e-13)
    assert np.allclose(stats.particle_virial(pk.n, ci, cj, cf, cr),
                       stats_reference.particle_virial(pk.n, ci, cj, cf, cr), rtol=1e-12,
                       atol=1e-14 * np.abs(cf).max() * D)


def test_rattlers_are_peeled_iteratively_as_the_twin_does():
    rng = np.random.default_rng(0)
    n = 40
    ci = rng.integers(0, n, 120)
    cj = (ci + rng.integers(1, n, 120)) % n
    a = stats.rattlers(n, ci, cj, 4)
    b = stats_reference.rattlers(n, ci, cj, 4)
    assert np.array_equal(a, b) and 0 < a.sum() < n
    # a cascade: 0 has 3 contacts; removing it leaves 1 with 3
    ci = np.array([0, 0, 0, 1, 1, 1, 2, 2, 3, 2, 3, 4, 5, 4, 5, 6, 2, 3, 4, 5, 6, 6, 6])
    cj = np.array([1, 2, 3, 4, 5, 6, 3, 4, 4, 5, 5, 5, 6, 6, 2, 3, 6, 6, 2, 3, 4, 5, 2])
    r = stats.rattlers(7, ci, cj, 4)
    assert r[0] and r[1] and not r[2:].any()


def test_particle_stresses_add_up_to_the_packing_stress():
    res = relax(random_packing(60, 0.66, D, seed=2), LAW)
    scalars, pp = stats.point_statistics(res.packing, LAW)
    assert np.allclose(pp["virial"].sum(axis=0) / res.packing.volume, res.stress, rtol=1e-12,
                       atol=1e-12 * np.abs(res.stress).max())
    assert np.allclose(pp["stress"].mean(axis=0), res.stress, rtol=1e-12,
                       atol=1e-12 * np.abs(res.stress).max())
    assert scalars["n_contacts"] == res.n_contacts
    assert pp["contacts"].sum() == 2 * res.n_contacts
    assert np.sum(scalars["fabric"][:3]) == pytest.approx(1.0, rel=1e-14)
    # P(f): a density on [0, 5] normalised to 1, mean of f/<f> is 1 by construction
    w = np.diff(stats.FORCE_PDF_EDGES)
    assert np.sum(scalars["force_pdf"] * w) == pytest.approx(1.0, rel=1e-12)
    assert scalars["force_m2"] > 1.0  # disordered: a spread of forces
    assert scalars["z_no_rattlers"] >= scalars["z"] * (1 - scalars["rattler_fraction"]) - 1e-12


def test_die_compacted_bcc_fabric_closed_form_and_no_rattlers():
    # nearest shell only (alpha > 1.2732): normals (s, 1, 1)/sqrt(s^2 + 2), so
    # phi_xx = s^2/(s^2 + 2), phi_yy = phi_zz = 1/(s^2 + 2), deviator |phi_xx - phi_yy|
    prot = CompressionProtocol(alpha_min=1.3, steps=3, deformation="uniaxial")
    c = compress(bcc(2, D), LAW, prot, statistics=True)
    s = c.alpha[1:] / touching_alpha("bcc")
    phi = c.stats["fabric"][1:]
    assert np.allclose(phi[:, 0], s**2 / (s**2 + 2), rtol=1e-12)
    assert np.allclose(phi[:, 1], 1 / (s**2 + 2), rtol=1e-12)
    assert np.allclose(c.stats["fabric_deviator"][1:], (1 - s**2) / (s**2 + 2), rtol=1e-10)
    assert np.all(c.stats["z_no_rattlers"][1:] == 8)
    assert np.all(c.stats["rattler_fraction"][1:] == 0)
    assert np.allclose(c.stats["force_m2"][1:], 1.0, rtol=1e-12)  # all forces equal
    # the touching start has no contacts: everything is a rattler
    assert c.stats["rattler_fraction"][0] == 1.0 and c.stats["z_no_rattlers"][0] == 0.0


def test_frames_round_trip_through_ase_and_curve_files_keep_the_stats(tmp_path):
    from ase.io import read

    law = SimilarityPlasticLaw(530e6, 3.0)
    pk = jittered(bcc(2, D).scaled_to_alpha(1.35), 0.01 * D, 3)
    c = compress(pk, law, CompressionProtocol(alpha_min=1.3, steps=2, unload=True,
                                              unload_refine=4),
                 statistics=True, frames=tmp_path / "f.extxyz")
    raw = read(str(tmp_path / "f.extxyz"), index=":")
    assert len(raw) == len(c)
    assert {"radius", "residual_force", "contact_force", "particle_stress"} <= set(raw[0].arrays)
    frames = read_frames(tmp_path / "f.extxyz")
    for k, (fpk, arrays, info) in enumerate(frames):
        assert info["alpha"] == pytest.approx(c.alpha[k], rel=1e-12)
        assert info["branch"] == c.branch[k]
        assert np.allclose(fpk.cell, frames[0][0].cell * (c.alpha[k] / c.alpha[0]) ** (1 / 3),
                           rtol=1e-7)
        assert np.allclose(fpk.radii, pk.radii, rtol=1e-7)
        # the mean particle stress is the curve's stress to the 8 written digits
        scale = np.abs(c.stress[k]).max()
        assert np.allclose(arrays["particle_stress"].mean(axis=0), c.stress[k], rtol=1e-6,
                           atol=1e-6 * scale + 1e-300)
        assert arrays["contacts"].sum() == round(c.coordination[k] * pk.n)
    c.to_csv(tmp_path / "c.csv")
    back = CompressionCurve.read_csv(tmp_path / "c.csv")
    for name in ("z_no_rattlers", "rattler_fraction", "force_m2", "fabric_deviator"):
        assert np.array_equal(back.stats[name], c.stats[name])
    c.to_hdf5(tmp_path / "c.h5")
    h5 = CompressionCurve.read_hdf5(tmp_path / "c.h5")
    assert h5.stats["fabric"].shape == (len(c), 6)
    assert h5.stats["force_pdf"].shape[1] == len(stats.FORCE_PDF_EDGES) - 1


@pytest.mark.lammps
def test_lammps_curve_statistics_equal_ours(tmp_path):
    from micro.lammps import compress_lammps, lammps_available

    if not lammps_available():
        pytest.skip("the lammps Python module is absent")
    prot = CompressionProtocol(alpha_min=1.0, steps=3, deformation="uniaxial", axis=1,
                               force_tol_rel=1e-9)
    ours = compress(bcc(2, D), LAW, prot, statistics=True)
    theirs = compress_lammps(bcc(2, D), LAW, prot, pair="table", statistics=True,
                             frames=tmp_path / "l.extxyz")
    for name in ("z_no_rattlers", "rattler_fraction", "fabric", "force_m2"):
        assert np.allclose(theirs.stats[name], ours.stats[name], rtol=1e-9, atol=1e-12), name
    assert len(read_frames(tmp_path / "l.extxyz")) == len(theirs)
    with pytest.raises(ValueError, match="history"):
        compress_lammps(bcc(1, D), SimilarityPlasticLaw(), prot, pair="granular",
                        statistics=True)
