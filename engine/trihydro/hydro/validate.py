"""Checks of raw model data (the JSON payload, user text) before it becomes a Component.

Each function takes what a file gave (lists, numbers, strings, None) and returns a clean
numpy array or float, or raises :class:`TrihydroError` naming ``where`` and the first bad
place (``vertices[12]``, ``faces[3][1]``) with what was found there.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import TrihydroError
from ..limits import MAX_COORDINATE  # noqa: F401 -- defined with the other budgets


def _show(x, width=60):
    s = repr(x)
    return s if len(s) <= width else s[:width - 3] + "..."


def _is_real(x):
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)


def _has_bool(rows):
    """Whether a list of rows holds a boolean: numpy takes ``true`` for 1 in an array
    of numbers (a vertex index, a coordinate), JSON means no number by it."""
    if not isinstance(rows, (list, tuple)):
        return False
    return any(x is True or x is False for r in rows if isinstance(r, (list, tuple))
               for x in r)


def _first_bad_row(rows, name, n, ok):
    """(message) of the first entry of ``rows`` that is not ``n`` values passing ``ok``."""
    if not isinstance(rows, (list, tuple, np.ndarray)):
        return "%s must be a list of [%s] rows, got %s" % (
            name, ", ".join("xyz" if n == 3 and name == "vertices" else "ijk"), _show(rows))
    for i, r in enumerate(rows):
        if not isinstance(r, (list, tuple, np.ndarray)) or len(r) != n:
            return "%s[%d] = %s: expected %d numbers" % (name, i, _show(r), n)
        for j, x in enumerate(r):
            why = ok(x)
            if why:
                return "%s[%d][%d] = %s: %s" % (name, i, j, _show(x), why)
    return None


def _coordinate_problem(x):
    if not _is_real(x):
        return "expected a number"
    try:
        f = float(x)
    except OverflowError:
        return "too large"
    if not math.isfinite(f):
        return "not finite"
    if abs(f) > MAX_COORDINATE:
        return "larger than %g: not a coordinate" % MAX_COORDINATE
    return None


def vertex_array(data, where):
    """``data`` as a float array of shape (N, 3), finite and within :data:`MAX_COORDINATE`.

    Raises
    ------
    TrihydroError
        ``where: vertices[i][j] = value: reason`` for the first bad entry.
    """
    try:
        # Strings would be parsed by dtype=float ("0" -> 0.0): numbers only, checked on
        # the array's dtype (no Python loop over a big mesh).
        a = np.asarray(data)
        if (a.dtype.kind not in "iuf" and not (
                a.dtype.kind == "O" and _first_bad_row(data, "vertices", 3,
                                                       _coordinate_problem) is None)) \
                or _has_bool(data):
            raise TypeError("not numbers")
        v = a.astype(float)
        ok = v.ndim == 2 and v.shape[1] == 3 and np.all(np.isfinite(v)) and (
            v.size == 0 or float(np.abs(v).max()) <= MAX_COORDINATE)
    except (ValueError, TypeError, OverflowError):
        ok = False
    if ok:
        return v
    why = _first_bad_row(data, "vertices", 3, _coordinate_problem)
    raise TrihydroError("%s: %s" % (where, why or "vertices must be N×3 numbers"))


def _index_problem(x):
    if isinstance(x, bool) or not isinstance(x, (int, np.integer, float, np.floating)):
        return "expected an integer vertex index"
    if isinstance(x, (float, np.floating)):
        if not (math.isfinite(x) and float(x).is_integer()):
            return "expected an integer vertex index"
    if abs(int(x)) >= 2 ** 63:
        return "too large for a vertex index"
    return None


def face_array(data, n_vertices, where):
    """``data`` as an int64 array of shape (T, 3) of indices into ``n_vertices`` vertices.

    Whole floats (``3.0``) are taken; strings, None, fractions, booleans, integers beyond
    64 bits and indices out of range are refused with their place.
    """
    f = None
    try:
        a = np.asarray(data)
        if a.ndim == 2 and a.shape[1] == 3 and a.dtype.kind in "iuf" and not _has_bool(data):
            if a.dtype.kind == "f":
                if np.all(np.isfinite(a)) and np.all(a == np.round(a)) and (
                        a.size == 0 or np.abs(a).max() < 2 ** 53):
                    f = a.astype(np.int64)
            else:
                f = a.astype(np.int64)
    except (ValueError, TypeError, OverflowError):
        f = None
    if f is None:
        why = _first_bad_row(data, "faces", 3, _index_problem)
        raise TrihydroError("%s: %s" % (where, why or "faces must be T×3 vertex indices"))
    if f.size and (f.min() < 0 or f.max() >= n_vertices):
        bad = np.nonzero((f < 0) | (f >= n_vertices))
        i, j = int(bad[0][0]), int(bad[1][0])
        raise TrihydroError("%s: faces[%d][%d] = %d: out of range 0..%d (there are %d "
                            "vertices)" % (where, i, j, int(f[i, j]), n_vertices - 1,
                                           n_vertices))
    return f


def density_value(value, where):
    """A tank's fluid density: a number of t/m³ or a fluid name; None stays None (the key
    left out). An explicit ``null`` in a file is refused by the caller."""
    from .tanks import fluid_density
    if value is None:
        return None
    if isinstance(value, str) or _is_real(value):
        if _is_real(value):
            try:
                float(value)
            except OverflowError:
                raise TrihydroError("%s: density %s: too large" % (where, _show(value)))
        return fluid_density(value, where + ": density")
    raise TrihydroError("%s: density %s: expected a number of t/m³ or a fluid name"
                        % (where, _show(value)))


def permeability_value(value, where):
    """A permeability 0 < mu <= 1."""
    if not _is_real(value):
        raise TrihydroError("%s: permeability %s: expected a number 0 < mu <= 1"
                            % (where, _show(value)))
    try:
        mu = float(value)
    except OverflowError:
        mu = math.inf
    if not (0.0 < mu <= 1.0):
        raise TrihydroError("%s: permeability %s: out of range (0, 1]" % (where, _show(value)))
    return mu
