"""Energy of Algorithm 1's path: the stored (recoverable) volumetric energy of a state and
the heat dissipated by one update (docs/model/thermal.md, "Heating from the work").

Per unit mass of the porous material (v0 = alpha0 v_s0 its initial specific volume,
v = J v0), the volumetric work of one update from (J_n, p_n) to (J, p) is the trapezoid

    W = 1/2 (p_n + p) (J_n - J) v0                                   [J/kg]

(the same rule the bar's work integral applies to its axial stress, so that the two
books agree step by step). The stored energy E(state) is the work the element returns when
it is unloaded to p = 0 along the model's own unloading path from its current state:

* loading point or unloading line (J <= J_un, Eq. 50): the straight line to (J_un, 0),
  E = 1/2 p (J_un - J) v0;
* tension (J > J_un, Eqs. 51-52 as used: p = K(phi) (J_un/J - 1)):
  E = -int_{J_un}^{J} p v0 dJ' = K v0 [J - J_un - J_un ln(J/J_un)] >= 0;
* dense (alpha = 1, p = p_H(J v0) of Eq. 12 both ways): E = int_{v_s}^{v_s0} p_H(v) dv
  (12-point Gauss-Legendre; v_s0 is where Eq. 12 gives p = 0).

The heat of the update is the work not stored, q = W - (E - E_n). The elastic branches
(the line, tension, dense) return what they take, so an update that stays on one of them
dissipates nothing (q = 0 by definition; the trapezoid is exact on the line and its
O(dJ^3) error on the curved branches is not booked). Loading steps (a new minimum of J)
and branch changes book W - dE: the work done by pore collapse that the unloading line
cannot give back. On the low-pressure branch below the crush onset loading and
unloading follow the same line (alpha = alpha0, J_un = 1), so q = 0 there to rounding.
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import hot
from macro.material.eos.porous_hugoniot import (
    porous_hugoniot_pressure,
    porous_hugoniot_pressure_np,
)
from macro.material.moduli import porous_bulk_modulus
from macro.material.porosity.algorithm1 import (
    BR_DENSE,
    BR_LOAD,
    EP_KS,
    EP_NUS,
    EP_Q,
    EP_QEXP,
    EP_V0,
    EP_VS0,
    ST_ALPHA,
    ST_BRANCH,
    ST_DENSE,
    ST_JN,
    ST_JUN,
    ST_P,
    ST_VS,
)

_X, _W = np.polynomial.legendre.leggauss(12)
GL_NODES = tuple(float(x) for x in _X)
"""Gauss-Legendre nodes on [-1, 1] of the dense stored energy (12 points)."""
GL_WEIGHTS = tuple(float(w) for w in _W)


@hot
def dense_stored_energy(ep, v_s):
    """int_{v_s}^{v_s0} p_H(v) dv [J/kg]: the work a dense element returns when unloaded
    along Eq. 12 (with Algorithm 1's v0) to p = 0 at v_s0 (12-point Gauss-Legendre;
    >= 0 on both sides of v_s0)."""
    a = v_s
    b = ep[EP_VS0]
    half = 0.5 * (b - a)
    mid = 0.5 * (b + a)
    s = 0.0
    for k in range(12):
        s += GL_WEIGHTS[k] * porous_hugoniot_pressure(mid + half * GL_NODES[k], ep[EP_V0],
                                                      ep[EP_VS0], ep[EP_Q], ep[EP_QEXP])
    return half * s


@hot
def stored_volumetric_energy(ep, state):
    """E [J/kg]: the volumetric work the element returns when unloaded to p = 0 along
    Algorithm 1's unloading path from ``state`` (a porosity state row; module docstring)."""
    v0 = ep[EP_V0]
    if state[ST_DENSE] != 0.0:
        return dense_stored_energy(ep, state[ST_VS])
    J = state[ST_JN]
    J_un = state[ST_JUN]
    if J <= J_un:
        return 0.5 * state[ST_P] * (J_un - J) * v0
    K = porous_bulk_modulus(ep[EP_KS], ep[EP_NUS], 1.0 - 1.0 / state[ST_ALPHA])
    return K * v0 * (J - J_un - J_un * math.log(J / J_un))


@hot
def volumetric_dissipation(ep, state, branch_n, J_n, p_n, E_n):
    """Heat q [J/kg] of one Algorithm 1 update: the work W = (p_n + p)(J_n - J) v0 / 2
    minus the rise of the stored energy, E(state) - E_n; 0 for an update that stays on an
    elastic branch (the unloading line, tension) or on the dense branch.

    ``state`` is the row after the update; branch_n, J_n, p_n [Pa] the branch code, J
    and pressure of the row before it, E_n [J/kg] its stored energy
    (:func:`stored_volumetric_energy`; unused when the row was dense).
    """
    br = state[ST_BRANCH]
    if branch_n == BR_DENSE or (br == branch_n and br != BR_LOAD):
        return 0.0
    W = 0.5 * (p_n + state[ST_P]) * (J_n - state[ST_JN]) * ep[EP_V0]
    return W - (stored_volumetric_energy(ep, state) - E_n)


# ---------------------------------------------------------------- NumPy (vectorised)


def stored_volumetric_energy_np(ep, states):
    """:func:`stored_volumetric_energy` of every row of ``states`` (NumPy, float64 [J/kg]);
    the dense branch by NumPy Gauss-Legendre on the NumPy twin of Eq. 12. The reference
    twin of the kernel and the stored energy of the result files' energy balance."""
    from macro.material.moduli import porous_bulk_modulus as _kb

    ep = np.asarray(ep, dtype=np.float64)
    s = np.atleast_2d(np.asarray(states, dtype=np.float64))
    v0, vs0 = ep[EP_V0], ep[EP_VS0]
    J, J_un, p = s[:, ST_JN], s[:, ST_JUN], s[:, ST_P]
    dense = s[:, ST_DENSE] != 0.0
    out = np.where(J <= J_un, 0.5 * p * (J_un - J) * v0, 0.0)
    ten = (~dense) & (J > J_un)
    if ten.any():
        kb = getattr(_kb, "py_func", _kb)
        phi = 1.0 - 1.0 / s[ten, ST_ALPHA]
        K = np.array([kb(ep[EP_KS], ep[EP_NUS], f) for f in phi])
        Jt, Ju = J[ten], J_un[ten]
        out[ten] = K * v0 * (Jt - Ju - Ju * np.log(Jt / Ju))
    if dense.any():
        a = s[dense, ST_VS][:, None]
        half, mid = 0.5 * (vs0 - a), 0.5 * (vs0 + a)
        v = mid + half * _X[None, :]
        pv = porous_hugoniot_pressure_np(v, v0, vs0, ep[EP_Q], ep[EP_QEXP])
        out[dense] = half[:, 0] * (pv @ _W)
    return out
