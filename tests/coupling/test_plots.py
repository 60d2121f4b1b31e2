"""coupling.plots on short, coarse runs of the paper's scene (seconds in all)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coupling import plots
from coupling.runs import run_cached
from macro.material.library import get_material
from macro.results import read_results
from macro.scene import paper_scene

COARSE = {"projectile": 32, "plunger": 8, "specimen": 20}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """{(velocity, beta_c): Results} of 60 us runs on coarse meshes."""
    cache = tmp_path_factory.mktemp("runs")
    base = paper_scene({"t_end": 60e-6, "output_interval": 1e-6,
                        **{f"body.{name}.elements": n for name, n in COARSE.items()}})
    out = {}
    for v, b in ((52.0, 0.0), (130.0, 0.0), (130.0, 0.375)):
        out[v, b] = read_results(run_cached(base.edit({'velocity': v, 'beta_c': b}), cache))
    return out


def _png(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_fig_18_contact_displacements(runs, tmp_path):
    r = runs[52.0, 0.0]
    out = plots.fig_18(r, tmp_path / "f18.png")
    _png(tmp_path / "f18.png")
    u_N = r.bodies["plunger"].displacement[:, -1]
    z_1 = r.bodies["specimen"].displacement[:, 0]
    assert out["max_y_N_mm"] == pytest.approx(1e3 * u_N.max())
    assert out["max_mismatch_ps_um"] == pytest.approx(1e6 * np.abs(u_N - z_1).max())
    # the penalty contact: overlap = F / (K2 A0) wherever the bodies touch
    F = r.contacts["plunger__specimen"]
    gap = r.bodies["plunger"].x[:, -1] - r.bodies["specimen"].x[:, 0]
    np.testing.assert_allclose(F, 1e14 * 4e-5 * np.maximum(gap, 0.0), rtol=1e-9, atol=1e-9)
    assert out["max_y_N_mm"] > 0.1


def test_fig_19_normalisation(runs, tmp_path):
    r = runs[52.0, 0.0]
    out = plots.fig_19(r, tmp_path / "f19.png")
    _png(tmp_path / "f19.png")
    rho = get_material("delrin_steel").rho
    m_p = rho * 0.32  # projectile mass per unit area [kg/m2]
    assert out["E0_J_m2"] == pytest.approx(0.5 * m_p * 52.0 ** 2, rel=1e-12)
    assert out["P0_kg_m_s"] == pytest.approx(m_p * 52.0, rel=1e-12)
    assert out["total_start"] == pytest.approx(1.0, abs=1e-12)
    assert out["total_max_dev"] < 0.02  # energy conserved (heat counted as internal)
    assert out["kinetic_end"] + out["potential_end"] == pytest.approx(out["total_end"])
    assert 0.0 < out["kinetic_end"] < 1.0


def test_interface_and_bulk_figures(runs, tmp_path):
    by_v = {52.0: runs[52.0, 0.0], 130.0: runs[130.0, 0.0]}
    f21 = plots.fig_21(by_v, tmp_path / "f21.png")
    f26 = plots.fig_26(by_v, tmp_path / "f26.png")
    f20 = plots.fig_20({90e6: runs[130.0, 0.0]}, tmp_path / "f20.png")
    for n in (20, 21, 26):
        _png(tmp_path / f"f{n}.png")
    m = f21["max_interface_mm"]
    assert m[130.0] > m[52.0] > 0.0
    assert f20["max_interface_mm"][90e6] == m[130.0]
    assert f26["max_y_N_mm"] == m
    for v in by_v:
        assert f26["initial_bulk_porosity"][v] == pytest.approx(0.3, abs=1e-12)
        assert 0.0 <= f26["final_bulk_porosity"][v] <= 0.3 + 1e-12
    # a faster impact compacts more
    assert f26["final_bulk_porosity"][130.0] < f26["final_bulk_porosity"][52.0]


def test_bulk_porosity_is_solid_volume_balance(runs):
    """phi_bulk = 1 - V_solid / V with V_solid = sum(l_e (1 - phi_e)) (1D, beta_c = 0)."""
    b = runs[130.0, 0.0].bodies["specimen"]
    le = np.diff(b.x, axis=1)
    vs = np.sum(le * (1.0 - b.fields["porosity"]), axis=1)
    np.testing.assert_allclose(plots.bulk_porosity(runs[130.0, 0.0]),
                               1.0 - vs / np.sum(le, axis=1), rtol=1e-12)


def test_fig_22_and_27_material_points(runs, tmp_path):
    by_v = {130.0: runs[130.0, 0.0]}
    out = plots.fig_22(by_v, tmp_path / "f22.png", X0_mm=(0.0, 7.0, 12.4, 20.0))
    _png(tmp_path / "f22.png")
    pos = out["final_position_mm"][130.0]
    r = runs[130.0, 0.0]
    # X0 = 0 is the specimen front, z_1; X0 = 20 mm rests on the anvil
    assert pos[0] == pytest.approx(1e3 * r.bodies["specimen"].displacement[-1, 0])
    assert pos[-1] == pytest.approx(20.0, abs=1e-9)
    assert np.all(np.diff(pos) > 0.0)  # no interpenetration of material points
    f27 = plots.fig_27(r, tmp_path / "f27.png")
    _png(tmp_path / "f27.png")
    assert np.all(np.diff(f27["final_position_mm"]) > 0.0)
    assert all(0.0 <= p <= 0.3 + 1e-12 for p in f27["final_porosity"])
    assert all(p > 0.0 for p in f27["max_pressure_MPa"])


def test_fig_24_wave_speeds(runs, tmp_path):
    out = plots.fig_24(runs[130.0, 0.0], tmp_path / "f24.png")
    _png(tmp_path / "f24.png")
    assert out["precursor_speed_km_s"] > out["compaction_speed_km_s"] > 0.0
    assert out["precursor_points"] >= 10
    assert out["precursor_rvalue"] > 0.99
    # the precursor runs into material at rest: lab and material speeds agree
    assert out["precursor_speed_km_s"] == pytest.approx(out["precursor_material_speed_km_s"],
                                                        rel=1e-3)
    assert out["t_contact_us"] > 0.0 and math.isfinite(out["pore_collapse_onset_us"])


def test_fig_25_profiles(runs, tmp_path):
    r = runs[130.0, 0.0]
    out = plots.fig_25(r, tmp_path / "f25.png", times_us=(10.0, 20.0, 40.0))
    _png(tmp_path / "f25.png")
    tc = plots.contact_onset(r)
    assert 0.0 < tc < 10e-6
    # t_c: the contact force is at 0.1 % of its peak there (linear in time between frames)
    F = r.contacts["plunger__specimen"]
    assert np.interp(tc, r.time, F) == pytest.approx(1e-3 * F.max(), rel=1e-9)
    t_first = plots.contact_onset(r, frac=0.0)  # the first frame with a nonzero force
    assert t_first <= tc and F[np.searchsorted(r.time, t_first) - 1] == 0.0
    np.testing.assert_allclose(out["times_us"], [10.0, 20.0, 40.0], atol=0.5 + 1e-9)
    assert out["mean_porosity"][0] == pytest.approx(0.3, abs=1e-12)  # before p_crit
    assert out["mean_porosity"][-1] < 0.3


def test_fig_31_temperatures(runs, tmp_path):
    by_v = {52.0: runs[52.0, 0.0], 130.0: runs[130.0, 0.0]}
    out = plots.fig_31(by_v, tmp_path / "f31.png")
    _png(tmp_path / "f31.png")
    dT, dTp = np.array(out["dT_K"]), np.array(out["dT_plastic_K"])
    assert np.all(dT >= dTp - 1e-12) and np.all(dTp >= 0.0)
    assert dT[1] > dT[0]
    # Eq. 63 is the element mean of the recorded field
    assert dT[1] == pytest.approx(
        runs[130.0, 0.0].bodies["specimen"].fields["temperature_rise"][-1].mean())


def test_beta_c_figures(runs, tmp_path):
    by_b = {0.0: runs[130.0, 0.0], 0.375: runs[130.0, 0.375]}
    f35 = plots.fig_35(by_b, tmp_path / "f35.png")
    f36 = plots.fig_36(by_b, tmp_path / "f36.png")
    relaxed = {130.0: runs[130.0, 0.375]}
    plots.fig_37(relaxed, tmp_path / "f37.png")
    plots.fig_38(relaxed, tmp_path / "f38.png")
    f39 = plots.fig_39(relaxed, tmp_path / "f39.png")
    f40 = plots.fig_40({0.0: {130.0: runs[130.0, 0.0]}, 0.375: relaxed}, tmp_path / "f40.png")
    for n in range(35, 41):
        _png(tmp_path / f"f{n}.png")
    s = f36["min_mean_sigma22_MPa"]
    assert s[0.0] < 0.0 and s[0.375] < 0.0
    assert abs(s[0.375]) < abs(s[0.0])  # relaxing the lateral constraint relaxes sigma_22
    assert f40["max_interface_mm"][0.375][130.0] == f35["max_interface_mm"][0.375]
    assert f39["initial_bulk_porosity"][130.0] == pytest.approx(0.3, abs=1e-12)


def test_bad_input(runs, tmp_path):
    with pytest.raises(ValueError, match="non-empty"):
        plots.fig_21({}, tmp_path / "x.png")
    with pytest.raises(ValueError, match="X0"):
        plots.material_point_positions(runs[52.0, 0.0], [0.021])
