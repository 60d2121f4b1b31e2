"""The J2 consistency solve (macro.material.strength): the Halley derivatives are the derivatives
of the residual (finite differences), the hardening series equals pow to round-off, the
solved increment satisfies the consistency condition of Eqs. 18-19 written out
independently, the warm start and the cubic exit change nothing beyond round-off, and the
stored flow stress stays the Eq. 19 value along a long plastic path."""

import math

import numpy as np
import pytest

from macro.material.strength import (
    J2_EPS_P,
    J2_EPS_P_RATE,
    J2_G,
    J2_RATE_PREV,
    hardening_factor,
    j2_consistency_derivatives,
    j2_consistency_residual,
    j2_initial_state,
    j2_params,
    j2_update,
    j2_update_reference,
)

SIGMA0, EPS0, EPSDOT0, N, M = 90e6, 0.01, 1.0, 10.0, 200.0
J2P = j2_params(SIGMA0, EPS0, EPSDOT0, N, M)
MU = 20e9
DT = 5e-9


@pytest.mark.parametrize("u", [0.5, 3.0, 8.0, 12.0])
@pytest.mark.parametrize("eps_pn", [0.0, 0.05])
def test_derivatives_match_finite_differences(u, eps_pn):
    rs = EPSDOT0 * DT
    g_n = SIGMA0 * (eps_pn / EPS0 + 1.0) ** (1.0 / N)
    base = eps_pn + EPS0
    args = (g_n, base, 1.0 / N, 1.0 / M, 400e6, MU, rs)

    def f(x):
        return j2_consistency_residual(x, *args)[0]

    def fprime(x):
        _, dep, E, _, gr = j2_consistency_residual(x, *args)
        return j2_consistency_derivatives(E, dep, base, gr, 1.0 / N, 1.0 / M, MU, rs)[0]

    _, dep, E, _, gr = j2_consistency_residual(u, *args)
    df, d2f = j2_consistency_derivatives(E, dep, base, gr, 1.0 / N, 1.0 / M, MU, rs)
    k = 1e-5
    assert df == pytest.approx((f(u + k) - f(u - k)) / (2 * k), rel=1e-7)
    assert d2f == pytest.approx((fprime(u + k) - fprime(u - k)) / (2 * k), rel=1e-6)


def test_residual_is_the_consistency_condition_written_out():
    u, eps_pn, rs = 4.0, 0.02, EPSDOT0 * DT
    g_n = SIGMA0 * (eps_pn / EPS0 + 1.0) ** (1.0 / N)
    f, dep, _, _, _ = j2_consistency_residual(u, g_n, eps_pn + EPS0, 1.0 / N, 1.0 / M, 300e6,
                                              MU, rs)
    assert dep == pytest.approx(rs * (math.exp(u) - 1.0), rel=1e-14)
    g = SIGMA0 * ((eps_pn + dep) / EPS0 + 1.0) ** (1.0 / N)
    expected = 300e6 - 3.0 * MU * dep - g * (dep / rs + 1.0) ** (1.0 / M)
    assert f == pytest.approx(expected, rel=1e-12, abs=1e-6)


def test_solved_increment_satisfies_consistency():
    """Uniaxial compression: every plastic step ends on the rate-dependent yield surface
    sigma = g(eps_p) (rate / epsdot0 + 1)^(1/m) to the solve's tolerance."""
    st = j2_initial_state(J2P)
    plastic = 0
    for k in range(1, 80):
        F11 = 1.0 - 1.2e-4 * k
        eps_pn = st[J2_EPS_P]
        d = j2_update(J2P, st, F11, 0.0, 0.0, 1.0, 1.0, DT, MU)
        assert all(math.isfinite(x) for x in d)
        dep = st[J2_EPS_P] - eps_pn
        if dep <= 0.0:
            continue
        plastic += 1
        J = F11
        sig = math.sqrt(1.5 * sum((J * x) ** 2 for x in d))  # Kirchhoff equivalent stress
        g = SIGMA0 * (st[J2_EPS_P] / EPS0 + 1.0) ** (1.0 / N)
        flow = g * (st[J2_EPS_P_RATE] / EPSDOT0 + 1.0) ** (1.0 / M)
        assert sig == pytest.approx(flow, rel=1e-11)
    assert plastic > 40


@pytest.mark.parametrize("a", [0.1, 0.5, 1.0])
def test_hardening_series_equals_pow_to_round_off(a):
    for z in np.concatenate([-np.logspace(-12, -2, 40), np.logspace(-12, -2, 40), [0.05, 3.0]]):
        assert hardening_factor(z, a) == pytest.approx((1.0 + z) ** a, rel=4e-16, abs=0.0)


def test_warm_start_and_cubic_exit_agree_with_the_brentq_twin():
    """A long plastic history with rate changes (so the extrapolated warm start is off by
    much more than round-off at the kinks): the kernel equals the brentq/expm twin."""
    st = j2_initial_state(J2P)
    ref = st.copy()
    F11 = 1.0
    for k in range(1, 400):
        F11 -= 1e-4 * (1.0 + 0.5 * math.sin(k / 7.0))
        d = j2_update(J2P, st, F11, 0.0, 0.0, 1.0, 1.0, DT, MU)
        dr = j2_update_reference(J2P, ref, F11, 0.0, 0.0, 1.0, 1.0, DT, MU)
        assert d[0] == pytest.approx(dr[0], rel=1e-10)
    assert st[J2_EPS_P] == pytest.approx(ref[J2_EPS_P], rel=1e-11)
    assert st[J2_RATE_PREV] > 0.0


def test_stored_flow_stress_stays_the_eq19_value_along_a_long_path():
    """g is carried as g_n (1 + z)^(1/n) step by step (no pow): after 20 000 plastic steps it
    still equals sigma0 (eps_p/eps0 + 1)^(1/n) of the stored eps_p to ~1e-13."""
    st = j2_initial_state(J2P)
    F11 = 1.0
    for _ in range(20000):
        F11 -= 2e-5
        j2_update(J2P, st, F11, 0.0, 0.0, 1.0, 1.0, DT, MU)
    g = SIGMA0 * (st[J2_EPS_P] / EPS0 + 1.0) ** (1.0 / N)
    assert st[J2_EPS_P] > 0.1
    assert st[J2_G] == pytest.approx(g, rel=1e-12)
