"""trihydro's results written in other programs' layouts (``trihydro export``).

The writers produce what the readers of :mod:`trihydro.io.theirs` read: the MAXSURF
label-and-unit rows (upright hydrostatics, one column per draft, and a large-angle
block), an Orca3D-style report (blocks of label and value-with-unit cells, and a
stability table), and a generic CSV (headers with units in brackets). Numbers are
written with 17 significant digits, so a round trip (export, then ``compare``) agrees to
round-off.
"""
from __future__ import annotations

import csv
import io
import math

import numpy as np

from .output import csv_cell, snap

FORMATS = ("maxsurf", "orca3d", "csv")


def _g(v):
    # In full, round-off snapped to 0 as in every output (a GZ of -4.6e-15 m at 0 deg),
    # never a negative zero (a trim of 0 by stern printed -0).
    return "%.17g" % (snap(float(v)) + 0.0)


def hydro_rows(body, hs, x_ref):
    """Per Hydrostatics ``h``: a dict of the exported quantities (trihydro units, axes)."""
    from ..hydro.references import perpendiculars
    from .compare import station_draft
    x_ap, x_fp, _ = perpendiculars(body, say=False)
    out = []
    for h in hs:
        k = h.plane.normal
        cob, cof = np.asarray(h.cob, float), np.asarray(h.cof, float)
        r = {k2: float(getattr(h, k2)) for k2 in (
            "draft", "heel", "trim", "displacement", "volume", "waterplane_area",
            "wetted_area", "bmt", "bml", "kmt", "kml", "tpc", "mct", "lwl", "bwl", "cb", "cp",
            "cm", "cwp")}
        r.update(lcb=cob[0], tcb=cob[1], vcb=cob[2], lcf=cof[0], tcf=cof[1])
        r["draft_ap"] = station_draft(h.plane, x_ap)
        r["draft_fp"] = station_draft(h.plane, x_fp)
        r["draft_lcf"] = station_draft(h.plane, cof[0])
        r["origin_depth"] = float(np.dot(h.plane.point, k))
        out.append(r)
    return out


MAXSURF_ROWS = (
    ("Draft Amidships m", "draft", 1), ("Displacement t", "displacement", 1),
    ("Heel deg", "heel", 1), ("Draft at FP m", "draft_fp", 1),
    ("Draft at AP m", "draft_ap", 1), ("Draft at LCF m", "draft_lcf", 1),
    ("WL Length m", "lwl", 1), ("Beam max extents on WL m", "bwl", 1),
    ("Wetted Area m^2", "wetted_area", 1), ("Waterpl. Area m^2", "waterplane_area", 1),
    ("Prismatic coeff. (Cp)", "cp", 1), ("Block coeff. (Cb)", "cb", 1),
    ("Max Sect. area coeff. (Cm)", "cm", 1), ("Waterpl. area coeff. (Cwp)", "cwp", 1),
    ("LCB from zero pt. (+ve fwd) m", "lcb", 1), ("LCF from zero pt. (+ve fwd) m", "lcf", 1),
    ("KB m", "vcb", 1), ("BMt m", "bmt", 1), ("BML m", "bml", 1), ("KMt m", "kmt", 1),
    ("KML m", "kml", 1), ("Immersion (TPc) tonne/cm", "tpc", 1), ("MTc tonne.m", "mct", 1),
    ("Trim angle (+ve by stern) deg", "trim", -1),
)


def write_maxsurf(rows, gz=None, title="trihydro"):
    """MAXSURF Stability text: upright hydrostatics (a column per draft), then large angle."""
    w = max(len(lab) for lab, _, _ in MAXSURF_ROWS) + 2
    lines = []
    if rows:            # no drafts: no upright block (it was its labels without values)
        lines = ["Upright Hydrostatics - %s" % title, ""]
        for label, key, sign in MAXSURF_ROWS:
            vals = [r[key] * sign for r in rows if math.isfinite(r[key])]
            if len(vals) == len(rows):
                lines.append(label.ljust(w) + "  ".join(_g(v) for v in vals))
    if gz is not None:
        res, mass, cog = gz
        lines += ["Large Angle Stability - %s" % title, ""] if not lines else [
            "", "Large Angle Stability - %s" % title, ""]
        pts = res.points
        lines.append("Displacement t".ljust(w) + _g(mass))
        lines.append("KG m".ljust(w) + _g(cog[2]))
        lines.append("LCG m".ljust(w) + _g(cog[0]))
        lines.append("TCG m".ljust(w) + _g(cog[1]))
        lines.append("Heel to Starboard deg".ljust(w) + "  ".join(_g(p.heel) for p in pts))
        lines.append("GZ m".ljust(w) + "  ".join(_g(p.gz) for p in pts))
        lines.append("Trim angle (+ve by stern) deg".ljust(w)
                     + "  ".join(_g(-p.trim) for p in pts))
    return "\n".join(lines) + "\n"


ORCA_BLOCKS = (
    ("General Info", (("Heel", "heel", "deg"), ("Trim", "trim", "deg"),
                      ("Sinkage", "origin_depth", "m"))),
    ("Waterline Dimensions", (("LWL", "lwl", "m"), ("BWL", "bwl", "m"))),
    ("Volumetric Values", (("Volume", "volume", "m^3"), ("Displacement", "displacement", "t"),
                           ("LCB", "lcb", "m"), ("TCB", "tcb", "m"), ("VCB", "vcb", "m"),
                           ("Wetted Surface Area", "wetted_area", "m^2"))),
    ("Waterplane Values", (("Awp", "waterplane_area", "m^2"), ("LCF", "lcf", "m"),
                           ("TCF", "tcf", "m"), ("BMt", "bmt", "m"), ("BMl", "bml", "m"),
                           ("KMt", "kmt", "m"), ("KMl", "kml", "m"))),
    ("Sectional Parameters", (("Cb", "cb", ""), ("Cx", "cm", ""), ("Cp", "cp", ""),
                              ("Cwp", "cwp", ""))),
)


def _csv(rows):
    buf = io.StringIO()
    wr = csv.writer(buf, lineterminator="\n")
    for r in rows:
        wr.writerow(r)
    return buf.getvalue()


def write_orca3d(rows, gz=None, title="trihydro"):
    """Orca3D-style CSV: the hydrostatics blocks (a column per attitude), or a stability
    table when a GZ result is given."""
    out = [["Orca3D Hydrostatics & Stability (written by trihydro)"],
           ["Model", csv_cell(title)]]
    if gz is not None:
        res, mass, cog = gz
        out.append(["Heel (deg)", "Trim (deg)", "Displacement (t)", "LCG (m)", "TCG (m)",
                    "VCG (m)", "Righting Arm (m)"])
        for p in res.points:
            out.append([_g(p.heel), _g(p.trim), _g(mass), _g(cog[0]), _g(cog[1]),
                        _g(cog[2]), _g(p.gz)])
        return _csv(out)
    for block, items in ORCA_BLOCKS:
        out.append([block])
        for label, key, unit in items:
            out.append([label] + [(_g(r[key]) + (" " + unit if unit else "")) for r in rows])
    return _csv(out)


CSV_KEYS = (("draft", "m"), ("heel", "deg"), ("trim", "deg"), ("displacement", "t"),
            ("volume", "m^3"), ("lcb", "m"), ("tcb", "m"), ("vcb", "m"),
            ("waterplane_area", "m^2"), ("lcf", "m"), ("tcf", "m"), ("bmt", "m"),
            ("bml", "m"), ("kmt", "m"), ("kml", "m"), ("wetted_area", "m^2"),
            ("tpc", "t/cm"), ("mct", "t.m/cm"), ("lwl", "m"), ("bwl", "m"), ("cb", ""),
            ("cm", ""), ("cp", ""), ("cwp", ""))
CSV_NAMES = {"waterplane_area": "waterplane area", "wetted_area": "wetted area"}


def write_csv(rows, gz=None, title="trihydro"):
    """Generic CSV with units in brackets: hydrostatics, or the GZ table with a load."""
    if gz is not None:
        res, mass, cog = gz
        out = [["heel [deg]", "gz [m]", "trim [deg]", "displacement [t]", "kg [m]",
                "lcg [m]", "tcg [m]"]]
        for p in res.points:
            out.append([_g(p.heel), _g(p.gz), _g(p.trim), _g(mass), _g(cog[2]), _g(cog[0]),
                        _g(cog[1])])
        return _csv(out)
    head = [CSV_NAMES.get(k, k) + (" [%s]" % u if u else "") for k, u in CSV_KEYS]
    out = [head] + [[_g(r[k]) for k, _ in CSV_KEYS] for r in rows]
    return _csv(out)


WRITERS = {"maxsurf": write_maxsurf, "orca3d": write_orca3d, "csv": write_csv}
