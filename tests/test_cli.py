"""The trihydro command line: output formats, atomic files, errors without tracebacks."""
import csv
import io
import json
import os
import sys

import pytest
import trimesh

from trihydro.geometry import shapes
from trihydro.cli.common import parse_numbers
from trihydro.cli.main import main
from conftest import run_cli as run, run_subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))




@pytest.fixture(scope="module")
def wigley_stl(tmp_path_factory):
    path = tmp_path_factory.mktemp("models") / "wigley.stl"
    v, f = shapes.wigley(nx=40, nz=16)
    trimesh.Trimesh(v, f, process=False).export(str(path))
    return str(path)


def test_json_output_has_the_public_keys(wigley_stl):
    r = run("hydrostatics", wigley_stl, "--drafts", "0.8:7.0:0.1", "--format", "json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    rows = data["rows"]
    assert len(rows) == 63
    assert rows[0]["draft"] == pytest.approx(0.8) and rows[-1]["draft"] == pytest.approx(7.0)
    keys = ("draft heel trim volume displacement lcb tcb vcb waterplane_area lcf tcf bmt bml "
            "kmt kml wetted_area tpc mct lwl bwl midship_area cb cm cp cwp").split()
    for k in keys:
        assert k in rows[0], k
    assert set(rows[0]["waterplane"]) == {"point", "normal"}
    assert data["units"]["displacement"] == "t"


def test_table_csv_and_waterplane_option(wigley_stl, tmp_path):
    r = run("hydrostatics", wigley_stl, "--draft", "6.25")
    assert r.returncode == 0 and "[t]" in r.stdout
    # The table names the quantities the way the field does; the CSV keeps the keys.
    head = r.stdout.splitlines()[1].split()
    assert head[:4] == ["Draft", "Heel", "Trim", "Displacement"]
    assert {"LCB", "KMt", "MTc", "TPc", "WPA", "WSA", "Ax", "Cwp"} <= set(head)
    assert "displacement" not in head
    out = tmp_path / "h.csv"
    r = run("hydrostatics", wigley_stl, "--draft", "3,4", "--heel", "10", "--format", "csv",
            "-o", str(out))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert len(rows) == 2 and float(rows[0]["heel [deg]"]) == pytest.approx(10.0)
    # The waterplane printed with a result reproduces that result.
    wp = "%s,%s,%s,%s,%s,%s" % tuple(rows[1][k] for k in ("px", "py", "pz", "nx", "ny", "nz"))
    r = run("hydrostatics", wigley_stl, "--waterplane", wp, "--format", "json")
    again = json.loads(r.stdout)["rows"][0]
    assert again["volume"] == pytest.approx(float(rows[1]["volume [m3]"]), rel=1e-12)
    assert not any(f.startswith(".h.csv") for f in os.listdir(tmp_path))   # no temp left


def test_plot(wigley_stl, tmp_path):
    out = tmp_path / "curves.png"
    assert main(["hydrostatics", wigley_stl, "--drafts", "1:6:1", "--plot", str(out),
                 "-o", str(tmp_path / "t.txt")]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("args, message", [
    (["hydrostatics", "nothere.stl", "--draft", "1"], "nothere.stl: no such file"),
    (["hydrostatics", "{model}", "--draft", "99"], "above the top of the hull"),
    (["hydrostatics", "{model}", "--drafts", "1:5:-1"], "STEP must be non-zero"),
    (["hydrostatics", "{model}", "--draft", "abc"], "expected a number"),
    (["hydrostatics", "{model}"], "give exactly one of"),
    (["hydrostatics", "{model}", "--waterplane", "1,2,3"], "expected 6 comma-separated"),
])
def test_errors_are_one_line_without_traceback(wigley_stl, args, message):
    r = run(*[a.replace("{model}", wigley_stl) for a in args])
    assert r.returncode == 2
    assert message in r.stderr
    assert "Traceback" not in r.stderr


def test_help_everywhere():
    """In a real process (``python -m trihydro.cli``): --help of the whole and of each
    command, and no COMMAND is a usage answer with status 2."""
    r = run_subprocess("--help")
    assert r.returncode == 0 and "hydrostatics" in r.stdout and "ballast-sweep" in r.stdout
    names = ("hydrostatics", "equilibrium", "gz", "kn", "criteria", "tank", "loading",
             "ballast-sweep", "draw")
    for name in names:
        r = run(name, "--help")
        assert r.returncode == 0 and r.stdout.startswith("usage: trihydro " + name), name
    r = run_subprocess("hydrostatics", "--help")
    assert r.returncode == 0 and "--drafts" in r.stdout
    r = run_subprocess()
    assert r.returncode == 2 and "usage: trihydro" in r.stdout


def test_a_run_builds_only_its_command_family():
    """``COMMANDS`` names, for every command, the family that registers it; a run parses
    its arguments with that family alone exactly as with the whole parser."""
    import argparse
    import importlib
    cli = importlib.import_module("trihydro.cli.main")   # trihydro.cli.main is also a function
    owners = {}
    for family in cli.COMMAND_FAMILIES:
        sub = argparse.ArgumentParser().add_subparsers()
        family.register(sub)
        owners.update({name: family for name in sub.choices})
    assert owners == cli.COMMANDS
    full = cli.build_parser()
    argv = ["-q", "gz", "m.stl", "--mass", "10", "--cog", "1,0,2", "--heel", "0:30:5"]
    assert vars(cli.build_parser(cli._command_of(argv)).parse_args(argv)) == \
        vars(full.parse_args(argv))
    # An unknown command is answered by the whole parser: its usage lists every command.
    r = run("nosuch", "m.stl")
    assert r.returncode == 2 and "invalid choice: 'nosuch'" in r.stderr
    assert "ballast-sweep" in r.stderr


def test_a_real_process_end_to_end(wigley_stl, tmp_path):
    """The whole path in a new process: a table written with -o, and a mistake that ends
    with one line and status 2 (the in-process runner catches neither exit nor output)."""
    out = tmp_path / "t.json"
    r = run_subprocess("hydrostatics", wigley_stl, "--draft", "6.25", "--format", "json",
                       "-o", out)
    assert r.returncode == 0 and r.stdout == ""
    assert r.stderr == "trihydro: wrote %s\n" % out
    row = json.loads(out.read_text())["rows"][0]
    assert row["draft"] == 6.25 and row["volume"] > 0
    r = run_subprocess("hydrostatics", wigley_stl, "--draft", "99")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.startswith("trihydro: error: ") and r.stderr.count("\n") == 1


def test_parse_numbers_includes_stop():
    assert parse_numbers("0:90:2.5")[-1] == 90.0 and len(parse_numbers("0:90:2.5")) == 37
    assert parse_numbers("0.8:7.0:0.1")[-1] == 7.0 and len(parse_numbers("0.8:7.0:0.1")) == 63
    assert parse_numbers("1,2.5,3") == [1.0, 2.5, 3.0]
    assert parse_numbers("0:1:0.3") == [0.0, 0.3, 0.6, 0.9, 1.0]


def test_interrupted_write_keeps_the_old_file(tmp_path, monkeypatch):
    from trihydro.io import output
    target = tmp_path / "table.txt"
    target.write_text("the old table\n")

    class Boom(Exception):
        pass

    def half_then_fail():
        yield "a new table "
        raise Boom()

    with pytest.raises(Boom):
        output.write_atomic(str(target), half_then_fail())
    assert target.read_text() == "the old table\n"
    assert os.listdir(tmp_path) == ["table.txt"]


def test_negative_ranges_need_no_equals_sign():
    from trihydro.cli.main import _join_negative_ranges
    assert _join_negative_ranges(["gz", "m.stl", "--heel", "-30:90:5", "--mass", "3"]) == \
        ["gz", "m.stl", "--heel=-30:90:5", "--mass", "3"]
    assert _join_negative_ranges(["--heel", "-10,0,10"]) == ["--heel=-10,0,10"]
    assert _join_negative_ranges(["--heel", "-5"]) == ["--heel", "-5"]     # argparse copes
    assert _join_negative_ranges(["--heel", "-.5,1"]) == ["--heel=-.5,1"]


@pytest.mark.parametrize("text,value", [("-1e5", -1e5), ("-1.5E-3", -1.5e-3), ("-.5", -0.5),
                                        ("-2", -2.0), ("-1.e2", -100.0), ("-3e+1", -30.0)])
def test_negative_numbers_in_any_notation_are_option_values(text, value):
    """argparse took '-1e5' for an option ("expected one argument"): every option that
    takes a number reads a negative one in any notation."""
    from trihydro.cli.main import build_parser
    p = build_parser("hydrostatics")
    a = p.parse_args(["hydrostatics", "m.json", "--ap", text, "--fp", text, "--x-ref", text,
                      "--draft", text])
    assert (a.ap, a.fp, a.x_ref, a.draft) == (value,) * 3 + (text,)
    a = build_parser("kn").parse_args(["kn", "m.json", "--mass", "1", "--lcg", text,
                                       "--heel", text])
    assert (a.lcg, a.heel) == (value, text)
    assert parse_numbers(text) == [value]


def test_negative_numbers_reach_the_command(wigley_stl):
    r = run("hydrostatics", wigley_stl, "--draft", "0.3", "--ap", "-1e-1", "--fp", "1.5E0",
            "--format", "json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["perpendiculars"]["ap"] == -0.1


@pytest.mark.parametrize("text", ["0,,10", ",10", "10,", "1, ,2"])
def test_an_empty_list_item_is_an_error_naming_the_option(wigley_stl, text):
    r = run("gz", wigley_stl, "--mass", "0.05", "--cog", "0.5,0,0.1", "--heel", text)
    assert r.returncode == 2 and r.stderr.count("trihydro: error:") == 1
    assert ("--heel %r: an empty item in the comma list (expected numbers separated by "
            "single commas)" % text) in r.stderr


def _boxes_payload(tmp_path, boxes):
    """A JSON payload of box hulls: (name, (x0, y0, z0), (x1, y1, z1))."""
    import numpy as np
    from trihydro.hydro.body import Body, Component
    comps = []
    for name, lo, hi in boxes:
        v, f = shapes.box(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2])
        v = np.asarray(v, float) + [lo[0], lo[1] + (hi[1] - lo[1]) / 2, lo[2]]
        comps.append(Component(name, "hull", v, f))
    path = tmp_path / "boxes.json"
    path.write_text(json.dumps(Body(comps, source="boxes").to_payload()))
    return str(path)


def test_hydrostatics_reports_coefficients_per_hull(tmp_path):
    """A catamaran of two box demihulls of different sizes and a pontoon wholly under
    water: each demihull's own coefficients are exactly 1 (its own L, B, T), the overall
    ones divide by the envelope; the criteria take the larger demihull's C_B; the pontoon
    has no waterplane and no coefficients."""
    path = _boxes_payload(tmp_path, [
        ("big", (0.0, 4.0, 0.0), (40.0, 8.0, 6.0)),
        ("small", (10.0, -6.0, 1.0), (30.0, -4.0, 6.0)),
        ("pontoon", (5.0, -1.0, 0.0), (35.0, 1.0, 1.5))])
    T = 3.0
    r = run("hydrostatics", path, "--draft", repr(T), "--format", "json")
    assert r.returncode == 0, r.stderr
    row = json.loads(r.stdout)["rows"][0]
    hulls = {h["name"]: h for h in row["hulls"]}
    assert set(hulls) == {"big", "small", "pontoon"}
    big, small, pon = hulls["big"], hulls["small"], hulls["pontoon"]
    assert (big["lwl"], big["bwl"], big["draft"]) == pytest.approx((40.0, 4.0, 3.0), abs=1e-12)
    assert (small["lwl"], small["bwl"], small["draft"]) == pytest.approx((20.0, 2.0, 2.0),
                                                                         abs=1e-12)
    for h in (big, small):
        for k in ("cb", "cm", "cp", "cwp"):
            assert h[k] == pytest.approx(1.0, abs=1e-12), (h["name"], k)
        assert h["submerged"] is False
    assert pon["submerged"] is True and pon["volume"] == pytest.approx(30 * 2 * 1.5)
    assert all(pon[k] is None for k in ("cb", "cm", "cp", "cwp"))
    # The overall coefficients on the envelope: L 40, B 14 (y -6..8), T 3 from z = 0.
    V = 40 * 4 * 3 + 20 * 2 * 2 + 30 * 2 * 1.5
    assert row["volume"] == pytest.approx(V, rel=1e-12)
    assert row["cb"] == pytest.approx(V / (40 * 14 * 3), rel=1e-12)
    assert row["cb_criteria"] == pytest.approx(1.0, abs=1e-12)
    assert row["cb_criteria_from"] == 'hull "big"'
    assert any("describe none" in n for n in row["coefficient_notes"])
    # The JSON only adds keys.
    from trihydro.hydro.kernel import ROW_KEYS
    assert set(ROW_KEYS) <= set(row)
    # The table says it, the CSV has a column per hull and coefficient.
    t = run("hydrostatics", path, "--draft", repr(T))
    assert "coefficients per hull" in t.stdout and 'Cb of hull "big"' in t.stdout
    c = run("hydrostatics", path, "--draft", repr(T), "--format", "csv")
    rows = list(csv.DictReader(io.StringIO(c.stdout)))
    assert float(rows[0]["cb:small [-]"]) == pytest.approx(1.0, abs=1e-9)
    assert rows[0]["cb:pontoon [-]"] in ("", "nan", "None", "-")
    assert rows[0]["cb_criteria_from"] == 'hull "big"'


def test_hydrostatics_of_one_hull_says_nothing_of_other_hulls(wigley_stl):
    r = run("hydrostatics", wigley_stl, "--draft", "3")
    assert r.returncode == 0 and "coefficients per hull" not in r.stdout
    row = json.loads(run("hydrostatics", wigley_stl, "--draft", "3", "--format",
                         "json").stdout)["rows"][0]
    assert row["cb_criteria_from"] == "overall" and row["cb_criteria"] == row["cb"]
    assert len(row["hulls"]) == 1 and row["coefficient_notes"] == []


def test_a_hull_s_coefficient_above_one_is_said_as_the_overall_ones_are():
    # The trimaran's amas just touch the water at 2.6 m: an ama's Cp is 1.34 (its mid
    # section smaller than its mean section), with no note where an overall one has one.
    row = json.loads(run("hydrostatics", os.path.join(ROOT, "samples", "trimaran.3dm"),
                         "--draft", "2.6", "--format", "json").stdout)["rows"][0]
    ama = next(h for h in row["hulls"] if h["name"] == "Ama port")
    assert ama["cp"] > 1.3
    said = [n for n in row["coefficient_notes"] if n.startswith('hull "Ama port": Cp = ')]
    assert said == ['hull "Ama port": Cp = %.4g > 1 at draft 2.6 m has no meaning as a '
                    "fullness: its section at its mid-length (Ax = %.4g m2) is smaller than "
                    "its mean section V/LWL (%.4g m2)"
                    % (ama["cp"], ama["midship_area"], ama["volume"] / ama["lwl"])]
    main_hull = next(h for h in row["hulls"] if h["name"] == "Main hull")
    assert not any(n.startswith('hull "Main hull"') for n in row["coefficient_notes"])
    assert all(main_hull[k] < 1 for k in ("cb", "cm", "cp", "cwp"))


def test_the_service_reports_the_same_coefficients_per_hull(tmp_path):
    """What the plugin and TH Hydrostatics get: the command line's per-hull records."""
    from trihydro.io.loaders import load
    from trihydro.service.protocol import handle
    path = _boxes_payload(tmp_path, [("big", (0.0, 4.0, 0.0), (40.0, 8.0, 6.0)),
                                     ("small", (10.0, -6.0, 1.0), (30.0, -4.0, 6.0))])
    out = handle({"command": "hydrostatics", "drafts": [3.0], "loops": False},
                 body=load(path))
    assert out["ok"], out
    row = out["result"]["rows"][0]
    cli = json.loads(run("hydrostatics", path, "--draft", "3", "--format",
                         "json").stdout)["rows"][0]
    for key in ("hulls", "cb_criteria", "cb_criteria_from", "coefficient_notes"):
        assert row[key] == cli[key], key
    assert [h["cb"] for h in row["hulls"]] == pytest.approx([1.0, 1.0], abs=1e-12)


def test_progress_off_a_terminal_imports_no_tqdm(monkeypatch):
    """Off a terminal no bar is shown, so tqdm (30 ms of a command's start) is not imported:
    the iterable itself, or a bar that does nothing."""
    import sys
    import types
    from trihydro.cli.common import progress

    class NoImport(types.ModuleType):
        def __getattr__(self, name):
            raise AssertionError("tqdm imported off a terminal")

    monkeypatch.setitem(sys.modules, "tqdm", NoImport("tqdm"))
    monkeypatch.setattr(sys, "stderr", __import__("io").StringIO())
    items = [1, 2, 3]
    assert progress(items, desc="x") is items
    bar = progress(None, total=3, desc="x")
    bar.update()
    bar.update(2)
    bar.close()


def test_a_command_starts_numpy_without_its_hugepage_advice():
    """NUMPY_MADVISE_HUGEPAGE=0 before numpy is imported, unless the user set it; nothing
    once numpy is imported (the variable is read at its import only)."""
    from trihydro.cli.main import no_hugepage_advice
    env = {}
    no_hugepage_advice({}, env)
    assert env == {"NUMPY_MADVISE_HUGEPAGE": "0"}
    env = {"NUMPY_MADVISE_HUGEPAGE": "1"}
    no_hugepage_advice({}, env)
    assert env == {"NUMPY_MADVISE_HUGEPAGE": "1"}
    env = {}
    no_hugepage_advice({"numpy": object()}, env)
    assert env == {}


def test_plane_and_coefficient_messages_print_plain_numbers(tmp_path):
    """A zero normal says so in plain numbers (not np.float64(...)); a coefficient just
    above 1 shows the digits that put it above 1, and a trimmed row's draft says where
    along the body it is read."""
    path = _boxes_payload(tmp_path, [("hull", (0, -5, 0), (100, 5, 10))])
    r = run("hydrostatics", path, "--waterplane", "50,0,4,0,0,0")
    assert r.returncode == 2 and "np.float64" not in r.stderr
    assert "trihydro: error: waterplane: the normal (0, 0, 0) has no direction" in r.stderr
    # (At the aft end: --x-ref off the hulls, -50 here before, is refused.)
    r = run("hydrostatics", path, "--draft", "4", "--x-ref", "0", "--trim", "1")
    assert r.returncode == 0, r.stderr
    assert "boxes.json: cb = 1.218 > 1 at draft 4 m at x = 0 m: " in r.stderr
    assert "= 1 > 1" not in r.stderr
    # The midship section is the vertical station, whatever the trim: a box's C_M is 1
    # (it was 1/cos 1° = 1.00015 from a section square to the trimmed waterplane).
    assert "cm = " not in r.stderr
    r = run("hydrostatics", path, "--draft", "4", "--x-ref", "50", "--trim", "1",
            "--format", "json")
    row = json.loads(r.stdout)["rows"][0]
    assert "cm = " not in r.stderr and row["midship_area"] == pytest.approx(40.0, rel=1e-12)
    assert row["cm"] == pytest.approx(1.0, rel=1e-12)


def _box_model(tmp_path, name, length, breadth, depth, origin=(0.0, 0.0, 0.0)):
    v, f = shapes.box(length, breadth, depth, origin=origin)
    p = tmp_path / name
    p.write_text(json.dumps({"units": "m", "components": [
        {"name": "hull", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    return str(p)


def test_perpendiculars_far_beyond_the_hull_get_a_note(tmp_path):
    # AP/FP 50 m off a 10 m hull: in mm or from another origin? (findingsC F14); within a
    # tenth of the length, or taken from the waterline, no note.
    box = _box_model(tmp_path, "box.json", 10, 4, 3)
    r = run("hydrostatics", box, "--draft", "1", "--trim", "1", "--ap", "-50", "--fp", "60",
            "--format", "csv")
    assert r.returncode == 0, r.stderr
    assert ("note: box.json: the AP (--ap) at x = -50 m lies 50 m aft of the hulls (x = 0 to "
            "10 m, 10 m long): in another unit, or from another origin?" in r.stderr)
    assert "the FP (--fp) at x = 60 m lies 50 m forward of the hulls" in r.stderr
    r = run("hydrostatics", box, "--draft", "1", "--ap", "-0.5", "--fp", "10.9")
    assert r.returncode == 0 and "lies" not in r.stderr, r.stderr
    assert "lies" not in run("hydrostatics", box, "--draft", "1").stderr


def test_a_hull_broader_than_long_gets_a_note_on_its_axes(tmp_path):
    # Length along y (a rotated export): heel would be pitch (findingsC F4).
    rot = _box_model(tmp_path, "rot.json", 4, 10, 3, origin=(-2, 5, 0))
    r = run("hydrostatics", rot, "--draft", "1")
    assert r.returncode == 0, r.stderr
    assert ("note: rot.json: the hull is 10 m along y but 4 m along x: is x along its "
            "length?" in r.stderr)
    r = run("hydrostatics", _box_model(tmp_path, "box.json", 10, 4, 3), "--draft", "1")
    assert "along y" not in r.stderr


def test_hulls_off_the_centreplane_get_a_note(tmp_path):
    # A 4 m wide box at y = 48..52: its "draft" at 10 deg of heel is 9.8 m, read at y = 0
    # (findingsC F24); a hull across y = 0, or with its side on it, gets no note.
    off = _box_model(tmp_path, "off.json", 10, 4, 3, origin=(0, 50, 0))
    r = run("gz", off, "--mass", "41", "--cog", "5,50,1", "--heel", "0,10")
    assert r.returncode == 0, r.stderr
    assert ("note: off.json: the hulls lie at y = 48 to 52 m, their middle 50 m (12.5 "
            "breadths) off y = 0, the centreplane on which the drafts are read (heeled, a "
            "draft there is not the hulls'); place the model on the centreplane (y = 0 "
            "midway across the hulls) unless it is meant" in r.stderr), r.stderr
    for name, origin in (("mid.json", (0, 0, 0)), ("side.json", (0, 2, 0)),
                         ("lean.json", (0, 1.5, 0))):
        r = run("hydrostatics", _box_model(tmp_path, name, 10, 4, 3, origin=origin),
                "--draft", "1")
        assert r.returncode == 0 and "centreplane" not in r.stderr, r.stderr


@pytest.mark.parametrize("attitude,normal", [(("--heel", "90"), "(0, 1, 0)"),
                                             (("--heel", "-90"), "(0, -1, 0)"),
                                             (("--trim", "90"), "(-1, 0, 0)")])
def test_a_vertical_waterplane_says_the_draft_has_no_effect(tmp_path, attitude, normal):
    # Through (x_ref, 0, T) with a horizontal normal: T does not move it (findingsC F6).
    box = _box_model(tmp_path, "box.json", 10, 4, 3, origin=(0, -2, 0))
    r = run("hydrostatics", box, "--drafts", "1,2.5", *attitude, "--format", "json")
    assert r.returncode == 0, r.stderr
    assert ("the waterplane is vertical (normal %s) and passes through (x_ref, 0, T), so "
            "--drafts has no effect on it (every draft gives the same plane)" % normal
            in r.stderr)
    rows = json.loads(r.stdout)["rows"]
    assert rows[0]["volume"] == rows[1]["volume"]
    r = run("hydrostatics", box, "--draft", "1", "--heel", "89")
    assert r.returncode == 0 and "vertical" not in r.stderr


def test_names_with_newlines_and_tabs_stay_on_one_line(tmp_path):
    """G15b: a name holding a newline or a tab (a .3dm's trihydro.name; the payload refuses
    them) split a one-line error in two and a text table's row across lines and columns:
    they are escaped there (\\n, \\t); CSV and JSON, which quote, keep the name."""
    import rhino3dm as r3
    m = r3.File3dm()
    m.Settings.ModelUnitSystem = r3.UnitSystem.Meters
    for name, role, lo, hi in (("Box", "hull", (0, -2, 0), (10, 2, 3)),
                               ("Ama\tport\nnext", "hull", (0, 6, 0), (10, 10, 3)),
                               ("WB\n1", "tank", (2, -1, 0.5), (4, 1, 1.5))):
        a = r3.ObjectAttributes()
        a.SetUserString("trihydro.role", role)
        a.SetUserString("trihydro.name", name)
        m.Objects.AddBrep(r3.Brep.CreateFromBoundingBox(
            r3.BoundingBox(r3.Point3d(*lo), r3.Point3d(*hi))), a)
    p = str(tmp_path / "names.3dm")
    assert m.Write(p, 8)
    r = run("tank", p, "--step", "1")
    assert r.returncode == 2
    err = r.stderr.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("trihydro: error: ")
    assert 'tank "WB\\n1"' in err[0]
    r = run("hydrostatics", p, "--draft", "1")
    assert r.returncode == 0, r.stderr
    row = [ln for ln in r.stdout.splitlines() if "Ama" in ln]
    assert len(row) == 1 and "Ama\\tport\\nnext" in row[0] and "\t" not in r.stdout
