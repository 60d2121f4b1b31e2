"""Scene ``rve`` values of the peers' laws and of dynamic pore collapse.

A porous body's ``rve`` may be one of the names of :data:`PEER_NAMES` (the law with the
defaults of ``coupling.peer_defaults`` for the body's material), or a table with the key
``law`` naming one of them and any of its parameters (the names of the code the law
comes from; SI units), e.g.

```toml
rve = {law = "ch_dynamic", particle_radius = 5e-6, viscosity = 10.0}
rve = {law = "herrmann", Pe = 2.0e8, Ps = 8.0e8}
rve = {law = "jutzi", Pe = 2.4e8, Ps = 2.0e9, n2 = 6.0, c0 = 3900.0}
rve = {law = "epsilon_alpha", eps_e = -0.01, kappa = 0.98}
```

Missing parameters take the defaults; alpha0 is always the material's. Unknown keys and
out-of-range values are refused with a ValueError naming the key, the value and the
allowed keys or range. ``ch_dynamic`` takes either ``pore_radius`` [m] (the hollow
sphere's inner radius a0) or ``particle_radius`` [m] (its outer radius b0; a0 =
b0 ((alpha0 - 1)/alpha0)^(1/3)), ``viscosity`` [Pa s] and ``static`` ("ch_full" or "ch").
"""

from __future__ import annotations

from coupling.laws import RVELaw
from coupling.peer_defaults import (
    PARTICLE_RADIUS_DEFAULT,
    VISCOSITY_DEFAULT,
    ch_dynamic_default,
    epsilon_alpha_default,
    herrmann_default,
    jutzi_default,
)

PEER_NAMES = ("herrmann", "jutzi", "epsilon_alpha", "ch_dynamic")
"""The law names a scene's ``rve`` accepts for the peers' laws and dynamic pore collapse."""

_KEYS = {
    "herrmann": ("Pe", "Ps", "n"),
    "jutzi": ("Pe", "Ps", "Pt", "alphat", "n1", "n2", "cS0", "c0"),
    "epsilon_alpha": ("eps_e", "eps_x", "kappa", "c0", "cS0"),
    "ch_dynamic": ("pore_radius", "particle_radius", "viscosity", "static"),
}
_DEFAULTS = {"herrmann": herrmann_default, "jutzi": jutzi_default,
             "epsilon_alpha": epsilon_alpha_default}


def is_peer_value(value) -> bool:
    """True for a peer law name or a table with ``law`` = one of them."""
    if isinstance(value, str):
        return value in PEER_NAMES
    return isinstance(value, dict) and "law" in value


def peer_law(value, material) -> tuple[RVELaw, dict]:
    """(law, info) of a peer ``rve`` value for ``material`` (a PorousMaterial)."""
    table = {"law": value} if isinstance(value, str) else dict(value)
    name = table.pop("law")
    if name not in PEER_NAMES:
        raise ValueError(f"rve.law = {name!r} is out of range; allowed one of {PEER_NAMES}")
    unknown = sorted(set(table) - set(_KEYS[name]))
    if unknown:
        raise ValueError(f"rve ({name}): unknown key(s) {unknown}; allowed keys "
                         f"{list(_KEYS[name])} (alpha0 is the material's)")
    for k, v in table.items():
        if k != "static" and (isinstance(v, bool) or not isinstance(v, int | float)):
            raise ValueError(f"rve ({name}): {k} = {v!r} is out of range; allowed a number")
    if name == "ch_dynamic":
        law = _ch_dynamic(table, material)
    else:
        base = _DEFAULTS[name](material)
        law = base if not table else type(base)(
            provenance={"source": "scene table over the defaults", "defaults": base.provenance},
            **dict(base.values, **{k: float(v) for k, v in table.items()}))
    info = {"source": "peer law", "law": name, "parameters": law.values,
            "law_class": type(law).__name__, "law_alpha0": float(law.alpha0)}
    return law, info


def _ch_dynamic(table, material):
    if "pore_radius" in table and "particle_radius" in table:
        raise ValueError("rve (ch_dynamic): pore_radius and particle_radius are both given; "
                         "allowed one of them (particle_radius b0 gives the pore radius a0 = "
                         "b0 ((alpha0 - 1)/alpha0)^(1/3))")
    viscosity = float(table.get("viscosity", VISCOSITY_DEFAULT))
    static = table.get("static", "ch_full")
    if "pore_radius" not in table:
        b0 = float(table.get("particle_radius", PARTICLE_RADIUS_DEFAULT))
        if not b0 >= 0.0:
            raise ValueError(f"rve (ch_dynamic): particle_radius = {b0} m is out of range; "
                             "allowed >= 0")
        return ch_dynamic_default(material, b0, viscosity, static)
    law = ch_dynamic_default(material, PARTICLE_RADIUS_DEFAULT, VISCOSITY_DEFAULT, "ch_full")
    a0 = float(table["pore_radius"])
    v = dict(law.values, pore_radius=a0, viscosity=viscosity, static=static)
    return type(law)(provenance={"source": "scene table", "material": material.name}, **v)
