"""The wheel, installed into a fresh Python 3.9 with only its core dependencies.

That is what Rhino 8's Python gets (plugin/README.md): the sdist and the wheel are built
from a copy of this tree (``python -m build``, no build isolation: the tools are in the
test extra), ``twine check`` reads them, and a new 3.9 virtual environment installs the
wheel from PyPI's numpy (and tomli) alone. uv (in the test extra) makes and fills that
venv: it reads the same wheel metadata as pip, in a second instead of ten. There, the
``trihydro`` console script computes the hydrostatics and the GZ curve of a box given as
a JSON payload, against the closed forms. Skips only where no Python 3.9 exists (``make
test`` passes the one it finds in ``PY39``).
"""
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import zipfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CANDIDATES = ["python3.9"] + sorted(glob.glob(os.path.expanduser(
    "~/.pyenv/versions/3.9*/bin/python3.9"))) + ["/usr/bin/python3.9"]


def find_python39():
    for p in ([os.environ["PY39"]] if os.environ.get("PY39") else []) + CANDIDATES:
        try:
            r = subprocess.run([p, "-c", "import sys; assert sys.version_info[:2] == (3, 9)"],
                               capture_output=True, timeout=60)
        except (OSError, subprocess.TimeoutExpired):
            continue
        if r.returncode == 0:
            return p
    return None


def uv():
    """The uv executable of the test extra (a hard dependency: no skip)."""
    from uv import find_uv_bin
    return find_uv_bin()


def installed(py):
    """Lower-case names of the distributions installed in the Python ``py``."""
    out = run([py, "-c", "import importlib.metadata as m; "
               "print('\\n'.join(d.metadata['Name'] for d in m.distributions()))"])
    return {ln.strip().lower() for ln in out.split()}


def run(argv, **kw):
    r = subprocess.run(argv, capture_output=True, text=True, **kw)
    assert r.returncode == 0, "%s\n%s\n%s" % (" ".join(map(str, argv)), r.stdout, r.stderr)
    return r.stdout


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    """(sdist, wheel) built from a clean copy of the tree."""
    src = tmp_path_factory.mktemp("src") / "trihydro"
    shutil.copytree(ROOT, str(src), ignore=shutil.ignore_patterns(
        ".git", ".venv*", "build", "dist", "*.egg-info", "__pycache__", ".pytest_cache",
        "out", "node_modules"))
    out = tmp_path_factory.mktemp("dist")
    run([sys.executable, "-m", "build", "--no-isolation", "--outdir", str(out), str(src)])
    sdist = glob.glob(str(out / "trihydro-*.tar.gz"))
    wheel = glob.glob(str(out / "trihydro-*-py3-none-any.whl"))
    assert len(sdist) == 1 and len(wheel) == 1, os.listdir(str(out))
    return sdist[0], wheel[0]


@pytest.mark.slow
def test_the_wheel_and_sdist_pass_twine_and_hold_the_package(dist):
    from trihydro import __version__
    sdist, wheel = dist
    run([sys.executable, "-m", "twine", "check", "--strict", sdist, wheel])
    assert os.path.basename(wheel) == "trihydro-%s-py3-none-any.whl" % __version__
    names = zipfile.ZipFile(wheel).namelist()
    assert "trihydro/__init__.py" in names and "trihydro/_version.py" in names
    assert "trihydro/data/is2008.toml" in names
    assert not [n for n in names if n.startswith(("tests/", "plugin/", "samples/"))]
    meta = zipfile.ZipFile(wheel).read("trihydro-%s.dist-info/METADATA" % __version__)
    meta = meta.decode("utf-8")
    requires = [ln.split(":", 1)[1].strip() for ln in meta.splitlines()
                if ln.startswith("Requires-Dist:")]
    core = [r for r in requires if "extra ==" not in r]
    assert sorted(r.split(">")[0].split(";")[0] for r in core) == ["numpy", "tomli"]
    extras = {ln.split(":", 1)[1].strip() for ln in meta.splitlines()
              if ln.startswith("Provides-Extra:")}
    assert {"mesh", "3dm", "plot", "cli", "all", "test"} <= extras


#: The box of the payload: 40 x 10 x 6 m, floating at 3 m.
L, B, D, T = 40.0, 10.0, 6.0, 3.0
KG = 4.0

SCRIPT = r"""
import json, sys
assert sys.version_info[:2] == (3, 9), sys.version
import trihydro
assert sorted(m for m in sys.modules if m.startswith("numpy")) == []
from trihydro.geometry import shapes
v, f = shapes.box(%(L)r, %(B)r, %(D)r, n=(4, 2, 2))
body = trihydro.Body([trihydro.Component("box", "hull", v, f)])
with open(sys.argv[1], "w") as fh:
    json.dump(body.to_payload(), fh)
with open(sys.argv[2], "w") as fh:          # the same box as an ASCII STL
    fh.write("solid box\n")
    for t in v[f]:
        fh.write(" facet normal 0 0 0\n  outer loop\n")
        fh.writelines("   vertex %%r %%r %%r\n" %% tuple(map(float, p)) for p in t)
        fh.write("  endloop\n endfacet\n")
    fh.write("endsolid box\n")
print(json.dumps({"version": trihydro.__version__, "file": trihydro.__file__}))
"""


@pytest.fixture(scope="module")
def venv39(dist, tmp_path_factory):
    """A fresh Python 3.9 venv holding the wheel and its core dependencies only."""
    py39 = find_python39()
    if py39 is None:
        pytest.skip("no Python 3.9 on this machine")
    venv = tmp_path_factory.mktemp("py39") / "venv39"
    run([uv(), "venv", "-q", "--python", py39, str(venv)])
    py = str(venv / "bin" / "python")
    # Only the wheel and what it requires: numpy, tomli (3.9 has no tomllib).
    run([uv(), "pip", "install", "-q", "--python", py, dist[1]])
    return venv


@pytest.mark.slow
def test_the_wheel_runs_hydrostatics_and_gz_on_python39(venv39, tmp_path):
    venv = venv39
    py = str(venv / "bin" / "python")
    have = installed(py)
    assert {"trihydro", "numpy", "tomli"} <= have
    assert not have & {"scipy", "trimesh", "rhino3dm", "matplotlib", "tqdm", "shapely"}

    payload = tmp_path / "box.json"
    stl = tmp_path / "box.stl"
    info = json.loads(run([py, "-c", SCRIPT % dict(L=L, B=B, D=D), str(payload), str(stl)],
                          cwd=str(tmp_path)))
    from trihydro import __version__
    assert info["version"] == __version__
    assert info["file"].startswith(str(venv))             # the wheel, not this tree

    exe = str(venv / "bin" / "trihydro")
    rows = json.loads(run([exe, "hydrostatics", str(payload), "--drafts", "1:3:1",
                           "--format", "json"], cwd=str(tmp_path)))["rows"]
    for r, t in zip(rows, (1.0, 2.0, 3.0)):
        assert r["volume"] == pytest.approx(L * B * t, rel=1e-12)
        assert r["vcb"] == pytest.approx(t / 2, rel=1e-12)
        assert r["bmt"] == pytest.approx(B ** 2 / (12 * t), rel=1e-12)
        assert r["waterplane_area"] == pytest.approx(L * B, rel=1e-12)
    # The ASCII STL reader (numpy alone) gives the payload's numbers.
    assert json.loads(run([exe, "hydrostatics", str(stl), "--drafts", "1:3:1", "--format",
                           "json"], cwd=str(tmp_path)))["rows"] == rows

    # GZ of a wall-sided box (exact until the deck edge immerses at atan((D-T)/(B/2)) =
    # 31.0 deg): GZ = sin(phi) (GM + BM tan^2(phi) / 2).
    mass = 1.025 * L * B * T
    heels = (0.0, 10.0, 20.0, 30.0)
    gz = json.loads(run([exe, "gz", str(payload), "--mass", repr(mass),
                         "--cog", "%r,0,%r" % (L / 2, KG), "--heel", "0,10,20,30",
                         "--format", "json"], cwd=str(tmp_path)))
    rows = gz["points"]
    bm = B ** 2 / (12 * T)
    gm = T / 2 + bm - KG
    for r, phi in zip(rows, heels):
        p = math.radians(phi)
        assert r["heel"] == pytest.approx(phi)
        assert r["gz"] == pytest.approx(math.sin(p) * (gm + bm * math.tan(p) ** 2 / 2),
                                        abs=1e-9)


@pytest.mark.slow
def test_the_plugin_commands_run_on_python39_with_the_wheel(venv39, tmp_path):
    """Rhino 8 runs CPython 3.9: the plugin's commands run there on the installed wheel.

    The fake RhinoCommon of tests/stubs stands on rhino3dm, installed beside the venv
    (``--target``), so that the venv itself keeps the core install only.
    """
    from stubs.docs3dm import box_model
    model = box_model(str(tmp_path / "m.3dm"))
    r3dm = tmp_path / "rhinocommon-standin"
    py = str(venv39 / "bin" / "python")
    run([uv(), "pip", "install", "-q", "--python", py, "--target", str(r3dm),
         "rhino3dm>=8.35"])
    script = tmp_path / "run39.py"
    script.write_text(r"""
import sys
assert sys.version_info[:2] == (3, 9), sys.version
sys.path.insert(0, %(tests)r)
from stubs import rhino_host
with rhino_host() as Rhino:
    import scriptcontext
    scriptcontext.doc = Rhino.RhinoDoc.from_3dm(%(model)r)
    import Rhino.Input as inp, Rhino.Input.Custom as custom
    custom.PICKS[:] = [[], []]
    # GZ: Enter for the loading file, the mass and the centre (the light ship), heels,
    # and a weather file with its own area and lever (no shapely in this venv).
    inp.ANSWERS[:] = ["1,2", None, None, None, "0:60:5", %(weather)r]
    from trihydro_rhino import commands
    import trihydro
    print(trihydro.__file__)
    print(commands.hydrostatics(), commands.gz())
    print(Rhino.RhinoApp.lines[-1])
""" % {"tests": os.path.join(ROOT, "tests"), "model": model,
       "weather": str(tmp_path / "w.toml")})
    (tmp_path / "w.toml").write_text("[wind]\narea = 120.0\nlever = 4.0\n")
    # The engine comes from the venv (the wheel); the plugin's library from plugin/.
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(r3dm), os.path.join(ROOT, "plugin")]),
               TRIHYDRO_RHINO_SETTINGS=str(tmp_path / "rhino.json"))
    out = run([py, str(script)], env=env, cwd=str(tmp_path)).split("\n")
    assert out[-4].startswith(str(venv39))
    assert out[-3].split() == ["Success", "Success"]
    # Every criterion evaluated, the weather one from the file's area and lever.
    assert out[-2].startswith("TriHydroGZ: GZmax") and "not all" not in out[-2], out[-2]
