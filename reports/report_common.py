"""Helpers shared by the HTML report renderers of calibration and diagnosis (render_calibration.py,
render_diagnosis.py): tolerant readers of JSON values, number formatting, HTML tables, the page's
style, figures saved as PNGs and embedded in the page (base64), and warnings collected for the end
of the page. Each renderer calls setup(NAME) first: NAME prefixes its messages on stderr and its
figures' file names (figures/NAME_*.png). Needs Debian's python3, numpy, matplotlib.
"""

import base64
import html
import math
import os
import sys

os.environ.setdefault("MPLBACKEND", "Agg")
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

WARNINGS = []  # shown at the end of the page and on stderr; a figure that fails does not stop the page
_NAME = ["report"]


def setup(name):
    """The renderer's name (e.g. "calibration"): the prefix of its messages and of its figure files."""
    _NAME[0] = name


def warn(msg):
    WARNINGS.append(msg)
    print(f"render_{_NAME[0]}: warning: " + msg, file=sys.stderr)


def fail(msg):
    print(f"render_{_NAME[0]}: " + msg, file=sys.stderr)
    return 2


def esc(x):
    return html.escape(str(x), quote=True)


def num(v):
    """A JSON value as a float, or None (null, a string such as "no readout", non-finite)."""
    ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
    return float(v) if ok else None


def fmt(v, digits=4):
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return f"{v:,}".replace(",", "\u2009")  # thin-space thousands separator
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return "–" if v is None else str(v)


def lst(x):  # a value that should be a list, or an empty one
    return x if isinstance(x, list) else []


def dct(x):  # a value that should be an object, or an empty one
    return x if isinstance(x, dict) else {}


def interval_text(lo, hi):
    return f"interval [{'−∞' if lo is None else fmt(lo)}, {'+∞' if hi is None else fmt(hi)}]"


def measurement_text(m):
    """A measurement of calibration.json / diagnosis.json: value ± sd, or an interval; its discrepancy sd."""
    m = dct(m)
    t = (f"{fmt(num(m.get('value')))} ± {fmt(num(m.get('sd')))} (sd)" if "value" in m
         else interval_text(num(m.get("lower")), num(m.get("upper"))))
    return t + (f"; discrepancy sd {fmt(num(m.get('discrepancy_sd')))}" if num(m.get("discrepancy_sd")) else "")


# ----------------------------------------------------------------------------------------------
# Figures

class Figures:
    """PNGs in OUT/figures/NAME_*.png (an earlier rendering's are removed first), embedded in the page."""

    def __init__(self, outdir):
        self.dir = os.path.join(outdir, "figures")
        self.prefix = _NAME[0] + "_"
        os.makedirs(self.dir, exist_ok=True)
        for f in os.listdir(self.dir):  # only ours
            if f.startswith(self.prefix) and f.endswith(".png"):
                os.remove(os.path.join(self.dir, f))
        self.items = {}  # name -> (title, relative path, base64 png, caption), in the order saved

    def save(self, fig, name, title, caption=""):
        rel = f"figures/{self.prefix}{name}.png"
        fig.savefig(os.path.join(self.dir, os.path.basename(rel)), dpi=110, bbox_inches="tight")
        plt.close(fig)
        with open(os.path.join(self.dir, os.path.basename(rel)), "rb") as f:
            self.items[name] = (title, rel, base64.b64encode(f.read()).decode("ascii"), caption)

    def html(self, name):
        title, rel, b64, cap = self.items.get(name, ("",) * 4)
        return "" if not title else (f"<figure><img src='data:image/png;base64,{b64}' alt='{esc(title)}'><figcaption>"
                                     f"<b>{esc(title)}.</b> {esc(cap)} (<a href='{esc(rel)}'>{esc(rel)}</a>)</figcaption></figure>")

    def all_html(self):
        return "".join(self.html(n) for n in self.items)


def run_figure(fn, *args):
    """fn(*args), or None with a warning if it fails: one bad figure must not cost the whole page."""
    try:
        return fn(*args)
    except Exception as e:
        plt.close("all")
        warn(f"figure {fn.__name__} failed: {type(e).__name__}: {e}")
        return None


def set_param_axis(ax, p, which):
    """Log or linear axis over the parameter's range [min, max], with a small margin."""
    log, lo, hi = p.get("scale") == "log", num(p.get("min")), num(p.get("max"))
    scale, lim, label = (ax.set_xscale, ax.set_xlim, ax.set_xlabel) if which == "x" else (ax.set_yscale, ax.set_ylim, ax.set_ylabel)
    scale("log" if log else "linear")
    if lo is not None and hi is not None and hi > lo and (not log or lo > 0):
        m = (hi / lo) ** 0.03 if log else 0.03 * (hi - lo)
        lim(*((lo / m, hi * m) if log else (lo - m, hi + m)))
    label(p["name"] + (" (log)" if log else ""))


def grid_axes(n, w=4.3, h=3.7):
    ncol = 2 if n == 4 else min(3, n)
    nrow = (n + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(w * ncol, h * nrow), squeeze=False, constrained_layout=True)
    flat = list(axes.ravel())
    for i, ax in enumerate(flat):
        ax.set_visible(i < n)
        ax.grid(True, alpha=0.3, which="both", lw=0.5)
    return fig, flat[:n]


# ----------------------------------------------------------------------------------------------
# HTML

CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; max-width: 1100px; margin: 1.5em auto; padding: 0 1em;
       color: #222; line-height: 1.4; } h1 { font-size: 1.6em; margin-bottom: 0.2em; } h3 { font-size: 1.05em; margin: 1em 0 0.2em; }
h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; margin-top: 1.6em; } table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #d0d0d0; padding: 0.25em 0.6em; text-align: left; vertical-align: top; } th { background: #f2f2f2; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; } tr.fail td { background: #fdd; }
.meta { color: #555; font-size: 0.9em; } .verdict { font-size: 1.1em; padding: 0.5em 0.8em; border-radius: 0.3em; }
.ok { background: #e8f5e9; border: 1px solid #81c784; } .bad { background: #ffebee; border: 2px solid #c62828; }
.loud { background: #c62828; color: #fff; font-weight: bold; padding: 0.6em 0.8em; border-radius: 0.3em; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #e0e0e0; } figcaption { font-size: 0.85em; color: #555; }
pre { background: #f7f7f7; border: 1px solid #e0e0e0; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
table { font-size: 0.9em; } .tw { overflow-x: auto; } .warn { background: #fff3e0; border: 1px solid #ffb74d; padding: 0.5em 0.8em; }
.box { background: #f7f9fc; border: 1px solid #c5d3e8; padding: 0.4em 0.9em; border-radius: 0.3em; } .box p { margin: 0.3em 0; }
"""


class N(str):
    """Text shown right-aligned in a table cell (a formatted number)."""


def cell(v, digits=4):
    return N(fmt(num(v), digits)) if num(v) is not None else N(fmt(v))


def table(header, rows, failed=None):
    """Cells: numbers and N(text) right-aligned, anything else as text; failed[i] marks row i red."""
    out = ["<div class='tw'><table><tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>"]
    for i, r in enumerate(rows):
        tds = "".join(f"<td class='num'>{esc(c if isinstance(c, N) else fmt(c))}</td>" if isinstance(c, (N, int, float))
                      and not isinstance(c, bool) else f"<td>{esc(c if isinstance(c, str) else fmt(c))}</td>" for c in r)
        out.append(f"<tr{' class=fail' if failed and failed[i] else ''}>{tds}</tr>")
    return "\n".join(out) + "</table></div>"


def warnings_html():
    return ("<h2>Report warnings</h2><div class='warn'><ul>" + "".join(f"<li>{esc(w)}</li>" for w in WARNINGS) + "</ul></div>"
            if WARNINGS else "")


def write_page(d, filename, parts):
    """The page's parts joined, written atomically to d/filename."""
    tmp = os.path.join(d, filename + ".tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(parts))
    os.replace(tmp, os.path.join(d, filename))
