"""Mesh file readers: numpy STL readers against trimesh; raw-coordinate and corrupt-file checks;
contacts between shells; units."""
import json
import os

import numpy as np
import pytest
import trimesh

from trihydro import TrihydroError, hydrostatics, load, upright_table
from trihydro.geometry import shapes
from trihydro.io.meshfiles import read_stl

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLES = os.path.join(ROOT, "samples")


def soup_equal(v, f, mesh):
    """Same triangles, vertex by vertex (bitwise)."""
    tri = np.asarray(mesh.vertices, dtype=np.float64)[np.asarray(mesh.faces)]
    return np.array_equal(v[f], tri)


@pytest.mark.parametrize("name", ["trimaran", "semisub", "wigley", "buoy", "barge"])
def test_binary_stl_reader_matches_trimesh(name):
    path = os.path.join(SAMPLES, name + ".stl")
    (cname, v, f), = read_stl(path)
    assert cname == name
    m = trimesh.load(path, process=False)
    assert soup_equal(v, f, m)
    # Welded on bitwise-equal coordinates: as many vertices as trimesh's exact merge.
    ref = np.unique(np.asarray(m.vertices), axis=0)
    assert len(v) == len(ref)
    np.testing.assert_array_equal(np.unique(v, axis=0), ref)


def test_ascii_stl_reader_matches_trimesh(tmp_path):
    v, f = shapes.sphere(3.0, n=20)
    m = trimesh.Trimesh(v, f, process=False)
    path = str(tmp_path / "ball.stl")
    m.export(path, file_type="stl_ascii")
    (cname, rv, rf), = read_stl(path)
    assert soup_equal(rv, rf, trimesh.load(path, process=False))
    assert len(rv) == len(v)


def test_ascii_stl_with_several_solids_gives_one_component_each(tmp_path):
    parts = []
    for i, name in enumerate(("left", "right")):
        v, f = shapes.box(2, 2, 2, origin=(3 * i, 0, 0))
        text = trimesh.Trimesh(v, f, process=False).export(file_type="stl_ascii")
        parts.append(text.replace("solid ", "solid %s" % name, 1)
                     .replace("endsolid", "endsolid %s" % name))
    path = tmp_path / "two.stl"
    path.write_text("\n".join(parts))
    body = load(str(path))
    assert [c.name for c in body.components] == ["left", "right"]
    assert body.volume() == pytest.approx(16.0, abs=1e-12)


def _careful(block):
    """The vertex numbers of an ASCII block by the regular expression (the careful path)."""
    from trihydro.io.meshfiles import _VERTEX
    return np.array(_VERTEX.findall(block), dtype=np.bytes_).astype(np.float64)


def _ascii_text(fmt, sep=" ", indent=" ", eol="\n"):
    v, f = shapes.sphere(3.0, (0.5, -0.25, 1e-7), n=6)
    out = ["solid s"]
    for t in v[f]:
        n = np.cross(t[1] - t[0], t[2] - t[0])
        out.append(indent + "facet normal" + "".join(sep + fmt % float(x) for x in n))
        out.append(2 * indent + "outer loop")
        for p in t:
            out.append(3 * indent + "vertex" + "".join(sep + fmt % float(x) for x in p))
        out.append(2 * indent + "endloop")
        out.append(indent + "endfacet")
    out.append("endsolid s")
    return (eol.join(out) + eol).encode()


def _lines(text):
    """The line path's (vertices, faces) of one ASCII block, or None."""
    from trihydro.io.meshfiles import _ascii_lines, _facets
    found = _facets(text)
    return _ascii_lines(found) if found else None


def _careful_welded(text):
    from trihydro.io.meshfiles import _weld64
    v, f = _weld64(_careful(text))
    return v, f.reshape(-1, 3)


@pytest.mark.parametrize("fmt,sep,indent,eol", [
    ("%.6g", " ", " ", "\n"),            # some numbers with exponents (1e-07), most without
    ("%.3f", " ", " ", "\n"),            # no exponent at all
    ("%.6e", " ", "  ", "\n"),           # every number with one
    ("%.17G", "\t", "\t", "\r\n"),       # upper-case exponents, tabs, CR LF
    ("%r", " ", "", "\n"),               # no indent; repr (1e-07, -0.0)
    ("%.0e", "  ", "", "\n"),            # 3e+00 and the like
])
def test_ascii_line_path_reads_what_the_careful_path_reads(fmt, sep, indent, eol):
    # Welded on the text of the distinct lines, then on their values: the same vertices,
    # bit for bit, and the same faces, in the same order, as every line parsed and welded.
    text = _ascii_text(fmt, sep, indent, eol)
    fast = _lines(text)
    assert fast is not None
    v, f = _careful_welded(text)
    assert fast[0].shape == v.shape and np.array_equal(fast[0].view(np.uint64), v.view(np.uint64))
    assert np.array_equal(fast[1], f)


def test_ascii_line_path_welds_values_written_two_ways():
    # 0.5 and 5e-1 (and 0 and -0.0) are one vertex, as when every line is parsed.
    text = _ascii_text("%.6g")
    first = text.find(b"vertex")
    line = text[first:text.find(b"\n", first)]
    other = b"vertex " + b" ".join(b"%.17e" % float(x) for x in line.split()[1:])
    k = text.rfind(line)
    assert k > first
    text = text[:k] + other + text[k + len(line):]
    fast = _lines(text)
    v, f = _careful_welded(text)
    assert np.array_equal(fast[0], v) and np.array_equal(fast[1], f)
    assert len(v) == len(_lines(_ascii_text("%.6g"))[0])


@pytest.mark.parametrize("old,new", [
    (b"vertex 0.5", b"vertex 0.5a"),          # a letter glued to a number
    (b"vertex 0.5", b"vertex nan"),           # not a finite number
    (b"vertex 0.5", b"vertex 1e999"),         # nor this
    (b"vertex 0.5", b"vertex e5"),            # an exponent with no number
    (b"vertex 0.5", b"vertex 0.5e"),          # a number with no exponent
    (b"vertex 0.5", b"vertex 0.5."),
    (b"vertex 0.5", b"vertex 0.5,"),          # punctuation
    (b"vertex 0.5", b"vertex 0.5 1"),         # a number too many
    (b"vertex 0.5", b"vertex 0.5 vertex"),    # a keyword too many
    (b"vertex 0.5", b"vertex0.5"),            # a keyword glued to a number
    (b"vertex 0.5", b"0.5 vertex"),           # the keyword not first
    (b"outer loop", b"outer lop"),            # a keyword misspelt
    (b"outer loop", b"inner loop"),
    (b"vertex", b"vertx"),
    (b"endloop", b"endloop endloop"),
    (b"endloop", b"endloop\n"),               # a line more
])
def test_ascii_line_path_refuses_anything_else(old, new):
    for fmt in ("%.6g", "%.3f", "%.6e"):
        text = _ascii_text(fmt)
        # Put the change in the middle (a number 0.5 is made there if none is).
        mid = text.find(b"vertex", len(text) // 2)
        line_end = text.find(b"\n", mid)
        if old.startswith(b"vertex 0.5"):
            text = text[:mid] + b"vertex 0.5 0.25 0.125" + text[line_end:]
        i = text.find(old, mid if old.startswith(b"vertex") else text.rfind(old, 0, mid))
        bad = text[:i] + new + text[i + len(old):]
        assert _lines(bad) is None, (fmt, old, new)


@pytest.mark.parametrize("a,b", [
    (b"vertex 1 2", b"vertex 3 4 5 6"),     # a number short in one line, one over in another
    (b"vertex 1 2", b"3 vertex 4 5 6"),     # and every fourth word still a keyword
])
def test_ascii_line_path_counts_the_words_of_each_line(a, b):
    text = _ascii_text("%.6g")
    i = text.find(b"vertex", len(text) // 2)
    j = text.find(b"\n", i)
    k = text.find(b"\n", j + 1)
    assert text[j + 1:k].strip().startswith(b"vertex")
    text = text[:i] + a + b"\n" + b + text[k:]
    assert _lines(text) is None


@pytest.mark.parametrize("bad", [b"0.5e", b"0.5.", b"0.5-"])
def test_ascii_line_path_reads_the_last_number_to_its_end(bad):
    # A new vertex in the last vertex line is the last distinct line: the parse must not
    # stop at its bad number unseen.
    text = _ascii_text("%.6g")
    k = text.rfind(b"vertex")
    end = text.find(b"\n", k)
    text = text[:k] + b"vertex 9 9 " + bad + text[end:]
    assert _lines(text) is None


@pytest.mark.parametrize("old,new", [
    (b"endloop\n endfacet", b"endloop endfacet\n"),   # as many lines, the vertex lines kept
    (b"endloop\n endfacet", b"endloop endfacet"),     # a line fewer a facet
    (b"\n facet", b"\n\n facet"),                     # blank lines
    (b"\n   vertex", b" vertex"),                     # the whole loop on one line
])
def test_ascii_stl_laid_out_otherwise_reads_the_same(tmp_path, old, new):
    # Read by the line path where its vertex lines are where it takes them, else by the
    # careful path: the same mesh either way.
    text = _ascii_text("%.6g")
    odd = text.replace(old, new)
    assert odd != text
    (tmp_path / "a.stl").write_bytes(text)
    (tmp_path / "b.stl").write_bytes(odd)
    (_, va, fa), = read_stl(str(tmp_path / "a.stl"))
    (_, vb, fb), = read_stl(str(tmp_path / "b.stl"))
    assert np.array_equal(va, vb) and np.array_equal(fa, fb)


@pytest.mark.parametrize("how", ["upper", "mixed", "bom", "bom upper"])
def test_ascii_stl_in_capitals_or_after_a_byte_order_mark_reads_the_same(tmp_path, how):
    """SOLID / FACET NORMAL / VERTEX / ENDSOLID were "no vertex lines", a UTF-8 byte-order
    mark before 'solid' (Windows tools) "not ASCII ... it looks truncated": the same mesh
    as the plain file, also with two solids (their names kept as written)."""
    text = _ascii_text("%.6g").replace(b"endsolid s", b"endsolid s\nsolid T")
    text += _ascii_text("%.6g").split(b"\n", 1)[1].replace(b"endsolid s", b"endsolid T")
    odd = text
    if "upper" in how:
        odd = odd.upper()
    if "mixed" in how:
        odd = odd.replace(b"vertex", b"Vertex").replace(b"facet", b"FACET")
        odd = odd.replace(b"solid", b"Solid")
    if "bom" in how:
        odd = b"\xef\xbb\xbf" + odd
    (tmp_path / "a.stl").write_bytes(text)
    (tmp_path / "b.stl").write_bytes(odd)
    a, b = read_stl(str(tmp_path / "a.stl")), read_stl(str(tmp_path / "b.stl"))
    assert [p[0] for p in b] == (["S", "T"] if "upper" in how else ["s", "T"])
    assert len(a) == len(b) == 2
    for (_, va, fa), (_, vb, fb) in zip(a, b):
        assert np.array_equal(va, vb) and np.array_equal(fa, fb)
    # A capital file without its ENDSOLID is still called truncated.
    (tmp_path / "c.stl").write_bytes(odd.replace(b"ENDSOLID S", b"").replace(b"ENDSOLID T",
                                                                             b""))
    if "upper" in how:
        with pytest.raises(TrihydroError, match="truncated ASCII STL"):
            read_stl(str(tmp_path / "c.stl"))


def test_ascii_stl_careful_path_names_the_bad_line(tmp_path):
    v, f = shapes.box(2, 2, 2)
    text = trimesh.Trimesh(v, f, process=False).export(file_type="stl_ascii")
    lines = text.splitlines()
    k = next(i for i, ln in enumerate(lines) if "vertex" in ln)
    lines[k] = "vertex 1.0 abc 2.0"
    path = tmp_path / "bad.stl"
    path.write_text("\n".join(lines))
    with pytest.raises(TrihydroError, match=r"bad\.stl: line %d: 'abc' is not a number" % (k + 1)):
        load(str(path))


@pytest.mark.parametrize("fmt", ["stl", "stl_ascii", "obj", "off"])
def test_nan_in_the_raw_coordinates_is_an_error(tmp_path, fmt):
    v, f = shapes.box(2, 2, 2)
    v = v.copy()
    v[3, 1] = np.nan
    ext = "stl" if fmt.startswith("stl") else fmt
    path = str(tmp_path / ("nan." + ext))
    data = trimesh.Trimesh(v, f, process=False).export(file_type=fmt)
    with open(path, "wb") as fh:
        fh.write(data if isinstance(data, bytes) else data.encode())
    with pytest.raises(TrihydroError, match=r"NaN or infinite coordinates"):
        load(path)


def test_inf_in_an_obj_is_an_error(tmp_path):
    p = tmp_path / "inf.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1e400 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n")
    with pytest.raises(TrihydroError, match=r"inf\.obj: 1 vertices have NaN or infinite"):
        load(str(p))


@pytest.mark.parametrize("ext,data,msg", [
    ("stl", b"", "empty or truncated file"),
    ("stl", b"   \n", "empty or truncated file"),
    ("stl", b"\x00" * 80 + b"\x05\x00\x00\x00" + b"\x00" * 100, "looks truncated"),
    ("stl", b"\x89garbage" * 40, "not a valid STL file"),
    ("stl", b"solid x\nendsolid x\n", "empty or truncated file"),
    ("stl", b"solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n", "corrupt ASCII STL"),
    ("obj", b"\x89\xff\xfe garbage \x00\x01" * 20, "not a valid OBJ file"),
    ("off", b"\x89\xff\xfe garbage \x00\x01" * 20, "not a valid OFF file"),
    ("off", b"OFF\n8 12 0\n0 0 0\n", "truncated OFF file"),
    ("off", b"OFF\n# c\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "bad.off: the OFF header "
     "announces 2 faces, but 1 face lines follow the 3 vertices \\(truncated, or a wrong "
     "count\\)"),
    ("off", b"OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", "announces 1 faces, but "
     "2 face lines"),
    ("off", b"OFF\n3 x 0\n0 0 0\n1 0 0\n0 1 0\n",
     "not a valid OFF file \\(no face count after the vertex count\\)"),
    ("obj", b"", "empty or truncated file"),
])
def test_garbage_and_truncated_files_give_a_clear_error(tmp_path, ext, data, msg):
    p = tmp_path / ("bad." + ext)
    p.write_bytes(data)
    with pytest.raises(TrihydroError, match=msg):
        load(str(p))


def test_stl_loading_does_not_import_trimesh_or_scipy():
    """Nor numpy.ma (which np.median imports: 10 ms of every load)."""
    import subprocess
    import sys
    code = ("import sys; sys.path.insert(0, %r); import trihydro; "
            "trihydro.load(%r); print(sorted(m for m in sys.modules "
            "if m.split('.')[0] in ('trimesh', 'scipy') "
            "or m.split('.')[:2] == ['numpy', 'ma']))"
            % (os.path.join(ROOT, "engine"), os.path.join(SAMPLES, "barge.stl")))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip().splitlines()[-1]
    assert out == "[]"


# -- units -----------------------------------------------------------------------------

def test_a_model_in_millimetres_without_units_is_an_error(tmp_path):
    v, f = shapes.box(60000, 12000, 5000)
    p = str(tmp_path / "mm.stl")
    trimesh.Trimesh(v, f, process=False).export(p)
    with pytest.raises(TrihydroError, match=r"is it in millimetres\? Pass --units mm "
                       r"\(or --units m to take it in metres\)"):
        load(p)
    assert load(p, units="mm").volume() == pytest.approx(60 * 12 * 5, rel=1e-12)
    assert load(p, units="m").volume() == pytest.approx(60000 * 12000 * 5000.0, rel=1e-12)


# -- contacts --------------------------------------------------------------------------

def two_boxes(tmp_path, split=True, n=(1, 1, 1)):
    """A 4 × 2 × 2 box, whole or as two 2 × 2 × 2 boxes that touch at x = 2."""
    if split:
        a = shapes.box(2, 2, 2, n=n)
        b = shapes.box(2, 2, 2, origin=(2, 0, 0), n=n)
        meshes = [trimesh.Trimesh(*a, process=False), trimesh.Trimesh(*b, process=False)]
        m = trimesh.util.concatenate(meshes)
    else:
        m = trimesh.Trimesh(*shapes.box(4, 2, 2, n=(2 * n[0], n[1], n[2])), process=False)
    p = str(tmp_path / ("split.stl" if split else "whole.stl"))
    m.export(p)
    return p


@pytest.mark.parametrize("heel", [0.0, 20.0])
def test_two_touching_boxes_have_the_wetted_area_of_one(tmp_path, heel):
    split = load(two_boxes(tmp_path, True))
    whole = load(two_boxes(tmp_path, False))
    assert any("2 pairs of coincident triangles facing opposite ways" in n and "8 m²" in n
               for n in split.notes)
    a = hydrostatics(split, draft=1.0, heel=heel)
    b = hydrostatics(whole, draft=1.0, heel=heel)
    assert a.wetted_area == pytest.approx(b.wetted_area, abs=1e-9)
    assert a.volume == pytest.approx(b.volume, abs=1e-9)
    if heel == 0:
        assert a.wetted_area == pytest.approx(4 * 2 + 2 * (4 + 2), abs=1e-9)


def _flip_diagonal(v, f, x):
    """The faces ``f`` with the quad of the face at ``x`` split by its other diagonal."""
    f = np.array(f)
    at = np.nonzero(np.all(np.isclose(v[f][:, :, 0], x), axis=1))[0]
    t1, t2 = f[at[0]].tolist(), f[at[1]].tolist()
    for r in range(3):
        p, q, o = t1[r:] + t1[:r]
        if p in t2 and q in t2:
            break
    w, = [i for i in t2 if i not in (p, q)]
    f[at[0]], f[at[1]] = (q, o, w), (o, p, w)
    return f


@pytest.mark.parametrize("welded", [True, False])
def test_two_touching_boxes_in_one_mesh_with_walls_split_differently(tmp_path, welded):
    """Two closed boxes in ONE mesh touching along x = 2, the common face split by one
    diagonal on one side and the other on the other: a wall inside the body, left out
    (findingsC F15); the same numbers as the boxes as two components."""
    a = shapes.box(2, 2, 2)
    bv, bf = shapes.box(2, 2, 2, origin=(2, 0, 0))
    bf = _flip_diagonal(bv, bf, 2.0)
    m = trimesh.util.concatenate([trimesh.Trimesh(*a, process=False),
                                  trimesh.Trimesh(bv, bf, process=False)])
    if welded:
        m.merge_vertices()
    p = tmp_path / "one.json"
    p.write_text(json.dumps({"units": "m", "components": [
        {"name": "hull", "role": "hull", "vertices": m.vertices.tolist(),
         "faces": m.faces.tolist()}]}))
    body = load(str(p))
    assert any("removed 4 triangles of a wall inside the mesh" in n for n in body.notes)
    whole = load(two_boxes(tmp_path, False))
    for heel in (0.0, 20.0):
        h = hydrostatics(body, draft=1.0, heel=heel)
        h0 = hydrostatics(whole, draft=1.0, heel=heel)
        for k in ("volume", "wetted_area", "waterplane_area", "it", "il", "lwl", "bwl"):
            assert getattr(h, k) == pytest.approx(getattr(h0, k), rel=1e-12, abs=1e-12), k


def test_every_object_of_an_obj_is_a_component(tmp_path):
    """`o` lines make components, in the file's order (trimesh merged the objects of an
    OBJ without materials into one mesh, and two boxes touching over a wall split by
    other diagonals were refused as a shell inside another; findingsC F16)."""
    lines = []
    base = 1
    for name, x0 in (("aft", 0.0), ("fwd", 5.0)):
        lines.append("o %s" % name)
        for z in (0, 3):
            for x, y in ((x0, -2), (x0 + 5, -2), (x0 + 5, 2), (x0, 2)):
                lines.append("v %g %g %g" % (x, y, z))
        for q in ((1, 4, 3, 2), (5, 6, 7, 8), (1, 2, 6, 5), (2, 3, 7, 6), (3, 4, 8, 7),
                  (4, 1, 5, 8)):
            lines.append("f " + " ".join(str(i + base - 1) for i in q))
        base += 8
    p = tmp_path / "two.obj"
    p.write_text("\n".join(lines) + "\n")
    body = load(str(p))
    assert [c.name for c in body.components] == ["aft", "fwd"]
    ref = trimesh.load(str(p), process=False, split_objects=True)
    for c in body.components:
        assert c.volume() == pytest.approx(ref.geometry[c.name].volume, rel=1e-12)
    h = hydrostatics(body, draft=1.0)
    assert (h.volume, h.wetted_area) == pytest.approx((40.0, 68.0), rel=1e-12)


def test_a_column_on_a_pontoon_does_not_count_its_footprint(tmp_path):
    pontoon = shapes.box(10, 6, 2, n=(5, 3, 1))
    column = shapes.box(2, 2, 4, origin=(4, 0, 2))
    m = trimesh.util.concatenate([trimesh.Trimesh(*pontoon, process=False),
                                  trimesh.Trimesh(*column, process=False)])
    p = str(tmp_path / "semi.stl")
    m.export(p)
    b = load(p)
    h = hydrostatics(b, draft=4.0)
    exact = (10 * 6 + 2 * (10 + 6) * 2 + (10 * 6 - 4)) + 4 * 2 * 2
    assert h.wetted_area == pytest.approx(exact, abs=1e-9)
    assert h.volume == pytest.approx(120 + 8, abs=1e-9)
    from trihydro import upright_table
    row, = upright_table(b, [4.0])
    assert row.wetted_area == pytest.approx(exact, abs=1e-9)


# -- CLI, notes ------------------------------------------------------------------------

def hollow_stl(tmp_path, inner_outward=True):
    from test_topology import hollow_box
    v, f = hollow_box(inner_outward=inner_outward)
    p = str(tmp_path / "hollow.stl")
    trimesh.Trimesh(v, f, process=False).export(p)
    return p


def test_cli_tank_shell_takes_an_inner_shell_out_as_a_tank(tmp_path, capsys):
    from trihydro.cli.main import main
    p = hollow_stl(tmp_path)
    assert main(["hydrostatics", p, "--draft", "2.9", "--format", "json"]) == 2
    err = capsys.readouterr().err
    assert err.count("trihydro: error:") == 1 and "shell 1 (12 m³" in err
    assert main(["hydrostatics", p, "--draft", "2.9", "--format", "json",
                 "--tank-shell", "inner=1"]) == 0
    import json
    row = json.loads(capsys.readouterr().out)["rows"][0]
    assert row["volume"] == pytest.approx(6 * 4 * 2.9, abs=1e-9)
    body = load(p, tanks=["inner=1"])
    assert [(c.name, c.role) for c in body.components] == [("hollow", "hull"), ("inner", "tank")]
    assert body.tanks[0].volume() == pytest.approx(12.0, abs=1e-12)


def test_a_wrong_tank_shell_is_blamed_before_the_shell_it_left_out(tmp_path, capsys):
    """With an inner shell to blame, a --tank-shell of no such shell or component (or
    the same shell twice) repeated "give it a role (--tank-shell NAME=1)": each names
    what is wrong, in a mesh file and in a JSON payload alike."""
    import json
    from trihydro.cli.main import main
    p = hollow_stl(tmp_path)
    js = tmp_path / "hollow.json"
    from test_topology import hollow_box
    v, f = hollow_box()
    js.write_text(json.dumps({"units": "m", "components": [
        {"name": "hull", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    for model, name in ((p, "hollow.stl"), (str(js), "hollow.json")):
        comp = "hollow" if name.endswith("stl") else "hull"
        for shells, msg in (
                (["WB=7"], '%s: component "%s": no shell 7 (the mesh has 2 shells, 0..1)'
                 % (name, comp)),
                (["WB=nohull:1"], "%s: --tank-shell names component 'nohull'; the file "
                 'holds "%s"' % (name, comp)),
                (["WB=1", "WB=1"], "--tank-shell WB=1: shell 1 is given twice (also as "
                 "--tank-shell WB=1); give each shell once"),
                (["A=%s:1" % comp, "B=%s:1" % comp], '--tank-shell B=%s:1: shell 1 of "%s" '
                 "is given twice (also as --tank-shell A=%s:1)" % (comp, comp, comp))):
            argv = ["hydrostatics", model, "--draft", "2.9"]
            for t in shells:
                argv += ["--tank-shell", t]
            assert main(argv) == 2, (model, shells)
            err = capsys.readouterr().err
            assert err.count("trihydro: error:") == 1 and "Give it a role" not in err, err
            assert msg in err, err
        assert main(["hydrostatics", model, "--draft", "2.9", "--tank-shell", "WB=1"]) == 0
        capsys.readouterr()


def test_a_hollow_stl_is_a_void(tmp_path):
    b = load(hollow_stl(tmp_path, inner_outward=False))
    assert b.volume() == pytest.approx(60.0, abs=1e-12)
    assert any("kept as a void" in n for n in b.notes)


def test_vertices_a_hair_apart_are_welded_with_a_note(tmp_path):
    v, f = shapes.box(2, 2, 2)
    soup = v[f].reshape(-1, 3)
    soup[0] += 1e-13                                 # one corner written a hair off
    p = str(tmp_path / "hair.stl")
    m = trimesh.Trimesh(soup, np.arange(len(soup)).reshape(-1, 3), process=False)
    m.export(p, file_type="stl_ascii")
    b = load(p)
    assert b.components[0].is_closed
    assert any("merged 1 vertices closer than" in n for n in b.notes)
    assert b.volume() == pytest.approx(8.0, abs=1e-9)


def test_a_block_coefficient_above_one_says_why(tmp_path):
    v, f = shapes.box(10, 4, 3, origin=(0, 0, -2.0))      # keel at z = -2
    p = str(tmp_path / "low.stl")
    trimesh.Trimesh(v, f, process=False).export(p)
    h = hydrostatics(load(p), draft=0.5)
    assert h.cb == pytest.approx(2.5 / 0.5, rel=1e-12)
    assert any("cb = 5 > 1 at draft 0.5 m" in n and "z = -2 m, below it" in n for n in h.notes)


def test_the_coefficients_take_t_from_a_keel_above_z0(tmp_path):
    """A model placed at z = 5 m: T is read from its keel, with a note, so the box's
    C_B, C_M (and the weather criterion's C_B) are 1, as its own per-hull record."""
    from conftest import run_cli as run
    v, f = shapes.box(10, 4, 3, origin=(0, 0, 5.0))
    p = str(tmp_path / "high.stl")
    trimesh.Trimesh(v, f, process=False).export(p)
    h = hydrostatics(load(p), draft=6.0)
    assert (h.cb, h.cm, h.cp) == pytest.approx((1.0, 1.0, 1.0), rel=1e-12)
    assert any("lowest point is at z = 5 m, above z = 0" in n and "T = draft - 5 m" in n
               for n in h.notes)
    t = upright_table(load(p), [5.5, 6.0, 7.0])
    assert [r.cb for r in t] == pytest.approx([1.0, 1.0, 1.0], rel=1e-12)
    r = run("hydrostatics", p, "--draft", "6", "--format", "json")
    assert r.returncode == 0 and "T = draft - 5 m" in r.stderr
    row = json.loads(r.stdout)["rows"][0]
    assert row["cb_criteria"] == pytest.approx(1.0, rel=1e-12)
    assert row["hulls"][0]["cb"] == pytest.approx(1.0, rel=1e-12)


def test_upside_down_coefficients_take_the_depth_of_the_deepest_wet_point():
    from trihydro import Body, Component
    body = Body([Component("box", "hull", *shapes.box(10, 4, 3))])
    h = hydrostatics(body, draft=2.0, heel=180.0)          # z 2..3 wet: 1 m deep
    assert h.volume == pytest.approx(40.0, rel=1e-12)
    assert (h.cb, h.cm) == pytest.approx((1.0, 1.0), rel=1e-12)
    assert not any("lowest point" in n for n in h.notes)


def test_round_off_above_one_at_a_vanishing_draft_is_no_note(tmp_path):
    from conftest import run_cli as run
    v, f = shapes.box(10, 4, 3)
    p = str(tmp_path / "box.stl")
    trimesh.Trimesh(v, f, process=False).export(p)
    h = hydrostatics(load(p), draft=1e-9)
    assert h.cb == pytest.approx(1.0, rel=1e-6)
    assert not any("> 1" in n for n in h.notes)
    r = run("hydrostatics", p, "--draft", "1e-9", "--format", "json")
    assert r.returncode == 0 and "> 1" not in r.stderr
    assert json.loads(r.stdout)["rows"][0]["coefficient_notes"] == []


# -- overlaps and non-manifold edges ---------------------------------------------------

def test_overlapping_components_are_a_note_above_water_and_an_error_below():
    from trihydro import Body, Component
    a = shapes.box(4, 2, 2)
    b = shapes.box(4, 1, 1, origin=(3, 0, 1.5))          # overlaps a over x 3..4, z 1.5..2
    body = Body([Component("a", "hull", *a), Component("b", "hull", *b)])
    assert any('components "a" and "b" overlap' in n for n in body.notes)
    h = hydrostatics(body, draft=1.0)                    # the overlap is dry
    assert h.volume == pytest.approx(8.0, abs=1e-12)
    with pytest.raises(TrihydroError, match=r'"a" and "b" overlap under the waterline'):
        hydrostatics(body, draft=1.8)
    from trihydro import upright_table
    with pytest.raises(TrihydroError, match=r"overlap under the waterline"):
        upright_table(body, [1.0, 1.8])


def test_touching_components_are_not_an_overlap():
    from trihydro import Body, Component
    body = Body([Component("a", "hull", *shapes.box(2, 2, 2)),
                 Component("b", "hull", *shapes.box(2, 2, 2, origin=(2, 0, 0)))])
    assert not any("overlap" in n for n in body.notes)
    assert hydrostatics(body, draft=1.5).volume == pytest.approx(12.0, abs=1e-12)
    # Stacked on the same footprint: their sides are coplanar and face the same way, but
    # meet only along an edge (no common area).
    body = Body([Component("a", "hull", *shapes.box(2, 2, 2)),
                 Component("b", "hull", *shapes.box(2, 2, 2, origin=(0, 0, 2)))])
    assert not any("overlap" in n for n in body.notes)
    assert hydrostatics(body, draft=3.0).volume == pytest.approx(12.0, abs=1e-12)


def test_a_hull_given_twice_is_an_overlap_at_any_draft():
    """Every vertex of each lies on the other: no containment test sees it, and the
    volume would come out doubled (2 x 8 m³ at 2 m). Their faces coincide facing the
    same way over the whole surface, 2 (4·2 + 4·2 + 2·2) = 40 m²."""
    from trihydro import Body, Component
    box = shapes.box(4, 2, 2)
    body = Body([Component("a", "hull", *box), Component("b", "hull", *box)])
    said = [n for n in body.notes if 'components "a" and "b" overlap' in n]
    assert len(said) == 1 and "coincide facing the same way over 40 m²" in said[0]
    for draft in (0.1, 1.0, 2.5):
        with pytest.raises(TrihydroError, match=r'components "a" and "b" overlap under the '
                           r"waterline \(their common faces have \d+ corners under it"):
            hydrostatics(body, draft=draft)


def test_hulls_that_share_a_bottom_and_sides_overlap():
    """b (x 3..7, z 0..1.5) overlaps a (x 0..4, z 0..2) over x 3..4 with every vertex of
    each on the other's surface or outside it: the common faces are b's bottom and sides
    over x 3..4, 1·2 + 2·(1·1.5) = 5 m²."""
    from trihydro import Body, Component
    body = Body([Component("a", "hull", *shapes.box(4, 2, 2)),
                 Component("b", "hull", *shapes.box(4, 2, 1.5, origin=(3, 0, 0)))])
    said = [n for n in body.notes if "coincide facing the same way" in n]
    assert len(said) == 1 and "over 5 m²" in said[0], body.notes
    with pytest.raises(TrihydroError, match=r'"a" and "b" overlap under the waterline'):
        hydrostatics(body, draft=1.0)


def test_a_non_manifold_edge_under_water_is_an_error_naming_where():
    from trihydro import Body, Component
    # A box with a one-sided plate hanging from its bottom edge y = -1: three faces use it.
    v, f = shapes.box(2, 2, 2)
    plate = np.array([[0, -1, 0], [2, -1, 0], [2, -1, -1], [0, -1, -1.0]])
    pv, pf = np.concatenate([v, plate]), np.concatenate([f, [[8, 9, 10], [8, 10, 11]]])
    c = Component("finned", "hull", pv, pf)
    assert any("1 of them not just closed shells" in n for n in c.notes)
    with pytest.raises(TrihydroError, match=r'non-manifold edges .* under the waterline in '
                       r'component\(s\) "finned", for example at \(1, -1, 0\)'):
        hydrostatics(Body([c]), draft=1.0)


def test_closed_shells_meeting_along_an_edge_are_fine_under_water():
    from trihydro import Body, Component
    v1, f1 = shapes.box(2, 2, 2)
    v2, f2 = shapes.box(2, 2, 2, origin=(2, 2, 0))       # shares the edge x = 2, y = 1
    c = Component("pair", "hull", np.concatenate([v1, v2]),
                  np.concatenate([f1, f2 + len(v1)]))
    assert any("closed shells meeting along edges" in n for n in c.notes)
    assert hydrostatics(Body([c]), draft=1.0).volume == pytest.approx(8.0, abs=1e-12)


@pytest.mark.parametrize("ext", ["stl", "obj", "json"])
def test_mirror_is_refused_for_a_model_that_is_not_a_3dm(tmp_path, ext):
    """--mirror was accepted and ignored for meshes and payloads (a half hull then failed
    on its open edges): only the .3dm reader mirrors (findingsC F31)."""
    from conftest import run_cli
    v, f = shapes.box(10.0, 4.0, 3.0)
    p = tmp_path / ("box." + ext)
    if ext == "json":
        p.write_text(json.dumps({"units": "m", "components": [
            {"name": "hull", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    else:
        trimesh.Trimesh(v, f, process=False).export(str(p))
    r = run_cli("hydrostatics", p, "--draft", 1, "--mirror")
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip() == ("trihydro: error: %s: --mirror mirrors the half hulls of a "
                                ".3dm model only; mirror this %s in the CAD program (or give "
                                "the whole hull)" % (p, ext.upper()))
    assert run_cli("hydrostatics", p, "--draft", 1, "--no-mirror").returncode == 0


def _read_text(tmp_path, text, name="t.stl"):
    p = tmp_path / name
    p.write_bytes(text)
    return read_stl(str(p))


@pytest.mark.parametrize("change,message", [
    # Four numbers: the careful path took the first three (9, 1, 2) in silence.
    ((b"vertex 0.5 0.25 0.125", b"vertex 9 1 2 3"),
     "line 4: a vertex line must hold the keyword and three numbers, on one line"),
    # Two numbers and the third on the next line: numbers ran across lines.
    ((b"vertex 0.5 0.25 0.125", b"vertex 9 1\n2"),
     "line 4: a vertex line must hold the keyword and three numbers, on one line"),
    # A normal of two numbers once lent the vertex line's fourth to the normal.
    ((b"facet normal", b"facet normal 0 0\n  dummy"), None),
    ((b"vertex 0.5 0.25 0.125", b"vertex 1_0 0 0"), "line 4: '1_0' is not a number"),
    ((b"vertex 0.5 0.25 0.125", b"vertex 0x10 0 0"), "line 4: '0x10' is not a number"),
    ((b"vertex 0.5 0.25 0.125", b"vertex 1e 0 0"), "line 4: '1e' is not a number"),
])
def test_ascii_stl_vertex_lines_are_the_keyword_and_three_numbers(tmp_path, change, message):
    v, f = shapes.box(2, 2, 2)
    text = trimesh.Trimesh(v, f, process=False).export(file_type="stl_ascii").encode()
    lines = text.split(b"\n")
    k = next(i for i, ln in enumerate(lines) if ln.strip().startswith(b"vertex"))
    lines[k] = b"vertex 0.5 0.25 0.125"
    assert k == 3
    text = b"\n".join(lines)
    old, new = change
    if message is None:
        # The normal's two numbers with a fourth vertex number: refused, not shifted.
        text = text.replace(b"vertex 0.5 0.25 0.125", b"vertex 9 1 2 3", 1)
        message = "a vertex line must hold the keyword and three numbers"
        old, new = b"dummy", b""
    text = text.replace(old, new, 1)
    with pytest.raises(TrihydroError) as e:
        _read_text(tmp_path, text)
    assert message in str(e.value)


def test_ascii_stl_bad_number_is_named_on_its_own_line(tmp_path):
    # The line was found by searching for the token's text: '-' after a '-1', and an 'e'
    # in "facet", named earlier lines.
    text = (b"solid s\nfacet normal 0 0 1\nouter loop\nvertex -1 0 0\nvertex 0 - 0\n"
            b"vertex 0 1 0\nendloop\nendfacet\nendsolid s\n")
    with pytest.raises(TrihydroError, match=r"line 5: '-' is not a number"):
        _read_text(tmp_path, text)
    with pytest.raises(TrihydroError, match=r"line 6: 'e' is not a number"):
        _read_text(tmp_path, text.replace(b"vertex 0 - 0", b"vertex 0 0 0")
                   .replace(b"vertex 0 1 0", b"vertex 0 e 0"))


def test_ascii_stl_facets_on_one_line_are_still_read(tmp_path):
    text = _ascii_text("%.6g")
    one = text.replace(b"\n  outer loop\n   vertex", b" outer loop vertex") \
        .replace(b"\n   vertex", b" vertex").replace(b"\n  endloop\n endfacet", b" endloop endfacet")
    assert one.count(b"\n") < text.count(b"\n") // 3
    (_, va, fa), = _read_text(tmp_path, text, "a.stl")
    (_, vb, fb), = _read_text(tmp_path, one, "b.stl")
    assert np.array_equal(va, vb) and np.array_equal(fa, fb)
