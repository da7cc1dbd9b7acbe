"""The GZ curve and its pure helpers.

The bundled file ``data/is2008.toml`` holds the 2008 IS Code, Part A, 2.2 and 2.3.

The GZ curve model
------------------
A GZ curve is given by samples ``(heel_deg[i], gz[i])`` with strictly increasing heel.
Between samples it is **piecewise linear**: that interpolant *is* the curve for every
primitive here. The trapezoid rule is exact for it, so areas are exact integrals of the
interpolant between any two angles (ends interpolated), a maximum of the interpolant lies
on a sample or an end, and a crossing of GZ with a constant arm is exact by linear
interpolation (with a cos-law arm it is solved by bisection to machine precision).
The error against the true, smooth GZ curve is the sampling error of the caller's grid:
for a step h (rad) the area error is at most ``(b − a) h² max|GZ''| / 12``.

Angles are in degrees everywhere in the API; areas are in m·rad.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from ...errors import TrihydroError

__all__ = ["GZCurve", "area_under", "gz_max", "gz_max_between",
           "angle_of_vanishing_stability", "crossing_angles", "equilibrium_heel",
           "first_peak", "DEG"]

DEG = math.pi / 180.0


@dataclass
class GZCurve:
    """A righting-lever curve and the loading-condition data the criteria need.

    Parameters
    ----------
    heel_deg : array_like, shape (n,)
        Heel angles (deg), strictly increasing, n >= 2. The range must contain 0°; it may
        extend to negative heel (otherwise the weather criterion mirrors the curve,
        GZ(−φ) = −GZ(φ)).
    gz : array_like, shape (n,)
        Righting lever GZ (m) at each heel; positive = righting.
    gm0 : float, optional
        Initial metacentric height, corrected for free surfaces (m).
    theta_f : float, optional
        First downflooding (flooding) angle (deg); ``None`` means no opening: +inf.
    theta_d : float, optional
        Deck-edge immersion angle (deg); ``None`` means +inf.
    displacement : float, optional
        Displacement Δ (t).
    list_angle : float
        The equilibrium heel (deg, >= 0: the curve is given on the side of the list); the
        areas are measured from it when evaluated with ``areas_from="equilibrium"``.
    theta_v : float, optional
        The angle of vanishing stability (deg) when known exactly (a GZ sweep's root of
        GZ, :func:`trihydro.stability.search.vanishing_angle`); ``None``: read off the
        samples (:func:`angle_of_vanishing_stability`).
    floods_at_end : bool
        The curve ends where the body floods (an open boat's rim reaching the water, at
        θf): a check that needs a heel beyond its end fails, instead of asking for more
        heels.
    """

    heel_deg: Any
    gz: Any
    gm0: Optional[float] = None
    theta_f: Optional[float] = None
    theta_d: Optional[float] = None
    displacement: Optional[float] = None
    list_angle: float = 0.0
    theta_v: Optional[float] = None
    floods_at_end: bool = False

    def __post_init__(self):
        h = np.asarray(self.heel_deg, dtype=float)
        g = np.asarray(self.gz, dtype=float)
        if h.ndim != 1 or g.ndim != 1 or h.shape != g.shape:
            raise TrihydroError(
                f"GZ curve: heel_deg and gz must be 1-D arrays of the same length "
                f"(got shapes {h.shape} and {g.shape})")
        if h.size < 2:
            raise TrihydroError("GZ curve: at least two samples are needed")
        if not (np.all(np.isfinite(h)) and np.all(np.isfinite(g))):
            raise TrihydroError("GZ curve: heel_deg and gz must be finite")
        if np.any(np.diff(h) <= 0.0):
            raise TrihydroError("GZ curve: heel_deg must be strictly increasing")
        if not h[0] <= 0.0 <= h[-1]:
            raise TrihydroError(
                f"GZ curve: the heel range [{h[0]:g}°, {h[-1]:g}°] must contain 0°")
        for name in ("gm0", "theta_f", "theta_d", "displacement"):
            v = getattr(self, name)
            if v is not None:
                if isinstance(v, bool) or not math.isfinite(float(v)):
                    raise TrihydroError(f"GZ curve: {name} must be a finite number or None")
                setattr(self, name, float(v))
        la = self.list_angle
        if la is None or isinstance(la, bool) or not math.isfinite(float(la)) or la < 0:
            raise TrihydroError("GZ curve: list_angle must be a finite angle >= 0 (deg; give "
                                "the curve on the side of the list)")
        self.list_angle = float(la)
        if self.displacement is not None and self.displacement <= 0.0:
            raise TrihydroError("GZ curve: displacement must be positive")
        self.heel_deg = h
        self.gz = g


def _segment(heel_deg, gz, a_deg, b_deg):
    """Samples of the piecewise-linear curve on [a, b], ends interpolated (a <= b)."""
    inside = (heel_deg > a_deg) & (heel_deg < b_deg)
    x = np.concatenate(([a_deg], heel_deg[inside], [b_deg]))
    return x, np.interp(x, heel_deg, gz)


class CurveRangeError(TrihydroError):
    """An angle outside the GZ curve's heels: ``angle``, ``lo`` and ``hi`` (deg), so that
    a caller can say which heels (``--heel``) to extend."""

    def __init__(self, angle, lo, hi):
        super().__init__(f"angle {angle:g}° is outside the GZ curve's range [{lo:g}°, "
                         f"{hi:g}°]; extend the curve rather than extrapolate it")
        self.angle, self.lo, self.hi = angle, lo, hi


def _check_range(heel_deg, *angles):
    lo, hi = float(heel_deg[0]), float(heel_deg[-1])
    for a in angles:
        if not (lo - 1e-9 <= a <= hi + 1e-9):
            raise CurveRangeError(a, lo, hi)


def area_under(heel_deg, gz, a_deg, b_deg):
    """Exact area under the piecewise-linear GZ curve between two angles.

    Implements ``A = ∫_a^b GZ(φ) dφ`` (φ in rad) for the linear interpolant of the
    samples: the trapezoid rule over the samples strictly inside (a, b) plus the two
    interpolated ends, ``Σ ½ (GZ_i + GZ_{i+1}) (φ_{i+1} − φ_i)``, which is exact for a
    piecewise-linear function. ``b < a`` gives the negative of the area from b to a.

    Parameters
    ----------
    heel_deg : array_like, shape (n,)
        Heel angles (deg), strictly increasing.
    gz : array_like, shape (n,)
        Righting levers (m).
    a_deg, b_deg : float
        Integration bounds (deg), inside the sampled range.

    Returns
    -------
    float
        Area (m·rad).
    """
    h = np.asarray(heel_deg, dtype=float)
    g = np.asarray(gz, dtype=float)
    a, b = float(a_deg), float(b_deg)
    _check_range(h, a, b)
    if a == b:
        return 0.0
    sign = 1.0
    if b < a:
        a, b, sign = b, a, -1.0
    x, y = _segment(h, g, a, b)
    return sign * float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x))) * DEG


def gz_max_between(heel_deg, gz, a_deg, b_deg):
    """Maximum of the piecewise-linear GZ curve on [a, b] and the (first) angle of it.

    The maximum of a piecewise-linear function lies on a sample or an end.

    Returns
    -------
    (float, float)
        ``(GZ_max (m), angle (deg))``.
    """
    h = np.asarray(heel_deg, dtype=float)
    g = np.asarray(gz, dtype=float)
    a, b = float(a_deg), float(b_deg)
    _check_range(h, a, b)
    if b < a:
        a, b = b, a
    x, y = _segment(h, g, a, b)
    i = int(np.argmax(y))
    return float(y[i]), float(x[i])


def gz_max(curve):
    """Maximum righting lever on the positive branch (heel >= 0) and its angle.

    Parameters
    ----------
    curve : GZCurve

    Returns
    -------
    (float, float)
        ``(GZ_max (m), theta_max (deg))``; on a plateau the first angle.
    """
    return gz_max_between(curve.heel_deg, curve.gz, 0.0, curve.heel_deg[-1])


def angle_of_vanishing_stability(curve):
    """Angle of vanishing stability θv: first downward zero crossing after GZ_max.

    Scans the positive branch from the angle of the maximum; the first sample with
    GZ <= 0 after a positive one closes the range, the crossing being linearly
    interpolated, ``θv = φ_i + (φ_{i+1} − φ_i) GZ_i / (GZ_i − GZ_{i+1})``.

    The curve's own ``theta_v``, when given (the exact root), is returned instead.

    Returns
    -------
    float or None
        θv (deg), or ``None`` when GZ stays positive to the end of the curve (or the
        maximum itself is not positive).
    """
    if getattr(curve, "theta_v", None) is not None:
        return float(curve.theta_v)
    gmax, tmax = gz_max(curve)
    if gmax <= 0.0:
        return None
    x, y = _segment(curve.heel_deg, curve.gz, tmax, curve.heel_deg[-1])
    down = np.nonzero((y[:-1] > 0.0) & (y[1:] <= 0.0))[0]
    if down.size == 0:
        return None
    i = int(down[0])
    return float(x[i] + (x[i + 1] - x[i]) * y[i] / (y[i] - y[i + 1]))


def _arm_values(arm, angles_deg):
    if callable(arm):
        v = np.asarray(arm(np.asarray(angles_deg, dtype=float)), dtype=float)
        return np.broadcast_to(v, np.shape(angles_deg)).astype(float)
    return np.full(np.shape(angles_deg), float(arm))


def crossing_angles(heel_deg, gz, arm_deg_fn, start_deg=None, stop_deg=None,
                    return_direction=False):
    """Angles where the GZ curve crosses a heeling-arm curve.

    Finds the roots of ``f(φ) = GZ(φ) − arm(φ)`` on the piecewise-linear GZ curve. A
    crossing is a change of sign of f between samples; a sample where f = 0 and the sign
    does not change (a touch) is not a crossing. With a constant arm the root inside a
    bracketing interval is exact by linear interpolation,
    ``φ = φ_i + (φ_{i+1} − φ_i) f_i / (f_i − f_{i+1})``; with a callable arm it is found
    by bisection (vectorised over all brackets) to machine precision.

    Parameters
    ----------
    heel_deg : array_like, shape (n,)
        Heel angles (deg), strictly increasing.
    gz : array_like, shape (n,)
        Righting levers (m).
    arm_deg_fn : float or callable
        Heeling arm (m): a constant, or a vectorised function of heel in degrees.
    start_deg, stop_deg : float, optional
        Keep only crossings in [start, stop].
    return_direction : bool
        Also return the direction of each crossing: +1 where GZ rises above the arm
        (a stable equilibrium), −1 where it falls below.

    Returns
    -------
    ndarray, shape (m,)
        Crossing angles (deg), increasing; with ``return_direction`` a tuple
        ``(angles, directions)``.
    """
    h = np.asarray(heel_deg, dtype=float)
    g = np.asarray(gz, dtype=float)
    f = g - _arm_values(arm_deg_fn, h)
    s = np.sign(f)
    nz = s != 0.0
    if not nz.any():  # the curves coincide: no crossing is defined
        empty = np.zeros(0)
        return (empty, empty.copy()) if return_direction else empty
    # A zero takes the sign of the last non-zero value before it, so a pass through zero
    # counts once (at the zero) and a touch does not count.
    idx = np.maximum.accumulate(np.where(nz, np.arange(s.size), 0))
    sp = s[idx]
    sp[np.cumsum(nz) == 0] = s[nz][0]
    k = np.nonzero(sp[1:] != sp[:-1])[0]
    x0, x1, f0, f1 = h[k], h[k + 1], f[k], f[k + 1]
    direction = sp[k + 1]
    if callable(arm_deg_fn):
        lo, hi = x0.copy(), x1.copy()
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            fm = np.interp(mid, h, g) - _arm_values(arm_deg_fn, mid)
            right = fm * direction > 0.0
            hi = np.where(right, mid, hi)
            lo = np.where(right, lo, mid)
        roots = np.where(f0 == 0.0, x0, 0.5 * (lo + hi))
    else:
        roots = x0 + (x1 - x0) * f0 / (f0 - f1)
    keep = np.ones(roots.shape, dtype=bool)
    if start_deg is not None:
        keep &= roots >= start_deg
    if stop_deg is not None:
        keep &= roots <= stop_deg
    if return_direction:
        return roots[keep], direction[keep]
    return roots[keep]


def equilibrium_heel(heel_deg, gz, arm_deg_fn):
    """Stable equilibrium heel under a heeling arm, on the positive branch.

    The first angle φ >= 0 where GZ rises through the arm, ``GZ(φ) = arm(φ)`` with
    ``d(GZ − arm)/dφ > 0`` (see :func:`crossing_angles`). If GZ − arm is 0 at 0° and
    becomes positive, the equilibrium is upright (0°).

    Returns
    -------
    float or None
        Heel (deg), or ``None`` if the arm exceeds GZ over the whole positive branch
        (the ship capsizes under that arm).
    """
    h = np.asarray(heel_deg, dtype=float)
    g = np.asarray(gz, dtype=float)
    x, y = _segment(h, g, 0.0, float(h[-1]))
    f = y - _arm_values(arm_deg_fn, x)
    if f[0] >= 0.0:
        later = f[f != 0.0]
        if f[0] > 0.0 or (later.size and later[0] > 0.0):
            return 0.0
    roots, direction = crossing_angles(x, y, arm_deg_fn, return_direction=True)
    up = roots[direction > 0]
    return float(up[0]) if up.size else None


def first_peak(heel_deg, gz, prominence=0.0):
    """First local maximum of the GZ curve on the positive branch.

    A sample is a peak when the curve then falls by more than ``prominence`` below it
    before it rises above it again (or the curve ends); on a plateau the first angle of
    it is taken. If there is no such peak the curve is rising to its last sample, which
    is returned.

    Parameters
    ----------
    heel_deg, gz : array_like, shape (n,)
    prominence : float
        Dips not deeper than this (m) are treated as noise.

    Returns
    -------
    (float, float)
        ``(GZ (m), angle (deg))`` of the first peak.
    """
    x, y = _segment(np.asarray(heel_deg, float), np.asarray(gz, float), 0.0,
                    float(np.asarray(heel_deg, float)[-1]))
    n = y.size
    for i in range(n):
        if i > 0 and y[i] < y[i - 1]:
            continue
        after = y[i + 1:]
        higher = np.nonzero(after > y[i])[0]
        stop = higher[0] if higher.size else after.size
        if stop and y[i] - after[:stop].min() > prominence:
            j = i  # first sample of a plateau
            while j > 0 and y[j - 1] == y[i]:
                j -= 1
            return float(y[j]), float(x[j])
        if not higher.size:
            break
    i = int(np.argmax(y))
    return float(y[i]), float(x[i])

