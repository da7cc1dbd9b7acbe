"""The rules that turn Rhino objects into components: one copy for every path.

The headless ``.3dm`` loader (:mod:`trihydro.rhino.file3dm`), the Rhino plugin and the
Grasshopper components all read objects through :mod:`trihydro.rhino.document`, which
asks this module how:

- **Roles.** Objects on a layer under ``TriHydro`` (what trihydro draws back) are never
  part of the body, whatever their user text says. Otherwise the user text
  ``trihydro.role`` (hull, tank, compartment, windage or ignore) decides, else the layer
  path: the deepest level whose name starts with "Hull", "Tank", "Compartment" or "Windage"
  (case-insensitive).
- **Names.** User text ``trihydro.name``, else the object name, else the layer path, else a
  label made of the geometry type and the object id.
- **User text.** Keys are compared lower-cased, values stripped; the object attributes'
  user text wins over the geometry's. Values are parsed by :func:`parse_user_value`.
- **Tanks.** ``trihydro.density`` (t/m³) and ``trihydro.permeability`` (0-1]; two objects
  of one component that disagree are an error.
- **Compartments.** ``trihydro.permeability``, ``trihydro.space`` (``data/spaces.toml``),
  ``trihydro.cargo`` (full, partial, empty) and ``trihydro.open_to_sea`` (:func:`truthy`).
- **Tolerances.** One chord tolerance for the whole model (:func:`model_resolution`) and
  one weld tolerance (:func:`weld_tolerance`).

Only the standard library is imported: the plugin reads roles in a Python without numpy.
"""
from __future__ import annotations

import math
import re

from ..errors import TrihydroError
from ..hydro.roles import ROLES

#: User-text keys (lower case).
KEY_ROLE = "trihydro.role"
KEY_NAME = "trihydro.name"
KEY_DENSITY = "trihydro.density"
KEY_PERMEABILITY = "trihydro.permeability"
KEY_DESIGN_DRAFT = "trihydro.design_draft"
KEY_SPACE = "trihydro.space"
KEY_CARGO = "trihydro.cargo"
KEY_OPEN_TO_SEA = "trihydro.open_to_sea"
#: A compartment's user text (besides trihydro.permeability): its kind of space, its cargo
#: state and whether it is open to the sea (docs/damage.md).
COMPARTMENT_KEYS = (KEY_SPACE, KEY_CARGO, KEY_OPEN_TO_SEA)

#: The top layer trihydro draws on; nothing under it is part of the body.
DRAWING_ROOT = "TriHydro"

#: The weld tolerance's floor, relative to the model's bounding-box diagonal.
REL_WELD = 1e-7


def layer_levels(path):
    """The levels of a layer path ``"A::B::C"``, stripped and lower-cased.

    Parameters
    ----------
    path : str or None

    Returns
    -------
    list of str
    """
    return [p.strip().lower() for p in str(path or "").split("::")]


def is_drawing_layer(path):
    """True for a layer under ``TriHydro`` (what trihydro draws back into the document)."""
    return layer_levels(path)[0] == DRAWING_ROOT.lower()


def role_from_layer(path):
    """hull / tank / compartment / windage / ignore from a layer path, or None.

    ``TriHydro::...`` (what trihydro draws) is ignored; otherwise the deepest level whose
    name starts with "Hull", "Tank", "Compartment" or "Windage" decides.

    Parameters
    ----------
    path : str or None

    Returns
    -------
    str or None
    """
    if not path:
        return None
    parts = layer_levels(path)
    if parts[0] == DRAWING_ROOT.lower():
        return "ignore"
    for p in reversed(parts):
        if p.startswith("hull"):
            return "hull"
        if p.startswith("tank"):
            return "tank"
        if p.startswith("compartment"):
            return "compartment"
        if p.startswith("windage"):
            return "windage"
    return None


def role_and_reason(layer_path, user_text=None, where="object"):
    """An object's role and what gave it: ``(role or None, "layer" | "user text")``.

    Parameters
    ----------
    layer_path : str
    user_text : dict, optional
        Keys lower-cased (see :func:`merge_user_text`).
    where : str
        Names the object in the message of a bad role.

    Raises
    ------
    TrihydroError
        For a ``trihydro.role`` that is not one of :data:`trihydro.hydro.roles.ROLES`.
    """
    if is_drawing_layer(layer_path):
        return "ignore", "layer"
    ut = {str(k).lower(): v for k, v in (user_text or {}).items()}
    role = str(ut.get(KEY_ROLE) or "").strip().lower() or None
    if role is not None:
        if role not in ROLES:
            raise TrihydroError("%s: user text trihydro.role = %r (use %s)"
                                % (where, role, ", ".join(ROLES)))
        return role, "user text"
    return role_from_layer(layer_path), "layer"


def role_of(layer_path, user_text=None, default=None, where="object"):
    """An object's role (see the module docstring), else ``default``."""
    return role_and_reason(layer_path, user_text, where)[0] or default


def is_downflooding_layer(path):
    """A layer for downflooding points: a level named ``Downflooding...`` (not under
    ``TriHydro``)."""
    parts = layer_levels(path)
    return parts[0] != DRAWING_ROOT.lower() and any(p.startswith("downflooding")
                                                    for p in parts)


def user_strings(obj):
    """User text of ObjectAttributes or a geometry, RhinoCommon or rhino3dm, as a dict.

    RhinoCommon gives a ``NameValueCollection`` (``AllKeys``, ``Get``), rhino3dm a
    sequence of pairs. Keys are lower-cased and values stripped; objects that cannot hold
    user text give ``{}``.
    """
    try:
        nv = obj.GetUserStrings()
    except Exception:               # noqa: BLE001 -- objects without user text
        return {}
    if nv is None:
        return {}
    keys = getattr(nv, "AllKeys", None)
    pairs = [(k, nv.Get(k)) for k in keys] if keys is not None else list(nv)
    return {str(k).strip().lower(): str(v).strip() for k, v in pairs}


def merge_user_text(*sources):
    """One dict of user text: earlier sources win (attributes before geometry)."""
    out = {}
    for src in sources:
        for k, v in (src or {}).items():
            out.setdefault(str(k).lower(), v)
    return out


def parse_user_value(text):
    """A user-text value: a number, a list of numbers ("x,y,z", also ; or blanks between
    them), or else the text itself."""
    s = str(text).strip()
    try:
        return float(s)
    except ValueError:
        pass
    parts = [p for p in re.split(r"[,;\s]+", s) if p]
    try:
        vals = [float(p) for p in parts]
        if len(vals) > 1:
            return vals
    except ValueError:
        pass
    return s


#: The words of a user-text flag (any case).
TRUE_WORDS = ("true", "yes", "1", "on", "y")
FALSE_WORDS = ("false", "no", "0", "off", "n")


def truthy(v, key="flag", where="object"):
    """A user-text flag: true/yes/1/on/y or false/no/0/off/n (any case), a bool, or the
    number 1 or 0; anything else is an error naming the object and the key (a word that
    is neither, "open" or "ja", must not silently mean false)."""
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)) and v in (0, 1):
        return v == 1
    s = str(v).strip().lower()
    if s in TRUE_WORDS or s in FALSE_WORDS:
        return s in TRUE_WORDS
    raise TrihydroError("%s: user text %s = %r must be true or false (%s; or %s)"
                        % (where, key, v, "/".join(TRUE_WORDS), "/".join(FALSE_WORDS)))


def user_number(value, key, where):
    """A user-text number, or an error naming the key and the object.

    Parameters
    ----------
    value : str or float
    key : str
        The user-text key, for the message.
    where : str

    Returns
    -------
    float
    """
    try:
        return float(value)
    except (TypeError, ValueError):
        raise TrihydroError("%s: user text %s = %r is not a number" % (where, key, value))


def permeability(value, where):
    """The permeability of a tank, checked to lie in (0, 1]."""
    p = user_number(value, KEY_PERMEABILITY, where)
    if not 0.0 < p <= 1.0:
        raise TrihydroError("%s: trihydro.permeability = %g must be in (0, 1]" % (where, p))
    return p


def object_label(name, geometry, object_id):
    """How messages name an object: its name, else its geometry type and id."""
    name = (name or "").strip()
    if name:
        return name
    return "%s %s" % (type(geometry).__name__, str(object_id)[:8])


def component_name(user_text, object_name, layer, label):
    """The component an object belongs to (see the module docstring)."""
    return (user_text.get(KEY_NAME) or (object_name or "").strip() or layer or label)


def weld_tolerance(diagonal, join_tolerance=None):
    """Points closer than this are one when half hulls are mirrored and welded.

    Parameters
    ----------
    diagonal : float
        The bounding-box diagonal of the whole model (model units).
    join_tolerance : float, optional
        The document's absolute tolerance (model units).

    Returns
    -------
    float
        max(REL_WELD × diagonal, join_tolerance).
    """
    return max(REL_WELD * float(diagonal), float(join_tolerance or 0.0))


def model_resolution(res_model, hull_boxes):
    """One chord tolerance for a whole model.

    Unless a tolerance is given, it is the relative tolerance times the thickness (the
    smallest box extent, at least 1 % of the box diagonal) of the largest hull component
    by box volume: the body's displacement is what must be accurate, so a thin ama need
    not be meshed finer than the main hull.

    Parameters
    ----------
    res_model : trihydro.nurbs.sampler.Resolution
        In model units.
    hull_boxes : iterable of (lo, hi)
        Each hull component's bounding box, two sequences of 3 numbers.

    Returns
    -------
    Resolution
        ``res_model`` itself, or a copy with its ``tolerance`` set.
    """
    if res_model.tolerance is not None:
        return res_model
    best = None
    for lo, hi in hull_boxes:
        ext = [float(y) - float(x) for x, y in zip(lo, hi)]
        if all(math.isfinite(e) for e in ext):
            vol = ext[0] * ext[1] * ext[2]
            if best is None or vol > best[0]:
                best = (vol, max(min(ext), 0.01 * math.sqrt(sum(e * e for e in ext))))
    if best is None or not best[1] > 0:
        return res_model
    d = res_model.as_dict()
    d["tolerance"] = res_model.rel_tolerance * best[1]
    return type(res_model)(**d)


#: The largest document absolute tolerance, as a fraction of a component's box diagonal,
#: that joins and welds its surfaces without merging its own corners.
MAX_JOIN_FRACTION = 0.05


def check_join_tolerance(boxes, join_tolerance, metres_per_unit=1.0, source="Rhino"):
    """Refuse a document absolute tolerance on the scale of a component itself.

    Points within the tolerance are one (the join of surfaces, the weld of meshes and
    half hulls): 2 m on a 10 m box, or Rhino's 0.001 units in a nautical-mile document
    (1.852 m), weld the component flat, and the sampler's error would blame its triangles.

    An object smaller than the tolerance itself (a speck) is left to the sampler, whose
    "sample to no triangles" error says so.

    Parameters
    ----------
    boxes : list of (name, (lo, hi))
        Each component's name and bounding box (document units).
    join_tolerance : float or None
        The document's absolute tolerance (document units).
    metres_per_unit : float
    source : str

    Raises
    ------
    TrihydroError
        Naming the tolerance (document units and metres) and the component's size.
    """
    if not join_tolerance:
        return
    from ..units import RHINO_METRES
    unit = next((k for k, v in RHINO_METRES.items() if v == metres_per_unit), None)
    for name, (lo, hi) in boxes:
        size = math.dist(lo, hi) if all(map(math.isfinite, list(lo) + list(hi))) else None
        if size and MAX_JOIN_FRACTION * size < join_tolerance < size:
            m = float(metres_per_unit)
            raise TrihydroError(
                '%s: the document\'s absolute tolerance, %g %s (%.4g m), is %.0f %% of '
                'component "%s" (%.4g m across): points within it are joined into one, '
                "which would weld the component flat; set a smaller absolute tolerance "
                "(Rhino: Document Properties > Units), under %g %% of the component"
                % (source, join_tolerance, unit or "model units", join_tolerance * m,
                   100.0 * join_tolerance / size, name, size * m,
                   100 * MAX_JOIN_FRACTION))
