"""A coarse run of the paper's scene at 52 m/s: the plunger stops and energy is conserved.

The projectile (Delrin/steel, 0.32 m) hits the steel plunger, which drives into the
70 % TMD Ni/Al specimen resting on the anvil. With no energy leaving the system
(plastic and shock heating are counted in the internal energy), the total energy
normalised by E0 = m_p v_p^2 / 2 (paper Fig. 19) must stay 1 within 1 %, and the
plunger, brought to rest by the compacting specimen, must stop (its mean velocity
crosses zero) before the end of the run (150 us). Meshes: 64 / 16 / 40 elements.

    python examples/impact_52.py
"""

from __future__ import annotations

import numpy as np

MESH = {"projectile": 64, "plunger": 16, "specimen": 40}


def main(velocity: float = 52.0) -> float:
    """Total energy / E0 at the end of the run; asserts |.-1| < 1 % throughout and
    that the plunger stopped. Returns the final normalised total energy."""
    from macro.scene import build_simulation, paper_scene

    scene = paper_scene({"velocity": velocity, "output_interval": 1e-6,
                         **{f"body.{name}.elements": n for name, n in MESH.items()}})
    sim, _ = build_simulation(scene)
    names = [b.name for b in sim.bodies]
    k_plunger = names.index("plunger")
    t, E, vp = [], [], []

    class Rec:
        def write_frame(self, s):
            t.append(s.t)
            E.append(s.energies()["total"])
            vp.append(float(np.mean(s.v[s.body_nodes(k_plunger)])))

        def complete(self):
            pass

        def fail(self, msg):
            pass

    sim.run(scene.run.t_end, scene.run.output_interval, writer=Rec())
    t, E, vp = np.array(t), np.array(E), np.array(vp)
    m_p = scene.bodies[0].material_obj.rho * scene.bodies[0].length  # kg/m2
    E0 = 0.5 * m_p * velocity ** 2
    e = E / E0
    assert abs(e[0] - 1.0) < 1e-12, e[0]
    assert np.max(np.abs(e - 1.0)) < 0.01, np.max(np.abs(e - 1.0))
    moving = np.flatnonzero(vp > 0.01 * velocity)
    stopped = np.flatnonzero((vp <= 0.0) & (t > t[moving[0]]))
    assert moving.size and stopped.size, "the plunger did not stop within the run"
    print(f"v_p = {velocity:g} m/s: plunger stops at t = {t[stopped[0]] * 1e6:.1f} us; "
          f"total energy / E0 = {e[-1]:.5f} (max deviation {np.max(np.abs(e - 1)):.2e})")
    return float(e[-1])


if __name__ == "__main__":
    main()
