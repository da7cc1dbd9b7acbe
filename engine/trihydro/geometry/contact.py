"""Faces in contact between shells: the patch of their common part, and exact wet areas.

Where two shells touch, their coplanar faces of opposite orientation cancel in every
signed integral but not in the wetted area. :func:`contact_patch` finds the common part
of the two sides as triangles (whatever the two triangulations), and :func:`wet_areas`
gives the exact area below a plane of any triangles, so that the kernel can take the
patch's wet part off the wetted surface at every waterplane.
"""
from __future__ import annotations

import numpy as np

from .topology import _ranges, face_areas, group_rows



def contact_patch(vertices, faces, shell, max_pairs=50_000_000):
    """The faces in contact between shells, as triangles whose area is not wetted.

    Two shells that touch (a column standing on a pontoon, two boxes side by side, a
    small box on a large one's top) have coplanar faces of opposite orientation over the
    contact. Their signed integrals cancel (volume, waterplane, moments), but their areas
    add to the wetted surface, twice. The faces of each plane are grouped (plane key:
    normal and offset rounded to 1e-9 of the model's size); in each group, every
    triangle of one side is intersected with the overlapping triangles of the other side
    that belong to another shell (convex polygons in the plane, Sutherland–Hodgman). The
    common polygons, fanned into triangles, make the *patch*: the region where the two
    sides coincide, each part once, however the two sides are triangulated and however
    little they overlap. The wetted area is that of the triangles less twice that of the
    patch's wet part (exact at any plane, :func:`wet_areas`), which is the wetted
    area of the union of the shells.

    Parameters
    ----------
    vertices : ndarray, shape (N, 3)
    faces : ndarray of int, shape (T, 3)
    shell : ndarray of int, shape (T,)
        Shell (or component) of each face; contacts are only between different shells.

    Returns
    -------
    patch : ndarray, shape (K, 3, 3), or None when nothing touches
    area : float
        The contact area (each side once): the patch's area.
    pairs : set of (shell, shell)
        The shells that touch.
    """
    v = np.asarray(vertices, float)
    shell = np.asarray(shell, np.int64)
    if len(faces) == 0 or len(np.unique(shell)) < 2:
        return None, 0.0, set()
    r, cn, s, big, d, order, starts, gid, good, size = _plane_groups(v, faces)
    G = len(starts) - 1
    # Groups that hold both orientations.
    npos = np.bincount(gid, weights=(s > 0), minlength=G)
    nall = np.bincount(gid, minlength=G)
    cand = np.nonzero((npos > 0) & (npos < nall) & good[order[starts[:-1]]])[0]
    if not len(cand):
        return None, 0.0, set()
    pieces = []
    touching = set()
    for g in cand:
        idx = order[starts[g]:starts[g + 1]]
        if len(np.unique(shell[idx])) < 2:
            continue
        k = big[idx[0]]
        axes = [i for i in range(3) if i != k]
        P = idx[s[idx] > 0]
        N = idx[s[idx] < 0]
        ip, jn = _plane_pairs(r[P][:, :, axes], r[N][:, :, axes], max_pairs)
        other = shell[P][ip] != shell[N][jn]
        ip, jn = ip[other], jn[other]
        if not len(ip):
            continue
        poly, cnt = _clip_triangles(r[P][ip][:, :, axes], r[N][jn][:, :, axes])
        area = _polygon_areas(poly, cnt)
        keep = area > (1e-9 * size) ** 2
        if not keep.any():
            continue
        poly, cnt, ip, jn = poly[keep], cnt[keep], ip[keep], jn[keep]
        # Lift the fans back onto the plane of the P triangle: cn . x = d.
        tri2, owner = _fan(poly, cnt)                             # (F, 3, 2), owner
        pieces.append(_lift(tri2, axes, k, cn[P[ip[owner]]][:, None, :],
                            d[P[ip[owner]]][:, None]))
        for x, y in set(zip(shell[P][ip].tolist(), shell[N][jn].tolist())):
            touching.add((min(x, y), max(x, y)))
    if not pieces:
        return None, 0.0, set()
    patch = np.concatenate(pieces)
    total = float(face_areas(patch.reshape(-1, 3), np.arange(3 * len(patch)).reshape(-1, 3)
                             ).sum())
    return patch, total, touching


def _lift(p2, axes, k, n, d):
    """Points (..., 2) given in the coordinates ``axes`` of a plane n·x = d, back in 3-D
    (..., 3): the dropped coordinate k from the plane's equation (n broadcasts (..., 3),
    d (...))."""
    out = np.empty(p2.shape[:-1] + (3,))
    out[..., axes[0]] = p2[..., 0]
    out[..., axes[1]] = p2[..., 1]
    out[..., k] = (d - n[..., axes[0]] * p2[..., 0] - n[..., axes[1]] * p2[..., 1]) / n[..., k]
    return out


def _plane_groups(v, faces):
    """The faces grouped by plane: (r, cn, s, big, d, order, starts, gid, good, size).

    r (T, 3, 3) the triangles; cn (T, 3) their unit normals made canonical (largest
    component positive) and s (T,) the sign that undoes it (the orientation); big (T,)
    that component's axis; d (T,) the plane offset cn·x; order, starts, gid the groups of
    :func:`trihydro.geometry.topology.group_rows` on the key (normal and offset rounded to
    1e-9 of the model's ``size``, axis); good (T,) the faces with an area.
    """
    f = np.asarray(faces, np.int64)
    T = len(f)
    r = v[f]
    n = np.cross(r[:, 1] - r[:, 0], r[:, 2] - r[:, 0])
    a2 = np.sqrt((n * n).sum(axis=1))
    good = a2 > 0
    nh = np.zeros_like(n)
    nh[good] = n[good] / a2[good, None]
    # Canonical orientation: the largest normal component positive; s says which side.
    big = np.argmax(np.abs(nh), axis=1)
    s = np.sign(nh[np.arange(T), big])
    s[s == 0] = 1.0
    cn = nh * s[:, None]
    size = float(np.ptp(v, axis=0).max()) or 1.0
    d = (cn * r.mean(axis=1)).sum(axis=1)
    q = np.concatenate([np.round(cn * 1e9), np.round(d / (1e-9 * size))[:, None],
                        big[:, None].astype(float)], axis=1).astype(np.int64)
    order, starts, gid = group_rows(q.view(np.uint64))
    return r, cn, s, big, d, order, starts, gid, good, size


def coplanar_overlaps(vertices, faces, shell, max_pairs=50_000_000):
    """Closed shells whose faces overlap in a plane *facing the same way*: their volumes
    overlap there.

    A face's inside lies on the side its normal points away from, so where faces of two
    shells coincide over an area with the same orientation, the points just inside are
    inside both: a hull given twice, or two hulls that overlap along a common bottom or
    side, which the containment test (:func:`trihydro.geometry.topology.overlapping_shells`)
    cannot see when every vertex of one lies on the other's surface. The faces are grouped
    by plane as in :func:`contact_patch`, and the triangles of one orientation are clipped
    against the overlapping ones of another shell.

    Parameters
    ----------
    vertices : ndarray, shape (N, 3)
    faces : ndarray of int, shape (T, 3)
    shell : ndarray of int, shape (T,)
        Shell of each face; only pairs of different shells count.

    Returns
    -------
    dict {(a, b): (points, area)} with a < b
        The corners of the common polygons, shape (K, 3), and their area (m²).
    """
    v = np.asarray(vertices, float)
    shell = np.asarray(shell, np.int64)
    if len(faces) == 0 or len(np.unique(shell)) < 2:
        return {}
    r, cn, s, big, d, order, starts, gid, good, size = _plane_groups(v, faces)
    G = len(starts) - 1
    # Groups whose faces come from more than one shell.
    sg = shell[order]
    lo = np.minimum.reduceat(sg, starts[:-1]) if G else sg[:0]
    hi = np.maximum.reduceat(sg, starts[:-1]) if G else sg[:0]
    out = {}
    for g in np.nonzero((lo != hi) & good[order[starts[:-1]]])[0]:
        idx = order[starts[g]:starts[g + 1]]
        k = big[idx[0]]
        axes = [i for i in range(3) if i != k]
        for side in (1.0, -1.0):
            S = idx[s[idx] == side]
            if len(np.unique(shell[S])) < 2:
                continue
            t2 = r[S][:, :, axes]
            ip, jn = _plane_pairs(t2, t2, max_pairs)
            keep = shell[S][ip] < shell[S][jn]
            ip, jn = ip[keep], jn[keep]
            if not len(ip):
                continue
            poly, cnt = _clip_triangles(t2[ip], t2[jn])
            area = _polygon_areas(poly, cnt)
            ok = area > (1e-9 * size) ** 2
            if not ok.any():
                continue
            poly, cnt, ip, jn, area = poly[ok], cnt[ok], ip[ok], jn[ok], area[ok]
            a, b = shell[S][ip], shell[S][jn]
            for x, y in set(zip(a.tolist(), b.tolist())):
                sel = (a == x) & (b == y)
                pts2 = np.concatenate([p[:c] for p, c in zip(poly[sel], cnt[sel])])
                first = S[ip[sel][0]]
                pts = _lift(pts2, axes, k, cn[first], d[first])
                old = out.get((x, y))
                out[(x, y)] = (pts if old is None else np.concatenate([old[0], pts]),
                               float(area[sel].sum()) + (0.0 if old is None else old[1]))
    return out


def _plane_pairs(A, B, max_pairs):
    """Pairs (i, j) of plane triangles A (K, 3, 2), B (M, 3, 2) whose boxes overlap."""
    K, M = len(A), len(B)
    if not K or not M:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    alo, ahi = A.min(axis=1), A.max(axis=1)
    blo, bhi = B.min(axis=1), B.max(axis=1)
    step = max(1, int(max_pairs // max(M, 1)) // 8)
    out_i, out_j = [], []
    for s0 in range(0, K, step):
        sl = slice(s0, s0 + step)
        ov = np.all((alo[sl, None] < bhi[None]) & (ahi[sl, None] > blo[None]), axis=2)
        i, j = np.nonzero(ov)
        out_i.append(i + s0)
        out_j.append(j)
    return np.concatenate(out_i), np.concatenate(out_j)


def _ccw(t):
    """Plane triangles (K, 3, 2) made counter-clockwise."""
    a = ((t[:, 1, 0] - t[:, 0, 0]) * (t[:, 2, 1] - t[:, 0, 1])
         - (t[:, 1, 1] - t[:, 0, 1]) * (t[:, 2, 0] - t[:, 0, 0]))
    t = t.copy()
    neg = a < 0
    t[neg] = t[neg][:, ::-1]
    return t


def _clip_triangles(A, B, width=9):
    """A_i ∩ B_i of plane triangles (K, 3, 2): convex polygons (K, width, 2) and counts.

    Sutherland–Hodgman: A is clipped by the three half-planes left of B's edges (B made
    counter-clockwise), vectorised over the pairs; each step keeps a vertex inside and
    adds the crossing where an edge changes side (a triangle ∩ triangle has at most six).
    """
    K = len(A)
    B = _ccw(B)
    poly = np.zeros((K, width, 2))
    poly[:, :3] = A
    cnt = np.full(K, 3, np.int64)
    rows = np.arange(K)[:, None]
    col = np.arange(width)[None, :]
    for e in range(3):
        a = B[:, e][:, None, :]
        b = B[:, (e + 1) % 3][:, None, :]
        valid = col < cnt[:, None]
        nxt_i = np.where(col + 1 < cnt[:, None], col + 1, 0)
        nxt = poly[rows, nxt_i]
        dc = ((b[..., 0] - a[..., 0]) * (poly[..., 1] - a[..., 1])
              - (b[..., 1] - a[..., 1]) * (poly[..., 0] - a[..., 0]))
        dn = ((b[..., 0] - a[..., 0]) * (nxt[..., 1] - a[..., 1])
              - (b[..., 1] - a[..., 1]) * (nxt[..., 0] - a[..., 0]))
        inside = dc >= 0
        cross = valid & (inside != (dn >= 0))
        t = np.where(cross, dc / np.where(cross, dc - dn, 1.0), 0.0)
        xp = poly + t[..., None] * (nxt - poly)
        cand = np.stack([poly, xp], axis=2).reshape(K, 2 * width, 2)
        mask = np.stack([valid & inside, cross], axis=2).reshape(K, 2 * width)
        o = np.argsort(~mask, axis=1, kind="stable")[:, :width]
        poly = cand[rows, o]
        cnt = np.minimum(mask.sum(axis=1), width)
    return poly, cnt


def _polygon_areas(poly, cnt):
    """Areas of convex plane polygons (K, W, 2) with ``cnt`` vertices (shoelace)."""
    W = poly.shape[1]
    col = np.arange(W)[None, :]
    nxt = poly[np.arange(len(poly))[:, None], np.where(col + 1 < cnt[:, None], col + 1, 0)]
    term = poly[..., 0] * nxt[..., 1] - poly[..., 1] * nxt[..., 0]
    term = np.where(col < cnt[:, None], term, 0.0)
    return 0.5 * np.abs(term.sum(axis=1))


def _fan(poly, cnt):
    """Triangles (p0, p_k, p_k+1) of convex polygons: (F, 3, 2) and the polygon of each."""
    nt = np.maximum(cnt - 2, 0)
    owner = np.repeat(np.arange(len(poly)), nt)
    k = _ranges(np.zeros(len(nt), np.int64), nt) + 1
    tri = np.stack([poly[owner, 0], poly[owner, k], poly[owner, k + 1]], axis=1)
    return tri, owner


def triangle_areas(tris):
    """Areas of triangles, shape (..., K) for ``tris`` (..., K, 3, 3)."""
    r = np.asarray(tris, float)
    n = np.cross(r[..., 1, :] - r[..., 0, :], r[..., 2, :] - r[..., 0, :])
    return 0.5 * np.sqrt((n * n).sum(axis=-1))


def wet_areas(tris, h, area=None):
    """Area of the part below a plane of each triangle, exactly, from vertex heights.

    A vertex is wet when its height is < 0 (as in the clipping). With heights sorted
    h0 ≤ h1 ≤ h2: one wet vertex gives the fraction h0² / ((h0 − h1)(h0 − h2)) of the
    area, two give 1 − h2² / ((h2 − h0)(h2 − h1)). Only the triangles the plane cuts are
    sorted (a patch is searched at every attitude of a solve).

    Parameters
    ----------
    tris : ndarray, shape (..., K, 3, 3)
    h : ndarray, shape (..., K, 3)
    area : ndarray, shape (..., K), optional
        :func:`triangle_areas` of ``tris``, when known.

    Returns
    -------
    ndarray, shape (..., K)
    """
    h = np.asarray(h, float)
    area = np.broadcast_to(triangle_areas(tris) if area is None else area, h.shape[:-1])
    h0, h1, h2 = h[..., 0], h[..., 1], h[..., 2]
    lo = np.minimum(np.minimum(h0, h1), h2)
    hi = np.maximum(np.maximum(h0, h1), h2)
    out = np.where(hi < 0, area, 0.0)
    cut = (lo < 0) & (hi >= 0)
    if cut.any():
        hs = np.sort(h[cut], axis=-1)
        h0, h1, h2 = hs[:, 0], hs[:, 1], hs[:, 2]
        one = h1 >= 0
        with np.errstate(divide="ignore", invalid="ignore"):
            frac = np.where(one, h0 * h0 / ((h0 - h1) * (h0 - h2)),
                            1.0 - h2 * h2 / ((h2 - h0) * (h2 - h1)))
        out[cut] = area[cut] * frac
    return out


def touch_groups(n, pairs):
    """The groups of ``n`` items joined by ``pairs`` of touching ones (union-find).

    Parameters
    ----------
    n : int
    pairs : iterable of (int, int)

    Returns
    -------
    list of list of int
        Each group's items in increasing order; the groups in the order of their first.
    """
    root = list(range(n))

    def find(a):
        while root[a] != a:
            root[a] = root[root[a]]
            a = root[a]
        return a

    for a, b in pairs:
        ra, rb = find(int(a)), find(int(b))
        if ra != rb:
            root[max(ra, rb)] = min(ra, rb)
    groups = {}
    for i in range(n):
        groups.setdefault(find(i), []).append(i)
    return [groups[k] for k in sorted(groups)]


def on_triangles(points, tris, tol, chunk=1_000_000):
    """Which ``points`` lie on one of ``tris`` (within ``tol``, boundary included).

    Parameters
    ----------
    points : ndarray, shape (K, 3)
    tris : ndarray, shape (M, 3, 3)
    tol : float
        Distance (m) within which a point counts as on a triangle.
    chunk : int
        The most (point, triangle) pairs tested at once; the pairs are those whose boxes
        (the triangle's grown by ``tol``) hold the point.

    Returns
    -------
    ndarray of bool, shape (K,)
    """
    p = np.asarray(points, float).reshape(-1, 3)
    out = np.zeros(len(p), bool)
    if not len(p) or tris is None or not len(tris):
        return out
    t = np.asarray(tris, float)
    lo, hi = t.min(axis=1) - tol, t.max(axis=1) + tol
    # Triangles sorted by their least x: each point meets only those that start before it.
    order = np.argsort(lo[:, 0], kind="stable")
    lo, hi, t = lo[order], hi[order], t[order]
    reach = np.maximum.accumulate(hi[:, 0])
    stop = np.searchsorted(lo[:, 0], p[:, 0], side="right")
    start = np.searchsorted(reach, p[:, 0], side="left")
    n = np.maximum(stop - start, 0)
    cum = np.concatenate([[0], np.cumsum(n)])
    i0 = 0
    while i0 < len(p):
        i1 = int(np.searchsorted(cum, cum[i0] + max(chunk, 1), side="right")) - 1
        i1 = max(i1, i0 + 1)
        ip = np.repeat(np.arange(i0, i1), n[i0:i1])
        jt = (_ranges(start[i0:i1], start[i0:i1] + n[i0:i1]) if len(ip)
              else np.zeros(0, np.int64))
        box = np.all((p[ip] >= lo[jt]) & (p[ip] <= hi[jt]), axis=1)
        ip, jt = ip[box], jt[box]
        if len(ip):
            hit = _distance(p[ip], t[jt]) <= tol
            out[ip[hit]] = True
        i0 = i1
    return out


def _distance(p, t):
    """Distance of each point p (K, 3) to its triangle t (K, 3, 3) (Ericson's regions)."""
    a, b, c = t[:, 0], t[:, 1], t[:, 2]
    ab, ac = b - a, c - a
    n = np.cross(ab, ac)
    nn = (n * n).sum(axis=1)
    ok = nn > 0
    # Inside the prism over the triangle: the distance to its plane.
    with np.errstate(divide="ignore", invalid="ignore"):
        w = p - a
        u = (np.cross(w, ac) * n).sum(axis=1) / nn
        v = (np.cross(ab, w) * n).sum(axis=1) / nn
        inside = ok & (u >= 0) & (v >= 0) & (u + v <= 1)
        dplane = np.abs((w * n).sum(axis=1)) / np.sqrt(np.where(ok, nn, 1.0))
    best = np.where(inside, dplane, np.inf)
    # Otherwise the nearest of the three edges.
    for q0, q1 in ((a, b), (b, c), (c, a)):
        e = q1 - q0
        ee = (e * e).sum(axis=1)
        s = np.clip(((p - q0) * e).sum(axis=1) / np.where(ee > 0, ee, 1.0), 0.0, 1.0)
        d = p - (q0 + s[:, None] * e)
        best = np.minimum(best, np.sqrt((d * d).sum(axis=1)))
    return best


def internal_walls(v, f, edges, scale):
    """Faces of one mesh that form a wall inside it, triangulated differently each side.

    Two closed parts that touch along a face and are meshed as one (joined solids in one
    STL) have that face twice, facing opposite ways. When both sides are triangulated
    alike the coincident triangles cancel (:func:`~trihydro.geometry.topology.
    remove_coincident`); when not, the wall's outline is a set of non-manifold edges.
    Here the faces of each plane through such an edge are split by the side they face;
    where both sides cover the same outline (the same boundary edges), they are a wall
    inside the body, and leaving both out makes the union of the parts one closed shell.

    Parameters
    ----------
    v : ndarray, shape (N, 3)
    f : ndarray of int, shape (T, 3)
    edges : Edges
        Of ``f``.
    scale : float
        The model's size: planes are told apart to 1e-9 of it.

    Returns
    -------
    ndarray of bool, shape (T,)
        True for the wall's faces (both sides).
    """
    wall = np.zeros(len(f), bool)
    nm = np.nonzero(edges.count > 2)[0]
    if not len(nm):
        return wall
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    ln = np.sqrt((n * n).sum(axis=1))
    u = n / np.where(ln > 0, ln, 1.0)[:, None]
    # A sign per face that makes opposite faces of one plane share its key.
    lead = np.argmax(np.abs(u) > 1e-6, axis=1)
    side = np.sign(u[np.arange(len(u)), lead])
    cu = u * side[:, None]
    off = (cu * v[f[:, 0]]).sum(axis=1) / scale
    key = np.round(np.column_stack([cu, off]) * 1e9).astype(np.int64)
    cand = np.unique(np.concatenate(edges.edge_faces(nm)))
    for k in np.unique(key[cand], axis=0):
        same = np.nonzero(np.all(key == k, axis=1) & (ln > 0))[0]
        outline = []
        for s in (1.0, -1.0):
            fs = f[same[side[same] == s]]
            if not len(fs):
                break
            e = np.sort(np.concatenate([fs[:, [0, 1]], fs[:, [1, 2]], fs[:, [2, 0]]]), axis=1)
            uniq, cnt = np.unique(e, axis=0, return_counts=True)
            outline.append({tuple(r) for r in uniq[cnt == 1].tolist()})
        if len(outline) == 2 and outline[0] and outline[0] == outline[1]:
            wall[same] = True
    return wall
