"""Length units: the one table of names and factors to metres, lengths written with a
unit (``"2mm"``), and the note for a model whose size suggests another unit.

Every other module takes its factors from here: the mesh loaders (``--units``), the
.3dm reader (Rhino's ``UnitSystem`` names), the drawing layer (short names for labels)
and the NURBS resolution options (``tol=2mm``). Imports nothing heavy (the plugin uses
it without numpy).
"""
from __future__ import annotations

import re

from .errors import TrihydroError

#: Metres per unit, by short name: the one table.
METRES = {
    "angstrom": 1e-10, "nm": 1e-9, "um": 1e-6, "mm": 1e-3, "cm": 1e-2, "dm": 0.1, "m": 1.0,
    "dam": 10.0, "hm": 100.0, "km": 1000.0, "Mm": 1e6, "Gm": 1e9,
    "uin": 2.54e-8, "mil": 2.54e-5, "in": 0.0254, "ft": 0.3048, "yd": 0.9144,
    "mi": 1609.344, "nmi": 1852.0, "pt": 0.0254 / 72.0, "pica": 0.0254 / 6.0,
    "au": 1.495978707e11, "ly": 9.4607304725808e15, "pc": 3.08567758149137e16,
}

#: Short name of each Rhino unit system (``UnitSystem`` names, spelt alike by rhino3dm
#: and RhinoCommon).
RHINO_UNIT_SYSTEMS = {
    "Angstroms": "angstrom", "Nanometers": "nm", "Microns": "um", "Millimeters": "mm",
    "Centimeters": "cm", "Decimeters": "dm", "Meters": "m", "Dekameters": "dam",
    "Hectometers": "hm", "Kilometers": "km", "Megameters": "Mm", "Gigameters": "Gm",
    "Microinches": "uin", "Mils": "mil", "Inches": "in", "Feet": "ft", "Yards": "yd",
    "Miles": "mi", "NauticalMiles": "nmi", "PrinterPoints": "pt", "PrinterPicas": "pica",
    "AstronomicalUnits": "au", "LightYears": "ly", "Parsecs": "pc",
}

#: Metres per model unit, by Rhino ``UnitSystem`` name.
RHINO_METRES = {name: METRES[short] for name, short in RHINO_UNIT_SYSTEMS.items()}

#: The units a user may type (``--units``, ``tol=2mm``), with their spellings.
TYPED = ("m", "mm", "cm", "dm", "km", "in", "ft", "yd")
_SPELLINGS = {
    "m": ("meter", "meters", "metre", "metres"),
    "mm": ("millimeter", "millimeters", "millimetre", "millimetres"),
    "cm": ("centimeter", "centimeters", "centimetre", "centimetres"),
    "in": ("inch", "inches"), "ft": ("foot", "feet"), "yd": ("yard", "yards"),
}
#: Metres per unit by every name a user may type (lower case).
TO_METRES = dict([(u, METRES[u]) for u in TYPED]
                 + [(s, METRES[u]) for u, names in _SPELLINGS.items() for s in names])

#: The units of a length written with a unit (``parse_length``).
LENGTH_UNITS = {u: METRES[u] for u in ("mm", "cm", "dm", "m", "km", "in", "ft")}


def to_metres(unit, where="model"):
    """Factor that converts a length in ``unit`` to metres."""
    key = str(unit).strip().lower()
    if key not in TO_METRES:
        raise TrihydroError("%s: unknown length unit %r (use one of m, mm, cm, in, ft, ...)"
                            % (where, unit))
    return TO_METRES[key]


def parse_length(text, what="resolution"):
    """A length in metres from ``0.002``, ``"0.002"``, ``"2mm"``, ``"1.5 cm"``, ``"0.1ft"``.

    A bare number is in metres. Errors start with ``what``.
    """
    if isinstance(text, (int, float)):
        return float(text)
    m = re.match(r"^\s*([-+0-9.eE]+)\s*([a-zA-Z]*)\s*$", str(text))
    if not m:
        raise TrihydroError("%s: cannot read the length %r (use e.g. 0.002, 2mm)"
                            % (what, text))
    unit = m.group(2).lower() or "m"
    if unit not in LENGTH_UNITS:
        raise TrihydroError("%s: unknown length unit %r in %r (use %s)"
                            % (what, m.group(2), text, ", ".join(sorted(LENGTH_UNITS))))
    try:
        return float(m.group(1)) * LENGTH_UNITS[unit]
    except ValueError:
        raise TrihydroError("%s: cannot read the length %r" % (what, text))


#: A model larger than this (m) without a unit said is taken to be in millimetres: an error
#: that asks for ``--units`` (see :func:`trihydro.io.loaders.load`).
MM_EXTENT = 5000.0


#: A model read without units larger than this (m), and not over :data:`MM_EXTENT`, is
#: larger than any ship (the largest are about 460 m long): a note gives its size in the
#: units a small craft is drawn in.
LARGE_EXTENT = 500.0


def suggest_unit(extent_m):
    """A note when a model's size in metres looks like another unit, else None."""
    if extent_m > MM_EXTENT:
        return ("the model is %.6g m across: is it in millimetres? (pass --units mm)"
                % extent_m)
    if extent_m > LARGE_EXTENT:
        return ("the model is %.6g m across, larger than any ship: is it in another unit? "
                "In millimetres it is %.4g m (--units mm), in centimetres %.4g m (--units "
                "cm), in inches %.4g m (--units in); --units m takes it as metres"
                % (extent_m, extent_m * TO_METRES["mm"], extent_m * TO_METRES["cm"],
                   extent_m * TO_METRES["in"]))
    if extent_m < 0.05:
        return "the model is only %.3g m across: is it in another unit?" % extent_m
    return None


_SPELLED = {"mm": "millimetres", "cm": "centimetres", "in": "inches", "ft": "feet",
            "m": "metres"}

#: The sizes (m) a floating body plausibly has; outside them the length unit is suspect.
PLAUSIBLE_SIZE = (0.05, 2000.0)


def unit_hint(extent_m, unit="m", metres_per_unit=1.0, fix=None):
    """A note when a model's size says its length unit is probably wrong, else None.

    The rule of the Rhino documents, headless and in the plugin alike (mesh files read
    without units have theirs, :data:`MM_EXTENT`):
    a model larger than ``PLAUSIBLE_SIZE[1]`` is "huge", one smaller than
    ``PLAUSIBLE_SIZE[0]`` "tiny". The numbers in the file (the size in model units,
    ``extent_m / metres_per_unit``) are then read in each candidate unit; the first that
    gives a size between 0.5 m and ``PLAUSIBLE_SIZE[1]`` is suggested.

    Parameters
    ----------
    extent_m : float
        The largest bounding-box extent of the model, in metres.
    unit : str
        The model's unit as the user knows it ("m", "Millimeters" ...), for the message.
    metres_per_unit : float
        Metres per model unit.
    fix : callable, optional
        ``fix(guess) -> str``: how to fix it, given the guessed short unit ("mm").

    Returns
    -------
    str or None
    """
    lo, hi = PLAUSIBLE_SIZE
    if extent_m > hi:
        cands, what = ("mm", "cm", "in", "ft", "m"), "huge"
    elif extent_m < lo:
        cands, what = ("m", "ft", "cm"), "tiny"
    else:
        return None
    raw = extent_m / float(metres_per_unit)
    guess = None
    for cand in cands:
        if abs(TO_METRES[cand] - float(metres_per_unit)) > 1e-12 * TO_METRES[cand] and \
                0.5 <= raw * TO_METRES[cand] <= hi:
            guess = cand
            break
    hint = ""
    if guess:
        hint = " Was it drawn in %s (%s)?" % (_SPELLED[guess], guess) + (
            (" " + fix(guess)) if fix else "")
    return ("the model is %.6g m across (units: %s), which is %s for a floating body.%s"
            % (extent_m, unit, what, hint))
