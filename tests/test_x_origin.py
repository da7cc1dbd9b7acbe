"""Table headers named the way the field does, and ``--x-origin model|ap|amidships``.

The printed tables and the CSV measure LCB, LCF and LCG from the chosen origin; the JSON
keeps body axes and only adds ``x_origin``.
"""
import csv
import io
import json

import pytest
import trimesh

from trihydro.cli.main import main
from trihydro.geometry import shapes
from trihydro.io.output import LABELS, _fmt, format_table

AP, FP = 5.3, 55.7          # not round: the shift must be exact, not a coincidence


@pytest.fixture(scope="module")
def box_stl(tmp_path_factory):
    path = tmp_path_factory.mktemp("models") / "box.stl"
    v, f = shapes.box(60.0, 10.0, 6.0)
    trimesh.Trimesh(v, f, process=False).export(str(path))
    return str(path)


def _out(capsys, argv):
    capsys.readouterr()
    assert main(argv) == 0
    return capsys.readouterr().out


def _table(text, first):
    """{header: value text} of the first data row of a table whose header line starts
    with ``first`` (headers may hold one space, so columns are cut at the right edges)."""
    lines = text.splitlines()
    i = next(n for n, ln in enumerate(lines) if ln.split()[:1] == [first])
    head, body = lines[i], lines[i + 2]
    cells, start = {}, 0
    for name in _headers(head):
        end = head.index(name, start) + len(name)
        cells[name] = body[start:end].strip()
        start = end
    return cells


def _headers(line):
    known = sorted(set(LABELS.values()), key=len, reverse=True)
    out, rest = [], line.strip()
    while rest:
        name = next((k for k in known if rest.startswith(k + " ") or rest == k),
                    rest.split()[0])
        out.append(name)
        rest = rest[len(name):].strip()
    return out


def test_table_headers_are_labels_and_csv_keeps_keys(box_stl, capsys):
    argv = ["hydrostatics", box_stl, "--draft", "2"]
    text = _out(capsys, argv)
    head = _headers(text.splitlines()[1])
    assert head == [LABELS[k] for k in ("draft", "heel", "trim", "displacement", "volume",
                                        "lcb", "tcb", "vcb", "waterplane_area", "lcf",
                                        "tcf", "bmt", "bml", "kmt", "kml", "wetted_area",
                                        "tpc", "mct", "lwl", "bwl", "midship_area", "cb",
                                        "cm", "cp", "cwp")]
    assert {"Displacement", "LCB", "KMt", "MTc", "TPc", "WPA", "WSA", "Ax"} <= set(head)
    csv_head = _out(capsys, argv + ["--format", "csv"]).splitlines()[0]
    assert csv_head.startswith("draft [m],heel [deg],trim [deg],volume [m3],displacement [t]")
    eq = _out(capsys, ["equilibrium", box_stl, "--mass", "1230", "--cog", "27,0,3",
                       "--ap", str(AP), "--fp", str(FP)])
    assert {"T AP", "T FP", "T mid", "T LCF", "Trim by stern", "LCG", "GMt", "GMl"} <= set(
        _table(eq, "Draft"))
    # The formatter prints the keys themselves when asked to.
    assert format_table([{"lcb": 1.0}], ["lcb"], labels={}).splitlines()[0].strip() == "lcb"
    assert format_table([{"lcb": 1.0}], ["lcb"]).splitlines()[0].strip() == "LCB"


@pytest.mark.parametrize("origin", ["ap", "amidships"])
def test_hydrostatics_positions_from_the_origin(box_stl, capsys, origin):
    x0 = AP if origin == "ap" else 0.5 * (AP + FP)
    base = ["hydrostatics", box_stl, "--draft", "1,2", "--ap", str(AP), "--fp", str(FP)]
    js = json.loads(_out(capsys, base + ["--format", "json"]))
    jo = json.loads(_out(capsys, base + ["--x-origin", origin, "--format", "json"]))
    # JSON: body axes, unchanged but for the added key.
    assert js["x_origin"] == {"name": "model", "x": 0.0}
    assert jo.pop("x_origin") == {"name": origin, "x": x0}
    js.pop("x_origin")
    assert jo == js
    rows = list(csv.DictReader(io.StringIO(_out(capsys, base + ["--x-origin", origin,
                                                              "--format", "csv"]))))
    for r, j in zip(rows, js["rows"]):
        assert float(r["lcb [m]"]) == j["lcb"] - x0
        assert float(r["lcf [m]"]) == j["lcf"] - x0
        assert float(r["tcb [m]"]) == j["tcb"] and float(r["vcb [m]"]) == j["vcb"]
        assert float(r["draft_ap [m]"]) == j["draft_ap"]
    text = _out(capsys, base + ["--x-origin", origin])
    cells = _table(text, "Draft")
    assert cells["LCB"] == _fmt(js["rows"][0]["lcb"] - x0)
    assert cells["LCF"] == _fmt(js["rows"][0]["lcf"] - x0)
    assert "model x = %.4f m" % x0 in text.splitlines()[0]
    # A box upright: the centre of buoyancy is at its middle, x = 30 m.
    assert js["rows"][0]["lcb"] == pytest.approx(30.0, abs=1e-12)


def test_equilibrium_and_gz_positions_from_the_ap(box_stl, capsys):
    load = ["--mass", "1230", "--cog", "27,0,3", "--ap", str(AP), "--fp", str(FP)]
    eq = ["equilibrium", box_stl, *load]
    js = json.loads(_out(capsys, eq + ["--format", "json"]))
    jo = json.loads(_out(capsys, eq + ["--x-origin", "ap", "--format", "json"]))
    assert jo.pop("x_origin") == {"name": "ap", "x": AP}
    js.pop("x_origin")
    assert jo == js
    r = next(csv.DictReader(io.StringIO(_out(capsys, eq + ["--x-origin", "ap",
                                                           "--format", "csv"]))))
    assert float(r["lcb [m]"]) == js["cob"][0] - AP
    assert float(r["lcg [m]"]) == js["cog"][0] - AP == 27.0 - AP
    cells = _table(_out(capsys, eq + ["--x-origin", "ap"]), "Draft")
    assert cells["LCB"] == _fmt(js["cob"][0] - AP) and cells["LCG"] == _fmt(27.0 - AP)
    gz = ["gz", box_stl, *load, "--heel", "0,10"]
    gj = json.loads(_out(capsys, gz + ["--format", "json"]))
    go = json.loads(_out(capsys, gz + ["--x-origin", "amidships", "--format", "json"]))
    assert go.pop("x_origin") == {"name": "amidships", "x": 0.5 * (AP + FP)}
    gj.pop("x_origin")
    assert go == gj
    rows = list(csv.DictReader(io.StringIO(_out(capsys, gz + ["--x-origin", "amidships",
                                                              "--format", "csv"]))))
    for r, p in zip(rows, gj["points"]):
        assert float(r["lcb [m]"]) == p["cob"][0] - 0.5 * (AP + FP)


def _same_but_origin(capsys, argv, origin, x0):
    """The JSON of ``argv`` with ``--x-origin origin``: body axes, only ``x_origin`` added."""
    js = json.loads(_out(capsys, argv + ["--format", "json"]))
    jo = json.loads(_out(capsys, argv + ["--x-origin", origin, "--format", "json"]))
    assert js.pop("x_origin") == {"name": "model", "x": 0.0}
    assert jo.pop("x_origin") == {"name": origin, "x": x0}
    assert jo == js
    return js


def test_kn_lcg_from_the_origin(box_stl, capsys):
    x0 = 0.5 * (AP + FP)
    argv = ["kn", box_stl, "--mass", "1230,1500", "--heel", "0,10", "--ap", str(AP),
            "--fp", str(FP)]
    js = _same_but_origin(capsys, argv, "amidships", x0)
    lcg = [c["lcg"] for c in js["curves"]]
    assert lcg == pytest.approx([30.0, 30.0], abs=1e-12)     # the box's upright LCB
    rows = list(csv.DictReader(io.StringIO(_out(capsys, argv + ["--x-origin", "amidships",
                                                              "--format", "csv"]))))
    assert [float(r["lcg [m]"]) for r in rows] == [lcg[0] - x0] * 2 + [lcg[1] - x0] * 2
    text = _out(capsys, argv + ["--x-origin", "amidships"])
    assert _table(text, "Displacement")["LCG"] == _fmt(lcg[0] - x0)
    assert "LCG from amidships" in text.splitlines()[0]


def test_criteria_summary_lcg_from_the_origin(box_stl, capsys):
    argv = ["criteria", box_stl, "--mass", "1230", "--cog", "27,0,3", "--heel", "0:60:5",
            "--ap", str(AP), "--fp", str(FP)]
    _same_but_origin(capsys, argv, "ap", AP)
    text = _out(capsys, argv + ["--x-origin", "ap"])
    line = next(ln for ln in text.splitlines() if "LCG from the AP" in ln)
    assert line.split()[-2] == _fmt(27.0 - AP)
    assert "x positions from the AP (model x = %.4f m" % AP in text


def test_tank_loading_and_limiting_kg_lcg_from_the_origin(tmp_path, capsys):
    """The tank's calibration table, the loading listing and the limiting-KG table (its
    LCG column): from the AP, the JSON in body axes."""
    from stubs.docs3dm import box_model
    path = box_model(str(tmp_path / "t.3dm"))            # tank WB1 x 12..18 m
    base = ["tank", path, "--soundings", "0,1,2", "--ap", str(AP), "--fp", str(FP)]
    js = _same_but_origin(capsys, base, "ap", AP)
    rows = list(csv.DictReader(io.StringIO(_out(capsys, base + ["--x-origin", "ap",
                                                              "--format", "csv"]))))
    body_lcg = [r["lcg"] for r in js["tanks"][0]["rows"]]
    assert body_lcg[1] == pytest.approx(15.0, abs=1e-12)
    assert [float(r["lcg [m]"]) for r in rows[1:]] == [x - AP for x in body_lcg[1:]]
    text = _out(capsys, base + ["--x-origin", "ap"])
    assert "x %s..%s" % ("%.4g" % (12 - AP), "%.4g" % (18 - AP)) in text
    cond = tmp_path / "c.toml"
    cond.write_text("[lightship]\nmass = 1000.0\ncog = [20.0, 0.0, 3.0]\n"
                    "[tanks.WB1]\nfill = 0.5\n")
    lo = ["loading", path, "--loading", str(cond), "--ap", str(AP), "--fp", str(FP)]
    lj = _same_but_origin(capsys, lo, "ap", AP)
    rows = list(csv.DictReader(io.StringIO(_out(capsys, lo + ["--x-origin", "ap",
                                                            "--format", "csv"]))))
    assert [float(r["lcg [m]"]) for r in rows] == [r["lcg"] - AP for r in lj["rows"]]
    assert "LCG %.4f m" % (lj["loading"]["lcg"] - AP) in _out(capsys, lo + ["--x-origin",
                                                                            "ap"])
    lk = ["limiting-kg", path, "--displacements", "1000", "--heel", "0:60:10", "--tol",
          "0.5", "--ap", str(AP), "--fp", str(FP)]
    kj = _same_but_origin(capsys, lk, "ap", AP)
    r = next(csv.DictReader(io.StringIO(_out(capsys, lk + ["--x-origin", "ap",
                                                         "--format", "csv"]))))
    assert float(r["lcg [m]"]) == kj["rows"][0]["lcg"] - AP
