"""Speed-accuracy trade of the particle knobs (used by ``benchmarks/tradeoffs.py``).

p(alpha) of BCC packings of equal spheres (similarity law kappa = 530 MPa, m = 3, the
paper's Section 5.1) compressed hydrostatically from first contact (alpha0 = 1.4702)
in ``steps`` equal steps (``micro.compress``). Error of a curve against a reference on
the same alphas: ``max_i |p_i - p_ref,i| / max_i p_ref,i``. References:

* perfect lattices: the closed form of the affinely compressed lattice
  (``micro.closed_form.lattice_pressure_closed_form``);
* disordered (jittered) lattices: the largest size / tightest relaxation tolerance run.

Wall times are those of ``compress`` after a warm-up call (numba compiled or loaded).
"""

from __future__ import annotations

import time

import numpy as np

from micro.compress import CompressionProtocol, compress
from micro.contact import SimilarityLaw
from micro.packing import bcc, jittered

DIAMETER = 50e-6
"""Particle diameter [m] (p(alpha) of a lattice does not depend on it)."""
LAW = SimilarityLaw(530e6, 3.0)
JITTER = 0.005
"""Jitter amplitude of the disordered packings, as a fraction of the diameter."""


def curve_error(p, p_ref) -> float:
    """max_i |p_i - p_ref,i| / max_i |p_ref,i| (same alphas)."""
    p, p_ref = np.asarray(p, float), np.asarray(p_ref, float)
    if p.shape != p_ref.shape:
        raise ValueError(f"curves differ in length ({p.size}, {p_ref.size})")
    return float(np.max(np.abs(p - p_ref)) / np.max(np.abs(p_ref)))


def packing_for(cells, disordered=False, seed=1):
    """A BCC packing of cells^3 conventional cells (2 cells^3 particles), jittered by
    JITTER x diameter when ``disordered``."""
    pk = bcc(int(cells), DIAMETER)
    return jittered(pk, JITTER * DIAMETER, seed) if disordered else pk


def timed_compress(packing, protocol, backend="numba"):
    """(curve, wall [s]) of one compression on ``backend`` ("numba" | "lammps")."""
    t0 = time.perf_counter()
    if backend == "lammps":
        from micro.lammps import compress_lammps

        curve = compress_lammps(packing, LAW, protocol)
    else:
        curve = compress(packing, LAW, protocol)
    return curve, time.perf_counter() - t0


def _warm_up():
    compress(bcc(1, DIAMETER), LAW, CompressionProtocol(alpha_min=1.4, steps=2))


def perfect_size_study(cells=(1, 2, 4, 8, 12, 16, 20), steps=10, alpha_min=1.1):
    """Perfect lattices of growing size against the closed form: rows of particles,
    error, wall time [s]."""
    from micro.closed_form import lattice_pressure_closed_form

    _warm_up()
    rows = []
    proto = CompressionProtocol(alpha_min=alpha_min, steps=steps)
    for c in cells:
        pk = packing_for(c)
        curve, wall = timed_compress(pk, proto)
        ref = lattice_pressure_closed_form("bcc", LAW, DIAMETER, curve.alpha)
        rows.append(dict(label=str(pk.n), particles=pk.n, err_p=curve_error(curve.pressure, ref),
                         wall_s=wall))
    return rows


def disordered_size_study(cells=(1, 2, 3, 4, 6), steps=6, alpha_min=1.2, tol=1e-4,
                          max_iter=100_000):
    """Jittered lattices of growing size; reference = the largest. Rows of particles,
    error, wall time [s], non-converged steps."""
    _warm_up()
    proto = CompressionProtocol(alpha_min=alpha_min, steps=steps, force_tol_rel=tol,
                                max_iter=max_iter)
    curves = []
    for c in cells:
        pk = packing_for(c, disordered=True)
        curve, wall = timed_compress(pk, proto)
        curves.append((pk.n, curve, wall))
    p_ref = curves[-1][1].pressure
    return [dict(label=str(n) + (" (reference)" if i == len(curves) - 1 else ""),
                 particles=n, err_p=curve_error(cv.pressure, p_ref), wall_s=wall,
                 not_converged=len(cv.provenance["not_converged"]))
            for i, (n, cv, wall) in enumerate(curves)]


def tolerance_study(tols=(1e-1, 1e-2, 1e-3, 1e-4, 1e-5), reference=1e-7, cells=4, steps=6,
                    alpha_min=1.2, max_iter=100_000):
    """Relaxation tolerance force_tol_rel on one jittered packing; reference = the
    tightest. Rows of tolerance, error, difference to the next tighter tolerance's
    curve, wall time [s], non-converged steps."""
    _warm_up()
    pk = packing_for(cells, disordered=True)
    out = []
    for tol in (*tols, reference):
        proto = CompressionProtocol(alpha_min=alpha_min, steps=steps, force_tol_rel=tol,
                                    max_iter=max_iter)
        curve, wall = timed_compress(pk, proto)
        out.append((tol, curve, wall))
    p_ref = out[-1][1].pressure
    return [dict(label=f"{tol:g}" + (" (reference)" if i == len(out) - 1 else ""),
                 err_p=curve_error(cv.pressure, p_ref), wall_s=wall,
                 diff_next=(curve_error(cv.pressure, out[i + 1][1].pressure)
                            if i + 1 < len(out) else None),
                 not_converged=len(cv.provenance["not_converged"]))
            for i, (tol, cv, wall) in enumerate(out)]


def lammps_vs_dem(cells=4, steps=6, alpha_min=1.2, tol=1e-4):
    """Our DEM and LAMMPS (pair lepton/sphere, FIRE minimize) on the same packings and
    protocol: a perfect lattice (error vs the closed form) and a jittered one (error
    vs each other, and of each against a tight-tolerance DEM run). Rows per case."""
    from micro.closed_form import lattice_pressure_closed_form
    from micro.lammps import lammps_available

    if not lammps_available():
        return []
    _warm_up()
    proto = CompressionProtocol(alpha_min=alpha_min, steps=steps, force_tol_rel=tol)
    tight = CompressionProtocol(alpha_min=alpha_min, steps=steps, force_tol_rel=1e-7)
    timed_compress(bcc(1, DIAMETER), CompressionProtocol(alpha_min=1.4, steps=1),
                   backend="lammps")  # import, load MPI
    rows = []
    for disordered in (False, True):
        pk = packing_for(cells, disordered=disordered)
        if disordered:
            ref_curve, _ = timed_compress(pk, tight)
            ref = ref_curve.pressure
        for backend in ("numba", "lammps"):
            curve, wall = timed_compress(pk, proto, backend=backend)
            if not disordered:
                ref = lattice_pressure_closed_form("bcc", LAW, DIAMETER, curve.alpha)
            rows.append(dict(label=f"{'jittered' if disordered else 'perfect'} {pk.n}, "
                                   f"{backend}", err_p=curve_error(curve.pressure, ref),
                             wall_s=wall, pressure=curve.pressure.copy()))
    return rows


def seed_spread(cells=4, seeds=(1, 2, 3, 4), steps=6, alpha_min=1.2, tol=1e-4,
                max_iter=100_000):
    """Spread of p(alpha) over jitter realisations of one size: the largest
    curve_error of any seed's curve against the mean curve, and the mean wall [s]."""
    _warm_up()
    proto = CompressionProtocol(alpha_min=alpha_min, steps=steps, force_tol_rel=tol,
                                max_iter=max_iter)
    curves, walls = [], []
    for s in seeds:
        curve, wall = timed_compress(packing_for(cells, disordered=True, seed=s), proto)
        curves.append(curve.pressure)
        walls.append(wall)
    mean = np.mean(curves, axis=0)
    return {"particles": 2 * int(cells) ** 3, "seeds": len(seeds),
            "spread": max(curve_error(c, mean) for c in curves), "wall_s": float(np.mean(walls))}
