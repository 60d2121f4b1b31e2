"""Smoke run of benchmarks/tradeoffs*.py at minimal sizes: each knob's error falls
under refinement (no timing assertions), and the table tooling round-trips."""

import numpy as np
import pytest

from benchmarks import tradeoffs as tr
from benchmarks import tradeoffs_macro as tm
from benchmarks import tradeoffs_micro as tu

T_END = 50e-6  # s: the compaction wave has entered the specimen (it arrives at ~35 us)
COARSE = {"projectile": 80, "plunger": 16}


def _history(n_spec, t_end=T_END, **kw):
    scene = tm.paper_scene_for(elements=dict(COARSE, specimen=n_spec), t_end=t_end,
                               interval=1e-6, **kw)
    return tm.run_history(scene)


def test_convergence_order_of_a_power_law_is_its_exponent():
    h = np.array([0.1, 0.05, 0.025, 0.0125])
    assert tm.convergence_order(h, 3.0 * h**2) == pytest.approx(2.0, abs=1e-12)


def test_specimen_mesh_error_falls_with_refinement():
    ref = _history(160)
    e = [tm.history_errors(_history(n), ref) for n in (20, 40)]
    assert e[1]["err_u"] < e[0]["err_u"]
    assert e[1]["err_phi"] < e[0]["err_phi"]
    assert 0.0 < ref.mean_porosity[-1] < ref.mean_porosity[0]  # compaction under way


def test_porosity_table_error_falls_with_knots():
    # 60 us: elements beyond the linear low-pressure branch (J < J*), where tables act
    ref = _history(40, 60e-6, porosity_solver="solve")
    e16 = tm.history_errors(_history(40, 60e-6, porosity_solver="table", n_table=16), ref)
    e512 = tm.history_errors(_history(40, 60e-6, porosity_solver="table", n_table=512), ref)
    assert e16["err_phi"] > 0.0
    assert e512["err_phi"] < e16["err_phi"]
    assert e512["err_u"] < e16["err_u"]


def test_table_size_reaches_the_specimen_through_the_scene_key():
    from macro.scene import build_simulation

    sizes = []
    for n in (16, 1024):
        scene = tm.paper_scene_for(elements=dict(COARSE, specimen=4), porosity_solver="table",
                                   n_table=n)
        assert scene.body("specimen").n_table == n
        sim, _ = build_simulation(scene)
        sizes.append(sim.bodies[-1].params.size)
    # tables of p(J), alpha(J): per knot one J and 4 + 4 cubic coefficients
    assert abs((sizes[1] - sizes[0]) - 9 * (1024 - 16)) <= 9 * 4


def test_bcc_law_fit_error_falls_with_order_and_nodes():
    rows, _ = tm.law_fit_study(cases=(("chebyshev", 4), ("chebyshev", 8), ("table", 11),
                                      ("table", 41)), steps=40)
    err = {r["label"]: r["err_max"] for r in rows}
    assert err["chebyshev 8"] < err["chebyshev 4"]
    assert err["table 41"] < err["table 11"]


def test_perfect_lattice_dem_equals_closed_form():
    rows = tu.perfect_size_study(cells=(1, 2), steps=3)
    assert all(r["err_p"] < 1e-10 for r in rows)


def test_relaxation_tolerance_error_falls():
    rows = tu.tolerance_study(tols=(1e-2, 1e-4), reference=1e-7, cells=2, steps=3)
    assert rows[1]["err_p"] < rows[0]["err_p"]
    assert rows[-1]["err_p"] == 0.0


def test_replace_block_keeps_text_and_replaces_once():
    text = "# T\n\nprose\n"
    once = tr.replace_block(text, "mesh", "| a |\n| --- |\n| 1 |")
    twice = tr.replace_block(once, "mesh", "| a |\n| --- |\n| 2 |")
    assert "prose" in twice and "| 2 |" in twice and "| 1 |" not in twice
    assert twice.count("<!-- table:mesh -->") == 1
    row = tr.md_table([{"x": 1.5e-7, "y": "s"}], [("x", "X"), ("y", "Y")])
    assert row.splitlines()[2] == "| 1.50e-07 | s |"
