"""``trihydro batch``: many cases of any command, on this machine or a Dask cluster.

The cases run through the batch layer (:mod:`trihydro.batch`), which reaches the commands
through :mod:`.jobs`.
"""
from __future__ import annotations

import json
import sys

from ..errors import TrihydroError
from .args import count, number


def check_workers(workers):
    """At most :data:`trihydro.limits.MAX_WORKERS` worker processes."""
    from ..limits import MAX_WORKERS
    if workers is not None and workers > MAX_WORKERS:
        raise TrihydroError("--workers %d: more than %d worker processes (each loads the "
                            "model); give at most %d" % (workers, MAX_WORKERS, MAX_WORKERS))

def cmd_batch(args):
    from ..batch import command_lines, executors, read_jobs, run, summary, validate
    from ..batch.runner import print_progress_bar

    cases = read_jobs(args.jobs)
    if args.workers is not None and args.workers < 1:
        raise TrihydroError("--workers must be at least 1 (got %d)" % args.workers)
    check_workers(args.workers)
    from ..fileio import check_output
    out = None if args.output in (None, "-") else args.output
    if args.resume and out is None:
        raise TrihydroError("--resume needs -o FILE (the results of the earlier run)")
    # Output paths are checked before any case runs, not after the last one (the cases'
    # own inputs are checked by the runner).
    jobs = [("jobs file", args.jobs)]
    if out is not None:
        check_output(out, "-o", inputs=jobs)
    for path in args.summary or []:
        summary.check(path, inputs=jobs + ([("results file", out)] if out else []))
    own = [("the jobs file", args.jobs)] + [("the batch's --summary", p)
                                            for p in args.summary or []]
    if args.list:
        errors = validate(cases, output=out, others=own)
        if not errors:
            for c, argv in zip(cases, command_lines(cases)):
                print("%s\t%s" % (c.name, " ".join(argv)))
        if errors:
            raise TrihydroError("%d problem%s in the cases:\n  %s" % (
                len(errors), "" if len(errors) == 1 else "s", "\n  ".join(errors)))
        return 0
    # tqdm for the process pool; on Dask, distributed's own bar (see batch.executors).
    update, close = (print_progress_bar(len(cases)) if args.scheduler is None
                     else (lambda done, total: None, lambda: None))
    timings = {}
    with executors.make(args.scheduler, args.workers, timeout=args.timeout) as ex:
        try:
            records = run(cases, executor=ex.executor, output=out, resume=args.resume,
                          workers=args.workers, progress=update, timings=timings,
                          chunk=args.chunk, others=own)
        finally:
            close()
    if out is None:
        for rec in records:
            sys.stdout.write(json.dumps(rec, allow_nan=False) + "\n")
    failed = [r for r in records if not r.get("ok")]
    for path in args.summary or []:
        summary.write(records, path, cases)
        print("trihydro: wrote %s" % path, file=sys.stderr)
    if timings:
        print("trihydro: loaded %d model%s in %.2f s, ran the cases in %.2f s" % (
            timings["models"], "" if timings["models"] == 1 else "s", timings["load"],
            timings["cases"]), file=sys.stderr)
    print("trihydro: %d case%s, %d ok, %d failed%s" % (
        len(records), "" if len(records) == 1 else "s", len(records) - len(failed),
        len(failed), (" (wrote %s)" % out) if out else ""), file=sys.stderr)
    for r in failed[:20]:
        print('trihydro: case "%s" failed: %s' % (r["case"], r.get("error")), file=sys.stderr)
    return 1 if failed else 0


def register(sub):
    p = sub.add_parser(
        "batch", help="run many cases of any command (a jobs file), in parallel",
        description="Run the cases of a jobs file (TOML/JSON: [defaults], [[case]], "
                    "[sweep]) with the standard library's process pool on this machine, or "
                    "on a Dask cluster. Each case's options are exactly the command's; all "
                    "cases are checked before any runs. The results are JSON lines, one per "
                    "case in submission order: {case, ok, command, result, notes, seconds} "
                    "or {case, ok: false, error}. The exit status is 1 when any case failed.")
    p.add_argument("jobs", metavar="JOBS", help="the jobs file (.toml or .json)")
    p.add_argument("-o", "--output", metavar="FILE.jsonl", default=None,
                   help="results file (JSON lines; default standard output)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes (default the core count)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS|local-dask",
                   help="run on Dask: 'local-dask' starts a LocalCluster of --workers "
                        "processes, tcp://host:8786 attaches to a running scheduler "
                        "(needs trihydro[dask], Python >= 3.10)")
    p.add_argument("--chunk", type=count, default=None, metavar="N",
                   help="cases of one model per Dask task (default: a model's cases / "
                        "(4 x workers), 1 to 16); the process pool runs one case a task")
    p.add_argument("--timeout", type=number, default=10.0, metavar="S",
                   help="seconds to wait for a Dask scheduler (default 10)")
    p.add_argument("--resume", action="store_true",
                   help="skip the cases already in -o FILE (after a killed batch)")
    p.add_argument("--summary", action="append", metavar="FILE.csv|FILE.parquet",
                   help="also write a table of every case's headline figures (repeatable; "
                        "Parquet needs trihydro[parquet])")
    p.add_argument("--list", action="store_true",
                   help="check the cases and list their command lines; run nothing")
    p.set_defaults(func=cmd_batch)
