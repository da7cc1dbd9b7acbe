"""Damage cases: which spaces flood, read from TOML/JSON, or generated from the model.

A cases file::

    [defaults]                    # optional
    cargo = "full"                # cargo state of cargo spaces: full | partial | empty

    [[case]]
    name = "1P"
    compartments = ["WB1P", "FO2P"]
    permeability = {WB1P = 0.6}   # optional overrides: a number, or a space name
    cross_flooding = [["WB1P", "WB1S"]]   # optional: these flood together (final stage)

    [[cross_flooding]]            # optional, for every case
    compartments = ["WB2P", "WB2S"]

    [[opening]]                   # optional: openings to progressive flooding
    name = "vent WB1P"
    point = [52.0, 6.5, 9.0]
    progressive = true            # default true (false: weathertight, reported only)

    [heeling]                     # optional: passenger ships' heeling moments
    passengers = 400              # (:mod:`trihydro.damage.heeling`)

The generator (:func:`generate`) lists every set of up to N adjacent compartments
(connected in the adjacency graph of shared faces) and, with an extent box, the spaces that
a box of that length, penetration and height swept along the hull reaches.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from ..datafile import check_table, read_data
from ..errors import TrihydroError
from ..geometry.clip import clip_below
from ..limits import check_count
from .model import CARGO_STATES, adjacency, check_permeability, spaces, _key, spaces_of


@dataclass
class Opening:
    """A point through which water would enter further spaces (m, body axes)."""

    name: str
    point: np.ndarray
    progressive: bool = True

    def as_dict(self):
        return {"name": self.name, "point": [float(x) for x in self.point],
                "progressive": self.progressive}


@dataclass
class DamageCase:
    """One damage case: the spaces it floods and its options.

    ``permeability`` maps a compartment name to a number or a space name (overrides);
    ``cross_flooding`` lists groups of compartments that flood together at the final
    stage; ``cargo`` the cargo state of cargo spaces (None: the compartment's own, else
    full).
    """

    name: str
    compartments: list
    permeability: dict = field(default_factory=dict)
    cross_flooding: list = field(default_factory=list)
    cargo: str = None
    source: str = "case"

    def as_dict(self):
        d = {"name": self.name, "compartments": list(self.compartments)}
        if self.permeability:
            d["permeability"] = dict(self.permeability)
        if self.cross_flooding:
            d["cross_flooding"] = [list(g) for g in self.cross_flooding]
        if self.cargo:
            d["cargo"] = self.cargo
        return d

    @classmethod
    def from_dict(cls, d, where="case"):
        return _case(d, where, [], None)

    def check(self, body):
        """Raise unless every compartment named exists in ``body`` (listing the known)."""
        known = [c.name for c in spaces_of(body)]
        _names(list(self.compartments),
               '%s: case "%s": compartments' % (self.source, self.name))
        for g in self.cross_flooding:
            _names(list(g), '%s: case "%s": cross_flooding' % (self.source, self.name))
        names = list(self.compartments) + list(self.permeability)
        names += [n for g in self.cross_flooding for n in g]
        bad = [n for n in names if n not in known]
        if bad:
            have = ", ".join('"%s"' % n for n in known) if known else (
                "none (no component has the role compartment or tank)")
            raise TrihydroError('%s: case "%s": unknown compartment(s) %s; the model %s has %s'
                                % (self.source, self.name, ", ".join('"%s"' % n for n in bad),
                                   body.source or "", have))
        # An override of a space the case never floods does nothing: a typo in compartments.
        flooded = list(self.compartments)
        for g in self.cross_flooding:
            if any(n in flooded for n in g):
                flooded += [n for n in g if n not in flooded]
        flooded += [c.name for c in spaces_of(body) if c.extra.get("open_to_sea")]
        idle = [n for n in self.permeability if n not in flooded]
        if idle:
            raise TrihydroError('%s: case "%s": permeability of %s: the case does not flood '
                                "it (its compartments: %s)"
                                % (self.source, self.name, ", ".join('"%s"' % n for n in idle),
                                   ", ".join('"%s"' % n for n in self.compartments)))


@dataclass
class CaseFile:
    """A read cases file: the cases, openings and defaults."""

    cases: list
    openings: list = field(default_factory=list)
    source: str = "cases"
    heeling: dict = None


def _kind(v):
    """What a value of the wrong type is, for the messages."""
    return {list: "a list", str: "a string", bool: "a boolean", int: "a number",
            float: "a number", dict: "a table", type(None): "null"}.get(type(v), "a value")


def _names(v, where):
    """A non-empty list of distinct compartment names (a string is refused: it is not a
    list, and iterating it would give its letters)."""
    if not (isinstance(v, list) and v and all(isinstance(x, str) and x for x in v)):
        raise TrihydroError("%s must be a non-empty list of compartment names%s"
                            % (where, "" if isinstance(v, list) else ", not %s (write [%s])"
                               % (_kind(v), json.dumps(v) if isinstance(v, str) else "...")))
    dup = sorted({x for x in v if v.count(x) > 1}, key=v.index)
    if dup:
        raise TrihydroError("%s: %s listed twice (a space floods once)"
                            % (where, ", ".join('"%s"' % x for x in dup)))
    return list(v)


def _group(v, where):
    """One cross-flooding group: at least two distinct compartments."""
    g = _names(v, where)
    if len(g) < 2:
        raise TrihydroError('%s: the group ["%s"] has one compartment; a cross-flooding group '
                            "names the spaces that flood together (two or more)"
                            % (where, g[0]))
    return g


def _table(v, where, default):
    """A table or, when the key is absent (None), ``default``."""
    if v is None:
        return default
    if not isinstance(v, dict):
        raise TrihydroError("%s must be a table, not %s" % (where, _kind(v)))
    return v


def _array(v, where, what):
    """A list (an absent key, None, is empty)."""
    if v is None:
        return []
    if not isinstance(v, list):
        raise TrihydroError("%s must be %s, not %s" % (where, what, _kind(v)))
    return v


def _cross_groups(v, where):
    """A case's ``cross_flooding``: a list of groups, each a list of names."""
    v = _array(v, where, 'a list of groups of compartment names, e.g. [["WB1P", "WB1S"]]')
    if v and all(isinstance(x, str) for x in v):
        raise TrihydroError('%s must be a list of groups: write one group as [%s] (a flat '
                            "list of names is ambiguous)"
                            % (where, json.dumps(v)))
    return [_group(g, "%s: group %d" % (where, i)) for i, g in enumerate(v, 1)]


def _case(d, where, groups, cargo):
    if not isinstance(d, dict):
        raise TrihydroError("%s: must be a table" % where)
    check_table(d, where, ("name", "compartments", "permeability", "cross_flooding", "cargo"))
    if "compartments" not in d:
        raise TrihydroError('%s: missing key "compartments"' % where)
    name = d.get("name")
    if name is not None and not isinstance(name, str):
        raise TrihydroError('%s: "name" must be a string, not %s' % (where, _kind(name)))
    comps = _names(d["compartments"], '%s: "compartments"'
                   % ('%s ("%s")' % (where, name) if name else where))
    name = name or "+".join(comps)
    where = '%s ("%s")' % (where, name)
    perm = d.get("permeability")
    if perm is not None and not isinstance(perm, dict):
        raise TrihydroError('%s: "permeability" must be a table {name = value}' % where)
    out = {}
    for k, v in (perm or {}).items():
        w = '%s: permeability of "%s"' % (where, k)
        if isinstance(v, str):
            if _key(v) not in spaces():
                raise TrihydroError("%s: unknown space %r (known: %s)"
                                    % (w, v, ", ".join(sorted(spaces()))))
            out[k] = v
        else:
            if isinstance(v, bool):
                raise TrihydroError("%s: %r is not a number" % (w, v))
            out[k] = check_permeability(v, w)
    cf = _cross_groups(d.get("cross_flooding"), '%s: "cross_flooding"' % where)
    c = d.get("cargo", cargo)
    if c is not None and (not isinstance(c, str) or c not in CARGO_STATES):
        raise TrihydroError('%s: cargo = %r (use %s)' % (where, c, ", ".join(CARGO_STATES)))
    return DamageCase(name, comps, out, cf + [list(g) for g in groups], c)


def parse_cases(data, source="cases"):
    """Validate a parsed cases mapping: a :class:`CaseFile`."""
    if not isinstance(data, dict):
        raise TrihydroError("%s: the top level must be a table" % source)
    for k in data:
        if k not in ("defaults", "case", "cross_flooding", "opening", "meta", "heeling"):
            raise TrihydroError('%s: unknown top-level key "%s" (known: defaults, case, '
                                'cross_flooding, opening, heeling, meta)' % (source, k))
    defaults = _table(data.get("defaults"), "%s: [defaults]" % source, {})
    for k in defaults:
        if k != "cargo":
            raise TrihydroError('%s: [defaults]: unknown key "%s" (known: cargo; a case\'s '
                                "permeability goes in its [[case]])" % (source, k))
    cargo = defaults.get("cargo")
    if cargo is not None and (not isinstance(cargo, str) or cargo not in CARGO_STATES):
        raise TrihydroError("%s: [defaults] cargo = %r (use %s)"
                            % (source, cargo, ", ".join(CARGO_STATES)))
    groups = []
    for i, g in enumerate(_array(data.get("cross_flooding"), "%s: cross_flooding" % source,
                                 "[[cross_flooding]] tables"), 1):
        w = "%s: [[cross_flooding]] #%d" % (source, i)
        if not isinstance(g, dict) or "compartments" not in g:
            raise TrihydroError('%s: needs "compartments"' % w)
        check_table(g, w, ("compartments",))
        groups.append(_group(g["compartments"], '%s: "compartments"' % w))
    raw = data.get("case")
    if not isinstance(raw, list) or not raw:
        raise TrihydroError("%s: no [[case]] entries" % source)
    cases = [_case(d, "%s: [[case]] #%d" % (source, i), groups, cargo)
             for i, d in enumerate(raw, 1)]
    seen = set()
    for c in cases:
        c.source = source
        if c.name in seen:
            raise TrihydroError('%s: two cases are named "%s"' % (source, c.name))
        seen.add(c.name)
    openings = []
    names = set()
    for i, o in enumerate(_array(data.get("opening"), "%s: opening" % source,
                                 "[[opening]] tables"), 1):
        w = "%s: [[opening]] #%d" % (source, i)
        if not isinstance(o, dict) or "point" not in o:
            raise TrihydroError('%s: needs "point" = [x, y, z] (m)' % w)
        check_table(o, w, ("name", "point", "progressive"))
        pt = o["point"]
        if not (isinstance(pt, list) and len(pt) == 3 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) for x in pt)):
            raise TrihydroError("%s: point must be three numbers (m)" % w)
        try:
            p = np.asarray(pt, float)
        except OverflowError:            # an integer of hundreds of digits
            p = np.full(3, np.inf)
        if not np.all(np.isfinite(p)):
            raise TrihydroError("%s: point must be finite" % w)
        name = o.get("name")
        if name is not None and not isinstance(name, str):
            raise TrihydroError('%s: "name" must be a string, not %s' % (w, _kind(name)))
        name = name or "opening %d" % i
        if name in names:
            raise TrihydroError('%s: two openings are named "%s"' % (source, name))
        names.add(name)
        prog = o.get("progressive", True)
        if not isinstance(prog, bool):
            raise TrihydroError('%s ("%s"): "progressive" must be true or false, not %r'
                                % (w, name, prog))
        openings.append(Opening(name, p, prog))
    from .heeling import parse_heeling
    heeling = parse_heeling(data.get("heeling"), "%s: [heeling]" % source)
    return CaseFile(cases, openings, source, heeling)


def read_cases(path):
    """Read a cases file (``.toml`` or ``.json``): a :class:`CaseFile`."""
    data, name = read_data(path, "cases file")[:2]
    return parse_cases(data, name)


# ---------------------------------------------------------------------------------------
# The generator

def _side(comp, tol):
    y = comp.vertices[:, 1]
    if y.min() >= -tol:
        return "port"
    if y.max() <= tol:
        return "starboard"
    return "centre"


def connected_sets(adj, n, limit=None):
    """Every connected set of 1..n nodes of a graph ``{node: set(nodes)}``, as sorted
    tuples in the graph's order, smallest first; more than ``limit`` sets (default
    :data:`trihydro.limits.MAX_POINTS`, ``--max-points``) are an error."""
    order = {k: i for i, k in enumerate(adj)}
    found = set()
    frontier = {(k,) for k in adj}
    found |= frontier
    for _ in range(n - 1):
        if not frontier:                # no larger connected set
            break
        nxt = set()
        for s in frontier:
            for a in s:
                for b in adj[a]:
                    if b not in s:
                        nxt.add(tuple(sorted(s + (b,), key=order.get)))
        nxt -= found
        found |= nxt
        frontier = nxt
        # A dense graph has exponentially many sets: the points budget bounds them.
        check_count(len(found), "damage-cases: connected sets of compartments", limit)
    return sorted(found, key=lambda s: (len(s), [order[x] for x in s]))


def generate(body, adjacent=1, side="both", extent=None, step=None, limit=None):
    """Damage cases for a model: adjacent sets, or what a swept extent box reaches.

    Parameters
    ----------
    body : Body
    adjacent : int
        Largest number of adjacent compartments in a case (sets connected by shared faces).
    side : {"both", "port", "starboard"}
        Damage from one side only leaves out sets with a compartment wholly on the other.
    extent : (L, B, H), optional
        A box of length L, penetration B inward from the side shell and height H above the
        baseline, swept along the hull: every distinct set of spaces whose closed solids
        the damage box cuts with a positive volume (:func:`reaches`, exact on the meshes)
        is a case (instead of the adjacent sets).
    limit : int, optional
        The most adjacent sets (default :data:`trihydro.limits.MAX_POINTS`): a dense
        adjacency graph has exponentially many.

    Returns
    -------
    list of DamageCase
    """
    if side not in ("both", "port", "starboard"):
        raise TrihydroError("damage-cases: side must be both, port or starboard (got %r)" % side)
    comps = spaces_of(body)
    if not comps:
        raise TrihydroError("%s: no compartments or tanks to damage" % (body.source or "model"))
    tol = 1e-6 * float(np.max(body.hi - body.lo))
    sides = {c.name: _side(c, tol) for c in comps}
    ok = {"both": ("port", "starboard", "centre"), "port": ("port", "centre"),
          "starboard": ("starboard", "centre")}[side]
    if extent is None:
        n = int(adjacent)
        if n < 1:
            raise TrihydroError("damage-cases: --adjacent must be at least 1 (got %r)" % adjacent)
        # No set holds more compartments than the model has: the loop stops there.
        n = min(n, len(comps))
        adj = adjacency(body)
        sets = [s for s in connected_sets(adj, n, limit) if all(sides[x] in ok for x in s)]
    else:
        L, B, H = (float(v) for v in extent)
        if not (L > 0 and B > 0 and H > 0 and all(math.isfinite(v) for v in (L, B, H))):
            raise TrihydroError("damage-cases: the extent L,B,H must be positive (got %s)"
                                % (extent,))
        sets = _swept(body, comps, (L, B, H), side, tol)
    out = []
    for s in sets:
        out.append(DamageCase("+".join(s), list(s), source="generated"))
    return out


def reaches(tris, lo, hi, tol):
    """Whether the box [lo, hi] cuts the closed solid bounded by ``tris`` with a positive
    volume (exactly, on the mesh; not by the solid's bounding box).

    The open box (shrunk by ``tol`` on every side, so that faces coplanar with the box's
    and contacts along a line or a point do not count) meets the solid's interior if and
    only if a part of the solid's surface with a positive area lies in it (the solid is on
    one side of that part) or, with no surface in it, the box lies inside the solid (its
    centre has winding number 1). The surface part is the triangles clipped successively
    by the box's six planes.

    Parameters
    ----------
    tris : ndarray, shape (T, 3, 3)
        The closed mesh's triangles.
    lo, hi : ndarray, shape (3,)
        The box's corners.
    tol : float
        Length tolerance (m).
    """
    from ..geometry.topology import winding_numbers
    a = np.asarray(lo, float) + tol
    b = np.asarray(hi, float) - tol
    if np.any(b <= a):
        return False
    t = np.asarray(tris, float)
    # Triangles wholly outside a face's plane first (cheap), then the exact clips.
    keep = np.all(t.max(axis=1) > a, axis=1) & np.all(t.min(axis=1) < b, axis=1)
    t = _clip_window(t[keep], (0, 1, 2), a, b)
    if len(t):
        area = 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
        if area.sum() > tol * tol:
            return True
    centre = 0.5 * (a + b)[None, :]
    return bool(abs(winding_numbers(centre, np.asarray(tris, float))[0] - 1.0) < 0.5)


def _clip_window(t, axes, a, b):
    """Triangles ``t`` (T, 3, 3) clipped to a_i <= x_ax <= b_i for each listed axis."""
    for ax, lo, hi in zip(axes, a, b):
        if not len(t):
            break
        t = clip_below(t, t[..., ax] - hi)[0]
        if len(t):
            t = clip_below(t, lo - t[..., ax])[0]
    return t


def _swept(body, comps, extent, side, tol):
    L, B, H = extent
    boxes = [(c.vertices.min(0), c.vertices.max(0)) for c in comps]
    tris = [c.vertices[c.faces] for c in comps]
    order = {c.name: i for i, c in enumerate(comps)}
    x0, x1 = float(body.lo[0]), float(body.hi[0])
    zlo, zhi = float(body.lo[2]), float(body.lo[2]) + H
    found = []
    seen = set()
    for sd in (("port", "starboard") if side == "both" else (side,)):
        if sd == "port":
            ylo, yhi = float(body.hi[1]) - B, float(body.hi[1])
        else:
            ylo, yhi = float(body.lo[1]), float(body.lo[1]) + B
        # The set a box reaches changes only where one of its ends passes the x-extent of
        # a piece of a solid within the box's (y, z) window, which is at a vertex of the
        # solid's surface clipped to that window: those stations, and the placements
        # between them, are all the box need try.
        events = {x0, max(x0, x1 - L)}
        for t in tris:
            w = _clip_window(t, (1, 2), (ylo + tol, zlo + tol), (yhi - tol, zhi - tol))
            for x in np.unique(w[..., 0]) if len(w) else ():
                events.update((float(x), float(x) - L))
        ev = sorted({min(max(x, x0), max(x0, x1 - L)) for x in events})
        starts = sorted(set(ev) | {0.5 * (p + q) for p, q in zip(ev, ev[1:])})
        for s in starts:
            box = (np.array([s, ylo, zlo]), np.array([s + L, yhi, zhi]))
            # The bounding boxes first (cheap), then the exact test on the mesh.
            hit = tuple(sorted((c.name for c, (lo, hi), t in zip(comps, boxes, tris)
                                if np.all(np.minimum(hi, box[1]) - np.maximum(lo, box[0]) > tol)
                                and reaches(t, box[0], box[1], tol)), key=order.get))
            if hit and hit not in seen:
                seen.add(hit)
                found.append(hit)
    return sorted(found, key=lambda t: (min(boxes[order[n]][0][0] for n in t), len(t), t))


def cases_to_toml(cases, openings=()):
    """A cases file's text for a list of :class:`DamageCase`."""
    lines = ["# Damage cases (trihydro damage-cases); format: docs/damage.md", ""]
    for c in cases:
        lines.append("[[case]]")
        lines.append("name = %s" % json.dumps(c.name))
        lines.append("compartments = [%s]" % ", ".join(json.dumps(n) for n in c.compartments))
        if c.permeability:
            lines.append("permeability = {%s}" % ", ".join(
                "%s = %s" % (json.dumps(k), json.dumps(v)) for k, v in c.permeability.items()))
        lines.append("")
    for o in openings:
        lines.append("[[opening]]")
        lines.append("name = %s" % json.dumps(o.name))
        lines.append("point = [%s]" % ", ".join("%.6g" % x for x in o.point))
        lines.append("progressive = %s" % ("true" if o.progressive else "false"))
        lines.append("")
    return "\n".join(lines)
