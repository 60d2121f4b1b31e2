"""examples/sleeve_study.py: a rigid frictionless bore makes the axisymmetric specimen
uniaxial, so the 2D gas gun (projectile, deformable plunger, specimen in the bore) gives
the 1D model's plunger displacement at beta_c = 0 (coarse meshes, 100 us)."""

import pytest

from tests.examples.test_examples import load


def test_rigid_frictionless_bore_gives_the_1d_uniaxial_plunger_displacement():
    ratio = load("sleeve_study.py").main(quick=True)
    assert ratio == pytest.approx(1.0, abs=0.02)


def test_a_yielding_sleeve_run_balances_energy():
    """A 2 mm 4340 sleeve yields and opens a gap beside the plunger that the specimen's
    corner rises into; the two-pass plunger-specimen contact keeps the energy balance
    (one pass gained ~50 % of the impact energy on these meshes)."""
    import numpy as np

    mod = load("sleeve_study.py")
    r = mod.run_case(mod.sleeve_scene_text(2e-3, 0.0, mod.QUICK))
    assert r["failure"] == ""
    assert r["sleeve_ep"].max() > 0.05  # the sleeve yields
    assert np.max(np.abs(r["energy"])) < 0.01


def test_equivalent_beta_c_interpolates_the_scan():
    mod = load("sleeve_study.py")
    assert mod.equivalent_beta_c(6.5e-3, [0.0, 0.5], [6.0e-3, 7.0e-3]) == pytest.approx(0.25)
    assert mod.equivalent_beta_c(5.97e-3, [0.0, 0.5], [6.0e-3, 7.0e-3]) == 0.0  # mesh error
    assert mod.equivalent_beta_c(8e-3, [0.0, 0.5], [6.0e-3, 7.0e-3]) != 0.25  # NaN outside


def test_packaged_sleeve_scene_is_the_example_4mm_frictionless_case():
    from macro.plane.scene import plane_scene_to_toml
    from macro.scene import packaged_scene_text, parse_scene

    mod = load("sleeve_study.py")
    packaged = parse_scene(packaged_scene_text("sleeve"))
    example = parse_scene(mod.sleeve_scene_text(0.004, 0.0, mod.FULL))
    assert packaged.geometry == "axisymmetric"
    assert plane_scene_to_toml(packaged) == plane_scene_to_toml(example)
