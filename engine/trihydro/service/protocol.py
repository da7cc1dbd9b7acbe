"""The CAD ↔ engine protocol: requests, their checks, the handlers, and the envelope.

The Rhino plugin and the Grasshopper components hand the engine a **payload** (the
JSON body contract of :func:`trihydro.io.loaders.body_from_payload`) and a **request**::

    {"command": "hydrostatics", "drafts": [1.0, 1.5, 2.0] | "auto", "rho": 1.025}
    {"command": "equilibrium", "mass": 1400, "cog": [35.78, 0, 7.5]}   # or "loading": {...}
    {"command": "gz", "mass": ..., "cog": ..., "heels": [0, 5, ...], "criteria": null}
    {"command": "tanks", "loading": {...loading-condition mapping (docs/tanks.md)...}}
                                          # or "loading_file": "condition.toml"
    {"command": "tank", "tank": "WB1", "fill": 0.5, "heel": 0, "trim": 0}
    {"command": "criteria", "curve": {"heel": [...], "gz": [...], "gm0": ...}}
    {"command": "criteria", "rules": null, "weather": "model" | "none" | "w.toml",
     "loading_file": "condition.toml" | "mass", "cog", "heels": [...]}   # with the model
    {"command": "damage", "cases": [{"name", "compartments", ...}] | "cases_file": "c.toml",
     "loading": {...} | "loading_file" | "mass", "cog", "criteria": "marpol", "method",
     "stages", "heels", "openings": [{"name", "point", "progressive"}]}
    {"command": "ping"}

and get back an **envelope**, ``{"ok": true, "protocol": 1, "engine": "0.1.0", "result":
{...}, "notes": [...]}`` or ``{"ok": false, "protocol": 1, "error": "message"}``. Results
are plain JSON (metres, body axes; NaN as null), the same whichever way they travelled.

**The protocol number** is checked on both sides. The transports stamp every request with
``"protocol": PROTOCOL``, and the engine refuses a request stamped with another number
(a request without one, typed by hand at ``trihydro run``, is taken as the current
protocol). The caller refuses an envelope of another protocol, or one without a number
(:func:`unwrap`). Either way the error names both numbers and says to install matching
versions: in subprocess mode the engine's Python may hold another trihydro than Rhino's.

:func:`handle` runs one request on a body and returns its envelope (errors inside it,
never raised); :func:`unwrap` is the caller's side. The transports that carry requests
and envelopes are in :mod:`trihydro.service.transport`.

This module imports only the standard library at the top (the engine is imported inside
the handlers), so a Python without numpy can still check requests and read envelopes.
"""
from __future__ import annotations

import math
import sys

from ..constants import DEFAULT_HEELS, RHO_SEA
from ..errors import TrihydroError
from .requests import budget, check_fields, check_value, shown

PROTOCOL = 1
COMMANDS = ("ping", "hydrostatics", "equilibrium", "gz", "tanks", "tank", "criteria",
            "damage")

# ---------------------------------------------------------------------------------------
# Request checking (pure Python)

def _short(v, width=60):
    s = repr(v)
    return s if len(s) <= width else s[:width - 3] + "..."


def _number(req, key, default=None, positive=False, required=False):
    v = req.get(key)
    if v is None:
        v = default
    if v is None:
        if required:
            raise TrihydroError("request %r: missing %r" % (req.get("command"), key))
        return None
    # A number is a JSON number: true is not 1, nor the string "41" 41 t.
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise TrihydroError("request %r: %s = %s is not a number"
                            % (req.get("command"), key, shown(v)))
    try:
        f = float(v)
    except OverflowError:
        raise TrihydroError("request %r: %s = %s is not a number"
                            % (req.get("command"), key, _short(v)))
    if not math.isfinite(f) or (positive and not f > 0):
        raise TrihydroError("request %r: %s = %r must be a %snumber"
                            % (req.get("command"), key, v, "positive " if positive else "finite "))
    if key == "rho":
        from ..hydro.tanks import check_density_unit
        check_density_unit(f, "request %r: rho = %r" % (req.get("command"), v))
    return f


def _numbers(req, key, n=None, limit=None):
    """The list of numbers ``req[key]`` (None when not given): a list, never a string
    read character by character, of ``n`` numbers when given, else at most ``limit``
    (default :data:`trihydro.limits.MAX_POINTS`, the request's ``max_points``)."""
    v = req.get(key)
    if v is None:
        return None
    if n is None and isinstance(v, (list, tuple)):
        from ..limits import check_count
        check_count(len(v), "request %r: %s" % (req.get("command"), key),
                    limit=budget(req, "max_points") if limit is None else limit,
                    option='"max_points":')
    check_value(list(v) if isinstance(v, tuple) else v, "point" if n == 3 else "numbers",
                "request %r" % req.get("command"), key)
    out = [float(x) for x in v]
    if (n is not None and len(out) != n) or not all(math.isfinite(x) for x in out):
        raise TrihydroError("request %r: %s must be %s finite numbers (got %r)"
                            % (req.get("command"), key, n or "a list of", v))
    return out


def _version():
    from .._version import __version__
    return __version__


def check_protocol(number, where):
    """TrihydroError unless ``number`` is this side's :data:`PROTOCOL`.

    ``where`` says which message carried it: "the request" (checked by the engine) or
    "the engine's reply" (checked by the caller).
    """
    if isinstance(number, bool) or number != PROTOCOL:
        raise TrihydroError(
            "protocol mismatch: %s speaks engine protocol %s, this side (trihydro %s) "
            "speaks %d: install the same trihydro version in Rhino's Python and in the "
            "engine's Python" % (where, "(none)" if number is None else repr(number),
                                 _version(), PROTOCOL))


def stamp(request):
    """A copy of the request with this side's protocol number (what the transports send)."""
    out = dict(request) if isinstance(request, dict) else request
    if isinstance(out, dict):
        out.setdefault("protocol", PROTOCOL)
    return out


def _what(request):
    """'the request "gz"' (its command), for messages."""
    cmd = request.get("command") if isinstance(request, dict) else None
    return 'the request "%s"' % cmd if isinstance(cmd, str) else "the request"


def parse_json(text, what, syntax=True):
    """JSON text (a request, an envelope) to Python, refusing a key given twice in one
    object (json alone keeps the last without a word): TrihydroError naming ``what``;
    also for text that is not JSON, unless ``syntax`` is False (then ValueError)."""
    from ..datafile import DUPLICATE, DuplicateKeyError, duplicate_message, json_loads
    try:
        return json_loads(text)
    except DuplicateKeyError as exc:
        raise TrihydroError(duplicate_message(what, exc, DUPLICATE))
    except ValueError as exc:
        if not syntax:
            raise
        raise TrihydroError("%s: not JSON (%s)" % (what, exc))


def parse_request(text, where="run"):
    """The JSON text of a request, parsed (duplicate keys refused): ``where`` names its
    source in the message, e.g. the ``--request`` argument."""
    return parse_json(text, "%s: the request %s" % (where, _short(text)))


def parse_envelope(text, request, where="engine"):
    """The JSON text of the engine's reply to ``request``, parsed: a reply that holds a
    key twice is refused, naming the request it answers (text that is not JSON at all
    raises ValueError: the caller says the engine did not answer)."""
    return parse_json(text, "%s: the reply to %s" % (where, _what(request)), syntax=False)


def check_request(request):
    """The request as a dict with a known command and this protocol, or TrihydroError."""
    if not isinstance(request, dict):
        raise TrihydroError("an engine request must be a JSON object with a \"command\" "
                            "(got %s)" % type(request).__name__)
    if "protocol" in request:
        check_protocol(request["protocol"], "the request")
    cmd = request.get("command")
    if cmd not in COMMANDS:
        raise TrihydroError("unknown engine command %r (use one of %s)"
                            % (cmd, ", ".join(COMMANDS)))
    return request


# ---------------------------------------------------------------------------------------
# The handlers (engine side: these import numpy and the kernel)

def _bbox(body):
    return [[float(x) for x in body.lo], [float(x) for x in body.hi]]


def _hydrostatics(body, req):
    from ..hydro.kernel import ROW_KEYS, UNITS, hydrostatics, upright_table

    rho = _number(req, "rho", RHO_SEA, positive=True)
    x_ref = _number(req, "x_ref")
    heel = _number(req, "heel", 0.0)
    trim = _number(req, "trim", 0.0)
    drafts = req.get("drafts", "auto")
    if drafts is None or drafts == "auto":
        from ..hydro.drafts import auto_drafts
        drafts = auto_drafts(body, rho)
    else:
        drafts = _numbers(req, "drafts")
        if not drafts:
            raise TrihydroError("request 'hydrostatics': give at least one draft")
    if heel == 0 and trim == 0:
        res = upright_table(body, drafts, rho=rho, x_ref=x_ref)
    else:
        res = [hydrostatics(body, draft=d, heel=heel, trim=trim, rho=rho, x_ref=x_ref)
               for d in drafts]
    rows = []
    for h in res:
        r = h.as_row()
        if req.get("loops", True):
            r["loops"] = [lp.tolist() for lp in h.loops()]
        rows.append(r)
    # Coefficients per hull beside the overall ones, as the command line gives them.
    from ..stability.coefficients import add_hull_coefficients
    add_hull_coefficients(body, rows, res, rho)
    return {"rho": rho, "x_ref": res[0].x_ref, "units": {k: UNITS[k] for k in ROW_KEYS},
            "rows": rows, "bbox": _bbox(body)}


def _load(body, req):
    """(solver load, Loading or None) from a request's mass/cog, loading or light ship.

    The centre of gravity is held to the rule of ``--cog`` (:func:`check_cog`: beyond the
    model's box grown by its size is an error; ``"allow_outside_cog": true`` in the
    request makes it a note of the envelope).
    """
    from ..stability.loads import FixedWeight, check_cog
    from ..loading.resolve import lightship_from_meta, parse_loading

    allow = req.get("allow_outside_cog") is True
    notes = req.setdefault("_notes", [])
    hint = 'set "allow_outside_cog": true in the request'

    cmd = req.get("command")
    if req.get("loading_file") is not None or req.get("loading") is not None:
        if req.get("loading_file") is not None:
            from ..loading.resolve import read_loading
            loading = read_loading(str(req["loading_file"])).resolve(body,
                                                                     method=req.get("method"))
        else:
            lc = parse_loading(req["loading"], source="request")
            loading = lc.resolve(body, method=req.get("method"))
        loading.check_cogs("request %r: the centre of gravity of the condition %s"
                           % (cmd, loading.condition.source), allow=allow, notes=notes,
                           hint=hint)
        return loading.load(), loading
    mass = _number(req, "mass", positive=True)
    cog = _numbers(req, "cog", 3)
    if mass is None and cog is None:
        ls = lightship_from_meta(body)
        if ls is None:
            raise TrihydroError(
                "%s: no loading: give a mass and a centre of gravity, or put the light ship "
                "in the document user text (trihydro.lightship.mass = t, "
                "trihydro.lightship.cog = x,y,z in m)" % (body.source or "model"))
        check_cog(body, ls.cog, "%s: the light ship's centre of gravity (document user text "
                  "trihydro.lightship.cog)" % (body.source or "model"), allow=allow,
                  notes=notes, hint=hint)
        return FixedWeight(ls.mass, ls.cog), None
    if mass is None or cog is None:
        raise TrihydroError("request %r: give both the mass (t) and the centre of gravity "
                            "[x, y, z] (m)" % cmd)
    check_cog(body, cog, "request %r: cog" % cmd, allow=allow, notes=notes, hint=hint)
    return FixedWeight(mass, cog), None


def waterplane_outline(body, plane, margin=0.1):
    """Four corners of a rectangle in ``plane`` covering the hulls, shape (4, 3)."""
    import numpy as np

    Q = plane.frame()
    lo, hi = body.lo, body.hi
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])])
    rel = (corners - plane.point) @ Q[:2].T
    a0, b0 = rel.min(axis=0)
    a1, b1 = rel.max(axis=0)
    da, db = margin * (a1 - a0), margin * (b1 - b0)
    uv = [(a0 - da, b0 - db), (a1 + da, b0 - db), (a1 + da, b1 + db), (a0 - da, b1 + db)]
    return [(plane.point + a * Q[0] + b * Q[1]).tolist() for a, b in uv]


def _equilibrium_dict(body, eq):
    h = eq.hydrostatics
    k = eq.plane.normal
    d = eq.as_dict()
    d["loops"] = [lp.tolist() for lp in h.loops()]
    d["bmt"] = float(h.bmt)
    d["metacentre"] = [float(x) for x in (eq.cob + h.bmt * k)]
    d["waterplane_outline"] = waterplane_outline(body, eq.plane)
    d["bbox"] = _bbox(body)
    return d


def _equilibrium(body, req):
    from ..stability.equilibrium import solve_equilibrium

    load, loading = _load(body, req)
    rho = _number(req, "rho", RHO_SEA, positive=True)
    eq = solve_equilibrium(body, load, rho=rho, x_ref=_number(req, "x_ref"))
    d = _equilibrium_dict(body, eq)
    if loading is not None:
        d["loading"] = loading.summary()
    return d


def _gz(body, req):
    from ..stability.criteria import evaluate
    from ..stability.gz import gz_curve

    load, loading = _load(body, req)
    rho = _number(req, "rho", RHO_SEA, positive=True)
    heels = _numbers(req, "heels") or list(DEFAULT_HEELS)
    weather = req.get("criteria") != "none" and req.get("weather", "model") not in (None,
                                                                                   "none")
    _check_solves(body, req, len(heels) * (2 if weather else 1), "%d heels (one "
                  "equilibrium solve each%s)" % (len(heels), ", twice for the weather "
                                                 "criterion" if weather else ""))
    flood = []
    if req.get("downflooding") is None:
        from ..stability.openings import model_downflooding
        flood = model_downflooding(body)
    for i, p in enumerate(req.get("downflooding") or []):    # checked by check_fields
        flood.append((p["name"] if p.get("name") is not None else "point %d" % (i + 1),
                      [float(x) for x in p["point"]]))
    fixed = req.get("fixed_trim")
    areas_from = req.get("areas_from", "equilibrium")
    def run(hs):
        return gz_curve(body, load, hs, rho=rho, fixed_trim=fixed, downflooding=flood or None,
                        x_ref=_number(req, "x_ref"), areas_from=areas_from,
                        to_list_side=True, open_edges="end")

    res = run(heels)
    more = None
    if weather:
        # The weather criterion rolls back to windward: a listed curve needs its other side.
        from ..stability.windage import curve_for_weather
        res, more = curve_for_weather(run, res, heels)
    d = res.as_dict()
    d["side"] = res.side
    if more:
        d["notes"].append(more)
    d["curve"] = {"heel": [p.heel for p in res.curve_points],
                  "gz": [p.gz for p in res.curve_points]}
    d["bbox"] = _bbox(body)
    rules = req.get("criteria")
    if rules != "none":
        winput = _weather_input(body, res, rho, req, d)
        try:
            try:
                crit = evaluate(rules, res.curve(), weather=winput, areas_from=areas_from)
            except TrihydroError as exc:
                if winput is None:
                    raise
                # The weather check needs what this curve lacks: the rest still stands.
                d.setdefault("notes", []).append("weather criterion not evaluated: %s" % exc)
                crit = evaluate(rules, res.curve(), areas_from=areas_from)
        except TrihydroError as exc:
            # A curve too short for the criteria is still a curve: draw it, say why.
            d["criteria"], d["passed"], d["criteria_error"] = [], None, str(exc)
        else:
            if crit.weather is not None:
                d["weather"] = crit.weather.as_dict()
            d["criteria"] = _criteria_rows(crit)
            d["passed"] = crit.passed
            d["criteria_source"] = crit.source
    if loading is not None:
        d["loading"] = loading.summary()
    return d


def _weather_input(body, res, rho, req, d):
    """The weather criterion's inputs for a GZ request
    (:func:`trihydro.stability.windage.weather_input`): ``weather`` is "model" (the
    default: the condition and the model's own windage), "none", a file path or a
    mapping in the weather-file layout (its values override); ``bilge`` and
    ``bilge_keel_area`` as on the command line. None where they cannot be had (no
    shapely in this Python and no file with the area and lever), with a note in
    ``d["notes"]``."""
    from ..stability.windage import weather_input
    src = req.get("weather", "model")
    if src is None or src == "none":
        return None
    try:
        bka = _number(req, "bilge_keel_area")
        winput, cond, notes = weather_input(
            body, res, rho, source=src, lever=req.get("windage_lever", "centroid"),
            bilge=req.get("bilge"), bilge_keel_area=bka)
    except TrihydroError as exc:
        d.setdefault("notes", []).append("weather criterion not evaluated: %s" % exc)
        return None
    d["weather_defaults"] = dict(cond["defaults"], per_hull=cond["hulls"],
                                 block_coefficient_from=cond["block_coefficient_from"])
    # The condition's own data, for criteria of this curve evaluated later (TH Criteria).
    d["model_wind"] = cond["wind"]
    d.setdefault("notes", []).extend(n for n in notes if n not in d.get("notes", []))
    return winput


def _criteria_rows(results):
    from ..stability.criteria import results_to_rows

    rows = results_to_rows(results)
    for r, c in zip(rows, results):
        r["compare"] = c.compare
    return rows


def _criteria(req):
    """Criteria of a finished curve. ``curve`` has ``heel``, ``gz`` (body axes), ``gm0``,
    ``theta_f``, ``theta_d``, ``displacement``, and for a listed body ``list_angle`` and
    ``side`` (−1 when it lists to port: the curve is read on that side). The weather
    criterion gets ``weather_defaults`` and ``wind`` (a GZ result's own, from the
    condition and the model's windage) and the optional ``weather`` file or mapping (its
    values override)."""
    from ..stability.criteria import GZCurve, evaluate, load_weather

    c = req.get("curve")
    if not isinstance(c, dict):
        raise TrihydroError("request 'criteria': \"curve\" must be {\"heel\": [...], \"gz\": "
                            "[...], \"gm0\": ..., \"theta_f\": ..., \"displacement\": ...}")
    heel, gz = _numbers(dict(c, command="criteria"), "heel"), \
        _numbers(dict(c, command="criteria"), "gz")
    side = -1 if c.get("side") == -1 else 1
    if heel is not None:
        # Heels in body axes, as a GZ result gives them: out of order is a mistake, not
        # something to sort away (only the port side's reading is reordered here).
        bad = [i for i in range(1, len(heel)) if not heel[i] > heel[i - 1]]
        if bad:
            i = bad[0]
            raise TrihydroError("request 'criteria': \"curve\" heel must be strictly "
                                "increasing (deg, body axes): %g then %g at entries %d and %d"
                                % (heel[i - 1], heel[i], i, i + 1))
    if heel is not None and gz is not None and len(heel) == len(gz):
        pairs = sorted(zip((side * h for h in heel), (side * g for g in gz)))
        heel, gz = [h for h, _ in pairs], [g for _, g in pairs]
    curve = GZCurve(heel, gz, gm0=c.get("gm0"), theta_f=c.get("theta_f"),
                    theta_d=c.get("theta_d"), displacement=c.get("displacement"),
                    list_angle=abs(_number(dict(c, command="criteria"), "list_angle", 0.0)),
                    floods_at_end=bool(c.get("floods_at_end")))
    out, winput = {"notes": []}, None
    src = req.get("weather")
    wd = req.get("weather_defaults")
    if src not in (None, "none") and (isinstance(wd, dict) or src != "model"):
        keys = ("length_wl", "breadth", "draft", "block_coefficient", "displacement", "gm",
                "kg")
        defaults = {k: wd.get(k) for k in keys} if isinstance(wd, dict) else \
            {"displacement": c.get("displacement"), "gm": c.get("gm0")}
        try:
            winput = load_weather(None if src == "model" else src, defaults,
                                  req.get("wind") if isinstance(req.get("wind"), dict)
                                  else None)
        except TrihydroError as exc:
            out["notes"].append("weather criterion not evaluated: %s" % exc)
    elif src not in (None, "none"):
        out["notes"].append("weather criterion not evaluated: the curve carries no condition "
                            "data (weather_defaults): compute it with the weather input "
                            "(model), or give the loading and the model")
    try:
        res = evaluate(req.get("rules"), curve, weather=winput)
    except TrihydroError as exc:
        if winput is None:
            raise
        out["notes"].append("weather criterion not evaluated: %s" % exc)
        res = evaluate(req.get("rules"), curve)
    out.update({"criteria": _criteria_rows(res), "passed": res.passed,
                "criteria_source": res.source})
    if res.weather is not None:
        out["weather"] = res.weather.as_dict()
    return out


#: What a condition's criteria request returns of the GZ result.
CRITERIA_KEYS = ("criteria", "passed", "criteria_source", "criteria_error", "weather",
                 "weather_defaults", "summary", "curve", "load", "loading", "notes")


def _criteria_condition(body, req):
    """Criteria of a condition, not of a finished curve: the GZ of the request's load
    (``loading_file``, ``loading`` or ``mass``/``cog``, at ``heels``) with ``rules`` and
    ``weather`` as in a GZ request (the model's own windage by default), so that the
    weather criterion gets its inputs from the condition and the model."""
    d = _gz(body, dict(req, command="gz", criteria=req.get("rules")))
    return {k: d[k] for k in CRITERIA_KEYS if k in d}


def _fluid_dict(st, tank_name, fill):
    d = st.as_dict()
    d.update(name=tank_name, fill=fill, cog=[float(x) for x in st.cog],
             loops=[lp.tolist() for lp in st.loops()])
    return d


def _tank(body, req):
    from ..geometry.plane import normal_from_angles
    from ..hydro.tanks import Tank

    name = req.get("tank")
    comp = body.component(str(name)) if name is not None else None
    if comp is None:
        tanks = body.tanks
        if len(tanks) != 1:
            raise TrihydroError("request 'tank': name the tank (the model has %s)"
                                % (", ".join('"%s"' % t.name for t in tanks) or "no tanks"))
        comp = tanks[0]
    fill = _number(req, "fill", required=True)
    if not 0.0 <= fill <= 1.0:
        raise TrihydroError("request 'tank': fill %g is out of range 0..1 (a fraction of the "
                            "capacity)" % fill)
    density = req.get("density")
    tank = Tank(comp, density=density if density is not None else
                (comp.density if comp.density is not None else RHO_SEA))
    k = normal_from_angles(_number(req, "heel", 0.0), _number(req, "trim", 0.0))
    st = tank.state(k, fill=fill)
    d = _fluid_dict(st, comp.name, fill)
    d.update(capacity=tank.capacity, bbox=_bbox(body))
    return d


def _tanks(body, req):
    from ..stability.equilibrium import solve_equilibrium

    if req.get("loading") is None and req.get("loading_file") is None:
        raise TrihydroError("request 'tanks': give the loading condition (\"loading\": "
                            "{\"tanks\": {\"WB1\": {\"fill\": 0.5, ...}}, ...})")
    load, loading = _load(body, req)
    rho = _number(req, "rho", RHO_SEA, positive=True)
    eq = solve_equilibrium(body, load, rho=rho, x_ref=_number(req, "x_ref"))
    k = eq.plane.normal
    tanks = []
    for t in loading.tanks:
        if t.free:
            st = t.tank.state(k, moulded=t.moulded, warm=False)
        else:
            st = t.upright
        d = _fluid_dict(st, t.name, t.fill)
        d.update(status=t.status, fsm_t=float(t.fsm_t), free=bool(t.free))
        tanks.append(d)
    return {"tanks": tanks, "loading": loading.summary(),
            "equilibrium": _equilibrium_dict(body, eq), "notes": list(loading.notes),
            "bbox": _bbox(body)}


def _damage(body, req):
    """Damage cases: each case's result (docs/damage.md) plus what the drawing needs:
    the damaged waterplane's outline and waterlines, and each flooded space's wet part."""
    import numpy as np
    from ..damage.cases import DamageCase, Opening, read_cases
    from ..damage.model import spaces_of, wet_outline
    from ..damage.solve import solve, to_json
    from ..geometry.plane import Plane
    from ..hydro.kernel import hydrostatics

    load, loading = _load(body, req)
    rho = _number(req, "rho", RHO_SEA, positive=True)
    openings = []
    if req.get("cases_file") is not None:
        cf = read_cases(str(req["cases_file"]))
        cases, openings = cf.cases, list(cf.openings)
    else:
        raw = req.get("cases")
        if not isinstance(raw, list) or not raw:
            raise TrihydroError("request 'damage': give \"cases\": [{\"name\", "
                                "\"compartments\": [...]}] or \"cases_file\"")
        cases = [DamageCase.from_dict(c, "request 'damage': cases[%d]" % i)
                 for i, c in enumerate(raw)]
    for i, o in enumerate(req.get("openings") or []):     # checked by check_fields
        openings.append(Opening(o["name"] if o.get("name") is not None
                                else "opening %d" % (i + 1),
                                np.asarray(o["point"], float).reshape(3),
                                o.get("progressive") is not False))
    heels = _numbers(req, "heels")
    from ..damage.solve import HEELS
    from ..limits import check_count
    method = req.get("method") or "lost-buoyancy"
    stages = int(_number(req, "stages", 5))
    check_count(len(cases), "request 'damage': cases", limit=budget(req, "max_points"),
                option='"max_points":')
    per_case = len(heels or HEELS) + 1 + (stages if method == "added-weight" else 0)
    _check_solves(body, req, len(cases) * per_case, "%d cases × %d solves (the heels of the "
                  "residual curve, the equilibrium%s)" % (
                      len(cases), per_case, ", the stages" if method == "added-weight"
                      else ""), cmd="damage")
    comps = {c.name: c for c in spaces_of(body)}
    out = []
    for c in cases:
        r = solve(body, loading if loading is not None else load, c,
                  criteria=req.get("criteria"), method=method,
                  stages=stages, heels=heels, openings=openings,
                  rho=rho)
        d = to_json(r)
        eq = d.get("equilibrium")
        if eq:
            pl = Plane(eq["waterplane"]["point"], eq["waterplane"]["normal"])
            h = hydrostatics(body, plane=pl, rho=rho)
            d["drawing"] = {
                "waterplane_outline": waterplane_outline(body, pl),
                "loops": [lp.tolist() for lp in h.loops()],
                "spaces": [dict(wet_outline(comps[f["name"]], pl), name=f["name"],
                                permeability=f["permeability"],
                                floodwater=f["floodwater"]) for f in d["flooded"]]}
        out.append(d)
    intact = out[0].get("intact") if out else None
    for d in out:
        d.pop("intact", None)
    return {"intact": intact, "cases": out, "bbox": _bbox(body)}


def _check_solves(body, req, solves, what, cmd="gz"):
    """The CLI's solves budget (``--max-solves``) on a request, before the first solve:
    the request's ``max_solves`` raises it."""
    from ..limits import check_solves
    check_solves(solves, len(body.tris), "request %r: %s" % (cmd, what),
                 limit=budget(req, "max_solves"), option='"max_solves":')


def _ping(req):
    return {"version": _version(), "python": sys.version.split()[0],
            "executable": sys.executable}


def handle(request, payload=None, body=None):
    """Run one request; the JSON-clean envelope (errors are in it, never raised).

    Parameters
    ----------
    request : dict
    payload : dict, optional
        The body as a JSON payload (used when ``body`` is not given).
    body : trihydro.hydro.body.Body, optional
    """
    try:
        from ..errors import numeric_warnings_as_errors
        with numeric_warnings_as_errors():       # never numpy's warnings on stderr
            req = dict(check_request(request))
            check_fields(req)
            cmd = req["command"]
            if cmd == "ping":
                result = _ping(req)
            elif cmd == "criteria" and "curve" in req:
                result = _criteria(req)
            else:
                if body is None:
                    if payload is None:
                        raise TrihydroError("request %r needs a model (the payload)" % cmd)
                    from ..hydro.payload import body_from_payload
                    body = body_from_payload(payload, source=str(payload.get("source") or
                                                                 "payload")
                                             if isinstance(payload, dict) else "payload")
                from ..hydro.references import check_x_ref
                check_x_ref(body, _number(req, "x_ref"), "request %r: x_ref" % cmd)
                result = {"hydrostatics": _hydrostatics, "equilibrium": _equilibrium,
                          "gz": _gz, "criteria": _criteria_condition, "tanks": _tanks,
                          "tank": _tank,
                          "damage": _damage}[cmd](body, req)
            result["command"] = cmd
            notes = (list(getattr(body, "notes", None) or []) + list(req.get("_notes") or [])
                     + list(result.pop("notes", None) or []))
            env = {"ok": True, "protocol": PROTOCOL, "engine": _version(), "result": result,
                   "notes": notes}
    except TrihydroError as exc:
        env = {"ok": False, "protocol": PROTOCOL, "error": str(exc)}
    except RecursionError:
        env = {"ok": False, "protocol": PROTOCOL, "error": "the request or the payload is "
               "nested too deeply to be one"}
    except MemoryError:
        env = {"ok": False, "protocol": PROTOCOL, "error": "out of memory (a request or a "
               "model too large for this machine; see max_points and max_solves)"}
    except Exception as exc:   # noqa: BLE001 -- a bug: said to be one, never a silent result
        env = {"ok": False, "protocol": PROTOCOL, "internal": True,
               "error": internal_error(exc)}
    from ..jsonable import plain
    return plain(env)


def internal_error(exc):
    """The message of an exception that is no user mistake (a bug in trihydro): what it
    was and where it was raised, to be reported (as the batch reports its own)."""
    import traceback
    frames = traceback.extract_tb(exc.__traceback__)
    at = ""
    if frames:
        f = frames[-1]
        at = " at %s:%s" % ("/".join(f.filename.replace("\\", "/").split("/")[-2:]),
                            f.lineno)
    return ("internal error (%s: %s%s): a bug in trihydro, not in the request; please "
            "report it with the request and the model" % (type(exc).__name__, exc, at))


def unwrap(envelope, where="engine"):
    """The result of an envelope, or TrihydroError with the engine's message.

    An envelope of another protocol (or of none) is refused first, whatever it says: its
    fields may not mean what this side reads them as.
    """
    if not isinstance(envelope, dict) or "ok" not in envelope:
        raise TrihydroError("%s: not an engine reply: %r" % (where, str(envelope)[:200]))
    check_protocol(envelope.get("protocol"), "the engine's reply (%s%s)"
                   % (where, ", trihydro %s" % envelope["engine"]
                      if isinstance(envelope.get("engine"), str) else ""))
    if not envelope["ok"]:
        raise TrihydroError(envelope.get("error") or "%s: failed without a message" % where)
    return envelope["result"]
