"""Points, curves and chord counts: the numeric helpers of the sampler.

- :func:`weld_points` merges points closer than a tolerance (shifted grids, no tree);
- :class:`CurveEval` is a parametric curve with a lookup table, for projections;
- :func:`polyline_need` counts the intervals a chord tolerance needs along polylines;
- :func:`bspline_basis` and :func:`nurbs_grid` evaluate a NURBS surface on a grid.
"""
from __future__ import annotations

import bisect
import math

import numpy as np

from ..geometry.topology import group_rows


def xyz(p):
    """(x, y, z) of a Point3d (RhinoCommon or rhino3dm)."""
    return (p.X, p.Y, p.Z)


def weld_points(points, tol):
    """Labels that merge points closer than ``tol`` (∞-norm), and the representatives.

    Eight shifted grids of cell 2·tol: any two points within tol share a cell in one of
    them, on every axis at once. Labels propagate to the smallest index in each group.

    Returns
    -------
    labels : ndarray of int, shape (N,)
        Index of the representative (the smallest merged index) of each point.
    """
    p = np.asarray(points, float).reshape(-1, 3)
    n = len(p)
    lab = np.arange(n)
    if n < 2 or not tol > 0:
        return lab
    cell = 2.0 * tol
    base = p.min(axis=0)
    q = (p - base) / cell
    for _ in range(4):
        changed = False
        for ox in (0.0, 0.5):
            for oy in (0.0, 0.5):
                for oz in (0.0, 0.5):
                    key = np.floor(q + np.array([ox, oy, oz])).astype(np.int64)
                    inv = group_rows(key)[2]                # the cell of each point
                    gmin = np.full(inv.max() + 1, n, dtype=np.int64)
                    np.minimum.at(gmin, inv, lab)
                    new = gmin[inv]
                    if np.any(new != lab):
                        changed = True
                        lab = new
        # Chains (a ~ b ~ c) settle by pointer jumping.
        lab = lab[lab]
        if not changed:
            break
    # Only merge pairs really within tol of their representative.
    far = np.abs(p - p[lab]).max(axis=1) > 2.0 * tol
    lab[far] = np.nonzero(far)[0]
    return lab


class CurveEval:
    """A parametric curve f(t) -> (3,) with a lookup table for projections."""

    def __init__(self, f, t0, t1, breaks=(), per_span=8):
        """Curve f on [t0, t1]; a table of ``per_span`` points per span between ``breaks``."""
        self.f = f
        self.t0 = float(t0)
        self.t1 = float(t1)
        b = [x for x in breaks if self.t0 < x < self.t1]
        b = np.unique(np.array([self.t0] + b + [self.t1]))
        ts = [np.linspace(b[i], b[i + 1], per_span + 1)[:-1] for i in range(len(b) - 1)]
        self.breaks = b
        self.ts = np.concatenate(ts + [np.array([self.t1])]) if ts else np.array([self.t0, self.t1])
        self._tl = self.ts.tolist()                 # for bisect
        # Projections already made, by (x, lo, hi): the faces on both sides of an edge
        # often offer it the very same points.
        self._done = {}
        self.pts = np.array([f(t) for t in self.ts], float)
        # The table's segments, for the nearest-segment search of each projection.
        self._A = self.pts[:-1]
        self._AB = self.pts[1:] - self._A
        self._L2 = np.maximum((self._AB ** 2).sum(axis=1), 1e-300)

    def project(self, x, lo=None, hi=None):
        """Parameter of the closest point to x (Gauss-Newton from the table), and distance.

        Parameters
        ----------
        x : array_like, shape (3,)
        lo, hi : float, optional
            The parameter range searched (default: the whole curve).

        Returns
        -------
        t : float
        dist : float
            |f(t) − x|.
        """
        x = np.asarray(x, float)
        ts, A, AB, L2 = self._run(lo, hi)
        # Nearest table *segment*: on a closed curve the first and last table points are
        # the same point, but only one of the two end segments passes near x.
        s = np.clip(((x - A) * AB).sum(axis=1) / L2, 0.0, 1.0)
        d2 = ((A + s[:, None] * AB - x) ** 2).sum(axis=1)
        k = int(np.argmin(d2))
        return self._newton(x, ts, k, float(s[k]), lo, hi)

    def project_many(self, X, lo=None, hi=None):
        """:meth:`project` of each row of X: parameters (N,) and distances (N,).

        The nearest table segment of every point at once, as an (N, M) array (the same
        arithmetic as :meth:`project`), then each point's Newton iterations.
        """
        X = np.asarray(X, float).reshape(-1, 3)
        t = np.empty(len(X))
        dist = np.empty(len(X))
        if not len(X):
            return t, dist
        ts, A, AB, L2 = self._run(lo, hi)
        step = max(1, 2 ** 16 // len(A))           # (N, M) blocks of at most 64 k pairs
        for c in range(0, len(X), step):
            Xc = X[c:c + step]
            s = np.clip(((Xc[:, None, :] - A) * AB).sum(axis=2) / L2, 0.0, 1.0)
            d2 = ((A + s[:, :, None] * AB - Xc[:, None, :]) ** 2).sum(axis=2)
            ks = np.argmin(d2, axis=1)
            sk = s[np.arange(len(Xc)), ks]
            for n in range(len(Xc)):
                t[c + n], dist[c + n] = self._newton(Xc[n], ts, int(ks[n]), float(sk[n]),
                                                     lo, hi)
        return t, dist

    def _run(self, lo, hi):
        """The table's parameters and segments within [lo, hi]: (ts, A, AB, L2)."""
        if lo is None and hi is None:
            return self.ts, self._A, self._AB, self._L2
        lo = self.t0 if lo is None else lo
        hi = self.t1 if hi is None else hi
        # The table points in [lo, hi] (the table is sorted): a run of it.
        i0 = bisect.bisect_left(self._tl, lo - 1e-15)
        i1 = bisect.bisect_right(self._tl, hi + 1e-15)
        if i1 - i0 >= 2:
            return (self.ts[i0:i1], self._A[i0:i1 - 1], self._AB[i0:i1 - 1],
                    self._L2[i0:i1 - 1])
        ts = np.array([lo, hi])
        pts = np.array([self.f(lo), self.f(hi)], float)
        AB = pts[1:] - pts[:-1]
        return ts, pts[:-1], AB, np.maximum((AB ** 2).sum(axis=1), 1e-300)

    def _newton(self, x, ts, k, sk, lo, hi):
        """Newton on |f(t) − x|² from segment k at fraction sk: (t, distance).

        t ← t − (r · f′) / (f′ · f′), r = f(t) − x, f′ by a central difference of step
        10⁻⁶ × the domain, clamped to the segments either side of k. Plain floats: the
        3-vectors are too small for numpy to pay off.
        """
        x0, x1, x2 = float(x[0]), float(x[1]), float(x[2])
        key = (x0, x1, x2, lo, hi)
        out = self._done.get(key)
        if out is None:
            out = self._done[key] = self._iterate(x0, x1, x2, ts, k, sk, lo, hi)
        return out

    def _iterate(self, x0, x1, x2, ts, k, sk, lo, hi):
        """The iterations of :meth:`_newton`."""
        lo = self.t0 if lo is None else lo
        hi = self.t1 if hi is None else hi
        a = max(float(ts[max(k - 1, 0)]), lo)
        b = min(float(ts[min(k + 2, len(ts) - 1)]), hi)
        t = float(ts[k] + sk * (ts[k + 1] - ts[k]))
        f, t0, t1 = self.f, self.t0, self.t1
        span = max(t1 - t0, 1e-300)
        h = 1e-6 * span
        best_t, best_d = t, math.inf
        for _ in range(25):
            p0, p1, p2 = f(t)
            r0, r1, r2 = p0 - x0, p1 - x1, p2 - x2
            dist = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
            if dist < best_d:
                best_t, best_d = t, dist
            if dist == 0.0 and a <= t <= b:
                break               # on x: the step would be 0, skip its derivative
            tp, tm = min(t + h, t1), max(t - h, t0)
            if not tp > tm:
                break
            q0, q1, q2 = f(tp)
            m0, m1, m2 = f(tm)
            w = tp - tm
            d0, d1, d2 = (q0 - m0) / w, (q1 - m1) / w, (q2 - m2) / w
            dd = d0 * d0 + d1 * d1 + d2 * d2
            if dd <= 0.0:
                break
            tn = min(max(t - (r0 * d0 + r1 * d1 + r2 * d2) / dd, a), b)
            if abs(tn - t) <= 1e-15 * span:
                break
            t = tn
        else:
            # Out of iterations: the last step's point is not evaluated yet.
            p0, p1, p2 = f(t)
            r0, r1, r2 = p0 - x0, p1 - x1, p2 - x2
            dist = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
            if dist < best_d:
                best_t, best_d = t, dist
        return best_t, best_d


def polyline_need(P, tol):
    """Intervals needed by polylines for a chord tolerance.

    Parameters
    ----------
    P : ndarray, shape (R, m + 1, 3)
        R fine polylines of m segments.
    tol : float

    Returns
    -------
    need : ndarray, shape (R,)
        Σ_i √(c_i α_i / 8δ): chord length c_i times the turning angle α_i at the segment
        (the mean of the angles at its ends), per polyline; an arc of radius R turning by
        Θ gives Θ √(R / 8δ), so that each of its chords deviates by at most δ.
    length : ndarray, shape (R,)
        Polyline lengths.
    turning : ndarray, shape (R,)
        Total turning angle Σ α (radians).
    """
    c = np.diff(P, axis=1)                                     # (R, m, 3)
    cl = np.linalg.norm(c, axis=2)
    length = cl.sum(axis=1)
    if P.shape[1] < 3:
        return np.zeros(len(P)), length, np.zeros(len(P))
    a, b = c[:, :-1], c[:, 1:]
    na, nb = cl[:, :-1], cl[:, 1:]
    with np.errstate(invalid="ignore", divide="ignore"):
        cosang = np.einsum("rik,rik->ri", a, b) / (na * nb)
    ang = np.arccos(np.clip(np.nan_to_num(cosang, nan=1.0), -1.0, 1.0))   # (R, m-1)
    # Chords of round-off size (a row at a pole) have no meaningful direction.
    tiny = 1e-9 * max(float(cl.max()), 1e-300)
    ang[(na <= tiny) | (nb <= tiny)] = 0.0
    seg = np.zeros_like(cl)
    seg[:, :-1] += 0.5 * ang
    seg[:, 1:] += 0.5 * ang
    seg[:, 0] += 0.5 * ang[:, 0]
    seg[:, -1] += 0.5 * ang[:, -1]
    need = np.sqrt(np.maximum(cl * seg, 0.0) / (8.0 * tol)).sum(axis=1)
    return need, length, ang.sum(axis=1)


def bspline_basis(knots, degree, t):
    """The B-spline basis functions of an openNURBS knot vector at parameters t.

    Parameters
    ----------
    knots : array_like, shape (n + p − 1,)
        openNURBS knots (no superfluous end knots) of n control points, degree p.
    degree : int
    t : array_like, shape (m,)

    Returns
    -------
    B : ndarray, shape (m, n)
        B[a, i] = N_i,p(t_a) (Cox–de Boor, The NURBS Book A2.2); a row sums to 1.
    """
    T = np.asarray(knots, float)
    t = np.asarray(t, float)
    p = int(degree)
    n = len(T) - p + 1
    # Span s holds t in [T[s + p − 1], T[s + p]) and uses control points s .. s + p.
    s = np.clip(np.searchsorted(T, t, side="right") - p, 0, n - p - 1)
    N = np.zeros((len(t), p + 1))
    N[:, 0] = 1.0
    left = np.zeros((len(t), p + 1))
    right = np.zeros((len(t), p + 1))
    for r in range(1, p + 1):
        left[:, r] = t - T[s + p - r]
        right[:, r] = T[s + p + r - 1] - t
        saved = np.zeros(len(t))
        for q in range(r):
            den = right[:, q + 1] + left[:, r - q]
            temp = N[:, q] / np.where(den != 0.0, den, 1.0)
            N[:, q] = saved + right[:, q + 1] * temp
            saved = left[:, r - q] * temp
        N[:, r] = saved
    B = np.zeros((len(t), n))
    rows = np.arange(len(t))[:, None]
    B[rows, s[:, None] + np.arange(p + 1)] = N
    return B


def nurbs_grid(form, U, V):
    """Points of a NURBS surface at the grid U × V.

    Parameters
    ----------
    form : tuple
        (knots u, knots v, degree u, degree v, P, w): openNURBS knots, Euclidean control
        points P (nu, nv, 3) and weights w (nu, nv).
    U, V : array_like, shape (a,), (b,)

    Returns
    -------
    ndarray, shape (a, b, 3)
        S(u, v) = Σ_ij N_i(u) N_j(v) w_ij P_ij / Σ_ij N_i(u) N_j(v) w_ij.

    Raises
    ------
    ValueError
        Knots that do not fit the control points.
    """
    ku, kv, pu, pv, P, w = form
    Bu = bspline_basis(ku, pu, U)
    Bv = bspline_basis(kv, pv, V)
    nu, nv = w.shape
    if Bu.shape[1] != nu or Bv.shape[1] != nv:
        raise ValueError("knots and control points do not match")
    H = np.concatenate([P * w[:, :, None], w[:, :, None]], axis=2)        # (nu, nv, 4)
    # Two matrix products (u, then v): a three-operand einsum loops over every index.
    Q = (Bu @ H.reshape(nu, nv * 4)).reshape(len(Bu), nv, 4)               # (a, nv, 4)
    H = Bv @ Q                                                             # (a, b, 4)
    with np.errstate(divide="ignore", invalid="ignore"):
        return H[:, :, :3] / H[:, :, 3:]
