"""The engine's layers: every import (at the top or inside a function) goes down, never up,
and no module imports itself round a cycle. Modules and classes stay small, or the README
says why.

The layers, lowest first (README, "Layout"); a subpackage may import only its own modules
and those of lower layers:

    errors, units, constants, limits, fileio, datafile, jsonable, _version (top-level leaf
    modules), data
    < geometry < hydro < stability < loading < damage < nurbs < rhino < io < service
    < plots < report < batch < cli

``trihydro/__init__.py`` is the facade: it resolves the public names lazily (PEP 562) and
imports only ``_version`` itself, so it counts as a leaf and its own imports are not edges.
"""
import ast
import functools
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PKG = os.path.join(ROOT, "engine", "trihydro")

LAYERS = [
    ("errors", "units", "constants", "limits", "fileio", "datafile", "jsonable", "_version",
     "data"),
    ("geometry",), ("hydro",), ("stability",), ("loading",), ("damage",), ("nurbs",),
    ("rhino",), ("io",), ("service",), ("plots",), ("report",), ("batch",), ("cli",),
]
RANK = {name: i for i, names in enumerate(LAYERS) for name in names}

#: Known imports that break the rule today: (importer, imported, why). Each is a bug to
#: fix, not a licence; the test fails when one is fixed and still listed, so this list
#: only shrinks. The goal is an empty list.
ALLOWED = set()

#: Known import cycles (each a set of modules), same rule: it only shrinks. Empty.
ALLOWED_CYCLES = []

MAX_MODULE_LINES = 800
MAX_CLASS_LINES = 300


def modules():
    """{dotted module name: path} of every module of the engine."""
    out = {}
    for folder, dirs, files in os.walk(PKG):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for f in sorted(files):
            if f.endswith(".py"):
                path = os.path.join(folder, f)
                rel = os.path.relpath(path, os.path.dirname(PKG))[:-3].split(os.sep)
                if rel[-1] == "__init__":
                    rel = rel[:-1]
                out[".".join(rel)] = path
    return out


MODULES = modules()


def _resolve(name, known):
    """The deepest known module of a dotted name (``a.b.c`` -> ``a.b`` if ``c`` is a
    function of module ``a.b``)."""
    parts = name.split(".")
    while parts:
        cand = ".".join(parts)
        if cand in known:
            return cand
        parts.pop()
    return None


@functools.lru_cache(maxsize=None)
def _source(path):
    """(text, syntax tree) of a file, parsed once for every test of this module."""
    src = open(path, encoding="utf-8").read()
    return src, ast.parse(src, path)


def imports(mod, path, known=MODULES):
    """The engine modules that ``mod`` imports anywhere in its file, as {name: line}."""
    tree = _source(path)[1]
    is_pkg = os.path.basename(path) == "__init__.py"
    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
    out = {}
    for node in ast.walk(tree):
        targets = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                up = base[:len(base) - (node.level - 1)] if node.level > 1 else base
                prefix = ".".join(up + ([node.module] if node.module else []))
            else:
                prefix = node.module or ""
            # "from pkg import name": name may be a submodule, else it is an attribute.
            targets = [prefix + "." + a.name for a in node.names] or [prefix]
        for t in targets:
            if not t.startswith("trihydro"):
                continue
            r = _resolve(t, known)
            if r is not None and r != mod:
                out.setdefault(r, node.lineno)
    return out


@functools.lru_cache(maxsize=None)
def graph():
    # The facade's lazy table is not an import edge (see the module docstring).
    return {m: ({} if m == "trihydro" else imports(m, p)) for m, p in MODULES.items()}


def layer(mod):
    """The layer name of a module: its subpackage, or the leaf module's own name."""
    parts = mod.split(".")
    return "_version" if len(parts) == 1 else parts[1]


def test_every_subpackage_has_a_layer():
    unknown = sorted({layer(m) for m in MODULES} - set(RANK))
    assert not unknown, ("new subpackage(s) %s: give each a place in LAYERS here and a row "
                         "in the README's layout table" % unknown)


def test_imports_go_down_the_layers():
    bad = {}
    for mod, deps in graph().items():
        for dep, line in deps.items():
            a, b = layer(mod), layer(dep)
            ra, rb = RANK.get(a, 99), RANK.get(b, 99)
            # Up, or across to another subpackage of the same layer; the leaf modules
            # (layer 0) may use each other (the cycle test still holds them apart).
            if rb > ra or (rb == ra and a != b and ra != 0):
                bad[(mod, dep)] = "%s:%d" % (os.path.relpath(MODULES[mod], ROOT), line)
    new = {k: v for k, v in bad.items() if k not in ALLOWED}
    assert not new, "imports up or across the layers:\n" + "\n".join(
        "  %s imports %s (%s)" % (a, b, where) for (a, b), where in sorted(new.items()))
    fixed = sorted(set(ALLOWED) - set(bad))
    assert not fixed, "fixed, so take them off ALLOWED: %s" % fixed


def _cycles(g):
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]
    for root in sorted(g):
        if root in index:
            continue
        work = [(root, iter(sorted(g[root])))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in g:
                    continue
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(g[w]))))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


def test_no_import_cycle_anywhere():
    cycles = _cycles(graph())
    new = [c for c in cycles if set(c) not in ALLOWED_CYCLES]
    assert not new, "import cycles (lazy imports count too):\n" + "\n".join(
        "  " + " <-> ".join(c) for c in new)
    gone = [sorted(c) for c in ALLOWED_CYCLES if sorted(c) not in cycles]
    assert not gone, "broken, so take them off ALLOWED_CYCLES: %s" % gone


def test_the_cycle_finder_finds_cycles():
    g = {"a": {"b": 1}, "b": {"c": 1}, "c": {"a": 1}, "d": {"a": 1}, "e": {}}
    assert _cycles(g) == [["a", "b", "c"]]
    assert _cycles({"a": {"b": 1}, "b": {}}) == []


def test_the_import_walker_sees_lazy_and_relative_imports(tmp_path):
    pkg = tmp_path / "trihydro"
    (pkg / "hydro").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "hydro" / "__init__.py").write_text("")
    (pkg / "hydro" / "body.py").write_text("")
    src = ("from ..geometry.plane import Plane\nfrom . import body\n"
           "def f():\n    from trihydro.io import loaders\n    import trihydro.cli.main\n")
    (pkg / "hydro" / "kernel.py").write_text(src)
    known = {"trihydro", "trihydro.hydro", "trihydro.hydro.body", "trihydro.hydro.kernel",
             "trihydro.geometry", "trihydro.geometry.plane", "trihydro.io",
             "trihydro.io.loaders", "trihydro.cli", "trihydro.cli.main"}
    got = imports("trihydro.hydro.kernel", str(pkg / "hydro" / "kernel.py"), known)
    assert set(got) == {"trihydro.geometry.plane", "trihydro.hydro.body",
                        "trihydro.io.loaders", "trihydro.cli.main"}


def test_the_facade_names_modules_that_exist():
    import trihydro
    for name, where in trihydro._API.items():
        assert "trihydro" + where in MODULES, (name, where)


# ---------------------------------------------------------------------------------------
# Sizes

def _size_exceptions():
    """Backquoted ``path`` or ``path:Class`` items of the README's size-exceptions list."""
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    m = re.search(r"^#+ Size exceptions\n(.*?)(?=^#)", text, re.M | re.S)
    if not m:
        return set()
    out = set()
    for item in re.findall(r"^\s*-\s*(.*?):\s", m.group(1), re.M):
        out.update(re.findall(r"`([^`]+)`", item))
    return out


def _oversized():
    out = {}
    for mod, path in MODULES.items():
        rel = os.path.relpath(path, PKG).replace(os.sep, "/")
        src, tree = _source(path)
        n = len(src.splitlines())
        if n > MAX_MODULE_LINES:
            out[rel] = n
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef):
                size = node.end_lineno - node.lineno + 1
                if size > MAX_CLASS_LINES:
                    out["%s:%s" % (rel, node.name)] = size
    return out


def test_no_module_or_class_is_too_big_unless_the_readme_says_why():
    big = _oversized()
    listed = _size_exceptions()
    missing = {k: v for k, v in big.items() if k not in listed}
    assert not missing, ("over %d lines a module or %d a class: split it, or list it with "
                         "the reason under 'Size exceptions' in the README: %s"
                         % (MAX_MODULE_LINES, MAX_CLASS_LINES, missing))
    stale = sorted(listed - set(big))
    assert not stale, "no longer oversized: take off the README's size exceptions: %s" % stale


# ---------------------------------------------------------------------------------------
# The README's layout table

def _readme_layout():
    """{layer name: set of module names} from the README's table of layers."""
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    text = text[text.index("| layer | modules | what |"):]
    text = text[:text.index("\n\n")]
    rows = re.findall(r"^\| (leaf modules|`[a-z_]+/`) \| ([^|]+) \|", text, re.M)
    out = {}
    for layer_name, mods in rows:
        names = set(re.findall(r"`([^`]+)`", mods))
        out["" if layer_name == "leaf modules" else layer_name.strip("`/")] = names
    return out


def test_the_readme_layout_table_matches_the_tree():
    table = _readme_layout()
    tree = {}
    for mod in MODULES:
        parts = mod.split(".")
        if len(parts) == 1:
            continue                                       # the package's own __init__
        if len(parts) == 2 and not os.path.basename(MODULES[mod]) == "__init__.py":
            tree.setdefault("", set()).add(parts[1])       # a leaf module
        elif len(parts) == 2:
            tree.setdefault(parts[1], set())               # a subpackage
        else:
            # Modules of a subpackage; a sub-subpackage counts as one entry "name/".
            tree[parts[1]].add(parts[2] + ("/" if len(parts) > 3 or
                                           MODULES[mod].endswith("__init__.py") else ""))
    tree[""].add("data/")
    tree.pop("data", None)
    assert set(table) == set(tree), "layers in the README %s, in the tree %s" % (
        sorted(table), sorted(tree))
    for name in tree:
        assert table[name] == tree[name], "README layout, %s: %s; the tree has %s" % (
            name or "leaf modules", sorted(table[name]), sorted(tree[name]))
