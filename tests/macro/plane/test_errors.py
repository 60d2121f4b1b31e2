"""Bad input and failures of the 2D solver: clear errors or warnings, never a silent NaN.

Claims: a fixed step above the stable one is refused before the run; a material that
fails (Mie-Gruneisen beyond its Hugoniot pole) stops the run naming body, element, time
and cause; an hourglass-dominated body gets a warning; an interrupted run keeps its
frames and says where it stopped; a body without a mesh is refused.
"""

import numpy as np
import pytest

from macro.material.build import material_point
from macro.material.library import get_material
from macro.plane.bodies import Body
from macro.plane.boundary import Drive, Fix, constant_velocity
from macro.plane.mesh import rectangle_mesh
from macro.plane.results import PlaneResultsWriter, read_plane_results
from macro.plane.solver import PlaneSimulation

STEEL = material_point(get_material("steel_304"))


def _block(**kw):
    return Body("b", rectangle_mesh((0, 0), (0.004, 0.004), (4, 4)), STEEL, **kw)


def test_a_fixed_step_above_the_stable_step_is_refused():
    with pytest.raises(ValueError, match="above the stable time step"):
        PlaneSimulation([_block()], dt=1e-6)


def test_a_failing_material_stops_the_run_naming_element_time_and_cause():
    # uniaxial compression to J < 1 - 1/s = 0.33: beyond the Hugoniot pole of steel
    sim = PlaneSimulation([_block()], fixes=[Fix("b.left", "x"), Fix("b.right", "x"),
                                             Fix("b.bottom", "y")],
                          drives=[Drive("b.top", "y", constant_velocity(-3000.0))])
    with pytest.raises(FloatingPointError,
                       match=r"time step collapsed .* at t = .* s \(step \d+\), set by element "
                             r"\d+ \(column \d, row \d\) of body 'b' \(J = 0.3"):
        sim.run(2e-6, 1e-7)
    assert np.all(np.isfinite(sim.nodes.x))


def test_hourglass_dominated_body_gets_a_warning():
    sim = PlaneSimulation([_block(hourglass=0.05, viscosity=0.0, bulk_viscosity=(0.0, 0.0))])
    m = sim.bodies[0].mesh
    i, j = np.divmod(np.arange(m.nodes), 5)
    sim.nodes.v[:, 0] = 1.0 * (-1.0) ** (i + j)  # the checkerboard (hourglass) mode
    with pytest.warns(RuntimeWarning, match="hourglass energy .* of its internal energy"):
        sim.run(1e-6, 0.5e-6)


def test_an_interrupted_run_keeps_its_frames(tmp_path):
    sim = PlaneSimulation([_block(velocity=(0.0, -1.0))])

    class Stop:
        calls = 0

        def update(self, dt):
            self.calls += 1
            if self.calls == 3:
                raise KeyboardInterrupt

    path = tmp_path / "stopped.h5"
    with pytest.raises(KeyboardInterrupt):
        with PlaneResultsWriter(path, sim) as w:
            sim.run(1e-6, 0.1e-6, writer=w, progress=Stop())
    res = read_plane_results(path)
    assert res.status.startswith("interrupted at t = 3e-07")
    assert res.time.size == 4


def test_a_body_without_a_mesh_is_refused():
    with pytest.raises(ValueError, match="is not meshed"):
        Body("b", None, STEEL)
