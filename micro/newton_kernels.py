"""Numba kernels of the Newton solver: the energy change of a step, truncated CG.

A trust-region method accepts a step s by the ratio of the actual energy decrease
E(x) - E(x + s) to the model's.  Near convergence that decrease is ~1e-12 of E, the
round-off of E itself, so E(x + s) - E(x) taken as a difference of two sums is noise.
:func:`energy_change` sums the per-contact changes, each computed without
cancellation (docs/model/newton.md, Eq. N9): every law here has U = c delta^a, so for a
contact that stays closed

    U(delta') - U(delta) = c delta^a expm1(a log1p(h)),  h = (delta' - delta)/delta,
    delta' - delta = -(r' - r) = -(2 d.e + e.e)/(r + r'),

with d the old separation vector and e = u_j - u_i the relative displacement; contacts
that open or close contribute U directly.  NumPy twin:
:func:`energy_change_reference` (the plain difference of two totals, exact only where
that difference is well above the round-off of E).
"""

from __future__ import annotations

import math

import numpy as np

from micro.contact_kinds import KIND_HERTZ, KIND_SIMILARITY
from micro.hessian import hessian_vector
from micro.jit import inline_kernel, kernel
from micro.kernels import CONTACT_EPS

__all__ = ["energy_power_law", "energy_change", "energy_change_reference", "steihaug_cg",
           "lanczos_start", "lanczos"]


@inline_kernel
def energy_power_law(kind, params, R_i, R_j, mat_i, mat_j):
    """(c, a) with U(delta) = c delta^a [J] for the pair (laws of micro/contact.py)."""
    n = int(params[1])
    A = params[2 + mat_i * n + mat_j]
    if kind == KIND_SIMILARITY:
        p = 1.0 + 0.5 / params[0]
        Ds = 2.0 * R_i * R_j / (R_i + R_j)
        return A * Ds ** (2.0 - p) / (p + 1.0), p + 1.0
    if kind == KIND_HERTZ:
        return 0.4 * A * math.sqrt(R_i * R_j / (R_i + R_j)), 2.5
    return 0.5 * A, 2.0


@kernel
def energy_change(particles, law, pairs, step):
    """E(x + step) - E(x) [J] over the listed pairs, per contact without cancellation.

    ``step`` (N, 3) [m]; the pair list must stay valid at x + step (no particle moved
    half the skin since its build).
    """
    pos = particles.positions
    radii = particles.radii
    mat = particles.material
    total = 0.0
    for k in range(pairs.count[0]):
        i = pairs.i[k]
        j = pairs.j[k]
        dx = pos[j, 0] - pos[i, 0] + pairs.shift[k, 0]
        dy = pos[j, 1] - pos[i, 1] + pairs.shift[k, 1]
        dz = pos[j, 2] - pos[i, 2] + pairs.shift[k, 2]
        ex = step[j, 0] - step[i, 0]
        ey = step[j, 1] - step[i, 1]
        ez = step[j, 2] - step[i, 2]
        dsum = radii[i] + radii[j]
        r2 = dx * dx + dy * dy + dz * dz
        cross = 2.0 * (dx * ex + dy * ey + dz * ez) + ex * ex + ey * ey + ez * ez
        r2n = r2 + cross
        limit = dsum * (1.0 - CONTACT_EPS)
        old_in = r2 < limit * limit
        new_in = r2n < limit * limit
        if not (old_in or new_in):
            continue
        c, a = energy_power_law(law.kind, law.params, radii[i], radii[j], mat[i], mat[j])
        r = math.sqrt(r2)
        if old_in and new_in:
            rn = math.sqrt(r2n)
            delta = dsum - r
            h = -cross / ((r + rn) * delta)
            total += c * delta**a * math.expm1(a * math.log1p(h))
        elif old_in:
            total -= c * (dsum - r) ** a
        else:
            total += c * (dsum - math.sqrt(r2n)) ** a
    return total


def energy_change_reference(packing, law, step):
    """E(x + step) - E(x) [J] as the difference of two totals of the NumPy force kernel."""
    from micro.kernels import INFO_ENERGY, INFO_SIZE
    from micro.kernels_reference import contact_forces

    def energy(x):
        info = np.zeros(INFO_SIZE)
        cell = packing.cell
        xw = np.mod(x, cell)
        contact_forces(xw, packing.radii, cell, packing.material, int(law.kind),
                       np.asarray(law.params), np.zeros_like(x), np.zeros(6), info)
        return info[INFO_ENERGY]

    x = np.array(packing.positions)
    return energy(x + step) - energy(x)


@inline_kernel
def _dot(a, b):
    acc = 0.0
    for i in range(a.shape[0]):
        acc += a[i, 0] * b[i, 0] + a[i, 1] * b[i, 1] + a[i, 2] * b[i, 2]
    return acc


@kernel
def _precondition(inv, r, z):
    """z = B r per particle (3x3 blocks), then minus its mean (translations out)."""
    n = r.shape[0]
    mx = 0.0
    my = 0.0
    mz = 0.0
    for i in range(n):
        for a in range(3):
            z[i, a] = inv[i, a, 0] * r[i, 0] + inv[i, a, 1] * r[i, 1] + inv[i, a, 2] * r[i, 2]
        mx += z[i, 0]
        my += z[i, 1]
        mz += z[i, 2]
    mx /= n
    my /= n
    mz /= n
    for i in range(n):
        z[i, 0] -= mx
        z[i, 1] -= my
        z[i, 2] -= mz


@kernel
def steihaug_cg(contacts, g, inv, settings, s, hs, work):
    """Steihaug-Toint truncated CG in numba (twin: micro.newton.steihaug_pcg).

    Minimises g.s + s.H s / 2 over ||s||_M <= radius with the block preconditioner
    M^{-1} = ``inv`` (n, 3, 3) and the translations projected out of every z; H p by
    :func:`micro.hessian.hessian_vector` over ``contacts``.  settings = (radius,
    rtol, atol_inf, max_iter) as float64 (4,).  Fills s, hs = H s (n, 3); ``work``
    (4, n, 3) scratch.  Returns (iterations, status, ||s||_M): status 0 converged,
    1 negative curvature, 2 boundary, 3 max_iter.  Same recurrences and stopping rules
    as the twin (docs/model/newton.md, Eq. N6).
    """
    radius = settings[0]
    rtol = settings[1]
    atol_inf = settings[2]
    max_iter = int(settings[3])
    n = g.shape[0]
    r = work[0]
    z = work[1]
    p = work[2]
    hp = work[3]
    for i in range(n):
        for a in range(3):
            s[i, a] = 0.0
            hs[i, a] = 0.0
            r[i, a] = g[i, a]
    _precondition(inv, r, z)
    for i in range(n):
        for a in range(3):
            p[i, a] = -z[i, a]
    rz = _dot(r, z)
    g_norm = math.sqrt(_dot(g, g))
    sms = 0.0
    smp = 0.0
    pmp = rz
    r2 = radius * radius
    for k in range(1, max_iter + 1):
        hessian_vector(contacts, p, hp)
        kappa = _dot(p, hp)
        alpha = rz / kappa if kappa > 0.0 else math.inf
        if kappa <= 0.0 or sms + 2.0 * alpha * smp + alpha * alpha * pmp >= r2:
            disc = max(smp * smp + pmp * (r2 - sms), 0.0)
            sigma = (-smp + math.sqrt(disc)) / pmp if pmp > 0.0 else 0.0
            for i in range(n):
                for a in range(3):
                    s[i, a] += sigma * p[i, a]
                    hs[i, a] += sigma * hp[i, a]
            return k, 1 if kappa <= 0.0 else 2, radius
        rr = 0.0
        rmax2 = 0.0
        for i in range(n):
            ri2 = 0.0
            for a in range(3):
                s[i, a] += alpha * p[i, a]
                hs[i, a] += alpha * hp[i, a]
                r[i, a] += alpha * hp[i, a]
                ri2 += r[i, a] * r[i, a]
            rr += ri2
            rmax2 = max(rmax2, ri2)
        sms += 2.0 * alpha * smp + alpha * alpha * pmp
        if math.sqrt(rr) <= rtol * g_norm or rmax2 <= atol_inf * atol_inf:
            return k, 0, math.sqrt(sms)
        _precondition(inv, r, z)
        rz_new = _dot(r, z)
        beta = rz_new / rz
        rz = rz_new
        for i in range(n):
            for a in range(3):
                p[i, a] = -z[i, a] + beta * p[i, a]
        smp = beta * (smp + alpha * pmp)
        pmp = rz + beta * beta * pmp
    return max_iter, 3, math.sqrt(sms)


@kernel
def _masked_project(v, mask):
    """v <- mask (v - mean over the masked particles): H restricted to the non-rattlers
    (mask 1) with their uniform translations projected out."""
    n = v.shape[0]
    m = 0.0
    mx = 0.0
    my = 0.0
    mz = 0.0
    for i in range(n):
        if mask[i]:
            m += 1.0
            mx += v[i, 0]
            my += v[i, 1]
            mz += v[i, 2]
    if m > 0.0:
        mx /= m
        my /= m
        mz /= m
    for i in range(n):
        if mask[i]:
            v[i, 0] -= mx
            v[i, 1] -= my
            v[i, 2] -= mz
        else:
            v[i, 0] = 0.0
            v[i, 1] = 0.0
            v[i, 2] = 0.0


@kernel
def lanczos_start(mask, start, work):
    """work[0] = q_0 = the projected, normalised ``start``; work[1] = 0; False if q_0 = 0."""
    q = work[0]
    for i in range(start.shape[0]):
        for a in range(3):
            q[i, a] = start[i, a]
            work[1, i, a] = 0.0
    _masked_project(q, mask)
    nrm = math.sqrt(_dot(q, q))
    if nrm == 0.0:
        return False
    for i in range(start.shape[0]):
        for a in range(3):
            q[i, a] /= nrm
    return True


@kernel
def lanczos(contacts, mask, alpha, beta, k0, k1, coef, out, work):
    """Lanczos steps k0..k1-1 on A = P H P (P: :func:`_masked_project`), no
    reorthogonalisation (docs/model/newton.md, "Minimum check").

    work (3, n, 3): q_k, q_{k-1}, scratch, set by :func:`lanczos_start` and kept between
    calls, so that a run can be continued; alpha, beta (m,) receive the tridiagonal
    (beta[k] couples q_k and q_{k+1}).  Its smallest eigenvalue (a Ritz value) bounds
    lambda_min(A) from above and converges to it (Paige: without reorthogonalisation
    extra copies of converged values appear, but no value outside the spectrum).
    ``out += sum_k coef[k] q_k`` accumulates a Ritz vector in a second run from the
    same start.  Returns the last step done + 1 (less than k1 on an invariant subspace).
    """
    q = work[0]
    q_prev = work[1]
    w = work[2]
    n = q.shape[0]
    b_prev = beta[k0 - 1] if k0 > 0 else 0.0
    for k in range(k0, k1):
        c = coef[k]
        if c != 0.0:
            for i in range(n):
                for a in range(3):
                    out[i, a] += c * q[i, a]
        hessian_vector(contacts, q, w)
        _masked_project(w, mask)
        ak = _dot(q, w)
        alpha[k] = ak
        for i in range(n):
            for a in range(3):
                w[i, a] -= ak * q[i, a] + b_prev * q_prev[i, a]
        bk = math.sqrt(_dot(w, w))
        beta[k] = bk
        if bk == 0.0:
            return k + 1
        for i in range(n):
            for a in range(3):
                q_prev[i, a] = q[i, a]
                q[i, a] = w[i, a] / bk
        b_prev = bk
    return k1
