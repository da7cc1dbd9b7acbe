"""Generic CSV/XLSX: one header row whose labels map to quantities by synonyms.

Each data row is one record. A table with a ``gz`` column is a GZ curve (rows grouped by
displacement and KG); with a ``kn`` column, KN cross curves (grouped by displacement);
otherwise each row is a hydrostatics record whose attitude is its ``draft`` (at the
reference station) or ``origin_depth``, with ``heel`` and ``trim`` (0 when absent).

A mapping file (TOML or JSON) adds names the synonyms do not know, and units::

    [columns]            # their header (as printed, units removed) = trihydro key
    "Tiefgang mittschiffs" = "draft"
    "Verdr."             = "displacement"
    [units]              # units for headers that carry none (optional)
    draft = "m"
    displacement = "t"
    [conventions]        # optional
    trim = "by_stern"    # their trim is > 0 by the stern (trihydro: > 0 bow down)

Unmapped headers are listed; they never become a quantity by guess.
"""
from __future__ import annotations

from pathlib import Path

from ...datafile import read_table
from ...errors import TrihydroError
from .common import (GENERIC_SYNONYMS, QUANTITIES, Record, TheirFile, Units, cell_texts,
                     column_records, detect_decimal, find_header_row, norm_label,
                     split_unit, table_rows)

NAME = "generic"
DESCRIPTION = "generic CSV/XLSX with mapped headers (.csv, .txt, .xlsx)"
ATTITUDE_KEYS = ("draft", "origin_depth", "heel", "trim", "trim_length")


def sniff(path, head):
    return str(path).lower().endswith((".csv", ".xlsx", ".xlsm", ".tsv"))


def read_mapping(path):
    """(synonyms to add, units by key, conventions) from a mapping file."""
    p = Path(path)
    data = read_table(path, "mapping file")
    cols = data.get("columns", {})
    if not isinstance(cols, dict):
        raise TrihydroError("%s: [columns] must be a table of header = key" % p.name)
    syn = {}
    for header, key in cols.items():
        if key not in QUANTITIES:
            raise TrihydroError('%s: [columns] "%s" = "%s": unknown quantity (known: %s)'
                                % (p.name, header, key, ", ".join(sorted(QUANTITIES))))
        syn.setdefault(key, set()).add(norm_label(split_unit(header)[0]))
    units = data.get("units", {})
    for key in units:
        if key not in QUANTITIES:
            raise TrihydroError('%s: [units] %s: unknown quantity' % (p.name, key))
    return syn, dict(units), dict(data.get("conventions", {}))


def merged(base, extra):
    out = {k: set(v) for k, v in base.items()}
    for k, v in (extra or {}).items():
        out.setdefault(k, set()).update(v)
        for other, names in out.items():
            if other != k:
                names.difference_update(v)     # the mapping file wins over a synonym
    return out


def records_from_columns(their, data, conventions=None, frame=None, name=""):
    """Records from mapped rows: GZ curve, KN curves or hydrostatics."""
    conventions = conventions or {}
    keys = set(k for _, vals in data for k in vals)
    by_stern = conventions.get("trim") == "by_stern"
    for _, vals in data:
        if by_stern and "trim" in vals:
            vals["trim"] = -vals["trim"]
    if "gz" in keys or "kn" in keys:
        kind = "gz" if "gz" in keys else "kn"
        if "heel" not in keys:
            raise TrihydroError("%s: a %s table needs a heel column" % (their.source, kind.upper()))
        groups = {}
        for where, vals in data:
            if "heel" not in vals or kind not in vals:
                continue
            cond = tuple((k, round(vals[k], 9)) for k in ("displacement", "kg", "lcg", "tcg")
                         if k in vals and kind == "gz") or (
                ("displacement", round(vals.get("displacement", float("nan")), 6)),)
            groups.setdefault(cond, []).append((where, vals))
        for cond, rows in groups.items():
            c = {k: v for k, v in cond}
            rec = Record(kind=kind, where=rows[0][0], condition=c, frame=frame, name=name)
            for where, vals in rows:
                pt = {k: v for k, v in vals.items() if k not in ("displacement", "kg", "lcg",
                                                                  "tcg")}
                pt["where"] = where
                rec.points.append(pt)
            their.records.append(rec)
        return
    for where, vals in data:
        att = {k: vals.pop(k) for k in ATTITUDE_KEYS if k in vals}
        if "draft" not in att and "origin_depth" not in att:
            raise TrihydroError("%s: a hydrostatics row needs a draft or an origin depth "
                                "(sinkage) column to say where the waterplane is" % where)
        att.setdefault("heel", 0.0)
        att.setdefault("trim", 0.0)
        their.records.append(Record(kind="hydrostatics", where=where, attitude=att,
                                    values=vals, frame=frame, name=name))


def read(path, their_units=None, mapping=None, decimal=None):
    their = TheirFile(program="generic table", source=Path(path).name)
    rows = table_rows(path)
    syn, unit_map, conv = (read_mapping(mapping) if mapping else ({}, {}, {}))
    synonyms = merged(GENERIC_SYNONYMS, syn)
    units = Units(their_units)
    for key, u in unit_map.items():
        units.default.setdefault(QUANTITIES[key][0], u)
    dec = decimal or detect_decimal(cell_texts(rows))
    hi = find_header_row(rows, synonyms)
    if hi is None:
        labels = [c for c in (rows[0] if rows else []) if isinstance(c, str)]
        raise TrihydroError(
            "%s: no header row maps to the quantities (first row: %s); give a mapping "
            "file with --mapping (docs/compare.md)" % (their.source, ", ".join(labels[:12])))
    own = _own_columns(rows[hi]) if not mapping else None
    if own is not None:
        # trihydro's own CSV: its row keys exactly (its draft_mid is not "draft mid", the
        # reference station's), the rest of its columns known, not unmapped.
        their.program, their.verified = "trihydro hydrostatics CSV", True
        synonyms = {k: {norm_label(k)} for k in QUANTITIES}
    ignore = {norm_label(split_unit(str(c))[0]) for c in rows[hi]} if own else ()
    _, data = column_records(their, rows, hi, synonyms, units, dec, ignore=ignore)
    if not data:
        raise TrihydroError("%s: no data rows under the header on line %d"
                            % (their.source, hi + 1))
    records_from_columns(their, data, conv)
    if own is not None and all(r.kind == "hydrostatics" for r in their.records):
        tail = _own_tail(rows[hi])
        for i, rec in enumerate(their.records):
            row = rows[hi + 1 + i]
            # Its waterplane exactly, wherever its draft was taken (--x-ref, --waterplane).
            plane = [_own_cell(rec, row, j, k) for j, k in zip(own, OWN_PLANE)]
            rec.attitude["plane"] = plane
            given = {k: _own_cell(rec, row, j, k) for k, j in tail.items()}
            x = given.pop("x_ref", None)
            if x is None:               # a CSV of before the x_ref column
                x = _station(plane, rec.attitude.get("draft"))
            if x is not None:
                rec.attitude["x"] = x
            # Where its LCB, LCF are measured from, its AP and FP, its density.
            rec.attitude.update(given)
    return their


#: The columns of trihydro's own hydrostatics CSV after its waterplane's: the body x of
#: the origin of its LCB and LCF (``--x-origin``), its perpendiculars (of the AP/FP
#: drafts), its reference station and its water density. A CSV without them is read as
#: from the model origin, at compare's own perpendiculars and ``--rho``.
OWN_TAIL = {"x_origin": "m", "x_ap": "m", "x_fp": "m", "x_ref": "m", "rho": "t/m3"}


def _own_tail(header):
    labels = [str(c).strip() for c in header]
    return {k: labels.index("%s [%s]" % (k, u)) for k, u in OWN_TAIL.items()
            if labels.count("%s [%s]" % (k, u)) == 1}


def _own_cell(rec, row, j, key):
    """The number in column ``j`` of a row of trihydro's own CSV (its ``key``)."""
    import math
    try:
        v = float(row[j])
    except (IndexError, TypeError, ValueError):
        v = math.nan
    if not math.isfinite(v):
        raise TrihydroError("%s: column %s is %r, not a number (trihydro's own "
                            "hydrostatics CSV)" % (rec.where, key,
                                                   row[j] if j < len(row) else ""))
    return v


#: The columns of trihydro's own hydrostatics CSV that give its waterplane.
OWN_PLANE = ("px", "py", "pz", "nx", "ny", "nz")


def _station(plane, draft):
    """The station x at which the plane's height at y = 0 is ``draft`` (the reference
    station of the file, which also places its midship section), or None if every
    station has it (no trim) and the plane's point is not at that draft."""
    px, py, pz, nx, ny, nz = plane
    if draft is None:
        return None
    if py == 0.0 and pz == draft:
        return px                         # --draft: the plane through (x_ref, 0, T)
    if nx == 0.0 or nz == 0.0:
        return None
    return px + (ny * py - nz * (draft - pz)) / nx


def _own_columns(header):
    """The indices of the waterplane's columns if ``header`` is trihydro's own hydrostatics
    CSV (``draft [m]``, ``draft_mid [m]`` ... ``px, py, pz, nx, ny, nz``), else None."""
    labels = [str(c).strip() for c in header]
    if "draft [m]" not in labels or "draft_mid [m]" not in labels:
        return None
    if not all(labels.count(k) == 1 for k in OWN_PLANE):
        return None
    return [labels.index(k) for k in OWN_PLANE]
