"""Tables, CSV and JSON output (files are written by :mod:`trihydro.io.files`)."""
from __future__ import annotations

import csv
import io
import json
import math
import sys

from ..jsonable import plain

# numpy is not imported here: a value can only be of a numpy type once something else has
# imported numpy, so the checks below look it up in sys.modules (and ``trihydro --help``,
# which builds the parsers that import this module, stays numpy-free).


def write_atomic(path, data, mode="w"):
    """Write ``data`` (str or bytes) to ``path`` by :func:`trihydro.fileio.write_output`
    (atomic for regular files; ``mode`` is kept for old callers and ignored)."""
    from .files import write_output
    return write_output(path, data)


def save_figure_atomic(fig, path):
    """Save a matplotlib figure (:func:`trihydro.io.files.save_figure`)."""
    from .files import save_figure
    return save_figure(fig, path)


#: The body's size (m) for snapping round-off to zero (:func:`set_snap_scale`); None: only
#: negative zeros are cleaned. "floor": the object's own area, volume and second-moment
#: scales (power of length -> value) from its extents.
_SNAP = {"L": None, "floor": {}}
#: Keys whose values are areas (L²), volumes or masses (L³), second moments (L⁴), or
#: dimensionless directions (L⁰); every other number snaps on the length scale L.
_POWER = {"waterplane_area": 2, "wetted_area": 2, "midship_area": 2, "windage_area": 2,
          "underwater_area": 2, "area": 2, "volume": 3, "displacement": 3, "mass": 3,
          "it": 4, "il": 4, "ixy": 4, "normal": 0}
#: Angles (degrees) snap below 1e-12 whatever the size (a 1e13 m model's 10° heel is data).
_ANGLE = ("heel", "trim", "list_angle", "angle", "trim_0", "heel_h")
_ANGLE_PREFIX = ("theta_", "phi")
#: Keys never snapped: residuals and counts are data at any size.
_KEEP = ("residual", "iterations", "evaluations", "relative_difference")


def set_snap_scale(length, extents=None):
    """Snap, in every output that follows, lengths below 1e-12 of the body's size
    ``length`` to exactly 0: round-off is not data (``tcb 4e-18``).

    ``extents``: the extents (x, y, z) of the object the output describes, or a list of
    them (several tanks: the smallest counts). With e1 >= e2 >= e3, an area below
    1e-12 e1 e2, a volume or mass below 1e-12 e1 e2 e3 and a second moment below
    1e-12 e1 e2 e3² are round-off whatever else the table holds (:func:`snap`): the
    object's own size, not the cube of its length (two boxes 50 km apart hold 80 m³).
    """
    _SNAP["L"] = None if length is None else float(length) or 1.0
    floor = {}
    if extents is not None:
        many = [extents] if not len(extents) or not hasattr(extents[0], "__len__") \
            else list(extents)
        for e in many:
            e1, e2, e3 = sorted((abs(float(x)) for x in e), reverse=True)
            for p, v in ((2, e1 * e2), (3, e1 * e2 * e3), (4, e1 * e2 * e3 * e3)):
                floor[p] = min(floor.get(p, v), v)
    _SNAP["floor"] = floor


def _power(key):
    """The power of length of the quantity ``key`` (0 for angles), None: never snapped."""
    if not isinstance(key, str):
        return 1
    if any(w in key for w in _KEEP):
        return None
    if key in _ANGLE or key.startswith(_ANGLE_PREFIX):
        return 0
    return _POWER.get(key, 1)


def _is_float(v):
    np = sys.modules.get("numpy")
    return isinstance(v, (float,) if np is None else (np.floating, float)) \
        and not isinstance(v, bool)


def _magnitudes(items, scales):
    """Add to ``scales`` (power -> largest |value|) the areas, volumes, masses and second
    moments among ``items`` ((key, value) pairs; a list of numbers counts as its values)."""
    for key, v in items:
        p = _power(key)
        if p is None or p < 2:
            continue
        vals = v if isinstance(v, (list, tuple)) else [v]
        for x in vals:
            if _is_float(x) and math.isfinite(float(x)):
                scales[p] = max(scales.get(p, 0.0), abs(float(x)))
    return scales


def snap_scales(rows):
    """The scales that :func:`snap` uses for ``rows`` (a table: a list of dicts): per power
    of length >= 2, the largest magnitude of any such quantity in the table."""
    scales = {}
    for r in rows:
        if isinstance(r, dict):
            _magnitudes(r.items(), scales)
    return scales


def snap(v, key=None, length=None, scales=None):
    """``v`` with round-off snapped to 0 and every -0.0 made 0.0 (recursively).

    A length (the default) below 1e-12 L, L the body's size (:func:`set_snap_scale`), and
    an angle below 1e-12 degree count as zero. An area, volume, mass or second moment
    (:data:`_POWER`) counts as zero below 1e-12 of the largest quantity of its kind in the
    same table or result (``scales``, :func:`snap_scales`; a dict or a list of dicts is its
    own table) or of the object's own size (:func:`set_snap_scale` ``extents``), never of
    L^p: a small tank's i_T beside a 330 m hull is data. Residuals and counts are kept.
    """
    L = _SNAP["L"] if length is None else length
    if isinstance(v, dict):
        # A result nested in another is its own object: its own scale.
        own = _magnitudes(v.items(), {})
        return {k: snap(x, k, L, own) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        if v and all(isinstance(x, dict) for x in v):
            table = snap_scales(v)          # the rows of one table share its scale
            return [{k: snap(x, k, L, table) for k, x in r.items()} for r in v]
        if scales is None:
            scales = _magnitudes([(key, v)], {})
        return [snap(x, key, L, scales) for x in v]
    np = sys.modules.get("numpy")              # see the top: no numpy, no numpy values
    if np is not None and isinstance(v, np.ndarray):
        return snap(v.tolist(), key, L, scales)
    if _is_float(v):
        f = float(v)
        if f == 0.0:
            return 0.0
        p = _power(key)
        if L is not None and math.isfinite(f) and p is not None:
            if p < 2:
                zero = abs(f) < 1e-12 * L ** p
            else:
                # The largest of its kind beside it, or the object's own size.
                zero = abs(f) < 1e-12 * max((scales or {}).get(p, 0.0),
                                            _SNAP["floor"].get(p, 0.0))
            if zero:
                return 0.0
        return f
    return v


#: Control characters (a newline or a tab in a name) and their escapes, as Python writes
#: them: a one-line message or a table row stays one line.
_ESCAPES = {"\n": "\\n", "\t": "\\t", "\r": "\\r"}
_LIST_BREAK = "\n  "


def one_line(text, lists=False):
    """``text`` with its control characters escaped (``\\n``, ``\\t``, ``\\x1b``): a name
    holding a newline or a tab (``trihydro.name`` in a .3dm) broke a one-line error and a
    table's columns. ``lists``: a newline followed by two spaces, the separator of a
    message that lists problems one a line (the batch's), is kept."""
    text = str(text)
    if not any(ord(c) < 32 or ord(c) == 127 for c in text):
        return text
    parts = text.split(_LIST_BREAK) if lists else [text]
    return _LIST_BREAK.join(
        "".join(_ESCAPES.get(c) or ("\\x%02x" % ord(c) if ord(c) < 32 or ord(c) == 127
                                    else c) for c in part) for part in parts)


def to_json(obj):
    return json.dumps(plain(snap(obj)), indent=2) + "\n"


def _fmt(v, width=None):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    np = sys.modules.get("numpy")
    ints, floats = ((int, np.integer), (float, np.floating)) if np is not None else (int, float)
    if isinstance(v, ints):
        return str(int(v))
    if isinstance(v, floats):
        f = float(v)
        if not math.isfinite(f):
            return "-"
        a = abs(f)
        if a != 0 and (a >= 1e6 or a < 1e-3):
            return "%.4e" % f
        t = "%.4f" % f if a < 100 else "%.2f" % f
        # Never a negative zero: -0.00001 prints as 0.0000.
        return t[1:] if t.startswith("-") and float(t) == 0.0 else t
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(_fmt(x) for x in v) + ")"
    return str(v)


#: Column headers of the text tables: the quantity named the way the field does (MAXSURF /
#: Orca3D usage; docs/glossary.md). Only the printed table uses them: CSV and JSON keep the
#: keys, which are the public format. A key not listed prints as itself.
LABELS = {
    "draft": "Draft", "heel": "Heel", "trim": "Trim", "volume": "Volume",
    "displacement": "Displacement", "lcb": "LCB", "tcb": "TCB", "vcb": "VCB",
    "waterplane_area": "WPA", "lcf": "LCF", "tcf": "TCF", "it": "It", "il": "Il",
    "bmt": "BMt", "bml": "BMl", "kmt": "KMt", "kml": "KMl", "wetted_area": "WSA",
    "tpc": "TPc", "mct": "MTc", "lwl": "LWL", "bwl": "BWL", "midship_area": "Ax",
    "cb": "Cb", "cm": "Cm", "cp": "Cp", "cwp": "Cwp", "gmt": "GMt", "gml": "GMl",
    "lcg": "LCG", "tcg": "TCG", "vcg": "VCG", "gz": "GZ", "kn": "KN",
    "draft_ap": "T AP", "draft_fp": "T FP", "draft_mid": "T mid", "draft_lcf": "T LCF",
    "trim_by_stern_m": "Trim by stern", "dynamic": "Area GZ", "deck_edge": "Deck edge",
    "downflooding": "Downflooding",
}


def label(key):
    """The table header of ``key`` (:data:`LABELS`; the key itself when not listed)."""
    return LABELS.get(key, key)


def format_table(rows, keys, units=None, title=None, labels=None):
    """Fixed-width text table with a header row of names and a row of units.

    The header names are :data:`LABELS` (``labels`` overrides them; ``{}`` prints the keys).
    """
    units = units or {}
    labels = LABELS if labels is None else labels
    head = [labels.get(k, k) for k in keys]
    unit_row = ["[%s]" % units.get(k, "") if units.get(k) else "" for k in keys]
    scales = snap_scales(rows)
    # A name with a newline or a tab would split its row: escaped (CSV and JSON keep it).
    body = [[one_line(_fmt(snap(r.get(k), k, scales=scales))) for k in keys] for r in rows]
    title = None if title is None else one_line(title)
    widths = [max(len(h), len(u), *(len(b[i]) for b in body)) if body else max(len(h), len(u))
              for i, (h, u) in enumerate(zip(head, unit_row))]
    lines = []
    if title:
        lines.append(title)
    lines.append("  ".join(h.rjust(w) for h, w in zip(head, widths)))
    if any(unit_row):
        lines.append("  ".join(u.rjust(w) for u, w in zip(unit_row, widths)))
    for b in body:
        lines.append("  ".join(x.rjust(w) for x, w in zip(b, widths)))
    return "\n".join(lines) + "\n"


#: First characters that make a spreadsheet read a CSV field as a formula (OWASP, CSV
#: injection): a text field that begins with one is written with a leading "'".
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def csv_cell(v):
    """A CSV field that a spreadsheet shows as written: a text field beginning with
    = + - @, a tab or a carriage return gets a leading single quote (OWASP's advice).

    Numbers are never changed, nor text that is a number ("-1.25" from a writer that
    formats its own numbers), nor the lone "-" of a missing value: only text a
    spreadsheet would run as a formula.
    """
    if not isinstance(v, str) or not v.startswith(_FORMULA_START) or v == "-":
        return v
    try:
        float(v)
        return v
    except ValueError:
        return "'" + v


def format_csv(rows, keys, units=None):
    """CSV with a header of ``key [unit]`` names; nested values are flattened."""
    units = units or {}
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow([csv_cell("%s [%s]" % (k, units[k]) if units.get(k) else k) for k in keys])
    scales = snap_scales(rows)
    for r in rows:
        vals = []
        for k in keys:
            v = plain(snap(r.get(k), k, scales=scales))
            if isinstance(v, (list, tuple)):
                # A list of numbers ("-1.0 2.0") is numbers; one with text is text.
                text = any(isinstance(x, str) for x in v)
                v = " ".join(repr(x) for x in v)
                v = csv_cell(v) if text else v
            elif isinstance(v, dict):
                v = json.dumps(v)
            else:
                v = csv_cell(v)
            vals.append("" if v is None else v)
        w.writerow(vals)
    return out.getvalue()


def flatten_plane(row):
    """Copy of a row with ``waterplane`` {point, normal} spread into px..nz columns."""
    r = dict(row)
    wp = r.pop("waterplane", None)
    if wp:
        for name, v in zip(("px", "py", "pz"), wp["point"]):
            r[name] = v
        for name, v in zip(("nx", "ny", "nz"), wp["normal"]):
            r[name] = v
    return r
