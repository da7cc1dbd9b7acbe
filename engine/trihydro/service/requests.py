"""The fields of an engine request: which keys each command takes, and of what type.

A request is read strictly, as payloads are (:data:`trihydro.hydro.payload.PAYLOAD_KEYS`):
a key the command does not take is an error naming it (``"draft"`` for ``"drafts"``
would otherwise give automatic drafts in silence), and every value has one JSON type —
a boolean is ``true``/``false`` (``"false"``, a string, is not), a number is a number
(``true`` is not 1, ``"12"`` is not 12), a list is a list (``"12"`` is not [1, 2]), and a
list that is given is not empty. ``null`` is the key left out (the default).

Pure Python (no numpy), like :mod:`trihydro.service.protocol`, which calls
:func:`check_fields` on every request before it runs.
"""
from __future__ import annotations

import difflib
import json
import math

from ..errors import TrihydroError

#: Keys of a load (docs/service: mass and cog, a loading condition, or a loading file).
LOAD_KEYS = ("mass", "cog", "loading", "loading_file", "method", "allow_outside_cog")
#: Keys of a GZ curve's run (also those of a condition's criteria).
GZ_KEYS = ("rho", "x_ref", "heels", "downflooding", "fixed_trim", "areas_from", "weather",
           "windage_lever", "bilge", "bilge_keel_area", "max_solves", "max_points") + LOAD_KEYS

#: The keys each command takes, besides "command" and "protocol". A criteria request
#: with a "curve" takes CURVE_CRITERIA_KEYS; without one, it is a condition's.
REQUEST_KEYS = {
    "ping": (),
    "hydrostatics": ("drafts", "rho", "x_ref", "heel", "trim", "loops", "max_points"),
    "equilibrium": ("rho", "x_ref") + LOAD_KEYS,
    "gz": GZ_KEYS + ("criteria",),
    "criteria": GZ_KEYS + ("rules",),
    "tanks": ("rho", "x_ref") + LOAD_KEYS,
    "tank": ("tank", "fill", "heel", "trim", "density", "x_ref"),
    "damage": ("cases", "cases_file", "openings", "heels", "criteria", "method", "stages",
               "rho", "x_ref", "max_solves", "max_points") + LOAD_KEYS,
}
CURVE_CRITERIA_KEYS = ("curve", "rules", "weather", "weather_defaults", "wind")
#: The keys of a finished curve (a criteria request's "curve").
CURVE_KEYS = ("heel", "gz", "gm0", "theta_f", "theta_d", "displacement", "list_angle",
              "side", "floods_at_end")
#: The numbers of a curve's condition (a criteria request's "weather_defaults").
WEATHER_DEFAULT_NUMBERS = ("length_wl", "breadth", "draft", "block_coefficient",
                           "displacement", "gm", "kg")

#: The type of each key's value (None, i.e. JSON null, is always the key left out).
KINDS = {
    "rho": "positive", "mass": "positive", "x_ref": "number", "heel": "number",
    "trim": "number", "fill": "number", "bilge_keel_area": "number",
    "drafts": "drafts", "heels": "numbers", "cog": "point",
    "loops": "bool", "allow_outside_cog": "bool",
    "loading": "table", "wind": "table", "weather_defaults": "table", "curve": "table",
    "loading_file": "text", "cases_file": "text", "method": "text", "areas_from": "text",
    "windage_lever": "text", "bilge": "text", "tank": "text",
    "weather": "text or table", "criteria": "text or table", "rules": "text or table",
    "density": "number or text", "fixed_trim": "number or text",
    "stages": "count", "max_solves": "count", "max_points": "count",
    "cases": "tables", "openings": "tables", "downflooding": "tables",
}
EXPECTED = {
    "positive": "a positive number", "number": "a number", "drafts": '"auto" or a list of '
    "numbers", "numbers": "a list of numbers", "point": "[x, y, z] (3 numbers)",
    "bool": "true or false", "table": "an object", "text": "a string",
    "text or table": "a string or an object", "number or text": "a number or a string",
    "count": "a whole number of 1 or more", "tables": "a list of objects",
}


def shown(v, width=60):
    """``v`` as JSON (``true``, ``"12"``), shortened, for messages."""
    try:
        s = json.dumps(v)
    except (TypeError, ValueError):
        s = repr(v)
    return s if len(s) <= width else s[:width - 3] + "..."


def is_number(v):
    """A real number (int or float), not a boolean."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_keys(d, known, where):
    """Refuse a key of ``d`` not in ``known``, naming it, a close match and the known."""
    for k in d:
        if k not in known:
            near = difflib.get_close_matches(str(k), list(known), n=1)
            raise TrihydroError('%s: unknown key %s%s (known: %s)'
                                % (where, shown(k), ' (did you mean "%s"?)' % near[0]
                                   if near else "", ", ".join(known) or "none"))


def _fail(where, key, v, kind):
    what = "the string %s" % shown(v) if isinstance(v, str) else shown(v)
    raise TrihydroError("%s: %s must be %s (got %s)" % (where, key, EXPECTED[kind], what))


def check_value(v, kind, where, key):
    """Raise unless ``v`` (not None) is of ``kind`` (:data:`KINDS`); lists are checked to
    their entries, naming the first bad one (``heels[2]``)."""
    if kind in ("number", "positive"):
        if not is_number(v):
            _fail(where, key, v, kind)
        f = float(v) if abs(v) < 1e308 or isinstance(v, float) else math.inf
        if not math.isfinite(f) or (kind == "positive" and not f > 0):
            raise TrihydroError("%s: %s = %s must be a %s number"
                                % (where, key, shown(v), "positive" if kind == "positive"
                                   else "finite"))
    elif kind == "drafts":
        if v != "auto":
            check_value(v, "numbers", where, key)
    elif kind in ("numbers", "point"):
        if not isinstance(v, list):
            _fail(where, key, v, kind)
        if kind == "point" and len(v) != 3:
            raise TrihydroError("%s: %s must be [x, y, z] (3 numbers; got %d: %s)"
                                % (where, key, len(v), shown(v)))
        if not v:
            raise TrihydroError("%s: %s is an empty list: give at least one value, or leave "
                                "the key out for the default" % (where, key))
        for i, x in enumerate(v):
            check_value(x, "number", where, "%s[%d]" % (key, i))
    elif kind == "bool":
        if not isinstance(v, bool):
            _fail(where, key, v, kind)
    elif kind == "table" or kind == "tables":
        if kind == "tables":
            if not isinstance(v, list):
                _fail(where, key, v, kind)
            for i, x in enumerate(v):
                check_value(x, "table", where, "%s[%d]" % (key, i))
        elif not isinstance(v, dict):
            _fail(where, key, v, kind)
    elif kind == "text":
        if not isinstance(v, str):
            _fail(where, key, v, kind)
    elif kind == "text or table":
        if not isinstance(v, (str, dict)):
            _fail(where, key, v, kind)
    elif kind == "number or text":
        if isinstance(v, str):
            return
        check_value(v, "number", where, key)
    elif kind == "count":
        whole = isinstance(v, int) and not isinstance(v, bool) or (
            isinstance(v, float) and math.isfinite(v) and v.is_integer())
        if not (whole and v >= 1):
            _fail(where, key, v, kind)


def _points(items, where, key, extra=()):
    """Each ``{"name", "point": [x, y, z]}`` of a downflooding or openings list."""
    for i, p in enumerate(items):
        at = "%s[%d]" % (key, i)
        check_keys(p, ("name", "point") + extra, "%s: %s" % (where, at))
        if "point" not in p:
            raise TrihydroError('%s: %s must be {"name", "point": [x, y, z]} (no "point")'
                                % (where, at))
        check_value(p["point"], "point", where, at + ".point")
        if p.get("name") is not None:
            check_value(p["name"], "text", where, at + ".name")
        if "progressive" in extra and p.get("progressive") is not None:
            check_value(p["progressive"], "bool", where, at + ".progressive")


def check_fields(req):
    """Raise unless every key of the request ``req`` (a dict with a known command) is one
    its command takes, with a value of the key's type (:data:`KINDS`); the message names
    the request, the key, the index in a list, and what was found."""
    cmd = req["command"]
    where = "request %r" % cmd
    if cmd == "criteria" and "curve" in req:
        known = CURVE_CRITERIA_KEYS
    else:
        known = REQUEST_KEYS[cmd]
    check_keys(req, ("command", "protocol") + known, where)
    from ..limits import check_count
    order = sorted(known, key=lambda k: KINDS[k] != "count")    # the budgets first
    for k in order:
        v = req.get(k)
        if v is None:
            continue
        if isinstance(v, list):
            # Counted before a value is looked at (the CLI's --max-points).
            check_count(len(v), "%s: %s" % (where, k), limit=budget(req, "max_points"),
                        option='"max_points":')
        check_value(v, KINDS[k], where, k)
    for key in ("downflooding", "openings"):
        if req.get(key) is not None:
            _points(req[key], where, key, ("progressive",) if key == "openings" else ())
    if cmd == "damage" and req.get("cases") == []:
        raise TrihydroError('request \'damage\': give "cases": [{"name", "compartments": '
                            '[...]}] or "cases_file"')
    curve = req.get("curve") if cmd == "criteria" else None
    if curve is not None:
        check_keys(curve, CURVE_KEYS, where + ": curve")
        for k in CURVE_KEYS:
            v = curve.get(k)
            if v is None:
                continue
            if k in ("heel", "gz"):
                check_value(v, "numbers", where, "curve." + k)
            elif k == "floods_at_end":
                check_value(v, "bool", where, "curve." + k)
            elif k == "side":
                if v not in (-1, 1) or isinstance(v, bool):
                    raise TrihydroError("%s: curve.side must be 1 or -1 (the side of the "
                                        "list; got %s)" % (where, shown(v)))
            else:
                check_value(v, "number", where, "curve." + k)
    wd = req.get("weather_defaults") if cmd == "criteria" else None
    if wd is not None:
        for k in WEATHER_DEFAULT_NUMBERS:
            if wd.get(k) is not None:
                check_value(wd[k], "number", where, "weather_defaults." + k)


def budget(req, key):
    """The request's own ``max_solves`` / ``max_points`` (an int), or None."""
    v = req.get(key)
    return None if v is None else int(v)
