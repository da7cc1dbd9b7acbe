"""Closed triangle meshes of analytic bodies, for tests, benchmarks and examples.

Each function returns ``(vertices (N, 3), faces (T, 3))`` with outward normals, in metres.
The curved ones are structured (u, v) grids, as the sampler makes them, so the faceting
error falls at second order with the counts.
"""
from __future__ import annotations

import numpy as np

from .topology import group_rows


def box(length, breadth, depth, origin=(0.0, 0.0, 0.0), n=(1, 1, 1)):
    """Box [x0, x0+L] × [y0 − B/2, y0 + B/2] × [z0, z0 + D], each face an n-by-n grid."""
    x0, y0, z0 = origin
    nx, ny, nz = n
    xs = np.linspace(x0, x0 + length, nx + 1)
    ys = np.linspace(y0 - breadth / 2, y0 + breadth / 2, ny + 1)
    zs = np.linspace(z0, z0 + depth, nz + 1)
    verts, faces = [], []

    def grid(P, flip):
        # P: (a, b, 3) grid; two triangles per quad, wound to point outward.
        a, b = P.shape[:2]
        base = sum(len(v) for v in verts)
        verts.append(P.reshape(-1, 3))
        i = np.arange(a - 1)[:, None] * b + np.arange(b - 1)[None, :]
        i = i.reshape(-1) + base
        q = np.stack([i, i + b, i + b + 1, i + 1], axis=1)
        t = np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]]])
        faces.append(t[:, ::-1] if flip else t)

    X, Y = np.meshgrid(xs, ys, indexing="ij")
    grid(np.stack([X, Y, np.full_like(X, zs[0])], -1), True)
    grid(np.stack([X, Y, np.full_like(X, zs[-1])], -1), False)
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    grid(np.stack([X, np.full_like(X, ys[0]), Z], -1), False)
    grid(np.stack([X, np.full_like(X, ys[-1]), Z], -1), True)
    Y, Z = np.meshgrid(ys, zs, indexing="ij")
    grid(np.stack([np.full_like(Y, xs[0]), Y, Z], -1), True)
    grid(np.stack([np.full_like(Y, xs[-1]), Y, Z], -1), False)
    return weld(np.concatenate(verts), np.concatenate(faces))


def weld(vertices, faces, decimals=12):
    """Merge coincident vertices (rounded to ``decimals``) and drop collapsed triangles."""
    key = np.round(vertices, decimals)
    # np.unique(key, axis=0, return_index=True, return_inverse=True), by a lexsort: the
    # same groups in the same (lexicographic) order, each one's first row.
    order = np.lexsort(key.T[::-1])
    srt = key[order]
    new = np.ones(len(key), bool)
    new[1:] = (srt[1:] != srt[:-1]).any(axis=1)
    first = order[new]
    inv = np.empty(len(key), np.int64)
    inv[order] = np.cumsum(new) - 1
    f = inv[faces]
    ok = (f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])
    f = f[ok]
    # Two copies of one triangle (a zero-thickness fin where two sheets meet) cancel.
    _, starts, gid = group_rows(np.sort(f, axis=1))
    f = f[np.diff(starts)[gid] == 1]
    return vertices[first], f


def surface_grid(P, closed_u=False):
    """Triangulate a (nu, nv, 3) point grid; u wraps when ``closed_u``. Winding: (u, v) CCW."""
    nu, nv = P.shape[:2]
    idx = np.arange(nu * nv).reshape(nu, nv)
    if closed_u:
        idx = np.concatenate([idx, idx[:1]], axis=0)
    a = idx[:-1, :-1].reshape(-1)
    b = idx[1:, :-1].reshape(-1)
    c = idx[1:, 1:].reshape(-1)
    d = idx[:-1, 1:].reshape(-1)
    f = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return weld(P.reshape(-1, 3), f)


def sphere(radius, centre=(0.0, 0.0, 0.0), n=32):
    """UV sphere with n meridians and n/2 bands (poles collapsed without slivers)."""
    m = max(2, n // 2)
    th = np.linspace(0, np.pi, m + 1)           # from the south pole up
    ph = np.linspace(0, 2 * np.pi, n, endpoint=False)
    T, Ph = np.meshgrid(th, ph, indexing="ij")
    P = np.stack([np.sin(T) * np.cos(Ph), np.sin(T) * np.sin(Ph), -np.cos(T)], -1)
    P = radius * P + np.asarray(centre, float)
    # Grid (theta, phi) with phi wrapping: (u=phi, v=theta) gives outward normals.
    v, f = surface_grid(np.transpose(P, (1, 0, 2)), closed_u=True)
    return v, f


def cylinder(radius, length, axis="z", centre=(0.0, 0.0, 0.0), n=32, n_len=1):
    """Capped circular cylinder of ``length`` along ``axis`` (x, y or z), centred at ``centre``."""
    ph = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ts = np.linspace(-length / 2, length / 2, n_len + 1)
    T, Ph = np.meshgrid(ts, ph, indexing="ij")
    P = np.stack([radius * np.cos(Ph), radius * np.sin(Ph), T], -1)   # along z
    # Caps: fan rings collapsing to the axis.
    bot = np.stack([np.zeros_like(ph), np.zeros_like(ph), np.full_like(ph, ts[0])], -1)[None]
    top = np.stack([np.zeros_like(ph), np.zeros_like(ph), np.full_like(ph, ts[-1])], -1)[None]
    P = np.concatenate([bot, P, top], axis=0)
    v, f = surface_grid(np.transpose(P, (1, 0, 2)), closed_u=True)
    v = _orient_axis(v, axis) + np.asarray(centre, float)
    return v, f


def _orient_axis(v, axis):
    if axis == "z":
        return v
    if axis == "x":                                  # (x, y, z) <- (z, x, y): right-handed
        return v[:, [2, 0, 1]]
    if axis == "y":
        return v[:, [1, 2, 0]]
    raise ValueError("axis must be x, y or z")


def wedge(length, breadth, height, origin=(0.0, 0.0, 0.0)):
    """Triangular prism along x: a V section with its apex on the keel line.

    The section has vertices (0, 0), (±B/2, H) in (y, z); length L along x from x0.
    """
    x0, y0, z0 = origin
    sec = np.array([[0.0, 0.0], [-breadth / 2, height], [breadth / 2, height]])  # CCW in (y, z)
    v = np.array([[x0 + x, y0 + y, z0 + z] for x in (0.0, length) for (y, z) in sec])
    # x = x0 end (normal -x): (0, 2, 1); x = x0+L end (normal +x): (3, 4, 5).
    f = np.array([[0, 2, 1], [3, 4, 5],
                  [0, 1, 4], [0, 4, 3],      # starboard side (from keel to -B/2)
                  [1, 2, 5], [1, 5, 4],      # deck
                  [2, 0, 3], [2, 3, 5]])     # port side
    return v, f


def wigley(length=100.0, breadth=10.0, draft=6.25, depth=None, nx=40, nz=16, x0=0.0):
    """Wigley hull y = ±B/2 (1 − (2ξ/L)²)(1 − (ζ/T)²), closed by a flat deck.

    ξ = x − x0 − L/2 runs over [−L/2, L/2]; ζ = T − z is the depth below the design
    waterline z = T, so the keel is at z = 0. Above the waterline the sides are wall-sided
    (the waterline shape, extruded up to ``depth``, default 1.6 T). At T: V = 4/9 LBT,
    A_wp = 2/3 LB, KB = 5T/8, BM_T = 3B²/(35T), BM_L = 3L²/(40T).
    """
    depth = 1.6 * draft if depth is None else depth
    xi = np.linspace(-length / 2, length / 2, nx + 1)
    # z grid: nz below T (clustered at neither end), then a few above.
    z_lo = np.linspace(0.0, draft, nz + 1)
    n_up = max(1, int(np.ceil((depth - draft) / (draft / nz))))
    z_hi = np.linspace(draft, depth, n_up + 1)[1:]
    zs = np.concatenate([z_lo, z_hi])
    X, Z = np.meshgrid(xi, zs, indexing="ij")
    zeta = np.clip(draft - Z, 0.0, None)
    Y = breadth / 2 * (1 - (2 * X / length) ** 2) * (1 - (zeta / draft) ** 2)
    # Starboard half (y <= 0) and port half (y >= 0), joined on the keel and at the ends.
    port = np.stack([X + x0 + length / 2, Y, Z], -1)
    stbd = np.stack([X + x0 + length / 2, -Y, Z], -1)
    vs, fs = [], []
    n0 = 0
    for P, flip in ((port, True), (stbd, False)):   # Su × Sv = x × z = −y
        v, f = surface_grid(P)
        vs.append(v)
        fs.append((f[:, ::-1] if flip else f) + n0)
        n0 += len(v)
    # Deck: a strip between the two top rows.
    top_p = port[:, -1]
    top_s = stbd[:, -1]
    deck = np.stack([top_s, top_p], axis=1)          # (nx+1, 2, 3)
    v, f = surface_grid(deck)
    vs.append(v)
    fs.append(f + n0)
    v, f = weld(np.concatenate(vs), np.concatenate(fs))
    # Orientation is fixed by the caller's check; make it outward here by signed volume.
    from .topology import signed_volume
    return (v, f) if signed_volume(v, f) > 0 else (v, f[:, ::-1])
