"""``trihydro report``: the stability booklet as HTML, PDF or XLSX."""
from __future__ import annotations

import sys

from .args import add_model_arguments, add_rho_argument, number
from .common import check_outputs, check_rho, load_model, parse_numbers, progress
from ..constants import DEFAULT_HEEL_TEXT
from ..errors import TrihydroError


def options_from_args(args, body):
    from ..report.booklet import BookletOptions
    from ..report.render import needs_figures
    from .stability import _downflooding
    from .limiting import check_tol
    check_rho(args.rho)
    check_tol(args.lkg_tol, "--lkg-tol")
    heels = parse_numbers(args.heel, "--heel")
    if min(heels) < 0 or max(heels) > 180:
        raise TrihydroError("--heel: the booklet's GZ curves use heels within [0, 180] deg")

    def opt_list(v, what):
        return tuple(parse_numbers(v, what)) if v else None
    if args.damage_cases is None and (args.damage_criteria is not None
                                      or args.damage_method != "lost-buoyancy"):
        raise TrihydroError("report: --damage-criteria and --damage-method need "
                            "--damage-cases FILE")
    dheels = None
    if args.damage_heel is not None:
        dheels = tuple(parse_numbers(args.damage_heel, "--damage-heel"))
        if min(dheels) < 0:
            raise TrihydroError("--damage-heel: heels on the side the ship heels to, >= 0 deg")
    if args.damage_stages < 1:
        raise TrihydroError("--damage-stages must be at least 1 (got %d)" % args.damage_stages)
    return BookletOptions(figures=needs_figures(args.output),
                          damage_cases=args.damage_cases, damage_criteria=args.damage_criteria,
                          damage_method=args.damage_method, damage_stages=args.damage_stages,
                          damage_heels=dheels,
                          rho=args.rho, heels=tuple(heels), heels_from="--heel",
                          criteria=args.criteria,
                          weather=args.weather, downflooding=tuple(_downflooding(args, body)),
                          drafts=opt_list(args.drafts, "--drafts"),
                          kn_masses=opt_list(args.kn_masses, "--kn-masses"),
                          lkg_displacements=opt_list(args.lkg_displacements,
                                                     "--lkg-displacements"),
                          lkg_tol=args.lkg_tol, x_ref=args.x_ref,
                          allow_outside_cog=args.allow_outside_cog)


def cmd_report(args):
    from ..report.booklet import build_booklet
    from ..report.render import write_booklet
    if not args.output.lower().endswith((".html", ".htm", ".pdf", ".xlsx")):
        raise TrihydroError("report: -o %s: the booklet is written as .html, .pdf or .xlsx"
                            % args.output)
    check_outputs(args, [("loading condition file", p) for p in args.loading]
                  + [("damage cases file", args.damage_cases),
                     ("damage criteria file", args.damage_criteria)])
    check_rho(args.rho)
    body = load_model(args)
    opt = options_from_args(args, body)
    booklet = build_booklet(body, args.loading, opt, title=args.title,
                            progress=lambda total: progress(None, total=total, desc="booklet"))
    write_booklet(booklet, args.output)
    for c in booklet.conditions:
        print("trihydro: %s: %s (Δ %.6g t, GM_T upright %.4f m, GM0 %.4f m)" % (
            c.name, c.summary["verdict"], c.summary["displacement"], c.summary["gm"],
            c.summary["gm0"]), file=sys.stderr)
    for d in booklet.damage:
        print("trihydro: %s, damage case %s: %s" % (d.condition, d.name, d.verdict),
              file=sys.stderr)
    print("trihydro: wrote %s" % args.output, file=sys.stderr)
    return 0


def register(sub):
    p = sub.add_parser(
        "report", help="the stability booklet (HTML, PDF or XLSX) for loading conditions",
        description="Writes the intact stability booklet after the 2008 IS Code Part B 2.1.3: "
                    "particulars, calculation method, hydrostatic tables, KN cross curves, "
                    "tank sounding tables, each loading condition (items with moments, free "
                    "surfaces, equilibrium, GZ curve on common scales, GZ at the standard "
                    "heels, criteria with margins), a summary, the limiting KG curve and the "
                    "downflooding points; with --damage-cases a damage stability chapter "
                    "(each case of each condition: flooded spaces, equilibrium, GM, residual "
                    "GZ/RM, criteria, openings) and its summary.")
    add_model_arguments(p)
    p.add_argument("--loading", action="append", required=True, metavar="FILE",
                   help="a loading condition (.toml or .json); repeat for each condition")
    p.add_argument("-o", "--output", required=True, metavar="FILE.html|.pdf|.xlsx",
                   help="the booklet (its extension chooses the format)")
    p.add_argument("--criteria", default=None, metavar="FILE",
                   help="criteria file; default the bundled 2008 IS Code")
    p.add_argument("--weather", default=None, metavar="FILE",
                   help="weather-criterion inputs (heeling arms on the GZ curves)")
    p.add_argument("--heel", default=DEFAULT_HEEL_TEXT, metavar="START:STOP:STEP",
                   help="heels of the GZ curves (deg; default %s)" % DEFAULT_HEEL_TEXT)
    p.add_argument("--downflooding", action="append", default=[], metavar="[NAME=]X,Y,Z",
                   help="a downflooding opening (repeatable)")
    p.add_argument("--downflooding-file", default=None, metavar="FILE",
                   help="downflooding openings from a .json, .toml or .csv file")
    p.add_argument("--drafts", default=None, metavar="LIST|START:STOP:STEP",
                   help="drafts of the hydrostatic table (m; default 13 around the conditions')")
    p.add_argument("--kn-masses", default=None, metavar="LIST",
                   help="displacements of the KN table (t; default 5 around the conditions')")
    p.add_argument("--lkg-displacements", default=None, metavar="LIST",
                   help="displacements of the limiting KG curve (t; default 3 around the "
                        "conditions')")
    p.add_argument("--lkg-tol", type=number, default=0.005, metavar="M",
                   help="KG resolution of the limiting KG curve (m; default 0.005)")
    p.add_argument("--x-ref", type=number, default=None, metavar="X",
                   help="the amidships station (m; default the middle of the hulls' length)")
    p.add_argument("--title", default=None, help="the booklet's title")
    p.add_argument("--damage-cases", default=None, metavar="FILE",
                   help="damage cases file (.toml/.json, docs/damage.md): adds the damage "
                        "stability chapter, every case for every condition")
    p.add_argument("--damage-criteria", default=None, metavar="FILE|NAME",
                   help="residual criteria of the damage chapter: a file, or marpol, ibc, "
                        "igc, icll, solas90")
    p.add_argument("--damage-method", choices=("lost-buoyancy", "added-weight"),
                   default="lost-buoyancy",
                   help="damage: added-weight adds the intermediate stages (default "
                        "lost-buoyancy)")
    p.add_argument("--damage-stages", type=int, default=5, metavar="N",
                   help="damage, added weight: stages of equal floodwater (default 5)")
    p.add_argument("--damage-heel", default=None, metavar="LIST|START:STOP:STEP",
                   help="heels of the residual GZ curves (deg, >= 0; default 0:60:2.5)")
    add_rho_argument(p)
    p.set_defaults(func=cmd_report)
