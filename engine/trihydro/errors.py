"""Errors and notes.

A user mistake (a bad file, an impossible load case) raises :class:`TrihydroError` with one
clear message that names the file, the component and the place. The CLI prints that message
without a traceback. Things the user should know but that do not stop the computation
(a component flipped, degenerate triangles dropped, open edges above water) are *notes*:
they are logged on the ``trihydro`` logger and kept on the object they concern.
"""
from __future__ import annotations

import contextlib
import logging

log = logging.getLogger("trihydro")


class TrihydroError(Exception):
    """A user-facing error: the message says what is wrong and where."""


class ConvergenceError(TrihydroError):
    """An iterative solve did not converge; the message gives the residuals."""


def note(notes, message):
    """Append ``message`` to the list ``notes`` (if given) and log it as a warning."""
    if notes is not None:
        notes.append(message)
    log.warning(message)


@contextlib.contextmanager
def numeric_warnings_as_errors():
    """numpy's floating-point warnings (overflow, invalid value, division by zero) end
    the run as a :class:`TrihydroError` instead of being printed with source lines and
    going on: a number computed past one is not to be trusted. Code that expects them
    silences them where it handles the result (``np.errstate``)."""
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        try:
            yield
        except RuntimeWarning as exc:
            raise TrihydroError("a computation left the range of floating-point numbers "
                                "(%s): an input is far beyond the model's scale, or in "
                                "another unit; check the values of the options and of the "
                                "model" % exc)


class _Mute(logging.Filter):
    def __init__(self, containing=None):
        logging.Filter.__init__(self)
        self.containing = containing

    def filter(self, record):
        return self.containing is not None and self.containing not in record.getMessage()


@contextlib.contextmanager
def muted(containing=None):
    """Keep notes off the ``trihydro`` log for a while (they stay in the objects' own
    ``notes``): all of them, or only those whose text holds ``containing``."""
    f = _Mute(containing)
    log.addFilter(f)
    try:
        yield
    finally:
        log.removeFilter(f)


class _Prefix(logging.Filter):
    def __init__(self, text):
        super().__init__()
        self.text = text

    def filter(self, record):
        record.msg, record.args = self.text + record.getMessage(), ()
        return True


@contextlib.contextmanager
def prefixed(text):
    """Begin every note logged for a while with ``text`` (which case of several a note
    is about, e.g. ``damage case "ER": ``); the objects' own ``notes`` keep them bare."""
    f = _Prefix(text)
    log.addFilter(f)
    try:
        yield
    finally:
        log.removeFilter(f)


class _Grab(logging.Handler):
    def __init__(self, into):
        logging.Handler.__init__(self)
        self.into = into

    def emit(self, record):
        self.into.append((record.name, record.levelno, record.getMessage()))


@contextlib.contextmanager
def captured(level=logging.WARNING):
    """Take the ``trihydro`` log's records of ``level`` and above for a while, instead of
    its handlers: yields the list that gets (logger name, level, message) of each, in
    order; the handlers, level and propagation are put back after. See :func:`replay`."""
    records = []
    saved = (log.handlers[:], log.level, log.propagate)
    log.handlers[:] = [_Grab(records)]
    log.setLevel(level)
    log.propagate = False
    try:
        yield records
    finally:
        log.handlers[:] = saved[0]
        log.setLevel(saved[1])
        log.propagate = saved[2]


def replay(records):
    """Log :func:`captured` records again, each through its own logger and only where it
    is enabled (so ``-q`` silences them as it would have the first time)."""
    for name, level, message in records:
        lg = logging.getLogger(name)
        if lg.isEnabledFor(level):
            lg.log(level, "%s", message)


#: The optional dependencies and the extra of ``setup.cfg`` that installs each.
EXTRAS = {
    "trimesh": "mesh",
    "rhino3dm": "3dm",
    "matplotlib": "plot",
    "tqdm": "cli",
    "pyarrow": "parquet",
    "dask": "dask",
    "distributed": "dask",
    "shapely": "weather",
    "jinja2": "report",
    "openpyxl": "report",
}


def require(module, what, extra=None, name=None):
    """Import an optional dependency, or say in one line which extra installs it.

    Parameters
    ----------
    module : str
        The module to import, e.g. ``"trimesh"`` or ``"matplotlib.pyplot"``.
    what : str
        What needs it, as the start of the message: ``"reading .stl"``.
    extra : str, optional
        The extra of ``trihydro`` that installs it (default: from :data:`EXTRAS` by the
        top-level package name).
    name : str, optional
        The name the message gives the dependency (default: the top-level package).

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    TrihydroError
        ``reading .obj needs trimesh: pip install "trihydro[mesh]"``; when the package is
        there but does not import (a broken install, a missing dependency of its own), the
        message adds the reason.
    """
    import importlib

    top = module.split(".")[0]
    extra = extra or EXTRAS.get(top, "all")
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        missing = (getattr(exc, "name", None) or "").split(".")[0]
        why = "" if missing == top else " (it is installed but does not import: %s)" % exc
        raise TrihydroError('%s needs %s%s: pip install "trihydro[%s]"'
                            % (what, name or top, why, extra)) from None
