"""Workflows that chain micro -> fit -> macro: derive a law, compare laws on impact runs.

* :func:`derive_law` (recipe -> packing -> DEM compression -> fit -> law file with
  provenance);
* :func:`compare` (several laws x velocities on the paper's scene through
  :func:`coupling.runs.run_many`) -> :class:`ComparisonTable` of scalar outcomes per run
  (:func:`run_outcomes`), written as Markdown and CSV.

Wall times: :class:`TimingExecutor` wraps any ``concurrent.futures.Executor`` (or runs
inline) and writes ``<hash>.wall.json`` beside each result file it actually (re)computed,
so a cached run keeps the wall time of the run that made it.
"""

from __future__ import annotations

import json
import math
import os
import time
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from coupling.sweep import OUTCOME_COLUMNS, csv_text, write_table

PAPER_VELOCITIES = (52.0, 101.0, 112.0, 130.0, 139.0)
"""Impact velocities of the paper's gas-gun tests [m/s] (Section 4)."""

COMPACTION_TOL = 1e-3
"""The specimen counts as fully compacted when its mean alpha <= 1 + this."""


# ------------------------------------------------------------------ derive a law


def derive_law(recipe, out=None):
    """(law, curve, report): compress the recipe's packing (coupling.resolve recipe keys),
    fit it (coupling.fit.fit_law) and, with ``out`` (a .json path), write the law file
    and the curve beside it (``out`` with suffix .csv). The law keeps its own alpha0 (the
    lattice's); :func:`coupling.resolve.resolve_law` maps it onto a specimen."""
    from coupling.resolve import compress_recipe, fit_recipe_curve, normalise_recipe

    r = normalise_recipe(recipe)
    curve = compress_recipe(r)
    law, report = fit_recipe_curve(r, curve)
    if out is not None:
        out = Path(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        law.save(out)
        curve.to_csv(out.with_suffix(".csv"))
    return law, curve, report


# ------------------------------------------------------------------ scenes


def paper_scene(velocity=130.0, beta_c=0.0, rve="ch", elements=None, t_end=None,
                base_text=None, output_interval=None):
    """The paper's scene (or ``base_text``) with the impact velocity [m/s], beta_c, the
    specimen's law ``rve``, its element count and the run's t_end / output interval [s]."""
    from macro.scene import Scene, packaged_scene_text, parse_scene, scene_to_toml, with_changes

    scene = parse_scene(base_text if base_text is not None else packaged_scene_text("paper"))
    scene = with_changes(scene, velocity=velocity, beta_c=beta_c, elements=elements, rve=rve)
    if t_end is not None or output_interval is not None:
        run = dict(scene.run)
        if t_end is not None:
            run["t_end"] = float(t_end)
        if output_interval is not None:
            run["output_interval"] = float(output_interval)
        run["output_interval"] = min(run["output_interval"], run["t_end"])
        scene = parse_scene(scene_to_toml(Scene(text="", run=run, bodies=scene.bodies,
                                                contacts=scene.contacts)))
    return scene


def body_order(res) -> list[str]:
    """Body names in impact (scene) order; ``res.bodies`` is in the file's (alphabetical)
    group order."""
    import tomllib

    return [b["name"] for b in tomllib.loads(res.scene)["body"]]


def specimen_name(res) -> str:
    """The name of the (first) porous body of a result: the one recording porosity."""
    for name in body_order(res):
        f = res.bodies[name].fields
        if "porosity" in f or "alpha" in f:
            return name
    raise ValueError("result has no porous body recording 'porosity' or 'alpha'")


# ------------------------------------------------------------------ outcomes


def _finite_or_raise(name, x, where):
    if x is not None and not math.isfinite(x):
        raise FloatingPointError(f"{where}: {name} = {x} is not finite")
    return x


def run_outcomes(path, tol=COMPACTION_TOL) -> dict:
    """Scalar outcomes of one result file (SI units):

    max_plunger_displacement_m: max over time of the displacement of the plunger node
    in contact with the specimen (the interface, paper Figs. 18/32); final_porosity: the
    specimen's mean porosity 1 - 1/alpha at the last frame; t_full_compaction_s: first
    time its mean alpha <= 1 + tol (None if never); peak_pressure_Pa: max over time and
    elements of the specimen pressure; mean_temperature_rise_K: its final mean
    temperature rise (None if not recorded); final_compression: (L0 - L)/L0 of the
    specimen at the last frame; wall_s from the ``.wall.json`` sidecar (None if absent).
    """
    from macro.results import read_results

    path = Path(path)
    res = read_results(path)
    where = str(path)
    if not res.complete:
        raise ValueError(f"{where}: status = {res.status!r}; allowed 'complete'")
    spec = specimen_name(res)
    names = body_order(res)
    b = res.bodies[spec]
    f = b.fields
    alpha = f["alpha"] if "alpha" in f else 1.0 / (1.0 - f["porosity"])
    mean_alpha = alpha.mean(axis=1)
    porosity = 1.0 - 1.0 / alpha
    hit = np.flatnonzero(mean_alpha <= 1.0 + tol)
    i_spec = names.index(spec)
    out = {}
    if i_spec > 0:
        u_if = res.bodies[names[i_spec - 1]].displacement[:, -1]
        out["max_plunger_displacement_m"] = float(np.max(np.abs(u_if)))
    else:
        out["max_plunger_displacement_m"] = float(np.max(np.abs(b.displacement[:, 0])))
    L0 = b.X[-1] - b.X[0]
    L = b.x[-1, -1] - b.x[-1, 0]
    out["final_porosity"] = float(porosity[-1].mean())
    out["final_compression"] = float((L0 - L) / L0)
    out["t_full_compaction_s"] = float(res.time[hit[0]]) if hit.size else None
    out["peak_pressure_Pa"] = float(np.max(f["pressure"])) if "pressure" in f else None
    out["mean_temperature_rise_K"] = (float(f["temperature_rise"][-1].mean())
                                      if "temperature_rise" in f else None)
    side = path.with_suffix(".wall.json")
    out["wall_s"] = float(json.loads(side.read_text())["wall_s"]) if side.is_file() else None
    for k, v in out.items():
        _finite_or_raise(k, v, where)
    return out


# ------------------------------------------------------------------ timing executor


def _timed_call(fn, *args):
    """Run ``fn(*args)`` (a run_cached-like call returning a result path) and write
    ``<path>.wall.json`` if the file was (re)written during the call."""
    t0 = time.time()
    w0 = time.perf_counter()
    path = Path(fn(*args))
    wall = time.perf_counter() - w0
    if path.is_file() and os.stat(path).st_mtime >= t0 - 1e-3:
        path.with_suffix(".wall.json").write_text(json.dumps({"wall_s": wall}) + "\n")
    return path


class TimingExecutor(Executor):
    """An Executor that times each submitted run: wraps ``inner`` (any Executor), or
    runs every call inline at ``submit`` when ``inner`` is None."""

    def __init__(self, inner: Executor | None = None):
        self.inner = inner

    def submit(self, fn, /, *args, **kwargs):
        if kwargs:
            raise ValueError("TimingExecutor.submit takes positional arguments only")
        if self.inner is not None:
            return self.inner.submit(_timed_call, fn, *args)
        fut = Future()
        try:
            fut.set_result(_timed_call(fn, *args))
        except Exception as exc:  # noqa: BLE001 - handed to the caller through the future
            fut.set_exception(exc)
        return fut

    def shutdown(self, wait=True, *, cancel_futures=False):
        if self.inner is not None:
            self.inner.shutdown(wait=wait, cancel_futures=cancel_futures)


def make_executor(workers: int = 1):
    """TimingExecutor inline (workers = 1) or over a spawn ProcessPoolExecutor."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r} is out of range; allowed an integer >= 1")
    if workers == 1:
        return TimingExecutor()
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    return TimingExecutor(ProcessPoolExecutor(max_workers=workers,
                                              mp_context=multiprocessing.get_context("spawn")))


def run_scenes(scenes, out_dir, executor=None, workers=1, cache_dir=None, progress=None):
    """coupling.runs.run_many of ``scenes`` with the coupling resolver (laws from
    ``cache_dir``) and wall-time sidecars; returns the result paths in order."""
    from coupling.resolve import make_resolver
    from coupling.runs import run_many

    own = None
    if executor is None:
        own = executor = make_executor(workers)
    elif not isinstance(executor, TimingExecutor):
        executor = TimingExecutor(executor)
    try:
        return run_many(scenes, out_dir, executor=executor,
                        law_resolver=make_resolver(cache_dir), progress=progress)
    finally:
        if own is not None:
            own.shutdown()


# ------------------------------------------------------------------ comparison


_OUTCOMES = {c[0]: c for c in OUTCOME_COLUMNS}
TABLE_COLUMNS = (
    ("law", "law", None),
    ("velocity_m_s", "v [m/s]", 1.0),
    ("beta_c", "beta_c", 1.0),
    *(_OUTCOMES[k] for k in ("max_plunger_displacement_m", "final_compression",
                             "final_porosity", "t_full_compaction_s", "peak_pressure_Pa",
                             "mean_temperature_rise_K", "wall_s")),
)
"""(key, Markdown header with unit, factor from SI to the displayed unit)."""


@dataclass(frozen=True)
class ComparisonTable:
    """One row per (law, velocity): scalar outcomes in SI units, the result file path."""

    rows: tuple
    laws: dict
    out_dir: str

    def column(self, key, law=None):
        return [r[key] for r in self.rows if law is None or r["law"] == law]

    def row(self, law, velocity):
        for r in self.rows:
            if r["law"] == law and r["velocity_m_s"] == float(velocity):
                return r
        raise ValueError(f"no row for law {law!r} at {velocity} m/s")

    def to_markdown(self) -> str:
        head = "| " + " | ".join(h for _, h, _ in TABLE_COLUMNS) + " |"
        sep = "|" + "|".join(" --- " for _ in TABLE_COLUMNS) + "|"
        lines = [head, sep]
        for r in self.rows:
            cells = []
            for key, _, fac in TABLE_COLUMNS:
                v = r.get(key)
                if v is None:
                    cells.append("none" if key == "t_full_compaction_s" else "-")
                elif fac is None:
                    cells.append(str(v))
                else:
                    cells.append(f"{v * fac:.4g}")
            lines.append("| " + " | ".join(cells) + " |")
        return "\n".join(lines) + "\n"

    def to_csv(self) -> str:
        return csv_text(self.rows, [k for k, _, _ in TABLE_COLUMNS] + ["result"])

    def write(self, folder=None, stem="comparison") -> tuple[Path, Path]:
        """``<folder>/<stem>.md`` and ``.csv`` (folder default: out_dir)."""
        return write_table(self, folder if folder is not None else self.out_dir, stem)


def law_scene_value(value, laws_dir, cache_dir=None) -> str:
    """The scene's ``rve`` string for a law value: "ch", "ch_full", "dense" as they are;
    a law file as its absolute path; "bcc" / a recipe derived once (cache_dir) and given
    as its cached law file, so every scene (and worker) reads the same file."""
    from coupling.resolve import _is_recipe_text, derive_cached

    if value in ("ch", "ch_full", "dense"):
        return value
    if isinstance(value, dict) or _is_recipe_text(value) or value == "bcc":
        from coupling.resolve import BCC_RECIPE

        _, path, _ = derive_cached(BCC_RECIPE if value == "bcc" else value,
                                   cache_dir if cache_dir is not None else laws_dir)
        return str(Path(path).resolve())
    p = Path(value)
    if not p.is_file():
        raise FileNotFoundError(f"law {str(value)!r}: not 'ch', 'ch_full', 'dense', 'bcc', "
                                "a recipe '{...}' nor an existing law file")
    return str(p.resolve())


def compare(laws: dict, velocities=PAPER_VELOCITIES, out_dir="compare", beta_c=0.0,
            executor=None, workers=1, elements=None, t_end=None, base_text=None,
            cache_dir=None, progress=None) -> ComparisonTable:
    """Run every law of ``laws`` (name -> value: "ch", a law file, "bcc", a recipe) at
    every velocity [m/s] on the same scene (the paper's, or ``base_text``; optional
    specimen ``elements`` and ``t_end`` [s]) with lateral relaxation ``beta_c``;
    results cached in ``out_dir/runs``. Returns the table (also written as
    ``out_dir/comparison.md`` and ``.csv``)."""
    if not isinstance(laws, dict) or not laws:
        raise ValueError(f"laws = {laws!r}; allowed a non-empty dict name -> law")
    vs = [float(v) for v in velocities]
    if not vs or not all(math.isfinite(v) and v > 0 for v in vs):
        raise ValueError(f"velocities = {velocities!r} is out of range; allowed finite > 0 m/s")
    if not (math.isfinite(beta_c) and 0.0 <= beta_c <= 1.0):
        raise ValueError(f"beta_c = {beta_c} is out of range; allowed 0 <= beta_c <= 1")
    out = Path(out_dir)
    laws_dir = out / "laws"
    values = {name: law_scene_value(v, laws_dir, cache_dir) for name, v in laws.items()}
    keys, scenes = [], []
    for name, rve in values.items():
        for v in vs:
            keys.append((name, v))
            scenes.append(paper_scene(v, beta_c, rve, elements, t_end, base_text))
    paths = run_scenes(scenes, out / "runs", executor=executor, workers=workers,
                       cache_dir=cache_dir if cache_dir is not None else laws_dir,
                       progress=progress)
    rows = []
    for (name, v), path in zip(keys, paths, strict=True):
        row = {"law": name, "velocity_m_s": v, "beta_c": float(beta_c)}
        row.update(run_outcomes(path))
        row["result"] = str(path)
        rows.append(row)
    table = ComparisonTable(rows=tuple(rows), laws=dict(values), out_dir=str(out))
    table.write()
    return table


def results_by_law(table: ComparisonTable) -> dict:
    """{law: {velocity: macro.results.Results}} of a comparison."""
    from macro.results import read_results

    out: dict = {}
    for r in table.rows:
        out.setdefault(r["law"], {})[r["velocity_m_s"]] = read_results(r["result"])
    return out


__all__ = ["derive_law", "compare", "ComparisonTable", "run_outcomes", "paper_scene",
           "run_scenes", "TimingExecutor", "make_executor", "law_scene_value",
           "results_by_law", "PAPER_VELOCITIES"]
