"""Energy bookkeeping of the 2D solver: kinetic + internal + hourglass + contact - boundary
work stays within 1 % of the input energy (initial kinetic energy plus the work the
prescribed boundaries did), over runs with a piston (boundary work), a rigid wall with
plastic flow and hourglass control, and a porous specimen compacted by a piston.
"""

import numpy as np
import pytest

from macro.material.build import material_point
from macro.material.library import ElasticMaterial, get_material
from macro.material.porosity.params import PorositySolver
from macro.plane.bodies import Body
from macro.plane.boundary import Drive, Fix, Wall, constant_velocity
from macro.plane.mesh import rectangle_mesh
from macro.plane.solver import PlaneSimulation

DELRIN = get_material("delrin_steel")


def _worst_drift(sim, t_end, frames=60):
    """max |total(t) - total(0)| / input over the frames, input = initial kinetic energy +
    the largest |boundary work|."""
    e0 = sim.energies()
    totals, work = [], []
    for t in np.linspace(0.0, t_end, frames)[1:]:
        sim.advance_to(t)
        e = sim.energies()
        totals.append(e["total"])
        work.append(abs(e["boundary_work"]))
    scale = e0["kinetic"] + max(work)
    return np.max(np.abs(np.array(totals) - e0["total"])) / scale, sim


def test_piston_into_an_elastic_block_balances_the_boundary_work():
    sim = PlaneSimulation([Body("s", rectangle_mesh((0, 0), (0.01, 0.02), (8, 16)),
                                material_point(DELRIN))],
                          fixes=[Fix("s.left", "x"), Fix("s.right", "x"), Fix("s.bottom", "y")],
                          drives=[Drive("s.top", "y", constant_velocity(-5.0))])
    drift, sim = _worst_drift(sim, 20e-6)
    assert drift < 0.01
    assert sim.energies()["boundary_work"] > 0.0


def test_plastic_bar_on_a_rigid_wall_conserves_energy_with_hourglass_counted():
    cu = get_material("copper_kamoulakos")
    bar = Body("bar", rectangle_mesh((0, 1e-7), (3.2e-3, 10e-3), (4, 12)), material_point(cu),
               velocity=(0.0, -200.0), viscosity=0.0)
    sim = PlaneSimulation([bar], geometry="axisymmetric",
                          walls=[Wall("anvil", ("bar.bottom", "bar.right"), (0, 0), (0, 1))])
    drift, sim = _worst_drift(sim, 20e-6)
    e = sim.energies()
    assert drift < 0.01
    assert e["internal"] > 0.9 * (e["internal"] + e["kinetic"]) * 0.5  # mostly plastic work
    assert sim.field(0, "plastic_strain").max() > 0.3


def test_porous_specimen_under_a_piston_conserves_energy():
    nial = get_material("nial_30_70")
    pt = material_point(nial, heating="all", solver=PorositySolver("table"))
    sim = PlaneSimulation([Body("s", rectangle_mesh((0, 0), (0.004, 0.01), (4, 20)), pt)],
                          fixes=[Fix("s.left", "x"), Fix("s.right", "x"), Fix("s.bottom", "y")],
                          drives=[Drive("s.top", "y", constant_velocity(-150.0))])
    drift, sim = _worst_drift(sim, 20e-6)
    assert drift < 0.01
    assert sim.field(0, "porosity").min() < 0.1  # compacted (crush starts at ~250 MPa)


@pytest.mark.parametrize("geometry", ["plane_strain", "axisymmetric"])
def test_free_flight_conserves_energy_and_momentum_exactly(geometry):
    el = ElasticMaterial(name="e", rho=2000.0, E=10e9, nu=0.25)
    b = Body("b", rectangle_mesh((0.001, 0), (0.004, 0.004), (4, 4)), material_point(el),
             velocity=(0.0, 3.0))
    sim = PlaneSimulation([b], geometry=geometry)
    e0 = sim.energies()
    sim.run(5e-6, 1e-6)
    e = sim.energies()
    assert e["total"] == pytest.approx(e0["total"], rel=1e-12)
    assert e["momentum"][1] == pytest.approx(e0["momentum"][1], rel=1e-12)
