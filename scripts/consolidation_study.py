#!/usr/bin/python3
"""Consolidation dependence of the unconfined strength: the uniaxial quick presets for
elastic JKR, Thornton-Ning and EEPA, compacted to several consolidation stresses.

    /usr/bin/python3 scripts/consolidation_study.py [--fidelity quick|medium] [--stresses 988,4000,12000]
        [--seeds 1] [--tabor build/cli/tabor] [--out DIR] [--reuse] [--set KEY=VALUE]...

Fidelity `quick` runs examples/uniaxial/quick*.toml as they are. Fidelity `medium` overrides them
(said here, applied with --set) towards the study's particles:
  * particles of the study's mean size: truncated Gaussian 55 +- 10 um cut at 35 and 75 um (+-2 sigma;
    the paper preset cuts at 25 and 95 um), so 1.4e-7 kg is ~1 400 particles, the mould ~9 diameters
    wide (quick: 80-100 um, ~320 particles, 5.5 diameters);
  * 25 % of the Rayleigh step (quick: 40 %), so that the stiffness check's bound of omega_max dt stays
    below 1 at 12 kPa (quick JKR at 40 %: 1.45);
  * EEPA k1 = (4/3) E* sqrt(R*) and f0 = a quarter of 1.5 pi w R* rescaled to the smaller R*
    (13.75 um instead of 22.5 um): k1 = 9.58e5 N/m^1.5, f0 = -1.22e-7 N.
Everything else (softened E = 3.4e8 Pa, lid speeds, Gamma = 4e-3 J/m2, p_y = 21.5 MPa) is as in the
quick presets, whose headers say why. (Medium runs at E = 3.4e7 Pa, k1 = 9.62e4 and p_y = 1 MPa
are the E/100 rows of docs/studies/consolidation.md.)

Writes OUT/<law>_<stress>_s<seed>/ (each a tabor run), OUT/consolidation.json and
OUT/consolidation.md (strength per law and stress: the plateau strength where the readout found a
plateau, else the peak; porosity at consolidation; the stiffness check's largest omega_max dt; wall
time). A failed run is reported as failed, with its diagnosis, not dropped.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

LAWS = [("jkr", "examples/calibration/pa6_uniaxial_quick.toml"),  # the lid speeds of the other two
        ("thornton_ning", "examples/uniaxial/quick_thornton_ning.toml"),
        ("eepa", "examples/uniaxial/quick_eepa.toml")]

MEDIUM = {
    "all": ['species.0.size_distribution={kind = "truncated_gaussian", mean_m = 55e-6, sigma_m = 10e-6, min_m = 35e-6, max_m = 75e-6}',
            "run.timestep_fraction_of_rayleigh=0.25"],
    # k1 = (4/3) E* sqrt(R*), E* = 3.4e8/(2(1-0.35^2)) = 1.937e8 Pa, R* = 13.75e-6 m
    "eepa": ["interactions.0.eepa_k1_n_per_m_pow_n=9.58e5", "interactions.0.eepa_constant_pull_off_n=-1.22e-7"],
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fidelity", choices=["quick", "medium"], default="quick")
    ap.add_argument("--stresses", default="988,4000,12000", help="consolidation stresses, Pa (comma separated)")
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--laws", default="jkr,thornton_ning,eepa")
    ap.add_argument("--tabor", default="build/cli/tabor")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="consolidation_study")
    ap.add_argument("--reuse", action="store_true", help="keep a run whose OUT/<law>_<stress>_s<seed>/summary.json exists")
    ap.add_argument("--set", action="append", default=[], dest="extra_sets", metavar="KEY=VALUE",
                    help="one more override for every run (repeatable), e.g. interactions.0.yield_pressure_pa=4.64e6")
    a = ap.parse_args()
    stresses = [float(s) for s in a.stresses.split(",")]
    laws = [l for l in LAWS if l[0] in a.laws.split(",")]
    if not os.access(a.tabor, os.X_OK):
        sys.exit(f"consolidation_study: {a.tabor} is not an executable tabor (build first: make build)")
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for name, preset in laws:
        for p in stresses:
            for seed in range(1, a.seeds + 1):
                out = os.path.join(a.out, f"{name}_{p:g}_s{seed}")
                sets = [f"stages.0.stop.0.above_pa={p:g}", f"run.seed={seed}"]
                if a.fidelity == "medium":
                    sets += MEDIUM["all"] + MEDIUM.get(name, [])
                sets += a.extra_sets
                cmd = [a.tabor, "run", preset, "--quiet", "--threads", str(a.threads), "--out", out]
                for s in sets:
                    cmd += ["--set", s]
                summ = os.path.join(out, "summary.json")
                reuse = a.reuse and os.path.exists(summ)
                t0 = time.time()
                proc = None if reuse else subprocess.run(cmd, capture_output=True, text=True)
                wall = json.load(open(summ))["wall_time_s"] if reuse else time.time() - t0
                row = {"law": name, "consolidation_target_pa": p, "seed": seed, "wall_s": wall, "command": cmd, "reused": reuse}
                if reuse or (proc.returncode == 0 and os.path.exists(summ)):
                    j = json.load(open(summ))
                    for k in ("unconfined_yield_strength_pa", "peak_strength_pa", "consolidation_stress_pa",
                              "porosity_at_consolidation", "particles"):
                        row[k] = j.get(k)
                    row["stiffness_max_omega_dt"] = j.get("stiffness_check", {}).get("max_omega_dt")
                    row.update(curve_maximum(out))
                    row["status"] = "finished"
                else:
                    row["status"] = "failed"
                    row["diagnosis"] = (proc.stderr.strip().splitlines() or ["(no output)"])[-1]
                rows.append(row)
                print(json.dumps({k: v for k, v in row.items() if k != "command"}), flush=True)
                with open(os.path.join(a.out, "consolidation.json"), "w") as f:
                    json.dump({"fidelity": a.fidelity, "runs": rows}, f, indent=1)
    write_table(rows, stresses, laws, a)


def curve_maximum(out):
    """The largest moving-median lid stress of the unconfined stage (uniaxial_curve.json), for runs whose
    readout finds neither a plateau nor a peak (a curve still rising at the end of the travel, or noise).
    `max_at_end_of_travel`: the maximum is in the last 2 % of the travel, so the strength is a lower bound."""
    f = os.path.join(out, "uniaxial_curve.json")
    if not os.path.exists(f):
        return {}
    c = json.load(open(f))
    sm, x, area = c.get("smoothed_force_n") or [], c.get("displacement_m") or [], c.get("area_m2")
    if not sm or not area:
        return {}
    k = max(range(len(sm)), key=lambda i: sm[i])
    return {"max_smoothed_stress_pa": sm[k] / area, "max_at_end_of_travel": x[k] >= 0.98 * x[-1]}


def fmt(x, spec):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def write_table(rows, stresses, laws, a):
    lines = [f"# Consolidation dependence ({a.fidelity} fidelity, seeds 1..{a.seeds})", "",
             *([f"Extra overrides: {' '.join(a.extra_sets)}", ""] if a.extra_sets else []),
             "Strength = plateau strength where the readout found a plateau (P), else the peak lid stress (pk), else the "
             "largest moving-median lid stress (max; a lower bound where the curve still rises at the end of the travel). "
             "Cells: strength Pa [kind] / porosity at consolidation / stiffness bound max omega*dt / wall s.", "",
             "| law | " + " | ".join(f"{p:g} Pa" for p in stresses) + " |", "|---|" + "---|" * len(stresses)]
    for name, _ in laws:
        cells = []
        for p in stresses:
            rs = [r for r in rows if r["law"] == name and r["consolidation_target_pa"] == p]
            parts = []
            for r in rs:
                if r["status"] != "finished":
                    parts.append("failed")
                    continue
                uys, pk = r.get("unconfined_yield_strength_pa"), r.get("peak_strength_pa")
                if uys is not None:
                    s, kind = uys, "P"
                elif pk is not None:
                    s, kind = pk, "pk"
                else:  # neither: the curve's maximum, '≥' where it is still rising at the end of the travel
                    s, kind = r.get("max_smoothed_stress_pa"), ("max, ≥: rising at end" if r.get("max_at_end_of_travel") else "max")
                parts.append(f"{fmt(s, '.1f')} [{kind}] / {fmt(r.get('porosity_at_consolidation'), '.3f')} / "
                             f"{fmt(r.get('stiffness_max_omega_dt'), '.2f')} / {r['wall_s']:.0f}")
            cells.append("; ".join(parts))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    open(os.path.join(a.out, "consolidation.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
