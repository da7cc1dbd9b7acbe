"""Limiting KG: closed form on a box, the trim it floats at, the verdict either side of the
answer on the trimaran, the CLI's public JSON, and the set that fails at any KG."""
import functools
import json
import math
import os
import pickle
from concurrent.futures import ThreadPoolExecutor

import pytest

from conftest import ROOT, make_body
from trihydro import FixedWeight, solve_equilibrium
from trihydro.cli.main import main
from trihydro.errors import TrihydroError
from trihydro.geometry.shapes import box
from trihydro.stability.criteria import evaluate, load_criteria
from trihydro.stability.gz import gz_curve
from trihydro.stability.limiting_kg import (LimitingKGOptions, _grid_point, limiting_kg,
                                            limiting_kg_point)

GM_ONLY = {"meta": {"name": "GM0 only"},
           "criterion": [{"id": "gm0", "type": "gm0", "description": "GM0",
                          "reference": "test", "required": 0.15}]}
L, B, D = 40.0, 10.0, 6.0
FAST = LimitingKGOptions(heels=tuple(float(h) for h in range(0, 31, 5)), tol=1e-4,
                         deck_edge=None)


@pytest.fixture(scope="module")
def barge():
    return make_body(box(L, B, D))


def test_box_gm_criterion_closed_form(barge):
    # Upright box at draft T: KM = T/2 + B²/(12 T); with GM0 >= 0.15 alone, KG_lim = KM - 0.15.
    T = 2.0
    disp = 1.025 * L * B * T
    row = limiting_kg_point(barge, disp, 0.0, GM_ONLY, FAST)
    km = T / 2 + B ** 2 / (12 * T)
    assert row.governing == "gm0"
    assert km - 0.15 - FAST.tol <= row.kg <= km - 0.15 + 1e-9
    assert row.kg_bracket[1] - row.kg_bracket[0] <= FAST.tol
    assert row.gm0 == pytest.approx(0.15, abs=2 * FAST.tol)
    assert row.lcg == pytest.approx(L / 2, abs=1e-9)


def test_trimmed_condition_floats_at_its_trim(barge):
    disp = 1.025 * L * B * 2.0
    row = limiting_kg_point(barge, disp, 1.0, GM_ONLY, FAST)
    assert row.lcg > L / 2                      # bow down: B, and G above it, move forward
    eq = solve_equilibrium(barge, FixedWeight(disp, [row.lcg, 0.0, row.kg]))
    assert eq.trim == pytest.approx(1.0, abs=1e-6)
    assert eq.heel == pytest.approx(0.0, abs=1e-6)


def test_fails_at_any_kg(barge):
    crit = json.loads(json.dumps(GM_ONLY))
    crit["criterion"][0]["required"] = 100.0
    row = limiting_kg_point(barge, 1.025 * L * B * 2.0, 0.0, crit, FAST)
    assert row.kg is None and row.governing == "gm0" and row.failing == ["gm0"]
    assert "fail even with G at KG = 0" in row.notes[-1]


def test_trimaran_verdict_either_side_of_the_answer():
    import trihydro
    body = trihydro.load(os.path.join(ROOT, "samples", "trimaran.3dm"))
    opt = LimitingKGOptions(heels=tuple(float(h) for h in range(0, 61, 3)), tol=0.005)
    row = limiting_kg_point(body, 1400.0, 0.0, None, opt)
    lo, hi = row.kg_bracket
    assert row.kg == lo and hi - lo <= opt.tol
    rules = load_criteria(None)

    def verdict(kg):
        res = gz_curve(body, FixedWeight(1400.0, [row.lcg, 0.0, kg]), opt.heels)
        return evaluate(rules, res.curve())
    below, above = verdict(lo), verdict(hi)
    assert not any(r.passed is False for r in below)
    assert row.governing in [r.id for r in above if r.passed is False]
    assert set(row.not_evaluated) == {"weather_phi0", "weather_areas"}
    # The light ship's KG 7.5 m passes with room: the limit lies above it.
    assert row.kg > 7.5


def test_grid_map_and_pickling(barge):
    rules = load_criteria(GM_ONLY)
    work = functools.partial(_grid_point, body=barge, criteria=rules, options=FAST)
    assert pickle.loads(pickle.dumps(work)).keywords["options"] == FAST
    with ThreadPoolExecutor(2) as pool:
        res = limiting_kg(barge, [820.0, 1230.0], [0.0], GM_ONLY, FAST, map=pool.map)
    serial = limiting_kg(barge, [820.0, 1230.0], [0.0], GM_ONLY, FAST)
    assert [r.kg for r in res.rows] == [r.kg for r in serial.rows]
    for r in res.rows:
        T = r.displacement / (1.025 * L * B)
        assert r.kg == pytest.approx(T / 2 + B ** 2 / (12 * T) - 0.15, abs=FAST.tol)


def test_cli_json(barge, tmp_path, capsys):
    model = tmp_path / "box.json"
    model.write_text(json.dumps(barge.to_payload()))
    crit = tmp_path / "gm.json"
    crit.write_text(json.dumps(GM_ONLY))
    out = tmp_path / "lkg.json"
    assert main(["limiting-kg", str(model), "--displacements", "820,1230", "--criteria",
                 str(crit), "--heel", "0:30:5", "--tol", "0.001", "--no-deck-edge",
                 "--format", "json", "-o", str(out), "--plot", str(tmp_path / "l.png")]) == 0
    obj = json.loads(out.read_text())
    assert [r["displacement"] for r in obj["rows"]] == [820.0, 1230.0]
    for r in obj["rows"]:
        assert set(r) >= {"displacement", "trim", "kg", "governing"}
        assert r["governing"] == "gm0" and r["trim"] == 0.0
    assert (tmp_path / "l.png").stat().st_size > 1000
    assert main(["limiting-kg", str(model), "--displacements", "820", "--kg-range",
                 "5,1"]) == 2
    assert "--kg-range" in capsys.readouterr().err
    assert main(["limiting-kg", str(model), "--displacements", "820", "--rho", "1025"]) == 2
    assert "not kg/m³ (give --rho 1.025)" in capsys.readouterr().err


def test_the_criteria_notes_are_logged_once_not_per_trial_kg(barge, caplog):
    """The weather tables' range note of each trial KG is alike: logged once, at the
    answer (a booklet's limiting-KG table printed dozens of them)."""
    import logging
    weather = os.path.join(ROOT, "samples", "loading", "trimaran_weather.toml")
    opt = LimitingKGOptions(heels=tuple(float(h) for h in range(0, 61, 5)), tol=1e-3,
                            deck_edge=None, weather=weather)
    with caplog.at_level(logging.DEBUG, logger="trihydro"):
        row = limiting_kg_point(barge, 1.025 * L * B * 2.0, 0.0, None, opt)
    ranges = [r.getMessage() for r in caplog.records if "data range" in r.getMessage()]
    assert row.kg is not None and row.curves >= 4
    assert len(ranges) == 1 and "B/d = " in ranges[0], ranges
    assert not any("<weather>" in r.getMessage() for r in caplog.records)


def test_weather_at_trial_kgs_above_the_metacentre(barge, tmp_path, capsys):
    """The KG search runs from the baseline to the deck, above KM: a trial (full or
    predicted) with GM <= 0 fails the weather criterion and the search goes on; it was an
    error blaming the weather file for a [ship] gm it does not have."""
    w = tmp_path / "w1.toml"
    w.write_text("[wind]\narea = 120.0\nlever = 3.0\n")
    model = tmp_path / "box.json"
    model.write_text(json.dumps(barge.to_payload()))
    code = main(["limiting-kg", str(model), "--displacements", "1230", "--heel", "0:60:5",
                 "--weather", str(w), "--format", "json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    row = json.loads(out)["rows"][0]
    # T = 3 m: KM = 4.2778 m < D; area_0_30 governs as without --weather (4.0822 on 0:90:1).
    assert row["governing"] == "area_0_30" and 4.0 < row["kg"] < 4.2
    assert "must be positive" not in err


def test_a_weather_file_s_values_of_one_condition_are_refused(barge, capsys):
    """The limiting KG is judged at every trial displacement and KG: a weather file's
    [ship] draught, L_wl, B (applied at every trial before) or Δ, KG (silently replaced)
    describe one loading condition and are an error naming the file and the keys, before
    any work, through the command and the API alike."""
    example = os.path.join(ROOT, "engine", "trihydro", "data", "weather_example.toml")
    model = os.path.join(ROOT, "samples", "trimaran.3dm")
    assert main(["limiting-kg", model, "--displacements", "1400", "--weather", example]) == 2
    err = capsys.readouterr().err
    assert err == ("trihydro: error: weather_example.toml: [ship] length_wl, breadth, "
                   "draft, displacement, kg describe one loading condition, and the "
                   "limiting KG is judged at every trial displacement and KG: remove them "
                   "(each trial's own are taken from its hydrostatics)\n")
    w = {"wind": {"area": 50.0, "lever": 3.0}, "ship": {"draft": 2.0}}
    with pytest.raises(TrihydroError, match=r"^<weather>: \[ship\] draft describe one "):
        limiting_kg(barge, [820.0], options=LimitingKGOptions(weather=w))
    with pytest.raises(TrihydroError, match=r"^w.toml: \[ship\] gm describe one "):
        limiting_kg_point(barge, 820.0, 0.0, None, LimitingKGOptions(
            weather={"ship": {"gm": 1.0}}, weather_name="w.toml"))


def test_tolerance_has_a_floor_and_the_bisection_ends(barge, tmp_path, capsys):
    """A tolerance below float spacing ran forever: it is refused below 1 µm, and the
    bisection stops when its bracket no longer shrinks."""
    from trihydro.stability.limiting_kg import _bisect
    calls = []
    lo, hi = _bisect(lambda x: calls.append(x) or x < 1.0, 0.0, 2.0, 1e-300)
    assert lo < 1.0 <= hi and len(calls) < 100
    with pytest.raises(TrihydroError, match="the tolerance 1e-15 m is below 1e-06 m"):
        limiting_kg_point(barge, 1230.0, 0.0, GM_ONLY,
                          LimitingKGOptions(heels=FAST.heels, tol=1e-15, deck_edge=None))
    model = tmp_path / "box.json"
    model.write_text(json.dumps(barge.to_payload()))
    for tol in ("1e-15", "1e-300"):
        assert main(["limiting-kg", str(model), "--displacements", "820", "--tol", tol]) == 2
        assert ("trihydro: error: --tol %g: below 1e-06 m, finer than any KG means\n"
                % float(tol)) == capsys.readouterr().err


def test_table_prints_the_notes_of_the_search_range(barge, tmp_path, capsys):
    model = tmp_path / "box.json"
    model.write_text(json.dumps(barge.to_payload()))
    crit = tmp_path / "gm.json"
    crit.write_text(json.dumps(GM_ONLY))
    out = tmp_path / "lkg.txt"
    assert main(["-q", "limiting-kg", str(model), "--displacements", "100,1230",
                 "--criteria", str(crit), "--heel", "0:30:5", "--kg-range", "0,0.5",
                 "--no-deck-edge", "-o", str(out)]) == 0
    text = out.read_text()
    assert ("note: limiting KG at 1230 t, trim 0 deg: every criterion passes up to KG = "
            "0.5 m (the top of the search range)\n") in text
    assert main(["-q", "limiting-kg", str(model), "--displacements", "1230", "--criteria",
                 str(crit), "--heel", "0:30:5", "--kg-range", "20,30", "--no-deck-edge",
                 "-o", str(out)]) == 0
    assert ("note: limiting KG at 1230 t, trim 0 deg: the criteria fail even with G at "
            "KG = 20 m (gm0)\n") in out.read_text()


def test_max_curves_bounds_the_search_whatever_the_verdicts(monkeypatch):
    """The solves budget counts max_curves a point: no sequence of verdicts (the answer
    far from the prediction, or verdicts at random, not monotone) makes more curves."""
    import random
    from types import SimpleNamespace
    from trihydro.stability import limiting_kg as lk

    class Result:
        def __init__(self, passed):
            self.id, self.passed, self.margin = "c", passed, -1.0

    class Curve:
        summary, notes = {"gm0": 1.0}, []

    class Trial:
        def __init__(self, body, displacement, trim, rules, options):
            self.cob, self.curves, self.notes = [0.0, 0.0, fake["cob"]], 0, []

        def lcg(self, kg):
            return 0.0

        def full(self, kg):
            self.curves += 1
            v = fake["full"](kg)
            return v, [Result(v)], Curve()

        def predicted(self, base, base_kg, kg):
            return kg < fake["pred"]

        def say(self, res, kg):
            pass

    monkeypatch.setattr(lk, "_Trial", Trial)
    rnd = random.Random(1)
    most = -99
    for _ in range(3000):
        lo = rnd.uniform(-5.0, 5.0)
        hi = lo + 10 ** rnd.uniform(-2.5, 2.0)
        tol = max(10 ** rnd.uniform(-6.0, -0.5), lk.MIN_TOL)
        answer, coin = rnd.uniform(lo - 1, hi + 1), random.Random(rnd.random())
        fake = {"cob": rnd.uniform(lo - 1, hi), "pred": rnd.uniform(lo - 1, hi + 1),
                "full": (lambda kg, q=answer: kg < q) if rnd.random() < 0.3
                else (lambda kg, c=coin: c.random() < 0.5)}
        row = lk.limiting_kg_point(SimpleNamespace(hulls=[]), 100.0, 0.0, GM_ONLY,
                                   LimitingKGOptions(tol=tol, kg_min=lo, kg_max=hi))
        most = max(most, row.curves - lk.max_curves(lo, hi, tol))
    # Within one curve (the round-off step) of the bound, never over it.
    assert most == -1
    assert lk.max_curves(0.0, 10.0, 1e-3) == 25 and lk.max_curves(0.0, 0.01, 1e-3) == 8


def test_max_solves_counts_the_curves_of_the_kg_search(barge, tmp_path, capsys,
                                                        monkeypatch):
    """--max-solves counted one GZ curve a point while the KG search makes about 9 (up to
    25 over 6 m to 1 mm): 182 allowed 1638 solves. The count is the search's most curves
    × heels + the upright solve a point, refused before any solve; a run at the limit
    makes no more."""
    import trihydro.stability.gz as gz
    from trihydro.stability import limiting_kg as lk
    model = tmp_path / "box.json"
    model.write_text(json.dumps(barge.to_payload()))
    crit = tmp_path / "gm.json"
    crit.write_text(json.dumps(GM_ONLY))
    solves = []
    real_gz, real_up = gz.gz_curve, lk.upright_buoyancy
    monkeypatch.setattr(gz, "gz_curve", lambda body, load, heels, **kw: (
        solves.append(len(heels)), real_gz(body, load, heels, **kw))[1])
    monkeypatch.setattr(lk, "upright_buoyancy", lambda *a, **kw: (
        solves.append(1), real_up(*a, **kw))[1])
    argv = ["limiting-kg", str(model), "--displacements", "820,1230", "--criteria",
            str(crit), "--heel", "0:30:5", "--no-deck-edge", "--format", "json"]
    bound = 2 * (25 * 7 + 1)
    assert main(argv + ["--max-solves", str(bound - 1)]) == 2
    assert capsys.readouterr().err == (
        "trihydro: error: limiting-kg: 2 displacements × 1 trims × (up to 25 GZ curves × 7 "
        "heels + 1 upright; the curves of the KG search from 0 to 6 m to --tol 0.001): "
        "352 solves on a model of 12 triangles, more than the limit of 351 (raise it with "
        "--max-solves N)\n")
    assert solves == []
    assert main(argv + ["--max-solves", str(bound)]) == 0
    curves = [r["curves"] for r in json.loads(capsys.readouterr().out)["rows"]]
    assert sum(solves) <= bound and len(solves) == sum(curves) + 2
    assert all(2 <= c <= 25 for c in curves), curves


def test_a_tolerance_not_finer_than_the_kg_range_is_refused(barge, tmp_path, capsys):
    """G15h: --tol 100 on a hull a few metres deep gave a limiting KG 0.15 m off with
    another governing criterion, without a word: not finer than the KG search range is an
    error; coarser than a hundredth of it, a note."""
    model = tmp_path / "box.json"
    model.write_text(json.dumps(barge.to_payload()))
    crit = tmp_path / "gm.json"
    crit.write_text(json.dumps(GM_ONLY))
    base = ["limiting-kg", str(model), "--displacements", "820", "--criteria", str(crit),
            "--heel", "0:30:10", "--no-deck-edge", "--kg-range", "0,6"]
    assert main(base + ["--tol", "100"]) == 2
    assert capsys.readouterr().err == (
        "trihydro: error: --tol 100: not finer than the KG search range (0 to 6 m, 6 m "
        "wide): the answer would be any KG of it; give --tol well below 6 m (default "
        "0.001)\n")
    assert main(base + ["--tol", "0.5"]) == 0
    assert ("trihydro: note: --tol 0.5 m is coarser than a hundredth of the KG search range "
            "(0 to 6 m): the limiting KG is good to 0.5 m only" in capsys.readouterr().err)
    assert main(base + ["--tol", "0.01"]) == 0
    assert "coarser" not in capsys.readouterr().err
