"""Exact surface moments of triangles, the building block of every hydrostatic integral.

For a flat triangle r0, r1, r2 with area A and unit outward normal n, the linear shape
functions give ∫ φi φj dA = A(1 + δij)/12, hence exactly

    ∫ n dA           = A n
    ∫ r_a n_c dA     = A r̄_a n_c
    ∫ r_a r_b n_c dA = (A/12) (Σ_i r_ia r_ib + 9 r̄_a r̄_b) n_c

with r̄ the centroid. Any integral the method needs is one of these once the plane's
offset and frame are applied (see :func:`to_plane_batch`): the depth h = −(r − p)·k is linear in
r, so ∫ h n dA, ∫ h r dA, ∫ h² dA and ∫ f(x′, y′) n_z′ dA for f of degree ≤ 2 are all
linear combinations of the moments. Moments add, so a set of triangles is summarised by
31 numbers, and prefix sums over sorted triangles give any fully-wet subset at once
(:func:`moment_prefix`, a chunk at a time; :func:`prefix_rows` from every k-th row of
them, bit for bit the same).

Packed layout, shape (..., 31): ``[A, m0 (3), m1 (3×3, a-major), m2 (6 pairs ab × 3 c)]``,
with pairs ab in the order (00, 11, 22, 01, 02, 12).

Contracted with one direction k (the normal of a free surface, say), the moments a
volume and a waterplane need are 10 numbers, ``[∫ n·k, ∫ r_a n·k (3), ∫ r_a r_b n·k (6
pairs)]``: :func:`contraction` maps the packed moments to them, :func:`moments_k_cm`
gives them for triangles directly (a third of the work), and :func:`k_moments_in_frame`
rotates them into the plane's frame. The tank kernel runs on these.
"""
from __future__ import annotations

import numpy as np

NCOL = 31
_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
_PA = np.array([p[0] for p in _PAIRS])
_PB = np.array([p[1] for p in _PAIRS])
#: Columns of the moments contracted with a direction (see :func:`contraction`).
NCOL_K = 10
#: (a, b) -> the index of the pair ab in the packed order.
PAIR_INDEX = np.array([[0, 3, 4], [3, 1, 5], [4, 5, 2]])


def triangle_moments(tris, origin=None):
    """Packed moments of each triangle.

    Parameters
    ----------
    tris : ndarray, shape (T, 3, 3)
        Vertices (counter-clockwise seen from outside, so that the normal points out).
    origin : array_like, shape (3,), optional
        Positions are taken relative to this point (for round-off on far-away models).

    Returns
    -------
    ndarray, shape (T, 31)
        Columns ``A, ∫n_c, ∫r_a n_c, ∫r_a r_b n_c`` as in the module docstring
        (a transposed view of column-major storage: sums over axis 0 are fast).
    """
    r = np.asarray(tris, float)
    if origin is not None:
        r = r - np.asarray(origin, float)
    # Component-major storage: every operation runs on contiguous length-T rows.
    R = np.ascontiguousarray(r.transpose(1, 2, 0))               # (vertex, coord, T)
    return moments_cm(R[0], R[1], R[2]).T


def moments_cm(r0, r1, r2, out=None):
    """:func:`triangle_moments` on component-major vertices.

    Parameters
    ----------
    r0, r1, r2 : ndarray, shape (3, T)
        The three vertices' coordinates, relative to the chosen origin.
    out : ndarray, shape (31, T), optional
        Where to write them (each row contiguous).

    Returns
    -------
    ndarray, shape (31, T)
    """
    T = r0.shape[1]
    if out is None:
        out = np.empty((NCOL, T))
    if T <= SMALL:
        return _moments_cm_small(r0, r1, r2, out)
    u = r1 - r0
    v = r2 - r0
    h = out[1:4]                                                  # A·n = ½ u × v
    np.multiply(u[1], v[2], out=h[0])
    h[0] -= u[2] * v[1]
    np.multiply(u[2], v[0], out=h[1])
    h[1] -= u[0] * v[2]
    np.multiply(u[0], v[1], out=h[2])
    h[2] -= u[1] * v[0]
    h *= 0.5
    np.sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2], out=out[0])
    c = (r0 + r1 + r2) / 3.0
    for a in range(3):
        np.multiply(c[a], h, out=out[4 + 3 * a:7 + 3 * a])
    # Q_ab = (Σ_i r_ia r_ib + 9 c_a c_b)/12 for the 6 symmetric pairs.
    for i, (a, b) in enumerate(_PAIRS):
        q = (r0[a] * r0[b] + r1[a] * r1[b] + r2[a] * r2[b] + 9.0 * c[a] * c[b]) / 12.0
        np.multiply(q, h, out=out[13 + 3 * i:16 + 3 * i])
    return out


#: Up to this many triangles, :func:`moments_cm` works on whole (3, T) and (6, T) blocks:
#: fewer numpy calls, which cost more than the arithmetic on a few triangles; above it,
#: row by row (no temporaries of several rows). The same operations in the same order,
#: so the same bits either way.
SMALL = 512


def _moments_cm_small(r0, r1, r2, out):
    """:func:`moments_cm` in a few block operations (for T <= :data:`SMALL`)."""
    T = r0.shape[1]
    u = r1 - r0
    v = r2 - r0
    h = out[1:4]                                                  # A·n = ½ u × v
    h[0] = u[1] * v[2] - u[2] * v[1]
    h[1] = u[2] * v[0] - u[0] * v[2]
    h[2] = u[0] * v[1] - u[1] * v[0]
    h *= 0.5
    np.sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2], out=out[0])
    c = (r0 + r1 + r2) / 3.0
    out[4:13] = (c[:, None] * h[None]).reshape(9, T)
    q = (r0[_PA] * r0[_PB] + r1[_PA] * r1[_PB] + r2[_PA] * r2[_PB]
         + 9.0 * c[_PA] * c[_PB]) / 12.0                          # (6, T)
    out[13:31] = (q[:, None] * h[None]).reshape(18, T)
    return out


def unpack_batch(m):
    """Split packed moments, shape (D, 31), into A (D,), m0 (D, 3), m1 (D, 3, 3) and
    m2 (D, 3, 3, 3) (m2 symmetric in its first two indices)."""
    m = np.asarray(m, float).reshape(-1, NCOL)
    D = len(m)
    m2 = np.empty((D, 3, 3, 3))
    q = m[:, 13:31].reshape(D, 6, 3)
    for i, (a, b) in enumerate(_PAIRS):
        m2[:, a, b] = q[:, i]
        m2[:, b, a] = q[:, i]
    return m[:, 0].copy(), m[:, 1:4].copy(), m[:, 4:13].reshape(D, 3, 3).copy(), m2


def to_plane_batch(m, origin, points, frames):
    """Moments in each plane's frame, relative to a point of the plane, for D planes.

    With d = p − origin, positions r′ = r − p and the rotation Q (rows e1, e2, k):

        m1′_ac  = m1_ac − d_a m0_c
        m2′_abc = m2_abc − d_a m1_bc − d_b m1_ac + d_a d_b m0_c

    then every index is rotated by Q, so index 2 is the coordinate z′ along k.

    Parameters
    ----------
    m : ndarray, shape (D, 31)
    origin : array_like, shape (3,)
    points : ndarray, shape (D, 3)
    frames : ndarray, shape (D, 3, 3)

    Returns
    -------
    area (D,), M0 (D, 3) ∫ n′ dA, M1 (D, 3, 3) ∫ r′_i n′_j dA,
    M2 (D, 3, 3, 3) ∫ r′_i r′_j n′_l dA
    """
    area, m0, m1, m2 = unpack_batch(m)
    d = np.asarray(points, float).reshape(-1, 3) - np.asarray(origin, float)
    m1s = m1 - d[:, :, None] * m0[:, None, :]
    m2s = (m2 - d[:, :, None, None] * m1[:, None, :, :] - d[:, None, :, None] * m1[:, :, None, :]
           + (d[:, :, None] * d[:, None, :])[:, :, :, None] * m0[:, None, None, :])
    Q = np.asarray(frames, float).reshape(-1, 3, 3)
    M0 = np.einsum("dia,da->di", Q, m0)
    M1 = np.einsum("dia,dac,djc->dij", Q, m1s, Q)
    t = np.einsum("dia,dabc->dibc", Q, m2s)
    t = np.einsum("djb,dibc->dijc", Q, t)
    M2 = np.einsum("dlc,dijc->dijl", Q, t)
    return area, M0, M1, M2


def contraction(k):
    """Matrix (31, 10) taking packed moments to ``∫ n·k, ∫ r_a n·k, ∫ r_a r_b n·k``.

    ``m @ contraction(k)`` for packed moments m (..., 31); the 6 pairs ab in the packed
    order.
    """
    k = np.asarray(k, float).reshape(3)
    K = np.zeros((NCOL, NCOL_K))
    K[1:4, 0] = k
    for a in range(3):
        K[4 + 3 * a:7 + 3 * a, 1 + a] = k
    for i in range(6):
        K[13 + 3 * i:16 + 3 * i, 4 + i] = k
    return K


def moments_k_cm(r0, r1, r2, k, flip=None):
    """``moments_cm(r0, r1, r2).T @ contraction(k)``, transposed, computed directly.

    With a_k = A n·k = ½ (u × v)·k (u = r1 − r0, v = r2 − r0) and r̄ the centroid, the rows
    are ``a_k``, ``r̄_a a_k`` and ``(Σ_i r_ia r_ib + 9 r̄_a r̄_b) a_k / 12``: exact for the
    flat triangle, as in the module docstring.

    Parameters
    ----------
    r0, r1, r2 : ndarray, shape (3, T)
        Component-major vertices, relative to the chosen origin.
    k : array_like, shape (3,)
    flip : ndarray of bool, shape (T,), optional
        Triangles whose moments are negated (a part subtracted from a whole).

    Returns
    -------
    ndarray, shape (10, T)
    """
    k = np.asarray(k, float).reshape(3)
    u = r1 - r0
    v = r2 - r0
    ak = 0.5 * (k[0] * (u[1] * v[2] - u[2] * v[1]) + k[1] * (u[2] * v[0] - u[0] * v[2])
                + k[2] * (u[0] * v[1] - u[1] * v[0]))
    if flip is not None:
        ak[flip] *= -1.0
    cen = (r0 + r1 + r2) / 3.0
    out = np.empty((NCOL_K, r0.shape[1]))
    out[0] = ak
    out[1:4] = cen * ak
    ak12 = ak / 12.0
    for i, (a, b) in enumerate(_PAIRS):
        out[4 + i] = (r0[a] * r0[b] + r1[a] * r1[b] + r2[a] * r2[b] + 9.0 * cen[a] * cen[b]) \
            * ak12
    return out


def k_moments_in_frame(c, frame):
    """Contracted moments (n, 10) in a plane's frame Q (rows e1, e2, k).

    Returns m0 (n,) ``∫ n_z′``, m1 (n, 3) ``∫ r′_a n_z′`` and m2 (n, 3, 3)
    ``∫ r′_a r′_b n_z′`` with r′ = Q r (the same origin): the ``[..., 2]`` slices of
    :func:`to_plane_batch`'s M1 and M2 for a plane through the origin.
    """
    Q = np.asarray(frame, float).reshape(3, 3)
    c = np.asarray(c, float).reshape(-1, NCOL_K)
    return c[:, 0], c[:, 1:4] @ Q.T, Q @ c[:, 4:10][:, PAIR_INDEX] @ Q.T


def moment_prefix(tris, origin, weight=None, area_weight=None, order=None, chunk=1 << 17,
                   rows=None, stride=None):
    """Prefix sums of the (weighted) packed moments of ``tris[order]``, shape (T + 1, 31).

    Computed a chunk at a time, so the (T, 31) moments never exist all at once (248 bytes
    per triangle less at the peak); each chunk's cumulative sum starts from the carry
    row, so the additions happen in the same order as one :func:`numpy.cumsum`, bit for
    bit.

    Parameters
    ----------
    tris : ndarray, shape (T, 3, 3)
    origin : ndarray, shape (3,)
    weight, area_weight : ndarray, shape (T,), optional
        Factor on every column, and on the area column only.
    order : ndarray of int, shape (T,), optional
        The triangles' order in the sums.
    rows : ndarray of int, shape (D,), optional
        Only these rows of the result, shape (D, 31) (the same bits; nothing of size T
        is kept).
    stride : int, optional
        Only every ``stride``-th row (0, stride, 2·stride, ...), shape (T // stride + 1,
        31): the checkpoints of :func:`prefix_rows`. ``chunk`` must be a multiple of it.
    """
    T = len(tris)
    if stride is not None:
        rows = np.arange(0, T + 1, stride)
    if rows is not None:
        rows = np.asarray(rows, np.int64)
        res = np.zeros((len(rows), NCOL))
    else:
        out = np.empty((T + 1, NCOL))
        out[0] = 0.0
    carry = np.zeros(NCOL)
    # Each chunk is summed component-major (31 contiguous rows, the carry in column 0:
    # the same additions in the same order as a cumulative sum down the (T, 31) rows,
    # several times faster) and then transposed into place.
    for s in range(0, T, chunk):
        e = min(T, s + chunk)
        buf = np.empty((NCOL, e - s + 1))
        buf[:, 0] = carry
        weighted_moments_cm(tris, origin, weight, area_weight, order, s, e, buf[:, 1:])
        np.cumsum(buf, axis=1, out=buf)
        carry = buf[:, -1].copy()
        if rows is None:
            out[s:e + 1] = buf.T
        else:
            sel = (rows > s) & (rows <= e)
            res[sel] = buf[:, rows[sel] - s].T
    return out if rows is None else res


def weighted_moments_cm(tris, origin, weight, area_weight, order, s, e, out):
    """:func:`weighted_moments` written component-major into ``out`` (31, e − s)."""
    idx = slice(s, e) if order is None else order[s:e]
    r = np.asarray(tris[idx], float)
    if origin is not None:
        r = r - np.asarray(origin, float)
    R = np.ascontiguousarray(r.transpose(1, 2, 0))               # (vertex, coord, T)
    moments_cm(R[0], R[1], R[2], out=out)
    if weight is not None:
        out *= weight[idx]
    if area_weight is not None:
        out[0] *= area_weight[idx]


def weighted_moments(tris, origin, weight, area_weight, order, s, e):
    """Packed moments of triangles s..e−1 (of ``tris[order]``), weighted, shape (e − s, 31)."""
    idx = slice(s, e) if order is None else order[s:e]
    m = triangle_moments(tris[idx], origin)
    if weight is not None:
        m = m * weight[idx][:, None]
    if area_weight is not None:
        m[:, 0] *= area_weight[idx]
    return m


def prefix_rows(ckpt, stride, rows, tris, origin, weight=None, area_weight=None,
                 order=None):
    """Rows ``rows`` (D,) of the prefix sums of :func:`moment_prefix`, from its
    checkpoints: each row is its checkpoint plus the cumulative sum of at most
    ``stride − 1`` moments after it, the additions in the order of one cumulative sum, so
    the bits are those of the full sums. Shape (D, 31).
    """
    rows = np.asarray(rows, np.int64)
    out = np.empty((len(rows), NCOL))
    for i, r in enumerate(rows):
        k = int(r) // stride
        s = k * stride
        if r == s:
            out[i] = ckpt[k]
            continue
        buf = np.empty((r - s + 1, NCOL))
        buf[0] = ckpt[k]
        buf[1:] = weighted_moments(tris, origin, weight, area_weight, order, s, r)
        np.cumsum(buf, axis=0, out=buf)
        out[i] = buf[-1]
    return out
