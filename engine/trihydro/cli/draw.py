"""``trihydro draw``: the plugin's drawings, headless, into a copy of a .3dm file.

``trihydro draw MODEL.3dm -o OUT.3dm`` computes what the Rhino plugin's commands
compute and draws it with the same library (:mod:`trihydro.rhino.draw`) into a copy of the
model, with rhino3dm's ``File3dm`` as the document. With no drawing options it draws all
it can: the hydrostatic curves and waterlines over an automatic draft range and, when the
file holds a light ship (document user text ``trihydro.lightship.mass`` and ``.cog``), the
floating waterplane with B, G and M and the GZ chart with the criteria.

The hidden ``trihydro run --payload FILE --request JSON|@FILE`` is the subprocess end of
:mod:`trihydro.service.transport`: it prints one JSON envelope on standard output.
"""
from __future__ import annotations

import os
import sys

from ..constants import DEFAULT_HEEL_TEXT, RHO_SEA
from ..errors import TrihydroError


def _drafts(text):
    from .common import parse_numbers
    if text in (None, "auto"):
        return "auto"
    return parse_numbers(text, "--hydrostatics")


def _heels(text):
    from .common import parse_heels
    if text in (None, "auto"):
        return None
    return parse_heels(text, "--gz")


def _load_request(text):
    """{} for the model's light ship, or {"mass", "cog"} from "MASS,X,Y,Z"."""
    from .common import parse_vector
    if text in (None, "model"):
        return {}
    v = parse_vector(text, 4, "--equilibrium")
    return {"mass": v[0], "cog": v[1:]}


def _downflooding(args, body):
    """Downflooding points: the model's own (point objects on a ``Downflooding`` layer,
    read by the .3dm loader into ``body.meta``, the rule every command shares) and
    ``--downflooding [NAME=]X,Y,Z`` (m)."""
    from .common import parse_vector
    out = [dict(p) for p in body.meta.get("downflooding") or []]
    for i, text in enumerate(args.downflooding or [], 1):
        name, _, coords = text.rpartition("=")
        out.append({"name": name or "point %d" % (len(out) + 1),
                    "point": parse_vector(coords, 3, "--downflooding")})
    return out


def _check_downflooding(args, everything):
    """``--downflooding`` points: their syntax, as ``gz`` checks it, and an error when no GZ
    chart is drawn (the points are used only there), as ``--loading`` with
    ``--equilibrium MASS,...`` is refused rather than one of them ignored."""
    from .common import parse_vector
    for text in args.downflooding or []:
        parse_vector(text.rpartition("=")[2], 3, "--downflooding")
    if args.downflooding and args.gz is None and not everything:
        raise TrihydroError("draw: --downflooding points are used only on the GZ chart, which "
                            "these options do not draw: add --gz (or leave --downflooding "
                            "out)")


def cmd_draw(args):
    from ..rhino import draw
    from ..rhino import file3dm as rhino_io
    from .common import check_rho, load_model
    from ..io.files import write_output
    from ..io.output import to_json
    from ..service.transport import InProcessTransport

    if not args.model.lower().endswith(".3dm"):
        raise TrihydroError("draw: MODEL must be a .3dm file (the drawing goes into a copy "
                            "of it); got %s" % args.model)
    if not str(args.output).lower().endswith(".3dm"):
        raise TrihydroError("draw: -o must name a .3dm file (the drawing is a copy of MODEL "
                            "with the drawings added); got %s" % args.output)
    if args.loading is not None and args.equilibrium not in (None, "model"):
        # As equilibrium refuses --loading with --mass: two loads, one would be ignored.
        raise TrihydroError("--loading gives the mass and centre of gravity: leave out "
                            "--equilibrium's MASS,LCG,TCG,VCG (--equilibrium alone draws "
                            "the condition's)")
    chosen = [x is not None for x in (args.hydrostatics, args.equilibrium, args.gz,
                                      args.loading)]
    everything = not any(chosen)
    _check_downflooding(args, everything)
    body = load_model(args)          # args.rho: --rho, else the document's trihydro.rho
    check_rho(args.rho)
    model = rhino_io.read_3dm(args.model)
    doc = rhino_io.File3dmDocument(model)
    eng = InProcessTransport()
    meta = body.meta or {}
    has_ship = "trihydro.lightship.mass" in meta and "trihydro.lightship.cog" in meta
    load = {}
    if args.loading:
        # The engine reads the file itself: its mistakes name the file and the line.
        load = {"loading_file": os.path.abspath(args.loading)}
    elif args.equilibrium not in (None, "model"):
        load = _load_request(args.equilibrium)
    can_float = bool(load) or has_ship
    results, said = {}, []
    if everything or args.hydrostatics is not None:
        results["hydrostatics"] = eng.run({"command": "hydrostatics",
                                           "drafts": _drafts(args.hydrostatics),
                                           "rho": args.rho}, body=body)
        said.append("hydrostatic curves and %d waterlines at %d drafts" % (
            sum(len(r.get("loops") or []) for r in results["hydrostatics"]["rows"]),
            len(results["hydrostatics"]["rows"])))
    want_eq = args.equilibrium is not None or args.loading is not None or (everything
                                                                           and can_float)
    # --downflooding alone asks for the GZ chart (it is drawn only there): without a light
    # ship that is the "no light ship" error below, not a silent hydrostatics-only drawing.
    want_gz = args.gz is not None or (everything and (can_float or bool(args.downflooding)))
    if (want_eq or want_gz) and not can_float:
        raise TrihydroError("draw: %s has no light ship in its document user text "
                            "(trihydro.lightship.mass, trihydro.lightship.cog): give "
                            "--equilibrium MASS,LCG,TCG,VCG or --loading FILE"
                            % os.path.basename(args.model))
    if want_eq:
        results["equilibrium"] = eng.run(dict(load, command="equilibrium", rho=args.rho),
                                         body=body)
        e = results["equilibrium"]
        said.append("equilibrium (T = %.4g m, heel %.3f, trim %.3f deg)"
                    % (e["draft"], e["heel"] + 0.0, e["trim"] + 0.0))
    if want_gz:
        req = dict(load, command="gz", rho=args.rho)
        flood = _downflooding(args, body)
        if flood:
            req["downflooding"] = flood
        heels = _heels(args.gz)
        if heels is not None:
            from .common import check_solves
            check_solves(len(heels), body, "draw --gz: %d heels (one equilibrium solve "
                         "each)" % len(heels))
            req["heels"] = heels
        results["gz"] = eng.run(req, body=body)
        verdict = {True: "pass", False: "fail"}.get(results["gz"].get("passed"),
                                                    "not all evaluated")
        said.append("GZ curve at %d heels, criteria %s" % (len(results["gz"]["curve"]["heel"]),
                                                          verdict))
    if args.loading:
        results["tanks"] = eng.run(dict(load, command="tanks", rho=args.rho), body=body)
        said.append("free surfaces of %d tanks" % sum(
            1 for t in results["tanks"]["tanks"] if t.get("loops")))
    draw.draw_all(doc, results)
    rhino_io.save_3dm_atomic(model, args.output,
                             version=rhino_io.rhino_version(args.model))
    if args.results:
        write_output(args.results, to_json(results), what="--results")
    print("trihydro: drew %s into %s" % ("; ".join(said) or "nothing", args.output),
          file=sys.stderr)


def cmd_run(args):
    from ..io.output import to_json
    from ..errors import TrihydroError
    from ..service.protocol import PROTOCOL, handle, parse_json, parse_request

    def fail(msg):
        sys.stdout.write(to_json({"ok": False, "protocol": PROTOCOL, "error": msg}))

    text = args.request
    try:
        if text.startswith("@"):
            with open(text[1:], "r", encoding="utf-8") as fh:
                text = fh.read()
        request = parse_request(text, "run")
    except OSError as exc:
        return fail("run: cannot read the request %r (%s)" % (args.request[:80], exc))
    except UnicodeDecodeError as exc:
        return fail("run: the request %s is not UTF-8 text (%s): a request is JSON"
                    % (args.request[:80], exc))
    except TrihydroError as exc:
        return fail(str(exc))
    payload = None
    if args.payload:
        try:
            with open(args.payload, "r", encoding="utf-8") as fh:
                payload = parse_json(fh.read(), "run: the payload %s" % args.payload)
        except OSError as exc:
            return fail("run: cannot read the payload %s (%s)" % (args.payload, exc))
        except UnicodeDecodeError as exc:
            return fail("run: the payload %s is not UTF-8 text (%s): a payload is JSON "
                        "(a .3dm is read by the other commands, not by run)"
                        % (args.payload, exc))
        except TrihydroError as exc:
            return fail(str(exc))
    sys.stdout.write(to_json(handle(request, payload=payload)))


def register(sub):
    from .args import add_model_arguments, number

    p = sub.add_parser(
        "draw", help="draw hydrostatic curves, waterlines, equilibrium and GZ into a .3dm",
        description="Draw what the Rhino plugin draws into a copy of MODEL.3dm: the "
                    "hydrostatic curves chart and waterlines, the floating waterplane with "
                    "B, G and M, the GZ chart with the criteria, and free surfaces, on "
                    "layers TriHydro::... (re-running replaces them). With no drawing "
                    "option, draws all the file allows.")
    add_model_arguments(p)
    p.add_argument("--hydrostatics", nargs="?", const="auto", default=None,
                   metavar="DRAFTS",
                   help="hydrostatic curves and waterlines at DRAFTS (START:STOP:STEP or a "
                        "comma list, m; default an automatic range)")
    p.add_argument("--equilibrium", nargs="?", const="model", default=None,
                   metavar="MASS,LCG,TCG,VCG",
                   help="floating waterplane, B, G and M for a mass (t) and centre of "
                        "gravity (m); default the light ship in the document user text")
    p.add_argument("--gz", nargs="?", const="auto", default=None, metavar="HEELS",
                   help="GZ chart with the IS 2008 criteria at HEELS (deg; default %s, as "
                        "the criteria command)" % DEFAULT_HEEL_TEXT)
    p.add_argument("--downflooding", action="append", default=[], metavar="[NAME=]X,Y,Z",
                   help="a downflooding point (m; repeatable), for theta_f on the GZ chart; "
                        "point objects on a layer named Downflooding count too")
    p.add_argument("--loading", default=None, metavar="FILE",
                   help="a loading condition (.toml/.json): its free surfaces, and the load "
                        "for --equilibrium and --gz")
    p.add_argument("-o", "--output", required=True, metavar="OUT.3dm",
                   help="the .3dm to write (a copy of MODEL with the drawings)")
    p.add_argument("--results", default=None, metavar="FILE.json",
                   help="also write the engine results that were drawn (JSON)")
    p.add_argument("--rho", type=number, default=None,
                   help="water density in t/m³ (default: the document's trihydro.rho, else "
                        "%g, sea water)" % RHO_SEA)
    p.set_defaults(func=cmd_draw)

    # The subprocess end of the transport: no help, so it stays out of the listing.
    r = sub.add_parser("run", description="(internal) run one engine request from a JSON "
                                          "payload and print the JSON envelope")
    r.add_argument("--payload", default=None, metavar="FILE",
                   help="the model as a JSON payload")
    r.add_argument("--request", required=True, metavar="JSON|@FILE",
                   help="the request, as JSON text or @file")
    r.set_defaults(func=cmd_run)
