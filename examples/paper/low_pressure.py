"""The specimen's low-pressure kinematics ("paper" against "pores") on Figs. 24-26 and 31.

    python examples/paper/low_pressure.py --out DIR [--quick] [--workers N]

Runs the Carroll-Holt runs of the paper plan (``coupling.paper_plan``: the five velocities
and Fig. 31's extra ones) once per ``low_pressure`` kinematics (docs/model/porosity.md,
"The low-pressure branch"), draws Figs. 24, 25, 26 and 31 of each into
``DIR/<kinematics>/figures`` and prints the numbers side by side (markdown) with the
specimen's energy balance (heat booked against irreversible work, docs/model/thermal.md).
The runs are cached in ``DIR/runs`` by configuration hash. Numbers: ``DIR/numbers.json``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

KINEMATICS = ("paper", "pores")


def _balance(res, name="specimen"):
    """(heat, irreversible work = internal - stored) [J/m2] at the end of a run."""
    e = res.energy
    return (float(e[f"{name}/heat"][-1]),
            float(e[f"{name}/internal"][-1] - e[f"{name}/stored"][-1]))


def study(out, quick=False, workers=1) -> dict:
    """Run both kinematics, draw the figures, return {kinematics: numbers}."""
    from coupling import plots
    from coupling.executors import run_scenes
    from coupling.paper_plan import FULL, QUICK, SIGMA0_PAPER, RunKey, run_plan
    from macro.results import read_results

    out = Path(out)
    base = QUICK if quick else FULL
    nums = {}
    for lp in KINEMATICS:
        cfg = dataclasses.replace(base, low_pressure=lp, sigma0s=(SIGMA0_PAPER,),
                                  betas=(0.0,))
        vs = sorted(cfg.velocities + cfg.fig31_extra)
        keys = [RunKey("ch", 0.0, v, SIGMA0_PAPER) for v in vs]
        plan = run_plan(cfg, {"ch": "ch"})
        paths = run_scenes([plan[k] for k in keys], out / "runs", workers=workers)
        runs = {k.velocity: read_results(p) for k, p in zip(keys, paths, strict=True)}
        fd = out / lp / "figures"
        fd.mkdir(parents=True, exist_ok=True)
        three = {v: runs[cfg.nearest(v)] for v in dict.fromkeys((52.0, 101.0, 130.0))}
        n = {"24": plots.fig_24(runs[cfg.nearest(139.0)], fd / "fig_24.png"),
             "25": plots.fig_25(runs[cfg.nearest(130.0)], fd / "fig_25.png"),
             "26": plots.fig_26({cfg.nearest(v): r for v, r in three.items()},
                                fd / "fig_26.png"),
             "31": plots.fig_31(runs, fd / "fig_31.png")}
        n["balance"] = {v: _balance(r) for v, r in runs.items()}
        nums[lp] = n
    return nums


def table(nums) -> str:
    """Markdown: the numbers of both kinematics side by side."""
    a, b = (nums[k] for k in KINEMATICS)
    rows = ["| quantity | paper | pores |", "| --- | --- | --- |"]

    def row(name, x, y, fmt="{:.3g}"):
        rows.append(f"| {name} | {fmt.format(x)} | {fmt.format(y)} |")

    for key in ("precursor_speed_km_s", "compaction_speed_km_s", "pore_collapse_onset_us",
                "pore_collapse_onset_X0_mm"):
        row(f"Fig. 24 (139 m/s) {key}", a["24"][key], b["24"][key])
    for i, t in enumerate(a["25"]["times_us"]):
        row(f"Fig. 25 (130 m/s) mean porosity at {t:.0f} us", a["25"]["mean_porosity"][i],
            b["25"]["mean_porosity"][i])
        row(f"Fig. 25 (130 m/s) max pressure at {t:.0f} us [MPa]",
            a["25"]["max_pressure_MPa"][i], b["25"]["max_pressure_MPa"][i])
    for key in ("max_y_N_mm", "final_bulk_porosity", "full_compaction_us"):
        for v in a["26"][key]:
            row(f"Fig. 26 {key} at {v:g} m/s", a["26"][key][v], b["26"][key][v])
    for i, v in enumerate(a["31"]["velocity_m_s"]):
        ta, tb = a["31"]["dT_K"][i], b["31"]["dT_K"][i]
        pa, pb = a["31"]["dT_plastic_K"][i], b["31"]["dT_plastic_K"][i]
        rows.append(f"| Fig. 31 at {v:g} m/s: <dT> [K] (plastic share) | {ta:.1f} "
                    f"({pa / ta:.0%}) | {tb:.1f} ({pb / tb:.0%}) |")
    for v in a["balance"]:
        (ha, wa), (hb, wb) = a["balance"][v], b["balance"][v]
        rows.append(f"| heat / irreversible work at {v:g} m/s | {ha / wa:.4f} | "
                    f"{hb / wb:.4f} |")
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--quick", action="store_true", help="the coarse plan")
    ap.add_argument("--workers", type=int, default=1, help="parallel runs [1]")
    a = ap.parse_args(argv)
    if a.workers < 1:
        raise SystemExit(f"--workers = {a.workers} is out of range; allowed >= 1")
    from coupling.outcomes import jsonable

    nums = study(a.out, a.quick, a.workers)
    Path(a.out, "numbers.json").write_text(json.dumps(jsonable(nums), indent=1) + "\n")
    print(table(nums))
    return 0


if __name__ == "__main__":
    sys.exit(main())
