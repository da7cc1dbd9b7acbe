"""One Rhino pipeline: a document gives the same payload headless and in the plugin.

The headless path is :func:`trihydro.rhino.file3dm.payload_3dm` (rhino3dm); the plugin path
is ``trihydro_rhino.model`` over a live document (``tests/stubs``: a RhinoDoc stand-in whose
Breps are RhinoCommon-spelled by ``tests/fake_rhinocommon``). Both go through
:mod:`trihydro.rhino.document`; the payloads must be byte-identical JSON, the notes equal.
The rules of :mod:`trihydro.rhino.rules` that used to differ between the two paths are
checked here on the plugin path too.
"""
from __future__ import annotations

import json
import os

import pytest
import rhino3dm as r3

from stubs import rhino_host
from stubs.docs3dm import SAMPLES, box_model, sample
from trihydro.errors import TrihydroError
from trihydro.hydro.payload import body_from_payload
from trihydro.rhino import document, file3dm, rules
from trihydro.units import PLAUSIBLE_SIZE, unit_hint


def samples_build():
    """samples/build.py (by path: pip's ``build`` package has the same name)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("samples_build",
                                                  os.path.join(SAMPLES, "build.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def plugin_payload(path, resolution, picked_names=()):
    """The plugin's payload and notes of a .3dm file opened as a live document."""
    with rhino_host() as Rhino:
        doc = Rhino.RhinoDoc.from_3dm(path)
        doc.Name = os.path.basename(path)         # RhinoDoc.Name: the file's name
        from trihydro_rhino import model
        from trihydro_rhino.settings import Settings
        picked = [o for o in doc.Objects if o.Attributes.Name in picked_names]
        items, notes = model.body_items(doc, picked)
        pay, more = model.payload(doc, items, Settings(resolution=resolution))
    return pay, notes + more


def headless_payload(path, resolution):
    return file3dm.payload_3dm(path, resolution=resolution)


def dumps(payload):
    return json.dumps(payload).encode("utf-8")


def model(units="Meters", tolerance=0.001):
    m = r3.File3dm()
    m.Settings.ModelUnitSystem = getattr(r3.UnitSystem, units)
    m.Settings.ModelAbsoluteTolerance = tolerance
    return m


def add(m, geom, layer, name=None, **user):
    a = r3.ObjectAttributes()
    a.LayerIndex = file3dm.ensure_layer(m, layer)
    if name:
        a.Name = name
    for k, v in user.items():
        a.SetUserString("trihydro." + k, str(v))
    if isinstance(geom, r3.Brep):
        return m.Objects.AddBrep(geom, a)
    return m.Objects.AddSurface(geom, a)


def box(lo, hi):
    return r3.Brep.CreateFromBoundingBox(r3.BoundingBox(r3.Point3d(*lo), r3.Point3d(*hi)))


def half_wigley_model(path, units="Millimeters"):
    """A half Wigley hull (a bare NURBS surface and a trimmed deck) in millimetres, an ama
    on one side, a tank with a fluid, and a design draft."""
    b = samples_build()
    WIGLEY, line, polycurve, trimmed_plane, wigley_side = (
        b.WIGLEY, b.line, b.polycurve, b.trimmed_plane, b.wigley_side)
    s = 1.0 / file3dm.UNIT_METRES[units]
    p = {k: v * s for k, v in WIGLEY.items()}
    m = model(units, 0.001 * s)
    port = wigley_side(p["L"], p["B"], p["T"], p["D"], 1.0)
    deck = trimmed_plane((0, 0, p["D"]), (0, 0, 1), polycurve(
        [port.IsoCurve(0, 1.0), line((p["L"], 0, p["D"]), (0, 0, p["D"]))]))
    add(m, port, "Hull", "Half")
    add(m, deck, "Hull", "Half")
    add(m, box((10 * s, 8 * s, 0), (30 * s, 10 * s, 6 * s)), "Hull", "Ama")
    add(m, box((20 * s, -0.5 * s, 0.5 * s), (24 * s, 0.5 * s, 1.5 * s)), "Tanks", "WB",
        density=1.025, permeability=0.95)
    m.Strings["trihydro.design_draft"] = "%r" % (0.9 * WIGLEY["T"])
    m.Strings["trihydro.lightship.mass"] = "100"
    assert m.Write(str(path), 8)
    return str(path)


# ---------------------------------------------------------------------------------------
# The payload-equality test

@pytest.mark.parametrize("name", ["trimaran", "semisub", "buoy"])
def test_samples_give_byte_identical_payloads(name):
    path = sample(name)
    head, head_notes = headless_payload(path, "coarse")
    plug, plug_notes = plugin_payload(path, "coarse")
    assert dumps(head) == dumps(plug)
    assert head_notes == plug_notes
    assert head["components"] and head["source"] == name + ".3dm"


def test_half_hull_in_millimetres_gives_byte_identical_payloads(tmp_path):
    """Mirroring, the weld tolerance, the tank's fluid, a bare surface and millimetres:
    everything that used to differ between the two paths."""
    path = half_wigley_model(tmp_path / "half.3dm")
    head, head_notes = headless_payload(path, None)
    plug, plug_notes = plugin_payload(path, None)
    assert dumps(head) == dumps(plug)
    assert head_notes == plug_notes
    assert head["units"] == "mm"
    assert any("half hull" in n for n in plug_notes)              # mirrored in the plugin
    assert any("mirror=True" in n for n in plug_notes)            # the ama left alone
    tank = [c for c in plug["components"] if c["role"] == "tank"][0]
    assert tank["density"] == 1.025 and tank["permeability"] == 0.95
    # The headless Body is the plugin's payload in metres.
    body = file3dm.load_3dm(path)
    again = body_from_payload(plug, source=plug["source"])
    assert [c.name for c in body.components] == [c.name for c in again.components]
    for a, b in zip(body.components, again.components):
        assert (a.vertices == b.vertices).all() and (a.faces == b.faces).all()
    assert body.volume() == again.volume()


def test_picked_objects_follow_the_same_rules(tmp_path):
    """On the plugin path a picked object is a hull unless it has a role of its own; the
    tanks come along by role; objects not picked are left out."""
    path = str(tmp_path / "box.3dm")
    box_model(path)
    pay, notes = plugin_payload(path, "coarse", picked_names=("Box hull",))
    assert [c["role"] for c in pay["components"]] == ["hull", "tank"]
    with rhino_host() as Rhino:
        doc = Rhino.RhinoDoc.from_3dm(path)
        from trihydro_rhino import model
        tank = [o for o in doc.Objects if o.Attributes.Name == "WB1"][0]
        with pytest.raises(TrihydroError, match="no hull"):
            model.body_items(doc, [tank])                   # a tank stays a tank
        for o in doc.Objects:
            o.Attributes.LayerIndex = doc.Layers.Add(_layer(Rhino, "Other"))
        items, notes = model.body_items(doc, [tank])          # no role: picked, so a hull
    assert [(it.name, it.role) for it in items] == [("WB1", "hull")]


def _layer(Rhino, name):
    ly = Rhino.DocObjects.Layer()
    ly.Name = name
    return ly


# ---------------------------------------------------------------------------------------
# The rules that used to differ, now on both paths

def _doc_with(tmp_path, *objects, strings=None):
    m = model()
    for geom, layer, name, user in objects:
        add(m, geom, layer, name, **user)
    for k, v in (strings or {}).items():
        m.Strings[k] = v
    path = str(tmp_path / "doc.3dm")
    assert m.Write(path, 8)
    return path


HULL = (box((0, -5, 0), (40, 5, 6)), "Hull", "Box", {})


def test_conflicting_tank_densities_are_an_error_on_both_paths(tmp_path):
    path = _doc_with(tmp_path, HULL,
                     (box((10, -1, 1), (12, 1, 2)), "Tanks", "WB", {"density": 1.025}),
                     (box((12, -1, 1), (14, 1, 2)), "Tanks", "WB", {"density": 0.85}))
    for run in (headless_payload, plugin_payload):
        with pytest.raises(TrihydroError, match=r'trihydro.density = 0.85, but another object '
                                                r'of component "WB" says 1.025'):
            run(path, "coarse")


def test_design_draft_open_hull_is_an_error_on_both_paths(tmp_path):
    b = samples_build()
    p, wigley_side = b.WIGLEY, b.wigley_side
    port = wigley_side(p["L"], p["B"], p["T"], p["D"], 1.0)
    stbd = wigley_side(p["L"], p["B"], p["T"], p["D"], -1.0)
    # No deck: the hull is open along the sheer, above the design draft: allowed ...
    path = _doc_with(tmp_path, (port, "Hull", "W", {}), (stbd, "Hull", "W", {}),
                     strings={"trihydro.design_draft": "%r" % p["T"]})
    for run in (headless_payload, plugin_payload):
        pay, notes = run(path, "coarse")
        assert any("naked edges" in n for n in notes)
    # ... but a design draft above the sheer is an error, on both paths alike.
    path = _doc_with(tmp_path, (port, "Hull", "W", {}), (stbd, "Hull", "W", {}),
                     strings={"trihydro.design_draft": "%r" % (p["D"] + 1.0)})
    msgs = []
    for run in (headless_payload, plugin_payload):
        with pytest.raises(TrihydroError, match="is open below the waterplane") as e:
            run(path, "coarse")
        msgs.append(str(e.value))
    assert msgs[0] == msgs[1]


def test_drawing_layers_are_never_part_of_the_body(tmp_path):
    """A TriHydro layer wins over user text, headless and in the plugin."""
    path = _doc_with(tmp_path, HULL,
                     (box((0, 0, 10), (1, 1, 11)), "TriHydro::Waterlines", "WL",
                      {"role": "hull"}))
    for run in (headless_payload, plugin_payload):
        pay, _ = run(path, "coarse")
        assert [c["name"] for c in pay["components"]] == ["Box"]


# ---------------------------------------------------------------------------------------
# Rules and records on their own

def test_role_rules():
    assert rules.role_of("Ship::Hulls::Port") == "hull"
    assert rules.role_of("Hull::Tanks") == "tank"                  # the deepest level wins
    assert rules.role_of("Default", {"trihydro.role": "Tank"}) == "tank"
    assert rules.role_of("Tanks", {"TriHydro.Role": "ignore"}) == "ignore"
    assert rules.role_of("TriHydro::GZ", {"trihydro.role": "hull"}) == "ignore"
    assert rules.role_of("Default") is None
    assert rules.role_of("Default", default="hull") == "hull"
    with pytest.raises(TrihydroError, match=r'"x": user text trihydro.role = \'keel\''):
        rules.role_of("Hull", {"trihydro.role": "keel"}, where='"x"')
    assert rules.is_downflooding_layer("Deck::Downflooding points")
    assert not rules.is_downflooding_layer("TriHydro::Downflooding")


def test_user_text_rules():
    assert rules.parse_user_value(" 1.5 ") == 1.5
    assert rules.parse_user_value("35.78, 0; 7.5") == [35.78, 0.0, 7.5]
    assert rules.parse_user_value("fuel oil") == "fuel oil"
    assert rules.merge_user_text({"A": "1"}, {"a": "2", "b": "3"}) == {"a": "1", "b": "3"}
    assert rules.permeability("0.95", "w") == 0.95
    with pytest.raises(TrihydroError, match=r"w: trihydro.permeability = 1.5 must be in"):
        rules.permeability("1.5", "w")
    with pytest.raises(TrihydroError, match=r"w: user text trihydro.density = 'x' is not"):
        rules.user_number("x", rules.KEY_DENSITY, "w")
    assert rules.weld_tolerance(100.0, None) == pytest.approx(1e-5)
    assert rules.weld_tolerance(100.0, 0.001) == 0.001


def test_group_items_records():
    geometry = r3
    b1, b2 = box((0, 0, 0), (1, 1, 1)), box((1, 0, 0), (2, 1, 1))
    groups = document.group_items(
        [document.Item(b1, "hull", "H", "Hull", "a", id="1"),
         {"geometry": b2, "role": "hull", "name": "H", "layer": "Hull", "label": "b"},
         {"geometry": b2, "role": "tank", "name": "T", "density": "0.85"},
         {"geometry": b2, "role": "ignore", "name": "I"}], geometry, "src")
    assert [g.key for g in groups] == [("hull", "Hull", "H"), ("tank", "", "T")]
    assert [o[2] for o in groups[0].objects] == ["a", "b"]
    assert groups[1].density == 0.85 and groups[1].permeability is None
    with pytest.raises(TrihydroError, match="src: no hull"):
        document.group_items([{"geometry": b1, "role": "tank", "name": "T"}], geometry, "src")


def test_unit_hint_is_one_rule():
    lo, hi = PLAUSIBLE_SIZE
    assert unit_hint(0.5 * (lo + hi)) is None
    assert unit_hint(hi * 0.999) is None and unit_hint(lo * 1.001) is None
    huge = unit_hint(hi * 1.5, "Meters", 1.0, fix=lambda g: "use %s" % g)
    assert "huge" in huge and "millimetres (mm)" in huge and huge.endswith("use mm")
    # A 10 mm model in a millimetre document: its numbers (10) look like metres.
    tiny = unit_hint(0.01, "Millimeters", 1e-3)
    assert "tiny" in tiny and "(m)" in tiny


@pytest.mark.parametrize("word, flooded", [
    ("true", True), ("Yes", True), ("1", True), ("on", True), ("Y", True),
    ("false", False), ("No", False), ("0", False), ("OFF", False), ("n", False),
    ("open", None), ("ja", None), ("t", None), ("True.", None), ("wahr", None)])
def test_open_to_sea_takes_known_words_only(tmp_path, word, flooded):
    # Any word but true/yes/1/on/y meant "not open" in silence: the unsafe side.
    m = model()
    add(m, box((0, -2, 0), (10, 2, 3)), "Hull", "Box")
    add(m, box((0, -2, 0), (3, 2, 3)), "Compartment", "C1", open_to_sea=word)
    p = str(tmp_path / "ots.3dm")
    assert m.Write(p, 8)
    if flooded is None:
        with pytest.raises(TrihydroError) as e:
            file3dm.load_3dm(p)
        assert str(e.value) == (
            'ots.3dm: object "C1" on layer "Compartment": user text trihydro.open_to_sea = '
            '%r must be true or false (true/yes/1/on/y; or false/no/0/off/n)' % word)
    else:
        c1 = file3dm.load_3dm(p).component("C1")
        assert bool(c1.extra.get("open_to_sea")) is flooded


def test_document_keys_are_case_insensitive_and_the_design_draft_is_checked(tmp_path):
    def doc(strings):
        m = model()
        add(m, box((0, -2, 0), (10, 2, 3)), "Hull", "Box")
        for k, v in strings.items():
            m.Strings[k] = v
        p = str(tmp_path / "meta.3dm")
        assert m.Write(p, 8)
        return p
    # Capitalised keys were "not in the document": the light ship was reported missing.
    body = file3dm.load_3dm(doc({"Trihydro.Design_Draft": "1", "TriHydro.Lightship.Mass":
                                 "41", "TriHydro.Lightship.Cog": "5,0,1"}))
    assert body.meta["trihydro.design_draft"] == 1.0
    assert body.meta["trihydro.lightship.mass"] == 41.0
    assert body.meta["trihydro.lightship.cog"] == [5.0, 0.0, 1.0]
    class Doc:          # openNURBS merges such keys itself; another document may not
        Strings = [("trihydro.rho", "1"), ("TriHydro.Rho", "1.025")]
    with pytest.raises(TrihydroError) as e:
        document.document_meta(Doc(), "meta.3dm")
    assert str(e.value) == ("meta.3dm: document user text trihydro.rho and TriHydro.Rho "
                            "differ only in case: keep one")
    for text, shown in (("nan", "nan"), ("-1", "-1.0"), ("1 m", "'1 m'")):
        with pytest.raises(TrihydroError) as e:
            file3dm.load_3dm(doc({"trihydro.design_draft": text}))
        assert str(e.value) == ("meta.3dm: document user text trihydro.design_draft = %s is "
                                "not a finite draft of at least 0 (m above the model's "
                                "z = 0)" % shown)
