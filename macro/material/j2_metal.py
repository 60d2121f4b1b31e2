"""A J2 elastic-plastic metal: Hencky elasticity, isotropic hardening, optional rate effect.

The material of metal bodies that yield (Taylor bars, sleeves, plungers with strength),
usable by every solver through ``macro.material.point`` (kind ``MAT_J2_METAL``).
Derivation: ``docs/model/plane.md`` (section "J2 metal").

Kinematics (multiplicative, as the specimen's J2, ``macro.material.strength``):

    F = F^e F^p, det F^p = 1,  b^e = F^e F^eT = sum_i b_i n_i (x) n_i,
    eps^e_i = log(b_i) / 2  (principal logarithmic elastic strains, in plane i = 1, 2;
    eps^e_3 = log(F33 / F^p_33)),  theta = eps^e_1 + eps^e_2 + eps^e_3 = log J.

Hencky stored energy W = K theta^2 / 2 + mu |dev eps^e|^2, so the Kirchhoff stress is

    tau = K theta I + 2 mu dev(eps^e),   sigma = tau / J.

Yield function (Kirchhoff, von Mises) f = sqrt(3/2)|dev tau| - g(eps_p) R(epsdot_p) with

    g(eps_p) = sigma_y + H eps_p + B eps_p^n          (linear: B = 0; Ludwik power law)
    R(epsdot_p) = 1 + (epsdot_p / D)^(1/q)             (Cowper-Symonds; D = 0: R = 1)

Return mapping: backward Euler in the principal logarithmic strains (exact for the
exponential map of the flow rule, isotropy keeps the axes of b^e_trial):

    sigma_tr - 3 mu dep - g(eps_p,n + dep) R(dep / dt) = 0,
    dev tau = (1 - 3 mu dep / sigma_tr) dev tau_tr,
    F^p_{n+1} = F^p_n F^-1 M F,  M = sum_i exp(a_i) n_i (x) n_i, a_i = 3/2 dep t_i / sigma_tr

(``macro.material.strength.j2_step_general`` derives the F^p update). Linear hardening
without rate effect has the closed form dep = (sigma_tr - g_n) / (3 mu + H); otherwise a
safeguarded Newton-bisection on [0, (sigma_tr - g_n) / (3 mu)] (f(0) > 0 >= f(hi)).

Wave speed bound (for the stable step): c = sqrt((K + 4 mu / 3 + max_i |tau_i|) / rho0), the
Hencky bound of ``macro.material.elastic`` (the plastic tangent is softer).
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import hot, kernel
from macro.material.tensor2 import det_block, left_cauchy_green, sym2_eigen, sym2_from_principal

__all__ = ["JM_K", "JM_MU", "JM_RHO0", "JM_SIGMA_Y", "JM_H", "JM_B", "JM_N", "JM_D", "JM_Q",
           "JS_EPS_P", "JS_RATE", "JS_SIGMA_EQ", "JS_DW_P", "J2M_STATE_SIZE",
           "j2_metal_params", "j2_metal_initial_state", "j2_metal_update",
           "j2_metal_update_reference", "j2_metal_flow_stress"]

# params layout
JM_K = 0
"""Bulk modulus K [Pa]."""
JM_MU = 1
"""Shear modulus mu [Pa]."""
JM_RHO0 = 2
"""Reference density rho0 [kg/m3]."""
JM_SIGMA_Y = 3
"""Initial yield stress sigma_y [Pa]."""
JM_H = 4
"""Linear hardening modulus H [Pa] (d g / d eps_p of the linear part)."""
JM_B = 5
"""Power-law hardening coefficient B [Pa] (0: none)."""
JM_N = 6
"""Power-law hardening exponent n [-] (0 < n <= 1 typical)."""
JM_D = 7
"""Cowper-Symonds rate D [1/s] (0: rate independent)."""
JM_Q = 8
"""Cowper-Symonds exponent q [-]."""
J2M_N_PARAMS = 9

# state layout
JS_FP11 = 0
JS_FP12 = 1
JS_FP21 = 2
JS_FP22 = 3
JS_FP33 = 4
JS_EPS_P = 5
"""Equivalent plastic strain eps_p [-]."""
JS_RATE = 6
"""Plastic strain rate of the last step dep / dt [1/s]."""
JS_SIGMA_EQ = 7
"""Equivalent Kirchhoff stress sqrt(3/2)|dev tau| after the last step [Pa]."""
JS_DW_P = 8
"""Plastic work of the last step sigma_eq dep [J/m3 of reference volume]."""
J2M_STATE_SIZE = 9

_MAX_ITER = 100


def j2_metal_params(K, mu, rho0, sigma_y, H=0.0, B=0.0, n=1.0, D=0.0, q=1.0):
    """Validated params row (layout ``JM_*``): K, mu, sigma_y, B [Pa] > 0 / >= 0, rho0
    [kg/m3] > 0, H [Pa] >= 0, 0 < n <= 1 (only read with B > 0), D [1/s] >= 0, q > 0."""
    checks = [("K", K, " Pa", K > 0.0, "> 0"), ("mu", mu, " Pa", mu > 0.0, "> 0"),
              ("rho0", rho0, " kg/m3", rho0 > 0.0, "> 0"),
              ("sigma_y", sigma_y, " Pa", sigma_y > 0.0, "> 0"),
              ("hardening", H, " Pa", H >= 0.0, ">= 0"),
              ("power_coefficient", B, " Pa", B >= 0.0, ">= 0"),
              ("power_exponent", n, "", 0.0 < n <= 1.0, "0 < n <= 1"),
              ("rate_D", D, " 1/s", D >= 0.0, ">= 0 (0: rate independent)"),
              ("rate_q", q, "", q > 0.0, "> 0")]
    for name, val, unit, ok, allowed in checks:
        if not (np.isfinite(val) and ok):
            raise ValueError(f"{name} = {val}{unit} is out of range; allowed {allowed}")
    return np.array([K, mu, rho0, sigma_y, H, B, n, D, q], dtype=np.float64)


def j2_metal_initial_state():
    """State row at rest: F^p = I, eps_p = 0."""
    st = np.zeros(J2M_STATE_SIZE)
    st[JS_FP11] = st[JS_FP22] = st[JS_FP33] = 1.0
    return st


@kernel(inline=True)
def j2_metal_flow_stress(sigma_y, H, B, n, eps_p):
    """g(eps_p) = sigma_y + H eps_p + B eps_p^n [Pa] and dg/deps_p (inf at eps_p = 0 for
    n < 1 with B > 0)."""
    g = sigma_y + H * eps_p
    dg = H
    if B > 0.0:
        if eps_p > 0.0:
            pw = eps_p ** n
            g += B * pw
            dg += B * n * pw / eps_p
        else:
            dg = math.inf if n < 1.0 else H + B
    return g, dg


@kernel(inline=True)
def _rate_factor(D, q, rate):
    """(R, dR/drate) of Cowper-Symonds R = 1 + (rate / D)^(1/q); (1, 0) when D = 0."""
    if D <= 0.0:
        return 1.0, 0.0
    if rate <= 0.0:  # slope at zero rate: inf (q > 1), 1/D (q = 1), 0 (q < 1)
        if q > 1.0:
            return 1.0, math.inf
        return 1.0, 1.0 / D if q == 1.0 else 0.0
    r = (rate / D) ** (1.0 / q)
    return 1.0 + r, r / (q * rate)


@kernel
def _solve_dep(params, sig_tr, mu, eps_n, g_n, dt):
    """The plastic increment dep > 0 of the consistency condition (module docstring);
    NaN if not converged."""
    sigma_y = params[JM_SIGMA_Y]
    H = params[JM_H]
    B = params[JM_B]
    n = params[JM_N]
    D = params[JM_D]
    q = params[JM_Q]
    if B <= 0.0 and D <= 0.0:
        return (sig_tr - g_n) / (3.0 * mu + H)
    lo = 0.0
    hi = (sig_tr - g_n) / (3.0 * mu)
    x = hi
    tol = 1e-13 * sig_tr
    for _ in range(_MAX_ITER):
        g, dg = j2_metal_flow_stress(sigma_y, H, B, n, eps_n + x)
        R, dR = _rate_factor(D, q, x / dt)
        f = sig_tr - 3.0 * mu * x - g * R
        if abs(f) <= tol:
            return x
        if f > 0.0:
            lo = x
        else:
            hi = x
        if hi - lo <= 1e-15 * hi:
            return x
        df = -3.0 * mu - dg * R - g * dR / dt
        xn = x - f / df if math.isfinite(df) else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        x = xn
    return math.nan


@hot
def j2_metal_update(params, state, F11, F12, F21, F22, F33, dt):
    """(s11, s22, s33, s12 [Pa], c [m/s]) of the J2 metal for the block-diagonal F over
    the step dt [s]; ``state`` (``JS_*``) updated in place. NaN everywhere (state kept)
    for an inverted F, dt <= 0 or a failed return mapping."""
    nan = math.nan
    J = det_block(F11, F12, F21, F22, F33)
    if not (J > 0.0 and F33 > 0.0 and dt > 0.0):
        return nan, nan, nan, nan, nan
    K = params[JM_K]
    mu = params[JM_MU]
    p11 = state[JS_FP11]
    p12 = state[JS_FP12]
    p21 = state[JS_FP21]
    p22 = state[JS_FP22]
    p33 = state[JS_FP33]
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
    if not (b2 > 0.0 and e33 > 0.0):
        return nan, nan, nan, nan, nan
    l1 = 0.5 * math.log(b1)
    l2 = 0.5 * math.log(b2)
    l3 = math.log(e33)
    theta = l1 + l2 + l3
    em = theta / 3.0
    t1 = 2.0 * mu * (l1 - em)
    t2 = 2.0 * mu * (l2 - em)
    t3 = 2.0 * mu * (l3 - em)
    sig_tr = math.sqrt(1.5 * (t1 * t1 + t2 * t2 + t3 * t3))
    eps_n = state[JS_EPS_P]
    g_n, _ = j2_metal_flow_stress(params[JM_SIGMA_Y], params[JM_H], params[JM_B],
                                  params[JM_N], eps_n)
    scale = 1.0
    dep = 0.0
    if sig_tr > g_n:
        dep = _solve_dep(params, sig_tr, mu, eps_n, g_n, dt)
        if not math.isfinite(dep):
            return nan, nan, nan, nan, nan
        scale = 1.0 - 3.0 * mu * dep / sig_tr
        k = 1.5 * dep / sig_tr
        a1 = k * t1
        a2 = k * t2
        a3 = -(a1 + a2)
        m11, m22, m12 = sym2_from_principal(math.exp(a1), math.exp(a2), c2, s2t)
        f_det = F11 * F22 - F12 * F21
        h11 = m11 * F11 + m12 * F21
        h12 = m11 * F12 + m12 * F22
        h21 = m12 * F11 + m22 * F21
        h22 = m12 * F12 + m22 * F22
        g11 = (F22 * h11 - F12 * h21) / f_det
        g12 = (F22 * h12 - F12 * h22) / f_det
        g21 = (-F21 * h11 + F11 * h21) / f_det
        g22 = (-F21 * h12 + F11 * h22) / f_det
        state[JS_FP11] = p11 * g11 + p12 * g21
        state[JS_FP12] = p11 * g12 + p12 * g22
        state[JS_FP21] = p21 * g11 + p22 * g21
        state[JS_FP22] = p21 * g12 + p22 * g22
        state[JS_FP33] = p33 * math.exp(a3)
    state[JS_EPS_P] = eps_n + dep
    state[JS_RATE] = dep / dt
    state[JS_SIGMA_EQ] = scale * sig_tr
    state[JS_DW_P] = scale * sig_tr * dep
    tv = K * theta
    s1 = (tv + scale * t1) / J
    s2 = (tv + scale * t2) / J
    s11, s22, s12 = sym2_from_principal(s1, s2, c2, s2t)
    tau3 = tv + scale * t3
    tmax = max(abs(tv + scale * t1), abs(tv + scale * t2), abs(tau3))
    c = math.sqrt((K + 4.0 / 3.0 * mu + tmax) / params[JM_RHO0])
    return s11, s22, tau3 / J, s12, c


def j2_metal_update_reference(params, state, F11, F12, F21, F22, F33, dt):
    """NumPy/SciPy twin of :func:`j2_metal_update`: full 3x3 tensors in the intermediate
    configuration (C^e = F^eT F^e, Mandel stress, ``numpy.linalg.eigh``), the consistency
    condition by ``scipy.optimize.brentq``, F^p by ``scipy.linalg.expm``."""
    from scipy.linalg import expm
    from scipy.optimize import brentq

    nan = (math.nan,) * 5
    Fm = np.array([[F11, F12, 0.0], [F21, F22, 0.0], [0.0, 0.0, F33]])
    J = float(np.linalg.det(Fm))
    if not (J > 0.0 and F33 > 0.0 and dt > 0.0):
        return nan
    K, mu, rho0, sy, H, B, n, D, q = (float(v) for v in params[:J2M_N_PARAMS])
    Fp = np.array([[state[JS_FP11], state[JS_FP12], 0.0], [state[JS_FP21], state[JS_FP22], 0.0],
                   [0.0, 0.0, state[JS_FP33]]])

    def g(ep):
        return sy + H * ep + (B * ep ** n if B > 0.0 else 0.0)

    def rate(r):
        return 1.0 + (r / D) ** (1.0 / q) if D > 0.0 else 1.0

    def logm_sym(S):
        w, V = np.linalg.eigh(S)
        return V @ np.diag(0.5 * np.log(w)) @ V.T

    Fe = Fm @ np.linalg.inv(Fp)
    E = logm_sym(Fe.T @ Fe)
    theta = np.trace(E)
    M_tr = 2.0 * mu * (E - theta / 3.0 * np.eye(3))
    sig_tr = math.sqrt(1.5 * np.sum(M_tr * M_tr))
    eps_n = float(state[JS_EPS_P])
    dep = 0.0
    Fp_new = Fp
    if sig_tr > g(eps_n):
        def f(x):
            return sig_tr - 3.0 * mu * x - g(eps_n + x) * rate(x / dt)

        dep = brentq(f, 0.0, (sig_tr - g(eps_n)) / (3.0 * mu), xtol=1e-300,
                     rtol=4 * np.finfo(float).eps, maxiter=500)
        Fp_new = expm(1.5 * dep * M_tr / sig_tr) @ Fp
    Fe_new = Fm @ np.linalg.inv(Fp_new)
    be = logm_sym(Fe_new @ Fe_new.T)
    tau = K * np.trace(be) * np.eye(3) + 2.0 * mu * (be - np.trace(be) / 3.0 * np.eye(3))
    dev = tau - np.trace(tau) / 3.0 * np.eye(3)
    sig_eq = math.sqrt(1.5 * np.sum(dev * dev))
    state[JS_FP11], state[JS_FP12] = Fp_new[0, 0], Fp_new[0, 1]
    state[JS_FP21], state[JS_FP22], state[JS_FP33] = Fp_new[1, 0], Fp_new[1, 1], Fp_new[2, 2]
    state[JS_EPS_P] = eps_n + dep
    state[JS_RATE] = dep / dt
    state[JS_SIGMA_EQ] = sig_eq
    state[JS_DW_P] = sig_eq * dep
    s = tau / J
    c = math.sqrt((K + 4.0 / 3.0 * mu + float(np.max(np.abs(np.linalg.eigvalsh(tau))))) / rho0)
    return float(s[0, 0]), float(s[1, 1]), float(s[2, 2]), float(s[0, 1]), c
