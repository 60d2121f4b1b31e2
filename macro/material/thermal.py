"""Heating formulas of the paper (Eqs. 13, 20, 53-59, 63) and the heat capacity.

What the solver books (``macro.material.porous``, derivation in docs/model/thermal.md):
all irreversible work becomes heat -- the J2 step's own plastic dissipation and the work of
Algorithm 1's loading path that its unloading path cannot return
(``macro.material.porosity.energy``). The paper's Hugoniot heating (Eq. 13, booked by
Eq. 54 on a new minimum of v_s) is kept here for comparison: it is the heating of ONE
shock from the porous state at rest to the state v_s (the Rankine-Hugoniot energy
1/2 p_H (v0 - v_s)), not of the model's path, and in the paper's runs it books up to four
times the work the specimen receives (docs/model/thermal.md).

Shock heating along the porous Hugoniot (Eq. 13). Along p_H(v_s) of Eq. 12 the
Rankine-Hugoniot energy jump from the porous initial state (v0 = alpha0 v_s0, e0) to the
compacted state (v = v_s) is

    e_H - e0 = 1/2 p_H (v0 - v_s).                                        (Eq. 1, p0 = 0)

With T dS = de + p dv, (dT/dv)_S = -T gamma / v and (dT/dS)_v = T / C_v,

    dT/dv_s = -T gamma / v_s + 1/(2 C_v) [ (v0 - v_s) dp_H/dv_s + p_H ],     (Eq. 13)

the factor 1/2 multiplying *both* terms of the bracket (Eq. 13 as printed; Eq. 55 prints
p/2 alone, a typo) and v0 the *porous* initial specific volume (Eq. 13 prints v_s0, which
would be the dense solid's Hugoniot and misses the porous heating). The incremental form
is Eq. 54: only new compression (v_s < v_s,min) heats.

Plastic heating (Eq. 20): all plastic work becomes heat (Taylor-Quinney coefficient 1).
The plastic power per unit current volume of J2 flow is s : D^p = sigma eps_p_dot (sigma
the equivalent stress of Eq. 18); dividing by the current density rho gives the specific
power, so dT^p/dt = sigma eps_p_dot / (rho c_p), the trapezoid of Eq. 53. Eq. 20 as
printed, (1/c_p) int g eps_p_dot dt, has units K kg/m^3: the density is missing; and g
(the flow stress) is smaller than sigma by the rate factor (eps_p_dot/eps_p_dot0 + 1)^(1/m).

Units: v in m^3/kg, p in Pa, T in K, c in J/(kg K), rho in kg/m^3, rates in 1/s.
"""

import math

import numpy as np

from macro.jit import kernel
from macro.material.eos.born_meyer import dugdale_macdonald_gamma
from macro.material.eos.porous_hugoniot import porous_hugoniot_dpdv, porous_hugoniot_pressure

T0_ROOM_K = 293.0
"""Default initial temperature [K] (room temperature; the paper gives none)."""

C_P_NI = 444.0
"""Heat capacity of Ni [J/(kg K)], paper Table 1."""
C_P_AL = 897.0
"""Heat capacity of Al [J/(kg K)], paper Table 1."""


def mixture_heat_capacity(mass_fractions, heat_capacities):
    """Mass rule of mixtures c = sum_i m_i c_i [J/(kg K)] (paper Sec. 4.3).

    Used for both c_p (Eq. 20) and C_v (Eq. 13): for solids c_p - c_v = T alpha_V^2 K v
    is a few percent at room temperature, below the crudeness of the mixture rule.
    """
    m = np.asarray(mass_fractions, dtype=np.float64)
    c = np.asarray(heat_capacities, dtype=np.float64)
    if m.shape != c.shape or m.ndim != 1 or m.size == 0:
        raise ValueError(
            f"mass_fractions shape {m.shape} and heat_capacities shape {c.shape} "
            "are out of range; allowed equal 1-D non-empty shapes"
        )
    for i in range(m.size):
        if not (math.isfinite(m[i]) and 0.0 <= m[i] <= 1.0):
            raise ValueError(f"mass_fractions[{i}] = {m[i]} is out of range; allowed [0, 1]")
        if not (math.isfinite(c[i]) and c[i] > 0.0):
            raise ValueError(
                f"heat_capacities[{i}] = {c[i]} J/(kg K) is out of range; allowed > 0"
            )
    if abs(m.sum() - 1.0) > 1e-9:
        raise ValueError(f"sum(mass_fractions) = {m.sum()} is out of range; allowed 1")
    return float(np.dot(m, c))


def nial_heat_capacity(mass_fraction_ni=0.3):
    """c_p of the Ni/Al mixture by mass [J/(kg K)]: 0.3*444 + 0.7*897 = 761.1 (Table 1)."""
    return mixture_heat_capacity([mass_fraction_ni, 1.0 - mass_fraction_ni], [C_P_NI, C_P_AL])


# ---------------------------------------------------------------- plastic heating


@kernel
def plastic_heating_increment(g_n, g_np1, eps_p_rate_np1, dt, rho, c_p):
    """Temperature increment [K] of plastic dissipation over one step, paper Eq. 53
    (with the density; the solver books the J2 step's own sigma dep instead).

    dT = (g_n + g_np1)/2 * eps_p_rate_np1 * dt / (rho c_p)

    g_n, g_np1: the stress doing plastic work at t_n and t_n+1 [Pa] -- pass the
    equivalent stress sigma (Eq. 18) for "all plastic work becomes heat", or the
    flow stress g for the paper's literal Eq. 53; eps_p_rate_np1 [1/s]; dt [s];
    rho: the current density [kg/m^3] of the body whose Cauchy stress this is (use the
    reference density with Kirchhoff stress); c_p [J/(kg K)].
    """
    return 0.5 * (g_n + g_np1) * eps_p_rate_np1 * dt / (rho * c_p)


@kernel
def equivalent_stress_from_flow_stress(g, eps_p_rate, eps_p_rate0, m):
    """sigma = g (eps_p_rate/eps_p_rate0 + 1)^(1/m) [Pa], paper Eq. 18 (m the rate exponent)."""
    return g * (eps_p_rate / eps_p_rate0 + 1.0) ** (1.0 / m)


# ---------------------------------------------------------------- shock heating


@kernel
def shock_heating_dTdv(v_s, T, v0, v_s0K, Q, q, c_v):
    """dT/dv_s along the porous Hugoniot [K kg/m^3], paper Eq. 13 (1/2 on both terms).

    dT/dv_s = -T gamma(v_s)/v_s + [(v0 - v_s) dp_H/dv_s + p_H] / (2 c_v)

    v_s solid specific volume, T current temperature [K], v0 the porous initial
    specific volume, v_s0K the cold-curve reference volume, Q [Pa], q the Born-Meyer
    parameters, c_v [J/(kg K)]. p_H and dp_H/dv_s are Eq. 12 and its derivative (Eq. 56)
    from macro.material.eos.porous_hugoniot; gamma is Dugdale-MacDonald (Eq. 7).
    """
    gamma = dugdale_macdonald_gamma(v_s, v_s0K, q)
    p = porous_hugoniot_pressure(v_s, v0, v_s0K, Q, q)
    dpdv = porous_hugoniot_dpdv(v_s, v0, v_s0K, Q, q)
    return -T * gamma / v_s + ((v0 - v_s) * dpdv + p) / (2.0 * c_v)


@kernel
def shock_heating_increment(v_s_np1, v_s_min, T_n, v0, v_s0K, Q, q, c_v):
    """Shock temperature increment [K] of one step, paper Eqs. 54-55 (Eq. 13 corrected);
    the paper's booking, not the solver's (module docstring).

    delta T = dT/dv_s|_{n+1} (v_s,n+1 - v_s,min)   if v_s,n+1 < v_s,min, else 0,

    dT/dv_s evaluated at v_s,n+1 with the temperature T_n of step n (the paper's
    explicit choice; first order in the step of v_s). T_n is the element's current
    absolute temperature T0 + Delta T^S + Delta T^P [K]. The caller then sets
    v_s,min = min(v_s,min, v_s,n+1) (Algorithm 1 keeps it in the porosity state row).
    Returns NaN if an input is NaN (the comparison is false), never hides it as 0.
    """
    if v_s_np1 >= v_s_min:
        return 0.0
    return shock_heating_dTdv(v_s_np1, T_n, v0, v_s0K, Q, q, c_v) * (v_s_np1 - v_s_min)


@kernel
def average_temperature_rise(dT_elements):
    """<Delta T> = sum_i Delta T_i / N, paper Eq. 63 (here over elements) [K]."""
    s = 0.0
    for i in range(dT_elements.shape[0]):
        s += dT_elements[i]
    return s / dT_elements.shape[0]
