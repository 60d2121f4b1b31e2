"""Contact stress of two elastic bars vs the acoustic formula.

A bar at v hits an identical bar at rest: the contact (penalty, K1 = 1e16 N/m3) carries
sigma = Z1 Z2 / (Z1 + Z2) v = rho c v / 2 with c = sqrt((lambda + 2 mu) / rho), the
uniaxial-strain wave speed (1D, lateral strains zero), until the wave reflected from
the free end of the shorter bar returns (2 L / c). Delrin/steel (Table 1): rho = 1932
kg/m3, E = 21.6 GPa, nu = 0.45 -> c = 6.51 km/s; v = 1 m/s -> sigma = 6.29 MPa.
The run's plateau (median of the frames between 1/4 and 3/4 of 2 L / c) must agree
within 1 %.

    python examples/elastic_bars.py
"""

from __future__ import annotations

import math

import numpy as np

SCENE = """
[run]
t_end = {t_end}
output_interval = 0.25e-6

[[body]]
name = "striker"
length = 0.2
elements = 200
velocity = {v}
material = "delrin_steel"

[[body]]
name = "target"
length = 0.1
elements = 100
material = "delrin_steel"
"""


def main(v: float = 1.0) -> float:
    """Plateau contact stress [Pa]; asserts it against rho c v / 2."""
    from macro.scene import build_simulation, parse_scene

    E, nu, rho = 21.6e9, 0.45, 1932.0
    M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))  # P-wave modulus lambda + 2 mu [Pa]
    c = math.sqrt(M / rho)
    sigma_acoustic = 0.5 * rho * c * v
    t_round = 2 * 0.1 / c
    scene = parse_scene(SCENE.format(t_end=repr(t_round), v=repr(float(v))))
    sim, _ = build_simulation(scene)
    t, F = [], []

    class Rec:
        def write_frame(self, s):
            t.append(s.t)
            F.append(float(s.contact_f[0]))

        def complete(self):
            pass

        def fail(self, msg):
            pass

    sim.run(scene.run.t_end, scene.run.output_interval, writer=Rec())
    t, F = np.array(t), np.array(F)
    plateau = (t > 0.25 * t_round) & (t < 0.75 * t_round)
    sigma = float(np.median(F[plateau]) / scene.run.area)
    assert abs(sigma / sigma_acoustic - 1.0) < 0.01, (sigma, sigma_acoustic)
    print(f"contact stress {sigma / 1e6:.4f} MPa, acoustic rho c v / 2 = "
          f"{sigma_acoustic / 1e6:.4f} MPa (c = {c:.1f} m/s)")
    return sigma


if __name__ == "__main__":
    main()
