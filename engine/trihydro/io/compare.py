"""Compare another program's results with trihydro's, quantity by quantity, in bands.

For each record of their file the same quantities are recomputed at the same attitude
(hydrostatics: the waterplane their draft/sinkage, heel and trim define; GZ: their
condition's displacement and centre of gravity, or ``--loading``, at their heels; KN:
their displacement, G on the baseline at the upright LCB). Each pair is judged against a
tolerance band (IACS UR L5 Rev. 4 Table 1 by default, ``data/ur_l5.toml``):

    band = max(relative·|theirs|, absolute, of_breadth·B),    ratio = |ours − theirs| / band

their value being the base (UR L5: deviation = (base − program)/base). ``ratio <= 1``
passes. A quantity without a tolerance is reported, not judged.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

from ..constants import RHO_SEA
from ..datafile import read_table
from ..errors import TrihydroError

BUNDLED_TOLERANCES = Path(__file__).resolve().parent.parent / "data" / "ur_l5.toml"

#: Known causes of differences, by program (printed with the comparison).
KNOWN_CAUSES = {
    "NavalToolbox": [
        "it stores STL vertices as float32 (about 1e-7 relative: 1e-5 m on a 100 m hull)",
        "it counts vertices up to 1 um above the plane as wet",
        "it caps holes in a waterplane (+3.2 % volume measured on an annular float)",
        "it loses waterline loops where the plane passes through mesh vertices (A_wp = 0, "
        "volume 16-31 % off at the samples' design drafts)",
        "its B and F are in its rotated frame (undone here), and its from_displacement "
        "puts B and G on one body-frame x and y, so its list is about atan(TCG/BM)",
    ],
    "MAXSURF Stability": [
        "its MTc uses GM_L and its own LBP; trihydro's MCT is displacement x BM_L / "
        "(100 L_WL)",
        "'Draft Amidships' is at its amidships, taken here as trihydro's reference station",
        "its sections: a hydrostatics table from stations, not the exact surface",
    ],
    "Orca3D": ["Cp and Cx are 0 without Orca sections (dropped)",
               "its mesh of the NURBS surface differs from trihydro's sampling"],
    "RhinoMarine": ["its mesh of the NURBS surface differs from trihydro's sampling"],
    "GHS": ["true free surface is in its GM and MCT but not in its VCG",
            "its sections: hydrostatics from stations, not the exact surface"],
}


# ---------------------------------------------------------------------------------------
# Tolerances

@dataclass
class Tolerance:
    """A band: the larger of relative·|base|, absolute and of_breadth·B."""

    key: str
    relative: float = 0.0
    absolute: float = 0.0
    of_breadth: float = 0.0
    source: str = ""

    def band(self, base, breadth):
        return max(self.relative * abs(base), self.absolute, self.of_breadth * breadth)

    def text(self):
        parts = []
        if self.relative:
            parts.append("%g %%" % (100 * self.relative))
        if self.of_breadth:
            parts.append("%g %% B" % (100 * self.of_breadth))
        if self.absolute:
            parts.append("%g" % self.absolute)
        return " / ".join(parts)


def load_tolerances(spec=None):
    """Tolerances by quantity: ``None``/"ur-l5" for UR L5, or a TOML file.

    A file's ``[tolerance.KEY]`` tables (``relative``, ``absolute``, ``of_breadth``,
    ``source``) override the UR L5 entries of the same key and add others; with
    ``[meta] replace = true`` the UR L5 entries are dropped first.
    """
    from .theirs.common import QUANTITIES
    base = _parse_tolerances(read_table(BUNDLED_TOLERANCES, "tolerance file"),
                             BUNDLED_TOLERANCES.name, QUANTITIES)
    if spec is None or str(spec).lower() in ("ur-l5", "url5", "ur_l5"):
        return base
    data = read_table(spec, "tolerance file")
    mine = _parse_tolerances(data, Path(spec).name, QUANTITIES)
    if (data.get("meta") or {}).get("replace"):
        return mine
    base.update(mine)
    return base


def _parse_tolerances(data, name, quantities):
    tab = data.get("tolerance")
    if not isinstance(tab, dict):
        raise TrihydroError("%s: no [tolerance.KEY] tables" % name)
    out = {}
    for key, t in tab.items():
        if key not in quantities:
            raise TrihydroError("%s: [tolerance.%s]: unknown quantity (known: %s)"
                                % (name, key, ", ".join(sorted(quantities))))
        if not isinstance(t, dict):
            raise TrihydroError("%s: [tolerance.%s] must be a table" % (name, key))
        vals = {}
        for k in ("relative", "absolute", "of_breadth"):
            v = t.get(k, 0.0)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v >= 0:
                raise TrihydroError("%s: [tolerance.%s] %s = %r: expected a number >= 0"
                                    % (name, key, k, v))
            vals[k] = float(v)
        unknown = set(t) - {"relative", "absolute", "of_breadth", "source"}
        if unknown:
            raise TrihydroError("%s: [tolerance.%s]: unknown key(s) %s"
                                % (name, key, ", ".join(sorted(unknown))))
        out[key] = Tolerance(key, source=str(t.get("source", name)), **vals)
    return out


# ---------------------------------------------------------------------------------------
# Results

@dataclass
class Row:
    """One compared value. ``diff`` = ours − theirs; ``passed`` None without a tolerance."""

    quantity: str
    where: str
    attitude: str
    theirs: float
    ours: float
    diff: float
    band: Optional[float]
    ratio: Optional[float]
    passed: Optional[bool]
    x: float = math.nan           # abscissa for plots (draft, heel)
    xlabel: str = ""
    series: str = ""

    def as_dict(self):
        return {"quantity": self.quantity, "where": self.where, "attitude": self.attitude,
                "theirs": self.theirs, "ours": self.ours, "diff": self.diff,
                "band": self.band, "ratio": self.ratio, "passed": self.passed}


@dataclass
class Comparison:
    rows: List[Row]
    files: list
    tolerances: Dict[str, Tolerance]
    notes: List[str] = field(default_factory=list)
    skipped: List[str] = field(default_factory=list)

    @property
    def passed(self):
        return not any(r.passed is False for r in self.rows)

    def quantities(self):
        seen = []
        for r in self.rows:
            if r.quantity not in seen:
                seen.append(r.quantity)
        return seen

    def summary(self):
        """Per quantity: count, worst ratio and where, out-of-band count, verdict."""
        out = []
        for q in self.quantities():
            rs = [r for r in self.rows if r.quantity == q]
            judged = [r for r in rs if r.ratio is not None]
            worst = max(judged, key=lambda r: r.ratio) if judged else None
            maxdiff = max(rs, key=lambda r: abs(r.diff))
            out.append({"quantity": q, "n": len(rs),
                        "worst_ratio": worst.ratio if worst else None,
                        "worst_at": (worst or maxdiff).attitude,
                        "max_abs_diff": abs(maxdiff.diff),
                        "out_of_band": sum(1 for r in rs if r.passed is False),
                        "passed": None if worst is None else all(r.passed for r in judged),
                        "tolerance": self.tolerances[q].text() if q in self.tolerances
                        else "-"})
        return out

    def as_dict(self):
        return {"passed": self.passed, "summary": self.summary(),
                "rows": [r.as_dict() for r in self.rows],
                "files": [{"source": f.source, "program": f.program, "verified": f.verified,
                           "unmapped": list(f.unmapped), "notes": list(f.notes)}
                          for f in self.files],
                "notes": list(self.notes), "skipped": list(self.skipped),
                "tolerances": {k: {"relative": t.relative, "absolute": t.absolute,
                                   "of_breadth": t.of_breadth, "source": t.source}
                               for k, t in self.tolerances.items()}}


# ---------------------------------------------------------------------------------------
# Geometry helpers

def station_draft(plane, x):
    """Height above z = 0 at which a plane crosses the vertical line (x, 0): m."""
    return plane.draft_at(x)


def attitude_rotation(heel_deg, trim_deg):
    """R (3, 3) with R·k = e_z for trihydro's normal k: R = R_y(θ)·R_x(φ), body to level."""
    f, t = math.radians(heel_deg), math.radians(trim_deg)
    rx = np.array([[1, 0, 0], [0, math.cos(f), -math.sin(f)], [0, math.sin(f), math.cos(f)]])
    ry = np.array([[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]])
    return ry @ rx


def _breadth(body):
    return float(max(c.vertices[:, 1].max() for c in body.hulls)
                 - min(c.vertices[:, 1].min() for c in body.hulls))


def _x_extent(body):
    lo = min(c.vertices[:, 0].min() for c in body.hulls)
    hi = max(c.vertices[:, 0].max() for c in body.hulls)
    return float(lo), float(hi)


# ---------------------------------------------------------------------------------------
# The comparison

class _Ctx:
    def __init__(self, body, tolerances, rho, x_ref, loading, allow_outside_cog=False):
        self.body, self.tol, self.rho, self.loading = body, tolerances, rho, loading
        self.allow_outside_cog = allow_outside_cog
        self.x_ref = body.x_mid if x_ref is None else float(x_ref)
        self.B = _breadth(body)
        from ..hydro.references import perpendiculars
        # The mesh's x-extent (NavalToolbox's pivot) and the perpendiculars (draft marks).
        self.x_lo, self.x_hi = _x_extent(body)
        self.x_ap, self.x_fp, self.perp_source = perpendiculars(body, say=False)
        self.rows, self.notes, self.skipped = [], [], []

    def add(self, q, where, att, theirs, ours, x=math.nan, xlabel="", series=""):
        if theirs is None or ours is None or not math.isfinite(ours):
            return
        d = float(ours) - float(theirs)
        t = self.tol.get(q)
        band = ratio = passed = None
        if t is not None:
            band = t.band(theirs, self.B)
            ratio = abs(d) / band if band > 0 else (0.0 if d == 0 else math.inf)
            passed = ratio <= 1.0
        self.rows.append(Row(q, where, att, float(theirs), float(ours), d, band, ratio,
                             passed, x, xlabel, series))

    def note(self, text):
        if text not in self.notes:
            self.notes.append(text)


def _plane_of(ctx, att):
    from ..geometry.plane import Plane, normal_from_angles
    heel = float(att.get("heel", 0.0))
    if "trim" in att:
        trim = float(att["trim"])
    elif "trim_length" in att:
        L = ctx.x_fp - ctx.x_ap
        trim = math.degrees(math.atan2(att["trim_length"], L))
        ctx.note("their trim is a draft difference; divided by trihydro's Lpp %.4g m "
                 "(their perpendiculars are not in the file)" % L)
    else:
        trim = 0.0
    k = normal_from_angles(heel, trim)
    if "plane" in att:                          # trihydro's own CSV: its plane, exactly
        p = np.asarray(att["plane"], float)
        return Plane(p[:3], p[3:]), heel, trim
    if "origin_depth" in att:
        return Plane(float(att["origin_depth"]) * k, k), heel, trim
    x = att.get("x")
    if x is None:
        x = ctx.x_ref
    elif x == "x_extent_mid":
        x = 0.5 * (ctx.x_lo + ctx.x_hi)
    return Plane(np.array([float(x), 0.0, float(att["draft"])]), k), heel, trim


def _describe(att, heel, trim):
    if "origin_depth" in att:
        s = "sinkage %.4f m" % att["origin_depth"]
    else:
        s = "T %.4f m" % att["draft"]
    return s + ", heel %g, trim %g" % (round(heel, 6) + 0.0, round(trim, 6) + 0.0)


def _hydro(ctx, their, rec):
    from ..hydro.kernel import hydrostatics
    plane, heel, trim = _plane_of(ctx, rec.attitude)
    lo, hi = ctx.body.height_range(plane)
    if lo >= 0 or hi <= 0:
        ctx.skipped.append("%s: the waterplane (%s) %s the model" % (
            rec.where, _describe(rec.attitude, heel, trim),
            "passes under" if lo >= 0 else "passes over"))
        return
    # trihydro's own CSV: its reference station (its drafts and midship section there),
    # its density, its perpendiculars and the origin of its LCB, LCF, as it records them.
    own = "plane" in rec.attitude
    x_ref = rec.attitude.get("x", ctx.x_ref) if own else ctx.x_ref
    rho = rec.attitude.get("rho", ctx.rho)
    if rho != ctx.rho:
        ctx.note("%s: its rows are at rho = %g t/m3 (its rho column), compared at that "
                 "density, not --rho %g" % (their.source, rho, ctx.rho))
    x_ap, x_fp = rec.attitude.get("x_ap", ctx.x_ap), rec.attitude.get("x_fp", ctx.x_fp)
    x0 = rec.attitude.get("x_origin", 0.0)
    h = hydrostatics(ctx.body, plane=plane, rho=rho, x_ref=x_ref)
    att = _describe(rec.attitude, heel, trim)
    x = rec.attitude.get("draft", rec.attitude.get("origin_depth", math.nan))
    xl = "draft [m]" if "draft" in rec.attitude else "sinkage [m]"
    k = plane.normal
    cob, cof = np.asarray(h.cob, float), np.asarray(h.cof, float)
    ours = {k2: float(getattr(h, k2)) for k2 in (
        "displacement", "volume", "waterplane_area", "wetted_area", "bmt", "bml", "kmt", "kml",
        "tpc", "mct", "lwl", "bwl", "cb", "cp", "cm", "cwp")}
    ours.update(lcb=cob[0], tcb=cob[1], vcb=cob[2], lcf=cof[0], tcf=cof[1], vcf=cof[2])
    ours["mt_above_wp"] = float((cob - cof) @ k) + h.bmt
    ours["ml_above_wp"] = float((cob - cof) @ k) + h.bml
    ours["draft_ap"] = station_draft(plane, x_ap)
    ours["draft_fp"] = station_draft(plane, x_fp)
    ours["draft_lcf"] = station_draft(plane, cof[0])
    kg = rec.values.get("kg")
    if kg is not None:
        ours["gmt"], ours["gml"] = h.kmt - kg, h.kml - kg
        if their.program.startswith("MAXSURF"):
            # MAXSURF's MTc is displacement x GM_L / (100 L): with their KG, so is ours.
            ours["mct"] = h.displacement * (h.kml - kg) / (100.0 * h.lwl)
            ctx.note("MAXSURF MTc compared with displacement x GM_L / (100 L_WL) at their "
                     "KG %.4g m (trihydro's own MCT uses BM_L)" % kg)
    if rec.frame == "navaltoolbox":
        pivot = np.array([0.5 * (ctx.x_lo + ctx.x_hi), 0.0, float(rec.attitude["draft"])])
        R = attitude_rotation(heel, trim)
        b, f = R @ (cob - pivot) + pivot, R @ (cof - pivot) + pivot
        ours.update(lcb=b[0], tcb=b[1], vcb=b[2], lcf=f[0], tcf=f[1], vcf=f[2])
    if x0 != 0.0:
        # Ours put where its LCB, LCF are measured from (as its writer shifted them), so
        # that the bands are those of the values as printed.
        from ..hydro.references import X_KEYS
        ours.update({q: ours[q] - x0 for q in X_KEYS if q in ours})
        ctx.note("%s: its LCB and LCF are measured from model x = %.6g m (its x_origin "
                 "column): ours are compared from there" % (their.source, x0))
    for q, v in rec.values.items():
        if q == "kg":
            continue
        if q in ("draft_ap", "draft_fp"):
            ctx.note("drafts at AP/FP are taken at %s x = %.4g and %.4g m (%s)" % (
                ("its perpendiculars", x_ap, x_fp, "its x_ap, x_fp columns")
                if "x_ap" in rec.attitude else
                ("trihydro's perpendiculars", x_ap, x_fp, ctx.perp_source)))
        if q not in ours:
            ctx.note("%s: %s is not recomputed for a hydrostatics record" % (their.source, q))
            continue
        ctx.add(q, rec.places.get(q, rec.where), att, v, ours[q], x, xl, their.source)


def _gz_load(ctx, their, rec):
    from ..stability.loads import FixedWeight
    if ctx.loading is not None:
        load = ctx.loading
        m, _ = load.gravity(None) if not hasattr(load, "loading") else (load.loading.mass, None)
        d = rec.condition.get("displacement")
        if d is not None and abs(d - m) > 0.02 * m:
            raise TrihydroError(
                "%s: their displacement %.6g t and the loading's %.6g t differ by %.1f %%: "
                "the GZ tables are not of the same condition" % (rec.where, d, m,
                                                                   100 * (d - m) / m))
        return load, "the --loading condition"
    c = rec.condition
    d = c.get("displacement")
    if d is None:
        pts = [p.get("displacement") for p in rec.points if p.get("displacement")]
        d = pts[0] if pts else None
    if d is None or c.get("kg") is None:
        miss = [n for n, v in (("displacement", d), ("VCG (KG)", c.get("kg"))) if v is None]
        raise TrihydroError("%s: the GZ table gives no %s; give the condition with "
                            "--loading FILE" % (rec.where, " and no ".join(miss)))
    lcg = c.get("lcg")
    if lcg is None:
        from ..stability.limiting_kg import upright_buoyancy
        t0 = [p.get("trim") for p in rec.points if p.get("heel") == 0.0 and "trim" in p]
        trim0 = t0[0] if t0 else 0.0
        b = upright_buoyancy(ctx.body, d, trim0, ctx.rho)
        lcg = float(b[0] - math.tan(math.radians(trim0)) * (c["kg"] - b[2]))
        ctx.note("%s: no LCG in their file: G put on the vertical through B at their trim "
                 "%.4g deg at 0 heel (LCG %.4f m)" % (rec.where, trim0, lcg))
    tcg = c.get("tcg")
    if tcg is None:
        # An asymmetric condition compared at TCG 0 would be compared at the wrong G.
        ctx.note("%s: no TCG in their file: G put on the centre plane (TCG 0)" % rec.where)
        tcg = 0.0
    cog = [lcg, tcg, c["kg"]]
    from ..stability.loads import check_cog
    check_cog(ctx.body, cog, "%s: their condition's centre of gravity" % rec.where,
              allow=ctx.allow_outside_cog, notes=ctx.notes)
    return FixedWeight(d, cog), "Δ %.6g t, G (%.4f, %.4f, %.4f)" % (d, *cog)


def _curve(ctx, their, rec):
    from ..stability.gz import gz_curve
    from ..stability.kn import kn_curves
    heels = sorted({float(p["heel"]) for p in rec.points})
    bad = [h for h in heels if not -180.0 <= h <= 180.0]
    if bad:
        raise TrihydroError("%s: heels %s lie outside [-180, 180] deg: no common heels"
                            % (rec.where, ", ".join("%g" % h for h in bad)))
    if rec.kind == "kn":
        d = rec.condition.get("displacement")
        if d is None or not math.isfinite(d):
            raise TrihydroError("%s: a KN table needs a displacement column" % rec.where)
        res = kn_curves(ctx.body, [d], heels, rho=ctx.rho)
        ours = {float(h): float(v) for h, v in zip(res.heels, res.kn[0])}
        label = "Δ %.6g t, KN" % d
        for p in rec.points:
            ctx.add("kn", p.get("where", rec.where), "%s, heel %g" % (label, p["heel"]),
                    p["kn"], ours.get(float(p["heel"])), p["heel"], "heel [deg]",
                    "%s Δ %.6g t" % (their.source, d))
        return
    load, label = _gz_load(ctx, their, rec)
    res = gz_curve(ctx.body, load, heels, rho=ctx.rho, x_ref=ctx.x_ref)
    by = {p.heel: p for p in res.points}
    series = "%s %s" % (their.source, rec.name or "")
    for p in rec.points:
        ours = by.get(float(p["heel"]))
        if ours is None:
            continue
        att = "%s, heel %g" % (label, p["heel"])
        w = p.get("where", rec.where)
        ctx.add("gz", w, att, p.get("gz"), ours.gz, p["heel"], "heel [deg]", series)
        if "trim" in p:
            ctx.add("trim", w, att, p["trim"], ours.trim, p["heel"], "heel [deg]", series)
        if "area" in p:
            ctx.add("area", w, att, p["area"], ours.dynamic, p["heel"], "heel [deg]", series)


def compare(body, files, tolerances=None, rho=RHO_SEA, x_ref=None, loading=None,
            allow_outside_cog=False):
    """Compare read files (:class:`~.theirs.common.TheirFile`) with the model.

    Parameters
    ----------
    body : Body
    files : list of TheirFile
    tolerances : dict of Tolerance, optional (default UR L5)
    rho : float
    x_ref : float, optional
        trihydro's reference station for drafts "amidships" or "at the reference".
    loading : load, optional
        The load of their GZ tables (``gravity(plane)``), instead of their condition.
    allow_outside_cog : bool
        Their condition's centre of gravity far outside the model (in mm?) is a note,
        not an error (``--allow-outside-cog``).

    Returns
    -------
    Comparison
    """
    tol = load_tolerances(None) if tolerances is None else tolerances
    ctx = _Ctx(body, tol, rho, x_ref, loading, allow_outside_cog)
    for f in files:
        for rec in f.records:
            if rec.kind == "hydrostatics":
                _hydro(ctx, f, rec)
            else:
                _curve(ctx, f, rec)
        for prog, causes in KNOWN_CAUSES.items():
            if f.program.startswith(prog):
                for c in causes:
                    ctx.note("%s (known cause): %s" % (prog, c))
    if not ctx.rows:
        n = sum(len(f.records) for f in files)
        raise TrihydroError(
            "nothing to compare: none of their %d record(s) falls on the model (%s). The "
            "files have no drafts or heels in common with %s: is it the same vessel, in the "
            "same units and axes?" % (n, "; ".join(ctx.skipped[:3]) or "no quantities",
                                      body.source or "the model"))
    return Comparison(rows=ctx.rows, files=list(files), tolerances=tol, notes=ctx.notes,
                      skipped=ctx.skipped)
