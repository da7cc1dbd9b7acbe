"""Bad input: one clear message naming the file, the component and the place."""
import json
import logging

import numpy as np
import pytest
import trimesh

from conftest import make_body
from trihydro import Body, Component, TrihydroError, hydrostatics, load, upright_table
from trihydro.geometry import shapes
from trihydro.io.loaders import body_from_payload


def write_stl(path, v, f):
    trimesh.Trimesh(v, f, process=False).export(str(path))
    return str(path)


def test_missing_file(tmp_path):
    with pytest.raises(TrihydroError, match=r"nothere\.stl: no such file"):
        load(str(tmp_path / "nothere.stl"))


def test_unknown_format(tmp_path):
    p = tmp_path / "hull.xyz"
    p.write_text("1 2 3\n")
    with pytest.raises(TrihydroError, match=r"hull\.xyz: unknown model format '\.xyz'"):
        load(str(p))


def test_corrupt_mesh_file(tmp_path):
    p = tmp_path / "broken.ply"
    p.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 99\n\x00\x01garbage")
    with pytest.raises(TrihydroError, match=r"broken\.ply: cannot read"):
        load(str(p))


def test_corrupt_json(tmp_path):
    p = tmp_path / "payload.json"
    p.write_text('{"units": "m", "components": [')
    with pytest.raises(TrihydroError, match=r"payload\.json: not valid JSON \(line 1"):
        load(str(p))


def test_empty_mesh():
    with pytest.raises(TrihydroError, match=r'component "deck": the mesh is empty'):
        Component("deck", "hull", np.zeros((0, 3)), np.zeros((0, 3), int))
    with pytest.raises(TrihydroError, match=r'components\[0\] \("a"\): the mesh is empty'):
        body_from_payload({"units": "m", "components": [{"name": "a", "vertices": [],
                                                          "faces": []}]}, source="p.json")


def test_nan_coordinates():
    v, f = shapes.box(2, 2, 2)
    v[3, 1] = np.nan
    with pytest.raises(TrihydroError, match=r'component "h": 1 vertices have NaN or infinite '
                                            r'coordinates \(first: vertex 3'):
        Component("h", "hull", v, f)
    v[3, 1] = np.inf
    with pytest.raises(TrihydroError, match="NaN or infinite"):
        Component("h", "hull", v, f)


def test_open_edges_under_water_are_an_error_and_name_the_place(tmp_path):
    v, f = shapes.box(10, 4, 3, n=(2, 2, 2))
    bottom = np.all(v[f][:, :, 2] == 0.0, axis=1)
    body = load(write_stl(tmp_path / "nobottom.stl", v, f[~bottom]))
    with pytest.raises(TrihydroError, match=r'nobottom\.stl: \d+ open edges are under the '
                                            r'waterline in component\(s\) "nobottom", for '
                                            r'example at \('):
        hydrostatics(body, draft=1.0)
    with pytest.raises(TrihydroError, match="open edges are under the waterline"):
        upright_table(body, [1.0, 2.0])


def test_open_edges_above_water_are_a_note(tmp_path, caplog):
    v, f = shapes.box(10, 4, 3, n=(2, 2, 2))
    top = np.all(v[f][:, :, 2] == 3.0, axis=1)
    with caplog.at_level(logging.WARNING, logger="trihydro"):
        body = make_body((v, f[~top]), name="open")
    assert any("open edges" in n and "above water" in n for n in body.notes)
    h = hydrostatics(body, draft=1.0)
    assert h.volume == pytest.approx(40.0, rel=1e-13)


def test_inward_normals_are_flipped_with_a_note():
    v, f = shapes.box(10, 4, 3)
    body = make_body((v, f[:, ::-1]), name="inside-out")
    assert any("pointed inward" in n and "flipped" in n for n in body.notes)
    assert hydrostatics(body, draft=1.0).volume == pytest.approx(40.0, rel=1e-13)


def test_degenerate_triangles_are_dropped_and_counted():
    v, f = shapes.box(10, 4, 3)
    f = np.concatenate([f, [[0, 0, 1], [2, 2, 2]]])
    comp = Component("h", "hull", v, f)
    assert any("dropped 2 degenerate" in n for n in comp.notes)
    assert len(comp.faces) == 12


def test_inconsistent_winding_is_repaired_with_a_note():
    v, f = shapes.box(10, 4, 3, n=(2, 2, 2))
    f = f.copy()
    f[[5, 17]] = f[[5, 17], ::-1]
    comp = Component("h", "hull", v, f)
    assert any("inconsistent triangle winding" in n and "2 triangles were flipped" in n
               for n in comp.notes)
    assert hydrostatics(Body([comp]), draft=1.5).volume == pytest.approx(60.0, rel=1e-13)


def test_one_reversed_face_is_the_one_flipped_and_named():
    # The minority of a shell is flipped: one face given the wrong way round is named,
    # and the shell is not said to have pointed inward (findingsC F1).
    v, f = shapes.box(10, 4, 3)
    f = f.copy()
    f[0] = f[0, ::-1]
    comp = Component("h", "hull", v, f)
    centre = "(%.4g, %.4g, %.4g)" % tuple(v[f[0]].mean(axis=0))
    assert any("(3 edges); 1 triangle (index 0, centre at %s) was flipped to match its "
               "neighbours" % centre in n for n in comp.notes), comp.notes
    assert not any("pointed inward" in n for n in comp.notes)
    assert hydrostatics(Body([comp]), draft=1.0).volume == pytest.approx(40.0, rel=1e-13)
    # An inside-out box with one face right: that face is flipped, then the shell.
    comp = Component("h", "hull", v, f[:, ::-1])
    assert any("1 triangle (index 0," in n for n in comp.notes)
    assert any("pointed inward" in n and "the component was flipped" in n
               for n in comp.notes)
    assert hydrostatics(Body([comp]), draft=1.0).volume == pytest.approx(40.0, rel=1e-13)


def test_real_bad_mesh_is_repaired_then_refused_where_it_leaks():
    from conftest import reference_hull
    body = load(reference_hull("DTMB5512_close.obj"))
    assert any("inconsistent triangle winding" in n for n in body.notes)
    with pytest.raises(TrihydroError, match=r"open edges are under the waterline .* for example at"):
        hydrostatics(body, draft=0.0)


def test_waterplane_misses_the_body():
    body = make_body(shapes.box(10, 4, 3))
    with pytest.raises(TrihydroError, match="misses the body"):
        hydrostatics(body, draft=-1.0)
    with pytest.raises(TrihydroError, match="at or below the bottom"):
        upright_table(body, [0.0])


def test_draft_above_the_deck():
    body = make_body(shapes.box(10, 4, 3))
    with pytest.raises(TrihydroError, match=r"draft 5 m is above the top of the hull \(z = 3 m\)"):
        hydrostatics(body, draft=5.0)
    with pytest.raises(TrihydroError, match="above the top of the hull"):
        upright_table(body, [1.0, 4.0])


def test_no_hull_component_lists_what_the_model_holds():
    v, f = shapes.box(1, 1, 1)
    with pytest.raises(TrihydroError, match=r'no component has the role hull; the model holds '
                                            r'"t1" \(tank\)'):
        Body([Component("t1", "tank", v, f)], source="m.json")


def test_unknown_role_and_units():
    v, f = shapes.box(1, 1, 1)
    with pytest.raises(TrihydroError, match="unknown role 'boat'"):
        Component("x", "boat", v, f)
    with pytest.raises(TrihydroError, match="unknown length unit 'furlong'"):
        body_from_payload({"units": "furlong", "components": [
            {"vertices": v.tolist(), "faces": f.tolist()}]})


def test_payload_round_trip_and_units(tmp_path):
    v, f = shapes.box(10000.0, 4000.0, 3000.0)        # millimetres
    p = tmp_path / "box.json"
    p.write_text(json.dumps({"units": "mm", "components": [
        {"name": "box", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    body = load(str(p))
    assert hydrostatics(body, draft=1.0).volume == pytest.approx(40.0, rel=1e-12)
    again = body_from_payload(body.to_payload(), source="again")
    assert again.volume() == pytest.approx(120.0, rel=1e-12)


def test_millimetres_read_as_metres_is_an_error_that_suggests_the_unit(tmp_path):
    v, f = shapes.box(100000.0, 20000.0, 10000.0)
    path = write_stl(tmp_path / "mm.stl", v, f)
    with pytest.raises(TrihydroError, match=r"mm\.stl: the model is 100000 m across: is it in "
                       r"millimetres\? Pass --units mm"):
        load(path)
    assert load(path, units="m").volume() == pytest.approx(2e13, rel=1e-12)


@pytest.mark.parametrize("size,sizes", [
    (4000.0, "In millimetres it is 4 m (--units mm), in centimetres 40 m (--units cm), in "
             "inches 101.6 m (--units in)"),        # a 4 m dinghy in mm
    (3937.0, "in inches 100 m (--units in)"),          # a 100 m ship in inches
    (600.0, "In millimetres it is 0.6 m (--units mm)")])
def test_a_model_larger_than_any_ship_gets_a_note_naming_the_units(tmp_path, caplog, size,
                                                                   sizes):
    # Over 500 m (and up to the 5 km of the error) without a unit: a note (findingsC F12);
    # --units m takes it as metres without one.
    v, f = shapes.box(size, size / 2.5, size / 6.7)
    path = write_stl(tmp_path / "big.stl", v, f)
    with caplog.at_level(logging.WARNING, logger="trihydro"):
        load(path)
    said = [r.getMessage() for r in caplog.records if "larger than any ship" in r.getMessage()]
    assert len(said) == 1 and said[0].startswith(
        "big.stl: the model is %.6g m across, larger than any ship: is it in another unit? "
        % size) and sizes in said[0] and said[0].endswith("; --units m takes it as metres")
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="trihydro"):
        load(path, units="m")
    assert not [r for r in caplog.records if "larger than any ship" in r.getMessage()]


def test_each_shell_is_oriented_on_its_own():
    # Two boxes in one mesh, one of them inside out: only that one is flipped.
    va, fa = shapes.box(2, 2, 2)
    vb, fb = shapes.box(2, 2, 2, origin=(5, 0, 0))
    v = np.concatenate([va, vb])
    f = np.concatenate([fa, fb[:, ::-1] + len(va)])
    comp = Component("two", "hull", v, f)
    assert any("1 of its 2 shells were flipped" in n for n in comp.notes)
    assert hydrostatics(Body([comp]), draft=1.0, x_ref=3.0).volume == pytest.approx(8.0, rel=1e-13)


def test_muted_keeps_notes_off_the_log_but_on_the_objects(caplog):
    from trihydro.errors import muted, note
    notes = []
    with caplog.at_level(logging.WARNING, logger="trihydro"):
        with muted():
            note(notes, "a kink there")
        with muted("kink"):
            note(notes, "a kink here")
            note(notes, "a list")
        note(notes, "after")
    assert notes == ["a kink there", "a kink here", "a list", "after"]
    assert [r.getMessage() for r in caplog.records] == ["a list", "after"]


def _box_payload(**extra):
    v, f = shapes.box(10, 4, 3)
    tank_v, tank_f = shapes.box(2, 2, 1, origin=(4.0, 0.0, 0.5))
    tank = {"name": "WB", "role": "tank", "vertices": tank_v.tolist(),
            "faces": tank_f.tolist()}
    tank.update(extra)
    return {"units": "m", "components": [
        {"name": "h", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}, tank]}


@pytest.mark.parametrize("extra,message", [
    # A typo would leave the tank at permeability 1 in silence.
    ({"permeabilty": 0.5}, 'p.json: components[1]: unknown key "permeabilty" (known: name, '
                           'role, vertices, faces, density, permeability, space, cargo, '
                           'open_to_sea)'),
    # "false" is a string, so true to Python: the compartment would flood in every case.
    ({"open_to_sea": "false"}, 'p.json: components[1]: open_to_sea "false": expected true '
                               'or false'),
    ({"open_to_sea": 0}, "components[1]: open_to_sea 0: expected true or false"),
    ({"name": ""}, 'components[1]: name "": expected a name (a non-empty string)'),
    ({"name": 5}, "components[1]: name 5: expected a name (a non-empty string)"),
    ({"name": "W\nB"}, 'components[1]: name "W\\nB": a name is one line of text'),
    ({"space": 3}, "components[1]: space 3: expected a name"),
    ({"cargo": False}, "components[1]: cargo false: expected a name"),
])
def test_payload_keys_and_their_types_are_checked(extra, message):
    with pytest.raises(TrihydroError) as e:
        body_from_payload(_box_payload(**extra), source="p.json")
    assert message in str(e.value)


def test_payload_unknown_top_level_key_and_a_hull_density():
    pay = _box_payload()
    pay["colour"] = "red"
    with pytest.raises(TrihydroError, match=r'p\.json: unknown key "colour" \(known: units, '
                                            r'components, meta, source\)'):
        body_from_payload(pay, source="p.json")
    pay = _box_payload(open_to_sea=False)
    pay["components"][0]["density"] = 5
    b = body_from_payload(pay, source="p.json")
    assert 'p.json: components[0] ("h"): density 5 on a hull is not used: a density is a ' \
        "tank's fluid (the sea's is --rho)" in b.notes
    assert not b.component("WB").extra.get("open_to_sea")


def test_evaluate_case_reads_its_payload_as_every_payload_is_read():
    from trihydro.damage import evaluate_case
    pay = _box_payload(open_to_sea="false")
    pay["components"][1]["role"] = "compartment"
    with pytest.raises(TrihydroError, match=r'components\[1\]: open_to_sea "false"'):
        evaluate_case(pay, None, {"name": "c", "compartments": ["WB"]})


def test_an_unwelded_triangle_soup_is_blamed_on_its_open_edges(tmp_path):
    # Each face its own copies of its vertices, 1e-7 m apart (just beyond the weld
    # tolerance of 1e-9 of the size): the error says the mesh is not welded and how far
    # apart the copies are, and the crossings of its one-triangle shells are one note
    # (findingsC F13).
    from conftest import run_cli
    v, f = shapes.wigley(nx=20, nz=8)
    t = v[f] + np.random.default_rng(0).normal(scale=1e-7, size=(len(f), 3, 3))
    p = tmp_path / "soup.json"
    p.write_text(json.dumps({"units": "m", "components": [{
        "name": "hull", "role": "hull", "vertices": t.reshape(-1, 3).tolist(),
        "faces": np.arange(3 * len(f)).reshape(-1, 3).tolist()}]}))
    r = run_cli("hydrostatics", p, "--draft", "4")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    lines = r.stderr.splitlines()
    assert len(lines) < 10, lines[:12]
    assert sum("pass through each other" in ln for ln in lines) == 1
    assert any(" pairs of hull surfaces cross (shells " in ln for ln in lines)
    err = [ln for ln in lines if ln.startswith("trihydro: error:")]
    assert len(err) == 1
    assert err[0].startswith('trihydro: error: soup.json: component "hull" is not welded: ')
    assert "open edges are under the waterline" in err[0]
    assert "apart are merged, beyond the weld tolerance of 1e-07 m (1e-9 of the model's " \
        "size)" in err[0] and "Weld (join) its vertices in CAD" in err[0]
    assert any('component "hull": the mesh is not welded: ' in ln for ln in lines)
