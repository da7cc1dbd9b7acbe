"""Free-floating equilibrium against closed forms and an independent exact computation.

Tolerances come from the solver's own: at convergence |ρV − m|/m ≤ TOL_FORCE and
|(B − G) × k| ≤ TOL_LEVER·L. A lever residual e tilts the plane by at most e/GM_min from
the exact attitude, which bounds the angle errors below. The independent check is
trimesh's slice-and-cap of the same polyhedron (round-off ~1e-12 relative).
"""
import math

import numpy as np
import pytest
import trimesh

from conftest import make_body
from trihydro import Body, Component, ConvergenceError, Plane, TrihydroError
from trihydro.geometry import shapes
from trihydro.stability.equilibrium import (TOL_FORCE, TOL_LEVER, equilibrium, solve_equilibrium,
                                  solve_offset, Counter)

RHO = 1.025
ROUND = 1e-11          # round-off of the independent computation (relative)


# ---- bodies ---------------------------------------------------------------------------

def trimaran(side_raise=5.0, nx=60):
    """A 100 m main Wigley hull and two 60 m side hulls raised ``side_raise`` m."""
    parts = [("main", shapes.wigley(100.0, 8.0, 5.0, depth=10.0, nx=nx, nz=16))]
    for y in (-12.0, 12.0):
        v, f = shapes.wigley(60.0, 3.0, 3.0, depth=6.0, nx=nx, nz=10, x0=20.0)
        parts.append(("side%+d" % y, (v + [0.0, y, side_raise], f)))
    return parts


def semisub():
    """Two pontoons, four columns and a deck box, each a separate component."""
    parts = []
    for y in (-15.0, 15.0):
        parts.append(("pontoon%+d" % y, shapes.box(60.0, 8.0, 6.0, origin=(0.0, y, 0.0),
                                                  n=(6, 2, 2))))
    for x in (8.0, 52.0):
        for y in (-15.0, 15.0):
            parts.append(("column%g%+g" % (x, y),
                          shapes.cylinder(4.0, 20.0, "z", (x, y, 16.0), n=32, n_len=4)))
    parts.append(("deck", shapes.box(60.0, 38.0, 4.0, origin=(0.0, 0.0, 26.0), n=(6, 4, 1))))
    return parts


def body_of(parts, transform=None):
    comps = []
    for name, (v, f) in parts:
        v = np.asarray(v, float)
        if transform is not None:
            v = transform(v)
        comps.append(Component(name, "hull", v, f))
    return Body(comps)


def independent(parts, plane, transform=None):
    """Volume and centre of buoyancy under ``plane`` by trimesh, component by component."""
    V, M = 0.0, np.zeros(3)
    for _, (v, f) in parts:
        v = np.asarray(v, float)
        if transform is not None:
            v = transform(v)
        m = trimesh.Trimesh(v, f, process=False)
        s = (v - plane.point) @ plane.normal
        if s.min() >= 0:
            continue
        sl = m if s.max() < 0 else m.slice_plane(plane.point, -plane.normal, cap=True)
        V += sl.volume
        M += sl.volume * sl.center_mass
    return V, M / V


def check_independent(parts, e, L, transform=None):
    V, B = independent(parts, e.plane, transform)
    assert abs(RHO * V - e.mass) / e.mass <= TOL_FORCE + ROUND
    lever = np.linalg.norm(np.cross(B - e.cog, e.plane.normal))
    assert lever <= TOL_LEVER * L * (1 + 1e-6) + ROUND * L
    # The reported residuals are the ones at the returned plane.
    assert e.residual["force"] <= TOL_FORCE and e.residual["moment"] <= TOL_LEVER * L
    return V, B


def rotation(axis_angle):
    """Rotation matrix of a rotation vector (Rodrigues)."""
    w = np.asarray(axis_angle, float)
    a = np.linalg.norm(w)
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]) / a
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


# ---- closed forms ---------------------------------------------------------------------

def test_box_upright_exact():
    L, B, D, T, KG = 20.0, 6.0, 4.0, 1.5, 2.0
    e = equilibrium(make_body(shapes.box(L, B, D)), RHO * L * B * T, (L / 2, 0.0, KG))
    assert e.draft == pytest.approx(T, rel=TOL_FORCE)
    assert (e.heel, e.trim) == (0.0, 0.0)
    assert e.gmt == pytest.approx(T / 2 + B ** 2 / (12 * T) - KG, rel=1e-12)
    assert e.gml == pytest.approx(T / 2 + L ** 2 / (12 * T) - KG, rel=1e-12)
    assert e.stable and not e.notes
    assert e.hydrostatics.displacement == pytest.approx(RHO * L * B * T, rel=TOL_FORCE)


def _wall_sided_angle(GM, BM, lever):
    """Root t = tan φ of t (GM + ½ BM t²) = lever (wall-sided formula), the real one."""
    r = np.roots([0.5 * BM, 0.0, GM, -lever])
    r = r[np.abs(r.imag) < 1e-12].real
    return math.degrees(math.atan(r[np.argmin(np.abs(r))]))


def test_box_list_from_off_centre_g_is_wall_sided():
    # Heel until the deck edge or bilge: GZ(φ) = sin φ (GM + ½ BM tan²φ) balances
    # the lever of an off-centre G, y_G cos φ (G to port heels to port: φ < 0).
    L, B, D, T, KG, yG = 20.0, 6.0, 4.0, 1.5, 2.0, 0.15
    BM = B ** 2 / (12 * T)
    GM = T / 2 + BM - KG
    e = equilibrium(make_body(shapes.box(L, B, D)), RHO * L * B * T, (L / 2, yG, KG))
    exact = _wall_sided_angle(GM, BM, -yG)
    assert math.degrees(math.atan(T / (B / 2))) > abs(exact)     # bilge still wet
    assert e.heel == pytest.approx(exact, abs=math.degrees(TOL_LEVER * L / GM))
    assert abs(e.trim) < 1e-9
    assert e.draft == pytest.approx(T, rel=1e-9)      # a box pivots about its centreline


def test_box_large_trim_is_wall_sided():
    # LCG forward of LCB by a: tan θ (GM_L + ½ BM_L tan²θ) = a, exact until the
    # stern bottom emerges (tan θ = T/(L/2)) or the bow deck immerses.
    L, B, D, T, KG = 20.0, 6.0, 6.0, 2.0, 2.0
    BML = L ** 2 / (12 * T)
    GML = T / 2 + BML - KG
    a = 2.5
    e = equilibrium(make_body(shapes.box(L, B, D)), RHO * L * B * T, (L / 2 + a, 0.0, KG))
    exact = _wall_sided_angle(GML, BML, a)
    assert 8.0 < exact < math.degrees(math.atan(T / (L / 2)))
    assert e.trim == pytest.approx(exact, abs=math.degrees(TOL_LEVER * L / GML))
    assert abs(e.heel) < 1e-9
    assert e.draft == pytest.approx(T, rel=1e-9)


def test_loll_when_upright_is_unstable():
    # GM < 0 upright: the wall-sided box lolls to tan φ = sqrt(−2 GM / BM), either side.
    L, B, D, T = 20.0, 6.0, 6.0, 3.0
    BM = B ** 2 / (12 * T)
    KG = T / 2 + BM + 0.05
    GM = T / 2 + BM - KG
    e = equilibrium(make_body(shapes.box(L, B, D)), RHO * L * B * T, (L / 2, 0.0, KG))
    loll = math.degrees(math.atan(math.sqrt(-2 * GM / BM)))
    assert abs(e.heel) == pytest.approx(loll, abs=math.degrees(TOL_LEVER * L / abs(GM)))
    assert e.stable
    assert any("unstable" in n and "loll" in n for n in e.notes)
    # Both lolls are listed as stable equilibria, the upright between them as unstable.
    stable = sorted(q["heel"] for q in e.equilibria if q["stable"] and abs(q["heel"]) < 90)
    assert stable == pytest.approx([-loll, loll], abs=math.degrees(TOL_LEVER * L / abs(GM)))
    assert any(abs(q["heel"]) < 1e-9 and not q["stable"] for q in e.equilibria)


def test_loll_found_from_an_unstable_upright_without_a_starting_heel():
    # The 60 x 10 x 6 m box at 1230 t (T = 2 m) with KG 5.5 m: GM = KB + BM - KG = -1/3 m.
    # Wall-sided, tan φ = sqrt(-2 GM / BM) = 0.4 exactly, which the plain downhill solver
    # skipped, reporting the capsize at 180 deg.
    e = equilibrium(make_body(shapes.box(60.0, 10.0, 6.0)), 1230.0, (30.0, 0.0, 5.5))
    loll = math.degrees(math.atan(0.4))
    assert abs(e.heel) == pytest.approx(loll, abs=1e-6) and f"{abs(e.heel):.4f}" == "21.8014"
    assert e.stable and abs(e.trim) < 1e-9
    found = [(round(q["heel"], 4), q["stable"]) for q in e.equilibria]
    assert (round(-loll, 4), True) in found and (round(loll, 4), True) in found
    assert (0.0, False) in found and (180.0, True) in found


def test_a_loll_is_said_once():
    """A 9 x 10 x 10 m box with G high: the heel search finds the loll at +-16.4 deg at
    level trim, and both refine, free in trim, to one trim loll of 37.37 deg. Each
    refinement said its own "starting attitude ... unstable" note (three loll notes, at
    slightly different angles, with the search's); the search's note alone is said, and
    names the trim it found."""
    from trihydro.errors import captured
    body = make_body(shapes.box(9.0, 10.0, 10.0))
    with captured() as records:
        e = equilibrium(body, 300.0, (4.5, 0.0, 4.3))
    said = [m for _, _, m in records if "unstable" in m or "loll" in m]
    assert len(said) == 1 and [n for n in e.notes if "loll" in n] == said
    assert said[0].endswith("this is the stable one nearest the start, an angle of loll "
                            "at heel 0.0000 deg, trim 37.3747 deg")
    assert said[0].count("trim 37.3747 deg (stable)") == 1 and "-0.0000" not in said[0]
    assert e.stable and e.trim == pytest.approx(37.3747, abs=1e-4)


def _open_deck_box():
    """The 100 x 10 x 10 m box without its deck (z = 10): open, its enclosed volume
    undefined (the divergence sum gave 8333 m3 for the 10 000 m3 box)."""
    v, f = shapes.box(100.0, 10.0, 10.0)
    deck = np.all(np.asarray(v)[np.asarray(f)][:, :, 2] == 10.0, axis=1)
    return make_body((v, np.asarray(f)[~deck]))


def test_an_open_body_floats_up_to_its_lowest_open_edge():
    """8600 t float the open-deck box at T = 8600 / (1.025 * 1000) m (it was 'the body
    sinks ... fully submerged displacement 1.025 * 8333.33 = 8541.67 t'); what needs more
    than the volume below the deck's edge is refused, saying the mesh is open."""
    body = _open_deck_box()
    e = equilibrium(body, 8600.0, (50.0, 0.0, 3.0))
    assert e.draft == pytest.approx(8600.0 / (RHO * 1000.0), rel=1e-9) and e.stable
    assert e.volume == pytest.approx(8600.0 / RHO, rel=TOL_FORCE)
    assert abs(e.heel) < 1e-9 and abs(e.trim) < 1e-9
    with pytest.raises(TrihydroError) as exc:
        equilibrium(body, 10300.0, (50.0, 0.0, 3.0))
    msg = str(exc.value)
    assert "fully submerged" not in msg and "8333" not in msg
    assert msg.startswith("load: the body sinks to its open edges: at heel 0.0000 deg, trim "
                          "0.0000 deg the water reaches the lowest open edge with 10000 m3 "
                          "displaced, less than the 10048.8 m3 the load needs; the mesh of ")
    assert msg.endswith("is open (open edges between z = 10 and 10 m), so its volume with "
                        "the open part closed is unknown")
    # Heeled 30 deg, the deck edge is under water before 9000 m3 are displaced.
    with pytest.raises(TrihydroError, match=r"at heel 30\.0000 deg, trim 0\.0000 deg the "
                       r"water reaches the lowest open edge with 7113\.25 m3 displaced"):
        solve_offset(Counter(body), np.array([0.0, 0.5, math.sqrt(0.75)]), 9000.0)
    assert solve_offset(Counter(body), np.array([0.0, 0.5, math.sqrt(0.75)]),
                        6000.0)[1].volume == pytest.approx(6000.0, rel=TOL_FORCE)


def _window_box():
    """(vertices, faces) of the 10 x 4 x 3 m box (on a grid x 0, 4, 6, 10 and z 0 .. 3 by
    1 m) with a 2 x 1 m window cut out of its starboard side y = -2 at x 4..6, z 1..2."""
    xs, ys, zs = (0.0, 4.0, 6.0, 10.0), (-2.0, 2.0), (0.0, 1.0, 2.0, 3.0)
    g, v, f = (xs, ys, zs), {}, []
    for axis in range(3):
        a, b = [i for i in range(3) if i != axis]
        for val, sgn in ((g[axis][0], -1.0), (g[axis][-1], 1.0)):
            for i in range(len(g[a]) - 1):
                for j in range(len(g[b]) - 1):
                    quad = []
                    for ii, jj in ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)):
                        q = [0.0, 0.0, 0.0]
                        q[axis], q[a], q[b] = val, g[a][ii], g[b][jj]
                        quad.append(v.setdefault(tuple(q), len(v)))
                    c = np.mean([list(q) for q in v if v[q] in quad], axis=0)
                    if axis == 1 and sgn < 0 and 4 < c[0] < 6 and 1 < c[2] < 2:
                        continue                                  # the window
                    t = [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]]
                    # (a, b, axis) is right-handed for axis 0 and 2, not for 1.
                    right = (sgn > 0) == (axis != 1)
                    f.extend(t if right else [tt[::-1] for tt in t])
    vv = np.zeros((len(v), 3))
    for q, n in v.items():
        vv[n] = q
    return vv, np.array(f)


def test_an_opening_dry_at_the_listed_equilibrium_is_no_error(tmp_path):
    """G 0.3 m to port lists the window box to port, lifting its starboard window: 41.5 t
    float at the wall-sided list tan(phi) (GM + BM tan^2(phi) / 2) = 0.3 (it was refused
    upright, "40 m3 ... less than the 40.4878 m3"); upright the same mass, or G to
    starboard, puts the window under water: refused as before. 41 t with G on the centre
    line float upright, the sill on the waterplane (dry, as a point on the plane is)."""
    body = make_body(_window_box())
    assert len(body.open_edges) == 4
    e = equilibrium(body, 41.5, (5.0, 0.3, 1.0))
    T = 41.5 / RHO / 40.0
    gm, bm = T / 2 + 16.0 / (12 * T) - 1.0, 16.0 / (12 * T)
    t = math.tan(math.radians(-e.heel))
    assert e.heel < -18 and t * (gm + bm * t * t / 2) == pytest.approx(0.3, abs=1e-6)
    assert e.volume == pytest.approx(41.5 / RHO, rel=TOL_FORCE) and e.stable
    up = equilibrium(body, 41.0, (5.0, 0.0, 1.0))
    assert abs(up.heel) < 1e-9 and up.draft == pytest.approx(1.0, abs=1e-9)
    for cog in ((5.0, 0.0, 1.0), (5.0, -0.3, 1.0)):
        with pytest.raises(TrihydroError, match=r"^load: the body sinks to its open edges: "
                           r"at heel 0\.0000 deg, trim 0\.0000 deg the water reaches the "
                           r"lowest open edge with 40 m3 displaced, less than the 40\.4878 "
                           r"m3 the load needs"):
            equilibrium(body, 41.5, cog)
    # The two volumes with the digits that tell them apart (it was "40 m3 ... the 40 m3").
    with pytest.raises(TrihydroError, match=r"with 40 m3 displaced, less than the "
                       r"40\.000001 m3 the load needs"):
        solve_offset(Counter(body), np.array([0.0, 0.0, 1.0]), 40.000001)
    # GZ judges each heel: upright the sill on the plane is dry (it was refused upright).
    from trihydro.stability.gz import gz_curve_mass
    g = gz_curve_mass(body, 41.0, (5.0, 0.3, 1.0), np.arange(-40.0, 0.1, 5.0))
    assert g.summary["list_angle"] == pytest.approx(-18.3141, abs=1e-4)
    import json
    from conftest import run_cli as run
    v, f = _window_box()
    path = tmp_path / "window.json"
    path.write_text(json.dumps({"components": [{"name": "hull", "role": "hull",
                                                "vertices": v.tolist(),
                                                "faces": f.tolist()}]}))
    r = run("equilibrium", path, "--mass", "41", "--cog", "5,0.3,1")
    assert r.returncode == 0, r.stderr
    assert "-18.3141" in r.stdout
    r = run("equilibrium", path, "--mass", "41.5", "--cog", "5,-0.3,1")
    assert r.returncode == 2 and r.stderr.splitlines()[-1].startswith(
        "trihydro: error: load: the body sinks to its open edges: at heel 0.0000 deg")


def test_capsizes_to_upside_down():
    # G near the deck of a shallow-draft box: it is stable only floating upside down.
    L, B, D, T = 10.0, 4.0, 3.0, 0.9
    e = equilibrium(make_body(shapes.box(L, B, D)), RHO * L * B * T, (L / 2, 0.0, 2.8))
    assert abs(e.heel) == pytest.approx(180.0, abs=1e-6) and abs(e.trim) < 1e-6
    assert e.stable and e.gmt > 0
    # Upside down the deck is the keel and the water is T above it: z = D − T in body
    # axes, with the normal pointing to −z.
    np.testing.assert_allclose(e.plane.normal, [0, 0, -1], atol=1e-9)
    assert (e.plane.point - [0, 0, D - T]) @ e.plane.normal == pytest.approx(0, abs=1e-9)
    assert any("capsized" in n for n in e.notes)


def _box_json(tmp_path):
    import json
    v = [[0, -5, 0], [100, -5, 0], [100, 5, 0], [0, 5, 0],
         [0, -5, 10], [100, -5, 10], [100, 5, 10], [0, 5, 10]]
    f = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [1, 2, 6],
         [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]]
    p = tmp_path / "box.json"
    p.write_text(json.dumps({"units": "m", "components": [
        {"name": "hull", "role": "hull", "vertices": v, "faces": f}]}))
    return str(p)


@pytest.mark.parametrize("cog", ["3,0,50", "50,0,8"])
def test_capsized_equilibrium_always_has_a_note(tmp_path, cog):
    # LCG and VCG swapped (3, 0, 50): the start is no equilibrium at all, plain downhill
    # ends upside down; (50, 0, 8): an unstable upright, the heel search finds 180 deg.
    # Both are capsized, and both must say so, in the notes and on the "stable" line.
    from conftest import run_cli as run
    r = run("equilibrium", _box_json(tmp_path), "--mass", "4100", "--cog", cog)
    assert r.returncode == 0, r.stderr
    assert "trihydro: note: the equilibrium found is capsized: heel 180.0000 deg" in r.stderr
    assert "it is stable in that inverted attitude" in r.stderr
    assert "stable: yes (capsized: upside down or on end, heel 180.00 deg" in r.stdout
    r = run("equilibrium", _box_json(tmp_path), "--mass", "4100", "--cog", "50,0,3")
    assert r.returncode == 0 and "capsized" not in r.stderr + r.stdout
    assert "stable: yes\n" in r.stdout


def test_capsized_flag_and_note_from_a_plain_downhill_solve():
    L, B, D, T = 100.0, 10.0, 10.0, 4.0
    e = equilibrium(make_body(shapes.box(L, B, D)), RHO * L * B * T, (3.0, 0.0, 50.0))
    assert e.capsized and e.as_dict()["capsized"] is True
    assert sum("the equilibrium found is capsized" in n for n in e.notes) == 1
    assert not equilibrium(make_body(shapes.box(L, B, D)), RHO * L * B * T,
                           (50.0, 0.0, 3.0)).capsized


# ---- independent exact checks -----------------------------------------------------------

@pytest.mark.parametrize("cog, what", [
    ((50.0, 0.4, 5.0), "list"),
    ((40.0, 0.0, 5.0), "large trim"),
    ((42.0, -0.5, 4.6), "list and trim"),
])
def test_wigley_against_trimesh(cog, what):
    parts = [("w", shapes.wigley(nx=60, nz=16))]
    body = body_of(parts)
    e = equilibrium(body, 0.9 * RHO * 4 / 9 * 100 * 10 * 6.25, cog)
    check_independent(parts, e, body.length)
    if "list" in what:
        assert abs(e.heel) > 5.0 and math.copysign(1, e.heel) == -math.copysign(1, cog[1])
    if "trim" in what:
        assert e.trim < -1.0           # G aft: stern down


def test_trimaran_side_hull_touches_down():
    parts = trimaran()
    body = body_of(parts)
    m = RHO * 4 / 9 * 100 * 8 * 5 * 0.8
    upright = equilibrium(body, m, (50.0, 0.0, 3.0))
    assert upright.heel == pytest.approx(0, abs=1e-9) and not upright.notes
    assert len(upright.hydrostatics.loops()) == 1            # side hulls clear
    # G off the centreline: it heels until the starboard hull is down.
    e = equilibrium(body, m, (50.0, -0.4, 3.0))
    check_independent(parts, e, body.length)
    assert e.heel > 5.0 and len(e.hydrostatics.loops()) == 2
    # G high: the main hull alone is unstable upright; it lolls onto a side hull.
    e = equilibrium(body, m, (50.0, 0.0, 5.0))
    check_independent(parts, e, body.length)
    assert len(e.hydrostatics.loops()) == 2 and e.stable
    assert any("unstable" in n and "loll" in n for n in e.notes)


def test_semisub_in_arbitrary_orientation():
    parts = semisub()
    G = np.array([30.0, 0.0, 8.0])
    m = RHO * (2 * 60 * 8 * 6 + 4 * math.pi * 16 * 10.0)     # columns wet 10 m
    e0 = equilibrium(body_of(parts), m, G)
    assert (abs(e0.heel), abs(e0.trim)) < (1e-9, 1e-9)
    # Columns are 32-gons: their waterplane is the inscribed polygon's area.
    a_col = 16 * 16.0 * math.sin(2 * math.pi / 32)
    assert e0.draft == pytest.approx(6.0 + (m / RHO - 2 * 60 * 8 * 6) / (4 * a_col),
                                     rel=TOL_FORCE)
    centre = np.array([30.0, 0.0, 15.0])
    gm_min = min(e0.gmt, e0.gml)
    rng = np.random.default_rng(1)
    for w in [np.array([0.5, -0.7, 0.3])] + [rng.normal(size=3) for _ in range(5)]:
        # Up to ~170 degrees about skew axes: the start (the body's own upright) may be
        # upside down, and the solver must still find the rotated equilibrium.
        R = rotation(w / np.linalg.norm(w) * min(np.linalg.norm(w), 3.0))

        def tf(v):
            return (v - centre) @ R.T + centre

        body = body_of(parts, tf)
        e = equilibrium(body, m, tf(G[None])[0])
        check_independent(parts, e, body.length, tf)
        k = R @ [0.0, 0.0, 1.0]
        angle = math.acos(min(1.0, float(e.plane.normal @ k)))
        assert angle <= 2 * TOL_LEVER * max(body.length, e0.hydrostatics.lwl) / gm_min
        # The same plane, rotated: the rotated equilibrium point lies on it.
        p0 = tf(e0.plane.point[None])[0]
        assert abs((p0 - e.plane.point) @ e.plane.normal) < 1e-6
        assert e.displacement == pytest.approx(m, rel=TOL_FORCE)
        assert not any("unstable" in n for n in e.notes)   # the start was no equilibrium


def test_step_bottom_waterplane_jumps():
    # An aft box whose bottom is at the waterline: the waterplane area jumps with trim.
    parts = [("fore", shapes.box(30.0, 6.0, 6.0, origin=(10.0, 0.0, 0.0), n=(3, 1, 1))),
             ("aft", shapes.box(10.0, 6.0, 4.0, origin=(0.0, 0.0, 2.0), n=(1, 1, 1)))]
    body = body_of(parts)
    m = RHO * 30 * 6 * 2.0
    for cog in ((25.0, 0.0, 3.0), (22.0, 0.0, 3.0), (21.0, 0.3, 3.0)):
        e = equilibrium(body, m, cog)
        check_independent(parts, e, body.length)


def test_start_attitude_and_multiple_starts():
    L, B, D, T = 10.0, 4.0, 3.0, 1.5
    body = make_body(shapes.box(L, B, D))
    m, G = RHO * L * B * T, (L / 2, 0.0, 1.2)
    a = equilibrium(body, m, G)
    b = equilibrium(body, m, G, heel0=25.0, trim0=3.0)
    np.testing.assert_allclose(b.plane.normal, a.plane.normal, atol=1e-6)
    # G at mid-depth: upright and upside down are both stable here; the upright one has
    # the lower energy, and the note lists the other.
    c = equilibrium(body, m, G, starts=[(0.0, 0.0), (170.0, 0.0)])
    assert abs(c.heel) < 1e-6
    assert any("distinct equilibria" in n for n in c.notes)


class Pendulum:
    """A hull weight m1 at G1 and a weight m2 hanging on a line of length ℓ from S.

    The hanging weight's centre is S − ℓ k: it moves with the plane. Statics says it acts
    as if at S; its free-surface-like virtual rise is m2 ℓ / m on both axes.
    """

    def __init__(self, m1, g1, m2, s, ell):
        self.m1, self.g1, self.m2, self.s, self.ell = m1, np.asarray(g1, float), m2, \
            np.asarray(s, float), ell

    def gravity(self, plane):
        m = self.m1 + self.m2
        g2 = self.s - self.ell * plane.normal
        return m, (self.m1 * self.g1 + self.m2 * g2) / m

    def virtual_rise(self, plane):
        return np.eye(2) * self.m2 * self.ell / (self.m1 + self.m2)

    def describe(self):
        return {"method": "pendulum"}


def test_load_whose_centre_moves_with_the_plane():
    body = make_body(shapes.wigley(nx=60, nz=16))
    load = Pendulum(2000.0, (50.0, 0.3, 4.0), 300.0, (55.0, 1.0, 9.0), 4.0)
    e = solve_equilibrium(body, load)
    same = equilibrium(body, 2300.0, (load.m1 * load.g1 + load.m2 * load.s) / 2300.0)
    L = body.length
    angle = math.acos(min(1.0, float(e.plane.normal @ same.plane.normal)))
    assert angle <= 2 * TOL_LEVER * L / min(same.gmt, same.gml)
    assert e.gmt == pytest.approx(same.gmt, abs=1e-5)
    assert e.load == {"method": "pendulum"}


# ---- the offset solve ------------------------------------------------------------------

def test_offset_solve_brackets_from_anywhere():
    body = make_body(shapes.sphere(2.0, (0, 0, 2.0), n=32))
    ev = Counter(body)
    vol = body.volume()
    k = np.array([0.3, -0.2, 0.9])
    k /= np.linalg.norm(k)
    for frac in (1e-4, 0.3, 0.5, 0.9999):
        for c0 in (-50.0, 0.0, 50.0):        # starts far outside the body too
            c, st = solve_offset(ev, k, frac * vol, c0)
            assert abs(st.volume - frac * vol) <= TOL_FORCE * frac * vol



def test_offset_bracket_passes_over_the_vertices_only_when_a_step_needs_it():
    # The first bracket ends (the planes through the lowest and highest vertex) cost a
    # pass over all vertices. The cut triangles' vertex heights bound them for free, so a
    # Newton step that stays within the waterline's band needs no pass; a far start still
    # brackets exactly. Either way the iterates are those of the bracket computed at once:
    # forgetting the free bounds (known_range = None) gives the same bits.
    body = make_body(shapes.wigley(nx=40, nz=16))
    ev = Counter(body)
    k = np.array([0.02, 0.25, 1.0])
    k /= np.linalg.norm(k)
    vt = 0.4 * body.volume()
    c_ref, _ = solve_offset(ev, k, vt, 0.0)
    passes = []
    height_range = body.height_range

    def counted(plane):
        passes.append(1)
        return height_range(plane)

    body.height_range = counted
    for c0 in (c_ref + 1e-3, c_ref - 2e-3, -40.0, 40.0):
        del passes[:]
        c, st = solve_offset(ev, k, vt, c0)
        n_lazy = len(passes)
        assert abs(st.volume - vt) <= TOL_FORCE * vt
        first = ev(ev.plane(c0, k))
        first.known_range = None                  # no free bounds: the pass at once
        del passes[:]
        c2, st2 = solve_offset(ev, k, vt, c0, state=first)
        assert c2 == c and st2.volume == st.volume
        assert len(passes) == 1
        assert n_lazy == (0 if abs(c0 - c_ref) < 1.0 else 1)


# ---- impossible cases -------------------------------------------------------------------

def test_impossible_cases_are_clear_errors():
    body = make_body(shapes.box(10.0, 4.0, 3.0))
    with pytest.raises(TrihydroError, match="mass must be positive"):
        equilibrium(body, 0.0, (5, 0, 1))
    with pytest.raises(TrihydroError, match="mass must be positive"):
        equilibrium(body, -3.0, (5, 0, 1))
    full = RHO * 120.0
    with pytest.raises(TrihydroError, match="the body sinks.*123 t"):
        equilibrium(body, full * 1.01, (5, 0, 1))
    with pytest.raises(TrihydroError, match="the body sinks"):
        equilibrium(body, full, (5, 0, 1))
    with pytest.raises(ConvergenceError, match=r"did not converge in 1 iterations.*force "
                                               r"residual.*lever residual"):
        equilibrium(body, 0.5 * full, (5, 0.4, 1), max_iter=1)
    with pytest.raises(TrihydroError, match="trim within"):
        equilibrium(body, 0.5 * full, (5, 0, 1), trim0=95.0)
    assert issubclass(ConvergenceError, TrihydroError)


def test_result_dict_has_the_public_keys():
    e = equilibrium(make_body(shapes.wigley(nx=40, nz=12)), 2000.0, (50, 0.1, 5))
    d = e.as_dict()
    for k in ("draft heel trim displacement volume cob waterplane gmt gml residual "
              "iterations load hydrostatics notes").split():
        assert k in d, k
    assert set(d["waterplane"]) == {"point", "normal"}
    assert set(d["residual"]) == {"force", "moment"}
    assert len(d["cob"]) == 3 and d["load"]["method"] == "solid"
    assert d["hydrostatics"]["displacement"] == pytest.approx(2000.0, rel=TOL_FORCE)
    again = Plane(d["waterplane"]["point"], d["waterplane"]["normal"])
    assert again.angles() == pytest.approx((e.heel, e.trim), abs=1e-12)


def test_a_neutral_direction_is_not_unstable():
    """A cube half immersed with G 0.5 m under its centre: the upright is unstable
    (GM = 2.5 + 100/60 − 4.5 = −1/3 m) and the wall-sided GZ vanishes again at
    tan² φ = −2 GM / BM = 0.4, φ = 32.3115°, where the heel is stiff (0.7888 m) and the
    trim exactly neutral (the eigenvalue is −2e-15 m of round-off). That equilibrium is
    found and stable, with a note; it was refused as 'no stable equilibrium'."""
    from trihydro import Body, Component
    from trihydro.geometry import shapes
    from trihydro.stability.equilibrium import solve_equilibrium
    from trihydro.stability.loads import FixedWeight
    body = Body([Component("cube", "hull", *shapes.box(10, 10, 10, origin=(0, 0, 0)))])
    eq = solve_equilibrium(body, FixedWeight(512.5, (5.0, 0.0, 4.5)))
    assert eq.stable and abs(eq.heel) == pytest.approx(math.degrees(math.atan(math.sqrt(0.4))),
                                                       abs=1e-6)
    assert eq.gmt == pytest.approx(1.6667 * 0.4 / math.cos(math.atan(math.sqrt(0.4))),
                                   abs=1e-3)
    assert any("neutral in one direction" in n for n in eq.notes)


@pytest.mark.parametrize("command", ["equilibrium", "gz"])
def test_a_mass_too_light_to_resolve_names_the_mass_not_the_solver(tmp_path, command):
    # A draft of 1e-11 of the model's size is below its round-off: the error says the
    # mass is too light, not that "offset" found no plane (findingsC F8).
    import json
    from conftest import run_cli as run
    r = run(command, _box_json(tmp_path), "--mass", "1e-6", "--cog", "50,0,1")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "offset:" not in r.stderr
    assert ("error: the mass (--mass, --masses or the condition's) displaces only "
            "9.7561e-07 m3: it floats " in r.stderr)
    assert ("a draft below what the model's round-off resolves: too light to float "
            "meaningfully; give a larger mass\n" in r.stderr)
    # A dinghy drawn in mm and read as metres: the same error asks for the unit.
    v, f = shapes.box(4000.0, 1600.0, 600.0, origin=(0, -800.0, 0))
    p = tmp_path / "dinghy.json"
    p.write_text(json.dumps({"components": [
        {"name": "hull", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    r = run(command, p, "--mass", "0.3", "--cog", "2,0,0.3")
    assert r.returncode == 2 and "too light to float meaningfully; give a larger mass; " \
        "the model is 4000 m across, larger than any ship: is it in another unit? In " \
        "millimetres it is 4 m (--units mm)" in r.stderr
