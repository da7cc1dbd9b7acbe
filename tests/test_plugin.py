"""The Rhino plugin, headless: its commands on a stand-in RhinoDoc, and the transports.

The commands run on Linux against ``tests/stubs/rhinohost`` (a fake ``Rhino`` whose
geometry is rhino3dm's, with RhinoCommon-spelled Breps from ``tests/fake_rhinocommon``),
with scripted answers to the prompts. What they draw into the document must be what
``trihydro draw`` writes into a .3dm for the same model: the drawing code is shared.
The two transports, in-process and subprocess, must give the very same numbers.
"""
import ast
import json
import os
import re
import subprocess
import sys
from collections import Counter

import pytest

from stubs import rhino_host
from stubs.docs3dm import ROOT, box_model, read_objects, sample, shoelace
from trihydro.rhino import canvas, draw
from trihydro.service import transport
from trihydro.cli.main import main

PLUGIN = os.path.join(ROOT, "plugin")
COMMANDS = ("TriHydroHydrostatics", "TriHydroEquilibrium", "TriHydroGZ", "TriHydroTanks",
            "TriHydroDamage", "TriHydroReport", "TriHydroSettings")
ENV = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "engine"))


@pytest.fixture(autouse=True)
def _user_settings(tmp_path, monkeypatch):
    monkeypatch.setenv("TRIHYDRO_RHINO_SETTINGS", str(tmp_path / "rhino.json"))


def run_command(Rhino, name, picks=(), answers=()):
    """Run a command script as the published command does, with scripted picks and
    answers: the globals the Script Editor sets, the result read back from
    ``__rhino_command_result__``."""
    import Rhino.Input as inp
    import Rhino.Input.Custom as custom
    custom.PICKS[:] = list(picks)
    inp.ANSWERS[:] = list(answers)
    inp.PROMPTS[:] = []
    path = os.path.join(PLUGIN, "commands", name + ".py")
    ns = {"__file__": path, "__name__": "__main__", "__rhino_command__": object(),
          "__rhino_doc__": Rhino.RhinoDoc.ActiveDoc, "__rhino_runmode__": "Interactive",
          "__is_interactive__": True}
    exec(compile(open(path, encoding="utf-8").read(), path, "exec"), ns)
    result = ns["__rhino_command_result__"]
    assert not inp.ANSWERS, "unused answers %r (prompts %r)" % (inp.ANSWERS, inp.PROMPTS)
    return result


def doc_objects(doc):
    """The live objects of a stand-in RhinoDoc, as tests.stubs.docs3dm.read_objects gives."""
    out = []
    for o in doc.Objects:
        a = o.Attributes
        g = o.Geometry
        if o.kind == "point" and hasattr(g, "Location"):        # a model's own point
            g = (g.Location.X, g.Location.Y, g.Location.Z)
        pts = (g if o.kind == "polyline" else [g] if o.kind == "point" else
               [g["point"]] if o.kind == "text" else [])
        col = tuple(a.ObjectColor) if a.ObjectColor is not None else None
        out.append({"layer": doc.Layers[a.LayerIndex].FullPath, "kind": o.kind,
                    "points": [tuple(p) for p in pts], "user_text": dict(a._strings),
                    "name": a.Name, "text": g["text"] if o.kind == "text" else None,
                    "color": col})
    return out


def drawn(objs):
    return [o for o in objs if o["layer"].startswith("TriHydro")]


# ---------------------------------------------------------------------------------------
# The commands against trihydro draw

@pytest.fixture(scope="module")
def trimaran_both(tmp_path_factory):
    """The hydrostatics, equilibrium and GZ commands on the trimaran, and trihydro draw."""
    d = tmp_path_factory.mktemp("plugin")
    os.environ["TRIHYDRO_RHINO_SETTINGS"] = str(d / "rhino.json")
    try:
        out = d / "OUT.3dm"
        assert main(["draw", sample("trimaran"), "--hydrostatics", "1:4:0.5", "--equilibrium",
                     "--gz", "0:60:5", "-o", str(out)]) == 0
        with rhino_host() as Rhino:
            doc = Rhino.RhinoDoc.from_3dm(sample("trimaran"))
            import scriptcontext
            scriptcontext.doc = doc
            results = [run_command(Rhino, "TriHydroHydrostatics", [[]], ["1:4:0.5"]),
                       run_command(Rhino, "TriHydroEquilibrium", [[]], [None, None]),
                       run_command(Rhino, "TriHydroGZ", [[]],
                                   [None, None, None, "0:60:5", None])]
            lines = list(Rhino.RhinoApp.lines)
            objs = doc_objects(doc)
    finally:
        del os.environ["TRIHYDRO_RHINO_SETTINGS"]
    return {"results": results, "doc": objs, "file": read_objects(str(out))[0],
            "lines": lines}


def _key(o):
    return (o["layer"], o["kind"], o["user_text"].get("trihydro.kind"),
            o["user_text"].get("trihydro.quantity"), o["text"] if o["kind"] == "text" else None)


@pytest.mark.slow
def test_commands_succeed_and_report(trimaran_both):
    assert trimaran_both["results"] == ["Success"] * 3
    text = "\n".join(trimaran_both["lines"])
    assert "TriHydroHydrostatics: 7 drafts, 1 to 4 m" in text
    # The trimaran's three hulls: each one's own Cb, and which the criteria use.
    assert '3 hulls in the water: Cb per hull Main hull 0.' in text
    assert 'the criteria use the Cb of hull "Main hull"' in text
    assert "TriHydroEquilibrium: T = " in text and "TriHydroGZ: GZmax = " in text


@pytest.mark.slow
def test_commands_draw_what_trihydro_draw_writes(trimaran_both):
    """Same layers, same objects, same points and user text as the headless twin."""
    a = sorted(drawn(trimaran_both["doc"]), key=_key)
    b = sorted(drawn(trimaran_both["file"]), key=_key)
    assert Counter(o["layer"] for o in a) == Counter(o["layer"] for o in b)
    assert [_key(o) for o in a] == [_key(o) for o in b]
    for x, y in zip(a, b):
        if x["kind"] == "text":
            continue            # RhinoDoc text is justified, text dots are moved instead
        assert len(x["points"]) == len(y["points"])
        for p, q in zip(x["points"], y["points"]):
            assert p == pytest.approx(q, rel=1e-9, abs=1e-9)
        assert set(x["user_text"]) == set(y["user_text"])
        for k, v in x["user_text"].items():
            w = y["user_text"][k]
            try:
                assert [float(t) for t in v.split(",")] == pytest.approx(
                    [float(t) for t in w.split(",")], rel=1e-9, abs=1e-9), k
            except ValueError:
                assert v == w, k
        if x["color"] is not None:
            assert tuple(x["color"]) == tuple(y["color"])


@pytest.mark.slow
def test_rhinodoc_text_is_real_annotation_text(trimaran_both):
    texts = [o for o in trimaran_both["doc"] if o["kind"] == "text"]
    assert texts and all(o["layer"].startswith("TriHydro") for o in texts)


def _fresh_doc(Rhino, path):
    import scriptcontext
    doc = Rhino.RhinoDoc.from_3dm(path)
    scriptcontext.doc = doc
    return doc


@pytest.fixture(scope="module")
def box(tmp_path_factory):
    d = tmp_path_factory.mktemp("pbox")
    return {"m": box_model(str(d / "m.3dm")), "mm": box_model(str(d / "mm.3dm"),
                                                             units="Millimeters"),
            "noship": box_model(str(d / "n.3dm"), ship=False, tank=False)}


def test_rerunning_a_command_replaces_its_drawing(box):
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["m"])
        assert run_command(Rhino, "TriHydroHydrostatics", [[]], ["1,2,3"]) == "Success"
        first = Counter(o["layer"] for o in drawn(doc_objects(doc)))
        assert run_command(Rhino, "TriHydroHydrostatics", [[]], ["1,2,3"]) == "Success"
        assert Counter(o["layer"] for o in drawn(doc_objects(doc))) == first
        # Another command's drawing stays.
        assert run_command(Rhino, "TriHydroEquilibrium", [[]], [None, None]) == "Success"
        after = Counter(o["layer"] for o in drawn(doc_objects(doc)))
        assert all(after[k] == n for k, n in first.items())
        assert after["TriHydro::Equilibrium::Centres"] > 0


def test_millimetre_document_in_and_out(box):
    """Typed values in mm go in as metres; the drawing comes back in mm."""
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["mm"])
        assert run_command(Rhino, "TriHydroHydrostatics", [[]], ["1000:3000:1000"]) == "Success"
        lines = [o for o in doc_objects(doc) if o["layer"] == "TriHydro::Hydrostatics::Waterlines"]
        assert sorted(float(o["user_text"]["trihydro.draft"]) for o in lines) == [1000.0, 2000.0,
                                                                               3000.0]
        for o in lines:
            t = float(o["user_text"]["trihydro.draft"])
            assert all(abs(p[2] - t) < 1e-6 for p in o["points"])
            assert shoelace(o["points"]) == pytest.approx(400e6, rel=1e-12)   # 40 m × 10 m
        # A centre of gravity typed in mm: the box floats level at T = m / (ρ L B).
        assert run_command(Rhino, "TriHydroEquilibrium", [[]], [820.0, "20000,0,2500"]) == \
            "Success"
        wp = [o for o in doc_objects(doc) if o["layer"] == "TriHydro::Equilibrium::Waterplane"
              and o["kind"] == "polyline"][0]
        assert float(wp["user_text"]["trihydro.draft"]) == pytest.approx(
            1000 * 820 / (1.025 * 400), rel=1e-9)
        assert "mm" in "\n".join(Rhino.RhinoApp.lines)


def test_picked_objects_are_the_hulls(box, tmp_path):
    """Picking only the tank's box makes it the hull (as the user asked)."""
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["m"])
        tank = [o for o in doc.Objects if o.Attributes.Name == "WB1"][0]
        tank.Attributes._strings["trihydro.role"] = "hull"
        assert run_command(Rhino, "TriHydroHydrostatics", [[tank]], ["1"]) == "Success"
        wl = [o for o in doc_objects(doc) if o["layer"] == "TriHydro::Hydrostatics::Waterlines"]
        assert len(wl) == 1 and shoelace(wl[0]["points"]) == pytest.approx(36.0)   # 6 × 6 m


def test_gz_command_finds_downflooding_points_in_the_document(tmp_path):
    path = box_model(str(tmp_path / "f.3dm"), flood=[("vent", (20.0, -4.5, 5.0))])
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, path)
        assert run_command(Rhino, "TriHydroGZ", [[]],
                           [None, None, None, "0:60:2", None]) == "Success"
        assert "theta_f = " in Rhino.RhinoApp.lines[-1] and "(vent)" in Rhino.RhinoApp.lines[-1]
        marks = [o for o in doc_objects(doc) if o["user_text"].get("trihydro.quantity") ==
                 "theta_f" and o["kind"] == "polyline"]
        assert len(marks) == 1
    out = tmp_path / "o.3dm"
    assert main(["draw", path, "--gz", "0:60:2", "-o", str(out)]) == 0
    mark = [o for o in read_objects(str(out))[0]
            if o["user_text"].get("trihydro.quantity") == "theta_f" and o["kind"] == "polyline"]
    assert mark[0]["user_text"]["trihydro.heel"] == marks[0]["user_text"]["trihydro.heel"]


def test_gz_command_runs_a_loading_condition_with_tanks_and_the_weather(tmp_path):
    """A listed condition with a half-full tank, from a loading file, and the weather
    criterion from the model's own windage: every criterion evaluated, the same numbers
    as ``trihydro criteria --loading --weather`` on the same file."""
    path = box_model(str(tmp_path / "w.3dm"),
                     windage=[("house", (10.0, -3.0, 6.0), (20.0, 3.0, 9.0))])
    cond = tmp_path / "cond.toml"
    cond.write_text('[lightship]\nmass = 1000.0\ncog = [20.0, -0.3, 3.0]\n'
                    '[tanks.WB1]\nfill = 0.5\nfluid = "sea water"\n')
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, path)
        assert run_command(Rhino, "TriHydroGZ", [[]], [str(cond), "0:60:2", None]) == \
            "Success"
        lines = list(Rhino.RhinoApp.lines)
        assert doc.Strings.GetValue("trihydro.gz.loading") == str(cond)
        assert doc.Strings.GetValue("trihydro.gz.weather") == "model"
        # The answers are kept: Enter takes them again.
        assert run_command(Rhino, "TriHydroGZ", [[]], [None, "0:60:2", None]) == "Success"
        again = list(Rhino.RhinoApp.lines)[len(lines):]
    text = "\n".join(lines)
    assert "all criteria pass" in lines[-1] or "a criterion fails" in lines[-1], lines[-1]
    assert "list " in lines[-1]
    assert " n/a " not in text and "not all criteria" not in text
    assert again[-1] == lines[-1]
    weather = [ln for ln in lines if ln.strip().startswith("weather: ")][0]
    assert "(model)" in weather
    import io
    import contextlib
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        assert main(["criteria", path, "--loading", str(cond), "--weather", "--heel",
                     "0:60:2", "--format", "json"]) == 0
    w = json.loads(out.getvalue())["weather"]
    for key, label in (("windage_area", "A"), ("lever_z", "Z"), ("lw1", "lw1"),
                       ("phi0", "phi0"), ("area_a", "a"), ("area_b", "b")):
        m = re.search(r"\b%s = ([-0-9.e+]+)" % re.escape(label), weather)
        assert m, (label, weather)
        assert float(m.group(1)) == pytest.approx(w[key], rel=1e-3), key
    # A weather file with its own area and lever: its values, said so.
    wf = tmp_path / "w.toml"
    wf.write_text("[wind]\narea = 250.0\nlever = 5.0\n")
    with rhino_host() as Rhino:
        _fresh_doc(Rhino, path)
        assert run_command(Rhino, "TriHydroGZ", [[]], [str(cond), "0:60:2", str(wf)]) == \
            "Success"
        weather = [ln for ln in Rhino.RhinoApp.lines if ln.strip().startswith("weather: ")]
    assert "A = 250 m2 (file w.toml)" in weather[-1] and "Z = 5 m (file w.toml)" in weather[-1]


def test_tanks_command_draws_free_surfaces(box):
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["m"])
        assert run_command(Rhino, "TriHydroTanks", [[]], ["WB1=0.5"]) == "Success"
        objs = doc_objects(doc)
        fs = [o for o in objs if o["layer"] == "TriHydro::Tanks::FreeSurfaces"]
        assert len(fs) == 1
        assert shoelace(fs[0]["points"]) == pytest.approx(36.0, rel=1e-9)
        assert float(fs[0]["user_text"]["trihydro.fill"]) == pytest.approx(0.5)
        assert any(o["layer"] == "TriHydro::Equilibrium::Waterplane" for o in objs)
        assert doc.Strings.GetValue("trihydro.loading.conditions") == "WB1=0.5"
        assert "free surfaces" in Rhino.RhinoApp.lines[-1]


def test_settings_command_keeps_density_per_document_and_transport_per_user(box, tmp_path):
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["m"])
        assert run_command(Rhino, "TriHydroSettings", [],
                           [1.0, "coarse", "in-process", None, None]) == "Success"
        assert doc.Strings.GetValue("trihydro.rho") == "1.0"
        assert doc.Strings.GetValue("trihydro.resolution") == "coarse"
        saved = json.load(open(os.environ["TRIHYDRO_RHINO_SETTINGS"]))
        assert saved["transport"] == "in-process"
        # The next command uses fresh water: the box floats deeper.
        assert run_command(Rhino, "TriHydroEquilibrium", [[]], [None, None]) == "Success"
        wp = [o for o in doc_objects(doc) if o["layer"] == "TriHydro::Equilibrium::Waterplane"
              and o["kind"] == "polyline"][0]
        assert float(wp["user_text"]["trihydro.draft"]) == pytest.approx(1000 / 400.0)
        # A bad answer is a message, not a traceback, and changes nothing.
        assert run_command(Rhino, "TriHydroSettings", [], [1.0, None, "carrier pigeon"]) == \
            "Failure"
        assert "unknown transport" in Rhino.RhinoApp.lines[-1]
        assert json.load(open(os.environ["TRIHYDRO_RHINO_SETTINGS"]))["transport"] == \
            "in-process"


@pytest.mark.parametrize("text, hint", [("abc", ""), ("1025", "; 1025 looks like kg/m3")])
def test_a_bad_document_density_stops_the_commands_as_headless(box, text, hint):
    # The headless engine refuses the document's trihydro.rho = abc; the plugin had
    # skipped it and used sea water.
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["m"])
        doc.Strings.SetString("trihydro.rho", text)
        assert run_command(Rhino, "TriHydroEquilibrium") == "Failure"
        assert Rhino.RhinoApp.lines[-1] == (
            "TriHydroEquilibrium: the document user text trihydro.rho = %r is not a water "
            "density in t/m3 (sea water 1.025, fresh water 1.000%s): set it with "
            "TriHydroSettings" % (text, hint))
        # TriHydroSettings mends it.
        assert run_command(Rhino, "TriHydroSettings", [],
                           [1.025, None, None, None, None]) == "Success"
        assert doc.Strings.GetValue("trihydro.rho") == "1.025"
        assert run_command(Rhino, "TriHydroEquilibrium", [[]], [None, None]) == "Success"


def test_settings_point_the_plugin_at_an_engine_it_cannot_find(box, tmp_path):
    """Without trihydro importable, the commands say how to fix it, and the settings
    command (which needs no engine) takes the engine's folder."""
    import builtins
    real_import = builtins.__import__

    def no_trihydro(name, *a, **kw):
        if name == "trihydro" or name.startswith("trihydro."):
            raise ImportError("No module named %r" % name)
        return real_import(name, *a, **kw)

    saved = {k: v for k, v in sys.modules.items() if k == "trihydro" or
             k.startswith("trihydro.")}
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["m"])
        for k in saved:
            del sys.modules[k]
        try:
            with pytest.MonkeyPatch.context() as mp:
                mp.setattr(builtins, "__import__", no_trihydro)
                mp.setattr("importlib.util.find_spec", lambda name, *a: None)
                assert run_command(Rhino, "TriHydroHydrostatics") == "Failure"
                assert "trihydro is not installed" in Rhino.RhinoApp.lines[-1]
                assert run_command(Rhino, "TriHydroSettings", [],
                                   [None, None, None, None, "/opt/trihydro/engine"]) == \
                    "Success"
        finally:
            sys.modules.update(saved)
        assert json.load(open(os.environ["TRIHYDRO_RHINO_SETTINGS"]))["engine_path"] == \
            "/opt/trihydro/engine"


def test_an_engine_python_that_cannot_be_run_is_one_message(box, tmp_path, monkeypatch):
    """A folder or a file that is not executable as the engine's Python (finding G11):
    TriHydroSettings refuses it; one already stored fails each command with one line
    (also TriHydroReport's own run of the engine), never an OSError traceback."""
    folder = tmp_path / "venv"
    folder.mkdir()
    notexec = tmp_path / "python.txt"
    notexec.write_text("not a program")
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["m"])
        for bad, why in ((folder, "a folder"), (notexec, "not executable")):
            assert run_command(Rhino, "TriHydroSettings", [],
                               [None, None, "subprocess", str(bad)]) == "Failure"
            assert Rhino.RhinoApp.lines[-1] == (
                "TriHydroSettings: the Python %r is not a program that can be run (%s): give "
                "the path of the python executable of an environment with trihydro"
                % (str(bad), why))
        with open(os.environ["TRIHYDRO_RHINO_SETTINGS"], "w") as fh:
            json.dump({"transport": "subprocess", "python": str(folder)}, fh)
        assert run_command(Rhino, "TriHydroHydrostatics", [[]], ["1"]) == "Failure"
        assert Rhino.RhinoApp.lines[-1].startswith(
            "TriHydroHydrostatics: the engine's Python %r cannot be run (" % str(folder))
        assert Rhino.RhinoApp.lines[-1].endswith(
            ": it is a folder); set TriHydroSettings (Python) to the python executable of "
            "an environment with trihydro installed")
        # The report runs `trihydro report` itself in the engine's Python when Rhino's
        # has no numpy.
        import trihydro_rhino.engine
        monkeypatch.setattr(trihydro_rhino.engine, "light", lambda: True)
        cond = tmp_path / "cond.toml"
        cond.write_text('[lightship]\nmass = 1000.0\ncog = [20.0, 0.0, 3.0]\n')
        with open(os.environ["TRIHYDRO_RHINO_SETTINGS"], "w") as fh:
            json.dump({"transport": "subprocess", "python": str(notexec)}, fh)
        assert run_command(Rhino, "TriHydroReport", [[]],
                           [str(cond), str(tmp_path / "b.html")]) == "Failure"
        assert Rhino.RhinoApp.lines[-1].startswith(
            "TriHydroReport: the engine's Python %r cannot be run (" % str(notexec))
        assert Rhino.RhinoApp.lines[-1].endswith(": not an executable program); set "
                                                 "TriHydroSettings (Python) to the python "
                                                 "executable of an environment with trihydro "
                                                 "installed")
        with open(os.environ["TRIHYDRO_RHINO_SETTINGS"], "w") as fh:
            json.dump({"transport": "subprocess", "python": str(tmp_path / "none")}, fh)
        assert run_command(Rhino, "TriHydroReport", [[]],
                           [str(cond), str(tmp_path / "b.html")]) == "Failure"
        assert "TriHydroReport: the engine's Python %r was not found" % str(
            tmp_path / "none") in Rhino.RhinoApp.lines[-1]


def test_user_mistakes_are_one_line_on_the_command_line(box):
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["noship"])
        # More than the hull can carry: the engine's message, on one line.
        assert run_command(Rhino, "TriHydroEquilibrium", [[]], [5000.0, "20,0,3"]) == "Failure"
        assert "TriHydroEquilibrium:" in Rhino.RhinoApp.lines[-1]
        assert "Traceback" not in "\n".join(Rhino.RhinoApp.lines)
        assert run_command(Rhino, "TriHydroHydrostatics", [[]], ["1:x"]) == "Failure"
        assert "expected a number" in Rhino.RhinoApp.lines[-1]
        assert run_command(Rhino, "TriHydroHydrostatics", ["<cancel>"]) == "Cancel"
        for o in list(doc.Objects):               # nothing left with a role
            o.Attributes.LayerIndex = doc.Layers.Add(_layer(Rhino, "Other"))
        assert run_command(Rhino, "TriHydroHydrostatics", [[]]) == "Failure"
        assert "no hull" in Rhino.RhinoApp.lines[-1]


def _layer(Rhino, name):
    ly = Rhino.DocObjects.Layer()
    ly.Name = name
    return ly


# ---------------------------------------------------------------------------------------
# The drawing document adapters

def test_rhinodoc_and_file3dm_documents_draw_the_same(box, tmp_path):
    import rhino3dm
    from trihydro.rhino.file3dm import File3dmDocument, load_3dm
    body = load_3dm(box["m"])
    eng = transport.InProcessTransport()
    res = {"hydrostatics": eng.run({"command": "hydrostatics", "drafts": [1, 2]}, body=body),
           "equilibrium": eng.run({"command": "equilibrium"}, body=body)}
    model = rhino3dm.File3dm.Read(box["m"])
    draw.draw_all(File3dmDocument(model), res)
    path = str(tmp_path / "f.3dm")
    model.Write(path, 8)
    file_objs = drawn(read_objects(path)[0])
    with rhino_host() as Rhino:
        from trihydro_rhino.rhinodoc import RhinoDocDocument
        doc = Rhino.RhinoDoc("Meters")
        rdoc = RhinoDocDocument(doc)
        draw.draw_all(rdoc, res)
        doc_objs = doc_objects(doc)
        # Nested layers with the drawing's colours.
        paths = {ly.FullPath: ly for ly in doc.Layers}
        for path_, col in canvas.LAYERS.values():
            if path_ in paths:
                assert tuple(paths[path_].Color) == col
        assert "TriHydro" in paths and "TriHydro::Hydrostatics" in paths
        assert rdoc.clear_layer("TriHydro") == len(doc_objs)
        assert list(doc.Objects) == []
    assert sorted(map(_key, doc_objs)) == sorted(map(_key, file_objs))


# ---------------------------------------------------------------------------------------
# Transports

@pytest.fixture(scope="module")
def payload(box):
    from trihydro.rhino.file3dm import load_3dm
    return transport.payload_of(load_3dm(box["m"]))


REQUESTS = [
    {"command": "hydrostatics", "drafts": [0.5, 1.0, 2.5, 4.0], "rho": 1.02},
    {"command": "hydrostatics", "drafts": [2.0], "heel": 10.0, "trim": 1.0},
    {"command": "equilibrium", "mass": 900.0, "cog": [21.0, 0.3, 2.0]},
    {"command": "gz", "heels": [0, 10, 20, 30, 40, 50, 60]},
    {"command": "tank", "tank": "WB1", "fill": 0.3, "heel": 5.0},
    {"command": "tanks", "loading": {"tanks": {"WB1": {"fill": 0.6, "fluid": "sea water"}}}},
]


@pytest.mark.parametrize("request_", REQUESTS, ids=lambda r: r["command"])
def test_in_process_and_subprocess_give_identical_numbers(payload, request_):
    a = transport.InProcessTransport().envelope(request_, payload=payload)
    b = transport.SubprocessTransport(python=sys.executable, env=ENV).envelope(
        request_, payload=payload)
    assert a["ok"], a
    assert a == b                               # bit for bit, loops and all


def test_the_envelope_carries_user_mistakes(payload):
    for tr in (transport.InProcessTransport(),
               transport.SubprocessTransport(python=sys.executable, env=ENV)):
        env = tr.envelope({"command": "hydrostatics", "drafts": [99.0]}, payload=payload)
        assert env["ok"] is False and "above the top of the hull" in env["error"]
        with pytest.raises(transport.TrihydroError, match="unknown engine command"):
            tr.run({"command": "sink"}, payload=payload)
        with pytest.raises(transport.TrihydroError, match="fill 1.5 is out of range"):
            tr.run({"command": "tank", "fill": 1.5}, payload=payload)


def test_run_cli_is_hidden_and_answers_json(payload, tmp_path):
    r = subprocess.run([sys.executable, "-m", "trihydro.cli", "--help"], capture_output=True,
                       text=True, env=ENV)
    assert "draw" in r.stdout and not re.search(r"^\s+run\b", r.stdout, re.M)
    p = tmp_path / "p.json"
    p.write_text(json.dumps(payload))
    r = subprocess.run([sys.executable, "-m", "trihydro.cli", "run", "--payload", str(p),
                        "--request", '{"command": "ping"}'], capture_output=True, text=True,
                       env=ENV)
    env = json.loads(r.stdout)
    assert env["ok"] and env["result"]["version"] and env["protocol"] == transport.PROTOCOL
    r = subprocess.run([sys.executable, "-m", "trihydro.cli", "run", "--request", "{oops"],
                       capture_output=True, text=True, env=ENV)
    assert json.loads(r.stdout)["ok"] is False


def test_transport_choice():
    assert isinstance(transport.make_transport("auto"), transport.InProcessTransport)
    t = transport.make_transport("subprocess", python="/opt/py/bin/python3")
    assert t.command[:3] == ["/opt/py/bin/python3", "-m", "trihydro.cli"]
    with pytest.raises(transport.TrihydroError, match="unknown transport"):
        transport.make_transport("telepathy")
    missing = transport.SubprocessTransport(python="/no/such/python")
    with pytest.raises(transport.TrihydroError, match="was not found"):
        missing.run({"command": "ping"})


def test_an_engine_python_that_is_a_folder_or_not_executable_is_refused(tmp_path):
    notexec = tmp_path / "python"
    notexec.write_text("#!/bin/sh\n")
    for python, why in ((tmp_path, "it is a folder"), (notexec, "not an executable program")):
        with pytest.raises(transport.TrihydroError) as exc:
            transport.SubprocessTransport(python=str(python)).run({"command": "ping"})
        msg = str(exc.value)
        assert msg.startswith("the engine's Python %r cannot be run (" % str(python))
        assert msg.endswith(": %s); set TriHydroSettings (Python) to the python executable "
                            "of an environment with trihydro installed" % why)


BLOCK_NUMPY = r"""
import os, sys
# Only this process goes without numpy: the engine it starts (a "Python with numpy")
# must not inherit the blocker through PYTHONPATH.
here = os.path.dirname(os.path.abspath(__file__))
os.environ["PYTHONPATH"] = os.pathsep.join(
    p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p and p != here)
class _NoNumpy:
    def find_spec(self, name, path=None, target=None):
        if name == "numpy" or name.startswith("numpy."):
            raise ImportError("numpy is blocked: this Python stands for a Rhino without it")
sys.meta_path.insert(0, _NoNumpy())
"""

NUMPYLESS = r"""
import json, os, sys
sys.path.insert(0, %(tests)r)
from stubs import rhino_host
import rhino3dm
import fake_rhinocommon as frc
with rhino_host() as Rhino:
    import scriptcontext
    doc = Rhino.RhinoDoc("Meters")
    ly = Rhino.DocObjects.Layer(); ly.Name = "Hull"; i = doc.Layers.Add(ly)
    # A closed box mesh, 40 x 10 x 6 m (a Rhino without numpy passes meshes).
    m = rhino3dm.Mesh()
    for x in (0, 40):
        for y in (-5, 5):
            for z in (0, 6):
                m.Vertices.Add(x, y, z)
    for f in ((0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)):
        m.Faces.AddFace(*f)
    a = Rhino.DocObjects.ObjectAttributes(); a.LayerIndex = i
    doc.Objects.AddMesh(Rhino.Geometry.Mesh.from_rhino3dm(m), a)
    doc.Strings.SetString("trihydro.lightship.mass", "1000")
    doc.Strings.SetString("trihydro.lightship.cog", "20,0,3")
    scriptcontext.doc = doc
    from trihydro_rhino import engine
    from trihydro_rhino.settings import Settings
    s = Settings(transport="subprocess", python=%(python)r)
    s.save(doc)
    import Rhino.Input as inp, Rhino.Input.Custom as custom
    custom.PICKS[:] = [[]]
    inp.ANSWERS[:] = ["1,2,3"]
    from trihydro_rhino import commands
    rc = commands.hydrostatics()
    wl = [o for o in doc.Objects
          if doc.Layers[o.Attributes.LayerIndex].FullPath == "TriHydro::Hydrostatics::Waterlines"]
    print(json.dumps({"rc": rc, "light": engine.light(), "numpy": "numpy" in sys.modules,
                      "lines": Rhino.RhinoApp.lines,
                      "areas": [o.Attributes.GetUserString("trihydro.waterplane_area")
                                for o in wl]}))
"""


def test_a_rhino_without_numpy_draws_through_the_subprocess_engine(tmp_path):
    """trihydro's package needs numpy; the plugin still loads draw/transport and asks a
    subprocess Python (which has numpy) for the numbers."""
    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(BLOCK_NUMPY)
    script = tmp_path / "run.py"
    script.write_text(NUMPYLESS % {"tests": os.path.join(ROOT, "tests"),
                                   "python": sys.executable})
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(site), os.path.join(ROOT, "engine")]),
               TRIHYDRO_RHINO_SETTINGS=str(tmp_path / "rhino.json"))
    # The subprocess engine must not inherit the blocker.
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["numpy"] is False and out["light"] is True
    assert out["rc"] == "Success", out["lines"]
    assert [float(a) for a in out["areas"]] == pytest.approx([400.0] * 3)
    assert any("meshed by Rhino" in ln or "numpy cannot load" in ln for ln in out["lines"])


# ---------------------------------------------------------------------------------------
# The Script Editor project

def test_rhproj_lists_every_command_script():
    proj = json.load(open(os.path.join(PLUGIN, "TriHydro.rhproj"), encoding="utf-8"))
    assert proj["identity"]["name"] == "TriHydro"
    codes = {c["title"]: c for c in proj["codes"]}
    assert set(codes) == set(COMMANDS)
    for name, c in codes.items():
        assert c["uri"] == "commands/%s.py" % name
        assert c["language"]["id"] == "*.*.python" and c["language"]["version"].startswith("3")
        assert os.path.exists(os.path.join(PLUGIN, c["uri"]))
    # The editor's format (Rhino 8.11 and later, e.g. mcneel/rhinocodetests' projects):
    # a build target by host, libraries as {"type": "uri", "library": {"base", "language"}}.
    target = proj["settings"]["buildTarget"]
    assert target["host"] == {"name": "Rhino3D", "version": "8"} and target["slug"] == "rh8"
    libs = [lib["library"] for lib in proj["libraries"] if lib["type"] == "uri"]
    py3 = {"id": "*.*.python", "version": "3.*.*"}
    assert [lib["base"] for lib in libs if lib["language"] == py3] == ["trihydro_rhino/"]
    assert os.path.exists(os.path.join(PLUGIN, "trihydro_rhino", "__init__.py"))
    ids = [proj["id"]] + [c["id"] for c in proj["codes"]]
    assert len(set(ids)) == len(ids)
    for i in ids:
        assert re.fullmatch(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}", i)


def test_command_scripts_are_python3_with_the_trihydro_requirement():
    for name in COMMANDS:
        src = open(os.path.join(PLUGIN, "commands", name + ".py"), encoding="utf-8").read()
        lines = src.splitlines()
        assert lines[0] == "#! python 3", name   # requirement lines: tests/test_packaging.py
        tree = ast.parse(src)
        # A Script Editor command is the script itself, run top to bottom (no
        # __commandname__: that was the IronPython plugins'). RunCommand() is its entry
        # point, and the last statement hands the result to the editor.
        last = tree.body[-1]
        assert isinstance(last, ast.Assign) and \
            [t.id for t in last.targets] == ["__rhino_command_result__"], name
        assert "def RunCommand(" in src and "__commandname__" not in src
        # A few lines: the bootstrap is trihydro_rhino.script, one copy for all.
        code = [ln for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
        assert "from trihydro_rhino.script import run  # noqa: E402" in lines, name
        assert 'return run("%s")' % name in src
        assert len(code) - len(ast.get_docstring(tree).splitlines()) <= 16, name


def test_a_command_script_runs_from_the_editor_too(box):
    """Run from the Script Editor (no command globals), the script runs the command once
    and its result is a Rhino.Commands.Result."""
    with rhino_host() as Rhino:
        _fresh_doc(Rhino, box["m"])
        import Rhino.Input as inp
        import Rhino.Input.Custom as custom
        custom.PICKS[:] = [[]]
        inp.ANSWERS[:] = ["1,2"]
        path = os.path.join(PLUGIN, "commands", "TriHydroHydrostatics.py")
        ns = {"__file__": path, "__name__": "__main__"}
        exec(compile(open(path, encoding="utf-8").read(), path, "exec"), ns)
        assert inp.ANSWERS == [] and "TriHydroHydrostatics: 2 drafts" in \
            Rhino.RhinoApp.lines[-1]
        assert ns["__rhino_command_result__"] == Rhino.Commands.Result.Success


def test_manifest_and_versions_agree():
    text = open(os.path.join(PLUGIN, "manifest.yml"), encoding="utf-8").read()
    fields = dict(re.findall(r"^(\w+):\s*(.+)$", text, re.M))
    for key in ("name", "version", "description", "url"):
        assert fields.get(key), key
    assert re.search(r"^authors:\s*\n\s+- ", text, re.M)
    proj = json.load(open(os.path.join(PLUGIN, "TriHydro.rhproj"), encoding="utf-8"))
    with rhino_host():
        import trihydro_rhino
        assert fields["version"].strip() == trihydro_rhino.__version__
    assert proj["identity"]["version"] == trihydro_rhino.__version__
    # The published plugin's id as a guid: keyword, as the Script Editor's manifests have.
    assert re.search(r"^\s+- guid:%s$" % proj["id"], text, re.M)
    assert os.path.exists(os.path.join(PLUGIN, fields["icon"].strip()))


RHINO_ONLY = ("Rhino", "scriptcontext", "System", "Grasshopper", "rhinoscriptsyntax",
              "ghpythonlib")


def _top_level_imports(path):
    tree = ast.parse(open(path, encoding="utf-8").read())
    names = []
    for node in tree.body:                         # module level only
        if isinstance(node, ast.Import):
            names += [a.name.split(".")[0] for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.append(node.module.split(".")[0])
    return names


def test_rhino_is_imported_only_inside_functions():
    lib = os.path.join(PLUGIN, "trihydro_rhino")
    for f in sorted(os.listdir(lib)):
        if f.endswith(".py"):
            bad = set(_top_level_imports(os.path.join(lib, f))) & set(RHINO_ONLY)
            assert not bad, (f, bad)
    # The engine never imports Rhino, anywhere.
    eng = os.path.join(ROOT, "engine", "trihydro")
    for f in sorted(os.listdir(eng)):
        if f.endswith(".py"):
            tree = ast.parse(open(os.path.join(eng, f), encoding="utf-8").read())
            for node in ast.walk(tree):
                if isinstance(node, ast.Import):
                    mods = [a.name.split(".")[0] for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    mods = [node.module.split(".")[0]]
                else:
                    continue
                assert not set(mods) & set(RHINO_ONLY), (f, mods)


def test_plugin_library_imports_without_rhino():
    """On a machine without Rhino (no stand-ins), the library still imports."""
    sys.path.insert(0, PLUGIN)
    try:
        for name in ("trihydro_rhino", "trihydro_rhino.engine", "trihydro_rhino.settings",
                     "trihydro_rhino.ui", "trihydro_rhino.commands",
                     "trihydro_rhino.rhinodoc", "trihydro_rhino.model"):
            __import__(name)
    finally:
        sys.path.remove(PLUGIN)
        for name in list(sys.modules):
            if name.startswith("trihydro_rhino"):
                del sys.modules[name]


def test_the_bootstrap_knows_every_command():
    with rhino_host():
        from trihydro_rhino import commands, script
        assert set(script.COMMANDS) == set(COMMANDS)
        for name, fn in script.COMMANDS.items():
            assert callable(getattr(commands, fn)), name
        with pytest.raises(ValueError, match="unknown TriHydro command 'TriHydroSink'"):
            script.run("TriHydroSink")


def test_report_command_writes_the_booklet(box, tmp_path):
    """TriHydroReport: the document's conditions to an XLSX booklet through the engine's
    report command; the sheets hold the condition and its criteria."""
    import openpyxl
    cond = tmp_path / "cond.toml"
    cond.write_text('[meta]\nname = "Box departure"\n[lightship]\nmass = 1000.0\n'
                    'cog = [20.0, 0.0, 3.0]\n[tanks.WB1]\nfill = 0.5\n')
    out = tmp_path / "box_booklet.xlsx"
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, box["m"])
        assert run_command(Rhino, "TriHydroReport", [[]], [str(cond), str(out)]) == "Success"
        assert doc.Strings.GetValue("trihydro.loading.conditions") == str(cond)
        # A file that is not a loading condition: one line, no booklet.
        assert run_command(Rhino, "TriHydroReport", [[]], ["notes.txt"]) == "Failure"
    wb = openpyxl.load_workbook(str(out))
    assert wb["summary"].cell(row=3, column=1).value == "Box departure"
    assert wb["c1_criteria"].cell(row=3, column=1).value == "area_0_30"


def test_gz_command_refuses_two_downflooding_points_of_one_name(tmp_path):
    """G15k in the plugin: the document's two "vent" points were both taken, in silence."""
    path = box_model(str(tmp_path / "f.3dm"), flood=[("vent", (20.0, -4.5, 5.0)),
                                                     ("vent", (30.0, 4.5, 5.0))])
    with rhino_host() as Rhino:
        _fresh_doc(Rhino, path)
        assert run_command(Rhino, "TriHydroGZ", [[]],
                           [None, None, None, "0:60:2", None]) == "Failure"
        said = "\n".join(Rhino.RhinoApp.lines)
    assert ('the document: two downflooding points are named "vent": the point object at '
            '(20, -4.5, 5) m on layer "Downflooding" and the point object at (30, 4.5, 5) m on '
            'layer "Downflooding"' in said), said
