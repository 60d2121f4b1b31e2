"""Quasi-static relaxation of a packing in a fixed periodic cell (FIRE 2.0).

FIRE (Bitzek, Koskinen, Gaehler, Moseler & Gumbsch, PRL 97, 170201, 2006) in the FIRE 2.0
form of Guenole, Noehring, Vaid, Houlle, Xie, Prakash & Bitzek (Comput. Mater. Sci. 175,
109584, 2020): semi-implicit Euler, unit masses (only the path to the minimum matters),
the mixing v <- (1 - a) v + a |v| f/|f| while the power P = f.v stays positive, and on
P <= 0 a half step back, v = 0, dt halved and the mixing reset; N_delay = 20 steps
before dt grows (and no dt shrink in the first 20), a0 = 0.25 -- the defaults of LAMMPS
``min_style fire``. Time steps are set from the current stiffest contact k_max:
dt0 = 0.1 / sqrt(k_max), dt_max = 1 / sqrt(k_max) [s for unit mass]; a step moves no
particle by more than 4 % of the smallest radius (LAMMPS ``dmax`` 0.02 d_min).

Stopping rule: max_i |f_i| <= force_tol_rel * mean contact force |F_c| (a packing with
no contacts has no forces and is converged).  ``max_iter`` caps the iterations; a
non-converged result says so (``converged = False``) and ``relax`` raises unless told
``raise_on_fail=False``, in which case the caller records it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from micro.contact_kinds import KIND_SIMILARITY_PLASTIC
from micro.history import commit_history, empty_history, has_history, pair_list_with_history
from micro.jit import kernel
from micro.kernels import (
    INFO_CONTACTS,
    INFO_ENERGY,
    INFO_MAX_STIFF,
    INFO_OVERRANGE,
    INFO_SIZE,
    INFO_SUM_FORCE,
    contact_forces,
    pair_forces,
)

__all__ = ["RelaxResult", "relax", "evaluate", "check_initial_overlaps", "fire_relax",
           "fire_relax_reference", "force_floor"]


#: FIRE 2.0 parameters (Guenole et al. 2020, Table 1; the LAMMPS ``min_style fire`` defaults)
FIRE_N_DELAY = 20  # steps with P > 0 before dt may grow; no dt shrink in the first ones
FIRE_DT_GROW = 1.1
FIRE_DT_SHRINK = 0.5
FIRE_ALPHA0 = 0.25
FIRE_ALPHA_SHRINK = 0.99
FIRE_DT0 = 0.1  # initial dt x sqrt(k_max) [unit mass]
FIRE_DT_MAX = 1.0  # largest dt x sqrt(k_max) (LAMMPS tmax = 10 x the initial dt)
FIRE_DT_MIN = 0.002  # smallest dt x sqrt(k_max) (LAMMPS tmin = 0.02 x the initial dt)
FIRE_DMAX_REL = 0.04  # largest move per step / smallest radius (LAMMPS dmax 0.02 d_min)
NEIGHBOUR_SKIN_REL = 0.1  # Verlet skin / mean diameter (as micro.lammps' skin_rel)


@kernel
def _max_displacement2(positions, reference):
    """max_i |x_i - x_i^ref|^2 [m^2]."""
    m = 0.0
    for i in range(positions.shape[0]):
        dx = positions[i, 0] - reference[i, 0]
        dy = positions[i, 1] - reference[i, 1]
        dz = positions[i, 2] - reference[i, 2]
        m = max(m, dx * dx + dy * dy + dz * dz)
    return m


@kernel
def fire_relax(positions, radii, cell, material, kind, params, history, controls, forces,
               stress, info):
    """FIRE 2.0 minimisation of the contact energy at fixed cell; positions updated in place.

    ``controls = (force_tol_rel, force_tol_abs, max_iter, skin_rel)`` (skin_rel: the
    Verlet skin / mean diameter, NEIGHBOUR_SKIN_REL in :func:`relax`); ``history`` the committed
    :class:`micro.history.ContactHistory` (used by laws with history, whose force is then
    a function of the overlaps alone during the relaxation: a potential; ignored
    otherwise, pass :func:`micro.history.empty_history`).

    Guenole et al. (2020), Algorithm 2 with the semi-implicit Euler step, unit masses:
    with P = f . v (old v, new f),
      P > 0:  v <- (1 - a) (v + dt f) + a |v| f / |f|; after N_delay such steps in a row
              dt <- min(1.1 dt, dt_max), a <- 0.99 a;
      P <= 0: (after the first N_delay steps) dt <- max(dt / 2, dt_min), a <- a0;
              x <- x - dt v / 2 (half step back), v <- 0, forces re-evaluated;
      x <- x + dt v.
    dt0 = 0.1 / sqrt(k_max), dt_max = 1 / sqrt(k_max), dt_min = 0.002 / sqrt(k_max) with
    k_max the current stiffest contact [N/m]; the step dt is cut so that no particle
    moves by more than 0.04 R_min (estimated from the velocity before the step).
    Every force evaluation counts as one iteration.

    Neighbours: a Verlet pair list (:func:`micro.kernels.build_pairs`) with skin
    skin_rel x the mean diameter, rebuilt when some particle has moved by more
    than half the skin since the last build; positions are wrapped into the cell only
    at a rebuild and on return.

    Converged when max |f_i| <= max(force_tol_rel * mean contact force, force_tol_abs).
    Returns (iterations, converged (0/1), max |f_i| [N], history): forces, stress, info
    hold the final state (as from :func:`micro.kernels.contact_forces`); history is the
    one committed at the final state (:func:`micro.history.commit_history`; the input
    unchanged for laws without history).  Stops early (converged = -1, history
    unchanged) if a force or position becomes non-finite.
    """
    force_tol_rel, force_tol_abs, max_iter, skin_rel = controls
    with_history = kind == KIND_SIMILARITY_PLASTIC
    n = positions.shape[0]
    v = np.zeros((n, 3))
    a = FIRE_ALPHA0
    dmax = FIRE_DMAX_REL * np.min(radii)
    skin = skin_rel * 2.0 * np.mean(radii)
    half_skin2 = 0.25 * skin * skin
    _wrap(positions, cell)
    built = positions.copy()
    pairs = pair_list_with_history(positions, radii, cell, material, kind, params, skin,
                                   history)
    dt = -1.0
    it = 0
    last_negative = 0
    fresh = True  # v = 0: start (or restart after P <= 0) of a downhill run
    while True:
        if _max_displacement2(positions, built) > half_skin2:
            _wrap(positions, cell)
            built[:, :] = positions
            pairs = pair_list_with_history(positions, radii, cell, material, kind, params,
                                           skin, history)
        pair_forces(positions, radii, cell, material, kind, params, pairs, forces, stress, info)
        # one pass: max |f_i|^2, max |v_i|^2, P = f.v, |v|^2, |f|^2
        fmax2 = 0.0
        vmax2 = 0.0
        P = 0.0
        vn = 0.0
        fn = 0.0
        for i in range(n):
            f2 = forces[i, 0] * forces[i, 0] + forces[i, 1] * forces[i, 1] + \
                forces[i, 2] * forces[i, 2]
            v2 = v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2]
            P += forces[i, 0] * v[i, 0] + forces[i, 1] * v[i, 1] + forces[i, 2] * v[i, 2]
            fmax2 = max(fmax2, f2)
            vmax2 = max(vmax2, v2)
            vn += v2
            fn += f2
        fmax = math.sqrt(fmax2)
        if not math.isfinite(fmax):
            _wrap(positions, cell)
            return it, -1, fmax, history
        nc = info[INFO_CONTACTS]
        status = -2
        if nc == 0.0 or fmax <= max(force_tol_rel * info[INFO_SUM_FORCE] / nc, force_tol_abs):
            status = 1
        elif it >= max_iter:
            status = 0
        if status >= 0:
            out = history
            if with_history:  # before the wrap: the list's shifts refer to these positions
                out = commit_history(positions, radii, cell, pairs)
            _wrap(positions, cell)
            return it, status, fmax, out
        it += 1
        root_k = math.sqrt(info[INFO_MAX_STIFF])
        if dt < 0.0:
            dt = FIRE_DT0 / root_k
        dt = min(dt, FIRE_DT_MAX / root_k)
        mix = False
        if fresh:
            fresh = False
            last_negative = it
        elif P > 0.0:
            mix = True
            if it - last_negative > FIRE_N_DELAY:
                dt = min(dt * FIRE_DT_GROW, FIRE_DT_MAX / root_k)
                a *= FIRE_ALPHA_SHRINK
        else:
            last_negative = it
            if it > FIRE_N_DELAY:
                a = FIRE_ALPHA0
                dt = max(dt * FIRE_DT_SHRINK, FIRE_DT_MIN / root_k)
            # half step back, stop; the forces are re-evaluated at the new positions
            for i in range(n):
                for k in range(3):
                    positions[i, k] -= 0.5 * dt * v[i, k]
                    v[i, k] = 0.0
            fresh = True
            continue
        # step limited so that no particle moves more than dmax (speed before the step)
        vmax = math.sqrt(vmax2) if mix else dt * fmax
        dtv = dt if dt * vmax <= dmax else dmax / vmax
        c1 = 1.0 - a
        c2 = a * math.sqrt(vn / fn) if (mix and fn > 0.0) else 0.0
        for i in range(n):
            for k in range(3):
                vik = v[i, k] + dtv * forces[i, k]
                if mix:
                    vik = c1 * vik + c2 * forces[i, k]
                v[i, k] = vik
                positions[i, k] += dtv * vik


@kernel
def _wrap(positions, cell):
    """Centres back into [0, L) per axis (in place)."""
    for i in range(positions.shape[0]):
        for k in range(3):
            x = positions[i, k] % cell[k]
            if x >= cell[k]:
                x = 0.0
            positions[i, k] = x


def fire_relax_reference(positions, radii, cell, material, kind, params, history, controls,
                         forces, stress, info):
    """NumPy twin of :func:`fire_relax` (same signature, same algorithm, same results up
    to round-off), on the reference contact kernels (:mod:`micro.kernels_reference`,
    :mod:`micro.history_reference`: brute force over images, history matched per
    contact)."""
    from micro.history_reference import commit_history_reference, contact_forces_with_history

    force_tol_rel, force_tol_abs, max_iter, skin_rel = controls
    with_history = int(kind) == KIND_SIMILARITY_PLASTIC
    skin = skin_rel * 2.0 * float(np.mean(radii))

    def done(it, status, fmax):
        out = commit_history_reference(positions, radii, cell, history, skin) \
            if with_history and status >= 0 else history
        return it, status, fmax, out

    v = np.zeros_like(positions)
    a, dt, it, last_negative, fresh = FIRE_ALPHA0, -1.0, 0, 0, True
    dmax = FIRE_DMAX_REL * float(np.min(radii))
    while True:
        contact_forces_with_history(positions, radii, cell, material, kind, params, history,
                                    forces, stress, info)
        fmax = float(np.sqrt(np.max(np.sum(forces * forces, axis=1))))
        if not math.isfinite(fmax):
            return done(it, -1, fmax)
        nc = info[INFO_CONTACTS]
        if nc == 0.0 or fmax <= max(force_tol_rel * info[INFO_SUM_FORCE] / nc, force_tol_abs):
            return done(it, 1, fmax)
        if it >= max_iter:
            return done(it, 0, fmax)
        it += 1
        root_k = math.sqrt(info[INFO_MAX_STIFF])
        dt = min(FIRE_DT0 / root_k if dt < 0.0 else dt, FIRE_DT_MAX / root_k)
        power = float(np.sum(forces * v))
        mix = False
        if fresh:
            fresh, last_negative = False, it
        elif power > 0.0:
            mix = True
            if it - last_negative > FIRE_N_DELAY:
                dt = min(dt * FIRE_DT_GROW, FIRE_DT_MAX / root_k)
                a *= FIRE_ALPHA_SHRINK
        else:
            last_negative = it
            if it > FIRE_N_DELAY:
                a = FIRE_ALPHA0
                dt = max(dt * FIRE_DT_SHRINK, FIRE_DT_MIN / root_k)
            positions -= 0.5 * dt * v
            v[:] = 0.0
            _wrap_reference(positions, cell)
            fresh = True
            continue
        speed = np.sqrt(np.sum(v * v, axis=1)) if mix else dt * np.sqrt(
            np.sum(forces * forces, axis=1))
        vmax = float(np.max(speed))
        dtv = dt if dt * vmax <= dmax else dmax / vmax
        vn, fn = float(np.sum(v * v)), float(np.sum(forces * forces))
        v += dtv * forces
        if mix:
            v *= 1.0 - a
            v += (a * math.sqrt(vn / fn) if fn > 0.0 else 0.0) * forces
        positions += dtv * v
        _wrap_reference(positions, cell)


def _wrap_reference(positions, cell):
    wrapped = np.mod(positions, cell)
    wrapped[wrapped >= cell] = 0.0
    positions[:] = wrapped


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
    #: committed contact history at the final state (micro.history.ContactHistory)
    history: object = None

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


def force_floor(law, radii, force_tol_rel: float) -> float:
    """Absolute force tolerance floor [N]: force_tol_rel x the force of one contact of two
    mean-size spheres at overlap 1e-4 of the mean diameter.

    States with vanishing contact forces (a packing unloading towards p = 0, a jittered
    lattice at its touching alpha0 whose few contacts open) never meet a purely relative
    criterion, since max |f_i| shrinks with the mean contact force; below this floor a
    residual force counts as zero.  Both backends (ours and micro.lammps) use it.
    """
    d_mean = 2.0 * float(np.mean(radii))
    return float(force_tol_rel) * float(law.force(1e-4 * d_mean, 0.5 * d_mean, 0.5 * d_mean))


def check_solver(solver: str, law) -> None:
    """ValueError unless ``solver`` (:data:`SOLVERS`) can relax packings under ``law``:
    Newton needs a potential (a law without history)."""
    if solver not in SOLVERS:
        raise ValueError(f"solver = {solver!r} is out of range; allowed {', '.join(SOLVERS)}")
    if solver != "fire" and has_history(int(law.kind)):
        raise ValueError(f"solver = {solver!r} is out of range for the contact law "
                         f"{type(law).__name__} (it has history, not a potential); allowed "
                         "'fire'")


def relax(packing, law, force_tol_rel: float = 1e-6, max_iter: int = 100_000,
          raise_on_fail: bool = True, force_tol_abs: float = 0.0,
          history=None, solver: str = "fire") -> RelaxResult:
    """Relax ``packing`` (fixed cell) under ``law`` with FIRE; see the module docstring.

    ``history``: the committed contact history (:class:`micro.history.ContactHistory`,
    e.g. ``RelaxResult.history`` of the previous step) for a law with history; None is a
    virgin packing. The result carries the history committed at its final state.

    ``force_tol_abs`` [N] is an absolute floor of the force tolerance (default 0); the
    compression driver sets it to force_tol_rel x 1e-3 x the largest mean contact force
    met so far, so that nearly unloaded packings (vanishing contact forces) converge.
    ``solver="newton"``: the trust-region Newton solver of micro/newton.py instead (see
    :func:`_relax_newton`), FIRE as its fallback.
    """
    if solver != "fire":
        check_solver(solver, law)
        return _relax_newton(packing, law, force_tol_rel, max_iter, raise_on_fail,
                             force_tol_abs, solver)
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
    hist = empty_history() if history is None else history
    it, status, fmax, hist = fire_relax(pos, rad, cell, mat, kind, params, hist,
                                        (float(force_tol_rel), float(force_tol_abs),
                                         int(max_iter), NEIGHBOUR_SKIN_REL), forces,
                                        stress, info)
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
                       2.0 * nc / packing.n, hist)


# ---------------------------------------------------------------------- solver hook
SOLVERS = ("fire", "newton")
#: outer iterations allowed to the Newton solver (its ``max_iter``), whatever FIRE's is
NEWTON_MAX_ITER = 5000


def _relax_newton(packing, law, force_tol_rel, max_iter, raise_on_fail, force_tol_abs,
                  solver) -> RelaxResult:
    """relax(solver="newton"): micro.newton.newton_relax with FIRE as its fallback, the
    result as a RelaxResult (iterations: Newton's outer ones plus FIRE's)."""
    if int(max_iter) < 0:
        raise ValueError(f"max_iter = {max_iter} is out of range; allowed >= 0")
    from micro.newton import newton_relax

    res, rep = newton_relax(packing, law, force_tol_rel, min(int(max_iter), NEWTON_MAX_ITER),
                            force_tol_abs, fire=fire_relax)
    if not res.converged and raise_on_fail:
        raise RuntimeError(f"Newton (and FIRE after it) did not converge: {rep.reason}; "
                           f"max |f| = {res.max_force:.3e} N (alpha = {packing.alpha:.6g})")
    return RelaxResult(res.packing, res.converged, res.iterations, res.max_force,
                       res.mean_contact_force, res.energy, res.stress, res.n_contacts,
                       res.coordination, empty_history())
