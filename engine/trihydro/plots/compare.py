"""Their values over ours, one PNG per quantity (``trihydro compare --plot DIR``)."""
from __future__ import annotations

import math
import os

from .common import _plt, layout, subplots


def plot_comparison(cmp, directory, title=None):
    """Write ``<directory>/compare_<quantity>.png`` for every compared quantity.

    Top: their values (markers) and ours (line) against the record's abscissa (draft,
    sinkage or heel), one colour per file/condition. Bottom: |ours − theirs| / band, with
    the band's edge at 1 marked.

    Returns
    -------
    list of str
        The files written.
    """
    from ..io.output import save_figure_atomic
    from ..io.theirs.common import QUANTITIES
    plt = _plt()
    os.makedirs(directory, exist_ok=True)
    paths = []
    for q in cmp.quantities():
        rows = [r for r in cmp.rows if r.quantity == q and math.isfinite(r.x)]
        if not rows:
            continue
        fig, (ax, ax2) = subplots(2, 1, figsize=(9, 6.5), sharex=True,
                                      gridspec_kw={"height_ratios": [3, 1]})
        series = []
        for r in rows:
            if r.series not in series:
                series.append(r.series)
        for i, s in enumerate(series):
            rs = sorted((r for r in rows if r.series == s), key=lambda r: r.x)
            x = [r.x for r in rs]
            col = "C%d" % (i % 10)
            # A line, and a filled mark at each point (one record draws no line).
            ax.plot(x, [r.ours for r in rs], "-", marker=".", color=col, lw=1.8, ms=7,
                    label="trihydro (%s)" % s)
            ax.plot(x, [r.theirs for r in rs], "o", mfc="none", color=col, ms=6,
                    label="theirs: %s" % s)
            ratio = [r.ratio if r.ratio is not None else math.nan for r in rs]
            ax2.plot(x, ratio, "o-", color=col, ms=3, lw=1)
        ax2.axhline(1.0, color="C3", ls="--", lw=1, label="band edge")
        ax2.set_ylabel("|diff| / band")
        # Values as they are (1400.45 t), not an offset above the axis (+1.4004e3).
        ax.ticklabel_format(axis="y", useOffset=False, style="plain")
        ax2.set_ylim(bottom=0)
        ax2.legend(fontsize=7, loc="upper right")
        unit = {"length": "m", "mass": "t", "volume": "m³", "area": "m²", "angle": "deg",
                "tpc": "t/cm", "mct": "t·m/cm", "area_gz": "m·rad", "-": "-"}[QUANTITIES[q][0]]
        ax.set_ylabel("%s [%s]" % (q, unit))
        ax2.set_xlabel(rows[0].xlabel)
        for a in (ax, ax2):
            a.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        tol = cmp.tolerances.get(q)
        ax.set_title("%s: %s%s" % (q, QUANTITIES[q][1], "" if tol is None else
                                   " (band %s)" % tol.text())
                     + (" — %s" % title if title else ""), fontsize=10)
        layout(fig)
        path = os.path.join(directory, "compare_%s.png" % q)
        save_figure_atomic(fig, path)
        plt.close(fig)
        paths.append(path)
    return paths
