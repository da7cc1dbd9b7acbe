"""The booklet's damage chapter: each damage case of each loading condition, as tables.

For every loading condition and every case of the cases file
(:func:`trihydro.damage.solve`, from the condition's own intact equilibrium):

- the flooded spaces (permeability, wet volume, floodwater) and the liquids lost;
- the method and the damaged equilibrium (draft, heel, trim, the drafts at AP and FP of the
  booklet's perpendiculars, GM);
- the residual GZ/RM table (lost buoyancy and added weight) at θe and the standard heels,
  and its figure on the same scales for every case;
- the residual criteria with required, actual, margin and verdict;
- the openings (height above the damaged waterplane, immersion angle);
- the added-weight stages, when asked for;
- the case's notes;

and a summary table with one line per case. Tables have the booklet's format
(:func:`trihydro.report.booklet.table`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, List

#: Heels (deg, on the side the ship heels to) of the damage chapter's GZ/RM tables.
TABLE_HEELS = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0)
VERDICT = {True: "pass", False: "FAIL", None: "not judged"}


@dataclass
class DamageReport:
    """One case of one loading condition, as the booklet prints it."""

    condition: str
    name: str
    result: Any
    tables: List[dict] = field(default_factory=list)
    summary: dict = field(default_factory=dict)
    notes: List[str] = field(default_factory=list)

    @property
    def verdict(self):
        return self.summary.get("verdict", "not judged")


def _fin(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v


def _clean(v):
    """Solver round-off on a symmetric case (1e-15 deg) prints as 0."""
    return 0.0 if v is not None and abs(v) < 1e-9 else v


def gz_max_beyond(res):
    """(GZmax, heel) of the residual curve beyond θe, or (None, None)."""
    g = res.get("gz") or {}
    pts = [p for p in g.get("points") or [] if p["heel"] >= g.get("theta_e", 0.0) - 1e-12]
    if not pts:
        return None, None
    p = max(pts, key=lambda q: q["gz"])
    return p["gz"], p["heel"]


def case_report(res, condition, index, table):
    """The tables of one solved case (``res`` from :func:`trihydro.damage.solve`)."""
    slug = "d%d" % index
    title = "%s, case %s" % (condition, res["name"])
    rep = DamageReport(condition=condition, name=res["name"], result=res)
    eq = res.get("equilibrium") or {}
    gz = res.get("gz") or {}
    crit = res.get("criteria") or []
    gmax, at = gz_max_beyond(res)
    stage_verdict = res.get("stages_passed")
    rep.summary = {
        "condition": condition, "case": res["name"], "status": res["status"],
        "flooded": " ".join(res.get("flooded_spaces") or res["compartments"]),
        "flooded_volume": res.get("flooded_volume"), "draft": eq.get("draft"),
        "heel": _clean(eq.get("heel")), "trim": _clean(eq.get("trim")),
        "draft_ap": eq.get("draft_ap"), "draft_fp": eq.get("draft_fp"), "gm": res.get("gm"),
        "gz_max": gmax, "range": gz.get("range"),
        "s": (res.get("s_factor") or {}).get("s"),
        "stages": VERDICT[stage_verdict] if "stages_passed" in res else "-",
        "verdict": VERDICT[res.get("passed")] if res.get("criteria") or res["status"] != "floats"
        else "not judged"}
    # Flooded spaces.
    rows = [{"space": f["name"], "role": f["role"], "permeability": f["permeability"],
             "wet_volume": f["wet_volume"], "floodwater": f["floodwater"],
             "floodwater_mass": f["floodwater_mass"]} for f in res.get("flooded") or []]
    extra = [n for n in res.get("flooded_spaces") or [] if n not in res["compartments"]]
    note = []
    if extra:
        note.append("flooded besides the case's own: %s (cross-flooding or open to the sea)"
                    % ", ".join(extra))
    for ll in res.get("lost_liquids") or []:
        note.append('tank "%s" breached: its %.4f t of contents lost, sea water in its place'
                    % (ll["tank"], ll["mass"]))
    rep.tables.append(table(
        slug + "_flooded", "%s: flooded spaces (%s)" % (title, ", ".join(res["compartments"])),
        [("space", "space", ""), ("role", "role", ""), ("permeability", "μ", "-"),
         ("wet_volume", "volume under the waterplane", "m³"),
         ("floodwater", "floodwater μ·V", "m³"), ("floodwater_mass", "floodwater", "t")],
        rows, note="; ".join(note)))
    # Method and equilibrium.
    m = res.get("methods") or {}
    er = [{"quantity": "status", "value": res["status"], "unit": ""},
          {"quantity": "method of the equilibrium", "value": m.get("equilibrium", "-"),
           "unit": ""},
          {"quantity": "method of GZ (and the criteria)", "value": m.get("gz", "-"),
           "unit": ""}]
    if res["status"] == "sinks":
        er.append({"quantity": "buoyancy short of the mass", "value": res.get("shortfall"),
                   "unit": "t"})
    if eq:
        er += [{"quantity": "mass Δ (intact less the liquids lost)", "value": res.get("mass"),
                "unit": "t"},
               {"quantity": "draft amidships", "value": eq.get("draft"), "unit": "m"},
               {"quantity": "heel (> 0 starboard down)", "value": _clean(eq.get("heel")),
                "unit": "deg"},
               {"quantity": "trim (> 0 bow down)", "value": _clean(eq.get("trim")),
                "unit": "deg"},
               {"quantity": "draft at AP", "value": eq.get("draft_ap"), "unit": "m"},
               {"quantity": "draft at FP", "value": eq.get("draft_fp"), "unit": "m"},
               {"quantity": "trim by the stern T_AP − T_FP", "value": eq.get("trim_by_stern_m"),
                "unit": "m"},
               {"quantity": "flooded volume Σ μ·V", "value": res.get("flooded_volume"),
                "unit": "m³"},
               {"quantity": "GM_T (%s)" % m.get("gm", "-"), "value": res.get("gm"), "unit": "m"}]
        if res.get("gm_lost_buoyancy") is not None:
            er.append({"quantity": "GM_T (lost buoyancy)", "value": res["gm_lost_buoyancy"],
                       "unit": "m"})
        er.append({"quantity": "deck edge above the waterplane (least)",
                   "value": res.get("deck_edge_height"), "unit": "m"})
    if gz:
        er += [{"quantity": "θe (equilibrium heel, on the %s side)" % gz.get("side"),
                "value": gz.get("theta_e"), "unit": "deg"},
               {"quantity": "θv (GZ vanishes; – beyond the curve)", "value": gz.get("theta_v"),
                "unit": "deg"},
               {"quantity": "θf (first opening to progressive flooding)",
                "value": gz.get("theta_f"), "unit": "deg"},
               {"quantity": "range of positive GZ beyond θe (to θv, or to the last heel "
                            "when GZ is still positive there; the criteria stop at θf)",
                "value": gz.get("range"), "unit": "deg"},
               {"quantity": "GZmax beyond θe (at %s°)" % ("–" if at is None else "%.1f" % at),
                "value": gmax, "unit": "m"},
               {"quantity": "area under GZ over the range", "value": gz.get("area"),
                "unit": "m·rad"}]
    if res.get("s_factor"):
        er.append({"quantity": "SOLAS 2009 s-factor (reported)", "value": res["s_factor"]["s"],
                   "unit": "-"})
    rep.tables.append(table(slug + "_eq", "%s: damaged equilibrium" % title,
                            [("quantity", "quantity", ""), ("value", "value", ""),
                             ("unit", "unit", "")], er))
    # GZ and RM.
    if gz:
        te = gz["theta_e"]
        want = sorted(set(h for h in TABLE_HEELS if h >= te - 1e-9) | {te})
        rows = []
        for p in gz["points"]:
            if rows and abs(p["heel"] - rows[-1]["heel"]) < 1e-9:
                continue            # θe twice: the requested heel and the curve's list angle
            if any(abs(p["heel"] - h) < 1e-9 for h in want):
                rows.append({"heel": p["heel"], "at": "θe" if abs(p["heel"] - te) < 1e-9
                             else "", "gz": p["gz"], "rm": p["rm"], "gz_aw": p["gz_aw"],
                             "rm_aw": p["rm_aw"], "displacement_aw": p["displacement_aw"],
                             "trim": p["trim"], "draft": p["draft"],
                             "openings": " ".join(p.get("downflooding") or [])})
        rep.tables.append(table(
            slug + "_gz", "%s: residual righting levers and moments (free trim, heel to %s)"
            % (title, gz["side"]),
            [("heel", "heel", "deg"), ("at", "", ""), ("gz", "GZ lost buoyancy", "m"),
             ("rm", "RM", "t·m"), ("gz_aw", "GZ added weight", "m"), ("rm_aw", "RM AW", "t·m"),
             ("displacement_aw", "Δ AW", "t"), ("trim", "trim", "deg"),
             ("draft", "draft", "m"), ("openings", "openings under water", "")], rows,
            note="Lost buoyancy: Δ = %.4f t held. Added weight: the floodwater, level with "
                 "the sea, is a weight, Δ_AW = Δ + ρ·Σμ·V_wet; the righting moments agree, "
                 "the levers differ by Δ/Δ_AW." % gz["displacement"]))
    # Criteria.
    crows = [{"id": c["id"], "description": c["description"], "required": _fin(c["required"]),
              "actual": _fin(c["actual"]), "unit": c["unit"], "margin": _fin(c["margin"]),
              "verdict": VERDICT[c["passed"]]} for c in crit]
    rep.tables.append(table(
        slug + "_criteria", "%s: residual criteria (%s)"
        % (title, res.get("criteria_source") or "none given"),
        [("id", "id", ""), ("description", "criterion", ""), ("required", "required", ""),
         ("actual", "actual", ""), ("unit", "unit", ""), ("margin", "margin", ""),
         ("verdict", "verdict", "")], crows,
        note="" if crit else "No damage criteria were given (--damage-criteria): the case "
                             "is reported, not judged."))
    # Openings.
    orows = [{"opening": o["name"], "x": o["point"][0], "y": o["point"][1], "z": o["point"][2],
              "progressive": "yes" if o["progressive"] else "no (weathertight)",
              "height": o["height"], "submerged": "UNDER WATER" if o["submerged"] else "",
              "angle": o["immersion_angle"]} for o in res.get("openings") or []]
    rep.tables.append(table(
        slug + "_openings", "%s: openings" % title,
        [("opening", "opening", ""), ("x", "x", "m"), ("y", "y", "m"), ("z", "z", "m"),
         ("progressive", "to progressive flooding", ""),
         ("height", "height above the waterplane", "m"), ("submerged", "", ""),
         ("angle", "immersion angle", "deg")], orows,
        note="" if orows else "No openings were given (the cases file's [[opening]]s or "
                              "--downflooding)."))
    # Heeling moments (passenger ships).
    hm = res.get("heeling")
    if hm:
        names = {"passenger": "passenger crowding", "survival_craft": "launching of survival "
                 "craft", "wind": "wind"}
        hrows = [{"moment_of": names[k], "moment": (hm[k] or {}).get("moment"),
                  "from": "typed in" if (hm[k] or {}).get("typed") else
                  (hm[k] or {}).get("method", "no inputs"),
                  "governs": "governs" if hm["governing"] == k else ""}
                 for k in ("passenger", "survival_craft", "wind")]
        rep.tables.append(table(
            slug + "_heeling", "%s: heeling moments (SOLAS II-1 Reg. 7-2.4.1.2)" % title,
            [("moment_of", "heeling moment of", ""), ("moment", "moment", "t·m"),
             ("from", "computed by", ""), ("governs", "", "")], hrows,
            note="M_heel = %.4f t·m, the greatest; typed in: %s."
            % (hm["moment"], ", ".join(hm["typed"]) or "none")))
    # Stages.
    if res.get("stages"):
        srows = []
        for s in res["stages"]:
            e = s.get("equilibrium") or {}
            sc = {c["id"]: c["actual"] for c in s.get("criteria") or []}
            g = s.get("gz") or {}
            gpts = [p["gz"] for p in g.get("points") or [] if p["heel"] >= g.get("theta_e", 0)]
            srows.append({"stage": "%d of %d" % (s["stage"], len(res["stages"])),
                          "fraction": s["fraction"],
                          "floodwater_mass": s["floodwater_mass"],
                          "cargo_remaining": s["cargo_remaining"], "status": s["status"],
                          "draft": e.get("draft"), "heel": _clean(e.get("heel")),
                          "trim": _clean(e.get("trim")), "draft_ap": e.get("draft_ap"),
                          "draft_fp": e.get("draft_fp"), "gm": s.get("gm"),
                          # The intermediate criteria's own figures where they judge
                          # the stage (range and GZmax to θf), else the curve's (to θv).
                          "gz_max": sc.get("stage_gz_max", max(gpts) if gpts else None),
                          "range": sc.get("stage_range", g.get("range")),
                          "verdict": VERDICT[s["passed"]] if "passed" in s else "-",
                          "failed": " ".join(c["id"] for c in s.get("criteria") or []
                                             if c["passed"] is False)})
        rep.tables.append(table(
            slug + "_stages", "%s: intermediate stages (added weight)" % title,
            [("stage", "stage", ""), ("fraction", "floodwater fraction", "-"),
             ("floodwater_mass", "floodwater", "t"), ("cargo_remaining", "cargo left", "t"),
             ("status", "status", ""), ("draft", "draft", "m"), ("heel", "heel", "deg"),
             ("trim", "trim", "deg"), ("draft_ap", "T AP", "m"), ("draft_fp", "T FP", "m"),
             ("gm", "GM_T (free surface)", "m"), ("gz_max", "GZmax", "m"),
             ("range", "range", "deg"),
             ("verdict", "verdict", ""), ("failed", "failed", "")], srows,
            note=("Each stage judged on its own GZ curve from its own equilibrium heel; "
                  "the stages %s the case's verdict." % (
                      "count in" if res.get("stages_judged") == "verdict" else
                      "are reported beside")) if "stages_passed" in res else ""))
    seen = []
    for n in res.get("notes") or []:
        if n not in seen:
            seen.append(n)
    rep.notes = seen
    return rep


def summary_table(reports, table):
    """One line per case (and condition)."""
    return table(
        "damage_summary", "Summary of the damage cases",
        [("condition", "condition", ""), ("case", "case", ""), ("status", "status", ""),
         ("flooded", "flooded spaces", ""), ("flooded_volume", "Σ μ·V", "m³"),
         ("draft", "T mid", "m"), ("heel", "heel", "deg"), ("trim", "trim", "deg"),
         ("draft_ap", "T AP", "m"), ("draft_fp", "T FP", "m"), ("gm", "GM_T", "m"),
         ("gz_max", "GZmax", "m"), ("range", "range of GZ > 0 (to θv or the last heel)", "deg"), ("s", "s", "-"),
         ("stages", "stages", ""), ("verdict", "criteria", "")],
        [r.summary for r in reports])


def damage_chapter(body, conds, opt, x_ap, x_fp, x_ref, table):
    """Solve every case for every condition: (reports, criteria name, cases file name).

    ``conds`` are the booklet's conditions (their resolved loading and intact
    equilibrium); ``opt`` the :class:`~trihydro.report.booklet.BookletOptions`
    (``damage_cases``, ``damage_criteria``, ``damage_method``, ``damage_stages``,
    ``damage_heels``, ``downflooding``).
    """
    import os

    from ..damage.cases import Opening, read_cases
    from ..damage.criteria import load_damage_criteria
    from ..damage.solve import solve
    cf = read_cases(opt.damage_cases)
    for c in cf.cases:
        c.check(body)
    rules = (load_damage_criteria(opt.damage_criteria) if opt.damage_criteria is not None
             else None)
    openings = list(cf.openings) + [Opening(str(n), p) for n, p in opt.downflooding]
    reports = []
    for cond in conds:
        for case in cf.cases:
            res = solve(body, cond.loading, case, criteria=rules, method=opt.damage_method,
                        stages=opt.damage_stages, heels=opt.damage_heels, openings=openings,
                        rho=opt.rho, x_ref=x_ref, x_ap=x_ap, x_fp=x_fp,
                        intact=cond.equilibrium, heeling=cf.heeling)
            reports.append(case_report(res, cond.name, len(reports) + 1, table))
    return reports, (rules["name"] if rules else None), os.path.basename(cf.source)
