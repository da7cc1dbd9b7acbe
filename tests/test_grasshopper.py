"""The Grasshopper components, headless: each code.py against direct engine calls.

Each ``grasshopper/components/<Name>/code.py`` runs with stand-ins of Rhino 8's SDK-mode
base class (``Grasshopper.Kernel.GH_ScriptInstance``) and of ``ghenv.Component`` (the
script component, which records runtime messages), and rhino3dm geometry
(RhinoCommon-spelled Breps from ``tests/fake_rhinocommon``). Its outputs must equal what
the engine gives directly; bad input must give a warning on the component, never a
traceback. And ``metadata.json`` must match ``RunScript`` (names, order, type hints and
access, as the Rhino 8 script component reads them back from the signature) so that the
ports cannot drift.
"""
import ast
import json
import os
import re
import types

import numpy as np
import pytest

from stubs import rhino_host
from stubs.docs3dm import ROOT, box_model, sample
from trihydro.rhino import charts, draw
from trihydro.stability.criteria import evaluate
from trihydro.stability.equilibrium import equilibrium
from trihydro.hydro.kernel import upright_table
from trihydro.rhino.file3dm import load_3dm
from trihydro.stability.gz import gz_curve_mass
from trihydro.hydro.tanks import Tank

GH = os.path.join(ROOT, "grasshopper", "components")
NAMES = ("TH_Body", "TH_Hydrostatics", "TH_Equilibrium", "TH_GZ", "TH_Tank", "TH_Criteria",
         "TH_Damage", "TH_Batch")
#: The componentizer's type hints (compas-actions.ghpython_components, componentize_cpy.py).
TYPE_HINTS = {"none", "ghdoc", "float", "bool", "int", "complex", "str", "datetime", "guid",
              "color", "point", "vector", "plane", "interval", "uvinterval", "box",
              "transform", "line", "circle", "arc", "polyline", "rectangle", "curve", "mesh",
              "surface", "subd", "brep", "pointcloud", "geometrybase"}
#: The Python annotation of a type hint in RunScript (as the Rhino 8 editor writes it and
#: COMPAS FAB's CPython components do); none/ghdoc: no annotation.
ANNOTATIONS = {"float": "float", "str": "str", "int": "int", "bool": "bool",
               "point": "Rhino.Geometry.Point3d", "vector": "Rhino.Geometry.Vector3d",
               "plane": "Rhino.Geometry.Plane", "geometrybase": "Rhino.Geometry.GeometryBase",
               "mesh": "Rhino.Geometry.Mesh", "brep": "Rhino.Geometry.Brep",
               "curve": "Rhino.Geometry.Curve"}


def annotation(port):
    """RunScript's annotation of an input port: its type hint, in a .NET List for list
    access (SDK-mode hands a list input as System.Collections.Generic.List)."""
    hint = ANNOTATIONS.get(port.get("typeHintID", "ghdoc"))
    if port.get("scriptParamAccess", "item") in ("list", 1):
        return "System.Collections.Generic.List[%s]" % (hint or "object")
    return hint


def load(name):
    """The script instance of a component's code.py, with ``ghenv`` set as Grasshopper
    does (``ghenv.Component`` is the script component, which gets the messages)."""
    from Grasshopper.Kernel import GH_ScriptInstance, _GhEnv, _ScriptComponent
    path = os.path.join(GH, name, "code.py")
    mod = types.ModuleType("gh_" + name)
    mod.__file__ = path
    exec(compile(open(path, encoding="utf-8").read(), path, "exec"), mod.__dict__)
    cls = [v for v in vars(mod).values() if isinstance(v, type)
           and issubclass(v, GH_ScriptInstance) and v is not GH_ScriptInstance]
    assert len(cls) == 1, name
    inst = cls[0]()
    mod.ghenv = _GhEnv(_ScriptComponent())
    inst.test_component = mod.ghenv.Component    # for warnings(): a test-only attribute
    return inst


def warnings(comp):
    return [t for level, t in comp.test_component.messages if level == "Warning"]


def pts(curve):
    return [(curve.Point(i).X, curve.Point(i).Y, curve.Point(i).Z)
            for i in range(curve.PointCount)]


def shoelace(points):
    p = points[:-1] if points[0] == points[-1] else points
    return 0.5 * sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(p, p[1:] + p[:1]))


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    d = tmp_path_factory.mktemp("gh")
    return {"m": box_model(str(d / "m.3dm")), "mm": box_model(str(d / "mm.3dm"),
                                                             units="Millimeters")}


def _inputs(doc):
    """geometry, roles and names of a document's objects (roles from the layers)."""
    from trihydro.rhino.rules import role_from_layer
    geo, roles, names = [], [], []
    for o in doc.Objects:
        geo.append(o.Geometry)
        roles.append(role_from_layer(doc.Layers[o.Attributes.LayerIndex].FullPath))
        names.append(o.Attributes.Name)
    return geo, roles, names


@pytest.fixture(scope="module")
def box_body(models):
    with rhino_host() as Rhino:
        doc = Rhino.RhinoDoc.from_3dm(models["m"])
        Rhino.RhinoDoc.ActiveDoc = doc
        geo, roles, names = _inputs(doc)
        comp = load("TH_Body")
        body, meshes, info = comp.RunScript(geo, roles, names, [None, 1.025], None)
        assert warnings(comp) == []
        yield {"body": body, "meshes": meshes, "info": info, "doc": doc, "Rhino": Rhino,
               "engine": load_3dm(models["m"]), "path": models["m"]}


def test_body_from_breps_is_the_loaders_body(box_body):
    b, eng = box_body["body"].body, box_body["engine"]
    assert [c.name for c in b.components] == [c.name for c in eng.components]
    assert [c.role for c in b.components] == ["hull", "tank"]
    assert b.volume() == pytest.approx(eng.volume(), rel=1e-12)
    assert b.component("WB1").density == 1.025
    assert len(box_body["meshes"]) == 2 and "hull Box hull" in box_body["info"]


@pytest.mark.slow
def test_trimaran_surfaces_with_one_name_are_joined(tmp_path):
    """Four NURBS surfaces named "Main hull" become one watertight component."""
    path = sample("trimaran")
    with rhino_host() as Rhino:
        doc = Rhino.RhinoDoc.from_3dm(path)
        Rhino.RhinoDoc.ActiveDoc = doc
        geo, roles, names = _inputs(doc)
        comp = load("TH_Body")
        body, meshes, info = comp.RunScript(geo, roles, names, None, None)
        assert warnings(comp) == []
        b = body.body
    ref = load_3dm(path)
    assert [c.name for c in b.components] == [c.name for c in ref.components]
    assert all(c.is_closed for c in b.components)
    assert b.volume() == pytest.approx(ref.volume(), rel=1e-12)
    # TH Hydrostatics of the trimaran: each hull's own coefficients under the table, the
    # very numbers of trihydro hydrostatics (the shared rule), and the Cb the criteria use.
    with rhino_host() as Rhino:
        Rhino.RhinoDoc.ActiveDoc = Rhino.RhinoDoc.from_3dm(path)
        comp = load("TH_Hydrostatics")
        table = comp.RunScript(body, [3.3], None)[8]
        assert warnings(comp) == []
    from trihydro.stability.coefficients import hull_coefficients
    from trihydro.geometry.plane import Plane
    ref_hulls = hull_coefficients(ref, Plane([0.0, 0.0, 3.3], [0.0, 0.0, 1.0]))
    lines = table.splitlines()
    per = [ln.split("\t") for ln in lines[lines.index("") + 2:] if not ln.startswith("note")]
    assert [p[1] for p in per] == [h["name"] for h in ref_hulls]
    for p, h in zip(per, ref_hulls):
        assert p[2] == "%.4f" % h["cb"] and p[5] == "%.4f" % h["cwp"]
        assert p[-1] == 'hull "Main hull"'
    assert any("describe none" in ln for ln in lines if ln.startswith("note"))


def test_hydrostatics_matches_the_engine(box_body):
    comp = load("TH_Hydrostatics")
    out = comp.RunScript(box_body["body"], [1.0, 2.5, 4.0], None)
    assert warnings(comp) == []
    disp, lcb, vcb, lcf, awp, kmt, kml, lines, table = out
    rows = upright_table(box_body["engine"], [1.0, 2.5, 4.0])
    assert disp == pytest.approx([r.displacement for r in rows], rel=1e-12)
    assert lcb == pytest.approx([r.lcb for r in rows], rel=1e-12)
    assert vcb == pytest.approx([r.vcb for r in rows], rel=1e-12)
    assert kmt == pytest.approx([r.kmt for r in rows], rel=1e-12)
    assert kml == pytest.approx([r.kml for r in rows], rel=1e-12)
    assert awp == pytest.approx([400.0] * 3, rel=1e-12)
    assert len(lines) == 3 and [shoelace(pts(c)) for c in lines] == pytest.approx([400.0] * 3)
    assert table.splitlines()[0].startswith("draft [m]\tdisplacement [t]")


def test_hydrostatics_in_a_millimetre_document(models):
    with rhino_host() as Rhino:
        doc = Rhino.RhinoDoc.from_3dm(models["mm"])
        Rhino.RhinoDoc.ActiveDoc = doc
        geo, roles, names = _inputs(doc)
        body = load("TH_Body").RunScript(geo, roles, names, None, None)[0]
        comp = load("TH_Hydrostatics")
        disp, lcb, vcb, lcf, awp, kmt, kml, lines, table = comp.RunScript(body, [2000.0],
                                                                          1.025)
    ref = upright_table(load_3dm(models["m"]), [2.0])[0]
    assert disp[0] == pytest.approx(ref.displacement, rel=1e-9)         # t stays t
    assert vcb[0] == pytest.approx(1000 * ref.vcb, rel=1e-9)            # m -> mm
    assert awp[0] == pytest.approx(1e6 * ref.waterplane_area, rel=1e-9)  # m2 -> mm2
    assert all(abs(p[2] - 2000.0) < 1e-6 for p in pts(lines[0]))
    assert "[mm2]" in table


def test_equilibrium_matches_the_engine(box_body):
    comp = load("TH_Equilibrium")
    Rhino = box_body["Rhino"]
    cog = Rhino.Geometry.Point3d(21.0, 0.4, 2.5)
    out = comp.RunScript(box_body["body"], 900.0, cog, None)
    assert warnings(comp) == []
    draft, heel, trim, gmt, plane, loops, B, G, M, summary = out
    eq = equilibrium(box_body["engine"], 900.0, [21.0, 0.4, 2.5])
    assert (draft, heel, trim, gmt) == pytest.approx((eq.draft, eq.heel, eq.trim, eq.gmt),
                                                     rel=1e-9, abs=1e-12)
    assert (B.X, B.Y, B.Z) == pytest.approx(tuple(eq.cob), abs=1e-12)
    assert (G.X, G.Y, G.Z) == pytest.approx((21.0, 0.4, 2.5))
    k = eq.plane.normal
    assert (plane.ZAxis.X, plane.ZAxis.Y, plane.ZAxis.Z) == pytest.approx(tuple(k))
    m = eq.cob + eq.hydrostatics.bmt * k
    assert (M.X, M.Y, M.Z) == pytest.approx(tuple(m), abs=1e-12)
    assert len(loops) == 1 and "heel" in summary
    # No mass and no centre: the document's light ship (1000 t at (20, 0, 3)).
    out = comp.RunScript(box_body["body"], None, None, None)
    assert out[0] == pytest.approx(1000 / (1.025 * 400), rel=1e-9)


def test_gz_matches_the_engine_and_draws_in_the_given_plane(box_body):
    Rhino = box_body["Rhino"]
    comp = load("TH_GZ")
    plane = Rhino.Geometry.Plane(Rhino.Geometry.Point3d(0, 0, 50), Rhino.Geometry.Vector3d(0, -1, 0))
    heels = [0, 10, 20, 30, 40, 50, 60]
    heel, gz, curve, chart, summary, result = comp.RunScript(box_body["body"], None, None,
                                                             heels, plane, None, None, None)
    assert warnings(comp) == []
    ref = gz_curve_mass(box_body["engine"], 1000.0, [20.0, 0.0, 3.0], heels)
    assert heel == pytest.approx([p.heel for p in ref.curve_points])
    assert gz == pytest.approx([p.gz for p in ref.curve_points], rel=1e-9, abs=1e-12)
    # The curve lies in the plane (y = 0 here: a vertical chart), heel along its x axis.
    from trihydro.rhino.convert import plane_from_rhino
    P = pts(curve)
    assert all(abs(p[1]) < 1e-9 for p in P) and len(P) == len(heel)
    fr = charts.Frame(*plane_from_rhino(plane))
    local = [fr.local(p) for p in P]
    assert all(b[0] > a[0] for a, b in zip(local, local[1:]))
    # ... with the chart's own axis mapping (read_chart_point gives heel and GZ back).
    rec = draw.RecordingDocument()
    info = charts.gz_chart(rec, result.data, fr)
    back = [(info["heel_axis"].invert(u), info["gz_axis"].invert(v)) for u, v in local]
    assert [h for h, _ in back] == pytest.approx(heel, abs=1e-9)
    assert [g for _, g in back] == pytest.approx(gz, abs=1e-9)
    assert chart and "GZmax" in summary and result.data["summary"]["gz_max"] == \
        pytest.approx(ref.summary["gz_max"])
    assert str(result) == "TriHydro gz result"      # one item on the wire, not a dict


def test_criteria_table_from_the_gz_result(box_body):
    heels = list(range(0, 61, 5))
    result = load("TH_GZ").RunScript(box_body["body"], None, None, heels, None, None, None,
                                     None)[5]
    # The weather criterion by default: from the condition and the model's own windage
    # that the GZ result carries (the same as trihydro criteria --weather).
    ref = evaluate(None, gz_curve_mass(box_body["engine"], 1000.0, [20.0, 0.0, 3.0],
                                       heels).curve())
    comp = load("TH_Criteria")
    table, passed, ids, actual, required, margin, written = comp.RunScript(
        result, None, None, None, None, None, None)
    assert written is None
    assert warnings(comp) == []
    assert ids == [r.id for r in ref]
    assert None not in actual and passed is not None
    own = {r["id"]: r for r in result.data["criteria"]}
    for i, a in zip(ids, actual):
        assert a == pytest.approx(own[i]["actual"], rel=1e-12), i
    for a, r in zip(actual, ref):
        if r.actual is not None:
            assert a == pytest.approx(r.actual, rel=1e-9)
    assert len(table) == len(ref) and table[0].split()[0] in ("PASS", "FAIL", "n/a")
    # weather "none": the weather checks are left out, as asked.
    comp = load("TH_Criteria")
    out = comp.RunScript(result, None, None, None, None, None, "none")
    assert out[1] is None and out[3] == [r.actual for r in ref]


def test_criteria_of_a_listed_loading_condition_with_tanks(box_body, tmp_path):
    """A loading file with a half-full tank and G off the centreline, judged with the
    weather criterion from the model: every criterion evaluated, the very numbers of
    ``trihydro criteria --loading --weather`` on the same model."""
    cond = tmp_path / "cond.toml"
    cond.write_text('[lightship]\nmass = 1000.0\ncog = [20.0, 0.3, 3.0]\n'
                    '[tanks.WB1]\nfill = 0.5\nfluid = "sea water"\n')
    from trihydro.constants import DEFAULT_HEELS       # TH Criteria's own heels
    heels = list(DEFAULT_HEELS)
    gz = load("TH_GZ").RunScript(box_body["body"], None, None, heels, None, None,
                                 str(cond), None)[5]
    comp = load("TH_Criteria")
    table, passed, ids, actual, required, margin, written = comp.RunScript(
        None, None, box_body["body"], None, None, str(cond), None)
    assert warnings(comp) == [] and None not in actual and passed is not None
    # The same through the GZ result of the same condition (its list to port included).
    comp = load("TH_Criteria")
    out = comp.RunScript(gz, None, None, None, None, None, None)
    assert warnings(comp) == []
    assert out[3] == pytest.approx(actual, rel=1e-9)
    import io
    import contextlib
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(io.StringIO()):
        from trihydro.cli.main import main
        from trihydro.service.protocol import DEFAULT_HEELS
        assert main(["criteria", box_body["path"], "--loading", str(cond), "--weather",
                     "--heel", ",".join("%g" % h for h in DEFAULT_HEELS),
                     "--format", "json"]) == 0
    cli = json.loads(buf.getvalue())
    assert cli["summary"]["list_side"] == "port"
    assert ids == [r["id"] for r in cli["results"]]
    assert actual == pytest.approx([r["actual"] for r in cli["results"]], rel=1e-9)
    assert passed == cli["passed"]
    # A loading without the body: a warning that says so.
    comp = load("TH_Criteria")
    assert comp.RunScript(None, None, None, None, None, str(cond), None) == (None,) * 7
    assert "body" in warnings(comp)[0]


def test_damage_matches_the_engine(box_body):
    from trihydro import damage
    comp = load("TH_Damage")
    out = comp.RunScript(box_body["body"], ["WB1"], None, None, None, None, "marpol", None)
    assert warnings(comp) == []
    name, passed, draft, heel, trim, gm, waterline, flooded, summary, result = out
    ref = damage.solve(box_body["engine"], None, {"name": "WB1", "compartments": ["WB1"]},
                       criteria="marpol")
    assert name == ["WB1"] and passed == [ref["passed"]]
    assert draft[0] == pytest.approx(ref["equilibrium"]["draft"], rel=1e-12)
    assert gm[0] == pytest.approx(ref["gm"], rel=1e-9)
    assert len(waterline) == 1 and len(flooded) >= 1
    assert summary[0].startswith("WB1: floats") and str(result) == "TriHydro damage result"
    comp = load("TH_Damage")
    assert comp.RunScript(box_body["body"], ["NOPE"], None, None, None, None, None, None)[0] is None
    assert "unknown compartment" in warnings(comp)[0]


def test_batch_writes_a_study_that_trihydro_batch_runs(box_body, tmp_path):
    """TH Batch: variants into payloads and a jobs file; the batch's results equal the
    engine's on the same body, and the parameter is kept with each case."""
    import json
    from trihydro.batch import read_jobs, run
    from trihydro.stability.gz import gz_curve_mass
    comp = load("TH_Batch")
    b = box_body["body"]
    jobs, names, info = comp.RunScript([b, b], ["v1", "v2"], "kg", [2.0, 2.5], "gz",
                                       ["mass=300", "cog=5,0,2.5", "heel=0:40:20"],
                                       str(tmp_path / "study"), False)
    assert jobs is None and "set write to True" in info
    jobs, names, info = comp.RunScript([b, b], ["v1", "v2"], "kg", [2.0, 2.5], "gz",
                                       ["mass=300", "cog=5,0,2.5", "heel=0:40:20"],
                                       str(tmp_path / "study"), True)
    assert warnings(comp) == [] and names == ["v1", "v2"]
    cases = read_jobs(jobs)
    assert [c.params for c in cases] == [{"kg": 2.0}, {"kg": 2.5}]
    recs = run(cases, workers=1)
    assert all(r["ok"] for r in recs), recs
    ref = gz_curve_mass(b.body, 300.0, [5.0, 0.0, 2.5], [0.0, 20.0, 40.0])
    assert [p["gz"] for p in recs[0]["result"]["points"]] == pytest.approx(
        [p.gz for p in ref.points], abs=1e-12)
    assert json.load(open(tmp_path / "study" / "v1.json"))["components"]
    comp = load("TH_Batch")
    comp.RunScript([b], ["bad name"], None, None, "gz", [], str(tmp_path), True)
    assert warnings(comp) and "use letters" in warnings(comp)[0]
    # Names equal but for case would be one payload file on Windows and macOS: refused
    # before any file is written.
    comp = load("TH_Batch")
    out = tmp_path / "cased"
    comp.RunScript([b, b], ["Hull_A", "hull_a"], None, None, "gz", [], str(out), True)
    assert warnings(comp) == ["variant names 'Hull_A' and 'hull_a' differ only in case: "
                              "their payload files would be one file on Windows and macOS; "
                              "give names that differ in more than case"]
    assert not os.listdir(out)


def test_tank_matches_the_engine(box_body):
    comp = load("TH_Tank")
    fs, fsm, cg, volume, mass = comp.RunScript(box_body["body"], "WB1", 0.4, 10.0, 0.0, None)
    assert warnings(comp) == []
    from trihydro.geometry.plane import normal_from_angles
    tank = Tank(box_body["engine"].component("WB1"), density=1.025)
    st = tank.state(normal_from_angles(10.0, 0.0), fill=0.4)
    assert fsm == pytest.approx(st.fsm_t, rel=1e-12)
    assert volume == pytest.approx(st.volume, rel=1e-12) and mass == pytest.approx(st.mass)
    assert (cg.X, cg.Y, cg.Z) == pytest.approx(tuple(st.cog), abs=1e-12)
    assert len(fs) == 1
    k = normal_from_angles(10.0, 0.0)
    P = pts(fs[0])
    assert max(abs(np.dot(np.subtract(p, P[0]), k)) for p in P) < 1e-9


BAD = [
    ("TH_Body", ([], None, None, None, None), "connect the hull"),
    ("TH_Body", (["not geometry"], None, None, None, None), "not a Brep, surface or mesh"),
    ("TH_Hydrostatics", (None, [1.0], None), "connect a body from TH Body"),
    ("TH_Hydrostatics", ("body", [1.0], None), "connect a body from TH Body"),
    ("TH_Equilibrium", (None, 1.0, None, None), "connect a body"),
    ("TH_GZ", (None,) * 8, "connect a body"),
    ("TH_Tank", (None, None, 0.5, None, None, None), "connect a body"),
    ("TH_Criteria", ({"oops": 1}, None, None, None, None, None, None),
     "connect the result output of TH GZ"),
]


@pytest.mark.parametrize("name,args,message", BAD, ids=[b[0] + "-" + b[2][:12] for b in BAD])
def test_bad_input_is_a_warning_not_a_traceback(box_doc_host, name, args, message):
    comp = load(name)
    out = comp.RunScript(*args)
    n = len(json.load(open(os.path.join(GH, name, "metadata.json")))["ghpython"][
        "outputParameters"])
    assert out == (None,) * n
    w = warnings(comp)
    assert len(w) == 1 and message in w[0] and "Traceback" not in w[0]


@pytest.fixture
def box_doc_host(models):
    with rhino_host() as Rhino:
        Rhino.RhinoDoc.ActiveDoc = Rhino.RhinoDoc.from_3dm(models["m"])
        yield Rhino


def test_engine_mistakes_reach_the_component_as_warnings(box_body):
    Rhino = box_body["Rhino"]
    body = box_body["body"]
    cases = [
        ("TH_Hydrostatics", (body, [99.0], None), "above the top of the hull"),
        ("TH_Hydrostatics", (body, [], None), "give one or more drafts"),
        ("TH_Equilibrium", (body, 5000.0, Rhino.Geometry.Point3d(20, 0, 2), None), ""),
        ("TH_Equilibrium", (body, 900.0, None, None), "give both the mass"),
        ("TH_Tank", (body, "WB1", 1.5, None, None, None), "out of range 0..1"),
        ("TH_Tank", (body, "WB9", 0.5, None, None, None), "no component named"),
        # A density of 0 is no "unconnected, sea water": refused as a negative one.
        ("TH_Hydrostatics", (body, [1.0], 0.0), "rho = 0.0 must be a positive number"),
        ("TH_Hydrostatics", (body, [1.0], -1.0), "rho = -1.0 must be a positive number"),
        ("TH_Equilibrium", (body, 900.0, Rhino.Geometry.Point3d(20, 0, 2), 0.0),
         "rho = 0.0 must be a positive number"),
        ("TH_GZ", (body, 900.0, Rhino.Geometry.Point3d(20, 0, 2), None, None, 0.0, None, None),
         "rho = 0.0 must be a positive number"),
        ("TH_Damage", (body, ["WB1"], None, None, 900.0, Rhino.Geometry.Point3d(20, 0, 2),
                       None, 0.0), "rho = 0.0 must be a positive number"),
    ]
    for name, args, message in cases:
        comp = load(name)
        out = comp.RunScript(*args)
        assert all(o is None for o in out), name
        w = warnings(comp)
        assert len(w) == 1 and message in w[0], (name, w)


def test_roles_must_match_the_objects(box_body):
    with rhino_host() as Rhino:
        Rhino.RhinoDoc.ActiveDoc = box_body["doc"]
        comp = load("TH_Body")
        geo = [o.Geometry for o in box_body["doc"].Objects]
        assert comp.RunScript(geo, ["hull", "tank", "hull"], None, None, None) == (None,) * 3
        assert "one for all objects or one per object" in warnings(comp)[0]


# ---------------------------------------------------------------------------------------
# The componentizer sources

def _code(name):
    path = os.path.join(GH, name, "code.py")
    return open(path, encoding="utf-8").read()


def _meta(name):
    return json.load(open(os.path.join(GH, name, "metadata.json"), encoding="utf-8"))


def _runscript(tree):
    for cls in [n for n in tree.body if isinstance(n, ast.ClassDef)]:
        for f in cls.body:
            if isinstance(f, ast.FunctionDef) and f.name == "RunScript":
                return cls, f
    raise AssertionError("no RunScript")


def _own_returns(func):
    """The return statements of a function itself, not of functions nested in it."""
    out, todo = [], list(func.body)
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.FunctionDef, ast.Lambda, ast.ClassDef)):
            continue
        if isinstance(node, ast.Return):
            out.append(node)
        todo.extend(ast.iter_child_nodes(node))
    return out


@pytest.mark.parametrize("name", NAMES)
def test_metadata_matches_the_runscript_signature(name):
    """Inputs are RunScript's arguments, in order; outputs are what it returns."""
    meta = _meta(name)
    tree = ast.parse(_code(name))
    cls, run = _runscript(tree)
    args = [a.arg for a in run.args.args][1:]
    ins = meta["ghpython"]["inputParameters"]
    outs = meta["ghpython"]["outputParameters"]
    assert args == [p["name"] for p in ins]
    assert all(p.get("nickname", p["name"]) == p["name"] for p in ins + outs)
    # The annotations agree with the type hints and access (the component reads them).
    assert [ast.unparse(a.annotation) if a.annotation else None
            for a in run.args.args[1:]] == [annotation(p) for p in ins]
    assert [ast.unparse(b) for b in cls.bases] == ["Grasshopper.Kernel.GH_ScriptInstance"]
    n = len(outs)
    # RunScript hands over to _run through rhino_convert.guarded(warn, fn, N, ...).
    calls = [c for c in ast.walk(run) if isinstance(c, ast.Call)
             and getattr(c.func, "attr", None) == "guarded"]
    assert len(calls) == 1 and calls[0].args[2].value == n
    inner = [f for f in cls.body if isinstance(f, ast.FunctionDef) and f.name == "_run"][0]
    assert [a.arg for a in inner.args.args][1:] == args
    rets = _own_returns(inner)
    assert rets
    for ret in rets:
        assert isinstance(ret.value, ast.Tuple) and len(ret.value.elts) == n
    # The docstring's Args/Returns name the same ports (so the help text cannot drift).
    doc = ast.get_docstring(tree)
    head, _, tail = doc.partition("Returns:")

    def ports(text):
        found = re.findall(r"^( +)(\w+):", text.split("Args:")[-1], re.M)
        indent = min(len(i) for i, _ in found)
        return [name for i, name in found if len(i) == indent]

    assert ports(head) == args and ports(tail) == [p["name"] for p in outs]


@pytest.mark.parametrize("name", NAMES)
def test_component_sources_are_complete(name):
    from PIL import Image
    meta = _meta(name)
    for key in ("name", "nickname", "category", "subcategory", "description"):
        assert meta[key], key
    assert meta["name"] == name.replace("_", " ") and meta["category"] == "TriHydro"
    assert meta["exposure"] in (-1, 2, 4, 8, 16, 32, 64, 128)
    assert re.fullmatch(r"[0-9a-f-]{36}", meta["instanceGuid"])
    for p in meta["ghpython"]["inputParameters"]:
        assert p.get("typeHintID", "ghdoc") in TYPE_HINTS
        assert p.get("scriptParamAccess", "item") in ("item", "list", "tree")
        assert p["description"]
    with Image.open(os.path.join(GH, name, "icon.png")) as im:
        assert im.size == (24, 24)
    src = _code(name).splitlines()
    assert src[0] == "#! python 3"      # the requirement lines: tests/test_packaging.py


def test_instance_guids_are_unique():
    guids = [_meta(n)["instanceGuid"] for n in NAMES]
    assert len(set(guids)) == len(guids)
    assert sorted(os.listdir(GH)) == sorted(NAMES)


def test_code_imports_only_the_host_at_module_level():
    """At module level a code.py imports only what Rhino 8 has (System, Rhino,
    Grasshopper, for the base class and the annotations); the engine, installed from its
    wheel (plugin/README.md), is imported inside the methods."""
    for name in NAMES:
        tree = ast.parse(_code(name))
        mods = set()
        for node in tree.body:
            if isinstance(node, ast.Import):
                mods |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                mods.add(node.module.split(".")[0])
        assert "Grasshopper" in mods and mods <= {"System", "Rhino", "Grasshopper"}, name


def test_criteria_writes_the_booklet(box_body, tmp_path):
    import openpyxl
    heels = list(range(0, 61, 5))
    result = load("TH_GZ").RunScript(box_body["body"], None, None, heels, None, None, None,
                                     None)[5]
    cond = tmp_path / "cond.toml"
    cond.write_text('[meta]\nname = "Box light"\n[lightship]\nmass = 1000.0\n'
                    'cog = [20.0, 0.0, 3.0]\n')
    out = tmp_path / "booklet.xlsx"
    comp = load("TH_Criteria")
    res = comp.RunScript(result, None, box_body["body"], [str(cond)], str(out), None, None)
    assert warnings(comp) == [] and res[6] == str(out)
    wb = openpyxl.load_workbook(str(out))
    assert wb["summary"].cell(row=3, column=1).value == "Box light"
    # A booklet without loading files: a warning, not a traceback.
    comp = load("TH_Criteria")
    assert comp.RunScript(result, None, box_body["body"], [], str(out), None,
                          None) == (None,) * 7
    assert "loading files" in warnings(comp)[0]
