"""Herrmann's p-alpha crush curve (Herrmann 1969, J. Appl. Phys. 40, 2490), as data.

Kind ``KIND_HERRMANN`` (``macro.material.crush.kinds``), params ``[Pe, Ps, alpha0, n]``
(slots ``HM_*``): Pe [Pa] the elastic limit (crushing starts), Ps [Pa] the pressure of
full compaction, alpha0 the initial distension (slot 2 as every law), n [-] the
exponent (Herrmann's quadratic law: n = 2; the names are those of Uintah's ``P_Alpha``
and of Spheral's ``PalphaPorosity``):

    alpha(p) = alpha0                                       p <= Pe
    alpha(p) = 1 + (alpha0 - 1) ((Ps - p) / (Ps - Pe))^n     Pe < p < Ps
    alpha(p) = 1                                             p >= Ps

and its inverse on the plastic branch

    p(alpha) = Ps - (Ps - Pe) ((alpha - 1) / (alpha0 - 1))^(1/n),   1 <= alpha <= alpha0,
    dp/dalpha = -(Ps - Pe) / (n (alpha0 - 1)) ((alpha - 1)/(alpha0 - 1))^(1/n - 1).

Like the simplified Carroll-Holt law the curve is rigid below Pe (p(alpha0) = Pe); the
elastic compression of the porous body below Pe, and the elastic unloading of
Herrmann's model (alpha constant), are Algorithm 1's (Eqs. 30, 50-52: the low-pressure
fix and the unloading line), not the crush curve's. Derivations and the Ni/Al defaults:
docs/model/peer_laws.md.
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import hot

HM_PE = 0
"""Herrmann params slot: elastic limit Pe [Pa], where crushing starts."""
HM_PS = 1
"""Herrmann params slot: full-compaction pressure Ps [Pa]."""
HM_ALPHA0 = 2
"""Herrmann params slot: initial distension alpha0 [-] (slot 2, as every law)."""
HM_N = 3
"""Herrmann params slot: exponent n [-] (2: Herrmann's quadratic law)."""
HM_N_PARAMS = 4


@hot
def herrmann_pressure(params, alpha):
    """p(alpha) [Pa]: Ps - (Ps - Pe) ((alpha - 1)/(alpha0 - 1))^(1/n) on [1, alpha0];
    Pe for alpha >= alpha0 (rigid below Pe), Ps for alpha <= 1."""
    pe = params[HM_PE]
    ps = params[HM_PS]
    a0 = params[HM_ALPHA0]
    if alpha >= a0:
        return pe
    if alpha <= 1.0:
        return ps
    return ps - (ps - pe) * ((alpha - 1.0) / (a0 - 1.0)) ** (1.0 / params[HM_N])


@hot
def herrmann_dpdalpha(params, alpha):
    """dp/dalpha [Pa] of the plastic branch (the value at alpha0 above it; -inf at
    alpha <= 1 for n > 1)."""
    pe = params[HM_PE]
    ps = params[HM_PS]
    a0 = params[HM_ALPHA0]
    n = params[HM_N]
    a = min(alpha, a0)
    if a <= 1.0:
        return -np.inf if n > 1.0 else -(ps - pe) / (n * (a0 - 1.0))
    return -(ps - pe) / (n * (a0 - 1.0)) * ((a - 1.0) / (a0 - 1.0)) ** (1.0 / n - 1.0)


@hot
def herrmann_alpha(params, p):
    """alpha(p): alpha0 for p <= Pe, 1 + (alpha0 - 1) ((Ps - p)/(Ps - Pe))^n up to Ps, then 1."""
    pe = params[HM_PE]
    ps = params[HM_PS]
    a0 = params[HM_ALPHA0]
    if p != p:
        return math.nan
    if p <= pe:
        return a0
    if p >= ps:
        return 1.0
    return 1.0 + (a0 - 1.0) * ((ps - p) / (ps - pe)) ** params[HM_N]


# ----------------------------------------------------------------- builders and twins


def herrmann_params(Pe, Ps, alpha0, n=2.0):
    """The params array [Pe, Ps, alpha0, n] after range checks (ValueError naming the
    key, the value and the allowed range)."""
    for name, v in (("Pe", Pe), ("Ps", Ps), ("alpha0", alpha0), ("n", n)):
        if isinstance(v, bool) or not isinstance(v, int | float | np.floating | np.integer) \
                or not math.isfinite(v):
            raise ValueError(f"herrmann: {name} = {v!r} is out of range; allowed a finite "
                             "number")
    if not Pe >= 0.0:
        raise ValueError(f"herrmann: Pe = {Pe} Pa is out of range; allowed >= 0")
    if not Ps > Pe:
        raise ValueError(f"herrmann: Ps = {Ps} Pa is out of range; allowed > Pe = {Pe} Pa")
    if not alpha0 > 1.0:
        raise ValueError(f"herrmann: alpha0 = {alpha0} is out of range; allowed > 1")
    if not 0.5 <= n <= 10.0:
        raise ValueError(f"herrmann: n = {n} is out of range; allowed 0.5 <= n <= 10")
    return np.ascontiguousarray([Pe, Ps, alpha0, n], dtype=np.float64)


def herrmann_alpha_np(params, p):
    """NumPy twin of :func:`herrmann_alpha` (array p), written with np.clip."""
    pe, ps, a0, n = (float(x) for x in params)
    p = np.asarray(p, dtype=float)
    x = np.clip((ps - p) / (ps - pe), 0.0, 1.0)
    return 1.0 + (a0 - 1.0) * x ** n


def herrmann_pressure_np(params, alpha):
    """NumPy twin of :func:`herrmann_pressure` (array alpha)."""
    pe, ps, a0, n = (float(x) for x in params)
    a = np.asarray(alpha, dtype=float)
    r = np.clip((a - 1.0) / (a0 - 1.0), 0.0, 1.0)
    return ps - (ps - pe) * r ** (1.0 / n)
