"""Maps of a learned law p(alpha) on [alpha_lo, alpha0] onto a specimen of another alpha0'.

``map_law(law, alpha0_new, how)`` with ``how`` in :data:`MAPS` (docs/model/law_coupling.md,
"Rescaling to the specimen's alpha0"); D = alpha0 - alpha0':

* ``"affine"`` (default, ``law.rescaled``): alpha' = 1 + (alpha - 1) r,
  r = (alpha0' - 1)/(alpha0 - 1), p'(alpha') = p(alpha);
* ``"shift"``: alpha' = alpha - D, p'(alpha') = p(alpha' + D) on
  [max(1, alpha_lo - D), alpha0'] (the same distension drop from first contact gives
  the same pressure: the law is cut at alpha' = 1, where p' = p(1 + D) < p(1));
* ``"offset"``: p'(alpha) = p(alpha) - p(alpha0') on [alpha_lo, alpha0'] (the lattice
  pre-compressed to alpha0' with its preload removed; needs alpha0' < alpha0).

Every map is exact for the law's representation (monomials composed, Chebyshev series
re-expanded on the new domain, Hermite tables split at the cut); the parametric laws
(Carroll-Holt, the peers) take alpha0 as a physical parameter, so every map rebuilds them
at alpha0' (``law.rescaled``).
"""

from __future__ import annotations

import numpy as np

from coupling.laws import (
    HEADER,
    ChebyshevLaw,
    PolynomialLaw,
    TabulatedLaw,
)

MAPS = ("affine", "offset", "shift")
"""Allowed values of the ``map`` key."""

MAP_FORMULAS = {
    "affine": "alpha' = 1 + (alpha - 1)(alpha0' - 1)/(alpha0 - 1), p'(alpha') = p(alpha)",
    "shift": "shift: alpha' = alpha - (alpha0 - alpha0'), p'(alpha') = p(alpha)",
    "offset": "offset: p'(alpha) = p(alpha) - p(alpha0'), alpha in [alpha_lo, alpha0']",
}
"""The formula recorded in ``info["rescaled"]["map"]`` (affine: the text used before the
map became a choice, so an affine run keeps its cache key)."""


def check_map(how, key="map") -> str:
    """``how`` if it is one of :data:`MAPS`; ValueError naming ``key`` otherwise."""
    if how not in MAPS:
        raise ValueError(f"{key} = {how!r} is out of range; allowed one of {MAPS}")
    return how


def _provenance(law, alpha0_new, how):
    prov = dict(law.provenance)
    prov["rescaled"] = {"from_alpha0": law.alpha0, "to_alpha0": float(alpha0_new),
                        "map": MAP_FORMULAS[how]}
    return prov


def _window(law, alpha0_new, how):
    """(lo', D, cut) of the mapped law: its domain start, the alpha shift D (mapped alpha'
    = alpha - D) and the original-alpha interval [cut_lo, cut_hi] it keeps."""
    lo, a0 = law.domain
    if how == "shift":
        d = a0 - alpha0_new
        lo_new = max(1.0, lo - d)
        return lo_new, d, (lo_new + d, a0)
    if not alpha0_new < a0:
        raise ValueError(f"map = 'offset' needs the specimen's alpha0 = {alpha0_new:.6g} below "
                         f"the law's alpha0 = {a0:.6g} (the law has no data beyond it); "
                         "allowed maps there: 'affine', 'shift'")
    if not alpha0_new > lo:
        raise ValueError(f"map = 'offset': alpha0 = {alpha0_new:.6g} is below the law's data "
                         f"(alpha_lo = {lo:.6g})")
    return lo, 0.0, (lo, alpha0_new)


def _polynomial(law, alpha0_new, how):
    lo_new, d, _ = _window(law, alpha0_new, how)
    P = np.polynomial.Polynomial(law.coefficients)
    if how == "shift":
        P = P(np.polynomial.Polynomial([d, 1.0]))
    else:
        P = P - P(alpha0_new)
    c = np.zeros(law.coefficients.size)
    c[:P.coef.size] = P.coef
    return PolynomialLaw.from_params(np.concatenate([[c.size, lo_new, alpha0_new, 1.0], c]),
                                     _provenance(law, alpha0_new, how))


def _chebyshev(law, alpha0_new, how):
    lo, a0 = law.domain
    e = float(law.params[3])
    lo_new, d, (c_lo, c_hi) = _window(law, alpha0_new, how)
    if how == "offset" and e != 1.0:
        raise ValueError(f"map = 'offset' of a ChebyshevLaw with e = {e:.6g}: p - p(alpha0') is "
                         "not a series in w = p**(1/e); allowed maps: 'affine', 'shift'")
    S = np.polynomial.Chebyshev(law.coefficients, domain=[lo, a0])
    S = S.convert(domain=[c_lo, c_hi])
    c = S.coef.copy()
    if how == "offset":
        c[0] -= S(alpha0_new)
    new = np.concatenate([[c.size, lo_new, alpha0_new, e], c])
    return ChebyshevLaw.from_params(new, _provenance(law, alpha0_new, how))


def _hermite_at(x, w, s, xq):
    """(w, dw/dalpha) of the cubic Hermite table (x, w, s) at xq (inside [x0, x_-1])."""
    i = int(np.clip(np.searchsorted(x, xq) - 1, 0, x.size - 2))
    h = x[i + 1] - x[i]
    t = (xq - x[i]) / h
    h00, h10 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t
    h01, h11 = -2 * t**3 + 3 * t**2, t**3 - t**2
    val = h00 * w[i] + h10 * h * s[i] + h01 * w[i + 1] + h11 * h * s[i + 1]
    d00, d10 = (6 * t**2 - 6 * t) / h, 3 * t**2 - 4 * t + 1
    d01, d11 = (-6 * t**2 + 6 * t) / h, 3 * t**2 - 2 * t
    return val, d00 * w[i] + d10 * s[i] + d01 * w[i + 1] + d11 * s[i + 1]


def _table(law, alpha0_new, how):
    n = int(round(law.params[0]))
    e = float(law.params[3])
    x = law.params[HEADER:HEADER + n]
    w = law.params[HEADER + n:HEADER + 2 * n]
    s = law.params[HEADER + 2 * n:HEADER + 3 * n]
    lo_new, d, (c_lo, c_hi) = _window(law, alpha0_new, how)
    if how == "offset" and e != 1.0:
        raise ValueError(f"map = 'offset' of a TabulatedLaw with e = {e:.6g}: p - p(alpha0') is "
                         "not a Hermite table of w = p**(1/e); allowed maps: 'affine', 'shift'")
    keep = (x > c_lo) & (x < c_hi)
    (w_lo, s_lo), (w_hi, s_hi) = (_hermite_at(x, w, s, q) for q in (c_lo, c_hi))
    xs = np.concatenate([[c_lo], x[keep], [c_hi]]) - d
    ws = np.concatenate([[w_lo], w[keep], [w_hi]])
    ss = np.concatenate([[s_lo], s[keep], [s_hi]])
    if how == "offset":
        ws = ws - w_hi
    xs[0], xs[-1], ws[-1] = lo_new, alpha0_new, 0.0
    m = xs.size
    new = np.concatenate([[m, lo_new, alpha0_new, e], xs, ws, ss])
    return TabulatedLaw.from_params(new, _provenance(law, alpha0_new, how))


_MAPPERS = {PolynomialLaw: _polynomial, ChebyshevLaw: _chebyshev, TabulatedLaw: _table}


def is_learned(law) -> bool:
    """True for a law the maps act on (table, Chebyshev, polynomial); False for a
    parametric law, rebuilt at the new alpha0 whatever the map."""
    return type(law) in _MAPPERS


def map_law(law, alpha0_new: float, how: str = "affine"):
    """``law`` mapped onto a specimen of first-contact distension ``alpha0_new`` by the map
    ``how`` (:data:`MAPS`; module docstring). ``"affine"`` is ``law.rescaled``."""
    check_map(how)
    alpha0_new = float(alpha0_new)
    if not (np.isfinite(alpha0_new) and alpha0_new > 1.0):
        raise ValueError(f"alpha0 = {alpha0_new!r} is out of range; allowed > 1 and finite")
    mapper = _MAPPERS.get(type(law))
    if how == "affine" or mapper is None:  # parametric laws: alpha0 is their own parameter
        return law.rescaled(alpha0_new)
    return mapper(law, alpha0_new, how)
