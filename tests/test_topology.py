"""Mesh topology: weld, edges, components, winding, shells, voids, coincident faces."""
import numpy as np
import pytest

from trihydro import Component, TrihydroError, hydrostatics
from trihydro.geometry import shapes, topology as tp
from trihydro.hydro.body import Body


def box(lx, ly, lz, origin=(0.0, 0.0, 0.0), n=(1, 1, 1)):
    return shapes.box(lx, ly, lz, origin=origin, n=n)


def join(*meshes):
    vs, fs, off = [], [], 0
    for v, f in meshes:
        vs.append(v)
        fs.append(f + off)
        off += len(v)
    return np.concatenate(vs), np.concatenate(fs)


# -- building blocks -------------------------------------------------------------------

def brute_components(n, pairs):
    lab = np.arange(n)
    changed = True
    while changed:
        changed = False
        for a, b in pairs:
            m = min(lab[a], lab[b])
            if lab[a] != m or lab[b] != m:
                lab[lab == lab[a]] = m
                lab[lab == lab[b]] = m
                changed = True
    return np.unique(lab, return_inverse=True)[1]


@pytest.mark.parametrize("seed", range(5))
def test_connected_components_match_a_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = 300
    pairs = rng.integers(0, n, (rng.integers(50, 400), 2))
    lab = tp.connected_components(n, pairs)
    ref = brute_components(n, pairs)
    # Same partition: a bijection between label sets.
    assert len(np.unique(lab)) == len(np.unique(ref))
    assert len(np.unique(lab * 10000 + ref)) == len(np.unique(ref))
    assert lab[0] == 0 and np.all(np.diff(np.maximum.accumulate(lab)) <= 1)


def test_parity_components_repair_random_flips_and_find_a_moebius_strip():
    v, f = shapes.sphere(1.0, n=24)
    rng = np.random.default_rng(3)
    flip = rng.random(len(f)) < 0.4
    g = f.copy()
    g[flip] = g[flip][:, ::-1]
    out, shell, nflip, conflict = tp.orient(g)
    assert len(conflict) == 0 and shell.max() == 0
    e = tp.Edges(out)
    assert not e.pair_same.any()
    assert abs(tp.signed_volume(v, out)) == pytest.approx(abs(tp.signed_volume(v, f)), rel=1e-12)
    # A Möbius strip cannot be oriented.
    k = 12
    t = np.linspace(0, 2 * np.pi, k, endpoint=False)
    top = np.arange(k)
    bot = np.arange(k) + k
    faces = []
    for i in range(k - 1):
        faces += [[top[i], bot[i], top[i + 1]], [bot[i], bot[i + 1], top[i + 1]]]
    faces += [[top[k - 1], bot[k - 1], bot[0]], [bot[k - 1], top[0], bot[0]]]   # the twist
    _, _, _, conflict = tp.orient(np.array(faces))
    assert len(conflict) > 0


def test_weld_matches_numpy_unique_and_keeps_signed_zero_together():
    rng = np.random.default_rng(0)
    pts = rng.integers(-3, 4, (5000, 3)).astype(float) * 0.5
    pts[::7] *= -1.0                                    # makes −0.0 from 0.0
    f = np.arange(4998).reshape(-1, 3)
    v, g, merged = tp.weld(pts, f)
    assert len(v) == len(np.unique(pts + 0.0, axis=0))
    assert merged == len(pts) - len(v)
    np.testing.assert_array_equal(v[g], pts[f] + 0.0)


def test_group_rows_is_exact_when_the_hash_collides(monkeypatch):
    rows = np.random.default_rng(1).integers(0, 50, (2000, 3)).astype(np.uint64)
    monkeypatch.setattr(tp, "_hash_cols", lambda cols: np.zeros(len(cols[0]), np.uint64))
    order, starts, gid = tp.group_rows(rows)
    ref = np.unique(rows, axis=0, return_inverse=True)[1].reshape(-1)
    assert len(starts) - 1 == ref.max() + 1
    assert len(np.unique(gid * 100000 + ref)) == ref.max() + 1
    for g in range(len(starts) - 1):
        r = rows[order[starts[g]:starts[g + 1]]]
        assert (r == r[0]).all()
        # Each group in increasing row order (the welds take its first row as first use).
        assert (np.diff(order[starts[g]:starts[g + 1]]) > 0).all()


def test_winding_numbers():
    v, f = box(2, 2, 2, origin=(-1, 0, -1))
    w = tp.winding_numbers([[0, 0, 0], [3, 0, 0], [0.5, -0.2, 0.9]], v[f])
    np.testing.assert_allclose(w, [1, 0, 1], atol=1e-12)
    w = tp.winding_numbers([[0, 0, 0]], v[f[:, ::-1]])
    np.testing.assert_allclose(w, [-1], atol=1e-12)


# -- shells inside shells ---------------------------------------------------------------

def hollow_box(inner_outward=False):
    outer = box(6, 4, 3)                                 # 72 m³
    v, f = box(3, 2, 2, origin=(1.5, 0.0, 0.5))          # 12 m³
    inner = (v, f if inner_outward else f[:, ::-1])
    return join(outer, inner)


def test_a_hollow_box_keeps_its_void():
    v, f = hollow_box()
    c = Component("hollow", "hull", v, f)
    assert c.volume() == pytest.approx(60.0, abs=1e-12)
    assert any("shell 1 (12 m³" in n and "void" in n for n in c.notes)
    b = Body([c])
    h = hydrostatics(b, draft=2.9)
    assert h.volume == pytest.approx(6 * 4 * 2.9 - 12.0, abs=1e-9)


def test_a_hollow_box_given_inside_out_is_flipped_as_a_whole():
    v, f = hollow_box()
    c = Component("hollow", "hull", v, f[:, ::-1])
    assert c.volume() == pytest.approx(60.0, abs=1e-12)


def test_an_outward_shell_inside_a_hull_is_an_error_naming_it():
    v, f = hollow_box(inner_outward=True)
    with pytest.raises(TrihydroError, match=r'component "hollow": shell 1 \(12 m³, z = 0\.5 '
                       r'to 2\.5 m\) lies inside shell 0 and is wound outward.*--tank-shell NAME=1'):
        Component("hollow", "hull", v, f)


def test_an_outward_inner_shell_with_a_role_becomes_that_component():
    v, f = hollow_box(inner_outward=True)
    c = Component("hollow", "hull", v, f, shell_roles={1: ("tank", "ballast")})
    assert c.volume() == pytest.approx(72.0, abs=1e-12)
    (name, role, tv, tf), = c.extracted
    assert (name, role) == ("ballast", "tank")
    assert tp.signed_volume(tv, tf) == pytest.approx(12.0, abs=1e-12)
    assert len(c.vertices) == 8


def test_two_separate_boxes_are_two_solids():
    v, f = join(box(2, 2, 2), box(2, 2, 2, origin=(5, 0, 0)))
    c = Component("two", "hull", v, f)
    assert c.volume() == pytest.approx(16.0, abs=1e-12)


# -- coincident faces -----------------------------------------------------------------

def test_a_duplicated_wet_bottom_face_is_removed_with_a_note():
    v, f = box(6, 4, 2.5)                                # 60 m³
    bottom = np.nonzero(np.all(v[f][:, :, 2] == 0, axis=1))[0]
    g = np.concatenate([f, f[bottom]])
    c = Component("box", "hull", v, g)
    assert c.volume() == pytest.approx(60.0, abs=1e-12)
    assert any("removed 2 repeated triangles" in n and "24 m²" in n for n in c.notes)
    h = hydrostatics(Body([c]), draft=1.0)
    assert h.volume == pytest.approx(24.0, abs=1e-12)
    assert h.wetted_area == pytest.approx(24 + 2 * (6 + 4), abs=1e-9)


def test_the_same_box_twice_in_one_component_counts_once():
    v, f = box(6, 4, 2.5)
    vv, ff = join((v, f), (v.copy(), f.copy()))
    c = Component("box", "hull", vv, ff)
    assert c.volume() == pytest.approx(60.0, abs=1e-12)
    assert any("removed 12 repeated triangles" in n for n in c.notes)


def test_the_same_box_twice_with_opposite_normals_encloses_nothing():
    v, f = box(6, 4, 2.5)
    vv, ff = join((v, f), (v.copy(), f[:, ::-1].copy()))
    with pytest.raises(TrihydroError, match="cancels"):
        Component("box", "hull", vv, ff)


def test_a_double_sided_fin_adds_no_wetted_area():
    v, f = box(6, 4, 2.5)
    # A zero-thickness fin under the keel: both sides of one quad.
    fv = np.array([[2, 0, 0], [4, 0, 0], [4, 0, -1], [2, 0, -1.0]])
    ff = np.array([[0, 1, 2], [0, 2, 3]])
    vv, fff = join((v, f), (fv, ff), (fv.copy(), ff[:, ::-1].copy()))
    c = Component("box", "hull", vv, fff)
    assert c.volume() == pytest.approx(60.0, abs=1e-12)
    assert any("2 pairs of coincident triangles facing opposite ways" in n for n in c.notes)
    h = hydrostatics(Body([c]), draft=1.0)
    assert h.wetted_area == pytest.approx(24 + 2 * (6 + 4), abs=1e-9)


@pytest.mark.parametrize("shift", [0, 1 << 21])
def test_coincident_faces_are_found_whatever_the_vertex_numbers(shift):
    """The packed-key shortcut (vertex numbers below 2^21) and the grouping agree."""
    rng = np.random.default_rng(7)
    f = rng.permutation(3000).reshape(-1, 3) + shift          # no two faces alike
    assert len(tp.coincident_faces(f)[0]) == 0
    g = np.concatenate([f, f[[5, 9]], f[[5]][:, [1, 2, 0]], f[[7]][:, ::-1]])
    keep, dups, pairs = tp.remove_coincident(g)
    assert (dups, pairs) == (3, 1)
    # Face 5 thrice (kept once), face 9 twice (kept once), face 7 and its reverse (both go).
    assert not keep[[7, len(f) + 3]].any() and keep[[5, 9]].all() and keep.sum() == len(f) - 1
