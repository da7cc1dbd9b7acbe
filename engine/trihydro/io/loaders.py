"""Loading models: mesh files (STL, OBJ, PLY, OFF), the JSON payload, and .3dm.

:func:`load` picks the reader by extension. STL files are read by numpy
(:mod:`trihydro.io.meshfiles`), OBJ, PLY and OFF through trimesh; every object in the file
(an ASCII STL's ``solid`` blocks) becomes a component (role ``hull`` unless ``role`` says
otherwise; ``tanks`` takes inner shells out as tanks).
The JSON payload is the contract between the CAD plugin and the engine::

    {"units": "m",
     "components": [{"name": "main", "role": "hull", "vertices": [[x, y, z], ...],
                     "faces": [[i, j, k], ...], "density": 1.025, "permeability": 0.98}]}

``.3dm`` files go to :func:`trihydro.rhino.file3dm.load_3dm`.
"""
from __future__ import annotations

import json
import os

from ..errors import TrihydroError
from ..hydro.payload import (_finish, make_components, roles_for,  # noqa: F401 -- shared
                             body_from_payload, check_role_components, parse_shell_roles)
from ..units import to_metres

MESH_EXTENSIONS = (".stl", ".obj", ".ply", ".off")


def load(path, units=None, role="hull", resolution=None, mirror=None, tanks=None,
         max_triangles=None):
    """Load a model file into a :class:`~trihydro.hydro.body.Body`.

    Parameters
    ----------
    path : str
    units : str, optional
        Length unit of a mesh file (default m), or of a JSON payload without a ``"units"``
        key. A payload that says its unit keeps it: another ``units`` is an error naming
        both, as is one other than a .3dm's document units (they are the model's).
        Without it, a mesh file or payload whose size says millimetres is an error.
    role : str
        Role given to the objects of a mesh file.
    resolution : trihydro.nurbs.sampler.Resolution, optional
        NURBS sampling options for .3dm files (default: the document's
        ``trihydro.resolution``, else the default sampling).
    mirror : bool, optional
        Mirror half hulls of a .3dm (None: detect); True for any other format is an
        error (only the .3dm reader mirrors).
    tanks : list of str, optional
        ``NAME=SHELL`` or ``NAME=COMPONENT:SHELL``: inner shells of a mesh file (or a
        payload component) that are tanks named NAME (see :func:`parse_shell_roles`).
    max_triangles : int, optional
        A .3dm's sampling budget when ``resolution`` is None.
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise TrihydroError("%s: no such file" % path)
    if os.path.isdir(path):
        raise TrihydroError("%s: is a folder, not a model file" % path)
    if units is not None:
        check_units_option(units)
    ext = os.path.splitext(path)[1].lower()
    if mirror and ext != ".3dm":
        # Only the .3dm reader mirrors; a mesh's half hull would fail on its open edges.
        raise TrihydroError("%s: --mirror mirrors the half hulls of a .3dm model only; "
                            "mirror this %s in the CAD program (or give the whole hull)"
                            % (path, ext.lstrip(".").upper() or "file"))
    if ext == ".json":
        return load_payload_file(path, tanks=tanks, units=units)
    if ext == ".3dm":
        from ..rhino.file3dm import load_3dm
        body = load_3dm(path, resolution=resolution, mirror=mirror, tanks=tanks,
                        max_triangles=max_triangles)
        if units is not None:
            _check_document_units(body, units, path)
        return body
    if ext in MESH_EXTENSIONS:
        return load_mesh(path, units=units, role=role, tanks=tanks)
    raise TrihydroError("%s: unknown model format %r (use .stl, .obj, .ply, .off, .json or "
                        ".3dm)" % (path, ext or "(no extension)"))


def load_mesh(path, units=None, role="hull", tanks=None):
    """Read a mesh file; one component per object in the file.

    STL is read by the numpy readers of :mod:`trihydro.io.meshfiles`; OBJ, PLY and OFF
    through trimesh. The raw coordinates are checked (NaN, infinities) before anything else.
    """
    from .meshfiles import read_stl, read_with_trimesh

    scale = to_metres(units or "m", path)
    ext = os.path.splitext(path)[1].lower()
    parts = read_stl(path) if ext == ".stl" else read_with_trimesh(path)
    roles = parse_shell_roles(tanks)
    known = {p[0] for p in parts}
    check_role_components(roles, known, path)
    comps = []
    src = os.path.basename(path)
    for cname, v, f in parts:
        comps.extend(make_components(cname, role, v * scale if scale != 1.0 else v, f, src,
                                      roles_for(roles, cname, len(parts), path),
                                      welded=ext == ".stl"))
    return _finish(comps, path, explicit_units=units is not None)


def check_units_option(units):
    """``--units``: a unit it knows (the error names the option and lists them)."""
    from ..units import TO_METRES, TYPED
    if str(units).strip().lower() not in TO_METRES:
        raise TrihydroError("--units %r: unknown length unit (use %s, or their names: "
                            "metres, millimetres, feet, inches...)"
                            % (units, ", ".join(TYPED)))


def _same_unit(a, b):
    """Whether two unit names mean the same length (``"mm"`` and ``"millimetres"`` do)."""
    return abs(to_metres(a, "--units") / to_metres(b, "--units") - 1.0) < 1e-12


def _check_document_units(body, units, path):
    """``--units`` with a .3dm: the document units are the model's, another is an error."""
    meta = body.meta or {}
    mpu = meta.get("metres_per_unit")
    if mpu is not None and abs(to_metres(units, "--units") / mpu - 1.0) > 1e-12:
        raise TrihydroError("%s: --units %s, but the document's units are %s (a .3dm's "
                            "document units are the model's; drop --units, or set the "
                            "document units in Rhino)"
                            % (os.path.basename(path), units, meta.get("units")))


def load_payload_file(path, tanks=None, units=None):
    """Read the JSON payload file (see the module docstring).

    ``units`` (``--units``) is the length unit of a payload without a ``"units"`` key; a
    payload that says another is an error naming both.
    """
    from ..datafile import DuplicateKeyError, duplicate_message, json_loads
    try:
        with open(path, "r", encoding="utf-8") as fh:
            data = json_loads(fh.read())
    except DuplicateKeyError as exc:
        raise TrihydroError(duplicate_message(os.path.basename(path), exc)) from None
    except json.JSONDecodeError as exc:
        raise TrihydroError("%s: not valid JSON (line %d, column %d: %s)"
                            % (path, exc.lineno, exc.colno, exc.msg))
    except UnicodeDecodeError:
        raise TrihydroError("%s: not a JSON text file" % path)
    except RecursionError:
        raise TrihydroError("%s: nested too deeply to be a model payload" % path)
    src = os.path.basename(path)
    if units is not None and isinstance(data, dict):
        if "units" not in data:
            data = dict(data, units=units)
        elif not isinstance(data["units"], str) or not _same_unit(data["units"], units):
            to_metres(data["units"], src)       # an unknown unit in the file: that error
            raise TrihydroError("%s: --units %s, but the payload says \"units\": %s; "
                                "drop --units (the payload's own unit is used) or correct "
                                "the payload" % (src, units, json.dumps(data["units"])))
    return body_from_payload(data, source=src, tanks=tanks)
