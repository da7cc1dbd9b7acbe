"""Reading criteria and weather files (TOML or JSON) and small value checks."""
from __future__ import annotations

import math

from ...datafile import SYNTAX_JSON_AT_LINE, SYNTAX_TOML_AFTER, read_table
from ...datafile import toml  # noqa: F401 (stability/gz.py and criteria/__init__ read it)

_toml = toml

# The wordings tests/test_criteria.py holds for criteria and weather files.
_MESSAGES = {"missing": "{name}: cannot read the file ({reason})",
             "syntax_toml": SYNTAX_TOML_AFTER, "syntax_json": SYNTAX_JSON_AT_LINE}


def read_file(path):
    """The table of a criteria or weather file (``.toml`` or ``.json``)."""
    return read_table(path, "file", _MESSAGES)


def is_number(v):
    if not isinstance(v, (int, float)) or isinstance(v, bool):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:           # an integer of hundreds of digits
        return False


def type_name(v):
    if isinstance(v, (int, float)) and not isinstance(v, bool) and not is_number(v):
        return "%s (a number must be finite)" % (
            "an integer of %d digits" % len(str(abs(v))) if isinstance(v, int)
            and abs(v) < 10 ** 4000 else v)
    return {dict: "table", list: "list", str: "string", bool: "boolean"}.get(
        type(v), type(v).__name__)

