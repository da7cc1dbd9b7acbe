"""Headless ``.3dm`` reading and writing with rhino3dm (≥ 8.35).

Reading: :func:`load_3dm` turns a Rhino file into a :class:`~trihydro.hydro.body.Body`.

- **Geometry.** Breps and polysurfaces, surfaces of any kind (NURBS, plane, revolution...),
  extrusions (through ``ToBrep``) and meshes are read; NURBS are sampled by
  :mod:`trihydro.nurbs.sampler`. SubD objects cannot be evaluated by rhino3dm: they are listed in
  the notes and skipped (convert them with ``ToNURBS`` or ``Mesh`` in Rhino). Curves,
  points and annotations are not bodies and are skipped silently. Block instances are
  expanded as Rhino shows them, block definitions' own geometry never counts, and hidden
  objects and objects on layers that are off are left out with a note
  (:mod:`trihydro.rhino.blocks`).
- **Units.** The model's unit system (``File3dm.Settings.ModelUnitSystem``) is converted to
  metres. A custom or unset unit system is an error. A model whose size in metres looks
  wrong (a ship drawn in millimetres in a metre document) gets a note naming the likely unit.
- **Pipeline.** Objects become components through :mod:`trihydro.rhino.document`, by the
  rules of :mod:`trihydro.rhino.rules`: the same code as the Rhino plugin's, so a file gives
  the payload the plugin gives (:func:`payload_3dm`).
- **Roles.** Objects on layers under ``TriHydro`` (what :mod:`trihydro` draws back) are
  ignored, whatever their user text. Otherwise an object's role comes from its user text
  ``trihydro.role`` (hull, tank, compartment or ignore), else from its layer path: a layer
  whose name starts with "Hull" gives hull, "Tank" tank, "Compartment" compartment
  (case-insensitive, at any level of the path; the deepest matching level wins). Objects
  with no role are listed in the notes and ignored.
- **Components.** The name is the user text ``trihydro.name``, else the object name, else
  the layer path. Objects with the same role, layer and name form **one** component: their
  surfaces are joined where their edges meet (within the file's absolute tolerance), like
  Rhino's Join, so a hull made of several NURBS surfaces becomes one watertight mesh. A
  polysurface is one component by itself unless it shares a name. Different components are
  never joined: overlapping hull components count their common volume twice.
- **Tanks.** User text ``trihydro.density`` (t/m³) and ``trihydro.permeability`` (0-1).
- **Compartments** (layer ``Compartment…`` or ``trihydro.role = compartment``): user text
  ``trihydro.permeability``, ``trihydro.space`` (``data/spaces.toml``), ``trihydro.cargo``
  (full, partial, empty) and ``trihydro.open_to_sea`` (true: flooded in every damage case).
- **Resolution.** Unless an absolute tolerance is given, the chord tolerance is
  ``rel_tolerance`` × the thickness (smallest bounding-box extent) of the largest hull
  component, for every component: the body's displacement is what must be accurate.
- **Half hulls.** A component that lies on one side of y = 0 with naked edges on the centre
  plane is mirrored and welded there, with a note (``mirror=None``). ``mirror=True`` also
  mirrors closed components that lie on one side (an ama of a half-modelled trimaran);
  ``mirror=False`` never mirrors.
- **Document user text** (``File3dm.Strings``) keys starting with ``trihydro.`` go into
  ``Body.meta``: numbers become floats, comma lists of numbers become lists (for example
  ``trihydro.lightship.mass = 1400`` and ``trihydro.lightship.cog = 35.78,0,7.5``; lengths
  and masses in metres and tonnes whatever the model units). With
  ``trihydro.design_draft`` set, naked edges of a hull below that waterline are an error.

Writing: :func:`ensure_layer`, :func:`clear_layer`, :func:`add_polyline`,
:func:`add_points`, :func:`add_text_dot` and :func:`save_3dm_atomic` draw results back into
a ``File3dm`` on named nested layers (``TriHydro::Waterlines`` ...), with user text on each
object, so that re-running replaces what the last run drew. rhino3dm 8.35 cannot create
annotation ``Text`` objects (no constructor), so labels are text dots.
"""
from __future__ import annotations

import os

import numpy as np

from ..hydro.body import Body
from ..errors import TrihydroError, note, require
from ..units import RHINO_METRES, RHINO_UNIT_SYSTEMS
from ..nurbs import sampler as _sampler
from . import document as _document
from .canvas import Document, Units, text_values
from .rules import parse_user_value, role_from_layer  # noqa: F401 -- the shared rules

MAGIC = b"3D Geometry File Format "

#: Metres per model unit, by rhino3dm ``UnitSystem`` name (the one table, in trihydro.units).
UNIT_METRES = RHINO_METRES
_SHORT = RHINO_UNIT_SYSTEMS

#: Colours (r, g, b, a) of the layers trihydro draws on, by leaf name.
LAYER_COLOURS = {
    "TriHydro": (90, 90, 90, 255), "Waterlines": (0, 110, 255, 255),
    "Sections": (0, 160, 80, 255), "Centres": (220, 30, 30, 255),
    "Labels": (30, 30, 30, 255), "Tanks": (230, 140, 0, 255),
    "Hydrostatics": (120, 60, 200, 255), "Stability": (200, 0, 120, 255),
}


def _rhino3dm():
    """The rhino3dm module, or the one-line error naming the extra that installs it."""
    return require("rhino3dm", "reading .3dm files")


def adapter():
    """The sampler adapter for rhino3dm."""
    return _sampler.Rhino3dmAdapter(_rhino3dm())


# ---------------------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------------------

def read_3dm(path):
    """Open a .3dm file, with a clear error for a missing, foreign or corrupt file."""
    r3 = _rhino3dm()
    path = os.fspath(path)
    if not os.path.exists(path):
        raise TrihydroError("%s: no such file" % path)
    if os.path.isdir(path):
        raise TrihydroError("%s: is a folder, not a .3dm file" % path)
    with open(path, "rb") as fh:
        head = fh.read(len(MAGIC))
    if head != MAGIC:
        raise TrihydroError("%s: not a Rhino .3dm file (it does not start with %r)"
                            % (path, MAGIC.decode().strip()))
    model = r3.File3dm.Read(path)
    if model is None:
        raise TrihydroError("%s: the .3dm file is corrupt or truncated (rhino3dm %s "
                            "cannot read it); re-save it from Rhino"
                            % (path, getattr(r3, "__version__", "")))
    return model


def unit_name(model):
    """Name of the model unit system, e.g. "Meters"."""
    u = model.Settings.ModelUnitSystem
    return getattr(u, "name", str(u).split(".")[-1])


def metres_per_unit(model, source=None):
    """Metres per model unit; raises for custom, unset or unknown unit systems."""
    name = unit_name(model)
    where = source or "model"
    if name in UNIT_METRES:
        return UNIT_METRES[name]
    if name == "None":
        raise TrihydroError("%s: the model has no unit system (units: None); set the "
                            "document units in Rhino (Properties > Units) to the unit it "
                            "was drawn in" % where)
    if name == "CustomUnits":
        raise TrihydroError("%s: the model uses custom units, whose scale rhino3dm cannot "
                            "read; set the document units to a standard unit (m, mm, ft...) "
                            "in Rhino" % where)
    raise TrihydroError("%s: unknown model unit system %r; set the document units to a "
                        "standard unit (m, mm, ft...)" % (where, name))


def layer_paths(model):
    """{layer index: full path "Parent::Child"}."""
    out = {}
    layers = model.Layers
    for i in range(len(layers)):
        ly = layers[i]
        out[ly.Index] = ly.FullPath or ly.Name
    return out


def document_meta(model, source="model"):
    """``trihydro.*`` document user text, values parsed (numbers, number lists), keys
    lower-cased (:func:`trihydro.rhino.document.document_meta`)."""
    return _document.document_meta(model, source)


def _model_and_units(path):
    """(model, source name, metres per unit) of a .3dm file."""
    path = os.fspath(path)
    model = read_3dm(path)
    src = os.path.basename(path)
    scale = metres_per_unit(model, src)
    return model, src, scale


def _tolerance(model):
    """The file's absolute tolerance (model units), None when unset."""
    tol = float(model.Settings.ModelAbsoluteTolerance or 0.0)
    return tol if tol > 0 else None


def document_resolution(meta, resolution=None, max_triangles=None, source="model"):
    """The sampling of a document: ``resolution`` when given, else the document text
    ``trihydro.resolution`` (as the plugin takes it; errors blamed on it), else the default;
    ``max_triangles`` (``--max-triangles`` alone) on top of the last two."""
    from ..nurbs.resolution import parse_resolution, resolution_text
    if resolution is not None:
        return resolution
    text = meta.get("trihydro.resolution")
    if text is None:
        return parse_resolution(None, max_triangles=max_triangles)
    text = resolution_text(text)
    try:
        return parse_resolution(text, max_triangles=max_triangles)
    except TrihydroError as exc:
        raise TrihydroError("%s: document user text trihydro.resolution = %r: %s"
                            % (source, text, exc))


def _components(path, resolution=None, mirror=None, max_triangles=None):
    """The document pipeline (:mod:`trihydro.rhino.document`) over a .3dm file."""
    r3 = _rhino3dm()
    model, src, scale = _model_and_units(path)
    if not len(model.Objects):
        raise TrihydroError("%s: the document is empty (no objects)" % src)
    meta = document_meta(model, src)
    resolution = document_resolution(meta, resolution, max_triangles, src)
    comps, notes, extent = _document.document_components(
        model, r3, adapter(), metres_per_unit=scale, resolution=resolution,
        join_tolerance=_tolerance(model), mirror=mirror, source=src, meta=meta)
    return model, src, scale, meta, comps, notes, extent


def payload_3dm(path, resolution=None, mirror=None):
    """The engine's JSON payload of a .3dm file, exactly as the Rhino plugin makes it.

    Parameters
    ----------
    path : str
    resolution, mirror
        As :func:`load_3dm`.

    Returns
    -------
    payload : dict
        ``{"units", "components", "source", "meta"}``, vertices in the file's units.
    notes : list of str
    """
    model, src, scale, meta, comps, notes, extent = _components(path, resolution, mirror)
    units = Units.from_name(unit_name(model)).unit
    return _document.payload_of(comps, units, src, meta), notes


def load_3dm(path, resolution=None, mirror=None, tanks=None, max_triangles=None):
    """Read a Rhino .3dm file into a Body.

    Parameters
    ----------
    path : str
    resolution : Resolution, str, dict, optional
        NURBS sampling (:func:`trihydro.nurbs.sampler.parse_resolution`); lengths in metres.
        Default: the document text ``trihydro.resolution``, else the default sampling.
    mirror : bool or None
        Half hulls: None detects and mirrors them, True mirrors every one-sided
        component, False never mirrors.
    tanks : list of str, optional
        ``NAME=SHELL`` or ``NAME=COMPONENT:SHELL`` (``--tank-shell``): inner shells of a
        component (a mesh object, or a polysurface with an inner shell) that are tanks
        named NAME, as for mesh files (:func:`trihydro.hydro.payload.parse_shell_roles`).
    max_triangles : int, optional
        The sampling budget when ``resolution`` is None (``--max-triangles`` alone).

    Returns
    -------
    Body
        Components in metres (the file's coordinates × metres per unit, as
        :func:`trihydro.hydro.payload.body_from_payload` makes them of the plugin's
        payload); ``meta`` holds the ``trihydro.*`` document user text plus ``units`` (the
        file's unit system), ``metres_per_unit`` and, if the document has any,
        ``downflooding`` (:func:`downflooding_points`); each component's ``extra`` its layer,
        object ids, naked edges (with their Brep edges), patches and whether it was
        mirrored.
    """
    model, src, scale, meta, comps, notes, extent = _components(path, resolution, mirror,
                                                                max_triangles)
    unit = unit_name(model)
    meta["units"] = unit
    meta["metres_per_unit"] = scale
    flood = downflooding_points(model, None, scale, src, notes)
    if flood:
        meta["downflooding"] = flood
    from ..hydro.payload import (check_role_components, make_components,
                                 parse_shell_roles, roles_for, shape_notes)
    roles = parse_shell_roles(tanks)
    known = {c.name for c in comps}
    check_role_components(roles, known, src)
    out = []
    for c in comps:
        m = c.mesh.scaled(scale)
        g = c.group
        extra = {"layer": g.layer, "objects": g.ids, "naked_edges": m.naked_edges,
                 "patches": m.patches, "mirrored": c.mirrored, "units": unit}
        if g.cargo:
            extra["cargo"] = g.cargo
        if g.open_to_sea:
            extra["open_to_sea"] = True
        out.extend(make_components(c.name, g.role, m.vertices, m.faces, src,
                                   roles_for(roles, c.name, len(comps), src),
                                   density=g.density, permeability=g.permeability,
                                   extra=extra, space=g.space))
    body = Body(out, source=src, meta=meta, notes=notes)
    shape_notes(body, src)                # as a mesh file's: its length along y, off y = 0
    return body


def downflooding_points(model, layers=None, scale=None, source="model", notes=None):
    """Point objects on a ``Downflooding`` layer (any level; not under ``TriHydro``), in
    metres: ``[{"name", "point": [x, y, z]}]``, unnamed points numbered. The one rule
    for openings in a .3dm: :func:`load_3dm` puts them in ``Body.meta["downflooding"]``,
    which ``gz``, ``criteria``, ``draw`` and the plugin all read. As for the hull
    (:mod:`trihydro.rhino.blocks`), hidden points, points on a layer that is off and
    block definitions' points are left out (the plugin's document does not list them),
    with a note; so are point clouds (give each opening as a point object).

    Parameters
    ----------
    model : rhino3dm.File3dm
    layers : dict, optional
        :func:`layer_paths` of the model.
    scale : float, optional
        Metres per model unit (default from the model).
    source : str
        Names the file in notes.
    notes : list, optional
        Notes are appended here.

    Returns
    -------
    list of dict
    """
    r3 = _rhino3dm()
    from .blocks import is_definition_object, is_hidden, off_layers
    from .convert import downflooding_request
    from .rules import is_downflooding_layer
    layers = layer_paths(model) if layers is None else layers
    scale = metres_per_unit(model, "") if scale is None else scale
    off = off_layers(model)
    found, left, clouds = [], [], []
    for o in model.Objects:
        a = o.Attributes
        layer = layers.get(a.LayerIndex, "")
        if not is_downflooding_layer(layer) or is_definition_object(a):
            continue
        name = (a.Name or "").strip() or None
        if isinstance(o.Geometry, r3.PointCloud):
            clouds.append('"%s" (layer "%s")' % (name or "unnamed", layer))
        elif not isinstance(o.Geometry, r3.Point):
            continue
        elif is_hidden(a) or a.LayerIndex in off:
            left.append('"%s" (layer "%s"%s)' % (name or "unnamed", layer,
                                                ", hidden" if is_hidden(a) else " off"))
        else:
            found.append((name, o.Geometry.Location, layer))
    if left:
        note(notes, "%s: %d downflooding points that are hidden or on layers that are off "
                    "were left out, as Rhino leaves them out: %s (show them to use them)"
             % (source, len(left), ", ".join(left)))
    if clouds:
        note(notes, "%s: %d point clouds on a Downflooding layer were not used: %s (give "
                    "each opening as a point object)" % (source, len(clouds), ", ".join(clouds)))
    return downflooding_request(found, scale, source)


# ---------------------------------------------------------------------------------------
# Writing back
# ---------------------------------------------------------------------------------------

def new_model(units="Meters"):
    """An empty File3dm in the given unit system (rhino3dm ``UnitSystem`` name)."""
    r3 = _rhino3dm()
    m = r3.File3dm()
    m.Settings.ModelUnitSystem = getattr(r3.UnitSystem, units)
    return m


def find_layer(model, path):
    """Index of the layer with this full path (case-insensitive), or -1."""
    want = path.strip().lower()
    for i, p in layer_paths(model).items():
        if p.lower() == want:
            return i
    return -1


def ensure_layer(model, path, color=None):
    """Index of the layer ``"A::B::C"``, creating missing levels with their colours.

    Parameters
    ----------
    model : rhino3dm.File3dm
    path : str
        Full layer path, levels separated by ``::``.
    color : tuple (r, g, b, a), optional
        Colour of the last level (default from :data:`LAYER_COLOURS`, else grey).
    """
    r3 = _rhino3dm()
    parts = [p.strip() for p in path.split("::") if p.strip()]
    if not parts:
        raise TrihydroError("layer path %r is empty" % path)
    parent_id = None
    idx = -1
    for depth in range(len(parts)):
        sub = "::".join(parts[:depth + 1])
        idx = find_layer(model, sub)
        if idx < 0:
            ly = r3.Layer()
            ly.Name = parts[depth]
            last = depth == len(parts) - 1
            c = color if (last and color is not None) else LAYER_COLOURS.get(
                parts[depth], (128, 128, 128, 255))
            ly.Color = tuple(int(x) for x in (tuple(c) + (255,))[:4])
            if parent_id is not None:
                ly.ParentLayerId = parent_id
            idx = model.Layers.Add(ly)
            if idx < 0:
                raise TrihydroError("could not create layer %r" % sub)
        parent_id = model.Layers[idx].Id
    return idx


def _layer_subtree(model, path):
    want = path.strip().lower()
    return {i for i, p in layer_paths(model).items()
            if p.lower() == want or p.lower().startswith(want + "::")}


def clear_layer(model, path, sublayers=True):
    """Delete the objects on a layer (and its sublayers). Returns how many.

    Run before drawing, so that a second run replaces the drawing instead of adding a
    second copy.
    """
    idx = _layer_subtree(model, path) if sublayers else {find_layer(model, path)}
    idx.discard(-1)
    if not idx:
        return 0
    ids = [o.Attributes.Id for o in model.Objects if o.Attributes.LayerIndex in idx]
    for i in ids:
        model.Objects.Delete(i)
    return len(ids)


def _attributes(model, layer, name, user_text, color):
    r3 = _rhino3dm()
    a = r3.ObjectAttributes()
    a.LayerIndex = ensure_layer(model, layer)
    if name:
        a.Name = str(name)
    for k, v in (user_text or {}).items():
        key = str(k) if str(k).lower().startswith("trihydro.") else "trihydro." + str(k)
        a.SetUserString(key, _text(v))
    if color is not None:
        a.ObjectColor = tuple(int(x) for x in (tuple(color) + (255,))[:4])
        a.ColorSource = r3.ObjectColorSource.ColorFromObject
    return a


def _text(v):
    if isinstance(v, (list, tuple, np.ndarray)):
        return ",".join(_text(x) for x in v)
    if isinstance(v, float):
        return "%.10g" % v
    return str(v)


def _to_model(model, points, scale):
    """Points in metres to model units, as rhino3dm Point3d."""
    r3 = _rhino3dm()
    s = metres_per_unit(model) if scale is None else scale
    p = np.asarray(points, float).reshape(-1, 3) / s
    return [r3.Point3d(float(x), float(y), float(z)) for x, y, z in p]


def add_polyline(model, points, layer="TriHydro::Waterlines", name=None, user_text=None,
                 closed=False, color=None, scale=None):
    """Add a polyline (points in metres) on a layer; returns its id.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Metres, body axes.
    user_text : dict, optional
        Stored as object user text, keys prefixed with ``trihydro.`` (e.g. quantity,
        draft, units).
    closed : bool
        Repeat the first point at the end.
    scale : float, optional
        Metres per model unit (default: from the model's unit system).
    """
    r3 = _rhino3dm()
    pts = _to_model(model, points, scale)
    if closed and pts:
        pts = pts + [pts[0]]
    if len(pts) < 2:
        raise TrihydroError("a polyline needs at least 2 points (got %d)" % len(pts))
    lst = r3.Point3dList()
    for p in pts:
        lst.Add(p.X, p.Y, p.Z)
    curve = r3.PolylineCurve(lst)
    return model.Objects.AddCurve(curve, _attributes(model, layer, name, user_text, color))


def add_points(model, points, layer="TriHydro::Centres", name=None, user_text=None,
               color=None, scale=None):
    """Add point objects (metres) on a layer; returns their ids."""
    ids = []
    for p in _to_model(model, points, scale):
        ids.append(model.Objects.AddPoint(p, _attributes(model, layer, name, user_text,
                                                         color)))
    return ids


def add_text_dot(model, text, point, layer="TriHydro::Labels", name=None, user_text=None,
                 color=None, scale=None, height=None):
    """Add a text dot at a point (metres) on a layer; returns its id."""
    r3 = _rhino3dm()
    p = _to_model(model, [point], scale)[0]
    dot = r3.TextDot(str(text), p)
    if height is not None:
        dot.FontHeight = int(height)
    return model.Objects.Add(dot, _attributes(model, layer, name, user_text, color))


add_text = add_text_dot


class File3dmDocument(Document):
    """A rhino3dm ``File3dm`` as a :class:`trihydro.rhino.draw.Document`.

    rhino3dm cannot create annotation text, so labels are text dots (their screen size is
    fixed; ``height`` and ``align`` are not kept).
    """

    centred_text = True

    def __init__(self, model):
        """Over a File3dm; its units from the model's unit system."""
        self.model = model
        self.units = Units.from_name(unit_name(model))

    def add_layer(self, path, color=None):
        """Create the layer path (and its parents); returns the path."""
        ensure_layer(self.model, path, color)
        return path

    def clear_layer(self, path):
        """Delete the objects on a layer and its sublayers; how many."""
        return clear_layer(self.model, path)

    def add_polyline(self, layer, points, closed=False, color=None, name=None,
                     user_text=None):
        # scale=1: the points are in model units already.
        """Add a polyline (points in model units); its id."""
        return add_polyline(self.model, points, layer=layer, name=name,
                            user_text=text_values(user_text), closed=closed, color=color,
                            scale=1.0)

    def add_point(self, layer, point, color=None, name=None, user_text=None):
        """Add a point object (model units); its id."""
        return add_points(self.model, [point], layer=layer, name=name,
                          user_text=text_values(user_text), color=color, scale=1.0)[0]

    def add_text(self, layer, text, point, height, color=None, name=None, user_text=None,
                 align="center"):
        """Add a text dot (rhino3dm cannot make annotation text); its id."""
        return add_text_dot(self.model, text, point, layer=layer, name=name,
                            user_text=text_values(user_text), color=color, scale=1.0)



def rhino_version(path):
    """The Rhino version of the .3dm at ``path`` (rhino3dm's archive version 50 is Rhino
    5), for a copy that opens where the model opened; 8 (the newest rhino3dm writes) for
    one it cannot tell or write, with a note."""
    archive = int(_rhino3dm().File3dm.ReadArchiveVersion(os.fspath(path)))
    version = archive // 10 if archive >= 10 else archive
    if 2 <= version <= 8:
        return version
    note(None, "%s: archive version %d: the drawn copy is written as a Rhino 8 file"
         % (path, archive))
    return 8


def save_3dm_atomic(model, path, version=8, what="-o"):
    """Write a File3dm to ``path`` through :func:`trihydro.fileio.output_file`.

    The model is written to a hidden temporary next to its destination, then moved over
    it with ``os.replace``, so a crash mid-write never leaves a half-written model in place
    of the user's file (devices, FIFOs and links: see :mod:`trihydro.fileio`).
    """
    from ..fileio import output_file
    path = os.fspath(path)
    with output_file(path, what) as tmp:
        if not model.Write(tmp, int(version)):
            raise TrihydroError("%s: rhino3dm could not write the model" % path)
    return path
