"""Helpers shared by the command families: number parsing, the model, the load, output.

No command module imports :mod:`.main` (which imports them all); they import this module
and :mod:`.args`.
"""
from __future__ import annotations

import math
import sys

from ..constants import RHO_SEA
from ..errors import TrihydroError, note
from ..io.output import flatten_plane, format_csv, format_table, to_json


# ---------------------------------------------------------------------------------------
# Numbers

#: Run-wide limits, set by :func:`trihydro.cli.main.main` from ``--max-points``.
LIMITS = {"points": None, "solves": None}


def check_solves(solves, body, what):
    """Refuse ``solves`` equilibrium solves on ``body`` beyond ``--max-solves`` (default
    :func:`trihydro.limits.solve_limit` of its hulls' triangles), before the first."""
    from ..limits import check_solves as _check
    _check(solves, len(body.tris), what, LIMITS.get("solves"))


def parse_numbers(text, what="value", limit=None, lo=None, hi=None, kind="values"):
    """'1.5' -> [1.5]; '1,2,3' -> [1, 2, 3]; 'START:STOP:STEP' -> inclusive range.

    Every value must be finite (and within [``lo``, ``hi``] when given); a range may hold at
    most ``limit`` values (default ``--max-points``, :data:`trihydro.limits.MAX_POINTS`),
    counted before anything is allocated.
    """
    from ..limits import check_count
    limit = limit if limit is not None else LIMITS.get("points")
    text = str(text).strip()
    try:
        if ":" in text:
            parts = [float(x) for x in text.split(":")]
            if len(parts) != 3:
                raise ValueError
            if not all(math.isfinite(x) for x in parts):
                raise TrihydroError("%s %r: START, STOP and STEP must be finite numbers"
                                    % (what, text))
            start, stop, step = parts
            if step == 0 or (stop - start) * step < 0:
                raise TrihydroError("%s %r: STEP must be non-zero and go from START to STOP"
                                    % (what, text))
            import numpy as np             # here, so that --help does not import it
            _check_bounds([start, stop], what, text, lo, hi, kind)
            ratio = (stop - start) / step
            check_count(math.floor(ratio + 1e-9) + 1 if math.isfinite(ratio) else ratio,
                        "%s %s" % (what, text), limit)
            n = int(math.floor(ratio + 1e-9)) + 1
            vals = start + step * np.arange(n)
            # STOP is included (within round-off of the step).
            if abs(vals[-1] - stop) > 1e-9 * max(1.0, abs(stop)):
                vals = np.append(vals, stop)
            else:
                vals[-1] = stop
            return [float(round(v, 12)) for v in vals]
        items = text.split(",")
        if len(items) > 1 and any(x.strip() == "" for x in items):
            # '0,,10' or ',10' is a slip of the keyboard, not a shorter list.
            raise TrihydroError("%s %r: an empty item in the comma list (expected numbers "
                                "separated by single commas)" % (what, text))
        vals = [float(x) for x in items if x.strip() != ""]
        if not vals:
            raise ValueError
    except ValueError:
        raise TrihydroError("%s %r: expected a number, a comma list or START:STOP:STEP"
                            % (what, text))
    if not all(math.isfinite(v) for v in vals):
        raise TrihydroError("%s %r: the values must be finite numbers" % (what, text))
    check_count(len(vals), "%s" % what, limit)
    _check_bounds(vals, what, text, lo, hi, kind)
    return vals


def _check_bounds(vals, what, text, lo, hi, kind):
    bad = [v for v in vals if (lo is not None and v < lo) or (hi is not None and v > hi)]
    if bad:
        raise TrihydroError("%s %s: %s must lie within [%g, %g]%s (got %g)"
                            % (what, text, kind, lo, hi, " deg" if kind.endswith("angles")
                               else "", bad[0]))


def parse_heels(text, what="--heel", limit=None):
    """Heel angles (deg) within [-180, 180]: :func:`parse_numbers` with those bounds."""
    return parse_numbers(text, what, limit, lo=-180.0, hi=180.0, kind="heel angles")


def check_rho(value, what="--rho", where=None):
    """A water density in t/m³: positive, and not kg/m³ (above 25 it is). None (no
    ``--rho``) passes: :func:`load_model` takes the model's ``trihydro.rho``, else sea
    water (:func:`document_rho`)."""
    from ..hydro.tanks import check_density_unit
    if value is None:
        return
    check_positive(value, what)
    check_density_unit(value, where or "%s %g" % (what, value),
                       option=what if what.startswith("-") else None)


def parse_vector(text, n=3, what="value"):
    """'X,Y,Z' -> [x, y, z]."""
    try:
        v = [float(x) for x in str(text).split(",")]
    except ValueError:
        v = []
    if len(v) != n or not all(math.isfinite(x) for x in v):
        raise TrihydroError("%s %r: expected %d comma-separated numbers" % (what, text, n))
    return v


def check_positive(value, what):
    if not (value > 0 and math.isfinite(value)):
        raise TrihydroError("%s must be a positive number (got %s)" % (what, value))


# ---------------------------------------------------------------------------------------
# The model and the load

def load_model(args):
    """Load MODEL with the reading options (once per command: the body is kept on args),
    through the cache of loaded models (:mod:`trihydro.io.modelcache`) unless
    ``--no-cache``; a ``--x-ref`` off the hulls' length is refused here."""
    import numpy as np
    body = getattr(args, "_body", None)
    if body is None:
        from ..io.loaders import load
        from ..nurbs.resolution import resolution_from_args, resolution_text
        given = [o for o in ("resolution", "tolerance", "max_edge")
                 if getattr(args, o, None) is not None]
        # None: a .3dm's own trihydro.resolution, else the default (the plugin's rule).
        opts = dict(units=args.units, resolution=resolution_from_args(args) if given
                    else None, mirror=getattr(args, "mirror", None),
                    tanks=getattr(args, "tank_shell", None))
        if not given and getattr(args, "max_triangles", None) is not None:
            opts["max_triangles"] = args.max_triangles
        if getattr(args, "no_cache", False):
            body = load(args.model, **opts)
        else:
            from ..io.modelcache import cached_load
            body = cached_load(load, args.model, **opts)
        args._body = body
        doc = (body.meta or {}).get("trihydro.resolution")
        if given and doc is not None and not _same_resolution(opts["resolution"], doc):
            note(None, "%s overrides the document text trihydro.resolution = %s of %s"
                 % (" and ".join("--" + o.replace("_", "-") for o in given),
                    resolution_text(doc), body.source))
    document_rho(args, body)             # also for a body given on args (a batch case)
    from ..hydro.references import check_x_ref
    # Every command that takes --x-ref: the station must lie on the hulls' length.
    check_x_ref(body, getattr(args, "x_ref", None))
    from ..io.output import set_snap_scale
    # Round-off below 1e-12 of the body's size is printed as 0 in every output.
    set_snap_scale(float(np.max(body.hi - body.lo)), extents=(body.hi - body.lo).tolist())
    return body


def _same_resolution(res, text):
    """Whether the document's trihydro.resolution ``text`` asks for the sampling ``res``
    (an override that changes nothing gets no note)."""
    from ..nurbs.resolution import parse_resolution, resolution_text
    try:
        doc = parse_resolution(resolution_text(text))
    except TrihydroError:
        return False
    return all(getattr(res, k) == getattr(doc, k) for k in type(res).__slots__)


def document_rho(args, body):
    """``args.rho`` of a command with ``--rho``: as given, else the model's document text
    ``trihydro.rho`` (checked as ``--rho``, blamed on the text), else sea water; a
    ``--rho`` that differs from the document's gets a note."""
    if not hasattr(args, "rho") or getattr(args, "_rho_done", False):
        return
    args._rho_done = True
    meta = body.meta or {}
    if "trihydro.rho" not in meta:
        args.rho = RHO_SEA if args.rho is None else args.rho
        return
    rho = meta["trihydro.rho"]
    where = "%s: document user text trihydro.rho = %r" % (body.source, rho)
    if args.rho is not None:
        if rho != args.rho:
            note(None, "--rho %g overrides the document text trihydro.rho = %s of %s"
                 % (args.rho, rho if isinstance(rho, str) else "%g" % rho, body.source))
        return
    if isinstance(rho, bool) or not isinstance(rho, (int, float)):
        raise TrihydroError("%s: expected the water density in t/m³ (sea water 1.025)"
                            % where)
    check_rho(float(rho), where, where)
    args.rho = float(rho)


_LOADING_ONLY = ("fluids", "nominally_full", "fsm_trim")


def check_loading_options(args):
    """Without ``--loading``, the options that only refine it are a mistake."""
    if getattr(args, "loading", None) is None:
        for opt in _LOADING_ONLY:
            if getattr(args, opt, None) is not None:
                raise TrihydroError("--%s needs --loading FILE" % opt.replace("_", "-"))


def method_text(method):
    """The one-line description of a free-fluid method."""
    return {"fsm": "fsm (solid at their upright centres, G raised by the free-surface "
                   "moments)",
            "shift": "shift (free surfaces re-found at every attitude)"}[method]


def resolve_loading(args, body):
    """The resolved loading condition of ``--loading`` (errors name the file)."""
    from ..loading.resolve import read_loading
    from ..loading.schema import check_fsm_trim
    nf = getattr(args, "nominally_full", None)
    if nf is not None and not (0.0 < nf <= 1.0):
        raise TrihydroError("--nominally-full %g: out of range (0, 1]" % nf)
    ft = getattr(args, "fsm_trim", None)
    if ft is not None:
        try:
            ft = check_fsm_trim(ft)
        except TrihydroError as exc:
            raise TrihydroError("--fsm-trim %s: %s" % (args.fsm_trim, exc))
    loading = read_loading(args.loading).resolve(body, getattr(args, "fluids", None), nf, ft)
    pending = list(loading.notes)           # the resolve's notes are kept, not logged
    loading.check_cogs("%s: the centre of gravity of the condition" % loading.condition.source,
                       allow=getattr(args, "allow_outside_cog", False))   # logs its own
    for n in pending:
        print("trihydro: note: %s" % n, file=sys.stderr)
    return loading


def _loading_load(args, body):
    """The load of ``--loading`` for a stability command (and its one-line summary)."""
    loading = resolve_loading(args, body)
    load = loading.load(rho=getattr(args, "rho", RHO_SEA))
    ld = load.loading
    print("trihydro: %s: %.6g t, KG %.4f m, free-surface moments %.6g t.m, GG_v %.4f m, "
          "KG_v %.4f m (fluids at trim %.4g deg); fluids: %s" % (
              loading.condition.source, ld.mass, ld.kg, ld.fsm, ld.ggv, ld.kg_v, ld.trim,
              method_text(loading.method)), file=sys.stderr)
    return load


def load_from_args(args, body):
    """The load of a stability command: ``--loading FILE``, else ``--mass`` and ``--cog``.

    Returns an object with ``gravity(plane) -> (mass, cog)``. ``--mass`` and ``--cog`` are
    optional for argparse (``--loading`` replaces them), so they are checked here.
    """
    g = check_load_args(args)
    if g is None:
        return _loading_load(args, body)
    from ..stability.loads import FixedWeight, check_cog
    check_cog(body, g, "--cog", allow=getattr(args, "allow_outside_cog", False))
    return FixedWeight(args.mass, g)


def check_load_args(args):
    """The checks of the load options that need no model, so that a command says them
    before it spends time loading one: ``--loading`` or else both ``--mass`` and ``--cog``.

    Returns the centre of gravity of ``--cog`` (3,), or None with ``--loading``.
    """
    check_loading_options(args)
    if getattr(args, "loading", None) is not None:
        for opt in ("mass", "cog", "lcg", "tcg", "vcg", "kg"):
            if getattr(args, opt, None) is not None:
                raise TrihydroError("--loading gives the mass and centre of gravity: leave "
                                    "out --%s" % opt)
        return None
    mass, cog = getattr(args, "mass", None), getattr(args, "cog", None)
    if mass is None or cog is None:
        missing = " and ".join(n for n, v in (("--mass T", mass), ("--cog X,Y,Z", cog))
                               if v is None)
        raise TrihydroError("%s: give the load: %s (the mass in t and the centre of gravity "
                            "in body axes, m)" % (args.command, missing))
    check_positive(mass, "--mass")
    return parse_vector(cog, 3, "--cog")


# ---------------------------------------------------------------------------------------
# Output

def emit(args, text):
    """Print, or write to ``-o`` (:mod:`trihydro.fileio`: atomic, ``-`` = standard output)."""
    from ..io.files import STDOUT, write_output
    if args.output and args.output != STDOUT:
        write_output(args.output, text, what="-o")
        print("trihydro: wrote %s" % args.output, file=sys.stderr)
    else:
        sys.stdout.write(_unsaid(text))


def _run_notes(text):
    """``note: ...`` lines of the notes the run said on standard error (the loader's, the
    perpendiculars') that ``text`` does not hold: a table written with ``-o FILE`` keeps
    every note of the run, as its record."""
    import logging
    have = set(text.splitlines())
    said = []
    for h in logging.getLogger("trihydro").handlers:
        said.extend(getattr(h, "said", ()))
    return notes_text([n for n in said if "note: " + n not in have])


def _unsaid(text):
    """``text`` less its ``note: ...`` lines that the run already printed on standard
    error (``trihydro: note: ...``): on a terminal each note is said once. A table
    written to ``-o FILE`` keeps them all, as its record."""
    import logging
    said = set()
    for h in logging.getLogger("trihydro").handlers:
        said |= set(getattr(h, "seen", ()))
    if not said:
        return text
    return "".join(ln for ln in text.splitlines(True)
                   if not (ln.startswith("note: ") and ln[6:].rstrip("\n") in said))


def render(args, rows, keys, units, json_obj=None, title=None, table_text=None):
    """Format rows as the chosen --format and emit them.

    ``table_text``, when given, is the table output as the command laid it out (the rows
    still make the CSV, and ``json_obj`` the JSON).
    """
    if args.format == "json":
        text = to_json(json_obj if json_obj is not None else {"rows": rows})
    elif args.format == "csv":
        flat = [flatten_plane(r) for r in rows]
        extra = [k for k in ("px", "py", "pz", "nx", "ny", "nz") if flat and k in flat[0]]
        text = format_csv(flat, list(keys) + extra, units)
    else:
        emit_table(args, table_text if table_text is not None
                   else format_table(rows, keys, units, title=title))
        return
    emit(args, text)


def emit_table(args, text):
    """:func:`emit` for a table (``--format table``): written to ``-o FILE`` it keeps
    every note of the run, the loader's too, as its record."""
    from ..io.files import STDOUT
    if args.output and args.output != STDOUT:
        text += _run_notes(text)
    emit(args, text)


def origin_from_args(args, body):
    """(``x_origin`` record, how AP and FP were found or None) for ``--x-origin``: the
    model origin needs no perpendiculars; ``ap`` and ``amidships`` take them from
    ``--ap``/``--fp``, the document text, or the ends of the design waterline (said in the
    title, :func:`origin_text`)."""
    from ..hydro.references import perpendiculars, x_origin
    name = getattr(args, "x_origin", "model") or "model"
    if name == "model":
        return x_origin("model"), None
    ap, fp, how = perpendiculars(body, getattr(args, "ap", None), getattr(args, "fp", None),
                                 say=False)
    return x_origin(name, ap, fp), how


def origin_text(origin, how=None):
    """'from the AP (model x = 2 m)': where the printed x positions are measured from."""
    name = {"ap": "the AP", "amidships": "amidships ((AP + FP)/2)"}.get(
        origin["name"], "the model origin")
    return "from %s (model x = %.4f m%s)" % (name, origin["x"], "; %s" % how if how else "")


def write_plot(args, fig):
    """Save a figure to ``--plot`` atomically and say so."""
    from ..io.files import save_figure
    save_figure(fig, args.plot)
    print("trihydro: wrote %s" % args.plot, file=sys.stderr)


#: Arguments that name input files (attribute, description), for :func:`check_outputs`.
INPUT_ARGUMENTS = (("model", "input model"), ("loading", "loading condition file"),
                   ("criteria", "criteria file"), ("weather", "weather criterion file"),
                   ("downflooding_file", "downflooding file"),
                   ("deck_edge_file", "deck-edge file"), ("payload", "payload file"),
                   ("cases", "damage cases file"), ("jobs", "jobs file"))
#: Arguments that name output files (attribute, option).
OUTPUT_ARGUMENTS = (("output", "-o"), ("plot", "--plot"), ("results", "--results"))


def check_outputs(args, inputs=(), folders=()):
    """Refuse, before any work, output paths that cannot be written: a missing or
    read-only folder, a folder, an unknown plot format, one of the inputs, or two
    outputs on one file.

    Parameters
    ----------
    args : argparse.Namespace
        The command's arguments: its outputs are those of :data:`OUTPUT_ARGUMENTS`, its
        inputs those of :data:`INPUT_ARGUMENTS`.
    inputs : iterable of (str, str)
        ``(description, path)`` of further input files of a command that has more (a
        list of results files, a mapping file, a tolerance file...).
    folders : iterable of (str, str, list of str)
        ``(option, folder, file names)``: an output folder (``--plot DIR``) and the names
        the command may write in it. The folder must be one or be creatable.
    """
    import os

    from ..io.files import PLOT_FORMATS, STDOUT, check_output, same_file
    inputs = [(d, p) for d, p in inputs if isinstance(p, str)] + [
        (desc, getattr(args, name)) for name, desc in INPUT_ARGUMENTS
        if isinstance(getattr(args, name, None), str)]
    seen = []
    for name, opt in OUTPUT_ARGUMENTS:
        path = getattr(args, name, None)
        if path is None:
            continue
        if opt == "--plot":
            check_output(path, opt, inputs, allow_stdout=False, extensions=PLOT_FORMATS)
        else:
            check_output(path, opt, inputs)
        for other_opt, other in seen:
            if path != STDOUT and other != STDOUT and (
                    path == other or (os.path.exists(path) and same_file(path, other))):
                raise TrihydroError("%s %s is also the file of %s: give two files"
                                    % (opt, path, other_opt))
        seen.append((opt, path))
    for opt, folder, names in folders:
        if folder == "":
            raise TrihydroError("%s: the folder name is empty" % opt)
        if os.path.exists(folder) and not os.path.isdir(folder):
            raise TrihydroError("%s %s: is not a folder" % (opt, folder))
        parent = folder
        while not os.path.isdir(parent):        # the first folder that exists
            up = os.path.dirname(os.path.abspath(parent))
            if up == os.path.abspath(parent):
                break
            parent = up
        _probe_folder(opt, folder, parent)
        if os.path.isdir(folder):
            for n in names:
                check_output(os.path.join(folder, n), opt, inputs, allow_stdout=False)


class _NoBar:
    """What :func:`progress` gives for a bar (``iterable`` None) where none is shown."""

    def update(self, n=1):
        pass

    def close(self):
        pass


def progress(iterable, total=None, desc=None):
    """A tqdm bar on a terminal, silent elsewhere (and where tqdm, of the ``cli`` extra,
    is not installed: a bar is no result). Off a terminal tqdm is not imported at all
    (30 ms of a command's start)."""
    try:
        tty = sys.stderr.isatty()
    except (AttributeError, ValueError):
        tty = False
    tqdm = None
    if tty:
        try:
            from tqdm import tqdm
        except ImportError:
            pass
    if tqdm is None:
        return _NoBar() if iterable is None else iterable
    return tqdm(iterable, total=total, desc=desc, disable=None, leave=False, file=sys.stderr)


def fmt(v, spec="%.4f"):
    """A number for a table, ``-`` for None or non-finite."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return spec % v


def notes_text(notes):
    """``note: ...`` lines, each note once, in order."""
    seen = []
    for n in notes:
        if n not in seen:
            seen.append(n)
    return "".join("note: %s\n" % n for n in seen)


def sweep_map(args, fn, body, items, desc="items"):
    """``[fn(body, item) for item in items]``: in this process, or through the batch
    runner with ``--workers``/``--scheduler`` (see :func:`.args.add_parallel_arguments`);
    the results are the same either way, in the order of ``items``."""
    items = list(items)
    workers = getattr(args, "workers", None)
    scheduler = getattr(args, "scheduler", None)
    if workers is not None and workers < 1:
        raise TrihydroError("--workers must be at least 1 (got %d)" % workers)
    if workers is None and scheduler is None:
        return [fn(body, it) for it in progress(items, desc=desc)]
    from ..batch import executors, map_body
    from ..batch.runner import print_progress_bar
    update, close = print_progress_bar(len(items), desc=desc)
    try:
        with executors.make(scheduler, workers, timeout=args.timeout) as ex:
            return map_body(fn, body, items, executor=ex.executor, workers=workers,
                            progress=update)
    finally:
        close()


def _probe_folder(opt, folder, parent):
    """Refuse an output folder that cannot be made or written in (a real probe, as
    :func:`trihydro.fileio.check_output` does: /proc passes the access test)."""
    import os
    import tempfile
    try:
        fd, probe = tempfile.mkstemp(prefix=".trihydro.", suffix=".tmp", dir=parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise TrihydroError("%s %s: cannot write in the folder %s (%s)"
                            % (opt, folder, parent, (exc.strerror or str(exc)).lower()))
