#!/usr/bin/env python3
"""Render OUT/verification.html from OUT/verification.json and OUT/curves/*.csv (written by
`tabor verify`). Draws only what the harness wrote: no physics is recomputed here.

Usage: /usr/bin/python3 reports/render_verification.py OUT
"""
import base64
import csv
import html
import io
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_curve(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    cols = list(zip(*[[float(v) for v in r] for r in data])) if data else [[] for _ in header]
    return header, cols


def figure_png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def plot_case_curves(out_dir, curves):
    """One figure per curve; reference curves named *_reference are overlaid on their DEM curve."""
    by_name = {(c["case"], c["name"]): c for c in curves}
    figures = []
    for c in curves:
        if c["name"].endswith("_reference"):
            continue
        header, cols = read_curve(os.path.join(out_dir, c["file"]))
        fig, ax = plt.subplots(figsize=(6.4, 3.8))
        x = cols[0]
        for label, y in zip(header[1:], cols[1:]):
            style = "o-" if len(x) < 40 else "-"
            ax.plot(x, y, style, ms=3, lw=1.2, label=label)
        ref = by_name.get((c["case"], c["name"] + "_reference"))
        if ref:
            rh, rc = read_curve(os.path.join(out_dir, ref["file"]))
            ax.plot(rc[0], rc[1], "k--", lw=1.0, label=rh[1])
        if c.get("log_x"):
            ax.set_xscale("log")
        if c.get("log_y"):
            ax.set_yscale("log")
        ax.set_xlabel(c["x_label"])
        ax.set_ylabel(c["y_label"])
        ax.set_title(f'{c["case"]}: {c["name"].replace("_", " ")}', fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        figures.append((c["case"], figure_png(fig)))
    return figures


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    path = os.path.join(out_dir, "verification.json")
    if not os.path.exists(path):
        print(f"render_verification: {path} not found (run `tabor verify --out {out_dir}` first)", file=sys.stderr)
        return 2
    with open(path) as f:
        j = json.load(f)
    s = j["summary"]
    figures = plot_case_curves(out_dir, j.get("curves", []))
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>Tabor verification</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
        "table{border-collapse:collapse;font-size:13px;margin:0.5em 0 1.5em}"
        "td,th{border:1px solid #ccc;padding:3px 6px;text-align:right}th{background:#f0f0f0}"
        "td.l{text-align:left}.fail{background:#fdd}.pass{background:#efe}"
        "img{max-width:48%;margin:4px}h2{border-bottom:1px solid #ddd}</style></head><body>",
        f"<h1>Tabor verification report</h1><p>Tabor {html.escape(str(j.get('tabor_version', '')))}"
        f"{' (quick set)' if j.get('quick') else ''}: <b>{s['checks']} checks, {s['passed']} passed, "
        f"<span style='color:{'#b00' if s['failed'] else '#070'}'>{s['failed']} failed</span></b>.</p>",
        "<p>Each check compares a quantity computed by the DEM engine (single contacts through the real "
        "force loop and integrator) with an independent reference; the tolerance is on the relative "
        "error (or on the scale named in the note) at the stated fraction of the Rayleigh time step.</p>",
        "<h2>Cases</h2><table><tr><th>case</th><th>description</th><th>checks</th><th>failed</th><th>wall time (s)</th></tr>",
    ]
    for c in j["cases"]:
        cls = "fail" if c["failed"] else "pass"
        parts.append(
            f"<tr class='{cls}'><td class='l'>{html.escape(c['name'])}</td><td class='l'>{html.escape(c['description'])}</td>"
            f"<td>{c['checks']}</td><td>{c['failed']}</td><td>{c['wall_time_s']:.1f}</td></tr>"
        )
    parts.append("</table>")
    for c in j["cases"]:
        parts.append(f"<h2>{html.escape(c['name'])}</h2><p>{html.escape(c['description'])}</p>")
        parts.append(
            "<table><tr><th>quantity</th><th>DEM</th><th>reference</th><th>rel. error</th><th>tolerance</th>"
            "<th>Δt / Δt<sub>R</sub></th><th>reference source</th><th>note</th></tr>"
        )
        for k in j["checks"]:
            if k["case"] != c["name"]:
                continue
            cls = "pass" if k["passed"] else "fail"
            parts.append(
                f"<tr class='{cls}'><td class='l'>{html.escape(k['quantity'])}</td><td>{k['value']:.6g}</td>"
                f"<td>{k['reference']:.6g}</td><td>{k['rel_error']:.2e}</td><td>{k['tolerance']:.2e}</td>"
                f"<td>{k['timestep_fraction']:.3g}</td><td class='l'>{html.escape(k['reference_source'])}</td>"
                f"<td class='l'>{html.escape(k.get('note', ''))}</td></tr>"
            )
        parts.append("</table>")
        findings = c.get("findings") or {}
        if findings:
            parts.append(
                "<details><summary>findings (orders of convergence, errors by time-step fraction)</summary><pre>"
                + html.escape(json.dumps(findings, indent=1))
                + "</pre></details>"
            )
        for case, png in figures:
            if case == c["name"]:
                parts.append(f"<img src='data:image/png;base64,{png}'>")
    parts.append("</body></html>")
    with open(os.path.join(out_dir, "verification.html.tmp"), "w") as f:
        f.write("\n".join(parts))
    os.replace(os.path.join(out_dir, "verification.html.tmp"), os.path.join(out_dir, "verification.html"))
    print(f"render_verification: wrote {os.path.join(out_dir, 'verification.html')} ({len(figures)} figures)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
