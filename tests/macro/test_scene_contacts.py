"""Adjacent bodies need a contact (issue 16): a scene whose [[contact]] list omits a
consecutive pair is refused naming the pair; kind = "none" says so on purpose; bodies
without a contact that interpenetrate stop the run naming the pair."""

import pytest

from macro.bar.bodies import elastic_body
from macro.bar.solver import Contact, Simulation
from macro.scene import build_simulation, parse_scene
from tests.macro.test_scene import SMALL

THIRD = """
[[body]]
name = "anvil"
length = 0.01
elements = 10
material = "steel_304"
"""


def contact(a, b, extra=""):
    return f'\n[[contact]]\nbetween = ["{a}", "{b}"]\n{extra}'


def test_a_scene_missing_the_contact_of_adjacent_bodies_is_refused_naming_them():
    text = SMALL + THIRD + contact("striker", "target")
    with pytest.raises(ValueError, match=r"'target' and 'anvil'.*no \[\[contact\]\]"):
        parse_scene(text)


def test_every_adjacent_pair_declared_is_accepted():
    text = SMALL + THIRD + contact("striker", "target") + contact("target", "anvil")
    assert [c.between for c in parse_scene(text).contacts] == [("striker", "target"),
                                                               ("target", "anvil")]


def test_no_contact_list_still_means_every_consecutive_pair():
    assert [c.between for c in parse_scene(SMALL + THIRD).contacts] == [
        ("striker", "target"), ("target", "anvil")]


def test_kind_none_is_an_explicit_choice_that_round_trips_and_adds_no_contact():
    sc = parse_scene(SMALL + contact("striker", "target", 'kind = "none"'))
    assert sc.contacts[0].kind == "none"
    assert parse_scene(sc.text) == sc
    sim, _ = build_simulation(sc)
    assert sim.contacts == []


def test_bodies_without_a_contact_that_interpenetrate_stop_the_run_naming_them():
    # the striker (20 m/s) runs into the target it has no contact with
    sc = parse_scene(SMALL + contact("striker", "target", 'kind = "none"'))
    sim, _ = build_simulation(sc)
    with pytest.raises(FloatingPointError, match=r"'striker' and 'target' interpenetrate"):
        sim.run(sc.run.t_end, sc.run.output_interval)


def test_bodies_without_a_contact_that_move_apart_run():
    a = elastic_body("a", -0.01, 0.01, 10, 7800.0, 200e9, 0.3, velocity=-1.0)
    b = elastic_body("b", 0.0, 0.01, 10, 7800.0, 200e9, 0.3, velocity=1.0)
    sim = Simulation([a, b], [])
    sim.run(2e-6, 1e-6)
    assert sim.t == pytest.approx(2e-6)


def test_bodies_with_a_contact_are_not_flagged():
    a = elastic_body("a", -0.01, 0.01, 10, 7800.0, 200e9, 0.3, velocity=20.0)
    b = elastic_body("b", 0.0, 0.01, 10, 7800.0, 200e9, 0.3)
    sim = Simulation([a, b], [Contact("a", "b", 1e16)])
    sim.run(2e-6, 1e-6)
    assert sim.contact_f.max() > 0.0
