"""Stability at the extremes: the edges of the map of docs/stability.md, pinned.

Every run either completes with finite fields (and conserves energy: kinetic +
internal + contact, the internal work counting elastic, plastic and viscous work),
or stops with an exception that names the cause; none produces a NaN silently.
Coarse meshes and short runs (the paper scene at 1/10 of its meshes, 20 us), so the
whole file runs in seconds. The full map: ``benchmarks/stability.py``.
"""

import math

import numpy as np
import pytest

from macro.bar.bodies import elastic_body, material_body
from macro.bar.solver import Contact, Simulation
from macro.material.library import get_material
from macro.material.porosity import algorithm1 as por
from macro.scene import build_simulation, paper_scene, parse_scene

T_END = 20e-6  # s: the plunger wave reaches the specimen at ~6 us
OUT = 1e-6  # s

BASE = {"velocity": 130.0, "tmd": 0.70, "sigma_0": 90e6, "beta_c": 0.0, "stiffness": None,
        "elements": 20, "rve": "ch", "heating": "all"}



def scene_text(t_end=T_END, **case):
    """The paper scene at 1/10 of its projectile and plunger meshes, no recorded fields."""
    c = dict(BASE, **case)
    return paper_scene({
        "velocity": c["velocity"], "t_end": t_end, "output_interval": OUT,
        "stiffness": c["stiffness"], "body.projectile.elements": 32,
        "body.plunger.elements": 8, "body.specimen.elements": c["elements"],
        "body.specimen.rve": c["rve"], "body.specimen.heating": c["heating"],
        "body.specimen.beta_c": c["beta_c"], "body.specimen.sigma_0": c["sigma_0"],
        "body.specimen.tmd": c["tmd"], "body.specimen.record": None}).text


def run(t_end=T_END, **case):
    """(sim, e0): the scene advanced to t_end, every frame checked finite."""
    sim, _ = build_simulation(parse_scene(scene_text(t_end, **case)))
    e0 = sim.energies()["total"]
    for t in sim.frame_times(t_end, OUT)[1:]:
        sim.advance_to(t)
        for name, a in (("x", sim.x), ("v", sim.v), ("sig", sim.sig), ("state", sim.state)):
            assert np.all(np.isfinite(a)), f"silent non-finite {name} at t = {sim.t}"
    return sim, e0


def specimen_porosity(sim):
    return sim.field([b.name for b in sim.bodies].index("specimen"), "porosity")


EDGES = [
    {"velocity": 1.0},
    {"velocity": 1000.0},
    {"tmd": 0.50},
    {"tmd": 0.99},
    {"sigma_0": 10e6},
    {"sigma_0": 1e9},
    {"beta_c": 0.5},
    {"stiffness": 1e12},
    {"stiffness": 1e18},
    {"elements": 10},
    {"rve": "ch_full"},
    {"rve": "dense"},
]


@pytest.mark.parametrize("case", EDGES, ids=lambda c: "-".join(f"{k}={v}" for k, v in c.items()))
def test_edges_of_the_map_complete_finite_and_conserve_energy(case):
    sim, e0 = run(**case)
    assert sim.t == pytest.approx(T_END)
    e = sim.energies()
    # explicit central differences with trapezoidal work: O(dt) drift, measured < 0.5 %
    assert abs(e["total"] - e0) < 0.01 * e0
    phi = specimen_porosity(sim)
    tmd = case.get("tmd", BASE["tmd"])
    if case.get("rve") == "dense":
        assert np.all(phi == 0.0)
    else:
        assert np.all((phi >= 0.0) & (phi <= 1.0 - tmd + 1e-12))


def test_porosity_trend_from_1_to_1000_m_per_s():
    """1 m/s stays below every crush onset (alpha = alpha0 exactly); 1000 m/s fully
    compacts the specimen face at the plunger; in between it decreases."""
    finals = []
    for v in (1.0, 300.0, 1000.0):
        sim, _ = run(velocity=v, t_end=25e-6)
        finals.append(specimen_porosity(sim))
    assert np.all(finals[0] == pytest.approx(0.3, abs=1e-12))
    assert finals[2][0] == 0.0
    assert np.mean(finals[0]) > np.mean(finals[1]) > np.mean(finals[2])


def test_penalty_stiffness_does_not_change_the_physics():
    """K from 1e14 to 1e18 N/m3: the plunger face moves the same (gap = S / K is ~0.1 um
    at 1e14 against a ~mm displacement), while K = 1e12 lets the gap open and delays it."""
    disp = {}
    for K in (1e12, 1e14, 1e18):
        sim, _ = run(stiffness=K)
        k = [b.name for b in sim.bodies].index("plunger")
        back = sim.node_offset[k + 1] - 1
        disp[K] = sim.x[back] - sim.X[back]
    assert disp[1e18] == pytest.approx(disp[1e14], rel=0.02)
    assert disp[1e12] < 0.95 * disp[1e14]


# ------------------------------------------------------------------ clear diagnostics
@pytest.mark.parametrize("case, words", [
    ({"tmd": 0.0}, "tmd"),
    ({"tmd": 1.2}, "tmd"),
    ({"sigma_0": 0.0}, "sigma_0"),
    ({"sigma_0": -1e6}, "sigma_0"),
    ({"beta_c": 1.5}, "beta_c"),
    ({"beta_c": -0.1}, "beta_c"),
    ({"stiffness": 0.0}, "stiffness"),
    ({"stiffness": -1e14}, "stiffness"),
    ({"elements": 0}, "elements"),
    ({"rve": "bogus"}, "rve"),
    ({"velocity": float("nan")}, "velocity"),
    ({"velocity": float("inf")}, "velocity"),
])
def test_out_of_range_input_is_refused_before_the_run(case, words):
    with pytest.raises(ValueError, match=words):
        build_simulation(parse_scene(scene_text(**case)))


def test_fixed_step_above_the_stable_step_is_refused():
    text = scene_text().replace("[run]\n", "[run]\ndt = 1e-6\n")
    with pytest.raises(ValueError, match="above the stable time step"):
        build_simulation(parse_scene(text))


def test_compression_beyond_the_hugoniot_pole_stops_naming_body_and_element():
    """A piston far beyond the map (20 km/s into 50 % TMD) drives J v0 below the pole of
    Eq. 12: the run stops with FloatingPointError naming the specimen and the element,
    never a silent NaN; the element's porosity state says why."""
    m = get_material("nial_30_70").with_overrides(tmd=0.5)
    body = material_body("specimen", 0.0, 0.004, 20, m, velocity=20000.0, fixed_end="back")
    sim = Simulation([body])
    with pytest.raises(FloatingPointError, match=r"body 'specimen', element \d+") as err:
        sim.advance_to(1e-6)
    e = int(err.value.args[0].split("element ")[1].split(",")[0])
    assert sim.state[e, por.ST_STATUS] == por.STATUS_BEYOND_POLE  # the cause, kept in state


@pytest.mark.filterwarnings("ignore:invalid value:RuntimeWarning")  # low_pressure_fix's scan
def test_eq12_has_no_compressive_branch_below_the_tmd_limit():
    """The pole of Eq. 12, 2 v_s = gamma (v0 - v_s), reaches v_s0 when gamma0 (alpha0 - 1)
    = 2: TMD_min = 1 / (1 + 2 / gamma0) = 44.9 % for Table 1. Above it the pole is inside
    (v_s < v_s0) and the fix is active; below it there is no compressive Hugoniot, and a
    run stops with an exception naming the specimen (not a silent NaN). The map's 50 %
    is above the limit."""
    from macro.material.eos.born_meyer import dugdale_macdonald_gamma
    from macro.material.eos.porous_hugoniot import hugoniot_vs_limit

    m = get_material("nial_30_70")
    g0 = dugdale_macdonald_gamma(m.v_s0, m.v_s0, m.q)
    tmd_min = 1.0 / (1.0 + 2.0 / g0)
    assert 0.44 < tmd_min < 0.46
    for tmd, inside in ((tmd_min + 0.01, True), (tmd_min - 0.01, False)):
        v_lim = hugoniot_vs_limit(m.v_s0, 1.0 / tmd, m.q)
        assert (v_lim < m.v_s0 * (1 - 1e-6)) == inside
    with pytest.raises((ValueError, FloatingPointError), match="specimen|alpha0|tmd"):
        run(tmd=0.40)


# ------------------------------------------------------------------ bugs found here, fixed
def test_integer_initial_velocity_runs_like_the_float_one():
    """Regression (fixed in cc471d3): an int velocity made Simulation.v an int64 array and
    the kernel truncated every velocity update silently."""
    def final(v0):
        a = elastic_body("a", -0.01, 0.01, 20, 7800.0, 200e9, 0.3, velocity=v0)
        b = elastic_body("b", 0.0, 0.01, 20, 7800.0, 200e9, 0.3, velocity=0 * v0)
        sim = Simulation([a, b], [Contact("a", "b", 1e16)])
        sim.advance_to(2e-6)
        return sim.v.copy()

    assert np.allclose(final(10), final(10.0), rtol=1e-12, atol=1e-12)
    assert not math.isnan(final(10.0)[0])


def test_anvil_impact_at_2_km_s_runs_with_the_default_step():
    """Regression (fixed in cc471d3 by a strain-increment cap on the step): the first step,
    0.8 x the stable step at rest, compressed the element next to the anvil by 63 % at
    2 km/s into 50 % TMD and the run stopped at step 1 beyond the pole of Eq. 12."""
    m = get_material("nial_30_70").with_overrides(tmd=0.5)

    def sim(**kw):
        body = material_body("specimen", 0.0, 0.004, 20, m, velocity=2000.0, fixed_end="back")
        return Simulation([body], **kw)

    ref = sim(dt=2e-9)
    ref.advance_to(1e-6)  # the same physics with a small fixed step runs through
    assert np.all(np.isfinite(ref.sig))
    s = sim()
    s.advance_to(1e-6)
    assert np.allclose(s.field(0, "alpha"), ref.field(0, "alpha"), atol=0.02)
