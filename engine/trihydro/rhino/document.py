"""THE pipeline from Rhino objects to components, for rhino3dm and RhinoCommon alike.

The headless loader (:func:`trihydro.rhino.file3dm.load_3dm`), the Rhino plugin
(``plugin/trihydro_rhino/model.py``) and Grasshopper's ``TH Body`` all go through here, so
one document gives one body wherever it is read. The stages:

1. :func:`read_objects` walks a document's objects (a rhino3dm ``File3dm`` or a live
   ``RhinoDoc``: both have ``Objects``, ``Layers``, ``Attributes``) into :class:`Item`
   records, with their roles, names and user text (:mod:`trihydro.rhino.rules`). SubD
   objects are listed in the notes and skipped, objects without a role too.
2. :func:`group_items` groups items into :class:`Group` records, one per component: the
   same (role, layer, name). Conflicting densities or permeabilities are an error.
3. :func:`sample_groups` samples each group with :mod:`trihydro.nurbs.sampler` (numpy) at
   one model-wide chord tolerance, mirrors half hulls (``mirror``) with one model-wide weld
   tolerance, and gives :class:`SampledComponent` records, in document units.
4. :func:`check_components` applies the design-draft check (``trihydro.design_draft``:
   naked hull edges below that waterline are an error) and notes the naked edges.
5. :func:`payload_of` writes the engine's JSON payload (document units, named).

Stages 1, 2 and :func:`payload_from_meshes` (the fallback for a Python without numpy)
import only the standard library.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Optional

from ..errors import TrihydroError, note
from . import blocks, rules
from .convert import count, geometry_kind, mesh_from_rhino, point_from_rhino

#: The geometry kinds that can be (part of) a component.
SOLID_KINDS = blocks.SOLID_KINDS
layer_path, _object_id = blocks.layer_path, blocks.object_id


# ---------------------------------------------------------------------------------------
# Records

@dataclass
class Item:
    """One Rhino object with its role, as the pipeline reads it.

    Attributes
    ----------
    geometry : object
        The Rhino geometry (Brep, Surface, Extrusion, Mesh ...).
    role : str
    name : str
        The component it belongs to.
    layer : str
        Full layer path ("" when unknown).
    label : str
        How messages name the object.
    density, permeability : str, float or None
        As given (user text or a Grasshopper input); checked by :func:`group_items`.
    id : str
    kind : str or None
        "brep", "surface", "extrusion", "mesh" or "subd".
    space, cargo, open_to_sea : str or None
        A compartment's user text (see :mod:`trihydro.rhino.rules`).
    """

    geometry: object
    role: str
    name: str
    layer: str = ""
    label: str = ""
    density: object = None
    permeability: object = None
    id: str = ""
    kind: Optional[str] = None
    space: object = None
    cargo: object = None
    open_to_sea: object = None

    @classmethod
    def from_dict(cls, d):
        """An item from the dict ``{"geometry", "role", "name", "layer", "label", ...}``."""
        return cls(geometry=d["geometry"], role=d.get("role") or "hull",
                   name=str(d.get("name") or ""), layer=d.get("layer") or "",
                   label=str(d.get("label") or ""), density=d.get("density"),
                   permeability=d.get("permeability"), id=str(d.get("id") or ""),
                   kind=d.get("kind"), space=d.get("space"), cargo=d.get("cargo"),
                   open_to_sea=d.get("open_to_sea"))


@dataclass
class Collection:
    """What :func:`read_objects` found: the items, notes, and every object it saw."""

    items: List[Item]
    notes: List[str]
    held: List[str]


@dataclass
class Group:
    """One component's objects before sampling.

    Attributes
    ----------
    role, layer, name : str
        The key that makes objects one component.
    where : str
        Names the component's first object in messages.
    objects : list of (kind, geometry, label)
        As :func:`trihydro.nurbs.sampler.sample_objects` takes them (extrusions and
        surfaces as Breps).
    ids : list of str
    density, permeability : float or None
    space, cargo : str or None
    open_to_sea : bool
        A compartment's kind of space, cargo state and whether it is open to the sea.
    """

    role: str
    layer: str
    name: str
    where: str
    objects: list = field(default_factory=list)
    ids: List[str] = field(default_factory=list)
    density: Optional[float] = None
    permeability: Optional[float] = None
    space: Optional[str] = None
    cargo: Optional[str] = None
    open_to_sea: bool = False

    @property
    def key(self):
        """(role, layer, name): what makes objects one component."""
        return (self.role, self.layer, self.name)


@dataclass
class SampledComponent:
    """A sampled component in document units.

    Attributes
    ----------
    group : Group
    name : str
        The group's name, or it + " (mirror)" for a mirrored copy.
    mesh : trihydro.nurbs.sampler.SampledMesh
    mirrored : bool
    """

    group: Group
    name: str
    mesh: object
    mirrored: bool = False

    @property
    def role(self):
        """The component's role."""
        return self.group.role


# ---------------------------------------------------------------------------------------
# 1. Objects -> items

def read_objects(doc, geometry, picked=None, source="Rhino"):
    """The items of a document: its solid objects with their roles.

    Parameters
    ----------
    doc : rhino3dm.File3dm or Rhino.RhinoDoc
    geometry : module
        ``rhino3dm`` or ``Rhino.Geometry``: the geometry types.
    picked : iterable of object ids, optional
        Objects the user selected as the hulls: a picked object without a role is a hull,
        and objects not picked are left out unless they are tanks. None or empty: every
        object by its role.
    source : str
        Names the document in messages.

    Returns
    -------
    Collection
    """
    picked = {str(i) for i in (picked or ())}
    items, held, unassigned, subd, hidden = [], [], [], [], []
    notes, chains, tagged = [], {}, []
    off = blocks.off_layers(doc)
    for obj in doc.Objects:
        geom, attrs = obj.Geometry, obj.Attributes
        if blocks.is_definition_object(attrs):
            continue            # a block's template: only its placed instances count
        inst = blocks.is_instance(geom)
        kind = geometry_kind(geom, geometry)
        if kind not in SOLID_KINDS and not inst:
            continue
        layer = layer_path(doc, attrs.LayerIndex)
        oid = _object_id(obj)
        label = rules.object_label(attrs.Name, geom, oid)
        if blocks.is_hidden(attrs) or attrs.LayerIndex in off:
            hidden.append('"%s" (layer "%s"%s)' % (label, layer, ", hidden"
                                                   if blocks.is_hidden(attrs) else " off"))
            continue
        ut = rules.merge_user_text(rules.user_strings(attrs), rules.user_strings(geom))
        where = '%s: object "%s" on layer "%s"' % (source, label, layer)
        role, how = rules.role_and_reason(layer, ut, where)
        if picked and role != "ignore" and not rules.is_drawing_layer(layer):
            if oid in picked:
                role, how = role or "hull", how if role else "selection"
            elif role not in ("tank", "compartment") and not inst:
                continue
        if inst:
            if role == "ignore":
                continue
            outer = (role, how, layer, rules.component_name(ut, attrs.Name, "", ""))
            for leaf, xfs, block in blocks.expand(doc, geom, where):
                got = blocks.leaf(doc, geometry, source, leaf, xfs, block, outer, label,
                                  bool(picked) and oid not in picked, off,
                                  (held, unassigned, hidden))
                if got is not None:
                    items.append(_item(*got[:6], oid, got[6]))
                    key = (got[1], got[3], got[2])          # (role, layer, name)
                    ids = chains.setdefault(key, [])
                    if oid not in ids:
                        ids.append(oid)
                    tagged.append((items[-1], key, oid))
            continue
        held.append('"%s" (%s on layer "%s", %s)' % (
            label, type(geom).__name__, layer,
            ("role %s from %s" % (role, how)) if role else "no role"))
        if role == "ignore":
            continue
        if role is None:
            unassigned.append('"%s" (%s on layer "%s")' % (label, type(geom).__name__, layer))
            continue
        if kind == "subd":
            subd.append(label)
            continue
        items.append(_item(geom, role, rules.component_name(ut, attrs.Name, layer, label),
                           layer, label, ut, oid, kind))
    for it, key, oid in tagged:         # one component per placed instance of a block
        if len(chains[key]) > 1:
            it.name = "%s #%d" % (it.name, chains[key].index(oid) + 1)
    if hidden:
        note(notes, "%s: %d hidden objects or objects on layers that are off were left out, "
                    "as Rhino leaves them out of the model it shows: %s (show them, or turn "
                    "their layers on, to count them)" % (source, len(hidden), ", ".join(hidden)))
    if subd:
        note(notes, "%s: %d SubD objects skipped (%s): the sampler cannot evaluate SubD "
                    "surfaces; convert them in Rhino with ToNURBS or Mesh"
             % (source, len(subd), ", ".join('"%s"' % s for s in subd)))
    if unassigned:
        note(notes, "%s: %d objects have no role and were ignored: %s (give them user text "
                    "trihydro.role = hull|tank|ignore, or put them on a layer named Hull... "
                    "or Tank...)" % (source, len(unassigned), ", ".join(unassigned)))
    return Collection(items, notes, held)


def _item(geom, role, name, layer, label, ut, oid, kind):
    """An :class:`Item` of an object with its user text ``ut``."""
    return Item(geometry=geom, role=role, name=name, layer=layer, label=label,
                density=ut.get(rules.KEY_DENSITY), permeability=ut.get(rules.KEY_PERMEABILITY),
                id=oid, kind=kind, space=ut.get(rules.KEY_SPACE), cargo=ut.get(rules.KEY_CARGO),
                open_to_sea=ut.get(rules.KEY_OPEN_TO_SEA))


def require_hull(collection, source="Rhino"):
    """Raise unless the collection holds a hull; the message lists what it holds."""
    if any(it.role == "hull" for it in collection.items):
        return
    held = collection.held
    raise TrihydroError(
        "%s: no hull: no object has the role hull. The document holds %d objects: %s. Select "
        "the hull, put it on a layer whose name starts with Hull, or give it user text "
        "trihydro.role = hull" % (source, len(held), "; ".join(held[:12]) + (
            "; ..." if len(held) > 12 else "") if held else "none that are surfaces or meshes"))


# ---------------------------------------------------------------------------------------
# 2. Items -> groups

def group_items(items, geometry, source="Rhino"):
    """Items grouped into components by (role, layer, name), in order.

    Parameters
    ----------
    items : list of Item or dict
    geometry : module
        ``rhino3dm`` or ``Rhino.Geometry`` (to tell the kinds apart).
    source : str

    Returns
    -------
    list of Group
        Without the items whose role is ``ignore``.

    Raises
    ------
    TrihydroError
        An unknown role, a SubD or foreign object, an extrusion that cannot become a Brep,
        two objects of one component with different densities or permeabilities, or no
        hull at all.
    """
    groups, order = {}, []
    for i, it in enumerate(items):
        it = it if isinstance(it, Item) else Item.from_dict(it)
        role = it.role or "hull"
        if role not in rules.ROLES:
            raise TrihydroError("%s: item %d: unknown role %r (use %s)"
                                % (source, i, role, ", ".join(rules.ROLES)))
        if role == "ignore":
            continue
        name = str(it.name or it.layer or "%s %d" % (role, len(order) + 1))
        key = (role, it.layer or "", name)
        label = str(it.label or name)
        where = '%s: object "%s" on layer "%s"' % (source, label, it.layer or "")
        if key not in groups:
            groups[key] = Group(role, it.layer or "", name, where)
            order.append(key)
        g = groups[key]
        if it.density is not None:
            d = rules.user_number(it.density, rules.KEY_DENSITY, where)
            if g.density is not None and g.density != d:
                raise TrihydroError('%s: trihydro.density = %g, but another object of '
                                    'component "%s" says %g' % (where, d, name, g.density))
            g.density = d
        if it.permeability is not None:
            p = rules.permeability(it.permeability, where)
            if g.permeability is not None and g.permeability != p:
                raise TrihydroError('%s: trihydro.permeability = %g, but another object of '
                                    'component "%s" says %g' % (where, p, name,
                                                                g.permeability))
            g.permeability = p
        for k in ("space", "cargo"):
            if getattr(it, k):
                setattr(g, k, str(getattr(it, k)).strip())
        if it.open_to_sea is not None and rules.truthy(it.open_to_sea,
                                                       rules.KEY_OPEN_TO_SEA, where):
            g.open_to_sea = True
        g.objects.append(_sampler_object(it, geometry, label, where))
        g.ids.append(it.id)
    if not any(k[0] == "hull" for k in order):
        raise TrihydroError("%s: no hull: give at least one object with the role hull "
                            "(a Brep, surface or mesh)" % source)
    return [groups[k] for k in order]


def _sampler_object(it, geometry, label, where):
    """(kind, geometry, label) of an item for the sampler, extrusions as Breps."""
    geom = it.geometry
    kind = it.kind or geometry_kind(geom, geometry)
    if kind == "extrusion":
        geom, kind = geom.ToBrep(True), "brep"
        if geom is None:
            raise TrihydroError("%s: the extrusion cannot be turned into a Brep" % where)
    elif kind == "surface":
        # As Rhino keeps a surface object: a one-face Brep (so both libraries box it alike).
        geom, kind = geometry.Brep.CreateFromSurface(geom), "brep"
        if geom is None:
            raise TrihydroError("%s: the surface cannot be turned into a Brep (is it valid?)"
                                % where)
    if kind == "subd":
        raise TrihydroError('%s: "%s" is a SubD; convert it with ToNURBS or Mesh first'
                            % (where, label))
    if kind is None:
        raise TrihydroError('%s: "%s" is a %s, not a Brep, surface or mesh'
                            % (where, label, type(geom).__name__))
    return (kind, geom, label)


# ---------------------------------------------------------------------------------------
# 3. Groups -> sampled components

def bounding_box(geom):
    """(min, max) corners of a geometry's bounding box, RhinoCommon or rhino3dm."""
    try:
        bb = geom.GetBoundingBox(True)          # RhinoCommon: accurate box
    except TypeError:
        bb = geom.GetBoundingBox()              # rhino3dm
    return point_from_rhino(bb.Min), point_from_rhino(bb.Max)


def group_box(g):
    """The bounding box (lo, hi) of a group's objects (document units)."""
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for kind, geom, label in g.objects:
        a, b = bounding_box(geom)
        lo = [min(x, y) for x, y in zip(lo, a)]
        hi = [max(x, y) for x, y in zip(hi, b)]
    return lo, hi


def hull_boxes(groups):
    """The bounding box (lo, hi) of each hull group, for :func:`rules.model_resolution`."""
    return [group_box(g) for g in groups if g.role == "hull"]


def sample_groups(groups, adapter, resolution=None, metres_per_unit=1.0,
                  join_tolerance=None, mirror=None, source="Rhino", notes=None):
    """Sample every group at one chord tolerance, and mirror half hulls.

    Parameters
    ----------
    groups : list of Group
    adapter : trihydro.nurbs.sampler adapter
        ``Rhino3dmAdapter`` or ``RhinoCommonAdapter``.
    resolution : Resolution, str or dict, optional
        Lengths in metres (:func:`trihydro.nurbs.sampler.parse_resolution`).
    metres_per_unit : float
    join_tolerance : float, optional
        Document units (the document's absolute tolerance).
    mirror : bool or None
        None mirrors half hulls (one side of y = 0, naked edges on it); True also adds a
        mirrored copy of every closed component that lies on one side; False never mirrors.
    source : str
    notes : list, optional
        Notes are appended here.

    Returns
    -------
    components : list of SampledComponent
        Document units.
    extent : float
        The largest bounding-box extent of all components (document units).
    """
    import numpy as np

    from ..nurbs import sampler

    notes = [] if notes is None else notes
    rules.check_join_tolerance([(g.name, group_box(g)) for g in groups], join_tolerance,
                               metres_per_unit, source)
    res = resolution if isinstance(resolution, sampler.Resolution) else \
        sampler.parse_resolution(resolution)
    res_model = rules.model_resolution(res.scaled(1.0 / float(metres_per_unit)),
                                       hull_boxes(groups))
    samples = []
    for g in groups:
        m = sampler.sample_objects(g.objects, adapter, res_model, join_tolerance, source)
        notes.extend(m.notes)
        samples.append((g, m))
    lo = np.min([m.vertices.min(axis=0) for g, m in samples], axis=0)
    hi = np.max([m.vertices.max(axis=0) for g, m in samples], axis=0)
    weld = rules.weld_tolerance(float(np.linalg.norm(hi - lo)), join_tolerance)
    out, one_sided = [], []
    for g, m in samples:
        side = sampler.half_side(m.vertices, m.naked_edges, weld) if mirror is not False else 0
        mirrored = False
        if side != 0:
            m = sampler.mirror_half(m, weld)
            mirrored = True
            note(notes, '%s: component "%s" is a half hull (all y %s 0, open along the '
                        'centre plane); mirrored about y = 0'
                 % (source, g.name, ">=" if side > 0 else "<="))
        out.append(SampledComponent(g, g.name, m, mirrored))
        y = m.vertices[:, 1]
        if not mirrored and (y.min() > weld or y.max() < -weld):
            one_sided.append(len(out) - 1)
    if mirror is True:
        for i in one_sided:
            c = out[i]
            out.append(SampledComponent(c.group, c.name + " (mirror)",
                                        sampler.mirror_copy(c.mesh), True))
            note(notes, '%s: component "%s" lies on one side of the centre plane; a '
                        'mirrored copy was added (mirror=True)' % (source, c.name))
    elif any(c.mirrored for c in out) and one_sided:
        note(notes, "%s: the model looks half-modelled, but %s lie on one side of the "
                    "centre plane and were not mirrored; pass mirror=True to mirror them too"
             % (source, ", ".join('"%s"' % out[i].name for i in one_sided)))
    return out, float((hi - lo).max())


# ---------------------------------------------------------------------------------------
# 4. Checks

def check_components(components, metres_per_unit=1.0, design_draft=None, source="Rhino",
                     notes=None):
    """The design-draft check, and a note for each component with naked edges.

    Parameters
    ----------
    components : list of SampledComponent
        Document units.
    metres_per_unit : float
    design_draft : float, optional
        ``trihydro.design_draft`` (m): a hull with naked edges below the upright waterline
        z = design_draft is an error.
    source : str
    notes : list, optional

    Raises
    ------
    TrihydroError
        From :func:`trihydro.nurbs.sampler.check_watertight`, naming the hull and the edge.
    """
    from ..nurbs import sampler

    notes = [] if notes is None else notes
    for c in components:
        edges = c.mesh.naked_edges
        if not edges or c.role == "windage":      # windage need not be closed
            continue
        ms = c.mesh.scaled(metres_per_unit) if metres_per_unit != 1.0 else c.mesh
        if c.role == "hull" and isinstance(design_draft, float):
            sampler.check_watertight(ms, float(design_draft),
                                     where='%s: hull "%s"' % (source, c.name))
        note(notes, '%s: component "%s" has %d naked edges: %s' % (
            source, c.name, len(edges), "; ".join(e.describe() for e in ms.naked_edges[:5])
            + ("; ..." if len(edges) > 5 else "")))


# ---------------------------------------------------------------------------------------
# 5. The payload

def component_payload(group, name, vertices, faces):
    """One component of the payload (vertices and faces as lists), with its group's data.

    Parameters
    ----------
    group : Group
    name : str
    vertices, faces : list

    Returns
    -------
    dict
        ``{"name", "role", "vertices", "faces"}`` and, when set, ``density``,
        ``permeability``, ``space``, ``cargo``, ``open_to_sea``.
    """
    c = {"name": name, "role": group.role, "vertices": vertices, "faces": faces}
    if group.density is not None:
        c["density"] = group.density
    if group.permeability is not None:
        c["permeability"] = group.permeability
    if group.space:
        c["space"] = group.space
    if group.cargo:
        c["cargo"] = group.cargo
    if group.open_to_sea:
        c["open_to_sea"] = True
    return c


def payload_of(components, units, source, meta=None):
    """The engine's JSON payload of sampled components.

    Parameters
    ----------
    components : list of SampledComponent
    units : str
        The document unit's short name ("m", "mm" ...): vertices stay in it.
    source : str
    meta : dict, optional
        The document's ``trihydro.*`` user text.

    Returns
    -------
    dict
        ``{"units", "components", "source"[, "meta"]}``.
    """
    comps = [component_payload(c.group, c.name, c.mesh.vertices.tolist(),
                               c.mesh.faces.tolist()) for c in components]
    pay = {"units": units, "components": comps, "source": source}
    if meta is not None:
        pay["meta"] = meta
    return pay


def document_meta(doc, source="Rhino"):
    """The ``trihydro.*`` document user text of a RhinoDoc (``Strings.GetKey/GetValue``)
    or a File3dm (``Strings[i]`` pairs), values parsed by
    :func:`trihydro.rhino.rules.parse_user_value`. Keys are compared lower-cased, as
    object user text is (two that differ only in case are an error naming both); a
    ``trihydro.design_draft`` that is not a finite draft of at least 0 is an error."""
    st = doc.Strings
    pairs = []
    for i in range(count(st)):
        if hasattr(st, "GetKey"):
            k = st.GetKey(i)
            pairs.append((k, st.GetValue(k)))
        else:
            pairs.append(tuple(st[i]))
    out, said = {}, {}
    for k, v in pairs:
        key = str(k or "").strip()
        if not key or v is None or not key.lower().startswith("trihydro."):
            continue
        low = key.lower()
        if low in said:
            raise TrihydroError("%s: document user text %s and %s differ only in case: "
                                "keep one" % (source, said[low], key))
        said[low] = key
        out[low] = rules.parse_user_value(v)
    d = out.get(rules.KEY_DESIGN_DRAFT)
    if d is not None and not (isinstance(d, float) and math.isfinite(d) and d >= 0):
        raise TrihydroError("%s: document user text %s = %r is not a finite draft of at "
                            "least 0 (m above the model's z = 0)"
                            % (source, said[rules.KEY_DESIGN_DRAFT], d))
    return out


def design_draft_of(meta):
    """``trihydro.design_draft`` (m) of the document meta, or None."""
    d = (meta or {}).get(rules.KEY_DESIGN_DRAFT)
    return d if isinstance(d, float) else None


# ---------------------------------------------------------------------------------------
# The whole pipeline

def components_from_items(items, geometry, adapter, metres_per_unit=1.0, resolution=None,
                          join_tolerance=None, mirror=None, source="Rhino", meta=None,
                          notes=None):
    """Stages 2-4: items → checked, sampled components (document units).

    Parameters
    ----------
    items : list of Item or dict
    geometry : module
        ``rhino3dm`` or ``Rhino.Geometry``.
    adapter : sampler adapter for that library
    metres_per_unit, resolution, join_tolerance, mirror
        See :func:`sample_groups`.
    source : str
    meta : dict, optional
        The document meta; its ``trihydro.design_draft`` is checked.
    notes : list, optional
        Notes are appended here.

    Returns
    -------
    components : list of SampledComponent
    extent : float
        Document units.
    """
    notes = [] if notes is None else notes
    groups = group_items(items, geometry, source)
    comps, extent = sample_groups(groups, adapter, resolution, metres_per_unit,
                                  join_tolerance, mirror, source, notes)
    hint = size_note(extent, metres_per_unit, source)
    if hint:
        note(notes, hint)
    check_components(comps, metres_per_unit, design_draft_of(meta), source, notes)
    return comps, extent


def size_note(extent, metres_per_unit, source="Rhino"):
    """A note when the document's size says its unit system is wrong, else None.

    :func:`trihydro.units.unit_hint` (the one rule) in Rhino's terms: the document unit and
    the fix name Rhino unit systems.

    Parameters
    ----------
    extent : float
        Largest bounding-box extent of the components (document units).
    metres_per_unit : float
    source : str

    Returns
    -------
    str or None
    """
    from ..units import METRES, RHINO_UNIT_SYSTEMS, unit_hint
    names = {short: name for name, short in RHINO_UNIT_SYSTEMS.items()}
    short = next((k for k, v in METRES.items() if v == float(metres_per_unit)), None)
    unit = names.get(short, short or "%g m" % metres_per_unit)

    def fix(guess):
        return ("Then set the document units to %s (Rhino: Properties > Units, without "
                "scaling the model)" % names.get(guess, guess))

    hint = unit_hint(extent * metres_per_unit, unit, metres_per_unit, fix=fix)
    return "%s: %s" % (source, hint) if hint else None


def document_components(doc, geometry, adapter, metres_per_unit=1.0, resolution=None,
                        join_tolerance=None, mirror=None, picked=None, source="Rhino",
                        meta=None):
    """A document's sampled, checked components (stages 1-4), and notes.

    Parameters
    ----------
    doc : rhino3dm.File3dm or Rhino.RhinoDoc
    geometry : module
        ``rhino3dm`` or ``Rhino.Geometry``.
    adapter : sampler adapter for that library
    metres_per_unit, resolution, join_tolerance, mirror
        See :func:`sample_groups`.
    picked : iterable of object ids, optional
        See :func:`read_objects`.
    source : str
    meta : dict, optional
        The document meta (default: read from ``doc``).

    Returns
    -------
    components : list of SampledComponent
    notes : list of str
    extent : float
        Document units.
    """
    col = read_objects(doc, geometry, picked, source)
    require_hull(col, source)
    notes = list(col.notes)
    meta = document_meta(doc, source) if meta is None else meta
    comps, extent = components_from_items(col.items, geometry, adapter, metres_per_unit,
                                          resolution, join_tolerance, mirror, source, meta,
                                          notes)
    return comps, notes, extent


def document_payload(doc, geometry, adapter, units, metres_per_unit=1.0, resolution=None,
                     join_tolerance=None, mirror=None, picked=None, source="Rhino"):
    """A document's payload (all stages), and notes.

    Parameters
    ----------
    units : str
        The document unit's short name.
    Others
        See :func:`document_components`.

    Returns
    -------
    payload : dict
        ``{"units", "components", "source", "meta"}``.
    notes : list of str
    """
    meta = document_meta(doc, source)
    comps, notes, _ = document_components(doc, geometry, adapter, metres_per_unit,
                                          resolution, join_tolerance, mirror, picked, source,
                                          meta)
    return payload_of(comps, units, source, meta), notes


def payload_from_rhino(items, geometry, units="m", metres_per_unit=1.0, resolution=None,
                       join_tolerance=None, source="Rhino", mirror=None, adapter=None,
                       meta=None):
    """The payload of items (stages 2-5): the plugin's items, or Grasshopper's inputs.

    Parameters
    ----------
    items : list of Item or dict
        ``{"geometry", "role", "name", "layer", "label", "density", "permeability"}``;
        items with the same role, layer and name form one component.
    geometry : module
        ``Rhino.Geometry`` (or a stand-in).
    units : str
    metres_per_unit : float
    resolution, join_tolerance, mirror
        See :func:`sample_groups`.
    source : str
    adapter : sampler adapter, optional
        Default :class:`~trihydro.nurbs.sampler.RhinoCommonAdapter` over ``geometry``.
    meta : dict, optional
        The document meta: checked (``trihydro.design_draft``) and put in the payload.

    Returns
    -------
    payload : dict
        ``{"units", "components", "source"[, "meta"]}``.
    notes : list of str
    """
    from ..nurbs import sampler

    ad = adapter or sampler.RhinoCommonAdapter(geometry)
    notes = []
    comps, _ = components_from_items(items, geometry, ad, metres_per_unit, resolution,
                                     join_tolerance, mirror, source, meta, notes)
    return payload_of(comps, units, source, meta), notes


def payload_from_meshes(items, geometry, units="m", source="Rhino", meshing=None):
    """The payload without numpy: meshes as they are, Breps meshed by Rhino.

    ``meshing(brep) -> list of meshes`` turns a Brep into meshes (inside Rhino:
    ``Mesh.CreateFromBrep``). Identical vertices are merged by the engine's loader, which
    also checks that each component is closed. Half hulls are not mirrored here.
    """
    groups = group_items(items, geometry, source)
    comps = []
    for g in groups:
        verts, faces = [], []
        for kind, geom, label in g.objects:
            if kind == "mesh":
                meshes = [geom]
            elif kind in ("brep", "surface") and meshing is not None:
                meshes = list(meshing(geom) or [])
                if not meshes:
                    raise TrihydroError('%s: Rhino could not mesh "%s"' % (source, g.name))
            else:
                raise TrihydroError('%s: "%s" (%s) needs the NURBS sampler, which needs '
                                    'numpy in this Python; give a mesh, or use a Python '
                                    'with numpy' % (source, g.name, type(geom).__name__))
            for mesh in meshes:
                v, f = mesh_from_rhino(mesh)
                off = len(verts)
                verts.extend(v)
                faces.extend((a + off, b + off, c + off) for a, b, c in f)
        comps.append(component_payload(g, g.name, [list(p) for p in verts],
                                       [list(f) for f in faces]))
    return {"units": units, "components": comps, "source": source}, []
