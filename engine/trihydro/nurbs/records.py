"""The sampler's records: what each stage of :mod:`trihydro.nurbs.sampler` hands the next.

- :class:`Trim`, :class:`LoopItem` and :class:`BrepRecord`: a Brep as the adapter read it,
  and the boundary of a face in logical edges and vertices;
- :class:`Piece`, :class:`LogicalEdge` and :class:`Topology`: the joined topology of one
  component (:mod:`trihydro.nurbs.topology`);
- :class:`FaceJob`: one face, planned (:mod:`trihydro.nurbs.planning`);
- :class:`Tolerances`: every size and tolerance of one component, computed once;
- :class:`Context`: the point pool and the records above, for the stages that follow;
- :class:`SampledMesh`, :class:`NakedEdge` and :class:`Patch`: the result.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, NamedTuple, Optional, Tuple

import numpy as np

from .curves import xyz


def fmt_point(p):
    """"(x, y, z)" of a point, 4 significant digits."""
    return "(%.4g, %.4g, %.4g)" % tuple(float(x) for x in p)


class NakedEdge:
    """An edge used by one face only: a gap in the surface.

    Attributes
    ----------
    object : str
        The object's label (file object name or id).
    brep : int
        Index of the Brep among those sampled for the component (-1 for a mesh object).
    edge : int
        Brep edge index in that Brep (-1 for a mesh object).
    points : ndarray, shape (K, 3)
        Its samples, in the mesh's units.
    """

    __slots__ = ("object", "brep", "edge", "points")

    def __init__(self, obj, brep, edge, points):
        """A naked edge of object ``obj`` (Brep ``brep``, edge ``edge``) along ``points``."""
        self.object = obj
        self.brep = brep
        self.edge = edge
        self.points = np.asarray(points, float).reshape(-1, 3)

    @property
    def zmin(self):
        """Lowest z of its points."""
        return float(self.points[:, 2].min())

    @property
    def zmax(self):
        """Highest z of its points."""
        return float(self.points[:, 2].max())

    @property
    def midpoint(self):
        """Its middle sample."""
        return self.points[len(self.points) // 2]

    def describe(self):
        """For messages: the object, the edge, its ends and its z range."""
        what = ('object "%s"' % self.object) if self.edge < 0 else (
            'object "%s" edge %d' % (self.object, self.edge))
        return "%s from %s to %s (z %.4g to %.4g)" % (
            what, fmt_point(self.points[0]), fmt_point(self.points[-1]), self.zmin, self.zmax)

    def scaled(self, factor):
        """A copy with its points × factor."""
        return NakedEdge(self.object, self.brep, self.edge, self.points * factor)

    def mirrored(self):
        """Its twin mirrored about y = 0 (object label + " (mirror)")."""
        p = self.points.copy()
        p[:, 1] *= -1
        return NakedEdge(self.object + " (mirror)", self.brep, self.edge, p)

    def __repr__(self):
        """NakedEdge(description)."""
        return "NakedEdge(%s)" % self.describe()


class SampledMesh:
    """The triangles of one component, with where each came from.

    Attributes
    ----------
    vertices : ndarray, shape (N, 3)
    faces : ndarray of int, shape (T, 3)
        Counter-clockwise seen from outside (outward normals) for closed shells.
    patch : ndarray of int, shape (T,)
        Index into ``patches`` of the face each triangle came from.
    patches : list of tuple
        (object label, Brep index, face index, how it was meshed: "grid", "planar", "uv",
        "render" or "mesh").
    naked_edges : list of NakedEdge
    notes : list of str
    """

    def __init__(self, vertices, faces, patch=None, patches=None, naked_edges=None,
                 notes=None):
        """Arrays as given; ``patches`` as :class:`Patch` records."""
        self.vertices = np.asarray(vertices, float).reshape(-1, 3)
        self.faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        self.patch = (np.zeros(len(self.faces), dtype=np.int64) if patch is None
                      else np.asarray(patch, dtype=np.int64))
        self.patches = [p if isinstance(p, Patch) else Patch(*p) for p in (patches or [])]
        self.naked_edges = list(naked_edges or [])
        self.notes = list(notes or [])
        self.face_flips = 0
        self.shell_flips = 0

    @property
    def is_closed(self):
        """No naked edges."""
        return not self.naked_edges

    def volume(self):
        """Signed volume Σ r0 · (r1 × r2) / 6 (exact for a closed mesh)."""
        if len(self.faces) == 0:
            return 0.0
        r = self.vertices[self.faces] - self.vertices.mean(axis=0)
        return float(np.einsum("ij,ij->", r[:, 0], np.cross(r[:, 1], r[:, 2])) / 6.0)

    def scaled(self, factor):
        """A copy with coordinates (and naked edges) × factor."""
        return SampledMesh(self.vertices * factor, self.faces, self.patch, self.patches,
                           [e.scaled(factor) for e in self.naked_edges], self.notes)

    def __repr__(self):
        """SampledMesh(counts)."""
        return "SampledMesh(%d vertices, %d triangles, %d naked edges)" % (
            len(self.vertices), len(self.faces), len(self.naked_edges))

class Trim(NamedTuple):
    """One trim of a face loop, as the adapter reads it."""

    edge: int           #: Brep edge index, −1 for a singular trim (a pole)
    reversed: bool      #: the trim runs against its edge
    start: int          #: Brep vertex index at its start
    end: int            #: Brep vertex index at its end


class LoopItem(NamedTuple):
    """One item of a face loop in logical terms.

    ``kind`` "edge": ``data`` is (logical edge index, forward?); "vertex": ``data`` is the
    pool id of a singular point. ``trim`` is the index of the trim it came from.
    """

    kind: str
    data: object
    trim: int


class Patch(NamedTuple):
    """Where the triangles of a SampledMesh came from."""

    label: str          #: the object's label
    brep: int           #: index of its Brep in the component (−1: a mesh object)
    face: int           #: face index (−1: a mesh object)
    kind: str           #: "grid", "planar", "uv", "render" or "mesh"


@dataclass
class BrepRecord:
    """A Brep read through the adapter, with its edge curves and trims.

    Attributes
    ----------
    obj : object
        The Brep.
    label : str
    faces, edges : list
        The library's face and edge objects.
    verts : ndarray, shape (n, 3)
        Brep vertex locations.
    curves : list of CurveEval
        One per edge.
    loops : list of list of (str, list of Trim)
        Per face: (loop kind "outer" / "inner" / "other", trims).
    uses : ndarray of int, shape (E,)
        How many trims use each edge (1: naked).
    evert : list of [int, int]
        Start and end Brep vertex of each edge.
    """

    obj: object
    label: str
    faces: list
    edges: list
    verts: np.ndarray
    curves: list
    loops: list
    uses: np.ndarray
    evert: list


@dataclass
class Tolerances:
    """Every size and tolerance of one component, computed once (model units).

    Attributes
    ----------
    join : float
        Points, vertices and edges closer than this are one: the join tolerance given, else
        1e-7 × the first size (Brep edges, vertices, mesh objects), at least 1e-9 × it.
    size : float
        Bounding-box diagonal of the component (edges, vertices, meshes and the faces'
        fine samples).
    thickness : float
        Smallest box extent, at least 1 % of ``size``: what the relative tolerance scales.
    chord : float
        Chord tolerance δ (:meth:`Resolution.chord_tolerance` of ``thickness``).
    pull : float
        How far a trim point may lie from its surface: max(50 × join, 1e-5 × size).
    """

    join: float
    size: float
    thickness: float
    chord: float
    pull: float


@dataclass
class Topology:
    """The joined topology of one component's Breps.

    Attributes
    ----------
    breps : list of BrepRecord
    vmap : dict
        (Brep index, vertex index) → pool id of its logical vertex.
    pieces : dict
        (Brep index, edge index) → the Pieces along that edge.
    ledges : list of LogicalEdge
    """

    breps: List[BrepRecord]
    vmap: Dict[Tuple[int, int], int] = field(default_factory=dict)
    pieces: Dict[Tuple[int, int], list] = field(default_factory=dict)
    ledges: list = field(default_factory=list)


@dataclass
class Context:
    """What the stages after planning share: the point pool and the records.

    Attributes
    ----------
    adapter : Rhino3dmAdapter or RhinoCommonAdapter
    res : Resolution
    source : str or None
        File name for messages.
    notes : list of str
    pool : list of (3,) points
        Every mesh point; triangles index into it.
    tol : Tolerances
    topo : Topology
    jobs : list of FaceJob
    """

    adapter: object
    res: object
    source: Optional[str]
    notes: list
    tol: Optional[Tolerances] = None
    topo: Optional[Topology] = None
    jobs: list = field(default_factory=list)
    pool: list = field(default_factory=list)

    def add_point(self, p):
        """Add a point to the pool; its id."""
        self.pool.append(p)
        return len(self.pool) - 1

    def vloc(self, vid):
        """The pool point ``vid`` as an array, shape (3,)."""
        return np.asarray(self.pool[vid], float)

    def where(self, job):
        """A face, for messages: 'FILE: object "LABEL" face N'."""
        return '%s: object "%s" face %d' % (self.source or "model", job.label, job.index)


class Piece:
    """A stretch [ta, tb] of one physical edge, between two logical vertices."""

    __slots__ = ("brep", "edge", "ta", "tb", "va", "vb", "ledge", "forward")

    def __init__(self, brep, edge, ta, tb, va, vb):
        """Brep ``brep`` edge ``edge`` from parameter ta (vertex va) to tb (vertex vb)."""
        self.brep, self.edge, self.ta, self.tb, self.va, self.vb = brep, edge, ta, tb, va, vb
        self.ledge = -1
        self.forward = True


class LogicalEdge:
    """A logical edge: one or more matched pieces, sampled once."""

    __slots__ = ("master", "members", "uses", "ids", "pts", "params", "render", "cands")

    def __init__(self, master):
        """A logical edge of one piece (``master``) so far."""
        self.master = master      # Piece
        self.members = [master]
        self.uses = []            # (face job, trim direction forward?)
        self.ids = None
        self.pts = None
        self.params = None
        self.render = None        # render-mesh face job that dictates the samples
        self.cands = []           # (priority params, interior params) from grid faces


class FaceJob:
    """One face of a Brep, planned: its loops, knot spans, fine sample, counts and kind.

    Attributes
    ----------
    brep, index : int
        Brep index in the component and face index in the Brep.
    face : object
    label : str
    reversed : bool
        ``OrientationIsReversed``: its triangles are flipped.
    dom : (u0, u1, v0, v1)
    loops : list of (kind, list of LoopItem, list of Trim)
        Outer and inner loops.
    spans : [ndarray, ndarray]
        Knot values in u and v within the domain.
    fine, fine_uv : ndarray (nu, nv, 3), (ndarray, ndarray)
        A fine sample (8 or 4 per span) and its parameters.
    size : float
        Diagonal of the fine sample's box.
    U, V : ndarray
        Grid parameters from the resolution.
    singular : dict
        Side ("S", "E", "N", "W") → True when the whole side is one point.
    kind : str
        "planar", "grid", "uv" or "render".
    sides : dict or None
        Grid faces: side → indices of the outer loop's trims on it.
    mesh : tuple or None
        Render faces: (V, F, boundary ids) of the render mesh.
    patch : int
    curves : dict
        Side → its CurveEval (:func:`trihydro.nurbs.planning.side_curve`), made once.
    read : callable
        Point3d → (x, y, z), the adapter's reader.
    """

    __slots__ = ("brep", "index", "face", "label", "reversed", "loops", "kind", "U", "V",
                 "fine", "fine_uv", "sides", "size", "dom", "singular", "mesh", "patch",
                 "spans", "curves", "read")

    def __init__(self, brep, index, face, label):
        """A face job with nothing planned yet."""
        self.brep, self.index, self.face, self.label = brep, index, face, label
        self.mesh = None
        self.sides = None
        self.curves = {}
        self.read = xyz
