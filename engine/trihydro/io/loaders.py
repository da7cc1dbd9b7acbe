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
                             body_from_payload, parse_shell_roles)
from ..units import to_metres  # noqa: F401

MESH_EXTENSIONS = (".stl", ".obj", ".ply", ".off")


def load(path, units=None, role="hull", resolution=None, mirror=None, tanks=None):
    """Load a model file into a :class:`~trihydro.hydro.body.Body`.

    Parameters
    ----------
    path : str
    units : str, optional
        Length unit of a mesh file (default m). The JSON payload and .3dm carry their own.
        Without it, a mesh file whose size says millimetres is an error.
    role : str
        Role given to the objects of a mesh file.
    resolution : trihydro.nurbs.sampler.Resolution, optional
        NURBS sampling options for .3dm files.
    mirror : bool, optional
        Mirror half hulls of a .3dm (None: detect).
    tanks : list of str, optional
        ``NAME=SHELL`` or ``NAME=COMPONENT:SHELL``: inner shells of a mesh file (or a
        payload component) that are tanks named NAME (see :func:`parse_shell_roles`).
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise TrihydroError("%s: no such file" % path)
    if os.path.isdir(path):
        raise TrihydroError("%s: is a folder, not a model file" % path)
    ext = os.path.splitext(path)[1].lower()
    if ext == ".json":
        return load_payload_file(path, tanks=tanks)
    if ext == ".3dm":
        from ..rhino.file3dm import load_3dm
        return load_3dm(path, resolution=resolution, mirror=mirror, tanks=tanks)
    if ext in MESH_EXTENSIONS:
        return load_mesh(path, units=units, role=role, tanks=tanks)
    raise TrihydroError("%s: unknown model format %r (use .stl, .obj, .ply, .off, .json or .3dm)"
                        % (path, ext or "(no extension)"))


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
    for key in roles:
        if key is not None and key not in known:
            raise TrihydroError("%s: --tank-shell names component %r; the file holds %s"
                                % (path, key, ", ".join('"%s"' % k for k in sorted(known))))
    comps = []
    src = os.path.basename(path)
    for cname, v, f in parts:
        comps.extend(make_components(cname, role, v * scale if scale != 1.0 else v, f, src,
                                      roles_for(roles, cname, len(parts), path),
                                      welded=ext == ".stl"))
    return _finish(comps, path, explicit_units=units is not None)


def load_payload_file(path, tanks=None):
    """Read the JSON payload file (see the module docstring)."""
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
    return body_from_payload(data, source=os.path.basename(path), tanks=tanks)
