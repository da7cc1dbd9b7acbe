"""Mesh topology, vectorised: welding, edges, connected components, winding, shells, volume.

One implementation serves every caller (the body model, the NURBS sampler, the loaders).
Everything is numpy only (no scipy): sorting does the grouping, and connected components
come from union-find by hooking and pointer jumping, each round a few whole-array
operations. A 1M-triangle mesh is checked in well under a second.

Conventions: faces are (T, 3) vertex indices, counter-clockwise seen from outside; the
half-edge ``h = k T + f`` is edge k (vertex k to vertex k+1) of face f.
"""
from __future__ import annotations

import math

import numpy as np

_M1 = np.uint64(0x9E3779B97F4A7C15)
_M2 = np.uint64(0xC2B2AE3D27D4EB4F)
_M3 = np.uint64(0x165667B19E3779F9)


# ---------------------------------------------------------------------------------------
# Grouping equal rows


def _hash_cols(cols):
    """A 64-bit mix of k uint64 columns, shape (n,).

    Each column has its high half folded onto its low half (so that a sign bit, as in
    ±y of a symmetric hull, reaches the low bits), then is multiplied by an odd constant,
    which carries every bit into the high bits that :func:`group_rows` keeps.
    """
    mult = (_M1, _M2, _M3)
    h = np.zeros(len(cols[0]), np.uint64)
    tmp = np.empty_like(h)
    for i, c in enumerate(cols):
        np.right_shift(c, np.uint64(32), out=tmp)
        tmp ^= c
        tmp *= mult[i % 3]
        if i:
            h ^= h >> np.uint64(29)
        h += tmp
    return h


def _row_breaks(srt):
    """Where row i + 1 differs from row i, shape (n − 1,): ``(srt[1:] != srt[:-1]).any(1)``,
    column by column (several times faster than the reduction over a short axis)."""
    diff = srt[1:, 0] != srt[:-1, 0]
    for i in range(1, srt.shape[1]):
        diff |= srt[1:, i] != srt[:-1, i]
    return diff


def group_rows(rows, need_gid=True):
    """Group equal rows of an integer array.

    Rows are sorted by a key packed with the row index into one uint64, so the work is one
    fast ``np.sort`` of n integers. A single column that fits is its own exact key;
    otherwise the key is a hash, and neighbours in the sorted order are then compared, so
    the result is exact whatever the hash does.

    Parameters
    ----------
    rows : ndarray, shape (n,) or (n, k), non-negative integers (or uint64 bit patterns)

    Returns
    -------
    order : ndarray of int64, shape (n,)
        Row indices, equal rows next to each other, each group's in increasing order (the
        index is the low part of the sort key; runs sorted again exactly keep it), so a
        group's first row is ``order[starts[g]]``.
    starts : ndarray of int64, shape (G + 1,)
        Group g is ``order[starts[g]:starts[g + 1]]``.
    gid : ndarray of int64, shape (n,)
        Group of each row.
    """
    rows = np.asarray(rows)
    if rows.ndim == 1:
        rows = rows[:, None]
    if rows.dtype != np.uint64:
        rows = rows.astype(np.int64, copy=False).view(np.uint64)
    n = len(rows)
    if n == 0:
        z = np.zeros(0, np.int64)
        return z, np.zeros(1, np.int64), z
    b = np.uint64(max(1, int(n - 1).bit_length()))
    exact = rows.shape[1] == 1 and int(rows[:, 0].max()) < (1 << (64 - int(b)))
    if exact:
        packed = rows[:, 0] << b
    else:
        packed = _hash_cols([rows[:, i] for i in range(rows.shape[1])])
        packed >>= b
        packed <<= b
    packed |= np.arange(n, dtype=np.uint64)
    packed.sort()
    order = (packed & np.uint64((1 << int(b)) - 1)).view(np.int64)
    packed >>= b
    brk = packed[1:] != packed[:-1]
    del packed
    if not exact:
        # Neighbours that share a truncated hash but differ: sort each such run exactly.
        # np.take: a row gather two to four times faster than rows[order].
        srt = np.take(rows, order, axis=0)
        diff = _row_breaks(srt)
        diff &= ~brk
        if diff.any():
            run = np.concatenate([[0], np.cumsum(brk)])
            bad_runs = np.unique(run[1:][diff])
            pos = np.nonzero(np.isin(run, bad_runs))[0]
            sub = order[pos]
            o = np.lexsort([rows[sub, i] for i in range(rows.shape[1])[::-1]] + [run[pos]])
            order[pos] = sub[o]
            srt = np.take(rows, order, axis=0)
            diff = _row_breaks(srt)
        brk |= diff
    cut = np.flatnonzero(brk)
    starts = np.empty(len(cut) + 2, np.int64)
    starts[0] = 0
    starts[1:-1] = cut + 1
    starts[-1] = n
    if not need_gid:
        return order, starts, None
    g = np.zeros(n, np.int64)
    g[cut + 1] = 1
    np.cumsum(g, out=g)
    gid = np.empty(n, np.int64)
    gid[order] = g
    return order, starts, gid


def _float_bits(a):
    """Bit patterns of floats as uint64, with −0.0 made +0.0 (so that they weld)."""
    a = np.ascontiguousarray(a, dtype=np.float64) + 0.0
    return a.view(np.uint64)


# ---------------------------------------------------------------------------------------
# Welding


def weld(vertices, faces, tol=None, offset=0.0):
    """Merge duplicate vertices.

    Parameters
    ----------
    vertices : ndarray, shape (N, 3)
    faces : ndarray of int, shape (T, 3)
    tol : float, optional
        Merge vertices closer than about ``tol`` (coordinates rounded to a grid of
        ``tol``, so two points a hair either side of a grid line may stay apart). Default:
        exact (bitwise-equal coordinates; −0.0 equals 0.0).
    offset : float
        Shift of the rounding grid, in cells (a second pass with 0.5 catches the pairs that
        the first split across a grid line).

    Returns
    -------
    vertices : ndarray, shape (M, 3)
        The unique vertices, in order of first use.
    faces : ndarray of int64, shape (T, 3)
    merged : int
        N − M.
    """
    v = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(v) == 0:
        return v, f, 0
    if tol:
        rows = np.round(v / float(tol) + offset).astype(np.int64).view(np.uint64)
    else:
        rows = _float_bits(v)
    order, starts, gid = group_rows(rows)
    G = len(starts) - 1
    if G == len(v):
        return v, f, 0
    # Renumber groups by first occurrence, so the welded mesh keeps the file's order.
    first = order[starts[:-1]]
    rank = np.empty(G, np.int64)
    rank[np.argsort(first, kind="stable")] = np.arange(G)
    new = rank[gid]
    out = v[np.sort(first)]
    return out, new[f], len(v) - G


def weld_close(vertices, faces, tol):
    """Merge vertices closer than about ``tol`` (two rounding grids, half a cell apart).

    Returns (vertices, faces, merged) as :func:`weld`; faces that collapse are kept (the
    caller drops degenerate triangles).
    """
    v, f, m1 = weld(vertices, faces, tol)
    v, f, m2 = weld(v, f, tol, offset=0.5)
    return v, f, m1 + m2


def weld_gap(vertices, faces, tol):
    """What a weld within ``tol`` would do to a mesh's open edges, without doing it.

    Returns
    -------
    closed : int
        Open edges less after the weld (0 when it merges nothing or closes nothing).
    gap : float
        The largest distance between a vertex of the faces and the one it would be merged
        with (a distance between two of the mesh's vertices).
    """
    f = np.asarray(faces, dtype=np.int64)
    v2, f2, merged = weld_close(vertices, f, tol)
    if not merged:
        return 0, 0.0
    ok = (f2[:, 0] != f2[:, 1]) & (f2[:, 1] != f2[:, 2]) & (f2[:, 0] != f2[:, 2])
    before = int((Edges(f, len(vertices)).count == 1).sum())
    after = int((Edges(f2[ok], len(v2)).count == 1).sum())
    d = np.sqrt(((np.asarray(vertices)[f] - v2[f2]) ** 2).sum(axis=2)).max()
    return max(before - after, 0), float(d)


def compact(vertices, faces):
    """Drop vertices that no face uses; returns (vertices, faces)."""
    f = np.asarray(faces, dtype=np.int64)
    used = np.zeros(len(vertices), bool)
    used[f.reshape(-1)] = True
    if used.all():
        return vertices, f
    new = np.cumsum(used) - 1
    return vertices[used], new[f]


# ---------------------------------------------------------------------------------------
# Edges


class Edges:
    """The undirected edges of a triangle mesh, from one sort of its 3T half-edges.

    Attributes
    ----------
    edges : ndarray of int64, shape (E, 2)
        Vertex pairs (i < j).
    count : ndarray of int64, shape (E,)
        Faces using each edge: 1 = open, 2 = manifold, > 2 = non-manifold.
    same : ndarray of int64, shape (E,)
        Uses i -> j minus uses j -> i: 0 where the faces wind consistently.
    pair_faces : ndarray of int64, shape (P, 2)
        The two faces across each manifold edge.
    pair_same : ndarray of bool, shape (P,)
        True where the two faces run that edge in the same direction (one must flip).
    pair_edge : ndarray of int64, shape (P,)
        Edge index of each pair.
    """

    def __init__(self, faces, nv=None):
        f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        T = len(f)
        nv = int(f.max()) + 1 if nv is None and T else int(nv or 0)
        a = np.concatenate([f[:, 0], f[:, 1], f[:, 2]])      # half-edge h = k T + face
        b = np.concatenate([f[:, 1], f[:, 2], f[:, 0]])
        lo = np.minimum(a, b)
        hi = np.maximum(a, b, out=b)
        if nv < (1 << 31):
            key = lo * max(nv, 1)
            key += hi
            order, starts, _ = group_rows(key, need_gid=False)
            del key
        else:
            order, starts, _ = group_rows(np.stack([lo, hi], axis=1), need_gid=False)
        first = order[starts[:-1]]
        self.nv = nv
        self.T = T
        self.edges = np.stack([lo[first], hi[first]], axis=1)
        self.count = np.diff(starts)
        self._fwd = None if not T else (a == lo)
        self._order = order
        self._starts = starts
        m2 = np.nonzero(self.count == 2)[0]
        h1 = order[starts[m2]]
        h2 = order[starts[m2] + 1]
        self.pair_faces = np.stack([h1 % T, h2 % T], axis=1) if T else np.zeros((0, 2), np.int64)
        self.pair_same = a[h1] == a[h2]
        self.pair_edge = m2
        self.open_faces = order[starts[:-1][self.count == 1]] % max(T, 1)

    @property
    def same(self):
        if self._fwd is None:
            return np.zeros(len(self.count), np.int64)
        fwd = self._fwd[self._order].astype(np.int64) * 2 - 1
        return np.add.reduceat(fwd, self._starts[:-1])

    def edge_faces(self, which):
        """Faces using each of the edges ``which`` (list of arrays)."""
        return [self._order[self._starts[e]:self._starts[e + 1]] % self.T for e in which]

    def loose_edges(self, faces, shell):
        """Non-manifold edges that are not just closed shells meeting along an edge.

        Where two closed shells share an edge (two cubes touching along it), each uses it
        twice, once each way, and every integral is right. The edge is loose when some
        shell uses it once, more than twice, or twice the same way (a fin, a T-junction).

        Parameters
        ----------
        faces : ndarray of int, shape (T, 3)
            The faces as oriented (after :func:`orient`).
        shell : ndarray of int, shape (T,)

        Returns
        -------
        ndarray of int64: indices into ``edges`` (count > 2 only)
        """
        nm = np.nonzero(self.count > 2)[0]
        if not len(nm):
            return nm
        o, s, T = self._order, self._starts, self.T
        h = o[_ranges(s[nm], s[nm + 1])]
        edge = np.repeat(np.arange(len(nm)), self.count[nm])
        face = h % T
        k = h // T
        f = np.asarray(faces, np.int64)
        fwd = np.where(f[face, k] < f[face, (k + 1) % 3], 1, -1)
        order, starts, gid = group_rows(np.stack([edge, shell[face]], axis=1))
        uses = np.diff(starts)
        net = np.add.reduceat(fwd[order], starts[:-1])
        bad_group = (uses != 2) | (net != 0)
        bad_edge = np.zeros(len(nm), bool)
        bad_edge[edge[order[starts[:-1]]][bad_group]] = True
        return nm[bad_edge]

    def neighbours(self):
        """Pairs of faces that share an edge (any edge used twice or more), shape (P, 2).

        Faces around a non-manifold edge are chained, which connects them all.
        """
        o, s = self._order, self._starts
        same_edge = np.ones(len(o) - 1, bool)
        same_edge[s[1:-1] - 1] = False
        i = np.nonzero(same_edge)[0]
        return np.stack([o[i] % self.T, o[i + 1] % self.T], axis=1)


def mesh_edges(faces):
    """Edge use counts of a triangle mesh.

    Parameters
    ----------
    faces : ndarray of int, shape (T, 3)

    Returns
    -------
    edges : ndarray of int, shape (E, 2)
        Undirected edges (i < j).
    count : ndarray of int, shape (E,)
        Faces using each edge (1 = open edge, > 2 = non-manifold).
    same_dir : ndarray of int, shape (E,)
        Uses in the direction i -> j minus uses j -> i; 0 where two faces wind consistently.
    """
    e = Edges(faces)
    return e.edges, e.count, e.same


# ---------------------------------------------------------------------------------------
# Connected components (union-find by hooking and pointer jumping)


def _compress(code):
    """Pointer jumping on packed (parent << 1 | parity) until every node points at a root.

    ``code`` may be int32 or int64; the constants are Python ints, which keep its type.
    """
    while True:
        p = code >> 1
        up = code[p]
        if np.array_equal(up >> 1, p):
            return code
        code = (up & -2) | ((code ^ up) & 1)


def connected_components(n, pairs, parity=None):
    """Connected components of a graph, optionally with a parity on each edge.

    Each round hooks the larger of the two roots of every edge that still joins two trees
    under the smaller (so parents only point down: no cycles), then jumps pointers until
    every node points at its root, and drops the edges inside a tree. With ``parity``, a
    node's parity relative to its root is kept along (the winding repair: parity 1 across
    an edge means the two faces differ in orientation).

    Parameters
    ----------
    n : int
        Number of nodes.
    pairs : ndarray of int, shape (P, 2)
    parity : ndarray of bool, shape (P,), optional

    Returns
    -------
    labels : ndarray of int64, shape (n,)
        Component of each node, numbered by each component's lowest node.
    flip : ndarray of bool, shape (n,)
        Parity of each node relative to its component's lowest node (only with ``parity``).
    conflict : ndarray of int64
        Edges whose parity contradicts the others (a non-orientable loop); only with
        ``parity``.
    """
    # Codes (node << 1 | parity) in int32 below 2^30 nodes: every gather and pointer jump
    # moves half the bytes of int64 (the same labels).
    dt = np.int32 if n < (1 << 30) else np.int64
    pairs = np.asarray(pairs).reshape(-1, 2).astype(dt)
    code = np.arange(n, dtype=dt) << 1
    u, v = pairs[:, 0], pairs[:, 1]
    w = (np.zeros(len(u), dt) if parity is None
         else np.asarray(parity).reshape(-1).astype(dt))
    eid = np.arange(len(u))
    conflicts = []
    while len(u):
        cu, cv = code[u], code[v]
        ru, rv = cu >> 1, cv >> 1
        rel = (cu ^ cv ^ w) & 1                       # parity needed between the roots
        inside = ru == rv
        if parity is not None and inside.any():
            bad = inside & (rel != 0)
            if bad.any():
                conflicts.append(eid[bad])
        keep = ~inside
        u, v, w, eid = u[keep], v[keep], w[keep], eid[keep]
        if not len(u):
            break
        ru, rv, rel = ru[keep], rv[keep], rel[keep]
        lo = np.minimum(ru, rv)
        hi = np.maximum(ru, rv)
        code[hi] = (lo << 1) | rel                    # one winner per root: parent and parity together
        code = _compress(code)
    root = code >> 1
    is_root = root == np.arange(n)
    labels = (np.cumsum(is_root) - 1)[root]
    if parity is None:
        return labels
    conflict = np.concatenate(conflicts) if conflicts else np.zeros(0, np.int64)
    return labels, (code & 1).astype(bool), conflict


# ---------------------------------------------------------------------------------------
# Volume, winding and shells


def _corner_columns(vertices, faces, origin=None):
    """x, y, z of each face's three corners as nine contiguous (T,) arrays (about
    ``origin``): column gathers are cheaper than the (T, 3, 3) array and its strided
    slices."""
    v = np.asarray(vertices, float)
    f = np.asarray(faces, np.int64)
    out = []
    for k in range(3):
        c = v[:, k] if origin is None else v[:, k] - float(origin[k])
        c = np.ascontiguousarray(c)
        out.append([c[f[:, 0]], c[f[:, 1]], c[f[:, 2]]])
    return out


def face_normals(vertices, faces):
    """(r1 − r0) × (r2 − r0) of each face (twice its area times its unit normal), (T, 3)."""
    (x0, x1, x2), (y0, y1, y2), (z0, z1, z2) = _corner_columns(vertices, faces)
    x1 -= x0
    x2 -= x0
    y1 -= y0
    y2 -= y0
    z1 -= z0
    z2 -= z0
    n = np.empty((len(x0), 3))
    n[:, 0] = y1 * z2 - z1 * y2
    n[:, 1] = z1 * x2 - x1 * z2
    n[:, 2] = x1 * y2 - y1 * x2
    return n


def face_volumes(vertices, faces, origin=None):
    """Each face's share r0 · (r1 × r2) / 6 of the signed volume about ``origin``, shape (T,)."""
    (ax, bx, cx), (ay, by, cy), (az, bz, cz) = _corner_columns(vertices, faces, origin)
    return (ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz)
            + az * (bx * cy - by * cx)) / 6.0


def signed_volume(vertices, faces, origin=None):
    """Signed volume Σ r0 · (r1 × r2) / 6 of a triangle mesh about ``origin``.

    Positive for a closed mesh with outward normals (and then independent of the origin).
    For a mesh open at the top, taking the origin on the top of its bounding box makes the
    missing lid's share small.
    """
    if len(faces) == 0:
        return 0.0
    return float(face_volumes(vertices, faces, origin).sum())


def face_areas(vertices, faces):
    """Triangle areas ½ |(r1 − r0) × (r2 − r0)|, shape (T,)."""
    n = face_normals(vertices, faces)
    return 0.5 * np.sqrt(n[:, 0] ** 2 + n[:, 1] ** 2 + n[:, 2] ** 2)


def orient(faces, edges=None):
    """Consistent winding and the shells of a triangle mesh, without a walk in Python.

    Faces joined by manifold edges (used by exactly two faces) form a shell; within a shell
    each face gets the parity that makes every shared edge run once each way (union-find
    with parity). The larger side of each shell keeps its winding, so that one face given
    the wrong way round is the one flipped (on a tie, the side of the shell's first face).

    Parameters
    ----------
    faces : ndarray of int, shape (T, 3)
    edges : Edges, optional

    Returns
    -------
    faces : ndarray of int64, shape (T, 3)
        Consistently wound (the majority of each shell keeps its winding).
    shell : ndarray of int64, shape (T,)
        Shell of each face, numbered by first face.
    flipped : int
        Triangles flipped.
    conflict : ndarray of int64
        Manifold edges (indices into ``edges.edges``) whose faces cannot agree: the shell is
        not orientable (a Möbius strip, or a fold).
    """
    f = np.asarray(faces, dtype=np.int64)
    e = edges if edges is not None else Edges(f)
    shell, flip, bad = connected_components(len(f), e.pair_faces, e.pair_same)
    if flip.any():
        size = np.bincount(shell)
        flip ^= (2 * np.bincount(shell, weights=flip, minlength=len(size)) > size)[shell]
    out = f.copy()
    if flip.any():
        out[flip] = out[flip][:, ::-1]
    return out, shell, int(flip.sum()), e.pair_edge[bad]


def winding_numbers(points, tris, chunk=4_000_000, return_on=False):
    """Generalised winding numbers of points with respect to a closed triangle mesh.

    w(p) = Σ Ω_t(p) / 4π with the solid angle of each triangle (Van Oosterom & Strackee):
    tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|), a, b, c the
    vertices relative to p. w = 1 inside an outward closed shell, −1 inside an inward one,
    0 outside, ½ on the surface.

    Parameters
    ----------
    points : ndarray, shape (P, 3)
    tris : ndarray, shape (T, 3, 3)

    return_on : bool
        Also say which points lie on a triangle (within 1e-9 of its size): there the sum is
        not defined (the solid angle of that triangle jumps by 4π across it).

    Returns
    -------
    w : ndarray, shape (P,)
    on : ndarray of bool, shape (P,)
        Only with ``return_on``.
    """
    p = np.asarray(points, float).reshape(-1, 3)
    t = np.asarray(tris, float).reshape(-1, 3, 3)
    out = np.zeros(len(p))
    on = np.zeros(len(p), bool)
    if not len(t) or not len(p):
        return (out, on) if return_on else out
    step = max(1, chunk // len(t))
    for s in range(0, len(p), step):
        q = p[s:s + step, None, None, :]
        r = t[None] - q                                          # (P, T, 3, 3)
        a, b, c = r[:, :, 0], r[:, :, 1], r[:, :, 2]
        la = np.sqrt((a * a).sum(-1))
        lb = np.sqrt((b * b).sum(-1))
        lc = np.sqrt((c * c).sum(-1))
        num = (a * np.cross(b, c)).sum(-1)
        den = (la * lb * lc + (a * b).sum(-1) * lc + (a * c).sum(-1) * lb
               + (b * c).sum(-1) * la)
        out[s:s + step] = 2.0 * np.arctan2(num, den).sum(axis=1)
        if return_on:
            # In the plane of a triangle and inside it: num ~ 0 with den <= 0.
            on[s:s + step] = ((np.abs(num) <= 1e-9 * la * lb * lc) & (den <= 0)).any(axis=1)
    out /= 4.0 * math.pi
    return (out, on) if return_on else out


def coincident_faces(faces):
    """Groups of faces on the same three vertices.

    Returns
    -------
    groups : list of (ndarray of face indices, ndarray of bool "same winding as the first")
        Only groups of two or more faces.
    """
    f = np.asarray(faces, dtype=np.int64)
    none = np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, bool)
    s = np.sort(f, axis=1)
    if len(f) and 0 <= int(s[:, 0].min()) and int(s[:, 2].max()) < (1 << 21):
        # The sorted triple packed exactly into one integer: most meshes have no two
        # faces alike, which one sort of those keys shows without the grouping.
        key = (s[:, 0] << 42) | (s[:, 1] << 21) | s[:, 2]
        key.sort()
        if not (key[1:] == key[:-1]).any():
            return none
    order, starts, _ = group_rows(s, need_gid=False)
    size = np.diff(starts)
    multi = np.nonzero(size > 1)[0]
    if not len(multi):
        return none
    # Orientation: an even rotation of the sorted triple keeps the winding.
    even = _is_even(f, s)
    idx = np.concatenate([order[starts[g]:starts[g + 1]] for g in multi]) \
        if len(multi) < 64 else order[_ranges(starts[multi], starts[multi + 1])]
    grp = np.repeat(np.arange(len(multi)), size[multi])
    return idx, grp, even[idx]


def _is_even(f, s):
    """True where face f is an even permutation (a rotation) of its sorted triple s."""
    return ((f[:, 0] == s[:, 0]) & (f[:, 1] == s[:, 1])) | \
           ((f[:, 1] == s[:, 0]) & (f[:, 2] == s[:, 1])) | \
           ((f[:, 2] == s[:, 0]) & (f[:, 0] == s[:, 1]))


def _ranges(lo, hi):
    """Concatenated aranges lo[i]..hi[i]."""
    n = hi - lo
    out = np.repeat(hi - np.cumsum(n), n) + np.arange(int(n.sum()))
    return out


def remove_coincident(faces):
    """Drop repeated faces and pairs of coincident faces of opposite winding.

    For faces on the same three vertices, with n₊ of one winding and n₋ of the other, the
    signed integrals see n₊ − n₋ copies: one face is kept when that is not 0 (in the
    winding that wins), none when it is 0.

    Returns
    -------
    keep : ndarray of bool, shape (T,)
    duplicates : int
        Faces dropped as repeats of a face with the same winding.
    opposite_pairs : int
        Pairs of opposite faces dropped (zero-thickness fins, inner walls, shells given
        twice with opposite normals).
    """
    f = np.asarray(faces, dtype=np.int64)
    keep = np.ones(len(f), bool)
    idx, grp, even = coincident_faces(f)
    if not len(idx):
        return keep, 0, 0
    G = int(grp.max()) + 1
    npos = np.bincount(grp, weights=even, minlength=G).astype(np.int64)
    nall = np.bincount(grp, minlength=G)
    nneg = nall - npos
    net = npos - nneg
    keep[idx] = False
    # Keep the first face of the winning winding in each group.
    win_even = net > 0
    cand = (even == win_even[grp]) & (net[grp] != 0)
    sel = np.nonzero(cand)[0]
    first = np.unique(grp[sel], return_index=True)[1]
    keep[idx[sel[first]]] = True
    pairs = np.minimum(npos, nneg)
    dups = nall - 2 * pairs - (net != 0)
    return keep, int(dups.sum()), int(pairs.sum())


# ---------------------------------------------------------------------------------------
# Overlapping shells


def shell_boxes(vertices, faces, shell, S=None):
    """Bounding box of each shell: lo (S, 3), hi (S, 3)."""
    S = int(shell.max()) + 1 if S is None else S
    r = np.asarray(vertices)[faces]
    lo = np.full((S, 3), np.inf)
    hi = np.full((S, 3), -np.inf)
    np.minimum.at(lo, shell, r.min(axis=1))
    np.maximum.at(hi, shell, r.max(axis=1))
    return lo, hi


def overlapping_shells(vertices, faces, shell, pairs, max_work=20_000_000):
    """Vertices of one closed shell strictly inside another, for candidate shell pairs.

    For each pair (a, b), the vertices of a inside b's box are tested by their winding
    number with respect to b (|w| > 0.75: strictly inside, not on the surface, so shells that
    touch do not count), and the other way round. Above ``max_work`` point-triangle pairs the
    vertices are sampled evenly (``sampled`` says so): a clear overlap is still found.

    Parameters
    ----------
    vertices : ndarray, shape (N, 3)
    faces : ndarray of int, shape (T, 3)
    shell : ndarray of int, shape (T,)
    pairs : iterable of (a, b)

    Returns
    -------
    list of (a, b, inside, sampled)
        ``inside``: vertex indices of a strictly inside b (or of b inside a, then the pair
        is given as (b, a)); only pairs with some.
    """
    v = np.asarray(vertices, float)
    f = np.asarray(faces, np.int64)
    out = []
    S = int(shell.max()) + 1
    lo, hi = shell_boxes(v, f, shell, S)
    for a, b in pairs:
        for x, y in ((a, b), (b, a)):
            ids = np.unique(f[shell == x])
            p = v[ids]
            box = np.all((p > lo[y]) & (p < hi[y]), axis=1)
            ids = ids[box]
            if not len(ids):
                continue
            tris = v[f[shell == y]]
            sampled = len(ids) * len(tris) > max_work
            if sampled:
                k = max(1, int(max_work // len(tris)))
                ids = ids[np.linspace(0, len(ids) - 1, k).astype(np.int64)]
            w, on = winding_numbers(v[ids], tris, return_on=True)
            inside = ids[(np.abs(w) > 0.75) & ~on]
            if len(inside):
                out.append((int(x), int(y), inside, sampled))
    return out
