"""The NumPy reference twin (macro.plane.reference) equals the numba kernels on small
meshes: every material kind, plane strain and axisymmetric, with a piston, rollers, a
rigid wall with friction and a node-to-segment contact with friction."""

import numpy as np
import pytest

from macro.material.build import material_point
from macro.material.library import get_material
from macro.material.porosity.params import PorositySolver
from macro.plane.bodies import Body
from macro.plane.boundary import Drive, Fix, Wall, velocity_table
from macro.plane.contact import Contact
from macro.plane.mesh import rectangle_mesh
from macro.plane.solver import PlaneSimulation

POINTS = {
    "elastic": material_point(get_material("delrin_steel")),
    "mie_gruneisen": material_point(get_material("steel_304")),
    "j2_metal": material_point(get_material("copper_kamoulakos")),
    "porous": material_point(get_material("nial_30_70"), heating="all",
                             solver=PorositySolver("table")),
}


def _scene(point, geometry, backend):
    striker = Body("a", rectangle_mesh((0.0005, 0.0041), (0.003, 0.002), (3, 2)),
                   material_point(get_material("steel_304")), velocity=(2.0, -120.0))
    target = Body("b", rectangle_mesh((0.0, 0.0), (0.004, 0.004), (4, 4)), point,
                  hourglass_viscosity=0.05)
    push = velocity_table([0.0, 1e-6, 1.0], [0.0, 30.0, 30.0])
    return PlaneSimulation(
        [striker, target], geometry=geometry,
        fixes=[Fix("b.left", "x")] if geometry == "plane_strain" else [],
        drives=[Drive("b.right", "x", push)] if geometry == "plane_strain" else [],
        walls=[Wall("floor", ("b.bottom",), (0.0, 2e-6), (0.0, 1.0), friction=0.2)],
        contacts=[Contact("a.bottom", "b.top", friction=0.1)], backend=backend)


@pytest.mark.filterwarnings("ignore:body 'a'. hourglass energy")  # the coarse striker
@pytest.mark.parametrize("geometry", ["plane_strain", "axisymmetric"])
@pytest.mark.parametrize("name", list(POINTS))
def test_numba_kernels_equal_the_numpy_twin(name, geometry):
    sims = [_scene(POINTS[name], geometry, be) for be in ("numba", "reference")]
    for s in sims:
        s.run(1.6e-6, 0.4e-6)
    a, b = sims
    assert a.steps == b.steps
    scale = np.abs(a.nodes.x).max()
    assert np.max(np.abs(a.nodes.x - b.nodes.x)) <= 1e-12 * scale
    assert np.allclose(a.nodes.v, b.nodes.v, rtol=1e-8, atol=1e-9 * np.abs(a.nodes.v).max())
    s_scale = np.abs(a.elements.sig).max()
    assert np.max(np.abs(a.elements.sig - b.elements.sig)) <= 1e-7 * s_scale
    assert np.allclose(a.elements.state, b.elements.state, rtol=1e-6, atol=1e-12)
    ea, eb = a.energies(), b.energies()
    for k in ("kinetic", "internal", "hourglass", "contact", "boundary_work"):
        assert ea[k] == pytest.approx(eb[k], rel=1e-7, abs=1e-9 * abs(ea["internal"]))
    assert a.contact_table.closed[0] == 1 and a.wall_table.closed[0] == 1
