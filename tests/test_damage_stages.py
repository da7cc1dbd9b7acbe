"""Intermediate stages of flooding judged by the criteria files' [intermediate] tables."""
import copy

import numpy as np
import pytest

from trihydro import Body, Component, TrihydroError
from trihydro import damage
from trihydro.damage.criteria import (evaluate_stage, gz_max_between, load_damage_criteria,
                                      range_beyond_equilibrium, s_intermediate)
from trihydro.geometry.shapes import box

RHO = 1.025
MASS = RHO * 60 * 10 * 2.0
HEELS = [float(h) for h in range(0, 41, 4)]


def comp(name, role, x0, x1, y0, y1, z0=0.0, z1=6.0, **kw):
    v, f = box(x1 - x0, y1 - y0, z1 - z0, origin=(x0, 0.5 * (y0 + y1), z0))
    return Component(name, role, v, f, **kw)


BODY = Body([comp("hull", "hull", 0, 60, -5, 5),
             comp("SIDE", "compartment", 25, 35, 0, 5, permeability=1.0)])
CASE = {"name": "side", "compartments": ["SIDE"]}
G = (30.0, 0.0, 3.0)


def rules(verdict=True, **inter):
    r = copy.deepcopy(load_damage_criteria("solas90"))
    r["intermediate"]["verdict"] = verdict
    for cid, req in inter.items():
        for c in r["intermediate"]["criteria"]:
            if c["id"] == cid:
                c["required"] = req
    return r


@pytest.fixture(scope="module")
def solved():
    return damage.solve(BODY, (MASS, G), CASE, criteria=rules(), method="added-weight",
                        stages=4, heels=HEELS)


def test_each_stage_is_judged_on_its_own_curve(solved):
    r = solved
    assert len(r["stages"]) == 4
    heels = [abs(s["equilibrium"]["heel"]) for s in r["stages"]]
    assert all(a < b for a, b in zip(heels, heels[1:]))       # the list grows stage by stage
    for s in r["stages"]:
        g = s["gz"]
        h = np.array([p["heel"] for p in g["points"]])
        z = np.array([p["gz"] for p in g["points"]])
        assert np.all(np.diff(h) > 1e-9)                     # each heel once (θe too)
        crit = {c["id"]: c for c in s["criteria"]}
        assert set(crit) == {"stage_heel", "stage_range", "stage_gz_max"}
        assert crit["stage_heel"]["actual"] == g["theta_e"]
        # θe is the stage curve's own zero (refined to |GZ| <= 1e-12 L, about 1e-9 deg
        # here), the same heel as the stage's equilibrium solve.
        assert abs(g["theta_e"] - abs(s["equilibrium"]["heel"])) < 1e-7
        tv, rng = range_beyond_equilibrium(h, z, g["theta_e"])
        assert crit["stage_range"]["actual"] == rng
        assert crit["stage_gz_max"]["actual"] == gz_max_between(h, z, g["theta_e"],
                                                                g["theta_e"] + rng)[0]
        assert s["passed"] == all(c["passed"] for c in s["criteria"])
        assert 0.0 <= s["s_intermediate"] <= 1.0
    fh = [p["heel"] for p in r["gz"]["points"]]
    assert np.all(np.diff(fh) > 1e-9) and r["gz"]["theta_e"] in fh
    assert r["stages_passed"] is True and r["stages_judged"] == "verdict"
    assert r["s_factor"]["s_intermediate"] == min(s["s_intermediate"] for s in r["stages"])
    assert r["s_factor"]["s_with_stages"] == min(r["s_factor"]["s"],
                                                 r["s_factor"]["s_intermediate"])


def test_stage_vanishing_angle_is_solved_on_the_exact_curve():
    # Each stage's θv is the root of its own curve: heels 10 deg apart give what heels 5
    # deg apart give (interpolated, they differed by 0.27 deg), and its range criterion
    # ends there.
    got = []
    for step in (10, 5):
        r = damage.solve(BODY, (MASS, (30.0, 0.0, 4.5)), CASE, criteria=rules(),
                         method="added-weight", stages=3,
                         heels=[float(h) for h in range(0, 91, step)])
        got.append([s["gz"]["theta_v"] for s in r["stages"]])
        for s in r["stages"]:
            crit = {c["id"]: c for c in s["criteria"]}
            assert abs(crit["stage_range"]["actual"]
                       - (s["gz"]["theta_v"] - s["gz"]["theta_e"])) <= 1e-9
    assert all(54.0 < v < 56.5 for v in got[1])
    assert np.allclose(got[0], got[1], atol=1e-6, rtol=0)


def test_the_last_stage_is_the_lost_buoyancy_equilibrium_with_half_full_tanks():
    # The damage barge's loading has half-full wing tanks (fsm: their fluids at the
    # equilibrium's trim). The stages took them at the intact ship's trim, so the last
    # stage of the engine-room case floated 0.025 m higher and 0.145 deg less by the
    # stern than the lost-buoyancy equilibrium docs/damage.md says it is (findingsI F1).
    import os
    from conftest import ROOT
    from trihydro import load
    from trihydro.damage.cases import read_cases
    model = load(os.path.join(ROOT, "samples", "damage_barge.json"))
    cf = read_cases(os.path.join(ROOT, "samples", "damage", "barge_cases.toml"))
    loading = os.path.join(ROOT, "samples", "damage", "barge_loading.toml")
    for name in ("ER", "WB1P+HOLD1"):
        case = next(c for c in cf.cases if c.name == name)
        r = damage.solve(model, loading, case, method="added-weight", stages=3,
                         openings=cf.openings)
        lb, aw = r["equilibrium_lost_buoyancy"], r["equilibrium"]
        assert abs(aw["draft"] - lb["draft"]) <= 1e-7, name
        assert abs(aw["heel"] - lb["heel"]) <= 1e-6 and abs(aw["trim"] - lb["trim"]) <= 1e-6


def test_the_heel_limit_splits_the_stages(solved):
    heels = [abs(s["equilibrium"]["heel"]) for s in solved["stages"]]
    limit = 0.5 * (heels[1] + heels[2])
    r = damage.solve(BODY, (MASS, G), CASE, criteria=rules(stage_heel=limit),
                     method="added-weight", stages=4, heels=HEELS)
    assert [s["passed"] for s in r["stages"]] == [True, True, False, False]
    final = all(c["passed"] for c in r["criteria"])
    assert r["stages_passed"] is False and r["passed"] is False
    # The same stages, reported only: the case's verdict is the final stage's.
    r2 = damage.solve(BODY, (MASS, G), CASE, criteria=rules(False, stage_heel=limit),
                      method="added-weight", stages=4, heels=HEELS)
    assert [s["passed"] for s in r2["stages"]] == [True, True, False, False]
    assert r2["stages_passed"] is False and r2["passed"] is final
    assert r2["stages_judged"] == "reported"
    assert any("intermediate stages 3, 4 fail" in n for n in r2["notes"])


def test_lost_buoyancy_says_the_stages_were_not_run():
    r = damage.solve(BODY, (MASS, G), CASE, criteria="solas90", heels=HEELS)
    assert r["stages_passed"] is None and r["stages"] == []
    assert any("need --method added-weight" in n for n in r["notes"])


def test_s_intermediate_closed_form():
    assert s_intermediate(0.025, 3.5, 5.0) == pytest.approx(0.5 ** 0.5, rel=1e-15)
    assert s_intermediate(0.2, 30.0, 14.9) == 1.0
    assert s_intermediate(0.2, 30.0, 15.1) == 0.0
    assert s_intermediate(0.0, 30.0, 0.0) == 0.0
    # Range and GZmax stop at θf.
    inter = {"criteria": [], "s_factor": True}
    h = [0.0, 2.0, 4.0, 10.0]
    g = [0.0, 0.05, 0.1, 0.2]
    _, si = evaluate_stage(inter, {"heel": h, "gz": g, "theta_e": 0.0, "theta_f": 3.5,
                                   "gm": 1.0, "displacement": 1.0})
    # GZmax to 3.5 deg is 0.0875 m (capped at 0.05), the range 3.5 deg of 7.
    assert si == pytest.approx((3.5 / 7.0) ** 0.25, rel=1e-15)


def test_bundled_files_and_bad_tables():
    for name, verdict in (("solas90", True), ("marpol", False), ("igc", False),
                          ("icll", False)):
        r = load_damage_criteria(name)
        assert r["intermediate"]["verdict"] is verdict
        assert [c["id"] for c in r["intermediate"]["criteria"]] == [
            "stage_heel", "stage_range", "stage_gz_max"]
    with pytest.raises(TrihydroError, match=r"\[intermediate\]: unknown key \"verdit\""):
        load_damage_criteria({"criterion": [{"type": "gm", "required": 0.05}],
                              "intermediate": {"verdit": True}})
    with pytest.raises(TrihydroError, match="verdict must be true or false"):
        load_damage_criteria({"intermediate": {"verdict": 1, "criterion": [
            {"type": "gm", "required": 0.05}]}})
    with pytest.raises(TrihydroError, match=r"intermediate.criterion\]\] #1: type 'nope'"):
        load_damage_criteria({"intermediate": {"criterion": [{"type": "nope"}]}})


def test_cli_stage_table(capsys):
    import os
    from trihydro.cli.main import main
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    rc = main(["-q", "damage", os.path.join(root, "samples", "damage_barge.json"),
               "--loading", os.path.join(root, "samples", "damage", "barge_loading.toml"),
               "--cases", os.path.join(root, "samples", "damage", "barge_cases.toml"),
               "--case", "ER", "--criteria", "solas90", "--method", "added-weight",
               "--stages", "3", "--heel", "0:40:5"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "intermediate stages (added weight); judged by damage_solas90.toml" in out
    last = [ln for ln in out.splitlines() if ln.strip().startswith("ER      3")][0]
    assert "FAIL" in last and "stage_range" in last


def test_final_s_factor_stops_at_theta_f():
    from trihydro.damage.criteria import evaluate
    rules = {"criteria": [], "s_factor": {"theta_min": 25, "theta_max": 30}}
    curve = {"heel": [0.0, 5.0, 10.0, 20.0, 30.0], "gz": [0.0, 0.05, 0.1, 0.2, 0.1],
             "theta_e": 0.0, "theta_f": 8.0, "gm": 1.0, "displacement": 1.0}
    _, sf = evaluate(rules, curve)
    # SOLAS II-1 Reg. 7-2.1: GZmax 0.08 m and Range 8 deg, both to θf.
    assert sf["range"] == 8.0 and sf["gz_max"] == pytest.approx(0.08, rel=1e-15)
    assert sf["s"] == pytest.approx((0.08 / 0.12 * 8.0 / 16.0) ** 0.25, rel=1e-15)
    curve["theta_f"] = None
    _, sf = evaluate(rules, curve)
    assert sf["s"] == 1.0 and sf["range"] == 30.0


def test_stages_are_bounded(tmp_path):
    import os
    from conftest import run_cli as run
    from trihydro.limits import MAX_STAGES
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    args = ("damage", os.path.join(root, "samples", "damage_barge.json"), "--loading",
            os.path.join(root, "samples", "damage", "barge_loading.toml"), "--cases",
            os.path.join(root, "samples", "damage", "barge_cases.toml"), "--method",
            "added-weight", "--stages")
    r = run(*args, "1000000000")
    assert r.returncode == 2 and r.stderr.strip() == (
        "trihydro: error: damage: --stages 1000000000: more than %d stages (the rules ask for "
        "a few; each stage is an equilibrium)" % MAX_STAGES)
    r = run(*args, "0")
    assert r.returncode == 2 and "--stages must be at least 1 (got 0)" in r.stderr
    from trihydro.damage.stages import check_stages
    assert check_stages(MAX_STAGES) == MAX_STAGES
    for bad, msg in ((MAX_STAGES + 1, "more than %d stages" % MAX_STAGES),
                     (float("nan"), "must be a whole number of stages"),
                     (2.5, "must be a whole number of stages"), ("5", "whole number")):
        with pytest.raises(TrihydroError, match=msg):
            check_stages(bad)


def test_a_stage_that_capsizes_reports_no_drafts(monkeypatch):
    import trihydro.damage.stages as st
    real = st.solve_equilibrium
    calls = []

    class Capsized:
        heel, trim = 180.0, 12.0

    def fake(*a, **kw):
        calls.append(1)
        return Capsized() if len(calls) == 2 else real(*a, **kw)
    monkeypatch.setattr(st, "solve_equilibrium", fake)
    r = damage.solve(BODY, (MASS, G), CASE, criteria=rules(), method="added-weight",
                     stages=3, heels=HEELS)
    s = r["stages"]
    assert [x["status"] for x in s] == ["floats", "capsizes"]
    assert "equilibrium" not in s[1] and "gm" not in s[1] and s[1]["passed"] is False
    assert r["stages_passed"] is False
    assert ("added weight, stage 2 of 3: the ship capsizes (heel 180.0 deg, trim 12.0 deg): "
            "no draft or GM is reported for that stage") in r["notes"]
