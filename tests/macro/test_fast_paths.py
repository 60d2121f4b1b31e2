"""The scalar fast paths of the solver's hot kernels (docs/performance_impact.md) give the
same numbers as the array kernels they replace, and the J2 warm start converges to the
same plastic increment as the cold start."""

import math

import numpy as np
import pytest

from macro.material.crush.carroll_holt import (
    ch_simple_alpha,
    ch_simple_alpha_scalar,
    ch_simple_critical_pressure,
    ch_simple_dpdalpha,
    ch_simple_dpdalpha_scalar,
)
from macro.material.mie_gruneisen import (
    MG_E,
    MG_J,
    MG_P,
    mie_gruneisen_initial_state,
    mie_gruneisen_params,
    mie_gruneisen_step,
    mie_gruneisen_update,
)
from macro.material.strength import (
    J2_EPS_P,
    J2_EPS_P_RATE,
    J2_RATE_PREV,
    j2_initial_state,
    j2_params,
    j2_step_log,
    j2_update,
    j2_update_reference,
)

J2P = j2_params(90e6, 0.01, 1.0, 10.0, 200.0)
MU = 20e9
DT = 5e-9


def _j2_path(n=60, warm=True):
    """Uniaxial compression F11 = 1 - k 1e-4 (plastic after a few steps); the states."""
    st = j2_initial_state(J2P)
    out = []
    for k in range(1, n + 1):
        if not warm:
            st[J2_EPS_P_RATE] = 0.0
            st[J2_RATE_PREV] = 0.0
        d = j2_update(J2P, st, 1.0 - 1e-4 * k, 0.0, 0.0, 1.0, 1.0, DT, MU)
        out.append((d, st.copy()))
    return out


def test_j2_step_log_equals_j2_update_bit_for_bit():
    st = j2_initial_state(J2P)
    for k in range(1, 40):
        F11 = 1.0 - 1.5e-4 * k
        before = st.copy()
        d = j2_update(J2P, st, F11, 0.0, 0.0, 1.0, 1.0, DT, MU)
        guess = 2.0 * before[4] - before[11] if before[11] > 0.0 else before[4]
        r = j2_step_log(tuple(J2P), tuple(before[:3]), before[3], guess, before[6],
                        (F11, 1.0, 1.0), DT, MU)
        assert r[0]
        assert (r[1], r[2], r[3], 0.0) == d
        assert np.array_equal(np.array(r[4:]), st[:9]) and st[12] == 0.0


def test_j2_step_log_flags_bad_input():
    r = j2_step_log(tuple(J2P), (0.0, 0.0, 0.0), 0.0, 0.0, 90e6, (-1.0, 1.0, 1.0), DT, MU)
    assert not r[0] and all(math.isnan(v) for v in r[1:])


def test_j2_warm_start_converges_to_the_cold_start_increment():
    warm = _j2_path(warm=True)
    cold = _j2_path(warm=False)
    assert warm[-1][1][J2_EPS_P] > 1e-4  # the path is plastic
    for (dw, sw), (dc, sc) in zip(warm, cold, strict=True):
        assert dw[0] == pytest.approx(dc[0], rel=1e-11, abs=1e-3)
        assert sw[J2_EPS_P] == pytest.approx(sc[J2_EPS_P], rel=1e-11, abs=1e-18)


def test_j2_warm_start_agrees_with_the_brentq_reference():
    st = j2_initial_state(J2P)
    ref = st.copy()
    for k in range(1, 40):
        F11 = 1.0 - 1.5e-4 * k
        d = j2_update(J2P, st, F11, 0.0, 0.0, 1.0, 1.0, DT, MU)
        dr = j2_update_reference(J2P, ref, F11, 0.0, 0.0, 1.0, 1.0, DT, MU)
        assert d[0] == pytest.approx(dr[0], rel=1e-9)
    assert st[J2_EPS_P] == pytest.approx(ref[J2_EPS_P], rel=1e-9)


def test_mie_gruneisen_step_equals_update_and_keeps_state_on_failure():
    params = mie_gruneisen_params(7900.0, 4570.0, 1.49, 1.93, 77e9)
    st = mie_gruneisen_initial_state()
    for J in (0.99, 0.97, 0.98, 1.001, 0.95):
        before = st.copy()
        res = mie_gruneisen_update(params, st, J, 0.0, 0.0, 1.0, 1.0)
        r = mie_gruneisen_step(*params, before[MG_E], before[MG_J], before[MG_P], J, 1.0, 1.0)
        assert (r[0], r[1], r[2], 0.0, r[3]) == res
        assert (r[4], r[5], r[6]) == (st[MG_E], st[MG_J], st[MG_P])
    before = st.copy()
    res = mie_gruneisen_update(params, st, 1.0 - 1.0 / 1.49, 0.0, 0.0, 1.0, 1.0)  # the Hugoniot pole
    assert all(math.isnan(v) for v in res)
    assert np.array_equal(st, before)


def test_carroll_holt_scalar_kernels_equal_the_array_ones():
    law = np.array([30e9, 100e6, 1.0 / 0.7])
    Y, a0 = law[1], law[2]
    pc = ch_simple_critical_pressure(Y, a0)
    for p in np.linspace(0.0, 2e9, 57):
        assert ch_simple_alpha_scalar(Y, a0, pc, p) == ch_simple_alpha(law, p)
    for a in np.linspace(1.0, a0, 33):
        assert ch_simple_dpdalpha_scalar(Y, a) == ch_simple_dpdalpha(law, a)
