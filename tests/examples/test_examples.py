"""Each example script runs and asserts its physical number against an independent value."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(relpath):
    path = EXAMPLES / relpath
    spec = importlib.util.spec_from_file_location(path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_hugoniot_specimen():
    p = load("hugoniot_specimen.py").main()
    # Eq. 27 by hand from Table 1: (2/3)(307.2 MPa) ln(10/3)
    assert p == pytest.approx(2.0 / 3.0 * 307.2e6 * math.log(10.0 / 3.0), rel=1e-12)


def test_elastic_bars():
    mod = load("elastic_bars.py")
    sigma = mod.main(v=2.0)
    c = math.sqrt(21.6e9 * 0.55 / (1.45 * 0.1) / 1932.0)
    assert sigma == pytest.approx(0.5 * 1932.0 * c * 2.0, rel=0.01)


def test_bcc_compression():
    p = load("bcc_compression.py").main(alpha=1.35)
    assert p > 0.0


def test_impact_52():
    e_end = load("impact_52.py").main()
    assert e_end == pytest.approx(1.0, abs=0.01)


def test_paper_plan_scenes_are_distinct_runs():
    """The paper plan: every (law, beta_c, velocity, sigma_0) is its own cached run, and
    each scene carries its key's values."""
    from coupling.paper_plan import QUICK, RunKey, run_plan
    from coupling.runs import config_hash

    plan = run_plan(QUICK, {"ch": "ch"})
    assert RunKey("ch", 0.0, 52.0, 90e6) in plan and RunKey("ch", 0.375, 130.0, 90e6) in plan
    assert len({config_hash(s.text, None) for s in plan.values()}) == len(plan)
    for k, sc in plan.items():
        assert sc.bodies[0].velocity == k.velocity
        assert sc.body("specimen").beta_c == k.beta_c
        assert sc.body("specimen").material_obj.sigma_0 == k.sigma_0


def test_paper_plan_low_pressure_option_reaches_every_specimen_and_changes_the_hash():
    import dataclasses

    from coupling.paper_plan import QUICK, run_plan
    from coupling.runs import config_hash

    base = run_plan(QUICK, {"ch": "ch"})
    pores = run_plan(dataclasses.replace(QUICK, low_pressure="pores"), {"ch": "ch"})
    assert base.keys() == pores.keys()
    for k in base:
        assert base[k].body("specimen").low_pressure == "paper"
        assert pores[k].body("specimen").low_pressure == "pores"
        assert config_hash(base[k].text, None) != config_hash(pores[k].text, None)


def test_paper_figures_end_to_end_and_cached(tmp_path, monkeypatch):
    """figures.py --quick on 25 us runs: every CH figure drawn, energy conserved at the
    start of Fig. 19; then all runs are cached."""
    import json

    from coupling.paper_plan import QUICK, run_plan
    from macro.bar import solver

    mod = load("paper/figures.py")
    assert mod.main(["--out", str(tmp_path), "--quick", "--t-end-us", "25"]) == 0
    for fig in ("18", "19", "20", "21", "22", "24", "25", "26", "27", "31", "35", "36",
                "37", "38", "39", "40", "41"):
        assert (tmp_path / "figures" / f"fig_{fig}.png").stat().st_size > 5000
    nums = json.loads((tmp_path / "numbers.json").read_text())
    assert nums["19"]["total_start"] == pytest.approx(1.0)

    def boom(*a, **k):
        raise AssertionError("solver ran again")

    monkeypatch.setattr(solver.Simulation, "run", boom)
    import dataclasses

    from coupling.runs import run_many

    cfg = dataclasses.replace(QUICK, t_end=25e-6, output_interval=min(0.5e-6, 2.5e-6))
    scenes = list(run_plan(cfg, {"ch": "ch"}).values())
    paths = run_many(scenes, tmp_path / "runs")
    assert len(set(paths)) == len(scenes)
