"""The first clean-up of a component's raw mesh: degenerate and coincident triangles.

Each kind dropped is counted in a note on the component (:class:`trihydro.hydro.body.
Component` calls :func:`drop_bad_faces` before welding and orienting).
"""
from __future__ import annotations

import numpy as np

from ..errors import TrihydroError, note
from ..geometry.topology import face_normals, remove_coincident


def drop_bad_faces(v, f, scale, where, notes):
    """The faces (T', 3) less degenerate and coincident triangles, each kind counted in a
    note of ``notes``.

    Degenerate: two equal indices, or |n|² = (2 × area)² ≤ (1e-14 × ``scale``)⁴. Coincident
    (:func:`trihydro.geometry.topology.remove_coincident`): the same triangle twice counts
    twice in every integral, and a triangle and its reverse cancel in the volume but not in
    the wetted area, so both go. ``where`` names the component in the messages.
    """
    # (2 × area / scale²)²: in units of the model's size, so that the fourth powers of
    # coordinates up to MAX_COORDINATE do not overflow.
    n = face_normals(v, f) / (scale * scale)
    area2 = n[:, 0] ** 2 + n[:, 1] ** 2 + n[:, 2] ** 2
    del n
    degenerate = ((f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 0] == f[:, 2])
                  | (area2 <= 1e-56))
    if degenerate.any():
        note(notes, "%s: dropped %d degenerate (zero-area) triangles of %d"
             % (where, int(degenerate.sum()), len(f)))
        f, area2 = f[~degenerate], area2[~degenerate]
        if len(f) == 0:
            raise TrihydroError("%s: every triangle is degenerate" % where)
    keep, dups, pairs = remove_coincident(f)
    if dups or pairs:
        gone = float(0.5 * np.sqrt(area2[~keep]).sum()) * scale * scale
        what = []
        if dups:
            what.append("%d repeated triangles (the same face given twice: a doubled "
                        "shell or face)" % dups)
        if pairs:
            what.append("%d pairs of coincident triangles facing opposite ways (a "
                        "zero-thickness fin, the wall between two parts that touch, or "
                        "a shell given twice with opposite normals)" % pairs)
        note(notes, "%s: removed %s, %.6g m² of surface in all; the volume, "
             "waterplane and wetted area leave them out" % (where, " and ".join(what), gone))
        f = f[keep]
        if len(f) == 0:
            raise TrihydroError("%s: every triangle cancels against a coincident one "
                                "(the mesh encloses no volume)" % where)
    return f
