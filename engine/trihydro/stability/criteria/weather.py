"""The severe wind and rolling criterion of the 2008 IS Code, Part A, 2.3.

Tables and formulas (the Code's 2.3.2–2.3.4; see ``docs/criteria.md``), the inputs
(:class:`WeatherInput`, read by :func:`load_weather`) and the evaluation on a GZ curve
(:func:`weather_criterion`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional

import numpy as np

from ...constants import RHO_SEA  # only to estimate C_B when nobody gives it
from ...errors import TrihydroError, note
from .curve import DEG, area_under, crossing_angles, equilibrium_heel
from .files import is_number as _is_number, read_file as _read_file, type_name as _type_name

__all__ = ["WeatherInput", "WeatherResult", "load_weather", "weather_criterion",
           "factor_x1", "factor_x2", "factor_k", "factor_s", "factor_r", "roll_period",
           "roll_period_coefficient", "roll_angle", "wind_heeling_levers",
           "G_WEATHER", "WIND_PRESSURE", "GUST_FACTOR", "PHI2_MAX",
           "X1_TABLE", "X2_TABLE", "K_TABLE", "S_TABLE"]

#: Gravity used by the weather criterion: the 2008 IS Code, 2.3.2, writes g = 9.81 m/s².
G_WEATHER = 9.81
#: Wind pressure P of 2.3.2 (Pa); reducible for restricted service (Administration's approval).
WIND_PRESSURE = 504.0
#: Gust lever factor of 2.3.3: lw2 = 1.5 lw1.
GUST_FACTOR = 1.5
#: The 50° cap in phi2 = min(theta_f, 50°, phi_c) of 2.3.1.
PHI2_MAX = 50.0

#: Table 2.3.4-1, X1 against B/d. The 2008 Code prints no 3.3 row (A.562(14) has 0.84)
#: and some transcriptions drop the 3.1 row (0.88); both lie on the straight line through
#: their neighbours, so linear interpolation gives the same X1 whichever table is read.
X1_TABLE = ((2.4, 1.00), (2.5, 0.98), (2.6, 0.96), (2.7, 0.95), (2.8, 0.93), (2.9, 0.91),
            (3.0, 0.90), (3.1, 0.88), (3.2, 0.86), (3.3, 0.84), (3.4, 0.82), (3.5, 0.80))
#: Table 2.3.4-2, X2 against C_B.
X2_TABLE = ((0.45, 0.75), (0.50, 0.82), (0.55, 0.89), (0.60, 0.95), (0.65, 0.97),
            (0.70, 1.00))
#: Table 2.3.4-3, k against A_k·100/(L·B) (ships with bilge keels, a bar keel or both).
K_TABLE = ((0.0, 1.00), (1.0, 0.98), (1.5, 0.95), (2.0, 0.88), (2.5, 0.79), (3.0, 0.74),
           (3.5, 0.72), (4.0, 0.70))
#: Table 2.3.4-4, s against the roll period T (s).
S_TABLE = ((6.0, 0.100), (7.0, 0.098), (8.0, 0.093), (12.0, 0.065), (14.0, 0.053),
           (16.0, 0.044), (18.0, 0.038), (20.0, 0.035))


def _table(table, x):
    # np.interp holds the end values: the Code's "<= first" and ">= last" rows.
    xs, ys = zip(*table)
    return float(np.interp(float(x), xs, ys))


def factor_x1(b_over_d):
    """Factor X1 of Table 2.3.4-1 against B/d, linear between rows, 1.0 for B/d <= 2.4
    and 0.80 for B/d >= 3.5."""
    return _table(X1_TABLE, b_over_d)


def factor_x2(cb):
    """Factor X2 of Table 2.3.4-2 against the block coefficient C_B, linear between rows,
    0.75 for C_B <= 0.45 and 1.0 for C_B >= 0.70."""
    return _table(X2_TABLE, cb)


def factor_k(bilge="round", bilge_keel_area=0.0, length_wl=None, breadth=None):
    """Factor k of 2.3.4 from the bilge type and the bilge-keel area.

    - ``"sharp"`` bilges: k = 0.7;
    - ``"round"`` (or ``"keels"``, the same): k = 1.0 without bilge or bar keels
      (A_k = 0), else Table 2.3.4-3 against ``A_k·100/(L·B)`` (linear, 0.70 at and above
      4.0).

    Parameters
    ----------
    bilge : {"round", "sharp", "keels"}
    bilge_keel_area : float
        A_k (m²): total area of the bilge keels, or lateral area of the bar keel, or both.
    length_wl, breadth : float
        L_wl and B (m), needed when A_k > 0.
    """
    if bilge == "sharp":
        return 0.7
    if bilge not in ("round", "keels"):
        raise TrihydroError(f'bilge must be "round", "sharp" or "keels", got {bilge!r}')
    ak = float(bilge_keel_area or 0.0)
    if ak < 0.0:
        raise TrihydroError(f"bilge_keel_area must not be negative, got {ak:g} m²")
    if ak == 0.0:
        return 1.0
    return _table(K_TABLE, 100.0 * ak / (length_wl * breadth))


def factor_s(period):
    """Factor s of Table 2.3.4-4 against the roll period T (s), linear between rows,
    0.100 for T <= 6 s and 0.035 for T >= 20 s."""
    return _table(S_TABLE, period)


def factor_r(kg, draft):
    """``r = 0.73 + 0.6 OG/d`` with ``OG = KG − d`` (2.3.4)."""
    return 0.73 + 0.6 * (kg - draft) / draft


def roll_period_coefficient(breadth, draft, length_wl):
    """``C = 0.373 + 0.023 (B/d) − 0.043 (L_wl/100)`` (2.3.4)."""
    return 0.373 + 0.023 * (breadth / draft) - 0.043 * (length_wl / 100.0)


def roll_period(breadth, draft, length_wl, gm):
    """Roll period of 2.3.4, ``T = 2 C B / √GM`` (s), GM corrected for free surfaces."""
    if gm <= 0.0:
        raise TrihydroError(f"roll period: GM must be positive, got {gm:g} m")
    return 2.0 * roll_period_coefficient(breadth, draft, length_wl) * breadth / math.sqrt(gm)


def roll_angle(k, x1, x2, r, s):
    """Angle of roll to windward ``φ1 = 109 k X1 X2 √(r s)`` (deg), 2.3.4."""
    if r * s <= 0.0:
        raise TrihydroError(f"roll angle: r·s must be positive (r = {r:g}, s = {s:g})")
    return 109.0 * k * x1 * x2 * math.sqrt(r * s)


def wind_heeling_levers(pressure, area, lever, displacement, gust_factor=GUST_FACTOR):
    """Wind heeling levers of 2.3.2–2.3.3: ``lw1 = P A Z / (1000 g Δ)``, ``lw2 = 1.5 lw1``.

    Parameters
    ----------
    pressure : float
        P (Pa), 504 Pa unrestricted.
    area : float
        A (m²), projected lateral area above the waterline.
    lever : float
        Z (m), from the centre of A to the centre of the underwater lateral area, or
        approximately to half the mean draught.
    displacement : float
        Δ (t). g = 9.81 m/s² as in the Code.
    gust_factor : float
        lw2/lw1.

    Returns
    -------
    (float, float)
        ``(lw1, lw2)`` (m), constant at all heel angles.
    """
    lw1 = pressure * area * lever / (1000.0 * G_WEATHER * displacement)
    return lw1, gust_factor * lw1


_SHIP_KEYS = ("length_wl", "breadth", "draft", "block_coefficient", "displacement", "gm",
              "kg", "bilge", "bilge_keel_area")
_WIND_KEYS = ("area", "lever", "centroid_height", "pressure")
_ROLL_KEYS = ("angle", "k")
_DEFAULT_KEYS = ("length_wl", "breadth", "draft", "block_coefficient", "displacement",
                 "gm", "kg")
#: The [ship] keys a loading condition's own hydrostatics give: a file's describe one
#: condition (a booklet of several refuses them).
CONDITION_KEYS = _DEFAULT_KEYS


@dataclass
class WeatherInput:
    """Inputs of the weather criterion (SI units: m, m², t, Pa, deg).

    ``block_coefficient`` may be ``None``: it is then estimated as
    ``Δ / (1.025 L_wl B d)``. ``roll_angle`` overrides the formula for φ1 (e.g. from model
    tests, MSC.1/Circ.1200); ``k`` overrides the bilge factor.
    """

    windage_area: float
    windage_lever: float
    length_wl: float
    breadth: float
    draft: float
    displacement: float
    gm: float
    kg: float
    block_coefficient: Optional[float] = None
    wind_pressure: float = WIND_PRESSURE
    bilge: str = "round"
    bilge_keel_area: float = 0.0
    roll_angle: Optional[float] = None
    k: Optional[float] = None
    source: str = "<weather>"
    notes: List[str] = field(default_factory=list)
    #: Where each input came from: "condition", "model", "file NAME", "estimate", "default".
    sources: Dict[str, str] = field(default_factory=dict)
    #: Typed-in values that replace the condition's or the model's: key, value, computed,
    #: relative difference, and ``warning`` (more than 1 % apart).
    overrides: List[Dict[str, Any]] = field(default_factory=list)
    #: The model's lateral areas (:meth:`trihydro.stability.windage.LateralAreas.as_dict`).
    windage: Optional[Dict[str, Any]] = None


#: A typed-in value further than this from the condition's (relative) is a warning.
OVERRIDE_WARNING = 0.01
#: A typed-in value this close to the condition's (relative) changes nothing: no note.
SAME_VALUE = 1e-9


def load_weather(source, defaults=None, wind=None, name=None):
    """Read the inputs of the weather criterion from a TOML/JSON file or a mapping.

    The layout (see ``docs/criteria.md``) has three tables: ``[wind]`` (``area``, and
    ``lever`` or ``centroid_height``, optional ``pressure``), ``[ship]`` (``length_wl``,
    ``breadth``, ``draft``, ``block_coefficient``, ``displacement``, ``gm``, ``kg``,
    ``bilge``, ``bilge_keel_area``) and the optional ``[roll]`` (``angle``, ``k``); a
    free ``[meta]`` table is ignored.

    Parameters
    ----------
    source : str, Path, Mapping or None
        ``None``: no file, every input from ``defaults`` and ``wind``.
    defaults : Mapping, optional
        Values from the condition (keys ``length_wl, breadth, draft, block_coefficient,
        displacement, gm, kg``); the file's values override them.
    wind : Mapping, optional
        The model's windage: ``area`` (m²) and ``lever`` (Z, m), plus the ``windage``
        record to keep; a file's ``[wind] area``/``lever`` override them.
    name : str, optional
        The file's name for messages, when ``source`` is an already read mapping.

    Every value that a file replaces is listed in ``overrides`` (and said in a note); one
    more than 1 % away from the condition's or the model's is a warning. ``sources`` says
    where each input came from.

    Returns
    -------
    WeatherInput
    """
    if source is None:
        data, name = {}, name or "<weather>"
    elif isinstance(source, Mapping):
        data, name = source, name or "<weather>"
    else:
        data, name = _read_file(source), Path(source).name
    if not isinstance(data, Mapping):
        raise TrihydroError(f"{name}: the top level must be a table")
    given = f"file {name}"

    def bad(where, msg):
        return TrihydroError(f"{name}: {where}{msg}")

    for key in data:
        if key not in ("wind", "ship", "roll", "meta"):
            raise bad("", f'unknown table "{key}" (expected [wind], [ship], [roll], [meta])')
    tables = {}
    for tname, allowed in (("wind", _WIND_KEYS), ("ship", _SHIP_KEYS), ("roll", _ROLL_KEYS)):
        t = data.get(tname, {})
        if not isinstance(t, Mapping):
            raise bad("", f'"{tname}" must be a table, got {_type_name(t)}')
        for key, v in t.items():
            if key not in allowed:
                raise bad(f"[{tname}] ", f'unknown key "{key}"')
            if key == "bilge":
                if v not in ("round", "sharp", "keels"):
                    raise bad(f"[{tname}] ", f'key "bilge" must be "round", "sharp" or '
                                             f'"keels", got {v!r}')
            elif not _is_number(v):
                raise bad(f"[{tname}] ", f'key "{key}" must be a number, got {_type_name(v)}')
        tables[tname] = dict(t)
    wtab, ship, roll = tables["wind"], tables["ship"], tables["roll"]

    merged, sources, overrides, notes = {}, {}, [], []
    for key, v in (defaults or {}).items():
        if key not in _DEFAULT_KEYS:
            raise TrihydroError(f"weather defaults: unknown key {key!r}")
        if v is not None:
            merged[key] = float(v)
            sources[key] = "condition"

    def override(table, key, v, computed, what):
        if computed is None:
            return
        rel = abs(v - computed) / max(abs(computed), 1e-12)
        warn = rel > OVERRIDE_WARNING
        overrides.append({"key": key, "value": float(v), "computed": float(computed),
                          "relative_difference": float(rel), "warning": bool(warn),
                          "from": what})
        if rel <= SAME_VALUE:
            return                  # the note is for an override that changes a value
        if warn:
            notes.append(f"warning: {name}: [{table}] {key} = {v:g} overrides {computed:g} "
                         f"from the {what} ({100 * rel:.1f} % apart, more than "
                         f"{100 * OVERRIDE_WARNING:g} %)")
        else:
            notes.append(f"{name}: [{table}] {key} = {v:g} overrides {computed:g} from the "
                         f"{what}")

    for key, v in ship.items():
        if key in ("bilge", "bilge_keel_area"):
            sources[key] = given
            continue
        override("ship", key, v, merged.get(key), "condition")
        merged[key] = float(v)
        sources[key] = given
    for key in ("length_wl", "breadth", "draft", "displacement", "gm", "kg"):
        if key not in merged:
            raise bad("[ship] ", f'missing key "{key}" (not given by the condition either)')
        if key == "kg" or merged[key] > 0.0:
            continue
        if sources[key] == given:
            raise bad("[ship] ", f'key "{key}" must be positive, got {merged[key]:g}')
        if key != "gm":
            # The engine's value, not the file's: the file is not to blame.
            raise TrihydroError(f"weather criterion: the condition's {key} is "
                                f"{merged[key]:g}, not positive")
        # The condition's GM <= 0 (an unstable trial of a KG search): no roll period, and
        # weather_criterion judges the criterion not met.
    # KG of a condition is G's height in body axes (the origin may lie above the keel);
    # a file's KG is above the keel, and r = 0.73 + 0.6 (KG − d)/d needs it positive.
    if "kg" in ship and not ship["kg"] > 0.0:
        raise bad("[ship] ", f'key "kg" (KG above the keel) must be positive, got '
                             f'{ship["kg"]:g}')
    if not float(ship.get("bilge_keel_area", 0.0)) >= 0.0:
        raise bad("[ship] ", f'key "bilge_keel_area" must not be negative, got '
                             f'{ship["bilge_keel_area"]:g} m²')
    # k of 2.3.4: 0.7 for sharp bilges, else Table 2.3.4-3 against A_k (1.0 at A_k = 0).
    ak = float(ship.get("bilge_keel_area", 0.0))
    if ship.get("bilge") == "sharp" and ak > 0.0:
        raise bad("[ship] ", f'bilge = "sharp" contradicts bilge_keel_area = {ak:g} m² '
                             f'(A_k > 0 means bilge keels: k from Table 2.3.4-3)')
    if ship.get("bilge") == "keels" and ak == 0.0 and "k" not in roll:
        raise bad("[ship] ", 'bilge = "keels" needs "bilge_keel_area" (A_k > 0 m², for k '
                             'of Table 2.3.4-3), or [roll] k')
    for key, lo, hi, what in (("angle", 0.0, 90.0, "φ1 (deg), more than 0 and at most 90"),
                              ("k", 0.0, 1.0, "the bilge factor, more than 0 and at most "
                                              "1 (the Code's k lies in 0.7..1.0)")):
        if key in roll and not lo < roll[key] <= hi:
            raise bad("[roll] ", f'key "{key}" must be {what}, got {roll[key]:g}')
    for key in ("pressure", "lever", "centroid_height"):
        if key in wtab and not wtab[key] > 0.0:
            raise bad("[wind] ", f'key "{key}" must be positive, got {wtab[key]:g}')
    wind = dict(wind or {})
    if "area" in wtab:
        override("wind", "area", wtab["area"], wind.get("area"), "model")
        area, sources["area"] = float(wtab["area"]), given
    elif wind.get("area") is not None:
        area, sources["area"] = float(wind["area"]), "model"
    else:
        raise bad("[wind] ", 'missing key "area" (and no windage from the model)')
    if not area > 0.0:
        raise bad("[wind] ", f'key "area" must be positive, got {area:g}')
    if "lever" in wtab and "centroid_height" in wtab:
        raise bad("[wind] ", 'give exactly one of "lever" (Z) and "centroid_height"')
    if "lever" in wtab:
        override("wind", "lever", wtab["lever"], wind.get("lever"), "model")
        lever, sources["lever"] = float(wtab["lever"]), given
    elif "centroid_height" in wtab:
        # 2.3.2: Z may be taken approximately to half the mean draught.
        lever = float(wtab["centroid_height"]) + 0.5 * merged["draft"]
        override("wind", "lever", lever, wind.get("lever"), "model")
        sources["lever"] = given + " (centroid_height + d/2)"
    elif wind.get("lever") is not None:
        lever, sources["lever"] = float(wind["lever"]), "model"
        if not lever > 0.0:
            raise bad("", f"the model's windage lever Z = {lever:g} m is not positive: give "
                          f"[wind] lever")
    else:
        raise bad("[wind] ", 'give "lever" (Z) or "centroid_height" (no windage from the '
                             'model)')
    sources["pressure"] = given if "pressure" in wtab else "default (504 Pa, unrestricted)"
    bilge = ship.get("bilge", "round")
    sources.setdefault("bilge", "default (round)")
    sources.setdefault("bilge_keel_area", "default (0)")
    cb = merged.get("block_coefficient")
    if cb is None:
        cb = merged["displacement"] / (RHO_SEA * merged["length_wl"] * merged["breadth"]
                                       * merged["draft"])
        sources["block_coefficient"] = "estimate"
        notes.append(f"{name}: block_coefficient not given; estimated Δ/(ρ L B d) = {cb:.4f}")
    if not 0.0 < cb <= 1.0:
        src = sources.get("block_coefficient")
        where = ('key "block_coefficient"' if src == given else
                 "the estimate Δ/(ρ L B d) of block_coefficient" if src == "estimate" else
                 f"block_coefficient (from the {src})")
        if src == given or (src == "estimate" and any(
                sources.get(k) == given for k in ("displacement", "length_wl", "breadth",
                                                  "draft"))):
            raise bad("[ship] ", f"{where} must lie in (0, 1], got {cb:g}")
        # Every term from the condition: the engine's value, not the file's.
        raise TrihydroError(f"weather criterion: {where} must lie in (0, 1], got {cb:g}")
    for key in ("angle", "k"):
        if key in roll:
            sources["roll_" + key] = given
    for m in notes:
        note(None, m)
    return WeatherInput(
        windage_area=area, windage_lever=lever,
        length_wl=merged["length_wl"], breadth=merged["breadth"], draft=merged["draft"],
        displacement=merged["displacement"], gm=merged["gm"], kg=merged["kg"],
        block_coefficient=float(cb), wind_pressure=float(wtab.get("pressure", WIND_PRESSURE)),
        bilge=bilge, bilge_keel_area=float(ship.get("bilge_keel_area", 0.0)),
        roll_angle=roll.get("angle"), k=roll.get("k"), source=name, notes=notes,
        sources=sources, overrides=overrides, windage=wind.get("windage"))


@dataclass
class WeatherResult:
    """Everything the weather criterion computed (deg, m, m·rad, s).

    ``phi0`` is ``None`` when lw1 exceeds GZ on the whole positive branch, and with
    ``phi1`` and every angle and area when GM <= 0 (not met). ``phi_a`` is
    the first intercept of lw2 with GZ, ``phi_c`` the second (``None`` if beyond the
    curve), ``phi2 = min(theta_f, 50°, phi_c)``. ``area_a`` and ``area_b`` are the
    areas of figure 2.3.1.
    """

    lw1: float
    lw2: float
    phi0: Optional[float]
    phi1: Optional[float]
    phi2: Optional[float]
    phi_start: Optional[float]
    phi_a: Optional[float]
    phi_c: Optional[float]
    area_a: Optional[float]
    area_b: Optional[float]
    factors: Dict[str, Optional[float]]
    notes: List[str] = field(default_factory=list)
    inputs: Dict[str, Any] = field(default_factory=dict)
    overrides: List[Dict[str, Any]] = field(default_factory=list)
    windage: Optional[Dict[str, Any]] = None

    def as_dict(self):
        """Plain dict (JSON-ready): the levers, angles and areas, the factors, the model's
        windage (``windage_area``, ``windage_centroid``, ``underwater_centroid`` in body
        axes, ``lever_z``; the centroids are None when A and Z were typed in), every
        input with its ``source``, and the overrides."""
        d = {k: getattr(self, k) for k in ("lw1", "lw2", "phi0", "phi1", "phi2", "phi_start",
                                           "phi_a", "phi_c", "area_a", "area_b")}
        d.update(self.factors)
        w = self.windage or {}
        d["windage_area"] = self.factors.get("windage_area")
        d["lever_z"] = self.factors.get("windage_lever")
        d["windage_centroid"] = w.get("windage_centroid")
        d["underwater_centroid"] = w.get("underwater_centroid")
        d["model_windage"] = dict(w) if w else None
        d["inputs"] = {k: dict(v) for k, v in self.inputs.items()}
        d["overrides"] = [dict(o) for o in self.overrides]
        d["notes"] = list(self.notes)
        return d


def _mirrored(curve, down_to):
    """Heel and GZ down to ``down_to`` (deg), mirrored by GZ(−φ) = −GZ(φ) if needed."""
    h, g = curve.heel_deg, curve.gz
    if h[0] <= down_to:
        return h, g
    if h[0] != 0.0 or abs(g[0]) > 1e-6:
        raise TrihydroError(
            f"weather criterion: the GZ curve starts at {h[0]:g}° with GZ = {g[0]:g} m; to "
            f"roll back to φ0 − φ1 = {down_to:.2f}° it must include heel down to that "
            f"angle, or start at 0° with GZ = 0 so that it can be mirrored")
    hm = np.concatenate((-h[:0:-1], h))
    gm = np.concatenate((-g[:0:-1], g))
    if hm[0] > down_to:
        raise TrihydroError(
            f"weather criterion: even mirrored, the GZ curve does not reach φ0 − φ1 = "
            f"{down_to:.2f}°")
    return hm, gm


def weather_criterion(curve, winput, gust_factor=GUST_FACTOR, phi2_max=PHI2_MAX):
    """The severe wind and rolling criterion of the 2008 IS Code, Part A, 2.3.

    1. ``lw1 = P A Z / (1000 g Δ)``, ``lw2 = 1.5 lw1`` (constant levers, 2.3.2–2.3.3).
    2. φ0: stable equilibrium of GZ with lw1 (2.3.1.2).
    3. ``φ1 = 109 k X1 X2 √(r s)`` with the tables of 2.3.4, ``r = 0.73 + 0.6 (KG − d)/d``,
       ``T = 2 C B / √GM``, ``C = 0.373 + 0.023 B/d − 0.043 L_wl/100``, unless overridden.
    4. φ_a: first intercept of lw2 with GZ after φ0; φ_c: the next (second) intercept;
       ``φ2 = min(θf, 50°, φ_c)``.
    5. ``a = ∫_{φ0−φ1}^{φ_a} (lw2 − GZ) dφ`` and ``b = ∫_{φ_a}^{φ2} (GZ − lw2) dφ`` (rad),
       exact on the piecewise-linear curve; GZ at negative heel is the curve's own or
       the mirror ``GZ(−φ) = −GZ(φ)``. The criterion is ``b >= a``.

    A condition's GM <= 0 gives no roll period, so no φ1: the criterion is not met (every
    angle and area None, the reason in the notes).

    Outside the data range of the tables (2.3.5: B/d < 3.5, −0.3 <= KG/d − 1 <= 0.5,
    T < 20 s) the tables are held at their end values and a note says so.

    Parameters
    ----------
    curve : GZCurve
    winput : WeatherInput, path or mapping
        A path or mapping is read by :func:`load_weather` with the curve's displacement
        and gm0 as defaults.
    gust_factor : float
    phi2_max : float
        The 50° cap (deg).

    Returns
    -------
    WeatherResult
    """
    if not isinstance(winput, WeatherInput):
        winput = load_weather(winput, {"displacement": curve.displacement, "gm": curve.gm0})
    w = winput
    notes = list(w.notes)
    lw1, lw2 = wind_heeling_levers(w.wind_pressure, w.windage_area, w.windage_lever,
                                   w.displacement, gust_factor)
    b_over_d = w.breadth / w.draft
    og = w.kg - w.draft
    c = roll_period_coefficient(w.breadth, w.draft, w.length_wl)
    if w.gm <= 0.0:
        return _unstable(w, lw1, lw2, b_over_d, og, c)
    period = roll_period(w.breadth, w.draft, w.length_wl, w.gm)
    x1, x2, s, r = factor_x1(b_over_d), factor_x2(w.block_coefficient), factor_s(period), \
        factor_r(w.kg, w.draft)
    if w.k is not None:
        k = float(w.k)
    else:
        k = factor_k(w.bilge, w.bilge_keel_area, w.length_wl, w.breadth)
    factors = {"X1": x1, "X2": x2, "k": k, "r": r, "s": s, "T": period, "C": c, "OG": og,
               "B_over_d": b_over_d, "block_coefficient": w.block_coefficient,
               "wind_pressure": w.wind_pressure, "windage_area": w.windage_area,
               "windage_lever": w.windage_lever}
    if w.roll_angle is not None:
        phi1 = float(w.roll_angle)
        notes.append(f"φ1 = {phi1:g}° given in {w.source} (not from the 2.3.4 formula)")
    else:
        phi1 = roll_angle(k, x1, x2, r, s)
        kgd = w.kg / w.draft - 1.0
        out = []
        if b_over_d >= 3.5:
            out.append(f"B/d = {b_over_d:.2f} (>= 3.5)")
        if not -0.3 <= kgd <= 0.5:
            out.append(f"KG/d − 1 = {kgd:.2f} (outside −0.3…0.5)")
        if period >= 20.0:
            out.append(f"T = {period:.1f} s (>= 20 s)")
        if out:
            notes.append("outside the data range of the 2.3.4 tables (2.3.5): " + ", ".join(out)
                         + "; tables held at their end values. The Administration may "
                           "require φ1 from model tests (MSC.1/Circ.1200): give [roll] angle.")
    if curve.displacement is not None and \
            abs(curve.displacement - w.displacement) > 1e-3 * w.displacement:
        notes.append(f"weather displacement {w.displacement:g} t differs from the GZ "
                     f"curve's {curve.displacement:g} t")

    phi0 = equilibrium_heel(curve.heel_deg, curve.gz, lw1)
    empty = dict(phi2=None, phi_start=None, phi_a=None, phi_c=None, area_a=None, area_b=None)
    if phi0 is None:
        notes.append(f"lw1 = {lw1:.4f} m exceeds GZ on the whole curve: no steady-wind "
                     f"equilibrium")
        for m in notes[len(w.notes):]:
            note(None, m)
        return WeatherResult(lw1, lw2, None, phi1, factors=factors, notes=notes,
                             inputs=_inputs(w), overrides=list(w.overrides),
                             windage=w.windage, **empty)

    phi_start = phi0 - phi1
    h, g = _mirrored(curve, phi_start)
    roots, direction = crossing_angles(h, g, lw2, start_deg=phi0, return_direction=True)
    up = np.nonzero(direction > 0)[0]
    theta_f = math.inf if curve.theta_f is None else curve.theta_f
    if up.size == 0:
        phi_a = phi_c = None
        phi2 = min(theta_f, phi2_max, float(h[-1]))
        area_a = lw2 * (phi2 - phi_start) * DEG - area_under(h, g, phi_start, phi2)
        area_b = 0.0
        notes.append(f"lw2 = {lw2:.4f} m exceeds GZ beyond φ0: area b = 0")
    else:
        phi_a = float(roots[up[0]])
        down = roots[(direction < 0) & (roots > phi_a)]
        phi_c = float(down[0]) if down.size else None
        phi2 = min(theta_f, phi2_max, math.inf if phi_c is None else phi_c)
        if phi2 > h[-1]:
            raise TrihydroError(
                f"weather criterion: the GZ curve ends at {h[-1]:g}°, before φ2 = "
                f"{phi2:g}°; extend it")
        area_a = lw2 * (phi_a - phi_start) * DEG - area_under(h, g, phi_start, phi_a)
        if phi2 <= phi_a:
            area_b = 0.0
            notes.append(f"φ2 = {phi2:.2f}° is below the lw2 intercept {phi_a:.2f}°: "
                         f"area b = 0")
        else:
            area_b = area_under(h, g, phi_a, phi2) - lw2 * (phi2 - phi_a) * DEG
    for m in notes[len(w.notes):]:
        note(None, m)
    return WeatherResult(lw1, lw2, phi0, phi1, phi2, phi_start, phi_a, phi_c,
                         float(area_a), float(area_b), factors, notes, inputs=_inputs(w),
                         overrides=list(w.overrides), windage=w.windage)


def _unstable(w, lw1, lw2, b_over_d, og, c):
    """The result for a condition's GM <= 0 (a load_weather default: a file's is refused),
    a trial of a KG search above the metacentre: no roll period T = 2 C B / √GM, so no
    φ1, and no stable equilibrium to heel from; the criterion is not met."""
    notes = list(w.notes)
    notes.append(f"GM = {w.gm:.4g} m is not positive: no roll period T = 2 C B / √GM, no "
                 f"angle of roll φ1 and no steady-wind heel φ0 from a stable upright; the "
                 f"weather criterion is not met")
    for m in notes[len(w.notes):]:
        note(None, m)
    k = float(w.k) if w.k is not None else factor_k(w.bilge, w.bilge_keel_area,
                                                     w.length_wl, w.breadth)
    factors = {"X1": factor_x1(b_over_d), "X2": factor_x2(w.block_coefficient), "k": k,
               "r": factor_r(w.kg, w.draft), "s": None, "T": None, "C": c, "OG": og,
               "B_over_d": b_over_d, "block_coefficient": w.block_coefficient,
               "wind_pressure": w.wind_pressure, "windage_area": w.windage_area,
               "windage_lever": w.windage_lever}
    return WeatherResult(lw1, lw2, None, None, None, None, None, None, None, None, factors,
                         notes, inputs=_inputs(w), overrides=list(w.overrides),
                         windage=w.windage)


def _inputs(w):
    """Each input of the criterion with its value and where it came from."""
    vals = {"displacement": w.displacement, "draft": w.draft, "kg": w.kg, "gm": w.gm,
            "breadth": w.breadth, "length_wl": w.length_wl,
            "block_coefficient": w.block_coefficient, "area": w.windage_area,
            "lever": w.windage_lever, "pressure": w.wind_pressure, "bilge": w.bilge,
            "bilge_keel_area": w.bilge_keel_area}
    out = {k: {"value": v, "source": w.sources.get(k, w.source)} for k, v in vals.items()}
    out["OG"] = {"value": w.kg - w.draft, "source": "KG − d"}
    if w.roll_angle is not None:
        out["roll_angle"] = {"value": w.roll_angle, "source": w.sources.get("roll_angle",
                                                                            w.source)}
    if w.k is not None:
        out["k"] = {"value": w.k, "source": w.sources.get("roll_k", w.source)}
    return out

