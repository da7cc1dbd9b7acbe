"""Added-weight intermediate stages of flooding (MSC.1/Circ.1461 §9), judged by the criteria
files' ``[intermediate]`` tables.

Floodwater is a fluid of given mass in the flooded spaces (sea water, permeability μ),
its free surface found at every attitude by the tank machinery (:class:`StageLoad`),
while breached tanks' cargo runs out: at stage i of n the floodwater is i/n of the final
stage's and the cargo (1 − i/n) of what it was. Each stage's equilibrium, GM and, where
asked or judged, its own GZ curve; the stage judged on that curve from its own equilibrium
heel (:func:`_judge_stage`) and the case's verdict on its stages (:func:`_judge_stages`).
"""
from __future__ import annotations

import copy

import numpy as np

from ..errors import ConvergenceError, TrihydroError, note
from ..hydro.tanks import Tank, TankGroup
from ..stability.equilibrium import solve_equilibrium, virtual_rise
from ..stability.gz import gz_curve
from ..stability.search import vanishing_on_curve
from ..stability.openings import dry_deck_edge
from ..stability.records import is_capsized
from . import criteria as dcrit
from .records import _KINK, TOL_LEVER, _equilibrium_dict, _quiet_kinks


def check_stages(stages, option="--stages"):
    """The number of added-weight stages as an int: a whole number in 1..MAX_STAGES.

    Raises
    ------
    TrihydroError
        Naming ``option`` and the count (a count above
        :data:`trihydro.limits.MAX_STAGES` would only spend time: the rules ask for a few).
    """
    from ..limits import MAX_STAGES
    ok = isinstance(stages, (int, float, np.integer, np.floating)) and not isinstance(
        stages, bool)
    n = float(stages) if ok else float("nan")
    if not (np.isfinite(n) and n == int(n)):
        raise TrihydroError("damage: %s must be a whole number of stages (got %r)"
                            % (option, stages))
    if n < 1:
        raise TrihydroError("damage: %s must be at least 1 (got %r)" % (option, stages))
    if n > MAX_STAGES:
        raise TrihydroError("damage: %s %d: more than %d stages (the rules ask for a few; "
                            "each stage is an equilibrium)" % (option, n, MAX_STAGES))
    return int(n)


class StageLoad:
    """A load plus floodwater (free surfaces) and remaining cargo: the added-weight load.

    Parameters
    ----------
    base : load with ``gravity(plane)``
    flood : list of (Tank, moulded volume m³)
        The flooded spaces as sea-water tanks (permeability μ) and the moulded volume
        each holds.
    cargo : list of (mass, cog (3,))
        Solid weights (the cargo still in breached tanks).
    """

    def __init__(self, base, flood, cargo=()):
        self.base = base
        self.flood = [(t, v) for t, v in flood if v > 0]
        self.cargo = [(float(m), np.asarray(g, float)) for m, g in cargo if m > 0]
        self.group = TankGroup([t for t, _ in self.flood]) if self.flood else None
        self.targets = np.array([v for _, v in self.flood])
        self.d = None
        self._last = None

    def states(self, plane):
        if self.group is None:
            return []
        k = np.asarray(plane.normal, float)
        d, ev, it = self.group.solve(k, self.targets, self.d)
        self.d = d
        return [t._from_eval(ev, i, k, d[i], t.density, t.permeability, it)
                for i, (t, _) in enumerate(self.flood)]

    def gravity(self, plane):
        k = np.asarray(plane.normal, float)
        if self._last is not None and np.array_equal(k, self._last[0]):
            return self._last[1]
        m, g = self.base.gravity(plane)
        mom = m * np.asarray(g, float)
        for cm, cg in self.cargo:
            m += cm
            mom = mom + cm * cg
        sts = self.states(plane)
        for st in sts:
            m += st.mass
            mom = mom + st.mass * st.cog
        out = (float(m), mom / m)
        self._last = (k.copy(), out, sts, self.base_mass(plane))
        return out

    def base_mass(self, plane):
        return self.base.gravity(plane)[0]

    def virtual_rise(self, plane):
        m, _ = self.gravity(plane)
        sts = self._last[2]
        vr = virtual_rise(self.base, plane) * self._last[3]
        for st in sts:
            w = st.density * st.permeability
            vr = vr + w * np.array([[st.it, -st.ixy], [-st.ixy, st.il]])
        return vr / m

    def describe(self):
        return {"method": "added weight", "floodwater": [
            {"space": t.name, "moulded_volume": float(v)} for t, v in self.flood]}


def _as_tank(comp, mu, rho):
    c = copy.copy(comp)
    c.role = "tank"
    return Tank(c, density=rho, permeability=mu)


def _judge_stages(res, inter, notes):
    """The case's verdict on its stages: ``stages_passed`` (all stages pass; a stage with
    no equilibrium fails), folded into ``passed`` when the criteria say so
    (``[intermediate] verdict = true``); the least s_intermediate beside the s-factor."""
    st = res["stages"]
    if not st:
        return
    verdicts = [row.get("passed", False) if row["status"] == "floats" else False
                for row in st]
    ok = all(v is True for v in verdicts)
    res["stages_passed"] = ok
    res["stages_judged"] = "verdict" if inter["verdict"] else "reported"
    bad = [row["stage"] for row, v in zip(st, verdicts) if v is not True]
    if bad:
        note(notes, "intermediate stage%s %s fail%s the intermediate criteria%s"
             % ("s" if len(bad) > 1 else "", ", ".join(str(b) for b in bad),
                "" if len(bad) > 1 else "s",
                "" if inter["verdict"] else " (reported; the criteria leave them to the "
                "Administration)"))
    if inter["verdict"] and res["passed"] is not None:
        res["passed"] = bool(res["passed"] and ok)
    # GM not the slope of a stage's curve matters only where a stage's GM is judged.
    kinks = [row["stage"] for row in st if (row.get("gz") or {}).get("gm_kink")]
    if kinks and any(c["type"] == "gm" for c in inter["criteria"]):
        note(notes, "intermediate stage%s %s: GM_T is not the slope of the stage's GZ curve "
             "(stages[i].gz.gm_slope): the waterplane lies in a horizontal face of the "
             "flooded spaces there; the stages' gm criterion judges GM_T"
             % ("s" if len(kinks) > 1 else "", ", ".join(str(k) for k in kinks)))
    si = [row.get("s_intermediate") for row in st]
    if inter.get("s_factor") and res.get("s_factor") is not None:
        vals = [v if v is not None else 0.0 for v in si]
        res["s_factor"]["s_intermediate"] = min(vals)
        # SOLAS II-1 Reg. 7-2.1: s = min(s_intermediate, s_final · s_mom) (s_mom = 1
        # without heeling moments).
        sf = res["s_factor"]
        sf["s_with_stages"] = min(min(vals), sf.get("s_final_mom", sf["s"]))


def _stages(body, src, flooded, lost, contents, n, final_mass, rho, x_ref, x_ap, x_fp,
            intact, notes, res, heels=None, judge=None):
    """Added-weight stages i = 1..n: floodwater i/n of the final, cargo (1 − i/n); with
    ``heels`` (deg, ≥ 0) each stage's GZ curve too, on the side the stage heels to; with
    ``judge`` ({"rules": the criteria's ``[intermediate]``, "count", "openings"}) each
    stage judged on its own curve (``criteria``, ``passed``, ``s_intermediate``)."""
    if not flooded:
        return []
    # With fsm at the equilibrium, each stage takes its own (_stage_equilibrium).
    base = None if src.fsm_at_equilibrium() else src.load(body, without=lost)
    tanks = [(_as_tank(c, mu, rho), f["wet_volume"]) for (c, mu), f in
             zip(flooded, res["flooded"])]
    out = []
    prev = intact.plane.normal
    deck = dry_deck_edge(body, intact.plane)        # the intact curve's rule (solve.py)
    trim = intact.trim
    for i in range(1, n + 1):
        f = i / n
        row = {"stage": i, "fraction": f, "floodwater_mass": f * final_mass,
               "cargo_remaining": sum(contents[t][0] * (1 - f) for t in lost)}

        def stage_load(stage_base):
            return StageLoad(stage_base, [(t, f * v) for t, v in tanks],
                             [(contents[t][0] * (1 - f), contents[t][1]) for t in lost])
        try:
            load, eq = _stage_equilibrium(body, src, lost, base, stage_load, trim, rho,
                                          x_ref, prev, x_ap, x_fp)
        except (ConvergenceError, TrihydroError) as exc:
            row["status"] = "no equilibrium"
            if judge is not None:
                row["passed"] = False
            note(notes, "added weight, stage %d of %d: %s" % (i, n, exc))
            out.append(row)
            break
        if is_capsized(eq.heel, eq.trim):
            # As the final stage: no drafts or GM of a state on its side or end.
            row["status"] = "capsizes"
            if judge is not None:
                row["passed"] = False
            note(notes, "added weight, stage %d of %d: the ship capsizes (heel %.1f deg, "
                 "trim %.1f deg): no draft or GM is reported for that stage"
                 % (i, n, eq.heel, eq.trim))
            out.append(row)
            break
        prev, trim = eq.plane.normal, eq.trim
        row["status"] = "floats"
        row["equilibrium"] = _equilibrium_dict(eq, x_ap, x_fp)
        row["gm"] = eq.gmt
        row["displacement"] = eq.displacement
        if heels is not None:
            flood = ([(o.name, o.point) for o in judge["openings"] if o.progressive]
                     if judge is not None else [])
            row["gz"] = _stage_curve(body, load, eq, heels, rho, x_ref, notes, i, n,
                                     x_ap, x_fp, flood, deck)
        if judge is not None:
            _judge_stage(row, eq, judge, deck)
        out.append(row)
    return out


def _stage_equilibrium(body, src, lost, base, stage_load, trim, rho, x_ref, prev, x_ap,
                       x_fp, tol=1e-7, max_pass=20):
    """(load, equilibrium) of one stage. With the fsm method taking the fluids at the
    equilibrium's own trim, the intact tanks' fluids are taken at the trim the stage
    floats at (fixed-point passes from ``trim``, to ``tol`` deg, as the loading's own
    rule does for the ship without floodwater), so that the last stage is the
    lost-buoyancy equilibrium; otherwise the ``base`` load as it is."""
    def solve(load):
        return solve_equilibrium(body, load, rho=rho, x_ref=x_ref, normal0=prev,
                                 tol_lever=TOL_LEVER, ap=x_ap, fp=x_fp)
    if not src.fsm_at_equilibrium():
        load = stage_load(base)
        return load, solve(load)
    for _ in range(max_pass):
        load = stage_load(src.load(body, without=lost, trim=trim))
        eq = solve(load)
        if abs(eq.trim - trim) <= tol:
            return load, eq
        trim = eq.trim
    raise ConvergenceError("the trim at which the tanks' free surfaces are taken (fsm at "
                           "the equilibrium) did not settle in %d passes (last %.9g deg); "
                           "set [fluids] fsm_trim = \"level\" or a trim, or use the shift "
                           "method" % (max_pass, eq.trim))


def _judge_stage(row, eq, judge, deck):
    """One stage against the intermediate criteria, on its own GZ curve from its own
    equilibrium heel (openings and the deck edge ``deck`` (N, 3) at the stage's
    waterplane)."""
    g = row.get("gz")
    if not g:
        row["passed"] = False
        row["criteria"] = []
        return
    prog = [o for o in judge["openings"] if o.progressive]
    under = [o.name for o in prog if float(eq.plane.heights(o.point)) < 0]
    curve = {"heel": [q["heel"] for q in g["points"]], "gz": [q["gz"] for q in g["points"]],
             "theta_e": g["theta_e"], "theta_f": g.get("theta_f"), "theta_d": None,
             "gm": eq.gmt, "displacement": eq.displacement, "count": judge["count"],
             "openings_under": under,
             "deck_dry": not len(deck) or float(eq.plane.heights(deck).min()) >= 0,
             # θv as _stage_curve solved it, in the bracket these same points give.
             "vanishing": lambda a, b: g["theta_v"]}
    out, si = dcrit.evaluate_stage(judge["rules"], curve)
    row["criteria"] = dcrit.rows(out)
    row["passed"] = all(r.passed for r in out)
    if si is not None:
        row["s_intermediate"] = si


def _stage_curve(body, load, eq, heels, rho, x_ref, notes, i, n, x_ap=None, x_fp=None,
                 flood=(), deck=None):
    """An intermediate stage's GZ curve (fixed floodwater, free surfaces, free trim), with
    θf of the openings ``flood`` ((name, (3,)), ...) to progressive flooding and θd of
    the deck edge ``deck`` (N, 3)."""
    side = -1.0 if eq.heel < -1e-9 else 1.0
    te = abs(eq.heel) if abs(eq.heel) >= 1e-9 else 0.0
    hs = np.asarray(heels, float)
    if not np.any(np.abs(hs - te) < 1e-6):
        hs = np.append(hs, te)
    hs = np.unique(hs)
    try:
        with _quiet_kinks():
            g = gz_curve(body, load, side * hs, rho=rho, x_ref=x_ref, ap=x_ap, fp=x_fp,
                         downflooding=list(flood) or None,
                         deck_edge=deck if deck is not None and len(deck) else None)
    except (ConvergenceError, TrihydroError) as exc:
        note(notes, "added weight, stage %d of %d: no GZ curve (%s)" % (i, n, exc))
        return None
    pts = []
    for p in sorted(g.points, key=lambda q: abs(q.heel)):
        if pts and abs(abs(p.heel) - abs(pts[-1].heel)) < 1e-9:
            continue            # θe twice: asked for, and the curve's own zero
        pts.append(p)
    out = [{"heel": abs(p.heel), "gz": side * p.gz, "rm": side * p.gz * p.displacement,
            "trim": p.trim, "displacement": p.displacement} for p in pts]
    hh = [q["heel"] for q in out]
    at = min(range(len(hh)), key=lambda j: abs(hh[j] - te))
    tv, rng = dcrit.range_beyond_equilibrium(
        hh, [q["gz"] for q in out], hh[at], lambda a, b: vanishing_on_curve(g, a, b, side))
    return {"side": "starboard" if side > 0 else "port", "theta_e": hh[at], "theta_v": tv,
            "theta_f": g.summary.get("theta_f"), "range": rng, "points": out,
            "gm_slope": g.summary.get("gm0_slope"),
            "gm_kink": any(_KINK in m for m in g.notes)}
