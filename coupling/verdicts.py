"""The report's verdicts: each claim of the paper checked against a threshold written
beside it (``rve paper``'s report.md, ``coupling.report``).

Every function takes the few numbers its claim needs and returns a :data:`Verdict`
(word, text): word is "yes", "no" or "partly" and the text names the threshold and the
numbers it was applied to, so that a reader sees why. The thresholds are module
constants; ``tests/coupling/test_verdicts.py`` turns each verdict to "no" by perturbing
its numbers.
"""

from __future__ import annotations

from collections import namedtuple

Verdict = namedtuple("Verdict", ["word", "text"])

ANOMALY_FACTOR = 1.5
"""Figs. 5-6: without the fix U_s at the first point exceeds its minimum by this factor."""
BOUNDED_FACTOR = 1.01
"""Figs. 5-6: with the fix U_s at the first point is within this factor of its minimum."""
ALPHA_FLAT_TOL = 1e-12
"""Fig. 17: |alpha - alpha0| below p_crit (the Carroll-Holt plateau)."""
ALPHA_DROP_MIN = 0.1
"""Fig. 17: alpha0 - alpha at 4 p_crit (alpha decreases towards 1)."""
ENERGY_TOL = 0.005
"""Fig. 19: max |E_total/E0 - 1| (the paper: "preserved", a slight increase)."""
MOMENTUM_DECAY = 0.5
"""Fig. 19: P_end/P0 below this ("degrades as the system comes to rest")."""
SPEED_TOL = 0.2
"""Fig. 24: relative band around the paper's simulated wave speeds."""
PAPER_SPEEDS_KM_S = (3.46, 1.06)
"""Fig. 24: the paper's simulated precursor and compaction-wave speeds at 139 m/s."""
FULL_COMPACTION_US = 90.0
"""Fig. 25: the paper's "completely collapsed at the end of 90 us" (after contact)."""
DENSE_POROSITY = 1e-3
"""Figs. 25, 39, 40: porosity below this counts as fully compacted."""
CHANGE_MIN = 1e-3
"""Fig. 39: |Delta final bulk porosity| above this counts as a change of the final state."""


def _v(ok: bool) -> str:
    return "yes" if ok else "no"


def _combine(*flags: bool) -> str:
    return "yes" if all(flags) else ("no" if not any(flags) else "partly")


def decreasing(values) -> bool:
    """Strictly decreasing (and at least two values)."""
    return len(values) > 1 and all(b < a for a, b in zip(values, values[1:], strict=False))


def increasing(values) -> bool:
    """Strictly increasing (and at least two values)."""
    return len(values) > 1 and all(b > a for a, b in zip(values, values[1:], strict=False))


def fig_5_6(active, us_first_nofix, us_min_nofix, us_first_fix, us_min_fix) -> Verdict:
    """The anomaly without the fix and the bounded U_s with it [m/s]."""
    anomaly = us_first_nofix > ANOMALY_FACTOR * us_min_nofix
    bounded = bool(active) and us_first_fix <= BOUNDED_FACTOR * us_min_fix
    return Verdict(_combine(anomaly, bounded),
                   f"anomaly (U_s first > {ANOMALY_FACTOR:g} x min): {us_first_nofix:.0f} vs "
                   f"{us_min_nofix:.0f} m/s, {_v(anomaly)}; bounded with the fix (first <= "
                   f"{BOUNDED_FACTOR:g} x min): {us_first_fix:.0f} vs {us_min_fix:.0f} m/s, "
                   f"{_v(bounded)}")


def fig_17(p, alpha, p_crit, alpha0) -> Verdict:
    """alpha = alpha0 up to p_crit, then non-increasing and falling by ALPHA_DROP_MIN by
    the end of the sampled range (p [Pa] increasing, alpha the crush curve there)."""
    below = [abs(a - alpha0) for x, a in zip(p, alpha, strict=True) if x < p_crit]
    dev = max(below) if below else float("inf")
    flat = dev <= ALPHA_FLAT_TOL
    mono = all(b <= a for a, b in zip(alpha, alpha[1:], strict=False))
    drop = alpha0 - alpha[-1]
    falls = mono and drop >= ALPHA_DROP_MIN
    return Verdict(_combine(flat, falls),
                   f"max |alpha - alpha0| below p_crit = {dev:.1e} (<= {ALPHA_FLAT_TOL:g}: "
                   f"{_v(flat)}); non-increasing: {_v(mono)}, alpha0 - alpha = {drop:.3f} at "
                   f"{p[-1] / p_crit:.1f} p_crit (>= {ALPHA_DROP_MIN:g}: {_v(falls)})")


def fig_19(total_max_dev, momentum_end) -> Verdict:
    """Energy preserved within ENERGY_TOL; momentum below MOMENTUM_DECAY at the end."""
    e_ok = total_max_dev <= ENERGY_TOL
    m_ok = momentum_end < MOMENTUM_DECAY
    return Verdict(_combine(e_ok, m_ok),
                   f"max |E/E0 - 1| = {total_max_dev:.2e} (<= {ENERGY_TOL:g}: {_v(e_ok)}); "
                   f"P_end/P0 = {momentum_end:.3f} (< {MOMENTUM_DECAY:g}: {_v(m_ok)})")


def fig_20(max_by_sigma0, velocity) -> Verdict:
    """The max interface displacement strictly decreases with sigma_0 ({sigma_0 [Pa]:
    mm}); the spread is reported (it saturates at 130 m/s)."""
    keys = sorted(max_by_sigma0)
    d = [max_by_sigma0[k] for k in keys]
    if len(d) < 2:
        return Verdict("no", f"one sigma_0 only at {velocity:g} m/s")
    ok = decreasing(d)
    return Verdict(_v(ok), f"strictly decreasing in sigma_0 at {velocity:g} m/s: {_v(ok)} "
                   f"({d[0]:.3f} -> {d[-1]:.3f} mm from {keys[0] / 1e6:g} to "
                   f"{keys[-1] / 1e6:g} MPa, {100 * (d[-1] / d[0] - 1):+.1f} %)")


def fig_24(precursor_km_s, compaction_km_s) -> Verdict:
    """Both wave speeds within SPEED_TOL of the paper's simulated 3.46 / 1.06 km/s."""
    if not (precursor_km_s and compaction_km_s):
        return Verdict("no", "a front was not found")
    ok = [abs(s / ref - 1.0) <= SPEED_TOL
          for s, ref in zip((precursor_km_s, compaction_km_s), PAPER_SPEEDS_KM_S, strict=True)]
    return Verdict(_combine(*ok),
                   f"within {100 * SPEED_TOL:.0f} % of the paper's 3.46 / 1.06 km/s: "
                   f"{precursor_km_s:.2f} km/s ({100 * (precursor_km_s / 3.46 - 1):+.0f} %, "
                   f"{_v(ok[0])}), {compaction_km_s:.2f} km/s "
                   f"({100 * (compaction_km_s / 1.06 - 1):+.0f} %, {_v(ok[1])})")


def fig_25(full_compaction_after_contact_us, velocity) -> Verdict:
    """Every element below DENSE_POROSITY within FULL_COMPACTION_US of the contact."""
    t = full_compaction_after_contact_us
    ok = t is not None and t <= FULL_COMPACTION_US
    when = "never (within the run)" if t is None else f"{t:.1f} us after contact"
    return Verdict(_v(ok), f"fully dense (porosity < {DENSE_POROSITY:g}) at {velocity:g} m/s "
                   f"{when} (<= {FULL_COMPACTION_US:g} us: {_v(ok)})")


def fig_26(final_porosity_by_v) -> Verdict:
    """The final bulk porosity strictly decreases with the velocity ({v: porosity})."""
    vs = sorted(final_porosity_by_v)
    ok = decreasing([final_porosity_by_v[v] for v in vs])
    return Verdict(_v(ok), f"final bulk porosity strictly decreasing in v_p: {_v(ok)}")


def fig_31(velocities, dT, dT_plastic) -> Verdict:
    """Plastic share > 1/2 at the lowest velocity and smaller at the highest."""
    share = [p / t if t > 0 else float("nan") for p, t in zip(dT_plastic, dT, strict=True)]
    lo = share[0] > 0.5
    down = share[-1] < share[0]
    return Verdict(_combine(lo, down),
                   f"plastic share {100 * share[0]:.0f} % at {velocities[0]:g} m/s (> 50 %: "
                   f"{_v(lo)}), {100 * share[-1]:.0f} % at {velocities[-1]:g} m/s (smaller: "
                   f"{_v(down)})")


def fig_39(relaxed_by_v, constrained_by_v) -> Verdict:
    """The relaxed constraint (beta_c > 0) changes the final bulk porosity by more than
    CHANGE_MIN and leaves more of it at the highest common velocity."""
    common = sorted(set(relaxed_by_v) & set(constrained_by_v))
    if not common:
        return Verdict("no", "no common velocity")
    top = common[-1]
    diff = relaxed_by_v[top] - constrained_by_v[top]
    ok = diff > CHANGE_MIN
    return Verdict(_v(ok), f"final bulk porosity at {top:g} m/s {relaxed_by_v[top]:.4f} "
                   f"(relaxed) vs {constrained_by_v[top]:.4f}: more by > {CHANGE_MIN:g}: "
                   f"{_v(ok)}")
