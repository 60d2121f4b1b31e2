"""Mie-Gruneisen steel (the plunger) with an elastic Hencky deviator and no plasticity.

Paper Section 4: "the steel plunger is modeled with a Mie-Gruneisen shock EOS with no
underlying model for plasticity". The EOS is referenced to the linear Us-up Hugoniot
(Us = c0 + s up) of the material at rest (p0 = 0, e0 = 0) with Gamma rho = Gamma0 rho0:

    eta = 1 - rho0 / rho = 1 - J                       (compression, J = det F)
    p_H(eta) = rho0 c0^2 eta / (1 - s eta)^2           (eta >= 0; Rankine-Hugoniot)
    e_H(eta) = p_H eta / (2 rho0)                      (Rankine-Hugoniot energy)
    p(J, e)  = p_H(eta) + Gamma0 rho0 (e - e_H(eta))   (Gamma / v = Gamma0 / v0)

Tension branch (eta < 0): the same formulas with s = 0, i.e. the linear reference
p_r = rho0 c0^2 eta, e_r = p_r eta / (2 rho0): continuous with its first derivative at
eta = 0, and free of the pole of the Hugoniot at eta = 1/s (which lies in compression).

Energy update (state row): trapezoid of the volumetric work with the new pressure,
    e1 = e0 - (p0 + p1) / 2 (v1 - v0),  v = J / rho0,
closed form because p is linear in e: with p1 = A(J1) + B e1, A = p_r - B e_r, B = Gamma0 rho0,
    e1 = (e0 - (p0 + A) dv / 2) / (1 + B dv / 2).
A single step from rest onto a compressed state is therefore exactly the Rankine-Hugoniot
energy jump.

Sound speed: c_b^2 = (dp/drho)_s = (dp/drho)_e + (dp/de)_rho p / rho^2
    = rho0 / rho^2 [p_r'(eta) - B e_r'(eta)] + B p / rho^2,
p_H'(eta) = rho0 c0^2 (1 + s eta) / (1 - s eta)^3, e_r' = (p_r' eta + p_r) / (2 rho0).
The returned longitudinal speed adds the Hencky deviator's tangent (see
``docs/model/plunger_projectile.md``): c^2 = c_b^2 + (4/3 mu + |tau'_11|) / rho0.
"""

import math

import numpy as np

from macro.jit import hot, kernel
from macro.material.tensor2 import det_block, left_cauchy_green, sym2_eigen, sym2_from_principal

__all__ = [
    "MG_RHO0",
    "MG_C0",
    "MG_S",
    "MG_GAMMA0",
    "MG_MU",
    "MG_E",
    "MG_J",
    "MG_P",
    "mie_gruneisen_params",
    "mie_gruneisen_state_size",
    "mie_gruneisen_initial_state",
    "mie_gruneisen_update",
    "mie_gruneisen_step",
    "mie_gruneisen_update_reference",
    "mie_gruneisen_reference_curve",
    "mie_gruneisen_pressure",
    "hugoniot_pressure",
]

# params layout
MG_RHO0 = 0
"""Reference density rho0 [kg/m^3]."""
MG_C0 = 1
"""Hugoniot intercept c0 [m/s] of Us = c0 + s up."""
MG_S = 2
"""Hugoniot slope s [-]."""
MG_GAMMA0 = 3
"""Gruneisen parameter at the reference state Gamma0 [-] (Gamma rho = Gamma0 rho0)."""
MG_MU = 4
"""Shear modulus mu [Pa] of the elastic (Hencky) deviator."""
_N_PARAMS = 5

# state row layout
MG_E = 0
"""Specific internal energy e [J/kg] (volumetric work only)."""
MG_J = 1
"""det F at the end of the last step [-] (1 at rest)."""
MG_P = 2
"""Pressure at the end of the last step [Pa]."""
_N_STATE = 3


def mie_gruneisen_params(rho0, c0, s, gamma0, mu):
    """Validated float64 params array ``[rho0, c0, s, gamma0, mu]`` (layout MG_*).

    rho0 [kg/m^3] > 0, c0 [m/s] > 0, s [-] >= 0, gamma0 [-] >= 0, mu [Pa] >= 0.
    """
    checks = [
        ("rho0", rho0, "kg/m^3", rho0 > 0.0, "> 0"),
        ("c0", c0, "m/s", c0 > 0.0, "> 0"),
        ("s", s, "", s >= 0.0, ">= 0"),
        ("gamma0", gamma0, "", gamma0 >= 0.0, ">= 0"),
        ("mu", mu, "Pa", mu >= 0.0, ">= 0"),
    ]
    for name, val, unit, ok, allowed in checks:
        if not (np.isfinite(val) and ok):
            u = f" {unit}" if unit else ""
            raise ValueError(f"{name} = {val}{u} is out of range; allowed {allowed} (finite)")
    return np.array([rho0, c0, s, gamma0, mu], dtype=np.float64)


def mie_gruneisen_state_size():
    """Length of the state row of :func:`mie_gruneisen_update`."""
    return _N_STATE


def mie_gruneisen_initial_state():
    """State row of the material at rest: e = 0, J = 1, p = 0."""
    st = np.zeros(_N_STATE, dtype=np.float64)
    st[MG_J] = 1.0
    return st


@kernel
def mie_gruneisen_reference_curve(params, J):
    """Reference curve (p_r [Pa], e_r [J/kg], dp_r/deta [Pa], de_r/deta [J/kg]) at J.

    The principal Hugoniot for eta = 1 - J >= 0, its s = 0 linearisation in tension.
    NaN at or beyond the Hugoniot's pole s eta >= 1.
    """
    return _reference_curve(params[MG_RHO0], params[MG_C0], params[MG_S], J)


@kernel
def _reference_curve(rho0, c0, s_hug, J):
    """:func:`mie_gruneisen_reference_curve` from scalars (rho0 [kg/m3], c0 [m/s], s)."""
    k0 = rho0 * c0 ** 2
    eta = 1.0 - J
    s = s_hug if eta >= 0.0 else 0.0
    d = 1.0 - s * eta
    if not d > 0.0:
        return math.nan, math.nan, math.nan, math.nan
    p_r = k0 * eta / (d * d)
    dp_r = k0 * (1.0 + s * eta) / (d * d * d)
    e_r = p_r * eta / (2.0 * rho0)
    de_r = (dp_r * eta + p_r) / (2.0 * rho0)
    return p_r, e_r, dp_r, de_r


@kernel
def mie_gruneisen_pressure(params, J, e):
    """Mie-Gruneisen pressure p(J, e) [Pa], e specific internal energy [J/kg]."""
    p_r, e_r, _, _ = mie_gruneisen_reference_curve(params, J)
    return p_r + params[MG_GAMMA0] * params[MG_RHO0] * (e - e_r)


@kernel
def hugoniot_pressure(params, J):
    """Pressure on the principal Hugoniot p_H(J) [Pa] (tension: the linear branch)."""
    return mie_gruneisen_reference_curve(params, J)[0]


@hot(inline=True)
def mie_gruneisen_update(params, state, F11, F12, F21, F22, F33):
    """Advance the plunger material to the block-diagonal F; Cauchy stress and c.

    Returns (s11, s22, s33, s12) [Pa] = -p I + 2 mu dev(log V) / J (V the left stretch;
    log V = log F for a diagonal F) and c [m/s], the current (spatial) longitudinal wave
    speed for the stable time step. Updates ``state`` in place (e by the trapezoidal
    volumetric work, J, p). Invalid kinematics (a stretch <= 0, the Hugoniot pole, a
    vanishing energy denominator) give NaN everywhere and leave the state untouched; the
    caller checks finiteness.
    """
    nan = math.nan
    if F12 == 0.0 and F21 == 0.0:
        s11, s22, s33, c, e1, J, p1 = mie_gruneisen_step(
            params[MG_RHO0], params[MG_C0], params[MG_S], params[MG_GAMMA0], params[MG_MU],
            state[MG_E], state[MG_J], state[MG_P], F11, F22, F33)
        s12 = 0.0 if not math.isnan(J) else nan
    else:
        J = det_block(F11, F12, F21, F22, F33)
        if not (J > 0.0 and F33 > 0.0):
            return nan, nan, nan, nan, nan
        rho0 = params[MG_RHO0]
        mu = params[MG_MU]
        e1, p1, cb2 = _volumetric_step(rho0, params[MG_C0], params[MG_S], params[MG_GAMMA0],
                                       state[MG_E], state[MG_J], state[MG_P], J)
        b11, b22, b12, b33 = left_cauchy_green(F11, F12, F21, F22, F33)
        b1, b2, c2, s2t = sym2_eigen(b11, b22, b12)
        l1 = 0.5 * math.log(b1)
        l2 = 0.5 * math.log(b2)
        l3 = math.log(F33)
        m = (l1 + l2 + l3) / 3.0
        t1 = 2.0 * mu * (l1 - m)
        t2 = 2.0 * mu * (l2 - m)
        t3 = 2.0 * mu * (l3 - m)
        d11, d22, s12 = sym2_from_principal(t1 / J, t2 / J, c2, s2t)
        s11 = -p1 + d11
        s22 = -p1 + d22
        s33 = -p1 + t3 / J
        c = math.sqrt(cb2 + (4.0 / 3.0 * mu + max(abs(t1), abs(t2), abs(t3))) / rho0)
    if not math.isnan(J):  # NaN J marks the early (invalid input) returns
        state[MG_E] = e1
        state[MG_J] = J
        state[MG_P] = p1
    return s11, s22, s33, s12, c


@kernel
def _volumetric_step(rho0, c0, s_hug, gamma0, e0, J0, p0, J):
    """(e1 [J/kg], p1 [Pa], c_b^2 [m2/s2]) of the trapezoidal energy update to J (NaN on
    the Hugoniot pole or a vanishing denominator); the bulk part of
    :func:`mie_gruneisen_step` for a general F."""
    nan = math.nan
    B = gamma0 * rho0
    p_r, e_r, dp_r, de_r = _reference_curve(rho0, c0, s_hug, J)
    if not math.isfinite(p_r):
        return nan, nan, nan
    dv = (J - J0) / rho0
    A = p_r - B * e_r
    den = 1.0 + 0.5 * B * dv
    if not den > 0.0:
        return nan, nan, nan
    e1 = (e0 - 0.5 * (p0 + A) * dv) / den
    p1 = A + B * e1
    rho = rho0 / J
    cb2 = (rho0 * (dp_r - B * de_r) + B * p1) / (rho * rho)
    if cb2 < 0.0:
        cb2 = 0.0
    return e1, p1, cb2


@kernel
def mie_gruneisen_step(rho0, c0, s_hug, gamma0, mu, e0, J0, p0, F11, F22, F33):
    """:func:`mie_gruneisen_update` on scalars: params (rho0 [kg/m3], c0 [m/s], s, Gamma0,
    mu [Pa]) and the state (e0 [J/kg], J0, p0 [Pa]) in, (s11, s22, s33, c, e1, J, p1)
    out, all NaN on invalid input. Scalars only, so the solver's element loop calls it
    without array reference counting.
    """
    nan = math.nan
    if not (F11 > 0.0 and F22 > 0.0 and F33 > 0.0):
        return nan, nan, nan, nan, nan, nan, nan
    B = gamma0 * rho0
    J = F11 * F22 * F33
    p_r, e_r, dp_r, de_r = _reference_curve(rho0, c0, s_hug, J)
    if not math.isfinite(p_r):
        return nan, nan, nan, nan, nan, nan, nan
    # trapezoidal energy update, closed form (p linear in e)
    dv = (J - J0) / rho0
    A = p_r - B * e_r
    den = 1.0 + 0.5 * B * dv
    if not den > 0.0:
        return nan, nan, nan, nan, nan, nan, nan
    e1 = (e0 - 0.5 * (p0 + A) * dv) / den
    p1 = A + B * e1
    # Hencky deviator, Kirchhoff then Cauchy
    l1 = math.log(F11)
    l2 = math.log(F22)
    l3 = math.log(F33)
    m = (l1 + l2 + l3) / 3.0
    t1 = 2.0 * mu * (l1 - m)
    t2 = 2.0 * mu * (l2 - m)
    t3 = 2.0 * mu * (l3 - m)
    # isentropic bulk sound speed and the deviator's tangent
    rho = rho0 / J
    cb2 = (rho0 * (dp_r - B * de_r) + B * p1) / (rho * rho)
    if cb2 < 0.0:
        cb2 = 0.0
    c = math.sqrt(cb2 + (4.0 / 3.0 * mu + max(abs(t1), abs(t2), abs(t3))) / rho0)
    return -p1 + t1 / J, -p1 + t2 / J, -p1 + t3 / J, c, e1, J, p1


def mie_gruneisen_update_reference(params, state, F11, F12, F21, F22, F33):
    """Reference twin of :func:`mie_gruneisen_update` (same signature and result).

    Independent path: the implicit trapezoid e1 = e0 - (p0 + p(J1, e1)) dv / 2 is solved
    with scipy's brentq, the bulk sound speed is (dp/drho)_s by a central difference along
    the isentrope de = p drho / rho^2, and the deviator uses NumPy.
    """
    from scipy.optimize import brentq

    nan = math.nan
    Fm = np.array([[F11, F12, 0.0], [F21, F22, 0.0], [0.0, 0.0, F33]], dtype=np.float64)
    J = float(np.linalg.det(Fm))
    if not (J > 0.0 and F33 > 0.0 and (F12 != 0.0 or F21 != 0.0 or min(F11, F22) > 0.0)):
        return nan, nan, nan, nan, nan
    rho0 = params[MG_RHO0]
    mu = params[MG_MU]

    def p_of(Jx, e):
        return float(mie_gruneisen_pressure(params, Jx, e))

    if not np.isfinite(p_of(J, 0.0)):
        return nan, nan, nan, nan, nan
    e0, p0 = state[MG_E], state[MG_P]
    dv = (J - state[MG_J]) / rho0
    if not 1.0 + 0.5 * params[MG_GAMMA0] * rho0 * dv > 0.0:
        return nan, nan, nan, nan, nan

    def resid(e1):
        return e1 - e0 + 0.5 * (p0 + p_of(J, e1)) * dv

    scale = abs(e0) + abs(p0 * dv) + abs(p_of(J, e0) * dv) + 1.0
    lo, hi = e0 - scale, e0 + scale
    while resid(lo) * resid(hi) > 0.0:
        lo, hi = lo - 10 * scale, hi + 10 * scale
    e1 = brentq(resid, lo, hi, xtol=1e-14 * scale, rtol=1e-15, maxiter=200)
    p1 = p_of(J, e1)
    w, V = np.linalg.eigh(Fm @ Fm.T)
    eps = 0.5 * np.log(w)
    tau = 2.0 * mu * (eps - eps.mean())
    # (dp/drho)_s by central differences along the isentrope through (rho, e1)
    rho = rho0 / J
    h = 1e-6 * rho
    e_p = e1 + p1 / rho**2 * h
    e_m = e1 - p1 / rho**2 * h
    cb2 = (p_of(rho0 / (rho + h), e_p) - p_of(rho0 / (rho - h), e_m)) / (2 * h)
    cb2 = max(cb2, 0.0)
    c = math.sqrt(cb2 + (4.0 / 3.0 * mu + float(np.max(np.abs(tau)))) / rho0)
    state[MG_E] = e1
    state[MG_J] = J
    state[MG_P] = p1
    s = -p1 * np.eye(3) + (V * (tau / J)) @ V.T
    return float(s[0, 0]), float(s[1, 1]), float(s[2, 2]), float(s[0, 1]), c
