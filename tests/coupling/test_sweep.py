"""coupling.sweep and `rve sweep`: scene changes, specs, a 2-worker process-pool grid,
resume (nothing resubmitted, files untouched), failed cases recorded, CLI."""

from __future__ import annotations

import csv
import os
from concurrent.futures import Executor, Future

import h5py
import numpy as np
import pytest

from coupling.cli import main
from coupling.runs import is_complete, run_cached
from coupling.sweep import (
    apply_changes,
    expand_grid,
    load_spec,
    make_spec,
    parse_grid_option,
    run_sweep,
)
from macro.scene import packaged_scene_text, parse_scene

# coarse meshes, 20 us: well under a second of solver time per case
FIXED = {"t_end": 20e-6, "output_interval": 1e-6, "body.projectile.elements": 16,
         "body.plunger.elements": 4, "elements": 10}
GRID = {"velocity": [52.0, 130.0], "beta_c": [0.0, 0.375]}


@pytest.fixture(scope="module")
def paper():
    return parse_scene(packaged_scene_text("paper"))


class CountingExecutor(Executor):
    """Runs every submitted call inline and counts them."""

    def __init__(self):
        self.calls = 0

    def submit(self, fn, /, *args, **kwargs):
        self.calls += 1
        fut = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except Exception as exc:  # noqa: BLE001 - handed over through the future
            fut.set_exception(exc)
        return fut


def h5_arrays(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda k, v: out.__setitem__(k, v[()]) if isinstance(v, h5py.Dataset)
                     else None)
    return out


# ------------------------------------------------------------------ scene changes


def test_changes_reach_the_right_keys(paper):
    s = apply_changes(paper, {"velocity": 52, "beta_c": 0.375, "sigma_0": 80e6,
                              "body.plunger.elements": 7, "run.dt_safety": 0.5,
                              "body.specimen.tmd": 0.75, "law": "ch_full"})
    assert s.body("projectile").velocity == 52.0
    spec = s.body("specimen")
    assert spec.beta_c == 0.375 and spec.rve == "ch_full"
    assert spec.material_obj.sigma_0 == 80e6
    assert spec.material_obj.tmd == 0.75
    assert s.body("plunger").elements == 7
    assert s.run.dt_safety == 0.5
    # untouched keys keep the base's values
    assert s.body("plunger").velocity == paper.body("plunger").velocity
    assert s.run.t_end == paper.run.t_end


def test_mesh_factor_then_explicit_elements(paper):
    s = apply_changes(paper, {"mesh": 0.5, "elements": 30})
    for name in ("projectile", "plunger"):
        assert s.body(name).elements == round(paper.body(name).elements * 0.5)
    assert s.body("specimen").elements == 30


def test_t_end_shorter_than_output_interval_is_clamped(paper):
    s = apply_changes(paper, {"t_end": 0.2e-6})
    assert s.run.output_interval == 0.2e-6


@pytest.mark.parametrize("key, value, needle", [
    ("speed", 52.0, "'speed'"),
    ("run.tend", 1e-5, "'tend'"),
    ("body.anvil.elements", 3, "'anvil'"),
    ("body.specimen.colour", 1.0, "'colour'"),
    ("velocity", "fast", "velocity"),
    ("beta_c", 1.5, "beta_c"),
    ("elements", 2.5, "elements"),
])
def test_bad_keys_and_values_name_the_key(paper, key, value, needle):
    with pytest.raises(ValueError, match=needle):
        apply_changes(paper, {key: value})


def test_spec_file_grid_cases_and_cli_override(tmp_path):
    (tmp_path / "spec.toml").write_text("""
[sweep]
base = "paper"
[sweep.grid]
velocity = [52, 101, 130]
beta_c = [0.0, 0.375]
[sweep.set]
t_end = 1e-5
[[case]]
velocity = 139
sigma_0 = 80e6
""")
    spec = load_spec(tmp_path / "spec.toml")
    assert len(spec.cases) == 3 * 2 + 1
    assert spec.cases[0] == {"velocity": 52, "beta_c": 0.0, "t_end": 1e-5}
    assert spec.cases[1]["beta_c"] == 0.375  # the last key varies fastest
    assert spec.cases[-1] == {"velocity": 139, "sigma_0": 80e6, "t_end": 1e-5}
    spec2 = load_spec(tmp_path / "spec.toml", grid={"velocity": [52]}, fixed={"t_end": 2e-5})
    assert len(spec2.cases) == 2 + 1 and spec2.cases[0]["t_end"] == 2e-5
    (tmp_path / "bad.toml").write_text("[sweep]\nbse = 'paper'\n")
    with pytest.raises(ValueError, match="bse"):
        load_spec(tmp_path / "bad.toml")


def test_grid_option_parsing():
    assert parse_grid_option("velocity=52,101,130") == ("velocity", [52, 101, 130])
    assert parse_grid_option("law=ch,ch_full") == ("law", ["ch", "ch_full"])
    assert parse_grid_option("beta_c=0,0.375")[1] == [0, 0.375]
    assert len(expand_grid({"a": [1, 2], "b": [3, 4, 5]})) == 6
    with pytest.raises(ValueError, match="KEY="):
        parse_grid_option("velocity")


# ------------------------------------------------------------------ running


@pytest.fixture(scope="module")
def pool_sweep(tmp_path_factory):
    """The 2 x 2 grid on a 2-worker spawn process pool."""
    out = tmp_path_factory.mktemp("sweep")
    table = run_sweep(make_spec(grid=GRID, fixed=FIXED), out, workers=2)
    return out, table


def test_pool_grid_completes_with_physical_outcomes(pool_sweep):
    out, table = pool_sweep
    assert [r["status"] for r in table.rows] == ["complete"] * 4
    d = {(r["velocity"], r["beta_c"]): r for r in table.rows}
    for beta in (0.0, 0.375):
        # a faster projectile pushes the interface further within the same time
        assert (d[(130.0, beta)]["max_plunger_displacement_m"]
                > d[(52.0, beta)]["max_plunger_displacement_m"] > 0)
        assert d[(130.0, beta)]["peak_pressure_Pa"] > d[(52.0, beta)]["peak_pressure_Pa"]
    for v in (52.0, 130.0):
        # relaxing the lateral constraint lowers the peak pressure (Section 5.2)
        assert d[(v, 0.375)]["peak_pressure_Pa"] < d[(v, 0.0)]["peak_pressure_Pa"]
    rows = list(csv.DictReader((out / "summary.csv").open()))
    assert len(rows) == 4 and rows[0]["status"] == "complete"
    assert float(rows[3]["max_plunger_displacement_m"]) == \
        table.rows[3]["max_plunger_displacement_m"]
    md = (out / "summary.md").read_text()
    assert md.count("| complete |") == 4


def test_pool_result_equals_an_inline_run_bit_for_bit(pool_sweep, paper, tmp_path):
    out, table = pool_sweep
    row = table.rows[2]
    scene = apply_changes(paper, {"velocity": row["velocity"], "beta_c": row["beta_c"],
                                  **FIXED})
    inline = run_cached(scene, tmp_path)
    assert inline.name == os.path.basename(row["result"])  # same configuration hash
    a, b = h5_arrays(row["result"]), h5_arrays(inline)
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_rerun_submits_nothing_and_touches_no_file(pool_sweep):
    out, table = pool_sweep
    files = sorted((out / "runs").glob("*.h5"))
    assert len(files) == 4
    before = {p: os.stat(p).st_mtime_ns for p in files}
    ex = CountingExecutor()
    again = run_sweep(make_spec(grid=GRID, fixed=FIXED), out, executor=ex)
    assert ex.calls == 0
    assert (again.ran, again.reused) == (0, 4)
    assert {p: os.stat(p).st_mtime_ns for p in files} == before
    assert sorted((out / "runs").glob("*.h5")) == files
    for r1, r2 in zip(table.rows, again.rows, strict=True):
        assert r1["max_plunger_displacement_m"] == r2["max_plunger_displacement_m"]


def test_partial_file_is_recomputed(pool_sweep, tmp_path):
    """An interrupted case (status not complete) runs again; the finished ones do not."""
    out, table = pool_sweep
    spec = make_spec(grid={"velocity": [52.0, 130.0]}, fixed=FIXED)
    first = run_sweep(spec, tmp_path, executor=CountingExecutor())
    victim = first.rows[1]["result"]
    with h5py.File(victim, "a") as f:
        f.attrs["status"] = "interrupted at t = 1e-05 s"
    assert not is_complete(victim)
    ex = CountingExecutor()
    second = run_sweep(spec, tmp_path, executor=ex)
    assert ex.calls == 1
    assert [r["status"] for r in second.rows] == ["complete", "complete"]


class FlakyExecutor(CountingExecutor):
    """Inline, but the call number ``bad`` fails as a lost worker would."""

    def __init__(self, bad):
        super().__init__()
        self.bad = bad

    def submit(self, fn, /, *args, **kwargs):
        if self.calls + 1 == self.bad:
            self.calls += 1
            fut = Future()
            fut.set_exception(RuntimeError("worker lost"))
            return fut
        return super().submit(fn, *args, **kwargs)


def test_failed_cases_are_recorded_and_the_others_finish(tmp_path):
    # case 1: a fixed time step far above the stable one (refused when the simulation is
    # built); case 2: its worker dies (the executor's future fails)
    spec = make_spec(cases=[{"velocity": 52.0}, {"velocity": 80.0, "run.dt": 1e-3},
                            {"velocity": 100.0}, {"velocity": 130.0}], fixed=FIXED)
    ex = FlakyExecutor(bad=2)
    table = run_sweep(spec, tmp_path, executor=ex)
    assert ex.calls == 3  # case 1 never reaches the executor
    st = [r["status"] for r in table.rows]
    assert st == ["complete", "failed", "failed", "complete"]
    assert "stable time step" in table.rows[1]["error"]
    assert "worker lost" in table.rows[2]["error"]
    assert table.rows[2]["max_plunger_displacement_m"] is None
    assert (tmp_path / "summary.md").read_text().count("failed") == 2
    assert len(list((tmp_path / "runs").glob("*.error.json"))) == 2
    ex2 = CountingExecutor()
    again = run_sweep(spec, tmp_path, executor=ex2)
    assert ex2.calls == 1  # only the lost case is retried (case 1 fails again at build)
    assert [r["status"] for r in again.rows] == ["complete", "failed", "complete", "complete"]
    assert len(list((tmp_path / "runs").glob("*.error.json"))) == 1


# ------------------------------------------------------------------ CLI


def test_cli_sweep_and_errors(tmp_path, capsys):
    args = ["sweep", "--grid", "velocity=52,130"]
    for k, v in FIXED.items():
        args += ["--set", f"{k}={v}"]
    assert main(args + ["--out", str(tmp_path)]) == 0
    rows = list(csv.DictReader((tmp_path / "summary.csv").open()))
    assert [float(r["velocity"]) for r in rows] == [52.0, 130.0]
    assert "2 of 2 cases complete (2 ran, 0 reused from the cache)" in capsys.readouterr().out
    assert main(args + ["--out", str(tmp_path)]) == 0
    assert "(0 ran, 2 reused from the cache)" in capsys.readouterr().out
    assert main(["sweep", "--grid", "speed=1,2", "--out", str(tmp_path)]) == 2
    assert "'speed'" in capsys.readouterr().err
    assert main(["sweep", "--grid", "velocity=52", *args[3:], "--set", "run.dt=1e-3",
                 "--out", str(tmp_path / "f")]) == 1
    assert "failed" in capsys.readouterr().out
