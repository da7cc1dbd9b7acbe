"""The .3dm loader and writer (rhino3dm): roles, units, joins, meta, bad input, drawing back."""
import json
import math
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "engine"))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "samples"))

import rhino3dm as r3  # noqa: E402  (a hard dependency: fail, never skip)

from trihydro.rhino import file3dm as io  # noqa: E402
from trihydro.errors import TrihydroError              # noqa: E402
from test_nurbs import upright                          # noqa: E402


def model(units="Meters"):
    m = r3.File3dm()
    m.Settings.ModelUnitSystem = getattr(r3.UnitSystem, units)
    m.Settings.ModelAbsoluteTolerance = 0.001
    return m


def add(m, geom, layer="Default", name=None, **user):
    a = r3.ObjectAttributes()
    a.LayerIndex = io.ensure_layer(m, layer)
    if name:
        a.Name = name
    for k, v in user.items():
        a.SetUserString("trihydro." + k, str(v))
    if isinstance(geom, r3.Brep):
        return m.Objects.AddBrep(geom, a)
    if isinstance(geom, r3.Mesh):
        return m.Objects.AddMesh(geom, a)
    if isinstance(geom, r3.Extrusion):
        return m.Objects.AddExtrusion(geom, a)
    if isinstance(geom, r3.Surface):
        return m.Objects.AddSurface(geom, a)
    return m.Objects.Add(geom, a)


def box(lo, hi):
    return r3.Brep.CreateFromBoundingBox(r3.BoundingBox(r3.Point3d(*lo), r3.Point3d(*hi)))


def save(m, tmp_path, name="m.3dm"):
    p = str(tmp_path / name)
    assert m.Write(p, 8)
    return p


def test_roles_names_joins_meta(tmp_path):
    from build import wigley_breps, WIGLEY
    m = model()
    # A hull made of separate NURBS surfaces on one layer with one name: one component.
    for b in wigley_breps(**WIGLEY):
        add(m, b, "Hull::Main", "Wigley")
    # A tank by user text, with a fluid.
    add(m, r3.Cylinder(r3.Circle(r3.Point3d(50, 0, 1), 1.0), 2.0).ToBrep(True, True),
        "Inside", "Fuel", role="tank", density=0.85, permeability=0.95)
    # A tank by its layer; an extrusion.
    ex = r3.Extrusion.CreateCylinderExtrusion(
        r3.Cylinder(r3.Circle(r3.Point3d(30, 0, 1), 0.5), 1.0), True, True)
    add(m, ex, "Tanks::Fresh water", "FW")
    # Ignored on request, no role, and a curve (not a body).
    add(m, box((0, 0, 20), (1, 1, 21)), "Hull", "Mast", role="ignore")
    add(m, box((0, 5, 20), (1, 6, 21)), "Reference", "Quay")
    m.Objects.AddCurve(r3.LineCurve(r3.Point3d(0, 0, 0), r3.Point3d(1, 0, 0)))
    m.Strings["trihydro.lightship.mass"] = "1400"
    m.Strings["trihydro.lightship.cog"] = "35.78, 0, 7.5"
    m.Strings["trihydro.vessel"] = "test"
    m.Strings["other.key"] = "x"
    body = io.load_3dm(save(m, tmp_path))
    names = {c.name: c for c in body.components}
    assert set(names) == {"Wigley", "Fuel", "FW"}
    w = names["Wigley"]
    assert w.role == "hull" and w.is_closed and w.extra["layer"] == "Hull::Main"
    assert len(w.extra["objects"]) == 3
    h = upright(w.vertices, w.faces, WIGLEY["T"])
    exact = 4 * WIGLEY["L"] * WIGLEY["B"] * WIGLEY["T"] / 9
    assert abs(h["V"] / exact - 1) < 5e-4 and len(h["loops"]) == 1
    f = names["Fuel"]
    assert f.role == "tank" and f.density == 0.85 and f.permeability == 0.95
    assert f.volume() == pytest.approx(2 * math.pi, rel=5e-4)
    assert names["FW"].role == "tank" and names["FW"].volume() == pytest.approx(0.25 * math.pi, rel=5e-4)
    assert body.meta["trihydro.lightship.mass"] == 1400.0
    assert body.meta["trihydro.lightship.cog"] == [35.78, 0.0, 7.5]
    assert body.meta["trihydro.vessel"] == "test" and "other.key" not in body.meta
    assert body.meta["units"] == "Meters"
    assert any('"Quay"' in n and "no role" in n for n in body.notes)
    assert not any("Mast" in n for n in body.notes if "no role" in n)


def test_units_are_converted_to_metres(tmp_path):
    m = model("Millimeters")
    add(m, box((0, 0, 0), (4000, 2000, 1000)), "Hull", "Box")
    body = io.load_3dm(save(m, tmp_path))
    c = body.components[0]
    assert c.volume() == pytest.approx(8.0, rel=1e-12)
    assert np.allclose(c.vertices.max(axis=0), [4, 2, 1])
    assert body.meta["metres_per_unit"] == 1e-3 and not body.notes
    m = model("Feet")
    add(m, box((0, 0, 0), (10, 10, 10)), "Hull")
    assert io.load_3dm(save(m, tmp_path, "ft.3dm")).volume() == pytest.approx(1000 * 0.3048 ** 3)


def test_layer_roles():
    assert io.role_from_layer("Hull") == "hull"
    assert io.role_from_layer("Ship::hulls::Port") == "hull"
    assert io.role_from_layer("Ship::Tanks::Ballast 1") == "tank"
    assert io.role_from_layer("Hull::Tanks") == "tank"         # the deepest level wins
    assert io.role_from_layer("TriHydro::Waterlines") == "ignore"
    assert io.role_from_layer("Default") is None and io.role_from_layer("") is None


def test_meshes_and_bare_surfaces(tmp_path):
    m = model()
    mesh = r3.Mesh()
    for p in [(0, 0, 0), (2, 0, 0), (2, 2, 0), (0, 2, 0), (0, 0, 2), (2, 0, 2), (2, 2, 2), (0, 2, 2)]:
        mesh.Vertices.Add(*p)
    for q in [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]:
        mesh.Faces.AddFace(*q)
    add(m, mesh, "Hull", "Mesh box")
    add(m, r3.Sphere(r3.Point3d(10, 0, 1), 1.0).ToNurbsSurface(), "Hull", "Ball")
    body = io.load_3dm(save(m, tmp_path))
    c = {c.name: c for c in body.components}
    assert c["Mesh box"].volume() == pytest.approx(8.0) and c["Mesh box"].is_closed
    assert c["Ball"].volume() == pytest.approx(4 / 3 * math.pi, rel=5e-4) and c["Ball"].is_closed


def test_loader_dispatch(tmp_path):
    from trihydro import load
    m = model()
    add(m, box((0, -1, 0), (4, 1, 2)), "Hull")
    body = load(save(m, tmp_path), resolution="coarse")
    assert body.volume() == pytest.approx(16.0)


# --------------------------------------------------------------------------------------
# Half hulls
# --------------------------------------------------------------------------------------

def half_wigley(m, layer="Hull", name="Half"):
    from build import wigley_side, trimmed_plane, polycurve, line, WIGLEY
    p = WIGLEY
    port = wigley_side(p["L"], p["B"], p["T"], p["D"], 1.0)
    deck = trimmed_plane((0, 0, p["D"]), (0, 0, 1), polycurve(
        [port.IsoCurve(0, 1.0), line((p["L"], 0, p["D"]), (0, 0, p["D"]))]))
    add(m, port, layer, name)
    add(m, deck, layer, name)
    return p


def test_half_hull_detected_and_mirrored(tmp_path):
    m = model()
    p = half_wigley(m)
    ama = box((10, 8, 3), (30, 10, 6))
    add(m, ama, "Hull", "Ama")
    path = save(m, tmp_path)
    body = io.load_3dm(path)
    c = {c.name: c for c in body.components}
    half = c["Half"]
    assert half.extra["mirrored"] and half.is_closed and half.vertices[:, 1].min() < -4
    exact = 4 * p["L"] * p["B"] * p["T"] / 9
    assert abs(upright(half.vertices, half.faces, p["T"])["V"] / exact - 1) < 5e-4
    assert any("half hull" in n for n in body.notes)
    assert any("mirror=True" in n for n in body.notes)       # the ama was left alone
    assert set(c) == {"Half", "Ama"}
    # mirror=True mirrors the ama too; mirror=False keeps the half open.
    both = io.load_3dm(path, mirror=True)
    assert {c.name for c in both.components} == {"Half", "Ama", "Ama (mirror)"}
    assert both.volume() == pytest.approx(body.volume() + 120.0)
    raw = io.load_3dm(path, mirror=False)
    h = [c for c in raw.components if c.name == "Half"][0]
    assert not h.is_closed and not h.extra["mirrored"]
    assert h.volume() < 0.6 * half.volume()


# --------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------

def test_not_a_3dm_file(tmp_path):
    p = tmp_path / "hull.3dm"
    p.write_text("solid nothing\nendsolid\n")
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(str(p))
    assert "hull.3dm" in str(e.value) and "not a Rhino .3dm file" in str(e.value)
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(str(tmp_path / "missing.3dm"))
    assert "no such file" in str(e.value)


def test_corrupt_file(tmp_path):
    m = model()
    add(m, box((0, 0, 0), (1, 1, 1)), "Hull")
    good = save(m, tmp_path)
    data = open(good, "rb").read()
    bad = tmp_path / "cut.3dm"
    bad.write_bytes(data[:len(data) // 3])
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(str(bad))
    assert "cut.3dm" in str(e.value) and "corrupt" in str(e.value)


def test_empty_document(tmp_path):
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(save(model(), tmp_path, "empty.3dm"))
    assert "empty.3dm" in str(e.value) and "empty" in str(e.value)


def test_no_hull_lists_what_the_file_holds(tmp_path):
    m = model()
    add(m, box((0, 0, 0), (1, 1, 1)), "Tanks", "T1")
    add(m, box((2, 0, 0), (3, 1, 1)), "Layer 01", "Thing")
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(save(m, tmp_path, "nohull.3dm"))
    msg = str(e.value)
    assert "nohull.3dm" in msg and "no object has the role hull" in msg
    assert '"T1" (Brep on layer "Tanks", role tank from layer)' in msg
    assert '"Thing" (Brep on layer "Layer 01", no role)' in msg


@pytest.mark.parametrize("units", ["CustomUnits", "None"])
def test_unusable_units(tmp_path, units):
    m = model(units)
    add(m, box((0, 0, 0), (1, 1, 1)), "Hull")
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(save(m, tmp_path, "u.3dm"))
    assert "u.3dm" in str(e.value) and "units" in str(e.value)


def test_bad_user_text(tmp_path):
    m = model()
    add(m, box((0, 0, 0), (1, 1, 1)), "Default", "X", role="boat")
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(save(m, tmp_path))
    assert 'object "X"' in str(e.value) and "'boat'" in str(e.value)
    m = model()
    add(m, box((0, 0, 0), (1, 1, 1)), "Hull")
    add(m, box((0, 0, 0), (1, 1, 1)), "Tanks", "T", density="heavy")
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(save(m, tmp_path, "d.3dm"))
    assert "trihydro.density" in str(e.value) and "not a number" in str(e.value)


def test_open_polysurface_below_the_waterline(tmp_path):
    """A hull whose bottom is missing: the message names the edge and where it is."""
    from build import nurbs_surface
    m = model()
    # Four walls and a deck of a 10 x 4 x 3 box, as separate surfaces; no bottom.
    c = [(0, -2, 0), (10, -2, 0), (10, 2, 0), (0, 2, 0)]
    for i in range(4):
        a, b = c[i], c[(i + 1) % 4]
        wall = nurbs_surface(np.array([[a, (a[0], a[1], 3)], [b, (b[0], b[1], 3)]], float), 1, 1)
        add(m, wall, "Hull", "Leaky")
    deck = nurbs_surface(np.array([[(0, -2, 3), (0, 2, 3)], [(10, -2, 3), (10, 2, 3)]], float), 1, 1)
    add(m, deck, "Hull", "Leaky")
    path = save(m, tmp_path, "leaky.3dm")
    body = io.load_3dm(path)                              # no design draft: a note
    leaky = body.components[0]
    assert not leaky.is_closed
    assert any("naked edges" in n and "z 0 to 0" in n for n in body.notes)
    from trihydro.nurbs.sampler import check_watertight
    from trihydro.geometry.plane import Plane
    with pytest.raises(TrihydroError) as e:
        check_watertight(leaky, Plane.from_draft(1.5))
    msg = str(e.value)
    assert 'component "Leaky"' in msg and "edge" in msg and "below the waterplane" in msg
    assert "(0, -2, 0)" in msg or "(10, -2, 0)" in msg or "(0, 2, 0)" in msg or "(10, 2, 0)" in msg
    # A mesh edge of the component maps back to the Brep edge it came from.
    from trihydro.nurbs.sampler import naked_edge_at
    from trihydro.geometry.topology import mesh_edges
    E, cnt, _ = mesh_edges(leaky.faces)
    a, b = E[cnt == 1][0]
    ne = naked_edge_at(leaky, 0.5 * (leaky.vertices[a] + leaky.vertices[b]), tol=1e-9)
    assert ne is not None and ne.object == "Leaky" and ne.edge >= 0 and ne.zmax == 0.0
    # With a design draft in the document, loading itself stops.
    m.Strings["trihydro.design_draft"] = "1.5"
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(save(m, tmp_path, "leaky2.3dm"))
    assert 'hull "Leaky" is open below the waterplane' in str(e.value)
    assert "1.5 below the waterplane" in str(e.value)


def test_huge_coordinates_suggest_a_unit(tmp_path):
    m = model("Meters")
    add(m, box((0, -6000, 0), (100000, 6000, 8000)), "Hull", "Barge in mm")
    body = io.load_3dm(save(m, tmp_path, "mm.3dm"), resolution="coarse")
    assert any("huge" in n and "mm" in n and "Millimeters" in n for n in body.notes)
    m = model("Millimeters")
    add(m, box((0, 0, 0), (1, 1, 1)), "Hull", "Tiny")
    body = io.load_3dm(save(m, tmp_path, "tiny.3dm"))
    assert any("tiny" in n and "Meters" in n for n in body.notes)


# --------------------------------------------------------------------------------------
# Writing back
# --------------------------------------------------------------------------------------

def test_draw_back_and_replace(tmp_path):
    m = model("Millimeters")
    add(m, box((0, 0, 0), (1000, 1000, 1000)), "Hull", "Box")
    idx = io.ensure_layer(m, "TriHydro::Waterlines")
    assert m.Layers[idx].FullPath == "TriHydro::Waterlines"
    assert io.ensure_layer(m, "TriHydro::Waterlines") == idx          # no duplicate
    assert tuple(m.Layers[idx].Color)[:3] == io.LAYER_COLOURS["Waterlines"][:3]
    loop = [(0, 0, 0.5), (1, 0, 0.5), (1, 1, 0.5), (0, 1, 0.5)]          # metres

    def draw():
        io.clear_layer(m, "TriHydro")
        io.add_polyline(m, loop, "TriHydro::Waterlines", name="WL 0.5",
                        user_text={"quantity": "waterline", "draft": 0.5, "units": "m"},
                        closed=True)
        io.add_points(m, [(0.5, 0.5, 0.25)], "TriHydro::Centres", name="B",
                      user_text={"quantity": "centre of buoyancy"})
        io.add_text_dot(m, "T = 0.50 m", (1, 1, 0.5), "TriHydro::Labels")

    draw()
    draw()                                            # re-running replaces
    path = str(tmp_path / "drawn.3dm")
    io.save_3dm_atomic(m, path)
    g = r3.File3dm.Read(path)
    paths = io.layer_paths(g)
    objs = [(paths[o.Attributes.LayerIndex], o) for o in g.Objects]
    on = [p for p, _ in objs]
    assert on.count("TriHydro::Waterlines") == 1 and on.count("TriHydro::Centres") == 1
    assert on.count("TriHydro::Labels") == 1 and on.count("Hull") == 1
    wl = [o for p, o in objs if p == "TriHydro::Waterlines"][0]
    ut = dict(wl.Attributes.GetUserStrings())
    assert ut["trihydro.quantity"] == "waterline" and ut["trihydro.draft"] == "0.5"
    assert ut["trihydro.units"] == "m" and wl.Attributes.Name == "WL 0.5"
    pl = wl.Geometry.ToPolyline()
    pts = [pl[i] for i in range(pl.Count)]
    assert pl.Count == 5 and pts[1].X == pytest.approx(1000.0)      # metres -> mm
    # The drawn objects do not disturb loading.
    body = io.load_3dm(path)
    assert [c.name for c in body.components] == ["Box"] and not body.notes
    assert io.clear_layer(m, "TriHydro") == 3 and io.clear_layer(m, "Nope") == 0


def test_save_atomic(tmp_path):
    m = model()
    add(m, box((0, 0, 0), (1, 1, 1)), "Hull")
    path = tmp_path / "a.3dm"
    io.save_3dm_atomic(m, str(path))
    os.chmod(str(path), 0o640)
    io.save_3dm_atomic(m, str(path))                  # over an existing file
    assert (os.stat(str(path)).st_mode & 0o777) == 0o640
    assert sorted(os.listdir(str(tmp_path))) == ["a.3dm"]      # no temp file left
    assert io.load_3dm(str(path)).volume() == pytest.approx(1.0)

    class Broken:
        def Write(self, p, v):
            open(p, "wb").write(b"half")
            return False
    with pytest.raises(TrihydroError):
        io.save_3dm_atomic(Broken(), str(path))
    assert sorted(os.listdir(str(tmp_path))) == ["a.3dm"]
    assert io.load_3dm(str(path)).volume() == pytest.approx(1.0)      # untouched


def test_kernel_names_the_brep_edge_of_a_leak(tmp_path):
    """The kernel's "open edges under the waterline" names the Brep edge too."""
    from build import nurbs_surface
    from trihydro import hydrostatics
    m = model()
    c = [(0, -2, 0), (10, -2, 0), (10, 2, 0), (0, 2, 0)]
    for i in range(4):
        a, b = c[i], c[(i + 1) % 4]
        wall = nurbs_surface(np.array([[a, (a[0], a[1], 3)], [b, (b[0], b[1], 3)]], float), 1, 1)
        add(m, wall, "Hull", "Leaky")
    deck = nurbs_surface(np.array([[(0, -2, 3), (0, 2, 3)], [(10, -2, 3), (10, 2, 3)]], float), 1, 1)
    add(m, deck, "Hull", "Leaky")
    body = io.load_3dm(save(m, tmp_path, "leaky.3dm"))
    with pytest.raises(TrihydroError) as e:
        hydrostatics(body, draft=1.0)
    msg = str(e.value)
    assert "open edges are under the waterline" in msg and '"Leaky"' in msg
    assert "the first is on" in msg and "edge" in msg.split("the first is on")[1]


def test_tank_shell_gives_an_inner_shell_of_a_3dm_mesh_the_tank_role(tmp_path):
    # A mesh object holding a 72 m³ box and, inside it, a 12 m³ box wound outward: as in
    # a mesh file, an error that names the shell, unless --tank-shell gives its role.
    from test_topology import hollow_box
    from trihydro import hydrostatics, load
    from trihydro.errors import TrihydroError
    from conftest import run_cli
    v, f = hollow_box(inner_outward=True)
    m = model()
    mesh = r3.Mesh()
    for p in v:
        mesh.Vertices.Add(float(p[0]), float(p[1]), float(p[2]))
    for t in f:
        mesh.Faces.AddFace(int(t[0]), int(t[1]), int(t[2]))
    add(m, mesh, "Hull", "Hollow")
    path = save(m, tmp_path, "hollow.3dm")
    with pytest.raises(TrihydroError, match=r"shell 1 \(12 m³.*--tank-shell NAME=1"):
        load(path)
    for tanks in (["inner=1"], ["inner=Hollow:1"]):
        body = load(path, tanks=tanks)
        assert [(c.name, c.role) for c in body.components] == [("Hollow", "hull"),
                                                               ("inner", "tank")]
        assert body.tanks[0].volume() == pytest.approx(12.0, abs=1e-12)
        assert hydrostatics(body, draft=2.9).volume == pytest.approx(6 * 4 * 2.9, abs=1e-9)
    with pytest.raises(TrihydroError, match=r"--tank-shell names component 'Hul'; the file "
                       r'holds "Hollow"'):
        load(path, tanks=["inner=Hul:1"])
    r = run_cli("hydrostatics", path, "--draft", "2.9", "--format", "json",
                "--tank-shell", "inner=1")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["rows"][0]["volume"] == pytest.approx(6 * 4 * 2.9, abs=1e-9)


def _block_model(placements, nested=False):
    """A 10 x 4 x 3 box hull on layer Hull and a block "ama" (a box at y 5..9 in the
    definition) placed at each y shift in ``placements``; ``nested``: the placed block
    holds the ama block (shifted 1 m up) instead."""
    m = model()
    h = io.ensure_layer(m, "Hull")
    add(m, box((0, -2, 0), (10, 2, 3)), "Hull", "Box")

    def attrs(name):
        a = r3.ObjectAttributes()
        a.LayerIndex = h
        a.Name = name
        return a
    idx = m.InstanceDefinitions.Add("ama", "", "", "", r3.Point3d(0, 0, 0),
                                    (box((0, 5, 0), (10, 9, 3)),), (attrs("Ama"),))
    idef = m.InstanceDefinitions.FindIndex(idx)
    if nested:
        inner = r3.InstanceReference(idef.Id, r3.Transform.Translation(0, 0, 1))
        idx = m.InstanceDefinitions.Add("outer", "", "", "", r3.Point3d(0, 0, 0), (inner,),
                                        (attrs("Outer"),))
        idef = m.InstanceDefinitions.FindIndex(idx)
    for dy in placements:
        m.Objects.AddInstanceObject(
            r3.InstanceReference(idef.Id, r3.Transform.Translation(0, dy, 0)),
            attrs("Ama inst"))
    return m


def test_block_instances_float_as_drawn_and_definitions_never_count(tmp_path):
    from conftest import run_cli as run
    from trihydro.hydro.kernel import hydrostatics
    # Two amas placed at y 10..14 and -14..-10: V 120 at draft 1, TCB 0 (the definition's
    # own geometry at y 5..9 was counted and the instances skipped: V 80, TCB 3.5).
    p = save(_block_model([5.0, -19.0]), tmp_path, "two.3dm")
    body = io.load_3dm(p)
    assert sorted(c.name for c in body.components) == ["Ama #1", "Ama #2", "Box"]
    h = hydrostatics(body, draft=1.0)
    assert h.volume == pytest.approx(120.0, rel=1e-9)
    assert abs(h.tcb) < 1e-9
    r = run("hydrostatics", p, "--draft", "1", "--format", "json")
    assert r.returncode == 0, r.stderr
    row = json.loads(r.stdout)["rows"][0]
    assert row["volume"] == pytest.approx(120.0) and abs(row["tcb"]) < 1e-9
    # A block defined and never placed adds nothing.
    body = io.load_3dm(save(_block_model([]), tmp_path, "none.3dm"))
    assert [c.name for c in body.components] == ["Box"]
    assert hydrostatics(body, draft=1.0).volume == pytest.approx(40.0, rel=1e-9)
    # Nested: the outer block's transform after the inner one's (z + 1, then y - 19).
    body = io.load_3dm(save(_block_model([-19.0], nested=True), tmp_path, "nest.3dm"))
    ama = next(c for c in body.components if c.name == "Ama")
    lo, hi = ama.vertices.min(axis=0), ama.vertices.max(axis=0)
    assert lo.tolist() == pytest.approx([0, -14, 1]) and hi.tolist() == pytest.approx(
        [10, -10, 4])


def test_hidden_objects_and_off_layers_are_left_out_with_a_note(tmp_path):
    from trihydro.hydro.kernel import hydrostatics
    # As RhinoCommon's doc.Objects (the plugin's document) leaves them out.
    m = model()
    add(m, box((0, -2, 0), (10, 2, 3)), "Hull", "Box")
    add(m, box((0, -2, 0), (30, 2, 3)), "Hull old", "Old")
    m.Layers[io.find_layer(m, "Hull old")].Visible = False
    add(m, box((0, -2, 3), (10, 2, 6)), "Hull", "Box")
    hid = m.Objects.FindId(add(m, box((20, -2, 0), (30, 2, 3)), "Hull", "Ghost"))
    hid.Attributes.Visible = False
    io.ensure_layer(m, "Parent::Hull child")
    add(m, box((40, -2, 0), (50, 2, 3)), "Parent::Hull child", "Child")
    m.Layers[io.find_layer(m, "Parent")].Visible = False
    p = save(m, tmp_path)
    body = io.load_3dm(p)
    assert [c.name for c in body.components] == ["Box"]
    assert hydrostatics(body, draft=1.0).volume == pytest.approx(40.0, rel=1e-9)
    said = [n for n in body.notes if "left out" in n]
    assert len(said) == 1, body.notes
    assert ('3 hidden objects or objects on layers that are off were left out' in said[0]
            and '"Old" (layer "Hull old" off)' in said[0]
            and '"Ghost" (layer "Hull", hidden)' in said[0]
            and '"Child" (layer "Parent::Hull child" off)' in said[0]), said


def test_downflooding_points_hidden_or_in_clouds_get_a_note(tmp_path):
    m = model()
    add(m, box((0, -2, 0), (10, 2, 3)), "Hull", "Box")
    add(m, r3.Point(r3.Point3d(5, 0, 4)), "Downflooding", "vent")
    add(m, r3.Point(r3.Point3d(5, 0, 3.1)), "Downflooding old", "old vent")
    m.Layers[io.find_layer(m, "Downflooding old")].Visible = False
    add(m, r3.PointCloud([r3.Point3d(1, 0, 3.5)]), "Downflooding", "cloud")
    body = io.load_3dm(save(m, tmp_path))
    assert [d["name"] for d in body.meta["downflooding"]] == ["vent"]
    assert any('m.3dm: 1 downflooding points that are hidden or on layers that are off '
               'were left out' in n and '"old vent"' in n for n in body.notes), body.notes
    assert any('1 point clouds on a Downflooding layer were not used: "cloud"' in n
               for n in body.notes), body.notes


def test_closed_breps_of_one_name_that_touch_are_touching_shells(tmp_path):
    """G15j: two closed boxes of one name touching face to face were refused ("3
    non-manifold edges") after a false "5 of its 6 faces ... were flipped" note; Rhino's
    Join joins naked edges only, so they are two closed shells, as under two names."""
    from trihydro import hydrostatics as hs
    got = {}
    for names in (("Two", "Two"), ("A", "B")):
        m = model()
        add(m, box((0, -2, 0), (5, 2, 3)), "Hull", names[0])
        add(m, box((5, -2, 0), (10, 2, 3)), "Hull", names[1])
        body = io.load_3dm(save(m, tmp_path, "%s.3dm" % names[0]))
        assert not any("flipped" in n for n in body.notes), body.notes
        r = [hs(body, draft=t) for t in (1.0, 2.5)]
        got[names[0]] = [(x.volume, x.lcb, x.vcb, x.waterplane_area) for x in r]
    assert got["Two"][0] == pytest.approx((40.0, 5.0, 0.5, 40.0), rel=1e-12)
    assert got["Two"][1][0] == pytest.approx(100.0, rel=1e-12)
    for a, b in zip(got["Two"], got["A"]):
        assert a == pytest.approx(b, rel=1e-12)


def test_a_document_tolerance_on_the_scale_of_the_model_is_named(tmp_path):
    """G15i: a 2 m absolute tolerance on a 10 x 4 x 3 m box (or Rhino's 0.001 units in a
    nautical-mile document) welded it flat, and the error blamed cancelling triangles."""
    from conftest import run_cli as run
    for units, s, tol, want in (
            ("Meters", 1.0, 2.0, "the document's absolute tolerance, 2 Meters (2 m), is 18 % "
                                 'of component "Box" (11.18 m across)'),
            ("NauticalMiles", 1 / 1852.0, 0.001,
             "the document's absolute tolerance, 0.001 NauticalMiles (1.852 m), is 17 % of "
             'component "Box" (11.18 m across)')):
        m = model(units)
        m.Settings.ModelAbsoluteTolerance = tol
        add(m, box((0, -2 * s, 0), (10 * s, 2 * s, 3 * s)), "Hull", "Box")
        r = run("hydrostatics", save(m, tmp_path), "--draft", "1")
        assert r.returncode == 2 and want in r.stderr, r.stderr
        assert "weld the component flat; set a smaller absolute tolerance" in r.stderr
        assert "cancels" not in r.stderr and r.stderr.count("\n") == 1
    m.Settings.ModelAbsoluteTolerance = 1e-7                 # fine with a small one
    r = run("hydrostatics", save(m, tmp_path), "--draft", "1", "--format", "json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["rows"][0]["volume"] == pytest.approx(40.0, rel=1e-9)


def test_two_downflooding_points_of_one_name_are_named_with_file_and_layers(tmp_path):
    """G15k: "downflooding points: duplicate names vent" named neither file nor layer
    (and ``draw`` took both points in silence)."""
    from conftest import run_cli as run
    m = model()
    add(m, box((0, -2, 0), (10, 2, 3)), "Hull", "Box")
    add(m, r3.Point(r3.Point3d(2, 0, 4)), "Downflooding", "vent")
    add(m, r3.Point(r3.Point3d(8, 1, 4)), "Decks::Downflooding aft", "vent")
    p = save(m, tmp_path)
    want = ('m.3dm: two downflooding points are named "vent": the point object at (2, 0, 4) m '
            'on layer "Downflooding" and the point object at (8, 1, 4) m on layer '
            '"Decks::Downflooding aft"; theta_f names the opening that floods first, so each '
            'name must be unique: rename one')
    with pytest.raises(TrihydroError) as e:
        io.load_3dm(p)
    assert str(e.value) == want
    for cmd in (["gz", "--mass", "41", "--cog", "5,0,1.5"],
                ["draw", "--equilibrium", "41,5,0,1.5", "-o", str(tmp_path / "o.3dm")]):
        r = run(cmd[0], p, *cmd[1:])
        assert r.returncode == 2 and r.stderr == "trihydro: error: %s\n" % want, r.stderr
    # An unnamed point is numbered; a named one of that number is the same clash.
    m = model()
    add(m, box((0, -2, 0), (10, 2, 3)), "Hull", "Box")
    add(m, r3.Point(r3.Point3d(2, 0, 4)), "Downflooding")
    add(m, r3.Point(r3.Point3d(8, 1, 4)), "Downflooding", "point 1")
    with pytest.raises(TrihydroError, match=r'named "point 1": the point object at '
                       r'\(2, 0, 4\) m on layer "Downflooding" \(unnamed, numbered\)'):
        io.load_3dm(save(m, tmp_path))


def test_the_document_resolution_is_read_by_every_loader(tmp_path):
    from conftest import run_cli as run
    m = model()
    add(m, r3.Sphere(r3.Point3d(0, 0, 2.5), 2.5).ToBrep(), "Hull", "Ball")
    plain = save(m, tmp_path, "plain.3dm")
    m.Strings["trihydro.resolution"] = "coarse"
    coarse = save(m, tmp_path, "coarse.3dm")

    def volume(*argv):
        r = run("hydrostatics", *argv, "--draft", "2.5", "--format", "json")
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)["rows"][0]["volume"], r.stderr
    v_doc, err = volume(coarse)
    assert v_doc == volume(plain, "--resolution", "coarse")[0] != volume(plain)[0]
    assert "overrides" not in err
    v, err = volume(coarse, "--resolution", "default")
    assert v == volume(plain)[0]
    assert ("trihydro: note: --resolution overrides the document text trihydro.resolution "
            "= coarse of coarse.3dm") in err
    # The same sampling typed again overrides nothing: no note (findingsH H4).
    v, err = volume(coarse, "--resolution", "coarse")
    assert v == v_doc and "overrides" not in err
    # --max-triangles alone keeps the document's sampling.
    assert volume(coarse, "--max-triangles", "4000000")[0] == v_doc
    m.Strings["trihydro.resolution"] = "grainy"
    r = run("hydrostatics", save(m, tmp_path, "bad.3dm"), "--draft", "1")
    assert r.returncode == 2
    assert r.stderr.startswith("trihydro: error: bad.3dm: document user text "
                               "trihydro.resolution = 'grainy': resolution: cannot read"), \
        r.stderr
