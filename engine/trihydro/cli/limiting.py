"""``trihydro limiting-kg``: the maximum KG against displacement for a criteria set."""
from __future__ import annotations

from .args import (add_model_arguments, add_output_arguments, add_parallel_arguments,
                   add_perpendicular_arguments, add_rho_argument, add_x_origin_argument,
                   number)
from .common import (check_positive, check_rho, load_model, notes_text, parse_numbers,
                     render, sweep_map, write_plot)
from ..constants import DEFAULT_HEEL_TEXT
from ..errors import TrihydroError
from ..io.output import format_table

LKG_UNITS = {"displacement": "t", "trim": "deg", "kg": "m", "governing": "", "lcg": "m",
             "gm0": "m", "curves": ""}
LKG_KEYS = ("displacement", "trim", "kg", "governing", "lcg", "gm0", "curves")


def options_from_args(args, body):
    """LimitingKGOptions from the command's arguments (and the model's openings)."""
    from ..stability.limiting_kg import LimitingKGOptions
    from .stability import _downflooding
    check_rho(args.rho)
    check_tol(args.tol, "--tol")
    kg_min = kg_max = None
    if args.kg_range:
        v = parse_numbers(args.kg_range, "--kg-range")
        if len(v) != 2 or not v[1] > v[0]:
            raise TrihydroError("--kg-range %r: expected MIN,MAX with MAX > MIN (m)"
                                % args.kg_range)
        kg_min, kg_max = v
    heels = parse_numbers(args.heel, "--heel")
    if min(heels) < 0 or max(heels) > 180:
        raise TrihydroError("--heel: the limiting KG uses heels within [0, 180] deg")
    return LimitingKGOptions(rho=args.rho, heels=tuple(heels), weather=args.weather,
                             downflooding=tuple(_downflooding(args, body)),
                             deck_edge=None if args.no_deck_edge else "auto", tol=args.tol,
                             kg_min=kg_min, kg_max=kg_max)


def check_tol(tol, what):
    """A KG resolution: positive, and not below :data:`~.limiting_kg.MIN_TOL` (finer
    would never end: the bisection would chase round-off)."""
    from ..stability.limiting_kg import MIN_TOL
    check_positive(tol, what)
    if tol < MIN_TOL:
        raise TrihydroError("%s %g: below %g m, finer than any KG means"
                            % (what, tol, MIN_TOL))


def check_tol_range(tol, kg_min, kg_max):
    """--tol against the KG search range: not finer than the range is an error (any KG
    of it would do: --tol 100 on a 6 m hull gave 4.36 m for 4.5139), coarser than a
    hundredth of it a note (the governing criterion may not be the one at the limit)."""
    from ..errors import note
    width = kg_max - kg_min
    if not width > 0:
        return                                  # the search's own error says it
    if tol >= width:
        raise TrihydroError("--tol %g: not finer than the KG search range (%g to %g m, "
                            "%g m wide): the answer would be any KG of it; give --tol "
                            "well below %g m (default 0.001)" % (tol, kg_min, kg_max,
                                                                  width, width))
    if tol > 0.01 * width:
        note(None, "--tol %g m is coarser than a hundredth of the KG search range (%g to "
             "%g m): the limiting KG is good to %g m only, and the governing criterion "
             "may be another than at a finer --tol" % (tol, kg_min, kg_max, tol))


def row_notes(rows):
    """The notes of each row (the ends of the search range among them), as the log says
    them: a table on a terminal repeats none the run printed."""
    return ["limiting KG at %.6g t, trim %g deg: %s" % (r.displacement, r.trim, n)
            for r in rows for n in r.notes]


def _point(body, item):
    """One (displacement, trim) of the sweep: a pure function, for the batch runner."""
    from ..stability.limiting_kg import limiting_kg_point
    return limiting_kg_point(body, *item)


def cmd_limiting_kg(args):
    from ..stability.criteria import load_criteria
    from ..stability.limiting_kg import LimitingKGResult
    displacements = parse_numbers(args.displacements, "--displacements")
    trims = parse_numbers(args.trim, "--trim")
    if not displacements:
        raise TrihydroError("limiting-kg: --displacements gives no displacement")
    rules = load_criteria(args.criteria)
    body = load_model(args)
    opt = options_from_args(args, body)
    grid = [(d, t, rules, opt) for d in displacements for t in trims]
    from .common import check_solves
    from ..stability.limiting_kg import kg_search_range, max_curves
    # The most curves the KG search can make a point (whatever the verdicts), each of
    # its heels, and the upright solve of the point's centre of buoyancy.
    kg_min, kg_max = kg_search_range(body, opt)
    check_tol_range(opt.tol, kg_min, kg_max)
    curves = max_curves(kg_min, kg_max, opt.tol)
    check_solves(len(grid) * (curves * len(opt.heels) + 1), body,
                 "limiting-kg: %d displacements × %d trims × (up to %d GZ curves × %d heels "
                 "+ 1 upright; the curves of the KG search from %g to %g m to --tol %g)"
                 % (len(displacements), len(trims), curves, len(opt.heels), kg_min, kg_max,
                    opt.tol))
    from .batch import check_workers
    check_workers(args.workers)
    rows = sweep_map(args, _point, body, grid, desc="limiting KG")
    result = LimitingKGResult(rows=rows, criteria=rules.source, options=opt)
    table = [r.as_dict() for r in rows]
    for r in table:
        r["governing"] = r["governing"] or "-"
    title = ("%s: limiting KG (free trim, TCG 0) for %s, rho = %g t/m3, KG to %g m"
             % (body.source, rules.source, args.rho, args.tol))
    # Table and CSV give LCG from the chosen origin; the JSON keeps body axes.
    from ..hydro.references import shift_rows
    from .common import origin_from_args, origin_text
    origin, how = origin_from_args(args, body)
    if origin["name"] != "model":
        title += "; LCG %s" % origin_text(origin, how)
    table = shift_rows(table, origin["x"])
    text = format_table(table, LKG_KEYS, LKG_UNITS, title=title)
    skipped = sorted({i for r in rows for i in r.not_evaluated})
    if skipped:
        text += ("not evaluated (not in the verdict): %s\n" % ", ".join(skipped))
    text += notes_text(row_notes(rows))
    obj = dict(result.as_dict(), model=body.source, x_origin=origin,
               units={k: v for k, v in LKG_UNITS.items() if v})
    if args.plot:
        from ..plots.limiting import plot_limiting_kg
        write_plot(args, plot_limiting_kg(result, title=body.source))
    render(args, shift_rows([r.as_dict() for r in rows], origin["x"]), LKG_KEYS, LKG_UNITS,
           json_obj=obj, table_text=text)


def register(sub):
    p = sub.add_parser(
        "limiting-kg", help="limiting KG (maximum VCG) against displacement for a criteria set",
        description="For each displacement (and trim), the largest KG at which every "
                    "criterion of the set passes: bisection on KG over the verdict of the "
                    "full free-trim GZ curve, with the governing criterion named. G lies "
                    "on the vertical through the upright centre of buoyancy (TCG 0), so "
                    "the condition floats at the given trim.")
    add_model_arguments(p)
    p.add_argument("--displacements", required=True, metavar="T1,T2,...|START:STOP:STEP",
                   help="displacements (t): a comma list or a range, STOP included")
    p.add_argument("--trim", default="0", metavar="DEG[,DEG...]",
                   help="trims of the upright condition (deg, > 0 bow down; default 0)")
    p.add_argument("--criteria", default=None, metavar="FILE",
                   help="criteria file (.toml or .json); default the bundled 2008 IS Code")
    p.add_argument("--weather", default=None, metavar="FILE",
                   help="weather-criterion inputs: the ship's (wind, bilge, roll); each "
                        "trial's displacement, KG, GM, draught, C_B, L_wl and B come from its "
                        "hydrostatics, so a [ship] value of one condition is an error "
                        "(without it the weather checks are left out of the verdict)")
    p.add_argument("--heel", default=DEFAULT_HEEL_TEXT, metavar="START:STOP:STEP",
                   help="heels of each GZ curve (deg; default %s)" % DEFAULT_HEEL_TEXT)
    p.add_argument("--tol", type=number, default=1e-3, metavar="M",
                   help="KG resolution (m; default 0.001)")
    p.add_argument("--kg-range", default=None, metavar="MIN,MAX",
                   help="search range of KG (m; default the baseline to the top of the hulls)")
    p.add_argument("--downflooding", action="append", default=[], metavar="[NAME=]X,Y,Z",
                   help="a downflooding point (repeatable)")
    p.add_argument("--downflooding-file", default=None, metavar="FILE",
                   help="downflooding points from a .json, .toml or .csv file")
    p.add_argument("--no-deck-edge", action="store_true",
                   help="do not look for deck-edge immersion")
    add_perpendicular_arguments(p)
    add_x_origin_argument(p)
    add_rho_argument(p)
    add_parallel_arguments(p)
    add_output_arguments(p)
    p.set_defaults(func=cmd_limiting_kg)
