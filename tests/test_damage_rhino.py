"""Damage in Rhino: compartments in a .3dm, TriHydroDamage and its drawing, TH Damage."""
import json
import os

import pytest

from stubs import rhino_host
from stubs.docs3dm import shoelace
from test_plugin import _fresh_doc, doc_objects, run_command

from trihydro.rhino import draw
from trihydro.rhino.file3dm import load_3dm
from trihydro.service.protocol import handle


def damage_model(path):
    """A 40 × 10 × 6 m box hull, a void compartment x 15..25 and a tank, in a .3dm."""
    import rhino3dm as r
    m = r.File3dm()
    m.Settings.ModelUnitSystem = r.UnitSystem.Meters
    m.Settings.ModelAbsoluteTolerance = 0.001
    m.Strings["trihydro.lightship.mass"] = "%r" % (1.025 * 40 * 10 * 2.0)
    m.Strings["trihydro.lightship.cog"] = "20,0,3"

    def layer(name):
        ly = r.Layer()
        ly.Name = name
        return m.Layers.Add(ly)

    def add(lay, name, lo, hi, **ut):
        a = r.ObjectAttributes()
        a.LayerIndex = lay
        a.Name = name
        for k, v in ut.items():
            a.SetUserString("trihydro." + k, v)
        m.Objects.AddBrep(r.Brep.CreateFromBoundingBox(r.BoundingBox(r.Point3d(*lo),
                                                                     r.Point3d(*hi))), a)

    add(layer("Hull"), "Box hull", (0, -5, 0), (40, 5, 6))
    add(layer("Compartments"), "VOID1", (15, -5, 0), (25, 5, 6), space="void")
    add(layer("Other"), "STORE", (30, -5, 0), (35, 5, 6), role="compartment", cargo="partial",
        permeability="0.6")
    m.Write(path, 8)
    return path


CASES = """
[[case]]
name = "VOID1"
compartments = ["VOID1"]
"""


def test_3dm_compartments_by_layer_and_user_text(tmp_path):
    body = load_3dm(damage_model(str(tmp_path / "d.3dm")))
    comps = {c.name: c for c in body.components if c.role == "compartment"}
    assert set(comps) == {"VOID1", "STORE"}
    assert comps["VOID1"].space == "void" and not comps["VOID1"].permeability_given
    assert comps["STORE"].permeability == 0.6 and comps["STORE"].extra["cargo"] == "partial"
    pay = body.to_payload()
    store = [c for c in pay["components"] if c["name"] == "STORE"][0]
    assert store["permeability"] == 0.6 and store["cargo"] == "partial"


def test_damage_request_and_drawing(tmp_path):
    path = damage_model(str(tmp_path / "d.3dm"))
    body = load_3dm(path)
    env = handle({"command": "damage", "cases": [{"name": "VOID1",
                                                  "compartments": ["VOID1"]}],
                  "heels": [0, 10, 20]}, body=body)
    assert env["ok"], env.get("error")
    c = env["result"]["cases"][0]
    # μ = 0.95 (void): the box's waterplane loses 0.95 × 100 m² of its 400 m².
    T = 800.0 / (400 - 0.95 * 100)
    assert abs(c["equilibrium"]["draft"] - T) <= 1e-9
    rec = draw.RecordingDocument()
    n = draw.draw_damage(rec, env["result"])
    assert n["VOID1"] > 0
    wl = [o for o in rec.objects if o["layer"] == "TriHydro::Damage::VOID1::Waterplane"
          and o["user_text"].get("trihydro.kind") == "damage_waterline"]
    assert len(wl) == 1
    assert abs(shoelace(wl[0]["points"]) - 400.0) <= 1e-6
    assert all(abs(p[2] - T) <= 1e-9 for p in wl[0]["points"])
    fs = [o for o in rec.objects if o["layer"] == "TriHydro::Damage::VOID1::Flooded"
          and o["user_text"].get("trihydro.kind") == "floodwater_surface"]
    assert len(fs) == 1 and abs(shoelace(fs[0]["points"]) - 100.0) <= 1e-6
    edges = [o for o in rec.objects if o["user_text"].get("trihydro.kind") == "flooded_edge"]
    # A box's wet part: four bottom edges and four verticals up to the water.
    assert len(edges) == 8 and max(p[2] for o in edges for p in o["points"]) <= T + 1e-9
    # Re-drawing replaces.
    draw.draw_damage(rec, env["result"])
    assert sum(1 for o in rec.objects if o["layer"].startswith("TriHydro::Damage")) == sum(n.values())


def test_trihydrodamage_command(tmp_path):
    path = damage_model(str(tmp_path / "d.3dm"))
    cases = tmp_path / "cases.toml"
    cases.write_text(CASES)
    with rhino_host() as Rhino:
        doc = _fresh_doc(Rhino, path)
        assert run_command(Rhino, "TriHydroDamage", [[]], [str(cases), "", "marpol"]) == "Success"
        objs = doc_objects(doc)
        layers = {o["layer"] for o in objs}
        assert "TriHydro::Damage::VOID1::Waterplane" in layers
        assert "TriHydro::Damage::VOID1::Flooded" in layers
        assert "TriHydroDamage: VOID1: floats" in Rhino.RhinoApp.lines[-1]
        assert doc.Strings.GetValue("trihydro.damage.cases") == str(cases)
        # A re-run replaces the drawing.
        before = len([o for o in objs if o["layer"].startswith("TriHydro::Damage")])
        assert run_command(Rhino, "TriHydroDamage", [[]], [None, None, None]) == "Success"
        after = [o for o in doc_objects(doc) if o["layer"].startswith("TriHydro::Damage")]
        assert len(after) == before
