"""Form coefficients per hull: each demihull's own L, B and T beside the overall ones.

The overall coefficients of a multihull divide by the envelope of all its hulls: a
trimaran's C_B on its overall beam is 0.16, a semi-submersible's C_P 1.7. They describe
no hull. Per hull (one wet hull component at the condition's waterplane):

    C_B = ∇_i / (L_i B_i T_i),   C_WP = A_wp,i / (L_i B_i),
    C_M = A_M,i / (B_i T_i),     C_P = ∇_i / (A_M,i L_i) = C_B / C_M,

with L_i, B_i the hull's own waterline length and breadth (along the plane's axes), T_i
the depth of its deepest wet point below the waterplane, a point below the baseline
(:func:`~trihydro.hydro.form.keel_level`) taken as on it (a keel fin does not count, as
in the overall T), and A_M,i its submerged section at its own mid-length. Hull
components that touch under water at the plane (coincident faces facing each other: a
bottom and its topside, a bulb on its hull) are one hull, named by their names joined
with "+" (:func:`hull_groups`), so that splitting a hull into touching parts changes no
coefficient; a contact above the water (a dry bridge deck on two demihulls) joins
nothing. A hull wholly under water (a pontoon) has no waterplane: its
coefficients are None. The weather criterion (2008 IS Code 2.3) uses C_B in its X2
table: for one wet hull the overall value, for several the main hull's (the largest
displaced volume among the hulls that cross the waterplane), and says so.
"""
from __future__ import annotations

import contextlib
import math

import numpy as np

from ..errors import muted, note
from ..hydro.body import Body
from ..hydro.dry import heights
from ..hydro.form import KEEL_NOTE, above_one, keel_level
from ..hydro.kernel import RHO_SEA, hydrostatics, upright_table
from ..hydro.sections import section_segments, submerged_section_areas

__all__ = ["hull_groups", "hull_coefficients", "hull_coefficient_rows",
           "criteria_block_coefficient",
           "overall_coefficient_notes", "add_hull_coefficients"]

#: The keys of one hull's record.
HULL_KEYS = ("name", "volume", "lwl", "bwl", "draft", "waterplane_area", "midship_area",
             "cb", "cm", "cp", "cwp", "submerged")


def hull_groups(body, plane=None):
    """The hulls of ``body``: its hull components, those that touch (under water at
    ``plane``, if given) joined into one, and the separate closed shells of one component
    (a catamaran meshed as one) apart (:func:`trihydro.hydro.hullparts.hull_components`).

    Returns
    -------
    list of (str, list of Component)
        Each hull's name (its components' names joined with "+") and components, in the
        order of the body's hull components.
    """
    from ..hydro.hullparts import hull_components
    return hull_components(body, plane)


def _ratio(a, b):
    return float(a / b) if b > 0 else None


def _record(name, h, depth, am=None):
    """One hull's record from its own hydrostatics ``h`` and its depth T_i (m);
    ``am`` its midship area, if not ``h``'s."""
    lwl, bwl = float(h.lwl), float(h.bwl)
    am = float(h.midship_area if am is None else am)
    wet = h.waterplane_area > 0 and lwl > 0 and bwl > 0
    v = float(h.volume)
    return {"name": name, "volume": v, "lwl": lwl, "bwl": bwl, "draft": float(depth),
            "waterplane_area": float(h.waterplane_area), "midship_area": am,
            "cb": _ratio(v, lwl * bwl * depth) if wet else None,
            "cm": _ratio(am, bwl * depth) if wet else None,
            "cp": _ratio(v, am * lwl) if wet else None,
            "cwp": _ratio(h.waterplane_area, lwl * bwl) if wet else None,
            "submerged": not wet}


def hull_coefficients(body, plane, rho=RHO_SEA):
    """Per wet hull component at ``plane``: the keys of :data:`HULL_KEYS`.

    Parameters
    ----------
    body : Body
    plane : Plane
        The waterplane of the condition.

    Returns
    -------
    list of dict
        One per hull component that is at least partly under water, in the body's order.
    """
    return hull_coefficient_rows(body, [plane], rho)[0]


def hull_coefficient_rows(body, planes, rho=RHO_SEA, results=None):
    """:func:`hull_coefficients` at many waterplanes, shape (P,) of lists.

    Level planes (an upright table) go through one vectorised
    :func:`~trihydro.hydro.kernel.upright_table` per hull over the drafts that cut it;
    other planes (and hulls wholly under water) one hydrostatics each. ``results``, the
    body's own hydrostatics at ``planes``, serve a body of one hull whose reference
    station is its own mid-length (the default): nothing is computed twice.
    """
    from ..hydro.hullparts import hull_components, hull_pieces
    planes = list(planes)
    out = [[] for _ in planes]
    # The hulls depend on the plane (a contact joins only under water): the planes of
    # one grouping are done together.
    parts = {}
    for i, p in enumerate(planes):
        pieces = hull_pieces(body, p)
        key = tuple(tuple((c, tuple(sh.tolist())) for c, sh in g) for g in pieces)
        parts.setdefault(key, (pieces, []))[1].append(i)
    for pieces, idx in parts.values():
        groups = hull_components(body, pieces=pieces)
        sub = [planes[i] for i in idx]
        got = [[] for _ in idx]
        level = all(np.allclose(p.normal, (0.0, 0.0, 1.0), rtol=0.0, atol=0.0) for p in sub)
        res = None if results is None else [results[i] for i in idx]
        # A hull of several keeps its own T_i; its body's keel is not the model's (an ama).
        with (muted(KEEL_NOTE) if len(groups) > 1 else contextlib.nullcontext()):
            for name, comps in groups:
                _hull_rows(body, sub, rho, res, groups, name, comps, level, got)
        for i, g in zip(idx, got):
            out[i] = g
    return out


def _hull_rows(body, planes, rho, results, groups, name, comps, level, out):
    """One hull's records at ``planes``, added to ``out`` (see
    :func:`hull_coefficient_rows`)."""
    # One hull: the body itself (its tanks and windage float nothing), built once.
    # Each of several: a body of its own, whose surfaces the whole body has checked.
    sub = body if len(groups) == 1 else Body(comps, source=body.source, check=False)
    xm = sub.x_mid
    verts = np.concatenate([c.vertices for c in comps])
    heights = [p.heights(verts) for p in planes]
    lo = np.array([s.min() for s in heights])
    hi = np.array([s.max() for s in heights])
    cut = np.nonzero((lo < 0.0) & (hi > 0.0))[0]
    depth = _depths(body, planes, lo, verts)
    recs = {}
    if results is not None and len(groups) == 1 and all(
            float(h.x_ref) == float(xm) for h in results):
        for i in np.nonzero(lo < 0.0)[0]:
            recs[int(i)] = _record(name, results[int(i)], depth[i])
    elif results is not None and len(groups) == 1 and level:
        # The body's own table at another station: only the midship area is the
        # station's; it is taken at the hull's mid-length as upright_table takes it.
        wet = np.nonzero(lo < 0.0)[0]
        sec = section_segments(sub, np.array([xm, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
        am = submerged_section_areas(sec, np.array([planes[i].point[2] for i in wet]))
        for i, a in zip(wet, am):
            recs[int(i)] = _record(name, results[int(i)], depth[i], a)
    elif level and len(cut):
        z = np.array([planes[i].point[2] for i in cut])
        for i, h in zip(cut, upright_table(sub, z, rho=rho, x_ref=xm)):
            recs[int(i)] = _record(name, h, depth[i])
    for i in np.nonzero(lo < 0.0)[0]:
        i = int(i)
        if i not in recs:
            h = hydrostatics(sub, plane=planes[i], rho=rho, x_ref=xm,
                             allow_submerged=True)
            recs[i] = _record(name, h, depth[i])
    for i, r in recs.items():
        out[i].append(r)


def _depths(body, planes, lo, verts):
    """T_i of one hull at each plane: the depth of its deepest wet point, a point below
    the baseline (:func:`keel_level`: z = 0, or the model's keel above it) taken up to
    it, as the overall T is read from it: a fin, skeg or dome below the baseline does not
    count, and an ama riding above it keeps its own depth. A plane that does not face up,
    or that wets only what is below the baseline, takes the deepest wet point itself."""
    out = -np.asarray(lo, float)
    z0 = keel_level(body)
    below = verts[:, 2] < z0
    if not below.any():
        return out
    up = verts.copy()
    up[below, 2] = z0
    for i, p in enumerate(planes):
        t = -float(heights(up, p).min())
        if float(p.normal[2]) > 1e-9 and t > 0.0:
            out[i] = min(out[i], t)
    return out


def _main_hull(hulls):
    """The hull whose C_B the criteria take: the largest volume among those that cross
    the waterplane (a hull wholly under water has none)."""
    cands = [h for h in hulls if h["cb"] is not None]
    return max(cands, key=lambda h: h["volume"]) if cands else None


def criteria_block_coefficient(body, plane, overall_cb, rho=RHO_SEA, hulls=None, say=True):
    """(C_B for the criteria, which one, per-hull list, notes).

    One wet hull: the overall C_B. Several: the main hull's (:func:`_main_hull`), with a
    note that the overall coefficient has no meaning for a multihull (logged when
    ``say``). ``hulls``: the per-hull records at ``plane``, if already computed.
    """
    if hulls is None:
        hulls = hull_coefficients(body, plane, rho)
    notes = []
    main = _main_hull(hulls)
    if len(hulls) <= 1 or main is None:
        return overall_cb, "overall", hulls, notes
    notes.append("%d hulls are in the water: the overall C_B = %.4f (on the envelope of all "
                 "hulls) describes none of them and has no meaning for a multihull; per hull "
                 "C_B = %s; the weather criterion uses the main hull \"%s\"'s C_B = %.4f"
                 % (len(hulls), overall_cb if overall_cb is not None else math.nan,
                    ", ".join("%s %s" % (h["name"], "%.4f" % h["cb"] if h["cb"] is not None
                                         else "- (under water)") for h in hulls),
                    main["name"], main["cb"]))
    if say:
        note(None, notes[-1])
    return main["cb"], 'hull "%s"' % main["name"], hulls, notes


def overall_coefficient_notes(row, hulls, body=None):
    """Where the overall coefficients of a hydrostatics row have no meaning, and why.

    Parameters
    ----------
    row : dict
        The row's ``cb``, ``cm``, ``cp``, ``cwp``, ``midship_area``, ``x_ref`` (and
        ``volume``).
    hulls : list of dict
        Its per-hull records (:func:`hull_coefficients`).
    body : Body, optional
        Gives the round-off a coefficient may exceed 1 by at a vanishing draft, and the
        level T is read from (:mod:`trihydro.hydro.form`).

    Returns
    -------
    list of str
    """
    out = []
    if len(hulls) > 1:
        out.append("%d hulls in the water: the overall Cb, Cm, Cp and Cwp divide by the "
                   "envelope of all of them (LWL x BWL of the whole waterplane) and describe "
                   "none; see the coefficients per hull" % len(hulls))
    if body is None:
        def over_one(v):
            return v > 1.0 + 1e-9
        z0 = 0.0
    else:
        def over_one(v):
            return above_one(body, row.get("volume", 0.0), v)
        z0 = keel_level(body)
    over = [(k, row.get(k)) for k in ("cb", "cm", "cp", "cwp")
            if row.get(k) is not None and over_one(row[k])]
    t_from = "T from z = 0" if z0 == 0.0 else "T from the keel, z = %.4g m" % z0
    for k, v in over:
        why = {"cp": "the section at x_ref = %.4g m (Ax = %.4g m2) is smaller than the mean "
                     "section V/LWL: it cuts %s" % (
                         row.get("x_ref", math.nan), row.get("midship_area", math.nan),
                         "only part of the hulls" if len(hulls) > 1 else "a narrow part"),
               "cm": "Ax at x_ref exceeds BWL x T (%s)" % t_from,
               "cb": "V exceeds LWL x BWL x T (%s)" % t_from,
               "cwp": "the waterplane exceeds LWL x BWL"}[k]
        out.append("overall %s = %.4g > 1 has no meaning as a fullness: %s"
                   % (k.capitalize(), v, why))
    for hr in hulls if len(hulls) > 1 else ():
        for k in ("cb", "cm", "cp", "cwp"):
            v = hr.get(k)
            if v is None or not (v > 1.0 + 1e-9 if body is None
                                 else above_one(body, hr.get("volume", 0.0), v)):
                continue
            why = {"cp": "its section at its mid-length (Ax = %.4g m2) is smaller than its "
                         "mean section V/LWL (%.4g m2)" % (
                             hr["midship_area"], hr["volume"] / hr["lwl"]),
                   "cm": "its Ax exceeds its BWL x T_i (T_i = %.4g m)" % hr["draft"],
                   "cb": "its V exceeds its LWL x BWL x T_i (T_i = %.4g m)" % hr["draft"],
                   "cwp": "its waterplane exceeds its LWL x BWL"}[k]
            out.append('hull "%s": %s = %.4g > 1 at draft %.4g m has no meaning as a '
                       "fullness: %s" % (hr["name"], k.capitalize(), v,
                                         row.get("draft", math.nan), why))
    return out


def add_hull_coefficients(body, rows, results, rho=RHO_SEA):
    """Add to each hydrostatics row (a dict, in place) its ``hulls`` (the per-hull
    records, :data:`HULL_KEYS`), ``cb_criteria`` and ``cb_criteria_from`` (the C_B the
    weather criterion takes, and which) and ``coefficient_notes``
    (:func:`overall_coefficient_notes`): the one rule of the command line and the CAD
    service.

    Parameters
    ----------
    body : Body
    rows : list of dict
        ``Hydrostatics.as_row()`` of each result.
    results : list of Hydrostatics
        The same rows' results (their planes and reference stations).
    """
    per = hull_coefficient_rows(body, [h.plane for h in results], rho, results)
    for r, h, hulls in zip(rows, results, per):
        cb, cb_from = criteria_block_coefficient(body, h.plane, r.get("cb"), rho,
                                                 hulls=hulls, say=False)[:2]
        r["hulls"] = [{k: x[k] for k in HULL_KEYS} for x in hulls]
        r["cb_criteria"], r["cb_criteria_from"] = cb, cb_from
        r["coefficient_notes"] = overall_coefficient_notes(dict(r, x_ref=h.x_ref), hulls,
                                                           body)
    return rows
