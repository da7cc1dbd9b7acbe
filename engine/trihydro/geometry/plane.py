"""Waterplanes: a point and a unit normal in body axes, and the draft/heel/trim convention.

Convention (documented in the README):

- Body axes: x forward, y to port, z up; z = 0 is the baseline.
- Heel φ and trim θ are the roll and pitch Euler angles of the body (aerospace Z-Y-X
  order with zero yaw): the body is first rolled by φ about its own x axis, then pitched by
  θ about the horizontal transverse axis. Heel > 0 puts starboard down, trim > 0 puts the
  bow down. The upward vertical in body axes is then

      k = (−sin θ, sin φ cos θ, cos φ cos θ).

  Heel runs over (−180°, 180°]; trim over [−90°, 90°].
- The plane of a draft T passes through (x_ref, 0, T). Given a plane (p, k), its draft is
  the height above z = 0 at which it crosses the vertical body line x = x_ref, y = 0.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import TrihydroError


def normal_from_angles(heel_deg, trim_deg):
    """Unit upward normal k in body axes for a heel and trim (degrees).

    k = (−sin θ, sin φ cos θ, cos φ cos θ), shape (3,).
    """
    phi = math.radians(heel_deg)
    theta = math.radians(trim_deg)
    return np.array([-math.sin(theta), math.sin(phi) * math.cos(theta),
                     math.cos(phi) * math.cos(theta)])


def angles_from_normal(k):
    """Heel and trim (degrees) of a unit normal k: θ = asin(−k_x), φ = atan2(k_y, k_z)."""
    k = np.asarray(k, float)
    theta = math.asin(max(-1.0, min(1.0, -k[0])))
    phi = math.atan2(k[1], k[2]) if abs(k[1]) + abs(k[2]) > 1e-15 else 0.0
    return math.degrees(phi) + 0.0, math.degrees(theta) + 0.0   # no "-0.0"


def plane_frame(k):
    """Orthonormal frame of a plane, rows (e1, e2, k), shape (3, 3).

    e1 is the body x axis projected on the plane (the plane's own longitudinal axis),
    e2 = k × e1 (its transverse axis, to port when upright). Where the plane is normal to
    x, e1 is taken from the body z axis instead.
    """
    k = np.asarray(k, float)
    # On three floats (a solver asks at every kernel call; numpy's small-array calls
    # cost more than the arithmetic).
    kx, ky, kz = (float(x) for x in k)
    ax, ay, az = 1.0 - kx * kx, -kx * ky, -kx * kz
    n1 = math.sqrt(ax * ax + ay * ay + az * az)
    if n1 < 1e-9:
        ax, ay, az = -kz * kx, -kz * ky, 1.0 - kz * kz
        n1 = math.sqrt(ax * ax + ay * ay + az * az)
    ax, ay, az = ax / n1, ay / n1, az / n1
    return np.array([[ax, ay, az],
                     [ky * az - kz * ay, kz * ax - kx * az, kx * ay - ky * ax],
                     [kx, ky, kz]])


def _triple(v):
    """(x, y, z) in plain numbers, for messages."""
    return "(%s)" % ", ".join("%.6g" % (float(x) + 0.0) for x in v)


class Plane:
    """A plane through ``point`` with unit ``normal`` (pointing out of the water), body axes.

    Parameters
    ----------
    point : array_like, shape (3,)
    normal : array_like, shape (3,)
        Normalised on construction.
    """

    __slots__ = ("point", "normal")

    def __init__(self, point, normal):
        p = np.asarray(point, float).reshape(3)
        k = np.asarray(normal, float).reshape(3)
        n = float(np.linalg.norm(k))
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(k))):
            raise TrihydroError("waterplane: the point and normal must be finite (got "
                                "point %s, normal %s)" % (_triple(p), _triple(k)))
        if n == 0.0:
            raise TrihydroError("waterplane: the normal %s has no direction" % _triple(k))
        self.point = p
        self.normal = k / n

    @classmethod
    def from_draft(cls, draft, heel=0.0, trim=0.0, x_ref=0.0):
        """The plane through (x_ref, 0, draft) for a heel and trim in degrees."""
        return cls([x_ref, 0.0, draft], normal_from_angles(heel, trim))

    @classmethod
    def from_values(cls, values):
        """From six numbers px, py, pz, nx, ny, nz."""
        v = [float(x) for x in values]
        if len(v) != 6:
            raise TrihydroError("waterplane: expected PX,PY,PZ,NX,NY,NZ (6 numbers), got %d"
                                % len(v))
        return cls(v[:3], v[3:])

    def frame(self):
        """Rows (e1, e2, k); see :func:`plane_frame`."""
        return plane_frame(self.normal)

    def heights(self, points):
        """Signed heights s = (r − p)·k of points, shape (..., 3) -> (...)."""
        return (np.asarray(points) - self.point) @ self.normal

    def draft_at(self, x_ref):
        """Height above z = 0 where the plane crosses the line (x_ref, 0, z); NaN if vertical."""
        p, k = self.point, self.normal
        if abs(k[2]) < 1e-12:
            return float("nan")
        return float(p[2] - (k[0] * (x_ref - p[0]) + k[1] * (0.0 - p[1])) / k[2])

    def angles(self):
        """(heel, trim) in degrees."""
        return angles_from_normal(self.normal)

    def offset(self, distance):
        """The parallel plane moved by ``distance`` along the normal."""
        return Plane(self.point + distance * self.normal, self.normal)

    def as_dict(self):
        """``{"point": [x, y, z], "normal": [nx, ny, nz]}`` (body axes)."""
        return {"point": [float(x) for x in self.point],
                "normal": [float(x) for x in self.normal]}

    def __repr__(self):
        return "Plane(point=%s, normal=%s)" % (np.round(self.point, 6).tolist(),
                                               np.round(self.normal, 9).tolist())
