"""Drawing results back into a Rhino document, headless or live, with one set of code.

Everything here draws into a *document adapter* (:class:`Document`): a small protocol of
five operations, ``add_layer``, ``clear_layer``, ``add_polyline``, ``add_point`` and
``add_text``, plus the document's length unit. Two adapters implement it:

- :class:`trihydro.rhino.file3dm.File3dmDocument`, over a rhino3dm ``File3dm`` through the
  writer functions there (``trihydro draw``, headless);
- ``trihydro_rhino.rhinodoc.RhinoDocDocument`` in the Rhino plugin, over a live
  ``RhinoDoc`` (RhinoCommon; it lives in ``plugin/`` because only Rhino can import it).

The drawing functions take the engine's **JSON results** (what
:mod:`trihydro.service.protocol` returns, in metres, body axes), so the in-process and the
subprocess engines draw the same thing. Results are scaled to document units on the way
out: positions by 1 / (metres per unit), and the values written as labels and user text
by their dimension (a length in mm in a millimetre document, an area in mm², a mass in t).

The charts are in :mod:`trihydro.rhino.charts`; the adapter protocol, the units and the
layers in :mod:`trihydro.rhino.canvas` (the protocol's names are this module's too: the
plugin imports one drawing module). None of the three imports numpy or Rhino, nor any part
of trihydro but its errors, unit table and tick steps: a Rhino whose Python cannot load
numpy can still draw what a subprocess engine computed.

Layers (all under ``TriHydro``, which :func:`trihydro.rhino.file3dm.load_3dm` ignores) are
cleared before each drawing, so re-running replaces a drawing instead of adding a copy.
"""
from __future__ import annotations

import math

# The adapter protocol, units and user text are part of the drawing library's interface.
from .canvas import (DAMAGE_LAYERS, GROUPS, LAYERS, Document, RecordingDocument,  # noqa: F401
                     Units, chart_size, fmt, text_at, text_height, text_values, use_layers,
                     vadd, vscale)
from .charts import gz_chart, hydrostatic_chart


# ---------------------------------------------------------------------------------------
# Hydrostatics: the waterlines (and the chart)

def waterlines(doc, result):
    """The waterline loops of each draft, closed polylines on the hull.

    Each loop carries user text: the draft, heel and trim, and the waterplane area of its
    whole draft (all loops together), in document units.
    """
    u = doc.units
    (layer, col), = use_layers(doc, "waterlines")
    eu = result.get("units") or {}
    n = 0
    for r in result.get("rows") or []:
        for i, lp in enumerate(r.get("loops") or []):
            if len(lp) < 3:
                continue
            doc.add_polyline(layer, u.points(lp), closed=True, color=col,
                             name="WL %s" % fmt(u.length(r["draft"]), digits=6),
                             user_text={"trihydro.kind": "waterline",
                                        "trihydro.quantity": "waterline",
                                        "trihydro.unit": u.unit,
                                        "trihydro.draft": u.length(r["draft"]),
                                        "trihydro.heel": r.get("heel", 0.0),
                                        "trihydro.trim": r.get("trim", 0.0),
                                        "trihydro.waterplane_area": u.value(
                                            r["waterplane_area"],
                                            eu.get("waterplane_area", "m2")),
                                        "trihydro.loop": i, "trihydro.units": u.unit,
                                        "trihydro.area_unit": u.label("m2")})
            n += 1
    return n


def draw_hydrostatics(doc, result, frame=None, chart=True, lines=True):
    """Replace the hydrostatics drawing: the curves chart and the waterlines.

    A single draft has waterlines but no curves: the chart is then left out.
    """
    doc.clear_layer(GROUPS["hydrostatics"])
    out = {"chart": None}
    if chart and len(result.get("rows") or []) >= 2:
        out["chart"] = hydrostatic_chart(doc, result, frame)
    if lines:
        out["waterlines"] = waterlines(doc, result)
    return out


# ---------------------------------------------------------------------------------------
# Equilibrium: the floating waterplane, its loops, B, G and M

def draw_equilibrium(doc, result):
    """Replace the equilibrium drawing.

    Parameters
    ----------
    result : dict
        An ``equilibrium`` result: ``waterplane_outline`` (4 corners), ``loops``,
        ``cob``, ``cog``, ``metacentre``, the attitude and GM (metres).
    """
    doc.clear_layer(GROUPS["equilibrium"])
    u = doc.units
    w, _ = chart_size(result["bbox"], u)
    th = text_height(w)
    (wp_layer, wp_col), (lp_layer, lp_col), (pt_layer, pt_col) = use_layers(
        doc, "eq_plane", "eq_loops", "eq_points")
    att = {"trihydro.draft": u.length(result.get("draft")), "trihydro.heel": result["heel"],
           "trihydro.trim": result["trim"], "trihydro.displacement": result["displacement"],
           "trihydro.units": u.unit}
    wp = result["waterplane"]
    ut = dict(att)
    ut.update({"trihydro.kind": "waterplane", "trihydro.quantity": "waterplane",
               "trihydro.unit": u.unit, "trihydro.point": list(u.point(wp["point"])),
               "trihydro.normal": list(wp["normal"])})
    doc.add_polyline(wp_layer, u.points(result["waterplane_outline"]), closed=True,
                     color=wp_col, name="Waterplane", user_text=ut)
    for i, lp in enumerate(result.get("loops") or []):
        if len(lp) >= 3:
            ut = dict(att)
            ut.update({"trihydro.kind": "equilibrium_waterline", "trihydro.loop": i,
                       "trihydro.quantity": "waterline", "trihydro.unit": u.unit})
            doc.add_polyline(lp_layer, u.points(lp), closed=True, color=lp_col,
                             name="Floating waterline", user_text=ut)
    up = tuple(wp["normal"])
    # Coordinates to a ten-thousandth of the model's size: 35.78, not 35.7800000001.
    cstep = 10.0 ** (math.floor(math.log10(w)) - 4) if w > 0 else 1e-3
    # B, G and M are nearly on one vertical: their labels go to different sides in plan.
    sides = {"cob": (-1.0, -1.0), "cog": (1.0, 1.0), "metacentre": (1.0, -1.0)}
    for key, label, what in (("cob", "B", "centre of buoyancy"),
                             ("cog", "G", "centre of gravity"),
                             ("metacentre", "M", "transverse metacentre")):
        p = result.get(key)
        if p is None:
            continue
        q = u.point(p)
        sx, sy = sides[key]
        doc.add_point(pt_layer, q, color=pt_col, name=label,
                      user_text={"trihydro.kind": "centre", "trihydro.quantity": key,
                                 "trihydro.what": what, "trihydro.position": list(q),
                                 "trihydro.units": u.unit})
        text = "%s (%s, %s, %s)" % ((label,) + tuple(fmt(c, cstep) for c in q))
        at = vadd(vadd(q, vscale(up, 1.5 * th)), (0.0, sy * 2.0 * th, 0.0))
        text_at(doc, pt_layer, text, vadd(at, (sx * th, 0.0, 0.0)), th, (1.0, 0.0, 0.0),
              "left" if sx > 0 else "right", color=pt_col,
              user_text={"trihydro.kind": "label", "trihydro.quantity": key})
    if result.get("cob") is not None and result.get("metacentre") is not None:
        doc.add_polyline(pt_layer, [u.point(result["cob"]), u.point(result["metacentre"])],
                         color=pt_col, name="BM",
                         user_text={"trihydro.kind": "bm", "trihydro.quantity": "bmt",
                                    "trihydro.value": u.length(result.get("bmt")),
                                    "trihydro.unit": u.unit, "trihydro.units": u.unit})
    c0, c1 = (u.point(c) for c in result["waterplane_outline"][:2])
    corner = vscale(vadd(c0, c1), 0.5)
    text = ("Equilibrium: T = %s %s, heel %s deg, trim %s deg, disp. %s t, GM_T = %s %s"
            % (fmt(u.length(result.get("draft")), digits=5), u.unit,
               fmt(result["heel"], 0.001), fmt(result["trim"], 0.001),
               fmt(result["displacement"], digits=6), fmt(u.length(result["gmt"]), digits=4),
               u.unit))
    doc.add_text(wp_layer, text, vadd(corner, (0.0, -2.0 * th, 0.0)), th, color=wp_col,
                 user_text={"trihydro.kind": "summary"})
    return {"text_height": th}


# ---------------------------------------------------------------------------------------
# GZ

def draw_gz(doc, result, frame=None):
    """Replace the GZ drawing."""
    doc.clear_layer(GROUPS["gz"])
    return gz_chart(doc, result, frame)


# ---------------------------------------------------------------------------------------
# Tanks: the free surfaces of a loading condition

def draw_free_surfaces(doc, result):
    """Replace the tanks drawing: each free surface's loops and each fluid's centre.

    Parameters
    ----------
    result : dict
        A ``tanks`` result: ``tanks`` [{name, status, fill, loops, cog, fsm_t, ...}].
    """
    doc.clear_layer(GROUPS["tanks"])
    u = doc.units
    w, _ = chart_size(result["bbox"], u)
    th = text_height(w)
    (fs_layer, fs_col), (pt_layer, pt_col) = use_layers(doc, "fs_surfaces", "fs_points")
    n = 0
    for t in result.get("tanks") or []:
        info = {"trihydro.tank": t["name"], "trihydro.status": t["status"],
                "trihydro.fill": t.get("fill"), "trihydro.mass": t.get("mass"),
                "trihydro.volume": u.value(t.get("volume"), "m3"),
                "trihydro.fsm_t": u.length(t.get("fsm_t")),
                "trihydro.density": t.get("density"), "trihydro.units": u.unit}
        for i, lp in enumerate(t.get("loops") or []):
            if len(lp) >= 3:
                ut = dict(info)
                ut.update({"trihydro.kind": "free_surface", "trihydro.loop": i,
                           "trihydro.quantity": "free surface", "trihydro.unit": u.unit})
                doc.add_polyline(fs_layer, u.points(lp), closed=True, color=fs_col,
                                 name="%s free surface" % t["name"], user_text=ut)
                n += 1
        if t.get("cog") is not None and (t.get("mass") or 0) > 0:
            q = u.point(t["cog"])
            ut = dict(info)
            ut.update({"trihydro.kind": "fluid_centre", "trihydro.position": list(q)})
            doc.add_point(pt_layer, q, color=pt_col, name="%s G" % t["name"], user_text=ut)
            doc.add_text(pt_layer, "%s %s %%, FSM %s t.%s" % (
                t["name"], fmt(100.0 * (t.get("fill") or 0.0), digits=3),
                fmt(u.length(t.get("fsm_t")), digits=4), u.unit), vadd(q, (0.0, 0.0, 1.5 * th)),
                th, color=pt_col, user_text={"trihydro.kind": "label",
                                             "trihydro.tank": t["name"]})
    return n


def draw_all(doc, results):
    """Draw every result present in ``results`` {"hydrostatics", "equilibrium", "gz",
    "tanks"}; returns what each drawing returned."""
    out = {}
    if results.get("hydrostatics"):
        out["hydrostatics"] = draw_hydrostatics(doc, results["hydrostatics"])
    if results.get("equilibrium"):
        out["equilibrium"] = draw_equilibrium(doc, results["equilibrium"])
    if results.get("gz"):
        out["gz"] = draw_gz(doc, results["gz"])
    if results.get("tanks"):
        out["tanks"] = draw_free_surfaces(doc, results["tanks"])
    return out


# ---------------------------------------------------------------------------------------
# Damage: each case's waterplane and its flooded spaces' wet parts

def damage_layer(case_name, what):
    """``TriHydro::Damage::<case>::Waterplane`` or ``...::Flooded`` (``::`` in a case name
    would make sublayers: it is replaced)."""
    name = str(case_name).replace("::", "_").strip() or "case"
    return "%s::%s::%s" % (GROUPS["damage"], name, DAMAGE_LAYERS[what][0])


def draw_damage(doc, result):
    """Replace the damage drawing: for each case, on ``TriHydro::Damage::<case>``, the
    damaged waterplane (its outline and the hulls' waterlines) and each flooded space's
    wet part (its floodwater surface and its edges under water).

    Parameters
    ----------
    result : dict
        A ``damage`` result: ``cases`` [{name, status, equilibrium, drawing: {
        waterplane_outline, loops, spaces: [{name, loops, edges, permeability}]}}].

    Returns
    -------
    dict: case name -> number of objects drawn.
    """
    doc.clear_layer(GROUPS["damage"])
    u = doc.units
    w, _ = chart_size(result["bbox"], u)
    th = text_height(w)
    out = {}
    for c in result.get("cases") or []:
        dr = c.get("drawing")
        if not dr:
            out[c["name"]] = 0
            continue
        eq = c["equilibrium"]
        wl, wcol = damage_layer(c["name"], "plane"), DAMAGE_LAYERS["plane"][1]
        fl, fcol = damage_layer(c["name"], "flooded"), DAMAGE_LAYERS["flooded"][1]
        doc.add_layer(wl, wcol)
        doc.add_layer(fl, fcol)
        verdict = {True: "pass", False: "FAIL"}.get(c.get("passed"), "-")
        att = {"trihydro.case": c["name"], "trihydro.status": c["status"],
               "trihydro.draft": u.length(eq.get("draft")), "trihydro.heel": eq["heel"],
               "trihydro.trim": eq["trim"], "trihydro.gm": u.length(c.get("gm")),
               "trihydro.method": (c.get("methods") or {}).get("equilibrium", ""),
               "trihydro.verdict": verdict, "trihydro.units": u.unit}
        n = 0
        ut = dict(att, **{"trihydro.kind": "damage_waterplane",
                          "trihydro.point": list(u.point(eq["waterplane"]["point"])),
                          "trihydro.normal": list(eq["waterplane"]["normal"])})
        doc.add_polyline(wl, u.points(dr["waterplane_outline"]), closed=True, color=wcol,
                         name="%s waterplane" % c["name"], user_text=ut)
        n += 1
        for i, lp in enumerate(dr.get("loops") or []):
            if len(lp) >= 3:
                doc.add_polyline(wl, u.points(lp), closed=True, color=wcol,
                                 name="%s waterline" % c["name"],
                                 user_text=dict(att, **{"trihydro.kind": "damage_waterline",
                                                        "trihydro.loop": i}))
                n += 1
        for sp in dr.get("spaces") or []:
            info = dict(att, **{"trihydro.space": sp["name"],
                                "trihydro.permeability": sp.get("permeability"),
                                "trihydro.floodwater": u.value(sp.get("floodwater"), "m3")})
            for i, lp in enumerate(sp.get("loops") or []):
                if len(lp) >= 3:
                    doc.add_polyline(fl, u.points(lp), closed=True, color=fcol,
                                     name="%s floodwater surface" % sp["name"],
                                     user_text=dict(info, **{"trihydro.kind": "floodwater_surface",
                                                             "trihydro.loop": i}))
                    n += 1
            for seg in sp.get("edges") or []:
                doc.add_polyline(fl, u.points(seg), color=fcol, name="%s wet edge" % sp["name"],
                                 user_text=dict(info, **{"trihydro.kind": "flooded_edge"}))
                n += 1
        c0, c1 = (u.point(p) for p in dr["waterplane_outline"][:2])
        text = ("%s: %s, T = %s %s, heel %s deg, trim %s deg, GM %s %s, %s" % (
            c["name"], c["status"], fmt(u.length(eq.get("draft")), digits=5), u.unit,
            fmt(eq["heel"], 0.001), fmt(eq["trim"], 0.001), fmt(u.length(c.get("gm")), digits=4),
            u.unit, verdict))
        doc.add_text(wl, text, vadd(vscale(vadd(c0, c1), 0.5), (0.0, -2.0 * th, 0.0)), th,
                     color=wcol, user_text=dict(att, **{"trihydro.kind": "summary"}))
        out[c["name"]] = n + 1
    return out
