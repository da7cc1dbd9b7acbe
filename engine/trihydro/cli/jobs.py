"""The batch layer's *command runner* (see :mod:`trihydro.batch.runner`).

A case is a command and its options, exactly the CLI's, so the CLI's own parser validates
them and the command's own handler computes the result, with its JSON output as the
record's ``result``. The batch layer reaches this module by its import path
(``trihydro.cli.jobs``) and never imports the CLI.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import threading
import time

from ..errors import TrihydroError, captured

#: Options the batch sets itself (the record is the output).
RESERVED = ("format", "output")
#: Options that are files written by the case, not read (never shipped).
OUTPUT_FILES = ("output", "plot", "results")
#: ... and folders it writes in (``compare --plot DIR``).
OUTPUT_FOLDERS = ("plot_dir",)

_PARSER = []
#: The commands print to the process's standard output and log to its logger: cases that
#: share a process (a thread pool, a Dask worker with threads) take turns.
_LOCK = threading.Lock()


class _ArgError(Exception):
    pass


def _raise(message):
    raise _ArgError(message)


def _parser():
    """The CLI's parser, built once per process, with errors raised instead of exiting."""
    if not _PARSER:
        from .main import build_parser
        p = build_parser()
        p.error = _raise
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sp in action.choices.values():
                    sp.error = _raise
        _PARSER.append(p)
    return _PARSER[0]


def _subparser(command):
    p = _parser()
    for action in p._actions:
        if isinstance(action, argparse._SubParsersAction):
            if command == "batch":
                raise _ArgError("a case cannot be a batch (give its cases in this jobs "
                                "file)")
            if command in action.choices:
                return action.choices[command]
            known = sorted(c for c in action.choices if c not in ("run", "batch"))
            raise _ArgError("unknown command %r (one of: %s)" % (command, ", ".join(known)))
    raise _ArgError("no commands")  # pragma: no cover


def _actions(command):
    return {a.dest: a for a in _subparser(command)._actions}


def _path(case, value):
    value = os.path.expanduser(str(value))
    if case.base and not os.path.isabs(value):
        return os.path.join(case.base, value)
    return value


def argv_of(case):
    """The command line of a case: ``[command, MODEL, --option value, ...]``.

    Options are the command's long names, with ``_`` or ``-``. ``true`` is a flag,
    ``false`` leaves it out (or gives ``--no-NAME`` where the command has one); a list is
    the option repeated where it may repeat, else its items joined by commas (``cog =
    [35.78, 0, 7.5]``). Relative file paths are taken from the jobs file's folder.
    """
    actions = _actions(case.command)
    opts = dict(case.options)
    if "model" not in opts:
        raise _ArgError("no model")
    argv = [case.command, _path(case, opts.pop("model"))]
    for a in _positionals(actions):
        # compare's THEIRS: a file, or a list of them, under the argument's own name.
        if a.dest not in opts:
            raise _ArgError("no %s (the %s of %s)" % (a.dest, a.metavar or a.dest.upper(),
                                                       case.command))
        value = opts.pop(a.dest)
        _scalar_or_list(a.dest, value)
        argv += [_path(case, v) for v in (value if isinstance(value, list) else [value])]
    by_flag = {}
    for a in actions.values():
        for s in a.option_strings:
            by_flag[s] = a
    for key, value in opts.items():
        flag = "--" + str(key).replace("_", "-")
        if (key in RESERVED or key.replace("-", "_") in RESERVED) and not _product(actions,
                                                                                   key):
            raise _ArgError("option %r is set by the batch (each case's JSON output is "
                            "its record)" % key)
        action = by_flag.get(flag)
        if action is None:
            raise _ArgError("unknown option %r for %s" % (key, case.command))
        _scalar_or_list(key, value)
        if isinstance(value, bool):
            if action.nargs == 0:
                if value:
                    argv.append(flag)
                elif "--no-" + flag[2:] in by_flag:
                    argv.append("--no-" + flag[2:])
                continue
            argv += [flag, "true" if value else "false"]
            continue
        if isinstance(value, list):
            if isinstance(action, argparse._AppendAction):
                for v in value:
                    argv.append("%s=%s" % (flag, _value(case, action, v)))
            else:
                argv.append("%s=%s" % (flag, ",".join(_text(v) for v in value)))
            continue
        argv.append("%s=%s" % (flag, _value(case, action, value)))
    return argv


def _scalar_or_list(key, value):
    """Refuse a TOML/JSON table as an option's value (or an item of its list): it has no
    command-line form (its Python text, ``{'a': 1}``, would reach the command)."""
    for v in (value if isinstance(value, list) else [value]):
        if isinstance(v, (dict, list)) and (v is not value or isinstance(v, dict)):
            raise _ArgError("option %r = %s: a %s is no option value (give a number, a "
                            "string, true or false, or a list of numbers or strings)"
                            % (key, json.dumps(value)[:60],
                               "table" if isinstance(v, dict) else "list in a list"))


def _positionals(actions):
    """The command's positional arguments after its model (compare's ``theirs``)."""
    return [a for a in actions.values() if not a.option_strings
            and a.dest not in ("model", "help", "command")]


def _product(actions, key):
    """``output`` of a command whose product is that file (``report -o``, ``draw -o``,
    required), not a copy of its JSON: the case names it, as its ``plot``."""
    a = actions.get("output")
    return key == "output" and a is not None and a.required


def _must_be_file(action):
    """``--x FILE``: the value must name a file (``FILE|NAME`` may name something else)."""
    return (isinstance(action.metavar, str) and action.metavar.startswith("FILE")
            and "|" not in action.metavar and action.dest not in OUTPUT_FILES)


def _value(case, action, v):
    """An option's value on the command line: a file's path taken from the jobs file's
    folder (an input, or a file or folder the case writes), anything else as it is."""
    if isinstance(v, str) and (action.dest in OUTPUT_FILES + OUTPUT_FOLDERS
                               or _must_be_file(action) or os.path.isfile(_path(case, v))):
        return v if v == "-" else _path(case, v)
    return _text(v)


def _text(v):
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _parse(case, extra=()):
    argv = argv_of(case) + list(extra)
    return _parser().parse_args(argv)


def validate(cases, others=()):
    """Every problem of every case, by case name (nothing runs while one remains).

    Checks the command, every option against the command's own parser, and the model
    and input files; a missing model is reported once, with the cases that use it. Then
    the files the cases write, against each other, every case's inputs and ``others``.

    Parameters
    ----------
    cases : list of Case
    others : iterable of (str, str)
        ``(description, path)`` of the batch's own files (its results, its summary, the
        jobs file), which no case may write.
    """
    errors = []
    missing = {}
    parsed = []
    for c in cases:
        try:
            args = _parse(c)
        except _ArgError as exc:
            errors.append('case "%s": %s' % (c.name, exc))
            continue
        if not os.path.isfile(args.model):
            missing.setdefault(args.model, []).append(c.name)
        ok = True
        try:
            from .common import check_outputs
            check_outputs(args)        # a --plot of an unknown format, an unwritable folder
        except TrihydroError as exc:
            errors.append('case "%s": %s' % (c.name, exc))
            ok = False
        try:
            parsed.append((c, [args.model] + list(input_files(c).values()),
                           _outputs_of(args)))
            if ok and os.path.isfile(args.model):
                _dry_run(c)            # the command's own checks before it loads the model
        except TrihydroError as exc:
            errors.append('case "%s": %s' % (c.name, exc))
    for model, names in missing.items():
        shown = ", ".join(names[:8]) + (" and %d more" % (len(names) - 8) if len(names) > 8
                                        else "")
        errors.append("model %s: no such file (case%s %s)"
                      % (model, "" if len(names) == 1 else "s", shown))
    return errors + _collisions(parsed, others)


class _ModelReached(BaseException):
    """The dry run of a case got to its model: every check before it passed (not an
    Exception, so that no handler of the command takes it for its own)."""


class _NoModel:
    """The body of a dry run: the first use of it (by ``load_model``) ends the run."""

    def __getattr__(self, name):
        raise _ModelReached()


def _dry_run(case):
    """Run the case's command up to its model: the checks it makes before any work (its
    options together, their values, its input files) are the batch's, word for word."""
    args = _parse(case, ["--format", "json"] if "format" in _actions(case.command) else [])
    args._body = _NoModel()
    with _LOCK, _as_run(args):
        try:
            args.func(args)
        except _ModelReached:
            pass


def _outputs_of(args):
    """``[(option, path)]`` of the files a parsed case writes."""
    from .common import OUTPUT_ARGUMENTS
    out = [(opt, getattr(args, name)) for name, opt in OUTPUT_ARGUMENTS
           if isinstance(getattr(args, name, None), str) and getattr(args, name) != "-"]
    if isinstance(getattr(args, "plot_dir", None), str):     # compare --plot DIR
        from ..io.theirs.common import QUANTITIES
        out += [("--plot", os.path.join(args.plot_dir, "compare_%s.png" % q))
                for q in QUANTITIES]
    return out


def outputs(case):
    """``[(option, path)]`` of the files a case writes (its plot, its booklet...)."""
    return _outputs_of(_parse(case))


def _collisions(parsed, others):
    """Two cases writing one file, or a case writing the batch's own file or an input of
    another case: each would silently overwrite the other (a case's own outputs and
    inputs are checked by :func:`.common.check_outputs`)."""
    def key(path):
        return os.path.normcase(os.path.realpath(path))
    others = [(d, p) for d, p in others if isinstance(p, str) and p != "-"]
    errors = []
    written = {}
    for c, _, outs in parsed:
        for opt, path in outs:
            k = key(path)
            hit = written.get(k)
            if hit is not None and hit[0] != c.name:
                errors.append('case "%s": %s %s is also the %s of case "%s": give each '
                              'case a file of its own' % (c.name, opt, path, hit[1],
                                                          hit[0]))
            elif hit is None:
                written[k] = (c.name, opt)
            for desc, other in others:
                if k == key(other):
                    errors.append('case "%s": %s %s is also %s: give the case a file of '
                                  'its own' % (c.name, opt, path, desc))
    for c, ins, _ in parsed:
        for path in ins:
            hit = written.get(key(path))
            if hit is not None and hit[0] != c.name:
                errors.append('case "%s": %s %s is an input of case "%s": refusing to '
                              'write over an input' % (hit[0], hit[1], path, c.name))
    return errors


def _reading_dests():
    from .args import add_model_arguments
    p = argparse.ArgumentParser(add_help=False)
    add_model_arguments(p)
    return sorted(a.dest for a in p._actions if a.dest not in ("model", "help", "no_cache"))


def model_key(case):
    """Cases with the same model file (and contents) and reading options share one load."""
    args = _parse(case)
    path = os.path.abspath(args.model)
    st = os.stat(path)
    return (path, st.st_size, st.st_mtime_ns,
            tuple((d, repr(getattr(args, d, None))) for d in _reading_dests()))


def input_files(case):
    """``{option: path}`` of the files a case reads besides its model.

    An option whose metavar is ``FILE`` must name a file (relative to the jobs file); any
    other option whose value names an existing file there is one too (``--criteria
    FILE|NAME`` with a file, say), and a value that names none is passed as it is.
    """
    actions = _actions(case.command)
    by_flag = {s: a for a in actions.values() for s in a.option_strings}
    by_flag.update({"--" + a.dest.replace("_", "-"): a for a in _positionals(actions)})
    out = {}
    for key, value in case.options.items():
        a = by_flag.get("--" + str(key).replace("_", "-"))
        if a is None or a.dest in OUTPUT_FILES or a.dest == "model":
            continue
        values = value if isinstance(value, list) else [value]
        for i, v in enumerate(values):
            if not isinstance(v, str):
                continue
            p = _path(case, v)
            if os.path.isfile(p):
                out["%s#%d" % (a.dest, i)] = p
            elif _must_be_file(a) or not a.option_strings:       # THEIRS: files
                raise TrihydroError("%s%s %s: no such file" % (
                    "--" if a.option_strings else "", a.dest.replace("_", "-"), v))
    return out


def inputs(case):
    """Every file a case reads: its model and its input files."""
    return [_path(case, case.options["model"])] + list(input_files(case).values())


def load(case):
    """The case's model, loaded as the command would load it: ``(body, notes)``."""
    from .common import load_model
    args = _parse(case)
    # The runner loads each model once per run and hands it to its cases itself; the cache
    # of loaded models (for commands run one after another) would only fill with bodies
    # of shipped copies and generated variants that no later command names.
    args.no_cache = True
    with captured() as notes:
        body = load_model(args)
    return body, list(dict.fromkeys([m for _, _, m in notes] + list(body.notes)))


def execute(case, body, files):
    """Run one case on a loaded body: its record.

    The command runs in this process with ``--format json``; its standard output is the
    record's ``result``, its notes (and any other line it writes to standard error) the
    record's ``notes``, and a non-zero exit status (``criteria --check``) its ``status``.
    """
    with _LOCK:
        return _execute(case, body, files)


def _execute(case, body, files):
    t0 = time.perf_counter()
    # A command without --format (report) writes its product to its own -o.
    args = _parse(case, ["--format", "json"] if "format" in _actions(case.command) else [])
    for key, path in files.items():          # the shipped copies, item by item
        dest, i = key.rsplit("#", 1)
        cur = getattr(args, dest)
        if isinstance(cur, list):
            cur[int(i)] = path
        else:
            setattr(args, dest, path)
    args._body = body
    with _as_run(args) as (notes, out, err):
        try:
            status = args.func(args)
        except TrihydroError as exc:
            return {"case": case.name, "ok": False, "command": case.command,
                    "error": str(exc), "notes": _collect(notes, err),
                    "seconds": time.perf_counter() - t0}
    text = out.getvalue()
    try:
        result = json.loads(text) if text.strip() else None
    except ValueError:
        result = {"text": text}
    if result is None and _product(_actions(case.command), "output"):
        result = {"output": args.output}          # the booklet it wrote
    rec = {"case": case.name, "ok": True, "command": case.command, "result": result,
           "notes": _collect(notes, err), "seconds": time.perf_counter() - t0}
    if isinstance(status, int) and status:
        rec["status"] = status
    return rec


@contextlib.contextmanager
def _as_run(args):
    """A command's run in this process: its limits, notes, standard output and error.
    Yields ``(notes, out, err)``: the captured log records and two StringIO."""
    from .common import LIMITS
    out, err = io.StringIO(), io.StringIO()
    saved = dict(LIMITS)
    # The case's own --max-points and --max-solves, as its command line would set them.
    LIMITS.update(points=getattr(args, "max_points", None),
                  solves=getattr(args, "max_solves", None))
    try:
        with captured() as notes, contextlib.redirect_stdout(out), \
                contextlib.redirect_stderr(err):
            yield notes, out, err
    finally:
        LIMITS.update(saved)


def _collect(notes, err):
    """The messages of the captured notes, then any other line of standard error."""
    lines = [message for _, _, message in notes]
    for line in err.getvalue().splitlines():
        line = line.strip()
        if line.startswith("trihydro: note: "):
            line = line[len("trihydro: note: "):]
        if line and line not in lines:
            lines.append(line)
    return lines
