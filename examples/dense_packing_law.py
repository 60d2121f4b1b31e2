"""An RVE law from a disordered Ni/Al packing at the specimen's 70 % solid fraction.

Measured (300 particles, FIRE, load ~3): packing 2.9 CPU s, whole run 30.5 CPU s;
p(1.2) = 58.2 MPa, affine bound 150.2 MPa, BCC closed form 132.3 MPa.  The Newton
solver (``--solver newton``) stalls in the floppy states of this packing (Z ~ 2.7 at
alpha 1.40) and is not the default here (docs/model/newton.md "Dense packings").

The specimen (paper Section 4) is 70 % dense, above random close packing of equal
spheres, so its RVE is a binary mixture: Ni/Al 30/70 by mass (11.5 % Ni by volume),
Ni the small species (size ratio 4, lognormal spreads 0.05 / 0.3), quenched to an
overlap-free packing at 0.70 (micro.growth.binary_mixture: no pre-stress, p = 0 at
alpha0 = 1/0.70).  Each material has its own kappa in the similarity law (kappa_ij by
the series rule of micro.contact.SimilarityLaw); the default gives both the paper's
530 MPa (m = 3), the only value the paper states.  The packing is compressed from
alpha0 to 1.15 in ``steps`` affine steps, each relaxed by the trust-region Newton
solver (micro.relax.relax(..., solver="newton"), FIRE as its fallback), and
coupling.fit.fit_law turns p(alpha) into a tabulated law written as JSON.

Physical check (asserted): at alpha = 1.2 the relaxed pressure is positive and at most
the affine (Voigt) pressure of the same packing, i.e. the one of its initial centres
remapped affinely to alpha = 1.2 without relaxation: relaxation lowers the energy of
every step, and in these runs the pressure with it.  The BCC closed form at the same
alpha is printed beside it (its alpha0 is 1.470, not 1.429).

    python examples/dense_packing_law.py [--n 500] [--steps 10] [--out dense_law.json]
"""

from __future__ import annotations

import argparse
import time

#: relaxation tolerance (max |f_i| / mean contact force): the jammed binary packing
#: rearranges at every step, and 1e-4 keeps the example short (p converged to ~1e-4)
TOL = 1e-4


def main(n: int = 300, steps: int = 5, out: str | None = None, kappa_ni: float = 530e6,
         kappa_al: float = 530e6, seed: int = 0, solver: str = "fire") -> float:
    """p [Pa] of the relaxed packing at alpha = 1.2; writes the law to ``out``."""
    import numpy as np

    from coupling.fit import fit_law
    from micro.closed_form import lattice_pressure_closed_form
    from micro.contact import SimilarityLaw
    from micro.growth import binary_mixture
    from micro.relax import evaluate, force_floor, relax

    t0 = time.process_time()
    packing, rep = binary_mixture(n, 0.70, size_ratio=4.0, seed=seed)
    t_pack = time.process_time() - t0
    law = SimilarityLaw(kappa=(kappa_ni, kappa_al), m=3.0)
    alpha0 = packing.alpha
    # alpha0 (no contact, p = 0), then from 1.35 on, where the packing is jammed: just
    # below alpha0 it is floppy (Z ~ 2.7 at 1.40) with vanishing forces, which every
    # minimizer relaxes slowly (hundreds of thousands of FIRE iterations)
    alphas = np.concatenate([[alpha0], np.linspace(1.35, 1.15, steps)])
    alphas = np.unique(np.append(alphas, 1.2))[::-1]  # 1.2 is one of the points
    floor = force_floor(law, packing.radii, TOL)
    current, p, z = packing, [], []
    for k, a in enumerate(alphas):
        step = current if k == 0 else current.scaled_to_alpha(float(a))
        res = relax(step, law, force_tol_rel=TOL, max_iter=2_000_000, force_tol_abs=floor,
                    solver=solver)
        current = res.packing
        p.append(res.pressure)
        z.append(res.coordination)
    p = np.asarray(p)
    t_all = time.process_time() - t0
    fitted, report = fit_law(alphas, p, kind="table", m=3.0, alpha0=float(alpha0),
                             provenance={"packing": "micro.growth.binary_mixture",
                                         "n": n, "size_ratio": 4.0, "seed": seed,
                                         "kappa_Pa": [kappa_ni, kappa_al], "m": 3.0})
    if out is not None:
        fitted.save(out)
    i12 = int(np.argmin(np.abs(alphas - 1.2)))
    p12 = float(p[i12])
    _, stress_affine, _ = evaluate(packing.scaled_to_alpha(1.2), law)
    p_affine = float(-np.sum(stress_affine[:3]) / 3.0)
    p_bcc = float(lattice_pressure_closed_form("bcc", SimilarityLaw(530e6, 3.0), 1.0, 1.2))
    print(f"packing: n = {packing.n}, phi = {packing.packing_fraction:.6f} (alpha0 = "
          f"{alpha0:.5f}), quench {rep.iterations} FIRE iterations, {t_pack:.1f} CPU s")
    print(f"curve: {len(alphas)} points to alpha = {alphas[-1]:.3f}, Z at alpha = 1.2: "
          f"{z[i12]:.2f}; {t_all:.1f} CPU s in all; fit: {report.summary()}")
    print(f"p(1.2) = {p12 / 1e6:.2f} MPa; affine (Voigt) bound {p_affine / 1e6:.2f} MPa; "
          f"BCC closed form {p_bcc / 1e6:.2f} MPa")
    assert abs(p[0]) <= 1e-9 * float(np.max(p)), "the 70 % packing must start unstressed"
    assert 0.0 < p12 <= p_affine, (p12, p_affine)
    return p12


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=300)
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--out", default="dense_law.json")
    ap.add_argument("--kappa-ni", type=float, default=530e6, dest="kappa_ni")
    ap.add_argument("--kappa-al", type=float, default=530e6, dest="kappa_al")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--solver", default="fire", choices=("newton", "fire"))
    a = ap.parse_args()
    main(a.n, a.steps, a.out, a.kappa_ni, a.kappa_al, a.seed, a.solver)
