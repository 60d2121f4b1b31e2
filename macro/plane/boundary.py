"""Boundary conditions of the 2D solver: fixed components, prescribed motion, rigid walls.

Data (frozen dataclasses) the scene builds and the driver assembles:

- :class:`Fix`: components of a node set held at rest (``"x"``, ``"y"`` = a roller or a
  symmetry plane; ``"xy"`` = fixed). Axisymmetric meshes get ``x`` fixed on the axis
  r = 0 automatically.
- :class:`Drive`: one component of a node set follows a prescribed displacement
  u(t) [m] (a piston). The history is a :class:`MotionCurve`, a piecewise polynomial in
  the scaled time s = (t - t_k) / T_k of each segment (well conditioned for a 6th-degree
  fit over 150 us): built by :func:`constant_velocity`, :func:`polynomial_displacement`
  (u = sum c_k t^k up to ``until``, then the velocity at ``until`` is held, or the
  nodes stop),
  :func:`velocity_table` (piecewise-linear velocity, integrated exactly; the last
  velocity is held) and :func:`displacement_table` (monotone cubic PCHIP interpolation of
  (t, u) pairs, continuous velocity; the last displacement is held).
- :class:`Wall`: a rigid plane wall (a point and the unit normal pointing to the side
  the nodes stay on), penalty normal force and Coulomb friction (``friction`` = mu).

The kernel :func:`curve_eval` returns (u, du/dt, d2u/dt2) at t.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from macro.jit import kernel

MAX_DEGREE = 7
"""Largest polynomial degree of a motion-curve segment (coefficient rows of width 8)."""

COMPONENTS = {"x": (0,), "y": (1,), "xy": (0, 1)}


@dataclass(frozen=True)
class MotionCurve:
    """Piecewise polynomial u(t) [m]: segment k starts at t0[k] [s], has time scale
    T[k] [s] and coefficients coef[k] (u = sum_j coef[k, j] s^j, s = (t - t0[k]) / T[k]);
    the last segment extends to t = inf. ``kind`` and ``source`` describe its origin."""

    t0: np.ndarray
    T: np.ndarray
    coef: np.ndarray
    kind: str = ""
    source: dict = field(default_factory=dict)

    def __post_init__(self):
        t0 = np.ascontiguousarray(self.t0, dtype=np.float64).reshape(-1)
        T = np.ascontiguousarray(self.T, dtype=np.float64).reshape(-1)
        coef = np.zeros((t0.size, MAX_DEGREE + 1))
        c = np.asarray(self.coef, dtype=np.float64).reshape(t0.size, -1)
        if c.shape[1] > MAX_DEGREE + 1:
            raise ValueError(f"motion curve: degree {c.shape[1] - 1} is out of range; "
                             f"allowed <= {MAX_DEGREE}")
        coef[:, :c.shape[1]] = c
        if t0.size < 1 or T.size != t0.size or np.any(T <= 0.0) or np.any(np.diff(t0) <= 0.0):
            raise ValueError("motion curve: segments need increasing start times and "
                             "positive time scales")
        if t0[0] != 0.0:
            raise ValueError(f"motion curve: starts at t = {t0[0]} s; allowed 0")
        if not (np.all(np.isfinite(coef)) and np.all(np.isfinite(t0))):
            raise ValueError("motion curve: non-finite coefficients")
        object.__setattr__(self, "t0", t0)
        object.__setattr__(self, "T", T)
        object.__setattr__(self, "coef", coef)

    def __call__(self, t):
        """(u [m], v [m/s], a [m/s2]) at the times t (NumPy)."""
        t = np.atleast_1d(np.asarray(t, dtype=np.float64))
        out = np.array([curve_eval_py(float(tt), self.t0, self.T, self.coef) for tt in t])
        return out[:, 0], out[:, 1], out[:, 2]


def constant_velocity(v) -> MotionCurve:
    """u = v t [m] (v [m/s])."""
    return MotionCurve(t0=[0.0], T=[1.0], coef=[[0.0, float(v)]], kind="velocity",
                       source={"velocity": float(v)})


def polynomial_displacement(coefficients, until, after="velocity") -> MotionCurve:
    """u = sum_k c_k t^k [m] (t [s], c_k SI) for 0 <= t <= until [s]; after ``until``
    the velocity there is held (``after`` = "velocity") or the nodes stop ("stop").
    u(0) = c_0 should be 0 (the nodes start where the mesh is)."""
    if after not in ("velocity", "stop"):
        raise ValueError(f"displacement polynomial: after = {after!r}; allowed 'velocity', "
                         "'stop'")
    c = np.asarray(coefficients, dtype=np.float64).reshape(-1)
    until = float(until)
    if not (c.size >= 1 and np.all(np.isfinite(c))):
        raise ValueError("displacement polynomial: coefficients must be finite numbers")
    if c.size - 1 > MAX_DEGREE:
        raise ValueError(f"displacement polynomial: degree {c.size - 1} is out of range; "
                         f"allowed <= {MAX_DEGREE}")
    if not (np.isfinite(until) and until > 0.0):
        raise ValueError(f"displacement polynomial: until = {until} s is out of range; "
                         "allowed > 0")
    scaled = c * until ** np.arange(c.size)
    p = np.polynomial.Polynomial(c)
    u1, v1 = float(p(until)), float(p.deriv()(until)) if after == "velocity" else 0.0
    return MotionCurve(t0=[0.0, until], T=[until, 1.0],
                       coef=np.array([np.pad(scaled, (0, MAX_DEGREE + 1 - c.size)),
                                      np.pad([u1, v1], (0, MAX_DEGREE - 1))]),
                       kind="polynomial", source={"coefficients": c.tolist(), "until": until,
                                                  "after": after})


def _check_table(t, y, what):
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    y = np.asarray(y, dtype=np.float64).reshape(-1)
    if t.size < 2 or t.size != y.size:
        raise ValueError(f"{what} table: needs at least two (t, value) pairs")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise ValueError(f"{what} table: non-finite entries")
    if t[0] != 0.0 or np.any(np.diff(t) <= 0.0):
        raise ValueError(f"{what} table: times must start at 0 and increase")
    return t, y


def velocity_table(t, v) -> MotionCurve:
    """Piecewise-linear velocity through (t_k, v_k) [s, m/s], u(0) = 0, integrated
    exactly (u piecewise quadratic); v_last is held after the last time."""
    t, v = _check_table(t, v, "velocity")
    dt = np.diff(t)
    u = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)])
    coef = np.zeros((t.size, MAX_DEGREE + 1))
    coef[:-1, 0] = u[:-1]
    coef[:-1, 1] = v[:-1] * dt
    coef[:-1, 2] = 0.5 * (v[1:] - v[:-1]) * dt
    coef[-1, 0], coef[-1, 1] = u[-1], v[-1]
    return MotionCurve(t0=t, T=np.append(dt, 1.0), coef=coef, kind="velocity_table",
                       source={"t": t.tolist(), "v": v.tolist()})


def displacement_table(t, u) -> MotionCurve:
    """Monotone cubic (PCHIP) interpolation through (t_k, u_k) [s, m] with u_0 = 0;
    u_last is held after the last time."""
    from scipy.interpolate import PchipInterpolator

    t, u = _check_table(t, u, "displacement")
    if u[0] != 0.0:
        raise ValueError(f"displacement table: u(0) = {u[0]} m; allowed 0")
    pp = PchipInterpolator(t, u)
    dt = np.diff(t)
    coef = np.zeros((t.size, MAX_DEGREE + 1))
    # pp.c[m, k]: coefficient of (t - t_k)^(3 - m) on interval k
    for j in range(4):
        coef[:-1, j] = pp.c[3 - j] * dt ** j
    coef[-1, 0] = u[-1]
    return MotionCurve(t0=t, T=np.append(dt, 1.0), coef=coef, kind="displacement_table",
                       source={"t": t.tolist(), "u": u.tolist()})


@dataclass(frozen=True)
class Fix:
    """Hold ``components`` ("x", "y" or "xy") of node set ``nodes`` ("body.set") at rest."""

    nodes: str
    components: str = "xy"

    def __post_init__(self):
        if self.components not in COMPONENTS:
            raise ValueError(f"fix {self.nodes}: components = {self.components!r}; allowed "
                             f"{sorted(COMPONENTS)}")


@dataclass(frozen=True)
class Drive:
    """Component ``component`` ("x" or "y") of node set ``nodes`` follows u(t) of
    ``curve`` (a :class:`MotionCurve`) from its reference position."""

    nodes: str
    component: str
    curve: MotionCurve

    def __post_init__(self):
        if self.component not in ("x", "y"):
            raise ValueError(f"drive {self.nodes}: component = {self.component!r}; allowed "
                             "'x', 'y'")
        if not isinstance(self.curve, MotionCurve):
            raise ValueError(f"drive {self.nodes}: curve must be a MotionCurve")


@dataclass(frozen=True)
class Wall:
    """A rigid wall through ``point`` [m] with unit ``normal`` (towards the side the
    nodes of ``nodes`` (node-set names "body.set") stay on): penalty ``stiffness`` K
    [N/m3] (force K gap per unit contact area; None: automatic, as
    ``macro.plane.contact.Contact``), Coulomb ``friction`` mu >= 0, normal ``damping``
    as a fraction of critical (``macro.plane.contact``)."""

    name: str
    nodes: tuple
    point: tuple
    normal: tuple
    stiffness: float | None = None
    friction: float = 0.0
    damping: float = 0.1

    def __post_init__(self):
        n = np.asarray(self.normal, dtype=np.float64)
        if n.shape != (2,) or not np.all(np.isfinite(n)) or np.hypot(*n) == 0.0:
            raise ValueError(f"wall {self.name}: normal = {self.normal}; allowed two numbers,"
                             " not both 0")
        object.__setattr__(self, "normal", tuple((n / np.hypot(*n)).tolist()))
        p = np.asarray(self.point, dtype=np.float64)
        if p.shape != (2,) or not np.all(np.isfinite(p)):
            raise ValueError(f"wall {self.name}: point = {self.point}; allowed two numbers")
        object.__setattr__(self, "point", tuple(p.tolist()))
        if self.stiffness is not None and not (math.isfinite(self.stiffness)
                                               and self.stiffness > 0.0):
            raise ValueError(f"wall {self.name}: stiffness = {self.stiffness} N/m3 is out of "
                             "range; allowed > 0")
        if not (math.isfinite(self.friction) and self.friction >= 0.0):
            raise ValueError(f"wall {self.name}: friction = {self.friction} is out of range; "
                             "allowed >= 0")
        if not (math.isfinite(self.damping) and 0.0 <= self.damping <= 1.0):
            raise ValueError(f"wall {self.name}: damping = {self.damping} is out of range; "
                             "allowed 0 <= damping <= 1 (fraction of critical)")
        if isinstance(self.nodes, str) or not self.nodes:
            raise ValueError(f"wall {self.name}: nodes must be a non-empty list of node sets")


# ----------------------------------------------------------------------------- kernel


@kernel(inline=True)
def curve_eval(t, first, last, t0, T, coef):
    """(u, du/dt, d2u/dt2) of the motion curve stored in segments first..last-1 at t [s]
    (Horner in the scaled time)."""
    j = first
    while j + 1 < last and t >= t0[j + 1]:
        j += 1
    s = (t - t0[j]) / T[j]
    u = 0.0
    du = 0.0
    d2u = 0.0
    for k in range(coef.shape[1] - 1, -1, -1):
        d2u = d2u * s + du
        du = du * s + u
        u = u * s + coef[j, k]
    inv = 1.0 / T[j]
    return u, du * inv, 2.0 * d2u * inv * inv


def curve_eval_py(t, t0, T, coef):
    """Plain-Python twin of :func:`curve_eval` over a whole curve (NumPy polynomial)."""
    j = int(np.searchsorted(t0, t, side="right") - 1)
    j = min(max(j, 0), t0.size - 1)
    s = (t - t0[j]) / T[j]
    p = np.polynomial.Polynomial(coef[j])
    return (float(p(s)), float(p.deriv(1)(s)) / T[j], float(p.deriv(2)(s)) / T[j] ** 2)
