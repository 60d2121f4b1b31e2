"""The contact Hessian (micro/hessian.py): finite differences of forces, twins, sparse form."""

from __future__ import annotations

import numpy as np
import pytest

from micro import packing as pk
from micro.contact import HertzLaw, LinearLaw, SimilarityLaw
from micro.hessian import evaluate_contacts, hessian_matrix, hessian_vector
from micro.hessian_reference import (
    contact_list_reference,
    hessian_dense_reference,
    hessian_vector_reference,
)
from micro.kernels import INFO_CONTACTS, INFO_ENERGY, INFO_SIZE, contact_forces

D = 2.0e-5

LAWS = {
    "similarity": SimilarityLaw(kappa=530e6, m=3.0),
    "similarity_two_materials": SimilarityLaw(kappa=(530e6, 1.2e9), m=2.0),
    "hertz": HertzLaw(E=(200e9, 70e9), nu=(0.3, 0.33)),
    "linear": LinearLaw(k=(1e5, 3e5)),
}


def _mixed_packing(cells=2, seed=3):
    """Compressed BCC sites, radii +-5 %, two materials, jittered: contacts of all kinds."""
    base = pk.bcc(cells=cells, diameter=D).scaled_to_alpha(1.35)
    rng = np.random.default_rng(seed)
    radii = base.radii * rng.uniform(0.95, 1.05, base.n)
    mat = rng.integers(0, 2, base.n)
    p = base.replace(radii=radii, material=mat, material_names=("Ni", "Al"))
    return pk.jittered(p, 0.01 * D, seed=seed + 1)


def _forces(packing, law, positions):
    f = np.zeros((packing.n, 3))
    info = np.zeros(INFO_SIZE)
    contact_forces(np.ascontiguousarray(positions), packing.radii, packing.cell,
                   packing.material, int(law.kind), np.asarray(law.params), f, np.zeros(6),
                   info)
    return f, info


def _law(name, packing):
    law = LAWS[name]
    if law.n_materials == 1:
        return law, packing.replace(material=np.zeros(packing.n, np.int64),
                                    material_names=("solid",))
    return law, packing


@pytest.mark.parametrize("name", sorted(LAWS))
def test_hessian_equals_finite_differences_of_the_forces(name):
    law, p = _law(name, _mixed_packing())
    H = hessian_matrix(evaluate_contacts(p, law)[0], p.n).toarray()
    h = 1e-7 * D
    fd = np.zeros_like(H)
    x0 = np.array(p.positions)
    for col in range(3 * p.n):
        xp, xm = x0.copy(), x0.copy()
        xp.reshape(-1)[col] += h
        xm.reshape(-1)[col] -= h
        # H = d^2E/dx^2 = -df/dx (the kernels of micro/kernels.py, an independent code)
        fd[:, col] = -(_forces(p, law, xp)[0] - _forces(p, law, xm)[0]).reshape(-1) / (2 * h)
    scale = np.max(np.abs(H))
    assert np.max(np.abs(H - fd)) <= 1e-6 * scale
    assert np.max(np.abs(H - H.T)) <= 1e-14 * scale


@pytest.mark.parametrize("name", sorted(LAWS))
def test_forces_energy_and_contacts_equal_those_of_the_force_kernel(name):
    law, p = _law(name, _mixed_packing())
    contacts, forces, stress, info = evaluate_contacts(p, law)
    f_ref, info_ref = _forces(p, law, p.positions)
    np.testing.assert_allclose(forces, f_ref, rtol=0, atol=1e-12 * np.max(np.abs(f_ref)))
    assert info[INFO_ENERGY] == pytest.approx(info_ref[INFO_ENERGY], rel=1e-12)
    assert info[INFO_CONTACTS] == info_ref[INFO_CONTACTS] == contacts.count[0] > 0


@pytest.mark.parametrize("cells", [1, 2])
@pytest.mark.parametrize("name", sorted(LAWS))
def test_hessian_vector_kernel_equals_its_numpy_twin_and_the_sparse_and_dense_hessian(
        name, cells):
    # cells = 1: a cell smaller than a contact distance (pairs over several images,
    # self-image contacts); cells = 2: the linked-cell list
    law, p = _law(name, _mixed_packing(cells))
    v = np.random.default_rng(5).standard_normal((p.n, 3)) * D
    contacts = evaluate_contacts(p, law)[0]
    hv = np.zeros_like(v)
    hessian_vector(contacts, v, hv)
    args = (p.positions, p.radii, p.cell, p.material, int(law.kind), np.asarray(law.params))
    ref = hessian_vector_reference(*args, v)
    scale = np.max(np.abs(ref))
    np.testing.assert_allclose(hv, ref, rtol=0, atol=1e-12 * scale)
    dense = hessian_dense_reference(*args)
    np.testing.assert_allclose(dense @ v.reshape(-1), ref.reshape(-1), rtol=0,
                               atol=1e-12 * scale)
    H = hessian_matrix(contacts, p.n)
    np.testing.assert_allclose(H @ v.reshape(-1), ref.reshape(-1), rtol=0, atol=1e-12 * scale)
    assert len(contact_list_reference(*args)[0]) == contacts.count[0]


def test_uniform_translations_are_zero_modes_and_the_normal_part_is_positive_semidefinite():
    law, p = _law("similarity", _mixed_packing())
    contacts = evaluate_contacts(p, law)[0]
    H = hessian_matrix(contacts, p.n).toarray()
    Hn = hessian_matrix(contacts, p.n, tangential=0.0).toarray()
    scale = np.max(np.abs(H))
    for a in range(3):
        e = np.zeros((p.n, 3))
        e[:, a] = 1.0
        assert np.max(np.abs(H @ e.reshape(-1))) <= 1e-12 * scale
    lam = np.linalg.eigvalsh(Hn)
    assert lam[0] >= -1e-12 * scale
    # the tangential term -(F/r)(I - n n^T) is what can make H indefinite: H <= Hn
    assert np.linalg.eigvalsh(Hn - H)[0] >= -1e-12 * scale


def test_a_particle_on_one_contact_has_negative_transverse_curvature():
    # two spheres pressed together in a large cell: each may slide off sideways, with
    # curvature -F/r (Eq. N3), and the normal direction has k
    law = LAWS["similarity"]
    cell = np.full(3, 10 * D)
    x = np.array([[5 * D, 5 * D, 5 * D], [5 * D + 0.99 * D, 5 * D, 5 * D]])
    p = pk.Packing(x, np.full(2, 0.5 * D), cell)
    contacts, _, _, _ = evaluate_contacts(p, law)
    H = hessian_matrix(contacts, 2).toarray()
    delta = 0.01 * D
    F, k = float(law.force(delta, D / 2, D / 2)), float(law.stiffness(delta, D / 2, D / 2))
    lam = np.sort(np.linalg.eigvalsh(H))
    # relative motion: K doubled (both particles move); translations: 0
    np.testing.assert_allclose(lam, [-2 * F / (0.99 * D)] * 2 + [0.0] * 3 + [2 * k],
                               rtol=1e-12, atol=1e-9 * k)
