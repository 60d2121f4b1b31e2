"""The J2 elastic-plastic metal (macro.material.j2_metal), kind MAT_J2_METAL.

Claims: uniaxial-strain compression with linear hardening follows the closed form in
logarithmic strain; the stress of a plastic rate-dependent power-law state sits on
g(eps_p) R(epsdot_p); a rigid rotation rotates the stress and keeps eps_p (objective);
the numba kernel equals its NumPy/SciPy twin; the material runs in the 1D bar.
"""

import math

import numpy as np
import pytest

from macro.material.build import j2_metal_point, material_point
from macro.material.j2_metal import JS_EPS_P, JS_RATE, j2_metal_params
from macro.material.kinds import MAT_J2_METAL
from macro.material.library import J2Material, get_material
from macro.material.point import material_update, material_update_reference

COPPER = get_material("copper_kamoulakos")
RATE_POWER = J2Material(name="rp", rho=7800.0, E=200e9, nu=0.3, sigma_y=300e6, hardening=1e9,
                        power_coefficient=400e6, power_exponent=0.3, rate_D=40.4, rate_q=5.0)


def _run(point, Fs, rotate=0.0, kernel=material_update, dt=1e-7):
    st = point.state0.copy()
    out = []
    for k, F in enumerate(Fs):
        th = rotate * (k + 1) / len(Fs)
        Q = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        G = Q @ F
        out.append(kernel(point.kind, point.params, st, G[0, 0], G[0, 1], G[1, 0], G[1, 1],
                          1.0, dt))
    return np.array(out), st


def _compression(n=200, strain=0.3, shear=0.0):
    return [np.array([[math.exp(-strain * k / n), shear * k / n], [0.0, 1.0]])
            for k in range(1, n + 1)]


def test_uniaxial_strain_compression_follows_the_log_strain_closed_form():
    """eps = log F11 < 0: eps_p = (2 mu |eps| - sigma_y)/(3 mu + H) once yielded and
    tau11 = (K + 4 mu/3) eps + 2 mu eps_p (backward Euler is exact on this radial path)."""
    pt = j2_metal_point(COPPER)
    res, st = _run(pt, _compression())
    K, mu, H, sy = COPPER.K, COPPER.mu, COPPER.hardening, COPPER.sigma_y
    eps = -0.3
    eps_p = (2 * mu * abs(eps) - sy) / (3 * mu + H)
    assert st[JS_EPS_P] == pytest.approx(eps_p, rel=1e-10)
    J = math.exp(eps)
    tau11 = (K + 4.0 / 3.0 * mu) * eps + 2.0 * mu * eps_p
    assert res[-1, 0] * J == pytest.approx(tau11, rel=1e-10)


def test_plastic_state_sits_on_the_rate_dependent_power_law_flow_stress():
    pt = j2_metal_point(RATE_POWER)
    res, st = _run(pt, _compression(shear=0.2), dt=1e-6)
    s11, s22, s33, s12 = res[-1, :4]
    J = math.exp(-0.3)
    tau = J * np.array([[s11, s12, 0], [s12, s22, 0], [0, 0, s33]])
    dev = tau - np.trace(tau) / 3 * np.eye(3)
    sig = math.sqrt(1.5 * np.sum(dev * dev))
    ep, rate = st[JS_EPS_P], st[JS_RATE]
    m = RATE_POWER
    flow = (m.sigma_y + m.hardening * ep + m.power_coefficient * ep ** m.power_exponent) * (
        1.0 + (rate / m.rate_D) ** (1.0 / m.rate_q))
    assert ep > 0.1 and rate > 0.0
    assert sig == pytest.approx(flow, rel=1e-10)


@pytest.mark.parametrize("material", [COPPER, RATE_POWER], ids=["linear", "rate_power"])
def test_rigid_rotation_rotates_the_stress_and_keeps_the_plastic_strain(material):
    pt = j2_metal_point(material)
    Fs = _compression(strain=0.2, shear=0.15)
    ref, s_ref = _run(pt, Fs)
    rot, s_rot = _run(pt, Fs, rotate=0.9)
    th = 0.9
    Q = np.eye(3)
    Q[:2, :2] = [[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]]
    a = ref[-1]
    b = rot[-1]
    A = np.array([[a[0], a[3], 0], [a[3], a[1], 0], [0, 0, a[2]]])
    B = np.array([[b[0], b[3], 0], [b[3], b[1], 0], [0, 0, b[2]]])
    assert np.max(np.abs(Q @ A @ Q.T - B)) <= 1e-9 * np.max(np.abs(A))
    assert s_rot[JS_EPS_P] == pytest.approx(s_ref[JS_EPS_P], rel=1e-11)
    assert b[4] == pytest.approx(a[4], rel=1e-11)


@pytest.mark.parametrize("material", [COPPER, RATE_POWER], ids=["linear", "rate_power"])
def test_numba_equals_the_numpy_twin(material):
    pt = j2_metal_point(material)
    Fs = _compression(strain=0.25, shear=0.2)
    a, sa = _run(pt, Fs, rotate=0.4)
    b, sb = _run(pt, Fs, rotate=0.4, kernel=material_update_reference)
    scale = np.max(np.abs(a[:, :4]))
    assert np.max(np.abs(a[:, :4] - b[:, :4])) <= 1e-9 * scale
    assert np.allclose(a[:, 4], b[:, 4], rtol=1e-10)
    assert np.allclose(sa, sb, rtol=1e-9, atol=1e-12)


def test_inverted_F_gives_nan_and_keeps_the_state():
    pt = material_point(COPPER)
    st = pt.state0.copy()
    out = material_update(MAT_J2_METAL, pt.params, st, -1.0, 0.0, 0.0, 1.0, 1.0, 1e-8)
    assert all(math.isnan(v) for v in out)
    assert np.array_equal(st, pt.state0)


def test_bad_parameters_are_refused_naming_the_field():
    with pytest.raises(ValueError, match="power_exponent"):
        j2_metal_params(1e11, 4e10, 8000.0, 3e8, B=1e8, n=1.5)
    with pytest.raises(ValueError, match="sigma_y"):
        COPPER.with_overrides(sigma_y=-1.0)


def test_j2_metal_runs_in_the_1d_bar_as_a_plastic_uniaxial_strain_wave():
    """A copper bar at 100 m/s onto a fixed copper bar: the elastic precursor carries the
    Hugoniot elastic limit sigma_HEL = sigma_y (K + 4 mu/3)/(2 mu) of uniaxial strain."""
    from macro.scene import build_simulation, parse_scene

    text = """
[run]
t_end = 4e-6
output_interval = 4e-6
[[body]]
name = "a"
length = 0.02
elements = 200
velocity = 100.0
material = "copper_kamoulakos"
record = ["stress_xx", "plastic_strain"]
[[body]]
name = "b"
length = 0.04
elements = 400
material = "copper_kamoulakos"
fixed_end = "back"
record = ["stress_xx", "plastic_strain"]
"""
    sim, _ = build_simulation(parse_scene(text))
    sim.run(4e-6, 4e-6)
    sxx = sim.field(1, "stress_xx")
    ep = sim.field(1, "plastic_strain")
    hel = COPPER.sigma_y * (COPPER.K + 4 / 3 * COPPER.mu) / (2 * COPPER.mu)
    # ahead of the plastic wave, behind the elastic front: the elastic HEL plateau
    plateau = (ep == 0.0) & (np.abs(sxx) > 0.95 * hel)
    assert plateau.sum() >= 3
    assert np.median(-sxx[plateau]) == pytest.approx(hel, rel=0.01)
    assert ep.max() > 1e-3 and -sxx.min() > 2.0 * hel
