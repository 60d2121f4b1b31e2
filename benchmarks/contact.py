"""Contact chatter and multi-time-stepping on the paper scene: what each contact mode does.

For the projectile-plunger interface of the packaged paper scene at 52, 101 and 130 m/s
and each contact mode (the paper's penalty K1 = 1e16 / K2 = 1e14 N/m3; penalty
"auto"; tie), one group and subcycled, prints: the fraction of the samples (every 10 ns)
in contact over the first 1 and 4 us, the impulse-averaged contact stress over the first
4 us against the acoustic value v Z1 Z2 / (Z1 + Z2) of this projectile on an elastic
plunger, the scatter (standard deviation) and the peak of the sampled stress, the largest
projectile-plunger displacement mismatch while the pair is pressed (the first 30 us),
the energy error of the whole 150 us run, the plunger displacement at 150 us, the
element updates and the CPU time. Results: docs/performance_impact.md ("Contacts").

    .venv/bin/python benchmarks/contact.py [--quick]
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from macro.material.library import DELRIN_STEEL, STEEL_304
from macro.scene import build_simulation, paper_scene

MODES = {
    "penalty (paper K)": {},
    "penalty auto": {"stiffness": "auto"},
    "tie": {"contact.projectile__plunger.kind": "tie", "contact.plunger__specimen.kind": "tie"},
}


def acoustic_stress(v):
    """v Z1 Z2 / (Z1 + Z2) [Pa]: Z = sqrt(rho M), M the uniaxial-strain modulus."""
    def z(m):
        M = m.E * (1 - m.nu) / ((1 + m.nu) * (1 - 2 * m.nu))
        return math.sqrt(m.rho * M)
    z1, z2 = z(DELRIN_STEEL), z(STEEL_304)
    return v * z1 * z2 / (z1 + z2)


def measure(velocity, changes, subcycle, t_end):
    scene = paper_scene(dict(changes, velocity=velocity, t_end=t_end,
                             **{"run.subcycle": subcycle, "body.specimen.record": None}))
    sim, _ = build_simulation(scene)
    sim.advance_to(1e-9)  # compile or load outside the timing
    e0 = sim.energies()["total"] + 0.0
    ip, jp = sim.contact_table.a[0], sim.contact_table.b[0]
    dt_s = 10e-9
    stress, mismatch = [], 0.0
    c0 = time.process_time()
    for t in np.arange(1, int(round(4e-6 / dt_s)) + 1) * dt_s:
        sim.advance_to(t)
        stress.append(sim.contact_f[0] / sim.area)
    for t in np.arange(4.5e-6, min(30e-6, t_end) + 1e-12, 0.5e-6):
        sim.advance_to(t)
        mismatch = max(mismatch, abs((sim.x[ip] - sim.X[ip]) - (sim.x[jp] - sim.X[jp])))
    sim.advance_to(t_end)
    cpu = time.process_time() - c0
    s = np.array(stress)
    n1 = int(round(1e-6 / dt_s))
    front = sim.node_offset[2]
    return {"in1": float(np.mean(s[:n1] > 0)), "in4": float(np.mean(s > 0)),
            "mean4": float(np.mean(s)), "std4": float(np.std(s[n1 // 5:])),
            "peak": float(s.max()), "mismatch": mismatch,
            "dE": (sim.energies()["total"] - e0) / e0,
            "disp": float(sim.x[front] - sim.X[front]), "updates": sim.element_updates,
            "cpu": cpu}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="130 m/s only, 20 us")
    args = ap.parse_args()
    velocities = (130.0,) if args.quick else (52.0, 101.0, 130.0)
    t_end = 20e-6 if args.quick else 150e-6
    print(f"load average {os.getloadavg()[0]:.1f} (2 cores shared); CPU times are "
          "provisional unless the load is below 1")
    for v in velocities:
        sa = acoustic_stress(v)
        print(f"\n{v:.0f} m/s: acoustic interface stress {sa / 1e6:.0f} MPa")
        print(f"  {'mode':<26s} {'in 1us':>6s} {'in 4us':>6s} {'mean/ac':>7s} {'std/ac':>6s} "
              f"{'peak/ac':>7s} {'mism um':>7s} {'dE/E0':>9s} {'disp mm':>8s} "
              f"{'updates':>9s} {'CPU s':>6s}")
        for name, changes in MODES.items():
            for sub in (False, True):
                r = measure(v, changes, sub, t_end)
                label = name + (" +sub" if sub else "")
                print(f"  {label:<26s} {r['in1']:6.2f} {r['in4']:6.2f} {r['mean4'] / sa:7.3f} "
                      f"{r['std4'] / sa:6.2f} {r['peak'] / sa:7.2f} {r['mismatch'] * 1e6:7.1f} "
                      f"{r['dE']:9.2e} {r['disp'] * 1e3:8.4f} {r['updates']:9d} "
                      f"{r['cpu']:6.2f}")
    print(f"\nload average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
