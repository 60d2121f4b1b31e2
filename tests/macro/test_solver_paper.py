"""The paper's three-body scene (coarsened meshes): energy bookkeeping and compaction."""

import numpy as np
import pytest

from macro.scene import build_simulation, paper_scene


def _coarse_paper(**changes):
    return paper_scene({"body.projectile.elements": 80, "body.plunger.elements": 16,
                        "body.specimen.elements": 50, **changes})


@pytest.mark.parametrize("beta_c", [0.0, 0.375])
def test_total_energy_conserved_over_the_130_m_s_run(beta_c):
    """kinetic + internal (elastic, plastic, pore-collapse and viscous work) + contact
    stays within 1 % of the input energy over the whole 150 us (the small drift is the
    penalty contact's time-discretisation error: it falls as dt^2, docs/model/solver.md)."""
    sim, _ = build_simulation(_coarse_paper(beta_c=beta_c))
    e0 = sim.energies()
    assert e0["kinetic"] == pytest.approx(0.5 * 1932.0 * 0.32 * 130.0 ** 2)
    totals, internal = [], []
    for t in np.linspace(5e-6, 150e-6, 30):
        sim.advance_to(t)
        e = sim.energies()
        totals.append(e["total"])
        internal.append(e["internal"])
    assert np.max(np.abs(np.array(totals) / e0["total"] - 1.0)) < 0.01
    assert max(internal) > 0.5 * e0["total"]  # most of the input energy is absorbed


def test_full_compaction_at_130_m_s_and_partial_at_52_m_s():
    """Section 4.2 / Fig. 26: the specimen is fully compacted at 130 m/s, not at 52 m/s."""
    final = {}
    for v in (52.0, 130.0):
        sim, _ = build_simulation(_coarse_paper(velocity=v))
        sim.advance_to(150e-6)
        final[v] = float(np.mean(sim.field(2, "porosity")))
    assert final[130.0] < 0.01
    assert final[52.0] > 0.05
