"""coupling/quasi3d.py: the quasi-3D check end to end on coarse meshes (a short 1D run,
2D meshes of 2 x 16): the differences, the verdict and the three figures."""

from pathlib import Path

from coupling.quasi3d import report_section, run_quasi3d
from macro.results import ResultsWriter
from macro.scene import build_simulation, paper_scene


def test_quasi3d_check_runs_and_reports(tmp_path):
    scene = paper_scene({"body.projectile.elements": 40, "body.plunger.elements": 8,
                         "body.specimen.elements": 40}, t_end=70e-6, output_interval=0.5e-6)
    text = scene.text
    sim, laws = build_simulation(scene)
    one_d = tmp_path / "paper_1d.h5"
    with ResultsWriter(one_d, sim, scene_text=text, law=laws) as w:
        sim.run(70e-6, 0.5e-6, writer=w)
    s = run_quasi3d(tmp_path, one_d_result=one_d, t_end=70e-6, elements=(2, 16))
    assert len(s["paper_piston"]) == 3 and len(s["same_piston"]) == 3
    same = s["same_piston"]
    assert max(r["pressure_rms"] for r in same) < 0.1
    assert s["verdict"].startswith(("PASS", "FAIL")) and "limits" in s["verdict"]
    assert all(Path(p).is_file() for p in s["figures"])
    text = report_section(s)
    assert "Verdict" in text and "| 52 |" in text
