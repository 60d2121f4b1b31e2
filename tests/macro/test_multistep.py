"""Multi-time-stepping and tie contacts of the 1D bar (macro.bar.kernels, macro.bar.groups).

Claims: the two-group kick-drift-kick equals its NumPy twin; it reproduces the one-group
run within the mesh error and conserves energy; a tie contact gives the acoustic
interface stress and releases when the interface would pull; the split never puts a
stiff contact on a coarse node without bounding the coarse step, and never splits a tie.
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from macro.bar.bodies import elastic_body
from macro.bar.groups import split_by_stable_step
from macro.bar.kernels import CL_N_GROUPS, CONTACT_BRIDGE
from macro.bar.solver import Contact, Simulation
from macro.scene import build_simulation, edit_scene, packaged_scene, parse_scene

RHO1, E1, NU1, L1 = 2700.0, 70e9, 0.3, 0.05
RHO2, E2, NU2, L2 = 7800.0, 200e9, 0.3, 0.2
V0 = 1.0  # m/s


def _M(E, nu):
    return E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))


def _tied_bars(n1, n2, rho2=RHO2, E2_=E2, L2_=L2, v0=V0):
    a = elastic_body("striker", -L1, L1, n1, RHO1, E1, NU1, velocity=v0, viscosity=0.1)
    b = elastic_body("bar", 0.0, L2_, n2, rho2, E2_, NU2, viscosity=0.1)
    return Simulation([a, b], [Contact("striker", "bar", kind="tie")])


def _coarse_paper(subcycle, t_end=20e-6, **changes):
    """The paper scene at 1/10 of its projectile and plunger meshes, contacts 'auto'."""
    scene = edit_scene(packaged_scene("paper"), dict({
        "t_end": t_end, "output_interval": 1e-6, "stiffness": "auto",
        "run.subcycle": subcycle, "body.projectile.elements": 32,
        "body.plunger.elements": 8, "body.specimen.elements": 40,
        "body.specimen.record": None}, **changes))
    return build_simulation(parse_scene(scene.text))[0]


@pytest.mark.jit
def test_tie_contact_stress_equals_acoustic_closed_form():
    c1 = math.sqrt(_M(E1, NU1) / RHO1)
    c2 = math.sqrt(_M(E2, NU2) / RHO2)
    Z1, Z2 = RHO1 * c1, RHO2 * c2
    sigma = Z1 * Z2 * V0 / (Z1 + Z2)
    duration = 2 * L1 / c1
    sim = _tied_bars(200, 800)
    e0 = sim.energies()["total"]
    ts, p = [], []
    for t in np.arange(1, 521) * duration / 400:
        sim.advance_to(t)
        ts.append(sim.t)
        p.append(sim.contact_f[0] / sim.area)
    ts, p = np.array(ts), np.array(p)
    mid = (ts > 0.25 * duration) & (ts < 0.75 * duration)
    assert np.mean(p[mid]) == pytest.approx(sigma, rel=0.01)
    # released when the striker's unloading wave returns: the tie stops carrying load
    t_sep = ts[np.flatnonzero(p > 0.05 * sigma)[-1]]
    assert t_sep == pytest.approx(duration, rel=0.02)
    assert sim.contact_table.tied[0] == 0.0
    e = sim.energies()
    assert e["contact_loss"] < 0.01 * e0  # the meeting of two nodal masses only
    assert abs(e["total"] - e0) < 0.01 * e0


@pytest.mark.jit
def test_tie_between_identical_bars_hands_over_the_momentum():
    sim = _tied_bars(100, 100, rho2=RHO1, E2_=E1, L2_=L1)
    c = math.sqrt(_M(E1, NU1) / RHO1)
    sim.advance_to(3 * L1 / c)
    p0 = RHO1 * L1 * V0
    pa = np.sum((sim.mass * sim.v)[sim.body_nodes(0)])
    pb = np.sum((sim.mass * sim.v)[sim.body_nodes(1)])
    # as with a penalty contact, the striker keeps the dispersive tail of the mesh (~2 %)
    assert abs(pa) < 0.03 * p0 and pb == pytest.approx(p0, rel=0.03)
    assert sim.contact_table.tied[0] == 0.0
    assert sim.energies()["momentum"] == pytest.approx(p0, rel=1e-12)


@pytest.mark.jit
def test_subcycled_run_matches_one_group_and_conserves_energy():
    runs = {}
    for sub in (False, True):
        sim = _coarse_paper(sub)
        e0 = sim.energies()["total"]
        groups = []
        for t in sim.frame_times(20e-6, 1e-6)[1:]:
            sim.advance_to(t)
            groups.append(sim.clock[CL_N_GROUPS])
        front = sim.node_offset[2]
        runs[sub] = SimpleNamespace(sim=sim, e0=e0, groups=groups,
                                    disp=sim.x[front] - sim.X[front])
    one, two = runs[False], runs[True]
    assert max(two.groups) == 2.0  # the split was taken
    assert two.sim.steps < one.sim.steps  # the coarse bodies took fewer steps
    assert two.disp == pytest.approx(one.disp, rel=2e-3)
    e = two.sim.energies()
    assert abs(e["total"] - two.e0) < 2e-3 * two.e0
    assert e["momentum"] == pytest.approx(one.sim.energies()["momentum"], rel=2e-3)


def test_subcycled_numba_equals_reference():
    sims = []
    for backend in ("numba", "reference"):
        scene = edit_scene(packaged_scene("paper"), {
            "t_end": 3e-6, "output_interval": 1e-6, "stiffness": "auto", "velocity": 400.0,
            "run.subcycle": True, "body.projectile.elements": 32,
            "body.plunger.elements": 8, "body.specimen.elements": 10,
            "body.specimen.porosity_solver": "solve", "body.specimen.record": None})
        sim = build_simulation(parse_scene(scene.text), backend=backend)[0]
        assert sim.clock[CL_N_GROUPS] == 2.0
        sim.advance_to(3e-6)
        sims.append(sim)
    a, b = sims
    assert a.steps == b.steps and a.fine_steps == b.fine_steps
    assert np.allclose(a.x, b.x, rtol=0, atol=1e-12)
    assert np.allclose(a.v, b.v, rtol=1e-7, atol=1e-7)
    assert np.allclose(a.w_el, b.w_el, rtol=1e-7, atol=1e-6)


def _contacts(dt, ea, eb):
    return SimpleNamespace(dt=np.asarray(dt, float), ea=np.asarray(ea), eb=np.asarray(eb))


def test_split_counts_a_contacts_step_for_the_bodies_on_both_sides():
    # bodies 0 (slow), 1 (slow) and 2 (fast), 10 elements each; the 0-1 spring is fast
    elem_body = np.repeat(np.arange(3), 10)
    dt = np.repeat([100e-9, 60e-9, 5e-9], 10)
    fine_e, _ = split_by_stable_step(dt, elem_body, _contacts([6e-9, 50e-9], [9, 19],
                                                              [10, 20]), 32)
    # bodies 0 and 1 are as fast as their 6 ns spring: coarse 6 ns against fine 5 ns
    # would save 7 % of the cost, below MIN_GAIN: one group
    assert not fine_e.any()
    fine_e, fine_c = split_by_stable_step(dt, elem_body, _contacts([90e-9, 50e-9], [9, 19],
                                                                   [10, 20]), 32)
    assert np.array_equal(fine_e, elem_body == 2) and list(fine_c) == [False, True]


def test_split_never_separates_tied_bodies():
    elem_body = np.repeat(np.arange(3), 10)
    dt = np.repeat([100e-9, 90e-9, 5e-9], 10)
    fine_e, fine_c = split_by_stable_step(dt, elem_body, _contacts([90e-9, np.inf], [9, 19],
                                                                   [10, 20]), 32)
    # 1 and 2 are tied: one cluster at 5 ns, fine together; 0 alone coarse
    assert np.array_equal(fine_e, elem_body >= 1)
    assert list(fine_c) == [True, False]  # the spring touches a fine body; a tie has none


def test_bridging_contact_bounds_the_coarse_step():
    sim = _coarse_paper(True, t_end=10e-6, **{"contact.projectile__plunger.stiffness": 1e16})
    ct = sim.contact_table
    seen = 0
    for t in np.arange(1, 11) * 1e-6:
        sim.advance_to(t)
        bridge = ct.group == CONTACT_BRIDGE
        if bridge.any():
            seen += 1
            assert sim.dt_next <= sim.dt_safety * ct.dt[bridge].min() * (1 + 1e-12)
    assert seen


def test_bad_contact_and_run_keys_are_refused():
    a = elastic_body("a", -0.01, 0.01, 4, RHO1, E1, NU1, velocity=1.0, fixed_end="back")
    b = elastic_body("b", 0.0, 0.01, 4, RHO1, E1, NU1)
    with pytest.raises(ValueError, match="tie' at a fixed node"):
        Simulation([a, b], [Contact("a", "b", kind="tie")])
    with pytest.raises(ValueError, match="kind = 'glue'"):
        Contact("a", "b", kind="glue")
    with pytest.raises(ValueError, match="stiffness = -1"):
        Contact("a", "b", -1.0)
    with pytest.raises(ValueError, match="kind = 'glue'"):
        edit_scene(packaged_scene("paper"), {"contact.projectile__plunger.kind": "glue"})
    with pytest.raises(ValueError, match="subcycle = true with dt"):
        edit_scene(packaged_scene("paper"), {"run.subcycle": True, "dt": 1e-9})
    with pytest.raises(ValueError, match="subcycle = 'yes'"):
        edit_scene(packaged_scene("paper"), {"run.subcycle": "yes"})
