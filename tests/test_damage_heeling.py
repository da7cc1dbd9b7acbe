"""SOLAS-90 passenger heeling moments computed from the rule's inputs (crowding, survival
craft, wind on the model's windage), typed moments overriding; closed forms on a box barge."""
import pytest

from trihydro import Body, Component, TrihydroError
from trihydro import damage
from trihydro.damage.cases import parse_cases
from trihydro.damage.heeling import parse_heeling
from trihydro.geometry.shapes import box

RHO = 1.025
MASS = RHO * 60 * 10 * 2.0
KG = 3.0
HEELS = [float(h) for h in range(0, 41, 5)]


def comp(name, role, x0, x1, y0, y1, z0=0.0, z1=6.0, **kw):
    v, f = box(x1 - x0, y1 - y0, z1 - z0, origin=(x0, 0.5 * (y0 + y1), z0))
    return Component(name, role, v, f, **kw)


BODY = Body([comp("hull", "hull", 0, 60, -5, 5),
             comp("C", "compartment", 25, 35, -5, 5, permeability=1.0)])
CASE = {"name": "mid", "compartments": ["C"]}
# The damaged barge floats upright at T = 2.4 m exactly (tests/test_damage.py).
T = 2.4
CRAFT = [{"name": "LB1", "mass": 5.0, "y": 6.0}, {"name": "LB2", "mass": 5.0, "y": 6.0},
         {"name": "LB3", "mass": 8.0, "y": -6.5}]


def solve(heeling, criteria="solas90"):
    return damage.solve(BODY, (MASS, (30.0, 0.0, KG)), CASE, criteria=criteria,
                        heels=HEELS, heeling=heeling)


def test_the_three_moments_closed_form():
    r = solve({"passengers": 200, "survival_craft": CRAFT})
    hm = r["heeling"]
    assert abs(r["equilibrium"]["draft"] - T) <= 1e-12
    # Crowding: (0.075 Np)(0.45 B), B = 10 m, the hulls' breadth.
    assert hm["passenger"]["moment"] == pytest.approx(0.075 * 200 * 0.45 * 10, rel=1e-15)
    assert hm["passenger"]["breadth"] == 10.0
    # Survival craft: upright, the worse side (starboard 8 t at 6.5 m against port 2 x 5 t
    # at 6 m).
    assert hm["survival_craft"]["moment"] == pytest.approx(max(8 * 6.5, 10 * 6.0), rel=1e-15)
    assert hm["survival_craft"]["side"] == "port"
    # Wind: 120 N/m² on A = 60 x (6 - T), Z = (6 - T)/2 + T/2 = 3 m, over 9806.
    A, Z = 60 * (6 - T), 3.0
    assert hm["wind"]["area"] == pytest.approx(A, rel=1e-12)
    assert hm["wind"]["lever"] == pytest.approx(Z, rel=1e-12)
    assert hm["wind"]["moment"] == pytest.approx(120 * A * Z / 9806, rel=1e-12)
    # M_heel the greatest: crowding 67.5 > survival craft 60 > wind 7.9 t·m.
    assert hm["governing"] == "passenger" and hm["moment"] == hm["passenger"]["moment"]
    assert hm["typed"] == []
    c = [c for c in r["criteria"] if c["id"] == "gz_heeling"][0]
    disp = r["gz"]["displacement"]
    assert c["required"] == pytest.approx(hm["moment"] / disp + 0.04, rel=1e-15)
    assert c["details"]["heeling_moment"] == hm["moment"]
    # s_mom = (GZmax - 0.04) Δ / M_heel, at most 1.
    sf = r["s_factor"]
    assert sf["s_mom"] == min(1.0, (sf["gz_max"] - 0.04) * r["intact"]["displacement"]
                              / hm["moment"])


def test_decks_fill_the_largest_levers_first():
    spec = {"passengers": 500, "deck": [{"name": "A", "area": 50.0, "y": 2.0},
                                        {"name": "B", "area": 100.0, "y": 4.5}]}
    hm = solve(spec)["heeling"]
    # 400 persons on B (4/m² x 100 m²) at 4.5 m, the other 100 on A at 2 m.
    assert hm["passenger"]["moment"] == pytest.approx(0.075 * (400 * 4.5 + 100 * 2.0),
                                                      rel=1e-15)
    assert [d["persons"] for d in hm["passenger"]["decks"]] == [400.0, 100.0]


def test_typed_moments_override_and_are_listed():
    r = solve({"passengers": 200, "wind_moment": 1.0, "passenger_moment": 900.0})
    hm = r["heeling"]
    assert hm["passenger"]["moment"] == 900.0 and hm["passenger"]["typed"] is True
    assert hm["wind"]["moment"] == 1.0 and hm["typed"] == ["passenger", "wind"]
    assert hm["governing"] == "passenger" and hm["moment"] == 900.0
    c = [c for c in r["criteria"] if c["id"] == "gz_heeling"][0]
    assert c["details"]["heeling_moment_from"] == "passenger (typed in)"
    # A criteria file's own "moment" replaces M_heel altogether.
    import copy
    from trihydro.damage.criteria import load_damage_criteria
    rules = copy.deepcopy(load_damage_criteria("solas90"))
    for e in rules["criteria"]:
        if e["id"] == "gz_heeling":
            e["moment"] = 50.0
    r2 = solve({"passengers": 200}, rules)
    c = [c for c in r2["criteria"] if c["id"] == "gz_heeling"][0]
    assert c["required"] == pytest.approx(50.0 / r2["gz"]["displacement"] + 0.04, rel=1e-15)
    assert c["details"]["heeling_moment_from"] == "typed in the criteria file"


def test_given_wind_area_and_no_inputs():
    hm = solve({"wind_area": 100.0, "wind_lever": 4.0})["heeling"]
    assert hm["wind"]["moment"] == 120 * 100.0 * 4.0 / 9806
    assert hm["passenger"] is None and hm["survival_craft"] is None
    r = solve(None)
    assert "heeling" not in r
    c = [c for c in r["criteria"] if c["id"] == "gz_heeling"][0]
    assert c["required"] == pytest.approx(0.04, abs=0) and "M_heel = 0" in c["notes"][0]


def test_heeling_table_in_a_cases_file_and_bad_input():
    cf = parse_cases({"case": [CASE], "heeling": {"passengers": 10, "survival_craft": [
        {"mass": 3.0, "y": -5.0}]}})
    assert cf.heeling["passengers"] == 10 and cf.heeling["survival_craft"][0]["y"] == -5.0
    assert parse_heeling(cf.heeling) == cf.heeling          # idempotent
    with pytest.raises(TrihydroError, match=r'\[heeling\]: unknown key "pasengers"'):
        parse_cases({"case": [CASE], "heeling": {"pasengers": 10}}, "c.toml")
    with pytest.raises(TrihydroError, match=r"survival_craft\]\] #1: missing key \"y\""):
        parse_heeling({"survival_craft": [{"mass": 3.0}]})
    with pytest.raises(TrihydroError, match="passengers must be a whole number"):
        parse_heeling({"passengers": 1.5})
    with pytest.raises(TrihydroError, match="give both wind_area"):
        parse_heeling({"wind_area": 10.0})


def test_survival_craft_on_the_side_the_ship_heels_to():
    body = Body([comp("hull", "hull", 0, 60, -5, 5),
                 comp("P", "compartment", 25, 35, 0, 5, permeability=1.0)])
    r = damage.solve(body, (MASS, (30.0, 0.0, KG)), {"name": "p", "compartments": ["P"]},
                     criteria="solas90", heels=HEELS, heeling={"survival_craft": CRAFT})
    assert r["equilibrium"]["heel"] < -1.0                      # port down
    hm = r["heeling"]["survival_craft"]
    assert hm["side"] == "port" and hm["moment"] == 5.0 * 6.0 + 5.0 * 6.0
    assert hm["craft"] == ["LB1", "LB2"]


def test_cli_cases_file_heeling(capsys, tmp_path):
    import json
    from trihydro.cli.main import main
    model = tmp_path / "barge.json"
    model.write_text(json.dumps(BODY.to_payload()))
    cases = tmp_path / "cases.toml"
    cases.write_text('[[case]]\nname = "mid"\ncompartments = ["C"]\n'
                     '[heeling]\npassengers = 200\n')
    assert main(["-q", "damage", str(model), "--cases", str(cases), "--mass", repr(MASS),
                 "--cog", "30,0,3", "--criteria", "solas90", "--heel", "0:40:5",
                 "--format", "json"]) == 0
    c = json.loads(capsys.readouterr().out)["cases"][0]
    assert c["heeling"]["passenger"]["moment"] == pytest.approx(0.075 * 200 * 4.5, rel=1e-15)
    assert c["heeling"]["governing"] == "passenger"
