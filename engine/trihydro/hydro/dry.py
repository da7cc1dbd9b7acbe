"""Features of a hull that must stay above water, checked at every waterplane.

Open edges, non-manifold edges that are not just closed shells meeting along an edge,
vertices of one closed shell inside another (overlaps), and the points where hull
surfaces cross (a shell through itself, two through each other): each is allowed above
water with the note the body gave when it was built, and an error naming the
components and the place once under water. Also the notes of those features when the
body is built (many pairs of shells are one note) and the sign of a mesh exported unwelded.
"""
from __future__ import annotations

import numpy as np

from ..errors import TrihydroError, note
from ..geometry.plane import Plane
from ..geometry.topology import weld_gap

#: Pairs of shells (crossing, overlapping) given one note each; more are one note, which
#: names this many of them (a triangle soup can make thousands of pairs).
PAIRS_NOTED = 3


def heights(points, plane):
    """Signed heights s = (r − p)·k, elementwise so that equal points give equal bits."""
    p, k = plane.point, plane.normal
    return ((points[..., 0] - p[0]) * k[0] + (points[..., 1] - p[1]) * k[1]
            + (points[..., 2] - p[2]) * k[2])


def _under_water(body, edges, plane):
    """Which edges (E, 2) of ``body`` have an end under water, shape (E,): ``plane`` a
    Plane, or the heights (N,) of all the body's vertices."""
    if isinstance(plane, Plane):
        return (heights(body.vertices[edges], plane) < 0).any(axis=1)
    return (np.asarray(plane)[edges] < 0).any(axis=1)


def check_open_edges(body, plane):
    """Raise if an open edge of a hull has an end under water.

    The message names the components and where the edges are; for a component sampled
    from a .3dm, also the Brep edge each came from.

    Parameters
    ----------
    body : Solid
    plane : Plane, or ndarray of shape (N,) with the heights of all the body's vertices.
    """
    oe = body.open_edges
    under = _under_water(body, oe, plane) if len(oe) else np.zeros(0, bool)
    idx = np.nonzero(under)[0]
    parts = body.open_edge_part[idx]
    hulls = getattr(body, "hulls", None)
    gaps = [hulls[i] for i in sorted(set(parts.tolist()))
            if getattr(hulls[i], "weld_gap", None)] if hulls else []
    if gaps:
        # Unwelded: the open edges are the cause, whatever else (crossings) follows.
        c = gaps[0]
        raise TrihydroError(
            '%s: component "%s" is not welded: %d open edges are under the waterline, for '
            "example at %s; %s; the hull must be closed below the water"
            % (body.source or "model", c.name, int(np.sum(parts == hulls.index(c))),
               _fmt(body.vertices[oe[idx[parts == hulls.index(c)][0]]].mean(axis=0)),
               weld_hint(len(c.open_edges), *c.weld_gap)))
    _check_dry(body, plane)
    if not len(idx):
        return
    comps = sorted({body.part_names[i] for i in parts})
    mids = body.vertices[oe[idx]].mean(axis=1)
    first = ", ".join("(%.4g, %.4g, %.4g)" % tuple(m) for m in mids[:3])
    brep = ""
    if hulls:
        from .edges import labelled_edge_at
        ne = labelled_edge_at(hulls[parts[0]], mids[0])
        if ne is not None and ne.edge >= 0:
            brep = "; the first is on %s" % ne.describe()
    raise TrihydroError(
        "%s: %d open edges are under the waterline in component(s) %s, "
        "for example at %s%s; the hull must be closed below the water"
        % (body.source or "model", len(idx), ", ".join('"%s"' % c for c in comps), first, brep))


def _check_dry(body, plane):
    """Raise if a non-manifold edge, an overlap between components or a crossing of
    surfaces is under water."""
    de = getattr(body, "dry_edges", None)
    if de is None or not len(de):
        _check_crossings(body, plane)
        return
    under = _under_water(body, de, plane)
    if not under.any():
        _check_crossings(body, plane)
        return
    src = body.source or "model"
    for kind in (0, 1):
        idx = np.nonzero(under & (body.dry_kind == kind))[0]
        if not len(idx):
            continue
        mids = body.vertices[de[idx]].mean(axis=1)
        first = ", ".join("(%.4g, %.4g, %.4g)" % tuple(m) for m in mids[:3])
        names = body.part_names
        if kind == 0:
            comps = sorted({names[i] for i in body.dry_part[idx]})
            raise TrihydroError(
                "%s: %d non-manifold edges (used by more than two triangles) are under the "
                "waterline in component(s) %s, for example at %s; below the water the surface "
                "must be manifold (shells that meet along an edge, a fin or a T-junction make "
                "the inside ambiguous)"
                % (src, len(idx), ", ".join('"%s"' % c for c in comps), first))
        pairs = sorted({tuple(sorted((names[a], names[b])))
                        for a, b in zip(body.dry_part[idx], body.dry_other[idx])})
        what = "; ".join('"%s" and "%s"' % p if p[0] != p[1] else 'shells of "%s"' % p[0]
                         for p in pairs)
        raise TrihydroError(
            "%s: %s overlap under the waterline (%d vertices of one inside the other, for "
            "example at %s): their common volume would count twice; make them touch without "
            "overlapping, or join them into one closed mesh" % (src, what, len(idx), first))
    _check_crossings(body, plane)


def _check_crossings(body, plane):
    """Raise if a point where hull surfaces cross (``body.crossings``) is under water.

    ``plane`` is a Plane, or the heights of the body's vertices above an upright plane
    (then the plane is z = z_v − height of vertex 0).
    """
    cr = getattr(body, "crossings", None)
    if not cr:
        return
    if not isinstance(plane, Plane):
        t = float(body.vertices[0, 2] - np.asarray(plane)[0])
        plane = Plane(np.array([0.0, 0.0, t]), np.array([0.0, 0.0, 1.0]))
    for c in cr:
        h = heights(c["points"], plane)
        under = h < 0
        if under.any():
            p = c["points"][np.argmin(h)]
            raise TrihydroError(
                "%s: %s under the waterline (%s, the deepest at (%.4g, %.4g, %.4g)): %s"
                % (body.source or "model", c["what"],
                   c.get("under", "the surfaces cross at %d points found under it")
                   % int(under.sum()), p[0], p[1], p[2], c["why"]))


def _open_ends(body):
    """The ends of the body's open edges, shape (M, 3), or None for a closed body."""
    oe = getattr(body, "open_edges", None)
    if oe is None or not len(oe):
        return None
    return body.vertices[np.asarray(oe).ravel()]


def open_edge_z(body):
    """(lowest, highest) z of the open edges' ends (m), or None for a closed body."""
    ends = _open_ends(body)
    return None if ends is None else (float(ends[:, 2].min()), float(ends[:, 2].max()))


def open_top(body, k, origin):
    """For an open body, the offset c of the plane ``origin + c k`` (normal k) through the
    lowest end of its open edges: the highest plane whose displaced volume is defined (the
    volume with the open part closed is unknown). None for a closed body."""
    ends = _open_ends(body)
    return None if ends is None else float(((ends - origin) @ k).min())


def open_lid(body):
    """The level plane through an open body's lowest open edge: the one below which
    upright its volume is defined (the most it displaces that is known); None for a
    closed body."""
    z = open_edge_z(body)
    return None if z is None else Plane([0.0, 0.0, z[0]], [0.0, 0.0, 1.0])


def open_sink_message(body, what, volume, top, plane):
    """The error of a load an open body cannot float with its open edges dry (the two
    volumes with as many digits as it takes to tell them apart, 6 to 12)."""
    digits = next((d for d in range(6, 13) if "%.*g" % (d, top) != "%.*g" % (d, volume)),
                  12)
    return ("%s: the body sinks to its open edges: at %s the water reaches the lowest "
            "open edge with %.*g m3 displaced, %s than the %.*g m3 the load needs; the "
            "mesh of %s is open (open edges between z = %.4g and %.4g m), so its volume "
            "with the open part closed is unknown"
            % (what, "heel %.4f deg, trim %.4f deg" % plane.angles(), digits, top,
               "less" if top < volume else "no more", digits, volume,
               body.source or "the model", *open_edge_z(body)))


def _fmt(p):
    return "(%.4g, %.4g, %.4g)" % tuple(p)


def pair_notes(notes, src, items, many, each):
    """One note per pair of shells, or one for all when more than :data:`PAIRS_NOTED`.

    Parameters
    ----------
    notes : list of str
    src : str
        The file, for messages.
    items : list of (str, ndarray of shape (P, 3), str)
        Each pair's description ("shells 0 and 1 of ... pass through each other"), the
        points found and the pair's own note.
    many : str
        What the pairs do, for the note of many ("hull surfaces cross").
    each : str
        The end of the note of many (what happens once a point is under water).
    """
    if len(items) <= PAIRS_NOTED:
        for _, _, message in items:
            note(notes, message)
        return
    pts = np.concatenate([p for _, p, _ in items])
    low = min(items, key=lambda it: it[1][:, 2].min())
    note(notes, "%s: %d pairs of %s (%s; and %d more), at %d points found, z = %.4g to "
         "%.4g m, the lowest at %s (%s)%s"
         % (src, len(items), many, "; ".join(w for w, _, _ in items[:PAIRS_NOTED]),
            len(items) - PAIRS_NOTED, len(pts), pts[:, 2].min(), pts[:, 2].max(),
            _fmt(low[1][np.argmin(low[1][:, 2])]), low[0], each))


def crossing_records(found, part_of, first_shell, names, src, notes):
    """The crossings of hull surfaces found (:func:`~trihydro.geometry.intersect.
    find_intersections`: ``{(shell a, shell b): points}``) as records for
    :func:`_check_crossings`, with their notes (:func:`pair_notes`).

    ``part_of`` gives each shell's component, ``first_shell`` each component's first shell
    (and the total last), ``names`` the components' names.
    """
    out, items = [], []
    for (a, b), pts in sorted(found.items()):
        pa, pb = part_of[a], part_of[b]
        several = first_shell[pa + 1] - first_shell[pa] > 1
        if a == b:
            what = ('shell %d of component "%s" passes through itself'
                    % (a - first_shell[pa], names[pa]) if several
                    else 'component "%s" passes through itself' % names[pa])
            why = ("a surface that crosses itself has no one inside: the volume is wrong; "
                   "repair the mesh")
        else:
            what = ('shells %d and %d of component "%s" pass through each other'
                    % (a - first_shell[pa], b - first_shell[pa], names[pa]) if pa == pb
                    else 'components "%s" and "%s" pass through each other'
                    % (names[min(pa, pb)], names[max(pa, pb)]))
            why = ("their common volume would count twice; make them meet without "
                   "crossing, or join them into one closed mesh")
        low = pts[np.argmin(pts[:, 2])]
        items.append((what, pts, "%s: %s (the surfaces cross at %d points found, z = %.4g "
                      "to %.4g m, the lowest at %s): an error once any of them is under "
                      "water" % (src, what, len(pts), pts[:, 2].min(), pts[:, 2].max(),
                                 _fmt(low))))
        out.append({"what": what, "why": why, "points": pts})
    pair_notes(notes, src, items, "hull surfaces cross",
               ": each is an error once any of its points is under water")
    return out


def probe_weld(v, f, tol, nopen, where, notes):
    """Open edges left whose ends lie within 1000 × the weld tolerance ``tol`` of each
    other: a note (in ``notes``, for the component ``where``), and, when that would close
    most of the ``nopen`` open edges (a mesh exported unwelded, each face or patch its own
    copies of the vertices), (closed, gap, tol) for ``Component.weld_gap``, else None."""
    closed, gap = weld_gap(v, f, 1000 * tol) if nopen else (0, 0.0)
    if not closed:
        return None
    whole = 2 * closed >= nopen           # else a crack or two
    note(notes, "%s: %s%s" % (where, "the mesh is not welded: " if whole else "",
                              weld_hint(nopen, closed, gap, tol)))
    return (closed, gap, tol) if whole else None


def weld_hint(nopen, closed, gap, tol):
    """Why open edges are there when merging vertices a hair beyond the weld tolerance
    closes them (``Component.weld_gap``), and what to do."""
    return ("%d of its %d open edges close if vertices up to %.2g m apart are merged, "
            "beyond the weld tolerance of %.3g m (1e-9 of the model's size): exported with "
            "each face or patch its own copies of the vertices? Weld (join) its vertices in "
            "CAD with a tolerance above %.2g m" % (closed, nopen, gap, tol, gap))


def drop_walls(v, f, e, scale, where, notes):
    """(v, f, e) less a wall inside the mesh (:func:`~trihydro.geometry.contact.
    internal_walls`: two touching parts meshed as one, their common face triangulated
    differently on each side), with a note; the same arrays where there is none."""
    from ..geometry.contact import internal_walls
    from ..geometry.topology import Edges, compact
    wall = internal_walls(v, f, e, scale)
    if not wall.any():
        return v, f, e
    note(notes, "%s: removed %d triangles of a wall inside the mesh (two parts that touch, "
         "their common face triangulated differently on each side): the parts are one "
         "closed shell" % (where, int(wall.sum())))
    v, f = compact(v, f[~wall])
    return v, f, Edges(f, len(v))
