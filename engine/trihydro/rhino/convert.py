"""Conversions between Rhino geometry and the engine, for any Rhino geometry library.

One small function per type, named ``*_to_rhino`` (engine -> Rhino) and ``*_from_rhino``
(Rhino -> engine). The Rhino side is whatever geometry namespace the caller passes:
``Rhino.Geometry`` inside Rhino and Grasshopper, or ``rhino3dm`` headless. This module
never imports either; it only calls the API both share (``Point3d(x, y, z)``,
``Polyline(n).Add(x, y, z)``, ``Plane(origin, normal)``, ``Mesh().Vertices.Add``...) and
reads collections through :func:`count`, which knows both ``Count`` and ``len``.

Turning Rhino objects into the engine's payload is :mod:`trihydro.rhino.document` (the one
pipeline), by the rules of :mod:`trihydro.rhino.rules`. Here too: the Grasshopper wire
types (:class:`RhinoBody`, :class:`EngineResult`) and small helpers of the components.

Only the standard library is imported at the top, so the plugin can use the conversions
in a Rhino whose Python cannot load numpy.
"""
from __future__ import annotations

from ..errors import TrihydroError
from .canvas import Units

# ---------------------------------------------------------------------------------------
# Collections and points

def count(collection):
    """Length of a RhinoCommon (``Count``) or rhino3dm (``len``) collection."""
    n = getattr(collection, "Count", None)
    if n is not None and not callable(n):
        return int(n)
    return len(collection)


def point_from_rhino(p):
    """(x, y, z) of a Point3d, Point3f or a 3-sequence."""
    if hasattr(p, "X"):
        return (float(p.X), float(p.Y), float(p.Z))
    x, y, z = p
    return (float(x), float(y), float(z))


def point_to_rhino(p, geometry, scale=1.0):
    """A ``Point3d`` of ``geometry`` at p × scale."""
    return geometry.Point3d(float(p[0]) * scale, float(p[1]) * scale, float(p[2]) * scale)


def points_to_rhino(points, geometry, scale=1.0):
    """``Point3d`` objects of ``geometry`` at points × scale."""
    return [point_to_rhino(p, geometry, scale) for p in points]


def vector_to_rhino(v, geometry):
    """A ``Vector3d`` of ``geometry``."""
    return geometry.Vector3d(float(v[0]), float(v[1]), float(v[2]))


def polyline_to_rhino(points, geometry, closed=False, scale=1.0):
    """A ``PolylineCurve`` through the points (closed: back to the first one)."""
    pts = [tuple(float(c) * scale for c in p) for p in points]
    if closed and pts and pts[0] != pts[-1]:
        pts.append(pts[0])
    if len(pts) < 2:
        raise TrihydroError("a polyline needs at least 2 points (got %d)" % len(pts))
    pl = geometry.Polyline(len(pts))
    for x, y, z in pts:
        pl.Add(x, y, z)
    return pl.ToPolylineCurve()


def polyline_from_rhino(curve):
    """Vertices of a PolylineCurve or Polyline, as (x, y, z) tuples."""
    if hasattr(curve, "PointCount") and hasattr(curve, "Point"):
        return [point_from_rhino(curve.Point(i)) for i in range(curve.PointCount)]
    return [point_from_rhino(curve[i]) for i in range(count(curve))]


def loops_to_rhino(loops, geometry, scale=1.0):
    """Closed ``PolylineCurve`` objects of a result's loops (metres × scale)."""
    return [polyline_to_rhino(lp, geometry, closed=True, scale=scale)
            for lp in loops if len(lp) >= 3]


def plane_to_rhino(plane, geometry, scale=1.0):
    """A ``Plane`` from the engine's ``{"point", "normal"}`` (point × scale)."""
    return geometry.Plane(point_to_rhino(plane["point"], geometry, scale),
                          vector_to_rhino(plane["normal"], geometry))


def plane_from_rhino(plane):
    """(origin, x axis, y axis) of a Plane."""
    return (point_from_rhino(plane.Origin), point_from_rhino(plane.XAxis),
            point_from_rhino(plane.YAxis))


def mesh_to_rhino(vertices, faces, geometry, scale=1.0):
    """A ``Mesh`` of triangles."""
    m = geometry.Mesh()
    for p in vertices:
        m.Vertices.Add(float(p[0]) * scale, float(p[1]) * scale, float(p[2]) * scale)
    for f in faces:
        m.Faces.AddFace(int(f[0]), int(f[1]), int(f[2]))
    return m


def mesh_from_rhino(mesh):
    """(vertices [(x, y, z)], triangles [(a, b, c)]) of a Mesh; quads split along 0-2.

    Works on RhinoCommon meshes (faces are ``MeshFace`` structs with A, B, C, D) and on
    rhino3dm meshes (faces are 4-tuples); a triangle has C == D.
    """
    vl = mesh.Vertices
    verts = [point_from_rhino(vl[i]) for i in range(count(vl))]
    fl = mesh.Faces
    tris = []
    for i in range(count(fl)):
        f = fl[i]
        a, b, c, d = (f.A, f.B, f.C, f.D) if hasattr(f, "A") else tuple(f)
        tris.append((int(a), int(b), int(c)))
        if c != d:
            tris.append((int(a), int(c), int(d)))
    return verts, tris


# ---------------------------------------------------------------------------------------
# Downflooding points and kinds

def downflooding_request(points, metres_per_unit=1.0, source="model"):
    """The ``downflooding`` list of a GZ request from ``(name, point)`` or ``(name, point,
    layer)`` tuples in document units: ``[{"name", "point": [x, y, z] (m)}]``, unnamed
    points numbered.

    Raises
    ------
    TrihydroError
        Two points of one name (theta_f names the opening that floods first, so one name
        must be one opening), naming ``source``, both objects' places and layers.
    """
    out, seen = [], {}
    for i, item in enumerate(points, 1):
        name, p = item[0], item[1]
        layer = item[2] if len(item) > 2 else None
        x, y, z = point_from_rhino(p)
        m = [x * metres_per_unit, y * metres_per_unit, z * metres_per_unit]
        d = {"name": str(name or "point %d" % i), "point": m}
        where = "the point object at (%.6g, %.6g, %.6g) m%s%s" % (
            m[0], m[1], m[2], ' on layer "%s"' % layer if layer else "",
            "" if name else " (unnamed, numbered)")
        if d["name"] in seen:
            raise TrihydroError('%s: two downflooding points are named "%s": %s and %s; '
                                "theta_f names the opening that floods first, so each name "
                                "must be unique: rename one"
                                % (source, d["name"], seen[d["name"]], where))
        seen[d["name"]] = where
        out.append(d)
    return out


def geometry_kind(geom, geometry):
    """"brep", "surface", "extrusion", "mesh" or "subd" for a geometry object, else None."""
    for kind, cls in (("brep", "Brep"), ("extrusion", "Extrusion"), ("mesh", "Mesh"),
                      ("subd", "SubD"), ("surface", "Surface")):
        t = getattr(geometry, cls, None)
        if isinstance(t, type) and isinstance(geom, t):
            return kind
    return None


# ---------------------------------------------------------------------------------------
# Grasshopper: a body travelling along the wires

class RhinoBody:
    """A body made from Rhino geometry: the payload, the engine Body and the units.

    What ``TH Body`` outputs and the other components take. ``body`` is built on first
    use (it needs numpy); ``units`` is the document's :class:`trihydro.rhino.draw.Units`.
    """

    def __init__(self, payload, units, notes=None):
        self.payload = payload
        self.units = units
        self.notes = list(notes or [])
        self._body = None

    @property
    def body(self):
        if self._body is None:
            from ..hydro.payload import body_from_payload
            self._body = body_from_payload(self.payload, source=self.payload.get("source")
                                           or "Rhino")
            self.notes.extend(self._body.notes)
        return self._body

    def __repr__(self):
        comps = self.payload.get("components") or []
        return "TriHydro body (%s; %s)" % (", ".join(
            "%s %s" % (c["role"], c["name"]) for c in comps), self.units.unit)

    ToString = __repr__            # what a Grasshopper panel shows


class EngineResult:
    """An engine result travelling along a Grasshopper wire (``data`` is the JSON dict).

    A plain dict would be unpacked by Grasshopper into its keys; this stays one item.
    """

    def __init__(self, data, kind=None):
        self.data = data
        self.kind = kind or data.get("command")

    def __repr__(self):
        return "TriHydro %s result" % (self.kind or "engine")

    ToString = __repr__


def result_data(x, kind=None):
    """The dict of an :class:`EngineResult` (or of a dict), else None."""
    d = x.data if isinstance(x, EngineResult) else x
    if not isinstance(d, dict) or (kind is not None and d.get("command") != kind):
        return None
    return d


def units_of_document(doc):
    """The :class:`trihydro.rhino.draw.Units` of a RhinoDoc (or File3dm settings)."""
    u = getattr(doc, "ModelUnitSystem", None)
    if u is None:
        u = doc.Settings.ModelUnitSystem
    return Units.from_name(getattr(u, "name", None) or str(u))


def as_list(x) -> list:
    """Grasshopper hands a list, a single item or None: always a list (no Nones)."""
    if x is None:
        return []
    if isinstance(x, (list, tuple)):
        return [v for v in x if v is not None]
    try:
        return [v for v in list(x) if v is not None] if not isinstance(x, str) else [x]
    except TypeError:
        return [x]


def load_request(units, mass, cog):
    """The load part of a request, ``{"mass", "cog"}`` in t and m, from a mass (t) and a
    centre of gravity (a point in document units); ``{}`` when neither is given (the
    engine then takes the document's light ship)."""
    if mass is None and cog is None:
        return {}
    if mass is None or cog is None:
        raise TrihydroError("give both the mass (t) and the centre of gravity (a point), "
                            "or neither to use the document's light ship")
    s = units.metres_per_unit
    return {"mass": float(mass), "cog": [c * s for c in point_from_rhino(cog)]}


def criteria_request(gz, rules=None, loading=None, weather=None, have_body=False):
    """The engine request of TH Criteria (pure: dicts in, a dict out).

    With a ``loading`` file, the condition itself: a criteria request that the engine
    answers by computing the condition's GZ curve (at the heels of ``gz``, when given)
    and its weather inputs on the body (``have_body`` must be true). Without one, the
    criteria of the TH GZ result ``gz``: its curve (read on the side of its list, areas
    from the list), and for the weather criterion the condition's own data and the
    model's windage that the GZ result carries.

    ``weather``: "model" (the default), "none", or a weather file (its values override).
    """
    weather = (weather or "model").strip() if isinstance(weather, str) or weather is None \
        else weather
    if loading:
        if not have_body:
            raise TrihydroError("a loading condition needs the body of TH Body")
        req = {"command": "criteria", "rules": rules, "weather": weather,
               "loading_file": str(loading)}
        if gz is not None:
            req["heels"] = [float(p["heel"]) for p in gz.get("points", [])]
            if gz.get("rho") is not None:
                req["rho"] = gz["rho"]
        return req
    if gz is None:
        raise TrihydroError("connect the result output of TH GZ (or a loading file and the "
                            "body of TH Body)")
    s = gz.get("summary") or {}
    curve = dict(gz["curve"], gm0=s.get("gm0"), theta_f=s.get("theta_f"),
                 theta_d=s.get("theta_d"), displacement=s.get("displacement"),
                 list_angle=s.get("list_angle") or 0.0, side=gz.get("side", 1),
                 floods_at_end=bool(s.get("floods_at_end")))
    req = {"command": "criteria", "curve": curve, "rules": rules, "weather": weather}
    if gz.get("weather_defaults") is not None:
        req["weather_defaults"] = gz["weather_defaults"]
    if gz.get("model_wind") is not None:
        req["wind"] = gz["model_wind"]
    return req


def guarded(warn, fn, outputs, *args):
    """Run ``fn(*args)``; on a user mistake call ``warn(message)`` and return Nones.

    Grasshopper components must not show tracebacks: TrihydroError is the user's
    mistake (its message says which), anything else is reported as an unexpected
    error with its type, still as a warning.
    """
    try:
        return fn(*args)
    except TrihydroError as exc:
        warn(str(exc))
    except Exception as exc:             # noqa: BLE001 -- never a traceback on the canvas
        warn("unexpected error (%s): %s" % (type(exc).__name__, exc))
    return (None,) * outputs if outputs > 1 else None
