"""The document's floating body: which objects are hulls and tanks, and the payload.

Everything goes through the engine's one pipeline, :mod:`trihydro.rhino.document`, with
the rules of :mod:`trihydro.rhino.rules` (the ones the headless ``.3dm`` loader uses, so a
document gives the same payload here and on the command line): roles from user text
``trihydro.role``, else the layer (a level named ``Hull...`` or ``Tank...``); objects on
``TriHydro`` layers (the drawings) are never part of the body. Objects the user picks are
hulls unless their user text says otherwise; tanks are always collected by role.

Units: the payload keeps the document's coordinates and names their unit, and the engine
converts them to metres on the way in (:func:`trihydro.hydro.payload.body_from_payload`).
"""
import importlib

from .engine import has_numpy, modules
from .rhinodoc import document_units, layer_path

_draw, _transport, convert, _errors = modules()
document = importlib.import_module("trihydro.rhino.document")
rules = importlib.import_module("trihydro.rhino.rules")
TrihydroError = _errors.TrihydroError


def source_name(doc):
    """How messages and the payload name the document."""
    return getattr(doc, "Name", None) or "Rhino document"


def body_items(doc, picked=None):
    """Items for :func:`payload`, and notes.

    Parameters
    ----------
    picked : list of RhinoObject, optional
        The objects the user selected as the hull(s); None or [] takes the hulls by role.
    """
    import Rhino
    source = source_name(doc)
    col = document.read_objects(doc, Rhino.Geometry, [str(o.Id) for o in (picked or [])],
                                source)
    document.require_hull(col, source)
    return col.items, col.notes


def _rhino_meshing(brep):
    import Rhino
    G = Rhino.Geometry
    return list(G.Mesh.CreateFromBrep(brep, G.MeshingParameters.QualityRenderMesh) or [])


def payload(doc, items, settings):
    """The engine's payload for the items, and notes.

    With numpy here, NURBS go through trihydro's sampler (exact edges, watertight);
    without it, meshes are passed as they are and Breps meshed by Rhino, with a note.
    """
    import Rhino
    units = document_units(doc)
    source = source_name(doc)
    tol = float(getattr(doc, "ModelAbsoluteTolerance", 0.0) or 0.0) or None
    meta = document.document_meta(doc)
    if has_numpy():
        pay, notes = document.payload_from_rhino(
            items, Rhino.Geometry, units=units.unit, metres_per_unit=units.metres_per_unit,
            resolution=settings.resolution, join_tolerance=tol, source=source, meta=meta)
    else:
        pay, notes = document.payload_from_meshes(items, Rhino.Geometry, units=units.unit,
                                                  source=source, meshing=_rhino_meshing)
        notes.append("numpy cannot load in this Python, so Breps were meshed by Rhino; the "
                     "exact NURBS sampler runs where numpy does")
        pay["meta"] = meta
    return pay, notes


def downflooding(doc):
    """Downflooding points of the document: point objects on a ``Downflooding`` layer, as
    the ``downflooding`` list of a GZ request (metres)."""
    found = []
    for obj in doc.Objects:
        g = obj.Geometry
        loc = getattr(g, "Location", None)
        if loc is None or not hasattr(loc, "X"):
            continue
        layer = layer_path(doc, obj.Attributes.LayerIndex)
        if rules.is_downflooding_layer(layer):
            found.append(((obj.Attributes.Name or "").strip() or None, loc, layer))
    return convert.downflooding_request(found, document_units(doc).metres_per_unit,
                                        "the document")
