"""Speed-accuracy trade of the impact knobs (used by ``benchmarks/tradeoffs.py``).

Every case is the paper's 130 m/s scene (``macro/scenes/paper.toml``) run over a window
[0, t_end] and sampled every ``interval``; the observables are

* the plunger-specimen interface displacement history u(t) [m] (the plunger's last
  node, paper Figs. 18/32), error ``max_t |u(t) - u_ref(t)| / max_t |u_ref(t)|``;
* the specimen's mean porosity phi = mean(1 - 1/alpha) at t_end, absolute error
  ``|phi - phi_ref|``;

against a converged reference of the same knob (finest mesh, smallest time-step
safety factor, exact Algorithm 1 solve, densest law table). Wall time is that of the
run after compilation (the first ``advance_to`` compiles or loads the numba cache).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import partial

import numpy as np

VELOCITY = 130.0
"""Impact velocity [m/s] of every trade-off run (paper Figs. 20, 25)."""


@dataclass(frozen=True)
class ImpactHistory:
    """Sampled observables of one run: time [s], interface displacement [m], mean
    specimen porosity [-] per frame; wall time [s] (after compilation), steps."""

    time: np.ndarray
    u_interface: np.ndarray
    mean_porosity: np.ndarray
    wall_s: float
    steps: int
    elements: int


def paper_scene_for(elements=None, dt_safety=None, porosity_solver=None, rve=None,
                    t_end=60e-6, interval=0.5e-6, n_table=None):
    """The paper's scene at 130 m/s with other element counts ({body: n}), time-step
    safety factor, porosity solver ("solve" | "table"), knots of the porosity tables
    (the scene key ``n_table``, with ``porosity_solver = "table"``) or specimen law
    ``rve``."""
    from macro.scene import paper_scene

    changes = {"velocity": VELOCITY, "rve": rve or "ch", "t_end": t_end,
               "output_interval": interval}
    changes.update({f"body.{name}.elements": int(n) for name, n in (elements or {}).items()})
    if dt_safety is not None:
        changes["dt_safety"] = float(dt_safety)
    if porosity_solver is not None:
        changes["porosity_solver"] = porosity_solver
    if n_table is not None:
        changes["body.specimen.n_table"] = int(n_table)
    return paper_scene(changes)


def run_history(scene, law_resolver=None, backend="numba") -> ImpactHistory:
    """Run ``scene`` over its [0, t_end], sampling the interface displacement and mean
    specimen porosity at every output time."""
    from macro.scene import build_simulation

    sim, _ = build_simulation(scene, law_resolver=law_resolver, backend=backend)
    names = [b.name for b in sim.bodies]
    k_spec = names.index("specimen")
    k_plunger = k_spec - 1
    i_if = sim.body_nodes(k_plunger).stop - 1
    times = sim.frame_times(scene.run.t_end, scene.run.output_interval)
    u = np.zeros(times.size)
    phi = np.zeros(times.size)
    phi[0] = float(np.mean(sim.field(k_spec, "porosity")))
    sim.advance_to(min(1e-9, times[1]))  # compile / load the cache outside the timing
    wall = 0.0
    for j, t in enumerate(times[1:], start=1):
        t0 = time.perf_counter()
        sim.advance_to(t)
        wall += time.perf_counter() - t0
        u[j] = sim.x[i_if] - sim.X[i_if]
        phi[j] = float(np.mean(sim.field(k_spec, "porosity")))
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(phi))):
        raise FloatingPointError("non-finite interface displacement or porosity")
    return ImpactHistory(times, u, phi, wall, sim.steps, int(sim.mesh.l0.size))


def history_errors(h: ImpactHistory, ref: ImpactHistory) -> dict:
    """Errors of ``h`` against ``ref`` (same frame times): relative max-norm error of
    the interface displacement history and absolute error of the final mean porosity."""
    if h.time.shape != ref.time.shape or not np.allclose(h.time, ref.time, rtol=0,
                                                         atol=1e-12):
        raise ValueError("histories have different frame times")
    scale = float(np.max(np.abs(ref.u_interface)))
    return {"err_u": float(np.max(np.abs(h.u_interface - ref.u_interface)) / scale),
            "err_phi": float(abs(h.mean_porosity[-1] - ref.mean_porosity[-1]))}


def convergence_order(h_values, errors) -> float:
    """Slope of log(error) against log(h) (least squares, scipy.stats.linregress)."""
    from scipy.stats import linregress

    h = np.asarray(h_values, dtype=float)
    e = np.asarray(errors, dtype=float)
    keep = e > 0.0
    if keep.sum() < 2:
        return float("nan")
    return float(linregress(np.log(h[keep]), np.log(e[keep])).slope)


def sweep(cases, reference, run=run_history) -> list[dict]:
    """Run every ``(label, kwargs)`` case and the ``reference`` kwargs through
    ``run(**kwargs) -> ImpactHistory``; rows of label, errors, wall time, steps. The
    reference row has zero error by definition (listed last)."""
    ref = run(**reference[1])
    rows = []
    for label, kw in cases:
        h = run(**kw)
        rows.append(dict(label=label, wall_s=h.wall_s, steps=h.steps, elements=h.elements,
                         final_porosity=float(h.mean_porosity[-1]), **history_errors(h, ref)))
    rows.append(dict(label=reference[0] + " (reference)", wall_s=ref.wall_s, steps=ref.steps,
                     elements=ref.elements, final_porosity=float(ref.mean_porosity[-1]),
                     err_u=0.0, err_phi=0.0))
    return rows


def _scene_run(t_end, interval, law_resolver=None, **scene_kw):
    return run_history(paper_scene_for(t_end=t_end, interval=interval, **scene_kw),
                       law_resolver=law_resolver)


def specimen_mesh_study(sizes=(25, 50, 100, 200, 400, 800, 1600), t_end=60e-6,
                        interval=0.5e-6):
    """Specimen element counts; reference = the largest. Returns (rows, order_u,
    order_phi): orders fitted on the sizes up to a quarter of the reference's."""
    sizes = sorted(sizes)
    run = partial(_scene_run, t_end, interval)
    rows = sweep([(str(n), dict(elements={"specimen": n})) for n in sizes[:-1]],
                 (str(sizes[-1]), dict(elements={"specimen": sizes[-1]})), run=run)
    fit = [r for r, n in zip(rows[:-1], sizes[:-1], strict=True) if 4 * n <= sizes[-1]]
    h = [0.02 / int(r["label"]) for r in fit]
    return (rows, convergence_order(h, [r["err_u"] for r in fit]),
            convergence_order(h, [r["err_phi"] for r in fit]))


def body_mesh_study(body, sizes, t_end=60e-6, interval=0.5e-6):
    """Element counts of one other body (projectile or plunger); reference = largest."""
    sizes = sorted(sizes)
    run = partial(_scene_run, t_end, interval)
    return sweep([(str(n), dict(elements={body: n})) for n in sizes[:-1]],
                 (str(sizes[-1]), dict(elements={body: sizes[-1]})), run=run)


def dt_safety_study(factors=(0.2, 0.4, 0.6, 0.8, 0.95), reference=0.1, t_end=60e-6,
                    interval=0.5e-6, elements=None):
    """Time-step safety factors (dt = s x stable step); reference = ``reference``.
    ``elements``: {body: n} other meshes than the scene's."""
    run = partial(_scene_run, t_end, interval, elements=elements)
    return sweep([(f"{s:g}", dict(dt_safety=s)) for s in factors],
                 (f"{reference:g}", dict(dt_safety=reference)), run=run)


def porosity_table_study(n_tables=(64, 128, 256, 512, 1024, 2048), t_end=60e-6,
                         interval=0.5e-6, rve=None, law_resolver=None):
    """Algorithm 1 by PCHIP tables of n_table knots against the exact (bracketed) solve;
    specimen law ``rve`` (default Carroll-Holt; a law file needs ``law_resolver``)."""
    run = partial(_scene_run, t_end, interval, rve=rve, law_resolver=law_resolver)
    return sweep([(f"table {n}", dict(porosity_solver="table", n_table=n)) for n in n_tables],
                 ("solve", dict(porosity_solver="solve")), run=run)


def numba_vs_reference(t_short=1e-6, repeats=3):
    """The same short run of the paper scene on both backends (benchmarks/impact.py's
    ``_paper`` and ``timed_run``): best wall per step [s] of each over ``repeats``
    (numba) or one (reference) run, and the largest difference of the node
    positions [m] (equal accuracy check)."""
    from benchmarks.impact import _paper, timed_run

    out, xs = {}, {}
    for backend, n in (("numba", repeats), ("reference", 1)):
        best = float("inf")
        for _ in range(n):
            sim, _ = _paper(heating="off", backend=backend)
            best = min(best, timed_run(sim, t_short) / max(sim.steps - 1, 1))
        out[backend] = best
        xs[backend] = sim.x.copy()
    out["steps"] = sim.steps
    out["max_dx_m"] = float(np.max(np.abs(xs["numba"] - xs["reference"])))
    return out


# ------------------------------------------------------------------ BCC law: fit kind/order

LAW_GRID = 2001
"""Points on [1, alpha0] where a fitted BCC law is compared with the closed form."""


def bcc_curve(steps=160):
    """DEM p(alpha) [Pa] of a perfect 1-cell BCC packing (kappa 530 MPa, m 3) from
    alpha0 = 1.4702 to 1 in ``steps`` steps: the fit data (benchmarks.tradeoffs_micro)."""
    from benchmarks.tradeoffs_micro import LAW, packing_for
    from micro.compress import CompressionProtocol, compress

    c = compress(packing_for(1), LAW, CompressionProtocol(alpha_min=1.0, steps=steps))
    # the last remap lands on alpha = 1 - 2e-16 (rounding): clip to the law's domain
    return np.maximum(np.asarray(c.alpha), 1.0), np.asarray(c.pressure)


def bcc_closed_form(alpha):
    """Closed-form p(alpha) [Pa] of the affinely compressed BCC lattice."""
    from benchmarks.tradeoffs_micro import DIAMETER, LAW
    from micro.closed_form import lattice_pressure_closed_form

    return lattice_pressure_closed_form("bcc", LAW, DIAMETER, np.asarray(alpha, float))


def fit_bcc(kind, order, alpha, p):
    """(law, fit wall [s]) of coupling.fit.fit_law on BCC data (alpha0 = 1.4702, m = 3)."""
    from coupling.fit import fit_law
    from coupling.laws import ALPHA0_BCC

    t0 = time.perf_counter()
    law, _ = fit_law(alpha, p, kind=kind, order=order, alpha0=ALPHA0_BCC,
                     m=None if kind == "polynomial" else 3.0)
    return law, time.perf_counter() - t0


def reference_bcc_law(points=801):
    """A monotone PCHIP table through the closed form at ``points`` alphas on [1, alpha0]:
    the converged law of the impact comparison."""
    from coupling.fit import fit_law
    from coupling.laws import ALPHA0_BCC

    a = np.linspace(1.0, ALPHA0_BCC, points)
    law, _ = fit_law(a, bcc_closed_form(a), kind="table", alpha0=ALPHA0_BCC, m=3.0)
    return law


def law_error(law) -> dict:
    """Errors of a BCC law against the closed form on LAW_GRID points of [1, alpha0):
    err_max = max |dp| / max p; err_rel = max |dp| / max(|p|, 1e-3 max p)."""
    from coupling.laws import ALPHA0_BCC

    a = np.linspace(1.0, ALPHA0_BCC, LAW_GRID)[:-1]
    ref = bcc_closed_form(a)
    d = np.abs(law.pressure(a) - ref)
    pmax = float(np.max(ref))
    return {"err_max": float(np.max(d) / pmax),
            "err_rel": float(np.max(d / np.maximum(np.abs(ref), 1e-3 * pmax)))}


def eval_ns(law, n=100_000) -> float:
    """ns per p(alpha) evaluation (vectorised through the solver's njit dispatch)."""
    from coupling.laws import ALPHA0_BCC

    a = np.linspace(1.0, ALPHA0_BCC, n)
    law.pressure(a[:10])
    t0 = time.perf_counter()
    law.pressure(a)
    return (time.perf_counter() - t0) / n * 1e9


def law_fit_study(cases=(("chebyshev", 4), ("chebyshev", 6), ("chebyshev", 8),
                         ("chebyshev", 12), ("chebyshev", 16), ("chebyshev", 20),
                         ("polynomial", 4), ("polynomial", 6), ("polynomial", 8),
                         ("table", 6), ("table", 11), ("table", 21), ("table", 41),
                         ("table", 81), ("table", 161)), steps=160):
    """Fit kind x order on one DEM BCC curve of ``steps`` steps; law errors vs the
    closed form, fit wall [s], evaluation cost [ns]. Returns (rows, {(kind, order): law})."""
    alpha, p = bcc_curve(steps)
    rows, laws = [], {}
    for kind, order in cases:
        try:
            law, wall = fit_bcc(kind, order, alpha, p)
        except ValueError as exc:  # e.g. a polynomial that is not monotone
            rows.append(dict(label=f"{kind} {order}", error=str(exc).splitlines()[0]))
            continue
        laws[(kind, order)] = law
        rows.append(dict(label=f"{kind} {order}", fit_s=wall, eval_ns=eval_ns(law),
                         **law_error(law)))
    return rows, laws


def law_impact_study(laws, folder, t_end=60e-6, interval=0.5e-6):
    """Impact histories with each BCC law ({label: law}) as the specimen's law, against
    the closed-form table (:func:`reference_bcc_law`). Law files go to ``folder``."""
    from pathlib import Path

    from coupling.resolve import make_resolver

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    resolver = make_resolver(folder / "cache")

    def case(label, law):
        path = folder / (label.replace(" ", "_") + ".json")
        law.save(path)
        return label, dict(rve=str(path), law_resolver=resolver)

    run = partial(_scene_run, t_end, interval)
    return sweep([case(k, v) for k, v in laws.items()],
                 case("closed-form table 801", reference_bcc_law()), run=run)


def bcc_law_file(folder, kind="chebyshev", order=12):
    """(path, resolver): the BCC law fitted as ``kind``/``order`` saved in ``folder``,
    and a law resolver for scenes that name it."""
    from pathlib import Path

    from coupling.resolve import make_resolver

    alpha, p = bcc_curve()
    law, _ = fit_bcc(kind, order, alpha, p)
    path = Path(folder) / f"bcc_{kind}_{order}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    law.save(path)
    return str(path), make_resolver(Path(folder) / "cache")
