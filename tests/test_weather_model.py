"""The weather criterion fed by the model: windage area A and lever Z from the geometry
(union of the projected triangles), the condition's own Δ, d, KG, B, C_B, overrides; and
downflooding points from a .3dm layer, the same θf in gz, criteria and draw.

References are hand formulas on boxes: a box hull L × B × D at draft T with windage
boxes on deck projects onto rectangles whose union, centroid and lever are exact.
"""
import json
import math

import numpy as np
import pytest

from conftest import make_body  # noqa: F401  (sys.path set-up)
from stubs.docs3dm import box_model, read_objects
from trihydro.cli.main import main
from trihydro.geometry import shapes
from trihydro.geometry.plane import Plane
from trihydro.hydro.body import Body, Component
from trihydro.stability.criteria import G_WEATHER, WIND_PRESSURE
from trihydro.stability.windage import lateral_areas

RHO = 1.025
L, B, D, T = 40.0, 10.0, 6.0, 2.0
# Two windage boxes on the deck, overlapping over x 15..20, z 6..8 (an area of 10 m²).
W1 = ((10.0, -3.0, 6.0), (20.0, 3.0, 9.0))
W2 = ((15.0, -2.0, 6.0), (30.0, 2.0, 8.0))


def _box(lo, hi):
    v, f = shapes.box(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2])
    v = np.asarray(v, float)
    # shapes.box spans x 0..L, y -B/2..B/2, z 0..D
    return v + [lo[0], lo[1] + (hi[1] - lo[1]) / 2, lo[2]], f


def _body(windage):
    v, f = shapes.box(L, B, D)
    comps = [Component("hull", "hull", v, f)]
    for i, (lo, hi) in enumerate(windage):
        wv, wf = _box(lo, hi)
        comps.append(Component("deckhouse %d" % i, "windage", wv, wf))
    return Body(comps, source="box")


def hand(windage):
    """A (m²), the heights above the water of the centres of A and of the underwater area."""
    rects = [(0.0, L, T, D)] + [(lo[0], hi[0], lo[2], hi[2]) for lo, hi in windage]
    area = sum((x1 - x0) * (z1 - z0) for x0, x1, z0, z1 in rects)
    mom = sum((x1 - x0) * (z1 - z0) * (0.5 * (z0 + z1) - T) for x0, x1, z0, z1 in rects)
    if len(windage) == 2:  # the overlap, counted once
        ov = (15.0, 20.0, 6.0, 8.0)
        a = (ov[1] - ov[0]) * (ov[3] - ov[2])
        area -= a
        mom -= a * (0.5 * (ov[2] + ov[3]) - T)
    return area, mom / area, -T / 2


@pytest.mark.parametrize("windage", [[W1], [W1, W2]])
def test_windage_area_and_lever_against_hand_formulas(windage):
    body = _body(windage)
    la = lateral_areas(body, Plane([0.0, 0.0, T], [0.0, 0.0, 1.0]))
    A, wa, wu = hand(windage)
    assert la.windage_area == pytest.approx(A, abs=1e-9)
    assert la.windage_centroid[1] == pytest.approx(wa, abs=1e-9)
    assert la.underwater_area == pytest.approx(L * T, abs=1e-9)
    assert la.underwater_centroid[1] == pytest.approx(wu, abs=1e-9)
    assert la.lever_z == pytest.approx(wa - wu, abs=1e-9)
    assert la.windage_centroid_body[2] == pytest.approx(T + wa, abs=1e-9)
    if len(windage) == 2:
        # The union: the sum of the parts would count the 10 m² overlap twice.
        assert la.windage_area == pytest.approx(L * (D - T) + 30.0 + 30.0 - 10.0, abs=1e-9)
    half = lateral_areas(body, Plane([0.0, 0.0, T], [0.0, 0.0, 1.0]), lever="half_draught",
                         draft=T)
    assert half.lever_z == pytest.approx(wa + T / 2, abs=1e-9)


def test_closed_parts_project_through_their_facing_side_and_open_ones_whole():
    """A closed solid's projection is that of its faces facing the projection's normal:
    heeled and trimmed, with parts that overlap in projection (a sphere beside the hull,
    crossing the water), the area and centroids are those of the union of every dry and
    wet triangle. Windage need be neither closed nor wound one way: a sail (one face,
    wound away from e2) counts whole."""
    from trihydro.geometry.clip import clip_below
    from trihydro.stability.windage import project_union
    v, f = shapes.box(L, B, D)
    sv, sf = shapes.sphere(3.0, (30.0, 6.0, 2.5), n=24)
    sail_v = np.array([[5.0, 0.0, 7.0], [12.0, 0.0, 7.0], [5.0, 0.0, 14.0]])
    sail_f = np.array([[0, 1, 2]])             # normal -y
    body = Body([Component("hull", "hull", v, f), Component("float", "hull", sv, sf),
                 Component("sail", "windage", sail_v, sail_f)], source="parts")
    k = np.array([0.0, math.sin(math.radians(8.0)), math.cos(math.radians(8.0))])
    plane = Plane([20.0, 0.0, T + 0.3], k)
    la = lateral_areas(body, plane)
    e1, _, kk = plane.frame()
    dry, wet = [], []
    for c in body.components:
        tris = c.vertices[c.faces]
        s = (tris - plane.point) @ kk
        for part, into in ((clip_below(tris, -s)[0], dry), (clip_below(tris, s)[0], wet)):
            if len(part) and (into is dry or c.role == "hull"):
                d = part - plane.point
                into.append(np.stack([d @ e1, d @ kk], axis=-1))
    a, ca, _ = project_union(np.concatenate(dry))
    u, cu, _ = project_union(np.concatenate(wet))
    assert la.windage_area == pytest.approx(a, rel=1e-12)
    assert la.windage_centroid == pytest.approx(ca, rel=1e-12, abs=1e-12)
    assert la.underwater_area == pytest.approx(u, rel=1e-12)
    assert la.underwater_centroid == pytest.approx(cu, rel=1e-12, abs=1e-12)
    assert "sail" in la.components and la.windage_area > L * (D - T - 0.3) + 20.0


def test_criteria_weather_from_the_model(tmp_path, capsys):
    windage = [W1, W2]
    path = box_model(str(tmp_path / "w.3dm"), L=L, B=B, D=D, tank=False, ship=False,
                     windage=[("house", *W1), ("cargo", *W2)])
    mass = RHO * L * B * T
    base = ["criteria", path, "--mass", repr(mass), "--cog", "20,0,3.5", "--heel",
            "-40:60:1", "--format", "json"]
    argv = base + ["--weather"]
    capsys.readouterr()
    main(argv)
    d = json.loads(capsys.readouterr().out)
    w = d["weather"]
    A, wa, wu = hand(windage)
    Z = wa - wu
    assert w["windage_area"] == pytest.approx(A, abs=1e-9)
    assert w["lever_z"] == pytest.approx(Z, abs=1e-9)
    assert w["lw1"] == pytest.approx(WIND_PRESSURE * A * Z / (1000 * G_WEATHER * mass),
                                     abs=1e-9)
    assert w["lw2"] == pytest.approx(1.5 * w["lw1"], abs=1e-12)
    for key in ("windage_area", "windage_centroid", "underwater_centroid", "lever_z", "lw1",
                "lw2", "phi0", "phi1", "phi2", "area_a", "area_b"):
        assert w[key] is not None, key
    assert w["windage_centroid"][2] == pytest.approx(T + wa, abs=1e-9)
    assert w["underwater_centroid"][2] == pytest.approx(T / 2, abs=1e-9)
    src = {k: v["source"] for k, v in w["inputs"].items()}
    assert src["area"] == src["lever"] == "model"
    assert src["displacement"] == src["draft"] == src["kg"] == "condition"
    assert w["inputs"]["draft"]["value"] == pytest.approx(T, abs=1e-9)
    assert w["inputs"]["kg"]["value"] == 3.5 and w["overrides"] == []
    # A file with a stale displacement and its own area: both listed, the 1 % one a warning.
    wf = tmp_path / "weather.toml"
    wf.write_text("[wind]\narea = %r\n[ship]\ndisplacement = %r\n" % (A * 1.005, mass * 1.2))
    capsys.readouterr()
    main(base + ["--weather", str(wf)])
    out = capsys.readouterr()
    d2 = json.loads(out.out)
    ov = {o["key"]: o for o in d2["weather"]["overrides"]}
    assert ov["area"]["warning"] is False and ov["displacement"]["warning"] is True
    assert ov["displacement"]["computed"] == pytest.approx(mass, rel=1e-9)
    assert d2["weather"]["inputs"]["lever"]["source"] == "model"
    assert d2["weather"]["inputs"]["area"]["source"] == "file weather.toml"
    assert "warning" in out.err and "displacement" in out.err
    # A file's displacement that would sink the model, or a length in mm: refused.
    for text, msg in (("[ship]\ndisplacement = 1e6\n", "weather.toml: [ship] displacement: "
                       "the body sinks"),
                      ("[ship]\nlength_wl = 40000\n", "weather.toml: [ship] length_wl = "
                       "40000 m is more than twice the model's size")):
        wf.write_text(text)
        assert main(base + ["--weather", str(wf)]) == 2
        assert msg in capsys.readouterr().err
    # Sharp bilges: k = 0.7.
    capsys.readouterr()
    main(argv + ["--bilge", "sharp"])
    assert json.loads(capsys.readouterr().out)["weather"]["k"] == 0.7
    # Sharp bilges and bilge keels, one of them on the command line: refused, both named.
    wf.write_text("[ship]\nbilge_keel_area = 20\n")
    assert main(base + ["--weather", str(wf), "--bilge", "sharp"]) == 2
    assert capsys.readouterr().err.splitlines()[-1] == (
        "trihydro: error: --bilge sharp contradicts [ship] bilge_keel_area = 20 in "
        "weather.toml (A_k > 0 means bilge keels)")
    assert main(argv + ["--bilge", "sharp", "--bilge-keel-area", "5"]) == 2
    assert capsys.readouterr().err.splitlines()[-1] == (
        "trihydro: error: --bilge sharp contradicts --bilge-keel-area 5 (A_k > 0 means "
        "bilge keels)")
    wf.write_text('[ship]\nbilge = "sharp"\n')
    assert main(base + ["--weather", str(wf), "--bilge-keel-area", "5"]) == 2
    assert capsys.readouterr().err.splitlines()[-1] == (
        'trihydro: error: [ship] bilge = "sharp" in weather.toml contradicts '
        "--bilge-keel-area 5 (A_k > 0 means bilge keels)")


def test_downflooding_layer_gives_one_theta_f_everywhere(tmp_path, capsys):
    vent = (20.0, -4.5, 5.0)
    path = box_model(str(tmp_path / "f.3dm"), tank=False, flood=[("vent", vent)])
    load = ["--mass", "1000", "--cog", "20,0,3"]
    capsys.readouterr()
    main(["gz", path, *load, "--heel", "0:60:2", "--format", "json"])
    g = json.loads(capsys.readouterr().out)["summary"]
    main(["criteria", path, *load, "--heel", "0:60:2", "--format", "json"])
    c = json.loads(capsys.readouterr().out)["summary"]
    res = tmp_path / "r.json"
    main(["draw", path, "--gz", "0:60:2", "--equilibrium", "1000,20,0,3",
          "-o", str(tmp_path / "o.3dm"), "--results", str(res)])
    capsys.readouterr()
    dr = json.loads(res.read_text())["gz"]["summary"]
    assert g["theta_f_point"] == c["theta_f_point"] == dr["theta_f_point"] == "vent"
    assert g["theta_f"] == c["theta_f"] == dr["theta_f"]
    assert 20.0 < g["theta_f"] < 40.0
    # θf is where the vent meets the waterplane: solve the curve at that heel.
    from trihydro.io.loaders import load as load_model
    from trihydro.stability.gz import gz_curve_mass
    body = load_model(path)
    r = gz_curve_mass(body, 1000.0, (20.0, 0.0, 3.0), [g["theta_f"]])
    h = float(r.points[0].plane.heights(np.array([vent]))[0])
    assert abs(h) < 1e-9
    # The list side: G to port heels the box to port, where the vent (at y < 0) rises;
    # a vent at y > 0 goes under at a negative heel, and is flagged.
    path2 = box_model(str(tmp_path / "f2.3dm"), tank=False, flood=[("port vent",
                                                                     (20.0, 4.5, 5.0))])
    main(["gz", path2, "--mass", "1000", "--cog", "20,0.4,3", "--heel", "0:60:2",
          "--format", "json"])
    s2 = json.loads(capsys.readouterr().out)["summary"]
    assert s2["list_side"] == "port" and s2["theta_f_point"] == "port vent"
    assert s2["theta_f_heel"] == -s2["theta_f"] and s2["theta_f"] > abs(s2["list_angle"])


def test_rhino_rules_know_every_role():
    from trihydro.hydro.body import ROLES
    from trihydro.rhino import rules as convert       # the rules live in rhino/rules.py
    assert convert.ROLES == ROLES
    assert convert.role_from_layer("Deck::Windage 1") == "windage"
    assert convert.role_of("X", {"trihydro.role": "windage"}) == "windage"


def test_the_service_evaluates_the_weather_from_the_models_windage():
    # What the Rhino commands and the components get: every criterion evaluated, the
    # weather one from the model's own windage, with no input the plugin cannot give.
    from trihydro.service.protocol import handle
    body = _body([W1, W2])
    out = handle({"command": "gz", "mass": RHO * L * B * T, "cog": [20.0, 0.0, 3.5],
                  "heels": list(range(0, 61, 2))}, body=body)
    assert out.get("ok", True) and "error" not in out, out
    d = out.get("result", out)
    assert all(r["passed"] is not None for r in d["criteria"]), d["criteria"]
    A, wa, wu = hand([W1, W2])
    assert d["weather"]["windage_area"] == pytest.approx(A, abs=1e-9)
    assert d["weather"]["lever_z"] == pytest.approx(wa - wu, abs=1e-9)
    # "none" leaves the weather checks out, as before.
    d2 = handle({"command": "gz", "mass": RHO * L * B * T, "cog": [20.0, 0.0, 3.5],
                 "heels": list(range(0, 61, 2)), "weather": "none"}, body=body)
    d2 = d2.get("result", d2)
    assert any(r["passed"] is None for r in d2["criteria"])


# ---------------------------------------------------------------------------------------
# A listed condition: the weather criterion's inputs at the list, its curve on both sides

LB_L, LB_B, LB_D, LB_M, LB_G = 60.0, 10.0, 6.0, 1230.0, (30.0, -0.5, 3.0)


def _listed_box():
    v, f = shapes.box(LB_L, LB_B, LB_D)
    return Body([Component("hull", "hull", v, f)], source="box")


def _wall_sided_list():
    """The list of the box: tan φ (GM + BM/2 tan² φ) = TCG offset (wall-sided, exact
    while the waterline meets both sides), by bisection on tan φ."""
    T = LB_M / (RHO * LB_L * LB_B)
    bm = LB_B ** 2 / (12.0 * T)
    gm = T / 2 + bm - LB_G[2]
    lo, hi = 0.0, 1.0
    for _ in range(200):
        t = 0.5 * (lo + hi)
        lo, hi = (t, hi) if t * (gm + 0.5 * bm * t * t) < -LB_G[1] else (lo, t)
    return math.atan(0.5 * (lo + hi)), T


def test_weather_inputs_come_from_the_listed_equilibrium():
    """Δ, d, KG, B, C_B, A and Z at the list, against the heeled box's closed forms (the
    upright values differ: B 10 m, C_B 1, A = L (D − T), Z = D/2)."""
    from trihydro.stability.gz import gz_curve
    from trihydro.stability.loads import FixedWeight
    from trihydro.stability.windage import condition_weather
    body = _listed_box()
    res = gz_curve(body, FixedWeight(LB_M, LB_G), np.arange(0.0, 31.0, 2.0), deck_edge=None)
    phi, T = _wall_sided_list()
    assert math.radians(res.summary["list_angle"]) == pytest.approx(phi, abs=1e-9)
    eq = res.equilibrium_point()
    assert eq.heel == res.summary["list_angle"]
    c = condition_weather(body, res, RHO)
    d = c["defaults"]
    assert c["heel"] == res.summary["list_angle"]
    assert d["displacement"] == pytest.approx(LB_M, rel=1e-12)
    assert d["draft"] == pytest.approx(T, abs=1e-12)          # the centreline draught
    assert d["kg"] == LB_G[2]
    assert d["breadth"] == pytest.approx(LB_B / math.cos(phi), rel=1e-9)
    assert d["length_wl"] == pytest.approx(LB_L, rel=1e-12)
    assert d["block_coefficient"] == pytest.approx(math.cos(phi), rel=1e-9)
    assert d["gm"] == res.summary["gm0"]
    # The heeled section's corners: the port deck edge is highest above the water, the
    # starboard bilge deepest; the projections are rectangles of length L.
    w_top = LB_B / 2 * math.sin(phi) + (LB_D - T) * math.cos(phi)
    w_bot = -LB_B / 2 * math.sin(phi) - T * math.cos(phi)
    assert c["wind"]["area"] == pytest.approx(LB_L * w_top, rel=1e-9)
    assert c["wind"]["lever"] == pytest.approx((w_top - w_bot) / 2, rel=1e-9)
    assert any("equilibrium heel" in n for n in c["notes"])


def test_listed_weather_curve_runs_on_both_sides_of_the_list(tmp_path, capsys):
    """The service (the plugin's and the components' path) and the CLI both compute the
    other side of a listed curve, so that the weather criterion is evaluated: no mirror of
    an asymmetric curve, no "not evaluated"."""
    from trihydro.service.protocol import handle
    body = _listed_box()
    out = handle({"command": "gz", "mass": LB_M, "cog": list(LB_G),
                  "heels": list(range(0, 61, 2))}, body=body)
    assert out["ok"], out
    d = out["result"]
    assert all(r["passed"] is not None for r in d["criteria"]), d["criteria"]
    assert min(d["curve"]["heel"]) == -50.0
    assert any("other side of the list" in n for n in out["notes"])
    w = d["weather"]
    phi, T = _wall_sided_list()
    assert w["inputs"]["breadth"]["value"] == pytest.approx(LB_B / math.cos(phi), rel=1e-9)
    # φ0 − φ1 is beyond upright: the area a reaches into the computed other side.
    assert w["phi_start"] < 0.0
    # The CLI gives the same weather numbers.
    path = tmp_path / "box.json"
    path.write_text(json.dumps(body.to_payload()))
    capsys.readouterr()
    assert main(["criteria", str(path), "--mass", repr(LB_M), "--cog", "30,-0.5,3",
                 "--heel", "0:60:2", "--weather", "--format", "json"]) == 0
    c = json.loads(capsys.readouterr().out)
    for key in ("lw1", "phi0", "phi1", "phi2", "area_a", "area_b"):
        assert c["weather"][key] == pytest.approx(w[key], rel=1e-9, abs=1e-12), key
    assert c["weather_defaults"]["breadth"] == pytest.approx(LB_B / math.cos(phi), rel=1e-9)


def test_limiting_kg_takes_the_downflooding_layer_too(tmp_path, capsys):
    """The commands that judge stability read the model's openings by the one rule: the
    layer's vent counts as if given by --downflooding."""
    vent = (20.0, -4.5, 5.0)
    layer = box_model(str(tmp_path / "f.3dm"), tank=False, flood=[("vent", vent)])
    bare = box_model(str(tmp_path / "b.3dm"), tank=False)
    run = ["--displacements", "1000", "--heel", "0:60:5", "--tol", "0.01", "--format", "json"]

    def lkg(*argv):
        capsys.readouterr()
        assert main(["limiting-kg", *argv, *run]) == 0
        return json.loads(capsys.readouterr().out)["rows"]
    with_layer = lkg(layer)
    assert with_layer == lkg(bare, "--downflooding", "vent=%g,%g,%g" % vent)
    assert with_layer != lkg(bare)


def test_tiles_are_kept_only_when_they_tile():
    """project_union dissolves a set of triangles that meet only along shared edges
    (shapely's coverage union); a set that overlaps itself, or is not noded as a
    coverage (a vertex on another triangle's edge), joins the general union instead.
    Every answer is the union's area, never the sum of the triangles'."""
    from trihydro.stability.windage import _tile, _shapely, project_union
    sq = np.array([[[0, 0], [2, 0], [2, 2]], [[0, 0], [2, 2], [0, 2]]], float)   # 4 m²
    over = np.array([[[1, 1], [3, 1], [3, 3]]], float)                             # 2 m², 0.5 in sq
    folded = np.concatenate([sq, over])                                            # overlaps itself
    t_junction = np.array([[[0, 0], [2, 0], [1, 1]], [[0, 0], [1, 1], [0, 2]],
                           [[1, 1], [2, 0], [2, 2]], [[0, 2], [1, 1], [2, 2]],
                           [[2, 0], [4, 0], [2, 1]]], float)      # (2, 1) on the edge x = 2
    sh = _shapely()
    assert _tile(sh, sq) is not None and _tile(sh, sq).area == pytest.approx(4.0, rel=1e-15)
    assert _tile(sh, folded) is None
    assert _tile(sh, t_junction) is None
    for loose, tiles, want in ((over, [sq], 5.5), (np.zeros((0, 3, 2)), [folded], 5.5),
                               (over, [t_junction], 6.5), (folded, [], 5.5)):
        a, c, _ = project_union(loose, tiles=tiles)
        assert a == pytest.approx(want, rel=1e-14)
