"""Criteria files and their evaluation on a GZ curve.

A criteria file (TOML or JSON, see ``docs/criteria.md``) lists checks built from the
primitives of :data:`PRIMITIVES`; :func:`load_criteria` validates it and
:func:`evaluate` runs it.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from ...errors import TrihydroError
from .curve import (DEG, GZCurve, angle_of_vanishing_stability, area_under, equilibrium_heel,
                    first_peak, gz_max, gz_max_between, _check_range,
                    CurveRangeError)
from .files import is_number as _is_number, read_file as _read_file, type_name as _type_name
from .weather import (GUST_FACTOR, PHI2_MAX, WeatherInput, load_weather, weather_criterion)

__all__ = ["CriterionResult", "CriteriaResults", "CriteriaSet", "Criterion",
           "load_criteria", "evaluate", "results_to_rows", "overall_pass",
           "BUNDLED_CRITERIA", "PRIMITIVES", "SYMBOLS"]

BUNDLED_CRITERIA = Path(__file__).resolve().parent.parent.parent / "data" / "is2008.toml"

PRIMITIVES = ("area", "gz_at", "angle_of_max", "gm0", "heel_from_arm", "weather")
#: Symbols a bound may name. theta_f, theta_d absent -> +inf; phi* need weather input.
SYMBOLS = ("theta_f", "theta_max", "theta_v", "theta_d", "phi0", "phi1", "phi2")
_WEATHER_SYMBOLS = ("phi0", "phi1", "phi2")

Number = Union[int, float]


_SYMBOL_RE = re.compile(
    r"^\s*(?:(?P<k>[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*\*\s*)?(?P<s>[a-z_][a-z0-9_]*)\s*$")

_COMMON = ("id", "type", "description", "reference", "unit", "compare")
#: Per primitive: (required keys, optional keys).
_KEYS = {
    "area": (("from", "to", "required"), ()),
    "gz_at": (("angle", "required"), ("mode", "upto")),
    "angle_of_max": (("required",), ("peak", "prominence")),
    "gm0": (("required",), ()),
    "heel_from_arm": (("required",), ("arm", "moment", "law")),
    "weather": (("check",), ("required", "ratio")),
}
_UNITS = {"area": "m·rad", "gz_at": "m", "angle_of_max": "deg", "gm0": "m",
          "heel_from_arm": "deg"}
_SENSE = {"area": ">=", "gz_at": ">=", "angle_of_max": ">=", "gm0": ">=",
          "heel_from_arm": "<="}
_CHOICES = {("gz_at", "mode"): ("at_or_beyond", "at"),
            ("angle_of_max", "peak"): ("global", "first"),
            ("heel_from_arm", "law"): ("constant", "cos"),
            ("weather", "check"): ("areas", "phi0")}
_WEATHER_PARAMS = ("gust_factor", "phi2_max")

Bound = Tuple[Tuple[float, Optional[str]], ...]


@dataclass
class Criterion:
    """One validated check of a criteria file.

    ``params`` holds the primitive's keys; angle bounds are normalised to tuples of
    ``(factor, symbol)`` items (``symbol`` ``None`` for a plain number, then ``factor``
    is the number), whose minimum is the bound.
    """

    id: str
    type: str
    description: str
    reference: str
    unit: str
    compare: str
    params: Dict[str, Any]
    index: int = 0


@dataclass
class CriteriaSet:
    """A validated criteria file: its checks and the weather-criterion parameters."""

    name: str
    source: str
    criteria: List[Criterion]
    gust_factor: float = GUST_FACTOR
    phi2_max: float = PHI2_MAX

    def __iter__(self):
        return iter(self.criteria)

    def __len__(self):
        return len(self.criteria)


def _parse_bound(value, where):
    """Number, symbol string ("theta_f", "0.8*theta_d") or non-empty list of them."""
    items = value if isinstance(value, list) else [value]
    if isinstance(value, list) and not value:
        raise TrihydroError(f"{where} must not be an empty list")
    out = []
    for item in items:
        if _is_number(item):
            out.append((float(item), None))
        elif isinstance(item, str):
            m = _SYMBOL_RE.match(item)
            if not m or m.group("s") not in SYMBOLS:
                raise TrihydroError(
                    f'{where}: unknown symbol {item!r} (known: {", ".join(SYMBOLS)}, '
                    f'optionally as "factor*symbol")')
            factor = float(m.group("k") or 1.0)
            if factor <= 0.0:
                raise TrihydroError(f"{where}: the factor in {item!r} must be positive")
            out.append((factor, m.group("s")))
        else:
            raise TrihydroError(
                f"{where} must be a number (deg), a symbol or a list of them, got "
                f"{_type_name(item)}")
    return tuple(out)


def _validate(data, name):
    if not isinstance(data, Mapping):
        raise TrihydroError(f"{name}: the top level must be a table")
    for key in data:
        if key not in ("meta", "weather", "criterion"):
            raise TrihydroError(
                f'{name}: unknown top-level key "{key}" (expected "meta", "weather", '
                f'"criterion")')
    meta = data.get("meta", {})
    if not isinstance(meta, Mapping):
        raise TrihydroError(f'{name}: "meta" must be a table')
    wparams = data.get("weather", {})
    if not isinstance(wparams, Mapping):
        raise TrihydroError(f'{name}: "weather" must be a table')
    for key, v in wparams.items():
        if key not in _WEATHER_PARAMS:
            raise TrihydroError(f'{name}: [weather]: unknown key "{key}"')
        if not _is_number(v) or v <= 0:
            raise TrihydroError(f'{name}: [weather]: key "{key}" must be a positive number')
    raw = data.get("criterion")
    if raw is None:
        raise TrihydroError(f"{name}: no [[criterion]] entries")
    if not isinstance(raw, list) or not raw:
        raise TrihydroError(f'{name}: "criterion" must be a non-empty array of tables')
    seen = set()
    criteria = []
    for i, entry in enumerate(raw, start=1):
        head = f"{name}: [[criterion]] #{i}"
        if not isinstance(entry, Mapping):
            raise TrihydroError(f"{head}: must be a table, got {_type_name(entry)}")
        cid = entry.get("id")
        if cid is None:
            raise TrihydroError(f'{head}: missing key "id"')
        if not isinstance(cid, str) or not cid.strip():
            raise TrihydroError(f'{head}: key "id" must be a non-empty string')
        head = f'{head} ("{cid}")'
        if cid in seen:
            raise TrihydroError(f'{head}: duplicate id "{cid}"')
        seen.add(cid)
        ctype = entry.get("type")
        if ctype is None:
            raise TrihydroError(f'{head}: missing key "type"')
        if ctype not in _KEYS:
            raise TrihydroError(
                f'{head}: unknown primitive {ctype!r} (known: {", ".join(PRIMITIVES)})')
        need, optional = _KEYS[ctype]
        for key in entry:
            if key not in _COMMON and key not in need and key not in optional:
                raise TrihydroError(f'{head}: unknown key "{key}" for type "{ctype}"')
        for key in need:
            if key not in entry:
                raise TrihydroError(f'{head}: missing key "{key}"')
        for key in ("description", "reference", "unit"):
            if key in entry and not isinstance(entry[key], str):
                raise TrihydroError(f'{head}: key "{key}" must be a string')
        compare = entry.get("compare")
        if compare is not None and compare not in (">=", "<="):
            raise TrihydroError(f'{head}: key "compare" must be ">=" or "<="')
        params = {}
        for key in need + optional:
            if key not in entry:
                continue
            v = entry[key]
            where = f'{head}: key "{key}"'
            if (ctype, key) in _CHOICES:
                if v not in _CHOICES[(ctype, key)]:
                    raise TrihydroError(
                        f'{where} must be one of {", ".join(map(repr, _CHOICES[(ctype, key)]))}'
                        f", got {v!r}")
                params[key] = v
            elif key in ("from", "to", "angle", "upto"):
                params[key] = _parse_bound(v, where)
            elif key == "required" and ctype in ("angle_of_max", "heel_from_arm", "weather"):
                params[key] = _parse_bound(v, where)
            elif _is_number(v):
                params[key] = float(v)
            else:
                raise TrihydroError(f"{where} must be a number, got {_type_name(v)}")
        if ctype == "heel_from_arm" and ("arm" in params) == ("moment" in params):
            raise TrihydroError(f'{head}: give exactly one of "arm" (m) and "moment" (t·m)')
        _check_signs(head, ctype, params)
        if ctype == "weather":
            check = params["check"]
            if check == "phi0" and "required" not in params:
                raise TrihydroError(f'{head}: missing key "required" (for check = "phi0")')
            if check == "phi0" and "ratio" in params:
                raise TrihydroError(f'{head}: key "ratio" applies to check = "areas" only')
            if check == "areas" and "required" in params:
                raise TrihydroError(
                    f'{head}: key "required" does not apply to check = "areas" (area a is '
                    f'the requirement; use "ratio")')
            unit = "deg" if check == "phi0" else "m·rad"
            sense = "<=" if check == "phi0" else ">="
        else:
            unit, sense = _UNITS[ctype], _SENSE[ctype]
        criteria.append(Criterion(
            id=cid, type=ctype, description=entry.get("description", cid),
            reference=entry.get("reference", ""), unit=entry.get("unit", unit),
            compare=compare or sense, params=params, index=i))
    return CriteriaSet(
        name=str(meta.get("name", name)), source=name, criteria=criteria,
        gust_factor=float(wparams.get("gust_factor", GUST_FACTOR)),
        phi2_max=float(wparams.get("phi2_max", PHI2_MAX)))


def _check_signs(head, ctype, params):
    """Refuse values whose sign or order has no meaning: a heeling arm or moment that is
    not positive (it heels to the side the curve does not describe), a negative
    requirement, a plain angle outside [−180°, 180°], an area whose plain bounds run
    backwards, and ``upto`` below ``angle``."""
    for key in ("arm", "moment", "ratio", "prominence"):
        if key in params and not params[key] > 0.0:
            raise TrihydroError(f'{head}: key "{key}" must be positive, got {params[key]:g}')
    req = params.get("required")
    plain_req = (req,) if isinstance(req, float) else \
        tuple(f for f, sym in req or () if sym is None)
    for v in plain_req:
        if v < 0.0:
            raise TrihydroError(f'{head}: key "required" must not be negative, got {v:g}')
    for key in ("from", "to", "angle", "upto"):
        for f, sym in params.get(key, ()):
            if sym is None and not -180.0 <= f <= 180.0:
                raise TrihydroError(f'{head}: key "{key}" = {f:g}° is outside '
                                    f'[-180°, 180°]')

    def plain(key):
        b = params.get(key)
        vals = [f for f, sym in b] if b and all(sym is None for _, sym in b) else None
        return min(vals) if vals else None

    for lo_key, hi_key in (("from", "to"), ("angle", "upto")):
        lo, hi = plain(lo_key), plain(hi_key)
        if lo is not None and hi is not None and \
                (hi < lo or (ctype == "area" and hi == lo)):
            rel = "below" if hi < lo else "not above"
            raise TrihydroError(f'{head}: key "{hi_key}" = {hi:g}° is {rel} "{lo_key}" = '
                                f'{lo:g}°')


def load_criteria(source=None):
    """Load and validate a criteria file.

    Parameters
    ----------
    source : str, Path, Mapping or None
        A ``.toml`` or ``.json`` file, an already parsed mapping, or ``None`` for the
        bundled 2008 IS Code file (``data/is2008.toml``).

    Returns
    -------
    CriteriaSet

    Raises
    ------
    TrihydroError
        On a syntax error, an unknown primitive, key or symbol, a missing key, a wrong
        type or a duplicate id; the message names the file, the entry and the key.
    """
    if source is None:
        source = BUNDLED_CRITERIA
    if isinstance(source, CriteriaSet):
        return source
    if isinstance(source, Mapping):
        return _validate(source, "<criteria>")
    return _validate(_read_file(source), Path(source).name)


# ---------------------------------------------------------------------------------------
# Evaluation
# ---------------------------------------------------------------------------------------


@dataclass
class CriterionResult:
    """The outcome of one check.

    ``margin`` is ``actual − required`` for ``compare = ">="`` and ``required − actual``
    for ``"<="``: positive passes. ``passed`` is ``None`` (and ``actual`` may be ``None``)
    when the check could not be evaluated, e.g. no weather input; ``notes`` says why.
    """

    id: str
    description: str
    reference: str
    required: Optional[float]
    actual: Optional[float]
    unit: str
    margin: Optional[float]
    passed: Optional[bool]
    compare: str = ">="
    details: Dict[str, Any] = field(default_factory=dict)
    notes: List[str] = field(default_factory=list)


class CriteriaResults(list):
    """A list of :class:`CriterionResult` with the overall verdict.

    ``passed`` is ``True`` when every check passed, ``False`` when any failed, ``None``
    when none failed but some were not evaluated. ``weather`` is the
    :class:`WeatherResult` (or ``None``).
    """

    def __init__(self, items=(), source="", weather=None):
        super().__init__(items)
        self.source = source
        self.weather = weather

    @property
    def passed(self):
        return overall_pass(self)

    @property
    def complete(self):
        return all(r.passed is not None for r in self)


def overall_pass(results):
    """True if all checks passed, False if any failed, None if some were not evaluated."""
    verdicts = [r.passed for r in results]
    if any(v is False for v in verdicts):
        return False
    if any(v is None for v in verdicts):
        return None
    return True


def _finite_or_none(v):
    # JSON has no infinity: a limit of +inf (an absent symbol) is written as null.
    return v if v is None or math.isfinite(v) else None


def results_to_rows(results):
    """Rows for JSON/CSV: keys id, description, reference, required, actual, unit,
    margin, passed. ``None`` where not evaluated, and for a non-finite value (a limit
    given by an absent symbol such as ``theta_d``)."""
    return [{"id": r.id, "description": r.description, "reference": r.reference,
             "required": _finite_or_none(r.required), "actual": _finite_or_none(r.actual),
             "unit": r.unit, "margin": _finite_or_none(r.margin), "passed": r.passed}
            for r in results]


class _Skip(Exception):
    """A check that cannot be evaluated with the data at hand."""


class _Context:
    """Lazily computed curve properties and symbol values for one evaluation."""

    def __init__(self, curve, weather, rules, areas_from="equilibrium"):
        self.areas_from = areas_from
        self.curve = curve
        self.winput = weather
        self.rules = rules
        self._weather = None
        self._cache = {}

    def weather(self):
        if self.winput is None:
            raise _Skip("not evaluated: no weather-criterion input given")
        if self._weather is None:
            self._weather = weather_criterion(self.curve, self.winput,
                                              self.rules.gust_factor, self.rules.phi2_max)
        return self._weather

    def symbol(self, name):
        if name in self._cache:
            return self._cache[name]
        c = self.curve
        if name == "theta_f":
            v = math.inf if c.theta_f is None else c.theta_f
        elif name == "theta_d":
            v = math.inf if c.theta_d is None else c.theta_d
        elif name == "theta_max":
            v = gz_max(c)[1]
        elif name == "theta_v":
            tv = angle_of_vanishing_stability(c)
            v = math.inf if tv is None else tv
        else:
            wr = self.weather()
            v = getattr(wr, name)
            if v is None:
                raise _Skip(f"not evaluated: {name} is undefined ({'; '.join(wr.notes)})")
        self._cache[name] = float(v)
        return float(v)

    def bound(self, spec):
        return min(k * self.symbol(s) if s else k for k, s in spec)


def _result(crit, required, actual, details=None, notes=None):
    if crit.compare == ">=":
        margin = actual - required
    else:
        margin = required - actual
    return CriterionResult(crit.id, crit.description, crit.reference, float(required),
                           float(actual), crit.unit, float(margin), bool(margin >= 0.0),
                           crit.compare, details or {}, notes or [])


def _eval_area(crit, ctx):
    c, p = ctx.curve, crit.params
    a, b = ctx.bound(p["from"]), ctx.bound(p["to"])
    notes = []
    if math.isinf(b):
        tv = angle_of_vanishing_stability(c)
        b = float(c.heel_deg[-1]) if tv is None else tv
        notes.append(f"upper bound is +inf (symbol absent): taken at "
                     f"{'theta_v' if tv is not None else 'the end of the curve'} = {b:g}°")
    if math.isinf(a):
        raise _Skip("not evaluated: lower bound is +inf")
    if ctx.areas_from == "equilibrium" and c.list_angle > 0.0 and \
            p["from"] == ((0.0, None),):
        # A listed ship: the area "from 0°" is measured from its equilibrium heel.
        a = c.list_angle
        notes.append(f"measured from the equilibrium heel (the list) {a:.4f}°")
    if b <= a:
        area = 0.0
        notes.append(f"upper bound {b:g}° is not above lower bound {a:g}°: area = 0")
    else:
        _check_range(c.heel_deg, a, b)
        area = area_under(c.heel_deg, c.gz, a, b)
    return _result(crit, crit.params["required"], area, {"from_deg": a, "to_deg": b}, notes)


def _eval_gz_at(crit, ctx):
    c, p = ctx.curve, crit.params
    a = ctx.bound(p["angle"])
    if math.isinf(a):
        raise _Skip("not evaluated: the angle is +inf (symbol absent)")
    if p.get("mode", "at_or_beyond") == "at":
        _check_range(c.heel_deg, a)
        gz = float(np.interp(a, c.heel_deg, c.gz))
        return _result(crit, p["required"], gz, {"angle_deg": a, "at_deg": a})
    end = float(c.heel_deg[-1])
    upto = ctx.bound(p["upto"]) if "upto" in p else end
    if end < a and c.floods_at_end:
        raise CurveRangeError(a, float(c.heel_deg[0]), end)     # judged: not met
    upto = min(upto, end)
    if upto < a:
        raise _Skip(f"not evaluated: upto {upto:g}° is below the angle {a:g}°")
    gz, at = gz_max_between(c.heel_deg, c.gz, a, upto)
    return _result(crit, p["required"], gz, {"angle_deg": a, "upto_deg": upto, "at_deg": at})


def _eval_angle_of_max(crit, ctx):
    c, p = ctx.curve, crit.params
    notes = []
    if p.get("peak", "global") == "first":
        gz, at = first_peak(c.heel_deg, c.gz, p.get("prominence", 1e-3))
    else:
        gz, at = gz_max(c)
    if at >= c.heel_deg[-1]:
        notes.append("GZ is still rising at the end of the curve")
    return _result(crit, ctx.bound(p["required"]), at, {"gz_max": gz}, notes)


def _eval_gm0(crit, ctx):
    if ctx.curve.gm0 is None:
        raise _Skip("not evaluated: the GZ curve has no gm0")
    return _result(crit, crit.params["required"], ctx.curve.gm0)


def _eval_heel_from_arm(crit, ctx):
    c, p = ctx.curve, crit.params
    if "moment" in p:
        if c.displacement is None:
            raise _Skip("not evaluated: a heeling moment needs the curve's displacement")
        arm0 = p["moment"] / c.displacement
    else:
        arm0 = p["arm"]
    law = p.get("law", "constant")
    arm = (lambda phi: arm0 * np.cos(phi * DEG)) if law == "cos" else arm0
    heel = equilibrium_heel(c.heel_deg, c.gz, arm)
    required = ctx.bound(p["required"])
    details = {"arm": arm0, "law": law}
    if heel is None:
        return CriterionResult(crit.id, crit.description, crit.reference, required, None,
                               crit.unit, None, False, crit.compare, details,
                               ["the heeling arm exceeds GZ: no equilibrium (capsize)"])
    return _result(crit, required, heel, details)


def _eval_weather(crit, ctx):
    wr = ctx.weather()
    p = crit.params
    details = wr.as_dict()
    if p["check"] == "phi0":
        required = ctx.bound(p["required"])
        if wr.phi0 is None:
            return CriterionResult(crit.id, crit.description, crit.reference, required, None,
                                   crit.unit, None, False, crit.compare, details,
                                   list(wr.notes))
        return _result(crit, required, wr.phi0, details, list(wr.notes))
    ratio = p.get("ratio", 1.0)
    if wr.area_a is None:
        return CriterionResult(crit.id, crit.description, crit.reference, None, None,
                               crit.unit, None, False, crit.compare, details, list(wr.notes))
    return _result(crit, ratio * wr.area_a, wr.area_b, details, list(wr.notes))


_EVALUATORS = {"area": _eval_area, "gz_at": _eval_gz_at, "angle_of_max": _eval_angle_of_max,
               "gm0": _eval_gm0, "heel_from_arm": _eval_heel_from_arm,
               "weather": _eval_weather}


def _unmeasured(crit, ctx, passed, why):
    """The result of a check with no actual value: not evaluated (``passed`` None) or
    not met (False), for the reason ``why``; its required value where it can be had."""
    req = crit.params.get("required")
    try:
        req = ctx.bound(req) if isinstance(req, tuple) else req
    except _Skip:
        req = None
    return CriterionResult(crit.id, crit.description, crit.reference, req, None, crit.unit,
                           None, passed, crit.compare, {}, [why])


def evaluate(rules, curve, weather=None, weather_defaults=None, areas_from="equilibrium",
             wind=None, heels_from=None):
    """Evaluate every check of a criteria set on a GZ curve.

    Parameters
    ----------
    rules : CriteriaSet, path, mapping or None
        As accepted by :func:`load_criteria` (``None``: the bundled 2008 IS Code).
    curve : GZCurve
    weather : WeatherInput, path, mapping or None
        Inputs of the weather criterion (see :func:`load_weather`). Without them the
        weather checks, and checks using phi0/phi1/phi2, are reported not evaluated.
    weather_defaults : Mapping, optional
        Ship data from the hydrostatics (``length_wl, breadth, draft,
        block_coefficient, displacement, gm, kg``) that the weather file may override.
        ``displacement`` and ``gm`` default to the curve's.
    wind : Mapping, optional
        The model's windage (``area``, ``lever``, ``windage``; see
        :func:`load_weather`): with it the weather criterion is evaluated even without a
        weather file, and a file without ``[wind] area``/``lever`` takes them from here.
    areas_from : {"equilibrium", "zero"}
        Where an area "from 0°" starts on a listed curve (``curve.list_angle`` > 0): at
        the equilibrium heel (as MAXSURF and GHS offer), or at 0°.
    heels_from : str, optional
        What gave the curve's heels (``"--heel"``), named when a criterion needs an angle
        beyond them.

    Returns
    -------
    CriteriaResults
        List of :class:`CriterionResult` in file order, with ``.passed``.
    """
    rules = load_criteria(rules)
    if not isinstance(curve, GZCurve):
        raise TrihydroError("evaluate: curve must be a GZCurve")
    winput = None
    if weather is not None or wind is not None:
        if isinstance(weather, WeatherInput):
            winput = weather
        else:
            defaults = {"displacement": curve.displacement, "gm": curve.gm0}
            defaults.update(weather_defaults or {})
            winput = load_weather(weather, defaults, wind)
    if areas_from not in ("equilibrium", "zero"):
        raise TrihydroError(f"evaluate: areas_from must be 'equilibrium' or 'zero', got "
                            f"{areas_from!r}")
    ctx = _Context(curve, winput, rules, areas_from)
    out = CriteriaResults(source=rules.source)
    for crit in rules.criteria:
        try:
            res = _EVALUATORS[crit.type](crit, ctx)
        except _Skip as why:
            res = _unmeasured(crit, ctx, None, str(why))
        except CurveRangeError as exc:
            if exc.angle > exc.hi and curve.floods_at_end:
                # An open boat's curve ends where it floods over its rim: it never heels
                # to that angle upright in the water, so the check is not met.
                out.append(_unmeasured(crit, ctx, False, (
                    f"the curve ends at {exc.hi:g}°, where the body floods over its open "
                    f"edges (θf): it does not reach {exc.angle:g}°")))
                continue
            # The heels asked for are at fault, not the criteria file.
            end = (f"stops at {exc.hi:g}°" if exc.angle > exc.hi else
                   f"starts at {exc.lo:g}°")
            by = f" ({heels_from})" if heels_from else ""
            raise TrihydroError(f'the GZ curve {end}{by}: criterion "{crit.id}" of '
                                f'{rules.source} needs {exc.angle:g}°; extend the '
                                f'heels rather than extrapolate the curve') from None
        except TrihydroError as exc:
            raise TrihydroError(f'{rules.source}: criterion "{crit.id}": {exc}') from None
        out.append(res)
    out.weather = ctx._weather
    return out
