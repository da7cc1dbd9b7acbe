"""The charts drawn beside the model: hydrostatic curves and the GZ curve with its criteria.

Charts lie in the document's XY plane beside the model, so that the Top view shows the
hull, its waterlines and the charts together: the hydrostatic curves above the model's
bounding box (on the port side, y > y_max), the GZ chart to the right of them. Each chart
curve carries its axis mapping as user text (``trihydro.chart.*``), so any program can
read a value back from a vertex: ``value = value0 + (P − origin)·xaxis / value_scale``
(:func:`read_chart_point`).

Numpy-free, like :mod:`trihydro.rhino.canvas`, which they draw on.
"""
from __future__ import annotations

import math

from ..errors import TrihydroError
from ..hydro.drafts import nice_step  # (the charts' tick steps; numpy-free)
from .canvas import (FAIL_COLOUR, NA_COLOUR, PASS_COLOUR, chart_size, finite, fmt, text_at,
                     text_height, use_layers, vadd, vcross, vdot, vscale, vsub, vunit)


#: Curve colours of the hydrostatic chart.
CURVE_COLOURS = {
    "displacement": (200, 30, 30, 255), "waterplane_area": (0, 150, 70, 255),
    "lcb": (30, 90, 220, 255), "lcf": (0, 170, 200, 255), "vcb": (140, 60, 200, 255),
    "kmt": (230, 120, 0, 255), "kml": (120, 80, 20, 255),
}

#: The hydrostatic chart's horizontal axes, fig. 7 style: draft up the vertical axis,
#: each quantity along a horizontal one. Lengths share a scale; KM_L, an order of
#: magnitude larger, has its own; displacement and waterplane area have one each, on top.
#: (name, side, row, quantities, label)
HYDRO_AXES = (
    ("length", "bottom", 0, ("lcb", "lcf", "vcb", "kmt"), "LCB, LCF, VCB, KM_T"),
    ("kml", "bottom", 1, ("kml",), "KM_L"),
    ("displacement", "top", 0, ("displacement",), "Displacement"),
    ("waterplane_area", "top", 1, ("waterplane_area",), "A_wp"),
)
LABELS = {"lcb": "LCB", "lcf": "LCF", "vcb": "VCB", "kmt": "KM_T", "kml": "KM_L",
          "displacement": "Disp.", "waterplane_area": "A_wp"}


def nice_range(lo, hi, n=6, include_zero=False):
    """(start, stop, step): round bounds around [lo, hi] and the tick step between them."""
    lo, hi = float(lo), float(hi)
    if include_zero:
        lo, hi = min(lo, 0.0), max(hi, 0.0)
    if hi - lo <= 1e-12 * max(1.0, abs(lo), abs(hi)):
        pad = abs(hi) * 0.1 or 1.0
        lo, hi = lo - pad, hi + pad
    step = nice_step(hi - lo, n)
    start = math.floor(lo / step + 1e-9) * step
    stop = math.ceil(hi / step - 1e-9) * step
    return start, stop, step


def ticks(start, stop, step):
    n = int(round((stop - start) / step))
    return [start + i * step for i in range(n + 1)]


class Axis:
    """A linear map of a value range onto a segment of the chart: p = (v − value0) · scale.

    Parameters
    ----------
    start, stop, step : float
        The axis' round bounds and tick step (value units).
    length : float
        Its length on the chart (document units).
    """

    def __init__(self, start, stop, step, length):
        self.start, self.stop, self.step = float(start), float(stop), float(step)
        self.length = float(length)
        self.scale = self.length / (self.stop - self.start)

    def map(self, v):
        return (float(v) - self.start) * self.scale

    def invert(self, p):
        return self.start + float(p) / self.scale

    def ticks(self):
        return ticks(self.start, self.stop, self.step)


class Frame:
    """A chart's plane: an origin and two unit axes in document space, (u, v) on it."""

    def __init__(self, origin, xaxis=(1.0, 0.0, 0.0), yaxis=(0.0, 1.0, 0.0)):
        self.origin = tuple(float(x) for x in origin)
        self.xaxis = vunit(xaxis)
        y = vsub(yaxis, vscale(self.xaxis, vdot(yaxis, self.xaxis)))
        self.yaxis = vunit(y)
        self.normal = vcross(self.xaxis, self.yaxis)

    def at(self, u, v):
        return vadd(self.origin, vadd(vscale(self.xaxis, u), vscale(self.yaxis, v)))

    def local(self, p):
        d = vsub(p, self.origin)
        return vdot(d, self.xaxis), vdot(d, self.yaxis)

    def user_text(self):
        return {"trihydro.chart.origin": list(self.origin),
                "trihydro.chart.xaxis": list(self.xaxis),
                "trihydro.chart.yaxis": list(self.yaxis)}


#: Distance between stacked axis rows, in text heights.
AXIS_ROW = 5.0


def chart_frame(bbox, units, slot=0):
    """The default frame of chart ``slot`` (0: hydrostatics, 1: GZ) beside the model.

    Both charts stand above the model's bounding box in the Top view (y beyond its
    largest y), the GZ chart to the right of the hydrostatic one, at fixed distances
    from the box, so that each command places its chart where the others expect it.
    """
    lo, hi = units.point(bbox[0]), units.point(bbox[1])
    w, h = chart_size(bbox, units)
    th = text_height(w)
    # Room under the frame for two rows of axes and their labels.
    below = 2 * AXIS_ROW * th + 3 * th
    y0 = hi[1] + 0.15 * w + below
    x0 = lo[0] + slot * (w + 0.45 * w)
    return Frame((x0, y0, hi[2]))


# ---------------------------------------------------------------------------------------
# Chart pieces

def _axis_line(doc, layer, frame, axis, side, row, title, th, color, vertical=False,
               offset=0.0, quantity="", unit=""):
    """One axis: its line, ticks, tick labels and title. ``side`` bottom/top/left."""
    ticklen = 0.6 * th
    ax_ut = {"trihydro.kind": "axis", "trihydro.quantity": quantity, "trihydro.unit": unit,
             "trihydro.start": axis.start, "trihydro.stop": axis.stop,
             "trihydro.step": axis.step}

    def tick_ut(t):
        return {"trihydro.kind": "tick", "trihydro.quantity": quantity, "trihydro.unit": unit,
                "trihydro.value": t}

    if vertical:
        u = offset
        a, b = frame.at(u, 0.0), frame.at(u, axis.length)
        doc.add_polyline(layer, [a, b], color=color, user_text=ax_ut)
        for t in axis.ticks():
            v = axis.map(t)
            doc.add_polyline(layer, [frame.at(u - ticklen, v), frame.at(u, v)], color=color,
                             user_text=tick_ut(t))
            text_at(doc, layer, fmt(t, axis.step), frame.at(u - ticklen - 0.5 * th, v), th,
                  frame.xaxis, "right", color=color, user_text={"trihydro.kind": "tick_label"})
        # Left of the frame's corner, clear of the top axes' tick labels.
        text_at(doc, layer, title, frame.at(u - 1.0 * th, axis.length + 1.8 * th), th,
              frame.xaxis, "right", color=color, user_text={"trihydro.kind": "axis_title"})
        return
    sign = -1.0 if side == "bottom" else 1.0
    v = offset + sign * row * AXIS_ROW * th
    a, b = frame.at(0.0, v), frame.at(axis.length, v)
    doc.add_polyline(layer, [a, b], color=color, user_text=ax_ut)
    for t in axis.ticks():
        u = axis.map(t)
        doc.add_polyline(layer, [frame.at(u, v), frame.at(u, v + sign * ticklen)],
                         color=color, user_text=tick_ut(t))
        doc.add_text(layer, fmt(t, axis.step), frame.at(u, v + sign * (ticklen + 1.2 * th)),
                     th, color=color, user_text={"trihydro.kind": "tick_label"})
    text_at(doc, layer, title, frame.at(axis.length + 1.5 * th, v), th, frame.xaxis, "left",
          color=color, user_text={"trihydro.kind": "axis_title"})


def _mapping_text(frame, axis_u, axis_v, what_u, what_v, unit_u, unit_v):
    d = frame.user_text()
    d.update({"trihydro.chart.x": what_u, "trihydro.chart.x_unit": unit_u,
              "trihydro.chart.x_value0": axis_u.start, "trihydro.chart.x_scale": axis_u.scale,
              "trihydro.chart.y": what_v, "trihydro.chart.y_unit": unit_v,
              "trihydro.chart.y_value0": axis_v.start, "trihydro.chart.y_scale": axis_v.scale})
    return d


def read_chart_point(user_text, point):
    """Invert a chart curve's mapping: (x value, y value) of a vertex, from its user text.

    Parameters
    ----------
    user_text : dict
        The curve's user text (``trihydro.chart.*`` keys; values as strings or numbers).
    point : sequence of 3 floats
        A vertex of the curve (document units).
    """
    def vec(k):
        v = user_text[k]
        return tuple(float(x) for x in (v.split(",") if isinstance(v, str) else v))

    frame = Frame(vec("trihydro.chart.origin"), vec("trihydro.chart.xaxis"),
                  vec("trihydro.chart.yaxis"))
    u, v = frame.local(point)
    x = float(user_text["trihydro.chart.x_value0"]) + u / float(user_text["trihydro.chart.x_scale"])
    y = float(user_text["trihydro.chart.y_value0"]) + v / float(user_text["trihydro.chart.y_scale"])
    return x, y


# ---------------------------------------------------------------------------------------
# Hydrostatics: the curves chart

def hydrostatic_chart(doc, result, frame=None):
    """The hydrostatic-curves chart: draft up, quantities along four horizontal scales.

    Parameters
    ----------
    doc : Document
    result : dict
        A ``hydrostatics`` result of :mod:`trihydro.service.protocol` (``rows``, ``units``,
        ``bbox``), metres.
    frame : Frame, optional
        Where to put the chart (default :func:`chart_frame` slot 0).

    Returns
    -------
    dict
        ``frame``, ``width``, ``height``, ``draft_axis`` and ``axes`` ({name: Axis}),
        document units.
    """
    rows = result.get("rows") or []
    if len(rows) < 2:
        raise TrihydroError("hydrostatic chart: at least two drafts are needed (got %d)"
                            % len(rows))
    u = doc.units
    eu = result.get("units") or {}
    if frame is None:
        frame = chart_frame(result["bbox"], u, 0)
    w, h = chart_size(result["bbox"], u)
    th = text_height(w)
    (chart_layer, chart_col), (curve_layer, _) = use_layers(doc, "hydro_chart",
                                                             "hydro_curves")
    drafts = [u.length(r["draft"]) for r in rows]
    d0, d1, ds = nice_range(min(drafts), max(drafts), 6)
    dax = Axis(d0, d1, ds, h)
    axes = {}
    for name, side, row, keys, title in HYDRO_AXES:
        unit = eu.get(keys[0], "m")
        vals = [u.value(r.get(k), unit) for r in rows for k in keys]
        vals = [v for v in vals if finite(v)]
        if not vals:
            continue
        s0, s1, ss = nice_range(min(vals), max(vals), 6, include_zero=True)
        axes[name] = (Axis(s0, s1, ss, w), side, row, keys, title, unit)
    # Frame and grid.
    doc.add_polyline(chart_layer, [frame.at(0, 0), frame.at(w, 0), frame.at(w, h),
                                   frame.at(0, h)], closed=True, color=chart_col,
                     user_text={"trihydro.kind": "chart_frame",
                                "trihydro.chart": "hydrostatics",
                                "trihydro.quantity": "hydrostatic curves",
                                "trihydro.unit": u.unit,
                                "trihydro.drafts": [r["draft"] for r in rows],
                                "trihydro.rho": result.get("rho"),
                                "trihydro.units": u.unit})
    grid = (200, 200, 200, 255)
    for t in dax.ticks()[1:-1]:
        v = dax.map(t)
        doc.add_polyline(chart_layer, [frame.at(0, v), frame.at(w, v)], color=grid,
                         user_text={"trihydro.kind": "grid", "trihydro.quantity": "draft",
                                    "trihydro.value": t, "trihydro.unit": u.unit})
    _axis_line(doc, chart_layer, frame, dax, "left", 0, "Draft T [%s]" % u.unit, th,
               chart_col, vertical=True, quantity="draft", unit=u.unit)
    for name, (ax, side, row, keys, title, unit) in axes.items():
        _axis_line(doc, chart_layer, frame, ax, side, row, "%s [%s]" % (title, u.label(unit)),
                   th, chart_col, offset=0.0 if side == "bottom" else h,
                   quantity=",".join(keys), unit=u.label(unit))
    # One polyline per quantity; a NaN value breaks it.
    for name, (ax, side, row, keys, title, unit) in axes.items():
        for key in keys:
            col = CURVE_COLOURS.get(key, (0, 0, 0, 255))
            ut = _mapping_text(frame, ax, dax, key, "draft", u.label(unit), u.unit)
            ut.update({"trihydro.kind": "hydrostatic_curve", "trihydro.quantity": key,
                       "trihydro.unit": u.label(unit), "trihydro.axis": name})
            pieces, cur = [], []
            for r, d in zip(rows, drafts):
                val = u.value(r.get(key), unit)
                if finite(val):
                    cur.append(frame.at(ax.map(val), dax.map(d)))
                elif cur:
                    pieces.append(cur)
                    cur = []
            if cur:
                pieces.append(cur)
            for pts in pieces:
                if len(pts) >= 2:
                    doc.add_polyline(curve_layer, pts, color=col, name=LABELS.get(key, key),
                                     user_text=ut)
            if pieces and pieces[-1]:
                end = pieces[-1][-1]
                # Staggered, so that labels of curves ending close together stay apart.
                lift = (1.2 + 1.4 * (list(CURVE_COLOURS).index(key) % 3)) * th \
                    if key in CURVE_COLOURS else 1.2 * th
                doc.add_text(curve_layer, LABELS.get(key, key),
                             vadd(end, vscale(frame.yaxis, lift)), th, color=col,
                             user_text={"trihydro.kind": "curve_label",
                                        "trihydro.quantity": key})
    doc.add_text(chart_layer, "Hydrostatic curves, rho = %s t/m3" % fmt(result.get("rho")),
                 frame.at(0.5 * w, h + (2 * AXIS_ROW + 2.5) * th), 1.4 * th, color=chart_col,
                 user_text={"trihydro.kind": "chart_title"})
    return {"frame": frame, "width": w, "height": h, "text_height": th, "draft_axis": dax,
            "axes": {k: v[0] for k, v in axes.items()}}


# ---------------------------------------------------------------------------------------
# GZ: the curve, GZmax, θf and the criteria

def _interp(x, xs, ys):
    """Linear interpolation of (xs, ys) at x, xs increasing (no numpy inside Rhino)."""
    for i in range(1, len(xs)):
        if x <= xs[i]:
            t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]) if xs[i] > xs[i - 1] else 0.0
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return ys[-1]


def gz_chart(doc, result, frame=None):
    """The GZ chart (heel along, GZ up) with GZmax, θf, GM0 and the criteria results.

    Parameters
    ----------
    result : dict
        A ``gz`` result: ``curve`` {heel, gz}, ``summary``, ``criteria`` rows, ``bbox``.
    """
    u = doc.units
    heel = [float(h) for h in result["curve"]["heel"]]
    gz = [u.length(g) for g in result["curve"]["gz"]]
    if len(heel) < 2:
        raise TrihydroError("GZ chart: at least two heels are needed (got %d)" % len(heel))
    s = result.get("summary") or {}
    if frame is None:
        frame = chart_frame(result["bbox"], u, 1)
    w, h = chart_size(result["bbox"], u)
    th = text_height(w)
    (ch_layer, ch_col), (cv_layer, cv_col), (cr_layer, cr_col) = use_layers(
        doc, "gz_chart", "gz_curve", "gz_criteria")
    hx = Axis(*nice_range(min(heel), max(heel), 8, include_zero=True), length=w)
    gy = Axis(*nice_range(min(gz), max(gz), 6, include_zero=True), length=h)
    doc.add_polyline(ch_layer, [frame.at(0, 0), frame.at(w, 0), frame.at(w, h),
                                frame.at(0, h)], closed=True, color=ch_col,
                     user_text={"trihydro.kind": "chart_frame", "trihydro.chart": "gz",
                                "trihydro.quantity": "GZ curve", "trihydro.unit": u.unit,
                                "trihydro.units": u.unit})
    _axis_line(doc, ch_layer, frame, hx, "bottom", 0, "Heel [deg]", th, ch_col,
               quantity="heel", unit="deg")
    _axis_line(doc, ch_layer, frame, gy, "left", 0, "GZ [%s]" % u.unit, th, ch_col,
               vertical=True, quantity="gz", unit=u.unit)
    zero = gy.map(0.0)
    doc.add_polyline(ch_layer, [frame.at(0, zero), frame.at(w, zero)], color=ch_col,
                     user_text={"trihydro.kind": "zero_line", "trihydro.quantity": "gz",
                                "trihydro.value": 0.0, "trihydro.unit": u.unit})
    ut = _mapping_text(frame, hx, gy, "heel", "gz", "deg", u.unit)
    ut.update({"trihydro.kind": "gz_curve", "trihydro.quantity": "gz", "trihydro.unit": u.unit,
               "trihydro.displacement": s.get("displacement"),
               "trihydro.kg": u.length(s.get("kg"))})
    doc.add_polyline(cv_layer, [frame.at(hx.map(a), gy.map(g)) for a, g in zip(heel, gz)],
                     color=cv_col, name="GZ", user_text=ut)

    # GM: the tangent at the equilibrium heel φe (0° upright, the list otherwise),
    # GZ = GZ(φe) + GM (φ − φe) (rad), drawn up to one radian beyond φe. The segment is
    # cut where it leaves the chart, in heel and GZ alike, so the slope stays GM.
    gm0 = u.length(s.get("gm0"))
    if finite(gm0):
        ph0 = float(s.get("list_angle") or 0.0)
        g0 = _interp(ph0, heel, gz) if heel[0] <= ph0 <= heel[-1] else 0.0
        a1 = min(ph0 + math.degrees(1.0), hx.stop)
        g1 = g0 + gm0 * math.radians(a1 - ph0)
        lim = gy.stop if g1 > g0 else gy.start
        if (g1 - lim) * (g0 - lim) < 0 or g1 == lim:
            a1 = ph0 + math.degrees((lim - g0) / gm0)
            g1 = lim
        pts = [frame.at(hx.map(ph0), gy.map(g0)), frame.at(hx.map(a1), gy.map(g1))]
        doc.add_polyline(ch_layer, pts, color=(150, 150, 150, 255), name="GM0 tangent",
                         user_text={"trihydro.kind": "gm0_tangent", "trihydro.quantity": "gm0",
                                    "trihydro.value": gm0, "trihydro.unit": u.unit,
                                    "trihydro.units": u.unit})
        text_at(doc, ch_layer, "GM0 = %s %s" % (fmt(gm0, digits=4), u.unit),
              vadd(pts[1], vscale(frame.xaxis, th)), th, frame.xaxis, "left",
              color=(150, 150, 150, 255), user_text={"trihydro.kind": "label",
                                                     "trihydro.quantity": "gm0"})
    gzmax, tmax = u.length(s.get("gz_max")), s.get("theta_max")
    if finite(gzmax) and finite(tmax):
        p = frame.at(hx.map(tmax), gy.map(gzmax))
        doc.add_point(cv_layer, p, color=cv_col, name="GZmax",
                      user_text={"trihydro.kind": "mark", "trihydro.quantity": "gz_max",
                                 "trihydro.value": gzmax, "trihydro.heel": tmax,
                                 "trihydro.units": u.unit})
        doc.add_text(cv_layer, "GZmax = %s %s at %s deg" % (fmt(gzmax, digits=4), u.unit,
                                                           fmt(tmax, digits=4)),
                     vadd(p, vscale(frame.yaxis, 1.5 * th)), th, color=cv_col,
                     user_text={"trihydro.kind": "label", "trihydro.quantity": "gz_max"})
    # Vertical marks: the angles the criteria integrate to, θf, θd and θv.
    marks = [(30.0, "30 deg", "angle"), (40.0, "40 deg", "angle")]
    for key, label in (("theta_f", "theta_f"), ("theta_d", "theta_d"), ("theta_v", "theta_v")):
        if finite(s.get(key)):
            marks.append((float(s[key]), "%s = %s deg" % (label, fmt(s[key], digits=4)), key))
    marks.sort()
    for i, (ang, label, key) in enumerate(marks):
        if not (hx.start <= ang <= hx.stop):
            continue
        x = hx.map(ang)
        col = (210, 20, 20, 255) if key == "theta_f" else (120, 120, 120, 255)
        doc.add_polyline(cr_layer, [frame.at(x, 0.0), frame.at(x, h)], color=col, name=label,
                         user_text={"trihydro.kind": "angle_mark", "trihydro.quantity": key,
                                    "trihydro.heel": ang, "trihydro.unit": "deg"})
        doc.add_text(cr_layer, label, frame.at(x, h + (1.2 + 1.4 * (i % 3)) * th), th, color=col,
                     user_text={"trihydro.kind": "label", "trihydro.quantity": key})
    # The criteria results, one line each, right of the chart.
    rows = result.get("criteria") or []
    x0 = w + 10.0 * th
    tally = [sum(1 for r in rows if r.get("passed") is v) for v in (True, False, None)]
    text_at(doc, cr_layer, "Criteria (%s): %s; %d pass, %d fail, %d not evaluated" % (
        result.get("criteria_source") or "IS 2008", _verdict(result.get("passed")), *tally),
          frame.at(x0, h), 1.2 * th, frame.xaxis, "left",
          color=_verdict_colour(result.get("passed")),
          user_text={"trihydro.kind": "criteria_title",
                     "trihydro.passed": _verdict(result.get("passed"))})
    if result.get("criteria_error"):
        text_at(doc, cr_layer, "not evaluated: %s" % result["criteria_error"],
              frame.at(x0, h - 3.0 * th), th, frame.xaxis, "left", color=NA_COLOUR,
              user_text={"trihydro.kind": "criteria_error"})
    for i, r in enumerate(rows):
        v = h - (i + 1.5) * 2.0 * th
        cmp = r.get("compare", ">=")
        text = "%s  %s: %s %s %s %s" % (_verdict(r.get("passed")), r.get("id"),
                                         fmt(r.get("actual"), digits=4), cmp,
                                         fmt(r.get("required"), digits=4), r.get("unit") or "")
        text_at(doc, cr_layer, text, frame.at(x0, v), th, frame.xaxis, "left",
              color=_verdict_colour(r.get("passed")), name=str(r.get("id")),
              user_text={"trihydro.kind": "criterion", "trihydro.id": r.get("id"),
                         "trihydro.required": r.get("required"),
                         "trihydro.actual": r.get("actual"),
                         "trihydro.unit": r.get("unit") or "",
                         "trihydro.passed": _verdict(r.get("passed"))})
    doc.add_text(ch_layer, "GZ curve: disp. %s t, KG = %s %s, trim %s" % (
        fmt(s.get("displacement"), digits=6), fmt(u.length(s.get("kg")), digits=4), u.unit,
        s.get("trim_mode", "free")), frame.at(0.5 * w, h + 6.5 * th), 1.4 * th, color=ch_col,
        user_text={"trihydro.kind": "chart_title"})
    return {"frame": frame, "width": w, "height": h, "text_height": th, "heel_axis": hx,
            "gz_axis": gy}


def _verdict(passed):
    return "PASS" if passed is True else "FAIL" if passed is False else "n/a"


def _verdict_colour(passed):
    return PASS_COLOUR if passed is True else FAIL_COLOUR if passed is False else NA_COLOUR
