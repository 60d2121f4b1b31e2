"""Weight of the paper's unpublished parameters: Morris elementary effects (SALib) of the
headline outputs of the paper scene (docs/sensitivity.md).

A study is a set of :class:`Factor` (a scene key of ``macro.scene.edit_scene`` and its
range, sampled uniformly in the value or in its log10) and the paper scene's impact
velocities. Each Morris point (``SALib.sample.morris``) is one scene edit; it is run at
52, 101, 130 and 139 m/s (``coupling.runs.run_many``, cached by configuration hash, so
an interrupted study resumes) and reduced to the outputs of :data:`OUTPUTS`:

* ``d52_mm``, ``d101_mm``, ``d130_mm``: max plunger-specimen interface displacement;
* ``t_dense130_us``: first time every specimen element has porosity < 1e-3 at 130 m/s
  (capped at the run's t_end when never: a Morris analysis needs finite numbers; the
  number of capped runs is reported);
* ``c1_139_km_s``, ``c2_139_km_s``: lab-frame speeds of the elastic precursor and of the
  compaction wave at 139 m/s (``coupling.waves.specimen_fronts``, as Fig. 24);
* ``dT52_K``, ``dT130_K``: mean specimen temperature rise at the end (Eq. 63).

:func:`morris_indices` is ``SALib.analyze.morris`` per output: mu* (the mean absolute
elementary effect scaled to the factor's whole sampled range, in the output's unit: for
a linear response, the change of the output when the factor sweeps its range), sigma
(their spread: interactions / non-linearity) and the 95 % bootstrap half-width of mu*.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

VELOCITIES = (52.0, 101.0, 130.0, 139.0)
OUTPUTS = ("d52_mm", "d101_mm", "d130_mm", "t_dense130_us", "c1_139_km_s", "c2_139_km_s",
           "dT52_K", "dT130_K")
NUM_LEVELS = 4


@dataclass(frozen=True)
class Factor:
    """One uncertain input: ``key`` a scene edit key, [low, high] its range (SI units),
    ``log``: sampled uniformly in log10; ``why`` one line of provenance."""

    name: str
    key: str
    low: float
    high: float
    log: bool = False
    why: str = ""

    def __post_init__(self):
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low < self.high):
            raise ValueError(f"factor {self.name}: [low, high] = [{self.low}, {self.high}]; "
                             "allowed finite with low < high")
        if self.log and not self.low > 0.0:
            raise ValueError(f"factor {self.name}: low = {self.low}; allowed > 0 with log")

    def bounds(self):
        return [math.log10(self.low), math.log10(self.high)] if self.log else [self.low,
                                                                                self.high]

    def value(self, x):
        return 10.0 ** x if self.log else x


FACTORS = (
    Factor("eps0", "body.specimen.eps0", 1e-4, 1e-1, log=True,
           why="reference strain of the hardening law (Eq. 19); not in the paper, 1e-3 assumed"),
    Factor("eta_C", "body.specimen.viscosity", 0.05, 0.4,
           why="C of the artificial viscosity eta = C rho c h (Eq. 42); not in the paper, 0.1"),
    Factor("K2", "contact.plunger__specimen.stiffness", 10.0 ** 13.5, 1e15, log=True,
           why="plunger-specimen penalty stiffness [N/m3]; not in the paper, 1e14 (1e13 lets "
               "the overlap exceed an element at 130 m/s: the run stops)"),
    Factor("sigma_0", "sigma_0", 60e6, 120e6,
           why="yield stress, calibrated by the paper at 52 m/s (90 MPa): the yardstick"),
)
"""The default study: three unpublished inputs and the calibrated sigma_0 as a yardstick."""


def problem(factors=FACTORS) -> dict:
    """The SALib problem dict of ``factors``."""
    names = [f.name for f in factors]
    if len(set(names)) != len(names):
        raise ValueError(f"factor names {names} are not unique")
    return {"num_vars": len(factors), "names": names, "bounds": [f.bounds() for f in factors]}


def design(factors=FACTORS, trajectories=4, seed=12) -> np.ndarray:
    """Morris design (SALib.sample.morris, 4 levels): (trajectories (k+1)) x k, in the
    sampled space (log10 for log factors)."""
    from SALib.sample import morris as morris_sample

    if trajectories < 2:
        raise ValueError(f"trajectories = {trajectories}; allowed >= 2")
    return morris_sample.sample(problem(factors), trajectories, num_levels=NUM_LEVELS,
                                seed=seed)


def scene_edits(X, factors=FACTORS) -> list[dict]:
    """One ``edit_scene`` change dict per design row (values in SI units)."""
    return [{f.key: float(f.value(x)) for f, x in zip(factors, row, strict=True)} for row in X]


def morris_indices(X, Y: dict, factors=FACTORS, seed=12) -> dict:
    """{output: {factor: {"mu_star", "sigma", "mu_star_conf"}}} by SALib.analyze.morris
    of every output column Y[output] (one value per design row)."""
    from SALib.analyze import morris as morris_analyze

    pb = problem(factors)
    out = {}
    for name, y in Y.items():
        y = np.asarray(y, dtype=np.float64)
        if y.shape != (X.shape[0],) or not np.all(np.isfinite(y)):
            raise ValueError(f"output {name}: {y.shape} values, finite ones needed for "
                             f"{X.shape[0]} design rows")
        r = morris_analyze.analyze(pb, X, y, num_levels=NUM_LEVELS, seed=seed)
        out[name] = {f: {"mu_star": float(r["mu_star"][i]), "sigma": float(r["sigma"][i]),
                         "mu_star_conf": float(r["mu_star_conf"][i])}
                     for i, f in enumerate(pb["names"])}
    return out


def outputs_of(runs: dict) -> dict:
    """The :data:`OUTPUTS` of one design point from its runs {velocity: Results}."""
    from coupling.plots import full_compaction_time, interface_displacement
    from coupling.waves import specimen_fronts

    def dT(v):
        return float(runs[v].bodies["specimen"].fields["temperature_rise"][-1].mean())

    r130 = runs[130.0]
    t = full_compaction_time(r130)
    b = runs[139.0].bodies["specimen"]
    fr = specimen_fronts(runs[139.0].time, b.X, b.x, b.fields["pressure"],
                         b.fields["plastic_strain"])
    return {"d52_mm": float(interface_displacement(runs[52.0]).max() * 1e3),
            "d101_mm": float(interface_displacement(runs[101.0]).max() * 1e3),
            "d130_mm": float(interface_displacement(r130).max() * 1e3),
            "t_dense130_us": (float(r130.time[-1]) if math.isnan(t) else t) * 1e6,
            "t_dense130_capped": bool(math.isnan(t)),
            "c1_139_km_s": fr["precursor"].speed / 1e3,
            "c2_139_km_s": fr["compaction"].speed / 1e3,
            "dT52_K": dT(52.0), "dT130_K": dT(130.0)}


def run_study(out, factors=FACTORS, trajectories=4, mesh=1.0, workers=1, seed=12,
              base=None, progress=None) -> dict:
    """Run the Morris design on ``base`` (default the packaged paper scene; ``mesh`` a
    factor on every body's element count) into ``out/runs``; returns {"design", "edits",
    "outputs" (per row), "indices", "runs"}."""
    from coupling.executors import run_scenes
    from macro.results import read_results
    from macro.scene import packaged_scene

    base = packaged_scene("paper") if base is None else base
    if mesh != 1.0:
        base = base.edit(mesh=float(mesh))
    X = design(factors, trajectories, seed)
    edits = scene_edits(X, factors)
    scenes = [base.edit(dict(e, velocity=v)) for e in edits for v in VELOCITIES]
    paths = run_scenes(scenes, Path(out) / "runs", workers=workers, progress=progress)
    nv = len(VELOCITIES)
    rows = []
    for i in range(len(edits)):
        runs = {v: read_results(paths[i * nv + j]) for j, v in enumerate(VELOCITIES)}
        rows.append(outputs_of(runs))
    Y = {k: [r[k] for r in rows] for k in OUTPUTS}
    return {"design": X.tolist(), "edits": edits, "outputs": rows,
            "indices": morris_indices(X, Y, factors, seed), "runs": len(scenes),
            "factors": [vars(f) for f in factors], "mesh": mesh,
            "trajectories": trajectories}


def indices_table(study: dict) -> str:
    """Markdown: mu* +- conf (sigma) of every output and factor, with the outputs' spread."""
    names = [f["name"] for f in study["factors"]]
    rows = ["| output | range over the design | " + " | ".join(
        f"{n}: mu* +- 95 % (sigma)" for n in names) + " |",
        "| --- | --- | " + " | ".join("---" for _ in names) + " |"]
    for out, by_f in study["indices"].items():
        y = [r[out] for r in study["outputs"]]
        cells = [f"{by_f[n]['mu_star']:.3g} +- {by_f[n]['mu_star_conf']:.2g} "
                 f"({by_f[n]['sigma']:.2g})" for n in names]
        rows.append(f"| {out} | {min(y):.4g} - {max(y):.4g} | " + " | ".join(cells) + " |")
    return "\n".join(rows)
