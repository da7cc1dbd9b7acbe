"""The case runner: validate every case, load each model once, run the cases on an
executor, and keep every result (or its one-line error) in submission order.

The commands themselves belong to the command line: the runner reaches them through a
*command runner* module, named by its import path (by default ``trihydro.cli.jobs``), so
that this layer never imports the CLI. A command runner has

- ``validate(cases, others) -> list of str``: every error of every case, before anything
  runs (``others``: the batch's own files, ``(description, path)``, no case may write);
- ``load(case) -> (body, notes)``: the case's model, loaded and NURBS-sampled;
- ``model_key(case)``: cases with equal keys share one loaded model;
- ``input_files(case) -> {option: path}``: input files to ship with the case;
- ``inputs(case) -> list of paths``: every file the case reads (never an output);
- ``execute(case, body, files) -> record``: the command's own JSON in a record.

Executors follow :class:`concurrent.futures.Executor`. Without one, the standard library's
process pool runs the cases (``workers`` processes, default the core count); a Dask
``Client.get_executor()`` serves as well (see :mod:`.executors`).
"""
from __future__ import annotations

import concurrent.futures as cf
import json
import os
import shutil
import sys
import tempfile
import time

from ..errors import TrihydroError
from ..jsonable import plain
from . import worker as _worker
from .jobs import Case

DEFAULT_RUNNER = "trihydro.cli.jobs"
DIED = ("the worker process died while running this case (killed, or out of memory); "
        "the other cases went on")


def _failure(case, message, notes=()):
    return {"case": case.name, "ok": False, "command": case.command, "error": message,
            "notes": list(notes)}


class Results:
    """The JSON-lines results file: appended as cases finish, in submission order at the end.

    Each record is written as one line and flushed, so a batch that is killed loses only
    the cases in flight; a half-written last line (the kill came mid-write) is dropped on
    resume.

    Parameters
    ----------
    path : str or None
        None keeps the records in memory only.
    resume : bool
        Keep the records already in the file, and report their cases as done.
    """

    def __init__(self, path, resume=False, cases=None):
        self.path = path
        self.records = {}
        self._fh = None
        if path is None:
            return
        if resume and os.path.isfile(path):
            self._read_existing(cases)
        elif os.path.exists(path) and not os.path.isfile(path):
            raise TrihydroError("%s: not a regular file" % path)
        mode = "a" if resume else "w"
        try:
            self._fh = open(path, mode, encoding="utf-8")
        except OSError as exc:
            raise TrihydroError("%s: cannot write the results (%s)"
                                % (path, exc.strerror)) from None
        if resume and self.records:
            # Rewrite what was read, so a torn last line is gone before we append.
            self._fh.close()
            self._rewrite(list(self.records.values()))
            self._fh = open(path, "a", encoding="utf-8")

    def _read_existing(self, cases=None):
        """The records of an earlier run. Anything else in the file (text, binary, a
        loading file, records of other cases) is an error: resuming rewrites the file,
        so it is left untouched."""
        commands = None if cases is None else {c.name: c.command for c in cases}

        def refuse(where, what):
            raise TrihydroError("--resume: -o %s is not the results file of these cases "
                                "(%s %s); it was left untouched" % (self.path, where, what))
        try:
            with open(self.path, "r", encoding="utf-8") as fh:
                lines = fh.read().split("\n")
        except UnicodeDecodeError:
            refuse("it holds", "bytes that are not UTF-8 text")
        except OSError as exc:
            raise TrihydroError("%s: cannot read the results (%s)" % (self.path, exc.strerror))
        # The last piece has no newline: empty, or torn by a kill mid-write (recomputed).
        torn = lines.pop()
        if torn and not torn.startswith('{"case": '):
            refuse("its last line is", "not a record")
        for i, line in enumerate(lines, 1):
            try:
                rec = json.loads(line)
            except ValueError:
                try:
                    json.loads("\n".join(lines + [torn]))
                except ValueError:
                    refuse("line %d is" % i, "not JSON")
                refuse("it is", "one JSON document, perhaps an input file, not one record "
                       "a line")
            if not (isinstance(rec, dict) and isinstance(rec.get("case"), str)
                    and isinstance(rec.get("ok"), bool)):
                refuse("line %d is" % i, "not a record of a case")
            name = rec["case"]
            if commands is not None and name not in commands:
                refuse("line %d is" % i, 'the record of case "%s", which the jobs file '
                       "does not have" % name)
            if commands is not None and rec.get("command") != commands[name]:
                refuse("line %d is" % i, 'a record of case "%s" by command %s, not %s'
                       % (name, rec.get("command"), commands[name]))
            self.records[name] = rec

    def _rewrite(self, records):
        from ..fileio import write_output
        write_output(self.path, "".join(
            json.dumps(plain(rec), allow_nan=False) + "\n" for rec in records))

    def done(self, name):
        return name in self.records

    def add(self, record):
        self.records[record["case"]] = record
        if self._fh is not None:
            self._fh.write(json.dumps(plain(record), allow_nan=False) + "\n")
            self._fh.flush()

    def close(self, order):
        """Close the file, rewritten in submission order."""
        if self._fh is not None:
            self._fh.close()
            self._fh = None
            self._rewrite([self.records[n] for n in order if n in self.records])


def _resolve_runner(runner):
    import importlib
    name = runner or DEFAULT_RUNNER
    return name, importlib.import_module(name)


def run(cases, executor=None, output=None, resume=False, workers=None, runner=None,
        progress=None, timings=None, chunk=None, others=()):
    """Run a batch of cases.

    Parameters
    ----------
    cases : list of Case or dict
        Each with a unique ``name``, a ``command`` and the command's options (see
        :mod:`.jobs`).
    executor : concurrent.futures.Executor, optional
        Runs the cases; default a process pool of ``workers`` processes on this machine.
        It is used as given and not shut down.
    output : str, optional
        JSON-lines file of the records (one per case, in submission order at the end).
    resume : bool
        Skip the cases already recorded in ``output``.
    workers : int, optional
        Processes of the default pool (default the core count).
    runner : str, optional
        Import path of the command runner (default ``trihydro.cli.jobs``).
    progress : callable, optional
        ``progress(done, total)`` after each case.
    timings : dict, optional
        Filled with the wall-clock seconds of the phases: ``models`` (how many were
        loaded), ``load`` (loading and sampling them) and ``cases`` (running the cases).
    chunk : int, optional
        Cases of one model per task on a given ``executor`` (a Dask scheduler costs about
        a millisecond a task, which a study of 10⁵ short cases feels). Default: 1 on a
        plain executor; on Dask, n / (4 × workers) for a model of n cases, between 1 and
        16, so that every worker still gets four tasks of each model to balance. The
        default process pool runs one case a task.
    others : iterable of (str, str)
        ``(description, path)`` of further files of the batch's own (the jobs file, a
        summary table) that no case may write; ``output`` is one without being named.

    Returns
    -------
    list of dict
        One record per case, in submission order: ``{"case", "ok", "command", "result",
        "notes", "seconds"}``, or ``{"case", "ok": false, "command", "error", "notes"}``.

    Raises
    ------
    TrihydroError
        When any case is invalid (all of them listed, by case name, before anything runs).
    """
    cases = [Case.from_dict(c) for c in cases]
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise TrihydroError("case names must be unique; repeated: %s" % ", ".join(dup))
    runner_name, mod = _resolve_runner(runner)
    errors = mod.validate(cases, others=_own_files(output, others))
    if errors:
        raise TrihydroError("%d problem%s in the cases, nothing was run:\n  %s" % (
            len(errors), "" if len(errors) == 1 else "s", "\n  ".join(errors)))
    if output is not None:
        target = os.path.realpath(output)
        for c in cases:
            if target in (os.path.realpath(p) for p in mod.inputs(c)):
                raise TrihydroError("%s: that is an input of case \"%s\"; the results need a "
                                    "file of their own" % (output, c.name))
    results = Results(output, resume=resume, cases=cases)
    todo = [c for c in cases if not results.done(c.name)]
    total = len(cases)
    done = [total - len(todo)]

    def finished(rec):
        results.add(rec)
        done[0] += 1
        if progress:
            progress(done[0], total)

    try:
        if todo:
            t = {} if timings is None else timings
            if executor is None:
                _run_local(todo, mod, runner_name, workers or os.cpu_count() or 1, finished,
                           t)
            else:
                _run_on(executor, todo, mod, runner_name, finished,
                        dask_bar=progress is not None and sys.stderr.isatty(), timings=t,
                        chunk=chunk)
    finally:
        results.close(names)
    return [results.records[n] for n in names if n in results.records]


def map_body(fn, body, items, executor=None, workers=None, progress=None):
    """``[fn(body, item) for item in items]``, in parallel, with the body shipped once.

    The sweeps of the other commands (the cases of ``damage``, the displacements of
    ``limiting-kg``) are pure functions of one body and an item; this runs them on the
    process pool or on Dask, with the body's payload sent to each worker once and built
    there once (:func:`.worker.body_for`).

    Parameters
    ----------
    fn : callable
        A module-level function ``fn(body, item)`` (it is pickled by reference).
    body : trihydro.hydro.body.Body
    items : sequence
        Picklable.
    executor : concurrent.futures.Executor, optional
        Default a process pool of ``workers`` processes (default the core count).
    progress : callable, optional
        ``progress(done, total)``.

    Returns
    -------
    list
        In the order of ``items``. The first item whose call raised re-raises here.
    """
    items = list(items)
    digest, blob = _worker.pack_body(body)
    own = executor is None
    scratch = None
    if own:
        scratch = tempfile.mkdtemp(prefix="trihydro-map-")
        path = os.path.join(scratch, digest + ".payload")
        with open(path, "wb") as fh:
            fh.write(blob)
        blob = path
        executor = cf.ProcessPoolExecutor(max_workers=min(workers or os.cpu_count() or 1,
                                                          max(1, len(items))),
                                          initializer=_worker.die_with_parent)
    elif getattr(executor, "_client", None) is not None:
        blob = executor._client.scatter(blob, broadcast=False)
    try:
        futures = [executor.submit(_worker.apply_task, fn, digest, blob, it) for it in items]
        done = 0
        for _ in cf.as_completed(futures):
            done += 1
            if progress:
                progress(done, len(items))
        return [f.result() for f in futures]
    finally:
        if own:
            executor.shutdown()
            shutil.rmtree(scratch, ignore_errors=True)


def validate(cases, runner=None, output=None, others=()):
    """Every problem of every case (an empty list when all can run); ``output`` and
    ``others`` as for :func:`run`."""
    return _resolve_runner(runner)[1].validate([Case.from_dict(c) for c in cases],
                                               others=_own_files(output, others))


def _own_files(output, others):
    """The batch's own files, ``(description, path)``, that no case may write."""
    return ([("the batch's -o", output)] if output is not None else []) + list(others)


def command_lines(cases, runner=None):
    """The command line of each case (after :func:`validate`)."""
    mod = _resolve_runner(runner)[1]
    return [mod.argv_of(Case.from_dict(c)) for c in cases]


def _input_files(mod, case):
    """``{option: (digest, basename, bytes)}`` of a case's input files."""
    import hashlib
    out = {}
    for opt, path in mod.input_files(case).items():
        with open(path, "rb") as fh:
            data = fh.read()
        out[opt] = (hashlib.sha256(data).hexdigest(), os.path.basename(path), data)
    return out


def _groups(todo, mod):
    groups = {}
    for c in todo:
        groups.setdefault(mod.model_key(c), []).append(c)
    return groups


CHUNK_MAX = 16


def _chunks(jobs, size):
    """Consecutive runs of at most ``size`` jobs of one model."""
    out, cur = [], []
    for job in jobs:
        if cur and (len(cur) == size or cur[-1][1]["key"] != job[1]["key"]):
            out.append(cur)
            cur = []
        cur.append(job)
    return out + [cur] if cur else out


def _run_on(executor, todo, mod, runner_name, finished, dask_bar=False, timings=None,
            chunk=None):
    """Any concurrent.futures executor: models loaded on it, payloads shipped with cases.

    A Dask ``ClientExecutor`` keeps each model's payload on the cluster (its load is a
    future the cases depend on), so it moves to each worker once.
    """
    client = getattr(executor, "_client", None)
    groups = _groups(todo, mod)
    t0 = time.perf_counter()
    loads = {}
    if client is not None:
        for key, cs in groups.items():
            loads[key] = client.submit(_worker.load_task, runner_name, cs[0].as_dict(),
                                       pure=False)
        meta = {key: client.submit(_meta_of, f, pure=False) for key, f in loads.items()}
        blobs = {key: client.submit(_blob_of, f, pure=False) for key, f in loads.items()}
        meta = {key: f.result() for key, f in meta.items()}
        # On as many workers as the model has cases (at most all), before the cases go
        # out: the scheduler places a task where its data is, so a payload held by one
        # worker would draw every case of its model there.
        nw = max(1, len(client.scheduler_info().get("workers", {})))
        by_n = {}
        for k, m in meta.items():
            if "error" not in m:
                by_n.setdefault(min(len(groups[k]), nw), []).append(blobs[k])
        for n, fs in by_n.items():
            if n > 1:
                client.replicate(fs, n=n)
    else:
        futs = {key: executor.submit(_worker.load_task, runner_name, cs[0].as_dict())
                for key, cs in groups.items()}
        loaded = {key: _result_or_error(f) for key, f in futs.items()}
        meta = {key: {k: v for k, v in d.items() if k != "blob"} for key, d in loaded.items()}
        blobs = {key: d.get("blob") for key, d in loaded.items()}
    t1 = time.perf_counter()
    jobs = _case_jobs(groups, meta, mod, finished)
    if chunk is None:
        chunk = 1
        if client is not None:
            nw = max(1, len(client.scheduler_info().get("workers", {})))
            most = max((len(cs) for cs in groups.values()), default=1)
            chunk = max(1, min(CHUNK_MAX, most // (4 * nw)))
    futures = {}
    for part in _chunks(jobs, max(1, int(chunk))):
        m = part[0][1]
        if len(part) == 1:
            c, _, files = part[0]
            f = executor.submit(_worker.run_task, runner_name, c.as_dict(), m["digest"],
                                blobs[m["key"]], files)
        else:
            f = executor.submit(_worker.run_tasks, runner_name,
                                [c.as_dict() for c, _, _ in part], m["digest"],
                                blobs[m["key"]], [files for _, _, files in part])
        futures[f] = ([c for c, _, _ in part], m.get("notes", []))
    if client is not None and dask_bar:
        from .executors import dask_progress
        dask_progress(executor._futures)          # distributed's own bar, for Dask
    for f in cf.as_completed(futures):
        cs, notes = futures[f]
        for rec in _records_or_failures(f, cs):
            finished(_merge(rec, notes))
    if timings is not None:
        timings.update(models=len(groups), load=t1 - t0, cases=time.perf_counter() - t1)


def _case_jobs(groups, meta, mod, finished):
    """``[(case, model meta, input files)]`` of the cases that can run; the others (their
    model did not load, an input file cannot be read) are finished as failures."""
    jobs = []
    for key, cs in groups.items():
        m = dict(meta[key], key=key)
        for c in cs:
            if "error" in m:
                finished(_failure(c, m["error"]))
                continue
            try:
                files = _input_files(mod, c)
            except OSError as exc:
                finished(_failure(c, "cannot read an input file (%s)" % exc))
                continue
            jobs.append((c, m, files))
    return jobs


def _meta_of(d):
    return {k: v for k, v in d.items() if k != "blob"}


def _blob_of(d):
    return d.get("blob")


def _result_or_error(f):
    try:
        return f.result()
    except Exception as exc:
        return {"error": _died(exc)}


def _records_or_failures(f, cases):
    """The records of a task of one or more cases; each case failed if the task died."""
    try:
        out = f.result()
    except Exception as exc:
        return [_failure(c, _died(exc)) for c in cases]
    return out if isinstance(out, list) else [out]


def _died(exc):
    name = type(exc).__name__
    if name in ("BrokenProcessPool", "KilledWorker"):
        return DIED + " [%s]" % name
    return "internal error (%s: %s)" % (name, exc)


def _merge(record, load_notes):
    if load_notes:
        record["notes"] = list(load_notes) + [n for n in record.get("notes", [])
                                              if n not in load_notes]
    return record


def _run_local(todo, mod, runner_name, workers, finished, timings=None):
    """The standard library's process pool, with payloads in a scratch folder.

    Each model is loaded once (in the pool), its payload written to a file named by its
    hash, and every case carries only that name: a worker reads each model once. A worker
    that dies breaks the pool; the cases in flight then (those whose marker files remain)
    are run again one by one, each in a pool of its own, so the one that kills its worker
    is marked failed and the others are saved; every other case goes to a new pool.
    """
    from concurrent.futures.process import BrokenProcessPool

    scratch = tempfile.mkdtemp(prefix="trihydro-batch-")
    t0 = time.perf_counter()
    try:
        groups = _groups(todo, mod)
        meta = {}
        with cf.ProcessPoolExecutor(max_workers=min(workers, max(1, len(groups))),
                                    initializer=_worker.die_with_parent) as pool:
            futs = {key: pool.submit(_worker.load_task, runner_name, cs[0].as_dict())
                    for key, cs in groups.items()}
            for key, f in futs.items():
                d = _result_or_error(f)
                if "blob" in d:
                    path = os.path.join(scratch, d["digest"] + ".payload")
                    with open(path, "wb") as fh:
                        fh.write(d.pop("blob"))
                    d["path"] = path
                meta[key] = d
        jobs = _case_jobs(groups, meta, mod, finished)
        t1 = time.perf_counter()
        markers = os.path.join(scratch, "running")
        os.makedirs(markers)
        while jobs:
            broken = []
            with cf.ProcessPoolExecutor(max_workers=min(workers, len(jobs)),
                                        initializer=_worker.die_with_parent) as pool:
                futures = {}
                for i, (c, m, files) in enumerate(jobs):
                    marker = os.path.join(markers, "%d" % i)
                    f = pool.submit(_worker.run_task, runner_name, c.as_dict(), m["digest"],
                                    m["path"], files, marker)
                    futures[f] = (i, c, m)
                for f in cf.as_completed(futures):
                    i, c, m = futures[f]
                    try:
                        rec = f.result()
                    except BrokenProcessPool:
                        broken.append(i)
                        continue
                    except Exception as exc:
                        rec = _failure(c, _died(exc))
                    finished(_merge(rec, m.get("notes", [])))
            if not broken:
                break
            in_flight = {int(n) for n in os.listdir(markers)}
            for n in os.listdir(markers):
                os.remove(os.path.join(markers, n))
            suspects = [jobs[i] for i in broken if i in in_flight]
            for c, m, files in suspects:
                finished(_merge(_isolated(runner_name, c, m, files), m.get("notes", [])))
            jobs = [jobs[i] for i in broken if i not in in_flight]
        if timings is not None:
            timings.update(models=len(groups), load=t1 - t0, cases=time.perf_counter() - t1)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _isolated(runner_name, c, m, files):
    """One case in a pool of its own: its record, or the failure of a worker that died."""
    from concurrent.futures.process import BrokenProcessPool
    with cf.ProcessPoolExecutor(max_workers=1, initializer=_worker.die_with_parent) as pool:
        f = pool.submit(_worker.run_task, runner_name, c.as_dict(), m["digest"], m["path"],
                        files)
        try:
            return f.result()
        except BrokenProcessPool:
            return _failure(c, DIED)
        except Exception as exc:
            return _failure(c, _died(exc))


def print_progress_bar(total, desc="cases"):
    """A tqdm bar on standard error (silent when it is not a terminal): ``(update, close)``."""
    try:
        from tqdm import tqdm
    except ImportError:
        return (lambda done, total: None), (lambda: None)
    bar = tqdm(total=total, desc=desc, disable=None, leave=False, file=sys.stderr)
    state = [0]

    def update(done, total):
        bar.update(done - state[0])
        state[0] = done

    return update, bar.close
