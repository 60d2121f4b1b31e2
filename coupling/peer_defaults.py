"""Default parameters of the peers' laws and of dynamic pore collapse for a specimen
material: fitted to our Carroll-Holt model, so that ``rve = "herrmann"`` (etc.) is the
same material seen through another code's law (docs/model/peer_laws.md).

- Herrmann (n = 2, Herrmann's quadratic): Pe = p_crit of the simplified Carroll-Holt law
  (Eq. 27, the same crush onset), Ps by least squares on the distension alpha(p) of the
  simplified law over p in [p_crit, p_CH(1 + 1e-3)].
- Jutzi (Pt = Pe, n1 = 0, alphat = alphae: Jutzi's Eq. 8, the form of Spheral's test):
  Pe = p_crit, (Ps, n2) by the same least squares; cS0 = sqrt(K0/rho_s) the solid's bulk
  sound speed of the Born-Meyer curve; c0 such that the elastic branch reaches at Pe the
  distension of the full Carroll-Holt law at p_crit (its elastic and transitional
  compaction before the crush onset).
- epsilon-alpha: (eps_e, eps_x, kappa, c0) by least squares on the distension that makes
  the epsilon-alpha loading curve p(J) = Eq. 12 at v_s = J v0/alpha reproduce the loading
  curve of ``rve = "ch"`` (simplified law with the low-pressure fix, Eq. 30) over
  J in [J(alpha = 1.001), 1]; cS0 as for Jutzi.
- ch_dynamic: the full Carroll-Holt law of the material, particle radius
  :data:`PARTICLE_RADIUS_DEFAULT` and viscosity :data:`VISCOSITY_DEFAULT` (their sources
  in docs/model/dynamic_pore_collapse.md).

Fits are cached per material (frozen dataclasses are hashable).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.optimize import brentq, least_squares, minimize_scalar

from coupling.laws import DynamicCarrollHolt, EpsilonAlphaLaw, HerrmannLaw, JutziLaw
from macro.material.crush.carroll_holt import (
    carroll_holt_p_crit,
    ch_full_alpha,
    ch_simple_alpha,
    ch_simple_pressure,
)
from macro.material.crush.kinds import KIND_CH_SIMPLE
from macro.material.crush.models import pore_radius_of_particle
from macro.material.eos.born_meyer import born_meyer_k0
from macro.material.eos.porous_hugoniot import (
    hugoniot_vs_limit,
    loading_curve,
    low_pressure_fix,
    porous_hugoniot_pressure,
)

PARTICLE_RADIUS_DEFAULT = 5e-6
"""Particle (hollow-sphere outer) radius [m] of ``ch_dynamic`` by default: 10 um powder
particles, the order of the Ni and Al powders of such compacts (an assumption: the paper
gives no particle size; docs/model/dynamic_pore_collapse.md)."""
VISCOSITY_DEFAULT = 10.0
"""Matrix viscosity [Pa s] of ``ch_dynamic`` by default (an assumption of the order used
for metals in dynamic void-collapse models; the width it gives, and how the results move
from 1e-3 to 1e3 Pa s, are in docs/model/dynamic_pore_collapse.md)."""

FIT_ALPHA_MIN = 1.001
"""The fits run from the crush onset down to this distension."""


def _solid_sound_speed(material):
    """sqrt(K0/rho_s) [m/s], K0 = Q (q - 2)/3 the Born-Meyer bulk modulus at rest."""
    return math.sqrt(born_meyer_k0(material.Q, material.q) / material.rho_s)


def _ch_simple_grid(material, n=200):
    """(p, alpha) of the simplified Carroll-Holt law from p_crit to alpha = FIT_ALPHA_MIN."""
    params = material.crush_params()
    p_crit = carroll_holt_p_crit(material.Y, material.alpha0)
    p_hi = ch_simple_pressure(params, FIT_ALPHA_MIN)
    p = np.linspace(p_crit, p_hi, n)
    return p, np.array([ch_simple_alpha(params, float(x)) for x in p]), p_crit


@functools.cache
def herrmann_default(material) -> HerrmannLaw:
    """Herrmann's law of ``material`` (module docstring)."""
    p, alpha, p_crit = _ch_simple_grid(material)
    a0 = material.alpha0

    def model(ps):
        x = np.clip((ps - p) / (ps - p_crit), 0.0, 1.0)
        return 1.0 + (a0 - 1.0) * x * x

    res = minimize_scalar(lambda ps: float(np.sum((model(ps) - alpha) ** 2)),
                          bounds=(1.01 * p_crit, 100.0 * p[-1]), method="bounded",
                          options={"xatol": 1e-3})
    rms = math.sqrt(res.fun / p.size)
    return HerrmannLaw(Pe=p_crit, Ps=float(res.x), alpha0=a0, n=2.0,
                       provenance={"source": "fit to the simplified Carroll-Holt law",
                                   "material": material.name, "rms_alpha": rms})


@functools.cache
def jutzi_default(material) -> JutziLaw:
    """Jutzi's law of ``material`` (module docstring)."""
    p, alpha, p_crit = _ch_simple_grid(material)
    a0 = material.alpha0
    cS0 = _solid_sound_speed(material)
    target_ae = ch_full_alpha(material.crush_params(), p_crit)

    def alphae_of(c0):
        return JutziLaw(Pe=p_crit, Ps=2.0 * p[-1], alpha0=a0, cS0=cS0, c0=c0,
                        rho_s0=material.rho_s).alphae

    lo, hi = 0.6 * cS0, cS0 * (1.0 - 1e-9)
    c0 = brentq(lambda c: alphae_of(c) - target_ae, lo, hi, xtol=1e-6)
    ae = alphae_of(c0)

    def resid(x):
        ps, n2 = x
        xx = np.clip((ps - p) / (ps - p_crit), 0.0, 1.0)
        return 1.0 + (ae - 1.0) * xx ** n2 - alpha

    fit = least_squares(resid, x0=[2.0 * p[-1], 2.0], bounds=([1.01 * p_crit, 0.5],
                                                             [100.0 * p[-1], 10.0]),
                        xtol=1e-12, ftol=1e-12)
    ps, n2 = (float(v) for v in fit.x)
    rms = math.sqrt(float(np.mean(fit.fun ** 2)))
    return JutziLaw(Pe=p_crit, Ps=ps, alpha0=a0, Pt=p_crit, n1=0.0, n2=n2, cS0=cS0, c0=c0,
                    rho_s0=material.rho_s,
                    provenance={"source": "fit to the Carroll-Holt laws",
                                "material": material.name, "rms_alpha": rms})


def ch_loading_target(material, n=160):
    """(J, p, alpha_target) along the loading curve of ``rve = "ch"`` (simplified law and
    the Eq. 30 fix) from J = 1 to alpha = FIT_ALPHA_MIN, with alpha_target = J v0 / v_s(p)
    the distension at which Eq. 12 gives that pressure (v_s(p) the inverse of Eq. 12)."""
    v_s0, a0, Q, q = material.v_s0, material.alpha0, material.Q, material.q
    v0 = a0 * v_s0
    law = material.crush_params()
    fix = low_pressure_fix(v_s0, a0, Q, q, KIND_CH_SIMPLE, law)
    vlim = hugoniot_vs_limit(v_s0, a0, q) * (1.0 + 1e-9)
    p_end = ch_simple_pressure(law, FIT_ALPHA_MIN)

    def v_s_of_p(pp):
        if pp <= 0.0:
            return v_s0
        return brentq(lambda v: porous_hugoniot_pressure(v, v0, v_s0, Q, q) - pp, vlim, v_s0,
                      xtol=1e-16 * v_s0, rtol=1e-15)

    v_end = v_s_of_p(p_end)
    J_end = loading_curve(v_end, v_s0, a0, Q, q, KIND_CH_SIMPLE, law)[0][0] / v0
    Js = np.linspace(1.0, J_end, n + 1)[1:]
    ps = []
    for J in Js:
        if fix.active and J >= fix.J_star:
            ps.append(fix.p_star * (1.0 - J) / (1.0 - fix.J_star))
            continue
        vs = brentq(lambda v, J=J: loading_curve(v, v_s0, a0, Q, q, KIND_CH_SIMPLE, law)[0][0]
                    - J * v0, max(vlim, J * v0 / a0), J * v0, xtol=1e-16 * v_s0)
        ps.append(float(loading_curve(vs, v_s0, a0, Q, q, KIND_CH_SIMPLE, law)[1][0]))
    ps = np.array(ps)
    target = np.array([J * v0 / v_s_of_p(pp) for J, pp in zip(Js, ps, strict=True)])
    return Js, ps, target


@functools.cache
def epsilon_alpha_default(material) -> EpsilonAlphaLaw:
    """The epsilon-alpha law of ``material`` (module docstring)."""
    from macro.material.porosity.strain import eps_alpha_of_strain

    Js, _, target = ch_loading_target(material)
    a0 = material.alpha0
    cS0 = _solid_sound_speed(material)
    eps = np.log(Js)

    def make(x):
        e_e, d_x, kappa, c0 = x
        return EpsilonAlphaLaw(alpha0=a0, eps_e=e_e, eps_x=e_e - d_x, kappa=kappa, c0=c0,
                               cS0=cS0)

    def resid(x):
        try:
            law = make(x)
        except ValueError:
            return np.full(eps.size, 1.0)
        return np.array([eps_alpha_of_strain(law.params, float(e))[0] for e in eps]) - target

    fit = least_squares(resid, x0=[-0.2, 0.05, 0.9, 0.2 * cS0],
                        bounds=([-0.6, 1e-4, 0.05, 0.01 * cS0], [-1e-3, 0.6, 1.0, 0.99 * cS0]),
                        xtol=1e-12, ftol=1e-12, diff_step=1e-6)
    rms = math.sqrt(float(np.mean(fit.fun ** 2)))
    law = make(fit.x)
    return EpsilonAlphaLaw(provenance={"source": "fit to the loading curve of rve = 'ch'",
                                       "material": material.name, "rms_alpha": rms},
                           **law.values)


@functools.cache
def ch_dynamic_default(material, particle_radius=PARTICLE_RADIUS_DEFAULT,
                       viscosity=VISCOSITY_DEFAULT, static="ch_full") -> DynamicCarrollHolt:
    """The dynamic Carroll-Holt law of ``material`` with the given particle radius [m],
    matrix viscosity [Pa s] and static variant."""
    a0 = pore_radius_of_particle(particle_radius, material.alpha0)
    return DynamicCarrollHolt(mu_s=material.mu_s, Y=material.Y, alpha0=material.alpha0,
                              pore_radius=a0, viscosity=viscosity, rho_s=material.rho_s,
                              static=static,
                              provenance={"particle_radius": float(particle_radius),
                                          "material": material.name})
