"""``trihydro damage`` and ``trihydro damage-cases``: damage stability from the command line."""
from __future__ import annotations

from ..errors import TrihydroError
from .args import (add_loading_arguments, add_model_arguments, add_output_arguments,
                   add_parallel_arguments, add_perpendicular_arguments, add_rho_argument,
                   number)
from .common import check_rho, check_solves, emit, load_model, parse_heels, parse_vector, \
    render, sweep_map, write_plot

CASE_KEYS = ("case", "status", "compartments", "flooded_volume", "draft", "heel", "trim",
             "draft_ap", "draft_fp", "gm", "gz_max", "range", "s", "stages", "passed")
CASE_UNITS = {"case": "", "status": "", "compartments": "", "flooded_volume": "m3",
              "draft": "m", "heel": "deg", "trim": "deg", "draft_ap": "m", "draft_fp": "m",
              "gm": "m", "gz_max": "m", "range": "deg", "s": "-", "stages": "",
              "passed": ""}
STAGE_KEYS = ("case", "stage", "fraction", "floodwater_mass", "status", "draft", "heel",
              "trim", "gm", "gz_max", "range", "s_intermediate", "passed", "failed")
STAGE_UNITS = {"case": "", "stage": "", "fraction": "-", "floodwater_mass": "t", "status": "",
               "draft": "m", "heel": "deg", "trim": "deg", "gm": "m", "gz_max": "m",
               "range": "deg", "s_intermediate": "-", "passed": "", "failed": ""}
VERDICTS = {True: "pass", False: "FAIL", None: "-"}


def _stage_rows(r):
    """One row per added-weight stage of a case, with its verdict on the intermediate
    criteria (when the criteria file has them)."""
    out = []
    for st in r.get("stages") or []:
        eq = st.get("equilibrium") or {}
        crit = st.get("criteria") or []

        def val(cid):
            return next((c["actual"] for c in crit if c["id"] == cid), None)
        g = st.get("gz") or {}
        gmax = max([p["gz"] for p in g.get("points") or []
                    if p["heel"] >= g.get("theta_e", 0.0)] or [None], key=lambda v: v or 0)
        out.append({"case": r["name"], "stage": st["stage"], "fraction": st["fraction"],
                    "floodwater_mass": st["floodwater_mass"], "status": st["status"],
                    "draft": eq.get("draft"), "heel": eq.get("heel"), "trim": eq.get("trim"),
                    "gm": st.get("gm"), "gz_max": val("stage_gz_max") if crit else gmax,
                    "range": val("stage_range") if crit else g.get("range"),
                    "s_intermediate": st.get("s_intermediate"),
                    "passed": VERDICTS[st.get("passed")] if "passed" in st else "-",
                    "failed": " ".join(c["id"] for c in crit if c["passed"] is False)})
    return out


def _case_row(r):
    eq = r.get("equilibrium") or {}
    gz = r.get("gz") or {}
    pts = gz.get("points") or []
    te = gz.get("theta_e", 0.0)
    gmax = max([p["gz"] for p in pts if p["heel"] >= te] or [None], key=lambda v: v or 0)
    verdict = {True: "pass", False: "FAIL", None: "-"}[r.get("passed")]

    def clean(v):                 # solver round-off on a symmetric case: 1e-15 deg
        return 0.0 if v is not None and abs(v) < 1e-9 else v
    return {"case": r["name"], "status": r["status"],
            "compartments": " ".join(r.get("flooded_spaces") or r["compartments"]),
            "flooded_volume": r.get("flooded_volume"), "draft": eq.get("draft"),
            "heel": clean(eq.get("heel")), "trim": clean(eq.get("trim")), "draft_ap": eq.get("draft_ap"),
            "draft_fp": eq.get("draft_fp"), "gm": r.get("gm"), "gz_max": gmax,
            "range": gz.get("range"), "s": (r.get("s_factor") or {}).get("s"),
            "stages": VERDICTS[r["stages_passed"]] if "stages_passed" in r else "-",
            "passed": verdict}


def _openings(args, cases_file, body):
    from ..damage.cases import Opening
    from .stability import _downflooding
    pts = [Opening(n, p) for n, p in _downflooding(args, body)]
    return list(cases_file.openings) + pts


def _solve_case(body, item):
    """One damage case (a pure function of the body and the case, for the batch runner)."""
    from ..damage.solve import solve
    loading, case, kw = item
    return solve(body, loading, case, **kw)


def _solves(cases, heels, args):
    """The equilibrium solves of ``damage`` (counted before any, as gz counts its heels):
    per case its equilibrium and the final curve's heels (the equilibrium heel added);
    added weight, each stage's equilibrium and, with --stage-gz, its curve's heels."""
    from ..damage.solve import HEELS
    n = len(HEELS if heels is None else heels)
    per = 1 + (n + 1)
    if args.method == "added-weight":
        per += args.stages * (1 + (n + 1 if args.stage_gz else 0))
    return cases * per, n


def cmd_damage(args):
    from ..damage.cases import read_cases
    from ..damage.solve import to_json
    from ..stability.equilibrium import solve_equilibrium
    from .common import resolve_loading

    from ..damage.stages import check_stages
    from ..errors import note
    check_rho(args.rho)
    if args.stages is None:
        args.stages = 5
    elif args.method != "added-weight":
        note(None, "--stages %s is for --method added-weight: ignored (the lost-buoyancy "
             "method solves the final stage only)" % args.stages)
    check_stages(args.stages)                      # before any work
    if args.loading is not None:
        if args.mass is not None or args.cog is not None:
            raise TrihydroError("--loading gives the mass and centre of gravity: leave out "
                                "--mass/--cog")
    elif (args.mass is None) != (args.cog is None):
        raise TrihydroError("damage: give both --mass and --cog (or --loading FILE)")
    cf = read_cases(args.cases)
    if args.case:
        want = set(args.case)
        missing = want - {c.name for c in cf.cases}
        if missing:
            raise TrihydroError("%s: no case named %s (cases: %s)" % (
                cf.source, ", ".join(sorted(missing)), ", ".join(c.name for c in cf.cases)))
        cf.cases = [c for c in cf.cases if c.name in want]
    if args.stage_gz and args.method != "added-weight":
        raise TrihydroError("--stage-gz needs --method added-weight")
    heels = None
    if args.heel is not None:
        heels = parse_heels(args.heel)
    body = load_model(args)
    solves, h = _solves(len(cf.cases), heels, args)
    # Before any solve, as gz: a curve of 9001 heels × 5 cases ran unchecked (G18).
    check_solves(solves, body, "damage: %d cases × (1 + %d heels + θe%s) (one equilibrium "
                 "solve each)" % (len(cf.cases), h, " + %d stages%s" % (
                     args.stages, " × (1 + %d heels + θe)" % h if args.stage_gz else "")
                     if args.method == "added-weight" else ""))
    for c in cf.cases:
        c.check(body)
    if args.loading is not None:
        loading = resolve_loading(args, body)
    elif args.mass is not None or args.cog is not None:
        from ..stability.loads import check_cog
        g = parse_vector(args.cog, 3, "--cog")
        # As --loading's and the intact commands' --cog: a COG in mm is refused.
        check_cog(body, g, "--cog", allow=getattr(args, "allow_outside_cog", False))
        loading = (args.mass, g)
    else:
        loading = None
    rules = None
    if args.criteria is not None:
        from ..damage.criteria import load_damage_criteria
        rules = load_damage_criteria(args.criteria)        # errors before any case runs
    openings = _openings(args, cf, body)
    from ..damage.solve import _Source
    src = _Source(body, loading, getattr(args, "fluids", None))
    from ..hydro.references import perpendiculars
    # The intact commands' rule for the draft marks; its note (waterline ends) said once.
    ap, fp, how = perpendiculars(body, args.ap, args.fp)
    intact = solve_equilibrium(body, src.load(body), rho=args.rho, ap=ap, fp=fp)
    kw = dict(criteria=rules, method=args.method, stages=args.stages, heels=heels,
              openings=openings, rho=args.rho, intact=intact, stage_gz=args.stage_gz,
              x_ap=args.ap, x_fp=args.fp, heeling=cf.heeling)
    out = sweep_map(args, _solve_case, body, [(src.loading, c, kw) for c in cf.cases],
                    desc="damage cases")
    js = {"model": body.source, "cases_file": cf.source, "rho": args.rho,
          "method": args.method, "criteria": args.criteria,
          "perpendiculars": {"ap": ap, "fp": fp, "lpp": fp - ap, "source": how},
          "intact": to_json(out[0]["intact"]) if out else None,
          "cases": [dict(to_json(r), intact=None) for r in out]}
    for c in js["cases"]:
        c.pop("intact", None)
    rows = [_case_row(r) for r in out]
    title = ("%s: damage stability, %s (%s); intact draft %.4f m, heel %.3f deg, trim "
             "%.3f deg, GM %.4f m; drafts at AP x = %.4g m, FP x = %.4g m (%s)"
             % (body.source, cf.source, args.method, intact.draft, intact.heel, intact.trim,
                intact.gmt, ap, fp, how))
    srows = [x for r in out for x in _stage_rows(r)]
    text = None
    if srows and args.format == "table":
        from ..io.output import format_table
        text = (format_table(rows, CASE_KEYS, CASE_UNITS, title=title) + "\n"
                + format_table(srows, STAGE_KEYS, STAGE_UNITS,
                               title="intermediate stages (added weight)%s" % (
                                   "; judged by %s" % rules["source"]
                                   if rules and rules.get("intermediate") else "")))
    render(args, rows, CASE_KEYS, CASE_UNITS, json_obj=js, title=title, table_text=text)
    if args.plot:
        from ..plots.damage import plot_damage
        write_plot(args, plot_damage(js["cases"], title="%s, %s" % (body.source, cf.source)))
    if args.check:
        if any(r["passed"] is False for r in out):
            return 1
        if any(r["passed"] is None for r in out):
            return 3
    return 0


def cmd_damage_cases(args):
    from ..damage.cases import cases_to_toml, generate
    import os

    from ..damage.model import check_compartments
    if args.extent is not None and args.adjacent is not None:
        raise TrihydroError("damage-cases: give one of --adjacent N and --extent L,B,H "
                            "(the extent box lists its own sets)")
    # -o FILE.toml / .json / .csv: the extension says the format (a --format that says
    # another is refused; the default, table, gives way).
    ext = os.path.splitext(args.output or "")[1].lower() if args.output != "-" else ""
    want = {".toml": "toml", ".json": "json", ".csv": "csv"}.get(ext)
    if want is not None and args.format not in ("table", want):
        raise TrihydroError("damage-cases: -o %s is a %s file but --format is %s: give one"
                            % (args.output, want.upper(), args.format))
    if want in ("json", "csv"):
        args.format = want
    body = load_model(args)
    check_compartments(body)
    extent = parse_vector(args.extent, 3, "--extent") if args.extent else None
    cases = generate(body, adjacent=1 if args.adjacent is None else args.adjacent,
                     side=args.side, extent=extent, limit=getattr(args, "max_points", None))
    if want == "toml":
        emit(args, cases_to_toml(cases))
        return 0
    rows = [{"case": c.name, "n": len(c.compartments), "compartments": " ".join(c.compartments)}
            for c in cases]
    render(args, rows, ("case", "n", "compartments"), {"case": "", "n": "", "compartments": ""},
           json_obj={"model": body.source, "cases": [c.as_dict() for c in cases]},
           title="%s: %d damage cases" % (body.source, len(cases)))
    return 0


def register(sub):
    p = sub.add_parser(
        "damage", help="damage stability: lost buoyancy, added-weight stages, residual criteria",
        description="Damage stability of each case of a cases file: the final stage by lost "
                    "buoyancy (constant displacement, MSC.1/Circ.1461 §6) on the exact mesh, "
                    "with free sinkage, heel and trim; GM, GZ and RM (and the added-weight "
                    "GZ and RM); optional added-weight intermediate stages; residual "
                    "criteria (marpol, ibc, igc, icll, solas90 or a file). See docs/damage.md.")
    add_model_arguments(p)
    p.add_argument("--cases", required=True, metavar="FILE",
                   help="damage cases file (.toml or .json)")
    p.add_argument("--case", action="append", default=[], metavar="NAME",
                   help="only this case (repeatable)")
    p.add_argument("--criteria", default=None, metavar="FILE|NAME",
                   help="residual criteria: a file, or marpol, ibc, igc, icll, solas90")
    p.add_argument("--method", choices=("lost-buoyancy", "added-weight"),
                   default="lost-buoyancy",
                   help="method of the headline equilibrium and GM (default lost-buoyancy; "
                        "added-weight adds the intermediate stages)")
    p.add_argument("--stages", type=int, default=None,
                   help="added weight: stages of equal floodwater increments (default 5, "
                        "at most 200)")
    p.add_argument("--stage-gz", action="store_true",
                   help="added weight: also each stage's GZ curve (fixed floodwater with its "
                        "free surface), on the final curve's heels")
    p.add_argument("--heel", default=None, metavar="LIST|START:STOP:STEP",
                   help="heels of the damaged GZ curve on the side the ship heels to (deg, "
                        ">= 0; default 0:60:2.5; the equilibrium heel is added)")
    p.add_argument("--mass", type=number, default=None, help="mass (t), without --loading")
    p.add_argument("--cog", default=None, metavar="X,Y,Z", help="centre of gravity (m)")
    p.add_argument("--downflooding", action="append", default=[], metavar="[NAME=]X,Y,Z",
                   help="an opening to progressive flooding (repeatable), besides the cases "
                        "file's [[opening]]s")
    p.add_argument("--downflooding-file", default=None, metavar="FILE",
                   help="openings from a .json, .toml or .csv file")
    p.add_argument("--check", action="store_true",
                   help="exit status 1 if a case fails, 3 if not all were judged")
    add_perpendicular_arguments(p)
    add_loading_arguments(p)
    add_rho_argument(p)
    add_parallel_arguments(p)
    add_output_arguments(p)
    p.set_defaults(func=cmd_damage)

    q = sub.add_parser(
        "damage-cases", help="generate damage cases: adjacent compartments or a swept extent",
        description="List every set of up to N adjacent compartments (sharing a face), or "
                    "the compartments an extent box (length, penetration, height) reaches "
                    "as it sweeps along the hull. -o FILE.toml writes a cases file.")
    add_model_arguments(q)
    q.add_argument("--adjacent", type=int, default=None, metavar="N",
                   help="largest number of adjacent compartments in a case (default 1; not "
                        "with --extent)")
    q.add_argument("--side", choices=("both", "port", "starboard"), default="both",
                   help="damage from this side (default both)")
    q.add_argument("--extent", default=None, metavar="L,B,H",
                   help="damage extent box: length, penetration from the side, height (m)")
    add_output_arguments(q, plot=False)
    q.set_defaults(func=cmd_damage_cases)
