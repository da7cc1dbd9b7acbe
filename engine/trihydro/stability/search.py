"""Exact searches along a GZ sweep's own curve: between two heels, an exact solve at every
trial heel (no interpolation of the curve).

- :func:`list_heel`: the equilibrium heel of a listing ship (where s·GZ rises through 0);
- :func:`refine_zero`: the heel where any function of the solution vanishes (a point's
  immersion, by Illinois false position); :func:`vanishing_angle` θv, the root of GZ on
  its falling side;
- :func:`slope_at`: the exact slope dGZ/dφ at a heel (central and one-sided differences
  over ``SLOPE_STEP`` degrees); :func:`upright_slope` the slope at 0° from the GM matrix;
- :func:`hermite`: the cubic Hermite start (θ, c) between solved heels;
- after the curve (a :class:`~trihydro.stability.records.GZResult` keeps its sweep):
  :func:`immersion_on_curve` a point's immersion angle, :func:`vanishing_on_curve` θv in
  a bracket; :func:`end_at_open_edges` ends a curve where an open boat's rim goes under.

``sw`` is the sweep of :func:`trihydro.stability.gz.gz_curve` (its ``solve``,
``tangent``, ``gml``, ``stable_trim``, ``load`` and ``body``).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import ConvergenceError, TrihydroError, note
from .equilibrium import gm_matrix, virtual_rise
from .openings import immersion_angle
from .rootfind import illinois

DEG = math.pi / 180.0


def hermite(hist, x):
    """Extrapolate (θ, c) to heel x from [(φ, θ, c, θ′, c′), ...] (the last ≤ 2).

    The polynomial of degree 2n − 1 through the n values and slopes: the tangent line
    for n = 1; for n = 2 the cubic Hermite in its closed form, with h = φ1 − φ0 and
    t = (x − φ0)/h, f = (2t³ − 3t² + 1) f0 + (t³ − 2t² + t) h f0′ + (3t² − 2t³) f1
    + (t³ − t²) h f1′.
    """
    p1, th1, c1, dth1, dc1 = hist[-1]
    if len(hist) == 1:
        u = x - p1
        return float(th1 + dth1 * u), float(c1 + dc1 * u)
    p0, th0, c0, dth0, dc0 = hist[-2]
    h = p1 - p0
    t = (x - p0) / h
    t2, t3 = t * t, t * t * t
    a0, b0 = 2 * t3 - 3 * t2 + 1, (t3 - 2 * t2 + t) * h
    a1, b1 = 3 * t2 - 2 * t3, (t3 - t2) * h
    return (float(a0 * th0 + b0 * dth0 + a1 * th1 + b1 * dth1),
            float(a0 * c0 + b0 * dc0 + a1 * c1 + b1 * dc1))


#: Heel step (deg) of the exact one-sided slopes of GZ beside the equilibrium.
SLOPE_STEP = 0.01


def gz_of(r):
    """GZ = (G − B)·e2 (m) of a :class:`HeelSolution`."""
    return float((r.cog - r.state.cob) @ r.state.frame[1])


def solve_near(sw, h, r, theta, start=None):
    """The solution at heel h (deg) started from the solution r at a nearby heel, or from
    ``start`` = (θ, c) when given."""
    fixed = theta is not None
    th, c = (r.theta, r.c) if start is None else start
    q = sw.solve(math.radians(h), theta if fixed else th, c, fixed)
    if not fixed and sw.gml(q) < 0:
        alt = sw.stable_trim(math.radians(h), q)
        if alt is not None:
            q = alt
    return q


def upright_slope(sw, r0, free):
    """dGZ/dφ at 0 from the GM matrix there (Schur complement with the trim free)."""
    H = gm_matrix(r0.state, r0.cog, virtual_rise(sw.load, r0.state.plane))
    return H[0, 0] - (H[0, 1] ** 2 / H[1, 1] if free and H[1, 1] > 0 else 0.0)


def slope_at(sw, h, r, theta, near=None):
    """(central, left, right) slopes of the exact GZ (m/rad) at h ± SLOPE_STEP deg.

    ``near`` = (heel, solution) of a computed heel beside h: each side is then started
    from the cubic Hermite through both solutions and their tangents, so close to its
    own solution that the first kernel evaluation usually meets the tolerances
    (otherwise from the tangent at h alone).
    """
    if abs(h) + SLOPE_STEP > 180.0:
        return None, None, None
    fixed = theta is not None
    hist = [] if near is None else [(math.radians(near[0]),) + sw.tangent(
        math.radians(near[0]), near[1], fixed)]
    hist.append((math.radians(h),) + sw.tangent(math.radians(h), r, fixed))

    def start(x):
        return hermite(hist, math.radians(x))

    try:
        gl = gz_of(solve_near(sw, h - SLOPE_STEP, r, theta, start(h - SLOPE_STEP)))
        gr = gz_of(solve_near(sw, h + SLOPE_STEP, r, theta, start(h + SLOPE_STEP)))
    except ConvergenceError:
        return None, None, None
    g = gz_of(r)
    d = SLOPE_STEP * DEG
    return (gr - gl) / (2 * d), (g - gl) / d, (gr - g) / d


def refine_zero(sw, a, ra, b, rb, theta, fn, tol=None):
    """Heel (deg) in [a, b] where ``fn(solution)`` vanishes, on the sweep's own curve.

    Illinois false position on f(φ) = fn(solution at φ), every solution an exact solve
    at its heel (started from the nearer bracket end), to |f| <= ``tol`` (default
    1e-12 L) or a bracket of 1e-13 deg. f(a) and f(b) must differ in sign.
    """
    return refine(sw, a, ra, b, rb, theta, fn, tol)[0]


def refine(sw, a, ra, b, rb, theta, fn, tol=None):
    fa, fb = fn(ra), fn(rb)
    if fa == 0.0:
        return float(a), ra
    if fb == 0.0:
        return float(b), rb
    tol = 1e-12 * sw.body.length if tol is None else tol

    def at(t, near):
        r = solve_near(sw, t, near, theta)
        return fn(r), r

    t, _, r, _, _ = illinois(at, a, fa, ra, b, fb, rb, max_iter=100, done=lambda t, f, a, b:
                             abs(f) <= tol or abs(b - a) <= 1e-13 * max(1.0, abs(t)))
    return float(t), r


def list_heel(sw, sols, side, theta, step=2.5):
    """The equilibrium heel on the side of the list: the first heel beyond 0 (on that side)
    where s·GZ rises through zero, on the sweep's own curve (:func:`refine`, to
    |GZ| <= 1e-12 L). Returns (heel, solution) or None.

    Where s·GZ rises through zero at none of the computed heels, the curve between them
    is solved every ``step`` deg at most (as :func:`~trihydro.stability.equilibrium.
    equilibrium` searches): a loll between two coarse heels, GZ up through zero and down
    again before the next, is found whatever the heels asked for."""
    hs = sorted((h for h in sols if side * h >= 0.0), key=lambda h: side * h)
    f = [side * gz_of(sols[h]) for h in hs]

    def fn(r):
        return side * gz_of(r)

    for i in range(len(hs) - 1):
        if f[i] < 0.0 <= f[i + 1]:
            return refine(sw, hs[i], sols[hs[i]], hs[i + 1], sols[hs[i + 1]], theta, fn)
    for i in range(len(hs) - 1):
        n = int(math.ceil(abs(hs[i + 1] - hs[i]) / step - 1e-9))
        a, ra, fa = hs[i], sols[hs[i]], f[i]
        for k in range(1, n):
            t = hs[i] + (hs[i + 1] - hs[i]) * k / n
            try:
                rt = solve_near(sw, t, ra, theta)
            except ConvergenceError:
                break
            ft = fn(rt)
            if fa < 0.0 <= ft:
                return refine(sw, a, ra, t, rt, theta, fn)
            a, ra, fa = t, rt, ft
    return None


def vanishing_angle(sw, sols, side, theta, linear, start=0.0):
    """θv (deg, a magnitude) on the sweep's own curve: the root of s·GZ where it falls
    through zero (:func:`refine`, to |GZ| <= 1e-12 L), or None.

    ``linear`` is θv read off the computed heels (the first fall through zero after GZ
    max, linearly interpolated); its bracket is refined. Where it is None but s·GZ is not
    positive at the heel next beyond the equilibrium ``start`` (signed), GZ max and θv lie
    between the two, hidden by the grid (a loll on coarse heels): the exact curve is
    solved inside that step until s·GZ > 0, and θv refined from there."""
    hs = sorted((h for h in sols if side * h >= 0.0), key=lambda h: side * h)
    f = [side * gz_of(sols[h]) for h in hs]

    def fn(r):
        return side * gz_of(r)

    for i in range(len(hs) - 1):
        if (linear is not None and f[i] > 0.0 >= f[i + 1]
                and side * hs[i] <= linear <= side * hs[i + 1]):
            return abs(refine(sw, hs[i], sols[hs[i]], hs[i + 1], sols[hs[i + 1]], theta,
                              fn)[0])
    if linear is not None or start not in sols:
        return None
    j = hs.index(start)
    if j + 1 >= len(hs) or f[j + 1] > 0.0 or f[j] > 0.0:
        return None
    a, b = hs[j], hs[j + 1]
    for frac in (0.5, 0.25, 0.1, 0.01, 0.001):
        t = a + (b - a) * frac
        try:
            rt = solve_near(sw, t, sols[a], theta)
        except ConvergenceError:
            return None
        if fn(rt) > 0.0:
            return abs(refine(sw, t, rt, b, sols[b], theta, fn)[0])
    return None


def end_at_open_edges(sw, sols, theta, keep, notes, list_side=None):
    """End each side of the curve at the heel where the hull's open edges reach the water.

    On each side s (+1, −1), the first computed heel at which the lowest open-edge vertex
    is under water and the one before it bracket the root of that vertex's height; it is
    solved on the curve (:func:`trihydro.stability.search.refine`, to a height in
    [0, 2·10⁻¹² L]: the rim on the water is dry, as a sill is), the heels beyond are
    dropped from ``sols`` and the root added. Nothing is done (the points' own check
    then refuses the heels) for an unwelded mesh or open edges under water at 0°. A body
    that lists to ``list_side`` and whose rim goes under on that side before its
    equilibrium heel ``keep`` (None: not found) floods before it floats there: an error.
    Both sides are decided before either is cut. Returns {s: (heel, what)}.
    """
    body = sw.body
    oe = body.open_edges
    hulls = getattr(body, "hulls", None) or []
    if not len(oe) or any(getattr(c, "weld_gap", None) for c in hulls):
        return {}
    P = body.vertices[np.unique(oe)]
    tol = 1e-12 * body.length
    names = sorted({body.part_names[i] for i in body.open_edge_part.tolist()})
    what = "open edges of %s" % ", ".join('"%s"' % n for n in names)

    def low(r):
        return float(r.state.plane.heights(P).min())

    plan = {}
    for s in (1, -1):
        hs = sorted((h for h in sols if s * h >= 0.0), key=lambda h: s * h)
        m = [low(sols[h]) for h in hs]
        if m[0] < 0.0:
            return {}
        i = next((k for k, v in enumerate(m) if v < 0.0), None)
        if i is None:
            continue
        a, b = hs[i - 1], hs[i]
        t, r = a, sols[a]
        if m[i - 1] > tol:
            t, r = refine(sw, a, sols[a], b, sols[b], theta, lambda q: low(q) - tol, tol)
            if low(r) < 0.0:                # the bracket ran out first: its dry end
                t, r = a, sols[a]
        if s == list_side and (keep is None or s * keep >= s * t):
            side = "starboard" if s > 0 else "port"
            raise TrihydroError(
                "the %s reach the water at heel %.4f deg (%s down), before the body comes "
                "to rest at its list to %s (%s): it floods over them" % (
                    what, t, side, side, "no equilibrium heel short of that" if keep is None
                    else "the equilibrium heel %.4f deg is beyond" % keep))
        plan[s] = (float(t), r, hs[i:])
    for s, (t, r, gone) in plan.items():
        for h in gone:
            del sols[h]
        sols[t] = r
        note(notes, "the %s (z = %.4g to %.4g m) reach the water at heel %.4f deg (%s "
             "down): the body floods over them there, so the curve ends at that heel, "
             "taken as a downflooding angle (not computed: %s)"
             % (what, P[:, 2].min(), P[:, 2].max(), t, "starboard" if s > 0 else "port",
                "heel %g deg" % gone[0] if len(gone) == 1 else
                "heels %g to %g deg" % (gone[0], gone[-1])))
    return {s: (t, what) for s, (t, _, _) in plan.items()}


def exact_immersion(sw, sols, theta, s, hm, angle, q):
    """Where the point(s) q (N, 3) meet the waterplane, not the linear interpolation of
    their heights: a root of their least height on the curve itself (θf and θd alike),
    on the side s (computed heel magnitudes hm, increasing), bracketed by the computed
    heels around ``angle`` (the linear estimate; returned as it is when 0 or None)."""
    if not angle:
        return angle
    i = int(np.searchsorted(hm, angle)) - 1
    i = max(0, min(i, len(hm) - 2))
    a, b = float(s * hm[i]), float(s * hm[i + 1])
    q = np.asarray(q, dtype=float).reshape(-1, 3)
    return abs(refine_zero(sw, a, sols[a], b, sols[b], theta,
                           lambda r: float(r.state.plane.heights(q).min())))


def immersion_on_curve(result, q, side):
    """The first heel (deg, a magnitude) on ``side`` (+1 starboard, −1 port) at which the
    point(s) ``q`` (N, 3) go under water, solved on the exact curve of ``result`` (a
    :class:`GZResult` of :func:`gz_curve`), as θf and θd are: the computed heels bracket
    the immersion (the least height s_i ≥ 0 > s_i+1), and Illinois false position on
    s(φ), each trial an exact solve at its heel, finds the root. 0 when under water at
    0°, None when never under water in the computed range."""
    pts = sorted((p for p in result.curve_points if side * p.heel >= 0.0),
                 key=lambda p: side * p.heel)
    q = np.asarray(q, dtype=float).reshape(-1, 3)
    hm = np.array([side * p.heel for p in pts])
    lin = immersion_angle(hm, [float(p.plane.heights(q).min()) for p in pts])
    sw, sols, theta = result.sweep
    return exact_immersion(sw, sols, theta, side, hm, lin, q)


def vanishing_on_curve(result, a, b, side):
    """The heel (deg, a magnitude) between the computed heel magnitudes a and b on
    ``side`` where side·GZ falls through zero, solved on the exact curve of ``result``
    (Illinois false position, each trial an exact solve; to |GZ| ≤ 1e-12 L)."""
    sw, sols, theta = result.sweep
    ha, hb = float(side * a), float(side * b)
    return abs(refine_zero(sw, ha, sols[ha], hb, sols[hb], theta,
                           lambda r: side * gz_of(r)))
