"""``trihydro draw`` and the drawing library: read OUT.3dm back and check it.

The drawings must mean what they say: waterline loops lie on their draft's plane and
enclose the reported waterplane area; the chart curves, read back through their axis
mapping, give the numbers of ``trihydro hydrostatics --format json``; B, G and M sit
where the engine puts them; re-running replaces the drawing; units scale.
"""
import json
import math
import os
import sys
from collections import Counter

import pytest

from stubs.docs3dm import ROOT, box_model, read_objects, sample, shoelace
from trihydro.errors import TrihydroError
from trihydro.rhino import canvas, charts, draw
from trihydro.cli.main import main
from conftest import run_cli as cli





def by_layer(objs, layer, kind=None):
    return [o for o in objs if o["layer"] == layer and (kind is None or o["kind"] == kind)]


def ut_float(o, key):
    return float(o["user_text"][key])


@pytest.fixture(scope="module")
def trimaran_drawn(tmp_path_factory):
    """``trihydro draw samples/trimaran.3dm -o OUT.3dm`` with no options, and its results."""
    d = tmp_path_factory.mktemp("draw")
    out, res = d / "OUT.3dm", d / "results.json"
    r = cli("draw", sample("trimaran"), "-o", out, "--results", res)
    assert r.returncode == 0, r.stderr
    objs, model = read_objects(str(out))
    return {"out": str(out), "objs": objs, "model": model, "stderr": r.stderr,
            "results": json.loads(res.read_text())}


@pytest.fixture(scope="module")
def box_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("box")
    return {"m": box_model(str(d / "box_m.3dm")),
            "mm": box_model(str(d / "box_mm.3dm"), units="Millimeters"),
            "noship": box_model(str(d / "box_noship.3dm"), ship=False), "dir": d}


# ---------------------------------------------------------------------------------------
# trihydro draw on the trimaran sample

def test_draw_writes_every_layer_and_keeps_the_model(trimaran_drawn):
    objs = trimaran_drawn["objs"]
    layers = Counter(o["layer"] for o in objs)
    for path in ("TriHydro::Hydrostatics::Chart", "TriHydro::Hydrostatics::Curves",
                 "TriHydro::Hydrostatics::Waterlines", "TriHydro::Equilibrium::Waterplane",
                 "TriHydro::Equilibrium::Loops", "TriHydro::Equilibrium::Centres",
                 "TriHydro::GZ::Chart", "TriHydro::GZ::Curve", "TriHydro::GZ::Criteria"):
        assert layers[path] > 0, path
    # The model itself is untouched: same objects on the hull and tank layers.
    src, _ = read_objects(sample("trimaran"))
    theirs = Counter(o["layer"] for o in src)
    for path, n in theirs.items():
        assert layers[path] == n, path
    # Layers carry the drawing's colours.
    colours = {ly.FullPath: tuple(ly.Color) for ly in trimaran_drawn["model"].Layers}
    for key, (path, col) in canvas.LAYERS.items():
        if path in colours:
            assert colours[path] == col, path


def test_every_drawn_object_carries_its_quantity_and_units(trimaran_drawn):
    for o in trimaran_drawn["objs"]:
        if not o["layer"].startswith("TriHydro"):
            continue
        ut = o["user_text"]
        assert "trihydro.kind" in ut, o
        if o["kind"] == "polyline":
            assert ut.get("trihydro.quantity") and ut.get("trihydro.unit"), ut
        if ut["trihydro.kind"] in ("hydrostatic_curve", "gz_curve"):
            assert ut["trihydro.quantity"] and ut["trihydro.unit"]
        if ut["trihydro.kind"] in ("waterline", "centre", "equilibrium_waterline"):
            assert ut["trihydro.units"] == "m"


def test_waterlines_lie_on_their_draft_and_enclose_the_reported_area(trimaran_drawn):
    rows = {round(r["draft"], 9): r for r in trimaran_drawn["results"]["hydrostatics"]["rows"]}
    lines = by_layer(trimaran_drawn["objs"], "TriHydro::Hydrostatics::Waterlines", "polyline")
    assert lines
    area = Counter()
    for o in lines:
        t = ut_float(o, "trihydro.draft")
        pts = o["points"]
        assert pts[0] == pts[-1], "waterline loops are closed"
        assert max(abs(p[2] - t) for p in pts) < 1e-9 * max(1.0, t)
        area[round(t, 9)] += shoelace(pts)
        assert ut_float(o, "trihydro.waterplane_area") == pytest.approx(
            rows[round(t, 9)]["waterplane_area"], rel=1e-12)
    assert set(area) == set(rows)
    for t, a in area.items():
        # Route 1 (shoelace on the drawn loops) against route 2 (the kernel's A_wp).
        assert a == pytest.approx(rows[t]["waterplane_area"], rel=1e-9), t
    # Near the knuckle the wedge stern splits the main hull's waterplane in two; with the
    # amas in the water there are three loops.
    counts = Counter(round(ut_float(o, "trihydro.draft"), 9) for o in lines)
    assert counts[1.25] == 2 and counts[max(rows)] == 3


def test_chart_curves_map_back_to_the_json_numbers(trimaran_drawn, tmp_path):
    objs = trimaran_drawn["objs"]
    frame = [o for o in by_layer(objs, "TriHydro::Hydrostatics::Chart", "polyline")
             if o["user_text"]["trihydro.kind"] == "chart_frame"][0]
    drafts = [float(x) for x in frame["user_text"]["trihydro.drafts"].split(",")]
    # The same drafts through the public CLI, independently of the drawing.
    r = cli("hydrostatics", sample("trimaran"), "--draft", ",".join(repr(d) for d in drafts),
            "--format", "json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    seen = set()
    for o in by_layer(objs, "TriHydro::Hydrostatics::Curves", "polyline"):
        ut = o["user_text"]
        key = ut["trihydro.quantity"]
        seen.add(key)
        assert ut["trihydro.chart.y"] == "draft" and ut["trihydro.chart.x"] == key
        got = [charts.read_chart_point(ut, p) for p in o["points"]]
        assert len(got) == len(rows)
        for (value, draft_), row in zip(got, rows):
            assert draft_ == pytest.approx(row["draft"], rel=1e-9, abs=1e-9)
            assert value == pytest.approx(row[key], rel=1e-9, abs=1e-9 * abs(row[key]) + 1e-9)
    assert seen == {"displacement", "lcb", "lcf", "vcb", "kmt", "kml", "waterplane_area"}


def test_auto_draft_range_goes_from_near_the_keel_to_one_and_a_half_design_drafts(
        trimaran_drawn):
    rows = trimaran_drawn["results"]["hydrostatics"]["rows"]
    t = [r["draft"] for r in rows]
    assert 0.0 < t[0] <= 0.05 * 13.0 + 0.5          # depth 13 m
    assert 1.3 * 3.3 <= t[-1] <= 1.5 * 3.3 + 1e-9   # design draft 3.3 m
    assert all(b > a for a, b in zip(t, t[1:])) and len(t) >= 10


def test_equilibrium_points_and_waterplane(trimaran_drawn):
    eq = trimaran_drawn["results"]["equilibrium"]
    objs = trimaran_drawn["objs"]
    pts = {o["user_text"]["trihydro.quantity"]: o["points"][0]
           for o in by_layer(objs, "TriHydro::Equilibrium::Centres", "point")}
    assert set(pts) == {"cob", "cog", "metacentre"}
    assert pts["cog"] == pytest.approx((35.78, 0.0, 7.5), abs=1e-12)
    assert pts["cob"] == pytest.approx(tuple(eq["cob"]), abs=1e-12)
    k = eq["waterplane"]["normal"]
    bm = [m - b for m, b in zip(pts["metacentre"], pts["cob"])]
    # M = B + BM_T k: B, G and M on one vertical at equilibrium (B − G parallel to k).
    assert math.sqrt(sum(x * x for x in bm)) == pytest.approx(eq["bmt"], rel=1e-12)
    assert sum(a * b for a, b in zip(bm, k)) == pytest.approx(eq["bmt"], rel=1e-12)
    gb = [g - b for g, b in zip(pts["cog"], pts["cob"])]
    cross = [gb[1] * k[2] - gb[2] * k[1], gb[2] * k[0] - gb[0] * k[2], gb[0] * k[1] - gb[1] * k[0]]
    assert max(abs(c) for c in cross) < 1e-6
    labels = [o["text"] for o in by_layer(objs, "TriHydro::Equilibrium::Centres", "text")]
    assert sorted(t[0] for t in labels) == ["B", "G", "M"]
    # The waterplane and the floating waterlines lie in the equilibrium plane.
    p0 = eq["waterplane"]["point"]
    for layer in ("TriHydro::Equilibrium::Waterplane", "TriHydro::Equilibrium::Loops"):
        for o in by_layer(objs, layer, "polyline"):
            for p in o["points"]:
                assert abs(sum((a - b) * c for a, b, c in zip(p, p0, k))) < 1e-9
    # Displacement = light ship: the drawn loops' area is the waterplane area there.
    assert eq["displacement"] == pytest.approx(1400.0, rel=1e-9)


def test_gz_chart_maps_back_and_shows_the_criteria(trimaran_drawn):
    gz = trimaran_drawn["results"]["gz"]
    objs = trimaran_drawn["objs"]
    curve = [o for o in by_layer(objs, "TriHydro::GZ::Curve", "polyline")
             if o["user_text"]["trihydro.kind"] == "gz_curve"]
    assert len(curve) == 1
    got = [charts.read_chart_point(curve[0]["user_text"], p) for p in curve[0]["points"]]
    assert [h for h, _ in got] == pytest.approx(gz["curve"]["heel"], abs=1e-9)
    assert [g for _, g in got] == pytest.approx(gz["curve"]["gz"], abs=1e-9)
    marks = {o["user_text"]["trihydro.quantity"]: o
             for o in objs if o["user_text"].get("trihydro.kind") == "mark"}
    assert ut_float(marks["gz_max"], "trihydro.value") == pytest.approx(gz["summary"]["gz_max"])
    # The GM tangent's slope in chart values is GM (m/rad), wherever the chart clips it.
    tan = [o for o in objs if o["user_text"].get("trihydro.kind") == "gm0_tangent"]
    assert len(tan) == 1
    (h0, g0), (h1, g1) = [charts.read_chart_point(curve[0]["user_text"], p)
                          for p in tan[0]["points"]]
    assert (g1 - g0) / math.radians(h1 - h0) == pytest.approx(gz["summary"]["gm0"], rel=1e-9)
    crit = [o for o in by_layer(objs, "TriHydro::GZ::Criteria", "text")
            if o["user_text"]["trihydro.kind"] == "criterion"]
    assert len(crit) == len(gz["criteria"]) > 0
    for o, row in zip(crit, gz["criteria"]):
        want = {True: "PASS", False: "FAIL", None: "n/a"}[row["passed"]]
        assert o["user_text"]["trihydro.passed"] == want and o["text"].startswith(want)
        assert o["color"] == {"PASS": canvas.PASS_COLOUR, "FAIL": canvas.FAIL_COLOUR,
                              "n/a": canvas.NA_COLOUR}[want]


def test_rerunning_replaces_the_drawing(trimaran_drawn, tmp_path):
    out2 = tmp_path / "OUT2.3dm"
    r = cli("draw", trimaran_drawn["out"], "-o", out2)
    assert r.returncode == 0, r.stderr
    again, _ = read_objects(str(out2))
    assert Counter(o["layer"] for o in again) == Counter(o["layer"] for o in
                                                         trimaran_drawn["objs"])


def test_charts_stand_beside_the_model(trimaran_drawn):
    objs = trimaran_drawn["objs"]
    hull_ymax = 13.75
    for layer in ("TriHydro::Hydrostatics::Chart", "TriHydro::GZ::Chart"):
        ys = [p[1] for o in by_layer(objs, layer) for p in o["points"]]
        assert min(ys) > hull_ymax
    hx = [p[0] for o in by_layer(objs, "TriHydro::Hydrostatics::Chart", "polyline")
          for p in o["points"]]
    gx = [p[0] for o in by_layer(objs, "TriHydro::GZ::Chart", "polyline") for p in o["points"]]
    assert max(hx) < min(gx)                         # side by side, not on top of each other


def test_render_3dm_makes_the_picture(trimaran_drawn, tmp_path):
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    try:
        import render_3dm
    finally:
        sys.path.pop(0)
    png = tmp_path / "drawing.png"
    counts = render_3dm.render(trimaran_drawn["out"], str(png), dpi=60)
    assert png.stat().st_size > 10000
    assert counts["hydro"] > 20 and counts["gz"] > 10 and counts["model"] > 10


# ---------------------------------------------------------------------------------------
# Options, units, loadings, errors

def test_explicit_options_draw_only_what_is_asked(box_files, tmp_path):
    out = tmp_path / "o.3dm"
    assert main(["draw", box_files["m"], "--hydrostatics", "0.5:4:0.5", "-o", str(out)]) == 0
    objs, _ = read_objects(str(out))
    layers = {o["layer"] for o in objs}
    assert "TriHydro::Hydrostatics::Curves" in layers
    assert not any(x.startswith("TriHydro::Equilibrium") or x.startswith("TriHydro::GZ")
                   for x in layers)
    lines = by_layer(objs, "TriHydro::Hydrostatics::Waterlines")
    assert sorted(ut_float(o, "trihydro.draft") for o in lines) == pytest.approx(
        [0.5 * i for i in range(1, 9)])
    for o in lines:                    # a box: the waterplane is L × B at every draft
        assert shoelace(o["points"]) == pytest.approx(400.0, rel=1e-12)


def test_the_drawn_copy_keeps_the_model_s_rhino_version(box_files, tmp_path):
    # A Rhino 5 model drawn into stays a Rhino 5 file (it was written as Rhino 8, which
    # Rhino 5 to 7 cannot open).
    import rhino3dm
    v5 = tmp_path / "v5.3dm"
    assert rhino3dm.File3dm.Read(box_files["m"]).Write(str(v5), 5)
    for src, archive in ((str(v5), 50), (box_files["m"], 80)):
        out = tmp_path / "o.3dm"
        assert main(["draw", src, "--hydrostatics", "1:2:1", "-o", str(out)]) == 0
        assert rhino3dm.File3dm.ReadArchiveVersion(str(out)) == archive
        assert by_layer(read_objects(str(out))[0], "TriHydro::Hydrostatics::Waterlines")


def test_gz_solves_are_budgeted(box_files, tmp_path, capsys):
    out = tmp_path / "o.3dm"
    assert main(["draw", box_files["noship"], "--equilibrium", "820,20,0,2.5",
                 "--gz", "0:60:10", "--max-solves", "6", "-o", str(out)]) == 2
    assert ("draw --gz: 7 heels (one equilibrium solve each): 7 solves on a model of"
            in capsys.readouterr().err) and not out.exists()


def test_given_mass_and_centre(box_files, tmp_path):
    out = tmp_path / "o.3dm"
    assert main(["draw", box_files["noship"], "--equilibrium", "820,20,0,2.5",
                 "--gz", "0:60:10", "-o", str(out)]) == 0
    objs, _ = read_objects(str(out))
    eq = [o for o in by_layer(objs, "TriHydro::Equilibrium::Waterplane", "polyline")][0]
    # A box floats level at T = m / (ρ L B).
    assert ut_float(eq, "trihydro.draft") == pytest.approx(820 / (1.025 * 400), rel=1e-9)
    assert abs(ut_float(eq, "trihydro.heel")) < 1e-9


def test_downflooding_points_give_theta_f_on_the_gz_chart(tmp_path):
    path = box_model(str(tmp_path / "f.3dm"), flood=[("vent", (20.0, -4.5, 5.0))])
    out, res = tmp_path / "o.3dm", tmp_path / "r.json"
    assert main(["draw", path, "--gz", "0:60:2", "--downflooding", "hatch=30,-4.5,5.5",
                 "-o", str(out), "--results", str(res)]) == 0
    s = json.loads(res.read_text())["gz"]["summary"]
    assert s["theta_f_point"] == "vent" and 20.0 < s["theta_f"] < 40.0
    objs, _ = read_objects(str(out))
    mark = [o for o in objs if o["user_text"].get("trihydro.quantity") == "theta_f"
            and o["kind"] == "polyline"]
    assert len(mark) == 1 and ut_float(mark[0], "trihydro.heel") == pytest.approx(s["theta_f"])
    assert mark[0]["color"] == (210, 20, 20, 255)


def test_the_documents_density_is_the_default(tmp_path):
    import rhino3dm
    path = box_model(str(tmp_path / "fresh.3dm"))
    m = rhino3dm.File3dm.Read(path)
    m.Strings["trihydro.rho"] = "1.0"             # as TriHydroSettings stores it
    m.Write(path, 8)
    for extra, rho in (([], 1.0), (["--rho", "1.025"], 1.025)):
        out = tmp_path / "o.3dm"
        assert main(["draw", path, "--equilibrium", "-o", str(out)] + extra) == 0
        wp = by_layer(read_objects(str(out))[0], "TriHydro::Equilibrium::Waterplane",
                      "polyline")[0]
        assert ut_float(wp, "trihydro.draft") == pytest.approx(1000 / (rho * 400), rel=1e-9)


def test_no_light_ship_draws_hydrostatics_only(box_files, tmp_path, capsys):
    out = tmp_path / "o.3dm"
    assert main(["draw", box_files["noship"], "-o", str(out)]) == 0
    layers = {o["layer"] for o in read_objects(str(out))[0]}
    assert "TriHydro::Hydrostatics::Waterlines" in layers
    assert not any(x.startswith("TriHydro::GZ") for x in layers)
    assert main(["draw", box_files["noship"], "--gz", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "no light ship" in err and "--equilibrium MASS,LCG,TCG,VCG" in err
    assert "Traceback" not in err


def test_a_model_that_is_not_3dm_is_a_clear_error(tmp_path, capsys):
    stl = tmp_path / "hull.stl"
    stl.write_text("solid x\nendsolid x\n")
    assert main(["draw", str(stl), "-o", str(tmp_path / "o.3dm")]) == 2
    assert "must be a .3dm file" in capsys.readouterr().err


def test_an_output_that_is_not_3dm_and_two_loads_are_errors(box_files, tmp_path, capsys):
    """-o out.stl would hold a .3dm under another name; --equilibrium MASS,... with
    --loading would drop one of the two loads: both are refused before any work."""
    out = tmp_path / "o.stl"
    assert main(["draw", box_files["m"], "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "draw: -o must name a .3dm file" in err and not out.exists()
    loading = tmp_path / "loading.json"
    loading.write_text(json.dumps({"lightship": {"mass": 1000.0, "cog": [20.0, 0.5, 3.0]}}))
    out = tmp_path / "o.3dm"
    assert main(["draw", box_files["m"], "--equilibrium", "1000,20,0,3", "--loading",
                 str(loading), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("trihydro: error:") == 1 and not out.exists()
    assert ("--loading gives the mass and centre of gravity: leave out --equilibrium's "
            "MASS,LCG,TCG,VCG" in err)


def test_millimetre_document_scales_drawing_and_values(box_files, tmp_path):
    """Geometry in mm, values in document units: lengths ×1000, areas ×1e6, tonnes as t."""
    out_m, out_mm = tmp_path / "m.3dm", tmp_path / "mm.3dm"
    for src, out in ((box_files["m"], out_m), (box_files["mm"], out_mm)):
        assert main(["draw", src, "--hydrostatics", "1:4:1", "--equilibrium", "-o",
                     str(out)]) == 0
    om, _ = read_objects(str(out_m))
    omm, _ = read_objects(str(out_mm))
    lm = sorted(by_layer(om, "TriHydro::Hydrostatics::Waterlines"),
                key=lambda o: ut_float(o, "trihydro.draft"))
    lmm = sorted(by_layer(omm, "TriHydro::Hydrostatics::Waterlines"),
                 key=lambda o: ut_float(o, "trihydro.draft"))
    assert len(lm) == len(lmm) == 4
    for a, b in zip(lm, lmm):
        assert ut_float(b, "trihydro.draft") == pytest.approx(1000 * ut_float(a, "trihydro.draft"))
        assert ut_float(b, "trihydro.waterplane_area") == pytest.approx(
            1e6 * ut_float(a, "trihydro.waterplane_area"), rel=1e-12)
        assert shoelace(b["points"]) == pytest.approx(1e6 * shoelace(a["points"]), rel=1e-12)
        assert b["user_text"]["trihydro.units"] == "mm"
        assert b["user_text"]["trihydro.area_unit"] == "mm2"
    # Chart curves: a length in mm, the displacement in t, both read back.
    for key, factor in (("vcb", 1000.0), ("displacement", 1.0), ("waterplane_area", 1e6)):
        cm = [o for o in by_layer(om, "TriHydro::Hydrostatics::Curves", "polyline")
              if o["user_text"]["trihydro.quantity"] == key][0]
        cmm = [o for o in by_layer(omm, "TriHydro::Hydrostatics::Curves", "polyline")
               if o["user_text"]["trihydro.quantity"] == key][0]
        for pa, pb in zip(cm["points"], cmm["points"]):
            va, ta = charts.read_chart_point(cm["user_text"], pa)
            vb, tb = charts.read_chart_point(cmm["user_text"], pb)
            assert vb == pytest.approx(factor * va, rel=1e-9, abs=1e-6)
            assert tb == pytest.approx(1000.0 * ta, rel=1e-9)
    # The centres, in mm.
    gm = [o for o in by_layer(om, "TriHydro::Equilibrium::Centres", "point")
          if o["user_text"]["trihydro.quantity"] == "cog"][0]
    gmm = [o for o in by_layer(omm, "TriHydro::Equilibrium::Centres", "point")
           if o["user_text"]["trihydro.quantity"] == "cog"][0]
    assert gmm["points"][0] == pytest.approx(tuple(1000 * x for x in gm["points"][0]))


def test_loading_draws_free_surfaces_parallel_to_the_sea(box_files, tmp_path):
    loading = tmp_path / "loading.json"
    loading.write_text(json.dumps({"tanks": {"WB1": {"fill": 0.4, "fluid": "sea water"}},
                                   "lightship": {"mass": 1000.0, "cog": [20.0, 0.5, 3.0]}}))
    out, res = tmp_path / "o.3dm", tmp_path / "r.json"
    assert main(["draw", box_files["m"], "--loading", str(loading), "-o", str(out),
                 "--results", str(res)]) == 0
    results = json.loads(res.read_text())
    objs, _ = read_objects(str(out))
    fs = by_layer(objs, "TriHydro::Tanks::FreeSurfaces", "polyline")
    assert len(fs) == 1
    tank = results["tanks"]["tanks"][0]
    k = results["tanks"]["equilibrium"]["waterplane"]["normal"]
    assert abs(results["tanks"]["equilibrium"]["heel"]) > 0.1     # TCG off the centre
    p0 = fs[0]["points"][0]
    for p in fs[0]["points"]:
        assert abs(sum((a - b) * c for a, b, c in zip(p, p0, k))) < 1e-9
    # Its area (projected on z, divided by k_z) is the free surface's.
    assert shoelace(fs[0]["points"]) / k[2] == pytest.approx(tank["free_surface_area"],
                                                             rel=1e-9)
    assert ut_float(fs[0], "trihydro.fsm_t") == pytest.approx(tank["fsm_t"], rel=1e-12)
    assert ut_float(fs[0], "trihydro.fill") == pytest.approx(0.4)
    cg = by_layer(objs, "TriHydro::Tanks::Centres", "point")
    assert cg[0]["points"][0] == pytest.approx(tuple(tank["cog"]), abs=1e-12)


# ---------------------------------------------------------------------------------------
# The library itself

def test_nice_ranges_and_labels():
    assert charts.nice_range(0.8, 7.0) == pytest.approx((0.0, 8.0, 2.0))
    assert charts.nice_range(0.8, 7.0, 12) == pytest.approx((0.0, 7.0, 1.0))
    assert charts.nice_range(13.0, 1234.0, include_zero=True) == (0.0, 1250.0, 250.0)
    s0, s1, st = charts.nice_range(-0.31, 1.97, 6, include_zero=True)
    assert s0 <= -0.31 and s1 >= 1.97 and st in (0.5, 0.25)
    assert charts.nice_range(5.0, 5.0)[0] < 5.0 < charts.nice_range(5.0, 5.0)[1]
    assert canvas.fmt(2.5, 2.5) == "2.5" and canvas.fmt(1250.0, 250.0) == "1250"
    assert canvas.fmt(-1e-13, 0.001) == "0.000" and canvas.fmt(None) == "-"


def test_units_and_user_text_values():
    u = draw.Units.from_name("Millimeters")
    assert u.unit == "mm" and u.length(1.5) == 1500.0
    assert u.value(2.0, "m2") == 2e6 and u.value(3.0, "t") == 3.0 and u.label("m3") == "mm3"
    assert draw.Units.from_name("UnitSystem.Feet").unit == "ft"
    with pytest.raises(TrihydroError, match="not supported"):
        draw.Units.from_name("CustomUnits")
    tv = draw.text_values({"a": 0.1, "trihydro.b": [1, 2.5], "c": None, "d": True})
    assert tv == {"trihydro.a": "0.1", "trihydro.b": "1.0,2.5", "trihydro.c": "",
                  "trihydro.d": "true"}
    assert float(tv["trihydro.a"]) == 0.1          # all the digits survive


def test_recording_document_replaces_on_clear(box_files):
    from trihydro.rhino.file3dm import load_3dm
    from trihydro.service.transport import InProcessTransport
    body = load_3dm(box_files["m"])
    res = InProcessTransport().run({"command": "hydrostatics", "drafts": [1, 2, 3]}, body=body)
    doc = draw.RecordingDocument()
    draw.draw_hydrostatics(doc, res)
    n = len(doc.objects)
    draw.draw_hydrostatics(doc, res)
    assert len(doc.objects) == n
    kinds = Counter(o["kind"] for o in doc.objects)
    assert kinds["polyline"] > 0 and kinds["text"] > 0
    with pytest.raises(TrihydroError, match="at least two drafts"):
        charts.hydrostatic_chart(doc, dict(res, rows=res["rows"][:1]))


def test_draw_module_needs_neither_numpy_nor_rhino():
    src = open(draw.__file__, encoding="utf-8").read()
    for name in ("numpy", "Rhino", "scriptcontext", "Grasshopper", "System"):
        assert "import %s" % name not in src and "from %s" % name not in src


def test_default_gz_heels_are_the_criteria_commands(box_files, tmp_path, capsys):
    """G15n: draw (and the plugin, through the service) solved every 2° to 60° where
    ``criteria`` solves every 1°: one condition had two IS 2008 tables."""
    out, res = tmp_path / "o.3dm", tmp_path / "r.json"
    assert main(["draw", box_files["m"], "--gz", "-o", str(out), "--results", str(res)]) == 0
    gz = json.loads(res.read_text())["gz"]
    assert gz["curve"]["heel"] == pytest.approx([float(h) for h in range(91)])
    capsys.readouterr()
    assert main(["criteria", box_files["m"], "--mass", "1000", "--cog", "20,0,3",
                 "--format", "json"]) == 0
    crit = json.loads(capsys.readouterr().out)
    assert [r["id"] for r in gz["criteria"]] == [r["id"] for r in crit["results"]]
    # Without --weather, criteria leaves the weather rows out; every other row is equal.
    both = [(a["actual"], b["actual"]) for a, b in zip(gz["criteria"], crit["results"])
            if b["actual"] is not None]
    assert len(both) >= 6 and all(a == b for a, b in both)


def test_downflooding_without_the_gz_chart_is_an_error(box_files, tmp_path, capsys):
    """G15m: ``--downflooding`` with options that draw no GZ chart was dropped in silence
    (even a point 10⁹ m away); now its syntax is checked and the drop is an error."""
    out = tmp_path / "o.3dm"
    for opts in (["--hydrostatics"], ["--equilibrium"], ["--hydrostatics", "--equilibrium"]):
        assert main(["draw", box_files["m"], "--downflooding", "1e9,0,0", "-o", str(out)]
                    + opts) == 2
        assert ("draw: --downflooding points are used only on the GZ chart, which these "
                "options do not draw: add --gz" in capsys.readouterr().err)
    assert main(["draw", box_files["m"], "--hydrostatics", "--downflooding", "1,2",
                 "-o", str(out)]) == 2
    assert "--downflooding '1,2': expected 3 comma-separated numbers" in capsys.readouterr().err
    # Alone it asks for the chart: on a model without a light ship, the error says so.
    assert main(["draw", box_files["noship"], "--downflooding", "20,0,5", "-o", str(out)]) == 2
    assert "has no light ship in its document user text" in capsys.readouterr().err
    # With --gz a far point is refused as gz refuses it.
    assert main(["draw", box_files["m"], "--gz", "0:30:10", "--downflooding", "1e9,0,0",
                 "-o", str(out)]) == 2
    assert "more than the model's size" in capsys.readouterr().err and not out.exists()
