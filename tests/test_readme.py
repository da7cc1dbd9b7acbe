"""The README's headline numbers, read from README.md and computed again.

Each figure is parsed out of the README text and compared, at the precision the README
prints it, with what the code computes now: the README cannot drift from the engine
without this failing. A phrase that is no longer found fails too (update the README and
this test together).
"""
import json
import os
import re

import pytest

from conftest import ROOT, run_cli

README = os.path.join(ROOT, "README.md")
SAMPLES = os.path.join(ROOT, "samples")
TRIMARAN = os.path.join(SAMPLES, "trimaran.3dm")
LOADING = os.path.join(SAMPLES, "loading", "trimaran_ballast.toml")
# Each test samples and solves the trimaran sample: part of `make test`, not of -m "not slow".
pytestmark = pytest.mark.slow

WEATHER = os.path.join(ROOT, "engine", "trihydro", "data", "weather_example.toml")


@pytest.fixture(scope="module")
def readme():
    with open(README, encoding="utf-8") as fh:
        return fh.read()


def find(pattern, text, what):
    m = re.search(pattern, text, re.S)
    assert m, "README.md no longer says %s (pattern %r)" % (what, pattern)
    return m


def as_printed(value, text):
    """``value`` rounded to the decimals of ``text`` (the README's own figure)."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return "%.*f" % (decimals, value)


def test_criteria_table_of_the_trimaran(readme):
    """The criteria table (and with it GM0 = 6.7138 m) is what `trihydro criteria` prints."""
    block = find(r"The trimaran sample with its light ship.*?```\n(.*?)```", readme,
                 "the criteria table").group(1)
    rows = {}
    for line in block.splitlines():
        m = re.match(r"\s*(\w+)\s+.*?\s(-?\d+\.\d+)\s+(-?\d+\.\d+)\s+(\S+)\s+(-?\d+\.\d+)"
                     r"\s+(pass|FAIL|n/a)\s*$", line)
        if m:
            rows[m.group(1)] = m.groups()[1:]
    assert {"area_0_30", "area_0_40", "area_30_40", "gz_30", "angle_gz_max", "gm0",
            "weather_phi0", "weather_areas"} <= set(rows)
    assert rows["gm0"][1] == "6.7138"
    overall = find(r"\noverall: (\w+)\n", block, "the overall verdict").group(1)

    r = run_cli("criteria", TRIMARAN, "--mass", "1400", "--cog", "35.78,0,7.5", "--weather",
                WEATHER, "--format", "json")
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    results = {x["id"]: x for x in got["results"]}
    assert set(results) == set(rows)
    for cid, (required, actual, unit, margin, verdict) in rows.items():
        x = results[cid]
        assert as_printed(x["required"], required) == required, cid
        assert as_printed(x["actual"], actual) == actual, cid
        assert as_printed(x["margin"], margin) == margin, cid
        assert {True: "pass", False: "FAIL", None: "n/a"}[x["passed"]] == verdict, cid
    assert {True: "PASS", False: "FAIL"}.get(got["passed"], "INCOMPLETE") == overall
    # The prose under the figure: deck edge at 25.6 deg, GZ max at 29 deg.
    deck = find(r"deck\s+edge immerses at (\d+\.\d+)°", readme, "the deck-edge angle").group(1)
    assert as_printed(got["summary"]["theta_d"], deck) == deck
    peak = find(r"GZ peaks at (\d+)°", readme, "the angle of GZ max").group(1)
    assert as_printed(got["summary"]["theta_max"], peak) == peak


def test_ballast_sweep_figures(readme):
    """110.3 t.m and GG_v 0.071 m at half full; sinkage, trim and GM_eff of the sweep; the
    GM0 7.0778 m of the sample condition."""
    from trihydro.io.loaders import load
    from trihydro.loading.resolve import read_loading
    from trihydro.loading.studies import ballast_sweep

    m = find(r"largest free-surface effect comes at (\w+) full: ρ i_T = (\d+\.\d+) t·m\s+"
             r"and GG_v = (\d+\.\d+) m", readme, "the sweep's free-surface peak")
    at, fsm, ggv = m.groups()
    assert at == "half"
    m = find(r"Ballasting sinks\s+the ship (\d+\.\d+) m and trims it (\d+\.\d+)° by the bow, "
             r"and GM_eff rises from (\d+\.\d+) to (\d+\.\d+) m", readme, "the sweep's ends")
    sink, trim, gm_from, gm_to = m.groups()
    gm0 = find(r"on the\s+sample GM0 is (\d+\.\d+) m by both", readme, "the sample GM0").group(1)

    body = load(TRIMARAN)
    loading = read_loading(LOADING).resolve(body)
    fills = [0.1 * i for i in range(11)]
    rows = ballast_sweep(body, loading, "Ballast tank", fills)
    peak = max(rows, key=lambda r: r["fsm"])
    assert peak["fill"] == pytest.approx(50.0)
    assert as_printed(peak["fsm"], fsm) == fsm
    assert as_printed(peak["ggv"], ggv) == ggv
    assert as_printed(peak["gm_eff"], gm0) == gm0
    full, empty = rows[-1], rows[0]
    assert as_printed(full["sinkage"], sink) == sink
    assert full["trim"] > 0 and as_printed(full["trim"], trim) == trim       # bow down
    assert as_printed(empty["gm_eff"], gm_from) == gm_from
    assert as_printed(full["gm_eff"], gm_to) == gm_to


SAMPLE_ROW = r"\| `%s\.3dm` \| [^\n]*\| ([^|\n]*) \|\n"


def test_sample_table(readme):
    """The 'at its design draft' column of the sample table."""
    from trihydro import hydrostatics, load
    from trihydro.stability.equilibrium import solve_equilibrium
    from trihydro.stability.loads import FixedWeight

    cells = {name: find(SAMPLE_ROW % name, readme, "the %s row" % name).group(1)
             for name in ("trimaran", "wigley", "barge", "semisub", "buoy")}

    # trimaran: T = 3.3 m: 1366 m³ = 1400 t, floating level (LCB = LCG = 35.78 m), GM_T = 6.7 m
    m = find(r"T = (\d+\.\d+) m: (\d+) m³ = (\d+) t, floating level \(LCB = LCG = "
             r"(\d+\.\d+) m\), GM_T = (\d+\.\d+) m", cells["trimaran"], "the trimaran cell")
    draft, vol, mass, lcg, gmt = m.groups()
    ship = find(r"light ship (\d+) t at G = \((\d+\.\d+), 0, (\d+\.\d+)\)", readme,
                "the trimaran light ship").groups()
    assert ship[0] == mass and ship[1] == lcg
    body = load(TRIMARAN)
    assert body.meta["trihydro.lightship.mass"] == float(mass)
    e = solve_equilibrium(body, FixedWeight(float(mass), (float(lcg), 0.0, float(ship[2]))))
    assert as_printed(e.draft, draft) == draft
    assert abs(e.heel) < 1e-6 and abs(e.trim) < 5e-3             # level, to 0.005 deg
    assert as_printed(e.hydrostatics.volume, vol) == vol
    assert as_printed(float(e.cob[0]), lcg) == lcg
    assert as_printed(e.gmt, gmt) == gmt

    # wigley: 2777.2 m³ (closed form 2777.8, −0.02 %), at T = 6.25 of its row.
    m = find(r"(\d+\.\d+) m³ \(closed form (\d+\.\d+), −(\d+\.\d+) %\)", cells["wigley"],
             "the wigley cell")
    vol, exact, err = m.groups()
    T = float(find(r"L = 100, B = 10, T = (\d+\.\d+)", readme, "the Wigley draft").group(1))
    h = hydrostatics(load(os.path.join(SAMPLES, "wigley.3dm")), draft=T)
    assert as_printed(h.volume, vol) == vol
    closed = 4.0 / 9.0 * 100.0 * 10.0 * T          # Wigley: V = (4/9) L B T
    assert as_printed(closed, exact) == exact
    assert as_printed(100.0 * (1.0 - h.volume / closed), err) == err

    for name in ("barge", "semisub", "buoy"):
        m = find(r"T = (\d+(?:\.\d+)?) m: (\d+(?:\.\d+)?) m³", cells[name], "the %s cell" % name)
        draft, vol = m.groups()
        h = hydrostatics(load(os.path.join(SAMPLES, name + ".3dm")), draft=float(draft))
        assert as_printed(h.volume, vol) == vol, name


def test_listed_weather_figures_of_docs_stability():
    """docs/stability.md: the trimaran listed 10.94° with the weather criterion from the
    model, its inputs at the list (B, d, C_B, A, Z, lw1, φ0, φ1, a, b) and the failure."""
    with open(os.path.join(ROOT, "docs", "stability.md"), encoding="utf-8") as fh:
        text = fh.read()
    m = find(r"the trimaran lists (\d+\.\d+)°\s+and its port ama is out of the water: B = "
             r"(\d+\.\d+) m \(main hull and starboard ama\), d =\s+(\d+\.\d+) m, C_B = "
             r"(\d+\.\d+) \(the main hull's\), A = (\d+\.\d+) m², Z = (\d+\.\d+) m, lw1 = "
             r"(\d+\.\d+) m, φ0 =\s+(\d+\.\d+)°, φ1 = (\d+\.\d+)°, a = (\d+\.\d+) > b = "
             r"(\d+\.\d+) m·rad: the weather criterion fails", text, "the listed weather check")
    r = run_cli("criteria", TRIMARAN, "--mass", "1400", "--cog", "35.78,-0.8,7.5",
                "--weather", "--format", "json")
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    w, wd = got["weather"], got["weather_defaults"]
    ours = (got["summary"]["list_angle"], wd["breadth"], wd["draft"], wd["block_coefficient"],
            w["windage_area"], w["lever_z"], w["lw1"], w["phi0"], w["phi1"], w["area_a"],
            w["area_b"])
    for value, printed in zip(ours, m.groups()):
        assert as_printed(value, printed) == printed
    assert {r["id"]: r["passed"] for r in got["results"]}["weather_areas"] is False
