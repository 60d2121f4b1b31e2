"""Dynamic pore collapse: the Carroll-Holt hollow sphere with micro-inertia and a viscous
matrix, an ODE for the distension alpha per element (kind ``KIND_CH_DYNAMIC``).

Per element and solver step the porous update (``macro.material.porosity.models``) calls

    p, K_t = dynamic_porosity_update(eos_params, law_params, J, state, dt)

with Algorithm 1's eos_params (built without the Eq. 30 fix), the ch_dynamic law params
(``macro.material.crush.models`` ``DY_*``) and a state row of Algorithm 1's layout
followed by ``DYN_U`` (d alpha/dt [1/s]) and ``DYN_SUB`` (sub-steps of the last update).

The hollow sphere (inner radius a, outer b, incompressible matrix, alpha = b^3/(b^3 - a^3))
under the outer pressure P obeys (docs/model/dynamic_pore_collapse.md)

    P = p_s(alpha) - (4 eta/3) alpha_dot / (alpha (alpha - 1))
        + B [ -alpha_ddot g1(alpha) + alpha_dot^2 g4(alpha) / 6 ],
    B = rho_s a0^2 / (3 (alpha0 - 1)^(2/3)),
    g1 = (alpha - 1)^(-1/3) - alpha^(-1/3),  g4 = (alpha - 1)^(-4/3) - alpha^(-4/3),

p_s the static Carroll-Holt curve (its quasi-static limit), a0 the initial pore radius,
eta the matrix viscosity. The outer pressure is the matrix's at the element's current
state, P = Pi(J, alpha): Eq. 12 (the porous Hugoniot) at v_s = J v0 / alpha while
J <= J_un = alpha/alpha0, Eq. 52 (K(phi) (J_un/J - 1)) in tension. Pores only close
(alpha_dot <= 0): with alpha_dot = 0 and P <= p_s(alpha) the pore is held.

Integration: backward Euler on (alpha, alpha_dot) over m sub-steps of the solver step
with J linear in time; each sub-step solves one scalar equation R(alpha') = 0 for the
new alpha by an Illinois iteration on a bracket grown from alpha_k downwards in steps of
4x (from the explicit predictor's distance, down to 1 + dense_tol); R(alpha_k) <= 0
holds the pore (the constraint). L-stable: a0 = eta = 0 gives R = Pi - p_s, the static
law exactly (Algorithm 1 without the fix), and a dynamic time scale far below the step
relaxes to it with the exact steady lag. m = ceil(DY_RES dt / tau) (tau the slower
linearised time scale, max(sqrt(M/k), c_v/k)) when that is at most DY_MAX_SUB, else 1.
The step the element returns for the stable step is the frozen tangent -J dPi/dJ at
fixed alpha (the matrix's own); the ODE never constrains the global step.

Failure: NaN and a STATUS_* code of Algorithm 1 in ``state[ST_STATUS]``, state unchanged.
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import hot
from macro.material.crush.carroll_holt import (
    ch_full_dpdalpha,
    ch_full_pressure,
    ch_simple_dpdalpha,
    ch_simple_pressure,
)
from macro.material.crush.kinds import KIND_CH_SIMPLE
from macro.material.crush.models import (
    DY_ALPHA0,
    DY_B,
    DY_CV,
    DY_MAX_SUB,
    DY_RES,
    DY_RTOL,
    DY_STATIC,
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
    STATE_SIZE,
    STATUS_BAD_J,
    STATUS_BEYOND_POLE,
    STATUS_NO_CONVERGENCE,
    STATUS_NONFINITE,
)

DYN_U = STATE_SIZE
"""State column: d alpha / dt [1/s] (<= 0)."""
DYN_SUB = STATE_SIZE + 1
"""State column: sub-steps of the last update."""
DYN_STATE_SIZE = STATE_SIZE + 2

_HUGE = 1e300
_MAXIT = 200


@hot
def static_resistance(law, alpha):
    """(p_s [Pa], dp_s/dalpha [Pa]) of the static Carroll-Holt curve of the law."""
    if int(law[DY_STATIC]) == KIND_CH_SIMPLE:
        return ch_simple_pressure(law, alpha), ch_simple_dpdalpha(law, alpha)
    return ch_full_pressure(law, alpha), ch_full_dpdalpha(law, alpha)


@hot
def matrix_pressure(ep, J, alpha):
    """(Pi, dPi/dJ, dPi/dalpha) [Pa]: the pressure of the element at (J, alpha) with
    alpha frozen: Eq. 12 at v_s = J v0/alpha for J <= alpha/alpha0, Eq. 52 beyond.
    Pi = +1e300 at or beyond the pole of Eq. 12 (the caller reports it)."""
    v0 = ep[EP_V0]
    a0 = v0 / ep[EP_VS0]
    J_un = alpha / a0
    if J <= J_un:
        v_s = J * v0 / alpha
        if v_s <= ep[EP_VSLIM] * (1.0 + 1e-12):
            return _HUGE, 0.0, 0.0
        p = porous_hugoniot_pressure(v_s, v0, ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
        dp = porous_hugoniot_dpdv(v_s, v0, ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
        return p, dp * v0 / alpha, -dp * v_s / alpha
    K = porous_bulk_modulus(ep[EP_KS], ep[EP_NUS], 1.0 - 1.0 / alpha)
    return K * (J_un / J - 1.0), -K * J_un / (J * J), K / (a0 * J)


@hot
def inertia_g1_g4(alpha):
    """(g1, g4) = ((alpha-1)^(-1/3) - alpha^(-1/3), (alpha-1)^(-4/3) - alpha^(-4/3))."""
    c1 = (alpha - 1.0) ** (-1.0 / 3.0)
    c0 = alpha ** (-1.0 / 3.0)
    return c1 - c0, c1 ** 4 - c0 ** 4


@hot
def _residual(ep, law, J, alpha, alpha_k, u_k, h):
    """R(alpha) of one backward-Euler sub-step ending at J (module docstring)."""
    u = (alpha - alpha_k) / h
    Pi, _, _ = matrix_pressure(ep, J, alpha)
    if Pi >= _HUGE:
        return _HUGE
    ps, _ = static_resistance(law, alpha)
    g1, g4 = inertia_g1_g4(alpha)
    B = law[DY_B]
    cv = law[DY_CV] / (alpha * (alpha - 1.0))
    return B * g1 * (u - u_k) / h - B * g4 * u * u / 6.0 + Pi - ps + cv * u


@hot
def dynamic_time_scale(ep, law, J, alpha):
    """tau [s]: the slower time scale of the linearised pore equation at (J, alpha),
    max(sqrt(M/k), c_v/k) with M = B g1, c_v = (4 eta/3)/(alpha (alpha - 1)) and the
    stiffness k = dPi/dalpha - dp_s/dalpha; 0 in the static limit."""
    _, _, dPa = matrix_pressure(ep, J, alpha)
    _, dps = static_resistance(law, alpha)
    k = dPa - dps
    if not (k > 0.0 and math.isfinite(k)):
        return 0.0
    g1, _ = inertia_g1_g4(alpha)
    M = law[DY_B] * g1
    cv = law[DY_CV] / (alpha * (alpha - 1.0))
    return max(math.sqrt(M / k), cv / k)


@hot
def substep_count(law, dt, tau):
    """Sub-steps of one solver step: ceil(DY_RES dt/tau) if at most DY_MAX_SUB, else 1
    (tau far below dt: backward Euler alone relaxes to the quasi-static state)."""
    if not (tau > 0.0) or dt <= 0.0:
        return 1
    m = math.ceil(law[DY_RES] * dt / tau)
    if m > law[DY_MAX_SUB]:
        return 1
    return max(int(m), 1)


@hot
def _substep(ep, law, J, alpha_k, u_k, h):
    """(alpha, u, iterations, status) of one backward-Euler sub-step; alpha = 1 when the
    pore closes within it."""
    r_hi = _residual(ep, law, J, alpha_k, alpha_k, u_k, h)
    if not (r_hi > 0.0):  # held: the matrix cannot push the pore closed (constraint)
        return alpha_k, 0.0, 0, 0
    lo = 1.0 + ep[EP_DENSE_TOL]
    if lo >= alpha_k:
        return 1.0, (1.0 - alpha_k) / h, 0, 0
    # bracket from above: steps of 4x from the explicit predictor's distance (the
    # residual spans decades towards alpha = 1, where a regula falsi on [lo, alpha_k]
    # creeps); the last step is the full bracket down to lo
    b = alpha_k
    fb = r_hi
    d = max(-u_k * h, 1e-6 * (alpha_k - 1.0))
    it = 0
    while True:
        a = alpha_k - d
        if a <= lo:
            a = lo
        fa = _residual(ep, law, J, a, alpha_k, u_k, h)
        it += 1
        if fa < 0.0 or a == lo:
            break
        if fa != fa:
            return alpha_k, u_k, it, STATUS_NONFINITE
        b = a
        fb = fa
        d *= 4.0
    if not (fa < 0.0):  # closes within the sub-step
        return 1.0, (1.0 - alpha_k) / h, it, 0
    tol = law[DY_RTOL] * (alpha_k - 1.0) + 1e-15
    side = 0
    x = b
    while b - a > tol:
        it += 1
        if it > _MAXIT:
            return alpha_k, u_k, it, STATUS_NO_CONVERGENCE
        if fb >= _HUGE:
            x = 0.5 * (a + b)
        else:
            x = (a * fb - b * fa) / (fb - fa)
            if not (a < x < b):
                x = 0.5 * (a + b)
        fx = _residual(ep, law, J, x, alpha_k, u_k, h)
        if fx != fx:
            return alpha_k, u_k, it, STATUS_NONFINITE
        if fx < 0.0:
            a = x
            fa = fx
            if side == -1:
                fb *= 0.5
            side = -1
        elif fx > 0.0:
            b = x
            fb = fx
            if side == 1:
                fa *= 0.5
            side = 1
        else:
            a = x
            b = x
    x = 0.5 * (a + b)
    return x, (x - alpha_k) / h, it, 0


@hot
def dynamic_porosity_update(eos_params, law_params, J, state, dt):
    """Dynamic Carroll-Holt pore collapse over one solver step: (p [Pa], K_t [Pa]).

    J = v/v0 at the end of the step, dt [s] the step (J linear in time over it); state
    updated in place (Algorithm 1's ST_* columns, then DYN_U, DYN_SUB). NaN and a status
    on failure, state unchanged."""
    ep = eos_params
    law = law_params
    v0 = ep[EP_V0]
    if not (J > 0.0 and math.isfinite(J)):
        state[ST_STATUS] = STATUS_BAD_J
        return np.nan, np.nan
    alpha = state[ST_ALPHA]
    u = state[DYN_U]
    J_n = state[ST_JN]
    its = 0
    m = 1
    dense = state[ST_DENSE] != 0.0
    if not dense:
        m = substep_count(law, dt, dynamic_time_scale(ep, law, J, alpha))
        h = dt / m if dt > 0.0 else 1.0
        for i in range(m):
            Jk = J_n + (J - J_n) * (i + 1.0) / m
            a_new, u, it, status = _substep(ep, law, Jk, alpha, u, h)
            its += it
            if status != 0:
                state[ST_STATUS] = status
                return np.nan, np.nan
            alpha = a_new
            if alpha == 1.0:
                dense = True
                u = 0.0
                break
    if dense:
        v_s = J * v0
        if v_s <= ep[EP_VSLIM] * (1.0 + 1e-12):
            state[ST_STATUS] = STATUS_BEYOND_POLE
            return np.nan, np.nan
        p = porous_hugoniot_pressure(v_s, v0, ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
        K_t = -v_s * porous_hugoniot_dpdv(v_s, v0, ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
        branch = BR_DENSE
        alpha = 1.0
    else:
        p, dPJ, _ = matrix_pressure(ep, J, alpha)
        if p >= _HUGE:
            state[ST_STATUS] = STATUS_BEYOND_POLE
            return np.nan, np.nan
        K_t = -J * dPJ
        v_s = J * v0 / alpha
        if alpha < state[ST_ALPHA]:
            branch = BR_LOAD
        elif J <= alpha * ep[EP_VS0] / v0:
            branch = BR_LINE
        else:
            branch = BR_TENSION
    if not (math.isfinite(p) and math.isfinite(K_t)):
        state[ST_STATUS] = STATUS_NONFINITE
        return np.nan, np.nan
    state[ST_VSMIN_PREV] = state[ST_VSMIN]
    if J < state[ST_JP]:
        state[ST_JP] = J
        state[ST_PUN] = p
    if v_s < state[ST_VSMIN]:
        state[ST_VSMIN] = v_s
    state[ST_ALPHA] = alpha
    state[ST_VS] = v_s
    state[ST_JUN] = alpha * ep[EP_VS0] / v0
    state[ST_JN] = J
    state[ST_P] = p
    state[ST_KLOAD] = K_t
    state[ST_BRANCH] = branch
    state[ST_ITER] = its
    state[ST_DENSE] = 1.0 if dense else 0.0
    state[DYN_U] = u
    state[DYN_SUB] = m
    return p, K_t


def dynamic_initial_state(eos_params):
    """State row of an unloaded element: alpha = alpha0, v_s = v_s0, J = J_p = J_un = 1,
    p = 0, K = the frozen tangent -v_s0 dp/dv_s of Eq. 12; alpha_dot = 0, no sub-steps."""
    ep = np.ascontiguousarray(eos_params, dtype=np.float64)
    v_s0, v0 = ep[EP_VS0], ep[EP_V0]
    s = np.zeros(DYN_STATE_SIZE)
    s[ST_ALPHA] = v0 / v_s0
    s[ST_VS] = v_s0
    s[ST_JP] = 1.0
    s[ST_JUN] = 1.0
    s[ST_JN] = 1.0
    s[ST_VSMIN] = v_s0
    s[ST_VSMIN_PREV] = v_s0
    s[ST_KLOAD] = -v_s0 * porous_hugoniot_dpdv(v_s0, v0, v_s0, ep[EP_Q], ep[EP_QEXP])
    s[ST_BRANCH] = BR_LINE
    return s


__all__ = ["DYN_U", "DYN_SUB", "DYN_STATE_SIZE", "DY_ALPHA0", "dynamic_porosity_update",
           "dynamic_initial_state", "matrix_pressure", "static_resistance",
           "dynamic_time_scale", "substep_count", "inertia_g1_g4"]
