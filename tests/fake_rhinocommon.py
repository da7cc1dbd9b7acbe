"""A stand-in for RhinoCommon (``Rhino.Geometry``), for tests that run without Rhino.

Two things live here:

1. :func:`wrap` turns rhino3dm objects into objects with RhinoCommon's spellings: collections
   with ``Count`` (and no ``len``), iterable points, ``Vector3d.Length`` as a property,
   ``BrepTrim.Edge`` / ``IsReversed()`` / ``StartVertex``, ``BrepEdge.EdgeIndex``, mesh faces
   as ``MeshFace`` structs, ``BrepFace.NormalAt`` that follows the face orientation (as
   RhinoCommon's does), and ``BrepFace.ToNurbsSurface`` whose control points are
   ``ControlPoint`` structs (Euclidean ``Location`` and ``Weight``; rhino3dm's are
   homogeneous 4D points). Sampling a wrapped Brep with
   :class:`trihydro.nurbs.sampler.RhinoCommonAdapter` must give bit for bit the mesh that rhino3dm
   gives: that shows the sampler only uses the shared subset of the two APIs.
2. :func:`trimmed_cylinder` builds an analytic Brep, in the same RhinoCommon spelling,
   that rhino3dm cannot make: a cylinder whose side is a *curved trimmed face* (cut by an
   inclined plane), with a planar bottom cap and an inclined elliptical top cap. Its volume
   is exactly π R² h (the inclined cut averages out), so the (u, v) pull-back path of the
   sampler can be checked against a closed form. It can carry a render mesh.

This module is the "geometry" namespace handed to the adapter: it defines ``BrepLoopType``
and ``MeshType`` like ``Rhino.Geometry`` does.
"""
from __future__ import annotations

import math



class _Enum:
    def __init__(self, owner, name):
        self.owner, self.name = owner, name

    def __eq__(self, other):
        return isinstance(other, _Enum) and (self.owner, self.name) == (other.owner, other.name)

    def __hash__(self):
        return hash((self.owner, self.name))

    def __repr__(self):
        return "%s.%s" % (self.owner, self.name)


class BrepLoopType:
    Unknown = _Enum("BrepLoopType", "Unknown")
    Outer = _Enum("BrepLoopType", "Outer")
    Inner = _Enum("BrepLoopType", "Inner")
    Slit = _Enum("BrepLoopType", "Slit")


class MeshType:
    Default = _Enum("MeshType", "Default")
    Render = _Enum("MeshType", "Render")
    Analysis = _Enum("MeshType", "Analysis")


class Point3d:
    """RhinoCommon-like point: X, Y, Z properties, and iterable (as under Python.NET)."""

    __slots__ = ("X", "Y", "Z")

    def __init__(self, x, y, z):
        self.X, self.Y, self.Z = float(x), float(y), float(z)

    def __iter__(self):
        return iter((self.X, self.Y, self.Z))

    def __getitem__(self, i):
        return (self.X, self.Y, self.Z)[i]


Point3f = Point3d


class Vector3d(Point3d):
    @property
    def Length(self):            # a property in RhinoCommon, a method in rhino3dm
        return math.sqrt(self.X ** 2 + self.Y ** 2 + self.Z ** 2)


class Interval:
    __slots__ = ("T0", "T1")

    def __init__(self, t0, t1):
        self.T0, self.T1 = float(t0), float(t1)

    @property
    def Min(self):
        return min(self.T0, self.T1)

    @property
    def Max(self):
        return max(self.T0, self.T1)


class _List:
    """A .NET-style list: Count and an indexer, iterable, but no len()."""

    def __init__(self, items):
        self._items = list(items)

    @property
    def Count(self):
        return len(self._items)

    def __getitem__(self, i):
        if not 0 <= i < len(self._items):
            raise IndexError(i)
        return self._items[i]

    def __iter__(self):
        return iter(self._items)


def _p(p):
    return Point3d(p.X, p.Y, p.Z)


# --------------------------------------------------------------------------------------
# Wrappers over rhino3dm
# --------------------------------------------------------------------------------------

class NurbsCurve:
    def __init__(self, knots, degree):
        self.Knots = _List(knots)
        self.Degree = degree


class BrepVertex:
    def __init__(self, index, location):
        self.VertexIndex = index
        self.Location = location


class BrepEdge:
    def __init__(self, edge, index):
        self._e = edge
        self.EdgeIndex = index

    @property
    def Domain(self):
        d = self._e.Domain
        return Interval(d.T0, d.T1)

    def PointAt(self, t):
        return _p(self._e.PointAt(t))

    def ToNurbsCurve(self):
        nc = self._e.ToNurbsCurve()
        k = nc.Knots
        return NurbsCurve([k[i] for i in range(len(k))], nc.Degree)


class BrepTrim:
    def __init__(self, trim, brep):
        self._t = trim
        self._b = brep

    @property
    def Edge(self):
        i = self._t.EdgeIndex
        return None if i < 0 else self._b.Edges[i]

    def IsReversed(self):        # a method in RhinoCommon, a property in rhino3dm
        return bool(self._t.IsReversed)

    @property
    def StartVertex(self):
        return self._b.Vertices[self._t.StartVertexIndex]

    @property
    def EndVertex(self):
        return self._b.Vertices[self._t.EndVertexIndex]


class BrepLoop:
    def __init__(self, loop, brep):
        import rhino3dm
        t = loop.LoopType
        self.LoopType = (BrepLoopType.Outer if t == rhino3dm.BrepLoopType.Outer else
                         BrepLoopType.Inner if t == rhino3dm.BrepLoopType.Inner else
                         BrepLoopType.Unknown)
        self.Trims = _List(BrepTrim(loop.Trims[j], brep) for j in range(loop.TrimCount))


class BrepFace:
    def __init__(self, face, brep, index):
        self._f = face
        self.FaceIndex = index
        self.Loops = _List(BrepLoop(face.Loops[i], brep) for i in range(len(face.Loops)))
        self._render = None

    def Domain(self, direction):
        d = self._f.Domain(direction)
        return Interval(d.T0, d.T1)

    def PointAt(self, u, v):
        return _p(self._f.PointAt(u, v))

    def NormalAt(self, u, v):
        # RhinoCommon's BrepFace.NormalAt follows the face orientation; rhino3dm's does not.
        n = self._f.NormalAt(u, v)
        s = -1.0 if self._f.OrientationIsReversed else 1.0
        return Vector3d(s * n.X, s * n.Y, s * n.Z)

    def GetSpanVector(self, direction):
        return list(self._f.GetSpanVector(direction))     # a .NET double[]

    @property
    def OrientationIsReversed(self):
        return self._f.OrientationIsReversed

    def GetMesh(self, mesh_type):
        import rhino3dm
        if mesh_type != MeshType.Render:
            return None
        m = self._f.GetMesh(rhino3dm.MeshType.Render)
        return None if m is None else Mesh.from_rhino3dm(m)

    def ToNurbsSurface(self):
        ns = self._f.ToNurbsSurface()
        return None if ns is None else NurbsSurface(ns)

    def GetNurbsFormParameterFromSurfaceParameter(self, u, v):
        # (bool, nurbsS, nurbsT): the out parameters as Python.NET returns them.
        ok, s, t = self._f.GetNurbsFormParameterFromSurfaceParameter(u, v)
        return bool(ok), float(s), float(t)


class ControlPoint:
    """RhinoCommon's ControlPoint: the Euclidean ``Location`` and its ``Weight``."""

    __slots__ = ("Location", "Weight")

    def __init__(self, location, weight):
        self.Location, self.Weight = location, float(weight)


class NurbsSurfacePointList:
    def __init__(self, points):
        self._pl = points

    @property
    def CountU(self):
        return self._pl.CountU

    @property
    def CountV(self):
        return self._pl.CountV

    def GetControlPoint(self, u, v):
        # rhino3dm gives the homogeneous (x w, y w, z w, w); RhinoCommon the location.
        q = self._pl.GetControlPoint(u, v)
        return ControlPoint(Point3d(q.X / q.W, q.Y / q.W, q.Z / q.W), q.W)


class NurbsSurface:
    def __init__(self, ns):
        self._ns = ns
        self.Points = NurbsSurfacePointList(ns.Points)
        self.KnotsU = _List(ns.KnotsU[i] for i in range(len(ns.KnotsU)))
        self.KnotsV = _List(ns.KnotsV[i] for i in range(len(ns.KnotsV)))

    def Degree(self, direction):
        return self._ns.Degree(direction)


class Brep:
    def __init__(self, brep):
        self._b = brep
        self.Vertices = _List(BrepVertex(i, _p(brep.Vertices[i].Location))
                              for i in range(len(brep.Vertices)))
        self.Edges = _List(BrepEdge(brep.Edges[i], i) for i in range(len(brep.Edges)))
        self.Faces = _List(BrepFace(brep.Faces[i], self, i) for i in range(len(brep.Faces)))

    @staticmethod
    def CreateFromSurface(surface):
        import rhino3dm
        return Brep(rhino3dm.Brep.CreateFromSurface(surface))


class MeshFace:
    __slots__ = ("A", "B", "C", "D")

    def __init__(self, a, b, c, d):
        self.A, self.B, self.C, self.D = a, b, c, d

    @property
    def IsQuad(self):
        return self.C != self.D

    @property
    def IsTriangle(self):
        return self.C == self.D


class Mesh:
    def __init__(self, vertices, faces):
        self.Vertices = _List(Point3d(*p) for p in vertices)
        self.Faces = _List(MeshFace(*f) for f in faces)

    @classmethod
    def from_rhino3dm(cls, m):
        vl = m.Vertices
        v = [(vl[i].X, vl[i].Y, vl[i].Z) for i in range(len(vl))]
        fl = m.Faces
        return cls(v, [tuple(fl[i]) for i in range(len(fl))])


def wrap(obj):
    """A RhinoCommon-spelled wrapper of a rhino3dm Brep or Mesh."""
    import rhino3dm
    if isinstance(obj, rhino3dm.Brep):
        return Brep(obj)
    if isinstance(obj, rhino3dm.Mesh):
        return Mesh.from_rhino3dm(obj)
    raise TypeError("cannot wrap %r" % type(obj))


# --------------------------------------------------------------------------------------
# An analytic Brep with a curved trimmed face
# --------------------------------------------------------------------------------------

class _Curve:
    def __init__(self, f, t0, t1, knots=None):
        self._f, self._t0, self._t1 = f, t0, t1
        self._knots = knots if knots is not None else [t0, t1]
        self.EdgeIndex = -1

    @property
    def Domain(self):
        return Interval(self._t0, self._t1)

    def PointAt(self, t):
        return Point3d(*self._f(t))

    def ToNurbsCurve(self):
        return NurbsCurve(self._knots, 3)


class _Trim:
    def __init__(self, edge, reversed_, sv, ev):
        self.Edge, self._rev, self.StartVertex, self.EndVertex = edge, reversed_, sv, ev

    def IsReversed(self):
        return self._rev


class _Loop:
    def __init__(self, kind, trims):
        self.LoopType = kind
        self.Trims = _List(trims)


class _Face:
    def __init__(self, f, dom, spans, loops, reversed_=False, render=None):
        self._f, self._dom, self._spans = f, dom, spans
        self.Loops = _List(loops)
        self.OrientationIsReversed = reversed_
        self._render = render

    def Domain(self, d):
        return Interval(*self._dom[d])

    def PointAt(self, u, v):
        return Point3d(*self._f(u, v))

    def NormalAt(self, u, v):
        raise NotImplementedError("the sampler must not need normals")

    def GetSpanVector(self, d):
        return list(self._spans[d])

    def GetMesh(self, mesh_type):
        return self._render if mesh_type == MeshType.Render else None


class _Brep:
    def __init__(self, vertices, edges, faces):
        self.Vertices = _List(vertices)
        self.Edges = _List(edges)
        self.Faces = _List(faces)


def trimmed_cylinder(R=1.0, h=2.0, slope=0.4, H=None, render_mesh=None):
    """Cylinder x² + y² = R², from z = 0 up to the inclined plane z = h + slope·x.

    Faces: the side (a cylinder surface over u ∈ [0, 2π], v ∈ [0, H], trimmed by the curve
    v = h + slope·R·cos u), a flat bottom disc, and the inclined elliptical top. Volume
    π R² h exactly.

    Parameters
    ----------
    R, h, slope : float
    H : float, optional
        Height of the untrimmed side surface (default h + |slope|·R + 1).
    render_mesh : {None, "side"}
        "side" gives the side face a render mesh (a structured mesh of the trimmed region).
    """
    if H is None:
        H = h + abs(slope) * R + 1.0
    tau = 2 * math.pi
    top = lambda u: h + slope * R * math.cos(u)          # noqa: E731
    side_f = lambda u, v: (R * math.cos(u), R * math.sin(u), v)   # noqa: E731
    v0 = BrepVertex(0, Point3d(R, 0, 0))
    v1 = BrepVertex(1, Point3d(R, 0, top(0.0)))
    quarter = [i * tau / 4 for i in range(5)]
    # Edges: bottom circle, seam line, top ellipse (as a curve in 3D).
    e_bot = _Curve(lambda t: (R * math.cos(t), R * math.sin(t), 0.0), 0.0, tau, quarter)
    e_seam = _Curve(lambda t: (R, 0.0, t), 0.0, top(0.0))
    e_top = _Curve(lambda t: (R * math.cos(t), R * math.sin(t), top(t)), 0.0, tau, quarter)
    for i, e in enumerate((e_bot, e_seam, e_top)):
        e.EdgeIndex = i
    # Side: S = bottom circle, E = seam (u = 2π) upward, then the top curve backwards, then
    # the seam (u = 0) downward. Counter-clockwise in (u, v).
    side_loop = _Loop(BrepLoopType.Outer, [
        _Trim(e_bot, False, v0, v0), _Trim(e_seam, False, v0, v1),
        _Trim(e_top, True, v1, v1), _Trim(e_seam, True, v1, v0)])
    mesh = None
    if render_mesh == "side":
        nu, nv = 64, 6
        verts, faces = [], []
        for i in range(nu + 1):
            u = tau * i / nu
            for j in range(nv + 1):
                verts.append(side_f(u, top(u) * j / nv))
        for i in range(nu):
            for j in range(nv):
                a = i * (nv + 1) + j
                b = (i + 1) * (nv + 1) + j
                faces.append((a, b, b + 1, a + 1))
        mesh = Mesh(verts, faces)
    side = _Face(side_f, [(0.0, tau), (0.0, H)], [quarter, [0.0, H]], [side_loop],
                 render=mesh)
    # Bottom disc: plane z = 0 with parameters (x, y); its loop is the circle, which runs
    # counter-clockwise seen from +z, so the face is reversed to point down.
    bot = _Face(lambda u, v: (u, v, 0.0), [(-R, R), (-R, R)], [[-R, R], [-R, R]],
                [_Loop(BrepLoopType.Outer, [_Trim(e_bot, False, v0, v0)])], reversed_=True)
    # Top: the plane z = h + slope·x with parameters (x, y); counter-clockwise seen from
    # above, outward normal up.
    topf = _Face(lambda u, v: (u, v, h + slope * u), [(-R, R), (-R, R)], [[-R, R], [-R, R]],
                 [_Loop(BrepLoopType.Outer, [_Trim(e_top, False, v1, v1)])])
    return _Brep([v0, v1], [e_bot, e_seam, e_top], [side, bot, topf])
