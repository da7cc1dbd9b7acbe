"""Damage plots (headless, Agg): each case's residual GZ curve with its criteria marked."""
from __future__ import annotations

import math

import numpy as np

from .common import layout, subplots


#: The two looks of a case's curve: a panel of ``--plot`` (compact labels) and the booklet's
#: full-width figure (one decimal more, the θf line only inside the axes, and the highest
#: GZ required by a criterion in metres, named).
_LOOK = {"panel": dict(disp="%.0f", aw="same RM", te_lw=1.0, tf_lw=1.0, tf="opening"),
         "booklet": dict(disp="%.1f", aw="the same RM", te_lw=1.2, tf_lw=1.4,
                         tf="opening to progressive flooding")}


def residual_gz(ax, g, criteria, look="panel", hmax=None):
    """Draw one case's residual GZ into ``ax``: GZ by lost buoyancy and by added weight,
    the equilibrium heel θe, θf, the range beyond θe shaded and the required GZmax.

    Parameters
    ----------
    ax : matplotlib Axes
    g : dict
        The case's ``gz`` (``points`` with ``heel``, ``gz``, ``gz_aw``; ``displacement``,
        ``theta_e``, ``range``, ``theta_f``), as ``trihydro damage --format json`` gives it.
    criteria : list of dict
        The case's criteria results (``id``, ``unit``, ``required``).
    look : {"panel", "booklet"}
        :data:`_LOOK`.
    hmax : float, optional
        The axes' largest heel (the booklet): θf beyond it is not drawn.
    """
    st = _LOOK[look]
    pts = g["points"]
    h = np.array([p["heel"] for p in pts])
    lb = np.array([p["gz"] for p in pts])
    aw = np.array([p["gz_aw"] for p in pts])
    ax.axhline(0.0, color="k", lw=0.8)
    ax.plot(h, lb, "-", color="C0", lw=2,
            label=("GZ, lost buoyancy (Δ = %s t)" % st["disp"]) % g["displacement"])
    ax.plot(h, aw, "--", color="C1", lw=1.3, label="GZ, added weight (%s)" % st["aw"])
    te = g["theta_e"]
    ax.axvline(te, color="C3", lw=st["te_lw"], label="θe = %.2f°" % te)
    end = te + (g.get("range") or 0.0)
    tf = g.get("theta_f")
    if tf is not None and (hmax is None or tf <= hmax):
        ax.axvline(tf, color="C4", lw=st["tf_lw"], ls=":",
                   label="θf = %.1f° (%s)" % (tf, st["tf"]))
        end = min(end, tf)
    if end > te:
        xs = np.linspace(te, end, 80)
        ax.fill_between(xs, 0, np.clip(np.interp(xs, h, lb), 0, None), color="C2",
                        alpha=0.25, label="range %.1f° beyond θe" % (end - te))
    if look == "panel":
        req = [r for r in criteria if r["id"].startswith("gz") and r.get("required") is not None]
        for r in req[:1]:
            ax.axhline(r["required"], color="0.4", lw=0.8, ls="--",
                       label="GZmax required %.2f m" % r["required"])
        return
    req = [r for r in criteria if r["unit"] == "m" and r["id"].startswith("gz")
           and r.get("required") is not None]
    if req:
        r = max(req, key=lambda r: r["required"])
        ax.axhline(r["required"], color="0.35", lw=0.9, ls="--",
                   label="GZmax required %.3f m (%s)" % (r["required"], r["id"]))


def plot_damage(cases, title=None, max_cases=12):
    """One panel per case: the residual GZ by lost buoyancy and by added weight, the
    equilibrium heel θe, the range to θv or θf shaded, and the criteria's verdicts.

    Parameters
    ----------
    cases : list of dict
        Case results as ``trihydro damage --format json`` gives them.
    title : str, optional
    max_cases : int
        Panels drawn at most (the rest are listed in the figure's title).
    """
    shown = [c for c in cases if c.get("gz")][:max_cases]
    others = [c["name"] for c in cases if c not in shown]
    n = max(1, len(shown))
    cols = min(3, n)
    rows = int(math.ceil(n / cols))
    fig, axes = subplots(rows, cols, figsize=(5.2 * cols, 3.9 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.axis("off")
    for ax, c in zip(axes.flat, shown):
        g = c["gz"]
        crit = c.get("criteria") or []
        residual_gz(ax, g, crit)
        verdict = {True: "pass", False: "FAIL"}.get(c.get("passed"), "no criteria")
        failed = [r["id"] for r in crit if r["passed"] is False]
        ax.set_title("%s: %s%s" % (c["name"], verdict,
                                   (" (%s)" % ", ".join(failed)) if failed else ""),
                     fontsize=10, color="C3" if c.get("passed") is False else "k")
        ax.set_xlabel("heel to %s [deg]" % g.get("side", "starboard"))
        ax.set_ylabel("GZ [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    head = "Residual stability after damage" + (" — %s" % title if title else "")
    if others:
        head += "\n(not drawn: %s)" % ", ".join(others)
    fig.suptitle(head, fontsize=11)
    layout(fig)
    return fig
