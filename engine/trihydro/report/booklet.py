"""The stability booklet: its contents as plain data (tables of numbers), for the renderers.

Contents follow the 2008 IS Code, Part B, 2.1.3 and the class societies' booklet practice
(``RULES.md``):

1. particulars and general description;
2. the calculation method (program, version, date and units, also on every page);
3. hydrostatic tables (upright, even keel);
4. KN cross curves (free trim);
5. tank capacity and sounding tables with free-surface data;
6. each loading condition: the item table with moments, the free-surface table, the
   equilibrium (drafts at AP/FP/amidships, trim, list), the GZ curve with heeling arms on
   the same scales for every condition, GZ at 0, 5, 10, 15, 20, 25, 30, 40, 50 and 60°,
   the criteria with margins;
7. the summary of all conditions;
8. the limiting KG (maximum VCG) curve for the criteria set;
9. the downflooding points;
10. damage stability, when damage cases are given (:mod:`trihydro.report.damage`): each
    case of each condition (flooded spaces, method, equilibrium, GM, the GZ/RM table and
    figure, the residual criteria, openings, stages, notes) and a summary, a line a case.

A table is ``{"id", "title", "columns": [(key, label, unit)], "rows": [dict], "note"}``,
numbers as floats (``None`` where there is none): the HTML, PDF and XLSX renderers print
the same tables.
"""
from __future__ import annotations

import datetime
import math
import os
from dataclasses import dataclass, field
from typing import Any, List, Optional

import numpy as np

from .. import __version__
from ..errors import TrihydroError, note
from ..constants import RHO_SEA

STANDARD_HEELS = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0)
KN_HEELS = (0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 50.0, 60.0, 75.0, 90.0)
UNITS_LINE = "units: m, m², m³, t, t/m³, deg, t·m, m·rad"


@dataclass(frozen=True)
class BookletOptions:
    """What the booklet computes (all but the model and the conditions).

    ``heels``: the GZ curves (deg; the standard heels are added); ``criteria``: a
    criteria set (None: the 2008 IS Code); ``weather``: its weather input; ``downflooding``:
    ((name, (3,)), ...); ``drafts``: the hydrostatic table's drafts (default at most 13,
    on a round step, around the conditions'); ``kn_masses``, ``lkg_displacements``: the KN and limiting-KG
    displacements (default around the conditions'); ``lkg_tol``: the KG resolution;
    ``tank_rows``: soundings per tank table. ``damage_cases``: a damage cases file (the
    damage chapter, for every condition); ``damage_criteria``: its residual criteria (a
    file or a bundled name); ``damage_method``, ``damage_stages``, ``damage_heels``: as
    :func:`trihydro.damage.solve`'s ``method``, ``stages``, ``heels``. ``figures``: draw
    the figures (matplotlib; an XLSX booklet has none: see
    :func:`trihydro.report.render.needs_figures`). ``allow_outside_cog``: a condition's
    centre of gravity far outside the model is a note, not an error. ``heels_from``: what
    set the heels, named when a criterion needs more of the curve (the CLI's ``--heel``).
    """

    rho: float = RHO_SEA
    heels: tuple = tuple(float(h) for h in range(0, 91))
    criteria: Any = None
    weather: Any = None
    downflooding: tuple = ()
    drafts: Optional[tuple] = None
    kn_masses: Optional[tuple] = None
    kn_heels: tuple = KN_HEELS
    lkg_displacements: Optional[tuple] = None
    lkg_tol: float = 0.005
    tank_rows: int = 11
    x_ref: Optional[float] = None
    damage_cases: Any = None
    damage_criteria: Any = None
    damage_method: str = "lost-buoyancy"
    damage_stages: int = 5
    damage_heels: Optional[tuple] = None
    figures: bool = True
    allow_outside_cog: bool = False
    heels_from: Optional[str] = None


def table(tid, title, columns, rows, note=""):
    return {"id": tid, "title": title, "columns": list(columns), "rows": rows, "note": note}


@dataclass
class Condition:
    name: str
    source: str
    loading: Any
    equilibrium: Any
    gz: Any
    results: Any
    tables: List[dict] = field(default_factory=list)
    summary: dict = field(default_factory=dict)
    notes: List[str] = field(default_factory=list)
    flood_angles: dict = field(default_factory=dict)


@dataclass
class Booklet:
    """Everything the renderers print (see the module docstring)."""

    title: str
    model: str
    program: str
    date: str
    units: str
    criteria: str
    sections: List[dict]
    conditions: List[Condition]
    figures: dict
    notes: List[str] = field(default_factory=list)
    damage: List[Any] = field(default_factory=list)
    #: The body's size (m): round-off below 1e-12 of it is written as 0, as in every
    #: output (:func:`trihydro.io.output.snap`).
    size: Optional[float] = None

    def tables(self):
        """Every table, in order (section tables, then each condition's or damage case's)."""
        out = []
        for s in self.sections:
            out.extend(s.get("tables", []))
            if s.get("conditions"):
                for c in self.conditions:
                    out.extend(c.tables)
            if s.get("damage"):
                for d in self.damage:
                    out.extend(d.tables)
        return out


def _round_range(lo, hi, n):
    """About ``n`` drafts on a round step (1, 2, 2.5 or 5 × 10^k m) from lo up to hi, at
    the step's multiples, as a table is drawn up by hand (0.25 m, not 2.12, 2.33, ...)."""
    raw = (hi - lo) / max(n - 1, 1)
    if not raw > 0:
        return [float(round(lo, 2))]
    e = 10.0 ** math.floor(math.log10(raw))
    step = next(m * e for m in (1.0, 2.0, 2.5, 5.0, 10.0) if m * e >= raw)
    k0, k1 = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
    return [float(round(k * step, 6)) for k in range(k0, k1 + 1)] or [float(round(lo, 2))]


def _criteria_rows(results):
    rows = []
    for r in results:
        rows.append({"id": r.id, "description": r.description, "reference": r.reference,
                     "required": r.required if r.required is None or math.isfinite(r.required)
                     else None,
                     "actual": r.actual, "unit": r.unit, "margin": r.margin,
                     "verdict": {True: "pass", False: "FAIL", None: "not evaluated"}[r.passed]})
    return rows


def _check_weather_for_conditions(weather, n):
    """Refuse a weather file's values of one loading condition in a booklet of ``n``.

    Its ``[ship]`` keys that each condition's hydrostatics give (Δ, KG, GM, d, C_B, L_wl,
    B) describe one condition: they cannot be every condition's. A booklet of one
    condition applies them as ``trihydro criteria`` does."""
    from collections.abc import Mapping
    from pathlib import Path
    from ..stability.criteria.files import read_file
    from ..stability.criteria.weather import CONDITION_KEYS
    if isinstance(weather, Mapping):
        data, name = weather, "<weather>"
    elif weather == "model":
        return
    else:
        data, name = read_file(weather), Path(weather).name
    ship = data.get("ship") if isinstance(data, Mapping) else None
    keys = [k for k in CONDITION_KEYS if isinstance(ship, Mapping) and k in ship]
    if keys:
        raise TrihydroError(
            "%s: [ship] %s describe one loading condition, and this booklet has %d: remove "
            "them (each condition's own are taken from its hydrostatics), or make a "
            "booklet of that one condition" % (name, ", ".join(keys), n))


def _check_loadings_once(loadings):
    """The same loading file given twice would be two identical conditions."""
    from ..fileio import same_file
    paths = [os.fspath(p) for p in loadings if isinstance(p, (str, os.PathLike))]
    for i, p in enumerate(paths):
        for q in paths[:i]:
            if p == q or (os.path.exists(p) and os.path.exists(q) and same_file(p, q)):
                raise TrihydroError("report: --loading %s is given twice (as %s and %s): "
                                    "give each loading condition once" % (p, q, p))


def _condition(body, path, rules, opt, heels, x_ap, x_fp, x_ref):
    from ..loading.resolve import read_loading
    from ..hydro.kernel import hydrostatics
    from ..stability.equilibrium import solve_equilibrium
    from ..stability.gz import gz_curve
    from ..stability.search import immersion_on_curve
    from ..stability.windage import condition_criteria
    cond = read_loading(path).resolve(body)
    name = cond.condition.name or os.path.splitext(os.path.basename(str(path)))[0]
    cond.check_cogs("%s: the centre of gravity of the condition" % cond.condition.source,
                    allow=opt.allow_outside_cog)
    _check_floats(body, cond, name, opt.rho)
    load = cond.load(rho=opt.rho)
    eq = getattr(load, "equilibrium", None) or solve_equilibrium(body, load, rho=opt.rho,
                                                                 x_ref=x_ref)

    def run(hs):
        # On the side of the list, as `trihydro criteria` computes it: a condition that
        # lists to port has its figures, tables and criteria read to port.
        return gz_curve(body, load, hs, rho=opt.rho, downflooding=list(opt.downflooding),
                        x_ref=x_ref, to_list_side=True, open_edges="end")
    res = run(heels)
    # The criteria as `trihydro criteria` judges them (the weather file's values, the
    # other side of a listed curve); the tables keep the curve at the booklet's heels.
    judged, results, _, wnotes = condition_criteria(body, res, run, heels, rules, opt.rho,
                                               weather=opt.weather,
                                               heels_from=opt.heels_from)
    c = Condition(name=name, source=os.path.basename(str(path)), loading=cond,
                  equilibrium=eq, gz=res, results=results,
                  notes=list(cond.notes) + list(eq.notes) + list(res.notes) + wnotes
                  + ["%s: %s" % (r.id, n) for r in results for n in r.notes])
    slug = "c%d" % 0
    # The tables print the loading the computation used: with fsm_trim = "equilibrium"
    # the fluids (their centres, i_T, so G and ΣFSM) at the equilibrium's trim.
    fl = getattr(load, "loading", None) or cond
    # Items with moments.
    items = []
    for r in fl.rows():
        m = r.get("mass") or 0.0

        def mom(k):
            v = r.get(k)
            return None if v is None else m * v
        items.append({"item": r["item"], "kind": r["kind"], "fill": r.get("fill"),
                      "mass": m, "lcg": r.get("lcg"), "lmom": mom("lcg"), "tcg": r.get("tcg"),
                      "tmom": mom("tcg"), "vcg": r.get("vcg"), "vmom": mom("vcg"),
                      "fsm": r.get("fsm")})
    c.tables.append(table(slug + "_items", "%s: deadweight and light ship, with moments" % name,
                          [("item", "item", ""), ("kind", "kind", ""), ("fill", "fill", "%"),
                           ("mass", "mass", "t"), ("lcg", "LCG", "m"),
                           ("lmom", "long. moment", "t·m"), ("tcg", "TCG", "m"),
                           ("tmom", "trans. moment", "t·m"), ("vcg", "VCG", "m"),
                           ("vmom", "vert. moment", "t·m"), ("fsm", "FSM", "t·m")], items))
    fs = []
    for t in fl.tanks:
        fs.append({"tank": t.name, "fill": 100.0 * t.fill, "mass": t.mass,
                   "density": t.tank.density, "status": t.status, "fsm": t.fsm_t})
    at = ("" if fl.trim == 0.0 else
          ", fluids at the equilibrium's trim %.4f deg" % fl.trim if cond.fsm_trim ==
          "equilibrium" else ", fluids at trim %.4f deg" % fl.trim)
    c.tables.append(table(
        slug + "_fs", "%s: free surfaces (method %s, nominally full at %g %%%s)"
        % (name, cond.method, 100 * cond.nominally_full, at),
        [("tank", "tank", ""), ("fill", "fill", "%"), ("mass", "mass", "t"),
         ("density", "density", "t/m³"), ("status", "free surface", ""),
         ("fsm", "FSM ρ·i_T", "t·m")], fs,
        note="GG_v = ΣFSM/Δ = %.4f m; KG_v = KG + GG_v = %.4f m" % (fl.ggv, fl.kg_v)))
    h = eq.hydrostatics
    # The two GMs a naval architect reads, each under its own name: GM_T upright, KM_T −
    # KG_v at 0° heel (the curve's upright point: this Δ, trim free), and GM0, the GZ
    # slope at the equilibrium heel that the criteria judge. Listed, they differ; the
    # equilibrium's own GM (along the heeled normal) is neither, so it is not printed.
    up = res.upright
    kmt_up = float(hydrostatics(body, plane=up.plane, rho=opt.rho, x_ref=x_ref).kmt)
    gm_up, gm0 = float(up.gmt), float(judged.summary["gm0"])
    t_ap, t_fp = eq.plane.draft_at(x_ap), eq.plane.draft_at(x_fp)
    t_lcf = eq.plane.draft_at(float(h.cof[0]))
    summ = {"condition": name, "displacement": eq.displacement, "draft_mid": eq.draft,
            "draft_ap": t_ap, "draft_fp": t_fp, "draft_lcf": t_lcf,
            "trim_by_stern_m": t_ap - t_fp, "trim": eq.trim, "list": eq.heel,
            "lcb": float(h.cob[0]), "lcg": float(fl.cog[0]), "lcf": float(h.cof[0]),
            "tcg": float(fl.cog[1]), "mct": h.mct, "kmt": kmt_up, "kg": fl.kg,
            "fs_correction": fl.ggv, "kg_v": fl.kg_v, "gm": gm_up, "gm0": gm0,
            "gz_max": res.summary["gz_max"], "theta_max": res.summary["theta_max"],
            "theta_f": res.summary["theta_f"], "theta_d": res.summary["theta_d"],
            "verdict": {True: "pass", False: "FAIL", None: "incomplete"}[results.passed]}
    c.summary = summ
    eqrows = [
        {"quantity": "displacement Δ", "value": eq.displacement, "unit": "t"},
        {"quantity": "draft amidships (at x = %.3f m)" % x_ref, "value": eq.draft, "unit": "m"},
        {"quantity": "draft at AP (x = %.3f m)" % x_ap, "value": t_ap, "unit": "m"},
        {"quantity": "draft at FP (x = %.3f m)" % x_fp, "value": t_fp, "unit": "m"},
        {"quantity": "draft at LCF", "value": t_lcf, "unit": "m"},
        # Trim by the stern, as the command line's tables and the damage chapter give it.
        {"quantity": "trim by the stern T_AP − T_FP", "value": t_ap - t_fp, "unit": "m"},
        {"quantity": "trim angle (> 0 bow down)", "value": eq.trim, "unit": "deg"},
        {"quantity": "list (heel, > 0 starboard down)", "value": eq.heel, "unit": "deg"},
        {"quantity": "LCG / TCG / KG (fluids solid)",
         "value": _joined(fl.cog[0], fl.cog[1], fl.kg), "unit": "m"},
        {"quantity": "LCB / LCF", "value": _joined(h.cob[0], h.cof[0]), "unit": "m"},
        {"quantity": "KM_T upright (0° heel, this Δ)", "value": kmt_up, "unit": "m"},
        {"quantity": "free-surface correction GG_v", "value": fl.ggv, "unit": "m"},
        {"quantity": "KG_v = KG + GG_v", "value": fl.kg_v, "unit": "m"},
        {"quantity": "GM_T upright, corrected = KM_T − KG_v", "value": gm_up, "unit": "m"},
        {"quantity": "GM0 = slope of GZ at the equilibrium heel (criteria)", "value": gm0,
         "unit": "m"},
        {"quantity": "MCT 1 cm", "value": h.mct, "unit": "t·m/cm"},
        {"quantity": "TPC", "value": h.tpc, "unit": "t/cm"},
    ]
    c.tables.append(table(slug + "_eq", "%s: equilibrium (free floating)" % name,
                          [("quantity", "quantity", ""), ("value", "value", ""),
                           ("unit", "unit", "")], eqrows))
    # The standard heels on the side of the list, read as the criteria and the figure
    # read it (side_curve): to port, heel, GZ, KN and area as magnitudes (righting > 0).
    # The area is already the side curve's: with φ' = sφ and GZ' = s GZ,
    # ∫_0^φ' GZ' dφ' = s² ∫_0^φ GZ dφ, so it takes no factor s.
    sd = res.side
    by = {sd * p.heel: p for p in res.points}
    gzrows = [{"heel": hh, "gz": sd * by[hh].gz, "kn": sd * by[hh].kn, "trim": by[hh].trim,
               "draft": by[hh].draft, "dynamic": by[hh].dynamic,
               "deck_edge": "immersed" if by[hh].deck_edge_immersed else "",
               "downflooding": " ".join(by[hh].downflooding)}
              for hh in STANDARD_HEELS if hh in by]
    c.tables.append(table(slug + "_gz", "%s: righting levers (free trim%s)" % (
        name, "; heeled to port, the side of the list: heel, GZ, KN and area to port"
        if sd < 0 else ""),
                          [("heel", "heel", "deg"), ("gz", "GZ", "m"), ("kn", "KN", "m"),
                           ("trim", "trim", "deg"), ("draft", "draft", "m"),
                           ("dynamic", "area from 0°", "m·rad"),
                           ("deck_edge", "deck edge", ""),
                           ("downflooding", "openings under water", "")], gzrows))
    c.tables.append(table(slug + "_criteria", "%s: criteria (%s)" % (name, results.source),
                          [("id", "id", ""), ("description", "criterion", ""),
                           ("required", "required", ""), ("actual", "actual", ""),
                           ("unit", "unit", ""), ("margin", "margin", ""),
                           ("verdict", "verdict", "")], _criteria_rows(results)))
    # Downflooding angles per point, solved on the exact curve as θf is.
    for n, q in opt.downflooding or ():
        c.flood_angles[n] = immersion_on_curve(res, q, sd)
    return c


#: A condition displacing less than this fraction of the hulls' closed volume floats on
#: the keel's first millimetres: no hydrostatic table or KN curve around it means much.
MIN_FLOAT_FRACTION = 1e-3


def _check_floats(body, cond, name, rho):
    """Refuse a condition too light to float meaningfully (a light ship of 1 t under a
    1400 t hull: the defaults around it would ask for a draft of 0 m)."""
    full = rho * float(body.volume())
    if full > 0 and cond.mass < MIN_FLOAT_FRACTION * full:
        raise TrihydroError(
            "%s: condition \"%s\": its mass %.6g t is %.3g %% of the displacement of the "
            "hulls wholly immersed (%.6g t): too small to float meaningfully"
            % (cond.condition.source, name, cond.mass, 100.0 * cond.mass / full, full))


def _round_mass(v):
    """A default displacement of the tables: to 10 t, or 3 significant figures below
    100 t (to 10 t a small craft's would be 0)."""
    return float(round(v, -1)) if v >= 100.0 else float("%.3g" % v)


def _joined(*values):
    """Numbers of one table cell, "a / b / c", in the booklet's number format (no negative
    zeros: a TCG of -1e-17 m is 0.0000)."""
    from .render import fmt_number
    return " / ".join(fmt_number(float(v)) for v in values)


def build_booklet(body, loadings, options=None, title=None, progress=None):
    """Compute every table and figure of the booklet.

    Parameters
    ----------
    body : Body
    loadings : list of paths
        Loading-condition files (TOML/JSON), one per condition, in order.
    options : BookletOptions, optional
    title : str, optional
    progress : callable, optional
        ``progress(total=n)`` returning a tqdm-like bar (``update``, ``close``): one step
        per loading condition, per limiting-KG displacement, and for the hydrostatic
        table, the KN curves, the tanks, the damage chapter and the figures.

    Returns
    -------
    Booklet
    """
    opt = options or BookletOptions()
    n_lkg = len(opt.lkg_displacements) if opt.lkg_displacements else 3
    steps = len(loadings or ()) + n_lkg + 4 + (opt.damage_cases is not None)
    bar = progress(total=steps) if progress else None
    try:
        return _build_booklet(body, loadings, opt, title,
                              (lambda: bar.update(1)) if bar is not None else (lambda: None))
    finally:
        if bar is not None:
            bar.close()


def _build_booklet(body, loadings, opt, title, tick):
    """:func:`build_booklet`, calling ``tick()`` after each step."""
    from ..hydro.kernel import upright_table
    from ..hydro.calibration import calibration_table
    from ..hydro.tanks import Tank
    from ..stability.criteria import load_criteria
    from ..stability.kn import kn_curves
    from ..stability.limiting_kg import (LimitingKGOptions, LimitingKGResult,
                                         limiting_kg_point, weather_condition_keys)
    from . import figures
    if not loadings:
        raise TrihydroError("report: give at least one loading condition (--loading FILE)")
    _check_loadings_once(loadings)
    rules = load_criteria(opt.criteria)
    if opt.weather is not None and len(loadings) > 1:
        _check_weather_for_conditions(opt.weather, len(loadings))
    # The standard heels within the curves' range only: the criteria are judged on the
    # heels asked for (a curve to 10 deg is refused as by limiting-kg, not widened).
    heels = sorted(set(opt.heels) | {h for h in STANDARD_HEELS
                                     if min(opt.heels) <= h <= max(opt.heels)})
    from ..hydro.references import perpendiculars
    x_ap, x_fp, perp_source = perpendiculars(body, say=False)
    x_ref = body.x_mid if opt.x_ref is None else float(opt.x_ref)
    model = os.path.basename(body.source or "model")
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    conds = []
    for i, path in enumerate(loadings):
        c = _condition(body, path, rules, opt, heels, x_ap, x_fp, x_ref)
        for t in c.tables:
            t["id"] = t["id"].replace("c0_", "c%d_" % (i + 1), 1)
        conds.append(c)
        tick()
    # Particulars.
    lo = np.min([c.vertices.min(axis=0) for c in body.hulls], axis=0)
    hi = np.max([c.vertices.max(axis=0) for c in body.hulls], axis=0)
    desc = (body.meta or {}).get("trihydro.description", "")
    part = [{"item": "model", "value": model, "unit": ""},
            {"item": "description", "value": desc or "-", "unit": ""},
            {"item": "length overall (hulls)", "value": float(hi[0] - lo[0]), "unit": "m"},
            {"item": "breadth overall (hulls)", "value": float(hi[1] - lo[1]), "unit": "m"},
            {"item": "depth (baseline to the highest hull point)", "value": float(hi[2]),
             "unit": "m"},
            {"item": "aft / forward perpendicular (%s)" % perp_source,
             "value": _joined(x_ap, x_fp), "unit": "m"},
            {"item": "reference station (amidships)", "value": x_ref, "unit": "m"},
            {"item": "hull components", "value": ", ".join(c.name for c in body.hulls),
             "unit": ""},
            {"item": "tanks", "value": ", ".join(c.name for c in body.tanks) or "none",
             "unit": ""},
            {"item": "hull volume (closed surfaces)", "value": float(body.volume()),
             "unit": "m³"},
            {"item": "sea water density", "value": opt.rho, "unit": "t/m³"}]
    method = [
        {"item": "program", "value": "trihydro %s" % __version__},
        {"item": "date", "value": now},
        {"item": "units", "value": UNITS_LINE[len("units: "):]},
        {"item": "axes", "value": "x forward, y to port, z up from the baseline; heel > 0 "
                                  "starboard down, trim > 0 bow down"},
        {"item": "hydrostatics", "value": "exact integration of the hydrostatic pressure "
                                          "over every wet triangle of the closed hull "
                                          "surfaces (%d triangles)" % sum(
                                              len(c.faces) for c in body.hulls)},
        {"item": "GZ", "value": "free trim (trimming moment zero, LCG held), sinkage solved "
                                "to 1e-9 of the displacement at every heel"},
        {"item": "free surfaces", "value": "IMO free-surface correction: fluids solid at "
                                           "their upright centres, G raised by Σρ·i_T/Δ "
                                           "(IS Code Part B 3.1)"},
        {"item": "criteria", "value": rules.source},
    ]
    # Hydrostatic table.
    drafts = list(opt.drafts) if opt.drafts else None
    if drafts is None:
        ds = [c.equilibrium.draft for c in conds]
        drafts = _round_range(max(0.05, 0.6 * min(ds)), min(hi[2] * 0.95, 1.25 * max(ds)), 13)
    hs = upright_table(body, drafts, rho=opt.rho, x_ref=x_ref)
    hyd = [{"draft": h.draft, "displacement": h.displacement, "volume": h.volume,
            "lcb": h.lcb, "vcb": h.vcb, "lcf": h.lcf, "waterplane_area": h.waterplane_area,
            "tpc": h.tpc, "mct": h.mct, "kmt": h.kmt, "kml": h.kml, "cb": h.cb,
            "wetted_area": h.wetted_area} for h in hs]
    tick()
    hyd_t = table("hydrostatics", "Upright hydrostatics (even keel, ρ = %g t/m³)" % opt.rho,
                  [("draft", "draft", "m"), ("displacement", "Δ", "t"), ("volume", "∇", "m³"),
                   ("lcb", "LCB", "m"), ("vcb", "VCB (KB)", "m"), ("lcf", "LCF", "m"),
                   ("waterplane_area", "A_wp", "m²"), ("tpc", "TPC", "t/cm"),
                   ("mct", "MCT 1 cm", "t·m/cm"), ("kmt", "KM_T", "m"), ("kml", "KM_L", "m"),
                   ("cb", "C_B", "-"), ("wetted_area", "wetted area", "m²")], hyd)
    # KN.
    disps = [c.equilibrium.displacement for c in conds]
    masses = list(opt.kn_masses) if opt.kn_masses else [
        _round_mass(v) for v in np.linspace(0.8 * min(disps), 1.2 * max(disps), 5)]
    kn = kn_curves(body, masses, list(opt.kn_heels), rho=opt.rho, x_ref=x_ref,
                   open_edges="end")
    tick()
    kn_rows = []
    for i, m in enumerate(kn.masses):
        r = {"displacement": float(m), "lcg": float(kn.lcg[i])}
        for j, hh in enumerate(kn.heels):
            v = float(kn.kn[i, j])
            r["kn_%g" % hh] = v if math.isfinite(v) else None     # past an open rim
        kn_rows.append(r)
    kn_t = table("kn", "KN cross curves (free trim, G on the baseline at the upright LCB)",
                 [("displacement", "Δ", "t"), ("lcg", "LCG", "m")]
                 + [("kn_%g" % hh, "KN %g°" % hh, "m") for hh in kn.heels], kn_rows)
    # Tanks.
    tank_tables = []
    for comp in body.tanks:
        dens = comp.density if comp.density is not None else RHO_SEA
        for c in conds:
            for t in c.loading.tanks:
                if t.name == comp.name:
                    dens = t.tank.density
        tank = Tank(comp, density=dens)
        H = tank.pipe_height
        rows = calibration_table(tank, soundings=[float(x) for x in
                                                  np.linspace(0.0, H, opt.tank_rows)])
        trows = [{k: r.get(k) for k in ("sounding", "ullage", "fill", "volume", "mass", "lcg",
                                        "tcg", "vcg", "free_surface_area", "fsm_t")}
                 for r in rows]
        tank_tables.append(table(
            "tank_" + comp.name.replace(" ", "_"),
            "Tank \"%s\": capacity %.3f m³, density %g t/m³, permeability %g; sounding table"
            % (comp.name, tank.capacity, dens, tank.permeability),
            [("sounding", "sounding", "m"), ("ullage", "ullage", "m"), ("fill", "fill", "%"),
             ("volume", "volume", "m³"), ("mass", "mass", "t"), ("lcg", "LCG", "m"),
             ("tcg", "TCG", "m"), ("vcg", "VCG", "m"),
             ("free_surface_area", "free surface", "m²"), ("fsm_t", "FSM ρ·i_T", "t·m")],
            trows))
    tick()
    # Summary.
    summ_t = table("summary", "Summary of the loading conditions",
                   [("condition", "condition", ""), ("displacement", "Δ", "t"),
                    ("draft_mid", "T mid", "m"), ("draft_ap", "T AP", "m"),
                    ("draft_fp", "T FP", "m"), ("draft_lcf", "T LCF", "m"),
                    ("trim_by_stern_m", "trim by stern", "m"), ("list", "list", "deg"),
                    ("lcg", "LCG", "m"), ("lcb", "LCB", "m"), ("lcf", "LCF", "m"),
                    ("mct", "MCT", "t·m/cm"), ("kmt", "KM_T upright", "m"),
                    ("kg", "KG", "m"), ("fs_correction", "FS corr.", "m"),
                    ("kg_v", "KG_v", "m"), ("gm", "GM_T = KM_T − KG_v", "m"),
                    ("gm0", "GM0 (GZ slope)", "m"),
                    ("gz_max", "GZ max", "m"), ("theta_max", "at", "deg"),
                    ("verdict", "criteria", "")], [c.summary for c in conds])
    # Limiting KG.
    lkg_d = list(opt.lkg_displacements) if opt.lkg_displacements else [
        _round_mass(v) for v in np.linspace(0.9 * min(disps), 1.1 * max(disps), 3)]
    # A booklet of one condition judges it with the weather file's values of that
    # condition (as `criteria`); the limiting KG, judged at every trial displacement,
    # leaves them out (`limiting-kg` refuses them), and says so.
    lkg_weather, lkg_name, lkg_notes = opt.weather, None, []
    if opt.weather is not None and opt.weather != "model":
        data, lkg_name, keys = weather_condition_keys(opt.weather)
        if keys:
            for k in keys:
                data["ship"].pop(k)
            lkg_weather = data
            note(lkg_notes, "%s: [ship] %s describe the loading condition: the limiting-KG "
                 "chapter leaves them out (each trial displacement's own are taken from "
                 "its hydrostatics)" % (lkg_name, ", ".join(keys)))
    lopt = LimitingKGOptions(rho=opt.rho, heels=tuple(heels), weather=lkg_weather,
                             downflooding=tuple(opt.downflooding), tol=opt.lkg_tol,
                             x_ref=x_ref, weather_name=lkg_name)
    lkg_rows = []
    for d in lkg_d:
        lkg_rows.append(limiting_kg_point(body, d, 0.0, rules, lopt))
        tick()
    lkg = LimitingKGResult(rows=lkg_rows, criteria=rules.source, options=lopt)
    lkg_t = table("limiting_kg", "Limiting KG (maximum VCG, fluids corrected) for %s, even "
                  "keel" % rules.source,
                  [("displacement", "Δ", "t"), ("kg", "max KG", "m"), ("gm0", "GM0 there", "m"),
                   ("governing", "governing criterion", "")],
                  [{"displacement": r.displacement, "kg": r.kg, "gm0": r.gm0,
                    "governing": r.governing or "-"} for r in lkg.rows],
                  note="KG resolution %g m; the conditions' KG_v must lie below the curve."
                  % opt.lkg_tol)
    # Downflooding.
    if opt.downflooding:
        drows = []
        for n, p in opt.downflooding:
            r = {"point": n, "x": float(p[0]), "y": float(p[1]), "z": float(p[2])}
            for i, c in enumerate(conds):
                r["angle_%d" % (i + 1)] = c.flood_angles.get(n)
            drows.append(r)
        df_note = ""
    else:
        drows = []
        df_note = ("No downflooding openings were given (--downflooding): θf is taken as "
                   "beyond the computed range. Deck-edge immersion angles: %s."
                   % "; ".join("%s %s" % (c.name, "-" if c.summary["theta_d"] is None else
                                          "%.1f°" % c.summary["theta_d"]) for c in conds))
    df_t = table("downflooding", "Downflooding points and their immersion angles",
                 [("point", "opening", ""), ("x", "x", "m"), ("y", "y", "m"), ("z", "z", "m")]
                 + [("angle_%d" % (i + 1), "θf %s" % c.name, "deg")
                    for i, c in enumerate(conds)], drows, note=df_note)
    # Damage stability.
    damage, dmg_section = [], None
    if opt.damage_cases is not None:
        from .damage import damage_chapter, summary_table
        damage, dcrit, dsrc = damage_chapter(body, conds, opt, x_ap, x_fp, x_ref, table)
        tick()
        dmg_section = {
            "id": "damage", "title": "10. Damage stability", "damage": True,
            "tables": [summary_table(damage, table)],
            "text": "Cases of %s for every loading condition; residual criteria: %s. The "
                    "final stage by lost buoyancy (constant displacement, MSC.1/Circ.1461 "
                    "§6), free sinkage, heel and trim%s. Drafts at the perpendiculars above "
                    "(%s)." % (dsrc, dcrit or "none given (reported, not judged)",
                               "; intermediate stages by added weight (%d stages)"
                               % opt.damage_stages if opt.damage_method == "added-weight"
                               else "", perp_source)}
    figs = None
    if opt.figures:
        figs = {"hydrostatics": figures.hydrostatics_svg(hyd),
                "kn": figures.kn_svg(kn),
                "gz": figures.gz_svgs(conds),
                "limiting_kg": figures.limiting_kg_svg(lkg, conds),
                "damage": figures.damage_svgs(damage) if damage else []}
    tick()
    sections = [
        {"id": "particulars", "title": "1. Particulars and general description",
         "tables": [table("particulars", "Particulars", [("item", "item", ""),
                                                         ("value", "value", ""),
                                                         ("unit", "unit", "")], part)]},
        {"id": "method", "title": "2. Calculation method",
         "tables": [table("method", "Calculation method", [("item", "item", ""),
                                                           ("value", "value", "")], method)]},
        {"id": "hydrostatics", "title": "3. Hydrostatic tables", "tables": [hyd_t],
         "figure": "hydrostatics"},
        {"id": "kn", "title": "4. KN cross curves (free trim)", "tables": [kn_t],
         "figure": "kn"},
        {"id": "tanks", "title": "5. Tank capacity and sounding tables", "tables": tank_tables,
         "text": "" if tank_tables else "The model has no tanks."},
        {"id": "conditions", "title": "6. Loading conditions", "conditions": True},
        {"id": "summary", "title": "7. Summary of the loading conditions", "tables": [summ_t]},
        {"id": "limiting_kg", "title": "8. Limiting KG (maximum VCG) curve", "tables": [lkg_t],
         "figure": "limiting_kg"},
        {"id": "downflooding", "title": "9. Downflooding points", "tables": [df_t]},
    ]
    if dmg_section:
        sections.append(dmg_section)
    notes = []
    for c in conds:
        notes.extend("%s: %s" % (c.name, n) for n in c.notes)
    notes.extend("limiting KG: %s" % n for n in lkg_notes)
    return Booklet(title=title or "Stability booklet: %s" % model, model=model,
                   program="trihydro %s" % __version__, date=now, units=UNITS_LINE,
                   criteria=rules.source, sections=sections, conditions=conds, figures=figs,
                   notes=notes, damage=damage,
                   size=float(np.max(body.hi - body.lo)))
