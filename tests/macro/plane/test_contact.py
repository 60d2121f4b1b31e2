"""Penalty contact, rigid walls and friction of the 2D solver (macro.plane.contact).

Claims: two elastic bars (rollers, uniaxial strain) meet with the impedance closed form
Z1 Z2 v / (Z1 + Z2) and part after ~2 L1 / c1, conserving momentum exactly and energy
within 1 %; a block bouncing on a rigid wall conserves energy within 1 % (plane strain
and axisymmetric); sliding under Coulomb friction transmits mu times the normal force, on
a wall and between two bodies; bodies that never meet get a warning; a penalty too soft
for the impact stops the run naming the contact; empty or unknown node sets are errors.
"""

import math

import numpy as np
import pytest

from macro.material.build import material_point
from macro.material.library import ElasticMaterial
from macro.plane.bodies import Body
from macro.plane.boundary import Drive, Fix, Wall, polynomial_displacement, velocity_table
from macro.plane.contact import Contact
from macro.plane.mesh import rectangle_mesh
from macro.plane.solver import PlaneSimulation

AL = ElasticMaterial(name="al", rho=2700.0, E=70e9, nu=0.3)
ST = ElasticMaterial(name="st", rho=7800.0, E=200e9, nu=0.3)


def test_elastic_bars_meet_with_the_impedance_closed_form():
    h = 0.25e-3
    L1, L2, W = 0.01, 0.04, 4 * h
    a = Body("a", rectangle_mesh((0, L2 + 1e-6), (W, L1), (4, 40)), material_point(AL),
             velocity=(0.0, -1.0))
    b = Body("b", rectangle_mesh((0, 0), (W, L2), (4, 160)), material_point(ST))
    fixes = [Fix(f"{n}.{s}", "x") for n in "ab" for s in ("left", "right")]
    sim = PlaneSimulation([a, b], fixes=fixes, contacts=[Contact("a.bottom", "b.top")])
    c1 = AL.c_longitudinal
    Z1, Z2 = AL.rho * c1, ST.rho * ST.c_longitudinal
    e0 = sim.energies()
    T = 2 * L1 / c1
    times = np.linspace(0, 1.6 * T, 300)[1:]
    force, total = [], []
    for t in times:
        sim.advance_to(t)
        force.append(sim.contact_forces()[0])
        total.append(sim.energies()["total"])
    stress = np.array(force) / W
    middle = (times > 0.3 * T) & (times < 0.9 * T)
    assert np.median(stress[middle]) == pytest.approx(Z1 * Z2 / (Z1 + Z2), rel=5e-3)
    on = times[np.array(force) > 0.0]
    assert on.max() - on.min() == pytest.approx(T, rel=0.04)  # + the penalty compliance
    assert np.max(np.abs(np.array(total) / e0["total"] - 1.0)) < 0.01
    p = sim.energies()["momentum"][1]
    assert p == pytest.approx(e0["momentum"][1], rel=1e-10)


@pytest.mark.parametrize("geometry", ["plane_strain", "axisymmetric"])
def test_block_bouncing_on_a_rigid_wall_conserves_energy(geometry):
    body = Body("b", rectangle_mesh((0.0, 1e-5), (0.005, 0.01), (10, 20)), material_point(ST),
                velocity=(0.0, -20.0))
    sim = PlaneSimulation([body], geometry=geometry,
                          walls=[Wall("floor", ("b.bottom",), (0.0, 0.0), (0.0, 1.0))])
    e0 = sim.energies()["total"]
    T = 3 * 0.01 / ST.c_longitudinal
    worst = 0.0
    for t in np.linspace(0, T, 100)[1:]:
        sim.advance_to(t)
        worst = max(worst, abs(sim.energies()["total"] / e0 - 1.0))
    assert worst < 0.01
    assert sim.energies()["momentum"][1] > 0.0  # it bounced
    assert sim.wall_table.closed[0] == 1


def _press_and_drag(bodies, walls=(), contacts=(), top="b.top"):
    """Press the top face down by 2 um (quintic ramp over 20 us), then drag it at 1 m/s."""
    T1 = 20e-6
    u = -2e-6
    press = polynomial_displacement([0, 0, 0, 10 * u / T1 ** 3, -15 * u / T1 ** 4,
                                     6 * u / T1 ** 5], T1)
    drag = velocity_table([0.0, T1, T1 + 5e-6, 1.0], [0.0, 0.0, 1.0, 1.0])
    return PlaneSimulation(bodies, walls=walls, contacts=contacts,
                           drives=[Drive(top, "y", press), Drive(top, "x", drag)])


def test_sliding_on_a_wall_transmits_mu_times_the_normal_force():
    body = Body("b", rectangle_mesh((0, 0), (0.01, 0.005), (10, 5)), material_point(ST))
    sim = _press_and_drag([body], walls=[Wall("floor", ("b.bottom",), (0.0, 0.0), (0.0, 1.0),
                                              friction=0.3)])
    sim.advance_to(15e-6)  # pressed, not yet dragged: no tangential force
    F = sim.wall_forces()[0]
    assert abs(F[0]) < 1e-9 * F[1]
    sim.advance_to(40e-6)  # sliding at 1 m/s
    F = sim.wall_forces()[0]
    assert F[1] > 0.0
    assert F[0] / F[1] == pytest.approx(-0.3, rel=1e-9)


def test_sliding_between_bodies_transmits_mu_times_the_normal_force():
    top = Body("t", rectangle_mesh((0.0, 0.005), (0.01, 0.005), (10, 5)), material_point(ST))
    base = Body("base", rectangle_mesh((-0.005, 0.0), (0.02, 0.005), (20, 5)),
                material_point(ST))
    T1, u = 20e-6, -2e-6
    press = polynomial_displacement([0, 0, 0, 10 * u / T1 ** 3, -15 * u / T1 ** 4,
                                     6 * u / T1 ** 5], T1)
    drag = velocity_table([0.0, T1, T1 + 5e-6, 1.0], [0.0, 0.0, 1.0, 1.0])
    sim = PlaneSimulation([top, base], fixes=[Fix("base.bottom", "xy")],
                          drives=[Drive("t.top", "y", press), Drive("t.top", "x", drag)],
                          contacts=[Contact("t.bottom", "base.top", friction=0.2)])
    sim.advance_to(40e-6)
    ct = sim.contact_table
    on = ct.fn > 0.0
    assert on.sum() >= 8
    assert np.allclose(np.abs(ct.ft[on] / ct.fn[on]), 0.2, rtol=1e-9)
    # on the dragged body (moving +x), the friction points to -x
    fx = sim.nodes.fc[sim.body_nodes(0), 0].sum()
    assert fx == pytest.approx(-0.2 * ct.fn[on].sum(), rel=1e-3)  # + tilted normals


def test_bodies_that_never_meet_warn_after_the_run():
    a = Body("a", rectangle_mesh((0, 0.02), (0.01, 0.01), (2, 2)), material_point(ST))
    b = Body("b", rectangle_mesh((0, 0), (0.01, 0.01), (2, 2)), material_point(ST))
    sim = PlaneSimulation([a, b], contacts=[Contact("a.bottom", "b.top")])
    with pytest.warns(RuntimeWarning, match="never met"):
        sim.run(1e-6, 1e-6)


def test_a_penalty_too_soft_for_the_impact_stops_the_run_naming_the_contact():
    a = Body("a", rectangle_mesh((0, 0.0101), (0.01, 0.01), (4, 4)), material_point(ST),
             velocity=(0.0, -200.0))
    b = Body("b", rectangle_mesh((0, 0), (0.01, 0.01), (4, 4)), material_point(ST))
    sim = PlaneSimulation([a, b], contacts=[Contact("a.bottom", "b.top", stiffness=1e10)])
    with pytest.raises(FloatingPointError, match="contact a_bottom__b_top.*raise it"):
        sim.run(20e-6, 1e-6)


def test_node_sets_that_name_no_nodes_or_no_face_are_errors():
    from macro.plane.mesh import QuadMesh

    m = rectangle_mesh((0, 0), (0.01, 0.01), (2, 2))
    m = QuadMesh(X=m.X, conn=m.conn, node_sets={"corner": [0], "none": []})
    b = Body("b", m, material_point(ST))
    other = Body("c", rectangle_mesh((0, 0.02), (0.01, 0.01), (2, 2)), material_point(ST))
    with pytest.raises(ValueError, match="node set 'front' is unknown"):
        PlaneSimulation([b], fixes=[Fix("b.front", "x")])
    with pytest.raises(ValueError, match="allowed 'body.set'"):
        PlaneSimulation([b], fixes=[Fix("c.left", "x")])
    with pytest.raises(ValueError, match="'none' names no nodes"):
        PlaneSimulation([b], fixes=[Fix("b.none", "x")])
    with pytest.raises(ValueError, match="no boundary segment"):
        PlaneSimulation([b, other], contacts=[Contact("c.bottom", "b.corner")])


def test_contact_parameters_are_checked():
    with pytest.raises(ValueError, match="friction = -0.1"):
        Contact("a.bottom", "b.top", friction=-0.1)
    with pytest.raises(ValueError, match="stiffness"):
        Wall("w", ("a.bottom",), (0, 0), (0, 1), stiffness=-1.0)
    with pytest.raises(ValueError, match="normal"):
        Wall("w", ("a.bottom",), (0, 0), (0, 0))
    assert math.isclose(Wall("w", ("a.x",), (0, 0), (3, 4)).normal[1], 0.8)
