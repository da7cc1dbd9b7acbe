"""Commands for tanks and loading conditions: ``tank``, ``loading``, ``ballast-sweep``.

The stability commands take the same loading options (:func:`.args.add_loading_arguments`);
the studies themselves live in :mod:`trihydro.loading.studies`.
"""
from __future__ import annotations

from ..errors import TrihydroError
from ..io.output import format_table, to_json
from .args import add_loading_arguments, add_model_arguments, add_output_arguments, \
    add_perpendicular_arguments, add_rho_argument, add_x_origin_argument, heel_angle, number, \
    trim_angle
from .common import check_positive, check_rho, emit, emit_table, load_model, \
    method_text as _method_text, parse_numbers, parse_vector, progress, render, \
    resolve_loading, write_plot


# ---------------------------------------------------------------------------------------
# trihydro tank

def _tank_objects(args, body):
    from ..hydro.tanks import Tank, fluid_density
    tanks = body.tanks
    if not tanks:
        raise TrihydroError("%s: the model has no tank (no component has the role tank)"
                            % (body.source or "model"))
    names = [t.name for t in tanks]
    wanted = args.tank or names
    for n in wanted:
        if n not in names:
            raise TrihydroError('%s: no tank "%s"; its tanks: %s'
                                % (body.source or "model", n, ", ".join(names)))
    if args.fluid is not None and args.density is not None:
        raise TrihydroError("tank: give --fluid or --density, not both")
    rho = None
    if args.fluid is not None:
        rho = fluid_density(args.fluid, "--fluid")
    elif args.density is not None:
        rho = fluid_density(args.density, "--density")
    pipe = parse_vector(args.pipe, 2, "--pipe") if args.pipe is not None else None
    out = []
    for comp in tanks:
        if comp.name not in wanted:
            continue
        if rho is None and comp.density is None:
            raise TrihydroError('%s: tank "%s" has no fluid density in the model; give '
                                "--fluid NAME or --density T/M3" % (body.source or "model",
                                                                     comp.name))
        out.append(Tank(comp, density=rho, permeability=args.permeability, pipe=pipe))
    return out


def _check_permeability(mu):
    """``--permeability``: in (0, 1], said with the option's name before any work (the
    model's own values are checked by :class:`trihydro.hydro.tanks.Tank`, naming the
    component)."""
    if mu is not None and not (0.0 < mu <= 1.0):
        hint = " (a percentage? %g%% is %g)" % (mu, mu / 100.0) if 2.0 < mu <= 100.0 else ""
        raise TrihydroError("--permeability %g must be in (0, 1]%s" % (mu, hint))


def cmd_tank(args):
    from ..hydro.calibration import CALIBRATION_KEYS, CALIBRATION_UNITS, calibration_table
    _check_permeability(args.permeability)
    body = load_model(args)
    tanks = _tank_objects(args, body)
    soundings = parse_numbers(args.soundings, "--soundings") if args.soundings else None
    if args.step is not None:
        check_positive(args.step, "--step")
    tables = []
    for t in progress(tanks, desc="tanks") if len(tanks) > 1 else tanks:
        rows = calibration_table(t, soundings, step=args.step or 0.1, heel=args.heel,
                                 trim=args.trim, max_points=args.max_points)
        tables.append((t, rows))
    if args.plot:
        from ..plots.tanks import plot_calibration
        write_plot(args, plot_calibration(tables, heel=args.heel, trim=args.trim))
    keys = [k for k in CALIBRATION_KEYS if k != "fsm_l"]
    from ..io.output import set_snap_scale
    # A tank's volume and inertias are round-off only against its own size (G17).
    set_snap_scale(float(max(body.hi - body.lo)),
                   extents=[(t.hi - t.lo).tolist() for t in tanks])
    # Table and CSV give x (LCG, the tank's extent, the pipe) from the chosen origin; the
    # JSON keeps body axes and says which origin the others use.
    from ..hydro.references import shift_rows
    from .common import origin_from_args, origin_text
    origin, how = origin_from_args(args, body)
    x0 = origin["x"]

    def head(t):
        def c(v):            # round-off of a symmetric tank's centre is printed as 0
            return 0.0 if abs(v) < 1e-12 * max(1.0, float(abs(t.hi - t.lo).max())) else v
        return ('%s: tank "%s", capacity %.6g m3 (x %.4g..%.4g, y %.4g..%.4g, z %.4g..%.4g), '
                "density %g t/m3, permeability %g, heel %g deg, trim %g deg; sounding pipe at "
                "x = %.4g, y = %.4g from z = %.4g to %.4g m%s"
                % (body.source, t.name, t.capacity, t.lo[0] - x0, t.hi[0] - x0, t.lo[1],
                   t.hi[1], t.lo[2], t.hi[2], t.density, t.permeability, args.heel,
                   args.trim, t.pipe[0] - x0, c(t.pipe[1]), t.foot, t.head,
                   "" if origin["name"] == "model" else "; x %s" % origin_text(origin, how)))

    if args.format == "json":
        obj = {"model": body.source, "heel": args.heel, "trim": args.trim,
               "x_origin": origin, "units": dict(CALIBRATION_UNITS),
               "tanks": [{"name": t.name, "capacity": t.capacity, "density": t.density,
                          "permeability": t.permeability, "centroid": t.centroid.tolist(),
                          "pipe": t.pipe.tolist(), "pipe_foot": t.foot, "pipe_head": t.head,
                          "rows": rows} for t, rows in tables]}
        emit(args, to_json(obj))
    elif args.format == "csv":
        flat = []
        for t, rows in tables:
            for r in shift_rows(rows, x0):
                r.pop("free_surface", None)
                flat.append(dict(tank=t.name, **r))
        from ..io.output import format_csv
        emit(args, format_csv(flat, ["tank"] + list(CALIBRATION_KEYS), CALIBRATION_UNITS))
    else:
        text = "\n".join(format_table(shift_rows(rows, x0), keys, CALIBRATION_UNITS,
                                      title=head(t)) for t, rows in tables)
        emit_table(args, text)


def register_tank(sub):
    p = sub.add_parser(
        "tank", help="calibration (sounding and ullage) tables of the tanks",
        description="Sounding table of each tank: fluid volume, mass, centre (LCG, TCG, "
                    "VCG), free-surface area, i_T, i_L and free-surface moment against the "
                    "sounding, at upright or at a heel and trim. The sounding is measured "
                    "along a vertical sounding pipe (default through the tank's volume "
                    "centroid) from its foot, the lowest point of the tank on that line; "
                    "ullage from its head, the highest.")
    add_model_arguments(p)
    p.add_argument("--tank", action="append", default=None, metavar="NAME",
                   help="a tank (repeat for several; default every tank)")
    p.add_argument("--soundings", default=None, metavar="START:STOP:STEP",
                   help="soundings (m): a number, a list or a range, STOP included "
                        "(default 0 to the pipe's height)")
    p.add_argument("--step", type=number, default=None, metavar="M",
                   help="step of the default soundings (m, default 0.1)")
    p.add_argument("--heel", type=heel_angle, default=0.0, metavar="DEG", help="heel (deg)")
    p.add_argument("--trim", type=trim_angle, default=0.0, metavar="DEG", help="trim (deg)")
    p.add_argument("--pipe", default=None, metavar="X,Y",
                   help="sounding pipe position (m; default the tank's volume centroid)")
    p.add_argument("--fluid", default=None, metavar="NAME",
                   help="fluid name (sea water, fresh water, fuel oil, diesel, lube oil, ...)")
    p.add_argument("--density", type=number, default=None, metavar="T/M3",
                   help="fluid density (t/m3), instead of the model's")
    p.add_argument("--permeability", type=number, default=None, metavar="MU",
                   help="permeability 0 < mu <= 1 (default the model's, 1)")
    add_perpendicular_arguments(p)
    add_x_origin_argument(p)
    add_output_arguments(p)
    p.set_defaults(func=cmd_tank)


# ---------------------------------------------------------------------------------------
# trihydro loading

def cmd_loading(args):
    from ..loading.resolve import LISTING_KEYS, LISTING_UNITS
    from ..loading.studies import loading_equilibrium
    body = load_model(args)
    loading = resolve_loading(args, body)
    eq = None
    if args.equilibrium:
        check_rho(args.rho)
        load = loading.load(rho=args.rho)
        eq = loading_equilibrium(body, loading, args.rho, load)
        if loading.method == "fsm":
            loading = load.loading           # listed with the fluids at the trim used
    rows = loading.rows()
    summ = loading.summary()
    if eq is not None:
        summ.update(eq)
    # Table and CSV give the LCGs from the chosen origin; the JSON keeps body axes.
    from ..hydro.references import shift_rows
    from .common import origin_from_args, origin_text
    origin, how = origin_from_args(args, body)
    if args.format == "json":
        emit(args, to_json({"model": body.source, "loading": summ, "rows": rows,
                            "x_origin": origin, "units": dict(LISTING_UNITS),
                            "notes": loading.notes}))
        return
    rows = shift_rows(rows, origin["x"])
    if args.format == "csv":
        render(args, rows, LISTING_KEYS, LISTING_UNITS)
        return
    title = "%s: loading condition %s%s, fluids at heel 0, trim %.4g deg" % (
        body.source, loading.condition.source,
        (' ("%s")' % loading.condition.name) if loading.condition.name else "", loading.trim)
    if origin["name"] != "model":
        title += "; LCG %s" % origin_text(origin, how)
    text = format_table(rows, LISTING_KEYS, LISTING_UNITS, title=title)
    g = [0.0 if abs(x) < 1e-10 else float(x) for x in loading.cog]      # no "-0.0000"
    g[0] = 0.0 if abs(g[0] - origin["x"]) < 1e-10 else g[0] - origin["x"]
    lines = ["",
             "displacement %.6g t   LCG %.4f m   TCG %.4f m   KG %.4f m (fluids solid)"
             % (loading.mass, g[0], g[1], loading.kg),
             "free-surface moments %.6g t.m   GG_v %.4f m   KG_v %.4f m   (nominally full "
             "at %g %%; fluids: %s)" % (loading.fsm, loading.ggv, loading.kg_v,
                                        100 * loading.nominally_full,
                                        _method_text(loading.method))]
    if eq is not None:
        lines.append("equilibrium (rho %g t/m3, %s): draft %.4f m, heel %.4f deg, trim %.4f "
                     "deg; KM %.4f m, KG %.4f m, KG_v %.4f m, GM %.4f m, GM_eff %.4f m "
                     "(GM - GG_v)" % (args.rho, loading.method, eq["draft"], eq["heel"],
                                      eq["trim"], eq["km"], eq["kg"], eq["kg_v"], eq["gm"],
                                      eq["gm_eff"]))
    emit_table(args, text + "\n".join(lines) + "\n")


def register_loading(sub):
    p = sub.add_parser(
        "loading", help="resolve a loading condition: each item's mass, centre and FSM",
        description="Read a loading condition (light ship, deadweight items, tank fills) "
                    "and list every item with its mass, LCG, TCG, VCG and free-surface "
                    "moment, and the totals: displacement, KG, GG_v and KG_v.")
    add_model_arguments(p)
    add_loading_arguments(p, required=True)
    p.add_argument("--equilibrium", action="store_true",
                   help="also solve the free-floating equilibrium and report KM, GM, GM_eff")
    add_perpendicular_arguments(p)
    add_x_origin_argument(p)
    add_rho_argument(p)
    add_output_arguments(p, plot=False)
    p.set_defaults(func=cmd_loading)


# ---------------------------------------------------------------------------------------
# trihydro ballast-sweep

def cmd_ballast_sweep(args):
    from ..loading.studies import SWEEP_KEYS, SWEEP_UNITS, ballast_sweep
    body = load_model(args)
    check_rho(args.rho)
    loading = resolve_loading(args, body)
    names = [t.name for t in loading.tanks]
    if args.tank not in names:
        raise TrihydroError('%s: no tank "%s"; its tanks: %s'
                            % (body.source or "model", args.tank,
                               ", ".join(names) if names else "none"))
    fills = parse_numbers(args.fills, "--fills", lo=0.0, hi=1.0, kind="fills")
    from .common import check_solves
    check_solves(len(set(fills) | {0.0}), body, "ballast-sweep: %d fills (one free-floating "
                 "equilibrium each, and the tank empty)" % len(fills))
    from contextlib import closing
    with closing(progress(None, total=len(set(fills) | {0.0}), desc="fills")) as bar:
        rows = ballast_sweep(body, loading, args.tank, fills, args.rho, bar)
    if args.plot:
        from ..plots.tanks import plot_ballast_sweep
        write_plot(args, plot_ballast_sweep(rows, tank=args.tank, title=body.source,
                                            method=loading.method))
    title = ('%s: ballast sweep of tank "%s" (%s), rho = %g t/m3; fluids: %s'
             % (body.source, args.tank, loading.condition.source, args.rho,
                _method_text(loading.method)))
    render(args, rows, SWEEP_KEYS, SWEEP_UNITS, title=title,
           json_obj={"model": body.source, "loading": loading.condition.source,
                     "tank": args.tank, "rho": args.rho, "method": loading.method,
                     "units": SWEEP_UNITS, "rows": rows})


def register_ballast_sweep(sub):
    p = sub.add_parser(
        "ballast-sweep", help="equilibrium, KG_v, GM and GM_eff against one tank's fill",
        description="Sweep one tank's fill over --fills (fractions) in a loading condition "
                    "and solve the free-floating equilibrium at each: trim, sinkage (from "
                    "the tank empty), LCG, VCG, VCB, KM, KG_v, GM and GM_eff (the seed's "
                    "figs. 10-11).")
    add_model_arguments(p)
    add_loading_arguments(p, required=True)
    p.add_argument("--tank", required=True, metavar="NAME", help="the tank to sweep")
    p.add_argument("--fills", default="0:1:0.1", metavar="START:STOP:STEP",
                   help="fills as fractions of the capacity (default 0:1:0.1)")
    add_rho_argument(p)
    add_output_arguments(p)
    p.set_defaults(func=cmd_ballast_sweep)


# ---------------------------------------------------------------------------------------

def register(sub):
    register_tank(sub)
    register_loading(sub)
    register_ballast_sweep(sub)
