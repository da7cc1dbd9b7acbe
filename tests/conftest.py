import atexit
import collections
import copy
import functools
import gc
import hashlib
import inspect
import json
import logging
import os
import pickle
import shutil
import sys
import tempfile

import numpy as np
import pytest


# Full garbage collections scan every tracked object: with pytest's rewriting, hypothesis,
# matplotlib and the session caches alive, each took 100-160 ms, 25-30 times per worker
# (about 4 s of each worker's CPU). The collector waits until the tests are collected, and
# what exists then (modules, rewritten tests, the libraries the tests use) is frozen out of
# its scans (see pytest_collection_finish).
gc.disable()


def _import_unrewritten(name):
    """Import a module past pytest's assertion rewriting. pytest rewrites every module
    of a plugin's distribution, so all of hypothesis (a pytest plugin), about 0.7 s of
    each worker's start; its asserts are not the suite's."""
    hooks = [f for f in sys.meta_path if type(f).__name__ == "AssertionRewritingHook"]
    for f in hooks:
        sys.meta_path.remove(f)
    try:
        __import__(name)
    finally:
        sys.meta_path[:0] = hooks


# Hypothesis keeps a cache (.hypothesis/) in the working directory even without an
# example database: a temporary one instead, as for every file a test writes.
if "HYPOTHESIS_STORAGE_DIRECTORY" not in os.environ:
    _HYPOTHESIS_HOME = tempfile.mkdtemp(prefix="trihydro-hypothesis-")
    os.environ["HYPOTHESIS_STORAGE_DIRECTORY"] = _HYPOTHESIS_HOME
    atexit.register(shutil.rmtree, _HYPOTHESIS_HOME, True)
_import_unrewritten("hypothesis")

# The command line's cache of loaded models (trihydro.io.modelcache) is off for the suite,
# so each test loads what it names (tests/test_modelcache.py turns it on in a temporary
# folder); and never in the user's own cache folder.
os.environ.setdefault("TRIHYDRO_CACHE", "off")
if "TRIHYDRO_CACHE_DIR" not in os.environ:
    _MODEL_CACHE = tempfile.mkdtemp(prefix="trihydro-model-cache-")
    os.environ["TRIHYDRO_CACHE_DIR"] = _MODEL_CACHE
    atexit.register(shutil.rmtree, _MODEL_CACHE, True)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "engine"))
REFERENCE_HULLS = os.path.join(os.path.dirname(ROOT), "shared", "reference-hulls")

from trihydro import Body, Component  # noqa: E402


@pytest.fixture(autouse=True)
def _quiet_notes():
    logging.getLogger("trihydro").setLevel(logging.ERROR)
    yield


def make_body(vf, name="hull", role="hull", **kw):
    v, f = vf
    return Body([Component(name, role, v, f, **kw)])


def reference_hull(name):
    """Path of a reference hull, or skip the test when the folder is absent."""
    path = os.path.join(REFERENCE_HULLS, name)
    if not os.path.exists(path):
        pytest.skip("reference hull %s not present" % name)
    return path


@functools.lru_cache(maxsize=None)
def reference_mesh(name):
    """(vertices, faces) of a gzipped STL reference hull, read once per session (the DTC,
    0.7 s to read, is checked by test_kernel and test_reference_hulls); read-only, so no
    test can change another's. Skips the test when the folder is absent."""
    import gzip
    import io

    import trimesh
    with gzip.open(reference_hull(name), "rb") as fh:
        m = trimesh.load(io.BytesIO(fh.read()), file_type="stl")
    v, f = np.array(m.vertices), np.array(m.faces)
    v.flags.writeable = f.flags.writeable = False
    return v, f


def slope(ns, errs):
    """Log-log slope of error against count: the convergence order."""
    return -np.polyfit(np.log(ns), np.log(np.abs(errs)), 1)[0]


# ---------------------------------------------------------------------------------------
# The command line, in process

class CliResult:
    """What a finished ``trihydro`` command gives: like :class:`subprocess.CompletedProcess`."""

    def __init__(self, args, returncode, stdout, stderr):
        self.args, self.returncode, self.stdout, self.stderr = args, returncode, stdout, stderr

    def __repr__(self):
        return "CliResult(%r, returncode=%r)" % (self.args, self.returncode)


def run_cli(*args):
    """``trihydro ARGS`` in this process (from the repository root, as the subprocess
    tests ran it): the exit status and the captured standard output and error.

    argparse's own exits (``--help``, usage errors) give their status; any other
    exception propagates, so a traceback fails the test as it would in a real process.
    """
    import contextlib
    import io

    from trihydro.cli.main import main
    argv = [str(a) for a in args]
    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(argv)
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    finally:
        os.chdir(here)
        logging.getLogger("trihydro").setLevel(logging.ERROR)
    return CliResult(argv, code, out.getvalue(), err.getvalue())


def run_subprocess(*args, **kw):
    """``python -m trihydro.cli ARGS`` in a new process (for the few end-to-end tests)."""
    import subprocess
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "engine"))
    env.update(kw.pop("env", {}))
    return subprocess.run([sys.executable, "-m", "trihydro.cli"] + [str(a) for a in args],
                          capture_output=True, text=True, env=env, cwd=ROOT, **kw)


# ---------------------------------------------------------------------------------------
# One sampling per model per session

class _Memo:
    """A session cache of an expensive pure function, keyed by ``key(*args, **kw)``
    (None: not cached), so a sample is sampled once per session however many tests load
    it.

    Each hit returns a deep copy (a test may change what it gets) and replays the notes
    the call logged, so a command's standard error is what a fresh call would give.
    Exceptions are not cached: each failing call runs again. The ``size`` most recently
    used answers are kept (the generated models of the fuzz tests never come back; 256,
    so that the many small models of a session do not push the samples out before the
    last test that reads them).
    """

    def __init__(self, fn, key, size=256):
        self.fn, self.key, self.size = fn, key, size
        self.signature = inspect.signature(fn)
        self.store = collections.OrderedDict()
        self.misses = self.hits = 0
        functools.update_wrapper(self, fn)

    def _key(self, *args, **kw):
        """The key of the call with every argument bound to its parameter, defaults
        filled in: ``load_3dm(p)`` and ``load_3dm(p, resolution=None)`` are one call."""
        try:
            bound = self.signature.bind(*args, **kw)
        except TypeError:
            return None                 # the function's own error, uncached
        bound.apply_defaults()
        return self.key(*bound.args, **bound.kwargs)

    def _reuse(self, key, args, kw):
        """An answer stored under another key that is this call's too (None: none)."""
        return None

    def __call__(self, *args, **kw):
        key = self._key(*args, **kw)
        if key is None:
            return self.fn(*args, **kw)
        hit = self.store.get(key)
        if hit is None:
            hit = self._reuse(key, args, kw)
            if hit is not None:
                self.store[key] = hit
        from trihydro.errors import captured, replay
        if hit is None:
            self.misses += 1
            with captured(logging.DEBUG) as records:
                value = self.fn(*args, **kw)
            hit = self.store[key] = (value, records)
            if len(self.store) > self.size:
                self.store.popitem(last=False)
        else:
            self.hits += 1
            self.store.move_to_end(key)
        value, records = hit
        replay(records)
        return copy.deepcopy(value)


def _file_key(path, *args, **kw):
    """:func:`trihydro.rhino.file3dm.load_3dm`'s key: the file's path and content, and the
    options (None for a file that cannot be read: its own error message)."""
    try:
        with open(os.fspath(path), "rb") as fh:
            digest = hashlib.sha1(fh.read()).hexdigest()
    except (OSError, TypeError):
        return None
    return (os.path.abspath(os.fspath(path)), digest, tuple(_option_key(a) for a in args),
            tuple((k, _option_key(v)) for k, v in sorted(kw.items())))


def _option_key(value):
    """An option as a key: a Resolution by its settings, anything else by its repr."""
    from trihydro.nurbs.resolution import Resolution
    if isinstance(value, Resolution):
        return tuple(getattr(value, k) for k in Resolution.__slots__)
    return repr(value)


def _geometry_key(geom):
    """Content of a rhino3dm object, or of the rhino3dm object a fake RhinoCommon one
    wraps (``tests/fake_rhinocommon``): its type and its encoded archive. None for
    anything else (analytic fakes, meshes: not cached)."""
    inner = getattr(geom, "_b", geom)
    encode = getattr(inner, "Encode", None)
    if encode is None:
        return None
    data = json.dumps(encode(), sort_keys=True).encode()
    return type(geom).__module__, type(geom).__name__, hashlib.sha1(data).hexdigest()


def _sampling_key(objects, adapter, resolution=None, join_tolerance=None, source=None):
    """:func:`trihydro.nurbs.sampler.sample_objects`'s key: every object's kind, label
    and content, the adapter, the resolution and the tolerance, then the file name."""
    objs = []
    for kind, geom, label in objects:
        g = _geometry_key(geom)
        if g is None:
            return None
        objs.append((kind, label, g))
    return (tuple(objs), type(adapter).__module__, type(adapter).__name__,
            _option_key(resolution), repr(join_tolerance), source)


class _SamplingMemo(_Memo):
    """:class:`_Memo` of ``sample_objects``, which uses ``source`` (the file name) only
    in its messages: a sample whose notes and log never name its file is the same for
    any file name, so the same objects read from a copy of a model (the OUT.3dm a
    drawing was written to, a document of another name) reuse it."""

    def _reuse(self, key, args, kw):
        for other, (value, records) in reversed(self.store.items()):
            if other[:-1] != key[:-1]:
                continue
            # The file as the messages name it ("model" for none), or its last part.
            named = other[-1] or "model"
            try:
                text = pickle.dumps(value) + "\n".join(
                    message for _, _, message in records).encode()
            except Exception:       # noqa: BLE001 -- cannot tell: sample it again
                continue
            if any(n.encode() in text for n in {named, os.path.basename(named)}):
                continue
            return value, records
        return None


def _install_sample_caches():
    """Sample each model once per session (see :class:`_Memo`): .3dm files by content
    and options, and the objects of one component (headless, plugin and Grasshopper
    paths alike) by content; every model file (mesh, JSON payload, .3dm) read into a
    Body once per content and options. Installed when this file is imported, before the
    test modules bind ``load_3dm`` or ``load`` by name."""
    from trihydro.io import loaders
    from trihydro.nurbs import sampler
    from trihydro.rhino import file3dm
    if not isinstance(file3dm.load_3dm, _Memo):
        file3dm.load_3dm = _Memo(file3dm.load_3dm, _file_key)
    if not isinstance(sampler.sample_objects, _Memo):
        sampler.sample_objects = _SamplingMemo(sampler.sample_objects, _sampling_key)
    if not isinstance(loaders.load, _Memo):
        loaders.load = _Memo(loaders.load, _file_key)
    return file3dm.load_3dm, sampler.sample_objects, loaders.load


SAMPLED, SAMPLED_OBJECTS, LOADED = _install_sample_caches()


def pytest_collection_finish(session):
    """Import the heavy libraries that most workers' tests use, then freeze all that is
    alive into the collector's permanent generation and turn it back on: later
    collections scan only what the tests make (see the top of this file)."""
    for name in ("matplotlib", "matplotlib.pyplot", "scipy.spatial", "trimesh", "rhino3dm",
                 "shapely"):
        try:
            __import__(name)
        except ImportError:         # a missing one fails its own tests, not this hook
            continue
        if name == "matplotlib":
            sys.modules[name].use("Agg")
    gc.freeze()
    gc.enable()
