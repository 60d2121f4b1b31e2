"""Quasi-static relaxation of a packing in a fixed periodic cell (FIRE).

FIRE (Bitzek, Koskinen, Gaehler, Moseler & Gumbsch, PRL 97, 170201, 2006), with the
semi-implicit Euler ordering of Guenole et al. (2020): unit masses (only the path to the
minimum matters), v += dt f; mix v towards f while the power P = f.v stays positive;
on P <= 0 stop (v = 0), halve dt and reset the mixing.  The time step is capped by the
current stiffest contact, dt <= 0.3 / sqrt(k_max) [s for unit mass], and a step moves a
particle by at most 1 % of the smallest radius.

Stopping rule: max_i |f_i| <= force_tol_rel * mean contact force |F_c| (a packing with
no contacts has no forces and is converged).  ``max_iter`` caps the iterations; a
non-converged result says so (``converged = False``) and ``relax`` raises unless told
``raise_on_fail=False``, in which case the caller records it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from micro.kernels import (
    INFO_CONTACTS,
    INFO_ENERGY,
    INFO_MAX_STIFF,
    INFO_OVERRANGE,
    INFO_SIZE,
    INFO_SUM_FORCE,
    contact_forces,
)

__all__ = ["RelaxResult", "relax", "evaluate", "check_initial_overlaps", "fire_relax"]


@njit(cache=True)
def _max_norm(f):
    m = 0.0
    for i in range(f.shape[0]):
        s = f[i, 0] * f[i, 0] + f[i, 1] * f[i, 1] + f[i, 2] * f[i, 2]
        if s > m:
            m = s
    return math.sqrt(m)


@njit(cache=True)
def fire_relax(positions, radii, cell, material, kind, params, force_tol_rel, force_tol_abs,
               max_iter, forces, stress, info):
    """FIRE minimisation of the contact energy at fixed cell; positions updated in place.

    Converged when max |f_i| <= max(force_tol_rel * mean contact force, force_tol_abs).
    Returns (iterations, converged (0/1), max |f_i| [N]); forces, stress, info hold the
    final state (as from :func:`micro.kernels.contact_forces`).  Stops early (converged
    = -1) if a force or position becomes non-finite.
    """
    n = positions.shape[0]
    v = np.zeros((n, 3))
    n_min = 5
    f_inc = 1.1
    f_dec = 0.5
    a_start = 0.1
    f_a = 0.99
    a = a_start
    n_pos = 0
    dmax = 0.01 * np.min(radii)
    dt = -1.0
    it = 0
    fmax = 0.0
    while True:
        contact_forces(positions, radii, cell, material, kind, params, forces, stress, info)
        fmax = _max_norm(forces)
        if not math.isfinite(fmax):
            return it, -1, fmax
        nc = info[INFO_CONTACTS]
        if nc == 0.0 or fmax <= max(force_tol_rel * info[INFO_SUM_FORCE] / nc, force_tol_abs):
            return it, 1, fmax
        if it >= max_iter:
            return it, 0, fmax
        kmax = info[INFO_MAX_STIFF]
        dt_max = 0.3 / math.sqrt(kmax) if kmax > 0.0 else 1.0
        if dt < 0.0:
            dt = 0.1 * dt_max
        if dt > dt_max:
            dt = dt_max
        # semi-implicit Euler velocity update
        for i in range(n):
            for k in range(3):
                v[i, k] += dt * forces[i, k]
        P = 0.0
        vn = 0.0
        fn = 0.0
        for i in range(n):
            for k in range(3):
                P += forces[i, k] * v[i, k]
                vn += v[i, k] * v[i, k]
                fn += forces[i, k] * forces[i, k]
        if P > 0.0:
            sc = a * math.sqrt(vn) / math.sqrt(fn) if fn > 0.0 else 0.0
            for i in range(n):
                for k in range(3):
                    v[i, k] = (1.0 - a) * v[i, k] + sc * forces[i, k]
            n_pos += 1
            if n_pos > n_min:
                dt = min(dt * f_inc, dt_max)
                a *= f_a
        else:
            n_pos = 0
            dt *= f_dec
            a = a_start
            for i in range(n):
                for k in range(3):
                    v[i, k] = 0.0
        # move, capped, wrapped
        for i in range(n):
            dx = dt * v[i, 0]
            dy = dt * v[i, 1]
            dz = dt * v[i, 2]
            d = math.sqrt(dx * dx + dy * dy + dz * dz)
            s = 1.0 if d <= dmax else dmax / d
            positions[i, 0] += s * dx
            positions[i, 1] += s * dy
            positions[i, 2] += s * dz
            for k in range(3):
                x = positions[i, k] % cell[k]
                if x >= cell[k]:
                    x = 0.0
                positions[i, k] = x
        it += 1


@dataclass(frozen=True)
class RelaxResult:
    """State after relaxation (SI): stress Voigt (6,) [Pa], energy [J], forces [N]."""

    packing: object
    converged: bool
    iterations: int
    max_force: float
    mean_contact_force: float
    energy: float
    stress: np.ndarray
    n_contacts: int
    coordination: float

    @property
    def pressure(self) -> float:
        """p = -tr(sigma)/3 [Pa], positive in compression."""
        return float(-(self.stress[0] + self.stress[1] + self.stress[2]) / 3.0)


def _arrays(packing, law):
    return (np.array(packing.positions), packing.radii, packing.cell, packing.material,
            int(law.kind), np.ascontiguousarray(law.params, dtype=np.float64))


def _check_law_materials(packing, law) -> None:
    nm = int(law.params[1])
    if int(np.max(packing.material)) >= nm:
        raise ValueError(f"packing uses material {int(np.max(packing.material))} but the law "
                         f"has parameters for {nm} material(s); allowed indices 0..{nm - 1}")


def check_cell(packing) -> None:
    """ValueError if a cell edge is shorter than the largest radius (self-overlap)."""
    rmax = float(np.max(packing.radii))
    if np.any(packing.cell < rmax):
        raise ValueError(f"cell = {packing.cell.tolist()} m is too small; allowed edges >= "
                         f"the largest radius {rmax} m (a particle would overlap its own "
                         "periodic image beyond any law's range)")


def evaluate(packing, law):
    """(forces (N,3) [N], stress (6,) [Pa], info (INFO_SIZE,)) of a packing, numba kernel."""
    _check_law_materials(packing, law)
    check_cell(packing)
    pos, rad, cell, mat, kind, params = _arrays(packing, law)
    forces = np.zeros((packing.n, 3))
    stress = np.zeros(6)
    info = np.zeros(INFO_SIZE)
    contact_forces(pos, rad, cell, mat, kind, params, forces, stress, info)
    return forces, stress, info


def check_initial_overlaps(packing, law) -> None:
    """ValueError if any contact overlaps beyond the law's range (delta > min(R_i, R_j))."""
    _, _, info = evaluate(packing, law)
    if info[INFO_OVERRANGE] > 0:
        raise ValueError(f"{int(info[INFO_OVERRANGE])} initial contact(s) overlap by more than "
                         "min(R_i, R_j); allowed overlaps delta <= min(R_i, R_j) (the contact "
                         "laws' range)")


def relax(packing, law, force_tol_rel: float = 1e-6, max_iter: int = 100_000,
          raise_on_fail: bool = True, force_tol_abs: float = 0.0) -> RelaxResult:
    """Relax ``packing`` (fixed cell) under ``law`` with FIRE; see the module docstring.

    ``force_tol_abs`` [N] is an absolute floor of the force tolerance (default 0); the
    compression driver sets it to force_tol_rel x 1e-3 x the largest mean contact force
    met so far, so that nearly unloaded packings (vanishing contact forces) converge.
    """
    if not (0.0 < force_tol_rel < 1.0):
        raise ValueError(f"force_tol_rel = {force_tol_rel} is out of range; allowed 0 < tol < 1")
    if int(max_iter) < 0:
        raise ValueError(f"max_iter = {max_iter} is out of range; allowed >= 0")
    _check_law_materials(packing, law)
    check_cell(packing)
    pos, rad, cell, mat, kind, params = _arrays(packing, law)
    forces = np.zeros((packing.n, 3))
    stress = np.zeros(6)
    info = np.zeros(INFO_SIZE)
    if not (force_tol_abs >= 0.0):
        raise ValueError(f"force_tol_abs = {force_tol_abs} N is out of range; allowed >= 0")
    it, status, fmax = fire_relax(pos, rad, cell, mat, kind, params, float(force_tol_rel),
                                  float(force_tol_abs), int(max_iter), forces, stress, info)
    if status < 0 or not np.all(np.isfinite(stress)):
        raise FloatingPointError(f"non-finite force or stress in relaxation at iteration {it} "
                                 f"(alpha = {packing.alpha:.6g})")
    nc = int(info[INFO_CONTACTS])
    mean_f = float(info[INFO_SUM_FORCE] / nc) if nc else 0.0
    if status == 0 and raise_on_fail:
        raise RuntimeError(f"FIRE did not converge in max_iter = {max_iter} iterations: "
                           f"max |f| = {fmax:.3e} N > {force_tol_rel:g} x mean contact force "
                           f"{mean_f:.3e} N (alpha = {packing.alpha:.6g})")
    return RelaxResult(packing.replace(positions=pos), bool(status == 1), int(it), float(fmax),
                       mean_f, float(info[INFO_ENERGY]), stress.copy(), nc,
                       2.0 * nc / packing.n)
