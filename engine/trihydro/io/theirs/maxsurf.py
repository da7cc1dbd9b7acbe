"""MAXSURF Stability results as text or CSV: rows of a label ending in its unit, then values.

Layout (verified against published MAXSURF Stability "Specified Condition" printouts)::

    Draft Amidships m             3.300
    Displacement t                1400
    Heel deg                      0.0
    Draft at FP m                 3.310
    Trim (+ve by stern) m         -0.012
    LCB from zero pt. (+ve fwd) m 35.780
    KMt m                         14.21
    Immersion (TPc) tonne/cm      9.855
    MTc tonne.m                   82.92
    Trim angle (+ve by stern) deg -0.0060

One value per row is one condition; several values per row (the upright hydrostatics
table, one column per draft) are several. A block whose heel row is "Heel to Starboard
deg" (several heels) with a "GZ m" row is the large-angle table (*assumed layout*:
MAXSURF prints it the same way, label then values, one column per heel); its
condition's KG, LCG and TCG come from "KG m"/"LCG m"/"TCG m" rows or the load table's
"Total Loadcase" row (Weight tonne, Long.Arm m, Vert.Arm m, Trans.Arm m). A new block
starts at a "Loadcase", "Specified Condition" or "Large Angle Stability" title, or
where the first row label repeats.

Conventions undone: trim is positive by the stern (trihydro: bow down), so the trim
angle changes sign; without the angle, trim in metres is divided by the model's length
(noted). Positions are "from zero pt.", taken as the model's origin. "Draft Amidships"
is taken at trihydro's reference station (the middle of the hulls' length, or
``--x-ref``), said in a note. "MTc tonne.m" is per cm of trim.
"""
from __future__ import annotations

import re
from pathlib import Path

from ...errors import TrihydroError
from .common import (Record, TheirFile, Units, csv_rows, detect_decimal, norm_label,
                     parse_number, read_text, split_unit, synonyms_of)

NAME = "maxsurf"
DESCRIPTION = "MAXSURF Stability text/CSV (label with unit, then values)"

LABELS = synonyms_of({
    "draft": ["draft amidships"],
    "displacement": ["displacement"],
    "heel": ["heel", "heel to starboard"],
    "draft_fp": ["draft at fp"],
    "draft_ap": ["draft at ap"],
    "draft_lcf": ["draft at lcf"],
    "trim_length": ["trim +ve by stern"],
    "trim": ["trim angle +ve by stern"],
    "lwl": ["wl length"],
    "bwl": ["beam max extents on wl"],
    "wetted_area": ["wetted area"],
    "waterplane_area": ["waterpl area"],
    "cp": ["prismatic coeff cp"],
    "cb": ["block coeff cb"],
    "cm": ["max sect area coeff cm", "max sect area coeff"],
    "cwp": ["waterpl area coeff cwp"],
    "lcb": ["lcb from zero pt +ve fwd"],
    "lcf": ["lcf from zero pt +ve fwd"],
    "tcb": ["tcb from zero pt +ve port", "tcb from zero pt"],
    "vcb": ["kb"],
    "kg": ["kg", "vcg"],
    "lcg": ["lcg", "lcg from zero pt +ve fwd"],
    "tcg": ["tcg"],
    "bmt": ["bmt"], "bml": ["bml"],
    "gmt": ["gmt corrected", "gmt"], "gml": ["gml"],
    "kmt": ["kmt"], "kml": ["kml"],
    "tpc": ["immersion tpc"],
    "mct": ["mtc"],
    "gz": ["gz"],
    "area": ["area under gz curve from zero heel"],
})
#: Rows MAXSURF prints that are not compared (listed as known, not as unmapped).
KNOWN = {norm_label(s) for s in (
    "RM at 1deg = GMt.Disp.sin(1)", "Max deck inclination", "Key point Type Freeboard",
    "Specific gravity", "Free to Trim", "Volume", "Immersed Depth", "Immersed depth",
    "Equil", "Trim angle (+ve by stern)")}
TITLES = re.compile(r"^\s*(loadcase|specified condition|large angle stability|upright "
                    r"hydrostatics|hydrostatics)\b", re.I)
# A value at the end of a line; nan and inf too, so that they are refused as values
# (not read as part of the label).
_TAIL = re.compile(r"(?:\s+|^)([+\-\u2212]?(?:\d[\d.,]*(?:[eE][+-]?\d+)?|"
                   r"(?i:nan|inf(?:inity)?)))\s*$")


def sniff(path, head):
    h = head.lower()
    return ("draft amidships" in h or "heel to starboard" in h or "lcb from zero pt" in h
            or "immersion (tpc)" in h)


def _lines(path):
    text = read_text(path)
    if str(path).lower().endswith(".csv"):
        out = []
        for i, r in enumerate(csv_rows(text), 1):
            cells = [c for c in r if c != ""]
            if cells:
                out.append((i, cells[0], cells[1:]))
        return out, text
    out = []
    for i, ln in enumerate(text.splitlines(), 1):
        s = ln.rstrip()
        if not s.strip():
            continue
        vals = []
        while True:
            m = _TAIL.search(s)
            if not m or m.start(1) == 0:
                break
            vals.insert(0, m.group(1))
            s = s[:m.start()].rstrip()
        out.append((i, s.strip(), vals))
    return out, text


def read(path, their_units=None, mapping=None, decimal=None):
    their = TheirFile(program="MAXSURF Stability", source=Path(path).name, verified=True)
    lines, text = _lines(path)
    dec = decimal or detect_decimal([v for _, _, vs in lines for v in vs])
    units = Units(their_units)
    blocks, cur, first = [], None, None
    in_load_table = False
    for no, label, vals in lines:
        if norm_label(label).startswith("item name"):
            in_load_table = True       # load-table rows up to "Total Loadcase"
            continue
        if TITLES.match(label) and not vals:
            cur = {"title": label, "rows": [], "line": no}
            blocks.append(cur)
            first = None
            continue
        base, unit = split_unit(label)
        n = norm_label(base)
        if n.startswith("total loadcase") and vals:
            # Load table total: Quantity, Weight tonne, Long.Arm m, Vert.Arm m, Trans.Arm m
            nums = [parse_number(v, dec, "%s, line %d" % (their.source, no)) for v in vals]
            if cur is None:
                cur = {"title": "", "rows": [], "line": no}
                blocks.append(cur)
            if len(nums) >= 4:
                w, l, v, t = nums[:4]
                cur["total"] = (w, l, v, t, no)
            in_load_table = False
            continue
        if in_load_table:
            continue
        key = next((k for k, names in LABELS.items() if n in names), None)
        if key is None:
            if vals and n not in KNOWN and not any(n.startswith(k) for k in KNOWN):
                their.add_unmapped(label, "line %d" % no)
            continue
        if not vals:
            continue
        if cur is None or (first is not None and key == first and cur["rows"]
                           and any(r[0] == key for r in cur["rows"])):
            cur = {"title": "", "rows": [], "line": no}
            blocks.append(cur)
            first = None
        if first is None:
            first = key
        where = "%s, line %d" % (their.source, no)
        f = units.factor(key, unit, "%s (%s)" % (where, label))
        nums = [parse_number(v, dec, where) for v in vals]
        cur["rows"].append((key, [None if x is None else x * f for x in nums], where, label))
    for b in blocks:
        _block_records(their, b)
    if not their.records:
        raise TrihydroError("%s: no MAXSURF rows with values (Draft Amidships m, "
                            "Displacement t, Heel to Starboard deg, GZ m, ...)" % their.source)
    their.notes.append("MAXSURF: 'Draft Amidships' is taken at trihydro's reference station "
                       "and 'zero pt.' at the model's origin")
    return their


def _block_records(their, b):
    rows = {k: (v, w) for k, v, w, _ in b["rows"]}
    if not rows:
        return
    n = max(len(v) for v, _ in rows.values())
    title = b.get("title", "")
    curve = "gz" in rows and "heel" in rows and len(rows["heel"][0]) > 1
    ref = "heel" if curve else max(rows, key=lambda k: len(rows[k][0]))
    for k, (vs, w) in rows.items():
        # A row of fewer (or more) values than the heels (drafts) it runs under: which
        # value is under which heel is not known; nothing is truncated.
        if len(vs) != len(rows[ref][0]) and not (curve and k in ("displacement", "kg", "lcg",
                                                                 "tcg") and len(vs) == 1):
            label = next(lb for kk, _, ww, lb in b["rows"] if kk == k and ww == w)
            ref_label = next(lb for kk, _, _, lb in b["rows"] if kk == ref)
            raise TrihydroError("%s: %s has %d value(s) where %s (%s) has %d"
                                % (w, label, len(vs), ref_label,
                                   rows[ref][1].rsplit(", ", 1)[-1], len(rows[ref][0])))
    if curve:
        cond = {}
        for k in ("displacement", "kg", "lcg", "tcg"):
            if k in rows and len(rows[k][0]) >= 1 and rows[k][0][0] is not None:
                vs = [x for x in rows[k][0] if x is not None]
                if k == "displacement" or len(set(vs)) == 1:
                    cond[k] = vs[0]
        if "total" in b:
            w, l, v, t, _ = b["total"]
            cond.setdefault("displacement", w)
            cond.setdefault("lcg", l)
            cond.setdefault("kg", v)
            cond.setdefault("tcg", t)
        rec = Record(kind="gz", where=rows["gz"][1], condition=cond, name=title)
        for j in range(n):
            pt = {}
            for k, (vs, w) in rows.items():
                if k in ("kg", "lcg", "tcg") or j >= len(vs) or vs[j] is None:
                    continue
                pt[k] = vs[j]
            if "trim" in pt:
                pt["trim"] = -pt["trim"]
            if "gz" in pt and "heel" in pt:
                pt["where"] = "%s, column %d" % (rows["gz"][1], j + 1)
                rec.points.append(pt)
        their.records.append(rec)
        return
    for j in range(n):
        vals = {k: vs[j] for k, (vs, _) in rows.items() if j < len(vs) and vs[j] is not None}
        if "draft" not in vals:
            continue
        att = {"draft": vals.pop("draft"), "heel": vals.pop("heel", 0.0)}
        if "trim" in vals:
            att["trim"] = -vals.pop("trim")
        elif "trim_length" in vals:
            att["trim_length"] = -vals["trim_length"]     # > 0 bow down
        else:
            att["trim"] = 0.0
        vals.pop("trim_length", None)
        col = "" if n == 1 else ", column %d" % (j + 1)
        where = rows[next(iter(rows))][1] + col
        their.records.append(Record(kind="hydrostatics", where=where, attitude=att,
                                    values=vals, name=title,
                                    places={k: w + col for k, (_, w) in rows.items()}))
