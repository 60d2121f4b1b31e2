"""Plain-Python/SciPy reference twins of the porosity models
(``macro.material.porosity.strain``, ``macro.material.porosity.dynamic``).

Independent of the kernels where it matters: the epsilon-alpha distension by integrating
Spheral's rate form with ``solve_ivp`` and the tangent by central differences; the
dynamic sub-steps solved by ``scipy.optimize.brentq`` on a residual written with the
NumPy twins of Eq. 12 and of the Carroll-Holt curves. The sub-step rule is the same
algorithm (it is part of the method). The tests equate twins and kernels.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from macro.material.crush.carroll_holt import ch_full_pressure_np
from macro.material.crush.kinds import KIND_CH_DYNAMIC, KIND_CH_SIMPLE, KIND_EPS_ALPHA
from macro.material.crush.models import (
    DY_B,
    DY_CV,
    DY_MAX_SUB,
    DY_RES,
    DY_RTOL,
    DY_STATIC,
    EA_ALPHA0,
    EA_EPS_E,
)
from macro.material.eos.porous_hugoniot import (
    porous_hugoniot_dpdv_np,
    porous_hugoniot_pressure_np,
)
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
from macro.material.porosity.dynamic import DYN_SUB, DYN_U
from macro.material.porosity.strain import eps_alpha_of_strain_reference


def _bulk(ep, alpha):
    nu = ep[EP_NUS]
    phi = 1.0 - 1.0 / alpha
    bk = (1.0 + nu) / (2.0 * (1.0 - 2.0 * nu))
    return ep[EP_KS] * (1.0 - phi) ** 2 / (1.0 + bk * phi)


def _hug(ep, v_s):
    return float(porous_hugoniot_pressure_np(v_s, ep[EP_V0], ep[EP_VS0], ep[EP_Q], ep[EP_QEXP]))


def _hug_d(ep, v_s):
    return float(porous_hugoniot_dpdv_np(v_s, ep[EP_V0], ep[EP_VS0], ep[EP_Q], ep[EP_QEXP]))


def _fail(state, code):
    state[ST_STATUS] = code
    return math.nan, math.nan


def _store(state, alpha, v_s, J_p, p_un, J_un, J, vs_min, p, K, branch):
    state[ST_VSMIN_PREV] = state[ST_VSMIN]
    state[ST_ALPHA], state[ST_VS], state[ST_JP], state[ST_PUN] = alpha, v_s, J_p, p_un
    state[ST_JUN], state[ST_JN], state[ST_VSMIN], state[ST_P] = J_un, J, vs_min, p
    state[ST_KLOAD], state[ST_BRANCH], state[ST_ITER] = K, branch, 0


# ------------------------------------------------------------------ epsilon-alpha


def strain_porosity_update_reference(ep, law, J, state):
    """Twin of :func:`macro.material.porosity.strain.strain_porosity_update`."""
    ep = np.asarray(ep, dtype=float)
    v0, a0 = ep[EP_V0], float(law[EA_ALPHA0])
    if not (J > 0.0 and math.isfinite(J)):
        return _fail(state, STATUS_BAD_J)
    alpha, J_p, p_un, J_un = state[ST_ALPHA], state[ST_JP], state[ST_PUN], state[ST_JUN]
    K_load, vs_min = state[ST_KLOAD], state[ST_VSMIN]
    J_e = math.exp(float(law[EA_EPS_E]))

    def load_alpha(Jx):
        a = eps_alpha_of_strain_reference(law, math.log(Jx))
        return 1.0 if a <= 1.0 + ep[EP_DENSE_TOL] else a

    def load_p(Jx):
        return _hug(ep, Jx * v0 / load_alpha(Jx))

    h = 1e-7 * J
    if state[ST_DENSE] != 0.0:
        v_s = J * v0
        if v_s <= ep[EP_VSLIM]:
            return _fail(state, STATUS_BEYOND_POLE)
        p, K_t, branch = _hug(ep, v_s), -v_s * _hug_d(ep, v_s), BR_DENSE
        if J < J_p:
            J_p, p_un, K_load, vs_min = J, p, K_t, v_s
    elif J_p >= J_e and J > 1.0:
        alpha, J_un = a0, 1.0
        v_s = J * v0 / alpha
        K = _bulk(ep, alpha)
        p, K_t, branch = K * (1.0 / J - 1.0), K / J, BR_TENSION
    elif J < J_p or J_p >= J_e:
        alpha = load_alpha(J)
        v_s = J * v0 / alpha
        if v_s <= ep[EP_VSLIM]:
            return _fail(state, STATUS_BEYOND_POLE)
        p = _hug(ep, v_s)
        K_load = -J * (load_p(J + h) - load_p(J - h)) / (2 * h) if alpha > 1.0 else \
            -v_s * _hug_d(ep, v_s)
        K_t, branch = K_load, BR_LOAD
        if J < J_p:
            J_p, p_un, vs_min = J, p, min(vs_min, v_s)
        J_un = alpha / a0
        if J < J_e and J_un > J:
            K_t = max(K_t, J * p / (J_un - J))
        if alpha == 1.0:
            state[ST_DENSE], branch = 1.0, BR_DENSE
    elif J <= J_un:
        v_s = J * v0 / alpha
        if J_un > J_p:
            p, K_t = p_un * (J - J_un) / (J_p - J_un), max(J * p_un / (J_un - J_p), K_load)
        else:
            p, K_t = p_un, K_load
        branch = BR_LINE
    else:
        v_s = J * v0 / alpha
        K = _bulk(ep, alpha)
        p, K_t = K * (J_un / J - 1.0), K * J_un / J
        if J_un > J_p:
            K_t = max(K_t, J * p_un / (J_un - J_p))
        branch = BR_TENSION
    if not (math.isfinite(p) and math.isfinite(K_t)):
        return _fail(state, STATUS_NONFINITE)
    _store(state, alpha, v_s, J_p, p_un, J_un, J, vs_min, p, K_load, branch)
    return p, K_t


# ------------------------------------------------------------------ dynamic


def _static(law, alpha):
    """(p_s, dp_s/dalpha) of the static Carroll-Holt curve, NumPy formulas."""
    Y = float(law[1])
    if int(law[DY_STATIC]) == KIND_CH_SIMPLE:
        return (2.0 / 3.0) * Y * math.log(alpha / (alpha - 1.0)), \
            -(2.0 / 3.0) * Y / (alpha * (alpha - 1.0))
    p = float(ch_full_pressure_np(law[:3], alpha))
    d = 1e-6 * (alpha - 1.0)  # one-sided (second order): alpha0 ends the curve
    dp = (3.0 * p - 4.0 * float(ch_full_pressure_np(law[:3], alpha - d))
          + float(ch_full_pressure_np(law[:3], alpha - 2.0 * d))) / (2.0 * d)
    return p, dp


def _matrix(ep, J, alpha):
    """(Pi, dPi/dJ, dPi/dalpha) at frozen alpha; None beyond the pole of Eq. 12."""
    v0 = ep[EP_V0]
    a0 = v0 / ep[EP_VS0]
    J_un = alpha / a0
    if J <= J_un:
        v_s = J * v0 / alpha
        if v_s <= ep[EP_VSLIM] * (1.0 + 1e-12):
            return None
        dp = _hug_d(ep, v_s)
        return _hug(ep, v_s), dp * v0 / alpha, -dp * v_s / alpha
    K = _bulk(ep, alpha)
    return K * (J_un / J - 1.0), -K * J_un / J ** 2, K / (a0 * J)


def _g(alpha):
    return ((alpha - 1.0) ** (-1 / 3) - alpha ** (-1 / 3),
            (alpha - 1.0) ** (-4 / 3) - alpha ** (-4 / 3))


def _residual(ep, law, J, alpha, alpha_k, u_k, h):
    m = _matrix(ep, J, alpha)
    if m is None:
        return 1e300
    u = (alpha - alpha_k) / h
    g1, g4 = _g(alpha)
    B = law[DY_B]
    return (B * g1 * (u - u_k) / h - B * g4 * u * u / 6.0 + m[0] - _static(law, alpha)[0]
            + law[DY_CV] / (alpha * (alpha - 1.0)) * u)


def _substeps(ep, law, J, alpha, dt):
    m = _matrix(ep, J, alpha)
    if m is None:
        return 1
    k = m[2] - _static(law, alpha)[1]
    if not (k > 0.0 and math.isfinite(k)):
        return 1
    g1, _ = _g(alpha)
    tau = max(math.sqrt(law[DY_B] * g1 / k), law[DY_CV] / (alpha * (alpha - 1.0)) / k)
    if not tau > 0.0:
        return 1
    n = math.ceil(law[DY_RES] * dt / tau)
    return 1 if n > law[DY_MAX_SUB] else max(int(n), 1)


def dynamic_porosity_update_reference(ep, law, J, state, dt):
    """Twin of :func:`macro.material.porosity.dynamic.dynamic_porosity_update`."""
    ep = np.asarray(ep, dtype=float)
    v0 = ep[EP_V0]
    if not (J > 0.0 and math.isfinite(J)):
        return _fail(state, STATUS_BAD_J)
    alpha, u, J_n = float(state[ST_ALPHA]), float(state[DYN_U]), float(state[ST_JN])
    dense = state[ST_DENSE] != 0.0
    m = 1
    if not dense:
        m = _substeps(ep, law, J, alpha, dt)
        h = dt / m
        lo = 1.0 + ep[EP_DENSE_TOL]
        for i in range(m):
            Jk = J_n + (J - J_n) * (i + 1.0) / m

            def R(a, Jk=Jk, ak=alpha, uk=u):
                return _residual(ep, law, Jk, a, ak, uk, h)

            if not R(alpha) > 0.0:
                u = 0.0
                continue
            if lo >= alpha or not R(lo) < 0.0:
                dense, u = True, 0.0
                break
            tol = law[DY_RTOL] * (alpha - 1.0) + 1e-15
            a_new = brentq(R, lo, alpha, xtol=tol, rtol=4 * np.finfo(float).eps, maxiter=500)
            u = (a_new - alpha) / h
            alpha = a_new
    if dense:
        v_s = J * v0
        if v_s <= ep[EP_VSLIM] * (1.0 + 1e-12):
            return _fail(state, STATUS_BEYOND_POLE)
        p, K_t, branch, alpha = _hug(ep, v_s), -v_s * _hug_d(ep, v_s), BR_DENSE, 1.0
    else:
        mat = _matrix(ep, J, alpha)
        if mat is None:
            return _fail(state, STATUS_BEYOND_POLE)
        p, K_t = mat[0], -J * mat[1]
        v_s = J * v0 / alpha
        branch = BR_LOAD if alpha < state[ST_ALPHA] else (
            BR_LINE if J <= alpha * ep[EP_VS0] / v0 else BR_TENSION)
    if not (math.isfinite(p) and math.isfinite(K_t)):
        return _fail(state, STATUS_NONFINITE)
    J_p, p_un = (J, p) if J < state[ST_JP] else (state[ST_JP], state[ST_PUN])
    _store(state, alpha, v_s, J_p, p_un, alpha * ep[EP_VS0] / v0, J,
           min(state[ST_VSMIN], v_s), p, K_t, branch)
    state[ST_DENSE] = 1.0 if dense else 0.0
    state[DYN_U], state[DYN_SUB] = u, m
    return p, K_t


def porosity_model_update_reference(ep, kind, law, J, state, dt):
    """Twin of :func:`macro.material.porosity.models.porosity_model_update`."""
    if kind == KIND_CH_DYNAMIC:
        return dynamic_porosity_update_reference(ep, law, J, state, dt)
    if kind == KIND_EPS_ALPHA:
        return strain_porosity_update_reference(ep, law, J, state)
    return _fail(state, STATUS_NONFINITE)
