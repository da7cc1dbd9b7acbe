"""The loading-condition file: its schema, validation, and where each key is in the file.

A loading condition file (schema in ``docs/tanks.md``)::


    [lightship]                      # or: source = "model" (the model's document data)
    mass = 1400.0                    # t
    cog = [35.78, 0.0, 7.50]         # m, body axes (or lcg = ..., tcg = ..., vcg = ...)

    [items.crew]                     # named deadweight items
    mass = 8.0
    cog = [40.0, 0.0, 9.0]

    [tanks.WB1]                      # a tank of the model, by name
    fill = 0.5                       # one of: fill (0..1), volume (m³), mass (t),
                                     #         sounding (m), ullage (m)
    fluid = "sea water"              # or density = 1.025 (t/m³); default: the model's
    permeability = 0.98              # default: the model's (1.0)
    free_surface = "actual"          # "actual" (default), "max" or "none"

    [fluids]
    method = "fsm"                   # "fsm" (default) or "shift"
    nominally_full = 0.98            # tanks this full have no free-surface effect
    fsm_trim = "equilibrium"         # fsm: fluids and i_T at this trim ("level", or deg)

Errors name the file, the line where it can be found, and the key, e.g.
``loading.toml, line 12: [tanks.WB1] fill = 1.4: out of range 0..1``.
:mod:`trihydro.loading.resolve` turns a validated file into a condition and resolves it
against a model.
"""
from __future__ import annotations

import json
import math
import re

import numpy as np

from ..datafile import SYNTAX_TOML_AFTER, read_data
from ..errors import TrihydroError
from ..hydro.tanks import fluid_density


#: IS Code 2008 Part B 3.1.2: "free surface effects need not be considered where a tank
#: is nominally full, i.e. filling level is 98% or above".
NOMINALLY_FULL = 0.98
METHODS = ("fsm", "shift")
FILL_KINDS = ("fill", "volume", "mass", "sounding", "ullage")
FREE_SURFACE = ("actual", "max", "none")
META_MASS = "trihydro.lightship.mass"
META_COG = "trihydro.lightship.cog"

_TOP_KEYS = ("meta", "lightship", "items", "tanks", "fluids")
_LIGHTSHIP_KEYS = ("mass", "cog", "lcg", "tcg", "vcg", "source", "description")
_ITEM_KEYS = ("name", "mass", "cog", "lcg", "tcg", "vcg", "description")
_TANK_KEYS = FILL_KINDS + ("fluid", "density", "permeability", "free_surface", "pipe",
                           "description")
_FLUIDS_KEYS = ("method", "nominally_full", "fsm_trim")


# ---------------------------------------------------------------------------------------
# Where things are in the file

class _Where:
    """Names places in a loading file: the key path, and its line when it can be found."""

    def __init__(self, name, text, fmt):
        self.name = name
        self.lines = text.splitlines()
        self.fmt = fmt

    def line(self, path):
        """Best-effort line number (1-based) of the key path, or None."""
        try:
            return self._toml_line(path) if self.fmt == "toml" else self._json_line(path)
        except Exception:  # locating is a courtesy; never let it hide the real error
            return None

    def _json_line(self, path):
        pos = 0
        text = "\n".join(self.lines)
        for part in path:
            if isinstance(part, int):
                continue
            m = re.compile(r'"%s"\s*:' % re.escape(str(part))).search(text, pos)
            if not m:
                return None
            pos = m.end()
        return text.count("\n", 0, pos) + 1

    def _toml_line(self, path):
        parts = [str(p) for p in path if not isinstance(p, int)]
        key_re = r'(?:"%s"|\'%s\'|%s)'

        def k(p):
            e = re.escape(p)
            return key_re % (e, e, e)

        # A table header [a.b] (or [[a]]) holding the last key, or the table itself.
        for n in range(len(parts), 0, -1):
            head = re.compile(r"^\s*\[\[?\s*%s\s*\]\]?\s*(#.*)?$"
                              % r"\s*\.\s*".join(k(p) for p in parts[:n]))
            for i, ln in enumerate(self.lines):
                if head.match(ln):
                    if n == len(parts):
                        return i + 1
                    rest = parts[n:]
                    key = re.compile(r"^\s*%s\s*=" % r"\s*\.\s*".join(k(p) for p in rest))
                    inline = re.compile(r"^\s*%s\s*=" % k(rest[0]))
                    for j in range(i + 1, len(self.lines)):
                        if re.match(r"^\s*\[", self.lines[j]):
                            break
                        if key.match(self.lines[j]) or inline.match(self.lines[j]):
                            return j + 1
                    return i + 1
        # Dotted keys at the top level: a.b.c = ...
        key = re.compile(r"^\s*%s\s*=" % r"\s*\.\s*".join(k(p) for p in parts))
        for i, ln in enumerate(self.lines):
            if key.match(ln):
                return i + 1
        return None

    def error(self, path, message, value=None, show_value=True):
        """A TrihydroError: ``file, line N: [table] key = value: message``."""
        line = self.line(path)
        loc = self.name + (", line %d" % line if line else "")
        return TrihydroError("%s: %s: %s" % (loc, _key_text(path, value, show_value), message))


def _key_text(path, value=None, show_value=True):
    """'[tanks.WB1] fill = 1.4' for the path ('tanks', 'WB1', 'fill')."""
    parts = [str(p) if not isinstance(p, int) else "#%d" % (p + 1) for p in path]
    if not parts:
        return "the file"
    if not show_value:
        return "[%s]" % ".".join(_quote(p) for p in parts)
    table, key = parts[:-1], parts[-1]
    head = "[%s] " % ".".join(_quote(p) for p in table) if table else ""
    return "%s%s = %s" % (head, _quote(key), _show(value))


def _quote(p):
    return p if re.match(r"^[A-Za-z0-9_\-#]+$", p) else '"%s"' % p


def _show(v):
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, int) and abs(v) >= 10 ** 20:
        return "(a %d-digit integer)" % len(str(abs(v)))
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_show(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{...}"
    return str(v)


# ---------------------------------------------------------------------------------------
# The parsed file

class Item:
    """A named weight: mass (t) at a centre of gravity (m, body axes)."""

    def __init__(self, name, mass, cog, kind="item", path=None):
        self.name = str(name)
        self.mass = float(mass)
        self.cog = np.asarray(cog, float).reshape(3)
        self.kind = kind
        self.path = path

    def __repr__(self):
        return "Item(%r, %g t, %s)" % (self.name, self.mass, self.cog.tolist())


class TankFill:
    """A tank's entry in a loading file, before the model is known."""

    def __init__(self, name, kind, value, density=None, fluid=None, permeability=None,
                 free_surface="actual", pipe=None, path=None):
        self.name = str(name)
        self.kind = kind
        self.value = float(value)
        self.density = density
        self.fluid = fluid
        self.permeability = permeability
        self.free_surface = free_surface
        self.pipe = pipe
        self.path = path

    def __repr__(self):
        return "TankFill(%r, %s=%g)" % (self.name, self.kind, self.value)


def read_file(path):
    """Read a loading file (``.toml`` or ``.json``): ``(data, name, text, fmt)``, the parsed
    mapping, the file's base name, its text (for line numbers) and ``"toml"``/``"json"``."""
    # The TOML wording is the one docs/tanks.md shows (tomli's own text after the name).
    return tuple(read_data(path, "loading file", {"syntax_toml": SYNTAX_TOML_AFTER}))


def parse_into(lc, data, source="loading", text="", fmt="json"):
    """Validate a loading mapping (the parsed TOML/JSON) into the condition ``lc`` (a
    :class:`~trihydro.loading.resolve.LoadingCondition`); returns it."""
    W = _Where(source, text, fmt)
    lc._where = W
    if not isinstance(data, dict):
        raise TrihydroError("%s: a loading condition must be a table (a JSON object) with "
                            "[lightship], [items], [tanks]" % source)
    _unknown(W, (), data, _TOP_KEYS)
    meta = data.get("meta", {})
    if not isinstance(meta, dict):
        raise W.error(("meta",), "must be a table", meta)
    lc.name = str(meta.get("name", "")) or None

    # Light ship
    ls = data.get("lightship")
    if ls is None:
        lc.lightship_from_model = True
        lc.lightship_table = False
    else:
        if not isinstance(ls, dict):
            raise W.error(("lightship",), "must be a table with mass and cog", ls)
        _unknown(W, ("lightship",), ls, _LIGHTSHIP_KEYS)
        src = ls.get("source")
        if src is not None and src != "model":
            raise W.error(("lightship", "source"), 'the only source is "model" (the model\'s '
                          "document data, %s and %s)" % (META_MASS, META_COG), src)
        if src == "model":
            extra = [k for k in ("mass", "cog", "lcg", "tcg", "vcg") if k in ls]
            if extra:
                raise W.error(("lightship", extra[0]), 'give either source = "model" or the '
                              "mass and centre, not both", ls[extra[0]])
            lc.lightship_from_model = True
        else:
            mass = _number(W, ("lightship", "mass"), ls, required=True)
            if not mass > 0:
                raise W.error(("lightship", "mass"), "the light ship's mass must be positive (t)",
                              mass)
            lc.lightship = Item("lightship", mass, _cog(W, ("lightship",), ls), "lightship",
                                ("lightship",))

    # Deadweight items
    items = data.get("items", {})
    entries = []
    if isinstance(items, dict):
        for nm, it in items.items():
            entries.append((("items", nm), nm, it))
    elif isinstance(items, list):
        for i, it in enumerate(items):
            if not isinstance(it, dict) or "name" not in it:
                raise W.error(("items", i), 'each [[items]] entry needs a name (or use '
                              'tables [items.NAME])', it, show_value=False)
            entries.append((("items", i), it["name"], it))
    else:
        raise W.error(("items",), "must be a table of named items", items)
    from ..limits import MAX_ITEMS
    if len(entries) > MAX_ITEMS:
        raise W.error(("items",), "%d items, more than the limit of %d (a condition lists "
                      "tens to hundreds: group small ones into one item)"
                      % (len(entries), MAX_ITEMS), show_value=False)
    seen = set()
    for path, nm, it in entries:
        if not isinstance(it, dict):
            raise W.error(path, "must be a table with mass and cog", it)
        _unknown(W, path, it, _ITEM_KEYS)
        # A name heads its row of the listing: one non-empty line, not the totals' own.
        if not isinstance(nm, str) or not nm.strip():
            raise W.error(path, "the item name must be a non-empty string, got %s"
                          % (repr(nm) if isinstance(nm, str) else type(nm).__name__),
                          show_value=False)
        if "\n" in nm or "\r" in nm:
            raise W.error(path, "the item name %r must be one line" % nm, show_value=False)
        if nm == "total":
            raise W.error(path, 'the item name "total" is the listing\'s totals row: choose '
                          'another', show_value=False)
        if str(nm) in seen or str(nm) == "lightship":
            raise W.error(path, 'the item name "%s" is used twice' % nm, show_value=False)
        seen.add(str(nm))
        mass = _number(W, path + ("mass",), it, required=True)
        if mass < 0:
            raise W.error(path + ("mass",), "a mass cannot be negative (t)", mass)
        lc.items.append(Item(nm, mass, _cog(W, path, it), "item", path))

    # Tanks
    tanks = data.get("tanks", {})
    if not isinstance(tanks, dict):
        raise W.error(("tanks",), "must be a table of tank names", tanks)
    for nm, t in tanks.items():
        path = ("tanks", nm)
        if isinstance(t, (int, float)) and not isinstance(t, bool):
            t = {"fill": t}                      # WB1 = 0.5 is shorthand for fill = 0.5
        if not isinstance(t, dict):
            raise W.error(path, "must be a table (fill = ..., or volume, mass, sounding, "
                          "ullage)", t)
        _unknown(W, path, t, _TANK_KEYS)
        kinds = [k for k in FILL_KINDS if k in t]
        if not kinds:
            raise W.error(path, "missing the fill: give one of %s" % ", ".join(FILL_KINDS),
                          show_value=False)
        if len(kinds) > 1:
            raise W.error(path + (kinds[1],), "give only one of %s (found %s)"
                          % (", ".join(FILL_KINDS), " and ".join(kinds)), t[kinds[1]])
        kind = kinds[0]
        raw = t[kind]
        if kind == "fill" and isinstance(raw, str) and raw.strip().endswith("%"):
            try:
                value = float(raw.strip()[:-1]) / 100.0
            except ValueError:
                raise W.error(path + (kind,), "expected a fraction 0..1 or a percentage", raw)
            if not math.isfinite(value):
                raise W.error(path + (kind,), "must be finite", raw)
        else:
            value = _number(W, path + (kind,), t, required=True)
        if kind == "fill" and not (0.0 <= value <= 1.0):
            raise W.error(path + (kind,), "out of range 0..1 (a fraction of the capacity)", raw)
        if kind != "fill" and value < 0:
            raise W.error(path + (kind,), "cannot be negative", raw)
        density = fluid = None
        if "density" in t and "fluid" in t:
            raise W.error(path + ("density",), "give either fluid or density, not both",
                          t["density"])
        if "density" in t:
            density = fluid_density(_number(W, path + ("density",), t),
                                    "%s: %s" % (source, _key_text(path + ("density",),
                                                                  t["density"])))
        if "fluid" in t:
            fluid = t["fluid"]
            if not isinstance(fluid, (str, int, float)) or isinstance(fluid, bool):
                raise W.error(path + ("fluid",), "expected a fluid name", fluid)
            try:
                density = fluid_density(fluid, "fluid")
            except TrihydroError as exc:
                raise W.error(path + ("fluid",), str(exc).split(": ", 1)[1], fluid)
        perm = None
        if "permeability" in t:
            perm = _number(W, path + ("permeability",), t)
            if not (0.0 < perm <= 1.0):
                raise W.error(path + ("permeability",), "out of range (0, 1]", perm)
        fs = _keyword(t.get("free_surface", "actual"))
        if fs not in FREE_SURFACE:
            raise W.error(path + ("free_surface",), "must be one of %s"
                          % ", ".join('"%s"' % x for x in FREE_SURFACE), fs)
        pipe = None
        if "pipe" in t:
            pipe = _vector(W, path + ("pipe",), t["pipe"], 2)
        lc.tanks.append(TankFill(nm, kind, value, density, fluid, perm, fs, pipe, path))

    # Fluid options
    fl = data.get("fluids", {})
    if not isinstance(fl, dict):
        raise W.error(("fluids",), "must be a table", fl)
    _unknown(W, ("fluids",), fl, _FLUIDS_KEYS)
    if "method" in fl:
        if _keyword(fl["method"]) not in METHODS:
            raise W.error(("fluids", "method"), 'must be "fsm" (free-surface correction) or '
                          '"shift" (actual fluid shift)', fl["method"])
        lc.method = _keyword(fl["method"])
    if "nominally_full" in fl:
        v = _number(W, ("fluids", "nominally_full"), fl)
        if not (0.0 < v <= 1.0):
            raise W.error(("fluids", "nominally_full"), "out of range (0, 1]", v)
        lc.nominally_full = v
    if "fsm_trim" in fl:
        v = fl["fsm_trim"]
        try:
            lc.fsm_trim = check_fsm_trim(v)
        except TrihydroError as exc:
            raise W.error(("fluids", "fsm_trim"), str(exc), v)
    return lc


def _keyword(v):
    """A keyword value as the file's rule reads it: in any case, blanks around ignored
    ("SHIFT", " Max " and "Level" alike); anything but a string as it is."""
    return v.strip().lower() if isinstance(v, str) else v


def check_fsm_trim(v):
    """"equilibrium", "level" or a trim in degrees within (−90, 90); raises otherwise."""
    if isinstance(v, str):
        t = v.strip().lower()
        if t in ("equilibrium", "level"):
            return t
        try:
            v = float(t)
        except ValueError:
            raise TrihydroError('must be "equilibrium", "level" or a trim in degrees')
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (-90.0 < v < 90.0):
        raise TrihydroError('must be "equilibrium", "level" or a trim in degrees '
                            "within (-90, 90)")
    return float(v)


def _unknown(W, path, table, known):
    for key in table:
        if key not in known:
            raise W.error(path + (key,), "unknown key (known here: %s)" % ", ".join(known),
                          table[key])


def _number(W, path, table, required=False):
    key = path[-1]
    if key not in table:
        if required:
            raise W.error(path[:-1], 'missing key "%s"' % key, show_value=False)
        return None
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise W.error(path, "expected a number", v)
    if not _finite(v):              # inf, nan, or an integer of hundreds of digits
        raise W.error(path, "must be finite", v)
    return float(v)


def _finite(x):
    try:
        return math.isfinite(float(x))
    except OverflowError:
        return False


def _vector(W, path, v, n):
    if (not isinstance(v, (list, tuple)) or len(v) != n
            or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v)
            or not all(_finite(x) for x in v)):
        raise W.error(path, "expected %d numbers [%s]" % (n, ", ".join("xyz"[:n])), v)
    return [float(x) for x in v]


def _cog(W, path, table):
    """cog = [x, y, z], or lcg, tcg and vcg."""
    parts = [k for k in ("lcg", "tcg", "vcg") if k in table]
    if "cog" in table:
        if parts:
            raise W.error(path + (parts[0],), "give either cog = [x, y, z] or lcg, tcg, vcg, "
                          "not both", table[parts[0]])
        return _vector(W, path + ("cog",), table["cog"], 3)
    if not parts:
        raise W.error(path, 'missing key "cog" (the centre of gravity [x, y, z] in m, or '
                      "lcg, tcg and vcg)", show_value=False)
    missing = [k for k in ("lcg", "tcg", "vcg") if k not in table]
    if missing:
        raise W.error(path, 'missing key "%s" (with lcg, tcg, vcg all three are needed)'
                      % missing[0], show_value=False)
    return [_number(W, path + (k,), table) for k in ("lcg", "tcg", "vcg")]
