"""The params layouts of the two porosity *models* and their crush-curve answers.

Kinds ``KIND_EPS_ALPHA`` and ``KIND_CH_DYNAMIC`` (``>= KIND_MODEL_FIRST``) are not static
curves p(alpha) that Algorithm 1 inverts: they have their own porosity update
(``macro.material.porosity.models``). Their params still start like every law (alpha0
in slot 2), and the crush-curve dispatch (``macro.material.crush.evaluate``) answers for
them as follows:

- ``KIND_CH_DYNAMIC``: the static Carroll-Holt curve in slots 0-2 ([mu_s, Y, alpha0],
  the ``CH_*`` slots) of the variant in slot ``DY_STATIC`` (``KIND_CH_SIMPLE`` or
  ``KIND_CH_FULL``): the quasi-static limit of the dynamic law, so its Hugoniot (end
  states of steady waves are static equilibria) is the static law's.
- ``KIND_EPS_ALPHA``: NaN (alpha is a function of the volumetric strain, not of p; its
  loading curve depends on the matrix EOS: ``macro.material.porosity.strain``).

Layouts (derivations: docs/model/dynamic_pore_collapse.md, docs/model/peer_laws.md).
"""

from __future__ import annotations

import math

from macro.jit import hot
from macro.material.crush.carroll_holt import (
    ch_full_alpha,
    ch_full_dpdalpha,
    ch_full_pressure,
    ch_simple_alpha,
    ch_simple_dpdalpha,
    ch_simple_pressure,
)
from macro.material.crush.kinds import KIND_CH_DYNAMIC, KIND_CH_SIMPLE

# ---------------------------------------------------------------- ch_dynamic params
DY_MU_S = 0
"""ch_dynamic slot: matrix shear modulus mu_s [Pa] (= CH_MU_S)."""
DY_Y = 1
"""ch_dynamic slot: matrix yield stress Y [Pa] (= CH_Y)."""
DY_ALPHA0 = 2
"""ch_dynamic slot: initial distension alpha0 [-] (= CH_ALPHA0)."""
DY_STATIC = 3
"""ch_dynamic slot: kind of the static curve, KIND_CH_SIMPLE or KIND_CH_FULL."""
DY_A0 = 4
"""ch_dynamic slot: initial pore radius a0 [m] (>= 0)."""
DY_ETA = 5
"""ch_dynamic slot: matrix (Newtonian) viscosity eta [Pa s] (>= 0)."""
DY_RHO_S = 6
"""ch_dynamic slot: matrix density rho_s [kg/m3] of the micro-inertia term."""
DY_B = 7
"""ch_dynamic slot: inertia coefficient B = rho_s a0^2 / (3 (alpha0 - 1)^(2/3)) [Pa s^2]."""
DY_CV = 8
"""ch_dynamic slot: viscous coefficient 4 eta / 3 [Pa s]."""
DY_RES = 9
"""ch_dynamic slot: sub-steps per dynamic time scale when it is resolvable (4)."""
DY_MAX_SUB = 10
"""ch_dynamic slot: most sub-steps per solver step (32)."""
DY_RTOL = 11
"""ch_dynamic slot: relative tolerance of the implicit sub-step solve on alpha - 1."""
DY_N_PARAMS = 12

# ---------------------------------------------------------------- epsilon-alpha params
EA_EPS_E = 0
"""epsilon_alpha slot: elastic volumetric-strain limit eps_e (<= 0) [-] (Spheral epsE)."""
EA_EPS_X = 1
"""epsilon_alpha slot: exponential -> power-law transition eps_x < eps_e [-] (epsX)."""
EA_ALPHA0 = 2
"""epsilon_alpha slot: initial distension alpha0 [-] (slot 2, as every law)."""
EA_KAPPA = 3
"""epsilon_alpha slot: exponential compaction rate kappa in (0, 1] [-] (kappa)."""
EA_C0 = 4
"""epsilon_alpha slot: porous elastic sound speed c0 [m/s] (c0 <= cS0)."""
EA_CS0 = 5
"""epsilon_alpha slot: solid elastic sound speed cS0 [m/s]."""
EA_K = 6
"""Derived: k = (1 - c0/cS0)/(alpha0 - 1), chi(alpha) = 1 - k (alpha - 1) [-]."""
EA_BETA = 7
"""Derived: beta = 1 + 2/k, the other root of 1 - chi^2 (inf if k = 0)."""
EA_F0 = 8
"""Derived: F(alpha0) of the closed-form elastic branch."""
EA_ALPHA_E = 9
"""Derived: alpha at eps_e (end of the elastic regime) [-]."""
EA_ALPHA_X = 10
"""Derived: alpha at eps_x (end of the exponential regime) [-]."""
EA_EPS_C = 11
"""Derived: eps_c = eps_x + 2 (1 - alpha_x)/(kappa alpha_x), full compaction [-]."""
EA_N_PARAMS = 12


@hot
def model_pressure(kind, params, alpha):
    """p(alpha) [Pa] of a model kind: the static curve of ch_dynamic, NaN otherwise."""
    if kind == KIND_CH_DYNAMIC:
        if int(params[DY_STATIC]) == KIND_CH_SIMPLE:
            return ch_simple_pressure(params, alpha)
        return ch_full_pressure(params, alpha)
    return math.nan


@hot
def model_alpha(kind, params, p):
    """alpha(p) of a model kind: the static curve of ch_dynamic, NaN otherwise."""
    if kind == KIND_CH_DYNAMIC:
        if int(params[DY_STATIC]) == KIND_CH_SIMPLE:
            return ch_simple_alpha(params, p)
        return ch_full_alpha(params, p)
    return math.nan


@hot
def model_dpdalpha(kind, params, alpha):
    """dp/dalpha [Pa] of a model kind: the static curve of ch_dynamic, NaN otherwise."""
    if kind == KIND_CH_DYNAMIC:
        if int(params[DY_STATIC]) == KIND_CH_SIMPLE:
            return ch_simple_dpdalpha(params, alpha)
        return ch_full_dpdalpha(params, alpha)
    return math.nan


# ----------------------------------------------------------------- builders

DY_RES_DEFAULT = 4.0
"""Sub-steps per dynamic time scale tau (when tau >= dt DY_RES / DY_MAX_SUB)."""
DY_MAX_SUB_DEFAULT = 32.0
"""Most sub-steps per solver step; a faster pore relaxes within one backward-Euler step."""
DY_RTOL_DEFAULT = 1e-12
"""Relative tolerance of each sub-step solve on alpha - 1."""
PORE_RADIUS_MAX = 1e-2
"""Largest pore radius [m] accepted (a centimetre: beyond it the sphere is no RVE)."""
VISCOSITY_MAX = 1e6
"""Largest matrix viscosity [Pa s] accepted."""


def ch_dynamic_params(mu_s, Y, alpha0, pore_radius, viscosity, rho_s, static="ch_full"):
    """The ch_dynamic params (``DY_*``) after range checks (ValueError naming the key, the
    value and the range): mu_s, Y [Pa], alpha0 of the static Carroll-Holt curve
    ``static`` ("ch" simplified or "ch_full"), the initial pore radius [m] in
    [0, PORE_RADIUS_MAX], the matrix viscosity [Pa s] in [0, VISCOSITY_MAX], the matrix
    density rho_s [kg/m3]. pore_radius = viscosity = 0 is the static law."""
    import numpy as np

    from macro.material.crush.carroll_holt import carroll_holt_params
    from macro.material.crush.kinds import KIND_CH_FULL

    kinds = {"ch": KIND_CH_SIMPLE, "ch_full": KIND_CH_FULL}
    if static not in kinds:
        raise ValueError(f"ch_dynamic: static = {static!r} is out of range; allowed 'ch', "
                         "'ch_full'")
    for name, v, hi, unit in (("pore_radius", pore_radius, PORE_RADIUS_MAX, "m"),
                              ("viscosity", viscosity, VISCOSITY_MAX, "Pa s")):
        if isinstance(v, bool) or not isinstance(v, int | float | np.floating | np.integer) \
                or not math.isfinite(v) or not 0.0 <= v <= hi:
            raise ValueError(f"ch_dynamic: {name} = {v!r} {unit} is out of range; allowed "
                             f"0 <= {name} <= {hi:g} {unit}")
    if isinstance(rho_s, bool) or not (math.isfinite(rho_s) and rho_s > 0.0):
        raise ValueError(f"ch_dynamic: rho_s = {rho_s!r} kg/m3 is out of range; allowed > 0")
    if static == "ch_full":
        ch = carroll_holt_params(mu_s, Y, alpha0)
    else:
        if not (math.isfinite(Y) and Y > 0 and math.isfinite(alpha0) and alpha0 > 1.0
                and math.isfinite(mu_s) and mu_s > 0):
            raise ValueError(f"ch_dynamic: mu_s = {mu_s}, Y = {Y} Pa, alpha0 = {alpha0} are "
                             "out of range; allowed mu_s, Y > 0 and alpha0 > 1")
        ch = np.array([mu_s, Y, alpha0], dtype=np.float64)
    out = np.zeros(DY_N_PARAMS)
    out[:3] = ch
    out[DY_STATIC] = kinds[static]
    out[DY_A0] = float(pore_radius)
    out[DY_ETA] = float(viscosity)
    out[DY_RHO_S] = float(rho_s)
    out[DY_B] = rho_s * pore_radius ** 2 / (3.0 * (alpha0 - 1.0) ** (2.0 / 3.0))
    out[DY_CV] = 4.0 * viscosity / 3.0
    out[DY_RES] = DY_RES_DEFAULT
    out[DY_MAX_SUB] = DY_MAX_SUB_DEFAULT
    out[DY_RTOL] = DY_RTOL_DEFAULT
    return np.ascontiguousarray(out)


def pore_radius_of_particle(particle_radius, alpha0):
    """Initial pore radius a0 [m] of the hollow sphere whose outer radius is the particle
    radius b0 [m]: b0^3/(b0^3 - a0^3) = alpha0, so a0 = b0 ((alpha0 - 1)/alpha0)^(1/3)."""
    return particle_radius * ((alpha0 - 1.0) / alpha0) ** (1.0 / 3.0)
