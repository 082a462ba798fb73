#!/usr/bin/env python3
"""The softened modulus of the quick presets against the full modulus (run.sh): reads the
full-modulus seed summaries here and the softened runs of the same inputs and seeds from the PA6
campaign's run cache, and writes softening.md (a table per observable). Usage:
    /usr/bin/python3 reports/pa6/softening/summarise.py"""
import glob
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CACHE = os.path.join(HERE, "..", "calibration", "cache")
GAMMA, MUR = "interactions.0.edem_interfacial_energy_j_m2", "interactions.0.rolling_friction"
POINTS = {"p1": ("0.0042169650342858246", "0.23713737056616568"), "p2": ("0.0064938163157621165", "2.0535250264571469e-05")}
SERIES = [  # directory, point, preset, extra overrides, readout, transform, observable
    ("p1_uniaxial_988pa", "p1", "uniaxial", [], "unconfined_yield_strength_pa", None, "unconfined yield strength at 988 Pa (Pa)"),
    ("p1_uniaxial_1500pa", "p1", "uniaxial", ["stages.0.stop.0.above_pa=1500.0", "stages.3.stop.1.above_pa=1500.0"],
     "unconfined_yield_strength_pa", None, "unconfined yield strength at 1500 Pa (Pa)"),
    ("p1_uniaxial_988pa", "p1", "uniaxial", [], "porosity_at_consolidation", "one_minus", "solid fraction at 988 Pa"),
    ("p2_heap", "p2", "heap", [], "angle_of_repose_deg", None, "angle of repose (deg)"),
]


def load_cache():
    return [json.load(open(f)) for f in glob.glob(os.path.join(CACHE, "*.json"))]


def softened(cache, point, preset, extra, readout):
    g, m = POINTS[point]
    want = sorted([f"{GAMMA}={g}", f"{MUR}={m}"] + extra)
    out = {}
    for d in cache:
        ov = [o for o in d.get("overrides", []) if not o.startswith("run.seed=")]
        if d.get("preset") == preset and sorted(ov) == want:
            out[d["seed"]] = ((d.get("readout") or {}).get(readout), d.get("wall_time_s"))
    return out


def stiff(name, readout):
    out = {}
    for f in sorted(glob.glob(os.path.join(HERE, name, "seed_*", "summary.json"))):
        d = json.load(open(f))
        out[int(d["seed"])] = (d.get(readout), d.get("wall_time_s"))
    return out


def tr(v, t):
    return None if v is None else (1.0 - v if t == "one_minus" else v)


def stats(vals):
    v = [x for x in vals if x is not None and math.isfinite(x)]
    if not v:
        return None, None, 0
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float("nan")
    return m, sd, len(v)


def f(x, d=4):
    return "none" if x is None else (f"{x:.{d}g}" if math.isfinite(x) else "n/a")


def main():
    rows, missing, cache = [], [], load_cache()
    for name, point, preset, extra, readout, t, label in SERIES:
        s, h = softened(cache, point, preset, extra, readout), stiff(name, readout)
        if not s or not h:
            missing.append(name)
            continue
        seeds = sorted(set(s) | set(h))
        sv = [tr(s.get(k, (None, None))[0], t) for k in seeds]
        hv = [tr(h.get(k, (None, None))[0], t) for k in seeds]
        (ms, ss, ns), (mh, sh, nh) = stats(sv), stats(hv)
        diff = None if ms is None or mh is None else mh - ms
        se = math.sqrt((ss or 0) ** 2 / max(ns, 1) + (sh or 0) ** 2 / max(nh, 1)) if ns > 1 and nh > 1 else float("nan")
        ws = sum(s[k][1] for k in s if s[k][1]) / max(1, len([k for k in s if s[k][1]]))
        wh = sum(h[k][1] for k in h if h[k][1]) / max(1, len([k for k in h if h[k][1]]))
        rows.append(f"| {label} | {point} | {', '.join(f(x) for x in sv)} | {', '.join(f(x) for x in hv)} | {f(diff)} "
                    f"({f(None if diff is None or not ms else 100 * diff / ms, 3)} %) | {f(diff / se if diff is not None and se == se and se > 0 else float('nan'), 3)} "
                    f"| {ws:.0f} / {wh:.0f} |")
    if missing:
        sys.exit("summarise.py: no runs yet for " + ", ".join(missing) + " (run run.sh first)")
    text = ["# The quick presets' softened modulus against PA6's", "",
            "Seeds 1 and 2 at each point; E = 3.4e8 Pa (the quick presets, from the PA6 campaign's run cache) against",
            "E = 3.4e9 Pa (PA6; `reports/pa6/softening/run.sh`), every other input the same, the time step 0.4 of each",
            "modulus' Rayleigh step. P1: Γ = 4.22e-3 J/m², μ_r = 0.237; P2: Γ = 6.49e-3 J/m², μ_r = 2.05e-5.",
            "Written by `summarise.py`.", "",
            "| observable | point | E = 3.4e8 Pa, seeds 1, 2 | E = 3.4e9 Pa, seeds 1, 2 | stiff − soft | in s.e. of the difference | wall s a run, soft / stiff |",
            "|---|---|---|---|---|---|---|"] + rows
    with open(os.path.join(HERE, "softening.md"), "w", encoding="utf-8") as fh:
        fh.write("\n".join(text) + "\n")
    print("\n".join(text))


if __name__ == "__main__":
    main()
