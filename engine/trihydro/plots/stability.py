"""Stability plots (headless, Agg): GZ curve with its criteria, KN cross curves, and a
section and profile of the floating body with its waterline."""
from __future__ import annotations

import math

import numpy as np

from .common import _plt, fixed, layout, subplots

DEG = math.pi / 180.0


#: A light box behind a criterion's label on a plot.
_LABEL_BOX = dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8)


def plot_gz(result, criteria=None, title=None):
    """The GZ curve with GM0's tangent, GZmax, θf, θd, θv and the IS-Code areas shaded.

    Parameters
    ----------
    result : trihydro.stability.records.GZResult
    criteria : trihydro.stability.criteria.CriteriaResults, optional
        Marks each check's required value: a level for ``gz_at`` (from its angle), a line
        at the required angle for ``angle_of_max``, the interval of each ``area`` check
        with its required and actual area; and lw1/lw2 of the weather criterion.
    """
    # The curve on the side of the list (heel magnitudes to port when it lists to port).
    h, gz = result.side_curve() if hasattr(result, "side_curve") else (
        np.array([p.heel for p in result.curve_points]),
        np.array([p.gz for p in result.curve_points]))
    s = result.summary
    fig, ax = subplots(figsize=(12, 6))
    ax.axhline(0.0, color="k", lw=0.8)
    ax.plot(h, gz, "-", color="C0", lw=2, label="GZ (%s trim)" % (
        "free" if result.trim_mode == "free" else "fixed"))
    ax.plot(h, gz, ".", color="C0", ms=3)
    gm_tangent(ax, h, gz, s)
    criteria_areas(ax, h, gz, s)
    top = h.max()
    if s.get("gz_max") is not None:
        ax.plot([s["theta_max"]], [s["gz_max"]], "o", color="C3",
                label="GZmax = %.3f m at %.1f deg" % (s["gz_max"], s["theta_max"]))
    for key, col, label in (("theta_f", "C3", "theta_f"), ("theta_d", "C1", "deck edge"),
                            ("theta_v", "C4", "theta_v")):
        v = s.get(key)
        if v is not None and h.min() <= v <= top:
            ax.axvline(v, color=col, ls=":", lw=1.2, label="%s = %.1f deg" % (label, v))
    if criteria is not None:
        for r in criteria:
            d = r.details or {}
            if r.required is None or not math.isfinite(r.required):
                continue
            if r.unit == "m" and "angle_deg" in d and r.id != "gm0":
                a = d["angle_deg"]
                b = d.get("upto_deg", top)
                ax.plot([a, b], [r.required, r.required], "-", color="C3", lw=1,
                        alpha=0.7)
                # At the level's far end, on a light box: legible over lines and fills.
                ax.annotate("%s >= %g m" % (r.id, r.required), (b, r.required),
                            fontsize=7, color="C3", xytext=(-2, 3), textcoords="offset points",
                            ha="right", va="bottom", bbox=_LABEL_BOX)
            elif r.unit == "deg" and "gz_max" in d:
                ax.axvline(r.required, color="C3", ls="-.", lw=0.8, alpha=0.6)
                # At the top of the axes, right of its line: in the band above the curve's
                # maximum and GM's tangent (they stop at 1.05 GZmax, the axes reach 1.15
                # GZmax), clear of the areas.
                ax.annotate("%s >= %g deg" % (r.id, r.required), (r.required, 1.0),
                            xycoords=("data", "axes fraction"), fontsize=7, color="C3",
                            xytext=(3, -4), textcoords="offset points", ha="left", va="top",
                            bbox=_LABEL_BOX)
        w = getattr(criteria, "weather", None)
        if w is not None:
            _weather_marks(ax, h, gz, w)
        verdict = {True: "PASS", False: "FAIL", None: "INCOMPLETE"}[criteria.passed]
        txt = "\n".join("%s %s" % ({True: "ok ", False: "NO ", None: "-- "}[r.passed], r.id)
                        for r in criteria)
        # The verdict box sits outside the axes, right of the plot: never on the curve.
        ax.text(1.01, 0.0, "%s\n%s" % (verdict, txt), transform=ax.transAxes, ha="left",
                va="bottom", fontsize=7, family="monospace", multialignment="left",
                bbox=dict(boxstyle="round", fc="white", alpha=0.9))
    gmax = float(np.max(gz))
    if gmax > 0 and ax.get_ylim()[1] < 1.15 * gmax:
        ax.set_ylim(top=1.15 * gmax)            # room above the curve and the tangent
    ax.set_xlabel("heel to port [deg]" if getattr(result, "side", 1) < 0 else "heel [deg]")
    ax.set_ylabel("GZ [m]")
    ax.grid(True, alpha=0.3)
    # The legend sits outside the axes, right of the plot, above the verdict: never on the
    # curve, the tangent or a criterion's mark.
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
              framealpha=0.9)
    ax.set_title("GZ curve, displacement %.1f t, KG %.3f m" % (s["displacement"], s["kg"])
                 + (" — %s" % title if title else ""))
    layout(fig)
    return fig


def gm_tangent(ax, h, gz, summary, deg=" deg"):
    """GM's tangent at the equilibrium heel φe (0° upright, the list otherwise), where the
    criteria read GM, and φe's mark: `gz --plot`'s and the booklet's.

    Parameters
    ----------
    ax : matplotlib Axes
    h, gz : ndarray
        The curve on the side of the list (:meth:`GZResult.side_curve`).
    summary : dict
        The GZResult's summary (``list_angle``, ``gm0``).
    deg : str
        The unit of angles in the labels.
    """
    phe = abs(summary.get("list_angle") or 0.0)
    gm0 = summary.get("gm0")
    if gm0 is not None and math.isfinite(gm0):
        g_e = float(np.interp(phe, h, gz))
        # Up to one radian, or to where it leaves the curve's height (the axes stay the
        # curve's, the slope stays GM), 5 % above GZmax: the band above, to 1.15 GZmax,
        # holds the criteria's angle labels (see plot_gz's end).
        span = 57.2958
        cap = 1.05 * max(float(np.max(gz)), 1e-9)
        if gm0 > 0 and g_e + gm0 * span * DEG > cap:
            span = (cap - g_e) / (gm0 * DEG)
        x = np.array([phe, phe + max(span, 0.0)])
        ax.plot(x, g_e + gm0 * (x - phe) * DEG, "--", color="0.5", lw=1,
                label="GM = %.3f m%s" % (gm0, " at the list %.2f%s" % (phe, deg) if phe
                                         else ""))
    if phe:
        ax.plot([phe], [0.0], "D", color="C1", ms=5,
                label="equilibrium heel %.2f%s" % (phe, deg))


def criteria_areas(ax, h, gz, summary, deg=" deg", area_unit="m.rad"):
    """The IS-Code areas shaded, as the criteria measure them: from φe (the list; 0°
    upright or with ``areas_from`` "zero") to 30°, and 30° to min(40°, θf), each with
    its area: `gz --plot`'s and the booklet's. Arguments as :func:`gm_tangent`'s."""
    top = h.max()
    a0 = (abs(summary.get("list_angle") or 0.0)
          if summary.get("areas_from", "equilibrium") == "equilibrium" else 0.0)
    areas = [(a0, 30.0, "C2"), (30.0, 40.0 if summary.get("theta_f") is None
                                else min(40.0, summary["theta_f"]), "C8")]
    for a, b, col in areas:
        if b > a and top >= b:
            xs = np.linspace(a, b, 60)
            ax.fill_between(xs, 0, np.interp(xs, h, gz), color=col, alpha=0.25,
                            label="area %.4g-%g%s = %.4f %s"
                                  % (a, b, deg, _area(h, gz, a, b), area_unit))


def _weather_marks(ax, h, gz, w):
    """The weather criterion on the GZ plot: lw1, lw2, φ0, φ0 − φ1, φ2 and areas a, b.

    A curve computed from 0° only is shown mirrored to windward, GZ(−φ) = −GZ(φ), as the
    criterion reads it."""
    if w.phi_start is not None and h[0] > w.phi_start and h[0] == 0.0:
        hm, gm = -h[:0:-1], -gz[:0:-1]
        keep = hm >= min(w.phi_start, 0.0) - 5.0
        ax.plot(hm[keep], gm[keep], "--", color="C0", lw=1.5,
                label="GZ mirrored, GZ(-phi) = -GZ(phi)")
        h, gz = np.concatenate((hm, h)), np.concatenate((gm, gz))
    ax.axhline(w.lw1, color="C5", lw=0.9, ls="--", label="lw1 = %.3f m" % w.lw1)
    ax.axhline(w.lw2, color="C9", lw=0.9, ls="-", label="lw2 = %.3f m" % w.lw2)
    if w.phi0 is not None:
        ax.axvline(w.phi0, color="C5", lw=0.8, ls=(0, (1, 2)),
                   label="phi0 = %.2f deg" % w.phi0)
    if w.phi_start is not None:
        ax.axvline(w.phi_start, color="C6", lw=0.8, ls=(0, (3, 2)),
                   label="phi0 - phi1 = %.2f deg (phi1 = %.2f)" % (w.phi_start, w.phi1))
    if w.phi2 is not None:
        ax.axvline(w.phi2, color="C7", lw=0.8, ls=(0, (5, 2, 1, 2)),
                   label="phi2 = %.2f deg" % w.phi2)
    if w.phi_start is not None and w.area_a is not None:
        top = w.phi_a if w.phi_a is not None else w.phi2
        xs = np.linspace(w.phi_start, top, 80)
        ax.fill_between(xs, np.interp(xs, h, gz), w.lw2, color="C3", alpha=0.2,
                        label="area a = %.4f m.rad" % w.area_a)
    if w.phi_a is not None and w.phi2 is not None and w.phi2 > w.phi_a:
        xs = np.linspace(w.phi_a, w.phi2, 80)
        ax.fill_between(xs, w.lw2, np.interp(xs, h, gz), facecolor="none", edgecolor="C4",
                        hatch="///", lw=0.0, label="area b = %.4f m.rad" % w.area_b)


def _area(h, gz, a, b):
    xs = np.concatenate(([a], h[(h > a) & (h < b)], [b]))
    ys = np.interp(xs, h, gz)
    return float(np.sum(0.5 * (ys[1:] + ys[:-1]) * np.diff(xs)) * DEG)


def plot_kn(result, title=None):
    """KN cross curves: KN against displacement, one line per heel (or KN against heel
    for a single displacement)."""
    plt = _plt()
    fig, ax = subplots(figsize=(9, 6))
    if len(result.masses) > 1:
        plt_cm = plt.get_cmap("turbo")
        n = max(1, len(result.heels) - 1)
        marks = "os^vD<>ph*"
        for j, hdeg in enumerate(result.heels):
            # One colour per heel from a continuous map (the default cycle repeats after
            # ten: 0° and 50° shared one), and a marker per heel as well.
            ax.plot(result.masses, result.kn[:, j], "-", marker=marks[j % len(marks)], ms=3,
                    color=plt_cm(0.05 + 0.9 * j / n), label="%g deg" % hdeg)
        ax.set_xlabel("displacement [t]")
        # Outside the axes, right of the plot: a legend of many heels would cover curves.
        ax.legend(fontsize=7, ncol=1 if len(result.heels) <= 20 else 2, title="heel",
                  loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    else:
        ax.plot(result.heels, result.kn[0], "-o", ms=3,
                label="displacement %.1f t" % result.masses[0])
        ax.set_xlabel("heel [deg]")
        ax.legend(fontsize=8)
    ax.set_ylabel("KN [m]")
    ax.grid(True, alpha=0.3)
    ax.set_title("KN cross curves (G on the baseline, free trim)"
                 + (" — %s" % title if title else ""))
    layout(fig)
    return fig


def plot_equilibrium(body, result, title=None):
    """Section at x = LCB and profile at y = TCB of the body, with the waterline, B and G.

    Both views are to scale (equal aspect) over the same heights, which hold the body, B
    and G with a margin of 8 % of that range; the figure is as tall as the views need at
    its width, so no band of it is left empty. One legend, right of the profile.
    """
    from ..hydro.sections import section_segments
    p, k = result.plane.point, result.plane.normal
    B, G = np.asarray(result.cob, float), np.asarray(result.cog, float)
    pts = np.vstack([body.lo, body.hi, B, G])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    ext = np.maximum(hi - lo, 1e-9 * max(float(np.max(hi - lo)), 1.0))
    zpad = 0.08 * ext[2]
    pads = (0.06 * ext[1], 0.03 * ext[0])                   # section (y), profile (x)
    # Widths section : profile as the views' own (a buoy's are alike), from 1 : 1 to 1 : 2
    # (a ship's section stays readable); the axes' widths at 13 in (less the labels and
    # the legend), and the height each view needs there: the figure's follows the taller.
    ratio = min(max((ext[0] + 2 * pads[1]) / (ext[1] + 2 * pads[0]), 1.0), 2.0)
    widths = (9.6 / (1.0 + ratio), 9.6 * ratio / (1.0 + ratio))
    need = max(w * (ext[2] + 2 * zpad) / (ext[a] + 2 * pad)
               for w, a, pad in zip(widths, (1, 0), pads))
    fig, axes = subplots(1, 2, figsize=(13, min(max(need + 1.6, 3.2), 8.0)),
                         gridspec_kw={"width_ratios": [1, ratio]})
    views = ((axes[0], np.array([B[0], 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), (1, 2),
              "section at x = %s m" % fixed(B[0], 3), "y [m]", pads[0]),
             (axes[1], np.array([0.0, B[1], 0.0]), np.array([0.0, 1.0, 0.0]), (0, 2),
              "profile at y = %s m" % fixed(B[1], 3), "x [m]", pads[1]))
    span = float(np.max(ext))
    for ax, q, n, (i, j), name, xlabel, pad in views:
        seg = np.asarray(section_segments(body, q, n)).reshape(-1, 2, 3)
        # One line through every segment, NaN between them: one artist, not thousands.
        xy = np.full((len(seg), 3, 2), np.nan)
        xy[:, :2, 0], xy[:, :2, 1] = seg[:, :, i], seg[:, :, j]
        ax.plot(xy[:, :, 0].ravel(), xy[:, :, 1].ravel(), "-", color="k", lw=0.8,
                label="hull")
        # The waterline in this view: points r with r·n = q·n and (r − p)·k = 0.
        d = np.cross(n, k)
        if np.linalg.norm(d) > 1e-9:
            d = d / np.linalg.norm(d)
            # A point on both planes: least squares on the two plane equations.
            A = np.stack([n, k])
            b = np.array([q @ n, p @ k])
            r0 = np.linalg.lstsq(A, b, rcond=None)[0]
            t = np.array([-2.0, 2.0]) * span
            line = r0[None, :] + t[:, None] * d[None, :]
            ax.plot(line[:, i], line[:, j], "-", color="C0", lw=1.5, label="waterline")
        ax.plot([B[i]], [B[j]], "o", color="C0", label="B (centre of buoyancy)")
        ax.plot([G[i]], [G[j]], "s", color="C3", label="G (centre of gravity)")
        ax.set_xlim(lo[i] - pad, hi[i] + pad)
        ax.set_ylim(lo[j] - zpad, hi[j] + zpad)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("z [m]")
        ax.set_title(name, fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                   borderaxespad=0.0)
    fig.suptitle("Equilibrium: draft %s m, heel %s deg, trim %s deg, displacement %.2f t"
                 % (fixed(result.draft, 4), fixed(result.heel, 3), fixed(result.trim, 3),
                    result.displacement)
                 + (" — %s" % title if title else ""), fontsize=10)
    layout(fig)
    # Equal aspect leaves the views shorter than their slots: the title goes down to sit
    # just above them (the saved figure is cropped to what is drawn).
    renderer = fig.canvas.get_renderer()
    top = max(ax.get_tightbbox(renderer).y1 for ax in axes)
    sup = fig._suptitle
    sup.set_verticalalignment("bottom")
    sup.set_y(min((top + 0.08 * fig.dpi) / fig.bbox.height, 0.98))
    return fig
