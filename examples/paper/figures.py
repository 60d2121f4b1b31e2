"""Every impact figure of the paper (Figs. 18-27, 31, 35-40) into one folder.

    python examples/paper/figures.py --out DIR [--quick] [--workers N] [--cache DIR]

Runs the needed variants of the paper's scene (``macro/scenes/paper.toml``) through
``coupling.runs.run_many`` (cached by configuration in ``DIR/runs`` unless ``--cache``:
a second call is instant, an interrupted call resumes with the runs not yet complete),
writes ``DIR/figNN.png``, ``DIR/numbers.json`` and ``DIR/figures.md`` (each figure beside
the paper's statement and our numbers). ``--quick``: coarse meshes (CI). See
docs/figures.md for the choices (time origin, material points, averages).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

VELOCITIES = (52.0, 101.0, 112.0, 130.0, 139.0)
"""Impact velocities of the paper's experiments [m/s]."""
EXTRA_VELOCITIES = (40.0, 75.0, 150.0)
"""More velocities for Fig. 31 (temperature vs velocity) [m/s]."""
SIGMA0 = (50e6, 90e6, 150e6, 250e6)
"""Macroscopic yield stresses of Fig. 20 [Pa]."""
BETA_C = (0.0, 0.125, 0.25, 0.375, 0.5)
"""Lateral relaxation parameters of Figs. 35-36."""
BETA_RELAXED = 0.375
QUICK_MESH = {"projectile": 32, "plunger": 8, "specimen": 40}


def paper_scenes(quick=False, t_end=None) -> dict:
    """{(velocity [m/s], beta_c, sigma_0 [Pa]): Scene} of every run the figures need
    (``t_end`` [s]: shorter runs, for smoke tests)."""
    from coupling.runs import with_mesh
    from macro.scene import packaged_scene_text, parse_scene, with_changes

    base = parse_scene(packaged_scene_text("paper"))
    if quick:
        base = with_mesh(base, QUICK_MESH, output_interval=1e-6)
    if t_end is not None:
        base = with_mesh(base, t_end=t_end, output_interval=min(base.run["output_interval"],
                                                                t_end / 10))
    keys = set()
    keys |= {(v, 0.0, 90e6) for v in VELOCITIES + EXTRA_VELOCITIES}
    keys |= {(v, BETA_RELAXED, 90e6) for v in VELOCITIES}
    keys |= {(130.0, 0.0, s) for s in SIGMA0}
    keys |= {(130.0, b, 90e6) for b in BETA_C}
    return {k: with_changes(base, velocity=k[0], beta_c=k[1], sigma_0=k[2])
            for k in sorted(keys)}


def _fmt(x, nd=3):
    if isinstance(x, float) and not math.isfinite(x):
        return "n/a"
    return f"{x:.{nd}g}" if isinstance(x, float) else str(x)


def make_figures(out, quick=False, workers=1, cache=None, progress=True, t_end=None) -> dict:
    """Run (or reuse) all scenes, write the figures, numbers.json and figures.md into
    ``out``; return the numbers (dict by figure) with ``wall_s`` timings."""
    from coupling import plots
    from coupling.commands.paper import jsonable
    from coupling.progress import progress as bar
    from coupling.runs import run_many
    from macro.results import read_results

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cache = Path(cache) if cache else out / "runs"
    scenes = paper_scenes(quick, t_end)
    keys = list(scenes)
    t0 = time.perf_counter()
    with bar(total=len(keys), desc="paper runs", unit="run") as pb:
        paths = run_many([scenes[k] for k in keys], cache, workers=workers,
                         progress=pb if progress else None, on_error="collect")
    wall_runs = time.perf_counter() - t0
    res = {k: read_results(p) for k, p in zip(keys, paths, strict=True) if p is not None}
    failed = [k for k, p in zip(keys, paths, strict=True) if p is None]

    def by_v(beta, vs=VELOCITIES):
        return {v: res[v, beta, 90e6] for v in vs if (v, beta, 90e6) in res}

    nums = {}
    t1 = time.perf_counter()
    todo = [
        ("18", lambda p: plots.fig_18(res[52.0, 0.0, 90e6], p)),
        ("19", lambda p: plots.fig_19(res[52.0, 0.0, 90e6], p)),
        ("20", lambda p: plots.fig_20({s: res[130.0, 0.0, s] for s in SIGMA0
                                       if (130.0, 0.0, s) in res}, p)),
        ("21", lambda p: plots.fig_21(by_v(0.0, (52.0, 101.0, 130.0)), p)),
        ("22", lambda p: plots.fig_22(by_v(0.0, (112.0, 139.0)), p)),
        ("24", lambda p: plots.fig_24(res[139.0, 0.0, 90e6], p)),
        ("25", lambda p: plots.fig_25(res[130.0, 0.0, 90e6], p)),
        ("26", lambda p: plots.fig_26(by_v(0.0, (52.0, 101.0, 130.0)), p)),
        ("27", lambda p: plots.fig_27(res[112.0, 0.0, 90e6], p)),
        ("31", lambda p: plots.fig_31(by_v(0.0, tuple(sorted(VELOCITIES + EXTRA_VELOCITIES))),
                                      p)),
        ("35", lambda p: plots.fig_35({b: res[130.0, b, 90e6] for b in BETA_C
                                       if (130.0, b, 90e6) in res}, p)),
        ("36", lambda p: plots.fig_36({b: res[130.0, b, 90e6] for b in BETA_C
                                       if (130.0, b, 90e6) in res}, p)),
        ("37", lambda p: plots.fig_37(by_v(BETA_RELAXED, (52.0, 101.0, 130.0)), p)),
        ("38", lambda p: plots.fig_38(by_v(BETA_RELAXED, (112.0, 139.0)), p)),
        ("39", lambda p: plots.fig_39(by_v(BETA_RELAXED, (52.0, 101.0, 130.0)), p)),
        ("40", lambda p: plots.fig_40({0.0: by_v(0.0), BETA_RELAXED: by_v(BETA_RELAXED)}, p)),
    ]
    errors = {}
    for name, fn in todo:
        try:
            nums[name] = fn(out / f"fig{name}.png")
        except (KeyError, ValueError) as exc:  # a run failed or a front was not found
            errors[name] = f"{type(exc).__name__}: {exc}"
    r130 = res.get((130.0, 0.0, 90e6))
    if r130 is not None:
        tc = plots.contact_onset(r130)
        tf = plots.full_compaction_time(r130)
        nums["full_compaction_130"] = {"t_us": tf * 1e6, "after_contact_us": (tf - tc) * 1e6}
    wall_plots = time.perf_counter() - t1
    nums["wall_s"] = {"runs": wall_runs, "plots": wall_plots, "n_runs": len(keys),
                      "quick": quick, "workers": workers}
    nums["failed_runs"] = [list(k) for k in failed]
    nums["figure_errors"] = errors
    (out / "numbers.json").write_text(json.dumps(jsonable(nums), indent=1))
    (out / "figures.md").write_text(report(nums, quick))
    return nums


def report(n: dict, quick: bool) -> str:
    """figures.md: each figure, the paper's statement and our numbers."""
    g = n.get
    L = ["# The paper's impact figures, regenerated", "",
         f"Meshes: {'coarse (--quick): ' + str(QUICK_MESH) if quick else 'the paper scene'}; "
         f"{n['wall_s']['n_runs']} runs in {n['wall_s']['runs']:.1f} s wall "
         f"({n['wall_s']['workers']} worker(s); 0 s when all were cached), plots "
         f"{n['wall_s']['plots']:.1f} s. Choices: docs/figures.md.", ""]
    if n["failed_runs"]:
        L += [f"**Failed runs** (velocity, beta_c, sigma_0): {n['failed_runs']}", ""]
    for k, e in n["figure_errors"].items():
        L += [f"**Fig. {k} not drawn**: {e}", ""]
    L += ["| figure | paper | ours |", "| --- | --- | --- |"]

    def row(fig, paper, ours):
        L.append(f"| [Fig. {fig}](fig{fig}.png) | {paper} | {ours} |")

    if g("18"):
        d = n["18"]
        row("18", "penalty contact keeps the interfaces together (52 m/s)",
            f"max plunger-specimen mismatch {_fmt(d['max_mismatch_ps_um'])} um; "
            f"projectile-plunger {_fmt(d['max_mismatch_pp_um'])} um (incl. separation); "
            f"max y_N {_fmt(d['max_y_N_mm'])} mm")
    if g("19"):
        d = n["19"]
        row("19", "total energy preserved (slight increase from contact), momentum decays",
            f"max abs(T.E./E0 - 1) = {_fmt(d['total_max_dev'])}; L.M./P0 at end "
            f"{_fmt(d['momentum_end'])}")
    if g("20"):
        m = n["20"]["max_interface_mm"]
        row("20", "higher sigma_0: lower plunger stoppage position (130 m/s)",
            "max y_N [mm]: " + ", ".join(f"{s / 1e6:g} MPa: {_fmt(v)}" for s, v in m.items()))
    if g("21"):
        m = n["21"]["max_interface_mm"]
        row("21", "plunger displacement grows with v_p (agrees with experiments)",
            "max y_N [mm]: " + ", ".join(f"{v:g}: {_fmt(x)}" for v, x in m.items()))
    if g("22"):
        row("22", "material point positions vs time (112, 139 m/s)",
            f"points X0 = {n['22']['X0_mm']} mm")
    if g("24"):
        d = n["24"]
        row("24", "two waves, 3.46 and 1.06 km/s (simulation); measured 2.7 and 0.46 km/s",
            f"elastic precursor {_fmt(d['precursor_speed_km_s'])} km/s, plastic compaction "
            f"wave {_fmt(d['compaction_speed_km_s'])} km/s; pores first collapse "
            f"{_fmt(d['pore_collapse_onset_us'])} us after contact at X0 = "
            f"{_fmt(d['pore_collapse_onset_X0_mm'])} mm")
    if g("25") or g("full_compaction_130"):
        fc = n.get("full_compaction_130", {})
        d = n.get("25", {})
        row("25", "complete pore collapse at the end of 90 us (130 m/s)",
            f"all elements below porosity 1e-3 at t = {_fmt(fc.get('t_us', math.nan))} us "
            f"({_fmt(fc.get('after_contact_us', math.nan))} us after contact); mean porosity "
            f"at {[round(t) for t in d.get('times_us', [])]} us: "
            f"{[round(p, 3) for p in d.get('mean_porosity', [])]}")
    if g("26"):
        d = n["26"]
        row("26", "bulk porosity falls faster and further at higher v_p",
            "final bulk porosity: " + ", ".join(f"{v:g} m/s: {_fmt(x)}"
                                                for v, x in d["final_bulk_porosity"].items()))
    if g("27"):
        d = n["27"]
        row("27", "local porosity/pressure at X0 = 0, 7, 8.8, 12.4 mm (112 m/s)",
            "max pressure [MPa]: " + ", ".join(_fmt(p) for p in d["max_pressure_MPa"]))
    if g("31"):
        d = n["31"]
        row("31", "plastic heating dominates at low v_p, shock heating at high v_p",
            "<dT> / <dT^p> [K]: " + ", ".join(
                f"{v:g}: {_fmt(a)}/{_fmt(b)}" for v, a, b in
                zip(d["velocity_m_s"], d["dT_K"], d["dT_plastic_K"], strict=True)))
    if g("35"):
        m = n["35"]["max_interface_mm"]
        row("35", "larger beta_c: larger plunger displacement, closer to experiments",
            "max y_N [mm]: " + ", ".join(f"beta_c {b:g}: {_fmt(x)}" for b, x in m.items()))
    if g("36"):
        m = n["36"]["min_mean_sigma22_MPa"]
        row("36", "relaxing the constraint relaxes sigma_22",
            "most compressive mean sigma_22 [MPa]: " + ", ".join(
                f"{b:g}: {_fmt(x)}" for b, x in m.items()))
    if g("39"):
        d = n["39"]
        row("39", "relaxed constraint: less final compaction",
            "final bulk porosity (beta_c 0.375): " + ", ".join(
                f"{v:g}: {_fmt(x)}" for v, x in d["final_bulk_porosity"].items()))
    if g("40"):
        m = n["40"]["max_interface_mm"]
        row("40", "max compression vs v_p, beta_c = 0 and 0.375",
            "; ".join(f"beta_c {b:g}: " + ", ".join(f"{v:g}: {_fmt(x)}" for v, x in d.items())
                      for b, d in m.items()))
    return "\n".join(L) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--quick", action="store_true", help="coarse meshes (CI)")
    ap.add_argument("--workers", type=int, default=1, help="parallel runs [1]")
    ap.add_argument("--cache", default=None, help="run cache folder [OUT/runs]")
    ap.add_argument("--t-end-us", type=float, default=None, dest="t_end_us",
                    help="shorter runs [us] (smoke tests; default the scene's 150 us)")
    a = ap.parse_args(argv)
    if a.workers < 1:
        raise SystemExit(f"--workers = {a.workers} is out of range; allowed >= 1")
    if a.t_end_us is not None and not a.t_end_us > 0:
        raise SystemExit(f"--t-end-us = {a.t_end_us} is out of range; allowed > 0")
    n = make_figures(a.out, quick=a.quick, workers=a.workers, cache=a.cache,
                     t_end=None if a.t_end_us is None else a.t_end_us / 1e6)
    print(f"figures.py: {n['wall_s']['n_runs']} runs in {n['wall_s']['runs']:.1f} s, "
          f"plots {n['wall_s']['plots']:.1f} s -> {a.out}/figures.md")
    if n["failed_runs"] or n["figure_errors"]:
        print(f"figures.py: failed runs {n['failed_runs']}, figures not drawn "
              f"{sorted(n['figure_errors'])}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
