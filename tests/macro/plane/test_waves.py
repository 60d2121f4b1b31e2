"""Closed forms of linear elastodynamics and elastostatics in the 2D solver.

Claims: a plane P wave (uniaxial strain, rollers) travels at sqrt((lam + 2 mu)/rho) and
a plane S wave at sqrt(mu/rho) (plane strain, within 0.3 %); the axisymmetric thick
cylinder (Lame) loaded slowly by an inner radial displacement reaches the closed-form
stresses, and the element-centre hoop stress converges at second order under mesh
refinement.
"""

import math

import numpy as np
import pytest

from macro.material.build import material_point
from macro.material.library import ElasticMaterial
from macro.plane.bodies import Body
from macro.plane.boundary import Drive, Fix, polynomial_displacement, velocity_table
from macro.plane.mesh import rectangle_mesh
from macro.plane.solver import PlaneSimulation

AL = ElasticMaterial(name="al", rho=2700.0, E=70e9, nu=0.3)
STEEL = ElasticMaterial(name="steel", rho=7800.0, E=200e9, nu=0.3)


def _arrival_speed(mode):
    L, ny = 0.05, 100
    h = L / ny
    c = math.sqrt((AL.lam + 2 * AL.mu) / AL.rho) if mode == "P" else math.sqrt(AL.mu / AL.rho)
    mesh = rectangle_mesh((0.0, 0.0), (4 * h, L), (4, ny))
    ramp = velocity_table([0.0, 4 * h / c, 1.0], [0.0, 1.0, 1.0])  # 1 m/s after 4 h/c
    if mode == "P":
        fixes = [Fix("b.left", "x"), Fix("b.right", "x")]
        drives = [Drive("b.bottom", "y", ramp)]
    else:  # u_x(y, t) only: y held everywhere, the bottom sheared
        fixes = [Fix("b.all", "y")]
        drives = [Drive("b.bottom", "x", ramp)]
    sim = PlaneSimulation([Body("b", mesh, material_point(AL))], fixes=fixes, drives=drives)
    column = 2 + 5 * np.arange(ny + 1)  # the nodes at x = 2 h
    comp = 1 if mode == "P" else 0
    times = np.linspace(0.0, 0.8 * L / c, 400)[1:]
    v = []
    for t in times:
        sim.advance_to(t)
        v.append(sim.nodes.v[column, comp].copy())
    v = np.array(v)
    arrivals = []
    for j in (20, 60):  # half-amplitude arrival at y = 20 h and 60 h
        k = int(np.flatnonzero(v[:, j] >= 0.5)[0])
        arrivals.append(np.interp(0.5, v[k - 1:k + 1, j], times[k - 1:k + 1]))
    return 40 * h / (arrivals[1] - arrivals[0]), c


@pytest.mark.parametrize("mode", ["P", "S"])
def test_plane_wave_speed_equals_the_closed_form(mode):
    speed, c = _arrival_speed(mode)
    assert speed == pytest.approx(c, rel=3e-3)


def _lame(nr):
    """Thick cylinder a = 10 mm, b = 30 mm, plane strain along z (top and bottom on
    rollers), inner radius pushed out by u_a = 1 um along a quintic ramp over 60 radial
    transits, held for 30 more: (hoop stress error, radial stress error) relative to the
    closed form at the element centres."""
    a, b, ua = 0.01, 0.03, 1e-6
    lam, mu = STEEL.lam, STEEL.mu
    T = 60 * (b - a) / STEEL.c_longitudinal
    h = (b - a) / nr
    mesh = rectangle_mesh((a, 0.0), (b - a, h), (nr, 1))
    ramp = polynomial_displacement([0, 0, 0, 10 * ua / T ** 3, -15 * ua / T ** 4,
                                    6 * ua / T ** 5], T)
    sim = PlaneSimulation([Body("c", mesh, material_point(STEEL))], geometry="axisymmetric",
                          fixes=[Fix("c.bottom", "y"), Fix("c.top", "y")],
                          drives=[Drive("c.left", "x", ramp)])
    sim.run(1.5 * T, 0.5 * T)
    r = mesh.X[mesh.conn].mean(axis=1)[:, 0]
    B = ua / (mu * a / ((lam + mu) * b ** 2) + 1 / a)
    A = mu * B / ((lam + mu) * b ** 2)
    s_rr = 2 * (lam + mu) * A - 2 * mu * B / r ** 2
    s_tt = 2 * (lam + mu) * A + 2 * mu * B / r ** 2
    s = sim.elements.sig
    return (np.max(np.abs(s[:, 2] - s_tt)) / np.max(np.abs(s_tt)),
            np.max(np.abs(s[:, 0] - s_rr)) / np.max(np.abs(s_rr)))


def test_lame_thick_cylinder_matches_the_closed_form():
    e_tt, e_rr = _lame(16)
    assert e_tt < 5e-3 and e_rr < 6e-3


def test_lame_hoop_stress_converges_at_second_order():
    ns = np.array([4, 8, 16, 32])
    err = np.array([_lame(n)[0] for n in ns])
    order = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert np.all(np.diff(err) < 0.0)
    assert order > 1.7
