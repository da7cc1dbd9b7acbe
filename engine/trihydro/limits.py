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
