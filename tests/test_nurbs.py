"""The NURBS sampler against closed forms: rhino3dm geometry, and a RhinoCommon stand-in.

Accuracy goals (no hand-tuned numbers): at the default resolution a NURBS sphere and a
cylinder give volume, centre of buoyancy at half draft, waterplane area and BM within
0.05 % of the closed forms, and the error falls at second order with the grid count.
Polysurfaces are watertight with closed waterlines; planar faces are exact.
"""
import math
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "engine"))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "samples"))

import rhino3dm as r3  # noqa: E402  (a hard dependency: fail, never skip)

from trihydro.nurbs import sampler as S  # noqa: E402
from trihydro.geometry.polygon import area2  # noqa: E402
from trihydro.geometry.topology import mesh_edges  # noqa: E402
from trihydro.hydro.body import Body, Component  # noqa: E402
from trihydro.geometry.clip import clip_below, chain_loops      # noqa: E402
from trihydro.errors import TrihydroError              # noqa: E402
import fake_rhinocommon as FR                          # noqa: E402

AD = S.Rhino3dmAdapter(r3)
RC = S.RhinoCommonAdapter(FR)
GOAL = 5e-4          # 0.05 %


# --------------------------------------------------------------------------------------
# Reference hydrostatics of a closed mesh at z = T (exact for the polyhedron)
# --------------------------------------------------------------------------------------

def upright(V, F, T):
    """Volume, centre of buoyancy, waterplane area, I_T, BM_T and loops at z = T.

    Gauss on the wet surface only (the waterplane carries no flux):
    V = ∮ (z − T) n_z dA, V x_B = ∮ x (z − T) n_z dA, V z_B = ∮ (z² − T²)/2 n_z dA;
    the waterplane from the polygon formulas over the closed waterline loops.
    """
    tris = V[F]
    wet, seg, keys = clip_below(tris, tris[:, :, 2] - T, F, len(V))
    a, b, c = wet[:, 0], wet[:, 1], wet[:, 2]
    nz = 0.5 * np.cross(b - a, c - a)[:, 2]

    def quad(f, g):          # ∫ f g dA / A for linear f, g on a triangle
        return (np.einsum("ti,ti->t", f, g) + 9.0 * f.mean(1) * g.mean(1)) / 12.0

    X, Y, Z = wet[:, :, 0], wet[:, :, 1], wet[:, :, 2]
    vol = float(np.sum((Z.mean(1) - T) * nz))
    B = np.array([np.sum(quad(X, Z - T) * nz), np.sum(quad(Y, Z - T) * nz),
                  np.sum(0.5 * (quad(Z, Z) - T * T) * nz)]) / vol
    loops, chains = chain_loops(seg, keys)
    A = Cy = Ixx = 0.0
    for L in loops:
        x, y = L[:, 0], L[:, 1]
        x1, y1 = np.roll(x, -1), np.roll(y, -1)
        cr = x * y1 - x1 * y
        A += cr.sum() / 2
        Cy += ((y + y1) * cr).sum() / 6
        Ixx += ((y * y + y * y1 + y1 * y1) * cr).sum() / 12
    IT = Ixx - Cy ** 2 / A if A else 0.0
    return dict(V=vol, B=B, A=A, IT=IT, BMT=IT / vol if vol else 0.0, loops=loops,
                chains=chains)


def open_edge_count(mesh):
    _, count, _ = mesh_edges(mesh.faces)
    return int((count == 1).sum())


def sphere_brep(R=2.0, c=(0.0, 0.0, 0.0), nurbs=False):
    s = r3.Sphere(r3.Point3d(*c), R)
    return r3.Brep.CreateFromSurface(s.ToNurbsSurface()) if nurbs else s.ToBrep()


def cylinder_brep(R=1.0, H=3.0, c=(0.0, 0.0, 0.0)):
    return r3.Cylinder(r3.Circle(r3.Point3d(*c), R), H).ToBrep(True, True)


def box_brep(lo, hi):
    return r3.Brep.CreateFromBoundingBox(r3.BoundingBox(r3.Point3d(*lo), r3.Point3d(*hi)))


# --------------------------------------------------------------------------------------
# Resolution options
# --------------------------------------------------------------------------------------

def test_resolution_parsing():
    assert S.parse_resolution(None) == S.Resolution()
    assert S.parse_resolution("fine").rel_tolerance == S.PRESETS["fine"][0]
    r = S.parse_resolution("16,8")
    assert (r.u_count, r.v_count) == (16, 8)
    assert S.parse_resolution("12").u_count == 12 and S.parse_resolution("12").v_count == 12
    r = S.parse_resolution("tol=2mm, max_edge=0.5, min=2, angle=3, trimmed=uv")
    assert r.tolerance == pytest.approx(0.002) and r.max_edge == 0.5
    assert r.min_per_span == 2 and r.max_angle == 3.0 and r.trimmed == "uv"
    r = S.parse_resolution("coarse", tolerance="1cm", max_edge="2")
    assert r.tolerance == pytest.approx(0.01) and r.max_edge == 2.0
    assert r.rel_tolerance == S.PRESETS["coarse"][0]
    assert S.parse_resolution({"u": 4, "v": 6}).v_count == 6
    # Lengths in metres at the interface, model units inside.
    assert r.scaled(1000.0).tolerance == pytest.approx(10.0)
    import argparse
    p = S.add_resolution_arguments(argparse.ArgumentParser())
    a = p.parse_args(["--resolution", "medium", "--tolerance", "3mm", "--max-edge", "1.5"])
    r = S.resolution_from_args(a)
    assert r.tolerance == pytest.approx(0.003) and r.max_edge == 1.5
    for bad in ("ultra", "tol=abc", "u=x", "tol=3parsecs", "tol=-1", "angle=200", "foo=1",
                "trimmed=maybe"):
        with pytest.raises(TrihydroError):
            S.parse_resolution(bad)


# --------------------------------------------------------------------------------------
# Closed forms: sphere and cylinder at default settings
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("nurbs", [False, True], ids=["Sphere.ToBrep", "NurbsSurface"])
def test_sphere_default_within_goal(nurbs):
    R = 2.0
    m = S.sample_brep(sphere_brep(R, nurbs=nurbs), AD)
    assert m.is_closed and open_edge_count(m) == 0
    # The (u, v) winding gave outward normals by itself.
    assert m.shell_flips == 0 and m.face_flips == 0
    assert abs(m.volume() / (4 / 3 * math.pi * R ** 3) - 1) < GOAL
    h = upright(m.vertices, m.faces, 0.0)           # waterplane at half draft
    V, zB, A, BM = 2 / 3 * math.pi * R ** 3, -3 * R / 8, math.pi * R ** 2, (math.pi * R ** 4 / 4) / (2 / 3 * math.pi * R ** 3)
    assert abs(h["V"] / V - 1) < GOAL
    assert abs(h["B"][2] / zB - 1) < GOAL
    assert abs(h["B"][0]) < 1e-6 * R and abs(h["B"][1]) < 1e-6 * R
    assert abs(h["A"] / A - 1) < GOAL
    assert abs(h["BMT"] / BM - 1) < GOAL
    assert len(h["loops"]) == 1 and not h["chains"]


def test_sphere_with_engine_kernel():
    from trihydro import hydrostatics
    R = 2.0
    m = S.sample_brep(sphere_brep(R, c=(0, 0, R)), AD)
    body = Body([Component("sphere", "hull", m.vertices, m.faces)])
    h = hydrostatics(body, draft=R)
    assert abs(h.volume / (2 / 3 * math.pi * R ** 3) - 1) < GOAL
    assert abs(h.cob[2] / (R - 3 * R / 8) - 1) < GOAL
    assert abs(h.waterplane_area / (math.pi * R ** 2) - 1) < GOAL
    assert abs(h.bmt / (3 * R / 8) - 1) < GOAL


def test_cylinder_default_within_goal():
    R, H = 1.0, 3.0
    m = S.sample_brep(cylinder_brep(R, H), AD)
    assert m.is_closed and open_edge_count(m) == 0 and m.shell_flips == 0
    assert abs(m.volume() / (math.pi * R * R * H) - 1) < GOAL
    # Upright at half height: B at H/4, waterplane a circle.
    h = upright(m.vertices, m.faces, H / 2)
    assert abs(h["V"] / (math.pi * R * R * H / 2) - 1) < GOAL
    assert abs(h["B"][2] / (H / 4) - 1) < GOAL
    assert abs(h["A"] / (math.pi * R * R) - 1) < GOAL
    assert abs(h["BMT"] / ((math.pi * R ** 4 / 4) / (math.pi * R * R * H / 2)) - 1) < GOAL
    # Lying on its side (axis along x) at half draft: a rectangle waterplane.
    b = cylinder_brep(R, H)
    b.Rotate(math.pi / 2, r3.Vector3d(0, 1, 0), r3.Point3d(0, 0, 0))
    m = S.sample_brep(b, AD)
    h = upright(m.vertices, m.faces, 0.0)
    V = math.pi * R * R * H / 2
    assert abs(h["V"] / V - 1) < GOAL
    assert abs(h["B"][2] / (-4 * R / (3 * math.pi)) - 1) < GOAL
    assert abs(h["A"] / (2 * R * H) - 1) < GOAL
    assert abs(h["BMT"] / ((H * (2 * R) ** 3 / 12) / V) - 1) < GOAL


def test_second_order_convergence():
    """The error falls as h²: log-log slope ≈ 2 against the count per knot span."""
    from conftest import slope
    R = 2.0
    V = 4 / 3 * math.pi * R ** 3
    for brep in (sphere_brep(R, nurbs=True), cylinder_brep(R, 3.0)):
        ns = [4, 8, 16, 32]
        errs = []
        exact = V if brep is not None and len(brep.Faces) == 1 else math.pi * R * R * 3.0
        for n in ns:
            m = S.sample_brep(brep, AD, S.Resolution(u_count=n, v_count=n))
            errs.append(m.volume() / exact - 1)
        assert all(e < 0 for e in errs)          # inscribed: always short
        assert 1.8 <= slope(ns, errs) <= 2.3
    # Same with the chord tolerance: the error is proportional to δ ∝ h².
    tols = [4e-3, 1e-3, 2.5e-4]
    errs = [S.sample_brep(sphere_brep(R), AD, S.Resolution(tolerance=t, max_angle=90)).volume() / V - 1
            for t in tols]
    order = -np.polyfit(np.log(tols), np.log(np.abs(errs)), 1)[0]
    assert 0.85 <= -order <= 1.15 or 0.85 <= order <= 1.15


def test_resolution_options_change_the_grid():
    b = sphere_brep(2.0, nurbs=True)
    coarse = S.sample_brep(b, AD, "coarse")
    default = S.sample_brep(b, AD)
    assert len(coarse.vertices) < len(default.vertices)
    m = S.sample_brep(b, AD, S.Resolution(u_count=6, v_count=3))
    # 4 spans × 6 around, 2 spans × 3 from pole to pole: (24 columns) × (5 inner rows) + 2 poles.
    assert len(m.vertices) == 24 * 5 + 2
    short = S.sample_brep(cylinder_brep(1.0, 3.0), AD, S.Resolution(max_edge=0.25))
    e = short.vertices[short.faces]
    along = np.abs(np.diff(e[:, [0, 1, 2, 0], 2], axis=1)).max()
    assert along <= 0.25 + 1e-9


# --------------------------------------------------------------------------------------
# Singular edges, polysurfaces, chines
# --------------------------------------------------------------------------------------

def test_poles_collapse_without_slivers():
    for nurbs in (False, True):
        m = S.sample_brep(sphere_brep(1.0, nurbs=nurbs), AD, "coarse")
        z = m.vertices[:, 2]
        assert (np.abs(z - 1.0) < 1e-12).sum() == 1 and (np.abs(z + 1.0) < 1e-12).sum() == 1
        r = m.vertices[m.faces]
        area = 0.5 * np.linalg.norm(np.cross(r[:, 1] - r[:, 0], r[:, 2] - r[:, 0]), axis=1)
        assert area.min() > 1e-3 * area.mean()


def test_box_polysurface_exact_and_watertight():
    m = S.sample_brep(box_brep((0, 0, 0), (4, 2, 3)), AD)
    assert len(m.faces) == 12 and m.is_closed and open_edge_count(m) == 0
    assert m.volume() == pytest.approx(24.0, rel=1e-14)
    for T in (0.5, 1.5, 2.99):
        h = upright(m.vertices, m.faces, T)
        assert h["V"] == pytest.approx(8.0 * T, rel=1e-12)
        assert len(h["loops"]) == 1 and not h["chains"]
        assert h["A"] == pytest.approx(8.0, rel=1e-12)


def bilinear(p00, p10, p01, p11):
    """A planar or ruled bilinear NURBS surface (u from p00 to p10)."""
    from build import nurbs_surface
    return nurbs_surface(np.array([[p00, p01], [p10, p11]], float), 1, 1)


def chine_hull_breps(L=30.0, b=3.0, h_chine=1.0, D=3.0, flare=0.5, x_bow=None):
    """A hard-chine hull of flat panels that ends in a point at the bow.

    Each side: a bottom panel (keel → chine) and a topside panel (chine → sheer); the
    bottom panels collapse to the bow point, the topsides to the stem line. A flat
    transom at x = 0 and a flat deck at z = D. Separate surfaces, joined by the sampler.
    """
    from build import trimmed_plane, polycurve, line
    bow = (L, 0.0, D)           # everything meets in the stem line x = L
    keel0, keel1 = (0.0, 0.0, 0.0), (L, 0.0, D)
    chine0 = (0.0, b, h_chine)
    sheer0 = (0.0, b + flare, D)
    out = []
    for s in (1.0, -1.0):
        c0 = (0.0, s * b, h_chine)
        s0 = (0.0, s * (b + flare), D)
        out.append(bilinear(keel0, keel1, c0, bow))             # bottom: bow side collapses
        out.append(bilinear(c0, bow, s0, bow))                  # topside: a triangle
    deck = trimmed_plane((0, 0, D), (0, 0, 1), polycurve(
        [line(sheer0, bow), line(bow, (0, -(b + flare), D)), line((0, -(b + flare), D), sheer0)]))
    transom = trimmed_plane((0, 0, 0), (1, 0, 0), polycurve(
        [line(keel0, chine0), line(chine0, sheer0), line(sheer0, (0, -(b + flare), D)),
         line((0, -(b + flare), D), (0, -b, h_chine)), line((0, -b, h_chine), keel0)]))
    objs = [("surface", srf, "chine hull") for srf in out]
    objs += [("brep", deck, "chine hull"), ("brep", transom, "chine hull")]
    corners = np.array([keel0, chine0, sheer0, (0, -b, h_chine), (0, -(b + flare), D), bow])
    return objs, corners


def test_multi_face_chine_hull():
    import trimesh
    objs, corners = chine_hull_breps()
    m = S.sample_objects(objs, AD, join_tolerance=1e-6)
    assert m.is_closed and open_edge_count(m) == 0
    # An independent solid: the convex hull of the corners (the hull is convex).
    ref = trimesh.convex.convex_hull(corners)
    assert m.volume() == pytest.approx(ref.volume, rel=1e-12)
    for T in (0.4, 1.0, 1.7, 2.5):
        h = upright(m.vertices, m.faces, T)
        assert len(h["loops"]) == 1 and not h["chains"]
        # The wet part of a convex solid is the convex hull of its corners below T and
        # of the points where its edges cross z = T.
        P = ref.vertices
        e = ref.edges_unique
        za, zb = P[e[:, 0], 2], P[e[:, 1], 2]
        cut = (za - T) * (zb - T) < 0
        t = (T - za[cut]) / (zb[cut] - za[cut])
        X = P[e[cut, 0]] + t[:, None] * (P[e[cut, 1]] - P[e[cut, 0]])
        wet = trimesh.convex.convex_hull(np.concatenate([P[P[:, 2] <= T], X]))
        assert h["V"] == pytest.approx(wet.volume, rel=1e-9)


def test_separate_surfaces_join_like_a_polysurface():
    """The Wigley hull from separate surfaces: joined edges, closed waterlines."""
    from build import wigley_breps, WIGLEY
    p = WIGLEY
    objs = [("brep", b, "wigley") for b in wigley_breps(**p)]
    m = S.sample_objects(objs, AD, join_tolerance=1e-6)
    assert m.is_closed and open_edge_count(m) == 0
    exact = 4 * p["L"] * p["B"] * p["T"] / 9
    h = upright(m.vertices, m.faces, p["T"])
    assert abs(h["V"] / exact - 1) < GOAL
    assert len(h["loops"]) == 1 and not h["chains"]
    # A knot line (the waterline at z = T is a double knot) is a row of the grid.
    zs = m.vertices[:, 2]
    assert np.sum(np.abs(zs - p["T"]) < 1e-12) >= 20


def test_trimmed_planar_transom_on_curved_hull():
    """A Wigley hull cut by a transom plane: the volume matches the closed form."""
    from build import wigley_breps, WIGLEY
    p = WIGLEY
    L, B, T = p["L"], p["B"], p["T"]
    x0 = 20.0
    objs = [("brep", b, "cut") for b in wigley_breps(L, B, T, p["D"], x0=x0)]
    m = S.sample_objects(objs, AD, join_tolerance=1e-6)
    assert m.is_closed and open_edge_count(m) == 0
    kinds = [k for *_, k in m.patches]
    assert kinds.count("planar") == 2 and kinds.count("grid") == 2
    s0 = 2 * x0 / L - 1
    fx = L / 2 * ((1 - s0) - (1 - s0 ** 3) / 3)          # ∫ (1 − ξ²) dx from x0 to L
    exact = B * fx * 2 * T / 3
    h = upright(m.vertices, m.faces, T)
    assert abs(h["V"] / exact - 1) < GOAL
    # The transom's triangles use the hull's own edge points: the mesh is one piece.
    assert len(h["loops"]) == 1 and not h["chains"]


def test_half_hull_mirrors_to_full_hull():
    from build import wigley_side, trimmed_plane, polycurve, line, WIGLEY
    p = WIGLEY
    port = wigley_side(p["L"], p["B"], p["T"], p["D"], 1.0)
    deck = trimmed_plane((0, 0, p["D"]), (0, 0, 1),
                         polycurve([port.IsoCurve(0, 1.0), line((p["L"], 0, p["D"]), (0, 0, p["D"]))]))
    res = S.Resolution(tolerance=1e-3)
    half = S.sample_objects([("surface", port, "half"), ("brep", deck, "half")], AD, res, 1e-6)
    assert S.half_side(half.vertices, half.naked_edges, 1e-6) == 1
    full = S.mirror_half(half, 1e-6)
    assert full.is_closed and open_edge_count(full) == 0
    from build import wigley_breps
    ref = S.sample_objects([("brep", b, "full") for b in wigley_breps(**p)], AD, res, 1e-6)
    assert full.volume() == pytest.approx(ref.volume(), rel=1e-10)
    a, b = upright(full.vertices, full.faces, p["T"]), upright(ref.vertices, ref.faces, p["T"])
    for k in ("V", "A", "IT"):
        assert a[k] == pytest.approx(b[k], rel=1e-10)
    assert a["B"] == pytest.approx(b["B"], rel=1e-9, abs=1e-9)


# --------------------------------------------------------------------------------------
# One sampler, two APIs
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("make", [
    lambda: sphere_brep(2.0), lambda: sphere_brep(2.0, nurbs=True),
    lambda: cylinder_brep(1.0, 3.0), lambda: box_brep((0, 0, 0), (1, 2, 3))],
    ids=["sphere", "nurbs-sphere", "cylinder", "box"])
def test_rhinocommon_adapter_gives_the_same_mesh(make):
    b = make()
    m1 = S.sample_brep(b, AD, "medium")
    m2 = S.sample_brep(FR.wrap(b), RC, "medium")
    assert np.array_equal(m1.vertices, m2.vertices)
    assert np.array_equal(m1.faces, m2.faces)


def test_rhinocommon_adapter_joined_surfaces_and_meshes():
    from build import wigley_breps, WIGLEY
    breps = wigley_breps(**WIGLEY)
    m1 = S.sample_objects([("brep", b, "w") for b in breps], AD, "coarse", 1e-6)
    m2 = S.sample_objects([("brep", FR.wrap(b), "w") for b in breps], RC, "coarse", 1e-6)
    assert np.array_equal(m1.vertices, m2.vertices) and np.array_equal(m1.faces, m2.faces)
    mesh = r3.Mesh()
    for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]:
        mesh.Vertices.Add(*p)
    for f in [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]:
        mesh.Faces.AddFace(*f)
    a = S.sample_objects([("mesh", mesh, "t")], AD)
    b = S.sample_objects([("mesh", FR.wrap(mesh), "t")], RC)
    assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)
    assert a.volume() == pytest.approx(1 / 6)


def test_fake_really_spells_things_differently():
    w = FR.wrap(sphere_brep())
    with pytest.raises(TypeError):
        len(w.Faces)
    assert w.Faces.Count == 1
    assert callable(w.Faces[0].Loops[0].Trims[0].IsReversed)
    assert FR.Vector3d(3, 4, 0).Length == 5.0
    assert list(w.Faces[0].PointAt(0.0, 0.0)) == list(w.Faces[0].PointAt(0.0, 0.0))
    with pytest.raises(AttributeError):
        w.Faces[0].Loops[0].Trims[0].EdgeIndex


# --------------------------------------------------------------------------------------
# Curved trimmed faces
# --------------------------------------------------------------------------------------

@pytest.mark.slow
def test_curved_trimmed_face_pulled_back_to_uv():
    R, h = 1.0, 2.0
    for slope in (0.0, 0.4):
        m = S.sample_brep(FR.trimmed_cylinder(R, h, slope), RC)
        assert [k for *_, k in m.patches] == ["uv", "planar", "planar"]
        assert m.is_closed and open_edge_count(m) == 0
        assert abs(m.volume() / (math.pi * R * R * h) - 1) < GOAL
    # Second order too.
    from conftest import slope as order
    ns = [8, 16, 32]
    errs = [S.sample_brep(FR.trimmed_cylinder(R, h, 0.4), RC,
                          S.Resolution(u_count=n, v_count=n)).volume() / (math.pi * R * R * h) - 1
            for n in ns]
    assert 1.7 <= order(ns, errs) <= 2.3


def test_curved_trimmed_face_render_mesh():
    b = FR.trimmed_cylinder(1.0, 2.0, 0.4, render_mesh="side")
    m = S.sample_brep(b, RC, S.Resolution(trimmed="render"))
    assert [k for *_, k in m.patches][0] == "render"
    assert m.is_closed and open_edge_count(m) == 0
    assert abs(m.volume() / (2 * math.pi) - 1) < 5e-3      # as good as the render mesh


def _off_surface(b):
    """Move the top trim edge 1 cm off the side surface: the pull-back must fail."""
    e = b.Edges[2]
    f = e._f
    e._f = lambda t: (f(t)[0] * 1.01, f(t)[1] * 1.01, f(t)[2])
    return b


def test_curved_trimmed_face_errors_and_fallback():
    b = _off_surface(FR.trimmed_cylinder(1.0, 2.0, 0.4))
    with pytest.raises(TrihydroError) as e:
        S.sample_brep(b, RC, source="model.3dm", label="Tank")
    msg = str(e.value)
    assert 'model.3dm: object "Tank" face 0' in msg and "render mesh" in msg
    # With a render mesh in the file, it is used instead (with a note).
    b = _off_surface(FR.trimmed_cylinder(1.0, 2.0, 0.4, render_mesh="side"))
    m = S.sample_brep(b, RC)
    assert [k for *_, k in m.patches][0] == "render"
    assert any("render mesh" in n for n in m.notes)
    assert m.is_closed


# --------------------------------------------------------------------------------------
# Open polysurfaces
# --------------------------------------------------------------------------------------

def test_naked_edges_are_named_and_located():
    from build import wigley_side, WIGLEY
    p = WIGLEY
    port = wigley_side(p["L"], p["B"], p["T"], p["D"], 1.0)
    stbd = wigley_side(p["L"], p["B"], p["T"], p["D"], -1.0)
    # No deck: open along the sheer, at z = D.
    m = S.sample_objects([("surface", port, "Hull side"), ("surface", stbd, "Hull side")],
                         AD, "coarse", 1e-6)
    assert len(m.naked_edges) == 2
    assert all(abs(e.zmin - p["D"]) < 1e-9 for e in m.naked_edges)
    assert S.check_watertight(m, p["T"]) == m.naked_edges    # above water: allowed
    with pytest.raises(TrihydroError) as e:
        S.check_watertight(m, p["D"] + 0.5, where="hull.3dm")
    msg = str(e.value)
    assert 'object "Hull side" edge' in msg and "below the waterplane" in msg
    assert "(100, 0, 10)" in msg or "(0, 0, 10)" in msg
    with pytest.raises(TrihydroError):
        S.check_watertight(m)
    # A box without its bottom: the gap is at the keel.
    b = box_brep((0, 0, 0), (4, 2, 3))
    m = S.sample_brep(b, AD)
    V, F = m.vertices, m.faces
    keep = ~np.all(np.abs(V[F][:, :, 2]) < 1e-12, axis=1)
    comp = Component("box", "hull", V, F[keep])
    from trihydro.geometry.plane import Plane
    with pytest.raises(TrihydroError) as e:
        S.check_watertight(comp, Plane.from_draft(1.0))
    assert 'component "box"' in str(e.value) and "z 0 to 0" in str(e.value)


def test_earclip_with_holes():
    outer = np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float)
    hole = np.array([[1, 1], [1, 2], [2, 2], [2, 1]], float)
    t = S.triangulate_polygon(outer, [hole])
    P = np.concatenate([outer, hole])
    a = P[t]
    area = 0.5 * ((a[:, 1, 0] - a[:, 0, 0]) * (a[:, 2, 1] - a[:, 0, 1])
                  - (a[:, 1, 1] - a[:, 0, 1]) * (a[:, 2, 0] - a[:, 0, 0]))
    assert np.all(area > 0) and area.sum() == pytest.approx(11.0)
    # A comb (many reflex vertices) and collinear points.
    xs = np.linspace(0, 10, 21)
    top = np.stack([xs[::-1], np.where(np.arange(21) % 2, 2.0, 1.0)], axis=1)
    comb = np.concatenate([np.stack([xs, np.zeros(21)], axis=1), top])
    t = S.triangulate_polygon(comb)
    a = comb[t]
    area = 0.5 * ((a[:, 1, 0] - a[:, 0, 0]) * (a[:, 2, 1] - a[:, 0, 1])
                  - (a[:, 1, 1] - a[:, 0, 1]) * (a[:, 2, 0] - a[:, 0, 0]))
    assert area.sum() == pytest.approx(abs(area2(comb)) / 2) and np.all(area > -1e-12)


def test_weld_points_merges_within_tolerance():
    p = np.array([[0, 0, 0], [1e-7, 0, 0], [1, 0, 0], [1 + 2e-7, 1e-7, 0], [5, 5, 5]], float)
    lab = S.weld_points(p, 1e-6)
    assert lab[1] == lab[0] and lab[3] == lab[2] and len(set(lab.tolist())) == 3


def test_resolution_conflicts_and_empty_specs_are_errors():
    # One of the two was used in silence; ",,," was the default.
    with pytest.raises(TrihydroError, match=r"resolution: 'tol=1mm' and --tolerance 1cm both "
                                            r"give the tolerance; give one"):
        S.parse_resolution("tol=1mm", tolerance="1cm")
    with pytest.raises(TrihydroError, match=r"'max_edge=1' and --max-edge 2 both give the "
                                            r"max edge"):
        S.parse_resolution("max_edge=1", max_edge="2")
    with pytest.raises(TrihydroError, match=r"resolution: ',,,' holds no option"):
        S.parse_resolution(",,,")
    assert S.parse_resolution("coarse", tolerance="1cm").tolerance == 0.01
