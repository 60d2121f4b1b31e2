"""The epsilon-alpha porosity model (Wuennemann, Collins & Melosh 2006, Icarus 180, 514;
Collins, Melosh & Wuennemann 2011, Int. J. Impact Eng. 38, 434; Spheral's
``StrainPorosity``, iSALE): the distension as a function of the volumetric strain.

Kind ``KIND_EPS_ALPHA``, params ``EA_*`` of ``macro.material.crush.models`` (Spheral's
names epsE, epsX, kappa, c0, cS0). With eps = ln J the volumetric strain of the porous
element (J = v/v0; no thermal part: the matrix here has no energy) and
chi(alpha) = 1 - k (alpha - 1), k = (1 - c0/cS0)/(alpha0 - 1) (the sound-speed ratio
interpolated linearly between c0/cS0 at alpha0 and 1 at alpha = 1):

    elastic      eps_e <= eps <= 0:  d alpha/d eps = alpha (1 - chi^2)      (reversible)
    exponential  eps_x <= eps < eps_e:  alpha = alpha_e exp(kappa (eps - eps_e))
    power law    eps_c <= eps < eps_x:  alpha = 1 + (alpha_x - 1) ((eps_c - eps)/(eps_c - eps_x))^2
    compacted    eps < eps_c:  alpha = 1,

alpha_e = alpha(eps_e), alpha_x = alpha_e exp(kappa (eps_x - eps_e)) and
eps_c = eps_x + 2 (1 - alpha_x)/(kappa alpha_x) (the slope is continuous at eps_x). The
elastic branch in closed form: 1 - chi^2 = k^2 (alpha - 1)(beta - alpha), beta = 1 + 2/k,

    eps(alpha) = [F(alpha) - F(alpha0)] / k^2,
    F(s) = -ln(s)/beta + ln(s - 1)/(beta - 1) - ln(beta - s)/(beta (beta - 1)),

inverted by a safeguarded Newton iteration. The pressure is Algorithm 1's: Eq. 12 at the
solid volume v_s = J v0/alpha on loading (no solve: alpha follows J), the unloading line
of Eq. 50 and the tension branch of Eq. 52 once the element has left the elastic regime;
inside it (J_p >= exp(eps_e)) the loading curve is retraced. Its loading tangent is
-J dp/dJ = -v_s p'(v_s) (1 - d ln alpha / d eps): chi^2 K_s elastically, so c0 sets the
porous elastic wave speed, sqrt(chi0^2 K_s / rho0) in our convention (p the solid's
pressure; Spheral's P_s/alpha gives c0 itself, docs/model/peer_laws.md).
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import hot
from macro.material.crush.models import (
    EA_ALPHA0,
    EA_ALPHA_E,
    EA_ALPHA_X,
    EA_BETA,
    EA_C0,
    EA_CS0,
    EA_EPS_C,
    EA_EPS_E,
    EA_EPS_X,
    EA_F0,
    EA_K,
    EA_KAPPA,
    EA_N_PARAMS,
)
from macro.material.eos.porous_hugoniot import porous_hugoniot_dpdv, porous_hugoniot_pressure
from macro.material.moduli import porous_bulk_modulus
from macro.material.porosity.algorithm1 import (
    BR_DENSE,
    BR_LINE,
    BR_LOAD,
    BR_TENSION,
    EP_DENSE_TOL,
    EP_KS,
    EP_NUS,
    EP_Q,
    EP_QEXP,
    EP_V0,
    EP_VS0,
    EP_VSLIM,
    ST_ALPHA,
    ST_BRANCH,
    ST_DENSE,
    ST_ITER,
    ST_JN,
    ST_JP,
    ST_JUN,
    ST_KLOAD,
    ST_P,
    ST_PUN,
    ST_STATUS,
    ST_VS,
    ST_VSMIN,
    ST_VSMIN_PREV,
    STATUS_BAD_J,
    STATUS_BEYOND_POLE,
    STATUS_NONFINITE,
)


@hot
def _elastic_F(law, s):
    b = law[EA_BETA]
    return -math.log(s) / b + math.log(s - 1.0) / (b - 1.0) - math.log(b - s) / (b * (b - 1.0))


@hot
def eps_alpha_elastic_strain(law, alpha):
    """eps(alpha) [-] of the elastic branch, alpha in (1, alpha0] (k > 0)."""
    k = law[EA_K]
    return (_elastic_F(law, alpha) - law[EA_F0]) / (k * k)


@hot
def _elastic_alpha(law, eps):
    """alpha on the elastic branch at strain eps in [eps_e, 0] (safeguarded Newton,
    eps(alpha) increasing; bracket [alpha_e, alpha0])."""
    k = law[EA_K]
    lo = law[EA_ALPHA_E]
    hi = law[EA_ALPHA0]
    x = hi * math.exp(eps)
    if not (lo < x < hi):
        x = 0.5 * (lo + hi)
    for _ in range(100):
        f = eps_alpha_elastic_strain(law, x) - eps
        if f > 0.0:
            hi = x
        else:
            lo = x
        d = 1.0 / (x * k * k * (x - 1.0) * (law[EA_BETA] - x))  # d eps / d alpha
        xn = x - f / d
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-15 * x or hi - lo <= 1e-15 * x:
            return xn
        x = xn
    return x


@hot
def eps_alpha_of_strain(law, eps):
    """(alpha, d alpha/d eps) of the epsilon-alpha law at the volumetric strain eps."""
    a0 = law[EA_ALPHA0]
    if eps >= 0.0:  # at rest (the elastic slope) or in tension (no change)
        if eps == 0.0 and law[EA_EPS_E] < 0.0:
            chi0 = 1.0 - law[EA_K] * (a0 - 1.0)
            return a0, a0 * (1.0 - chi0 * chi0)
        return a0, 0.0
    if eps >= law[EA_EPS_E]:
        k = law[EA_K]
        if k == 0.0:
            return a0, 0.0
        a = _elastic_alpha(law, eps)
        chi = 1.0 - k * (a - 1.0)
        return a, a * (1.0 - chi * chi)
    kappa = law[EA_KAPPA]
    if eps >= law[EA_EPS_X]:
        a = law[EA_ALPHA_E] * math.exp(kappa * (eps - law[EA_EPS_E]))
        return a, kappa * a
    ec = law[EA_EPS_C]
    if eps > ec:
        ax = law[EA_ALPHA_X]
        w = ec - law[EA_EPS_X]
        r = (ec - eps) / w
        return 1.0 + (ax - 1.0) * r * r, -2.0 * (ax - 1.0) * r / w  # w < 0
    return 1.0, 0.0


@hot
def _loading(ep, law, J):
    """(p, alpha, v_s, K_load, status) on the epsilon-alpha loading curve at J."""
    v0 = ep[EP_V0]
    alpha, dadeps = eps_alpha_of_strain(law, math.log(J))
    if alpha <= 1.0 + ep[EP_DENSE_TOL]:
        alpha = 1.0
        dadeps = 0.0
    v_s = J * v0 / alpha
    if v_s <= ep[EP_VSLIM] * (1.0 + 1e-12):
        return np.nan, np.nan, np.nan, np.nan, STATUS_BEYOND_POLE
    p = porous_hugoniot_pressure(v_s, v0, ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
    dp = porous_hugoniot_dpdv(v_s, v0, ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
    K = -v_s * dp * (1.0 - dadeps / alpha)
    return p, alpha, v_s, K, 0


@hot
def strain_porosity_update(eos_params, law_params, J, state):
    """The epsilon-alpha porosity update (module docstring): (p [Pa], K_t [Pa]); state
    (Algorithm 1's layout) updated in place; NaN and a status on failure."""
    ep = eos_params
    law = law_params
    v0 = ep[EP_V0]
    if not (J > 0.0 and math.isfinite(J)):
        state[ST_STATUS] = STATUS_BAD_J
        return np.nan, np.nan
    alpha = state[ST_ALPHA]
    J_p = state[ST_JP]
    p_un = state[ST_PUN]
    J_un = state[ST_JUN]
    K_load = state[ST_KLOAD]
    vs_min = state[ST_VSMIN]
    J_e = math.exp(law[EA_EPS_E])
    if state[ST_DENSE] != 0.0:
        v_s = J * v0
        if v_s <= ep[EP_VSLIM] * (1.0 + 1e-12):
            state[ST_STATUS] = STATUS_BEYOND_POLE
            return np.nan, np.nan
        p = porous_hugoniot_pressure(v_s, v0, ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
        K_t = -v_s * porous_hugoniot_dpdv(v_s, v0, ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
        branch = BR_DENSE
        if J < J_p:
            J_p = J
            p_un = p
            K_load = K_t
            vs_min = v_s
    elif J_p >= J_e and J > 1.0:
        # never left the elastic regime, in tension: alpha0 (the elastic branch is
        # reversible), Eq. 52 from J_un = 1
        alpha = law[EA_ALPHA0]
        J_un = 1.0
        v_s = J * v0 / alpha
        K = porous_bulk_modulus(ep[EP_KS], ep[EP_NUS], 1.0 - 1.0 / alpha)
        p = K * (1.0 / J - 1.0)
        K_t = K / J
        branch = BR_TENSION
    elif J < J_p or J_p >= J_e:
        # loading, or anywhere on the reversible elastic branch (J <= 1)
        p, alpha, v_s, K_load, status = _loading(ep, law, J)
        if status != 0:
            state[ST_STATUS] = status
            return np.nan, np.nan
        K_t = K_load
        branch = BR_LOAD
        if J < J_p:
            J_p = J
            p_un = p
            vs_min = min(vs_min, v_s)
        J_un = alpha / law[EA_ALPHA0]
        if J < J_e and J_un > J:
            K_t = max(K_t, J * p / (J_un - J))
        if alpha == 1.0:
            state[ST_DENSE] = 1.0
            branch = BR_DENSE
    elif J <= J_un:
        v_s = J * v0 / alpha
        if J_un > J_p:
            K_line = J * p_un / (J_un - J_p)
            p = p_un * (J - J_un) / (J_p - J_un)
        else:
            K_line = 0.0
            p = p_un
        K_t = max(K_line, K_load)
        branch = BR_LINE
    else:
        v_s = J * v0 / alpha
        K = porous_bulk_modulus(ep[EP_KS], ep[EP_NUS], 1.0 - 1.0 / alpha)
        p = K * (J_un / J - 1.0)
        K_t = K * J_un / J
        if J_un > J_p:
            K_t = max(K_t, J * p_un / (J_un - J_p))
        branch = BR_TENSION
    if not (math.isfinite(p) and math.isfinite(K_t)):
        state[ST_STATUS] = STATUS_NONFINITE
        return np.nan, np.nan
    state[ST_VSMIN_PREV] = state[ST_VSMIN]
    state[ST_ALPHA] = alpha
    state[ST_VS] = v_s
    state[ST_JP] = J_p
    state[ST_PUN] = p_un
    state[ST_JUN] = J_un
    state[ST_JN] = J
    state[ST_VSMIN] = vs_min
    state[ST_P] = p
    state[ST_KLOAD] = K_load
    state[ST_BRANCH] = branch
    state[ST_ITER] = 0
    return p, K_t


# ----------------------------------------------------------------- builder and twins


def _number(name, v):
    if isinstance(v, bool) or not isinstance(v, int | float | np.floating | np.integer) \
            or not math.isfinite(v):
        raise ValueError(f"epsilon_alpha: {name} = {v!r} is out of range; allowed a finite "
                         "number")
    return float(v)


def eps_alpha_params(alpha0, eps_e, eps_x, kappa, c0, cS0):
    """The params array of the epsilon-alpha law (Spheral's StrainPorosity names) after
    range checks: eps_x < eps_e <= 0, 0 < kappa <= 1, 0 < c0 <= cS0, alpha_x > 1."""
    alpha0, eps_e, eps_x, kappa, c0, cS0 = (
        _number(n, v) for n, v in (("alpha0", alpha0), ("eps_e", eps_e), ("eps_x", eps_x),
                                   ("kappa", kappa), ("c0", c0), ("cS0", cS0)))
    if not alpha0 > 1.0:
        raise ValueError(f"epsilon_alpha: alpha0 = {alpha0} is out of range; allowed > 1")
    if not -1.0 < eps_e <= 0.0:
        raise ValueError(f"epsilon_alpha: eps_e = {eps_e} is out of range; allowed "
                         "-1 < eps_e <= 0")
    if not -10.0 < eps_x < eps_e:
        raise ValueError(f"epsilon_alpha: eps_x = {eps_x} is out of range; allowed "
                         f"-10 < eps_x < eps_e = {eps_e}")
    if not 0.0 < kappa <= 1.0:
        raise ValueError(f"epsilon_alpha: kappa = {kappa} is out of range; allowed "
                         "0 < kappa <= 1")
    if not cS0 > 0.0:
        raise ValueError(f"epsilon_alpha: cS0 = {cS0} m/s is out of range; allowed > 0")
    if not 0.0 < c0 <= cS0:
        raise ValueError(f"epsilon_alpha: c0 = {c0} m/s is out of range; allowed "
                         f"0 < c0 <= cS0 = {cS0} m/s")
    out = np.zeros(EA_N_PARAMS)
    out[[EA_EPS_E, EA_EPS_X, EA_ALPHA0, EA_KAPPA, EA_C0, EA_CS0]] = \
        [eps_e, eps_x, alpha0, kappa, c0, cS0]
    k = (1.0 - c0 / cS0) / (alpha0 - 1.0)
    out[EA_K] = k
    if k > 0.0:
        beta = 1.0 + 2.0 / k
        out[EA_BETA] = beta
        out[EA_F0] = (-math.log(alpha0) / beta + math.log(alpha0 - 1.0) / (beta - 1.0)
                      - math.log(beta - alpha0) / (beta * (beta - 1.0)))
        out[EA_ALPHA_E] = 1.0 + 1e-300  # placeholder for the bracket of the first solve
        out[EA_ALPHA_E] = _alpha_e_closed(out, eps_e)
    else:
        out[EA_BETA] = np.inf
        out[EA_ALPHA_E] = alpha0
    ax = out[EA_ALPHA_E] * math.exp(kappa * (eps_x - eps_e))
    if not ax > 1.0:
        raise ValueError(f"epsilon_alpha: eps_x = {eps_x} is out of range; allowed alpha_x = "
                         f"alpha_e exp(kappa (eps_x - eps_e)) > 1 (here {ax:.6g}): eps_x > "
                         f"{eps_e - math.log(out[EA_ALPHA_E]) / kappa:.6g}")
    out[EA_ALPHA_X] = ax
    out[EA_EPS_C] = eps_x + 2.0 * (1.0 - ax) / (kappa * ax)
    return np.ascontiguousarray(out)


def _alpha_e_closed(law, eps_e):
    """alpha at eps_e on the elastic branch, by brentq on the closed form."""
    from scipy.optimize import brentq

    a0 = law[EA_ALPHA0]
    k, b, F0 = law[EA_K], law[EA_BETA], law[EA_F0]

    def g(a):
        F = -math.log(a) / b + math.log(a - 1.0) / (b - 1.0) - math.log(b - a) / (b * (b - 1.0))
        return (F - F0) / (k * k) - eps_e

    if eps_e == 0.0:
        return a0
    return float(brentq(g, 1.0 + 1e-15, a0, xtol=1e-15, rtol=1e-15))


def eps_alpha_of_strain_reference(law, eps):
    """SciPy twin of :func:`eps_alpha_of_strain`'s alpha: the elastic branch by
    integrating d alpha/d eps = alpha (1 - chi^2) (Spheral's rate form) with solve_ivp,
    the exponential and power-law regimes as Collins et al. (2011) print them."""
    from scipy.integrate import solve_ivp

    e_e, e_x, a0, kappa, c0, cS0 = (float(law[i]) for i in
                                    (EA_EPS_E, EA_EPS_X, EA_ALPHA0, EA_KAPPA, EA_C0, EA_CS0))

    def chi(a):
        return 1.0 - (1.0 - c0 / cS0) * (a - 1.0) / (a0 - 1.0)

    def elastic(e_end):
        if e_end == 0.0:
            return a0
        sol = solve_ivp(lambda _, y: [y[0] * (1.0 - chi(y[0]) ** 2)], (0.0, e_end), [a0],
                        rtol=1e-12, atol=1e-14, method="DOP853")
        return float(sol.y[0, -1])

    if eps >= 0.0:
        return a0
    if eps >= e_e:
        return elastic(eps)
    a_e = elastic(e_e)
    if eps >= e_x:
        return a_e * math.exp(kappa * (eps - e_e))
    a_x = a_e * math.exp(kappa * (e_x - e_e))
    e_c = e_x + 2.0 * (1.0 - a_x) / (kappa * a_x)
    if eps > e_c:
        return 1.0 + (a_x - 1.0) * ((e_c - eps) / (e_c - e_x)) ** 2
    return 1.0


def strain_initial_state(eos_params, law_params):
    """State row of an unloaded element (Algorithm 1's layout; K the elastic tangent
    chi0^2 K_s of the epsilon-alpha law at rest)."""
    from macro.material.porosity.algorithm1 import STATE_SIZE

    ep = np.ascontiguousarray(eos_params, dtype=np.float64)
    chi0 = law_params[EA_C0] / law_params[EA_CS0]
    v_s0, v0 = ep[EP_VS0], ep[EP_V0]
    s = np.zeros(STATE_SIZE)
    s[ST_ALPHA] = v0 / v_s0
    s[ST_VS] = v_s0
    s[ST_JP] = 1.0
    s[ST_JUN] = 1.0
    s[ST_JN] = 1.0
    s[ST_VSMIN] = v_s0
    s[ST_VSMIN_PREV] = v_s0
    s[ST_KLOAD] = -v_s0 * porous_hugoniot_dpdv(v_s0, v0, v_s0, ep[EP_Q], ep[EP_QEXP]) * chi0 ** 2
    s[ST_BRANCH] = BR_LINE
    return s
