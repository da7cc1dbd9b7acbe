"""Reading a TOML or JSON data file: the one reader of the engine's input files.

Loading conditions, criteria and weather files, damage cases and criteria, the table of
spaces, jobs files and compare's tolerance and header-mapping files are all read by
:func:`read_data`. It picks the parser by the file's
extension (``.toml`` or ``.json``, in any case); any other extension is an error naming it
(no guessing from the content). Every failure is one :class:`~trihydro.errors.TrihydroError`
whose message names the file and, for a syntax error, the line and column::

    jobs.toml, line 3: TOML syntax error at column 8: Invalid value
    loading.json, line 2: JSON syntax error at column 19: Expecting property name ...

The failures: no such file, a file that cannot be read (a directory, no permission), bytes
that are not UTF-8, a TOML or JSON syntax error, brackets nested deeper than the parser's
recursion takes (100 000 ``[`` make Python's parsers raise RecursionError), and a file
whose top level is not a table (a JSON array or number, say). :func:`check_table` checks
a table inside one: a dict, with known keys only.

A leaf module: it imports only :mod:`trihydro.errors`.
"""
from __future__ import annotations

import errno
import json
import os
import re
from typing import Any, Dict, NamedTuple, Optional

from .errors import TrihydroError

try:  # Python 3.11+
    import tomllib as toml  # novm (guarded: Python 3.9 falls back to tomli)
except ModuleNotFoundError:  # Python 3.9, 3.10 (Rhino 8 runs 3.9)
    import tomli as toml

#: The parsers by extension.
FORMATS = {".toml": "toml", ".json": "json"}

#: The messages, by failure. Fields: ``path`` (as given), ``name`` (its base name),
#: ``what`` (what the file is, for the unknown-type message), ``ext``, ``kind`` ("TOML"
#: or "JSON"), ``line`` and ``column`` (1-based), ``reason`` (the parser's or the
#: system's words, without the position).
#: A JSON object that holds one key twice (every JSON reader: files, payloads, requests).
DUPLICATE = ("{name}: JSON: duplicate key {key} in one object (keys {keys}); each key may "
             "appear once")
MESSAGES = {
    "missing": "{path}: no such file",
    "unreadable": "{name}: cannot read the file ({reason})",
    "utf8": "{name}: not UTF-8 text ({reason})",
    "type": "{name}: unknown {what} type {ext!r} (use .toml or .json)",
    "syntax_toml": "{name}, line {line}: TOML syntax error at column {column}: {reason}",
    "syntax_json": "{name}, line {line}: JSON syntax error at column {column}: {reason}",
    # A syntax error whose position the parser did not give (older tomli).
    "syntax_nowhere": "{name}: {kind} syntax error: {reason}",
    "deep": "{name}: {kind} nested too deeply",
    "top": "{name}: the top level must be a table (a JSON object), not {top}",
    "duplicate": DUPLICATE + " (TOML refuses it too)",
}


class DuplicateKeyError(ValueError):
    """A JSON object holding one key twice: ``key`` and the object's ``keys``."""

    def __init__(self, key, keys):
        super().__init__("duplicate key %r" % key)
        self.key, self.keys = key, keys


def _unique_pairs(pairs):
    # json keeps the last of duplicate keys without a word; a file that says a thing
    # twice is refused, as TOML does.
    out = {}
    for k, v in pairs:
        if k in out:
            raise DuplicateKeyError(k, [p[0] for p in pairs])
        out[k] = v
    return out


def _parse_int(text):
    # Python converts at most 4300 digits (ValueError); a longer integer is read as a
    # float (inf from 309 digits on), which every number's finite check refuses.
    return int(text) if len(text) <= 400 else float(text)


def json_loads(text):
    """``json.loads`` that raises :class:`DuplicateKeyError` on a key given twice in one
    object (every JSON input goes through it); an integer of more than 400 digits is read
    as a float (inf), so that the checks of numbers refuse it."""
    return json.loads(text, object_pairs_hook=_unique_pairs, parse_int=_parse_int)


def duplicate_message(name, exc, template=None):
    """The one-line error for a :class:`DuplicateKeyError` in ``name`` (a file; with
    ``template`` :data:`DUPLICATE`, any JSON text)."""
    keys = ", ".join(json.dumps(k) for k in dict.fromkeys(exc.keys))
    return (template or MESSAGES["duplicate"]).format(name=name, key=json.dumps(exc.key),
                                                      keys=keys)

#: Older wordings that tests and docs hold for some files (pass them in ``messages``):
#: tomli's own text after the file's name, and the JSON position before the reason.
SYNTAX_TOML_AFTER = "{name}: TOML syntax error: {reason} (at line {line}, column {column})"
SYNTAX_JSON_AT_LINE = "{name}: JSON syntax error at line {line}, column {column}: {reason}"

_TOML_AT = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")


class DataFile(NamedTuple):
    """What :func:`read_data` read: the parsed table and where it came from."""
    data: Dict[str, Any]
    name: str       # the file's base name (messages name it)
    text: str       # the decoded text (for line numbers of later checks)
    fmt: str        # "toml" or "json"


def _toml_position(exc):
    """(reason, line, column) of a TOMLDecodeError; line/column None when not given.

    tomllib before 3.14 and tomli before 2.1 give the position only in the text,
    "Invalid value (at line 2, column 8)"; newer ones also as lineno/colno.
    """
    text = str(exc)
    m = _TOML_AT.search(text)
    if m:
        return text[:m.start()].strip(), int(m.group(1)), int(m.group(2))
    line, col = getattr(exc, "lineno", None), getattr(exc, "colno", None)
    return getattr(exc, "msg", text), line, col


def _type_name(v):
    return {list: "an array", str: "a string", bool: "a boolean", int: "a number",
            float: "a number", type(None): "null"}.get(type(v), type(v).__name__)


def read_data(path, what="file", messages=None) -> DataFile:
    """Read a ``.toml`` or ``.json`` file whose top level is a table.

    Parameters
    ----------
    path : str or os.PathLike
    what : str
        What the file is ("loading file", "jobs file"), for the unknown-type message.
    messages : dict, optional
        Wordings that replace entries of :data:`MESSAGES` (same fields).

    Returns
    -------
    DataFile
        ``(data, name, text, fmt)``.

    Raises
    ------
    TrihydroError
        One line naming the file: missing, unreadable, not UTF-8, unknown extension,
        syntax error (line and column), nested too deeply, top level not a table.
    """
    msg = dict(MESSAGES, **(messages or {}))
    path = os.fspath(path)
    name = os.path.basename(path)
    ext = os.path.splitext(path)[1].lower()
    fields = {"path": path, "name": name, "what": what, "ext": ext or "(no extension)"}

    def fail(key, **more):
        return TrihydroError(msg[key].format(**dict(fields, **more)))

    if not os.path.exists(path):
        raise fail("missing", reason=os.strerror(errno.ENOENT))
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise fail("unreadable", reason=exc.strerror or str(exc)) from None
    try:
        text = raw.decode("utf-8-sig")     # a byte-order mark (Windows editors) is no text
    except UnicodeDecodeError as exc:
        raise fail("utf8", reason=exc.reason) from None
    fmt = FORMATS.get(ext)
    if fmt is None:
        raise fail("type")
    kind = fmt.upper()
    try:
        data = toml.loads(text) if fmt == "toml" else json_loads(text)
    except RecursionError:
        raise fail("deep", kind=kind) from None
    except DuplicateKeyError as exc:
        raise TrihydroError(duplicate_message(name, exc)) from None
    except json.JSONDecodeError as exc:
        raise fail("syntax_json", kind=kind, line=exc.lineno, column=exc.colno,
                   reason=exc.msg) from None
    except toml.TOMLDecodeError as exc:
        reason, line, col = _toml_position(exc)
        if line is None:
            raise fail("syntax_nowhere", kind=kind, reason=reason) from None
        raise fail("syntax_toml", kind=kind, line=line, column=col, reason=reason) from None
    except ValueError as exc:        # an integer of more than 4300 digits (TOML has no hook)
        raise TrihydroError("%s: a number too long to read (%s): numbers must be finite"
                            % (name, str(exc).split(";")[0])) from None
    if not isinstance(data, dict):
        raise fail("top", top=_type_name(data))
    return DataFile(data, name, text, fmt)


def read_table(path, what="file", messages: Optional[dict] = None):
    """The parsed table of :func:`read_data` alone."""
    return read_data(path, what, messages).data


def check_table(d, where, known):
    """Raise unless ``d`` is a table (a dict) whose keys are all in ``known``.

    The messages: "WHERE must be a table" and 'WHERE: unknown key "k" (known: a, b)'.
    """
    if not isinstance(d, dict):
        raise TrihydroError("%s must be a table" % where)
    for k in d:
        if k not in known:
            raise TrihydroError('%s: unknown key "%s" (known: %s)' % (where, k, ", ".join(known)))
