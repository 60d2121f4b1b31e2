"""LAMMPS backend: plumbing, contact expressions, perfect-lattice closed form, identities,
damped (granular Hertz) vs minimised relaxation, and 2 MPI ranks vs 1."""

from __future__ import annotations

import math

import numpy as np
import pytest

from micro import packing as pk
from micro.closed_form import lattice_pressure_closed_form
from micro.compress import CompressionProtocol
from micro.contact import HertzLaw, LinearLaw, SimilarityLaw
from micro.lammps import (
    compress_lammps,
    contact_pairs,
    lammps_available,
    lammps_executables,
    lepton_energy_expression,
    load_lammps,
)

pytestmark = [
    pytest.mark.lammps,
    pytest.mark.skipif(not lammps_available(), reason="the lammps Python module is absent"),
]

D = 2.0e-5  # particle diameter [m]
LAW = SimilarityLaw(kappa=530e6, m=3.0)


def _lmp():
    lammps = load_lammps()
    return lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def test_installed_lammps_has_the_styles_we_use():
    lmp = _lmp()
    try:
        for cat, style in (("pair", "lepton"), ("pair", "lepton/sphere"), ("pair", "granular"),
                           ("pair", "table"),
                           ("compute", "pressure"), ("compute", "contact/atom"),
                           ("minimize", "fire"), ("minimize", "cg")):
            assert lmp.has_style(cat, style), f"{cat} style {style} missing"
    finally:
        lmp.close()
    lmp_exe, mpiexec = lammps_executables()
    assert lmp_exe.endswith("lmp") and mpiexec.endswith("mpiexec")


@pytest.mark.parametrize("law", [LAW, HertzLaw(E=200e9, nu=0.3), LinearLaw(k=1e5)])
def test_lepton_pair_force_and_energy_equal_the_law(law, tmp_path):
    """Two unequal spheres through pair_style lepton/sphere: U and F = -dU/dr from
    LAMMPS against law.energy/law.force, at overlaps from 1e-4 to 5e-2 of a diameter,
    and zero (not NaN) beyond contact inside the cutoff."""
    R1, R2 = 0.6 * D, 0.4 * D
    lmp = _lmp()
    try:
        lmp.commands_string(f"""
units si
atom_style sphere
boundary p p p
region box block 0 {5 * D!r} 0 {5 * D!r} 0 {5 * D!r}
create_box 1 box
create_atoms 1 single {D!r} {D!r} {D!r}
create_atoms 1 single {2 * D!r} {D!r} {D!r}
set atom 1 diameter {2 * R1!r}
set atom 2 diameter {2 * R2!r}
pair_style lepton/sphere {2.4 * D!r}
pair_coeff * * "{lepton_energy_expression(law)}"
neighbor {0.1 * D!r} bin
thermo_style custom step pe
thermo_modify norm no
""")
        for rel in (1e-4, 1e-3, 1e-2, 5e-2, -0.1):
            delta = rel * D
            lmp.command(f"set atom 2 x {D + R1 + R2 - delta!r}")
            lmp.command("run 0")
            pe = lmp.get_thermo("pe")
            f = lmp.numpy.extract_atom("f")
            tags = lmp.numpy.extract_atom("id")
            fx2 = float(f[np.argwhere(tags == 2)[0, 0], 0])
            if delta < 0:
                assert pe == 0.0 and fx2 == 0.0
                continue
            assert pe == pytest.approx(float(law.energy(delta, R1, R2)), rel=1e-10)
            assert fx2 == pytest.approx(float(law.force(delta, R1, R2)), rel=1e-10)
    finally:
        lmp.close()


def _bcc_closed_form(law, alpha, alpha0):
    """Independent BCC formula: a = a0 s, a0 = 2D/sqrt(3), s = (alpha/alpha0)^(1/3); 8
    neighbours at r = sqrt(3)/2 a = s D, delta = D - r; p = (1/3V) sum_pairs r F with 4
    pairs per atom and V = a^3/2 per atom: p = 8 r F / (3 a^3); energy 4 U per atom."""
    s = (alpha / alpha0) ** (1.0 / 3.0)
    a = s * 2.0 * D / math.sqrt(3.0)
    r = s * D
    delta = np.maximum(D - r, 0.0)
    F = law.force(delta, 0.5 * D, 0.5 * D)
    return 8.0 * r * F / (3.0 * a**3), 4.0 * law.energy(delta, 0.5 * D, 0.5 * D)


def test_perfect_bcc_matches_closed_form():
    packing = pk.bcc(cells=2, diameter=D)
    curve = compress_lammps(packing, LAW, CompressionProtocol(alpha_min=1.2, steps=4,
                                                              force_tol_rel=1e-8))
    p, e_atom = _bcc_closed_form(LAW, curve.alpha, packing.alpha)
    np.testing.assert_allclose(curve.pressure[1:], p[1:], rtol=1e-6)
    np.testing.assert_allclose(curve.pressure, lattice_pressure_closed_form("bcc", LAW, D,
                                                                            curve.alpha),
                               rtol=1e-6, atol=1e-9 * p[-1])
    np.testing.assert_allclose(curve.energy[1:], packing.n * e_atom[1:], rtol=1e-6)
    np.testing.assert_array_equal(curve.coordination[1:], 8.0)
    # isotropic Cauchy stress sigma = -p I, no shear
    np.testing.assert_allclose(curve.stress[:, :3], -curve.pressure[:, None] * np.ones(3),
                               rtol=1e-9, atol=1e-9 * p[-1])
    assert np.max(np.abs(curve.stress[:, 3:])) < 1e-9 * p[-1]
    assert curve.provenance["backend"] == "lammps"
    assert "lepton" in curve.provenance["pair_style"]


def test_alpha_start_gives_the_same_schedule_on_both_backends():
    """alpha0, then alpha_start ... alpha_min: LAMMPS and ours on the same points, both
    on the closed form of the perfect lattice."""
    from micro.compress import compress

    packing = pk.bcc(cells=2, diameter=D)
    prot = CompressionProtocol(alpha_min=1.2, steps=2, force_tol_rel=1e-8, alpha_start=1.3)
    lmp, ours = compress_lammps(packing, LAW, prot), compress(packing, LAW, prot)
    np.testing.assert_allclose(lmp.alpha, [packing.alpha, 1.3, 1.25, 1.2], rtol=1e-12)
    np.testing.assert_allclose(ours.alpha, lmp.alpha, rtol=1e-12)
    pc = lattice_pressure_closed_form("bcc", LAW, D, lmp.alpha)
    np.testing.assert_allclose(lmp.pressure[1:], pc[1:], rtol=1e-6)
    np.testing.assert_allclose(ours.pressure[1:], pc[1:], rtol=1e-9)


def test_virial_pressure_is_minus_dE_dV():
    """p = -dU/dV along a smooth branch: U_k+1 - U_k = -int p dV (trapezoid), with U from
    LAMMPS' pe and p from its virial (two independent routes). A compressed, DEM-relaxed
    jittered FCC (stable, unlike BCC which buckles under compression) with no
    rearrangement (an event releases energy
    and breaks the identity across it)."""
    from micro.relax import relax

    start = pk.jittered(pk.fcc(cells=2, diameter=D).scaled_to_alpha(1.30), 0.002 * D, seed=4)
    packing = relax(start, LAW, force_tol_rel=1e-10).packing
    curve = compress_lammps(packing, LAW, CompressionProtocol(alpha_min=1.28, steps=10,
                                                              force_tol_rel=1e-10))
    V = curve.alpha * packing.solid_volume
    dU = np.diff(curve.energy)
    work = -0.5 * (curve.pressure[1:] + curve.pressure[:-1]) * np.diff(V)
    assert np.all(dU > 0)
    # trapezoid error ~ (dV)^3 p'' / 12: well below 1e-4 relative for these steps
    np.testing.assert_allclose(dU, work, rtol=1e-4)


def test_granular_hertz_damped_dynamics_approaches_the_minimiser():
    """pair_style granular (no energy) relaxed by damped dynamics vs the same Hertz law
    through lepton + minimize, same packing and protocol: p and energy within 1e-6.

    The start is a compressed jittered FCC pre-relaxed by our DEM. FCC relaxes back to
    its lattice; a jittered BCC is multi-stable (docs/model/dem.md): from its lower-energy
    minimum (the one FIRE 2.0 finds) damped dynamics, with inertia, and the minimiser fall
    into different minima at the first step (23-40 % apart over four seeds), which is
    physics, not an error of either, so it cannot test the relaxation route."""
    from micro.relax import relax

    law = HertzLaw(E=200e9, nu=0.3)
    start = pk.jittered(pk.fcc(cells=2, diameter=D).scaled_to_alpha(1.30), 0.002 * D, seed=5)
    packing = relax(start, law, force_tol_rel=1e-10).packing
    prot = CompressionProtocol(alpha_min=1.26, steps=4, force_tol_rel=1e-7)
    ref = compress_lammps(packing, law, prot)
    damped = compress_lammps(packing, law, prot, pair="granular")
    assert "granular" in damped.provenance["pair_style"]
    assert damped.provenance["not_converged"] == []
    np.testing.assert_allclose(damped.pressure, ref.pressure, rtol=1e-6)
    np.testing.assert_allclose(damped.energy, ref.energy, rtol=1e-6)
    np.testing.assert_array_equal(damped.coordination, ref.coordination)


def test_two_ranks_equal_one_rank():
    """mpiexec -n 2 lmp on the same script: the same curve to 1e-9 relative (the same
    minimum; only the force summation order differs between 1 and 2 ranks).  250 spheres,
    a jittered compressed BCC pre-relaxed by our DEM so that LAMMPS' work (and the test
    time on a loaded 2-core machine, where 2 busy-polling ranks are slow) stays small."""
    from micro.relax import relax

    start = pk.jittered(pk.bcc(cells=5, diameter=D).scaled_to_alpha(1.40), 0.002 * D, seed=6)
    packing = relax(start, LAW, force_tol_rel=1e-11, max_iter=100_000).packing
    prot = CompressionProtocol(alpha_min=1.385, steps=1, force_tol_rel=1e-10)
    one = compress_lammps(packing, LAW, prot, ranks=1)
    two = compress_lammps(packing, LAW, prot, ranks=2)
    assert two.provenance["ranks"] == 2
    assert one.provenance["not_converged"] == [] and two.provenance["not_converged"] == []
    scale = np.max(np.abs(one.pressure))
    np.testing.assert_allclose(two.pressure, one.pressure, rtol=1e-9)
    np.testing.assert_allclose(two.stress, one.stress, rtol=1e-9, atol=1e-9 * scale)
    np.testing.assert_allclose(two.energy, one.energy, rtol=1e-9)
    np.testing.assert_array_equal(two.coordination, one.coordination)


def test_contact_pairs_count_bcc_neighbours():
    packing = pk.bcc(cells=3, diameter=D).scaled_to_alpha(1.3)
    pairs, overlap = contact_pairs(packing.positions, packing.radii, packing.cell)
    assert len(pairs) == 4 * packing.n and np.all(overlap > 0)


@pytest.mark.parametrize("kwargs, match", [
    ({"ranks": 0}, "ranks"),
    ({"pair": "tabel"}, "pair"),
    ({"pair": "granular"}, "HertzLaw"),
    ({"dmax_rel": 0.0}, "dmax_rel"),
])
def test_bad_input_raises_before_work(kwargs, match):
    with pytest.raises(ValueError, match=match):
        compress_lammps(pk.bcc(cells=1, diameter=D), LAW,
                        CompressionProtocol(alpha_min=1.3, steps=1), **kwargs)
