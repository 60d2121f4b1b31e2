"""Build a :class:`macro.plane.solver.PlaneSimulation` from a parsed 2D scene.

``build_plane_simulation(scene, law_resolver, one_d)`` meshes the bodies, resolves the RVE
laws of porous bodies (as ``macro.scene.build_simulation``: "ch", "ch_full", "dense", or
``law_resolver`` for law files and recipes), and makes the fixes, pistons, walls and
contacts. A piston ``from_1d`` runs that 1D scene (``macro.scene``; or reads a 1D result
file) unless ``one_d`` already holds its history, and fits it (``macro.plane.piston``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from macro.material.build import material_point, resolve_law
from macro.material.library import PorousMaterial
from macro.material.porosity.params import PorositySolver
from macro.plane.bodies import Body
from macro.plane.boundary import (
    Drive,
    Fix,
    Wall,
    constant_velocity,
    displacement_table,
    polynomial_displacement,
    velocity_table,
)
from macro.plane.contact import Contact
from macro.plane.mesh import read_mesh, rectangle_mesh
from macro.plane.piston import fit_polynomial_piston, scaled, table_piston
from macro.plane.scene import PlaneScene
from macro.plane.solver import PlaneSimulation


class _History:
    """A writer that keeps every body's node positions per frame in memory."""

    def __init__(self):
        self.time, self.x = [], []

    def write_frame(self, sim):
        self.time.append(sim.t)
        self.x.append(sim.x.copy())

    def complete(self):
        pass

    def fail(self, message):  # the run raises the error itself
        pass


def one_d_history(source: str, body: str, node: int):
    """(t [s], u [m]) of node ``node`` of body ``body`` of a 1D run: ``source`` a 1D result
    file (.h5, ``macro.results``) or a 1D scene (a file or a packaged name), run here."""
    if source.endswith(".h5"):
        from macro.results import read_results

        res = read_results(source)
        if body not in res.bodies:
            raise ValueError(f"from_1d {source!r}: body {body!r} not in the result; bodies "
                             f"are {list(res.bodies)}")
        return res.time.copy(), res.bodies[body].displacement[:, node].copy()
    from macro.scene import build_simulation, load_scene, packaged_scene_text, parse_scene

    p = Path(source)
    scene = load_scene(p) if p.is_file() else parse_scene(packaged_scene_text(source))
    sim, _ = build_simulation(scene)
    names = [b.name for b in sim.bodies]
    if body not in names:
        raise ValueError(f"from_1d {source!r}: body {body!r} not in the scene; bodies are "
                         f"{names}")
    hist = _History()
    sim.run(scene.run.t_end, scene.run.output_interval, writer=hist)
    k = names.index(body)
    i = np.arange(sim.node_offset[k], sim.node_offset[k + 1])[node]
    x = np.array(hist.x)[:, i]
    return np.array(hist.time), x - sim.X[i]


def motion_curve(spec: dict, t_end: float, one_d: dict | None = None):
    """(MotionCurve, info) of a parsed boundary's velocity or displacement."""
    if "velocity" in spec:
        v = spec["velocity"]
        if isinstance(v, dict):
            t, vv = np.array(v["table"]).T
            return velocity_table(t, vv), {"fit": "velocity_table"}
        return constant_velocity(v), {"fit": "velocity"}
    d = spec["displacement"]
    if "polynomial" in d:
        return polynomial_displacement(d["polynomial"], d["until"]), {"fit": "polynomial"}
    if "table" in d:
        t, u = np.array(d["table"]).T
        return displacement_table(t, u), {"fit": "displacement_table"}
    key = (d["from_1d"], d["body"], d["node"])
    if one_d is not None and key in one_d:
        t, u = one_d[key]
    else:
        t, u = one_d_history(*key)
        if one_d is not None:
            one_d[key] = (t, u)
    if t[-1] < t_end * (1.0 - 1e-9):
        raise ValueError(f"from_1d {d['from_1d']!r}: the 1D history ends at {t[-1]:.6g} s, "
                         f"before t_end = {t_end:.6g} s of the 2D scene")
    if d["fit"] == "polynomial":
        curve, info = fit_polynomial_piston(t, u, d["degree"], d["interval"])
    else:
        curve, info = table_piston(t, u)
    info.update(source=d["from_1d"], body=d["body"], node=d["node"], scale=d["scale"])
    return scaled(curve, d["scale"]), info


def _body(b: dict, material, axisym, law_resolver):
    if "mesh" in b:
        mesh = read_mesh(b["mesh"])
    else:
        mesh = rectangle_mesh(b["origin"], b["size"], b["elements"])
    info = None
    if isinstance(material, PorousMaterial):
        kind, params, info = resolve_law(b["rve"], material, law_resolver)
        point = material_point(material, law=(kind, params), heating=b["heating"],
                               solver=PorositySolver(b["porosity_solver"],
                                                     n_table=b["n_table"]),
                               info=info)
    else:
        point = material_point(material)
    body = Body(name=b["name"], mesh=mesh, point=point, velocity=tuple(b["velocity"]),
                viscosity=b["viscosity"], bulk_viscosity=tuple(b["bulk_viscosity"]),
                hourglass=b["hourglass"], hourglass_viscosity=b["hourglass_viscosity"],
                record=tuple(b["record"]))
    if axisym and np.any(mesh.X[:, 0] < 0.0):
        raise ValueError(f"body '{b['name']}': nodes at r < 0 in an axisymmetric scene")
    return body, info


def build_plane_simulation(scene: PlaneScene, law_resolver=None, backend="numba",
                           one_d: dict | None = None):
    """(PlaneSimulation, info) of a parsed 2D scene. info = {"laws": per porous body the
    resolved RVE law, "pistons": per driven node set the motion and its fit}.
    ``one_d``: a dict (source, body, node) -> (t, u) of 1D histories already computed
    (filled with any this build computes)."""
    axisym = scene.geometry == "axisymmetric"
    bodies, laws = [], {}
    for b in scene.bodies:
        body, law = _body(b, scene.materials[b["name"]], axisym, law_resolver)
        bodies.append(body)
        if law is not None:
            laws[b["name"]] = law
    fixes, drives, pistons = [], [], {}
    for bc in scene.data["boundary"]:
        if "fix" in bc:
            fixes.append(Fix(bc["nodes"], bc["fix"]))
            continue
        curve, info = motion_curve(bc, scene.run["t_end"], one_d)
        drives.append(Drive(bc["nodes"], bc["component"], curve))
        pistons[f"{bc['nodes']}.{bc['component']}"] = info
    walls = [Wall(w["name"], tuple(w["nodes"]), tuple(w["point"]), tuple(w["normal"]),
                  w.get("stiffness"), w["friction"], w["damping"])
             for w in scene.data["wall"]]
    contacts = [Contact(c["slave"], c["master"], c.get("stiffness"), c["friction"],
                        c["damping"]) for c in scene.data["contact"]]
    sim = PlaneSimulation(bodies, geometry=scene.geometry, fixes=fixes, drives=drives,
                          walls=walls, contacts=contacts, dt_safety=scene.run["dt_safety"],
                          dt=scene.run.get("dt"), backend=backend)
    return sim, {"laws": laws, "pistons": pistons}
