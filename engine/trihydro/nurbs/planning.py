"""Planning one component's faces: sizes and tolerances once, then each face's plan.

1. :func:`face_jobs` makes a :class:`FaceJob` per face with its knot spans and a fine
   sample (:func:`face_grid`): the faces' own extent, before anything is meshed.
2. :func:`tolerances` computes every size and tolerance of the component once, into a
   :class:`Tolerances` record: the join tolerance (from the Brep edges, vertices and mesh
   objects), the component's size and thickness (faces included), the chord tolerance and
   the pull-back tolerance.
3. :func:`plan_faces` (after the topology is joined) writes each face's loops in logical
   edges, its grid counts per knot span (:func:`face_counts`), and its kind
   (:func:`classify`): planar, grid (its outer loop's trims assigned to the four sides of the
   domain by :func:`assign_sides`), uv (a curved trimmed face whose trims pull back onto
   it, :func:`pull`) or render (the render mesh saved in the file).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import TrihydroError, note
from .curves import CurveEval, polyline_need, xyz
from .records import FaceJob, Tolerances
from .topology import face_sequence


def face_jobs(records, read=xyz):
    """A FaceJob per face of every Brep, with its domain, orientation and fine sample.

    Parameters
    ----------
    records : list of BrepRecord
    read : callable, optional
        Point3d -> (x, y, z) (:func:`trihydro.nurbs.topology.reader`).

    Returns
    -------
    list of FaceJob
    """
    jobs = []
    for bi, b in enumerate(records):
        for fi, face in enumerate(b.faces):
            job = FaceJob(bi, fi, face, b.label)
            job.read = read
            job.reversed = bool(face.OrientationIsReversed)
            d0, d1 = face.Domain(0), face.Domain(1)
            job.dom = (d0.T0, d0.T1, d1.T0, d1.T1)
            face_grid(job)
            jobs.append(job)
    return jobs


def tolerances(lo, hi, mesh_data, jobs, res, join_tol=None):
    """Every size and tolerance of one component, once.

    Parameters
    ----------
    lo, hi : ndarray, shape (3,)
        Box of the Brep edges and vertices (:func:`trihydro.nurbs.topology.read_breps`).
    mesh_data : list of (geometry, label, (V, F))
        Mesh objects of the component.
    jobs : list of FaceJob
        With their fine samples.
    res : Resolution
    join_tol : float, optional
        The join tolerance asked for (model units).

    Returns
    -------
    Tolerances
        ``join`` = join_tol or 1e-7 × s0, at least 1e-9 × s0, where s0 is the diagonal of
        the box of edges, vertices and meshes; ``size`` = the diagonal once the faces' fine
        samples are in the box; ``thickness`` = max(smallest extent, 0.01 × size);
        ``chord`` = res.chord_tolerance(thickness); ``pull`` = max(50 join, 1e-5 size).
    """
    size = float(np.linalg.norm(hi - lo)) if np.all(np.isfinite(hi - lo)) else 1.0
    if not size > 0:
        size = 1.0
    for _, _, (v, _) in mesh_data:
        if len(v):
            lo = np.minimum(lo, v.min(axis=0))
            hi = np.maximum(hi, v.max(axis=0))
    if np.all(np.isfinite(hi - lo)):
        size = float(np.linalg.norm(hi - lo)) or 1.0
    join = 1e-7 * size if join_tol is None else join_tol
    join = max(join, 1e-9 * size)
    # The component's size (for the relative tolerance) from the faces themselves.
    for job in jobs:
        flat = job.fine.reshape(-1, 3)
        lo = np.minimum(lo, flat.min(axis=0))
        hi = np.maximum(hi, flat.max(axis=0))
    if jobs:
        size = float(np.linalg.norm(hi - lo)) or 1.0
    ext = hi - lo
    thickness = max(float(ext.min()), 0.01 * size) if np.all(np.isfinite(ext)) else size
    return Tolerances(join=join, size=size, thickness=thickness,
                      chord=res.chord_tolerance(thickness), pull=max(50 * join, 1e-5 * size))


def plan_faces(ctx):
    """Loops, counts and kind of every face of ``ctx.jobs``; the edges' uses.

    Raises
    ------
    TrihydroError
        A face without an outer trim loop, a curved trimmed face that can be neither
        pulled back nor taken from a render mesh, or more triangles than the budget
        (:func:`check_budget`).
    """
    for job in ctx.jobs:
        b = ctx.topo.breps[job.brep]
        job.loops = []
        for kind, trims in b.loops[job.index]:
            if kind in ("outer", "inner"):
                job.loops.append((kind, face_sequence(ctx, job.brep, trims), trims))
        if not any(k == "outer" for k, _, _ in job.loops):
            raise TrihydroError("%s: object \"%s\" face %d has no outer trim loop"
                                % (ctx.source or "model", job.label, job.index))
    for job in ctx.jobs:
        face_counts(ctx, job)
    check_budget(ctx)
    for job in ctx.jobs:
        job.kind = classify(ctx, job)
        for kind, seq, _ in job.loops:
            for item in seq:
                if item[0] == "edge":
                    le, fw = item[1]
                    ctx.topo.ledges[le].uses.append((job, fw))
    for job in ctx.jobs:
        if job.kind == "render":
            for kind, seq, _ in job.loops:
                for item in seq:
                    if item[0] == "edge":
                        ctx.topo.ledges[item[1][0]].render = job


def estimate_triangles(ctx, job):
    """Triangles the face's planned grid will make, before any point is made.

    A grid of (|U| − 1) × (|V| − 1) intervals is two triangles per cell; a planar face is
    triangulated from its boundary, about two triangles per boundary point, so
    2 (|U| + |V|). Trimmed faces are counted as their whole grid (an upper bound).
    """
    nu, nv = len(job.U) - 1, len(job.V) - 1
    if is_planar(ctx, job):
        return 2 * (nu + nv)
    return 2 * nu * nv


def check_budget(ctx):
    """Refuse a sampling plan above ``ctx.res.max_triangles`` triangles, with the estimate.

    Run after :func:`face_counts` and before anything is sampled: ``--tolerance 1e-9``,
    ``--resolution 100000,100000`` or ``--max-edge 1e-5`` on a sphere are refused in a
    moment instead of running for minutes.
    """
    limit = getattr(ctx.res, "max_triangles", None)
    if not limit:
        return
    counts = [(estimate_triangles(ctx, job), job) for job in ctx.jobs]
    total = sum(n for n, _ in counts)
    if total <= limit:
        return
    n, job = max(counts, key=lambda t: t[0])
    raise TrihydroError(
        "%s: NURBS sampling would make about %.3g triangles, more than the budget of %d "
        "(the largest share, %.3g, on %s): sample coarser (--tolerance, --resolution, "
        "--max-edge) or raise the budget with --max-triangles N"
        % (ctx.source or "model", total, limit, n, ctx.where(job).split(": ", 1)[-1]))


def face_grid(job):
    """Knot spans of a face and a fine sample of it (for sizes, counts, planarity)."""
    face = job.face
    u0, u1, v0, v1 = job.dom
    spans = []
    for d, (a, b) in ((0, (u0, u1)), (1, (v0, v1))):
        sv = [float(x) for x in face.GetSpanVector(d)]
        sv = sorted(set([a, b] + [x for x in sv if a < x < b]))
        spans.append(np.array(sv))
    job.spans = spans
    su, sv = spans
    k = 8 if (len(su) + len(sv)) < 40 else 4
    uf = np.unique(np.concatenate([np.linspace(su[i], su[i + 1], k + 1)
                                   for i in range(len(su) - 1)]))
    vf = np.unique(np.concatenate([np.linspace(sv[i], sv[i + 1], k + 1)
                                   for i in range(len(sv) - 1)]))
    fine = np.empty((len(uf), len(vf), 3))
    for i, u in enumerate(uf):
        for j, v in enumerate(vf):
            fine[i, j] = job.read(face.PointAt(u, v))
    job.fine = fine
    job.fine_uv = (uf, vf)
    flat = fine.reshape(-1, 3)
    job.size = float(np.linalg.norm(flat.max(axis=0) - flat.min(axis=0))) or 1.0


def face_counts(ctx, job):
    """Intervals per knot span from the resolution; singular sides."""
    spans = job.spans
    fine = job.fine
    uf, vf = job.fine_uv
    tol = ctx.tol.chord
    res = ctx.res
    out = []
    for d in (0, 1):
        s = spans[d]
        fpar = uf if d == 0 else vf
        count = res.u_count if d == 0 else res.v_count
        params = [s[:1]]
        for i in range(len(s) - 1):
            sel = (fpar >= s[i]) & (fpar <= s[i + 1])
            rows = fine[sel] if d == 0 else fine[:, sel].transpose(1, 0, 2)
            rows = rows.transpose(1, 0, 2)             # (other, along, 3)
            if count is not None:
                n = count
            else:
                need, length, turn = polyline_need(rows, tol)
                n = int(math.ceil(need.max() - 1e-9))
                n = max(n, int(math.ceil(turn.max() / math.radians(res.max_angle) - 1e-9)))
                if res.max_edge is not None:
                    n = max(n, int(math.ceil(length.max() / res.max_edge - 1e-9)))
                n = max(n, res.min_per_span)
            n = min(max(n, 1), res.max_per_span)
            params.append(np.linspace(s[i], s[i + 1], n + 1)[1:])
        out.append(np.concatenate(params))
    job.U, job.V = out
    # Singular sides: the whole side is one point.
    jt = ctx.tol.join
    sides = {"S": fine[:, 0], "E": fine[-1, :], "N": fine[:, -1], "W": fine[0, :]}
    job.singular = {k: float(np.abs(p - p[0]).max()) <= jt for k, p in sides.items()}


def is_planar(ctx, job):
    """True when the face's fine sample lies in a plane (within 1e-9 × its size)."""
    p = job.fine.reshape(-1, 3)
    c = p - p.mean(axis=0)
    try:
        _, s, vt = np.linalg.svd(c, full_matrices=False)
    except np.linalg.LinAlgError:
        return False
    dev = np.abs(c @ vt[-1]).max()
    return dev <= max(1e-9 * job.size, 1e-3 * ctx.tol.join)


def side_curve(job, side):
    """The side S, E, N or W of the face's domain as a CurveEval (made once per job)."""
    sc = job.curves.get(side)
    if sc is None:
        sc = job.curves[side] = _side_curve(job, side)
    return sc


def _side_curve(job, side):
    """A new CurveEval of the side S, E, N or W of the face's domain."""
    u0, u1, v0, v1 = job.dom
    pa, read = job.face.PointAt, job.read
    if side in ("S", "N"):
        v = v0 if side == "S" else v1

        def at(t):
            """(x, y, z) at (t, v): one call, for the projections' many evaluations."""
            return read(pa(t, v))
        return CurveEval(at, u0, u1, job.spans[0])
    u = u0 if side == "W" else u1

    def at(t):
        """(x, y, z) at (u, t)."""
        return read(pa(u, t))
    return CurveEval(at, v0, v1, job.spans[1])


def classify(ctx, job):
    """The face's kind: "planar", "grid", "uv" or "render"."""
    outer = [lp for lp in job.loops if lp[0] == "outer"]
    if is_planar(ctx, job):
        return "planar"
    if len(job.loops) == 1 and len(outer) == 1 and assign_sides(ctx, job):
        return "grid"
    # Curved and trimmed.
    has_render = ctx.adapter.render_mesh(job.face) is not None
    if ctx.res.trimmed == "render" and has_render:
        return "render"
    ok = pullback_probe(ctx, job)
    if ok:
        return "uv"
    if ctx.res.trimmed != "uv" and has_render:
        note(ctx.notes, "%s: its trim could not be pulled back to (u, v); using the "
                         "render mesh saved in the file" % ctx.where(job))
        return "render"
    raise TrihydroError(
        "%s is a curved trimmed surface whose trim curves do not lie on it (within "
        "%.3g) and the file holds no render mesh for it; re-trim or rebuild the "
        "surface in Rhino, or save the file with render meshes"
        % (ctx.where(job), ctx.tol.pull))


def assign_sides(ctx, job):
    """Put each trim of the outer loop on a side S, E, N, W of the domain, in order."""
    seq_trims = job.loops[0][2]
    n = len(seq_trims)
    if n == 0:
        return False
    b = ctx.topo.breps[job.brep]
    curves = {s: side_curve(job, s) for s in "SENW"}
    tol = max(4 * ctx.tol.join, 1e-7 * job.size)
    cand = []
    for (ei, rev, sv, ev) in seq_trims:
        c = set()
        if ei < 0:
            p = b.verts[sv]
            for s in "SENW":
                if job.singular[s] and np.abs(curves[s].pts[0] - p).max() <= tol:
                    c.add(s)
        else:
            cv = b.curves[ei]
            pts = [cv.f(cv.t0 + x * (cv.t1 - cv.t0)) for x in (0.0, 0.25, 0.5, 0.75, 1.0)]
            for s in "SENW":
                if job.singular[s]:
                    continue
                if all(curves[s].project(p)[1] <= tol for p in pts):
                    c.add(s)
        cand.append(c)
    order = "SENW"
    # Monotone assignment around the loop, starting at some trim on S.
    for r in range(n):
        if "S" not in cand[r]:
            continue
        sides = monotone_sides(cand, r, order)
        if sides is not None:
            job.sides = {s: [] for s in order}
            for k in range(n):
                idx = (r + k) % n
                job.sides[sides[k]].append(idx)
            return True
    return False


def monotone_sides(cand, r, order):
    """Sides of the trims from trim r on: non-decreasing S, E, N, W, all used; or None."""
    n = len(cand)
    # state: side index of trim k (0..3), non-decreasing, starts 0, ends 3, each used.
    best = {0: [0]} if order[0] in cand[r] else {}
    for k in range(1, n):
        c = cand[(r + k) % n]
        nb = {}
        for s, path in best.items():
            for s2 in (s, s + 1):
                if s2 < 4 and order[s2] in c and s2 not in nb:
                    nb[s2] = path + [s2]
        best = nb
        if not best:
            return None
    if 3 in best:
        return [order[s] for s in best[3]]
    return None


def pullback_probe(ctx, job):
    """Can the trim's vertices and edge midpoints be pulled back onto the surface?"""
    b = ctx.topo.breps[job.brep]
    tol = ctx.tol.pull
    for kind, seq, trims in job.loops:
        for (ei, rev, sv, ev) in trims:
            pts = [b.verts[sv]]
            if ei >= 0:
                cv = b.curves[ei]
                pts.append(cv.f(0.5 * (cv.t0 + cv.t1)))
            for p in pts:
                _, d = pull(job, np.asarray(p, float))
                if d > tol:
                    return False
    return True


def pull(job, x, guess=None):
    """(u, v) of the point of the face closest to x (Gauss-Newton), and the distance."""
    f, read = job.face, job.read
    u0, u1, v0, v1 = job.dom
    if guess is None:
        d2 = ((job.fine - x) ** 2).sum(axis=2)
        i, j = np.unravel_index(int(np.argmin(d2)), d2.shape)
        u, v = job.fine_uv[0][i], job.fine_uv[1][j]
    else:
        u, v = guess
    hu, hv = 1e-6 * (u1 - u0), 1e-6 * (v1 - v0)
    best = (u, v, np.inf)
    for _ in range(30):
        p = np.asarray(read(f.PointAt(u, v)), float)
        r = p - x
        dist = float(np.sqrt(r @ r))
        if dist < best[2]:
            best = (u, v, dist)
        ua, ub = max(u - hu, u0), min(u + hu, u1)
        va, vb = max(v - hv, v0), min(v + hv, v1)
        su = (np.asarray(read(f.PointAt(ub, v))) - np.asarray(read(f.PointAt(ua, v)))) / (ub - ua)
        sv = (np.asarray(read(f.PointAt(u, vb))) - np.asarray(read(f.PointAt(u, va)))) / (vb - va)
        J = np.stack([su, sv], axis=1)
        JtJ = J.T @ J
        g = J.T @ r
        lam = 1e-12 * (np.trace(JtJ) + 1e-300)
        try:
            du, dv = np.linalg.solve(JtJ + lam * np.eye(2), -g)
        except np.linalg.LinAlgError:
            break
        un = min(max(u + du, u0), u1)
        vn = min(max(v + dv, v0), v1)
        if abs(un - u) <= 1e-14 * (u1 - u0) and abs(vn - v) <= 1e-14 * (v1 - v0):
            u, v = un, vn
            break
        u, v = un, vn
    p = np.asarray(read(f.PointAt(u, v)), float)
    dist = float(np.sqrt(((p - x) ** 2).sum()))
    if dist < best[2]:
        best = (u, v, dist)
    return (best[0], best[1]), best[2]
