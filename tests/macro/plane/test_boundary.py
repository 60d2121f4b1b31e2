"""Prescribed motions (macro.plane.boundary) and pistons from 1D runs (macro.plane.piston).

Claims: every motion curve's kernel equals its NumPy twin and its closed form (velocity
tables integrate exactly, displacement tables pass through their points with continuous
velocity, polynomials hold their end velocity or stop); the piston fit recovers a
polynomial history exactly, starts at rest, fits over the stroke and stops after it; a
driven node set follows its curve exactly in a run.
"""

import numpy as np
import pytest

from macro.plane.boundary import (
    constant_velocity,
    curve_eval,
    curve_eval_py,
    displacement_table,
    polynomial_displacement,
    velocity_table,
)
from macro.plane.piston import fit_polynomial_piston, scaled

CURVES = {
    "velocity": constant_velocity(-3.0),
    "velocity_table": velocity_table([0.0, 1e-6, 3e-6], [0.0, 2.0, -1.0]),
    "displacement_table": displacement_table([0.0, 1e-6, 2e-6, 4e-6], [0.0, 1e-6, 1.5e-6,
                                                                       1.6e-6]),
    "polynomial": polynomial_displacement([0.0, 0.0, 2e5, -3e10], 2e-6),
    "polynomial_stop": polynomial_displacement([0.0, 0.0, 2e5, -3e10], 2e-6, after="stop"),
}


@pytest.mark.parametrize("name", list(CURVES))
def test_curve_kernel_equals_its_twin(name):
    c = CURVES[name]
    for t in np.linspace(0.0, 5e-6, 23):
        a = curve_eval(t, 0, c.t0.size, c.t0, c.T, c.coef)
        b = curve_eval_py(t, c.t0, c.T, c.coef)
        assert np.allclose(a, b, rtol=1e-10, atol=1e-18)


def test_velocity_table_integrates_exactly_and_holds_the_last_velocity():
    u, v, a = CURVES["velocity_table"]([0.5e-6, 1e-6, 2e-6, 3e-6, 4e-6])
    assert v == pytest.approx([1.0, 2.0, 0.5, -1.0, -1.0])
    # u(1 us) = 1 um (triangle), u(3 us) = 1 + (2 - 1)/2 * 2 um = 2 um, then -1 m/s
    assert u == pytest.approx([0.25e-6, 1e-6, 2.25e-6, 2e-6, 1e-6], rel=1e-12)


def test_displacement_table_passes_its_points_with_continuous_velocity():
    c = CURVES["displacement_table"]
    u, v, _ = c([0.0, 1e-6, 2e-6, 4e-6, 5e-6])
    assert u == pytest.approx([0.0, 1e-6, 1.5e-6, 1.6e-6, 1.6e-6], abs=1e-18)
    left = c([2e-6 * (1 - 1e-9)])[1]
    right = c([2e-6 * (1 + 1e-9)])[1]
    assert left == pytest.approx(right, rel=1e-6)


def test_polynomial_holds_its_end_velocity_or_stops():
    u, v, _ = CURVES["polynomial"]([2e-6, 3e-6])
    assert v[1] == pytest.approx(2 * 2e5 * 2e-6 - 3 * 3e10 * 4e-12)
    assert u[1] == pytest.approx(u[0] + v[1] * 1e-6)
    u, v, _ = CURVES["polynomial_stop"]([2e-6, 3e-6])
    assert v[1] == 0.0 and u[1] == u[0]


def test_piston_fit_recovers_a_polynomial_and_stops_after_the_stroke():
    t = np.linspace(0.0, 150e-6, 301)
    T = 90e-6
    s = np.minimum(t / T, 1.0)
    u = 6e-3 * (3 * s ** 2 - 2 * s ** 3)  # rises to 6 mm at 90 us, then holds
    u[t > T] -= 1e-4 * (t[t > T] - T) / 60e-6  # a small rebound after the stroke
    curve, info = fit_polynomial_piston(t, u, degree=6, interval="stroke")
    assert info["until"] == pytest.approx(T)
    assert info["rms_residual"] < 1e-12
    uu, vv, _ = curve(np.array([0.0, 45e-6, 120e-6]))
    assert uu[0] == 0.0 and vv[0] == 0.0
    assert uu[1] == pytest.approx(3e-3, rel=1e-9)
    assert uu[2] == pytest.approx(6e-3, rel=1e-9) and vv[2] == 0.0
    down = scaled(curve, -1.0)
    assert down(45e-6)[0][0] == pytest.approx(-3e-3, rel=1e-9)
    with pytest.raises(ValueError, match="interval"):
        fit_polynomial_piston(t, u, interval="half")


def test_a_driven_face_follows_its_curve_exactly():
    from macro.material.build import material_point
    from macro.material.library import get_material
    from macro.plane.bodies import Body
    from macro.plane.boundary import Drive, Fix
    from macro.plane.mesh import rectangle_mesh
    from macro.plane.solver import PlaneSimulation

    c = CURVES["displacement_table"]
    sim = PlaneSimulation([Body("b", rectangle_mesh((0, 0), (0.004, 0.004), (2, 2)),
                                material_point(get_material("delrin_steel")))],
                          fixes=[Fix("b.bottom", "y")], drives=[Drive("b.top", "y", c)])
    top = sim.nodes_of("b.top")
    for t in (0.7e-6, 1.9e-6, 3.3e-6):
        sim.advance_to(t)
        u, v, _ = c([t])
        assert np.allclose(sim.nodes.x[top, 1] - sim.X[top, 1], u[0], rtol=0, atol=1e-18)
        assert np.allclose(sim.nodes.v[top, 1], v[0])
