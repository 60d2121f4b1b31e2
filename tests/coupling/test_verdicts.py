"""The report's verdicts (coupling/verdicts.py): each one says "yes" on numbers that meet
its threshold and turns to "no" on a perturbed run's numbers, and names its threshold."""

import numpy as np
import pytest

from coupling import verdicts as V


def test_fig_5_6_needs_the_anomaly_and_the_bound():
    assert V.fig_5_6(True, 3000.0, 900.0, 936.0, 936.0).word == "yes"
    assert V.fig_5_6(True, 1000.0, 900.0, 936.0, 936.0).word == "partly"  # no anomaly
    assert V.fig_5_6(False, 1000.0, 900.0, 1200.0, 936.0).word == "no"
    assert "1.5" in V.fig_5_6(True, 3000.0, 900.0, 936.0, 936.0).text


def test_fig_17_turns_to_no_when_alpha_moves_below_p_crit_or_never_falls():
    alpha0, p_crit = 1.0 / 0.7, 246.574e6
    p = np.linspace(0.0, 4.0 * p_crit, 200)
    good = np.where(p < p_crit, alpha0, 1.0 + (alpha0 - 1.0) * np.exp(-(p - p_crit) / p_crit))
    assert V.fig_17(p.tolist(), good.tolist(), p_crit, alpha0).word == "yes"
    early = good - 1e-6 * (p < p_crit)  # pores collapsing below p_crit
    flat = np.full_like(p, alpha0)
    assert V.fig_17(p.tolist(), early.tolist(), p_crit, alpha0).word == "partly"
    assert V.fig_17(p.tolist(), (early * 0 + alpha0 + 1e-6).tolist(), p_crit,
                    alpha0).word == "no"
    assert V.fig_17(p.tolist(), flat.tolist(), p_crit, alpha0).word == "partly"


def test_fig_19_uses_a_tolerance_near_the_observed_drift():
    assert V.fig_19(0.0017, 0.01).word == "yes"
    assert V.fig_19(0.006, 0.9).word == "no"  # 0.6 % drift, momentum kept
    assert "0.005" in V.fig_19(0.0017, 0.01).text


def test_fig_20_needs_a_strict_decrease_in_sigma0():
    assert V.fig_20({60e6: 3.2, 90e6: 2.93, 120e6: 2.7}, 52.0).word == "yes"
    assert V.fig_20({60e6: 3.2, 90e6: 3.2, 120e6: 2.7}, 52.0).word == "no"
    assert V.fig_20({90e6: 2.93}, 52.0).word == "no"
    assert "52 m/s" in V.fig_20({60e6: 3.2, 90e6: 2.93}, 52.0).text


def test_fig_24_band_around_the_papers_speeds():
    assert V.fig_24(3.3, 1.1).word == "yes"
    assert V.fig_24(3.3, 1.4).word == "partly"
    assert V.fig_24(2.5, 1.4).word == "no"
    assert V.fig_24(None, 1.1).word == "no"
    assert "20 %" in V.fig_24(3.3, 1.1).text


def test_fig_25_uses_the_papers_90_us():
    assert V.fig_25(89.0, 130.0).word == "yes"
    assert V.fig_25(95.0, 130.0).word == "no"  # within the old 100 us, not the paper's 90
    assert V.fig_25(None, 130.0).word == "no"


def test_fig_26_needs_porosity_falling_with_velocity():
    assert V.fig_26({52.0: 0.22, 101.0: 0.008, 130.0: 1e-8}).word == "yes"
    assert V.fig_26({52.0: 0.22, 101.0: 0.3, 130.0: 1e-8}).word == "no"


def test_fig_31_needs_a_plastic_majority_at_the_lowest_velocity():
    assert V.fig_31([40.0, 150.0], [6.0, 80.0], [6.0, 23.0]).word == "yes"
    assert V.fig_31([52.0, 150.0], [17.6, 80.0], [8.8, 23.0]).word == "partly"  # 50 %
    assert V.fig_31([52.0, 150.0], [17.6, 80.0], [4.0, 40.0]).word == "no"


def test_fig_39_fails_on_equal_full_compaction():
    assert V.fig_39({52.0: 0.25, 130.0: 0.05}, {52.0: 0.22, 130.0: 1e-8}).word == "yes"
    assert V.fig_39({52.0: 0.25, 130.0: 0.0}, {52.0: 0.22, 130.0: 0.0}).word == "no"
    assert V.fig_39({52.0: 0.25}, {130.0: 0.0}).word == "no"


@pytest.mark.parametrize("values, dec", [([3, 2, 1], True), ([3, 3, 1], False), ([1], False)])
def test_strict_monotone_helpers(values, dec):
    assert V.decreasing(values) is dec
    assert V.increasing(values[::-1]) is dec
