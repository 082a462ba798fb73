#!/usr/bin/python3
"""Render DIR/report.html (and DIR/figures/*.png) from the files a `tabor run` wrote into DIR.

Usage:  /usr/bin/python3 reports/render_report.py DIR      (this is what `tabor report DIR` runs)

Reads only what the run wrote: summary.json (required), timeseries.csv, particles.pvd and the last
vtk/particles_*.vtu it lists, diagnosis.txt, and any other DIR/*.json (e.g. verification.json).
Nothing physical is recomputed: every number and curve comes from those files (the only derived
quantity is |v| of the particle velocities, used to colour the side view).

Writes DIR/figures/*.png and DIR/report.html. The PNGs are also embedded in report.html as base64
data URIs, so report.html is a single self-contained file that can be mailed or moved on its own.

Needs only Debian's python3, python3-numpy and python3-matplotlib (Agg backend, no display).
Exit status: 0 report written, 2 DIR or DIR/summary.json missing or unreadable.
"""

import base64
import csv
import datetime
import html
import json
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

os.environ.setdefault("MPLBACKEND", "Agg")
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

# ----------------------------------------------------------------------------------------------
# Small helpers

WARNINGS = []  # shown in the report and on stderr; a figure that fails does not stop the report


def warn(msg):
    WARNINGS.append(msg)
    print("render_report: warning: " + msg, file=sys.stderr)


def esc(x):
    return html.escape(str(x), quote=True)


# Unit from the key's suffix (the project's naming convention: quantity_unit).
UNIT_SUFFIXES = [
    ("_j_m2", "J/m²"), ("_n_m", "N/m"), ("_m_s2", "m/s²"), ("_m_s", "m/s"), ("_rad_s", "rad/s"),
    ("_kg_m3", "kg/m³"), ("_per_second", "1/s"), ("_pa", "Pa"), ("_kpa", "kPa"), ("_deg", "°"),
    ("_rad", "rad"), ("_kg", "kg"), ("_j", "J"), ("_n", "N"), ("_s", "s"), ("_m", "m"), ("_m2", "m²"),
    ("_m3", "m³"), ("_percent", "%"),
]


def unit_of(key):
    k = key.lower()
    for suf, unit in UNIT_SUFFIXES:
        if k.endswith(suf):
            return unit
    return ""


def fmt_num(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return f"{v:,}".replace(",", "\u2009")  # thin-space thousands separator
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        if v == 0.0:
            return "0"
        a = abs(v)
        if 1e-3 <= a < 1e5:
            return f"{v:.6g}"
        return f"{v:.4e}"
    if v is None:
        return "null"
    return str(v)


def fmt_value(v):
    """A scalar, or a short list of scalars, as text; None if it is neither."""
    if isinstance(v, (bool, int, float, str)) or v is None:
        return fmt_num(v)
    if isinstance(v, list) and len(v) <= 8 and all(isinstance(e, (bool, int, float, str)) or e is None for e in v):
        return "[" + ", ".join(fmt_num(e) for e in v) + "]"
    return None


def flatten_scalars(obj, prefix=""):
    """(dotted key, value) for every scalar / short scalar list under obj; complex leaves skipped."""
    out = []
    if isinstance(obj, dict):
        for k, v in obj.items():
            key = f"{prefix}.{k}" if prefix else str(k)
            if isinstance(v, dict):
                out.extend(flatten_scalars(v, key))
            elif fmt_value(v) is not None:
                out.append((key, v))
            elif isinstance(v, list) and all(isinstance(e, dict) for e in v):
                for i, e in enumerate(v):
                    out.extend(flatten_scalars(e, f"{key}[{i}]"))
    return out


def time_scale(tmax):
    """Display scale for a time axis: (factor, unit)."""
    if not math.isfinite(tmax) or tmax <= 0:
        return 1.0, "s"
    if tmax < 2e-6:
        return 1e9, "ns"
    if tmax < 2e-3:
        return 1e6, "µs"
    if tmax < 2.0:
        return 1e3, "ms"
    return 1.0, "s"


# ----------------------------------------------------------------------------------------------
# Readers


def read_timeseries(path):
    """Columns of timeseries.csv as {name: float ndarray} (unparsable cells become NaN)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header = [h.strip() for h in rows[0]]
    data = []
    for r in rows[1:]:
        if not r or all(not c.strip() for c in r):
            continue
        vals = []
        for i in range(len(header)):
            try:
                vals.append(float(r[i]))
            except (ValueError, IndexError):
                vals.append(float("nan"))
        data.append(vals)
    arr = np.array(data, dtype=float).reshape(len(data), len(header))
    return {h: arr[:, i] for i, h in enumerate(header)}


VTK_TYPES = {
    "Float64": "f8", "Float32": "f4", "Int64": "i8", "UInt64": "u8", "Int32": "i4", "UInt32": "u4",
    "Int16": "i2", "UInt16": "u2", "Int8": "i1", "UInt8": "u1",
}


def decode_data_array(el, byte_order, header_type):
    """One <DataArray> (format ascii or binary = base64, uncompressed) as a numpy array (n, ncomp)."""
    typ = el.get("type")
    if typ not in VTK_TYPES:
        raise ValueError(f"unsupported DataArray type {typ!r}")
    ncomp = int(el.get("NumberOfComponents", "1"))
    endian = "<" if byte_order == "LittleEndian" else ">"
    dtype = np.dtype(endian + VTK_TYPES[typ])
    fmt = el.get("format", "ascii")
    text = "".join((el.text or "").split())
    if fmt == "ascii":
        vals = np.array([float(t) for t in (el.text or "").split()], dtype=float)
    elif fmt == "binary":
        hdt = np.dtype(endian + ("u8" if header_type == "UInt64" else "u4"))
        hchars = 4 * math.ceil(hdt.itemsize / 3)  # base64 length of the header on its own
        # Tabor (and VTK) encode the header and the payload as two separate base64 strings; a
        # single string over header+payload is also legal, so try both.
        vals = None
        try:
            nbytes = int(np.frombuffer(base64.b64decode(text[:hchars]), dtype=hdt)[0])
            payload = base64.b64decode(text[hchars:])
            if len(payload) == nbytes:
                vals = np.frombuffer(payload, dtype=dtype)
        except (ValueError, IndexError):
            vals = None
        if vals is None:
            raw = base64.b64decode(text)
            nbytes = int(np.frombuffer(raw[: hdt.itemsize], dtype=hdt)[0])
            payload = raw[hdt.itemsize: hdt.itemsize + nbytes]
            if len(payload) != nbytes:
                raise ValueError("base64 DataArray: byte count in header does not match the data")
            vals = np.frombuffer(payload, dtype=dtype)
    else:
        raise ValueError(f"DataArray format {fmt!r} not supported (only ascii and binary)")
    if vals.size % ncomp:
        raise ValueError("DataArray size is not a multiple of NumberOfComponents")
    return vals.astype(float).reshape(-1, ncomp)


def read_particles_vtu(path):
    """{'points': (n,3), point-data name: (n,ncomp)} from a Tabor particles .vtu."""
    root = ET.parse(path).getroot()
    if root.get("compressor"):
        raise ValueError("compressed VTU not supported")
    bo = root.get("byte_order", "LittleEndian")
    ht = root.get("header_type", "UInt32")
    piece = root.find("./UnstructuredGrid/Piece")
    if piece is None:
        raise ValueError("no UnstructuredGrid/Piece")
    n = int(piece.get("NumberOfPoints", "0"))
    out = {}
    pts = piece.find("./Points/DataArray")
    if pts is None:
        raise ValueError("no Points")
    out["points"] = decode_data_array(pts, bo, ht) if n else np.zeros((0, 3))
    pd = piece.find("./PointData")
    if pd is not None:
        for da in pd.findall("DataArray"):
            name = da.get("Name")
            if name and n:
                try:
                    out[name] = decode_data_array(da, bo, ht)
                except ValueError as e:
                    warn(f"{os.path.basename(path)}: array {name}: {e}")
    for k, v in out.items():
        if v.shape[0] != n:
            raise ValueError(f"array {k} has {v.shape[0]} tuples for {n} points")
    return out


def last_particles_vtu(d):
    """(path, time or None) of the last particle snapshot: from particles.pvd, else the highest-numbered file."""
    pvd = os.path.join(d, "particles.pvd")
    if os.path.isfile(pvd):
        try:
            entries = []
            for ds in ET.parse(pvd).getroot().iter("DataSet"):
                f = ds.get("file")
                if f:
                    entries.append((float(ds.get("timestep", "nan")), f))
            for t, f in reversed(entries):
                p = os.path.join(d, f)
                if os.path.isfile(p):
                    return p, t
        except (ET.ParseError, ValueError) as e:
            warn(f"particles.pvd unreadable ({e}); looking for vtk/particles_*.vtu")
    vdir = os.path.join(d, "vtk")
    if os.path.isdir(vdir):
        files = sorted(f for f in os.listdir(vdir) if re.fullmatch(r"particles_\d+\.vtu", f))
        if files:
            return os.path.join(vdir, files[-1]), None
    return None, None


# ----------------------------------------------------------------------------------------------
# Figures


class Figures:
    def __init__(self, outdir):
        self.dir = os.path.join(outdir, "figures")
        os.makedirs(self.dir, exist_ok=True)
        for f in os.listdir(self.dir):  # figures/ is ours: drop PNGs of an earlier rendering
            if f.endswith(".png"):
                os.remove(os.path.join(self.dir, f))
        self.items = []  # (title, relative path, base64 png, caption)

    def save(self, fig, name, title, caption=""):
        path = os.path.join(self.dir, name + ".png")
        fig.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        with open(path, "rb") as f:
            b64 = base64.b64encode(f.read()).decode("ascii")
        self.items.append((title, "figures/" + name + ".png", b64, caption))


def mark_stages(ax, stages, tscale):
    """Vertical line at the start of every stage, labelled with its name."""
    for s in stages:
        t0 = s.get("start_time_s")
        if not isinstance(t0, (int, float)):
            continue
        x = t0 * tscale
        ax.axvline(x, color="0.45", lw=0.9, ls="--", zorder=1)
        ax.text(x, 0.98, " " + str(s.get("name", "")), transform=ax.get_xaxis_transform(), rotation=90,
                va="top", ha="left", fontsize=8, color="0.3",
                bbox=dict(facecolor="white", edgecolor="none", alpha=0.75, pad=1.0))


def new_axes(figsize=(8.0, 3.6)):
    fig, ax = plt.subplots(figsize=figsize)
    ax.grid(True, alpha=0.3)
    return fig, ax


def figure_kinetic_energy(F, ts, t, tunit, tscale, stages):
    ke = ts["kinetic_energy_j"]
    fig, ax = new_axes()
    pos = np.isfinite(ke) & (ke > 0)
    if pos.any():
        ax.semilogy(t[pos], ke[pos], color="C0", lw=1.3)
    else:
        ax.plot(t, ke, color="C0", lw=1.3)
    ax.set_xlabel(f"time ({tunit})")
    ax.set_ylabel("kinetic energy (J)")
    mark_stages(ax, stages, tscale)
    cap = "Total kinetic energy of the particles (timeseries.csv: kinetic_energy_j); log scale."
    if pos.any() and not pos.all():
        cap += f" {int((~pos).sum())} rows with zero or missing energy are not shown."
    F.save(fig, "kinetic_energy", "Kinetic energy", cap)


def figure_max_speed(F, ts, t, tunit, tscale, stages):
    fig, ax = new_axes()
    ax.plot(t, ts["max_speed_m_s"], color="C3", lw=1.3)
    ax.set_xlabel(f"time ({tunit})")
    ax.set_ylabel("max particle speed (m/s)")
    ax.set_ylim(bottom=0)
    mark_stages(ax, stages, tscale)
    F.save(fig, "max_speed", "Maximum particle speed", "timeseries.csv: max_speed_m_s.")


def figure_contacts(F, ts, t, tunit, tscale, stages):
    fig, ax = new_axes()
    for col, lab, c in (("pair_contacts", "particle–particle", "C0"), ("wall_contacts", "particle–wall", "C1")):
        if col in ts:
            ax.plot(t, ts[col], label=lab, color=c, lw=1.3)
    ax.set_xlabel(f"time ({tunit})")
    ax.set_ylabel("contacts (count)")
    ax.set_ylim(bottom=0)
    ax.legend(loc="best", fontsize=8)
    mark_stages(ax, stages, tscale)
    F.save(fig, "contacts", "Contacts", "timeseries.csv: pair_contacts, wall_contacts.")


def figure_particles(F, ts, t, tunit, tscale, stages):
    fig, ax = new_axes()
    ax.plot(t, ts["particles"], color="C2", lw=1.3, drawstyle="steps-post")
    ax.set_xlabel(f"time ({tunit})")
    ax.set_ylabel("particles (count)")
    ax.set_ylim(bottom=0)
    mark_stages(ax, stages, tscale)
    F.save(fig, "particles", "Particle count", "timeseries.csv: particles.")


def geometry_names(ts):
    names = []
    for col in ts:
        m = re.fullmatch(r"(.+)_force_x_n", col)
        if m and all(f"{m.group(1)}_force_{a}_n" in ts for a in "yz"):
            names.append(m.group(1))
    return names


def safe_name(s):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", s)[:60] or "geometry"


def figure_geometry(F, ts, t, tunit, tscale, stages, g):
    f = np.stack([ts[f"{g}_force_{a}_n"] for a in "xyz"])
    if not np.any(np.nan_to_num(f) != 0.0):
        return False
    pcols = [f"{g}_position_{a}_m" for a in "xyz"]
    p = np.stack([ts[c] for c in pcols]) if all(c in ts for c in pcols) else None
    moving = p is not None and np.nanmax(np.nanmax(p, axis=1) - np.nanmin(p, axis=1)) > 0
    if moving:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8.0, 5.6), sharex=True)
        ax2.grid(True, alpha=0.3)
    else:
        fig, ax = plt.subplots(figsize=(8.0, 3.6))
    ax.grid(True, alpha=0.3)
    for i, a in enumerate("xyz"):
        ax.plot(t, f[i], label=f"F{a}", color=f"C{i}", lw=1.2)
    ax.axhline(0, color="0.2", lw=0.6)
    ax.set_ylabel("force on geometry (N)")
    ax.legend(loc="best", fontsize=8)
    mark_stages(ax, stages, tscale)
    cap = f"Force the particles exert on '{g}' (timeseries.csv: {g}_force_[xyz]_n)."
    if moving:
        for i, a in enumerate("xyz"):
            ax2.plot(t, p[i], label=a, color=f"C{i}", lw=1.2)
        ax2.set_ylabel("geometry position (m)")
        ax2.set_xlabel(f"time ({tunit})")
        ax2.legend(loc="best", fontsize=8)
        mark_stages(ax2, stages, tscale)
        cap += f" Lower panel: its position ({g}_position_[xyz]_m)."
    else:
        ax.set_xlabel(f"time ({tunit})")
    F.save(fig, "geometry_" + safe_name(g), f"Geometry '{g}'", cap)
    return True


def figure_side_view(F, d, summary):
    path, t_snap = last_particles_vtu(d)
    if path is None:
        return
    try:
        v = read_particles_vtu(path)
    except (ET.ParseError, ValueError, OSError) as e:
        warn(f"side view skipped: cannot read {os.path.relpath(path, d)}: {e}")
        return
    x = v["points"]
    n = x.shape[0]
    if n == 0:
        warn(f"side view skipped: {os.path.relpath(path, d)} has no particles")
        return
    r = v["radius_m"][:, 0] if "radius_m" in v else None
    if r is None:
        warn("side view: no radius_m array; particles drawn as points")
    vel = v.get("velocity_m_s")
    speed = np.linalg.norm(vel, axis=1) if vel is not None and vel.shape[1] == 3 else None

    order = np.argsort(x[:, 1])  # draw from low y to high y (the viewer looks along +y)
    fig, ax = plt.subplots(figsize=(7.0, 6.0))
    colour = speed[order] if speed is not None else None
    if r is not None:
        kw = dict(units="xy", offsets=x[order][:, [0, 2]], cmap="viridis", edgecolors="k", linewidths=0.2 if n <= 5000 else 0.0)
        try:
            ec = EllipseCollection(2 * r[order], 2 * r[order], np.zeros(n), offset_transform=ax.transData, **kw)
        except TypeError:  # matplotlib < 3.6
            ec = EllipseCollection(2 * r[order], 2 * r[order], np.zeros(n), transOffset=ax.transData, **kw)
        if colour is not None:
            ec.set_array(colour)
        else:
            ec.set_facecolor("C0")
        ax.add_collection(ec)
        mappable = ec
        pad = float(np.nanmax(r))
    else:
        mappable = ax.scatter(x[order, 0], x[order, 2], c=colour, s=4, cmap="viridis")
        pad = 0.0
    if colour is not None:
        cb = fig.colorbar(mappable, ax=ax, shrink=0.85)
        cb.set_label("particle speed |v| (m/s)")
    xmin, xmax = np.nanmin(x[:, 0]) - pad, np.nanmax(x[:, 0]) + pad
    zmin, zmax = np.nanmin(x[:, 2]) - pad, np.nanmax(x[:, 2]) + pad
    dom = (summary.get("inputs") or {}).get("domain") if isinstance(summary.get("inputs"), dict) else None
    drew_domain = False
    if isinstance(dom, dict):
        lo, hi = dom.get("min_m"), dom.get("max_m")
        if isinstance(lo, list) and isinstance(hi, list) and len(lo) == 3 and len(hi) == 3:
            try:
                lo, hi = [float(a) for a in lo], [float(a) for a in hi]
                ax.add_patch(plt.Rectangle((lo[0], lo[2]), hi[0] - lo[0], hi[2] - lo[2], fill=False,
                                           ls="--", lw=0.8, ec="0.4"))
                xmin, xmax = min(xmin, lo[0]), max(xmax, hi[0])
                zmin, zmax = min(zmin, lo[2]), max(zmax, hi[2])
                drew_domain = True
            except (TypeError, ValueError):
                pass
    mx, mz = 0.03 * (xmax - xmin or 1.0), 0.03 * (zmax - zmin or 1.0)
    ax.set_xlim(xmin - mx, xmax + mx)
    ax.set_ylim(zmin - mz, zmax + mz)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.ticklabel_format(style="sci", scilimits=(-2, 3))
    when = f" at t = {t_snap:.6g} s" if t_snap is not None and math.isfinite(t_snap) else ""
    cap = (f"Projection on the x–z plane of the {n} particles in {os.path.relpath(path, d)}{when}; circles have the "
           "particle radius (radius_m), colour is the speed from velocity_m_s.")
    if drew_domain:
        cap += " Dashed: the simulation domain (inputs.domain)."
    F.save(fig, "side_view", "Final state, side view", cap)


# ----------------------------------------------------------------------------------------------
# HTML

CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; max-width: 980px; margin: 1.5em auto;
       padding: 0 1em; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc;
       padding-bottom: 0.15em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.92em; }
th, td { border: 1px solid #d0d0d0; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; } td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.status { display: inline-block; padding: 0.1em 0.6em; border-radius: 0.3em; color: #fff; font-weight: bold; }
.ok { background: #2e7d32; } .bad { background: #c62828; } .other { background: #ef6c00; }
.meta { color: #555; font-size: 0.9em; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #e0e0e0; }
figcaption { font-size: 0.85em; color: #555; }
pre { background: #f7f7f7; border: 1px solid #e0e0e0; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
details summary { cursor: pointer; font-weight: bold; margin: 0.4em 0; }
.warn { background: #fff3e0; border: 1px solid #ffb74d; padding: 0.5em 0.8em; }
"""

# Top-level summary keys that have their own section; every other scalar goes to "Observables".
KNOWN_KEYS = {
    "tabor_version", "status", "scenario", "input_file", "inputs", "threads", "seed", "time_step_s",
    "rayleigh_time_step_s", "time_step_fraction_of_rayleigh", "steps", "simulated_time_s", "wall_time_s",
    "particle_steps_per_second", "stages", "final", "factories", "files", "restarted_from",
}


def kv_table(rows, header=("quantity", "value", "unit")):
    """rows: (label, value, unit) with value raw (formatted here)."""
    out = ["<table><tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>"]
    for label, value, unit in rows:
        txt = fmt_value(value)
        if txt is None:
            txt = json.dumps(value)
        out.append(f"<tr><td>{esc(label)}</td><td class='num'>{esc(txt)}</td><td>{esc(unit)}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def get(d, *keys):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def section_key_numbers(s):
    fin = s.get("final") if isinstance(s.get("final"), dict) else {}
    rows = []

    def add(label, value, unit=""):
        if value is not None:
            rows.append((label, value, unit))

    add("particles (final)", fin.get("particles"))
    add("time step", s.get("time_step_s"), "s")
    add("Rayleigh time step", s.get("rayleigh_time_step_s"), "s")
    add("time step / Rayleigh time step", s.get("time_step_fraction_of_rayleigh"), "–")
    add("steps", s.get("steps"))
    add("simulated time", s.get("simulated_time_s"), "s")
    add("wall time", s.get("wall_time_s"), "s")
    add("particle-steps per second", s.get("particle_steps_per_second"), "1/s")
    add("contacts per particle (final)", fin.get("contacts_per_particle"), "–")
    return "<h2>Key numbers</h2>\n" + kv_table(rows)


def section_stages(s):
    stages = s.get("stages")
    if not isinstance(stages, list) or not stages:
        return "<h2>Stages</h2>\n<p>No stage finished (summary.json has no stages).</p>"
    out = ["<h2>Stages</h2>", "<table><tr><th>#</th><th>name</th><th>end reason</th><th>start (s)</th>"
           "<th>end (s)</th><th>duration (s)</th><th>steps</th></tr>"]
    for i, st in enumerate(stages):
        if not isinstance(st, dict):
            continue
        t0, t1 = st.get("start_time_s"), st.get("end_time_s")
        dur = t1 - t0 if isinstance(t0, (int, float)) and isinstance(t1, (int, float)) else None
        out.append(f"<tr><td class='num'>{i + 1}</td><td>{esc(st.get('name', ''))}</td>"
                   f"<td>{esc(st.get('end_reason', ''))}</td><td class='num'>{esc(fmt_num(t0))}</td>"
                   f"<td class='num'>{esc(fmt_num(t1))}</td><td class='num'>{esc(fmt_num(dur))}</td>"
                   f"<td class='num'>{esc(fmt_num(st.get('steps')))}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def section_final(s):
    fin = s.get("final")
    if not isinstance(fin, dict):
        return ""
    rows = [(k, v, unit_of(k)) for k, v in fin.items() if fmt_value(v) is not None]
    out = ["<h2>Final state</h2>", kv_table(rows)]
    geos = fin.get("geometries")
    if isinstance(geos, dict) and geos:
        out.append("<table><tr><th>geometry</th><th>force (N)</th><th>position (m)</th><th>other</th></tr>")
        for g, gv in geos.items():
            gv = gv if isinstance(gv, dict) else {}
            other = "; ".join(f"{k} = {fmt_value(v)} {unit_of(k)}".strip() for k, v in gv.items()
                              if k not in ("force_n", "position_m") and fmt_value(v) is not None)
            out.append(f"<tr><td>{esc(g)}</td><td class='num'>{esc(fmt_value(gv.get('force_n')))}</td>"
                       f"<td class='num'>{esc(fmt_value(gv.get('position_m')))}</td><td>{esc(other)}</td></tr>")
        out.append("</table>")
    facs = s.get("factories")
    if isinstance(facs, dict) and facs:
        out.append("<table><tr><th>factory</th><th>particles created</th><th>mass created (kg)</th></tr>")
        for name, fv in facs.items():
            fv = fv if isinstance(fv, dict) else {}
            out.append(f"<tr><td>{esc(name)}</td><td class='num'>{esc(fmt_num(fv.get('created')))}</td>"
                       f"<td class='num'>{esc(fmt_num(fv.get('created_mass_kg')))}</td></tr>")
        out.append("</table>")
    return "\n".join(out)


def section_observables(s):
    rows = []
    for k, v in s.items():
        if k in KNOWN_KEYS:
            continue
        if isinstance(v, dict):
            rows.extend((kk, vv, unit_of(kk)) for kk, vv in flatten_scalars(v, k))
        elif fmt_value(v) is not None:
            rows.append((k, v, unit_of(k)))
    if not rows:
        return ""
    return ("<h2>Observables</h2>\n<p class='meta'>Every other scalar in summary.json (units from the key "
            "suffix).</p>\n" + kv_table(rows))


def section_other_json(d):
    out = []
    for name in sorted(os.listdir(d)):
        if not name.endswith(".json") or name == "summary.json":
            continue
        p = os.path.join(d, name)
        try:
            with open(p) as f:
                obj = json.load(f)
        except (OSError, ValueError) as e:
            warn(f"{name} unreadable: {e}")
            continue
        out.append(f"<h2>{esc(name)}</h2>")
        if isinstance(obj, dict):
            for key in ("status", "passed", "verdict"):
                if key in obj and fmt_value(obj[key]) is not None:
                    out.append(f"<p><b>{esc(key)}</b>: {esc(fmt_value(obj[key]))}</p>")
            rows = [(k, v, unit_of(k)) for k, v in flatten_scalars(obj)]
            if rows:
                out.append(kv_table(rows[:400]))
                if len(rows) > 400:
                    out.append(f"<p class='meta'>{len(rows) - 400} more values in the raw file below.</p>")
        out.append(f"<details><summary>{esc(name)} (raw)</summary><pre>{esc(json.dumps(obj, indent=2))}</pre></details>")
    return "\n".join(out)


def section_files(d, s):
    files = s.get("files")
    if not isinstance(files, dict) or not files:
        return ""
    items = []
    for k, v in files.items():
        exists = isinstance(v, str) and os.path.exists(os.path.join(d, v))
        link = f"<a href='{esc(v)}'>{esc(v)}</a>" if exists else f"{esc(v)} (missing)"
        items.append(f"<li>{esc(k)}: {link}</li>")
    return "<h2>Files</h2>\n<ul>" + "".join(items) + "</ul>"


def status_badge(status):
    cls = "ok" if status == "finished" else ("bad" if status in ("failed", "error") else "other")
    return f"<span class='status {cls}'>{esc(status)}</span>"


def write_html(d, s, F, ts_note):
    scen = s.get("scenario", "(unnamed)")
    parts = [f"<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
             f"<title>Tabor report: {esc(scen)}</title><style>{CSS}</style></head><body>"]
    parts.append(f"<h1>Tabor report: {esc(scen)}</h1>")
    meta = [f"status {status_badge(s.get('status', 'unknown'))}"]
    for label, key in (("input", "input_file"), ("tabor", "tabor_version"), ("threads", "threads"),
                       ("seed", "seed"), ("restarted from", "restarted_from")):
        v = s.get(key)
        if v not in (None, ""):
            meta.append(f"{label} <code>{esc(v)}</code>")
    parts.append("<p class='meta'>" + " &nbsp;·&nbsp; ".join(meta) + "</p>")
    parts.append(f"<p class='meta'>Run directory <code>{esc(os.path.abspath(d))}</code>; report rendered "
                 f"{esc(datetime.datetime.now().strftime('%Y-%m-%d %H:%M'))} from the files the run wrote.</p>")
    diag = os.path.join(d, "diagnosis.txt")
    if os.path.isfile(diag):
        with open(diag, errors="replace") as f:
            parts.append(f"<h2>Diagnosis</h2><pre>{esc(f.read())}</pre>")
    parts.append(section_key_numbers(s))
    parts.append(section_stages(s))
    parts.append("<h2>Figures</h2>")
    if ts_note:
        parts.append(f"<p>{esc(ts_note)}</p>")
    for title, rel, b64, cap in F.items:
        parts.append(f"<figure><img src='data:image/png;base64,{b64}' alt='{esc(title)}'>"
                     f"<figcaption><b>{esc(title)}.</b> {esc(cap)} (<a href='{esc(rel)}'>{esc(rel)}</a>)"
                     f"</figcaption></figure>")
    parts.append(section_final(s))
    parts.append(section_observables(s))
    parts.append(section_other_json(d))
    parts.append(section_files(d, s))
    if "inputs" in s:
        parts.append("<h2>Inputs</h2>\n<details><summary>inputs (the whole input as run, JSON)</summary>"
                     f"<pre>{esc(json.dumps(s['inputs'], indent=2, ensure_ascii=False))}</pre></details>")
    if WARNINGS:
        parts.append("<h2>Report warnings</h2><div class='warn'><ul>" +
                     "".join(f"<li>{esc(w)}</li>" for w in WARNINGS) + "</ul></div>")
    parts.append("</body></html>\n")
    tmp = os.path.join(d, "report.html.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(parts))
    os.replace(tmp, os.path.join(d, "report.html"))


# ----------------------------------------------------------------------------------------------


def run_figure(fn, *args):
    try:
        return fn(*args)
    except Exception as e:  # one bad figure must not cost the whole report
        plt.close("all")
        warn(f"figure {fn.__name__} failed: {type(e).__name__}: {e}")
        return None


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print("usage: render_report.py DIR   (DIR: output directory of `tabor run`)", file=sys.stderr)
        return 2
    d = argv[1]
    if not os.path.isdir(d):
        print(f"render_report: {d} is not a directory", file=sys.stderr)
        return 2
    sp = os.path.join(d, "summary.json")
    if not os.path.isfile(sp):
        msg = f"render_report: {sp} not found; expected the summary.json that `tabor run` writes on completion"
        if os.path.isfile(os.path.join(d, "diagnosis.txt")):
            msg += f" (the run seems to have failed: see {os.path.join(d, 'diagnosis.txt')})"
        print(msg, file=sys.stderr)
        return 2
    try:
        with open(sp, encoding="utf-8") as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        print(f"render_report: cannot read {sp}: {e}", file=sys.stderr)
        return 2
    if not isinstance(s, dict):
        print(f"render_report: {sp} is not a JSON object", file=sys.stderr)
        return 2

    F = Figures(d)
    stages = [st for st in s.get("stages", []) if isinstance(st, dict)] if isinstance(s.get("stages"), list) else []
    tsname = (s.get("files") or {}).get("timeseries", "timeseries.csv") if isinstance(s.get("files"), dict) else "timeseries.csv"
    tsp = os.path.join(d, tsname)
    ts_note = ""
    ts = {}
    if os.path.isfile(tsp):
        try:
            ts = read_timeseries(tsp)
        except (OSError, ValueError) as e:
            warn(f"{tsname} unreadable: {e}")
    else:
        ts_note = f"No {tsname} in the run directory: no time-series figures."
    if ts and "time_s" in ts and len(ts["time_s"]) > 0:
        tscale, tunit = time_scale(float(np.nanmax(ts["time_s"])) if np.isfinite(ts["time_s"]).any() else 0.0)
        t = ts["time_s"] * tscale
        if "kinetic_energy_j" in ts:
            run_figure(figure_kinetic_energy, F, ts, t, tunit, tscale, stages)
        if "max_speed_m_s" in ts:
            run_figure(figure_max_speed, F, ts, t, tunit, tscale, stages)
        if "pair_contacts" in ts or "wall_contacts" in ts:
            run_figure(figure_contacts, F, ts, t, tunit, tscale, stages)
        if "particles" in ts:
            p = ts["particles"][np.isfinite(ts["particles"])]
            if p.size and p.min() != p.max():
                run_figure(figure_particles, F, ts, t, tunit, tscale, stages)
        quiet = [g for g in geometry_names(ts) if run_figure(figure_geometry, F, ts, t, tunit, tscale, stages, g) is False]
        if quiet:
            ts_note = ("No force figure for geometries with zero force throughout: " + ", ".join(quiet) + ".")
    elif ts:
        ts_note = f"{tsname} has no data rows: no time-series figures."
    run_figure(figure_side_view, F, d, s)

    write_html(d, s, F, ts_note)
    print(f"render_report: wrote {os.path.join(d, 'report.html')} ({len(F.items)} figures in "
          f"{os.path.join(d, 'figures')})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
