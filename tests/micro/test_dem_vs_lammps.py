"""Independent code (DESIGN.md verification ladder, rung 5): our numba DEM against LAMMPS
on the same disordered packings, same contact law, same protocol and tolerance.

Both relax to max_i |f_i| <= 1e-9 x mean contact force, so the two p(alpha) curves are
the same to ~1e-9 where both land in the same energy minimum.  The strain ranges are
chosen before the first contact-network rearrangement of each packing: across such an
instability the minimum reached depends on the relaxation path (FIRE in both codes, but
different masses / time steps / line searches), and the curves legitimately part
(docs/model/lammps.md, "Where the two codes part").
"""

from __future__ import annotations

import numpy as np
import pytest

from micro import packing as pk
from micro.compress import CompressionProtocol, compress
from micro.contact import SimilarityLaw
from micro.lammps import compress_lammps, lammps_available

pytestmark = [
    pytest.mark.lammps,
    pytest.mark.skipif(not lammps_available(), reason="the lammps Python module is absent"),
]

D = 2.0e-5
LAW = SimilarityLaw(kappa=530e6, m=3.0)

def _polydisperse_bcc():
    base = pk.bcc(cells=3, diameter=D).scaled_to_alpha(1.40)
    rng = np.random.default_rng(7)
    radii = base.radii * rng.uniform(0.95, 1.05, base.n)
    return pk.jittered(base.replace(radii=radii), 0.01 * D, seed=8)


CASES = {
    # a compressed (jammed) jittered BCC: the near-jamming start relaxes slowly in both
    "jittered_bcc": (lambda: pk.jittered(pk.bcc(cells=3, diameter=D).scaled_to_alpha(1.42),
                                         0.01 * D, seed=1), 0.97, 3),
    "random": (lambda: pk.random_packing(64, 0.66, diameter=D, seed=2), 0.965, 3),
    # polydisperse (lepton/sphere with radi, radj): compressed BCC sites, radii +-5 %
    "polydisperse": (lambda: _polydisperse_bcc(), 0.97, 3),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_dem_and_lammps_give_the_same_curve(name):
    build, ratio, steps = CASES[name]
    packing = build()
    prot = CompressionProtocol(alpha_min=ratio * packing.alpha, steps=steps,
                               force_tol_rel=1e-9)
    ours = compress(packing, LAW, prot)
    theirs = compress_lammps(packing, LAW, prot)
    assert ours.provenance["not_converged"] == [] and theirs.provenance["not_converged"] == []
    np.testing.assert_allclose(theirs.alpha, ours.alpha, rtol=1e-14)
    scale = np.max(np.abs(ours.pressure))
    # the brief asks for 1e-3; both reach the same minimum to ~1e-9, so test 1e-6
    np.testing.assert_allclose(theirs.pressure, ours.pressure, rtol=1e-6, atol=1e-9 * scale)
    np.testing.assert_allclose(theirs.stress, ours.stress, rtol=1e-6, atol=1e-6 * scale)
    np.testing.assert_allclose(theirs.energy, ours.energy, rtol=1e-6,
                               atol=1e-9 * np.max(ours.energy))
    # a contact at vanishing overlap (no force) may fall on either side of r = R_i + R_j
    np.testing.assert_allclose(theirs.coordination, ours.coordination, rtol=0,
                               atol=2.0 / packing.n + 1e-12)
