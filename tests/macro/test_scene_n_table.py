"""Scene key ``n_table``: knots of the PCHIP loading tables of a porous body
(``porosity_solver = "table"``), validated, threaded to ``porous_eos_params``, out of
the canonical text (and run hash) at its default."""

import numpy as np
import pytest

from macro.material.build import porous_point
from macro.material.porosity import algorithm1 as por
from macro.material.porosity.params import N_TABLE_DEFAULT, PorositySolver
from macro.material.porous import (
    SP_EOS_N,
    SP_EOS_OFF,
)
from macro.scene import build_simulation, paper_scene, parse_scene, scene_to_toml

COARSE = {"projectile": 8, "plunger": 4, "specimen": 4}


def _scene(**specimen):
    return paper_scene({**{f"body.{k}.elements": n for k, n in COARSE.items()},
                        **{f"body.specimen.{k}": v for k, v in specimen.items()}})


def _eos(sim):
    params = sim.bodies[-1].params
    e0 = int(params[SP_EOS_OFF])
    return params[e0:e0 + int(params[SP_EOS_N])]


def test_default_is_the_porosity_builders_default():
    assert PorositySolver("table").n_table == N_TABLE_DEFAULT
    assert _scene().body("specimen").n_table == N_TABLE_DEFAULT


@pytest.mark.parametrize("n", [16, 100, 2048])
def test_n_table_reaches_the_specimen_params(n):
    """The body built from the scene has the params porous_point builds with
    the same n_table (bit for bit), and its table has about n knots."""
    sc = _scene(n_table=n)
    sim, _ = build_simulation(sc)
    mat = sc.body("specimen").material_obj
    params = porous_point(mat, (0, mat.crush_params()), heating="all",
                          solver=PorositySolver("table", n_table=n)).params
    np.testing.assert_array_equal(sim.bodies[-1].params, params)
    knots = int(_eos(sim)[por.EP_NTAB])
    assert abs(knots - n) <= 2  # one PCHIP per side of the crush onset, rounded counts


def test_more_knots_bring_the_table_closer_to_the_exact_solve():
    """p(J) from the tables of 16 and 256 knots against the bracketed solve (mode
    "solve") at J between knots: the error falls by well over the knot ratio."""
    sims = {n: build_simulation(_scene(n_table=n))[0] for n in (16, 256)}
    exact, _ = build_simulation(_scene(porosity_solver="solve"))
    mat = _scene().body("specimen").material_obj
    kind, law = 0, mat.crush_params()
    ep_s = _eos(exact)
    ep16 = _eos(sims[16])
    J = np.linspace(ep16[por.EP_JTAB_LO], min(ep16[por.EP_JSTAR], 1.0), 41)[1:-1] + 1.3e-4
    errs = {}
    for n, sim in sims.items():
        ep = _eos(sim)
        d = []
        for j in J:
            p_t, _, _, _, _, st_t = por.loading_point(ep, kind, law, j, 0.0, np.inf)
            p_s, _, _, _, _, st_s = por.loading_point(ep_s, kind, law, j, 0.0, np.inf)
            assert st_t == st_s == por.STATUS_OK
            d.append(abs(p_t - p_s) / abs(p_s))
        errs[n] = max(d)
    assert 0.0 < errs[256] < errs[16] / 16.0


def test_spelled_out_default_hashes_like_the_implicit_one():
    from coupling.runs import config_hash

    implicit, explicit = _scene(), _scene(n_table=N_TABLE_DEFAULT)
    assert scene_to_toml(explicit) == scene_to_toml(implicit)
    assert "n_table" not in scene_to_toml(implicit)
    assert config_hash(scene_to_toml(explicit), None) == config_hash(scene_to_toml(implicit),
                                                                     None)
    other = _scene(n_table=1024)
    assert "n_table = 1024" in scene_to_toml(other)
    assert parse_scene(scene_to_toml(other)).body("specimen").n_table == 1024
    assert config_hash(scene_to_toml(other), None) != config_hash(scene_to_toml(implicit),
                                                                  None)


@pytest.mark.parametrize("value, match", [
    (8, r"n_table = 8 is out of range; allowed an integer 16 <= n_table <= 65536"),
    (65537, r"n_table = 65537 is out of range"),
    (64.5, r"n_table = 64.5 is out of range; allowed an integer"),
    (True, r"n_table = True must be a number"),
    ("64", r"n_table = '64' must be a number"),
    (float("nan"), r"n_table = nan"),
])
def test_bad_n_table_names_field_value_and_range(value, match):
    with pytest.raises(ValueError, match=r"body 'specimen': " + match):
        _scene(n_table=value)


def test_n_table_needs_the_table_solver_and_a_porous_body():
    with pytest.raises(ValueError, match="n_table = 64 applies only with porosity_solver"):
        _scene(n_table=64, porosity_solver="solve")
    with pytest.raises(ValueError, match="body 'plunger': key 'n_table' applies only to "
                                         "porous"):
        paper_scene({"body.plunger.n_table": 64})
