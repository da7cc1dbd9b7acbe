"""The records of the stability results: a free-floating :class:`Equilibrium`
(:func:`trihydro.stability.equilibrium.solve_equilibrium`), and a GZ curve's points
(:class:`GZPoint`) and curve (:class:`GZResult`, its derived figures in ``summary``), as
:func:`trihydro.stability.gz.gz_curve` returns them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import note
from ..geometry.plane import Plane
from .criteria import GZCurve


@dataclass
class GZPoint:
    """One heel of a GZ curve (body axes; m, t, degrees).

    ``residual`` has ``force`` (|ρV − m|/m) and ``moment`` (|R1|, the trimming lever in m,
    zero to tolerance with free trim). ``deck_edge_height`` is the lowest height of the
    deck edge above the water (negative: immersed); ``downflooding`` the names of the
    downflooding points under water; ``dynamic`` the area under the curve from 0° (m·rad).
    """

    heel: float
    gz: float
    kn: float
    trim: float
    draft: float
    displacement: float
    volume: float
    cob: np.ndarray
    cog: np.ndarray
    plane: object
    gmt: float
    gml: float
    residual: dict
    iterations: int
    deck_edge_height: float = math.nan
    deck_edge_immersed: bool = False
    downflooding: list = field(default_factory=list)
    downflooding_heights: np.ndarray = None
    dynamic: float = math.nan
    marks: dict = field(default_factory=dict)

    def as_dict(self):
        return {"heel": self.heel, "gz": self.gz, "kn": self.kn, "trim": self.trim,
                "draft": self.draft, "displacement": self.displacement, "volume": self.volume,
                "cob": [float(x) for x in self.cob], "cog": [float(x) for x in self.cog],
                "waterplane": self.plane.as_dict(), "gmt": self.gmt, "gml": self.gml,
                "dynamic": self.dynamic, "deck_edge_height": self.deck_edge_height,
                "deck_edge_immersed": self.deck_edge_immersed,
                "downflooding": list(self.downflooding), "residual": dict(self.residual),
                "iterations": self.iterations, **self.marks}


@dataclass
class GZResult:
    """A GZ curve: the requested points (increasing heel) and its derived figures.

    ``summary`` holds ``list_angle`` (the equilibrium heel, 0 upright; signed, body
    axes), ``list_side`` ("starboard", "port" or None), ``loll``, ``areas_from``, ``gm0``
    (GM_T at the equilibrium heel from the hydrostatics, ``gm_upright`` at 0°),
    ``gm0_slope`` (the exact slope of the curve there), ``gz_max, theta_max, theta_v, area_30, area_40, area_theta_f,
    area_40_theta_f`` (m·rad), ``theta_f`` (first downflooding angle) with
    ``theta_f_point``, ``theta_d`` (deck-edge immersion), ``displacement``, ``mass``,
    ``kg``, ``trim_mode``, ``evaluations``. Angles in degrees; ``None`` where undefined
    (beyond the computed range, or no such point). The angles and areas are read on the
    side of the list (``side`` = −1: to port, as magnitudes; ``theta_*_heel`` then give
    the signed heels); ``theta_f_other_side`` is the first opening to go under heeling
    the other way (signed heel and point), if the curve goes there.
    """

    points: list
    summary: dict
    load: dict
    rho: float
    x_ref: float
    trim_mode: str
    notes: list = field(default_factory=list)
    curve_points: list = field(default_factory=list, repr=False)
    upright: object = field(default=None, repr=False)
    side: int = 1
    #: (sweep, solutions by heel, trim) of the computation, for angles refined on the
    #: exact curve after it (:mod:`trihydro.stability.search`: ``immersion_on_curve`` ...); not pickled.
    sweep: object = field(default=None, repr=False, compare=False)

    def __getstate__(self):
        state = dict(self.__dict__)
        state["sweep"] = None
        return state

    @property
    def heel(self):
        return np.array([p.heel for p in self.points])

    @property
    def gz(self):
        return np.array([p.gz for p in self.points])

    @property
    def kn(self):
        return np.array([p.kn for p in self.points])

    def equilibrium_point(self):
        """The :class:`GZPoint` of the condition's own equilibrium: at the list (or the
        angle of loll) when the body lists and its equilibrium heel was found, else the
        0° point."""
        phi = self.summary.get("list_angle") or 0.0
        if phi and self.summary.get("list_side") is not None:
            for p in self.curve_points:
                if p.heel == phi:
                    return p
        return self.upright

    def side_curve(self):
        """(heel, gz) arrays on the side of the list, increasing: φ' = s φ, GZ' = s GZ with
        s = ``side`` (−1 when the body lists to port)."""
        h = self.side * np.array([p.heel for p in self.curve_points])
        g = self.side * np.array([p.gz for p in self.curve_points])
        o = np.argsort(h, kind="stable")
        return h[o], g[o]

    def curve(self):
        """:class:`~trihydro.stability.criteria.GZCurve` of the computed curve (0° included),
        on the side of the list (:meth:`side_curve`), with the list angle as a magnitude."""
        s = self.summary
        h, g = self.side_curve()
        return GZCurve(heel_deg=h, gz=g, gm0=s["gm0"], theta_f=s["theta_f"],
                       theta_d=s["theta_d"], displacement=s["displacement"],
                       list_angle=abs(s.get("list_angle") or 0.0),
                       theta_v=s.get("theta_v"), floods_at_end=bool(s.get("floods_at_end")))

    def rows(self):
        """Table rows: heel, gz, kn, trim, draft, displacement, dynamic, flags, plane."""
        out = []
        for p in self.points:
            out.append({"heel": p.heel, "gz": p.gz, "kn": p.kn, "trim": p.trim,
                        "draft": p.draft, "displacement": p.displacement,
                        "lcb": float(p.cob[0]), "tcb": float(p.cob[1]), "vcb": float(p.cob[2]),
                        "dynamic": p.dynamic, "deck_edge": p.deck_edge_immersed,
                        "downflooding": " ".join(p.downflooding) if p.downflooding else "-",
                        "residual_force": p.residual["force"],
                        "residual_moment": p.residual["moment"], **p.marks,
                        "waterplane": p.plane.as_dict()})
        return out

    def as_dict(self):
        return {"points": [p.as_dict() for p in self.points], "summary": dict(self.summary),
                "load": self.load, "rho": self.rho, "x_ref": self.x_ref,
                "trim_mode": self.trim_mode, "notes": list(self.notes)}


@dataclass
class Equilibrium:
    """A free-floating equilibrium.

    Attributes (body axes; m, t, degrees)
    -------------------------------------
    plane : Plane
        The waterplane (point, upward normal).
    draft : float
        Draft at ``x_ref`` (NaN for a vertical plane).
    heel, trim : float
    displacement, volume : float
    cob : ndarray, shape (3,)
        Centre of buoyancy B.
    cog : ndarray, shape (3,)
        Centre of gravity G of the load at this plane.
    mass : float
    gmt, gml : float
        GM_T = I_T/V − (G − B)·k, GM_L = I_L/V − (G − B)·k, about the plane's own axes
        (less the load's free-surface virtual rise, if it gives one).
    residual : dict
        ``force``: |ρV − m|/m; ``moment``: |(B − G) × k| (m, the lever of the residual
        moment; times Δ for t·m).
    iterations : int
        Tilt (Newton) iterations; ``evaluations`` counts the kernel calls.
    hydrostatics : Hydrostatics
        The full report at the final plane.
    load : dict
        The load's description.
    stable : bool
        The GM matrix at the equilibrium is positive definite.
    energy : float
        U = (G − B)·k (m): the potential energy per unit weight, which the solver
        minimises; between equilibria of one load, the lower is the more stable.
    rho, x_ref : float
    notes : list of str
    marks : dict
        Draft marks (m, :func:`trihydro.hydro.references.draft_marks`): ``draft_ap``,
        ``draft_fp``, ``draft_mid``, ``draft_lcf``, ``trim_by_stern_m``.
    perpendiculars : dict
        ``ap``, ``fp``, ``lpp`` (m) and where they came from.
    equilibria : list of dict
        From an unstable start, every equilibrium the heel search found: ``heel``,
        ``trim`` (deg), ``stable`` and ``refined`` (solved free-floating, else the heel of
        the GZ zero at the start's trim); empty otherwise.
    """

    plane: Plane
    draft: float
    heel: float
    trim: float
    displacement: float
    volume: float
    cob: np.ndarray
    cog: np.ndarray
    mass: float
    gmt: float
    gml: float
    residual: dict
    iterations: int
    evaluations: int
    hydrostatics: object
    load: dict
    rho: float
    x_ref: float
    stable: bool
    energy: float
    notes: list = field(default_factory=list)
    equilibria: list = field(default_factory=list)
    marks: dict = field(default_factory=dict)
    perpendiculars: dict = field(default_factory=dict)

    @property
    def capsized(self):
        """The attitude is capsized: |heel| > 90° (upside down) or |trim| > 60°."""
        return is_capsized(self.heel, self.trim)

    def as_row(self):
        """Flat row for tables: attitude, B, GM, residuals."""
        return {"draft": self.draft, "heel": self.heel, "trim": self.trim,
                "displacement": self.displacement, "volume": self.volume,
                "lcb": float(self.cob[0]), "tcb": float(self.cob[1]), "vcb": float(self.cob[2]),
                "lcg": float(self.cog[0]), "tcg": float(self.cog[1]), "vcg": float(self.cog[2]),
                "gmt": self.gmt, "gml": self.gml,
                "residual_force": self.residual["force"],
                "residual_moment": self.residual["moment"],
                "iterations": self.iterations, **self.marks,
                "waterplane": self.plane.as_dict()}

    def as_dict(self):
        """The public JSON object (see docs/stability.md)."""
        return {"draft": self.draft, "heel": self.heel, "trim": self.trim,
                "displacement": self.displacement, "volume": self.volume,
                "cob": [float(x) for x in self.cob], "cog": [float(x) for x in self.cog],
                "mass": self.mass, "waterplane": self.plane.as_dict(),
                "gmt": self.gmt, "gml": self.gml, "stable": self.stable,
                "capsized": self.capsized,
                "residual": dict(self.residual), "iterations": self.iterations,
                "evaluations": self.evaluations, "rho": self.rho, "x_ref": self.x_ref,
                "load": self.load, "hydrostatics": self.hydrostatics.as_row(),
                "equilibria": [dict(e) for e in self.equilibria],
                **self.marks, "perpendiculars": dict(self.perpendiculars),
                "notes": list(self.notes)}


#: Beyond these heel and trim angles (deg) an equilibrium is capsized (upside down).
CAPSIZE_HEEL, CAPSIZE_TRIM = 90.0, 60.0


def is_capsized(heel, trim):
    """|heel| > :data:`CAPSIZE_HEEL` or |trim| > :data:`CAPSIZE_TRIM` (deg)."""
    return abs(heel) > CAPSIZE_HEEL or abs(trim) > CAPSIZE_TRIM


def capsize_note(notes, heel, trim, cog, stable):
    """Say that the equilibrium at heel, trim (deg) is capsized, whatever the start was."""
    note(notes, "the equilibrium found is capsized: heel %.4f deg, trim %.4f deg (beyond "
         "%g deg of heel the body floats upside down, beyond %g deg of trim on end); it is "
         "%s in that inverted attitude; if an upright equilibrium was expected, check the "
         "mass and the centre of gravity (%.4g, %.4g, %.4g) m (LCG, TCG, VCG)"
         % (heel, trim, CAPSIZE_HEEL, CAPSIZE_TRIM, "stable" if stable else "not stable",
            cog[0], cog[1], cog[2]))


def describe_load(load):
    """``load.describe()`` if it has one, else ``{"method": <the load's class name>}``."""
    d = getattr(load, "describe", None)
    if callable(d):
        return d()
    return {"method": type(load).__name__}


def equilibria_items(eqs):
    """The equilibria of a heel search (``Equilibrium.equilibria``) as text, "heel ... deg,
    trim ... deg (stable)", each attitude once: two zeros of the search may refine to
    one."""
    items = ["heel %.4f deg, trim %.4f deg (%s)" % (
        plain_angle(e["heel"]), plain_angle(e["trim"]),
        "stable" if e["stable"] else "unstable") for e in eqs]
    return list(dict.fromkeys(items))


def plain_angle(angle):
    """An angle as printed to 4 decimals, without a negative zero ("-0.0000")."""
    return round(float(angle), 4) + 0.0
