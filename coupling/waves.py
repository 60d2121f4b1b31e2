"""Wave-front detection in a body's element fields and wave speeds (paper Fig. 24).

A front is the first arrival of a criterion at each element: the first time the field
crosses a threshold (``above``: field >= threshold, e.g. pressure above a small value
for the elastic precursor, plastic strain above a small value for the plastic
compaction wave; ``below``: field <= threshold, e.g. distension alpha below
alpha0 - delta where pores collapse), linearly interpolated between output frames.
Fronts running into material at rest have the same speed in material (X) and current
(x) coordinates; behind the precursor the material moves, so :func:`front_positions`
also gives the current position of each element at its arrival time. The wave speed
is the slope of a straight line (``scipy.stats.linregress``) through (arrival time,
position), fitted over the leading stretch where arrivals are in order (the incident
wave, before any reflection arrives from the far end).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import linregress


def first_crossing_times(t, field, threshold, direction="above"):
    """First time [s] each column of ``field`` (frames x points) crosses ``threshold``.

    ``direction="above"``: first t with field >= threshold; ``"below"``: field <=
    threshold. Linear interpolation between the two frames that bracket the crossing;
    NaN for a point that never crosses, and t[0] for one already across at t[0].
    """
    t = np.asarray(t, dtype=np.float64)
    f = np.asarray(field, dtype=np.float64)
    if f.ndim != 2 or f.shape[0] != t.size:
        raise ValueError(f"field shape {f.shape}; allowed (frames = {t.size}, points)")
    if t.size < 2 or np.any(np.diff(t) <= 0.0):
        raise ValueError("t must hold >= 2 strictly increasing frame times")
    if not np.isfinite(threshold):
        raise ValueError(f"threshold = {threshold} is out of range; allowed finite")
    if direction not in ("above", "below"):
        raise ValueError(f"direction = {direction!r}; allowed 'above', 'below'")
    if not np.all(np.isfinite(f)):
        raise ValueError("field holds NaN/inf values")
    g = f - threshold if direction == "above" else threshold - f  # crossed where g >= 0
    crossed = g >= 0.0
    out = np.full(f.shape[1], np.nan)
    any_c = crossed.any(axis=0)
    k = np.argmax(crossed, axis=0)
    for j in np.flatnonzero(any_c):
        kj = k[j]
        if kj == 0:
            out[j] = t[0]
            continue
        g0, g1 = g[kj - 1, j], g[kj, j]  # g0 < 0 <= g1
        out[j] = t[kj - 1] + (t[kj] - t[kj - 1]) * (-g0) / (g1 - g0)
    return out


def leading_ordered(times, tol=0.0):
    """Length of the leading stretch of ``times`` that is finite and non-decreasing
    (within ``tol`` [s]): the points reached in order by a wave entering at point 0."""
    n = 0
    last = -np.inf
    for tj in np.asarray(times, dtype=np.float64):
        if not np.isfinite(tj) or tj < last - tol:
            break
        last = max(last, tj)
        n += 1
    return n


@dataclass(frozen=True)
class WaveFit:
    """A straight-line fit position = speed * (t - t_entry) of one front.

    ``t`` [s] arrival times and ``position`` [m] of the points used; ``speed`` [m/s],
    ``intercept`` [m] of position at t = 0, ``rvalue`` correlation, ``stderr`` [m/s]."""

    t: np.ndarray
    position: np.ndarray
    speed: float
    intercept: float
    rvalue: float
    stderr: float


def fit_front(t_arrival, position, min_points=3, tol=0.0) -> WaveFit:
    """Fit a line to the leading in-order stretch of (t_arrival [s], position [m])."""
    t_arrival = np.asarray(t_arrival, dtype=np.float64)
    position = np.asarray(position, dtype=np.float64)
    if t_arrival.shape != position.shape:
        raise ValueError(f"t_arrival shape {t_arrival.shape} != position shape {position.shape}")
    n = leading_ordered(t_arrival, tol=tol)
    if n < min_points:
        raise ValueError(f"front reached only {n} point(s) in order; allowed >= {min_points} "
                         "(threshold too high, or run too short?)")
    tt, xx = t_arrival[:n], position[:n]
    if np.ptp(tt) <= 0.0:
        raise ValueError("front arrival times do not vary: cannot fit a speed")
    fit = linregress(tt, xx)
    return WaveFit(t=tt, position=xx, speed=float(fit.slope), intercept=float(fit.intercept),
                   rvalue=float(fit.rvalue), stderr=float(fit.stderr))


def front_positions(t, X_e, x_e, field, threshold, direction="above"):
    """(arrival times [s], material positions X_e [m], current positions [m] at arrival)
    of the front defined by ``field`` crossing ``threshold`` (see first_crossing_times).
    ``X_e`` (points,) and ``x_e`` (frames x points) are element-centre coordinates."""
    ta = first_crossing_times(t, field, threshold, direction)
    x_e = np.asarray(x_e, dtype=np.float64)
    cur = np.full(ta.size, np.nan)
    for j in np.flatnonzero(np.isfinite(ta)):
        cur[j] = np.interp(ta[j], t, x_e[:, j])
    return ta, np.asarray(X_e, dtype=np.float64), cur


def front_fits(time, X, x, field, threshold, direction="above"):
    """(lab-frame WaveFit, material-frame WaveFit) of the front where ``field``
    (frames x elements) crosses ``threshold``, entering at the body's front X[0].

    ``X`` (nodes,) [m], ``x`` (frames x nodes) [m]; positions are element centres
    measured from X[0] (current coordinates for the lab frame)."""
    X = np.asarray(X, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    Xe = 0.5 * (X[1:] + X[:-1]) - X[0]
    xe = 0.5 * (x[:, 1:] + x[:, :-1]) - X[0]
    ta, mat, cur = front_positions(time, Xe, xe, field, threshold, direction)
    return fit_front(ta, cur), fit_front(ta, mat)


def specimen_fronts(time, X, x, pressure, plastic_strain, p_threshold=1e6,
                    eps_threshold=1e-2):
    """The two waves of a porous body (paper Fig. 24): the elastic precursor (first
    pressure >= ``p_threshold`` [Pa]) and the plastic compaction wave (first
    equivalent plastic strain >= ``eps_threshold``), both entering at X[0].

    Returns a dict of WaveFit: ``precursor`` and ``compaction`` (lab frame, current
    coordinates) and ``precursor_material``, ``compaction_material`` (X - X[0]).
    """
    out = {}
    for key, fld, thr in (("precursor", pressure, p_threshold),
                          ("compaction", plastic_strain, eps_threshold)):
        out[key], out[key + "_material"] = front_fits(time, X, x, fld, thr, "above")
    return out


def pore_collapse_onset(time, X, alpha, alpha0, d_alpha=1e-3):
    """(t [s], X - X[0] [m] of the element centre) where the distension first drops to
    alpha0 - ``d_alpha``: where pore collapse begins; (NaN, NaN) if it never does."""
    X = np.asarray(X, dtype=np.float64)
    ta = first_crossing_times(time, alpha, alpha0 - d_alpha, "below")
    if not np.any(np.isfinite(ta)):
        return float("nan"), float("nan")
    j = int(np.nanargmin(ta))
    return float(ta[j]), float(0.5 * (X[j] + X[j + 1]) - X[0])
