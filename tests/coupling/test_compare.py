"""coupling.compare (laws x velocities), coupling.resolve.derive_law, coupling.outcomes:
compare over every law kind and the paper's five velocities, outcomes, table files,
caching; DEM vs LAMMPS BCC law in impact runs."""

import csv
import os

import numpy as np
import pytest

from coupling.compare import PAPER_VELOCITIES, compare
from coupling.laws import CarrollHolt, load_law
from coupling.outcomes import run_outcomes
from coupling.resolve import derive_law
from macro.material.library import get_material
from macro.results import read_results
from macro.scene import paper_scene

MAT = get_material("nial_30_70")



def coarse(t_end=12e-6):
    """Coarse copy of the paper's scene (same bodies, materials, contacts; 10x fewer
    elements, 12 us: the wave crosses the specimen and the plunger pushes it)."""
    return paper_scene({'t_end': t_end, 'output_interval': 1e-06, 'body.projectile.elements': 32, 'body.plunger.elements': 8, 'body.specimen.elements': 16, 'body.specimen.record': ['pressure', 'alpha', 'porosity', 'temperature_rise']}).text


COARSE = coarse()


@pytest.fixture(scope="module")
def laws(tmp_path_factory):
    """Law files of every kind: CH simple/full at the specimen's alpha0, and table,
    Chebyshev and polynomial fits of one DEM BCC curve (at the lattice's alpha0)."""
    d = tmp_path_factory.mktemp("laws")
    out = {"ch": "ch", "ch_full": "ch_full"}
    ch = CarrollHolt.for_material(MAT, "simple").save(d / "ch_file.json")
    out["ch_file"] = str(ch)
    for kind, order in (("table", None), ("chebyshev", 12), ("polynomial", 6)):
        f = d / f"bcc_{kind}.json"
        derive_law({"fit": kind, "order": order, "steps": 30}, out=f)
        out[kind] = str(f)
    return out, d


def test_derive_law_writes_a_law_file_with_provenance(tmp_path):
    out = tmp_path / "l" / "bcc.json"
    law, curve, report = derive_law({"steps": 20}, out=out)
    back = load_law(out)
    assert np.array_equal(back.params, law.params)
    assert out.with_suffix(".csv").is_file()
    assert back.provenance["recipe"]["steps"] == 20
    assert back.provenance["compression"]["backend"] == "numba"
    assert report.kind == "polynomial" and report.order == 6
    assert curve.alpha[0] == pytest.approx(back.alpha0, rel=1e-12)
    # the fit reproduces its own data (Eq. 64 of degree 6: within 2 % above 1 % of p(1))
    big = curve.pressure > 0.01 * curve.pressure.max()
    a = np.maximum(curve.alpha[big], 1.0)
    assert np.max(np.abs(law.pressure(a) / curve.pressure[big] - 1.0)) < 0.02


@pytest.fixture(scope="module")
def table(laws, tmp_path_factory):
    values, d = laws
    out = tmp_path_factory.mktemp("cmp")
    return compare(values, PAPER_VELOCITIES, out, base_text=COARSE, cache_dir=d), out


def test_every_law_kind_runs_the_five_velocities_with_finite_fields(table):
    tab, _ = table
    assert len(tab.rows) == 6 * 5
    for r in tab.rows:
        res = read_results(r["result"])
        assert res.complete
        for name, b in res.bodies.items():
            assert np.all(np.isfinite(b.x)) and np.all(np.isfinite(b.v)), name
            for k, f in b.fields.items():
                assert np.all(np.isfinite(f)), (name, k)
        assert r["max_plunger_displacement_m"] > 0.0


def test_ch_law_file_and_builtin_ch_give_identical_runs(table):
    tab, _ = table
    for v in PAPER_VELOCITIES:
        a, b = tab.row("ch", v), tab.row("ch_file", v)
        for k in ("max_plunger_displacement_m", "final_porosity", "peak_pressure_Pa"):
            assert a[k] == b[k]


def test_outcomes_physics(table):
    """Faster impacts push further and harder; the BCC law crushes from p = 0 (no
    p_crit), so at 52 m/s it leaves less porosity than CH (paper Section 5.1); the
    three fits of one BCC curve agree closely; compression = interface travel / L0
    while the plunger touches the specimen."""
    tab, _ = table
    for law in ("ch", "polynomial"):
        d = tab.column("max_plunger_displacement_m", law)
        p = tab.column("peak_pressure_Pa", law)
        assert all(np.diff(d) > 0) and all(np.diff(p) > 0)
    assert tab.row("polynomial", 52)["final_porosity"] < tab.row("ch", 52)["final_porosity"]
    assert tab.row("ch", 52)["final_porosity"] == pytest.approx(1 - 1 / MAT.alpha0, abs=2e-3)
    for v in PAPER_VELOCITIES:
        ref = tab.row("table", v)["max_plunger_displacement_m"]
        for k in ("chebyshev", "polynomial"):
            assert tab.row(k, v)["max_plunger_displacement_m"] == pytest.approx(ref, rel=0.02)
    res = read_results(tab.row("ch", 130)["result"])
    u_if = res.bodies["plunger"].displacement[-1, -1]
    u_front = res.bodies["specimen"].displacement[-1, 0]
    r = tab.row("ch", 130)
    assert r["final_compression"] == pytest.approx(u_front / 0.02, rel=1e-12)
    assert u_front == pytest.approx(u_if, rel=0.05)
    u_plunger = res.bodies["plunger"].displacement[:, -1]  # its node at the specimen
    assert r["max_plunger_displacement_m"] == np.max(np.abs(u_plunger))


def test_table_files_round_trip_and_second_call_is_cached(table, laws):
    tab, out = table
    md = (out / "comparison.md").read_text()
    assert md.count("\n") == 2 + len(tab.rows)
    with open(out / "comparison.csv") as f:
        rows = list(csv.DictReader(f))
    for r, back in zip(tab.rows, rows, strict=True):
        assert float(back["max_plunger_displacement_m"]) == r["max_plunger_displacement_m"]
        assert back["law"] == r["law"]
    mtimes = {r["result"]: os.stat(r["result"]).st_mtime_ns for r in tab.rows}
    values, d = laws
    tab2 = compare(values, PAPER_VELOCITIES, out, base_text=COARSE, cache_dir=d)
    assert [r["result"] for r in tab2.rows] == [r["result"] for r in tab.rows]
    for r in tab2.rows:
        assert os.stat(r["result"]).st_mtime_ns == mtimes[r["result"]]
        assert r["wall_s"] == tab.row(r["law"], r["velocity_m_s"])["wall_s"]


@pytest.mark.parametrize("kw, key", [
    ({"velocities": (-1.0,)}, "velocities"),
    ({"beta_c": 1.5}, "beta_c"),
    ({"laws": {}}, "laws"),
])
def test_bad_input(tmp_path, kw, key):
    args = dict(laws={"ch": "ch"}, velocities=(52.0,), out_dir=tmp_path, base_text=COARSE)
    args.update(kw)
    with pytest.raises(ValueError, match=key):
        compare(**args)


def test_missing_law_file_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.json"):
        compare({"x": "nope.json"}, (52.0,), tmp_path, base_text=COARSE)


def test_run_outcomes_refuses_an_incomplete_file(table, tmp_path):
    import shutil

    import h5py

    tab, _ = table
    p = tmp_path / "partial.h5"
    shutil.copy(tab.rows[0]["result"], p)
    with h5py.File(p, "a") as f:
        f.attrs["status"] = "interrupted: KeyboardInterrupt"
    with pytest.raises(ValueError, match="status"):
        run_outcomes(p)


@pytest.mark.lammps
def test_bcc_law_from_dem_and_from_lammps_agree_in_impact(tmp_path):
    """The BCC law from our DEM and from LAMMPS (same recipe, other backend) give the
    same interface displacement at 130 m/s within 0.5 %."""
    pytest.importorskip("lammps")
    from micro.lammps import lammps_available

    if not lammps_available():
        pytest.skip("lammps not importable")
    values = {"dem": {"backend": "numba"}, "lammps": {"backend": "lammps"}}
    tab = compare(values, (130.0,), tmp_path, base_text=coarse(t_end=40e-6))
    d_dem = tab.row("dem", 130)["max_plunger_displacement_m"]
    d_lmp = tab.row("lammps", 130)["max_plunger_displacement_m"]
    assert d_lmp == pytest.approx(d_dem, rel=5e-3)


def test_compare_on_an_executor_equals_inline(laws, tmp_path):
    """Runs submitted to a concurrent.futures executor give the same outcomes, bit for
    bit, as the inline runs (the configuration hash, not the route, names a run)."""
    from concurrent.futures import ThreadPoolExecutor

    values, d = laws
    sub = {"ch": values["ch"], "polynomial": values["polynomial"]}
    inline = compare(sub, (52.0, 139.0), tmp_path / "a", base_text=COARSE, cache_dir=d)
    with ThreadPoolExecutor(2) as ex:
        pooled = compare(sub, (52.0, 139.0), tmp_path / "b", base_text=COARSE, cache_dir=d,
                         executor=ex)
    keys = ("max_plunger_displacement_m", "final_porosity", "final_compression",
            "peak_pressure_Pa", "mean_temperature_rise_K", "t_full_compaction_s")
    for a, b in zip(inline.rows, pooled.rows, strict=True):
        assert (a["law"], a["velocity_m_s"]) == (b["law"], b["velocity_m_s"])
        assert all(a[k] == b[k] for k in keys)
        assert os.path.basename(a["result"]) == os.path.basename(b["result"])
        assert b["wall_s"] is not None and b["wall_s"] > 0
