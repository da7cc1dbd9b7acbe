"""The ``trihydro`` command line.

Every command takes a MODEL (.stl, .obj, .ply, .off, .json payload or .3dm), prints a table
(or ``--format json|csv``) and can write it to ``-o FILE`` atomically. User mistakes end
with one line ``trihydro: error: ...`` and exit status 2, never a traceback.
"""
from __future__ import annotations

import argparse
import logging
import os
import sys

from .. import __version__
from ..errors import TrihydroError
from ..fileio import Terminated
from . import batch, compare, damage, draw, hydrostatics, limiting, report, stability, tanks
from .args import NEGATIVE_LIST, allow_negative_numbers
from .common import LIMITS, check_outputs

# The command families, in the order of the listing: each has register(subparsers).
# Their heavy imports stay inside the command functions, so ``--help`` stays fast.
COMMAND_FAMILIES = (hydrostatics, stability, tanks, draw, damage, batch, limiting, compare, report)

# Which family registers each command, so that a run builds only its own family's
# arguments (tests/test_cli.py holds this to what the families register).
COMMANDS = {
    "hydrostatics": hydrostatics,
    "equilibrium": stability, "gz": stability, "kn": stability, "criteria": stability,
    "tank": tanks, "loading": tanks, "ballast-sweep": tanks,
    "draw": draw, "run": draw,
    "damage": damage, "damage-cases": damage,
    "batch": batch,
    "limiting-kg": limiting,
    "compare": compare, "export": compare,
    "report": report,
}


class _Parser(argparse.ArgumentParser):
    """argparse with the one-line error of the other user mistakes: the usage, then
    ``trihydro: error: COMMAND: message``, exit status 2. A negative number in any
    notation is a value (:func:`trihydro.cli.args.allow_negative_numbers`)."""

    def __init__(self, *a, **kw):
        argparse.ArgumentParser.__init__(self, *a, **kw)
        allow_negative_numbers(self)

    def error(self, message):
        self.print_usage(sys.stderr)
        cmd = self.prog.split(" ", 1)[1] if " " in self.prog else None
        print("trihydro: error: %s%s" % (cmd + ": " if cmd else "", _one_line(message)),
              file=sys.stderr)
        raise SystemExit(2)


def build_parser(command=None):
    """The ``trihydro`` parser: every command, or only the family of ``command`` (a run
    needs no other command's arguments; the listing and unknown names need them all)."""
    parser = _Parser(
        prog="trihydro",
        description="Exact triangle hydrostatics and intact stability of floating bodies.")
    parser.add_argument("--version", action="version", version="trihydro " + __version__)
    parser.add_argument("-q", "--quiet", action="store_true", help="do not print notes")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    family = COMMANDS.get(command)
    for f in (family,) if family else COMMAND_FAMILIES:
        f.register(sub)
    return parser


def _command_of(argv):
    """The command named in ``argv`` (the first word that is not an option), or None."""
    return next((a for a in argv if not a.startswith("-")), None)


class _NoteHandler(logging.Handler):
    """Prints each note once per run (a sweep over masses repeats the same note)."""

    def __init__(self):
        logging.Handler.__init__(self)
        self.seen = set()
        self.said = []          # in order, for the record of a table written with -o

    def emit(self, record):
        msg = record.getMessage()
        if msg not in self.seen:
            self.seen.add(msg)
            self.said.append(msg)
            print("trihydro: note: %s" % _one_line(msg), file=sys.stderr)


def _one_line(text):
    """An error or note as one line: a name's newline or tab escaped (a batch's list of
    problems, one a line after two spaces, kept)."""
    from ..io.output import one_line
    return one_line(text, lists=True)


def _join_negative_ranges(argv):
    """``--heel -30:90:5`` -> ``--heel=-30:90:5``: argparse takes a leading '-' followed
    by more than a plain number for an option, so ranges and lists that start negative
    are joined to their option."""
    out = []
    for tok in argv:
        if (out and out[-1].startswith("--") and "=" not in out[-1]
                and NEGATIVE_LIST.match(tok)):
            out[-1] = out[-1] + "=" + tok
        else:
            out.append(tok)
    return out


def no_hugepage_advice(modules=None, environ=None):
    """Ask numpy, before it is imported, not to advise huge pages for its large arrays.

    numpy marks every large array ``madvise(MADV_HUGEPAGE)``. Where the kernel's
    transparent huge pages run in that mode with direct compaction (the Linux default),
    the first touch of such an array may wait for memory to be compacted: on the 2-core
    benchmark machine 0.3–0.6 s of system time for the 248 MB prefix sums of a
    1M-triangle model (0.1 s without), for tables barely faster after it (BENCHMARKS.md). A command run
    from here therefore starts numpy with ``NUMPY_MADVISE_HUGEPAGE=0``, unless that
    variable is set already (``1`` restores numpy's choice) or numpy is imported already.
    """
    modules = sys.modules if modules is None else modules
    environ = os.environ if environ is None else environ
    if "numpy" not in modules:
        environ.setdefault("NUMPY_MADVISE_HUGEPAGE", "0")


def main(argv=None):
    no_hugepage_advice()
    argv = _join_negative_ranges(sys.argv[1:] if argv is None else list(argv))
    parser = build_parser(_command_of(argv))
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:         # --help, --version, or a mistake argparse found
        return exc.code if isinstance(exc.code, int) else 2
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    log = logging.getLogger("trihydro")
    log.handlers[:] = [_NoteHandler()]
    log.propagate = False
    log.setLevel(logging.ERROR if args.quiet else logging.WARNING)
    LIMITS["points"] = getattr(args, "max_points", None)
    LIMITS["solves"] = getattr(args, "max_solves", None)
    try:
        check_outputs(args)
        from ..io.output import set_snap_scale
        set_snap_scale(None)   # until the command loads its model
        from ..errors import numeric_warnings_as_errors
        with numeric_warnings_as_errors():       # never numpy's warnings on stderr
            status = args.func(args)
    except TrihydroError as exc:
        print("trihydro: error: %s" % _one_line(exc), file=sys.stderr)
        return 2
    except RecursionError:
        # A file nested beyond any model (JSON of 100 000 brackets) reached a reader.
        print("trihydro: error: an input file is nested too deeply to be a model or a "
              "loading condition", file=sys.stderr)
        return 2
    except MemoryError:
        print("trihydro: error: out of memory (a range or a model too large for this "
              "machine; see --max-points and --max-triangles)", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("trihydro: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except Terminated as exc:
        print("trihydro: terminated", file=sys.stderr)
        return exc.code
    return status if isinstance(status, int) else 0


if __name__ == "__main__":
    sys.exit(main())
