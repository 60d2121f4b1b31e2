"""Dense packings without pre-stress (micro/growth.py): fraction, overlaps, seed."""

from __future__ import annotations

import numpy as np
import pytest

from micro.growth import (
    binary_mixture,
    dense_polydisperse,
    quench,
    volume_fractions_from_mass,
)
from micro.lammps import contact_pairs


def test_ni_al_thirty_seventy_by_mass_is_eleven_and_a_half_percent_ni_by_volume():
    vf = volume_fractions_from_mass((0.30, 0.70), (8900.0, 2700.0))
    assert vf[0] == pytest.approx((0.30 / 8900) / (0.30 / 8900 + 0.70 / 2700), rel=1e-14)
    assert vf[0] == pytest.approx(0.1151, abs=1e-4)


def test_binary_ni_al_mixture_reaches_seventy_percent_without_overlap():
    p, rep = binary_mixture(300, 0.70, size_ratio=4.0, seed=3)
    # overlap-free after the radius scale; the fraction within its stated shift of 0.70
    pairs, overlap = contact_pairs(p.positions, p.radii, p.cell)
    assert overlap.size == 0
    assert rep.max_overlap_rel < 1e-3
    assert p.packing_fraction == pytest.approx(rep.packing_fraction, rel=1e-14)
    assert p.packing_fraction == pytest.approx(0.70 * (1.0 - rep.fraction_shift), rel=1e-9)
    assert 0.699 <= p.packing_fraction <= 0.70
    # Ni/Al 30/70 by mass, exactly, and the size ratio about 4
    vol = p.radii**3
    rho = np.where(p.material == 0, 8900.0, 2700.0)
    mass_ni = float(np.sum((rho * vol)[p.material == 0]) / np.sum(rho * vol))
    assert mass_ni == pytest.approx(0.30, rel=1e-9)
    ratio = np.median(p.radii[p.material == 1]) / np.median(p.radii[p.material == 0])
    assert 3.3 < ratio < 4.7
    assert p.material_names == ("Ni", "Al")


def test_the_same_seed_gives_the_same_packing_and_another_seed_another():
    a, _ = dense_polydisperse(60, 0.55, sigma=0.3, seed=5)
    b, _ = dense_polydisperse(60, 0.55, sigma=0.3, seed=5)
    c, _ = dense_polydisperse(60, 0.55, sigma=0.3, seed=6)
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.radii, b.radii)
    assert not np.array_equal(a.positions, c.positions)


def test_equal_spheres_above_random_close_packing_are_refused():
    # 0.70 is above the jamming fraction of equal spheres (about 0.64): no overlap-free
    # packing from this protocol, and the builder says so instead of returning a
    # pre-stressed one
    with pytest.raises(ValueError, match="jamming fraction"):
        quench(np.full(64, 1e-5), 0.70, seed=0, max_iter=20_000)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="packing_fraction"):
        quench(np.full(10, 1e-5), 0.9)
    with pytest.raises(ValueError, match="size_ratio"):
        binary_mixture(100, size_ratio=0.5)
    with pytest.raises(ValueError, match="mass_fractions"):
        volume_fractions_from_mass((0.3, -0.7), (1.0, 1.0))
