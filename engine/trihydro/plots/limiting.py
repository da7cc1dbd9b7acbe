"""Limiting KG curve (maximum VCG against displacement), headless."""
from __future__ import annotations

from .common import layout, subplots


def plot_limiting_kg(result, title=None, ax=None):
    """Limiting KG (m) against displacement (t), one line per trim, governing criteria named.

    Parameters
    ----------
    result : trihydro.stability.limiting_kg.LimitingKGResult
    ax : matplotlib Axes, optional
        Draw into it (the booklet); otherwise a new figure.

    Returns
    -------
    matplotlib Figure
    """
    if ax is None:
        fig, ax = subplots(figsize=(9, 5.5))
    else:
        fig = ax.figure
    trims = sorted({r.trim for r in result.rows})
    for i, t in enumerate(trims):
        rows = sorted((r for r in result.rows if r.trim == t and r.kg is not None),
                      key=lambda r: r.displacement)
        if not rows:
            continue
        d = [r.displacement for r in rows]
        kg = [r.kg for r in rows]
        ax.plot(d, kg, "o-", color="C%d" % i, lw=2, label="trim %g deg" % t)
        for r in rows:
            ax.annotate(r.governing or "none", (r.displacement, r.kg), fontsize=7,
                        textcoords="offset points", xytext=(4, 5), color="0.3")
    ax.set_xlabel("displacement Δ [t]")
    ax.set_ylabel("limiting KG (maximum VCG) [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, title="below the line: the criteria pass", title_fontsize=8)
    ax.set_title("Limiting KG, %s" % result.criteria + (" — %s" % title if title else ""),
                 fontsize=10)
    layout(fig)
    return fig
