"""The summary table of a batch: one row per case, its options and headline figures.

The headline figures are the scalars a command reports at its top level and in its
``summary`` object (GZ, criteria), or of its single row (a one-draft hydrostatics); a
table of many rows is summarised by its row count. Written as CSV, or as Parquet with
pyarrow (``trihydro[parquet]``).
"""
from __future__ import annotations

import csv
import io
import math
import os

from ..errors import TrihydroError, require
from ..io.output import csv_cell

FIRST = ("case", "ok", "command", "seconds", "error")


def _scalar(v):
    return v is None or isinstance(v, (bool, int, float, str))


def headline(record, case=None):
    """One flat row of a record.

    Parameters
    ----------
    record : dict
        A batch record.
    case : Case, optional
        Its params go in ``param.<name>`` columns and its options in ``opt.<name>``.

    Returns
    -------
    dict
    """
    row = {k: record.get(k) for k in FIRST}
    if case is not None:
        for k, v in case.params.items():
            row["param." + k] = v if _scalar(v) else ",".join(str(x) for x in v)
        for k, v in case.options.items():
            row["opt." + k] = v if _scalar(v) else ",".join(str(x) for x in v)
    res = record.get("result")
    if not isinstance(res, dict):
        return row
    for k, v in res.items():
        if _scalar(v) and k not in row:
            row[k] = v
    summ = res.get("summary")
    if isinstance(summ, dict):
        for k, v in summ.items():
            if _scalar(v):
                row.setdefault(k, v)
    rows = res.get("rows")
    if isinstance(rows, list):
        row["rows"] = len(rows)
        if len(rows) == 1 and isinstance(rows[0], dict):
            for k, v in rows[0].items():
                if _scalar(v):
                    row.setdefault(k, v)
    return row


def table(records, cases=None):
    """``(columns, rows)`` of :func:`headline` over the records (columns in first-seen
    order)."""
    by_name = {c.name: c for c in (cases or [])}
    rows = [headline(r, by_name.get(r["case"])) for r in records]
    cols = []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    return cols, rows


def check(path, inputs=()):
    """Refuse a summary path that :func:`write` could not write (before the batch runs)."""
    from ..fileio import check_output
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".csv", ".parquet"):
        raise TrihydroError("--summary %s: use a .csv or .parquet file" % path)
    check_output(path, "--summary", inputs=inputs, allow_stdout=False)
    if ext == ".parquet":
        require("pyarrow.parquet", "--summary %s: Parquet" % path)


def write(records, path, cases=None):
    """Write the summary to ``path``: ``.csv``, or ``.parquet`` (pyarrow).

    Raises
    ------
    TrihydroError
        An unknown extension, a missing pyarrow, or a file that cannot be written.
    """
    from ..fileio import write_output
    cols, rows = table(records, cases)
    ext = os.path.splitext(path)[1].lower()
    if ext == ".csv":
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(cols)
        for r in rows:
            w.writerow(["" if r.get(c) is None else _cell(r.get(c)) for c in cols])
        write_output(path, buf.getvalue(), what="--summary")
    elif ext == ".parquet":
        pa = require("pyarrow", "--summary %s: Parquet" % path)
        pq = require("pyarrow.parquet", "--summary %s: Parquet" % path)
        data = {}
        for c in cols:
            vals = [r.get(c) for r in rows]
            kinds = {type(v) for v in vals if v is not None}
            if kinds <= {int, float} and kinds != {bool}:
                vals = [None if v is None else float(v) for v in vals]
            elif not kinds <= {bool}:
                vals = [None if v is None else str(v) for v in vals]
            data[c] = vals
        buf = pa.BufferOutputStream()
        pq.write_table(pa.table(data), buf)
        write_output(path, buf.getvalue().to_pybytes(), what="--summary")
    else:
        raise TrihydroError("--summary %s: use a .csv or .parquet file" % path)


def _cell(v):
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    return csv_cell(v)
