#!/usr/bin/python3
"""Side-by-side speed of Tabor, LAMMPS and LIGGGHTS on the SAME settled PA6 bed.

    /usr/bin/python3 bench/peers/run_peers.py [--n 2000[,20000]] [--steps 1000] [--repeats 3]
        [--timeout 600] [--bench build/bench/bench_settle] [--cache build/bench_cache]
        [--workdir build/bench_peers] [--lmp lmp] [--liggghts liggghts] [--tiles 1,3,7]

For each N: `bench_settle --export` writes workdir/bed_N.data (LAMMPS data file, atom_style
sphere, with velocities) and workdir/bed_N.json (dt, material, floor, gravity); the script writes
an LAMMPS and a LIGGGHTS input that read that file and runs `repeats` interleaved rounds: each
round runs `bench_settle --threads 1 --repeats 1` on the same bed (with the spatial sort, Tabor's
default; LAMMPS sorts its atoms by default too, `atom_modify sort`), LAMMPS and LIGGGHTS once,
single-threaded (OMP_NUM_THREADS=1, no MPI) with a timeout, in an order rotated from round to
round. Peers' "Loop time of X on 1 procs for S steps with N atoms" gives particle-steps/s =
N·S/X. It prints a table (median and range over the rounds) and the lines
`ratio tabor/lammps N=... threads=1: R`, R the median over the rounds of the ratio within a
round (this VM's speed drifts by up to 1.6× for minutes at a time: runs next to each other in
time compare best). A peer that fails prints
its error tail; the others go on.

--tiles K1,K2,... (with one --n): the cost per particle-step against N for all three codes. The
N bed is repeated K x K times side by side in its periodic x-y box (Tabor: `bench_settle --tiles K`;
LAMMPS and LIGGGHTS: a data file of the tiled bed, tile_data_file), each size in interleaved rounds as above;
it prints ns/particle-step per code and size and one line per code,
`scaling <code> N=2000..98000 threads=1: ns/particle-step A..B, largest/smallest R`.

Where the physics differ (a speed figure compares laws of different cost):
- Tabor: JKR after EDEM V1 between particles (w = 4e-3 J/m², EDEM Γ = 2e-3), Hertz–Mindlin
  with the floor (PA6 against aluminium, E = 69 GPa, ν = 0.33, μ = 0.33, no adhesion), EDEM-style
  damping (e = 0.5), Mindlin tangential spring with Coulomb limit μ = 0.57, type A rolling
  resistance μ_r = 0.1 (constant torque, EDEM style).
- LAMMPS (29 Sep 2021) `pair_style granular`: `jkr E e ν γ` with γ = w/2 = 2e-3 J/m²; this
  version computes the JKR contact radius from the overlap with its own closed-form algebra
  (not EDEM V1's linearised form) and keeps a contact until the JKR pull-off distance, so the
  force law and the contact lifetime differ from Tabor's; `damping tsuji` (the η_n0 slot is the
  restitution coefficient; Tsuji's form is the closest to EDEM's, but LAMMPS scales it with its
  own contact stiffness and mass, so the damping force is not identical);
  `tangential mindlin NULL 1.0 0.57` (k_t = 8G*a from E, ν; tangential damping = normal); `rolling sds`
  (a spring-dashpot-slider with an ad-hoc stiffness k_roll, unlike EDEM's type A constant
  torque) with μ_roll = 0.1. Floor: `fix wall/gran granular hertz/material` at z = 0; LAMMPS
  uses one (E, ν) for the wall contact, so E_wall is chosen to give the same effective modulus
  E* as PA6–aluminium (ν = 0.35), μ = 0.33, damping tsuji e = 0.5, no rolling on the wall.
  Contacts per particle (both peers) from `compute contact/atom` (geometric overlaps only: JKR
  necks with negative overlap are not counted, so it can under-report against Tabor's count).
- LIGGGHTS (Debian 3.x) `pair_style gran model hertz tangential history cohesion sjkr
  rolling_friction cdt`: plain Hertz with restitution-based damping, history tangential spring,
  and the "simplified JKR" cohesion F = k·A_overlap (k = cohesionEnergyDensity, J/m³), which is
  a much cheaper law than JKR (no pull-off hysteresis, no neck beyond contact); k is chosen so
  k·π·a0² equals the JKR pull-off force 1.5·π·w·R at the JKR zero-load contact radius a0 for the
  mean pair (a heuristic; there is no exact map). `rolling_friction cdt` is a constant
  directional torque μ_r·R·F_n (close to EDEM type A). Floor: `fix wall/gran model hertz
  tangential history primitive type 1 zplane 0.0` — the wall has the particles' material (type
  1), i.e. PA6 on PA6 with μ = 0.57, not aluminium. Debian's build has no optimised template for
  this model combination ("not located in any whitelist" warning: up to 20 % slower, says
  LIGGGHTS), which is the stock binary a user gets.
Each peer runs in its fastest valid set-up: LAMMPS with `newton on` (on the N = 2 000 bed it gives
the same kinetic energy to 8 digits and the same contact count as `newton off`, and runs 6 %
faster, 0.646 s against 0.687 s for 1000 steps, so `newton off` would flatter Tabor's ratio by that
much); LIGGGHTS with `newton off`, which its granular pair style requires ("Pair granular with
shear history requires newton pair off").
Every code starts from the same positions and velocities but not the same contact history
(spring states are reset), so the first steps differ; over 1000 steps at ~1.6e-8 s the bed
stays settled in all three.
"""
import json
import math
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))

LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
TABOR_RE = re.compile(r"tabor settle N=(\d+) threads=(\d+) contacts/particle=([0-9.eE+-]+)(?: list-pairs/particle=[0-9.eE+-]+)? particle-steps/s=([0-9.eE+-]+)")


def parse_args(argv):
    a = {"n": "2000", "steps": "1000", "repeats": "3", "timeout": "600",
         "bench": os.path.join(ROOT, "build", "bench", "bench_settle"),
         "cache": os.path.join(ROOT, "build", "bench_cache"),
         "workdir": os.path.join(ROOT, "build", "bench_peers"),
         "lmp": "lmp", "liggghts": "liggghts", "tiles": ""}
    i = 1
    while i < len(argv):
        k = argv[i]
        if k.startswith("--") and k[2:] in a and i + 1 < len(argv):
            a[k[2:]] = argv[i + 1]
            i += 2
        else:
            sys.stderr.write(__doc__)
            sys.exit(2)
    a["n"] = [int(x) for x in a["n"].split(",") if x]
    for k in ("steps", "repeats", "timeout"):
        a[k] = int(a[k])
    a["tiles"] = [int(x) for x in a["tiles"].split(",") if x]
    if a["tiles"] and (len(a["n"]) != 1 or min(a["tiles"]) < 1):
        sys.stderr.write("run_peers: --tiles needs one --n and tile counts >= 1\n")
        sys.exit(2)
    return a


def run(cmd, cwd, timeout):
    """Run cmd single-threaded; return (rc, output). Never raises."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    try:
        p = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=timeout, universal_newlines=True)
        return p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        out = e.stdout if isinstance(e.stdout, str) else (e.stdout or b"").decode("utf-8", "replace")
        return 124, (out or "") + "\n[timed out after %d s]" % timeout
    except OSError as e:
        return 127, "[cannot run %s: %s]" % (cmd[0], e)


def tail(text, lines=15):
    return "\n".join(("    " + l) for l in text.strip().splitlines()[-lines:])


def effective_modulus(e1, nu1, e2, nu2):
    return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2)


def tile_data_file(src, dst, k):
    """Write the LAMMPS data file `src` (atom_style sphere, with Velocities, as bench_settle
    --export writes it) repeated k x k times side by side in x and y: the box grows to k Lx by
    k Ly, copy (ix, iy) is shifted by (ix Lx, iy Ly) and numbered after the copies before it.
    (LIGGGHTS 3.8's `replicate` refuses every argument list, so both peers read this file.)"""
    with open(src) as f:
        lines = f.read().splitlines()
    box, atoms, vels, section = {}, [], [], None
    for l in lines[1:]:
        t = l.split()
        if len(t) == 4 and t[2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
            box[t[2][0]] = (float(t[0]), float(t[1]))
        elif t[:1] == ["Atoms"]:
            section = atoms
        elif t[:1] == ["Velocities"]:
            section = vels
        elif t and section is not None:
            section.append(t)
    n = len(atoms)
    if n == 0 or len(vels) != n or set(box) != {"x", "y", "z"}:
        raise ValueError("%s: expected a box, an Atoms and a Velocities section of equal length" % src)
    lx, ly = box["x"][1] - box["x"][0], box["y"][1] - box["y"][0]
    out = ["%s (tiled %d x %d by run_peers.py)" % (lines[0], k, k), "", "%d atoms" % (n * k * k), "1 atom types", "",
           "%.17g %.17g xlo xhi" % (box["x"][0], box["x"][0] + k * lx),
           "%.17g %.17g ylo yhi" % (box["y"][0], box["y"][0] + k * ly),
           "%.17g %.17g zlo zhi" % box["z"], "", "Atoms # sphere", ""]
    copies = [(ix, iy) for iy in range(k) for ix in range(k)]
    for c, (ix, iy) in enumerate(copies):
        for t in atoms:  # id type diameter density x y z
            out.append("%d %s %s %s %.17g %.17g %s" % (int(t[0]) + c * n, t[1], t[2], t[3],
                                                       float(t[4]) + ix * lx, float(t[5]) + iy * ly, t[6]))
    out += ["", "Velocities", ""]
    for c in range(len(copies)):
        for t in vels:
            out.append(" ".join([str(int(t[0]) + c * n)] + t[1:]))
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


def lammps_input(cfg, steps):
    m, w = cfg["material"], cfg["wall"]
    gamma = m["work_of_adhesion"] / 2.0  # LAMMPS jkr surface energy γ = w/2
    rmax = cfg["radius_max"]
    # one (E, ν) per wall contact in LAMMPS: pick E so that E/(2(1-ν²)) = E*(PA6, Al)
    estar_w = effective_modulus(m["E"], m["nu"], w["E"], w["nu"])
    e_wall = 2.0 * (1 - m["nu"] ** 2) * estar_w
    k_roll = 1.0e3  # N/m, of the order of the Hertz normal stiffness 2E*a at these overlaps
    g = cfg["gravity"]
    gmag = math.sqrt(sum(x * x for x in g))
    return f"""# generated by bench/peers/run_peers.py from {cfg['data_file']}
units si
atom_style sphere
atom_modify map array
dimension 3
boundary p p f
newton on
comm_modify vel yes
read_data {cfg['data_file']}
pair_style granular
pair_coeff * * jkr {m['E']:.10g} {m['restitution']} {m['nu']} {gamma:.10g} damping tsuji tangential mindlin NULL 1.0 {m['mu']} rolling sds {k_roll:.6g} 0.0 {m['rolling_friction']}
neighbor {0.2 * rmax:.10g} bin
neigh_modify delay 0 every 1 check yes
fix floor all wall/gran granular hertz/material {e_wall:.10g} {w['restitution']} {m['nu']} tangential mindlin NULL 1.0 {w['mu']} damping tsuji zplane 0.0 NULL
fix grav all gravity {gmag:.10g} vector {g[0]/gmag:.6g} {g[1]/gmag:.6g} {g[2]/gmag:.6g}
fix integ all nve/sphere
compute cn all contact/atom
compute cns all reduce sum c_cn
timestep {cfg['dt']:.17g}
thermo_style custom step atoms ke c_cns
thermo_modify norm no
thermo {steps}
run {steps}
"""


def liggghts_input(cfg, steps):
    m = cfg["material"]
    w_adh = m["work_of_adhesion"]
    r = 0.5 * (cfg["radius_min"] + cfg["radius_max"])  # mean particle radius
    reff = r / 2.0
    estar = m["E"] / (2.0 * (1 - m["nu"] ** 2))
    a0 = (9.0 * math.pi * w_adh * reff * reff / (2.0 * estar)) ** (1.0 / 3.0)  # JKR zero-load radius
    ced = 1.5 * w_adh * reff / (a0 * a0)  # J/m³: k·π·a0² = 1.5·π·w·R
    rmax = cfg["radius_max"]
    g = cfg["gravity"]
    gmag = math.sqrt(sum(x * x for x in g))
    return f"""# generated by bench/peers/run_peers.py from {cfg['data_file']}
units si
atom_style granular
atom_modify map array
boundary p p f
newton off
communicate single vel yes
read_data {cfg['data_file']}
neighbor {0.2 * rmax:.10g} bin
neigh_modify delay 0 every 1 check yes
hard_particles yes
fix m1 all property/global youngsModulus peratomtype {m['E']:.10g}
fix m2 all property/global poissonsRatio peratomtype {m['nu']}
fix m3 all property/global coefficientRestitution peratomtypepair 1 {m['restitution']}
fix m4 all property/global coefficientFriction peratomtypepair 1 {m['mu']}
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 {m['rolling_friction']}
fix m6 all property/global cohesionEnergyDensity peratomtypepair 1 {ced:.10g}
pair_style gran model hertz tangential history cohesion sjkr rolling_friction cdt
pair_coeff * *
fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix grav all gravity {gmag:.10g} vector {g[0]/gmag:.6g} {g[1]/gmag:.6g} {g[2]/gmag:.6g}
fix integ all nve/sphere
compute cn all contact/atom
compute cns all reduce sum c_cn
timestep {cfg['dt']:.17g}
thermo_style custom step atoms ke c_cns
thermo_modify norm no
thermo {steps}
run {steps}
"""


def last_contacts(out, n):
    """contacts per particle from the last thermo line of the LAMMPS run (c_cns = Σ contacts)."""
    val = None
    lines = out.splitlines()
    for i, l in enumerate(lines):
        if l.split()[:4] in (["Step", "Atoms", "KinEng", "c_cns"], ["Step", "Atoms", "KinEng", "cns"]):
            j = i + 1
            while j < len(lines) and re.match(r"^\s*\d+\s", lines[j]):
                try:
                    val = float(lines[j].split()[3]) / n
                except (IndexError, ValueError):
                    pass
                j += 1
    return val


def time_peer_once(name, exe, infile, workdir, timeout):
    """One run of a peer: (particle-steps/s, contacts/particle or None, error or None)."""
    rc, out = run([exe, "-in", infile, "-log", "none", "-echo", "none"], workdir, timeout)
    m = LOOP_RE.search(out)
    if rc != 0 or not m:
        return None, None, "%s failed (rc %d):\n%s" % (name, rc, tail(out))
    x, procs, steps, atoms = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
    if atoms == 0:
        return None, None, "%s ran with 0 atoms" % name
    return atoms * steps / x, last_contacts(out, atoms), None


def time_tabor_once(a, n, tiles=0):
    extra = ["--tiles", str(tiles)] if tiles else []
    rc, out = run([a["bench"], "--n", str(n), "--threads", "1", "--steps", str(a["steps"]),
                   "--repeats", "1", "--cache", a["cache"]] + extra, ROOT, a["timeout"])
    m = TABOR_RE.search(out)
    if rc == 0 and m:
        return float(m.group(4)), float(m.group(3)), None
    return None, None, "tabor failed (rc %d):\n%s" % (rc, tail(out))


def interleaved_rounds(codes, repeats, label):
    """Run every code once per round, in an order rotated from round to round, so that a drift
    of the machine's speed (this VM switches between two speeds for minutes at a time) reaches
    all codes alike. Returns (rates per code, contacts per code, failed codes)."""
    names = list(codes)
    rates = {k: [] for k in names}
    contacts, failed = {}, set()
    for r in range(repeats):
        order = names[r % len(names):] + names[:r % len(names)]
        for name in order:
            if name in failed:
                continue
            rate, c, err = codes[name]()
            if err:
                print(err)
                failed.add(name)
                continue
            rates[name].append(rate)
            if c is not None:
                contacts[name] = c
        sys.stderr.write("run_peers: %s round %d/%d: %s\n" % (label, r + 1, repeats, ", ".join(
            "%s %.3g" % (k, rates[k][-1]) for k in names if k not in failed and len(rates[k]) == r + 1)))
    return rates, contacts, failed


def peer_codes(a, cfg, n, tiles):
    """The three codes on the N bed repeated tiles x tiles times (1: the bed itself)."""
    codes = {"tabor": lambda: time_tabor_once(a, n, tiles if a["tiles"] else 0)}
    suffix = "_x%d" % tiles if tiles > 1 else ""
    if tiles > 1:
        cfg = dict(cfg, data_file="bed_%d%s.data" % (n, suffix))
        tile_data_file(os.path.join(a["workdir"], "bed_%d.data" % n), os.path.join(a["workdir"], cfg["data_file"]), tiles)
    for name, exe, make in (("lammps", a["lmp"], lammps_input), ("liggghts", a["liggghts"], liggghts_input)):
        infile = os.path.join(a["workdir"], "in.%s_%d%s" % (name, n, suffix))
        with open(infile, "w") as f:
            f.write(make(cfg, a["steps"]))
        codes[name] = (lambda name=name, exe=exe, infile=infile:
                       time_peer_once(name, exe, os.path.basename(infile), a["workdir"], a["timeout"]))
    return codes


def main():
    a = parse_args(sys.argv)
    os.makedirs(a["workdir"], exist_ok=True)
    rows, ratios, scaling = [], [], []
    for n in a["n"]:
        rc, out = run([a["bench"], "--n", str(n), "--threads", "1", "--steps", "1", "--repeats", "1",
                       "--cache", a["cache"], "--export", a["workdir"]], ROOT, 3 * 3600)
        cfg_path = os.path.join(a["workdir"], "bed_%d.json" % n)
        if rc != 0 or not os.path.exists(cfg_path):
            print("export N=%d failed (rc %d):\n%s" % (n, rc, tail(out)))
            continue
        with open(cfg_path) as f:
            cfg = json.load(f)
        # A ratio is taken within each round, where the runs lie next to each other in time, and
        # its median over the rounds is printed.
        for tiles in (a["tiles"] or [1]):
            nk = n * tiles * tiles
            rates, contacts, failed = interleaved_rounds(peer_codes(a, cfg, n, tiles), a["repeats"], "N=%d" % nk)
            for name in rates:
                if name not in failed and rates[name]:
                    rows.append((name, nk, statistics.median(rates[name]), contacts.get(name), min(rates[name]), max(rates[name])))
            if "tabor" not in failed:
                for peer in ("lammps", "liggghts"):
                    if peer not in failed and rates[peer]:
                        per_round = [t / p for t, p in zip(rates["tabor"], rates[peer])]
                        ratios.append("ratio tabor/%s N=%d threads=1: %.2f (per round %s)" % (
                            peer, nk, statistics.median(per_round), ", ".join("%.2f" % x for x in per_round)))
    print("%-9s %7s %8s %18s %24s %20s %18s" % ("code", "N", "threads", "particle-steps/s", "range over rounds",
                                               "contacts/particle", "ns/particle-step"))
    for code, n, rate, c, lo, hi in rows:
        print("%-9s %7d %8d %18.4g %24s %20s %18.1f" % (code, n, 1, rate, "%.3g-%.3g" % (lo, hi),
                                                       "%.2f" % c if c is not None else "n/a", 1e9 / rate))
    if len(a["tiles"]) > 1:
        for code in ("tabor", "lammps", "liggghts"):
            pts = sorted((n, 1e9 / rate) for c, n, rate, _, _, _ in rows if c == code)
            if len(pts) > 1:
                costs = [x for _, x in pts]
                scaling.append("scaling %s N=%d..%d threads=1: ns/particle-step %.1f..%.1f, largest/smallest %.2f" % (
                    code, pts[0][0], pts[-1][0], min(costs), max(costs), max(costs) / min(costs)))
    for r in ratios + scaling:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
