"""The crush-curve evaluators every solver calls: p(alpha), alpha(p), dp/dalpha, alpha0.

A crush curve (RVE law) reaches the kernels as ``(kind, params)``: a kind code of
``macro.material.crush.kinds`` and a float64 params array whose layout the kind defines.
Carroll-Holt kinds are evaluated by ``macro.material.crush.carroll_holt``, learned laws
(tables, Chebyshev series, Eq. 64 polynomials) by ``macro.material.crush.learned``, the
peers' p-alpha laws by ``macro.material.crush.herrmann`` and ``macro.material.crush.jutzi``;
the dynamic Carroll-Holt law answers with its static (quasi-static limit) curve, the
epsilon-alpha model (no p(alpha) of its own) with NaN (``macro.material.crush.models``).
"""

from __future__ import annotations

from macro.jit import hot
from macro.material.crush.carroll_holt import (
    ch_full_alpha,
    ch_full_dpdalpha,
    ch_full_pressure,
    ch_simple_alpha,
    ch_simple_dpdalpha,
    ch_simple_pressure,
)
from macro.material.crush.herrmann import herrmann_alpha, herrmann_dpdalpha, herrmann_pressure
from macro.material.crush.jutzi import jutzi_alpha, jutzi_dpdalpha, jutzi_pressure
from macro.material.crush.kinds import (
    CH_ALPHA0,
    KIND_CH_FULL,
    KIND_CH_SIMPLE,
    KIND_HERRMANN,
    KIND_JUTZI,
    KIND_MODEL_FIRST,
)
from macro.material.crush.learned import (
    learned_alpha,
    learned_alpha0,
    learned_dpdalpha,
    learned_pressure,
)
from macro.material.crush.models import model_alpha, model_dpdalpha, model_pressure


@hot
def crush_pressure(kind, params, alpha):
    """p(alpha) [Pa] of the crush curve (kind, params) on [1, alpha0]."""
    if kind == KIND_CH_SIMPLE:
        return ch_simple_pressure(params, alpha)
    if kind == KIND_CH_FULL:
        return ch_full_pressure(params, alpha)
    if kind == KIND_HERRMANN:
        return herrmann_pressure(params, alpha)
    if kind == KIND_JUTZI:
        return jutzi_pressure(params, alpha)
    if kind >= KIND_MODEL_FIRST:
        return model_pressure(kind, params, alpha)
    return learned_pressure(kind, params, alpha)


@hot
def crush_alpha(kind, params, p):
    """alpha(p), the inverse of the crush curve (alpha0 for p <= p(alpha0))."""
    if kind == KIND_CH_SIMPLE:
        return ch_simple_alpha(params, p)
    if kind == KIND_CH_FULL:
        return ch_full_alpha(params, p)
    if kind == KIND_HERRMANN:
        return herrmann_alpha(params, p)
    if kind == KIND_JUTZI:
        return jutzi_alpha(params, p)
    if kind >= KIND_MODEL_FIRST:
        return model_alpha(kind, params, p)
    return learned_alpha(kind, params, p)


@hot
def crush_dpdalpha(kind, params, alpha):
    """dp/dalpha [Pa] of the crush curve."""
    if kind == KIND_CH_SIMPLE:
        return ch_simple_dpdalpha(params, alpha)
    if kind == KIND_CH_FULL:
        return ch_full_dpdalpha(params, alpha)
    if kind == KIND_HERRMANN:
        return herrmann_dpdalpha(params, alpha)
    if kind == KIND_JUTZI:
        return jutzi_dpdalpha(params, alpha)
    if kind >= KIND_MODEL_FIRST:
        return model_dpdalpha(kind, params, alpha)
    return learned_dpdalpha(kind, params, alpha)


@hot
def crush_alpha0(kind, params):
    """Initial (unloaded) distension alpha0 [-] of the crush curve."""
    if kind == KIND_CH_SIMPLE or kind == KIND_CH_FULL or kind >= KIND_HERRMANN:
        return params[CH_ALPHA0]  # slot 2 of every non-learned law
    return learned_alpha0(kind, params)
