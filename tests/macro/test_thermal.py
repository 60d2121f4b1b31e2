"""The paper's heating formulas (Eqs. 13, 20, 53-59) against independent routes: the entropy
balance T dS = de_H + p dv for Eq. 13, the closed-form work of a hardening law for Eq. 53.
(What the solver books is tested in test_porosity_energy.py and
test_solver_energy_balance.py.)"""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from macro.material.eos.born_meyer import dugdale_macdonald_gamma
from macro.material.eos.porous_hugoniot import porous_hugoniot_pressure
from macro.material.thermal import (
    T0_ROOM_K,
    average_temperature_rise,
    equivalent_stress_from_flow_stress,
    mixture_heat_capacity,
    nial_heat_capacity,
    plastic_heating_increment,
    shock_heating_dTdv,
    shock_heating_increment,
)

V_S0 = 1.0 / 3412.0  # Table 1 solid density [m3/kg]
Q, QEXP = 47.27e9, 8.09
ALPHA0 = 1.0 / 0.7
V0 = ALPHA0 * V_S0
C_V = 761.1


def _increment_sum(v_end, n):
    v = np.linspace(V_S0, v_end, n + 1)
    T = T0_ROOM_K
    for k in range(n):
        T += shock_heating_increment(v[k + 1], v[k], T, V0, V_S0, Q, QEXP, C_V)
    return T


def _entropy_route(v_end):
    """T on the Hugoniot from T dS = de_H + p dv, with T(v, S) = T0 theta(v) exp(s/C_v).

    theta(v) = exp(-int gamma/v dv) (isentropes), e_H = p (v0 - v)/2 (Rankine-Hugoniot);
    de_H/dv by central differences of e_H: no use of dp/dv or of Eq. 13.
    """

    def e_H(v):
        return 0.5 * porous_hugoniot_pressure(v, V0, V_S0, Q, QEXP) * (V0 - v)

    def log_theta(v):
        return -quad(lambda x: dugdale_macdonald_gamma(x, V_S0, QEXP) / x, V_S0, v,
                     epsabs=0.0, epsrel=1e-12)[0]

    def rhs(v, s):
        h = 1e-7 * V_S0
        de = (e_H(v + h) - e_H(v - h)) / (2.0 * h)
        p = porous_hugoniot_pressure(v, V0, V_S0, Q, QEXP)
        T = T0_ROOM_K * math.exp(log_theta(v) + s[0] / C_V)
        return [(de + p) / T]

    sol = solve_ivp(rhs, (V_S0, v_end), [0.0], rtol=1e-10, atol=1e-12, method="DOP853")
    return T0_ROOM_K * math.exp(log_theta(v_end) + sol.y[0, -1] / C_V)


def _v_at_pressure(p_target):
    from scipy.optimize import brentq

    return brentq(lambda v: porous_hugoniot_pressure(v, V0, V_S0, Q, QEXP) - p_target,
                  0.8 * V_S0, V_S0, xtol=1e-18)


def test_shock_heating_matches_entropy_balance_and_converges_first_order():
    v_end = _v_at_pressure(2e9)
    T_ref = _entropy_route(v_end)
    assert T_ref - T0_ROOM_K > 50.0  # porous Hugoniots heat strongly
    errs = [abs(_increment_sum(v_end, n) - T_ref) for n in (400, 800, 1600)]
    assert errs[-1] < 0.01 * (T_ref - T0_ROOM_K)
    order = np.log2(errs[0] / errs[1]), np.log2(errs[1] / errs[2])
    assert 0.8 < order[0] < 1.2 and 0.8 < order[1] < 1.2


def test_half_factor_on_both_terms():
    # With T = 0 the rate is pure Hugoniot-energy heating: [(v0 - v) p' + p] / (2 c_v);
    # check against a finite difference of e_H + int p dv built from p alone.
    v = 0.97 * V_S0
    h = 1e-8 * V_S0

    def e_H(x):
        return 0.5 * porous_hugoniot_pressure(x, V0, V_S0, Q, QEXP) * (V0 - x)

    dS_T = (e_H(v + h) - e_H(v - h)) / (2 * h) + porous_hugoniot_pressure(v, V0, V_S0, Q, QEXP)
    assert shock_heating_dTdv(v, 0.0, V0, V_S0, Q, QEXP, C_V) == pytest.approx(
        dS_T / C_V, rel=1e-6)


def test_no_shock_heating_without_new_compression_and_nan_is_not_hidden():
    v_min = 0.95 * V_S0
    assert shock_heating_increment(0.96 * V_S0, v_min, 400.0, V0, V_S0, Q, QEXP, C_V) == 0.0
    assert shock_heating_increment(0.94 * V_S0, v_min, 400.0, V0, V_S0, Q, QEXP, C_V) > 0.0
    assert math.isnan(shock_heating_increment(math.nan, v_min, 400.0, V0, V_S0, Q, QEXP, C_V))


def _plastic_sum(n, t_end, rate, sigma0, eps0, n_hard, rho, c_p):
    dt = t_end / n
    T = 0.0
    for k in range(n):
        g_n = sigma0 * (rate * k * dt / eps0 + 1.0) ** (1.0 / n_hard)
        g_np1 = sigma0 * (rate * (k + 1) * dt / eps0 + 1.0) ** (1.0 / n_hard)
        T += plastic_heating_increment(g_n, g_np1, rate, dt, rho, c_p)
    return T


def test_plastic_heating_constant_rate_closed_form_second_order():
    # g = sigma0 (eps/eps0 + 1)^(1/n), eps = rate t: int g deps = sigma0 eps0 n/(n+1) [(..)^((n+1)/n) - 1]
    sigma0, eps0, n_hard, rate, t_end = 90e6, 2e-2, 10.0, 1e4, 20e-6
    rho, c_p = 0.7 * 3412.0, 761.1
    eps = rate * t_end
    W = sigma0 * eps0 * n_hard / (n_hard + 1) * ((eps / eps0 + 1) ** ((n_hard + 1) / n_hard) - 1)
    exact = W / (rho * c_p)
    errs = [abs(_plastic_sum(n, t_end, rate, sigma0, eps0, n_hard, rho, c_p) - exact)
            for n in (20, 40, 80)]
    assert errs[-1] < 5e-4 * exact
    assert 1.8 < np.log2(errs[0] / errs[1]) < 2.2 and 1.8 < np.log2(errs[1] / errs[2]) < 2.2


def test_equivalent_stress_exceeds_flow_stress_by_rate_factor():
    assert equivalent_stress_from_flow_stress(90e6, 1e4, 1.0, 200.0) == pytest.approx(
        90e6 * (1e4 + 1.0) ** 0.005)


def test_heat_capacity_rule_of_mixtures():
    assert nial_heat_capacity() == pytest.approx(0.3 * 444.0 + 0.7 * 897.0)
    assert nial_heat_capacity() == pytest.approx(761.1)
    with pytest.raises(ValueError, match="sum"):
        mixture_heat_capacity([0.5, 0.6], [444.0, 897.0])
    with pytest.raises(ValueError, match="heat_capacities"):
        mixture_heat_capacity([0.5, 0.5], [444.0, -1.0])


def test_average_temperature_rise():
    assert average_temperature_rise(np.array([1.0, 2.0, 6.0])) == pytest.approx(3.0)
