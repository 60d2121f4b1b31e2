"""The steady compaction wave of dynamic pore collapse, computed independently of the
solver: jump conditions and the travelling-wave equation (docs/model/dynamic_pore_collapse.md).

Uniaxial strain, no strength, material at rest ahead (J = 1, p = 0, u = 0), a piston at
u_p behind, a simplified (rigid below p_crit) or full static Carroll-Holt curve p_s:

1. Precursor: the matrix compresses elastically at alpha0 until p = p_s(alpha0) (p_crit
   of the simplified curve): one shock from rest to (J1, P1 = p_s(alpha0)) with
   Pi(J1, alpha0) = P1, u1 = sqrt(P1 (1 - J1) / rho0), Lagrangian speed D1 = u1/(1 - J1).
2. Compaction wave, steady at Lagrangian speed D: for a profile f(X - D t) mass and
   momentum give u - u1 = D (J1 - J) and P - P1 = rho0 D^2 (J1 - J) (the Rayleigh line).
   Its end state is a static equilibrium: P2 = p_s(alpha2) = Pi(J2, alpha2), with
   u2 = u_p: one equation in alpha2 (:func:`compaction_jump`).
3. Inside the wave each particle obeys the hollow-sphere equation with the outer
   pressure on the Rayleigh line, P = P1 + rho0 D^2 (J1 - J) = Pi(J, alpha) (J(alpha) by
   brentq), an autonomous ODE for alpha(tau) from the saddle (alpha0, 0)
   (:func:`travelling_wave`); the profile in X is alpha(xi), xi = -D tau.

Pi(J, alpha) is Eq. 12 at v_s = J v0 / alpha (the NumPy twin), p_s the closed forms of
Eqs. 23/26, so nothing here calls the solver's kernels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from macro.material.crush.carroll_holt import ch_full_pressure_np
from macro.material.crush.kinds import KIND_CH_SIMPLE
from macro.material.crush.models import DY_B, DY_CV, DY_STATIC
from macro.material.eos.porous_hugoniot import porous_hugoniot_pressure_np
from macro.material.porosity.algorithm1 import EP_Q, EP_QEXP, EP_V0, EP_VS0, EP_VSLIM


@dataclass(frozen=True)
class CompactionJump:
    """States of the two-wave answer: precursor (J1, P1 [Pa], u1 [m/s], D1 [m/s]) and
    compaction wave (alpha2, J2, P2, D [m/s], Lagrangian speeds)."""

    J1: float
    P1: float
    u1: float
    D1: float
    alpha2: float
    J2: float
    P2: float
    D: float


def _static(law, alpha):
    if int(law[DY_STATIC]) == KIND_CH_SIMPLE:
        return (2.0 / 3.0) * float(law[1]) * math.log(alpha / (alpha - 1.0))
    return float(ch_full_pressure_np(law[:3], alpha))


def _Pi(ep, J, alpha):
    v_s = J * ep[EP_V0] / alpha
    return float(porous_hugoniot_pressure_np(v_s, ep[EP_V0], ep[EP_VS0], ep[EP_Q], ep[EP_QEXP]))


def _J_of_p(ep, alpha, p):
    """J with Pi(J, alpha) = p (Eq. 12 inverted at fixed alpha)."""
    lo = ep[EP_VSLIM] * (1.0 + 1e-9) * alpha / ep[EP_V0]
    return brentq(lambda J: _Pi(ep, J, alpha) - p, lo, alpha * ep[EP_VS0] / ep[EP_V0],
                  xtol=1e-15, rtol=1e-15)


def compaction_jump(ep, law, u_p) -> CompactionJump:
    """The precursor and the compaction-wave end state for a piston at u_p [m/s]
    (module docstring); ep: Algorithm 1's eos_params, law: ch_dynamic params."""
    v0 = ep[EP_V0]
    rho0 = 1.0 / v0
    a0 = v0 / ep[EP_VS0]
    P1 = _static(law, a0 * (1.0 - 1e-15)) if int(law[DY_STATIC]) == KIND_CH_SIMPLE else 0.0
    J1 = _J_of_p(ep, a0, P1) if P1 > 0.0 else 1.0
    u1 = math.sqrt(P1 * (1.0 - J1) / rho0)
    D1 = u1 / (1.0 - J1) if J1 < 1.0 else math.nan
    if not u_p > u1:
        raise ValueError(f"u_p = {u_p} m/s is out of range; allowed > u1 = {u1:.6g} m/s "
                         "(the precursor alone carries a slower piston)")

    def state2(a2):
        P2 = _static(law, a2)
        return P2, _J_of_p(ep, a2, P2)

    def f(a2):
        P2, J2 = state2(a2)
        return (P2 - P1) * (J1 - J2) / rho0 - (u_p - u1) ** 2

    a2 = brentq(f, 1.0 + 1e-9, a0 * (1.0 - 1e-9), xtol=1e-15, rtol=1e-15)
    P2, J2 = state2(a2)
    return CompactionJump(J1, P1, u1, D1, a2, J2, P2, (u_p - u1) / (J1 - J2))


def travelling_wave(ep, law, jump: CompactionJump, n=400, tau_max=None):
    """(xi [m], alpha, J, P [Pa]) across the steady compaction wave, xi = 0 where alpha
    is halfway between alpha0 and alpha2, xi > 0 ahead (towards the precursor);
    integrated by solve_ivp (DOP853) from the saddle (alpha0, 0) along its unstable
    direction until alpha is within 1e-6 (alpha0 - alpha2) of alpha2."""
    v0 = ep[EP_V0]
    rho0 = 1.0 / v0
    a0 = v0 / ep[EP_VS0]
    B, cv = float(law[DY_B]), float(law[DY_CV])
    P1, J1, D = jump.P1, jump.J1, jump.D
    k_ray = rho0 * D * D

    def J_of(alpha):  # on the Rayleigh line: Pi(J, alpha) = P1 + k_ray (J1 - J)
        lo = ep[EP_VSLIM] * (1.0 + 1e-9) * alpha / v0
        hi = alpha / a0  # Pi = 0 there (v_s = v_s0), below the line
        return brentq(lambda J: _Pi(ep, J, alpha) - P1 - k_ray * (J1 - J), lo, hi,
                      xtol=1e-15, rtol=1e-15)

    def drive(alpha):  # P - p_s along the line (> 0 closes the pore)
        J = J_of(alpha)
        return P1 + k_ray * (J1 - J) - _static(law, alpha)

    h = 1e-7 * (a0 - jump.alpha2)
    k = drive(a0 - h) / h  # stiffness of the saddle [Pa]: d(drive)/d(alpha0 - alpha)
    if B == 0.0:
        def rhs(_, y):
            a = y[0]
            return [-drive(a) * a * (a - 1.0) / cv]
        y0 = [a0 - 1e-9 * (a0 - jump.alpha2)]
        lam = k * a0 * (a0 - 1.0) / cv
    else:
        def rhs(_, y):
            a, u = y
            c1, c0 = (a - 1.0) ** (-1.0 / 3.0), a ** (-1.0 / 3.0)
            g1, g4 = c1 - c0, c1 ** 4 - c0 ** 4
            return [u, (-drive(a) - cv * u / (a * (a - 1.0)) + B * g4 * u * u / 6.0) / (B * g1)]
        # unstable direction of the saddle: M lam^2 + c lam - k = 0
        c1, c0 = (a0 - 1.0) ** (-1.0 / 3.0), a0 ** (-1.0 / 3.0)
        M, c = B * (c1 - c0), cv / (a0 * (a0 - 1.0))
        lam = (-c + math.sqrt(c * c + 4.0 * M * k)) / (2.0 * M)
        eps = 1e-9 * (a0 - jump.alpha2)
        y0 = [a0 - eps, -lam * eps]
    target = jump.alpha2 + 1e-6 * (a0 - jump.alpha2)

    def done(_, y):
        return y[0] - target

    done.terminal = True
    tau_max = 1e-3 if tau_max is None else tau_max
    # explicit: an implicit method's Jacobian would damp the departure from the saddle
    sol = solve_ivp(rhs, (0.0, tau_max), y0, method="DOP853", rtol=1e-10, atol=1e-14,
                    events=done, dense_output=True, first_step=0.01 / lam,
                    max_step=0.2 / lam)
    if sol.status != 1:
        raise RuntimeError(f"travelling_wave: alpha did not reach alpha2 within tau_max = "
                           f"{tau_max} s ({sol.message})")
    tau = np.linspace(0.0, sol.t[-1], n)
    alpha = sol.sol(tau)[0]
    J = np.array([J_of(float(a)) for a in alpha])
    P = P1 + k_ray * (J1 - J)
    mid = 0.5 * (a0 + jump.alpha2)
    tau_mid = float(np.interp(-mid, -alpha, tau))
    return -D * (tau - tau_mid), alpha, J, P


def wave_width(xi, alpha, lo=0.1, hi=0.9):
    """The lo-hi width [m] of a profile alpha(xi) rising from its smallest value (behind)
    to its largest (ahead), between the fractions lo and hi of the rise."""
    order = np.argsort(xi)
    x, a = np.asarray(xi)[order], np.asarray(alpha)[order]
    frac = (a - a.min()) / (a.max() - a.min())  # rising with x (alpha0 ahead)
    frac = np.maximum.accumulate(frac)  # monotone for interp (tiny ringing)
    return float(np.interp(hi, frac, x) - np.interp(lo, frac, x))
