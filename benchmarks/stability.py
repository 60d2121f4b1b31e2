"""Stability map of the impact solver at the extremes; regenerates docs/stability.md.

The paper scene (projectile -> plunger -> porous specimen on a rigid anvil), one
parameter moved at a time from the baseline to the ends of its range (impact velocity,
initial TMD, sigma_0, beta_c, penalty stiffness of both contacts, specimen mesh, law
kind), each run for a short time. Every case ends in one of three outcomes:

- ``complete``: all fields finite at every output frame;
- ``stopped``: an exception naming the cause (ValueError before the run,
  FloatingPointError during it); its message is recorded;
- ``SILENT NaN``: the run finished but some field is not finite (a bug).

    .venv/bin/python benchmarks/stability.py            # the full map (a few minutes)
    .venv/bin/python benchmarks/stability.py --quick    # ends of each range only
    .venv/bin/python benchmarks/stability.py --laws     # the peer laws and ch_dynamic
                                                        # (pore radius, viscosity from
                                                        # tiny to large) -> docs/stability_laws.md
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from macro.scene import build_simulation, paper_scene, parse_scene

T_END = 40e-6  # s: the plunger wave reaches the specimen at ~6 us, compaction follows
OUTPUT = 0.5e-6  # s

BASELINE = {"velocity": 130.0, "tmd": 0.70, "sigma_0": 90e6, "beta_c": 0.0,
            "stiffness": None, "elements": 200, "rve": "ch"}

SWEEPS = {
    "velocity": [1.0, 10.0, 52.0, 130.0, 300.0, 600.0, 1000.0],
    "tmd": [0.50, 0.60, 0.70, 0.85, 0.95, 0.99],
    "sigma_0": [10e6, 30e6, 90e6, 300e6, 1e9],
    "beta_c": [0.0, 0.1, 0.25, 0.5],
    "stiffness": [1e12, 1e13, 1e14, 1e16, 1e18],
    "elements": [10, 50, 200, 800, 3200],
    "rve": ["ch", "ch_full", "dense"],
}
QUICK = {k: [v[0], v[-1]] for k, v in SWEEPS.items()}
LAW_CASES = [{"rve": r} for r in ("herrmann", "jutzi", "epsilon_alpha", "ch_dynamic")] + [
    {"rve": {"law": "ch_dynamic", "pore_radius": a0, "viscosity": eta}}
    for a0, eta in ((0.0, 0.0), (1e-9, 1e-3), (1e-6, 10.0), (1e-4, 10.0), (1e-3, 10.0),
                    (1e-2, 10.0), (3.3e-6, 1e3), (3.3e-6, 1e5), (1e-3, 1e6))] + [
    {"rve": r, "velocity": v} for r in ("herrmann", "jutzi", "epsilon_alpha", "ch_dynamic")
    for v in (1.0, 1000.0)]
"""The law rows (issue 14): the peers' laws and ch_dynamic from tiny to large pores and
viscosities, at the baseline and at the ends of the velocity range."""
BEYOND = [{"tmd": 0.40}, {"tmd": 1.0}, {"velocity": 3000.0}, {"elements": 1},
          {"stiffness": 1e9}, {"beta_c": 1.0}, {"sigma_0": 1e11}]
"""Cases outside the map: where (and how clearly) the model or the solver gives up."""



def scene_text(case: dict, t_end=T_END, output=OUTPUT) -> str:
    """TOML of the baseline scene (the paper scene, no recorded fields) with ``case``
    applied (stiffness None: the paper's contacts, K1 = 1e16, K2 = 1e14 N/m3)."""
    c = dict(BASELINE, **case)
    if isinstance(c["rve"], dict):  # a law table: set it on the parsed scene
        base = scene_text({k: v for k, v in case.items() if k != "rve"}, t_end, output)
        return parse_scene(base).edit({"rve": c["rve"]}).text
    return paper_scene({'velocity': c['velocity'], 'elements': c['elements'], 't_end': t_end, 'output_interval': output, 'stiffness': c['stiffness'], 'body.specimen.rve': c['rve'], 'body.specimen.beta_c': c['beta_c'], 'body.specimen.sigma_0': c['sigma_0'], 'body.specimen.tmd': c['tmd'], 'body.specimen.record': None}).text


def run_case(case: dict, t_end=T_END, output=OUTPUT) -> dict:
    """Run one case; returns outcome, message, wall time [s], steps, max plunger
    displacement [m] (its back face), final mean porosity [-] of the specimen."""
    row = {"case": ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                             for k, v in case.items()).replace("'", "") or "baseline",
           "outcome": "", "message": "", "wall_s": 0.0, "steps": 0,
           "plunger_disp_m": math.nan, "porosity": math.nan, "porosity_min": math.nan}
    t0 = time.perf_counter()
    sim = None
    try:
        from coupling.resolve import resolve_law  # the peer laws and law tables

        sim, _ = build_simulation(parse_scene(scene_text(case, t_end, output)),
                                  law_resolver=resolve_law)
        k_pl = [b.name for b in sim.bodies].index("plunger")
        k_sp = [b.name for b in sim.bodies].index("specimen")
        back = sim.node_offset[k_pl + 1] - 1
        disp = 0.0
        finite = True
        for t in sim.frame_times(t_end, output)[1:]:
            sim.advance_to(t)
            disp = max(disp, float(sim.x[back] - sim.X[back]))
            fields = [sim.x, sim.v, sim.sig, sim.state]
            if not all(np.all(np.isfinite(f)) for f in fields):
                finite = False
                break
        por = sim.field(k_sp, "porosity")
        row["plunger_disp_m"] = disp
        row["porosity"] = float(np.mean(por))
        row["porosity_min"] = float(np.min(por))
        row["outcome"] = "complete" if finite and np.all(np.isfinite(por)) else "SILENT NaN"
    except (ValueError, FloatingPointError) as exc:
        row["outcome"] = f"stopped ({type(exc).__name__})"
        row["message"] = str(exc)
    row["wall_s"] = time.perf_counter() - t0
    row["steps"] = 0 if sim is None else sim.steps
    return row


def table(rows) -> str:
    lines = ["| case | outcome | wall time [s] | steps | max plunger displacement [um] | "
             "final porosity mean / min [-] | message |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        d, phi = r["plunger_disp_m"], r["porosity"]
        d_txt = f"{d * 1e6:.1f}" if math.isfinite(d) else "-"
        phi_txt = f"{phi:.4f} / {r['porosity_min']:.4f}" if math.isfinite(phi) else "-"
        msg = r["message"].replace("|", "/")
        lines.append(f"| {r['case']} | {r['outcome']} | {r['wall_s']:.2f} | {r['steps']} | "
                     f"{d_txt} | {phi_txt} | {msg} |")
    return "\n".join(lines)


HEADER = """# Stability of the impact solver at the extremes

Generated by `benchmarks/stability.py` (do not edit by hand; rerun it). Scene: the
paper's projectile -> plunger -> specimen (`macro/scenes/paper.toml`, heating on),
run to t = {t_end_us:g} us (the plunger wave reaches the specimen at ~6 us), output
every {out_us:g} us. Baseline: {baseline}; each row moves one parameter (the stiffness
row sets both contacts; the baseline uses the defaults K1 = 1e16, K2 = 1e14 N/m3).

Outcomes: **complete** = every position, velocity, stress and state finite at every
output frame; **stopped** = an exception naming the cause (message quoted); **SILENT
NaN** = a run that finished with a non-finite field (none is expected: it is a bug).
Max plunger displacement: of its back face (the specimen contact), over the frames.
Final porosity: mean and minimum over the specimen's elements at the end of a complete
run.
Wall times on a shared 2-core machine (indicative only). What the map shows (convergence
in mesh and stiffness, the physics of the no-compaction rows, the defects found):
`docs/model/verification.md`, section 3.

"""


BEYOND_TEXT = """
## Beyond the map

Where the model or the solver gives up, and how. TMD 40 %: below TMD_min = 1/(1 + 2/gamma0)
= 44.9 % the pole of Eq. 12 (2 v_s = gamma (v0 - v_s)) lies above v_s0, so the porous
Hugoniot has no compressive branch (docs/model/verification.md). TMD 100 % with the
Carroll-Holt law: refused (alpha0 must exceed 1; use rve = "dense"). The others are
outside the brief's ranges but inside what the validation accepts.

"""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="only the ends of each range")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "docs"
                                         / "stability.md"))
    ap.add_argument("--laws", action="store_true",
                    help="only the law rows (LAW_CASES) -> docs/stability_laws.md")
    args = ap.parse_args(argv)
    if args.laws:
        return law_map(Path(args.out).with_name("stability_laws.md"))
    sweeps = QUICK if args.quick else SWEEPS
    run_case({"elements": 10}, t_end=1e-6)  # compile (numba cache) outside the timings
    rows = [run_case({})]
    print(rows[-1])
    for key, values in sweeps.items():
        for v in values:
            if v == BASELINE[key] or (key == "stiffness" and v is None):
                continue
            rows.append(run_case({key: v}))
            print(rows[-1], flush=True)
    beyond = []
    for case in BEYOND:
        beyond.append(run_case(case))
        print(beyond[-1], flush=True)
    base = ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                     for k, v in BASELINE.items() if v is not None)
    text = HEADER.format(t_end_us=T_END * 1e6, out_us=OUTPUT * 1e6, baseline=base)
    text += table(rows) + "\n"
    bad = [r for r in rows + beyond if r["outcome"] == "SILENT NaN"]
    text += (f"\n{len(rows)} cases: {sum(r['outcome'] == 'complete' for r in rows)} complete, "
             f"{sum(r['outcome'].startswith('stopped') for r in rows)} stopped with a "
             f"diagnostic, {sum(r['outcome'] == 'SILENT NaN' for r in rows)} silent NaN.\n")
    text += BEYOND_TEXT + table(beyond) + "\n"
    Path(args.out).write_text(text)
    print(f"wrote {args.out}")
    return 1 if bad else 0


LAW_HEADER = """# Stability of the impact solver with the peer laws and dynamic pore collapse

Generated by `benchmarks/stability.py --laws` (issue 14; do not edit by hand). The scene
and outcomes as in docs/stability.md (baseline: {baseline}); each row replaces the
specimen's law by a peer law (defaults of coupling/peer_defaults.py) or by `ch_dynamic`
with the pore radius a0 [m] and matrix viscosity eta [Pa s] from tiny to large (tables of
coupling/resolve_peer.py), some at the ends of the velocity range. Wall times on a
shared 2-core machine (load average {load}), indicative only. At 1000 m/s the default
contact stiffness is too soft for every law (the baseline `ch` included: on this code it
stops the same way at step 3536, while docs/stability.md, generated earlier, lists it as
complete).

"""


def law_map(out: Path) -> int:
    run_case({"elements": 10, "rve": "ch_dynamic"}, t_end=1e-6)  # compile
    load = " ".join(open("/proc/loadavg").read().split()[:3])
    rows = []
    for case in LAW_CASES:
        rows.append(run_case(case))
        print(rows[-1], flush=True)
    base = ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                     for k, v in BASELINE.items() if v is not None)
    text = LAW_HEADER.format(baseline=base, load=load) + table(rows) + "\n"
    text += (f"\n{len(rows)} cases: {sum(r['outcome'] == 'complete' for r in rows)} complete, "
             f"{sum(r['outcome'].startswith('stopped') for r in rows)} stopped with a "
             f"diagnostic, {sum(r['outcome'] == 'SILENT NaN' for r in rows)} silent NaN.\n")
    out.write_text(text)
    print(f"wrote {out}")
    return 1 if any(r["outcome"] == "SILENT NaN" for r in rows) else 0


if __name__ == "__main__":
    raise SystemExit(main())
