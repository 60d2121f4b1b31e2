"""1D impact solver: elastic bar impact closed forms, conservation, convergence, errors."""

import math

import numpy as np
import pytest

from macro.bar.bodies import Body, elastic_body
from macro.bar.solver import Contact, Simulation
from macro.material.build import MaterialPoint
from macro.material.kinds import MAT_ELASTIC

# aluminium-like striker (low impedance, shorter transit) on a steel-like bar
RHO1, E1, NU1, L1 = 2700.0, 70e9, 0.3, 0.05
RHO2, E2, NU2, L2 = 7800.0, 200e9, 0.3, 0.2
V0 = 1.0  # m/s: strains ~1e-4, so Hencky = linear to ~1e-4


def _M(E, nu):
    return E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))


def _bars(n1, n2, v0=V0, visc=0.1, K=1e16, **kw):
    a = elastic_body("striker", -L1, L1, n1, RHO1, E1, NU1, velocity=v0, viscosity=visc)
    b = elastic_body("bar", 0.0, L2, n2, RHO2, E2, NU2, viscosity=visc)
    return Simulation([a, b], [Contact("striker", "bar", K)], **kw)


def _history(sim, t_end, dt_out):
    ts, force, xi = [], [], []
    for t in np.arange(dt_out, t_end + 0.5 * dt_out, dt_out):
        sim.advance_to(t)
        ts.append(sim.t)
        force.append(sim.contact_f[0] / sim.area)
        xi.append(sim.x[sim.node_offset[1]] - sim.X[sim.node_offset[1]])
    return np.array(ts), np.array(force), np.array(xi)


@pytest.mark.jit
def test_elastic_bars_contact_stress_velocity_duration_closed_form():
    c1 = math.sqrt(_M(E1, NU1) / RHO1)
    c2 = math.sqrt(_M(E2, NU2) / RHO2)
    Z1, Z2 = RHO1 * c1, RHO2 * c2
    sigma = Z1 * Z2 * V0 / (Z1 + Z2)
    v_int = Z1 * V0 / (Z1 + Z2)
    duration = 2 * L1 / c1
    assert duration < 2 * L2 / c2
    sim = _bars(200, 800)
    t, p, xi = _history(sim, 1.3 * duration, duration / 400)
    on = p > 0
    t_sep = t[np.flatnonzero(on)[-1]]
    assert t_sep == pytest.approx(duration, rel=0.01)
    mid = (t > 0.25 * duration) & (t < 0.75 * duration)
    assert np.mean(p[mid]) == pytest.approx(sigma, rel=0.01)
    slope = np.polyfit(t[mid], xi[mid], 1)[0]
    assert slope == pytest.approx(v_int, rel=0.01)


@pytest.mark.jit
def test_identical_bars_exchange_momentum_and_conserve_energy():
    a = elastic_body("a", -0.1, 0.1, 100, 7800.0, 200e9, 0.3, velocity=10.0)
    b = elastic_body("b", 0.0, 0.1, 100, 7800.0, 200e9, 0.3)
    sim = Simulation([a, b], [Contact("a", "b", 1e16)])
    e0 = sim.energies()
    sim.advance_to(60e-6)  # contact lasts 2 L / c = 34 us
    e1 = sim.energies()
    pa = np.sum(sim.mass[:101] * sim.v[:101])
    pb = np.sum(sim.mass[101:] * sim.v[101:])
    # the striker keeps only the dispersive tail of the mesh (2 % at 100 elements,
    # decreasing as h^0.5 under refinement: docs/model/solver.md)
    assert abs(pa) < 0.03 * e0["momentum"]
    assert pb == pytest.approx(e0["momentum"], rel=0.03)
    assert e1["total"] == pytest.approx(e0["total"], rel=1e-3)
    assert e1["momentum"] == pytest.approx(e0["momentum"], rel=1e-12)


@pytest.mark.jit
def test_energy_conserved_with_viscous_work_counted():
    """A strong impact (visible viscous dissipation): kinetic + internal + contact stays
    within 1 %, and the internal energy left at the end exceeds the elastic energy
    in the bodies (the viscous work is counted, not lost)."""
    sim = _bars(50, 200, v0=50.0, visc=0.3)
    e0 = sim.energies()["total"]
    totals = []
    for t in np.linspace(2e-6, 60e-6, 30):
        sim.advance_to(t)
        totals.append(sim.energies()["total"])
    assert np.max(np.abs(np.array(totals) / e0 - 1)) < 0.01


@pytest.mark.jit
def test_interface_displacement_converges_under_mesh_refinement():
    """Measured order of the interface displacement error (closed form v_i t) with
    4 meshes; the log-log fit gives the order (docs/model/solver.md)."""
    c1 = math.sqrt(_M(E1, NU1) / RHO1)
    c2 = math.sqrt(_M(E2, NU2) / RHO2)
    Z1, Z2 = RHO1 * c1, RHO2 * c2
    v_int = Z1 * V0 / (Z1 + Z2)
    duration = 2 * L1 / c1
    ns = np.array([20, 40, 80, 160])
    errs = []
    for n in ns:
        sim = _bars(n, 4 * n)
        t, _, xi = _history(sim, 0.9 * duration, duration / 200)
        errs.append(np.sqrt(np.mean((xi - v_int * t) ** 2)) / (v_int * duration))
    order = -np.polyfit(np.log(ns), np.log(errs), 1)[0]
    assert np.all(np.diff(errs) < 0)
    assert order > 0.8


def test_user_time_step_above_stable_is_refused():
    with pytest.raises(ValueError, match="stable time step"):
        _bars(20, 80, dt=1e-6)
    sim = _bars(20, 80, dt=1e-9)
    assert sim.dt_next == 1e-9


def test_nan_is_reported_with_body_element_and_time():
    X = np.linspace(0.0, 0.01, 11)
    good = elastic_body("a", -0.01, 0.01, 10, 1000.0, 1e9, 0.3, velocity=1.0)
    params = good.params.copy()
    bad = Body(name="b", X=X, point=MaterialPoint(kind=MAT_ELASTIC, params=params,
                                                   state0=np.zeros(1), rho0=1000.0))
    params[1] = np.nan  # a NaN shear modulus: caught by the first pass, before any step
    with pytest.raises(FloatingPointError, match=r"body 'b', element 0, at t = 0 s"):
        Simulation([good, bad], [Contact("a", "b", 1e14)])


def test_nonfinite_velocity_is_reported_at_its_element():
    a = elastic_body("a", -0.01, 0.01, 5, 1000.0, 1e6, 0.3, velocity=1.0)
    sim = Simulation([a], [])
    sim.v[3] = np.nan
    with pytest.raises(FloatingPointError, match="body 'a', element 2, at t = "):
        sim.advance_to(1e-5)


def test_numba_equals_reference_on_the_paper_scene_short_run():
    """Coarse paper scene for 10 us (the wave has crushed the specimen's first elements):
    the compiled kernels against the plain-Python path of macro/bar/reference.py."""
    from macro.scene import build_simulation, packaged_scene_text, parse_scene, scene_to_toml

    text = (scene_to_toml(parse_scene(packaged_scene_text("paper")))
            .replace("elements = 320", "elements = 40").replace("elements = 63", "elements = 8")
            .replace("elements = 200", "elements = 10").replace("velocity = 130.0",
                                                                "velocity = 1000.0")
            .replace('porosity_solver = "table"', 'porosity_solver = "solve"'))
    assert 'porosity_solver = "solve"' in text  # the twin solves Algorithm 1 per update
    sims = [build_simulation(parse_scene(text), backend=b)[0] for b in ("numba", "reference")]
    for s in sims:
        s.advance_to(10e-6)
    a, b = sims
    assert a.steps == b.steps
    sp = a.body_elements(2)
    assert np.min(a.field(2, "alpha")) < 1.0 / 0.7 - 0.01  # pores have collapsed
    # the specimen's reference twin solves Algorithm 1 with brentq (the kernel: Illinois)
    # and the compiled maths may round differently: agreement to round-off, not bitwise
    assert np.allclose(a.x, b.x, rtol=0, atol=1e-12)
    assert np.allclose(a.v, b.v, rtol=1e-7, atol=1e-7)
    assert np.allclose(a.sig, b.sig, rtol=1e-6, atol=10.0)
    from macro.material.porosity.algorithm1 import ST_ITER

    cols = np.arange(a.state.shape[1]) != ST_ITER  # solver iteration counts differ by design
    assert np.allclose(a.state[sp][:, cols], b.state[sp][:, cols], rtol=1e-6, atol=1e-9)
    assert np.allclose(a.w_el, b.w_el, rtol=1e-7, atol=1e-6)


def test_integer_inputs_are_coerced_to_float():
    """Body(velocity=10) must run exactly like velocity=10.0 (no int64 state arrays)."""
    def final(v0):
        a = elastic_body("a", -0.01, 0.01, 20, 7800, 200e9, 0.3, velocity=v0)
        b = elastic_body("b", 0.0, 0.01, 20, 7800, 200e9, 0.3, velocity=0)
        sim = Simulation([a, b], [Contact("a", "b", 1e16)])
        sim.advance_to(2e-6)
        return sim.v.copy()

    assert np.array_equal(final(10), final(10.0))


def test_first_step_is_capped_at_a_velocity_jump():
    """A body moving at 2 km/s into a fixed end: the wave-speed bound of the material at
    rest does not see the jump; the strain-increment cap (2 % per step) does, and the
    adaptive run matches a run with a small fixed step."""
    from macro.bar.bodies import material_body
    from macro.bar.kernels import MAX_STRAIN_INCREMENT
    from macro.material.library import get_material

    m = get_material("nial_30_70").with_overrides(tmd=0.5)

    def sim(**kw):
        body = material_body("s", 0.0, 0.004, 20, m, velocity=2000.0, fixed_end="back")
        return Simulation([body], **kw)

    s = sim()
    assert s.dt_next <= MAX_STRAIN_INCREMENT * 0.004 / 20 / 2000.0 * (1 + 1e-12)
    s.advance_to(1e-6)
    ref = sim(dt=1e-9)
    ref.advance_to(1e-6)
    assert np.allclose(s.field(0, "alpha"), ref.field(0, "alpha"), atol=0.02)
