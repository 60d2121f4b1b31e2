"""Before/after check of the paper's 130 m/s run (used while optimising the solver).

    .venv/bin/python benchmarks/impact_compare.py save  /tmp/before.npz [--mode table|solve]
    .venv/bin/python benchmarks/impact_compare.py check /tmp/before.npz [--mode table|solve]

``save`` runs the packaged paper scene (150 us, heating "all" as packaged, the
specimen's ``porosity_solver`` set to ``--mode``: "table", the scene default, unless
told) and stores
the plunger-specimen interface displacement every 0.1 us [m], the wall time after
compilation, and the final node and element fields. ``check`` reruns it and prints the
largest absolute and relative differences of each against the stored file.

    .venv/bin/python benchmarks/impact_compare.py table-error

compares the porosity table (PCHIP) run with the solve run and the specimen mesh
refinement 100 -> 200 -> 400 elements (the discretisation error of the interface
displacement that the table's error is to be compared with).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from macro.scene import build_simulation, packaged_scene_text, parse_scene

FIELDS = ("x", "v", "state", "sig", "w_el", "F11", "P11", "c_el")


def run(mode="table", t_end=150e-6, every=0.1e-6, elements=None):
    text = packaged_scene_text("paper")
    # always explicit: the packaged scene leaves it at the scene default ("table")
    text = text.replace('heating = "all"', f'heating = "all"\nporosity_solver = "{mode}"')
    scene = parse_scene(text)
    if elements is not None:
        scene = scene.edit({'elements': elements})
    sim, _ = build_simulation(scene)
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


def table_error():
    """Max |u_table - u_solve| vs the mesh-refinement differences of u(t) [m]."""
    runs = {("solve", n): run("solve", elements=n) for n in (100, 200, 400)}
    runs[("table", 200)] = run("table", elements=200)
    u = {k: r["u"] for k, r in runs.items()}
    for k, r in runs.items():
        print(f"{k[0]:<5s} {k[1]:3d} elements: CPU {r['cpu']:.2f} s, {r['steps']} steps, "
              f"u(150 us) = {r['u'][-1] * 1e3:.6f} mm")
    print(f"max |u_table - u_solve| (200 el.) = "
          f"{np.abs(u[('table', 200)] - u[('solve', 200)]).max():.3e} m")
    print(f"max |u_100 - u_200| = {np.abs(u[('solve', 100)] - u[('solve', 200)]).max():.3e} m")
    print(f"max |u_200 - u_400| = {np.abs(u[('solve', 200)] - u[('solve', 400)]).max():.3e} m")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=("save", "check", "table-error"))
    ap.add_argument("path", nargs="?")
    ap.add_argument("--mode", default="table", choices=("solve", "table"),
                    help="porosity_solver of the specimen (default: table, the scene default)")
    args = ap.parse_args()
    if args.what == "table-error":
        table_error()
        return
    if args.path is None:
        ap.error("save/check need a path")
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
