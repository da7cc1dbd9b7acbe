"""Heeling moments of passenger ships after damage (SOLAS-90, SOLAS II-1 Reg. 7-2.4.1.2).

The residual GZmax of a passenger ship must be at least M_heel/Δ + 0.04 m (SOLAS-90
II-1/8.2.3.3), with M_heel the greatest of three moments (t·m):

passenger crowding
    M_p = (0.075 · N_p) · (0.45 · B): N_p passengers of 75 kg crowded to one side, at
    0.45 B from the centreline (Reg. 7-2.4.1.2; B the breadth, by default the hulls'
    greatest). With ``[[heeling.deck]]`` areas instead: 4 persons/m² of 75 kg each on the
    available deck areas towards one side, the decks with the largest lever filled first
    (the most adverse distribution) until all N_p are placed (if N_p is given):
    M_p = Σ 0.075 · n_i · |y_i|, n_i = min(4 A_i, N_p left).
launching of survival craft
    all fully loaded davit-launched survival craft on one side swung out:
    M_s = Σ m_i · |y_i| over the craft on the side the ship heels to (the larger side when
    it floats upright), m_i the loaded mass (t), y_i the transverse position swung out (m).
wind
    M_w = P · A · Z / 9806 (t·m), P = 120 N/m² (``wind_pressure``), A the projected
    lateral area above the damaged waterplane, from the model (hulls' dry parts and
    ``windage`` components, :func:`trihydro.stability.windage.lateral_areas`), and Z from
    the centre of A to T/2 below the waterline (T the damaged draft); or ``wind_area`` and
    ``wind_lever`` given.

A typed moment (``passenger_moment``, ``survival_craft_moment``, ``wind_moment``, t·m)
overrides the computed one, and the output lists it as typed. The inputs are the cases
file's ``[heeling]`` table (docs/damage.md).
"""
from __future__ import annotations

import math

from ..datafile import check_table
from ..errors import TrihydroError

#: Mass of a passenger (t) and the crowding density (persons/m²) of the rule.
PERSON_MASS = 0.075
PERSONS_PER_M2 = 4.0
#: Wind pressure of SOLAS II-1 Reg. 7-2.4.1.2 (N/m²), and the rule's own divisor
#: (N per t·m/m: 1000 g with g = 9.806, as the Weather criterion writes its own g).
WIND_PRESSURE = 120.0
WIND_DIVISOR = 9806.0
KINDS = ("passenger", "survival_craft", "wind")
KEYS = ("passengers", "breadth", "deck", "survival_craft", "wind_pressure", "wind_area",
        "wind_lever", "passenger_moment", "survival_craft_moment", "wind_moment")


def _num(v, where, positive=False, allow_zero=True):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise TrihydroError("%s must be a number" % where)
    if v < 0 or (positive and not allow_zero and v == 0):
        raise TrihydroError("%s must be %s (got %r)" % (
            where, "positive" if not allow_zero else "at least 0", v))
    return float(v)


def parse_heeling(d, where="[heeling]"):
    """Check a ``[heeling]`` table; returns a plain dict (numbers as floats)."""
    if d is None:
        return None
    check_table(d, where, KEYS)
    out = {}
    if "passengers" in d:
        n = d["passengers"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise TrihydroError("%s: passengers must be a whole number >= 0" % where)
        out["passengers"] = int(n)
    for k in ("breadth", "wind_area", "wind_lever"):
        if k in d:
            out[k] = _num(d[k], "%s: %s" % (where, k), True, k == "wind_lever")
    out["wind_pressure"] = _num(d.get("wind_pressure", WIND_PRESSURE),
                                "%s: wind_pressure (N/m²)" % where)
    for k in ("passenger_moment", "survival_craft_moment", "wind_moment"):
        if k in d:
            out[k] = _num(d[k], "%s: %s (t·m)" % (where, k))
    if ("wind_area" in d) != ("wind_lever" in d):
        raise TrihydroError("%s: give both wind_area (m²) and wind_lever (m), or neither "
                            "(the model's windage)" % where)
    for key, fields in (("deck", ("area", "y")), ("survival_craft", ("mass", "y"))):
        items = d.get(key) or []
        if not isinstance(items, list):
            raise TrihydroError("%s: [[heeling.%s]] must be a list of tables" % (where, key))
        rows = []
        for i, e in enumerate(items, 1):
            w = "%s: [[heeling.%s]] #%d" % (where, key, i)
            check_table(e, w, ("name",) + fields)
            for k in fields:
                if k not in e:
                    raise TrihydroError('%s: missing key "%s"' % (w, k))
            a = _num(e[fields[0]], "%s: %s" % (w, fields[0]))
            y = e["y"]
            if isinstance(y, bool) or not isinstance(y, (int, float)) or not math.isfinite(y):
                raise TrihydroError("%s: y must be a number (m, > 0 to port)" % w)
            rows.append({"name": str(e.get("name") or "%s %d" % (key, i)), fields[0]: a,
                         "y": float(y)})
        if rows:
            out[key] = rows
    return out


def _passenger(spec, body, notes):
    n = spec.get("passengers")
    decks = spec.get("deck")
    if decks:
        left = math.inf if n is None else float(n)
        placed, m = [], 0.0
        for dk in sorted(decks, key=lambda e: -abs(e["y"])):
            k = min(PERSONS_PER_M2 * dk["area"], left)
            left -= k
            m += PERSON_MASS * k * abs(dk["y"])
            placed.append({"deck": dk["name"], "persons": k, "y": dk["y"]})
        if n is not None and left > 0:
            notes.append("heeling: the decks hold %g of the %d passengers at 4 persons/m²; "
                         "the rest are left out of the crowding moment" % (n - left, n))
        return m, {"method": "4 persons/m² of 75 kg on the decks towards one side, the "
                   "largest levers first", "decks": placed}
    if n is None:
        return None, None
    if "breadth" in spec:
        b, how = spec["breadth"], "given"
    else:
        lo = min(float(c.vertices[:, 1].min()) for c in body.hulls)
        hi = max(float(c.vertices[:, 1].max()) for c in body.hulls)
        b, how = hi - lo, "the hulls' greatest breadth"
    return PERSON_MASS * n * 0.45 * b, {
        "method": "(0.075·Np)·(0.45·B), SOLAS II-1 Reg. 7-2.4.1.2", "passengers": n,
        "breadth": b, "breadth_from": how}


def _survival(spec, side):
    craft = spec.get("survival_craft")
    if not craft:
        return None, None
    port = sum(c["mass"] * abs(c["y"]) for c in craft if c["y"] > 0)
    stbd = sum(c["mass"] * abs(c["y"]) for c in craft if c["y"] < 0)
    if side > 0:
        m, which = stbd, "starboard"
    elif side < 0:
        m, which = port, "port"
    else:
        m, which = max((port, "port"), (stbd, "starboard"))
    return m, {"method": "all davit-launched survival craft on the %s side swung out, "
               "fully loaded" % which, "side": which,
               "craft": [c["name"] for c in craft if (c["y"] < 0) == (which == "starboard")
                         and c["y"] != 0]}


def _wind(spec, body, plane, draft):
    p = spec.get("wind_pressure", WIND_PRESSURE)
    if "wind_area" in spec:
        a, z, how = spec["wind_area"], spec["wind_lever"], "given"
    else:
        from ..stability.windage import lateral_areas
        la = lateral_areas(body, plane, lever="half_draught", draft=draft)
        a, z, how = la.windage_area, la.lever_z, (
            "the model above the damaged waterplane (%s); Z to T/2 = %.4g m below it"
            % (", ".join(la.components), draft / 2))
    return p * a * z / WIND_DIVISOR, {
        "method": "P·A·Z/9806, SOLAS II-1 Reg. 7-2.4.1.2", "pressure": p, "area": a,
        "lever": z, "from": how}


def heeling_moments(spec, body, plane, draft, side, notes=None):
    """The three heeling moments of a damaged passenger ship and the greatest (t·m).

    Parameters
    ----------
    spec : dict from :func:`parse_heeling`
    body : Body
        The intact model (hulls and ``windage`` components, for the wind's area).
    plane : Plane
        The damaged equilibrium's waterplane.
    draft : float
        The damaged draft T (m), for Z to T/2.
    side : {1, -1, 0}
        The side the ship heels to (1 starboard, -1 port, 0 upright).

    Returns
    -------
    dict
        ``{"passenger", "survival_craft", "wind": {"moment", "typed", ...} or None,
        "moment": M_heel, "governing": kind, "typed": [kinds typed in]}``.
    """
    notes = [] if notes is None else notes
    out, typed = {}, []
    for kind, fn in (("passenger", lambda: _passenger(spec, body, notes)),
                     ("survival_craft", lambda: _survival(spec, side)),
                     ("wind", lambda: _wind(spec, body, plane, draft))):
        key = kind + "_moment"
        m, info = fn() if key not in spec else (spec[key], {"method": "typed in"})
        if key in spec:
            typed.append(kind)
        out[kind] = None if m is None else dict(info, moment=float(m), typed=key in spec)
    given = [(v["moment"], k) for k, v in out.items() if v is not None]
    m, gov = max(given) if given else (0.0, None)
    out.update(moment=float(m), governing=gov, typed=typed)
    return out
