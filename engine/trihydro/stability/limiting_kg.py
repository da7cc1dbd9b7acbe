"""Limiting KG (maximum VCG) against displacement, for a criteria set.

For a displacement Δ and a trim θ (of the upright condition), the limiting KG is the
largest height of G above the baseline at which every criterion of the set passes. G is
placed at

    G = (x_G, 0, KG),   x_G = x_B − tan θ · (KG − z_B),

where B = (x_B, 0, z_B) is the centre of buoyancy of the upright plane of normal
k = (−sin θ, 0, cos θ) that displaces Δ/ρ: G then lies on the vertical through B, so the
free-floating condition has exactly the trim θ at heel 0. At each trial KG the GZ curve
is computed in full (free trim, LCG held, as :func:`~trihydro.stability.gz.gz_curve`)
and the criteria are evaluated on it; the answer is found by bisection on KG over that
verdict, to ``tol`` (default 1 mm).

Bracketing. A GZ curve at one KG predicts the curve at another to first order,
GZ(φ; KG′) ≈ GZ(φ; KG) − (KG′ − KG) sin φ, GM0′ = GM0 − (KG′ − KG) (exact at fixed trim,
where the attitude does not depend on KG). The bisection on that cheap prediction gives
an estimate; full curves 2 cm either side (widened by doubling until one passes and one
fails) then bracket the answer, and the bisection on full curves closes it. The verdict is
assumed to change once over the bracket (each of GZ, the areas and GM0 falls as KG
rises); a criterion that is not monotone in KG (the angle of GZmax can be) may in
principle pass again above the answer.

Criteria that cannot be evaluated (no weather input, say) do not enter the verdict; the
row lists them. Without any failure up to ``kg_max`` (default: the top of the hulls) the
row reports that bound with ``governing = None`` and a note; a set that fails even with G
at ``kg_min`` (default the baseline, 0) gives ``kg = None``.

:func:`limiting_kg_point` is a pure function of (body, displacement, trim, criteria,
options), so a batch runner can map it over processes; :func:`limiting_kg` maps it
over a grid.
"""
from __future__ import annotations

import contextlib
import functools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Tuple

import numpy as np

from ..errors import TrihydroError, muted, note
from ..constants import DEFAULT_HEELS, RHO_SEA
from .criteria import GZCurve, evaluate, load_criteria, load_weather
from .equilibrium import Counter, check_mass, normal_rad, solve_offset
from .loads import FixedWeight

#: Keys of the weather input that depend on the load: the sweep supplies them at each KG.
WEATHER_LOAD_KEYS = ("kg", "gm", "displacement")


@dataclass(frozen=True)
class LimitingKGOptions:
    """Options of a limiting-KG computation (all but the grid).

    Attributes
    ----------
    rho : float
        Water density (t/m³).
    heels : tuple of float
        Heels (deg) of each GZ curve (default 0:90:1, as ``trihydro criteria``).
    weather : mapping, path or None
        Weather-criterion input: the ship's (wind, bilge, roll); a ``[ship]`` value of one
        loading condition (Δ, KG, GM, d, C_B, L_wl, B) is refused, as each trial's own
        are taken from its hydrostatics (:func:`weather_without_load`).
    downflooding : tuple of (name, (3,))
        Downflooding points (θf).
    deck_edge : "auto", None or (N, 3) array
        As :func:`~trihydro.stability.gz.gz_curve`.
    tol : float
        Width of the final KG bracket (m).
    kg_min, kg_max : float, optional
        Search range of KG (m); default 0 (the baseline) and the top of the hulls.
    x_ref : float, optional
        Station of the reported drafts.
    """

    rho: float = RHO_SEA
    heels: Tuple[float, ...] = DEFAULT_HEELS
    weather: Any = None
    downflooding: Tuple[Any, ...] = ()
    deck_edge: Any = "auto"
    tol: float = 1e-3
    kg_min: Optional[float] = None
    kg_max: Optional[float] = None
    x_ref: Optional[float] = None
    #: The weather file's name in the notes when ``weather`` is a mapping read from one.
    weather_name: Optional[str] = None


@dataclass
class LimitingKGRow:
    """One (displacement, trim) of the limiting-KG curve.

    ``kg`` is the largest passing KG (m), within ``tol`` below the true limit, or ``None``
    when the set fails at ``kg_min``; ``governing`` the id of the criterion that fails just
    above it (``None`` when nothing failed up to ``kg_max``); ``lcg`` the x of G at ``kg``;
    ``gm0`` GM0 there; ``margins`` each criterion's margin at ``kg``; ``failing`` the ids
    failing at ``kg + tol``; ``not_evaluated`` the ids that could not be evaluated;
    ``curves`` the number of GZ curves computed.
    """

    displacement: float
    trim: float
    kg: Optional[float]
    governing: Optional[str]
    lcg: Optional[float] = None
    gm0: Optional[float] = None
    kg_bracket: Tuple[Optional[float], Optional[float]] = (None, None)
    margins: dict = field(default_factory=dict)
    failing: list = field(default_factory=list)
    not_evaluated: list = field(default_factory=list)
    curves: int = 0
    notes: list = field(default_factory=list)

    def as_dict(self):
        return {"displacement": self.displacement, "trim": self.trim, "kg": self.kg,
                "governing": self.governing, "lcg": self.lcg, "gm0": self.gm0,
                "kg_bracket": list(self.kg_bracket), "margins": dict(self.margins),
                "failing": list(self.failing), "not_evaluated": list(self.not_evaluated),
                "curves": self.curves, "notes": list(self.notes)}


def upright_buoyancy(body, displacement, trim=0.0, rho=RHO_SEA):
    """Centre of buoyancy (3,) of the heel-0 plane at ``trim`` (deg) displacing Δ/ρ."""
    ev = Counter(body)
    check_mass(body, float(displacement), rho, what="limiting KG displacement",
               volume=ev.body_volume)
    k = normal_rad(0.0, math.radians(trim))
    _, st = solve_offset(ev, k, float(displacement) / rho, 0.0)
    return np.asarray(st.cob, dtype=float)


def weather_ship_data(body, res, rho):
    """Ship data of the weather criterion from the condition of a GZ result ``res``
    (:func:`trihydro.stability.windage.condition_weather`, without the model's windage)."""
    from .windage import condition_weather
    return condition_weather(body, res, rho, windage=False)["defaults"]


def weather_condition_keys(weather, name=None):
    """(the weather input as a mapping, its name, its ``[ship]`` keys of one loading
    condition: :data:`~.criteria.weather.CONDITION_KEYS` it gives)."""
    from .criteria.weather import CONDITION_KEYS
    if isinstance(weather, dict):
        data, name = weather, name or "<weather>"
    else:
        from .criteria.files import read_file
        data, name = read_file(weather), Path(weather).name
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    ship = data.get("ship")
    return data, name, [k for k in CONDITION_KEYS if isinstance(ship, dict) and k in ship]


def weather_without_load(weather, name=None):
    """The weather input as a mapping, for trials at many displacements and KGs.

    Raises
    ------
    TrihydroError
        A ``[ship]`` value of one loading condition (Δ, KG, GM, d, C_B, L_wl, B): the
        limiting KG is judged at every trial, each with its own from its hydrostatics
        (one condition's draught at every displacement would be a wrong weather input).
    """
    if weather is None:
        return None
    data, name, keys = weather_condition_keys(weather, name)
    if keys:
        raise TrihydroError(
            "%s: [ship] %s describe one loading condition, and the limiting KG is judged "
            "at every trial displacement and KG: remove them (each trial's own are taken "
            "from its hydrostatics)" % (name, ", ".join(keys)))
    return data


class _Trial:
    """GZ curves and verdicts at trial KGs for one (displacement, trim)."""

    def __init__(self, body, displacement, trim, rules, options):
        self.body, self.mass, self.trim = body, float(displacement), float(trim)
        self.rules, self.opt = rules, options
        self.cob = upright_buoyancy(body, self.mass, self.trim, options.rho)
        self.tan = math.tan(math.radians(self.trim))
        self.weather = weather_without_load(options.weather, options.weather_name)
        # The file's own name in the weather notes (the mapping read from it has none).
        w = options.weather
        self.weather_name = (options.weather_name if w is None or isinstance(w, dict)
                             else Path(w).name)
        self.curves = 0
        self.notes = []
        self.ship = None             # weather ship data less kg/gm (from the first curve)
        self.deck = options.deck_edge

    def lcg(self, kg):
        return float(self.cob[0] - self.tan * (kg - self.cob[2]))

    def full(self, kg):
        """(verdict, results, GZResult) with G at (lcg(kg), 0, kg)."""
        from .gz import gz_curve
        with muted():
            res = gz_curve(self.body, FixedWeight(self.mass, [self.lcg(kg), 0.0, kg]),
                           self.opt.heels, rho=self.opt.rho,
                           downflooding=list(self.opt.downflooding),
                           deck_edge=self.deck, x_ref=self.opt.x_ref, open_edges="end")
        self.curves += 1
        if self.ship is None and self.weather is not None:
            self.ship = weather_ship_data(self.body, res, self.opt.rho)
        out = self._judge(res.curve(), kg)
        return out + (res,)

    def _judge(self, curve, kg, quiet=True):
        """(verdict, results) of the criteria on ``curve`` with G at ``kg``; the notes of
        the criteria (the weather tables' range, ...) only when not ``quiet``: a trial
        KG's are alike, and the answer's are logged once."""
        with (muted() if quiet else contextlib.nullcontext()):
            winput = None
            if self.weather is not None:
                wd = dict(self.ship or {})
                wd.update(kg=kg, gm=curve.gm0, displacement=curve.displacement)
                winput = load_weather(self.weather, wd, name=self.weather_name)
            results = evaluate(self.rules, curve, weather=winput)
        verdict = not any(r.passed is False for r in results)
        return verdict, results

    def say(self, res, kg):
        """Log, once, the criteria's notes on the GZResult ``res`` at ``kg`` (the answer)."""
        self._judge(res.curve(), kg, quiet=False)

    def predicted(self, base_res, base_kg, kg):
        """Verdict at ``kg`` on the first-order shift of the curve computed at base_kg."""
        c = base_res.curve()
        d = kg - base_kg
        gz = c.gz - d * np.sin(np.radians(c.heel_deg))
        shifted = GZCurve(c.heel_deg, gz, gm0=None if c.gm0 is None else c.gm0 - d,
                          theta_f=c.theta_f, theta_d=c.theta_d, displacement=c.displacement,
                          floods_at_end=c.floods_at_end)
        return self._judge(shifted, kg)[0]


#: The finest KG resolution (m): below it the bisection would only chase round-off.
MIN_TOL = 1e-6
#: The first step (m) of the search for full curves either side of the predicted KG
#: (doubled until one passes and one fails).
BRACKET_STEP = 0.02


def kg_search_range(body, options):
    """(kg_min, kg_max) of the search: the options' or the baseline (0) and the top of
    the hulls."""
    kg_min = 0.0 if options.kg_min is None else float(options.kg_min)
    kg_max = (float(max(c.vertices[:, 2].max() for c in body.hulls))
              if options.kg_max is None else float(options.kg_max))
    return kg_min, kg_max


def _halvings(width, tol):
    """Steps of :func:`_bisect` that bring a bracket of ``width`` to ``tol``."""
    n = 0
    while width > tol * (1.0 - 1e-9):       # generous with the round-off: a bound
        width *= 0.5
        n += 1
    return n


def max_curves(kg_min, kg_max, tol):
    """The most full GZ curves :func:`limiting_kg_point` computes over [kg_min, kg_max]
    to ``tol``, whatever the verdicts: an upper bound known before the first curve.

    The first curve; the search either side of the prediction (one curve below, then
    j + 1 above at offsets 2 cm (2^(j+1) - 1), the last of them before kg_max at
    2 cm (2^j - 1) < kg_max - kg_min; or the same count below, failing first); the
    bisection of the last bracket, at most 2 cm 2^max(j, 1) and the range wide; and one
    more step for the round-off of the midpoints. Its worst case is about
    2 log2(range / 2 cm) + log2(2 cm / tol) (25 over 10 m to 1 mm); a prediction near
    the answer takes some 9.
    """
    r = float(kg_max) - float(kg_min)
    if not r > 0:
        return 1        # the point refuses the range at once
    j = 0
    while BRACKET_STEP * (2.0 ** (j + 1) - 1.0) < r * (1.0 + 1e-9):
        j += 1
    return j + 3 + _halvings(min(BRACKET_STEP * 2.0 ** max(j, 1), r), tol) + 1


def _bisect(pred, lo, hi, tol):
    """Largest x in [lo, hi] with pred(x) true, to tol, given pred(lo) and not pred(hi).

    It stops too when the bracket no longer shrinks (adjacent floats)."""
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            break
        if pred(mid):
            lo = mid
        else:
            hi = mid
    return lo, hi


def limiting_kg_point(body, displacement, trim=0.0, criteria=None, options=None):
    """Limiting KG at one displacement and trim.

    Parameters
    ----------
    body : Body
    displacement : float
        Δ (t).
    trim : float
        Trim of the upright condition (deg, > 0 bow down).
    criteria : CriteriaSet, path, mapping or None
        As :func:`~trihydro.stability.criteria.load_criteria` (None: the 2008 IS Code).
    options : LimitingKGOptions, optional

    Returns
    -------
    LimitingKGRow
    """
    opt = options or LimitingKGOptions()
    if not (opt.tol > 0 and math.isfinite(opt.tol)):
        raise TrihydroError("limiting KG: the tolerance must be a positive length (got %r)"
                            % opt.tol)
    if opt.tol < MIN_TOL:
        raise TrihydroError("limiting KG: the tolerance %g m is below %g m, finer than "
                            "any KG means" % (opt.tol, MIN_TOL))
    if not (math.isfinite(trim) and abs(trim) < 45.0):
        raise TrihydroError("limiting KG: the trim must be within (-45, 45) deg (got %r)"
                            % trim)
    rules = load_criteria(criteria)
    t = _Trial(body, displacement, trim, rules, opt)
    kg_min, kg_max = kg_search_range(body, opt)
    if not kg_max > kg_min:
        raise TrihydroError("limiting KG: kg_max %.6g must be above kg_min %.6g"
                            % (kg_max, kg_min))
    row = LimitingKGRow(displacement=float(displacement), trim=float(trim), kg=None,
                        governing=None)
    cache = {}

    def full(kg):
        kg = float(kg)
        if kg not in cache:
            cache[kg] = t.full(kg)
        return cache[kg]

    # A first full curve with G half a metre above B, and the answer predicted from it by
    # the first-order shift; then full curves either side of the prediction.
    kg0 = min(max(float(t.cob[2]) + 0.5, kg_min), kg_max)
    r0 = full(kg0)[2]
    if t.predicted(r0, kg0, kg_min):
        est = 0.5 * sum(_bisect(lambda kg: t.predicted(r0, kg0, kg), kg_min, kg_max,
                                max(opt.tol, 1e-4)))
    else:
        est = kg_min
    lo = hi = None
    step = BRACKET_STEP
    a = est - step
    while lo is None:
        a = max(a, kg_min)
        if full(a)[0]:
            lo = a
        elif a <= kg_min:
            res = full(kg_min)[1]
            row.failing = [r.id for r in res if r.passed is False]
            fm = {r.id: r.margin or 0.0 for r in res if r.passed is False}
            row.governing = min(row.failing, key=lambda i: fm[i]) if row.failing else None
            row.kg_bracket = (None, kg_min)
            row.not_evaluated = [r.id for r in res if r.passed is None]
            row.curves = t.curves
            t.say(full(kg_min)[2], kg_min)
            row.notes = t.notes + list(full(kg_min)[2].notes) + [
                "the criteria fail even with G at KG = %.4g m (%s)"
                % (kg_min, ", ".join(row.failing))]
            return row
        else:
            hi = a
            step *= 2
            a = est - step
    step = BRACKET_STEP
    b = max(est, lo) + step
    while hi is None:
        b = min(b, kg_max)
        if not full(b)[0]:
            hi = b
        elif b >= kg_max:
            break
        else:
            lo = b
            step *= 2
            b = lo + step
    if hi is None:
        lo = hi = kg_max
    else:
        lo, hi = _bisect(lambda kg: full(kg)[0], lo, hi, opt.tol)
    passed, results, res = full(lo)
    row.kg = float(lo)
    row.kg_bracket = (float(lo), float(hi))
    row.lcg = t.lcg(lo)
    row.gm0 = float(res.summary["gm0"])
    row.margins = {r.id: r.margin for r in results if r.passed is not None}
    row.not_evaluated = [r.id for r in results if r.passed is None]
    if hi > lo:
        row.failing = [r.id for r in full(hi)[1] if r.passed is False]
        if row.failing:
            fail_margins = {r.id: r.margin for r in full(hi)[1] if r.passed is False}
            # Several failing together: the one furthest out of its limit governs.
            row.governing = min(row.failing, key=lambda i: fail_margins[i]
                                if fail_margins[i] is not None else 0.0)
    else:
        t.notes.append("every criterion passes up to KG = %.4g m (the top of the search "
                       "range)" % kg_max)
    row.curves = t.curves
    # The notes of the curve at the answer (the trial curves' are alike), logged once.
    t.say(res, lo)
    row.notes = list(t.notes) + list(res.notes)
    for n in res.notes:
        note(None, "limiting KG at %.6g t, trim %g deg: %s" % (row.displacement, row.trim, n))
    return row


def _grid_point(dt, body, criteria, options):
    # Module level (picklable) for process pools.
    return limiting_kg_point(body, dt[0], dt[1], criteria, options)


@dataclass
class LimitingKGResult:
    """Rows of a limiting-KG sweep (displacement-major order) and the set's source."""

    rows: list
    criteria: str
    options: LimitingKGOptions

    def as_dict(self):
        return {"criteria": self.criteria, "rows": [r.as_dict() for r in self.rows],
                "rho": self.options.rho, "tol": self.options.tol}


def limiting_kg(body, displacements, trims=(0.0,), criteria=None, options=None, map=map):
    """Limiting KG over a grid of displacements (t) and trims (deg).

    ``map`` is any ``map``-like callable (``concurrent.futures.Executor.map``) applied to
    :func:`limiting_kg_point` over the grid, displacement-major.

    Returns
    -------
    LimitingKGResult
    """
    opt = options or LimitingKGOptions()
    weather_without_load(opt.weather, opt.weather_name)     # refused before any work
    rules = load_criteria(criteria)
    ds = [float(d) for d in np.atleast_1d(displacements)]
    ts = [float(x) for x in np.atleast_1d(trims)]
    if not ds or not ts:
        raise TrihydroError("limiting KG: give at least one displacement and one trim")
    grid = [(d, x) for d in ds for x in ts]
    work = functools.partial(_grid_point, body=body, criteria=rules, options=opt)
    rows = list(map(work, grid))
    return LimitingKGResult(rows=rows, criteria=rules.source, options=opt)
