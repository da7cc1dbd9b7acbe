"""Tanks and compartments against the hulls: each must lie inside them, two tanks (or
two compartments) must not overlap, and no two may share a name (:func:`check_space_names`).

A loading takes a tank's fluid from the tank's own mesh: a tank outside every hull puts a
weight where the ship is not, and two tanks that overlap hold the fluid of their common
volume twice. Neither shows in any number a loading prints, so :func:`check_spaces`,
called when a :class:`trihydro.hydro.body.Body` is built, says so in a note naming the
spaces and how much of their volume is at fault, and records what it found
(``body.space_outside``, ``body.space_overlaps``); a loading that fills such a tank is
then an error (:mod:`trihydro.loading.resolve`).

The tests are winding numbers (:func:`ray_winding`, one vertical ray a point; the
solid angles of :func:`trihydro.geometry.topology.winding_numbers` where a ray is unsure)
of sample points: the space's vertices (on a large hull an even sample, the extreme ones
along each axis always in), then, when all are in, its edges' middles and faces' centres
(a face may span a gap of a concave hull), and, where one is out or two spaces' boxes
overlap, the centres of a grid of cells over its box that lie inside it, which estimate
the volumes.
"""
from __future__ import annotations

import numpy as np

from ..errors import TrihydroError, note
from ..geometry.intersect import box_overlap_pairs
from ..geometry.topology import winding_numbers

#: Point-triangle pairs one test may take (:func:`ray_winding`, about 10 ns each; points
#: are sampled below it, the extreme ones always in), so a space's check takes a few ms.
MAX_WORK = 1_000_000
#: Cells per axis of the grid that samples a space's inside (even).
GRID = 8


def check_space_names(components, source):
    """Refuse two tanks or compartments of one name.

    A loading condition, ``tank --tank`` and the damage cases refer to tanks and
    compartments by name, and a tank's fluid has one free surface in one closed space:
    two spaces of one name would leave one of them silently out. Hull parts may share a
    name (the pieces of one hull, the two amas).

    Raises
    ------
    TrihydroError
        Naming both components: their roles, places in the model (index, layer) and
        x extents.
    """
    seen = {}
    for i, c in enumerate(components):
        if c.role not in ("tank", "compartment"):
            continue
        other = seen.get(c.name)
        if other is None:
            seen[c.name] = (i, c)
            continue

        def where(k, comp):
            v = np.asarray(comp.vertices, dtype=float)
            layer = comp.extra.get("layer")
            return "a %s (component %d%s, x %.4g..%.4g m)" % (
                comp.role, k, ', layer "%s"' % layer if layer else "",
                float(v[:, 0].min()), float(v[:, 0].max()))

        raise TrihydroError('%s: %s and %s are both named "%s": tanks and compartments are '
                            "referred to by name (loading conditions, tank --tank, damage "
                            "cases), so each name must be unique; rename one"
                            % (source, where(*other), where(i, c), c.name))


def _even(ids, k):
    """At most k of the indices ``ids``, evenly spread."""
    if len(ids) <= k:
        return ids
    return ids[np.linspace(0, len(ids) - 1, max(1, k)).astype(np.int64)]


def _inside_samples(comp):
    """Centres of grid cells inside a closed component, as a sample of its volume."""
    tris = comp.vertices[comp.faces]
    lo, hi = comp.vertices.min(axis=0), comp.vertices.max(axis=0)
    n = GRID
    while n > 2 and n ** 3 * len(tris) > MAX_WORK:
        n -= 2                                       # even: centres symmetric in the box
    axes = [lo[a] + (hi[a] - lo[a]) * (np.arange(n) + 0.5) / n for a in range(3)]
    g = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    w, on = _winding(g, tris, float(np.max(hi - lo)))
    return g[(np.abs(w) > 0.5) & ~on]


def _surface_points(comp):
    """The middles of a closed component's edges and the centres of its faces, (K, 3)."""
    tris = comp.vertices[comp.faces]
    mids = 0.5 * (tris + tris[:, [1, 2, 0]])                 # each edge twice: once kept
    a, b = comp.faces, comp.faces[:, [1, 2, 0]]
    once = (a < b).ravel()
    return np.concatenate([mids.reshape(-1, 3)[once], tris.mean(axis=1)])


def projections(tris):
    """The triangles' xy projections for :func:`ray_winding`: (xlo, xhi, ylo, yhi, A),
    each shape (T,), with A the signed area ×2 of the projection. A mesh tested many
    times is projected once."""
    x, y = tris[:, :, 0], tris[:, :, 1]
    area = ((x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0])
            - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0]))
    lo, hi = np.minimum, np.maximum
    return (lo(lo(x[:, 0], x[:, 1]), x[:, 2]), hi(hi(x[:, 0], x[:, 1]), x[:, 2]),
            lo(lo(y[:, 0], y[:, 1]), y[:, 2]), hi(hi(y[:, 0], y[:, 1]), y[:, 2]), area)


def ray_winding(points, tris, chunk=32, scale=None, proj=None):
    """Winding numbers of points about a closed triangle mesh, by a vertical ray each.

    The ray from p upward crosses the triangles whose xy-projection holds p above p; for
    a mesh wound outward each crossing adds sign(n_z), so the sum is the winding number
    (1 inside, 0 outside). With barycentric weights λ_i of p in a projection of signed
    area A: p is inside it when every λ_i A > 0, and the crossing is at
    z = Σ λ_i z_i. A point whose ray meets an edge or a vertex in projection (some
    |λ_i| ≤ 1e-9), or that lies on a face (|z − p_z| ≤ 1e-9 of the mesh's size), is
    *unsure* (left to the exact :func:`winding_numbers`). A few
    comparisons per point–triangle pair: some 20 times cheaper than the solid angles.
    ``proj``: :func:`projections` of ``tris``, if made already.

    Returns
    -------
    w : ndarray of int, shape (P,)
    unsure : ndarray of bool, shape (P,)
    """
    P = len(points)
    w = np.zeros(P, np.int64)
    unsure = np.zeros(P, bool)
    if not P or not len(tris):
        return w, unsure
    x, y, z = tris[:, :, 0], tris[:, :, 1], tris[:, :, 2]
    if scale is None:
        scale = float(np.ptp(tris.reshape(-1, 3), axis=0).max())
    tol = 1e-9 * (scale or 1.0)
    xlo, xhi, ylo, yhi, area = projections(tris) if proj is None else proj
    for s0 in range(0, P, chunk):
        p = points[s0:s0 + chunk]
        px, py = p[:, 0:1], p[:, 1:2]
        ci, ti = np.nonzero((xlo <= px) & (px <= xhi) & (ylo <= py) & (py <= yhi)
                            & (area != 0.0))
        if not len(ci):
            continue
        X, Y, Z, A = x[ti], y[ti], z[ti], area[ti]
        qx, qy = points[s0 + ci, 0], points[s0 + ci, 1]
        lam = np.empty((len(ti), 3))
        for i in range(3):
            j, k = (i + 1) % 3, (i + 2) % 3
            lam[:, i] = ((X[:, j] - qx) * (Y[:, k] - qy) - (X[:, k] - qx) * (Y[:, j] - qy)) / A
        edge = np.any(np.abs(lam) <= 1e-9, axis=1) & np.all(lam >= -1e-9, axis=1)
        hit = np.all(lam > 1e-9, axis=1)
        dz = (lam * Z).sum(axis=1) - points[s0 + ci, 2]
        above = dz > 0
        np.add.at(w, s0 + ci[hit & above], np.sign(A[hit & above]).astype(np.int64))
        # On a face (a tank's top against the deck) or its ray along an edge.
        unsure[s0 + ci[edge | (hit & (np.abs(dz) <= tol))]] = True
    return w, unsure


def _winding(points, tris, scale, unsure=None, w=None):
    """(w, on): winding numbers (float) by :func:`ray_winding`, the exact solid angles of
    :func:`winding_numbers` for the points whose ray is unsure (``unsure`` and ``w`` when
    the rays were cast already); ``on``: on a triangle."""
    if unsure is None:
        w, unsure = ray_winding(points, tris, scale=scale)
    w = w.astype(float)
    on = np.zeros(len(points), bool)
    if unsure.any():
        w[unsure], on[unsure] = winding_numbers(points[unsure], tris, return_on=True)
    return w, on


def _outside(points, tris, threshold, box=None, toward=None, proj=None):
    """(count, of): how many of the points lie outside the closed triangles, of how many
    tested. Points outside ``box`` (lo, hi) are out for certain; of the others an even
    sample within MAX_WORK point-triangle pairs is tested, |w| <= threshold and not on a
    triangle being out, and the count scaled to all of them. A point whose ray is unsure
    (on a face, along an edge) is tested again a hair (1e-7 of the mesh's size) toward
    ``toward`` (the space's centre: just inside the space at that corner), and only
    those still unsure by the exact solid angles. ``proj``: :func:`projections` of
    ``tris``, if made already."""
    n = len(points)
    if not n:
        return 0.0, 0
    far = (np.zeros(n, bool) if box is None
           else ~np.all((points >= box[0]) & (points <= box[1]), axis=1))
    rest = np.flatnonzero(~far)
    scale = float(np.max(box[1] - box[0])) if box is not None else 1.0
    k = max(1, MAX_WORK // max(1, len(tris)))
    ids = _even(rest, k)
    if len(ids) < len(rest):
        # The points farthest out along each axis (the likeliest to be outside) first.
        q = points[rest]
        ext = rest[np.concatenate([q.argmin(axis=0), q.argmax(axis=0)])]
        ids = np.unique(np.concatenate([ext, _even(rest, max(0, k - len(ext)))]))
    if not len(ids):
        return float(n), n
    pts = points[ids]
    proj = projections(tris) if proj is None else proj
    w, unsure = ray_winding(pts, tris, scale=scale, proj=proj)
    if unsure.any() and toward is not None:
        u = np.flatnonzero(unsure)
        q = pts[u]
        d = np.asarray(toward, float) - q
        nd = np.linalg.norm(d, axis=1)
        # ... and a tenth of that sideways, off the symmetry planes' edges (y = 0).
        q = (q + d * (1e-7 * scale / np.where(nd > 0, nd, 1.0))[:, None]
             + 1e-8 * scale * np.array([0.5377, 0.8431, 0.0]))
        w[u], unsure[u] = ray_winding(q, tris, scale=scale, proj=proj)
    w, on = _winding(pts, tris, scale, unsure, w)      # still unsure: the solid angles
    out = (np.abs(w) <= threshold) & ~on
    return float(far.sum()) + out.mean() * len(rest), n


def check_spaces(body):
    """Tanks and compartments outside the hulls, and tanks (compartments) that overlap.

    Notes go to ``body.notes``. Sets ``body.space_outside``: {name: dict(volume, outside
    (m³, estimated), fraction, vertices_out, vertices, wholly)}, and
    ``body.space_overlaps``: [(name_a, name_b, volume m³ estimated)].
    """
    body.space_outside = {}
    body.space_overlaps = []
    spaces = [c for c in body.components if c.role in ("tank", "compartment")
              and c.is_closed and len(c.faces)]
    if not spaces:
        return
    src = body.source or "model"
    cache = {}

    def samples(c):
        """Grid points inside ``c`` (made when a volume is to be estimated)."""
        if c.name not in cache:
            cache[c.name] = _inside_samples(c)
        return cache[c.name]

    vols = {c.name: abs(c.volume()) for c in spaces}
    if all(h.is_closed for h in body.hulls):        # an open hull has no inside to test
        hull = body.tris
        hlo, hhi = body.lo, body.hi
        proj = projections(hull)
        for c in spaces:
            # Vertices on the hull's surface are in (a tank against the shell): only a
            # winding number clearly below 1/2 is out.
            centre = c.vertices.mean(axis=0)
            v_out, nv = _outside(c.vertices, hull, 0.25, (hlo, hhi), centre, proj)
            between = ""
            if v_out == 0:
                # Every vertex (tested) inside: so are the faces, unless one spans a gap
                # of the hull (a box across a catamaran's two hulls): its edges' middles
                # and centre show it.
                p_out, npts = _outside(_surface_points(c), hull, 0.25, (hlo, hhi), centre,
                                       proj)
                if p_out == 0:
                    continue
                between = (" but %d of its %d edge middles and face centres"
                           % (int(round(p_out)), npts))
            s_out, ns = _outside(samples(c), hull, 0.5, (hlo, hhi), centre, proj)
            if between and s_out == 0:
                continue                       # a sliver of a face: below the grid's cells
            frac = s_out / ns if ns else float(v_out == nv)
            wholly = v_out == nv and s_out == ns
            d = {"volume": vols[c.name], "outside": frac * vols[c.name], "fraction": frac,
                 "vertices_out": int(round(v_out)), "vertices": nv, "wholly": wholly}
            body.space_outside[c.name] = d
            note(body.notes, "%s: %s \"%s\" lies %s outside the hulls: about %.4g m³ (%.0f "
                 "%%) of its %.6g m³, %d of its %d vertices%s%s; %s" % (
                     src, c.role, c.name, "wholly" if wholly else "partly", d["outside"],
                     100.0 * frac, vols[c.name], d["vertices_out"], d["vertices"], between,
                     _sampled(c, len(hull)), _why_outside(c.role, wholly)))
    for role in ("tank", "compartment"):
        group = [c for c in spaces if c.role == role]
        if len(group) < 2:
            continue
        lo = np.array([c.vertices.min(axis=0) for c in group])
        hi = np.array([c.vertices.max(axis=0) for c in group])
        size = float((hi.max(axis=0) - lo.min(axis=0)).max()) or 1.0
        for i, j in box_overlap_pairs(lo, hi, 1e-9 * size):
            a, b = group[i], group[j]
            if vols[a.name] > vols[b.name]:
                a, b = b, a                          # sample the smaller one
            pts = samples(a)
            if not len(pts):
                continue
            out, n = _outside(pts, b.vertices[b.faces], 0.5,
                              (b.vertices.min(axis=0), b.vertices.max(axis=0)))
            frac = 1.0 - out / n
            if frac <= 0.0:
                continue
            v = frac * vols[a.name]
            x, y = sorted((a.name, b.name))
            body.space_overlaps.append((x, y, v))
            note(body.notes, "%s: %ss \"%s\" and \"%s\" overlap: about %.4g m³ (%.0f %% of "
                 "\"%s\") lies in both, %s" % (src, role, x, y, v, 100.0 * frac, a.name,
                                              "so its fluid would count twice; a loading "
                                              "that fills both is an error" if role == "tank"
                                              else "so its flooding would count twice"))


def _sampled(comp, n_tris):
    """' (estimated from a sample)' when the vertices were sampled."""
    return (" (estimated from a sample)" if len(comp.vertices) * n_tris > MAX_WORK
            else "")


def _why_outside(role, wholly):
    if not wholly:
        return "check its mesh against the hull's"
    if role == "tank":
        return "its fluid would not be in the ship: a loading that fills it is an error"
    return "flooding it would take away buoyancy the hull does not have"
