#!/usr/bin/python3
"""Render OUT/calibration.html and OUT/figures/calibration_*.png from OUT/calibration.json (written by `tabor calibrate`).

Usage:  /usr/bin/python3 reports/render_calibration.py OUT      (`tabor calibrate` runs it at the end)

Draws only what calibration.json holds (the one derived quantity: mean and sd over seeds of the observed values):
  * header: campaign, version, the verdict in one sentence (joint non-implausible set empty or not; if empty, the pairs
    with an empty intersection and the minimum joint implausibility and where), runs and times, a loud warning when
    an emulator failed its leave-one-out validation; a table per observable; tables of pairs, waves and joint.best;
  * observables: each observable at the design points against p0, coloured by p1, mean ± sd over seeds, with the
    measurement band (value ± 2 sd, or the interval); non_implausible: the non-implausible samples of each observable
    and the joint ones in the (p0, p1) plane, design points by wave; matched_curves: every observable's matched curve
    in one (p0, p1) plane; loo: the leave-one-out standardised errors per observable with the ±2 lines.
With more than two parameters the plane figures show the first two only (and say so). The PNGs are also embedded in
calibration.html (base64). Needs Debian's python3, numpy, matplotlib. Exit 0: written; 2: OUT/calibration.json
missing, unreadable or malformed.
"""

import datetime
import math
import json
import os
import sys

from report_common import (CSS, Figures, cell, dct, esc, fail, fmt, grid_axes, interval_text, lst, measurement_text, num, plt,
                           run_figure, set_param_axis, setup, table, warnings_html, write_page)
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402

setup("calibration")
WAVE_MARKERS = "osD^vPX*"

def design_xy(J, params):
    """(wave, p0, p1) of every design point, read by parameter name."""
    out = []
    for d in map(dct, lst(J.get("design_points"))):
        pv = dct(d.get("parameters"))
        x, y = num(pv.get(params[0]["name"])), num(pv.get(params[1]["name"]))
        if x is not None and y is not None:
            out.append((d.get("wave", 0), x, y))
    return out

def mark_design(ax, pts, legend=True):
    for w in sorted({p[0] for p in pts}, key=str):
        k = w if isinstance(w, int) else 0
        ax.scatter([p[1] for p in pts if p[0] == w], [p[2] for p in pts if p[0] == w], s=30, facecolors="none",
                   marker=WAVE_MARKERS[k % len(WAVE_MARKERS)], edgecolors=f"C{(k + 3) % 10}", linewidths=1.1, zorder=4,
                   label=f"design, wave {w}" if legend else None)

def sample_xy(samples):
    """The (p0, p1) columns of a list of parameter rows, as an (n, 2) array."""
    a = [r[:2] for r in lst(samples) if isinstance(r, list) and len(r) >= 2 and None not in (num(r[0]), num(r[1]))]
    return np.array(a, dtype=float).reshape(-1, 2)

def measurement_band(ax, m):
    """Shade value ± 2 sd (lighter: ± 2 √(sd² + discrepancy²)), or the interval; returns a label."""
    m = dct(m)
    disc = num(m.get("discrepancy_sd")) or 0.0
    if "value" in m:
        v, sd = num(m.get("value")), num(m.get("sd")) or 0.0
        if v is None:
            return "no measured value"
        for half, alpha in ((2 * math.hypot(sd, disc), 0.10), (2 * sd, 0.25)):
            ax.axhspan(v - half, v + half, color="C2", alpha=alpha, lw=0, zorder=0)
        ax.axhline(v, color="C2", lw=1.2, zorder=1)
        return f"measured {fmt(v)}, sd {fmt(sd)}: band ± 2 sd" + (f" (lighter: with discrepancy {fmt(disc)})" if disc else "")
    lo, hi = num(m.get("lower")), num(m.get("upper"))
    finite = [b for b in (lo, hi) if b is not None]
    y0, y1 = min([ax.get_ylim()[0]] + finite), max([ax.get_ylim()[1]] + finite)  # keep the finite bounds in view
    y0, y1 = y0 - 0.05 * (y1 - y0 or 1.0), y1 + 0.05 * (y1 - y0 or 1.0)
    ax.axhspan(y0 if lo is None else lo, y1 if hi is None else hi, color="C2", alpha=0.25, lw=0, zorder=0)
    for b in finite:
        ax.axhline(b, color="C2", lw=1.2, zorder=1)
    ax.set_ylim(y0, y1)
    return interval_text(lo, hi)

def fig_observables(F, J, params, obs):
    p0, p1 = params[0], params[1] if len(params) > 1 else None
    norm = None
    if p1 is not None:
        lo, hi = num(p1.get("min")), num(p1.get("max"))
        ok = lo is not None and hi is not None and hi > lo
        norm = (LogNorm(lo, hi) if p1.get("scale") == "log" and lo > 0 else Normalize(lo, hi)) if ok else Normalize()
    fig, axes = grid_axes(len(obs))
    sc = None
    for ax, o in zip(axes, obs):
        pts, missing = [], []  # (p0, p1, mean, sd) of the points with a readout; p0 of those without
        for d in map(dct, lst(J.get("design_points"))):
            pv = dct(d.get("parameters"))
            x, c = num(pv.get(p0["name"])), num(pv.get(p1["name"])) if p1 else None
            seeds = [v for v in map(num, lst(dct(d.get("observed")).get(o["name"]))) if v is not None]
            if x is not None and seeds:
                pts.append((x, np.nan if c is None else c, np.mean(seeds), np.std(seeds, ddof=1) if len(seeds) > 1 else 0.0))
            elif x is not None:
                missing.append(x)
        if pts:
            x, c, m, sd = np.array(pts, dtype=float).T
            ax.errorbar(x, m, yerr=sd, fmt="none", ecolor="0.55", elinewidth=0.9, capsize=2, zorder=2)
            kw = dict(c=c, cmap="viridis", norm=norm) if norm is not None else dict(color="C0")
            sc = ax.scatter(x, m, s=28, edgecolors="k", linewidths=0.4, zorder=3, **kw)
        else:
            ax.text(0.5, 0.5, "no design point has a readout", transform=ax.transAxes, ha="center", color="0.4")
        set_param_axis(ax, p0, "x")
        label = measurement_band(ax, o.get("measurement"))
        if missing:
            ylim = ax.get_ylim()
            ax.scatter(missing, [0.02] * len(missing), marker="x", color="C3", s=22, transform=ax.get_xaxis_transform(),
                       zorder=4, clip_on=False, label=f"no readout ({len(missing)})")
            ax.set_ylim(ylim)
            ax.legend(fontsize=7, loc="best")
        tr = o.get("transform")
        ax.set_ylabel(str(o.get("readout", o["name"])) + (f" [{tr}]" if tr and tr != "identity" else ""), fontsize=9)
        ax.set_title(f"{o['name']}\n{label}", fontsize=8.5)
    if sc is not None and norm is not None:
        fig.colorbar(sc, ax=axes, shrink=0.85, pad=0.02).set_label(p1["name"] + (" (log)" if p1.get("scale") == "log" else ""))
    cap = (f"Each observable at the design points against {p0['name']} (mean over seeds; bars: sd over seeds)"
           + (f", coloured by {p1['name']}" if p1 else "") + ". Green: the measurement, value ± 2 sd (lighter: with the "
           "model discrepancy) or the interval. Red crosses at the bottom: design points without a readout.")
    if len(params) > 2:
        cap += f" {len(params)} parameters: only the first two are shown."
    F.save(fig, "observables", "Observables at the design points", cap)

def fig_nonimplausible(F, J, params, obs):
    joint = dct(J.get("joint"))
    panels = [(o["name"], o.get("non_implausible_samples"), o.get("non_implausible_fraction"), o.get("no_readout_fraction"))
              for o in obs]
    panels.append(("joint (all observables)", joint.get("non_implausible_samples"), joint.get("non_implausible_fraction"), None))
    fig, axes = grid_axes(len(panels))
    dp = design_xy(J, params)
    for i, (ax, (name, samples, frac, noread)) in enumerate(zip(axes, panels)):
        s = sample_xy(samples)
        if len(s):
            ax.scatter(s[:, 0], s[:, 1], s=7, color="k" if i == len(obs) else f"C{i % 10}", alpha=0.45, lw=0, zorder=2)
        else:
            ax.text(0.5, 0.5, "empty: no non-implausible sample", transform=ax.transAxes, ha="center", va="center",
                    color="C3", fontsize=10, fontweight="bold", zorder=5)
        mark_design(ax, dp, legend=(i == 0))
        set_param_axis(ax, params[0], "x")
        set_param_axis(ax, params[1], "y")
        title = f"{name}\nnon-implausible {fmt(num(frac))}" + (f", no readout {fmt(num(noread))}" if num(noread) else "")
        ax.set_title(title, fontsize=9, color="k" if len(s) else "C3")
    if dp:
        axes[0].legend(fontsize=7, loc="best")
    cap = (f"Candidates with implausibility ≤ {fmt(J.get('implausibility_cutoff', 3))} for each observable and jointly "
           f"(rule {J.get('joint_rule', '?')}), as listed in calibration.json (thinned to at most ~500 each); open markers: "
           "design points by wave. The fractions are of all the candidates.")
    if len(params) > 2:
        cap += f" {len(params)} parameters: the projection on the first two only."
    F.save(fig, "non_implausible", "Non-implausible regions", cap)

def fig_matched(F, J, params, obs):
    fig, ax = plt.subplots(figsize=(7.2, 5.6))
    ax.grid(True, alpha=0.3, which="both", lw=0.5)
    joint = dct(J.get("joint"))
    js = sample_xy(joint.get("non_implausible_samples"))
    if len(js):
        ax.scatter(js[:, 0], js[:, 1], s=10, color="0.8", lw=0, zorder=1, label="joint non-implausible")
    without = []
    for i, o in enumerate(obs):
        c = sample_xy(o.get("matched_curve"))  # points column by column: drawn as dots, not joined (branches)
        if len(c):
            ax.plot(c[:, 0], c[:, 1], ".", ms=3.5, color=f"C{i % 10}", zorder=3, label=str(o["name"]))
        else:
            without.append(str(o["name"]))
    if len(without) == len(obs):
        ax.text(0.5, 0.5, "calibration.json has no matched curve", transform=ax.transAxes, ha="center", color="C3")
    mark_design(ax, design_xy(J, params))
    a = sample_xy([[dct(joint.get("argmin")).get(q["name"]) for q in params[:2]]])
    if len(a):
        ax.scatter(a[:, 0], a[:, 1], marker="*", s=160, color="gold", edgecolors="k", zorder=5, label="min joint implausibility")
    set_param_axis(ax, params[0], "x")
    set_param_axis(ax, params[1], "y")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    cap = ("Where each observable's emulator mean equals its target (matched_curve; for an interval, its midpoint or its "
           "finite bound). Grey: the joint non-implausible samples; star: joint.argmin; open markers: design points by wave.")
    F.save(fig, "matched_curves", "Matched curves", cap + (" No matched curve for: " + ", ".join(without) + "." if without else ""))

def fig_loo(F, obs):
    fig, ax = plt.subplots(figsize=(max(5.0, 1.3 * len(obs) + 2.5), 3.8))
    ax.grid(True, axis="y", alpha=0.3)
    labels = []
    for i, o in enumerate(obs):
        loo = dct(o.get("loo"))
        e = np.array([v for v in map(num, lst(loo.get("standardised_errors"))) if v is not None])
        ok = loo.get("passed") is True
        if len(e):
            off, out = (np.linspace(-0.25, 0.25, len(e)) if len(e) > 1 else np.zeros(1)), np.abs(e) > 2
            ax.scatter(i + off[~out], e[~out], s=16, color="C0" if ok else "C3", zorder=3)
            ax.scatter(i + off[out], e[out], s=26, marker="x", color="C3", zorder=3)
        labels.append(f"{o['name']}\ncov {fmt(num(loo.get('coverage_2sigma')), 3)}" + ("" if ok else "\nFAILED"))
    for y in (-2, 2):
        ax.axhline(y, color="C3", ls="--", lw=1)
    ax.axhline(0, color="0.3", lw=0.7)
    ax.set_xticks(range(len(obs)))
    ax.set_xticklabels(labels, fontsize=8)
    for t, o in zip(ax.get_xticklabels(), obs):
        t.set_color("k" if dct(o.get("loo")).get("passed") is True else "C3")
    ax.set_xlim(-0.6, len(obs) - 0.4)
    ax.set_ylabel("LOO standardised error")
    F.save(fig, "loo", "Emulator leave-one-out validation",
           "Leave-one-out standardised errors (one per design point with a readout); dashed: ±2; crosses: |e| > 2; "
           "cov: the fraction within ±2. Red: an emulator that failed its validation.")


# ----------------------------------------------------------------------------------------------
# HTML

def params_text(pv, params):
    return ", ".join(f"{p['name']} = {fmt(num(dct(pv).get(p['name'])))}" for p in params)

def verdict(J, params, obs):
    joint = dct(J.get("joint"))
    rule, cut = J.get("joint_rule", "?"), fmt(J.get("implausibility_cutoff", 3))
    empty = joint["empty"] if isinstance(joint.get("empty"), bool) else not len(sample_xy(joint.get("non_implausible_samples")))
    if not empty:
        return "ok", (f"A joint non-implausible set exists: a fraction {fmt(num(joint.get('non_implausible_fraction')))} of the "
                      f"{fmt(J.get('candidates'))} candidates matches all {len(obs)} observables (implausibility ≤ {cut}, rule {rule}).")
    s = f"No parameter set matches every observable: the joint non-implausible set is empty (rule {rule}, cut-off {cut})."
    alone = [str(o["name"]) for o in obs if num(o.get("non_implausible_fraction")) == 0]
    if alone:
        s += " Empty on its own: " + ", ".join(alone) + "."
    zero = [" & ".join(map(str, lst(p.get("observables")))) for p in map(dct, lst(J.get("pairs")))
            if num(p.get("non_implausible_fraction")) == 0]
    if zero:
        s += " Pairs with an empty intersection: " + "; ".join(zero) + "."
    elif lst(J.get("pairs")) and not alone:
        s += " Every pair of observables intersects; only all of them together do not."
    mi = num(joint.get("min_implausibility"))
    return "bad", s + (f" The minimum joint implausibility is {fmt(mi, 3)}, at {params_text(joint.get('argmin'), params)}."
                       if mi is not None else " No candidate has a finite joint implausibility.")

def section_observables(obs, params):
    out = ["<h2>Observables</h2>"]
    for o in obs:
        loo, scatter = dct(o.get("loo")), o.get("seed_scatter_sd")
        reasons = "; ".join(f"{k}: {v}" for k, v in dct(o.get("no_readout_reasons")).items()) or "–"
        rows = [("preset / readout / transform", f"{o.get('preset', '?')} / {o.get('readout', '?')} / {o.get('transform', '?')}"),
                ("measurement", measurement_text(o.get("measurement"))), ("seeds", cell(o.get("seeds"))),
                ("seed scatter sd (pooled)", cell(scatter) if num(scatter) is not None else "not measured (no point with 2 seeds)"),
                ("design points with / without readout",
                 f"{fmt(o.get('design_points_with_readout'))} / {fmt(o.get('design_points_without_readout'))}"),
                ("why no readout (runs)", reasons), ("non-implausible fraction", cell(o.get("non_implausible_fraction"))),
                ("least implausibility, where", f"{cell(o.get('min_implausibility'), 3)} at {params_text(o.get('argmin'), params)}"
                 if o.get("argmin") else cell(o.get("min_implausibility"), 3)),
                ("no-readout fraction (ruled out)", cell(o.get("no_readout_fraction"))),
                ("LOO coverage (±2σ)", cell(loo.get("coverage_2sigma"), 3)), ("LOO max |e|", cell(loo.get("max_abs_standardised"), 3)),
                ("LOO rmse", cell(loo.get("rmse"))), ("LOO passed", loo.get("passed"))]
        out.append(f"<h3>{esc(o['name'])}</h3>" + table(["quantity", "value"], rows, [False] * 12 + [loo.get("passed") is not True]))
        if o.get("emulator") is not None:
            out.append(f"<details><summary>emulator</summary><pre>{esc(json.dumps(o['emulator'], indent=1))}</pre></details>")
    return "\n".join(out)

def section_tables(J, params, obs):
    out, pairs, waves = [], [dct(q) for q in lst(J.get("pairs"))], [dct(w) for w in lst(J.get("waves"))]
    if pairs:
        out.append("<h2>Pairs</h2><p>The least, over the candidates, of the larger of the pair's two implausibilities (each in "
                   "units of its combined standard deviation: measurement, discrepancy, emulator): above the cut-off, no "
                   "parameter set matches both.</p>" +
                   table(["observables", "non-implausible fraction for both", "least larger implausibility", "where"],
                         [(" & ".join(map(str, lst(q.get("observables")))), cell(q.get("non_implausible_fraction")),
                           cell(q.get("min_implausibility"), 3), params_text(q.get("argmin"), params) if q.get("argmin") else "")
                          for q in pairs], [num(q.get("non_implausible_fraction")) == 0 for q in pairs]))
    need = dct(J.get("discrepancy_needed"))
    if need:
        rows = [(q.get("name"), cell(q.get("sd")), cell(q.get("unit")), cell(q.get("in_units"), 3),
                 params_text(q.get("argmin"), params) if q.get("argmin") else "none: the others conflict without it")
                for q in map(dct, lst(need.get("per_observable")))]
        f = need.get("uniform_factor")
        out.append("<h2>Where the gap lies</h2><p>The least model discrepancy (standard deviation, in the observable's "
                   "units and in units of its uncertainty: the measurement's sd, or (upper − lower)/√12 for an interval) that "
                   "alone makes the joint set non-empty, every other observable as it is (0 where the joint set is not empty). "
                   + (f"A common discrepancy of {esc(fmt(num(f), 3))} uncertainty units on every observable makes it non-empty, at "
                      f"{esc(params_text(need.get('uniform_argmin'), params))}." if num(f) is not None else
                      "No common discrepancy factor makes it non-empty (some observable is ruled out everywhere).")
                   + "</p>" + table(["observable", "discrepancy sd needed", "unit", "in units", "where"], rows))
    out.append("<h2>Waves</h2>" + (table(["wave", "design points", "runs new", "runs cached", "joint non-implausible fraction",
                                          "emulators trusted"],
                                         [(w.get("wave"), w.get("design_points"), w.get("runs_new"), w.get("runs_cached"),
                                           cell(w.get("joint_non_implausible_fraction")), w.get("emulators_trusted")) for w in waves],
                                         [w.get("emulators_trusted") is not True for w in waves]) if waves else "<p>No waves listed.</p>"))
    best = [dct(b) for b in lst(dct(J.get("joint")).get("best"))]
    out.append("<h2>Best parameter sets</h2>")
    if not best:
        return "\n".join(out + ["<p>calibration.json lists no best parameter sets.</p>"])
    names = [str(o["name"]) for o in obs]
    head = ["#"] + [q["name"] for q in params] + ["joint I"] + [f"I {n}" for n in names] + [f"emulated {n}" for n in names]
    rows = []
    for i, b in enumerate(best):
        imp, em = dct(b.get("implausibility")), dct(b.get("emulated"))
        rows.append([i + 1] + [cell(dct(b.get("parameters")).get(q["name"])) for q in params] + [cell(b.get("joint_implausibility"), 3)]
                    + [cell(imp.get(n), 3) for n in names]
                    + [f"{fmt(num(dct(em.get(n)).get('mean')))} ± {fmt(num(dct(em.get(n)).get('sd')), 2)}" for n in names])
    out.append(f"<p class='meta'>The candidates with the lowest joint implausibility (rule {esc(J.get('joint_rule', '?'))}); "
               "I: implausibility; emulated: the emulator's mean ± sd.</p>" + table(head, rows))
    return "\n".join(out)

def write_html(d, J, F, params, obs, notes):
    name, runs = J.get("campaign", "(unnamed)"), dct(J.get("runs"))
    r = {k: esc(fmt(num(v) if isinstance(v, float) else v, 5)) for k, v in runs.items()}
    p = [f"<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>Tabor calibration: {esc(name)}</title>"
         f"<style>{CSS}</style></head><body><h1>Tabor calibration: {esc(name)}</h1>",
         f"<p class='meta'>campaign file <code>{esc(J.get('campaign_file', '?'))}</code> · Tabor <code>{esc(J.get('tabor_version', '?'))}"
         f"</code> · {esc(fmt(J.get('candidates')))} candidates · {len(lst(J.get('design_points')))} design points · rendered "
         f"{esc(datetime.datetime.now().strftime('%Y-%m-%d %H:%M'))} from {esc(os.path.abspath(os.path.join(d, 'calibration.json')))}</p>"]
    cls, text = verdict(J, params, obs)
    p.append(f"<p class='verdict {cls}'><b>Verdict.</b> {esc(text)}</p>")
    failed = [str(o["name"]) for o in obs if dct(o.get("loo")).get("passed") is not True]
    if J.get("emulators_trusted") is not True or failed:
        p.append("<p class='loud'>THE EMULATORS DID NOT PASS THEIR LEAVE-ONE-OUT VALIDATION" + (f" ({esc(', '.join(failed))})" if failed
                 else "") + ": the implausibilities, the non-implausible sets and the verdict above rest on emulators that are not "
                 "to be trusted.</p>")
    else:
        p.append("<p>Every emulator passed its leave-one-out validation.</p>")
    g = lambda k: r.get(k, "?")  # noqa: E731
    p.append(f"<p>Runs: {g('distinct')} distinct ({g('finished')} finished, {g('failed')} failed). This invocation ran "
             f"{g('ran_by_this_invocation')} and reused {g('reused_from_cache')} from the cache, {g('jobs')} at a time: run wall time "
             f"{g('run_wall_time_s_this_invocation')} s, run CPU time {g('run_cpu_time_s_this_invocation')} s; the whole invocation "
             f"{esc(fmt(num(J.get('wall_time_s_this_invocation')), 5))} s. Cache <code>{esc(J.get('cache_dir', '?'))}</code>.</p>"
             if runs else "<p>calibration.json lists no runs.</p>")
    about = [str(n) for n in lst(J.get("notes"))]
    if about:
        p.append("<h2>About this campaign</h2>" + "".join(f"<p>{esc(n)}</p>" for n in about))
    p.append("<h2>Parameters</h2>" + table(["#", "name", "min", "max", "scale"], [(i, q["name"], cell(q.get("min")), cell(q.get("max")),
                                                                                  q.get("scale", "?")) for i, q in enumerate(params)]))
    p.append(section_observables(obs, params))
    p.append("<h2>Figures</h2>" + "".join(f"<p>{esc(n)}</p>" for n in notes))
    p.append(F.all_html())
    p.append(section_tables(J, params, obs))
    p.append(warnings_html())
    p.append("</body></html>\n")
    write_page(d, "calibration.html", p)


# ----------------------------------------------------------------------------------------------

def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        return fail("usage: render_calibration.py OUT_DIR   (OUT_DIR: the output directory of `tabor calibrate`)")
    d = argv[1]
    path = os.path.join(d, "calibration.json")
    if not os.path.isfile(path):
        return fail(f"{path} not found; expected the calibration.json that `tabor calibrate` writes into OUT_DIR")
    try:
        with open(path, encoding="utf-8") as f:
            J = json.load(f)
    except (OSError, ValueError) as e:
        return fail(f"cannot read {path}: {e}")
    named = lambda x: isinstance(x, list) and x and all(isinstance(e, dict) and isinstance(e.get("name"), str) for e in x)  # noqa: E731
    for key, ok in (("parameters", named), ("observables", named), ("joint", lambda x: isinstance(x, dict))):
        if not isinstance(J, dict) or not ok(J.get(key)):
            return fail(f"{path}: '{key}' missing or malformed (parameters and observables: non-empty lists of objects with a "
                        "'name'; joint: an object)" if isinstance(J, dict) else f"{path} is not a JSON object")
    params, obs = J["parameters"], J["observables"]

    F = Figures(d)
    notes = []
    if len(params) > 2:
        notes.append(f"The campaign has {len(params)} parameters: the plane figures show the first two ({params[0]['name']}, "
                     f"{params[1]['name']}) only, and there are no matched curves (they are written for two parameters only).")
    elif len(params) == 1:
        notes.append("One parameter: no figures in a parameter plane.")
    run_figure(fig_observables, F, J, params, obs)
    if len(params) >= 2:
        run_figure(fig_nonimplausible, F, J, params, obs)
    if len(params) == 2:
        run_figure(fig_matched, F, J, params, obs)
    run_figure(fig_loo, F, obs)
    write_html(d, J, F, params, obs, notes)
    print(f"render_calibration: wrote {os.path.join(d, 'calibration.html')} ({len(F.items)} figures in "
          f"{os.path.join(d, 'figures')})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
