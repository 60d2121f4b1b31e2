"""The DEM's BCC pressure at one distension vs the closed form, and vs a hand sum.

A touching BCC lattice of spheres (diameter D, paper Fig. 7, alpha0 = 8 / (pi sqrt 3))
compresses affinely (every sphere is a centre of symmetry), so the DEM
(micro.compress, FIRE relaxation) must reproduce the lattice sum of
micro.closed_form. By hand, while only the 8 nearest neighbours touch (alpha > 3/pi):
a = (2 pi D^3 alpha / 6)^(1/3) (two spheres per cubic cell), r = sqrt(3) a / 2,
delta = D - r, and the virial p = (1 / (3 V)) sum_pairs F r = 8 F(delta) r / (6 v) with
v = a^3 / 2. Law: the paper's BCC similarity law kappa = 530 MPa, m = 3 (Section 5.1).

    python examples/bcc_compression.py
"""

from __future__ import annotations

import math


def main(alpha: float = 1.30) -> float:
    """DEM pressure [Pa] at ``alpha``; asserts it against the closed form and the hand sum."""
    from micro.closed_form import lattice_pressure_closed_form
    from micro.compress import CompressionProtocol, compress
    from micro.contact import SimilarityLaw
    from micro.packing import bcc

    D = 1e-3  # m
    law = SimilarityLaw(kappa=530e6, m=3.0)
    curve = compress(bcc(cells=2, diameter=D), law, CompressionProtocol(alpha_min=alpha,
                                                                        steps=4))
    p_dem = float(curve.pressure[-1])
    assert abs(curve.alpha[-1] - alpha) < 1e-12
    p_closed = float(lattice_pressure_closed_form("bcc", law, D, alpha))

    a = (2.0 * math.pi * D ** 3 * alpha / 6.0) ** (1.0 / 3.0)
    r = math.sqrt(3.0) / 2.0 * a
    assert a > D, "second shell touching: the hand sum holds for alpha > 3/pi only"
    F = float(law.force(D - r, D / 2, D / 2))
    p_hand = 8.0 * F * r / (6.0 * a ** 3 / 2.0)
    assert abs(p_closed / p_hand - 1.0) < 1e-12, (p_closed, p_hand)
    assert abs(p_dem / p_closed - 1.0) < 1e-6, (p_dem, p_closed)
    print(f"BCC at alpha = {alpha}: DEM p = {p_dem / 1e6:.6g} MPa, closed form "
          f"{p_closed / 1e6:.6g} MPa, hand sum {p_hand / 1e6:.6g} MPa")
    return p_dem


if __name__ == "__main__":
    main()
