"""Adapters: the only place that knows which library the objects come from.

The sampler calls the geometry API that rhino3dm and RhinoCommon share on the surfaces
themselves (``face.Domain(d)``, ``face.PointAt(u, v)``, ``face.GetSpanVector(d)``,
``face.OrientationIsReversed``, ``edge.Domain``, ``edge.PointAt(t)``). Where the two
differ (list access, trims, knots, meshes, enums, the control points of a face's NURBS
form) it asks an adapter:
:class:`Rhino3dmAdapter` (headless) or :class:`RhinoCommonAdapter` (inside Rhino). Neither
library is imported here; the caller passes the module.
"""
from __future__ import annotations

import operator

import numpy as np

from .curves import xyz


class Rhino3dmAdapter:
    """Talks to rhino3dm (headless). ``module`` is the imported ``rhino3dm`` module."""

    name = "rhino3dm"

    def __init__(self, module):
        """Over the library module (rhino3dm, or Rhino.Geometry)."""
        self.m = module

    def faces(self, brep):
        """The Brep's faces, as a list."""
        fl = brep.Faces
        return [fl[i] for i in range(len(fl))]

    def point_reader(self):
        """p -> (x, y, z) of a Point3d: its ``Encode()`` dict, one call where three
        attribute reads take longer (the same floats; 15 % of an evaluation)."""
        return _encoded_xyz if hasattr(self.m.Point3d, "Encode") else xyz

    def edges(self, brep):
        """The Brep's edges (curves), as a list."""
        el = brep.Edges
        return [el[i] for i in range(len(el))]

    def vertices(self, brep):
        """The Brep's vertex locations, [(x, y, z)]."""
        vl = brep.Vertices
        out = []
        for i in range(len(vl)):
            p = vl[i].Location
            out.append((p.X, p.Y, p.Z))
        return out

    def loops(self, face):
        """[(kind, [trim, ...]), ...] with kind "outer", "inner" or "other"."""
        out = []
        ll = face.Loops
        for i in range(len(ll)):
            lp = ll[i]
            t = lp.LoopType
            kind = ("outer" if t == self.m.BrepLoopType.Outer else
                    "inner" if t == self.m.BrepLoopType.Inner else "other")
            tl = lp.Trims
            out.append((kind, [tl[j] for j in range(lp.TrimCount)]))
        return out

    def trim(self, trim):
        """(edge index or -1 when singular, reversed, start vertex, end vertex)."""
        return (int(trim.EdgeIndex), bool(trim.IsReversed), int(trim.StartVertexIndex),
                int(trim.EndVertexIndex))

    def curve_breaks(self, curve):
        """Distinct knot values of a curve's NURBS form (its span breaks)."""
        nc = curve.ToNurbsCurve()
        if nc is None:
            return []
        k = nc.Knots
        return [k[i] for i in range(len(k))]

    def render_mesh(self, face):
        """The face's render mesh saved in the file, or None."""
        try:
            return face.GetMesh(self.m.MeshType.Render)
        except Exception:            # noqa: BLE001 -- a face without a mesh is normal
            return None

    def nurbs_form(self, face):
        """(knots u, knots v, degree u, degree v, P (nu, nv, 3), w (nu, nv)), or None.

        rhino3dm's control points are homogeneous (x w, y w, z w, w).
        """
        try:
            ns = face.ToNurbsSurface()
            pl = ns.Points
            cu, cv = pl.CountU, pl.CountV
            H = np.array([[_xyzw(pl.GetControlPoint(i, j)) for j in range(cv)]
                          for i in range(cu)], float).reshape(cu, cv, 4)
            ku = [ns.KnotsU[i] for i in range(len(ns.KnotsU))]
            kv = [ns.KnotsV[i] for i in range(len(ns.KnotsV))]
            return ku, kv, ns.Degree(0), ns.Degree(1), H[:, :, :3] / H[:, :, 3:], H[:, :, 3]
        except Exception:            # noqa: BLE001 -- no NURBS form: evaluate point by point
            return None

    def nurbs_parameter(self, face, u, v):
        """The parameters (s, t) of the face's NURBS form at its own (u, v), or None."""
        return _nurbs_parameter(face, u, v)

    def mesh_arrays(self, mesh):
        """Vertices (N, 3) and triangles (T, 3) of a mesh; quads split along 0-2."""
        vl = mesh.Vertices
        v = np.array([(p.X, p.Y, p.Z) for p in (vl[i] for i in range(len(vl)))], float)
        fl = mesh.Faces
        quads = np.array([fl[i] for i in range(len(fl))], dtype=np.int64).reshape(-1, 4)
        return v.reshape(-1, 3), split_quads(quads)

    def brep_from_surface(self, surface):
        """A one-face Brep of a surface (None if it is invalid)."""
        return self.m.Brep.CreateFromSurface(surface)


class RhinoCommonAdapter:
    """Talks to RhinoCommon (inside Rhino). ``geometry`` is the ``Rhino.Geometry`` namespace.

    RhinoCommon spells some things differently from rhino3dm: collections have ``Count``,
    a trim has ``Edge`` (None when singular), ``IsReversed()`` is a method and its vertices
    are objects; mesh faces are ``MeshFace`` structs with ``A, B, C, D``.
    """

    name = "RhinoCommon"

    def __init__(self, geometry):
        """Over the library module (rhino3dm, or Rhino.Geometry)."""
        self.g = geometry

    def faces(self, brep):
        """The Brep's faces, as a list."""
        fl = brep.Faces
        return [fl[i] for i in range(fl.Count)]

    def point_reader(self):
        """p -> (x, y, z) of a Point3d."""
        return xyz

    def edges(self, brep):
        """The Brep's edges (curves), as a list."""
        el = brep.Edges
        return [el[i] for i in range(el.Count)]

    def vertices(self, brep):
        """The Brep's vertex locations, [(x, y, z)]."""
        vl = brep.Vertices
        out = []
        for i in range(vl.Count):
            p = vl[i].Location
            out.append((p.X, p.Y, p.Z))
        return out

    def loops(self, face):
        """[(kind, [trim, ...]), ...] with kind "outer", "inner" or "other"."""
        out = []
        ll = face.Loops
        for i in range(ll.Count):
            lp = ll[i]
            t = lp.LoopType
            kind = ("outer" if t == self.g.BrepLoopType.Outer else
                    "inner" if t == self.g.BrepLoopType.Inner else "other")
            tl = lp.Trims
            out.append((kind, [tl[j] for j in range(tl.Count)]))
        return out

    def trim(self, trim):
        """(edge index or -1 when singular, reversed, start vertex, end vertex)."""
        e = trim.Edge
        return (-1 if e is None else int(e.EdgeIndex), bool(trim.IsReversed()),
                int(trim.StartVertex.VertexIndex), int(trim.EndVertex.VertexIndex))

    def curve_breaks(self, curve):
        """Distinct knot values of a curve's NURBS form (its span breaks)."""
        nc = curve.ToNurbsCurve()
        if nc is None:
            return []
        k = nc.Knots
        return [k[i] for i in range(k.Count)]

    def render_mesh(self, face):
        """The face's render mesh saved in the file, or None."""
        try:
            return face.GetMesh(self.g.MeshType.Render)
        except Exception:            # noqa: BLE001
            return None

    def nurbs_form(self, face):
        """(knots u, knots v, degree u, degree v, P (nu, nv, 3), w (nu, nv)), or None.

        RhinoCommon's ``ControlPoint`` has the Euclidean ``Location`` and its ``Weight``.
        """
        try:
            ns = face.ToNurbsSurface()
            pl = ns.Points
            cu, cv = pl.CountU, pl.CountV
            cps = [[pl.GetControlPoint(i, j) for j in range(cv)] for i in range(cu)]
            P = np.array([[xyz(c.Location) for c in row] for row in cps], float)
            w = np.array([[c.Weight for c in row] for row in cps], float)
            ku = [ns.KnotsU[i] for i in range(ns.KnotsU.Count)]
            kv = [ns.KnotsV[i] for i in range(ns.KnotsV.Count)]
            return ku, kv, ns.Degree(0), ns.Degree(1), P.reshape(cu, cv, 3), w.reshape(cu, cv)
        except Exception:            # noqa: BLE001 -- no NURBS form: evaluate point by point
            return None

    def nurbs_parameter(self, face, u, v):
        """The parameters (s, t) of the face's NURBS form at its own (u, v), or None."""
        return _nurbs_parameter(face, u, v)

    def mesh_arrays(self, mesh):
        """Vertices (N, 3) and triangles (T, 3) of a mesh; quads split along 0-2."""
        vl = mesh.Vertices
        v = np.array([(p.X, p.Y, p.Z) for p in (vl[i] for i in range(vl.Count))], float)
        fl = mesh.Faces
        rows = []
        for i in range(fl.Count):
            f = fl[i]
            rows.append((f.A, f.B, f.C, f.D) if f.IsQuad else (f.A, f.B, f.C, f.C))
        quads = np.array(rows, dtype=np.int64).reshape(-1, 4)
        return v.reshape(-1, 3), split_quads(quads)

    def brep_from_surface(self, surface):
        """A one-face Brep of a surface (None if it is invalid)."""
        return self.g.Brep.CreateFromSurface(surface)


def _nurbs_parameter(face, u, v):
    """``GetNurbsFormParameterFromSurfaceParameter``, spelt alike in rhino3dm and
    RhinoCommon (Python.NET returns the out parameters): (s, t), or None."""
    try:
        ok, s, t = face.GetNurbsFormParameterFromSurfaceParameter(u, v)
    except Exception:            # noqa: BLE001 -- no such map: no NURBS evaluation
        return None
    return (float(s), float(t)) if ok else None


_XYZ = operator.itemgetter("X", "Y", "Z")


def _encoded_xyz(p):
    """(x, y, z) of a rhino3dm point, from its ``Encode()`` dict."""
    return _XYZ(p.Encode())


def _xyzw(p):
    """(x, y, z, w) of a 4D point."""
    return (p.X, p.Y, p.Z, p.W)


def split_quads(quads):
    """Triangles of (a, b, c, d) faces; a triangle has c == d."""
    if len(quads) == 0:
        return np.zeros((0, 3), dtype=np.int64)
    t1 = quads[:, [0, 1, 2]]
    isq = quads[:, 2] != quads[:, 3]
    t2 = quads[isq][:, [0, 2, 3]]
    return np.concatenate([t1, t2])
