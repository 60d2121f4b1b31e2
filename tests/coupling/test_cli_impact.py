"""`rve impact` end to end on a small scene: result file, summary line, plots, errors."""

import numpy as np
import pytest

from coupling.cli import main
from macro.results import read_results
from macro.scene import paper_scene

SCENE = paper_scene({'velocity': 100.0, 't_end': 3e-06, 'output_interval': 5e-07, 'body.projectile.elements': 20, 'body.plunger.elements': 10, 'body.specimen.elements': 10, 'body.projectile.length': 0.02, 'body.plunger.length': 0.01, 'body.specimen.length': 0.005, 'body.specimen.heating': None, 'body.specimen.sigma_0': None, 'body.specimen.record': ['porosity', 'pressure']}).text


def test_impact_writes_complete_results_summary_and_plots(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE)
    out = tmp_path / "r.h5"
    rc = main(["impact", str(scene), "--velocity", "120", "--sigma0", "80e6",
               "--out", str(out), "--plots", str(tmp_path / "plots")])
    assert rc == 0
    line = capsys.readouterr().out
    assert "steps" in line and "max plunger displacement" in line and "mean porosity" in line
    res = read_results(out)
    assert res.status == "complete"
    assert np.allclose(res.time[-1], 3e-6)
    assert res.bodies["projectile"].v[0, 0] == 120.0
    assert "velocity = 120.0" in res.scene and "sigma_0 = 80000000.0" in res.scene
    assert res.law["specimen"]["rve"] == "ch"
    assert sorted(p.name for p in (tmp_path / "plots").iterdir()) == [
        "contact_displacements.png", "energy_momentum.png", "profiles_specimen.png"]
    # the XDMF sidecar beside the result: a time series meshio reads, the fields per element
    import meshio

    assert "r.xdmf" in line
    with meshio.xdmf.TimeSeriesReader(str(tmp_path / "r.xdmf")) as reader:
        points, cells = reader.read_points_cells()
        t, point_data, cell_data = reader.read_data(reader.num_steps - 1)
    assert reader.num_steps == res.time.size and t == pytest.approx(3e-6)
    assert points.shape[0] == sum(b.X.size for b in res.bodies.values())
    assert "porosity" in cell_data and "velocity" in point_data


def test_impact_bad_scene_exits_2_with_one_line(tmp_path, capsys):
    scene = tmp_path / "bad.toml"
    scene.write_text(SCENE.replace('material = "steel_304"', 'material = "steel_304"\nfoo = 1'))
    rc = main(["impact", str(scene), "--out", str(tmp_path / "x.h5")])
    err = capsys.readouterr().err
    assert rc == 2 and "unknown key 'foo'" in err and err.count("\n") == 1


def test_impact_refuses_a_time_step_above_the_stable_one(tmp_path, capsys):
    scene = tmp_path / "dt.toml"
    scene.write_text(SCENE.replace("[run]\n", "[run]\ndt = 1e-6\n"))
    rc = main(["impact", str(scene), "--out", str(tmp_path / "x.h5")])
    assert rc == 2 and "stable time step" in capsys.readouterr().err


def test_impact_with_a_law_file_matches_the_builtin_ch(tmp_path, capsys):
    """A Carroll-Holt law file through --rve gives the same run as rve = "ch"."""
    from coupling.laws import CarrollHolt
    from macro.material.library import get_material

    m = get_material("nial_30_70")
    law = tmp_path / "ch.json"
    CarrollHolt(m.mu_s, m.Y, m.alpha0).save(law)
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE)
    main(["impact", str(scene), "--out", str(tmp_path / "a.h5")])
    main(["impact", str(scene), "--rve", str(law), "--out", str(tmp_path / "b.h5")])
    a, b = read_results(tmp_path / "a.h5"), read_results(tmp_path / "b.h5")
    assert b.law["specimen"]["file"] == str(law)
    assert np.array_equal(a.bodies["specimen"].x, b.bodies["specimen"].x)


def test_impact_failure_exits_1_and_keeps_the_frames(tmp_path, capsys):
    """An absurd Gruneisen parameter (1e6) makes the plunger's energy update singular
    at the first compression; the command says where in one line (exit 1) and the file
    keeps the frames written so far with a failed status."""
    scene = tmp_path / "bad_gamma.toml"
    scene.write_text(SCENE.replace('material = "steel_304"',
                                   'material = "steel_304"\nGamma0 = 1e6'))
    out = tmp_path / "f.h5"
    rc = main(["impact", str(scene), "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 1 and "body 'plunger'" in err and err.count("\n") == 1
    res = read_results(out)
    assert res.status.startswith("failed: ") and res.time.size >= 1


def test_law_path_in_a_scene_is_relative_to_the_scene_folder(tmp_path, capsys, monkeypatch):
    from coupling.laws import CarrollHolt
    from macro.material.library import get_material

    m = get_material("nial_30_70")
    (tmp_path / "laws").mkdir()
    CarrollHolt(m.mu_s, m.Y, m.alpha0).save(tmp_path / "laws" / "ch.json")
    (tmp_path / "scenes").mkdir()
    scene = tmp_path / "scenes" / "s.toml"
    scene.write_text(SCENE.replace('rve = "ch"', 'rve = "../laws/ch.json"'))
    assert '"../laws/ch.json"' in scene.read_text()
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # the path does not resolve from the working directory
    rc = main(["impact", str(scene), "--out", str(tmp_path / "r.h5")])
    assert rc == 0, capsys.readouterr().err
    res = read_results(tmp_path / "r.h5")
    assert res.law["specimen"]["source"] == "file"
    assert res.law["specimen"]["file"].endswith("laws/ch.json")
