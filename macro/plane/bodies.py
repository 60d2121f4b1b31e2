"""Bodies of the 2D solver: a quadrilateral mesh and one material point, as data.

A :class:`Body` holds its :class:`macro.plane.mesh.QuadMesh` (already placed in the
scene), the material point (``macro.material.build.MaterialPoint``) and the element
controls: initial velocity (2 components), artificial viscosity C of Eq. 42 (as the 1D
bar), bulk viscosity (Q1 linear, Q2 quadratic), hourglass stiffness and viscosity
coefficients, the element fields to record.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from macro.material.build import MaterialPoint
from macro.plane.mesh import QuadMesh

DEFAULT_VISCOSITY = 0.1
"""C of eta = C rho c h (Eq. 42), the 1D solver's default (macro.bar.bodies)."""
DEFAULT_BULK_VISCOSITY = (0.06, 1.2)
"""(Q1, Q2) of the bulk viscosity q = rho h (Q2 h tr(D)^2 - Q1 c tr(D)) in compression:
the defaults of Abaqus/Explicit (docs/model/plane.md)."""
DEFAULT_HOURGLASS = 0.05
"""Hourglass stiffness coefficient kappa of k_h = kappa rho c^2 V0 b0:b0 (Flanagan &
Belytschko's epsilon; 0.05-0.15 usual)."""
DEFAULT_HOURGLASS_VISCOSITY = 0.0
"""Hourglass viscosity coefficient of c_h = kappa_v rho c V0 |b0| (off by default)."""

COMMON_FIELDS = ("pressure", "stress_xx", "stress_yy", "stress_zz", "stress_xy",
                 "von_mises", "density", "bulk_viscosity")
"""Element fields every body can record (from the stresses; stress_zz is the hoop
stress of an axisymmetric body, the out-of-plane stress in plane strain)."""


def _num(owner, name, value):
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating
                                                 | np.integer):
        raise ValueError(f"body '{owner}': {name} = {value!r} must be a number")
    v = float(value)
    if not np.isfinite(v):
        raise ValueError(f"body '{owner}': {name} = {v} is out of range; allowed finite")
    return v


@dataclass(frozen=True)
class Body:
    """One body of the 2D solver (SI units); see the module docstring."""

    name: str
    mesh: QuadMesh
    point: MaterialPoint
    velocity: tuple = (0.0, 0.0)
    viscosity: float = DEFAULT_VISCOSITY
    bulk_viscosity: tuple = DEFAULT_BULK_VISCOSITY
    hourglass: float = DEFAULT_HOURGLASS
    hourglass_viscosity: float = DEFAULT_HOURGLASS_VISCOSITY
    record: tuple = ()

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name or "." in self.name \
                or "/" in self.name or "__" in self.name:
            raise ValueError(f"body name {self.name!r}; allowed a non-empty string without "
                             "'.', '/' or '__'")
        if not isinstance(self.mesh, QuadMesh):
            raise ValueError(f"body '{self.name}': is not meshed (mesh = {self.mesh!r}); "
                             "give a rectangle (origin, size, elements) or a mesh file")
        if not isinstance(self.point, MaterialPoint):
            raise ValueError(f"body '{self.name}': point must be a MaterialPoint")
        vel = tuple(_num(self.name, "velocity", v) for v in np.ravel(self.velocity))
        if len(vel) != 2:
            raise ValueError(f"body '{self.name}': velocity = {self.velocity}; allowed two "
                             "components [m/s]")
        object.__setattr__(self, "velocity", vel)
        for key in ("viscosity", "hourglass", "hourglass_viscosity"):
            v = _num(self.name, key, getattr(self, key))
            if v < 0.0:
                raise ValueError(f"body '{self.name}': {key} = {v} is out of range; allowed "
                                 ">= 0")
            object.__setattr__(self, key, v)
        bv = tuple(_num(self.name, "bulk_viscosity", v) for v in np.ravel(self.bulk_viscosity))
        if len(bv) != 2 or min(bv) < 0.0:
            raise ValueError(f"body '{self.name}': bulk_viscosity = {self.bulk_viscosity}; "
                             "allowed [Q1, Q2] >= 0")
        object.__setattr__(self, "bulk_viscosity", bv)
        object.__setattr__(self, "record", tuple(self.record))
        for f in self.record:
            if f not in self.available_fields:
                raise ValueError(f"body '{self.name}': record field {f!r} is not available "
                                 f"for this material; allowed {list(self.available_fields)}")

    @property
    def elements(self) -> int:
        return self.mesh.elements

    @property
    def available_fields(self) -> tuple:
        return COMMON_FIELDS + tuple(self.point.fields)
