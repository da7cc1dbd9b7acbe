"""Triangle-triangle intersection of closed meshes, vectorised: self-intersecting shells
and overlapping volumes.

Broad phase: a uniform grid over the triangles' boxes (cell about the size of a typical
triangle; the few triangles much larger than a cell are tested against every box). Each
pair of triangles in a cell is kept once, in the cell that holds the low corner of the
intersection of their boxes, so no pair is sorted out twice. Pairs that share an edge
are dropped (they meet along it).

Narrow phase, for each pair (A, B): an edge of A *crosses* B when its ends lie strictly
on opposite sides of B's plane and the crossing point lies in B. Strictly inside B, the
surface of A passes through the open face of B: the two surfaces cross, and (both being
closed) the volumes overlap, or a shell intersects itself. On the boundary of B (an edge
or a vertex of B) the crossing may be a graze (two shells meeting along an edge, a
column standing on a pontoon): then the winding number of the union of the two meshes is
taken at four probes around the crossing, p ± δ n_A ± δ n_B. Where two sheets cross, the
four quadrants take at least three different winding numbers (w, w + s₁, w + s₂,
w + s₁ + s₂ with s = ±1); where they only meet, two. Coplanar pairs (faces in contact)
never cross.
"""
from __future__ import annotations

import math

import numpy as np

from .topology import winding_numbers


def box_pairs(lo, hi, faces=None, cell=None, chunk=2_000_000, max_big_work=50_000_000):
    """Pairs of boxes that overlap, found through a uniform grid.

    Parameters
    ----------
    lo, hi : ndarray, shape (T, 3)
        The boxes (of triangles, or of clusters of them).
    faces : ndarray of int, shape (T, 3), optional
        Vertex indices of triangles: pairs that share two vertices (an edge) are dropped.
    cell : float, optional
        Grid cell size; default the median of the boxes' largest extent.

    Yields
    ------
    (i, j) : ndarrays of int64, i < j, in chunks of at most about ``chunk`` pairs
    """
    T = len(lo)
    if T < 2:
        return
    ext = (hi - lo).max(axis=1)
    size = float((hi.max(axis=0) - lo.min(axis=0)).max()) or 1.0
    eps = 1e-9 * size
    if cell is None:
        med = _median(ext)
        cell = med if med > 0 else size
        cell = max(cell, size / 4096.0)
    # Below every box's low corner less eps, so that no cell index is negative (the keys
    # of cells -1 and the last one along an axis would be one, pairing a box with itself).
    origin = lo.min(axis=0) - 2.0 * eps
    while True:
        c0 = np.floor((lo - eps - origin) / cell).astype(np.int64)
        c1 = np.floor((hi + eps - origin) / cell).astype(np.int64)
        span = c1 - c0 + 1
        # Boxes over more than 8 cells along an axis are tested against all the others;
        # while that would cost more than about 32 tests per box, the cells grow.
        big = (span > 8).any(axis=1)
        nbig = int(big.sum())
        if nbig <= 32 or cell >= size:
            break
        cell *= 2.0
    n = np.prod(np.where(big[:, None], 1, span), axis=1)
    small = np.nonzero(~big)[0]
    dims = c1.max(axis=0) + 1

    def keep(i, j):
        """Boxes that overlap, and not across a shared edge."""
        ok = np.all((np.maximum(lo[i], lo[j]) <= np.minimum(hi[i], hi[j]) + eps), axis=1)
        if faces is not None:
            fi, fj = faces[i], faces[j]
            shared = ((fi[:, :, None] == fj[:, None, :]).sum(axis=(1, 2)))
            ok &= shared < 2
        return i[ok], j[ok]

    if len(small) > 1:
        # One entry per (triangle, cell) it covers.
        ns = n[small]
        tri = np.repeat(small, ns)
        k = np.arange(len(tri)) - np.repeat(np.cumsum(ns) - ns, ns)
        sp = span[tri]
        off = np.stack([k % sp[:, 0], (k // sp[:, 0]) % sp[:, 1], k // (sp[:, 0] * sp[:, 1])],
                       axis=1)
        cc = c0[tri] + off
        key = (cc[:, 0] * dims[1] + cc[:, 1]) * dims[2] + cc[:, 2]
        del cc, off, k, sp
        order = np.argsort(key, kind="stable")
        key = key[order]
        tri = tri[order]
        brk = np.flatnonzero(key[1:] != key[:-1]) + 1
        starts = np.concatenate([[0], brk])
        sizes = np.diff(np.concatenate([starts, [len(key)]]))
        multi = sizes > 1
        starts, sizes = starts[multi], sizes[multi]
        # Batches of cells holding at most about ``chunk`` pairs.
        npairs = sizes * (sizes - 1) // 2
        cum = np.cumsum(npairs)
        b0 = 0
        while b0 < len(starts):
            base = cum[b0 - 1] if b0 else 0
            b1 = int(np.searchsorted(cum, base + chunk, side="right"))
            b1 = max(b1, b0 + 1)
            s, z = starts[b0:b1], sizes[b0:b1]
            # Every entry pairs with the entries after it in its cell.
            pos = np.repeat(s, z) + (np.arange(int(z.sum())) - np.repeat(np.cumsum(z) - z, z))
            rest = np.repeat(s + z, z) - pos - 1
            first = np.repeat(pos, rest)
            second = first + 1 + (np.arange(int(rest.sum()))
                                  - np.repeat(np.cumsum(rest) - rest, rest))
            i, j = tri[first], tri[second]
            ck = key[first]
            # Kept in the cell of the low corner of the boxes' intersection only.
            corner = np.floor((np.maximum(lo[i], lo[j]) - origin) / cell).astype(np.int64)
            corner = np.maximum(corner, np.maximum(c0[i], c0[j]))
            own = (corner[:, 0] * dims[1] + corner[:, 1]) * dims[2] + corner[:, 2] == ck
            i, j = i[own], j[own]
            swap = i > j
            i, j = np.where(swap, j, i), np.where(swap, i, j)
            yield keep(i, j)
            b0 = b1
    bigs = np.nonzero(big)[0]
    if len(bigs):
        step = max(1, int(max_big_work // T))
        for s in range(0, len(bigs), step):
            b = bigs[s:s + step]
            ov = np.all((lo[b][:, None] <= hi[None] + eps) & (hi[b][:, None] >= lo[None] - eps),
                        axis=2)
            # A pair of two big triangles is kept once (the smaller index first).
            ov &= ~(big[None, :] & (np.arange(T)[None, :] <= b[:, None]))
            bi, j = np.nonzero(ov)
            i = b[bi]
            i, j = np.minimum(i, j), np.maximum(i, j)
            yield keep(i, j)


def box_overlap_pairs(lo, hi, eps):
    """Pairs (a < b) of boxes that overlap by more than ``eps`` along every axis, sorted.

    The candidates come from :func:`box_pairs` (a uniform grid: the work is about that
    of the boxes that meet, not S², where a soup of 6 365 one-triangle shells took 1.9 GB
    and 8 s as a full S × S test), then the overlap is tested on every axis.

    Parameters
    ----------
    lo, hi : ndarray, shape (S, 3)
    eps : float

    Returns
    -------
    list of (int, int)
    """
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    if len(lo) < 2:
        return []
    out = []
    for a, b in box_pairs(lo, hi):
        ok = np.all((np.minimum(hi[a], hi[b]) - np.maximum(lo[a], lo[b])) > eps, axis=1)
        out.append(np.stack([a[ok], b[ok]], axis=1))
    pairs = np.concatenate(out) if out else np.zeros((0, 2), np.int64)
    pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
    return list(zip(pairs[:, 0].tolist(), pairs[:, 1].tolist()))


def _median(x):
    """np.median of a 1-D float array, the same value (the middle of a partition, or the
    mean of the two middle values), without np.median's import of numpy.ma (10 ms)."""
    n = len(x)
    h = n // 2
    if n % 2:
        return float(np.partition(x, h)[h])
    p = np.partition(x, [h - 1, h])
    return float((p[h - 1] + p[h]) / 2.0)


def crossings(tris, i, j, size, ends=False):
    """Where edges of triangle i cross triangle j and the other way round.

    Parameters
    ----------
    tris : ndarray, shape (T, 3, 3)
    i, j : ndarrays of int, shape (P,)
    size : float
        The model's size: heights within 1e-10 of it from a plane count as on it.

    Returns
    -------
    strict : ndarray of int, (S,)
        Pairs (indices into i, j) where an edge crosses the open interior of the other.
    point : ndarray, shape (S, 3)
        A crossing point of each.
    graze : ndarray of int, (G,)
        Pairs where an edge only crosses the other's boundary (an edge or a vertex).
    gpoint : ndarray, shape (G, 3)
    segment : ndarray, shape (S, 2, 3)
        With ``ends``: the two ends of each strict pair's intersection segment (the
        candidates farthest apart among the edges through, and vertices on, the other
        triangle): a crossing reaches down to its lower end, not only to the piercing
        point (a wall crossed from z = 0 up, pierced by a diagonal at z = 2).
    """
    strict, point, graze, gpoint = _crossings(tris, i, j, size, False)
    if not ends:
        return strict, point, graze, gpoint
    # The segments only for the strict pairs (a chunk holds up to a million pairs).
    seg = _crossings(tris, i[strict], j[strict], size, True)
    return strict, point, graze, gpoint, seg


def _crossings(tris, i, j, size, ends):
    """:func:`crossings`; with ``ends`` only the segments (every pair strict)."""
    A, B = tris[i], tris[j]
    tol = 1e-10 * size
    nA = np.cross(A[:, 1] - A[:, 0], A[:, 2] - A[:, 0])
    nB = np.cross(B[:, 1] - B[:, 0], B[:, 2] - B[:, 0])
    nA /= np.linalg.norm(nA, axis=1)[:, None]
    nB /= np.linalg.norm(nB, axis=1)[:, None]
    dA = np.einsum("pkc,pc->pk", A - B[:, :1], nB)      # A's vertices above B's plane
    dB = np.einsum("pkc,pc->pk", B - A[:, :1], nA)
    sA = np.where(dA > tol, 1, np.where(dA < -tol, -1, 0))
    sB = np.where(dB > tol, 1, np.where(dB < -tol, -1, 0))
    P = len(i)
    best = np.zeros(P, np.int8)                # 2 strict, 1 graze
    pt = np.zeros((P, 3))
    # With ends: every point of the intersection found, per pair (12 slots: per side,
    # 3 edges through the other triangle and 3 vertices on it).
    cand = np.zeros((P, 12, 3)) if ends else None
    valid = np.zeros((P, 12), bool) if ends else None

    def bary(Y, n, n2, q, p):
        lam = np.empty((len(q), 3))
        for m in range(3):
            e = Y[q, (m + 2) % 3] - Y[q, (m + 1) % 3]
            lam[:, m] = np.einsum("pc,pc->p", np.cross(e, p - Y[q, (m + 1) % 3]), n[q]) / n2[q]
        return lam

    for side, (X, Y, d, s) in enumerate(((A, B, dA, sA), (B, A, dB, sB))):
        # Y's barycentric coordinates from its edge planes.
        n = np.cross(Y[:, 1] - Y[:, 0], Y[:, 2] - Y[:, 0])
        n2 = np.einsum("pc,pc->p", n, n)
        for k in range(3):
            a, b = (k, (k + 1) % 3)
            cr = s[:, a] * s[:, b] < 0
            if ends and (s[:, k] == 0).any():
                q = np.nonzero(s[:, k] == 0)[0]          # a vertex in Y's plane
                on = (bary(Y, n, n2, q, X[q, k]) >= -1e-9).all(axis=1)
                cand[q, 6 * side + 3 + k] = X[q, k]
                valid[q, 6 * side + 3 + k] = on
            if not cr.any():
                continue
            q = np.nonzero(cr)[0]
            t = d[q, a] / (d[q, a] - d[q, b])
            p = X[q, a] + t[:, None] * (X[q, b] - X[q, a])
            lam = bary(Y, n, n2, q, p)
            inside = (lam > 1e-9).all(axis=1)
            on = ~inside & (lam >= -1e-9).all(axis=1)
            lvl = np.where(inside, 2, np.where(on, 1, 0)).astype(np.int8)
            up = lvl > best[q]
            best[q[up]] = lvl[up]
            pt[q[up]] = p[up]
            if ends:
                cand[q, 6 * side + k] = p
                valid[q, 6 * side + k] = lvl > 0
    strict = np.nonzero(best == 2)[0]
    graze = np.nonzero(best == 1)[0]
    if not ends:
        return strict, pt[strict], graze, pt[graze]
    c, ok = cand, valid                      # every pair given is a strict one
    dist = np.linalg.norm(c[:, :, None] - c[:, None, :], axis=3)
    dist[~(ok[:, :, None] & ok[:, None, :])] = -1.0
    far = np.argmax(dist.reshape(P, 144), axis=1)
    r = np.arange(P)
    return np.stack([c[r, far // 12], c[r, far % 12]], axis=1)


def quadrants_cross(tris_union, point, nA, nB, delta):
    """True where the winding numbers at p ± δ n_A ± δ n_B take three or more values.

    Parameters
    ----------
    tris_union : ndarray, shape (T, 3, 3)
        The closed meshes whose union decides (both shells, or the one that may cross itself).
    point, nA, nB : ndarray, shape (G, 3)
    delta : ndarray, shape (G,)
    """
    G = len(point)
    if not G:
        return np.zeros(0, bool)
    signs = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]], float)
    probes = (point[:, None] + delta[:, None, None]
              * (signs[None, :, :1] * nA[:, None] + signs[None, :, 1:] * nB[:, None]))
    w, on = winding_numbers(probes.reshape(-1, 3), tris_union, return_on=True)
    w = np.round(w).reshape(G, 4)
    on = on.reshape(G, 4)
    out = np.zeros(G, bool)
    for g in range(G):
        if on[g].any():
            continue
        out[g] = len(np.unique(w[g])) >= 3
    return out


def _unit_normals(tris):
    """Unit normals (r1 − r0) × (r2 − r0) / |…|, shape (T, 3) (column by column: faster
    than np.cross on (T, 3) rows)."""
    e1 = tris[:, 1] - tris[:, 0]
    e2 = tris[:, 2] - tris[:, 0]
    n = np.empty_like(e1)
    n[:, 0] = e1[:, 1] * e2[:, 2] - e1[:, 2] * e2[:, 1]
    n[:, 1] = e1[:, 2] * e2[:, 0] - e1[:, 0] * e2[:, 2]
    n[:, 2] = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    del e1, e2
    ln = np.sqrt(n[:, 0] ** 2 + n[:, 1] ** 2 + n[:, 2] ** 2)
    np.maximum(ln, np.finfo(ln.dtype).tiny, out=ln)
    n /= ln[:, None]
    return n


def _tri_boxes(tris):
    """Boxes of triangles, lo and hi (T, 3), by pairwise minima (faster than a reduce
    over the middle axis)."""
    lo = np.minimum(np.minimum(tris[:, 0], tris[:, 1]), tris[:, 2])
    hi = np.maximum(np.maximum(tris[:, 0], tris[:, 1]), tris[:, 2])
    return lo, hi


def clusters(tris, m=16, codes=None):
    """Runs of triangles in one cell of an octree: compact clusters of at most ``m``.

    The triangles must be in Morton order of their centroids (as
    :func:`trihydro.geometry.tree.morton_order` gives). Each cluster is the largest octree
    cell that holds at most ``m`` of them (where the finest cell holds more, runs of
    ``m`` of it), so that clusters stay small where the mesh is dense and compact where
    it is coarse.

    Returns
    -------
    starts : ndarray of int64, shape (K + 1,)
        Cluster k is ``tris[starts[k]:starts[k + 1]]``.
    """
    from .tree import morton_codes
    T = len(tris)
    if codes is None:
        codes = morton_codes((tris[:, 0] + tris[:, 1] + tris[:, 2]) / 3.0)
    if np.any(codes[1:] < codes[:-1]):
        raise ValueError("clusters: the triangles are not in Morton order")
    # The coarsest level at which neighbours i - 1 and i lie in different cells: from the
    # highest bit in which their codes differ (3 bits per level, 10 levels).
    x = (codes[1:] ^ codes[:-1]).astype(np.float64)
    lam = np.full(len(x), 11, np.int8)
    nz = x > 0
    lam[nz] = 10 - ((np.floor(np.log2(x[nz])).astype(np.int64)) // 3)
    del x, nz
    cuts = [np.zeros(0, np.int64)]
    parent = np.array([0, T], np.int64)            # runs of the level above (root: one)
    for level in range(1, 11):
        brk = np.flatnonzero(lam <= level) + 1
        new = lam[brk - 1] == level
        # A break of this level counts where the cell above it holds more than m.
        run = np.searchsorted(parent, brk, side="right") - 1
        big = np.diff(parent) > m
        cuts.append(brk[big[run] & new])
        parent = np.concatenate([[0], brk, [T]])
        if not big.any():
            break
    else:
        # Finest cells that still hold more than m: runs of m.
        size = np.diff(parent)
        over = np.nonzero(size > m)[0]
        if len(over):
            k = (size[over] - 1) // m
            cuts.append(np.repeat(parent[over], k) + m * (_seq(k) + 1))
    inner = np.sort(np.concatenate(cuts))
    return np.concatenate([[0], inner, [T]]).astype(np.int64)


def _cluster_pairs(tris, key, starts, max_half_angle):
    """Pairs of clusters whose triangles must be tested.

    A cluster is *smooth* when all its triangles have one key (the same mesh and shell)
    and their normals lie within a cone of half-angle below ``max_half_angle``; two
    overlapping clusters are skipped when both are smooth, of one key, and the cone
    that holds both cones is still below it. Such a patch is a height field over the
    plane normal to the cone's axis, which cannot cross itself (the normal-cone test of
    self-collision; it takes the patch to be connected, which a cluster of neighbours on
    one shell is).

    Returns
    -------
    pairs : ndarray of int64, shape (Q, 2)
        Cluster pairs (P <= Q; P == Q: the pairs inside one cluster).
    boxes : (lo, hi), ndarrays of float32, shape (T, 3)
        The triangles' boxes, grown by more than float32 rounding.
    """
    T = len(tris)
    s0 = starts[:-1]
    t32 = tris.astype(np.float32)            # cones and cluster boxes need no more
    tlo, thi = _tri_boxes(t32)
    # float32 boxes, grown by more than their rounding (2^-20 of the largest coordinate).
    pad = np.float32(2.0 ** -20 * max(float(np.abs(tlo).max()), float(np.abs(thi).max()),
                                      float((thi.max(axis=0) - tlo.min(axis=0)).max()), 1e-30))
    tlo -= pad
    thi += pad
    lo = np.minimum.reduceat(tlo, s0, axis=0).astype(np.float64)
    hi = np.maximum.reduceat(thi, s0, axis=0).astype(np.float64)
    n = _unit_normals(t32)
    del t32
    axis = np.add.reduceat(n, s0, axis=0, dtype=np.float64)
    axis /= np.maximum(np.linalg.norm(axis, axis=1), 1e-300)[:, None]
    axis = axis.astype(np.float32)
    cl = np.repeat(np.arange(len(s0)), np.diff(starts))
    ax = axis[cl]
    cos = n[:, 0] * ax[:, 0] + n[:, 1] * ax[:, 1] + n[:, 2] * ax[:, 2]
    del ax
    del n, cl
    half = np.arccos(np.clip(np.minimum.reduceat(cos, s0).astype(np.float64), -1.0, 1.0))
    # float32 normals: a margin of 1e-3 rad on the cone.
    half += 1e-3
    axis = axis.astype(np.float64)
    del cos
    uniform = np.minimum.reduceat(key, s0) == np.maximum.reduceat(key, s0)
    ckey = key[s0]
    smooth = uniform & (half < max_half_angle)
    rough = np.nonzero(~smooth & (np.diff(starts) > 1))[0]
    boxes = (tlo, thi)
    out = [np.stack([rough, rough], axis=1)]
    for a, b in box_pairs(lo, hi):
        same = smooth[a] & smooth[b] & (ckey[a] == ckey[b])
        if same.any():
            g = np.arccos(np.clip(np.einsum("pc,pc->p", axis[a], axis[b]), -1.0, 1.0))
            u = np.maximum(np.maximum(half[a], half[b]), 0.5 * (g + half[a] + half[b]))
            same &= u < max_half_angle
        keep = ~same
        out.append(np.stack([a[keep], b[keep]], axis=1))
    return np.concatenate(out), boxes


def _seq(n):
    """Concatenated aranges 0..n[i]-1."""
    n = np.asarray(n, np.int64)
    return np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)


def _overlapping(cols, i, j):
    """The pairs (i, j) whose boxes overlap (closed boxes: touching counts), one axis at a
    time on the pairs left by the axes before: lo_i <= hi_j and lo_j <= hi_i along each,
    which for boxes with lo <= hi is max(lo_i, lo_j) <= min(hi_i, hi_j).

    cols : [(lo, hi)] contiguous (T,) columns for x, y and z.
    """
    for lo, hi in cols:
        ok = (lo[i] <= hi[j]) & (lo[j] <= hi[i])
        i, j = i[ok], j[ok]
    return i, j


def _expand(cpairs, starts, faces, boxes, chunk):
    """Triangle pairs of cluster pairs, boxes overlapping and not across an edge.

    Between two clusters, only the triangles of each whose box meets the other cluster's
    box are paired; inside one cluster, every pair i < j.
    """
    tlo, thi = boxes
    s0 = starts[:-1]
    clo = np.minimum.reduceat(tlo, s0, axis=0)
    chi = np.maximum.reduceat(thi, s0, axis=0)
    cols = [(np.ascontiguousarray(tlo[:, a]), np.ascontiguousarray(thi[:, a]))
            for a in range(3)]
    size = np.diff(starts)
    a, b = cpairs[:, 0], cpairs[:, 1]
    self_ = a == b
    sa, sb = size[a], size[b]

    def near(own, other):
        """(pair, triangle) entries: triangles of cluster ``own`` in ``other``'s box."""
        cnt = size[own]
        pair = np.repeat(np.arange(len(own)), cnt)
        tri = np.repeat(starts[own], cnt) + _seq(cnt)
        o = other[pair]
        ok = np.all((tlo[tri] <= chi[o]) & (thi[tri] >= clo[o]), axis=1)
        return pair[ok], tri[ok]

    est = np.where(self_, sa * sa, sa * sb)
    cum = np.cumsum(est)
    b0 = 0
    while b0 < len(a):
        base = cum[b0 - 1] if b0 else 0
        b1 = max(b0 + 1, int(np.searchsorted(cum, base + chunk, side="right")))
        aa, bb, ss = a[b0:b1], b[b0:b1], self_[b0:b1]
        parts_i, parts_j = [], []
        if ss.any():
            c = aa[ss]
            n = size[c] * size[c]
            k = _seq(n)
            w = np.repeat(size[c], n)
            i = np.repeat(starts[c], n) + k // w
            j = np.repeat(starts[c], n) + k % w
            ok = i < j
            parts_i.append(i[ok])
            parts_j.append(j[ok])
        if (~ss).any():
            pa, pb = aa[~ss], bb[~ss]
            p1, ti = near(pa, pb)
            p2, tj = near(pb, pa)
            na = np.bincount(p1, minlength=len(pa))
            nb = np.bincount(p2, minlength=len(pa))
            n = na * nb
            k = _seq(n)
            w = np.repeat(nb, n)
            ia = np.repeat(np.cumsum(na) - na, n)
            jb = np.repeat(np.cumsum(nb) - nb, n)
            parts_i.append(ti[ia + k // np.maximum(w, 1)])
            parts_j.append(tj[jb + k % np.maximum(w, 1)])
        i = np.concatenate(parts_i)
        j = np.concatenate(parts_j)
        i, j = _overlapping(cols, i, j)
        fi, fj = faces[i], faces[j]
        shared = (fi[:, :, None] == fj[:, None, :]).sum(axis=(1, 2))
        ok = shared < 2
        yield i[ok], j[ok]
        b0 = b1


def find_intersections(tris, faces, label, shell=None, closed=None, m=64,
                       max_half_angle=np.radians(30.0), max_graze=8, chunk=1_000_000,
                       codes=None):
    """Triangles of closed meshes that cross each other or themselves.

    Parameters
    ----------
    tris : ndarray, shape (T, 3, 3)
        The triangles, in an order that keeps neighbours together (Morton order, as
        :class:`trihydro.hydro.body.Solid` keeps them; see :func:`morton_sorted`).
    faces : ndarray of int, shape (T, 3)
        Their vertex indices (pairs across a shared edge are not tested).
    label : ndarray of int, shape (T,)
        The mesh (component) of each triangle: the winding numbers that confirm a graze
        are those of the union of the two meshes.
    shell : ndarray of int, shape (T,), optional
        The shell of each triangle (numbered across the meshes): smooth patches of one
        shell are not tested against themselves.
    closed : ndarray of bool, shape (L,), optional
        Meshes that are closed (default all). A crossing through the open face of a
        triangle counts on any mesh; a graze is confirmed (winding numbers) only between
        closed ones.
    m : int
        Triangles per cluster (on average).
    codes : ndarray of uint64, shape (T,), optional
        The triangles' Morton codes (sorted), if known.
    max_half_angle : float
        Radians: the normal cone under which a patch of one shell is taken as smooth.

    Returns
    -------
    dict {(a, b): points (K, 3)} with a <= b
        Crossing points between meshes a and b (a == b: a mesh crossing itself, or two
        of its shells crossing): where edges pierce faces, and both ends of each pair of
        triangles' intersection segment (the lowest point of a crossing under any plane).
    """
    tris = np.asarray(tris, float)
    f = np.asarray(faces, np.int64)
    lab = np.asarray(label, np.int64)
    T = len(tris)
    if T < 2:
        return {}
    # Work on coordinates scaled by a power of two to at most 1 in magnitude: exact (every
    # test is invariant under it, and float32 rounds x·2^-e as it rounds x), and neither
    # the float32 boxes and cones nor the products of the narrow phase (|n|² grows as the
    # fourth power of the coordinates) overflow, up to limits.MAX_COORDINATE and beyond.
    # A model far from the origin (map coordinates, y = 6.7e6) is first moved to it: the
    # float32 boxes then resolve its triangles (they took 7.8 s instead of 0.03 s, every
    # box overlapping its neighbours'). Not otherwise, so that the bits stay the file's.
    lo3, hi3 = tris.reshape(-1, 3).min(axis=0), tris.reshape(-1, 3).max(axis=0)
    centre = 0.5 * (lo3 + hi3)
    if not np.abs(centre).max() > (hi3 - lo3).max():
        centre = np.zeros(3)
    big = float(np.abs(tris - centre).max())
    scale = math.ldexp(1.0, -math.frexp(big)[1]) if 0.0 < big < math.inf else 1.0
    tris = (tris - centre) * scale
    corners = tris.reshape(-1, 3)
    size = float((corners.max(axis=0) - corners.min(axis=0)).max()) or 1.0
    key = lab if shell is None else np.asarray(shell, np.int64) * (int(lab.max()) + 1) + lab
    starts = clusters(tris, m, codes)
    cpairs, boxes = _cluster_pairs(tris, key, starts, max_half_angle)
    out = {}
    gr_i, gr_j, gr_p = [], [], []
    for i, j in _expand(cpairs, starts, f, boxes, chunk):
        if not len(i):
            continue
        s, ps, g, pg, seg = crossings(tris, i, j, size, ends=True)
        if len(g):
            # A graze between neighbours (a shared vertex) is where the mesh meets itself.
            fi, fj = f[i[g]], f[j[g]]
            ok = ~(fi[:, :, None] == fj[:, None, :]).any(axis=(1, 2))
            if closed is not None:
                ok &= closed[lab[i[g]]] & closed[lab[j[g]]]
            g, pg = g[ok], pg[ok]
        if len(s):
            a, b = lab[i[s]], lab[j[s]]
            lo_, hi_ = np.minimum(a, b), np.maximum(a, b)
            for k in set(zip(lo_.tolist(), hi_.tolist())):
                sel = (lo_ == k[0]) & (hi_ == k[1])
                # The piercing points and both ends of each crossing segment: the lowest
                # point of a crossing under any plane is one of its ends.
                out.setdefault(k, []).extend([ps[sel], seg[sel, 0], seg[sel, 1]])
        if len(g):
            gr_i.append(i[g])
            gr_j.append(j[g])
            gr_p.append(pg)
    res = {k: np.unique(np.concatenate(p), axis=0) / scale + centre
           for k, p in out.items()}
    if gr_i:
        gi, gj, gp = np.concatenate(gr_i), np.concatenate(gr_j), np.concatenate(gr_p)
        a, b = lab[gi], lab[gj]
        lo_, hi_ = np.minimum(a, b), np.maximum(a, b)
        for k in sorted(set(zip(lo_.tolist(), hi_.tolist()))):
            if k in res:
                continue
            sel = np.nonzero((lo_ == k[0]) & (hi_ == k[1]))[0]
            if len(sel) > max_graze:
                sel = sel[np.linspace(0, len(sel) - 1, max_graze).astype(np.int64)]
            union = tris[(lab == k[0]) | (lab == k[1])]
            A, B = tris[gi[sel]], tris[gj[sel]]
            edge = np.minimum(np.linalg.norm(A - A[:, [1, 2, 0]], axis=2).min(axis=1),
                              np.linalg.norm(B - B[:, [1, 2, 0]], axis=2).min(axis=1))
            yes = quadrants_cross(union, gp[sel], _unit_normals(A), _unit_normals(B),
                                  1e-3 * edge)
            if yes.any():
                res[k] = np.unique(gp[sel][yes], axis=0) / scale + centre
    return res


def morton_sorted(vertices, faces):
    """(tris, faces, order): the triangles of a mesh in Morton order of their centroids."""
    from .tree import morton_order
    v = np.asarray(vertices, float)
    f = np.asarray(faces, np.int64)
    order = morton_order(v[f].mean(axis=1))
    f = f[order]
    return v[f], f, order
