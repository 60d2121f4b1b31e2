"""With roller lateral faces and the same piston, the 2D solution equals the 1D solution to
the mesh error: the differences of the pressure and porosity profiles fall under mesh
refinement of the 2D specimen (the 1D paper scene, coarse, at 130 m/s to 55 us; its
plunger history drives the 2D specimen as a PCHIP table; profiles at 52 us, where the
specimen is half compacted)."""

import numpy as np
import pytest

from macro.plane.build import build_plane_simulation
from macro.plane.paper import compare_profiles, quasi3d_scene_text
from macro.plane.results import PlaneResultsWriter, read_plane_results
from macro.results import ResultsWriter, read_results
from macro.scene import build_simulation, paper_scene, parse_scene

T_END = 55e-6


@pytest.fixture(scope="module")
def one_d(tmp_path_factory):
    path = tmp_path_factory.mktemp("equiv") / "paper_1d.h5"
    scene = paper_scene({"body.projectile.elements": 80, "body.plunger.elements": 16,
                         "body.specimen.elements": 160}, t_end=T_END, output_interval=0.5e-6)
    text = scene.text
    sim, laws = build_simulation(scene)
    with ResultsWriter(path, sim, scene_text=text, law=laws) as w:
        sim.run(T_END, 0.5e-6, writer=w)
    return path


def _two_d(one_d_path, ny, tmp_path):
    text = quasi3d_scene_text(str(one_d_path), fit="table", t_end=T_END, elements=(2, ny))
    sim, info = build_plane_simulation(parse_scene(text))
    out = tmp_path / f"q{ny}.h5"
    with PlaneResultsWriter(out, sim, scene_text=text, info=info) as w:
        sim.run(T_END, 1e-6, writer=w)
    return read_plane_results(out)


def test_2d_with_rollers_and_the_same_piston_converges_to_the_1d_solution(one_d, tmp_path):
    r1 = read_results(one_d)
    runs = [_two_d(one_d, ny, tmp_path) for ny in (10, 20, 40)]
    rows = [compare_profiles(r1, r2, times=(52e-6,))[0] for r2 in runs]
    for r2 in runs:  # the paper case's energy claims: balance within 1 %, hourglass < 1 %
        e = r2.energy
        scale = e["kinetic"][0] + np.abs(e["boundary_work"]).max()
        assert np.max(np.abs(e["total"] - e["total"][0])) < 0.01 * scale
        assert np.max(np.abs(e["hourglass"])) < 0.01 * e["internal"][-1]
    p = np.array([r["pressure_rms"] for r in rows])
    phi = np.array([r["porosity_rms"] for r in rows])
    assert rows[0]["porosity_1d_mean"] < 0.2  # compaction under way at 52 us
    assert np.all(np.diff(p) < 0.0) and np.all(np.diff(phi) < 0.0)
    assert p[-1] < 0.02 and phi[-1] < 0.005
    assert max(r["row_spread"] for r in rows) < 1e-9  # uniaxial: rows stay uniform
    # 4x finer: the difference at least halves (measured 2.5 % -> 1.2 %, 0.0074 -> 0.0036;
    # the 1D reference's own mesh error, 160 elements, keeps the rate below 1)
    assert p[-1] < 0.6 * p[0] and phi[-1] < 0.6 * phi[0]
