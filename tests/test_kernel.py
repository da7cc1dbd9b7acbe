"""The triangle kernel against closed forms and an independent exact computation."""
import math

import numpy as np
import pytest
import trimesh

from conftest import make_body, reference_mesh, slope
from trihydro import Body, Component, Plane, hydrostatics, upright_table
from trihydro.geometry import shapes
from trihydro.hydro.kernel import ROW_KEYS, polygon_properties


def trimesh_below(v, f, plane):
    """Independent exact reference: trimesh's slice-and-cap and mass properties."""
    m = trimesh.Trimesh(v, f, process=False)
    sl = m.slice_plane(plane.point, -plane.normal, cap=True)
    return sl.volume, sl.center_mass


# ---- closed forms ------------------------------------------------------------------

def test_box_closed_form():
    L, B, D, T = 10.0, 4.0, 3.0, 1.2
    h = hydrostatics(make_body(shapes.box(L, B, D)), draft=T)
    assert h.volume == pytest.approx(L * B * T, rel=1e-13)
    np.testing.assert_allclose(h.cob, [L / 2, 0, T / 2], atol=1e-12)
    assert h.waterplane_area == pytest.approx(L * B, rel=1e-13)
    assert h.it == pytest.approx(L * B ** 3 / 12, rel=1e-12)
    assert h.il == pytest.approx(B * L ** 3 / 12, rel=1e-12)
    assert h.bmt == pytest.approx(B ** 2 / (12 * T), rel=1e-12)
    assert h.kmt == pytest.approx(T / 2 + B ** 2 / (12 * T), rel=1e-12)
    assert h.wetted_area == pytest.approx(L * B + 2 * (L + B) * T, rel=1e-12)
    assert h.midship_area == pytest.approx(B * T, rel=1e-12)
    assert (h.lwl, h.bwl) == pytest.approx((L, B), rel=1e-12)
    assert (h.cb, h.cm, h.cp, h.cwp) == pytest.approx((1, 1, 1, 1), rel=1e-12)
    assert h.tpc == pytest.approx(1.025 * L * B / 100, rel=1e-12)
    assert h.mct == pytest.approx(1.025 * L * B * T * h.bml / (100 * L), rel=1e-12)
    np.testing.assert_allclose(h.force, [0, 0, 1.025 * 9.80665 * L * B * T], atol=1e-9)


@pytest.mark.parametrize("heel, trim", [(0.0, 1.0), (0.0, -3.0), (20.0, 3.0), (-35.0, 0.5)])
def test_the_midship_section_is_the_vertical_station(heel, trim):
    """At any attitude A_M is the area of the station x = x_ref under the waterplane. A
    box's station is a B × D rectangle, and the waterline crosses it on a straight line
    through (y = 0, z = T) whose linear term integrates to zero: A_M = B T exactly (a
    section square to a trimmed waterplane gave B T / cos θ, and C_M above 1)."""
    L, B, D, T = 100.0, 10.0, 10.0, 4.0
    h = hydrostatics(make_body(shapes.box(L, B, D)), draft=T, heel=heel, trim=trim)
    assert h.draft == pytest.approx(T, rel=1e-12)
    assert h.midship_area == pytest.approx(B * T, rel=1e-12)


def test_wedge_closed_form():
    L, B, H, T = 20.0, 6.0, 3.0, 2.0
    h = hydrostatics(make_body(shapes.wedge(L, B, H)), draft=T)
    b = B * T / H
    assert h.volume == pytest.approx(L * b * T / 2, rel=1e-13)
    assert h.vcb == pytest.approx(2 * T / 3, rel=1e-13)
    assert h.waterplane_area == pytest.approx(L * b, rel=1e-13)
    assert h.bmt == pytest.approx(L * b ** 3 / 12 / (L * b * T / 2), rel=1e-12)
    assert h.midship_area == pytest.approx(b * T / 2, rel=1e-12)
    assert h.cb == pytest.approx(0.5, rel=1e-12)


def test_vertical_cylinder_polygon_exact_and_order():
    R, T = 2.0, 1.5
    errs, ns = [], [16, 32, 64, 128]
    for n in ns:
        h = hydrostatics(make_body(shapes.cylinder(R, 4.0, "z", (0, 0, 2.0), n=n)), draft=T)
        poly_area = n / 2 * R ** 2 * math.sin(2 * math.pi / n)   # the inscribed n-gon
        assert h.volume == pytest.approx(poly_area * T, rel=1e-12)
        assert h.waterplane_area == pytest.approx(poly_area, rel=1e-12)
        errs.append(h.volume / (math.pi * R ** 2 * T) - 1)
    assert 1.9 < slope(ns, errs) < 2.1


def test_horizontal_cylinder_order():
    R, L = 1.0, 5.0
    T = 0.6                                     # below the axis
    c = R - T
    alpha = math.acos(c / R)
    area = R ** 2 * (alpha - math.sin(alpha) * math.cos(alpha))
    ns, errs = [32, 64, 128, 256], []
    for n in ns:
        body = make_body(shapes.cylinder(R, L, "x", (0, 0, R), n=n))
        h = hydrostatics(body, draft=T, x_ref=0.0)
        errs.append(h.volume / (area * L) - 1)
    assert 1.8 < slope(ns, errs) < 2.2
    assert abs(errs[-1]) < 1e-3


def test_sphere_order():
    R, T = 1.0, 0.7
    V = math.pi * T ** 2 * (3 * R - T) / 3
    zb = R - 3 * (2 * R - T) ** 2 / (4 * (3 * R - T))          # centroid of a cap
    a = math.pi * (R ** 2 - (R - T) ** 2)
    bm = math.pi * (R ** 2 - (R - T) ** 2) ** 2 / 4 / V
    ns, ev, eb, ea, em = [32, 64, 128, 256], [], [], [], []
    for n in ns:
        h = hydrostatics(make_body(shapes.sphere(R, (0, 0, R), n=n)), draft=T, x_ref=0.0)
        ev.append(h.volume / V - 1)
        eb.append(h.vcb - zb)
        ea.append(h.waterplane_area / a - 1)
        em.append(h.bmt / bm - 1)
    for e in (ev, ea, em):
        assert 1.8 < slope(ns, e) < 2.2
    assert abs(ev[-1]) < 1e-3 and abs(eb[-1]) < 1e-3


def test_wigley_closed_forms_second_order():
    L, B, T = 100.0, 10.0, 6.25
    ref = {"volume": 4 / 9 * L * B * T, "waterplane_area": 2 / 3 * L * B, "vcb": 5 * T / 8,
           "bmt": 3 * B ** 2 / (35 * T), "bml": 3 * L ** 2 / (40 * T)}
    ns = [20, 40, 80, 160]
    errs = {k: [] for k in ref}
    for n in ns:
        h = hydrostatics(make_body(shapes.wigley(L, B, T, nx=n, nz=n // 2)), draft=T)
        for k in ref:
            errs[k].append(getattr(h, k) / ref[k] - 1)
    for k in ref:
        assert 1.9 < slope(ns, errs[k]) < 2.1, k
        assert abs(errs[k][-1]) < 1e-3, k


# ---- exact against an independent computation ----------------------------------------

PLANES = [(1.0, 0, 0), (1.7, 12.0, 0), (1.3, 35.0, 4.0), (2.0, -60.0, -8.0), (2.5, 150.0, 3.0)]


@pytest.mark.parametrize("shape", ["box", "sphere", "wigley", "cylinder"])
def test_against_trimesh_slice_and_cap(shape):
    if shape == "box":
        vf = shapes.box(6.0, 3.0, 4.0, n=(3, 2, 2))
    elif shape == "sphere":
        vf = shapes.sphere(2.0, (3.0, 0.0, 2.0), n=24)
    elif shape == "wigley":
        vf = shapes.wigley(6.0, 2.0, 2.0, depth=4.0, nx=24, nz=10)
    else:
        vf = shapes.cylinder(1.5, 6.0, "x", (3.0, 0.0, 2.0), n=20)
    body = make_body(vf)
    for d, heel, trim in PLANES:
        plane = Plane.from_draft(d, heel, trim, 3.0)
        h = hydrostatics(body, plane=plane)
        vol, cm = trimesh_below(*vf, plane)
        assert h.volume == pytest.approx(vol, rel=1e-9)
        np.testing.assert_allclose(h.cob, cm, rtol=0, atol=1e-9 * 6)
        # Route 1 (waterline polygons) and route 2 (wet surface) agree to round-off.
        assert h.polygon["area"] == pytest.approx(h.waterplane_area, rel=1e-10)


def test_dtc_against_trimesh():
    v, f = reference_mesh("DTC-scaled.stl.gz")
    body = make_body((v, f))
    for heel in (0.0, 20.0):
        plane = Plane.from_draft(0.244, heel, 0.5, 3.0)
        h = hydrostatics(body, plane=plane)
        vol, cm = trimesh_below(v, f, plane)
        assert h.volume == pytest.approx(vol, rel=1e-9)
        np.testing.assert_allclose(h.cob, cm, atol=1e-9 * 6)


# ---- invariance and consistency ------------------------------------------------------

def rotation(ax, ay, az):
    cx, sx, cy, sy, cz, sz = (math.cos(ax), math.sin(ax), math.cos(ay), math.sin(ay),
                              math.cos(az), math.sin(az))
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def test_moving_body_and_plane_together_changes_nothing():
    v, f = shapes.wigley(8.0, 2.0, 1.5, depth=3.0, nx=30, nz=12)
    plane = Plane.from_draft(1.1, 17.0, 3.0, 4.0)
    h0 = hydrostatics(make_body((v, f)), plane=plane)
    R = rotation(0.3, -0.7, 1.1)
    t = np.array([120.0, -45.0, 30.0])
    plane2 = Plane(R @ plane.point + t, R @ plane.normal)
    h1 = hydrostatics(make_body((v @ R.T + t, f)), plane=plane2)
    assert h1.volume == pytest.approx(h0.volume, rel=1e-11)
    np.testing.assert_allclose(h1.cob, R @ h0.cob + t, atol=1e-9)
    for k in ("waterplane_area", "wetted_area"):
        assert getattr(h1, k) == pytest.approx(getattr(h0, k), rel=1e-10)
    # Second moments: the polar moment is frame-free.
    assert h1.it + h1.il == pytest.approx(h0.it + h0.il, rel=1e-10)


def test_split_into_touching_components_changes_nothing():
    whole = make_body(shapes.box(10.0, 4.0, 3.0, n=(4, 2, 2)))
    a = shapes.box(4.0, 4.0, 3.0, origin=(0, 0, 0), n=(2, 2, 2))
    b = shapes.box(6.0, 4.0, 3.0, origin=(4.0, 0, 0), n=(2, 2, 2))
    split = Body([Component("aft", "hull", *a), Component("fwd", "hull", *b)])
    assert split.contact_area == pytest.approx(12.0, abs=1e-12)
    # Every reported quantity, wetted area included (the contact faces are not wetted).
    keys = [k for k in ROW_KEYS if k not in ("draft", "heel", "trim")] + ["lcf", "tcf"]
    for heel, trim in ((0, 0), (25.0, 2.0)):
        h0 = hydrostatics(whole, draft=1.3, heel=heel, trim=trim, x_ref=5.0)
        h1 = hydrostatics(split, draft=1.3, heel=heel, trim=trim, x_ref=5.0)
        for k in keys:
            assert getattr(h1, k) == pytest.approx(getattr(h0, k), rel=1e-11, abs=1e-10), k
        np.testing.assert_allclose(h1.cob, h0.cob, atol=1e-12)
        for k, v in h0.polygon.items():
            assert h1.polygon[k] == pytest.approx(v, rel=1e-11, abs=1e-10), k
    t0 = upright_table(whole, [0.7, 1.3, 2.9], x_ref=5.0)
    t1 = upright_table(split, [0.7, 1.3, 2.9], x_ref=5.0)
    for r0, r1 in zip(t0, t1):
        for k in keys:
            assert getattr(r1, k) == pytest.approx(getattr(r0, k), rel=1e-11, abs=1e-10), k


@pytest.mark.parametrize("axis", ["x", "z"])
def test_split_into_touching_components_changes_no_coefficient(axis):
    """Touching components are one hull for the coefficients: the per-hull record, the
    C_B the weather criterion takes and the notes are the whole body's."""
    from trihydro.stability.coefficients import add_hull_coefficients
    whole = make_body(shapes.box(10.0, 4.0, 3.0, n=(4, 2, 2)))
    if axis == "x":
        a = shapes.box(4.0, 4.0, 3.0, n=(2, 2, 2))
        b = shapes.box(6.0, 4.0, 3.0, origin=(4.0, 0, 0), n=(2, 2, 2))
    else:
        a = shapes.box(10.0, 4.0, 1.0, n=(2, 2, 1))
        b = shapes.box(10.0, 4.0, 2.0, origin=(0, 0, 1.0), n=(3, 1, 2))
    split = Body([Component("lower", "hull", *a), Component("upper", "hull", *b)])
    attitudes = ((1.0, 0, 0), (1.0, 5.0, 0), (2.0, 20.0, 3.0), (0.5, 0, 0), (2.5, 0, 0))
    planes = [Plane.from_draft(d, heel, trim, 5.0) for d, heel, trim in attitudes]
    rows = []
    for body in (whole, split):
        res = [hydrostatics(body, plane=p, x_ref=5.0) for p in planes]
        rows.append(add_hull_coefficients(body, [h.as_row() for h in res], res))
    # The upper part joins where the contact (z = 1) is under water, not at or above it
    # (level at draft 1 or 0.5: the upper part is dry, a hull of its own with no record).
    joined = [axis == "x" or heel != 0 or d > 1.0 for d, heel, _ in attitudes]
    for r0, r1, j in zip(*rows, joined):
        assert len(r1["hulls"]) == 1
        assert r1["hulls"][0]["name"] == ("lower+upper" if j else "lower")
        for k in ("cb", "cm", "cp", "cwp", "cb_criteria"):
            assert r1[k] == pytest.approx(r0[k], rel=1e-11), k
        for k in ("volume", "lwl", "bwl", "draft", "cb", "cm", "cp", "cwp"):
            assert r1["hulls"][0][k] == pytest.approx(r0["hulls"][0][k], rel=1e-11), k
        assert r1["cb_criteria_from"] == r0["cb_criteria_from"] == "overall"
        assert r1["coefficient_notes"] == r0["coefficient_notes"]


@pytest.mark.parametrize("one_mesh", [False, True])
def test_a_thin_rudder_sets_neither_the_waterline_length_nor_the_perpendiculars(one_mesh):
    """A rudder blade 0.2 mm thick across the waterline (its own component, or a second
    shell of the hull's mesh): L_WL, B_WL, MCT, the coefficients and the default AP are
    the hull's; a note says so; its volume counts."""
    from trihydro.hydro.references import perpendiculars
    hull = shapes.box(10.0, 4.0, 3.0)
    blade = shapes.box(1.0, 2e-4, 2.0, origin=(-1.0, 0, 0))
    if one_mesh:
        v = np.concatenate([hull[0], blade[0]])
        body = Body([Component("hull", "hull", v,
                               np.concatenate([hull[1], blade[1] + len(hull[0])]))])
    else:
        body = Body([Component("hull", "hull", *hull), Component("rudder", "hull", *blade)])
    box = make_body(hull)
    for heel, trim in ((0, 0), (10.0, 0.5)):
        h0 = hydrostatics(box, draft=1.0, heel=heel, trim=trim, x_ref=5.0)
        h1 = hydrostatics(body, draft=1.0, heel=heel, trim=trim, x_ref=5.0)
        assert (h1.lwl, h1.bwl) == (h0.lwl, h0.bwl)
        assert h1.volume > h0.volume
        assert h1.mct == pytest.approx(h0.mct, rel=1e-4)
    assert hydrostatics(body, draft=1.0).volume == pytest.approx(40.0002, rel=1e-12)
    t = upright_table(body, [0.5, 1.0], x_ref=5.0)
    assert [r.lwl for r in t] == [10.0, 10.0]
    assert perpendiculars(body, say=False)[:2] == (0.0, 10.0)
    assert any("narrower (its y extent) than 5 % of the broadest hull: an appendage" in m
               for m in h1.notes)


def test_a_catamaran_meshed_as_one_component_has_the_two_components_coefficients():
    """Two separate closed shells of one hull component are two hulls (and a void stays
    with its solid): every per-hull record, the weather criterion's C_B and the notes
    are those of the same hulls given as two components."""
    from trihydro.stability.coefficients import add_hull_coefficients
    port = shapes.box(10.0, 2.0, 3.0, origin=(0, -3.0, 0), n=(2, 1, 1))
    stbd = shapes.box(10.0, 2.0, 3.0, origin=(0, 3.0, 0), n=(1, 2, 1))
    void = shapes.box(2.0, 1.0, 1.0, origin=(4.0, 3.0, 1.5))
    stbd = (np.concatenate([stbd[0], void[0]]),
            np.concatenate([stbd[1], void[1][:, ::-1] + len(stbd[0])]))
    two = Body([Component("port", "hull", *port), Component("stbd", "hull", *stbd)])
    one = Body([Component("cat", "hull", np.concatenate([port[0], stbd[0]]),
                          np.concatenate([port[1], stbd[1] + len(port[0])]))])
    planes = [Plane.from_draft(d, heel, trim, 5.0)
              for d, heel, trim in ((1.0, 0, 0), (1.0, 5.0, 0), (2.0, 20.0, 3.0),
                                    (2.5, 0, 0))]
    rows = []
    for body in (two, one):
        res = [hydrostatics(body, plane=p, x_ref=5.0) for p in planes]
        rows.append(add_hull_coefficients(body, [h.as_row() for h in res], res))
    for r0, r1 in zip(*rows):
        assert [h["name"] for h in r1["hulls"]] == ["cat:0", "cat:1,2"]   # 2: the void
        assert len(r0["hulls"]) == 2
        for h0, h1 in zip(r0["hulls"], r1["hulls"]):
            for k in ("volume", "lwl", "bwl", "draft", "cb", "cm", "cp", "cwp"):
                assert h1[k] == pytest.approx(h0[k], rel=1e-11), k
        assert r1["cb_criteria"] == pytest.approx(r0["cb_criteria"], rel=1e-11)
        assert r0["cb_criteria_from"] == 'hull "port"'
        assert r1["cb_criteria_from"] == 'hull "cat:0"'
        # The same notes, each hull's under its name in each model.
        names = {'hull "%s"' % h1["name"]: 'hull "%s"' % h0["name"]
                 for h0, h1 in zip(r0["hulls"], r1["hulls"])}
        same = []
        for n in r1["coefficient_notes"]:
            for a, b in names.items():
                n = n.replace(a, b)
            same.append(n)
        assert same == r0["coefficient_notes"]
        assert r1["coefficient_notes"][0].startswith("2 hulls in the water")


def test_two_waterplane_routes_agree():
    body = make_body(shapes.sphere(3.0, (0, 0, 3.0), n=40))
    for d, heel, trim in PLANES:
        h = hydrostatics(body, plane=Plane.from_draft(d, heel, trim, 0.0))
        pol = h.polygon
        assert pol["area"] == pytest.approx(h.waterplane_area, rel=1e-11)
        Q = h.plane.frame()
        xf, yf, _ = Q @ (h.cof - h.plane.point)
        assert pol["sx"] / pol["area"] == pytest.approx(xf, abs=1e-10)
        assert pol["sy"] / pol["area"] == pytest.approx(yf, abs=1e-10)
        assert pol["iyy"] - pol["area"] * yf ** 2 == pytest.approx(h.it, rel=1e-10)
        assert pol["ixx"] - pol["area"] * xf ** 2 == pytest.approx(h.il, rel=1e-10)


def test_upright_table_equals_single_attitudes():
    body = make_body(shapes.wigley(nx=60, nz=20))
    drafts = np.arange(0.8, 7.01, 0.1)
    rows = upright_table(body, drafts)
    assert len(rows) == len(drafts)
    for r in rows[::7]:
        h = hydrostatics(body, draft=r.draft)
        for k in ("volume", "vcb", "lcb", "waterplane_area", "it", "il", "wetted_area",
                  "midship_area", "lwl", "bwl"):
            assert getattr(r, k) == pytest.approx(getattr(h, k), rel=1e-10, abs=1e-10), k


def test_waterline_loops_close_and_match_area():
    # A trimaran-like body: three separate hulls give three loops.
    comps = [Component("main", "hull", *shapes.wigley(20, 2, 2, depth=3, nx=30, nz=10)),
             Component("port", "hull", *shapes.wigley(10, 1, 1, depth=2, nx=20, nz=8, x0=5)),
             Component("stbd", "hull", *shapes.wigley(10, 1, 1, depth=2, nx=20, nz=8, x0=5))]
    comps[1].vertices = comps[1].vertices + [0, 4.0, 0.6]
    comps[2].vertices = comps[2].vertices + [0, -4.0, 0.6]
    body = Body(comps)
    h = hydrostatics(body, draft=1.2, heel=3.0)
    loops = h.loops()
    assert len(loops) == 3 and not h.open_chains()
    total = 0.0
    for lp in loops:
        assert np.abs(h.plane.heights(lp)).max() < 1e-12
        seg = np.stack([lp, np.roll(lp, -1, axis=0)], axis=1)
        total += polygon_properties(seg, h.plane.point, h.plane.frame())["area"]
    assert total == pytest.approx(h.waterplane_area, rel=1e-11)
    # Before the side hulls touch the water there is one loop.
    assert len(hydrostatics(body, draft=0.5).loops()) == 1


def test_vertices_exactly_on_the_plane():
    # Grid vertices at z = 1.5 exactly on the waterplane: no sliver, no lost area.
    body = make_body(shapes.box(10.0, 4.0, 3.0, n=(4, 4, 2)))
    h = hydrostatics(body, draft=1.5)
    assert h.volume == pytest.approx(60.0, rel=1e-14)
    assert h.waterplane_area == pytest.approx(40.0, rel=1e-14)
    assert h.polygon["area"] == pytest.approx(40.0, rel=1e-14)
    loops = h.loops()
    assert len(loops) == 1
    assert h.wetted_area == pytest.approx(40 + 2 * 14 * 1.5, rel=1e-13)


def test_plane_conventions():
    k = Plane.from_draft(2.0, 10.0, 0.0).normal
    assert k[1] > 0                     # heel > 0: port rises, starboard goes down
    k = Plane.from_draft(2.0, 0.0, 5.0).normal
    assert k[0] < 0                     # trim > 0: the bow goes down
    pl = Plane.from_draft(2.0, 23.0, -4.0, x_ref=7.0)
    heel, trim = pl.angles()
    assert (heel, trim) == pytest.approx((23.0, -4.0))
    assert pl.draft_at(7.0) == pytest.approx(2.0)
    # Upside down is a heel of 180 degrees.
    assert Plane.from_draft(2.0, 180.0, 0.0).normal[2] == pytest.approx(-1.0)


@pytest.mark.parametrize("draft", [0.5, 0.3])
def test_loops_that_touch_at_one_point_stay_closed(draft):
    # Two cubes in one mesh sharing only a vertical edge: the waterline loops touch there
    # (at a mesh vertex for draft 0.5, mid-edge for 0.3).
    va, fa = shapes.box(1, 1, 1, origin=(0, 0.5, 0), n=(2, 2, 2))
    vb, fb = shapes.box(1, 1, 1, origin=(1, 1.5, 0), n=(2, 2, 2))
    v, f = shapes.weld(np.concatenate([va, vb]), np.concatenate([fa, fb + len(va)]))
    body = Body([Component("pinched", "hull", v, f)])
    h = hydrostatics(body, draft=draft, x_ref=1.0)
    assert h.volume == pytest.approx(2 * draft, rel=1e-13)
    loops = h.loops()
    assert not h.open_chains()
    assert sum(len(lp) for lp in loops) == len(h.segments) - (h.keys[:, 0] == h.keys[:, 1]).sum()
    total = sum(polygon_properties(np.stack([lp, np.roll(lp, -1, 0)], 1), h.plane.point,
                                   h.plane.frame())["area"] for lp in loops)
    assert total == pytest.approx(2.0, rel=1e-13)


def test_upright_tables_in_chunks_of_drafts_give_the_same_bits(monkeypatch):
    """Drafts are cut in chunks of at most PAIRS_PER_CHUNK (triangle, draft) pairs: any
    chunking, drafts in any order, gives every row to the last bit, loops included."""
    from trihydro.hydro import kernel
    body = make_body(shapes.wigley(nx=60, nz=20))
    drafts = np.concatenate([np.arange(0.8, 7.01, 0.1), [3.05, 0.85, 6.95]])
    whole = upright_table(body, drafts)
    monkeypatch.setattr(kernel, "PAIRS_PER_CHUNK", 50)     # every draft its own chunk
    chunked = upright_table(body, drafts)
    for x, y in zip(whole, chunked):
        assert x.as_dict() == y.as_dict()
        assert [lp.tolist() for lp in x.loops()] == [lp.tolist() for lp in y.loops()]


def test_an_upright_table_that_would_cut_too_many_triangles_is_refused(monkeypatch):
    from trihydro import TrihydroError, limits
    body = make_body(shapes.wigley(nx=60, nz=20))
    monkeypatch.setattr(limits, "MAX_CUT_PAIRS", 1000)
    with pytest.raises(TrihydroError, match=r"the waterlines of 621 drafts cross \d+ "
                       r"triangles in all .* more than the limit of 1000 .*give fewer"):
        upright_table(body, np.arange(0.8, 7.01, 0.01))


def test_upright_tables_of_big_models_sum_again_the_same_bits():
    # Above UPRIGHT_SUMS_MAX triangles the index keeps only every UPRIGHT_STRIDE-th row
    # of its prefix sums: the rows the drafts need are summed from the checkpoint before
    # them in the order of the full sums, so every number is the same to the last bit.
    from trihydro.geometry import moments, shapes
    v, f = shapes.sphere(2.0, (0, 0, 2.0), n=48)
    drafts = np.linspace(0.1, 3.9, 17)
    cached = make_body((v, f))
    streamed = make_body((v, f))
    streamed.UPRIGHT_SUMS_MAX = 0
    a = upright_table(cached, drafts)
    b = upright_table(streamed, drafts)
    ix = streamed.upright_index()
    assert "cum" in cached.upright_index() and "cum" not in ix
    assert len(ix["ckpt"]) == len(f) // streamed.UPRIGHT_STRIDE + 1
    for x, y in zip(a, b):
        assert x.as_dict() == y.as_dict()
    rows = np.array([0, 1, 63, 64, 65, 127, 128, 500, len(f)])
    full = moments.moment_prefix(cached.tris, cached.origin, chunk=64)
    part = moments.moment_prefix(cached.tris, cached.origin, chunk=64, rows=rows)
    assert np.array_equal(full[rows], part)
    ckpt = moments.moment_prefix(cached.tris, cached.origin, chunk=128, stride=64)
    assert np.array_equal(ckpt, full[::64])
    assert np.array_equal(
        moments.prefix_rows(ckpt, 64, rows, cached.tris, cached.origin), full[rows])


def test_wet_moments_equal_every_triangle_clipped():
    # The solver's path sums whole triangles from the prefix sums and one tip per cut
    # triangle; the reference clips every triangle of the mesh (clip_below) and sums
    # their moments directly. Weighted parts (lost buoyancy) and vertices exactly on the
    # plane included; the waterline is clip_below's, segment for segment.
    from trihydro.geometry.clip import clip_below
    from trihydro.geometry.moments import triangle_moments
    from trihydro.hydro.body import Solid
    from trihydro.hydro.kernel import heights, wet_moments
    hull = Component("wigley", "hull", *shapes.wigley(nx=40, nz=16))
    box = Component("box", "hull", *shapes.box(20.0, 2.0, 1.5, origin=(-10.0, 0.0, 0.5),
                                               n=(4, 2, 3)))
    rng = np.random.default_rng(7)
    for solid in (Solid([hull]), Solid([hull, box], weights=[1.0, -0.7])):
        w = solid.weight if solid.weight is not None else np.ones(len(solid.faces))
        planes = [Plane([0.0, 0.0, 2.0], [0.0, 0.0, 1.0])]      # through vertex rows
        for _ in range(40):
            k = rng.normal(size=3)
            k[2] = abs(k[2]) + 0.3
            planes.append(Plane(solid.lo + rng.random(3) * (solid.hi - solid.lo), k))
        for pl in planes:
            s = heights(solid.tris, pl)
            wet, seg, keys, src, _ = clip_below(solid.tris, s, solid.faces,
                                                len(solid.vertices), return_index=True)
            ref = w[src] @ triangle_moments(wet, solid.origin)
            mom, seg2, keys2 = wet_moments(solid, pl)
            scale = np.abs(np.cumsum(triangle_moments(solid.tris, solid.origin), axis=0)).max(axis=0)
            assert np.all(np.abs(mom - ref) <= 1e-12 * scale)
            order = np.lexsort(keys.T)
            assert np.array_equal(keys[order], keys2[np.lexsort(keys2.T)])
            assert np.array_equal(seg[order], seg2[np.lexsort(keys2.T)])


def test_prefix_sums_at_leaf_rows_give_the_full_prefix_answers(monkeypatch):
    """Above Solid.LEAF_SUMS_MIN triangles the prefix sums are kept at the tree's leaf
    boundaries only (and T) and the whole triangles of the leaves a plane opens are summed
    directly: the same integrals, to round-off, at any plane, with weights too."""
    from trihydro.geometry.plane import Plane as P
    from trihydro.hydro.body import Solid
    from trihydro.hydro.kernel import wet_state
    v, f = shapes.sphere(2.0, (0.0, 0.0, 2.0), n=37)
    bv, bf = shapes.box(3.0, 2.0, 1.5, origin=(-0.5, 0.0, 0.5), n=(5, 3, 2))
    parts = [Component("ball", "hull", v, f), Component("box", "hull", bv, bf)]
    full = Body(parts[:1])
    weighted = Solid(parts, weights=[1.0, -0.9])
    monkeypatch.setattr(Solid, "LEAF_SUMS_MIN", 0)
    leaf = Body(parts[:1])
    leaf_weighted = Solid(parts, weights=[1.0, -0.9])
    assert full.cum_stride == 1 and leaf.cum_stride == leaf.tree.leaf == 8
    assert len(leaf.faces) % 8 and len(leaf.cum) == -(-len(leaf.faces) // 8) + 1
    rng = np.random.default_rng(3)
    for _ in range(30):
        n = rng.normal(size=3)
        n[2] = abs(n[2]) + 0.2
        plane = P([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.2, 3.8)], n)
        for a, b in ((leaf, full), (leaf_weighted, weighted)):
            x, y = wet_state(a, plane, check=False), wet_state(b, plane, check=False)
            for q in ("volume", "awp", "it", "il", "ixy"):
                assert getattr(x, q) == pytest.approx(getattr(y, q), rel=1e-12, abs=1e-12), q
            assert x.cob == pytest.approx(y.cob, rel=1e-12, abs=1e-12)
            assert x.cof == pytest.approx(y.cof, rel=1e-12, abs=1e-12)
    assert hydrostatics(leaf, draft=2.0).volume == pytest.approx(
        hydrostatics(full, draft=2.0).volume, rel=1e-13)


def test_small_paths_of_the_moments_and_the_tips_give_the_same_bits(monkeypatch):
    """moments_cm and lone_tips work on whole blocks up to a size (fewer numpy calls) and
    row by row above it: the same operations in the same order, so bit for bit the same
    results, with vertices on the plane (s = ±0) among the cut triangles."""
    from trihydro.geometry import clip, moments
    from trihydro.geometry.clip import lone_tips, wet_codes
    from trihydro.geometry.moments import moments_cm
    rng = np.random.default_rng(11)
    cases = []
    for m in (0, 1, 7, 64, 700):
        tris = rng.normal(size=(m, 3, 3)) * 10.0
        s = rng.normal(size=(m, 3))
        s[rng.random(size=(m, 3)) < 0.2] = 0.0
        s[rng.random(size=(m, 3)) < 0.1] = -0.0
        faces = rng.integers(0, 500, size=(m + 3, 3))
        rows = rng.permutation(m + 3)[:m]
        cases.append((tris, s, faces, rows))

    def run():
        out = []
        for tris, s, faces, rows in cases:
            code, nwet = wet_codes(s)
            tip, *rest = lone_tips(tris, s, code, nwet, faces, rows, 500)
            out.append([np.array(x) for x in tip] + [np.array(x) for x in rest[:4]]
                       + [rest[4], moments_cm(*tip), moments_cm(*(t[:, ::-1] for t in tip))])
        return out

    small = run()
    assert sum(len(c[3]) for c in small) > 300          # cut triangles, of both kinds
    monkeypatch.setattr(moments, "SMALL", -1)
    monkeypatch.setattr(clip, "SMALL_CUT", -1)
    for a, b in zip(small, run()):
        for x, y in zip(a, b):
            if isinstance(x, np.ndarray):
                assert x.shape == y.shape and x.dtype == y.dtype
                assert np.array_equal(x.view(np.uint8), y.view(np.uint8))
            else:
                assert x == y


def _clipped_rectangle_area(y0, y1, z0, z1, a, b, c):
    """Area of the rectangle [y0, y1] x [z0, z1] where a y + b z < c (polygon clipping)."""
    poly = [(y0, z0), (y1, z0), (y1, z1), (y0, z1)]
    out = []
    for i in range(4):
        p, q = poly[i], poly[(i + 1) % 4]
        fp, fq = a * p[0] + b * p[1] - c, a * q[0] + b * q[1] - c
        if fp < 0:
            out.append(p)
        if (fp < 0) != (fq < 0):
            t = fp / (fp - fq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return 0.5 * abs(sum(out[i][0] * out[(i + 1) % len(out)][1]
                         - out[(i + 1) % len(out)][0] * out[i][1] for i in range(len(out))))


@pytest.mark.parametrize("normal", [(0, 0, 1), (-0.3, 0.2, 0.9), (-1, 0, 1e-8),
                                    (-1, 0, 1e-9), (-1, 0.4, 1e-12), (0.2, 1.0, 0.0),
                                    (0.5, -0.6, -0.6), (-1, 1e-13, 0)])
def test_the_midship_area_is_the_stations_at_every_attitude(normal):
    # The station x = 5 of a 10 x 4 x 3 box is the rectangle |y| <= 2, 0 <= z <= 3; under
    # the plane k.(r - p) < 0 it is that rectangle clipped by k_y y + k_z z < k.p - 5 k_x.
    # No fallback near a plane on end: the area is continuous (it was 20 m², more than the
    # station, at k_z = 1e-9 and 4 m² at 1e-8).
    from trihydro.geometry.plane import Plane
    body = Body([Component("b", "hull", *shapes.box(10.0, 4.0, 3.0))])
    k = np.asarray(normal, float) / np.linalg.norm(normal)
    p = np.array([5.3, 0.1, 1.2])
    h = hydrostatics(body, plane=Plane(p, k), x_ref=5.0)
    exact = _clipped_rectangle_area(-2.0, 2.0, 0.0, 3.0, k[1], k[2], k @ p - 5.0 * k[0])
    assert h.midship_area == pytest.approx(exact, rel=1e-12, abs=1e-12)


def test_a_model_far_off_the_centreplane_keeps_its_digits():
    """A hull at y = 6.7e6 (UTM) under the plane through (x_ref, 0, T): the moments were
    shifted 6.7e6 m and taken back by parallel axes, losing 2 % of BM_T. Taken about a
    point near the body, every quantity is the centred hull's to 1e-9 (relative), on
    every path: a given plane, the upright table and the solvers' wet state."""
    from trihydro.hydro.kernel import wet_state
    v, f = shapes.wigley(20.0, 2.0, 1.5, depth=3.0, nx=40, nz=12)
    shift = np.array([0.0, 6.7e6, 0.0])
    centred, far = make_body((v, f)), make_body((v + shift, f))
    k = np.array([0.0, -math.sin(math.radians(10.0)), math.cos(math.radians(10.0))])
    e = np.cross(k, [1.0, 0.0, 0.0])                    # in the plane, across
    p = np.array([10.0, 0.0, 1.0])
    p_far = p + shift - 6.7e6 * e / e[1]                # the same plane, point at y = 0
    assert abs(p_far[1]) < 1e-6
    pairs = [(hydrostatics(centred, plane=Plane(p, k)),
              hydrostatics(far, plane=Plane(p_far, k))),
             (upright_table(centred, [1.0])[0], upright_table(far, [1.0])[0])]
    for a, b in pairs:
        for q in ("volume", "it", "il", "bmt", "bml", "kmt", "kml", "waterplane_area",
                  "wetted_area", "lwl", "bwl", "mct"):
            assert getattr(b, q) == pytest.approx(getattr(a, q), rel=1e-9), q
        np.testing.assert_allclose(b.cob - shift, a.cob, rtol=0, atol=2e-9)
        np.testing.assert_allclose(b.cof - shift, a.cof, rtol=0, atol=2e-9)
    sa, sb = wet_state(centred, Plane(p, k)), wet_state(far, Plane(p_far, k))
    for q in ("volume", "it", "il", "awp"):
        assert getattr(sb, q) == pytest.approx(getattr(sa, q), rel=1e-9), q
    np.testing.assert_allclose(sb.cob - shift, sa.cob, rtol=0, atol=2e-9)


def _rows(body, attitudes, x_ref=5.0):
    from trihydro.stability.coefficients import add_hull_coefficients
    res = [hydrostatics(body, plane=Plane.from_draft(d, heel, trim, x_ref), x_ref=x_ref)
           for d, heel, trim in attitudes]
    return add_hull_coefficients(body, [h.as_row() for h in res], res)


def test_a_dry_bridge_deck_joins_no_hulls():
    """The hulls are the separate bodies in the water: a bridge deck touching both
    demihulls above the waterline joins nothing, and (dry) has no record; every per-hull
    record, the weather criterion's C_B and the notes are those of the catamaran without
    it (findingsE F6). A plane that wets the contact joins them."""
    port = shapes.box(10.0, 2.0, 3.0, origin=(0, -3.0, 0), n=(2, 1, 1))
    stbd = shapes.box(10.0, 2.0, 3.0, origin=(0, 3.0, 0), n=(1, 2, 1))
    deck = shapes.box(10.0, 8.0, 1.0, origin=(0, 0, 3.0), n=(3, 4, 1))
    bare = Body([Component("port", "hull", *port), Component("stbd", "hull", *stbd)])
    decked = Body([Component("port", "hull", *port), Component("stbd", "hull", *stbd),
                   Component("deck", "hull", *deck)])
    assert decked.touching_shells
    attitudes = ((1.0, 0, 0), (1.0, 5.0, 0), (1.5, 10.0, 2.0), (2.5, 0, 0), (3.0, 0, 0))
    r0s, r1s = _rows(bare, attitudes), _rows(decked, attitudes)
    for r0, r1 in zip(r0s, r1s):
        assert [h["name"] for h in r1["hulls"]] == ["port", "stbd"]
        for h0, h1 in zip(r0["hulls"], r1["hulls"]):
            for k in ("volume", "lwl", "bwl", "draft", "waterplane_area", "midship_area",
                      "cb", "cm", "cp", "cwp"):
                assert h1[k] == pytest.approx(h0[k], rel=1e-11), k
        assert r1["cb_criteria"] == pytest.approx(r0["cb_criteria"], rel=1e-11)
        assert r1["cb_criteria_from"] == r0["cb_criteria_from"] == 'hull "port"'
        assert r1["coefficient_notes"][0].startswith("2 hulls in the water")
    assert r1s[0]["cb_criteria"] == pytest.approx(1.0, rel=1e-12)
    # At draft 3.5 the deck's underside is wet, the three are one hull; heeled 20 deg at
    # draft 3 only its contact with the low demihull is.
    wet = _rows(decked, [(3.5, 0, 0), (3.0, 20.0, 0)])
    assert [h["name"] for h in wet[0]["hulls"]] == ["port+stbd+deck"]
    assert [h["name"] for h in wet[1]["hulls"]] == ["port+deck", "stbd"]


def test_each_hull_takes_its_draft_from_the_baseline_not_a_fin_tip():
    """T_i of each hull is read from the baseline (z = 0) as the overall T: a keel fin
    below it does not count (a demihull's C_B 1 on its draft, not 0.5 on the fin tip's),
    on a single hull the per-hull record is the overall one, and an ama riding above
    z = 0 keeps its own immersed depth (findingsE F5)."""
    def fin(y):
        return shapes.box(4.0, 0.1, 1.0, origin=(3.0, y, -1.0))
    port = shapes.box(10.0, 2.0, 3.0, origin=(0, -3.0, 0))
    stbd = shapes.box(10.0, 2.0, 3.0, origin=(0, 3.0, 0))
    cat = Body([Component("p", "hull", *port), Component("pf", "hull", *fin(-3.0)),
                Component("s", "hull", *stbd), Component("sf", "hull", *fin(3.0))])
    bare = Body([Component("p", "hull", *port), Component("s", "hull", *stbd)])
    attitudes = ((1.0, 0, 0), (1.5, 0, 0.5), (1.5, 5.0, 0))
    for r0, r in zip(_rows(bare, attitudes), _rows(cat, attitudes)):
        assert [h["name"] for h in r["hulls"]] == ["p+pf", "s+sf"]
        for h0, h in zip(r0["hulls"], r["hulls"]):
            assert h["draft"] == pytest.approx(h0["draft"], rel=1e-12)
            assert h["cb"] == pytest.approx(h["volume"] / (h0["volume"] / h0["cb"]),
                                            rel=1e-12)
    r = _rows(cat, ((1.0, 0, 0),))[0]
    assert r["hulls"][0]["draft"] == 1.0 and r["cb_criteria"] == pytest.approx(1.02)
    one = Body([Component("hull", "hull", *port), Component("fin", "hull", *fin(-3.0))])
    for r in _rows(one, ((1.0, 0, 0), (2.0, 0, 0))):
        (h,) = r["hulls"]
        assert h["name"] == "hull+fin" and h["draft"] == r["draft"]
        for k in ("cb", "cm", "cwp"):
            assert h[k] == pytest.approx(r[k], rel=1e-12), k
    # A trimaran: the amas' keels at z = 0.6, above the main hull's at z = 0.
    main = shapes.box(10.0, 4.0, 3.0)
    tri = Body([Component("main", "hull", *main)]
               + [Component(n, "hull", *shapes.box(8.0, 1.0, 2.0, origin=(1.0, y, 0.6)))
                  for n, y in (("ap", -5.0), ("as", 5.0))])
    r = _rows(tri, ((1.0, 0, 0),))[0]
    assert [(h["name"], h["draft"]) for h in r["hulls"]] == [
        ("main", 1.0), ("ap", pytest.approx(0.4, rel=1e-12)),
        ("as", pytest.approx(0.4, rel=1e-12))]
    assert [h["cb"] for h in r["hulls"]] == pytest.approx([1.0, 1.0, 1.0], rel=1e-12)


def test_slender_amas_are_hulls_and_rudders_appendages():
    """An appendage is thin and short: slender amas (4 % of the main hull's breadth, its
    full length) set B_WL, and get no note; two rudder blades are left out, and their
    note speaks of them in the plural (findingsE F11)."""
    main = shapes.box(100.0, 16.0, 8.0)
    amas = [Component(n, "hull", *shapes.box(100.0, 0.64, 4.0, origin=(0.0, y, 0.0)))
            for n, y in (("ap", -12.0), ("as", 12.0))]
    tri = Body([Component("main", "hull", *main)] + amas)
    h = hydrostatics(tri, draft=2.0)
    assert h.bwl == pytest.approx(24.64, rel=1e-12) and h.lwl == 100.0
    assert not any("narrower" in m for m in h.notes)
    rudders = [Component(n, "hull", *shapes.box(2.0, 0.3, 4.0, origin=(-2.0, y, 0.0)))
               for n, y in (("rp", -4.0), ("rs", 4.0))]
    h = hydrostatics(Body([Component("main", "hull", *main)] + amas + rudders), draft=2.0)
    assert h.bwl == pytest.approx(24.64, rel=1e-12) and h.lwl == 100.0
    assert any('component "rp" and component "rs" are narrower (their y extents) than 5 % '
               "of the broadest hull: appendages (rudder blades, struts); their waterlines "
               "are left out of L_WL and B_WL" in m for m in h.notes), h.notes


def test_one_hull_s_records_at_another_station_are_its_own():
    """A body of one hull whose table is taken at a station other than its mid-length
    reuses the table (only the midship area is the hull's own station's): the records
    are those computed afresh at its mid-length, bit for bit."""
    from trihydro.stability.coefficients import hull_coefficient_rows
    v, f = shapes.wigley(length=10.0, breadth=1.0, draft=0.8, depth=1.2, nx=24, nz=8)
    body = make_body((v, f))
    drafts = [0.2, 0.5, 0.8, 1.0]
    for x_ref in (3.0, body.x_mid):
        res = upright_table(body, drafts, x_ref=x_ref)
        planes = [Plane.from_draft(d, 0.0, 0.0, x_ref) for d in drafts]
        assert hull_coefficient_rows(body, planes, results=res) == \
            hull_coefficient_rows(body, planes)
    # The midship area is the mid-length station's, not the table's station's.
    rec = hull_coefficient_rows(body, planes[1:2], results=upright_table(body, [0.5],
                                                                         x_ref=3.0))
    assert rec[0][0]["midship_area"] == hydrostatics(body, draft=0.5,
                                                     x_ref=body.x_mid).midship_area
