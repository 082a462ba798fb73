#!/usr/bin/env python3
"""What fines cost: particle count and time step of the uniaxial paper preset's fill when the PA6
size distribution is the log-normal fitted to d10/d50/d90 = 25/55/95 um, run below the study's
25 um cut down to a stated minimum, against the study's truncated Gaussian (55 +- 10 um, [25, 95] um).

Each variant runs `tabor run examples/uniaxial/paper.toml --max-steps 1` (the static fill and one
step) and reads the particle count and the time step (fraction 0.4 of the Rayleigh step of the
smallest possible particle, which scales with the minimum diameter). Cost per simulated second is
taken as particles x steps (the contact count per particle is not measured here).

Usage: python3 scripts/fines_cost.py [path/to/tabor]   (default build/cli/tabor)
"""
import re
import shutil
import subprocess
import sys
import tempfile

tabor = sys.argv[1] if len(sys.argv) > 1 else "build/cli/tabor"
rows = [("truncated_gaussian 55+-10 um, [25, 95] um (study)",
         '{ kind = "truncated_gaussian", mean_m = 55e-6, sigma_m = 10e-6, min_m = 25e-6, max_m = 95e-6 }')]
for mn, mx in [(25, 95), (10, 95), (5, 95), (2, 95), (5, 150)]:
    rows.append((f"lognormal 25/55/95 um, [{mn}, {mx}] um",
                 f'{{ kind = "lognormal", d10_m = 25e-6, d50_m = 55e-6, d90_m = 95e-6, min_m = {mn}e-6, max_m = {mx}e-6 }}'))
base = None
for name, sd in rows:
    out_dir = tempfile.mkdtemp(prefix="tabor_fines_")
    r = subprocess.run([tabor, "run", "examples/uniaxial/paper.toml", "--set", f"species.0.size_distribution={sd}",
                        "--max-steps", "1", "--threads", "1", "--out", out_dir], capture_output=True, text=True)
    shutil.rmtree(out_dir, ignore_errors=True)
    out = r.stdout + r.stderr
    n = re.search(r"with (\d+) particles", out)
    dt = re.search(r"steps at t = ([0-9.e+-]+) s", out)
    if not n or not dt:
        print(f"{name:46s} did not run: {out.strip().splitlines()[-1] if out.strip() else r.returncode}")
        continue
    n, dt = int(n.group(1)), float(dt.group(1))
    base = base or (n, dt)
    print(f"{name:46s} particles {n:5d} ({n / base[0]:.2f}x)  dt {dt:.4e} s ({base[1] / dt:.2f}x smaller)  "
          f"particle-steps per simulated second {n / base[0] * base[1] / dt:.2f}x")
