"""Damage stability: closed forms on box barges, independent checks, cases, bad input."""
import json
import math
import os

import numpy as np
import pytest

from trihydro import Body, Component, TrihydroError
from trihydro import damage
from trihydro.damage.cases import connected_sets, generate, parse_cases
from trihydro.damage.criteria import range_beyond_equilibrium, s_factor
from trihydro.geometry.plane import Plane
from trihydro.geometry.shapes import box
from trihydro.loading.resolve import parse_loading

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RHO = 1.025


def comp(name, role, x0, x1, y0, y1, z0=0.0, z1=6.0, **kw):
    v, f = box(x1 - x0, y1 - y0, z1 - z0, origin=(x0, 0.5 * (y0 + y1), z0))
    return Component(name, role, v, f, **kw)


def barge(*spaces):
    return Body([comp("hull", "hull", 0, 60, -5, 5)] + list(spaces))


MASS = RHO * 60 * 10 * 2.0          # floats at T = 2 m intact
KG = 3.0


def test_full_compartment_closed_form():
    body = barge(comp("C", "compartment", 25, 35, -5, 5, permeability=1.0))
    r = damage.solve(body, (MASS, (30.0, 0.0, KG)), {"name": "mid", "compartments": ["C"]})
    eq = r["equilibrium"]
    assert r["status"] == "floats"
    assert abs(eq["draft"] - 2.4) <= 1e-12
    assert abs(eq["heel"]) <= 1e-9 and abs(eq["trim"]) <= 1e-9
    KB, BM = 1.2, (50 * 10 ** 3 / 12) / 1200
    assert abs(r["gm"] - (KB + BM - KG)) <= 1e-9
    assert abs(r["flooded_volume"] - 10 * 10 * 2.4) <= 1e-9
    assert abs(eq["draft_ap"] - 2.4) <= 1e-12 and abs(eq["draft_fp"] - 2.4) <= 1e-12
    # The intact condition floats at 2 m.
    assert abs(r["intact"]["draft"] - 2.0) <= 1e-12


def test_permeability_closed_form():
    mu = 0.6
    body = barge(comp("C", "compartment", 25, 35, -5, 5))
    case = {"name": "mid", "compartments": ["C"], "permeability": {"C": mu}}
    r = damage.solve(body, (MASS, (30.0, 0.0, KG)), case)
    awp = 600 - mu * 100
    T = 1200 / awp
    it = (60 * 10 ** 3 - mu * 10 * 10 ** 3) / 12
    assert abs(r["equilibrium"]["draft"] - T) <= 1e-12
    assert abs(r["gm"] - (T / 2 + it / 1200 - KG)) <= 1e-9
    assert abs(r["flooded_volume"] - mu * 100 * T) <= 1e-9
    assert r["flooded"][0]["permeability"] == mu


def _independent_wet(vertices, faces, plane):
    """Volume and centre under a plane by trimesh's slice_plane(cap=True)."""
    import trimesh
    m = trimesh.Trimesh(vertices, faces, process=False)
    w = m.slice_plane(plane.point, -plane.normal, cap=True)
    return float(w.volume), np.asarray(w.center_mass, float)


def test_off_centre_equilibrium_checked_independently():
    c = comp("C", "compartment", 8, 22, 0, 5, permeability=0.85)
    body = barge(c)
    G = np.array([30.0, 0.0, KG])
    r = damage.solve(body, (MASS, G), {"name": "fwd-port", "compartments": ["C"]})
    eq = r["equilibrium"]
    assert eq["heel"] < -0.5 and abs(eq["trim"]) > 0.1       # heels to port, trims by stern
    pl = Plane(eq["waterplane"]["point"], eq["waterplane"]["normal"])
    hull = body.hulls[0]
    vh, bh = _independent_wet(hull.vertices, hull.faces, pl)
    vc, bc = _independent_wet(c.vertices, c.faces, pl)
    V = vh - 0.85 * vc
    B = (vh * bh - 0.85 * vc * bc) / V
    assert abs(RHO * V - MASS) / MASS <= 1e-9
    lever = np.linalg.norm(np.cross(B - G, pl.normal))
    assert lever <= 1e-9 * 60
    assert abs(r["flooded_volume"] - 0.85 * vc) <= 1e-9 * vc


def test_added_weight_same_righting_moment():
    body = barge(comp("C", "compartment", 8, 22, 0, 5, permeability=0.9))
    r = damage.solve(body, (MASS, (30.0, 0.0, KG)), {"name": "c", "compartments": ["C"]},
                     method="added-weight", stages=4, heels=[0, 5, 10, 20, 30, 45])
    scale = MASS * 60
    hull = body.hulls[0]
    c = body.component("C")
    side = -1.0 if r["gz"]["side"] == "port" else 1.0
    for p in r["gz"]["points"]:
        # Added weight, independently: the intact hull at the point's plane, and the
        # floodwater (0.9 × the compartment's wet part) as a weight at its centre.
        pl = Plane(p["waterplane"]["point"], p["waterplane"]["normal"])
        vh, bh = _independent_wet(hull.vertices, hull.faces, pl)
        vc, bc = _independent_wet(c.vertices, c.faces, pl)
        mf = RHO * 0.9 * vc
        G = (MASS * np.array([30.0, 0.0, KG]) + mf * bc) / (MASS + mf)
        assert abs(RHO * vh - (MASS + mf)) <= 1e-9 * MASS      # floats there too
        rm_aw = side * RHO * vh * float((G - bh) @ pl.frame()[1])
        assert abs(rm_aw - p["rm"]) <= 1e-9 * scale
        assert abs(p["rm_aw"] - rm_aw) <= 1e-9 * scale
        # Different GZ: the added-weight ship displaces the floodwater too.
        assert abs(p["displacement_aw"] - RHO * vh) <= 1e-9 * MASS
        assert abs(p["gz_aw"] - rm_aw / (RHO * vh)) <= 1e-9 * 60
    # The last stage (floodwater level with the sea) floats at the lost-buoyancy plane.
    st = r["stages"]
    assert [s["stage"] for s in st] == [1, 2, 3, 4]
    lb = r["equilibrium_lost_buoyancy"]
    aw = st[-1]["equilibrium"]
    assert abs(aw["draft"] - lb["draft"]) <= 1e-7
    assert abs(aw["heel"] - lb["heel"]) <= 1e-6 and abs(aw["trim"] - lb["trim"]) <= 1e-6
    assert abs(st[-1]["floodwater_mass"] - r["floodwater_mass"]) <= 1e-9 * MASS
    # Stages go down monotonically.
    drafts = [s["equilibrium"]["draft"] for s in st]
    assert all(a < b for a, b in zip(drafts, drafts[1:]))
    assert r["equilibrium"] is aw and "added weight" in r["methods"]["equilibrium"]


def test_weighted_solid_equals_weighted_parts():
    """Two implementations of lost buoyancy agree: one merged solid with a weight per
    part, and the intact body with the compartments as weighted parts."""
    from trihydro.damage.model import DamagedBody
    from trihydro.hydro.body import Solid
    from trihydro.hydro.kernel import hydrostatics, wet_state
    a = comp("A", "compartment", 8, 22, 0, 5)
    b = comp("B", "compartment", 30, 40, -5, 5, z1=3.0)
    body = barge(a, b)
    merged = Solid([body.hulls[0], a, b], weights=[1.0, -0.7, -0.95], origin=body.origin)
    comp_body = DamagedBody(body, [(a, 0.7), (b, 0.95)])
    assert abs(merged.volume() - comp_body.volume()) <= 1e-9
    assert abs(comp_body.volume() - (3600 - 0.7 * 14 * 5 * 6 - 0.95 * 100 * 3)) <= 1e-9
    for heel, trim, draft in ((0, 0, 2.0), (12, 1.5, 2.7), (-25, -3, 3.4), (170, 0, 3.0)):
        pl = Plane.from_draft(draft, heel, trim, 30.0)
        s1, s2 = wet_state(merged, pl, check=False), wet_state(comp_body, pl, check=False)
        assert abs(s1.volume - s2.volume) <= 1e-9 * 3600
        assert np.allclose(s1.cob, s2.cob, atol=1e-9) and np.allclose(s1.cof, s2.cof, atol=1e-9)
        assert abs(s1.it - s2.it) <= 1e-7 and abs(s1.il - s2.il) <= 1e-6
    h = hydrostatics(comp_body, draft=2.0)
    assert abs(h.waterplane_area - (600 - 0.7 * 70 - 0.95 * 100)) <= 1e-9
    # The waterline is the hull's: one loop, its polygon area the hull's 600 m².
    assert len(h.loops()) == 1 and abs(h.polygon["area"] - 600.0) <= 1e-9
    assert abs(h.lwl - 60.0) <= 1e-12 and abs(h.bwl - 10.0) <= 1e-12


def test_last_stage_has_the_lost_buoyancy_stiffness():
    """Full-breadth compartment amidships: at the last added-weight stage Δ_AW·GM_AW (the
    floodwater's free surface subtracted) equals Δ·GM by lost buoyancy, exactly; each
    stage's GZ vanishes at its own equilibrium."""
    body = barge(comp("C", "compartment", 25, 35, -5, 5, permeability=1.0))
    r = damage.solve(body, (MASS, (30.0, 0.0, KG)), {"name": "mid", "compartments": ["C"]},
                     method="added-weight", stages=3, heels=[0, 5, 10, 20], stage_gz=True)
    last = r["stages"][-1]
    assert abs(last["displacement"] - RHO * 600 * 2.4) <= 1e-9 * MASS
    assert abs(last["gm"] * last["displacement"] - r["gm_lost_buoyancy"] * MASS) <= 1e-9 * MASS
    # By hand: KB 1.2, BM 3.4722, KG 2.7, free surface 1.025·(10·10³/12)/1476.
    fs = RHO * (10 * 10 ** 3 / 12) / (RHO * 1440)
    assert abs(last["gm"] - (1.2 + (60 * 10 ** 3 / 12) / 1440 - 2.7 - fs)) <= 1e-9
    for st in r["stages"]:
        g = st["gz"]
        assert g["theta_e"] == 0.0 and abs(g["points"][0]["gz"]) <= 1e-9
        assert g["points"][1]["gz"] > 0
    with pytest.raises(TrihydroError):
        damage.solve(body, (MASS, (30.0, 0.0, KG)), {"name": "m", "compartments": ["C"]},
                     stages=0)


def test_damaged_tank_loses_liquid_and_takes_sea_water():
    tank = comp("FO", "tank", 10, 20, -5, 5, z1=4.0, density=0.9, permeability=1.0)
    body = barge(tank)
    cond = parse_loading({"lightship": {"mass": 1000.0, "cog": [30.0, 0.0, 3.0]},
                          "tanks": {"FO": {"fill": 0.5}}}, source="t.toml")
    r = damage.solve(body, cond, {"name": "FO", "compartments": ["FO"]})
    fo_mass = 0.9 * 0.5 * 10 * 10 * 4.0
    assert r["lost_liquids"][0]["tank"] == "FO"
    assert abs(r["lost_liquids"][0]["mass"] - fo_mass) <= 1e-9
    intact = r["intact"]["mass"]
    assert abs(intact - (1000.0 + fo_mass)) <= 1e-9
    assert abs(r["mass"] - 1000.0) <= 1e-9
    pl = Plane(r["equilibrium"]["waterplane"]["point"], r["equilibrium"]["waterplane"]["normal"])
    vt, _ = _independent_wet(tank.vertices, tank.faces, pl)
    assert abs(r["flooded"][0]["wet_volume"] - vt) <= 1e-9 * vt
    vh, _ = _independent_wet(body.hulls[0].vertices, body.hulls[0].faces, pl)
    assert abs(RHO * (vh - vt) - 1000.0) <= 1e-9 * 1000.0
    assert any("IBC 2.7.3" in n for n in r["notes"])


def test_liquid_space_takes_the_worse():
    body = barge(comp("V", "compartment", 25, 35, -5, 5, space="liquid"))
    r = damage.solve(body, (MASS, (30.0, 0.0, KG)), {"name": "v", "compartments": ["V"]},
                     criteria="marpol")
    assert r["flooded"][0]["permeability"] == 0.95       # worse than 0 (not flooded)
    assert any("worse" in n for n in r["notes"])


def test_space_table_and_cargo_state():
    body = barge(comp("H", "compartment", 25, 35, -5, 5, space="dry cargo"))
    for cargo, mu in (("full", 0.70), ("partial", 0.80), ("empty", 0.95)):
        r = damage.solve(body, (MASS, (30.0, 0.0, KG)),
                         {"name": "h", "compartments": ["H"], "cargo": cargo}, heels=[0, 10])
        assert r["flooded"][0]["permeability"] == mu


def test_sinks_is_a_result():
    body = barge(comp("C", "compartment", 5, 55, -5, 5, permeability=1.0))
    heavy = RHO * 60 * 10 * 5.0
    r = damage.solve(body, (heavy, (30.0, 0.0, 2.0)), {"name": "big", "compartments": ["C"]})
    assert r["status"] == "sinks" and r["passed"] is False
    assert abs(r["shortfall"] - (heavy - RHO * 10 * 10 * 6)) <= 1e-6


def test_criteria_and_s_factor():
    body = barge(comp("C", "compartment", 8, 22, 0, 5, permeability=0.95))
    r = damage.solve(body, (MASS, (30.0, 0.0, KG)), {"name": "c", "compartments": ["C"]},
                     criteria="marpol", openings=[("vent", (15.0, 4.5, 6.5))])
    ids = [c["id"] for c in r["criteria"]]
    assert ids == ["heel", "openings", "range", "gz_max", "area"]
    assert r["passed"] is all(c["passed"] for c in r["criteria"])
    assert 0 < r["s_factor"]["s"] <= 1
    o = r["openings"][0]
    assert o["name"] == "vent" and o["submerged"] is False and o["immersion_angle"] > 0
    # The range ends at the vent's immersion.
    rng = next(c for c in r["criteria"] if c["id"] == "range")
    assert abs(rng["details"]["to"] - o["immersion_angle"]) <= 1e-9


def test_angles_are_solved_on_the_exact_curve():
    # θv and the openings' immersion angles are roots of the curve itself, as the intact
    # θf is: heels 10 deg apart give what heels 1 deg apart give (interpolated between
    # the heels, θv was 1.2 deg short at 10 deg and 0.005 deg at 1 deg).
    body = barge(comp("C", "compartment", 8, 22, 0, 5, permeability=0.95))
    vent = (15.0, 4.5, 6.5)
    got = []
    for step in (10, 1):
        r = damage.solve(body, (MASS, (30.0, 0.0, 4.5)), {"name": "c", "compartments": ["C"]},
                         openings=[("vent", vent)], heels=[float(h) for h in range(0, 91, step)],
                         criteria="marpol")
        g = r["gz"]
        rng = next(c for c in r["criteria"] if c["id"] == "range")
        got.append((g["theta_v"], g["range"], r["openings"][0]["immersion_angle"],
                    rng["details"]["to"]))
        assert abs(g["range"] - (g["theta_v"] - g["theta_e"])) <= 1e-12
    (tv10, rng10, a10, to10), (tv1, rng1, a1, to1) = got
    assert 46.0 < tv1 < 46.4 and abs(tv10 - tv1) <= 1e-6 and abs(rng10 - rng1) <= 1e-6
    assert 38.3 < a1 < 38.6 and abs(a10 - a1) <= 1e-6
    assert to10 == a10 and to1 == a1                  # the range ends at the vent
    # At the vent's angle, the vent is on the waterplane of the damaged ship's curve.
    r = damage.solve(body, (MASS, (30.0, 0.0, 4.5)), {"name": "c", "compartments": ["C"]},
                     openings=[("vent", vent)], heels=[0.0, 30.0, a1])
    p = next(q for q in r["gz"]["points"] if q["heel"] == a1)
    h = Plane(p["waterplane"]["point"], p["waterplane"]["normal"]).heights(vent)
    assert abs(float(h)) <= 1e-9


def test_range_and_s_factor_primitives():
    h = [0, 10, 20, 30, 40]
    g = [-0.1, 0.1, 0.2, 0.1, -0.1]
    tv, rng = range_beyond_equilibrium(h, g, 5.0)
    assert abs(tv - 35.0) <= 1e-12 and abs(rng - 30.0) <= 1e-12
    assert s_factor(0.2, 20, 0, 25, 30) == 1.0
    assert abs(s_factor(0.06, 8, 27.5, 25, 30) - math.sqrt(0.5) * 0.25 ** 0.25) <= 1e-12
    assert s_factor(0.2, 20, 31, 25, 30) == 0.0


def test_open_to_sea_is_flooded():
    c = comp("SC", "compartment", 40, 45, -5, 5, z1=1.0, permeability=1.0,
             extra={"open_to_sea": True})
    body = barge(comp("C", "compartment", 25, 35, -5, 5, permeability=1.0), c)
    r = damage.solve(body, (MASS, (30.0, 0.0, KG)), {"name": "mid", "compartments": ["C"]},
                     heels=[0, 10])
    assert r["flooded_spaces"] == ["C", "SC"]
    assert any("open to the sea" in n for n in r["notes"])


# ---------------------------------------------------------------------------------------
# Bad input

def test_unknown_compartment_lists_known():
    body = barge(comp("C1", "compartment", 25, 35, -5, 5), comp("C2", "compartment", 35, 45, -5, 5))
    with pytest.raises(TrihydroError, match=r'unknown compartment\(s\) "X".*"C1", "C2"'):
        damage.solve(body, (MASS, (30, 0, KG)), {"name": "x", "compartments": ["X"]})


def test_permeability_of_a_space_the_case_does_not_flood_is_an_error():
    """An override that would do nothing is a typo in compartments (F15); one of a space
    its cross-flooding group floods is kept."""
    body = barge(comp("C1", "compartment", 25, 35, -5, 5),
                 comp("C2", "compartment", 35, 45, -5, 5))
    with pytest.raises(TrihydroError) as e:
        damage.solve(body, (MASS, (30, 0, KG)), {"name": "a", "compartments": ["C1"],
                                                 "permeability": {"C2": 0.5}})
    assert str(e.value) == ('case: case "a": permeability of "C2": the case does not flood it '
                            '(its compartments: "C1")')
    r = damage.solve(body, (MASS, (30, 0, KG)), {"name": "x", "compartments": ["C1"],
                                                 "permeability": {"C2": 0.5},
                                                 "cross_flooding": [["C1", "C2"]]},
                     heels=[0, 10])
    assert r["flooded_spaces"] == ["C1", "C2"]


def test_overlapping_compartments_named():
    body = barge(comp("A", "compartment", 20, 32, -5, 5), comp("B", "compartment", 30, 40, -5, 5))
    with pytest.raises(TrihydroError, match=r'compartments overlap: "A" and "B"'):
        damage.solve(body, (MASS, (30, 0, KG)), {"name": "a", "compartments": ["A"]})


def test_crossing_compartments_named():
    # A plus sign: no vertex of either inside the other.
    body = barge(comp("A", "compartment", 10, 50, -1, 1, z0=1, z1=2),
                 comp("B", "compartment", 29, 31, -4, 4, z0=0.5, z1=2.5))
    with pytest.raises(TrihydroError, match=r'"A" and "B"'):
        damage.check_compartments(body)


def test_touching_compartments_are_fine_and_adjacent():
    body = barge(comp("A", "compartment", 20, 30, -5, 5), comp("B", "compartment", 30, 40, -5, 0),
                 comp("C", "compartment", 40, 50, 0, 5))
    assert damage.check_compartments(body) == []
    adj = damage.adjacency(body)
    assert adj == {"A": {"B"}, "B": {"A"}, "C": set()}      # B and C touch along a line only


def test_open_compartment_named():
    v, f = box(10, 10, 6, origin=(25, 0, 0))
    body = barge(Component("OPEN", "compartment", v, f[:-2]))
    with pytest.raises(TrihydroError, match=r'compartment\(s\) "OPEN" are not closed'):
        damage.solve(body, (MASS, (30, 0, KG)), {"name": "o", "compartments": ["OPEN"]})


@pytest.mark.parametrize("mu", [0.0, -0.1, 1.2, "x"])
def test_permeability_out_of_range(mu):
    body = barge(comp("C", "compartment", 25, 35, -5, 5))
    with pytest.raises(TrihydroError, match="permeability"):
        damage.solve(body, (MASS, (30, 0, KG)),
                     {"name": "c", "compartments": ["C"], "permeability": {"C": mu}})


def test_component_permeability_out_of_range():
    body = barge(comp("C", "compartment", 25, 35, -5, 5, permeability=1.5))
    with pytest.raises(TrihydroError, match=r"permeability 1.5 must be in \(0, 1\]"):
        damage.solve(body, (MASS, (30, 0, KG)), {"name": "c", "compartments": ["C"]})


def test_cases_file_errors():
    with pytest.raises(TrihydroError, match="no \\[\\[case\\]\\]"):
        parse_cases({}, "c.toml")
    with pytest.raises(TrihydroError, match='unknown key "compartment"'):
        parse_cases({"case": [{"name": "a", "compartment": ["X"]}]}, "c.toml")
    with pytest.raises(TrihydroError, match='two cases are named "a"'):
        parse_cases({"case": [{"name": "a", "compartments": ["X"]},
                              {"name": "a", "compartments": ["Y"]}]}, "c.toml")


# ---------------------------------------------------------------------------------------
# The case generator

def grid_barge():
    """3 × 2 compartments: columns i = 0..2 along x, rows port/starboard."""
    spaces = []
    for i in range(3):
        for j, (y0, y1, s) in enumerate(((0, 5, "P"), (-5, 0, "S"))):
            spaces.append(comp("C%d%s" % (i + 1, s), "compartment", 15 + 10 * i, 25 + 10 * i,
                               y0, y1))
    return barge(*spaces)


def test_generator_lists_exactly_the_adjacent_sets():
    body = grid_barge()
    names = ["C%d%s" % (i + 1, s) for i in range(3) for s in "PS"]
    # Independent: the grid's own neighbours (same side, next column; same column, other side).
    nb = {n: set() for n in names}
    for i in range(3):
        for s in "PS":
            a = "C%d%s" % (i + 1, s)
            if i < 2:
                nb[a].add("C%d%s" % (i + 2, s))
                nb["C%d%s" % (i + 2, s)].add(a)
            nb[a].add("C%d%s" % (i + 1, "S" if s == "P" else "P"))
    assert damage.adjacency(body) == nb
    import itertools
    for n in (1, 2, 3):
        expect = set()
        for k in range(1, n + 1):
            for sub in itertools.combinations(names, k):
                # connected in the grid graph
                seen, todo = {sub[0]}, [sub[0]]
                while todo:
                    x = todo.pop()
                    for y in nb[x]:
                        if y in sub and y not in seen:
                            seen.add(y)
                            todo.append(y)
                if len(seen) == k:
                    expect.add(frozenset(sub))
        got = [frozenset(c.compartments) for c in generate(body, adjacent=n)]
        assert len(got) == len(set(got))
        assert set(got) == expect
    assert len(generate(body, adjacent=2)) == 6 + 7
    port = generate(body, adjacent=2, side="port")
    assert all(all(x.endswith("P") for x in c.compartments) for c in port)
    assert len(port) == 3 + 2


def test_generator_extent_box():
    body = grid_barge()
    cases = generate(body, extent=(12.0, 3.0, 6.0), side="port")
    sets = [tuple(c.compartments) for c in cases]
    # A 12 m box reaches one or two neighbouring columns on the port side, never starboard.
    assert ("C1P",) in sets and ("C1P", "C2P") in sets and ("C2P", "C3P") in sets
    assert all(all(x.endswith("P") for x in s) for s in sets)


def test_connected_sets_small_graph():
    adj = {"a": {"b"}, "b": {"a", "c"}, "c": {"b"}}
    assert connected_sets(adj, 2) == [("a",), ("b",), ("c",), ("a", "b"), ("b", "c")]


# ---------------------------------------------------------------------------------------
# CLI, sample and the pure function

SAMPLE = os.path.join(ROOT, "samples", "damage_barge.json")
CASES = os.path.join(ROOT, "samples", "damage", "barge_cases.toml")
LOADING = os.path.join(ROOT, "samples", "damage", "barge_loading.toml")


def test_cli_damage_json(capsys):
    from trihydro.cli.main import main
    rc = main(["-q", "damage", SAMPLE, "--loading", LOADING, "--cases", CASES,
               "--criteria", "marpol", "--case", "WB1P", "--case", "FPK", "--format", "json"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) >= {"intact", "cases"}
    assert [c["name"] for c in d["cases"]] == ["WB1P", "FPK"]
    for c in d["cases"]:
        for k in ("name", "compartments", "method", "flooded_volume", "equilibrium", "gm",
                  "gz", "criteria", "passed", "openings", "notes"):
            assert k in c
        for k in ("draft", "heel", "trim", "waterplane", "draft_ap", "draft_fp"):
            assert k in c["equilibrium"]
        assert c["gz"]["points"][0]["heel"] == 0.0
    # The breached ballast tank's water is lost.
    wb = d["cases"][0]
    assert wb["lost_liquids"][0]["tank"] == "WB1P"


def test_cli_damage_table_plot_and_errors(capsys, tmp_path):
    from trihydro.cli.main import main
    png = tmp_path / "damage.png"
    rc = main(["-q", "damage", SAMPLE, "--loading", LOADING, "--cases", CASES,
               "--case", "HOLD2 partial", "--heel", "0:40:10", "--plot", str(png)])
    out = capsys.readouterr().out
    assert rc == 0 and "HOLD2 partial" in out and "floats" in out
    assert png.stat().st_size > 10000
    rc = main(["damage", SAMPLE, "--cases", CASES, "--criteria", "nope"])
    assert rc == 2 and "use one of ibc, icll" in capsys.readouterr().err
    rc = main(["damage", SAMPLE, "--loading", LOADING, "--cases", CASES, "--case", "nope"])
    assert rc == 2
    assert "no case named nope" in capsys.readouterr().err


def test_cli_damage_cases(capsys, tmp_path):
    from trihydro.cli.main import main
    out = tmp_path / "gen.toml"
    assert main(["-q", "damage-cases", SAMPLE, "--adjacent", "2", "-o", str(out)]) == 0
    cf = damage.read_cases(str(out))
    sets = {tuple(c.compartments) for c in cf.cases}
    assert ("ER", "HOLD1") in sets and ("HOLD1", "WB1P") in sets
    assert ("ER", "HOLD2") not in sets
    assert main(["damage-cases", SAMPLE, "--adjacent", "1", "--format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [c["name"] for c in d["cases"]] == ["ER", "HOLD1", "WB1P", "WB1S", "HOLD2", "FPK"]


def test_evaluate_case_is_pure():
    body = barge(comp("C", "compartment", 8, 22, 0, 5, permeability=0.85))
    pay = body.to_payload()
    case = {"name": "c", "compartments": ["C"]}
    with pytest.raises(TrihydroError, match="no loading"):
        damage.evaluate_case(pay, None, case, {"heels": [0, 10, 20]})
    pay["meta"] = {"trihydro.lightship.mass": MASS, "trihydro.lightship.cog": "30,0,3"}
    a = damage.evaluate_case(json.loads(json.dumps(pay)), None, case, {"heels": [0, 10, 20]})
    b = damage.to_json(damage.solve(body, (MASS, (30, 0, 3)), case, heels=[0, 10, 20]))
    json.dumps(a)
    assert a["equilibrium"]["draft"] == b["equilibrium"]["draft"]
    assert [p["gz"] for p in a["gz"]["points"]] == [p["gz"] for p in b["gz"]["points"]]


def test_a_damage_matrix_through_the_batch_runner(capsys):
    from trihydro.batch import expand_jobs, run
    from trihydro.cli.main import main
    cases = expand_jobs({"defaults": {"command": "damage", "model": SAMPLE, "loading": LOADING,
                                      "cases": CASES, "criteria": "marpol", "heel": "0:40:10"},
                         "sweep": {"case": ["WB1P", "FPK"]}})
    recs = run(cases, workers=1)
    assert [r["ok"] for r in recs] == [True, True]
    for rec, name in zip(recs, ("WB1P", "FPK")):
        assert [c["name"] for c in rec["result"]["cases"]] == [name]
        assert main(["-q", "damage", SAMPLE, "--loading", LOADING, "--cases", CASES,
                     "--criteria", "marpol", "--heel", "0:40:10", "--case", name,
                     "--format", "json"]) == 0
        assert rec["result"] == json.loads(capsys.readouterr().out)   # the same bits


BASE = {"name": "a", "compartments": ["WB1P"]}


@pytest.mark.parametrize("extra, message", [
    ({"defaults": 5}, "c.toml: [defaults] must be a table, not a number"),
    ({"opening": 5}, "c.toml: opening must be [[opening]] tables, not a number"),
    ({"cross_flooding": 5},
     "c.toml: cross_flooding must be [[cross_flooding]] tables, not a number"),
    ({"cross_flooding": [{"compartments": "WB1S"}]},
     'c.toml: [[cross_flooding]] #1: "compartments" must be a non-empty list of compartment '
     'names, not a string (write ["WB1S"])'),
    ({"cross_flooding": [{"compartments": ["WB1S", "WB1P"], "x": 1}]},
     'c.toml: [[cross_flooding]] #1: unknown key "x" (known: compartments)'),
    ({"case": [dict(BASE, cross_flooding=7)]},
     'c.toml: [[case]] #1 ("a"): "cross_flooding" must be a list of groups of compartment '
     'names, e.g. [["WB1P", "WB1S"]], not a number'),
    ({"case": [dict(BASE, cross_flooding="WB1S")]}, 'e.g. [["WB1P", "WB1S"]], not a string'),
    ({"case": [dict(BASE, cross_flooding=["WB1P", "WB1S"])]},
     '"cross_flooding" must be a list of groups: write one group as [["WB1P", "WB1S"]] '
     "(a flat list of names is ambiguous)"),
    ({"case": [dict(BASE, cross_flooding=[["WB1S"]])]},
     'group 1: the group ["WB1S"] has one compartment'),
    ({"case": [dict(BASE, cross_flooding=[["WB1P", "WB1S", "WB1S"]])]},
     '"cross_flooding": group 1: "WB1S" listed twice (a space floods once)'),
    ({"case": [dict(BASE, compartments="WB1P")]},
     'c.toml: [[case]] #1 ("a"): "compartments" must be a non-empty list of compartment '
     'names, not a string (write ["WB1P"])'),
    ({"case": [dict(BASE, name=5)]}, 'c.toml: [[case]] #1: "name" must be a string'),
    ({"case": [dict(BASE, cargo=["full"])]}, "cargo = ['full'] (use full, partial, empty)"),
    ({"defaults": {"permeability": {"WB1P": 0.3}}},
     'c.toml: [defaults]: unknown key "permeability" (known: cargo'),
    ({"defaults": {"foo": 1}}, 'c.toml: [defaults]: unknown key "foo"'),
    ({"opening": [{"name": "o", "point": [1, 2, 3], "progressive": "no"}]},
     'c.toml: [[opening]] #1 ("o"): "progressive" must be true or false, not \'no\''),
    ({"opening": [{"name": "o", "point": [1, 2, 3], "progressive": 1}]},
     '"progressive" must be true or false, not 1'),
    ({"opening": [{"name": "o", "point": ["1", "2", "3"]}]},
     "c.toml: [[opening]] #1: point must be three numbers (m)"),
    ({"opening": [{"name": "o", "point": [1, 2, 3], "height": 1}]},
     'c.toml: [[opening]] #1: unknown key "height"'),
    ({"opening": [{"name": "o", "point": [1, 2, 3]}, {"name": "o", "point": [1, 2, 4]}]},
     'c.toml: two openings are named "o"'),
])
def test_cases_file_types_are_checked(extra, message):
    data = dict({"case": [dict(BASE)]}, **extra)
    with pytest.raises(TrihydroError) as exc:
        parse_cases(data, "c.toml")
    assert message in str(exc.value)


def test_a_compartment_twice_in_a_case_is_refused(tmp_path):
    from conftest import run_cli as run
    p = tmp_path / "dup.toml"
    p.write_text('[[case]]\nname = "a"\ncompartments = ["ER", "ER"]\n')
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", str(p))
    assert r.returncode == 2 and r.stderr.strip() == (
        'trihydro: error: dup.toml: [[case]] #1 ("a"): "compartments": "ER" listed twice '
        "(a space floods once)")
    j = tmp_path / "dup.json"
    j.write_text(json.dumps({"case": [{"name": "a", "compartments": ["ER", "ER"]}]}))
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", str(j))
    assert r.returncode == 2 and '"ER" listed twice' in r.stderr
    # A case made in Python is checked too.
    body = barge(comp("C", "compartment", 25, 35, -5, 5))
    with pytest.raises(TrihydroError, match='case "c": compartments: "C" listed twice'):
        damage.solve(body, (MASS, (30, 0, KG)), damage.DamageCase("c", ["C", "C"]))


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1e400"])
def test_damage_criteria_refuse_non_finite_required(tmp_path, value):
    from conftest import run_cli as run
    p = tmp_path / "crit.toml"
    p.write_text('[[criterion]]\ntype = "heel"\nrequired = %s\n' % value)
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", CASES, "--case", "ER",
            "--criteria", str(p))
    assert r.returncode == 2 and r.stderr.strip() == (
        'trihydro: error: crit.toml: [[criterion]] #1: key "required" must be a number '
        "(finite; got %s)" % ("nan" if value == "nan" else "-inf" if value == "-inf"
                              else "inf"))


@pytest.mark.parametrize("entry, message", [
    ({"required": 10 ** 400}, '"required" must be a number (finite; got an integer of 401'),
    ({"required": 25, "required_by_count": [7, math.nan]},
     "required_by_count must be a list of numbers (finite; got nan)"),
    ({"required": 25, "required_deck_dry": math.inf},
     'key "required_deck_dry" must be a number (finite; got inf)'),
    ({"type": "range", "required": 20, "to": math.inf}, "bound inf: use a number"),
    ({"type": "range", "required": 20, "to": "theta_e+1..2"},
     "bound 'theta_e+1..2': the angle after + must be a finite number"),
    ({"type": "range", "required": 20, "to_by_count": [math.nan]},
     "to_by_count must be a list of angles (deg) (finite; got nan)"),
    ({"required": 25, "id": 5}, 'key "id" must be a non-empty string'),
])
def test_damage_criteria_entries_checked(entry, message):
    from trihydro.damage.criteria import load_damage_criteria
    with pytest.raises(TrihydroError) as exc:
        load_damage_criteria({"criterion": [dict({"type": "heel"}, **entry)]})
    assert message in str(exc.value)
    with pytest.raises(TrihydroError, match=r"\(finite; got nan\)"):
        load_damage_criteria({"criterion": [{"type": "gm", "required": 0.05}],
                              "s_factor": {"theta_min": math.nan, "theta_max": 30}})


def test_damage_criteria_refuse_duplicate_ids():
    from trihydro.damage.criteria import load_damage_criteria
    with pytest.raises(TrihydroError, match=r'<criteria>: \[\[criterion\]\] #2 \("a"\): '
                                            r'duplicate id "a"'):
        load_damage_criteria({"criterion": [{"id": "a", "type": "heel", "required": 25},
                                            {"id": "a", "type": "range", "required": 20}]})
    with pytest.raises(TrihydroError, match=r'intermediate.criterion\]\] #2 \("gm_1"\): '
                                            r'duplicate id "gm_1"'):
        load_damage_criteria({"intermediate": {"criterion": [
            {"type": "gm", "required": 0.05}, {"id": "gm_1", "type": "gm", "required": 0.1}]}})


def test_adjacent_is_capped_and_the_sets_bounded():
    from trihydro.limits import MAX_POINTS
    body = grid_barge()
    # No set is larger than the model's six compartments: a huge N is six, at once.
    assert ([c.compartments for c in generate(body, adjacent=10 ** 9)]
            == [c.compartments for c in generate(body, adjacent=6)])
    with pytest.raises(TrihydroError, match=r"damage-cases: connected sets of compartments: "
                                            r"\d+ values, more than the limit of 10 \(raise"):
        generate(body, adjacent=3, limit=10)
    assert len(connected_sets({0: {1}, 1: {0}}, 10 ** 9, MAX_POINTS)) == 3


def test_cog_in_mm_is_refused_as_with_a_loading_file():
    from conftest import run_cli as run
    args = ("damage", SAMPLE, "--cases", CASES, "--case", "ER", "--mass", "5215", "--cog",
            "36000,0,5000")
    r = run(*args)
    assert r.returncode == 2 and r.stderr.startswith("trihydro: error: --cog (36000, 0, 5000) "
                                                     "m lies 3.592e+04 m outside the model")
    assert "is it in mm? (in metres it would be (36, 0, 5)); pass --allow-outside-cog" \
        in r.stderr
    r = run(*args, "--allow-outside-cog")
    assert r.returncode == 0 and "trihydro: note: --cog (36000, 0, 5000) m lies" in r.stderr
    r = run("damage", SAMPLE, "--cases", CASES, "--loading", LOADING, "--rho", "1025")
    assert r.returncode == 2 and "not kg/m³ (give --rho 1.025)" in r.stderr


def test_a_capsized_case_prints_no_drafts(tmp_path):
    from conftest import run_cli as run
    p = tmp_path / "c.toml"
    p.write_text('[[case]]\nname = "HOLD2+FPK"\ncompartments = ["HOLD2", "FPK"]\n')
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", str(p), "--format", "json")
    assert r.returncode == 0
    c = json.loads(r.stdout)["cases"][0]
    assert c["status"] == "capsizes" and c["passed"] is False
    # No drafts, GM or floodwater of a state on its end (the old row: draft -1915 m).
    assert c["equilibrium"] is None and c["gm"] is None and c["gz"] is None
    assert c["flooded_volume"] is None and c["floodwater_mass"] is None
    assert c["flooded_spaces"] == ["HOLD2", "FPK"]
    assert any(n.startswith("the damaged ship capsizes (heel 180.0 deg, trim ") and
               n.endswith("no draft, GM or floodwater is reported for that state")
               for n in c["notes"])
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", str(p))
    row = [ln for ln in r.stdout.splitlines() if ln.strip().startswith("HOLD2+FPK")][0]
    assert row.split() == ["HOLD2+FPK", "capsizes", "HOLD2", "FPK"] + ["-"] * 11 + ["FAIL"]


def test_no_equilibrium_reports_no_floodwater(monkeypatch):
    import sys
    from trihydro.errors import ConvergenceError
    ds = sys.modules["trihydro.damage.solve"]           # the package's name is the function
    real, calls = ds.solve_equilibrium, []

    def fake(*a, **kw):
        calls.append(1)
        if len(calls) == 2:                 # the damaged equilibrium
            raise ConvergenceError("no root")
        return real(*a, **kw)
    monkeypatch.setattr(ds, "solve_equilibrium", fake)
    body = barge(comp("C", "compartment", 25, 35, -5, 5))
    r = damage.solve(body, (MASS, (30, 0, KG)), {"name": "c", "compartments": ["C"]})
    assert r["status"] == "no equilibrium" and r["equilibrium"] is None
    assert r["flooded_volume"] is None and r["floodwater_mass"] is None   # not 0.0


def test_damage_options_that_would_be_ignored(tmp_path):
    from conftest import run_cli as run
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", CASES, "--case", "WB1P",
            "--stages", "7")
    assert r.returncode == 0 and ("trihydro: note: --stages 7 is for --method added-weight: "
                                  "ignored (the lost-buoyancy method solves the final stage "
                                  "only)") in r.stderr
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", CASES, "--case", "WB1P")
    assert r.returncode == 0 and "--stages" not in r.stderr
    r = run("damage-cases", SAMPLE, "--adjacent", "2", "--extent", "10,2,4")
    assert r.returncode == 2 and r.stderr.strip() == (
        "trihydro: error: damage-cases: give one of --adjacent N and --extent L,B,H (the "
        "extent box lists its own sets)")
    # -o says the format by its extension; a --format that says another is refused.
    j, c, t = tmp_path / "x.json", tmp_path / "x.csv", tmp_path / "x.toml"
    assert run("damage-cases", SAMPLE, "-o", str(j)).returncode == 0
    assert [x["name"] for x in json.loads(j.read_text())["cases"]][:2] == ["ER", "HOLD1"]
    assert run("damage-cases", SAMPLE, "-o", str(c)).returncode == 0
    assert c.read_text().splitlines()[:2] == ["case,n,compartments", "ER,1,ER"]
    r = run("damage-cases", SAMPLE, "-o", str(t), "--format", "json")
    assert r.returncode == 2 and ("x.toml is a TOML file but --format is json: give one"
                                  in r.stderr)
    assert not t.exists()


def test_semisub_deck_edge_is_the_intact_curves_rule():
    """A semisub (pontoons 60 x 8 x 6 m at y = ±15, four 6 x 6 m columns to z = 26, a
    deck box 60 x 38 x 4 m above): the pontoons' tops are under water intact, so the
    deck edge is the deck box's sheer (z = 30), as the intact GZ curve takes it; the
    damaged case judges the same points (its deck-edge height was the flooded pontoon
    top's, -6 m, and the deck 'not dry'). θd equals the damaged curve's with the deck
    box's corners given."""
    from trihydro.stability.gz import gz_curve_mass
    parts = [comp("pontoon%+d" % y, "hull", 0, 60, y - 4, y + 4, 0.0, 6.0)
             for y in (-15, 15)]
    parts += [comp("column%d%+d" % (x, y), "hull", x - 3, x + 3, y - 3, y + 3, 6.0, 26.0)
              for x in (8, 52) for y in (-15, 15)]
    parts.append(comp("deck", "hull", 0, 60, -19, 19, 26.0, 30.0))
    parts.append(comp("K", "compartment", 5, 11, -18, -12, 6.0, 16.0, permeability=1.0))
    body = Body(parts)
    mass, cog = RHO * (5760 + 4 * 36 * 6.0), (30.0, 0.0, 6.0)     # T = 12 m intact
    r = damage.solve(body, (mass, cog), {"name": "column", "compartments": ["K"]})
    assert r["status"] == "floats" and r["gz"]["theta_d"] is not None
    corners = np.array([[x, y, 30.0] for x in (0.0, 60.0) for y in (-19.0, 19.0)])
    plane = Plane(r["equilibrium"]["waterplane"]["point"],
                  r["equilibrium"]["waterplane"]["normal"])
    assert r["deck_edge_height"] == pytest.approx(float(plane.heights(corners).min()),
                                                  abs=1e-9)
    assert r["deck_edge_height"] > 0
    side = 1.0 if r["gz"]["side"] == "starboard" else -1.0
    hs = side * np.array([q["heel"] for q in r["gz"]["points"]])
    g = gz_curve_mass(r.body, mass, cog, hs, deck_edge=corners)
    assert r["gz"]["theta_d"] == pytest.approx(g.summary["theta_d"], abs=1e-9)
    intact = gz_curve_mass(body, mass, cog, np.arange(0.0, 60.1, 5.0))
    given = gz_curve_mass(body, mass, cog, np.arange(0.0, 60.1, 5.0), deck_edge=corners)
    assert intact.summary["theta_d"] == pytest.approx(given.summary["theta_d"], abs=1e-9)


@pytest.mark.parametrize("extra,count", [
    (["--heel", "0:90:0.01"], "damage: 5 cases × (1 + 9001 heels + θe) (one equilibrium "
     "solve each): 45015 solves on a model of 12 triangles, more than the limit of 10"),
    (["--method", "added-weight", "--stages", "200", "--stage-gz"],
     "damage: 5 cases × (1 + 25 heels + θe + 200 stages × (1 + 25 heels + θe)) (one "
     "equilibrium solve each): 27135 solves"),
])
def test_damage_counts_its_solves_against_max_solves_before_any(extra, count):
    """G18: damage listed --max-solves and ignored it (heels × cases × stages ran past
    120 s where gz refuses the same heels at once): counted before the first solve."""
    import time
    from conftest import run_cli as run
    t0 = time.perf_counter()
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", CASES, "--max-solves", "10",
            *extra)
    assert r.returncode == 2 and count in r.stderr, r.stderr
    assert "(raise it with --max-solves N)" in r.stderr
    assert time.perf_counter() - t0 < 10


def test_a_range_cut_short_by_the_heels_gets_a_note():
    """G18 (also): --heel 0:10:5 reported the residual range as 10° (the last heel), with
    no word that the curve was still righting there."""
    from conftest import run_cli as run
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", CASES, "--case", "ER",
            "--heel", "0:10:5")
    assert r.returncode == 0, r.stderr
    assert ("case ER: GZ is still positive at the last heel, 10 deg: the range (10 deg) and "
            "the area are measured to it and are lower bounds; extend the heels (--heel)"
            in r.stderr)
    r = run("damage", SAMPLE, "--loading", LOADING, "--cases", CASES, "--case", "ER")
    assert r.returncode == 0 and "still positive" not in r.stderr, r.stderr


def test_a_deck_awash_and_each_note_s_case_are_said(caplog):
    # The damage barge's engine room flooded puts the aft deck 2.3 m under water: no word
    # had said so (T AP 10.3 m on an 8 m deep barge); and the log's notes of several
    # cases did not say which case each was about.
    import logging
    from trihydro import load
    from trihydro.damage.cases import read_cases
    caplog.set_level(logging.WARNING, logger="trihydro")
    model = load(os.path.join(ROOT, "samples", "damage_barge.json"))
    cf = read_cases(os.path.join(ROOT, "samples", "damage", "barge_cases.toml"))
    case = next(c for c in cf.cases if c.name == "ER")
    r = damage.solve(model, os.path.join(ROOT, "samples", "damage", "barge_loading.toml"),
                     case, openings=cf.openings)
    assert r["deck_edge_height"] < -2.0
    mine = [n for n in r["notes"] if n.startswith("the deck edge is under water at the "
                                                  "damaged equilibrium (%.3f m at x = 0 m"
                                                  % r["deck_edge_height"])]
    assert len(mine) == 1
    assert 'damage case "ER": ' + mine[0] in caplog.messages
