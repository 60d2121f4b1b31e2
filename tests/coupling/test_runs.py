"""coupling.runs: config hashing, cached/resumable runs, run_many error collection."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np
import pytest

from coupling.runs import (
    RunsFailed,
    config_hash,
    is_complete,
    result_status,
    run_cached,
    run_many,
)
from macro.results import read_results
from macro.scene import build_simulation, parse_scene, scene_to_toml

TINY = """
[run]
t_end = 6e-6
output_interval = 1e-6

[[body]]
name = "projectile"
length = 0.032
elements = 8
velocity = 52.0
material = "delrin_steel"

[[body]]
name = "plunger"
length = 0.0315
elements = 6
material = "steel_304"

[[body]]
name = "specimen"
length = 0.02
elements = 6
material = "nial_30_70"
fixed_end = "back"
record = ["pressure", "porosity"]
"""


@pytest.fixture(scope="module")
def tiny():
    return parse_scene(TINY)


def test_hash_ignores_layout_but_not_values(tiny):
    text = scene_to_toml(tiny)
    h = config_hash(text, {"rve": "ch"})
    # comments, blank lines and key order do not matter
    lines = text.splitlines()
    shuffled = "# a comment\n" + "\n".join(lines[:1] + lines[1:3][::-1] + lines[3:]) + "\n\n"
    assert config_hash(shuffled, {"rve": "ch"}) == h
    assert config_hash(text, {"rve": "ch"}) == h
    # a value, the law, or a float's last bit do
    assert config_hash(scene_to_toml(tiny.edit({'velocity': 52.000001})),
                       {"rve": "ch"}) != h
    assert config_hash(text, {"rve": "ch", "params": [1.0]}) != h
    assert config_hash(text, {"params": [1.0]}) != config_hash(text, {"params": [1.0 + 2e-16]})
    assert config_hash(text, {"params": np.array([1.0, 2.0])}) == \
        config_hash(text, {"params": [1.0, 2.0]})
    # implicit defaults hash like spelled-out ones (through the canonical text)
    explicit = TINY.replace('material = "steel_304"', 'material = "steel_304"\nviscosity = 0.1')
    assert config_hash(scene_to_toml(parse_scene(explicit)), None) == \
        config_hash(scene_to_toml(tiny), None)


def test_hash_refuses_nan_and_bad_text(tiny):
    with pytest.raises(ValueError, match="finite"):
        config_hash(scene_to_toml(tiny), {"params": [float("nan")]})
    with pytest.raises(ValueError, match="TOML"):
        config_hash("[run", None)


def test_run_cached_matches_direct_run_and_is_reused(tiny, tmp_path, monkeypatch):
    path = run_cached(tiny, tmp_path)
    assert is_complete(path)
    res = read_results(path)
    sim, _ = build_simulation(tiny)
    sim.run(tiny.run.t_end, tiny.run.output_interval)
    np.testing.assert_array_equal(res.bodies["specimen"].x[-1], sim.x[sim.body_nodes(2)])
    assert res.time[-1] == pytest.approx(tiny.run.t_end)
    # a second call does not run the solver
    from macro.bar import solver

    def boom(*a, **k):
        raise AssertionError("solver ran again")

    monkeypatch.setattr(solver.Simulation, "run", boom)
    assert run_cached(tiny, tmp_path) == path


def test_partial_file_is_recomputed(tiny, tmp_path):
    path = run_cached(tiny, tmp_path)
    with h5py.File(path, "r+") as f:  # as left by an interrupted run
        f.attrs["status"] = "interrupted at t = 3e-06 s"
    assert not is_complete(path)
    assert run_cached(tiny, tmp_path) == path
    assert is_complete(path)
    assert read_results(path).time.size == 7
    path.write_bytes(b"truncated")  # not even an HDF5 file
    assert result_status(path) is None
    assert is_complete(run_cached(tiny, tmp_path))


def test_failed_run_records_error_and_raises(tiny, tmp_path, monkeypatch):
    from macro.bar import solver

    original = solver.Simulation.advance_to

    def failing(self, t_stop):
        if t_stop > 2.5e-6:
            raise FloatingPointError(f"synthetic NaN at t = {self.t:.3g} s")
        return original(self, t_stop)

    monkeypatch.setattr(solver.Simulation, "advance_to", failing)
    with pytest.raises(FloatingPointError, match="synthetic"):
        run_cached(tiny, tmp_path)
    files = list(tmp_path.glob("*.h5"))
    assert len(files) == 1
    status = result_status(files[0])
    assert status.startswith("failed") and "synthetic" in status
    assert read_results(files[0]).time.size == 3  # frames 0, 1, 2 us were kept
    monkeypatch.setattr(solver.Simulation, "advance_to", original)
    assert is_complete(run_cached(tiny, tmp_path))  # the next call recomputes it


@pytest.mark.parametrize("executor", [None, "threads"])
def test_run_many_keeps_order_and_collects_errors(tiny, tmp_path, executor):
    good = [tiny.edit({'velocity': v}) for v in (40.0, 60.0)]
    bad = tiny.edit({'rve': 'no_such_law'})  # needs a resolver: ValueError
    scenes = [good[1], bad, good[0], good[1]]
    ex = ThreadPoolExecutor(2) if executor else None
    with pytest.raises(RunsFailed) as info:
        run_many(scenes, tmp_path, executor=ex)
    err = info.value
    assert [i for i, _ in err.errors] == [1]
    assert isinstance(err.errors[0][1], ValueError)
    assert err.paths[1] is None
    assert err.paths[0] == err.paths[3] != err.paths[2]
    v0 = [read_results(p).bodies["projectile"].v[0, 0] for p in (err.paths[0], err.paths[2])]
    assert v0 == [60.0, 40.0]
    paths = run_many(scenes, tmp_path, executor=ex, on_error="collect")
    assert paths == err.paths
    if ex:
        ex.shutdown()


def test_run_many_validates(tiny, tmp_path):
    with pytest.raises(ValueError, match="workers"):
        run_many([tiny], tmp_path, workers=0)
    with pytest.raises(ValueError, match="scenes"):
        run_many(["not a scene"], tmp_path)


def test_concurrent_same_scene_runs_once(tiny, tmp_path, monkeypatch):
    """Two callers of the same configuration: the second waits on the lock and reuses."""
    from macro.bar import solver

    calls = []
    original = solver.Simulation.run

    def counting(self, *a, **k):
        calls.append(1)
        return original(self, *a, **k)

    monkeypatch.setattr(solver.Simulation, "run", counting)
    scene = tiny.edit({'velocity': 45.0})
    with ThreadPoolExecutor(2) as ex:
        paths = list(ex.map(lambda _: run_cached(scene, tmp_path), range(2)))
    assert paths[0] == paths[1] and is_complete(paths[0])
    assert len(calls) == 1


def test_run_name_holds_the_code_version(tiny, tmp_path, monkeypatch):
    """Same code: same path (and reuse); another macro fingerprint: another path, and
    the result file records the fingerprint it was made with."""
    from coupling import runs
    from coupling.runs import cached_path, code_version, run_hash
    from macro import results

    here = cached_path(tiny, tmp_path)
    assert cached_path(tiny, tmp_path) == here
    text = scene_to_toml(tiny)
    law_info = build_simulation(tiny)[1]
    assert here.stem == run_hash(text, law_info)
    assert here.stem != config_hash(text, law_info)  # the code is in the key
    assert code_version().endswith("+" + results.code_fingerprint())
    path = run_cached(tiny, tmp_path)
    assert path == here
    assert read_results(path).code_sha256 == results.code_fingerprint()

    monkeypatch.setattr(results, "code_fingerprint", lambda: "0" * 64)
    other = cached_path(tiny, tmp_path)
    assert other != here and other.parent == here.parent
    assert not is_complete(other)  # the cached run of the other code is not reused
    monkeypatch.setattr(runs, "code_version", lambda: "0.0.0+" + "1" * 64)
    assert cached_path(tiny, tmp_path) not in (here, other)


def test_config_hash_code_argument(tiny):
    text = scene_to_toml(tiny)
    assert config_hash(text, None, code="a") == config_hash(text, None, code="a")
    assert config_hash(text, None, code="a") != config_hash(text, None, code="b")
    assert config_hash(text, None, code="a") != config_hash(text, None)
    with pytest.raises(ValueError, match="code"):
        config_hash(text, None, code="")
