"""Dense disordered packings without pre-stress: soft-sphere quench at the target fraction.

Protocol (docs/model/newton.md, "Dense packings"; O'Hern, Silbert, Liu & Nagel, Phys.
Rev. E 68, 011306, 2003, the "infinite-temperature quench" to a soft-sphere energy
minimum): radii drawn from the size distribution, the cubic cell set from the target
solid fraction phi, centres uniform at random; then the harmonic overlap energy
E = sum_c k delta_c^2 / 2 (micro.contact.LinearLaw) is minimised by FIRE
(:func:`micro.relax.fire_relax`).  Below the jamming fraction phi_J of the size
distribution (for this protocol) the minimum is E = 0: every overlap vanishes, and the
packing is at phi exactly with no pre-stress.  Above phi_J the energy stays positive and
the builder refuses (``ValueError``) rather than return a pre-stressed packing.

phi_J rises with size disparity: about 0.64 for equal spheres, higher for broad
polydispersity and for binary mixtures of very different sizes with few large ones.  The
specimen's 70 % (paper: Ni/Al, 30/70 by mass) needs such a mixture; measured values of
what reaches 0.70 are in docs/model/newton.md.

Builders return :class:`micro.packing.Packing`; they are reproducible by ``seed``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["NI_AL_DENSITIES", "QuenchReport", "quench", "binary_mixture",
           "dense_polydisperse", "volume_fractions_from_mass"]

#: densities [kg/m^3] of Ni and Al (paper Table 1 materials)
NI_AL_DENSITIES = (8900.0, 2700.0)


@dataclass(frozen=True)
class QuenchReport:
    """What :func:`quench` did: FIRE iterations; the largest overlap left by FIRE [m]
    and relative to the mean diameter, the pairs overlapping then and their energy [J]
    (k = 1 N/m), all removed by the radius scale; fraction_shift = 1 - scale^3 (relative
    drop of phi), packing_fraction the exact fraction returned."""

    iterations: int
    max_overlap: float
    max_overlap_rel: float
    contacts: int
    energy: float
    fraction_shift: float
    packing_fraction: float


def volume_fractions_from_mass(mass_fractions, densities) -> np.ndarray:
    """Volume fractions of the materials from mass fractions and densities [kg/m^3]."""
    w = np.asarray(mass_fractions, dtype=np.float64)
    rho = np.asarray(densities, dtype=np.float64)
    if w.shape != rho.shape or np.any(w < 0) or np.any(rho <= 0) or not w.sum() > 0:
        raise ValueError(f"mass_fractions = {w.tolist()} and densities = {rho.tolist()} "
                         "are out of range; allowed equal lengths, fractions >= 0 (not all "
                         "zero), densities > 0")
    v = w / rho
    return v / v.sum()


def _max_overlap(packing) -> tuple[float, int, float]:
    """(largest overlap [m], overlapping pairs, min_c r_c / (R_i + R_j) capped at 1)."""
    from micro.lammps import contact_pairs

    pairs, overlap = contact_pairs(packing.positions, packing.radii, packing.cell)
    if not overlap.size:
        return 0.0, 0, 1.0
    dsum = packing.radii[pairs[:, 0]] + packing.radii[pairs[:, 1]]
    scale = float(np.min((dsum - overlap) / dsum))
    return float(np.max(overlap)), int(overlap.size), min(scale, 1.0)


def quench(radii, packing_fraction: float, seed: int = 0, material=None,
           material_names=("solid",), overlap_tol_rel: float = 1e-6,
           max_iter: int = 200_000):
    """Random centres at ``packing_fraction`` in a cube, harmonic overlaps relaxed to zero.

    radii (N,) [m]; the cell edge is (sum 4/3 pi R^3 / phi)^(1/3).  FIRE minimises
    sum k delta^2/2 (k = 1 N/m) until the largest net force is below overlap_tol_rel x
    the mean diameter (k = 1: a force is an overlap); the overlaps left (balanced in
    cages, at most ~100 x that) are then removed exactly by scaling every radius by
    min_c r_c / (R_i + R_j) (all pairs, ``scipy.spatial.cKDTree``), which lowers phi by
    3 x the largest relative overlap: the packing returned has no overlap and
    ``packing_fraction`` to within QuenchReport.fraction_shift.  Returns (Packing,
    QuenchReport).  ValueError if the overlaps do not vanish (phi above this
    distribution's jamming fraction) or on bad input.
    """
    from micro.contact import LinearLaw
    from micro.packing import Packing
    from micro.relax import relax

    radii = np.ascontiguousarray(np.asarray(radii, dtype=np.float64).reshape(-1))
    n = radii.size
    if n < 2 or not np.all(np.isfinite(radii)) or np.any(radii <= 0):
        raise ValueError("radii are out of range; allowed at least 2 finite radii > 0 m")
    phi = float(packing_fraction)
    if not (math.isfinite(phi) and 0.0 < phi < 0.80):
        raise ValueError(f"packing_fraction = {phi} is out of range; allowed 0 < phi < 0.80")
    if not (0.0 < overlap_tol_rel < 1e-2):
        raise ValueError(f"overlap_tol_rel = {overlap_tol_rel} is out of range; allowed "
                         "0 < overlap_tol_rel < 1e-2")
    L = (4.0 / 3.0 * math.pi * float(np.sum(radii**3)) / phi) ** (1.0 / 3.0)
    if L < 2.0 * float(np.max(radii)):
        raise ValueError(f"n = {n} particles give a cell of {L} m, below the largest "
                         "diameter; allowed more particles")
    rng = np.random.default_rng(seed)
    cell = np.full(3, L)
    pos = rng.uniform(0.0, L, (n, 3))
    pos[pos >= L] = 0.0
    mat = np.zeros(n, np.int64) if material is None else np.asarray(material, np.int64)
    pk = Packing(pos, radii, cell, mat, tuple(material_names))
    d_mean = 2.0 * float(np.mean(radii))
    tol_abs = overlap_tol_rel * d_mean  # k = 1 N/m: force [N] = overlap [m]
    law = LinearLaw(k=1.0)
    res = relax(pk.replace(material=np.zeros(n, np.int64), material_names=("solid",)), law,
                force_tol_rel=1e-12, max_iter=max_iter, raise_on_fail=False,
                force_tol_abs=tol_abs)
    out = res.packing.replace(material=mat, material_names=tuple(material_names))
    worst, contacts, scale = _max_overlap(out)
    # a jammed state keeps overlaps ~ its force scale / k; an unjammed one ends with all
    # net forces ~ tol and overlaps of ~ 100 x that at most
    if not res.converged or worst > 1e3 * tol_abs:
        raise ValueError(
            f"packing_fraction = {phi} is out of range for this size distribution: the "
            f"soft-sphere quench jams (largest overlap {worst / d_mean:.2e} of the mean "
            f"diameter after {res.iterations} FIRE iterations, {contacts} contacts); "
            "allowed fractions below its jamming fraction (broaden the sizes, e.g. a "
            "larger size ratio)")
    out = out.replace(radii=out.radii * (scale * (1.0 - 1e-12)))
    report = QuenchReport(res.iterations, worst, worst / d_mean, contacts, res.energy,
                          float(1.0 - scale**3), out.packing_fraction)
    return out, report


def binary_mixture(n: int, packing_fraction: float = 0.70, size_ratio: float = 4.0,
                   diameter_large: float = 40e-6, mass_fractions=(0.30, 0.70),
                   densities=NI_AL_DENSITIES, materials=("Ni", "Al"), small: int = 0,
                   size_spread=(0.05, 0.3), seed: int = 0, overlap_tol_rel: float = 1e-6):
    """Binary mixture (default Ni/Al 30/70 by mass) quenched overlap-free at phi.

    Material ``small`` (default 0, Ni) has median diameter diameter_large / size_ratio,
    the other diameter_large [m]; diameters are lognormal about those medians with the
    log-std ``size_spread`` (one per material, clipped at 2 sigma).  Particle numbers
    follow the volume fractions of ``mass_fractions`` and ``densities`` (Ni/Al 30/70 by
    mass: 11.5 % Ni by volume), and the small material's radii are then scaled by one
    common factor so that the drawn volume fraction is exact (the median ratio moves by
    the sampling noise, about 1 %).  Returns (Packing, QuenchReport); ValueError if phi
    is above the mixture's jamming fraction (see :func:`quench`).  Measured: Ni/Al with
    size_ratio 4 and spreads (0.05, 0.3) reaches 0.70 (docs/model/newton.md).
    """
    if int(n) != n or n < 2:
        raise ValueError(f"n = {n} is out of range; allowed integer >= 2")
    if not (math.isfinite(size_ratio) and 1.0 <= size_ratio <= 20.0):
        raise ValueError(f"size_ratio = {size_ratio} is out of range; allowed 1..20")
    spread = np.broadcast_to(np.asarray(size_spread, dtype=np.float64), (2,)).copy()
    if not np.all((spread >= 0.0) & (spread <= 1.0)):
        raise ValueError(f"size_spread = {size_spread} is out of range; allowed 0..1 "
                         "(lognormal log-std per material)")
    if small not in (0, 1):
        raise ValueError(f"small = {small} is out of range; allowed 0 or 1")
    vf = volume_fractions_from_mass(mass_fractions, densities)
    if vf.size != 2 or len(materials) != 2:
        raise ValueError("binary_mixture needs two materials (mass_fractions, densities, "
                         "materials of length 2)")
    d = np.array([diameter_large, diameter_large], dtype=np.float64)
    d[small] = diameter_large / size_ratio
    # number fractions: N_m ~ vf_m / <d^3>_m, <d^3> = d^3 exp(9 sigma^2 / 2) (lognormal)
    w = vf / (d**3 * np.exp(4.5 * spread**2))
    counts = np.floor(int(n) * w / w.sum()).astype(np.int64)
    counts = np.maximum(counts, 1)
    counts[np.argmax(counts)] += int(n) - int(counts.sum())
    rng = np.random.default_rng(seed)
    mat = np.repeat(np.arange(2), counts)
    rng.shuffle(mat)
    z = np.clip(rng.standard_normal(int(n)), -2.0, 2.0)
    diam = d[mat] * np.exp(spread[mat] * z)
    vol = diam**3
    vs, vl = float(vol[mat == small].sum()), float(vol[mat != small].sum())
    c = (vf[small] * vl / ((1.0 - vf[small]) * vs)) ** (1.0 / 3.0)
    diam = np.where(mat == small, c * diam, diam)
    return quench(0.5 * diam, packing_fraction, seed=seed + 1, material=mat,
                  material_names=tuple(materials), overlap_tol_rel=overlap_tol_rel)


def dense_polydisperse(n: int, packing_fraction: float = 0.70, sigma: float = 0.5,
                       diameter: float = 20e-6, seed: int = 0,
                       overlap_tol_rel: float = 1e-6):
    """One material, lognormal diameters (median ``diameter`` [m], log-std ``sigma``,
    clipped at 3 sigma), quenched overlap-free at phi.  Returns (Packing, QuenchReport)."""
    if int(n) != n or n < 2:
        raise ValueError(f"n = {n} is out of range; allowed integer >= 2")
    if not (math.isfinite(sigma) and 0.0 <= sigma <= 1.0):
        raise ValueError(f"sigma = {sigma} is out of range; allowed 0..1")
    rng = np.random.default_rng(seed)
    z = np.clip(rng.standard_normal(int(n)), -3.0, 3.0)
    return quench(0.5 * diameter * np.exp(sigma * z), packing_fraction, seed=seed + 1,
                  overlap_tol_rel=overlap_tol_rel)
