"""Closed-form lattice compression: shells, contact onsets, p = -de/dv."""

import math

import numpy as np
import pytest

from micro.closed_form import (
    lattice_coordination_closed_form,
    lattice_energy_closed_form,
    lattice_pressure_closed_form,
    lattice_shells,
    shell_contact_alpha,
)
from micro.contact import HertzLaw, SimilarityLaw

D = 50e-6


def test_bcc_shells():
    s, z = lattice_shells("bcc", 5)
    assert np.allclose(s**2, [0.75, 1.0, 2.0, 2.75, 3.0], rtol=1e-14)
    assert list(z) == [8, 6, 12, 24, 8]
    assert list(lattice_shells("fcc", 3)[1]) == [12, 6, 24]
    assert list(lattice_shells("sc", 3)[1]) == [6, 12, 8]


def test_contact_onsets():
    assert shell_contact_alpha("bcc", 0) == pytest.approx(8 / (math.pi * math.sqrt(3)))
    assert shell_contact_alpha("bcc", 1) == pytest.approx(3 / math.pi)  # 0.9549
    assert shell_contact_alpha("sc", 0) == pytest.approx(6 / math.pi)
    assert shell_contact_alpha("fcc", 0) == pytest.approx(3 * math.sqrt(2) / math.pi)
    a2 = shell_contact_alpha("bcc", 1)
    assert lattice_coordination_closed_form("bcc", D, a2 * (1 + 1e-9)) == 8
    assert lattice_coordination_closed_form("bcc", D, a2 * (1 - 1e-9)) == 14
    assert lattice_pressure_closed_form("bcc", SimilarityLaw(), D, 1.5) == 0.0


@pytest.mark.parametrize("kind", ["sc", "bcc", "fcc"])
@pytest.mark.parametrize("law", [SimilarityLaw(530e6, 3.0), HertzLaw(200e9, 0.3)],
                         ids=["similarity", "hertz"])
def test_pressure_is_minus_energy_derivative(kind, law):
    nb = {"sc": 1, "bcc": 2, "fcc": 4}[kind]
    vs = math.pi * D**3 / 6  # solid volume per particle
    for alpha in (1.3, 1.0, 0.93):
        h = 1e-6 * alpha
        de = (lattice_energy_closed_form(kind, law, D, alpha + h)
              - lattice_energy_closed_form(kind, law, D, alpha - h)) / (2 * h * vs)
        p = lattice_pressure_closed_form(kind, law, D, alpha)
        if alpha < shell_contact_alpha(kind, 0):
            assert p > 0
            assert p == pytest.approx(-de, rel=1e-6)
    assert nb >= 1
