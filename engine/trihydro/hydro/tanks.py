"""Tanks: the fluid's free surface at any attitude and its properties (:mod:`.calibration`).

A tank is a closed triangle mesh with the role ``tank`` (METHOD.md §5). Its fluid fills
the part of the tank below a *free surface*: a plane parallel to the sea's waterplane
(the same upward normal k), placed so that the volume under it is the fluid's volume.
Everything below is exact for the polyhedron, from the same surface moments as the hull
kernel (:mod:`trihydro.geometry.moments`).

Integrals (u = r − p relative to a point p of the surface plane, z′ = u·k, n the outward
normal, S the tank surface below the plane, C the free surface, Ω the fluid):

    V            = ∫_S z′ n_z′ dA                         (divergence theorem, C has z′ = 0)
    ∫_Ω u dV     = w − ½ (w·k) k,   w = ∫_S u z′ n_z′ dA
    A_fs         = ∫_C dA = −∫_S n_z′ dA                  (∮ n dA = 0 over S ∪ C)
    ∫_C u dA     = −P ∫_S u n_z′ dA,   ∫_C u uᵀ dA = −P (∫_S u uᵀ n_z′ dA) P,   P = I − k kᵀ

and dV/d(offset) = A_fs, which drives a safeguarded Newton solve for the offset. With a
permeability μ (the fraction of the tank's moulded volume that holds fluid) the fluid
volume is μ times the moulded volume under the surface, its centre that of the moulded
region, and the free-surface moments are ρ_f μ i (so that the shift of the fluid's centre
and the free-surface moment stay consistent; with μ = 1, the usual ρ_f i).

**Sounding convention.** A tank's sounding pipe is a vertical line of the body (parallel
to body z) through a point (x_p, y_p), by default the tank's volume centroid. Its *foot*
is the lowest point of the tank's surface on that line, its *head* the highest. The
sounding is the height along the pipe from the foot to where the free surface crosses the
pipe; the ullage is from that crossing up to the head: ullage = (head − foot) − sounding.
At the upright attitude the sounding is the fluid's level above the tank bottom under the
pipe (IMO sounding tables: measured from the tank bottom).
"""
from __future__ import annotations

import math
import re

import numpy as np

from .body import Solid
from ..geometry.clip import chain_loops, clip_below
from ..constants import MAX_DENSITY, RHO_FRESH, RHO_SEA
from ..errors import ConvergenceError, TrihydroError
from ..geometry.moments import contraction, k_moments_in_frame, moments_k_cm, triangle_moments
from ..geometry.plane import Plane, normal_from_angles, plane_frame
from ..geometry.tree import morton_order, ranges_to_indices

#: Named fluids and their densities (t/m³). Names are matched case-insensitively, with
#: spaces, hyphens and underscores alike. Real bunkers vary: give a number when known.
FLUIDS = {
    "sea water": RHO_SEA,
    "water ballast": RHO_SEA,
    "fresh water": RHO_FRESH,
    "fuel oil": 0.950,
    "heavy fuel oil": 0.991,
    "marine diesel oil": 0.890,
    "diesel": 0.850,
    "diesel oil": 0.850,
    "marine gas oil": 0.850,
    "lube oil": 0.900,
    "lubricating oil": 0.900,
}
_ALIASES = {"sw": "sea water", "seawater": "sea water", "ballast": "water ballast",
            "wb": "water ballast", "fw": "fresh water", "freshwater": "fresh water",
            "water": "fresh water", "fo": "fuel oil", "hfo": "heavy fuel oil",
            "mdo": "marine diesel oil", "do": "diesel oil", "mgo": "marine gas oil",
            "gas oil": "marine gas oil", "lo": "lube oil", "lub oil": "lube oil"}

#: Relative volume tolerance of the free-surface solve.
RTOL = 1e-12


def _norm_name(name):
    return re.sub(r"[\s_\-]+", " ", str(name).strip().lower())


def fluid_density(value, where="fluid"):
    """Density (t/m³) of a named fluid (see :data:`FLUIDS`) or of a number.

    Raises :class:`TrihydroError` naming ``where`` for an unknown name or a density that
    is not positive.
    """
    if isinstance(value, bool):
        raise TrihydroError("%s: expected a fluid name or a density in t/m³, got %r"
                            % (where, value))
    if isinstance(value, (int, float, np.floating, np.integer)):
        rho = float(value)
    else:
        key = _norm_name(value)
        key = _ALIASES.get(key, key)
        if key not in FLUIDS:
            try:
                rho = float(value)
            except (TypeError, ValueError):
                raise TrihydroError("%s: unknown fluid %r (known: %s; or give a density "
                                    "in t/m³)" % (where, value, ", ".join(sorted(FLUIDS))))
        else:
            rho = FLUIDS[key]
    if not (rho > 0 and math.isfinite(rho)):
        raise TrihydroError("%s: the density must be a positive number of t/m³ (got %r)"
                            % (where, value))
    check_density_unit(rho, where)
    return rho


def check_density_unit(rho, where, option=None):
    """Refuse a density above MAX_DENSITY, 25 t/m³ (denser than any fluid or water): a value
    in kg/m³. ``option`` (say ``--rho``) adds the corrected value to the message."""
    if rho > MAX_DENSITY:
        raise TrihydroError("%s: density %g t/m³ is not plausible; densities are in t/m³ "
                            "(sea water %g), not kg/m³%s"
                            % (where, rho, RHO_SEA, "" if option is None else
                               " (give %s %g)" % (option, rho / 1000.0)))


# ---------------------------------------------------------------------------------------
# Fluid states

class FluidState:
    """The fluid of one tank at one attitude (body axes, m, m², m³, m⁴, t, t·m).

    Attributes
    ----------
    tank : str
    status : {"empty", "partial", "full", "solid"}
        ``solid``: treated as solid at a fixed centre (a nominally full tank, or one
        whose free surface is switched off).
    normal : ndarray, shape (3,)
        The upward normal k the surface was solved for.
    plane : Plane or None
        The free surface (None for an empty or full tank).
    volume, moulded_volume : float
        Fluid volume (μ × moulded) and the tank's moulded volume under the surface.
    mass : float
        ρ_f × volume.
    cog : ndarray, shape (3,)
        The fluid's centre of gravity.
    area : float
        Free-surface area A_fs.
    centroid : ndarray, shape (3,)
        Centroid of the free surface.
    it, il, ixy : float
        Second moments of the free surface about its own centroid, in the plane's frame:
        ``it`` = ∫ y′² dA about the longitudinal axis e1, ``il`` = ∫ x′² dA about the
        transverse axis e2, ``ixy`` = ∫ x′ y′ dA.
    fsm_t, fsm_l : float
        Free-surface moments ρ_f μ i_T and ρ_f μ i_L (t·m).
    density, permeability : float
    iterations : int
        Kernel evaluations the solve took.
    """

    __slots__ = ("tank", "status", "normal", "plane", "volume", "moulded_volume", "mass",
                 "cog", "area", "centroid", "it", "il", "ixy", "fsm_t", "fsm_l", "density",
                 "permeability", "iterations", "segments", "keys", "_loops")

    def loops(self):
        """Free-surface loops: list of closed polylines, each shape (n, 3), body axes.

        Counter-clockwise seen from above the surface. Empty for an empty, full or solid
        tank.
        """
        if self._loops is None:
            if self.segments is None or not len(self.segments):
                self._loops = []
            else:
                loops, _ = chain_loops(self.segments, self.keys)
                self._loops = [lp for lp in loops if len(lp) >= 3]
        return self._loops

    def as_dict(self):
        """A JSON-ready dict of the state (without the loops)."""
        d = {"tank": self.tank, "status": self.status,
             "volume": float(self.volume), "mass": float(self.mass),
             "lcg": float(self.cog[0]), "tcg": float(self.cog[1]), "vcg": float(self.cog[2]),
             "free_surface_area": float(self.area), "it": float(self.it),
             "il": float(self.il), "ixy": float(self.ixy), "fsm_t": float(self.fsm_t),
             "fsm_l": float(self.fsm_l), "density": self.density,
             "permeability": self.permeability}
        d["free_surface"] = None if self.plane is None else self.plane.as_dict()
        return d

    def __repr__(self):
        return ("FluidState(%r, %s, V=%.6g m3, m=%.6g t, G=%s, A_fs=%.6g, i_T=%.6g)"
                % (self.tank, self.status, self.volume, self.mass,
                   np.round(self.cog, 6).tolist(), self.area, self.it))


def fluid_state(tank, status, normal, volume_m, cog, density, permeability, plane=None,
                area=0.0, centroid=None, it=0.0, il=0.0, ixy=0.0, iterations=0, segments=None,
                keys=None):
    """A :class:`FluidState` from the moulded volume V_m under a tank's free surface (m³)
    and its centre: V = μ V_m, m = ρ_f V, FSM_T = ρ_f μ i_T."""
    st = FluidState()
    mu = permeability
    st.tank, st.status, st.normal, st.plane = tank, status, np.asarray(normal, float), plane
    st.moulded_volume = float(volume_m)
    st.volume = float(mu * volume_m)
    st.density, st.permeability = float(density), float(mu)
    st.mass = st.density * st.volume
    st.cog = np.asarray(cog, float)
    st.area = float(area)
    st.centroid = st.cog.copy() if centroid is None else np.asarray(centroid, float)
    st.it, st.il, st.ixy = float(it), float(il), float(ixy)
    st.fsm_t = st.density * mu * st.it
    st.fsm_l = st.density * mu * st.il
    st.iterations = int(iterations)
    st.segments, st.keys, st._loops = segments, keys, None
    return st


# ---------------------------------------------------------------------------------------
# The vectorised free-surface kernel over a group of tanks

# Cut triangles by their wet-vertex code w0 + 2 w1 + 4 w2: the roll that brings the vertex
# alone on its side first (cyclic: orientation kept), and whether that vertex is dry.
_ROLL = np.array([[0, 1, 2], [0, 1, 2], [1, 2, 0], [2, 0, 1],
                  [2, 0, 1], [1, 2, 0], [0, 1, 2], [0, 1, 2]])
_LONE_DRY = np.array([False, False, False, True, False, True, True, False])
# Codes whose whole triangle's moments are in the sum (wet, or two wet vertices).
_WHOLE = np.array([False, False, False, True, False, True, True, True])


def _sum_sorted_cm(group, cols, n):
    """:func:`_sum_sorted` for component-major columns (C_rows, R) -> (n, C_rows)."""
    out = np.zeros((n, cols.shape[0]))
    if len(group):
        starts = np.flatnonzero(np.concatenate([[True], group[1:] != group[:-1]]))
        out[group[starts]] = np.add.reduceat(cols, starts, axis=1).T
    return out


def _sum_sorted(group, rows, n):
    """Row sums per group, ``group`` sorted: out[g] = Σ rows[group == g] -> (n, C).

    Each group's rows are summed on their own (no running sum across groups), so one
    tank's round-off never leaks into another's.
    """
    out = np.zeros((n, rows.shape[1]))
    if len(group):
        starts = np.flatnonzero(np.concatenate([[True], group[1:] != group[:-1]]))
        out[group[starts]] = np.add.reduceat(rows, starts, axis=0)
    return out


class _Classes:
    """The classification of a group's triangles at one evaluation, kept for the next.

    ``wet`` (N,) vertex signs; ``mom`` (n, 31) summed moments of the whole triangles
    (those under the surface, and the ones with two wet vertices, whose dry tip is
    subtracted); ``tip`` (C,) the cut triangles, sorted, with ``g`` (3, C) their vertices
    rolled to put the lone one first, ``lone_dry`` and ``tip_tank``.
    """

    __slots__ = ("wet", "mom", "tip", "g", "lone_dry", "tip_tank", "patches")


def _code(wet, f):
    """Wet-vertex code w0 + 2 w1 + 4 w2 of triangles f (F, 3): 0 dry, 7 wet, else cut."""
    w = wet.view(np.int8)
    return w[f[:, 0]] + 2 * w[f[:, 1]] + 4 * w[f[:, 2]]


class _Eval:
    """Moments of the fluid of each tank of a group under planes of one normal k."""

    __slots__ = ("volume", "cog", "area", "centroid", "it", "il", "ixy", "seg", "keys",
                 "seg_tank")


class TankGroup:
    """Several tanks solved together for one normal k (all share the sea's attitude).

    (``PATCHES``: a fresh evaluation at least every so many patched ones.)

    One kernel evaluation handles every tank of the group at once: vertex heights; the
    fully wet triangles, summed from their precomputed moments (whole blocks of them at
    a time); and the triangles the free surfaces cut, each as "tip" or "whole − tip"
    (one small triangle per cut triangle). The next evaluation (a Newton step, or the next
    iterate of a solver at a nearby attitude) keeps that classification, patched around
    the few vertices that changed side, and recomputes only the tips.

    Parameters
    ----------
    tanks : list of Tank
    """

    PATCHES = 32

    def __init__(self, tanks, block=8):
        self.tanks = list(tanks)
        n = len(self.tanks)
        if not n:
            raise TrihydroError("TankGroup: no tanks")
        self.origins = np.array([t.origin for t in self.tanks])           # (n, 3)
        vrel = [t.vertices - t.origin for t in self.tanks]
        nv = np.array([len(v) for v in vrel])
        self.voff = np.concatenate([[0], np.cumsum(nv)])
        self.vrel = np.concatenate(vrel)                                   # (N, 3)
        self.vrel_cm = np.ascontiguousarray(self.vrel.T)                  # (3, N)
        self.vtank = np.repeat(np.arange(n), nv)
        self.nv_total = int(self.voff[-1])
        # Each tank's triangles in Morton order, cut into blocks of ``block``: a block
        # wholly under the surface adds its summed moments; only the blocks the surface
        # crosses are looked at triangle by triangle (a one-level tree, vectorised).
        faces, bstart, btank = [], [], []
        t0 = 0
        for i, (t, o) in enumerate(zip(self.tanks, self.voff[:-1])):
            f = t.faces[morton_order(t.vertices[t.faces].mean(axis=1))] + o
            faces.append(f)
            st = np.arange(0, len(f), block)
            bstart.append(st + t0)
            btank.append(np.full(len(st), i))
            t0 += len(f)
        self.faces = np.concatenate(faces)
        self.ttank = np.concatenate([np.full(len(f), i) for i, f in enumerate(faces)])
        self.tris = self.vrel[self.faces]                                  # (T, 3, 3)
        # Moments about each tank's own origin (vertices are relative to it).
        self.mom = np.ascontiguousarray(triangle_moments(self.tris))       # (T, 31)
        self.bstart = np.concatenate(bstart)
        self.bend = np.append(self.bstart[1:], len(self.faces))
        self.btank = np.concatenate(btank)
        self.bmom = np.add.reduceat(self.mom, self.bstart, axis=0)          # (B, 31)
        tlo = np.minimum.reduceat(self.tris.min(axis=1), self.bstart, axis=0)
        thi = np.maximum.reduceat(self.tris.max(axis=1), self.bstart, axis=0)
        self.bcentre = 0.5 * (tlo + thi)
        self.bhalf = 0.5 * (thi - tlo)
        self.eps = 1e-12 * max(float(np.abs(self.vrel).max()), 1.0)
        # Vertex -> triangles (CSR), for patching a classification.
        fl = self.faces.ravel()
        self.vt_tri = np.argsort(fl, kind="stable") // 3
        self.vt_ptr = np.concatenate([[0], np.cumsum(np.bincount(fl, minlength=self.nv_total))])
        self.patch_max = max(64, self.nv_total // 10)
        self._cache = None
        self.full = self.cheap = 0           # evaluations done afresh / from the last one

    def __len__(self):
        return len(self.tanks)

    def extent(self, k):
        """Lowest and highest vertex height along k of each tank, about its origin: (n,), (n,)."""
        s = self.vrel @ k
        return (np.minimum.reduceat(s, self.voff[:-1]), np.maximum.reduceat(s, self.voff[:-1]))

    def evaluate(self, k, d, segments=False):
        """Fluid moments of every tank under the plane through origin + d·k, normal k.

        Parameters
        ----------
        k : ndarray, shape (3,)
            Unit upward normal.
        d : ndarray, shape (n,)
            Offset of each tank's surface plane along k from the tank's origin (m).
        segments : bool
            Keep the free-surface segments (for loops).

        Returns
        -------
        _Eval with arrays ``volume`` (n,) (moulded), ``cog`` (n, 3), ``area`` (n,),
        ``centroid`` (n, 3), ``it``, ``il``, ``ixy`` (n,), body axes.
        """
        n = len(self.tanks)
        s = self.vrel @ k - d[self.vtank]
        wet = s < 0.0                          # the clip rule: wet iff s < 0
        cl = self._cache
        if not segments and cl is not None:
            # Since the last evaluation few vertices (often none) changed side: keep its
            # classification of the triangles, and patch the few around those vertices.
            if not np.array_equal(wet, cl.wet):
                cl = self._patch(cl, wet)
            if cl is not None:
                self._cache = cl
                self.cheap += 1
                c = cl.mom @ contraction(k)
                if len(cl.tip):
                    c += _sum_sorted_cm(cl.tip_tank, self._tips(cl.g, s, cl.lone_dry, k), n)
                ev = _Eval()
                ev.seg = ev.keys = ev.seg_tank = None
                self._moments_to_plane(c, k, d, ev)
                return ev
        self.full += 1
        # Blocks wholly under their tank's surface; the ones it crosses.
        sc = self.bcentre @ k - d[self.btank]
        r = self.bhalf @ np.abs(k)
        below = sc + r < -self.eps
        near = ~below & (sc - r <= self.eps)
        mom = _sum_sorted(self.btank[below], self.bmom[below], n)
        idx = ranges_to_indices(self.bstart[near], self.bend[near])
        fc = self.faces[idx]
        code = _code(wet, fc)
        whole = idx[code == 7]
        cut = (code != 0) & (code != 7)
        idx, fc, code = idx[cut], fc[cut], code[cut]
        lone_dry = _LONE_DRY[code]
        # A triangle with two wet vertices is whole minus its dry tip (subtracted below).
        whole = np.concatenate([whole, idx[lone_dry]])
        whole.sort()
        if len(whole):
            mom += _sum_sorted(self.ttank[whole], self.mom[whole], n)
        c = mom @ contraction(k)                                   # (n, 10)
        ev = _Eval()
        ev.seg = ev.keys = ev.seg_tank = None
        cl = _Classes()
        cl.wet, cl.mom, cl.tip, cl.lone_dry, cl.tip_tank = wet, mom, idx, lone_dry, self.ttank[idx]
        cl.g = np.take_along_axis(fc, _ROLL[code], axis=1).T                  # (3, C)
        cl.patches = 0
        self._cache = cl
        if len(idx):
            c += _sum_sorted_cm(cl.tip_tank, self._tips(cl.g, s, lone_dry, k), n)
            if segments:
                _, seg, keys, _, ssrc = clip_below(self.tris[idx], s[fc], fc, self.nv_total,
                                                   return_index=True)
                ev.seg_tank = self.ttank[idx[ssrc]]
                ev.seg = seg + self.origins[ev.seg_tank][:, None, :]
                ev.keys = keys
        self._moments_to_plane(c, k, d, ev)
        return ev

    def _patch(self, cl, wet):
        """The classification of the last evaluation, updated for a new ``wet``.

        Only the triangles around the vertices that changed side can change class: their
        whole-triangle moments move in or out of the sum, and they leave or join the list
        of cut triangles. None when too many vertices changed (a fresh evaluation is then
        cheaper), and every ``PATCHES`` patches, so that round-off cannot build up in the
        running sum.
        """
        ch = np.flatnonzero(wet != cl.wet)
        if len(ch) > self.patch_max or cl.patches >= self.PATCHES:
            return None
        X = np.unique(self.vt_tri[ranges_to_indices(self.vt_ptr[ch], self.vt_ptr[ch + 1])])
        f = self.faces[X]
        old, new = _code(cl.wet, f), _code(wet, f)
        n = len(self.tanks)
        out = _Classes()
        out.wet, out.patches = wet, cl.patches + 1
        gain = X[_WHOLE[new] & ~_WHOLE[old]]
        lose = X[_WHOLE[old] & ~_WHOLE[new]]
        out.mom = (cl.mom + _sum_sorted(self.ttank[gain], self.mom[gain], n)
                   - _sum_sorted(self.ttank[lose], self.mom[lose], n))
        # Cut triangles: the old ones outside X, and those of X that are cut now.
        pos = np.minimum(np.searchsorted(X, cl.tip), len(X) - 1)
        keep = X[pos] != cl.tip
        cut = (new != 0) & (new != 7)
        tip = np.concatenate([cl.tip[keep], X[cut]])
        g = np.concatenate([cl.g[:, keep],
                            np.take_along_axis(f[cut], _ROLL[new[cut]], axis=1).T], axis=1)
        lone_dry = np.concatenate([cl.lone_dry[keep], _LONE_DRY[new[cut]]])
        order = np.argsort(tip, kind="stable")         # by triangle, hence by tank
        out.tip, out.g, out.lone_dry = tip[order], g[:, order], lone_dry[order]
        out.tip_tank = self.ttank[out.tip]
        return out

    def _tips(self, g, s, lone_dry, k):
        """k-contracted moments of the wet parts of cut triangles, component-major (10, C).

        ``g`` (3, C) are the vertex indices of each cut triangle rolled (cyclically, so
        orientation is kept) to put first the vertex alone on its side of the plane: the
        tip (a, p_ab, p_ac) at it, p_ab = a + s_a/(s_a − s_b) (b − a), is cut off. With one
        wet vertex the tip is the wet part; with two, the wet part is the whole triangle
        (added from the precomputed moments) minus the tip. Rows: ∫ n_z′, ∫ r_a n_z′ (3),
        ∫ r_a r_b n_z′ (6 pairs), exact for the flat tip (the hull kernel's moments,
        contracted with k: :func:`trihydro.geometry.moments.moments_k_cm`).
        """
        V = self.vrel_cm
        a, b, cc = V[:, g[0]], V[:, g[1]], V[:, g[2]]
        sa, sb, sc = s[g[0]], s[g[1]], s[g[2]]
        p = a + (sa / (sa - sb)) * (b - a)
        q = a + (sa / (sa - sc)) * (cc - a)
        return moments_k_cm(a, p, q, k, flip=lone_dry)

    def _moments_to_plane(self, c, k, d, ev):
        """Volume, centre, free-surface area and second moments (module docstring).

        ``c`` (n, 10) holds ∫ n_z′, ∫ r_a n_z′ and ∫ r_a r_b n_z′ (6 pairs) about each
        tank's origin. Everything is taken in the plane's frame Q (rows e1, e2, k), where
        the shift to the plane point (0, 0, d) only touches the k components:
        with u = r′ − d e_z′, ∫ u n_z′ = m1 − d m0 e_z′ and
        ∫ u uᵀ n_z′ = m2 − d (e_z′ m1ᵀ + m1 e_z′ᵀ) + d² m0 e_z′ e_z′ᵀ.
        """
        Q = plane_frame(k)
        m0, m1, m2 = k_moments_in_frame(c, Q)      # ∫ n_z′, ∫ r′_a n_z′, ∫ r′ r′ᵀ n_z′
        V = m1[:, 2] - d * m0                                     # ∫ z′ n_z′
        # ∫ u z′ n_z′ (the k column of ∫ u uᵀ n_z′)
        wx = m2[:, 0, 2] - d * m1[:, 0]
        wy = m2[:, 1, 2] - d * m1[:, 1]
        wz = m2[:, 2, 2] - 2.0 * d * m1[:, 2] + d * d * m0
        has_v = V > 0
        Vs = np.where(has_v, V, 1.0)
        loc = np.stack([wx / Vs, wy / Vs, d + 0.5 * wz / Vs], axis=1)
        loc[~has_v] = 0.0
        ev.volume = np.where(has_v, V, 0.0)
        ev.cog = self.origins + loc @ Q
        A = -m0
        has_a = A > 0
        As = np.where(has_a, A, 1.0)
        xf = np.where(has_a, -m1[:, 0] / As, 0.0)
        yf = np.where(has_a, -m1[:, 1] / As, 0.0)
        ev.area = np.where(has_a, A, 0.0)
        ev.centroid = self.origins + np.stack([xf, yf, d], axis=1) @ Q
        ev.il = np.where(has_a, -m2[:, 0, 0] - A * xf * xf, 0.0)
        ev.it = np.where(has_a, -m2[:, 1, 1] - A * yf * yf, 0.0)
        ev.ixy = np.where(has_a, -m2[:, 0, 1] - A * xf * yf, 0.0)

    def solve(self, k, moulded, d0=None, segments=False, rtol=RTOL, max_iter=100):
        """Free surfaces of normal k holding the moulded volumes ``moulded``.

        Safeguarded Newton on each tank's offset d with dV/dd = A_fs, bracketed by the
        tank's extent along k (V = 0 at the lowest vertex, the capacity at the highest);
        a step that leaves the bracket, or a zero area, falls back to bisection.
        Converged when |V − V_target| ≤ rtol·V_target (with a floor of 1e-14 of the
        capacity, the round-off of the moment sums).

        Parameters
        ----------
        k : array_like, shape (3,)
        moulded : ndarray, shape (n,)
            Target moulded volumes; each strictly between 0 and the tank's capacity.
        d0 : ndarray, shape (n,), optional
            Starting offsets (a warm start); default the middle of the extent.

        Returns
        -------
        d : ndarray, shape (n,)
            Converged offsets.
        ev : _Eval
            The moments at ``d``.
        iterations : int
        """
        k = np.asarray(k, float)
        k = k / np.linalg.norm(k)
        target = np.asarray(moulded, float)
        lo, hi = self.extent(k)
        caps = np.array([t.capacity for t in self.tanks])
        tol = np.maximum(rtol * target, 1e-14 * caps)
        a, b = lo.copy(), hi.copy()
        if d0 is None:
            d = 0.5 * (a + b)
        else:
            d = np.asarray(d0, float).copy()
            bad = ~((d > a) & (d < b))
            d[bad] = 0.5 * (a[bad] + b[bad])
        for it in range(1, max_iter + 1):
            ev = self.evaluate(k, d, segments)
            err = ev.volume - target
            done = np.abs(err) <= tol
            # Round-off floor: the bracket cannot shrink any further (V is continuous, so
            # the residual there is A_fs times a few ulps; more would be a wrong number).
            stuck = (((b - a) <= 8 * np.finfo(float).eps * np.maximum(np.abs(hi - lo), 1.0))
                     & (np.abs(err) <= 1e-9 * target))
            if np.all(done | stuck):
                return d, ev, it
            low = err < 0
            a = np.where(~done & low, d, a)
            b = np.where(~done & ~low, d, b)
            A = ev.area
            with np.errstate(divide="ignore", invalid="ignore"):
                step = d - err / np.where(A > 0, A, np.nan)
            ok = np.isfinite(step) & (step > a) & (step < b)
            d = np.where(done, d, np.where(ok, step, 0.5 * (a + b)))
        worst = int(np.argmax(np.abs(err) / np.maximum(target, 1e-300)))
        raise ConvergenceError(
            'tank "%s": the free surface did not converge in %d steps for the normal %s '
            "(volume %.12g m³ for a target of %.12g m³)"
            % (self.tanks[worst].name, max_iter, np.round(k, 9).tolist(),
               ev.volume[worst], target[worst]))


# ---------------------------------------------------------------------------------------
# One tank

class Tank:
    """A tank: a closed mesh that holds fluid, with its density, permeability and pipe.

    Parameters
    ----------
    component : Component
        Role ``tank``; must be closed.
    density : float or str, optional
        Fluid density (t/m³) or a fluid name; default the component's density.
    permeability : float, optional
        0 < μ ≤ 1; default the component's.
    pipe : array_like, shape (2,), optional
        (x, y) of the sounding pipe (m); default the tank's volume centroid.
    """

    def __init__(self, component, density=None, permeability=None, pipe=None):
        self.component = component
        self.name = component.name
        where = component.where()
        if component.role != "tank":
            raise TrihydroError("%s: is a %s, not a tank" % (where, component.role))
        if not component.is_closed:
            raise TrihydroError("%s: the tank has %d open edges; a tank must be a closed "
                                "surface to hold a fluid volume"
                                % (where, len(component.open_edges)))
        if density is None:
            density = component.density
        self.density = None if density is None else fluid_density(density, where)
        mu = component.permeability if permeability is None else permeability
        try:
            mu = float(mu)
        except (TypeError, ValueError):
            mu = float("nan")
        if not (0.0 < mu <= 1.0):
            raise TrihydroError("%s: permeability %r must be in (0, 1]" % (where, mu))
        self.permeability = mu
        self.vertices = component.vertices
        self.faces = component.faces
        self.lo = self.vertices.min(axis=0)
        self.hi = self.vertices.max(axis=0)
        self.origin = 0.5 * (self.lo + self.hi)
        self._group = TankGroup([self])
        # Full tank: a plane above everything.
        kz = np.array([0.0, 0.0, 1.0])
        top = float(self._group.extent(kz)[1][0]) + 1.0
        ev = self._group.evaluate(kz, np.array([top]))
        self.capacity = float(ev.volume[0])
        if not self.capacity > 0:
            raise TrihydroError("%s: the tank encloses no volume" % where)
        self.centroid = ev.cog[0].copy()
        self._solid = None
        self.set_pipe(pipe)
        self._warm = {}

    # -- geometry ----------------------------------------------------------------------

    @property
    def solid(self):
        """The tank as a kernel :class:`~trihydro.hydro.body.Solid` (built on first use)."""
        if self._solid is None:
            self._solid = Solid([self.component], self.component.source)
        return self._solid

    def set_pipe(self, pipe=None):
        """Set the sounding pipe (x, y); find its foot and head on the tank's surface."""
        if pipe is None:
            pipe = self.centroid[:2]
        x, y = (float(v) for v in pipe)
        hits = _vertical_hits(self.vertices, self.faces, x, y)
        if not len(hits):
            raise TrihydroError(
                '%s: the sounding pipe at (x, y) = (%.4g, %.4g) misses the tank (it spans '
                'x %.4g..%.4g, y %.4g..%.4g); give a pipe point inside it'
                % (self.component.where(), x, y, self.lo[0], self.hi[0], self.lo[1],
                   self.hi[1]))
        self.pipe = np.array([x, y])
        self.foot = float(hits.min())
        self.head = float(hits.max())

    @property
    def pipe_height(self):
        """Length of the sounding pipe inside the tank (head − foot, m)."""
        return self.head - self.foot

    @property
    def fluid_capacity(self):
        """Fluid volume when full: μ × moulded capacity (m³)."""
        return self.permeability * self.capacity

    def rho(self, density=None):
        """The density to use: ``density`` if given, else the tank's; an error if neither."""
        rho = self.density if density is None else density
        if rho is None:
            raise TrihydroError('%s: no fluid density: give one (a fluid name or t/m³)'
                                % self.component.where())
        return rho

    def surface_plane(self, sounding, heel=0.0, trim=0.0):
        """The free-surface plane of a sounding (m) at an attitude (degrees)."""
        return Plane([self.pipe[0], self.pipe[1], self.foot + float(sounding)],
                     normal_from_angles(heel, trim))

    # -- states ------------------------------------------------------------------------

    def state_at_plane(self, plane, density=None, permeability=None, segments=True):
        """The fluid under a given surface plane (any offset): a :class:`FluidState`."""
        rho, mu = self.rho(density), self.permeability if permeability is None else permeability
        k = plane.normal
        d = np.array([float((plane.point - self.origin) @ k)])
        lo, hi = self._group.extent(k)
        slack = 1e-12 * max(1.0, float(hi[0] - lo[0]))  # a plane at an end vertex, rounded
        if d[0] <= lo[0] + slack:
            return self._empty(k, rho, mu)
        if d[0] >= hi[0] - slack:
            return self._full(k, rho, mu)
        ev = self._group.evaluate(k, d, segments)
        return self._from_eval(ev, 0, k, d[0], rho, mu, 1)

    def state(self, normal=(0.0, 0.0, 1.0), moulded=None, fill=None, density=None,
              permeability=None, d0=None, segments=True, warm=True):
        """The fluid's state at an attitude for a given amount of fluid.

        Parameters
        ----------
        normal : array_like, shape (3,)
            The sea's upward normal k in body axes (see :mod:`trihydro.geometry.plane`).
        moulded : float, optional
            Moulded volume under the free surface (m³); or
        fill : float, optional
            Fraction of the capacity, 0..1.
        density, permeability : optional
            Overrides of the tank's.
        d0 : float, optional
            Starting offset along k from the tank's origin; default a warm start from
            the last solve of this tank (the plane through the last free-surface
            centroid, which changes the volume only at second order in the tilt).

        Returns
        -------
        FluidState
        """
        rho = self.rho(density)
        mu = self.permeability if permeability is None else permeability
        k = np.asarray(normal, float)
        k = k / np.linalg.norm(k)
        if moulded is None:
            if fill is None:
                raise TrihydroError("%s: give a fill or a volume" % self.component.where())
            moulded = float(fill) * self.capacity
        moulded = float(moulded)
        if moulded <= 0.0:
            return self._empty(k, rho, mu)
        if moulded >= self.capacity:
            return self._full(k, rho, mu)
        if d0 is None and warm and moulded in self._warm:
            d0 = float((self._warm[moulded] - self.origin) @ k)
        d, ev, it = self._group.solve(k, np.array([moulded]),
                                      None if d0 is None else np.array([d0]), segments)
        st = self._from_eval(ev, 0, k, d[0], rho, mu, it)
        if warm:
            self._warm = {moulded: st.centroid}
        return st

    def _empty(self, k, rho, mu):
        bottom = self.vertices[np.argmin(self.vertices @ k)]
        return fluid_state(self.name, "empty", k, 0.0, bottom, rho, mu)

    def _full(self, k, rho, mu):
        return fluid_state(self.name, "full", k, self.capacity, self.centroid, rho, mu)

    def solid_state(self, state):
        """A copy of ``state`` frozen as a solid weight (no free surface)."""
        return fluid_state(self.name, "solid", state.normal, state.moulded_volume,
                           state.cog, state.density, state.permeability)

    def _from_eval(self, ev, i, k, d, rho, mu, it):
        seg = keys = None
        if ev.seg is not None:
            sel = ev.seg_tank == i
            seg, keys = ev.seg[sel], ev.keys[sel]
        plane = Plane(self.origin + d * k, k)
        return fluid_state(self.name, "partial", k, ev.volume[i], ev.cog[i], rho, mu,
                           plane=plane, area=ev.area[i], centroid=ev.centroid[i],
                           it=ev.it[i], il=ev.il[i], ixy=ev.ixy[i], iterations=it,
                           segments=seg, keys=keys)

    # -- fills -------------------------------------------------------------------------

    def moulded_from_sounding(self, sounding):
        """Moulded volume at an upright sounding (m above the pipe foot)."""
        st = self.state_at_plane(self.surface_plane(float(sounding)), density=1.0,
                                 segments=False)
        return st.moulded_volume

    def sounding_from_moulded(self, moulded, heel=0.0, trim=0.0):
        """The sounding at the pipe of the free surface holding a moulded volume."""
        st = self.state(normal_from_angles(heel, trim), moulded=moulded, density=1.0,
                        segments=False, warm=False)
        if st.plane is None:
            return 0.0 if st.status == "empty" else self.pipe_height
        return _pipe_crossing(st.plane, self.pipe) - self.foot

    def __repr__(self):
        return "Tank(%r, capacity=%.6g m3, density=%s, permeability=%g)" % (
            self.name, self.capacity, self.density, self.permeability)


def _vertical_hits(vertices, faces, x, y):
    """z of the points where the body line (x, y, ·) meets the triangles: (H,)."""
    r = vertices[faces]
    x0, y0 = r[:, 0, 0], r[:, 0, 1]
    x1, y1 = r[:, 1, 0], r[:, 1, 1]
    x2, y2 = r[:, 2, 0], r[:, 2, 1]
    det = (y1 - y2) * (x0 - x2) + (x2 - x1) * (y0 - y2)
    ok = np.abs(det) > 1e-300
    ds = np.where(ok, det, 1.0)
    l0 = ((y1 - y2) * (x - x2) + (x2 - x1) * (y - y2)) / ds
    l1 = ((y2 - y0) * (x - x2) + (x0 - x2) * (y - y2)) / ds
    l2 = 1.0 - l0 - l1
    eps = 1e-12
    inside = ok & (l0 >= -eps) & (l1 >= -eps) & (l2 >= -eps)
    z = l0 * r[:, 0, 2] + l1 * r[:, 1, 2] + l2 * r[:, 2, 2]
    return z[inside]


def _pipe_crossing(plane, pipe):
    """z where the plane crosses the vertical body line through ``pipe`` (x, y)."""
    p, k = plane.point, plane.normal
    if abs(k[2]) < 1e-12:
        return float("nan")
    return float(p[2] - (k[0] * (pipe[0] - p[0]) + k[1] * (pipe[1] - p[1])) / k[2])
