"""Free-floating equilibrium: sinkage, heel and trim together (METHOD.md §4).

For a load of mass m and centre of gravity G the body floats where

    ρ V = m                       (force balance)
    (B − G) × k = 0               (B and G on one vertical: moment balance)

with V and B the displaced volume and centre of buoyancy under the waterplane (p, k).

The method
----------
Both conditions are the stationarity conditions of the potential energy of the floating
body at constant displacement. Per unit weight, and with the water surface as reference,

    U(k) = (G − B_V(k)) · k,

where B_V(k) is the centre of buoyancy under the plane of normal k whose offset makes the
displaced volume exactly m/ρ. Stable equilibria are the minima of U over the sphere of
normals. The solver therefore nests two exact steps:

1. **offset** (:func:`solve_offset`): for a normal k, the plane offset c (the plane is
   r·k = c + o·k, o the body's box centre) with V(c) = m/ρ. V(c) is continuous and
   non-decreasing, with V′(c) = A_wp, so a Newton step on c, kept inside a bracket
   [lowest vertex, highest vertex] and replaced by false position or bisection when it
   leaves it, always converges, whatever the waterplane does (splits, jumps, vanishes);
2. **tilt**: Newton on U over two rotation angles ω = (ω1, ω2) of the plane about its own
   axes e1, e2 through the waterplane centroid F (rotating about F keeps V to first order).
   With R = (B − G) in the plane's frame, R1 = R·e1, R2 = R·e2, h = R·k, the gradient and
   the Hessian are exact and analytic (the hydrostatic stiffness, from the waterplane's
   second moments about F, kernel quantities ``it, il, ixy``):

       ∇U = (R2, −R1),      H = [[ I_T/V + h,  −I_xy/V  ],
                                 [ −I_xy/V,     I_L/V + h ]]

   The diagonal terms are GM_T = BM_T − (G − B)·k and GM_L. H is the GM matrix of the
   attitude; where it is not positive definite (an unstable attitude) its eigenvalues are
   replaced by their absolute values, so the step still goes downhill. Each step is
   limited to ``max_step`` and backtracked until U decreases (Armijo) or the moment
   residual halves. A line search on U holds across waterplane jumps (deck edge going
   under, a side hull touching down), because U is continuous and its gradient is the
   continuous moment; only H jumps.

A stationary point that is not a minimum (an upright hull with GM < 0, G exactly above B)
is left along the direction of negative curvature, and a note says that the upright
equilibrium is unstable and which loll (or capsized) equilibrium was found.

Loads
-----
The solvers take any object with ``load.gravity(plane) -> (mass t, cog (3,))`` (see
:mod:`trihydro.stability.loads`). G may move with the plane (free fluids that keep their free
surfaces parallel to the sea): it is asked again at every iterate, so attitude and fluid
shift converge together. U stays the exact potential in that case, since a fluid's centre
of gravity, like B, moves in its own free surface to first order. A load may also have
``virtual_rise(plane) -> (2, 2)`` in metres, the free-surface matrix Σ ρ_f i_f / Δ in the
plane's frame (e1, e2), which is subtracted from H and from the reported GM values.
"""
from __future__ import annotations

import math
import weakref

import numpy as np

from .rootfind import illinois
from ..errors import ConvergenceError, TrihydroError, note
from ..constants import RHO_SEA
from ..hydro.dry import open_lid, open_sink_message, open_top
from ..hydro.kernel import check_open_edges, hydrostatics, wet_state
from ..hydro.references import draft_marks, perpendiculars
from .records import (Equilibrium, capsize_note, describe_load, is_capsized,
                      equilibria_items, plain_angle as _plain)  # noqa: F401
from .loads import FixedWeight
from ..geometry.plane import Plane

#: Relative force residual |ρV − m|/m at convergence.
TOL_FORCE = 1e-9
#: Lever residual |(B − G) × k| at convergence, as a fraction of the body's length.
TOL_LEVER = 1e-7
#: A GM eigenvalue within NEUTRAL × L of 0 (m) is neutral (round-off of an exactly neutral
#: direction, e.g. a cube's trim at its heeled equilibrium), not unstable.
NEUTRAL = 1e-9


# ---------------------------------------------------------------------------------------
# Small helpers

_VOLUMES = weakref.WeakKeyDictionary()


def body_volume(body):
    """``body.volume()``, cached per body (a sweep asks for it at every displacement)."""
    try:
        return _VOLUMES[body]
    except (KeyError, TypeError):
        pass
    v = body.volume()
    try:
        _VOLUMES[body] = v
    except TypeError:
        pass
    return v


class Counter:
    """Kernel calls of one solve: ``wet_state`` at a plane, counted."""

    def __init__(self, body):
        self.body = body
        self.origin = body.origin
        self.evaluations = 0
        self._volume = None

    @property
    def body_volume(self):
        """Enclosed volume of the hulls (m³), computed once per body."""
        if self._volume is None:
            self._volume = body_volume(self.body)
        return self._volume

    def plane(self, c, k):
        """The plane r·k = c + o·k (o the body's box centre), k a unit normal (3,)."""
        return Plane(self.origin + c * k, k)

    def __call__(self, plane):
        self.evaluations += 1
        return wet_state(self.body, plane, check=False)

    def offset(self, plane):
        """Offset c of a plane: (p − o)·k."""
        return float((plane.point - self.origin) @ plane.normal)


def normal_rad(phi, theta):
    """k = (−sin θ, sin φ cos θ, cos φ cos θ) for heel φ and trim θ in radians, shape (3,)."""
    ct = math.cos(theta)
    return np.array([-math.sin(theta), math.sin(phi) * ct, math.cos(phi) * ct])


def rotate_normal(k, frame, w):
    """Rotate k by the rotation vector ω = w[0] e1 + w[1] e2 (Rodrigues; ω ⊥ k).

    k′ = cos|ω| k + sin|ω| (ω̂ × k), and ω × k = −w0 e2 + w1 e1.
    """
    a = math.hypot(w[0], w[1])
    if a == 0.0:
        return k.copy()
    t = (-w[0] * frame[1] + w[1] * frame[0]) / a
    out = math.cos(a) * k + math.sin(a) * t
    return out / np.linalg.norm(out)


class OpenSink(TrihydroError):
    """At a normal, the water reaches an open edge before the volume wanted is displaced
    (:func:`solve_offset`); the free-floating solver tries other attitudes."""


def check_mass(body, mass, rho, what="load", volume=None, open_upright=True):
    """Raise unless 0 < mass < ρ·V_body (the body would sink); returns V_body (m³; of an
    open body, the volume below its lowest open edge, upright: ``open_lid``). Without
    ``open_upright`` an open body is not refused for its upright volume (the solver judges
    its open edges at the attitude it reaches)."""
    if not (isinstance(mass, (int, float, np.floating)) and math.isfinite(mass) and mass > 0):
        raise TrihydroError("%s: the mass must be a positive number of tonnes (got %r)"
                            % (what, mass))
    if not (math.isfinite(rho) and rho > 0):
        raise TrihydroError("the water density must be positive (got %r t/m3)" % rho)
    lid = open_lid(body)
    if lid is not None:
        vol = wet_state(body, lid, check=False).volume
        if open_upright and mass >= rho * vol * (1.0 - TOL_FORCE):
            raise TrihydroError(open_sink_message(body, what, mass / rho, vol, lid))
        return vol
    vol = body_volume(body) if volume is None else volume
    full = rho * vol
    if mass >= full * (1.0 - TOL_FORCE):
        raise TrihydroError(
            "%s: the body sinks: the mass %.6g t is not less than the fully submerged "
            "displacement rho*V = %.6g * %.6g = %.6g t of %s"
            % (what, mass, rho, vol, full, body.source or "the model"))
    return vol


# ---------------------------------------------------------------------------------------
# Step 1: the offset for a volume at a fixed normal

def solve_offset(ev, k, volume, c=None, state=None, tol=TOL_FORCE, max_iter=200):
    """Offset c of the plane of normal k that displaces ``volume``: V(c) = volume.

    Safeguarded Newton on f(c) = V(c) − volume with f′(c) = A_wp(c) ≥ 0. V is continuous
    and non-decreasing in c, zero with the plane at the lowest vertex (c + min s) and the
    whole volume at the highest (c + max s), so [c_lo, c_hi] brackets the root from the
    first evaluation. A Newton step that leaves the current bracket (or a zero waterplane
    area) is replaced by false position, or by bisection when that lands in the outer
    tenths of the bracket.

    Parameters
    ----------
    ev : Counter
    k : ndarray, shape (3,)
        Unit normal.
    volume : float
        Target volume (m³), 0 < volume < body volume.
    c : float, optional
        Starting offset (default 0: the plane through the box centre).
    state : WetState, optional
        The state at (c, k) if already computed.
    tol : float
        Relative tolerance on the volume.

    Returns
    -------
    (c, WetState)
    """
    if c is None:
        c = 0.0
    top = open_top(ev.body, k, ev.origin)
    if top is not None and c > top:
        # Above the lowest open edge the volume is unknown (a start that meets the volume
        # there is no answer): start at the top, where it is known.
        c, state = top, None
    st = state if state is not None else ev(ev.plane(c, k))
    tol_v = tol * volume
    br = None                         # bracket: f(a) < 0 < f(b)
    f = st.volume - volume
    for _ in range(max_iter):
        if abs(f) <= tol_v:
            return c, st
        if br is None:
            br = _Bracket(c, st, volume, ev.body_volume)
            if top is not None and c <= top:    # an open body: V is known up to the top
                lid = ev.plane(top, k)
                vmax = st.volume if c == top else ev(lid).volume
                if vmax < volume - tol_v:
                    raise OpenSink(open_sink_message(ev.body, "load", volume, vmax, lid))
                br.b, br.fb, br.lazy_b = top, vmax - volume, False
        if f < 0:
            br.a, br.fa, br.lazy_a = c, f, False
        else:
            br.b, br.fb, br.lazy_b = c, f, False
        cn = c - f / st.awp if st.awp > 0 else math.nan
        if not br.inside(cn):
            br.exact()
            a, b, fa, fb = br.a, br.b, br.fa, br.fb
            cn = a - fa * (b - a) / (fb - fa)
            w = b - a
            if not (a + 0.1 * w < cn < b - 0.1 * w):
                cn = 0.5 * (a + b)
        if not br.inside(cn) or cn == c:
            break                      # the bracket cannot shrink further in floating point
        c = cn
        st = ev(ev.plane(c, k))
        f = st.volume - volume
    if abs(f) <= tol_v:
        return c, st
    shallow = _too_light(ev, ev.plane(c, k), volume)
    if shallow:
        raise TrihydroError(shallow)
    raise ConvergenceError(
        "offset: no plane of normal %s displaces %.9g m3 (residual %.3g m3, relative %.3g, "
        "tolerance %.1g) after %d evaluations"
        % (np.round(k, 9).tolist(), volume, f, f / volume, tol, ev.evaluations))


def _too_light(ev, plane, volume):
    """Why no plane displaces ``volume`` when it floats the body on a film: the depth of
    ``plane`` below the body's highest wet point is under 1e-6 of the model's size, where
    the coordinates' round-off is a sizeable part of the volume. None otherwise."""
    from ..hydro.dry import heights
    from ..units import suggest_unit
    v = ev.body.vertices
    depth = -float(heights(v, plane).min())
    size = float(np.ptp(v, axis=0).max())
    if not (size > 0 and depth < 1e-6 * size):
        return None
    hint = suggest_unit(size)
    return ("the mass (--mass, --masses or the condition's) displaces only %.6g m3: it "
            "floats %.3g m deep on %s, %.6g m across (%.2g of its size), a draft below what "
            "the model's round-off resolves: too light to float meaningfully; give a larger "
            "mass%s" % (volume, max(depth, 0.0), ev.body.source or "the model", size,
                        max(depth, 0.0) / size, "; " + hint if hint else ""))


class _Bracket:
    """The bracket [a, b] of :func:`solve_offset`, f(a) < 0 < f(b).

    Its first ends are the plane through the lowest and the highest vertex (V = 0 and the
    whole volume), c0 + smin and c0 + smax at the first state: a pass over all vertices,
    made only when a test needs that end. A point x with x > c0 + lo (lo = the lowest
    height of the cut triangles' vertices, ``known_range``, so lo ≥ smin) lies above
    c0 + smin whatever smin is, and likewise below c0 + smax when x < c0 + hi: every
    test, and so every iterate, is that of the bracket computed at once.
    """

    __slots__ = ("a", "fa", "b", "fb", "c0", "st0", "known", "lazy_a", "lazy_b")

    def __init__(self, c0, st0, volume, full):
        self.c0, self.st0 = c0, st0
        self.known = getattr(st0, "known_range", None)
        self.a = self.b = None
        self.fa, self.fb = -volume, full - volume
        self.lazy_a = self.lazy_b = True

    def exact(self):
        """Compute the ends not known yet (one pass over the vertices)."""
        if self.lazy_a:
            self.a, self.lazy_a = self.c0 + self.st0.smin, False
        if self.lazy_b:
            self.b, self.lazy_b = self.c0 + self.st0.smax, False

    def inside(self, x):
        """a < x < b (False for NaN), with the first ends computed only if needed."""
        kn = self.known
        if ((self.lazy_a and not (kn is not None and x > self.c0 + kn[0]))
                or (self.lazy_b and not (kn is not None and x < self.c0 + kn[1]))):
            self.exact()
        return (self.lazy_a or self.a < x) and (self.lazy_b or x < self.b)


def virtual_rise(load, plane):
    """The load's free-surface matrix (2, 2) in metres at ``plane``, or zeros."""
    f = getattr(load, "virtual_rise", None)
    if not callable(f):
        return np.zeros((2, 2))
    m = np.asarray(f(plane), dtype=float)
    if m.shape != (2, 2) or not np.all(np.isfinite(m)):
        raise TrihydroError("load.virtual_rise(plane) must return a finite 2x2 matrix (m)")
    return m


def gm_matrix(st, G, vr=None):
    """The hydrostatic stiffness per unit weight (the GM matrix), shape (2, 2), in m.

    H = [[I_T/V + h, −I_xy/V], [−I_xy/V, I_L/V + h]] − virtual rise, h = (B − G)·k: the
    Hessian of U = (G − B)·k in the rotations (ω1, ω2) about the plane's e1, e2 axes.
    """
    V = st.volume
    h = float((st.cob - G) @ st.frame[2])
    H = np.array([[st.it / V + h, -st.ixy / V], [-st.ixy / V, st.il / V + h]])
    if vr is not None:
        H = H - vr
    return H


# ---------------------------------------------------------------------------------------
# Step 2: the tilt

class _Tilt:
    """Energy, gradient and GM matrix at one normal (with the offset solved)."""

    __slots__ = ("k", "c", "st", "mass", "G", "R", "U", "grad", "H", "lever", "vt")

    def __init__(self, ev, load, rho, k, c, st):
        self.k, self.c, self.st = k, c, st
        self.mass, G = load.gravity(st.plane)
        self.G = np.asarray(G, dtype=float).reshape(3)
        self.vt = self.mass / rho
        R = st.frame @ (st.cob - self.G)          # (B − G) in (e1, e2, k)
        self.R = R
        self.U = -float(R[2])
        self.grad = np.array([R[1], -R[0]])
        self.lever = float(math.hypot(R[0], R[1]))
        self.H = gm_matrix(st, self.G, virtual_rise(load, st.plane)) if st.volume > 0 else None


def _tilt_state(ev, load, rho, k, c, vt, tol_force, state=None):
    c, st = solve_offset(ev, k, vt, c, state=state, tol=tol_force)
    return _Tilt(ev, load, rho, k, c, st)


def _attitude(plane):
    return "heel %.4f deg, trim %.4f deg" % plane.angles()


def solve_equilibrium(body, load, rho=RHO_SEA, heel0=None, trim0=None, normal0=None,
                      x_ref=None, tol_force=TOL_FORCE, tol_lever=TOL_LEVER, max_iter=100,
                      max_step=20.0, starts=None, search=True, ap=None, fp=None,
                      _refining=False):
    """Free-floating equilibrium of ``body`` under ``load``: sinkage, heel and trim.

    Parameters
    ----------
    body : Body
    load : object with ``gravity(plane) -> (mass, cog)``
        e.g. :class:`~trihydro.stability.loads.FixedWeight`.
    rho : float
        Water density (t/m³).
    heel0, trim0 : float, optional
        Starting attitude (deg); default upright, level.
    normal0 : array_like, shape (3,), optional
        Starting normal instead of heel0/trim0.
    x_ref : float, optional
        Station of the reported draft (default the middle of the length).
    tol_force : float
        Relative force residual |ρV − m|/m at convergence.
    tol_lever : float
        Lever residual |(B − G) × k| at convergence, as a fraction of ``body.length``.
    max_iter : int
        Tilt iterations before :class:`ConvergenceError`.
    max_step : float
        Largest rotation of the plane in one iteration (deg).
    starts : list of (heel, trim), optional
        Solve from each of these starting attitudes and return the equilibrium with the
        lowest energy U = (G − B)·k; the others found are listed in the notes.
    search : bool
        When the start is an unstable equilibrium (an upright with GM < 0), search the
        heel range for the zeros of GZ at the start's trim (:func:`heel_equilibria`),
        solve each stable one free-floating, list them all in ``equilibria`` and return
        the stable one nearest the start (starboard down on a tie). Without it the solver
        leaves the start downhill, which can end in a capsize past a stable loll.

    ap, fp : float, optional
        The perpendiculars (x, m) of the draft marks; default the model's
        (:func:`trihydro.hydro.references.perpendiculars`).
    _refining : bool
        Internal: a refinement of the heel search (whose own note says where it went).

    Returns
    -------
    Equilibrium

    Raises
    ------
    TrihydroError
        Mass ≤ 0, or not less than ρ·V_body (the body sinks).
    ConvergenceError
        No convergence in ``max_iter`` iterations; the message gives the residuals.
    """
    if starts:
        return _multi_start(body, load, rho, starts, x_ref, tol_force, tol_lever, max_iter,
                            max_step)
    x_ref = body.x_mid if x_ref is None else float(x_ref)
    ev = Counter(body)
    if normal0 is not None:
        k = np.asarray(normal0, dtype=float).reshape(3)
        if not (np.all(np.isfinite(k)) and np.linalg.norm(k) > 0):
            raise TrihydroError("equilibrium: the starting normal must be finite and non-zero")
        k = k / np.linalg.norm(k)
    else:
        h0 = 0.0 if heel0 is None else float(heel0)
        t0 = 0.0 if trim0 is None else float(trim0)
        if not (math.isfinite(h0) and math.isfinite(t0) and -90.0 <= t0 <= 90.0):
            raise TrihydroError("equilibrium: the starting heel must be finite and the trim "
                                "within [-90, 90] deg (got %r, %r)" % (heel0, trim0))
        k = normal_rad(math.radians(h0), math.radians(t0))
    mass, _ = load.gravity(ev.plane(0.0, k))
    check_mass(body, float(mass), rho, volume=ev.body_volume, open_upright=False)
    vt = float(mass) / rho
    L = body.length
    tol_l = tol_lever * L
    step_max = math.radians(max_step)
    notes = []

    try:
        cur = _tilt_state(ev, load, rho, k, None, vt, tol_force)
    except OpenSink:
        # An open body that needs its openings under water at the start may float with
        # them dry at another attitude: reach it through lighter loads first.
        k = _open_start(body, load, rho, k, vt, ev, x_ref, tol_force, tol_lever, max_iter,
                        max_step)
        cur = _tilt_state(ev, load, rho, k, None, vt, tol_force)
    if abs(cur.mass - mass) > 1e-12 * mass:
        vt = cur.mass / rho
        cur = _tilt_state(ev, load, rho, k, cur.c, vt, tol_force, cur.st)
    start = cur
    # The start is itself an (unstable) equilibrium: G over B on an attitude with a
    # negative GM (the upright of a symmetric hull with G too high). Worth a note.
    start_unstable = bool(cur.H is not None
                          and np.linalg.eigvalsh(cur.H).min() < -NEUTRAL * L
                          and cur.lever <= 1e-4 * L)
    if start_unstable and search:
        return _from_unstable_start(body, load, rho, start, x_ref, tol_force, tol_lever,
                                    max_iter, max_step, ev, ap, fp)
    it = 0
    kicked = False
    while True:
        converged = (cur.lever <= tol_l
                     and abs(cur.st.volume - cur.vt) <= tol_force * cur.vt)
        lam, vec = np.linalg.eigh(cur.H)
        if converged:
            if lam[0] < -1e-9 * L and not kicked:
                # A stationary point that is not a minimum: leave it along the direction
                # of negative curvature (to starboard-down / bow-down first).
                kicked = True
                d = vec[:, 0]
                if d[np.argmax(np.abs(d))] > 0:
                    d = -d
                step = d * min(step_max, math.radians(5.0))
            else:
                break
        else:
            # Modified Newton: |eigenvalues| keep the step downhill on an unstable attitude.
            floor = 1e-6 * max(L, 1e-9)
            lam_m = np.maximum(np.abs(lam), floor)
            step = -(vec @ ((vec.T @ cur.grad) / lam_m))
        n = math.hypot(step[0], step[1])
        if n > step_max:
            step = step * (step_max / n)
        if it >= max_iter:
            raise ConvergenceError(
                "equilibrium did not converge in %d iterations: force residual %.3g "
                "(tolerance %.1g), lever residual %.3g m (tolerance %.3g m), at %s"
                % (max_iter, abs(cur.st.volume - cur.vt) / cur.vt, tol_force, cur.lever,
                   tol_l, _attitude(cur.st.plane)))
        it += 1
        slope = float(cur.grad @ step)
        alpha = 1.0
        best = sunk = None
        for _ in range(12):
            k_new = rotate_normal(cur.k, cur.st.frame, alpha * step)
            c_new = float((cur.st.cof - ev.origin) @ k_new)
            try:
                trial = _tilt_state(ev, load, rho, k_new, c_new, cur.vt, tol_force)
            except OpenSink as exc:      # the open edges under water there: a shorter step
                sunk = exc
                alpha *= 0.5
                continue
            if (trial.U <= cur.U + 1e-4 * alpha * min(slope, 0.0)
                    or trial.lever <= 0.5 * cur.lever or (kicked and trial.U < cur.U)):
                best = trial
                break
            alpha *= 0.5
        if best is None:
            if converged:
                break                 # the kick found no lower energy: the point is a minimum
            if sunk is not None:
                raise sunk            # every step downhill puts the open edges under water
            raise ConvergenceError(
                "equilibrium: the line search failed at %s: force residual %.3g, lever "
                "residual %.3g m (tolerance %.3g m) after %d iterations"
                % (_attitude(cur.st.plane), abs(cur.st.volume - cur.vt) / cur.vt,
                   cur.lever, tol_l, it))
        cur = best

    st = cur.st
    check_open_edges(body, st.plane)
    plane = st.plane
    hyd = hydrostatics(body, plane=plane, rho=rho, x_ref=x_ref)
    H = cur.H
    lam = np.linalg.eigvalsh(H)
    stable = bool(lam[0] > -NEUTRAL * L)
    heel, trim = plane.angles()
    if (start_unstable or kicked) and not _refining:
        sh, stt = start.st.plane.angles()
        moved = math.degrees(math.acos(max(-1.0, min(1.0, float(start.k @ cur.k)))))
        if moved > 1e-3:
            what = "capsized" if is_capsized(heel, trim) else "loll"
            mirror = ("; a body and load symmetric about y = 0 have its mirror image "
                      "(heel %.4f deg) too" % -heel
                      if 1e-3 < abs(heel) < 180.0 - 1e-3 else "")
            note(notes, "the starting attitude (heel %.3f deg, trim %.3f deg) is unstable "
                 "(GM_T = %.4g m, GM_L = %.4g m): the solver found the %s equilibrium at "
                 "heel %.4f deg, trim %.4f deg%s"
                 % (sh, stt, start.H[0, 0], start.H[1, 1], what, heel, trim, mirror))
    if is_capsized(heel, trim):
        # However it got there (an unstable start, or plain downhill from a start that
        # was no equilibrium at all, e.g. LCG and VCG swapped): capsized is said out loud.
        capsize_note(notes, heel, trim, cur.G, stable)
    if not stable:
        note(notes, "the equilibrium found at heel %.4f deg, trim %.4f deg is not stable "
             "(GM matrix eigenvalues %.4g, %.4g m)" % (heel, trim, lam[0], lam[1]))
    elif lam[0] <= NEUTRAL * L:
        note(notes, "the equilibrium is neutral in one direction (its smallest GM is 0 to "
             "round-off, %.3g m): nearby attitudes are equilibria too" % lam[0])
    elif lam[0] < 1e-6 * L:
        note(notes, "the equilibrium is nearly neutral (smallest GM %.3g m): nearby "
             "attitudes are almost equilibria too" % lam[0])
    gmt, gml = float(H[0, 0]), float(H[1, 1])
    # GM_T with the trim free to follow (the Schur complement): at a list, where I_xy/V
    # is not 0, the slope of the free-trim GZ curve (criteria's GM0), not gmt.
    free = gmt - float(H[0, 1]) ** 2 / gml if gml > 0 else gmt
    a, f, how = perpendiculars(body, ap, fp, say=False)   # the source says how
    eq = Equilibrium(
        marks=draft_marks(plane, a, f, float(hyd.lcf)),
        perpendiculars={"ap": a, "fp": f, "lpp": f - a, "source": how},
        plane=plane, draft=plane.draft_at(x_ref), heel=heel, trim=trim,
        displacement=rho * st.volume, volume=st.volume, cob=st.cob.copy(), cog=cur.G.copy(),
        mass=cur.mass, gmt=gmt, gml=gml,
        residual={"force": abs(st.volume - cur.vt) / cur.vt, "moment": cur.lever},
        iterations=it, evaluations=ev.evaluations, hydrostatics=hyd,
        load=describe_load(load), rho=float(rho), x_ref=x_ref, stable=stable,
        energy=cur.U, notes=notes)
    eq.gmt_free_trim = free
    return eq


class _Lighter:
    """A load's centre of gravity under a smaller fixed mass (t): the stages of
    :func:`_open_start`."""

    def __init__(self, load, mass):
        self.load, self.mass = load, mass

    def gravity(self, plane):
        return self.mass, self.load.gravity(plane)[1]


#: Stages of :func:`_open_start` before it gives up.
OPEN_STAGES = 20


def _open_start(body, load, rho, k, vt, ev, x_ref, tol_force, tol_lever, max_iter,
                max_step):
    """A normal from which an open body displaces ``vt`` with its open edges dry.

    At the normal k the water reaches an open edge with V_max(k) < vt displaced. The
    load's G is floated with a slightly smaller volume, 0.999 V_max(k), which k can
    hold; its equilibrium's normal is the next k, and so on, until V_max(k) ≥ vt. Where
    V_max stops growing (the equilibrium keeps an open edge at the water however light)
    the body sinks to its open edges at that attitude: :class:`OpenSink` says it there.
    """
    from ..errors import captured
    last = 0.0
    for _ in range(OPEN_STAGES):
        lid = ev.plane(open_top(body, k, ev.origin), k)
        vmax = ev(lid).volume
        if vmax >= vt * (1.0 + tol_force):
            return k
        if not vmax > last * (1.0 + 1e-6):
            break
        last = vmax
        try:
            with captured():        # the stages' notes are not the answer's
                e = solve_equilibrium(body, _Lighter(load, 0.999 * vmax * rho), rho,
                                      normal0=k, x_ref=x_ref, tol_force=tol_force,
                                      tol_lever=tol_lever, max_iter=max_iter,
                                      max_step=max_step, search=False, _refining=True)
        except (ConvergenceError, OpenSink):
            break
        k = np.asarray(e.plane.normal, dtype=float)
    raise OpenSink(open_sink_message(body, "load", vt, vmax, lid))


#: Heel step (deg) of the search for equilibria from an unstable start.
SEARCH_STEP = 2.5


def _gz_fixed(ev, load, rho, phi_deg, theta, vt, c, tol_force):
    """GZ = (G − B)·e2 (m) at heel φ and fixed trim θ (rad), the offset solved; (gz, c)."""
    k = normal_rad(math.radians(phi_deg), theta)
    c, st = solve_offset(ev, k, vt, c, tol=tol_force)
    _, G = load.gravity(st.plane)
    G = np.asarray(G, dtype=float).reshape(3)
    return float((G - st.cob) @ st.frame[1]), c


def heel_equilibria(body, load, rho=RHO_SEA, trim=0.0, step=SEARCH_STEP, tol_force=TOL_FORCE,
                    counter=None):
    """Every heel in (−180°, 180°] where GZ vanishes at a fixed trim, and its stability.

    The sweep samples GZ(φ) = (G − B)·e2, with the offset solved at each heel
    (:func:`solve_offset`), every ``step`` degrees; each change of sign is refined by
    Illinois false position to |GZ| <= 1e-12 L. A zero where GZ rises with φ is stable
    (GZ > 0 rights a positive heel), one where it falls is not.

    Returns
    -------
    list of (heel_deg, stable)
        Increasing heel; upside down (180°) is listed once.
    """
    ev = Counter(body) if counter is None else counter
    mass, _ = load.gravity(ev.plane(0.0, normal_rad(0.0, math.radians(trim))))
    vt = float(mass) / rho
    th = math.radians(trim)
    n = int(round(360.0 / step))
    hs = np.linspace(-180.0, 180.0, n + 1)
    f, c = [], None
    for h in hs:
        try:
            g, c = _gz_fixed(ev, load, rho, h, th, vt, c, tol_force)
        except OpenSink:              # an open body's openings under water: no GZ there
            g = math.nan
        f.append(g)
    tol = 1e-12 * body.length
    f = [0.0 if abs(g) <= tol else g for g in f]
    out = []
    for i in range(n):
        a, b, fa, fb = hs[i], hs[i + 1], f[i], f[i + 1]
        if math.isnan(fa) or math.isnan(fb):
            continue
        if fa == 0.0:
            # A zero on a sample; ±180° is one attitude, with neighbours on both ends.
            before, after = (f[n - 1], f[1]) if i == 0 else (f[i - 1], fb)
            if before * after < 0.0:           # False for a NaN
                out.append((180.0 if i == 0 else float(a), after > before))
            continue
        if fb == 0.0 or (fa > 0.0) == (fb > 0.0):
            continue
        rising = fb > fa
        try:
            t = illinois(lambda t, cc: _gz_fixed(ev, load, rho, t, th, vt, cc, tol_force),
                         a, fa, c, b, fb, c, max_iter=100, chain=True,
                         done=lambda t, f, a, b: abs(f) <= tol
                         or b - a <= 1e-13 * max(1.0, abs(t)))[0]
        except OpenSink:
            continue
        out.append((float(t), bool(rising)))
    return sorted(out)


def _from_unstable_start(body, load, rho, start, x_ref, tol_force, tol_lever, max_iter,
                         max_step, ev, ap=None, fp=None):
    """The stable equilibrium nearest an unstable start, with every equilibrium found."""
    sh, st0 = start.st.plane.angles()
    found = heel_equilibria(body, load, rho, trim=st0, tol_force=tol_force, counter=ev)
    from ..errors import captured, replay
    eqs, solved, said = [], [], {}
    for h, stable in found:
        entry = {"heel": h, "trim": st0, "stable": bool(stable), "refined": False}
        if stable:
            # Notes said for the one returned only (or all, when none is): one loll, once.
            with captured() as records:
                try:
                    e = solve_equilibrium(body, load, rho, heel0=h, trim0=st0, x_ref=x_ref,
                                          tol_force=tol_force, tol_lever=tol_lever,
                                          max_iter=max_iter, max_step=max_step,
                                          search=False, ap=ap, fp=fp, _refining=True)
                except ConvergenceError:
                    e = None
            said[id(e) if e is not None else len(said)] = records
            if e is not None:
                entry.update(heel=e.heel, trim=e.trim, stable=e.stable, refined=True)
                if e.stable and all(abs(e.heel - o.heel) > 1e-6 or abs(e.trim - o.trim) > 1e-6
                                    for o in solved):
                    solved.append(e)
        eqs.append(entry)
    if not solved:
        for records in said.values():
            replay(records)
        raise ConvergenceError(
            "equilibrium: the starting attitude (heel %.3f deg, trim %.3f deg) is unstable "
            "(GM_T = %.4g m) and the heel search found no stable equilibrium (zeros of GZ "
            "at %s deg)" % (sh, st0, start.H[0, 0], ", ".join("%.4f" % h for h, _ in found)
                            or "none"))

    def dist(e):
        d = abs(e.heel - sh)
        return (round(min(d, 360.0 - d), 6), -e.heel, e.energy)

    solved.sort(key=dist)
    best = solved[0]
    replay(said[id(best)])
    what = ("capsized, at heel" if is_capsized(best.heel, best.trim)
            else "an angle of loll at heel")
    listing = "; ".join(equilibria_items(eqs))
    moved = (", trim %.4f deg" % _plain(best.trim)) if abs(best.trim - st0) > 1e-3 else ""
    note(best.notes, "the starting attitude (heel %.3f deg, trim %.3f deg) is unstable "
         "(GM_T = %.4g m, GM_L = %.4g m); the equilibria on the heel range: %s; this is the "
         "stable one nearest the start, %s %.4f deg%s"
         % (sh, st0, start.H[0, 0], start.H[1, 1], listing, what, _plain(best.heel), moved))
    best.equilibria = eqs
    best.evaluations += ev.evaluations
    return best


def _multi_start(body, load, rho, starts, x_ref, tol_force, tol_lever, max_iter, max_step):
    found = []
    errors = []
    for h, t in starts:
        try:
            found.append(solve_equilibrium(body, load, rho, heel0=h, trim0=t, x_ref=x_ref,
                                           tol_force=tol_force, tol_lever=tol_lever,
                                           max_iter=max_iter, max_step=max_step))
        except ConvergenceError as exc:
            errors.append("from heel %g, trim %g: %s" % (h, t, exc))
    if not found:
        raise ConvergenceError("equilibrium: no start converged:\n  " + "\n  ".join(errors))
    found.sort(key=lambda e: e.energy)
    best = found[0]
    distinct = []
    for e in found:
        if all(float(e.plane.normal @ d.plane.normal) < math.cos(math.radians(0.01))
               for d in distinct):
            distinct.append(e)
    if len(distinct) > 1:
        note(best.notes, "%d distinct equilibria from %d starts; this one has the lowest "
             "energy (G − B)·k = %.6g m; the others: %s"
             % (len(distinct), len(starts), best.energy,
                "; ".join("heel %.3f, trim %.3f deg (%.6g m%s)"
                          % (d.heel, d.trim, d.energy, "" if d.stable else ", unstable")
                          for d in distinct[1:])))
    for m in errors:
        note(best.notes, "a start did not converge: " + m)
    return best


def equilibrium(body, mass, cog, rho=RHO_SEA, **kw):
    """:func:`solve_equilibrium` for a fixed weight: mass (t) at cog (3,) (m)."""
    return solve_equilibrium(body, FixedWeight(mass, cog), rho=rho, **kw)
