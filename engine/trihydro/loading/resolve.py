"""A loading condition resolved against a model: each item's mass, centre and free-surface
moment, and the totals.

:func:`read_loading` validates a file on its own (:mod:`.schema`);
:meth:`LoadingCondition.resolve` checks it against a model (tank names, capacities) and
gives a :class:`Loading`. The loads the solvers take (``gravity(plane) -> (mass, cog)``,
see :mod:`trihydro.stability.loads`) are in :mod:`.fluids`: :class:`FreeSurfaceCorrection`
(method ``fsm``) and :class:`FluidShift` (method ``shift``).
"""
from __future__ import annotations

import math

import numpy as np

from ..constants import MAX_DENSITY, RHO_SEA
from ..errors import ConvergenceError, TrihydroError, captured, replay
from ..geometry.plane import normal_from_angles
from ..hydro.calibration import max_free_surface_moment
from ..hydro.tanks import Tank
from .fluids import FluidShift, FreeSurfaceCorrection
from .schema import (META_COG, META_MASS, METHODS, NOMINALLY_FULL, Item, TankFill, _Where,
                     _key_text, check_fsm_trim, parse_into, read_file)




class LoadingCondition:
    """A validated loading file (or mapping), independent of any model.

    Attributes
    ----------
    source : str
    name : str
    lightship : Item or None
        None when the light ship comes from the model (``source = "model"`` or no table).
    lightship_from_model : bool
    items : list of Item
    tanks : list of TankFill
    method : str or None
        The file's ``[fluids] method``, if given.
    nominally_full : float or None
    fsm_trim : str, float or None
        The file's ``[fluids] fsm_trim``, if given.
    """

    def __init__(self, source="loading"):
        self.source = source
        self.name = None
        self.lightship = None
        self.lightship_from_model = False
        self.items = []
        self.tanks = []
        self.method = None
        self.nominally_full = None
        self.fsm_trim = None
        self.lightship_table = True
        self._where = _Where(source, "", "json")

    def error(self, path, message, value=None, show_value=True):
        return self._where.error(path, message, value, show_value)

    def resolve(self, body, method=None, nominally_full=None, fsm_trim=None):
        """Check the condition against a model and compute every contribution.

        Parameters
        ----------
        body : Body
        method : {"fsm", "shift"}, optional
            Overrides the file's ``[fluids] method`` (default ``fsm``).
        nominally_full : float, optional
            Overrides ``[fluids] nominally_full`` (default 0.98).
        fsm_trim : "equilibrium", "level" or float, optional
            Overrides ``[fluids] fsm_trim`` (default "equilibrium").

        Returns
        -------
        Loading
            With the fluids at heel 0 and trim 0; :meth:`Loading.load` puts them at the
            trim of ``fsm_trim`` for the ``fsm`` method.
        """
        return Loading(self, body, method, nominally_full, fsm_trim=fsm_trim)


def read_loading(path):
    """Read and validate a loading file (``.toml`` or ``.json``): a :class:`LoadingCondition`."""
    data, name, text, fmt = read_file(path)
    return parse_loading(data, source=name, text=text, fmt=fmt)


def parse_loading(data, source="loading", text="", fmt="json"):
    """Validate a loading mapping (the parsed TOML/JSON): a :class:`LoadingCondition`."""
    return parse_into(LoadingCondition(source), data, source, text, fmt)


def lightship_from_meta(body):
    """The light ship from the model's document data, or None if it has none."""
    meta = body.meta or {}
    if META_MASS not in meta and META_COG not in meta:
        return None
    src = body.source or "model"
    if META_MASS not in meta or META_COG not in meta:
        raise TrihydroError("%s: the document data has %s but not %s"
                            % (src, META_MASS if META_MASS in meta else META_COG,
                               META_COG if META_MASS in meta else META_MASS))
    try:
        mass = float(meta[META_MASS])
    except (TypeError, ValueError):
        raise TrihydroError("%s: document data %s = %r: expected a number (t)"
                            % (src, META_MASS, meta[META_MASS]))
    cog = meta[META_COG]
    try:
        if isinstance(cog, str):
            cog = [float(x) for x in cog.replace(";", ",").split(",")]
        cog = [float(x) for x in cog]
    except (TypeError, ValueError):
        cog = []
    if len(cog) != 3 or not all(math.isfinite(x) for x in cog):
        raise TrihydroError('%s: document data %s = %r: expected "x,y,z" (m)'
                            % (src, META_COG, meta[META_COG]))
    if not (mass > 0 and math.isfinite(mass)):
        raise TrihydroError("%s: document data %s = %r: the light ship's mass must be %s"
                            % (src, META_MASS, meta[META_MASS],
                               "positive" if not mass > 0 else "finite"))
    return Item("lightship", mass, cog, "lightship")


# ---------------------------------------------------------------------------------------
# Resolved against a model

#: Columns of the loading listing and their units.
LISTING_UNITS = {"item": "", "kind": "", "fill": "%", "volume": "m3", "density": "t/m3",
                 "mass": "t", "lcg": "m", "tcg": "m", "vcg": "m", "fsm": "t.m",
                 "status": ""}
LISTING_KEYS = tuple(LISTING_UNITS)


#: A nominally-full threshold below this (the IS Code's is 0.98) gets a note.
NOMINALLY_FULL_LOW = 0.9


class TankLoad:
    """One tank of a resolved loading: the tank, its fluid amount and treatment.

    ``free`` tanks have a free surface that moves (or counts in the FSM); the others are
    solid weights at their upright centre (empty, full, nominally full, or switched off).
    """

    def __init__(self, tank, moulded, fill_spec, rule, upto=NOMINALLY_FULL,
                 normal=(0.0, 0.0, 1.0)):
        self.tank = tank
        self.name = tank.name
        self.moulded = float(moulded)
        self.spec = fill_spec
        self.fill = self.moulded / tank.capacity
        # The fluid at the loading's reference attitude (heel 0; trim 0 unless the FSM
        # method asks for the equilibrium trim).
        self.upright = tank.state(normal, moulded=self.moulded, warm=False)
        self.mass = self.upright.mass
        self.treatment = rule
        self.free = rule in ("actual", "max") and self.upright.status == "partial"
        self.fsm_t = 0.0
        self.fsm_fill = None
        if rule == "max":
            # Consumables (IS Code Part B 3.1.3.2): the largest FSM between the filling
            # limits, whatever the present fill.
            self.fsm_t, self.fsm_fill = max_free_surface_moment(tank, upto)
        elif self.free:
            self.fsm_t = self.upright.fsm_t

    @property
    def status(self):
        st = self.upright.status
        if st == "partial" and not self.free:
            return {"nominally full": "nominally full", "none": "no free surface"}.get(
                self.treatment, "solid")
        if self.treatment == "max":
            return "%s, max FSM" % st
        return st


class Loading:
    """A loading condition resolved against a model.

    Attributes
    ----------
    condition : LoadingCondition
    body : Body
    method : {"fsm", "shift"}
    nominally_full : float
    lightship : Item
    items : list of Item
    tanks : list of TankLoad
        Every tank of the model (those the file does not name are empty).
    mass : float
        Total mass (t).
    cog : ndarray, shape (3,)
        Centre of gravity with every fluid at its upright centre (solid).
    fsm : float
        Σ ρ_f μ i_T of the free tanks at upright (t·m).
    ggv : float
        Virtual rise of G, fsm / mass (m).
    trim : float
        The trim (deg, heel 0) at which the fluids' surfaces, centres and i_T are taken.
    fsm_trim : "equilibrium", "level" or float
        Where :meth:`load` puts them for the ``fsm`` method.
    notes : list of str
    """

    def __init__(self, condition, body, method=None, nominally_full=None, trim=0.0,
                 fsm_trim=None, tanks=None):
        self.condition = condition
        self.body = body
        self.notes = []
        self.trim = float(trim)
        ft = fsm_trim if fsm_trim is not None else condition.fsm_trim
        self.fsm_trim = check_fsm_trim("equilibrium" if ft is None else ft)
        self._tank_objects = dict(tanks or {})
        normal = normal_from_angles(0.0, self.trim)
        W = condition
        src = condition.source
        self.method = method or condition.method or "fsm"
        if self.method not in METHODS:
            raise TrihydroError("%s: unknown fluid method %r (use fsm or shift)"
                                % (src, self.method))
        nf = nominally_full if nominally_full is not None else condition.nominally_full
        self.nominally_full = NOMINALLY_FULL if nf is None else float(nf)
        if not (0.0 < self.nominally_full <= 1.0):
            raise TrihydroError("%s: nominally full threshold %r out of range (0, 1]"
                                % (src, nf))
        if self.nominally_full < NOMINALLY_FULL_LOW:
            self.notes.append("%s: nominally full at %g %%, well below the IS Code's 98 %% "
                              "(Part B 3.1.2): tanks filled above it have no free-surface "
                              "effect" % (src, 100 * self.nominally_full))
        # Light ship
        if condition.lightship is not None:
            self.lightship = condition.lightship
        else:
            ls = lightship_from_meta(body)
            if ls is None:
                if not condition.lightship_table:
                    raise TrihydroError(
                        '%s: missing table [lightship] (mass and cog), and the model %s has '
                        'no light ship in its document data (%s, %s)'
                        % (src, body.source or "", META_MASS, META_COG))
                raise W.error(("lightship", "source"), "the model %s has no light ship in "
                              "its document data (%s, %s)" % (body.source or "", META_MASS,
                                                               META_COG), "model")
            self.lightship = ls
            self.notes.append("%s: light ship %.6g t at (%.4g, %.4g, %.4g) from the model's "
                              "document data" % (src, ls.mass, *ls.cog))
        self.items = list(condition.items)
        # Tanks
        comps = {c.name: c for c in body.tanks}
        named = {}
        for tf in condition.tanks:
            if tf.name not in comps:
                have = (", ".join('"%s"' % n for n in comps) if comps
                        else "none (no component has the role tank)")
                raise W.error(tf.path, 'the model %s has no tank "%s"; its tanks: %s'
                              % (body.source or "", tf.name, have), show_value=False)
            named[tf.name] = tf
        self.tanks = []
        for name, comp in comps.items():
            tf = named.get(name)
            if tf is None:
                tank = self._tank_objects.get(name) or Tank(
                    comp, density=comp.density if comp.density is not None else 1.0)
                self._tank_objects[name] = tank
                self.tanks.append(TankLoad(tank, 0.0, None, "empty", normal=normal))
                continue
            if tf.density is None and comp.density is None:
                raise W.error(tf.path, 'no fluid density: the model gives none for this tank; '
                              'add fluid = "sea water" (or another name) or density = ... '
                              "(t/m³)", show_value=False)
            tank = self._tank_objects.get(name)
            if tank is None:
                try:
                    tank = Tank(comp, density=tf.density, permeability=tf.permeability,
                                pipe=tf.pipe)
                except TrihydroError as exc:
                    raise W.error(tf.path, str(exc), show_value=False)
                self._tank_objects[name] = tank
            moulded = self._moulded(tank, tf)
            fill = moulded / tank.capacity
            rule = tf.free_surface
            # IS Code Part B 3.1.2 drops the FSM of a nominally full tank; a consumable's
            # "max" (3.1.3.2) holds whatever the present fill, 99 % as 100 %.
            if rule == "actual" and 0.0 < fill < 1.0 and fill >= self.nominally_full - 1e-12:
                rule = "nominally full"
            self.tanks.append(TankLoad(tank, moulded, tf, rule, self.nominally_full, normal))
        _check_spaces(self, named)
        empty = [t.name for t in self.tanks if t.spec is None]
        if empty:
            self.notes.append("%s: tanks not in the loading are empty: %s"
                              % (src, ", ".join(empty)))
        self._totals()

    def _moulded(self, tank, tf):
        """Moulded volume under the surface for a tank's fill, with range checks."""
        W = self.condition
        mu = tank.permeability
        rho = tank.density
        v = tf.value
        path = tf.path + (tf.kind,)
        if tf.kind == "fill":
            return v * tank.capacity
        if tf.kind == "volume":
            cap = mu * tank.capacity
            if v > cap * (1 + 1e-9):
                raise W.error(path, "more than the tank holds (%.6g m³ = %.6g m³ × "
                              "permeability %g)" % (cap, tank.capacity, mu), v)
            return min(v / mu, tank.capacity)
        if tf.kind == "mass":
            cap = rho * mu * tank.capacity
            if v > cap * (1 + 1e-9):
                raise W.error(path, "more than the tank holds (%.6g t of fluid at %g t/m³)"
                              % (cap, rho), v)
            return min(v / (rho * mu), tank.capacity)
        H = tank.pipe_height
        if v > H * (1 + 1e-12) + 1e-12:
            raise W.error(path, "out of range 0..%.6g m (the sounding pipe's height in the "
                          "tank, from %.6g to %.6g m)" % (H, tank.foot, tank.head), v)
        s = v if tf.kind == "sounding" else H - v
        return tank.moulded_from_sounding(min(max(s, 0.0), H))

    def _totals(self):
        # Each mass is finite, but their sum or a moment may not be (two items of 1.7e308
        # t): computed without numpy's warnings, then refused by name.
        with np.errstate(over="ignore", invalid="ignore"):
            m = self.lightship.mass
            mom = self.lightship.mass * self.lightship.cog
            for it in self.items:
                m += it.mass
                mom = mom + it.mass * it.cog
            for t in self.tanks:
                m += t.mass
                mom = mom + t.mass * t.upright.cog
            fsm = float(sum(t.fsm_t for t in self.tanks))
            fm = self.lightship.mass * self.lightship.cog
            for it in self.items:
                fm = fm + it.mass * it.cog
            for t in self.tanks:
                if not t.free:
                    fm = fm + t.mass * t.upright.cog
        src = self.condition.source
        if not math.isfinite(m):
            raise TrihydroError("%s: the total mass of the condition overflows (the light "
                                "ship, items and tanks add up to more than %.3g t): check "
                                "the masses" % (src, np.finfo(float).max))
        if not (np.all(np.isfinite(mom)) and np.all(np.isfinite(fm)) and math.isfinite(fsm)):
            raise TrihydroError("%s: the moments of the condition's masses (mass × centre, "
                                "t·m) or its free-surface moments overflow: check the masses "
                                "(total %.6g t) and centres" % (src, m))
        self.mass = float(m)
        _check_sinks(self)
        self.cog = mom / m
        self.fsm = fsm
        self.ggv = self.fsm / self.mass
        self.fixed_mass = float(self.lightship.mass + sum(it.mass for it in self.items)
                                + sum(t.mass for t in self.tanks if not t.free))
        self.fixed_moment = fm

    def check_cogs(self, where, allow=False, notes=None, hint="pass --allow-outside-cog"):
        """The far-outside rule on every centre of gravity: :func:`check_cogs`."""
        check_cogs(self, where, allow, notes, hint)

    @property
    def kg(self):
        return float(self.cog[2])

    @property
    def kg_v(self):
        return float(self.cog[2] + self.ggv)

    @property
    def free_tanks(self):
        return [t for t in self.tanks if t.free]

    def rows(self):
        """The listing: one row per item (keys :data:`LISTING_KEYS`) and a total row."""
        out = []
        ls = self.lightship
        out.append(_row(ls.name, "lightship", ls.mass, ls.cog))
        for it in self.items:
            out.append(_row(it.name, "item", it.mass, it.cog))
        for t in self.tanks:
            r = _row(t.name, "tank", t.mass, t.upright.cog, fsm=t.fsm_t)
            if t.upright.status == "empty":
                r.update(lcg=None, tcg=None, vcg=None)        # no fluid, no centre
            r.update(fill=100.0 * t.fill, volume=t.upright.volume, density=t.tank.density,
                     status=t.status)
            out.append(r)
        out.append(_row("total", "", self.mass, self.cog, fsm=self.fsm))
        return out

    def summary(self):
        """Totals: mass, G (solid), FSM, GG_v and KG_v, and the method."""
        return {"source": self.condition.source, "name": self.condition.name,
                "method": self.method, "nominally_full": self.nominally_full,
                "mass": self.mass, "lcg": float(self.cog[0]), "tcg": float(self.cog[1]),
                "vcg": float(self.cog[2]), "kg": self.kg, "fsm": self.fsm, "ggv": self.ggv,
                "kg_v": self.kg_v, "trim": self.trim, "fsm_trim": self.fsm_trim}

    def at_trim(self, trim):
        """This condition with the fluids taken at another trim (deg, heel 0)."""
        if float(trim) == self.trim:
            return self
        new = Loading(self.condition, self.body, self.method, self.nominally_full, trim,
                      self.fsm_trim, self._tank_objects)
        new.notes = list(self.notes)
        return new

    def load(self, method=None, rho=RHO_SEA, tol=1e-7, max_pass=20):
        """The solver's load for a fluid method (default this loading's).

        ``shift``: :class:`FluidShift`. ``fsm``: :class:`FreeSurfaceCorrection` with the
        fluids (centres and i_T) at heel 0 and the trim of ``fsm_trim``: "level" (0), a
        number (deg), or "equilibrium", the trim at which the body floats with that very
        correction, found by fixed-point passes (fluids at a trim, equilibrium, its trim,
        ...) until the trim changes by less than ``tol`` degrees; the last equilibrium
        is kept as ``load.equilibrium``. ``rho`` is the sea's density for that solve.
        """
        method = method or self.method
        if method == "shift":
            return FluidShift(self.at_trim(0.0))
        if method != "fsm":
            raise TrihydroError("unknown fluid method %r (use fsm or shift)" % method)
        if self.fsm_trim == "level":
            return FreeSurfaceCorrection(self.at_trim(0.0))
        if self.fsm_trim != "equilibrium":
            return FreeSurfaceCorrection(self.at_trim(self.fsm_trim))
        from ..stability.equilibrium import solve_equilibrium
        ld = self.at_trim(0.0)
        if not any(t.moulded > 0 for t in ld.tanks):
            load = FreeSurfaceCorrection(ld)          # no fluid: nothing depends on trim
            return load
        for _ in range(max_pass):
            load = FreeSurfaceCorrection(ld)
            # Only the kept equilibrium's notes are said: each pass's solve would note its
            # own (a capsize at each intermediate trim).
            records = []
            try:
                with captured() as records:
                    eq = solve_equilibrium(self.body, load, rho=rho)
            except TrihydroError:
                replay(records)
                raise
            load.equilibrium = eq
            if abs(eq.trim - ld.trim) <= tol:
                replay(records)
                return load
            ld = ld.at_trim(eq.trim)
        replay(records)
        raise ConvergenceError(
            "%s: the equilibrium trim of the free-surface correction did not settle in %d "
            "passes (last %.9g deg, before %.9g deg); set [fluids] fsm_trim = \"level\" or "
            "a trim" % (self.condition.source, max_pass, eq.trim, ld.trim))

    def with_fill(self, tank_name, fill):
        """A copy of the condition with one tank's fill (fraction) replaced, resolved."""
        lc = self.condition
        new = LoadingCondition(lc.source)
        new.__dict__.update(lc.__dict__)
        new.tanks = [t for t in lc.tanks if t.name != tank_name]
        old = next((t for t in lc.tanks if t.name == tank_name), None)
        comp = {c.name: c for c in self.body.tanks}
        if tank_name not in comp:
            have = ", ".join('"%s"' % n for n in comp) or "none"
            raise TrihydroError('%s: no tank "%s" (its tanks: %s)'
                                % (self.body.source or "model", tank_name, have))
        tf = TankFill(tank_name, "fill", fill,
                      density=old.density if old else None,
                      fluid=old.fluid if old else None,
                      permeability=old.permeability if old else None,
                      free_surface=old.free_surface if old else "actual",
                      pipe=old.pipe if old else None,
                      path=("tanks", tank_name))
        new.tanks.append(tf)
        return Loading(new, self.body, self.method, self.nominally_full, 0.0, self.fsm_trim,
                       self._tank_objects)


def check_cogs(ld, where, allow=False, notes=None, hint="pass --allow-outside-cog"):
    """Refuse a centre of gravity far outside the model (the rule of ``--cog``,
    :func:`trihydro.stability.loads.check_cog`): the condition's total, then the
    light ship's and each item's (a small item in mm leaves the total plausible).

    Parameters
    ----------
    ld : Loading
    where : str
        What gave the total, for its message.
    allow : bool
        ``--allow-outside-cog``: notes instead of the error.
    notes : list, optional
        Where the notes go (default the loading's).
    hint : str
        How to allow it (the option, or the request key of the service).
    """
    from ..stability.loads import check_cog
    notes = ld.notes if notes is None else notes
    ls = ld.lightship
    if ls.path is None:
        parts = [("%s: the light ship's centre of gravity (document data %s)"
                  % (ld.body.source or "model", META_COG), ls.cog)]
    else:
        parts = [(_item_where(ld, ls), ls.cog)]
    parts += [(_item_where(ld, it), it.cog) for it in ld.items]
    for w, g in [(where, ld.cog)] + parts:
        check_cog(ld.body, g, w, allow=allow, notes=notes, hint=hint)


def _item_where(ld, it):
    """``file, line N: [items.NAME] the centre of gravity``, for messages."""
    W = ld.condition._where
    key = _key_text(it.path, show_value=False)
    if isinstance(it.path[-1], int):
        # [[items]]: the finder of lines would give the first entry's: #N and the name.
        line = None
        key += ' (item "%s")' % it.name
    else:
        line = W.line(it.path + ("cog",)) or W.line(it.path)
    loc = W.name + (", line %d" % line if line else "")
    return "%s: %s the centre of gravity" % (loc, key)


def _check_spaces(ld, named):
    """A filled tank wholly outside the hulls, or two filled tanks that overlap (see
    :mod:`trihydro.hydro.spaces`): the weight would be wrong, silently."""
    W = ld.condition
    full = {t.name for t in ld.tanks if t.moulded > 0}
    model = ld.body.source or "model"
    for name, d in getattr(ld.body, "space_outside", {}).items():
        if name in full and d["wholly"]:
            raise W.error(named[name].path, 'the tank lies wholly outside the hulls of the '
                          'model %s (%.6g m³): its fluid would not be in the ship'
                          % (model, d["volume"]), show_value=False)
    for a, b, v in getattr(ld.body, "space_overlaps", []):
        if a in full and b in full:
            raise W.error(named[b].path, 'tanks "%s" and "%s" of the model %s overlap '
                          '(about %.4g m³ lies in both) and both hold fluid: the fluid '
                          'there would count twice; fill only one of them'
                          % (a, b, model, v), show_value=False)


def _check_sinks(ld):
    """Refuse a mass no accepted water could float, note one that sinks in sea water."""
    from ..stability.equilibrium import body_volume, check_mass
    src = ld.condition.source
    check_mass(ld.body, ld.mass, MAX_DENSITY, what="%s: the condition (in the "
               "densest water accepted, %g t/m³)" % (src, MAX_DENSITY))
    full = RHO_SEA * body_volume(ld.body)
    if ld.mass >= full:
        ld.notes.append("%s: the condition's mass %.6g t is not less than the fully "
                        "submerged displacement of %s in sea water (rho %g t/m³), %.6g t: "
                        "it sinks in sea water"
                        % (src, ld.mass, ld.body.source or "the model", RHO_SEA, full))


def _row(name, kind, mass, cog, fsm=0.0):
    # Coordinates below 1e-10 m are round-off (a centreline tank's TCG): shown as 0.
    c = [0.0 if abs(float(x)) < 1e-10 else float(x) for x in cog]
    return {"item": name, "kind": kind, "fill": None, "volume": None, "density": None,
            "mass": float(mass), "lcg": c[0], "tcg": c[1], "vcg": c[2], "fsm": float(fsm),
            "status": None}


def load_loading(path, body, method=None, nominally_full=None):
    """Read a loading file and resolve it against a model: a :class:`Loading`."""
    return read_loading(path).resolve(body, method, nominally_full)
