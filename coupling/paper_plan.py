"""The paper's run plan: which impact runs reproduce its figures, on which scene.

One plan for ``rve paper`` and ``examples/paper/figures.py`` alike. A run is named by a
:data:`RunKey` (law, beta_c, velocity [m/s], sigma_0 [Pa]); :func:`run_plan` maps every
key the figures need to its scene, an edit of the packaged paper scene
(``macro/scenes/paper.toml``) with the configuration's meshes and run time.

The laws: "ch" (Carroll-Holt, Sections 2.3, 4), "bcc" (the BCC law of Section 5.1, a law
file derived by our DEM), "bcc_lammps" (the same law derived by LAMMPS, a cross-check).
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass

from macro.scene import Scene, packaged_scene

RunKey = namedtuple("RunKey", ["law", "beta_c", "velocity", "sigma_0"])
"""One impact run of the plan: RVE law name, beta_c (Eq. 65), impact velocity [m/s],
macroscopic yield sigma_0 [Pa]."""

SIGMA0_PAPER = 90e6
"""sigma_0 of every run but the Fig. 20 variants [Pa] (calibrated at 52 m/s, Section 4.2)."""
PAPER_VELOCITIES = (52.0, 101.0, 112.0, 130.0, 139.0)
"""Impact velocities of the paper's gas-gun tests [m/s] (Section 4)."""


@dataclass(frozen=True)
class PaperConfig:
    """What the paper's reproduction runs.

    velocities [m/s]: the CH, BCC and relaxed-constraint runs; fig31_extra [m/s]: more CH
    velocities for the temperature trend of Fig. 31; sigma0s [Pa] at sigma0_velocities
    [m/s]: Fig. 20 (the paper studies sigma_0 at 52 m/s; 130 m/s is a second panel);
    betas: Figs. 35-36 at 130 m/s; beta_relaxed: Figs. 37-41; elements (projectile,
    plunger, specimen): None = the packaged scene's meshes; t_end [s]: None = the scene's
    150 us; low_pressure: the specimen's low-pressure kinematics (scene key
    ``low_pressure``, "paper" or "pores"; docs/model/porosity.md).
    """

    velocities: tuple = PAPER_VELOCITIES
    fig31_extra: tuple = (40.0, 75.0, 150.0)
    sigma0s: tuple = (60e6, 90e6, 120e6, 150e6)
    sigma0_velocities: tuple = (52.0, 130.0)
    betas: tuple = (0.0, 0.125, 0.25, 0.375, 0.5)
    beta_relaxed: float = 0.375
    elements: tuple | None = None
    hugoniot_points: int = 200
    lammps_check: bool = True
    t_end: float | None = None
    output_interval: float | None = None
    name: str = "full"
    low_pressure: str = "paper"
    quasi3d_elements: tuple = (40, 80)

    def nearest(self, v) -> float:
        """The run velocity closest to ``v`` (the quick plan lacks some of the paper's)."""
        return min(self.velocities, key=lambda x: abs(x - v))


FULL = PaperConfig()
QUICK = PaperConfig(velocities=(52.0, 130.0), fig31_extra=(), sigma0s=(90e6, 120e6),
                    sigma0_velocities=(52.0,), betas=(0.0, 0.375), elements=(32, 8, 16),
                    hugoniot_points=60, lammps_check=False, t_end=100e-6, name="quick",
                    quasi3d_elements=(2, 16))


def base_scene(cfg: PaperConfig) -> Scene:
    """The packaged paper scene with the configuration's meshes, t_end and output interval."""
    scene = packaged_scene("paper")
    changes = {}
    if cfg.elements is not None:
        if len(cfg.elements) != len(scene.bodies):
            raise ValueError(f"elements = {cfg.elements}; the paper scene has "
                             f"{len(scene.bodies)} bodies {scene.names}")
        changes.update({f"body.{n}.elements": int(k)
                        for n, k in zip(scene.names, cfg.elements, strict=True)})
    if cfg.t_end is not None:
        changes["t_end"] = float(cfg.t_end)
    if cfg.output_interval is not None:
        changes["output_interval"] = float(cfg.output_interval)
    if cfg.low_pressure != "paper":
        changes["low_pressure"] = cfg.low_pressure
    return scene.edit(changes)


def plan_keys(cfg: PaperConfig, with_bcc=True, with_lammps=False) -> list:
    """Every :data:`RunKey` the figures need, without duplicates, in a fixed order."""
    s0 = SIGMA0_PAPER
    v130 = cfg.nearest(130.0)
    keys = [RunKey("ch", 0.0, v, s0) for v in cfg.velocities + cfg.fig31_extra]
    keys += [RunKey("ch", 0.0, cfg.nearest(v), s) for v in cfg.sigma0_velocities
             for s in cfg.sigma0s]
    if with_bcc:
        keys += [RunKey("bcc", 0.0, v, s0) for v in cfg.velocities]
    keys += [RunKey("ch", b, v130, s0) for b in cfg.betas]
    keys += [RunKey("ch", cfg.beta_relaxed, v, s0) for v in cfg.velocities]
    if with_lammps:
        keys.append(RunKey("bcc_lammps", 0.0, v130, s0))
    return list(dict.fromkeys(keys))


def run_plan(cfg: PaperConfig, laws: dict) -> dict:
    """{RunKey: Scene} of every run of the plan. ``laws``: the scene's ``rve`` value of
    each law name used ("ch" -> "ch", "bcc" -> its law file, "bcc_lammps" -> its file);
    a law missing from ``laws`` leaves its runs out."""
    base = base_scene(cfg)
    keys = plan_keys(cfg, with_bcc="bcc" in laws, with_lammps="bcc_lammps" in laws)
    plan = {k: base.edit(velocity=k.velocity, beta_c=k.beta_c, sigma_0=k.sigma_0,
                         rve=laws[k.law]) for k in keys}
    if len({s.text for s in plan.values()}) != len(plan):
        raise ValueError("the paper plan has two keys with the same scene")
    return plan
