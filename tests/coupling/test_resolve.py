"""coupling.resolve: law files and packing recipes as the scene's law_resolver; how a
learned law enters Algorithm 1 (paper Section 5.1); rve impact vs a scene, bit for bit."""

import json

import h5py
import numpy as np
import pytest

from coupling.cli import main
from coupling.laws import load_law
from coupling.resolve import (
    BCC_RECIPE,
    derive_cached,
    make_resolver,
    normalise_recipe,
    recipe_sha256,
    resolve_law,
)
from macro.material.library import get_material
from macro.scene import paper_scene

MAT = get_material("nial_30_70")

SMALL = paper_scene({'t_end': 4e-06, 'output_interval': 5e-07, 'body.projectile.elements': 20, 'body.plunger.elements': 10, 'body.specimen.elements': 10, 'body.projectile.length': 0.02, 'body.plunger.length': 0.01, 'body.specimen.length': 0.005, 'body.specimen.rve': 'RVE', 'body.specimen.sigma_0': None, 'body.specimen.record': ['porosity', 'pressure', 'alpha', 'temperature_rise']}).text


@pytest.fixture(scope="module")
def bcc(tmp_path_factory):
    """The paper's BCC law derived once (DEM, 1 cell, polynomial 6) in a tmp cache."""
    cache = tmp_path_factory.mktemp("laws")
    law, path, cached = derive_cached(BCC_RECIPE, cache)
    return law, path, cached, cache


@pytest.mark.parametrize("recipe, key", [
    ({"lattice": "hcp"}, "lattice"),
    ({"kappa": -1.0}, "kappa"),
    ({"m": float("nan")}, "m"),
    ({"cells": 0}, "cells"),
    ({"backend": "gpu"}, "backend"),
    ({"fit": "spline"}, "fit"),
    ({"alpha_min": 1.6}, "alpha_min"),
    ({"colour": 1}, "colour"),
    ("{lattice = ", "TOML"),
])
def test_bad_recipe_names_the_key(recipe, key):
    with pytest.raises(ValueError, match=key):
        normalise_recipe(recipe)


def test_recipe_hash_ignores_spelling_of_defaults_but_not_values():
    assert recipe_sha256({}) == recipe_sha256(BCC_RECIPE)
    assert recipe_sha256("{kappa = 530e6, m = 3}") == recipe_sha256({"m": 3.0})
    assert recipe_sha256({"kappa": 531e6}) != recipe_sha256({})


def test_derived_bcc_law_matches_the_lattice_closed_form(bcc):
    """Our DEM on a perfect BCC cell (affine) reproduces the shell-sum closed form; the
    degree-6 fit (Eq. 64) stays within 2 % of it where p > 1 % of p(1)."""
    from micro.closed_form import lattice_pressure_closed_form
    from micro.contact import SimilarityLaw

    law, path, cached, _ = bcc
    assert not cached and path.is_file() and path.with_suffix(".csv").is_file()
    assert law.kind_name == "polynomial"
    assert law.alpha0 == pytest.approx(8.0 / (np.pi * np.sqrt(3.0)), rel=1e-12)
    a = np.linspace(1.0, law.alpha0 - 0.02, 30)
    exact = lattice_pressure_closed_form("bcc", SimilarityLaw(530e6, 3.0), 1e-4, a)
    fitted = law.pressure(a)
    big = exact > 0.01 * exact[0]
    assert np.max(np.abs(fitted[big] / exact[big] - 1.0)) < 0.02
    assert law.provenance["recipe"]["kappa"] == 530e6


def test_second_resolution_reads_the_cache(bcc):
    law, path, _, cache = bcc
    mtime = path.stat().st_mtime_ns
    law2, path2, cached = derive_cached({"kappa": 530e6}, cache)
    assert cached and path2 == path and path.stat().st_mtime_ns == mtime
    assert np.array_equal(law2.params, law.params)


def test_recipe_is_rescaled_to_the_specimen_alpha0(bcc):
    """p'(alpha') = p(alpha) with alpha' - 1 = (alpha - 1)(alpha0' - 1)/(alpha0 - 1)."""
    law, _, _, cache = bcc
    kind, params, info = resolve_law("bcc", MAT, cache_dir=cache)
    assert info["rescaled"]["from_alpha0"] == law.alpha0
    assert info["rescaled"]["to_alpha0"] == MAT.alpha0
    from macro.material.crush.evaluate import crush_alpha0, crush_pressure

    assert crush_alpha0(kind, params) == pytest.approx(MAT.alpha0, rel=1e-12)
    r = (MAT.alpha0 - 1.0) / (law.alpha0 - 1.0)
    p_scale = float(law.pressure(1.0))  # monomial sums cancel near alpha0: absolute floor
    for a in (1.0, 1.1, 1.3, 1.45):
        assert crush_pressure(kind, params, 1.0 + (a - 1.0) * r) == pytest.approx(
            float(law.pressure(a)), rel=1e-9, abs=1e-10 * p_scale)
    # the same through an inline-table string and through make_resolver
    k2, p2, info2 = make_resolver(cache)("{lattice = 'bcc'}", MAT)
    assert k2 == kind and np.array_equal(p2, params)
    assert info2["recipe_sha256"] == info["recipe_sha256"]


def test_law_file_at_the_specimen_alpha0_is_not_rescaled(bcc, tmp_path):
    law, _, _, _ = bcc
    f = law.rescaled(MAT.alpha0).save(tmp_path / "law.json")
    kind, params, info = resolve_law(str(f), MAT)
    assert "rescaled" not in info and info["source"] == "file"
    assert np.array_equal(params, load_law(f).params)


def test_ch_and_missing_file():
    kind, params, info = resolve_law("ch", MAT)
    assert kind == 0 and np.array_equal(params, MAT.crush_params())
    with pytest.raises(FileNotFoundError, match="nope.json"):
        resolve_law("nope.json", MAT)


def test_learned_law_enters_algorithm_1_as_section_5_1_says(bcc):
    """Loading: alpha = law inverse of p with alpha v_s = J v0 and p = Eq. 12 at v_s, so
    p = p_law(alpha) whenever 1 < alpha < alpha0 (the paper's 'Eq. 64 whenever alpha > 1');
    after full compaction p = Eq. 12 at v_s = J v0 (alpha = 1). The low-pressure fix
    (Eq. 30) is inactive for this law (U_s has no interior minimum)."""
    from macro.material.crush.evaluate import crush_pressure
    from macro.material.eos.porous_hugoniot import porous_hugoniot_pressure
    from macro.material.porosity.algorithm1 import (
        EP_JSTAR,
        EP_V0,
        EP_VS0,
        ST_ALPHA,
        ST_VS,
        porosity_update,
    )
    from macro.material.porosity.params import porosity_initial_state, porous_eos_params

    _, _, _, cache = bcc
    kind, params, _ = resolve_law("bcc", MAT, cache_dir=cache)
    ep = porous_eos_params(MAT.rho_s, MAT.alpha0, MAT.Q, MAT.q, kind, params, MAT.nu_s)
    assert ep[EP_JSTAR] == 1.0
    st = porosity_initial_state(ep, kind, params)
    # the solve stops at |alpha v_s - J v0| <= rtol J v0 / 2 (rtol = 1e-12): p carries an
    # absolute error ~ K rtol with the stiffness K ~ 1e11 Pa of Eq. 12
    p_tol = 1e-9 * MAT.Q
    seen_porous = seen_dense = 0
    for J in np.linspace(0.995, 0.60, 300):
        p, _ = porosity_update(ep, kind, params, J, st)
        alpha, v_s = st[ST_ALPHA], st[ST_VS]
        assert alpha * v_s == pytest.approx(J * ep[EP_V0], rel=1e-12)
        assert p == pytest.approx(porous_hugoniot_pressure(v_s, ep[EP_V0], ep[EP_VS0],
                                                           MAT.Q, MAT.q), rel=1e-12, abs=p_tol)
        if alpha > 1.0 + 1e-6:
            assert p == pytest.approx(crush_pressure(kind, params, alpha), rel=1e-8, abs=p_tol)
            seen_porous += 1
        elif alpha == 1.0:
            assert v_s == pytest.approx(J * ep[EP_V0], rel=1e-14)
            seen_dense += 1
    assert seen_porous > 50 and seen_dense > 10


def _datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
        law = json.loads(f.attrs["law"])
    return out, law


def test_rve_impact_with_a_law_file_equals_the_scene_route_bit_for_bit(bcc, tmp_path):
    """`rve impact --rve law.json` and a scene with rve = "law.json" run through
    macro.scene with coupling.resolve.resolve_law give identical result arrays."""
    from macro.results import ResultsWriter
    from macro.scene import build_simulation, parse_scene

    law, _, _, _ = bcc
    f = law.rescaled(MAT.alpha0).save(tmp_path / "law.json")
    cli_scene = tmp_path / "cli.toml"
    cli_scene.write_text(SMALL.replace('rve = "RVE"', 'rve = "ch"'))
    out_cli = tmp_path / "cli.h5"
    assert main(["impact", str(cli_scene), "--rve", str(f), "--out", str(out_cli)]) == 0

    scene = parse_scene(SMALL.replace('rve = "RVE"', f'rve = "{f}"'))
    sim, laws = build_simulation(scene, law_resolver=resolve_law)
    out_scene = tmp_path / "scene.h5"
    with ResultsWriter(out_scene, sim, scene_text=scene.text, law=laws) as w:
        sim.run(scene.run.t_end, scene.run.output_interval, writer=w)
    a, law_a = _datasets(out_cli)
    b, law_b = _datasets(out_scene)
    # rve impact adds the XDMF sidecar's virtual views (group xdmf/, no data of their own)
    assert any(k.startswith("xdmf/") for k in a)
    a = {k: v for k, v in a.items() if not k.startswith("xdmf/")}
    assert sorted(a) == sorted(b)
    for name in a:
        assert np.array_equal(a[name], b[name]), name
    assert law_a["specimen"]["kind"] == law_b["specimen"]["kind"] == law.kind
    por = b["bodies/specimen/porosity"]
    assert np.all(np.isfinite(por)) and por[-1].min() < por[0].min()
