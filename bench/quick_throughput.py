#!/usr/bin/python3
"""Runs per core-hour of the quick presets against a candidate protocol change, side by side.

    /usr/bin/python3 bench/quick_throughput.py [--tabor build/cli/tabor] [--presets heap,uniaxial]
        [--candidate NAME] [--seeds 1,2,3,4] [--series shipped,mur0.01]
        [--workdir build/bench_throughput] [--json FILE]

For each preset and series, every seed runs twice, one thread each, one run at a time, in an
order that alternates from seed to seed: the preset as shipped ("now") and the same file with
the overrides of a candidate protocol change (CANDIDATES below, chosen with --candidate). The
CPU time of each run (user + system, from the child's rusage) gives runs per core-hour = 3600 /
mean CPU seconds. Each readout that a calibration campaign uses is printed per run and as mean ±
sample s.d. per variant, with the difference of the means in units of its standard error
(sqrt(s_a²/n_a + s_b²/n_b)): a change is fit to adopt when every readout moves by less than 2
standard errors in every series, the low-scatter heap at μ_r = 0.01 included. The lines

    throughput heap_quick runs/core-hour: X (candidate NAME: Y, ratio R)
    throughput uniaxial_quick runs/core-hour: X (candidate NAME: Y, ratio R)

are the figures the performance notes quote (docs/performance.md, "Quick-preset throughput").
Once a candidate is adopted in the preset, its entry moves to PREVIOUS (the overrides that give
back the protocol it replaced) and --candidate previous prints "X (was Y)".
Runs on a loaded machine compare fairly with each other (they alternate) but not with runs on
an idle one.
"""
import argparse
import json
import math
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent

# Candidate protocol changes, as overrides on today's preset file (docs/performance.md,
# "Quick-preset throughput", has what each did to the readouts).
CANDIDATES = {
    "heap": {
        # 20 placement attempts a step instead of the shipped 200: the pour's region is full, so the
        # factory tries all of them on most steps; 20 are too few (the pour lasts 11 % longer)
        "attempts20": ["factories.1.max_attempts=20"],
        # a fixed 12 ms landing stage (the ballistic time of the last particle to the floor), then
        # rest when 95 % of the particles are slower than 1 mm/s (the rollers on the floor keep the
        # shipped energy and top-speed criteria from firing, so both stages run to their guards)
        "quantile_rest": ['stages.2.name="land"', "stages.2.stop=[]", "stages.2.max_duration_s=0.012",
                          'stages.3.name="rest"', 'stages.3.stop=[{kind="speed_quantile", quantile=0.95, below_m_s=1e-3}]',
                          "stages.3.max_duration_s=0.02"],
        # sleeping settled particles ([run.sleep], default speed and time): the base layer during
        # the pour, the heap during its rest stages
        "sleep": ["run.sleep.enabled=true"],
    },
    "uniaxial": {},
}
CANDIDATES["heap"]["attempts20_quantile_rest"] = CANDIDATES["heap"]["attempts20"] + CANDIDATES["heap"]["quantile_rest"]

# The protocol each preset replaced, as overrides on today's file: the frozen copies of
# examples/calibration/ with which the committed run caches were made.
PREVIOUS = {
    # the default 2 000 placement attempts a step of the pour factory (the protocol of the PA6
    # campaign's run cache, examples/calibration/pa6_heap_quick.toml)
    "heap": ["factories.1.max_attempts=2000"],
    # the lid at 20 mm/s in compaction and 5 mm/s in the unconfined test (the protocol of the PA6
    # campaign's run cache, examples/calibration/pa6_uniaxial_quick.toml)
    "uniaxial": ["stages.0.motions.0.velocity_m_s=[0.0, 0.0, -20e-3]", "stages.0.max_duration_s=0.12",
                 "stages.3.motions.0.velocity_m_s=[0.0, 0.0, -5e-3]", "stages.3.max_duration_s=0.08"],
}

READOUTS = {
    "heap": ["angle_of_repose_deg"],
    "uniaxial": ["unconfined_yield_strength_pa", "porosity_at_consolidation"],
}

SERIES = {
    "shipped": [],
    "mur0.01": ["interactions.0.rolling_friction=0.01"],
    # the PA6 base campaign's least-misfit point (docs/diagnosis.md)
    "pa6_best": ["interactions.0.edem_interfacial_energy_j_m2=7.2e-3", "interactions.0.rolling_friction=0.051"],
}


def run_one(tabor, preset, overrides, seed, out):
    """One run on one thread; returns (CPU seconds, wall seconds, summary or None, error text)."""
    cmd = [tabor, "run", str(ROOT / "examples" / preset / "quick.toml"), "--threads", "1", "--quiet", "--out", str(out),
           "--set", f"run.seed={seed}", "--set", "output.vtk=false", "--set", "scenario.figures=false"]
    for o in overrides:
        cmd += ["--set", o]
    shutil.rmtree(out, ignore_errors=True)  # no summary of an earlier invocation is read as this run's
    t0 = time.monotonic()
    with open(str(out) + ".log", "w") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - t0
    cpu = usage.ru_utime + usage.ru_stime
    code = os.waitstatus_to_exitcode(status)
    summary = out / "summary.json"
    if code != 0 or not summary.exists():
        tail = pathlib.Path(str(out) + ".log").read_text(errors="replace")[-600:]
        return cpu, wall, None, f"exit {code}: {tail}"
    return cpu, wall, json.loads(summary.read_text()), ""


def value_of(summary, key):
    if summary is None:
        return None
    if summary.get("heap_ok") is False:
        return None
    v = summary.get(key)
    return v if isinstance(v, (int, float)) and math.isfinite(v) else None


def mean_sd(xs):
    """(count, mean, sample s.d.) of the values that are not None; NaN where undefined."""
    xs = [x for x in xs if x is not None]
    mean = statistics.fmean(xs) if xs else math.nan
    sd = statistics.stdev(xs) if len(xs) > 1 else math.nan
    return len(xs), mean, sd


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tabor", default=str(ROOT / "build" / "cli" / "tabor"))
    ap.add_argument("--presets", default="heap")
    ap.add_argument("--candidate", default="attempts20_quantile_rest",
                    help="a name of CANDIDATES for every preset given, or 'previous' (the protocol the preset replaced)")
    ap.add_argument("--seeds", default="1,2,3,4")
    ap.add_argument("--series", default="shipped", help="comma list of " + ", ".join(SERIES))
    ap.add_argument("--workdir", default=str(ROOT / "build" / "bench_throughput"))
    ap.add_argument("--json", default="", help="write every run and the figures here")
    a = ap.parse_args()
    presets = [p for p in a.presets.split(",") if p]
    seeds = [int(s) for s in a.seeds.split(",") if s]
    series = [s for s in a.series.split(",") if s]
    for p in presets:
        if p not in CANDIDATES:
            sys.exit(f"quick_throughput: unknown preset '{p}' (expected one of {', '.join(CANDIDATES)})")
        if a.candidate == "previous":
            if not PREVIOUS[p]:
                sys.exit(f"quick_throughput: --candidate previous: no protocol change of the {p} preset is recorded in PREVIOUS")
        elif a.candidate not in CANDIDATES[p]:
            known = ", ".join(CANDIDATES[p]) or "none"
            sys.exit(f"quick_throughput: --candidate '{a.candidate}' is not one of the {p} preset's candidates ({known})")
    for s in series:
        if s not in SERIES:
            sys.exit(f"quick_throughput: unknown series '{s}' (expected one of {', '.join(SERIES)})")
    if len(seeds) < 2:
        sys.exit("quick_throughput: --seeds needs at least two seeds (the comparison uses the seed scatter)")
    other = "was" if a.candidate == "previous" else "candidate"
    work = pathlib.Path(a.workdir)
    work.mkdir(parents=True, exist_ok=True)
    record = {"candidate": a.candidate, "runs": [], "figures": []}
    lines = []
    for p in presets:
        change = PREVIOUS[p] if a.candidate == "previous" else CANDIDATES[p][a.candidate]
        for s in series:
            name = f"{p}_quick" + ("" if s == "shipped" else f" ({s})")
            runs = {"now": [], other: []}
            for k, seed in enumerate(seeds):
                order = [other, "now"] if k % 2 == 0 else ["now", other]
                for variant in order:
                    ov = SERIES[s] + (change if variant == other else [])
                    out = work / f"{p}_{s}_{variant}_seed{seed}"
                    cpu, wall, summ, err = run_one(a.tabor, p, ov, seed, out)
                    vals = {r: value_of(summ, r) for r in READOUTS[p]}
                    runs[variant].append({"seed": seed, "cpu_s": cpu, "wall_s": wall, "readouts": vals, "error": err,
                                          "steps": (summ or {}).get("run_steps"), "simulated_s": (summ or {}).get("run_simulated_time_s")})
                    record["runs"].append({"preset": p, "series": s, "variant": variant, **runs[variant][-1]})
                    shown = ", ".join(f"{r} {v:.4g}" if v is not None else f"{r} none" for r, v in vals.items())
                    print(f"{name} {variant} seed {seed}: cpu {cpu:.1f} s, wall {wall:.1f} s, {shown}{'  ' + err if err else ''}", flush=True)
            rate = {v: 3600.0 / (sum(r["cpu_s"] for r in runs[v]) / len(runs[v])) for v in runs}
            fig = {"preset": p, "series": s, "runs_per_core_hour": rate["now"], f"{other}_runs_per_core_hour": rate[other], "readouts": {}}
            if other == "was":
                lines.append(f"throughput {name} runs/core-hour: {rate['now']:.1f} (was {rate['was']:.1f}), ratio {rate['now'] / rate['was']:.2f}")
            else:
                lines.append(f"throughput {name} runs/core-hour: {rate['now']:.1f} (candidate {a.candidate}: {rate[other]:.1f}, "
                             f"ratio {rate[other] / rate['now']:.2f})")
            for r in READOUTS[p]:
                na, ma, sa = mean_sd([x["readouts"][r] for x in runs["now"]])
                nb, mb, sb = mean_sd([x["readouts"][r] for x in runs[other]])
                se = math.sqrt((sa * sa / na if na > 1 else math.nan) + (sb * sb / nb if nb > 1 else math.nan)) if na and nb else math.nan
                z = (mb - ma) / se if se > 0 else math.nan
                fig["readouts"][r] = {"now": {"n": na, "mean": ma, "sd": sa}, other: {"n": nb, "mean": mb, "sd": sb}, "difference_in_se": z}
                lines.append(f"  {r}: now {ma:.4g} ± {sa:.2g} ({na}/{len(seeds)} with a readout), {other} {mb:.4g} ± {sb:.2g} "
                             f"({nb}/{len(seeds)}), difference {mb - ma:+.3g} = {z:+.2f} s.e.")
            record["figures"].append(fig)
    print()
    for line in lines:
        print(line)
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(record, indent=1) + "\n")


if __name__ == "__main__":
    main()
