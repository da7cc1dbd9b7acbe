"""Compartments, their permeabilities, their checks and the damaged body.

A *compartment* is a closed triangle mesh with the role ``compartment`` (a hold, a void, an
engine room); a *tank* is one too. Both can be named in a damage case. When a case floods
them, the damaged body is the hulls less the flooded spaces, each scaled by its
permeability μ: a :class:`~trihydro.hydro.body.Solid` with a signed weight per part,

    ∫_wet f = ∫_wet,hulls f − Σ_c μ_c ∫_wet,c f,

so every quantity of the kernel (V, B, the waterplane's area, centroid and second moments)
is exact for the damaged body (the spaces are ``weighted_parts`` of the intact body, whose
tree and prefix sums are shared), because a compartment's wet part is the same clip as the
hull's (lost buoyancy, MSC.1/Circ.1461 §6).

Checks (:func:`check_compartments`): every compartment is closed; no two overlap (an edge of
one properly crosses a face of the other, or a point just inside one lies inside the
other, by the generalised winding number); a compartment outside the hulls' box is noted.
Adjacency (:func:`adjacency`): two compartments are adjacent where they share a face area
(coplanar, opposite triangles whose overlap has a positive area); contact along a line or
at a point does not count.
"""
from __future__ import annotations

import math
import os
import weakref

import numpy as np

from ..datafile import read_data
from ..errors import TrihydroError, note
from ..geometry.topology import winding_numbers  # noqa: F401 (also for the benchmark)
from ..hydro.body import Body, Solid

#: The bundled table of spaces and their permeabilities.
SPACES_FILE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                           "data", "spaces.toml")
CARGO_STATES = ("full", "partial", "empty")
#: Permeability of a compartment that names neither a permeability nor a space.
DEFAULT_PERMEABILITY = 0.95

_SPACES = {}


def spaces(path=None):
    """The table of spaces: ``{name: {"full", "partial", "empty"} or {"worse_of": [..]}}``.

    Each entry has a ``reference``. A space with one permeability has the same value at
    every cargo state. Read once from ``data/spaces.toml`` (or ``path``).
    """
    path = path or SPACES_FILE
    if path in _SPACES:
        return _SPACES[path]
    data, name = read_data(path, "spaces file")[:2]
    out = {}
    for key, entry in (data.get("space") or {}).items():
        where = '%s: [space."%s"]' % (name, key)
        if not isinstance(entry, dict):
            raise TrihydroError("%s: must be a table" % where)
        e = {"reference": str(entry.get("reference", ""))}
        if "worse_of" in entry:
            vals = entry["worse_of"]
            if not (isinstance(vals, list) and vals and all(_is_mu(v, zero=True) for v in vals)):
                raise TrihydroError("%s: worse_of must be a list of numbers in [0, 1]" % where)
            e["worse_of"] = [float(v) for v in vals]
        elif "permeability" in entry:
            v = entry["permeability"]
            if not _is_mu(v):
                raise TrihydroError("%s: permeability %r must be in (0, 1]" % (where, v))
            e.update({s: float(v) for s in CARGO_STATES})
        else:
            for s in CARGO_STATES:
                if not _is_mu(entry.get(s)):
                    raise TrihydroError("%s: give permeability, or full, partial and empty "
                                        "(each in (0, 1]), or worse_of" % where)
                e[s] = float(entry[s])
        out[_key(key)] = e
    if not out:
        raise TrihydroError("%s: no [space.*] tables" % name)
    _SPACES[path] = out
    return out


def _key(name):
    return " ".join(str(name).strip().lower().replace("_", " ").replace("-", " ").split())


def _is_mu(v, zero=False):
    return (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            and (0.0 <= v <= 1.0 if zero else 0.0 < v <= 1.0))


def check_permeability(mu, where):
    """Raise unless 0 < μ ≤ 1; returns μ as a float."""
    try:
        v = float(mu)
    except (TypeError, ValueError):
        raise TrihydroError("%s: permeability %r is not a number" % (where, mu))
    if not (math.isfinite(v) and 0.0 < v <= 1.0):
        raise TrihydroError("%s: permeability %r must be in (0, 1]" % (where, mu))
    return v


def space_permeability(space, cargo="full", where="compartment"):
    """Permeabilities of a named space at a cargo state: a list (one value, or the
    candidates of ``worse_of``, of which the case takes the worse)."""
    table = spaces()
    k = _key(space)
    if k not in table:
        raise TrihydroError("%s: unknown space %r (known: %s)"
                            % (where, space, ", ".join(sorted(table))))
    e = table[k]
    if "worse_of" in e:
        return list(e["worse_of"])
    if cargo not in CARGO_STATES:
        raise TrihydroError("%s: unknown cargo state %r (use %s)"
                            % (where, cargo, ", ".join(CARGO_STATES)))
    return [e[cargo]]


def permeabilities(comp, override=None, cargo=None):
    """The flooding permeabilities of a compartment or tank: list of candidates.

    Order of precedence: the case's override; the component's own permeability, if the
    model gives one (for a tank, the fraction of its volume that holds fluid: floodwater
    fills the same); its space (``trihydro.space``) at the cargo state (``trihydro.cargo``
    or ``cargo``, default full); else 0.95 (MARPOL I/28(5) and IBC 2.7.2 for liquid
    spaces and voids, ICLL Reg. 27 in general).
    """
    where = comp.where()
    if override is not None:
        if isinstance(override, str):
            return space_permeability(override, cargo or "full", where)
        return [check_permeability(override, where)]
    if comp.space is not None:
        state = str(comp.extra.get("cargo") or cargo or "full").lower()
        return space_permeability(comp.space, state, where)
    if comp.permeability_given:
        return [check_permeability(comp.permeability, where)]
    return [DEFAULT_PERMEABILITY]


# ---------------------------------------------------------------------------------------
# Geometry checks

def _tris(c):
    return c.vertices[c.faces]


def _normals(t):
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    a = np.linalg.norm(n, axis=1)
    return n / np.where(a > 0, a, 1.0)[:, None], 0.5 * a


def _probes(c, eps):
    """Points just inside a compartment: its face centroids moved in by ``eps``."""
    t = _tris(c)
    n, _ = _normals(t)
    return t.mean(axis=1) - eps * n


def _edges_cross(ca, cb, eps):
    """True if an edge of ``ca`` properly crosses a triangle of ``cb``."""
    f = ca.faces
    e = np.unique(np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1),
                  axis=0)
    p0, p1 = ca.vertices[e[:, 0]], ca.vertices[e[:, 1]]
    t = _tris(cb)
    n, _ = _normals(t)
    step = max(1, 1_000_000 // max(1, len(t)))
    for s in range(0, len(p0), step):
        a, b = p0[s:s + step, None], p1[s:s + step, None]
        ha = np.einsum("etk,tk->et", a - t[None, :, 0], n)
        hb = np.einsum("etk,tk->et", b - t[None, :, 0], n)
        prop = ((ha > eps) & (hb < -eps)) | ((ha < -eps) & (hb > eps))
        if not prop.any():
            continue
        ei, ti = np.nonzero(prop)
        u = ha[ei, ti] / (ha[ei, ti] - hb[ei, ti])
        x = a[ei, 0] + u[:, None] * (b[ei, 0] - a[ei, 0])
        tt = t[ti]
        # Strictly inside the triangle: the three edge functions agree in sign, with margin.
        inside = np.ones(len(x), bool)
        for i in range(3):
            q0, q1 = tt[:, i], tt[:, (i + 1) % 3]
            side = np.einsum("ik,ik->i", np.cross(q1 - q0, x - q0), n[ti])
            inside &= side > eps * np.linalg.norm(q1 - q0, axis=1)
        if inside.any():
            return True
    return False


def _box_gap(a, b):
    """Largest separation of two boxes (lo, hi) along the axes (< 0: they overlap)."""
    return float(np.max(np.maximum(a[0] - b[1], b[0] - a[1])))


def _boxes(comps):
    return [(c.vertices.min(axis=0), c.vertices.max(axis=0)) for c in comps]


def spaces_of(body):
    """The components a damage case may name: compartments and tanks, in model order."""
    return [c for c in body.components if c.role in ("compartment", "tank")]


_CHECKED = weakref.WeakKeyDictionary()


def check_compartments(body):
    """Check the model's compartments and tanks once: closed, not overlapping.

    Raises TrihydroError naming the compartments that are open or overlap. A compartment
    reaching outside the hulls' bounding box gets a note (its volume outside the hulls
    displaces nothing intact, so flooding it would count a loss that is not there).
    Returns the notes.
    """
    try:
        return _CHECKED[body]
    except (KeyError, TypeError):
        pass
    comps = spaces_of(body)
    src = body.source or "model"
    names = [c.name for c in comps]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise TrihydroError("%s: several compartments or tanks are named %s; damage cases "
                            "need unique names" % (src, ", ".join('"%s"' % n for n in dup)))
    opened = [c.name for c in comps if not c.is_closed]
    if opened:
        raise TrihydroError("%s: compartment(s) %s are not closed (open edges); a flooded "
                            "space must be a closed surface"
                            % (src, ", ".join('"%s"' % n for n in opened)))
    notes = []
    size = float(np.max(body.hi - body.lo))
    eps = 1e-6 * size
    boxes = _boxes(comps)
    overlaps = []
    for i in range(len(comps)):
        for j in range(i + 1, len(comps)):
            if _box_gap(boxes[i], boxes[j]) >= -eps:
                continue                    # boxes only touch: no volume in common
            a, b = comps[i], comps[j]
            ea = 1e-4 * float(np.max(boxes[i][1] - boxes[i][0]))
            eb = 1e-4 * float(np.max(boxes[j][1] - boxes[j][0]))
            hit = (_edges_cross(a, b, eps) or _edges_cross(b, a, eps)
                   or (winding_numbers(_probes(a, ea), _tris(b)) > 0.5).any()
                   or (winding_numbers(_probes(b, eb), _tris(a)) > 0.5).any())
            if hit:
                overlaps.append('"%s" and "%s"' % (a.name, b.name))
    if overlaps:
        raise TrihydroError("%s: compartments overlap: %s; flooded volumes would count "
                            "twice" % (src, "; ".join(overlaps)))
    for c, (lo, hi) in zip(comps, boxes):
        if np.any(lo < body.lo - eps) or np.any(hi > body.hi + eps):
            note(notes, '%s: compartment "%s" reaches outside the hulls\' box' % (src, c.name))
    try:
        _CHECKED[body] = notes
    except TypeError:
        pass
    return notes


def _overlap_area(t1, t2, n):
    """Area of the intersection of two coplanar triangles (3, 3), plane normal n."""
    # Project onto the plane's two largest axes of n's complement.
    ax = np.argsort(np.abs(n))[:2]
    p = [tuple(v) for v in t1[:, ax]]
    q = t2[:, ax]
    # Clip polygon p by each edge of q (Sutherland–Hodgman), q counter-clockwise.
    if (q[1, 0] - q[0, 0]) * (q[2, 1] - q[0, 1]) - (q[1, 1] - q[0, 1]) * (q[2, 0] - q[0, 0]) < 0:
        q = q[::-1]
    for i in range(3):
        a, b = q[i], q[(i + 1) % 3]
        out = []
        for k in range(len(p)):
            c, d = np.array(p[k]), np.array(p[(k + 1) % len(p)])
            sc = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
            sd = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0])
            if sc >= 0:
                out.append(tuple(c))
            if (sc >= 0) != (sd >= 0):
                u = sc / (sc - sd)
                out.append(tuple(c + u * (d - c)))
        p = out
        if len(p) < 3:
            return 0.0
    x = np.array([v[0] for v in p])
    y = np.array([v[1] for v in p])
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def contact_area(ca, cb, tol):
    """Area (m²) of the faces two compartments share: coplanar, opposite triangles."""
    ta, tb = _tris(ca), _tris(cb)
    na, aa = _normals(ta)
    nb, ab = _normals(tb)
    lo = np.maximum(ca.vertices.min(0), cb.vertices.min(0)) - tol
    hi = np.minimum(ca.vertices.max(0), cb.vertices.max(0)) + tol
    ia = np.nonzero(np.all((ta.max(1) >= lo) & (ta.min(1) <= hi), axis=1))[0]
    ib = np.nonzero(np.all((tb.max(1) >= lo) & (tb.min(1) <= hi), axis=1))[0]
    if not len(ia) or not len(ib):
        return 0.0
    opp = (na[ia] @ nb[ib].T) < -1.0 + 1e-9
    # Same plane: B's vertices at height ~0 above A's triangle.
    h = np.abs(np.einsum("ik,jvk->ijv", na[ia], tb[ib]) - np.einsum("ik,ik->i", na[ia],
                                                                     ta[ia, 0])[:, None, None])
    cop = opp & (h.max(axis=2) <= tol)
    total = 0.0
    for i, j in zip(*np.nonzero(cop)):
        total += _overlap_area(ta[ia[i]], tb[ib[j]], na[ia[i]])
    return total


def adjacency(body, names=None):
    """Pairs of compartments that share a face area: dict name -> set of names."""
    comps = [c for c in spaces_of(body) if names is None or c.name in names]
    size = float(np.max(body.hi - body.lo))
    tol = 1e-6 * size
    boxes = _boxes(comps)
    adj = {c.name: set() for c in comps}
    for i in range(len(comps)):
        for j in range(i + 1, len(comps)):
            if _box_gap(boxes[i], boxes[j]) > tol:
                continue
            if contact_area(comps[i], comps[j], tol) > (1e-3 * size) ** 2:
                adj[comps[i].name].add(comps[j].name)
                adj[comps[j].name].add(comps[i].name)
    return adj


# ---------------------------------------------------------------------------------------
# The damaged body

class DamagedBody(Body):
    """The hulls less the flooded spaces scaled by their permeabilities (lost buoyancy).

    A :class:`~trihydro.hydro.body.Body` that shares the intact model's components,
    triangles, tree and prefix sums (nothing is rebuilt per case), with the flooded spaces
    as ``weighted_parts``: small solids about the hulls' moment origin with the weight −μ,
    which the kernel adds to every integral (:func:`trihydro.hydro.kernel.wet_moments`).
    The waterline (loops, route-1 polygon sums, waterline length and breadth), the
    midship section and the deck edge are the hulls'; the waterplane area, centroid and
    second moments (route 2) are the damaged ones, A = A_hulls − Σ μ A_c.

    Parameters
    ----------
    body : Body
        The intact model.
    flooded : list of (Component, float)
        The flooded spaces and their permeabilities μ (0 < μ ≤ 1).
    """

    def __init__(self, body, flooded):
        self.__dict__.update(body.__dict__)
        self.notes = []
        self.intact = body
        self.flooded = [(c, float(mu)) for c, mu in flooded]
        self.weighted_parts = [(space_solid(body, c), -mu) for c, mu in self.flooded]
        self._upright = None

    def volume(self):
        """Σ w_i V_i: the hulls' volume less μ × each flooded space's (m³)."""
        from ..stability.equilibrium import body_volume
        v = body_volume(self.intact)
        for solid, w in self.weighted_parts:
            v += w * solid.volume()
        return v

    def upright_index(self):
        raise TrihydroError("upright tables of a damaged body are not supported; use "
                            "hydrostatics() at each draft")


_SOLIDS = weakref.WeakKeyDictionary()


def space_solid(body, comp):
    """A compartment or tank as a kernel solid about the hulls' moment origin (cached per
    model, so every case of a matrix shares it)."""
    try:
        cache = _SOLIDS[body]
    except KeyError:
        cache = _SOLIDS[body] = {}
    except TypeError:
        cache = {}
    s = cache.get(comp.name)
    if s is None:
        s = cache[comp.name] = Solid([comp], comp.source, origin=body.origin)
    return s


# ---------------------------------------------------------------------------------------
# The wet part of a space, for drawing

def feature_edges(comp, angle=20.0):
    """Edges of a mesh where the surface turns by more than ``angle`` degrees (the box's
    corners, a Brep's edges): array (E, 2) of vertex indices."""
    f = comp.faces
    t = comp.vertices[f]
    n, _ = _normals(t)
    d = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    face = np.tile(np.arange(len(f)), 3)
    key = np.sort(d, axis=1)
    uniq, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inv = inv.reshape(-1)
    order = np.argsort(inv, kind="stable")
    pair = count[inv[order]] == 2
    a, b = face[order][pair][0::2], face[order][pair][1::2]
    e = inv[order][pair][0::2]
    sharp = np.einsum("ij,ij->i", n[a], n[b]) < math.cos(math.radians(angle))
    return np.concatenate([uniq[e[sharp]], uniq[count != 2]])


def wet_outline(comp, plane):
    """What to draw of a flooded space at a waterplane: its waterline loops and its
    feature edges clipped below the plane.

    Returns
    -------
    dict with ``loops`` (list of closed polylines, each (n, 3) as lists) and ``edges``
    (list of [[x, y, z], [x, y, z]] segments), metres, body axes.
    """
    from ..geometry.clip import chain_loops
    from ..hydro.kernel import wet_state
    st = wet_state(Solid([comp], comp.source), plane, check=False)
    loops, _ = chain_loops(st.seg, st.keys) if len(st.seg) else ([], [])
    e = feature_edges(comp)
    p, q = comp.vertices[e[:, 0]], comp.vertices[e[:, 1]]
    hp, hq = plane.heights(p), plane.heights(q)
    keep = (hp < 0) | (hq < 0)
    p, q, hp, hq = p[keep], q[keep], hp[keep], hq[keep]
    t = np.where((hp < 0) & (hq >= 0), hp / np.where(hp != hq, hp - hq, 1.0), 1.0)
    q2 = np.where(((hp < 0) & (hq >= 0))[:, None], p + t[:, None] * (q - p), q)
    t2 = np.where((hq < 0) & (hp >= 0), hq / np.where(hp != hq, hq - hp, 1.0), 1.0)
    p2 = np.where(((hq < 0) & (hp >= 0))[:, None], q + t2[:, None] * (p - q), p)
    return {"loops": [lp.tolist() for lp in loops if len(lp) >= 3],
            "edges": np.stack([p2, q2], axis=1).tolist()}
