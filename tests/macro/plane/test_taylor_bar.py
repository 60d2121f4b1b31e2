"""A classic axisymmetric metal-impact benchmark: the copper Taylor bar of Kamoulakos (1990).

Published inputs: copper bar, radius 3.2 mm, length 32.4 mm, 227 m/s onto a rigid
frictionless wall, E = 117 GPa, nu = 0.35, rho = 8930 kg/m3, yield 400 MPa, linear
hardening 100 MPa, results at 80 us. Reference (DYNA3D, Hallquist & Benson 1987, as
quoted by the Ansys Technology Showcase, ch. 17): final length 21.66 mm, mushroom radius
7.02 mm, largest equivalent plastic strain 3.24; the published solutions scatter by up
to ~5 % in the radius and a few per cent in the length (docs/model/plane.md gives the
sources and the band). Mesh 5 x 50 (the coarse mesh of most comparisons).
"""

import numpy as np
import pytest

from macro.material.build import material_point
from macro.material.library import get_material
from macro.plane.bodies import Body
from macro.plane.boundary import Wall
from macro.plane.mesh import rectangle_mesh
from macro.plane.solver import PlaneSimulation

L_REF, R_REF, EP_REF = 21.66e-3, 7.02e-3, 3.24


def taylor_bar(nr=5, nz=50, t_end=80e-6):
    """(final length [m], mushroom radius [m], max plastic strain, simulation)."""
    cu = get_material("copper_kamoulakos")
    bar = Body("bar", rectangle_mesh((0.0, 1e-7), (3.2e-3, 32.4e-3), (nr, nz)),
               material_point(cu), velocity=(0.0, -227.0), viscosity=0.0)
    sim = PlaneSimulation([bar], geometry="axisymmetric",
                          walls=[Wall("anvil", ("bar.bottom", "bar.right"), (0.0, 0.0),
                                      (0.0, 1.0))])
    e0 = sim.energies()["total"]
    sim.run(t_end, t_end / 8)
    x = sim.nodes.x
    assert abs(sim.energies()["total"] / e0 - 1.0) < 0.01
    return x[:, 1].max(), x[:, 0].max(), sim.field(0, "plastic_strain").max(), sim


def test_copper_taylor_bar_reproduces_the_published_benchmark():
    L, R, ep, sim = taylor_bar()
    assert L == pytest.approx(L_REF, rel=0.025)
    assert R == pytest.approx(R_REF, rel=0.05)
    assert 2.4 < ep < 3.6
    assert sim.energies()["kinetic"] < 0.01 * 0.5 * 8930 * np.pi * 3.2e-3 ** 2 * 32.4e-3 * 227 ** 2
