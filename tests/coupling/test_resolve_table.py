"""A scene's ``rve`` as a TOML table (a packing recipe): validated by macro as a table
of scalars, round-tripped in the canonical text, resolved by coupling.resolve exactly
as the same recipe written as inline-table text."""

import numpy as np
import pytest

from coupling.resolve import make_resolver, normalise_recipe, recipe_sha256
from coupling.runs import config_hash
from macro.scene import (
    build_simulation,
    paper_scene,
    parse_scene,
    scene_to_toml,
)

COARSE = {"projectile": 8, "plunger": 4, "specimen": 4}
RECIPE = {"lattice": "bcc", "cells": 2, "kappa": 530e6, "m": 3, "steps": 20}
RECIPE_TEXT = "{lattice = 'bcc', cells = 2, kappa = 530e6, m = 3, steps = 20}"


def _text(rve):
    return paper_scene({**{f"body.{k}.elements": n for k, n in COARSE.items()},
                        "body.specimen.rve": rve}).text


def _subtable_text():
    """The paper scene with the specimen's rve written as a [body.rve] sub-table, the
    way a user writes it, in another key order and with m as a float."""
    base = _text("ch")
    lines = [ln for ln in base.splitlines() if ln != 'rve = "ch"']
    head, rest = "\n".join(lines).split("\n[[contact]]", 1)
    return (head + "\n\n[body.rve]\nsteps = 20\nm = 3.0\nkappa = 530e6\ncells = 2\n"
            'lattice = "bcc"\n\n[[contact]]' + rest)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("laws")


def test_table_is_validated_passed_through_and_round_trips():
    sc = parse_scene(_subtable_text())
    rve = sc.body("specimen").rve
    assert rve == {"steps": 20, "m": 3.0, "kappa": 530e6, "cells": 2, "lattice": "bcc"}
    text = scene_to_toml(sc)
    assert '[body.rve]\ncells = 2\nkappa = 530000000.0\nlattice = "bcc"\nm = 3.0\nsteps = 20\n' \
        in text  # canonical: a sub-table with sorted keys
    again = parse_scene(text)
    assert scene_to_toml(again) == text and again.body("specimen").rve == rve
    # the inline spelling (other key order) is the same scene, the same hash
    inline = parse_scene(_text({"lattice": "bcc", "cells": 2, "kappa": 530e6, "m": 3.0,
                                "steps": 20}))
    assert scene_to_toml(inline) == text
    assert config_hash(scene_to_toml(inline), None) == config_hash(text, None)
    # the CLI override keeps a table a table
    ch = parse_scene(_text('ch')).edit({'rve': RECIPE})
    assert ch.body("specimen").rve == RECIPE


@pytest.mark.parametrize("rve, match", [
    ({}, r"rve = \{\} is an empty table"),
    ("", r"rve = ''; allowed a non-empty string or a non-empty table"),
    ({"lattice": "bcc", "kappa": float("nan")}, r"rve.kappa = nan is out of range; "
                                                r"allowed finite"),
    ({"lattice": "bcc", "cells": [1, 2]}, r"rve.cells = \[1, 2\]; allowed a string, "
                                          r"number or boolean"),
    (3, r"rve = 3; allowed a non-empty string or a non-empty table"),
])
def test_macro_refuses_tables_that_are_not_tables_of_scalars(rve, match):
    with pytest.raises(ValueError, match=r"body 'specimen': " + match):
        parse_scene(_text(rve))


def test_nested_table_is_refused():
    text = _subtable_text().replace("[[contact]]", "[body.rve.extra]\nx = 1\n\n[[contact]]",
                                    1)
    with pytest.raises(ValueError, match=r"rve.extra = \{'x': 1\}; allowed a string"):
        parse_scene(text)


def test_table_and_text_recipe_give_the_same_law(cache):
    """The table and the text of one recipe: the same normalised recipe and hash, one
    law file in the cache, the same (kind, params) and a bit-identical specimen."""
    assert normalise_recipe(RECIPE) == normalise_recipe(RECIPE_TEXT)
    assert recipe_sha256(RECIPE) == recipe_sha256(RECIPE_TEXT)
    resolver = make_resolver(cache)
    sim_t, info_t = build_simulation(parse_scene(_subtable_text()), law_resolver=resolver)
    sim_s, info_s = build_simulation(parse_scene(_text(RECIPE_TEXT)), law_resolver=resolver)
    a, b = info_t["specimen"], info_s["specimen"]
    assert a["recipe_sha256"] == b["recipe_sha256"] == recipe_sha256(RECIPE)
    assert a["kind"] == b["kind"] and a["params"] == b["params"]
    assert a["rescaled"] == b["rescaled"]  # BCC alpha0 1.4702 -> the specimen's 1/0.7
    assert {k: v for k, v in a.items() if k != "rve"} == \
        {k: v for k, v in b.items() if k != "rve"}
    assert a["rve"] == parse_scene(_subtable_text()).body("specimen").rve
    np.testing.assert_array_equal(sim_t.bodies[-1].params, sim_s.bodies[-1].params)
    assert len(list(cache.glob("*.json"))) == 1  # derived once, read the second time
    # and the cached run of the table scene is named stably
    from coupling.runs import cached_path

    sc = parse_scene(_subtable_text())
    assert cached_path(sc, cache, resolver) == cached_path(parse_scene(scene_to_toml(sc)),
                                                           cache, resolver)


@pytest.mark.parametrize("bad, match", [
    ({"lattice": "bcc", "colour": 1}, r"unknown key\(s\) colour = 1; allowed keys "
                                      r"\['alpha_min', .*'lattice'"),
    ({"packing": "bcc"}, r"packing = 'bcc'; allowed keys .*the key 'lattice'"),
    ({"lattice": "hcp"}, r"lattice = 'hcp' is out of range; allowed one of"),
    ({"lattice": "bcc", "kappa": -1.0}, r"kappa = -1.0 Pa is out of range; allowed > 0"),
    ({"lattice": "bcc", "cells": 1.5}, r"cells = 1.5 is out of range; allowed an integer"),
])
def test_bad_table_keys_name_key_value_and_allowed(bad, match, cache):
    sc = parse_scene(_text(bad))
    with pytest.raises(ValueError, match=r"recipe: .*" + match):
        build_simulation(sc, law_resolver=make_resolver(cache))
