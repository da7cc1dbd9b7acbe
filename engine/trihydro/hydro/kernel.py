"""Hydrostatic quantities at any waterplane, and upright tables against draft.

Everything here is exact for the polyhedron (METHOD.md §2–3). For a plane (p, k) with
frame Q (rows e1, e2, k) and coordinates r′ = Q (r − p), so that z′ is the height above
the plane, the wet surface S (outward normal n) gives, by the divergence theorem with the
waterplane cap carrying z′ = 0:

    V        = ∫_S z′ n_z′ dA
    V x̄′_B   = ∫_S x′ z′ n_z′ dA,   V ȳ′_B = ∫_S y′ z′ n_z′ dA,   V z̄′_B = ½ ∫_S z′² n_z′ dA
    ∫_WP f dA = −∫_S f(x′, y′) n_z′ dA        for f = 1, x′, y′, x′², y′², x′y′

(the second route; the first sums the waterline polygons, METHOD.md §3). The pressure
force is P = ρ g ∫_S z′ n dA = ρ g V k and its moment M = ρ g ∫_S z′ (r′ × n) dA.

Only triangles that the plane cuts are clipped. Fully wet triangles contribute through
their packed moments (:mod:`trihydro.geometry.moments`): one matrix–vector product for an
arbitrary plane, and a prefix sum over triangles sorted by height for an upright table.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..geometry.clip import chain_loops, clip_tips, lone_tips, wet_codes
from ..constants import G, RHO_SEA
from ..errors import TrihydroError
from ..geometry.moments import NCOL, moments_cm, to_plane_batch, weighted_moments_cm
from ..geometry.plane import Plane
from ..geometry.contact import triangle_areas, wet_areas
from ..geometry.tree import ranges_to_indices
from .dry import check_open_edges, heights  # noqa: F401 -- re-exported
from .hullparts import note_slivers, waterline_keep
from .form import above_one, coefficient_depth, note_coefficients, note_keel, upright_depths
from .sections import section_segments, station_area, submerged_section_areas


#: Row keys of the public JSON format, in order, with their units.
UNITS = {
    "draft": "m", "heel": "deg", "trim": "deg", "volume": "m3", "displacement": "t",
    "lcb": "m", "tcb": "m", "vcb": "m", "waterplane_area": "m2", "lcf": "m", "tcf": "m",
    "it": "m4", "il": "m4", "bmt": "m", "bml": "m", "kmt": "m", "kml": "m",
    "wetted_area": "m2", "tpc": "t/cm", "mct": "t.m/cm", "lwl": "m", "bwl": "m",
    "midship_area": "m2", "cb": "-", "cm": "-", "cp": "-", "cwp": "-",
}
ROW_KEYS = tuple(UNITS)


@dataclass
class Hydrostatics:
    """Hydrostatics of a body at one waterplane (body axes; m, m², m³, t, degrees).

    ``lcb, tcb, vcb`` are the body coordinates of the centre of buoyancy B; ``lcf, tcf``
    of the waterplane centroid F. ``it`` and ``il`` are the waterplane's second moments
    about its own longitudinal and transverse axes through F (the plane's frame e1, e2).
    ``kmt = vcb + bmt·k_z`` is the height of the transverse metacentre M = B + BM_T k.
    """

    plane: Plane
    draft: float
    heel: float
    trim: float
    volume: float
    displacement: float
    cob: np.ndarray
    waterplane_area: float
    cof: np.ndarray
    it: float
    il: float
    ixy: float
    bmt: float
    bml: float
    kmt: float
    kml: float
    wetted_area: float
    tpc: float
    mct: float
    lwl: float
    bwl: float
    midship_area: float
    cb: float
    cm: float
    cp: float
    cwp: float
    rho: float
    force: np.ndarray
    moment: np.ndarray
    polygon: dict
    x_ref: float
    segments: np.ndarray = field(repr=False)
    keys: np.ndarray = field(repr=False)
    notes: list = field(default_factory=list)
    _loops: object = field(default=None, repr=False)

    @property
    def lcb(self):
        return float(self.cob[0])

    @property
    def tcb(self):
        return float(self.cob[1])

    @property
    def vcb(self):
        return float(self.cob[2])

    @property
    def lcf(self):
        return float(self.cof[0])

    @property
    def tcf(self):
        return float(self.cof[1])

    def loops(self):
        """Waterline loops: list of closed polylines, each shape (n, 3), body axes.

        Oriented counter-clockwise seen from above the plane, so holes (a moon pool) run
        clockwise. Chains that do not close (open edges at the waterline) are left out;
        see :meth:`open_chains`.
        """
        if self._loops is None:
            loops, chains = chain_loops(self.segments, self.keys)
            self._loops = ([lp for lp in loops if len(lp) >= 3], chains)
        return self._loops[0]

    def open_chains(self):
        self.loops()
        return self._loops[1]

    def as_row(self):
        """The public JSON row: ``ROW_KEYS`` plus ``"waterplane": {point, normal}``."""
        row = {k: float(getattr(self, k)) for k in ROW_KEYS}
        row["waterplane"] = self.plane.as_dict()
        return row

    def as_dict(self):
        """:meth:`as_row` plus B, F, the pressure force and moment, and route-1 checks."""
        d = self.as_row()
        d.update(cob=[float(x) for x in self.cob], cof=[float(x) for x in self.cof],
                 ixy=float(self.ixy),
                 force_kN=[float(x) for x in self.force],
                 moment_kNm=[float(x) for x in self.moment],
                 waterplane_polygon={k: float(v) for k, v in self.polygon.items()},
                 rho=self.rho, x_ref=self.x_ref)
        return d


# ---------------------------------------------------------------------------------------
# Pure pieces

def polygon_properties(seg, point, frame, row=None, nrows=None, xy=None):
    """Waterplane area, first and second moments from oriented segments (route 1).

    Shoelace sums over the segments (x_i, y_i) -> (x_j, y_j) in the plane's frame about
    ``point``, with c = x_i y_j − x_j y_i (seed eqs. 1–3):

        A = ½ Σ c,  ∫x = ⅙ Σ (x_i + x_j) c,  ∫y = ⅙ Σ (y_i + y_j) c,
        ∫x² = (1/12) Σ (x_i² + x_i x_j + x_j²) c,  ∫y² likewise,
        ∫xy = (1/24) Σ (x_i y_j + 2 x_i y_i + 2 x_j y_j + x_j y_i) c.

    The segments need not be chained into loops: the sums are over edges.

    Parameters
    ----------
    seg : ndarray, shape (S, 2, 3)
    point : ndarray, shape (3,) or (D, 3)
    frame : ndarray, shape (3, 3) or (D, 3, 3)
    row : ndarray of int, shape (S,), optional
        Plane index of each segment, for D planes at once.
    nrows : int, optional
        D.
    xy : tuple of ndarray, optional
        The in-plane coordinates of the segment ends, if already known.

    Returns
    -------
    dict with ``area, sx, sy, ixx, iyy, ixy`` (``ixx`` = ∫x′², ``iyy`` = ∫y′²) about
    ``point``: floats, or arrays of shape (D,) with ``row``.
    """
    if row is None:
        out = polygon_properties(seg, np.reshape(point, (1, 3)), np.reshape(frame, (1, 3, 3)),
                                 np.zeros(len(seg), dtype=np.int64), 1)
        return {k: float(v[0]) for k, v in out.items()}
    x, y = _in_plane(seg, point, frame, row) if xy is None else xy
    x0, y0, x1, y1 = x[:, 0], y[:, 0], x[:, 1], y[:, 1]
    c = x0 * y1 - x1 * y0

    def total(w):
        return np.bincount(row, weights=w, minlength=nrows)

    return {
        "area": 0.5 * total(c),
        "sx": total((x0 + x1) * c) / 6.0,
        "sy": total((y0 + y1) * c) / 6.0,
        "ixx": total((x0 * x0 + x0 * x1 + x1 * x1) * c) / 12.0,
        "iyy": total((y0 * y0 + y0 * y1 + y1 * y1) * c) / 12.0,
        "ixy": total((x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * c) / 24.0,
    }


def _in_plane(seg, point, frame, row):
    """In-plane coordinates (x′, y′) of segment ends, shapes (S, 2) each.

    ``frame`` is (D, 3, 3), or (3, 3) when all planes share it (an upright table).
    """
    Q = np.asarray(frame, float)
    if Q.ndim == 2 and np.array_equal(Q, np.eye(3)):           # upright: no rotation
        p = np.asarray(point, float)[row]
        return seg[:, :, 0] - p[:, None, 0], seg[:, :, 1] - p[:, None, 1]
    rel = seg - np.asarray(point, float)[row][:, None, :]
    if Q.ndim == 2:
        return rel @ Q[0], rel @ Q[1]
    Q = Q[row]
    return np.einsum("snj,sj->sn", rel, Q[:, 0]), np.einsum("snj,sj->sn", rel, Q[:, 1])


def extents(x, y, row, nrows):
    """Length and breadth of the waterline along e1 and e2, per plane: two arrays (D,).

    ``x, y`` (S, 2) are in-plane coordinates of the segment ends (:func:`_in_plane`);
    ``row`` (S,) must be sorted.
    """
    lwl = np.zeros(nrows)
    bwl = np.zeros(nrows)
    if not len(x):
        return lwl, bwl
    counts = np.bincount(row, minlength=nrows)
    has = counts > 0
    first = (np.cumsum(counts) - counts)[has]
    for u, out in ((x, lwl), (y, bwl)):
        # (max of both ends, min of both ends) elementwise: a reduction over an axis of
        # length 2 is slow in numpy.
        out[has] = (np.maximum.reduceat(np.maximum(u[:, 0], u[:, 1]), first)
                    - np.minimum.reduceat(np.minimum(u[:, 0], u[:, 1]), first))
    return lwl, bwl


def core_batch(body, points, frames, mom):
    """Volume, B, waterplane and pressure resultants for D planes (module docstring).

    Parameters
    ----------
    body : Solid
    points : ndarray, shape (D, 3)
    frames : ndarray, shape (D, 3, 3)
        Rows e1, e2, k of each plane.
    mom : ndarray, shape (D, 31)
        Packed wet-surface moments about ``body.origin``.

    Returns
    -------
    dict of arrays: ``volume`` (D,), ``cob`` (D, 3), ``awp``, ``cof`` (D, 3), ``it``,
    ``il``, ``ixy``, ``wetted``, ``force`` (D, 3) and ``moment`` (D, 3) per ρ g (m³, m⁴),
    the moment about the body origin.
    """
    wetted, M0, M1, M2 = to_plane_batch(mom, body.origin, points, frames)
    QT = np.transpose(frames, (0, 2, 1))
    V = M1[:, 2, 2]
    safe = np.where(V > 0, V, 1.0)
    b_loc = np.stack([M2[:, 0, 2, 2], M2[:, 1, 2, 2], 0.5 * M2[:, 2, 2, 2]], axis=1) / safe[:, None]
    cob = points + np.einsum("dij,dj->di", QT, b_loc)
    awp = -M0[:, 2]
    sa = np.where(awp > 0, awp, 1.0)
    has = awp > 0
    xf = np.where(has, -M1[:, 0, 2] / sa, 0.0)
    yf = np.where(has, -M1[:, 1, 2] / sa, 0.0)
    il = np.where(has, -M2[:, 0, 0, 2] - awp * xf * xf, 0.0)
    it = np.where(has, -M2[:, 1, 1, 2] - awp * yf * yf, 0.0)
    ixy = np.where(has, -M2[:, 0, 1, 2] - awp * xf * yf, 0.0)
    cof = points + np.einsum("dij,dj->di", QT, np.stack([xf, yf, np.zeros_like(xf)], axis=1))
    force = np.einsum("dij,dj->di", QT, M1[:, 2, :])
    m_p = np.stack([M2[:, 2, 1, 2] - M2[:, 2, 2, 1], M2[:, 2, 2, 0] - M2[:, 2, 0, 2],
                    M2[:, 2, 0, 1] - M2[:, 2, 1, 0]], axis=1)
    moment = np.einsum("dij,dj->di", QT, m_p) + np.cross(points, force)
    return {"volume": np.where(V > 0, V, 0.0), "cob": cob, "awp": np.where(has, awp, 0.0),
            "cof": cof, "it": it, "il": il, "ixy": ixy, "wetted": wetted,
            "force": force, "moment": moment}


def properties_batch(body, planes, mom, seg, keys, row, depth, rho, x_ref, section_area):
    """Hydrostatics for D planes from their summed wet-surface moments.

    Parameters
    ----------
    body : Solid
    planes : list of Plane, length D
    mom : ndarray, shape (D, 31)
        Packed moments of the wet surface about ``body.origin``.
    seg, keys : ndarray, shapes (S, 2, 3) and (S, 2)
        Waterline segments of all planes and their keys.
    row : ndarray of int, shape (S,)
        Plane index of each segment, sorted.
    depth : ndarray, shape (D,)
        The T of the coefficients (:mod:`trihydro.hydro.form`): the draft from the keel
        (z = 0) where it is positive, else the depth of the deepest wet point.
    rho : float
        Water density (t/m³).
    x_ref : float
    section_area : ndarray, shape (D,)
        Submerged midship section areas A_M (m²).

    Returns
    -------
    list of Hydrostatics
    """
    D = len(planes)
    planes = [anchored(body, pl) for pl in planes]
    points = np.array([pl.point for pl in planes])
    frames = np.array([pl.frame() for pl in planes])
    c = core_batch(body, points, frames, mom)
    V = c["volume"]
    for i in np.nonzero(~(V > 0))[0]:
        raise TrihydroError("%s: the waterplane %s misses the body (no volume under it; "
                            "the hulls span z = %.4g to %.4g m)"
                            % (body.source or "model", planes[i], body.lo[2], body.hi[2]))
    kz = frames[:, 2, 2]
    bmt, bml = c["it"] / V, c["il"] / V
    disp = rho * V
    shared = frames[0] if np.all(frames == frames[0]) else frames
    xy = _in_plane(seg, points, shared, row)
    # An appendage's waterline (a rudder blade) sets neither L_WL nor B_WL.
    keep, slivers = waterline_keep(body, keys, row, D)
    lwl, bwl = extents(xy[0][keep], xy[1][keep], row[keep], D)
    poly = polygon_properties(seg, points, shared, row, D, xy=xy)
    bounds = np.searchsorted(row, np.arange(D + 1))
    g = rho * G

    def ratio(a, b):
        return float(a / b) if b > 0 else float("nan")

    out = []
    odd = None
    for i, pl in enumerate(planes):
        heel, trim = pl.angles()
        cb = ratio(V[i], lwl[i] * bwl[i] * depth[i])
        cm = ratio(section_area[i], bwl[i] * depth[i])
        if odd is None and (above_one(body, V[i], cb) or above_one(body, V[i], cm)):
            odd = (i, cb, cm)
        sel = slice(bounds[i], bounds[i + 1])
        out.append(Hydrostatics(
            plane=pl, draft=pl.draft_at(x_ref), heel=heel, trim=trim, volume=float(V[i]),
            displacement=float(disp[i]), cob=c["cob"][i], waterplane_area=float(c["awp"][i]),
            cof=c["cof"][i], it=float(c["it"][i]), il=float(c["il"][i]), ixy=float(c["ixy"][i]),
            bmt=float(bmt[i]), bml=float(bml[i]), kmt=float(c["cob"][i, 2] + bmt[i] * kz[i]),
            kml=float(c["cob"][i, 2] + bml[i] * kz[i]), wetted_area=float(c["wetted"][i]),
            tpc=float(rho * c["awp"][i] / 100.0), mct=ratio(disp[i] * bml[i], 100.0 * lwl[i]),
            lwl=float(lwl[i]), bwl=float(bwl[i]), midship_area=float(section_area[i]),
            cb=cb, cm=cm, cp=ratio(cb, cm), cwp=ratio(c["awp"][i], lwl[i] * bwl[i]),
            rho=float(rho), force=g * c["force"][i], moment=g * c["moment"][i],
            polygon={k: float(v[i]) for k, v in poly.items()}, x_ref=float(x_ref),
            segments=seg[sel], keys=keys[sel]))
    if slivers:
        note_slivers(body, out[0].notes, slivers)
    if odd is not None:
        note_coefficients(body, out[odd[0]], odd[1], odd[2])
    if out:
        note_keel(body, out[0])
    return out


# ---------------------------------------------------------------------------------------
# The kernel at one plane

def wet_moments(body, plane, known=None):
    """Packed moments of the wet surface, and the waterline, for one plane.

    The tree (:mod:`trihydro.geometry.tree`) gives the ranges of triangles wholly under water,
    summed from prefix sums, and the few near the plane, which are classified and clipped.
    Heights are computed only for those few triangles' vertices.

    Returns
    -------
    mom : ndarray, shape (31,)
    seg : ndarray, shape (S, 2, 3)
    keys : ndarray, shape (S, 2)

    ``known``, a list, gets the lowest and highest height of the cut triangles' vertices
    appended when there are any (bounds on the body's own: smin ≤ lo, smax ≥ hi).
    """
    extra = getattr(body, "weighted_parts", None)
    if extra:
        return _composite_moments(body, plane, extra)
    mom, seg, keys = _wet_moments(body, plane, known)
    patch = getattr(body, "contact_patch", None)
    if patch is not None:
        # Faces in contact: twice the wet part of their common patch is not wetted.
        mom = mom.copy()
        mom[0] -= 2.0 * _patch_wet_area(body, patch, plane)
    return mom, seg, keys


def _patch_areas(body):
    """(areas, centroids, radii) of the body's contact patch triangles, made once: a
    patch of two triangulations clipped against each other has many (53 000 on a Wigley
    hull cut in two at z = 4.6)."""
    got = getattr(body, "_patch_areas", None)
    if got is None or got[0] is not body.contact_patch:
        patch = body.contact_patch
        c = patch.mean(axis=1)
        r = np.sqrt(((patch - c[:, None]) ** 2).sum(axis=2)).max(axis=1)
        got = (patch, triangle_areas(patch), c, r)
        try:
            body._patch_areas = got
        except AttributeError:          # a view of a body (damage's) made each time
            pass
    return got[1:]


def _patch_wet_area(body, patch, plane):
    """The wet area of the contact patch under ``plane``: the triangles whose centroid is
    deeper than their radius are wholly wet, those higher than it dry, and only the
    others are cut (:func:`wet_areas`)."""
    area, c, r = _patch_areas(body)
    d = (c - plane.point) @ plane.normal
    wet = d < -r
    cut = np.flatnonzero(~wet & (d <= r))
    part = patch[cut]
    return float(area[wet].sum() + wet_areas(part, heights(part, plane), area[cut]).sum())


def _wet_moments(body, plane, known=None):
    """:func:`wet_moments` of the triangles themselves (no contact patch, no parts).

    Every triangle with at least two wet vertices counts whole, from the prefix sums
    (runs of consecutive tree indices, like the tree's own ranges); each triangle that
    the plane cuts then adds its wet tip or takes off its dry tip
    (:func:`trihydro.geometry.clip.lone_tips`): one small triangle per cut triangle.
    """
    starts, ends, cand = body.tree.query(plane.point, plane.normal)
    tris = np.take(body.tris, cand, axis=0)            # (np.take: a third of the time)
    sf = heights(tris, plane)
    code, nwet = wet_codes(sf)
    cum = body.cum
    st = getattr(body, "cum_stride", None) or 1
    whole = cand[nwet >= 2]
    if st == 1:
        if len(whole):
            # Runs of consecutive indices: [first, last + 1) of each.
            run = np.flatnonzero(whole[1:] != whole[:-1] + 1)
            starts = np.concatenate([starts, whole[:1], whole[run + 1]])
            ends = np.concatenate([ends, whole[run] + 1, whole[-1:] + 1])
        # Differences first, then their sum: less round-off than two big sums.
        mom = (np.take(cum, ends, axis=0) - np.take(cum, starts, axis=0)).sum(axis=0)
    else:
        # Prefix sums at leaf boundaries (see Solid): the tree's ranges end on them (or
        # at T, the last row), so row ⌈b / st⌉; the whole triangles of the opened
        # leaves are summed directly.
        mom = (np.take(cum, -(-ends // st), axis=0)
               - np.take(cum, -(-starts // st), axis=0)).sum(axis=0)
        if len(whole):
            m = np.empty((NCOL, len(whole)))
            weighted_moments_cm(body.tris, body.origin, getattr(body, "weight", None),
                                getattr(body, "area_weight", None), whole, 0, len(whole), m)
            mom = mom + m.sum(axis=1)
    (a, pab, pac), sign, sel, seg, keys, s_range = lone_tips(tris, sf, code, nwet, body.faces,
                                                             cand, len(body.vertices))
    if known is not None and s_range is not None:
        known.append(s_range)
    if not len(sel):
        return mom, seg, keys
    org = body.origin[:, None]
    part = moments_cm(a - org, pab - org, pac - org)                          # (31, m)
    w = getattr(body, "weight", None)
    if w is not None:
        sign = sign * w[cand[sel]]
    aw = getattr(body, "area_weight", None)
    if aw is not None:
        part[0] *= aw[cand[sel]]
    return mom + part @ sign, seg, keys


def _composite_moments(body, plane, parts):
    """:func:`wet_moments` of a body with ``weighted_parts``: its own triangles plus
    Σ w_i × each part's (solids about the same origin). The waterline is the body's own:
    a part inside it (a flooded compartment) has a free surface, not a waterline, so its
    segments are left out; the waterplane integrals of route 2 carry the weights."""
    mom, seg, keys = wet_moments(_Own(body), plane)
    for solid, w in parts:
        mom = mom + w * wet_moments(solid, plane)[0]
    return mom, seg, keys


class _Own:
    """A view of a solid without its weighted parts (its own triangles only)."""

    __slots__ = ("tree", "cum", "cum_stride", "tris", "faces", "vertices", "origin", "weight",
                 "area_weight", "contact_patch")

    def __init__(self, body):
        for k in self.__slots__:
            setattr(self, k, getattr(body, k, None))


class WetState:
    """The few numbers a solver needs at one plane, without the report quantities.

    Attributes (body axes, metres): ``volume`` V, ``cob`` B (3,), ``awp`` waterplane area,
    ``cof`` F (3,), ``it``, ``il``, ``ixy`` (about F, in the plane's frame e1, e2),
    ``frame`` (3, 3) rows e1, e2, k, ``plane``, ``smin`` and ``smax`` (the lowest and
    highest vertex heights above the plane: a pass over all vertices, made when asked),
    ``known_range`` (the lowest and highest height of the cut triangles' vertices, known
    for free: smin ≤ lo and smax ≥ hi; None without a waterline), ``seg`` and ``keys``
    (the waterline), and ``submerged`` (no vertex above the plane).
    """

    __slots__ = ("plane", "frame", "volume", "cob", "awp", "cof", "it", "il", "ixy",
                 "seg", "keys", "_body", "_range", "known_range")

    def _heights(self):
        # A pass over all vertices, made only when a solver asks (for its bracket).
        if self._range is None:
            self._range = self._body.height_range(self.plane)
        return self._range

    @property
    def smin(self):
        return self._heights()[0]

    @property
    def smax(self):
        return self._heights()[1]

    @property
    def submerged(self):
        # A cut triangle has a vertex on or above the plane: no pass over the vertices.
        if len(self.seg):
            return False
        return self._heights()[1] < 0


def anchored(body, plane):
    """The same plane through the point nearest the body's origin when its own point lies
    farther off than the body's size. The moments are shifted from the body's origin to
    the plane's point and I_T, I_L taken back to the centroid (parallel axes): a model
    at y = 6.7e6 (UTM) under the plane through (x_ref, 0, T) lost 5e-4 of BM_T to that
    cancellation, and ``--waterplane 1e200,0,1,0,0,1`` (the plane z = 1) overflowed."""
    o = body.origin
    if float(np.max(np.abs(plane.point - o))) <= float(np.max(body.hi - body.lo)):
        return plane
    k = plane.normal
    return Plane(o - float(k @ (o - plane.point)) * k, k)


def wet_state(body, plane, check=True):
    """:class:`WetState` of a solid at a plane: the solver's fast path.

    Same exact integrals as :func:`hydrostatics`, minus the midship section, the
    coefficients and the polygon route. ``volume`` is 0 when the plane misses the body.
    """
    known = []
    mom, seg, keys = wet_moments(body, plane, known)
    if check:
        check_open_edges(body, plane)
    Q = plane.frame()
    st = WetState()
    st.known_range = known[0] if known else None
    st.plane, st.frame, st.seg, st.keys = plane, Q, seg, keys
    st._body, st._range = body, None
    pt = anchored(body, plane).point          # the moments about a point near the body
    (st.volume, st.cob, st.awp, st.cof, st.it, st.il,
     st.ixy) = _core_one(mom, pt - body.origin, pt, Q)
    return st


def _core_one(mom, d, point, Q):
    """The solver's part of :func:`core_batch` for one plane: V, B, A_wp, F, I_T, I_L, I_xy.

    Only the moments contracted with k = Q[2] are needed (every quantity is an integral
    of something times n·k): with a0 = ∫ n·k, a1_a = ∫ r_a n·k and S_ab = ∫ r_a r_b n·k
    about the body origin, the shift d = p − origin gives a1′ = a1 − a0 d and
    S′ = S − d a1ᵀ − a1 dᵀ + a0 d dᵀ, and the frame v = Q a1′, W = Q S′ Qᵀ. Then
    V = v_z′, V B′ = (W_x′z′, W_y′z′, ½ W_z′z′), A_wp = −a0, A_wp F′ = −(v_x′, v_y′),
    I_L = −W_x′x′ − A_wp x_F′², I_T = −W_y′y′ − A_wp y_F′², I_xy = −W_x′y′ − A_wp x_F′ y_F′.

    Returns (volume, cob (3,), awp, cof (3,), it, il, ixy), the volume and area 0 where
    they are not positive (as :func:`core_batch`).
    """
    k = Q[2]
    a0 = float(mom[1:4] @ k)
    a1 = mom[4:13].reshape(3, 3) @ k
    q = mom[13:31].reshape(6, 3) @ k
    S = q[_SYM]                                                     # (3, 3)
    a1s = a1 - a0 * d
    da = np.outer(d, a1)
    Ss = S - da - da.T + a0 * np.outer(d, d)
    v = Q @ a1s
    W = Q @ Ss @ Q.T
    V = float(v[2])
    if V > 0:
        cob = point + Q.T @ (np.array([W[0, 2], W[1, 2], 0.5 * W[2, 2]]) / V)
    else:
        V = 0.0
        cob = point + Q.T @ np.array([W[0, 2], W[1, 2], 0.5 * W[2, 2]])
    awp = -a0
    if awp > 0:
        xf, yf = float(-v[0] / awp), float(-v[1] / awp)
        il = float(-W[0, 0] - awp * xf * xf)
        it = float(-W[1, 1] - awp * yf * yf)
        ixy = float(-W[0, 1] - awp * xf * yf)
    else:
        awp = xf = yf = il = it = ixy = 0.0
    cof = point + Q.T @ np.array([xf, yf, 0.0])
    return V, cob, awp, cof, it, il, ixy


#: The symmetric 3×3 matrix of the 6 packed pairs (00, 11, 22, 01, 02, 12).
_SYM = np.array([[0, 3, 4], [3, 1, 5], [4, 5, 2]])


def hydrostatics(body, draft=None, heel=0.0, trim=0.0, plane=None, rho=RHO_SEA, x_ref=None,
                 allow_submerged=False):
    """Hydrostatics of ``body`` at a draft/heel/trim or at a given waterplane.

    Parameters
    ----------
    body : Body
    draft : float, optional
        Height (m) above z = 0 of the plane at (x_ref, 0).
    heel, trim : float
        Degrees; see :mod:`trihydro.geometry.plane` for the convention.
    plane : Plane, optional
        The waterplane itself, instead of draft/heel/trim.
    rho : float
        Water density (t/m³).
    x_ref : float, optional
        Reference station (m); default the middle of the hulls' length.
    allow_submerged : bool
        Accept a plane above the whole body (used by solvers).

    Returns
    -------
    Hydrostatics
    """
    x_ref = body.x_mid if x_ref is None else float(x_ref)
    if plane is None:
        if draft is None:
            raise TrihydroError("hydrostatics: give a draft or a waterplane")
        plane = Plane.from_draft(draft, heel, trim, x_ref)
    plane = anchored(body, plane)
    mom, seg, keys = wet_moments(body, plane)
    check_open_edges(body, plane)
    smin, smax = body.height_range(plane)
    if not allow_submerged and smax < 0:
        what = ("draft %.4g m is above the top of the hull (z = %.4g m)" % (draft, body.hi[2])
                if draft is not None and heel == 0 and trim == 0
                else "the waterplane %s is above the whole body" % plane)
        raise TrihydroError("%s: %s; the body is fully submerged"
                            % (body.source or "model", what))
    d = plane.draft_at(x_ref)
    k = plane.normal
    # The midship section is the body's station x = x_ref, vertical whatever the attitude.
    am = station_area(body, plane, x_ref)
    # The T of the coefficients: the draft from the keel, z = 0 (the moulded baseline, so
    # that a sonar dome below it does not count), else the deepest wet point's depth.
    depth = coefficient_depth(body, k, d, smin)
    return properties_batch(body, [plane], mom[None], seg, keys,
                            np.zeros(len(seg), dtype=np.int64), [depth], rho, x_ref, [am])[0]


#: Most (triangle, draft) pairs an upright table cuts at once (see :func:`upright_table`).
PAIRS_PER_CHUNK = 100_000


def _cut_pairs(body, mom, d, ds_order, ids, jlo, jhi, zmid):
    """Add to ``mom`` (D, 31) the tips of the triangles ``ids`` cut at the drafts of
    sorted positions ``jlo[i]`` to ``jhi[i]`` for each ``ids[i]``; return their waterline
    segments (S, 2, 3), keys (S, 2) and draft rows (S,), grouped by draft."""
    tri = np.repeat(ids, jhi - jlo)
    j = ds_order[ranges_to_indices(jlo, jhi)]
    # Group the pairs by draft (a radix sort on small integers).
    o = np.argsort(j.astype(np.int16) if len(d) < 32768 else j, kind="stable")
    tri, j = tri[o], j[o]
    dj = d[j]
    # Only the lowest vertex wet (z_mid >= T): the tip at the lowest vertex is the wet
    # part. Otherwise the highest vertex is the lone dry one.
    lone_wet = zmid[tri] >= dj
    # Each cut triangle rolled (cyclically, so its orientation is kept) to start at its
    # lone vertex: the lowest where it alone is wet, else the highest.
    # (Flat np.take gathers, row 3·triangle + corner: a third of fancy indexing's time.)
    zt = np.take(body.tris[:, :, 2], tri, axis=0)                        # (P, 3)
    start = np.where(lone_wet, np.argmin(zt, axis=1), np.argmax(zt, axis=1))
    at = (3 * tri)[:, None] + (start[:, None] + np.arange(3)) % 3
    r = np.ascontiguousarray(np.take(body.tris.reshape(-1, 3), at, axis=0)
                             .transpose(1, 2, 0))                        # (3, 3, P)
    ids = np.ascontiguousarray(np.take(body.faces, at).T)                # (3, P)
    del zt, at
    (a, b, c), seg, keys = clip_tips(r, r[:, 2] - dj, ids, lone_wet, len(body.vertices))
    if len(tri):
        org = body.origin[:, None]
        part = moments_cm(a - org, b - org, c - org)                       # (31, P)
        part *= np.where(lone_wet, 1.0, -1.0)            # a dry tip is taken off the whole
        if getattr(body, "weight", None) is not None:
            part *= body.weight[tri]
        if getattr(body, "area_weight", None) is not None:
            part[0] *= body.area_weight[tri]
        counts = np.bincount(j, minlength=len(d))
        has = counts > 0
        mom[has] += np.add.reduceat(part, (np.cumsum(counts) - counts)[has], axis=1).T
    return seg, keys, j


def upright_table(body, drafts, rho=RHO_SEA, x_ref=None):
    """Upright hydrostatics at many drafts, at little more than the cost of one.

    Triangles are sorted once by the height of their middle vertex. At a draft T, those
    with z_mid < T are a prefix of that order (wholly wet, or wet but for a dry tip at
    their highest vertex), summed by one lookup in the prefix sums of their moments. The
    (triangle, draft) pairs that straddle (z_min < T ≤ z_max) are found for all drafts at
    once by two binary searches per triangle; each adds its wet tip or takes off its dry
    tip (:func:`trihydro.geometry.clip.clip_tips`), all in one vectorised pass.

    Parameters
    ----------
    body : Body
    drafts : array_like, shape (D,)
    rho, x_ref : see :func:`hydrostatics`

    Returns
    -------
    list of Hydrostatics, length D
    """
    x_ref = body.x_mid if x_ref is None else float(x_ref)
    d = np.atleast_1d(np.asarray(drafts, dtype=float))
    src = body.source or "model"
    for t in d:
        if not t > body.lo[2]:
            raise TrihydroError("%s: draft %.4g m is at or below the bottom of the hulls "
                                "(z = %.4g m)" % (src, t, body.lo[2]))
        if not t < body.hi[2]:
            raise TrihydroError("%s: draft %.4g m is above the top of the hull (z = %.4g m); "
                                "the body is fully submerged" % (src, t, body.hi[2]))
    dry = [e for e in (body.open_edges, getattr(body, "dry_edges", ())) if len(e)]
    cross = [c["points"][:, 2].min() for c in getattr(body, "crossings", ())]
    if dry or cross:
        low = min([float(body.vertices[e][:, :, 2].min()) for e in dry] + cross)
        t = d[d > low]
        if len(t):
            check_open_edges(body, body.vertices[:, 2] - t.max())
    # Every triangle with its middle vertex under T is either wholly wet or has two wet
    # vertices (wet part = whole − dry tip): one prefix sum over z_mid covers both, and
    # the tips add or subtract. Those with only their lowest vertex wet add a wet tip.
    ix = body.upright_index()
    zmin, zmid, zmax = ix["zmin"], ix["zmid"], ix["zmax"]
    mom = body.upright_sums(np.searchsorted(zmid[ix["order"]], d, side="left"))  # (D, 31)
    # Pairs (triangle, draft) with z_min < T <= z_max, by draft, in chunks of drafts of
    # at most PAIRS_PER_CHUNK pairs (a pair's working arrays take about 600 bytes; what
    # is kept, its waterline segment, about 70).
    ds_order = np.argsort(d, kind="stable")
    ds = d[ds_order]
    jlo = np.searchsorted(ds, zmin, side="right")
    jhi = np.searchsorted(ds, zmax, side="right")
    D = len(d)
    per = np.cumsum(np.bincount(jlo, minlength=D + 1) - np.bincount(jhi, minlength=D + 1))
    cum = np.concatenate([[0], np.cumsum(per[:D])])      # pairs before sorted draft k
    from ..limits import MAX_CUT_PAIRS
    if cum[-1] > MAX_CUT_PAIRS:
        raise TrihydroError(
            "%s: the waterlines of %d drafts cross %d triangles in all (%d a draft on "
            "average), more than the limit of %d (about 2 GB): give fewer drafts or a "
            "coarser step" % (src, D, int(cum[-1]), int(cum[-1]) // D, MAX_CUT_PAIRS))
    segs, keyss, rows = [], [], []
    ids = np.flatnonzero(jhi > jlo)                     # the triangles any draft cuts
    jlo, jhi = jlo[ids], jhi[ids]
    k0 = 0
    while k0 < D:
        k1 = int(np.searchsorted(cum, cum[k0] + PAIRS_PER_CHUNK, side="right")) - 1
        k1 = min(max(k1, k0 + 1), D)
        seg, keys, j = _cut_pairs(body, mom, d, ds_order, ids, np.clip(jlo, k0, k1),
                                  np.clip(jhi, k0, k1), zmid)
        segs.append(seg)
        keyss.append(keys)
        rows.append(j)
        k0 = k1
    seg, keys, j = np.concatenate(segs), np.concatenate(keyss), np.concatenate(rows)
    if len(rows) > 1 and len(j) and np.any(j[1:] < j[:-1]):
        o = np.argsort(j, kind="stable")              # drafts not given in increasing order
        seg, keys, j = seg[o], keys[o], j[o]
    patch = getattr(body, "contact_patch", None)
    if patch is not None:
        # Faces in contact: twice the wet part of their common patch is not wetted.
        step = max(1, 2_000_000 // (3 * len(patch)))
        for s0 in range(0, len(d), step):
            dd = d[s0:s0 + step]
            h = patch[None, :, :, 2] - dd[:, None, None]
            mom[s0:s0 + step, 0] -= 2.0 * wet_areas(patch[None], h,
                                                     _patch_areas(body)[0]).sum(axis=1)
    sec = section_segments(body, np.array([x_ref, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    am = submerged_section_areas(sec, d)
    k = np.array([0.0, 0.0, 1.0])
    planes = [Plane([x_ref, 0.0, t], k) for t in d]
    depth = upright_depths(body, d)                      # the T of the coefficients
    return properties_batch(body, planes, mom, seg, keys, j, depth, rho, x_ref, am)
