"""The unloading branch of a compression curve: unloading modulus, permanent densification.

For Algorithm 1's unloading branch (paper Section 2.3; today it unloads along K(phi)) a
DEM curve gives, at the largest compression alpha_max = alpha_min of the protocol,

- K_unload = -dp / d ln V at the start of unloading [Pa] (V the cell volume, so
  d ln V = d ln alpha): the slope of the quadratic in ln alpha through the last loading
  point and the first two unloading points, taken at alpha_max (second order in the
  unloading step).  With ``measure="axial"`` it is -d sigma_axial / d ln V, the
  constrained (die) unloading modulus of a uniaxial curve.
- alpha_zero: where the unloading pressure first reaches zero, bracketed by the last
  point with p > 0 and the first with p <= 0.  :func:`micro.compress.compress` refines
  the bracket by bisection (extra relaxations, 1e-4 of an unloading step); for a curve
  without that (LAMMPS) it is estimated inside the bracket by extrapolating p^(2/3)
  linearly from the last two positive points (exact when the contacts open together
  with F ~ (delta - delta_r)^(3/2), as the Mesarovic-Johnson unloading and Hertz do near
  opening; approximate otherwise);
- the permanent densification alpha0 - alpha_zero (0 for an elastic law, > 0 for a
  plastic one).

docs/model/dem.md "Unloading" derives the closed form these are tested against.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["unloading_bulk_modulus", "zero_pressure_alpha", "unloading_summary"]


def _branches(curve, measure):
    s = curve.stress_measure(measure)
    load = curve.branch == 0
    un = curve.branch == 1
    return curve.alpha[load], s[load], curve.alpha[un], s[un]


def unloading_bulk_modulus(curve, measure: str = "mean") -> float:
    """K_unload = -d(stress)/d ln V [Pa] at the start of the unloading branch.

    Quadratic through (ln alpha, stress) of the last loading point and the first two
    unloading points, differentiated at the first of them; with one unloading point the
    one-sided difference.  ValueError if the curve has no unloading point.
    """
    a_l, s_l, a_u, s_u = _branches(curve, measure)
    if len(a_u) < 1 or len(a_l) < 1:
        raise ValueError("curve has no unloading branch; allowed a curve compressed with "
                         "unload = True")
    x = np.log(np.concatenate([a_l[-1:], a_u[:2]]))
    y = np.concatenate([s_l[-1:], s_u[:2]])
    if len(x) == 2:
        return float(-(y[1] - y[0]) / (x[1] - x[0]))
    # derivative at x0 of the interpolating quadratic (Lagrange form)
    x0, x1, x2 = x
    y0, y1, y2 = y
    d = (y0 * (2 * x0 - x1 - x2) / ((x0 - x1) * (x0 - x2))
         + y1 * (x0 - x2) / ((x1 - x0) * (x1 - x2))
         + y2 * (x0 - x1) / ((x2 - x0) * (x2 - x1)))
    return float(-d)


def zero_pressure_alpha(curve) -> tuple[float, float, float] | None:
    """(estimate, lo, hi): the alpha at which the unloading pressure first reaches 0,
    bracketed by [lo, hi]; None if the unloading branch never reaches p <= 0."""
    _, _, a_u, p_u = _branches(curve, "mean")
    a_l, p_l = curve.alpha[curve.branch == 0], curve.pressure[curve.branch == 0]
    a = np.concatenate([a_l[-1:], a_u])
    p = np.concatenate([p_l[-1:], p_u])
    zero = np.flatnonzero(p <= 0.0)
    if len(zero) == 0 or zero[0] == 0:
        return None
    k = int(zero[0])
    lo, hi = float(a[k - 1]), float(a[k])
    est = 0.5 * (lo + hi)
    if k >= 2 and p[k - 2] > p[k - 1] > 0.0:
        q1, q2 = p[k - 2] ** (2.0 / 3.0), p[k - 1] ** (2.0 / 3.0)
        guess = a[k - 1] + (a[k - 1] - a[k - 2]) * q2 / (q1 - q2)
        if lo <= guess <= hi and math.isfinite(guess):
            est = float(guess)
    return est, lo, hi


def unloading_summary(curve, alpha0: float, refined=None, measure: str = "mean") -> dict:
    """JSON-able summary of the unloading branch for the curve's provenance;
    ``refined`` = (lo, hi), a bisected bracket of the zero-pressure alpha, if known."""
    a_l = curve.alpha[curve.branch == 0]
    out = {"alpha_max_compression": float(a_l[-1]) if len(a_l) else None,
           "p_max_Pa": float(np.max(curve.pressure)) if len(curve) else None,
           "bulk_modulus_Pa": unloading_bulk_modulus(curve, measure),
           "bulk_modulus_measure": measure,
           "bulk_modulus_definition": "-d(stress)/d ln V at the start of unloading "
                                      "(quadratic in ln alpha through the last loading "
                                      "and first two unloading points)"}
    positive = int(np.sum(curve.pressure[curve.branch == 1] > 0.0))
    if positive < 2:
        out["bulk_modulus_warning"] = (f"only {positive} unloading point(s) with p > 0: the "
                                       "modulus spans the opening of contacts; use a larger "
                                       "unload_refine")
    if measure == "mean" and curve.deformation == "uniaxial":
        out["axial_modulus_Pa"] = unloading_bulk_modulus(curve, "axial")
    z = zero_pressure_alpha(curve)
    if refined is not None:
        lo, hi = (float(v) for v in refined)
        z = (0.5 * (lo + hi), lo, hi)
        out["alpha_zero_pressure_method"] = "bisection of extra relaxations"
    elif z is not None:
        out["alpha_zero_pressure_method"] = "p^(2/3) extrapolation inside the bracket"
    if z is not None:
        out["alpha_zero_pressure"] = z[0]
        out["alpha_zero_pressure_bracket"] = [z[1], z[2]]
        out["permanent_densification"] = float(alpha0 - z[0])
    else:
        out["alpha_zero_pressure"] = None
    return out
