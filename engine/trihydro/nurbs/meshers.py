"""Meshers: one face into triangles, by its kind (see :mod:`trihydro.nurbs.planning`).

- :func:`mesh_planar`: a planar face (deck, transom, cap), trimmed or not, ear-clipped from
  its 3D edge loops;
- :func:`mesh_grid`: an untrimmed face, a structured grid whose boundary strips are zipped
  to the shared edge samples (a singular side is one vertex: its strip is a fan); its nodes
  come from the face's NURBS form in one pass where that form has the face's parameters
  (:func:`face_points`);
- :func:`mesh_uv`: a curved trimmed face, its loops pulled back to (u, v); grid cells well
  inside the trim are kept and the band between them and the trim is ear-clipped;
- :func:`mesh_render`: the render mesh saved in the file, its boundary points on the edge
  samples;
- :func:`mesh_objects`: mesh objects as they are.

Every mesher returns triangles counter-clockwise in (u, v) (normals along Su × Sv) as pool
ids; the caller flips faces with ``OrientationIsReversed``.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import TrihydroError
from ..geometry.polygon import area2, near_segments, points_in_polygon, triangulate_polygon
from .curves import nurbs_grid
from .edges import render_arrays
from .planning import pull, side_curve
from .records import fmt_point


def mesh_face(ctx, job):
    """Triangles (pool ids, shape (T, 3)) of one planned face."""
    if job.kind == "planar":
        return mesh_planar(ctx, job)
    if job.kind == "grid":
        return mesh_grid(ctx, job)
    if job.kind == "uv":
        return mesh_uv(ctx, job)
    return mesh_render(ctx, job)


def loop_ids(ctx, seq):
    """Point ids around a loop, first point not repeated, duplicates collapsed."""
    ids = []
    for kind, data, _ in seq:
        if kind == "vertex":
            part = [data]
        else:
            le = ctx.topo.ledges[data[0]]
            part = list(le.ids) if data[1] else list(le.ids[::-1])
        if ids and ids[-1] == part[0]:
            part = part[1:]
        ids.extend(part)
    while len(ids) > 1 and ids[-1] == ids[0]:
        ids.pop()
    out = []
    for i in ids:
        if not out or out[-1] != i:
            out.append(i)
    return out


def mesh_planar(ctx, job):
    """Triangles of a planar face: its 3D loops projected on its plane, ear-clipped."""
    loops = [(k, loop_ids(ctx, seq)) for k, seq, _ in job.loops]
    outer = [ids for k, ids in loops if k == "outer"][0]
    if len(outer) < 3:
        return np.zeros((0, 3), np.int64)
    pool = ctx.pool
    op = np.array([pool[i] for i in outer], float)
    # Newell normal: the outer loop runs counter-clockwise in (u, v), so this is the
    # direction of Su × Sv.
    nrm = np.cross(op, np.roll(op, -1, axis=0)).sum(axis=0)
    nn = np.linalg.norm(nrm)
    if nn == 0:
        return np.zeros((0, 3), np.int64)
    nrm /= nn
    e1 = np.cross(nrm, [1.0, 0, 0]) if abs(nrm[0]) < 0.9 else np.cross(nrm, [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(nrm, e1)
    def proj(ids):
        """Coordinates of pool points ``ids`` in the plane (e1, e2), shape (n, 2)."""
        q = np.array([pool[i] for i in ids], float)
        return np.stack([q @ e1, q @ e2], axis=1)
    holes = [ids for k, ids in loops if k == "inner" and len(ids) >= 3]
    return triangulate_polygon(proj(outer), [proj(h) for h in holes], outer, holes)


def side_points(ctx, job, side):
    """(ids, params) of a side in increasing parameter order."""
    u0, u1, v0, v1 = job.dom
    a, b = (u0, u1) if side in ("S", "N") else (v0, v1)
    by_trim = {}
    for kind, data, ti in job.loops[0][1]:
        by_trim.setdefault(ti, []).append((kind, data))
    ids = []
    for kind, data in [it for ti in job.sides[side] for it in by_trim.get(ti, [])]:
        if kind == "vertex":
            part = [data, data]
        else:
            le = ctx.topo.ledges[data[0]]
            part = list(le.ids) if data[1] else list(le.ids[::-1])
        if ids and ids[-1] == part[0]:
            part = part[1:]
        ids.extend(part)
    if side in ("N", "W"):
        ids = ids[::-1]
    if job.singular[side]:
        return [ids[0], ids[0]], np.array([a, b])
    sc = side_curve(job, side)
    P = ctx.pool
    # The ends are the domain's corners: only the points between them are projected.
    t = np.empty(len(ids))
    t[1:-1] = sc.project_many(np.array([P[i] for i in ids[1:-1]], float))[0]
    t[0], t[-1] = a, b
    if np.any(np.diff(t) < -1e-9 * (b - a)):
        raise TrihydroError(
            "%s: the points of its %s side do not run in order along the surface "
            "(a trim folds back); rebuild the surface in Rhino" % (ctx.where(job),
                                                                  side))
    return ids, t


def mesh_grid(ctx, job):
    """Triangles of an untrimmed face: an interior grid, zipped to its four sides."""
    U, V = job.U, job.V
    # Structured interior needs two intervals each way.
    if len(U) < 3:
        U = np.array([U[0], 0.5 * (U[0] + U[-1]), U[-1]])
    if len(V) < 3:
        V = np.array([V[0], 0.5 * (V[0] + V[-1]), V[-1]])
    nu, nv = len(U) - 1, len(V) - 1
    node, nodeP = grid_nodes(ctx, job, U, V)
    tris = []
    # Interior quads (i, j) -> (i+1, j) -> (i+1, j+1) -> (i, j+1): CCW in (u, v).
    if nu >= 3 and nv >= 3:
        ii, jj = np.meshgrid(np.arange(1, nu - 1), np.arange(1, nv - 1), indexing="ij")
        ii, jj = ii.ravel(), jj.ravel()
        q = np.stack([node[ii, jj], node[ii + 1, jj], node[ii + 1, jj + 1],
                      node[ii, jj + 1]], axis=1)
        X = np.stack([nodeP[ii, jj], nodeP[ii + 1, jj], nodeP[ii + 1, jj + 1],
                      nodeP[ii, jj + 1]], axis=1)
        tris.append(split_by_diagonal(X, q))
    u0, u1, v0, v1 = job.dom
    strips = []
    for side in "SENW":
        ids, t = side_points(ctx, job, side)
        if side in ("S", "N"):
            j = 1 if side == "S" else nv - 1
            inner = [int(node[i, j]) for i in range(1, nu)]
            iuv = np.stack([U[1:nu], np.full(nu - 1, V[j])], axis=1)
            buv = np.stack([t, np.full(len(t), v0 if side == "S" else v1)], axis=1)
            it = U[1:nu]
        else:
            i = 1 if side == "W" else nu - 1
            inner = [int(node[i, j]) for j in range(1, nv)]
            iuv = np.stack([np.full(nv - 1, U[i]), V[1:nv]], axis=1)
            buv = np.stack([np.full(len(t), u0 if side == "W" else u1), t], axis=1)
            it = V[1:nv]
        na = len(ids)
        gid = np.array(list(ids) + inner, dtype=np.int64)
        guv = np.concatenate([buv, iuv])
        zt = np.array(zipper(list(range(na)), t, list(range(na, na + len(inner))), it),
                      dtype=np.int64).reshape(-1, 3)
        if len(zt) == 0:
            continue
        # Counter-clockwise in (u, v), whatever side of the face the strip is on.
        a, b, c = guv[zt[:, 0]], guv[zt[:, 1]], guv[zt[:, 2]]
        ar = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        zt = np.where((ar < 0)[:, None], zt[:, ::-1], zt)
        g = gid[zt]
        ok = (g[:, 0] != g[:, 1]) & (g[:, 1] != g[:, 2]) & (g[:, 0] != g[:, 2]) & (ar != 0)
        strips.append(g[ok])
    tris.extend(strips)
    return np.concatenate(tris) if tris else np.zeros((0, 3), np.int64)


def grid_nodes(ctx, job, U, V):
    """The interior nodes (U[i], V[j]), 0 < i < nu, 0 < j < nv, evaluated into the pool.

    Returns
    -------
    node : ndarray of int, shape (nu + 1, nv + 1)
        Pool ids (interior entries only; the boundary ones are undefined).
    nodeP : ndarray, shape (nu + 1, nv + 1, 3)
        Their points (zero on the boundary).
    """
    nu, nv = len(U) - 1, len(V) - 1
    node = np.empty((nu + 1, nv + 1), dtype=np.int64)
    nodeP = np.zeros((nu + 1, nv + 1, 3))
    if nu < 2 or nv < 2:
        return node, nodeP
    nodeP[1:nu, 1:nv] = face_points(ctx, job, U[1:nu], V[1:nv])
    # Row by row (i, then j), as the pool ids have always been given.
    base = len(ctx.pool)
    ctx.pool.extend(nodeP[1:nu, 1:nv].reshape(-1, 3))
    node[1:nu, 1:nv] = base + np.arange((nu - 1) * (nv - 1)).reshape(nu - 1, nv - 1)
    return node, nodeP


def face_points(ctx, job, U, V):
    """The face's points at the grid U × V, shape (len(U), len(V), 3).

    From its NURBS form (:func:`nurbs_points`) where that serves, else point by point
    with ``PointAt``.
    """
    X = nurbs_points(ctx, job, U, V)
    if X is not None:
        return X
    pa = job.face.PointAt
    vs = V.tolist()
    read = job.read
    pts = [read(pa(u, v)) for u in U.tolist() for v in vs]
    return np.array(pts, float).reshape(len(U), len(V), 3)


def nurbs_points(ctx, job, U, V):
    """The face's points at the grid U × V from its NURBS form in one pass, or None.

    :func:`nurbs_grid` at (U, V) serves when the NURBS form has the face's own parameters;
    else at the NURBS parameters of U along the middle of V and of V along the middle of U
    (a surface of revolution: its angle maps alone). Either is checked against
    ``PointAt`` at a node inside each knot span and at a few others, within 10⁻¹² × the
    face's size (they differ by round-off only). None when neither passes, or the face has
    no NURBS form.
    """
    f = job.face
    ad = ctx.adapter
    get = getattr(ad, "nurbs_form", None)
    form = get(f) if get is not None and len(U) and len(V) else None
    if form is None:
        return None
    ii, jj = check_nodes(U, job.spans[0]), check_nodes(V, job.spans[1])
    k = max(len(ii), len(jj))
    ci, cj = np.resize(ii, k), np.resize(jj, k)
    ref = np.array([job.read(f.PointAt(float(U[i]), float(V[j]))) for i, j in zip(ci, cj)])
    tol = 1e-12 * job.size
    X = _grid_or_none(form, U, V)
    if X is not None and np.abs(X[ci, cj] - ref).max() <= tol:
        return X
    um, vm = float(U[len(U) // 2]), float(V[len(V) // 2])
    su = [ad.nurbs_parameter(f, float(u), vm) for u in U]
    tv = [ad.nurbs_parameter(f, um, float(v)) for v in V]
    if any(x is None for x in su + tv):
        return None
    X = _grid_or_none(form, [x[0] for x in su], [x[1] for x in tv])
    if X is not None and np.abs(X[ci, cj] - ref).max() <= tol:
        return X
    return None


def _grid_or_none(form, U, V):
    """:func:`nurbs_grid`, or None when the form does not evaluate to finite points."""
    try:
        X = nurbs_grid(form, U, V)
    except (ValueError, IndexError):
        return None
    return X if np.all(np.isfinite(X)) else None


def check_nodes(T, spans):
    """Indices into T of the node nearest the middle of each knot span, and of T's
    first, middle and last nodes and those at 0.31 and 0.73 of it (unique, sorted)."""
    mids = 0.5 * (spans[:-1] + spans[1:])
    near = np.abs(T[:, None] - mids[None, :]).argmin(axis=0)
    n = len(T) - 1
    extra = np.array([0, int(0.31 * n), n // 2, int(0.73 * n), n])
    return np.unique(np.concatenate([near, extra]))


def mesh_uv(ctx, job):
    """Triangles of a curved trimmed face, meshed in (u, v)."""
    f = job.face
    u0, u1, v0, v1 = job.dom
    P = ctx.pool
    uf, vf = job.fine_uv
    # Metric scales: 3D length per unit parameter, so that (û, v̂) is roughly isotropic.
    fine = job.fine
    lu = np.linalg.norm(np.diff(fine, axis=0), axis=2).sum(axis=0).mean() / max(u1 - u0, 1e-300)
    lv = np.linalg.norm(np.diff(fine, axis=1), axis=2).sum(axis=1).mean() / max(v1 - v0, 1e-300)
    lu, lv = max(lu, 1e-300), max(lv, 1e-300)
    loops = []
    tol = ctx.tol.pull
    same_uv = 1e-9 * max(u1 - u0, v1 - v0)
    for kind, seq, _ in job.loops:
        # Pulled back item by item, each point guessed from the one before it: a
        # point on a seam is two points in (u, v), so ids may repeat around the loop.
        ids, uvs = [], []
        guess = None
        for k, data, _ in seq:
            if k == "vertex":
                part = [data]
            else:
                le = ctx.topo.ledges[data[0]]
                part = list(le.ids) if data[1] else list(le.ids[::-1])
            for i in part:
                x = np.asarray(P[i], float)
                (u, v), d = pull(job, x, None)
                if guess is not None:
                    (u2, v2), d2 = pull(job, x, guess)
                    if d2 <= d + 1e-12 * ctx.tol.size:
                        (u, v), d = (u2, v2), d2
                if d > tol:
                    raise TrihydroError(
                        "%s: the trim point %s is %.3g from the surface (tolerance "
                        "%.3g); the trim does not lie on the surface"
                        % (ctx.where(job), fmt_point(x), d, tol))
                guess = (u, v)
                if ids and ids[-1] == i and abs(uvs[-1][0] - u) <= same_uv \
                        and abs(uvs[-1][1] - v) <= same_uv:
                    continue
                ids.append(i)
                uvs.append((u, v))
        if len(ids) > 1 and ids[-1] == ids[0] and abs(uvs[-1][0] - uvs[0][0]) <= same_uv \
                and abs(uvs[-1][1] - uvs[0][1]) <= same_uv:
            ids.pop()
            uvs.pop()
        if len(ids) < 3:
            continue
        q = np.array(uvs, float)
        q = np.stack([(q[:, 0] - u0) * lu, (q[:, 1] - v0) * lv], axis=1)
        loops.append((kind, ids, q))
    outer = [lp for lp in loops if lp[0] == "outer"]
    if len(outer) != 1 or area2(outer[0][2]) <= 0:
        raise TrihydroError("%s: its outer trim loop does not run counter-clockwise "
                            "in (u, v) once pulled back (a trim across a seam?)"
                            % ctx.where(job))
    for kind, ids, q in loops:
        if kind == "inner" and area2(q) >= 0:
            raise TrihydroError("%s: an inner trim loop does not run clockwise in (u, v)"
                                % ctx.where(job))
    # Near-square cells in (û, v̂): the band next to the trim is then one cell wide
    # whichever way it runs.
    U, V = job.U, job.V
    h = min(np.median(np.diff(U)) * lu, np.median(np.diff(V)) * lv)
    U = refine(U, 1.5 * h / lu)
    V = refine(V, 1.5 * h / lv)
    Uh, Vh = (U - u0) * lu, (V - v0) * lv
    nu, nv = len(U) - 1, len(V) - 1
    gu, gv = np.meshgrid(Uh, Vh, indexing="ij")
    nodes = np.stack([gu.ravel(), gv.ravel()], axis=1)
    inside = np.zeros(len(nodes), bool)
    for kind, ids, q in loops:
        inside ^= points_in_polygon(nodes, q)
    segs_a = np.concatenate([q for _, _, q in loops])
    segs_b = np.concatenate([np.roll(q, -1, axis=0) for _, _, q in loops])
    du = np.diff(Uh)
    dv = np.diff(Vh)
    cu = np.minimum(np.r_[du, du[-1]], np.r_[du[0], du])
    cv_ = np.minimum(np.r_[dv, dv[-1]], np.r_[dv[0], dv])
    local = np.minimum(cu[:, None], cv_[None, :]).ravel()
    # Nodes closer to the trim than 0.35 of their cell are dropped: the band meshes there.
    keep = inside.copy()
    if inside.any():
        keep[inside] = ~near_segments(nodes[inside], segs_a, segs_b, 0.35 * local[inside])
    keep = keep.reshape(nu + 1, nv + 1)
    full = keep[:-1, :-1] & keep[1:, :-1] & keep[1:, 1:] & keep[:-1, 1:]
    # A cell holding a trim point (a sharp trim corner poking in) is not full.
    bp = np.concatenate([segs_a, 0.5 * (segs_a + segs_b)])
    ci = np.clip(np.searchsorted(Uh, bp[:, 0]) - 1, 0, nu - 1)
    cj = np.clip(np.searchsorted(Vh, bp[:, 1]) - 1, 0, nv - 1)
    full[ci, cj] = False
    full = remove_pinches(full)
    tris = []
    node_id = {}
    G = nurbs_points(ctx, job, U, V)

    def nid(i, j):
        """Pool id of grid node (i, j), evaluated on first use."""
        k = (i, j)
        if k not in node_id:
            p = G[i, j] if G is not None else np.asarray(job.read(f.PointAt(U[i], V[j])), float)
            node_id[k] = ctx.add_point(p)
        return node_id[k]

    if full.any():
        ci, cj = np.nonzero(full)
        q = np.array([[nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1)]
                      for i, j in zip(ci, cj)], dtype=np.int64)
        X = np.array([[ctx.pool[k] for k in row] for row in q], float).reshape(-1, 4, 3)
        tris.append(split_by_diagonal(X, q))
    # The band between the trim and the kept cells.
    ccw, cw = [], []
    for kind, ids, q in loops:
        (ccw if kind == "outer" else cw).append((q, ids))
    for loop in cell_union_loops(full):
        q = np.array([(Uh[i], Vh[j]) for i, j in loop])
        ids = [nid(i, j) for i, j in loop]
        # Reversed: the union's outer boundary is a hole of the band.
        q, ids = q[::-1], ids[::-1]
        (ccw if area2(q) > 0 else cw).append((q, ids))
    areas = [area2(q) for q, _ in ccw]
    holes_of = [[] for _ in ccw]
    for hq, hid in cw:
        best, barea = -1, np.inf
        for k, (oq, _) in enumerate(ccw):
            if areas[k] < barea and points_in_polygon(hq[:1] * 0.999999 + hq[1:2] * 1e-6
                                                       if len(hq) > 1 else hq, oq)[0]:
                best, barea = k, areas[k]
        if best < 0:
            raise TrihydroError("%s: a trim loop lies outside the outer trim loop"
                                % ctx.where(job))
        holes_of[best].append((hq, hid))
    for k, (oq, oid) in enumerate(ccw):
        t = triangulate_polygon(oq, [h[0] for h in holes_of[k]], oid,
                                [h[1] for h in holes_of[k]])
        tris.append(t)
    return np.concatenate(tris) if tris else np.zeros((0, 3), np.int64)


def mesh_render(ctx, job):
    """Triangles of a face from its render mesh, on the shared edge samples."""
    if job.mesh is None:
        job.mesh = render_arrays(ctx, job)
    V, F, bnd = job.mesh
    ids = np.full(len(V), -1, dtype=np.int64)
    # Boundary points take the ids of the edge samples made from them.
    for kind, seq, _ in job.loops:
        for k, data, _ in seq:
            if k == "vertex":
                continue
            le = ctx.topo.ledges[data[0]]
            m = le.master
            for end, vid in ((0, m.va), (1, m.vb)):
                p = ctx.vloc(vid)
                d = np.abs(V[bnd] - p).max(axis=1)
                j = int(np.argmin(d)) if len(d) else -1
                if j >= 0 and d[j] <= ctx.tol.pull:
                    ids[bnd[j]] = vid
            if le.render is job and le.cands and le.cands[0][0] == "render":
                for vi, pid in zip(le.cands[0][1], le.ids[1:-1]):
                    ids[vi] = pid
    # Boundary points not matched yet (an edge whose samples came from the render
    # mesh of the face across it): take the nearest sample of this face's edges.
    todo = [vi for vi in bnd if ids[vi] < 0]
    if todo:
        cand = []
        for kind, seq, _ in job.loops:
            for k, data, _ in seq:
                if k == "edge":
                    cand.extend(ctx.topo.ledges[data[0]].ids)
        cand = np.unique(np.array(cand, dtype=np.int64))
        C = np.array([ctx.pool[i] for i in cand], float).reshape(-1, 3)
        tol = ctx.tol.pull
        for vi in todo:
            d = np.abs(C - V[vi]).max(axis=1)
            j = int(np.argmin(d))
            if d[j] <= tol:
                ids[vi] = cand[j]
    missing = np.nonzero(ids < 0)[0]
    for vi in missing:
        ids[vi] = ctx.add_point(V[vi])
    return ids[F]


def mesh_objects(adapter, meshes):
    """(geometry, label, (V, F)) of each mesh object."""
    out = []
    for geom, label in meshes:
        v, f = adapter.mesh_arrays(geom)
        out.append((geom, label, (v, f)))
    return out


def zipper(a_ids, a_t, b_ids, b_t):
    """Triangles between two polylines ordered by the same parameter.

    The two ends are joined (a[0]-b[0], a[-1]-b[-1]); at each step the polyline whose
    next point comes first advances. Orientation is fixed later.
    """
    i = j = 0
    na, nb = len(a_ids) - 1, len(b_ids) - 1
    out = []
    while i < na or j < nb:
        if i == na:
            adv_a = False
        elif j == nb:
            adv_a = True
        else:
            adv_a = a_t[i + 1] <= b_t[j + 1]
        if adv_a:
            out.append((a_ids[i], a_ids[i + 1], b_ids[j]))
            i += 1
        else:
            out.append((a_ids[i], b_ids[j + 1], b_ids[j]))
            j += 1
    return out


def split_by_diagonal(X, q):
    """Two triangles per quad (a, b, c, d), along the shorter 3D diagonal.

    Parameters
    ----------
    X : ndarray, shape (Q, 4, 3)
        Corner coordinates of the quads.
    q : ndarray of int, shape (Q, 4)
        Quads (point ids), counter-clockwise in (u, v).
    """
    if len(q) == 0:
        return np.zeros((0, 3), dtype=np.int64)
    d02 = ((X[:, 0] - X[:, 2]) ** 2).sum(axis=1)
    d13 = ((X[:, 1] - X[:, 3]) ** 2).sum(axis=1)
    use02 = d02 <= d13 * (1.0 + 1e-9)
    t = np.empty((2 * len(q), 3), dtype=np.int64)
    t[0::2] = np.where(use02[:, None], q[:, [0, 1, 2]], q[:, [0, 1, 3]])
    t[1::2] = np.where(use02[:, None], q[:, [0, 2, 3]], q[:, [1, 2, 3]])
    return t


def refine(t, hmax):
    """Split the intervals of a sorted parameter list that are longer than hmax."""
    out = [t[:1]]
    for a, b in zip(t[:-1], t[1:]):
        n = max(1, int(math.ceil((b - a) / hmax - 1e-9)))
        out.append(np.linspace(a, b, n + 1)[1:])
    return np.concatenate(out)


def remove_pinches(full):
    """Drop cells until no two full cells touch at a corner only (keeps loops simple)."""
    full = full.copy()
    while True:
        a = full[:-1, :-1]
        b = full[1:, :-1]
        c = full[:-1, 1:]
        d = full[1:, 1:]
        p1 = a & d & ~b & ~c
        p2 = b & c & ~a & ~d
        if not (p1.any() or p2.any()):
            return full
        i, j = np.nonzero(p1)
        full[i, j] = False
        i, j = np.nonzero(p2)
        full[i + 1, j] = False


def cell_union_loops(full):
    """Boundary loops of a union of grid cells, as lists of node (i, j), CCW for outers."""
    nxt = {}
    ci, cj = np.nonzero(full)
    for i, j in zip(ci.tolist(), cj.tolist()):
        corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]
        for k in range(4):
            a, b = corners[k], corners[(k + 1) % 4]
            if (b, a) in nxt and nxt[(b, a)]:
                nxt[(b, a)] = False      # an inner edge: both cells cancel it
            else:
                nxt[(a, b)] = True
    start = {}
    for (a, b), alive in nxt.items():
        if alive:
            start[a] = b
    loops = []
    seen = set()
    for a in list(start):
        if a in seen:
            continue
        loop = [a]
        seen.add(a)
        b = start[a]
        while b != a and b not in seen:
            loop.append(b)
            seen.add(b)
            b = start[b]
        if len(loop) >= 3:
            loops.append(loop)
    return loops