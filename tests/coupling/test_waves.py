"""coupling.waves on synthetic two-wave fields with known speeds."""

from __future__ import annotations

import numpy as np
import pytest

from coupling.waves import (
    first_crossing_times,
    fit_front,
    leading_ordered,
    pore_collapse_onset,
    specimen_fronts,
)

C1 = 3460.0  # precursor speed [m/s]
C2L = 1060.0  # compaction front speed in material coordinates [m/s]
UP = 25.0  # particle velocity behind the precursor [m/s]
ALPHA0 = 1.0 / 0.7


def synthetic(nodes=101, dt=0.25e-6, t_end=30e-6, t0=2e-6):
    """A 20 mm body: a pressure ramp at C1 (10 MPa over 2 mm), a plastic-strain ramp at
    C2L (0 -> 0.05 over 1 mm) and an alpha ramp (alpha0 -> 1) with it; material behind
    the precursor moves at UP."""
    X = np.linspace(0.0, 0.02, nodes)
    t = np.arange(0.0, t_end + 0.5 * dt, dt)
    s1 = C1 * (t[:, None] - t0) - X[None, :]  # distance behind the precursor [m]
    x = X[None, :] + UP * np.clip(s1, 0.0, None) / C1
    Xe = 0.5 * (X[1:] + X[:-1])
    s1e = C1 * (t[:, None] - t0) - Xe[None, :]
    s2e = C2L * (t[:, None] - t0) - Xe[None, :]
    p = 10e6 * np.clip(s1e / 2e-3, 0.0, 1.0)
    alpha = ALPHA0 - (ALPHA0 - 1.0) * np.clip(s2e / 1e-3, 0.0, 1.0)
    eps = 0.05 * np.clip(s2e / 1e-3, 0.0, 1.0)
    return t, X, x, p, eps, alpha


def test_two_wave_speeds_recovered():
    t, X, x, p, eps, alpha = synthetic()
    # thresholds mid-ramp: both frames that bracket a crossing lie on the linear ramp,
    # so in material coordinates the fitted fronts are exact
    fronts = specimen_fronts(t, X, x, p, eps, p_threshold=5e6, eps_threshold=0.025)
    assert fronts["precursor_material"].speed == pytest.approx(C1, rel=1e-9)
    assert fronts["compaction_material"].speed == pytest.approx(C2L, rel=1e-9)
    # lab frame: the precursor runs into material at rest, speed C1; the compaction
    # front into material moving at UP (behind the precursor):
    # x_f = X_f + UP (t - X_f / C1), X_f = C2L t  =>  dx_f/dt = C2L (1 - UP/C1) + UP.
    # The current position at arrival is interpolated in time across the kink of the
    # node histories: error <= UP dt per point, i.e. a few 1e-4 of the speed.
    assert fronts["precursor"].speed == pytest.approx(C1, rel=1e-3)
    assert fronts["compaction"].speed == pytest.approx(C2L * (1 - UP / C1) + UP, rel=1e-3)
    assert abs(fronts["compaction"].speed - C2L) > 10.0  # the frames differ measurably
    assert fronts["precursor"].rvalue > 0.999999
    # entry time: the precursor (threshold 5 MPa = 1 mm behind the ramp head) reaches
    # the first element centre (0.1 mm) at t0 + 1.1 mm / C1
    assert fronts["precursor"].t[0] == pytest.approx(2e-6 + 1.1e-3 / C1, rel=1e-9)


def test_foot_threshold_error_bounded_by_frame_interval():
    """At a threshold near the foot of the ramp the bracketing frame may precede the
    front: each arrival is then early by less than one frame interval dt."""
    t, X, x, p, eps, alpha = synthetic()
    f = specimen_fronts(t, X, x, p, eps, p_threshold=1e6, eps_threshold=1e-4)
    Xe = 0.5 * (X[1:] + X[:-1])
    exact = 2e-6 + (Xe + 2e-4) / C1
    err = exact - f["precursor_material"].t
    assert np.all(err >= -1e-15) and np.all(err < 0.25e-6)
    assert f["precursor_material"].speed == pytest.approx(C1, rel=2e-3)


def test_pore_collapse_onset():
    t, X, x, p, eps, alpha = synthetic()
    t_on, X_on = pore_collapse_onset(t, X, alpha, ALPHA0, d_alpha=0.2)
    # the alpha ramp (0.4286 over 1 mm) reaches alpha0 - 0.2 at 0.467 mm behind its
    # head, first at the first element centre (0.1 mm)
    assert X_on == pytest.approx(1e-4)
    assert t_on == pytest.approx(2e-6 + (1e-4 + 0.2 / (ALPHA0 - 1.0) * 1e-3) / C2L, rel=1e-9)
    assert np.isnan(pore_collapse_onset(t, X, alpha, ALPHA0, d_alpha=0.5)[0])


def test_crossing_interpolates_linear_history():
    t = np.linspace(0.0, 1.0, 11)
    f = np.stack([3.0 * t, 1.0 - 2.0 * t, np.zeros_like(t)], axis=1)
    ta = first_crossing_times(t, f, 0.45, "above")
    assert ta[0] == pytest.approx(0.15)
    assert ta[1] == 0.0  # already above at t[0]
    assert np.isnan(ta[2])
    tb = first_crossing_times(t, f, 0.45, "below")
    assert tb[1] == pytest.approx(0.275)


def test_reflection_excluded_and_bad_input():
    assert leading_ordered([1.0, 2.0, 3.0, 2.5, 4.0]) == 3
    assert leading_ordered([1.0, np.nan, 3.0]) == 1
    fit = fit_front([1.0, 2.0, 3.0, 2.0], [0.0, 1.0, 2.0, 3.0])
    assert fit.speed == pytest.approx(1.0)
    with pytest.raises(ValueError, match="in order"):
        fit_front([1.0, np.nan, 2.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="NaN"):
        first_crossing_times([0.0, 1.0], [[0.0], [np.nan]], 0.5)
    with pytest.raises(ValueError, match="direction"):
        first_crossing_times([0.0, 1.0], [[0.0], [1.0]], 0.5, "sideways")
