"""Numbers the user types: range budgets, non-finite values, angles, units, plausibility.

Each case must end in exactly one ``trihydro: error:`` line (exit 2) that says what is
wrong, before any work, or in a correct result; never a traceback or a silent number.
"""
import os

import numpy as np
import pytest

from trihydro.cli.common import parse_numbers
from trihydro.cli.main import main
from trihydro.errors import TrihydroError
from trihydro.geometry import shapes

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope="module")
def tank_model(tmp_path_factory):
    """A 10 x 4 x 2 m box hull with a 2 x 2 x 1 m tank "WB" from z = 0.5 (a JSON payload)
    and a loading condition that half fills it."""
    import json
    d = tmp_path_factory.mktemp("t")
    hv, hf = shapes.box(10.0, 4.0, 2.0)
    tv, tf = shapes.box(2.0, 2.0, 1.0, origin=(4.0, 0.0, 0.5))
    path = d / "tanked.json"
    path.write_text(json.dumps({"units": "m", "components": [
        {"name": "hull", "role": "hull", "vertices": hv.tolist(), "faces": hf.tolist()},
        {"name": "WB", "role": "tank", "vertices": tv.tolist(), "faces": tf.tolist(),
         "density": 1.025}]}))
    loading = d / "half.toml"
    loading.write_text('[lightship]\nmass = 20\ncog = [5, 0, 1]\n\n[tanks.WB]\nfill = 0.5\n')
    return str(path), str(loading)


@pytest.fixture(scope="module")
def box_stl(tmp_path_factory):
    import trimesh
    path = tmp_path_factory.mktemp("m") / "box.stl"
    v, f = shapes.box(10.0, 4.0, 2.0)                 # x 0..10, y -2..2, z 0..2
    trimesh.Trimesh(v, f, process=False).export(str(path))
    return str(path)


def error_line(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.startswith("trihydro: error:")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# ---------------------------------------------------------------------------------------
# Range budgets: refused before anything is allocated, with the count

@pytest.mark.parametrize("argv, count", [
    (["hydrostatics", "{m}", "--drafts", "0:1e9:1e-9"], "1e+18 values"),
    (["hydrostatics", "{m}", "--drafts", "0.1:2.9:1e-6"], "2800001 values"),
    (["gz", "{m}", "--mass", "30", "--cog", "5,0,1", "--heel", "0:90:1e-6"], "9e+07 values"),
    (["kn", "{m}", "--masses", "1:100:1e-6"], "9.9e+07 values"),
    (["kn", "{m}", "--mass", ",".join(["10"] * 100001)], "100001 values"),
    (["criteria", "{m}", "--mass", "30", "--cog", "5,0,1", "--heel", "0:90:1e-4"],
     "900001 values"),
])
def test_ranges_have_a_budget(box_stl, capsys, argv, count):
    msg = error_line(capsys, [a.replace("{m}", box_stl) for a in argv])
    assert count in msg and "more than the limit of 100000 (raise it with --max-points N)" \
        in msg, msg


def test_the_budget_is_overridable(box_stl, capsys):
    argv = ["hydrostatics", box_stl, "--drafts", "0.1:1.1:0.1"]
    msg = error_line(capsys, argv + ["--max-points", "5"])
    assert "11 values, more than the limit of 5" in msg
    assert main(argv + ["--max-points", "11"]) == 0


def test_parse_numbers_counts_before_allocating():
    with pytest.raises(TrihydroError, match="more than the limit"):
        parse_numbers("0:1:1e-300", "--x")            # 1e300 values: no array is made
    with pytest.raises(TrihydroError, match="more than the limit"):
        parse_numbers("0:1:5e-324", "--x")            # the smallest step: inf values
    assert parse_numbers("0:1:0.25", "--x", limit=5) == [0.0, 0.25, 0.5, 0.75, 1.0]


def test_tank_step_soundings_and_fills(tank_model, capsys):
    model, loading = tank_model
    msg = error_line(capsys, ["tank", model, "--step", "1e-9"])
    assert 'tank "WB": soundings 0 to 1 m in steps of 1e-09 m: 1e+09 values' in msg
    assert "more than the limit of 100000" in msg
    msg = error_line(capsys, ["tank", model, "--soundings", "-1,1e6"])
    assert msg == ('trihydro: error: tank "WB": soundings -1, 1e+06 lie off the '
                   "sounding pipe, which runs 0 to 1 m from its foot (z 0.5 to 1.5 m)")
    msg = error_line(capsys, ["ballast-sweep", model, "--loading", loading,
                              "--tank", "WB", "--fills", "0:1:1e-7"])
    assert "--fills 0:1:1e-7: 1e+07 values" in msg
    msg = error_line(capsys, ["ballast-sweep", model, "--loading", loading,
                              "--tank", "WB", "--fills", "0,1.5"])
    assert "fills must lie within [0, 1] (got 1.5)" in msg


def test_tank_soundings_on_the_pipe_still_work(tank_model, capsys):
    assert main(["tank", tank_model[0], "--soundings", "0,0.5,1", "--format", "csv"]) == 0
    rows = capsys.readouterr().out.strip().splitlines()
    assert len(rows) == 4 and float(rows[2].split(",")[5]) == pytest.approx(2.0, abs=1e-12)


def test_draw_gz_budget(tmp_path, capsys):
    model = _box_3dm(tmp_path / "box.3dm", "1.025")
    msg = error_line(capsys, ["draw", model, "-o", str(tmp_path / "o.3dm"), "--gz",
                              "0:90:1e-5", "--equilibrium", "20,5,0,1"])
    assert "--gz 0:90:1e-5: 9000001 values" in msg
    assert os.listdir(tmp_path) == ["box.3dm"]


# ---------------------------------------------------------------------------------------
# Non-finite numbers and angles

@pytest.mark.parametrize("argv, expect", [
    (["hydrostatics", "{m}", "--draft", "1", "--heel", "inf"],
     "argument --heel: expected a finite number, got 'inf'"),
    (["hydrostatics", "{m}", "--draft", "1", "--trim", "nan"],
     "argument --trim: expected a finite number, got 'nan'"),
    (["hydrostatics", "{m}", "--drafts", "1:inf:0.5"], "START, STOP and STEP must be finite"),
    (["hydrostatics", "{m}", "--drafts", "1:2:inf"], "START, STOP and STEP must be finite"),
    (["hydrostatics", "{m}", "--draft", "1,nan"], "the values must be finite numbers"),
    (["hydrostatics", "{m}", "--draft="], "--draft '': expected a number, a comma list"),
    (["hydrostatics", "{m}", "--draft", "1", "--rho", "1e400"], "expected a finite number"),
    (["hydrostatics", "{m}", "--draft", "1", "--heel", "1e20"],
     "heel angles must lie within [-180, 180] deg (got 1e20)"),
    (["hydrostatics", "{m}", "--draft", "1", "--heel", "181"],
     "heel angles must lie within [-180, 180] deg (got 181)"),
    (["hydrostatics", "{m}", "--draft", "1", "--trim", "91"],
     "trim angles must lie within [-90, 90] deg (got 91)"),
    (["gz", "{m}", "--mass", "30", "--cog", "5,0,1", "--heel", "0:200:10"],
     "heel angles must lie within [-180, 180] deg (got 200)"),
    (["equilibrium", "{m}", "--mass", "inf", "--cog", "5,0,1"], "expected a finite number"),
    (["equilibrium", "{m}", "--mass", "30", "--cog", "5,0,inf"],
     "expected 3 comma-separated numbers"),
    (["gz", "{m}", "--mass", "30", "--cog", "5,0,1", "--max-points", "0"],
     "expected a positive whole number"),
])
def test_non_finite_and_out_of_range(box_stl, capsys, argv, expect):
    msg = error_line(capsys, [a.replace("{m}", box_stl) for a in argv])
    assert expect in msg, msg


def test_heel_180_and_minus_180_are_accepted(box_stl, capsys):
    assert main(["hydrostatics", box_stl, "--draft", "1", "--heel", "180"]) == 0
    assert main(["hydrostatics", box_stl, "--draft", "1", "--heel", "-180"]) == 0


def test_argparse_mistakes_are_one_error_line(box_stl, capsys):
    msg = error_line(capsys, ["hydrostatics", box_stl, "--draft", "1", "--no-such-option"])
    assert msg == "trihydro: error: unrecognized arguments: --no-such-option"
    msg = error_line(capsys, ["gz", box_stl, "--format", "xml"])
    assert msg.startswith("trihydro: error: gz: argument --format: invalid choice")


# ---------------------------------------------------------------------------------------
# Units and plausibility

def test_rho_in_kg_per_m3_says_the_unit(box_stl, capsys):
    msg = error_line(capsys, ["hydrostatics", box_stl, "--draft", "1", "--rho", "1025"])
    assert msg == ("trihydro: error: --rho 1025: density 1025 t/m³ is not plausible; "
                   "densities are in t/m³ (sea water 1.025), not kg/m³ (give --rho 1.025)")
    msg = error_line(capsys, ["equilibrium", box_stl, "--mass", "30", "--cog", "5,0,1",
                              "--rho", "-1"])
    assert msg == "trihydro: error: --rho must be a positive number (got -1.0)"
    assert main(["hydrostatics", box_stl, "--draft", "1", "--rho", "25"]) == 0


def _box_3dm(path, rho_text):
    import rhino3dm as r3
    m = r3.File3dm()
    m.Settings.ModelUnitSystem = r3.UnitSystem.Meters
    a = r3.ObjectAttributes()
    a.SetUserString("trihydro.role", "hull")
    m.Objects.AddBrep(r3.Brep.CreateFromBoundingBox(
        r3.BoundingBox(r3.Point3d(0, -2, 0), r3.Point3d(10, 2, 2))), a)
    m.Strings["trihydro.rho"] = rho_text
    assert m.Write(str(path), 8)
    return str(path)


@pytest.mark.parametrize("text, expect", [
    ("abc", "box.3dm: document user text trihydro.rho = 'abc': expected the water density "
            "in t/m³ (sea water 1.025)"),
    ("-1", "box.3dm: document user text trihydro.rho = -1.0 must be a positive number"),
    ("1025", "box.3dm: document user text trihydro.rho = 1025.0: density 1025 t/m³ is not "
             "plausible"),
])
def test_document_density_is_checked_and_blamed_on_the_document(tmp_path, capsys, text,
                                                                 expect):
    path = _box_3dm(tmp_path / "box.3dm", text)
    msg = error_line(capsys, ["draw", path, "--hydrostatics", "0.5:1:0.5",
                              "-o", str(tmp_path / "o.3dm")])
    assert expect in msg and "--rho" not in msg, msg
    # A --rho that is typed wins over the document's text.
    assert main(["draw", path, "--hydrostatics", "0.5:1:0.5", "--rho", "1.0",
                 "-o", str(tmp_path / "o.3dm")]) == 0


def test_cog_outside_the_model(box_stl, capsys):
    from trihydro.io.loaders import load
    b = load(box_stl)
    lo, hi = b.vertices.min(0), b.vertices.max(0)
    size = float((hi - lo).max())
    mid = 0.5 * (lo + hi)
    # A COG typed in mm: refused, with the likely unit.
    mm = ",".join("%g" % (1000 * x) for x in (mid[0], mid[1], 1.0))
    msg = error_line(capsys, ["equilibrium", box_stl, "--mass", "30", "--cog", mm])
    assert "outside the model's bounding box" in msg and "is it in mm?" in msg
    assert "pass --allow-outside-cog if it is meant" in msg
    # 100 m off a 10 m box: refused; just beyond the box by less than its size: accepted.
    far = "%g,0,%g" % (mid[0], hi[2] + 10 * size)
    msg = error_line(capsys, ["gz", box_stl, "--mass", "30", "--cog", far, "--heel", "0,10"])
    assert "more than the model's size (%g m)" % size in msg and "is it in mm" not in msg
    near = "%g,0,%g" % (mid[0], hi[2] + 0.9 * size)
    assert main(["gz", box_stl, "--mass", "30", "--cog", near, "--heel", "0,10"]) == 0
    assert main(["equilibrium", box_stl, "--mass", "30", "--cog", far,
                 "--allow-outside-cog"]) == 0
    assert "outside the model's bounding box" in capsys.readouterr().err      # as a note


def test_loading_cog_and_huge_numbers(tmp_path, box_stl, capsys):
    big = tmp_path / "big.toml"
    big.write_text("[lightship]\nmass = %s\ncog = [5, 0.0, 1]\n" % ("9" * 400))
    msg = error_line(capsys, ["loading", box_stl, "--loading", str(big)])
    assert msg == ("trihydro: error: big.toml, line 2: [lightship] mass = (a 400-digit "
                   "integer): must be finite")
    far = tmp_path / "far.toml"
    far.write_text("[lightship]\nmass = 20\ncog = [5000, 0.0, 1000]\n")
    msg = error_line(capsys, ["loading", box_stl, "--loading", str(far)])
    assert "far.toml: the centre of gravity of the condition" in msg and "mm?" in msg


def test_each_loading_item_cog_is_held_to_the_rule(tmp_path, box_stl, capsys):
    # A 0.5 t item in mm leaves the total within the grown box: the item is refused by
    # its line; --allow-outside-cog makes it a note (findingsC F29).
    ld = tmp_path / "item.toml"
    ld.write_text("[lightship]\nmass = 300\ncog = [5, 0, 1]\n\n[items.crane]\nmass = 0.5\n"
                  "cog = [5000, 0, 3000]\n")
    for cmd in (["loading"], ["equilibrium"], ["gz", "--heel", "0,10"]):
        msg = error_line(capsys, [cmd[0], box_stl, "--loading", str(ld)] + cmd[1:])
        assert msg.startswith("trihydro: error: item.toml, line 7: [items.crane] the centre "
                              "of gravity (5000, 0, 3000) m lies "), msg
        assert "is it in mm? (in metres it would be (5, 0, 3))" in msg
        assert msg.endswith("pass --allow-outside-cog if it is meant")
    assert main(["loading", box_stl, "--loading", str(ld), "--allow-outside-cog"]) == 0
    err = capsys.readouterr().err
    assert err.count("note: item.toml, line 7: [items.crane] the centre of gravity "
                     "(5000, 0, 3000)") == 1, err                  # said once
    # [[items]] entries are named; so is a light ship given by lcg, tcg, vcg.
    js = tmp_path / "items.json"
    js.write_text('{"lightship": {"mass": 300, "lcg": 5, "tcg": 0, "vcg": 1},\n'
                  ' "items": [{"name": "crane", "mass": 0.5, "cog": [5, 0, 3]},\n'
                  '           {"name": "hook", "mass": 0.1, "cog": [5, 0, 3000]}]}\n')
    msg = error_line(capsys, ["loading", box_stl, "--loading", str(js)])
    assert msg.startswith('trihydro: error: items.json: [items.#2] (item "hook") the centre '
                          "of gravity (5, 0, 3000) m lies "), msg
    ls = tmp_path / "ls.toml"
    ls.write_text("[lightship]\nmass = 0.5\nlcg = 5\ntcg = 0\nvcg = 2000\n\n"
                  "[items.cargo]\nmass = 300\ncog = [5, 0, 1]\n")
    msg = error_line(capsys, ["loading", box_stl, "--loading", str(ls)])
    assert msg.startswith("trihydro: error: ls.toml, line 1: [lightship] the centre of "
                          "gravity (5, 0, 2000) m lies "), msg


def test_nested_json_is_a_clean_error(tmp_path, box_stl, capsys):
    p = tmp_path / "deep.json"
    p.write_text("[" * 100000 + "]" * 100000)
    msg = error_line(capsys, ["hydrostatics", str(p), "--draft", "1"])
    assert "deep.json" in msg and "nested too deeply" in msg
    c = tmp_path / "deep_loading.json"
    c.write_text('{"lightship": ' + "[" * 100000 + "]" * 100000 + "}")
    msg = error_line(capsys, ["loading", box_stl, "--loading", str(c)])
    assert "nested too deeply" in msg


def test_negative_wind_area(tmp_path, box_stl, capsys):
    w = tmp_path / "w.toml"
    w.write_text("[wind]\narea = -100\nlever = 3\n")
    msg = error_line(capsys, ["criteria", box_stl, "--mass", "30", "--cog", "5,0,1",
                              "--weather", str(w), "--heel", "0:60:5"])
    assert 'w.toml: [wind] key "area" must be positive, got -100' in msg


# ---------------------------------------------------------------------------------------
# The JSON payload: every bad value names the component and the entry

def _payload(**tank):
    v, f = shapes.box(10.0, 4.0, 2.0)
    tv, tf = shapes.box(2.0, 2.0, 1.0, origin=(4.0, 0.0, 0.5))
    t = {"name": "WB", "role": "tank", "vertices": tv.tolist(), "faces": tf.tolist(),
         "density": 1.025}
    t.update(tank)
    return {"units": "m", "components": [
        {"name": "hull", "vertices": v.tolist(), "faces": f.tolist()}, t]}


_W = 'p.json: components[1] ("WB"): '
_TF = shapes.box(2.0, 2.0, 1.0)[1].tolist()
_TV = shapes.box(2.0, 2.0, 1.0, origin=(4.0, 0.0, 0.5))[0].tolist()


@pytest.mark.parametrize("tank, expect", [
    ({"density": "abc"}, "density: unknown fluid 'abc'"),
    ({"density": [1]}, "density [1]: expected a number of t/m³ or a fluid name"),
    ({"density": None}, "density null: expected a number of t/m³ or a fluid name"),
    ({"density": 1025}, "density: density 1025 t/m³ is not plausible"),
    ({"density": -1}, "density: the density must be a positive number of t/m³"),
    ({"permeability": "x"}, "permeability 'x': expected a number 0 < mu <= 1"),
    ({"permeability": None}, "permeability null: expected a number 0 < mu <= 1"),
    ({"permeability": 1.5}, "permeability 1.5: out of range (0, 1]"),
    ({"faces": [["a", 1, 2]] + _TF}, "faces[0][0] = 'a': expected an integer vertex index"),
    ({"faces": _TF[:3] + [[0, None, 2]]}, "faces[3][1] = None: expected an integer"),
    ({"faces": [[0, 1.5, 2]] + _TF}, "faces[0][1] = 1.5: expected an integer vertex index"),
    ({"faces": [[0, 1, 2 ** 64]] + _TF}, "faces[0][2] = 18446744073709551616: too large"),
    ({"faces": [[0, 1, 8]] + _TF}, "faces[0][2] = 8: out of range 0..7 (there are 8 "
                                   "vertices)"),
    ({"faces": [[0, 1]] + _TF}, "faces[0] = [0, 1]: expected 3 numbers"),
    ({"vertices": _TV[:2] + [[1, 2]] + _TV[3:]}, "vertices[2] = [1, 2]: expected 3 numbers"),
    ({"vertices": _TV[:5] + [[1, None, 2]] + _TV[6:]},
     "vertices[5][1] = None: expected a number"),
    ({"vertices": _TV[:1] + [[1e308, 0, 1]] + _TV[2:]},
     "vertices[1][0] = 1e+308: larger than 1e+50: not a coordinate"),
    ({"role": 7}, "role 7: expected a name (hull, tank, compartment, windage, ignore)"),
    # true is no vertex index nor coordinate (numpy would take it for 1).
    ({"faces": [[0, 1, True]] + _TF}, "faces[0][2] = True: expected an integer vertex index"),
    ({"vertices": _TV[:1] + [[4, False, 0.5]] + _TV[2:]},
     "vertices[1][1] = False: expected a number"),
])
def test_payload_values_name_the_place(tmp_path, capsys, tank, expect):
    import json
    p = tmp_path / "p.json"
    p.write_text(json.dumps(_payload(**tank)))
    msg = error_line(capsys, ["hydrostatics", str(p), "--draft", "1"])
    assert msg.startswith("trihydro: error: " + _W) and expect in msg, msg


def test_payload_fluid_name_and_whole_float_indices(tmp_path, capsys):
    import json
    p = tmp_path / "p.json"
    p.write_text(json.dumps(_payload(density="fresh water",
                                     faces=[[float(i) for i in t] for t in _TF])))
    assert main(["tank", str(p), "--soundings", "1", "--format", "json"]) == 0
    t = json.loads(capsys.readouterr().out)["tanks"][0]
    assert t["density"] == 1.0 and t["rows"][0]["volume"] == pytest.approx(4.0, rel=1e-12)


def test_engine_requests_are_checked():
    from trihydro.service.protocol import _number, _numbers
    with pytest.raises(TrihydroError, match="not plausible; densities are in t/m³"):
        _number({"command": "gz", "rho": 1025}, "rho")
    with pytest.raises(TrihydroError, match='200000 values, more than the limit of 100000 '
                       r'\(raise it with "max_points": N\)$'):
        _numbers({"command": "gz", "heels": [0.0] * 200000}, "heels")
    with pytest.raises(TrihydroError, match=r"rho = 1000.*\.\.\. is not a number"):
        _number({"command": "gz", "rho": 10 ** 400}, "rho")


def test_json_inputs_refuse_a_key_given_twice(tmp_path):
    from conftest import run_cli as run
    ld = tmp_path / "ld.json"
    ld.write_text('{"lightship": {"mass": 1, "cog": [0, 0, 0]},\n'
                  ' "lightship": {"mass": 2, "cog": [0, 0, 0]}}')
    r = run("loading", "samples/trimaran.3dm", "--loading", ld)
    assert r.returncode == 2 and 'ld.json: JSON: duplicate key "lightship" in one object ' \
        '(keys "lightship"); each key may appear once' in r.stderr, r.stderr
    # The JSON payload reader too.
    model = tmp_path / "m.json"
    model.write_text('{"units": "m", "components": [{"name": "h", "vertices": [[0, 0, 0]], '
                     '"faces": [[0, 0, 0]], "permeability": 0.1, "permeability": 0.9}]}')
    r = run("hydrostatics", model, "--draft", "1", "--no-cache")
    assert r.returncode == 2 and 'm.json: JSON: duplicate key "permeability" in one object ' \
        '(keys "name", "vertices", "faces", "permeability")' in r.stderr, r.stderr


def test_payload_refuses_strings_where_numbers_are_expected(tmp_path):
    import json
    from conftest import run_cli as run
    v, f = shapes.box(10.0, 4.0, 2.0)
    v = np.asarray(v, float).tolist()
    f = np.asarray(f).tolist()
    for comp, msg in (
            ({"vertices": [[str(x) for x in row] for row in v]},
             "components[0] (\"h\"): vertices[0][0] = '0.0': expected a number"),
            ({"role": "tank", "density": "1.025"},
             "components[0] (\"h\"): density '1.025': a string; give the number")):
        model = tmp_path / "s.json"
        c = dict({"name": "h", "vertices": v, "faces": f}, **comp)
        model.write_text(json.dumps({"units": "m", "components": [c]}))
        r = run("hydrostatics", model, "--draft", "1", "--no-cache")
        assert r.returncode == 2 and msg in r.stderr, r.stderr


def test_units_option_with_a_payload_and_a_3dm(tmp_path, box_stl):
    """--units: the unit of a payload without a "units" key; one that says another, or a
    .3dm whose document units differ, is an error naming both; an unknown unit names the
    option and lists the units."""
    import json
    from conftest import run_cli as run
    v, f = shapes.box(100000.0, 10000.0, 10000.0)          # a 100 x 10 x 10 m box in mm
    comps = [{"name": "hull", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]
    nokey = tmp_path / "mm_nokey.json"
    nokey.write_text(json.dumps({"components": comps}))
    r = run("hydrostatics", str(nokey), "--units", "mm", "--draft", "4", "--format", "json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["rows"][0]["volume"] == pytest.approx(4000.0, rel=1e-12)
    r = run("hydrostatics", str(nokey), "--draft", "4")
    assert r.returncode == 2 and "is it in millimetres? Pass --units mm" in r.stderr
    keyed = tmp_path / "m.json"
    keyed.write_text(json.dumps({"units": "mm", "components": comps}))
    r = run("hydrostatics", str(keyed), "--units", "m", "--draft", "4")
    assert r.returncode == 2 and r.stderr.count("trihydro: error:") == 1
    assert ('m.json: --units m, but the payload says "units": "mm"; drop --units' in r.stderr)
    r = run("hydrostatics", str(keyed), "--units", "millimetres", "--draft", "4")
    assert r.returncode == 0, r.stderr
    barge = os.path.join(ROOT, "samples", "barge.3dm")
    r = run("hydrostatics", barge, "--units", "ft", "--draft", "2")
    assert r.returncode == 2
    assert ("barge.3dm: --units ft, but the document's units are Meters (a .3dm's document "
            "units are the model's" in r.stderr)
    assert run("hydrostatics", barge, "--units", "m", "--draft", "2").returncode == 0
    r = run("hydrostatics", box_stl, "--units", "furlong", "--draft", "1")
    assert r.returncode == 2
    assert ("--units 'furlong': unknown length unit (use m, mm, cm, dm, km, in, ft, yd"
            in r.stderr)


def test_the_largest_coordinates_give_finite_moments():
    """Coordinates up to MAX_COORDINATE give every quantity finite and no numpy warning
    (the volume's second moments are fifth powers of a length); beyond it, refused."""
    import warnings

    from trihydro import Body, Component, TrihydroError, hydrostatics
    from trihydro.geometry import shapes
    from trihydro.limits import MAX_COORDINATE
    v, f = shapes.box(1, 1, 1)
    s = 0.99 * MAX_COORDINATE
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        h = hydrostatics(Body([Component("big", "hull", v * s, f)]), draft=0.4 * s,
                         heel=10.0)
    row = h.as_row()
    nums = {k: x for k, x in row.items() if isinstance(x, float)}
    assert nums and all(np.isfinite(x) for x in nums.values()), nums
    assert h.volume == pytest.approx(0.4 * s ** 3, rel=1e-3)
    with pytest.raises(TrihydroError, match="coordinates beyond 1e\\+50"):
        Component("bigger", "hull", v * 2 * MAX_COORDINATE, f)


def test_round_off_snaps_on_the_size_but_angles_do_not():
    """Lengths below 1e-12 of the body's size print as 0; an angle is no length: a 1e13 m
    model's 10° heel stays 10 (it printed 0). A volume is snapped on the volumes beside
    it, not on L³: the result's only volume is data (G17)."""
    from trihydro.io.output import set_snap_scale, snap
    try:
        set_snap_scale(1e13)
        row = snap({"heel": 10.0, "trim": -3.0, "theta_max": 25.0, "tcb": 4.0,
                    "volume": 1e20, "draft": 5.0})
        assert row == {"heel": 10.0, "trim": -3.0, "theta_max": 25.0, "tcb": 0.0,
                       "volume": 1e20, "draft": 0.0}
        set_snap_scale(100.0)
        assert snap({"heel": 4e-13, "tcb": 4e-18, "lcb": 50.0}) == {
            "heel": 0.0, "tcb": 0.0, "lcb": 50.0}
    finally:
        set_snap_scale(None)


def test_round_off_snaps_areas_volumes_and_inertias_on_their_own_scale():
    """G17: values below 1e-12 L^p printed as 0 (L the model's largest extent): a 0.5 m
    sump's i_T (0.0052 m⁴) in a 330 m ship's tank table printed 0 beside its non-zero FSM,
    and the 80 m³ of two boxes 50 km apart printed 0. An area, volume or inertia now
    snaps below 1e-12 of the largest of its kind in the same table or result."""
    from trihydro.io.output import format_csv, format_table, set_snap_scale, snap, to_json
    rows = [{"sounding": 0.0, "volume": 0.0, "it": 0.0, "fsm_t": 0.0},
            {"sounding": 0.5, "volume": 0.125, "it": 0.5 ** 4 / 12, "fsm_t": 0.0047}]
    try:
        set_snap_scale(330.0)
        assert "0.0052" in format_table(rows, ["sounding", "volume", "it", "fsm_t"])
        assert "0.005208" in format_csv(rows, ["sounding", "volume", "it"])
        assert '"it": 0.005208' in to_json({"rows": rows})
        set_snap_scale(50010.0)
        res = {"volume": 80.0, "displacement": 82.0, "waterplane_area": 80.0,
               "ixy": 3e-9, "it": 106.67, "il": 1e12, "tcb": 1e-9,
               "hulls": [{"name": "A", "volume": 40.0}, {"name": "B", "volume": 40.0}]}
        out = snap(res)
        assert out["volume"] == 80.0 and out["displacement"] == 82.0
        assert [h["volume"] for h in out["hulls"]] == [40.0, 40.0]
        # Round-off is still round-off: against the result's own inertias, and lengths.
        assert out["ixy"] == 0.0 and out["tcb"] == 0.0
        # In a table, the column's largest value is the scale (a draft at the keel).
        assert snap([{"volume": 3e-14}, {"volume": 800.0}]) == [
            {"volume": 0.0}, {"volume": 800.0}]
    finally:
        set_snap_scale(None)


def test_a_far_apart_model_prints_its_volume(tmp_path):
    """G17 through the CLI: two 10 x 4 x 3 m boxes 50 km apart print V = 80 m³ (it was 0)."""
    import json
    from conftest import run_cli as run
    comps = []
    for n, dx in (("A", 0.0), ("B", 50000.0)):
        v, f = shapes.box(10.0, 4.0, 3.0, origin=(dx, 0.0, 0.0))
        comps.append({"name": n, "role": "hull", "vertices": v.tolist(), "faces": f.tolist()})
    m = tmp_path / "far.json"
    m.write_text(json.dumps({"units": "m", "components": comps}))
    r = run("hydrostatics", str(m), "--draft", "1", "--format", "json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    row = out["rows"][0] if "rows" in out else out
    assert row["volume"] == pytest.approx(80.0) and row["displacement"] == pytest.approx(82.0)


@pytest.mark.parametrize("cmd", [
    ["hydrostatics", "{m}", "--draft", "1"],
    ["equilibrium", "{m}", "--mass", "41", "--cog", "5,0,0.5"],
    ["gz", "{m}", "--mass", "41", "--cog", "5,0,0.5", "--heel", "0,10"],
    ["criteria", "{m}", "--mass", "41", "--cog", "5,0,0.5", "--heel", "0:90:5"],
    ["kn", "{m}", "--mass", "41", "--heel", "0,10"],
    ["export", "{m}", "--as", "csv", "--drafts", "1"]])
@pytest.mark.parametrize("x, shown", [("100", "100"), ("-1", "-1"), ("1e308", "1e+308")])
def test_x_ref_off_the_hulls_is_refused_by_every_command(box_stl, capsys, cmd, x, shown):
    """A station off the hulls printed C_M 0 (x 100 on a 10 m box), lost BM_L's digits
    (1e6) and, at 1e308, printed numpy's overflow warnings, blamed the waterplane and
    gave gz a draft of -8e287 m: every command that takes --x-ref refuses it, by name."""
    argv = [a.replace("{m}", box_stl) for a in cmd] + ["--x-ref", x]
    line = error_line(capsys, argv)
    assert line == ("trihydro: error: --x-ref %s: outside the hulls' length (x 0..10 m); it "
                    "is the station of the drafts 'amidships' and of the midship section"
                    % shown)
    # On the hull's ends it is taken.
    assert main([a.replace("{m}", box_stl) for a in cmd] + ["--x-ref", "10"]) == 0
    assert "Warning" not in capsys.readouterr().err


def test_a_waterplane_point_far_along_the_plane_is_the_same_plane(box_stl, capsys):
    """``--waterplane 1e200,0,1,0,0,1`` is the plane z = 1: the waterline's moments about
    that point overflowed (numpy warnings on stderr); it gives the row of 5,0,1."""
    import json
    rows = []
    for point in ("5,0,1", "1e200,0,1", "-3e150,7e120,1"):
        assert main(["hydrostatics", box_stl, "--waterplane", point + ",0,0,1",
                     "--format", "json"]) == 0
        out, err = capsys.readouterr()
        assert "Warning" not in err, err
        rows.append(json.loads(out)["rows"][0])
    for r in rows[1:]:
        for k in ("displacement", "lcb", "vcb", "bmt", "bml", "waterplane_area", "lcf"):
            assert r[k] == pytest.approx(rows[0][k], rel=1e-12, abs=1e-12), k


def test_numpy_warnings_end_the_run_as_one_error():
    """A floating-point warning is never printed with its source lines (the run went on
    past it): the command line, the batch worker and the engine raise it as an error."""
    from trihydro.errors import numeric_warnings_as_errors
    with pytest.raises(TrihydroError, match=r"^a computation left the range of floating-"
                       r"point numbers \(overflow encountered in .*\): an input is far "
                       r"beyond the model's scale, or in another unit; check"):
        with numeric_warnings_as_errors():
            np.array([1e308]) * 10.0
    with numeric_warnings_as_errors():
        with np.errstate(over="ignore"):       # silenced where it is handled: no error
            assert np.isinf(np.array([1e308]) * 10.0)[0]


def test_payload_meta_must_be_an_object():
    from trihydro.hydro.payload import body_from_payload
    p = _payload()
    p["meta"] = [1, 2]
    with pytest.raises(TrihydroError, match=r'^payload: "meta" must be an object of document '
                                            r"data \(got \[1, 2\]\)$"):
        body_from_payload(p)


@pytest.mark.parametrize("command", [
    ["hydrostatics", "--draft", "1"], ["equilibrium", "--mass", "30", "--cog", "5,0,1"],
    ["gz", "--mass", "30", "--cog", "5,0,1", "--heel", "0:10:5"],
    ["kn", "--mass", "30", "--heel", "0:10:5"]])
@pytest.mark.parametrize("text, expect", [
    ("0", "box.3dm: document user text trihydro.rho = 0.0 must be a positive number"),
    ("abc", "box.3dm: document user text trihydro.rho = 'abc': expected the water density"),
    ("1025", "box.3dm: document user text trihydro.rho = 1025.0: density 1025 t/m³ is not "
             "plausible"),
])
def test_every_command_checks_the_document_density(tmp_path, capsys, command, text, expect):
    # The document's trihydro.rho was read by draw only; hydrostatics & co ignored it.
    path = _box_3dm(tmp_path / "box.3dm", text)
    msg = error_line(capsys, [command[0], path] + command[1:])
    assert expect in msg and "--rho" not in msg, msg


def test_every_command_reads_the_document_density(tmp_path, capsys):
    import json
    path = _box_3dm(tmp_path / "box.3dm", "1.0")
    assert main(["hydrostatics", path, "--draft", "1", "--format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["rho"] == 1.0 and out["rows"][0]["displacement"] == pytest.approx(40.0)
    assert main(["gz", path, "--mass", "40", "--cog", "5,0,1", "--heel", "0:10:5",
                 "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["rho"] == 1.0
    # A typed --rho wins, with a note naming both.
    assert main(["hydrostatics", path, "--draft", "1", "--rho", "1.025", "--format",
                 "json"]) == 0
    cap = capsys.readouterr()
    assert json.loads(cap.out)["rows"][0]["displacement"] == pytest.approx(41.0)
    assert ("trihydro: note: --rho 1.025 overrides the document text trihydro.rho = 1 of "
            "box.3dm") in cap.err
