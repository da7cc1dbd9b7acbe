"""``trihydro compare`` (another program's results against ours) and ``trihydro export``
(ours in their layouts)."""
from __future__ import annotations

import os
import sys

from .args import (add_loading_arguments, add_mass_arguments, add_model_arguments,
                   add_output_arguments, add_rho_argument, heel_angle, number, trim_angle)
from .common import (check_load_args, check_outputs, check_rho, emit, load_from_args,
                     load_model, parse_numbers, render)
from ..errors import TrihydroError
from ..io.output import format_table

ROW_KEYS = ("attitude", "theirs", "ours", "diff", "band", "ratio", "verdict")
SUMMARY_KEYS = ("quantity", "n", "tolerance", "worst_ratio", "worst_at", "out_of_band",
                "verdict")


def _verdict(p):
    return {True: "pass", False: "OUT OF BAND", None: "not judged"}[p]


def comparison_text(cmp):
    """The per-quantity tables and the summary, as text."""
    from ..io.theirs.common import QUANTITIES
    out = []
    for f in cmp.files:
        out.append("%s: %s (%s layout), %d record(s)" % (
            f.source, f.program, "verified" if f.verified else "assumed", len(f.records)))
        if f.unmapped:
            out.append("  not mapped (not compared): " + "; ".join(f.unmapped))
    out.append("")
    for q in cmp.quantities():
        rows = [r for r in cmp.rows if r.quantity == q]
        tol = cmp.tolerances.get(q)
        title = "%s (%s): tolerance %s%s" % (
            q, QUANTITIES[q][1], tol.text() if tol else "none (not judged)",
            " [%s]" % tol.source if tol else "")
        table = [dict(r.as_dict(), verdict=_verdict(r.passed)) for r in rows]
        out.append(format_table(table, ROW_KEYS, {}, title=title).rstrip("\n"))
        out.append("")
    summ = [dict(s, verdict=_verdict(s["passed"])) for s in cmp.summary()]
    out.append(format_table(summ, SUMMARY_KEYS, {}, title="summary (worst ratio = "
                            "|ours - theirs| / band; <= 1 passes)").rstrip("\n"))
    out.append("overall: %s" % ("all within their bands" if cmp.passed else
                                "OUT OF BAND (%d value(s))"
                                % sum(1 for r in cmp.rows if r.passed is False)))
    for s in cmp.skipped:
        out.append("skipped: " + s)
    for n in cmp.notes:
        out.append("note: " + n)
    for f in cmp.files:
        for n in f.notes:
            out.append("note: %s: %s" % (f.source, n))
    return "\n".join(out) + "\n"


def cmd_compare(args):
    from ..io.compare import compare, load_tolerances
    from ..io.theirs import read_theirs
    from ..io.theirs.common import QUANTITIES
    check_rho(args.rho)
    _check_theirs_once(args.theirs)
    check_outputs(
        args, [("results file", p) for p in args.theirs]
        + [("mapping file", args.mapping), ("tolerance file", args.tolerances)],
        folders=[("--plot", args.plot_dir, ["compare_%s.png" % q for q in QUANTITIES])]
        if args.plot_dir is not None else ())
    tol = load_tolerances(args.tolerances)
    files = [read_theirs(p, fmt=args.their_format, their_units=args.their_units,
                         mapping=args.mapping, decimal=args.decimal) for p in args.theirs]
    given = args.loading or args.mass is not None or args.cog is not None
    if given:
        check_load_args(args)
    body = load_model(args)          # checks --x-ref on the hulls' length
    load = load_from_args(args, body) if given else None
    cmp = compare(body, files, tol, rho=args.rho, x_ref=args.x_ref, loading=load,
                  allow_outside_cog=args.allow_outside_cog)
    if args.plot_dir:
        from ..plots.compare import plot_comparison
        for path in plot_comparison(cmp, args.plot_dir, title=body.source):
            print("trihydro: wrote %s" % path, file=sys.stderr)
    obj = dict(cmp.as_dict(), model=body.source)
    rows = [dict(r.as_dict(), verdict=_verdict(r.passed)) for r in cmp.rows]
    render(args, rows, ("quantity", "where", "attitude", "theirs", "ours", "diff", "band",
                        "ratio", "verdict"), {}, json_obj=obj, table_text=comparison_text(cmp))
    return 0 if cmp.passed else 1


def check_finite_rows(rows, drafts, heel, trim):
    """No NaN is written silently: a quantity undefined at an attitude is an error."""
    import math
    for r, d in zip(rows, drafts):
        bad = [k for k, v in r.items() if k != "origin_depth" and not math.isfinite(v)]
        if bad:
            raise TrihydroError("export: at draft %g m, heel %g deg, trim %g deg (--drafts, "
                                "--heel-h, --trim) %s %s no value; refusing to write NaN"
                                % (d, heel, trim, ", ".join(bad),
                                   "has" if len(bad) == 1 else "have"))


def _check_theirs_once(paths):
    """The same results file given twice would count its rows twice."""
    from ..io.files import same_file
    for i, p in enumerate(paths):
        for q in paths[:i]:
            if p == q or (os.path.exists(p) and os.path.exists(q) and same_file(p, q)):
                raise TrihydroError("compare: %s is given twice (as %s and %s): give each "
                                    "results file once" % (p, q, p))


def cmd_export(args):
    from ..hydro.kernel import hydrostatics, upright_table
    from ..io.export import WRITERS, hydro_rows
    from ..stability.gz import gz_curve
    check_rho(args.rho)
    drafts = parse_numbers(args.drafts, "--drafts") if args.drafts else None
    if args.loading or args.mass is not None:
        check_load_args(args)
    ext = os.path.splitext(args.output or "")[1].lower()
    if ext in (".xlsx", ".xlsm", ".xls", ".json", ".html", ".htm", ".pdf"):
        raise TrihydroError("export --as %s: -o %s: the layout is written as text (.csv or "
                            ".txt), not %s" % (args.as_, args.output, ext))
    if args.cog is not None and args.mass is None:
        raise TrihydroError("export: --cog goes with --mass (the load of the GZ table)")
    if args.as_ != "maxsurf" and drafts and (args.loading or args.mass is not None):
        # Before any work (it was said once the GZ curve was computed).
        raise TrihydroError("export --as %s: one table per file; export the "
                            "hydrostatics (--drafts) and the GZ (a load) separately"
                            % args.as_)
    body = load_model(args)          # checks --x-ref on the hulls' length
    gz = None
    if args.loading or args.mass is not None:
        load = load_from_args(args, body)
        heels = parse_numbers(args.heel, "--heel")
        res = gz_curve(body, load, heels, rho=args.rho, x_ref=args.x_ref)
        mass, cog = load.gravity(res.upright.plane)
        gz = (res, float(mass), [float(x) for x in cog])
    elif args.heel_given:
        raise TrihydroError("export: --heel goes with a load (--mass/--cog or --loading)")
    if drafts is None and gz is None:
        raise TrihydroError("export: give --drafts (hydrostatics) and/or a load "
                            "(--mass/--cog or --loading) for the GZ table")
    rows = []
    if drafts:
        if args.heel_h == 0 and args.trim == 0:
            hs = upright_table(body, drafts, rho=args.rho, x_ref=args.x_ref)
        else:
            hs = [hydrostatics(body, draft=d, heel=args.heel_h, trim=args.trim, rho=args.rho,
                               x_ref=args.x_ref) for d in drafts]
        rows = hydro_rows(body, hs, args.x_ref)
        check_finite_rows(rows, drafts, args.heel_h, args.trim)
    write = WRITERS[args.as_]
    title = os.path.basename(body.source or "model")
    emit(args, write(rows, gz, title=title))


def register(sub):
    p = sub.add_parser(
        "compare", help="cross-check another program's results (Orca3D, RhinoMarine, MAXSURF, "
                        "GHS, NavalToolbox, a CSV) against trihydro's, in UR L5 bands",
        description="Reads their exported results, recomputes the same quantities at the "
                    "same attitudes (their waterplanes; their GZ conditions or --loading) "
                    "and prints the differences against tolerance bands (IACS UR L5 Rev. 4 "
                    "Table 1 by default). Exit status 1 when any value is out of its band.")
    add_model_arguments(p)
    p.add_argument("theirs", nargs="+", metavar="THEIRS",
                   help="their results file(s): .csv, .xlsx, .txt, .html, .json")
    p.add_argument("--their-format", default=None,
                   choices=("maxsurf", "orca3d", "rhinomarine", "ghs", "navaltoolbox",
                            "generic"),
                   help="the reader to use (default: detected from the content)")
    p.add_argument("--their-units", action="append", default=None, metavar="UNIT[,UNIT]",
                   help="units of quantities whose header gives none, one per dimension "
                        "(e.g. ft,LT or m,t); angles default to degrees")
    p.add_argument("--mapping", default=None, metavar="FILE",
                   help="header mapping file for a generic table (see docs/compare.md)")
    p.add_argument("--decimal", choices=(".", ","), default=None,
                   help="their decimal mark (default: detected)")
    p.add_argument("--tolerances", default=None, metavar="ur-l5|FILE",
                   help="tolerance bands: ur-l5 (default, IACS UR L5 Table 1) or a TOML file")
    p.add_argument("--x-ref", type=number, default=None, metavar="X",
                   help="trihydro's station for drafts 'amidships' (m; default the middle "
                        "of the hulls' length)")
    add_mass_arguments(p)
    add_loading_arguments(p)
    add_rho_argument(p)
    add_output_arguments(p, plot=False)
    p.add_argument("--plot", dest="plot_dir", default=None, metavar="DIR",
                   help="write one PNG per quantity into DIR: their values over ours")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser(
        "export", help="write trihydro's hydrostatics or GZ in MAXSURF, Orca3D or CSV layout",
        description="Writes the upright (or heeled/trimmed) hydrostatics at --drafts and, "
                    "with a load, the GZ curve at --heel, in another program's layout, at "
                    "full precision: a round trip through 'trihydro compare' agrees to "
                    "round-off.")
    add_model_arguments(p)
    p.add_argument("--as", dest="as_", required=True, choices=("maxsurf", "orca3d", "csv"),
                   help="the layout to write")
    p.add_argument("--drafts", default=None, metavar="T1,T2,...|START:STOP:STEP",
                   help="drafts of the hydrostatics (m)")
    p.add_argument("--heel-h", dest="heel_h", type=heel_angle, default=0.0, metavar="DEG",
                   help="heel of the hydrostatics (deg; default 0)")
    p.add_argument("--trim", type=trim_angle, default=0.0, metavar="DEG",
                   help="trim of the hydrostatics (deg, > 0 bow down; default 0)")
    p.add_argument("--heel", default=None, metavar="START:STOP:STEP",
                   help="heels of the GZ curve (deg; default 0:90:5), with a load")
    p.add_argument("--x-ref", type=number, default=None, metavar="X",
                   help="station of the drafts (m; default the middle of the hulls' length)")
    add_mass_arguments(p)
    add_loading_arguments(p)
    add_rho_argument(p)
    p.add_argument("--format", default="table", help=argparse_suppress())
    p.add_argument("-o", "--output", metavar="FILE", default=None,
                   help="write to FILE (atomically) instead of standard output")
    p.set_defaults(func=_export_entry)


def argparse_suppress():
    import argparse
    return argparse.SUPPRESS


def _export_entry(args):
    args.heel_given = args.heel is not None
    if args.heel is None:
        args.heel = "0:90:5"
    return cmd_export(args)
