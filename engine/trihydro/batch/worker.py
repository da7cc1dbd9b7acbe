"""What runs in a worker process: model payloads cached by content hash, and the cases.

Everything here is a module-level function of picklable arguments, so that it runs under
the standard library's process pool and on a Dask worker alike. A worker keeps the bodies
it has built (keyed by the payload's content hash) for the cases that follow, so a model
is unpacked once per worker, not once per case.
"""
from __future__ import annotations

import hashlib
import importlib
import os
import pickle
import signal
import sys
import tempfile
import threading
import time

from ..errors import TrihydroError
from .jobs import Case

#: Bodies built in this process, by payload hash (a worker runs many cases of few models).
_BODIES = {}
#: Input files written into this process's scratch folder, by content hash.
_FILES = {}
_SCRATCH = []
_DERIVED = set()


def die_with_parent():
    """Process-pool initializer: end this worker when the process that started it dies.

    A batch killed with SIGKILL cannot shut its pool down, and its workers, reparented,
    would sleep forever. On Linux the kernel sends them SIGKILL with their parent's death
    (``prctl(PR_SET_PDEATHSIG)``); elsewhere, or if that fails, a daemon thread polls
    ``os.getppid()`` every second.
    """
    parent = os.getppid()
    if sys.platform.startswith("linux"):
        try:
            import ctypes
            libc = ctypes.CDLL(None, use_errno=True)
            if libc.prctl(1, int(signal.SIGKILL), 0, 0, 0) == 0:   # 1: PR_SET_PDEATHSIG
                if os.getppid() != parent:          # it died before prctl took effect
                    os._exit(1)
                return
        except (OSError, AttributeError):
            pass
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True,
                     name="trihydro-parent-watch").start()


def _watch_parent(parent):
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


def pack_body(body):
    """The sampled model as bytes: components (arrays), source, meta and notes.

    Only what the loader produced is shipped; the kernel's derived arrays (moment prefix
    sums, tree) are rebuilt by the worker. The content hash of these bytes names the model.

    Parameters
    ----------
    body : trihydro.hydro.body.Body

    Returns
    -------
    (str, bytes)
        The SHA-256 hex digest and the payload.
    """
    extra = {k: v for k, v in vars(body).items() if k not in _derived()}
    data = pickle.dumps({"components": body.components, "source": body.source,
                         "meta": body.meta, "notes": list(body.notes), "extra": extra},
                        protocol=4)
    return hashlib.sha256(data).hexdigest(), data


def _derived():
    """Names of the attributes that Body.__init__ sets (rebuilt by the worker)."""
    if not _DERIVED:
        from ..geometry.shapes import box
        from ..hydro.body import Body, Component
        v, f = box(1.0, 1.0, 1.0)
        _DERIVED.update(vars(Body([Component("probe", "hull", v, f)])))
    return _DERIVED


def unpack_body(data):
    """Rebuild the :class:`~trihydro.hydro.body.Body` of :func:`pack_body`'s bytes."""
    from ..hydro.body import Body
    d = pickle.loads(data)
    body = Body(d["components"], source=d["source"], meta=d["meta"])
    body.notes = list(d["notes"])
    for k, v in d["extra"].items():
        setattr(body, k, v)
    return body


def body_for(digest, blob):
    """The body of a payload, built once per process.

    Parameters
    ----------
    digest : str
        Content hash of the payload.
    blob : bytes or str
        The payload, or the path of a file that holds it.
    """
    body = _BODIES.get(digest)
    if body is None:
        if isinstance(blob, str):
            with open(blob, "rb") as fh:
                blob = fh.read()
        body = unpack_body(blob)
        _BODIES[digest] = body
    return body


def _scratch():
    if not _SCRATCH:
        _SCRATCH.append(tempfile.mkdtemp(prefix="trihydro-batch-"))
    return _SCRATCH[0]


def materialise(files):
    """Write shipped input files into this process's scratch folder, once each.

    Parameters
    ----------
    files : dict
        ``{option: (digest, basename, bytes)}``.

    Returns
    -------
    dict
        ``{option: local path}``; the basename is kept, so messages name the user's file.
    """
    out = {}
    for opt, (digest, base, data) in files.items():
        path = _FILES.get(digest)
        if path is None:
            folder = os.path.join(_scratch(), digest[:16])
            os.makedirs(folder, exist_ok=True)
            path = os.path.join(folder, base)
            with open(path, "wb") as fh:
                fh.write(data)
            _FILES[digest] = path
        out[opt] = path
    return out


def load_task(runner_name, case):
    """Load (and NURBS-sample) a case's model: ``{"digest", "blob", "notes"}`` or
    ``{"error"}``."""
    runner = importlib.import_module(runner_name)
    try:
        body, notes = runner.load(Case.from_dict(case))
    except TrihydroError as exc:
        return {"error": str(exc)}
    digest, blob = pack_body(body)
    return {"digest": digest, "blob": blob, "notes": notes}


def run_task(runner_name, case, digest, blob, files, marker=None):
    """Run one case on its model: the result record.

    Parameters
    ----------
    runner_name : str
        Module with ``execute(case, body, files) -> record``.
    case : dict
        :meth:`Case.as_dict`.
    digest, blob
        The model payload (see :func:`body_for`).
    files : dict
        Input files to materialise (see :func:`materialise`).
    marker : str, optional
        A file created while the case runs and removed after it, so that the parent can
        tell which cases were in flight when a worker process died.
    """
    if marker:
        with open(marker, "w") as fh:
            fh.write(str(os.getpid()))
    t0 = time.perf_counter()
    try:
        runner = importlib.import_module(runner_name)
        body = body_for(digest, blob)
        from ..errors import numeric_warnings_as_errors
        with numeric_warnings_as_errors():       # never numpy's warnings on stderr
            record = runner.execute(Case.from_dict(case), body, materialise(files))
    except TrihydroError as exc:
        record = {"case": case["name"], "ok": False, "command": case["command"],
                  "error": str(exc), "notes": []}
    except MemoryError:
        record = {"case": case["name"], "ok": False, "command": case["command"],
                  "error": "out of memory", "notes": []}
    except Exception as exc:  # a bug must not stop the batch; the record says what it was
        record = {"case": case["name"], "ok": False, "command": case["command"],
                  "error": "internal error (%s: %s)" % (type(exc).__name__, exc),
                  "notes": []}
    record.setdefault("seconds", time.perf_counter() - t0)
    if marker:
        try:
            os.remove(marker)
        except OSError:
            pass
    return record


def run_tasks(runner_name, cases, digest, blob, files):
    """Several cases of one model in one task (see :func:`run_task`): their records, in
    order. ``files`` is one dict per case."""
    return [run_task(runner_name, c, digest, blob, f) for c, f in zip(cases, files)]


def apply_task(fn, digest, blob, item):
    """``fn(body, item)`` on a payload's body (built once per process)."""
    return fn(body_for(digest, blob), item)
