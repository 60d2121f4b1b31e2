"""Pistons from a 1D run: a node's displacement history as a prescribed motion.

The paper's quasi-3D run (Section 4.2, Fig. 29a) drives the specimen's impacted face with
"the velocity profile of the piston ... obtained from curve-fitting one-dimensional
plunger displacement result with a 6th degree polynomial". The paper leaves open the
fit interval, the weighting, the end conditions and what happens after the fit; we
choose (docs/model/plane.md):

- the interval: the plunger's stroke, from the impact (t = 0) to its largest
  displacement (``interval = "stroke"``; 88 us at 130 m/s), every output frame, equal
  weights; after it the piston stops (the plunger's rebound of ~0.8 mm afterwards is not
  followed). Over the whole 150 us (``interval = "all"``; the velocity at the end is then
  held) a 6th-degree polynomial cannot follow the stop and the rebound: its rms residual
  is 0.11 mm against 0.013 mm over the stroke, at 130 m/s;
- u(0) = 0 and du/dt(0) = 0 (the piston starts from rest at the specimen face, as the
  plunger does: its face only moves once the wave has crossed it), so the basis is
  s^2 ... s^n in the scaled time s = t / t_fit (conditioning).

``fit = "table"`` instead interpolates the history itself (PCHIP, continuous velocity):
the same piston as the 1D plunger to the frame spacing, for the equivalence tests.
"""

from __future__ import annotations

import numpy as np

from macro.plane.boundary import MotionCurve, displacement_table, polynomial_displacement

INTERVALS = ("stroke", "all")


def fit_polynomial_piston(t, u, degree=6, interval="stroke"):
    """(MotionCurve, info) of the least-squares polynomial u(t) = sum_{k=2..degree} c_k t^k
    through the history (t [s], u [m]) with u(0) = u'(0) = 0, over the stroke (to the
    largest u; then the piston stops) or over the whole history (then its end velocity is
    held); info holds the SI coefficients (c_0 = c_1 = 0 first), the fit interval, the
    rms and largest residual [m] over the fit interval and over the whole history."""
    t = np.asarray(t, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)
    if interval not in INTERVALS:
        raise ValueError(f"piston fit: interval = {interval!r}; allowed {INTERVALS}")
    if not (2 <= degree <= 7):
        raise ValueError(f"piston fit: degree = {degree} is out of range; allowed 2..7")
    if t.ndim != 1 or t.size != u.size or t[0] != 0.0:
        raise ValueError("piston fit: needs a history (t, u) from t = 0")
    end = int(np.argmax(u)) if interval == "stroke" else t.size - 1
    if end + 1 < degree + 1:
        raise ValueError(f"piston fit: {end + 1} frames in the fit interval; allowed more "
                         f"than the degree ({degree})")
    T = float(t[end])
    s = t[:end + 1] / T
    A = np.column_stack([s ** k for k in range(2, degree + 1)])
    a, *_ = np.linalg.lstsq(A, u[:end + 1], rcond=None)
    coef = np.concatenate([[0.0, 0.0], a / T ** np.arange(2, degree + 1)])
    curve = polynomial_displacement(coef, T, after="stop" if interval == "stroke"
                                    else "velocity")
    resid = curve(t)[0] - u
    fit = resid[:end + 1]
    info = {"fit": "polynomial", "degree": int(degree), "interval": interval,
            "coefficients": coef.tolist(), "until": T,
            "rms_residual": float(np.sqrt(np.mean(fit ** 2))),
            "max_residual": float(np.max(np.abs(fit))),
            "rms_residual_all": float(np.sqrt(np.mean(resid ** 2))), "frames": int(t.size)}
    return curve, info


def table_piston(t, u):
    """(MotionCurve, info) of the PCHIP interpolation of the history (t [s], u [m])."""
    return displacement_table(t, u), {"fit": "table", "frames": int(np.size(t))}


def scaled(curve: MotionCurve, factor: float) -> MotionCurve:
    """The motion factor x u(t) (e.g. -1: the 1D +x axis onto the 2D -y axis)."""
    return MotionCurve(t0=curve.t0, T=curve.T, coef=curve.coef * float(factor),
                       kind=curve.kind, source=dict(curve.source, scale=float(factor)))
