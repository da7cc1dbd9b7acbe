"""Stability commands: ``equilibrium``, ``gz``, ``kn`` and ``criteria``.

The load of ``equilibrium``, ``gz`` and ``criteria`` is ``--loading FILE`` or ``--mass`` and
``--cog`` (:func:`trihydro.cli.common.load_from_args`). ``kn`` takes no load (cross
curves put G on the baseline): with ``--loading`` its displacement and LCG come from the
loading condition.
"""
from __future__ import annotations

import math
import sys

from ..constants import DEFAULT_HEEL_TEXT
from ..errors import TrihydroError
from ..io.output import format_table
from .args import (add_loading_arguments, add_mass_arguments, add_model_arguments,
                   add_output_arguments, add_perpendicular_arguments, add_rho_argument,
                   add_x_origin_argument, heel_angle, number, trim_angle)
from .common import (check_load_args, check_loading_options, check_rho, check_solves,
                     fmt as _fmt,
                     origin_from_args, origin_text, load_from_args, load_model, parse_heels,
                     notes_text as _notes_text, parse_numbers, parse_vector, progress, render,
                     resolve_loading, write_plot)


def _progress(desc):
    return lambda total: progress(None, total=total, desc=desc)


# ---------------------------------------------------------------------------------------
# equilibrium

EQ_UNITS = {"draft": "m", "heel": "deg", "trim": "deg", "draft_ap": "m", "draft_fp": "m",
            "draft_mid": "m", "draft_lcf": "m", "trim_by_stern_m": "m",
            "displacement": "t", "volume": "m3",
            "lcb": "m", "tcb": "m", "vcb": "m", "lcg": "m", "tcg": "m", "vcg": "m",
            "gmt": "m", "gml": "m", "residual_force": "-", "residual_moment": "m",
            "iterations": ""}
EQ_KEYS = tuple(EQ_UNITS)


def cmd_equilibrium(args):
    from ..stability.equilibrium import solve_equilibrium
    check_rho(args.rho)
    check_load_args(args)
    body = load_model(args)
    load = load_from_args(args, body)
    _say_perpendiculars(args, body)
    res = solve_equilibrium(body, load, rho=args.rho, heel0=args.heel0, trim0=args.trim0,
                            x_ref=args.x_ref, ap=args.ap, fp=args.fp)
    free = res.gmt_free_trim
    if abs(res.heel) > 1e-3 and not res.capsized and abs(free - res.gmt) > 1e-3 * abs(res.gmt):
        # At a list (I_xy/V not 0) GM with the trim held is not the free-trim curve's slope.
        from ..errors import note
        note(res.notes, "GMt = %.4f m at the list is the stiffness with the trim held; with "
             "the trim free to follow (the slope of the free-trim GZ curve there, the GM0 "
             "of criteria and gz) it is %.4f m" % (res.gmt, free))
    from ..hydro.references import shift_rows, x_origin
    pp = res.perpendiculars
    origin = x_origin(args.x_origin, pp["ap"], pp["fp"])
    # Table and CSV show LCB, LCG from the chosen origin; the JSON keeps body axes.
    row = shift_rows([res.as_row()], origin["x"])[0]
    obj = dict(res.as_dict(), model=body.source, x_origin=origin)
    title = "%s: free-floating equilibrium, rho = %g t/m3, x_ref = %.4g m" % (
        body.source, args.rho, res.x_ref)
    if origin["name"] != "model":
        title += "; LCB, LCG %s" % origin_text(origin)
    text = format_table([row], EQ_KEYS, EQ_UNITS, title=title)
    import re
    # Never a negative zero in print.
    text += re.sub(r"-(0\.0+)(?=[,)])", r"\1",
                   "waterplane: point (%.6f, %.6f, %.6f), normal (%.9f, %.9f, %.9f)\n" % (
                       tuple(res.plane.point) + tuple(res.plane.normal)))
    text += "stable: %s%s\n" % ("yes" if res.stable else "no", (
        " (capsized: upside down or on end, heel %.2f deg, trim %.2f deg; see the notes)"
        % (res.heel, res.trim)) if res.capsized else "")
    text += "perpendiculars: AP x = %.4f m, FP x = %.4f m, Lpp = %.4f m (%s)\n" % (
        pp["ap"], pp["fp"], pp["lpp"], pp["source"])
    from ..stability.equilibrium import equilibria_items
    found = equilibria_items(res.equilibria)
    if len(found) > 1:
        text += "equilibria on the heel range: %s\n" % "; ".join(found)
    text += _notes_text(res.notes)
    if args.plot:
        from ..plots.stability import plot_equilibrium
        write_plot(args, plot_equilibrium(body, res, title=body.source))
    render(args, [row], EQ_KEYS, EQ_UNITS, json_obj=obj, table_text=text)


# ---------------------------------------------------------------------------------------
# gz

GZ_UNITS = {"heel": "deg", "gz": "m", "kn": "m", "trim": "deg", "draft": "m",
            "displacement": "t", "lcb": "m", "tcb": "m", "vcb": "m", "dynamic": "m.rad",
            "deck_edge": "", "downflooding": "", "residual_force": "-",
            "residual_moment": "m", "draft_ap": "m", "draft_fp": "m", "draft_mid": "m",
            "draft_lcf": "m", "trim_by_stern_m": "m"}
GZ_TABLE_KEYS = ("heel", "gz", "kn", "trim", "draft", "draft_ap", "draft_fp", "displacement",
                 "dynamic", "deck_edge", "downflooding")
GZ_CSV_KEYS = ("heel", "gz", "kn", "trim", "draft", "draft_ap", "draft_fp", "draft_mid",
               "draft_lcf", "trim_by_stern_m", "displacement", "lcb", "tcb", "vcb",
               "dynamic", "deck_edge", "downflooding", "residual_force", "residual_moment")


def add_gz_arguments(p, default_heel):
    p.add_argument("--heel", default=default_heel, metavar="DEG|LIST|START:STOP:STEP",
                   help="heel angles (deg): one, a comma list, or a range with STOP "
                        "included, within [-180, 180] (default %s)" % default_heel)
    p.add_argument("--fixed-trim", nargs="?", const="equilibrium", default=None,
                   metavar="DEG",
                   help="hold the trim fixed: at the free-floating equilibrium trim, or at "
                        "DEG (default: free trim, the trimming moment vanishes)")
    p.add_argument("--downflooding", action="append", default=[], metavar="[NAME=]X,Y,Z",
                   help="a downflooding point (repeatable); theta_f is the first heel at "
                        "which one goes under water")
    p.add_argument("--downflooding-file", default=None, metavar="FILE",
                   help="downflooding points from a .json, .toml or .csv file "
                        "(name,x,y,z rows; see docs/stability.md)")
    p.add_argument("--deck-edge-file", default=None, metavar="FILE",
                   help="deck-edge points (same formats) instead of the automatic deck edge")
    p.add_argument("--no-deck-edge", action="store_true",
                   help="do not look for deck-edge immersion")
    p.add_argument("--x-ref", type=number, default=None, metavar="X",
                   help="station of the reported drafts (m); default the middle of the length")
    add_perpendicular_arguments(p)
    p.add_argument("--areas-from", choices=("equilibrium", "zero"), default="equilibrium",
                   help="a listed body (GZ(0) != 0, or an angle of loll): measure the areas "
                        "from its equilibrium heel (default) or from 0 deg")


def _say_perpendiculars(args, body):
    """The note, once, when AP and FP are taken at the ends of the waterline."""
    from ..hydro.references import perpendiculars
    perpendiculars(body, getattr(args, "ap", None), getattr(args, "fp", None))


def _downflooding(args, body):
    """The model's downflooding points (``body.meta["downflooding"]``: a .3dm's
    ``Downflooding`` layer), then ``--downflooding`` and ``--downflooding-file``: the one
    rule of every command that takes openings."""
    import numpy as np          # in the commands, not at the top: --help stays numpy-free
    from ..stability.openings import model_downflooding, read_points
    pts = model_downflooding(body)
    where = ["the model (%s)" % (body.source or "its downflooding points")] * len(pts)
    for i, text in enumerate(args.downflooding, 1):
        name, _, coords = text.rpartition("=")
        pts.append((name.strip() or "DF%d" % i,
                    np.array(parse_vector(coords, 3, "--downflooding"))))
        where.append("--downflooding %s" % text)
    if args.downflooding_file:
        got = read_points(args.downflooding_file)
        pts.extend(got)
        where.extend(["--downflooding-file %s" % args.downflooding_file] * len(got))
    names = [n for n, _ in pts]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        # Each name with the places that give it (the model, the option, the file).
        places = "; ".join('"%s" in %s' % (n, " and ".join(
            dict.fromkeys(w for m, w in zip(names, where) if m == n))) for n in dup)
        raise TrihydroError("downflooding points: duplicate names %s (%s)"
                            % (", ".join(dup), places))
    return pts


def _fixed_trim(args):
    v = args.fixed_trim
    if v is None or v == "equilibrium":
        return v
    try:
        return float(v)
    except ValueError:
        raise TrihydroError("--fixed-trim %r: expected a trim in degrees (or nothing, for "
                            "the equilibrium trim)" % v)


def _deck_edge(args):
    import numpy as np
    if args.no_deck_edge:
        return None
    if args.deck_edge_file:
        from ..stability.openings import read_points
        return np.array([p for _, p in read_points(args.deck_edge_file)])
    return "auto"


def _run_gz(args, body, load, heels):
    from ..stability.gz import gz_curve
    _say_perpendiculars(args, body)
    return gz_curve(body, load, heels, rho=args.rho, fixed_trim=_fixed_trim(args),
                    downflooding=_downflooding(args, body), deck_edge=_deck_edge(args),
                    x_ref=args.x_ref, progress=_progress("heels") if len(heels) > 5 else None,
                    areas_from=args.areas_from, to_list_side=True, ap=args.ap, fp=args.fp,
                    open_edges="end")


SUMMARY_LINES = (
    ("list_angle", "equilibrium heel (list)", "deg"),
    ("gm0", "GM at the equilibrium heel", "m"), ("gm_upright", "GM upright (0 deg)", "m"),
    ("gm0_slope", "slope of GZ there", "m/rad"),
    ("gz_max", "GZ max", "m"), ("theta_max", "angle of GZ max", "deg"),
    ("theta_v", "angle of vanishing stability", "deg"),
    ("area_30", "area to 30 deg", "m.rad"), ("area_40", "area to 40 deg", "m.rad"),
    ("area_theta_f", "area to theta_f", "m.rad"),
    ("area_40_theta_f", "area to min(40 deg, theta_f)", "m.rad"),
    ("theta_f", "downflooding angle theta_f", "deg"),
    ("theta_d", "deck-edge immersion angle", "deg"),
    ("displacement", "displacement", "t"), ("lcg", "LCG", "m"), ("kg", "KG", "m"),
    ("trim_0", "trim at 0 deg", "deg"),
)


def _summary_text(summary, origin=None):
    """The summary lines; LCG from ``origin`` (an ``x_origin`` record; default the model
    origin)."""
    lines = []
    x0 = origin["x"] if origin else 0.0
    cog = summary.get("cog")
    summary = dict(summary, lcg=(cog[0] - x0) if cog else None)
    for key, label, unit in SUMMARY_LINES:
        v = summary.get(key)
        s = _fmt(v) if not isinstance(v, str) else v
        if key == "theta_f" and summary.get("theta_f_point"):
            s += " (%s)" % summary["theta_f_point"]
        if key == "lcg" and origin and origin["name"] != "model":
            label = "LCG from %s" % {"ap": "the AP", "amidships": "amidships"}[origin["name"]]
        if key == "list_angle" and summary.get("list_side"):
            s += " (%s%s)" % (summary["list_side"], ", loll" if summary.get("loll") else "")
        lines.append("  %-32s %12s %s" % (label, s, unit if v is not None else ""))
    other = summary.get("theta_f_other_side")
    if other:
        lines.append("  %-32s %12s deg (%s)" % ("opening under, other side", _fmt(
            other["angle"]), other["point"]))
    if summary.get("list_side"):
        lines.append("  %-32s %s" % ("areas from", "the equilibrium heel" if summary.get(
            "areas_from") == "equilibrium" else "0 deg"))
        if summary["list_side"] == "port":
            lines.append("  %-32s %s" % ("angles", "heels to port, as magnitudes"))
    lines.append("  %-32s %s" % ("trim", summary.get("trim_mode")))
    return "summary:\n" + "\n".join(lines) + "\n"


def cmd_gz(args):
    check_rho(args.rho)
    heels = parse_heels(args.heel)
    _fixed_trim(args)                      # before any work, as the other options
    check_load_args(args)
    body = load_model(args)
    check_solves(len(heels), body, "gz: %d heels (one equilibrium solve each)" % len(heels))
    load = load_from_args(args, body)
    res = _run_gz(args, body, load, heels)
    from ..hydro.references import shift_rows, x_origin
    pp = res.summary["perpendiculars"]
    origin = x_origin(args.x_origin, pp["ap"], pp["fp"])
    # The CSV shows LCB from the chosen origin; the JSON keeps body axes.
    rows = shift_rows(res.rows(), origin["x"])
    title = "%s: GZ curve, rho = %g t/m3, trim %s" % (body.source, args.rho, res.trim_mode)
    if origin["name"] != "model":
        title += "; x positions %s" % origin_text(origin)
    text = format_table(rows, GZ_TABLE_KEYS, GZ_UNITS, title=title)
    text += _summary_text(res.summary, origin) + _notes_text(res.notes)
    obj = dict(res.as_dict(), model=body.source, x_origin=origin)
    if args.plot:
        from ..plots.stability import plot_gz
        write_plot(args, plot_gz(res, title=body.source))
    render(args, rows, GZ_CSV_KEYS, GZ_UNITS, json_obj=obj, table_text=text)


# ---------------------------------------------------------------------------------------
# kn

def _kn_loading(args):
    """``kn --loading FILE``: the cross curves at the loading's displacement and LCG."""
    check_loading_options(args)
    if getattr(args, "loading", None) is None:
        return
    if getattr(args, "mass", None) is not None or getattr(args, "masses", None) is not None:
        raise TrihydroError("kn: --loading gives the displacement: leave out --mass/--masses")
    body = load_model(args)
    loading = resolve_loading(args, body)
    args.mass = repr(loading.mass)
    if getattr(args, "lcg", None) is None:
        args.lcg = float(loading.cog[0])
    print("trihydro: %s: KN at %.6g t, LCG %.4f m (G on the baseline: the fluids do not "
          "enter); GZ = KN - KG_v sin(heel) with KG %.4f m, GG_v %.4f m, KG_v %.4f m"
          % (loading.condition.source, loading.mass, args.lcg, loading.kg, loading.ggv,
             loading.kg_v), file=sys.stderr)


def _check_lcg(body, lcg, allow):
    """``--lcg`` by the rule of ``--cog`` (:func:`trihydro.stability.loads.check_cog`):
    beyond the model's x extent grown by its largest dimension is an error (a note with
    ``--allow-outside-cog``)."""
    import numpy as np
    from ..errors import note
    v = np.asarray(body.vertices, dtype=float)
    lo, hi = v.min(axis=0), v.max(axis=0)
    size = float((hi - lo).max())
    off = max(lo[0] - lcg, lcg - hi[0])
    if off <= size:
        return
    msg = ("--lcg %.6g m lies %.4g m outside the model's length (x %.4g..%.4g m), more "
           "than the model's size (%.4g m)" % (lcg, off, lo[0], hi[0], size))
    if off > 100.0 * size and lo[0] - size <= lcg / 1000.0 <= hi[0] + size:
        msg += ": is it in mm? (in metres it would be %.6g)" % (lcg / 1000.0)
    if allow:
        note(None, msg)
        return
    raise TrihydroError(msg + "; pass --allow-outside-cog if it is meant")


def cmd_kn(args):
    from ..stability.kn import kn_curves
    _kn_loading(args)
    check_rho(args.rho)
    if (args.mass is None) == (args.masses is None):
        raise TrihydroError("kn: give exactly one of --mass T1,T2,... and --masses "
                            "START:STOP:STEP")
    masses = (parse_numbers(args.mass, "--mass") if args.mass is not None
              else parse_numbers(args.masses, "--masses"))
    heels = parse_heels(args.heel)
    from ..limits import check_count
    from .common import LIMITS
    # One solve per mass and heel: the budget is on the product, not on each list.
    check_count(len(masses) * len(heels), "kn: %d masses × %d heels (one solve each)"
                % (len(masses), len(heels)), LIMITS.get("points"))
    body = load_model(args)
    check_solves(len(masses) * len(heels), body, "kn: %d masses × %d heels (one solve each)"
                 % (len(masses), len(heels)))
    if args.lcg is not None:
        _check_lcg(body, args.lcg, getattr(args, "allow_outside_cog", False))
    res = kn_curves(body, masses, heels, rho=args.rho, lcg=args.lcg, x_ref=args.x_ref,
                    progress=_progress("masses") if len(masses) > 1 else None,
                    open_edges="end")
    units = {"displacement": "t", "lcg": "m"}
    wide, keys = [], ["displacement", "lcg"]
    for j, h in enumerate(res.heels):
        k = "kn_%g" % h
        keys.append(k)
        units[k] = "m"
    for i, m in enumerate(res.masses):
        r = {"displacement": float(m), "lcg": float(res.lcg[i])}
        for j, h in enumerate(res.heels):
            v = float(res.kn[i, j])
            r["kn_%g" % h] = v if math.isfinite(v) else None    # past an open boat's rim
        wide.append(r)
    long_rows = []
    for i, m in enumerate(res.masses):
        for p in res.points[i]:
            long_rows.append({"displacement": float(m), "lcg": float(res.lcg[i]),
                              "heel": p.heel, "kn": p.kn, "trim": p.trim, "draft": p.draft,
                              "waterplane": p.plane.as_dict()})
    lunits = {"displacement": "t", "lcg": "m", "heel": "deg", "kn": "m", "trim": "deg",
              "draft": "m"}
    title = ("%s: KN cross curves (G on the baseline at x = lcg, free trim), rho = %g t/m3"
             % (body.source, args.rho))
    # Table and CSV show LCG from the chosen origin; the JSON keeps body axes.
    from ..hydro.references import shift_rows
    origin, how = origin_from_args(args, body)
    if origin["name"] != "model":
        title += "; LCG %s" % origin_text(origin, how)
    wide, long_rows = shift_rows(wide, origin["x"]), shift_rows(long_rows, origin["x"])
    text = format_table(wide, keys, units, title=title) + _notes_text(res.notes)
    if args.plot:
        from ..plots.stability import plot_kn
        write_plot(args, plot_kn(res, title=body.source))
    render(args, long_rows, ("displacement", "lcg", "heel", "kn", "trim", "draft"), lunits,
           json_obj=dict(res.as_dict(), model=body.source, x_origin=origin), table_text=text)


# ---------------------------------------------------------------------------------------
# criteria

CRIT_KEYS = ("id", "description", "required", "actual", "unit", "margin", "verdict")


def _verdict(passed):
    return {True: "pass", False: "FAIL", None: "n/a"}[passed]


def weather_defaults(body, res, rho):
    """Ship data for the weather criterion from the condition (see
    :func:`trihydro.stability.windage.condition_weather`)."""
    from ..stability.windage import condition_weather
    return condition_weather(body, res, rho, windage=False)["defaults"]


def cmd_criteria(args):
    from ..stability.criteria import load_criteria, results_to_rows
    from ..stability.windage import condition_criteria
    check_rho(args.rho)
    heels = parse_heels(args.heel)
    rules = load_criteria(args.criteria)
    _fixed_trim(args)
    check_load_args(args)
    body = load_model(args)
    # The weather criterion may add as many heels again, on the windward side.
    check_solves(len(heels) * (2 if args.weather else 1), body, "criteria: %d heels (one "
                 "equilibrium solve each%s)" % (len(heels), ", twice with --weather"
                                                if args.weather else ""))
    load = load_from_args(args, body)
    res = _run_gz(args, body, load, heels)
    # The weather criterion rolls back to windward, the other side of the list: the
    # booklet judges each condition through the same function.
    res, results, cond, wnotes = condition_criteria(
        body, res, lambda hs: _run_gz(args, body, load, hs), heels, rules, args.rho,
        weather=args.weather or None, lever=args.windage_lever, bilge=args.bilge,
        bilge_keel_area=args.bilge_keel_area, areas_from=args.areas_from,
        heels_from="--heel")
    notes = list(res.notes) + wnotes
    wd = cond["defaults"] if cond else weather_defaults(body, res, args.rho)
    rows = results_to_rows(results)
    for r, cr in zip(rows, results):
        r["verdict"] = _verdict(r["passed"])
        r["notes"] = list(cr.notes)
    overall = results.passed
    units = {}
    title = "%s: intact stability criteria (%s), rho = %g t/m3" % (
        body.source, rules.source, args.rho)
    text = format_table(rows, CRIT_KEYS, units, title=title)
    text += "overall: %s\n" % {True: "PASS", False: "FAIL",
                               None: "INCOMPLETE (some checks not evaluated)"}[overall]
    from ..hydro.references import x_origin
    pp = res.summary["perpendiculars"]
    origin = x_origin(args.x_origin, pp["ap"], pp["fp"])
    if origin["name"] != "model":
        text += "x positions %s\n" % origin_text(origin, pp["source"])
    text += _summary_text(res.summary, origin)
    for r in rows:
        for n in r["notes"]:
            notes.append("%s: %s" % (r["id"], n))
    text += _notes_text(notes)
    if cond is not None:
        wd = dict(wd, per_hull=cond["hulls"],
                  block_coefficient_from=cond["block_coefficient_from"])
    obj = {"model": body.source, "criteria": rules.source, "passed": overall,
           "results": rows, "summary": res.summary, "load": res.load,
           "weather": results.weather.as_dict() if results.weather is not None else None,
           "weather_defaults": wd, "notes": notes, "x_origin": origin,
           "curve": {"heel": [p.heel for p in res.curve_points],
                     "gz": [p.gz for p in res.curve_points]}}
    if args.plot:
        from ..plots.stability import plot_gz
        write_plot(args, plot_gz(res, criteria=results, title=body.source))
    render(args, rows, ("id", "description", "reference", "required", "actual", "unit",
                        "margin", "verdict"), units, json_obj=obj, table_text=text)
    if args.check and overall is not True:
        return 1 if overall is False else 3      # for batch jobs: fail, or not all evaluated
    return 0


# ---------------------------------------------------------------------------------------

def register(sub):
    p = sub.add_parser(
        "equilibrium", help="free-floating equilibrium (sinkage, heel and trim) for a load",
        description="Solve draft, heel and trim together so that rho*V = mass and B lies "
                    "on the vertical through G. Heel > 0 is starboard down, trim > 0 bow "
                    "down (deg).")
    add_model_arguments(p)
    add_mass_arguments(p)
    add_perpendicular_arguments(p)
    p.add_argument("--heel0", type=heel_angle, default=None, metavar="DEG",
                   help="starting heel (deg; default upright)")
    p.add_argument("--trim0", type=trim_angle, default=None, metavar="DEG",
                   help="starting trim (deg; default level)")
    p.add_argument("--x-ref", type=number, default=None, metavar="X",
                   help="station of the reported draft (m); default the middle of the length")
    add_x_origin_argument(p)
    add_rho_argument(p)
    add_output_arguments(p)
    add_loading_arguments(p)
    p.set_defaults(func=cmd_equilibrium)

    p = sub.add_parser(
        "gz", help="righting-lever (GZ) curve, free or fixed trim",
        description="GZ at each heel: sinkage and trim solved so that rho*V = mass and the "
                    "trimming moment vanishes (or trim fixed). GZ is signed in body axes: > 0 "
                    "turns the body towards port, righting at a starboard heel (> 0) and "
                    "heeling further at a port one; "
                    "KN = GZ + KG sin(heel) - TCG cos(heel).")
    add_model_arguments(p)
    add_mass_arguments(p)
    add_gz_arguments(p, "0:90:2.5")
    add_x_origin_argument(p)
    add_rho_argument(p)
    add_output_arguments(p)
    add_loading_arguments(p)
    p.set_defaults(func=cmd_gz)

    p = sub.add_parser(
        "kn", help="KN cross curves over displacements and heels",
        description="KN = GZ with G on the baseline at x = LCG (default: the LCB of the "
                    "upright, level floating condition at each mass), free trim.")
    add_model_arguments(p)
    p.add_argument("--mass", default=None, metavar="T1,T2,...",
                   help="displacements (t), a comma list")
    p.add_argument("--masses", default=None, metavar="START:STOP:STEP",
                   help="a range of displacements (t), STOP included")
    p.add_argument("--heel", default="0:90:5", metavar="DEG|LIST|START:STOP:STEP",
                   help="heel angles (deg) (default 0:90:5)")
    p.add_argument("--lcg", type=number, default=None, metavar="X",
                   help="x of G for every displacement (m); default the upright LCB")
    p.add_argument("--x-ref", type=number, default=None, metavar="X",
                   help="station of the reported drafts (m)")
    add_perpendicular_arguments(p)
    add_x_origin_argument(p)
    add_rho_argument(p)
    add_output_arguments(p)
    add_loading_arguments(p)
    p.set_defaults(func=cmd_kn)

    p = sub.add_parser(
        "criteria", help="intact-stability criteria (2008 IS Code by default) for a load",
        description="Computes the GZ curve, theta_f, the deck-edge immersion angle and GM0, "
                    "then evaluates a criteria file (default: the bundled 2008 IS Code, "
                    "Part A, 2.2 and 2.3; see docs/criteria.md).")
    add_model_arguments(p)
    add_mass_arguments(p)
    p.add_argument("--criteria", default=None, metavar="FILE",
                   help="criteria file (.toml or .json); default the bundled 2008 IS Code")
    p.add_argument("--weather", nargs="?", const="model", default=None, metavar="FILE",
                   help="evaluate the weather criterion (IS Code 2.3). Alone: every input "
                        "from the condition and the model (windage area A and lever Z from "
                        "the hull above water and the 'windage' components). With a .toml/"
                        ".json FILE: its values override (each listed; > 1 %% off the "
                        "condition is a warning), and A and Z come from the model where it "
                        "has none. Without --weather the weather checks are not evaluated")
    p.add_argument("--windage-lever", choices=("centroid", "half_draught"), default="centroid",
                   help="Z to the centre of the underwater lateral area (default) or to half "
                        "the draught")
    p.add_argument("--bilge", choices=("round", "sharp"), default=None,
                   help="bilge type for the roll factor k (sharp: k = 0.7; default round)")
    p.add_argument("--bilge-keel-area", type=number, default=None, metavar="M2",
                   help="total bilge-keel (and bar-keel) area A_k for k (m2; default 0)")
    p.add_argument("--check", action="store_true",
                   help="exit with status 1 when a criterion fails, 3 when some could not be "
                        "evaluated (default: 0 whatever the verdict)")
    add_gz_arguments(p, DEFAULT_HEEL_TEXT)
    add_x_origin_argument(p)
    add_rho_argument(p)
    add_output_arguments(p)
    add_loading_arguments(p)
    p.set_defaults(func=cmd_criteria)
