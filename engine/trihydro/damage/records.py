"""Small shared pieces of the damage solver: the equilibrium's JSON record with the draft
marks, the solver tolerance, and the GZ curve's kink note kept off the log (the solver says
it once per case, :mod:`trihydro.damage.solve`)."""
from __future__ import annotations

from ..errors import muted
from ..hydro.references import draft_marks

#: Lever residual of the damaged equilibrium, as a fraction of the length (Newton converges
#: quadratically, so the tighter tolerance costs an iteration at most).
TOL_LEVER = 1e-10


#: The GZ curve's note when GM is not the slope of the curve beside the equilibrium
#: (:func:`trihydro.stability.gz.gz_curve`). On a damaged body it comes from a waterplane
#: lying in a horizontal face (a flooded compartment's top, a deck) and would repeat for
#: every stage and permeability tried: the damage layer says it once per case, in its own
#: words, where it matters.
_KINK = "the curve has a kink there"


def _quiet_kinks():
    """Keep the GZ curve's kink note off the log (it stays in the curve's notes)."""
    return muted(_KINK)


def _gm_note(gm, slope, where):
    return ("GM_T = %.4g m %s is not the slope of its GZ curve there (%.4g m/rad): the "
            "waterplane lies in a horizontal face or passes an edge of the damaged body "
            "(a flooded compartment's top, a deck), so the waterplane changes with the "
            "heel; the criteria judge the curve" % (gm, where, slope))


def _equilibrium_dict(eq, x_ap, x_fp):
    """An equilibrium's JSON, with the draft marks of the intact commands
    (:func:`trihydro.hydro.references.draft_marks`: at AP, FP, (AP + FP)/2 and the LCF,
    and the trim by the stern in metres)."""
    lcf = getattr(getattr(eq, "hydrostatics", None), "lcf", None)
    d = {"draft": eq.draft, "heel": eq.heel, "trim": eq.trim,
         "waterplane": eq.plane.as_dict()}
    d.update(draft_marks(eq.plane, x_ap, x_fp, None if lcf is None else float(lcf)))
    d.update({"displacement": eq.displacement,
         "volume": eq.volume, "cob": [float(x) for x in eq.cob],
         "cog": [float(x) for x in eq.cog], "gmt": eq.gmt, "gml": eq.gml,
         "residual": dict(eq.residual), "iterations": eq.iterations, "stable": eq.stable})
    return d


def _intact_dict(eq, x_ap, x_fp):
    d = _equilibrium_dict(eq, x_ap, x_fp)
    d["gm"] = eq.gmt
    d["mass"] = eq.mass
    return d
