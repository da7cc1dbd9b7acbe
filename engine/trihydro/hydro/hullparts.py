"""The hulls of a body, shell by shell: which shells make one hull, and which are slivers.

A hull is not a component. A catamaran exported as one mesh is one component of two
separate closed shells, and a hull built from joined solids is several components that
touch. :func:`hull_pieces` groups the closed shells of all hull components into hulls:
shells that share a vertex (meeting along an edge), whose faces touch (coincident faces
facing each other, :attr:`Body.touching_shells`), or one inside the other's box in one
component (a void in its solid) are one hull; the others are hulls of their own. At a
waterplane the hulls are the separate bodies in the water: a contact joins only where it
is under water (a bottom and its topside cut below the waterline), not above it (a dry
bridge deck on two demihulls).

The waterline's length and breadth (L_WL, B_WL, and the default AP and FP) are those of
the hull proper. A shell narrower (its y extent) than :data:`SLIVER` of the broadest
shell and shorter (x extent) than :data:`SHORT` of the longest is an appendage (a rudder
blade, a skeg, a fin crossing the water; a slender outrigger or a SWATH strut is long):
:func:`waterline_keep` leaves its waterline out of those extents (its volume, waterplane
area and inertia still count). A plane that wets only appendages keeps them.
"""
from __future__ import annotations

import numpy as np

from ..errors import note
from ..geometry.contact import contact_patch, touch_groups, triangle_areas, wet_areas
from .dry import heights

#: A shell whose breadth (y extent) is below this fraction of the broadest shell's, and
#: whose length is below :data:`SHORT` of the longest's, is an appendage: its waterline
#: sets neither L_WL nor B_WL nor the default AP/FP.
SLIVER = 0.05
#: An appendage is short too: a slender outrigger or a SWATH strut, as long as the hull,
#: is a hull.
SHORT = 0.25


def shell_offsets(body):
    """Offsets (C + 1,) of each hull component's shells in the body's shell numbering."""
    return np.cumsum([0] + [int(np.max(c.shell)) + 1 if hasattr(c, "shell") else 1
                            for c in body.hulls])


def vertex_shells(body):
    """The shell (body numbering) of each of ``body.vertices`` (N,), cached."""
    vs = body.__dict__.get("_vertex_shell")
    if vs is None:
        vs = np.zeros(len(body.vertices), np.int64)
        offs = np.cumsum([0] + [len(c.vertices) for c in body.hulls])
        for c, o, so in zip(body.hulls, offs[:-1], shell_offsets(body)[:-1]):
            sh = getattr(c, "shell", np.zeros(len(c.faces), np.int64))
            vs[c.faces.reshape(-1) + o] = np.repeat(sh, 3) + so
        body.__dict__["_vertex_shell"] = vs
    return vs


def contact_patches(body):
    """The contact patch of each pair of touching shells (:attr:`Body.touching_shells`),
    made once: {(a, b): (patch (K, 3, 3), areas (K,))}."""
    got = body.__dict__.get("_contact_patches")
    if got is None:
        got = {}
        pairs = sorted(getattr(body, "touching_shells", ()))
        whole = getattr(body, "contact_patch", None)
        if len(pairs) == 1 and whole is not None:
            # One pair: its patch is the body's (a Wigley cut in two: 53 000 triangles).
            got[pairs[0]] = (whole, triangle_areas(whole))
        elif pairs:
            fshell = vertex_shells(body)[body.faces[:, 0]]
            for a, b in pairs:
                sel = np.flatnonzero((fshell == a) | (fshell == b))
                patch = contact_patch(body.vertices, body.faces[sel], fshell[sel])[0]
                if patch is not None:
                    got[(a, b)] = (patch, triangle_areas(patch))
        body.__dict__["_contact_patches"] = got
    return got


def _wet_contact(body, pair, plane):
    """Whether the contact of two touching shells has wet area under ``plane``."""
    got = contact_patches(body).get(pair)
    if got is None:
        return False
    patch, area = got
    wet = wet_areas(patch, heights(patch, plane), area).sum()
    return bool(wet > 1e-9 * area.sum())


def _shared_vertex_pairs(c, so, wet=None):
    """Pairs (body numbering) of shells of component ``c`` (its first shell ``so``) that
    share a vertex; with ``wet`` (bool per vertex), only a vertex under water."""
    sh = c.shell
    low = np.full(len(c.vertices), np.iinfo(np.int64).max)
    np.minimum.at(low, c.faces.reshape(-1), np.repeat(sh, 3))
    fs = np.repeat(sh, 3)
    fv = c.faces.reshape(-1)
    lv = low[fv]
    on = fs != lv if wet is None else (fs != lv) & wet[fv]
    return {(a + so, b + so) for a, b in set(zip(fs[on].tolist(), lv[on].tolist()))}


def hull_pieces(body, plane=None):
    """The hulls of ``body`` as groups of (component index, its shells).

    Parameters
    ----------
    body : Body
    plane : Plane, optional
        The condition's waterplane. Its hulls are the separate bodies in the water: two
        shells are one hull only through a contact under it (a bottom and its topside
        cut below the waterline, a bulb on its hull), not through one above it (a dry
        bridge deck on two demihulls joins nothing); a void stays with its solid.
        Without it, every contact joins.

    Returns
    -------
    list of list of (int, ndarray of int)
        Per hull, in the order of its first shell: the hull components it takes shells
        from (index into ``body.hulls``) and those shells (the component's numbering).
    """
    hulls = body.hulls
    offs = shell_offsets(body)
    pairs = set(getattr(body, "touching_shells", ()))
    if plane is not None:
        pairs = {p for p in pairs if _wet_contact(body, p, plane)}
    for c, so in zip(hulls, offs[:-1]):
        sh = getattr(c, "shell", None)
        if sh is None or int(sh.max()) == 0:
            continue
        # Shells that share a vertex (meet along an edge), under water at the plane.
        pairs |= _shared_vertex_pairs(
            c, so, None if plane is None else heights(c.vertices, plane) < 0.0)
        # A shell inside another's box (a void in its solid) belongs to it.
        S = int(sh.max()) + 1
        r = c.vertices[c.faces]
        lo = np.full((S, 3), np.inf)
        hi = np.full((S, 3), -np.inf)
        np.minimum.at(lo, sh, r.min(axis=1))
        np.maximum.at(hi, sh, r.max(axis=1))
        inside = (np.all(lo[:, None] >= lo[None], axis=2)
                  & np.all(hi[:, None] <= hi[None], axis=2))
        np.fill_diagonal(inside, False)
        for a, b in zip(*np.nonzero(inside)):
            pairs.add((int(a) + so, int(b) + so))
    part = np.repeat(np.arange(len(hulls)), np.diff(offs))
    out = []
    for g in touch_groups(int(offs[-1]), pairs):
        g = np.asarray(g)
        out.append([(int(p), g[part[g] == p] - offs[p]) for p in np.unique(part[g])])
    return out


def sliver_shells(body):
    """Which shells (body numbering) are appendages: a breadth (y extent) below
    :data:`SLIVER` of the broadest shell's and a length (x extent) below :data:`SHORT`
    of the longest's (bool array, cached)."""
    thin = body.__dict__.get("_sliver_shells")
    if thin is None:
        S = int(shell_offsets(body)[-1])
        vs = vertex_shells(body)
        lo = np.full((S, 2), np.inf)
        hi = np.full((S, 2), -np.inf)
        np.minimum.at(lo, vs, body.vertices[:, :2])
        np.maximum.at(hi, vs, body.vertices[:, :2])
        ext = np.where(hi >= lo, hi - lo, 0.0)
        lx, b = ext[:, 0], ext[:, 1]
        thin = ((b < SLIVER * b.max()) & (lx < SHORT * lx.max()) if S > 1
                else np.zeros(S, bool))
        body.__dict__["_sliver_shells"] = thin
    return thin


def waterline_keep(body, keys, row, nrows):
    """Which waterline segments set L_WL and B_WL: not an appendage's
    (:func:`sliver_shells`), unless only appendages are wet at that plane.

    Parameters
    ----------
    body : Solid
        A body of hull components (any other solid keeps every segment).
    keys : ndarray of int, shape (S, 2)
        The segments' keys (a vertex index, or an edge's ``nv + a·nv + b``).
    row : ndarray of int, shape (S,)
        Plane of each segment.
    nrows : int

    Returns
    -------
    keep : ndarray of bool, shape (S,)
    slivers : list of int
        The shells left out somewhere.
    """
    keep = np.ones(len(row), bool)
    if not len(row) or not getattr(body, "hulls", None) or int(shell_offsets(body)[-1]) < 2:
        return keep, []
    thin = sliver_shells(body)
    if not thin.any():
        return keep, []
    nv = len(body.vertices)
    k = np.asarray(keys)[:, 0]
    vert = np.clip(np.where(k < nv, k, (k - nv) // max(nv, 1)), 0, nv - 1)
    shell = vertex_shells(body)[vert]
    keep = ~thin[shell]
    # A plane that wets only appendages keeps them (they are all its waterline).
    kept = np.bincount(np.asarray(row)[keep], minlength=nrows) > 0
    keep |= ~kept[row]
    return keep, sorted(set(shell[~keep].tolist()))


def shell_name(body, shell):
    """'component "NAME"' (or its shell) of a shell in the body's numbering."""
    offs = shell_offsets(body)
    p = int(np.searchsorted(offs, shell, side="right")) - 1
    c = body.hulls[p]
    return ('component "%s"' % c.name if offs[p + 1] - offs[p] == 1
            else 'shell %d of component "%s"' % (shell - offs[p], c.name))


def note_slivers(body, notes, slivers):
    """The note on the appendages :func:`waterline_keep` left out of L_WL and B_WL
    (``slivers``: their shells), the same at every plane."""
    names = sorted({shell_name(body, s) for s in slivers})
    what = " and ".join(names[:4]) + (" ..." if len(names) > 4 else "")
    if len(names) == 1:
        note(notes, "%s: %s is narrower (its y extent) than %g %% of the broadest hull: an "
             "appendage (a rudder blade, a strut); its waterline is left out of L_WL and "
             "B_WL (so of MCT and the form coefficients) and of the default AP and FP, its "
             "volume counts" % (body.source or "model", what, 100 * SLIVER))
    else:
        note(notes, "%s: %s are narrower (their y extents) than %g %% of the broadest hull: "
             "appendages (rudder blades, struts); their waterlines are left out of L_WL and "
             "B_WL (so of MCT and the form coefficients) and of the default AP and FP, their "
             "volumes count" % (body.source or "model", what, 100 * SLIVER))


def hull_components(body, plane=None, pieces=None):
    """The hulls of ``body`` (:func:`hull_pieces` at ``plane``, or ``pieces`` given) as
    components.

    Returns
    -------
    list of (str, list of Component)
        Each hull's name and components: a hull component whole where all its shells are
        in that hull, else a component of the shells that are (named ``NAME:i`` or
        ``NAME:i,j``); the names of a hull's parts joined with "+".
    """
    from ..geometry.topology import Edges, compact
    from .body import Component
    out = []
    for group in hull_pieces(body, plane) if pieces is None else pieces:
        names, comps = [], []
        for p, shells in group:
            c = body.hulls[p]
            sh = getattr(c, "shell", np.zeros(len(c.faces), np.int64))
            if len(shells) == int(sh.max()) + 1:
                names.append(c.name)
                comps.append(c)
                continue
            name = "%s:%s" % (c.name, ",".join(str(int(i)) for i in shells))
            sel = np.isin(sh, shells)
            v, f = compact(c.vertices, c.faces[sel])
            part = Component(name, "hull", v, f, source=c.source, check=False)
            part.shell = np.unique(sh[sel], return_inverse=True)[1].reshape(-1)
            e = Edges(f, len(v))
            part.open_edges = e.edges[e.count == 1]
            part.nonmanifold_edges = e.edges[e.loose_edges(f, part.shell)]
            names.append(name)
            comps.append(part)
        out.append(("+".join(names), comps))
    return out
