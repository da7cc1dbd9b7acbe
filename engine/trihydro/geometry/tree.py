"""A bounding-volume tree over triangles, so that a plane touches only what it cuts.

Triangles are put in Morton (Z-curve) order of their centroids, so that every node of an
implicit binary tree over that order is a contiguous range of triangles. With prefix sums
of the packed moments (:mod:`trihydro.geometry.moments`), the moments of all triangles under a node
cost one subtraction. A plane query walks the tree level by level (vectorised over the
frontier): a node whose box lies wholly below the plane adds its range; a node wholly
above is dropped; only the nodes that straddle it are opened. Work per plane is then about
the number of triangles the waterline crosses, not the size of the mesh.
"""
from __future__ import annotations

import numpy as np


def _spread10(v):
    """Spread the low 10 bits of v so that two zero bits sit between each (for Morton codes)."""
    v = v.astype(np.uint64) & np.uint64(0x3FF)
    v = (v | (v << np.uint64(16))) & np.uint64(0x30000FF)
    v = (v | (v << np.uint64(8))) & np.uint64(0x300F00F)
    v = (v | (v << np.uint64(4))) & np.uint64(0x30C30C3)
    v = (v | (v << np.uint64(2))) & np.uint64(0x9249249)
    return v


def morton_codes(points):
    """30-bit Z-order codes of points, shape (T, 3), on a 1024³ grid over their box (uint64)."""
    lo = points.min(axis=0)
    span = float((points.max(axis=0) - lo).max()) or 1.0
    q = np.floor((points - lo) / span * 1023.0).astype(np.int64)
    return (_spread10(q[:, 0]) << np.uint64(2)) | (_spread10(q[:, 1]) << np.uint64(1)) \
        | _spread10(q[:, 2])


def morton_order(points):
    """Permutation that sorts points, shape (T, 3), along a 30-bit Z-order curve."""
    return np.argsort(morton_codes(points), kind="stable")


class TriangleTree:
    """Implicit binary tree of boxes over triangles already in Morton order.

    Parameters
    ----------
    tris : ndarray, shape (T, 3, 3)
        Triangles in tree order (see :func:`morton_order`).
    leaf : int
        Triangles per leaf.
    """

    #: The level the walk starts at (2**START_LEVEL nodes at most): every level costs a
    #: dozen numpy calls whatever its size, and up to a few thousand nodes the arithmetic
    #: is cheaper than a call, so the walk starts deep (measured: 11 is fastest from the
    #: 652-triangle barge, where it is the leaves, to the 116k-triangle DTC).
    START_LEVEL = 11

    def __init__(self, tris, leaf=8):
        T = len(tris)
        self.T = T
        self.leaf = leaf
        nleaf = max(1, -(-T // leaf))
        self.H = int(np.ceil(np.log2(nleaf))) if nleaf > 1 else 0
        npad = 1 << self.H
        # Pairwise minima and maxima of the three corners (several times faster than a
        # reduction over the middle axis; the same values).
        tlo = np.minimum(tris[:, 0], tris[:, 1])
        np.minimum(tlo, tris[:, 2], out=tlo)
        thi = np.maximum(tris[:, 0], tris[:, 1])
        np.maximum(thi, tris[:, 2], out=thi)
        starts = np.arange(nleaf) * leaf
        lo = np.full((npad, 3), np.inf)
        hi = np.full((npad, 3), -np.inf)
        lo[:nleaf] = np.minimum.reduceat(tlo, starts, axis=0)
        hi[:nleaf] = np.maximum.reduceat(thi, starts, axis=0)
        los, his = [lo], [hi]
        for _ in range(self.H):
            lo = np.minimum(lo[0::2], lo[1::2])
            hi = np.maximum(hi[0::2], hi[1::2])
            los.append(lo)
            his.append(hi)
        los.reverse()
        his.reverse()
        # Per level, one (n, 7) table [centre, half size, empty] so that a query gathers
        # one row per node and gets c·k and h·|k| from one matrix product; an empty
        # padding box gets a huge c·k, so that it is dropped, never opened.
        self.box = []
        for a, b in zip(los, his):
            e = ~np.isfinite(a[:, 0])
            a, b = a.copy(), b.copy()
            a[e] = 0.0
            b[e] = 0.0
            self.box.append(np.concatenate([0.5 * (a + b), 0.5 * (b - a), e[:, None]], axis=1))
        # max |coordinate| from the boxes (no (T, 3, 3) temporary of |tris|).
        scale = max(float(-tlo.min()), float(thi.max()), 0.0) if T else 1.0
        self.eps = 1e-12 * max(scale, 1.0)
        # The walk starts at this level with all its nodes (fewer, larger levels).
        self.start = min(self.H, self.START_LEVEL)
        self.start_nodes = np.nonzero(self.box[self.start][:, 6] == 0.0)[0]

    def _range(self, level, nodes):
        """Triangle index ranges [start, end) of nodes at a level."""
        width = self.leaf << (self.H - level)
        start = nodes * width
        return np.minimum(start, self.T), np.minimum(start + width, self.T)

    def query(self, point, normal):
        """Split the triangles by a plane.

        Parameters
        ----------
        point, normal : ndarray, shape (3,)

        Returns
        -------
        starts, ends : ndarray of int
            Ranges of triangles whose every vertex is strictly below the plane.
        candidates : ndarray of int
            The other triangles near the plane: each may be wet, cut or dry.
        """
        p = np.asarray(point, float)
        k = np.asarray(normal, float)
        # (c·k − p·k, h·|k|) of a node from its row [c, h, empty] of the level's table.
        M = np.zeros((7, 2))
        M[:3, 0] = k
        M[3:6, 1] = np.abs(k)
        M[6, 0] = 1e300
        pk = float(p @ k)
        eps = self.eps
        frontier = self.start_nodes
        starts, ends = [], []
        cand = np.zeros(0, dtype=np.int64)
        for level in range(self.start, self.H + 1):
            sr = self.box[level][frontier] @ M
            sc = sr[:, 0] - pk
            r = sr[:, 1]
            below = sc + r < -eps
            near = ~below & (sc - r <= eps)
            if below.any():
                s, e = self._range(level, frontier[below])
                starts.append(s)
                ends.append(e)
            opened = frontier[near]
            if level == self.H:
                s, e = self._range(level, opened)
                cand = ranges_to_indices(s, e)
            elif len(opened):
                frontier = np.empty(2 * len(opened), dtype=np.int64)
                frontier[0::2] = 2 * opened
                frontier[1::2] = 2 * opened + 1
            if not len(opened):
                break
        s = np.concatenate(starts) if starts else np.zeros(0, dtype=np.int64)
        e = np.concatenate(ends) if ends else np.zeros(0, dtype=np.int64)
        return s, e, cand


def ranges_to_indices(starts, ends):
    """Concatenate arange(s, e) for all ranges, vectorised."""
    n = ends - starts
    keep = n > 0
    starts, n = starts[keep], n[keep]
    if not len(n):
        return np.zeros(0, dtype=np.int64)
    total = int(n.sum())
    offs = np.repeat(starts - np.concatenate([[0], np.cumsum(n)[:-1]]), n)
    return np.arange(total, dtype=np.int64) + offs
