"""KN cross curves: GZ with G on the baseline, over displacements and heels (free trim).

With G at K = (x_G, 0, 0) the lever of buoyancy about K is the GZ itself, KN = GZ
(:mod:`trihydro.stability.gz`); x_G defaults to the upright LCB at each mass, so the
trim stays small. Each point is a full :func:`~trihydro.stability.gz.gz_curve` solution.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..constants import RHO_SEA
from ..errors import TrihydroError
from .equilibrium import TOL_FORCE, TOL_LEVER, Counter, check_mass, solve_offset
from .gz import gz_curve, validate_heels
from .loads import FixedWeight


@dataclass
class KNResult:
    """KN cross curves: ``kn[i, j]`` (m) at ``masses[i]`` (t) and ``heels[j]`` (deg).

    G is at the baseline, K = (lcg[i], 0, 0), so KN = GZ; ``lcg[i]`` defaults to the LCB
    of the upright, level floating condition at that mass. ``trim`` and ``draft`` are the
    free-trim attitude at each point; ``points[i][j]`` the full :class:`GZPoint`. Where an
    open boat's curve ended at its rim (``open_edges="end"``) the values beyond are NaN
    and ``points[i]`` stops there.
    """

    masses: np.ndarray
    heels: np.ndarray
    kn: np.ndarray
    trim: np.ndarray
    draft: np.ndarray
    lcg: np.ndarray
    points: list
    rho: float
    notes: list = field(default_factory=list)

    def as_dict(self):
        return {"heels": self.heels.tolist(), "masses": self.masses.tolist(),
                "rho": self.rho,
                "curves": [{"mass": float(m), "displacement": float(m), "lcg": float(l),
                            "points": [{"heel": p.heel, "kn": p.kn, "trim": p.trim,
                                        "draft": p.draft, "cob": [float(x) for x in p.cob],
                                        "waterplane": p.plane.as_dict(),
                                        "residual": dict(p.residual)} for p in row]}
                           for m, l, row in zip(self.masses, self.lcg, self.points)],
                "notes": list(self.notes)}


def upright_lcb(body, mass, rho=RHO_SEA):
    """LCB (m) of the upright, level floating condition at ``mass`` (t)."""
    ev = Counter(body)
    check_mass(body, mass, rho, volume=ev.body_volume)
    _, st = solve_offset(ev, np.array([0.0, 0.0, 1.0]), mass / rho, 0.0)
    return float(st.cob[0])


def kn_curves(body, masses, heels, rho=RHO_SEA, lcg=None, x_ref=None, tol_force=TOL_FORCE,
              tol_lever=TOL_LEVER, progress=None, open_edges="error"):
    """KN cross curves over masses (t) and heels (deg), free trim, G at the baseline.

    Parameters
    ----------
    body : Body
    masses : array_like, shape (M,)
    heels : array_like, shape (H,)
    rho : float
    lcg : float, optional
        x of G (m) for every mass; default the upright LCB of each mass (trim stays small).
    progress : callable, optional
        As in :func:`gz_curve`, wrapped around the masses.
    open_edges : {"error", "end"}
        As in :func:`gz_curve`: "end" ends each mass's curve where an open boat's rim
        reaches the water; its KN (and trim, draft) beyond are NaN, its ``points`` stop.

    Returns
    -------
    KNResult
    """
    m = np.atleast_1d(np.asarray(masses, dtype=float)).reshape(-1)
    if not len(m):
        raise TrihydroError("KN: give at least one mass")
    ev = Counter(body)
    for x in m:
        check_mass(body, float(x), rho, what="KN mass", volume=ev.body_volume)
    heels = validate_heels(heels)
    x_ref = body.x_mid if x_ref is None else float(x_ref)
    rows, lcgs, notes = [], [], []
    asked = set(heels.tolist())
    it = range(len(m))
    bar = progress(total=len(m)) if progress else None
    for i in it:
        xg = upright_lcb(body, float(m[i]), rho) if lcg is None else float(lcg)
        res = gz_curve(body, FixedWeight(float(m[i]), [xg, 0.0, 0.0]), heels, rho=rho,
                       x_ref=x_ref, deck_edge=None, tol_force=tol_force, tol_lever=tol_lever,
                       gm_slope=False, open_edges=open_edges)
        # The asked heels only (a curve that ends at a rim has its end as a point too).
        rows.append([p for p in res.points if p.heel in asked])
        lcgs.append(xg)
        notes.extend(n for n in res.notes if n not in notes)
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    def grid(q):
        out = np.full((len(rows), len(heels)), np.nan)
        for i, r in enumerate(rows):
            at = {p.heel: getattr(p, q) for p in r}
            out[i] = [at.get(float(h), np.nan) for h in heels]
        return out

    return KNResult(masses=m, heels=heels, kn=grid("kn"), trim=grid("trim"),
                    draft=grid("draft"),
                    lcg=np.array(lcgs), points=rows, rho=float(rho), notes=notes)
