"""Before/after check of the paper's 130 m/s run (used while optimising the solver).

    .venv/bin/python benchmarks/impact_compare.py save  /tmp/before.npz [--mode solve]
    .venv/bin/python benchmarks/impact_compare.py check /tmp/before.npz [--mode solve]

``save`` runs the packaged paper scene (150 us, heating "all" as packaged) and stores
the plunger-specimen interface displacement every 0.1 us [m], the wall time after
compilation, and the final node and element fields. ``check`` reruns it and prints the
largest absolute and relative differences of each against the stored file.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from macro.scene import build_simulation, packaged_scene_text, parse_scene

FIELDS = ("x", "v", "state", "sig", "w_el", "F11", "P11", "c_el")


def run(mode="solve", t_end=150e-6, every=0.1e-6):
    text = packaged_scene_text("paper")
    if mode != "solve":
        text = text.replace('heating = "all"', f'heating = "all"\nporosity_solver = "{mode}"')
    sim, _ = build_simulation(parse_scene(text))
    k = [b.name for b in sim.bodies].index("specimen")
    node = int(sim.node_offset[k])  # first specimen node = the plunger-specimen interface
    sim.advance_to(1e-8)  # compile or load the cache outside the timing
    times = np.arange(1, int(round(t_end / every)) + 1) * every
    u = np.empty(times.size)
    t0 = time.perf_counter()
    c0 = time.process_time()
    for j, t in enumerate(times):
        sim.advance_to(t)
        u[j] = sim.x[node] - sim.X[node]
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0
    out = {f: np.array(getattr(sim, f)) for f in FIELDS}
    out.update(times=times, u=u, wall=wall, cpu=cpu, steps=sim.steps)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=("save", "check"))
    ap.add_argument("path")
    ap.add_argument("--mode", default="solve", choices=("solve", "table"))
    args = ap.parse_args()
    res = run(args.mode)
    print(f"wall {res['wall']:.2f} s (CPU {res['cpu']:.2f} s, load {os.getloadavg()[0]:.1f}), "
          f"{res['steps']} steps, "
          f"final interface displacement {res['u'][-1] * 1e3:.6f} mm")
    if args.what == "save":
        np.savez(args.path, **res)
        return
    ref = np.load(args.path)
    print(f"before: wall {float(ref['wall']):.2f} s, {int(ref['steps'])} steps")
    for f in ("u",) + FIELDS:
        a, b = res[f], ref[f]
        d = np.abs(a - b)
        scale = np.maximum(np.abs(b), 1e-300)
        print(f"  {f:<6s} max |diff| {d.max():.3e}   relative to max |before| "
              f"{d.max() / max(np.abs(b).max(), 1e-300):.3e}   elementwise rel "
              f"{np.max(d / scale):.3e}")


if __name__ == "__main__":
    main()
