"""The tank commands (tank, loading, ballast-sweep) and --loading on the stability commands."""
import csv
import io
import json
import os
import sys

import pytest

from test_loading import synthetic_trimaran
from conftest import run_cli as run

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLE_LOADING = os.path.join(ROOT, "samples", "loading", "trimaran_ballast.toml")




@pytest.fixture(scope="module")
def model(tmp_path_factory):
    body = synthetic_trimaran(tank_name="Ballast tank")
    d = body.to_payload()
    d["meta"] = body.meta
    path = tmp_path_factory.mktemp("models") / "trimaran.json"
    path.write_text(json.dumps(d))
    return str(path)


def test_tank_table_json_and_csv(model, tmp_path):
    r = run("tank", model, "--step", "0.5")
    assert r.returncode == 0, r.stderr
    assert 'tank "Ballast tank"' in r.stdout and "sounding" in r.stdout and "[t.m]" in r.stdout
    assert "> 1 at draft" not in r.stderr       # a tank's C_B is no hull's coefficient
    r = run("tank", model, "--soundings", "0:6:1", "--heel", "10", "--format", "json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    t = data["tanks"][0]
    assert t["name"] == "Ballast tank" and data["heel"] == 10.0
    assert [row["sounding"] for row in t["rows"]] == [0, 1, 2, 3, 4, 5, 6]
    assert t["rows"][3]["free_surface"]["normal"][1] > 0.17
    out = tmp_path / "cal.csv"
    r = run("tank", model, "--tank", "Ballast tank", "--format", "csv", "-o", out, "--plot",
            tmp_path / "cal.png")
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert rows[0]["tank"] == "Ballast tank" and "volume [m3]" in rows[0]
    assert (tmp_path / "cal.png").stat().st_size > 1000


def test_tank_errors(model):
    r = run("tank", model, "--tank", "WB9")
    assert r.returncode == 2 and 'no tank "WB9"; its tanks: Ballast tank' in r.stderr
    assert "Traceback" not in r.stderr
    r = run("tank", model, "--pipe", "0,40")
    assert r.returncode == 2 and "misses the tank" in r.stderr
    # The option at fault, not the component it would have overridden.
    r = run("tank", model, "--permeability", "1.5")
    assert r.returncode == 2
    assert "trihydro: error: --permeability 1.5 must be in (0, 1]\n" in r.stderr
    r = run("tank", model, "--permeability", "95")
    assert r.returncode == 2
    assert "--permeability 95 must be in (0, 1] (a percentage? 95% is 0.95)" in r.stderr


def test_loading_listing(model):
    r = run("loading", model, "--loading", SAMPLE_LOADING, "--equilibrium")
    assert r.returncode == 0, r.stderr
    out = r.stdout
    for word in ("lightship", "Ballast tank", "total", "KG_v", "GM_eff", "GG_v", "fsm"):
        assert word in out, word
    r = run("loading", model, "--loading", SAMPLE_LOADING, "--format", "json",
            "--fluids", "shift", "--equilibrium")
    data = json.loads(r.stdout)
    assert data["loading"]["method"] == "shift"
    assert data["loading"]["gm"] - data["loading"]["gm_eff"] == pytest.approx(
        data["loading"]["ggv"])
    assert [row["item"] for row in data["rows"]] == ["lightship", "Ballast tank", "total"]


def test_loading_errors_without_traceback(model, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[lightship]\nmass = 1400\ncog = [35.78, 0, 7.5]\n\n[tanks."Ballast tank"]\n'
                   "fill = 1.4\n")
    r = run("loading", model, "--loading", bad)
    assert r.returncode == 2
    assert r.stderr.strip() == ('trihydro: error: bad.toml, line 6: [tanks."Ballast tank"] '
                                "fill = 1.4: out of range 0..1 (a fraction of the capacity)")
    r = run("loading", model, "--loading", tmp_path / "none.toml")
    assert r.returncode == 2 and "no such file" in r.stderr


def test_ballast_sweep_solves_are_budgeted(model):
    r = run("ballast-sweep", model, "--loading", SAMPLE_LOADING, "--tank", "Ballast tank",
            "--fills", "0:1:0.25", "--max-solves", "4")
    assert r.returncode == 2 and r.stderr.endswith(
        "ballast-sweep: 5 fills (one free-floating equilibrium each, and the tank empty): 5 "
        "solves on a model of %s triangles, more than the limit of 4 (raise it with "
        "--max-solves N)\n" % r.stderr.split("on a model of ")[1].split()[0]), r.stderr


def test_ballast_sweep_table_and_plot(model, tmp_path):
    png = tmp_path / "sweep.png"
    r = run("ballast-sweep", model, "--loading", SAMPLE_LOADING, "--tank", "Ballast tank",
            "--fills", "0:1:0.25", "--plot", png, "--format", "json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    assert [row["fill"] for row in rows] == [0, 25, 50, 75, 100]
    for key in ("trim", "sinkage", "lcg", "vcg", "vcb", "km", "kg_v", "gm", "gm_eff"):
        assert key in rows[0], key
    ggv = [row["ggv"] for row in rows]
    assert max(ggv) == ggv[2]
    assert png.stat().st_size > 1000
    r = run("ballast-sweep", model, "--loading", SAMPLE_LOADING, "--tank", "X1")
    assert r.returncode == 2 and 'no tank "X1"' in r.stderr


def test_stability_commands_take_a_loading(model):
    r = run("equilibrium", model, "--loading", SAMPLE_LOADING, "--format", "json")
    assert r.returncode == 0, r.stderr
    eq = json.loads(r.stdout)
    assert eq["load"]["method"] == "fsm" and eq["load"]["kg_v"] > eq["load"]["kg"]
    assert "fluids: fsm" in r.stderr and "KG_v" in r.stderr
    r2 = run("equilibrium", model, "--loading", SAMPLE_LOADING, "--fluids", "shift",
             "--format", "json")
    sh = json.loads(r2.stdout)
    assert sh["load"]["method"] == "shift"
    assert sh["gmt"] == pytest.approx(eq["gmt"], rel=1e-4)
    r = run("gz", model, "--loading", SAMPLE_LOADING, "--fluids", "shift", "--heel", "0:30:10")
    assert r.returncode == 0, r.stderr
    r = run("criteria", model, "--loading", SAMPLE_LOADING, "--heel", "0:60:2")
    assert r.returncode == 0, r.stderr
    assert "gm0" in r.stdout and "overall" in r.stdout
    r = run("kn", model, "--loading", SAMPLE_LOADING, "--heel", "0:20:10")
    assert r.returncode == 0, r.stderr
    assert "KG_v" in r.stderr
    # --loading replaces --mass/--cog; --fluids alone is a mistake.
    r = run("gz", model, "--loading", SAMPLE_LOADING, "--mass", "100", "--heel", "10")
    assert r.returncode == 2 and "leave out --mass" in r.stderr
    r = run("gz", model, "--fluids", "shift", "--mass", "1500", "--cog", "36,0,7")
    assert r.returncode == 2 and "--fluids needs --loading" in r.stderr


def test_ballast_sweep_on_the_sample_trimaran(tmp_path):
    """The seed's ballast study (figs. 10-11) on samples/trimaran.3dm."""
    sample = os.path.join(ROOT, "samples", "trimaran.3dm")
    r = run("ballast-sweep", sample, "--loading", SAMPLE_LOADING, "--tank", "Ballast tank",
            "--fills", "0:1:0.25", "--format", "json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    assert rows[0]["displacement"] == pytest.approx(1400.0, rel=1e-9)
    assert rows[0]["lcg"] == pytest.approx(35.78) and rows[0]["vcg"] == pytest.approx(7.5)
    ggv = [row["ggv"] for row in rows]
    assert ggv[0] == ggv[-1] == 0.0 and max(ggv) == ggv[2] > 0.05
    assert all(b["sinkage"] > a["sinkage"] for a, b in zip(rows, rows[1:]))
    for row in rows:
        assert row["gm"] - row["gm_eff"] == pytest.approx(row["ggv"], abs=1e-12)
        assert 5.0 < row["gm_eff"] < 9.0


def test_a_small_tanks_inertia_in_a_big_ship_is_not_printed_as_zero(tmp_path):
    """G17: a 0.5 m sump in a 330 x 60 x 30 m hull printed It = Il = 0 (below 1e-12 of
    330⁴) beside its non-zero FSM; a 0.1 m one too in the JSON. They are the tank's."""
    from trihydro.geometry import shapes
    comps = []
    # shapes.box's origin: x and z from, y about (the hull y -30..30).
    for name, role, dims, origin in (("Hull", "hull", (330.0, 60.0, 30.0), (0, 0, 0)),
                                     ("Sump", "tank", (0.5, 0.5, 2.0), (100, 0, 1)),
                                     ("Pot", "tank", (0.1, 0.1, 2.0), (120, 0, 1))):
        v, f = shapes.box(*dims, origin=origin)
        c = {"name": name, "role": role, "vertices": v.tolist(), "faces": f.tolist()}
        if role == "tank":
            c["density"] = 0.9
        comps.append(c)
    m = tmp_path / "vlcc_sump.json"
    m.write_text(json.dumps({"units": "m", "components": comps}))
    r = run("tank", str(m), "--tank", "Sump", "--step", "0.5")
    assert r.returncode == 0, r.stderr
    row = [ln.split() for ln in r.stdout.splitlines() if ln.split()[:1] == ["0.5000"]][0]
    assert row[-3:] == ["0.0052", "0.0052", "0.0047"], r.stdout
    r = run("tank", str(m), "--step", "0.5", "--format", "json")
    assert r.returncode == 0, r.stderr
    pot, = [t for t in json.loads(r.stdout)["tanks"] if t["name"] == "Pot"]
    assert pot["rows"][1]["it"] == pytest.approx(0.1 ** 4 / 12, rel=1e-9)
    r = run("tank", str(m), "--tank", "Pot", "--step", "0.5", "--format", "csv")
    assert "8.33333" in r.stdout.splitlines()[2], r.stdout


@pytest.mark.parametrize("attitude,what", [
    (["--heel", "90"], "at heel 90 deg and trim 0 deg"),
    (["--heel", "-90"], "at heel -90 deg and trim 0 deg"),
    (["--trim", "90"], "at heel 0 deg and trim 90 deg"),
    (["--heel", "90", "--trim", "10"], "at heel 90 deg and trim 10 deg"),
])
def test_a_sounding_table_at_90_degrees_is_refused(model, attitude, what):
    """G10: at heel or trim ±90° the pipe lies in the free surface: every sounding, 0 (an
    empty pipe) too, read 50 %. Near 90° the table is a sliver of the fills: a note."""
    r = run("tank", model, "--tank", "Ballast tank", "--step", "1", *attitude)
    assert r.returncode == 2, r.stdout
    assert ('tank "Ballast tank": %s the sounding pipe (vertical in the tank) lies in the '
            "free surface: every sounding gives the same surface" % what) in r.stderr
    assert "give --heel and --trim away from 90 deg" in r.stderr
    r = run("tank", model, "--tank", "Ballast tank", "--step", "1", "--heel", "89.9")
    assert r.returncode == 0, r.stderr
    assert "the sounding pipe nearly lies in the free surface" in r.stderr
    r = run("tank", model, "--tank", "Ballast tank", "--step", "1", "--heel", "60")
    assert r.returncode == 0 and "nearly lies" not in r.stderr, r.stderr
