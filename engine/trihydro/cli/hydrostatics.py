"""``trihydro hydrostatics``: the hydrostatic table at drafts, heel and trim, or at a plane."""
from __future__ import annotations

from ..errors import TrihydroError
from .args import add_model_arguments, add_output_arguments, add_perpendicular_arguments, \
    add_rho_argument, add_x_origin_argument, heel_angle, number, trim_angle
from .common import check_rho, origin_text, load_model, parse_numbers, parse_vector, \
    progress, render, write_plot
from ..io.output import format_table

HYDRO_TABLE_KEYS = ("draft", "heel", "trim", "displacement", "volume", "lcb", "tcb", "vcb",
                    "waterplane_area", "lcf", "tcf", "bmt", "bml", "kmt", "kml",
                    "wetted_area", "tpc", "mct", "lwl", "bwl", "midship_area",
                    "cb", "cm", "cp", "cwp")


def _vertical_note(args):
    """A note when the heel or trim makes the waterplane vertical: the plane through
    (x_ref, 0, T) then does not move with T, and every draft gives the same row."""
    from ..errors import note
    from ..geometry.plane import normal_from_angles
    k = normal_from_angles(args.heel, args.trim)
    if abs(k[2]) <= 1e-9:
        note(None, "hydrostatics: at heel %g deg and trim %g deg the waterplane is vertical "
             "(normal (%.4g, %.4g, %.4g)) and passes through (x_ref, 0, T), so %s has no "
             "effect on it (every draft gives the same plane); give the plane with "
             "--waterplane to place it elsewhere"
             % (args.heel, args.trim, k[0] + 0.0, k[1] + 0.0, round(k[2], 9) + 0.0,
                "--drafts" if args.drafts is not None else "--draft"))


def cmd_hydrostatics(args):
    from ..hydro.kernel import ROW_KEYS, UNITS, hydrostatics, upright_table
    from ..geometry.plane import Plane

    given = [x for x in (args.draft, args.drafts, args.waterplane) if x is not None]
    if len(given) != 1:
        raise TrihydroError("hydrostatics: give exactly one of --draft, --drafts or --waterplane")
    check_rho(args.rho)
    body = load_model(args)
    x_ref = args.x_ref
    if args.waterplane is not None:
        if args.heel or args.trim:
            raise TrihydroError("hydrostatics: --heel and --trim do not go with --waterplane "
                                "(the plane's normal gives the attitude)")
        results = [hydrostatics(body, plane=Plane.from_values(
            parse_vector(args.waterplane, 6, "--waterplane")), rho=args.rho, x_ref=x_ref)]
    else:
        drafts = (parse_numbers(args.drafts, "--drafts") if args.drafts is not None
                  else parse_numbers(args.draft, "--draft"))
        _vertical_note(args)
        if args.heel == 0 and args.trim == 0:
            # One vectorised pass over all drafts: no per-draft progress to show.
            results = upright_table(body, drafts, rho=args.rho, x_ref=x_ref)
        else:
            results = [hydrostatics(body, draft=d, heel=args.heel, trim=args.trim,
                                    rho=args.rho, x_ref=x_ref)
                       for d in progress(drafts, desc="drafts")]
    from ..hydro.references import MARK_KEYS, draft_marks, perpendiculars, shift_rows, x_origin
    ap, fp, how = perpendiculars(body, args.ap, args.fp, say=False)
    rows = [r.as_row() for r in results]
    for r, h in zip(rows, results):
        r.update(draft_marks(h.plane, ap, fp, float(h.lcf) if h.waterplane_area > 0 else None))
    if args.loops:
        for r, h in zip(rows, results):
            r["loops"] = [lp.tolist() for lp in h.loops()]
    # Coefficients per hull beside the overall ones, and the C_B the criteria take.
    from ..stability.coefficients import add_hull_coefficients
    add_hull_coefficients(body, rows, results, args.rho)
    # The hulls depend on the plane (a contact joins only under water): every row's.
    names = list(dict.fromkeys(x["name"] for r in rows for x in r["hulls"]))
    if args.plot:
        from ..plots.common import plot_hydrostatics
        write_plot(args, plot_hydrostatics(rows, title=body.source))
    # The CSV has one column per hull and coefficient ("cb:Main hull"); the JSON the list.
    shown = shift_rows(rows, x_origin(args.x_origin, ap, fp)["x"])
    for r in shown:
        for x in r["hulls"]:
            r.update({"%s:%s" % (k, x["name"]): x[k] for k in ("cb", "cm", "cp", "cwp")})
    per_hull_cols = tuple("%s:%s" % (k, n) for n in names for k in ("cb", "cm", "cp", "cwp")
                          if any(("%s:%s" % (k, n)) in r for r in shown))
    keys = HYDRO_TABLE_KEYS if args.format == "table" else (
        tuple(ROW_KEYS) + MARK_KEYS + ("cb_criteria", "cb_criteria_from") + per_hull_cols)
    units = dict(UNITS, **{k: "m" for k in MARK_KEYS})
    units.update({k: "-" for k in ("cb_criteria",) + per_hull_cols})
    units["cb_criteria_from"] = ""
    title = "%s: hydrostatics, rho = %g t/m3, x_ref = %.4g m" % (
        body.source, args.rho, results[0].x_ref)
    origin = x_origin(args.x_origin, ap, fp)
    if origin["name"] != "model":
        title += "; LCB, LCF %s" % origin_text(origin, how)
    if args.format == "csv":
        return _write_csv(args, shown, results, keys, units, origin, ap, fp)
    table = None
    if args.format == "table":
        table = format_table(shown, keys, units, title=title) + hull_table(rows)
    # Table and CSV show the positions from the chosen origin; the JSON keeps body axes.
    render(args, shown, keys, units, title=title, table_text=table,
           json_obj={"model": body.source, "rho": args.rho, "x_ref": results[0].x_ref,
                     "x_origin": origin,
                     "perpendiculars": {"ap": ap, "fp": fp, "lpp": fp - ap, "source": how},
                     "units": {k: units[k] for k in keys if k in units}, "rows": rows})


def _write_csv(args, shown, results, keys, units, origin, ap, fp):
    """The CSV: the rows' columns, their waterplane (px ... nz), and what `compare` needs
    to read it back exactly (:data:`~trihydro.io.theirs.generic.OWN_TAIL`): the body x of
    the origin of its LCB and LCF, its AP and FP, its reference station, its density."""
    from ..io.output import flatten_plane, format_csv
    from ..io.theirs.generic import OWN_PLANE, OWN_TAIL
    from .common import emit
    flat = [flatten_plane(dict(r, x_origin=origin["x"], x_ap=ap, x_fp=fp, x_ref=h.x_ref,
                               rho=args.rho)) for r, h in zip(shown, results)]
    plane = [k for k in OWN_PLANE if flat and k in flat[0]]
    emit(args, format_csv(flat, list(keys) + plane + list(OWN_TAIL), dict(units, **OWN_TAIL)))


HULL_UNITS = {"draft": "m", "hull": "", "volume": "m3", "lwl": "m", "bwl": "m",
              "depth": "m", "cb": "-", "cm": "-", "cp": "-", "cwp": "-"}


def hull_table(rows):
    """The coefficients per hull (only where two or more hulls are in the water), which
    C_B the criteria use, and the notes on the overall coefficients: text under the
    hydrostatic table."""
    multi = [r for r in rows if len(r.get("hulls") or ()) > 1]
    notes = []
    for r in rows:
        notes.extend(n for n in r.get("coefficient_notes") or () if n not in notes)
    if not multi and not notes:
        return ""
    text = ""
    if multi:
        lines = []
        for r in multi:
            for x in r["hulls"]:
                lines.append({"draft": r["draft"], "hull": x["name"], "volume": x["volume"],
                              "lwl": x["lwl"], "bwl": x["bwl"], "depth": x["draft"],
                              "cb": x["cb"], "cm": x["cm"], "cp": x["cp"], "cwp": x["cwp"]})
        text += "\n" + format_table(
            lines, tuple(HULL_UNITS), HULL_UNITS,
            title="coefficients per hull (each hull's own LWL, BWL and depth T below the "
                  "waterplane; Cm and Cp at its own mid-length; '-' under water)")
        used = sorted({r["cb_criteria_from"] for r in multi})
        text += "the criteria (weather criterion, X2) use the Cb of %s\n" % ", ".join(used)
    text += "".join("coefficients: %s\n" % n for n in notes)
    return text


def register(sub):
    p = sub.add_parser(
        "hydrostatics", help="hydrostatic table at drafts, heel and trim, or at a waterplane",
        description="Hydrostatics of the hull components, exact for the triangulation. "
                    "Draft is the height above z = 0 of the waterplane at (x_ref, 0); heel "
                    "> 0 is starboard down and trim > 0 bow down (degrees).")
    add_model_arguments(p)
    p.add_argument("--draft", default=None, metavar="T",
                   help="one draft, or a comma list (m)")
    p.add_argument("--drafts", default=None, metavar="START:STOP:STEP",
                   help="a range of drafts, STOP included (m), e.g. 0.8:7.0:0.1")
    p.add_argument("--heel", type=heel_angle, default=0.0, metavar="DEG", help="heel (deg)")
    p.add_argument("--trim", type=trim_angle, default=0.0, metavar="DEG", help="trim (deg)")
    p.add_argument("--waterplane", default=None, metavar="PX,PY,PZ,NX,NY,NZ",
                   help="the waterplane itself: a point and its upward normal in body axes")
    p.add_argument("--x-ref", type=number, default=None, metavar="X",
                   help="reference station of the draft (m); default the middle of the length")
    add_perpendicular_arguments(p)
    p.add_argument("--loops", action="store_true",
                   help="include the waterline loops (JSON output)")
    add_x_origin_argument(p)
    add_rho_argument(p)
    add_output_arguments(p)
    p.set_defaults(func=cmd_hydrostatics)
