"""The stability commands: equilibrium, gz, kn, criteria (JSON, CSV, table, plots, errors)."""
import csv
import io
import json
import math
import os
import sys

import numpy as np
import pytest
import trimesh

from trihydro.geometry import shapes
from trihydro.cli.main import build_parser, main
from trihydro.stability.equilibrium import TOL_FORCE, TOL_LEVER
from trihydro.stability.loads import FixedWeight
from conftest import run_cli as run

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))




@pytest.fixture(scope="module")
def wigley_stl(tmp_path_factory):
    path = tmp_path_factory.mktemp("models") / "wigley.stl"
    v, f = shapes.wigley(nx=40, nz=12)
    trimesh.Trimesh(v, f, process=False).export(str(path))
    return str(path)


def test_equilibrium_json(wigley_stl, tmp_path):
    r = run("equilibrium", wigley_stl, "--mass", 2500, "--cog", "45,0.3,4.5", "--format",
            "json", "--plot", tmp_path / "eq.png")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    for k in ("draft", "heel", "trim", "displacement", "volume", "gmt", "gml", "iterations"):
        assert isinstance(d[k], (int, float)), k
    assert len(d["cob"]) == 3 and set(d["waterplane"]) == {"point", "normal"}
    assert set(d["residual"]) == {"force", "moment"} and d["residual"]["force"] <= TOL_FORCE
    assert d["displacement"] == pytest.approx(2500.0, rel=TOL_FORCE)
    assert d["heel"] < -1 and d["trim"] < 0
    assert d["load"] == {"method": "solid", "mass": 2500.0, "cog": [45.0, 0.3, 4.5]}
    assert d["hydrostatics"]["displacement"] == pytest.approx(2500.0, rel=TOL_FORCE)
    assert (tmp_path / "eq.png").read_bytes()[:4] == b"\x89PNG"
    # A start given by the user finds the same equilibrium.
    # (to the lever tolerance: a lever residual e tilts the plane by e/GM at most)
    r2 = run("equilibrium", wigley_stl, "--mass", 2500, "--cog", "45,0.3,4.5", "--heel0=-20",
             "--trim0=-1", "--format", "json")
    assert json.loads(r2.stdout)["heel"] == pytest.approx(
        d["heel"], abs=np.degrees(2 * TOL_LEVER * 100.0 / d["gmt"]))
    # Table output names the columns and units.
    r3 = run("equilibrium", wigley_stl, "--mass", 2500, "--cog", "50,0,4.5")
    assert r3.returncode == 0 and "GMt" in r3.stdout.splitlines()[1] and "[deg]" in r3.stdout
    assert "waterplane: point" in r3.stdout


def test_gz_json_csv_and_plot(wigley_stl, tmp_path):
    (tmp_path / "df.csv").write_text("name,x,y,z\nhatch,60,-3,8.5\n")
    r = run("gz", wigley_stl, "--mass", 2500, "--cog", "50,0,4.5", "--heel", "0:60:5",
            "--downflooding", "vent=50,-4,9", "--downflooding", "40,4,9.5",
            "--downflooding-file", tmp_path / "df.csv", "--format", "json",
            "--plot", tmp_path / "gz.svg")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    pts = d["points"]
    assert [p["heel"] for p in pts] == list(np.arange(0, 61, 5.0))
    for k in ("heel", "gz", "kn", "trim", "draft", "displacement", "cob", "waterplane",
              "deck_edge_immersed", "downflooding", "dynamic", "residual"):
        assert k in pts[0], k
    assert pts[0]["gz"] == pytest.approx(0, abs=1e-6) and pts[6]["gz"] > 0
    assert isinstance(pts[-1]["downflooding"], list) and "vent" in pts[-1]["downflooding"]
    s = d["summary"]
    assert s["theta_f"] is not None and s["theta_f_point"] in ("vent", "hatch", "DF2")
    for k in ("gm0", "gm0_slope", "gz_max", "theta_max", "area_30", "area_40", "theta_d",
              "displacement"):
        assert k in s, k
    assert (tmp_path / "gz.svg").read_text().lstrip().startswith("<?xml")
    out = tmp_path / "gz.csv"
    r = run("gz", wigley_stl, "--mass", 2500, "--cog", "50,0,4.5", "--heel=-30,0,30",
            "--fixed-trim", "--format", "csv", "-o", out)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert [float(x["heel [deg]"]) for x in rows] == [-30.0, 0.0, 30.0]
    assert float(rows[0]["gz [m]"]) == pytest.approx(-float(rows[2]["gz [m]"]), abs=1e-6)
    assert {"px", "nz"} <= set(rows[0])
    r = run("gz", wigley_stl, "--mass", 2500, "--cog", "50,0,4.5", "--heel", "0:90:10")
    assert r.returncode == 0 and "summary:" in r.stdout and "GZ max" in r.stdout


def test_kn(wigley_stl, tmp_path):
    r = run("kn", wigley_stl, "--mass", "1000,2000", "--heel", "0:60:30", "--format", "json",
            "--plot", tmp_path / "kn.png")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["heels"] == [0.0, 30.0, 60.0] and d["masses"] == [1000.0, 2000.0]
    c = d["curves"][1]
    assert c["mass"] == 2000.0 and len(c["points"]) == 3 and c["points"][0]["kn"] == \
        pytest.approx(0, abs=1e-6)
    r = run("kn", wigley_stl, "--masses", "1000:3000:1000", "--heel", "0,30")
    assert r.returncode == 0 and "kn_30" in r.stdout and r.stdout.count("\n") >= 5
    r = run("kn", wigley_stl, "--mass", "1000", "--masses", "1:2:1")
    assert r.returncode == 2 and "exactly one of --mass" in r.stderr


def test_kn_checks_lcg_and_the_count_of_solves(wigley_stl):
    # --lcg by the rule of --cog: beyond the model grown by its size is an error.
    r = run("kn", wigley_stl, "--mass", "1000", "--lcg", "500", "--heel", "10")
    assert r.returncode == 2 and "--lcg 500 m lies 400 m outside the model's length (x " \
        "0..100 m)" in r.stderr and "pass --allow-outside-cog" in r.stderr
    r = run("kn", wigley_stl, "--mass", "1000", "--lcg", "50000", "--heel", "10")
    assert r.returncode == 2 and "is it in mm? (in metres it would be 50)" in r.stderr
    r = run("kn", wigley_stl, "--mass", "1000", "--lcg", "500", "--heel", "10",
            "--allow-outside-cog", "--format", "json")
    assert "trihydro: note: --lcg 500 m lies" in r.stderr
    # Masses × heels against the budget, before any work.
    r = run("kn", wigley_stl, "--masses", "100:10000:1", "--heel", "0:90:1")
    assert r.returncode == 2 and "kn: 9901 masses × 91 heels (one solve each): 900991 " \
        "values, more than the limit of 100000" in r.stderr


def test_the_solves_of_a_run_are_budgeted_before_the_first(box_stl, capsys):
    """--max-points bounds each list, not the work: 90 001 heels of a 12-triangle box took
    35 s and 660 MB, 1000 masses × 91 heels of the trimaran 14 minutes."""
    from trihydro.limits import check_solves, solve_limit
    from trihydro.errors import TrihydroError
    load = ["--mass", "3600", "--cog", "30,0,3"]
    for argv, what in (
            (["gz", box_stl] + load + ["--heel", "0:90:0.001"],
             "gz: 90001 heels (one equilibrium solve each): 90001 solves"),
            (["criteria", box_stl] + load + ["--heel", "0:90:0.002", "--weather"],
             "criteria: 45001 heels (one equilibrium solve each, twice with --weather): "
             "90002 solves"),
            (["kn", box_stl, "--masses", "100:3700:0.05", "--heel", "0"],
             "kn: 72001 masses × 1 heels (one solve each): 72001 solves"),
            (["limiting-kg", box_stl, "--displacements", "1000:3000:5", "--heel", "0:60:1"],
             "limiting-kg: 401 displacements × 1 trims × (up to 25 GZ curves × 61 heels + "
             "1 upright; the curves of the KG search from 0 to 6 m to --tol 0.001): "
             "611926 solves")):
        capsys.readouterr()
        assert main(argv) == 2, argv
        assert capsys.readouterr().err == (
            "trihydro: error: %s on a model of 12 triangles, more than the limit of 50000 "
            "(raise it with --max-solves N)\n" % what)
    assert main(["gz", box_stl] + load + ["--heel", "0:60:30", "--max-solves", "2"]) == 2
    assert "3 solves on a model of 12 triangles, more than the limit of 2 (raise it with " \
        "--max-solves N)" in capsys.readouterr().err
    assert main(["gz", box_stl] + load + ["--heel", "0:60:30", "--max-solves", "3",
                                          "--format", "json"]) == 0
    # A larger model gets fewer, as the square root of its triangles (a solve's cost).
    assert solve_limit(12) == solve_limit(10000) == 50000
    assert solve_limit(116000) == 14680 and solve_limit(10 ** 6) == 5000
    with pytest.raises(TrihydroError) as e:
        check_solves(14681, 116000, "kn")
    assert str(e.value) == ("kn: 14681 solves on a model of 116000 triangles, more than the "
                            "limit of 14680 (50000 up to 10000 triangles, fewer on a larger "
                            "model; raise it with --max-solves N)")
    check_solves(14680, 116000, "kn")


def test_criteria(wigley_stl, tmp_path):
    r = run("criteria", wigley_stl, "--mass", 2500, "--cog", "50,0,4.5", "--format", "json",
            "--plot", tmp_path / "c.png")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    by = {x["id"]: x for x in d["results"]}
    assert by["gm0"]["passed"] is True and by["weather_phi0"]["passed"] is None
    assert d["passed"] is None                 # the weather checks were not evaluated
    for k in ("id", "description", "required", "actual", "unit", "margin", "passed"):
        assert k in by["area_0_30"]
    r = run("criteria", wigley_stl, "--mass", 2500, "--cog", "50,0,5.2")
    assert r.returncode == 0 and "overall: FAIL" in r.stdout and "FAIL" in r.stdout
    # Weather input and a user criteria file.
    weather = os.path.join(ROOT, "engine", "trihydro", "data", "weather_example.toml")
    r = run("criteria", wigley_stl, "--mass", 2500, "--cog", "50,0,4.5", "--weather",
            weather, "--format", "json")
    d = json.loads(r.stdout)
    assert d["weather"] is not None and {x["id"]: x for x in d["results"]}[
        "weather_areas"]["passed"] in (True, False)
    assert d["weather_defaults"]["kg"] == 4.5
    rules = tmp_path / "rules.json"
    rules.write_text(json.dumps({"criterion": [
        {"id": "big_gm", "type": "gm0", "required": 50.0},
        {"id": "area", "type": "area", "from": 0, "to": 30, "required": 0.01}]}))
    r = run("criteria", wigley_stl, "--mass", 2500, "--cog", "50,0,4.5", "--criteria", rules,
            "--heel", "0:40:2", "--format", "json")
    d = json.loads(r.stdout)
    assert [x["passed"] for x in d["results"]] == [False, True] and d["passed"] is False


@pytest.mark.parametrize("args, message", [
    (["gz", "{m}", "--cog", "50,0,5"], "give the load: --mass T"),
    (["gz", "{m}", "--mass", "2500"], "give the load: --cog X,Y,Z"),
    (["equilibrium", "{m}", "--mass", "2500", "--cog", "1,2"], "expected 3 comma-separated"),
    (["equilibrium", "{m}", "--mass", "-5", "--cog", "50,0,5"], "--mass must be a positive"),
    (["equilibrium", "{m}", "--mass", "1e6", "--cog", "50,0,5"], "the body sinks"),
    (["gz", "{m}", "--mass", "2500", "--cog", "50,0,5", "--heel", "0:200:10"],
     r"within [-180, 180]"),
    (["gz", "{m}", "--mass", "2500", "--cog", "50,0,5", "--fixed-trim", "abc"],
     "--fixed-trim 'abc'"),
    (["gz", "{m}", "--mass", "2500", "--cog", "50,0,5", "--downflooding-file", "no.csv"],
     "no.csv: no such file"),
    (["criteria", "{m}", "--mass", "2500", "--cog", "50,0,5", "--criteria", "no.toml"],
     "no.toml"),
])
def test_errors_are_one_line(wigley_stl, args, message):
    r = run(*[a.replace("{m}", wigley_stl) for a in args])
    assert r.returncode == 2, r.stderr
    assert message in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize("args, message", [
    (["gz", "--cog", "50,0,5"], "give the load: --mass T"),
    (["equilibrium", "--mass", "2500"], "give the load: --cog X,Y,Z"),
    (["criteria", "--mass", "0", "--cog", "50,0,5"], "--mass must be a positive"),
    (["gz", "--mass", "2500", "--cog", "50,0"], "expected 3 comma-separated"),
    (["equilibrium", "--loading", "x.toml", "--mass", "2500"], "leave out --mass"),
])
def test_load_options_are_checked_before_the_model_is_read(tmp_path, monkeypatch, args,
                                                           message):
    """A forgotten --mass is said at once, not after the model has been read."""
    from trihydro.cli import common
    from trihydro.io import loaders

    def no_read(*a, **k):
        raise AssertionError("the model was read")
    monkeypatch.setattr(loaders, "load", no_read)
    monkeypatch.setattr(common, "load_model", no_read)
    r = run(args[0], tmp_path / "model.stl", *args[1:])
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert "Traceback" not in r.stderr

def test_load_options_are_shared_argument_groups(wigley_stl, capsys):
    """Every load-taking command has --mass/--cog and the loading options, built by the
    same helpers; load_from_args turns them into the load (no run-time hooks)."""
    from trihydro.cli.common import load_from_args
    from trihydro.io.loaders import load
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("equilibrium", "gz", "criteria"):
        opts = {o for a in sub[name]._actions for o in a.option_strings}
        assert {"--mass", "--cog", "--loading", "--fluids", "--nominally-full",
                "--fsm-trim"} <= opts, name
    kn_opts = {o for a in sub["kn"]._actions for o in a.option_strings}
    assert {"--mass", "--masses", "--loading", "--fluids"} <= kn_opts
    args = parser.parse_args(["equilibrium", wigley_stl, "--mass", "1250", "--cog",
                              "50,0,4"])
    ld = load_from_args(args, load(wigley_stl))
    assert isinstance(ld, FixedWeight) and ld.mass == 1250.0
    args = parser.parse_args(["equilibrium", wigley_stl, "--mass", "1250"])
    with pytest.raises(Exception, match="give the load: --cog X,Y,Z"):
        load_from_args(args, None)
    assert main(["equilibrium", wigley_stl, "--mass", "1250", "--cog", "50,0,4",
                 "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["displacement"] == pytest.approx(1250.0)
    assert main(["equilibrium", wigley_stl, "--nominally-full", "0.9", "--mass", "1250",
                 "--cog", "50,0,4"]) == 2
    assert "--nominally-full needs --loading FILE" in capsys.readouterr().err
    assert main(["kn", wigley_stl, "--fsm-trim", "level", "--mass", "1250"]) == 2
    assert "--fsm-trim needs --loading FILE" in capsys.readouterr().err


def test_criteria_check_sets_the_exit_status(tmp_path):
    """--check: 0 when all pass, 1 when one fails, 3 when some are not evaluated."""
    import os
    from trihydro.cli.main import main
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    barge = os.path.join(root, "samples", "barge.3dm")
    general = tmp_path / "general.toml"            # the 2.2 checks only: no weather input
    src = open(os.path.join(root, "engine", "trihydro", "data", "is2008.toml"),
               encoding="utf-8").read()
    general.write_text(src.split("[[criterion]]\nid = \"weather_phi0\"")[0], encoding="utf-8")
    out = str(tmp_path / "out.txt")
    common = ["-q", "criteria", barge, "--mass", "1500", "-o", out, "--check"]
    assert main(common + ["--cog", "30,0,2.5", "--criteria", str(general)]) == 0
    assert main(common + ["--cog", "30,0,8", "--criteria", str(general)]) == 1
    assert main(common + ["--cog", "30,0,2.5"]) == 3          # weather not evaluated
    assert main(["-q", "criteria", barge, "--mass", "1500", "--cog", "30,0,8", "-o", out]) == 0


@pytest.fixture(scope="module")
def box_stl(tmp_path_factory):
    path = tmp_path_factory.mktemp("models") / "box.stl"
    v, f = shapes.box(60.0, 10.0, 6.0)
    trimesh.Trimesh(v, f, process=False).export(str(path))
    return str(path)


def _json(capsys, argv):
    capsys.readouterr()
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("tcg", [-0.3, 0.3])
def test_listed_box_is_judged_from_its_list(box_stl, capsys, tcg):
    # Box 60 x 10 x 6 m at T = 2 m, KG 3 m, G off the centreline by 0.3 m (to starboard for
    # -0.3, then the list is to starboard, positive heel).
    load = ["--mass", "1230", "--cog", "30,%g,3" % tcg]
    eq = _json(capsys, ["equilibrium", box_stl, *load, "--format", "json"])
    gz = _json(capsys, ["gz", box_stl, *load, "--heel", "0:60:2", "--format", "json"])
    s = gz["summary"]
    # The list is the equilibrium heel, and wall-sided: tan φ (GM + BM/2 tan² φ) = |TCG|.
    assert s["list_angle"] == pytest.approx(eq["heel"], abs=1e-6)
    GM, BM = 1.0 + 100.0 / 24.0 - 3.0, 100.0 / 24.0
    t = math.tan(math.radians(abs(s["list_angle"])))
    assert t * (GM + 0.5 * BM * t * t) == pytest.approx(abs(tcg), abs=1e-9)
    assert s["list_side"] == ("starboard" if tcg < 0 else "port")
    # The curve is on the side of the list, and holds the equilibrium heel itself.
    side = 1 if tcg < 0 else -1
    h = np.array([p["heel"] for p in gz["points"]]) * side
    g = np.array([p["gz"] for p in gz["points"]]) * side
    o = np.argsort(h)
    h, g = h[o], g[o]
    assert h[-1] == 60.0 and abs(s["list_angle"]) in set(h.tolist())
    # Areas: the integral of the command's own curve from the list.
    from trihydro.stability.criteria import area_under
    phe = abs(s["list_angle"])
    assert s["area_30"] == pytest.approx(area_under(h, g, phe, 30.0), rel=1e-12)
    assert s["area_40"] == pytest.approx(area_under(h, g, phe, 40.0), rel=1e-12)
    # GM is the slope at the list (checked against the exact curve just beside it).
    assert s["gm0"] == pytest.approx(s["gm0_slope"], rel=1e-4)
    # criteria: list_angle in the summary, areas from it (or from 0 when asked).
    c = _json(capsys, ["criteria", box_stl, *load, "--heel", "0:60:2", "--format", "json"])
    assert c["summary"]["list_angle"] == pytest.approx(s["list_angle"], abs=1e-12)
    rows = {r["id"]: r for r in c["results"]}
    assert rows["area_0_30"]["actual"] == pytest.approx(area_under(h, g, phe, 30.0), rel=1e-12)
    c0 = _json(capsys, ["criteria", box_stl, *load, "--heel", "0:60:2", "--areas-from",
                        "zero", "--format", "json"])
    rows0 = {r["id"]: r for r in c0["results"]}
    assert rows0["area_0_30"]["actual"] == pytest.approx(area_under(h, g, 0.0, 30.0),
                                                          rel=1e-12)


def test_drafts_at_the_perpendiculars_of_a_trimmed_box(box_stl, capsys):
    # Box 60 x 10 x 6 m at T = 2 m with G 3 m aft of the middle: it trims by the stern.
    # The plane z = T0 + (x − x0) tan θ gives every draft mark exactly.
    load = ["--mass", "1230", "--cog", "27,0,3"]
    eq = _json(capsys, ["equilibrium", box_stl, *load, "--ap", "5", "--fp", "55",
                        "--format", "json"])
    assert eq["trim"] < -1.0
    p, k = np.array(eq["waterplane"]["point"]), np.array(eq["waterplane"]["normal"])

    def z_at(x):
        return p[2] - k[0] * (x - p[0]) / k[2] - k[1] * (0.0 - p[1]) / k[2]

    assert eq["draft_ap"] == pytest.approx(z_at(5.0), abs=1e-12)
    assert eq["draft_fp"] == pytest.approx(z_at(55.0), abs=1e-12)
    assert eq["draft_mid"] == pytest.approx(z_at(30.0), abs=1e-12)
    assert eq["trim_by_stern_m"] == pytest.approx(eq["draft_ap"] - eq["draft_fp"], abs=1e-15)
    # The trim in metres over Lpp is the trim angle: tan θ = −trim_by_stern / Lpp.
    assert math.degrees(math.atan(-eq["trim_by_stern_m"] / 50.0)) == pytest.approx(
        eq["trim"], abs=1e-9)
    # Wall-sided box: the LCF is amidships, where the draft is the level draft 2 m.
    assert eq["draft_lcf"] == pytest.approx(2.0, abs=1e-6)
    assert eq["perpendiculars"] == {"ap": 5.0, "fp": 55.0, "lpp": 50.0,
                                    "source": "AP given, FP given"}
    gz = _json(capsys, ["gz", box_stl, *load, "--heel", "0", "--ap", "5", "--fp", "55",
                        "--format", "json"])
    pt = gz["points"][0]
    assert pt["draft_ap"] == pytest.approx(eq["draft_ap"], abs=1e-6)
    # Without --ap/--fp: the ends of the design waterline, with a note.
    capsys.readouterr()
    assert main(["equilibrium", box_stl, *load, "--format", "json"]) == 0
    out = capsys.readouterr()
    d = json.loads(out.out)
    assert (d["perpendiculars"]["ap"], d["perpendiculars"]["fp"]) == (0.0, 60.0)
    assert "AP and FP not given" in out.err


def _box_payload(tmp_path, L=20.0, B=10.0, D=8.0):
    from trihydro.hydro.body import Body, Component
    v, f = shapes.box(L, B, D)
    path = tmp_path / "box.json"
    path.write_text(json.dumps(Body([Component("hull", "hull", v, f)],
                                    source="box").to_payload()))
    return str(path)


def test_kn_says_no_gm_note_and_each_note_once(tmp_path):
    """Cross curves report no GM, and no heel grid changes a KN value: a box floating
    with zero freeboard (a real kink of GZ at 0°, which gz notes once) gives kn no GM
    note at all, at any number of displacements."""
    path = _box_payload(tmp_path)
    m = 1.025 * 200 * 8 * (1 - 1e-6)
    r = run("gz", path, "--mass", repr(m), "--cog", "10,0,1", "--heel", "0,10,20")
    assert r.returncode == 0
    said = (r.stdout + r.stderr).count("the curve has a kink there")
    assert said == 1, (r.stdout, r.stderr)                        # once: stderr, not the table
    r = run("kn", path, "--mass", "%r,%r,%r" % (m, m * (1 - 1e-7), m * (1 - 2e-7)),
            "--heel", "0,10,20")
    assert r.returncode == 0
    assert "GM" not in r.stdout + r.stderr and "kink" not in r.stdout + r.stderr
    # A table written to a file keeps its notes, as its record.
    out = tmp_path / "gz.txt"
    r = run("gz", path, "--mass", repr(m), "--cog", "10,0,1", "--heel", "0,10,20",
            "-o", str(out))
    assert r.returncode == 0 and "kink" in out.read_text() and "kink" in r.stderr


def test_the_equilibrium_figure_is_to_scale_with_no_empty_band(wigley_stl):
    """Both views to scale over the body's heights; the title just above them (no empty
    band), the legend right of the profile, and no "-0.000" for a TCB of round-off."""
    from trihydro.io.loaders import load
    from trihydro.plots.stability import plot_equilibrium
    from trihydro.stability.equilibrium import solve_equilibrium
    from trihydro.stability.loads import FixedWeight
    body = load(wigley_stl)
    res = solve_equilibrium(body, FixedWeight(2500.0, (45.0, 0.0, 4.5)))
    assert abs(res.cob[1]) < 1e-9
    fig = plot_equilibrium(body, res, title="wigley")
    try:
        sec, prof = fig.axes
        assert [ax.get_title() for ax in fig.axes] == [
            "section at x = %.3f m" % res.cob[0], "profile at y = 0.000 m"]
        assert "-0.000" not in fig._suptitle.get_text()
        for ax in fig.axes:
            assert ax.get_aspect() == 1.0
            assert ax.get_ylim()[0] < body.lo[2] and ax.get_ylim()[1] > body.hi[2]
            span = body.hi[2] - body.lo[2]
            assert ax.get_ylim()[1] - ax.get_ylim()[0] < 1.2 * span
        r = fig.canvas.get_renderer()
        top = max(ax.get_tightbbox(r).y1 for ax in fig.axes)
        gap = fig._suptitle.get_window_extent(r).y0 - top
        assert 0 <= gap <= 0.15 * fig.dpi
        leg = prof.get_legend().get_window_extent(r)
        assert leg.x0 > prof.get_window_extent(r).x1             # outside, on the right
        assert [t.get_text() for t in prof.get_legend().get_texts()] == [
            "hull", "waterline", "B (centre of buoyancy)", "G (centre of gravity)"]
    finally:
        import matplotlib.pyplot as plt
        plt.close(fig)


@pytest.mark.parametrize("cog", ["50,0,4.5", "50,0.3,4.5"])        # upright, listing
def test_the_gz_plot_keeps_gms_tangent_below_the_angle_label(wigley_stl, tmp_path, cog,
                                                             monkeypatch):
    """GM's tangent stops 5 % above GZmax; the band above it, to 1.15 GZmax, holds the
    label of the angle of GZmax, which it once ran into."""
    from trihydro.plots import stability as plots
    figs = []
    real = plots.plot_gz
    monkeypatch.setattr(plots, "plot_gz", lambda *a, **k: figs.append(real(*a, **k))
                        or figs[-1])
    r = run("criteria", wigley_stl, "--mass", 2500, "--cog", cog, "--plot", tmp_path / "c.png")
    assert r.returncode == 0, r.stderr
    (fig,) = figs
    try:
        ax = fig.axes[0]
        rend = fig.canvas.get_renderer()
        label, = [t for t in ax.texts if t.get_text().startswith("angle_gz_max >=")]
        box = label.get_bbox_patch().get_window_extent(rend)
        tangent, = [ln for ln in ax.lines if ln.get_label().startswith("GM =")]
        tips = ax.transData.transform(tangent.get_xydata())
        gz = [ln for ln in ax.lines if ln.get_label().startswith("GZ (")][0].get_ydata()
        assert tangent.get_ydata().max() <= 1.05 * gz.max() + 1e-12
        assert ax.get_ylim()[1] >= 1.15 * gz.max() - 1e-12
        assert tips[:, 1].max() < box.y0
    finally:
        import matplotlib.pyplot as plt
        plt.close(fig)


def test_the_equilibria_line_names_each_attitude_once(tmp_path):
    """A 9 × 10 × 10 m box, 300 t, G (4.5, 0, 4.3): upright unstable in both directions;
    two zeros of the heel search refine to the same loll in trim (37.37°). The line
    gives heel and trim, each attitude once, and no −0.0000."""
    v, f = shapes.box(9, 10, 10, origin=(0, 0, 0))
    p = tmp_path / "b9.json"
    p.write_text(json.dumps({"units": "m", "components": [
        {"name": "b", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    r = run("equilibrium", p, "--mass", 300, "--cog", "4.5,0,4.3")
    assert r.returncode == 0, r.stderr
    line = [ln for ln in r.stdout.splitlines() if ln.startswith("equilibria on")][0]
    items = line.split(": ", 1)[1].split("; ")
    assert len(items) == len(set(items)) and "-0.0000" not in line
    assert sum("trim 37.37" in it and "(stable)" in it for it in items) == 1


def _same_results(a, b):
    """Two criteria JSON outputs with the same criteria: ids, verdicts, required and
    actual values (to 1e-9)."""
    for x, y in zip(a["results"], b["results"]):
        assert (y["id"], y["verdict"]) == (x["id"], x["verdict"])
        for k in ("required", "actual"):
            if x[k] is None:
                assert y[k] is None, (x["id"], k)
            else:
                assert y[k] == pytest.approx(x[k], rel=1e-9, abs=1e-12), (x["id"], k)


def _split_payload(path, v, f, plane_point, plane_normal, names):
    """A closed mesh cut by a plane into two closed, touching parts (trimesh's slice and
    cap), written as a payload of two hull components ``names`` (below, above)."""
    m = trimesh.Trimesh(v, f, process=False)
    comps = []
    for name, n in zip(names, (-np.asarray(plane_normal, float), plane_normal)):
        part = m.slice_plane(plane_point, n, cap=True)
        assert part.is_watertight
        comps.append({"name": name, "role": "hull", "vertices": part.vertices.tolist(),
                      "faces": part.faces.tolist()})
    path.write_text(json.dumps({"units": "m", "components": comps}))
    return str(path)


@pytest.mark.parametrize("cut", [((0, 0, 2.0), (0, 0, 1)), ((0, 0, 4.6), (0, 0, 1)),
                                 ((0, 0, 6.0), (0, 0, 1)), ((30.0, 0, 0), (1, 0, 0))])
def test_a_hull_split_into_touching_parts_has_the_whole_ones_criteria(tmp_path, capsys, cut):
    """The joint of a bottom and its topside (or of two parts side by side) is inside the
    body, not its deck edge: θd, the weather criterion's inputs (C_B among them) and
    every criterion's required and actual values are those of the whole hull."""
    m = trimesh.load(os.path.join(ROOT, "samples", "wigley.stl"), process=False)
    whole = tmp_path / "whole.json"
    whole.write_text(json.dumps({"units": "m", "components": [
        {"name": "hull", "role": "hull", "vertices": m.vertices.tolist(),
         "faces": m.faces.tolist()}]}))
    split = _split_payload(tmp_path / "split.json", m.vertices, m.faces, *cut,
                           names=("bottom", "topside"))
    out = []
    for path in (str(whole), split):
        assert main(["criteria", path, "--mass", "1374.5", "--cog", "50,0,3.9", "--weather",
                     "--format", "json", "--no-cache"]) == 0
        out.append(json.loads(capsys.readouterr().out))
    a, b = out
    assert a["summary"]["theta_d"] == pytest.approx(55.304, abs=1e-3)
    assert b["summary"]["theta_d"] == pytest.approx(a["summary"]["theta_d"], abs=1e-9)
    assert a["passed"] is True and b["passed"] == a["passed"]
    assert b["weather_defaults"]["block_coefficient_from"] == "overall"
    for k in ("block_coefficient", "length_wl", "breadth", "draft", "gm", "kg"):
        assert b["weather_defaults"][k] == pytest.approx(a["weather_defaults"][k],
                                                         rel=1e-9), k
    # One hull in the water (the waterline at z = 4): the parts joined through a wet
    # contact (cut at z = 2 or x = 30), the bottom alone below a dry one (z = 4.6, 6).
    (ha,), (hb,) = a["weather_defaults"]["per_hull"], b["weather_defaults"]["per_hull"]
    assert hb["name"] == ("bottom" if cut[0][2] > 4.0 else "bottom+topside")
    for k in ("volume", "lwl", "bwl", "draft", "cb", "cm", "cp", "cwp"):
        assert hb[k] == pytest.approx(ha[k], rel=1e-9), k
    assert len(a["results"]) == len(b["results"])
    _same_results(a, b)


def _weather_criteria(tmp_path, key, parts):
    """`criteria --weather --format json` of the hull components ``parts`` ((name,
    vertices, faces), ...) written as the payload ``KEY.json``: 41 t at (5, 0, 1.5)."""
    path = tmp_path / ("%s.json" % key)
    path.write_text(json.dumps({"units": "m", "components": [
        {"name": n, "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}
        for n, v, f in parts]}))
    r = run("criteria", path, "--mass", 41, "--cog", "5,0,1.5", "--weather",
            "--format", "json")
    assert r.returncode == 0, r.stderr
    return r


def test_a_catamaran_meshed_as_one_component_has_the_two_components_criteria(tmp_path):
    """Two closed shells of one component are two hulls: the weather criterion takes the
    main hull's C_B (not the envelope's 0.5) and every criterion is the same as with the
    two hulls as two components (findingsC F20)."""
    port = shapes.box(10.0, 2.0, 3.0, origin=(0, -3.0, 0))
    stbd = shapes.box(10.0, 2.0, 3.0, origin=(0, 3.0, 0))
    comps = {"two": [("port", *port), ("stbd", *stbd)],
             "one": [("cat", np.concatenate([port[0], stbd[0]]),
                      np.concatenate([port[1], stbd[1] + len(port[0])]))]}
    out = {key: json.loads(_weather_criteria(tmp_path, key, parts).stdout)
           for key, parts in comps.items()}
    a, b = out["two"], out["one"]
    assert b["weather_defaults"]["block_coefficient"] == pytest.approx(1.0, rel=1e-12)
    assert b["weather_defaults"]["block_coefficient_from"] == 'hull "cat:0"'
    for k in ("block_coefficient", "length_wl", "breadth", "draft", "gm", "kg"):
        assert b["weather_defaults"][k] == pytest.approx(a["weather_defaults"][k],
                                                         rel=1e-12), k
    assert b["summary"]["theta_d"] == pytest.approx(a["summary"]["theta_d"], abs=1e-9)
    _same_results(a, b)


def test_a_catamaran_with_its_dry_bridge_deck_has_the_bare_ones_criteria(tmp_path):
    """A bridge deck touching both demihulls above the waterline joins no hulls: the
    per-hull records, the weather criterion's C_B (the demihull's 1, not the envelope's
    0.5), its roll angle's factors and the '2 hulls' note are the catamaran's without
    the deck (findingsE F6)."""
    port = shapes.box(10.0, 2.0, 3.0, origin=(0, -3.0, 0))
    stbd = shapes.box(10.0, 2.0, 3.0, origin=(0, 3.0, 0))
    deck = shapes.box(10.0, 8.0, 1.0, origin=(0, 0, 3.0), n=(2, 4, 1))
    out = {}
    for key, parts in {"bare": [("port", *port), ("stbd", *stbd)],
                       "deck": [("port", *port), ("stbd", *stbd), ("deck", *deck)]}.items():
        r = _weather_criteria(tmp_path, key, parts)
        notes = [m for m in r.stderr.splitlines() if "hulls are in the water" in m]
        out[key] = (json.loads(r.stdout), notes)
    (a, na), (b, nb) = out["bare"], out["deck"]
    assert len(na) == 1 and nb == na
    wa, wb = a["weather_defaults"], b["weather_defaults"]
    assert wb["block_coefficient"] == pytest.approx(1.0, rel=1e-12)
    assert wb["block_coefficient_from"] == wa["block_coefficient_from"] == 'hull "port"'
    assert [h["name"] for h in wb["per_hull"]] == ["port", "stbd"]
    for h0, h1 in zip(wa["per_hull"], wb["per_hull"]):
        for k in ("volume", "lwl", "bwl", "draft", "waterplane_area", "midship_area",
                  "cb", "cm", "cp", "cwp"):
            assert h1[k] == pytest.approx(h0[k], rel=1e-11), k
    # The roll angle's factors are the hull's (the deck's windage is its own).
    assert b["weather"]["X2"] == a["weather"]["X2"] == 1.0
    for k in ("X1", "k", "r", "s", "phi1", "block_coefficient", "B_over_d", "OG"):
        assert b["weather"][k] == pytest.approx(a["weather"][k], rel=1e-9), k


@pytest.mark.parametrize("heels, coarse", [("0,30,40,90", "50 deg apart (40 to 90 deg)"),
                                           ("0:90:10", "10 deg apart (0 to 10 deg)"),
                                           ("0:90:5", None), ("0:180:5", None)])
def test_criteria_on_a_coarse_heel_grid_get_a_note(box_stl, heels, coarse):
    """Areas are trapezoids on the computed heels: a step over 5 deg (up to 90 deg) is
    too coarse for the verdicts, and the run says so (findingsC F17)."""
    r = run("criteria", box_stl, "--mass", "1230", "--cog", "30,0,3", "--heel", heels)
    assert r.returncode == 0, r.stderr
    said = [ln for ln in r.stderr.splitlines() if "criteria want a heel step" in ln]
    if coarse is None:
        assert not said
    else:
        assert len(said) == 1 and "the heels computed are up to " + coarse in said[0]
        assert "criteria want a heel step of 5 deg or less" in said[0]


def test_a_downflooding_name_given_twice_names_its_places(wigley_stl, tmp_path):
    """G15k (the options' side): "duplicate names vent" named neither the option nor the
    file: each duplicate name now comes with the places that give it."""
    p = tmp_path / "df.csv"
    p.write_text("vent,50,-4,9\n")
    r = run("gz", wigley_stl, "--mass", "2500", "--cog", "50,0,5", "--heel", "0,10",
            "--downflooding", "vent=50,4,9", "--downflooding-file", p)
    assert r.returncode == 2
    assert r.stderr.splitlines()[-1] == (
        'trihydro: error: downflooding points: duplicate names vent ("vent" in '
        "--downflooding vent=50,4,9 and --downflooding-file %s)" % p)


def test_a_listed_equilibrium_says_its_gm_with_the_trim_free(capsys):
    # The trimaran listed 10.9 deg: equilibrium printed GMt 4.2042 m (trim held), criteria
    # and gz GM0 3.9116 m (the free-trim curve's slope), and neither said why (findingsI F6).
    import json
    from trihydro.cli.main import main
    model = os.path.join(ROOT, "samples", "trimaran.3dm")
    load = ["--mass", "1400", "--cog", "35.78,-0.8,7.5"]
    assert main(["-q", "equilibrium", model] + load + ["--format", "json"]) == 0
    eq = json.loads(capsys.readouterr().out)
    assert main(["-q", "criteria", model] + load + ["--format", "json"]) == 0
    gm0 = json.loads(capsys.readouterr().out)["summary"]["gm0"]
    said = [n for n in eq["notes"] if "with the trim free to follow" in n]
    assert said == ["GMt = %.4f m at the list is the stiffness with the trim held; with the "
                    "trim free to follow (the slope of the free-trim GZ curve there, the GM0 "
                    "of criteria and gz) it is %.4f m" % (eq["gmt"], gm0)]
    assert abs(eq["gmt"] - gm0) > 0.2
