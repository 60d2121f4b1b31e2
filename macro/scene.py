"""Scene files (TOML, DESIGN.md section 4) -> bodies, contacts and run settings.

```toml
[run]
t_end = 150e-6            # s
output_interval = 0.5e-6  # s
dt_safety = 0.8           # optional, 0 < s <= 1
dt = 1e-9                 # optional fixed step [s]; refused if above the stable step
area = 4e-5               # optional A0 [m2]

[[body]]                  # bodies in the order of impact, laid end to end
name = "projectile"
length = 0.32             # m
elements = 320
velocity = 130.0          # m/s
material = "delrin_steel"
viscosity = 0.1           # optional C of eta = C rho c h (0 = none)
record = ["stress_xx"]    # optional element fields to write

[[contact]]               # optional; default: every consecutive pair
between = ["projectile", "plunger"]
stiffness = 1e16          # N/m3
```

Porous bodies also take ``rve`` ("ch" Carroll-Holt, "ch_full", "dense", or anything a
caller-supplied resolver understands, e.g. a law file; or a non-empty table of scalars,
handed to the resolver as a dict, e.g. a packing recipe for ``coupling.resolve``:

```toml
[body.rve]                # after the body's [[body]] line; or inline:
lattice = "bcc"           # rve = {lattice = "bcc", cells = 2, kappa = 530e6, m = 3}
cells = 2
kappa = 530e6
m = 3
```

the canonical text writes it inline with sorted keys), ``beta_c``, ``heating``
("off" | "plastic" | "shock" | "all"), ``porosity_solver`` ("table", the default:
PCHIP tables of the loading branch, 512 knots, 1.8e-11 m from the exact solve on the
130 m/s interface history against 2.1e-6 m of mesh error, see
docs/performance_impact.md; or "solve": a bracketed solve of Algorithm 1 per update),
``n_table`` (knots of those tables, an integer 16 <= n_table <= 65536, default 512;
only with ``porosity_solver = "table"``; left out of the canonical text at its default)
and ``fixed_end`` ("none" | "front" | "back").
Any other key of a body must be a field of its material (e.g. ``sigma_0``, ``tmd``,
``E``): an override. Unknown keys are errors naming the key and the body.
Default contact stiffness: K2 = 1e14 N/m3 when the body behind or ahead is porous,
K1 = 1e16 N/m3 otherwise (Section 4.1).
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from macro.material.library import PorousMaterial, get_material
from macro.material.porosity.params import N_TABLE_DEFAULT, N_TABLE_MAX, N_TABLE_MIN

K1_DEFAULT = 1e16
"""Projectile-plunger penalty stiffness [N/m3] (Section 4.1)."""
K2_DEFAULT = 1e14
"""Plunger-specimen penalty stiffness [N/m3] (Section 4.1)."""

RUN_KEYS = {"t_end", "output_interval", "dt_safety", "dt", "area"}
BODY_KEYS = {"name", "length", "elements", "velocity", "material", "rve", "beta_c",
             "viscosity", "heating", "record", "fixed_end", "porosity_solver", "n_table"}
CONTACT_KEYS = {"between", "stiffness"}
HEATING = ("off", "plastic", "shock", "all")


@dataclass(frozen=True)
class Scene:
    """A parsed, validated scene; ``text`` is the TOML that made it."""

    text: str
    run: dict
    bodies: tuple
    contacts: tuple

    def body(self, name):
        for b in self.bodies:
            if b["name"] == name:
                return b
        raise ValueError(f"body {name!r} not in scene; bodies are "
                         f"{[b['name'] for b in self.bodies]}")


def _num(where, key, value, lo=None, lo_open=True, integer=False):
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{where}: {key} = {value!r} must be a number")
    if not math.isfinite(value):
        raise ValueError(f"{where}: {key} = {value} is out of range; allowed finite")
    if integer and int(value) != value:
        raise ValueError(f"{where}: {key} = {value} is out of range; allowed an integer")
    if lo is not None and (value <= lo if lo_open else value < lo):
        op = ">" if lo_open else ">="
        raise ValueError(f"{where}: {key} = {value} is out of range; allowed {op} {lo}")
    return int(value) if integer else float(value)


def _check_rve(where, rve):
    """A body's ``rve``: a non-empty string (a law name or file, or recipe text), or a
    non-empty table of scalars (a packing recipe as a TOML table, passed on to the law
    resolver unread, which checks its keys); returned as a str or a new dict."""
    if isinstance(rve, str):
        if not rve:
            raise ValueError(f"{where}: rve = ''; allowed a non-empty string or a "
                             "non-empty table")
        return rve
    if not isinstance(rve, dict):
        raise ValueError(f"{where}: rve = {rve!r}; allowed a non-empty string or a "
                         "non-empty table")
    if not rve:
        raise ValueError(f"{where}: rve = {{}} is an empty table; allowed a non-empty "
                         "table of recipe keys, e.g. {lattice = 'bcc', cells = 2}")
    for k, v in rve.items():
        if not isinstance(k, str) or not k:
            raise ValueError(f"{where}: rve key {k!r}; allowed non-empty strings")
        if isinstance(v, float) and not math.isfinite(v):
            raise ValueError(f"{where}: rve.{k} = {v} is out of range; allowed finite")
        if not isinstance(v, str | bool | int | float):
            raise ValueError(f"{where}: rve.{k} = {v!r}; allowed a string, number or "
                             "boolean (the rve table holds scalars only)")
    return dict(rve)


def _material_fields(material):
    return {f.name for f in dataclasses.fields(material) if f.init and f.name != "name"}


def parse_scene(text: str) -> Scene:
    """Parse and validate scene TOML text (ValueError naming key and body)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"scene is not valid TOML: {exc}") from None
    # [2D hook] [run] geometry: "bar" (default) = this 1D parser; "plane_strain",
    # "axisymmetric" -> macro.plane.scene (which imports nothing from this module)
    geometry = data.get("run", {}).get("geometry", "bar") if isinstance(data.get("run"), dict) \
        else "bar"
    if geometry != "bar":
        from macro.plane.scene import parse_plane_scene

        return parse_plane_scene(text)
    unknown = set(data) - {"run", "body", "contact"}
    if unknown:
        raise ValueError(f"unknown scene key(s) {sorted(unknown)}; allowed run, body, contact")
    run = {k: v for k, v in data.get("run", {}).items() if k != "geometry"}
    for k in run:
        if k not in RUN_KEYS:
            raise ValueError(f"[run]: unknown key {k!r}; allowed {sorted(RUN_KEYS)}")
    for k in ("t_end", "output_interval"):
        if k not in run:
            raise ValueError(f"[run]: {k} is required")
        run[k] = _num("[run]", k, run[k], 0.0)
    if run["output_interval"] > run["t_end"]:
        raise ValueError(f"[run]: output_interval = {run['output_interval']} s is out of "
                         f"range; allowed <= t_end = {run['t_end']} s")
    run["dt_safety"] = _num("[run]", "dt_safety", run.get("dt_safety", 0.8), 0.0)
    if run["dt_safety"] > 1.0:
        raise ValueError(f"[run]: dt_safety = {run['dt_safety']} is out of range; "
                         "allowed 0 < dt_safety <= 1")
    if "dt" in run:
        run["dt"] = _num("[run]", "dt", run["dt"], 0.0)
    run["area"] = _num("[run]", "area", run.get("area", 4e-5), 0.0)

    raw_bodies = data.get("body", [])
    if not raw_bodies:
        raise ValueError("scene has no [[body]]")
    bodies = []
    names = []
    for j, rb in enumerate(raw_bodies):
        b = dict(rb)
        name = b.get("name", f"body{j}")
        where = f"body '{name}'"
        if not isinstance(name, str) or not name or "/" in name or "__" in name:
            raise ValueError(f"body {j}: name = {name!r}; allowed a non-empty string "
                             "without '/' or '__'")
        if name in names:
            raise ValueError(f"{where}: name is used twice")
        names.append(name)
        for k in ("length", "elements", "material"):
            if k not in b:
                raise ValueError(f"{where}: {k} is required")
        material = get_material(b["material"])
        overrides = {k: b[k] for k in b if k not in BODY_KEYS}
        allowed = _material_fields(material)
        for k in overrides:
            if k not in allowed:
                raise ValueError(f"{where}: unknown key {k!r}; allowed {sorted(BODY_KEYS)} "
                                 f"or a field of material {b['material']!r}: {sorted(allowed)}")
            overrides[k] = _num(where, k, overrides[k])
        b["length"] = _num(where, "length", b["length"], 0.0)
        b["elements"] = _num(where, "elements", b["elements"], 1, lo_open=False, integer=True)
        b["velocity"] = _num(where, "velocity", b.get("velocity", 0.0))
        b["viscosity"] = _num(where, "viscosity", b.get("viscosity", 0.1), 0.0, lo_open=False)
        porous = isinstance(material, PorousMaterial)
        if not porous:
            for k in ("rve", "heating", "porosity_solver", "n_table"):
                if k in b:
                    raise ValueError(f"{where}: key {k!r} applies only to porous materials")
        b["beta_c"] = _num(where, "beta_c", b.get("beta_c", 0.0), 0.0, lo_open=False)
        if b["beta_c"] > 1.0:
            raise ValueError(f"{where}: beta_c = {b['beta_c']} is out of range; allowed "
                             "0 <= beta_c <= 1")
        if porous:
            b["rve"] = _check_rve(where, b.get("rve", "ch"))
            b.setdefault("heating", "off")
            if b["heating"] not in HEATING:
                raise ValueError(f"{where}: heating = {b['heating']!r}; allowed {HEATING}")
            b.setdefault("porosity_solver", "table")
            if b["porosity_solver"] not in ("solve", "table"):
                raise ValueError(f"{where}: porosity_solver = {b['porosity_solver']!r}; "
                                 "allowed 'solve', 'table'")
            if "n_table" in b and b["porosity_solver"] != "table":
                raise ValueError(f"{where}: n_table = {b['n_table']!r} applies only with "
                                 "porosity_solver = 'table'")
            n_tab = _num(where, "n_table", b.get("n_table", N_TABLE_DEFAULT), integer=True)
            if not N_TABLE_MIN <= n_tab <= N_TABLE_MAX:
                raise ValueError(f"{where}: n_table = {n_tab} is out of range; allowed an "
                                 f"integer {N_TABLE_MIN} <= n_table <= {N_TABLE_MAX}")
            b["n_table"] = n_tab
        b.setdefault("fixed_end", "none")
        if b["fixed_end"] not in ("none", "front", "back"):
            raise ValueError(f"{where}: fixed_end = {b['fixed_end']!r}; allowed 'none', "
                             "'front', 'back'")
        rec = b.get("record", [])
        if not isinstance(rec, list) or not all(isinstance(r, str) for r in rec):
            raise ValueError(f"{where}: record = {rec!r}; allowed a list of field names")
        b["record"] = tuple(rec)
        try:
            b["material_obj"] = material.with_overrides(**overrides) if overrides else material
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
        b["overrides"] = overrides
        bodies.append(b)

    contacts = []
    raw_contacts = data.get("contact")
    if raw_contacts is None:
        raw_contacts = [{"between": [names[j], names[j + 1]]} for j in range(len(names) - 1)]
    for rc in raw_contacts:
        for k in rc:
            if k not in CONTACT_KEYS:
                raise ValueError(f"[[contact]]: unknown key {k!r}; allowed {sorted(CONTACT_KEYS)}")
        pair = rc.get("between")
        if not (isinstance(pair, list) and len(pair) == 2):
            raise ValueError(f"[[contact]]: between = {pair!r}; allowed two body names")
        a, bname = pair
        if a not in names or bname not in names:
            raise ValueError(f"[[contact]] between {pair}: unknown body; bodies are {names}")
        if names.index(bname) != names.index(a) + 1:
            raise ValueError(f"[[contact]] between {pair}: bodies must be consecutive, the "
                             "first behind the second")
        porous = any(isinstance(bodies[names.index(n)]["material_obj"], PorousMaterial)
                     for n in pair)
        K = rc.get("stiffness", K2_DEFAULT if porous else K1_DEFAULT)
        contacts.append({"between": (a, bname),
                         "stiffness": _num(f"[[contact]] {a}__{bname}", "stiffness", K, 0.0)})
    return Scene(text=text, run=run, bodies=tuple(bodies), contacts=tuple(contacts))


def load_scene(path) -> Scene:
    """Read and parse a scene file."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"scene file {str(p)!r} not found")
    return parse_scene(p.read_text())


def packaged_scene_text(name: str = "paper") -> str:
    """The text of a scene shipped with the package (``macro/scenes/<name>.toml``)."""
    folder = resources.files("macro.scenes")
    res = folder.joinpath(f"{name}.toml")
    if not res.is_file():
        names = sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))
        raise ValueError(f"scene {name!r} is neither a scene file nor a packaged scene; "
                         f"packaged: {', '.join(names)}")
    return res.read_text()


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, int | float):
        return repr(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):  # inline table, keys sorted (canonical)
        return "{" + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}"
                               for k, x in sorted(v.items())) + "}"
    raise ValueError(f"cannot write {v!r} to TOML")


def _toml_key(k):
    bare = k and all(c.isascii() and (c.isalnum() or c in "_-") for c in k)
    return k if bare else _toml_value(str(k))


def scene_to_toml(scene: Scene) -> str:
    """Canonical TOML text of a (possibly modified) scene; parse_scene reads it back."""
    lines = ["[run]"]
    for k in ("t_end", "output_interval", "dt_safety", "dt", "area"):
        if k in scene.run:
            lines.append(f"{k} = {_toml_value(scene.run[k])}")
    for b in scene.bodies:
        lines += ["", "[[body]]"]
        for k in ("name", "length", "elements", "velocity", "material", "rve", "beta_c",
                  "viscosity", "heating", "porosity_solver", "n_table", "fixed_end"):
            # n_table at its default is left out: scenes (and run hashes) from before
            # the key existed are unchanged, and a spelled-out default hashes alike
            if k in b and not (k == "n_table" and b[k] == N_TABLE_DEFAULT):
                lines.append(f"{k} = {_toml_value(b[k])}")
        lines.append(f"record = {_toml_value(list(b['record']))}")
        for k, v in b["overrides"].items():
            lines.append(f"{k} = {_toml_value(v)}")
    for c in scene.contacts:
        lines += ["", "[[contact]]", f"between = {_toml_value(list(c['between']))}",
                  f"stiffness = {_toml_value(c['stiffness'])}"]
    return "\n".join(lines) + "\n"


def with_changes(scene: Scene, velocity=None, beta_c=None, elements=None, sigma_0=None,
                 rve=None) -> Scene:
    """A copy with the CLI overrides applied: ``velocity`` of the first body; ``beta_c``,
    ``elements``, ``sigma_0`` and ``rve`` of every porous body. Re-validated; its text
    is the canonical TOML of the result."""
    bodies = [dict(b) for b in scene.bodies]
    if velocity is not None:
        bodies[0]["velocity"] = float(velocity)
    porous = [b for b in bodies if isinstance(b["material_obj"], PorousMaterial)]
    if (beta_c, elements, sigma_0, rve) != (None,) * 4 and not porous:
        raise ValueError("--beta-c/--elements/--sigma0/--rve need a porous body in the scene")
    for b in porous:
        if beta_c is not None:
            b["beta_c"] = float(beta_c)
        if elements is not None:
            b["elements"] = int(elements)
        if rve is not None:
            b["rve"] = dict(rve) if isinstance(rve, dict) else str(rve)
        if sigma_0 is not None:
            b["overrides"] = dict(b["overrides"], sigma_0=float(sigma_0))
    tmp = Scene(text="", run=scene.run, bodies=tuple(bodies), contacts=scene.contacts)
    text = scene_to_toml(tmp)
    return parse_scene(text)


def build_simulation(scene: Scene, law_resolver=None, backend="numba"):
    """(Simulation, law_info) from a scene. Bodies are laid end to end, the first one
    ending at x = 0. ``law_resolver(rve, material) -> (kind, params, info_dict)`` resolves
    any ``rve`` value other than "ch", "ch_full" and "dense" (macro knows no law files)."""
    from macro.bar.bodies import material_body
    from macro.bar.solver import Contact, Simulation

    x = -scene.bodies[0]["length"]
    built = []
    laws = {}
    for b in scene.bodies:
        kw = dict(velocity=b["velocity"], beta_c=b["beta_c"], viscosity=b["viscosity"],
                  fixed_end=b["fixed_end"], record=b["record"])
        mat = b["material_obj"]
        if isinstance(mat, PorousMaterial):
            from macro.material.build import resolve_law
            from macro.material.porosity.params import PorositySolver

            kind, params, info = resolve_law(b["rve"], mat, law_resolver)
            kw.update(law=(kind, params), heating=b["heating"],
                      solver=PorositySolver(b["porosity_solver"],
                                            n_table=b.get("n_table", N_TABLE_DEFAULT)))
            laws[b["name"]] = info
        built.append(material_body(b["name"], x, b["length"], b["elements"], mat, **kw))
        x += b["length"]
    contacts = [Contact(c["between"][0], c["between"][1], c["stiffness"])
                for c in scene.contacts]
    sim = Simulation(built, contacts, area=scene.run["area"], dt_safety=scene.run["dt_safety"],
                     dt=scene.run.get("dt"), backend=backend)
    return sim, laws


def paper_scene_text(velocity: float | None = None, elements: dict | int | None = None,
                     t_end: float | None = None, output_interval: float | None = None,
                     stiffness: float | None = None, run: dict | None = None,
                     **bodies: dict) -> str:
    """Canonical TOML of the packaged paper scene (``macro/scenes/paper.toml``) with changes.

    velocity        : impact velocity [m/s] of the first body (the projectile);
    elements        : {body name: n} per body, or one int for every porous body;
    t_end, output_interval : [s];
    stiffness       : penalty stiffness [N/m3] of every contact;
    run             : other ``[run]`` keys, e.g. ``{"dt": 1e-9}`` (value None: the default);
    ``**bodies``    : per body name a dict of its keys to set (scene keys such as
                      ``length``, ``rve``, ``record``, or material fields such as
                      ``sigma_0``, ``tmd``); a value None removes the key (the default).

    The result is not validated here (so that a test can build a bad scene): parse it
    with :func:`parse_scene`, which names the key and the body of a bad value.
    """
    scene = parse_scene(packaged_scene_text("paper"))
    names = [b["name"] for b in scene.bodies]
    for name in bodies:
        if name not in names:
            raise ValueError(f"body {name!r} not in the paper scene; bodies are {names}")
    if isinstance(elements, dict):
        for name in elements:
            if name not in names:
                raise ValueError(f"elements: body {name!r} not in the paper scene; "
                                 f"bodies are {names}")
    new_run = dict(scene.run)
    for k, v in dict(run or {}, **{k: v for k, v in (("t_end", t_end),
                                                     ("output_interval", output_interval))
                                   if v is not None}).items():
        if k not in RUN_KEYS:
            raise ValueError(f"[run]: unknown key {k!r}; allowed {sorted(RUN_KEYS)}")
        if v is None:
            new_run.pop(k, None)
        else:
            new_run[k] = v
    new_bodies = []
    for j, b in enumerate(scene.bodies):
        b = dict(b, overrides=dict(b["overrides"]))
        if j == 0 and velocity is not None:
            b["velocity"] = float(velocity)
        if isinstance(elements, dict):
            b["elements"] = int(elements.get(b["name"], b["elements"]))
        elif elements is not None and isinstance(b["material_obj"], PorousMaterial):
            b["elements"] = int(elements)
        for k, v in bodies.get(b["name"], {}).items():
            target = b if k in BODY_KEYS else b["overrides"]
            if k == "name":
                raise ValueError(f"body {b['name']!r}: the name of a paper body is fixed")
            if v is None:
                target.pop(k, None)
                if k == "record":
                    b["record"] = ()
            else:
                target[k] = v
        new_bodies.append(b)
    contacts = tuple(dict(c, stiffness=float(stiffness)) if stiffness is not None else c
                     for c in scene.contacts)
    tmp = Scene(text="", run=new_run, bodies=tuple(new_bodies), contacts=contacts)
    return scene_to_toml(tmp)
