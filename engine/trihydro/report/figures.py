"""The booklet's figures as inline SVG (matplotlib's SVG backend, text as paths: no fonts
needed to view or print them)."""
from __future__ import annotations

import io

import numpy as np

from ..plots.common import _plt as _pyplot
from ..plots.common import layout
from ..plots.stability import criteria_areas, gm_tangent


def _plt():
    return _pyplot("the booklet's figures")


def svg(fig):
    """The figure as an <svg> element (the XML prolog and DOCTYPE dropped), cropped to
    its tight box (drawn once: :func:`trihydro.io.files.tight_box`)."""
    from ..io.files import tight_box
    plt = _plt()
    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches=tight_box(fig))
    plt.close(fig)
    text = buf.getvalue()
    i = text.find("<svg")
    return text[i:]


def hydrostatics_svg(rows):
    plt = _plt()
    d = [r["draft"] for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.6), sharey=True)
    panels = ((("displacement", "Δ [t]"),), (("lcb", "LCB [m]"), ("lcf", "LCF [m]")),
              (("kmt", "KM_T [m]"), ("vcb", "KB [m]")))
    for ax, panel in zip(axes, panels):
        for key, label in panel:
            ax.plot([r[key] for r in rows], d, lw=1.6, label=label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("draft [m]")
    fig.suptitle("Upright hydrostatic curves", fontsize=10)
    layout(fig)
    return svg(fig)


def kn_svg(kn):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 3.8))
    for j, h in enumerate(kn.heels):
        if h == 0:
            continue
        ax.plot(kn.masses, kn.kn[:, j], "o-", ms=3, lw=1.3, label="%g°" % h)
    ax.set_xlabel("displacement Δ [t]")
    ax.set_ylabel("KN [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=5, title="heel", title_fontsize=7)
    ax.set_title("KN cross curves (free trim)", fontsize=10)
    layout(fig)
    return svg(fig)


def gz_svgs(conds):
    """One GZ figure per condition, all on the same axes limits (IS Code Part B 2.1.3)."""
    plt = _plt()
    # Each curve on the side of its list (heel and GZ times the side: to port, magnitudes),
    # as the criteria read it.
    sides = [c.gz.side_curve() for c in conds]
    hmax = max(float(h.max()) for h, _ in sides)
    gmin = min(float(g.min()) for _, g in sides)
    gtop = max(float(g.max()) for _, g in sides)
    arms = [c.results.weather for c in conds if c.results.weather is not None]
    if arms:
        gtop = max(gtop, max(w.lw2 for w in arms))
    ylim = (min(0.0, gmin) - 0.05 * (gtop - min(0.0, gmin)), 1.12 * gtop)
    out = []
    for c, (hs, gs) in zip(conds, sides):
        h, gz = hs[hs >= 0], gs[hs >= 0]
        s = c.gz.summary
        fig, ax = plt.subplots(figsize=(10, 4.2))
        ax.axhline(0.0, color="k", lw=0.8)
        ax.plot(h, gz, "-", color="C0", lw=2, label="GZ, free trim")
        # GM's tangent and the areas from the list angle, as the criteria read them:
        # `gz --plot`'s own drawing.
        gm_tangent(ax, h, gz, s, deg="°")
        criteria_areas(ax, h, gz, s, deg="°", area_unit="m·rad")
        w = c.results.weather
        if w is not None:
            ax.axhline(w.lw1, color="C3", lw=1.2, label="heeling arm lw1 = %.3f m" % w.lw1)
            ax.axhline(w.lw2, color="C3", lw=1.2, ls="--",
                       label="gust arm lw2 = %.3f m" % w.lw2)
        if s.get("gz_max") is not None:
            ax.plot([s["theta_max"]], [s["gz_max"]], "o", color="C3",
                    label="GZmax %.3f m at %.1f°" % (s["gz_max"], s["theta_max"]))
        for key, col, lab in (("theta_d", "C1", "deck edge"), ("theta_f", "C3", "θf"),
                              ("theta_v", "C4", "θv")):
            v = s.get(key)
            if v is not None and 0 <= v <= hmax:
                ax.axvline(v, color=col, ls=":", lw=1.2, label="%s %.1f°" % (lab, v))
        ax.set_xlim(0, hmax)
        ax.set_ylim(*ylim)
        ax.set_xticks(np.arange(0, hmax + 0.1, 10))
        ax.set_xlabel("heel to port [deg]" if c.gz.side < 0 else "heel [deg]")
        ax.set_ylabel("GZ [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title("%s: righting levers (same scales for every condition)" % c.name,
                     fontsize=10)
        layout(fig)
        out.append(svg(fig))
    return out


def limiting_kg_svg(lkg, conds):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 3.8))
    rows = sorted((r for r in lkg.rows if r.kg is not None), key=lambda r: r.displacement)
    ax.plot([r.displacement for r in rows], [r.kg for r in rows], "o-", color="C0", lw=2,
            label="limiting KG (%s)" % lkg.criteria)
    for r in rows:
        ax.annotate(r.governing or "none", (r.displacement, r.kg), fontsize=7,
                    textcoords="offset points", xytext=(4, 5), color="0.3")
    for i, c in enumerate(conds):
        ax.plot([c.equilibrium.displacement], [c.summary["kg_v"]], "s",
                color="C%d" % (i + 1), label="%s: KG_v %.3f m" % (c.name, c.summary["kg_v"]))
    ax.set_xlabel("displacement Δ [t]")
    ax.set_ylabel("KG [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Limiting KG (maximum VCG): a condition passes below the curve", fontsize=10)
    layout(fig)
    return svg(fig)


def damage_svgs(reports):
    """One residual GZ figure per damage case, all on the same axes limits: GZ by lost
    buoyancy and by added weight, θe, θf, the range beyond θe shaded, the required GZmax.
    A case that does not float gets no curve (an empty string); each curve is drawn by
    :func:`trihydro.plots.damage.residual_gz`, as ``trihydro damage --plot`` draws it."""
    from ..plots.damage import residual_gz
    plt = _plt()
    curves = [r.result.get("gz") for r in reports]
    drawn = [g for g in curves if g and g.get("points")]
    if not drawn:
        return ["" for _ in reports]
    hmax = max(max(p["heel"] for p in g["points"]) for g in drawn)
    vals = [v for g in drawn for p in g["points"] for v in (p["gz"], p["gz_aw"])]
    lo, top = min(0.0, min(vals)), max(max(vals), 0.1)
    ylim = (lo - 0.05 * (top - lo), 1.12 * top)
    out = []
    for rep, g in zip(reports, curves):
        if not g or not g.get("points"):
            out.append("")
            continue
        res = rep.result
        fig, ax = plt.subplots(figsize=(10, 4.0))
        residual_gz(ax, g, res.get("criteria") or [], look="booklet", hmax=hmax)
        failed = [c["id"] for c in res.get("criteria") or [] if c["passed"] is False]
        ax.set_xlim(0, hmax)
        ax.set_ylim(*ylim)
        ax.set_xticks(np.arange(0, hmax + 0.1, 5 if hmax <= 60 else 10))
        ax.set_xlabel("heel to %s [deg]" % g.get("side", "starboard"))
        ax.set_ylabel("GZ [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title("%s, case %s: residual righting levers — %s%s (same scales for every "
                     "case)" % (rep.condition, rep.name, rep.verdict,
                                " (%s)" % ", ".join(failed) if failed else ""),
                     fontsize=10, color="C3" if res.get("passed") is False else "k")
        layout(fig)
        out.append(svg(fig))
    return out
