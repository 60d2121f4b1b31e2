"""Cost of each RVE law per element-step, and its effect on the global step.

Run: ``.venv/bin/python benchmarks/laws.py [--scene-us 20]``. Prints, from one run:

1. the cost [ns] of one ``porous_update`` (the specimen's material kernel: porosity, J2,
   heating) along an impact-like path (J ramped 1 -> 0.75 in 4000 steps of 5 ns, then
   unloaded to 0.8), per law, and the ratio to ``ch``;
2. the paper scene at 130 m/s run to ``--scene-us`` us per law: CPU time, steps and the
   CPU time per specimen element-step, with the ratio of steps to ``ch`` (the dynamic law
   must not shrink the global step: its sub-steps are local).

Laws: ch, ch_full, herrmann, jutzi, epsilon_alpha (defaults of coupling.peer_defaults)
and ch_dynamic at its defaults and with large pores (1e-4 m) and a viscous matrix
(1e3 Pa s), where it sub-steps. CPU times (``time.process_time``) with the load average:
on a shared machine the ratios measured side by side are what counts.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from numba import njit

from coupling.resolve import resolve_law
from macro.material.build import porous_point
from macro.material.library import get_material
from macro.material.porous import porous_update

LAWS = {"ch": "ch", "ch_full": "ch_full", "herrmann": "herrmann", "jutzi": "jutzi",
        "epsilon_alpha": "epsilon_alpha", "ch_dynamic": "ch_dynamic",
        "ch_dynamic (a0 1e-4 m, 1e3 Pa s)": {"law": "ch_dynamic", "pore_radius": 1e-4,
                                              "viscosity": 1e3}}


@njit(cache=True)
def _path(params, state, Js, dt):
    acc = 0.0
    for i in range(Js.shape[0]):
        s11, _, _, _, c = porous_update(params, state, Js[i], 0.0, 0.0, 1.0, 1.0, dt)
        acc += s11 + c
    return acc


def kernel_ns(point, repeat=3):
    Js = np.concatenate([np.linspace(1.0, 0.75, 4001)[1:], np.linspace(0.75, 0.8, 200)])
    best = np.inf
    for _ in range(repeat + 1):
        st = point.state0.copy()
        t = time.process_time()
        _path(point.params, st, Js, 5e-9)
        best = min(best, time.process_time() - t)
    return best / Js.size * 1e9


def scene_cost(rve, t_end):
    from macro.scene import build_simulation, packaged_scene

    scene = packaged_scene("paper").edit({"rve": rve})
    sim, _ = build_simulation(scene, law_resolver=resolve_law)
    n = sim.bodies[[b.name for b in sim.bodies].index("specimen")].elements
    t = time.process_time()
    sim.advance_to(t_end)
    cpu = time.process_time() - t
    return cpu, sim.steps, cpu / (sim.steps * n) * 1e9


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene-us", type=float, default=20.0)
    args = ap.parse_args(argv)
    mat = get_material("nial_30_70")
    print(f"load average before: {open('/proc/loadavg').read().split()[:3]}")
    rows = []
    for name, value in LAWS.items():
        kind, params, _ = resolve_law(value, mat)
        point = porous_point(mat, law=(kind, params), heating="all")
        kernel_ns(point, repeat=0)  # compile
        scene_cost(value, 1e-6)  # compile the bar kernels for this law
        rows.append((name, kernel_ns(point), *scene_cost(value, args.scene_us * 1e-6)))
    base = rows[0]
    print("\n| law | kernel [ns/update] | ratio to ch | scene CPU [s] | steps | steps / ch's "
          "| scene [ns/specimen element-step] | ratio to ch |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, k_ns, cpu, steps, e_ns in rows:
        print(f"| {name} | {k_ns:.0f} | {k_ns / base[1]:.2f} | {cpu:.2f} | {steps} | "
              f"{steps / base[3]:.3f} | {e_ns:.0f} | {e_ns / base[4]:.2f} |")
    print(f"\nload average after: {open('/proc/loadavg').read().split()[:3]}")


if __name__ == "__main__":
    main()
