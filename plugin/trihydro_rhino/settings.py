"""The plugin's settings: density and resolution per document, transport per user.

- ``rho`` (water density, t/m³) and ``resolution`` (NURBS sampling: a preset
  ``coarse|medium|default|fine``, ``U,V`` counts per knot span, or ``tol=2mm``...) belong
  to the model: they are kept in the document user text ``trihydro.rho`` and
  ``trihydro.resolution``, which the headless engine reads too.
- ``transport`` (``auto``, ``in-process`` or ``subprocess``), ``python`` (the Python of
  the subprocess engine), ``engine_path`` (a folder holding the trihydro package, for a
  Python where it is not installed) and ``timeout`` belong to the machine: they are kept
  in ``~/.trihydro/rhino.json`` (or the file named by ``TRIHYDRO_RHINO_SETTINGS``).
"""
import json
import math
import os

DEFAULTS = {"rho": 1.025, "resolution": "default", "transport": "auto", "python": "",
            "engine_path": "", "timeout": 600.0}
DOC_KEYS = {"rho": "trihydro.rho", "resolution": "trihydro.resolution"}
USER_KEYS = ("transport", "python", "engine_path", "timeout")


def user_file():
    return os.environ.get("TRIHYDRO_RHINO_SETTINGS") or os.path.join(
        os.path.expanduser("~"), ".trihydro", "rhino.json")


class Settings:
    """Current settings; :meth:`load` reads them, :meth:`save` writes them back."""

    # The fields of DEFAULTS, declared for the type check (they are set from DEFAULTS).
    rho: float
    resolution: str
    transport: str
    python: str
    engine_path: str
    timeout: float

    def __init__(self, **kw):
        for k, v in DEFAULTS.items():
            setattr(self, k, kw.get(k, v))
        #: What is wrong with the document's settings (the commands stop on it), or None.
        self.problem = None

    def as_dict(self):
        return {k: getattr(self, k) for k in DEFAULTS}

    @classmethod
    def load(cls, doc=None):
        s = cls()
        path = user_file()
        if os.path.exists(path):
            try:
                with open(path, "r", encoding="utf-8") as fh:
                    data = json.load(fh)
            except (OSError, ValueError):
                data = {}          # a damaged settings file must not stop the commands
            for k in USER_KEYS:
                if k in data:
                    setattr(s, k, data[k])
        if doc is not None:
            rho = doc.Strings.GetValue(DOC_KEYS["rho"])
            if rho:
                # As the headless engine reads it: a bad value is said, not skipped (the
                # commands stop on it; TriHydroSettings shows the default and mends it).
                try:
                    value = float(rho)
                except ValueError:
                    value = math.nan
                if math.isfinite(value) and 0.0 < value <= 25.0:
                    s.rho = value
                else:
                    s.problem = ("the document user text %s = %r is not a water density "
                                 "in t/m3 (sea water 1.025, fresh water 1.000%s): set it "
                                 "with TriHydroSettings"
                                 % (DOC_KEYS["rho"], rho, "; %s looks like kg/m3" % rho
                                    if math.isfinite(value) and value > 25.0 else ""))
            res = doc.Strings.GetValue(DOC_KEYS["resolution"])
            if res:
                s.resolution = res
        return s

    def save(self, doc=None):
        if doc is not None:
            doc.Strings.SetString(DOC_KEYS["rho"], repr(float(self.rho)))
            doc.Strings.SetString(DOC_KEYS["resolution"], str(self.resolution))
        path = user_file()
        folder = os.path.dirname(path)
        if folder and not os.path.isdir(folder):
            os.makedirs(folder)
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump({k: getattr(self, k) for k in USER_KEYS}, fh, indent=2)
        os.replace(tmp, path)
        return path
