"""Plane polygon helpers (trihydro.geometry.polygon) against all-pairs brute force."""
import numpy as np
import pytest

from trihydro.geometry.polygon import near_segments, points_in_polygon


def star(n, rng):
    """A star-shaped polygon of n vertices, counter-clockwise, radius 0.5 to 1."""
    a = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = rng.uniform(0.5, 1.0, n)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=1)


def crossings_brute(pts, poly):
    """Even-odd rule, one point and one edge at a time."""
    out = []
    for x, y in pts:
        odd = False
        for i in range(len(poly)):
            (ax, ay), (bx, by) = poly[i], poly[(i + 1) % len(poly)]
            if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
                odd = not odd
        out.append(odd)
    return np.array(out)


@pytest.mark.parametrize("n_pts, n_poly", [(50, 40), (1500, 120)])
def test_points_in_polygon_equals_the_rule_point_by_point(n_pts, n_poly):
    # (50, 40) takes the all-pairs path, (1500, 120) the per-edge bands of y.
    rng = np.random.default_rng(n_pts)
    poly = star(n_poly, rng)
    pts = rng.uniform(-1.1, 1.1, (n_pts, 2))
    # Points on vertex heights and on a grid: the half-open band [min y, max y).
    pts[:20, 1] = poly[:20, 1]
    got = points_in_polygon(pts, poly)
    assert got.dtype == bool and got.shape == (n_pts,)
    assert np.array_equal(got, crossings_brute(pts, poly))
    assert 0 < got.sum() < n_pts


def test_points_in_polygon_a_grid_in_a_square_with_a_hole_cut_by_the_rule():
    g = np.stack(np.meshgrid(np.linspace(-2, 2, 81), np.linspace(-2, 2, 81)), -1).reshape(-1, 2)
    sq = np.array([[-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5]]) + 1e-3
    inside = points_in_polygon(g, sq)
    want = ((g[:, 0] > -1.5 + 1e-3) & (g[:, 0] < 1.5 + 1e-3)
            & (g[:, 1] > -1.5 + 1e-3) & (g[:, 1] < 1.5 + 1e-3))
    assert np.array_equal(inside, want)


def test_near_segments_equals_the_nearest_distance():
    rng = np.random.default_rng(7)
    poly = star(200, rng)
    a, b = poly, np.roll(poly, -1, axis=0)
    pts = rng.uniform(-1.2, 1.2, (4000, 2))
    r = rng.uniform(0.0, 0.08, len(pts))
    ab = b - a
    t = np.clip(((pts[:, None] - a[None]) * ab[None]).sum(2) / (ab ** 2).sum(1)[None], 0, 1)
    d = np.sqrt(((pts[:, None] - (a[None] + t[:, :, None] * ab[None])) ** 2).sum(2)).min(1)
    got = near_segments(pts, a, b, r)
    assert np.array_equal(got, d <= r)
    assert 100 < got.sum() < len(pts) - 100
    assert not near_segments(pts, a, b, 0.0 * r)[d > 0].any()
    assert near_segments(pts[:0], a, b, r[:0]).shape == (0,)
