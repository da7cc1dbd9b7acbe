"""What every reader of another program's results shares: records, numbers, units, headers.

A reader turns a file into a :class:`TheirFile`: a list of :class:`Record` in trihydro's
units (m, m², m³, t, deg, t/cm, t·m/cm, m·rad) and axes (x forward, y to port, z up;
heel > 0 starboard down, trim > 0 bow down). The program's own conventions are undone by
the reader; what cannot be undone exactly is said in ``notes``.

Units come from the headers ("Displacement (t)", "LCB [ft]", "Draft Amidships m", a unit
in the cell, "3300.0 mm"). A quantity that needs a unit and has none is an error unless
the caller gives default units (``their_units``, e.g. ``["ft", "LT"]``). Numbers may use a
decimal comma and thousands separators; :func:`detect_decimal` decides once per file.
A header that maps to no quantity is listed in ``unmapped``, never guessed.
"""
from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

from ...constants import G
from ...errors import TrihydroError
from ...units import METRES, TO_METRES

FT = METRES["ft"]                 # m
LONG_TON = 1.0160469088           # t
SHORT_TON = 0.90718474            # t

# ---------------------------------------------------------------------------------------
# Quantities: key -> (dimension, description). Keys follow trihydro's own row keys.

QUANTITIES = {
    "draft": ("length", "draft at the reference station"),
    "draft_ap": ("length", "draft at the aft perpendicular"),
    "draft_fp": ("length", "draft at the forward perpendicular"),
    "draft_lcf": ("length", "draft at the LCF"),
    "origin_depth": ("length", "depth of the origin below the waterplane (sinkage)"),
    "heel": ("angle", "heel"),
    "trim": ("angle", "trim angle"),
    "trim_length": ("length", "trim as a draft difference"),
    "displacement": ("mass", "displacement"),
    "volume": ("volume", "displaced volume"),
    "lcb": ("length", "LCB"), "tcb": ("length", "TCB"), "vcb": ("length", "VCB (KB)"),
    "lcf": ("length", "LCF"), "tcf": ("length", "TCF"), "vcf": ("length", "VCF"),
    "waterplane_area": ("area", "waterplane area"),
    "wetted_area": ("area", "wetted surface"),
    "bmt": ("length", "BM transverse"), "bml": ("length", "BM longitudinal"),
    "kmt": ("length", "KM transverse"), "kml": ("length", "KM longitudinal"),
    "mt_above_wp": ("length", "transverse metacentre above the waterplane (KM - VCF)"),
    "ml_above_wp": ("length", "longitudinal metacentre above the waterplane"),
    "gmt": ("length", "GM transverse"), "gml": ("length", "GM longitudinal"),
    "tpc": ("tpc", "tonnes per cm immersion"),
    "mct": ("mct", "moment to change trim 1 cm"),
    "lwl": ("length", "waterline length"), "bwl": ("length", "waterline breadth"),
    "cb": ("-", "block coefficient"), "cp": ("-", "prismatic coefficient"),
    "cm": ("-", "midship-section coefficient"), "cwp": ("-", "waterplane coefficient"),
    "kg": ("length", "KG (VCG)"), "lcg": ("length", "LCG"), "tcg": ("length", "TCG"),
    "gz": ("length", "righting lever GZ"), "kn": ("length", "KN"),
    "area": ("area_gz", "area under the GZ curve"),
}

#: Units by dimension: unit (lower case) -> factor to trihydro's unit of that dimension.
UNITS = {
    "length": dict(TO_METRES),
    "mass": {"t": 1.0, "tonne": 1.0, "tonnes": 1.0, "mt": 1.0, "ton": 1.0, "tons": 1.0,
             "kg": 1e-3, "lt": LONG_TON, "long ton": LONG_TON, "lton": LONG_TON,
             "st": SHORT_TON, "kn": 1.0 / G, "mn": 1000.0 / G},
    "volume": {"m3": 1.0, "m^3": 1.0, "m³": 1.0, "cu.m": 1.0, "ft3": FT ** 3,
               "ft^3": FT ** 3, "ft³": FT ** 3, "cu.ft": FT ** 3,
               "mm3": 1e-9, "mm^3": 1e-9, "l": 1e-3, "litre": 1e-3},
    "area": {"m2": 1.0, "m^2": 1.0, "m²": 1.0, "sq.m": 1.0, "ft2": FT ** 2,
             "ft^2": FT ** 2, "ft²": FT ** 2, "sq.ft": FT ** 2,
             "mm2": 1e-6, "mm^2": 1e-6, "mm²": 1e-6},
    "angle": {"deg": 1.0, "degree": 1.0, "degrees": 1.0, "°": 1.0, "rad": 180.0 / math.pi},
    "tpc": {"t/cm": 1.0, "tonne/cm": 1.0, "tonnes/cm": 1.0, "mt/cm": 1.0, "t/mm": 10.0,
            "kg/mm": 1e-2, "kg/cm": 1e-3, "lt/in": LONG_TON / (100 * METRES["in"]),
            "lt/inch": LONG_TON / (100 * METRES["in"])},
    "mct": {"t.m/cm": 1.0, "t·m/cm": 1.0, "t-m/cm": 1.0, "tonne.m": 1.0, "t.m": 1.0,
            "tonne.m/cm": 1.0, "mt-m/cm": 1.0, "kg.m/cm": 1e-3, "kg-m/cm": 1e-3,
            "lt-ft/in": LONG_TON * FT / (100 * METRES["in"]),
            "ft-lt/in": LONG_TON * FT / (100 * METRES["in"])},
    "area_gz": {"m.rad": 1.0, "m·rad": 1.0, "m-rad": 1.0, "m.deg": math.pi / 180.0,
                "m-deg": math.pi / 180.0, "ft-deg": FT * math.pi / 180.0,
                "ft.deg": FT * math.pi / 180.0, "ft-rad": FT},
    "-": {"-": 1.0, "": 1.0},
}
ALL_UNITS = {u: dim for dim, tab in UNITS.items() for u in tab if u not in ("", "-")}
# "mt" is metric tonnes in GHS; as a length it would be nothing: no clash. "kn" is a force.


def unit_factor(unit, dimension, where):
    """Factor from ``unit`` to trihydro's unit of ``dimension`` (error if it does not fit)."""
    u = normalise_unit(unit)
    tab = UNITS[dimension]
    if u in tab:
        return tab[u]
    other = ALL_UNITS.get(u)
    if other:
        raise TrihydroError("%s: the unit %r is a %s, but this quantity is a %s"
                            % (where, unit, other, dimension))
    raise TrihydroError("%s: unknown unit %r for a %s (known: %s)"
                        % (where, unit, dimension,
                           ", ".join(sorted(k for k in tab if k not in ("", "-")))))


def normalise_unit(unit):
    u = str(unit).strip().lower().replace(" ", "")
    u = u.replace("tonnes", "tonne").replace("metres", "m").replace("meters", "m")
    return {"longton": "lt", "longtons": "lt", "ltons": "lt", "m³": "m³"}.get(u, u)


def is_unit(token):
    return normalise_unit(token) in ALL_UNITS


def split_unit(label):
    """'Displacement (t)' / 'LCB [m]' / 'Draft Amidships m' -> (label, unit or None)."""
    s = str(label).strip()
    m = re.match(r"^(.*?)[\s,]*[\(\[]\s*([^()\[\]]+?)\s*[\)\]]\s*$", s)
    if m and is_unit(m.group(2)):
        return m.group(1).strip(), m.group(2).strip()
    parts = s.rsplit(None, 1)
    if len(parts) == 2 and is_unit(parts[1]):
        return parts[0].strip(), parts[1].strip()
    return s, None


def norm_label(label):
    """Lower case, units and punctuation removed, single spaces."""
    s = str(label).lower().replace("\u00a0", " ")
    s = re.sub(r"[^a-z0-9+/]+", " ", s)
    return " ".join(s.split())


# ---------------------------------------------------------------------------------------
# Numbers

_NUM = re.compile(r"^[+-]?(\d[\d.,\s'\u00a0\u202f]*\d|\d)([eE][+-]?\d+)?$")


def detect_decimal(texts):
    """'.' or ',' as the decimal mark of a file's numbers (strings).

    A token with both marks has the decimal mark last; a lone comma followed by other than
    three digits ("3,30", "1400,0") is decimal; a semicolon-separated file with commas in
    its numbers is decimal-comma. Default '.'.
    """
    comma = dot = 0
    for t in texts:
        t = str(t).strip()
        if not re.search(r"\d", t):
            continue
        if "," in t and "." in t:
            if t.rfind(",") > t.rfind("."):
                comma += 1
            else:
                dot += 1
        elif re.search(r"\d,\d", t):
            if re.search(r"\d,(\d{1,2}|\d{4,})(?!\d)", t):
                comma += 1
        elif re.search(r"\d\.\d", t):
            dot += 1
    return "," if comma > dot else "."


def parse_number(text, decimal=".", where=""):
    """A float from text in the file's locale; None for an empty cell or a dash."""
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return float(text)
    s = str(text).strip().replace("\u2212", "-")
    if s in ("", "-", "--", "n/a", "N/A", "—"):
        return None
    t = s.replace("\u00a0", "").replace("\u202f", "").replace("'", "").replace(" ", "")
    if decimal == ",":
        t = t.replace(".", "").replace(",", ".")
    else:
        t = t.replace(",", "")
    try:
        v = float(t)
    except ValueError:
        raise TrihydroError("%s: %r is not a number" % (where, s))
    if not math.isfinite(v):
        raise TrihydroError("%s: %r is not a finite number" % (where, s))
    return v


def split_value_unit(text):
    """'3300.0 mm' -> ('3300.0', 'mm'); '12.5' -> ('12.5', None)."""
    s = str(text).strip()
    m = re.match(r"^([+\-\u2212]?[\d.,\s'\u00a0]*\d(?:[eE][+-]?\d+)?)\s*(\S.*)?$", s)
    if m and m.group(2) and is_unit(m.group(2)):
        return m.group(1), m.group(2)
    return s, None


# ---------------------------------------------------------------------------------------
# Records

@dataclass
class Record:
    """One attitude or one condition of their results, in trihydro's units and axes.

    kind : "hydrostatics" (``attitude`` gives the waterplane: ``draft`` at ``x`` (None:
        the reference station) or ``origin_depth``, with ``heel`` and ``trim``; or
        ``plane``, its point and normal, from trihydro's own CSV), "gz"
        (``condition``: ``displacement``, ``kg``, optional ``lcg``, ``tcg``, ``trim``;
        ``points`` of ``heel``, ``gz`` and more), or "kn" (``condition``:
        ``displacement``; ``points`` of ``heel``, ``kn``).
    values : their quantities (key -> float) for a hydrostatics record.
    where : the place in the file ("line 12", "row 3, column 4").
    frame : a frame the positions are in, when not body axes (NavalToolbox: "rotated").
    """

    kind: str
    where: str
    attitude: Dict[str, float] = field(default_factory=dict)
    condition: Dict[str, float] = field(default_factory=dict)
    values: Dict[str, float] = field(default_factory=dict)
    points: List[Dict[str, float]] = field(default_factory=list)
    places: Dict[str, str] = field(default_factory=dict)
    frame: Optional[str] = None
    name: str = ""


@dataclass
class TheirFile:
    """A file of another program's results, read."""

    program: str
    source: str
    records: List[Record] = field(default_factory=list)
    unmapped: List[str] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)
    verified: bool = False

    def add_unmapped(self, label, where):
        text = "%s (%s)" % (label, where)
        if text not in self.unmapped:
            self.unmapped.append(text)


class Units:
    """The caller's default units (``--their-units``): one per dimension."""

    def __init__(self, given=None):
        self.default = {}
        for tok in given or ():
            for u in str(tok).split(","):
                u = u.strip()
                if not u:
                    continue
                dim = ALL_UNITS.get(normalise_unit(u))
                if dim is None:
                    raise TrihydroError("--their-units: unknown unit %r (known: %s)"
                                        % (u, ", ".join(sorted(ALL_UNITS))))
                old = self.default.get(dim)
                if old is not None and normalise_unit(old) != normalise_unit(u):
                    # Which one is meant is not ours to guess (the last is not).
                    raise TrihydroError("--their-units: %s and %s are both %s units: give "
                                        "one unit per dimension" % (old, u, dim))
                self.default[dim] = u
        # A length unit implies the area and volume units (ft -> ft², ft³).
        lu = self.default.get("length")
        if lu:
            n = normalise_unit(lu)
            self.default.setdefault("area", n + "^2")
            self.default.setdefault("volume", n + "^3")

    def factor(self, key, unit, where):
        dim = QUANTITIES[key][0]
        if dim == "-":
            return 1.0
        if unit is None:
            unit = self.default.get(dim)
            if unit is None:
                if dim == "angle":
                    return 1.0          # degrees: what every stability program prints
                raise TrihydroError(
                    "%s: %s has no unit in the file; give it with --their-units (e.g. "
                    "--their-units m,t)" % (where, QUANTITIES[key][1]))
        try:
            return unit_factor(unit, dim, where)
        except TrihydroError:
            if dim in ("area", "volume") and normalise_unit(unit) in UNITS["length"]:
                # Orca3D and others print the document unit only: mm for an area is mm².
                base = normalise_unit(unit)
                return UNITS[dim][base + ("^2" if dim == "area" else "^3")]
            raise


# ---------------------------------------------------------------------------------------
# Files as tables of cells

def read_text(path):
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise TrihydroError("%s: cannot read the file (%s)" % (p.name, exc.strerror))
    for enc in ("utf-8-sig", "cp1252", "latin-1"):
        try:
            return raw.decode(enc)
        except UnicodeDecodeError:
            continue
    raise TrihydroError("%s: not a text file" % p.name)


class TextRows(list):
    """Rows of a text table (CSV): every row has all its cells, so a row shorter or longer
    than its header is an error (an XLSX row ends at its last filled cell)."""


def csv_rows(text):
    """Rows of cells from CSV text with ',', ';' or tab as the delimiter (a
    :class:`TextRows`)."""
    lines = [ln for ln in text.splitlines() if ln.strip()]
    sample = "\n".join(lines[:50])
    counts = {d: sample.count(d) for d in (";", "\t", ",")}
    delim = max(counts, key=lambda d: (counts[d], d != ","))
    if counts[delim] == 0:
        delim = ","
    return TextRows([c.strip() for c in row]
                    for row in csv.reader(io.StringIO("\n".join(lines)), delimiter=delim))


def xlsx_rows(path):
    """Rows of cells of every sheet of an .xlsx (numbers stay numbers)."""
    from ...errors import require
    openpyxl = require("openpyxl", "reading .xlsx")
    try:
        wb = openpyxl.load_workbook(path, data_only=True, read_only=True)
    except Exception as exc:       # openpyxl raises many kinds on a bad file
        raise TrihydroError("%s: not a readable .xlsx workbook (%s)"
                            % (Path(path).name, exc))
    out = []
    for ws in wb.worksheets:
        for row in ws.iter_rows(values_only=True):
            cells = ["" if v is None else v for v in row]
            while cells and cells[-1] == "":
                cells.pop()
            if any(c != "" for c in cells):
                out.append(cells)
    wb.close()
    return out


def table_rows(path):
    """Rows of cells of a CSV/TXT (text) or XLSX file."""
    if str(path).lower().endswith((".xlsx", ".xlsm")):
        return xlsx_rows(path)
    return csv_rows(read_text(path))


def cell_texts(rows):
    return [c for r in rows for c in r if isinstance(c, str)]


# ---------------------------------------------------------------------------------------
# Column tables: one header row, one record per data row

def match_header(label, synonyms):
    """Quantity key of a header label (units removed) or None."""
    base, unit = split_unit(label)
    n = norm_label(base)
    for key, names in synonyms.items():
        if n in names:
            return key, unit
    return None, unit


def find_header_row(rows, synonyms, need=2):
    """Index of the first row with at least ``need`` mapped headers (or None)."""
    for i, r in enumerate(rows):
        hits = sum(1 for c in r if isinstance(c, str) and match_header(c, synonyms)[0])
        if hits >= need:
            return i
    return None


def column_records(their, rows, header_index, synonyms, units, decimal, ignore=(),
                   start_line=1, unit_row=False):
    """Mapped columns of a header row and their data rows (until a non-numeric row).

    Returns (columns, data) with ``columns`` a list of (index, key, factor) and ``data``
    a list of (where, {key: value}) in trihydro units.
    """
    header = rows[header_index]
    units_of = {}
    first = header_index + 1
    if unit_row and first < len(rows):
        for j, c in enumerate(rows[first]):
            if isinstance(c, str) and c.strip():
                u = c.strip().strip("()[]")
                if is_unit(u):
                    units_of[j] = u
        first += 1
    cols = []
    for j, label in enumerate(header):
        if not isinstance(label, str) or not label.strip():
            continue
        key, unit = match_header(label, synonyms)
        if key is None:
            if norm_label(split_unit(label)[0]) not in ignore:
                their.add_unmapped(label, "header of line %d" % (header_index + start_line))
            continue
        same = [c for c in cols if c[1] == key]
        if same:
            raise TrihydroError("%s, header of line %d: columns %r and %r are both %s: "
                                "keep one (or map one to another quantity)"
                                % (their.source, header_index + start_line, same[0][3],
                                   label, QUANTITIES[key][1]))
        cols.append((j, key, unit or units_of.get(j), label))
    width = max([j + 1 for j, c in enumerate(header) if str(c).strip()] or [0])
    data = []
    for i in range(first, len(rows)):
        r = rows[i]
        where = "%s, line %d" % (their.source, i + start_line)
        vals = {}
        numeric = 0
        for j, key, unit, label in cols:
            if j >= len(r):
                continue
            cell = r[j]
            text, cell_unit = (cell, None) if not isinstance(cell, str) else split_value_unit(cell)
            try:
                v = parse_number(text, decimal, "%s, column %r" % (where, label))
            except TrihydroError:
                if numeric == 0:
                    v = None
                    break
                raise
            if v is None:
                continue
            numeric += 1
            f = units.factor(key, cell_unit or unit, "%s, column %r" % (where, label))
            vals[key] = v * f
        if numeric == 0:
            break
        if isinstance(rows, TextRows) and (len(r) < width or any(
                str(c).strip() for c in r[len(header):])):
            # A CSV row of another width than its header: its cells are not under the
            # headers they seem to be under (trailing empty cells aside).
            raise TrihydroError("%s: %d cells where the header on line %d has %d"
                                % (where, len(r), header_index + start_line, len(header)))
        data.append((where, vals))
    return cols, data


def synonyms_of(table):
    """{key: set of normalised names} from {key: [names]}."""
    return {k: {norm_label(n) for n in names} for k, names in table.items()}


#: Synonyms shared by the generic reader (and the program readers as a base).
GENERIC_SYNONYMS = synonyms_of({
    "draft": ["draft", "draught", "t", "draft amidships", "draft amidship", "draft mid",
              "mean draft", "draft at ref", "draft at reference", "draught amidships",
              "tiefgang", "tirant d eau"],
    "draft_ap": ["draft ap", "draft at ap", "draft aft", "ta", "draught ap", "draft a"],
    "draft_fp": ["draft fp", "draft at fp", "draft fwd", "draft fore", "tf", "draught fp",
                 "draft f"],
    "draft_lcf": ["draft at lcf", "draft lcf"],
    "origin_depth": ["origin depth", "sinkage", "depth of origin"],
    "heel": ["heel", "heel angle", "heel to starboard", "krängung", "gite", "phi"],
    "trim": ["trim", "trim angle", "trim deg"],
    "displacement": ["displacement", "displ", "disp", "delta", "mass displacement",
                     "deplacement", "verdrängung", "weight displacement"],
    "volume": ["volume", "displaced volume", "vol", "volume displacement", "nabla"],
    "lcb": ["lcb", "xb", "lcb from origin", "lcb from zero pt"],
    "tcb": ["tcb", "yb"],
    "vcb": ["vcb", "kb", "zb"],
    "lcf": ["lcf", "xf"],
    "tcf": ["tcf", "yf"],
    "vcf": ["vcf", "zf"],
    "waterplane_area": ["waterplane area", "awp", "a wp", "area wp", "waterpl area",
                        "water plane area", "wpa"],
    "wetted_area": ["wetted area", "wetted surface", "wsa", "wetted surface area", "s"],
    "bmt": ["bmt", "bm t", "bm trans", "bm transverse"],
    "bml": ["bml", "bm l", "bm long", "bm longitudinal"],
    "kmt": ["kmt", "km t", "km trans", "km transverse", "km"],
    "kml": ["kml", "km l", "km long", "km longitudinal"],
    "gmt": ["gmt", "gm t", "gm trans", "gm", "gm0", "gmt corrected"],
    "gml": ["gml", "gm l", "gm long"],
    "tpc": ["tpc", "tpcm", "immersion tpc", "tonnes per cm", "weight to immerse", "tpi"],
    "mct": ["mct", "mct1cm", "mtc", "mct 1cm", "moment to trim", "moment to change trim"],
    "lwl": ["lwl", "wl length", "waterline length", "length wl"],
    "bwl": ["bwl", "wl beam", "waterline beam", "beam wl", "beam max extents on wl"],
    "cb": ["cb", "block coeff", "block coefficient", "block coeff cb"],
    "cp": ["cp", "prismatic coeff", "prismatic coefficient", "prismatic coeff cp"],
    "cm": ["cm", "cx", "midship coeff", "max sect area coeff", "max sect area coeff cm",
           "midship section coefficient"],
    "cwp": ["cwp", "waterpl area coeff", "waterplane coefficient", "waterpl area coeff cwp"],
    "kg": ["kg", "vcg", "zg"],
    "lcg": ["lcg", "xg"],
    "tcg": ["tcg", "yg"],
    "gz": ["gz", "righting arm", "righting lever", "ra", "r arm"],
    "kn": ["kn"],
    "area": ["area", "area under gz", "dynamic stability", "area under curve"],
})
