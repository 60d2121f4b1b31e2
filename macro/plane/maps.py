"""PNG maps of 2D results on the deformed mesh (``rve impact --plots`` for 2D scenes).

One figure per field, one panel per time: every body's elements drawn at their current
positions and coloured by the element field (matplotlib ``PolyCollection``); bodies that
do not record the field are drawn as outlines.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def field_maps(res, field, times, path, title=None, unit_scale=1.0, unit="", clim=None):
    """Write the map of ``field`` of a ``PlaneResults`` at ``times`` [s] to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    frames = [res.frame(t) for t in times]
    values = [b.fields[field][k] for b in res.bodies.values() if field in b.fields
              for k in frames]
    if not values:
        raise ValueError(f"field {field!r} is recorded by no body; recorded: "
                         f"{sorted({f for b in res.bodies.values() for f in b.fields})}")
    lo, hi = clim if clim else (min(float(np.nanmin(v)) for v in values) * unit_scale,
                                max(float(np.nanmax(v)) for v in values) * unit_scale)
    if hi <= lo:
        hi = lo + 1e-12 * max(abs(lo), 1.0)
    allx = np.concatenate([b.x[frames].reshape(-1, 2) for b in res.bodies.values()])
    span = np.ptp(allx, axis=0)
    fig, axes = plt.subplots(1, len(frames), figsize=(2.6 * len(frames) + 1.2,
                                                      2.6 * span[1] / max(span[0], 1e-12)
                                                      + 1.2), squeeze=False)
    coll = None
    for ax, k in zip(axes[0], frames, strict=True):
        for b in res.bodies.values():
            polys = b.x[k][b.connectivity] * 1e3
            if field in b.fields:
                coll = PolyCollection(polys, array=b.fields[field][k] * unit_scale,
                                      cmap="viridis", edgecolors="face", linewidths=0.2)
                coll.set_clim(lo, hi)
            else:
                coll_b = PolyCollection(polys, facecolors="0.85", edgecolors="0.5",
                                        linewidths=0.2)
                ax.add_collection(coll_b)
                continue
            ax.add_collection(coll)
        ax.set_xlim(allx[:, 0].min() * 1e3, allx[:, 0].max() * 1e3)
        ax.set_ylim(allx[:, 1].min() * 1e3, allx[:, 1].max() * 1e3)
        ax.set_aspect("equal")
        ax.set_title(f"{res.time[k] * 1e6:.0f} us", fontsize=9)
        ax.set_xlabel("r [mm]" if res.geometry == "axisymmetric" else "x [mm]", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0][0].set_ylabel("z [mm]" if res.geometry == "axisymmetric" else "y [mm]",
                          fontsize=8)
    if coll is not None:
        cb = fig.colorbar(coll, ax=list(axes[0]), shrink=0.8)
        cb.set_label(f"{field} [{unit}]" if unit else field, fontsize=8)
    fig.suptitle(title or f"{field} on the deformed mesh", fontsize=10)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return str(path)


UNITS = {"pressure": (1e-6, "MPa"), "stress_xx": (1e-6, "MPa"), "stress_yy": (1e-6, "MPa"),
         "stress_zz": (1e-6, "MPa"), "stress_xy": (1e-6, "MPa"),
         "von_mises": (1e-6, "MPa"), "temperature_rise": (1.0, "K"),
         "density": (1.0, "kg/m3"), "porosity": (1.0, ""), "plastic_strain": (1.0, "")}


def write_plane_maps(res, folder, times=None) -> list[str]:
    """Maps of every recorded field of a ``PlaneResults`` at ``times`` (default: four
    times across the run) into ``folder``; returns the paths."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    if times is None:
        times = np.linspace(0.0, res.time[-1], 5)[1:]
    fields = sorted({f for b in res.bodies.values() for f in b.fields})
    written = []
    for name in fields:
        scale, unit = UNITS.get(name, (1.0, ""))
        written.append(field_maps(res, name, times, out / f"map_{name}.png",
                                  unit_scale=scale, unit=unit))
    return written
