"""The specimen's energy balance in the bar solver (Simulation.body_energy_balance and the
result files' energy/<body>/* datasets): the heat it books equals the work of its
stresses minus its recoverable elastic energy (docs/model/thermal.md)."""

import numpy as np
import pytest

from macro.results import ResultsWriter, read_results
from macro.scene import build_simulation, paper_scene

COARSE = {"body.projectile.elements": 80, "body.plunger.elements": 16,
          "body.specimen.elements": 50}


def _balance(sim):
    e = sim.energies()
    return e["specimen/internal"], e["specimen/stored"], e["specimen/heat"]


@pytest.mark.jit
@pytest.mark.parametrize(("velocity", "low_pressure"),
                         [(52.0, "paper"), (130.0, "paper"), (52.0, "pores")])
def test_heat_is_internal_minus_stored_energy_within_2_percent(velocity, low_pressure):
    scene = paper_scene(COARSE, velocity=velocity).edit(low_pressure=low_pressure)
    sim, _ = build_simulation(scene)
    residuals = []
    for t in np.arange(25.0, 151.0, 25.0) * 1e-6:
        sim.advance_to(t)
        internal, stored, heat = _balance(sim)
        residuals.append((internal - stored - heat) / internal)
    assert heat > 0.5 * internal  # most of the work is dissipated by the end
    assert max(abs(r) for r in residuals) < 0.02


@pytest.mark.jit
def test_relaxed_constraint_leaks_the_lateral_work():
    """With beta_c > 0 the material also works against the implied lateral surroundings
    (F22 = 1 - beta_c D grows while sigma_22 < 0), which the axial work does not book:
    heat + stored falls short of the axial internal work by about beta_c F11/F22 of it."""
    sim, _ = build_simulation(paper_scene(COARSE, velocity=130.0, beta_c=0.375))
    sim.advance_to(150e-6)
    internal, stored, heat = _balance(sim)
    r = (internal - stored - heat) / internal
    assert 0.05 < r < 0.3


@pytest.mark.jit
def test_result_file_records_the_specimen_energy_balance(tmp_path):
    scene = paper_scene(COARSE, velocity=52.0, t_end=20e-6, output_interval=5e-6)
    sim, _ = build_simulation(scene)
    path = tmp_path / "run.h5"
    with ResultsWriter(path, sim, scene.text) as w:
        sim.run(scene.run.t_end, scene.run.output_interval, writer=w)
    res = read_results(path)
    for key in ("internal", "stored", "heat"):
        assert res.energy[f"specimen/{key}"].shape == res.time.shape
    internal, stored, heat = _balance(sim)
    assert res.energy["specimen/heat"][-1] == pytest.approx(heat)
    assert res.energy["specimen/internal"][-1] == pytest.approx(internal)
    assert "projectile/heat" not in res.energy  # only bodies that book heat
