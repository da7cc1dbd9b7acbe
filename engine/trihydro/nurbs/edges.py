"""Edges: each logical edge sampled once, and the naked edges of the result.

:func:`sample_edges` gives every logical edge its samples: the union of the adjacent grid
faces' knots, with the densest face's count in each knot interval (:func:`edge_params`),
or the edge's own chord count where no grid face touches it; next to a render-mesh face,
that mesh's boundary points (:func:`render_edge_points`). Both faces of an edge use the
very same points, so the mesh is watertight.

:func:`naked_edges` lists the edges used by one face only, with the Brep edge each came
from; :func:`check_watertight` and :func:`naked_edge_at` read them back.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import TrihydroError
from ..geometry.topology import mesh_edges
from .curves import polyline_need, weld_points
from .records import NakedEdge, SampledMesh, fmt_point
from .planning import side_curve
from .topology import chain_edges


def sample_edges(ctx):
    """Samples (pool ids and parameters) of every logical edge of ``ctx``."""
    # Grid faces offer their knots and their density along each side.
    for job in ctx.jobs:
        if job.kind == "grid":
            offer_side_params(ctx, job)
    for li, le in enumerate(ctx.topo.ledges):
        m = le.master
        cv = ctx.topo.breps[m.brep].curves[m.edge]
        ta, tb = m.ta, m.tb
        pa, pb = ctx.vloc(m.va), ctx.vloc(m.vb)
        if le.render is not None:
            params, pts = render_edge_points(ctx, le)
        else:
            params = edge_params(ctx, le, cv)
            pts = [np.asarray(cv.f(t), float) for t in params[1:-1]]
        # Degenerate edge (a bow that ends in a point): one vertex.
        allp = np.array([pa, pb] + list(pts)).reshape(-1, 3)
        if np.abs(allp - pa).max() <= ctx.tol.join and m.va == m.vb:
            le.ids = [m.va, m.vb]
            le.params = [ta, tb]
            continue
        ids = [m.va] + [ctx.add_point(p) for p in pts] + [m.vb]
        le.ids = ids
        le.params = list(params)


def offer_side_params(ctx, job):
    """Map the face's grid parameters along each side onto the edges there."""
    u0, u1, v0, v1 = job.dom
    for side, trims_idx in job.sides.items():
        if job.singular[side]:
            continue
        sc = side_curve(job, side)
        par = job.U if side in ("S", "N") else job.V
        knots = job.spans[0] if side in ("S", "N") else job.spans[1]
        for kind_, data, sa, sb in side_items(ctx, job, side, sc):
            if kind_ == "edge":
                le = ctx.topo.ledges[data[0]]
                m = le.master
                cv = ctx.topo.breps[m.brep].curves[m.edge]
                lo, hi = min(sa, sb), max(sa, sb)
                eps = 1e-9 * (par[-1] - par[0])
                inner = par[(par > lo + eps) & (par < hi - eps)]
                kin = set(float(k) for k in knots)
                lo_t, hi_t = min(m.ta, m.tb), max(m.ta, m.tb)
                ts = cv.project_many(np.array([sc.f(s) for s in inner], float), lo_t, hi_t)[0]
                at_knot = np.array([float(s) in kin for s in inner], bool)
                le.cands.append((ts[at_knot].tolist(), ts[~at_knot].tolist()))


def side_items(ctx, job, side, sc):
    """Items on a side in loop order, each with its (start, end) side parameter."""
    u0, u1, v0, v1 = job.dom
    a, b = (u0, u1) if side in ("S", "N") else (v0, v1)
    start, end = (a, b) if side in ("S", "E") else (b, a)
    by_trim = {}
    for kind, data, ti in job.loops[0][1]:
        by_trim.setdefault(ti, []).append((kind, data))
    items = [it for ti in job.sides[side] for it in by_trim.get(ti, [])]
    out = []
    cur = start
    for k, (kind, data) in enumerate(items):
        if k == len(items) - 1:
            nxt = end
        else:
            if kind == "vertex":
                vid = data
            else:
                m = ctx.topo.ledges[data[0]].master
                vid = m.vb if data[1] else m.va
            nxt = sc.project(ctx.vloc(vid))[0]
        out.append((kind, data, cur, nxt))
        cur = nxt
    return out


def edge_params(ctx, le, cv):
    """Parameters of the samples of logical edge ``le`` along its curve ``cv``."""
    m = le.master
    ta, tb = m.ta, m.tb
    lo, hi = min(ta, tb), max(ta, tb)
    span = hi - lo
    if span <= 0:
        return [ta, tb]
    eps = 1e-6 * span
    prio = [lo, hi] + [float(k) for k in cv.breaks if lo + eps < k < hi - eps]
    for pr, _ in le.cands:
        prio.extend(pr)
    prio = np.sort(np.array(prio))
    keep = [prio[0]]
    for t in prio[1:]:
        if t - keep[-1] > eps:
            keep.append(t)
    if hi - keep[-1] <= eps:
        keep[-1] = hi
    else:
        keep.append(hi)
    prio = np.array(keep)
    mids = [np.array(md) for _, md in le.cands]
    res = ctx.res
    out = [prio[0]]
    for i in range(len(prio) - 1):
        a, b = prio[i], prio[i + 1]
        n = 1
        for md in mids:
            n = max(n, int(((md > a + eps) & (md < b - eps)).sum()) + 1)
        if not le.cands:
            # No grid face here: the edge's own geometry decides.
            fine = np.linspace(a, b, 17)
            P = np.array([cv.f(t) for t in fine], float)[None]
            if res.u_count is not None or res.v_count is not None:
                own = max(res.u_count or 0, res.v_count or 0)
            else:
                need, length, turn = polyline_need(P, ctx.tol.chord)
                own = int(math.ceil(need[0] - 1e-9))
                own = max(own, int(math.ceil(turn[0] / math.radians(res.max_angle) - 1e-9)))
                if res.max_edge is not None:
                    own = max(own, int(math.ceil(length[0] / res.max_edge - 1e-9)))
                own = max(own, res.min_per_span)
            n = max(n, min(own, res.max_per_span))
        out.extend(list(np.linspace(a, b, n + 1)[1:]))
    out = np.array(out)
    if ta > tb:
        out = out[::-1]
    out[0], out[-1] = ta, tb
    return list(out)


def render_edge_points(ctx, le):
    """Samples of an edge next to a render-mesh face: that mesh's boundary points."""
    job = le.render
    if job.mesh is None:
        job.mesh = render_arrays(ctx, job)
    V, F, bnd = job.mesh
    m = le.master
    cv = ctx.topo.breps[m.brep].curves[m.edge]
    lo_t, hi_t = min(m.ta, m.tb), max(m.ta, m.tb)
    tol = ctx.tol.pull
    pa, pb = ctx.vloc(m.va), ctx.vloc(m.vb)
    cand = []
    box_lo = cv.pts.min(axis=0) - tol
    box_hi = cv.pts.max(axis=0) + tol
    for vi in bnd:
        p = V[vi]
        if np.any(p < box_lo) or np.any(p > box_hi):
            continue
        if min(np.abs(p - pa).max(), np.abs(p - pb).max()) <= tol:
            continue
        t, d = cv.project(p, lo_t, hi_t)
        if d <= tol and lo_t < t < hi_t:
            cand.append((t, vi))
    cand.sort()
    if m.ta > m.tb:
        cand = cand[::-1]
    params = [m.ta] + [c[0] for c in cand] + [m.tb]
    # The render mesh's own points, so that its triangles keep their shape.
    pts = [V[c[1]] for c in cand]
    le.cands = [("render", [c[1] for c in cand])]
    return params, pts


def render_arrays(ctx, job):
    """(V, F, boundary vertex ids) of a face's render mesh, welded."""
    mesh = ctx.adapter.render_mesh(job.face)
    if mesh is None:
        raise TrihydroError("%s: no render mesh in the file" % ctx.where(job))
    V, F = ctx.adapter.mesh_arrays(mesh)
    lab = weld_points(V, ctx.tol.join)
    F = lab[F]
    F = F[(F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2])]
    edges, count, _ = mesh_edges(F)
    bnd = np.unique(edges[count == 1].reshape(-1))
    return V, F, bnd


def naked_edges(ctx, meshes, V, F):
    """NakedEdges of the sampled component (logical edges used once, open mesh edges)."""
    out = []
    for le in ctx.topo.ledges:
        if len(le.uses) == 1 and le.ids is not None:
            pts = np.array([ctx.pool[i] for i in le.ids], float)
            if np.abs(pts - pts[0]).max() <= ctx.tol.join:
                continue
            m = le.master
            out.append(NakedEdge(ctx.topo.breps[m.brep].label, m.brep, m.edge, pts))
    # Open edges of mesh objects (after welding onto the Breps).
    if meshes:
        edges, count, _ = mesh_edges(F)
        op = edges[count == 1]
        if len(op):
            known = set()
            for e in out:
                for p in e.points:
                    known.add(tuple(np.round(p / max(ctx.tol.join, 1e-300))))
            rest = []
            for a, b in op:
                ka = tuple(np.round(V[a] / max(ctx.tol.join, 1e-300)))
                kb = tuple(np.round(V[b] / max(ctx.tol.join, 1e-300)))
                if ka in known and kb in known:
                    continue
                rest.append((a, b))
            for chain in chain_edges(rest):
                out.append(NakedEdge(meshes[0][1] if len(meshes) == 1 else "mesh",
                                     -1, -1, V[chain]))
    return out


def naked_edges_of(obj):
    """Naked edges of a SampledMesh or of a Component made from one (else from its mesh)."""
    if isinstance(obj, SampledMesh):
        return list(obj.naked_edges)
    extra = getattr(obj, "extra", None) or {}
    if "naked_edges" in extra:
        return list(extra["naked_edges"])
    ve = getattr(obj, "open_edges", None)
    if ve is None or len(ve) == 0:
        return []
    V = obj.vertices
    return [NakedEdge(getattr(obj, "name", "mesh"), -1, -1, V[chain])
            for chain in chain_edges([tuple(e) for e in ve])]


def check_watertight(obj, plane=None, where=None):
    """Raise if a component has naked edges (below a waterplane, when one is given).

    Parameters
    ----------
    obj : SampledMesh or trihydro.hydro.body.Component
    plane : trihydro.geometry.plane.Plane, float or None
        A waterplane (a float is the upright plane z = draft). Naked edges wholly above it
        are allowed (an open deck above water); any naked edge with a point below it is an
        error, since the body would fill with water there.
    where : str, optional
        Prefix for the message (default: the component's name).

    Returns
    -------
    list of NakedEdge
        The naked edges that are allowed (above the plane).

    Raises
    ------
    TrihydroError
        Naming the object, the Brep edge and its location.
    """
    edges = naked_edges_of(obj)
    if not edges:
        return []
    if where is None:
        where = obj.where() if hasattr(obj, "where") else "mesh"
    if plane is None:
        bad = edges
        what = "is open"
    else:
        if isinstance(plane, (int, float)):
            p, k = np.array([0.0, 0.0, float(plane)]), np.array([0.0, 0.0, 1.0])
        else:
            p, k = np.asarray(plane.point, float), np.asarray(plane.normal, float)
        bad = [e for e in edges if ((e.points - p) @ k).min() < 0.0]
        what = "is open below the waterplane"
        if not bad:
            return edges
    first = bad[0]
    depth = ""
    if plane is not None:
        h = (first.points - p) @ k
        i = int(np.argmin(h))
        depth = "; it reaches %.4g below the waterplane at %s" % (-h[i], fmt_point(first.points[i]))
    more = ("" if len(bad) == 1 else " (and %d more naked edges: %s)" % (
        len(bad) - 1, "; ".join(e.describe() for e in bad[1:4]) + ("; ..." if len(bad) > 4 else "")))
    raise TrihydroError("%s %s: naked %s%s%s. Close the gap (Join, Cap) so the surface "
                        "is watertight under water" % (where, what, first.describe(), depth, more))


def naked_edge_at(obj, point, tol=None):
    """The naked Brep edge of a component (or SampledMesh) passing nearest to ``point``.

    For messages about open mesh edges (for example the kernel's "open edges under the
    waterline"): the mesh edge's midpoint maps back to the object and Brep edge it came
    from. Returns None when the component has no naked-edge record, or when the nearest
    one is farther than ``tol`` (default: any distance).
    """
    from ..hydro.edges import nearest_edge
    return nearest_edge(naked_edges_of(obj), point, tol)