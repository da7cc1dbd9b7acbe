"""The one output-file writer: every table, plot, .3dm and results file goes through here.

A leaf module (it imports only :mod:`trihydro.errors`), so that the rhino layer and the io
layer share it. The rules, for a destination ``path``:

- ``"-"`` is standard output.
- A path that is not a regular file (a character device such as ``/dev/null``, a FIFO)
  is opened and written directly: it is never replaced by a regular file.
- A symbolic link is followed: the link's target is written, the link stays.
- A regular file is written through a hidden temporary file in the same folder
  (``.NAME.PID.XXXXXX.tmp``), flushed to disk, then moved over the destination with
  ``os.replace``: an interrupted write leaves the old file, never a half-written one. A
  new file gets the mode the umask gives (``0o666 & ~umask``); an existing file keeps its
  mode.
- SIGINT and SIGTERM (and SIGHUP) mid-write remove the temporary before the process ends
  (a writer's work folder too: :func:`temporary_folder`).
  SIGKILL cannot be caught: its temporary stays, hidden, and the next write to the same
  destination removes it (a temporary whose process id is no longer running; on POSIX
  only: on Windows such temporaries are left alone).
- Every failure (a missing folder, a read-only folder, a folder given as the file, a
  file system that takes no files such as ``/proc``) is one :class:`TrihydroError` that
  names the option and the path.
"""
from __future__ import annotations

import contextlib
import errno
import os
import shutil
import signal
import stat
import sys
import tempfile
import threading

from .errors import TrihydroError

STDOUT = "-"


class Terminated(SystemExit):
    """Raised in the main thread by SIGTERM/SIGHUP while an output file is being written,
    so that the temporary is removed on the way out (exit status 128 + signal)."""


def _label(path, what):
    return "%s %s" % (what, path) if what else str(path)


def _umask():
    """The process umask, read without changing it where the system allows."""
    try:
        with open("/proc/self/status", "r") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _kind(path):
    """('stdout'|'direct'|'file', the real path to write)."""
    if path == STDOUT:
        return "stdout", path
    try:
        # Through links as the kernel opens them: /dev/stdout into a pipe is a link to
        # /proc/self/fd/1, whose target ("pipe:[123]") is no path realpath can follow.
        st = os.stat(path)
        if not (stat.S_ISDIR(st.st_mode) or stat.S_ISREG(st.st_mode)):
            return "direct", path
    except OSError:
        pass
    real = os.path.realpath(path)           # through symbolic links, to the target
    try:
        st = os.stat(real)
    except FileNotFoundError:
        return "file", real
    except OSError:
        return "file", real
    if stat.S_ISDIR(st.st_mode):
        return "folder", real
    if stat.S_ISREG(st.st_mode):
        return "file", real
    return "direct", real                   # character device, FIFO, socket...


def same_file(a, b):
    """True when paths ``a`` and ``b`` name the same file (through links)."""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.realpath(a) == os.path.realpath(b)


def check_output(path, what="-o", inputs=(), allow_stdout=True, extensions=None):
    """Refuse, before any work, an output path that cannot be written.

    Parameters
    ----------
    path : str
        The destination.
    what : str
        The option that gave it (``-o``, ``--plot``...), for the messages.
    inputs : iterable of (str, str)
        ``(description, path)`` of the command's input files: writing over one of them
        is refused.
    allow_stdout : bool
        Whether ``-`` (standard output) is accepted.
    extensions : sequence of str, optional
        Accepted extensions (without the dot); the message lists them.
    """
    path = os.fspath(path)
    if path == "":
        raise TrihydroError("%s: the file name is empty" % what)
    if path == STDOUT:
        if not allow_stdout:
            raise TrihydroError("%s -: give a file name (standard output is not possible "
                                "here)" % what)
        return
    kind, real = _kind(path)
    if kind == "folder":
        raise TrihydroError("%s: is a folder; give a file name" % _label(path, what))
    if path.endswith(tuple(c for c in (os.sep, os.altsep) if c)):
        # "out/x.csv/" wrote the file x.csv and said it wrote "x.csv/".
        raise TrihydroError("%s: ends with a slash, so it names a folder; give a file name"
                            % _label(path, what))
    if extensions is not None:
        ext = os.path.splitext(path)[1].lstrip(".").lower()
        if ext not in extensions:
            raise TrihydroError("%s: unknown format %r (use one of %s)"
                                % (_label(path, what), ext or "(no extension)",
                                   ", ".join("." + e for e in extensions)))
    for desc, src in inputs:
        if src and src != STDOUT and os.path.exists(src) and same_file(path, src):
            raise TrihydroError("%s is the %s: refusing to write over an input"
                                % (_label(path, what), desc))
    if kind == "direct":
        if not os.access(real, os.W_OK):
            raise TrihydroError("%s: cannot write (permission denied)" % _label(path, what))
        return
    folder = os.path.dirname(real) or "."
    if not os.path.isdir(folder):
        raise TrihydroError("%s: the folder %s does not exist" % (_label(path, what), folder))
    if not os.access(folder, os.W_OK | os.X_OK):
        raise TrihydroError("%s: cannot write in the folder %s (permission denied)"
                            % (_label(path, what), folder))
    # A real probe: a file system that takes no new files (/proc, read-only mounts)
    # passes the access test, as does every folder for root.
    try:
        fd, probe = tempfile.mkstemp(prefix=".%s.%d." % (os.path.basename(real),
                                                         os.getpid()),
                                     suffix=".tmp", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise _os_error(path, what, exc)


# ---------------------------------------------------------------------------------------
# Temporaries and signals

_LIVE = set()                 # temporaries being written by this process


def _remove(tmp):
    try:
        os.unlink(tmp)
    except OSError:
        pass
    _LIVE.discard(tmp)


def _pid_alive(pid):
    if pid == os.getpid():
        return True
    if os.name == "nt":
        # os.kill(pid, 0) would terminate the process on Windows: keep every temporary.
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def clean_stale(real):
    """Remove the hidden temporaries of ``real`` left by killed processes (SIGKILL).

    A temporary ``.NAME.PID.XXXXXX.tmp`` is removed only when process PID is gone, so a
    concurrent writer of the same file keeps its own. Returns the names removed.
    """
    folder, base = os.path.split(real)
    head = "." + base + "."
    removed = []
    try:
        names = os.listdir(folder or ".")
    except OSError:
        return removed
    for n in names:
        if not (n.startswith(head) and n.endswith(".tmp")):
            continue
        pid = n[len(head):-4].split(".")[0]
        if pid.isdigit() and not _pid_alive(int(pid)):
            p = os.path.join(folder, n)
            try:
                if os.path.isdir(p) and not os.path.islink(p):
                    shutil.rmtree(p)            # a writer's work folder (temporary_folder)
                else:
                    os.unlink(p)
                removed.append(n)
            except OSError:
                pass
    return removed


def _on_signal(signum, frame):
    raise Terminated(128 + signum)


@contextlib.contextmanager
def _signals_clean_up():
    """While a temporary exists, SIGTERM/SIGHUP raise :class:`Terminated` (SIGINT raises
    KeyboardInterrupt already), so that the ``finally`` that removes the temporary runs.

    Only in the main thread, and only where the signal has its default action: a host
    application (Rhino) that handles signals itself keeps its handlers.
    """
    saved = []
    if threading.current_thread() is threading.main_thread():
        for name in ("SIGTERM", "SIGHUP"):
            sig = getattr(signal, name, None)
            if sig is None:
                continue
            try:
                if signal.getsignal(sig) == signal.SIG_DFL:
                    signal.signal(sig, _on_signal)
                    saved.append(sig)
            except (ValueError, OSError):
                pass
    try:
        yield
    finally:
        for sig in saved:
            try:
                signal.signal(sig, signal.SIG_DFL)
            except (ValueError, OSError):
                pass


def _os_error(path, what, exc):
    reason = exc.strerror or str(exc)
    if exc.errno in (errno.EISDIR,):
        return TrihydroError("%s: is a folder; give a file name" % _label(path, what))
    if exc.errno == errno.ENOENT:
        folder = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(folder):
            return TrihydroError("%s: the folder %s does not exist"
                                 % (_label(path, what), folder))
        return TrihydroError("%s: cannot write (the folder %s takes no new files)"
                             % (_label(path, what), folder))
    return TrihydroError("%s: cannot write (%s)" % (_label(path, what), reason.lower()
                                                     if reason else reason))


@contextlib.contextmanager
def output_file(path, what="-o", binary=True):
    """Yield a path to write the output into (for writers that want a file name, such as
    rhino3dm's ``File3dm.Write``); on a normal exit it becomes ``path`` by the rules of
    the module docstring, on an exception nothing changes and the temporary is removed."""
    path = os.fspath(path)
    kind, real = _kind(path)
    if kind == "folder":
        raise TrihydroError("%s: is a folder; give a file name" % _label(path, what))
    if path.endswith(tuple(c for c in (os.sep, os.altsep) if c)):
        # "out/x.csv/" wrote the file x.csv and said it wrote "x.csv/".
        raise TrihydroError("%s: ends with a slash, so it names a folder; give a file name"
                            % _label(path, what))
    with _signals_clean_up():
        tmp = None
        try:
            try:
                if kind == "file":
                    clean_stale(real)
                    folder, base = os.path.split(real)
                    fd, tmp = tempfile.mkstemp(prefix=".%s.%d." % (base, os.getpid()),
                                               suffix=".tmp", dir=folder or ".")
                else:
                    fd, tmp = tempfile.mkstemp(prefix=".trihydro.%d." % os.getpid(),
                                               suffix=".tmp")
                _LIVE.add(tmp)
                os.close(fd)
            except OSError as exc:
                raise _os_error(path, what, exc)
            yield tmp
            try:
                _commit(tmp, kind, real)
            except OSError as exc:
                raise _os_error(path, what, exc)
            if kind == "file":
                _LIVE.discard(tmp)
                tmp = None
        finally:
            if tmp is not None:
                _remove(tmp)


@contextlib.contextmanager
def temporary_folder(path, what="-o"):
    """Yield a hidden work folder beside the destination ``path``, for a writer that needs
    several files before the output (Chromium's page, profile and PDF).

    It is named as a temporary file is (``.NAME.PID.XXXXXX.tmp``) and removed on exit, on
    an exception, and on SIGINT, SIGTERM and SIGHUP; one left by SIGKILL is removed by the
    next write of the same destination (:func:`clean_stale`). The output itself is then
    written with :func:`write_output`.
    """
    path = os.fspath(path)
    kind, real = _kind(path)
    with _signals_clean_up():
        if kind == "file":
            clean_stale(real)
            folder, base = os.path.split(real)
        else:                                   # standard output, a device: no folder
            folder, base = None, "trihydro"
        try:
            tmp = tempfile.mkdtemp(prefix=".%s.%d." % (base, os.getpid()), suffix=".tmp",
                                   dir=folder or None)
        except OSError as exc:
            raise _os_error(path, what, exc)
        try:
            yield tmp
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


def _commit(tmp, kind, real):
    if kind == "file":
        if os.path.exists(real):
            mode = stat.S_IMODE(os.stat(real).st_mode)
        else:
            mode = 0o666 & ~_umask()
        os.chmod(tmp, mode)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, real)
        return
    with open(tmp, "rb") as src:
        if kind == "stdout":
            out = getattr(sys.stdout, "buffer", None)
            if out is None:                       # a text-only stream (tests, IDEs)
                sys.stdout.write(src.read().decode("utf-8", "replace"))
            else:
                sys.stdout.flush()
                shutil.copyfileobj(src, out)
                out.flush()
        else:
            fd = os.open(real, os.O_WRONLY)
            with os.fdopen(fd, "wb") as dst:
                shutil.copyfileobj(src, dst)


def write_output(path, data, what="-o"):
    """Write ``data`` to ``path`` by the rules of the module docstring.

    Parameters
    ----------
    path : str
        Destination; ``-`` is standard output.
    data : str, bytes, or an iterable of str/bytes chunks
        Text is written as UTF-8 (newlines as given).
    what : str
        The option that named the path, for error messages.

    Returns
    -------
    str
        ``path``.
    """
    path = os.fspath(path)
    chunks = [data] if isinstance(data, (str, bytes, bytearray)) else data
    if path == STDOUT:
        out = sys.stdout
        for c in chunks:
            if isinstance(c, (bytes, bytearray)):
                buf = getattr(out, "buffer", None)
                if buf is None:
                    out.write(bytes(c).decode("utf-8", "replace"))
                else:
                    out.flush()
                    buf.write(c)
            else:
                out.write(c)
        out.flush()
        return path
    kind, real = _kind(path)
    if kind == "direct":
        try:
            fd = os.open(real, os.O_WRONLY)
            with os.fdopen(fd, "wb") as fh:
                for c in chunks:
                    fh.write(c.encode("utf-8") if isinstance(c, str) else c)
        except OSError as exc:
            raise _os_error(path, what, exc)
        return path
    with output_file(path, what) as tmp:
        try:
            with open(tmp, "wb") as fh:
                for c in chunks:
                    fh.write(c.encode("utf-8") if isinstance(c, str) else c)
        except OSError as exc:
            raise _os_error(path, what, exc)
    return path
