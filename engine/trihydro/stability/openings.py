"""The deck edge and downflooding openings: points whose immersion limits a GZ curve.

A point P is immersed when its height above the waterplane, s = (P − p)·k, is negative.
:func:`immersion_angle` interpolates it linearly in s between two computed heels; the GZ
curve then refines it on the curve itself. The deck edge is found by
:func:`deck_edge_points` (rule in its docstring) or given by the user.

Openings come from the model (:func:`model_downflooding`: a ``Downflooding`` layer of a
.3dm) or from a points file (:func:`read_points`).
"""
from __future__ import annotations

import csv
import io
import json
import math
import os

import numpy as np

from ..datafile import check_table
from ..errors import TrihydroError, note


def deck_edge_points(body, stations=200, slope=45.0, plane=None):
    """Deck-edge (sheer line) points of each hull component, shape (N, 3).

    Rule: the deck edge is where the side shell meets the weather deck: at each station,
    the outboard-most point of the deck. The *deck* is the faces that face up, within
    ``slope`` degrees of horizontal (camber, sheer, a rounded gunwale to its 45° point; a
    side, flared or with tumblehome, is steeper); in a band of a component that has none
    (an open boat), the top rim of its open edges stands for it. Hull components that
    touch (coincident faces facing each other, the body's ``touching_parts``) are one
    hull: the group's length is cut into ``stations`` equal bands along x. In each band,
    a component's deck vertex of least y and the one of greatest y (the higher of equally
    outboard ones) are its deck edge there, unless the group's deck reaches further
    outboard at that x (the section, at the vertex's x, of the deck faces that cross
    it). So a deckhouse, a trunk or a coaming on the deck (inboard) is not the deck edge,
    nor is a vertex of a finely meshed topside below the deck (it is on no deck face):
    the sheer is the same however the hull is meshed. A box gives its four top corners.

    A vertex on the faces where two shells touch (:attr:`contact_patch`) is inside the
    body, not on a deck: it is never a deck-edge point (the top of a bottom part under
    its topside, the joint of two parts side by side, the deck under a deckhouse), and a
    deck face wholly on them reaches no further outboard. Splitting a hull into touching
    parts leaves its deck edge as it was.

    Given the waterplane ``plane`` (upright), the deck is only what is dry: a vertex under
    water is no deck, nor a face wholly under water, so the dry deck above the tops of
    pontoons (outboard of it, under water) is the deck edge.

    Returns
    -------
    points : ndarray, shape (N, 3)
    owner : ndarray of int, shape (N,)
        Index of the hull component (in ``body.hulls``) each point belongs to.
    """
    # The search reads every face (their normals, the deck sections): made once a body,
    # waterplane and rule, not once a GZ curve (a limiting-KG search draws dozens).
    key = (stations, slope, None if plane is None else
           (tuple(np.asarray(plane.point, float)), tuple(np.asarray(plane.normal, float))))
    memo = getattr(body, "_deck_edges", None)
    if memo is None:
        memo = {}
        try:
            body._deck_edges = memo
        except AttributeError:          # a view of a body (damage's): not kept
            pass
    if key not in memo:
        memo[key] = _deck_edge_points(body, stations, slope, plane)
    pts, owner = memo[key]
    return pts.copy(), owner.copy()


def _deck_edge_points(body, stations, slope, plane):
    """:func:`deck_edge_points`, computed."""
    from ..geometry.contact import on_triangles, touch_groups

    hulls = body.hulls
    patch = getattr(body, "contact_patch", None)
    eps = 1e-9 * (float(np.ptp(body.vertices, axis=0).max()) or 1.0)
    cos_max = math.cos(math.radians(slope))
    pts, owner = [], []
    for group in touch_groups(len(hulls), getattr(body, "touching_parts", ())):
        gv = np.concatenate([hulls[i].vertices for i in group])
        x0, x1 = float(gv[:, 0].min()), float(gv[:, 0].max())
        span = (x1 - x0) or 1.0
        found = [_deck_edge(hulls[i], x0, span, stations, cos_max, patch, eps,
                            on_triangles, plane) for i in group]
        tris = np.concatenate([t for _, t in found])
        for i, (sel, _) in zip(group, found):
            p = hulls[i].vertices[sel]
            p = p[_outermost(p, tris, eps)]
            pts.append(p)
            owner.append(np.full(len(p), i))
    if not pts:
        return np.zeros((0, 3)), np.zeros(0, dtype=np.int64)
    order = np.argsort(np.concatenate(owner), kind="stable")
    return np.concatenate(pts)[order], np.concatenate(owner)[order]


def _deck_edge(comp, x0, span, stations, cos_max, patch, eps, on_triangles, plane):
    """One component's deck-edge vertex candidates and its deck triangles (K, 3, 3)
    (see :func:`deck_edge_points`)."""
    v, f = comp.vertices, np.asarray(comp.faces, dtype=np.int64).reshape(-1, 3)
    band = np.clip(((v[:, 0] - x0) / span * stations).astype(np.int64), 0, stations - 1)
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    up = (n[:, 2] > 0) & (n[:, 2] >= cos_max * np.linalg.norm(n, axis=1))
    deck = unique_sorted(f[up])
    covered = np.zeros(len(v), dtype=bool)
    if patch is not None and len(deck):
        covered[deck] = on_triangles(v[deck], patch, eps)
    if plane is not None:
        covered |= plane.heights(v) < 0
    tris = v[f[up][~covered[f[up]].all(axis=1)]]
    rim = getattr(comp, "open_edges", None)
    if rim is not None and len(rim):
        # An open rim stands for the deck only in the bands where there is none.
        rim = unique_sorted(np.asarray(rim, dtype=np.int64))
        rim = rim[~np.isin(band[rim], band[deck])]
        if len(rim) and patch is not None:
            covered[rim] = on_triangles(v[rim], patch, eps)
        deck = unique_sorted(np.concatenate([deck, rim]))
    deck = deck[~covered[deck]]
    if not len(deck):
        return deck, tris
    b, y, z = band[deck], v[deck, 1], v[deck, 2]
    out = []
    for s in (1.0, -1.0):
        # The outermost (least s·y) per band, the highest of those within eps of it.
        edge = np.full(stations, np.inf)
        np.minimum.at(edge, b, s * y)
        ok = np.nonzero(s * y <= edge[b] + eps)[0]
        order = ok[np.lexsort((z[ok], b[ok]))]
        last = np.r_[b[order][1:] != b[order][:-1], True]
        out.append(deck[order[last]])
    return unique_sorted(np.concatenate(out)), tris


def _outermost(p, tris, eps, chunk=2_000_000):
    """Which points p (K, 3) no deck triangle reaches beyond (further from y = 0 on the
    point's side) in the section x = p's x."""
    from ..geometry.topology import _ranges

    keep = np.ones(len(p), dtype=bool)
    if not len(p) or not len(tris):
        return keep
    lo, hi = tris[:, :, 0].min(axis=1), tris[:, :, 0].max(axis=1)
    order = np.argsort(lo, kind="stable")
    lo, hi, tris = lo[order], hi[order], tris[order]
    reach = np.maximum.accumulate(hi)
    stop = np.searchsorted(lo, p[:, 0] + eps, side="right")
    start = np.searchsorted(reach, p[:, 0] - eps, side="left")
    n = np.maximum(stop - start, 0)
    step = max(1, chunk // max(1, int(n.max())))
    for k0 in range(0, len(p), step):
        k1 = min(len(p), k0 + step)
        ip = np.repeat(np.arange(k0, k1), n[k0:k1])
        if not len(ip):
            continue
        jt = _ranges(start[k0:k1], start[k0:k1] + n[k0:k1])
        x, s = p[ip, 0], np.where(p[ip, 1] < 0, -1.0, 1.0)
        t = tris[jt]
        far = np.full(len(ip), -np.inf)
        for a, c in ((0, 1), (1, 2), (2, 0)):
            xa, xc = t[:, a, 0], t[:, c, 0]
            ya, yc = t[:, a, 1], t[:, c, 1]
            dx = xc - xa
            with np.errstate(divide="ignore", invalid="ignore"):
                u = np.where(dx != 0, (x - xa) / dx, np.nan)
            cross = (u >= 0) & (u <= 1)
            far = np.maximum(far, np.where(cross, s * (ya + u * (yc - ya)), -np.inf))
            # An edge lying in the section: both its ends.
            flat = (dx == 0) & (np.abs(xa - x) <= eps)
            far = np.maximum(far, np.where(flat, np.maximum(s * ya, s * yc), -np.inf))
        beyond = far > s * p[ip, 1] + eps
        np.logical_and.at(keep, ip, ~beyond)
    return keep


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
    places = []                         # where each item is, for the messages
    if ext in (".csv", ".txt"):
        first = True
        for n, row in enumerate(csv.reader(io.StringIO(raw)), 1):
            row = [c.strip() for c in row if c.strip() != ""]
            if not row or row[0].startswith("#"):
                continue
            # A header is the first row with no number in it ("name,x,y,z"): a malformed
            # point ("vent,60,-4") is an error, never skipped as a header.
            if first and not any(_is_number(c) for c in row):
                first = False
                continue
            first = False
            try:
                nums = [float(c) for c in row[-3:]]
            except ValueError:
                raise TrihydroError("%s: line %d: expected name,x,y,z or x,y,z" % (name, n))
            if len(row) not in (3, 4) or len(nums) != 3:
                raise TrihydroError("%s: line %d: expected name,x,y,z or x,y,z" % (name, n))
            items.append((row[0] if len(row) == 4 else None, nums))
            places.append("line %d" % n)
    elif ext in (".json", ".toml"):
        from ..datafile import DuplicateKeyError, duplicate_message, json_loads
        try:
            if ext == ".json":
                data = json_loads(raw)
            else:
                from .criteria.files import toml as _toml
                data = _toml.loads(raw)
        except DuplicateKeyError as exc:   # {"vent": ..., "vent": ...} kept the last
            raise TrihydroError(duplicate_message(name, exc))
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
            places.append("point %d" % n)
    else:
        raise TrihydroError("%s: unknown points file type %r (use .json, .toml or .csv)"
                            % (name, ext))
    out = []
    seen = {}
    for n, (nm, pos) in enumerate(items, 1):
        try:
            # A boolean or a text is no coordinate (numpy reads true as 1, "6" as 6).
            if not isinstance(pos, (list, tuple)) or not all(_is_coordinate(c) for c in pos):
                raise TypeError(pos)
            p = np.asarray(pos, dtype=float).reshape(3)
        except (TypeError, ValueError):
            raise TrihydroError("%s: point %d%s: expected three coordinates x, y, z (got %r)"
                                % (name, n, ' ("%s")' % nm if nm is not None else "", pos))
        if not np.all(np.isfinite(p)):
            raise TrihydroError("%s: point %d: coordinates must be finite" % (name, n))
        label = str(nm) if nm is not None else "P%d" % n
        if label in seen:
            raise TrihydroError('%s: %s and %s are both named "%s"; each point needs its own '
                                "name" % (name, seen[label], places[n - 1], label))
        seen[label] = places[n - 1]
        out.append((label, p))
    if not out:
        raise TrihydroError("%s: no points in the file" % name)
    return out


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def _is_coordinate(v):
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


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


def dry_deck_edge(body, plane, notes=None):
    """The deck edge a GZ curve judges θd by, shape (N, 3): :func:`deck_edge_points`
    less the points under water at the upright ``plane`` (the tops of pontoons, a deck
    already awash), the dry deck above them standing for them (``plane=`` there); a note
    into ``notes`` (if given) says which components' points were left out."""
    pts, owner = deck_edge_points(body)
    wet = plane.heights(pts) < 0
    if not wet.any():
        return pts
    if notes is not None:
        names = [body.hulls[i].name for i in unique_sorted(owner[wet])]
        note(notes, "deck edge: %d of %d points (of component(s) %s) are under water at "
             "0 deg (a pontoon, or a deck already awash) and are left out of the "
             "deck-edge immersion angle" % (int(wet.sum()), len(pts),
                                            ", ".join('"%s"' % n for n in names)))
    # The dry deck stands for them (above a pontoon's top, the columns' or the deck
    # box's sheer, outboard or not).
    pts = deck_edge_points(body, plane=plane)[0]
    return pts[plane.heights(pts) >= 0]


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
