"""Crush curves and Hugoniots of the peers' laws and of dynamic pore collapse, for
``rve hugoniot --laws`` (docs/model/peer_laws.md).

- p-alpha laws (herrmann, jutzi): the porous loading curve of Eq. 12 with the law's
  alpha(p) and the low-pressure fix of Eq. 30 where the law's U_s has an interior
  minimum (as the solver builds them, ``macro.material.porosity.params``);
- ch_dynamic: the static Carroll-Holt curve without the fix: the end state of a steady
  dynamic wave is a static equilibrium (the rate terms vanish behind it), and the model
  runs without the fix (``macro.material.porosity.models``);
- epsilon_alpha: alpha(ln J) of the law, p = Eq. 12 at v_s = J v0 / alpha (its own
  loading curve, ``macro.material.porosity.strain``).

Every Hugoniot point (v, p) is the single-shock end state from rest (v0, 0): Eqs. 28-29,
u_p = sqrt(p (v0 - v)), U_s = v0 sqrt(p / (v0 - v)).
"""

from __future__ import annotations

import math

import numpy as np

from macro.material.crush.kinds import KIND_CH_DYNAMIC, KIND_EPS_ALPHA
from macro.material.eos.porous_hugoniot import (
    HugoniotCurves,
    hugoniot_curves,
    hugoniot_vs_limit,
    porous_hugoniot_pressure,
    shock_particle_velocity,
    shock_velocity,
)
from macro.material.porosity.strain import eps_alpha_of_strain


def strain_loading(material, law_params, J):
    """(p [Pa], alpha) of the epsilon-alpha loading curve at J = v/v0 (NaN beyond the
    pole of Eq. 12)."""
    v_s0, a0 = material.v_s0, float(law_params[2])
    v0 = a0 * v_s0
    alpha, _ = eps_alpha_of_strain(law_params, math.log(J))
    v_s = J * v0 / alpha
    if v_s <= hugoniot_vs_limit(v_s0, a0, material.q) * (1.0 + 1e-12):
        return math.nan, alpha
    return porous_hugoniot_pressure(v_s, v0, v_s0, material.Q, material.q), alpha


def strain_hugoniot(material, law_params, n=200, p_max=10e9) -> HugoniotCurves:
    """The Hugoniot of the epsilon-alpha law: its loading curve on a grid of J from 1 to
    the J where p reaches p_max (bisection), with Eqs. 28-29."""
    a0 = float(law_params[2])
    v0 = a0 * material.v_s0
    lo, hi = 1e-3, 1.0
    for _ in range(200):  # the smallest J with a finite p <= p_max
        mid = 0.5 * (lo + hi)
        p, _ = strain_loading(material, law_params, mid)
        if math.isfinite(p) and p <= p_max:
            hi = mid
        else:
            lo = mid
    s = np.linspace(0.0, 1.0, int(n))
    J = 1.0 - (1.0 - hi) * s ** 2
    pa = np.array([strain_loading(material, law_params, float(x)) for x in J])
    p, alpha = pa[:, 0], pa[:, 1]
    p[0] = 0.0
    v = J * v0
    with np.errstate(divide="ignore", invalid="ignore"):
        u_p = shock_particle_velocity(p, v, v0)
        U_s = np.where(v < v0, shock_velocity(p, v, v0), np.nan)
    U_s[0] = U_s[1]
    return HugoniotCurves(v, v / alpha, p, alpha, u_p, U_s, float(v0), None)


def peer_hugoniot(law, material, n=200, p_max=10e9) -> HugoniotCurves:
    """The Hugoniot of an RVE law of coupling.laws (a peer law or ch_dynamic)."""
    if law.kind == KIND_EPS_ALPHA:
        return strain_hugoniot(material, law.params, n=n, p_max=p_max)
    return hugoniot_curves(material, law.alpha0, fix=law.kind != KIND_CH_DYNAMIC, n=n,
                           kind=law.kind, params=law.params, p_max=p_max)


def peer_crush_curve(law, material, p):
    """alpha(p) of the law on the pressure grid p [Pa]: the static curve of a p-alpha law
    or of ch_dynamic; for epsilon_alpha the distension along its loading curve (its
    alpha is a function of J, so p(alpha) comes from that curve)."""
    p = np.asarray(p, dtype=float)
    if law.kind != KIND_EPS_ALPHA:
        return np.array([law.alpha_of(float(x)) for x in p])
    c = strain_hugoniot(material, law.params, n=400, p_max=max(float(p.max()), 1.0))
    return np.interp(p, c.p, c.alpha)
