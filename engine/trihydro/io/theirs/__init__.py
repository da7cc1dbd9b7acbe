"""Readers of other programs' results, one module per program (for ``trihydro compare``).

:func:`read_theirs` picks the reader from the file's content (then its extension);
each reader's docstring says which layout it reads and whether that layout was checked
against real output (``verified``) or written from the program's documentation
(*assumed*).
"""
from __future__ import annotations

import importlib
from pathlib import Path

from ...errors import TrihydroError

#: Program readers, tried in this order (generic last: it takes any table).
READERS = ("maxsurf", "orca3d", "rhinomarine", "ghs", "navaltoolbox", "generic")


def reader(name):
    return importlib.import_module("." + name, __name__)


def formats():
    """One line per known format."""
    return ["%s: %s" % (n, reader(n).DESCRIPTION) for n in READERS]


def read_theirs(path, fmt=None, their_units=None, mapping=None, decimal=None):
    """Read another program's results.

    Parameters
    ----------
    path : str or Path
    fmt : str, optional
        One of :data:`READERS`; default: detected from the content.
    their_units : list of str, optional
        Units for quantities whose header gives none (``["ft", "LT"]``).
    mapping : path, optional
        A header mapping file (generic tables; see :mod:`.generic`).
    decimal : {".", ","}, optional
        The decimal mark; default: detected.

    Returns
    -------
    TheirFile
    """
    p = Path(path)
    if not p.exists():
        raise TrihydroError("%s: no such file" % path)
    known = "known formats: %s (--their-format; docs/compare.md)" % ", ".join(
        READERS)
    if fmt is not None:
        if fmt not in READERS:
            raise TrihydroError("unknown format %r; %s" % (fmt, known))
        return reader(fmt).read(p, their_units=their_units, mapping=mapping, decimal=decimal)
    if p.is_file() and p.stat().st_size == 0:
        raise TrihydroError("%s: the file is empty" % p.name)
    head = _head(p)
    for name in READERS:
        mod = reader(name)
        if mod.sniff(p, head):
            try:
                return mod.read(p, their_units=their_units, mapping=mapping, decimal=decimal)
            except TrihydroError as exc:
                if name != "generic" or "no header row" not in str(exc):
                    raise
                raise TrihydroError("%s; %s" % (exc, known))
    raise TrihydroError("%s: not a results file trihydro knows; %s" % (p.name, known))


def _head(p):
    if p.suffix.lower() in (".xlsx", ".xlsm"):
        try:
            from .common import xlsx_rows
            rows = xlsx_rows(p)[:60]
        except TrihydroError:
            return ""
        return "\n".join(" ".join(str(c) for c in r) for r in rows)
    try:
        raw = p.read_bytes()[:20000]
    except OSError as exc:
        raise TrihydroError("%s: cannot read the file (%s)" % (p.name, exc.strerror))
    if b"\x00" in raw[:2000]:
        return ""
    return raw.decode("utf-8", "replace")
