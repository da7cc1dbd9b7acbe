"""Plots for tanks: calibration curves and the ballast sweep (the seed's figs. 10–11)."""
from __future__ import annotations

from .common import layout, subplots


def plot_ballast_sweep(rows, tank=None, title=None, method=None):
    """Ballast sweep against the fill ratio, in the style of the seed's figs. 10–11.

    Four panels: trim and sinkage; LCG and GG_v; KM, KG, KG_v and VCB; GM and GM_eff.

    Parameters
    ----------
    rows : list of dict
        Rows of :func:`trihydro.loading.studies.ballast_sweep` (``fill`` in %, ``trim`` deg,
        ``sinkage``, ``lcg``, ``vcg``, ``kg_v``, ``vcb``, ``km``, ``gm``, ``gm_eff`` m).
    """
    x = [r["fill"] / 100.0 for r in rows]
    fig, axes = subplots(2, 2, figsize=(11, 7.5), sharex=True)
    ax = axes[0, 0]
    ax.plot(x, [r["trim"] for r in rows], "o-", label="trim [deg]")
    ax.set_ylabel("trim [deg] (> 0 bow down)")
    ax2 = ax.twinx()
    ax2.plot(x, [r["sinkage"] for r in rows], "s--", color="C1", label="sinkage [m]")
    ax2.set_ylabel("sinkage [m]")
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="upper left")
    ax = axes[0, 1]
    ax.plot(x, [r["lcg"] for r in rows], "o-", label="LCG [m]")
    ax.set_ylabel("LCG [m]")
    ax2 = ax.twinx()
    ax2.plot(x, [r["ggv"] for r in rows], "s--", color="C3", label="GG_v [m]")
    ax2.set_ylabel("GG_v = sum(rho i_T) / displacement [m]")
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="upper left")
    ax = axes[1, 0]
    for key, lab, st in (("km", "KM [m]", "v-"), ("vcg", "KG (solid) [m]", "o-"),
                         ("kg_v", "KG_v [m]", "s--"), ("vcb", "VCB [m]", "^-")):
        ax.plot(x, [r[key] for r in rows], st, label=lab)
    ax.set_ylabel("height above base [m]")
    # One row in headroom above KM: "best" put it on KM's markers, and KM, KG and VCB
    # leave no place that is free on every model.
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.18 * (hi - lo))
    ax.legend(fontsize=8, ncol=4, loc="upper center", borderaxespad=0.3, columnspacing=1.0,
              handlelength=1.8)
    ax = axes[1, 1]
    for key, lab, st in (("gm", "GM [m]", "o-"), ("gm_eff", "GM_eff = GM - GG_v [m]", "s--")):
        ax.plot(x, [r[key] for r in rows], st, label=lab)
    ax.set_ylabel("metacentric height [m]")
    ax.legend(fontsize=8)
    for a in axes.flat:
        a.grid(True, alpha=0.3)
    for a in axes[1]:
        a.set_xlabel("fill ratio of tank%s" % (' "%s"' % tank if tank else ""))
    sub = []
    if title:
        sub.append(str(title))
    if method:
        sub.append("fluids: %s" % method)
    fig.suptitle("Ballast sweep" + (" — " + ", ".join(sub) if sub else ""))
    layout(fig)
    return fig


def plot_calibration(tables, heel=0.0, trim=0.0):
    """Calibration curves of tanks: volume, VCG and free-surface moment against sounding.

    Parameters
    ----------
    tables : list of (Tank, rows)
        Rows of :func:`trihydro.hydro.calibration.calibration_table`.
    """
    fig, axes = subplots(1, 3, figsize=(13, 5), sharey=True)
    for tank, rows in tables:
        s = [r["sounding"] for r in rows]
        axes[0].plot([r["volume"] for r in rows], s, label=tank.name)
        axes[1].plot([r["vcg"] for r in rows], s, label=tank.name)
        axes[2].plot([r["fsm_t"] for r in rows], s, label=tank.name)
    for a, lab in zip(axes, ("volume [m³]", "VCG [m]", "free-surface moment ρ·i_T [t·m]")):
        a.set_xlabel(lab)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    axes[0].set_ylabel("sounding [m]")
    fig.suptitle("Tank calibration (heel %g°, trim %g°)" % (heel, trim))
    layout(fig)
    return fig
