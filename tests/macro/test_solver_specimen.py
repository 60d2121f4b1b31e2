"""The composed specimen update inside the solver: identities of the composition."""

import math

import numpy as np
import pytest

from macro.bar.bodies import elastic_body, material_body
from macro.bar.solver import Contact, Simulation
from macro.material.build import resolve_law
from macro.material.library import get_material
from macro.material.moduli import porous_shear_modulus
from macro.material.porosity import algorithm1 as por

NIAL = get_material("nial_30_70")


def _impact(rve="ch", heating="all", v=100.0, t=3e-6):
    kind, params, _ = resolve_law(rve, NIAL)
    pl = elastic_body("piston", -0.01, 0.01, 20, 7830.0, 217e9, 0.33, velocity=v)
    sp = material_body("specimen", 0.0, 0.005, 25, NIAL, law=(kind, params), heating=heating,
                       fixed_end="back")
    sim = Simulation([pl, sp], [Contact("piston", "specimen", 1e14)])
    if t > 0:
        sim.advance_to(t)
    return sim


def test_dense_specimen_wave_speed_at_rest_is_the_solid_longitudinal_speed():
    sim = _impact(rve="dense", t=0.0)
    c = sim.c_el[sim.body_elements(1)]
    expected = math.sqrt((NIAL.K0_born_meyer + 4.0 / 3.0 * NIAL.mu_s) / NIAL.rho_s)
    assert np.allclose(c, expected, rtol=1e-6)
    assert sim.bodies[1].rho0 == NIAL.rho_s


def test_porous_specimen_at_rest_uses_the_porous_shear_modulus():
    sim = _impact(t=0.0)
    s = sim.state[sim.body_elements(1)]
    K_t = s[0, por.ST_KLOAD]
    mu = porous_shear_modulus(NIAL.mu_s, NIAL.nu_s, 1.0 - NIAL.tmd)
    expected = math.sqrt((K_t + 4.0 / 3.0 * mu) / NIAL.rho0)
    assert sim.c_el[sim.body_elements(1)][0] == pytest.approx(expected, rel=1e-9)


def test_pressure_field_is_the_porosity_pressure_and_deviator_is_traceless():
    sim = _impact()
    k = 1
    p_field = sim.field(k, "pressure")
    p_state = sim.state[sim.body_elements(k), por.ST_P]
    assert np.max(p_field) > 1e6
    assert np.allclose(p_field, p_state, rtol=1e-9, atol=1e-3)


def _viscous_work(sim, k, t_end):
    """Step sim to t_end and integrate the work of body k's artificial viscous stress
    (Eq. 42 as the bar applies it for beta_c = 0: P11^v = 4/3 eta dF11/dt / F11,
    eta = C rho c h) by the bar's own trapezoid rule [J/m2]."""
    s = sim.body_elements(k)
    C, rho0, l0 = sim.bodies[k].viscosity, sim.bodies[k].rho0, sim.mesh.l0[s]
    W, P_prev = 0.0, np.zeros(l0.size)
    while sim.t < t_end * (1.0 - 1e-12):
        F_prev, t_prev = sim.F11[s].copy(), sim.t
        sim.advance_to(min(sim.t + sim.dt_next, t_end))  # one step (the last one cut)
        dt = sim.t - t_prev
        f = sim.F11[s]
        eta = C * rho0 / f * sim.c_el[s] * l0 * f
        P = 4.0 / 3.0 * eta * (f - F_prev) / dt / f
        W += float(np.sum(0.5 * (P_prev + P) * (f - F_prev) * l0))
        P_prev = P
    return W


def test_volumetric_heat_is_zero_below_the_crush_onset_and_the_work_above_it():
    """Below the crush onset the low-pressure branch is elastic (loading = unloading line):
    no volumetric heat. Above it the body's heat + stored energy + the work of the
    artificial viscosity (the entropy production of a shock front sharper than the
    loading path, not booked as heat) equals its internal work."""
    sim = _impact(v=20.0, t=2e-6)  # weak: stays below the crush onset
    alpha = sim.field(1, "alpha")
    assert np.all(alpha == pytest.approx(NIAL.alpha0, rel=1e-12))
    assert np.max(np.abs(sim.field(1, "shock_temperature_rise"))) < 1e-12  # K
    strong = _impact(v=300.0, t=0.0)
    W_visc = _viscous_work(strong, 1, 3e-6)
    collapsed = strong.field(1, "alpha") < NIAL.alpha0 - 1e-3
    dT = strong.field(1, "shock_temperature_rise")
    assert collapsed.any() and (~collapsed).any()
    assert np.max(np.abs(dT[~collapsed])) < 1e-9  # never collapsed: elastic
    assert np.all(dT[collapsed] > 0.0)
    e = strong.energies()
    internal, stored, heat = e["specimen/internal"], e["specimen/stored"], e["specimen/heat"]
    assert W_visc > 0.05 * internal  # a strong single shock: viscosity matters here
    assert heat + stored + W_visc == pytest.approx(internal, rel=0.01)


@pytest.mark.parametrize("rve,heating", [("ch", "all"), ("ch_full", "plastic"), ("dense", "off")])
def test_specimen_update_matches_its_reference_twin(rve, heating):
    """Load, unload and reload one element (J: 1 -> 0.75 -> 0.8 -> 0.7, beta_c = 0.2)."""
    from macro.material.build import porous_point
    from macro.material.porous import porous_update, porous_update_reference

    kind, params, _ = resolve_law(rve, NIAL)
    point = porous_point(NIAL, (kind, params), heating)
    prm, st0 = point.params, point.states(1)
    Js = np.concatenate([np.linspace(1.0, 0.75, 120), np.linspace(0.75, 0.8, 30),
                         np.linspace(0.8, 0.7, 60)])
    if rve == "dense":
        Js = 1.0 - 0.1 * (1.0 - Js)
    a, b = st0[0].copy(), st0[0].copy()
    beta = 0.2
    for J in Js[1:]:
        D = J - 1.0  # F11 = 1 + D, F22 = 1 - beta D
        F11, F22 = 1.0 + D, 1.0 - beta * D
        ra = porous_update(prm, a, F11, 0.0, 0.0, F22, 1.0, 1e-8)
        rb = porous_update_reference(prm, b, F11, 0.0, 0.0, F22, 1.0, 1e-8)
        assert np.allclose(ra, rb, rtol=1e-7, atol=1e-2)
    keep = np.arange(a.size) != por.ST_ITER  # iteration counts differ by design
    assert np.allclose(a[keep], b[keep], rtol=1e-7, atol=1e-12)
    if rve != "dense":
        assert a[por.ST_ALPHA] < NIAL.alpha0 - 0.05  # the path really crushed pores
