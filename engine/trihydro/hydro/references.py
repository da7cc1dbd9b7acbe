"""The naval architect's references: perpendiculars, draft marks and trim in metres.

AP and FP (x, m) come, in this order, from the caller (``--ap X --fp X``), from the
model's document text (``trihydro.ap`` and ``trihydro.fp`` in ``Body.meta``), or else
from the ends of the design waterline (the hulls' waterline at ``trihydro.design_draft``
upright, or at the hulls' mid-depth when none is given), with a note. L_pp = FP − AP.

At a waterplane the draft at a station x is the height of the plane above z = 0 on the
centreline there (:meth:`trihydro.geometry.plane.Plane.draft_at`), so every attitude
result adds

    draft_ap, draft_fp, draft_mid (at (AP + FP)/2), draft_lcf (at the LCF, if known),
    trim_by_stern_m = draft_ap − draft_fp   (MAXSURF's "Trim (+ve by stern) m"),

beside the trim in degrees (> 0 bow down, the body's convention).

The longitudinal positions of the tables and CSV (:data:`X_KEYS`: LCB, LCF, LCG) may be
measured from the model origin, the AP or amidships (:func:`x_origin`,
:func:`shift_rows`); the JSON keeps body axes and states the origin as ``x_origin``.
"""
from __future__ import annotations

import math

from ..errors import TrihydroError, note

__all__ = ["perpendiculars", "check_x_ref", "draft_marks", "MARK_KEYS", "X_ORIGINS",
           "X_KEYS", "x_origin", "shift_rows"]

MARK_KEYS = ("draft_ap", "draft_fp", "draft_mid", "draft_lcf", "trim_by_stern_m")
#: Where the printed longitudinal positions are measured from.
X_ORIGINS = ("model", "ap", "amidships")
#: Row keys that are positions along x (shifted by :func:`shift_rows`).
X_KEYS = ("lcb", "lcf", "lcg")


def _meta_number(body, key):
    v = (getattr(body, "meta", None) or {}).get(key)
    if v is None:
        return None
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise TrihydroError("%s: document text %s = %r is not a number (m)"
                            % (body.source or "model", key, v))
    return v


def perpendiculars(body, ap=None, fp=None, notes=None, say=True):
    """(AP, FP, source) in metres along x.

    Parameters
    ----------
    body : Body
    ap, fp : float, optional
        Given by the caller; each one not given is looked up in ``body.meta``
        (``trihydro.ap``, ``trihydro.fp``), else taken at the end of the design waterline.
    notes : list, optional
        Receives the note when the waterline ends are used.
    say : bool
        Log that note too (the hydrostatic table keeps it in its JSON ``perpendiculars``).

    Returns
    -------
    (float, float, str)
    """
    src = []
    vals = []
    for name, v in (("ap", ap), ("fp", fp)):
        if v is not None:
            vals.append(float(v))
            src.append("given")
            continue
        m = _meta_number(body, "trihydro." + name)
        vals.append(m)
        src.append("document" if m is not None else None)
    if None in vals:
        lo, hi, how = _design_waterline_ends(body)
        if vals[0] is None:
            vals[0], src[0] = lo, how
        if vals[1] is None:
            vals[1], src[1] = hi, how
        msg = ("%s: AP and FP not given (--ap/--fp, or document text trihydro.ap and "
             "trihydro.fp): taken at the ends of the %s, x = %.4g and %.4g m"
             % (body.source or "model", how, vals[0], vals[1]))
        if say:
            note(notes, msg)
        elif notes is not None:
            notes.append(msg)
    a, f = vals
    if not (math.isfinite(a) and math.isfinite(f)) or f <= a:
        raise TrihydroError("%s: the perpendiculars must have FP forward of AP (AP = %g, FP "
                            "= %g m)" % (body.source or "model", a, f))
    _far_perpendiculars(body, a, f, src, notes)
    return a, f, "AP %s, FP %s" % (src[0], src[1])


def _far_perpendiculars(body, a, f, src, notes):
    """A note when a perpendicular given (or in the document) lies beyond the hulls' x
    extent by more than a tenth of their length: in another unit, or from another origin?
    (Drafts there are extrapolated along the waterplane.)"""
    lo, hi = float(body.lo[0]), float(body.hi[0])
    length = hi - lo
    for name, x, how in (("AP", a, src[0]), ("FP", f, src[1])):
        out = lo - x if x < lo else x - hi
        if how in ("given", "document") and length > 0 and out > 0.1 * length:
            note(notes, "%s: the %s (%s) at x = %.6g m lies %.4g m %s the hulls (x = %.6g to "
                 "%.6g m, %.4g m long): in another unit, or from another origin? Its draft "
                 "is extrapolated that far along the waterplane"
                 % (body.source or "model", name, "--%s" % name.lower() if how == "given"
                    else "document text trihydro.%s" % name.lower(), x, out,
                    "aft of" if x < lo else "forward of", lo, hi, length))


def _design_waterline_ends(body):
    """x of the aft and forward ends of the design waterline (hulls only)."""
    import numpy as np

    from ..geometry.plane import Plane
    from .hullparts import waterline_keep
    from .kernel import wet_moments
    design = _meta_number(body, "trihydro.design_draft")
    z = design if design is not None else 0.5 * (body.lo[2] + body.hi[2])
    plane = Plane([0.0, 0.0, z], [0.0, 0.0, 1.0])
    _, seg, keys = wet_moments(body, plane)
    seg = np.asarray(seg)
    if len(seg):
        # An appendage's waterline (a rudder blade) is not the hull's end.
        keep = waterline_keep(body, keys, np.zeros(len(seg), np.int64), 1)[0]
        x = seg[keep][..., 0]
        return float(x.min()), float(x.max()), (
            "design waterline (z = %.4g m)" % z if design is not None
            else "waterline at mid-depth (z = %.4g m; no trihydro.design_draft)" % z)
    return float(body.lo[0]), float(body.hi[0]), "hulls (no waterline at z = %.4g m)" % z


def check_x_ref(body, x, what="--x-ref"):
    """The station of the drafts (and of the midship section of C_M) must lie on the
    hulls' length: outside it C_M is 0 and C_P undefined, and far outside BML and MCT
    lose their digits to cancellation (and overflow beyond 1e150)."""
    if x is None:
        return
    lo, hi = float(body.lo[0]), float(body.hi[0])        # the hulls' x extent
    if not lo <= x <= hi:
        raise TrihydroError("%s %g: outside the hulls' length (x %.6g..%.6g m); it is the "
                            "station of the drafts 'amidships' and of the midship section"
                            % (what, x, lo, hi))


def draft_marks(plane, ap, fp, lcf=None):
    """Drafts at AP, FP, amidships ((AP + FP)/2) and the LCF, and the trim by the stern (m).

    ``draft_x = plane.draft_at(x)``; ``trim_by_stern_m = draft_ap − draft_fp``. The LCF
    draft is None when ``lcf`` is not given.
    """
    da, df = plane.draft_at(ap), plane.draft_at(fp)
    return {"draft_ap": da, "draft_fp": df, "draft_mid": plane.draft_at(0.5 * (ap + fp)),
            "draft_lcf": plane.draft_at(lcf) if lcf is not None and math.isfinite(lcf)
            else None,
            "trim_by_stern_m": da - df}


def x_origin(name, ap=None, fp=None):
    """The origin of the printed x positions: ``{"name": name, "x": x0}`` (body x, m).

    ``model``: x0 = 0; ``ap``: x0 = AP; ``amidships``: x0 = (AP + FP)/2.
    """
    if name == "model":
        return {"name": "model", "x": 0.0}
    if name == "ap":
        return {"name": "ap", "x": float(ap)}
    if name == "amidships":
        return {"name": "amidships", "x": 0.5 * (float(ap) + float(fp))}
    raise TrihydroError("--x-origin %r: expected one of %s" % (name, ", ".join(X_ORIGINS)))


def shift_rows(rows, x0):
    """Copies of ``rows`` with the positions along x (:data:`X_KEYS`) measured from body
    x = ``x0``: ``lcb' = lcb − x0``. Other keys (and the waterplane) are left in body axes.
    """
    x0 = float(x0)
    if x0 == 0.0:
        return [dict(r) for r in rows]
    return [{k: (v - x0 if k in X_KEYS and isinstance(v, (int, float)) and
                 not isinstance(v, bool) and v is not None else v)
             for k, v in r.items()} for r in rows]
