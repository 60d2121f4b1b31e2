"""Benchmark of the 1D impact solver on the paper's 130 m/s scene.

Prints: CPU and wall time of the whole run after compilation (porosity table, the
scene default, heating "all" and "off"; and the porosity solve); the cost per frame of
the result file (one flush per frame vs the default buffering); ns per element-step of each
material (each body alone, driven at 130 m/s against a rigid wall); the numba /
NumPy-reference ratio measured in the same process on a shortened run; the cost of
the optional pieces against the base (heating off, porosity table): heating, artificial
viscosity, the porosity solve, the result file recording only the interface or everything.
Also: the paper run beside a bare elastic kernel of the same geometry (every body
Hencky-elastic with its own density and modulus, no viscosity, the same contacts), as
ns per element update and their ratio from one run; and the step policies (one group
with the paper's penalty, penalty "auto", tie; subcycled) as element updates and CPU.
Results are recorded in docs/performance_impact.md.

    .venv/bin/python benchmarks/impact.py [--quick]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile
import time
from pathlib import Path

from macro.bar.solver import Simulation
from macro.results import ResultsWriter
from macro.scene import build_simulation, paper_scene


def _paper(heating="all", record=None, mode="table", viscosity=None, backend="numba"):
    """The packaged paper scene (130 m/s) with the specimen's heating and porosity_solver
    set (mode "table" is the scene default)."""
    changes = {"heating": heating, "porosity_solver": mode}
    if record is not None or heating != "all":
        rec = record if record is not None else ["pressure", "alpha", "porosity"]
        changes["body.specimen.record"] = rec
    scene = paper_scene(changes)
    text = scene.text
    sim, _ = build_simulation(scene, backend=backend)
    if viscosity is not None:
        sim.body_table.visc[:] = viscosity
    return sim, text


def timed_run(sim, t_end, writer=None, interval=0.5e-6, cpu=False):
    """Wall time [s] of the run after compilation (and its CPU time if ``cpu``).

    On the shared machine the CPU time (time.process_time, one thread) is the better
    measure: it does not count the time the process waits for a core.
    """
    sim.advance_to(1e-8)  # compile (or load from cache) outside the timing
    t0 = time.perf_counter()
    c0 = time.process_time()
    if writer is None:
        sim.advance_to(t_end)
    else:
        sim.run(t_end, interval, writer=writer)
    wall = time.perf_counter() - t0
    if cpu:
        return wall, time.process_time() - c0
    return wall


def per_material(steps=4000, dt=5e-9):
    sim, _ = _paper()
    out = {}
    for b in sim.bodies:
        body = dataclasses.replace(b, velocity=130.0, fixed_end="back", record=())
        best = float("inf")
        for _ in range(3):  # best of 3, CPU time
            s = Simulation([body], [], dt=dt)
            s.advance_to(dt)
            t0 = time.process_time()
            s.advance_to(dt * (steps + 1))
            best = min(best, (time.process_time() - t0) / (s.steps - 1) / body.elements * 1e9)
        out[b.name] = best
    return out


def specimen_breakdown(n=100_000, dt=1e-9):
    """ns per update of the specimen's pieces along a monotone compaction J: 1 -> 0.72."""
    import numpy as np
    from numba import njit

    from macro.material import porous as sp
    from macro.material.build import porous_point
    from macro.material.library import get_material
    from macro.material.porosity.algorithm1 import porosity_update
    from macro.material.porosity.params import PorositySolver
    from macro.material.strength import j2_update

    @njit(cache=False)
    def full(params, state, Js, dt):
        acc = 0.0
        for J in Js:
            acc += sp.porous_update(params, state, J, 0.0, 0.0, 1.0, 1.0, dt)[0]
        return acc

    @njit(cache=False)
    def por(params, state, Js, dt):
        e0, l0 = int(params[sp.SP_EOS_OFF]), int(params[sp.SP_LAW_OFF])
        ep = params[e0:e0 + int(params[sp.SP_EOS_N])]
        law = params[l0:l0 + int(params[sp.SP_LAW_N])]
        acc = 0.0
        for J in Js:
            acc += porosity_update(ep, int(params[sp.SP_KIND]), law, J, state)[0]
        return acc

    @njit(cache=False)
    def j2(params, state, Js, dt):
        j0 = int(params[sp.SP_J2_OFF])
        j2p = params[j0:j0 + int(params[sp.SP_J2_N])]
        acc = 0.0
        for J in Js:
            acc += j2_update(j2p, state, J, 0.0, 0.0, 1.0, 1.0, dt, 30e9)[0]
        return acc

    m = get_material("nial_30_70")
    Js = np.linspace(1.0, 0.72, n)
    out = {}
    for mode in ("solve", "table"):
        for heating in ("off", "all"):
            point = porous_point(m, (0, m.crush_params()), heating, PorositySolver(mode))
            params, st0 = point.params, point.states(1)
            ns = int(params[sp.SP_J2_STATE])
            cases = [("porous_update", full, slice(None))]
            if heating == "off":
                cases += [("porosity_update", por, slice(0, ns)), ("j2_update", j2, slice(ns, None))]
            for name, fn, cols in cases:
                fn(params, st0[0, cols].copy(), Js[:10], dt)
                state = st0[0, cols].copy()
                t0 = time.process_time()
                fn(params, state, Js, dt)
                out[(mode, heating, name)] = (time.process_time() - t0) / n * 1e9
    return out


def bare_elastic(scene, sim):
    """The scene's geometry with every body Hencky-elastic with the density and the
    uniaxial-strain modulus rho0 c^2 of its material at rest (c from ``sim``, nu = 0.3), no
    artificial viscosity, the same contacts: the floor the kernels cost without physics."""
    from macro.bar.bodies import elastic_body
    from macro.bar.solver import Contact

    nu = 0.3
    bodies, x = [], -scene.bodies[0].length
    for k, b in enumerate(scene.bodies):
        rho = float(sim.body_table.rho0[k])
        M = rho * float(sim.c_el[sim.body_elements(k)][0]) ** 2
        E = M * (1 + nu) * (1 - 2 * nu) / (1 - nu)
        bodies.append(elastic_body(b.name, x, b.length, b.elements, rho, E, nu,
                                   velocity=b.velocity, viscosity=0.0))
        x += b.length
    contacts = [Contact(c.between[0], c.between[1], c.stiffness, kind=c.kind)
                for c in scene.contacts]
    return Simulation(bodies, contacts)


def step_policies(t_end):
    """(label, element updates, CPU s) of the paper run under each contact and step policy
    (best of two)."""
    policies = {
        "one group, paper penalty": {},
        "one group, penalty auto": {"stiffness": "auto"},
        "one group, tie": {"contact.projectile__plunger.kind": "tie",
                           "contact.plunger__specimen.kind": "tie"},
        "subcycled, penalty auto": {"stiffness": "auto", "run.subcycle": True},
        "subcycled, tie": {"contact.projectile__plunger.kind": "tie",
                           "contact.plunger__specimen.kind": "tie", "run.subcycle": True},
    }
    out = []
    for label, changes in policies.items():
        best = float("inf")
        for _ in range(2):
            sim, _ = build_simulation(paper_scene(changes))
            best = min(best, timed_run(sim, t_end, cpu=True)[1])
        out.append((label, sim.element_updates, best))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="30 us instead of 150 us")
    args = ap.parse_args()
    t_end = 30e-6 if args.quick else 150e-6

    print(f"load average {os.getloadavg()[0]:.1f} (2 cores shared)")
    for heating, mode in (("all", "table"), ("off", "table"), ("all", "solve")):
        best = (float("inf"), float("inf"))
        for _ in range(2):  # best of 2 (CPU)
            sim, _ = _paper(heating=heating, mode=mode)
            wall, cpu = timed_run(sim, t_end, cpu=True)
            best = min(best, (cpu, wall))
        cpu, wall = best
        ne = sim.mesh.l0.size
        print(f"paper scene 130 m/s, heating {heating}, porosity {mode}, {t_end * 1e6:.0f} us: "
              f"wall {wall:.2f} s, CPU {cpu:.2f} s, {sim.steps} steps, {ne} elements, "
              f"{cpu / sim.steps / ne * 1e9:.0f} ns CPU per element-step (mean)")

    scene = paper_scene()
    paper, _ = build_simulation(scene)
    bare = bare_elastic(scene, paper)
    cpu_p = timed_run(paper, t_end, cpu=True)[1]
    cpu_b = timed_run(bare, t_end, cpu=True)[1]
    ns_p = cpu_p / paper.element_updates * 1e9
    ns_b = cpu_b / bare.element_updates * 1e9
    print(f"paper run {ns_p:.0f} ns CPU per element update ({cpu_p:.2f} s), bare elastic "
          f"kernel of the same geometry {ns_b:.1f} ns ({cpu_b:.2f} s): ratio {ns_p / ns_b:.0f}x")
    print(f"step and contact policies, {t_end * 1e6:.0f} us (element updates, CPU best of 2):")
    for label, updates, cpu in step_policies(t_end):
        print(f"  {label:<28s} {updates:10d} {cpu:6.2f} s")

    sim, text = _paper()
    sim.advance_to(1e-8)
    with tempfile.TemporaryDirectory() as d:
        for label, kw in (("one flush per frame", dict(flush_frames=1, flush_seconds=1e9)),
                          ("default buffering", {})):
            try:
                w = ResultsWriter(Path(d) / "f.h5", sim, scene_text=text, **kw)
            except TypeError:  # a ResultsWriter without buffering (older code)
                if kw:
                    continue
                w = ResultsWriter(Path(d) / "f.h5", sim, scene_text=text)
            c0 = time.process_time()
            for _ in range(300):
                w.write_frame(sim)
            w.complete()
            print(f"result file, {label}: {(time.process_time() - c0) / 300 * 1e3:.2f} ms CPU "
                  "per frame (paper scene, everything recorded, 300 frames)")

    for name, ns in per_material().items():
        print(f"  {name:<10s} {ns:7.0f} ns CPU per element-step (alone, 130 m/s into a wall)")

    print("specimen pieces along a monotone compaction (ns CPU per update):")
    for (mode, heating, name), ns in specimen_breakdown().items():
        print(f"  porosity {mode:<5s} heating {heating:<3s} {name:<16s} {ns:6.0f}")

    t_short = 0.3e-6
    a, _ = _paper()
    b, _ = _paper(backend="reference")
    wa = timed_run(a, t_short, cpu=True)[1]
    wb = timed_run(b, t_short, cpu=True)[1]
    print(f"numba / NumPy reference, {t_short * 1e6:.1f} us ({a.steps} steps): "
          f"numba {wa / a.steps * 1e6:.1f} us/step, reference {wb / b.steps * 1e6:.0f} us/step"
          " (CPU),"
          f" ratio {wb / b.steps / (wa / a.steps):.0f}x")

    t_opt = min(t_end, 60e-6)
    repeats = 3
    configs = {
        "base (heating off, no file)": dict(heating="off"),
        "heating all": dict(heating="all"),
        "heating plastic": dict(heating="plastic"),
        "no artificial viscosity": dict(heating="off", viscosity=0.0),
        "porosity solve (Illinois)": dict(heating="off", mode="solve"),
        "file, interface only": dict(heating="off", record=[]),
        "file, record everything": dict(heating="off", record=[
            "pressure", "alpha", "porosity", "stress_xx", "stress_yy", "plastic_strain"]),
        "base again (order check)": dict(heating="off"),
    }
    best = {k: float("inf") for k in configs}
    with tempfile.TemporaryDirectory() as d:
        for _ in range(repeats):  # interleaved, so that load drifts hit every config
            for label, kw in configs.items():
                s, text = _paper(**kw)
                if label.startswith("file"):
                    with ResultsWriter(Path(d) / "r.h5", s, scene_text=text) as w:
                        wall = timed_run(s, t_opt, writer=w, cpu=True)[1]
                else:
                    wall = timed_run(s, t_opt, cpu=True)[1]
                best[label] = min(best[label], wall)
    w0 = best["base (heating off, no file)"]
    print(f"optional pieces over {t_opt * 1e6:.0f} us, CPU s, best of {repeats} interleaved runs:")
    for label, w in best.items():
        print(f"  {label:<28s} {w:.2f} s ({(w / w0 - 1) * 100:+.0f} %)")


if __name__ == "__main__":
    main()
