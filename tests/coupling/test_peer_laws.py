"""The peers' laws and dynamic pore collapse as RVE laws: defaults fitted to our
Carroll-Holt model, law files, scene values and their refusals."""

import numpy as np
import pytest

from coupling.laws import DynamicCarrollHolt, HerrmannLaw, JutziLaw, law_from_json
from coupling.peer_defaults import epsilon_alpha_default, herrmann_default, jutzi_default
from coupling.resolve import resolve_law
from coupling.resolve_peer import PEER_NAMES, peer_law
from macro.material.crush.carroll_holt import carroll_holt_p_crit, ch_full_alpha
from macro.material.library import get_material

MAT = get_material("nial_30_70")


def test_herrmann_and_jutzi_defaults_start_crushing_at_the_carroll_holt_onset():
    p_crit = carroll_holt_p_crit(MAT.Y, MAT.alpha0)
    h, j = herrmann_default(MAT), jutzi_default(MAT)
    assert h.values["Pe"] == pytest.approx(p_crit, rel=1e-14)
    assert j.values["Pe"] == pytest.approx(p_crit, rel=1e-14)
    assert h.alpha0 == j.alpha0 == MAT.alpha0
    # the fits follow the simplified Carroll-Holt distension to a few hundredths
    assert h.provenance["rms_alpha"] < 0.03 and j.provenance["rms_alpha"] < 0.01
    # Jutzi's elastic branch ends at the full Carroll-Holt law's distension at p_crit
    assert j.alphae == pytest.approx(ch_full_alpha(MAT.crush_params(), p_crit), rel=1e-9)


def test_epsilon_alpha_default_reproduces_the_ch_loading_distension():
    law = epsilon_alpha_default(MAT)
    assert law.provenance["rms_alpha"] < 2e-3
    assert law.values["eps_x"] < law.values["eps_e"] < 0.0
    with pytest.raises(ValueError, match="no crush curve"):
        law.pressure(1.2)


@pytest.mark.parametrize("name", PEER_NAMES)
def test_peer_law_files_round_trip_exactly(name):
    law, _ = peer_law(name, MAT)
    back = law_from_json(law.to_json())
    assert type(back) is type(law)
    np.testing.assert_array_equal(back.params, law.params)
    assert back.values == law.values


def test_scene_tables_override_the_defaults_and_keep_the_material_alpha0():
    law, info = peer_law({"law": "herrmann", "Ps": 9e8}, MAT)
    assert isinstance(law, HerrmannLaw) and law.values["Ps"] == 9e8
    assert law.values["Pe"] == herrmann_default(MAT).values["Pe"]
    law, _ = peer_law({"law": "jutzi", "n2": 3.0}, MAT)
    assert isinstance(law, JutziLaw) and law.values["n2"] == 3.0
    law, _ = peer_law({"law": "ch_dynamic", "pore_radius": 2e-6, "viscosity": 1.0}, MAT)
    assert isinstance(law, DynamicCarrollHolt)
    assert law.values["pore_radius"] == 2e-6 and law.values["viscosity"] == 1.0
    b0 = 10e-6
    law, _ = peer_law({"law": "ch_dynamic", "particle_radius": b0}, MAT)
    a0 = law.values["pore_radius"]
    assert b0 ** 3 / (b0 ** 3 - a0 ** 3) == pytest.approx(MAT.alpha0, rel=1e-12)


def test_resolve_law_gives_the_kernels_the_law_kind_and_params():
    for name in PEER_NAMES:
        kind, params, info = resolve_law(name, MAT)
        law, _ = peer_law(name, MAT)
        assert kind == law.kind
        np.testing.assert_array_equal(params, law.params)


@pytest.mark.parametrize("value,match", [
    ({"law": "herrmann", "Pf": 1e8}, r"unknown key\(s\) \['Pf'\]"),
    ({"law": "herrmann", "Ps": "big"}, "Ps = 'big' is out of range"),
    ({"law": "herrmann", "Ps": 1e8}, "herrmann: Ps ="),
    ({"law": "ch_dynamic", "viscosity": -1.0}, "ch_dynamic: viscosity ="),
    ({"law": "ch_dynamic", "pore_radius": 1e-6, "particle_radius": 1e-5}, "both given"),
    ({"law": "ch_dynamic", "particle_radius": -1e-6}, "particle_radius = -1e-06 m is out"),
    ({"law": "ch_dynamic", "static": "bcc"}, "static = 'bcc' is out of range"),
    ({"law": "p_alpha"}, r"rve.law = 'p_alpha' is out of range"),
])
def test_bad_scene_values_are_refused_naming_the_key(value, match):
    with pytest.raises(ValueError, match=match):
        peer_law(value, MAT)


def test_rve_compare_passes_the_peer_laws_on_by_name_and_as_tables():
    from coupling.commands.compare import named_laws
    from coupling.compare import law_scene_value

    assert named_laws(["ch", "herrmann", "ch_dynamic"]) == {
        "ch": "ch", "herrmann": "herrmann", "ch_dynamic": "ch_dynamic"}
    for value in ("jutzi", "epsilon_alpha", {"law": "ch_dynamic", "viscosity": 1.0}):
        assert law_scene_value(value, laws_dir=None) == value
