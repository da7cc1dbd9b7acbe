"""Work budgets: the most points a range may hold and the most triangles a NURBS model
may be sampled into, checked before anything is allocated.

A leaf module (it imports only :mod:`trihydro.errors`). The CLI overrides the defaults
with ``--max-points`` and ``--max-triangles``.
"""
from __future__ import annotations

import math

from .errors import TrihydroError

#: The most values a range (drafts, heels, masses, fills, soundings) may hold.
MAX_POINTS = 100000
#: The most triangles NURBS sampling may make for one model.
MAX_TRIANGLES = 5000000
#: The most (triangle, draft) crossings an upright table may hold: each is a waterline
#: segment kept with its row (about 400 bytes at the peak), so 5 M is about 2 GB.
MAX_CUT_PAIRS = 5_000_000
#: Largest magnitude of a coordinate (m or model units): the kernel's moments go up to the
#: fifth power of a length (the volume's second moments), which overflow float64 beyond
#: about 1e61; 1e50 keeps them and the products of them finite.
MAX_COORDINATE = 1e50
#: The most added-weight stages of flooding a damage case may be solved in: the rules ask
#: for a handful (MSC.1/Circ.1461 §9; SOLAS II-1 Reg. 7-2.2), each stage is an equilibrium.
MAX_STAGES = 200
#: The most equilibrium solves (a heel of a GZ curve, a mass × heel of a KN table, a fill
#: of a ballast sweep) a run may make on a model of up to SOLVE_TRIANGLES triangles; on a
#: larger one the limit falls as the square root of its triangles, as a solve's cost grows
#: (the tree finds the triangles a plane cuts; free-trim GZ of Wigley hulls: 1.2 ms a
#: solve at 8k triangles, 2.7 at 82k, 10 at 0.8 M, 68 at 8 M): a minute or two of solves
#: at most, where --max-points alone let a run take hours, and room for the worst case
#: of a limiting-KG curve of several displacements (counted as its KG search's most
#: curves, about three times those it makes).
MAX_SOLVES = 50000
#: The most deadweight items a loading condition may list (a ship's condition lists tens
#: to hundreds; each is checked and listed, and a file of 200 000 ran for minutes).
MAX_ITEMS = 10000
SOLVE_TRIANGLES = 10000
#: The most worker processes of a batch or a sweep (``--workers``): more would only
#: exhaust the machine's processes and memory (each loads the model).
MAX_WORKERS = 256


def check_count(count, what, limit=None, option="--max-points"):
    """Refuse ``count`` values of ``what`` above ``limit`` (default :data:`MAX_POINTS`).

    The message gives the count and the option that raises the limit (none when
    ``option`` is None).
    """
    limit = MAX_POINTS if limit is None else limit
    if not math.isfinite(count) or count > limit:
        raise TrihydroError("%s: %s values, more than the limit of %d%s"
                            % (what, ("%.4g" % count) if count >= 1e7 or not
                               math.isfinite(count) else "%d" % count, limit,
                               " (raise it with %s N)" % option if option else ""))


def solve_limit(triangles, limit=None):
    """The most solves on a model of ``triangles`` triangles: ``limit`` when given (the
    user's ``--max-solves``), else :data:`MAX_SOLVES` scaled down beyond
    :data:`SOLVE_TRIANGLES` triangles."""
    if limit is not None:
        return int(limit)
    return max(1, int(MAX_SOLVES * math.sqrt(SOLVE_TRIANGLES
                                             / max(int(triangles), SOLVE_TRIANGLES))))


def check_solves(solves, triangles, what, limit=None, option="--max-solves"):
    """Refuse ``solves`` equilibrium solves on a model of ``triangles`` triangles above
    :func:`solve_limit`, before the first one: the message gives the count, the model's
    size and the option that raises the limit."""
    cap = solve_limit(triangles, limit)
    if not math.isfinite(solves) or solves > cap:
        why = [] if limit is not None or triangles <= SOLVE_TRIANGLES else [
            "%d up to %d triangles, fewer on a larger model" % (MAX_SOLVES, SOLVE_TRIANGLES)]
        why += ["raise it with %s N" % option] if option else []
        raise TrihydroError(
            "%s: %s solves on a model of %d triangles, more than the limit of %d%s"
            % (what, ("%.4g" % solves) if solves >= 1e7 or not math.isfinite(solves)
               else "%d" % solves, triangles, cap,
               " (%s)" % "; ".join(why) if why else ""))
