"""The paper's quasi-3D check (Section 4.2, Figs. 28-30): scene, profiles, differences.

The 2D scene (``macro/scenes/paper_quasi3d.toml``) is the specimen alone, plane strain,
40 x 80 elements, lateral faces on rollers, driven by a piston that follows the 1D plunger
at 130 m/s (a 6th-degree polynomial fitted over the stroke, ``macro.plane.piston``).
Here: the scene for a given 1D result file (:func:`quasi3d_scene_text`), the axial
profiles of a 1D and a 2D result at the same times (:func:`profiles_1d`,
:func:`profiles_2d`: the 2D field averaged over each row of elements, against the
reference depth below the impacted face), their differences (:func:`compare_profiles`)
and the verdict (:func:`quasi3d_verdict`) on two 2D runs:

- the *same piston* (``fit = "table"``: the 1D plunger history itself): the 2D solver
  must equal the 1D one to the mesh error (80 against 200 elements along the axis):
  pressure rms difference <= :data:`SAME_PISTON_PRESSURE` of the 1D peak, porosity rms
  <= :data:`SAME_PISTON_POROSITY` (measured: <= 1.6 % and 0.002 at 130 m/s);
- the *paper's piston* (the polynomial): the fit cannot follow the plunger's
  reverberations, and a piston velocity error dv makes a pressure error of about
  rho0 c dv; the limits :data:`PAPER_PISTON_PRESSURE`, :data:`PAPER_PISTON_POROSITY`
  are about twice what we measured (11 % at 28 us, 4 % later; porosity <= 0.011);
- both: the spread of the pressure across a row of the 2D mesh <= :data:`ROW_SPREAD_LIMIT`
  of the peak (the rollers make the exact solution uniaxial).

A 2D solver that departs from the 1D model (kinematics, stress measure, viscosity,
boundary conditions) fails the same-piston limits; a piston that misses the plunger's
stroke fails the paper-piston limits (docs/model/plane.md, "The paper's quasi-3D check").
"""

from __future__ import annotations

import tomllib
from importlib import resources

import numpy as np

PROFILE_TIMES = (28e-6, 52e-6, 64e-6)
"""The times of Fig. 29(b)-(d) [s]."""
SAME_PISTON_PRESSURE = 0.05
"""Same piston: largest rms pressure difference / 1D peak pressure at that time."""
SAME_PISTON_POROSITY = 0.01
"""Same piston: largest rms porosity difference (absolute; initial porosity 0.30)."""
PAPER_PISTON_PRESSURE = 0.25
"""Paper's polynomial piston: largest rms pressure difference / 1D peak pressure."""
PAPER_PISTON_POROSITY = 0.03
"""Paper's polynomial piston: largest rms porosity difference (absolute)."""
ROW_SPREAD_LIMIT = 0.01
"""Largest spread (max - min) of the pressure across a row of the 2D mesh, as a fraction
of the peak pressure."""
FIELDS = ("pressure", "porosity")


def quasi3d_scene_text(one_d_source: str = "paper", fit: str = "polynomial",
                       t_end: float | None = None, elements=None, **run) -> str:
    """TOML of the packaged ``paper_quasi3d`` scene with the piston taken from
    ``one_d_source`` (a 1D result file or scene), ``fit`` "polynomial" (the paper's) or
    "table" (the 1D history itself), and optionally ``t_end`` [s], ``elements`` (nx, ny)
    and other ``[run]`` keys."""
    import tomli_w

    text = resources.files("macro.scenes").joinpath("paper_quasi3d.toml").read_text()
    data = tomllib.loads(text)
    if t_end is not None:
        data["run"]["t_end"] = float(t_end)
    data["run"].update(run)
    if elements is not None:
        data["body"][0]["elements"] = [int(n) for n in elements]
    for bc in data["boundary"]:
        d = bc.get("displacement")
        if isinstance(d, dict) and "from_1d" in d:
            d["from_1d"] = str(one_d_source)
            if fit == "table":
                d["fit"] = "table"
                d.pop("degree", None)
                d.pop("interval", None)
            elif fit != "polynomial":
                raise ValueError(f"fit = {fit!r}; allowed 'polynomial', 'table'")
    return tomli_w.dumps(data)


def profiles_1d(res, t, body="specimen", fields=FIELDS):
    """(depth [m] of the element centres below the impacted face, {field: values}) of a
    1D result (``macro.results.Results``) at the frame nearest t [s]."""
    b = res.bodies[body]
    k = int(np.argmin(np.abs(res.time - t)))
    xc = 0.5 * (b.X[1:] + b.X[:-1])
    return xc - b.X[0], {f: b.fields[f][k] for f in fields}


def profiles_2d(res, t, body="specimen", fields=FIELDS):
    """(depth [m] of the element rows below the impacted face y = max, {field: row mean},
    {field: row spread (max - min)}) of a 2D result at the frame nearest t [s]."""
    b = res.bodies[body]
    k = res.frame(t)
    yc = b.centroids()[:, 1]
    depth = np.round(b.X[:, 1].max() - yc, 12)
    rows = np.unique(depth)
    mean, spread = {}, {}
    for f in fields:
        v = b.fields[f][k]
        mean[f] = np.array([v[depth == r].mean() for r in rows])
        spread[f] = np.array([np.ptp(v[depth == r]) for r in rows])
    return rows, mean, spread


def compare_profiles(res1d, res2d, times=PROFILE_TIMES, body="specimen"):
    """Per time: the 2D row means interpolated at the 1D element depths and their
    differences: pressure rms and max as fractions of the 1D peak, porosity rms and max
    (absolute), the largest row spread of the 2D pressure (fraction of the peak)."""
    rows = []
    for t in times:
        d1, v1 = profiles_1d(res1d, t, body)
        d2, v2, s2 = profiles_2d(res2d, t, body)
        p1 = v1["pressure"]
        peak = float(np.max(np.abs(p1)))
        dp = np.interp(d1, d2, v2["pressure"]) - p1
        dphi = np.interp(d1, d2, v2["porosity"]) - v1["porosity"]
        rows.append({"time": float(t), "peak_pressure": peak,
                     "pressure_rms": float(np.sqrt(np.mean(dp ** 2)) / peak),
                     "pressure_max": float(np.max(np.abs(dp)) / peak),
                     "porosity_rms": float(np.sqrt(np.mean(dphi ** 2))),
                     "porosity_max": float(np.max(np.abs(dphi))),
                     "row_spread": float(np.max(s2["pressure"]) / peak),
                     "porosity_1d_mean": float(np.mean(v1["porosity"])),
                     "porosity_2d_mean": float(np.mean(v2["porosity"]))})
    return rows


def _check(label, rows, p_lim, phi_lim):
    bad = []
    for r in rows:
        t = f"{label} {r['time'] * 1e6:.0f} us"
        if not r["pressure_rms"] <= p_lim:
            bad.append(f"{t}: pressure rms {r['pressure_rms']:.1%} > {p_lim:.0%}")
        if not r["porosity_rms"] <= phi_lim:
            bad.append(f"{t}: porosity rms {r['porosity_rms']:.3f} > {phi_lim}")
        if not r["row_spread"] <= ROW_SPREAD_LIMIT:
            bad.append(f"{t}: row spread {r['row_spread']:.1%} > {ROW_SPREAD_LIMIT:.0%}")
    return bad


def quasi3d_verdict(paper_rows, same_rows=None):
    """(passed, text) of the quasi-3D check: the paper-piston rows (and the same-piston
    rows, if given) within their limits (written in the text)."""
    bad = _check("paper piston", paper_rows, PAPER_PISTON_PRESSURE, PAPER_PISTON_POROSITY)
    limits = (f"limits: paper piston pressure rms <= {PAPER_PISTON_PRESSURE:.0%} of the 1D "
              f"peak and porosity rms <= {PAPER_PISTON_POROSITY}")
    if same_rows is not None:
        bad += _check("same piston", same_rows, SAME_PISTON_PRESSURE, SAME_PISTON_POROSITY)
        limits += (f"; same piston {SAME_PISTON_PRESSURE:.0%} and {SAME_PISTON_POROSITY}")
    limits += f"; lateral spread <= {ROW_SPREAD_LIMIT:.0%}"
    if bad:
        return False, "FAIL (" + "; ".join(bad) + f"); {limits}"
    when = ", ".join(f"{r['time'] * 1e6:.0f}" for r in paper_rows)
    worst = max(r["pressure_rms"] for r in paper_rows)
    text = f"PASS: 2D reproduces 1D at {when} us (paper piston: worst pressure rms {worst:.1%}"
    if same_rows is not None:
        text += f"; same piston: {max(r['pressure_rms'] for r in same_rows):.1%}"
    return True, text + f"); {limits}"
