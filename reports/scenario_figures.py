#!/usr/bin/python3
"""Scenario figures, from the files a `tabor run` of that scenario wrote into DIR (nothing else).

Usage:  /usr/bin/python3 reports/scenario_figures.py heap|uniaxial|spreading DIR

  heap       DIR/heap_profile.json + DIR/heap_particles.csv -> DIR/heap_side_view.png
             (left: x-z side view of the particles with each sector's fitted flank line drawn on
             the side it faces; right: all sectors folded onto rho-z, surface points and lines)
  uniaxial   DIR/uniaxial_curve.json -> DIR/uniaxial_force_displacement.png
             (raw and median-smoothed lid force vs lid travel, plateau band and mean, peak)
  spreading  DIR/spreading_map.json -> DIR/spreading_height_map.png
             (top view: surface height and packing fraction per cell, uncovered cells hatched)

The drivers in dem/scenarios/ call it at the end of a run; it can be rerun by hand. Needs only
python3, numpy and matplotlib (Agg backend).
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

UM = 1e6


def heap(d):
    prof = json.load(open(os.path.join(d, "heap_profile.json")))
    pts = np.loadtxt(os.path.join(d, "heap_particles.csv"), delimiter=",", skiprows=1, ndmin=2)
    ax0, ay0 = prof["axis_x_m"], prof["axis_y_m"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [1.4, 1]})
    if pts.size:
        x, y, z, r = pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3]
        order = np.argsort(y)  # draw far particles first
        circles = [Circle(((x[i] - ax0) * UM, z[i] * UM), r[i] * UM) for i in order]
        pc = PatchCollection(circles, facecolor="0.75", edgecolor="0.35", linewidth=0.2)
        a.add_collection(pc)
        a.set_xlim(((x - ax0).min() - r.max()) * UM, ((x - ax0).max() + r.max()) * UM)
        a.set_ylim(min(prof["floor_z_m"], z.min() - r.max()) * UM, (z.max() + 2 * r.max()) * UM)
    colors = plt.cm.tab10(np.linspace(0, 1, 10))
    for k, s in enumerate(prof["sectors"]):
        c = colors[k % 10]
        phi = 0.5 * (s["azimuth_start_rad"] + s["azimuth_end_rad"])
        if s["surface_rho_m"]:
            b.plot(np.array(s["surface_rho_m"]) * UM, np.array(s["surface_top_z_m"]) * UM, ".", ms=3, color=c)
        if not s["valid"]:
            continue
        rr = np.array([s["fit_rho_min_m"], s["fit_rho_max_m"]])
        zz = s["intercept_m"] + s["slope"] * rr
        b.plot(rr * UM, zz * UM, "-", lw=2, color=c, label=f"sector {k}: {s['angle_deg']:.1f}°")
        # side view: a sector facing +x (cos phi > 0.5) or -x (cos phi < -0.5), drawn on its side
        if abs(math.cos(phi)) > 0.5:
            sgn = 1.0 if math.cos(phi) > 0 else -1.0
            a.plot(sgn * rr * math.cos(phi) * UM, zz * UM, "-", lw=2, color=c)
    for ax in (a, b):
        ax.axhline(prof["base_level_m"] * UM, color="k", ls=":", lw=1)
        ax.set_ylabel("z (µm)")
    a.set_aspect("equal")
    a.set_xlabel("x − axis (µm)")
    a.set_title("side view (sector lines projected on x)")
    b.set_xlabel("ρ (µm)")
    b.set_title(f"angle of repose {prof['angle_of_repose_deg']:.1f} ± {prof['angle_of_repose_std_deg']:.1f}°")
    b.legend(fontsize=7, loc="upper right")
    if prof.get("max_centre_z_m") is not None:
        a.axhline(prof["max_centre_z_m"] * UM, color="r", ls="--", lw=0.8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "heap_side_view.png"), dpi=130)


def uniaxial(d):
    c = json.load(open(os.path.join(d, "uniaxial_curve.json")))
    x = np.array(c["displacement_m"]) * UM
    f = np.array(c["force_n"]) * 1e3
    fs = np.array(c["smoothed_force_n"]) * 1e3
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(x, f, "-", color="0.6", lw=0.8, label="lid force")
    if fs.size:
        ax.plot(x, fs, "-", color="C0", lw=1.5, label=f"moving median ({c['median_window']} points)")
    if c["plateau_found"]:
        m = c["plateau_force_mean_n"] * 1e3
        ax.axvspan(c["plateau_start_m"] * UM, c["plateau_end_m"] * UM, color="C2", alpha=0.2,
                   label="plateau")
        ax.hlines(m, c["plateau_start_m"] * UM, c["plateau_end_m"] * UM, color="C2", lw=2.5,
                  label=f"plateau mean {m:.3g} mN → fc = {c['unconfined_yield_strength_pa']:.3g} Pa")
    if c.get("peak_force_n") is not None:
        ax.plot([c["peak_displacement_m"] * UM], [c["peak_force_n"] * 1e3], "rv", ms=8, label="peak")
    ax.set_xlabel("lid travel in the unconfined stage (µm)")
    ax.set_ylabel("compressive lid force (mN)")
    title = "unconfined compression"
    if c.get("consolidation_stress_pa") is not None:
        title += f" after consolidation at {c['consolidation_stress_pa']:.0f} Pa"
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "uniaxial_force_displacement.png"), dpi=130)


def spreading(d):
    m = json.load(open(os.path.join(d, "spreading_map.json")))
    nx, ny = m["nx"], m["ny"]
    h = np.array(m["surface_height_m"]).reshape(ny, nx) * UM
    pf = np.array(m["packing_fraction"]).reshape(ny, nx)
    cov = np.array(m["covered"]).reshape(ny, nx)
    ext = [m["x_min_m"] * UM, m["x_max_m"] * UM, m["y_min_m"] * UM, m["y_max_m"] * UM]
    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 6.5))
    im = a.imshow(np.where(cov > 0, h, np.nan), origin="lower", extent=ext, cmap="viridis", aspect="equal")
    fig.colorbar(im, ax=a, label="surface height above plate (µm)")
    a.set_title(f"layer {m['layer_thickness_m'] * UM:.0f} µm: coverage {m['coverage']:.2f}, "
                f"Sq {m['roughness_sq_m'] * UM:.1f} µm (white: uncovered)")
    im2 = b.imshow(pf, origin="lower", extent=ext, cmap="magma", vmin=0, vmax=max(0.7, float(pf.max()) if pf.size else 0.7),
                   aspect="equal")
    fig.colorbar(im2, ax=b, label="packing fraction")
    b.set_title(f"packing fraction mean {m['packing_fraction_mean']:.3f}, "
                f"deposited / nominal mass {m['deposited_mass_ratio']:.2f}")
    for ax in (a, b):
        ax.set_xlabel("x (µm), spreading direction")
        ax.set_ylabel("y (µm)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "spreading_height_map.png"), dpi=130)


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("heap", "uniaxial", "spreading"):
        print(__doc__, file=sys.stderr)
        return 2
    {"heap": heap, "uniaxial": uniaxial, "spreading": spreading}[sys.argv[1]](sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
