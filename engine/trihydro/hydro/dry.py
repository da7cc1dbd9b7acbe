"""Features of a hull that must stay above water, checked at every waterplane.

Open edges, non-manifold edges that are not just closed shells meeting along an edge,
vertices of one closed shell inside another (overlaps), and the points where hull
surfaces cross (a shell through itself, two through each other): each is allowed above
water with the note the body gave when it was built, and an error naming the
components and the place once under water.
"""
from __future__ import annotations

import numpy as np

from ..errors import TrihydroError
from ..geometry.plane import Plane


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
    _check_dry(body, plane)
    oe = body.open_edges
    if not len(oe):
        return
    under = _under_water(body, oe, plane)
    if not under.any():
        return
    idx = np.nonzero(under)[0]
    parts = body.open_edge_part[idx]
    comps = sorted({body.part_names[i] for i in parts})
    mids = body.vertices[oe[idx]].mean(axis=1)
    first = ", ".join("(%.4g, %.4g, %.4g)" % tuple(m) for m in mids[:3])
    brep = ""
    hulls = getattr(body, "hulls", None)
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
    """The error of a load an open body cannot float with its open edges dry."""
    return ("%s: the body sinks to its open edges: at %s the water reaches the lowest "
            "open edge with %.6g m3 displaced, less than the %.6g m3 the load needs; the "
            "mesh of %s is open (open edges between z = %.4g and %.4g m), so its volume "
            "with the open part closed is unknown"
            % (what, "heel %.4f deg, trim %.4f deg" % plane.angles(), top, volume,
               body.source or "the model", *open_edge_z(body)))
