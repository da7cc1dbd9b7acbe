"""Clipping triangles at a plane, exactly and without slivers (METHOD.md §1).

A vertex is *wet* when its signed height s = (r − p)·k is < 0; a vertex exactly on the plane
(s = 0) counts as dry. With that single rule:

- a triangle with one wet vertex a keeps (a, p_ab, p_ac), where p_ab = a + t (b − a) and
  t = s_a / (s_a − s_b); if b lies on the plane then p_ab = b exactly;
- a triangle with two wet vertices b, c and a dry one a keeps the quadrilateral
  (p_ba, b, c, p_ca) as two triangles; if a lies on the plane both cuts are a and the
  second triangle has zero area, so it adds nothing;
- a triangle lying in the plane is dry and adds nothing.

So no area is lost and no sliver is made. Each cut point is computed from its wet end
towards its dry end, so the two triangles that share an edge produce bitwise equal points.

The waterline is returned as segments oriented as the boundary of the *cap* (the waterplane
face of the wet volume, normal +k): counter-clockwise seen from above the plane. Each
segment end carries an integer key naming the mesh edge (or the mesh vertex, when the cut
falls on a vertex) it lies on, so loops can be chained by topology, not by coordinates.
"""
from __future__ import annotations

import numpy as np


def edge_keys(i, j, s_j, nv):
    """Key of the cut point on edge (i wet, j dry): vertex j if s_j == 0, else the edge.

    Vertex keys are the vertex index (< nv); edge keys are nv + min·nv + max.
    """
    lo = np.minimum(i, j)
    hi = np.maximum(i, j)
    return np.where(s_j == 0.0, j, nv + lo * nv + hi)


def _cut(w, d, sw, sd):
    """Point where the edge w -> d crosses the plane, from w; d itself if s_d == 0."""
    t = sw / (sw - sd)
    pt = w + t[:, None] * (d - w)
    return np.where((sd == 0.0)[:, None], d, pt)


def clip_below(tris, s, ids=None, nv=0, return_index=False):
    """Parts of triangles below a plane.

    Parameters
    ----------
    tris : ndarray, shape (T, 3, 3)
        Triangle vertices.
    s : ndarray, shape (T, 3)
        Signed heights of the vertices above the plane.
    ids : ndarray of int, shape (T, 3), optional
        Global vertex indices, for the waterline segment keys.
    nv : int
        Number of vertices behind ``ids``.

    Returns
    -------
    wet : ndarray, shape (W, 3, 3)
        The wet triangles: the fully wet ones, then the clipped pieces.
    seg : ndarray, shape (S, 2, 3)
        Waterline segments (cap orientation), one per cut triangle.
    keys : ndarray of int, shape (S, 2), or None without ``ids``.
    wet_src, seg_src : ndarray of int, shapes (W,) and (S,)
        Only with ``return_index``: the input row each wet triangle and segment came from.
    """
    tris = np.asarray(tris, float)
    s = np.asarray(s, float)
    wetv = s < 0.0
    nwet = wetv.sum(axis=1)
    full_rows = np.nonzero(nwet == 3)[0]
    full = tris[full_rows]
    rows = np.arange(3)
    wet_parts = [full]
    wet_src = [full_rows]
    seg_src = []
    segs = []
    keys = []

    # One wet vertex: roll it to position 0 (cyclic, so orientation is kept).
    sel = np.nonzero(nwet == 1)[0]
    if sel.size:
        i0 = np.argmax(wetv[sel], axis=1)
        idx = (i0[:, None] + rows) % 3
        r = tris[sel[:, None], idx]
        ss = s[sel[:, None], idx]
        a, b, c = r[:, 0], r[:, 1], r[:, 2]
        pab = _cut(a, b, ss[:, 0], ss[:, 1])
        pac = _cut(a, c, ss[:, 0], ss[:, 2])
        wet_parts.append(np.stack([a, pab, pac], axis=1))
        segs.append(np.stack([pac, pab], axis=1))
        wet_src.append(sel)
        seg_src.append(sel)
        if ids is not None:
            g = ids[sel[:, None], idx]
            keys.append(np.stack([edge_keys(g[:, 0], g[:, 2], ss[:, 2], nv),
                                  edge_keys(g[:, 0], g[:, 1], ss[:, 1], nv)], axis=1))

    # Two wet vertices: roll the dry one to position 0.
    sel = np.nonzero(nwet == 2)[0]
    if sel.size:
        i0 = np.argmax(~wetv[sel], axis=1)
        idx = (i0[:, None] + rows) % 3
        r = tris[sel[:, None], idx]
        ss = s[sel[:, None], idx]
        a, b, c = r[:, 0], r[:, 1], r[:, 2]
        pba = _cut(b, a, ss[:, 1], ss[:, 0])
        pca = _cut(c, a, ss[:, 2], ss[:, 0])
        wet_parts.append(np.stack([pba, b, c], axis=1))
        wet_parts.append(np.stack([pba, c, pca], axis=1))
        segs.append(np.stack([pba, pca], axis=1))
        wet_src.extend([sel, sel])
        seg_src.append(sel)
        if ids is not None:
            g = ids[sel[:, None], idx]
            keys.append(np.stack([edge_keys(g[:, 1], g[:, 0], ss[:, 0], nv),
                                  edge_keys(g[:, 2], g[:, 0], ss[:, 0], nv)], axis=1))

    wet = np.concatenate(wet_parts, axis=0) if len(wet_parts) > 1 else full
    seg = np.concatenate(segs, axis=0) if segs else np.zeros((0, 2, 3))
    k = None
    if ids is not None:
        k = np.concatenate(keys, axis=0) if keys else np.zeros((0, 2), dtype=np.int64)
    if return_index:
        return (wet, seg, k, np.concatenate(wet_src),
                np.concatenate(seg_src) if seg_src else np.zeros(0, dtype=np.int64))
    return wet, seg, k


def chain_loops(seg, keys):
    """Order waterline segments into closed loops.

    Parameters
    ----------
    seg : ndarray, shape (S, 2, 3)
    keys : ndarray of int, shape (S, 2)
        Start and end keys from :func:`clip_below`.

    Returns
    -------
    loops : list of ndarray, each shape (n, 3)
        Closed loops, first point not repeated, cap orientation (counter-clockwise from
        above the plane).
    open_chains : list of ndarray
        Chains that do not close (only on a mesh with open edges at the waterline).
    """
    keep = keys[:, 0] != keys[:, 1]          # a cut through a vertex gives a null segment
    seg = seg[keep]
    keys = keys[keep]
    S = len(seg)
    if S == 0:
        return [], []
    order = np.argsort(keys[:, 0], kind="stable")
    starts = keys[order, 0]
    # Where several segments meet at one key (a vertex on the plane where two loops
    # touch), the r-th segment ending there continues with the r-th one starting there.
    ends = keys[:, 1]
    oe = np.argsort(ends, kind="stable")
    se = ends[oe]
    rank = np.empty(S, dtype=np.int64)
    rank[oe] = np.arange(S) - np.searchsorted(se, se, side="left")
    pos = np.minimum(np.searchsorted(starts, ends) + rank, S - 1)
    nxt = np.where(starts[pos] == ends, order[pos], -1)
    has_prev = np.zeros(S, bool)
    has_prev[nxt[nxt >= 0]] = True
    used = np.zeros(S, bool)
    loops, chains = [], []
    # Chains first (they have a head with no predecessor), then the closed loops.
    heads = list(np.nonzero(~has_prev)[0]) + list(range(S))
    for h in heads:
        if used[h]:
            continue
        pts = []
        i = last = h
        while i >= 0 and not used[i]:
            used[i] = True
            pts.append(seg[i, 0])
            last = i
            i = nxt[i]
        if i == h:
            loops.append(np.array(pts))
        else:
            pts.append(seg[last, 1])
            chains.append(np.array(pts))
    return loops, chains


def clip_tips(r, s, ids, lone_wet, nv):
    """The lone-vertex tip of each cut triangle, for "wet part = tip or whole − tip".

    A triangle that the plane cuts has one vertex alone on its side. Its tip is the small
    triangle (a, p_ab, p_ac) at that vertex, in the triangle's own orientation. When the
    lone vertex is wet, the wet part is the tip; when it is dry, the wet part is the whole
    triangle minus the tip. One small triangle per cut triangle is all that moments need.
    Everything is component-major.

    Parameters
    ----------
    r : ndarray, shape (3, 3, T)
        Vertices (a, b, c) × coordinates, each triangle rolled cyclically so that its lone
        vertex comes first.
    s : ndarray, shape (3, T)
        Signed heights of a, b, c.
    ids : ndarray of int, shape (3, T)
        Their vertex indices.
    lone_wet : ndarray of bool, shape (T,)
        True where the lone vertex is the wet one.
    nv : int

    Returns
    -------
    tip : tuple (a, p_ab, p_ac) of ndarrays, each shape (3, T)
    seg : ndarray, shape (T, 2, 3)
        Waterline segments, cap orientation, as in :func:`clip_below`.
    keys : ndarray of int, shape (T, 2)
    """
    a, b, c = r[0], r[1], r[2]
    sa, sb, sc = s[0], s[1], s[2]
    # Cut points measured from the lone vertex; a far end on the plane is kept exactly.
    # (Loops chain by keys, so neighbours need not agree to the last bit here.)
    pab = np.where(sb == 0.0, b, a + (sa / (sa - sb)) * (b - a))
    pac = np.where(sc == 0.0, c, a + (sa / (sa - sc)) * (c - a))
    seg = np.stack([np.where(lone_wet, pac, pab).T, np.where(lone_wet, pab, pac).T], axis=1)
    ga, gb, gc = ids[0], ids[1], ids[2]
    # The cut lies on the far vertex when the dry end of the edge is on the plane: that is
    # b or c for a wet lone vertex, a itself for a dry one.
    a_on = ~lone_wet & (sa == 0.0)
    kab = np.where(lone_wet & (sb == 0.0), gb,
                   np.where(a_on, ga, nv + np.minimum(ga, gb) * nv + np.maximum(ga, gb)))
    kac = np.where(lone_wet & (sc == 0.0), gc,
                   np.where(a_on, ga, nv + np.minimum(ga, gc) * nv + np.maximum(ga, gc)))
    keys = np.stack([np.where(lone_wet, kac, kab), np.where(lone_wet, kab, kac)], axis=1)
    return (a, pab, pac), seg, keys


#: Per 3-bit wet code (bit i: vertex i wet): the number of wet vertices, and the cyclic
#: roll that puts the lone vertex first (the wet one of one, the dry one of two).
_NWET = np.array([0, 1, 1, 2, 1, 2, 2, 3], dtype=np.int8)
_ROLL = (np.array([0, 0, 1, 2, 2, 1, 0, 0])[:, None] + np.arange(3)) % 3


def wet_codes(s):
    """Per triangle, which vertices are wet (s < 0) as a 3-bit code, and how many.

    Parameters
    ----------
    s : ndarray, shape (T, 3)

    Returns
    -------
    code, nwet : ndarrays of int8, shape (T,)
    """
    w = (np.asarray(s) < 0.0).view(np.int8)
    code = w[:, 0] + 2 * w[:, 1] + 4 * w[:, 2]
    return code, _NWET[code]


def _cut_cm(w, d, sw, sd):
    """Component-major :func:`_cut`: w, d (3, m), sw, sd (m,)."""
    t = sw / (sw - sd)
    return np.where(sd == 0.0, d, w + t * (d - w))


#: Per 3-bit wet code, the rolled corners [a, wet end of ab, its dry end, wet end of ac,
#: its dry end] (a the lone vertex): edges a → b, a → c from a wet a; b → a, c → a from
#: the wet b and c of a dry a.
_CUT = np.where((_NWET == 1)[:, None],
                np.stack([_ROLL[:, 0], _ROLL[:, 0], _ROLL[:, 1], _ROLL[:, 0], _ROLL[:, 2]], 1),
                np.stack([_ROLL[:, 0], _ROLL[:, 1], _ROLL[:, 0], _ROLL[:, 2], _ROLL[:, 0]], 1))
#: Up to this many cut triangles, :func:`lone_tips` cuts both edges of all of them in one
#: go (fewer numpy calls, which cost more than the arithmetic on a few); above it, per
#: group on slices (less data moved). The same operations, so the same bits either way.
SMALL_CUT = 2048


def _lone_tips_small(tris, s, code, faces, rows, nv, sel, n1):
    """:func:`lone_tips` for a few cut triangles ``sel`` (the n1 one-wet ones first)."""
    m = len(sel)
    J = _CUT[code[sel]].T                                                   # (5, m)
    at = 3 * sel + J
    P = np.ascontiguousarray(np.take(tris.reshape(-1, 3), at, axis=0).transpose(0, 2, 1))
    S = np.take(s, at)                                                      # (5, m)
    g = np.take(faces, 3 * rows[sel] + J)
    w, d = P[1::2], P[2::2]                                   # (2, 3, m): edges ab, ac
    sw, sd = S[1::2], S[2::2]
    t = sw / (sw - sd)
    cut = np.where((sd == 0.0)[:, None], d, w + t[:, None] * (d - w))
    gw, gd = g[1::2], g[2::2]
    kk = np.where(sd == 0.0, gd, nv + np.minimum(gw, gd) * nv + np.maximum(gw, gd))
    # Cap orientation: (p_ac, p_ab) where the lone vertex is wet, (p_ab, p_ac) where dry.
    seg = np.empty((m, 2, 3))
    keys = np.empty((m, 2), dtype=np.int64)
    seg[:n1, 0], seg[:n1, 1] = cut[1, :, :n1].T, cut[0, :, :n1].T
    seg[n1:, 0], seg[n1:, 1] = cut[0, :, n1:].T, cut[1, :, n1:].T
    keys[:n1, 0], keys[:n1, 1] = kk[1, :n1], kk[0, :n1]
    keys[n1:, 0], keys[n1:, 1] = kk[0, n1:], kk[1, n1:]
    sign = np.ones(m)
    sign[n1:] = -1.0
    s_range = (float(S.min()), float(S.max())) if m else None
    return (P[0], cut[0], cut[1]), sign, sel, seg, keys, s_range


def lone_tips(tris, s, code, nwet, faces, rows, nv):
    """The lone-vertex tips of the triangles a plane cuts, for "wet = tip or whole − tip".

    As :func:`clip_tips`, from row-major triangles: each cut triangle (one or two wet
    vertices) is rolled cyclically to start at its lone vertex a (the wet one of one, the
    dry one of two), and its tip (a, p_ab, p_ac) is the wet part (sign +1) or what the
    whole triangle loses (sign −1). The cut points are computed from the wet end of each
    edge, as :func:`clip_below` does, and the segments and keys are those of
    :func:`clip_below` bit for bit, in its order (one-wet triangles first).

    Parameters
    ----------
    tris : ndarray, shape (T, 3, 3)
    s : ndarray, shape (T, 3)
        Signed heights of the vertices.
    code, nwet : ndarray, shape (T,)
        From :func:`wet_codes`.
    faces : ndarray of int, shape (F, 3)
        Vertex indices, for the keys; row ``rows[i]`` belongs to ``tris[i]``.
    rows : ndarray of int, shape (T,)
    nv : int

    Returns
    -------
    tip : tuple (a, p_ab, p_ac) of ndarrays, each shape (3, m), component-major
    sign : ndarray, shape (m,)
    sel : ndarray of int, shape (m,)
        The row of ``tris`` each tip comes from.
    seg : ndarray, shape (m, 2, 3)
    keys : ndarray of int, shape (m, 2)
    s_range : (float, float) or None
        The lowest and highest height of the cut triangles' vertices (None without any).
    """
    one = np.flatnonzero(nwet == 1)
    two = np.flatnonzero(nwet == 2)
    n1 = len(one)
    sel = np.concatenate([one, two])
    m = len(sel)
    if m <= SMALL_CUT:
        return _lone_tips_small(tris, s, code, faces, rows, nv, sel, n1)
    # Flat gathers (np.take) of the rolled vertices: row i·3 + roll.
    idx = _ROLL[code[sel]]
    at = (3 * sel)[:, None] + idx
    R = np.ascontiguousarray(np.take(tris.reshape(-1, 3), at, axis=0).transpose(1, 2, 0))
    S = np.take(s, at).T                                                    # (3, m)
    g = np.take(faces, (3 * rows[sel])[:, None] + idx).T                    # (3, m)
    a, b, c = R[0], R[1], R[2]
    sa, sb, sc = S[0], S[1], S[2]
    w1, w2 = slice(0, n1), slice(n1, None)
    pab = np.empty_like(a)
    pac = np.empty_like(a)
    pab[:, w1] = _cut_cm(a[:, w1], b[:, w1], sa[w1], sb[w1])
    pac[:, w1] = _cut_cm(a[:, w1], c[:, w1], sa[w1], sc[w1])
    pab[:, w2] = _cut_cm(b[:, w2], a[:, w2], sb[w2], sa[w2])
    pac[:, w2] = _cut_cm(c[:, w2], a[:, w2], sc[w2], sa[w2])
    # Cap orientation: (p_ac, p_ab) where the lone vertex is wet, (p_ab, p_ac) where dry.
    seg = np.empty((m, 2, 3))
    seg[:n1, 0], seg[:n1, 1] = pac[:, w1].T, pab[:, w1].T
    seg[n1:, 0], seg[n1:, 1] = pab[:, w2].T, pac[:, w2].T
    ga, gb, gc = g[0], g[1], g[2]
    keys = np.empty((m, 2), dtype=np.int64)
    keys[:n1, 0] = edge_keys(ga[w1], gc[w1], sc[w1], nv)
    keys[:n1, 1] = edge_keys(ga[w1], gb[w1], sb[w1], nv)
    keys[n1:, 0] = edge_keys(gb[w2], ga[w2], sa[w2], nv)
    keys[n1:, 1] = edge_keys(gc[w2], ga[w2], sa[w2], nv)
    sign = np.ones(m)
    sign[n1:] = -1.0
    s_range = (float(S.min()), float(S.max())) if m else None
    return (a, pab, pac), sign, sel, seg, keys, s_range
