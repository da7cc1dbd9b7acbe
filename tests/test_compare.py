"""compare and export: every reader against its sample file (tests/data, written by
tests/data/make_samples.py in the programs' layouts), a round trip through each export
layout, a value perturbed out of its band, and bad input."""
import json
import math
import os

import pytest

from conftest import ROOT
from trihydro.cli.main import main
from trihydro.errors import TrihydroError
from trihydro.io.compare import (attitude_rotation, compare, load_tolerances)
from trihydro.io.theirs import read_theirs
from trihydro.geometry.plane import normal_from_angles

DATA = os.path.join(ROOT, "tests", "data")
MODEL = os.path.join(ROOT, "samples", "trimaran.3dm")
FT, LT = 0.3048, 1.0160469088


@pytest.fixture(scope="module")
def body():
    import trihydro
    return trihydro.load(MODEL)


@pytest.fixture(scope="module")
def payload(body, tmp_path_factory):
    """The sampled trimaran as a JSON payload: the CLI reads it without sampling again."""
    p = tmp_path_factory.mktemp("model") / "trimaran.json"
    p.write_text(json.dumps(body.to_payload()))
    return str(p)


def data(name):
    return os.path.join(DATA, name)


def test_rotation_matches_the_attitude_convention():
    for heel, trim in ((5.0, 0.2), (-30.0, 3.0), (170.0, -10.0)):
        R = attitude_rotation(heel, trim)
        k = normal_from_angles(heel, trim)
        assert (R @ k) == pytest.approx([0, 0, 1], abs=1e-15)
        assert (R @ R.T) == pytest.approx(__import__("numpy").eye(3), abs=1e-15)


def test_maxsurf_reader(body):
    f = read_theirs(data("maxsurf_condition.txt"))
    assert f.program == "MAXSURF Stability" and f.verified and not f.unmapped
    hyd, gz = f.records
    assert hyd.kind == "hydrostatics" and hyd.attitude == {"draft": 3.3, "heel": 0.0,
                                                           "trim": -0.0}
    assert hyd.values["kmt"] == 14.214 and hyd.values["kg"] == 7.5
    assert gz.kind == "gz" and gz.condition == {"displacement": 1400.0, "lcg": 35.78,
                                                "kg": 7.5, "tcg": 0.0}
    # "Trim angle (+ve by stern)": the sign is turned to trihydro's bow-down.
    assert [p["trim"] for p in gz.points][-1] == 2.13
    cmp = compare(body, [f])
    assert cmp.passed and {"gz", "kmt", "gmt", "mct", "draft_fp"} <= set(cmp.quantities())


def test_orca3d_readers(body):
    f = read_theirs(data("orca3d_hydrostatics.csv"))
    assert f.program == "Orca3D" and len(f.records) == 2
    r = f.records[1]
    assert r.attitude == {"origin_depth": pytest.approx(3.1094), "heel": 5.0, "trim": 0.2}
    assert r.values["displacement"] == pytest.approx(1399.992)        # kg -> t
    assert r.values["lcb"] == pytest.approx(36.3439)                  # mm -> m
    assert "cp" not in r.values and "cm" not in r.values              # 0 without sections
    assert any("Cp and Cx as 0" in n for n in f.notes)
    cmp = compare(body, [f, read_theirs(data("orca3d_stability.csv"))])
    assert cmp.passed
    tcb = [x for x in cmp.rows if x.quantity == "tcb" and "heel 5" in x.attitude][0]
    assert abs(tcb.diff) < 1e-4


def test_rhinomarine_reader(body):
    f = read_theirs(data("rhinomarine_report.html"))
    assert f.program == "RhinoMarine"
    hyd, gz = f.records
    assert hyd.values["displacement"] == pytest.approx(1400.449)      # decimal comma
    assert "kmt" not in hyd.values                                    # M Trans is not KM
    assert hyd.values["mt_above_wp"] == pytest.approx(10.9145, abs=1e-3)
    assert gz.condition["kg"] == 7.5 and "lcg" not in gz.condition
    cmp = compare(body, [f])
    assert cmp.passed
    assert any("no LCG" in n for n in cmp.notes)


def test_a_gz_table_without_tcg_is_noted(body, tmp_path):
    """A missing TCG is taken as 0, as a missing LCG is found: each with a note (F9)."""
    t = tmp_path / "g.csv"
    t.write_text("heel [deg],gz [m],displacement [t],kg [m],lcg [m]\n0,0,1400,7.5,35.78\n"
                 "10,0.7244,1400,7.5,35.78\n")
    cmp = compare(body, [read_theirs(str(t))])
    assert ("g.csv, line 2: no TCG in their file: G put on the centre plane (TCG 0)"
            in cmp.notes)
    t.write_text("heel [deg],gz [m],displacement [t],kg [m],lcg [m],tcg [m]\n"
                 "0,0,1400,7.5,35.78,0\n10,0.7244,1400,7.5,35.78,0\n")
    assert not [n for n in compare(body, [read_theirs(str(t))]).notes if "TCG" in n]


def test_ghs_reader(body):
    f = read_theirs(data("ghs_ra.txt"))
    assert f.program == "GHS" and not f.unmapped
    hyd = [r for r in f.records if r.kind == "hydrostatics"]
    gz = [r for r in f.records if r.kind == "gz"][0]
    assert len(hyd) == 3 and hyd[1].attitude["draft"] == pytest.approx(10.827 * FT)
    assert hyd[1].values["displacement"] == pytest.approx(1378.3 * LT)
    assert hyd[1].values["lcb"] == pytest.approx(117.380 * FT)        # "f": forward, > 0
    assert gz.condition["displacement"] == pytest.approx(1377.89 * LT)
    assert gz.condition["lcg"] == pytest.approx(117.388 * FT)
    assert gz.points[3]["heel"] == 15.0 and gz.points[3]["gz"] == pytest.approx(3.495 * FT)
    assert gz.points[3]["area"] == pytest.approx(27.690 * FT * math.pi / 180)
    cmp = compare(body, [f])
    assert cmp.passed and "area" in cmp.quantities()


def test_navaltoolbox_reader_and_its_frame(body):
    f = read_theirs(data("navaltoolbox.json"))
    assert f.program == "NavalToolbox 0.9.3"
    assert all(r.frame == "navaltoolbox" for r in f.records if r.kind == "hydrostatics")
    cmp = compare(body, [f])
    assert cmp.passed
    heeled = [r for r in cmp.rows if "heel 5" in r.attitude]
    assert max(r.ratio for r in heeled if r.quantity in ("lcb", "tcb", "vcb")) < 1e-3
    assert any("float32" in n for n in cmp.notes)


def test_generic_reader_decimal_commas(body):
    f = read_theirs(data("generic_hydrostatics.csv"))
    assert f.program == "generic table" and len(f.records) == 3
    assert f.records[1].values["displacement"] == pytest.approx(1400.4492)
    assert compare(body, [f]).passed


@pytest.mark.parametrize("layout", ["maxsurf", "orca3d", "csv"])
def test_round_trip_within_1e9(layout, payload, tmp_path, capsys):
    cases = [["--drafts", "2.5,3.3,4.1"], ["--mass", "1400", "--cog", "35.78,0.3,7.5",
                                          "--heel", "0:60:10"]]
    if layout == "maxsurf":
        cases = [cases[0] + cases[1]]
    for i, extra in enumerate(cases):
        out = tmp_path / ("ours%d.%s" % (i, "txt" if layout == "maxsurf" else "csv"))
        assert main(["-q", "export", payload, "--as", layout, "-o", str(out)] + extra) == 0
        js = tmp_path / "cmp.json"
        assert main(["-q", "compare", payload, str(out), "--format", "json", "-o",
                     str(js)]) == 0
        obj = json.loads(js.read_text())
        assert obj["passed"] and obj["rows"]
        for r in obj["rows"]:
            assert abs(r["diff"]) <= 1e-9 * max(1.0, abs(r["theirs"])), r
        qs = {r["quantity"] for r in obj["rows"]}
        assert ("gz" in qs) == ("--mass" in extra)


def test_round_trip_of_our_own_hydrostatics_csv_is_exact(payload, tmp_path, capsys):
    """compare reads `hydrostatics --format csv` (draft and draft_mid both there): every
    quantity equal, wherever the draft was taken (F18)."""
    for extra in (["--drafts", "2.5:4.1:0.8"], ["--draft", "3.3", "--heel", "5", "--trim",
                                                 "0.5", "--x-ref", "40"],
                  ["--waterplane", "40,1,3.3,0.01,0.05,1"]):
        own = tmp_path / "own.csv"
        assert main(["-q", "hydrostatics", payload, "--format", "csv", "-o", str(own)]
                    + extra) == 0
        js = tmp_path / "cmp.json"
        assert main(["-q", "compare", payload, str(own), "--format", "json", "-o",
                     str(js)]) == 0
        obj = json.loads(js.read_text())
        assert obj["passed"] and obj["files"][0]["unmapped"] == []
        assert obj["files"][0]["program"] == "trihydro hydrostatics CSV"
        assert len({r["attitude"] for r in obj["rows"]}) == (3 if "--drafts" in extra else 1)
        assert {"displacement", "kmt", "lcb", "draft_ap", "mct"} <= {r["quantity"]
                                                                     for r in obj["rows"]}
        for r in obj["rows"]:
            assert r["diff"] == 0.0, r


def test_our_own_csv_says_its_origin_perpendiculars_station_and_density(payload, tmp_path,
                                                                         capsys):
    """A CSV of --x-origin ap printed LCB, LCF from the AP with nothing to say so, and its
    AP/FP drafts were at its --ap/--fp: compare found them 10x out of band. The CSV adds
    (after px ... nz, the columns before unchanged) x_origin, x_ap, x_fp, x_ref and rho,
    and compare reads them: every option of hydrostatics compares equal, exactly."""
    import csv
    cases = (["--drafts", "2.5:4.1:0.8", "--x-origin", "ap", "--ap", "5"],
             ["--drafts", "2.5:4.1:0.8", "--x-origin", "amidships", "--ap", "5", "--fp",
              "45"],
             ["--drafts", "2.5:4.1:0.8", "--trim", "1", "--ap", "5", "--fp", "45"],
             ["--draft", "3.3", "--heel", "5", "--trim", "-0.5", "--x-ref", "40", "--ap",
              "2", "--fp", "47", "--x-origin", "ap"],
             ["--waterplane", "40,1,3.3,0.01,0.05,1", "--x-origin", "ap", "--ap", "3",
              "--x-ref", "20"],
             ["--drafts", "2.5,3.3", "--rho", "1.0", "--trim", "0.3", "--x-origin", "ap"])
    for extra in cases:
        own = tmp_path / "own.csv"
        assert main(["-q", "hydrostatics", payload, "--format", "csv", "-o", str(own)]
                    + extra) == 0
        header = next(csv.reader(own.open()))
        assert header[-11:] == ["px", "py", "pz", "nx", "ny", "nz", "x_origin [m]",
                                "x_ap [m]", "x_fp [m]", "x_ref [m]", "rho [t/m3]"]
        js = tmp_path / "cmp.json"
        assert main(["-q", "compare", payload, str(own), "--format", "json", "-o",
                     str(js)]) == 0, extra
        obj = json.loads(js.read_text())
        assert obj["passed"] and obj["files"][0]["unmapped"] == []
        assert {"displacement", "lcb", "lcf", "draft_ap", "draft_fp", "mct"} <= {
            r["quantity"] for r in obj["rows"]}
        for r in obj["rows"]:
            assert r["diff"] == 0.0, (extra, r)
        shifted = [n for n in obj["notes"] if "its LCB and LCF are measured" in n]
        assert len(shifted) == ("--ap" in extra and "--x-origin" in extra), obj["notes"]
        if "--fp" in extra and "--x-ref" not in extra:
            assert "drafts at AP/FP are taken at its perpendiculars x = 5 and 45 m (its " \
                "x_ap, x_fp columns)" in obj["notes"]
    assert shifted == []
    assert ("own.csv: its rows are at rho = 1 t/m3 (its rho column), compared at that "
            "density, not --rho 1.025") in obj["notes"]
    # A CSV of before these columns: read as from the model origin, as it was.
    own = tmp_path / "old.csv"
    assert main(["-q", "hydrostatics", payload, "--drafts", "2.5,3.3", "--format", "csv",
                 "-o", str(own)]) == 0
    rows = list(csv.reader(own.open()))
    own.write_text("".join(",".join(r[:-5]) + "\n" for r in rows))
    assert main(["-q", "compare", payload, str(own), "--format", "json"]) == 0
    assert all(r["diff"] == 0.0 for r in json.loads(capsys.readouterr().out)["rows"])
    # A cell that is not a number: one line naming the row and the column.
    rows[2][-4] = "x"
    own.write_text("".join(",".join(r) + "\n" for r in rows))
    assert main(["-q", "compare", payload, str(own)]) == 2
    assert capsys.readouterr().err == (
        "trihydro: error: old.csv, line 3: column x_ap is 'x', not a number (trihydro's own "
        "hydrostatics CSV)\n")


def test_perturbed_value_fails_with_its_row(payload, tmp_path, capsys):
    text = open(data("maxsurf_condition.txt")).read()
    bad = tmp_path / "maxsurf_bad.txt"
    # KMt 14.214 m -> 14.414 m: 0.2 m off, the band is max(1 %, 5 cm) = 0.142 m.
    assert "KMt m                         14.214" in text
    bad.write_text(text.replace("KMt m                         14.214",
                                "KMt m                         14.414"))
    js = tmp_path / "cmp.json"
    assert main(["-q", "compare", payload, str(bad), "--format", "json", "-o", str(js)]) == 1
    obj = json.loads(js.read_text())
    out = [r for r in obj["rows"] if r["passed"] is False]
    assert len(out) == 1 and out[0]["quantity"] == "kmt"
    assert out[0]["where"].endswith("line 29") and out[0]["theirs"] == 14.414
    assert out[0]["ratio"] == pytest.approx(0.2 / 0.14414, abs=0.01)
    summ = {s["quantity"]: s for s in obj["summary"]}
    assert summ["kmt"]["out_of_band"] == 1 and summ["kmt"]["passed"] is False
    assert summ["gmt"]["passed"] is True
    # The table output names it too, and a tolerance file can widen the band.
    tol = tmp_path / "tol.toml"
    tol.write_text("[tolerance.kmt]\nabsolute = 0.25\nsource = 'test'\n")
    assert main(["-q", "compare", payload, str(bad), "--tolerances", str(tol)]) == 0
    assert load_tolerances(str(tol))["kmt"].absolute == 0.25
    assert load_tolerances(str(tol))["gz"].relative == 0.05       # the rest stays UR L5


def test_plots_one_png_per_quantity(body, tmp_path):
    from trihydro.plots.compare import plot_comparison
    cmp = compare(body, [read_theirs(data("generic_hydrostatics.csv"))])
    paths = plot_comparison(cmp, str(tmp_path / "plots"))
    assert sorted(os.path.basename(p) for p in paths) == sorted(
        "compare_%s.png" % q for q in cmp.quantities())
    assert all(os.path.getsize(p) > 5000 for p in paths)


def test_a_one_record_plot_shows_our_value_too(body, tmp_path, monkeypatch):
    # One draft compared: "ours" was a line of one point, drawn as nothing, under an axis
    # offset (+1.4004e3) (findingsI F15).
    from trihydro.plots import compare as pc
    t = tmp_path / "one.csv"
    t.write_text("Draft (m),Displacement (t)\n3.3,1400.449\n")
    cmp = compare(body, [read_theirs(str(t))])
    figs = []
    real = pc.subplots

    def keep(*a, **k):
        fig, axes = real(*a, **k)
        figs.append((fig, axes))
        return fig, axes
    monkeypatch.setattr(pc, "subplots", keep)
    pc.plot_comparison(cmp, str(tmp_path / "plots"))
    fig, (ax, _) = next(f for f in figs if "displacement" in f[0].axes[0].get_title())
    ours = next(ln for ln in ax.get_lines() if ln.get_label().startswith("trihydro"))
    assert len(ours.get_xdata()) == 1 and ours.get_marker() not in ("None", "", None)
    fig.canvas.draw()
    assert ax.yaxis.get_offset_text().get_text() == ""


def test_bad_input(body, payload, tmp_path, capsys):
    junk = tmp_path / "notes.txt"
    junk.write_text("hello\nthis is no results file\n")
    with pytest.raises(TrihydroError) as e:
        read_theirs(str(junk))
    assert "not a results file" in str(e.value)
    for fmt in ("maxsurf", "orca3d", "rhinomarine", "ghs", "navaltoolbox", "generic"):
        assert fmt in str(e.value)
    # An unmapped header is listed, never guessed.
    t = tmp_path / "t.csv"
    t.write_text("Draft (m),Displacement (t),Zorgl (m)\n3.3,1400.449,5\n")
    f = read_theirs(str(t))
    assert f.unmapped == ["Zorgl (m) (header of line 1)"]
    assert compare(body, [f]).passed
    # Units missing: an error, unless --their-units.
    t.write_text("Draft,Displacement\n3.3,1400.449\n")
    with pytest.raises(TrihydroError, match="--their-units"):
        read_theirs(str(t))
    f = read_theirs(str(t), their_units=["m,t"])
    assert f.records[0].values["displacement"] == 1400.449
    f = read_theirs(str(t), their_units=["ft,LT"])
    assert f.records[0].attitude["draft"] == pytest.approx(3.3 * FT)
    # No common drafts: said in plain words.
    t.write_text("Draft (m),Displacement (t)\n50,90000\n60,99000\n")
    with pytest.raises(TrihydroError, match="no drafts or heels in common"):
        compare(body, [read_theirs(str(t))])
    # The CLI: one line, exit 2.
    assert main(["compare", payload, str(junk)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("trihydro: error: notes.txt: not a results file")
    # A mapping file maps what the synonyms do not know.
    t.write_text("Tiefgang mittschiffs (m);Verdr. (t)\n3,3;1400,449\n")
    m = tmp_path / "map.toml"
    m.write_text('[columns]\n"Tiefgang mittschiffs" = "draft"\n"Verdr." = "displacement"\n')
    f = read_theirs(str(t), mapping=str(m))
    assert f.records[0].attitude["draft"] == 3.3 and not f.unmapped
    with pytest.raises(TrihydroError, match="no header row maps"):
        read_theirs(str(t))


def test_xlsx_tables_read_like_csv(body, tmp_path):
    """An Orca3D export saved as Excel and a generic XLSX: numbers stay numbers, units from
    the cells and the headers."""
    import csv
    import openpyxl
    for name, reader in (("orca3d_hydrostatics.csv", "Orca3D"),
                         ("generic_hydrostatics.csv", "generic table")):
        wb = openpyxl.Workbook()
        ws = wb.active
        delim = ";" if name.startswith("generic") else ","
        for row in csv.reader(open(data(name), encoding="utf-8"), delimiter=delim):
            ws.append([float(c.replace(",", ".")) if delim == ";" and c[:1].isdigit() else c
                       for c in row])
        path = tmp_path / (name[:-4] + ".xlsx")
        wb.save(str(path))
        f = read_theirs(str(path))
        assert f.program == reader
        assert compare(body, [f]).passed
        ref = read_theirs(data(name))
        assert [r.values for r in f.records] == [r.values for r in ref.records]


def test_kn_table_and_loading_condition(body, tmp_path):
    from trihydro.stability.kn import kn_curves
    from trihydro.loading.resolve import load_loading
    kn = kn_curves(body, [1400.0], [10.0, 30.0])
    t = tmp_path / "kn.csv"
    t.write_text("Displacement (t),Heel (deg),KN (m)\n" + "".join(
        "1400,%g,%.4f\n" % (h, v) for h, v in zip(kn.heels, kn.kn[0])))
    f = read_theirs(str(t))
    assert [r.kind for r in f.records] == ["kn"]
    cmp = compare(body, [f])
    assert cmp.passed and cmp.quantities() == ["kn"]
    # Their GZ table checked against a loading file of the same condition ...
    cond = tmp_path / "ls.toml"
    cond.write_text("[lightship]\nmass = 1400.0\ncog = [35.78, 0.0, 7.5]\n")
    load = load_loading(str(cond), body).load()
    cmp = compare(body, [read_theirs(data("orca3d_stability.csv"))], loading=load)
    assert cmp.passed
    # ... and a loading of another displacement is refused in plain words.
    heavy = os.path.join(ROOT, "samples", "loading", "trimaran_ballast.toml")
    with pytest.raises(TrihydroError, match="not of the same condition"):
        compare(body, [read_theirs(data("orca3d_stability.csv"))],
                loading=load_loading(heavy, body).load())
    # Heels no program prints: no common heels.
    t.write_text("Displacement (t),Heel (deg),KN (m)\n1400,200,1.0\n")
    with pytest.raises(TrihydroError, match="no common heels"):
        compare(body, [read_theirs(str(t))])


def test_no_output_over_an_input(payload, tmp_path, capsys):
    """-o and --plot DIR are refused, before any work, on any input: a results file, the
    mapping, the tolerances, the loading; the folder must be one; a file given twice."""
    theirs = tmp_path / "theirs.csv"
    theirs.write_text(open(data("generic_hydrostatics.csv")).read())
    other = tmp_path / "other.csv"
    other.write_text(theirs.read_text())
    mapping, tol, cond = (tmp_path / n for n in ("map.toml", "tol.toml", "ls.toml"))
    mapping.write_text("[columns]\n")
    tol.write_text("[tolerance.kmt]\nabsolute = 0.25\n")
    cond.write_text("[lightship]\nmass = 1400.0\ncog = [35.78, 0.0, 7.5]\n")
    before = {p: p.read_bytes() for p in (theirs, other, mapping, tol, cond)}
    for extra, out, desc in (([], theirs, "results file"),
                             ([str(other)], other, "results file"),
                             (["--mapping", str(mapping)], mapping, "mapping file"),
                             (["--tolerances", str(tol)], tol, "tolerance file"),
                             (["--loading", str(cond)], cond, "loading condition file")):
        assert main(["compare", payload, str(theirs)] + extra + ["-o", str(out)]) == 2
        assert ("-o %s is the %s: refusing to write over an input" % (out, desc)
                in capsys.readouterr().err)
    plots = tmp_path / "plots"
    plots.mkdir()
    inside = plots / "compare_draft.png"
    inside.write_text(theirs.read_text())
    before[inside] = inside.read_bytes()
    assert main(["compare", payload, str(inside), "--plot", str(plots)]) == 2
    assert "is the results file: refusing" in capsys.readouterr().err
    assert main(["compare", payload, str(theirs), "--plot", str(theirs)]) == 2
    err = capsys.readouterr().err
    assert err == "trihydro: error: --plot %s: is not a folder\n" % theirs
    assert main(["compare", payload, str(theirs), "--plot", "/proc/x"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("trihydro: error: --plot /proc/x: cannot write in the folder /proc")
    assert main(["compare", payload, str(theirs), str(tmp_path / ".." / tmp_path.name
                                                      / "theirs.csv")]) == 2
    assert "is given twice" in capsys.readouterr().err
    assert all(p.read_bytes() == b for p, b in before.items())
    # A folder that does not exist yet is made.
    assert main(["-q", "compare", payload, str(theirs), "--plot",
                 str(tmp_path / "new" / "dir")]) == 0
    assert (tmp_path / "new" / "dir" / "compare_displacement.png").exists()


def test_rho_in_kg_per_m3_is_refused(payload, tmp_path, capsys):
    for argv in (["compare", payload, data("generic_hydrostatics.csv")],
                 ["export", payload, "--as", "csv", "--drafts", "3"]):
        assert main(argv + ["--rho", "1025"]) == 2
        assert "not kg/m³ (give --rho 1.025)" in capsys.readouterr().err


def test_contradictions_are_refused_not_resolved(payload, tmp_path, capsys):
    """Two units of one dimension, a quantity in two columns (or mapped twice), rows of
    another width than the header, a MAXSURF row of non-finite or too few values and
    their G in mm: each one error line that names the place."""
    t = tmp_path / "t.csv"
    t.write_text("Draft,Displacement\n3.3,1400.449\n")
    for units, msg in ((["m,t,kg"], "t and kg are both mass units"),
                       (["m,t,deg,rad"], "deg and rad are both angle units"),
                       (["m,t", "ft"], "m and ft are both length units")):
        with pytest.raises(TrihydroError, match="--their-units: " + msg):
            read_theirs(str(t), their_units=units)
    assert read_theirs(str(t), their_units=["m,t,t"]).records    # the same unit twice
    t.write_text("Draft (m),Displacement (t),Displacement [t]\n3.3,1400.449,1400\n")
    with pytest.raises(TrihydroError) as e:
        read_theirs(str(t))
    assert str(e.value) == ("t.csv, header of line 1: columns 'Displacement (t)' and "
                            "'Displacement [t]' are both displacement: keep one (or map "
                            "one to another quantity)")
    t.write_text("Tiefgang;Verdr.;Disp (t)\n3,3;1400,449;1400\n")
    m = tmp_path / "map.toml"
    m.write_text('[columns]\n"Tiefgang" = "draft"\n"Verdr." = "displacement"\n')
    with pytest.raises(TrihydroError, match="columns 'Verdr.' and 'Disp \\(t\\)' are both"):
        read_theirs(str(t), mapping=str(m))
    for text, msg in (("Draft (m),Displacement (t),KMt (m)\n3.3,1400.449,14.2\n3.4,1450\n",
                       "t.csv, line 3: 2 cells where the header on line 1 has 3"),
                      ("Draft (m),Displacement (t)\n3.3,1400.449,5\n",
                       "t.csv, line 2: 3 cells where the header on line 1 has 2")):
        t.write_text(text)
        with pytest.raises(TrihydroError) as e:
            read_theirs(str(t))
        assert str(e.value) == msg
    t.write_text("Draft (m),Displacement (t),\n3.3,1400.449,\n")     # a trailing delimiter
    assert read_theirs(str(t)).records
    text = open(data("maxsurf_condition.txt")).read()
    ms = tmp_path / "ms.txt"
    for old, new, msg in (
            ("KG m                          7.500", "KG m                          nan",
             "ms.txt, line 24: 'nan' is not a finite number"),
            ("GZ m                   -0.000  0.431  0.724  1.065  1.444  1.862  2.081  "
             "1.476  0.828  0.298", "GZ m    -0.000  0.431  0.724",
             "ms.txt, line 43: GZ m has 3 value(s) where Heel to Starboard deg (line 42) "
             "has 10")):
        assert old in text
        ms.write_text(text.replace(old, new))
        with pytest.raises(TrihydroError) as e:
            read_theirs(str(ms))
        assert str(e.value) == msg
    old = "Total Loadcase             1400.000      35.780      7.500"
    assert old in text
    ms.write_text(text.replace(old, "Total Loadcase             1400.000      35780"
                                    "      7500"))
    assert main(["compare", payload, str(ms)]) == 2
    err = capsys.readouterr().err
    assert "line 43: their condition's centre of gravity (35780, 0, 7500) m lies" in err
    assert "is it in mm? (in metres it would be (35.78, 0, 7.5))" in err
    # An empty or unknown file: one line.
    for content, msg in (("", "e.csv: the file is empty"),
                         ("hello\n", "e.csv: no header row maps to the quantities")):
        e_csv = tmp_path / "e.csv"
        e_csv.write_text(content)
        assert main(["compare", payload, str(e_csv)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("trihydro: error: " + msg) and err.count("\n") == 1, err


def test_export_refuses_what_it_cannot_write_truly(payload, tmp_path, capsys):
    """No NaN written, no station off the hulls, angles checked by argparse with the
    option's name, a layout in a file of another format, --cog without --mass."""
    base = ["export", payload, "--as", "csv", "--drafts", "3.3"]
    for extra, msg in (
            (["--trim", "90"], "export: at draft 3.3 m, heel 0 deg, trim 90 deg (--drafts, "
                               "--heel-h, --trim) draft, draft_ap, draft_fp, draft_lcf have "
                               "no value; refusing to write NaN"),
            (["--x-ref", "-50"], "--x-ref -50: outside the hulls' length (x 0..102 m)"),
            (["--x-ref", "1e9"], "--x-ref 1e+09: outside the hulls' length"),
            (["--heel-h", "200"], "export: argument --heel-h: heel angles must lie within "
                                  "[-180, 180] deg (got 200)"),
            (["--heel-h", "nan"], "export: argument --heel-h: expected a finite number, "
                                  "got 'nan'"),
            (["--trim", "91"], "export: argument --trim: trim angles must lie within "
                               "[-90, 90]"),
            (["--cog", "35,0,7"], "export: --cog goes with --mass"),
            (["-o", str(tmp_path / "e.xlsx")], "export --as csv: -o %s: the layout is "
                                               "written as text (.csv or .txt), not .xlsx"
             % (tmp_path / "e.xlsx"))):
        assert main(base + extra) == 2, extra
        err = capsys.readouterr().err
        assert "trihydro: error: " + msg in err, err
    assert not (tmp_path / "e.xlsx").exists()
    assert main(["compare", payload, data("generic_hydrostatics.csv"), "--x-ref", "200"]) == 2
    assert "--x-ref 200: outside the hulls' length" in capsys.readouterr().err


def test_export_checks_its_options_before_any_work_and_writes_no_empty_block(
        tmp_path, capsys, monkeypatch):
    """G15c: "one table per file" came once the GZ was computed (its notes printed first);
    --as maxsurf with a load and no --drafts wrote an "Upright Hydrostatics" block of row
    labels without values; the trim of an upright curve printed -0."""
    import trihydro.cli.compare as cc
    from trihydro.geometry import shapes
    v, f = shapes.box(10.0, 4.0, 3.0)                      # x 0..10, y -2..2, z 0..3
    box = tmp_path / "box.json"
    box.write_text(json.dumps({"units": "m", "components": [
        {"name": "Box", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    calls = []
    real = cc.load_model

    def counted(args):
        calls.append(args)
        return real(args)

    monkeypatch.setattr(cc, "load_model", counted)
    for layout in ("orca3d", "csv"):
        assert main(["export", str(box), "--as", layout, "--drafts", "0.5,1", "--mass",
                     "41", "--cog", "5,0,1.5"]) == 2
        err = capsys.readouterr().err
        assert err == ("trihydro: error: export --as %s: one table per file; export the "
                       "hydrostatics (--drafts) and the GZ (a load) separately\n" % layout)
    assert calls == []                                # refused before the model was read
    monkeypatch.setattr(cc, "load_model", real)
    out = tmp_path / "gz_maxsurf.txt"
    assert main(["-q", "export", str(box), "--as", "maxsurf", "--mass", "41", "--cog",
                 "5,0,1.5", "--heel", "0,10", "-o", str(out)]) == 0
    text = out.read_text()
    assert text.startswith("Large Angle Stability - box.json\n")
    assert "Upright Hydrostatics" not in text
    trim = [ln for ln in text.splitlines() if ln.startswith("Trim angle")][0]
    assert trim.split()[-2] == "0" and "-0 " not in trim + " "


def test_exported_numbers_snap_round_off_as_every_output_does(tmp_path):
    # The trimaran's GZ at 0 deg is -4.6e-15 m of round-off on a 102 m model: written as
    # it came (%.17g), where every table, CSV and JSON prints 0.
    import re
    out = tmp_path / "ours.txt"
    assert main(["-q", "export", os.path.join(ROOT, "samples", "trimaran.3dm"), "--as",
                 "maxsurf", "--drafts", "2.5:4.5:0.5", "--mass", "1400", "--cog",
                 "35.78,0,7.5", "-o", str(out)]) == 0
    text = out.read_text()
    gz = [ln for ln in text.splitlines() if ln.startswith("GZ m")][0]
    assert gz.split()[2] == "0"
    assert not re.search(r"e-1[0-9]\b", text)
