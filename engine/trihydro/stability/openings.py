"""The deck edge and downflooding openings: points whose immersion limits a GZ curve.

A point P is immersed when its height above the waterplane, s = (P − p)·k, is negative.
The immersion angle between two computed heels is interpolated linearly in s. The deck
edge is found by :func:`deck_edge_points` (rule in its docstring) or given by the user.

Openings come from the model (:func:`model_downflooding`: a ``Downflooding`` layer of a
.3dm) or from a points file (:func:`read_points`).
"""
from __future__ import annotations

import csv
import io
import json
import os

import numpy as np

from ..datafile import check_table
from ..errors import TrihydroError


def deck_edge_points(body, stations=200, tol=0.05):
    """Deck-edge (sheer line) points of each hull component, shape (N, 3).

    Rule: hull components that touch (coincident faces facing each other, the body's
    ``touching_parts``) are one hull: the group's length is cut into ``stations`` equal
    bands along x. In each band, a component's vertices within ``tol`` × (the group's
    height) of the band's highest vertex are the deck there; its two outermost vertices
    (least and greatest y) are the deck edge at that station. A band whose highest vertex
    lies more than that below the highest of the bands within two stations of it holds no
    deck (only, say, points of a raked stem between two sheer samples) and is skipped. On
    a flat or gently cambered deck these are the two sheer points of the section; for a
    box, the four top corners. A deck whose camber or steps exceed ``tol`` of the depth
    needs a user-given deck edge.

    A vertex on the faces where two shells touch (:attr:`contact_patch`) is inside the
    body, not on a deck: it is never a deck-edge point, and a band whose highest vertex
    is such a point, higher than any other deck vertex of the band, holds no deck of
    that component (the top of a bottom part under its topside, the joint of two parts
    side by side). Splitting a hull into touching parts leaves its deck edge as it was.

    Returns
    -------
    points : ndarray, shape (N, 3)
    owner : ndarray of int, shape (N,)
        Index of the hull component (in ``body.hulls``) each point belongs to.
    """
    from ..geometry.contact import on_triangles, touch_groups

    hulls = body.hulls
    patch = getattr(body, "contact_patch", None)
    size = float(np.ptp(body.vertices, axis=0).max()) or 1.0
    pts, owner = [], []
    for group in touch_groups(len(hulls), getattr(body, "touching_parts", ())):
        gv = np.concatenate([hulls[i].vertices for i in group])
        x0, x1 = float(gv[:, 0].min()), float(gv[:, 0].max())
        height = float(np.ptp(gv[:, 2])) or 1.0
        span = (x1 - x0) or 1.0
        for i in group:
            sel = _deck_edge(hulls[i].vertices, x0, span, height, stations, tol, patch,
                             1e-9 * size, on_triangles)
            pts.append(hulls[i].vertices[sel])
            owner.append(np.full(len(sel), i))
    if not pts:
        return np.zeros((0, 3)), np.zeros(0, dtype=np.int64)
    order = np.argsort(np.concatenate(owner), kind="stable")
    return np.concatenate(pts)[order], np.concatenate(owner)[order]


def _deck_edge(v, x0, span, height, stations, tol, patch, eps, on_triangles):
    """Indices of one component's deck-edge vertices (see :func:`deck_edge_points`)."""
    band = np.clip(((v[:, 0] - x0) / span * stations).astype(np.int64), 0, stations - 1)
    top = np.full(stations, -np.inf)
    np.maximum.at(top, band, v[:, 2])
    # A band that no deck vertex falls in (a raked stem between two sheer samples)
    # would offer its stem points as "deck edge": keep only bands whose top is level
    # with the highest top within two bands on either side.
    pad = np.pad(top, 2, constant_values=-np.inf)
    env = np.max(np.stack([pad[k:k + stations] for k in range(5)]), axis=0)
    top[top < env - tol * height] = np.inf
    idx = np.nonzero(v[:, 2] >= top[band] - tol * height)[0]
    if patch is not None and len(idx):
        covered = on_triangles(v[idx], patch, eps)
        if covered.any():
            # A band whose highest deck vertex is covered by another shell holds none.
            free = np.full(stations, -np.inf)
            np.maximum.at(free, band[idx[~covered]], v[idx[~covered], 2])
            hid = np.full(stations, -np.inf)
            np.maximum.at(hid, band[idx[covered]], v[idx[covered], 2])
            idx = idx[~covered & (free[band[idx]] >= hid[band[idx]] - eps)]
    if not len(idx):
        return idx
    b = band[idx]
    y = v[idx, 1]
    # Outermost deck vertex per band: sort by (band, y), take the first and last.
    order = np.lexsort((y, b))
    bs = b[order]
    first = np.r_[True, bs[1:] != bs[:-1]]
    last = np.r_[bs[1:] != bs[:-1], True]
    return unique_sorted(np.concatenate([idx[order][first], idx[order][last]]))


def read_points(path):
    """Named points from a file: a list of ``(name, ndarray (3,))``.

    Formats (by extension):

    - ``.json``: ``[{"name": "vent", "x": 1, "y": 2, "z": 3}, ...]``, or items
      ``{"name": ..., "position": [x, y, z]}``, or ``[[x, y, z], ...]``, or
      ``{"vent": [x, y, z], ...}``, or any of these under a key ``"points"``;
    - ``.toml``: ``[[point]]`` tables with ``name`` and ``x, y, z`` or ``position``;
    - ``.csv`` / ``.txt``: rows ``name, x, y, z`` or ``x, y, z`` (a header row is skipped).

    Unnamed points are called ``P1, P2, ...``.
    """
    name = os.path.basename(str(path))
    if not os.path.exists(path):
        raise TrihydroError("%s: no such file" % path)
    ext = os.path.splitext(str(path))[1].lower()
    try:
        with open(path, "rb") as fh:
            raw = fh.read().decode("utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise TrihydroError("%s: cannot read the points file (%s)" % (name, exc))
    items = []
    if ext in (".csv", ".txt"):
        for n, row in enumerate(csv.reader(io.StringIO(raw)), 1):
            row = [c.strip() for c in row if c.strip() != ""]
            if not row or row[0].startswith("#"):
                continue
            try:
                nums = [float(c) for c in row[-3:]]
            except ValueError:
                if n == 1:
                    continue            # a header
                raise TrihydroError("%s: line %d: expected name,x,y,z or x,y,z" % (name, n))
            if len(row) not in (3, 4) or len(nums) != 3:
                raise TrihydroError("%s: line %d: expected name,x,y,z or x,y,z" % (name, n))
            items.append((row[0] if len(row) == 4 else None, nums))
    elif ext in (".json", ".toml"):
        try:
            if ext == ".json":
                data = json.loads(raw)
            else:
                from .criteria.files import toml as _toml
                data = _toml.loads(raw)
        except Exception as exc:          # syntax errors of either parser
            raise TrihydroError("%s: cannot parse the points file (%s)" % (name, exc))
        if isinstance(data, dict):
            for key in ("points", "point", "downflooding", "deck_edge"):
                if key in data:
                    others = sorted(set(data) - {key})
                    if others:
                        raise TrihydroError("%s: unknown key%s %s beside \"%s\""
                                            % (name, "s" * (len(others) > 1),
                                               ", ".join('"%s"' % k for k in others), key))
                    data = data[key]
                    break
        if isinstance(data, dict):
            data = [{"name": k, "position": v} for k, v in data.items()]
        if not isinstance(data, list):
            raise TrihydroError("%s: expected a list of points" % name)
        for n, it in enumerate(data, 1):
            if isinstance(it, dict):
                where = "%s: point %d%s" % (name, n, ' ("%s")' % it["name"] if "name" in it
                                            else "")
                check_table(it, where, ("name", "x", "y", "z", "position"))
                xyz = [k for k in ("x", "y", "z") if k in it]
                if "position" in it:
                    if xyz:
                        # Two places for one point: refused, not resolved by a guess.
                        raise TrihydroError("%s: gives both position and %s; give one"
                                            % (where, ", ".join(xyz)))
                    pos = it["position"]
                else:
                    pos = [it.get("x"), it.get("y"), it.get("z")]
                items.append((it.get("name"), pos))
            else:
                items.append((None, it))
    else:
        raise TrihydroError("%s: unknown points file type %r (use .json, .toml or .csv)"
                            % (name, ext))
    out = []
    for n, (nm, pos) in enumerate(items, 1):
        try:
            p = np.asarray(pos, dtype=float).reshape(3)
        except (TypeError, ValueError):
            raise TrihydroError("%s: point %d%s: expected three coordinates x, y, z (got %r)"
                                % (name, n, ' ("%s")' % nm if nm is not None else "", pos))
        if not np.all(np.isfinite(p)):
            raise TrihydroError("%s: point %d: coordinates must be finite" % (name, n))
        out.append((str(nm) if nm is not None else "P%d" % n, p))
    if not out:
        raise TrihydroError("%s: no points in the file" % name)
    return out


def check_points(body, points, what):
    """Refuse named points far outside the model (:func:`trihydro.stability.loads.far_outside`,
    the rule of every centre of gravity): an opening typed in mm, or in other axes, would
    give a θf (or a progressive flooding) that looks plausible.

    Parameters
    ----------
    body : Body
    points : list of (name, ndarray (3,))
    what : str
        "downflooding point", "opening", "deck-edge point".
    """
    from .loads import far_outside
    for name, p in points:
        msg = far_outside(body, p, '%s "%s"' % (what, name))
        if msg is not None:
            raise TrihydroError("%s: it cannot be on the model; check its units and axes"
                                % msg)


def model_downflooding(body):
    """The model's own downflooding points, ``[(name, ndarray (3,))]`` (m, body axes).

    The one rule for openings that come with the model: ``body.meta["downflooding"]``, a
    list of ``{"name", "point": [x, y, z]}`` (the .3dm loader fills it from the point
    objects on a ``Downflooding`` layer). ``gz``, ``criteria``, ``draw`` and the plugin's
    service all read it here.
    """
    out = []
    for i, p in enumerate((getattr(body, "meta", None) or {}).get("downflooding") or [], 1):
        try:
            xyz = np.asarray(p["point"], dtype=float).reshape(3)
        except (KeyError, TypeError, ValueError):
            raise TrihydroError("%s: downflooding point %d of the model must be {\"name\", "
                                "\"point\": [x, y, z]}" % (body.source or "model", i))
        out.append((str(p.get("name") or "point %d" % i), xyz))
    return out


def immersion_angle(heels, heights):
    """First heel ≥ 0 at which a point goes under water, interpolated.

    Parameters
    ----------
    heels : ndarray, shape (n,)
        Increasing heels (deg) starting at 0 (the positive branch).
    heights : ndarray, shape (n,) or (n, P)
        Signed heights s of the point(s) above the waterplane at each heel.

    Returns
    -------
    float or None
        φ_i + (φ_{i+1} − φ_i) s_i / (s_i − s_{i+1}) at the first interval where
        min over points of s goes from ≥ 0 to < 0; 0 if under water at the first heel;
        None if never under water in the range.
    """
    s = np.asarray(heights, dtype=float)
    if s.ndim == 2:
        if s.shape[1] == 0:
            return None
        s = s.min(axis=1)
    h = np.asarray(heels, dtype=float)
    if not len(h):
        return None
    if s[0] < 0:
        return float(h[0])
    down = np.nonzero((s[:-1] >= 0) & (s[1:] < 0))[0]
    if not len(down):
        return None
    i = int(down[0])
    return float(h[i] + (h[i + 1] - h[i]) * s[i] / (s[i] - s[i + 1]))


def unique_sorted(a):
    """Sorted distinct values of a 1-D array: ``np.unique`` without its first-call import
    of ``numpy.ma`` (10 ms of a command's start)."""
    a = np.sort(np.asarray(a).reshape(-1))
    return a[np.concatenate([[True], a[1:] != a[:-1]])] if len(a) else a
