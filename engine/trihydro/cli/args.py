"""Argument groups shared by the command families (plain argparse helpers).

Numbers given to options go through the argparse types :func:`number`, :func:`heel` and
:func:`trim`: NaN, infinities and angles outside their range are refused by argparse with
the option's name, before any work.
"""
from __future__ import annotations

import argparse
import math
import re

from ..constants import RHO_SEA

#: A negative number in any notation (``-3``, ``-.5``, ``-1e5``, ``-1.5E-3``): a value, not
#: an option. argparse's own pattern (``^-\d+$|^-\d*\.\d+$`` up to Python 3.12) misses
#: the exponent, so ``--lcg -1e5`` was "expected one argument".
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

#: A range or list that starts negative (``-30:90:5``, ``-.5,1``), joined to its option by
#: :func:`trihydro.cli.main._join_negative_ranges`.
NEGATIVE_LIST = re.compile(r"^-\.?\d[\d.eE+-]*[:,]")


def allow_negative_numbers(parser):
    """Make ``parser`` (and the subparsers it makes, of its class) read every token of
    :data:`NEGATIVE_NUMBER` as a value. argparse decides with the private
    ``_negative_number_matcher`` (present since Python 3.2); no option of trihydro looks
    like a negative number, so ``_has_negative_number_optionals`` stays empty."""
    parser._negative_number_matcher = NEGATIVE_NUMBER


def number(text):
    """argparse type: a finite float ("inf", "nan", "" and 1e400 are refused)."""
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise argparse.ArgumentTypeError("expected a number, got %r" % text)
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError("expected a finite number, got %r" % text)
    return v


def heel_angle(text):
    """argparse type: a heel angle in degrees within [-180, 180] (-180 and 180 are the
    same attitude, upside down)."""
    v = number(text)
    if not -180.0 <= v <= 180.0:
        raise argparse.ArgumentTypeError("heel angles must lie within [-180, 180] deg (got %s)"
                                         % text)
    return v


def trim_angle(text):
    """argparse type: a trim angle in degrees within [-90, 90]."""
    v = number(text)
    if not -90.0 <= v <= 90.0:
        raise argparse.ArgumentTypeError("trim angles must lie within [-90, 90] deg (got %s)"
                                         % text)
    return v


def count(text):
    """argparse type: a positive whole number (``1e6`` is accepted)."""
    v = number(text)
    if not (v >= 1 and v == int(v)):
        raise argparse.ArgumentTypeError("expected a positive whole number, got %r" % text)
    return int(v)


def add_limit_arguments(p):
    """``--max-points N`` (the most values of a range), ``--max-solves N`` (the most
    equilibrium solves) and ``--allow-outside-cog``."""
    from ..limits import MAX_POINTS, MAX_SOLVES, SOLVE_TRIANGLES
    g = p.add_argument_group("limits")
    g.add_argument("--max-points", type=count, default=MAX_POINTS, metavar="N",
                   help="most values a range (drafts, heels, masses, fills, soundings) may "
                        "hold (default %d); checked before any work" % MAX_POINTS)
    g.add_argument("--max-solves", type=count, default=None, metavar="N",
                   help="most equilibrium solves (heels, masses x heels, fills) a run may "
                        "make (default %d on a model of up to %d triangles, fewer on a "
                        "larger one); checked before the first" % (MAX_SOLVES,
                                                                    SOLVE_TRIANGLES))
    g.add_argument("--allow-outside-cog", action="store_true",
                   help="accept a centre of gravity farther outside the model's bounding "
                        "box than the model's size (a note instead of an error)")


def add_model_arguments(p):
    """MODEL and the options that say how to read it."""
    p.add_argument("model", metavar="MODEL",
                   help="model file: .3dm, .stl, .obj, .ply, .off or a .json payload")
    p.add_argument("--units", default=None,
                   help="length unit of a mesh file or of a .json payload without "
                        "\"units\" (m, mm, cm, ft, in; default m; a model more than 5 km "
                        "across needs it said); a .3dm's document units are its own")
    p.add_argument("--tank-shell", action="append", default=None, metavar="NAME=SHELL",
                   dest="tank_shell",
                   help="an inner shell of a mesh file is a tank named NAME (SHELL: its "
                        "index, as the error that names it says; COMPONENT:SHELL in a file "
                        "of several objects); repeatable")
    p.add_argument("--no-cache", action="store_true",
                   help="read and check MODEL anew, without the cache of loaded models "
                        "(~/.cache/trihydro, or $TRIHYDRO_CACHE_DIR; TRIHYDRO_CACHE=off "
                        "turns it off for good)")
    g = p.add_argument_group("NURBS sampling (.3dm)")
    from ..nurbs.resolution import add_resolution_arguments
    add_resolution_arguments(g)
    g.add_argument("--mirror", dest="mirror", action="store_true", default=None,
                   help="mirror half hulls about y = 0 (default: detect)")
    g.add_argument("--no-mirror", dest="mirror", action="store_false",
                   help="never mirror")
    add_limit_arguments(p)


def add_output_arguments(p, plot=True):
    """``--format``, ``-o FILE`` and (unless ``plot=False``) ``--plot FILE``."""
    p.add_argument("--format", choices=("table", "json", "csv"), default="table",
                   help="output format (default table)")
    p.add_argument("-o", "--output", metavar="FILE", default=None,
                   help="write the output to FILE (atomically; - is standard output) instead "
                        "of standard output")
    if plot:
        p.add_argument("--plot", metavar="FILE.png|svg", default=None,
                       help="also draw a plot to this file")


def add_perpendicular_arguments(p):
    """``--ap X`` and ``--fp X``: the perpendiculars of the draft marks."""
    p.add_argument("--ap", type=number, default=None, metavar="X",
                   help="x of the aft perpendicular (m), for draft_ap and the trim in metres; "
                        "default the document text trihydro.ap, else the aft end of the "
                        "design waterline")
    p.add_argument("--fp", type=number, default=None, metavar="X",
                   help="x of the forward perpendicular (m); default trihydro.fp, else the "
                        "forward end of the design waterline")


def add_x_origin_argument(p):
    """``--x-origin model|ap|amidships`` for the longitudinal positions of tables and CSV."""
    p.add_argument("--x-origin", choices=("model", "ap", "amidships"), default="model",
                   help="measure the printed longitudinal positions (LCB, LCF, LCG) in the "
                        "table and CSV from the model origin (default), the AP or amidships "
                        "((AP + FP)/2); the JSON keeps body axes and states the origin as "
                        "x_origin")


def add_rho_argument(p):
    p.add_argument("--rho", type=number, default=None,
                   help="water density in t/m³ (default: a .3dm's document text "
                        "trihydro.rho, else %g, sea water)" % RHO_SEA)


def add_mass_arguments(p):
    """``--mass`` and ``--cog``: optional for argparse, since ``--loading`` replaces them
    (checked by :func:`trihydro.cli.common.load_from_args`)."""
    g = p.add_argument_group("load")
    g.add_argument("--mass", type=number, default=None, metavar="T",
                   help="mass of the loaded body (t)")
    g.add_argument("--cog", default=None, metavar="X,Y,Z",
                   help="its centre of gravity in body axes (m)")


def add_loading_arguments(p, required=False):
    """``--loading FILE``, ``--fluids fsm|shift``, ``--nominally-full F``, ``--fsm-trim``."""
    g = p.add_argument_group("loading condition (tanks and deadweight)")
    g.add_argument("--loading", metavar="FILE", default=None, required=required,
                   help="loading condition file (.toml or .json): light ship, deadweight "
                        "items and tank fills, in place of --mass/--cog")
    g.add_argument("--fluids", choices=("fsm", "shift"), default=None,
                   help="free fluids: fsm = solid at their upright centres with G raised by "
                        "the free-surface moments (IMO practice); shift = each fluid's "
                        "surface re-found at every heel and trim (default: the file's "
                        "[fluids] method, else fsm)")
    g.add_argument("--nominally-full", type=number, default=None, metavar="F",
                   help="tanks filled to at least this fraction have no free-surface effect "
                        "(default 0.98, IS Code Part B 3.1.2; 1 turns the rule off)")
    g.add_argument("--fsm-trim", default=None, metavar="equilibrium|level|DEG",
                   help="fsm: the trim at which the fluids' centres and i_T are taken "
                        "(default the equilibrium trim of the condition; level = 0)")


def add_parallel_arguments(p):
    """``--workers`` and ``--scheduler`` of a sweep: its items run through the batch
    runner (:func:`trihydro.batch.map_body`) instead of one after the other."""
    g = p.add_argument_group("parallel runs (the batch runner)")
    g.add_argument("--workers", type=int, default=None, metavar="N",
                   help="run the sweep's items in N worker processes (default: one after "
                        "the other in this process)")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS|local-dask",
                   help="run them on Dask: local-dask or tcp://host:8786 (trihydro[dask])")
    g.add_argument("--timeout", type=number, default=10.0, metavar="S",
                   help="seconds to wait for a Dask scheduler (default 10)")
