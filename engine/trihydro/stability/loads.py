"""What the solvers ask of a loading: its weight and centre of gravity at a waterplane.

The equilibrium and GZ solvers call ``load.gravity(plane)`` at every iterate. A solid
loading returns the same mass and G whatever the plane; a loading with free fluids
(``trihydro.loading.fluids``) moves each fluid's centre with its free surface, which stays
parallel to the sea's waterplane, or raises G by the free-surface moments.
"""
from __future__ import annotations

import numpy as np

from ..errors import TrihydroError


class FixedWeight:
    """A mass (t) at a fixed centre of gravity (m, body axes).

    Parameters
    ----------
    mass : float
    cog : array_like, shape (3,)
    """

    method = "solid"

    def __init__(self, mass, cog):
        mass = float(mass)
        cog = np.asarray(cog, dtype=float).reshape(3)
        if not mass > 0:
            raise TrihydroError("the mass must be positive (got %g t)" % mass)
        if not np.all(np.isfinite(cog)):
            raise TrihydroError("the centre of gravity must be finite (got %s)" % cog.tolist())
        self.mass = mass
        self.cog = cog

    def gravity(self, plane=None):
        """(mass t, centre of gravity (3,)) at the waterplane ``plane`` (unused here)."""
        return self.mass, self.cog

    def describe(self):
        return {"method": self.method, "mass": self.mass, "cog": self.cog.tolist()}


def _vertex_box(body):
    """(lo, hi) of the body's vertices, computed once per vertex array: a loading of
    20 000 items took 25 s recomputing it for each item's centre of gravity."""
    v = body.vertices
    cache = getattr(body, "__dict__", {}).get("_vertex_box")
    if cache is not None and cache[0] is v:
        return cache[1], cache[2]
    a = np.asarray(v, dtype=float)
    lo, hi = a.min(axis=0), a.max(axis=0)
    if hasattr(body, "__dict__"):
        body.__dict__["_vertex_box"] = (v, lo, hi)
    return lo, hi


def far_outside(body, point, where):
    """The message for a point beyond the model's bounding box grown by the box's
    largest dimension on every side (with the point in metres when it reads as mm), or
    None when it lies within."""
    g = np.asarray(point, dtype=float).reshape(3)
    lo, hi = _vertex_box(body)
    size = float((hi - lo).max())
    off = np.maximum(lo - g, g - hi).max() if np.all(np.isfinite(g)) else np.inf
    if off <= size:
        return None
    msg = ("%s (%.6g, %.6g, %.6g) m lies %.4g m outside the model's bounding box "
           "(x %.4g..%.4g, y %.4g..%.4g, z %.4g..%.4g m), more than the model's size "
           "(%.4g m)" % ((where,) + tuple(g) + (off, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2],
                                                size)))
    if np.all(np.isfinite(g)) and off > 100.0 * size:
        mm = g / 1000.0
        if np.all(mm >= lo - size) and np.all(mm <= hi + size):
            msg += ": is it in mm? (in metres it would be (%.6g, %.6g, %.6g))" % tuple(mm)
    return msg


def check_cog(body, cog, where="the centre of gravity", allow=False, notes=None,
              hint="pass --allow-outside-cog"):
    """Refuse a centre of gravity far outside the model: beyond its bounding box grown by
    the box's largest dimension on every side (a COG typed in mm, or in other axes).

    Parameters
    ----------
    body : Body
    cog : array_like, shape (3,)
    where : str
        What gave the COG, for the message (``--cog``, the loading file...).
    allow : bool
        ``--allow-outside-cog``: a note instead of the error.
    notes : list, optional
        Where the note goes.
    hint : str
        How to allow it (the option, or the request key of the service).
    """
    from ..errors import note
    msg = far_outside(body, cog, where)
    if msg is None:
        return
    if allow:
        note(notes, msg)
        return
    raise TrihydroError(msg + "; %s if it is meant" % hint)
