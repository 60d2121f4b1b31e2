"""`rve impact` of 2D scenes (coupling/impact_plane.py): results, XDMF and maps, the
2D-only options, and `--rve` on a porous 2D body."""

from pathlib import Path

import pytest

from coupling.cli import main
from macro.plane.results import read_plane_results

POROUS = """
[run]
geometry = "axisymmetric"
t_end = 4e-6
output_interval = 1e-6

[[body]]
name = "specimen"
material = "nial_30_70"
origin = [0.0, 0.0]
size = [0.003, 0.006]
elements = [2, 6]
record = ["pressure", "porosity"]

[[boundary]]
nodes = "specimen.bottom"
fix = "y"

[[wall]]
name = "bore"
nodes = ["specimen.right"]
point = [0.003, 0.0]
normal = [-1.0, 0.0]

[[boundary]]
nodes = "specimen.top"
component = "y"
velocity = -150.0
"""


def test_impact_runs_a_2d_scene_with_xdmf_and_maps(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text(POROUS)
    out = tmp_path / "run.h5"
    rc = main(["impact", str(scene), "--out", str(out), "--plots", str(tmp_path / "maps")])
    assert rc == 0
    captured = capsys.readouterr()
    text = captured.out
    assert "axisymmetric" in text and "step set by" in text and "run.xdmf" in text
    assert "warning" not in captured.err  # balanced to ~1e-4
    res = read_plane_results(out)
    assert res.complete and res.bodies["specimen"].fields["porosity"].shape == (5, 12)
    assert Path(tmp_path / "run.xdmf").is_file()
    assert {p.name for p in (tmp_path / "maps").iterdir()} == {"map_porosity.png",
                                                               "map_pressure.png"}


def test_impact_2d_takes_rve_and_refuses_the_1d_options(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text(POROUS)
    rc = main(["impact", str(scene), "--rve", "ch_full", "--out", str(tmp_path / "a.h5")])
    assert rc == 0
    assert read_plane_results(tmp_path / "a.h5").law["specimen"]["rve"] == "ch_full"
    rc = main(["impact", str(scene), "--beta-c", "0.3", "--out", str(tmp_path / "b.h5")])
    assert rc == 2
    assert "--beta-c applies to 1D scenes" in capsys.readouterr().err


def test_impact_2d_runs_a_learned_law_file(tmp_path, capsys):
    """A Chebyshev fit of the closed-form BCC curve (a learned law, kind 3) as the RVE
    law of the 2D specimen through --rve: the run compacts and records the law file."""
    import numpy as np

    from coupling.fit import fit_law
    from coupling.laws import ALPHA0_BCC
    from micro.closed_form import lattice_pressure_closed_form
    from micro.contact import SimilarityLaw

    a = np.linspace(1.0, ALPHA0_BCC, 60)
    p = lattice_pressure_closed_form("bcc", SimilarityLaw(530e6, 3.0), 1e-4, a)
    law, _ = fit_law(a, p, kind="chebyshev", order=8, alpha0=ALPHA0_BCC, m=3.0)
    path = tmp_path / "bcc.json"
    law.save(path)
    scene = tmp_path / "s.toml"
    scene.write_text(POROUS.replace("velocity = -150.0", "velocity = -300.0"))
    rc = main(["impact", str(scene), "--rve", str(path), "--out", str(tmp_path / "l.h5")])
    assert rc == 0
    res = read_plane_results(tmp_path / "l.h5")
    assert res.law["specimen"]["file"] == str(path)
    assert res.bodies["specimen"].fields["porosity"][-1].min() < 0.29


@pytest.mark.filterwarnings("ignore:body 'specimen'. hourglass energy")  # 2 radial elements
def test_impact_2d_warns_when_a_contact_creates_energy(tmp_path, capsys):
    """The sleeve example with its plunger-specimen contact reduced to one pass: the
    specimen's corner leaves the plunger's face and the plunger's corner sinks into it,
    gaining ~50 % of the impact energy (tests/examples/test_sleeve_study.py has the fix)."""
    from tests.examples.test_examples import load

    mod = load("sleeve_study.py")
    text = mod.sleeve_scene_text(2e-3, 0.0, mod.QUICK)
    reverse = (f'[[contact]]\nslave = "plunger.bottom"\nmaster = "specimen.top"\n'
               f'stiffness = {mod.PENALTY!r}\n')
    assert reverse in text
    scene = tmp_path / "one_pass.toml"
    scene.write_text(text.replace(reverse, ""))
    assert main(["impact", str(scene), "--out", str(tmp_path / "r.h5")]) == 0
    err = capsys.readouterr().err
    assert "warning: the energy balance is off by" in err and "reverse pair" in err
