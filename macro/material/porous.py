"""The porous (or dense) specimen's material point: Algorithm 1 + J2 + heating, composed.

Per element and step (``porous_update``, called through ``macro.material.point``):

1. Algorithm 1 (``macro.material.porosity.algorithm1.porosity_update``): pressure p [Pa], distension alpha
   and a tangent bulk modulus K_t [Pa] from J = v/v0 (= det F of the element).
2. Porous shear modulus mu(phi) of Eq. 15 (``macro.material.moduli``) with phi = 1 - 1/alpha.
3. Deviator from the rate-dependent J2 update (``macro.material.strength.j2_update``) with mu.
4. Cauchy stress sigma = -p I + dev (Eq. 41) and the longitudinal wave speed
   c = sqrt((K_t + 4/3 mu) / rho), rho = rho0 / J, for the stable step.
5. Optional heating (the element's temperature rise, docs/model/thermal.md): all
   irreversible work becomes heat. Plastic: the J2 step's own dissipation sigma dep
   (``J2_DW_P``, the equivalent Kirchhoff stress times the plastic increment, per unit
   reference volume) over rho0 c_p; the paper's Eq. 53 trapezoid of the flow stress g
   misses the rate factor (g < sigma by 4.7 % at 1e4 /s). Volumetric ("shock" bit, the
   paper's Delta T^S): the work of Algorithm 1's own loading path that its unloading path
   cannot return (``macro.material.porosity.energy.volumetric_dissipation``), over c_p.
   Deviation: the paper books Eq. 13 along the porous Hugoniot only on a new minimum of
   v_s (Eq. 54); on the low-pressure-fix branch v_s rises while alpha falls, so that
   rule books (almost) nothing for the pore collapse below p* (docs/model/thermal.md).

Builders (params, state rows, law resolution): ``macro.material.build``.
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import hot
from macro.material.crush.kinds import KIND_MODEL_FIRST
from macro.material.moduli import porous_shear_modulus
from macro.material.porosity.algorithm1 import (
    BR_DENSE,
    BR_LOAD,
    EP_V0,
    ST_ALPHA,
    ST_BRANCH,
    ST_JN,
    ST_P,
    porosity_update,
)
from macro.material.porosity.energy import stored_volumetric_energy, volumetric_dissipation
from macro.material.porosity.models import porosity_model_update
from macro.material.strength import J2_DW_P, J2_STATE_SIZE, j2_update
from macro.material.tensor2 import det_block

# params layout (header, then the porosity eos params, the crush law params, J2 params)
SP_FLAGS = 0  # heating bits: 1 plastic, 2 volumetric ("shock")
SP_MU_S = 1  # solid shear modulus [Pa]
SP_NU_S = 2  # solid Poisson ratio [-]
SP_RHO0 = 3  # initial (porous) density [kg/m3]
SP_CP = 4  # specific heat [J/(kg K)]
SP_KIND = 5  # crush-curve kind code
SP_T0 = 6  # initial temperature [K]
SP_EOS_OFF = 7
SP_EOS_N = 8
SP_LAW_OFF = 9
SP_LAW_N = 10
SP_J2_OFF = 11
SP_J2_N = 12
SP_TP = 13  # state column of the plastic temperature rise (-1 without heating)
SP_TS = 14  # state column of the shock temperature rise (-1 without heating)
SP_J2_STATE = 15  # first state column of the J2 row
SP_HEADER = 16

HEAT_PLASTIC = 1
HEAT_SHOCK = 2
HEATING_FLAGS = {"off": 0, "plastic": HEAT_PLASTIC, "shock": HEAT_SHOCK,
                 "all": HEAT_PLASTIC | HEAT_SHOCK}


@hot(inline=True)
def porous_update(params, state, F11, F12, F21, F22, F33, dt):
    """(s11, s22, s33, s12, c): Cauchy stress [Pa] and spatial longitudinal wave speed
    [m/s] of a porous (or dense) element for the block-diagonal F (``SP_*`` params).

    ``state`` = [porosity row | J2 row | heating] is updated in place; NaN on failure
    (Algorithm 1 writes its status into its row; the solver reports it).
    """
    nan = math.nan
    J = det_block(F11, F12, F21, F22, F33)
    e0 = int(params[SP_EOS_OFF])
    l0 = int(params[SP_LAW_OFF])
    j0 = int(params[SP_J2_OFF])
    ep = params[e0:e0 + int(params[SP_EOS_N])]
    law = params[l0:l0 + int(params[SP_LAW_N])]
    kind = int(params[SP_KIND])
    ns = int(params[SP_J2_STATE])
    por = state[0:ns]
    flags = int(params[SP_FLAGS])
    heat_vol = (flags & HEAT_SHOCK) != 0
    br_n = 0.0
    J_n = 0.0
    p_n = 0.0
    E_n = 0.0
    if heat_vol:  # the row before the update, for the work of this step
        br_n = por[ST_BRANCH]
        J_n = por[ST_JN]
        p_n = por[ST_P]
        if br_n != BR_DENSE:
            E_n = stored_volumetric_energy(ep, por)
    if kind >= KIND_MODEL_FIRST:  # epsilon-alpha, dynamic pore collapse: their own update
        p, K_t = porosity_model_update(ep, kind, law, J, por, dt)
    else:
        p, K_t = porosity_update(ep, kind, law, J, por)
    if not (math.isfinite(p) and math.isfinite(K_t)):
        return nan, nan, nan, nan, nan
    alpha = por[ST_ALPHA]
    phi = 1.0 - 1.0 / alpha
    if phi < 0.0:
        phi = 0.0
    mu = porous_shear_modulus(params[SP_MU_S], params[SP_NU_S], phi)
    j2s = state[ns:ns + J2_STATE_SIZE]
    d11, d22, d33, d12 = j2_update(params[j0:j0 + int(params[SP_J2_N])], j2s, F11, F12, F21,
                                   F22, F33, dt, mu)
    rho0 = params[SP_RHO0]
    rho = rho0 / J
    kt = K_t if K_t > 0.0 else 0.0
    c = math.sqrt((kt + 4.0 / 3.0 * mu) / rho)
    if flags != 0:
        if flags & HEAT_PLASTIC:
            state[int(params[SP_TP])] += j2s[J2_DW_P] / (rho0 * params[SP_CP])
        if heat_vol:
            state[int(params[SP_TS])] += volumetric_dissipation(ep, por, br_n, J_n, p_n,
                                                                E_n) / params[SP_CP]
    return -p + d11, -p + d22, -p + d33, d12, c


def porous_update_reference(params, state, F11, F12, F21, F22, F33, dt):
    """Plain-Python twin of :func:`porous_update` (same signature and state layout),
    composed of the reference twins of the porosity, J2 and heating kernels and the
    Eq. 15 shear modulus written out here."""
    from macro.material.porosity.energy import stored_volumetric_energy_np
    from macro.material.porosity.reference import porosity_update_reference
    from macro.material.strength import j2_update_reference

    J = (F11 * F22 - F12 * F21) * F33
    e0, l0, j0 = int(params[SP_EOS_OFF]), int(params[SP_LAW_OFF]), int(params[SP_J2_OFF])
    ep = params[e0:e0 + int(params[SP_EOS_N])]
    law = params[l0:l0 + int(params[SP_LAW_N])]
    j2p = params[j0:j0 + int(params[SP_J2_N])]
    ns = int(params[SP_J2_STATE])
    por, j2s = state[:ns], state[ns:]
    flags = int(params[SP_FLAGS])
    before = por.copy()
    if int(params[SP_KIND]) >= KIND_MODEL_FIRST:
        from macro.material.porosity.models_reference import porosity_model_update_reference

        p, K_t = porosity_model_update_reference(ep, int(params[SP_KIND]), law, J, por, dt)
    else:
        p, K_t = porosity_update_reference(ep, int(params[SP_KIND]), law, J, por)
    if not (math.isfinite(p) and math.isfinite(K_t)):
        return (math.nan,) * 5
    alpha = float(por[ST_ALPHA])
    phi = max(1.0 - 1.0 / alpha, 0.0)
    nu_s = params[SP_NU_S]
    b_g = (11.0 - 19.0 * nu_s) / (4.0 * (1.0 + nu_s))
    mu = params[SP_MU_S] * (1.0 - phi) ** 2 / (1.0 + b_g * phi)
    d11, d22, d33, d12 = j2_update_reference(j2p, j2s, F11, F12, F21, F22, F33, dt, mu)
    rho0 = params[SP_RHO0]
    c = math.sqrt((max(K_t, 0.0) + 4.0 / 3.0 * mu) / (rho0 / J))
    if flags:
        cp = params[SP_CP]
        if flags & HEAT_PLASTIC:
            state[int(params[SP_TP])] += j2s[J2_DW_P] / (rho0 * cp)
        if flags & HEAT_SHOCK:
            br_n, br = before[ST_BRANCH], por[ST_BRANCH]
            if not (br_n == BR_DENSE or (br == br_n and br != BR_LOAD)):
                W = 0.5 * (before[ST_P] + p) * (before[ST_JN] - J) * ep[EP_V0]
                E = stored_volumetric_energy_np(ep, np.stack([before, por]))
                state[int(params[SP_TS])] += (W - (E[1] - E[0])) / cp
    return -p + d11, -p + d22, -p + d33, d12, c
