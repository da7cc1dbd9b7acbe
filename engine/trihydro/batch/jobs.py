"""Jobs files: the cases of a batch, explicit and swept.

A jobs file is TOML (or JSON) with three optional tables::

    [defaults]                    # any option of the command, by its long name
    command = "gz"
    heel = "0:60:2.5"

    [[case]]                      # explicit cases
    name = "lightship"
    model = "samples/trimaran.3dm"
    mass = 1400
    cog = "35.78,0,7.5"

    [sweep]                       # a cartesian product, expanded into cases
    model = ["samples/trimaran.3dm", "samples/wigley.3dm"]
    loading = ["a.toml", "b.toml"]

Each case is ``defaults`` updated by its own keys. A sweep is the cartesian product of its
list values (a scalar is a list of one), each combination updated over ``defaults``; its
cases are named from the swept values (``name = "{model}-{loading}"`` sets the pattern,
with each path reduced to its stem). Relative paths are relative to the jobs file.
"""
from __future__ import annotations

import itertools
import json
import os
import re

from ..datafile import read_data
from ..errors import TrihydroError

#: Keys of a case that are not command options (``params``: the varied parameters of a
#: study, kept with the case and in the summary, never passed to the command).
CASE_KEYS = ("name", "command", "params")
#: The largest number of cases a jobs file may expand to (a typo in a sweep can ask for
#: millions); ``max_cases`` overrides it.
MAX_CASES = 1_000_000


class Case:
    """One case of a batch: a command and its options.

    Parameters
    ----------
    name : str
        Unique in the batch; the key of its result record.
    command : str
        A ``trihydro`` command (``hydrostatics``, ``equilibrium``, ``gz``, ``kn``,
        ``criteria``, ...).
    options : dict
        The command's options by long name (``model`` is the positional MODEL); values
        are strings, numbers, booleans (flags) or lists (repeated options).
    base : str, optional
        Folder that relative paths are relative to.
    params : dict, optional
        The study's parameters of this case (a variant's beam, say): in the summary table,
        never passed to the command.
    """

    __slots__ = ("name", "command", "options", "base", "params")

    def __init__(self, name, command, options, base=None, params=None):
        self.name = str(name)
        self.command = str(command)
        self.options = dict(options)
        self.base = base
        self.params = dict(params or {})

    def as_dict(self):
        return {"name": self.name, "command": self.command, "options": dict(self.options),
                "base": self.base, "params": dict(self.params)}

    @classmethod
    def from_dict(cls, d):
        if isinstance(d, Case):
            return d
        if not isinstance(d, dict):
            raise TrihydroError("a case must be a mapping with \"name\", \"command\" and "
                                "options (got %s)" % type(d).__name__)
        d = dict(d)
        opts = dict(d.pop("options", {}) or {})
        name = d.pop("name", None)
        command = d.pop("command", None)
        base = d.pop("base", None)
        params = d.pop("params", None)
        opts.update(d)
        if not name:
            raise TrihydroError("a case needs a \"name\" (got %r)" % (opts,))
        if not command:
            raise TrihydroError('case "%s": no "command" (give it in the case or in '
                                '[defaults])' % name)
        return cls(name, command, opts, base, params)

    def __repr__(self):
        return "Case(%r, %r, %r)" % (self.name, self.command, self.options)


def read_jobs(path):
    """Read a jobs file (``.toml`` or ``.json``) into its list of :class:`Case`.

    Parameters
    ----------
    path : str

    Returns
    -------
    list of Case

    Raises
    ------
    TrihydroError
        A file that cannot be read, a syntax error (with its line), or a table that does
        not describe cases.
    """
    path = os.fspath(path)
    data, name = read_data(path, "jobs file")[:2]
    return expand_jobs(data, source=name, base=os.path.dirname(os.path.abspath(path)))


def _stem(v):
    s = str(v)
    if os.sep in s or "/" in s or re.search(r"\.[A-Za-z0-9]{2,5}$", s):
        s = os.path.splitext(os.path.basename(s))[0]
    return s


def expand_jobs(data, source="jobs", base=None, max_cases=MAX_CASES):
    """Expand a jobs mapping (``defaults``, ``case``, ``sweep``) into cases.

    Parameters
    ----------
    data : dict
        The parsed jobs file.
    source : str
        For messages.
    base : str, optional
        Folder for relative paths.
    max_cases : int
        Refuse a file that expands to more cases (checked before expanding).

    Returns
    -------
    list of Case
        Explicit cases first, then the sweep's in product order (the last key varies
        fastest).
    """
    if not isinstance(data, dict):
        raise TrihydroError("%s: a jobs file is a table with [defaults], [[case]] and "
                            "[sweep]" % source)
    unknown = sorted(set(data) - {"defaults", "case", "sweep"})
    if unknown:
        raise TrihydroError("%s: unknown table(s) %s (a jobs file has [defaults], [[case]] "
                            "and [sweep])" % (source, ", ".join(repr(u) for u in unknown)))
    defaults = data.get("defaults", {})
    if not isinstance(defaults, dict):
        raise TrihydroError("%s: [defaults] must be a table" % source)
    explicit = data.get("case", [])
    if isinstance(explicit, dict):
        explicit = [explicit]
    if not isinstance(explicit, list) or not all(isinstance(c, dict) for c in explicit):
        raise TrihydroError("%s: [[case]] must be an array of tables" % source)
    sweep = data.get("sweep", {})
    if not isinstance(sweep, dict):
        raise TrihydroError("%s: [sweep] must be a table" % source)

    cases = []
    for i, c in enumerate(explicit):
        opts = dict(defaults)
        opts.update(c)
        if not c.get("name"):
            raise TrihydroError("%s: case %d has no \"name\"" % (source, i + 1))
        cases.append(_make(opts, source, base))

    if sweep:
        pattern = sweep.get("name")
        axes = [(k, v if isinstance(v, list) else [v]) for k, v in sweep.items() if k != "name"]
        for k, v in axes:
            if not v:
                raise TrihydroError("%s: [sweep] %s is an empty list" % (source, k))
        count = 1
        for _, v in axes:
            count *= len(v)
        if count + len(cases) > max_cases:
            raise TrihydroError("%s: the jobs expand to %d cases, more than the limit of %d"
                                % (source, count + len(cases), max_cases))
        varying = [k for k, v in axes if len(v) > 1] or [k for k, _ in axes]
        for n, combo in enumerate(itertools.product(*[v for _, v in axes])):
            opts = dict(defaults)
            values = dict(zip([k for k, _ in axes], combo))
            opts.update(values)
            if pattern:
                try:
                    opts["name"] = str(pattern).format(
                        n=n + 1, **{k: _stem(v) for k, v in values.items()})
                except (KeyError, IndexError, ValueError) as exc:
                    raise TrihydroError("%s: [sweep] name pattern %r: %s"
                                        % (source, pattern, exc)) from None
            else:
                opts["name"] = "-".join("%s=%s" % (k, _stem(values[k])) for k in varying)
            cases.append(_make(opts, source, base))

    if not cases:
        raise TrihydroError("%s: no cases (give [[case]] tables or a [sweep])" % source)
    seen = {}
    for c in cases:
        seen.setdefault(c.name, 0)
        seen[c.name] += 1
    dup = [n for n, k in seen.items() if k > 1]
    if dup:
        raise TrihydroError("%s: case names must be unique; repeated: %s"
                            % (source, ", ".join(dup[:10]) + (" ..." if len(dup) > 10 else "")))
    return cases


def _make(opts, source, base):
    opts = dict(opts)
    name = opts.pop("name")
    command = opts.pop("command", None)
    params = opts.pop("params", None)
    if not command:
        raise TrihydroError('%s: case "%s" has no command (give `command` in the case or '
                            'in [defaults])' % (source, name))
    if params is not None and not isinstance(params, dict):
        raise TrihydroError('%s: case "%s": params must be a table' % (source, name))
    return Case(name, command, opts, base, params)


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if v != v or v in (float("inf"), float("-inf")):
            raise TrihydroError("a jobs file cannot hold %r" % v)
        return repr(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join("%s = %s" % (_toml_key(k), _toml_value(x))
                               for k, x in v.items()) + "}"
    return json.dumps(str(v), ensure_ascii=False)   # a TOML basic string is JSON's


def _toml_key(k):
    k = str(k)
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else json.dumps(k, ensure_ascii=False)


def jobs_text(cases, defaults=None):
    """A jobs file (TOML) of explicit cases: the inverse of :func:`expand_jobs`.

    Parameters
    ----------
    cases : list of Case or dict
    defaults : dict, optional
        Written as ``[defaults]``.

    Returns
    -------
    str
    """
    out = []
    if defaults:
        out.append("[defaults]")
        out += ["%s = %s" % (_toml_key(k), _toml_value(v)) for k, v in defaults.items()]
        out.append("")
    for c in cases:
        c = Case.from_dict(c) if not isinstance(c, Case) else c
        out.append("[[case]]")
        out.append("name = %s" % _toml_value(c.name))
        out.append("command = %s" % _toml_value(c.command))
        out += ["%s = %s" % (_toml_key(k), _toml_value(v)) for k, v in c.options.items()]
        if c.params:
            out.append("params = %s" % _toml_value(c.params))
        out.append("")
    return "\n".join(out)


def write_variants(folder, variants, command="gz", options=None):
    """Write a hull-form study: each variant's payload and the jobs file that runs them.

    Parameters
    ----------
    folder : str
        Created if missing; gets ``<name>.json`` per variant and ``jobs.toml``.
    variants : list of (name, payload, params)
        ``payload`` is the CAD ↔ engine JSON payload (``{"units", "components", ...}``),
        ``params`` a dict of the variant's parameters (or None).
    command : str
        The command every case runs (``gz``, ``criteria``, ``hydrostatics``, ...).
    options : dict, optional
        The command's options for every case (engine units: m, t).

    Returns
    -------
    (str, list of Case)
        The jobs file's path and its cases.
    """
    from ..fileio import write_output
    if not variants:
        raise TrihydroError("no variants to write")
    folder = os.fspath(folder)
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise TrihydroError("%s: cannot make the folder (%s)" % (folder, exc.strerror)) from None
    seen = {}
    for name, _, _ in variants:
        name = str(name)
        if name in seen:
            raise TrihydroError("variant names must be unique; %r is repeated" % name)
        if name.casefold() in seen.values():
            # One file on NTFS and APFS: the second payload would replace the first.
            other = [k for k, v in seen.items() if v == name.casefold()][0]
            raise TrihydroError("variant names %r and %r differ only in case: their payload "
                                "files would be one file on Windows and macOS; give names "
                                "that differ in more than case" % (other, name))
        seen[name] = name.casefold()
        if not re.fullmatch(r"[\w.+-]+", name):
            raise TrihydroError("variant name %r: use letters, digits and . _ + - (it names "
                                "a file)" % name)
    cases = []
    for name, payload, params in variants:
        name = str(name)
        fname = name + ".json"
        write_output(os.path.join(folder, fname), json.dumps(payload, allow_nan=False))
        opts = dict(options or {})
        opts["model"] = fname
        cases.append(Case(name, command, opts, params=params))
    path = os.path.join(folder, "jobs.toml")
    write_output(path, "# trihydro batch %s -o results.jsonl --summary summary.csv\n\n"
                 % "jobs.toml" + jobs_text(cases))
    return path, cases
