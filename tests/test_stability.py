"""GZ curves and KN cross curves against closed forms, symmetry and an independent check.

Tolerances: the solver's (|ρV − m|/m ≤ TOL_FORCE, trimming lever ≤ TOL_LEVER·L), which bound
GZ to about TOL_FORCE × breadth on a body whose geometry is exact (a box); and the faceting
order on curved bodies, shown by the error at two or three resolutions.
"""
import math

import numpy as np
import pytest

from conftest import make_body, slope
from test_equilibrium import RHO, body_of, independent, rotation, semisub, trimaran
from trihydro import TrihydroError
from trihydro.geometry import shapes
from trihydro.stability.criteria import area_under, evaluate, load_criteria
from trihydro.stability.equilibrium import TOL_FORCE, TOL_LEVER, equilibrium
from trihydro.stability.gz import gz_curve_mass
from trihydro.stability.kn import kn_curves, upright_lcb
from trihydro.stability.openings import deck_edge_points, immersion_angle, read_points

DEG = math.pi / 180


# ---- closed forms -----------------------------------------------------------------------

def _sphere_errors(n, heels):
    R, zc, zg = 3.0, 3.0, 2.0
    b = make_body(shapes.sphere(R, (0.0, 0.0, zc), n=n))
    r = gz_curve_mass(b, RHO * 0.45 * b.volume(), (0.0, 0.0, zg), heels)
    return np.array([p.gz - (zc - zg) * math.sin(p.heel * DEG) for p in r.points]), r


@pytest.mark.slow
def test_sphere_gz_closed_form_second_order():
    # GZ = (z_C − z_G) sin φ at every heel, 0° to 180° and negative: the faceting error
    # falls as n⁻² (a UV sphere's radius varies from pole to equator as (π/n)²).
    heels = np.arange(-180.0, 180.1, 5.0)
    errs = []
    for n in (16, 32, 64):
        e, r = _sphere_errors(n, heels)
        errs.append(np.abs(e).max())
        assert np.abs(e).max() <= 3.0 * (math.pi / n) ** 2
        assert all(p.residual["force"] <= TOL_FORCE for p in r.points)
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.15)
    assert errs[1] / errs[2] == pytest.approx(4.0, rel=0.1)
    assert slope([16, 32, 64], errs) == pytest.approx(2.0, abs=0.1)


def test_horizontal_cylinder_gz_closed_form():
    # Heeled about its axis a prism of a regular n-gon has GZ = (z_C − z_G) sin φ up to a
    # ripple of period 360°/n whose amplitude falls as n⁻³ (the mean radius error, n⁻²,
    # does not tilt B off the vertical through C). Shown at three resolutions.
    R, zg = 3.0, 1.5
    heels = np.arange(0.0, 180.1, 1.0)
    errs = []
    for n in (16, 32, 64):
        b = make_body(shapes.cylinder(R, 20.0, "x", (10.0, 0.0, R), n=n))
        r = gz_curve_mass(b, RHO * 0.5 * b.volume(), (10.0, 0.0, zg), heels)
        e = np.array([p.gz - (R - zg) * math.sin(p.heel * DEG) for p in r.points])
        errs.append(np.abs(e).max())
        assert np.abs(e).max() <= R * (2 * math.pi / n) ** 3
        for p in r.points:                 # level, to the trimming-lever tolerance
            assert abs(p.trim) <= math.degrees(TOL_LEVER * b.length / p.gml)
    assert slope([16, 32, 64], errs) == pytest.approx(3.0, abs=0.1)


def test_wall_sided_box_exact_until_deck_edge_or_bilge():
    L, B, D, T, KG = 20.0, 6.0, 4.0, 1.5, 2.0
    BM = B ** 2 / (12 * T)
    GM = T / 2 + BM - KG
    limit = math.degrees(min(math.atan(T / (B / 2)), math.atan((D - T) / (B / 2))))
    heels = np.concatenate([np.arange(-25.0, 25.1, 2.5), [limit]])
    r = gz_curve_mass(make_body(shapes.box(L, B, D)), RHO * L * B * T, (L / 2, 0.0, KG), heels)
    for p in r.points:
        phi = p.heel * DEG
        exact = math.sin(phi) * (GM + 0.5 * BM * math.tan(phi) ** 2)
        assert p.gz == pytest.approx(exact, abs=TOL_FORCE * B)
        assert p.kn == pytest.approx(exact + KG * math.sin(phi), abs=TOL_FORCE * B)
        assert abs(p.trim) < 1e-12 and p.residual["force"] <= TOL_FORCE
    assert r.summary["gm0"] == pytest.approx(GM, rel=1e-12)


def test_box_gz_period_180_and_symmetry():
    # A box with G at the centre of its section is the same body upside down:
    # GZ(φ + 180°) = GZ(φ), and with GZ(−φ) = −GZ(φ), GZ(180° − φ) = −GZ(φ).
    L, B, D = 20.0, 6.0, 4.0
    heels = np.arange(-180.0, 180.1, 7.5)
    r = gz_curve_mass(make_body(shapes.box(L, B, D)), RHO * L * B * 1.3, (L / 2, 0.0, D / 2),
                      heels)
    gz = dict(zip(r.heel.tolist(), r.gz.tolist()))
    for h in heels[(heels >= 0)]:
        assert gz[-h] == pytest.approx(-gz[h], abs=TOL_FORCE * B)
        if h > 0:
            assert gz[180 - h] == pytest.approx(-gz[h], abs=TOL_FORCE * B)
    assert abs(gz[180.0]) < TOL_FORCE * B


def test_symmetric_hull_gz_is_odd():
    b = make_body(shapes.wigley(nx=60, nz=16))
    heels = np.arange(-90.0, 90.1, 5.0)
    r = gz_curve_mass(b, 2500.0, (50.0, 0.0, 4.5), heels)
    gz = dict(zip(r.heel.tolist(), r.gz.tolist()))
    trim = dict(zip(r.heel.tolist(), [p.trim for p in r.points]))
    for h in heels[heels > 0]:
        assert gz[-h] == pytest.approx(-gz[h], abs=TOL_LEVER * b.length)
        assert trim[-h] == pytest.approx(trim[h], abs=1e-6)
    assert abs(gz[0.0]) < TOL_LEVER * b.length


# ---- independent checks ----------------------------------------------------------------

def test_trimaran_gz_through_side_hull_touchdown():
    parts = trimaran()
    body = body_of(parts)
    m = RHO * 4 / 9 * 100 * 8 * 5 * 0.8
    G = np.array([50.0, 0.0, 3.0])
    heels = np.arange(0.0, 60.1, 2.5)
    r = gz_curve_mass(body, m, G, heels)
    touch = None
    for p in r.points:
        V, Bc = independent(parts, p.plane)
        assert abs(RHO * V - m) / m <= TOL_FORCE + 1e-11
        e1, e2, k = p.plane.frame()
        assert abs((Bc - G) @ e1) <= TOL_LEVER * body.length + 1e-9      # no trim moment
        assert p.gz == pytest.approx((G - Bc) @ e2, abs=1e-9)
        wet = p.plane.heights(parts[1][1][0]).min() < 0               # starboard hull
        if wet and touch is None:
            touch = p.heel
    assert touch is not None and 2.5 <= touch <= 20.0
    # The side hull's waterplane stiffens the curve: the slope jumps up at touchdown.
    g = r.gz
    i = int(np.nonzero(r.heel == touch)[0][0])
    before = (g[i - 1] - g[i - 2]) / 2.5
    after = (g[i + 1] - g[i]) / 2.5
    assert after > 2 * before


def test_step_bottom_gz_converges_through_jumps():
    parts = [("fore", shapes.box(30.0, 6.0, 6.0, origin=(10.0, 0.0, 0.0), n=(3, 1, 1))),
             ("aft", shapes.box(10.0, 6.0, 4.0, origin=(0.0, 0.0, 2.0), n=(1, 1, 1)))]
    body = body_of(parts)
    m, G = RHO * 30 * 6 * 2.0, np.array([23.0, 0.0, 2.5])
    r = gz_curve_mass(body, m, G, np.arange(-60.0, 60.1, 5.0))
    for p in r.points:
        V, Bc = independent(parts, p.plane)
        assert abs(RHO * V - m) / m <= TOL_FORCE + 1e-11
        assert abs((Bc - G) @ p.plane.frame()[0]) <= TOL_LEVER * body.length + 1e-9


def test_semisub_gz_takes_the_stable_trim():
    # On its side the semi-submersible's level trim becomes unstable (a pitchfork): the
    # free-trim GZ takes the stable trim, with a note; every point checks independently.
    parts = semisub()
    m = RHO * (2 * 60 * 8 * 6 + 4 * math.pi * 16 * 10.0)
    G = np.array([30.0, 0.0, 8.0])
    for tf in (None, lambda v: (v - [30.0, 0.0, 15.0]) @ rotation([0.3, 0.2, 0.4]).T
               + [30.0, 0.0, 15.0]):
        body = body_of(parts, tf)
        g = G if tf is None else tf(G[None])[0]
        r = gz_curve_mass(body, m, g, np.arange(0.0, 180.1, 15.0))
        for p in r.points:
            assert p.gml > 0
            V, Bc = independent(parts, p.plane, tf)
            assert abs(RHO * V - m) / m <= TOL_FORCE + 1e-11
            e1, e2, k = p.plane.frame()
            assert abs((Bc - g) @ e1) <= TOL_LEVER * body.length + 1e-9
            assert p.gz == pytest.approx((g - Bc) @ e2, abs=1e-9)
        if tf is None:
            assert any("stable trim was taken" in n for n in r.notes)


def test_fixed_trim():
    b = make_body(shapes.wigley(nx=60, nz=16))
    m, G = 2500.0, (45.0, 0.0, 4.5)
    eq = equilibrium(b, m, G)
    free = gz_curve_mass(b, m, G, [0, 20, 40])
    fixed = gz_curve_mass(b, m, G, [0, 20, 40], fixed_trim="equilibrium")
    assert free.points[0].trim == pytest.approx(eq.trim, abs=1e-6)
    assert all(p.trim == pytest.approx(eq.trim, abs=1e-12) for p in fixed.points)
    assert fixed.points[2].residual["moment"] > 1e-4          # a trimming moment remains
    level = gz_curve_mass(b, m, G, [10], fixed_trim=0.0)
    assert level.points[0].trim == 0.0
    with pytest.raises(TrihydroError, match="fixed trim must lie within"):
        gz_curve_mass(b, m, G, [10], fixed_trim=95.0)
    for bad in (True, False, "fixed"):                  # True is no trim of 1 deg
        with pytest.raises(TrihydroError, match="fixed_trim must be None, 'equilibrium' or"):
            gz_curve_mass(b, m, G, [10], fixed_trim=bad)



def test_a_trim_held_off_equilibrium_takes_its_gm_from_the_curve():
    """A box (G over its LCB: level when free) held at 1° by the stern: the trimming lever
    (B − G)·e1 = −3.62 m tilts into the heeling plane, the curve rises about 6 % faster
    than GM_T = 1.052 m says. GM0 is the curve's own slope (a note says why), which a
    finite difference of the exact curve confirms; at the equilibrium trim nothing
    changes."""
    b = make_body(shapes.box(100, 10, 10))
    m, G = 4100.0, (50.0, 0.0, 3.0)
    held = gz_curve_mass(b, m, G, [0, 10], fixed_trim=-1.0)
    s = held.summary
    assert s["gm_upright"] == pytest.approx(1.0521, abs=1e-4)
    h = 1e-3
    fd = gz_curve_mass(b, m, G, [-h, h], fixed_trim=-1.0)
    slope = (fd.points[1].gz - fd.points[0].gz) / math.radians(2 * h)
    assert s["gm0"] == s["gm0_slope"] == pytest.approx(slope, rel=1e-6)
    assert s["gm0"] == pytest.approx(1.1151, abs=1e-4)
    said = [n for n in held.notes if n.startswith("trim held at -1 deg")]
    assert said and "turn bow down" in said[0] and "not the hydrostatic GM_T 1.0521" in said[0]
    assert not any("kink" in n for n in held.notes)
    level = gz_curve_mass(b, m, G, [0, 10], fixed_trim="equilibrium")
    assert level.summary["gm0"] == level.summary["gm_upright"]
    assert not any(n.startswith("trim held at") for n in level.notes)

# ---- deck edge, downflooding, summary -------------------------------------------------

def test_deck_edge_and_downflooding_angles():
    # A box with the deck edge immersing before the bilge emerges: the waterline pivots
    # about the centreline at T, so a point (y, z) on the low side immerses at
    # tan φ = (z − T)/(−y); the deck edge at atan((D − T)/(B/2)).
    L, B, D, T = 20.0, 10.0, 4.0, 3.0
    body = make_body(shapes.box(L, B, D, n=(4, 2, 2)))
    pts, owner = deck_edge_points(body)
    assert len(pts) == 2 * 5 and np.all(pts[:, 2] == D)
    assert set(np.abs(pts[:, 1])) == {B / 2}
    vent = ("vent", np.array([12.0, -3.0, 3.45]))
    heels = np.arange(0.0, 25.1, 0.5)
    r = gz_curve_mass(body, RHO * L * B * T, (L / 2, 0.0, 2.0), heels,
                      downflooding=[vent, ("mast", np.array([10.0, 0.0, 20.0]))])

    def bound(y, z, h):
        # Linear interpolation of s(φ) = y sin φ + (z − T) cos φ between samples h apart:
        # error in φ at most h² max|s''| / (8 |s'|).
        phi = math.atan((z - T) / -y)
        s1 = abs(y * math.cos(phi) - (z - T) * math.sin(phi))
        return (h * DEG) ** 2 * math.hypot(y, z - T) / (8 * s1) / DEG

    td = math.degrees(math.atan((D - T) / (B / 2)))
    assert r.summary["theta_d"] == pytest.approx(td, abs=bound(-B / 2, D, 0.5))
    tf = math.degrees(math.atan(0.45 / 3.0))
    assert tf < td                           # still wall-sided there
    assert r.summary["theta_f"] == pytest.approx(tf, abs=bound(-3.0, 3.45, 0.5))
    assert r.summary["theta_f_point"] == "vent"
    for p in r.points:
        assert p.deck_edge_immersed == (p.heel > td)
        assert p.downflooding == (["vent"] if p.heel > tf else [])
    assert r.summary["area_theta_f"] == pytest.approx(
        area_under(r.heel, r.gz, 0, r.summary["theta_f"]), rel=1e-12)


def test_summary_figures_and_dynamic_stability():
    b = make_body(shapes.wigley(nx=60, nz=16))
    r = gz_curve_mass(b, 2500.0, (50.0, 0.0, 4.5), np.arange(-10.0, 90.1, 2.5))
    s = r.summary
    pos = r.heel >= 0
    h, g = r.heel[pos], r.gz[pos]
    assert s["area_30"] == pytest.approx(area_under(h, g, 0, 30), rel=1e-12)
    assert s["area_40"] == pytest.approx(area_under(h, g, 0, 40), rel=1e-12)
    assert s["gz_max"] == pytest.approx(g.max()) and s["theta_max"] == h[np.argmax(g)]
    dyn = np.array([p.dynamic for p in r.points])
    for p in r.points:
        assert p.dynamic == pytest.approx(area_under(r.heel, r.gz, 0, p.heel), abs=1e-14)
    assert np.all(dyn >= -1e-15)                           # GZ is odd: area up from 0
    # GM0 from the hydrostatics agrees with the slope of the curve at 0 (sampling error).
    assert s["gm0_slope"] == pytest.approx(s["gm0"], rel=0.01)
    assert s["theta_v"] is None and s["theta_f"] is None
    curve = r.curve()
    assert curve.gm0 == s["gm0"] and curve.theta_d == s["theta_d"]


def test_free_trim_curve_costs_about_two_evaluations_a_heel():
    # G 4 m aft of the LCB: the upright trims by 1.7 deg. The first full Newton step of
    # the trim raises the volume's residual at second order (the rotation about F), far
    # above its 1e-9 tolerance; corrected once in offset it is taken, not halved (5
    # iterations without). The curve's 37 heels then cost about two evaluations each,
    # the slope check's two solves one each; every point within the tolerances. The deck
    # edge's immersion, refined on the curve, costs its own few solves on top.
    b = make_body(shapes.wigley(nx=60, nz=16))
    r = gz_curve_mass(b, 2500.0, (46.0, 0.0, 4.5), np.arange(0.0, 90.1, 2.5),
                      deck_edge=None)
    assert r.upright.trim == pytest.approx(-1.70657, abs=1e-4)
    assert r.upright.iterations <= 3
    assert r.summary["evaluations"] <= 2.35 * 37
    with_deck = gz_curve_mass(b, 2500.0, (46.0, 0.0, 4.5), np.arange(0.0, 90.1, 2.5))
    assert with_deck.summary["evaluations"] <= r.summary["evaluations"] + 10
    assert r.summary["gm0_slope"] == pytest.approx(r.summary["gm0"], rel=1e-3)
    for p in r.curve_points:
        assert p.residual["force"] <= TOL_FORCE and p.residual["moment"] <= TOL_LEVER * b.length


def test_no_gm_warning_for_a_coarse_grid_only_for_a_kink():
    # A box whose GZ is strongly curved at 0 (GM small, BM large) sampled coarsely: the
    # grid cannot change GM (from the hydrostatics) nor the exact slope beside 0, so no
    # warning; the slope reported is the exact one.
    L, B, D, T = 20.0, 10.0, 8.0, 2.0
    BM = B ** 2 / (12 * T)
    KG = T / 2 + BM - 0.05
    r = gz_curve_mass(make_body(shapes.box(L, B, D)), RHO * L * B * T, (L / 2, 0, KG),
                      [0, 10, 20])
    assert not any("kink" in n or "slope" in n for n in r.notes)
    assert r.summary["gm0_slope"] == pytest.approx(0.05, rel=1e-3)
    # Freeboard zero: the deck edge goes under at once, the waterplane halves, and the
    # exact curve beside 0 leaves the upright GM: a real kink, said once.
    T = D * (1 - 1e-6)
    r = gz_curve_mass(make_body(shapes.box(L, B, D)), RHO * L * B * T, (L / 2, 0, 1.0),
                      [0, 10, 20])
    assert sum("kink" in n for n in r.notes) == 1


def test_read_points_formats(tmp_path):
    (tmp_path / "p.csv").write_text("name,x,y,z\nvent,1,2,3\n4,5,6\n")
    (tmp_path / "p.json").write_text('[{"name": "a", "x": 1, "y": 2, "z": 3}, [4, 5, 6]]')
    (tmp_path / "q.json").write_text('{"points": {"a": [1, 2, 3]}}')
    (tmp_path / "p.toml").write_text('[[point]]\nname = "a"\nposition = [1, 2, 3]\n'
                                     '[[point]]\nx = 4\ny = 5\nz = 6\n')
    for f in ("p.csv", "p.json", "p.toml"):
        pts = read_points(str(tmp_path / f))
        assert [n for n, _ in pts][0] in ("vent", "a") and len(pts) == 2
        np.testing.assert_array_equal(pts[1][1], [4, 5, 6])
    assert read_points(str(tmp_path / "q.json"))[0][0] == "a"
    (tmp_path / "bad.csv").write_text("name,x,y,z\nvent,1,2\n")
    with pytest.raises(TrihydroError, match=r"bad\.csv: line 2"):
        read_points(str(tmp_path / "bad.csv"))
    with pytest.raises(TrihydroError, match="no such file"):
        read_points(str(tmp_path / "none.csv"))


def test_immersion_angle():
    assert immersion_angle([0, 10, 20], [1.0, 0.5, -0.5]) == pytest.approx(15.0)
    assert immersion_angle([0, 10], [-1.0, -2.0]) == 0.0
    assert immersion_angle([0, 10], [1.0, 2.0]) is None
    assert immersion_angle([0, 10, 20], np.array([[1, 1], [1, -1], [-1, -1]])) == 5.0


# ---- KN ---------------------------------------------------------------------------------

def test_kn_cross_curves():
    b = make_body(shapes.wigley(nx=60, nz=16))
    heels = np.arange(0.0, 90.1, 15.0)
    masses = [1000.0, 2000.0, 3000.0]
    kn = kn_curves(b, masses, heels)
    assert kn.kn.shape == (3, len(heels))
    for i, m in enumerate(masses):
        xg = upright_lcb(b, m)
        assert kn.lcg[i] == pytest.approx(xg)
        r = gz_curve_mass(b, m, (xg, 0.0, 0.0), heels)
        np.testing.assert_allclose(kn.kn[i], r.gz, atol=1e-12)
        assert abs(kn.trim[i, 0]) < 1e-6               # LCG = upright LCB: level at 0
    # KN from a GZ run with G above the baseline: KN = GZ + KG sin φ.
    r = gz_curve_mass(b, 2000.0, (kn.lcg[1], 0.0, 4.0), heels)
    np.testing.assert_allclose(r.kn, r.gz + 4.0 * np.sin(heels * DEG), atol=1e-12)


# ---- criteria wiring ---------------------------------------------------------------------

def test_criteria_pass_and_fail_where_expected():
    b = make_body(shapes.wigley(nx=60, nz=16))
    heels = np.arange(0.0, 90.1, 1.0)
    good = gz_curve_mass(b, 2500.0, (50.0, 0.0, 4.5), heels)
    res = evaluate(load_criteria(None), good.curve())
    by = {x.id: x for x in res}
    assert all(by[i].passed for i in ("area_0_30", "area_0_40", "area_30_40", "gz_30",
                                      "angle_gz_max", "gm0"))
    assert by["weather_phi0"].passed is None and res.passed is None   # no weather input
    assert by["area_0_30"].actual == pytest.approx(good.summary["area_30"], rel=1e-12)
    assert by["gm0"].actual == good.summary["gm0"]
    bad = gz_curve_mass(b, 2500.0, (50.0, 0.0, 5.0), heels)
    by = {x.id: x for x in evaluate(None, bad.curve())}
    assert by["gm0"].passed is False and by["area_0_30"].passed is False
    # θf below 40° limits the 0–40 area: a vent low on the side.
    vented = gz_curve_mass(b, 2500.0, (50.0, 0.0, 4.5), heels,
                           downflooding=[("vent", np.array([50.0, -4.9, 7.5]))])
    assert vented.summary["theta_f"] < 40
    by = {x.id: x for x in evaluate(None, vented.curve())}
    assert by["area_0_40"].details["to_deg"] == pytest.approx(vented.summary["theta_f"])


# ---- errors -----------------------------------------------------------------------------

def test_gz_errors():
    b = make_body(shapes.box(10.0, 4.0, 3.0))
    with pytest.raises(TrihydroError, match=r"within \[-180, 180\]"):
        gz_curve_mass(b, 60.0, (5, 0, 1), [0, 190])
    with pytest.raises(TrihydroError, match="the body sinks"):
        gz_curve_mass(b, 200.0, (5, 0, 1), [0, 10])
    with pytest.raises(TrihydroError, match="mass must be positive"):
        gz_curve_mass(b, 0.0, (5, 0, 1), [0, 10])
    with pytest.raises(TrihydroError, match="at least one heel"):
        gz_curve_mass(b, 60.0, (5, 0, 1), [])
    with pytest.raises(TrihydroError, match="KN mass: the body sinks"):
        kn_curves(b, [10.0, 500.0], [0, 10])


def test_open_hull_under_water_at_large_heel_is_an_error():
    v, f = shapes.box(10.0, 4.0, 3.0)
    top = v[f][:, :, 2].min(axis=1) == 3.0          # drop the deck: an open-topped box
    body = make_body((v, f[~top]))
    r = gz_curve_mass(body, RHO * 40 * 1.0, (5, 0, 1.0), [0, 10])
    assert len(r.points) == 2
    with pytest.raises(TrihydroError, match="at heel 60 deg.*open edges are under"):
        gz_curve_mass(body, RHO * 40 * 1.0, (5, 0, 1.0), [0, 30, 60])


def test_deck_edge_of_the_trimaran_sample_is_its_sheer():
    """Bands that hold only raked-stem points are not taken for the deck edge."""
    import os
    from trihydro import load
    from trihydro.stability.openings import deck_edge_points
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    body = load(os.path.join(root, "samples", "trimaran.3dm"))
    pts, owner = deck_edge_points(body)
    for i, comp in enumerate(body.hulls):
        top = comp.vertices[:, 2].max()
        z = pts[owner == i, 2]
        # Every deck-edge point lies on the (flat) deck of its hull.
        assert z.min() >= top - 0.05 * np.ptp(comp.vertices[:, 2]), comp.name


def test_openings_far_outside_the_model_are_refused(tmp_path):
    """A downflooding point, a deck-edge point or a damage opening beyond the model's box
    grown by its size (typed in mm, or in other axes) is refused, as a centre of gravity
    is: the infinite waterplane would still reach it at a plausible angle."""
    from trihydro.damage import solve
    from trihydro.damage.cases import DamageCase as Case
    from trihydro import Body, Component
    from trihydro.stability.gz import gz_curve
    from trihydro.stability.loads import FixedWeight
    hull = Component("h", "hull", *shapes.box(10, 4, 3))
    room = Component("R", "compartment", *shapes.box(2, 2, 1, origin=(4.0, 0.0, 0.5)))
    body = Body([hull, room], source="box.json")
    load = FixedWeight(41.0, [5.0, 0.0, 1.0])
    # The deck corner (5, -2, 3) typed in mm: a θf of 56.3 deg, not 48.4.
    with pytest.raises(TrihydroError) as e:
        gz_curve(body, load, [0, 30, 60], downflooding=[("vent", [5000.0, -2000.0, 3000.0])])
    assert str(e.value) == (
        'downflooding point "vent" (5000, -2000, 3000) m lies 4990 m outside the model\'s '
        "bounding box (x 0..10, y -2..2, z 0..3 m), more than the model's size (10 m): is it "
        "in mm? (in metres it would be (5, -2, 3)): it cannot be on the model; check its "
        "units and axes")
    with pytest.raises(TrihydroError, match=r'deck-edge point "2" \(500, -2, 3\) m lies 490 m'):
        gz_curve(body, load, [0, 30], deck_edge=[[5.0, -2.0, 3.0], [500.0, -2.0, 3.0]])
    with pytest.raises(TrihydroError, match=r'^opening "door" \(8000, -2000, 3000\) m lies'):
        solve(body, None, Case("c", ["R"]), openings=[("door", [8000.0, -2000.0, 3000.0])])
    # On the model (the deck corner itself): θf of the wall-sided box.
    r = gz_curve(body, load, np.arange(0.0, 61.0, 5.0), downflooding=[("vent", [5, -2, 3])])
    assert 45.0 < r.summary["theta_f"] < 50.0


@pytest.mark.parametrize("name,text,message", [
    ("p.toml", '[[point]]\nname = "v"\nx = 60\ny = -4\nz = 3.5\nposition = [60, -4, 12]\n',
     'p.toml: point 1 ("v"): gives both position and x, y, z; give one'),
    ("p.json", '[{"name": "v", "x": 60, "y": -4, "z": 3.5, "position": [60, -4, 12]}]',
     'p.json: point 1 ("v"): gives both position and x, y, z; give one'),
    ("p.json", '[{"name": "v", "x": 60, "y": -4, "zz": 3.5}]',
     'p.json: point 1 ("v"): unknown key "zz"'),
    ("p.json", '{"points": [[60, -4, 3.5]], "other": 1}',
     'p.json: unknown key "other" beside "points"'),
])
def test_a_points_file_refuses_contradictions_and_unknown_keys(tmp_path, name, text, message):
    from trihydro.stability.openings import read_points
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(TrihydroError) as e:
        read_points(str(p))
    assert message in str(e.value)


@pytest.mark.parametrize("name,text,message", [
    # A malformed first row was dropped as a "header": the vent vanished from θf.
    ("p1.csv", "vent,60,-4\nER,50,0,7\n", "p1.csv: line 1: expected name,x,y,z or x,y,z"),
    ("p2.json", '{"vent": [60, -4, 6.5], "vent": [10, 0, 12]}',
     'p2.json: JSON: duplicate key "vent" in one object'),
    ("p7.json", '[{"name": "vent", "position": [60, -4, 6.5]}, {"name": "vent", "x": 10, '
     '"y": 0, "z": 12}]', 'p7.json: point 1 and point 2 are both named "vent"'),
    ("p8.csv", "vent,60,-4,6.5\nER,50,0,7\nvent,10,0,12\n",
     'p8.csv: line 1 and line 3 are both named "vent"'),
    ("p6.json", '[{"name": "vent", "x": 60, "y": -4, "z": true}]',
     'p6.json: point 1 ("vent"): expected three coordinates x, y, z (got [60, -4, True])'),
    ("p9.json", '{"vent": [60, "-4", 6.5]}',
     "p9.json: point 1 (\"vent\"): expected three coordinates x, y, z (got [60, '-4', 6.5])"),
])
def test_a_points_file_refuses_bad_rows_duplicate_names_and_booleans(tmp_path, name, text,
                                                                       message):
    """G9: a bad first row is an error (not a header), a name given twice is an error naming
    both places, a boolean or a text is no coordinate."""
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(TrihydroError) as e:
        read_points(str(p))
    assert message in str(e.value)


def test_a_points_header_after_a_comment_is_a_header(tmp_path):
    """G9: the header is the first row without a number, after comments too (it was an
    error on line 2)."""
    p = tmp_path / "p4.csv"
    p.write_text("# openings of the trimaran\nname,x,y,z\nvent,60,-4,6.5\n")
    (n, xyz), = read_points(str(p))
    assert n == "vent" and xyz.tolist() == [60.0, -4.0, 6.5]


@pytest.mark.parametrize("split", ["z", "x"])
def test_deck_edge_of_a_box_split_into_touching_parts_is_the_whole_ones(split):
    """The top of a lower part under an upper one, or the joint of two parts side by
    side, is inside the body: the deck edge, and θd, are those of the whole box."""
    from trihydro import Body, Component
    L, B, D, T = 20.0, 10.0, 4.0, 3.0
    whole = make_body(shapes.box(L, B, D, n=(4, 2, 2)))
    if split == "z":
        parts = [shapes.box(L, B, 1.5, n=(4, 2, 1)),
                 shapes.box(L, B, D - 1.5, origin=(0, 0, 1.5), n=(2, 3, 1))]
    else:
        parts = [shapes.box(7.0, B, D, n=(2, 2, 2)),
                 shapes.box(L - 7.0, B, D, origin=(7.0, 0, 0), n=(3, 2, 2))]
    body = Body([Component("a", "hull", *parts[0]), Component("b", "hull", *parts[1])])
    assert body.touching_parts == {(0, 1)}
    pts, _ = deck_edge_points(body)
    assert np.all(pts[:, 2] == D) and set(np.abs(pts[:, 1])) == {B / 2}
    heels = np.arange(0.0, 25.1, 0.5)
    r0 = gz_curve_mass(whole, RHO * L * B * T, (L / 2, 0.0, 2.0), heels)
    r1 = gz_curve_mass(body, RHO * L * B * T, (L / 2, 0.0, 2.0), heels)
    assert r1.summary["theta_d"] == pytest.approx(r0.summary["theta_d"], abs=1e-9)
    assert r0.summary["theta_d"] == pytest.approx(math.degrees(math.atan(1 / 5)), abs=0.01)


def test_deck_edge_beside_a_hull_part_standing_on_the_deck_is_kept():
    """A part standing on a flat deck (a deckhouse modelled as hull) covers only the
    deck under it: the deck's sheer beside it is still the deck edge."""
    from trihydro import Body, Component
    L, B, D = 20.0, 10.0, 4.0
    main = shapes.box(L, B, D, n=(20, 4, 2))
    house = shapes.box(6.0, 4.0, 2.0, origin=(7.0, 0.0, D), n=(2, 2, 1))
    body = Body([Component("hull", "hull", *main), Component("house", "hull", *house)])
    assert body.touching_parts == {(0, 1)}
    pts, owner = deck_edge_points(body)
    sheer = pts[owner == 0]
    assert np.all(sheer[:, 2] == D) and set(np.abs(sheer[:, 1])) == {B / 2}
    # The sheer at every station of the hull, the house's as well.
    assert set(sheer[:, 0]) == set(np.unique(main[0][:, 0]))


def _one_component(*meshes):
    """Meshes joined into one vertex/face list (one component, as an STL export)."""
    vs, fs, k = [], [], 0
    for v, f in meshes:
        vs.append(v)
        fs.append(np.asarray(f) + k)
        k += len(v)
    return np.concatenate(vs), np.concatenate(fs)


def _sections(vf, half_breadth):
    """A box mesh with each vertex's y scaled to ``half_breadth(z)`` / (B / 2)."""
    v, f = vf
    v = v.copy()
    v[:, 1] *= half_breadth(v[:, 2]) / 5.0
    return v, f


@pytest.mark.parametrize("case", ["coarse", "fine", "house", "house apart", "flare",
                                  "tumblehome"])
def test_deck_edge_is_the_sheer_line_whatever_the_mesh(case):
    """The deck edge is the outboard-most point of the deck at each station: the same
    however finely a wall-sided topside is meshed, not a deckhouse standing on the deck,
    the deck's corners of a flared or a tumblehome section; θd is refined on the curve
    (the same at any heel step) and, for the box, the exact atan((D − T)/(B/2))."""
    from trihydro import Body, Component
    L, B, D, T = 20.0, 10.0, 4.0, 3.0
    box = shapes.box(L, B, D, n=(4, 2, 2))
    house = shapes.box(L, 4.0, 2.0, origin=(0.0, 0.0, D), n=(3, 2, 1))
    half = B / 2
    if case == "fine":
        box = shapes.box(L, B, D, n=(40, 30, 28))
    elif case == "flare":
        box, half = _sections(shapes.box(L, B, D, n=(4, 2, 6)), lambda z: 5.0 + 0.3 * z), 6.2
    elif case == "tumblehome":
        box, half = _sections(shapes.box(L, B, D, n=(4, 2, 8)),
                              lambda z: 5.0 - 0.4 * np.maximum(z - 2.0, 0.0)), 4.2
    if case == "house":
        body = make_body(_one_component(box, house))
    elif case == "house apart":
        body = Body([Component("hull", "hull", *box), Component("house", "hull", *house)])
    else:
        body = make_body(box)
    pts, owner = deck_edge_points(body)
    sheer = pts[owner == 0]
    assert np.all(sheer[:, 2] == D) and set(np.abs(sheer[:, 1])) == {half}
    assert set(sheer[:, 0]) == set(np.unique(box[0][:, 0]))
    corners = np.array([[x, s * half, D] for x in (0.0, L) for s in (-1, 1)])
    for step in (5.0, 10.0):
        heels = np.arange(0.0, 40.1, step)
        # Floating at T: the section's area below T is 2 ∫ half(z) dz.
        mass = RHO * L * {"flare": 32.7, "tumblehome": 29.6}.get(case, B * T)
        r = gz_curve_mass(body, mass, (L / 2, 0.0, 2.0), heels)
        given = gz_curve_mass(body, mass, (L / 2, 0.0, 2.0), heels, deck_edge=corners)
        assert r.summary["theta_d"] == pytest.approx(given.summary["theta_d"], abs=1e-9)
        if case not in ("flare", "tumblehome"):
            td = math.degrees(math.atan((D - T) / (B / 2)))
            assert r.summary["theta_d"] == pytest.approx(td, abs=1e-7)


def test_a_point_as_deck_edge_and_as_opening_gives_one_angle():
    """θd is refined on the curve as θf is: the same point as the deck edge and as a
    downflooding point immerses at one angle, whatever the heel step."""
    body = make_body(shapes.box(10.0, 4.0, 3.0))
    corner = np.array([5.0, -2.0, 3.0])
    exact = math.degrees(math.atan(9 / 8))        # the tester's closed form (findingsC F19)
    for step in (5.0, 10.0, 15.0):
        r = gz_curve_mass(body, 41.0, (5.0, 0.0, 1.0), np.arange(0.0, 60.1, step),
                          downflooding=[("corner", corner)], deck_edge=[corner])
        assert r.summary["theta_d"] == pytest.approx(r.summary["theta_f"], abs=1e-9)
        assert r.summary["theta_d"] == pytest.approx(exact, abs=1e-7)
        # The port corner on the other side, refined as well (it was interpolated).
        r = gz_curve_mass(body, 41.0, (5.0, 0.0, 1.0), np.arange(-60.0, 60.1, step),
                          downflooding=[("corner", corner), ("port", corner * [1, -1, 1])])
        other = r.summary["theta_f_other_side"]
        assert other["point"] == "port" and other["angle"] == pytest.approx(-exact, abs=1e-7)


@pytest.mark.parametrize("heels", [np.arange(0.0, 90.1, 10.0), np.array([0.0, 10, 20, 30, 40]),
                                   np.arange(-180.0, 180.1, 20.0)])
def test_a_loll_between_coarse_heels_is_found(heels):
    """The README's box lolls at ±21.8014 deg and vanishes at 28.17: GZ rises through zero
    and falls again between two heels 10 deg apart. The list is searched between them,
    as `equilibrium` does, not reported as a capsize (findingsC F23)."""
    body = make_body(shapes.box(60.0, 10.0, 6.0))
    fine = gz_curve_mass(body, 1230.0, (30.0, 0.0, 5.5), np.arange(0.0, 90.1, 5.0))
    r = gz_curve_mass(body, 1230.0, (30.0, 0.0, 5.5), heels)
    # tan φ = 0.4 exactly; the solver's tolerance on the list is 1e-7 L / GM.
    loll = math.degrees(math.atan(0.4))
    assert abs(fine.summary["list_angle"]) == pytest.approx(loll, abs=1e-6)
    assert abs(r.summary["list_angle"]) == pytest.approx(loll, abs=1e-6)
    assert r.summary["gm0"] == pytest.approx(fine.summary["gm0"], rel=1e-6)
    assert r.summary["gm0"] > 0 and r.summary["loll"]
    assert not any("capsizes" in n for n in r.notes)


def _loll_box_theta_v():
    """θv of the loll box (60 x 10 x 6 m, 1230 t, KG 5.5 m): beyond tan φ = 0.4 its bilge
    is out, the section a triangle of legs a (side) and b (bottom), a b / 2 = 20 m2,
    a = b tan φ, centroid b/3 in from the side and a/3 up; GZ = (5 − b/3) cos φ −
    (5.5 − a/3) sin φ vanishes where t (5.5 − a/3) = 5 − b/3, t = tan φ (bisection)."""
    def f(t):
        return t * (5.5 - math.sqrt(40.0 * t) / 3.0) - (5.0 - math.sqrt(40.0 / t) / 3.0)
    lo, hi = 0.41, 0.8
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if f(mid) > 0 else (mid, hi)
    return math.degrees(math.atan(0.5 * (lo + hi)))


@pytest.mark.parametrize("heels", [np.arange(0.0, 90.1, 10.0), np.arange(0.0, 90.1, 2.5),
                                   np.array([0.0, 10, 20, 30, 40]),
                                   np.arange(-180.0, 180.1, 20.0)])
def test_theta_v_is_the_root_of_gz_on_its_falling_side(heels):
    """θv of the loll box is the root of GZ on the curve, 28.1667 deg in closed form, on
    any heel grid: it was interpolated (27.23 on 5 deg, 28.04 on 2.5, findingsC F23), and
    null on 10 deg heels, where GZ max lies between the loll and the next heel."""
    body = make_body(shapes.box(60.0, 10.0, 6.0))
    r = gz_curve_mass(body, 1230.0, (30.0, 0.0, 5.5), heels)
    assert r.summary["theta_v"] == pytest.approx(_loll_box_theta_v(), abs=1e-7)
    assert r.curve().theta_v == r.summary["theta_v"]



def _open_boat():
    # A 10 x 4 x 2 m box without its deck: an open boat, its rim at z = 2 m.
    v, f = shapes.box(10, 4, 2, n=(2, 2, 2))
    top = np.all(v[f][:, :, 2] == 2.0, axis=1)
    return make_body((v, f[~top]), name="boat")


def test_an_open_boat_s_curve_ends_where_its_rim_reaches_the_water():
    body = _open_boat()
    mass, kg = 30.0, 0.8
    T = mass / RHO / 40.0
    # Past the bilge (tan φ > T/2), the wet section is the triangle under the waterline
    # through the rim corner (−2, 2): area 2/tan φ = 4T, so the rim meets the water at
    # tan φ = 1/(2T); G at (5, 0, 0.8), B at the triangle's centroid.
    phi = math.atan(1.0 / (2.0 * T))
    t = math.tan(phi)
    by, bz = -2.0 + (2.0 / t) / 3.0, 2.0 / 3.0
    gz = (by - 0.0) * -math.cos(phi) + (bz - kg) * math.sin(phi)
    with pytest.raises(TrihydroError, match="open edges are under the waterline"):
        gz_curve_mass(body, mass, (5.0, 0.0, kg), np.arange(0.0, 61.0, 5.0))
    res = gz_curve_mass(body, mass, (5.0, 0.0, kg), np.arange(-60.0, 61.0, 5.0),
                        open_edges="end")
    s = res.summary
    assert abs(s["theta_f"] - math.degrees(phi)) <= 1e-9
    assert s["theta_f_point"] == 'open edges of "boat"'
    assert s["theta_d"] == s["theta_f"]              # its rim is its deck edge
    assert abs(s["theta_f_other_side"]["angle"] + math.degrees(phi)) <= 1e-9
    h = res.heel
    assert h[0] == -s["theta_f"] or abs(h[0] + s["theta_f"]) <= 1e-9
    assert abs(h[-1] - s["theta_f"]) <= 1e-9 and np.all(np.abs(h[1:-1]) <= 30.0 + 1e-12)
    assert abs(res.points[-1].gz - gz) <= 1e-9
    assert res.points[-1].plane.heights(np.array([[5.0, -2.0, 2.0]]))[0] >= 0.0
    assert any("the curve ends at that heel" in n and "heels 35 to 60 deg" in n
               for n in res.notes)
    # The areas stop at θf; the curve has no θv.
    assert s["theta_v"] is None and s["area_40"] is None
    assert abs(s["area_40_theta_f"] - s["area_theta_f"]) <= 1e-15


def test_an_open_boat_listed_past_its_rim_floods_whatever_the_heels():
    # G 0.5 m to starboard lists it 28 deg, past the rim's 15 deg: it floods before it
    # comes to rest, one error on every grid (it had blamed the farthest heel, or with
    # heels short of the list reported a 0 deg "equilibrium" and its GM).
    for heels in (np.arange(0.0, 61.0, 5.0), np.arange(0.0, 21.0, 1.0),
                  np.arange(-40.0, 41.0, 5.0)):
        with pytest.raises(TrihydroError, match=r'^the open edges of "boat" reach the water '
                                                r'at heel 15\.\d+ deg \(starboard down\), '
                                                r'before the body comes to rest at its list '
                                                r'to starboard \(') as err:
            gz_curve_mass(_open_boat(), 60.0, (5.0, -0.5, 0.8), heels, open_edges="end")
        assert "floods over them" in str(err.value)
    # 0.2 m: lists 13 deg, and the curve ends at the rim, 15 deg.
    r = gz_curve_mass(_open_boat(), 60.0, (5.0, -0.2, 0.8), np.arange(0.0, 61.0, 5.0),
                      open_edges="end")
    assert 12.9 < r.summary["list_angle"] < r.summary["theta_f"] == r.heel[-1] < 15.1


def test_an_open_boat_that_floods_before_30_deg_fails_the_checks_beyond():
    # At 40 t the rim goes under at atan(1/(2T)) = 27.1 deg: the IS Code's checks at 30
    # deg are not met (it floods first), not "extend the heels".
    T = 40.0 / RHO / 40.0
    res = gz_curve_mass(_open_boat(), 40.0, (5.0, 0.0, 0.8), np.arange(0.0, 91.0, 1.0),
                        open_edges="end")
    assert abs(res.summary["theta_f"] - math.degrees(math.atan(1.0 / (2.0 * T)))) <= 1e-9
    assert res.summary["floods_at_end"] is True
    out = {r.id: r for r in evaluate(None, res.curve())}
    for cid in ("area_0_30", "gz_30"):
        assert out[cid].passed is False and out[cid].actual is None
        assert "where the body floods over its open edges" in out[cid].notes[0]
    assert out["area_0_40"].passed is True and out["gm0"].passed is True
    # A curve that merely stops short still asks for the heels.
    short = gz_curve_mass(_open_boat(), 40.0, (5.0, 0.0, 0.8), np.arange(0.0, 21.0, 1.0),
                          open_edges="end")
    assert short.summary["floods_at_end"] is False
    with pytest.raises(TrihydroError, match="extend the heels"):
        evaluate(None, short.curve())


def test_cross_curves_get_no_note_on_a_coarse_heel_step():
    # KN at the usual heels (15 deg apart beyond 60) is read at its points, never for
    # criteria: the note on a step too coarse for criteria belonged to GZ curves only (a
    # booklet printed it for its KN table).
    box = make_body(shapes.box(10.0, 4.0, 3.0))
    kn = kn_curves(box, [30.0], [0.0, 30.0, 60.0, 75.0, 90.0])
    assert not any("heels computed are up to" in n for n in kn.notes), kn.notes
    gz = gz_curve_mass(box, 30.0, (5.0, 0.0, 1.0), [0.0, 30.0, 60.0, 75.0, 90.0])
    assert any("heels computed are up to" in n for n in gz.notes)


def test_an_open_boat_s_cross_curves_stop_at_its_rim():
    # Each displacement's KN ends where its rim reaches the water: NaN beyond (printed
    # "-"), the points stop; with open_edges="error" (the default) the heel is refused.
    masses, heels = [20.0, 30.0, 40.0], np.arange(0.0, 61.0, 10.0)
    with pytest.raises(TrihydroError, match="open edges are under the waterline"):
        kn_curves(_open_boat(), masses, heels)
    kn = kn_curves(_open_boat(), masses, heels, open_edges="end")
    for i, mass in enumerate(masses):
        rim = math.degrees(math.atan(1.0 / (2.0 * mass / RHO / 40.0)))
        ok = heels <= rim
        assert np.all(np.isfinite(kn.kn[i][ok])) and np.all(np.isnan(kn.kn[i][~ok]))
        assert [p.heel for p in kn.points[i]] == heels[ok].tolist()


def test_a_trim_fixed_at_a_capsized_equilibrium_is_refused():
    # G 5 m high over a 2 m deep box: the free equilibrium floats upside down; its trim,
    # held for an upright curve, gave drafts of hundreds of metres (findingsI F3).
    box = make_body(shapes.box(10.0, 4.0, 2.0))
    with pytest.raises(TrihydroError, match=r"^GZ at the equilibrium's trim \(--fixed-trim\): "
                                            r"the free-floating equilibrium is capsized"):
        gz_curve_mass(box, 30.0, (7.0, 0.5, 5.0), [0.0, 10.0], fixed_trim="equilibrium")
