"""Packings: lattice distensions, validation, builders, I/O round trips."""

import math

import numpy as np
import pytest

from micro.packing import (
    Packing,
    bcc,
    binary,
    from_ase,
    jittered,
    lattice,
    random_packing,
    read_extxyz,
    read_lammps_data,
    write_extxyz,
    write_lammps_data,
)

D = 50e-6


def test_lattice_distensions_and_counts():
    p = bcc(3, D)
    assert p.n == 2 * 27
    assert p.alpha == pytest.approx(8 / (math.pi * math.sqrt(3)), rel=1e-13)
    assert p.alpha == pytest.approx(1.4702, abs=1e-4)
    assert p.packing_fraction == pytest.approx(0.6802, abs=1e-4)
    assert lattice("fcc", 2, D).alpha == pytest.approx(3 * math.sqrt(2) / math.pi, rel=1e-13)
    assert lattice("sc", (1, 2, 3), D).alpha == pytest.approx(6 / math.pi, rel=1e-13)
    assert lattice("fcc", 2, D).n == 32
    assert p.solid_volume == pytest.approx(p.n * math.pi * D**3 / 6)


def test_bcc_nearest_neighbours_touch():
    p = bcc(2, D)
    d = p.positions[None] - p.positions[:, None]
    d -= p.cell * np.round(d / p.cell)
    r = np.sqrt((d**2).sum(-1))
    r[np.arange(p.n), np.arange(p.n)] = np.inf
    assert r.min() == pytest.approx(D, rel=1e-13)
    assert np.all(np.sum(np.isclose(r, D, rtol=1e-12), axis=1) == 8)


def test_frozen_contiguous_and_validated():
    p = bcc(1, D)
    assert p.positions.flags.c_contiguous and p.positions.dtype == np.float64
    assert p.material.dtype == np.int64
    with pytest.raises(AttributeError):
        p.radii = None
    with pytest.raises(ValueError):
        p.positions[0, 0] = 1.0
    with pytest.raises(ValueError, match="radii"):
        Packing(p.positions, np.array([D / 2, 0.0]), p.cell)
    with pytest.raises(ValueError, match="radii"):
        Packing(p.positions, np.array([D / 2, -1.0]), p.cell)
    with pytest.raises(ValueError, match="positions"):
        Packing(p.positions + p.cell, p.radii, p.cell)
    with pytest.raises(ValueError, match="N = 0"):
        Packing(np.zeros((0, 3)), np.zeros(0), p.cell)
    with pytest.raises(ValueError, match="cell"):
        Packing(p.positions, p.radii, np.array([1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match="material"):
        Packing(p.positions, p.radii, p.cell, np.array([0, 2]), ("a", "b"))
    with pytest.raises(ValueError, match="kind"):
        lattice("hcp", 1, D)
    with pytest.raises(ValueError, match="diameter"):
        lattice("bcc", 1, -D)


def test_scaled_to_alpha_is_affine():
    p = bcc(2, D)
    q = p.scaled_to_alpha(1.1)
    assert q.alpha == pytest.approx(1.1, rel=1e-14)
    s = q.cell[0] / p.cell[0]
    assert np.allclose(np.mod(p.positions * s, q.cell), q.positions, atol=1e-12 * D)


def test_jittered_moves_within_amplitude():
    p = bcc(2, D)
    q = jittered(p, 0.01 * D, seed=3)
    d = q.positions - p.positions
    d -= p.cell * np.round(d / p.cell)
    assert np.max(np.abs(d)) <= 0.01 * D * (1 + 1e-12)
    assert np.max(np.abs(d)) > 0.005 * D
    assert np.array_equal(jittered(p, 0.01 * D, seed=3).positions, q.positions)


def test_random_packing_reaches_target_fraction_with_small_overlaps():
    p = random_packing(40, 0.5, D, seed=1)
    assert p.packing_fraction == pytest.approx(0.5, rel=1e-12)
    d = p.positions[None] - p.positions[:, None]
    d -= p.cell * np.round(d / p.cell)
    r = np.sqrt((d**2).sum(-1)) + np.eye(p.n) * 10 * D
    # below jamming the soft-sphere gas relaxes to (almost) no overlap
    assert (D - r).max() < 1e-3 * D
    q = random_packing(40, 0.5, D, seed=1, polydispersity=0.2)
    assert q.packing_fraction == pytest.approx(0.5, rel=1e-12)
    assert q.radii.std() > 0


def test_binary_volume_fraction():
    p = binary(60, 0.4, 0.3, D, seed=2)
    vol = p.radii**3
    frac = vol[p.material == 1].sum() / vol.sum()
    assert abs(frac - 0.3) <= 1.0 / 60 + 1e-12
    assert p.material_names == ("Ni", "Al")


def _same(a: Packing, b: Packing, tol=1e-15):
    assert np.allclose(a.positions, b.positions, rtol=0, atol=tol * D)
    assert np.allclose(a.radii, b.radii, rtol=1e-14)
    assert np.allclose(a.cell, b.cell, rtol=1e-14)
    assert np.array_equal(a.material, b.material)
    assert a.material_names == b.material_names


def test_io_round_trips(tmp_path):
    p = binary(20, 0.3, 0.5, D, seed=4)
    _same(from_ase(p.to_ase()), p)
    write_extxyz(p, tmp_path / "p.extxyz")
    _same(read_extxyz(tmp_path / "p.extxyz"), p, tol=1e-9)
    write_lammps_data(p, tmp_path / "p.data", density=(8900.0, 2700.0))
    _same(read_lammps_data(tmp_path / "p.data"), p)
    text = (tmp_path / "p.data").read_text()
    assert "Atoms # sphere" in text and "2 atom types" in text
    with pytest.raises(FileNotFoundError):
        read_extxyz(tmp_path / "missing.extxyz")
