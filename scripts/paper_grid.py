#!/usr/bin/python3
"""The study's calibration grid on the heap and uniaxial presets: jkr_edem_v1 with EDEM
interfacial energy Gamma in {1e-3, 1e-2} J/m2 (EDEM convention, Gamma = w/2) x particle-particle
rolling friction mu_r in {0.01, 0.1, 0.3}, K seeds each, plus the cost of the paper presets.

    /usr/bin/python3 scripts/paper_grid.py [--presets quick|paper] [--scenarios heap,uniaxial]
        [--gammas 1e-3,1e-2] [--rolling 0.01,0.1,0.3] [--seeds 2] [--tabor build/cli/tabor]
        [--threads 1] [--out DIR] [--cost-steps 20000] [--cost-only]

Each grid point is one `tabor run PRESET --seeds K --set interactions.0.edem_interfacial_energy_j_m2=G
--set interactions.0.rolling_friction=MU` (interactions.0 is the powder-powder entry in every preset;
the particle-wall entries keep the preset's values). Writes OUT/<scenario>_G<G>_mu<MU>/ (the runs,
with the seed-aggregated summary.json), OUT/grid.json and OUT/grid.md: mean +- sample std over the
seeds of each observable, and the wall time of each run.

With --cost-steps N > 0 it also runs each scenario's paper.toml for N steps (--max-steps), reads the
simulated time reached and the wall time, and reports the cost per simulated second and the
simulated time each stage needs at most (its max_duration_s), i.e. an upper bound of the paper run's
wall time on this machine (stages usually end earlier, on their stop conditions). The paper runs'
start (fill, first contacts) is cheaper than their dense end, so the projection is a lower bound
of the cost per simulated second late in the run; it says so in the table. A second projection
multiplies all the steps of the stages' maxima (Σ max_duration_s / Δt) by the final particle count
and divides by a dense bed's rate (--dense-rate, default: the mean particle-steps/s of this
invocation's quick runs of the same scenario).
"""
import argparse
import json
import os
import subprocess
import sys
import time

OBSERVABLES = {
    "heap": ["angle_of_repose_deg", "angle_of_repose_std_deg", "heap_valid_sectors", "heap_fit_rms_residual_m", "heap_height_m", "heap_base_radius_m", "particles"],
    "uniaxial": ["unconfined_yield_strength_pa", "peak_strength_pa", "consolidation_stress_pa", "porosity_at_consolidation", "particles"],
}


def run(cmd):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--presets", choices=["quick", "paper"], default="quick")
    ap.add_argument("--scenarios", default="heap,uniaxial")
    ap.add_argument("--gammas", default="1e-3,1e-2")
    ap.add_argument("--rolling", default="0.01,0.1,0.3")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--tabor", default="build/cli/tabor")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="paper_grid")
    ap.add_argument("--cost-steps", type=int, default=0)
    ap.add_argument("--cost-only", action="store_true", help="skip the grid, only measure the paper presets' cost")
    ap.add_argument("--dense-rate", type=float, default=None,
                    help="particle-steps/s of a dense bed for the second cost projection (default: the mean of this run's quick grid)")
    a = ap.parse_args()
    if not os.access(a.tabor, os.X_OK):
        sys.exit(f"paper_grid: {a.tabor} is not an executable tabor (build first: make build)")
    os.makedirs(a.out, exist_ok=True)
    scenarios = a.scenarios.split(",")
    result = {"presets": a.presets, "seeds": a.seeds, "points": [], "cost": []}

    def save():
        json.dump(result, open(os.path.join(a.out, "grid.json"), "w"), indent=1)

    for sc in scenarios:
        preset = f"examples/{sc}/{a.presets}.toml"
        for g in ([] if a.cost_only else [float(x) for x in a.gammas.split(",")]):
            for mu in [float(x) for x in a.rolling.split(",")]:
                out = os.path.join(a.out, f"{sc}_G{g:g}_mu{mu:g}")
                cmd = [a.tabor, "run", preset, "--quiet", "--threads", str(a.threads), "--seeds", str(a.seeds), "--out", out,
                       "--set", f"interactions.0.edem_interfacial_energy_j_m2={g:g}", "--set", f"interactions.0.rolling_friction={mu:g}"]
                p, wall = run(cmd)
                pt = {"scenario": sc, "gamma_j_m2": g, "rolling_friction": mu, "wall_s_all_seeds": wall, "rc": p.returncode,
                      "command": " ".join(cmd)}
                agg = os.path.join(out, "summary.json")
                if os.path.exists(agg):
                    obs = json.load(open(agg)).get("observables", {})
                    pt["observables"] = {k: obs[k] for k in OBSERVABLES[sc] + ["wall_time_s"] if k in obs}
                else:
                    pt["error"] = (p.stderr.strip().splitlines() or ["(no output)"])[-1]
                # per-seed status (a failed seed is reported, not dropped)
                pt["seed_status"] = {}
                for s in range(1, a.seeds + 1):
                    f = os.path.join(out, f"seed_{s}", "summary.json")
                    d = os.path.join(out, f"seed_{s}", "diagnosis.txt")
                    pt["seed_status"][s] = "finished" if os.path.exists(f) else (open(d).read().strip()[:300] if os.path.exists(d) else "missing")
                result["points"].append(pt)
                print(json.dumps({k: v for k, v in pt.items() if k != "command"}), flush=True)
                save()
        if a.cost_steps > 0:
            out = os.path.join(a.out, f"{sc}_paper_cost")
            cmd = [a.tabor, "run", f"examples/{sc}/paper.toml", "--quiet", "--threads", str(a.threads), "--max-steps", str(a.cost_steps),
                   "--out", out]
            p, wall = run(cmd)
            open(out + ".stderr", "w").write(p.stderr)
            c = {"scenario": sc, "steps": a.cost_steps, "wall_s": wall, "rc": p.returncode, "command": " ".join(cmd),
                 "message": (p.stderr.strip().splitlines() or [""])[-1]}
            created = None
            ts = os.path.join(out, "timeseries.csv")
            if os.path.exists(ts):
                rows = open(ts).read().strip().splitlines()
                head, last = rows[0].split(","), rows[-1].split(",")
                created = int(float(last[head.index("particles")]))
            rate = a.dense_rate or quick_rate(result, sc, a)
            c.update(paper_cost(p.stderr, f"examples/{sc}/paper.toml", wall, rate, created))
            result["cost"].append(c)
            print(json.dumps(c), flush=True)
            save()
    write_md(result, a)


def paper_cost(log, preset, wall, dense_rate=None, created=None):
    """Simulated time reached (the message 'stopped after N steps at t = T s'), the cost per simulated
    second, and the sum of the stages' max_duration_s: the projected wall time of the whole paper run
    at that rate (an upper bound on stage durations; a lower bound on the late, dense rate)."""
    import re
    import tomllib
    r = {}
    m = re.search(r"stopped after (\d+) steps at t = ([0-9.eE+-]+) s", log)
    if not m:
        return {"cost_error": "no 'stopped after N steps at t = T s' line (did the run fail?)"}
    steps, t = int(m.group(1)), float(m.group(2))
    cfg = tomllib.load(open(preset, "rb"))
    total = sum(float(st.get("max_duration_s", 0.0)) for st in cfg.get("stages", []))
    r.update({"simulated_s": t, "wall_s_per_simulated_s": wall / t if t > 0 else None,
              "stages_max_duration_sum_s": total,
              "projected_wall_h_at_this_rate": wall / t * total / 3600.0 if t > 0 else None})
    # The first steps (a fill falling apart, no contacts) are far cheaper than the dense end. A second
    # projection: all steps of the stages' maxima (Σ max_duration / Δt) times the final particle count
    # (the factories' counts; a mass-based factory: the count created so far) at a dense bed's rate.
    if dense_rate and t > 0:
        counts = [f.get("count") for f in cfg.get("factories", [])]
        n_final = sum(counts) if counts and all(c is not None for c in counts) else created
        dt = t / steps
        r.update({"time_step_s": dt, "particles_final": n_final, "dense_rate_particle_steps_per_s": dense_rate,
                  "projected_wall_h_dense": total / dt * n_final / dense_rate / 3600.0})
    return r


def quick_rate(result, sc, a):
    """Mean particle-steps/s of this invocation's quick runs of scenario `sc` (their seeds' summary.json)."""
    rates = []
    for pt in result["points"]:
        if pt["scenario"] != sc:
            continue
        out = os.path.join(a.out, f"{sc}_G{pt['gamma_j_m2']:g}_mu{pt['rolling_friction']:g}")
        for s in range(1, a.seeds + 1):
            f = os.path.join(out, f"seed_{s}", "summary.json")
            if os.path.exists(f):
                rates.append(json.load(open(f)).get("particle_steps_per_second", 0.0))
    rates = [x for x in rates if x > 0]
    return sum(rates) / len(rates) if rates else None


def cell(o):
    if o is None:
        return "—"
    m, s = o.get("mean"), o.get("std")
    if m is None:
        return "—"
    return f"{m:.4g} ± {s:.2g} (n={o.get('count')})"


def write_md(result, a):
    lines = [f"# Calibration grid on the {result['presets']} presets ({result['seeds']} seeds)", ""]
    for sc in sorted({p["scenario"] for p in result["points"]}):
        keys = OBSERVABLES[sc]
        lines += [f"## {sc}", "", "| Γ (J/m², EDEM) | μ_r | " + " | ".join(keys) + " | wall s/run | seeds |",
                  "|---|---|" + "---|" * (len(keys) + 2)]
        for p in [p for p in result["points"] if p["scenario"] == sc]:
            o = p.get("observables", {})
            w = o.get("wall_time_s", {}).get("mean") or p["wall_s_all_seeds"] / max(1, len(p["seed_status"]))
            st = ", ".join(f"{k}: {'ok' if v == 'finished' else 'FAILED'}" for k, v in p["seed_status"].items())
            lines.append(f"| {p['gamma_j_m2']:g} | {p['rolling_friction']:g} | " + " | ".join(cell(o.get(k)) for k in keys) +
                         f" | {w:.0f} | {st} |" if w else f"| {p['gamma_j_m2']:g} | {p['rolling_friction']:g} | " +
                         " | ".join(cell(o.get(k)) for k in keys) + f" | — | {st} |")
        lines.append("")
    if result["cost"]:
        lines += ["## Cost of the paper presets (first steps)", "",
                  "| scenario | steps | simulated s | wall s | wall s per simulated s | Σ max_duration_s | projected wall h (first steps' rate) | Δt s | final particles | dense rate (particle-steps/s) | projected wall h (dense) |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for c in result["cost"]:
            if "simulated_s" in c:
                lines.append(f"| {c['scenario']} | {c['steps']} | {c['simulated_s']:.4g} | {c['wall_s']:.0f} | "
                             f"{c['wall_s_per_simulated_s']:.4g} | {c['stages_max_duration_sum_s']:.4g} | {c['projected_wall_h_at_this_rate']:.3g} | " +
                             (f"{c['time_step_s']:.3g} | {c['particles_final']} | {c['dense_rate_particle_steps_per_s']:.3g} | {c['projected_wall_h_dense']:.3g} |"
                              if "projected_wall_h_dense" in c else "— | — | — | — |"))
            else:
                lines.append(f"| {c['scenario']} | {c['steps']} | — | {c['wall_s']:.0f} | {c.get('cost_error', c['message'])} | | |")
        lines.append("")
    open(os.path.join(a.out, "grid.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
