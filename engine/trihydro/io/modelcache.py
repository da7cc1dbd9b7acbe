"""The command line's cache of loaded models: a model file read, checked and indexed once,
then reused by every later command on the same bytes.

A naval architect runs several commands on one exported model (hydrostatics, gz,
criteria, the booklet); each would read the file again, run the mesh checks (weld,
shells, open edges, crossing surfaces) and build the tree and the prefix sums. For the
116k-triangle DTC that is about 0.6 s of a 0.9 s ``trihydro gz``; from the cache it is
about 0.05 s (BENCHMARKS.md). The engine's own :func:`trihydro.load` never uses it: only
:func:`trihydro.cli.common.load_model`, and not for the batch runner (which loads each
model once per run itself).

What makes an entry the same load, all of which is in its key:

- the file's bytes (SHA-1 of the whole content) and the path as typed (the notes name
  it);
- every reading option (units, resolution, mirror, tank shells);
- the engine: its version, the size and modification time of each of its source
  files (an edited engine is another engine), the Python and numpy versions, and
  rhino3dm's or trimesh's version for the formats they read.

An entry holds the loaded :class:`~trihydro.hydro.body.Body` and the notes the load
logged, which a hit logs again: a command's output is the same, byte for byte, with or
without the cache (tests/test_modelcache.py). Loads that fail are never stored; loads
faster than :data:`MIN_SECONDS` are not worth storing (``TRIHYDRO_CACHE_MIN_SECONDS``).

Where: ``$TRIHYDRO_CACHE_DIR``, else ``$XDG_CACHE_HOME/trihydro``, else
``~/.cache/trihydro`` (on Windows ``%LOCALAPPDATA%\\trihydro\\cache``). The folder is
made private (0700) and is used only if it belongs to the user and nobody else may write
to it, since its entries are pickles (else a note says why it is not used). It holds at
most :data:`MAX_BYTES`; the entries used least recently go first, and a body whose
arrays exceed :data:`MAX_ENTRY_BYTES` is not stored (its pickle would be held in memory
besides it). ``TRIHYDRO_CACHE=off`` (or a command's ``--no-cache``) turns the cache off;
deleting the folder is always safe. A cache that cannot be read or written (a full disk,
a corrupt entry) is passed over: the model is loaded as without it.
"""
from __future__ import annotations

import hashlib
import logging
import os
import pickle
import stat
import sys
import time

from ..errors import captured, note, replay

#: Loads faster than this (seconds) are not stored: reading them is as quick as the cache
#: (``TRIHYDRO_CACHE_MIN_SECONDS`` sets another).
MIN_SECONDS = 0.2
#: The most the folder holds (bytes); the least recently used entries are removed first.
MAX_BYTES = 2 << 30
#: The largest body stored (bytes of its arrays): the 1M-triangle sphere's 213 MB is, a
#: 5M-triangle model's gigabyte is not.
MAX_ENTRY_BYTES = 512 << 20
#: Bump when an entry's layout changes.
FORMAT = 2
_SUFFIX = ".pickle"


def enabled(environ=None):
    """False when ``TRIHYDRO_CACHE`` is ``0``, ``off``, ``no`` or ``false``."""
    environ = os.environ if environ is None else environ
    return environ.get("TRIHYDRO_CACHE", "").strip().lower() not in ("0", "off", "no",
                                                                     "false")


def _min_seconds():
    try:
        return float(os.environ["TRIHYDRO_CACHE_MIN_SECONDS"])
    except (KeyError, ValueError):
        return MIN_SECONDS


def cache_dir(environ=None):
    """The cache folder (not created here)."""
    environ = os.environ if environ is None else environ
    if environ.get("TRIHYDRO_CACHE_DIR"):
        return environ["TRIHYDRO_CACHE_DIR"]
    if os.name == "nt" and environ.get("LOCALAPPDATA"):
        return os.path.join(environ["LOCALAPPDATA"], "trihydro", "cache")
    base = environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "trihydro")


def engine_fingerprint():
    """A digest of the engine: version, Python, numpy, and every source file's size and
    modification time (about 130 ``stat`` calls, 2 ms)."""
    import numpy as np

    from .._version import __version__
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    h = hashlib.sha1(repr((FORMAT, __version__, sys.version_info[:3], np.__version__))
                     .encode())
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            if name.endswith(".py"):
                p = os.path.join(folder, name)
                st = os.stat(p)
                h.update(("%s %d %d\n" % (os.path.relpath(p, root), st.st_size,
                                          st.st_mtime_ns)).encode())
    return h.hexdigest()


def _reader_version(ext):
    """(name, version) of the library that reads ``ext`` files, if one does: the version
    of its installed distribution (the first ``NAME-VERSION.dist-info`` folder on
    ``sys.path``, as import finds the package; importlib.metadata would cost 30 ms), or
    None when it is not installed (the load then says so itself)."""
    name = {".3dm": "rhino3dm", ".obj": "trimesh", ".ply": "trimesh",
            ".off": "trimesh"}.get(ext)
    if name is None:
        return None
    head = name + "-"
    for entry in sys.path:
        try:
            names = os.listdir(entry or ".")
        except OSError:
            continue
        for n in names:
            if n.lower().startswith(head) and n.endswith((".dist-info", ".egg-info")):
                return name, n[len(head):].rsplit(".", 1)[0]
    return name, None


def _option(value):
    """An option in a key: a Resolution by its settings, anything else by its repr."""
    slots = getattr(type(value), "__slots__", None)
    if slots and type(value).__name__ == "Resolution":
        return ("Resolution",) + tuple(getattr(value, k) for k in slots)
    return repr(value)


def file_digest(path):
    """(size, SHA-1 hex digest) of a regular file's bytes, read in 1 MB blocks; None for
    anything else (a FIFO is never read twice) or a file that cannot be read (the loader
    then says what is wrong with it)."""
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):     # opening a FIFO would wait
            return None
        with open(path, "rb") as fh:
            if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
                return None
            h = hashlib.sha1()
            size = 0
            block = bytearray(1 << 20)
            view = memoryview(block)
            while True:
                n = fh.readinto(block)
                if not n:
                    break
                h.update(view[:n])
                size += n
    except OSError:
        return None
    return size, h.hexdigest()


def entry_key(path, digest, options):
    """The hex digest that names the entry of one load: ``digest`` is
    :func:`file_digest`'s."""
    ext = os.path.splitext(path)[1].lower()
    parts = (engine_fingerprint(), os.fspath(path), digest, _reader_version(ext),
             tuple((k, _option(v)) for k, v in sorted(options.items())))
    return hashlib.sha1(repr(parts).encode()).hexdigest()


def _private_dir(folder, create):
    """``folder`` if it may be trusted (ours, writable by nobody else), made if asked."""
    try:
        if create:
            os.makedirs(folder, mode=0o700, exist_ok=True)
        st = os.stat(folder)
    except OSError:
        return None
    if not stat.S_ISDIR(st.st_mode):
        why = "it is not a folder"
    elif os.name == "posix" and st.st_uid != os.getuid():
        why = "it belongs to another user"
    elif os.name == "posix" and st.st_mode & 0o022:
        why = "others may write to it (mode %o)" % (st.st_mode & 0o777)
    else:
        return folder
    if folder not in _UNTRUSTED:
        _UNTRUSTED.add(folder)
        note(None, "the cache of loaded models in %s is not used: %s, and its entries are "
             "pickles (make it private with chmod 700, or set TRIHYDRO_CACHE_DIR)"
             % (folder, why))
    return None


#: Folders already named as not trusted (one note each per process).
_UNTRUSTED = set()


def _read(path):
    try:
        with open(path, "rb") as fh:
            entry = pickle.load(fh)
    except FileNotFoundError:
        return None
    except Exception:       # noqa: BLE001 -- a corrupt or foreign entry: load again
        try:
            os.remove(path)
        except OSError:
            pass
        return None
    if not (isinstance(entry, dict) and entry.get("format") == FORMAT):
        return None
    try:
        os.utime(path)      # used now: the last to be pruned
    except OSError:
        pass
    return entry


#: Writers still running (see :func:`flush`).
_WRITERS = []


def _write(folder, name, data):
    """Write an entry's bytes atomically (a temporary in the folder, then ``os.replace``),
    then prune the folder; any failure leaves the cache as it was.

    Not :func:`trihydro.fileio.write_output`, the writer of output files: that one syncs
    each file to disk (here 50 MB the command's exit would wait for, for an entry that a
    crash may lose: a corrupt one is loaded again) and gives the umask's mode, not 0600.
    """
    import tempfile         # here: 4 ms of imports that a hit does not need
    try:
        fd, tmp = tempfile.mkstemp(prefix=".%s." % name[:12], suffix=".tmp", dir=folder)
    except OSError:
        return
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, os.path.join(folder, name + _SUFFIX))
        prune(folder)
    except OSError:
        _remove(tmp)


def array_bytes(obj, depth=3):
    """The bytes of the numpy arrays that ``obj`` holds (in its attributes, lists, tuples
    and dicts, ``depth`` levels down): about the size of its pickle."""
    import numpy as np
    if isinstance(obj, np.ndarray):
        return obj.nbytes
    if depth <= 0 or isinstance(obj, (str, bytes, int, float, bool)) or obj is None:
        return 0
    if isinstance(obj, dict):
        items = obj.values()
    elif isinstance(obj, (list, tuple)):
        items = obj
    else:
        items = list(getattr(obj, "__dict__", {}).values()) + [
            getattr(obj, k, None) for k in getattr(type(obj), "__slots__", ())]
    return sum(array_bytes(v, depth - 1) for v in items)


def _store(folder, name, entry):
    """Pickle the entry now (a snapshot: the command goes on using the body), and write
    it on a thread, which overlaps the command's work (the DTC's 50 MB take about 0.1 s
    of system time). The interpreter waits for the thread before it exits."""
    if array_bytes(entry["body"]) > MAX_ENTRY_BYTES:
        return
    try:
        data = pickle.dumps(entry, protocol=pickle.HIGHEST_PROTOCOL)
    except (pickle.PicklingError, TypeError, AttributeError):
        return              # a body that cannot be pickled is only not cached
    import threading
    t = threading.Thread(target=_write, args=(folder, name, data), name="trihydro-cache")
    t.start()
    _WRITERS.append(t)


def flush():
    """Wait for the entries being written."""
    while _WRITERS:
        _WRITERS.pop().join()


def prune(folder, max_bytes=None):
    """Remove the least recently used entries until the folder holds at most ``max_bytes``
    (default :data:`MAX_BYTES`), and temporaries older than an hour."""
    max_bytes = MAX_BYTES if max_bytes is None else max_bytes
    found = []
    now = time.time()
    try:
        names = os.listdir(folder)
    except OSError:
        return
    for name in names:
        p = os.path.join(folder, name)
        try:
            st = os.stat(p)
        except OSError:
            continue
        if name.endswith(".tmp") and now - st.st_mtime > 3600:
            _remove(p)
        elif name.endswith(_SUFFIX):
            found.append((st.st_mtime, st.st_size, p))
    total = sum(s for _, s, _ in found)
    for _, size, p in sorted(found):
        if total <= max_bytes:
            break
        _remove(p)
        total -= size


def _remove(p):
    try:
        os.remove(p)
    except OSError:
        pass


def cached_load(load, path, **options):
    """``load(path, **options)``, through the cache when it is on and ``path`` a file.

    Parameters
    ----------
    load : callable
        The loader (:func:`trihydro.io.loaders.load`).
    path : str
    **options
        The reading options, passed on and part of the key.

    Returns
    -------
    Body
        The loaded body; the notes the load logged are logged (again, on a hit).
    """
    path = os.fspath(path)
    digest = file_digest(path) if enabled() else None
    if digest is None:
        return load(path, **options)
    folder = cache_dir()
    name = entry_key(path, digest, options)
    trusted = _private_dir(folder, create=False)
    entry = _read(os.path.join(trusted, name + _SUFFIX)) if trusted else None
    if entry is not None:
        replay(entry["notes"])
        return entry["body"]
    t0 = time.perf_counter()
    try:
        with captured(logging.DEBUG) as notes:
            body = load(path, **options)
    finally:
        replay(notes)
    if time.perf_counter() - t0 >= _min_seconds():
        trusted = _private_dir(folder, create=True)
        if trusted:
            _store(trusted, name, {"format": FORMAT, "body": body, "notes": notes})
    return body
