"""Dynamic pore collapse in the 1D solver: the piston boundary, the static limit, and
the steady compaction wave against its independently integrated travelling-wave
equation (macro.material.porosity.dynamic_wave)."""

import dataclasses

import numpy as np
import pytest

from macro.bar.bodies import bar_body, elastic_body
from macro.bar.piston import drive_end
from macro.bar.solver import Simulation
from macro.material.build import porous_point
from macro.material.crush.kinds import KIND_CH_DYNAMIC, KIND_CH_FULL
from macro.material.crush.models import ch_dynamic_params
from macro.material.library import get_material
from macro.material.porosity.algorithm1 import ST_ALPHA
from macro.material.porosity.dynamic_wave import compaction_jump, travelling_wave, wave_width
from macro.material.porosity.models import model_eos_params
from macro.material.porosity.params import porous_eos_params
from macro.material.porous import SP_EOS_N, SP_EOS_OFF

# no strength (1 kPa yield): the wave is the porosity model's alone
MAT = dataclasses.replace(get_material("nial_30_70"), sigma_0=1e3)


def _law(a0, eta, static="ch"):
    return ch_dynamic_params(MAT.mu_s, MAT.Y, MAT.alpha0, a0, eta, MAT.rho_s, static)


def _ep(law):
    return model_eos_params(MAT.rho_s, MAT.alpha0, MAT.Q, MAT.q, KIND_CH_DYNAMIC, law, MAT.nu_s)


def test_piston_end_keeps_its_velocity_and_an_elastic_bar_carries_rho_c_u():
    body = elastic_body("bar", 0.0, 0.1, 200, rho0=7800.0, E=200e9, nu=0.0, viscosity=0.0)
    sim = Simulation([body])
    u = 0.5
    i = drive_end(sim, "bar", "front", u)
    sim.advance_to(10e-6)
    c = np.sqrt(200e9 / 7800.0)
    assert sim.v[i] == u and sim.x[i] == pytest.approx(u * sim.t, rel=1e-12)
    behind = -sim.sig[: int(0.5 * c * sim.t / 5e-4), 0]  # well behind the front
    assert np.mean(behind) == pytest.approx(7800.0 * c * u, rel=2e-3)  # Hencky: ~ u/c
    with pytest.raises(ValueError, match="end = 'middle' is out of range"):
        drive_end(sim, "bar", "middle", 1.0)


def test_solver_with_the_dynamic_law_at_zero_radius_and_viscosity_is_the_static_solver():
    """ch_dynamic with a0 = eta = 0 runs the same bar as Algorithm 1 on the same static
    curve (full Carroll-Holt) without the Eq. 30 fix (the dynamic model has none). They
    differ only where elements unload behind the front: Algorithm 1 unloads along its
    secant line, the dynamic model along Eq. 12 at the frozen alpha (1 % apart,
    tests/macro/test_porosity_models.py)."""
    n, up, t_end = 60, 200.0, 0.6e-6
    dyn = porous_point(MAT, law=(KIND_CH_DYNAMIC, _law(0.0, 0.0, "ch_full")))
    ch = MAT.crush_params()
    static = porous_point(MAT, law=(KIND_CH_FULL, ch))
    params = static.params.copy()
    off, size = int(params[SP_EOS_OFF]), int(params[SP_EOS_N])
    params[off:off + size] = porous_eos_params(MAT.rho_s, MAT.alpha0, MAT.Q, MAT.q,
                                               KIND_CH_FULL, ch, MAT.nu_s, fix=False)
    static = dataclasses.replace(static, params=params)
    out = []
    for point in (dyn, static):
        sim = Simulation([bar_body("s", 0.0, 3e-3, n, point)], dt=1e-9)
        drive_end(sim, "s", "front", up)
        sim.advance_to(t_end)
        out.append((sim.state[:, ST_ALPHA].copy(), sim.sig[:, 0].copy()))
    (a1, s1), (a2, s2) = out
    assert np.min(a1) < MAT.alpha0 - 0.3  # the wave has compacted part of the bar
    assert np.max(np.abs(a1 - a2)) < 1e-3
    assert np.max(np.abs(s1 - s2)) < 2e-3 * np.max(np.abs(s2))


@pytest.mark.jit
def test_steady_compaction_wave_matches_its_travelling_wave_equation():
    """A piston at 300 m/s into the porous bar (viscous pores, eta = 10 Pa s, no
    artificial viscosity, 15 um elements): the precursor and compaction-wave states and
    the compaction wave's speed are the jump conditions', and its profile and width
    (~0.1 mm, 7 elements) those of the travelling-wave ODE integrated by solve_ivp."""
    law = _law(0.0, 10.0)
    ep = _ep(law)
    up, h, t_end = 300.0, 15e-6, 2e-6
    jump = compaction_jump(ep, law, up)
    n = int(1.02 * (jump.D1 + jump.D) * t_end / 2 / h)  # the reflected precursor stays away
    point = porous_point(MAT, law=(KIND_CH_DYNAMIC, law))
    sim = Simulation([bar_body("s", 0.0, n * h, n, point, viscosity=0.0)])
    drive_end(sim, "s", "front", up)
    X = 0.5 * (sim.X[1:] + sim.X[:-1])
    mid = 0.5 * (MAT.alpha0 + jump.alpha2)
    times, pos = np.linspace(0.5, 1.0, 6) * t_end, []
    for t in times:
        sim.advance_to(t)
        a = sim.state[:, ST_ALPHA]
        i = int(np.flatnonzero(a > mid)[0])
        pos.append(np.interp(mid, [a[i - 1], a[i]], [X[i - 1], X[i]]))
        if t == times[0]:  # before the precursor reaches the free end: its plateau
            ahead = (X > pos[0] + 1e-3) & (X < jump.D1 * t - 1e-3)
            assert ahead.sum() > 100
            np.testing.assert_allclose(-sim.sig[ahead, 0], jump.P1, rtol=1e-3)
    a = sim.state[:, ST_ALPHA]
    assert np.polyfit(times, pos, 1)[0] == pytest.approx(jump.D, rel=1e-3)
    assert a[:5].mean() == pytest.approx(jump.alpha2, rel=1e-4)
    assert -sim.sig[:5, 0].mean() == pytest.approx(jump.P2, rel=1e-3)
    xi, alpha, _, _ = travelling_wave(ep, law, jump)
    w = wave_width(xi, alpha)
    x = X - pos[-1]
    assert w == pytest.approx(1.04e-4, rel=0.02)
    assert wave_width(x, a) == pytest.approx(w, rel=0.05)
    window = np.abs(x) < 2.0 * w
    assert np.max(np.abs(a[window] - np.interp(x[window], xi[::-1], alpha[::-1]))) < 0.01


def test_travelling_wave_width_is_linear_in_the_matrix_viscosity():
    """Without inertia the wave ODE is first order with time scale ~ eta: the width of
    the steady wave is exactly proportional to eta (the speed does not depend on it)."""
    widths = []
    for eta in (5.0, 10.0, 20.0):
        law = _law(0.0, eta)
        ep = _ep(law)
        jump = compaction_jump(ep, law, 300.0)
        widths.append(wave_width(*travelling_wave(ep, law, jump, n=2000)[:2]))
    np.testing.assert_allclose(np.array(widths) / widths[1], [0.5, 1.0, 2.0], rtol=1e-3)


@pytest.mark.parametrize("law", ["ch_dynamic", "epsilon_alpha"])
def test_heating_of_the_porosity_models_stays_finite_and_non_negative(law):
    """Main's volumetric dissipation (Algorithm 1's stored energy) applied to the model
    kinds: a compaction wave heats, nothing cools below the start (not a derivation for
    their unloading paths: docs/model/dynamic_pore_collapse.md)."""
    from macro.material.crush.kinds import KIND_EPS_ALPHA
    from macro.material.porosity.strain import eps_alpha_params

    if law == "ch_dynamic":
        point = porous_point(MAT, law=(KIND_CH_DYNAMIC, _law(3e-6, 10.0, "ch_full")),
                             heating="all")
    else:
        ea = eps_alpha_params(MAT.alpha0, -0.01, -0.35, 0.98, 450.0, 5303.0)
        point = porous_point(MAT, law=(KIND_EPS_ALPHA, ea), heating="all")
    sim = Simulation([bar_body("s", 0.0, 3e-3, 60, point)])
    drive_end(sim, "s", "front", 200.0)
    sim.advance_to(0.6e-6)
    dT = sim.field(0, "temperature_rise")
    assert np.all(np.isfinite(dT)) and np.all(dT >= -1e-9) and dT.max() > 1.0
