"""Matplotlib plots (headless: the Agg backend)."""
from __future__ import annotations

from ..errors import require


def _plt(what="plotting (--plot)"):
    """matplotlib.pyplot on the Agg backend (through require, every time: a missing
    matplotlib is one line of error, naming ``what`` needed it, however it went missing)."""
    matplotlib = require("matplotlib", what)
    matplotlib.use("Agg")
    return require("matplotlib.pyplot", what)


def fixed(value, digits):
    """``value`` to ``digits`` decimals for a title or label: never a negative zero
    (``-0.000`` for a TCB of -1e-12), ``-`` for a value that is not finite."""
    import math
    v = float(value)
    if not math.isfinite(v):
        return "-"
    t = "%.*f" % (digits, v)
    return t[1:] if t.startswith("-") and float(t) == 0.0 else t


def subplots(*args, **kwargs):
    """``pyplot.subplots`` at the resolution the figure is saved at
    (:data:`trihydro.io.files.PLOT_DPI`): tight_layout then measures the text with the
    renderer, and the text caches, that the saved image is drawn with."""
    from ..io.files import PLOT_DPI
    return _plt().subplots(*args, dpi=PLOT_DPI, **kwargs)


def layout(fig, pad=0.1):
    """``fig.tight_layout()``, then every title too wide for its place broken into lines
    at its spaces, and the figure laid out once more if one was.

    An axes title, centred over its axes, keeps ``pad`` inches inside its column of the
    grid (the midpoints of the gaps to the next columns) and the figure: wider, it runs
    into the next panel's title, or past the edge, where the saved figure's tight box
    widens and every text of the figure shrinks on the page. The suptitle keeps inside the
    figure. A title that fits (one measurement, the layout's text metrics cached) stays.
    """
    fig.tight_layout()
    renderer = fig.canvas.get_renderer()
    width, p = fig.bbox.width, pad * fig.dpi
    changed = False
    sup = getattr(fig, "_suptitle", None)
    if sup is not None and sup.get_text():
        changed |= _break_lines(sup, width - 2.0 * p, renderer)
    for ax in fig.axes:
        spec = ax.get_subplotspec()
        if not ax.title.get_text() or spec is None:
            continue
        lefts, rights = spec.get_gridspec().get_grid_positions(fig)[2:]
        c0, c1 = spec.colspan.start, spec.colspan.stop - 1
        lo = 0.0 if c0 == 0 else 0.5 * (rights[c0 - 1] + lefts[c0])
        hi = 1.0 if c1 == len(lefts) - 1 else 0.5 * (rights[c1] + lefts[c1 + 1])
        x = 0.5 * (ax.bbox.x0 + ax.bbox.x1)
        half = min(x - lo * width, hi * width - x) - p
        changed |= _break_lines(ax.title, 2.0 * half, renderer)
    if changed:
        fig.tight_layout()
    return fig


def _break_lines(text, limit, renderer):
    """Break ``text`` (a matplotlib Text) at spaces into lines at most ``limit`` pixels
    wide; whether it was changed (a single word wider than that stays whole)."""
    if text.get_window_extent(renderer).width <= limit:
        return False
    lines = []
    for para in text.get_text().split("\n"):
        line = ""
        for word in para.split(" "):
            trial = word if not line else line + " " + word
            text.set_text(trial)
            if line and text.get_window_extent(renderer).width > limit:
                lines.append(line)
                line = word
            else:
                line = trial
        lines.append(line)
    text.set_text("\n".join(lines))
    return True


def plot_hydrostatics(rows, title=None):
    """Hydrostatic curves against draft, in the style of the seed's fig. 7.

    Parameters
    ----------
    rows : list of dict
        Public hydrostatics rows (``draft``, ``displacement``, ``lcb``, ...).
    """
    d = [r["draft"] for r in rows]
    fig, axes = subplots(2, 3, figsize=(13, 7.5), sharey=True)
    panels = [
        (("displacement", "t"), ("volume", "m³")),
        (("lcb", "m"), ("lcf", "m")),
        (("vcb", "m"), ("kmt", "m")),
        (("waterplane_area", "m²"), ("wetted_area", "m²")),
        (("kml", "m"), ("bml", "m")),
        (("cb", "-"), ("cwp", "-"), ("cm", "-"), ("cp", "-")),
    ]
    for ax, panel in zip(axes.flat, panels):
        for key, unit in panel:
            ax.plot([r[key] for r in rows], d, label="%s [%s]" % (key, unit))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("draft [m]")
    fig.suptitle("Hydrostatic curves" + (" — %s" % title if title else ""))
    layout(fig)
    return fig
