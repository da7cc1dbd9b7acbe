"""What Rhino shows is what floats: block instances, block definitions and hidden objects.

:func:`trihydro.rhino.document.read_objects` asks this module, for rhino3dm's ``File3dm``
and RhinoCommon's ``RhinoDoc`` alike:

- **Block definitions.** The geometry of a block definition (rhino3dm lists it among the
  objects, with ``Attributes.Mode == InstanceDefinitionObject``) is not part of the model
  where the definition keeps it: it is a template, and never counted by itself
  (RhinoCommon's ``doc.Objects`` does not list it either).
- **Block instances.** Each placed instance (an ``InstanceReference``) is expanded as
  Rhino draws it: its definition's objects transformed by the instance's transform,
  nested blocks too (each level's transform applied in turn), up to :data:`MAX_DEPTH`
  levels.
- **Hidden objects.** Hidden objects and objects on a layer that is off (or under a
  parent layer that is off) are left out, as RhinoCommon's ``doc.Objects`` (the plugin's
  document) leaves them out; the loader names them in a note.

Only the standard library is imported (the plugin reads documents in a Python without
numpy).
"""
from __future__ import annotations

from ..errors import TrihydroError
from . import rules
from .convert import count, geometry_kind

#: The geometry kinds that can be (part of) a component.
SOLID_KINDS = ("brep", "extrusion", "mesh", "surface", "subd")

#: The deepest nesting of blocks expanded (a deeper one is an error: a cycle, or a
#: document no one drew by hand).
MAX_DEPTH = 32


def object_id(obj):
    """The object's id (RhinoCommon: RhinoObject.Id; rhino3dm: Attributes.Id)."""
    oid = getattr(obj, "Id", None)           # RhinoCommon: RhinoObject.Id
    if oid is None:
        oid = obj.Attributes.Id              # rhino3dm: File3dmObject.Attributes.Id
    return str(oid)


def layer_path(doc, index):
    """Full path of the layer ``index`` of a File3dm or RhinoDoc ("" when none)."""
    try:
        ly = doc.Layers[index]
    except (IndexError, TypeError):
        return ""
    return ly.FullPath or ly.Name or ""


def _mode(attrs):
    """The object's mode name ("Normal", "Hidden", "InstanceDefinitionObject"...)."""
    mode = getattr(attrs, "Mode", None)
    return "" if mode is None else str(getattr(mode, "name", mode)).split(".")[-1]


def is_definition_object(attrs):
    """True for an object that belongs to a block definition (not a placed object)."""
    if getattr(attrs, "IsInstanceDefinitionObject", False) is True:
        return True
    return _mode(attrs) == "InstanceDefinitionObject"


def is_hidden(attrs):
    """True for a hidden object (its own visibility off, or its mode Hidden)."""
    return getattr(attrs, "Visible", True) is False or _mode(attrs) == "Hidden"


def is_instance(geom):
    """True for a block instance (rhino3dm ``InstanceReference``, RhinoCommon
    ``InstanceReferenceGeometry``)."""
    return hasattr(geom, "ParentIdefId") and hasattr(geom, "Xform")


def off_layers(doc):
    """Indices of the layers that are off, themselves or through a parent layer."""
    try:
        layers = [doc.Layers[i] for i in range(count(doc.Layers))]
    except (TypeError, IndexError, AttributeError):
        return set()
    by_id = {str(getattr(ly, "Id", "")): ly for ly in layers}

    def own_off(ly):
        vis = getattr(ly, "IsVisible", None)          # RhinoCommon
        if vis is None:
            vis = getattr(ly, "Visible", True)        # rhino3dm
        return vis is False

    out = set()
    for i, ly in enumerate(layers):
        seen, cur = 0, ly
        while cur is not None and seen <= MAX_DEPTH:
            if own_off(cur):
                out.add(getattr(ly, "Index", i))
                break
            cur = by_id.get(str(getattr(cur, "ParentLayerId", None)))
            seen += 1
    return out


def definition(doc, geom, where):
    """(name, objects) of the block definition an instance places."""
    table = getattr(doc, "InstanceDefinitions", None)
    idef = table.FindId(geom.ParentIdefId) if table is not None else None
    if idef is None:
        raise TrihydroError("%s: the block instance's definition %s is not in the document"
                            % (where, geom.ParentIdefId))
    if hasattr(idef, "GetObjects"):                    # RhinoCommon: RhinoObject[]
        objs = list(idef.GetObjects() or [])
    else:                                              # rhino3dm: ids in the object table
        objs = [doc.Objects.FindId(i) for i in idef.GetObjectIds()]
    return str(getattr(idef, "Name", "") or ""), [o for o in objs if o is not None]


def expand(doc, geom, where, depth=0):
    """The objects a block instance places, nested blocks expanded.

    Parameters
    ----------
    doc : rhino3dm.File3dm or Rhino.RhinoDoc
    geom : InstanceReference
    where : str
        Names the instance in messages.

    Returns
    -------
    list of (object, transforms, block)
        Each leaf object of the definition (not an instance), the transforms to apply to
        its geometry in turn (innermost first), and the name of the outermost block.
    """
    if depth >= MAX_DEPTH:
        raise TrihydroError("%s: blocks nested more than %d deep (does a block contain "
                            "itself?)" % (where, MAX_DEPTH))
    name, objs = definition(doc, geom, where)
    out = []
    for obj in objs:
        g = obj.Geometry
        if is_instance(g):
            for leaf, xfs, _ in expand(doc, g, '%s > block "%s"' % (where, name), depth + 1):
                out.append((leaf, xfs + [geom.Xform], name))
        else:
            out.append((obj, [geom.Xform], name))
    return out


def placed(geom, kind, transforms, geometry, where):
    """A copy of a definition object's geometry, moved to where the instance puts it.

    Extrusions and surfaces become Breps first (as the sampler takes them).

    Returns
    -------
    (geometry, kind)
    """
    if kind == "extrusion":
        g, kind = geom.ToBrep(True), "brep"
    elif kind == "surface":
        g, kind = geometry.Brep.CreateFromSurface(geom), "brep"
    else:
        g = geom.Duplicate()
    if g is None:
        raise TrihydroError("%s: the block's geometry cannot be copied" % where)
    for xf in transforms:
        if g.Transform(xf) is False:
            raise TrihydroError("%s: the block instance's transform cannot be applied to "
                                "its geometry" % where)
    return g, kind


def leaf(doc, geometry, source, obj, transforms, block, outer, label, unpicked, off, lists):
    """What one object a block instance places gives the document's item list.

    Its role is the definition object's own (user text, else its layer), else the
    instance's; its name the object's (``trihydro.name``, else its name), else the
    instance's, else the block's. Objects that give no item are listed: in ``held``
    (what the document holds), ``unassigned`` (no role, or a SubD) or ``hidden``.

    Parameters
    ----------
    obj : the definition object
    transforms : list
        From :func:`expand`.
    block : str
    outer : tuple
        The instance's (role, how, layer, name).
    label : str
        The instance's label.
    unpicked : bool
        The user picked objects, not this instance: only tanks and compartments count.
    off : set
        :func:`off_layers`.
    lists : (held, unassigned, hidden)

    Returns
    -------
    tuple or None
        ``(geometry, role, name, layer, label, user_text, kind)``, the geometry placed.
    """
    held, unassigned, hidden = lists
    geom, attrs = obj.Geometry, obj.Attributes
    kind = geometry_kind(geom, geometry)
    if kind not in SOLID_KINDS:
        return None
    layer = layer_path(doc, attrs.LayerIndex)
    inner = rules.object_label(attrs.Name, geom, object_id(obj))
    where = '%s: object "%s" of block "%s" (instance "%s")' % (source, inner, block, label)
    if is_hidden(attrs) or attrs.LayerIndex in off:
        hidden.append('"%s" of block "%s" (layer "%s")' % (inner, block, layer))
        return None
    ut = rules.merge_user_text(rules.user_strings(attrs), rules.user_strings(geom))
    role, how = rules.role_and_reason(layer, ut, where)
    if role is None:
        role, how, layer = outer[0], outer[1], outer[2]
    if unpicked and role not in ("tank", "compartment"):
        return None
    held.append('"%s" (%s of block "%s" on layer "%s", %s)' % (
        inner, type(geom).__name__, block, layer,
        ("role %s from %s" % (role, how)) if role else "no role"))
    if role == "ignore":
        return None
    if role is None or kind == "subd":
        unassigned.append('"%s" (%s of block "%s" on layer "%s"%s)' % (
            inner, type(geom).__name__, block, layer, ", a SubD" if kind == "subd" else ""))
        return None
    geom, kind = placed(geom, kind, transforms, geometry, where)
    name = rules.component_name(ut, attrs.Name, "", "") or outer[3] or block
    return geom, role, name, layer, '%s of block "%s"' % (inner, block), ut, kind
