"""The T of the form coefficients C_B, C_M (and so C_P), and the notes on them.

C_B = ∇/(L B T) takes T, the moulded draft, from the keel. Body axes put the baseline at
z = 0, so T is the draft read from z = 0, and a sonar dome or a fin below z = 0 does not
count. Two cases read it elsewhere:

* a model whose lowest point lies above z = 0 by more than :data:`KEEL_ABOVE` of its
  height (a CAD model placed at z = 5 m, or with its origin at the waterline): z = 0 is
  not its keel, and T is read from its lowest point, with a note;
* a plane that is not level enough to have a draft from below (on end, or upside down:
  the plane's normal has no upward component), or a draft that is not positive: T is the
  depth of the deepest wet point below the plane, as for each hull's own coefficients.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import note

#: A model whose lowest point is higher than this fraction of its height above z = 0 has
#: its keel there, not at z = 0: the coefficients take T from it.
KEEL_ABOVE = 0.01
#: Words of the note on such a model (muted for the bodies of single hulls of many).
KEEL_NOTE = "the form coefficients take T from it (its keel)"


def keel_level(body):
    """The z the coefficients' T is read from: 0, or the model's lowest point when that
    lies above z = 0 by more than :data:`KEEL_ABOVE` of its height."""
    lo = float(body.lo[2])
    return lo if lo > KEEL_ABOVE * float(body.hi[2] - body.lo[2]) else 0.0


def coefficient_depth(body, normal, draft, smin):
    """T for one plane: the draft above :func:`keel_level` where that is positive and
    the plane faces up (``normal[2] > 0``), else the depth of the deepest wet point
    (``-smin``, 0 when nothing is wet)."""
    t = draft - keel_level(body)
    if math.isfinite(t) and t > 0 and float(normal[2]) > 1e-9:
        return t
    return -smin if smin < 0 else 0.0


def upright_depths(body, drafts):
    """T for level planes at ``drafts`` (ndarray): the draft above the keel level where
    positive, else the depth of the deepest point."""
    d = np.asarray(drafts, float)
    z0 = keel_level(body)
    return np.where(d - z0 > 0, d - z0, d - body.lo[2])


def above_one(body, volume, c):
    """Whether a coefficient ``c`` exceeds 1 by more than its round-off.

    The volume's round-off is about ε·size³ (moments about the model's middle), so at a
    vanishing draft (1e-9 m on a 10 m box, C_B = 1.00000008) it is not the hull's shape.
    """
    size = float((body.hi - body.lo).max()) or 1.0          # the box, not the vertices
    tol = 1e-9 + 64.0 * np.finfo(float).eps * size ** 3 / max(abs(float(volume)), 1e-300)
    return c > 1.0 + tol


def note_keel(body, h):
    """The note on a model whose keel is above z = 0 (see :func:`keel_level`)."""
    z0 = keel_level(body)
    if z0 > 0 and getattr(body, "hulls", None):          # a floating body, not a tank
        note(h.notes, "%s: the model's lowest point is at z = %.4g m, above z = 0 (the "
             "baseline): %s, T = draft - %.4g m; the draft itself is read from z = 0 "
             "(is z = 0 the baseline?)" % (body.source or "model", z0, KEEL_NOTE, z0))


def note_coefficients(body, h, cb, cm):
    """Say why a form coefficient is above 1 (T is taken from z = 0, the baseline)."""
    what = ("cb = %s" % _above_one(cb)) if cb > 1 else ("cm = %s" % _above_one(cm))
    z0 = keel_level(body)
    if body.lo[2] < -1e-9 * max(1.0, float(body.hi[2] - body.lo[2])):
        why = ("the coefficients take T from z = 0 (the baseline), and this model reaches "
               "z = %.4g m, below it: is z = 0 its keel? (move the model so that it is)"
               % body.lo[2])
    elif 1e-9 < body.lo[2] and z0 == 0.0:
        why = ("the coefficients take T from z = 0 (the baseline), and this model's lowest "
               "point is at z = %.4g m, above it: T is then the depth of the deepest wet "
               "point only where the plane is under z = 0" % body.lo[2])
    else:
        why = ("the hull under water reaches beyond the waterline's length or breadth "
               "(L·B·T is the waterline's box down to z = %.4g m)" % z0)
    # A trimmed plane's draft depends on where it is read: say where (x_ref).
    level = abs(float(h.plane.normal[0])) < 1e-12
    where = "" if level else " at x = %.4g m" % h.x_ref
    note(h.notes, "%s: %s > 1 at draft %.4g m%s: %s"
         % (body.source or "model", what, h.draft, where, why))


def _above_one(v):
    """``v`` (> 1) with the digits that show it above 1: 1.000152 is not "1"."""
    for digits in range(4, 13):
        text = "%.*g" % (digits, v)
        if float(text) > 1.0:
            return text
    return repr(float(v))
