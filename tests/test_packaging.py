"""Packaging: a light ``import trihydro``, optional extras that fail in one line, one version.

The import checks run in a fresh interpreter (this one has long imported numpy).
"""
import configparser
import json
import os
import re
import subprocess
import sys

import pytest

import trihydro
from trihydro import errors
from trihydro.cli.main import main
from trihydro.geometry import shapes

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENGINE = os.path.join(ROOT, "engine")

#: Never imported by ``import trihydro`` or by the kernel's own work.
HEAVY = ("numpy", "scipy", "trimesh", "matplotlib", "rhino3dm", "tqdm", "shapely", "jinja2",
         "openpyxl", "weasyprint", "pandas", "pyarrow", "dask", "distributed")

#: The modules the Rhino plugin uses in a Python that may have no numpy.
PLUGIN_MODULES = ("trihydro.errors", "trihydro.rhino.draw", "trihydro.rhino.convert",
                  "trihydro.service.protocol", "trihydro.service.transport")

BLOCKER = r"""
import sys
class _Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in %r:
            raise ModuleNotFoundError("%%s is blocked in this test" %% name, name=name)
sys.meta_path.insert(0, _Block())
"""


def python(code, block=()):
    """Run ``code`` in a fresh interpreter (``block``: top-level packages that fail to
    import); the last line of its standard output, parsed as JSON."""
    src = (BLOCKER % (tuple(block),) if block else "") + code
    env = dict(os.environ, PYTHONPATH=ENGINE)
    r = subprocess.run([sys.executable, "-c", src], capture_output=True, text=True, env=env,
                       cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


LOADED = "import json, sys; print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] in %r)))" % (HEAVY,)


def test_import_trihydro_imports_nothing_heavy():
    assert python("import trihydro\n" + LOADED) == []
    # Not even its own subpackages: the API is resolved on first use.
    mods = python("import json, sys, trihydro; print(json.dumps(sorted(m for m in sys.modules "
                  "if m.startswith('trihydro'))))")
    assert mods == ["trihydro", "trihydro._version"]


def test_the_plugin_modules_import_without_numpy():
    code = "import %s\n" % ", ".join(PLUGIN_MODULES) + LOADED
    assert python(code, block=HEAVY) == []
    # ...and so does the version, and the one-line error for a missing extra.
    out = python("import json, trihydro\nfrom trihydro.errors import require, TrihydroError\n"
                 "try:\n    require('trimesh', 'reading .stl')\n"
                 "except TrihydroError as e:\n    print(json.dumps([trihydro.__version__, str(e)]))",
                 block=HEAVY)
    assert out == [trihydro.__version__, 'reading .stl needs trimesh: pip install "trihydro[mesh]"']


def test_the_cli_help_imports_nothing_heavy_not_even_numpy():
    """Building every parser (``trihydro --help``, ``trihydro gz --help`` ...) imports no
    numpy: the commands import what they compute with."""
    code = ("import sys, contextlib, io\nfrom trihydro.cli.main import main, build_parser\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    for argv in (['--help'], ['gz', '--help'], ['hydrostatics', '--help']):\n"
            "        try:\n            main(argv)\n        except SystemExit:\n            pass\n"
            "build_parser()\n" + LOADED)
    assert python(code) == []


def test_the_output_module_needs_no_numpy():
    """Tables and JSON of plain values format the same without numpy (the parsers of
    ``--help`` import this module; numpy values come only once numpy is imported)."""
    code = ("import json\nfrom trihydro.io.output import to_json, format_table\n"
            "print(json.dumps([to_json({'a': float('nan'), 'b': [1, 2.5]}),\n"
            "                  format_table([{'x': 1.5, 'n': 3}], ['x', 'n'])]))")
    plain = python(code, block=("numpy",))
    assert json.loads(plain[0]) == {"a": None, "b": [1, 2.5]}
    with_numpy = python("import numpy\n" + code)
    assert plain == with_numpy


#: What the kernel may import beyond numpy for a JSON payload's hydrostatics and GZ curve:
#: nothing (the mesh topology is numpy alone, geometry/topology.py).
KERNEL_MAY_IMPORT = set()


def test_the_kernel_on_a_json_payload_imports_no_optional_extra(tmp_path):
    v, f = shapes.box(40.0, 10.0, 6.0, origin=(0.0, 0.0, 0.0))
    pay = tmp_path / "box.json"
    pay.write_text(json.dumps(trihydro.Body([trihydro.Component("box", "hull", v, f)])
                              .to_payload()))
    code = ("import trihydro\nb = trihydro.load(%r)\n"
            "h = trihydro.hydrostatics(b, draft=3.0)\nassert abs(h.volume - 1200.0) < 1e-9\n"
            "g = trihydro.gz_curve(b, trihydro.FixedWeight(1230.0, (20.0, 0.0, 4.0)), [0, 10, 20])\n"
            % str(pay) + LOADED)
    got = {m.split(".")[0] for m in python(code)}
    assert got - {"numpy"} <= KERNEL_MAY_IMPORT, got


def test_the_flat_api_is_resolved_on_first_use():
    from trihydro.hydro.kernel import hydrostatics
    from trihydro.stability.gz import gz_curve
    from trihydro.stability.kn import kn_curves
    assert trihydro.hydrostatics is hydrostatics
    assert trihydro.gz_curve is gz_curve and trihydro.kn_curves is kn_curves
    for name in trihydro.__all__:
        assert getattr(trihydro, name) is not None, name
        assert name in dir(trihydro)
    with pytest.raises(AttributeError, match="no attribute 'sink'"):
        trihydro.sink  # noqa: B018
    ns = {}
    exec("from trihydro import *", ns)
    assert {"load", "Body", "ConvergenceError", "__version__"} <= set(ns)


# ---------------------------------------------------------------------------------------
# Optional extras

def _extras():
    cfg = configparser.ConfigParser()
    cfg.read(os.path.join(ROOT, "setup.cfg"), encoding="utf-8")

    def names(text):
        return {re.split(r"[<>=!~;\s\[]", ln.strip(), 1)[0].lower()
                for ln in text.strip().splitlines() if ln.strip()}
    extras = {k: names(v) for k, v in cfg["options.extras_require"].items()}
    return names(cfg["options"]["install_requires"]), extras


def test_the_extras_are_consistent():
    core, extras = _extras()
    assert core <= {"numpy", "tomli"}           # the kernel's needs, nothing else
    runtime = {k: v for k, v in extras.items() if k not in ("all", "test")}
    every = set().union(*runtime.values())
    assert extras["all"] == every
    assert extras["test"] >= every
    # Every optional package is imported somewhere in the engine through require(), which
    # names its extra (no dependency declared and never used, none imported bare).
    module_of = {"dask": "distributed"}          # pip name -> the module the engine imports
    src = ""
    for folder, _, files in os.walk(os.path.join(ENGINE, "trihydro")):
        for f in files:
            if f.endswith(".py"):
                src += open(os.path.join(folder, f), encoding="utf-8").read()
    for name in every - {"tqdm"}:     # tqdm: a progress bar, or none where it is missing
        module = module_of.get(name, name)
        assert re.search(r"require\(\"%s\b" % module, src), name
        assert errors.EXTRAS[module] in runtime and name in runtime[errors.EXTRAS[module]]
        assert not re.search(r"^\s*(import|from) %s\b" % module, src, re.M), \
            "%s imported without require()" % module


def test_a_missing_extra_is_one_line(monkeypatch, capsys, tmp_path):
    import shutil
    # Copies of the samples: the suite's session cache of loaded models (conftest) would
    # answer for a sample itself without reading it.
    stl = str(tmp_path / "barge.stl")
    shutil.copy(os.path.join(ROOT, "samples", "barge.stl"), stl)
    monkeypatch.setitem(sys.modules, "trimesh", None)      # import trimesh -> ImportError
    # STL has the engine's own reader: no extra. OBJ, PLY and OFF read through trimesh.
    assert main(["hydrostatics", stl, "--draft", "1.0", "--format", "json"]) == 0
    capsys.readouterr()
    v, f = shapes.box(40.0, 10.0, 6.0)
    obj = tmp_path / "box.obj"
    obj.write_text("".join("v %r %r %r\n" % tuple(map(float, p)) for p in v) +
                   "".join("f %d %d %d\n" % tuple(t + 1) for t in f))
    assert main(["hydrostatics", str(obj), "--draft", "1.0"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == 'trihydro: error: reading .obj needs trimesh: pip install "trihydro[mesh]"'

    monkeypatch.setitem(sys.modules, "rhino3dm", None)
    m3dm = tmp_path / "barge.3dm"
    shutil.copy(os.path.join(ROOT, "samples", "barge.3dm"), str(m3dm))
    assert main(["hydrostatics", str(m3dm), "--draft", "1.0"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == ('trihydro: error: reading .3dm files needs rhino3dm: '
                   'pip install "trihydro[3dm]"')

    v, f = shapes.box(40.0, 10.0, 6.0, origin=(0.0, 0.0, 0.0))
    pay = tmp_path / "box.json"
    pay.write_text(json.dumps(trihydro.Body([trihydro.Component("box", "hull", v, f)])
                              .to_payload()))
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert main(["hydrostatics", str(pay), "--drafts", "1:3:1",
                 "--plot", str(tmp_path / "h.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == ('trihydro: error: plotting (--plot) needs matplotlib: '
                       'pip install "trihydro[plot]"')
    assert not (tmp_path / "h.png").exists()


def test_require_tells_a_broken_install_from_a_missing_one(monkeypatch, tmp_path):
    assert errors.require("json", "a test") is json
    monkeypatch.setitem(sys.modules, "trimesh", None)
    with pytest.raises(errors.TrihydroError) as e:
        errors.require("trimesh", "reading .obj")
    assert str(e.value) == 'reading .obj needs trimesh: pip install "trihydro[mesh]"'
    # An installed package whose own dependency is missing says so, and why.
    (tmp_path / "th_fake_pkg.py").write_text("import th_fake_missing_dep\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(errors.TrihydroError) as e:
        errors.require("th_fake_pkg", "a test", extra="mesh")
    assert str(e.value).startswith("a test needs th_fake_pkg (it is installed but does not "
                                   "import: No module named 'th_fake_missing_dep')")
    assert str(e.value).endswith('pip install "trihydro[mesh]"')


def test_the_requirement_lines_name_what_resolves():
    """The ``# r:`` lines of the plugin's commands and of the Grasshopper components make
    Rhino's Script Editor pip-install from PyPI: they name the wheel's core dependencies
    on Python 3.9 (Rhino 8's), each of which PyPI has, and never trihydro itself, which
    is installed from its wheel (plugin/README.md)."""
    core, _ = _extras()
    scripts = [os.path.join(ROOT, "plugin", "commands", f)
               for f in os.listdir(os.path.join(ROOT, "plugin", "commands"))]
    scripts += [os.path.join(ROOT, "grasshopper", "components", d, "code.py")
                for d in os.listdir(os.path.join(ROOT, "grasshopper", "components"))]
    assert len(scripts) >= 11
    # The GZ command and components also judge the weather criterion from the model's own
    # windage by default, which needs the weather extra (shapely, on PyPI for 3.9).
    weather = {"TriHydroGZ.py", "TH_GZ", "TH_Criteria"}
    _, extras = _extras()
    for path in scripts:
        src = open(path, encoding="utf-8").read().splitlines()
        reqs = [ln[len("# r:"):].strip() for ln in src if ln.startswith("# r:")]
        assert src[0] == "#! python 3" and src[1:1 + len(reqs)] == ["# r: " + r for r in reqs]
        want = set(core) | (extras["weather"] if weather & set(path.split(os.sep)) else set())
        assert sorted(reqs) == sorted(want), path


# ---------------------------------------------------------------------------------------
# One version

def test_every_version_is_the_engine_version():
    from trihydro._version import __version__ as v
    assert trihydro.__version__ == v and re.fullmatch(r"\d+\.\d+\.\d+", v)
    cfg = open(os.path.join(ROOT, "setup.cfg"), encoding="utf-8").read()
    assert re.search(r"^version = attr: trihydro\._version\.__version__$", cfg, re.M)
    # The Rhino plugin ships apart from the engine, so it keeps literals: they must agree.
    sys.path.insert(0, os.path.join(ROOT, "plugin"))
    try:
        import trihydro_rhino
    finally:
        sys.path.remove(os.path.join(ROOT, "plugin"))
    assert trihydro_rhino.__version__ == v
    manifest = open(os.path.join(ROOT, "plugin", "manifest.yml"), encoding="utf-8").read()
    assert re.findall(r"^version:\s*(\S+)\s*$", manifest, re.M) == [v]
    proj = json.load(open(os.path.join(ROOT, "plugin", "TriHydro.rhproj"), encoding="utf-8"))
    assert proj["identity"]["version"] == v
    gh = open(os.path.join(ROOT, "grasshopper", "README.md"), encoding="utf-8").read()
    assert set(re.findall(r"--version (\S+)", gh)) <= {v}
    from trihydro.service.protocol import handle
    assert handle({"command": "ping"})["result"]["version"] == v


def test_cli_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == "trihydro " + trihydro.__version__
