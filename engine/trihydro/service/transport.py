"""Talking to the engine: in the same Python, or in another one over JSON.

The requests, the envelopes and the protocol number are those of
:mod:`trihydro.service.protocol`. Two transports carry them:

- :class:`InProcessTransport` calls :func:`~trihydro.service.protocol.handle` directly:
  the engine imports in this Python (numpy and all). The result still goes through the
  JSON encoding, so both transports return identical numbers.
- :class:`SubprocessTransport` runs ``trihydro run --payload FILE --request @FILE`` in
  another Python (one that has numpy, when Rhino's cannot load it, or to keep versions
  apart) and reads the envelope from its standard output.

:func:`make_transport` picks one: ``"auto"`` is in-process when the engine imports,
else the subprocess with the configured Python.

This module imports only the standard library and the protocol at the top (the engine is
imported when a request runs), so a Python without numpy can still use the subprocess
transport.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

from ..errors import TrihydroError
from .protocol import PROTOCOL, check_request, handle, parse_envelope, stamp, unwrap


# ---------------------------------------------------------------------------------------
# Transports

class InProcessTransport:
    """The engine in this Python. ``run`` returns the result dict (JSON round-tripped)."""

    name = "in-process"

    def __init__(self):
        self._cache = None           # (payload, body): one model, built once

    def body_for(self, payload):
        if self._cache is not None and self._cache[0] is payload:
            return self._cache[1]
        from ..hydro.payload import body_from_payload
        body = body_from_payload(payload, source=str(payload.get("source") or "payload"))
        self._cache = (payload, body)
        return body

    def envelope(self, request, payload=None, body=None):
        if body is None and payload is not None:
            try:
                body = self.body_for(payload)
            except TrihydroError as exc:
                return {"ok": False, "protocol": PROTOCOL, "error": str(exc)}
        # Through JSON, so that both transports hand back the very same numbers (and the
        # same refusal of a key given twice, e.g. 1 and "1" in one dict).
        try:
            return parse_envelope(json.dumps(handle(stamp(request), body=body)), request,
                                  self.name)
        except TrihydroError as exc:
            return {"ok": False, "protocol": PROTOCOL, "error": str(exc)}

    def run(self, request, payload=None, body=None):
        return unwrap(self.envelope(request, payload, body), self.name)


class SubprocessTransport:
    """The engine in another Python: ``python -m trihydro.cli run`` (or a ``trihydro``
    executable), payload and request through files, the envelope on standard output.

    Parameters
    ----------
    python : str, optional
        The Python that has trihydro installed (default: this one).
    command : list of str, optional
        The whole command prefix instead, e.g. ``["/opt/venv/bin/trihydro"]``.
    timeout : float
        Seconds before the engine is stopped.
    """

    name = "subprocess"

    def __init__(self, python=None, command=None, timeout=600.0, env=None):
        if command is None:
            command = [python or sys.executable, "-m", "trihydro.cli"]
        self.command = [str(c) for c in command]
        self.timeout = float(timeout)
        self.env = env

    def envelope(self, request, payload=None, body=None):
        request = check_request(stamp(request))
        if payload is None and body is not None:
            payload = payload_of(body)
        folder = tempfile.mkdtemp(prefix="trihydro-")
        try:
            req_path = os.path.join(folder, "request.json")
            with open(req_path, "w", encoding="utf-8") as fh:
                json.dump(request, fh)
            argv = list(self.command) + ["run", "--request", "@" + req_path]
            if payload is not None:
                pay_path = os.path.join(folder, "payload.json")
                with open(pay_path, "w", encoding="utf-8") as fh:
                    json.dump(payload, fh)
                argv += ["--payload", pay_path]
            proc = run_engine(argv, self.timeout, env=self.env,
                              shown=" ".join(self.command))
        finally:
            for name in ("request.json", "payload.json"):
                try:
                    os.remove(os.path.join(folder, name))
                except OSError:
                    pass
            try:
                os.rmdir(folder)
            except OSError:
                pass
        text = proc.stdout.strip()
        try:
            return parse_envelope(text, request, self.name)    # a key twice: refused
        except ValueError:
            tail = (proc.stderr or "").strip().splitlines()[-3:]
            raise TrihydroError("the engine (%s) did not answer (exit status %s)%s"
                                % (" ".join(self.command), proc.returncode,
                                   ": " + " | ".join(tail) if tail else ""))

    def run(self, request, payload=None, body=None):
        return unwrap(self.envelope(request, payload, body), self.name)


def run_engine(argv, timeout, env=None, shown=None):
    """``subprocess.run(argv)`` of the engine's Python, its output captured as text; a
    Python that is missing, a folder or not executable, and a run beyond ``timeout``
    seconds, are each a TrihydroError that says so (never an OSError out of a plugin
    command). ``shown`` is the command as the timeout's message gives it."""
    try:
        return subprocess.run(argv, capture_output=True, text=True, timeout=timeout,
                              env=env, creationflags=getattr(subprocess, "CREATE_NO_WINDOW",
                                                             0))
    except FileNotFoundError:
        raise TrihydroError("the engine's Python %r was not found; set it with "
                            "TriHydroSettings (Python) or install trihydro there" % argv[0])
    except OSError as exc:
        raise TrihydroError("the engine's Python %r cannot be run (%s: %s); set "
                            "TriHydroSettings (Python) to the python executable of an "
                            "environment with trihydro installed"
                            % (argv[0], exc.strerror or type(exc).__name__,
                               "it is a folder" if os.path.isdir(argv[0]) else
                               "not an executable program"))
    except subprocess.TimeoutExpired:
        raise TrihydroError("the engine (%s) took more than %g s and was stopped"
                            % (shown or " ".join(argv), timeout))


def payload_of(body):
    """A body's JSON payload, with its document data (``meta``) and source name."""
    p = body.to_payload()
    p["meta"] = {k: v for k, v in (body.meta or {}).items()
                 if isinstance(v, (str, int, float, list))}
    p["source"] = body.source or "payload"
    return p


def engine_available():
    """(True, None) when the engine runs in this Python, else (False, why)."""
    try:
        import numpy  # noqa: F401
        from ..hydro import kernel  # noqa: F401
    except Exception as exc:          # noqa: BLE001 -- any import failure means "no"
        return False, "%s: %s" % (type(exc).__name__, exc)
    return True, None


TRANSPORT_MODES = ("auto", "in-process", "subprocess")


def make_transport(mode="auto", python=None, timeout=600.0):
    """The transport for a mode: "auto", "in-process" or "subprocess".

    "auto" is in-process when the engine imports here, else a subprocess in ``python``
    (which must then be given).
    """
    mode = (mode or "auto").strip().lower().replace("_", "-").replace("inprocess",
                                                                      "in-process")
    if mode not in TRANSPORT_MODES:
        raise TrihydroError("unknown transport %r (use auto, in-process or subprocess)" % mode)
    if mode in ("auto", "in-process"):
        ok, why = engine_available()
        if ok:
            return InProcessTransport()
        if mode == "in-process":
            raise TrihydroError("the engine cannot run in this Python (%s); choose the "
                                "subprocess transport and a Python with trihydro" % why)
        if not python:
            raise TrihydroError("the engine cannot run in this Python (%s), and no Python is "
                                "set for the subprocess transport: set one with "
                                "TriHydroSettings (Python)" % why)
    return SubprocessTransport(python=python, timeout=timeout)
