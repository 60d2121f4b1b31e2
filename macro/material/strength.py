"""Cuitino-Ortiz finite-strain rate-dependent J2 viscoplasticity for diagonal F (Eqs. 16-19).

Kinematics and stress measure (derivation in ``docs/model/strength.md``):

    F = F^e F^p, det F^p = 1                                  (Eq. 16)
    eps^e = log(F (F^p_n)^-1) (diagonal: log(F_i / F^p_i))    elastic predictor
    tau' = 2 mu dev(eps^e)                                    Kirchhoff deviator (Hencky)
    sigma = sqrt(3/2) |tau'|                                  equivalent stress
    sigma = g(eps^p) (epsdot^p / epsdot0 + 1)^(1/m)           (Eq. 18)
    g(eps^p) = sigma0 (eps^p / eps0 + 1)^(1/n)                (Eq. 19)
    Fdot^p F^p^-1 = epsdot^p (3/2) tau' / sigma               (Eq. 17)

The paper writes s^e = (mu / 2) dev[log C^e] = mu dev(eps^e); we use the Hencky
derivative 2 mu dev(eps^e) (the one that gives shear modulus mu at small strain).

Return mapping (backward Euler, radial return, exponential map):
    f(dep) = sigma_tr - 3 mu dep - g(eps^p_n + dep) (dep / (epsdot0 dt) + 1)^(1/m) = 0,
    tau' = (1 - 3 mu dep / sigma_tr) tau'_tr,
    F^p_{n+1} = exp(dep (3/2) tau'_tr / sigma_tr) F^p_n      (det stays 1).
The Cauchy deviator returned is tau' / J. While F^p is diagonal (the 1D bar) the row keeps
log F^p (the update is then additive, log F^p_i += dep (3/2) tau'_i / sigma_tr); the general
path keeps F^p.
"""

import math

import numpy as np

from macro.jit import hot, kernel
from macro.material.tensor2 import det_block, left_cauchy_green, sym2_eigen, sym2_from_principal

__all__ = [
    "J2_SIGMA0",
    "J2_EPS0",
    "J2_EPSDOT0",
    "J2_N",
    "J2_M",
    "J2_P1",
    "J2_P2",
    "J2_P3",
    "J2_EPS_P",
    "J2_EPS_P_RATE",
    "J2_G_N",
    "J2_G",
    "J2_SIGMA_EQ",
    "J2_DW_P",
    "J2_FP12",
    "J2_RATE_PREV",
    "J2_REPR",
    "J2_FP21",
    "j2_params",
    "j2_state_size",
    "j2_initial_state",
    "j2_flow_stress",
    "j2_update",
    "j2_step_log",
    "hardening_factor",
    "j2_step_general",
    "j2_law",
    "j2_consistency_residual",
    "j2_consistency_derivatives",
    "j2_update_reference",
]

# params layout
J2_SIGMA0 = 0
"""Initial yield stress sigma0 [Pa] (Eq. 19)."""
J2_EPS0 = 1
"""Reference plastic strain eps0^p [-] (Eq. 19; not given in the paper)."""
J2_EPSDOT0 = 2
"""Reference plastic strain rate epsdot0^p [1/s] (Eq. 18)."""
J2_N = 3
"""Hardening exponent n [-] (Eq. 19; the paper: 1/n = 0.1)."""
J2_M = 4
"""Rate-sensitivity exponent m [-] (Eq. 18; the paper: 1/m = 0.005)."""
_N_PARAMS = 5

# state row layout
J2_P1 = 0
"""The plastic stretch along 1: log F^p_11 while J2_REPR = 0 (diagonal F^p, kept as its
logarithm: no exp/log of F^p per step), F^p_11 [-] once J2_REPR = 1."""
J2_P2 = 1
"""log F^p_22 (J2_REPR 0) or F^p_22 (J2_REPR 1) [-]."""
J2_P3 = 2
"""log F^p_33 (J2_REPR 0) or F^p_33 (J2_REPR 1) [-]."""
J2_EPS_P = 3
"""Effective plastic strain eps^p [-]."""
J2_EPS_P_RATE = 4
"""Effective plastic strain rate of the last step, dep / dt [1/s]."""
J2_G_N = 5
"""Flow stress g(eps^p_n) before the last step [Pa]."""
J2_G = 6
"""Flow stress g(eps^p_{n+1}) after the last step [Pa]."""
J2_SIGMA_EQ = 7
"""Equivalent Kirchhoff stress sqrt(3/2)|tau'| after the last step [Pa]."""
J2_DW_P = 8
"""Plastic work of the last step, sigma dep [J/m^3 of reference volume] (>= 0)."""
J2_FP12 = 9
"""F^p_12 [-] (in-plane shear of F^p, J2_REPR 1 only; 0 in the 1D bar)."""
J2_FP21 = 10
"""F^p_21 [-]."""
J2_RATE_PREV = 11
"""Effective plastic strain rate of the step before the last [1/s] (the warm start
extrapolates the rate linearly from the last two steps)."""
J2_REPR = 12
"""0: F^p diagonal, stored as log F^p_ii in J2_P1..3 (the 1D bar, uniaxial 2D); 1: the full
in-plane F^p (J2_P1..3 = F^p_ii, J2_FP12, J2_FP21), taken on the first sheared step."""
J2_STATE_SIZE = 13
"""Length of the J2 state row."""
_N_STATE = J2_STATE_SIZE

HARDENING_SERIES_MAX = 1e-2
"""The hardening factor (1 + z)^(1/n) of a step (z = dep / (eps^p_n + eps0)) is evaluated
by its binomial series to z^6 while |z| <= this (first term left out |binom(1/n, 7)| z^7 <
3e-16 for 1/n <= 1), else by pow."""
CUBIC_EXIT = 1e-5
"""The consistency solve accepts a Halley step |du| <= CUBIC_EXIT u without a further
residual: the error after a Halley step is O(du^3) ~ 1e-15 u (docs/model/strength.md)."""
_MAX_ITER = 200


def j2_params(sigma0, eps0, epsdot0, n, m):
    """Validated float64 params array ``[sigma0, eps0, epsdot0, n, m]`` (layout J2_*).

    sigma0 [Pa] > 0, eps0 [-] > 0, epsdot0 [1/s] > 0, n [-] > 0, m [-] > 0, all finite.
    The paper: 1/n = 0.1 (n = 10), 1/m = 0.005 (m = 200), epsdot0 = 1 /s, sigma0 = 90 MPa.
    """
    checks = [
        ("sigma0", sigma0, " Pa"),
        ("eps0", eps0, ""),
        ("epsdot0", epsdot0, " 1/s"),
        ("n", n, ""),
        ("m", m, ""),
    ]
    for name, val, unit in checks:
        if not (np.isfinite(val) and val > 0.0):
            raise ValueError(f"{name} = {val}{unit} is out of range; allowed > 0 (finite)")
    return np.array([sigma0, eps0, epsdot0, n, m], dtype=np.float64)


def j2_state_size():
    """Length of the state row of :func:`j2_update`."""
    return _N_STATE


def j2_initial_state(params):
    """State row of the virgin material: F^p = I (log F^p = 0), eps^p = 0, g = g(0) = sigma0.

    :func:`j2_update` reads the flow stress g(eps^p_n) from the row (J2_G: the value of
    the last step, computed by the same expression as Eq. 19 from the stored eps^p, so
    bit-for-bit what a pow would give, one pow less per update).
    """
    st = np.zeros(_N_STATE, dtype=np.float64)  # log F^p = 0 (J2_REPR 0: diagonal)
    st[J2_G_N] = st[J2_G] = params[J2_SIGMA0]
    return st


@hot
def j2_flow_stress(params, eps_p):
    """Flow stress g = sigma0 (eps^p / eps0 + 1)^(1/n) [Pa] (Eq. 19)."""
    return params[J2_SIGMA0] * (eps_p / params[J2_EPS0] + 1.0) ** (1.0 / params[J2_N])


@kernel(inline=True)
def hardening_factor(z, inv_n):
    """(1 + z)^(1/n): g(eps^p_n + dep) = g(eps^p_n) (1 + z)^(1/n), z = dep/(eps^p_n + eps0)
    (Eq. 19). Binomial series to z^6 for |z| <= HARDENING_SERIES_MAX, pow otherwise."""
    if abs(z) > HARDENING_SERIES_MAX:
        return (1.0 + z) ** inv_n
    a = inv_n
    c1 = a
    c2 = c1 * (a - 1.0) / 2.0
    c3 = c2 * (a - 2.0) / 3.0
    c4 = c3 * (a - 3.0) / 4.0
    c5 = c4 * (a - 4.0) / 5.0
    c6 = c5 * (a - 5.0) / 6.0
    return 1.0 + z * (c1 + z * (c2 + z * (c3 + z * (c4 + z * (c5 + z * c6)))))


@kernel
def j2_consistency_residual(u, g_n, base, inv_n, inv_m, sig_tr, mu, rate_scale):
    """(f, dep, E, H, gr) of the consistency condition in u = log(1 + dep/rate_scale):

        f(u) = sig_tr - 3 mu dep - gr,  dep = rate_scale (E - 1),  E = e^u,
        gr = g(eps_pn + dep) e^(u/m) = g_n H e^(u/m),  H = (1 + dep/base)^(1/n),

    g_n = g(eps_pn) [Pa] (Eq. 19), base = eps_pn + eps0. Two libm calls (expm1, exp); H by
    :func:`hardening_factor`. Stresses in Pa, rate_scale = epsdot0 dt [-], inv_n = 1/n,
    inv_m = 1/m. Derivatives: :func:`j2_consistency_derivatives`.
    """
    em1 = math.expm1(u)
    dep = rate_scale * em1
    H = hardening_factor(dep / base, inv_n)
    gr = g_n * H * math.exp(inv_m * u)
    return sig_tr - 3.0 * mu * dep - gr, dep, em1 + 1.0, H, gr


@kernel
def j2_consistency_derivatives(E, dep, base, gr, inv_n, inv_m, mu, rate_scale):
    """(df/du, d2f/du2) of :func:`j2_consistency_residual` from its E, dep, gr (no libm).

    With w = rate_scale E / (base + dep) (= n d log(H)/du) and A = w/n + 1/m
    (= d log(gr)/du), dA/du = w (1 - w)/n, so
        f'  = -3 mu rate_scale E - gr A,
        f'' = -3 mu rate_scale E - gr (A^2 + w (1 - w)/n).
    """
    w = rate_scale * E / (base + dep)
    A = inv_n * w + inv_m
    df = -3.0 * mu * rate_scale * E - gr * A
    d2f = -3.0 * mu * rate_scale * E - gr * (A * A + inv_n * w * (1.0 - w))
    return df, d2f


@kernel
def _solve_dep(law, sig_tr, mu, eps_pn, g_n, rate_scale, rate_guess):
    """(dep, g(eps_pn + dep)): the plastic increment dep > 0 solving the backward-Euler
    consistency condition (Eqs. 18-19)

        f = sig_tr - 3 mu dep - g(eps_pn + dep) (dep / rate_scale + 1)^(1/m) = 0,

    rate_scale = epsdot0 dt, law = (sigma0, eps0, epsdot0, n, m). Unknown
    u = log(1 + dep / rate_scale): f(u) is strictly decreasing, f(0) = sig_tr - g_n > 0 and
    f <= 0 at u_hi of the rate-independent perfectly plastic increment (sig_tr - g_n)/(3 mu).
    Start: u = log(1 + rate_guess / epsdot0) (the caller extrapolates the last two steps'
    plastic rates; median start error 5e-6 on the paper's run, docs/model/strength.md)
    when inside (0, u_hi), else u_hi. Halley steps u <- u - 2 f f' / (2 f'^2 - f f'') (f''
    from the same transcendental values), bisection where a step leaves the bracket; stop
    at |f| <= 1e-13 sig_tr, or after a Halley step |du| <= CUBIC_EXIT u (its error is
    O(du^3)). NaN if not converged.
    """
    sigma0, eps0, epsdot0, n, m = law
    inv_n = 1.0 / n
    inv_m = 1.0 / m
    base = eps_pn + eps0
    ftol = 1e-13 * sig_tr
    lo = 0.0
    hi = math.log1p((sig_tr - g_n) / (3.0 * mu * rate_scale))
    u = hi
    if rate_guess > 0.0:
        u_warm = math.log1p(rate_guess / epsdot0)
        if u_warm < hi:
            u = u_warm
    for _ in range(_MAX_ITER):
        f, dep, E, H, gr = j2_consistency_residual(u, g_n, base, inv_n, inv_m, sig_tr, mu,
                                                   rate_scale)
        if abs(f) <= ftol:
            return dep, g_n * H
        if f > 0.0:
            lo = u
        else:
            hi = u
        if hi - lo <= 4e-16 * hi:
            return dep, g_n * H
        df, d2f = j2_consistency_derivatives(E, dep, base, gr, inv_n, inv_m, mu, rate_scale)
        du = -2.0 * f * df / (2.0 * df * df - f * d2f)  # Halley (cubic convergence)
        un = u + du
        if not (lo < un < hi):
            un = 0.5 * (lo + hi)
        elif abs(du) <= CUBIC_EXIT * u:
            dep = rate_scale * math.expm1(un)
            return dep, g_n * hardening_factor(dep / base, inv_n)
        u = un
    return math.nan, math.nan


@hot(inline=True)
def j2_update(params, state, F11, F12, F21, F22, F33, dt, mu):
    """Deviatoric Cauchy stress (d11, d22, d33, d12) [Pa] for the block-diagonal F.

    One backward-Euler step of Eqs. 16-19 from the state row (updated in place, layout
    J2_*) over the time step dt [s] with the current shear modulus mu [Pa]. Elastic if
    sqrt(3/2)|tau'_tr| <= g(eps^p_n); otherwise radial return with the plastic increment
    of :func:`_solve_dep`. Invalid input (a stretch <= 0, dt <= 0, mu < 0, non-finite
    values) or a failed solve gives NaN in all four components and leaves the state
    untouched; the caller checks finiteness. A diagonal F with a diagonal F^p (J2_REPR 0)
    takes :func:`j2_step_log`; the first sheared step turns the row to the full F^p
    (J2_REPR 1) and every later step takes :func:`j2_step_general`.
    """
    law = j2_law(params)
    g_n = state[J2_G]  # g(eps^p_n) of the last step (j2_initial_state: sigma0)
    rate_n = state[J2_EPS_P_RATE]
    rate_prev = state[J2_RATE_PREV]
    guess = 2.0 * rate_n - rate_prev if rate_prev > 0.0 else rate_n  # linear extrapolation
    if state[J2_REPR] == 0.0 and F12 == 0.0 and F21 == 0.0:
        (ok, d11, d22, d33, p1, p2, p3, eps_p, rate, g_n, g, sig_eq, dw_p) = j2_step_log(
            law, (state[J2_P1], state[J2_P2], state[J2_P3]), state[J2_EPS_P], guess, g_n,
            (F11, F22, F33), dt, mu)
        d12 = 0.0 if ok else math.nan
        fp12 = 0.0
        fp21 = 0.0
    else:
        if state[J2_REPR] == 0.0:  # first sheared step: F^p from its logarithm
            fp = (math.exp(state[J2_P1]), 0.0, 0.0, math.exp(state[J2_P2]),
                  math.exp(state[J2_P3]))
        else:
            fp = (state[J2_P1], state[J2_FP12], state[J2_FP21], state[J2_P2], state[J2_P3])
        (ok, d11, d22, d33, d12, p1, fp12, fp21, p2, p3, eps_p, rate, g_n, g, sig_eq,
         dw_p) = j2_step_general(law, fp, state[J2_EPS_P], guess, g_n,
                                 (F11, F12, F21, F22, F33), dt, mu)
        if ok:
            state[J2_REPR] = 1.0
    if ok:
        state[J2_P1] = p1
        state[J2_P2] = p2
        state[J2_P3] = p3
        state[J2_FP12] = fp12
        state[J2_FP21] = fp21
        state[J2_EPS_P] = eps_p
        state[J2_RATE_PREV] = rate_n
        state[J2_EPS_P_RATE] = rate
        state[J2_G_N] = g_n
        state[J2_G] = g
        state[J2_SIGMA_EQ] = sig_eq
        state[J2_DW_P] = dw_p
    return d11, d22, d33, d12


@hot(inline=True)
def j2_law(params):
    """The J2 params row as the tuple (sigma0 [Pa], eps0, epsdot0 [1/s], n, m) the step
    kernels take."""
    return (params[J2_SIGMA0], params[J2_EPS0], params[J2_EPSDOT0], params[J2_N],
            params[J2_M])


@kernel(inline=True)
def _valid_step(F1, F2, F3, dt, mu):
    if not (F1 > 0.0 and F2 > 0.0 and F3 > 0.0 and dt > 0.0 and mu >= 0.0):
        return False
    if not (math.isfinite(F1) and math.isfinite(F2) and math.isfinite(F3)):
        return False
    return math.isfinite(dt) and math.isfinite(mu)


@kernel(inline=True)
def _return_map(law, t1, t2, t3, eps_pn, rate_guess, g_n, dt, mu):
    """Radial return of the trial Kirchhoff deviator (principal values t1, t2, t3 [Pa]):
    (plastic, sig_tr, dep, scale, g). Elastic (plastic False, dep 0, scale 1) if
    sig_tr = sqrt(3/2)|t| <= g_n; dep NaN if the consistency solve failed."""
    sig_tr = math.sqrt(1.5 * (t1 * t1 + t2 * t2 + t3 * t3))
    if sig_tr <= g_n:
        return False, sig_tr, 0.0, 1.0, g_n
    dep, g = _solve_dep(law, sig_tr, mu, eps_pn, g_n, law[2] * dt, rate_guess)
    scale = 1.0 - 3.0 * mu * dep / sig_tr
    return True, sig_tr, dep, scale, g


@kernel
def j2_step_log(law, lfp, eps_pn, rate_guess, g_n, F, dt, mu):
    """One J2 step for a diagonal F and F^p, the plastic stretches as logarithms.

    In: law = (sigma0 [Pa], eps0, epsdot0 [1/s], n, m) of Eqs. 18-19, lfp = (log F^p_11,
    log F^p_22, log F^p_33), eps^p_n, the warm start's plastic rate [1/s], the flow stress
    g_n = g(eps^p_n) [Pa], F = (F11, F22, F33), dt [s], mu [Pa]. The elastic predictor is
    eps^e_i = log F_i - log F^p_i (one log per stretch that is not 1) and the flow
    updates log F^p_i += 1.5 dep t_i / sig_tr (Eq. 17, traceless): no exp or log of F^p.
    Out: (ok, d11, d22, d33, log F^p_1, log F^p_2, log F^p_3, eps^p, rate, g_n, g,
    sigma_eq, dw_p); ok False (and NaN everywhere) on invalid input or a failed solve.
    """
    nan = math.nan
    bad = (False, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan)
    F11, F22, F33 = F
    l1, l2, l3 = lfp
    if not _valid_step(F11, F22, F33, dt, mu):
        return bad
    e1 = math.log(F11) - l1
    e2 = (math.log(F22) if F22 != 1.0 else 0.0) - l2
    e3 = (math.log(F33) if F33 != 1.0 else 0.0) - l3
    em = (e1 + e2 + e3) / 3.0
    t1 = 2.0 * mu * (e1 - em)
    t2 = 2.0 * mu * (e2 - em)
    t3 = 2.0 * mu * (e3 - em)
    inv_j = 1.0 / (F11 * F22 * F33)
    plastic, sig_tr, dep, scale, g = _return_map(law, t1, t2, t3, eps_pn, rate_guess, g_n,
                                                 dt, mu)
    if not plastic:
        return (True, t1 * inv_j, t2 * inv_j, t3 * inv_j, l1, l2, l3, eps_pn, 0.0, g_n,
                g_n, sig_tr, 0.0)
    if not math.isfinite(dep):
        return bad
    k = 1.5 * dep / sig_tr
    a1 = k * t1
    a2 = k * t2
    sig = scale * sig_tr
    return (True, scale * t1 * inv_j, scale * t2 * inv_j, scale * t3 * inv_j, l1 + a1,
            l2 + a2, l3 - (a1 + a2), eps_pn + dep, dep / dt, g_n, g, sig, sig * dep)


@kernel
def j2_step_general(law, fp, eps_pn, rate_guess, g_n, F, dt, mu):
    """One J2 step for a block-diagonal F and F^p (2D solvers: in-plane shear, rotation).

    fp = (F^p_11, F^p_12, F^p_21, F^p_22, F^p_33), F = (F11, F12, F21, F22, F33); the rest
    as :func:`j2_step_log`. Elastic predictor F^e = F (F^p_n)^-1, b^e = F^e F^eT with
    principal values b_i and axes n_i (``macro.material.tensor2``), eps^e_i = log(b_i)/2;
    the radial return is the diagonal one on the principal values (isotropy). The flow
    (Eq. 17) is coaxial with b^e: F^e_{n+1} = D F^e_tr, D = sum_i exp(-a_i) n_i (x) n_i,
    a_i = 1.5 dep t_i / sig_tr, so F^p_{n+1} = (F^e_{n+1})^-1 F = F^p_n F^-1 D^-1 F
    (det F^p stays 1: sum a_i = 0). Cauchy deviator: sum scale t_i / J n_i (x) n_i.
    Out: (ok, d11, d22, d33, d12, F^p_11, F^p_12, F^p_21, F^p_22, F^p_33, eps^p, rate,
    g_n, g, sigma_eq, dw_p).
    """
    nan = math.nan
    bad = (False, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan)
    F11, F12, F21, F22, F33 = F
    p11, p12, p21, p22, p33 = fp
    J = det_block(F11, F12, F21, F22, F33)
    if not _valid_step(J, F33, 1.0, dt, mu):
        return bad
    # F^e = F (F^p)^-1, in-plane block and 33
    dp = p11 * p22 - p12 * p21
    i11 = p22 / dp
    i12 = -p12 / dp
    i21 = -p21 / dp
    i22 = p11 / dp
    e11 = F11 * i11 + F12 * i21
    e12 = F11 * i12 + F12 * i22
    e21 = F21 * i11 + F22 * i21
    e22 = F21 * i12 + F22 * i22
    e33 = F33 / p33
    b11, b22, b12, _ = left_cauchy_green(e11, e12, e21, e22, e33)
    b1, b2, c2, s2t = sym2_eigen(b11, b22, b12)
    if not (b2 > 0.0):
        return bad
    l1 = 0.5 * math.log(b1)
    l2 = 0.5 * math.log(b2)
    l3 = math.log(e33)
    em = (l1 + l2 + l3) / 3.0
    t1 = 2.0 * mu * (l1 - em)
    t2 = 2.0 * mu * (l2 - em)
    t3 = 2.0 * mu * (l3 - em)
    inv_j = 1.0 / J
    plastic, sig_tr, dep, scale, g = _return_map(law, t1, t2, t3, eps_pn, rate_guess, g_n,
                                                 dt, mu)
    if plastic and not math.isfinite(dep):
        return bad
    d11, d22, d12 = sym2_from_principal(scale * t1 * inv_j, scale * t2 * inv_j, c2, s2t)
    d33 = scale * t3 * inv_j
    if not plastic:
        return (True, d11, d22, d33, d12, p11, p12, p21, p22, p33, eps_pn, 0.0, g_n, g_n,
                sig_tr, 0.0)
    k = 1.5 * dep / sig_tr
    a1 = k * t1
    a2 = k * t2
    a3 = -(a1 + a2)
    # M = D^-1 = sum exp(a_i) n_i (x) n_i (in plane), then F^p F^-1 M F
    m11, m22, m12 = sym2_from_principal(math.exp(a1), math.exp(a2), c2, s2t)
    # G = F^-1 M F (in-plane block)
    f_det = F11 * F22 - F12 * F21
    h11 = m11 * F11 + m12 * F21
    h12 = m11 * F12 + m12 * F22
    h21 = m12 * F11 + m22 * F21
    h22 = m12 * F12 + m22 * F22
    g11 = (F22 * h11 - F12 * h21) / f_det
    g12 = (F22 * h12 - F12 * h22) / f_det
    g21 = (-F21 * h11 + F11 * h21) / f_det
    g22 = (-F21 * h12 + F11 * h22) / f_det
    sig = scale * sig_tr
    return (True, d11, d22, d33, d12,
            p11 * g11 + p12 * g21, p11 * g12 + p12 * g22,
            p21 * g11 + p22 * g21, p21 * g12 + p22 * g22, p33 * math.exp(a3),
            eps_pn + dep, dep / dt, g_n, g, sig, sig * dep)


def j2_update_reference(params, state, F11, F12, F21, F22, F33, dt, mu):
    """NumPy/SciPy reference twin of :func:`j2_update` (same signature, state and result).

    Full 3x3 tensors in the intermediate configuration: C^e = F^eT F^e with
    F^e = F (F^p_n)^-1, the Mandel deviator M = 2 mu dev(log(C^e)/2) (``numpy.linalg.eigh``),
    the scalar consistency equation by ``scipy.optimize.brentq``, F^p_{n+1} =
    ``scipy.linalg.expm``(dep 3/2 M / sig_tr) F^p_n, and the Cauchy deviator from the new
    elastic part, tau = 2 mu dev(log(b^e)/2), b^e = F^e F^eT with F^e = F (F^p_{n+1})^-1.
    """
    from scipy.linalg import expm
    from scipy.optimize import brentq

    nan = math.nan
    Fm = np.array([[F11, F12, 0.0], [F21, F22, 0.0], [0.0, 0.0, F33]], dtype=np.float64)
    if not np.all(np.isfinite(Fm)):
        return nan, nan, nan, nan
    J = float(np.linalg.det(Fm))
    diag = F12 == 0.0 and F21 == 0.0
    if not (np.all(np.isfinite(Fm)) and J > 0.0 and F33 > 0.0 and np.isfinite(dt)
            and dt > 0.0 and (not diag or min(F11, F22) > 0.0)):
        return nan, nan, nan, nan
    if not (np.isfinite(mu) and mu >= 0.0):
        return nan, nan, nan, nan
    sigma0, eps0, epsdot0, n, m = (float(v) for v in params[:_N_PARAMS])
    if state[J2_REPR] == 0.0:
        Fp = np.diag(np.exp(state[J2_P1:J2_P3 + 1]))
    else:
        Fp = np.array([[state[J2_P1], state[J2_FP12], 0.0], [state[J2_FP21], state[J2_P2], 0.0],
                       [0.0, 0.0, state[J2_P3]]])
    eps_pn = float(state[J2_EPS_P])

    def g(ep):
        return sigma0 * (ep / eps0 + 1.0) ** (1.0 / n)

    def log_dev(S):
        w, V = np.linalg.eigh(S)
        e = V @ np.diag(0.5 * np.log(w)) @ V.T
        return e - np.trace(e) / 3.0 * np.eye(3)

    Fe = Fm @ np.linalg.inv(Fp)
    M_tr = 2.0 * mu * log_dev(Fe.T @ Fe)
    sig_tr = math.sqrt(1.5 * np.sum(M_tr * M_tr))
    g_n = g(eps_pn)
    if sig_tr <= g_n:
        dep = 0.0
        Fp_new = Fp
    else:
        def f(dep):
            return (sig_tr - 3.0 * mu * dep
                    - g(eps_pn + dep) * (dep / (epsdot0 * dt) + 1.0) ** (1.0 / m))

        dep = brentq(f, 0.0, sig_tr / (3.0 * mu), xtol=1e-300, rtol=4 * np.finfo(float).eps,
                     maxiter=500)
        Fp_new = expm(dep * 1.5 * M_tr / sig_tr) @ Fp
    Fe_new = Fm @ np.linalg.inv(Fp_new)
    tau = 2.0 * mu * log_dev(Fe_new @ Fe_new.T)
    sig = math.sqrt(1.5 * np.sum(tau * tau))
    sheared = not diag or state[J2_REPR] != 0.0
    if sheared:
        state[J2_P1], state[J2_FP12] = Fp_new[0, 0], Fp_new[0, 1]
        state[J2_FP21], state[J2_P2], state[J2_P3] = Fp_new[1, 0], Fp_new[1, 1], Fp_new[2, 2]
        state[J2_REPR] = 1.0
    else:
        state[J2_P1:J2_P3 + 1] = np.log(np.diag(Fp_new))
    state[J2_EPS_P] = eps_pn + dep
    state[J2_RATE_PREV] = state[J2_EPS_P_RATE]
    state[J2_EPS_P_RATE] = dep / dt
    state[J2_G_N] = g_n
    state[J2_G] = g(eps_pn + dep)
    state[J2_SIGMA_EQ] = sig
    state[J2_DW_P] = sig * dep
    d = tau / J
    return float(d[0, 0]), float(d[1, 1]), float(d[2, 2]), float(d[0, 1])
