"""Loading conditions: schema and errors, resolution, and stability with free fluids."""
import json
import math

import numpy as np
import pytest

from trihydro import Body, Component, TrihydroError
from trihydro.geometry import shapes
from trihydro.stability.equilibrium import solve_equilibrium
from trihydro.stability.loads import FixedWeight
from trihydro.loading.fluids import FluidShift, FreeSurfaceCorrection
from trihydro.loading.resolve import parse_loading, read_loading
from trihydro.geometry.plane import normal_from_angles
from trihydro.stability.gz import gz_curve

LIGHTSHIP = (1400.0, (35.78, 0.0, 7.50))
TANK_VOLUME = 317.0


def synthetic_trimaran(n_tank=48, n_len=12, side_tanks=False, meta=True, tank_name="WB1"):
    """A trimaran like the seed's: Wigley main and side hulls, a horizontal cylinder tank.

    Main hull 100 m × 9 m (x −14..86), side hulls 40 m × 2.6 m at y = ±11 m with their
    bottoms 2.5 m above the keel, and a ballast tank (named ``tank_name``; "Ballast tank"
    in samples/trimaran.3dm and its sample loading files): a horizontal cylinder along x,
    R = 3 m, about 317 m³, centred at (35.78, 0, 4.2). The light ship, 1400 t at
    (35.78, 0, 7.50), is in the document data (meta) as the .3dm loader stores it.
    """
    comps = []
    v, f = shapes.wigley(length=100.0, breadth=9.0, draft=5.0, depth=13.0, nx=60, nz=20,
                         x0=-14.0)
    comps.append(Component("main", "hull", v, f))
    for name, y in (("port", 11.0), ("starboard", -11.0)):
        v, f = shapes.wigley(length=40.0, breadth=2.6, draft=3.0, depth=10.5, nx=30, nz=10,
                             x0=10.0)
        comps.append(Component(name, "hull", v + np.array([0.0, y, 2.5]), f))
    R = 3.0
    v, f = shapes.cylinder(R, TANK_VOLUME / (math.pi * R * R), axis="x",
                           centre=(35.78, 0.0, 4.2), n=n_tank, n_len=n_len)
    comps.append(Component(tank_name, "tank", v, f, density=1.025))
    if side_tanks:
        for name, y in (("FO_P", 2.0), ("FO_S", -2.0)):
            v, f = shapes.box(8.0, 2.0, 2.5, origin=(20.0, y, 1.5), n=(4, 2, 2))
            comps.append(Component(name, "tank", v, f))
    md = {"trihydro.lightship.mass": "1400", "trihydro.lightship.cog": "35.78,0,7.50"}
    return Body(comps, source="trimaran.json", meta=md if meta else None)


@pytest.fixture(scope="module")
def tri():
    return synthetic_trimaran()


@pytest.fixture(scope="module")
def tri2():
    return synthetic_trimaran(side_tanks=True)


BASE = {"lightship": {"mass": 1400.0, "cog": [35.78, 0.0, 7.5]},
        "items": {"crew": {"mass": 8.0, "cog": [40.0, 0.0, 9.0]},
                  "stores": {"mass": 12.0, "lcg": 30.0, "tcg": 0.5, "vcg": 8.0}},
        "tanks": {"WB1": {"fill": 0.5, "fluid": "sea water"}}}


def cond(**changes):
    d = json.loads(json.dumps(BASE))
    for path, value in changes.items():
        keys = path.split("__")
        t = d
        for k in keys[:-1]:
            t = t.setdefault(k, {})
        if value is None:
            t.pop(keys[-1], None)
        else:
            t[keys[-1]] = value
    return d


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


# ---- schema and errors ---------------------------------------------------------------

TOML = """\
[meta]
name = "test"

[lightship]
mass = 1400.0
cog = [35.78, 0.0, 7.50]

[items.crew]
mass = 8.0
cog = [40.0, 0.0, 9.0]

[tanks.WB1]
fill = 1.4
fluid = "sea water"
"""


def test_error_fill_out_of_range_names_file_line_and_key(tmp_path, tri):
    p = write(tmp_path, "loading.toml", TOML)
    with pytest.raises(TrihydroError) as e:
        read_loading(p)
    assert str(e.value) == ("loading.toml, line 13: [tanks.WB1] fill = 1.4: out of range 0..1 "
                            "(a fraction of the capacity)")


def test_error_missing_key(tmp_path):
    p = write(tmp_path, "loading.toml", TOML.replace("mass = 1400.0\n", ""))
    with pytest.raises(TrihydroError) as e:
        read_loading(p)
    assert str(e.value).startswith("loading.toml, line 4: [lightship]: missing key \"mass\"")
    d = cond(items__crew__cog=None)
    with pytest.raises(TrihydroError, match=r'\[items.crew\]: missing key "cog"'):
        parse_loading(d, "l.json")
    d = cond(tanks__WB1__fill=None)
    with pytest.raises(TrihydroError, match=r"\[tanks.WB1\]: missing the fill: give one of "
                                            "fill, volume, mass, sounding, ullage"):
        parse_loading(d, "l.json")


def test_error_negative_mass(tmp_path):
    p = write(tmp_path, "loading.toml", TOML.replace("mass = 8.0", "mass = -8.0")
              .replace("1.4", "0.4"))
    with pytest.raises(TrihydroError) as e:
        read_loading(p)
    assert str(e.value) == ("loading.toml, line 9: [items.crew] mass = -8.0: a mass cannot be "
                            "negative (t)")
    with pytest.raises(TrihydroError, match=r"\[tanks.WB1\] mass = -3.0: cannot be negative"):
        parse_loading(cond(tanks__WB1__fill=None, tanks__WB1__mass=-3.0), "l.json")
    with pytest.raises(TrihydroError, match=r"\[lightship\] mass = 0.0: the light ship's mass "
                                            "must be positive"):
        parse_loading(cond(lightship__mass=0.0), "l.json")


def test_document_light_ship_mass_must_be_finite():
    from trihydro.loading.resolve import lightship_from_meta
    body = synthetic_trimaran()
    body.meta = {"trihydro.lightship.mass": 1e400, "trihydro.lightship.cog": "35.78,0,7.5"}
    with pytest.raises(TrihydroError) as e:
        lightship_from_meta(body)
    assert str(e.value) == ("trimaran.json: document data trihydro.lightship.mass = inf: the "
                            "light ship's mass must be finite")
    body.meta["trihydro.lightship.mass"] = -3
    with pytest.raises(TrihydroError, match="mass = -3: the light ship's mass must be "
                                            "positive$"):
        lightship_from_meta(body)


def test_error_unknown_tank_lists_the_models_tanks(tmp_path, tri):
    p = write(tmp_path, "loading.toml", TOML.replace("WB1", "WB9").replace("1.4", "0.4"))
    lc = read_loading(p)
    with pytest.raises(TrihydroError) as e:
        lc.resolve(tri)
    assert str(e.value) == ('loading.toml, line 12: [tanks.WB9]: the model trimaran.json has '
                            'no tank "WB9"; its tanks: "WB1"')


def test_json_errors_name_the_line(tmp_path, tri):
    text = json.dumps(cond(tanks__WB1__fill=1.4), indent=2)
    p = write(tmp_path, "loading.json", text)
    with pytest.raises(TrihydroError) as e:
        read_loading(p)
    line = [i + 1 for i, ln in enumerate(text.splitlines()) if '"fill"' in ln][0]
    assert str(e.value) == ("loading.json, line %d: [tanks.WB1] fill = 1.4: out of range 0..1 "
                            "(a fraction of the capacity)" % line)
    p = write(tmp_path, "bad.json", '{"lightship": {"mass": 1400,\n "cog": [1, 2, 3],}}')
    with pytest.raises(TrihydroError, match=r"bad.json, line 2: JSON syntax error"):
        read_loading(p)
    p = write(tmp_path, "bad.toml", "[lightship]\nmass = \n")
    with pytest.raises(TrihydroError, match=r"bad.toml: TOML syntax error: .*line 2"):
        read_loading(p)


@pytest.mark.parametrize("change, message", [
    ({"tanks__WB1__fil": 0.5}, r'\[tanks.WB1\] fil = 0.5: unknown key'),
    ({"tanks__WB1__volume": 10.0}, r"\[tanks.WB1\] volume = 10.0: give only one of"),
    ({"tanks__WB1__density": 1.0}, r"\[tanks.WB1\] density = 1.0: give either fluid or density"),
    ({"tanks__WB1__fluid": "molasses"}, r'\[tanks.WB1\] fluid = "molasses": unknown fluid'),
    ({"tanks__WB1__permeability": 0.0}, r"\[tanks.WB1\] permeability = 0.0: out of range"),
    ({"tanks__WB1__free_surface": "some"}, r'free_surface = "some": must be one of'),
    ({"tanks__WB1__fill": "half"}, r'\[tanks.WB1\] fill = "half": expected a number'),
    ({"items__crew__cog": [1, 2]}, r"\[items.crew\] cog = \[1, 2\]: expected 3 numbers"),
    ({"items__crew__lcg": 3.0}, r"\[items.crew\] lcg = 3.0: give either cog"),
    ({"lightship__cog": [1, "a", 3]}, r'\[lightship\] cog = \[1, "a", 3\]: expected 3'),
    ({"fluids__method": "exact"}, r'\[fluids\] method = "exact": must be "fsm"'),
    ({"fluids__nominally_full": 1.5}, r"\[fluids\] nominally_full = 1.5: out of range"),
    ({"extra": 1}, r"extra = 1: unknown key"),
    ({"items__stores__tcg": None}, r'\[items.stores\]: missing key "tcg"'),
])
def test_schema_errors_name_the_key(change, message):
    with pytest.raises(TrihydroError, match=message):
        parse_loading(cond(**change), "l.json")


def test_item_names_are_one_line_strings_and_not_the_totals_row():
    """An item "total" gave two totals rows; "" and 5 were accepted; a line break broke
    the listing's table. "lightship" was already refused."""
    def items(*entries):
        d = cond()
        d["items"] = [dict(mass=1.0, cog=[1.0, 0.0, 1.0], **e) for e in entries]
        return d
    for entry, message in (({"name": "total"}, '[items.#1]: the item name "total" is the '
                                               "listing's totals row: choose another"),
                           ({"name": ""}, "[items.#1]: the item name must be a non-empty "
                                          "string, got ''"),
                           ({"name": " "}, "the item name must be a non-empty string"),
                           ({"name": 5}, "[items.#1]: the item name must be a non-empty "
                                         "string, got int"),
                           ({"name": "a\nb"}, "[items.#1]: the item name 'a\\nb' must be one "
                                             "line"),
                           ({"name": "lightship"}, 'the item name "lightship" is used twice')):
        with pytest.raises(TrihydroError) as e:
            parse_loading(items(entry), "l.json")
        assert message in str(e.value), str(e.value)
    d = cond()
    d["items"]["total"] = {"mass": 1.0, "cog": [1.0, 0.0, 1.0]}
    with pytest.raises(TrihydroError, match=r'\[items.total\]: the item name "total"'):
        parse_loading(d, "l.json")


def test_a_nominally_full_threshold_well_below_98_percent_is_noted(tri):
    d = cond(tanks__WB1__fill=0.6)
    d["fluids"] = {"nominally_full": 0.5}
    ld = parse_loading(d, "l.json").resolve(tri)
    assert ("l.json: nominally full at 50 %, well below the IS Code's 98 % (Part B 3.1.2): "
            "tanks filled above it have no free-surface effect") in ld.notes
    d["fluids"] = {"nominally_full": 0.95}
    assert not any("well below" in n for n in parse_loading(d, "l.json").resolve(tri).notes)


def test_capacity_errors(tri):
    for kind, value, msg in (("volume", 400.0, "more than the tank holds"),
                             ("mass", 400.0, "more than the tank holds"),
                             ("sounding", 7.0, "out of range 0..6 m"),
                             ("ullage", 6.5, "out of range 0..6 m")):
        d = cond(tanks__WB1__fill=None, **{"tanks__WB1__" + kind: value})
        with pytest.raises(TrihydroError, match=r"\[tanks.WB1\] %s = .*: %s" % (kind, msg)):
            parse_loading(d, "l.json").resolve(tri)


def test_density_is_required_somewhere():
    body = synthetic_trimaran(side_tanks=True)
    d = cond(tanks__FO_P={"fill": 0.5})
    with pytest.raises(TrihydroError, match=r"\[tanks.FO_P\]: no fluid density"):
        parse_loading(d, "l.json").resolve(body)
    d = cond(tanks__FO_P={"fill": 0.5, "fluid": "diesel"})
    ld = parse_loading(d, "l.json").resolve(body)
    fo = next(t for t in ld.tanks if t.name == "FO_P")
    assert fo.mass == pytest.approx(0.85 * 0.5 * 8 * 2 * 2.5, rel=1e-12)


# ---- resolution ----------------------------------------------------------------------

def test_resolution_totals_and_rows(tri):
    ld = parse_loading(cond(), "l.json").resolve(tri)
    rows = ld.rows()
    assert [r["item"] for r in rows] == ["lightship", "crew", "stores", "WB1", "total"]
    parts = rows[:-1]
    m = sum(r["mass"] for r in parts)
    assert rows[-1]["mass"] == pytest.approx(m, rel=1e-14) == ld.mass
    for key, i in (("lcg", 0), ("tcg", 1), ("vcg", 2)):
        assert ld.cog[i] == pytest.approx(sum(r["mass"] * r[key] for r in parts) / m, abs=1e-12)
    wb = rows[3]
    cap = tri.tanks[0].volume()
    assert wb["fill"] == pytest.approx(50.0) and wb["volume"] == pytest.approx(cap / 2)
    assert wb["mass"] == pytest.approx(1.025 * cap / 2, rel=1e-12)
    # A horizontal cylinder at half full: i_T = L (2R)³/12.
    Lc = TANK_VOLUME / (math.pi * 9.0)
    assert wb["fsm"] == pytest.approx(1.025 * Lc * 6.0 ** 3 / 12, rel=1e-12)
    assert rows[-1]["fsm"] == ld.fsm == pytest.approx(wb["fsm"])
    assert ld.ggv == pytest.approx(ld.fsm / ld.mass)
    assert ld.kg_v == pytest.approx(ld.kg + ld.ggv)


def test_fill_kinds_agree(tri):
    ld = parse_loading(cond(tanks__WB1__fill=0.3), "l.json").resolve(tri)
    wb = next(t for t in ld.tanks if t.name == "WB1")
    vol, mass = wb.upright.volume, wb.upright.mass
    sounding = wb.tank.sounding_from_moulded(wb.moulded)
    for kind, value in (("volume", vol), ("mass", mass), ("sounding", sounding),
                        ("ullage", wb.tank.pipe_height - sounding), ("fill", "30%")):
        d = cond(tanks__WB1={"fluid": "sea water", kind: value})
        t2 = next(t for t in parse_loading(d, "l.json").resolve(tri).tanks if t.name == "WB1")
        assert t2.moulded == pytest.approx(wb.moulded, rel=1e-11), kind
    assert ld.condition.tanks[0].kind == "fill"


def test_lightship_from_the_models_document_data(tri):
    d = cond(lightship=None)
    assert "lightship" not in d
    ld = parse_loading(d, "l.json").resolve(tri)
    assert ld.lightship.mass == 1400.0
    np.testing.assert_allclose(ld.lightship.cog, [35.78, 0.0, 7.5])
    assert any("document data" in n for n in ld.notes)
    ld = parse_loading(cond(lightship={"source": "model"}), "l.json").resolve(tri)
    assert ld.lightship.mass == 1400.0
    bare = synthetic_trimaran(meta=False)
    with pytest.raises(TrihydroError, match=r"missing table \[lightship\]"):
        parse_loading(d, "l.json").resolve(bare)
    with pytest.raises(TrihydroError, match=r'\[lightship\] source = "model": the model'):
        parse_loading(cond(lightship={"source": "model"}), "l.json").resolve(bare)


def test_nominally_full_rule(tri):
    ld = parse_loading(cond(tanks__WB1__fill=0.985), "l.json").resolve(tri)
    wb = next(t for t in ld.tanks if t.name == "WB1")
    assert wb.status == "nominally full" and wb.fsm_t == 0 and not wb.free
    assert ld.fsm == 0 and ld.ggv == 0
    # The solid centre is that of the fluid at its actual level, not of the full tank.
    assert wb.upright.cog[2] < wb.tank.centroid[2] + 0.1
    assert wb.mass == pytest.approx(0.985 * 1.025 * wb.tank.capacity)
    # Turned off (1.0): the free surface counts.
    ld1 = parse_loading(cond(tanks__WB1__fill=0.985), "l.json").resolve(tri, nominally_full=1.0)
    assert ld1.fsm > 0
    ld2 = parse_loading(cond(tanks__WB1__fill=0.97), "l.json").resolve(tri)
    assert ld2.fsm > 0
    # With the shift method a nominally full tank stays at its upright centre.
    sh = ld.load("shift")
    assert sh.free == []
    m, g = sh.gravity(type("P", (), {"normal": np.array([0.0, 0.5, 0.8])})())
    np.testing.assert_allclose(g, ld.cog, atol=1e-12)


def test_max_free_surface_for_consumables(tri):
    ld = parse_loading(cond(tanks__WB1__fill=0.1, tanks__WB1__free_surface="max"),
                       "l.json").resolve(tri)
    wb = next(t for t in ld.tanks if t.name == "WB1")
    Lc = TANK_VOLUME / (math.pi * 9.0)
    assert wb.fsm_t == pytest.approx(1.025 * Lc * 6.0 ** 3 / 12, rel=1e-5)
    assert "max FSM" in wb.status
    # The maximum at every fill (docs/tanks.md), nominally full (99 %) as empty and full.
    for fill, status in ((0.0, "empty, max FSM"), (0.5, "partial, max FSM"),
                         (0.99, "partial, max FSM"), (1.0, "full, max FSM")):
        ld = parse_loading(cond(tanks__WB1__fill=fill, tanks__WB1__free_surface="max"),
                           "l.json").resolve(tri)
        t = next(t for t in ld.tanks if t.name == "WB1")
        assert (t.fsm_t, t.status) == (wb.fsm_t, status), fill
        assert ld.fsm == wb.fsm_t
    ld = parse_loading(cond(tanks__WB1__fill=0.4, tanks__WB1__free_surface="none"),
                       "l.json").resolve(tri)
    assert ld.fsm == 0


def test_the_sample_loading_file():
    import os
    tri = synthetic_trimaran(tank_name="Ballast tank")
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for name in ("trimaran_ballast.toml", "trimaran_ballast.json"):
        ld = read_loading(os.path.join(here, "samples", "loading", name)).resolve(tri)
        assert ld.mass == pytest.approx(1400 + 1.025 * tri.tanks[0].volume() / 2, rel=1e-12)
        assert ld.method == "fsm"


# ---- stability with fluids -----------------------------------------------------------

def test_fsm_load_raises_g_by_ggv(tri):
    ld = parse_loading(cond(), "l.json").resolve(tri, fsm_trim="level")
    load = ld.load("fsm")
    assert isinstance(load, FreeSurfaceCorrection) and load.trim == 0.0
    m, g = load.gravity(None)
    assert m == ld.mass
    np.testing.assert_allclose(g, ld.cog + [0, 0, ld.ggv], atol=1e-14)
    e = solve_equilibrium(tri, load)
    es = solve_equilibrium(tri, FixedWeight(ld.mass, ld.cog))
    # GM_eff = GM − GG_v (the solver's GM with G_v is the effective one).
    # (G_v changes the trim a little, and with it the waterplane: 1e-5.)
    assert e.gmt == pytest.approx(es.gmt - ld.ggv * math.cos(math.radians(e.trim)), rel=1e-5)


def test_fsm_fluids_at_the_equilibrium_trim(tri):
    """The default fsm_trim: the fluids and i_T at the trim the corrected condition floats at."""
    ld = parse_loading(cond(), "l.json").resolve(tri)
    assert ld.fsm_trim == "equilibrium"
    load = ld.load("fsm")
    assert load.equilibrium is not None
    assert load.trim == pytest.approx(load.equilibrium.trim, abs=1e-7)
    assert solve_equilibrium(tri, load).trim == pytest.approx(load.trim, abs=1e-7)
    # The fluid (in a cylinder along x) runs forward with a bow-down trim.
    wb0 = next(t for t in ld.tanks if t.name == "WB1")
    wb = next(t for t in load.loading.tanks if t.name == "WB1")
    assert load.trim > 0 and wb.upright.cog[0] > wb0.upright.cog[0]
    np.testing.assert_allclose(wb.upright.plane.normal, normal_from_angles(0.0, load.trim),
                               atol=1e-15)
    # A fixed number, and errors.
    assert parse_loading(cond(fluids={"fsm_trim": 0.5}), "l.json").resolve(tri).load().trim \
        == 0.5
    with pytest.raises(TrihydroError, match=r'\[fluids\] fsm_trim = "even": must be'):
        parse_loading(cond(fluids={"fsm_trim": "even"}), "l.json")


def test_fsm_and_shift_agree_at_small_angles(tri):
    ld = parse_loading(cond(items={}), "l.json").resolve(tri)        # symmetric: GZ(0) = 0
    heels = [0.0, 0.1, 0.2, 1.0, 2.0]
    a = gz_curve(tri, ld.load("fsm"), heels)
    b = gz_curve(tri, ld.load("shift"), heels)
    gm_eff = a.summary["gm0"]
    # The slope of the shift curve at 0 is GM_eff of the FSM method (first order) ...
    slope_b = b.summary["gm0_slope"]
    assert slope_b == pytest.approx(gm_eff, rel=1e-3)
    assert slope_b == pytest.approx(a.summary["gm0_slope"], rel=1e-5)
    # ... and so is the shift method's own GM (the free-surface matrix subtracted).
    assert b.summary["gm0"] == pytest.approx(gm_eff, rel=1e-5)
    for pa, pb in zip(a.points[1:], b.points[1:]):
        phi = math.radians(pa.heel)
        # They differ at second order, |GZ_a − GZ_b| = O(φ²) (the faceted tank's surface
        # width changes at first order off the upright, and the fluid also runs fore and
        # aft with the trim): here less than 1 % of GM_eff·φ².
        assert abs(pa.gz - pb.gz) <= 0.01 * gm_eff * phi * phi
    # Without the correction GZ is clearly larger: the agreement is not trivial.
    c = gz_curve(tri, FixedWeight(ld.mass, ld.cog), heels)
    assert c.points[-1].gz - a.points[-1].gz == pytest.approx(
        ld.ggv * math.sin(math.radians(2.0)), rel=1e-3)


def test_mass_conserved_at_every_attitude_of_a_gz_run(tri):
    ld = parse_loading(cond(tanks__WB1__fill=0.35), "l.json").resolve(tri)
    load = FluidShift(ld, record=True)
    g = gz_curve(tri, load, np.arange(0.0, 61.0, 5.0))
    assert len(load.history) > 13
    wb = next(t for t in ld.tanks if t.name == "WB1")
    for k, states in load.history:
        for st in states:
            assert st.mass == pytest.approx(wb.mass, rel=1e-9)
            # The free surface is parallel to the sea's waterplane.
            np.testing.assert_allclose(st.plane.normal, k / np.linalg.norm(k), atol=1e-14)
    for p in g.points:
        assert p.displacement == pytest.approx(ld.mass, rel=1e-8)
    # The fluid moves to the low side at heel: its centre follows the heel.
    assert g.points[-1].cog[1] < -0.1
    # The free surface at the last heel, for drawing: one loop in the surface plane.
    st = load.states(g.points[-1].plane, segments=True)[0]
    loops = st.loops()
    assert len(loops) == 1 and np.allclose(st.plane.heights(loops[0]), 0.0, atol=1e-9)


def test_equilibrium_iterates_the_fluid_with_the_attitude(tri2):
    """An off-centre tank lists the ship; both methods agree on the small list angle."""
    d = cond(tanks__FO_P={"fill": 0.6, "fluid": "fuel oil"}, tanks__WB1__fill=0.4)
    ld = parse_loading(d, "l.json").resolve(tri2)
    ea = solve_equilibrium(tri2, ld.load("fsm"))
    sh = FluidShift(ld, record=True)
    eb = solve_equilibrium(tri2, sh)
    assert ea.heel > 0.01 or ea.heel < -0.01
    assert eb.heel == pytest.approx(ea.heel, rel=2e-3)
    assert eb.gmt == pytest.approx(ea.gmt, rel=1e-3)
    assert len(sh.history) >= 2          # gravity asked again as the attitude changed
    # At the equilibrium, B and the shifted G are on one vertical.
    k = eb.plane.normal
    r = eb.cob - eb.cog
    assert np.linalg.norm(r - (r @ k) * k) < 1e-6


def test_largest_free_surface_effect_near_half_full(tri):
    from trihydro.loading.studies import ballast_sweep
    ld = parse_loading(cond(items={}), "l.json").resolve(tri)
    rows = ballast_sweep(tri, ld, "WB1", [0.0, 0.2, 0.4, 0.5, 0.6, 0.8, 1.0])
    ggv = [r["ggv"] for r in rows]
    assert rows[int(np.argmax(ggv))]["fill"] == pytest.approx(50.0)
    assert rows[0]["ggv"] == rows[-1]["ggv"] == 0.0
    assert rows[0]["sinkage"] == 0.0 and rows[-1]["sinkage"] > 0.3
    for r in rows:
        assert r["gm"] - r["gm_eff"] == pytest.approx(r["ggv"], abs=1e-12)
        assert r["kg_v"] - r["vcg"] == pytest.approx(r["ggv"], abs=1e-12)


OVERFLOW = """[lightship]
mass = 1400.0
cog = [35.78, 0.0, 7.50]
[items.a]
mass = MASS
cog = [X, 0, 1]
[items.b]
mass = MASS
cog = [X, 0, 1]
"""


@pytest.mark.parametrize("mass, x, message", [
    ("1.7e308", "1", "m.toml: the total mass of the condition overflows (the light ship, "
                     "items and tanks add up to more than 1.8e+308 t): check the masses"),
    ("1e300", "1e10", "m.toml: the moments of the condition's masses (mass × centre, t·m) or "
                      "its free-surface moments overflow: check the masses (total 2e+300 t)"),
    ("1e30", "1", "m.toml: the condition (in the densest water accepted, 25 t/m³): the body "
                  "sinks: the mass 2e+30 t is not less than the fully submerged"),
])
def test_masses_that_overflow_or_sink_in_any_water(tmp_path, mass, x, message):
    # Before: numpy overflow warnings, then "cog (nan, 0, nan)", or with
    # --allow-outside-cog a listing of "displacement inf t"; 1e30 t was listed as is.
    from conftest import run_cli as run
    import os
    p = write(tmp_path, "m.toml", OVERFLOW.replace("MASS", mass).replace("X", x))
    model = os.path.join(os.path.dirname(__file__), "..", "samples", "trimaran.3dm")
    import warnings
    for extra in ((), ("--allow-outside-cog",)):
        with warnings.catch_warnings():
            warnings.simplefilter("error")          # run_cli is in this process
            r = run("loading", model, "--loading", p, *extra)
        assert r.returncode == 2 and "Warning" not in r.stderr, r.stderr
        assert r.stderr.startswith("trihydro: error: " + message), r.stderr
        assert r.stderr.count("\n") == 1


def test_a_condition_that_sinks_in_sea_water_is_noted(tri):
    from trihydro.stability.equilibrium import body_volume
    full = 1.025 * body_volume(tri)
    ld = parse_loading(cond(items__crew__mass=full, tanks__WB1__fill=0.4), "l.json"
                       ).resolve(tri)
    assert any("l.json: the condition's mass" in n and "it sinks in sea water" in n
               for n in ld.notes)


def _ship_with(*tanks):
    hull = Component("h", "hull", *shapes.box(100.0, 10.0, 10.0))
    return Body([hull] + [Component(n, "tank", *shapes.box(10.0, 4.0, 2.0, origin=o))
                          for n, o in tanks], source="ship.json")


def test_filling_a_tank_outside_the_hull_or_two_that_overlap_is_an_error():
    # Before: no word; the fluid of a tank at x = 200 m was weighed where no ship is, and
    # the common volume of two overlapping tanks twice.
    base = {"lightship": {"mass": 2000.0, "cog": [50.0, 0.0, 3.0]}}
    out = _ship_with(("T", (200.0, 0.0, 1.0)))
    with pytest.raises(TrihydroError) as e:
        parse_loading(dict(base, tanks={"T": {"fill": 0.5, "density": 1.0}}), "l.json"
                      ).resolve(out)
    assert str(e.value) == ("l.json: [tanks.T]: the tank lies wholly outside the hulls of the "
                            "model ship.json (80 m³): its fluid would not be in the ship")
    parse_loading(dict(base, tanks={"T": {"fill": 0.0, "density": 1.0}}), "l.json"
                  ).resolve(out)                              # empty: nothing wrong
    two = _ship_with(("A", (10.0, 0.0, 1.0)), ("B", (15.0, 0.0, 1.0)))
    with pytest.raises(TrihydroError) as e:
        parse_loading(dict(base, tanks={"A": {"fill": 0.5, "density": 1.0},
                                        "B": {"fill": 0.2, "density": 1.0}}), "l.json"
                      ).resolve(two)
    assert str(e.value) == ('l.json: [tanks.B]: tanks "A" and "B" of the model ship.json '
                            'overlap (about 40 m³ lies in both) and both hold fluid: the '
                            'fluid there would count twice; fill only one of them')
    parse_loading(dict(base, tanks={"A": {"fill": 0.5, "density": 1.0}}), "l.json"
                  ).resolve(two)


def test_keyword_values_are_read_in_any_case():
    # One rule for the file's keywords: "SHIFT" and " Max " as "Level" always were.
    a = parse_loading(cond(fluids={"method": "SHIFT", "fsm_trim": "Level"},
                           tanks__WB1__free_surface=" Max "), "l.json")
    b = parse_loading(cond(fluids={"method": "shift", "fsm_trim": "level"},
                           tanks__WB1__free_surface="max"), "l.json")
    assert (a.method, a.fsm_trim) == (b.method, b.fsm_trim) == ("shift", "level")
    assert [t.free_surface for t in a.tanks] == [t.free_surface for t in b.tanks]
    assert "max" in [t.free_surface for t in a.tanks]
    with pytest.raises(TrihydroError, match=r"method"):
        parse_loading(cond(fluids={"method": "shifty"}), "l.json")


def test_fsm_at_the_equilibrium_trim_notes_only_the_kept_equilibrium(caplog):
    """The fixed-point passes of fsm_trim = "equilibrium" each solve an equilibrium; only
    the one kept says its notes (findingsC F30: a capsize noted at every pass's trim)."""
    body = Body([Component("hull", "hull", *shapes.box(20, 8, 4, origin=(0, -4, 0))),
                 Component("WB", "tank", *shapes.box(10, 6, 2, origin=(5, -3, 0.5)),
                           density=1.025)])
    d = {"lightship": {"mass": 300.0, "cog": [12.0, 0.0, 12.0]}, "tanks": {"WB": {"fill": 0.5}}}
    caplog.clear()
    with caplog.at_level("WARNING", logger="trihydro"):
        load = parse_loading(d, "l.json").resolve(body).load("fsm")
    said = [r.getMessage() for r in caplog.records if "is capsized" in r.getMessage()]
    heel, trim = load.equilibrium.heel, load.equilibrium.trim
    assert len(said) == 1
    assert "heel %.4f deg, trim %.4f deg" % (heel, trim) in said[0]


def test_many_items_check_the_model_box_once_and_have_a_budget(tmp_path, monkeypatch):
    """G15g: each item's centre of gravity recomputed the model's bounding box (20 000 items
    25 s on the trimaran); it is computed once per vertex array. More items than
    limits.MAX_ITEMS are refused, naming the file."""
    import trihydro.stability.loads as loads
    from trihydro.limits import MAX_ITEMS
    calls = []

    class CountingNumpy:                    # counts the box's reductions over the vertices
        def __getattr__(self, name):
            return getattr(np, name)

        def asarray(self, a, *args, **kw):
            if a is body.vertices:
                calls.append(1)
            return np.asarray(a, *args, **kw)

    body = Body([Component("box", "hull", *shapes.box(10.0, 4.0, 3.0))])
    monkeypatch.setattr(loads, "np", CountingNumpy())
    for _ in range(3):
        assert loads.far_outside(body, (5.0, 0.0, 1.0), "item") is None
    assert len(calls) == 1, calls
    assert "lies" in loads.far_outside(body, (5.0, 0.0, 1e4), "item")
    body.vertices = np.asarray(body.vertices) + 100.0          # a new array: a new box
    assert loads.far_outside(body, (105.0, 100.0, 101.0), "item") is None
    monkeypatch.undo()
    text = ("[lightship]\nmass = 1400\ncog = [35.78, 0, 7.5]\n"
            + "".join('[[items]]\nname = "i%d"\nmass = 0.001\ncog = [30, 0, 5]\n' % i
                      for i in range(MAX_ITEMS + 1)))
    p = write(tmp_path, "many.toml", text)
    with pytest.raises(TrihydroError) as e:
        read_loading(p)
    assert str(e.value) == ("many.toml, line 4: [items]: %d items, more than the limit of %d "
                            "(a condition lists tens to hundreds: group small ones into one "
                            "item)" % (MAX_ITEMS + 1, MAX_ITEMS))
