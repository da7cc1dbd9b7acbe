"""Damage plots (headless, Agg): each case's residual GZ curve with its criteria marked."""
from __future__ import annotations

import math

import numpy as np

from .common import subplots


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
        pts = g["points"]
        h = np.array([p["heel"] for p in pts])
        lb = np.array([p["gz"] for p in pts])
        aw = np.array([p["gz_aw"] for p in pts])
        ax.axhline(0.0, color="k", lw=0.8)
        ax.plot(h, lb, "-", color="C0", lw=2, label="GZ, lost buoyancy (Δ = %.0f t)"
                % g["displacement"])
        ax.plot(h, aw, "--", color="C1", lw=1.3, label="GZ, added weight (same RM)")
        te = g["theta_e"]
        ax.axvline(te, color="C3", lw=1, label="θe = %.2f°" % te)
        end = te + (g.get("range") or 0.0)
        if g.get("theta_f") is not None:
            ax.axvline(g["theta_f"], color="C4", lw=1, ls=":",
                       label="θf = %.1f° (opening)" % g["theta_f"])
            end = min(end, g["theta_f"])
        if end > te:
            xs = np.linspace(te, end, 80)
            ax.fill_between(xs, 0, np.clip(np.interp(xs, h, lb), 0, None), color="C2",
                            alpha=0.25, label="range %.1f° beyond θe" % (end - te))
        crit = c.get("criteria") or []
        gzr = [r for r in crit if r["id"].startswith("gz") and r.get("required") is not None]
        for r in gzr[:1]:
            ax.axhline(r["required"], color="0.4", lw=0.8, ls="--",
                       label="GZmax required %.2f m" % r["required"])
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
    fig.tight_layout()
    return fig
