"""`rve compress` through coupling.cli.main: curves read back against the closed form."""

import numpy as np
import pytest

from coupling.cli import main
from micro.closed_form import lattice_pressure_closed_form
from micro.compress import CompressionCurve
from micro.contact import HertzLaw, SimilarityLaw
from micro.packing import bcc, write_extxyz


def test_default_bcc_curve_matches_closed_form(tmp_path, capsys):
    out = tmp_path / "curve.csv"
    rc = main(["compress", "bcc", "--cells", "2", "--kappa", "530e6", "--m", "3",
               "--diameter", "50e-6", "--alpha-min", "0.95", "--steps", "12",
               "--out", str(out)])
    assert rc == 0
    assert "13 points" in capsys.readouterr().out
    c = CompressionCurve.read_csv(out)
    pc = lattice_pressure_closed_form("bcc", SimilarityLaw(530e6, 3.0), 50e-6, c.alpha)
    assert np.allclose(c.pressure[1:], pc[1:], rtol=1e-10, atol=0)
    assert c.provenance["contact"] == {"law": "SimilarityLaw", "kind": 0, "kappa": 530e6,
                                       "m": 3.0}
    assert c.provenance["packing"]["n"] == 16


def test_hertz_fcc_unload_to_hdf5(tmp_path):
    out = tmp_path / "curve.h5"
    rc = main(["compress", "fcc", "--cells", "1", "--contact", "hertz", "--E", "70e9", "--nu",
               "0.33", "--diameter", "1e-3", "--alpha-min", "1.2", "--steps", "5", "--unload",
               "--out", str(out)])
    assert rc == 0
    c = CompressionCurve.read_hdf5(out)
    assert set(c.branch) == {0, 1}
    pc = lattice_pressure_closed_form("fcc", HertzLaw(70e9, 0.33), 1e-3, c.alpha)
    assert np.allclose(c.pressure, pc, rtol=1e-9, atol=1e-9 * pc.max())


def test_packing_from_file(tmp_path):
    path = tmp_path / "p.extxyz"
    write_extxyz(bcc(2, 50e-6), path)
    out = tmp_path / "c.csv"
    assert main(["compress", str(path), "--alpha-min", "1.1", "--steps", "4",
                 "--out", str(out)]) == 0
    c = CompressionCurve.read_csv(out)
    pc = lattice_pressure_closed_form("bcc", SimilarityLaw(), 50e-6, c.alpha)
    assert np.allclose(c.pressure[1:], pc[1:], rtol=1e-9)


def test_jitter_and_random_run(tmp_path):
    out = tmp_path / "j.csv"
    assert main(["compress", "bcc", "--cells", "2", "--jitter", "1e-7", "--seed", "3",
                 "--alpha-min", "1.3", "--steps", "3", "--out", str(out)]) == 0
    assert len(CompressionCurve.read_csv(out)) == 4
    out = tmp_path / "r.csv"
    assert main(["compress", "random", "--n", "30", "--fraction", "0.55", "--contact", "linear",
                 "--alpha-min", "1.6", "--steps", "2", "--out", str(out)]) == 0
    c = CompressionCurve.read_csv(out)
    assert np.all(np.isfinite(c.pressure)) and c.pressure[-1] > 0


@pytest.mark.parametrize("argv, message", [
    (["--kappa=-1"], "kappa"),
    (["--m", "0"], "m ="),
    (["--alpha-min", "2.0"], "alpha_min"),
    (["--steps", "0"], "steps"),
    (["--diameter=-1e-6"], "diameter"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, message):
    rc = main(["compress", "bcc", "--cells", "1", *argv, "--out", str(tmp_path / "x.csv")])
    assert rc == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


def test_missing_file(tmp_path, capsys):
    assert main(["compress", str(tmp_path / "nope.extxyz"), "--out",
                 str(tmp_path / "x.csv")]) == 2


@pytest.mark.lammps
def test_lammps_table_backend_matches_closed_form(tmp_path, capsys):
    """`--backend lammps --pair table`: the perfect-BCC curve through pair_style table
    against the closed form (table interpolation error ~1e-13 at these overlaps)."""
    from micro.lammps import lammps_available

    if not lammps_available():
        pytest.skip("the lammps Python module is absent")
    out = tmp_path / "table.csv"
    rc = main(["compress", "bcc", "--cells", "2", "--diameter", "50e-6", "--alpha-min", "1.2",
               "--steps", "3", "--backend", "lammps", "--pair", "table", "--table-points",
               "4000", "--force-tol", "1e-8", "--out", str(out)])
    assert rc == 0
    c = CompressionCurve.read_csv(out)
    assert c.provenance["pair_style"] == "table"
    assert c.provenance["table"]["points"] == 4000
    pc = lattice_pressure_closed_form("bcc", SimilarityLaw(530e6, 3.0), 50e-6, c.alpha)
    assert np.allclose(c.pressure[1:], pc[1:], rtol=1e-6, atol=0)


def test_pair_option_is_documented_in_help(capsys):
    with pytest.raises(SystemExit):
        main(["compress", "--help"])
    text = capsys.readouterr().out
    assert "--pair {lepton,table,granular}" in text and "--table-points" in text


@pytest.mark.parametrize("argv, message", [
    (["--pair", "table"], "backend"),
    (["--backend", "lammps", "--pair", "table", "--table-points", "5"], "table_points = 5"),
    (["--backend", "lammps", "--table-points", "5000"], "table_points"),
])
def test_bad_pair_options_are_one_line_and_exit_2(tmp_path, capsys, argv, message):
    rc = main(["compress", "bcc", "--cells", "1", *argv, "--out", str(tmp_path / "x.csv")])
    assert rc == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
    assert not (tmp_path / "x.csv").exists()


def test_uniaxial_protocol_curve_and_axial_fit(tmp_path, capsys):
    from micro.closed_form import lattice_uniaxial_stress_closed_form

    out = tmp_path / "die.csv"
    assert main(["compress", "bcc", "--cells", "1", "--protocol", "uniaxial", "--axis", "y",
                 "--alpha-min", "1.1", "--steps", "8", "--out", str(out)]) == 0
    c = CompressionCurve.read_csv(out)
    assert c.deformation == "uniaxial" and c.axis == 1
    exact = lattice_uniaxial_stress_closed_form("bcc", SimilarityLaw(), 50e-6, c.alpha, 1)
    assert np.allclose(c.stress, exact, rtol=1e-10, atol=1e-12 * np.abs(exact).max())
    law = tmp_path / "law.json"
    assert main(["fit", str(out), "--stress", "axial", "--kind", "table", "--out",
                 str(law)]) == 0
    import json

    doc = json.loads(law.read_text())
    assert '"stress": "axial"' in json.dumps(doc)
    # a hydrostatic curve has no axial law to give
    hyd = tmp_path / "hyd.csv"
    assert main(["compress", "bcc", "--cells", "1", "--alpha-min", "1.3", "--steps", "2",
                 "--out", str(hyd)]) == 0
    capsys.readouterr()
    assert main(["fit", str(hyd), "--stress", "axial", "--out", str(tmp_path / "x.json")]) == 2
    err = capsys.readouterr().err.strip()
    assert "stress = 'axial'" in err and len(err.splitlines()) == 1


def test_stats_and_frames_from_the_command_line(tmp_path):
    from micro.frames import read_frames

    out, frames = tmp_path / "c.csv", tmp_path / "f.extxyz"
    assert main(["compress", "bcc", "--cells", "1", "--contact", "similarity-plastic", "--unload",
                 "--unload-refine", "4", "--alpha-min", "1.3", "--steps", "2", "--stats",
                 "--dump", str(frames), "--out", str(out)]) == 0
    c = CompressionCurve.read_csv(out)
    assert {"z_no_rattlers", "force_m2", "fabric_deviator"} <= set(c.stats)
    assert len(read_frames(frames)) == len(c)
    assert c.provenance["unloading"]["permanent_densification"] > 0.1


@pytest.mark.parametrize("name, text", [
    ("text.extxyz", "this is not\nan extxyz file\n"),
    ("count.extxyz", '3\nProperties=species:S:1:pos:R:3 Lattice="1 0 0 0 1 0 0 0 1"\n'
                     "X 0 0 0\nX 0.5 0.5 0.5\n"),
    ("count.data", "x\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
                   "Atoms # sphere\n\n1 1 0.5 1 0.1 0.1 0.1\n"),
])
def test_bad_packing_files_give_one_line_naming_the_file(tmp_path, capsys, name, text):
    path = tmp_path / name
    path.write_text(text)
    assert main(["compress", str(path), "--out", str(tmp_path / "x.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert str(path) in err and len(err.splitlines()) == 1


def test_ranks_above_the_cores_need_oversubscribe(tmp_path, capsys):
    import os

    too_many = len(os.sched_getaffinity(0)) + 1
    assert main(["compress", "bcc", "--cells", "1", "--backend", "lammps", "--ranks",
                 str(too_many), "--out", str(tmp_path / "x.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert "ranks" in err and "--oversubscribe" in err and len(err.splitlines()) == 1


def test_huge_recipe_is_refused_before_allocating(tmp_path, capsys, monkeypatch):
    from micro.memory import MEMORY_LIMIT_ENV, packing_memory_bytes

    assert main(["compress", "bcc", "--cells", "1000", "--out", str(tmp_path / "x.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert "cells = 1000" in err and "GiB" in err and len(err.splitlines()) == 1
    # the limit is configurable: a 16-particle BCC above a 1 MiB limit, below the default
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "1M")
    assert packing_memory_bytes(16) > 2**20
    assert main(["compress", "bcc", "--cells", "2", "--out", str(tmp_path / "x.csv")]) == 2
    assert MEMORY_LIMIT_ENV in capsys.readouterr().err
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "lots")
    assert main(["compress", "bcc", "--cells", "2", "--out", str(tmp_path / "x.csv")]) == 2
    assert "allowed a positive number" in capsys.readouterr().err


def test_solver_newton_gives_the_fire_curve_on_a_packing_with_one_basin(tmp_path):
    """A jittered FCC (stable under pressure: one basin per point) compressed by both
    solvers: the same p(alpha) to 1e-6, and the curve records the solver."""
    curves = {}
    for solver in ("fire", "newton"):
        out = tmp_path / f"{solver}.csv"
        assert main(["compress", "fcc", "--cells", "2", "--jitter", "2e-7", "--seed", "4",
                     "--diameter", "2e-5", "--alpha-min", "1.2", "--steps", "3",
                     "--force-tol", "1e-9", "--solver", solver, "--out", str(out)]) == 0
        curves[solver] = CompressionCurve.read_csv(out)
        assert curves[solver].provenance["protocol"]["solver"] == solver
    fire, newton = curves["fire"], curves["newton"]
    # the first point is the touching lattice, its few jittered contacts at the force floor
    assert np.all(fire.pressure[1:] > 1e7)
    np.testing.assert_allclose(newton.pressure[1:], fire.pressure[1:], rtol=1e-6, atol=0)
    assert abs(newton.pressure[0] - fire.pressure[0]) < 1e-6 * fire.pressure[-1]


def test_binary_packing_from_the_command_line_starts_unstressed(tmp_path):
    """`rve compress binary`: the Ni/Al mixture quenched overlap-free at 0.70 (p = 0 at
    alpha0 = 1/0.70), one kappa for both materials, compressed by Newton."""
    out = tmp_path / "b.csv"
    assert main(["compress", "binary", "--n", "200", "--fraction", "0.70",
                 "--alpha-start", "1.35", "--alpha-min", "1.3", "--steps", "2",
                 "--force-tol", "1e-4", "--solver", "newton", "--out", str(out)]) == 0
    c = CompressionCurve.read_csv(out)
    assert c.provenance["packing"]["material_names"] == ["Ni", "Al"]
    assert c.provenance["contact"]["kappa"] == [530e6, 530e6]
    assert c.provenance["protocol"]["alpha_start"] == 1.35
    assert c.provenance["not_converged"] == []
    np.testing.assert_allclose(c.alpha[1:], [1.35, 1.325, 1.3], rtol=1e-12)
    assert c.alpha[0] == pytest.approx(1.0 / 0.70, rel=1e-3)
    assert c.pressure[0] == 0.0 and 0.0 < c.pressure[1] < c.pressure[2] < c.pressure[3]


@pytest.mark.parametrize("argv, message", [
    (["--solver", "newton", "--contact", "similarity-plastic"], "solver = 'newton'"),
    (["--solver", "newton", "--backend", "lammps"], "solver = 'newton'"),
])
def test_newton_solver_refusals_are_one_line_and_exit_2(tmp_path, capsys, argv, message):
    rc = main(["compress", "bcc", "--cells", "1", "--alpha-min", "1.3", "--steps", "1",
               *argv, "--out", str(tmp_path / "x.csv")])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and message in err and len(err.splitlines()) == 1, err
