"""Tanks: the free-surface solve, fluid properties and calibration tables, against closed forms."""
import math

import numpy as np
import pytest

from conftest import slope
from trihydro import Component, Plane, TrihydroError
from trihydro.geometry import shapes
from trihydro.hydro.body import Solid
from trihydro.hydro.kernel import wet_state
from trihydro.geometry.plane import normal_from_angles
from trihydro.hydro.calibration import calibration_table, max_free_surface_moment
from trihydro.hydro.tanks import FLUIDS, Tank, TankGroup, fluid_density

L, B, D = 10.0, 4.0, 3.0
X0, Z0 = 20.0, 1.0          # the box tank spans x 20..30, y ±2, z 1..4


def box_tank(n=(1, 1, 1), **kw):
    return Tank(Component("WB1", "tank", *shapes.box(L, B, D, origin=(X0, 0.0, Z0), n=n)),
                density=kw.pop("density", 1.025), **kw)


def cyl_tank(R=3.0, length=11.2, n=64, n_len=1, centre=(35.0, 0.0, 4.0), **kw):
    v, f = shapes.cylinder(R, length, axis="x", centre=centre, n=n, n_len=n_len)
    return Tank(Component("WB1", "tank", v, f), density=kw.pop("density", 1.025), **kw)


# ---- a rectangular tank: closed forms ------------------------------------------------

def test_box_upright_closed_form():
    t = box_tank()
    assert t.capacity == pytest.approx(L * B * D, rel=1e-14)
    np.testing.assert_allclose(t.centroid, [X0 + L / 2, 0, Z0 + D / 2], atol=1e-13)
    h = 1.2
    st = t.state(fill=h / D)
    assert st.status == "partial"
    assert st.volume == pytest.approx(L * B * h, rel=1e-12)
    assert st.mass == pytest.approx(1.025 * L * B * h, rel=1e-12)
    np.testing.assert_allclose(st.cog, [X0 + L / 2, 0, Z0 + h / 2], atol=1e-12)
    assert st.area == pytest.approx(L * B, rel=1e-12)
    assert st.it == pytest.approx(L * B ** 3 / 12, rel=1e-12)
    assert st.il == pytest.approx(B * L ** 3 / 12, rel=1e-12)
    assert st.ixy == pytest.approx(0.0, abs=1e-10)
    assert st.fsm_t == pytest.approx(1.025 * L * B ** 3 / 12, rel=1e-12)
    assert st.plane.point[2] == pytest.approx(Z0 + h, abs=1e-12)


@pytest.mark.parametrize("h", [0.6, 1.5, 2.4])
def test_box_heeled_wedge_shift_and_inertia(h):
    """Wall-sided tank, surface clear of top and bottom: the wedge closed forms.

    Heeling by φ turns the surface about the tank's centreline (it stays through the
    centroid of the free surface). A wedge of area ½·(b/2)·(b/2)·tan φ moves from one
    side to the other: its centroid moves by 2b/3 across and by b·tan φ/3 up, so in the
    tank's frame the fluid's centre moves by
        y = (b² tan φ / 8)(2b/3)/(b h) = b² tan φ/(12 h),
        z = (b² tan φ / 8)(b tan φ/3)/(b h) = b² tan² φ/(24 h),
    towards the low side (starboard for φ > 0: −y), and the free surface is a
    rectangle l × b/cos φ: i_T = l (b/cos φ)³/12.
    """
    t = box_tank()
    for phi in (1.0, 5.0, 10.0, 20.0, 30.0):
        tp = math.tan(math.radians(phi))
        if h - B / 2 * tp <= 0 or h + B / 2 * tp >= D:
            continue
        st = t.state(normal_from_angles(phi, 0.0), fill=h / D)
        assert st.volume == pytest.approx(L * B * h, rel=1e-12)
        assert st.it == pytest.approx(L * (B / math.cos(math.radians(phi))) ** 3 / 12, rel=1e-11)
        assert st.il == pytest.approx(B / math.cos(math.radians(phi)) * L ** 3 / 12, rel=1e-11)
        assert st.area == pytest.approx(L * B / math.cos(math.radians(phi)), rel=1e-12)
        want = [X0 + L / 2, -B ** 2 * tp / (12 * h), Z0 + h / 2 + B ** 2 * tp ** 2 / (24 * h)]
        np.testing.assert_allclose(st.cog, want, atol=1e-12)
        # The surface is parallel to the sea's waterplane and passes through the centreline.
        np.testing.assert_allclose(st.plane.normal, normal_from_angles(phi, 0.0), atol=1e-15)
        np.testing.assert_allclose(st.centroid, [X0 + L / 2, 0, Z0 + h], atol=1e-12)


def test_box_trimmed_inertia_and_shift():
    t = box_tank()
    h, th = 1.5, 3.0
    st = t.state(normal_from_angles(0.0, th), fill=h / D)
    c = math.cos(math.radians(th))
    assert st.il == pytest.approx(B * (L / c) ** 3 / 12, rel=1e-11)
    assert st.it == pytest.approx((L / c) * B ** 3 / 12, rel=1e-11)
    # Trim bow down: fluid runs forward, by l² tan θ/(12 h).
    assert st.cog[0] - (X0 + L / 2) == pytest.approx(L ** 2 * math.tan(math.radians(th))
                                                     / (12 * h), rel=1e-11)


def test_volume_conserved_at_every_attitude():
    t = box_tank(n=(3, 2, 2))
    for fill in (0.02, 0.3, 0.5, 0.77, 0.995):
        target = fill * t.capacity
        for heel in np.arange(-180.0, 181.0, 15.0):
            for trim in (-40.0, -5.0, 0.0, 7.5, 60.0):
                st = t.state(normal_from_angles(heel, trim), fill=fill)
                assert abs(st.volume - target) <= 1e-9 * target, (fill, heel, trim)
                assert st.iterations < 40


def test_the_group_kernel_agrees_with_the_hull_kernel():
    """My free-surface moments against kernel.wet_state on the tank as a Solid."""
    t = cyl_tank(n=24, n_len=3, centre=(3.0, 1.0, 2.0))
    solid = Solid([t.component])
    rng = np.random.default_rng(3)
    for _ in range(20):
        k = rng.normal(size=3)
        k /= np.linalg.norm(k)
        p = t.origin + rng.uniform(-2.0, 2.0, size=3)
        pl = Plane(p, k)
        ws = wet_state(solid, pl, check=False)
        st = t.state_at_plane(pl)
        if ws.volume == 0 or st.status != "partial":
            continue
        assert st.moulded_volume == pytest.approx(ws.volume, rel=1e-12)
        np.testing.assert_allclose(st.cog, ws.cob, atol=1e-11)
        assert st.area == pytest.approx(ws.awp, rel=1e-12)
        np.testing.assert_allclose(st.centroid, ws.cof, atol=1e-11)
        for a, b in ((st.it, ws.it), (st.il, ws.il), (st.ixy, ws.ixy)):
            assert a == pytest.approx(b, rel=1e-10, abs=1e-10)


def test_the_contracted_moments_are_the_hull_kernels():
    """The tank kernel's 10 k-contracted moments (geometry.moments) against the hull
    kernel's packed 31: directly, through contraction(k), and in the plane's frame against
    to_plane_batch."""
    from trihydro.geometry.moments import (contraction, k_moments_in_frame, moments_cm,
                                           moments_k_cm, to_plane_batch)
    from trihydro.geometry.plane import plane_frame
    rng = np.random.default_rng(11)
    r0, r1, r2 = (rng.normal(size=(3, 200)) + [[1.0], [2.0], [-0.5]] for _ in range(3))
    full = moments_cm(r0, r1, r2)                                    # (31, T)
    k = rng.normal(size=3)
    k /= np.linalg.norm(k)
    flip = rng.random(200) < 0.3
    direct = moments_k_cm(r0, r1, r2, k, flip=flip)                  # (10, T)
    via = (full.T @ contraction(k)).T
    via[:, flip] *= -1.0
    np.testing.assert_allclose(direct, via, rtol=1e-12, atol=1e-13)
    # Summed, in the frame of k: the k columns of the hull kernel's plane moments.
    c = direct.sum(axis=1)[None, :]
    Q = plane_frame(k)
    m0, m1, m2 = k_moments_in_frame(c, Q)
    signed = full * np.where(flip, -1.0, 1.0)
    _, M0, M1, M2 = to_plane_batch(signed.sum(axis=1)[None, :], np.zeros(3), np.zeros((1, 3)),
                                   Q[None])
    assert m0[0] == pytest.approx(M0[0, 2], rel=1e-12)
    np.testing.assert_allclose(m1[0], M1[0, :, 2], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(m2[0], M2[0, :, :, 2], rtol=1e-12, atol=1e-12)


def test_group_of_tanks_equals_single_tanks():
    tanks = [box_tank(), cyl_tank(n=32), cyl_tank(R=1.0, length=4.0, centre=(5.0, 3.0, 2.0))]
    g = TankGroup(tanks)
    k = normal_from_angles(17.0, -3.0)
    target = np.array([0.3, 0.5, 0.9]) * [t.capacity for t in tanks]
    d, ev, it = g.solve(k, target)
    for i, t in enumerate(tanks):
        st = t.state(k, moulded=target[i], warm=False)
        assert ev.volume[i] == pytest.approx(st.moulded_volume, rel=1e-12)
        np.testing.assert_allclose(ev.cog[i], st.cog, atol=1e-11)
        assert ev.it[i] == pytest.approx(st.it, rel=1e-10)


def test_reused_and_patched_classification_equals_a_fresh_evaluation():
    """Evaluations along a path of attitudes reuse (and patch) the last classification of
    the triangles; each must equal an evaluation from scratch."""
    tanks = [cyl_tank(n=40, n_len=6), box_tank(n=(4, 3, 3)),
             cyl_tank(R=1.0, length=4.0, centre=(5.0, 3.0, 2.0), n=24, n_len=3)]
    g = TankGroup(tanks)
    g.PATCHES = 8                  # refresh often, to test that path too
    rng = np.random.default_rng(7)
    d = np.array([0.2, -0.3, 0.1])
    heel, trim = 0.0, 0.0
    for i in range(120):
        # Mostly tiny moves (a solver's iterates), sometimes big ones (a new heel).
        big = i % 10 == 0
        heel += rng.normal(scale=4.0 if big else 0.02)
        trim += rng.normal(scale=1.0 if big else 0.005)
        d = d + rng.normal(scale=0.05 if big else 1e-4, size=3)
        k = normal_from_angles(heel, trim)
        ev = g.evaluate(k, d)
        ref = TankGroup(tanks).evaluate(k, d)
        np.testing.assert_allclose(ev.volume, ref.volume, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(ev.cog, ref.cog, atol=1e-11)
        np.testing.assert_allclose(ev.area, ref.area, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(ev.it, ref.it, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(ev.ixy, ref.ixy, atol=1e-9)
    assert g.cheap > 60 and g.full >= 3


def test_warm_start_from_the_last_free_surface():
    t = cyl_tank(n=48, n_len=4)
    t.state(normal_from_angles(10.0, 0.0), fill=0.4)
    # A small change of attitude: the plane through the last surface centroid holds the
    # volume to second order, so Newton needs very few evaluations.
    st = t.state(normal_from_angles(10.001, 0.0005), fill=0.4)
    assert st.iterations <= 2
    cold = t.state(normal_from_angles(10.001, 0.0005), fill=0.4, warm=False)
    assert cold.iterations >= st.iterations
    np.testing.assert_allclose(st.cog, cold.cog, atol=1e-10)


def test_newton_safeguard_on_a_stepped_tank():
    """A tank whose free-surface area jumps (a wide box on a narrow one): bisection steps in."""
    v1, f1 = shapes.box(10.0, 2.0, 2.0, origin=(0, 0, 0))
    v2, f2 = shapes.box(10.0, 8.0, 2.0, origin=(0, 0, 2.0))
    v = np.concatenate([v1, v2])
    f = np.concatenate([f1, f2 + len(v1)])
    # Two closed boxes touching on z = 2 form one closed tank surface of two shells.
    t = Tank(Component("step", "tank", v, f), density=1.0)
    assert t.capacity == pytest.approx(10 * 2 * 2 + 10 * 8 * 2, rel=1e-13)
    for fill in np.linspace(0.01, 0.99, 23):
        for heel in (0.0, 0.5, 30.0):
            st = t.state(normal_from_angles(heel, 0.0), fill=fill, warm=False)
            assert st.moulded_volume == pytest.approx(fill * t.capacity, rel=1e-12)


# ---- a horizontal cylindrical tank ---------------------------------------------------

def segment_area(R, h):
    """Circular segment of depth h in a circle of radius R."""
    return R * R * math.acos((R - h) / R) - (R - h) * math.sqrt(2 * R * h - h * h)


def test_cylinder_volume_against_level_second_order():
    R, Lc = 3.0, 11.2
    ns = [16, 32, 64, 128]
    levels = [0.7, 1.9, 3.0, 4.4, 5.5]
    errs = {lv: [] for lv in levels}
    for n in ns:
        t = cyl_tank(R, Lc, n=n, centre=(35.0, 0.0, 4.0))
        rows = calibration_table(t, soundings=levels)
        for lv, r in zip(levels, rows):
            exact = Lc * segment_area(R, lv)
            errs[lv].append((r["volume"] - exact) / exact)
            # The n-gon's own segment, exact for the polyhedron.
        # At half full the surface runs through two vertices: width 2R exactly.
        st = t.state(fill=0.5)
        assert st.it == pytest.approx(Lc * (2 * R) ** 3 / 12, rel=1e-11)
        assert st.area == pytest.approx(Lc * 2 * R, rel=1e-12)
    for lv in levels:
        assert 1.8 < slope(ns, errs[lv]) < 2.2, lv
        assert abs(errs[lv][-1]) < 2e-3


def test_cylinder_free_surface_largest_at_half_full():
    t = cyl_tank(n=64)
    fills = np.linspace(0.05, 0.95, 19)
    fsm = [t.state(fill=f).fsm_t for f in fills]
    assert fills[int(np.argmax(fsm))] == pytest.approx(0.5)
    m, at = max_free_surface_moment(t)
    assert m == pytest.approx(1.025 * 11.2 * 6.0 ** 3 / 12, rel=1e-6)
    assert at == pytest.approx(0.5, abs=1e-3)


# ---- limits ------------------------------------------------------------------------

def test_empty_and_full_tanks_have_no_free_surface():
    t = cyl_tank(n=32)
    for k in (normal_from_angles(0, 0), normal_from_angles(35, 4)):
        e = t.state(k, fill=0.0)
        assert e.status == "empty" and e.volume == 0 and e.mass == 0
        assert e.fsm_t == e.fsm_l == e.area == 0 and e.plane is None and e.loops() == []
        f = t.state(k, fill=1.0)
        assert f.status == "full" and f.volume == pytest.approx(t.capacity, rel=1e-14)
        assert f.fsm_t == f.area == 0 and f.plane is None
        np.testing.assert_allclose(f.cog, t.centroid, atol=1e-12)
    # Nearly empty and nearly full still converge, with a small free surface.
    for fill in (1e-6, 1.0 - 1e-9):
        st = t.state(normal_from_angles(20, 0), fill=fill)
        assert st.moulded_volume == pytest.approx(fill * t.capacity, rel=1e-12)


def test_upside_down_soundings_at_the_pipe_ends_are_full_and_empty():
    # At heel 180° the surface through the pipe's foot (the tank's lowest vertex) leaves
    # the tank full, through its head empty: no free surface, and no centre when empty.
    t = box_tank()
    H = t.pipe_height
    for heel, trim in ((180.0, 0.0), (-180.0, 0.0), (0.0, 0.0)):
        foot, head = calibration_table(t, soundings=[0.0, H], heel=heel, trim=trim)
        full, empty = (foot, head) if heel else (head, foot)
        assert full["fill"] == pytest.approx(100.0, rel=1e-12)
        assert full["free_surface_area"] == full["it"] == full["fsm_t"] == 0.0
        assert empty["fill"] == empty["volume"] == 0.0
        assert empty["lcg"] is empty["tcg"] is empty["vcg"] is None
        assert empty["free_surface_area"] == empty["fsm_t"] == 0.0
    # At 170° the same surfaces cut the tank: partial, with their free surface.
    foot, head = calibration_table(t, soundings=[0.0, H], heel=170.0)
    assert 0.0 < head["fill"] < foot["fill"] < 100.0 and foot["free_surface_area"] > 0.0


def test_permeability_scales_volume_mass_and_fsm():
    t = box_tank(permeability=0.95)
    st = t.state(fill=0.4)
    assert st.volume == pytest.approx(0.95 * 0.4 * L * B * D, rel=1e-12)
    assert st.mass == pytest.approx(1.025 * st.volume, rel=1e-14)
    assert st.fsm_t == pytest.approx(1.025 * 0.95 * L * B ** 3 / 12, rel=1e-12)
    assert t.fluid_capacity == pytest.approx(0.95 * L * B * D)


def test_free_surface_loops():
    t = box_tank(n=(2, 2, 2))
    st = t.state(normal_from_angles(10.0, 0.0), fill=0.5)
    loops = st.loops()
    assert len(loops) == 1
    lp = loops[0]
    # The loop lies in the free surface and encloses its area (shoelace in the plane frame).
    np.testing.assert_allclose(st.plane.heights(lp), 0.0, atol=1e-12)
    Q = st.plane.frame()
    u = (lp - st.plane.point) @ Q.T
    area = 0.5 * np.sum(u[:, 0] * np.roll(u[:, 1], -1) - np.roll(u[:, 0], -1) * u[:, 1])
    assert area == pytest.approx(st.area, rel=1e-12)


# ---- calibration tables --------------------------------------------------------------

def test_box_calibration_upright_and_inclined():
    t = box_tank(n=(2, 2, 2))
    assert (t.foot, t.head, t.pipe_height) == pytest.approx((Z0, Z0 + D, D))
    rows = calibration_table(t, step=0.25)
    assert [r["sounding"] for r in rows] == pytest.approx(np.arange(0, 3.01, 0.25))
    for r in rows:
        s = r["sounding"]
        assert r["ullage"] == pytest.approx(D - s)
        assert r["volume"] == pytest.approx(L * B * s, rel=1e-12, abs=1e-12)
        assert r["mass"] == pytest.approx(1.025 * L * B * s, rel=1e-12, abs=1e-12)
        if 0 < s < D:
            assert r["vcg"] == pytest.approx(Z0 + s / 2, rel=1e-12)
            assert r["it"] == pytest.approx(L * B ** 3 / 12, rel=1e-12)
            assert r["fsm_t"] == pytest.approx(1.025 * L * B ** 3 / 12, rel=1e-12)
        else:
            assert r["free_surface_area"] == 0 and r["fsm_t"] == 0
    assert rows[0]["lcg"] is None and rows[-1]["vcg"] == pytest.approx(Z0 + D / 2)
    # At a trim, the sounding at the pipe (the tank's middle) gives the same volume while
    # the surface stays clear of top and bottom: the plane turns about the pipe.
    th = 2.0
    inc = calibration_table(t, soundings=[1.0, 1.5, 2.0], trim=th)
    for r in inc:
        assert r["volume"] == pytest.approx(L * B * r["sounding"], rel=1e-12)
        assert r["lcg"] - (X0 + L / 2) == pytest.approx(
            L ** 2 * math.tan(math.radians(th)) / (12 * r["sounding"]), rel=1e-10)
    # The upright rows come from kernel.upright_table, the inclined ones from the tank's
    # own kernel: at heel = trim = 0 through the second route they agree.
    for s in (0.4, 1.7, 2.9):
        st = t.state_at_plane(t.surface_plane(s))
        r = calibration_table(t, soundings=[s])[0]
        assert r["volume"] == pytest.approx(st.volume, rel=1e-13)
        assert r["it"] == pytest.approx(st.it, rel=1e-12)


def test_sounding_pipe_foot_on_a_sloping_bottom():
    # A wedge tank (V section): the pipe at the centroid stands on the keel line.
    v, f = shapes.wedge(8.0, 4.0, 3.0, origin=(0.0, 0.0, 1.0))
    t = Tank(Component("V", "tank", v, f), density=1.0)
    assert t.foot == pytest.approx(1.0) and t.head == pytest.approx(4.0)
    t.set_pipe((4.0, 1.0))          # off the keel line: the foot is on the side
    assert t.foot == pytest.approx(1.0 + 1.0 * 3.0 / 2.0)
    with pytest.raises(TrihydroError, match="misses the tank"):
        t.set_pipe((4.0, 3.0))
    # Sounding -> volume -> sounding round trip.
    t.set_pipe(None)
    m = t.moulded_from_sounding(1.7)
    assert m == pytest.approx(8.0 * (4.0 / 3.0 * 1.7) * 1.7 / 2, rel=1e-12)
    assert t.sounding_from_moulded(m) == pytest.approx(1.7, rel=1e-12)


# ---- fluids and errors ---------------------------------------------------------------

def test_named_fluids():
    assert fluid_density("sea water") == 1.025
    assert fluid_density("Fresh_Water") == 1.0
    assert fluid_density("FW") == 1.0
    assert 0.85 <= fluid_density("fuel oil") <= 0.99
    assert fluid_density("diesel") == 0.85
    assert fluid_density("lube oil") == 0.9
    assert fluid_density(0.87) == 0.87
    assert set(FLUIDS) >= {"sea water", "fresh water", "fuel oil", "diesel", "lube oil"}
    with pytest.raises(TrihydroError, match="unknown fluid 'molasses'"):
        fluid_density("molasses")
    with pytest.raises(TrihydroError, match="positive"):
        fluid_density(-1.0)
    with pytest.raises(TrihydroError, match="kg/m"):
        fluid_density(1025.0)


def test_tank_errors():
    v, f = shapes.box(2, 2, 2)
    with pytest.raises(TrihydroError, match="not a tank"):
        Tank(Component("h", "hull", v, f))
    with pytest.raises(TrihydroError, match="permeability"):
        Tank(Component("t", "tank", v, f), density=1.0, permeability=1.5)
    # An open tank (lid missing) cannot hold a fluid volume.
    r = v[f]
    top = np.all(np.isclose(r[:, :, 2], 2.0), axis=1)
    with pytest.raises(TrihydroError, match="open edges"):
        Tank(Component("open", "tank", v, f[~top]), density=1.0)
    t = Tank(Component("t", "tank", v, f))
    with pytest.raises(TrihydroError, match="no fluid density"):
        t.state(fill=0.5)


def _box_mesh(x0, x1, y=4.0, z0=0.5, z1=4.5):
    v, f = shapes.box(x1 - x0, 2 * y, z1 - z0)
    return (np.asarray(v, float) + [x0, 0.0, z0]).tolist(), np.asarray(f).tolist()


def test_two_tanks_of_one_name_are_refused_when_the_model_is_read(tmp_path):
    import json
    from conftest import run_cli as run
    hv, hf = _box_mesh(0.0, 100.0, 5.0, 0.0, 10.0)
    comps = [{"name": "h", "role": "hull", "vertices": hv, "faces": hf}]
    for x0 in (10.0, 30.0):
        v, f = _box_mesh(x0, x0 + 10.0)
        comps.append({"name": "WB", "role": "tank", "vertices": v, "faces": f,
                      "density": 1.025})
    model = tmp_path / "dup.json"
    model.write_text(json.dumps({"units": "m", "components": comps}))
    ld = tmp_path / "t1.toml"
    ld.write_text("[lightship]\nmass = 2000.0\ncog = [50, 0.0, 3]\n[tanks.WB]\nfill = 0.5\n")
    msg = ('dup.json: a tank (component 1, x 10..20 m) and a tank (component 2, x 30..40 m) '
           'are both named "WB": tanks and compartments are referred to by name')
    r = run("loading", model, "--loading", ld, "--no-cache")
    assert r.returncode == 2 and msg in r.stderr, r.stderr
    # A .3dm with the two tanks on different layers: the layers are named.
    r3 = pytest.importorskip("rhino3dm")
    m = r3.File3dm()
    m.Settings.ModelUnitSystem = r3.UnitSystem.Meters
    for x0, x1, layer, name in ((0, 100, "Hull", "h"), (10, 20, "Tanks", "WB"),
                                (30, 40, "Tanks2", "WB")):
        ly = r3.Layer()
        ly.Name = layer
        a = r3.ObjectAttributes()
        a.LayerIndex = m.Layers.Add(ly)
        a.Name = name
        if layer != "Hull":
            a.SetUserString("trihydro.density", "1.025")
        lo, hi = ((x0, -5, 0), (x1, 5, 10)) if layer == "Hull" else ((x0, -4, 0.5),
                                                                      (x1, 4, 4.5))
        m.Objects.AddBrep(r3.Brep.CreateFromBoundingBox(
            r3.BoundingBox(r3.Point3d(*lo), r3.Point3d(*hi))), a)
    path = tmp_path / "dup.3dm"
    m.Write(str(path), 7)
    r = run("loading", path, "--loading", ld, "--no-cache")
    assert r.returncode == 2 and 'a tank (component 1, layer "Tanks", x 10..20 m) and a ' \
        'tank (component 2, layer "Tanks2", x 30..40 m) are both named "WB"' in r.stderr, \
        r.stderr


# ---- tanks and compartments against the hulls (hydro/spaces.py) -------------------------

def _ship(*spaces):
    from trihydro import Body
    hull = Component("h", "hull", *shapes.box(100.0, 10.0, 10.0, origin=(0.0, 0.0, 0.0)))
    return Body([hull] + [Component(n, r, *shapes.box(*size, origin=o))
                          for n, r, size, o in spaces], source="ship.json")


def test_a_tank_inside_the_hull_even_on_its_shell_has_no_note():
    b = _ship(("WB1", "tank", (10.0, 10.0, 4.0), (10.0, 0.0, 0.0)),     # on bottom and sides
              ("WB2", "tank", (10.0, 8.0, 4.0), (20.0, 0.0, 0.5)))      # touches WB1
    assert not [n for n in b.notes if "outside the hulls" in n or "overlap" in n], b.notes
    assert b.space_outside == {} and b.space_overlaps == []


def test_a_tank_outside_the_hull_is_noted_with_its_volume_outside():
    b = _ship(("t", "tank", (10.0, 4.0, 2.0), (200.0, 0.0, 1.0)),
              ("p", "tank", (10.0, 4.0, 2.0), (95.0, 0.0, 1.0)),       # half beyond x = 100
              ("c", "compartment", (10.0, 4.0, 2.0), (-20.0, 0.0, 1.0)))
    notes = "\n".join(b.notes)
    assert ('ship.json: tank "t" lies wholly outside the hulls: about 80 m³ (100 %) of its '
            '80 m³, 8 of its 8 vertices; its fluid would not be in the ship: a loading that '
            'fills it is an error') in notes
    assert ('ship.json: tank "p" lies partly outside the hulls: about 40 m³ (50 %) of its '
            '80 m³, 4 of its 8 vertices; check its mesh against the hull\'s') in notes
    assert ('compartment "c" lies wholly outside the hulls: about 80 m³ (100 %) of its 80 m³, '
            '8 of its 8 vertices; flooding it would take away buoyancy the hull does not '
            'have') in notes
    assert b.space_outside["t"]["wholly"] and not b.space_outside["p"]["wholly"]


def test_two_tanks_that_overlap_are_noted_by_name():
    b = _ship(("WB1", "tank", (10.0, 8.0, 4.0), (10.0, 0.0, 0.5)),
              ("WB2", "tank", (10.0, 8.0, 4.0), (15.0, 0.0, 0.5)),
              ("C1", "compartment", (30.0, 10.0, 10.0), (0.0, 0.0, 0.0)),   # holds both
              ("C2", "compartment", (30.0, 10.0, 10.0), (15.0, 0.0, 0.0)))
    notes = "\n".join(b.notes)
    assert ('ship.json: tanks "WB1" and "WB2" overlap: about 160 m³ (50 % of "WB1") lies in '
            'both, so its fluid would count twice; a loading that fills both is an error'
            ) in notes
    assert 'compartments "C1" and "C2" overlap: about 1500 m³ (50 % of "C1")' in notes
    assert "so its flooding would count twice" in notes
    assert [(a, b_) for a, b_, _ in b.space_overlaps] == [("WB1", "WB2"), ("C1", "C2")]
    # A tank inside a compartment is what compartments are for: no note.
    assert "WB1\" and \"C1" not in notes and "C1\" and \"WB1" not in notes


@pytest.mark.parametrize("which", ["box", "sphere", "wigley"])
def test_the_ray_winding_numbers_are_the_solid_angles(which):
    """The spaces' containment test (one vertical ray a point) gives the exact winding
    numbers (solid angles) wherever it is sure, and is unsure on the surface."""
    from trihydro.geometry import shapes
    from trihydro.geometry.topology import winding_numbers
    from trihydro.hydro.spaces import ray_winding
    v, f = {"box": shapes.box(4, 2, 3, n=(5, 3, 4)),
            "sphere": shapes.sphere(2.0, (0, 0, 2), n=24),
            "wigley": shapes.wigley(nx=30, nz=10)}[which]
    rng = np.random.default_rng(3)
    lo, hi = v.min(0), v.max(0)
    pts = np.concatenate([lo - 0.2 * (hi - lo) + rng.random((600, 3)) * 1.4 * (hi - lo),
                          v[:40]])
    w, unsure = ray_winding(pts, v[f])
    ww, on = winding_numbers(pts, v[f], return_on=True)
    sure = ~unsure
    assert np.array_equal(w[sure], np.round(ww[sure]).astype(int))
    assert set(np.unique(w[sure])) == {0, 1}                    # both sides are sampled
    assert unsure[600:].all() and not on[sure].any()


def test_a_tank_across_the_gap_of_two_hulls_is_noted_though_its_vertices_are_inside():
    # A catamaran: two 100 x 4 x 10 m hulls (|y| 3..7 m). A 10 x 12 x 2 m box tank across
    # both (|y| <= 6) has all 8 corners inside them, but the gap |y| < 3 holds half of it.
    from trihydro import Body
    hulls = [Component("h%d" % k, "hull", *shapes.box(100.0, 4.0, 10.0, origin=(0.0, y, 0.0)))
             for k, y in enumerate((-5.0, 5.0))]
    tank = Component("X", "tank", *shapes.box(10.0, 12.0, 2.0, origin=(40.0, 0.0, 1.0)))
    b = Body(hulls + [tank], source="cat.json")
    d = b.space_outside["X"]
    assert not d["wholly"] and d["vertices_out"] == 0
    assert d["outside"] == pytest.approx(120.0, rel=0.2)    # a grid estimate of 120 m³
    note_ = [n for n in b.notes if 'tank "X"' in n]
    assert note_ and ('cat.json: tank "X" lies partly outside the hulls: about' in note_[0])
    assert "0 of its 8 vertices but " in note_[0] and "edge middles and face centres" in note_[0]
    # Inside one hull, on its shell, or filling the other: no note.
    ok = Component("Y", "tank", *shapes.box(10.0, 4.0, 2.0, origin=(40.0, 5.0, 0.0)))
    assert "Y" not in Body(hulls + [ok]).space_outside
