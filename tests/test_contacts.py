"""Faces in contact between shells: the wetted area is that of the union solid, however
little the faces overlap (issue 10). The numbers are worked out by hand in each test."""
import numpy as np
import pytest

from trihydro import Body, Component, hydrostatics, upright_table
from trihydro.geometry import shapes
from trihydro.geometry.contact import wet_areas


def _body(*boxes):
    return Body([Component("c%d" % i, "hull", *b) for i, b in enumerate(boxes)])


def test_a_small_box_over_the_edge_of_a_large_ones_top():
    # Large: x 0..4, y -2..2, z 0..1. Small: x 3..5, y 0..2, z 1..2; they share the
    # rectangle x 3..4, y 0..2 (2 m²); the small box's bottom overhangs by x 4..5.
    body = _body(shapes.box(4, 4, 1), shapes.box(2, 2, 1, origin=(3, 1, 1)))
    assert body.contact_area == pytest.approx(2.0, abs=1e-12)
    # Draft 1.5. Large: bottom 16 + sides 4 × 4 + top 16 − 2 = 46. Small: bottom 4 − 2,
    # sides 8 × 0.5: 6. The union: 52 (56 with the contact counted, twice 2).
    for h in (hydrostatics(body, draft=1.5), upright_table(body, [1.5])[0]):
        assert h.wetted_area == pytest.approx(52.0, abs=1e-12)
        assert h.volume == pytest.approx(18.0, abs=1e-12)
    # Below the contact, nothing changes: 16 + 16 × 0.5.
    assert hydrostatics(body, draft=0.5).wetted_area == pytest.approx(24.0, abs=1e-12)


def test_side_by_side_boxes_offset_with_the_waterline_across_the_contact():
    # A: x 0..2, y -1..1, z 0..2. B: x 2..4, y 0..2, z 1..3. Contact on x = 2: y 0..1,
    # z 1..2 (1 m²); at draft 1.5 its lower half is wet.
    body = _body(shapes.box(2, 2, 2), shapes.box(2, 2, 2, origin=(2, 1, 1)))
    assert body.contact_area == pytest.approx(1.0, abs=1e-12)
    # A: 4 + 3 + 2 × 3 + (3 − 0.5) = 15.5; B: 4 + 1 + 2 × 1 + (1 − 0.5) = 7.5.
    rows = upright_table(body, [0.5, 1.0, 1.5, 2.0, 2.5])
    single = [hydrostatics(body, draft=t) for t in (0.5, 1.0, 1.5, 2.0, 2.5)]
    # A alone below z = 1: 4 + 8 T; above: B adds its bottom and its sides, less the contact.
    want = [8.0, 12.0, 23.0, 4 + 16 + 4 + 8 * 1.0 - 2 * 1.0, 4 + 16 + 4 + 4 + 8 * 1.5 - 2.0]
    assert [r.wetted_area for r in rows] == pytest.approx(want, abs=1e-12)
    assert [h.wetted_area for h in single] == pytest.approx(want, abs=1e-12)


def test_heeled_across_a_partial_contact_equals_the_union():
    # The union of the two offset boxes above is also one L-shaped solid; heeled, the
    # wetted area of the split model equals that of the union meshed as one piece (the
    # same boxes as 1 m cells, where the contact faces coincide and cancel in one mesh).
    a = shapes.box(2, 2, 2, n=(2, 2, 2))
    b = shapes.box(2, 2, 2, origin=(2, 1, 1), n=(2, 2, 2))
    split = _body(a, b)
    one = Body([Component("one", "hull", np.concatenate([a[0], b[0]]),
                          np.concatenate([a[1], b[1] + len(a[0])]))])
    for heel, trim in ((7.0, 0.0), (-12.0, 3.0), (25.0, -4.0)):
        hs = hydrostatics(split, draft=1.6, heel=heel, trim=trim)
        ho = hydrostatics(one, draft=1.6, heel=heel, trim=trim)
        assert hs.volume == pytest.approx(ho.volume, rel=1e-12)
        assert hs.wetted_area == pytest.approx(ho.wetted_area, rel=1e-12)


def test_wet_areas_is_exact():
    t = np.array([[[0, 0, 0], [2, 0, 0], [0, 0, 2.0]]])      # area 2, in the plane y = 0
    for z, want in ((-1, 0.0), (0.0, 0.0), (1.0, 2.0 - 0.5), (2.0, 2.0), (3.0, 2.0)):
        assert wet_areas(t, t[..., 2] - z)[0] == pytest.approx(want, abs=1e-15)
    # One wet vertex: the tip below z = 1 of the triangle (0,0,-1), (2,0,1), (0,0,3).
    t = np.array([[[0, 0, -1], [2, 0, 1], [0, 0, 3.0]]])     # area 4
    assert wet_areas(t, t[..., 2] - 0.0)[0] == pytest.approx(4 * 0.25 * 0.5, abs=1e-15)
