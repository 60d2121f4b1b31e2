"""Scene files: validation (unknown keys, ranges), packaged paper scene, round trip."""

from pathlib import Path

import pytest

from macro.scene import (
    K1_DEFAULT,
    K2_DEFAULT,
    build_simulation,
    packaged_scene_text,
    paper_scene,
    parse_scene,
    scene_to_toml,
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
    assert sc.body("target").material_obj.c0 == 4000.0
    with pytest.raises(ValueError, match="body 'target'"):
        parse_scene(SMALL.replace('material = "steel_304"', 'material = "steel_304"\nc0 = -1.0'))


def test_default_contacts_between_consecutive_bodies():
    sc = parse_scene(SMALL)
    assert [c.between for c in sc.contacts] == [("striker", "target")]
    assert sc.contacts[0].stiffness == K1_DEFAULT


def test_paper_scene_is_packaged_and_matches_the_example_copy():
    text = packaged_scene_text("paper")
    example = Path(__file__).resolve().parents[2] / "examples" / "paper" / "paper.toml"
    assert example.read_text() == text
    sc = parse_scene(text)
    assert [b.name for b in sc.bodies] == ["projectile", "plunger", "specimen"]
    assert [b.length for b in sc.bodies] == [0.32, 0.0315, 0.02]
    assert sc.body("specimen").elements == 200
    assert sc.body("specimen").material_obj.sigma_0 == 90e6
    assert [c.stiffness for c in sc.contacts] == [K1_DEFAULT, K2_DEFAULT]
    assert sc.run.area == 4e-5


def test_canonical_toml_round_trip_and_changes():
    sc = parse_scene(packaged_scene_text("paper"))
    again = parse_scene(scene_to_toml(sc))
    assert scene_to_toml(again) == scene_to_toml(sc)
    ch = sc.edit({'velocity': 52.0, 'beta_c': 0.375, 'elements': 40, 'sigma_0': 80000000.0})
    assert ch.bodies[0].velocity == 52.0
    sp = ch.body("specimen")
    assert sp.beta_c == 0.375 and sp.elements == 40
    assert sp.material_obj.sigma_0 == 80e6
    assert "velocity = 52.0" in ch.text


def test_build_lays_bodies_end_to_end_and_refuses_unknown_law():
    sim, _ = build_simulation(parse_scene(SMALL))
    assert sim.X[sim.node_offset[1] - 1] == pytest.approx(0.0)
    assert sim.X[sim.node_offset[1]] == pytest.approx(0.0)
    sc = parse_scene(packaged_scene_text('paper')).edit({'rve': 'bcc_law.json', 'elements': 10})
    with pytest.raises(ValueError, match="rve = 'bcc_law.json'"):
        build_simulation(sc)


@pytest.mark.parametrize("name,velocity,beta_c", [("paper", 130.0, 0.0), ("paper_52", 52.0, 0.0),
                                                  ("paper_beta_c", 130.0, 0.375)])
def test_packaged_scenes_and_their_example_copies(name, velocity, beta_c):
    text = packaged_scene_text(name)
    example = Path(__file__).resolve().parents[2] / "examples" / "paper" / f"{name}.toml"
    assert example.read_text() == text
    sc = parse_scene(text)
    assert sc.bodies[0].velocity == velocity
    assert sc.body("specimen").beta_c == beta_c


def test_paper_scene_without_changes_is_the_packaged_scene():
    a = paper_scene()
    b = parse_scene(packaged_scene_text("paper"))
    assert (a.run, a.bodies, a.contacts) == (b.run, b.bodies, b.contacts)
    assert a == b and a.text == b.text


def test_edit_scene_changes_and_defaults():
    sc = paper_scene({
        "velocity": 52.0, "body.plunger.elements": 8, "body.specimen.elements": 12,
        "t_end": 15e-6, "output_interval": 1e-6, "stiffness": 3e15, "run.dt_safety": 0.5,
        "body.projectile.length": 0.02, "body.specimen.heating": None,
        "body.specimen.sigma_0": None, "body.specimen.tmd": 0.6,
        "body.specimen.record": ["porosity"]})
    assert sc.run.t_end == 15e-6 and sc.run.output_interval == 1e-6
    assert sc.run.dt_safety == 0.5
    p, pl, sp = sc.bodies
    assert p.velocity == 52.0 and p.length == 0.02 and p.elements == 320
    assert pl.elements == 8 and sp.elements == 12
    assert sp.heating == "off" and sp.record == ("porosity",)  # None: the default
    assert sp.overrides == {"tmd": 0.6} and sp.material_obj.tmd == 0.6
    assert [c.stiffness for c in sc.contacts] == [3e15, 3e15]
    assert parse_scene(sc.text) == sc  # the canonical text reads back to the same scene
    # an int for elements meshes only the porous body; mesh scales every body
    assert [b.elements for b in paper_scene(elements=20).bodies] == [320, 63, 20]
    assert [b.elements for b in paper_scene(mesh=0.5, elements=30).bodies] == [160, 32, 30]
    # a shorter t_end caps the output interval unless that is given too
    assert paper_scene(t_end=0.2e-6).run.output_interval == 0.2e-6
    assert paper_scene({"contact.plunger__specimen.stiffness": 5e13}).contacts[1].stiffness \
        == 5e13


def test_edit_scene_refuses_unknown_bodies_and_keys():
    with pytest.raises(ValueError, match="body 'anvil' not in scene"):
        paper_scene({"body.anvil.length": 0.01})
    with pytest.raises(ValueError, match=r"unknown \[run\] key 'tend'"):
        paper_scene({"run.tend": 1e-06})
    with pytest.raises(ValueError, match="body 'plunger': unknown key 'colour'"):
        paper_scene({"body.plunger.colour": 3})
    with pytest.raises(ValueError, match="edit key 'colour' is unknown"):
        paper_scene(colour=3)
    with pytest.raises(ValueError, match="contact.<a>__<b>.stiffness"):
        paper_scene({"contact.a__b.stiffness": 1e14})
    with pytest.raises(ValueError, match="name cannot be changed"):
        paper_scene({"body.plunger.name": "p"})


def test_scene_specs_are_frozen():
    import dataclasses

    sc = paper_scene()
    with pytest.raises(dataclasses.FrozenInstanceError):
        sc.run.t_end = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        sc.bodies[0].velocity = 1.0


@pytest.mark.parametrize("bad,match", [("a\\u0000b", "name"), (".", "name"), ("p/q", "name")])
def test_body_names_that_would_break_result_files_are_refused(bad, match):
    with pytest.raises(ValueError, match=match):
        parse_scene(SMALL.replace('name = "target"', f'name = "{bad}"'))


def test_duplicate_contact_is_refused():
    text = SMALL + '[[contact]]\nbetween = ["striker", "target"]\n' * 2
    with pytest.raises(ValueError, match="declared twice"):
        parse_scene(text)


def test_low_pressure_key_reaches_algorithm1_and_keeps_the_default_hash():
    from macro.material.porosity.algorithm1 import EP_LOWP, LOWP_PAPER, LOWP_PORES
    from macro.material.porous import SP_EOS_OFF

    base = paper_scene()
    assert base.body("specimen").low_pressure == "paper"
    assert "low_pressure" not in base.text  # the default is left out: same run hashes
    pores = base.edit(low_pressure="pores")
    assert pores.body("specimen").low_pressure == "pores"
    assert parse_scene(pores.text) == pores
    for scene, code in ((base, LOWP_PAPER), (pores, LOWP_PORES)):
        sim, _ = build_simulation(scene.edit(mesh=0.1))
        prm = sim.bodies[2].params
        assert prm[int(prm[SP_EOS_OFF]) + EP_LOWP] == code
    with pytest.raises(ValueError, match="low_pressure"):
        base.edit({"body.specimen.low_pressure": "cold"})
    with pytest.raises(ValueError, match="porous"):
        base.edit({"body.plunger.low_pressure": "pores"})
