"""How finely NURBS are sampled: :class:`Resolution`, its presets and its CLI options.

:func:`parse_resolution` reads the ``--resolution`` / ``--tolerance`` / ``--max-edge``
spellings (presets, counts per knot span, ``key=value`` pairs with units);
:func:`add_resolution_arguments` and :func:`resolution_from_args` tie them to argparse.
"""
from __future__ import annotations

import math
import re

from ..errors import TrihydroError
from ..units import parse_length

#: Presets: (chord tolerance as a fraction of a component's thickness, largest turning
#: angle of one interval in degrees). The thickness is the smallest extent of the
#: component's bounding box (a hull's beam or depth, a sphere's diameter): the relative
#: volume error of a chordal mesh is about δ / thickness, whatever the length. "default"
#: gives a NURBS sphere's volume, waterplane area and BM within ~0.03 % and a Wigley
#: hull's within ~0.01 % (the error falls as δ ∝ h²).
PRESETS = {"coarse": (4e-4, 6.0), "medium": (1.5e-4, 3.0), "default": (3.5e-5, 1.5),
           "fine": (8e-6, 0.75)}
DEFAULT_REL_TOLERANCE, DEFAULT_MAX_ANGLE = PRESETS["default"]


class Resolution:
    """How finely surfaces are sampled.

    Parameters
    ----------
    tolerance : float, optional
        Absolute chord tolerance δ: the largest distance allowed between a surface and the
        chord of a grid interval (metres at the engine interface; the loader converts to
        model units). Default: ``rel_tolerance`` × the component's thickness.
    rel_tolerance : float
        Chord tolerance relative to the component's thickness (the smallest extent of its
        bounding box), used when ``tolerance`` is None.
    max_angle : float
        Largest turning angle (degrees) of a surface or edge over one interval. It keeps
        slender round parts (a long tank, a brace) as accurate, relatively, as big ones:
        the relative chord error is about θ²/8 whatever the size.
    max_edge : float, optional
        Longest grid interval allowed (metres), on top of the tolerance.
    min_per_span : int
        Fewest intervals in any knot span (a span of a degree-1 direction needs 1).
    u_count, v_count : int, optional
        Fixed number of intervals per knot span in u and v; they override ``tolerance``
        and ``max_edge`` for that direction. Edges with no grid face use the larger one.
    max_per_span : int
        Cap on the intervals per span (guards against a tiny tolerance).
    trimmed : {"auto", "uv", "render"}
        Curved trimmed faces: "auto" pulls the trim back to (u, v) and falls back to the
        render mesh saved in the file; "uv" never uses the render mesh; "render" prefers it.
    max_triangles : int, optional
        Budget of one component's sampling (default
        :data:`trihydro.limits.MAX_TRIANGLES`): the triangle count is estimated from the
        planned grids before any point is made, and more is an error that gives it.
    """

    __slots__ = ("tolerance", "rel_tolerance", "max_angle", "max_edge", "min_per_span",
                 "u_count", "v_count", "max_per_span", "trimmed", "max_triangles")

    def __init__(self, tolerance=None, rel_tolerance=DEFAULT_REL_TOLERANCE,
                 max_angle=DEFAULT_MAX_ANGLE, max_edge=None, min_per_span=1, u_count=None,
                 v_count=None, max_per_span=2000, trimmed="auto", max_triangles=None):
        """Options as given, checked (a TrihydroError lists every bad one)."""
        self.tolerance = None if tolerance is None else float(tolerance)
        self.rel_tolerance = float(rel_tolerance)
        self.max_angle = float(max_angle)
        self.max_edge = None if max_edge is None else float(max_edge)
        self.min_per_span = int(min_per_span)
        self.u_count = None if u_count is None else int(u_count)
        self.v_count = None if v_count is None else int(v_count)
        self.max_per_span = int(max_per_span)
        self.trimmed = str(trimmed)
        from ..limits import MAX_TRIANGLES
        self.max_triangles = MAX_TRIANGLES if max_triangles is None else int(max_triangles)
        bad = []
        if self.tolerance is not None and not (self.tolerance > 0
                                               and math.isfinite(self.tolerance)):
            bad.append("tolerance must be > 0 (got %r)" % tolerance)
        if not self.rel_tolerance > 0:
            bad.append("rel_tolerance must be > 0 (got %r)" % rel_tolerance)
        if not 0 < self.max_angle <= 90:
            bad.append("max_angle must be in (0, 90] degrees (got %r)" % max_angle)
        if self.max_edge is not None and not (self.max_edge > 0
                                              and math.isfinite(self.max_edge)):
            bad.append("max_edge must be > 0 (got %r)" % max_edge)
        if self.min_per_span < 1:
            bad.append("min_per_span must be >= 1 (got %r)" % min_per_span)
        for k in ("u_count", "v_count"):
            val = getattr(self, k)
            if val is not None and val < 1:
                bad.append("%s must be >= 1 (got %r)" % (k, val))
        if self.max_triangles < 1:
            bad.append("max_triangles must be >= 1 (got %r)" % max_triangles)
        if self.trimmed not in ("auto", "uv", "render"):
            bad.append("trimmed must be auto, uv or render (got %r)" % trimmed)
        if bad:
            raise TrihydroError("resolution: " + "; ".join(bad))

    def chord_tolerance(self, size):
        """Chord tolerance δ for a component whose thickness is ``size``."""
        if self.tolerance is not None:
            return self.tolerance
        return self.rel_tolerance * max(float(size), 1e-300)

    def scaled(self, factor):
        """A copy with the lengths (tolerance, max_edge) multiplied by ``factor``.

        The loader uses it to turn metres into model units (factor = 1 / metres per unit).
        """
        d = self.as_dict()
        if d["tolerance"] is not None:
            d["tolerance"] *= factor
        if d["max_edge"] is not None:
            d["max_edge"] *= factor
        return Resolution(**d)

    def as_dict(self):
        """The options as a dict (keyword arguments of the constructor)."""
        return {k: getattr(self, k) for k in self.__slots__}

    def __eq__(self, other):
        """Equal options."""
        return isinstance(other, Resolution) and self.as_dict() == other.as_dict()

    def __repr__(self):
        """Resolution(the options that differ from the defaults)."""
        d = self.as_dict()
        base = Resolution().as_dict()
        return "Resolution(%s)" % ", ".join("%s=%r" % (k, v) for k, v in d.items()
                                            if v != base[k])


_KEYS = {"tol": "tolerance", "tolerance": "tolerance", "rel": "rel_tolerance",
         "rel_tolerance": "rel_tolerance", "angle": "max_angle", "max_angle": "max_angle",
         "max_edge": "max_edge", "max-edge": "max_edge",
         "min": "min_per_span", "min_per_span": "min_per_span", "u": "u_count",
         "u_count": "u_count", "v": "v_count", "v_count": "v_count",
         "max_per_span": "max_per_span", "trimmed": "trimmed",
         "max_triangles": "max_triangles"}


def parse_resolution(spec=None, tolerance=None, max_edge=None, max_triangles=None):
    """Build a :class:`Resolution` from CLI-style options.

    Parameters
    ----------
    spec : None, str, dict or Resolution
        ``--resolution``: a preset (``coarse``, ``medium``, ``default``, ``fine``), counts
        per knot span ``"U,V"`` / ``"UxV"`` / ``"N"``, or ``key=value`` pairs separated by
        commas or spaces (keys: tol, rel, max_edge, min, u, v, max_per_span, trimmed;
        lengths may carry a unit: ``tol=2mm``; ``angle`` is in degrees).
    tolerance, max_edge : float or str, optional
        ``--tolerance`` / ``--max-edge`` in metres (or with a unit suffix); they override
        the same keys of ``spec``.

    Returns
    -------
    Resolution
    """
    if isinstance(spec, Resolution):
        d = spec.as_dict()
    elif spec is None or (isinstance(spec, str) and not spec.strip()):
        d = Resolution().as_dict()
    elif isinstance(spec, dict):
        d = Resolution().as_dict()
        for k, v in spec.items():
            if k not in _KEYS:
                raise TrihydroError("resolution: unknown option %r (use %s)"
                                    % (k, ", ".join(sorted(set(_KEYS)))))
            d[_KEYS[k]] = v
    else:
        s = str(spec).strip().lower()
        d = Resolution().as_dict()
        counts = re.match(r"^(\d+)\s*(?:[x,*]\s*(\d+))?$", s)
        if s in PRESETS:
            d["rel_tolerance"], d["max_angle"] = PRESETS[s]
        elif counts:
            d["u_count"] = int(counts.group(1))
            d["v_count"] = int(counts.group(2) or counts.group(1))
        else:
            if not re.sub(r"[,\s;]+", "", s):
                raise TrihydroError("resolution: %r holds no option; use a preset (%s), "
                                    "counts per span like 16,8, or key=value pairs"
                                    % (spec, ", ".join(PRESETS)))
            for item in re.split(r"[,\s;]+", s):
                if not item:
                    continue
                if "=" not in item:
                    raise TrihydroError(
                        "resolution: cannot read %r in %r; use a preset (%s), counts per "
                        "span like 16,8, or key=value pairs like tol=2mm,max_edge=0.5"
                        % (item, spec, ", ".join(PRESETS)))
                k, v = item.split("=", 1)
                k = k.strip()
                if k not in _KEYS:
                    raise TrihydroError("resolution: unknown option %r in %r (use %s)"
                                        % (k, spec, ", ".join(sorted(set(_KEYS)))))
                key = _KEYS[k]
                if key in ("tolerance", "max_edge"):
                    d[key] = parse_length(v)
                elif key == "trimmed":
                    d[key] = v
                elif key in ("rel_tolerance", "max_angle"):
                    try:
                        d[key] = float(v)
                    except ValueError:
                        raise TrihydroError("resolution: %s needs a number (got %r)" % (k, v))
                else:
                    try:
                        d[key] = int(v)
                    except ValueError:
                        raise TrihydroError("resolution: %s needs a whole number (got %r)"
                                            % (k, v))
    base = Resolution().as_dict()
    for key, value, opt in (("tolerance", tolerance, "--tolerance"),
                            ("max_edge", max_edge, "--max-edge")):
        if value is None:
            continue
        if d[key] != base[key] and not isinstance(spec, Resolution):
            # Two values of one option: which one is used must not be a guess.
            raise TrihydroError("resolution: %r and %s %s both give the %s; give one"
                                % (spec, opt, value, key.replace("_", " ")))
        d[key] = parse_length(value)
    if max_triangles is not None:
        d["max_triangles"] = max_triangles
    return Resolution(**d)


def resolution_text(value):
    """A document's ``trihydro.resolution`` back as text: the user-text reader made numbers
    of ``8`` and lists of ``16,8``."""
    if isinstance(value, (list, tuple)):
        return ",".join(resolution_text(v) for v in value)
    if isinstance(value, float):
        return "%g" % value
    return str(value)


def add_resolution_arguments(parser):
    """Add ``--resolution``, ``--tolerance`` and ``--max-edge`` to an argparse parser."""
    parser.add_argument("--resolution", default=None,
                        help="NURBS sampling: a preset (%s), intervals per knot span U,V, "
                             "or key=value pairs (tol=, angle=, max_edge=, min=, u=, v=, "
                             "trimmed=)"
                             % ", ".join(PRESETS))
    parser.add_argument("--tolerance", default=None,
                        help="chord tolerance for NURBS sampling, metres or with a unit "
                             "(2mm); default %.3g x the component size" % DEFAULT_REL_TOLERANCE)
    parser.add_argument("--max-edge", dest="max_edge", default=None,
                        help="longest triangle edge along a surface, metres or with a unit")
    from ..limits import MAX_TRIANGLES
    parser.add_argument("--max-triangles", dest="max_triangles", type=int, default=None,
                        metavar="N",
                        help="most triangles the sampling of one component may make "
                             "(default %d); estimated before sampling" % MAX_TRIANGLES)
    return parser


def resolution_from_args(args):
    """:class:`Resolution` from the namespace of :func:`add_resolution_arguments`."""
    return parse_resolution(getattr(args, "resolution", None), getattr(args, "tolerance", None),
                            getattr(args, "max_edge", None), getattr(args, "max_triangles", None))
