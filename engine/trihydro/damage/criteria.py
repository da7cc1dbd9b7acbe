"""Residual (damage) stability criteria: data files of checks on the final-stage curve.

A damage criteria file (``data/damage_marpol.toml`` and siblings; format in
``docs/damage.md``) lists ``[[criterion]]`` entries of these types, each on the GZ curve of
the damaged ship on the side it heels to, from its equilibrium heel θe:

``heel``
    |θe| ≤ required (deg); ``required_deck_dry`` is the limit when the deck edge stays
    dry at the equilibrium; ``required_by_count`` = [one, two, ...] by the number of
    compartments flooded;
``range``
    the range of positive GZ beyond the equilibrium, min(θv, ``to``) − θe ≥ required (deg);
``gz_max``
    GZmax over [θe, min(θv, ``to``)] ≥ required (m); ``heeling = true`` and ``plus`` (m)
    raise it to max(required, M_heel/Δ + plus), M_heel the greatest heeling moment of
    :mod:`trihydro.damage.heeling` (SOLAS-90); a typed ``moment`` (t·m) is M_heel instead;
``area``
    area under GZ over [θe, min(θv, ``to``)] ≥ required (m·rad);
``gm``
    the damaged GM at the equilibrium ≥ required (m);
``openings``
    no opening to progressive flooding under the water at the equilibrium (count ≤ 0).

``to`` is a bound as in the intact criteria files: a number or a symbol or a list (the
least wins); symbols are ``theta_f`` (first immersion of an opening to progressive
flooding), ``theta_v``, ``theta_d``, and numbers or ``"theta_e+22"`` relative to the
equilibrium; ``to_by_count`` = [one, two, ...] adds an angle by the number of compartments
flooded. ``[s_factor]`` (``theta_min``, ``theta_max``) asks for the SOLAS 2009 factor
s = K·[(min(GZmax, 0.12)/0.12)·(min(Range, 16)/16)]^¼, reported as a figure, GZmax and
Range taken from θe to the first of θv and θf (Reg. 7-2.1).

``[intermediate]`` (``verdict``, ``s_factor``, ``reference``, ``description`` and its own
``[[intermediate.criterion]]`` entries of the same types) judges each added-weight stage on
that stage's own GZ curve, from its own equilibrium heel; ``verdict = true`` makes the
case's pass/fail include the stages (else they are reported), ``s_factor = true`` reports
SOLAS 2009's s_intermediate (:func:`s_intermediate`).

The primitives used from :mod:`trihydro.stability.criteria` are ``area_under`` and
``gz_max_between``; new here are :func:`range_beyond_equilibrium`, :func:`s_factor` and
:func:`s_intermediate` (a rule needs them).
"""
from __future__ import annotations

import math
import os
import re

import numpy as np

from ..datafile import check_table, read_data
from ..errors import TrihydroError
from ..stability.criteria import CriterionResult, area_under, gz_max_between  # noqa: F401
from ..stability.criteria.files import is_number

DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data")
#: Bundled damage criteria files, by short name.
BUNDLED = {"marpol": "damage_marpol.toml", "ibc": "damage_marpol.toml",
           "igc": "damage_igc.toml", "icll": "damage_icll.toml",
           "solas90": "damage_solas90.toml"}
TYPES = {"heel": ("deg", "<="), "range": ("deg", ">="), "gz_max": ("m", ">="),
         "area": ("m·rad", ">="), "gm": ("m", ">="), "openings": ("-", "<=")}
_KEYS = {"heel": ("required_deck_dry",), "range": ("to", "to_by_count"),
         "gz_max": ("to", "to_by_count", "moment", "plus", "heeling"),
         "area": ("to", "to_by_count"), "gm": (), "openings": ()}
#: Keys of the ``[intermediate]`` table.
INTERMEDIATE_KEYS = ("verdict", "s_factor", "reference", "description", "criterion")
_COMMON = ("id", "type", "description", "reference", "required", "required_by_count")
_BOUND = re.compile(r"^\s*(theta_e|theta_f|theta_v|theta_d)\s*(?:\+\s*([0-9.]+))?\s*$")


def range_beyond_equilibrium(heel_deg, gz, theta_e, exact=None):
    """θv and the range of positive righting levers beyond the equilibrium heel θe.

    On the computed curve (heel increasing, GZ > 0 righting): from θe, the first heel
    after GZ has been positive where it falls to ≤ 0 is θv, linearly interpolated
    between the two computed heels around it, or ``exact(a, b)`` of those heels (the
    root on the exact curve: :func:`trihydro.stability.search.vanishing_on_curve`).

    Returns
    -------
    (theta_v or None, range (deg))
        None when GZ stays positive to the end of the curve (the range is then measured
        to the last heel, and is a lower bound); range 0 if GZ is never positive.
    """
    h = np.asarray(heel_deg, float)
    g = np.asarray(gz, float)
    sel = h >= theta_e - 1e-9
    x, y = h[sel], g[sel]
    pos = np.nonzero(y > 0)[0]
    if not len(pos):
        return theta_e, 0.0
    i0 = int(pos[0])
    down = np.nonzero((y[i0:-1] > 0) & (y[i0 + 1:] <= 0))[0]
    if not len(down):
        return None, float(x[-1] - theta_e)
    i = i0 + int(down[0])
    if exact is not None and y[i + 1] < 0:
        tv = float(exact(float(x[i]), float(x[i + 1])))
    else:
        tv = float(x[i] + (x[i + 1] - x[i]) * y[i] / (y[i] - y[i + 1]))
    return tv, tv - theta_e


def s_factor(gz_max, rng, theta_e, theta_min, theta_max):
    """SOLAS 2009 (II-1 Reg. 7-2) survival factor of the final stage.

    s = K·[(min(GZmax, 0.12)/0.12)·(min(Range, 16)/16)]^¼, with K = 1 at θe ≤ θmin, 0 at
    θe ≥ θmax and √((θmax − θe)/(θmax − θmin)) between (angles in deg, GZ in m).
    """
    te = abs(theta_e)
    if te <= theta_min:
        K = 1.0
    elif te >= theta_max:
        K = 0.0
    else:
        K = math.sqrt((theta_max - te) / (theta_max - theta_min))
    g = max(0.0, min(gz_max, 0.12)) / 0.12
    r = max(0.0, min(rng, 16.0)) / 16.0
    return K * (g * r) ** 0.25


def s_intermediate(gz_max, rng, heel, heel_max=15.0):
    """SOLAS 2009 (II-1 Reg. 7-2.2, passenger ships) survival factor of an intermediate stage.

    s_intermediate = [(min(GZmax, 0.05)/0.05)·(min(Range, 7)/7)]^¼, and 0 when the stage's
    heel exceeds ``heel_max`` (15°); GZ in m, angles in deg. (:func:`evaluate_stage` takes
    Range and GZmax from θe to the first of θv and θf.)
    """
    if abs(heel) > heel_max:
        return 0.0
    g = max(0.0, min(gz_max, 0.05)) / 0.05
    r = max(0.0, min(rng, 7.0)) / 7.0
    return (g * r) ** 0.25


def evaluate_stage(inter, curve):
    """An intermediate stage judged by the ``[intermediate]`` criteria of a file.

    Parameters
    ----------
    inter : dict
        ``rules["intermediate"]`` from :func:`load_damage_criteria`.
    curve : dict
        The stage's curve, as :func:`evaluate` takes it (the stage's θe, GM, openings).

    Returns
    -------
    (list of CriterionResult, s_intermediate or None)
        s_intermediate when the table asks for it (``s_factor = true``).
    """
    out, _ = evaluate({"criteria": inter["criteria"], "s_factor": None}, curve)
    si = None
    if inter.get("s_factor"):
        h, g = np.asarray(curve["heel"], float), np.asarray(curve["gz"], float)
        te = float(curve["theta_e"])
        tv, _ = range_beyond_equilibrium(h, g, te, curve.get("vanishing"))
        # The range ends where GZ vanishes or an opening to progressive flooding goes
        # under (θf), whichever comes first.
        end = min(float(h[-1]), math.inf if tv is None else tv,
                  math.inf if curve.get("theta_f") is None else float(curve["theta_f"]))
        rng = max(0.0, end - te)
        gmax = gz_max_between(h, g, te, end)[0] if rng > 0 else 0.0
        si = s_intermediate(gmax, rng, te)
    return out, si


def _bound(v, where):
    items = v if isinstance(v, list) else [v]
    out = []
    for it in items:
        if is_number(it):
            out.append(("abs", float(it), None))
            continue
        m = _BOUND.match(str(it)) if isinstance(it, str) else None
        if not m:
            raise TrihydroError('%s: bound %r: use a number (deg) or theta_f, theta_v, '
                                'theta_d, "theta_e+N"' % (where, it))
        try:
            off = float(m.group(2) or 0.0)
        except ValueError:              # "theta_e+1..2"
            off = math.nan
        if not math.isfinite(off):
            raise TrihydroError("%s: bound %r: the angle after + must be a finite number (deg)"
                                % (where, it))
        out.append(("sym", off, m.group(1)))
    return out


def _finite_hint(v):
    """What is wrong with a number of ``v`` (a number or a list) that is not finite (nan,
    inf, 1e400, an integer of hundreds of digits), for the message; "" if none is."""
    items = v if isinstance(v, list) else [v]
    bad = [x for x in items if isinstance(x, (int, float)) and not isinstance(x, bool)
           and not is_number(x)]
    if not bad:
        return ""
    x = bad[0]
    return " (finite; got %s)" % (repr(x) if isinstance(x, float) else
                                  "an integer of %d digits" % len(str(abs(x))))


def _criteria_list(entries, name, section):
    """The checked ``[[criterion]]`` entries of a damage criteria file."""
    if entries is not None and not isinstance(entries, list):
        raise TrihydroError("%s: [[%s]] must be a list of tables" % (name, section))
    crits = []
    seen = set()
    for i, e in enumerate(entries or [], 1):
        where = "%s: [[%s]] #%d" % (name, section, i)
        if not isinstance(e, dict):
            raise TrihydroError("%s: must be a table" % where)
        t = e.get("type")
        if t not in TYPES:
            raise TrihydroError("%s: type %r (known: %s)" % (where, t, ", ".join(TYPES)))
        for k in e:
            if k not in _COMMON and k not in _KEYS[t]:
                raise TrihydroError('%s: unknown key "%s" for type "%s"' % (where, k, t))
        c = dict(e)
        c.setdefault("id", "%s_%d" % (t, i))
        if not (isinstance(c["id"], str) and c["id"].strip()):
            raise TrihydroError('%s: key "id" must be a non-empty string' % where)
        if c["id"] in seen:
            raise TrihydroError('%s ("%s"): duplicate id "%s"' % (where, c["id"], c["id"]))
        seen.add(c["id"])
        if "required" not in c and "required_by_count" not in c:
            if t != "openings":
                raise TrihydroError('%s: missing key "required"' % where)
            c["required"] = 0
        if "heeling" in c and not isinstance(c["heeling"], bool):
            raise TrihydroError('%s: key "heeling" must be true or false' % where)
        for k in ("required", "required_deck_dry", "moment", "plus"):
            if k in c and not is_number(c[k]):
                raise TrihydroError('%s: key "%s" must be a number%s'
                                    % (where, k, _finite_hint(c[k])))
        if "required_by_count" in c:
            r = c["required_by_count"]
            if not (isinstance(r, list) and r and all(is_number(x) for x in r)):
                raise TrihydroError('%s: required_by_count must be a list of numbers%s'
                                    % (where, _finite_hint(r)))
        if "to" in c:
            c["to"] = _bound(c["to"], where)
        if "to_by_count" in c:
            r = c["to_by_count"]
            if not (isinstance(r, list) and r and all(is_number(x) for x in r)):
                raise TrihydroError('%s: to_by_count must be a list of angles (deg)%s'
                                    % (where, _finite_hint(r)))
        crits.append(c)
    return crits


def _intermediate(d, name):
    """The ``[intermediate]`` table: criteria on each added-weight stage's curve."""
    if d is None:
        return None
    check_table(d, "%s: [intermediate]" % name, INTERMEDIATE_KEYS)
    for k in ("verdict", "s_factor"):
        if k in d and not isinstance(d[k], bool):
            raise TrihydroError("%s: [intermediate] %s must be true or false" % (name, k))
    crits = _criteria_list(d.get("criterion"), name, "intermediate.criterion")
    if not crits and not d.get("s_factor"):
        raise TrihydroError("%s: [intermediate] has no [[intermediate.criterion]] entries"
                            % name)
    return {"verdict": bool(d.get("verdict", False)), "s_factor": bool(d.get("s_factor", False)),
            "reference": str(d.get("reference", "")),
            "description": str(d.get("description", "intermediate stages of flooding")),
            "criteria": crits}


def load_damage_criteria(source):
    """Read a damage criteria file (path, bundled short name, or mapping)."""
    if isinstance(source, dict):
        data, name = source, "<criteria>"
    else:
        path = os.fspath(source)
        if path.lower() in BUNDLED:
            path = os.path.join(DATA, BUNDLED[path.lower()])
        data, name = read_data(path, "damage criteria file", {
            "missing": "{path}: no such file (or use one of %s)" % ", ".join(sorted(BUNDLED))
        })[:2]
    if not isinstance(data, dict):
        raise TrihydroError("%s: the top level must be a table" % name)
    for k in data:
        if k not in ("meta", "criterion", "s_factor", "intermediate"):
            raise TrihydroError('%s: unknown top-level key "%s" (known: meta, criterion, '
                                's_factor, intermediate)' % (name, k))
    crits = _criteria_list(data.get("criterion"), name, "criterion")
    inter = _intermediate(data.get("intermediate"), name)
    sf = data.get("s_factor")
    if sf is not None:
        if not (isinstance(sf, dict) and all(is_number(sf.get(k))
                                              for k in ("theta_min", "theta_max"))):
            raise TrihydroError("%s: [s_factor] needs theta_min and theta_max (deg)%s"
                                % (name, _finite_hint(list(sf.values()) if isinstance(
                                    sf, dict) else sf)))
    if not crits and sf is None and inter is None:
        raise TrihydroError("%s: no [[criterion]] entries" % name)
    meta = data.get("meta") or {}
    return {"name": str(meta.get("name", name)), "source": name, "criteria": crits,
            "s_factor": sf, "intermediate": inter}


def evaluate(rules, curve):
    """Evaluate damage criteria on a final-stage curve.

    Parameters
    ----------
    rules : dict from :func:`load_damage_criteria`
    curve : dict
        ``heel`` (deg, increasing, on the side the ship heels to, from at most θe),
        ``gz`` (m, > 0 righting), ``theta_e`` (deg, ≥ 0), ``theta_f``, ``theta_d``
        (deg or None), ``gm`` (m), ``displacement`` (t), ``count`` (compartments
        flooded), ``openings_under`` (openings to progressive flooding under water at
        θe), ``deck_dry`` (bool: the deck edge is above water at θe),
        ``heeling_moment`` (t·m or None) and ``heeling_from`` (what gave it); optional
        ``vanishing``: θv solved on the exact curve between two computed heels,
        ``vanishing(a, b)`` (:func:`range_beyond_equilibrium`'s ``exact``).

    Returns
    -------
    (list of CriterionResult, s-factor dict or None)
    """
    h, g = np.asarray(curve["heel"], float), np.asarray(curve["gz"], float)
    te = float(curve["theta_e"])
    tv, rng = range_beyond_equilibrium(h, g, te, curve.get("vanishing"))
    sym = {"theta_e": te, "theta_v": math.inf if tv is None else tv,
           "theta_f": math.inf if curve.get("theta_f") is None else curve["theta_f"],
           "theta_d": math.inf if curve.get("theta_d") is None else curve["theta_d"]}
    end = float(h[-1])

    def upto(c):
        b = sym["theta_v"]
        for kind, v, s in c.get("to", []):
            b = min(b, v if kind == "abs" else sym[s] + v)
        if "to_by_count" in c:
            lst = c["to_by_count"]
            b = min(b, float(lst[min(n, len(lst)) - 1]))
        return min(b, end)

    out = []
    n = int(curve.get("count", 1))
    for c in rules["criteria"]:
        t = c["type"]
        unit, cmp = TYPES[t]
        req = c.get("required")
        if "required_by_count" in c:
            lst = c["required_by_count"]
            req = lst[min(n, len(lst)) - 1]
        details, notes = {}, []
        if t == "heel":
            actual = abs(te)
            if "required_deck_dry" in c and curve.get("deck_dry"):
                req = c["required_deck_dry"]
                notes.append("the deck edge stays dry at the equilibrium")
        elif t == "range":
            b = upto(c)
            actual = max(0.0, b - te)
            details["to"] = b
        elif t in ("gz_max", "area"):
            b = upto(c)
            details["to"] = b
            if b <= te:
                actual = 0.0
            elif t == "gz_max":
                actual, at = gz_max_between(h, g, te, b)
                details["angle"] = at
                if "moment" in c:
                    details["heeling_moment"] = float(c["moment"])
                    details["heeling_moment_from"] = "typed in the criteria file"
                elif c.get("heeling"):
                    m = curve.get("heeling_moment")
                    details["heeling_moment"] = 0.0 if m is None else float(m)
                    details["heeling_moment_from"] = curve.get("heeling_from") or "none"
                    if m is None:
                        notes.append("no heeling-moment inputs ([heeling] in the cases file): "
                                     "M_heel = 0")
                if "heeling_moment" in details:
                    req = max(req, details["heeling_moment"] / curve["displacement"]
                              + c.get("plus", 0.0))
            else:
                actual = area_under(h, g, te, b)
        elif t == "gm":
            actual = float(curve["gm"])
        else:
            actual = float(len(curve.get("openings_under") or []))
            if actual:
                notes.append("under water: " + ", ".join(curve["openings_under"]))
        margin = actual - req if cmp == ">=" else req - actual
        out.append(CriterionResult(str(c["id"]), str(c.get("description", c["id"])),
                                   str(c.get("reference", "")), float(req), float(actual),
                                   unit, float(margin), bool(margin >= -1e-12), cmp,
                                   details, notes))
    sf = None
    if rules.get("s_factor"):
        p = rules["s_factor"]
        # SOLAS II-1 Reg. 7-2.1: GZmax and the range up to θv, where GZ turns negative or
        # an opening incapable of being closed weathertight goes under (θf here).
        top = min(sym["theta_v"], sym["theta_f"], end)
        srng = max(0.0, top - te) if rng > 0 else 0.0
        gmax = gz_max_between(h, g, te, top)[0] if srng > 0 else 0.0
        sf = {"s": s_factor(gmax, srng, te, p["theta_min"], p["theta_max"]),
              "gz_max": gmax, "range": srng, "theta_e": te,
              "theta_min": p["theta_min"], "theta_max": p["theta_max"]}
    return out, sf


def rows(results):
    """JSON rows of criterion results (as the intact criteria)."""
    def fin(v):
        return v if v is None or math.isfinite(v) else None
    return [{"id": r.id, "description": r.description, "reference": r.reference,
             "required": fin(r.required), "actual": fin(r.actual), "unit": r.unit,
             "margin": fin(r.margin), "passed": r.passed, "details": r.details,
             "notes": r.notes} for r in results]
