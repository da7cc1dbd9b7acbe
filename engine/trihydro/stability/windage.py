"""Lateral areas for the weather criterion: the windage area A and its lever Z.

The 2008 IS Code, Part A, 2.3.2, takes A as the projected lateral area of the ship and
deck cargo above the waterline, and Z from the centre of A to the centre of the
underwater lateral area (or, approximately, to half the mean draught).

Here both come from the model at the condition's own waterplane (point p, upward normal
k, longitudinal axis e1 of the plane's frame):

- every triangle is projected onto the centreplane of the waterplane's frame, the plane
  spanned by e1 and k: a point r goes to (u, w) = ((r − p)·e1, (r − p)·k), w being the
  height above the water;
- **above water**: the dry parts of every hull component (each triangle clipped to
  w >= 0) and every component with the role ``windage`` (superstructure, deck cargo,
  masts: no buoyancy, open surfaces allowed), clipped the same way;
- **under water**: the wet parts of the hull components (w <= 0);
- the area is the 2-D **union** of the projected triangles (shapely), not their sum: a
  superstructure in front of the hull side, or two overlapping deck cargoes, count once
  (the sum is GHS's old double-counting method). Its centroid is the union's. A closed
  hull's uncut faces that face the viewer tile its projection: they are dissolved first
  in linear time (shapely's coverage union, kept only where they do tile), and the
  union proper is left with the few cut and nearly edge-on ones.

Z = w_A − w_U, the height of the centre of A above the centre of the underwater area
(or, with ``lever="half_draught"``, w_A + d/2).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import TrihydroError, require
from ..geometry.clip import clip_below

__all__ = ["LateralAreas", "lateral_areas", "project_union", "condition_weather",
           "curve_for_weather", "weather_input", "condition_criteria"]


def _shapely():
    # Or give [wind] area and lever in the weather file: the message says so.
    shapely = require("shapely", "the windage area from the model (the 2-D union of the "
                      "projected triangles; or give [wind] area and lever in the weather "
                      "file)", extra="weather")
    if not hasattr(shapely, "union_all"):
        raise TrihydroError("the windage area from the model needs shapely >= 2.0 (found %s)"
                            % getattr(shapely, "__version__", "?"))
    return shapely


def _areas(uv):
    """Signed areas of 2-D triangles (T, 3, 2), positive counter-clockwise."""
    return 0.5 * ((uv[:, 1, 0] - uv[:, 0, 0]) * (uv[:, 2, 1] - uv[:, 0, 1])
                  - (uv[:, 2, 0] - uv[:, 0, 0]) * (uv[:, 1, 1] - uv[:, 0, 1]))


def _tile(shapely, uv):
    """The union of triangles that meet only along shared edges, or None.

    ``shapely.coverage_union_all`` dissolves the shared edges in linear time, where
    ``union_all`` overlays every triangle. It assumes that no two triangles overlap, and
    its answer is kept only as a valid polygon (triangles that overlap leave rings that
    cross or nest) holding the triangles' total area. A set that is not noded as a
    coverage (a vertex on another triangle's edge) gives None too.
    """
    try:
        geom = shapely.coverage_union_all(
            shapely.polygons(np.concatenate([uv, uv[:, :1]], axis=1)))
    except shapely.errors.GEOSException:            # not noded as a coverage
        return None
    total = float(np.abs(_areas(uv)).sum())
    if geom.is_valid and abs(float(geom.area) - total) <= 1e-9 * total:
        return geom
    return None


def project_union(uv, min_area=0.0, tiles=()):
    """Area and centroid of the union of 2-D triangles.

    Parameters
    ----------
    uv : ndarray, shape (T, 3, 2)
        Projected triangles.
    min_area : float
        Triangles with a smaller projected area (edge-on faces) are left out; they add
        nothing to the union.
    tiles : sequence of ndarray, shape (T_i, 3, 2)
        More triangles, in sets whose members should meet only along shared edges (the
        faces of a closed hull that face the viewer, uncut). Each set is dissolved on its
        own first (:func:`_tile`), or joins ``uv`` if it does not tile.

    Returns
    -------
    (float, ndarray (2,), object)
        Area (m²), centroid (u, w) (NaN without area), and the shapely geometry (or None).
    """
    def keep(t):
        t = np.asarray(t, dtype=float).reshape(-1, 3, 2)
        return t[np.abs(_areas(t)) > min_area]

    uv = keep(uv)
    tiles = [t for t in map(keep, tiles) if len(t)]
    if not len(uv) and not tiles:
        return 0.0, np.array([math.nan, math.nan]), None
    shapely = _shapely()
    parts, loose = [], [uv]
    for t in tiles:
        g = _tile(shapely, t)
        if g is None:
            loose.append(t)
        else:
            parts.append(g)
    uv = np.concatenate(loose)
    if len(uv):
        parts.extend(shapely.polygons(np.concatenate([uv, uv[:, :1]], axis=1)))
    # union_all merges the tiles and the loose triangles (valid triangles: nothing to repair).
    geom = shapely.union_all(parts)
    area = float(geom.area)
    c = geom.centroid
    return area, np.array([c.x, c.y]) if area > 0 else np.array([math.nan, math.nan]), geom


@dataclass
class LateralAreas:
    """Projected lateral areas at one waterplane (m², m; centroids as (u, w): along e1
    from the plane's point, and height above the water).

    ``windage_centroid`` and ``underwater_centroid`` are also given in body axes
    (``*_body``: the point p + u e1 + w k). ``lever_z`` is Z of 2.3.2.
    """

    windage_area: float
    windage_centroid: np.ndarray
    underwater_area: float
    underwater_centroid: np.ndarray
    lever_z: float
    lever_method: str
    draft: float
    windage_centroid_body: np.ndarray
    underwater_centroid_body: np.ndarray
    components: list = field(default_factory=list)
    notes: list = field(default_factory=list)

    def as_dict(self):
        def vec(v):
            return [float(x) for x in v]
        return {"windage_area": self.windage_area,
                "windage_centroid": vec(self.windage_centroid_body),
                "windage_centroid_uw": vec(self.windage_centroid),
                "underwater_area": self.underwater_area,
                "underwater_centroid": vec(self.underwater_centroid_body),
                "underwater_centroid_uw": vec(self.underwater_centroid),
                "lever_z": self.lever_z, "lever_method": self.lever_method,
                "components": list(self.components)}


def _facing(tris, e2, steep=None):
    """The triangles (T, 3, 3) whose normal has a positive e2 component.

    A closed solid cut by the waterplane projects along e2 onto exactly what its
    e2-facing faces do: a line along e2 through it enters through a face facing −e2 and
    leaves through one facing +e2 (the cut lies in the waterplane, along e2: edge-on).
    Half the triangles, and hardly any overlap, for the union.

    With ``steep``, returns two arrays: the facing triangles whose unit normal n̂ has
    n̂·e2 > ``steep``, and the others, nearly edge-on (a deck or a transom tilted by
    round-off), whose slivers may overlap a neighbour's projection.
    """
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    ne = n @ e2
    if steep is None:
        return tris[ne > 0]
    hi = ne > steep * np.sqrt((n * n).sum(axis=1))
    return tris[hi], tris[(ne > 0) & ~hi]


def _project(tris, plane):
    e1, e2, k = plane.frame()
    d = tris - plane.point
    return np.stack([d @ e1, d @ k], axis=-1)


def lateral_areas(body, plane, lever="centroid", draft=None):
    """Windage area A above ``plane``, the underwater lateral area, and Z.

    Parameters
    ----------
    body : Body
        Its hull components and its ``windage`` components.
    plane : Plane
        The condition's waterplane.
    lever : {"centroid", "half_draught"}
        Z to the centre of the underwater lateral area (default), or to half the draught
        below the waterline (the Code's approximation).
    draft : float, optional
        The mean draught d (m) for ``"half_draught"``.

    Returns
    -------
    LateralAreas
    """
    if lever not in ("centroid", "half_draught"):
        raise TrihydroError("windage: lever must be 'centroid' or 'half_draught' (got %r)"
                            % (lever,))
    k = np.asarray(plane.normal, float)
    scale = float(np.max(body.hi - body.lo)) or 1.0
    min_area = (1e-12 * scale) ** 2
    e2 = plane.frame()[1]
    dry, wet, used = ([], []), ([], []), []
    for c in body.components:
        if c.role not in ("hull", "windage"):
            continue
        tris = c.vertices[c.faces]
        s = (tris - plane.point) @ k
        # Hulls are closed and wound outward (checked); windage need be neither.
        closed = c.role == "hull" and c.is_closed
        # The dry part is the part below the flipped plane (heights −s); the wet part,
        # of hulls only, below the plane.
        for out, h in ((dry, -s),) + (((wet, s),) if c.role == "hull" else ()):
            part = clip_below(tris, h)[0]
            if not len(part):
                continue
            if out is dry:
                used.append(c.name)
            if closed:
                # The whole triangles come first (then the clipped pieces, whose cut
                # points its neighbour computes apart): a closed hull's whole facing
                # triangles tile the projection.
                whole = int((h < 0.0).all(axis=1).sum())
                tile, edge_on = _facing(part[:whole], e2, steep=1e-3)
                out[0].append(_project(tile, plane))
                out[1].append(_project(edge_on, plane))
                out[1].append(_project(_facing(part[whole:], e2), plane))
            else:
                out[1].append(_project(part, plane))
    if not used:
        raise TrihydroError("%s: nothing of the model is above the waterplane: no windage "
                            "area" % (body.source or "model"))

    def union(out):
        if not out[1]:
            return 0.0, np.array([math.nan, math.nan]), None
        return project_union(np.concatenate(out[1]), min_area, tiles=out[0])

    a, ca, _ = union(dry)
    u, cu, _ = union(wet)
    notes = []
    if lever == "half_draught":
        if draft is None or not draft > 0:
            raise TrihydroError("windage: the half-draught lever needs a positive draught")
        z = float(ca[1] + 0.5 * draft)
    else:
        if not u > 0:
            raise TrihydroError("%s: no underwater lateral area at this waterplane"
                                % (body.source or "model"))
        z = float(ca[1] - cu[1])
    e1 = plane.frame()[0]

    def body_pt(c):
        return plane.point + c[0] * e1 + c[1] * k

    return LateralAreas(windage_area=a, windage_centroid=ca, underwater_area=u,
                        underwater_centroid=cu, lever_z=z, lever_method=lever,
                        draft=draft if draft is not None else math.nan,
                        windage_centroid_body=body_pt(ca),
                        underwater_centroid_body=body_pt(cu), components=used, notes=notes)


def condition_weather(body, result, rho, lever="centroid", windage=True):
    """The weather criterion's inputs from a loading condition's own GZ result.

    Δ, d, KG, B, L_wl and C_B come from the hydrostatics at the condition's own
    equilibrium (:meth:`~trihydro.stability.records.GZResult.equilibrium_point`: the listed
    waterplane when the body lists or lolls, its sinkage and trim included; the 0° point
    of an upright body), GM from the curve's summary (the slope at that heel, corrected
    for free surfaces), OG = KG − d; C_B is the overall one for a monohull and the main
    hull's for a multihull
    (:func:`trihydro.stability.coefficients.criteria_block_coefficient`). With
    ``windage``, A and Z come from the model at the same waterplane (:func:`lateral_areas`).

    Parameters
    ----------
    body : Body
    result : GZResult
    rho : float
    lever : {"centroid", "half_draught"}
    windage : bool

    Returns
    -------
    dict
        ``defaults`` (for :func:`~trihydro.stability.criteria.load_weather`), ``wind``
        (``area``, ``lever``, ``windage``; or None), ``hulls`` (per-hull coefficients),
        ``block_coefficient_from``, ``heel`` (deg, the heel of the waterplane used) and
        ``notes``.
    """
    from ..hydro.kernel import hydrostatics
    from .coefficients import criteria_block_coefficient

    eq = result.equilibrium_point()
    h = hydrostatics(body, plane=eq.plane, rho=rho, x_ref=result.x_ref)
    cb, cb_from, hulls, notes = criteria_block_coefficient(body, eq.plane, h.cb, rho)
    d = {"length_wl": h.lwl, "breadth": h.bwl, "draft": h.draft, "block_coefficient": cb,
         "displacement": h.displacement, "gm": result.summary["gm0"],
         "kg": float(eq.cog[2])}
    d = {k: (float(v) if v is not None and math.isfinite(v) else None) for k, v in d.items()}
    if eq.heel != 0.0:
        notes.append("weather criterion: Δ, d, KG, B, C_B%s taken at the equilibrium heel "
                     "%.4f deg (the list), not upright" % (", A and Z" if windage else "",
                                                          eq.heel))
    wind = None
    if windage:
        la = lateral_areas(body, eq.plane, lever=lever, draft=d["draft"])
        wind = {"area": la.windage_area, "lever": la.lever_z, "windage": la.as_dict()}
    return {"defaults": d, "wind": wind, "hulls": hulls, "block_coefficient_from": cb_from,
            "heel": float(eq.heel), "notes": notes}


#: How far beyond upright, on the other side of the list, the weather criterion's curve
#: reaches (deg): φ0 − φ1 lies there, and an asymmetric curve cannot be mirrored.
OTHER_SIDE_REACH = 50.0


def curve_for_weather(run, result, heels, reach=OTHER_SIDE_REACH):
    """The GZ result the weather criterion needs: on both sides of the list.

    The criterion rolls the ship back to windward, to φ0 − φ1, usually beyond upright on
    the other side of the list. A curve with GZ(0) = 0 (an upright, symmetric condition,
    or an angle of loll) is mirrored there, GZ(−φ) = −GZ(φ); a listed one (G off the
    centreplane, an asymmetric hull) is not symmetric, so its other side is computed: the
    heels 1, 2, ..., ``reach`` deg to the other side are added and the curve run again.

    Parameters
    ----------
    run : callable
        ``run(heels) -> GZResult``, the same condition and options as ``result``.
    result : GZResult
        The curve at ``heels``.
    heels : sequence of float
        The heels (deg) that ``result`` was asked for.

    Returns
    -------
    (GZResult, str or None)
        ``result`` itself and None when nothing was missing; else the new curve and the
        note that says so.
    """
    g0 = float(result.upright.gz)
    if abs(g0) <= 1e-6:
        return result, None
    side = result.side
    hs = [float(h) for h in heels]
    # gz_curve takes all-positive heels to the side of the list (to_list_side).
    base = [side * h for h in hs] if min(hs) >= 0 else hs
    if min(side * h for h in base) <= -reach:
        return result, None
    extra = {-side * float(k) for k in range(1, int(reach) + 1)}
    return run(sorted(set(base) | extra)), (
        "GZ(0) = %.4g m is not zero: heels to %g deg on the other side of the list were "
        "added for the weather criterion" % (g0, reach))


def weather_input(body, result, rho, source="model", lever="centroid", bilge=None,
                  bilge_keel_area=None, name=None):
    """The weather criterion's inputs for a condition: one rule for the command line, the
    plugin and the components.

    Every input comes from the condition (:func:`condition_weather`, at its own
    equilibrium) and A and Z from the model's windage; a weather file (or mapping, in the
    weather-file layout) overrides what it gives, each override listed. A file with
    ``[wind] area`` and ``lever`` (or ``centroid_height``) needs no windage from the model:
    where that cannot be computed (no shapely), its values are used, with a note.

    Parameters
    ----------
    body : Body
    result : GZResult
        The condition's curve.
    rho : float
    source : "model", str, Path or Mapping
        "model": no file. Else a .toml/.json weather file or its mapping.
    lever : {"centroid", "half_draught"}
    bilge : {"round", "sharp"}, optional
    bilge_keel_area : float, optional
        Given on the command line or by a component; a file that says otherwise is an error.
    name : str, optional
        The name of a mapping ``source`` in messages (a file is named by its own name).

    Returns
    -------
    (WeatherInput, dict, list of str)
        The inputs, the condition's record (:func:`condition_weather`) and the notes.
    """
    from pathlib import Path
    from collections.abc import Mapping
    from .criteria import load_weather
    from .criteria.files import read_file
    data, name = {}, name or "<weather>"
    if isinstance(source, Mapping):
        data = dict(source)
    elif source is not None and source != "model":
        data, name = read_file(source), Path(source).name
        if not isinstance(data, Mapping):
            raise TrihydroError("%s: the top level must be a table" % name)
    wind_t = data.get("wind") if isinstance(data.get("wind"), Mapping) else {}
    need = not ("area" in wind_t and ("lever" in wind_t or "centroid_height" in wind_t))
    try:
        cond = condition_weather(body, result, rho, lever=lever, windage=True)
    except TrihydroError:
        if need:
            raise
        cond = condition_weather(body, result, rho, windage=False)
        cond["notes"].append("the model's windage could not be computed; the weather file's "
                             "[wind] area and lever are used unchecked")
    ship = dict(data.get("ship") or {})
    if isinstance(ship.get("bilge_keel_area"), (int, float)):
        ak = bilge_keel_area if bilge_keel_area is not None else ship["bilge_keel_area"]
    else:
        ak = bilge_keel_area or 0.0
    sharp = bilge if bilge is not None else ship.get("bilge")
    if sharp == "sharp" and ak > 0.0 and (bilge is not None or bilge_keel_area is not None):
        # Sharp bilges (k = 0.7) and bilge keels (Table 2.3.4-3), one from the command line.
        said = ["--bilge sharp" if bilge is not None else
                '[ship] bilge = "sharp" in %s' % name,
                "--bilge-keel-area %g" % ak if bilge_keel_area is not None else
                "[ship] bilge_keel_area = %g in %s" % (ak, name)]
        raise TrihydroError("%s contradicts %s (A_k > 0 means bilge keels)" % tuple(said))
    for key, v in (("bilge", bilge), ("bilge_keel_area", bilge_keel_area)):
        if v is not None:
            if key in ship and ship[key] != v:
                raise TrihydroError("--%s %s contradicts [ship] %s = %r in %s" % (
                    key.replace("_", "-"), v, key, ship[key], name))
            ship[key] = v
    if ship:
        data = dict(data, ship=ship)
    defaults = dict({"displacement": result.summary["displacement"],
                     "gm": result.summary["gm0"]}, **cond["defaults"])
    src = load_weather(data, defaults, cond["wind"], name=name)
    _check_against_body(body, src, rho, name)
    return src, cond, list(cond["notes"])


def condition_criteria(body, result, run, heels, rules, rho, weather=None, lever="centroid",
                       bilge=None, bilge_keel_area=None, areas_from="equilibrium",
                       heels_from=None):
    """A condition's criteria, the weather criterion included: one code path for
    ``criteria`` and the booklet, so that both print the same numbers.

    With ``weather`` the curve gets its other side where the criterion needs it
    (:func:`curve_for_weather`) and the inputs are :func:`weather_input`'s: the condition's
    own, overridden by what the file gives.

    Parameters
    ----------
    body : Body
    result : GZResult
        The condition's curve at ``heels``.
    run : callable
        ``run(heels) -> GZResult``, the same condition and options.
    heels : sequence of float
    rules : criteria set, path or None
    rho : float
    weather : "model", str, Path, Mapping or None
        None: no weather input (its checks are not evaluated).
    lever, bilge, bilge_keel_area : as :func:`weather_input`'s
    areas_from : {"equilibrium", "zero"}
    heels_from : str, optional
        What gave the heels, named when a criterion needs more of the curve.

    Returns
    -------
    (GZResult, CriteriaResults, dict or None, list of str)
        The curve the criteria were judged on (``result`` itself, or it with the other
        side of the list), the results, the condition's record (:func:`condition_weather`;
        None without ``weather``) and the notes beyond the curve's own.
    """
    from .criteria import evaluate
    notes, cond, winput, wind = [], None, None, None
    if weather is not None:
        result, more = curve_for_weather(run, result, heels)
        if more:
            notes.append(more)
        winput, cond, wnotes = weather_input(body, result, rho, source=weather, lever=lever,
                                             bilge=bilge, bilge_keel_area=bilge_keel_area)
        wind = cond["wind"]
        notes.extend(wnotes)
    results = evaluate(rules, result.curve(), weather=winput,
                       weather_defaults=cond["defaults"] if cond else None,
                       areas_from=areas_from, wind=wind, heels_from=heels_from)
    return result, results, cond, notes


def _check_against_body(body, w, rho, name):
    """Refuse a weather file's Δ that would sink the model and a length, breadth or
    draught beyond twice the model's size (a file in mm, or for another ship), as the
    light ship's mass and centre of gravity are checked."""
    from .equilibrium import check_mass
    given = "file %s" % name
    if w.sources.get("displacement") == given:
        check_mass(body, w.displacement, rho, what="%s: [ship] displacement" % name)
    v = np.asarray(body.vertices, dtype=float)
    size = float((v.max(axis=0) - v.min(axis=0)).max())
    for key in ("length_wl", "breadth", "draft"):
        val = getattr(w, key)
        if w.sources.get(key) == given and val > 2.0 * size:
            raise TrihydroError("%s: [ship] %s = %g m is more than twice the model's size "
                                "(%.4g m): is it in mm, or for another ship?"
                                % (name, key, val, size))
