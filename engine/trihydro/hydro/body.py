"""The body model: named, closed triangle meshes with roles.

A floating object is a set of :class:`Component` objects. Each is a triangle mesh in metres
with a role: ``hull`` (buoyant), ``tank`` (holds fluid), ``windage`` (lateral area only) or
``ignore`` (and ``compartment``, see :mod:`trihydro.damage`). A trimaran or a
semi-submersible is several hull components placed anywhere, in any orientation.
:class:`Body` holds them, checks them once (finite coordinates, degenerate triangles, open
and non-manifold edges, orientation) and keeps the arrays the kernel needs: the buoyant
triangles of all hull components together, their packed moments, and their open edges.
"""
from __future__ import annotations

import numpy as np

from ..errors import TrihydroError, note
from ..geometry.moments import moment_prefix, prefix_rows
from ..geometry.topology import (Edges, compact, face_volumes, orient, overlapping_shells,
                                 shell_boxes, signed_volume, weld, weld_close,
                                 winding_numbers)
from ..geometry.contact import contact_patch, coplanar_overlaps
from ..geometry.intersect import box_overlap_pairs
from ..geometry.tree import TriangleTree, morton_codes
from .roles import ROLES  # noqa: F401 -- the one tuple of roles
from .dry import crossing_records, drop_walls, pair_notes, probe_weld
from .spaces import check_space_names, check_spaces
from .cleanup import drop_bad_faces


class Component:
    """One closed triangle mesh with a role.

    Parameters
    ----------
    name : str
    role : {"hull", "tank", "compartment", "windage", "ignore"}
        ``windage``: no buoyancy, only its lateral area above water counts (the weather
        criterion); it need not be closed.
    vertices : array_like, shape (N, 3)
        Metres, body axes.
    faces : array_like of int, shape (T, 3)
        Counter-clockwise seen from outside (outward normals). Inward components are
        detected by their signed volume and flipped, with a note.
    density : float, optional
        Fluid density of a tank (t/m³).
    permeability : float, optional
        Fraction of a tank's or a compartment's volume that holds fluid or floodwater
        (default 1.0 = no structure inside; ``permeability_given`` says whether it was set).
    space : str, optional
        A compartment's kind of space (``stores``, ``machinery``, ... see
        ``trihydro/data/spaces.toml``), which gives its default permeability.
    source : str, optional
        Where it came from (a file name), for messages.
    extra : dict, optional
        Anything else the loader knew (layer, user text).
    shell_roles : dict, optional
        ``{shell index: (role, name)}``: shells of this mesh that are other components
        (a tank inside the hull); they are taken out into :attr:`extracted` as
        ``(name, role, vertices, faces)``.
    welded : bool
        The vertices are already unique (a reader welded them): skip the exact weld.
    """

    def __init__(self, name, role, vertices, faces, density=None, permeability=None,
                 source=None, extra=None, check=True, space=None, shell_roles=None,
                 welded=False):
        self.name = str(name)
        self.shell_roles = dict(shell_roles or {})
        self._welded = bool(welded)
        self.extracted = []
        self.weld_gap = None
        self.nonmanifold_edges = np.zeros((0, 2), np.int64)
        self.role = str(role)
        self.source = source
        self.density = None if density is None else float(density)
        self.permeability_given = permeability is not None
        self.permeability = 1.0 if permeability is None else float(permeability)
        self.space = None if space is None else str(space)
        self.extra = dict(extra or {})
        self.notes = []
        where = self.where()
        if self.role not in ROLES:
            raise TrihydroError("%s: unknown role %r (use one of %s)"
                                % (where, role, ", ".join(ROLES)))
        try:
            v = np.asarray(vertices, dtype=float).reshape(-1, 3)
            f = np.asarray(faces).reshape(-1, 3)
        except (ValueError, TypeError) as exc:
            raise TrihydroError("%s: vertices must be N×3 numbers and faces T×3 indices (%s)"
                                % (where, exc))
        if len(v) == 0 or len(f) == 0:
            raise TrihydroError("%s: the mesh is empty (%d vertices, %d faces)"
                                % (where, len(v), len(f)))
        if f.dtype.kind not in "iu":
            if not np.all(np.isfinite(f)) or np.any(f != np.round(f)):
                raise TrihydroError("%s: face indices must be integers" % where)
        f = f.astype(np.int64)
        bad = ~np.all(np.isfinite(v), axis=1)
        if bad.any():
            i = int(np.nonzero(bad)[0][0])
            raise TrihydroError("%s: %d vertices have NaN or infinite coordinates "
                                "(first: vertex %d = %s)" % (where, int(bad.sum()), i, v[i].tolist()))
        from ..limits import MAX_COORDINATE
        huge = np.any(np.abs(v) > MAX_COORDINATE, axis=1)
        if huge.any():
            i = int(np.nonzero(huge)[0][0])
            raise TrihydroError("%s: %d vertices have coordinates beyond %g, not a model "
                                "(first: vertex %d = %s)" % (where, int(huge.sum()),
                                                              MAX_COORDINATE, i, v[i].tolist()))
        if f.min() < 0 or f.max() >= len(v):
            raise TrihydroError("%s: face indices out of range 0..%d (found %d..%d)"
                                % (where, len(v) - 1, int(f.min()), int(f.max())))
        self.vertices = v
        self.faces = f
        if check:
            self._clean()

    def where(self):
        """'file: component "name"' for messages."""
        if self.source:
            return '%s: component "%s"' % (self.source, self.name)
        return 'component "%s"' % self.name

    def _clean(self):
        """Weld, drop degenerate and coincident faces, orient, and sort out the shells.

        See the README (the body model) for what each step checks and says.
        """
        where = self.where()
        # Exact duplicate vertices (a triangle soup from CAD) are merged so that the
        # topology (shared edges, waterline loops) is known.
        v, f = self.vertices, self.faces
        if not self._welded:
            v, f, _ = weld(v, f)
        scale = float(np.ptp(v, axis=0).max()) or 1.0
        f = drop_bad_faces(v, f, scale, where, self.notes)
        v, f = compact(v, f)
        e = Edges(f, len(v))
        if (e.count > 2).any():
            v, f, e = drop_walls(v, f, e, scale, where, self.notes)
        nopen = int((e.count == 1).sum())
        if nopen:
            # Open edges whose ends are a hair apart (decimal round-off in a text file):
            # a weld within 1e-9 of the model's size closes them.
            tol = 1e-9 * scale
            v2, f2, merged = weld_close(v, f, tol)
            f2 = f2[(f2[:, 0] != f2[:, 1]) & (f2[:, 1] != f2[:, 2]) & (f2[:, 0] != f2[:, 2])]
            e2 = Edges(f2, len(v2))
            left = int((e2.count == 1).sum())
            if merged and left < nopen and not (e2.count > 2).sum() > (e.count > 2).sum():
                note(self.notes, "%s: merged %d vertices closer than %.3g m to their "
                     "neighbours (open edges: %d before, %d after)"
                     % (where, merged, tol, nopen, left))
                f2 = drop_bad_faces(v2, f2, scale, where, self.notes)
                v, f = compact(v2, f2)
                e = Edges(f, len(v))
            self.weld_gap = probe_weld(v, f, tol, int((e.count == 1).sum()), where,
                                       self.notes)
        self.vertices = v
        self.open_edges = e.edges[e.count == 1]
        if self.role == "windage":
            # Windage (superstructure, deck cargo, masts, sails) only has a projected
            # area: it need not be closed, consistently wound or enclose a volume.
            self.faces = f
            self.open_edges = np.zeros((0, 2), dtype=np.int64)
            self.nonmanifold_edges = np.zeros((0, 2), dtype=np.int64)
            self.shell = np.zeros(len(f), dtype=np.int64)
            self.shell_volumes = np.zeros(1)
            self.shell_depth = np.zeros(1, dtype=np.int64)
            self.extracted = []
            return
        inconsistent = int(e.pair_same.sum())
        f0 = f
        f, shell, nflip, conflict = orient(f, e)
        if len(conflict):
            raise TrihydroError(
                "%s: inconsistent triangle winding that cannot be repaired (a "
                "non-orientable surface?): %d edges, first near %s"
                % (where, len(conflict), _fmt(v[e.edges[conflict[0]]].mean(0))))
        n_nm = int((e.count > 2).sum())
        self.nonmanifold_edges = e.edges[e.loose_edges(f, shell)] if n_nm else \
            np.zeros((0, 2), np.int64)
        if n_nm:
            mid = v[e.edges[e.count > 2]].mean(axis=1)
            loose = len(self.nonmanifold_edges)
            what = ("%d of them not just closed shells meeting along an edge (a fin, a "
                    "T-junction): those must stay above water" % loose if loose
                    else "closed shells meeting along edges")
            note(self.notes, "%s: %d non-manifold edges (used by more than two triangles), "
                 "between z = %.4g and %.4g m, first at %s; %s"
                 % (where, n_nm, mid[:, 2].min(), mid[:, 2].max(), _fmt(mid[0]), what))
        if inconsistent:
            fl = np.nonzero((f != f0).any(axis=1))[0]
            # Indices are the file's while no face was dropped (the weld keeps the order).
            ids = ("index " if nflip == 1 else "indices ") + _ids(fl) + ", " \
                if len(f) == len(self.faces) else ""
            at = "%s%s at %s" % (ids, "centre" if nflip == 1 else "the first's centre",
                                 _fmt(v[f[fl[0]]].mean(axis=0)))
            note(self.notes, "%s: inconsistent triangle winding (%d edges); %s" % (
                where, inconsistent, "1 triangle (%s) was flipped to match its neighbours" % at
                if nflip == 1 else "%d triangles were flipped to match their neighbours (%s)"
                % (nflip, at)))
        if len(self.open_edges):
            z = v[self.open_edges].reshape(-1, 3)[:, 2]
            note(self.notes, "%s: %d open edges, between z = %.4g and %.4g m; they must stay "
                 "above water" % (where, len(self.open_edges), z.min(), z.max()))
        self.faces = f
        self._shells(shell, e)
        if not np.any(self.shell_volumes != 0):
            raise TrihydroError("%s: the mesh encloses no volume" % where)

    def _shells(self, shell, e):
        """Orient each shell by containment: outward at even depth, inward (a void) at odd.

        A shell is a set of faces joined by manifold edges. Closed shells contain others
        when a point of the other has winding number 1 with respect to them. A shell not
        inside any other is a solid and is made outward; a shell inside a solid that is
        wound inward is a void (its volume is taken off) and is kept; a shell inside a solid
        wound outward is a tank or an inner surface (its volume would count as buoyancy)
        and is an error unless ``shell_roles`` gives it a role.
        """
        where = self.where()
        v, f = self.vertices, self.faces
        S = int(shell.max()) + 1
        lo, hi = v.min(0), v.max(0)
        origin = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2]])
        vols = np.bincount(shell, weights=face_volumes(v, f, origin), minlength=S)
        closed = np.bincount(shell[e.open_faces], minlength=S) == 0
        depth = np.zeros(S, np.int64)
        parent = np.full(S, -1)
        if S > 1:
            depth, parent = _nesting(v, f, shell, S, closed)
        self.shell_depth = depth
        flip = np.zeros(S, bool)
        voids = []
        bad = []
        for i in np.argsort(depth, kind="stable"):
            if depth[i] % 2 == 0:
                flip[i] = vols[i] < 0
            elif (vols[i] < 0) != (vols[parent[i]] < 0):
                # Wound against its container (as given): a void, flipped with it.
                voids.append(i)
                flip[i] = flip[parent[i]]
            elif i not in self.shell_roles:
                bad.append(i)
        outer = np.nonzero(flip)[0]
        if len(outer):
            what = ("the component was flipped" if len(outer) == S
                    else "%d of its %d shells were flipped (shells %s)" % (len(outer), S, _ids(outer)))
            note(self.notes, "%s: normals pointed inward (signed volume %.6g m³); %s"
                 % (where, float(np.abs(vols[outer]).sum()) * -1.0, what))
            fl = flip[shell]
            f[fl] = f[fl][:, ::-1]
            vols[outer] = -vols[outer]
        for i in voids:
            note(self.notes, "%s: shell %d (%.6g m³, z = %.4g to %.4g m) lies inside shell %d "
                 "and is wound against it: it is kept as a void, its volume taken off"
                 % (where, i, abs(vols[i]), *_zrange(v, f[shell == i]), parent[i]))
        for i in sorted(self.shell_roles):     # before a shell it did not name is blamed
            if not 0 <= i < S:
                raise TrihydroError("%s: no shell %d (the mesh has %d shells, 0..%d)"
                                    % (where, i, S, S - 1))
        if bad:
            i = bad[0]
            raise TrihydroError(
                "%s: shell %d (%.6g m³, z = %.4g to %.4g m) lies inside shell %d and is "
                "wound outward, so its volume would count as buoyancy a second time: a tank "
                "or an inner surface? Give it a role (--tank-shell NAME=%d), wind it inward to "
                "make it a void, or remove it%s"
                % (where, i, vols[i], *_zrange(v, f[shell == i]), parent[i], i,
                   "" if len(bad) == 1 else " (%d such shells: %s)" % (len(bad), _ids(bad))))
        self.extracted = []
        if self.shell_roles:
            take = np.zeros(len(f), bool)
            for i, (role, name) in sorted(self.shell_roles.items()):
                sel = shell == i
                take |= sel
                vi, fi = compact(v, f[sel])
                self.extracted.append((name, role, vi, fi))
            if take.all():
                raise TrihydroError("%s: every shell was given another role" % where)
            keep = ~take
            self.vertices, self.faces = compact(v, f[keep])
            shell = np.unique(shell[keep], return_inverse=True)[1].reshape(-1)
            vols = np.delete(vols, sorted(self.shell_roles))
            edges = Edges(self.faces, len(self.vertices))
            self.open_edges = edges.edges[edges.count == 1]
            self.nonmanifold_edges = edges.edges[edges.loose_edges(self.faces, shell)]
        self.shell = shell
        self.shell_volumes = vols

    @property
    def is_closed(self):
        return len(self.open_edges) == 0

    def volume(self):
        """Enclosed volume (m³), exact for a closed mesh."""
        return signed_volume(self.vertices, self.faces, self.vertices.mean(0))

    def to_payload(self):
        """The JSON payload form ``{"name", "role", "vertices", "faces"}`` (plus tank data)."""
        d = {"name": self.name, "role": self.role,
             "vertices": self.vertices.tolist(), "faces": self.faces.tolist()}
        if self.density is not None:
            d["density"] = self.density
        if self.permeability_given:
            d["permeability"] = self.permeability
        if self.space is not None:
            d["space"] = self.space
        if self.extra.get("open_to_sea"):
            d["open_to_sea"] = True
        if self.extra.get("cargo"):
            d["cargo"] = self.extra["cargo"]
        return d

    def __repr__(self):
        return "Component(%r, %r, %d vertices, %d faces)" % (
            self.name, self.role, len(self.vertices), len(self.faces))


def _fmt(p):
    return "(%.4g, %.4g, %.4g)" % tuple(p)


def _ids(idx):
    idx = [int(i) for i in idx]
    return ", ".join(str(i) for i in idx[:8]) + (", ..." if len(idx) > 8 else "")


def _zrange(v, f):
    z = v[f][:, :, 2]
    return float(z.min()), float(z.max())


def _nesting(v, f, shell, S, closed, max_shells=4000):
    """Depth (how many closed shells contain it) and innermost container of each shell.

    A shell A is tested against a closed shell B only when B's box holds A's; the test is
    the winding number of three points of A (face centroids) with respect to B, so a point
    on B's surface (shells that touch) cannot decide it alone.
    """
    depth = np.zeros(S, np.int64)
    parent = np.full(S, -1)
    if S > max_shells:
        return depth, parent
    r = v[f]
    fmin, fmax = r.min(axis=1), r.max(axis=1)
    slo = np.full((S, 3), np.inf)
    shi = np.full((S, 3), -np.inf)
    np.minimum.at(slo, shell, fmin)
    np.maximum.at(shi, shell, fmax)
    size = float(np.ptp(v, axis=0).max()) or 1.0
    eps = 1e-9 * size
    inside_box = (np.all(slo[:, None] >= slo[None] - eps, axis=2)
                  & np.all(shi[:, None] <= shi[None] + eps, axis=2))   # [A, B]: A in B's box
    np.fill_diagonal(inside_box, False)
    inside_box &= closed[None, :]
    A, B = np.nonzero(inside_box)
    if not len(A):
        return depth, parent
    # Three probes per shell: the centroids of its first, middle and last faces.
    order = np.argsort(shell, kind="stable")
    starts = np.searchsorted(shell[order], np.arange(S + 1))
    picks = np.stack([order[starts[:-1]], order[(starts[:-1] + starts[1:] - 1) // 2],
                      order[starts[1:] - 1]], axis=1)
    probes = r[picks].mean(axis=2)                                     # (S, 3, 3)
    contains = np.zeros((S, S), bool)
    for b in np.unique(B):
        a = A[B == b]
        w, on = winding_numbers(probes[a].reshape(-1, 3), r[shell == b], return_on=True)
        # Probes on b's surface (shells that touch) do not vote.
        vote = np.where(on, np.nan, np.abs(w)).reshape(-1, 3) > 0.5
        n_in = vote.sum(axis=1)
        n_ok = (~on.reshape(-1, 3)).sum(axis=1)
        contains[a, b] = (n_ok > 0) & (2 * n_in > n_ok)
    depth = contains.sum(axis=1)
    # The innermost container is the one that is itself deepest.
    for a in np.nonzero(depth)[0]:
        cs = np.nonzero(contains[a])[0]
        parent[a] = cs[np.argmax(depth[cs])]
    return depth, parent


class Solid:
    """Closed triangle meshes merged for the kernel: arrays, moment prefix sums and tree.

    Parameters
    ----------
    parts : list of Component
        Merged into one triangle set (hull components of a body, or one tank).
    source : str, optional
        For messages.
    weights : sequence of float, optional
        A signed weight per part (default all 1): every integral of the kernel is the sum
        of each part's times its weight. A flooded compartment of permeability μ is a
        part with the weight −μ (its volume under water stops displacing; lost buoyancy).
    origin : array_like, shape (3,), optional
        The point the moments are taken about (default the middle of the box).
    """

    def __init__(self, parts, source=None, weights=None, origin=None):
        self.source = source
        self.part_names = [c.name for c in parts]
        self.part_weights = (None if weights is None or all(float(w) == 1.0 for w in weights)
                             else np.asarray(weights, float).reshape(len(parts)))
        offs = np.cumsum([0] + [len(c.vertices) for c in parts])
        self.vertices = np.concatenate([c.vertices for c in parts])
        faces = np.concatenate([c.faces + o for c, o in zip(parts, offs[:-1])])
        face_part = np.concatenate([np.full(len(c.faces), i) for i, c in enumerate(parts)])
        self.open_edges = np.concatenate(
            [c.open_edges + o for c, o in zip(parts, offs[:-1])]).reshape(-1, 2)
        self.open_edge_part = np.concatenate(
            [np.full(len(c.open_edges), i) for i, c in enumerate(parts)]).astype(int)
        # Features that must stay above water (see check_open_edges): non-manifold edges
        # now, overlaps between components when a Body finds them. Vertex pairs (an
        # overlap point is the pair (i, i)), a kind (0 non-manifold, 1 overlap), a part.
        nm = [getattr(c, "nonmanifold_edges", np.zeros((0, 2), np.int64)) for c in parts]
        self.dry_edges = np.concatenate([e + o for e, o in zip(nm, offs[:-1])]).reshape(-1, 2)
        self.dry_kind = np.zeros(len(self.dry_edges), np.int64)
        self.dry_part = np.concatenate([np.full(len(e), i) for i, e in enumerate(nm)]
                                       ).astype(np.int64)
        self.dry_other = np.full(len(self.dry_edges), -1, np.int64)
        # Points that must stay above water with their message: surfaces that cross
        # (Body._crossings), coplanar faces of overlapping shells (Body._overlaps):
        # [{"what", "why", "points" (K, 3), "under" (optional)}].
        self.crossings = []
        self.lo = self.vertices.min(axis=0)
        self.hi = self.vertices.max(axis=0)
        # Moments about the middle of the box keep round-off small on far-away models.
        self.origin = (0.5 * (self.lo + self.hi) if origin is None
                       else np.asarray(origin, float).reshape(3))
        # Triangles in Morton order: every tree node is a contiguous range, summed by
        # the prefix sums of the packed moments.
        # np.take for the row gathers: two to four times faster than fancy indexing.
        codes = morton_codes(np.take(self.vertices, faces, axis=0).mean(axis=1))
        order = np.argsort(codes, kind="stable")
        self._morton = codes[order]           # for Body's crossing check, then dropped
        self.face_order = order
        self.faces = np.take(faces, order, axis=0)
        self.face_part = face_part[order]
        self.tris = np.take(self.vertices, self.faces, axis=0)
        # Per-triangle weights (None: all 1, the kernel's fast path).
        self.weight = (None if self.part_weights is None
                       else self.part_weights[self.face_part])
        # Faces where shells touch: the patch of their common part, twice whose wet area
        # is taken off the wetted area (None: none). area_weight: no longer set here.
        self.area_weight = None
        self.contact_patch = None
        self.contact_area = 0.0
        self.touching_parts = set()          # (i, j), i < j: parts whose faces touch
        if self.weight is None:
            self._contacts(parts)
        self.tree = TriangleTree(self.tris)
        T = len(self.tris)
        if T > self.LEAF_SUMS_MIN:
            # Rows at the tree's leaf boundaries only (and T): the kernel's ranges are
            # whole nodes; the few whole triangles of the leaves it opens are summed
            # directly. The same bits on those rows; 31 bytes a triangle, not 248.
            self.cum_stride = self.tree.leaf
            rows = np.arange(0, T + self.cum_stride, self.cum_stride)
            rows[-1] = T
            self.cum = moment_prefix(self.tris, self.origin, self.weight, self.area_weight,
                                     rows=rows)
        else:
            self.cum_stride = 1
            self.cum = moment_prefix(self.tris, self.origin, self.weight, self.area_weight)
        self._upright = None

    def _contacts(self, parts):
        """Find faces of different shells that touch (see :func:`contact_patch`)."""
        offs = np.cumsum([0] + [int(getattr(c, "shell", np.zeros(1, int)).max()) + 1
                                for c in parts])
        if offs[-1] < 2:
            return
        shell = np.concatenate([getattr(c, "shell", np.zeros(len(c.faces), int)) + o
                                for c, o in zip(parts, offs[:-1])])
        shell = shell[self.face_order]
        patch, area, touching = contact_patch(self.vertices, self.faces, shell)
        if patch is None:
            return
        self.contact_patch = patch
        self.contact_area = area
        part_of = np.concatenate([np.full(o1 - o0, i) for i, (o0, o1)
                                  in enumerate(zip(offs[:-1], offs[1:]))])
        self.touching_shells = {(int(min(a, b)), int(max(a, b))) for a, b in touching}
        self.touching_parts = {tuple(sorted((int(part_of[a]), int(part_of[b]))))
                               for a, b in touching if part_of[a] != part_of[b]}
        names = sorted({tuple(sorted({self.part_names[part_of[a]], self.part_names[part_of[b]]}))
                        for a, b in touching})
        what = "; ".join(" and ".join('"%s"' % n for n in pair) if len(pair) > 1
                         else 'shells of "%s"' % pair[0] for pair in names)
        notes = getattr(self, "notes", None)
        note(notes, "%s: %s touch over %.6g m² (coincident faces facing each other): those "
             "faces are inside the body and are left out of the wetted area"
             % (self.source or "model", what, area))

    @property
    def length(self):
        """Overall length along x (m)."""
        return float(self.hi[0] - self.lo[0])

    @property
    def x_mid(self):
        """Middle of the length: the default x_ref."""
        return float(0.5 * (self.lo[0] + self.hi[0]))

    def volume(self):
        """Enclosed volume (m³), exact for closed meshes (weighted: Σ w_i V_i)."""
        if self.weight is None:
            return signed_volume(self.vertices, self.faces, self.origin)
        r = self.vertices[self.faces] - self.origin
        v = np.einsum("ij,ij->i", r[:, 0], np.cross(r[:, 1], r[:, 2])) / 6.0
        return float(v @ self.weight)

    def height_range(self, plane):
        """(lowest, highest) signed height s = (r − p)·k of the solid's vertices."""
        p, k = plane.point, plane.normal
        v = self.vertices
        # Elementwise: cheaper than a matrix product that builds the (N, 3) differences.
        s = (v[:, 0] - p[0]) * k[0] + (v[:, 1] - p[1]) * k[1] + (v[:, 2] - p[2]) * k[2]
        return float(s.min()), float(s.max())

    #: Above this many triangles the body keeps its prefix sums (:attr:`cum`) only at the
    #: boundaries of the tree's leaves (``cum_stride`` triangles apart), not all of them.
    LEAF_SUMS_MIN = 500_000

    #: Above this many triangles the upright index keeps not all its prefix sums (248
    #: bytes per triangle) but every UPRIGHT_STRIDE-th row: a table's rows are summed
    #: from the checkpoint before them (:meth:`upright_sums`), bit for bit the same.
    UPRIGHT_SUMS_MAX = 500_000
    UPRIGHT_STRIDE = 64

    def upright_index(self):
        """The cached index of upright tables (see :func:`trihydro.hydro.kernel.upright_table`).

        Returns a dict with ``zmin, zmid, zmax`` (T,) (each triangle's lowest, middle and
        highest vertex), ``order`` (triangles by ``zmid``) and, up to
        :attr:`UPRIGHT_SUMS_MAX` triangles, ``cum`` (T + 1, 31) (prefix sums of their
        moments in that order); above it only every :attr:`UPRIGHT_STRIDE`-th row of
        them, ``ckpt`` (4 bytes a triangle instead of 248), from which a table's rows
        are summed again exactly. The triangles that a draft cuts are rolled to start at
        their lone vertex when the table is made (only those: a copy of all the
        triangles rolled both ways would cost 192 bytes per triangle).
        """
        if self._upright is None:
            z = self.tris[:, :, 2]
            zs = np.sort(z, axis=1)
            order = np.argsort(zs[:, 1], kind="stable")
            ix = dict(zmin=zs[:, 0], zmid=zs[:, 1], zmax=zs[:, 2], order=order)
            if len(order) <= self.UPRIGHT_SUMS_MAX:
                ix["cum"] = moment_prefix(self.tris, self.origin, self.weight,
                                           self.area_weight, order=order)
            else:
                ix["ckpt"] = moment_prefix(self.tris, self.origin, self.weight,
                                            self.area_weight, order=order,
                                            stride=self.UPRIGHT_STRIDE)
            self._upright = ix
        return self._upright

    def upright_sums(self, rows):
        """Rows ``rows`` (D,) of the upright prefix sums, shape (D, 31): from the cached
        ``cum`` where the index keeps it, else summed again (the same chunks, the same
        bits)."""
        ix = self.upright_index()
        if "cum" in ix:
            return ix["cum"][rows]
        return prefix_rows(ix["ckpt"], self.UPRIGHT_STRIDE, rows, self.tris, self.origin,
                            self.weight, self.area_weight, order=ix["order"])


class Body(Solid):
    """A floating object: its components, and the merged hulls as a :class:`Solid`.

    Parameters
    ----------
    components : list of Component
    source : str, optional
        File it came from.
    meta : dict, optional
        Document data a loader found (for example a light ship in .3dm user text).
    notes : list of str, optional
        Notes from the loader; the components' own notes are added.
    check : bool
        Look for tanks or compartments of one name, hulls that overlap or surfaces that
        cross, and spaces outside the hulls (default). False only for a body made of
        hulls that another body has checked already, together.
    """

    def __init__(self, components, source=None, meta=None, notes=None, check=True):
        self.components = list(components)
        self.meta = dict(meta or {})
        self.notes = list(notes or [])
        for c in self.components:
            self.notes.extend(c.notes)
        if check:
            check_space_names(self.components, source or "model")
        hulls = self.hulls
        if not hulls:
            held = ", ".join('"%s" (%s)' % (c.name, c.role) for c in self.components) or "nothing"
            raise TrihydroError("%s: no component has the role hull; the model holds %s"
                                % (source or "model", held))
        Solid.__init__(self, hulls, source)
        if check:
            common = self._overlaps(hulls)
            self._crossings(hulls)
            self._common_faces(common)
            check_spaces(self)               # tanks inside the hulls, not overlapping
        else:
            self.__dict__.pop("_morton", None)

    def _crossings(self, hulls):
        """Hull surfaces that cross: one shell through itself, or two shells (of one
        component or of two) through each other (see
        :func:`trihydro.geometry.intersect.find_intersections`). A note for each, and
        the crossing points must stay above water."""
        from ..geometry.intersect import find_intersections
        soffs = np.cumsum([0] + [int(c.shell.max()) + 1 if hasattr(c, "shell") else 1
                                 for c in hulls])
        shell = np.concatenate([getattr(c, "shell", np.zeros(len(c.faces), np.int64)) + o
                                for c, o in zip(hulls, soffs[:-1])])[self.face_order]
        part_of = np.repeat(np.arange(len(hulls)), np.diff(soffs))
        closed = np.array([not len(c.open_edges) for c in hulls])[part_of]
        found = find_intersections(self.tris, self.faces, shell, closed=closed,
                                   codes=self.__dict__.pop("_morton", None))
        self.crossings.extend(crossing_records(found, part_of, soffs, self.part_names,
                                               self.source or "model", self.notes))

    def _overlaps(self, hulls):
        """Closed shells of different hull components (or of one, side by side) whose
        volumes intersect: a note, and features that must stay above water. Returns the
        pairs found only by their common faces, [(a, b, what, points, area)], for
        :meth:`_common_faces`."""
        offs = np.cumsum([0] + [len(c.vertices) for c in hulls])
        soffs = np.cumsum([0] + [int(c.shell.max()) + 1 if hasattr(c, "shell") else 1
                                 for c in hulls])
        if soffs[-1] < 2:
            return []
        faces = np.concatenate([c.faces + o for c, o in zip(hulls, offs[:-1])])
        shell = np.concatenate([getattr(c, "shell", np.zeros(len(c.faces), np.int64)) + o
                                for c, o in zip(hulls, soffs[:-1])])
        part_of = np.repeat(np.arange(len(hulls)), np.diff(soffs))
        S = int(soffs[-1])
        closed = np.ones(S, bool)
        for i, c in enumerate(hulls):
            if len(c.open_edges):
                closed[soffs[i]:soffs[i + 1]] = False       # open hulls: no inside to test
        lo, hi = shell_boxes(self.vertices, faces, shell, S)
        size = float(np.ptp(self.vertices, axis=0).max()) or 1.0
        pairs = []
        for a, b in box_overlap_pairs(lo, hi, 1e-9 * size):
            if not (closed[a] and closed[b]):
                continue
            if part_of[a] == part_of[b]:
                # Nesting inside one component was decided by its shells (voids, roles).
                e = 1e-9 * size
                if (np.all(lo[a] >= lo[b] - e) and np.all(hi[a] <= hi[b] + e)) or \
                        (np.all(lo[b] >= lo[a] - e) and np.all(hi[b] <= hi[a] + e)):
                    continue
            pairs.append((a, b))
        if not pairs:
            return []

        def overlap(a, b):
            pa, pb = part_of[a], part_of[b]
            if pa != pb:
                return 'components "%s" and "%s" overlap' % (
                    self.part_names[min(pa, pb)], self.part_names[max(pa, pb)])
            return ('shells %d and %d of component "%s" overlap'
                    % (a - soffs[pa], b - soffs[pa], self.part_names[pa]))

        found = overlapping_shells(self.vertices, faces, shell, pairs)
        seen = {(min(a, b), max(a, b)) for a, b, _, _ in found}
        # Shells whose every vertex lies on the other's surface (a hull given twice, two
        # that share a bottom and sides) overlap where their faces coincide facing the
        # same way (see _common_faces).
        want = {(min(a, b), max(a, b)) for a, b in pairs} - seen
        common = []
        if want:
            sel = np.isin(shell, sorted({x for ab in want for x in ab}))
            common = [(a, b, overlap(a, b), pts, area) for (a, b), (pts, area) in sorted(
                coplanar_overlaps(self.vertices, faces[sel], shell[sel]).items())
                if (a, b) in want]
        if not found:
            return common
        pts, part, other, items = [], [], [], []
        for a, b, inside, sampled in found:
            pa, pb = part_of[a], part_of[b]
            z = self.vertices[inside, 2]
            what = overlap(a, b)
            items.append((what, self.vertices[inside], "%s: %s: %d vertices of one lie inside "
                          "the other%s, between z = %.4g and %.4g m, first at %s; their "
                          "common volume counts twice, which is an error once it is under "
                          "water" % (self.source or "model", what, len(inside),
                                     " (vertices sampled)" if sampled else "", z.min(),
                                     z.max(), _fmt(self.vertices[inside[0]]))))
            pts.append(inside)
            part.append(np.full(len(inside), pa))
            other.append(np.full(len(inside), pb))
        pair_notes(self.notes, self.source or "model", items, "shells overlap (vertices of "
                   "one inside the other)", "; their common volume counts twice, which is an "
                   "error once it is under water")
        ids = np.concatenate(pts)
        self.dry_edges = np.concatenate([self.dry_edges, np.stack([ids, ids], axis=1)])
        self.dry_kind = np.concatenate([self.dry_kind, np.ones(len(ids), np.int64)])
        self.dry_part = np.concatenate([self.dry_part] + part)
        self.dry_other = np.concatenate([self.dry_other] + other)
        return common

    def _common_faces(self, common):
        """Overlapping shells found by their common faces (:func:`coplanar_overlaps`):
        a note, and the corners of those faces must stay above water. Checked after the
        crossings, so that shells that also cross are said to cross first."""
        items = []
        for a, b, what, pts, area in common:
            low = pts[np.argmin(pts[:, 2])]
            items.append((what, pts, "%s: %s: their faces coincide facing the same way over "
                          "%.6g m² (z = %.4g to %.4g m, the lowest at %s), so their common "
                          "volume counts twice, which is an error once it is under water"
                          % (self.source or "model", what, area, pts[:, 2].min(),
                             pts[:, 2].max(), _fmt(low))))
            self.crossings.append({
                "what": what, "points": pts,
                "under": "their common faces have %d corners under it",
                "why": "their common volume would count twice; make them touch without "
                       "overlapping, or join them into one closed mesh"})
        pair_notes(self.notes, self.source or "model", items, "shells overlap (their faces "
                   "coincide facing the same way)", ", so their common volume counts twice, "
                   "which is an error once it is under water")

    @property
    def hulls(self):
        return [c for c in self.components if c.role == "hull"]

    @property
    def tanks(self):
        return [c for c in self.components if c.role == "tank"]

    def component(self, name):
        for c in self.components:
            if c.name == name:
                return c
        raise TrihydroError("%s: no component named %r (have: %s)" % (
            self.source or "model", name, ", ".join(c.name for c in self.components)))

    def to_payload(self, units="m"):
        """The CAD ↔ engine JSON payload ``{"units", "components": [...]}``."""
        return {"units": units, "components": [c.to_payload() for c in self.components]}

    def __repr__(self):
        return "Body(%s)" % ", ".join(repr(c) for c in self.components)


def _prefix(m):
    """Prefix sums with a leading zero row: out[i] = Σ_{j<i} m[j], shape (T + 1, C)."""
    out = np.zeros((len(m) + 1, m.shape[1]))
    np.cumsum(m, axis=0, out=out[1:])
    return out
