"""Topology of one component: its Breps read, their vertices and edges joined.

1. :func:`read_breps` reads each Brep through the adapter into a :class:`BrepRecord`
   (faces, edge curves, trims, how many trims use each edge).
2. :func:`logical_vertices` merges Brep vertices of all the Breps within the join tolerance.
3. :func:`logical_edges` splits naked edges of different Breps at each other's vertices and
   matches them piece by piece (:func:`same_piece`), so that surfaces modelled separately
   join like Rhino's ``Join``: a matched set of pieces is one :class:`LogicalEdge`.
4. :func:`face_sequence` writes a face loop in logical edges and vertices.

The mesh-level helpers here (:func:`chain_edges`, :func:`orient_patches`,
:func:`orient_shells`) orient the finished triangles, on the one union-find of
:mod:`trihydro.geometry.topology`.
"""
from __future__ import annotations

import numpy as np

from ..geometry.topology import Edges, connected_components
from .curves import CurveEval, weld_points, xyz
from .records import BrepRecord, LogicalEdge, LoopItem, Piece, Topology, Trim


def read_breps(adapter, breps):
    """Read Breps through the adapter, and a first bounding box of their edges and vertices.

    Parameters
    ----------
    adapter : Rhino3dmAdapter or RhinoCommonAdapter
    breps : list of (brep, label)

    Returns
    -------
    records : list of BrepRecord
    lo, hi : ndarray, shape (3,)
        Box of the edge samples and vertices (infinite when there are none).
    """
    ad = adapter
    read = reader(ad)
    records = []
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for bi, (brep, label) in enumerate(breps):
        faces = ad.faces(brep)
        edges = ad.edges(brep)
        verts = np.array(ad.vertices(brep), float).reshape(-1, 3)
        curves = []
        for e in edges:
            d = e.Domain
            f = _evaluator(e.PointAt, read)
            curves.append(CurveEval(f, d.T0, d.T1, ad.curve_breaks(e)))
        floops = []
        for fi, face in enumerate(faces):
            lps = []
            for kind, trims in ad.loops(face):
                lps.append((kind, [Trim(*ad.trim(t)) for t in trims]))
            floops.append(lps)
        uses = np.zeros(len(edges), int)
        evert = [[-1, -1] for _ in edges]
        for lps in floops:
            for kind, trims in lps:
                for (ei, rev, sv, ev) in trims:
                    if ei >= 0:
                        uses[ei] += 1
                        a, b = (ev, sv) if rev else (sv, ev)
                        evert[ei] = [a, b]
        for c in curves:
            lo = np.minimum(lo, c.pts.min(axis=0))
            hi = np.maximum(hi, c.pts.max(axis=0))
        if len(verts):
            lo = np.minimum(lo, verts.min(axis=0))
            hi = np.maximum(hi, verts.max(axis=0))
        records.append(BrepRecord(obj=brep, label=label, faces=faces, edges=edges,
                                  verts=verts, curves=curves, loops=floops, uses=uses,
                                  evert=evert))
    return records, lo, hi


def reader(adapter):
    """The adapter's point reader p -> (x, y, z), or :func:`xyz`."""
    get = getattr(adapter, "point_reader", None)
    return get() if get is not None else xyz


def _evaluator(point_at, read):
    """t -> (x, y, z) of an edge's ``PointAt``: one Python call per evaluation."""
    def at(t):
        """(x, y, z) at t."""
        return read(point_at(t))
    return at


def build(ctx, records):
    """The joined topology of the Breps: ``ctx.topo`` (logical vertices go to the pool).

    Parameters
    ----------
    ctx : Context
        With ``tol`` set (the join tolerance).
    records : list of BrepRecord

    Returns
    -------
    Topology
    """
    ctx.topo = Topology(records)
    logical_vertices(ctx)
    logical_edges(ctx)
    return ctx.topo


def logical_vertices(ctx):
    """Merge the Brep vertices of all Breps within the join tolerance.

    Each merged group becomes one pool point (its smallest member, see
    :func:`weld_points`); ``ctx.topo.vmap`` maps (Brep, vertex) to it.
    """
    allv, owner = [], []
    for bi, b in enumerate(ctx.topo.breps):
        for vi, p in enumerate(b.verts):
            allv.append(p)
            owner.append((bi, vi))
    allv = np.array(allv, float).reshape(-1, 3)
    lab = weld_points(allv, ctx.tol.join)
    ctx.topo.vmap = {}
    rep_id = {}
    for k, (bi, vi) in enumerate(owner):
        r = int(lab[k])
        if r not in rep_id:
            rep_id[r] = ctx.add_point(allv[r])
        ctx.topo.vmap[(bi, vi)] = rep_id[r]


def logical_edges(ctx):
    """Pieces of the Brep edges and the logical edges they form (``ctx.topo``).

    An edge used by two trims of its Brep is one piece and one logical edge. A naked edge
    is split where a naked-edge vertex of another Brep lies on it (within the join
    tolerance); its pieces are matched with coinciding pieces of other Breps
    (:func:`same_piece`), and each match is one logical edge, sampled once.
    """
    tol = ctx.tol.join
    ctx.topo.pieces = {}          # (bi, ei) -> list of Piece along the edge
    naked = []
    for bi, b in enumerate(ctx.topo.breps):
        for ei in range(len(b.edges)):
            a, c = b.evert[ei]
            if a < 0:
                continue
            va, vb = ctx.topo.vmap[(bi, a)], ctx.topo.vmap[(bi, c)]
            cv = b.curves[ei]
            ctx.topo.pieces[(bi, ei)] = [Piece(bi, ei, cv.t0, cv.t1, va, vb)]
            if b.uses[ei] == 1:
                naked.append((bi, ei))
    # Split naked edges at the vertices of naked edges of other Breps lying on them.
    if len(ctx.topo.breps) > 1 and naked:
        ends = {}
        for (bi, ei) in naked:
            p = ctx.topo.pieces[(bi, ei)][0]
            ends.setdefault(p.va, set()).add(bi)
            ends.setdefault(p.vb, set()).add(bi)
        vids = np.array(sorted(ends), dtype=np.int64)
        vpts = np.array([ctx.pool[v] for v in vids], float).reshape(-1, 3)
        for (bi, ei) in naked:
            cv = ctx.topo.breps[bi].curves[ei]
            p0 = ctx.topo.pieces[(bi, ei)][0]
            lo = cv.pts.min(axis=0) - 2 * tol
            hi = cv.pts.max(axis=0) + 2 * tol
            near = np.all((vpts >= lo) & (vpts <= hi), axis=1)
            splits = []
            for k in np.nonzero(near)[0]:
                vid = int(vids[k])
                if vid in (p0.va, p0.vb) or ends[vid] == {bi}:
                    continue
                t, d = cv.project(vpts[k])
                if d <= tol:
                    splits.append((t, vid))
            if splits:
                splits.sort()
                ts = [cv.t0] + [s[0] for s in splits] + [cv.t1]
                vs = [p0.va] + [s[1] for s in splits] + [p0.vb]
                ctx.topo.pieces[(bi, ei)] = [Piece(bi, ei, ts[i], ts[i + 1], vs[i], vs[i + 1])
                                         for i in range(len(ts) - 1)]
    # Match pieces of naked edges between Breps.
    ctx.topo.ledges = []
    groups = {}
    for bi, b in enumerate(ctx.topo.breps):
        for ei in range(len(b.edges)):
            for pc in ctx.topo.pieces.get((bi, ei), []):
                if b.uses[ei] != 1:
                    pc.ledge = len(ctx.topo.ledges)
                    ctx.topo.ledges.append(LogicalEdge(pc))
                    continue
                key = (min(pc.va, pc.vb), max(pc.va, pc.vb))
                placed = False
                for le in groups.get(key, []):
                    m = le.master
                    if m.brep == pc.brep:
                        continue
                    same = same_piece(ctx, m, pc)
                    if same is not None:
                        pc.ledge = le.master.ledge
                        pc.forward = same
                        le.members.append(pc)
                        placed = True
                        break
                if not placed:
                    pc.ledge = len(ctx.topo.ledges)
                    le = LogicalEdge(pc)
                    ctx.topo.ledges.append(le)
                    groups.setdefault(key, []).append(le)


def piece_point(ctx, pc, s):
    """The point at fraction s of a piece, shape (3,)."""
    cv = ctx.topo.breps[pc.brep].curves[pc.edge]
    return np.asarray(cv.f(pc.ta + s * (pc.tb - pc.ta)), float)


def same_piece(ctx, m, pc):
    """True/False if pieces coincide in the same/opposite direction, None otherwise."""
    tol = 4 * ctx.tol.join
    for fw in (True, False):
        if fw and not (m.va == pc.va and m.vb == pc.vb):
            continue
        if not fw and not (m.va == pc.vb and m.vb == pc.va):
            continue
        ok = True
        for s in (0.25, 0.5, 0.75):
            a = piece_point(ctx, m, s)
            cv = ctx.topo.breps[pc.brep].curves[pc.edge]
            t, d = cv.project(a, min(pc.ta, pc.tb), max(pc.ta, pc.tb))
            if d > tol:
                ok = False
                break
            # The direction: where along pc does m's quarter point fall?
            frac = (t - pc.ta) / (pc.tb - pc.ta) if pc.tb != pc.ta else s
            if abs(frac - (s if fw else 1 - s)) > 0.35:
                ok = False
                break
        if ok:
            return fw
    return None


def face_sequence(ctx, bi, trims):
    """Boundary of a loop as LoopItems: ("edge", (ledge, forward)) or ("vertex", vid)."""
    seq = []
    for ti, (ei, rev, sv, ev) in enumerate(trims):
        if ei < 0:
            seq.append(LoopItem("vertex", ctx.topo.vmap[(bi, sv)], ti))
            continue
        pcs = ctx.topo.pieces[(bi, ei)]
        order = pcs[::-1] if rev else pcs
        for pc in order:
            fw = pc.forward != rev
            seq.append(LoopItem("edge", (pc.ledge, fw), ti))
    return seq


def chain_edges(pairs):
    """Chain undirected edges (a, b) into polylines of vertex indices."""
    adj = {}
    for a, b in pairs:
        adj.setdefault(int(a), []).append(int(b))
        adj.setdefault(int(b), []).append(int(a))
    used = set()
    out = []
    for a0 in adj:
        for b0 in adj[a0]:
            if (a0, b0) in used:
                continue
            chain = [a0, b0]
            used.add((a0, b0))
            used.add((b0, a0))
            while True:
                cur = chain[-1]
                nx = [x for x in adj[cur] if (cur, x) not in used]
                if not nx:
                    break
                used.add((cur, nx[0]))
                used.add((nx[0], cur))
                chain.append(nx[0])
                if nx[0] == chain[0]:
                    break
            out.append(chain)
    return out


def orient_patches(V, F, patch, return_mask=False):
    """Flip whole patches (faces) so that neighbours cross shared edges in opposite ways.

    Parameters
    ----------
    V : ndarray, shape (N, 3)
    F : ndarray of int, shape (T, 3)
    patch : ndarray of int, shape (T,)

    Returns
    -------
    F : ndarray, shape (T, 3)
    flips : int, or ndarray of bool (per patch) with ``return_mask``
        Number of patches flipped.
    """
    if len(F) == 0:
        return F, (np.zeros(0, bool) if return_mask else 0)
    d = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    tp = np.concatenate([patch, patch, patch])
    lo = d.min(axis=1)
    hi = d.max(axis=1)
    fw = d[:, 0] < d[:, 1]
    key = lo * (int(d.max()) + 1) + hi
    order = np.argsort(key, kind="stable")
    ks = key[order]
    # Pairs of consecutive uses of the same edge from different patches.
    same = ks[1:] == ks[:-1]
    i1, i2 = order[:-1][same], order[1:][same]
    diffp = tp[i1] != tp[i2]
    i1, i2 = i1[diffp], i2[diffp]
    if len(i1) == 0:
        return F, (np.zeros(int(patch.max()) + 1, bool) if return_mask else 0)
    # parity 1: the two patches use the edge the same way -> one of them must flip.
    par = (fw[i1] == fw[i2]).astype(int)
    npatch = int(patch.max()) + 1
    # One parity per pair of patches: the first shared edge found decides.
    seen_pairs = {}
    for a, b, p in zip(tp[i1].tolist(), tp[i2].tolist(), par.tolist()):
        k = (min(a, b), max(a, b))
        if k not in seen_pairs:
            seen_pairs[k] = p
    pairs = np.array(list(seen_pairs), dtype=np.int64).reshape(-1, 2)
    parity = np.array(list(seen_pairs.values()), dtype=bool)
    # Each patch's parity relative to the lowest patch of its group (union-find with parity).
    _, flip, _ = connected_components(npatch, pairs, parity)
    tf = flip[patch]
    F = F.copy()
    F[tf] = F[tf][:, ::-1]
    return F, (flip if return_mask else int(flip.sum()))


def orient_shells(V, F, return_count=False):
    """Flip each edge-connected shell whose signed volume is negative (inward normals).

    Parameters
    ----------
    V : ndarray, shape (N, 3)
    F : ndarray of int, shape (T, 3)
        Consistently wound within each shell (:func:`orient_patches`).
    return_count : bool

    Returns
    -------
    F : ndarray, shape (T, 3)
    count : int
        Shells flipped (with ``return_count``). A shell's volume is taken about the top
        centre of its box, Σ r0 · (r1 × r2) / 6, so that an open top adds little.
    """
    if len(F) == 0:
        return (F, 0) if return_count else F
    T = len(F)
    # Shells: triangles joined through shared edges (a non-manifold edge joins them all).
    lab = connected_components(T, Edges(F, len(V)).neighbours())
    F = F.copy()
    count = 0
    for s in np.unique(lab):
        sel = lab == s
        r = V[F[sel]]
        lo, hi = r.reshape(-1, 3).min(axis=0), r.reshape(-1, 3).max(axis=0)
        origin = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2]])
        r = r - origin
        vol = np.einsum("ij,ij->", r[:, 0], np.cross(r[:, 1], r[:, 2])) / 6.0
        if vol < 0:
            F[sel] = F[sel][:, ::-1]
            count += 1
    return (F, count) if return_count else F