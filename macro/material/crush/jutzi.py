"""Jutzi's p-alpha crush curve (Jutzi, Benz & Michel 2008, Icarus 198, 242; Spheral's
``PalphaPorosity``), as data.

Kind ``KIND_JUTZI``; params (slots ``JZ_*``, Spheral's names): Pe [Pa] elastic limit,
Ps [Pa] full compaction, alpha0 (slot 2), Pt [Pa] transition pressure (Pe <= Pt <= Ps),
alphae = alpha(Pe), alphat the scale of the n2 term, exponents n1, n2, cS0 [m/s] the solid's and c0
[m/s] the porous material's elastic sound speed, K0 = rho_s0 cS0^2 [Pa]; then constants
derived by :func:`jutzi_params` for the closed form of the elastic branch.

Elastic branch (0 <= p < Pe), Jutzi's Eq. 9 as Spheral integrates it:

    dalpha/dp = alpha^2 / K0 (1 - 1/h^2),   h(alpha) = 1 + (alpha - 1)(c0 - cS0)/(cS0 (alphae - 1)),

from alpha(0) = alpha0; alphae is its own fixed point alpha(Pe) (Spheral solves it the
same way). With k = (c0 - cS0)/(cS0 (alphae - 1)) < 0, h = k (s - s0), h + 1 = k (s - s3),
h - 1 = k (s - 1), s0 = 1 - 1/k, s3 = 1 - 2/k, so

    dp/dalpha = K0 h^2 / (alpha^2 (h^2 - 1)) = K0 (alpha - s0)^2 / (alpha^2 (alpha - 1)(alpha - s3))

and by partial fractions (R = A/s + B/s^2 + C/(s - 1) + D/(s - s3), B = s0^2/s3,
C = (1 - s0)^2/(1 - s3), D = (s3 - s0)^2/(s3^2 (s3 - 1)), A = -(C + D) because R = O(s^-2))

    p(alpha) = K0 [F(alpha) - F(alpha0)],  F(s) = A ln s - B/s + C ln(s - 1) + D ln(s3 - s).

c0 = cS0 makes the branch rigid (alpha = alpha0 below Pe, p(alpha0) = Pe).
Plastic branches (Jutzi's Eq. 8 with the transition of Spheral):

    Pe <= p < Pt:  alpha = (alphae - alphat) ((Pt - p)/(Pt - Pe))^n1 + (alphat - 1) ((Ps - p)/(Ps - Pe))^n2 + 1
    Pt <= p < Ps:  alpha = (alphat - 1) ((Ps - p)/(Ps - Pe))^n2 + 1,      p >= Ps: alpha = 1.

Deviation (docs/model/peer_laws.md): Jutzi and Spheral unload along the elastic branch;
in Algorithm 1 every branch of a crush curve is a loading curve (alpha constant on
unloading, Eq. 50), and the pressure is the solid's (Eq. 12), not Jutzi's P_s/alpha, so
c0 is not exactly the porous elastic wave speed in our runs (it is in
``macro.material.palpha``, the peer-convention material of the Spheral cross-check).
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import hot

JZ_PE = 0
"""Jutzi params slot: elastic limit Pe [Pa]."""
JZ_PS = 1
"""Jutzi params slot: full-compaction pressure Ps [Pa]."""
JZ_ALPHA0 = 2
"""Jutzi params slot: initial distension alpha0 [-] (slot 2, as every law)."""
JZ_PT = 3
"""Jutzi params slot: transition pressure Pt [Pa], Pe <= Pt <= Ps."""
JZ_ALPHAE = 4
"""Jutzi params slot: alphae = alpha(Pe) [-], the elastic branch's fixed point."""
JZ_ALPHAT = 5
"""Jutzi params slot: alphat [-], the scale of the n2 term (1 <= alphat <= alphae)."""
JZ_N1 = 6
"""Jutzi params slot: exponent n1 [-] of the (Pt - p) term."""
JZ_N2 = 7
"""Jutzi params slot: exponent n2 [-] of the (Ps - p) term."""
JZ_CS0 = 8
"""Jutzi params slot: solid elastic sound speed cS0 [m/s]."""
JZ_C0 = 9
"""Jutzi params slot: porous elastic sound speed c0 [m/s] (c0 <= cS0)."""
JZ_K0 = 10
"""Jutzi params slot: K0 = rho_s0 cS0^2 [Pa]."""
JZ_ELASTIC = 11
"""Derived: 1.0 if the elastic branch compacts (c0 < cS0 and Pe > 0), else 0.0."""
JZ_S0 = 12
"""Derived: s0 = 1 - 1/k, where h = 0 (> alpha0)."""
JZ_S3 = 13
"""Derived: s3 = 1 - 2/k, where h = -1 (> s0)."""
JZ_FA = 14
"""Derived: partial-fraction coefficient A of 1/s."""
JZ_FB = 15
"""Derived: partial-fraction coefficient B of 1/s^2."""
JZ_FC = 16
"""Derived: partial-fraction coefficient C of 1/(s - 1)."""
JZ_FD = 17
"""Derived: partial-fraction coefficient D of 1/(s - s3)."""
JZ_F0 = 18
"""Derived: F(alpha0) of the closed form."""
JZ_ALPHA_PT = 19
"""Derived: alpha at Pt, (alphat - 1) ((Ps - Pt)/(Ps - Pe))^n2 + 1."""
JZ_N_PARAMS = 20


# ------------------------------------------------------------------ elastic branch


@hot
def _elastic_F(params, s):
    return (params[JZ_FA] * math.log(s) - params[JZ_FB] / s
            + params[JZ_FC] * math.log(s - 1.0) + params[JZ_FD] * math.log(params[JZ_S3] - s))


@hot
def jutzi_elastic_pressure(params, alpha):
    """p [Pa] on the elastic branch at alpha in [alphae, alpha0]: K0 [F(alpha) - F(alpha0)]."""
    return params[JZ_K0] * (_elastic_F(params, alpha) - params[JZ_F0])


@hot
def jutzi_elastic_slope(params, alpha):
    """dp/dalpha [Pa] on the elastic branch: K0 (alpha - s0)^2/(alpha^2 (alpha - 1)(alpha - s3))."""
    d = alpha - params[JZ_S0]
    return params[JZ_K0] * d * d / (alpha * alpha * (alpha - 1.0) * (alpha - params[JZ_S3]))


@hot
def _elastic_alpha(params, p):
    """alpha on the elastic branch with p(alpha) = p, 0 < p < Pe: safeguarded Newton on
    the bracket [alphae, alpha0] (p decreases in alpha)."""
    lo = params[JZ_ALPHAE]
    hi = params[JZ_ALPHA0]
    x = hi - (hi - lo) * p / params[JZ_PE]
    for _ in range(100):
        f = jutzi_elastic_pressure(params, x) - p
        if f > 0.0:
            lo = x  # pressure too high: alpha must be larger
        else:
            hi = x
        d = jutzi_elastic_slope(params, x)
        xn = x - f / d if d != 0.0 else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-15 * x or hi - lo <= 1e-15 * x:
            return xn
        x = xn
    return x


# ------------------------------------------------------------------ plastic branches


@hot
def _plastic_alpha_dalpha(params, p):
    """(alpha, dalpha/dp [1/Pa]) of the plastic law for Pe <= p < Ps."""
    pe = params[JZ_PE]
    pt = params[JZ_PT]
    ps = params[JZ_PS]
    n1 = params[JZ_N1]
    n2 = params[JZ_N2]
    at = params[JZ_ALPHAT]
    x2 = (ps - p) / (ps - pe)
    alpha = (at - 1.0) * x2 ** n2 + 1.0
    da = -n2 * (at - 1.0) / (ps - pe) * x2 ** (n2 - 1.0)
    if p < pt:
        x1 = (pt - p) / (pt - pe)
        alpha += (params[JZ_ALPHAE] - at) * x1 ** n1
        if n1 != 0.0:
            da -= n1 * (params[JZ_ALPHAE] - at) / (pt - pe) * x1 ** (n1 - 1.0)
    return alpha, da


@hot
def _middle_pressure(params, alpha):
    """p in [Pe, Pt] with alpha(p) = alpha on the two-term branch (safeguarded Newton)."""
    lo = params[JZ_PE]
    hi = params[JZ_PT]
    x = 0.5 * (lo + hi)
    for _ in range(200):
        a, da = _plastic_alpha_dalpha(params, x)
        f = a - alpha  # decreasing in p
        if f > 0.0:
            lo = x
        else:
            hi = x
        xn = x - f / da if da < 0.0 else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-15 * (abs(x) + 1.0) or hi - lo <= 1e-15 * (abs(hi) + 1.0):
            return xn
        x = xn
    return x


# ------------------------------------------------------------------ the law


@hot
def jutzi_alpha(params, p):
    """alpha(p): alpha0 for p <= 0, the elastic branch below Pe, the plastic law up to Ps,
    1 above."""
    if p != p:
        return math.nan
    if p <= 0.0:
        return params[JZ_ALPHA0]
    if p < params[JZ_PE]:
        if params[JZ_ELASTIC] == 0.0:
            return params[JZ_ALPHA0]
        return _elastic_alpha(params, p)
    if p >= params[JZ_PS]:
        return 1.0
    a, _ = _plastic_alpha_dalpha(params, p)
    return a


@hot
def jutzi_pressure(params, alpha):
    """p(alpha) [Pa], the inverse of :func:`jutzi_alpha` on (1, alpha0]: 0 at alpha0 with
    an elastic branch (Pe with a rigid one), Ps at alpha <= 1."""
    a0 = params[JZ_ALPHA0]
    ae = params[JZ_ALPHAE]
    if alpha >= a0:
        return 0.0 if params[JZ_ELASTIC] != 0.0 else params[JZ_PE]
    if alpha <= 1.0:
        return params[JZ_PS]
    if alpha >= ae:
        if params[JZ_ELASTIC] == 0.0:
            return params[JZ_PE]
        return jutzi_elastic_pressure(params, alpha)
    if alpha > params[JZ_ALPHA_PT]:
        return _middle_pressure(params, alpha)
    r = (alpha - 1.0) / (params[JZ_ALPHAT] - 1.0)
    ps = params[JZ_PS]
    return ps - (ps - params[JZ_PE]) * r ** (1.0 / params[JZ_N2])


@hot
def jutzi_dpdalpha(params, alpha):
    """dp/dalpha [Pa]: the elastic slope above alphae, 1/(dalpha/dp) below; 0 at
    alpha >= alpha0 on a rigid elastic branch, -inf at alpha <= 1."""
    a0 = params[JZ_ALPHA0]
    if alpha <= 1.0:
        return -np.inf
    a = min(alpha, a0)
    if a >= params[JZ_ALPHAE]:
        if params[JZ_ELASTIC] == 0.0:
            return 0.0
        return jutzi_elastic_slope(params, a)
    p = jutzi_pressure(params, a)
    _, da = _plastic_alpha_dalpha(params, p)
    if da == 0.0:
        return -np.inf
    return 1.0 / da


# ----------------------------------------------------------------- builders and twins


def _elastic_constants(alpha0, alphae, c0, cS0):
    """(s0, s3, A, B, C, D) of the closed-form elastic branch."""
    k = (c0 - cS0) / (cS0 * (alphae - 1.0))
    s0 = 1.0 - 1.0 / k
    s3 = 1.0 - 2.0 / k
    B = s0 * s0 / s3
    C = (1.0 - s0) ** 2 / (1.0 - s3)
    D = (s3 - s0) ** 2 / (s3 * s3 * (s3 - 1.0))
    return s0, s3, -(C + D), B, C, D


def _elastic_p_closed(alpha, alpha0, alphae, c0, cS0, K0):
    s0, s3, A, B, C, D = _elastic_constants(alpha0, alphae, c0, cS0)

    def F(s):
        return A * math.log(s) - B / s + C * math.log(s - 1.0) + D * math.log(s3 - s)

    return K0 * (F(alpha) - F(alpha0))


def _alphae_fixed_point(Pe, alpha0, c0, cS0, K0):
    """alphae with alpha(Pe) = alphae on the elastic branch whose h uses alphae (the
    root nearest alpha0, the one Spheral's fixed-point iteration from alpha0 finds)."""
    from scipy.optimize import brentq, minimize_scalar

    chi0 = c0 / cS0
    lo = 1.0 + (1.0 - chi0) * (alpha0 - 1.0)  # below it h(alpha0) <= 0
    lo = lo + 1e-9 * (alpha0 - lo)
    hi = alpha0 * (1.0 - 1e-15)

    def g(ae):
        return _elastic_p_closed(ae, alpha0, ae, c0, cS0, K0) - Pe

    res = minimize_scalar(lambda ae: -g(ae), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-14})
    a_max = float(res.x)
    if g(a_max) < 0.0:
        raise ValueError(f"jutzi: Pe = {Pe:.6g} Pa is out of range for c0/cS0 = {chi0:.6g}, "
                         f"alpha0 = {alpha0}: allowed Pe <= {Pe + g(a_max):.6g} Pa (the largest "
                         "pressure the elastic branch reaches; raise c0 or lower Pe)")
    return float(brentq(g, a_max, hi, xtol=1e-15, rtol=1e-15))


def _check_number(name, v):
    if isinstance(v, bool) or not isinstance(v, int | float | np.floating | np.integer) \
            or not math.isfinite(v):
        raise ValueError(f"jutzi: {name} = {v!r} is out of range; allowed a finite number")


def jutzi_params(Pe, Ps, alpha0, cS0, c0, rho_s0, Pt=None, alphat=None, n1=0.0, n2=2.0):
    """The params array of the Jutzi law after range checks (ValueError naming the key,
    the value and the allowed range). Pt = None -> Pe; alphat = None -> alphae (Jutzi's
    Eq. 8, Spheral's default). alphae is computed (fixed point of the elastic branch).
    rho_s0 [kg/m3] is the solid density of K0 = rho_s0 cS0^2."""
    Pt = Pe if Pt is None else Pt
    for name, v in (("Pe", Pe), ("Ps", Ps), ("alpha0", alpha0), ("cS0", cS0), ("c0", c0),
                    ("rho_s0", rho_s0), ("Pt", Pt), ("n1", n1), ("n2", n2)):
        _check_number(name, v)
    if not Pe >= 0.0:
        raise ValueError(f"jutzi: Pe = {Pe} Pa is out of range; allowed >= 0")
    if not Pe <= Pt <= Ps:
        raise ValueError(f"jutzi: Pt = {Pt} Pa is out of range; allowed Pe = {Pe} <= Pt <= "
                         f"Ps = {Ps} Pa")
    if not Ps > Pe:
        raise ValueError(f"jutzi: Ps = {Ps} Pa is out of range; allowed > Pe = {Pe} Pa")
    if not alpha0 > 1.0:
        raise ValueError(f"jutzi: alpha0 = {alpha0} is out of range; allowed > 1")
    if not (cS0 > 0.0 and rho_s0 > 0.0):
        raise ValueError(f"jutzi: cS0 = {cS0} m/s, rho_s0 = {rho_s0} kg/m3 are out of range; "
                         "allowed > 0")
    if not 0.0 < c0 <= cS0:
        raise ValueError(f"jutzi: c0 = {c0} m/s is out of range; allowed 0 < c0 <= cS0 = "
                         f"{cS0} m/s")
    if not 0.0 <= n1 <= 10.0:
        raise ValueError(f"jutzi: n1 = {n1} is out of range; allowed 0 <= n1 <= 10")
    if not 0.5 <= n2 <= 10.0:
        raise ValueError(f"jutzi: n2 = {n2} is out of range; allowed 0.5 <= n2 <= 10")
    K0 = rho_s0 * cS0 * cS0
    elastic = c0 < cS0 and Pe > 0.0
    alphae = _alphae_fixed_point(Pe, alpha0, c0, cS0, K0) if elastic else float(alpha0)
    alphat = alphae if alphat is None else alphat
    _check_number("alphat", alphat)
    if not 1.0 <= alphat <= alphae:
        raise ValueError(f"jutzi: alphat = {alphat} is out of range; allowed 1 <= alphat <= "
                         f"alphae = {alphae}")
    if Pt > Pe and n1 == 0.0 and alphat != alphae:
        raise ValueError(f"jutzi: n1 = 0 with Pe < Pt makes alpha jump at Pt; allowed n1 > 0, "
                         f"or alphat = alphae = {alphae}")
    out = np.zeros(JZ_N_PARAMS)
    out[[JZ_PE, JZ_PS, JZ_ALPHA0, JZ_PT, JZ_ALPHAE, JZ_ALPHAT, JZ_N1, JZ_N2, JZ_CS0, JZ_C0,
         JZ_K0]] = [Pe, Ps, alpha0, Pt, alphae, alphat, n1, n2, cS0, c0, K0]
    out[JZ_ELASTIC] = 1.0 if elastic else 0.0
    out[JZ_ALPHA_PT] = (alphat - 1.0) * ((Ps - Pt) / (Ps - Pe)) ** n2 + 1.0
    if elastic:
        s0, s3, A, B, C, D = _elastic_constants(alpha0, alphae, c0, cS0)
        out[[JZ_S0, JZ_S3, JZ_FA, JZ_FB, JZ_FC, JZ_FD]] = [s0, s3, A, B, C, D]
        out[JZ_F0] = (A * math.log(alpha0) - B / alpha0 + C * math.log(alpha0 - 1.0)
                      + D * math.log(s3 - alpha0))
    return np.ascontiguousarray(out)


def jutzi_alpha_reference(params, p):
    """SciPy twin of :func:`jutzi_alpha`: the elastic branch by integrating Jutzi's
    dalpha/dp = alpha^2/K0 (1 - 1/h^2) from (0, alpha0) with ``solve_ivp`` (as Spheral's
    Python does), the plastic branches as printed."""
    from scipy.integrate import solve_ivp

    pe, ps, a0, pt, ae, at, n1, n2, cs0, c0, K0 = (float(x) for x in params[:JZ_ELASTIC])
    if p <= 0.0:
        return a0
    if p < pe:
        if not (c0 < cs0):
            return a0

        def rhs(_, y):
            h = 1.0 + (y[0] - 1.0) * (c0 - cs0) / (cs0 * (ae - 1.0))
            return [y[0] ** 2 / K0 * (1.0 - 1.0 / h ** 2)]

        sol = solve_ivp(rhs, (0.0, p), [a0], rtol=1e-12, atol=1e-14, method="DOP853")
        return float(sol.y[0, -1])
    if p >= ps:
        return 1.0
    a = (at - 1.0) * ((ps - p) / (ps - pe)) ** n2 + 1.0
    if p < pt:
        a += (ae - at) * ((pt - p) / (pt - pe)) ** n1
    return a
