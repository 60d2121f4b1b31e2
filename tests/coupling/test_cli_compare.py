"""`rve compare` through coupling.cli.main: table, plots, cache reuse, argument errors."""

import csv

import numpy as np
import pytest

from coupling.cli import main
from coupling.commands.compare import named_laws, split_laws
from coupling.laws import CarrollHolt
from macro.material.library import get_material
from macro.scene import paper_scene

SCENE = paper_scene({'t_end': 1.5e-05, 'output_interval': 1e-06, 'body.projectile.elements': 32, 'body.plunger.elements': 8, 'body.specimen.elements': 12, 'body.specimen.heating': None, 'body.specimen.record': ['pressure', 'alpha', 'porosity']}).text


def test_split_and_name_laws():
    entries = split_laws("ch,a/bcc.json,{lattice = 'bcc', m = 3},x={kappa = 1e8, m = 2},ch")
    assert entries[2] == "{lattice = 'bcc', m = 3}"
    names = named_laws(entries)
    assert list(names) == ["ch", "bcc", "recipe1", "x", "ch_2"]
    assert names["x"] == "{kappa = 1e8, m = 2}"
    with pytest.raises(ValueError, match="unbalanced"):
        split_laws("ch,{m = 3")
    with pytest.raises(ValueError, match="empty"):
        split_laws("ch,,bcc")


def test_compare_ch_file_vs_builtin_writes_table_and_plots(tmp_path, capsys):
    law = CarrollHolt.for_material(get_material("nial_30_70")).save(tmp_path / "chf.json")
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE)
    out = tmp_path / "out"
    args = ["compare", "--laws", f"ch,{law},bcc", "--velocities", "52,112", "--scene",
            str(scene), "--out", str(out)]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "| chf | 112 |" in text
    names = sorted(p.name for p in out.glob("*.png"))
    assert names == ["fig32_interface_displacement.png", "fig33_material_points_112.png",
                     "fig34_bulk_porosity.png", "fig40_compaction_vs_velocity.png"]
    with open(out / "comparison.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["law"] for r in rows] == ["ch", "ch", "chf", "chf", "bcc", "bcc"]
    by = {(r["law"], float(r["velocity_m_s"])): r for r in rows}
    for v in (52.0, 112.0):  # the CH law file is the built-in CH: identical runs
        assert by[("ch", v)]["max_plunger_displacement_m"] == \
            by[("chf", v)]["max_plunger_displacement_m"]
        assert np.isfinite(float(by[("bcc", v)]["peak_pressure_Pa"]))
    # second call: same numbers from the cached runs
    assert main(args + ["--no-plots"]) == 0
    with open(out / "comparison.csv") as f:
        rows2 = list(csv.DictReader(f))
    assert [r["max_plunger_displacement_m"] for r in rows2] == \
        [r["max_plunger_displacement_m"] for r in rows]
    assert [r["result"] for r in rows2] == [r["result"] for r in rows]


@pytest.mark.parametrize("extra, msg", [
    (["--laws", "ch,missing.json"], "missing.json"),
    (["--laws", "ch", "--velocities", "52,abc"], "velocities"),
    (["--laws", "ch", "--beta-c", "2"], "beta_c"),
    (["--laws", "{kappa = -1}"], "kappa"),
])
def test_bad_arguments_exit_2_with_one_line(tmp_path, capsys, extra, msg):
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE)
    rc = main(["compare", "--scene", str(scene), "--out", str(tmp_path / "o"), *extra])
    err = capsys.readouterr().err
    assert rc == 2 and msg in err and err.count("\n") == 1
