"""The porosity models' update dispatch and builders: laws that are not static p(alpha)
curves for Algorithm 1 (kinds >= ``KIND_MODEL_FIRST`` of ``macro.material.crush.kinds``).

    p, K_t = porosity_model_update(eos_params, kind, law_params, J, state, dt)

``KIND_EPS_ALPHA`` -> ``macro.material.porosity.strain`` (alpha a function of the
volumetric strain), ``KIND_CH_DYNAMIC`` -> ``macro.material.porosity.dynamic`` (an ODE for
alpha). Both keep Algorithm 1's state row layout (the ch_dynamic row has two more
columns at its end) and its failure convention (NaN, a status code in ST_STATUS), and
both run on Algorithm 1's eos_params built without the Eq. 30 fix (``model_eos_params``).
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import hot
from macro.material.crush.kinds import KIND_CH_DYNAMIC, KIND_EPS_ALPHA, KIND_MODEL_FIRST
from macro.material.porosity.algorithm1 import ST_STATUS, STATUS_NONFINITE
from macro.material.porosity.dynamic import dynamic_initial_state, dynamic_porosity_update
from macro.material.porosity.strain import strain_initial_state, strain_porosity_update


def is_porosity_model(kind) -> bool:
    """True for the kinds with their own porosity update (not Algorithm 1's solve)."""
    return int(kind) >= KIND_MODEL_FIRST


@hot(inline=True)
def porosity_model_update(eos_params, kind, law_params, J, state, dt):
    """(p [Pa], K_t [Pa]) of a porosity model (module docstring); state in place."""
    if kind == KIND_CH_DYNAMIC:
        return dynamic_porosity_update(eos_params, law_params, J, state, dt)
    if kind == KIND_EPS_ALPHA:
        return strain_porosity_update(eos_params, law_params, J, state)
    state[ST_STATUS] = STATUS_NONFINITE
    return math.nan, math.nan


def model_eos_params(rho_s0, alpha0, Q, q, kind, law_params, nu_s, K_s=None):
    """Algorithm 1's eos_params for a porosity model: the exact-solve header without the
    low-pressure fix (J* = 1, p* = 0), validated by ``porous_eos_params``."""
    from macro.material.porosity.params import porous_eos_params

    return porous_eos_params(rho_s0, alpha0, Q, q, kind, law_params, nu_s, K_s=K_s, fix=False)


def model_initial_state(eos_params, kind, law_params):
    """The state row of an unloaded element of the model ``kind``."""
    law = np.ascontiguousarray(law_params, dtype=np.float64)
    if int(kind) == KIND_CH_DYNAMIC:
        return dynamic_initial_state(eos_params)
    if int(kind) == KIND_EPS_ALPHA:
        return strain_initial_state(eos_params, law)
    raise ValueError(f"kind = {kind} is not a porosity model; allowed {KIND_EPS_ALPHA}, "
                     f"{KIND_CH_DYNAMIC}")
