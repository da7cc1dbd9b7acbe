"""Sections of the hulls by a plane, and their areas under a waterplane.

The midship section gives C_M = A_M / (B T): :func:`section_segments` cuts the hulls by
the plane x = x_ref (any plane: the tree finds the triangles near it) into oriented
segments, and :func:`station_area` (one waterplane, any attitude) or
:func:`submerged_section_areas` (upright, many drafts at once) close them along the
waterline chord and sum the shoelace, A = ½ Σ (y_a z_b − y_b z_a), over the wet parts.
"""
from __future__ import annotations

import numpy as np

from ..geometry.clip import clip_below
from ..geometry.plane import Plane
from .dry import heights


def section_segments(body, point, normal):
    """Oriented section of the hulls by the plane (point, normal).

    Returns the cap segments, shape (S, 2, 3), of the part behind the plane (the side
    that ``normal`` points away from), counter-clockwise about ``normal``. Only the
    triangles the tree finds near the plane are looked at.
    """
    _, _, cand = body.tree.query(point, normal)
    tris = np.take(body.tris, cand, axis=0)
    t = heights(tris, Plane(point, normal))
    cut = (t.min(axis=1) < 0) & (t.max(axis=1) >= 0)
    _, seg, _ = clip_below(tris[cut], t[cut])
    return seg


def station_area(body, plane, x_ref):
    """Submerged area of the station x = ``x_ref`` (vertical, whatever the attitude)
    under the waterplane ``plane``, m².

    In the station's plane, the waterplane k·(r − p) = 0 is the line
    k_y y + k_z z = c; with n = |(k_y, k_z)|, the frame e₁ = (0, k_z, −k_y)/n along it
    and z″ = k·(r − p)/n (the distance from it, negative under water) is orthonormal and
    right-handed about +x, so the shoelace of the wet parts in (e₁·r, z″) is the area
    itself at every trim and heel. A waterplane square to x (n = 0: on end) leaves the
    station wholly wet or wholly dry.
    """
    xs = np.array([1.0, 0.0, 0.0])
    seg = section_segments(body, np.array([float(x_ref), 0.0, 0.0]), xs)
    if len(seg) == 0:
        return 0.0
    k = np.asarray(plane.normal, float)
    rel = seg - np.asarray(plane.point, float)
    n = float(np.hypot(k[1], k[2]))
    if n <= 1e-12:
        if float(k @ (np.array([float(x_ref), 0.0, 0.0]) - plane.point)) >= 0.0:
            return 0.0
        z = rel[..., 2]
        return float(_wet_shoelace(rel[..., 1], z - (z.max() + 1.0)))
    e1 = np.array([0.0, k[2], -k[1]]) / n
    return float(_wet_shoelace(rel @ e1, (rel @ k) / n))


def submerged_section_areas(seg, drafts):
    """Upright :func:`station_area` of one section (normal +x) at many drafts.

    Parameters
    ----------
    seg : ndarray, shape (S, 2, 3)
        Oriented section segments (normal +x), see :func:`section_segments`.
    drafts : ndarray, shape (D,)

    Returns
    -------
    ndarray, shape (D,)
    """
    if not len(seg):
        return np.zeros(len(drafts))
    z = seg[None, :, :, 2] - np.asarray(drafts, float)[:, None, None]      # (D, S, 2)
    return _wet_shoelace(np.broadcast_to(seg[None, :, :, 1], z.shape), z)


def _wet_shoelace(y, z):
    """½ Σ (y_a z_b − y_b z_a) over segments clipped to z < 0; shapes (..., S, 2) -> (...)."""
    wet = z < 0
    one = wet[..., 0] ^ wet[..., 1]
    t = np.where(one, z[..., 0] / np.where(one, z[..., 0] - z[..., 1], 1.0), 0.0)
    yc = y[..., 0] + t * (y[..., 1] - y[..., 0])
    a_dry = one & ~wet[..., 0]            # replace the dry end by the cut point (z = 0)
    b_dry = one & ~wet[..., 1]
    ya = np.where(a_dry, yc, y[..., 0])
    za = np.where(a_dry, 0.0, z[..., 0])
    yb = np.where(b_dry, yc, y[..., 1])
    zb = np.where(b_dry, 0.0, z[..., 1])
    keep = wet[..., 0] | wet[..., 1]
    return 0.5 * np.where(keep, ya * zb - yb * za, 0.0).sum(axis=-1)
