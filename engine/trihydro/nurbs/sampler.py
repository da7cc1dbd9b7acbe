"""Kernel-agnostic sampling of NURBS surfaces and Breps into watertight triangle meshes.

One pipeline, two hosts: the headless engine reads ``.3dm`` files with rhino3dm, and the Rhino
plugin hands over RhinoCommon objects. Both expose the same small geometry API, which is all
the sampler calls on the surfaces themselves:

- ``face.Domain(d).T0 / .T1``, ``face.PointAt(u, v).X / .Y / .Z``, ``face.GetSpanVector(d)``,
  ``face.OrientationIsReversed``;
- ``edge.Domain.T0 / .T1`` and ``edge.PointAt(t)`` on Brep edges (curves).

Where the two libraries differ (list access, trims, knots, meshes, enums, the control points
of ``face.ToNurbsSurface()``, which evaluates a face's grid in one numpy pass), an *adapter*
object does the talking (:mod:`.adapters`). The sampler never imports either library; the
caller passes the module to the adapter.

This module is the thin pipeline over the stages, each a module of ``trihydro.nurbs``:
:mod:`.resolution` (options), :mod:`.adapters`, :mod:`.curves` (numeric helpers),
:mod:`.topology` (1), :mod:`.planning` (sizes and tolerances once, then 2),
:mod:`.edges` (3), :mod:`.meshers` (4), and here the orientation (5);
:mod:`.halves` mirrors half hulls; :mod:`.records` holds the typed records they pass on.

How a Brep becomes triangles
----------------------------
1. **Topology.** Brep vertices of all the Breps of one component are merged within the join
   tolerance. Naked edges of different Breps (separate surfaces on one layer) are split at
   each other's vertices and matched piece by piece, so that surfaces modelled separately
   join like Rhino's ``Join``. A matched piece is one *logical edge*.
2. **Resolution per knot span.** Every knot of a face is a grid line, so chines, knuckles
   and wedge sterns stay sharp. Inside a span the number of intervals comes from a chord
   tolerance (n ≥ Θ √(R / 8δ) for an arc of radius R turning by Θ, estimated on a fine
   sample as Σ √(c_i α_i / 8δ) with chords c_i and turning angles α_i), a maximum edge
   length, or explicit (u, v) counts (:class:`Resolution`).
3. **Edges once.** Each logical edge is sampled once: its parameters are the union of the
   adjacent faces' knots, with the densest adjacent face's count in each knot interval.
   Both faces use the very same points, so the mesh is watertight and waterlines close.
   Singular sides (a sphere's poles, a bow that ends in a point) are one vertex: the strip
   next to them is a fan, with no slivers.
4. **Faces.** An untrimmed face (its loop runs along the four sides of its domain) is a
   structured grid; its boundary strip is zipped to the shared edge samples. A planar face
   (deck, transom, cap, bulkhead), trimmed or not, is ear-clipped from its 3D edge loops.
   A curved trimmed face has its loops pulled back to (u, v); grid cells well inside the
   trim are kept and the band between them and the trim is ear-clipped. Where the pull-back
   fails, the render mesh saved in the file is used, with its boundary points as the edge
   samples; without one, :class:`~trihydro.errors.TrihydroError` names the face. The
   untrimmed surface is never sampled in place of a trimmed one.
5. **Orientation.** Triangles run counter-clockwise in (u, v), so their normals follow
   Su × Sv; faces with ``OrientationIsReversed`` are flipped. Faces are then made
   consistent across shared edges, and each connected shell is checked by its signed volume.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import TrihydroError, note
from . import edges, meshers, planning, topology
# The public API of the sampler, from the stages that define it.
from ..geometry.polygon import triangulate_polygon  # noqa: F401
from .adapters import Rhino3dmAdapter, RhinoCommonAdapter  # noqa: F401
from .curves import weld_points
from .edges import check_watertight, naked_edge_at, naked_edges_of  # noqa: F401
from .halves import half_side, mirror_copy, mirror_half  # noqa: F401
from .records import Context, NakedEdge, Patch, SampledMesh  # noqa: F401
from .resolution import (DEFAULT_MAX_ANGLE, DEFAULT_REL_TOLERANCE, PRESETS,  # noqa: F401
                         Resolution, add_resolution_arguments, parse_resolution,
                         resolution_from_args)
from .topology import orient_patches, orient_shells
from ..units import parse_length  # noqa: F401 -- the resolution options' lengths


def sample_component(objects, adapter, resolution, join_tol=None, source=None, notes=None):
    """The pipeline: one component's Breps and meshes into one SampledMesh.

    Parameters
    ----------
    objects : list of (kind, geometry, label)
        ``kind`` "brep" or "mesh".
    adapter : Rhino3dmAdapter or RhinoCommonAdapter
    resolution : Resolution
        In model units.
    join_tol : float, optional
        Model units; default 1e-7 × the component size.
    source : str, optional
    notes : list, optional

    Returns
    -------
    SampledMesh
    """
    breps = [(g, label) for kind, g, label in objects if kind == "brep"]
    meshes = [(g, label) for kind, g, label in objects if kind != "brep"]
    notes = [] if notes is None else notes
    ctx = Context(adapter, resolution, source, notes)
    records, lo, hi = topology.read_breps(adapter, breps)
    closed = [k for k, r in enumerate(records) if len(r.uses) and np.all(r.uses == 2)]
    if len(objects) > 1 and closed:
        return _closed_apart(objects, closed, adapter, resolution, join_tol, source, notes)
    mesh_data = meshers.mesh_objects(adapter, meshes)
    ctx.jobs = planning.face_jobs(records, topology.reader(adapter))
    ctx.tol = planning.tolerances(lo, hi, mesh_data, ctx.jobs, resolution, join_tol)
    topology.build(ctx, records)
    planning.plan_faces(ctx)
    edges.sample_edges(ctx)
    tris, patch, patches = [], [], []
    for job in ctx.jobs:
        t = meshers.mesh_face(ctx, job)
        if job.reversed:
            t = t[:, ::-1]
        job.patch = len(patches)
        patches.append(Patch(job.label, job.brep, job.index, job.kind))
        tris.append(t)
        patch.append(np.full(len(t), job.patch, dtype=np.int64))
    for geom, label, (v, f) in mesh_data:
        off = len(ctx.pool)
        ctx.pool.extend(list(v))
        tris.append(f + off)
        patch.append(np.full(len(f), len(patches), dtype=np.int64))
        patches.append(Patch(label, -1, -1, "mesh"))
    P = np.array(ctx.pool, float).reshape(-1, 3)
    F = np.concatenate(tris).astype(np.int64) if tris else np.zeros((0, 3), np.int64)
    PA = np.concatenate(patch) if patch else np.zeros(0, np.int64)
    return finish(ctx, P, F, PA, patches, meshes)


def _closed_apart(objects, closed, adapter, resolution, join_tol, source, notes):
    """The component's closed Breps each sampled alone, the other objects together: one
    SampledMesh of their shells, side by side.

    Rhino's Join joins naked edges only, so a closed Brep joins nothing: two closed Breps
    of one name that touch face to face stay two closed shells, as they are under two
    names. Sampled together, their touching faces welded into coincident triangles (edges
    of four faces, and a false "faces were flipped" note).
    """
    brep_at = [k for k, (kind, _, _) in enumerate(objects) if kind == "brep"]
    alone = {brep_at[k] for k in closed}
    groups = [[k for k in range(len(objects)) if k not in alone]] + [[k] for k in sorted(alone)]
    V, F, PA, patches, naked, flips = [], [], [], [], [], [0, 0]
    off = 0
    for ks in groups:
        if not ks:
            continue
        # Brep indices of the group's patches and naked edges back to the component's.
        bmap = [brep_at.index(k) for k in ks if objects[k][0] == "brep"]
        m = sample_component([objects[k] for k in ks], adapter, resolution, join_tol,
                             source, notes)
        V.append(m.vertices)
        F.append(m.faces + off)
        PA.append(m.patch + len(patches))
        patches.extend(p._replace(brep=bmap[p.brep]) if p.brep >= 0 else p
                       for p in m.patches)
        naked.extend(NakedEdge(e.object, bmap[e.brep] if e.brep >= 0 else e.brep, e.edge,
                               e.points) for e in m.naked_edges)
        flips[0] += m.face_flips
        flips[1] += m.shell_flips
        off += len(m.vertices)
    out = SampledMesh(np.concatenate(V), np.concatenate(F), np.concatenate(PA), patches,
                      naked, notes)
    out.face_flips, out.shell_flips = flips
    return out


def finish(ctx, P, F, PA, patches, meshes):
    """Weld, drop degenerate triangles, orient patches and shells: the SampledMesh.

    Parameters
    ----------
    ctx : Context
    P : ndarray, shape (N, 3)
        The point pool.
    F : ndarray of int, shape (T, 3)
    PA : ndarray of int, shape (T,)
        Patch of each triangle.
    patches : list of Patch
    meshes : list of (mesh, label)
        The mesh objects (their points are welded at the join tolerance).

    Returns
    -------
    SampledMesh
    """
    notes = ctx.notes
    # Weld near-coincident points: at the join tolerance only where mesh objects must
    # meet the sampled surfaces; the sampler's own points are shared by id already, and
    # a coarse weld could merge close samples next to a pole.
    lab = weld_points(P, ctx.tol.join if meshes else 1e-9 * ctx.tol.size)
    F = lab[F]
    ok = (F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2])
    F, PA = F[ok], PA[ok]
    used = np.unique(F.reshape(-1))
    remap = np.full(len(P), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    V = P[used]
    F = remap[F]
    F, flipped = orient_patches(V, F, PA, return_mask=True)
    # Separate surfaces may face any way; inside one polysurface it is worth a note.
    for bi, b in enumerate(ctx.topo.breps):
        mine = [k for k, p in enumerate(patches) if p[1] == bi and p[3] != "mesh"]
        fl = [k for k in mine if k < len(flipped) and flipped[k]]
        if fl and len(fl) < len(mine):
            note(notes, '%s: object "%s": %d of its %d faces had normals opposite to '
                        'their neighbours and were flipped to match'
                 % (ctx.source or "model", b.label, len(fl), len(mine)))
    F, inward = orient_shells(V, F, return_count=True)
    naked = edges.naked_edges(ctx, meshes, V, F)
    out = SampledMesh(V, F, PA, patches, naked, notes)
    # For checks: faces flipped to agree with neighbours, shells turned outward.
    out.face_flips = int(np.count_nonzero(flipped))
    out.shell_flips = inward
    return out


def sample_objects(objects, adapter, resolution=None, join_tolerance=None, source=None):
    """Sample the objects of one component into one triangle mesh.

    Parameters
    ----------
    objects : list of (kind, geometry, label)
        ``kind`` is "brep", "surface" (converted with the adapter) or "mesh"; ``label``
        names the object in messages. Breps of one list are joined where their naked edges
        coincide (within ``join_tolerance``), so separate surfaces of one hull become one
        watertight mesh.
    adapter : Rhino3dmAdapter or RhinoCommonAdapter
    resolution : Resolution, str or dict, optional
        In the geometry's own units (see :meth:`Resolution.scaled`).
    join_tolerance : float, optional
        Points, vertices and edges closer than this are one (model units; the file's
        absolute tolerance is a good value). Default 1e-7 × the component size.
    source : str, optional
        File name for messages.

    Returns
    -------
    SampledMesh
    """
    res = resolution if isinstance(resolution, Resolution) else parse_resolution(resolution)
    objs = []
    for kind, geom, label in objects:
        if kind == "surface":
            b = adapter.brep_from_surface(geom)
            if b is None:
                raise TrihydroError('%s: object "%s": the surface cannot be turned into a '
                                    'Brep (is it valid?)' % (source or "model", label))
            objs.append(("brep", b, label))
        elif kind in ("brep", "mesh"):
            objs.append((kind, geom, label))
        else:
            raise TrihydroError("sampler: unknown object kind %r" % kind)
    m = sample_component(objs, adapter, res, join_tolerance, source, [])
    if len(m.faces) == 0:
        # Every triangle degenerate or welded away: an object no larger than the join
        # tolerance (a 1 µm sphere in a file of 1 mm tolerance).
        size = _objects_size(objs)
        raise TrihydroError(
            '%s: %s sample to no triangles: %s across (model units), against a join '
            "tolerance of %s; model it larger, or in a smaller unit or tolerance"
            % (source or "model", ", ".join('"%s"' % lb for _, _, lb in objs),
               "%.3g" % size if size is not None else "too small",
               "%.3g" % join_tolerance if join_tolerance else "1e-7 x its size"))
    return m


def _objects_size(objs):
    """Largest bounding-box diagonal of the objects (model units), or None."""
    size = None
    for _, g, _ in objs:
        try:
            bb = g.GetBoundingBox()
            d = math.dist((bb.Min.X, bb.Min.Y, bb.Min.Z), (bb.Max.X, bb.Max.Y, bb.Max.Z))
        except Exception:          # noqa: BLE001 -- an adapter object without a box
            continue
        size = d if size is None else max(size, d)
    return size


def sample_brep(brep, adapter, resolution=None, label="brep", join_tolerance=None,
                source=None):
    """Sample one Brep (see :func:`sample_objects`)."""
    return sample_objects([("brep", brep, label)], adapter, resolution, join_tolerance, source)