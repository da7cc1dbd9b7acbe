"""What the drawings draw on: the document adapter protocol, its units, layers and labels.

A *document adapter* (:class:`Document`) is a small protocol of five operations,
``add_layer``, ``clear_layer``, ``add_polyline``, ``add_point`` and ``add_text``, plus the
document's length unit (:class:`Units`). :mod:`trihydro.rhino.draw` draws through it;
:class:`RecordingDocument` only records (tests, previews, Grasshopper). Here too are the
layer names and colours, the user-text form of values, and the numpy-free vector and label
helpers that the drawings and the charts (:mod:`trihydro.rhino.charts`) share.

This module imports neither numpy nor Rhino, nor any other part of trihydro but its errors
and unit table.
"""
from __future__ import annotations

import math

from ..errors import TrihydroError
from ..units import METRES, RHINO_UNIT_SYSTEMS

ROOT = "TriHydro"

#: Layer of each kind of drawing, and its colour (r, g, b, a).
LAYERS = {
    "hydro_chart": ("TriHydro::Hydrostatics::Chart", (70, 70, 70, 255)),
    "hydro_curves": ("TriHydro::Hydrostatics::Curves", (120, 60, 200, 255)),
    "waterlines": ("TriHydro::Hydrostatics::Waterlines", (0, 110, 255, 255)),
    "eq_plane": ("TriHydro::Equilibrium::Waterplane", (0, 170, 220, 255)),
    "eq_loops": ("TriHydro::Equilibrium::Loops", (0, 80, 200, 255)),
    "eq_points": ("TriHydro::Equilibrium::Centres", (220, 30, 30, 255)),
    "gz_chart": ("TriHydro::GZ::Chart", (70, 70, 70, 255)),
    "gz_curve": ("TriHydro::GZ::Curve", (200, 0, 120, 255)),
    "gz_criteria": ("TriHydro::GZ::Criteria", (40, 40, 40, 255)),
    "fs_surfaces": ("TriHydro::Tanks::FreeSurfaces", (230, 140, 0, 255)),
    "fs_points": ("TriHydro::Tanks::Centres", (200, 90, 0, 255)),
}
#: Sublayers of each damage case (``TriHydro::Damage::<case>::...``) and their colours.
DAMAGE_LAYERS = {"plane": ("Waterplane", (0, 150, 200, 255)),
                 "flooded": ("Flooded", (210, 40, 40, 255))}
#: The layer subtree each drawing replaces.
GROUPS = {"hydrostatics": "TriHydro::Hydrostatics", "equilibrium": "TriHydro::Equilibrium",
          "gz": "TriHydro::GZ", "tanks": "TriHydro::Tanks", "damage": "TriHydro::Damage"}

#: Short names of the document unit systems (rhino3dm and RhinoCommon spell them alike)
#: and metres per unit, from the one table in :mod:`trihydro.units`.
UNIT_SYSTEMS = {name: (short, METRES[short]) for name, short in RHINO_UNIT_SYSTEMS.items()}
#: Powers of length of the engine's units.
LENGTH_POWER = {"m": 1, "m2": 2, "m3": 3, "m4": 4}
#: Verdict colours: pass, fail, not evaluated.
PASS_COLOUR, FAIL_COLOUR, NA_COLOUR = (0, 140, 60, 255), (210, 20, 20, 255), (120, 120, 120, 255)


def use_layers(doc, *kinds):
    """Create the layers of ``kinds`` (keys of :data:`LAYERS`) in ``doc``, in that order;
    their ``(path, colour)``, in the same order."""
    out = [LAYERS[k] for k in kinds]
    for path, col in out:
        doc.add_layer(path, col)
    return out


def text_value(v):
    """A user-text value: floats with all their digits (repr), lists comma-joined."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    if isinstance(v, (list, tuple)):
        return ",".join(text_value(float(x) if isinstance(x, int) and not isinstance(x, bool)
                                   else x) for x in v)
    try:                                  # numpy scalars, without importing numpy
        return repr(float(v)) if hasattr(v, "dtype") else str(v)
    except (TypeError, ValueError):
        return str(v)


def text_values(user_text):
    """User text as {key: str}, keys prefixed with ``trihydro.``."""
    out = {}
    for k, v in (user_text or {}).items():
        key = str(k) if str(k).lower().startswith("trihydro.") else "trihydro." + str(k)
        out[key] = text_value(v)
    return out


# ---------------------------------------------------------------------------------------
# Units

class Units:
    """The document's length unit: converts engine values (metres) on the way out.

    Parameters
    ----------
    metres_per_unit : float
    unit : str
        Short name of the document unit ("m", "mm", "ft", ...).
    """

    def __init__(self, metres_per_unit=1.0, unit="m"):
        s = float(metres_per_unit)
        if not (s > 0 and math.isfinite(s)):
            raise TrihydroError("document units: metres per unit must be positive (got %r)"
                                % metres_per_unit)
        self.metres_per_unit = s
        self.unit = str(unit)

    @classmethod
    def from_name(cls, name):
        """From a unit-system name ("Millimeters", as rhino3dm and RhinoCommon give it)."""
        key = str(name).split(".")[-1]
        if key not in UNIT_SYSTEMS:
            raise TrihydroError("document units %r are not supported for drawing (use "
                                "one of %s)" % (name, ", ".join(sorted(UNIT_SYSTEMS))))
        short, s = UNIT_SYSTEMS[key]
        return cls(s, short)

    def length(self, v):
        return None if v is None else float(v) / self.metres_per_unit

    def point(self, p):
        s = self.metres_per_unit
        return (float(p[0]) / s, float(p[1]) / s, float(p[2]) / s)

    def points(self, pts):
        return [self.point(p) for p in pts]

    def value(self, v, unit):
        """An engine value in ``unit`` ("m", "m2", "t", ...) in document units."""
        if v is None:
            return None
        n = LENGTH_POWER.get(unit, 0)
        return float(v) / self.metres_per_unit ** n if n else float(v)

    def label(self, unit):
        """The unit's name in the document: "m2" -> "mm2" in a millimetre document."""
        n = LENGTH_POWER.get(unit, 0)
        if not n:
            return unit
        return self.unit + ("" if n == 1 else str(n))


# ---------------------------------------------------------------------------------------
# The document adapter protocol

class Document:
    """What the drawing code needs of a document. Points are in document units.

    Attributes
    ----------
    units : Units
        The document's length unit.
    """

    units = Units()
    #: True where labels are drawn centred on their point whatever ``align`` says (text
    #: dots): the drawing then moves them by half their estimated width.
    centred_text = False

    def add_layer(self, path, color=None):
        """Create the layer ``"A::B::C"`` (and its parents) if missing."""
        raise NotImplementedError

    def clear_layer(self, path):
        """Delete the objects on a layer and its sublayers; return how many."""
        raise NotImplementedError

    def add_polyline(self, layer, points, closed=False, color=None, name=None,
                     user_text=None):
        """Add a polyline (closed: the first point is repeated at the end)."""
        raise NotImplementedError

    def add_point(self, layer, point, color=None, name=None, user_text=None):
        raise NotImplementedError

    def add_text(self, layer, text, point, height, color=None, name=None, user_text=None,
                 align="center"):
        """Add a label at a point; ``align`` is "left", "center" or "right"."""
        raise NotImplementedError


class RecordingDocument(Document):
    """A document that only records what is drawn (tests, previews, Grasshopper).

    ``objects`` is a list of dicts with ``kind`` ("polyline", "point", "text"), ``layer``,
    ``points``, ``closed``, ``color``, ``name``, ``user_text`` and, for text, ``text``.
    """

    def __init__(self, units=None):
        self.units = units or Units()
        self.layers = {}
        self.objects = []

    def add_layer(self, path, color=None):
        self.layers.setdefault(path, color)
        return path

    def clear_layer(self, path):
        keep = [o for o in self.objects
                if not (o["layer"] == path or o["layer"].startswith(path + "::"))]
        n = len(self.objects) - len(keep)
        self.objects = keep
        return n

    def _add(self, kind, layer, points, **kw):
        self.add_layer(layer)
        obj = dict(kind=kind, layer=layer, points=[tuple(map(float, p)) for p in points], **kw)
        self.objects.append(obj)
        return len(self.objects) - 1

    def add_polyline(self, layer, points, closed=False, color=None, name=None,
                     user_text=None):
        pts = list(points)
        if closed and pts:
            pts = pts + [pts[0]]
        return self._add("polyline", layer, pts, closed=closed, color=color, name=name,
                         user_text=text_values(user_text))

    def add_point(self, layer, point, color=None, name=None, user_text=None):
        return self._add("point", layer, [point], color=color, name=name,
                         user_text=text_values(user_text))

    def add_text(self, layer, text, point, height, color=None, name=None, user_text=None,
                 align="center"):
        return self._add("text", layer, [point], text=str(text), height=float(height),
                         color=color, name=name, user_text=text_values(user_text),
                         align=align)


# ---------------------------------------------------------------------------------------
# Small geometry, number and label helpers (no numpy)

def vadd(a, b):
    """a + b of two 3-tuples (the vector helpers need no numpy)."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def vscale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def vsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def vdot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def vcross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def vunit(a):
    n = math.sqrt(vdot(a, a))
    if n == 0:
        raise TrihydroError("drawing: a zero-length direction")
    return vscale(a, 1.0 / n)


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def text_width(text, height):
    """Rough width of a label (document units): 0.55 height per character."""
    return 0.55 * height * len(str(text))


def text_at(doc, layer, text, point, height, along=(1.0, 0.0, 0.0), align="center", **kw):
    """A label; on documents that centre text, moved so that ``align`` still holds."""
    if doc.centred_text and align != "center":
        half = 0.5 * text_width(text, height)
        point = vadd(point, vscale(along, half if align == "left" else -half))
    return doc.add_text(layer, text, point, height, align=align, **kw)


def fmt(v, step=None, digits=4):
    """A label for a tick or a value: as many decimals as the step needs."""
    if v is None or not math.isfinite(v):
        return "-"
    if step is not None:
        dec = max(0, -int(math.floor(math.log10(step) + 1e-9))) if step > 0 else 0
        if step > 0 and abs(step * 10 ** dec - round(step * 10 ** dec)) > 1e-6:
            dec += 1                      # 2.5 × 10^k needs one more
        return "%.*f" % (dec, 0.0 if abs(v) < step * 1e-9 else v)
    return "%.*g" % (digits, v)


def text_height(width):
    """Label height of a chart ``width`` wide (document units)."""
    return 0.018 * width


def chart_size(bbox, units):
    """Width and height of a chart beside a model's bounding box (document units)."""
    lo, hi = units.point(bbox[0]), units.point(bbox[1])
    length, breadth = hi[0] - lo[0], hi[1] - lo[1]
    w = max(length, 1.5 * breadth, 1e-9)
    return w, 0.6 * w
