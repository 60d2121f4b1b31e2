"""Die (uniaxial-strain) compaction: DEM against the affine shell-sum closed form."""

import math

import numpy as np
import pytest

from micro.closed_form import (
    lattice_pressure_closed_form,
    lattice_stress_path,
    lattice_uniaxial_stress_closed_form,
    touching_alpha,
)
from micro.compress import CSV_HEADER, CompressionCurve, CompressionProtocol, compress
from micro.contact import HertzLaw, SimilarityLaw
from micro.packing import bcc, lattice

D = 50e-6
LAW = SimilarityLaw(530e6, 3.0)


@pytest.mark.parametrize("kind, axis", [("bcc", 0), ("bcc", 2), ("fcc", 1), ("sc", 0)])
def test_uniaxial_lattice_curve_equals_the_anisotropic_shell_sum(kind, axis):
    pk = lattice(kind, 2, D)
    prot = CompressionProtocol(alpha_min=0.9, steps=14, deformation="uniaxial", axis=axis)
    curve = compress(pk, LAW, prot)
    # only the compressed edge changed
    others = [c for c in range(3) if c != axis]
    assert curve.alpha[-1] == pytest.approx(0.9)
    exact = lattice_uniaxial_stress_closed_form(kind, LAW, D, curve.alpha, axis)
    scale = np.abs(exact).max()
    assert np.allclose(curve.stress, exact, rtol=1e-10, atol=1e-12 * scale)
    # anisotropic: the axial stress differs from the lateral ones once loaded
    assert np.all(np.abs(curve.stress[-1, axis] - curve.stress[-1, others]) > 1e-3 * scale)
    assert curve.provenance["protocol"]["deformation"] == "uniaxial"


def test_bcc_nearest_shell_lateral_ratio_is_the_inverse_squared_stretch():
    # all 8 contacts along <111>: F r_x^2/r against F r_y^2/r, r = (s, 1, 1) a/2, so
    # sigma_yy / sigma_xx = 1 / s^2 until the two x neighbours of the second shell touch
    # (s a = D: s = sqrt(3)/2, alpha = 1.2732)
    prot = CompressionProtocol(alpha_min=1.28, steps=6, deformation="uniaxial")
    curve = compress(bcc(2, D), LAW, prot)
    s = curve.alpha / touching_alpha("bcc")
    assert np.allclose(curve.lateral_ratio()[1:], 1.0 / s[1:] ** 2, rtol=1e-12)
    assert math.isnan(curve.lateral_ratio()[0])  # no load at the touching start
    assert np.all(curve.coordination == np.where(curve.alpha < touching_alpha("bcc"), 8, 0))
    # past sqrt(3)/2 the two x neighbours carry load: Z = 10 and the ratio drops below 1/s^2
    c2 = compress(bcc(2, D), LAW, CompressionProtocol(alpha_min=1.2, steps=1,
                                                      deformation="uniaxial"))
    assert c2.coordination[-1] == 10
    assert c2.lateral_ratio()[-1] < (touching_alpha("bcc") / 1.2) ** 2


def test_shell_sum_path_reduces_to_the_hydrostatic_closed_form():
    alpha = np.linspace(1.45, 0.9, 12)
    st = np.repeat(((alpha / touching_alpha("fcc")) ** (1 / 3))[:, None], 3, axis=1)
    a, stress, _, _ = lattice_stress_path("fcc", LAW, D, st)
    assert np.allclose(a, alpha, rtol=1e-14)
    p = -stress[:, :3].mean(axis=1)
    assert np.allclose(p, lattice_pressure_closed_form("fcc", LAW, D, alpha), rtol=1e-10)
    assert np.allclose(stress[:, 0], stress[:, 1], rtol=1e-12)


def test_uniaxial_unloading_retraces_an_elastic_law_and_curve_files_say_the_protocol(tmp_path):
    law = HertzLaw(70e9, 0.33)
    prot = CompressionProtocol(alpha_min=1.2, steps=6, unload=True, deformation="uniaxial",
                               axis=1)
    curve = compress(bcc(1, D), law, prot)
    un = curve.unloading()
    assert len(un) >= 6 and un.pressure[-1] <= 1e-9 * curve.pressure.max()
    exact = lattice_uniaxial_stress_closed_form("bcc", law, D, un.alpha, axis=1)
    assert np.allclose(un.stress, exact, rtol=1e-9, atol=1e-9 * np.abs(exact).max())
    curve.to_csv(tmp_path / "u.csv")
    text = (tmp_path / "u.csv").read_text()
    assert "# protocol: uniaxial strain along y" in text
    assert ",".join(CSV_HEADER) in text
    back = CompressionCurve.read_csv(tmp_path / "u.csv")
    assert back.deformation == "uniaxial" and back.axis == 1
    assert np.array_equal(back.axial_stress(), -curve.stress[:, 1])
    assert np.array_equal(back.stress_measure("axial"), curve.axial_stress())
    curve.to_hdf5(tmp_path / "u.h5")
    assert np.array_equal(CompressionCurve.read_hdf5(tmp_path / "u.h5").stress, curve.stress)


def test_uniaxial_protocol_validation():
    for bad in (dict(deformation="shear"), dict(axis=3), dict(axis=True)):
        with pytest.raises(ValueError, match=next(iter(bad))):
            CompressionProtocol(**bad)
    with pytest.raises(ValueError, match="measure"):
        compress(bcc(1, D), LAW, CompressionProtocol(alpha_min=1.4, steps=1)).stress_measure(
            "deviatoric")


@pytest.mark.lammps
def test_lammps_die_compaction_equals_the_shell_sum_and_our_dem():
    from micro.lammps import compress_lammps, lammps_available

    if not lammps_available():
        pytest.skip("the lammps Python module is absent")
    pk = bcc(1, D)
    prot = CompressionProtocol(alpha_min=1.1, steps=4, deformation="uniaxial", axis=2,
                               force_tol_rel=1e-9)
    theirs = compress_lammps(pk, LAW, prot, pair="table")
    exact = lattice_uniaxial_stress_closed_form("bcc", LAW, D, theirs.alpha, axis=2)
    scale = np.abs(exact).max()
    assert np.allclose(theirs.stress, exact, rtol=1e-9, atol=1e-12 * scale)  # seen: 2e-14
    assert theirs.provenance["protocol"]["deformation"] == "uniaxial"
    ours = compress(pk, LAW, prot)
    assert np.allclose(ours.alpha, theirs.alpha, rtol=1e-12)
    assert np.allclose(theirs.stress, ours.stress, rtol=1e-9, atol=1e-12 * scale)
