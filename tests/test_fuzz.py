"""Generated cases over every loader and every CLI option family (hypothesis).

The contract, for every case: ``main()`` returns 0 with plausible results (0 <= V <= the
enclosed volume, B inside the bounding box, displacement = rho V, the same numbers under
a rigid motion and any face order), or returns 2 with exactly one ``trihydro: error:``
line and no traceback. Anything else (an exception out of ``main``, a traceback on
standard error, two error lines, another status) fails.

Kept small (a few dozen examples per family, a 10 x 4 x 2 m box) so that the file runs in
seconds; ``deadline=None`` because the machine is shared.
"""
import json
import math
import os
import struct

import numpy as np
import pytest

from hypothesis import HealthCheck, Phase, given, settings, strategies as st

from trihydro.cli.main import main
from trihydro.geometry import shapes

L, B, D = 10.0, 4.0, 2.0
# No shrinking: a failure is reported as generated (shrinking a CLI case can take minutes).
# TRIHYDRO_FUZZ=N multiplies the examples for a deeper run by hand.
SCALE = max(1, int(os.environ.get("TRIHYDRO_FUZZ", "1")))
FAST = settings(max_examples=25 * SCALE, deadline=None, derandomize=SCALE == 1, database=None,
                phases=(Phase.explicit, Phase.generate),
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


def run(capsys, argv):
    """main(argv) under the contract: returns (status, stdout); fails otherwise."""
    status = main([str(a) for a in argv])
    out = capsys.readouterr()
    assert "Traceback" not in out.err, out.err
    errors = [ln for ln in out.err.splitlines() if ln.startswith("trihydro: error:")]
    if status == 2:
        assert len(errors) == 1, out.err
    else:
        assert status == 0 and not errors, (status, out.err)
    return status, out.out


# ---------------------------------------------------------------------------------------
# Writers of every loader's format

def _rotation_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def write_model(path, fmt, v, f):
    """Write a triangle mesh as ``fmt``; returns the path."""
    path = str(path)
    if fmt == "json":
        with open(path, "w") as fh:
            json.dump({"units": "m", "components": [
                {"name": "hull", "role": "hull", "vertices": v.tolist(),
                 "faces": f.tolist()}]}, fh)
    elif fmt == "3dm":
        import rhino3dm as r3
        m = r3.File3dm()
        m.Settings.ModelUnitSystem = r3.UnitSystem.Meters
        mesh = r3.Mesh()
        for p in v:
            mesh.Vertices.Add(float(p[0]), float(p[1]), float(p[2]))
        for t in f:
            mesh.Faces.AddFace(int(t[0]), int(t[1]), int(t[2]))
        a = r3.ObjectAttributes()
        a.SetUserString("trihydro.role", "hull")
        m.Objects.AddMesh(mesh, a)
        assert m.Write(path, 8)
    elif fmt == "stl-binary":
        with np.errstate(over="ignore"):                  # 1e300 becomes inf, as in a file
            tris = v[f].astype("<f4")
        with open(path, "wb") as fh:
            fh.write(b"\0" * 80 + struct.pack("<I", len(f)))
            for t in tris:
                fh.write(b"\0" * 12 + t.tobytes() + b"\0\0")
    elif fmt == "stl-ascii":
        with open(path, "w") as fh:
            fh.write("solid hull\n")
            for t in v[f]:
                fh.write(" facet normal 0 0 0\n  outer loop\n")
                for p in t:
                    fh.write("   vertex %.17g %.17g %.17g\n" % tuple(p))
                fh.write("  endloop\n endfacet\n")
            fh.write("endsolid hull\n")
    elif fmt == "obj":
        with open(path, "w") as fh:
            fh.writelines("v %.17g %.17g %.17g\n" % tuple(p) for p in v)
            fh.writelines("f %d %d %d\n" % tuple(t + 1) for t in f)
    elif fmt == "off":
        with open(path, "w") as fh:
            fh.write("OFF\n%d %d 0\n" % (len(v), len(f)))
            fh.writelines("%.17g %.17g %.17g\n" % tuple(p) for p in v)
            fh.writelines("3 %d %d %d\n" % tuple(t) for t in f)
    elif fmt == "ply":
        with open(path, "w") as fh:
            fh.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\n"
                     "property double y\nproperty double z\nelement face %d\n"
                     "property list uchar int vertex_indices\nend_header\n" % (len(v), len(f)))
            fh.writelines("%.17g %.17g %.17g\n" % tuple(p) for p in v)
            fh.writelines("3 %d %d %d\n" % tuple(t) for t in f)
    return path


EXT = {"json": ".json", "3dm": ".3dm", "stl-binary": ".stl", "stl-ascii": ".stl",
       "obj": ".obj", "off": ".off", "ply": ".ply"}
FORMATS = sorted(EXT)


def _hydro(capsys, path, draft, rho=1.025):
    status, out = run(capsys, ["hydrostatics", path, "--draft", draft, "--rho", rho,
                               "--format", "json"])
    return status, (json.loads(out)["rows"][0] if status == 0 else None)


def _plausible(row, draft, rho, lo, hi):
    """0 <= V <= enclosed volume, B in the box, displacement = rho V; exact for the box."""
    V = row["volume"]
    assert 0.0 <= V <= L * B * D * (1 + 1e-9)
    assert row["displacement"] == pytest.approx(rho * V, rel=1e-12)
    assert V == pytest.approx(L * B * min(max(draft, 0.0), D), rel=1e-9, abs=1e-9)
    for k, axis in (("lcb", 0), ("tcb", 1), ("vcb", 2)):
        assert lo[axis] - 1e-9 <= row[k] <= hi[axis] + 1e-9


@settings(FAST, max_examples=15 * SCALE)
@given(fmt=st.sampled_from(FORMATS), draft=st.floats(0.05, 1.95),
       angle=st.floats(-math.pi, math.pi), shift=st.tuples(st.floats(-50, 50),
                                                          st.floats(-50, 50)),
       seed=st.integers(0, 2 ** 31 - 1))
def test_every_loader_rigid_motion_and_face_order(tmp_path, capsys, fmt, draft, angle,
                                                  shift, seed):
    """A box in any loader's format, turned about z, moved in x and y, faces shuffled:
    the same exact volume, and B inside the moved box."""
    v, f = shapes.box(L, B, D, n=(2, 1, 1))
    v = v - [L / 2, 0.0, 0.0]
    v = v @ _rotation_z(angle).T + [shift[0], shift[1], 0.0]
    rng = np.random.default_rng(seed)
    f = f[rng.permutation(len(f))]
    f = np.roll(f, rng.integers(0, 3), axis=1)          # same winding, other start vertex
    path = write_model(tmp_path / ("m" + EXT[fmt]), fmt, v, f)
    status, row = _hydro(capsys, path, draft)
    assert status == 0
    lo, hi = v.min(axis=0), v.max(axis=0)
    if fmt in ("stl-binary", "3dm"):          # float32 coordinates (rhino3dm meshes too)
        lo, hi = lo - 1e-5 * (1 + np.abs(lo)), hi + 1e-5 * (1 + np.abs(hi))
        assert row["volume"] == pytest.approx(L * B * draft, rel=1e-5)
    else:
        _plausible(row, draft, 1.025, lo, hi)


CORRUPTIONS = ("truncate", "flip", "nan", "index", "empty", "garbage", "huge")


@FAST
@given(fmt=st.sampled_from(FORMATS), how=st.sampled_from(CORRUPTIONS),
       where=st.floats(0.0, 1.0), byte=st.integers(0, 255))
def test_every_loader_corrupted(tmp_path, capsys, fmt, how, where, byte):
    """A damaged file of every format: a plausible result or one clean error."""
    v, f = shapes.box(L, B, D)
    if how == "nan":
        v = v.copy()
        v[int(where * (len(v) - 1))] = [float("nan"), 0.0, 0.0]
    elif how == "huge":
        v = v.copy()
        v[int(where * (len(v) - 1))] = [1e300, 0.0, 0.0]
    elif how == "index":
        f = f.copy()
        f[int(where * (len(f) - 1)), 1] = len(v) + 7
    path = tmp_path / ("m" + EXT[fmt])
    if how in ("nan", "huge", "index") and fmt in ("3dm", "stl-binary", "stl-ascii"):
        # rhino3dm refuses bad indices itself, and STL stores triangles, not indices.
        if how == "index" or fmt == "3dm":
            return
    if how == "empty":
        path.write_bytes(b"")
    elif how == "garbage":
        path.write_bytes(bytes((byte + 37 * i) % 256 for i in range(int(where * 4000) + 1)))
    else:
        write_model(path, fmt, v, f)
        data = bytearray(path.read_bytes())
        if how == "truncate":
            data = data[:int(where * len(data))]
        elif how == "flip" and data:
            data[int(where * (len(data) - 1))] = byte
        path.write_bytes(bytes(data))
    status, row = _hydro(capsys, str(path), 1.0)
    if status == 0:
        assert row["volume"] >= 0.0
        assert row["displacement"] == pytest.approx(1.025 * row["volume"], rel=1e-12)
    if how in ("nan", "huge", "index", "empty"):
        assert status == 2


# ---------------------------------------------------------------------------------------
# The JSON payload's values

# Text of any characters but surrogates, as st.text()'s default alphabet (the UTF-8 codec)
# gives, without that codec's one-off scan of all of Unicode (1.7 s of CPU).
JUNK = st.one_of(st.none(), st.booleans(),
                 st.text(st.characters(exclude_categories=("Cs",)), max_size=6),
                 st.integers(-2 ** 70, 2 ** 70), st.floats(allow_nan=True, allow_infinity=True),
                 st.lists(st.integers(-3, 3), max_size=4), st.just({}))


@settings(FAST, max_examples=15 * SCALE)
@given(key=st.sampled_from(["density", "permeability", "role", "name", "units",
                            "face", "vertex", "faces", "vertices"]),
       junk=JUNK, i=st.integers(0, 11), j=st.integers(0, 2))
def test_payload_values(tmp_path, capsys, key, junk, i, j):
    v, f = shapes.box(L, B, D)
    hull = {"name": "hull", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}
    tv, tf = shapes.box(2.0, 2.0, 1.0, origin=(4.0, 0.0, 0.5))
    tank = {"name": "WB", "role": "tank", "vertices": tv.tolist(), "faces": tf.tolist(),
            "density": 1.025, "permeability": 0.98}
    payload = {"units": "m", "components": [hull, tank]}
    if key == "units":
        payload["units"] = junk
    elif key in ("density", "permeability", "role", "name"):
        tank[key] = junk
    elif key == "face":
        tank["faces"][i][j] = junk
    elif key == "vertex":
        tank["vertices"][i % 8][j] = junk
    else:
        tank[key] = junk
    path = tmp_path / "p.json"
    path.write_text(json.dumps(payload, allow_nan=True))
    status, row = _hydro(capsys, str(path), 1.0)
    if status == 0:
        _plausible(row, 1.0, 1.025, v.min(axis=0), v.max(axis=0))


@FAST
@given(depth=st.integers(1, 200000), kind=st.sampled_from("[{"))
def test_nested_json(tmp_path, capsys, depth, kind):
    close = {"[": "]", "{": "}"}[kind]
    body = (kind + '"a":') * depth if kind == "{" else kind * depth
    path = tmp_path / "n.json"
    path.write_text(body + "1" + close * depth)
    assert run(capsys, ["hydrostatics", str(path), "--draft", "1"])[0] == 2


# ---------------------------------------------------------------------------------------
# CLI option families

@pytest.fixture(scope="module")
def models(tmp_path_factory):
    d = tmp_path_factory.mktemp("fz")
    v, f = shapes.box(L, B, D)
    tv, tf = shapes.box(2.0, 2.0, 1.0, origin=(4.0, 0.0, 0.5))
    tanked = d / "tanked.json"
    tanked.write_text(json.dumps({"units": "m", "components": [
        {"name": "hull", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()},
        {"name": "WB", "role": "tank", "vertices": tv.tolist(), "faces": tf.tolist(),
         "density": 1.025}]}))
    loading = d / "half.toml"
    loading.write_text('[lightship]\nmass = 20\ncog = [5, 0, 1]\n\n[tanks.WB]\nfill = 0.5\n')
    return {"box": write_model(d / "box.obj", "obj", v, f), "tanked": str(tanked),
            "loading": str(loading), "dir": str(d)}


NUMBER = st.one_of(
    st.floats(-200, 200).map(lambda x: "%.6g" % x),
    st.sampled_from(["0", "-0", "1e20", "-1e20", "1e400", "inf", "-inf", "nan", "", " ",
                     "abc", "1,2", "0x10", "1e-320", "180", "-180", "181", "90.0001"]))
RANGE = st.one_of(
    NUMBER,
    st.tuples(NUMBER, NUMBER, NUMBER).map(":".join),
    st.tuples(st.floats(-10, 10), st.floats(-10, 10),
              st.sampled_from([1e-9, 1e-3, 0.5, 1.0, -0.5, 0.0])).map(
        lambda t: "%g:%g:%g" % t),
    st.lists(NUMBER, min_size=1, max_size=4).map(",".join))
VECTOR = st.one_of(st.lists(NUMBER, min_size=1, max_size=4).map(",".join),
                   st.tuples(st.floats(-20, 20), st.floats(-5, 5), st.floats(-5, 5)).map(
                       lambda t: "%g,%g,%g" % t))


def _opt(name, value):
    """``--name=value`` (so that values starting with '-' stay values)."""
    return ["%s=%s" % (name, value)]


@FAST
@given(opts=st.lists(st.tuples(st.sampled_from(["--draft", "--drafts", "--heel", "--trim",
                                                "--rho", "--x-ref", "--waterplane",
                                                "--max-points"]), RANGE),
                     min_size=1, max_size=3, unique_by=lambda t: t[0]))
def test_hydrostatics_options(models, capsys, opts):
    argv = ["hydrostatics", models["box"]]
    for k, v in opts:
        argv += _opt(k, v)
    status, out = run(capsys, argv + ["--format", "json", "--max-points=200"
                                      if "--max-points" not in dict(opts) else "--quiet"])
    if status == 0 and out.startswith("{"):
        for r in json.loads(out)["rows"]:
            assert 0.0 <= r["volume"] <= L * B * D * (1 + 1e-9)


@FAST
@given(cmd=st.sampled_from(["equilibrium", "gz", "kn", "criteria"]),
       mass=st.one_of(st.floats(5.0, 70.0).map(lambda x: "%g" % x), NUMBER),
       cog=st.one_of(st.tuples(st.floats(2, 8), st.floats(-1, 1), st.floats(0, 3)).map(
           lambda t: "%g,%g,%g" % t), VECTOR),
       heel=st.one_of(st.sampled_from(["0,10,30", "-20:20:10", "0:180:45"]), RANGE),
       extra=st.lists(st.tuples(st.sampled_from(["--heel0", "--trim0", "--fixed-trim",
                                                 "--lcg", "--downflooding", "--masses",
                                                 "--x-ref", "--rho"]), RANGE),
                      max_size=2, unique_by=lambda t: t[0]),
       outside=st.booleans())
def test_stability_options(models, capsys, cmd, mass, cog, heel, extra, outside):
    argv = [cmd, models["box"], "--max-points=40"] + _opt("--mass", mass)
    if cmd != "kn":
        argv += _opt("--cog", cog)
    if cmd in ("gz", "criteria", "kn"):
        argv += _opt("--heel", heel)
    for k, v in extra:
        if k in ("--heel0", "--trim0") and cmd != "equilibrium":
            continue
        if k in ("--lcg", "--masses") and cmd != "kn":
            continue
        if k in ("--fixed-trim", "--downflooding") and cmd not in ("gz", "criteria"):
            continue
        argv += _opt(k, v)
    if outside:
        argv.append("--allow-outside-cog")
    status, _ = run(capsys, argv)
    OUTCOMES.append(status)


OUTCOMES = []


def test_stability_fuzz_reached_results():
    """The generated stability cases are not all errors (runs after the family above)."""
    if OUTCOMES:
        assert 0 in OUTCOMES and 2 in OUTCOMES


@FAST
@given(cmd=st.sampled_from(["tank", "loading", "ballast-sweep"]),
       opts=st.lists(st.tuples(st.sampled_from(["--soundings", "--step", "--heel", "--trim",
                                                "--density", "--permeability", "--pipe",
                                                "--fluid", "--fills", "--nominally-full",
                                                "--fsm-trim", "--rho"]),
                               st.one_of(RANGE, st.sampled_from(["sea water", "mud"]))),
                     max_size=3, unique_by=lambda t: t[0]))
def test_tank_and_loading_options(models, capsys, cmd, opts):
    allowed = {"tank": {"--soundings", "--step", "--heel", "--trim", "--density",
                        "--permeability", "--pipe", "--fluid"},
               "loading": {"--nominally-full", "--fsm-trim", "--rho"},
               "ballast-sweep": {"--fills", "--nominally-full", "--fsm-trim", "--rho"}}[cmd]
    argv = [cmd, models["tanked"], "--max-points=60"]
    if cmd != "tank":
        argv += ["--loading", models["loading"]]
    if cmd == "ballast-sweep":
        argv += ["--tank", "WB"]
    for k, v in opts:
        if k in allowed:
            argv += _opt(k, v)
    run(capsys, argv)


@settings(FAST, max_examples=6 * SCALE)
@given(opt=st.sampled_from(["-o", "--plot"]),
       target=st.sampled_from(["file", "missing-folder", "folder", "model", "dash", "proc",
                               "link", "fifo-less"]),
       ext=st.sampled_from([".txt", ".png", ".svg", ".xyz", "", ".json"]),
       fmt=st.sampled_from(["table", "csv", "json"]))
def test_output_options(models, tmp_path, capsys, opt, target, ext, fmt):
    path = {"file": str(tmp_path / ("out" + ext)),
            "missing-folder": str(tmp_path / "no" / ("out" + ext)),
            "folder": str(tmp_path), "model": models["box"], "dash": "-",
            "proc": "/proc/trihydro-fuzz" + ext,
            "link": str(tmp_path / ("link" + ext)),
            "fifo-less": str(tmp_path / ("x" + ext))}[target]
    if target == "link":
        real = tmp_path / "real.txt"
        real.write_text("old")
        os.symlink(str(real), path)
    before = open(models["box"], "rb").read()
    status, _ = run(capsys, ["hydrostatics", models["box"], "--drafts", "0.5:1.5:0.5",
                             "--format", fmt, opt, path])
    assert open(models["box"], "rb").read() == before            # never the input
    if target in ("missing-folder", "folder", "model", "proc"):
        assert status == 2
    if status == 0 and target == "link":
        assert os.path.islink(path)
    leftovers = [n for n in os.listdir(tmp_path) if n.endswith(".tmp")]
    assert leftovers == []
