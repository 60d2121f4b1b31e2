"""Quasi-static relaxation by a trust-region Newton method (Steihaug-Toint truncated CG).

Minimises the elastic contact energy E(x) of a packing at fixed cell, like FIRE
(:mod:`micro.relax`), with the same stopping rule (max_i |f_i| <= max(force_tol_rel x
mean contact force, force_tol_abs)), but on the analytic Hessian
(:mod:`micro.hessian`, Hessian-vector products over the contact list) and a
preconditioner (pyamg smoothed aggregation or 3x3 block Jacobi on the normal
stiffness sum_c k n n^T).  Per outer iteration (docs/model/newton.md):

1. the model m(s) = g.s + s.H s / 2 is minimised inside the trust region
   ||s||_M <= Delta by preconditioned CG (Steihaug-Toint): CG stops at the boundary
   when it meets negative curvature p.H p <= 0 or leaves the region, otherwise when the
   residual has dropped by the forcing factor eta;
2. the step is cut so that no particle moves more than ``max_move_rel`` R_min;
3. rho = (E(x) - E(x + s)) / (-m(s)), the energy change summed per contact without
   cancellation (:func:`micro.newton_kernels.energy_change`); accepted if rho > 1e-4,
   Delta shrunk (rho < 1/4) or grown (rho > 3/4 on the boundary);
4. the uniform translations (three zero modes of a periodic packing) are projected
   out of every preconditioned residual.

At force convergence the smallest eigenvalue of H restricted to the non-rattlers
(particles kept after removing, repeatedly, those with fewer than 4 contacts) is
computed by LOBPCG (scipy) with the translations as constraints; if it is negative
beyond round-off the state is a saddle: the solver steps along that eigenvector
(line search on E) and continues.  If Newton stalls, runs out of iterations or cannot
prove a minimum, FIRE (:func:`micro.relax.fire_relax`, passed in as ``fire``) takes over
from the best state (``fell_back`` in the report); ``micro.relax.relax(...,
solver="newton")`` is the usual entry point and passes it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from micro.hessian import (
    PairList,
    block_solve,
    elastic_contacts,
    empty_contacts,
    hessian_block_diagonal,
    hessian_matrix,
    hessian_vector,
    law_of,
    particles_of,
)
from micro.history import empty_history
from micro.kernels import INFO_CONTACTS, INFO_ENERGY, INFO_SIZE, INFO_SUM_FORCE, pair_list
from micro.newton_kernels import energy_change, lanczos, lanczos_start, steihaug_cg

_CG_STATUS = ("converged", "negative curvature", "boundary", "max_iter")

__all__ = ["NewtonOptions", "NewtonReport", "NewtonResult", "newton_relax", "steihaug_pcg", "rattlers",
           "PRECONDITIONERS"]

PRECONDITIONERS = ("amg", "jacobi", "none")
#: particles with fewer contacts than this (d + 1 in 3D), removed repeatedly, are rattlers
MIN_CONTACTS_STABLE = 4
#: largest number of degrees of freedom diagonalised densely by smallest_eigenvalue
DENSE_EIGEN_DOF = 1500
#: acceptance threshold of the trust-region ratio rho
RHO_ACCEPT = 1e-4
#: the trust radius shrinks (to a quarter of the step) below RHO_SHRINK and doubles above
#: RHO_GROW when the step ended on the boundary (Nocedal & Wright, Alg. 4.1)
RHO_SHRINK = 0.25
RHO_GROW = 0.75


@dataclass(frozen=True)
class NewtonOptions:
    """Settings of :func:`newton_relax` (defaults measured in docs/model/newton.md).

    preconditioner : "none" (CG on H, the trust region in the Euclidean norm: the
                     default, see docs/model/newton.md "Preconditioners" for why),
                     "jacobi" (3x3 blocks) or "amg" (pyamg smoothed aggregation,
                     V-cycle), both on sum_c |K_c| + shift_rel x its mean diagonal
    eta_max        : largest CG forcing factor (||r|| <= eta ||g||)
    max_cg         : CG iterations per outer iteration
    max_move_rel   : largest particle move per step / smallest radius
    shift_rel      : diagonal shift of the preconditioner's matrix / its mean diagonal
    check_eigenvalue : prove the minimum at convergence (LOBPCG on the non-rattlers)
    eig_tol_rel    : an eigenvalue below -eig_tol_rel x the mean contact stiffness is
                     an instability (above it: round-off / the solver's accuracy)
    max_escapes    : saddle escapes allowed before giving up (FIRE fallback)
    fallback       : run FIRE when Newton fails (else return not converged)
    fire_tol_rel   : if > 0, FIRE first relaxes to max |f_i| <= fire_tol_rel x mean
                     contact force (it picks the basin, docs/model/newton.md "Which
                     minimum"), Newton converges from there
    """

    preconditioner: str = "none"
    eta_max: float = 0.1
    max_cg: int = 2000
    max_move_rel: float = 0.2
    shift_rel: float = 1e-6
    check_eigenvalue: bool = True
    eig_tol_rel: float = 1e-7
    max_escapes: int = 20
    fallback: bool = True
    fire_tol_rel: float = 0.0

    def __post_init__(self) -> None:
        if not (0.0 <= float(self.fire_tol_rel) < 1.0):
            raise ValueError(f"fire_tol_rel = {self.fire_tol_rel} is out of range; allowed "
                             "0 <= fire_tol_rel < 1")
        if self.preconditioner not in PRECONDITIONERS:
            raise ValueError(f"preconditioner = {self.preconditioner!r} is out of range; "
                             f"allowed {PRECONDITIONERS}")
        for name, lo, hi in (("eta_max", 0.0, 1.0), ("max_move_rel", 0.0, 1.0),
                             ("shift_rel", 0.0, 1.0), ("eig_tol_rel", 0.0, 1.0)):
            v = float(getattr(self, name))
            if not (lo < v < hi):
                raise ValueError(f"{name} = {v} is out of range; allowed {lo} < {name} < {hi}")
        for name in ("max_cg", "max_escapes"):
            v = getattr(self, name)
            if int(v) != v or int(v) < 1:
                raise ValueError(f"{name} = {v} is out of range; allowed integer >= 1")


@dataclass
class NewtonReport:
    """What :func:`newton_relax` did: counts, the eigenvalue check, the fallback.

    iterations: outer (trust-region) iterations; cg_iterations / hessian_products: CG
    steps and H v products in all; energy_evaluations: trial steps evaluated;
    preconditioner_setups; escapes: saddle escapes along a negative eigenvector;
    lambda_min [N/m]: smallest eigenvalue of H on the non-rattlers at the end (nan if
    not checked), lambda_scale [N/m]: the mean contact stiffness it is compared with,
    lambda_residual [N/m] / lambda_iterations: Lanczos' residual estimate and steps;
    minimum_proven: lambda_min > 0 with a residual below lambda_min / 2 (otherwise no
    negative eigenvalue was found within the Lanczos budget, reported in ``reason``);
    rattlers: particles excluded; fell_back / fire_iterations: FIRE took over;
    fire_pre_iterations: FIRE's iterations before Newton (``fire_tol_rel``);
    reason: why Newton stopped; seconds: CPU time per phase.
    """

    iterations: int = 0
    cg_iterations: int = 0
    hessian_products: int = 0
    energy_evaluations: int = 0
    preconditioner_setups: int = 0
    list_builds: int = 0
    escapes: int = 0
    lambda_min: float = math.nan
    lambda_scale: float = math.nan
    lambda_residual: float = math.nan
    lambda_iterations: int = 0
    minimum_proven: bool = False
    rattlers: int = 0
    fell_back: bool = False
    fire_iterations: int = 0
    fire_pre_iterations: int = 0
    reason: str = ""
    seconds: dict = field(default_factory=dict)

    def add_time(self, key: str, t0: float) -> None:
        self.seconds[key] = self.seconds.get(key, 0.0) + time.process_time() - t0


# ---------------------------------------------------------------------- linear algebra
def _project(v: np.ndarray) -> np.ndarray:
    """v (N, 3) minus its mean per component: the uniform translations projected out."""
    v -= v.mean(axis=0)
    return v


def steihaug_pcg(hv, g, precond, radius, rtol, atol_inf, max_iter):
    """Steihaug-Toint truncated preconditioned CG for min g.s + s.H s/2, ||s||_M <= radius.

    hv(p) -> H p, precond(r) -> z = M^{-1} r on (N, 3) arrays; the M-norm of the iterate
    by the recurrences of Conn, Gould & Toint (Trust-Region Methods, 2000, Sec. 7.5.1):
    s_{k+1}.M p_{k+1} = beta (s_k.M p_k + alpha p_k.M p_k), p_{k+1}.M p_{k+1} =
    r_{k+1}.z_{k+1} + beta^2 p_k.M p_k.  Stops when ||r|| <= rtol ||g|| or
    max_i |r_i| <= atol_inf (converged), on negative curvature or at the boundary (the
    step then ends on ||s||_M = radius), or after max_iter.  Returns
    (s, H s, iterations, status, ||s||_M) with status "converged", "negative
    curvature", "boundary" or "max_iter".
    """
    s = np.zeros_like(g)
    hs = np.zeros_like(g)
    r = g.copy()
    z = precond(r)
    p = -z
    rz = float(np.vdot(r, z))
    g_norm = math.sqrt(float(np.vdot(g, g)))
    sms, smp, pmp = 0.0, 0.0, rz
    r2 = radius * radius
    for k in range(1, max_iter + 1):
        hp = hv(p)
        kappa = float(np.vdot(p, hp))
        alpha = rz / kappa if kappa > 0.0 else math.inf
        if kappa <= 0.0 or sms + 2.0 * alpha * smp + alpha * alpha * pmp >= r2:
            # to the boundary: the positive root of ||s + sigma p||_M = radius
            disc = max(smp * smp + pmp * (r2 - sms), 0.0)
            sigma = (-smp + math.sqrt(disc)) / pmp if pmp > 0.0 else 0.0
            s += sigma * p
            hs += sigma * hp
            return s, hs, k, "negative curvature" if kappa <= 0.0 else "boundary", radius
        s += alpha * p
        hs += alpha * hp
        sms += 2.0 * alpha * smp + alpha * alpha * pmp
        r += alpha * hp
        if (math.sqrt(float(np.vdot(r, r))) <= rtol * g_norm
                or float(np.max(np.einsum("ij,ij->i", r, r))) <= atol_inf * atol_inf):
            return s, hs, k, "converged", math.sqrt(sms)
        z = precond(r)
        rz_new = float(np.vdot(r, z))
        beta = rz_new / rz
        rz = rz_new
        p = -z + beta * p
        smp = beta * (smp + alpha * pmp)
        pmp = rz + beta * beta * pmp
    return s, hs, max_iter, "max_iter", math.sqrt(sms)


def rattlers(contacts, n: int, min_contacts: int = MIN_CONTACTS_STABLE) -> np.ndarray:
    """Boolean (n,) mask of rattlers: particles left with fewer than ``min_contacts``
    contacts after removing such particles repeatedly (self-image contacts ignored)."""
    nc = int(contacts.count[0])
    ci, cj = contacts.i[:nc], contacts.j[:nc]
    keep = ci != cj
    ci, cj = ci[keep], cj[keep]
    out = np.zeros(n, bool)
    while True:
        live = ~out[ci] & ~out[cj]
        z = np.bincount(ci[live], minlength=n) + np.bincount(cj[live], minlength=n)
        new = (z < min_contacts) & ~out
        if not np.any(new):
            return out
        out |= new


def _translation_modes(n: int) -> np.ndarray:
    B = np.zeros((3 * n, 3))
    for a in range(3):
        B[a::3, a] = 1.0
    return B


class _Preconditioner:
    """z = M^{-1} r, then translations projected out.

    M = sum_c |K_c| + shift I with |K_c| = k n n^T + t (I - n n^T) (the contact block
    with its tangential curvature -t made positive: symmetric positive semi-definite,
    stiff in every direction a contact constrains, Eq. N7); shift = shift_rel x the mean
    diagonal only regularises particles without contacts (their residual is zero).
    """

    def __init__(self, kind: str, contacts, n: int, shift_rel: float):
        blocks = np.zeros((n, 3, 3))
        hessian_block_diagonal(contacts, -1.0, blocks)
        diag = np.einsum("iaa->i", blocks)
        mean_diag = float(np.mean(diag)) / 3.0 if np.any(diag > 0) else 1.0
        shift = shift_rel * mean_diag
        self.kind = kind
        self.n = n
        if kind == "amg":
            import pyamg
            import scipy.sparse as sp

            Hn = hessian_matrix(contacts, n, tangential=-1.0)
            M = (Hn.tocsr() + shift * sp.identity(3 * n, format="csr")).tobsr(
                blocksize=(3, 3))
            self.ml = pyamg.smoothed_aggregation_solver(M, B=_translation_modes(n),
                                                        max_coarse=500)
            self.op = self.ml.aspreconditioner(cycle="V")
        elif kind == "jacobi":
            self.inv = np.linalg.inv(blocks + shift * np.eye(3)[None])
        else:
            self.inv = np.broadcast_to(np.eye(3) / mean_diag, (n, 3, 3)).copy()
        self.scale = 1.0 / mean_diag

    def __call__(self, r: np.ndarray) -> np.ndarray:
        if self.kind == "amg":
            z = self.op @ r.reshape(-1)
            z = z.reshape(-1, 3)
        elif self.kind == "jacobi":
            z = np.empty_like(r)
            block_solve(self.inv, r, z)
        else:
            z = r * self.scale
        return _project(z)


# ---------------------------------------------------------------------- state
class _State:
    """Positions, the pair list (rebuilt on demand) and the contact state at x."""

    def __init__(self, packing, law, skin: float, report: NewtonReport):
        self.packing = packing
        self.law = law_of(law)
        self.x = np.array(packing.positions)
        self.skin = skin
        self.report = report
        self.forces = np.zeros((packing.n, 3))
        self.stress = np.zeros(6)
        self.info = np.zeros(INFO_SIZE)
        self._build()
        self.evaluate()

    def _build(self) -> None:
        cell = self.packing.cell
        x = np.mod(self.x, cell)
        x[x >= cell] = 0.0
        self.x = np.ascontiguousarray(x)
        self.built = self.x.copy()
        pi, pj, sh, npairs = pair_list(self.x, self.packing.radii, cell, self.skin)[:4]
        self.pairs = PairList(pi, pj, sh, np.array([npairs], np.int64))
        self.contacts = empty_contacts(npairs)
        self.report.list_builds += 1

    def _max_move2(self, y) -> float:
        d = y - self.built
        return float(np.max(np.einsum("ij,ij->i", d, d)))

    def ensure_valid(self, step: np.ndarray) -> None:
        """A list valid at x and at x + step (rebuilt at x if needed; |step| < skin/2)."""
        if self._max_move2(self.x + step) >= 0.25 * self.skin * self.skin:
            self._build()

    def evaluate(self) -> None:
        elastic_contacts(particles_of(self.packing, self.x), self.law, self.pairs,
                         self.contacts, self.forces, self.stress, self.info)

    def energy_change(self, step: np.ndarray) -> float:
        self.ensure_valid(step)
        return energy_change(particles_of(self.packing, self.x), self.law, self.pairs, step)

    def move(self, step: np.ndarray) -> None:
        self.x = self.x + step
        if self._max_move2(self.x) >= 0.25 * self.skin * self.skin:
            self._build()
        self.evaluate()

    @property
    def energy(self) -> float:
        return float(self.info[INFO_ENERGY])

    def force_tolerance(self, tol_rel: float, tol_abs: float) -> float:
        nc = self.info[INFO_CONTACTS]
        return max(tol_rel * self.info[INFO_SUM_FORCE] / nc, tol_abs) if nc else math.inf

    def max_force(self) -> float:
        return math.sqrt(float(np.max(np.einsum("ij,ij->i", self.forces, self.forces))))

    def hv(self, v: np.ndarray) -> np.ndarray:
        out = np.empty_like(v)
        hessian_vector(self.contacts, v, out)
        self.report.hessian_products += 1
        return out


# ---------------------------------------------------------------------- eigenvalue check
def smallest_eigenvalue(contacts, n: int, negative_tol: float, max_steps: int = 2000,
                        first_steps: int = 100, seed: int = 0,
                        dense_dof: int | None = None):
    """(theta [N/m], direction (n, 3), rattler mask, residual [N/m], Lanczos steps): the
    smallest eigenvalue of H on the non-rattlers, to the accuracy that decides its sign.

    Lanczos (:func:`micro.newton_kernels.lanczos`, numba) on H restricted to the
    non-rattlers with their uniform translations projected out, from a random start
    (``seed``), continued (100, 200, 400, ... steps) until the sign is decided or
    ``max_steps``: the smallest Ritz value theta bounds lambda_min from above, so
    theta < -negative_tol shows a saddle; theta > 0 with the residual estimate
    beta_m |y_m| < theta / 2 (an eigenvalue within that distance of theta) accepts a
    minimum.  On a saddle a second run from the same start builds the Ritz vector
    (the escape direction); otherwise the direction is zero.  Up to DENSE_EIGEN_DOF
    degrees of freedom (or ``dense_dof``) the restricted H is diagonalised densely
    instead (exact; the residual is then 0).  theta = +inf when fewer than two particles are not rattlers.
    """
    from scipy.linalg import eigh, eigh_tridiagonal, null_space

    ratt = rattlers(contacts, n)
    keep = np.flatnonzero(~ratt)
    if keep.size < 2 or int(contacts.count[0]) == 0:
        return math.inf, np.zeros((n, 3)), ratt, 0.0, 0
    if 3 * keep.size <= (DENSE_EIGEN_DOF if dense_dof is None else dense_dof):
        dof = (3 * keep[:, None] + np.arange(3)[None, :]).reshape(-1)
        Hs = hessian_matrix(contacts, n).toarray()[np.ix_(dof, dof)]
        Q = null_space(_translation_modes(keep.size).T)
        lam, y = eigh(Q.T @ Hs @ Q, subset_by_index=(0, 0))
        out = np.zeros((n, 3))
        out[keep] = (Q @ y[:, 0]).reshape(-1, 3)
        return float(lam[0]), out, ratt, 0.0, 0
    mask = (~ratt).astype(np.uint8)
    m_max = int(min(max_steps, 3 * int(np.sum(~ratt)) - 3))
    alpha, beta = np.zeros(m_max), np.zeros(m_max)
    work = np.zeros((3, n, 3))
    out = np.zeros((n, 3))
    start = np.random.default_rng(seed).standard_normal((n, 3))
    lanczos_start(mask, start, work)
    zero = np.zeros(m_max)
    k, target = 0, min(first_steps, m_max)
    while True:
        k = lanczos(contacts, mask, alpha, beta, k, target, zero, out, work)
        lam, y = eigh_tridiagonal(alpha[:k], beta[:k - 1], select="i", select_range=(0, 0))
        theta, resid = float(lam[0]), float(abs(beta[k - 1] * y[-1, 0]))
        if (theta < -negative_tol or (theta > 0.0 and resid < 0.5 * theta)
                or k < target or k >= m_max):
            break
        target = min(2 * target, m_max)
    if theta >= -negative_tol:
        return theta, out, ratt, resid, k
    coef = np.zeros(m_max)
    coef[:k] = y[:, 0]
    lanczos_start(mask, start, work)
    lanczos(contacts, mask, np.zeros(m_max), np.zeros(m_max), 0, k, coef, out, work)
    return theta, out, ratt, resid, k


def _escape(state: _State, direction: np.ndarray, max_move: float, report) -> bool:
    """A small step off a saddle along +-direction (a negative-curvature eigenvector).

    Amplitudes (largest particle move) 1e-4, 2e-4, ... x max_move on both sides; the
    first at which either side lowers E by more than 1e-12 |E| (the round-off of E) is
    taken, on the lower side; the trust-region iterations then follow the descent
    from there (a jump to the line minimum along the eigenvector would skip the
    minima near the saddle, docs/model/newton.md "Which minimum").  True if E dropped.
    """
    dmax = math.sqrt(float(np.max(np.einsum("ij,ij->i", direction, direction))))
    if dmax == 0.0:
        return False
    threshold = 1e-12 * abs(state.energy)
    a = 1e-4 * max_move / dmax
    while a * dmax <= max_move:
        trials = []
        for sign in (1.0, -1.0):
            step = sign * a * direction
            trials.append((state.energy_change(step), sign))
            report.energy_evaluations += 1
        dE, sign = min(trials)
        if dE < -threshold:
            state.move(sign * a * direction)
            return True
        a *= 2.0
    return False


# ---------------------------------------------------------------------- driver
@dataclass(frozen=True)
class NewtonResult:
    """State after :func:`newton_relax` (SI), the fields of micro.relax.RelaxResult:
    packing, converged, iterations, max_force [N], mean_contact_force [N], energy [J],
    stress (6,) Voigt [Pa], n_contacts, coordination."""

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


def _check_input(packing, law) -> None:
    nm = int(law.params[1])
    if int(np.max(packing.material)) >= nm:
        raise ValueError(f"packing uses material {int(np.max(packing.material))} but the law "
                         f"has parameters for {nm} material(s); allowed indices 0..{nm - 1}")
    rmax = float(np.max(packing.radii))
    if np.any(packing.cell < rmax):
        raise ValueError(f"cell = {packing.cell.tolist()} m is too small; allowed edges >= "
                         f"the largest radius {rmax} m")


FIRE_SKIN_REL = 0.1
"""The Verlet skin / mean diameter of the FIRE fallback (micro.relax.NEIGHBOUR_SKIN_REL,
which a test keeps equal: this module may not import micro.relax)."""


def _fire(fire, packing, law, positions, tol_rel, tol_abs):
    """Run ``fire`` (micro.relax.fire_relax's signature) in place; its iterations, status."""
    it, status, _, _ = fire(positions, packing.radii, packing.cell, packing.material,
                            int(law.kind), np.ascontiguousarray(law.params), empty_history(),
                            (float(tol_rel), float(tol_abs), 200_000, FIRE_SKIN_REL),
                            np.zeros((packing.n, 3)), np.zeros(6), np.zeros(INFO_SIZE))
    return int(it), int(status)


def newton_relax(packing, law, force_tol_rel: float = 1e-6, max_iter: int = 1000,
                 force_tol_abs: float = 0.0, options: NewtonOptions | None = None,
                 fire=None, trace=None):
    """Relax ``packing`` (fixed cell) under ``law`` by trust-region Newton; see the module.

    Returns ``(NewtonResult, NewtonReport)``; ``iterations`` counts outer Newton
    iterations (plus FIRE's).  ``max_iter`` caps the outer iterations.  ``fire``: the
    FIRE kernel for the fallback and the optional pre-relaxation (the signature of
    :func:`micro.relax.fire_relax`, passed in so that this module does not import
    micro.relax, whose ``relax(solver="newton")`` imports this one); without it Newton
    returns ``converged = False`` where it would fall back.  ``trace``: called with a
    dict after every outer iteration (iteration, max_force [N], tolerance [N], energy
    [J], radius, rho, cg steps and status, step cut tau, accepted) and after every
    eigenvalue check (event "eigenvalue"): a per-iteration log for diagnosis.
    ValueError on bad input.
    """
    opts = options if options is not None else NewtonOptions()
    if not (0.0 < force_tol_rel < 1.0):
        raise ValueError(f"force_tol_rel = {force_tol_rel} is out of range; allowed 0 < tol < 1")
    if int(max_iter) != max_iter or int(max_iter) < 0:
        raise ValueError(f"max_iter = {max_iter} is out of range; allowed integer >= 0")
    if not (force_tol_abs >= 0.0):
        raise ValueError(f"force_tol_abs = {force_tol_abs} N is out of range; allowed >= 0")
    _check_input(packing, law)
    report = NewtonReport()
    t_all = time.process_time()
    if opts.fire_tol_rel > max(force_tol_rel, 0.0) and fire is not None:
        t0 = time.process_time()
        pos = np.array(packing.positions)
        report.fire_pre_iterations, _ = _fire(fire, packing, law, pos, opts.fire_tol_rel,
                                              force_tol_abs)
        report.add_time("fire_pre", t0)
        packing = packing.replace(positions=pos)
    r_min = float(np.min(packing.radii))
    max_move = opts.max_move_rel * r_min
    skin = max(0.2 * float(np.mean(packing.radii)), 2.5 * max_move)
    state = _State(packing, law, skin, report)
    n = packing.n
    work = np.empty((4, n, 3))
    fixed = None
    radius = None
    precond = None
    g_first = None
    converged = False
    while True:
        ftol = state.force_tolerance(force_tol_rel, force_tol_abs)
        fmax = state.max_force()
        if not math.isfinite(fmax):
            report.reason = "non-finite force"
            break
        if fmax <= ftol:
            if not opts.check_eigenvalue or state.info[INFO_CONTACTS] == 0:
                converged = True
                report.reason = "force tolerance"
                break
            t0 = time.process_time()
            nc = int(state.contacts.count[0])
            k_mean = float(np.mean(state.contacts.stiffness[:nc]))
            lam, vec, ratt, lam_res, lam_it = smallest_eigenvalue(
                state.contacts, n, opts.eig_tol_rel * k_mean)
            report.add_time("eigenvalue", t0)
            report.lambda_min, report.lambda_scale = lam, k_mean
            report.lambda_residual, report.lambda_iterations = lam_res, lam_it
            report.rattlers = int(np.sum(ratt))
            if trace is not None:
                trace({"event": "eigenvalue", "iteration": report.iterations,
                       "lambda_min": lam, "lambda_scale": k_mean, "residual": lam_res,
                       "lanczos": lam_it, "energy": state.energy})
            if lam >= -opts.eig_tol_rel * k_mean:
                converged = True
                report.minimum_proven = bool(lam > 0.0 and lam_res < 0.5 * lam)
                report.reason = ("force tolerance, minimum proven" if report.minimum_proven
                                 else f"force tolerance, no negative eigenvalue found "
                                 f"(Ritz value {lam:.3e} N/m, residual {lam_res:.3e} N/m)")
                break
            if report.escapes >= opts.max_escapes or not _escape(state, vec, max_move, report):
                report.reason = f"saddle not escaped (lambda_min = {lam:.3e} N/m)"
                break
            report.escapes += 1
            radius, precond = None, None
            continue
        if report.iterations >= max_iter:
            report.reason = f"max_iter = {max_iter} Newton iterations"
            break
        report.iterations += 1
        g = -state.forces
        g_norm = math.sqrt(float(np.vdot(g, g)))
        g_first = g_norm if g_first is None else g_first
        if precond is None and opts.preconditioner == "none" and fixed is not None:
            precond = fixed  # the scalar metric is fixed once per call
        if precond is None:  # new state (a rejected step keeps x and the preconditioner)
            t0 = time.process_time()
            precond = _Preconditioner(opts.preconditioner, state.contacts, n, opts.shift_rel)
            report.preconditioner_setups += 1
            report.add_time("preconditioner", t0)
            fixed = precond
        if radius is None:
            radius = math.sqrt(max(float(np.vdot(g, precond(g))), 0.0))
            radius_ref = radius
        eta = min(opts.eta_max, math.sqrt(g_norm / g_first))
        t0 = time.process_time()
        if opts.preconditioner == "amg":
            s, hs, k, status, s_m = steihaug_pcg(state.hv, g, precond, radius, eta,
                                                 0.1 * ftol, opts.max_cg)
        else:
            s, hs = np.empty_like(g), np.empty_like(g)
            k, code, s_m = steihaug_cg(state.contacts, g, precond.inv,
                                       np.array([radius, eta, 0.1 * ftol, opts.max_cg]),
                                       s, hs, work)
            status = _CG_STATUS[code]
            report.hessian_products += k
        report.add_time("cg", t0)
        report.cg_iterations += k
        # step cut: no particle moves more than max_move
        smax = math.sqrt(float(np.max(np.einsum("ij,ij->i", s, s))))
        tau = min(1.0, max_move / smax) if smax > 0.0 else 1.0
        pred = -(tau * float(np.vdot(g, s)) + 0.5 * tau * tau * float(np.vdot(s, hs)))
        t0 = time.process_time()
        dE = state.energy_change(tau * s)
        report.energy_evaluations += 1
        report.add_time("energy", t0)
        rho = -dE / pred if pred > 0.0 else -math.inf
        on_boundary = status in ("boundary", "negative curvature") and tau == 1.0
        if rho < RHO_SHRINK:
            radius = 0.25 * tau * s_m
        elif rho > RHO_GROW and on_boundary:
            radius *= 2.0
        accepted = rho > RHO_ACCEPT and dE < 0.0
        if trace is not None:
            trace({"event": "iteration", "iteration": report.iterations, "max_force": fmax,
                   "tolerance": ftol, "energy": state.energy, "radius": radius, "rho": rho,
                   "cg": k, "status": status, "tau": tau, "accepted": accepted})
        if accepted:
            t0 = time.process_time()
            state.move(tau * s)
            report.add_time("forces", t0)
            precond = None
        elif radius < 1e-12 * radius_ref:
            report.reason = "trust region collapsed"
            break
    report.add_time("newton", t_all)
    if not converged and opts.fallback and fire is not None:
        report.fell_back = True
        pos = np.ascontiguousarray(state.x)
        t0 = time.process_time()
        it, status = _fire(fire, packing, law, pos, force_tol_rel, force_tol_abs)
        report.add_time("fire", t0)
        report.fire_iterations = it
        state.x = pos
        state._build()
        state.evaluate()
        converged = status == 1
    state._build()
    state.evaluate()
    nc = int(state.info[INFO_CONTACTS])
    mean_f = float(state.info[INFO_SUM_FORCE] / nc) if nc else 0.0
    result = NewtonResult(packing.replace(positions=state.x), bool(converged),
                         int(report.iterations + report.fire_iterations
                             + report.fire_pre_iterations), state.max_force(),
                         mean_f, state.energy, state.stress.copy(), nc, 2.0 * nc / n)
    return result, report
