#!/usr/bin/python3
"""Render OUT/diagnosis.html and OUT/figures/diagnosis_*.png from OUT/diagnosis.json (written by `tabor diagnose`).

Usage:  /usr/bin/python3 reports/render_diagnosis.py OUT      (`tabor diagnose` runs it at the end)

Draws only what diagnosis.json holds, in the order a powder technologist reads it: the verdict (a gap or not: the base
model's least joint implausibility and where, the conflicting pairs, the effects needed, the top-ranked effect) and the
campaign notes; where the gap lies (the pairs of observables, the model discrepancy each would need alone and the
common factor, the standardised residuals at the least conflict by regime); which effect (the ranking table, the effects
that failed, the criterion); the costs (runs, failed runs, CPU time, design points per model and in all); the warnings.
Figures: ranking: each effect's score gain with ±2 standard errors and the threshold, needed ones green; misfit: the least joint
implausibility before and after each effect, with the cut-off; heldout: per observable the measurement band and each
model's prediction of it from the other observables (mean ± 2 sd); matched_curves: per model (base, top 3 effects with a
curve) each observable's matched curve in the plane of its first two parameters (extra ones held at the least misfit),
star at the argmin; with a single parameter the base model has none (said so).
The PNGs are also embedded in diagnosis.html (base64). Needs Debian's python3, numpy, matplotlib. Exit 0: written;
2: OUT/diagnosis.json missing, unreadable or malformed.
"""

import datetime
import math
import json
import os
import sys

from report_common import (CSS, Figures, N, cell, dct, esc, fail, fmt, grid_axes, lst, measurement_text, num, plt,
                           run_figure, set_param_axis, setup, table, warn, warnings_html, write_page)
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

setup("diagnosis")

def values_text(pv):
    pv = dct(pv)
    return ", ".join(f"{k} = {fmt(num(v))}" for k, v in pv.items()) if pv else "–"

def heldout_of(m, name):
    return next((dct(q) for q in lst(dct(m).get("heldout_prediction")) if dct(q).get("observable") == name), {})

def conflicting(p, cut):
    mi = num(dct(p).get("min_implausibility"))
    return mi is None or mi > cut

def model_params(params, model):
    """The parameters of a model: the campaign's, then the effect's extra ones."""
    return list(params) + [p for p in map(dct, lst(dct(model).get("extra_parameters"))) if isinstance(p.get("name"), str)]


# ----------------------------------------------------------------------------------------------
# Figures

def fig_ranking(F, effects, threshold):
    fig, ax = plt.subplots(figsize=(7.5, 1.2 + 0.45 * len(effects)))
    ax.grid(True, axis="x", alpha=0.3)
    y = np.arange(len(effects))[::-1]  # the top-ranked effect at the top
    for yi, e in zip(y, effects):
        g, se = num(e.get("score_gain")), num(e.get("score_gain_se"))
        if g is None:
            ax.text(0, yi, "  no finite score gain", va="center", fontsize=8, color="C3")
            continue
        ax.barh(yi, g, color="C2" if e.get("needed") is True else "C0", height=0.6, zorder=2)
        if se is not None:
            ax.errorbar(g, yi, xerr=2 * se, fmt="none", ecolor="k", capsize=3, lw=1, zorder=3)
    ax.axvline(0, color="0.2", lw=1)
    if threshold is not None:
        ax.axvline(threshold, color="C2", lw=1, ls="--", zorder=1)
    ax.set_yticks(y)
    ax.set_yticklabels([f"{e.get('rank', '?')}. {e['name']}" for e in effects], fontsize=9)
    ax.set_xlabel("score gain: elpd_loo(effect) − elpd_loo(base)")
    ax.legend(handles=[Patch(color="C2", label="needed"), Patch(color="C0", label="not needed")], fontsize=8, loc="best")
    F.save(fig, "ranking", "Ranking of the effects",
           "The gain in the leave-one-observable-out score over the base model (the log pseudo-Bayes factor, nats); bars: "
           "±2 standard errors over the per-observable gains (how evenly the gain is spread; not the rule). Dashed: the "
           "threshold an effect's gain must exceed to help" + (f" ({fmt(threshold, 3)} nats)" if threshold is not None else "") +
           ". Green: needed (the base model has a gap, the gain exceeds the threshold and the effect's model closes the gap).")

def fig_misfit(F, effects, cutoff):
    fig, ax = plt.subplots(figsize=(max(5.5, 1.0 * len(effects) + 2.5), 4.0))
    ax.grid(True, axis="y", alpha=0.3, which="both")
    x, w = np.arange(len(effects)), 0.38
    vals = [cutoff] + [v for e in effects for v in (num(e.get("misfit_before")), num(e.get("misfit_after"))) if v is not None]
    log = min(vals) > 0 and max(vals) / min(vals) > 30
    for i, e in enumerate(effects):
        for off, key, col, lab in ((-w / 2, "misfit_before", "0.6", "base"), (w / 2, "misfit_after", "C1", "with the effect")):
            v = num(e.get(key))
            if v is None:
                ax.text(i + off, 0.02, "–", transform=ax.get_xaxis_transform(), ha="center", color="C3", fontsize=11)
            else:
                ax.bar(i + off, v, width=w, color=col, label=lab if i == 0 else None, zorder=2)
    ax.axhline(cutoff, color="C3", ls="--", lw=1.2, label=f"cut-off {fmt(cutoff)}", zorder=3)
    ax.set_yscale("log" if log else "linear")
    ax.set_xticks(x)
    ax.set_xticklabels([f"{e['name']}\nshrink {fmt(num(e.get('shrink_fraction')), 2)}" for e in effects], fontsize=8,
                       rotation=20 if len(effects) > 3 else 0, ha="right" if len(effects) > 3 else "center", rotation_mode="anchor")
    ax.set_ylabel("least joint implausibility" + (" (log)" if log else ""))
    ax.legend(fontsize=8, loc="best")
    F.save(fig, "misfit", "How far each effect shrinks the misfit",
           "The least joint implausibility over the candidates, of the base model (grey) and with each effect (orange); "
           "below the dashed cut-off the model matches every observable jointly. –: no finite value.")

def fig_heldout(F, obs, models):
    fig, axes = grid_axes(len(obs), w=4.6, h=3.8)
    for ax, o in zip(axes, obs):
        for i, (mname, m) in enumerate(models):
            h = heldout_of(m, o["name"])
            mu, sd = num(h.get("mean")), num(h.get("sd")) or 0.0
            if mu is None:
                ax.text(i, 0.03, "–", transform=ax.get_xaxis_transform(), ha="center", color="C3", fontsize=11)
                continue
            ax.errorbar(i, mu, yerr=2 * sd, fmt="o", ms=6, color="0.25" if i == 0 else f"C{i % 10}", capsize=3, zorder=3)
        m = dct(o.get("measurement"))
        if "value" in m and num(m.get("value")) is not None:
            v, sd, disc = num(m["value"]), num(m.get("sd")) or 0.0, num(m.get("discrepancy_sd")) or 0.0
            for half, alpha in ((2 * math.hypot(sd, disc), 0.10), (2 * sd, 0.25)):
                ax.axhspan(v - half, v + half, color="C2", alpha=alpha, lw=0, zorder=0)
            ax.axhline(v, color="C2", lw=1.2, zorder=1)
        else:
            lo, hi = num(m.get("lower")), num(m.get("upper"))
            fin = [b for b in (lo, hi) if b is not None]  # an open side reaches the edge of the panel
            y0, y1 = min([ax.get_ylim()[0]] + fin), max([ax.get_ylim()[1]] + fin)
            ax.axhspan(y0 if lo is None else lo, y1 if hi is None else hi, color="C2", alpha=0.25, lw=0, zorder=0)
            for b in fin:
                ax.axhline(b, color="C2", lw=1.2, zorder=1)
        ax.set_xticks(range(len(models)))
        ax.set_xticklabels([n for n, _ in models], rotation=30, ha="right", rotation_mode="anchor", fontsize=8)
        ax.set_xlim(-0.6, len(models) - 0.4)
        ax.set_title(f"{o['name']} ({o.get('regime', '?')})\nmeasured: {measurement_text(m)}", fontsize=8.5)
    F.save(fig, "heldout", "Held-out predictions",
           "Each observable predicted from all the others (mean ± 2 sd of the emulated value under the others' likelihood), "
           "by the base model and each effect. Green: the measurement, value ± 2 sd (lighter: with the model discrepancy) "
           "or the interval. –: no prediction.")

def fig_matched(F, params, obs, models):
    """One panel for the base model and each of the top 3 effects with a curve; returns the names without curves and
    those with curves left out."""
    panels, without = [], []
    for mname, m in models:
        mp = model_params(params, m)
        curves = dct(dct(m).get("matched_curves"))
        pts = {o["name"]: np.array([r[:2] for r in lst(curves.get(o["name"])) if isinstance(r, list) and len(r) >= 2
                                    and None not in (num(r[0]), num(r[1]))], dtype=float).reshape(-1, 2) for o in obs}
        if len(mp) < 2 or not any(len(a) for a in pts.values()):
            without.append(mname)
        else:
            panels.append((mname, m, mp[:2], pts))
    left_out = [q[0] for q in panels[(1 if panels and panels[0][1] is models[0][1] else 0) + 3:]]
    panels = panels[:len(panels) - len(left_out)]
    if not panels:
        return without, left_out
    fig, axes = grid_axes(len(panels), w=4.8, h=4.1)
    for k, (ax, (mname, m, (p0, p1), pts)) in enumerate(zip(axes, panels)):
        lab = lambda t: t if k == 0 else None  # noqa: E731  (the first panel's legend names every observable)
        for i, o in enumerate(obs):
            a = pts[o["name"]]
            ax.plot(a[:, 0], a[:, 1], ".", ms=3 if len(a) > 40 else 6, color=f"C{i % 10}", zorder=3, label=lab(o["name"]))
        am = dct(dct(m).get("argmin"))
        x, y = num(am.get(p0["name"])), num(am.get(p1["name"]))
        if x is not None and y is not None:
            ax.scatter([x], [y], marker="*", s=170, color="gold", edgecolors="k", zorder=5, label=lab("least joint misfit"))
        set_param_axis(ax, p0, "x")
        set_param_axis(ax, p1, "y")
        held = [f"{q['name']} = {fmt(num(q.get('at_least_misfit')), 3)}" for q in model_params(params, m)[2:]]
        ax.set_title(mname + (f"\n(held: {', '.join(held)})" if held else ""), fontsize=8.5)
    axes[0].legend(fontsize=7, loc="best")
    cap = ("Where each observable's emulator mean equals its measurement (for an interval, its midpoint or its finite bound), "
           "drawn as dots, in the plane of each model's first two parameters; further parameters held at the least joint "
           "misfit. Star: the least joint misfit. Where the curves cross, one parameter set matches both observables.")
    F.save(fig, "matched_curves", "Matched curves", cap + (" No curve for: " + ", ".join(without) + "." if without else ""))
    return without, left_out


# ----------------------------------------------------------------------------------------------
# HTML

def pair_name(p):
    return " & ".join(map(str, lst(dct(p).get("observables"))))

def verdict(J, W, effects):
    V, cut = dct(J.get("verdict")), fmt(num(W.get("cutoff")) or 3.0)
    gap = W.get("gap") if isinstance(W.get("gap"), bool) else V.get("gap") is True
    mi = num(W.get("misfit")) if num(W.get("misfit")) is not None else num(dct(J.get("base")).get("misfit"))
    top = next((e for e in effects if e["name"] == V.get("top")), effects[0] if effects else None)
    top_text = (f" Top-ranked effect: {top['name']} (score gain {fmt(num(top.get('score_gain')), 3)} ± "
                f"{fmt(num(top.get('score_gain_se')), 2)})." if top else " No effect was evaluated.")
    if not gap:
        return "ok", (f"No significant gap: the base model matches every observable jointly (least joint implausibility "
                      f"{fmt(mi, 3)} ≤ {cut})." + (f" The top-ranked effect, {top['name']}, is not needed." if top else ""))
    s = ("A gap: no base-model parameter set matches every observable (least joint implausibility "
         + (f"{fmt(mi, 3)} at {values_text(W.get('least_conflict'))})." if mi is not None else "not finite anywhere)."))
    conf = lst(W.get("conflicting_pairs"))
    s += (" Conflicting pairs: " + "; ".join(f"{pair_name(p)} (least implausibility "
                                             f"{fmt(num(dct(p).get('min_implausibility')), 3)})" for p in conf) + "."
          if conf else " No pair of observables conflicts on its own: only all of them together do not match.")
    need = [str(n) for n in lst(V.get("needed"))]
    unconf = {str(n) for n in lst(V.get("needed_unconfirmed"))}
    s += f" Effects needed: {', '.join(need)}." if need else " No candidate effect is needed by the criterion."
    if unconf:
        s += (f" Not confirmed: {', '.join(sorted(unconf))}, whose match lies where an emulator is less sure than the "
              "measurement (a refocusing wave there tests it).")
    return "bad", s + top_text

def section_where(W):
    cut = num(W.get("cutoff")) or 3.0
    conf = {pair_name(p) for p in lst(W.get("conflicting_pairs"))}
    pairs = [dct(p) for p in lst(W.get("pairs"))]
    out = ["<h2>Where the gap lies</h2>"]
    if pairs:
        out.append(f"<h3>Pairs of observables</h3><p>The least, over the candidates, of the larger of the pair's two "
                   f"implausibilities: above {esc(fmt(cut))} (red), no parameter set matches both.</p>" +
                   table(["observables", "least larger implausibility", "where", "non-implausible fraction for both"],
                         [(pair_name(p), cell(p.get("min_implausibility"), 3), values_text(p.get("argmin")),
                           cell(p.get("non_implausible_fraction"))) for p in pairs],
                         [pair_name(p) in conf or conflicting(p, cut) for p in pairs]))
    need = dct(W.get("discrepancy_needed"))
    if need:
        f = num(need.get("uniform_factor"))
        out.append("<h3>Model discrepancy needed</h3><p>The least model discrepancy (sd, in the observable's units and in "
                   "units of its uncertainty) that alone makes the joint set non-empty, every other observable as it is. "
                   + ("None is needed: the joint set is not empty." if f == 0 else
                      f"A common discrepancy of {esc(fmt(f, 3))} uncertainty units on every observable would suffice, at "
                      f"{esc(values_text(need.get('uniform_argmin')))}." if f is not None else
                      "No common discrepancy factor suffices (an observable is ruled out everywhere).") + "</p>" +
                   table(["observable", "discrepancy sd needed", "unit", "in units", "current sd", "where"],
                         [(q.get("name"), cell(q.get("sd")), cell(q.get("unit")), cell(q.get("in_units"), 3),
                           cell(q.get("current_sd")), values_text(q.get("argmin")) if q.get("argmin") else "none: the others "
                           "conflict without it")
                          for q in map(dct, lst(need.get("per_observable")))]))
    res, worst = dct(W.get("residuals_at_least_conflict")), W.get("largest_residual_regime")
    regimes = [dct(r) for r in lst(W.get("regimes"))]
    if regimes:
        def rtext(n):
            r = dct(res.get(n))
            return f"{n}: " + ("ruled out (no readout)" if r.get("ruled_out") is True else fmt(num(r.get("standardised_residual")), 3))
        out.append(f"<h3>Residuals at the least conflict, by regime</h3><p>The standardised residual (measurement − emulated "
                   f"mean, over the combined sd; 0 inside an interval) of each observable at "
                   f"{esc(values_text(W.get('least_conflict')))}. "
                   f"The largest is in the regime <b>{esc(fmt(worst))}</b> (red).</p>" +
                   table(["regime", "observables: residual", "largest |residual|"],
                         [(r.get("regime"), "; ".join(rtext(n) for n in lst(r.get("observables"))),
                           cell(r.get("max_abs_residual"), 3) if num(r.get("max_abs_residual")) is not None else
                           ("ruled out" if any(dct(res.get(n)).get("ruled_out") for n in lst(r.get("observables"))) else "–"))
                          for r in regimes], [r.get("regime") == worst for r in regimes]))
    return "\n".join(out)

def section_effects(J, F, effects):
    out = ["<h2>Which effect</h2>"]
    if effects:
        extra = lambda e: "; ".join(f"{q.get('name')} ∈ [{fmt(num(q.get('min')))}, {fmt(num(q.get('max')))}]"  # noqa: E731
                                    f"{' (log)' if q.get('scale') == 'log' else ''}, at least misfit "
                                    f"{fmt(num(q.get('at_least_misfit')))}" for q in map(dct, lst(e.get("extra_parameters")))) or "–"
        out.append(table(["rank", "effect", "category", "description", "score gain ± se", "misfit before → after", "shrink",
                          "gap closed", "penalty p_loo", "elpd_loo", "needed", "unsure at the match", "best run (no emulator)",
                          "emulators trusted", "extra parameters"],
                         [(e.get("rank"), e["name"], e.get("category"), e.get("description"),
                           N(f"{fmt(num(e.get('score_gain')), 3)} ± {fmt(num(e.get('score_gain_se')), 2)}"),
                           N(f"{fmt(num(e.get('misfit_before')), 4)} → {fmt(num(e.get('misfit_after')), 4)}"),
                           cell(e.get("shrink_fraction"), 2), e.get("gap_closed"), cell(e.get("penalty"), 3),
                           cell(e.get("elpd_loo"), 4), e.get("needed"), ", ".join(map(str, lst(e.get("unsure_at_argmin")))) or "–",
                           cell(dct(e.get("run_match")).get("least_joint_implausibility"), 3) if dct(e.get("run_match")) else "–",
                           e.get("emulators_trusted"), extra(e)) for e in effects],
                         [e.get("emulators_trusted") is False for e in effects]))
        out.append("<p class='meta'>Red rows: an effect whose emulators failed their leave-one-out validation. "
                   "Best run: the least joint implausibility of the design points' own readouts (seed means, no "
                   "emulator; a point without a readout is ruled out for it). A misfit within the cut-off whose best "
                   "run is far outside it was emulated between runs, not run.</p>")
    else:
        out.append("<p>No effect was evaluated.</p>")
    failed = [dct(f) for f in lst(J.get("effects_failed"))]
    if failed:
        out.append("<h3>Effects that could not be evaluated</h3>"
                   + table(["effect", "reason"], [(f.get("name"), f.get("reason")) for f in failed], [True] * len(failed)))
    skipped = [dct(f) for f in lst(J.get("effects_skipped"))]
    if skipped:
        out.append("<h3>Effects not run yet</h3><p class='meta'>Their runs are not all in the run cache "
                   "(tabor diagnose --cached-only skips them; without it they are run and resume from the cache).</p>"
                   + table(["effect", "reason"], [(f.get("name"), f.get("reason")) for f in skipped], [False] * len(skipped)))
    crit = dct(J.get("criterion"))
    if crit:
        out.append("<div class='box'><p><b>Criterion.</b></p>" + "".join(f"<p><b>{esc(k)}</b>: {esc(v)}</p>"
                                                                        for k, v in crit.items()) + "</div>")
    return "\n".join(out + [F.html("ranking")])

def section_heldout(obs, models):
    rows, bad = [], []
    for o in obs:
        for mname, m in models:
            h = heldout_of(m, o["name"])
            e = num(h.get("standardised_error"))
            rows.append((o["name"], mname, measurement_text(h.get("measurement", o.get("measurement"))), cell(h.get("mean")),
                         cell(h.get("sd"), 3), cell(e, 3), cell(h.get("lpd_loo"), 3), cell(h.get("lpd_in"), 3)))
            bad.append(e is None or abs(e) > 2)
    head = ["observable", "model", "measurement", "predicted mean", "sd", "standardised error", "lpd_loo", "lpd_in"]
    return table(head, rows, bad) + "<p class='meta'>Red: |standardised error| &gt; 2 or no prediction.</p>"

def section_costs(J, models):
    rows, tot = [], {k: 0 for k in ("runs", "failed_runs", "run_cpu_time_s", "design_points")}
    for mname, m in models:
        tot.update({k: v + (num(m.get(k)) or 0) for k, v in tot.items()})
        c = num(m.get("run_cpu_time_s"))
        wr, wp = m.get("waves_run"), m.get("waves_planned")
        waves = "" if wr is None else (f"{wr} of {wp}" + (" (the rest not run yet)" if dct(m.get("waves_not_run")) else ""))
        rows.append((mname, m.get("runs"), m.get("failed_runs"), cell(c, 5), cell(c / 3600 if c is not None else None, 4),
                     cell(m.get("run_wall_time_s"), 5), m.get("design_points"), waves, cell(m.get("wall_time_s_this_invocation"), 5)))
    cpu = tot["run_cpu_time_s"]
    rows.append(("total", int(tot["runs"]), int(tot["failed_runs"]), cell(cpu, 5), cell(cpu / 3600, 4), "",
                 int(tot["design_points"]), "", ""))
    wt = num(J.get("wall_time_s_this_invocation"))
    head = ["model", "runs", "failed runs", "run CPU time [s]", "CPU-hours", "run wall time [s]", "design points",
            "refocusing waves", "wall time this invocation [s]"]
    return ("<h2>Costs</h2>" + table(head, rows) +
            f"<p>This invocation of <code>tabor diagnose</code> took {esc(fmt(wt, 5))} s"
            f"{' (' + esc(fmt(wt / 3600, 3)) + ' h)' if wt is not None else ''}; the runs are cached in "
            f"<code>{esc(J.get('cache_dir', '?'))}</code>, so a repeat reuses them.</p>")

def write_html(d, J, F, params, obs, effects, models, notes):
    name, W, base, src = J.get("campaign", "(unnamed)"), dct(J.get("where")), dct(J.get("base")), os.path.join(d, "diagnosis.json")
    when = lambda t: (datetime.datetime.fromtimestamp(t) if t else datetime.datetime.now()).strftime("%Y-%m-%d %H:%M")  # noqa: E731
    p = [f"<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>Tabor diagnosis: {esc(name)}</title>"
         f"<style>{CSS}</style></head><body><h1>Tabor diagnosis: {esc(name)}</h1>",
         f"<p class='meta'>campaign file <code>{esc(J.get('campaign_file', '?'))}</code> · Tabor "
         f"<code>{esc(J.get('tabor_version', '?'))}</code> · {len(params)} parameter{'s' if len(params) != 1 else ''}, "
         f"{len(obs)} observables, {len(effects)} effects · diagnosed {esc(when(os.path.getmtime(src)))} · rendered "
         f"{esc(when(None))} from {esc(os.path.abspath(src))}</p>"]
    cls, text = verdict(J, W, effects)
    p.append(f"<p class='verdict {cls}'><b>Verdict.</b> {esc(text)}</p>")
    if base.get("emulators_trusted") is False:
        p.append("<p class='loud'>THE BASE MODEL'S EMULATORS DID NOT PASS THEIR LEAVE-ONE-OUT VALIDATION: the misfit, the "
                 "held-out predictions and the verdict above rest on emulators that are not to be trusted.</p>")
    about = [str(n) for n in lst(J.get("notes"))]
    if about:
        p.append("<h2>About this campaign</h2><div class='box'>" + "".join(f"<p>{esc(n)}</p>" for n in about) + "</div>")
    p.append("<p><b>Parameters:</b> " + esc("; ".join(f"{q['name']} ∈ [{fmt(num(q.get('min')))}, {fmt(num(q.get('max')))}]"
                                                     f"{' (log)' if q.get('scale') == 'log' else ''}" for q in params)) + "</p>" +
             table(["observable", "regime", "measurement"], [(o["name"], o.get("regime", "?"), measurement_text(o.get("measurement")))
                                                            for o in obs]))
    p.append(section_where(W))
    p.append(section_effects(J, F, effects))
    p.append("<h2>How far it shrinks</h2>" + (F.html("misfit") or "<p>No effect to compare.</p>"))
    p.append("<h2>Held-out predictions</h2><p>Each observable predicted from the others: a model that explains the data "
             "predicts a measurement it was not told.</p>" + F.html("heldout") + section_heldout(obs, models))
    p.append("<h2>Matched curves</h2>" + "".join(f"<p>{esc(n)}</p>" for n in notes) + F.html("matched_curves"))
    p.append(section_costs(J, models))
    p.append(warnings_html())
    p.append("</body></html>\n")
    write_page(d, "diagnosis.html", p)


# ----------------------------------------------------------------------------------------------

def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        return fail("usage: render_diagnosis.py OUT_DIR   (OUT_DIR: the output directory of `tabor diagnose`)")
    d, path = argv[1], os.path.join(argv[1], "diagnosis.json")
    if not os.path.isfile(path):
        return fail(f"{path} not found; expected the diagnosis.json that `tabor diagnose` writes into OUT_DIR")
    try:
        with open(path, encoding="utf-8") as f:
            J = json.load(f)
    except (OSError, ValueError) as e:
        return fail(f"cannot read {path}: {e}")
    if not isinstance(J, dict):
        return fail(f"{path} is not a JSON object")
    named = lambda x: lst(x) and all(isinstance(dct(e).get("name"), str) for e in x)  # noqa: E731
    for key, ok in (("parameters", named), ("observables", named), ("where", dct), ("base", dct), ("effects", lambda x: x == lst(x))):
        if not ok(J.get(key)):
            return fail(f"{path}: '{key}' missing or malformed (parameters and observables: non-empty lists of objects with a "
                        "'name'; where and base: non-empty objects; effects: a list)")
    params, obs = J["parameters"], J["observables"]
    effects = [e for e in J["effects"] if isinstance(dct(e).get("name"), str)]
    if len(effects) != len(J["effects"]):
        warn(f"effects: {len(J['effects']) - len(effects)} entries without a name left out")
    models = [("base", J["base"])] + [(e["name"], e) for e in effects]
    F = Figures(d)
    if effects:
        run_figure(fig_ranking, F, effects, num(dct(J.get("criterion")).get("min_score_gain_nats")))
        run_figure(fig_misfit, F, effects, num(J["where"].get("cutoff")) or 3.0)
    run_figure(fig_heldout, F, obs, models)
    without, left_out = run_figure(fig_matched, F, params, obs, models) or ([], [])
    drawn = "matched_curves" in F.items
    notes = [f"One parameter ({params[0]['name']}): the base model has no matched curves (they need a parameter plane)"
             + ("; an effect's curves lie in the plane of that parameter and its first extra parameter." if drawn else
                ", nor have the effects shown: no figure.")] if len(params) == 1 else []
    notes += ["No matched curve for: " + ", ".join(without) + ": no figure."] if without and params[1:] and not drawn else []
    notes += [f"Shown: the top 3 effects with a curve; left out: {', '.join(left_out)}."] if left_out else []
    write_html(d, J, F, params, obs, effects, models, notes)
    print(f"render_diagnosis: wrote {os.path.join(d, 'diagnosis.html')} ({len(F.items)} figures in "
          f"{os.path.join(d, 'figures')})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
