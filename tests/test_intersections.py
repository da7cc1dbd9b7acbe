"""Surfaces that cross: a hull through itself, two hulls through each other (issue 10).

The crossing points are exact here: the boxes' faces meet on lines that the tests know.
"""
import json

import numpy as np
import pytest

from conftest import run_cli
from trihydro import Body, Component, hydrostatics, upright_table
from trihydro.errors import TrihydroError
from trihydro.geometry import shapes
from trihydro.geometry.intersect import crossings, find_intersections, morton_sorted


def _merged(*meshes):
    vs, fs, lab, o = [], [], [], 0
    for k, (v, f) in enumerate(meshes):
        vs.append(v)
        fs.append(f + o)
        lab.append(np.full(len(f), k))
        o += len(v)
    tris, f, order = morton_sorted(np.concatenate(vs), np.concatenate(fs))
    return tris, f, np.concatenate(lab)[order]


def _plus(z0=0.0):
    """Two slabs crossing as a "+": no vertex of either lies inside the other."""
    return (shapes.box(4, 1, 1, origin=(-2, 0, z0)), shapes.box(1, 4, 1, origin=(-0.5, 0, z0)))


def test_two_crossing_slabs_are_found_where_their_faces_cross():
    found = find_intersections(*_merged(*_plus()))
    assert list(found) == [(0, 1)]
    p = found[(0, 1)]
    # The side faces cross on the four vertical lines |x| = |y| = 0.5, 0 <= z <= 1.
    assert np.all(np.abs(np.abs(p[:, :2]) - 0.5) < 1e-12)
    assert np.all((p[:, 2] >= 0) & (p[:, 2] <= 1))


@pytest.mark.parametrize("second", [
    shapes.box(1, 1, 1, origin=(1, 0, 0)),                # side by side (a common face)
    shapes.box(1, 1, 1, origin=(1, 1, 0)),                # along an edge
    shapes.box(1, 1, 1, origin=(1, 1, 1)),                # at a corner
    shapes.box(0.5, 0.5, 1, origin=(0.25, 0, 1)),         # standing on the top face
    shapes.box(0.5, 0.5, 1, origin=(0.75, 0.25, 1)),      # on the top, over one edge
])
def test_shells_that_only_touch_do_not_cross(second):
    assert find_intersections(*_merged(shapes.box(1, 1, 1), second)) == {}


def test_an_edge_through_the_inside_of_a_face_is_a_crossing():
    A = np.array([[[0, -1, 1], [0, 1, 1], [0, 0, -1.0]]])      # in the plane x = 0
    B = np.array([[[-1, 0, 0], [1, 0, 0], [0, 0, 2.0]]])       # in the plane y = 0
    s, ps, g, pg = crossings(np.concatenate([A, B]), np.array([0]), np.array([1]), 2.0)
    assert list(s) == [0] and len(g) == 0
    assert np.allclose(ps[0], [0, 0, 1]) or np.allclose(ps[0], [0, 0, 0])


def test_a_graze_through_an_edge_is_decided_by_winding_numbers():
    # A tetrahedron in x + z >= 2 whose edge passes through the cube's edge x = z = 1 at
    # one point: an edge crossing a plane at the boundary of the face, but no overlap.
    cube = shapes.box(1, 1, 1, origin=(0, 0.5, 0))
    tv = np.array([[1.5, 0.5, 0.5], [0.5, 0.5, 1.5], [1.5, 0.3, 1.5], [1.5, 0.7, 1.5]])
    tf = np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
    tris, f, lab = _merged(cube, (tv, tf))
    i, j = np.nonzero(np.triu(lab[:, None] != lab[None, :], 1))
    s, ps, g, pg = crossings(tris, i, j, 2.0)
    assert len(s) == 0 and len(g) > 0 and np.allclose(pg, [1, 0.5, 1])
    assert find_intersections(tris, f, lab) == {}


def test_crossing_components_are_a_note_above_water_and_an_error_below():
    a, b = _plus()
    body = Body([Component("A", "hull", *a), Component("B", "hull", *b)])
    assert any('components "A" and "B" pass through each other (the surfaces cross' in n
               for n in body.notes)
    assert not any("vertices of one lie inside" in n for n in body.notes)   # none is
    # Their tops and bottoms coincide over the middle square, facing the same way.
    assert any('"A" and "B" overlap: their faces coincide facing the same way' in n
               for n in body.notes)
    with pytest.raises(TrihydroError, match=r'components "A" and "B" pass through each other '
                       r'under the waterline .* the deepest at \(-?0.5, -?0.5, 0\)'):
        hydrostatics(body, draft=0.5)
    with pytest.raises(TrihydroError, match="pass through each other under the waterline"):
        upright_table(body, [0.5])
    # Raised onto a pontoon (4 x 4 x 1, on whose top they stand), the crossing is dry.
    a, b = _plus(z0=1.0)
    body = Body([Component("P", "hull", *shapes.box(4, 4, 1, origin=(-2, 0, 0))),
                 Component("A", "hull", *a), Component("B", "hull", *b)])
    assert [n for n in body.notes if "pass through" in n]
    assert hydrostatics(body, draft=0.5).volume == pytest.approx(8.0, abs=1e-12)
    assert upright_table(body, [0.25, 0.5])[1].volume == pytest.approx(8.0, abs=1e-12)
    with pytest.raises(TrihydroError, match="pass through each other under the waterline"):
        hydrostatics(body, draft=1.5)


def test_slabs_crossing_at_a_shallow_angle_are_found():
    a = shapes.box(6, 0.4, 1)
    v, f = shapes.box(6, 0.4, 1)
    c, s = np.cos(np.radians(20)), np.sin(np.radians(20))
    v = (v - [3, 0, 0]) @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]]) + [3, 0, 0]
    body = Body([Component("A", "hull", *a), Component("B", "hull", v, f)])
    assert not any("vertices of one lie inside" in n for n in body.notes)
    assert any("faces coincide facing the same way" in n for n in body.notes)  # top, bottom
    with pytest.raises(TrihydroError, match='"A" and "B" pass through each other under'):
        hydrostatics(body, draft=0.5)


def _tall_box_with_a_vertex_pushed_through(z):
    """A 1 x 1 x 4 box (faces 2 x 2 x 4 grids) whose vertex (0.5, 0.5, z) on the port
    side is pushed through the starboard side to y = -0.8."""
    v, f = shapes.box(1, 1, 4, n=(2, 2, 4))
    k = int(np.nonzero(np.all(np.abs(v - [0.5, 0.5, z]) < 1e-12, axis=1))[0][0])
    v = v.copy()
    v[k] = [0.5, -0.8, z]
    return v, f


def test_a_hull_through_itself_is_a_note_above_water_and_an_error_below():
    body = Body([Component("S", "hull", *_tall_box_with_a_vertex_pushed_through(3.0))])
    got = [n for n in body.notes if "passes through itself" in n]
    assert len(got) == 1 and 'component "S" passes through itself' in got[0]
    # The starboard side y = -0.5 is crossed (between z = 2 and 4).
    p = body.crossings[0]["points"]
    assert np.all(np.abs(p[:, 1] + 0.5) < 1e-12) and p[:, 2].min() > 2 and p[:, 2].max() < 4
    assert hydrostatics(body, draft=1.0).volume == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(TrihydroError, match=r'component "S" passes through itself under the '
                       r'waterline .*the volume is wrong'):
        hydrostatics(body, draft=3.5)


def test_a_crossing_is_placed_at_its_lowest_point_not_at_its_piercings():
    """G12: a wall crossed along its whole height (z = 0 to 1) by a second triangle had its
    crossing placed where the second's edge pierces it (z = 0.5): the ends of the
    intersection segment are the crossing's lowest and highest points."""
    A = np.array([[[0, -1, 0], [0, 1, 0], [0, 1, 1.0]]])       # in x = 0, z 0..1
    B = np.array([[[-1, 0, 0], [1, 0, 0], [1, 0, 2.0]]])       # in y = 0, crossing it
    s, ps, g, pg, seg = crossings(np.concatenate([A, B]), np.array([0]), np.array([1]), 2.0,
                                  ends=True)
    assert list(s) == [0]
    assert sorted(map(tuple, seg[0].round(12).tolist())) == [(0, 0, 0), (0, 0, 0.5)]


def test_a_moonpool_crossing_its_side_from_the_keel_is_an_error_at_any_draft(tmp_path):
    """G12, the tester's model: an extrusion whose inner profile (the moon pool) crosses the
    outer wall y = -4 along its whole height; the crossing was placed at the wall's
    diagonals (z = 2 to 3) and drafts 1 and 2 printed a volume of a surface with no
    inside. It reaches z = 0: an error at every draft."""
    import rhino3dm as r3             # a hard dependency of the tests
    m = r3.File3dm()
    m.Settings.ModelUnitSystem = r3.UnitSystem.Meters
    pts = [(0, -4), (20, -4), (20, 4), (0, 4), (0, -4)]
    hole = [(8, -1), (8, 1), (12, 1), (12, -1), (8, -1)]
    ex = r3.Extrusion.Create(
        r3.Polyline([r3.Point3d(x, y, 0) for x, y in pts]).ToPolylineCurve(), 5.0, True)
    assert ex.AddInnerProfile(
        r3.Polyline([r3.Point3d(x, y, 0) for x, y in hole]).ToPolylineCurve())
    b = ex.ToBrep(True)
    bb = b.GetBoundingBox()
    assert (bb.Min.Y, bb.Max.Y) == (-5, 4)        # rhino3dm puts the hole at y -5..-3
    a = r3.ObjectAttributes()
    a.Name = "Moonpool"
    a.SetUserString("trihydro.role", "hull")
    m.Objects.AddBrep(b, a)
    p = str(tmp_path / "moonpool_brep.3dm")
    assert m.Write(p, 8)
    for draft in ("1", "2", "0.2"):
        r = run_cli("hydrostatics", p, "--draft", draft)
        assert r.returncode == 2, r.stdout
        assert ('component "Moonpool" passes through itself under the waterline' in r.stderr
                and "the deepest at (8, -4, 0)" in r.stderr), r.stderr


def test_a_hollow_hull_and_a_clean_sphere_do_not_cross():
    v, f = shapes.box(4, 3, 3, origin=(0, 0, 0))
    iv, i_f = shapes.box(2, 1, 1, origin=(1, 0, 1))
    c = Component("hollow", "hull", np.concatenate([v, iv]),
                  np.concatenate([f, i_f[:, ::-1] + len(v)]))
    body = Body([c])
    assert body.crossings == []
    assert Body([Component("ball", "hull", *shapes.sphere(1.0, (0, 0, 1), n=64))]).crossings == []


def test_the_cli_error_names_the_components_and_the_place(tmp_path):
    a, b = _plus()
    payload = {"units": "m", "components": [
        {"name": n, "role": "hull", "vertices": m[0].tolist(), "faces": m[1].tolist()}
        for n, m in (("A", a), ("B", b))]}
    p = tmp_path / "plus.json"
    p.write_text(json.dumps(payload))
    r = run_cli("hydrostatics", p, "--draft", "0.5")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    err = [ln for ln in r.stderr.splitlines() if ln.startswith("trihydro: error:")]
    assert len(err) == 1
    assert 'plus.json: components "A" and "B" pass through each other under the waterline' \
        in err[0]


@pytest.mark.parametrize("scale", [1e50, 1e99, 1e-100])
def test_huge_and_tiny_coordinates_neither_overflow_nor_warn(scale):
    # Before: float32 boxes and cones overflowed (RuntimeWarnings, NaN normals) beyond
    # 3.4e38, and |n|² in the narrow phase beyond 1e77; the work is now on coordinates
    # scaled by a power of two, exactly.
    import warnings
    a, b = _plus()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        found = find_intersections(*_merged((a[0] * scale, a[1]), (b[0] * scale, b[1])))
        assert list(found) == [(0, 1)]
        p = found[(0, 1)] / scale
        assert np.all(np.abs(np.abs(p[:, :2]) - 0.5) < 1e-12)
        assert np.all((p[:, 2] >= 0) & (p[:, 2] <= 1))
        pow2 = find_intersections(*_merged((a[0] * 2.0 ** 300, a[1]),
                                           (b[0] * 2.0 ** 300, b[1])))
        assert np.array_equal(pow2[(0, 1)] / 2.0 ** 300,
                              find_intersections(*_merged(a, b))[(0, 1)])
        touch = shapes.box(1, 1, 1, origin=(1, 1, 0))
        assert find_intersections(*_merged((shapes.box(1, 1, 1)[0] * scale,
                                            shapes.box(1, 1, 1)[1]),
                                           (touch[0] * scale, touch[1]))) == {}


def test_a_model_near_the_largest_coordinates_loads_without_warnings(tmp_path):
    v, f = shapes.box(1e49, 1e48, 1e48, origin=(0, 0, 0))     # limits.MAX_COORDINATE 1e50
    p = tmp_path / "huge.json"
    p.write_text(json.dumps({"units": "m", "components": [
        {"name": "h", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")              # run_cli is in this process
        r = run_cli("hydrostatics", str(p), "--draft", "5e47")
    assert r.returncode == 0 and "Warning" not in r.stderr, r.stderr
    assert "5.0000e+144" in r.stdout                   # the volume, 1e49 × 1e48 × 5e47


def test_many_crossing_pairs_are_one_note():
    # Five "+" pairs: one note for the crossings and one for the common faces, naming the
    # first three pairs (README: each note once per run); the error is the deepest's.
    comps = []
    for k in range(5):
        a, b = _plus(z0=0.1 * k)
        for name, (v, f) in (("A%d" % k, a), ("B%d" % k, b)):
            comps.append(Component(name, "hull", v + [10.0 * k, 0, 0], f))
    body = Body(comps)
    cross = [n for n in body.notes if "pass through each other" in n]
    assert len(cross) == 1
    assert cross[0].startswith('model: 5 pairs of hull surfaces cross (components "A0" and '
                               '"B0" pass through each other; components "A1" and "B1" pass '
                               'through each other; components "A2" and "B2" pass through '
                               'each other; and 2 more), at ')
    assert cross[0].endswith('(components "A0" and "B0" pass through each other): each is '
                             'an error once any of its points is under water')
    common = [n for n in body.notes if "coincide facing the same way" in n]
    assert len(common) == 1 and common[0].startswith("model: 5 pairs of shells overlap")
    with pytest.raises(TrihydroError, match='components "A0" and "B0" pass through each '
                       'other under the waterline'):
        hydrostatics(body, draft=0.5)


@pytest.mark.parametrize("S", [2, 3, 40, 700])
def test_box_overlap_pairs_are_the_full_tests(S):
    # The grid's candidates, tested on every axis: the pairs of the S x S test, in its
    # order, with touching and degenerate boxes (rounded to a coarse grid) among them.
    from trihydro.geometry.intersect import box_overlap_pairs
    rng = np.random.default_rng(S)
    for spread in (0.1, 1.0, 5.0):
        lo = rng.random((S, 3)) * 10.0
        hi = lo + rng.random((S, 3)) * spread
        lo[::3], hi[::3] = lo[::3].round(1), np.maximum(hi[::3].round(1), lo[::3].round(1))
        for eps in (0.0, 1e-9, 0.05):
            ov = np.all((np.minimum(hi[:, None], hi[None]) - np.maximum(lo[:, None], lo[None]))
                        > eps, axis=2)
            a, b = np.nonzero(np.triu(ov, 1))
            assert box_overlap_pairs(lo, hi, eps) == list(zip(a.tolist(), b.tolist()))


def test_box_pairs_gives_each_meeting_pair_once_and_no_box_with_itself():
    # The box at the low corner once had cells of index -1, whose keys were those of the
    # last cells: it was paired with itself, and pairs came twice.
    from trihydro.geometry.intersect import box_pairs
    lo = np.array([[10.0, -4.0, 0.5], [20.0, -4.0, 0.5]])       # two tanks end to end
    hi = np.array([[20.0, 4.0, 4.5], [30.0, 4.0, 4.5]])
    got = np.concatenate([np.stack(p, axis=1) for p in box_pairs(lo, hi)])
    assert got.tolist() == [[0, 1]]
    rng = np.random.default_rng(5)
    lo = rng.random((400, 3)) * 10.0
    hi = lo + rng.random((400, 3)) * 1.5
    lo[0], hi[0] = lo.min(axis=0), lo.min(axis=0) + 3.0
    got = np.concatenate([np.stack(p, axis=1) for p in box_pairs(lo, hi)])
    assert (got[:, 0] < got[:, 1]).all() and len(np.unique(got, axis=0)) == len(got)
    eps = 1e-9 * float((hi.max(axis=0) - lo.min(axis=0)).max())
    meet = np.all((np.maximum(lo[:, None], lo[None]) <= np.minimum(hi[:, None], hi[None]) + eps),
                  axis=2)
    a, b = np.nonzero(np.triu(meet, 1))
    assert set(map(tuple, got.tolist())) == set(zip(a.tolist(), b.tolist()))


def test_a_model_far_from_the_origin_is_tested_as_near_it(monkeypatch):
    """At y = 6.7e6 (map coordinates) the float32 boxes could not tell neighbouring
    triangles apart: every pair of a cluster went to the narrow phase (a 1000-triangle
    Wigley took 7.8 s to load instead of 0.03). Moved to the origin first, the same pairs
    are tested and the same crossings found, in the model's coordinates."""
    import trihydro.geometry.intersect as ix
    tested = []
    real = ix.crossings

    def counting(tris, i, j, size, **kw):
        tested.append(len(i))
        return real(tris, i, j, size, **kw)

    monkeypatch.setattr(ix, "crossings", counting)
    shift = np.array([3e5, 6.7e6, 10.0])
    w = shapes.wigley(20.0, 2.0, 1.5, depth=3.0, nx=40, nz=12)
    counts = []
    for d in (np.zeros(3), shift):
        tested.clear()
        assert find_intersections(*_merged((w[0] + d, w[1]))) == {}
        counts.append(sum(tested))
    assert counts[1] <= 1.1 * counts[0] + 10, counts
    a, b = _plus()
    near = find_intersections(*_merged(a, b))[(0, 1)]
    far = find_intersections(*_merged((a[0] + shift, a[1]), (b[0] + shift, b[1])))
    assert list(far) == [(0, 1)]
    np.testing.assert_allclose(far[(0, 1)], near + shift, rtol=0, atol=1e-8)
    touch = shapes.box(1, 1, 1, origin=(1, 1, 0))
    box = shapes.box(1, 1, 1)
    assert find_intersections(*_merged((box[0] + shift, box[1]),
                                       (touch[0] + shift, touch[1]))) == {}
