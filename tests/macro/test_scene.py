"""Scene files: validation (unknown keys, ranges), packaged paper scene, round trip."""

from pathlib import Path

import pytest

from macro.scene import (
    K1_DEFAULT,
    K2_DEFAULT,
    build_simulation,
    packaged_scene_text,
    paper_scene_text,
    parse_scene,
    scene_to_toml,
    with_changes,
)

SMALL = """
[run]
t_end = 2e-6
output_interval = 1e-6

[[body]]
name = "striker"
length = 0.01
elements = 10
velocity = 20.0
material = "delrin_steel"

[[body]]
name = "target"
length = 0.01
elements = 10
material = "steel_304"
"""


def test_unknown_body_key_is_an_error_naming_key_and_body():
    text = SMALL.replace('material = "steel_304"', 'material = "steel_304"\ncolour = 3')
    with pytest.raises(ValueError, match=r"body 'target': unknown key 'colour'"):
        parse_scene(text)


def test_unknown_run_key_and_top_level_key():
    with pytest.raises(ValueError, match=r"\[run\]: unknown key 'tend'"):
        parse_scene(SMALL.replace("t_end", "tend"))
    with pytest.raises(ValueError, match="unknown scene key"):
        parse_scene(SMALL + "\n[extra]\na = 1\n")


@pytest.mark.parametrize("old,new,match", [
    ("elements = 10\nvelocity", "elements = 0\nvelocity", "elements = 0 is out of range"),
    ("length = 0.01\nelements = 10\nvelocity", "length = -1\nelements = 10\nvelocity",
     "length = -1"),
    ("output_interval = 1e-6", "output_interval = 1e-5", "output_interval"),
    ('material = "steel_304"', 'material = "unobtainium"', "unknown"),
])
def test_out_of_range_values_are_errors(old, new, match):
    with pytest.raises(ValueError, match=match):
        parse_scene(SMALL.replace(old, new, 1))


def test_porous_only_keys_refused_on_elastic_body():
    text = SMALL.replace('material = "delrin_steel"', 'material = "delrin_steel"\nrve = "ch"')
    with pytest.raises(ValueError, match="body 'striker': key 'rve' applies only"):
        parse_scene(text)


def test_material_override_and_range_check():
    sc = parse_scene(SMALL.replace('material = "steel_304"', 'material = "steel_304"\nc0 = 4000.0'))
    assert sc.body("target")["material_obj"].c0 == 4000.0
    with pytest.raises(ValueError, match="body 'target'"):
        parse_scene(SMALL.replace('material = "steel_304"', 'material = "steel_304"\nc0 = -1.0'))


def test_default_contacts_between_consecutive_bodies():
    sc = parse_scene(SMALL)
    assert [c["between"] for c in sc.contacts] == [("striker", "target")]
    assert sc.contacts[0]["stiffness"] == K1_DEFAULT


def test_paper_scene_is_packaged_and_matches_the_example_copy():
    text = packaged_scene_text("paper")
    example = Path(__file__).resolve().parents[2] / "examples" / "paper" / "paper.toml"
    assert example.read_text() == text
    sc = parse_scene(text)
    assert [b["name"] for b in sc.bodies] == ["projectile", "plunger", "specimen"]
    assert [b["length"] for b in sc.bodies] == [0.32, 0.0315, 0.02]
    assert sc.body("specimen")["elements"] == 200
    assert sc.body("specimen")["material_obj"].sigma_0 == 90e6
    assert [c["stiffness"] for c in sc.contacts] == [K1_DEFAULT, K2_DEFAULT]
    assert sc.run["area"] == 4e-5


def test_canonical_toml_round_trip_and_changes():
    sc = parse_scene(packaged_scene_text("paper"))
    again = parse_scene(scene_to_toml(sc))
    assert scene_to_toml(again) == scene_to_toml(sc)
    ch = with_changes(sc, velocity=52.0, beta_c=0.375, elements=40, sigma_0=80e6)
    assert ch.bodies[0]["velocity"] == 52.0
    sp = ch.body("specimen")
    assert sp["beta_c"] == 0.375 and sp["elements"] == 40
    assert sp["material_obj"].sigma_0 == 80e6
    assert "velocity = 52.0" in ch.text


def test_build_lays_bodies_end_to_end_and_refuses_unknown_law():
    sim, _ = build_simulation(parse_scene(SMALL))
    assert sim.X[sim.node_offset[1] - 1] == pytest.approx(0.0)
    assert sim.X[sim.node_offset[1]] == pytest.approx(0.0)
    sc = with_changes(parse_scene(packaged_scene_text("paper")), rve="bcc_law.json",
                      elements=10)
    with pytest.raises(ValueError, match="rve = 'bcc_law.json'"):
        build_simulation(sc)


@pytest.mark.parametrize("name,velocity,beta_c", [("paper", 130.0, 0.0), ("paper_52", 52.0, 0.0),
                                                  ("paper_beta_c", 130.0, 0.375)])
def test_packaged_scenes_and_their_example_copies(name, velocity, beta_c):
    text = packaged_scene_text(name)
    example = Path(__file__).resolve().parents[2] / "examples" / "paper" / f"{name}.toml"
    assert example.read_text() == text
    sc = parse_scene(text)
    assert sc.bodies[0]["velocity"] == velocity
    assert sc.body("specimen")["beta_c"] == beta_c


def test_paper_scene_text_without_changes_is_the_packaged_scene():
    a = parse_scene(paper_scene_text())
    b = parse_scene(packaged_scene_text("paper"))
    assert (a.run, a.bodies, a.contacts) == (b.run, b.bodies, b.contacts)


def test_paper_scene_text_changes_and_defaults():
    sc = parse_scene(paper_scene_text(
        velocity=52.0, elements={"plunger": 8, "specimen": 12}, t_end=15e-6,
        output_interval=1e-6, stiffness=3e15, run={"dt_safety": 0.5},
        projectile={"length": 0.02}, specimen={"heating": None, "sigma_0": None,
                                               "tmd": 0.6, "record": ["porosity"]}))
    assert sc.run["t_end"] == 15e-6 and sc.run["output_interval"] == 1e-6
    assert sc.run["dt_safety"] == 0.5
    p, pl, sp = sc.bodies
    assert p["velocity"] == 52.0 and p["length"] == 0.02 and p["elements"] == 320
    assert pl["elements"] == 8 and sp["elements"] == 12
    assert sp["heating"] == "off" and sp["record"] == ("porosity",)  # None: the default
    assert sp["overrides"] == {"tmd": 0.6} and sp["material_obj"].tmd == 0.6
    assert [c["stiffness"] for c in sc.contacts] == [3e15, 3e15]
    # an int for elements meshes only the porous body
    sc = parse_scene(paper_scene_text(elements=20))
    assert [b["elements"] for b in sc.bodies] == [320, 63, 20]


def test_paper_scene_text_refuses_unknown_bodies_and_keys():
    with pytest.raises(ValueError, match="body 'anvil' not in the paper scene"):
        paper_scene_text(anvil={"length": 0.01})
    with pytest.raises(ValueError, match="elements: body 'anvil'"):
        paper_scene_text(elements={"anvil": 3})
    with pytest.raises(ValueError, match="unknown key 'tend'"):
        paper_scene_text(run={"tend": 1e-6})
    with pytest.raises(ValueError, match="body 'plunger': unknown key 'colour'"):
        parse_scene(paper_scene_text(plunger={"colour": 3}))
