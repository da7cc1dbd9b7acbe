"""trihydro: exact triangle hydrostatics and intact stability for floating bodies of any shape.

The engine integrates the hydrostatic pressure exactly on every wet triangle of a closed
triangulated surface (Kouh & Lin; see ``METHOD.md``). It never imports Rhino.

The flat public API (``trihydro.load``, ``trihydro.hydrostatics``, ``trihydro.gz_curve``,
...) is resolved lazily (PEP 562): ``import trihydro`` imports no submodule, not even
numpy, so the numpy-free modules that the Rhino plugin needs (:mod:`trihydro.rhino.draw`,
:mod:`trihydro.rhino.convert`, :mod:`trihydro.service.transport`, :mod:`trihydro.errors`)
import in a Python without numpy. The first use of a name imports the module behind it.
"""
from __future__ import annotations

import importlib

from ._version import __version__

#: Public name -> the module (relative to this package) that defines it.
_API = {
    "TrihydroError": ".errors",
    "ConvergenceError": ".errors",
    "Body": ".hydro.body",
    "Component": ".hydro.body",
    "Plane": ".geometry.plane",
    "hydrostatics": ".hydro.kernel",
    "upright_table": ".hydro.kernel",
    "Hydrostatics": ".hydro.kernel",
    "load": ".io.loaders",
    "FixedWeight": ".stability.loads",
    "solve_equilibrium": ".stability.equilibrium",
    "gz_curve": ".stability.gz",
    "kn_curves": ".stability.kn",
}

__all__ = ["__version__"] + sorted(_API)


def __getattr__(name):
    # Only called for names not found the ordinary way: the public API, imported on first
    # use and then cached in the package's namespace (the next lookup is a plain dict hit).
    # Subpackages (trihydro.hydro ...) are found by the import system itself.
    where = _API.get(name)
    if where is None:
        raise AttributeError("module 'trihydro' has no attribute %r" % name)
    value = getattr(importlib.import_module(where, __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_API))
