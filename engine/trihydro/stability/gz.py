"""Righting levers (GZ curves) and cross curves (KN), with the deck-edge and downflooding
angles.

GZ at a prescribed heel (METHOD.md §4)
--------------------------------------
At heel φ the unknowns are the plane's offset c and, with free trim (the default, as in
the seed), the trim θ. They solve

    ρ V = m,        R1 = (B − G)·e1 = 0        (no trimming moment; LCG held)

(with fixed trim only the first). Trim at fixed heel is a rotation of the normal about the
plane's transverse axis e2 = (0, cos φ, −sin φ), which does not depend on θ. Rotating the
plane by δθ about the line through the waterplane centroid F along e2 and moving it by δc
along k changes, to first order and exactly in the kernel's quantities,

    δV  = A_wp δc
    δR1 = (A_wp/V) (F − B)·e1 δc + GM_L δθ,      GM_L = I_L/V + (B − G)·k,

a 2×2 Newton system (triangular: δc first). One kernel evaluation per Newton step. The
step is backtracked on the scaled residual ‖(ΔV/(tol_f V), R1/(tol_l L))‖²; a heel where
that fails (a jump of the waterplane) falls back to an exact nested solve: the offset by
the monotone bracketed solve (:func:`trihydro.stability.equilibrium.solve_offset`), the trim by a
bracketed secant (Illinois) on R1(θ), which is continuous. Heels are swept outward from 0°
with continuation: the starting (θ, c) at each heel is the quadratic extrapolation of the
last three solutions, and gaps wider than ``max_gap`` get intermediate (unreported) heels.

Signs and definitions
---------------------
With e2 = k × e1 the plane's transverse axis (to port when upright), the moment of
buoyancy and weight about G along the heel axis e1 is Δ g (B − G)·e2; a positive heel
(starboard down) is righted by a negative moment about e1, so

    GZ = (G − B)·e2         (> 0 righting for φ > 0; for a sphere, (z_C − z_G) sin φ)
    KN = (K − B)·e2 = GZ + KG sin φ − TCG cos φ,   K = (x_G, 0, 0),

KN being the lever of buoyancy about the point K on the baseline under G (at the attitude
found for the actual G). Cross curves (:func:`kn_curves`) put G itself at K, so there
KN = GZ.

The deck edge and the downflooding openings: :mod:`trihydro.stability.openings`.
"""
from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from .criteria import GZCurve, angle_of_vanishing_stability, area_under, gz_max
from ..errors import ConvergenceError, TrihydroError, note
from .equilibrium import (TOL_FORCE, TOL_LEVER, Counter, check_mass, gm_matrix,
                          normal_rad, solve_equilibrium, solve_offset, virtual_rise)
from ..constants import RHO_SEA
from ..hydro.kernel import check_open_edges
from ..hydro.references import draft_marks, perpendiculars
from .loads import FixedWeight
from .openings import check_points, dry_deck_edge, immersion_angle, unique_sorted
from .records import GZPoint, GZResult, describe_load, is_capsized
from .rootfind import illinois
from .search import (SLOPE_STEP, end_at_open_edges, exact_immersion, gz_of, hermite,
                     list_heel, slope_at, upright_slope, vanishing_angle)

DEG = math.pi / 180.0
#: Trims are kept within ±89.9° (at ±90° the heel is undefined).
TRIM_LIMIT = math.radians(89.9)


class Residuals(NamedTuple):
    """The equilibrium residuals of one kernel state (see :meth:`_Sweep.residuals`)."""

    mass: float          #: t, of the load at this plane
    cog: np.ndarray      #: G (3,), m, body axes
    volume: float        #: the target volume mass / rho, m³
    rv: float            #: volume residual V - mass / rho, m³
    r1: float            #: trimming lever (B - G)·e1, m
    merit: float         #: the scaled residuals squared
    ok: bool             #: both within tolerance


class HeelSolution(NamedTuple):
    """One solved heel of a sweep: the trim and offset, the kernel state, the load."""

    theta: float         #: trim (rad)
    c: float             #: plane offset along its normal from the kernel's origin (m)
    state: Any           #: the kernel state there (``.plane``, ``.cob``, ``.frame`` ...)
    mass: float          #: t
    cog: np.ndarray      #: G (3,), m, body axes
    iterations: int


# ---------------------------------------------------------------------------------------
# One heel

class _Sweep:
    """Shared state of a sweep: body, load, tolerances, kernel counter."""

    def __init__(self, body, load, rho, tol_force, tol_lever, max_iter):
        self.body = body
        self.load = load
        self.rho = float(rho)
        self.ev = Counter(body)
        self.tol_f = tol_force
        self.tol_l = tol_lever * body.length
        self.tol_lever = tol_lever
        self.max_iter = max_iter
        self.max_dtheta = math.radians(10.0)

    def residuals(self, st, fixed):
        """(mass, G, vt, rv, r1, merit) at a state; merit = scaled residual squared."""
        mass, G = self.load.gravity(st.plane)
        G = np.asarray(G, dtype=float).reshape(3)
        vt = mass / self.rho
        rv = st.volume - vt
        r1 = float((st.cob - G) @ st.frame[0])
        fv = rv / (self.tol_f * vt)
        fl = 0.0 if fixed else r1 / self.tol_l
        return Residuals(mass, G, vt, rv, r1, fv * fv + fl * fl,
                         abs(fv) <= 1.0 and abs(fl) <= 1.0)

    def solve(self, phi, theta, c, fixed, state=None):
        """Offset (and trim unless ``fixed``) at heel φ (rad) from a start (θ, c).

        ``state`` is the kernel's state at that start, if known. Returns a
        :class:`HeelSolution`.
        """
        ev = self.ev
        k = normal_rad(phi, theta)
        st = state if state is not None else ev(ev.plane(c, k))
        res = self.residuals(st, fixed)
        for it in range(self.max_iter):
            mass, G, vt, rv, r1, merit, ok = res
            if ok:
                return HeelSolution(theta, c, st, mass, G, it)
            if st.awp <= 0.0 or st.volume <= 0.0 or st.submerged:
                # No waterplane here (the plane left the body): the offset, exactly.
                c, st = solve_offset(ev, k, vt, c, state=st, tol=self.tol_f)
                res = self.residuals(st, fixed)
                continue
            V = st.volume
            dc = -rv / st.awp
            dth = 0.0
            if not fixed:
                e1 = st.frame[0]
                gml = st.il / V + float((st.cob - G) @ k)
                gml = gml - virtual_rise(self.load, st.plane)[1, 1]
                rhs = r1 + st.awp / V * float((st.cof - st.cob) @ e1) * dc
                if abs(gml) < 1e-9 * self.body.length:
                    gml = math.copysign(1e-9 * self.body.length, gml if gml else 1.0)
                dth = max(-self.max_dtheta, min(self.max_dtheta, -rhs / gml))
            alpha = 1.0
            accepted = False
            for trial in range(5):
                th_new = min(max(theta + alpha * dth, -TRIM_LIMIT), TRIM_LIMIT)
                k_new = normal_rad(phi, th_new)
                # Rotate about the line through F along e2, then move along k.
                c_new = float((st.cof - ev.origin) @ k_new) + alpha * dc
                st_new = ev(ev.plane(c_new, k_new))
                res_new = self.residuals(st_new, fixed)
                if (not res_new.ok and trial == 0 and not fixed and st_new.awp > 0.0
                        and res_new.merit > (1.0 - 1e-4) * merit
                        and abs(res_new.r1) < abs(r1)):
                    # The full step lowered the trimming lever but the merit rose: the
                    # volume's second-order change under the rotation (its tolerance,
                    # 1e-9, weighs it far above the lever's 1e-7 L). Correct the offset
                    # at the new trim once (a second-order correction) and take that if
                    # it lowers the merit; otherwise the step is halved, as before.
                    c_soc = c_new - res_new.rv / st_new.awp
                    st_soc = ev(ev.plane(c_soc, k_new))
                    res_soc = self.residuals(st_soc, fixed)
                    if res_soc.ok or res_soc.merit <= (1.0 - 1e-4) * merit:
                        c_new, st_new, res_new = c_soc, st_soc, res_soc
                if res_new.ok or res_new.merit <= (1.0 - 1e-4 * alpha) * merit:
                    theta, c, k, st, res = th_new, c_new, k_new, st_new, res_new
                    accepted = True
                    break
                alpha *= 0.5
            if not accepted:
                return self.solve_nested(phi, theta, c, fixed, it)
        return self.solve_nested(phi, theta, c, fixed, self.max_iter)

    def tangent(self, phi, r, fixed):
        """(θ, c, dθ/dφ, dc/dφ) at a solution, from the hydrostatic stiffness.

        A heel change dφ at fixed trim turns the normal by dk = cos θ e2 dφ (a rotation
        ω1 = −cos θ dφ about e1, with a twist ω3 = sin θ dφ of the frame about k); turning
        the plane about F keeps V to first order, and R1 = 0 is kept by
        dθ/dφ = (cos θ I_xy/V − sin θ R2)/GM_L. The plane stays through F, so
        dc/dφ = (F − o)·dk/dφ = (F − o)·(cos θ e2 − θ′ e1).
        """
        theta, c, st, G = r.theta, r.c, r.state, r.cog
        e1, e2, k = st.frame
        ct, stt = math.cos(theta), math.sin(theta)
        dth = 0.0
        if not fixed and st.volume > 0:
            gml = st.il / st.volume + float((st.cob - G) @ k)
            r2 = float((st.cob - G) @ e2)
            if abs(gml) > 1e-9 * self.body.length:
                dth = max(-10.0, min(10.0, (ct * st.ixy / st.volume - stt * r2) / gml))
        dc = float((st.cof - self.ev.origin) @ (ct * e2 - dth * e1))
        return theta, c, dth, dc

    def gml(self, r):
        """GM_L (m) of a :class:`HeelSolution`."""
        st, G = r.state, r.cog
        return float(gm_matrix(st, G, virtual_rise(self.load, st.plane))[1, 1])

    def stable_trim(self, phi, r):
        """Where the trim found at heel φ is unstable (GM_L < 0, the trimming moment is
        balanced at a maximum of the energy), the stable trims on either side: the one of
        lower energy U = (G − B)·k, or None if there is none within ±89.9°."""
        best = None
        for d in (1.0, -1.0):
            th = min(max(r.theta + d * DEG, -TRIM_LIMIT), TRIM_LIMIT)
            try:
                q = self.solve_nested(phi, th, r.c, False, 0, uphill=False)
            except ConvergenceError:
                continue
            if q is None or self.gml(q) <= 0:
                continue
            U = float((q.cog - q.state.cob) @ q.state.frame[2])
            if best is None or U < best[0] - 1e-12 * self.body.length:
                best = (U, q)
        return None if best is None else best[1]

    def solve_nested(self, phi, theta, c, fixed, its, uphill=True):
        """The safe path: offset exact at each trim; trim by a bracketed secant on R1.

        The bracket is searched downhill in the energy first (a stable trim); with
        ``uphill`` an unstable trim is accepted when there is no stable one, otherwise
        None is returned.
        """
        ev = self.ev
        mass, _ = self.load.gravity(ev.plane(c, normal_rad(phi, theta)))

        def at(th, c0):
            k = normal_rad(phi, th)
            m, _ = self.load.gravity(ev.plane(c0, k))
            cc, st = solve_offset(ev, k, m / self.rho, c0, tol=self.tol_f)
            m, G = self.load.gravity(st.plane)
            G = np.asarray(G, dtype=float).reshape(3)
            return cc, st, m, G, float((st.cob - G) @ st.frame[0])

        c, st, mass, G, g = at(theta, c)
        if fixed or abs(g) <= self.tol_l:
            return HeelSolution(theta, c, st, mass, G, its + 1)
        # Bracket a root of R1(θ): step downhill in U (R1 = dU/dθ per unit weight),
        # doubling, up to the trim limits; that root is a stable trim. If there is none
        # (the body would pitch over), look uphill for an unstable one.
        lim = TRIM_LIMIT

        def bracket(direction):
            a, ga, ca = theta, g, c
            step = math.radians(1.0)
            for _ in range(40):
                t = max(-lim, min(lim, a + direction * step))
                cb, stb, mb, Gb, gb = at(t, ca)
                if gb == 0.0 or (gb > 0) != (ga > 0):
                    return a, ga, ca, t, gb, cb
                a, ga, ca = t, gb, cb
                if abs(t) >= lim:
                    return a, ga, ca, None, None, None
                step *= 2.0
            return a, ga, ca, None, None, None

        down = -1.0 if g > 0 else 1.0
        a, ga, ca, b, fb, cbb = bracket(down)
        if b is None:
            if not uphill:
                return None
            a2, ga2, ca2, b, fb, cbb = bracket(-down)
            if b is None:
                raise ConvergenceError(
                    "GZ at heel %.4f deg: no trim balances the trimming moment (trimming "
                    "lever R1 = %.4g m at trim %.3f deg, %.4g m at %.3f deg and %.4g m at "
                    "%.3f deg, no change of sign between)"
                    % (math.degrees(phi), g, math.degrees(theta), ga, math.degrees(a), ga2,
                       math.degrees(a2)))
            a, ga, ca = a2, ga2, ca2
        # Illinois false position on [a, b]; the state is the solution (c, st, m, G).

        def trial(t, near):
            cc, st, m, G, gt = at(t, near[0])
            return gt, (cc, st, m, G)

        t, gt, (cc, st, m, G), k, found = illinois(
            trial, a, ga, (ca,), b, fb, (cbb,), max_iter=200, narrow=1e-15,
            done=lambda t, f, a, b: abs(f) <= self.tol_l)
        if found:
            return HeelSolution(t, cc, st, m, G, its + k)
        raise ConvergenceError(
            "GZ at heel %.4f deg: the trim did not converge (trimming lever %.3g m, "
            "tolerance %.3g m)" % (math.degrees(phi), gt, self.tol_l))


#: The largest heel step (deg), up to 90 deg on the side of the list, that criteria's
#: areas and angles read off the curve take without a note.
MAX_CRITERIA_STEP = 5.0


def _schedule(targets, max_gap):
    """Heels from 0 outward to each target (sorted away from 0), gaps ≤ max_gap."""
    path = []
    last = 0.0
    for t in targets:
        gap = abs(t - last)
        n = max(1, int(math.ceil(gap / max_gap - 1e-9)))
        for i in range(1, n):
            path.append((last + (t - last) * i / n, False))
        path.append((t, True))
        last = t
    return path


def validate_heels(heels):
    """The heels (deg) of a GZ or KN request, shape (H,): finite, within [−180, 180],
    sorted and without repeats; an error names what is wrong."""
    h = np.atleast_1d(np.asarray(heels, dtype=float)).reshape(-1)
    if not len(h):
        raise TrihydroError("GZ: give at least one heel angle")
    if not np.all(np.isfinite(h)):
        raise TrihydroError("GZ: heel angles must be finite")
    if np.any(np.abs(h) > 180.0):
        raise TrihydroError("GZ: heel angles must lie within [-180, 180] deg (got %g)"
                            % h[np.argmax(np.abs(h))])
    return unique_sorted(h)


def _sweep(sw, heels, fixed_theta, progress=None, max_gap=5.0, start=None, c0=0.0):
    """Solve every heel of ``heels`` (sorted, unique) plus 0°, by continuation from 0°.

    ``start``: the solution at 0° when it is already known (from an earlier sweep of the
    same ``sw`` and ``fixed_theta``), so that it is not solved twice. ``c0``: the first
    guess of the offset at 0° otherwise.

    Returns the solution at 0° and {heel: solution}, each a :class:`HeelSolution`.
    """
    fixed = fixed_theta is not None
    ev = sw.ev
    theta0 = 0.0 if fixed_theta is None else fixed_theta
    if start is None:
        k0 = normal_rad(0.0, theta0)
        mass, _ = sw.load.gravity(ev.plane(0.0, k0))
        c0, st0 = solve_offset(ev, k0, mass / sw.rho, c0, tol=sw.tol_f)
        start = sw.solve(0.0, theta0, c0, fixed, st0)
    sol = {0.0: start}
    out = {}
    switched = sw.switched = []
    if 0.0 in heels:
        out[0.0] = sol[0.0]
    bar = progress(total=len(heels)) if progress else None
    if bar is not None and 0.0 in heels:
        bar.update(1)
    for branch in (heels[heels > 0], heels[heels < 0][::-1]):
        hist = [(0.0,) + sw.tangent(0.0, sol[0.0], fixed)]
        for h, wanted in _schedule(list(branch), max_gap):
            phi = math.radians(h)
            th, c = hermite(hist, phi)
            if fixed:
                th = fixed_theta
            else:
                # Where GM_L is nearly zero the slope of the trim is large: keep the
                # prediction near the last trim and inside the trim range.
                last = hist[-1][1]
                th = min(max(th, last - 15 * DEG, -TRIM_LIMIT), last + 15 * DEG, TRIM_LIMIT)
            try:
                r = sw.solve(phi, th, c, fixed)
                if not fixed and sw.gml(r) < 0:
                    # Continuation followed a branch of trims that has become unstable
                    # (a pitchfork): take the stable trim, where there is one.
                    q = sw.stable_trim(phi, r)
                    if q is not None:
                        r = q
                        switched.append(h)
            except ConvergenceError as exc:
                msg = str(exc)
                raise ConvergenceError(msg if msg.startswith("GZ at heel") else
                                       "GZ at heel %.4g deg: %s" % (h, msg))
            hist.append((phi,) + sw.tangent(phi, r, fixed))
            del hist[:-2]
            if wanted:
                out[h] = r
                if bar is not None:
                    bar.update(1)
    if bar is not None:
        bar.close()
    return sol[0.0], out


def _point(sw, heel, r, x_ref, deck, flood):
    theta, c, st, mass, G, its = r
    plane = st.plane
    try:
        check_open_edges(sw.body, st.plane)
    except TrihydroError as exc:
        raise TrihydroError("at heel %.4g deg: %s" % (heel, exc))
    e1, e2, k = st.frame
    B = st.cob
    K = np.array([G[0], 0.0, 0.0])
    H = gm_matrix(st, G, virtual_rise(sw.load, plane))
    vt = mass / sw.rho
    p = GZPoint(heel=float(heel), gz=float((G - B) @ e2), kn=float((K - B) @ e2),
                trim=math.degrees(theta), draft=plane.draft_at(x_ref),
                displacement=sw.rho * st.volume, volume=st.volume, cob=B.copy(),
                cog=G.copy(), plane=plane, gmt=float(H[0, 0]), gml=float(H[1, 1]),
                residual={"force": abs(st.volume - vt) / vt,
                          "moment": abs(float((B - G) @ e1))},
                iterations=int(its))
    if getattr(sw, "perp", None) is not None:
        p.marks = draft_marks(plane, sw.perp[0], sw.perp[1], float(st.cof[0]))
    if deck is not None and len(deck):
        sd = plane.heights(deck)
        p.deck_edge_height = float(sd.min())
        p.deck_edge_immersed = bool(sd.min() < 0)
    if flood:
        fh = plane.heights(np.array([q for _, q in flood]))
        p.downflooding_heights = fh
        p.downflooding = [n for (n, _), s in zip(flood, fh) if s < 0]
    return p


def gz_curve(body, load, heels, rho=RHO_SEA, fixed_trim=None, downflooding=None,
             deck_edge="auto", x_ref=None, tol_force=TOL_FORCE, tol_lever=TOL_LEVER,
             max_iter=30, max_gap=5.0, progress=None, areas_from="equilibrium",
             to_list_side=False, ap=None, fp=None, gm_slope=True, open_edges="error"):
    """GZ curve of ``body`` under ``load`` at the given heels, free or fixed trim.

    A body that lists (GZ(0) ≠ 0: G off the centreplane, or an asymmetric hull) or lolls
    (GM < 0 upright) is judged on the side of the list: its equilibrium heel φe is found
    on this curve (a GZ zero, solved exactly) and added to it; if it lists to port and
    only positive heels are asked for, ``to_list_side`` takes the heels to port. The summary's figures
    (GZmax, θv, θf, θd, the areas) are read on that side, in heel magnitudes, areas from
    φe (``areas_from="equilibrium"``) or from 0° (``"zero"``), and GM is the slope at φe.

    Parameters
    ----------
    body : Body
    load : object with ``gravity(plane) -> (mass, cog)``
    heels : array_like, shape (n,)
        Heels (deg) in [−180, 180]; sorted and made unique. 0° is always solved (for GM0
        and as the start of the continuation) and reported only if asked for.
    rho : float
        Water density (t/m³).
    fixed_trim : None, "equilibrium" or float
        None: free trim (the trimming moment vanishes, LCG held). "equilibrium": the trim
        of the free-floating equilibrium, held at every heel. A number: that trim (deg).
    downflooding : list of (name, (3,)), optional
        Downflooding points; θf is the first immersion angle of any of them.
    deck_edge : "auto", None or array_like (N, 3)
        Deck-edge points: "auto" applies :func:`deck_edge_points`, leaving out the points
        already under water at 0° (the tops of pontoons) with a note; None: no deck edge.
    x_ref : float, optional
        Station of the reported drafts.
    tol_force, tol_lever : float
        Relative force residual, and trimming-lever residual as a fraction of the length.
    max_iter : int
        Newton iterations per heel before the nested safe path.
    max_gap : float
        Largest heel step of the continuation (deg); wider gaps get intermediate heels.
    progress : callable, optional
        ``progress(total=n)`` returning a tqdm-like bar (``update``, ``close``).
    areas_from : {"equilibrium", "zero"}
        Lower bound of the summary's areas: the equilibrium heel (the list), or 0°.
    ap, fp : float, optional
        The perpendiculars (x, m) of each point's draft marks (``draft_ap``, ``draft_fp``,
        ``draft_mid``, ``draft_lcf``, ``trim_by_stern_m``); default the model's
        (:func:`trihydro.hydro.references.perpendiculars`).
    to_list_side : bool
        A body that lists to port and heels that are all >= 0: compute the curve at the
        negated heels, on the side of the list (the commands do). Otherwise the figures
        are read to starboard from 0°, with a note.
    gm_slope : bool
        Compare GM with the exact slopes of the curve beside the equilibrium (two more
        solves; a note at a kink). The cross curves leave it out: G on the baseline has
        no GM to report, and no heel grid changes a KN value (nor do they get the note
        on a heel step too coarse for criteria: none are read off them).
    open_edges : {"error", "end"}
        A hull with open edges (an open boat's rim) whose edges reach the water at some
        heel: "error" refuses that heel (``TrihydroError``); "end" ends the curve there,
        at the heel solved on the curve where the lowest open-edge vertex meets the water
        (the heels beyond are not computed, with a note), and takes that heel as a
        downflooding angle (θf, ``theta_f_point`` "open edges of ..."). Upright, or at
        the list, open edges under water are an error either way.

    Returns
    -------
    GZResult
    """
    if areas_from not in ("equilibrium", "zero"):
        raise TrihydroError("GZ: areas_from must be 'equilibrium' or 'zero' (got %r)"
                            % (areas_from,))
    if open_edges not in ("error", "end"):
        raise TrihydroError("GZ: open_edges must be 'error' or 'end' (got %r)"
                            % (open_edges,))
    x_ref = body.x_mid if x_ref is None else float(x_ref)
    heels = validate_heels(heels)
    check_points(body, list(downflooding or []), "downflooding point")
    if deck_edge is not None and not isinstance(deck_edge, str):
        check_points(body, [("%d" % i, p) for i, p in enumerate(
            np.asarray(deck_edge, dtype=float).reshape(-1, 3), 1)], "deck-edge point")
    sw = _Sweep(body, load, rho, tol_force, tol_lever, max_iter)
    notes = []
    a_p, f_p, how = perpendiculars(body, ap, fp, say=False)   # the source says how
    sw.perp = (a_p, f_p)
    mass0, _ = load.gravity(sw.ev.plane(0.0, np.array([0.0, 0.0, 1.0])))
    check_mass(body, float(mass0), rho, volume=sw.ev.body_volume, open_upright=False)
    c_start = 0.0
    if fixed_trim is None:
        theta = None
        mode = "free"
    elif isinstance(fixed_trim, bool) or (isinstance(fixed_trim, str)
                                          and fixed_trim != "equilibrium"):
        # True would read as a trim of 1 deg.
        raise TrihydroError("GZ: fixed_trim must be None, 'equilibrium' or a trim in deg "
                            "(got %r)" % (fixed_trim,))
    elif isinstance(fixed_trim, str):
        eq = solve_equilibrium(body, load, rho=rho, x_ref=x_ref, tol_force=tol_force,
                               tol_lever=tol_lever)
        if is_capsized(eq.heel, eq.trim):
            # Its trim belongs to a state upside down or on end: held upright, it gives
            # drafts of hundreds of metres.
            raise TrihydroError(
                "GZ at the equilibrium's trim (--fixed-trim): the free-floating equilibrium "
                "is capsized (heel %.4f deg, trim %.4f deg), so it has no trim to hold for "
                "an upright curve; give the trim in degrees (--fixed-trim DEG), or leave "
                "the trim free" % (eq.heel, eq.trim))
        theta = math.radians(eq.trim)
        mode = "fixed at the equilibrium trim %.4f deg" % eq.trim
        # The upright offset at that trim is next to the equilibrium's.
        c_start = float((eq.plane.point - sw.ev.origin) @ normal_rad(0.0, theta))
        notes.extend(eq.notes)
    else:
        t = float(fixed_trim)
        if not (math.isfinite(t) and -90.0 < t < 90.0):
            raise TrihydroError("GZ: the fixed trim must lie within (-90, 90) deg (got %r)"
                                % fixed_trim)
        theta = math.radians(t)
        mode = "fixed at %.4f deg" % t
    L = body.length
    # The side of the list. GZ(0) < 0 heels the body to starboard (φ > 0), GZ(0) > 0 to
    # port; GZ(0) = 0 with a falling curve (GM < 0 upright) lolls, starboard first.
    r0 = _sweep(sw, np.array([0.0]), theta, None, max_gap, c0=c_start)[0]
    g0 = gz_of(r0)
    tol0 = 1e-9 * L
    loll = False
    if g0 < -tol0:
        side = 1
    elif g0 > tol0:
        side = -1
    else:
        side = 1
        loll = upright_slope(sw, r0, theta is None) < 0.0
    listed = abs(g0) > tol0 or loll
    if side < 0 and heels.min() >= 0.0:
        if to_list_side:
            heels = -heels[::-1]
            note(notes, "the body lists to port (GZ(0) = %.4g m): the curve is computed on "
                 "the side of the list, at the heels %g to %g deg"
                 % (g0, abs(heels[-1]), heels[0]))
        else:
            side, listed = 1, False
            note(notes, "the body lists to port (GZ(0) = %.4g m) but only heels to starboard "
                 "were asked for: the figures are read to starboard, from 0 deg" % g0)
    all_heels = unique_sorted(np.append(heels, 0.0))
    zero, sols = _sweep(sw, all_heels, theta, progress, max_gap, start=r0)
    wanted = set(heels.tolist())
    list_angle = 0.0
    if listed:
        list_angle = list_heel(sw, sols, side, theta)
        if list_angle is None:
            note(notes, "%s: GZ does not come back to zero on the side of the list within "
                 "the heels computed: no equilibrium heel (the body capsizes, or extend the "
                 "heels)" % ("the upright is unstable (GM < 0)" if loll else
                            "the body lists (GZ(0) = %.4g m)" % g0))
        else:
            phi_e, r_e = list_angle
            list_angle = phi_e
            sols[phi_e] = r_e
            all_heels = unique_sorted(np.append(all_heels, phi_e))
            wanted.add(phi_e)
            note(notes, "%s: the equilibrium heel is %.4f deg (%s); the summary's areas are "
                 "measured from %s" % (
                     "the upright is unstable (GM < 0), an angle of loll" if loll else
                     "the body lists", phi_e, "starboard down" if phi_e > 0 else "port down",
                     "it" if areas_from == "equilibrium" else "0 deg"))
    rims = {}
    if open_edges == "end":
        rims = end_at_open_edges(sw, sols, theta, list_angle if listed else 0.0, notes,
                                 side if listed else None)
        for t, _ in rims.values():
            wanted.add(t)
        all_heels = unique_sorted(np.array(sorted(sols)))
    flood = list(downflooding or [])
    # The deck edge, less the components whose deck is under water upright.
    deck = None
    if isinstance(deck_edge, str):
        if deck_edge != "auto":
            raise TrihydroError("GZ: deck_edge must be 'auto', None or an array of points")
        pts = dry_deck_edge(body, zero.state.plane, notes)
        deck = pts
    elif deck_edge is not None:
        deck = np.asarray(deck_edge, dtype=float).reshape(-1, 3)
    pts_all = [_point(sw, h, sols[h], x_ref, deck, flood) for h in all_heels]
    if sw.switched:
        note(notes, "free trim: at %d heel(s) from %g deg the trim followed from the previous "
             "heel became longitudinally unstable (GM_L < 0); the stable trim was taken "
             "there (the trim may jump)" % (len(sw.switched), sw.switched[0]))
    if theta is None:
        unstable = [p.heel for p in pts_all if p.gml < 0]
        if unstable:
            note(notes, "free trim: at %d heel(s) (%s deg) the trimming moment vanishes only "
                 "at a longitudinally unstable trim (GM_L < 0): the body would pitch over "
                 "there" % (len(unstable), ", ".join("%g" % h for h in unstable[:8])
                            + (", ..." if len(unstable) > 8 else "")))
    pz = pts_all[int(np.nonzero(all_heels == 0.0)[0][0])]
    h_all = np.array([p.heel for p in pts_all])
    gz_all = np.array([p.gz for p in pts_all])
    # Dynamic stability: ∫_0^φ GZ dφ (trapezoid on the computed points).
    i0 = int(np.nonzero(h_all == 0.0)[0][0])
    cum = np.zeros(len(h_all))
    seg = 0.5 * (gz_all[1:] + gz_all[:-1]) * np.diff(h_all) * DEG
    cum[i0 + 1:] = np.cumsum(seg[i0:])
    cum[:i0] = -np.cumsum(seg[:i0][::-1])[::-1]
    for p, a in zip(pts_all, cum):
        p.dynamic = float(a)
    # The curve on the side of the list: heel φ' = s φ, GZ' = s GZ (s = −1 to port), so
    # that every figure below is read on φ' >= 0 whichever side the body lists to.
    order = np.argsort(side * h_all, kind="stable")
    hs, gs = side * h_all[order], side * gz_all[order]
    pts_s = [pts_all[i] for i in order]
    pos = hs >= 0
    h_pos = hs[pos]
    pts_pos = [q for q, ok in zip(pts_s, pos) if ok]
    # The areas are trapezoids on the computed points and GZ max, θv are read off them: a
    # step over 5 deg where criteria look (to 90 deg) is too coarse for their verdicts.
    crit = h_pos[h_pos <= 90.0 + 1e-9]
    if gm_slope and len(crit) >= 2 and float(np.diff(crit).max()) > MAX_CRITERIA_STEP:
        k = int(np.argmax(np.diff(crit)))
        note(notes, "the heels computed are up to %g deg apart (%g to %g deg): the areas "
             "under GZ (trapezoids on the computed points), GZ max and the angles read off "
             "the curve are only as fine as that; criteria want a heel step of %g deg or "
             "less (e.g. heels 0:90:1)" % (crit[k + 1] - crit[k], side * crit[k],
                                           side * crit[k + 1], MAX_CRITERIA_STEP))

    def exact(angle, q, s=side, hm=h_pos):
        return exact_immersion(sw, sols, theta, s, hm, angle, q)

    theta_d = (exact(immersion_angle(h_pos, [q.deck_edge_height for q in pts_pos]), deck)
               if deck is not None and len(deck) else None)
    if theta_d is None and side in rims and deck is not None and len(deck) \
            and pts_pos[-1].deck_edge_height <= 2e-12 * L:
        theta_d = abs(rims[side][0])        # an open boat's rim is its deck edge
    theta_f, theta_f_point, theta_f_other = None, None, None
    if flood:
        fh = np.array([q.downflooding_heights for q in pts_pos])
        angles = [immersion_angle(h_pos, fh[:, j]) for j in range(len(flood))]
        finite = [(a, j) for j, a in enumerate(angles) if a is not None]
        if finite:
            theta_f, j = min(finite)
            theta_f_point = flood[j][0]
            if theta_f == 0.0:
                note(notes, "downflooding point %s is under water at 0 deg" % theta_f_point)
            else:
                theta_f = exact(theta_f, flood[j][1])
        # The openings on the other side too: the first immersion going the other way.
        neg = hs <= 0
        if neg.sum() > 1:
            hn = -hs[neg][::-1]
            fn = np.array([q.downflooding_heights for q, ok in zip(pts_s, neg) if ok])[::-1]
            other = [(immersion_angle(hn, fn[:, j]), j) for j in range(len(flood))]
            other = [(a, j) for a, j in other if a is not None]
            if other:
                a, j = min(other)
                a = exact(a, flood[j][1], -side, hn)
                theta_f_other = {"angle": -side * a, "point": flood[j][0]}
    for s_, (t, what) in rims.items():
        # The rim going under is where the body floods: an opening like any other.
        if s_ == side and (theta_f is None or abs(t) < theta_f):
            theta_f, theta_f_point = abs(t), what
        elif s_ != side and (theta_f_other is None or abs(t) < abs(theta_f_other["angle"])):
            theta_f_other = {"angle": t, "point": what}
    phi_e = float(list_angle) if list_angle is not None else 0.0
    ie = int(np.nonzero(h_all == phi_e)[0][0]) if phi_e in set(h_all.tolist()) else i0
    pe = pts_all[ie]
    # GM is the slope of the curve at the equilibrium (0° upright, the list otherwise):
    # GM_T at fixed trim, the Schur complement of the GM matrix (trim free to follow) at
    # free trim, both times cos(trim) there.
    re_ = sols[float(h_all[ie])]
    He = gm_matrix(re_.state, re_.cog, virtual_rise(load, re_.state.plane))
    stiff = float(He[0, 0] - (He[0, 1] ** 2 / He[1, 1] if theta is None and He[1, 1] > 0
                              else 0.0))
    expect = stiff * math.cos(re_.theta)
    # Upright, GM0 is the hydrostatic GM_T (the coupling I_xy vanishes for a symmetric
    # hull); at a list it is the stiffness about the waterplane's axis, trim following.
    gm0 = stiff if listed and list_angle is not None else pe.gmt
    # A computed heel beside the equilibrium (at least 1 deg off) for the slopes' starts.
    off = np.abs(h_all - h_all[ie])
    far = np.nonzero(off >= 1.0)[0]
    near = None
    if len(far):
        jn = int(far[np.argmin(off[far])])
        near = (float(h_all[jn]), sols[float(h_all[jn])])
    slope, slope_l, slope_r = (slope_at(sw, float(h_all[ie]), re_, theta, near)
                               if gm_slope else (None, None, None))
    # A trim held away from the free equilibrium leaves a trimming lever R1 = (B − G)·e1;
    # heeling then tilts it into the heeling plane (about R1 sin θ more slope), so the GM
    # of the hydrostatics is not the slope of this curve: the curve's own slope is its GM.
    r1 = float((re_.state.cob - re_.cog) @ re_.state.frame[0])
    if theta is not None and slope is not None and abs(r1) > tol_lever * L \
            and not listed:
        note(notes, "trim held at %.4g deg, where the trimming moment is not balanced "
             "(lever (B - G)·e1 = %.4g m: free, it would turn %s): GM0 is the slope of this "
             "curve at 0 deg, %.4f m, not the hydrostatic GM_T %.4f m"
             % (math.degrees(theta), r1, "stern down" if r1 > 0 else "bow down",
                slope, gm0))
        gm0 = expect = slope
    if slope is not None and abs(expect) > 1e-12 * L:
        # Only a kink at the equilibrium itself (a waterplane that jumps there) makes GM
        # disagree with the slope of the exact curve just beside it; the sampling grid
        # changes neither GM nor that slope.
        bad = [v for v in (slope_l, slope_r) if abs(v - expect) > 0.03 * abs(expect)]
        if bad:
            note(notes, "GM = %.4g m at heel %.4g deg (%.4g m/rad expected as the slope), but "
                 "the exact GZ curve has slopes %.4g m/rad (heel %.2g deg less) and %.4g "
                 "m/rad (heel %.2g deg more): the curve has a kink there, and GM holds only "
                 "on the side that agrees" % (gm0, h_all[ie], expect, slope_l, SLOPE_STEP,
                                              slope_r, SLOPE_STEP))
    summary = {"gm0": gm0, "gm0_slope": slope, "gm0_expected_slope": expect,
               "gm_upright": pz.gmt, "list_angle": phi_e if listed else 0.0,
               "list_side": (None if not listed or list_angle is None else
                             ("starboard" if phi_e > 0 else "port")),
               "loll": bool(loll), "areas_from": areas_from,
               "gz_max": None, "theta_max": None, "theta_v": None,
               "area_30": None, "area_40": None, "area_theta_f": None,
               "area_40_theta_f": None, "theta_f": theta_f, "theta_f_point": theta_f_point,
               "theta_f_other_side": theta_f_other,
               "perpendiculars": {"ap": a_p, "fp": f_p, "lpp": f_p - a_p, "source": how},
               "theta_d": theta_d, "displacement": sw.rho * zero.state.volume,
               "mass": float(zero.mass), "cog": [float(x) for x in zero.cog],
               "kg": float(zero.cog[2]), "trim_mode": mode, "trim_0": math.degrees(zero.theta),
               "evaluations": sw.ev.evaluations, "floods_at_end": side in rims}
    a0 = abs(phi_e) if areas_from == "equilibrium" else 0.0
    if len(hs) >= 2 and hs[0] <= 0.0 < hs[-1]:
        crv = GZCurve(hs, gs, gm0=gm0, theta_f=theta_f, theta_d=theta_d,
                      displacement=summary["displacement"])
        summary["gz_max"], summary["theta_max"] = gz_max(crv)
        summary["theta_v"] = vanishing_angle(sw, sols, side, theta,
                                             angle_of_vanishing_stability(crv), phi_e)
        top = hs[-1]

        def area(b):
            return area_under(hs, gs, a0, b) if b > a0 else 0.0

        if top >= 30:
            summary["area_30"] = area(30.0)
        if top >= 40:
            summary["area_40"] = area(40.0)
        if theta_f is not None and theta_f <= top:
            summary["area_theta_f"] = area(theta_f)
        b = 40.0 if theta_f is None else min(40.0, theta_f)
        if top >= b:
            summary["area_40_theta_f"] = area(b)
    if side < 0:
        for key in ("theta_max", "theta_v", "theta_f", "theta_d"):
            if summary[key] is not None:
                summary[key + "_heel"] = -summary[key]
    return GZResult(points=[p for p in pts_all if p.heel in wanted], summary=summary,
                    load=describe_load(load), rho=float(rho), x_ref=x_ref, trim_mode=mode,
                    notes=notes, curve_points=pts_all, upright=pz, side=side,
                    sweep=(sw, sols, theta))


def gz_curve_mass(body, mass, cog, heels, rho=RHO_SEA, **kw):
    """:func:`gz_curve` for a fixed weight: mass (t) at cog (3,) (m)."""
    return gz_curve(body, FixedWeight(mass, cog), heels, rho=rho, **kw)
