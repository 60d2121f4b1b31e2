"""The maps of a law onto another alpha0 (coupling.law_map) against their closed forms,
and the ``map`` key of a scene's rve value (coupling.resolve.split_map / resolve_law)."""

import numpy as np
import pytest

from coupling.law_map import MAPS, map_law
from coupling.laws import ChebyshevLaw, PolynomialLaw, TabulatedLaw
from coupling.resolve import resolve_law, split_map
from macro.material.library import get_material

MAT = get_material("nial_30_70")
A0 = 8.0 / (np.pi * np.sqrt(3.0))  # BCC first contact
A1 = 1.0 / 0.70  # the specimen's
K = 2e9  # Pa
D = A0 - A1
R = (A1 - 1.0) / (A0 - 1.0)
ALPHAS = np.array([1.0, 1.1, 1.2, 1.3, 1.4, 1.42])


def quadratic(a, a0=A0):
    """p = K (a0 - alpha)^2 [Pa]: zero at a0, decreasing: the closed-form test law."""
    return K * (a0 - a) ** 2


CLOSED = {  # p'(alpha') of each map of the quadratic law
    "affine": lambda a: K * ((A1 - a) / R) ** 2,
    "shift": lambda a: K * (A1 - a) ** 2,
    "offset": lambda a: K * ((A0 - a) ** 2 - D ** 2),
}


def poly_law():
    return PolynomialLaw([K * A0 ** 2, -2 * K * A0, K], A0)


def cheb_law():
    s = np.polynomial.Chebyshev.fit(np.linspace(1, A0, 7), quadratic(np.linspace(1, A0, 7)),
                                    2, domain=[1.0, A0])
    return ChebyshevLaw(s.coef, 1.0, A0)


@pytest.mark.parametrize("how", MAPS)
@pytest.mark.parametrize("make", [poly_law, cheb_law])
def test_each_map_of_a_quadratic_law_is_its_closed_form(how, make):
    m = map_law(make(), A1, how)
    assert m.alpha0 == A1 and m.domain[0] == 1.0
    np.testing.assert_allclose(m.pressure(ALPHAS), CLOSED[how](ALPHAS), rtol=1e-9,
                               atol=1e-9 * K)
    assert m.provenance["rescaled"]["to_alpha0"] == A1


def test_affine_map_is_law_rescaled_bit_for_bit():
    law = poly_law()
    np.testing.assert_array_equal(map_law(law, A1, "affine").params, law.rescaled(A1).params)


@pytest.mark.parametrize("how", ["shift", "offset"])
def test_table_map_equals_the_original_table_at_the_mapped_alpha(how):
    a = np.linspace(1.0, A0, 9)
    law = TabulatedLaw(a, quadratic(a))
    m = map_law(law, A1, how)
    x = np.linspace(1.0, A1, 41)
    if how == "shift":
        want = law.pressure(x + D)
    else:
        want = law.pressure(x) - law.pressure(A1)
    np.testing.assert_allclose(m.pressure(x), want, rtol=1e-12, atol=1e-9)


def test_map_at_the_same_alpha0_is_identity_in_resolve(tmp_path):
    law = poly_law().rescaled(MAT.alpha0)
    f = law.save(tmp_path / "law.json")
    for how in MAPS:
        kind, params, info = resolve_law({"law": str(f), "map": how}, MAT)
        np.testing.assert_array_equal(params, law.params)
        assert "rescaled" not in info


def test_resolve_records_the_map_and_uses_it(tmp_path):
    f = poly_law().save(tmp_path / "bcc.json")
    _, p_aff, i_aff = resolve_law(str(f), MAT)
    _, p_def, _ = resolve_law({"law": str(f), "map": "affine"}, MAT)
    _, p_sh, i_sh = resolve_law(f"{{law = '{f}', map = 'shift'}}", MAT)
    np.testing.assert_array_equal(p_aff, p_def)
    np.testing.assert_array_equal(p_sh, map_law(poly_law(), MAT.alpha0, "shift").params)
    assert i_aff["rescaled"]["map"].startswith("alpha' = 1 + (alpha - 1)")
    assert i_sh["rescaled"]["map"].startswith("shift:")


@pytest.mark.parametrize("value, law_map", [({"law": "x.json", "map": "affin"}, None),
                                            ("x.json", "stretch")])
def test_bad_map_is_a_value_error_naming_the_key_and_the_allowed_maps(value, law_map):
    with pytest.raises(ValueError, match=r"map = .*allowed one of \('affine', 'offset', "):
        split_map(value, law_map)


def test_offset_refuses_a_specimen_looser_than_the_lattice():
    with pytest.raises(ValueError, match="offset.*alpha0 = 1.5"):
        map_law(poly_law(), 1.5, "offset")


def test_map_key_is_not_part_of_a_recipe():
    value, how = split_map({"lattice": "bcc", "cells": 1, "map": "offset"})
    assert value == {"lattice": "bcc", "cells": 1} and how == "offset"
    assert split_map({"law": "ch_dynamic", "map": "shift"}) == ({"law": "ch_dynamic"}, "shift")


def test_compare_keeps_the_map_in_the_scene_value(tmp_path):
    from coupling.compare import law_scene_value

    f = poly_law().save(tmp_path / "bcc.json")
    text = law_scene_value(f"{{law = '{f}', map = 'shift'}}", tmp_path / "laws")
    assert split_map(text) == (str(f.resolve()), "shift")
    assert law_scene_value({"law": str(f), "map": "affine"}, tmp_path) == str(f.resolve())


def test_law_map_argument_maps_a_law_file_and_a_parametric_law_ignores_it(tmp_path):
    f = poly_law().save(tmp_path / "bcc.json")
    _, params, info = resolve_law(str(f), MAT, law_map="offset")
    np.testing.assert_array_equal(params, map_law(poly_law(), MAT.alpha0, "offset").params)
    assert info["rescaled"]["map"].startswith("offset:")
    from coupling.laws import CarrollHolt

    ch = CarrollHolt(30e9, 200e6, A0).save(tmp_path / "ch.json")
    _, p_sh, i_sh = resolve_law(str(ch), MAT, law_map="shift")
    _, p_af, _ = resolve_law(str(ch), MAT)
    np.testing.assert_array_equal(p_sh, p_af)
    assert "not applied" in i_sh["rescaled"]["map"]
