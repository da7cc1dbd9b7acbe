"""The CAD ↔ engine JSON payload → :class:`~trihydro.hydro.body.Body`.

The payload is the contract between the CAD side (the Rhino plugin, Grasshopper, the
``.json`` model files) and the engine::

    {"units": "m",
     "components": [{"name": "main", "role": "hull", "vertices": [[x, y, z], ...],
                     "faces": [[i, j, k], ...], "density": 1.025, "permeability": 0.98}],
     "meta": {...}, "source": "..."}

Vertices are in ``units`` and scaled to metres here. This lives in the hydro layer so that
every producer of payloads (:mod:`trihydro.rhino`) and every reader of them
(:mod:`trihydro.io.loaders`, :mod:`trihydro.service.transport`) shares one conversion; the
mesh-file loaders share its helpers (shell roles, the unit check).
"""
from __future__ import annotations

import json
import os

import numpy as np

from ..datafile import check_table
from ..errors import TrihydroError, note
from ..units import MM_EXTENT, suggest_unit, to_metres
from .body import ROLES, Body, Component
from .validate import density_value, face_array, permeability_value, vertex_array


#: The keys of a payload and of its components (a typo such as "permeabilty" would
#: otherwise leave a tank at μ = 1 in silence).
PAYLOAD_KEYS = ("units", "components", "meta", "source")
COMPONENT_KEYS = ("name", "role", "vertices", "faces", "density", "permeability", "space",
                  "cargo", "open_to_sea")


def body_from_payload(data, source="payload", tanks=None):
    """Build a Body from the payload dict ``{"units", "components": [...]}``.

    ``tanks`` as for :func:`load` (inner shells of payload components that are tanks).
    Unknown keys, a name or a space that is not a string, and an ``open_to_sea`` that
    is not true or false are errors naming the component.
    """
    if not isinstance(data, dict):
        raise TrihydroError("%s: the payload must be a JSON object with \"units\" and "
                            "\"components\"" % source)
    check_table(data, source, PAYLOAD_KEYS)
    if data.get("meta") is not None and not isinstance(data["meta"], dict):
        raise TrihydroError("%s: \"meta\" must be an object of document data (got %s)"
                            % (source, json.dumps(data["meta"])[:60]))
    units = data.get("units", "m")
    scale = to_metres(units, source)
    roles = parse_shell_roles(tanks)
    comps = data.get("components")
    if not isinstance(comps, list) or not comps:
        raise TrihydroError("%s: \"components\" must be a non-empty list" % source)
    check_role_components(roles, {c.get("name", "component%d" % i) for i, c in
                                  enumerate(comps) if isinstance(c, dict)}, source)
    out = []
    for i, c in enumerate(comps):
        where = "%s: components[%d]" % (source, i)
        if not isinstance(c, dict):
            raise TrihydroError("%s: must be an object" % where)
        check_table(c, where, COMPONENT_KEYS)
        for key in ("vertices", "faces"):
            if key not in c:
                raise TrihydroError("%s: missing key \"%s\"" % (where, key))
        for key in ("name", "space", "cargo"):
            if key in c and not (isinstance(c[key], str) and c[key].strip()):
                raise TrihydroError("%s: %s %s: expected a name (a non-empty string)"
                                    % (where, key, json.dumps(c[key])))
        if "open_to_sea" in c and not isinstance(c["open_to_sea"], bool):
            raise TrihydroError("%s: open_to_sea %s: expected true or false"
                                % (where, json.dumps(c["open_to_sea"])))
        name = c.get("name", "component%d" % i)
        if any(ord(ch) < 32 for ch in name):
            raise TrihydroError("%s: name %s: a name is one line of text (it heads table "
                                "rows and file columns)" % (where, json.dumps(name)))
        place = '%s ("%s")' % (where, name)
        if any(isinstance(c[k], (list, tuple)) and len(c[k]) == 0
               for k in ("vertices", "faces")):
            raise TrihydroError('%s ("%s"): the mesh is empty' % (where, name))
        v = vertex_array(c["vertices"], place)
        f = face_array(c["faces"], len(v), place)
        role = c.get("role", "hull")
        if not isinstance(role, str):
            raise TrihydroError("%s: role %r: expected a name (%s)"
                                % (place, role, ", ".join(ROLES)))
        for key in ("density", "permeability"):
            if key in c and c[key] is None:
                raise TrihydroError('%s: %s null: expected a number%s (leave the key out for '
                                    "none)" % (place, key, " of t/m³ or a fluid name"
                                               if key == "density" else " 0 < mu <= 1"))
        if isinstance(c.get("density"), str) and _is_numeral(c["density"]):
            raise TrihydroError('%s: density %r: a string; give the number (t/m³) or a fluid '
                                "name" % (place, c["density"]))
        density = density_value(c.get("density"), place)
        permeability = (permeability_value(c["permeability"], place)
                        if "permeability" in c else None)
        extra = {k: c[k] for k in ("open_to_sea", "cargo") if c.get(k)} or None
        made = make_components(
            name, role, v * scale, f, source, roles_for(roles, name, len(comps), source),
            density=density, permeability=permeability, space=c.get("space"), extra=extra)
        if density is not None and role != "tank":
            note(made[0].notes, "%s: density %s on a %s is not used: a density is a tank's "
                 "fluid (the sea's is --rho)" % (place, json.dumps(c["density"]), role))
        out.extend(made)
    meta = data.get("meta") if isinstance(data.get("meta"), dict) else None
    return _finish(out, source, meta, explicit_units="units" in data)


def _is_numeral(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def parse_shell_roles(tanks, where="--tank-shell"):
    """``["NAME=SHELL", "NAME=COMPONENT:SHELL", ...]`` as ``{component or None: {shell:
    ("tank", NAME)}}``; a shell given twice is an error (the second would win silently)."""
    out = {}
    given = {}
    for item in tanks or ():
        name, eq, target = str(item).partition("=")
        comp, colon, idx = target.rpartition(":")
        try:
            shell = int(idx)
        except ValueError:
            shell = -1
        if not eq or not name.strip() or shell < 0:
            raise TrihydroError("%s %s: use NAME=SHELL or NAME=COMPONENT:SHELL, SHELL the "
                                "index of an inner shell (given in the error that names it)"
                                % (where, item))
        key = comp.strip() if colon else None
        if (key, shell) in given:
            raise TrihydroError("%s %s: shell %d%s is given twice (also as %s %s); give "
                                "each shell once" % (where, item, shell, ' of "%s"' % key
                                                     if key is not None else "", where,
                                                     given[key, shell]))
        given[key, shell] = item
        out.setdefault(key, {})[shell] = ("tank", name.strip())
    return out


def check_role_components(roles, known, where):
    """Each component a ``--tank-shell NAME=COMPONENT:SHELL`` names must be in the
    file: else its shell kept the generic "give it a role" error, the option ignored."""
    for key in roles:
        if key is not None and key not in known:
            raise TrihydroError("%s: --tank-shell names component %r; the file holds %s"
                                % (where, key, ", ".join('"%s"' % k for k in sorted(known))))


def make_components(name, role, v, f, source, shell_roles, **kw):
    """A Component, plus the shells taken out of it as their own components."""
    c = Component(name, role, v, f, source=source, shell_roles=shell_roles, **kw)
    out = [c]
    for tname, trole, tv, tf in c.extracted:
        out.append(Component(tname, trole, tv, tf, source=source,
                             extra={"shell_of": c.name}))
    return out


def roles_for(roles, cname, n_parts, path):
    if not roles:
        return None
    if cname in roles:
        return roles[cname]
    if None in roles and n_parts == 1:
        return roles[None]
    if None in roles:
        raise TrihydroError("%s: the file holds %d objects; say which one holds the shell "
                            "(--tank-shell NAME=COMPONENT:SHELL)" % (path, n_parts))
    return None


def _finish(comps, path, meta=None, explicit_units=True):
    """A Body of loaded components, with the unit check of a file read without units.

    Without explicit units, a model over ``MM_EXTENT`` across is an error (it is surely in
    millimetres) and :func:`trihydro.units.suggest_unit` may add a note.
    """
    notes = []
    body = Body(comps, source=os.path.basename(path), meta=meta, notes=notes)
    extent = float(np.ptp(body.vertices, axis=0).max())
    if not explicit_units and extent > MM_EXTENT:
        raise TrihydroError("%s: the model is %.6g m across: is it in millimetres? Pass "
                            "--units mm (or --units m to take it in metres)"
                            % (os.path.basename(path), extent))
    hint = suggest_unit(extent)
    if hint and not explicit_units:
        note(body.notes, "%s: %s" % (os.path.basename(path), hint))
    shape_notes(body, os.path.basename(path))
    return body


def shape_notes(body, name):
    """The notes on how a model lies in the body axes: its length along y
    (:func:`_axis_note`), its hulls off the centreplane (:func:`_centreplane_note`)."""
    _axis_note(body, name)
    _centreplane_note(body, name)


def _centreplane_note(body, name):
    """A note when y = 0 lies outside the hulls' y extent (a model placed off the
    centreplane, or in map coordinates): the drafts are read at y = 0 (a 3 m deep box at
    y = 50 has a "draft" of 9.8 m at 10 deg of heel). A hull whose side lies on y = 0
    (round-off of 1e-9 of its breadth allowed) is taken as meant."""
    hulls = body.hulls
    if not hulls:
        return
    y = np.concatenate([np.asarray(c.vertices)[:, 1] for c in hulls])
    lo, hi = float(y.min()), float(y.max())
    mid, breadth = 0.5 * (lo + hi), hi - lo
    if breadth > 0 and (lo > 1e-9 * breadth or hi < -1e-9 * breadth):
        note(body.notes, "%s: the hulls lie at y = %.10g to %.10g m, their middle %.6g m "
             "(%.3g breadths) off y = 0, the centreplane on which the drafts are read "
             "(heeled, a draft there is not the hulls'); place the model on the centreplane "
             "(y = 0 midway across the hulls) unless it is meant"
             % (name, lo, hi, mid, abs(mid) / breadth))


def _axis_note(body, name):
    """A note when the one hull is broader (along y) than long (along x): a model whose
    length lies along y (a rotated CAD export) would take pitch for heel."""
    if len(body.hulls) != 1:
        return
    lx, ly = float(body.hi[0] - body.lo[0]), float(body.hi[1] - body.lo[1])
    if ly > lx:
        note(body.notes, "%s: the hull is %.6g m along y but %.6g m along x: is x along its "
             "length? The engine takes x forward, y to port and z up (heel is about x); "
             "rotate the model if its length lies along y" % (name, ly, lx))
