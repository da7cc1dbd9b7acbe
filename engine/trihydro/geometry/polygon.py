"""Plane polygons: signed area, point in polygon, nearness to segments, ear clipping.

Pure 2D geometry on numpy arrays: :func:`triangulate_polygon` triangulates a polygon with
holes (holes bridged to the outer loop by Eberly's method, then ears clipped shortest
diagonal first so triangles stay local). The NURBS sampler meshes planar and trimmed faces
with it.
"""
from __future__ import annotations

import numpy as np

def area2(p):
    """Twice the signed area of a 2D polygon, shape (n, 2)."""
    x, y = p[:, 0], p[:, 1]
    return float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def points_in_polygon(pts, poly):
    """Even-odd test of points (N, 2) against a closed polygon (n, 2).

    Point p crosses edge (a, b) when a_y > p_y ≠ b_y > p_y (p_y in [min, max) of the
    edge's y) and p_x < a_x + (p_y − a_y)(b_x − a_x)/(b_y − a_y); inside when it crosses
    an odd number of edges. Many points against a long polygon: each edge tests only the
    points of its band of y (points sorted by y), O(N log N + Σ band), the same
    predicate bit for bit as the all-pairs test used for small inputs.
    """
    pts = np.asarray(pts, float)
    poly = np.asarray(poly, float)
    a = poly
    b = np.roll(poly, -1, axis=0)
    if len(pts) * len(poly) <= 65536:
        x, y = pts[:, 0][:, None], pts[:, 1][:, None]
        ay, by = a[:, 1][None, :], b[:, 1][None, :]
        ax, bx = a[:, 0][None, :], b[:, 0][None, :]
        cond = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xint = ax + (y - ay) * (bx - ax) / (by - ay)
        cross = cond & (x < xint)
        return (cross.sum(axis=1) % 2) == 1
    order = np.argsort(pts[:, 1], kind="stable")
    ys, xs = pts[order, 1], pts[order, 0]
    lo = np.searchsorted(ys, np.minimum(a[:, 1], b[:, 1]), side="left")
    hi = np.searchsorted(ys, np.maximum(a[:, 1], b[:, 1]), side="left")
    odd = np.zeros(len(pts), bool)
    for e in np.nonzero(hi > lo)[0]:
        ax, ay, bx, by = a[e, 0], a[e, 1], b[e, 0], b[e, 1]
        y = ys[lo[e]:hi[e]]
        xint = ax + (y - ay) * (bx - ax) / (by - ay)
        odd[lo[e]:hi[e]] ^= xs[lo[e]:hi[e]] < xint
    out = np.empty(len(pts), bool)
    out[order] = odd
    return out


def near_segments(pts, a, b, r):
    """Whether each point (N, 2) is within r (N,) of one of the segments a[i]-b[i] (S, 2).

    The distance to a segment is |p − (a + t (b − a))| with t = clip((p − a)·(b − a) /
    |b − a|², 0, 1). Each segment tests only the points in its bounding box grown by
    max r (points sorted by x): a point outside it is farther than max r.
    """
    pts = np.asarray(pts, float)
    r = np.broadcast_to(np.asarray(r, float), (len(pts),))
    near = np.zeros(len(pts), bool)
    if len(pts) == 0 or len(a) == 0:
        return near
    grow = float(r.max()) * (1.0 + 1e-9) + 1e-300
    order = np.argsort(pts[:, 0], kind="stable")
    xs = pts[order, 0]
    ab = b - a
    L2 = np.maximum((ab ** 2).sum(axis=1), 1e-300)
    lo = np.searchsorted(xs, np.minimum(a[:, 0], b[:, 0]) - grow, side="left")
    hi = np.searchsorted(xs, np.maximum(a[:, 0], b[:, 0]) + grow, side="right")
    ylo = np.minimum(a[:, 1], b[:, 1]) - grow
    yhi = np.maximum(a[:, 1], b[:, 1]) + grow
    for s in np.nonzero(hi > lo)[0]:
        k = order[lo[s]:hi[s]]
        p = pts[k]
        k = k[(p[:, 1] >= ylo[s]) & (p[:, 1] <= yhi[s])]
        if len(k) == 0:
            continue
        p = pts[k]
        t = np.clip(((p - a[s]) * ab[s]).sum(axis=1) / L2[s], 0.0, 1.0)
        q = a[s] + t[:, None] * ab[s]
        near[k] |= np.sqrt(((p - q) ** 2).sum(axis=1)) <= r[k]
    return near


def earclip(P, ids):
    """Ear clipping of a simple (or weakly simple, bridged) counter-clockwise polygon.

    Ears are clipped shortest new diagonal first, so triangles stay local: in a narrow
    band (the strip between a trim and the kept grid cells) no triangle reaches far along
    it, which would cut a chord through a curved surface.

    Parameters
    ----------
    P : ndarray, shape (n, 2)
    ids : sequence of int, length n
        Vertex ids (a bridged polygon repeats some).

    Returns
    -------
    list of (int, int, int)
        Triangles as ids, counter-clockwise.
    """
    import heapq
    n = len(P)
    if n < 3:
        return []
    scale = float(np.abs(P - P.mean(axis=0)).max()) or 1.0
    eps = 1e-12 * scale * scale
    nxt = list(range(1, n)) + [0]
    prv = [n - 1] + list(range(n - 1))
    alive = np.ones(n, bool)
    tris = []

    def cross(i, j, k):
        return ((P[j, 0] - P[i, 0]) * (P[k, 1] - P[i, 1])
                - (P[j, 1] - P[i, 1]) * (P[k, 0] - P[i, 0]))

    def reflex_now():
        idx = np.nonzero(alive)[0]
        pi = np.array([prv[i] for i in idx])
        ni = np.array([nxt[i] for i in idx])
        c = ((P[idx, 0] - P[pi, 0]) * (P[ni, 1] - P[pi, 1])
             - (P[idx, 1] - P[pi, 1]) * (P[ni, 0] - P[pi, 0]))
        mask = np.zeros(n, bool)
        mask[idx[c <= eps]] = True
        return mask

    # The reflex vertices, as a mask (an ear test reads them all at once).
    reflex = reflex_now()

    def is_ear(j):
        i, k = prv[j], nxt[j]
        if cross(i, j, k) <= eps:
            return False
        r = np.flatnonzero(reflex)
        r = r[(r != i) & (r != j) & (r != k)]
        if len(r) == 0:
            return True
        q = P[r]
        # Points equal to a triangle corner (bridge duplicates) do not block.
        same = (np.all(q == P[i], axis=1) | np.all(q == P[j], axis=1)
                | np.all(q == P[k], axis=1))
        q = q[~same]
        if len(q) == 0:
            return True
        a, b, c = P[i], P[j], P[k]
        d1 = (b[0] - a[0]) * (q[:, 1] - a[1]) - (b[1] - a[1]) * (q[:, 0] - a[0])
        d2 = (c[0] - b[0]) * (q[:, 1] - b[1]) - (c[1] - b[1]) * (q[:, 0] - b[0])
        d3 = (a[0] - c[0]) * (q[:, 1] - c[1]) - (a[1] - c[1]) * (q[:, 0] - c[0])
        inside = (d1 >= -eps) & (d2 >= -eps) & (d3 >= -eps)
        return not inside.any()

    ver = [0] * n
    heap = []

    def consider(j):
        ver[j] += 1
        if is_ear(j):
            i, k = prv[j], nxt[j]
            d = float(((P[i] - P[k]) ** 2).sum())
            heapq.heappush(heap, (d, j, ver[j]))

    def clip(j, emit=True):
        i, k = prv[j], nxt[j]
        if emit:
            tris.append((ids[i], ids[j], ids[k]))
        alive[j] = False
        nxt[i], prv[k] = k, i
        reflex[j] = False
        for m in (i, k):
            if reflex[m] and cross(prv[m], m, nxt[m]) > eps:
                reflex[m] = False
        return i, k

    for j in range(n):
        consider(j)
    count = n
    while count > 3:
        if heap:
            _, j, v = heapq.heappop(heap)
            if not alive[j] or v != ver[j]:
                continue
            i, k = clip(j)
            count -= 1
            consider(i)
            consider(k)
            continue
        # No ear queued: ears blocked earlier may be free now.
        for j in np.nonzero(alive)[0]:
            consider(int(j))
        if heap:
            continue
        # Degenerate input (collinear or touching parts): drop a flat vertex, or clip the
        # most convex one.
        best, bestc = None, -np.inf
        for j in np.nonzero(alive)[0]:
            c = cross(prv[j], j, nxt[j])
            if abs(c) <= eps:
                best, bestc = int(j), None
                break
            if c > bestc:
                best, bestc = int(j), c
        i, k = clip(best, emit=bestc is not None)
        count -= 1
        reflex = reflex_now()
        consider(i)
        consider(k)
    if count == 3:
        j0 = int(np.nonzero(alive)[0][0])
        i, k = prv[j0], nxt[j0]
        if abs(cross(i, j0, k)) > eps:
            tris.append((ids[i], ids[j0], ids[k]))
    return tris


def bridge_holes(outer, holes):
    """Join holes to an outer polygon with zero-width bridges (Eberly's method).

    Parameters
    ----------
    outer : tuple (P (n, 2), ids list), counter-clockwise
    holes : list of (P, ids), clockwise

    Returns
    -------
    (P, ids) of one weakly simple polygon.
    """
    P, ids = outer[0].copy(), list(outer[1])
    order = sorted(range(len(holes)), key=lambda h: -holes[h][0][:, 0].max())
    for h in order:
        H, hid = holes[h]
        m = int(np.argmax(H[:, 0]))
        M = H[m]
        # Cast a ray +x from M; nearest crossing with an edge of the current polygon.
        A = P
        B = np.roll(P, -1, axis=0)
        bx, bi = np.inf, -1
        ay, by = A[:, 1], B[:, 1]
        cond = ((ay <= M[1]) & (by > M[1])) | ((by <= M[1]) & (ay > M[1])) | \
               ((ay == M[1]) & (by == M[1]))
        for i in np.nonzero(cond)[0]:
            a, b = A[i], B[i]
            if a[1] == b[1]:
                x = min(a[0], b[0]) if min(a[0], b[0]) >= M[0] else max(a[0], b[0])
            else:
                x = a[0] + (M[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x >= M[0] and x - M[0] < bx:
                bx, bi = x - M[0], i
        if bi < 0:
            # Should not happen for a hole inside the outer polygon: nearest vertex.
            k = int(np.argmin(((P - M) ** 2).sum(axis=1)))
        else:
            a, b = A[bi], B[bi]
            k = bi if a[0] > b[0] else (bi + 1) % len(P)
            I = np.array([M[0] + bx, M[1]])
            Pk = P[k]
            # Reflex vertices inside triangle (M, I, Pk) block the bridge: take the one
            # with the smallest angle to the ray.
            prevp = np.roll(P, 1, axis=0)
            nextp = np.roll(P, -1, axis=0)
            cr = ((P[:, 0] - prevp[:, 0]) * (nextp[:, 1] - prevp[:, 1])
                  - (P[:, 1] - prevp[:, 1]) * (nextp[:, 0] - prevp[:, 0]))
            refl = np.nonzero(cr <= 0)[0]
            if len(refl):
                tri = np.array([M, I, Pk])
                if abs(area2(tri)) > 0:
                    q = P[refl]
                    ins = points_in_triangle(q, tri)
                    ins &= ~np.all(q == Pk, axis=1)
                    if ins.any():
                        cand = refl[ins]
                        d = P[cand] - M
                        ang = np.abs(np.arctan2(d[:, 1], d[:, 0]))
                        kk = np.lexsort((np.hypot(d[:, 0], d[:, 1]), ang))
                        k = int(cand[kk[0]])
        Hc = np.concatenate([H[m:], H[:m + 1]])
        hc = list(hid[m:]) + list(hid[:m + 1])
        P = np.concatenate([P[:k + 1], Hc, P[k:]])
        ids = ids[:k + 1] + hc + ids[k:]
    return P, ids


def points_in_triangle(q, tri):
    a, b, c = tri
    s = 1.0 if area2(tri) > 0 else -1.0
    d1 = s * ((b[0] - a[0]) * (q[:, 1] - a[1]) - (b[1] - a[1]) * (q[:, 0] - a[0]))
    d2 = s * ((c[0] - b[0]) * (q[:, 1] - b[1]) - (c[1] - b[1]) * (q[:, 0] - b[0]))
    d3 = s * ((a[0] - c[0]) * (q[:, 1] - c[1]) - (a[1] - c[1]) * (q[:, 0] - c[0]))
    return (d1 >= 0) & (d2 >= 0) & (d3 >= 0)


def triangulate_polygon(outer, holes=(), outer_ids=None, hole_ids=None):
    """Triangulate a 2D polygon with holes by ear clipping.

    Parameters
    ----------
    outer : array_like, shape (n, 2)
        Either orientation; it is made counter-clockwise.
    holes : sequence of array_like, each shape (m, 2)
    outer_ids, hole_ids : optional vertex ids (default: running indices over outer then
        holes).

    Returns
    -------
    ndarray of int, shape (T, 3)
        Counter-clockwise triangles (ids).
    """
    outer = np.asarray(outer, float).reshape(-1, 2)
    holes = [np.asarray(h, float).reshape(-1, 2) for h in holes]
    if outer_ids is None:
        outer_ids = list(range(len(outer)))
        off = len(outer)
        hole_ids = []
        for h in holes:
            hole_ids.append(list(range(off, off + len(h))))
            off += len(h)
    outer_ids = list(outer_ids)
    if area2(outer) < 0:
        outer, outer_ids = outer[::-1], outer_ids[::-1]
    hs = []
    for h, hid in zip(holes, hole_ids):
        hid = list(hid)
        if len(h) < 3:
            continue
        if area2(h) > 0:
            h, hid = h[::-1], hid[::-1]
        hs.append((h, hid))
    P, ids = bridge_holes((outer, outer_ids), hs) if hs else (outer, outer_ids)
    tris = earclip(P, ids)
    return np.array(tris, dtype=np.int64).reshape(-1, 3)
