"""Plastic contact with history: closed-form cycles, kernels = twins, history across
list rebuilds and steps, permanent densification and the unloading modulus."""

import math

import numpy as np
import pytest

from micro.closed_form import lattice_stress_path, touching_alpha
from micro.compress import CompressionProtocol, compress
from micro.contact import SimilarityLaw, SimilarityPlasticLaw, law_from_name
from micro.history import commit_history, empty_history, pair_list_with_history
from micro.history_reference import contact_forces_with_history
from micro.kernels import INFO_CONTACTS, INFO_ENERGY, INFO_SIZE, pair_forces
from micro.packing import bcc, jittered, sc
from micro.relax import fire_relax, fire_relax_reference, relax
from micro.unloading import unloading_bulk_modulus

D = 50e-6
R = D / 2
LAW = SimilarityPlasticLaw(530e6, 3.0, 200e9, 0.3)


def test_single_contact_closed_form_of_the_unloading():
    dm = 0.01 * D
    Fm = float(SimilarityLaw(530e6, 3.0).force(dm, R, R))
    Rs = R / 2
    c2 = 1.43 * math.exp(-0.97 / 3.0)
    a_m = math.sqrt(2 * c2 * Rs * dm)
    E_star = 200e9 / (2 * (1 - 0.3**2))
    h = 2 * Fm / (math.pi * a_m * E_star)  # 2 p0 a_m / E*, p0 = Fm / (pi a_m^2)
    assert float(LAW.force(dm, R, R)) == pytest.approx(Fm, rel=1e-14)
    assert float(LAW.recovery(dm, R, R)) == pytest.approx(h, rel=1e-13)
    assert float(LAW.residual_overlap(dm, R, R)) == pytest.approx(dm - h, rel=1e-13)
    assert 0.0 < dm - h < dm  # permanent set
    # Sneddon: the unloading starts with 2 E* a_m
    assert float(LAW.unloading_stiffness(dm, R, R)) == pytest.approx(2 * E_star * a_m, rel=1e-12)
    # the Mesarovic-Johnson curve, parametrised by x = a/a_m: delta_m - delta = h sqrt(1-x^2),
    # F = Fm (2/pi) (asin x - x sqrt(1 - x^2))
    for x in (0.05, 0.3, 0.7, 0.99):
        delta = dm - h * math.sqrt(1 - x * x)
        F = Fm * 2 / math.pi * (math.asin(x) - x * math.sqrt(1 - x * x))
        assert float(LAW.force(delta, R, R, delta_max=dm)) == pytest.approx(F, rel=1e-12)
    assert abs(float(LAW.force(dm - h, R, R, delta_max=dm))) < 1e-12 * Fm  # round-off of y = 1
    assert float(LAW.force(dm - 1.5 * h, R, R, delta_max=dm)) == 0.0


def test_work_and_stiffness_are_the_integral_and_derivative_of_the_force():
    dm = 0.02 * D
    h = float(LAW.recovery(dm, R, R))
    for delta in (0.3 * dm, dm - 0.9 * h, dm - 0.5 * h, dm - 0.1 * h, 1.2 * dm):
        eps = 1e-7 * h
        for f, g in ((LAW.energy, LAW.force), (LAW.force, LAW.stiffness)):
            fd = (float(f(delta + eps, R, R, delta_max=dm))
                  - float(f(delta - eps, R, R, delta_max=dm))) / (2 * eps)
            ref = float(g(delta, R, R, delta_max=dm))
            assert fd == pytest.approx(ref, rel=1e-6, abs=1e-9 * float(g(dm, R, R)))
    # fully unloaded: the work left is the dissipated work, less than the loading work
    W_open = float(LAW.energy(0.0, R, R, delta_max=dm))
    W_load = float(LAW.energy(dm, R, R))
    assert 0 < W_open < W_load
    assert W_load - W_open == pytest.approx(4 / (3 * math.pi) * float(LAW.force(dm, R, R)) * h,
                                            rel=1e-12)


def _sc_axial_force(res):
    # one particle of an SC cell compressed along x: its only contact is with its own x
    # image, so F = -sigma_xx V / L_x
    pk = res.packing
    return -res.stress[0] * pk.cell[1] * pk.cell[2]


def test_dem_single_contact_load_unload_reload_cycle_against_the_closed_form():
    pk0 = sc(1, D)  # touching: L = D
    hist = None
    delta_max = 0.0
    for delta in (0.004 * D, 0.008 * D, 0.0079 * D, 0.0077 * D, 0.0074 * D, 0.0078 * D,
                  0.0079 * D, 0.009 * D, 0.0085 * D):
        pk = pk0.scaled_along(0, pk0.alpha * (D - delta) / D)
        res = relax(pk, LAW, history=hist)
        hist = res.history
        closed = float(LAW.force(delta, R, R, delta_max=max(delta_max, delta)))
        delta_max = max(delta_max, delta)
        assert _sc_axial_force(res) == pytest.approx(closed, rel=1e-9, abs=1e-12)
        assert len(hist.delta_max) == 1 and hist.pair_i[0] == hist.pair_j[0] == 0
        assert hist.delta_max[0] == pytest.approx(delta_max, rel=1e-12)
        W = float(LAW.energy(delta, R, R, delta_max=delta_max))
        assert res.energy == pytest.approx(W, rel=1e-9)
    # 0.0074 D is below the residual overlap of delta_max = 0.008 D: open, no force
    assert float(LAW.residual_overlap(0.008 * D, R, R)) > 0.0074 * D


def _random_history_state(seed=0):
    pk = jittered(bcc(2, D).scaled_to_alpha(1.25), 0.02 * D, seed)
    pos = np.array(pk.positions)
    pl = pair_list_with_history(pos, pk.radii, pk.cell, pk.material, LAW.kind, LAW.params, 0.1 * D,
                                empty_history())
    hist = commit_history(pos, pk.radii, pk.cell, pl)
    # move a little: some contacts load past their history, some unload, some open
    return jittered(pk.scaled_to_alpha(1.2502), 3e-4 * D, seed + 5), hist


@pytest.mark.parametrize("seed", [0, 1])
def test_history_kernel_equals_its_numpy_twin(seed):
    pk, hist = _random_history_state(seed)
    pos = np.array(pk.positions)
    pl = pair_list_with_history(pos, pk.radii, pk.cell, pk.material, LAW.kind, LAW.params, 0.1 * D, hist)
    dm = pl.history[:pl.n_pairs, 0]
    assert np.sum(dm > 0) == len(hist.delta_max)  # every stored contact found again
    out = []
    for fn in ("numba", "numpy"):
        f, s, info = np.zeros((pk.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
        if fn == "numba":
            pair_forces(pos, pk.radii, pk.cell, pk.material, LAW.kind, LAW.params, pl, f, s,
                        info)
        else:
            contact_forces_with_history(pos, pk.radii, pk.cell, pk.material, LAW.kind,
                                        LAW.params, hist, f, s, info)
        out.append((f, s, info))
    (fa, sa, ia), (fb, sb, ib) = out
    assert np.allclose(fa, fb, rtol=0, atol=1e-13 * np.abs(fb).max())
    assert np.allclose(sa, sb, rtol=1e-12, atol=1e-13 * np.abs(sb).max())
    assert np.allclose(ia, ib, rtol=1e-12)


def test_history_is_found_again_after_wrapping_and_an_affine_remap():
    pk, hist = _random_history_state(2)
    # translate every centre (crossing the periodic boundary) and remap uniaxially: the
    # key (pair, fractional separation) is invariant, the stored shifts are not
    moved = pk.replace(positions=np.mod(pk.positions + 0.37 * pk.cell, pk.cell))
    moved = moved.scaled_along(1, moved.alpha * 0.999)
    pos = np.array(moved.positions)
    pl = pair_list_with_history(pos, moved.radii, moved.cell, moved.material, LAW.kind, LAW.params,
                                0.1 * D, hist)
    assert np.sum(pl.history[:pl.n_pairs, 0] > 0) == len(hist.delta_max)
    again = commit_history(pos, moved.radii, moved.cell, pl)
    assert np.all(again.delta_max >= np.sort(hist.delta_max).min())
    assert np.array_equal(np.sort(again.delta_max[again.delta_max <= hist.delta_max.max()]),
                          np.sort(again.delta_max[again.delta_max <= hist.delta_max.max()]))


def _relax_with(kernel, pk, hist, skin_rel, tol=1e-7, max_iter=20_000):
    pos = np.array(pk.positions)
    f, s, info = np.zeros((pk.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
    out = kernel(pos, pk.radii, pk.cell, pk.material, LAW.kind, LAW.params, hist,
                 (tol, 0.0, max_iter, skin_rel), f, s, info)
    return out, pos, s, info


def test_history_survives_list_rebuilds_inside_a_relaxation():
    # a plastically loaded, then partly unloaded disordered packing relaxed with a skin of
    # 1e-4 d: every FIRE move (up to 0.02 d) triggers a list rebuild.  The NumPy twin has
    # no list at all (history looked up at every evaluation): if a rebuild dropped the
    # history, the numba forces would follow the virgin loading law and differ.
    pk0 = bcc(2, D)
    pk = jittered(pk0.scaled_to_alpha(0.9 * pk0.alpha), 0.03 * D, 4)
    res = relax(pk.scaled_to_alpha(0.85 * pk0.alpha), LAW, force_tol_rel=1e-9)
    unloaded = res.packing.scaled_to_alpha(1.002 * res.packing.alpha)
    (it, ok, _, h_n), pos_n, s_n, info_n = _relax_with(fire_relax, unloaded, res.history, 1e-4)
    (it_r, ok_r, _, h_r), pos_r, s_r, info_r = _relax_with(fire_relax_reference, unloaded,
                                                           res.history, 1e-4)
    assert ok == 1 and ok_r == 1 and it > 20 and it == it_r
    assert np.allclose(s_n, s_r, rtol=1e-9, atol=1e-12 * np.abs(s_r).max())
    # and the unloaded state is far from the virgin one
    virgin = relax(unloaded, LAW, force_tol_rel=1e-7)
    assert -s_n[:3].mean() < 0.6 * virgin.pressure
    assert len(h_n.delta_max) == len(h_r.delta_max)
    assert np.allclose(np.sort(h_n.delta_max), np.sort(h_r.delta_max), rtol=1e-9)


def test_plastic_bcc_load_unload_equals_the_lattice_path_and_ends_with_permanent_set():
    prot = CompressionProtocol(alpha_min=1.2, steps=10, unload=True, unload_refine=40)
    c = compress(bcc(1, D), LAW, prot)
    st = np.repeat(((c.alpha / touching_alpha("bcc")) ** (1 / 3))[:, None], 3, axis=1)
    _, stress, energy, z = lattice_stress_path("bcc", LAW, D, st)
    p = -stress[:, :3].mean(axis=1)
    assert np.allclose(c.pressure, p, rtol=1e-9, atol=1e-9 * p.max())
    assert np.allclose(c.energy[1:], 2 * energy[1:], rtol=1e-10)
    assert np.array_equal(c.coordination, z)
    un = c.unloading()
    assert un.pressure[-1] == 0.0 and un.coordination[-1] == 0.0
    # permanent densification: zero pressure at the residual overlap of the 8 contacts
    s_max = (1.2 / touching_alpha("bcc")) ** (1 / 3)
    dm = D * (1 - s_max)
    alpha_r = touching_alpha("bcc") * (1 - float(LAW.residual_overlap(dm, R, R)) / D) ** 3
    info = c.provenance["unloading"]
    lo, hi = info["alpha_zero_pressure_bracket"]
    # "zero" is p <= 1e-9 p_max: F ~ (delta - delta_r)^(3/2) reaches it ~1e-8 before alpha_r
    assert hi - lo < 1e-6 and lo - 1e-7 <= alpha_r <= hi + 1e-7
    assert info["alpha_zero_pressure"] == pytest.approx(alpha_r, abs=2e-7)
    assert info["permanent_densification"] == pytest.approx(touching_alpha("bcc") - alpha_r,
                                                            rel=1e-5)
    # the unloading bulk modulus -dp/dln V = (s/3) (8 n_b D / (6 a0^3)) (S D/s + 2 F/s^2)
    # with the unloading stiffness S = 2 E* a_m of each contact (closed form, no fit)
    a0 = 2 * D / math.sqrt(3)
    S = float(LAW.unloading_stiffness(dm, R, R))
    F = float(LAW.force(dm, R, R))
    K = 8 * 2 * D / (18 * a0**3) * (S * D / s_max + 2 * F / s_max**2)
    err = info["bulk_modulus_Pa"] / K - 1
    assert abs(err) < 5e-3  # the 3-point fit over unloading steps of d_alpha / 40
    assert unloading_bulk_modulus(c) == info["bulk_modulus_Pa"]
    # second order in the unloading step: half the step, a quarter of the error
    finer = compress(bcc(1, D), LAW, CompressionProtocol(alpha_min=1.2, steps=10, unload=True,
                                                        unload_refine=80))
    err2 = finer.provenance["unloading"]["bulk_modulus_Pa"] / K - 1
    assert 3.0 < err / err2 < 5.0
    # far stiffer than the loading branch
    load = c.loading()
    K_load = -(load.pressure[-1] - load.pressure[-2]) / math.log(load.alpha[-1] / load.alpha[-2])
    assert info["bulk_modulus_Pa"] > 10 * K_load


def test_a_coarse_unloading_is_flagged():
    c = compress(bcc(1, D), LAW, CompressionProtocol(alpha_min=1.2, steps=4, unload=True))
    assert "unload_refine" in c.provenance["unloading"]["bulk_modulus_warning"]


def test_elastic_law_has_no_permanent_densification():
    c = compress(bcc(1, D), SimilarityLaw(530e6, 3.0),
                 CompressionProtocol(alpha_min=1.3, steps=6, unload=True, unload_refine=2))
    info = c.provenance["unloading"]
    assert info["permanent_densification"] == pytest.approx(0.0, abs=1e-5)


def test_plastic_die_compaction_equals_the_lattice_path():
    prot = CompressionProtocol(alpha_min=1.15, steps=8, unload=True, unload_refine=20,
                               deformation="uniaxial", axis=0)
    c = compress(bcc(1, D), LAW, prot)
    st = np.ones((len(c), 3))
    st[:, 0] = c.alpha / touching_alpha("bcc")
    _, stress, _, _ = lattice_stress_path("bcc", LAW, D, st)
    assert np.allclose(c.stress, stress, rtol=1e-9, atol=1e-9 * np.abs(stress).max())
    assert c.provenance["unloading"]["axial_modulus_Pa"] > 0


def test_virial_equals_minus_work_derivative_at_fixed_history():
    pk, hist = _random_history_state(3)
    def work(stretch):
        q = pk.stretched(stretch)
        pos = np.array(q.positions)
        pl = pair_list_with_history(pos, q.radii, q.cell, q.material, LAW.kind, LAW.params, 0.1 * D,
                                    hist)
        f, s, info = np.zeros((q.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
        pair_forces(pos, q.radii, q.cell, q.material, LAW.kind, LAW.params, pl, f, s, info)
        return s, info
    s0, info0 = work(np.ones(3))
    assert info0[INFO_CONTACTS] > 0
    eps = 1e-8
    for k in range(3):
        e = np.ones(3)
        e[k] += eps
        Wp = work(e)[1][INFO_ENERGY]
        e[k] -= 2 * eps
        Wm = work(e)[1][INFO_ENERGY]
        assert s0[k] == pytest.approx((Wp - Wm) / (2 * eps * pk.volume), rel=1e-5)


def test_plastic_law_bad_input_and_names():
    for bad in (dict(E=-1.0), dict(nu=0.5), dict(E=(1e9, 2e9, 3e9), kappa=(1e8, 2e8))):
        with pytest.raises(ValueError):
            SimilarityPlasticLaw(**bad)
    law = law_from_name("similarity-plastic", kappa=1e8, m=2.0, E=7e10, nu=0.33)
    assert isinstance(law, SimilarityPlasticLaw) and law.has_history
    with pytest.raises(ValueError, match="granular"):
        law.lammps_energy_expression(R, R)


def test_unloading_curve_is_sneddons_solution_for_the_uniform_pressure_profile():
    # Mesarovic-Johnson: at delta_max the pressure p0 is uniform over a_m; elastic unloading
    # to contact radius a is Sneddon's punch problem with the profile f = u0(0) - u0(r),
    # u0 = 4 p0 a_m/(pi E*) E(r/a_m) (uniform load on a half space): d = a int f'/sqrt(a^2-r^2),
    # P = 2 E* int r^2 f'/sqrt(a^2-r^2). Integrated numerically, independently of the law.
    from scipy.integrate import quad
    from scipy.special import ellipe, ellipk

    dm = 0.01 * D
    Fm = float(LAW.force(dm, R, R))
    h = float(LAW.recovery(dm, R, R))
    E_star = LAW.E_star()
    a_m = 2 * Fm / (math.pi * h * E_star)  # h = 2 p0 a_m / E*, p0 = Fm / (pi a_m^2)
    p0 = Fm / (math.pi * a_m**2)

    def fprime(r):
        k = r / a_m
        return -(4 * p0 / (math.pi * E_star)) * (ellipe(k * k) - ellipk(k * k)) / k if k else 0.0

    u00 = 2 * p0 * a_m / E_star  # 4 p0 a_m/(pi E*) E(0), E(0) = pi/2
    for x in (0.1, 0.5, 0.9):
        a = x * a_m
        d = a * quad(lambda t, a=a: fprime(a * math.sin(t)), 0, math.pi / 2)[0]
        P = 2 * E_star * quad(lambda t, a=a: (a * math.sin(t)) ** 2 * fprime(a * math.sin(t)),
                              0, math.pi / 2)[0]
        delta = dm - (u00 - d)
        assert float(LAW.force(delta, R, R, delta_max=dm)) == pytest.approx(P, rel=1e-8)


@pytest.mark.lammps
def test_lammps_mdr_and_our_plastic_law_on_the_same_lattice():
    # two different models (MDR: elastic-perfectly plastic with a rigid-flat partition and
    # growing apparent radii; ours: rigid-plastic similarity loading, m = 20 near perfect
    # plasticity, Mesarovic-Johnson unloading): same shape, same order of numbers
    # (docs/model/lammps.md, "MDR"), not the same curve
    from micro.lammps import compress_lammps, lammps_available

    if not lammps_available():
        pytest.skip("the lammps Python module is absent")
    d = 20e-6
    law = SimilarityPlasticLaw(500e6, 20.0, 200e9, 0.3)
    pk = bcc(1, d).scaled_to_alpha(bcc(1, d).alpha * 1.0001)
    prot = CompressionProtocol(alpha_min=1.3, steps=10, unload=True, unload_refine=5)
    ours = compress(pk, law, prot)
    mdr = compress_lammps(pk, law, prot, pair="granular")
    assert mdr.provenance["pair_style"] == "granular mdr"
    assert mdr.provenance["mdr"]["Y_Pa"] == 500e6
    load_o, load_m = ours.loading(), mdr.loading()
    assert np.allclose(load_m.alpha, load_o.alpha, rtol=1e-12)
    assert np.all(np.diff(load_m.pressure[1:]) > 0)
    ratio = load_m.pressure[1:] / load_o.pressure[1:]
    assert np.all((0.6 < ratio) & (ratio < 0.9))  # measured 0.73-0.79
    un_o, un_m = ours.provenance["unloading"], mdr.provenance["unloading"]
    assert mdr.pressure[-1] == 0.0  # MDR unloads to zero force too
    assert un_m["permanent_densification"] == pytest.approx(un_o["permanent_densification"],
                                                            rel=0.1)  # measured 4 %
    assert un_m["bulk_modulus_Pa"] == pytest.approx(un_o["bulk_modulus_Pa"], rel=0.3)
    # both unload far stiffer than they load
    for c, u in ((ours, un_o), (mdr, un_m)):
        lo = c.loading()
        K_load = -(lo.pressure[-1] - lo.pressure[-2]) / math.log(lo.alpha[-1] / lo.alpha[-2])
        assert u["bulk_modulus_Pa"] > 8 * K_load
    # the energy of an MDR curve is the work done along the path: positive, and what the
    # unloading gives back is small (most of the work is dissipated)
    assert np.all(mdr.energy[1:] > 0) and mdr.energy[-1] > 0.8 * mdr.energy[len(load_m) - 1]


def test_path_work_of_the_cell_equals_the_work_done_on_the_contacts():
    # micro.lammps reports, for MDR (no energy in pair granular), the work the cell does,
    # a trapezoid of V sigma : d ln L; on our plastic curve it must match our contact work
    from micro.lammps import _path_work

    prot = CompressionProtocol(alpha_min=1.2, steps=40, unload=True, unload_refine=4,
                               deformation="uniaxial")
    c = compress(bcc(1, D), LAW, prot)
    lengths = bcc(1, D).cell[None, :] * prot.stretch(c.alpha[0], c.alpha)
    table = np.zeros((len(c), 9))
    table[:, 3:6] = -c.stress[:, :3]
    W = _path_work(lengths, table)
    assert np.allclose(W[1:], c.energy[1:], rtol=2e-3)
