"""Benchmark of the 2D explicit solver beside the 1D one, in one run.

Prints ns per element-step (CPU time) of the 2D solver for an elastic, a J2 metal and the
porous specimen (40 x 80 elements under a piston, each after compilation), of the 1D
solver for the same three materials (800 elements, the same kind of piston: a
heavy rigid-like body), the 2D/1D ratios, the numba / NumPy-twin ratio of the 2D solver
on a small mesh, and with ``--paper`` the CPU time of the paper's quasi-3D case (3200
elements, 150 us; its 1D piston source run first) with what set its time step; the load
average beside every number. Results: docs/model/plane.md ("Cost").

    .venv/bin/python benchmarks/plane.py [--paper] [--quick]
"""

from __future__ import annotations

import argparse
import os
import time

from macro.bar.bodies import material_body
from macro.bar.solver import Contact, Simulation
from macro.material.build import material_point
from macro.material.library import ElasticMaterial, get_material
from macro.material.porosity.params import PorositySolver
from macro.plane.bodies import Body
from macro.plane.boundary import Drive, Fix, constant_velocity
from macro.plane.mesh import rectangle_mesh
from macro.plane.solver import PlaneSimulation

MATERIALS = {
    "elastic": (get_material("delrin_steel"), 5.0),
    "j2_metal": (get_material("copper_kamoulakos"), 60.0),
    "porous": (get_material("nial_30_70"), 130.0),
}


def load():
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def _point(material):
    if material.name == "nial_30_70":
        return material_point(material, heating="all", solver=PorositySolver("table"))
    return material_point(material)


def plane_cost(name, t_end=5e-6, backend="numba", shape=(40, 80)):
    """ns per element-step of the 2D solver: a block (10 x 20 mm) on rollers under a
    piston at the material's speed."""
    material, v = MATERIALS[name]
    sim = PlaneSimulation([Body("s", rectangle_mesh((0, 0), (0.01, 0.02), shape),
                                _point(material))],
                          fixes=[Fix("s.left", "x"), Fix("s.right", "x"), Fix("s.bottom", "y")],
                          drives=[Drive("s.top", "y", constant_velocity(-v))],
                          backend=backend)
    sim.advance_to(t_end / 50)  # compile outside the timing
    s0, c0 = sim.steps, time.process_time()
    sim.advance_to(t_end)
    cpu = time.process_time() - c0
    return 1e9 * cpu / ((sim.steps - s0) * sim.mesh.conn.shape[0]), sim


def bar_cost(name, t_end=5e-6, elements=800):
    """ns per element-step of the 1D solver: the same material, 20 mm, hit by a heavy
    stiff body at the same speed (a piston)."""
    material, v = MATERIALS[name]
    driver = material_body("piston", -0.005, 0.005, 10,
                           ElasticMaterial(name="heavy", rho=1e7, E=2e12, nu=0.3),
                           velocity=v)
    body = material_body("s", 0.0, 0.02, elements, material, fixed_end="back",
                         heating="all" if material.name == "nial_30_70" else "off",
                         solver=PorositySolver("table")) \
        if material.name == "nial_30_70" else material_body("s", 0.0, 0.02, elements,
                                                            material, fixed_end="back")
    sim = Simulation([driver, body], [Contact("piston", "s", 1e16)])
    sim.advance_to(t_end / 50)
    s0, c0 = sim.steps, time.process_time()
    sim.advance_to(t_end)
    cpu = time.process_time() - c0
    return 1e9 * cpu / ((sim.steps - s0) * (elements + 10))


def paper_case():
    """CPU [s] of the quasi-3D case (2D part only), steps, elements, step limiter."""
    from macro.plane.build import build_plane_simulation
    from macro.scene import packaged_scene_text, parse_scene

    one_d = {}
    scene = parse_scene(packaged_scene_text("paper_quasi3d"))
    build_plane_simulation(scene, one_d=one_d)  # compiles the 1D kernels, fills one_d
    c0 = time.process_time()
    sim, _ = build_plane_simulation(scene, one_d={})  # the 1D paper run again, timed
    c1d = time.process_time() - c0
    sim, _ = build_plane_simulation(scene, one_d=one_d)
    sim.advance_to(1e-8)
    c0 = time.process_time()
    sim.run(scene.run["t_end"], scene.run["output_interval"])
    return time.process_time() - c0, c1d, sim


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--paper", action="store_true", help="also time the quasi-3D case")
    ap.add_argument("--quick", action="store_true", help="shorter runs")
    args = ap.parse_args(argv)
    t_end = 2e-6 if args.quick else 5e-6
    print(f"# 2D explicit solver, ns per element-step (CPU), load {load()}")
    print("| material | 2D (40 x 80) | 1D (810) | 2D / 1D | step set by (2D) |")
    print("| --- | --- | --- | --- | --- |")
    for name in MATERIALS:
        c2, sim = plane_cost(name, t_end)
        c1 = bar_cost(name, t_end)
        print(f"| {name} | {c2:.0f} | {c1:.0f} | {c2 / c1:.2f} | {sim.time_step_limiter()} |")
    print(f"(load {load()})")
    small = (4, 8)
    cn, _ = plane_cost("porous", 1e-6, "numba", small)
    cr, _ = plane_cost("porous", 1e-6, "reference", small)
    print(f"numba / NumPy twin (porous, 4 x 8): {cr / cn:.0f}x faster (load {load()})")
    if args.paper:
        cpu, c1d, sim = paper_case()
        e = sim.energies()
        print(f"quasi-3D case: {sim.mesh.conn.shape[0]} elements, {sim.steps} steps, CPU "
              f"{cpu:.2f} s (2D), {1e9 * cpu / (sim.steps * sim.mesh.conn.shape[0]):.0f} ns "
              f"per element-step; the 1D paper run (its piston) {c1d:.2f} s, ratio "
              f"{cpu / c1d:.1f}; step set by "
              f"{sim.time_step_limiter()}; hourglass / internal "
              f"{abs(e['hourglass']) / e['internal']:.1e} (load {load()})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
