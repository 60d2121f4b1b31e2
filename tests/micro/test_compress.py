"""Compression protocol: BCC p(alpha) against the closed form, unloading, I/O, extremes."""

import math

import numpy as np
import pytest

from micro.closed_form import (
    lattice_coordination_closed_form,
    lattice_energy_closed_form,
    lattice_pressure_closed_form,
    shell_contact_alpha,
)
from micro.compress import CSV_HEADER, CompressionCurve, CompressionProtocol, compress
from micro.contact import HertzLaw, SimilarityLaw
from micro.packing import bcc, jittered, lattice

D = 50e-6
LAW = SimilarityLaw(530e6, 3.0)


@pytest.mark.parametrize("kind", ["bcc", "fcc", "sc"])
def test_lattice_curve_equals_closed_form_below_alpha_one(kind):
    pk = lattice(kind, 2, D)
    curve = compress(pk, LAW, CompressionProtocol(alpha_min=0.9, steps=16))
    assert curve.alpha[0] == pytest.approx(pk.alpha) and curve.alpha[-1] == pytest.approx(0.9)
    pc = lattice_pressure_closed_form(kind, LAW, D, curve.alpha)
    assert curve.pressure[0] == 0.0
    assert np.allclose(curve.pressure[1:], pc[1:], rtol=1e-10, atol=0)
    e = lattice_energy_closed_form(kind, LAW, D, curve.alpha) * pk.n
    assert np.allclose(curve.energy[1:], e[1:], rtol=1e-10, atol=0)
    z = lattice_coordination_closed_form(kind, D, curve.alpha)
    assert np.array_equal(curve.coordination, z)
    # hydrostatic: equal normal stresses, no shear
    assert np.allclose(curve.stress[:, :3], -curve.pressure[:, None], rtol=1e-12, atol=0)
    assert np.all(np.abs(curve.stress[:, 3:]) <= 1e-12 * np.abs(curve.pressure).max())


def test_bcc_second_neighbours_touch_at_3_over_pi():
    curve = compress(bcc(2, D), LAW, CompressionProtocol(alpha_min=0.9, steps=40))
    a2 = shell_contact_alpha("bcc", 1)
    assert a2 == pytest.approx(3 / math.pi)
    assert np.all(curve.coordination[curve.alpha > a2 + 1e-9] <= 8)
    assert np.all(curve.coordination[curve.alpha < a2 - 1e-9] == 14)


def test_unloading_retraces_the_elastic_law_and_ends_at_zero_pressure():
    curve = compress(bcc(2, D), LAW, CompressionProtocol(alpha_min=1.0, steps=10, unload=True))
    load, unload = curve.loading(), curve.unloading()
    assert len(load) == 11 and len(unload) >= 10
    assert unload.pressure[-1] <= 1e-9 * load.pressure.max()
    pc = lattice_pressure_closed_form("bcc", LAW, D, unload.alpha)
    assert np.allclose(unload.pressure, pc, rtol=1e-9, atol=1e-9 * load.pressure.max())
    assert unload.alpha[-1] >= bcc(1, D).alpha - 1e-9


def test_curve_csv_and_hdf5_round_trip(tmp_path):
    curve = compress(jittered(bcc(2, D), 1e-3 * D, 1), LAW,
                     CompressionProtocol(alpha_min=1.1, steps=5, unload=True))
    curve.to_csv(tmp_path / "c.csv")
    lines = (tmp_path / "c.csv").read_text().splitlines()
    comments = [ln for ln in lines if ln.startswith("#")]
    assert any(ln.startswith("# provenance: {") for ln in comments)
    assert lines[len(comments)] == ",".join(CSV_HEADER)
    back = CompressionCurve.read_csv(tmp_path / "c.csv")
    for name in ("alpha", "pressure", "stress", "coordination", "residual_force", "energy",
                 "branch"):
        assert np.array_equal(getattr(back, name), getattr(curve, name)), name
    assert back.provenance["contact"]["kappa"] == 530e6
    curve.to_hdf5(tmp_path / "c.h5")
    back = CompressionCurve.read_hdf5(tmp_path / "c.h5")
    assert np.array_equal(back.stress, curve.stress) and back.provenance["backend"] == "numba"


def test_protocol_validation():
    for bad in (dict(alpha_min=0.0), dict(steps=0), dict(force_tol_rel=0.0),
                dict(force_tol_rel=1.0), dict(max_iter=0), dict(steps=2.5)):
        with pytest.raises(ValueError):
            CompressionProtocol(**bad)
    with pytest.raises(ValueError, match="alpha_min"):
        compress(bcc(1, D), LAW, CompressionProtocol(alpha_min=1.6))
    with pytest.raises(ValueError, match="solver = 'lbfgs' is out of range; allowed fire, newton"):
        CompressionProtocol(solver="lbfgs")
    prot = CompressionProtocol(alpha_min=1.2, steps=2, alpha_start=1.3, unload=True)
    np.testing.assert_allclose(prot.alphas(1.43), [1.43, 1.3, 1.25, 1.2], rtol=1e-15)
    np.testing.assert_allclose(prot.unload_alphas(1.43)[:2], [1.25, 1.3], rtol=1e-15)
    with pytest.raises(ValueError, match="alpha_start = 1.2 is out of range; allowed above"):
        CompressionProtocol(alpha_min=1.2, alpha_start=1.2)
    with pytest.raises(ValueError, match="alpha_start = 1.5 is out of range; allowed below"):
        prot.__class__(alpha_min=1.2, alpha_start=1.5).alphas(1.43)


def test_interrupted_run_keeps_its_points(tmp_path):
    def stop_after_three(i, n, alpha, p):
        if i == 2:
            raise KeyboardInterrupt

    curve = compress(bcc(2, D), LAW, CompressionProtocol(alpha_min=1.0, steps=10),
                     progress=stop_after_three, partial_path=tmp_path / "part.csv")
    assert len(curve) == 3
    assert curve.provenance["interrupted"] and curve.provenance["stopped_at"]["step"] == 3
    assert len(CompressionCurve.read_csv(tmp_path / "part.csv")) == 3


def test_non_convergence_is_recorded_not_hidden():
    pk = jittered(bcc(2, D), 0.01 * D, 3)
    curve = compress(pk, LAW, CompressionProtocol(alpha_min=1.2, steps=3, max_iter=2))
    assert len(curve.provenance["not_converged"]) >= 1
    assert curve.provenance["not_converged"][0]["iterations"] == 2


@pytest.mark.parametrize("m", [1.0, 3.0, 20.0])
@pytest.mark.parametrize("kappa", [1e6, 1e10])
def test_extremes_no_nan_no_lost_contacts(m, kappa):
    law = SimilarityLaw(kappa, m)
    pk = jittered(bcc(2, D), 1e-4 * D, 7)
    curve = compress(pk, law, CompressionProtocol(alpha_min=0.9, steps=12,
                                                  force_tol_rel=1e-6))
    assert np.all(np.isfinite(curve.as_table()))
    assert not curve.provenance["not_converged"]
    load = curve.pressure[curve.alpha < 1.4]
    assert np.all(load > 0) and np.all(np.diff(load) > 0)
    # every particle keeps at least its 8 nearest contacts once compressed, 14 below 3/pi
    assert np.all(curve.coordination[curve.alpha < 1.4] >= 8)
    assert curve.coordination[-1] >= 14 - 1e-12
    # pressure scales with kappa exactly in the closed form; the DEM stays near it
    pc = lattice_pressure_closed_form("bcc", law, D, curve.alpha[-1])
    assert curve.pressure[-1] == pytest.approx(pc, rel=0.05)


def test_bad_packings_raise_before_work():
    deep = bcc(2, D).scaled_to_alpha(0.1)
    with pytest.raises(ValueError, match="overlap"):
        compress(deep, LAW, CompressionProtocol(alpha_min=0.05, steps=2))
    with pytest.raises(ValueError, match="material"):
        compress(bcc(1, D).replace(material=np.array([0, 1]), material_names=("a", "b")),
                 HertzLaw(), CompressionProtocol(alpha_min=1.0, steps=2))


def test_jittered_lattice_at_its_touching_alpha0_converges_at_every_point():
    # its few first-point contacts open towards zero force: a purely relative force
    # criterion is never met there (docs/model/dem.md); the floor of micro.relax makes it
    # (without the floor this one stops at max_iter with 13 contacts left, max |f| 4e-16 N)
    pk = jittered(bcc(6, 50e-6), 1e-3 * 50e-6, seed=0)
    law = SimilarityLaw(530e6, 3.0)
    prot = CompressionProtocol(alpha_min=1.3, steps=1, force_tol_rel=1e-6, max_iter=20_000)
    c = compress(pk, law, prot)
    assert c.provenance["not_converged"] == []
    # the first point carries (almost) no load next to the compressed ones
    assert 0.0 <= c.pressure[0] < 1e-6 * c.pressure[-1]
    assert np.all(np.diff(c.pressure) > 0.0)


@pytest.mark.parametrize("cells", [1, 37])
def test_bcc_of_2_and_101k_particles_equals_the_closed_form(cells):
    # the extremes of size: one BCC cell (2 particles, contacts with its own images) and
    # 37^3 cells (101 306 particles, the linked-cell list path) down to alpha = 0.9
    pk = bcc(cells, D)
    curve = compress(pk, LAW, CompressionProtocol(alpha_min=0.9, steps=3))
    assert curve.provenance["not_converged"] == []
    pc = lattice_pressure_closed_form("bcc", LAW, D, curve.alpha)
    assert np.all(np.isfinite(curve.pressure))
    assert np.allclose(curve.pressure[1:], pc[1:], rtol=1e-10, atol=0)
    z = lattice_coordination_closed_form("bcc", D, curve.alpha)
    assert np.array_equal(curve.coordination, z)
