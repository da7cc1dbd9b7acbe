"""What each TriHydro command does: select, sample, call the engine, draw.

Every command reads the settings, asks its few questions, builds the payload of the
document's body, runs one or two engine requests through the chosen transport, and draws
the result with :mod:`trihydro.rhino.draw` on ``TriHydro::...`` layers (re-running replaces
the drawing). Lengths are typed and shown in document units; masses in tonnes. User
mistakes are one line on the command line, never a traceback.
"""
import math
import os
import shutil
from typing import Any, Dict

from . import ui
from .engine import EngineNotFound, modules
from .settings import Settings

COMMANDS = ("TriHydroHydrostatics", "TriHydroEquilibrium", "TriHydroGZ", "TriHydroTanks",
            "TriHydroDamage", "TriHydroReport", "TriHydroSettings")


def _doc():
    import Rhino
    import scriptcontext
    return scriptcontext.doc or Rhino.RhinoDoc.ActiveDoc


class SettingsError(Exception):
    """A setting the user typed is not acceptable."""


def _run(name, body, needs_engine=True):
    """Run a command body(doc, settings) with the command-line conventions."""
    import Rhino
    R = Rhino.Commands.Result
    try:
        doc = _doc()
        if doc is None:
            ui.message("%s: no document is open" % name)
            return R.Failure
        settings = Settings.load(doc)
        if settings.problem and needs_engine:
            ui.message("%s: %s" % (name, settings.problem))
            return R.Failure
        if needs_engine:
            errors = modules(settings.engine_path)[3]   # first: the rest imports it
            user_mistakes = (errors.TrihydroError, SettingsError)
        else:
            user_mistakes = (SettingsError,)
        try:
            body(doc, settings)
        except user_mistakes as exc:
            ui.message("%s: %s" % (name, exc))
            return R.Failure
        doc.Views.Redraw()
        return R.Success
    except ui.Cancelled:
        return R.Cancel
    except EngineNotFound as exc:
        ui.message("%s: %s" % (name, exc))
        return R.Failure


def parse_numbers(text, what="value"):
    """'1.5' -> [1.5]; '1,2,3' -> [1, 2, 3]; 'START:STOP:STEP' -> inclusive range."""
    from .rhinodoc import TrihydroError
    text = str(text).strip()
    try:
        if ":" in text:
            start, stop, step = (float(x) for x in text.split(":"))
            if step == 0 or (stop - start) * step < 0:
                raise TrihydroError("%s %r: STEP must be non-zero and go from START to STOP"
                                    % (what, text))
            n = int(math.floor((stop - start) / step + 1e-9)) + 1
            vals = [start + i * step for i in range(n)]
            if abs(vals[-1] - stop) > 1e-9 * max(1.0, abs(stop)):
                vals.append(stop)
            return [round(v, 12) for v in vals]
        vals = [float(x) for x in text.replace(";", ",").split(",") if x.strip()]
    except ValueError:
        raise TrihydroError("%s %r: expected a number, a comma list or START:STOP:STEP"
                            % (what, text))
    if not vals:
        raise TrihydroError("%s: give at least one number" % what)
    return vals


def _vector(text, what):
    from .rhinodoc import TrihydroError
    try:
        v = [float(x) for x in str(text).replace(";", ",").split(",")]
    except ValueError:
        v = []
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise TrihydroError("%s %r: expected three numbers x,y,z" % (what, text))
    return v


def _body(doc, settings, prompt="Select hull objects (Enter: all objects by their role)"):
    from . import model
    picked = ui.pick_objects(prompt)
    items, notes = model.body_items(doc, picked)
    pay, more = model.payload(doc, items, settings)
    for n in notes + more:
        ui.message("TriHydro: note: %s" % n)
    return pay


def _engine(settings):
    from .engine import transport
    return transport(settings)


def _ask_load(doc, units):
    """{"mass", "cog"} (t, m) from the prompts; Enter keeps the document's light ship."""
    from .rhinodoc import TrihydroError, document_meta
    draw = modules()[0]
    meta = document_meta(doc)
    mass0 = meta.get("trihydro.lightship.mass")
    cog0 = meta.get("trihydro.lightship.cog")
    mass0 = mass0 if isinstance(mass0, float) else None
    cog0 = cog0 if isinstance(cog0, list) and len(cog0) == 3 else None
    if mass0 is None:
        mass = ui.get_number("Mass (t)", None)
    else:
        mass = ui.get_number("Mass (t)", mass0)
    if not (mass > 0 and math.isfinite(mass)):
        raise TrihydroError("the mass must be positive (got %g t)" % mass)
    dflt = ",".join(draw.fmt(units.length(c), digits=8) for c in cog0) if cog0 else ""
    text = ui.get_text("Centre of gravity x,y,z (%s)" % units.unit, dflt)
    if not text:
        raise TrihydroError("give the centre of gravity x,y,z (%s), or put the light ship "
                            "in the document user text (trihydro.lightship.cog, m)" % units.unit)
    cog = [c * units.metres_per_unit for c in _vector(text, "centre of gravity")]
    return {"mass": mass, "cog": cog}


def _drawing(doc):
    from .rhinodoc import RhinoDocDocument
    return RhinoDocDocument(doc)


# ---------------------------------------------------------------------------------------
# The commands

def hydrostatics():
    return _run("TriHydroHydrostatics", _hydrostatics)


def _hydrostatics(doc, settings):
    from .rhinodoc import document_units
    draw = modules()[0]
    units = document_units(doc)
    pay = _body(doc, settings)
    text = ui.get_text("Drafts in %s (START:STOP:STEP or a list; Enter: automatic)"
                       % units.unit, "auto")
    drafts = ("auto" if text.lower() == "auto" else
              [d * units.metres_per_unit for d in parse_numbers(text, "drafts")])
    res = _engine(settings).run({"command": "hydrostatics", "drafts": drafts,
                                 "rho": settings.rho}, payload=pay)
    out = draw.draw_hydrostatics(_drawing(doc), res)
    rows = res["rows"]
    multi = [r for r in rows if len(r.get("hulls") or ()) > 1]
    if multi:
        # The overall coefficients of several hulls describe none: say each one's own.
        r = multi[len(multi) // 2]
        ui.message("TriHydro: note: at T = %s %s, %d hulls in the water: Cb per hull %s; the "
                   "criteria use the Cb of %s; %s" % (
                       draw.fmt(units.length(r["draft"]), digits=4), units.unit,
                       len(r["hulls"]), ", ".join("%s %s" % (h["name"], draw.fmt(
                           h["cb"], digits=4)) for h in r["hulls"]), r["cb_criteria_from"],
                       "; ".join(r["coefficient_notes"])))
    ui.message("TriHydroHydrostatics: %d drafts, %s to %s %s; %d waterlines drawn on "
               "TriHydro::Hydrostatics" % (len(rows), draw.fmt(units.length(rows[0]["draft"])),
                                           draw.fmt(units.length(rows[-1]["draft"])),
                                           units.unit, out["waterlines"]))
    return res


def equilibrium():
    return _run("TriHydroEquilibrium", _equilibrium)


def _equilibrium(doc, settings):
    from .rhinodoc import document_units
    draw = modules()[0]
    units = document_units(doc)
    pay = _body(doc, settings)
    load = _ask_load(doc, units)
    res = _engine(settings).run(dict(load, command="equilibrium", rho=settings.rho),
                                payload=pay)
    draw.draw_equilibrium(_drawing(doc), res)
    ui.message("TriHydroEquilibrium: T = %s %s, heel %s deg, trim %s deg, GM_T = %s %s%s"
               % (draw.fmt(units.length(res["draft"]), digits=5), units.unit,
                  draw.fmt(res["heel"], 0.001), draw.fmt(res["trim"], 0.001),
                  draw.fmt(units.length(res["gmt"]), digits=4), units.unit,
                  "" if res.get("stable", True) else " (unstable)"))
    return res


def gz():
    return _run("TriHydroGZ", _gz)


def _document_file(doc, text):
    """A file typed at a prompt: as typed, or beside the document when it is a relative
    name found there."""
    import os
    here = getattr(doc, "Path", None) or ""
    if text and not os.path.isabs(text) and here:
        near = os.path.join(os.path.dirname(here), text)
        if os.path.exists(near):
            return near
    return text


def _ask_condition(doc, units, key):
    """The GZ request's load: a loading-condition file (its tanks and their free
    surfaces), or else a mass and centre of gravity (Enter keeps the light ship); the
    answer is kept in the document text ``key``."""
    from .rhinodoc import TrihydroError
    last = doc.Strings.GetValue(key) or ""
    text = ui.get_text("Loading condition file (.toml/.json, with tanks; Enter: a mass and "
                       "centre of gravity)", last)
    if text and text.lower() not in ("none", "-"):
        if not text.lower().endswith((".toml", ".json")):
            raise TrihydroError("give a loading-condition file (.toml or .json; see "
                                "docs/tanks.md), or press Enter for a mass and centre of "
                                "gravity")
        doc.Strings.SetString(key, text)
        return {"loading_file": _document_file(doc, text)}
    doc.Strings.SetString(key, "")
    return _ask_load(doc, units)


def _ask_weather(doc, key):
    """The weather criterion's input: "model" (the condition and the model's own windage,
    the hull above water and the windage components), a weather file (.toml/.json, its
    values override), or "none"; kept in the document text ``key``."""
    from .rhinodoc import TrihydroError
    last = doc.Strings.GetValue(key) or "model"
    text = ui.get_text("Weather criterion: model (its own windage), a weather file "
                       "(.toml/.json), or none", last)
    low = text.lower()
    if low not in ("model", "none") and not low.endswith((".toml", ".json")):
        raise TrihydroError("the weather input is model, none or a .toml/.json weather file "
                            "(got %r)" % text)
    doc.Strings.SetString(key, text)
    return low if low in ("model", "none") else _document_file(doc, text)


def criteria_lines(res, units=None):
    """The command-line lines of a GZ result's criteria: one per check, then the weather
    criterion's inputs and where they came from."""
    draw = modules()[0]
    out = []
    verdict = {True: "pass", False: "FAIL", None: "n/a"}
    for r in res.get("criteria") or []:
        out.append("  %-4s %s: %s %s %s %s" % (
            verdict[r.get("passed")], r["id"], draw.fmt(r.get("actual"), digits=4),
            r.get("compare") or "", draw.fmt(r.get("required"), digits=4), r.get("unit") or ""))
    w = res.get("weather")
    if w:
        src = w.get("inputs", {})
        out.append("  weather: A = %s m2 (%s), Z = %s m (%s), lw1 = %s m, phi0 = %s deg, "
                   "phi1 = %s deg, a = %s, b = %s m.rad" % (
                       draw.fmt(w.get("windage_area"), digits=5),
                       src.get("area", {}).get("source", "-"),
                       draw.fmt(w.get("lever_z"), digits=4),
                       src.get("lever", {}).get("source", "-"),
                       draw.fmt(w.get("lw1"), digits=4), draw.fmt(w.get("phi0"), digits=4),
                       draw.fmt(w.get("phi1"), digits=4), draw.fmt(w.get("area_a"), digits=4),
                       draw.fmt(w.get("area_b"), digits=4)))
    if res.get("criteria_error"):
        out.append("  criteria not evaluated: %s" % res["criteria_error"])
    return out


def _gz(doc, settings):
    from .rhinodoc import document_units
    draw = modules()[0]
    units = document_units(doc)
    pay = _body(doc, settings)
    load = _ask_condition(doc, units, "trihydro.gz.loading")
    text = ui.get_text("Heels in deg (START:STOP:STEP or a list; Enter: 0 to 90)", "auto")
    req: Dict[str, Any] = dict(load, command="gz", rho=settings.rho)
    if text.lower() != "auto":
        req["heels"] = parse_numbers(text, "heels")
    req["weather"] = _ask_weather(doc, "trihydro.gz.weather")
    from .model import downflooding
    flood = downflooding(doc)
    if flood:
        req["downflooding"] = flood
    env = _engine(settings).envelope(req, payload=pay)
    res = modules()[1].unwrap(env)
    for n in env.get("notes") or []:
        if "weather" in n or "other side" in n:
            ui.message("TriHydro: note: %s" % n)
    draw.draw_gz(_drawing(doc), res)
    s = res["summary"]
    verdict = {True: "all criteria pass", False: "a criterion fails"}.get(
        res.get("passed"), "not all criteria could be evaluated")
    flood = ("; theta_f = %s deg (%s)" % (draw.fmt(s["theta_f"], digits=4),
                                          s.get("theta_f_point"))
             if s.get("theta_f") is not None else "")
    listed = ("; list %s deg" % draw.fmt(s["list_angle"], digits=4)
              if s.get("list_side") else "")
    for ln in criteria_lines(res, units):
        ui.message(ln)
    ui.message("TriHydroGZ: GZmax = %s %s at %s deg%s%s; %s" % (
        draw.fmt(units.length(s.get("gz_max")), digits=4), units.unit,
        draw.fmt(s.get("theta_max"), digits=4), flood, listed, verdict))
    return res


def tanks():
    return _run("TriHydroTanks", _tanks)


def _tanks(doc, settings):
    from .rhinodoc import document_meta, document_units
    draw = modules()[0]
    units = document_units(doc)
    pay = _body(doc, settings)
    last = doc.Strings.GetValue("trihydro.loading.conditions") or ""
    text = ui.get_text("Loading condition: a .toml/.json file, or fills NAME=FILL,... "
                       "(fractions 0..1)", last)
    req = {"command": "tanks", "rho": settings.rho}
    if text.lower().endswith((".toml", ".json")):
        req["loading_file"] = text
    else:
        fills = {}
        for part in [p for p in text.split(",") if p.strip()]:
            name, _, value = part.partition("=")
            fills[name.strip()] = {"fill": parse_numbers(value, "fill of %s" % name.strip())[0]}
        if not fills:
            from .rhinodoc import TrihydroError
            raise TrihydroError("give a loading file, or the tank fills as NAME=FILL,...")
        loading = {"tanks": fills}
        meta = document_meta(doc)
        if "trihydro.lightship.mass" not in meta:
            ls = _ask_load(doc, units)
            loading["lightship"] = ls
        req["loading"] = loading
    res = _engine(settings).run(req, payload=pay)
    doc.Strings.SetString("trihydro.loading.conditions", text)
    ddoc = _drawing(doc)
    n = draw.draw_free_surfaces(ddoc, res)
    draw.draw_equilibrium(ddoc, res["equilibrium"])
    s = res["loading"]
    ui.message("TriHydroTanks: %d free surfaces; total %s t, FSM %s t.%s, GG_v = %s %s"
               % (n, draw.fmt(s["mass"], digits=6), draw.fmt(units.length(s["fsm"]), digits=4),
                  units.unit, draw.fmt(units.length(s["ggv"]), digits=4), units.unit))
    return res


def damage():
    return _run("TriHydroDamage", _damage)


def _damage(doc, settings):
    """Damage cases from a cases file: each case's damaged waterplane and flooded spaces,
    on TriHydro::Damage::<case> layers."""
    from .rhinodoc import TrihydroError, document_units
    draw = modules()[0]
    units = document_units(doc)
    pay = _body(doc, settings, "Select hull objects (Enter: all objects by their role; "
                               "compartments and tanks are taken by role)")
    last = doc.Strings.GetValue("trihydro.damage.cases") or ""
    cases = ui.get_text("Damage cases file (.toml or .json)", last)
    if not cases.lower().endswith((".toml", ".json")):
        raise TrihydroError("give a damage cases file (.toml or .json; see docs/damage.md)")
    last = doc.Strings.GetValue("trihydro.damage.loading") or ""
    loading = ui.get_text("Loading condition file (Enter: the document's light ship)", last)
    last = doc.Strings.GetValue("trihydro.damage.criteria") or "marpol"
    crit = ui.get_text("Residual criteria (marpol, ibc, igc, icll, solas90, a file, or none)",
                       last)
    req = {"command": "damage", "cases_file": cases, "rho": settings.rho}
    if loading:
        req["loading_file"] = loading
    if crit and crit.lower() != "none":
        req["criteria"] = crit
    from .model import downflooding
    flood = downflooding(doc)
    if flood:
        req["openings"] = flood
    res = _engine(settings).run(req, payload=pay)
    doc.Strings.SetString("trihydro.damage.cases", cases)
    doc.Strings.SetString("trihydro.damage.loading", loading or "")
    doc.Strings.SetString("trihydro.damage.criteria", crit or "none")
    draw.draw_damage(_drawing(doc), res)
    for c in res["cases"]:
        eq = c.get("equilibrium") or {}
        verdict = {True: "pass", False: "FAIL"}.get(c.get("passed"), "-")
        if eq:
            ui.message("TriHydroDamage: %s: %s, T = %s %s, heel %s deg, trim %s deg, GM = %s %s,"
                       " %s" % (c["name"], c["status"],
                                draw.fmt(units.length(eq.get("draft")), digits=5), units.unit,
                                draw.fmt(eq["heel"], 0.001), draw.fmt(eq["trim"], 0.001),
                                draw.fmt(units.length(c.get("gm")), digits=4), units.unit,
                                verdict))
        else:
            ui.message("TriHydroDamage: %s: %s" % (c["name"], c["status"]))
    return res


def report():
    return _run("TriHydroReport", _report)


def report_argv(payload_path, files, output, rho):
    """The engine's ``trihydro report`` arguments for the document's conditions."""
    argv = ["report", payload_path]
    for f in files:
        argv += ["--loading", f]
    return argv + ["-o", output, "--rho", repr(float(rho))]


def _report(doc, settings):
    """The booklet of the document's loading conditions (document text
    ``trihydro.loading.conditions``: files separated by ';'), written by the engine's
    ``trihydro report``: in this Python when the engine runs here, else in the
    configured one."""
    import json
    import os
    import sys
    import tempfile
    from .engine import light
    from .rhinodoc import TrihydroError
    pay = _body(doc, settings)
    last = doc.Strings.GetValue("trihydro.loading.conditions") or ""
    text = ui.get_text("Loading conditions: .toml/.json files separated by ';'", last)
    files = [p.strip() for p in text.split(";") if p.strip()]
    bad = [f for f in files if not f.lower().endswith((".toml", ".json"))]
    if not files or bad:
        raise TrihydroError("give the loading-condition files (.toml or .json) separated by "
                            "';'%s" % (" (not one: %s)" % ", ".join(bad) if bad else ""))
    missing = [f for f in files if not os.path.exists(f)]
    if missing:
        raise TrihydroError("no such loading file: %s" % ", ".join(missing))
    here = doc.Path if getattr(doc, "Path", None) else ""
    default = (os.path.splitext(here)[0] + "_booklet.html") if here else "booklet.html"
    out = ui.get_text("Booklet file (.html, .pdf or .xlsx)", default)
    if not out.lower().endswith((".html", ".htm", ".pdf", ".xlsx")):
        raise TrihydroError("the booklet is written as .html, .pdf or .xlsx (got %s)" % out)
    with tempfile.TemporaryDirectory(prefix="trihydro-report-") as tmp:
        payload_path = os.path.join(tmp, "model.json")
        with open(payload_path, "w") as f:
            json.dump(pay, f)
        argv = report_argv(payload_path, files, out, settings.rho)
        if not light():
            from trihydro.cli.main import main
            rc = main(argv)
        else:
            # The transport's own guard: a bad Python or a slow booklet is one message.
            from trihydro.service.transport import run_engine
            python = settings.python or sys.executable
            proc = run_engine([python, "-m", "trihydro.cli"] + argv, settings.timeout)
            rc = proc.returncode
            for ln in proc.stderr.splitlines()[-5:]:
                ui.message(ln)
    if rc != 0:
        raise TrihydroError("the booklet was not written (the engine's exit status %d)" % rc)
    doc.Strings.SetString("trihydro.loading.conditions", text)
    ui.message("TriHydroReport: wrote %s (%d condition(s))" % (out, len(files)))
    return out


def settings_command():
    # Needs no engine: it is how the plugin is pointed at one.
    return _run("TriHydroSettings", _settings, needs_engine=False)


TRANSPORTS = ("auto", "in-process", "subprocess")


def _settings(doc, settings):
    rho = ui.get_number("Water density (t/m3)", float(settings.rho))
    if not (0.5 < rho < 2.0):
        raise SettingsError("a water density of %g t/m3 is not plausible (sea water 1.025, "
                            "fresh water 1.000)" % rho)
    res = ui.get_text("NURBS resolution (coarse, medium, default, fine; U,V per span; "
                      "tol=2mm)", settings.resolution)
    mode = ui.get_text("Transport (auto, in-process, subprocess)", settings.transport).lower()
    if mode not in TRANSPORTS:
        raise SettingsError("unknown transport %r (use auto, in-process or subprocess)" % mode)
    python = ui.get_text("Python for the subprocess engine (Enter: keep)", settings.python)
    if python and not shutil.which(python):
        # Else every command later ends in the operating system's refusal to run it.
        raise SettingsError("the Python %r is not a program that can be run (%s): give the "
                            "path of the python executable of an environment with trihydro"
                            % (python, "a folder" if os.path.isdir(python) else
                               "not executable" if os.path.exists(python) else "not found"))
    path = ui.get_text("Folder holding the trihydro package, if Rhino's Python has none "
                       "(Enter: keep)", settings.engine_path)
    settings.rho, settings.resolution, settings.transport = rho, res, mode
    settings.python, settings.engine_path = python, path
    saved = settings.save(doc)
    ui.message("TriHydroSettings: density %g t/m3, resolution %s (document); transport %s%s "
               "(%s)" % (rho, res, mode, ", Python %s" % python if python else "", saved))
    return settings
