"""Damage stability on the exact mesh: lost buoyancy, added weight, residual criteria.

Lost buoyancy (constant displacement; MSC.1/Circ.1461 §6), the final stage
------------------------------------------------------------------------------
The flooded spaces' volume under the waterplane, times μ, stops displacing: the damaged
body is the hulls less μ × each flooded space (:class:`~trihydro.damage.model.DamagedBody`).
The ship keeps its mass less the liquids lost from breached tanks (IBC 2.7.3: a breached
tank's contents run out and sea water fills it to the final waterplane). The free-floating
equilibrium (sinkage, heel and trim all free) of that body under that load is solved by the
intact solver; GM, the GZ curve (free trim) and KN follow on the damaged body. At every
heel the waterplane inside an open compartment is the sea's.

Added weight (Circ.1461 §9), intermediate stages (:mod:`trihydro.damage.stages`)
------------------------------------------------------------------------------
Floodwater is a fluid of given mass in the flooded spaces (sea water, permeability μ),
with its free surface found at every attitude by the tank machinery, while breached tanks'
cargo runs out: at stage i of n the floodwater is i/n of the final stage's and the
cargo (1 − i/n) of what it was (a solid weight at its intact centre). At i = n the
floodwater's free surface lies in the sea's waterplane: the same equilibrium as lost
buoyancy.

Both methods give the same righting moment, not the same GZ: with the floodwater level
with the sea at every heel, the added-weight ship has Δ_AW = Δ + ρ Σ μ V_wet(φ) and the
same moment RM(φ) = Δ·GZ_LB(φ) = Δ_AW·GZ_AW(φ). Each final-stage point reports both
(``gz``, ``rm`` by lost buoyancy; ``gz_aw``, ``rm_aw``, ``displacement_aw`` by added
weight, computed independently from the intact hulls and the compartments' own clips).
"""
from __future__ import annotations

import os

import numpy as np

from ..errors import ConvergenceError, TrihydroError, note, prefixed
from ..constants import RHO_SEA
from ..hydro.body import Body
from ..hydro.kernel import wet_state
from ..hydro.references import perpendiculars
from ..jsonable import plain
from ..stability.equilibrium import solve_equilibrium
from ..stability.gz import gz_curve
from ..stability.search import immersion_on_curve, vanishing_on_curve
from ..stability.openings import check_points, dry_deck_edge
from ..stability.records import is_capsized
from ..stability.loads import FixedWeight
from . import criteria as dcrit
from .cases import DamageCase, Opening
from .model import DamagedBody, check_compartments, permeabilities, space_solid, spaces_of
from .records import (_KINK, TOL_LEVER, _equilibrium_dict, _gm_note, _intact_dict,  # noqa: F401
                      _quiet_kinks)
from .stages import StageLoad, _judge_stages, _stages, check_stages  # noqa: F401 (the API)


#: Default heels of the final-stage GZ curve (deg, on the side the ship heels to).
HEELS = tuple(2.5 * i for i in range(25))
METHODS = ("lost-buoyancy", "added-weight")


# ---------------------------------------------------------------------------------------
# Loads

def _condition_without(loading, names):
    """A copy of a loading condition with the named tanks emptied."""
    from ..loading.resolve import LoadingCondition
    lc = loading.condition
    new = LoadingCondition(lc.source)
    new.__dict__.update(lc.__dict__)
    new.tanks = [t for t in lc.tanks if t.name not in names]
    return new


class _Source:
    """What a case needs of the user's loading: build the load for any body, with or
    without some tanks' contents."""

    def __init__(self, body, loading, fluids=None):
        from ..loading.resolve import Loading, LoadingCondition, read_loading
        self.body = body
        self.fluids = fluids
        if isinstance(loading, (str, os.PathLike)):
            loading = read_loading(loading)
        if isinstance(loading, LoadingCondition):
            loading = loading.resolve(body, method=fluids)
        if isinstance(loading, tuple) and len(loading) == 2:
            loading = FixedWeight(*loading)
        if loading is None:
            from ..loading.resolve import lightship_from_meta
            ls = lightship_from_meta(body)
            if ls is None:
                raise TrihydroError("%s: no loading given and no light ship in the model"
                                    % (body.source or "model"))
            loading = FixedWeight(ls.mass, ls.cog)
        self.loading = loading
        self.is_condition = isinstance(loading, Loading)
        if not self.is_condition and not callable(getattr(loading, "gravity", None)):
            raise TrihydroError("damage: the loading must be a loading condition, a file, "
                                "(mass, cog) or a load with gravity(plane)")

    def tank_contents(self):
        """{tank name: (mass t, upright cog (3,))} of the tanks that hold fluid."""
        if not self.is_condition:
            return {}
        return {t.name: (t.mass, t.upright.cog.copy()) for t in self.loading.tanks
                if t.mass > 0}

    def load(self, body, without=(), trim=None):
        """The solver's load on ``body`` with the tanks ``without`` emptied; ``trim``
        (deg): the fsm method's fluids taken at that trim instead of its own rule."""
        if not self.is_condition:
            return self.loading
        from ..loading.resolve import Loading
        ld = self.loading
        lc = _condition_without(ld, set(without)) if without else ld.condition
        res = Loading(lc, body, ld.method, ld.nominally_full,
                      fsm_trim=ld.fsm_trim if trim is None else float(trim))
        return res.load(rho=RHO_SEA)

    def fsm_at_equilibrium(self):
        """Whether the fsm method takes the fluids at the trim of the equilibrium itself
        (then a load with more weights on it needs its own fixed point)."""
        return (self.is_condition and self.loading.method == "fsm"
                and self.loading.fsm_trim == "equilibrium")


# ---------------------------------------------------------------------------------------
# Small pieces

def _wet(solid, plane):
    """(volume, centre) of a closed solid under a plane (whole volume if under water)."""
    st = wet_state(solid, plane, check=False)
    return st.volume, st.cob


def _openings(plane, openings):
    out = []
    for o in openings:
        h = float(plane.heights(o.point))
        out.append({"name": o.name, "point": [float(x) for x in o.point],
                    "progressive": o.progressive, "height": h, "submerged": h < 0,
                    "immersion_angle": None})
    return out


# ---------------------------------------------------------------------------------------
# One case

class DamageResult(dict):
    """A case's result: the JSON dict (keys in docs/damage.md), with the solver objects
    as attributes (``body`` the damaged body, ``equilibrium``, ``gz``, ``stages``)."""

    body = None
    equilibrium = None
    gz = None
    stage_results = None


def _flooded_set(body, case, intact_plane, notes):
    """Names flooded: the case's, their cross-flooding groups, and spaces open to the sea
    under the intact waterplane."""
    names = list(case.compartments)
    for g in case.cross_flooding:
        if any(n in names for n in g):
            extra = [n for n in g if n not in names]
            if extra:
                note(notes, "cross-flooding: %s flood with %s (final stage)"
                     % (", ".join(extra), ", ".join(n for n in g if n in names)))
                names += extra
    for c in spaces_of(body):
        if c.extra.get("open_to_sea") and c.name not in names:
            if intact_plane is None or float(intact_plane.heights(c.vertices).min()) < 0:
                note(notes, 'compartment "%s" is open to the sea under water: flooded in '
                     "this case whatever the case says" % c.name)
                names.append(c.name)
    return names


def solve(body, loading, case, criteria=None, method="lost-buoyancy", stages=5, heels=None,
          openings=(), fluids=None, rho=RHO_SEA, x_ref=None, x_ap=None, x_fp=None,
          intact=None, stage_gz=False, heeling=None):
    """Damage stability of one case.

    Parameters
    ----------
    body : Body
        The intact model, with its compartments and tanks.
    loading : Loading, LoadingCondition, path, (mass, cog), a load, or None
        The intact loading (None: the model's light ship).
    case : DamageCase or dict
        ``{"name", "compartments", "permeability"?, "cross_flooding"?}``.
    criteria : str or dict, optional
        Residual criteria (a file, a bundled name: marpol, ibc, igc, icll, solas90).
    method : {"lost-buoyancy", "added-weight"}
        The method of the headline numbers; the final stage is always solved by lost
        buoyancy (the criteria use it), and ``added-weight`` adds the stages.
    stages : int
        Intermediate stages of the added-weight method (equal floodwater increments).
    heels : sequence of float, optional
        Heels (deg, ≥ 0, on the side the ship heels to) of the final GZ curve; default
        0..60 in 2.5° steps. The equilibrium heel is added.
    openings : list of Opening or (name, (3,))
        Openings to progressive flooding.
    fluids : {"fsm", "shift"}, optional
        Fluid method of the loading (default the loading's).
    x_ap, x_fp : float, optional
        Stations (m) of the aft and forward perpendiculars of the draft marks; each one
        not given is the model's document text ``trihydro.ap``/``trihydro.fp``, else the
        end of the design waterline, with a note
        (:func:`trihydro.hydro.references.perpendiculars`, the intact commands' rule).
    intact : Equilibrium, optional
        The intact equilibrium, if already solved (a batch of cases shares it).
    stage_gz : bool
        Added weight: also the GZ curve of every stage (floodwater of fixed mass, its free
        surface re-found at every heel), on the heels of the final curve.
    heeling : dict, optional
        Passenger ships' heeling-moment inputs (a cases file's ``[heeling]`` table, see
        :mod:`trihydro.damage.heeling`): the moments of crowding, survival craft and wind
        at the damaged equilibrium, for the criteria's ``heeling = true``.

    Returns
    -------
    DamageResult
    """
    if isinstance(case, dict):
        case = DamageCase.from_dict(case)
    if method not in METHODS:
        raise TrihydroError("damage: unknown method %r (use %s)" % (method, ", ".join(METHODS)))
    stages = check_stages(stages)
    case.check(body)
    notes = list(check_compartments(body))
    x_ref = body.x_mid if x_ref is None else float(x_ref)
    # The draft marks' perpendiculars: the intact commands' rule, on the intact model (the
    # note, when the waterline's ends stand in, goes to the case's notes; the CLI logs it
    # once for all cases).
    x_ap, x_fp, perp_how = perpendiculars(body, x_ap, x_fp, notes=notes, say=False)
    ops = [o if isinstance(o, Opening) else Opening(str(o[0]), np.asarray(o[1], float))
           for o in openings]
    check_points(body, [(o.name, o.point) for o in ops], "opening")
    src = _Source(body, loading, fluids)
    if intact is None:
        intact = solve_equilibrium(body, src.load(body), rho=rho, x_ref=x_ref, ap=x_ap,
                                   fp=x_fp)
    names = _flooded_set(body, case, intact.plane, notes)
    comps = {c.name: c for c in spaces_of(body)}
    cands = [permeabilities(comps[n], case.permeability.get(n), case.cargo) for n in names]
    width = max(len(c) for c in cands)
    results = []
    for j in range(width):
        mus = [c[min(j, len(c) - 1)] for c in cands]
        with prefixed('damage case "%s": ' % case.name):
            results.append(_solve_one(body, src, case, names, mus, criteria, method,
                                      stages, heels, ops, rho, x_ref, x_ap, x_fp, intact,
                                      list(notes), stage_gz, heeling))
    res = results[0]
    if len(results) > 1:
        res = min(results, key=_severity)
        note(res["notes"], "liquid spaces take the worse of permeabilities %s: %s here"
             % (" and ".join("%g" % m for m in sorted({m for c in cands for m in c})),
                ", ".join("%s %g" % (f["name"], f["permeability"]) for f in res["flooded"])
                or "none flooded (0)"))
    res["intact"] = _intact_dict(intact, x_ap, x_fp)
    res["perpendiculars"] = {"ap": x_ap, "fp": x_fp, "lpp": x_fp - x_ap, "source": perp_how}
    return res


def _one_per_heel(points):
    """A curve's points by heel magnitude, once each: the equilibrium heel is both asked
    for and found by the curve as its own zero (the two agree to round-off, 1e-14 deg);
    the first, the one asked for, stays."""
    out = []
    for p in sorted(points, key=lambda q: abs(q.heel)):
        if out and abs(abs(p.heel) - abs(out[-1].heel)) < 1e-9:
            continue
        out.append(p)
    return out


def _severity(r):
    """Sort key, the worse first: not floating; more criteria failed; lower s; less area
    under the residual GZ curve; more heel."""
    if r["status"] != "floats":
        return (0, 0.0, 0.0)
    failed = sum(1 for c in r["criteria"] if c["passed"] is False)
    s = r["s_factor"]["s"] if r.get("s_factor") else 1.0
    return (1, -failed, s, r["gz"]["area"], -abs(r["equilibrium"]["heel"]))


def _solve_one(body, src, case, names, mus, criteria, method, stages, heels, ops, rho,
               x_ref, x_ap, x_fp, intact, notes, stage_gz=False, heeling=None):
    comps = {c.name: c for c in spaces_of(body)}
    flooded = [(comps[n], mu) for n, mu in zip(names, mus) if mu > 0]
    dry = [n for n, mu in zip(names, mus) if mu <= 0]
    if dry:
        note(notes, "%s: permeability 0, not flooded (contents kept)" % ", ".join(dry))
    contents = src.tank_contents()
    lost = [c.name for c, _ in flooded if c.role == "tank" and c.name in contents]
    res = DamageResult(name=case.name, compartments=list(case.compartments),
                       flooded_spaces=list(names), method=method, status="floats",
                       flooded=[], lost_liquids=[{"tank": n, "mass": contents[n][0],
                                                  "cog": contents[n][1].tolist()}
                                                 for n in lost],
                       flooded_volume=0.0, floodwater_mass=0.0, equilibrium=None,
                       gm=None, gz=None, criteria=[], passed=None, s_factor=None,
                       openings=[], stages=[], notes=notes,
                       methods={"equilibrium": "lost buoyancy (constant displacement), "
                                "MSC.1/Circ.1461 §6",
                                "gm": "lost buoyancy", "gz": "lost buoyancy, free trim",
                                "gz_aw": "added weight, floodwater level with the sea",
                                "criteria": "lost buoyancy, final stage"})
    for n in lost:
        note(notes, 'tank "%s" is breached: its %.6g t of contents are lost and sea water '
             "fills it to the final waterplane (IBC 2.7.3)" % (n, contents[n][0]))
    dbody = DamagedBody(body, flooded)
    res.body = dbody
    load = src.load(dbody, without=lost)
    mass, _ = load.gravity(intact.plane)
    vol = dbody.volume()
    res["mass"] = float(mass)
    if mass >= rho * vol * (1.0 - 1e-9):
        res["status"] = "sinks"
        res["shortfall"] = float(mass - rho * vol)
        res["flooded_volume"] = res["floodwater_mass"] = None
        res["passed"] = False
        note(notes, "the damaged ship sinks: its mass %.6g t exceeds the buoyancy left, "
             "%.6g t, by %.6g t" % (mass, rho * vol, mass - rho * vol))
        return res
    try:
        eq = solve_equilibrium(dbody, load, rho=rho, x_ref=x_ref, normal0=intact.plane.normal,
                               tol_lever=TOL_LEVER, ap=x_ap, fp=x_fp)
    except ConvergenceError as exc:
        # No floating state: no drafts, and no floodwater figures to report (null).
        res["status"] = "no equilibrium"
        res["passed"] = False
        res["flooded_volume"] = res["floodwater_mass"] = None
        note(notes, "no damaged equilibrium found (capsize?): %s" % exc)
        return res
    notes.extend(eq.notes)
    if is_capsized(eq.heel, eq.trim):
        # The state found lies on its side or end: its drafts (thousands of metres off the
        # marks) and GM describe no ship afloat, so none is reported (null, "-" in the
        # table), nor floodwater; the note keeps the attitude found.
        res["status"] = "capsizes"
        res["passed"] = False
        res["flooded_volume"] = res["floodwater_mass"] = None
        note(notes, "the damaged ship capsizes (heel %.1f deg, trim %.1f deg): no draft, GM "
             "or floodwater is reported for that state" % (eq.heel, eq.trim))
        return res
    res.equilibrium = eq
    plane = eq.plane
    res["equilibrium"] = _equilibrium_dict(eq, x_ap, x_fp)
    res["gm"] = eq.gmt
    # Floodwater at the final waterplane.
    solids = {c.name: space_solid(body, c) for c, _ in flooded}
    fv = fm = 0.0
    for c, mu in flooded:
        v, g = _wet(solids[c.name], plane)
        res["flooded"].append({"name": c.name, "role": c.role, "permeability": mu,
                               "wet_volume": v, "floodwater": mu * v,
                               "floodwater_mass": rho * mu * v,
                               "centre": [float(x) for x in g]})
        fv += mu * v
        fm += rho * mu * v
    res["flooded_volume"] = fv
    res["floodwater_mass"] = fm
    # Openings at the equilibrium.
    res["openings"] = _openings(plane, ops)
    # The final-stage GZ curve on the side the ship heels to.
    side = -1.0 if eq.heel < -1e-9 else 1.0
    hs = np.asarray(HEELS if heels is None else heels, float)
    if np.any(hs < 0):
        raise TrihydroError("damage: heels are measured on the side the ship heels to and "
                            "must be >= 0 (got %s)" % hs[hs < 0][:3].tolist())
    te = abs(eq.heel)
    if te < 1e-9:
        te = 0.0                    # solver round-off on a symmetric case
    # The equilibrium heel is a point of the curve (the range starts there), unless a
    # requested heel is within 1e-6 deg of it.
    if not np.any(np.abs(hs - te) < 1e-6):
        hs = np.append(hs, te)
    hs = np.unique(hs)
    flood = [(o.name, o.point) for o in ops if o.progressive]
    # The deck edge by the intact curve's rule (the tops of pontoons under water intact
    # are no deck edge), judged on the damaged body: its deck going under is θd.
    deck = dry_deck_edge(body, intact.plane)
    with _quiet_kinks():
        gz = gz_curve(dbody, load, side * hs, rho=rho, downflooding=flood or None,
                      x_ref=x_ref, ap=x_ap, fp=x_fp, deck_edge=deck if len(deck) else None)
    res.gz = gz
    notes.extend(n for n in gz.notes if n not in notes and _KINK not in n)
    kink = any(_KINK in n for n in gz.notes)
    pts = _one_per_heel(gz.points)
    disp = float(mass)
    gzp = []
    for p in pts:
        aw = _added_weight_point(body, solids, flooded, p, rho, mass, side)
        g = side * p.gz
        gzp.append({"heel": abs(p.heel), "gz": g, "rm": g * disp, "kn": side * p.kn,
                    "trim": p.trim, "draft": p.draft, "displacement": p.displacement,
                    "gz_aw": aw["gz"], "rm_aw": aw["rm"], "displacement_aw": aw["displacement"],
                    "deck_edge_immersed": p.deck_edge_immersed,
                    "downflooding": list(p.downflooding), "waterplane": p.plane.as_dict()})
    s = gz.summary
    # Immersion angles of the openings (on the curve's side), solved on the exact curve
    # as the intact θf is, not interpolated between the heels.
    hh = np.array([q["heel"] for q in gzp])
    for o in res["openings"]:
        o["immersion_angle"] = immersion_on_curve(gz, o["point"], side)
    prog = [o for o in res["openings"] if o["progressive"]]
    theta_f = min([o["immersion_angle"] for o in prog if o["immersion_angle"] is not None],
                  default=None)
    at_e = min(gzp, key=lambda q: abs(q["heel"] - te))
    # The deck edge at the damaged equilibrium itself.
    res["deck_edge_height"] = float(plane.heights(deck).min()) if len(deck) else None
    deck_dry = res["deck_edge_height"] is None or res["deck_edge_height"] >= 0
    if not deck_dry:
        low = deck[int(np.argmin(plane.heights(deck)))]
        note(notes, "the deck edge is under water at the damaged equilibrium (%.3f m at x = "
             "%.4g m, y = %.4g m): the deck is awash there, and water over it is not in "
             "the computation" % (res["deck_edge_height"], low[0], low[1]))
    res["gz"] = {"side": "starboard" if side > 0 else "port", "points": gzp,
                 "theta_e": te, "theta_f": theta_f, "theta_d": s.get("theta_d"),
                 "gm0": s.get("gm0"), "gm_slope": s.get("gm0_slope"),
                 "trim_mode": gz.trim_mode,
                 "displacement": disp}
    te = float(at_e["heel"])
    res["gz"]["theta_e"] = te
    def vanishing(a, b):
        return vanishing_on_curve(gz, a, b, side)

    tv, rng = dcrit.range_beyond_equilibrium(hh, [q["gz"] for q in gzp], te, vanishing)
    if tv is None and 0 < rng < 20.0:
        # The range then ends where the heels end: a lower bound, not the range, and
        # shorter than the residual rules' ranges (16 deg SOLAS, 20 deg MARPOL, ICLL).
        note(notes, "case %s: GZ is still positive at the last heel, %g deg: the range "
             "(%g deg) and the area are measured to it and are lower bounds; extend the "
             "heels (--heel)" % (case.name, float(hh.max()), rng))
    res["gz"]["theta_v"] = tv
    res["gz"]["range"] = rng
    res["gz"]["area"] = (dcrit.area_under(hh, [q["gz"] for q in gzp], te, te + rng)
                         if rng > 0 else 0.0)
    for o in prog:
        if o["submerged"]:
            note(notes, 'opening "%s" is under water at the damaged equilibrium (%.3f m): '
                 "progressive flooding" % (o["name"], o["height"]))
    if heeling is not None:
        from .heeling import heeling_moments, parse_heeling
        spec = parse_heeling(heeling)           # idempotent: a checked table passes again
        res["heeling"] = heeling_moments(spec, body, plane, eq.draft,
                                         0.0 if te == 0.0 else side, notes)
    rules = None
    if criteria is not None:
        rules = criteria if isinstance(criteria, dict) and "criteria" in criteria else \
            dcrit.load_damage_criteria(criteria)
        curve = {"heel": hh, "gz": [q["gz"] for q in gzp], "theta_e": te,
                 "theta_f": theta_f, "theta_d": s.get("theta_d"), "gm": eq.gmt,
                 "displacement": disp, "count": len(case.compartments),
                 "openings_under": [o["name"] for o in prog if o["submerged"]],
                 "deck_dry": deck_dry, "vanishing": vanishing}
        if res.get("heeling") is not None:
            hm = res["heeling"]
            curve["heeling_moment"] = hm["moment"]
            curve["heeling_from"] = "%s (%s)" % (hm["governing"] or "none", "typed in" if (
                hm["governing"] in hm["typed"]) else "computed")
        out, sf = dcrit.evaluate(rules, curve)
        res["criteria"] = dcrit.rows(out)
        res["criteria_source"] = rules["source"]
        res["s_factor"] = sf
        res["passed"] = all(r.passed for r in out)
        hm = res.get("heeling")
        if sf is not None and hm is not None and hm["moment"] > 0:
            # SOLAS II-1 Reg. 7-2.4.1.1: s_mom = (GZmax − 0.04)·Δ/M_heel, at most 1 (Δ the
            # intact displacement).
            sf["s_mom"] = min(1.0, max(0.0, (sf["gz_max"] - 0.04) * intact.displacement
                                       / hm["moment"]))
            sf["s_final_mom"] = sf["s"] * sf["s_mom"]
    if kink and s.get("gm0_slope") is not None:
        note(notes, _gm_note(eq.gmt, s["gm0_slope"], "at the damaged equilibrium"))
    inter = (rules or {}).get("intermediate")
    if method == "added-weight":
        judge = None
        if inter is not None:
            judge = {"rules": inter, "count": len(case.compartments), "openings": ops}
        res["stages"] = _stages(body, src, flooded, lost, contents, stages, fm, rho, x_ref,
                                x_ap, x_fp, intact, notes, res,
                                hs if (stage_gz or judge) else None, judge)
        if judge is not None:
            _judge_stages(res, inter, notes)
        last = res["stages"][-1] if res["stages"] else None
        if last and last.get("equilibrium"):
            res["methods"]["equilibrium"] = ("added weight, stage %d of %d (floodwater as a "
                                             "fluid with a free surface)" % (stages, stages))
            res["methods"]["gm"] = "added weight, GM corrected for the floodwater's free surface"
            res["equilibrium_lost_buoyancy"] = res["equilibrium"]
            res["equilibrium"] = last["equilibrium"]
            res["gm_lost_buoyancy"] = res["gm"]
            res["gm"] = last["gm"]
    elif inter is not None and inter["verdict"]:
        res["stages_passed"] = None
        note(notes, "%s judges the intermediate stages of flooding too: they need --method "
             "added-weight (this verdict is the final stage's alone)" % rules["source"])
    return res


def _added_weight_point(body, solids, flooded, p, rho, mass, side):
    """GZ and RM of the added-weight method at a lost-buoyancy point's waterplane.

    The intact hulls' V_h B_h = V B + Σ μ V_c B_c (the damaged body's and each space's
    own clip at the plane), and the floodwater (μ × each space's wet part, level with the
    sea) is a weight at its centre: Δ_AW = ρ V_h, G_AW = (m G + ρ Σ μ V_c B_c)/Δ_AW.
    (The tests check these against the intact hull's own clip.)
    """
    m = float(mass)
    mom = m * np.asarray(p.cog, float)
    vb = p.volume * np.asarray(p.cob, float)
    v = p.volume
    for c, mu in flooded:
        vc, bc = _wet(solids[c.name], p.plane)
        mom = mom + rho * mu * vc * bc
        m += rho * mu * vc
        vb = vb + mu * vc * bc
        v += mu * vc
    G = mom / m
    e2 = p.plane.frame()[1]
    gz = float((G - vb / v) @ e2)
    return {"gz": side * gz, "rm": side * gz * rho * v, "displacement": rho * v,
            "residual_force": abs(rho * v - m) / m}


# ---------------------------------------------------------------------------------------
# A pure function for batch runners

def evaluate_case(payload, loading, case, options=None):
    """One damage case from plain data to a JSON-ready dict (for parallel batch runs).

    Parameters
    ----------
    payload : dict
        The model as the JSON payload (``Body.to_payload()``; read and checked as
        every payload is, :func:`trihydro.hydro.payload.body_from_payload`), or a Body.
    loading : dict, str or None
        A loading mapping (as a loading file holds), a file path, or None (light ship).
    case : dict
        ``{"name", "compartments", ...}``.
    options : dict, optional
        Keyword arguments of :func:`solve` (criteria, method, stages, heels, openings
        as ``[{"name", "point", "progressive"}]``, fluids, rho, x_ap, x_fp).

    Returns
    -------
    dict
        The case's result, as in ``trihydro damage --format json``, plus ``intact``.
    """
    from ..loading.resolve import parse_loading
    opts = dict(options or {})
    if isinstance(payload, Body):
        body = payload
    else:
        from ..hydro.payload import body_from_payload
        src = payload.get("source") if isinstance(payload, dict) else None
        body = body_from_payload(payload, source=src if isinstance(src, str) else "payload")
    if isinstance(loading, dict):
        loading = parse_loading(loading, source="loading")
    if "openings" in opts:
        opts["openings"] = [Opening(o["name"], np.asarray(o["point"], float),
                                    bool(o.get("progressive", True)))
                            if isinstance(o, dict) else o for o in opts["openings"]]
    res = solve(body, loading, case, **opts)
    return to_json(res)


def to_json(res):
    """A plain dict (lists, floats) of a :class:`DamageResult`."""
    return plain(dict(res))
