"""Calibration (sounding and ullage) tables of tanks, and a tank's largest free-surface
moment, from the tank kernel (:mod:`trihydro.hydro.tanks`) and, upright, the hull
kernel's vectorised table (:func:`trihydro.hydro.kernel.upright_table`).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import TrihydroError, muted, note
from ..geometry.plane import Plane, normal_from_angles
from .tanks import fluid_state

#: Columns of a calibration table and their units.
CALIBRATION_UNITS = {
    "sounding": "m", "ullage": "m", "level": "m", "fill": "%", "volume": "m3", "mass": "t",
    "lcg": "m", "tcg": "m", "vcg": "m", "free_surface_area": "m2", "it": "m4", "il": "m4",
    "fsm_t": "t.m", "fsm_l": "t.m",
}
CALIBRATION_KEYS = tuple(CALIBRATION_UNITS)


def calibration_table(tank, soundings=None, step=0.1, heel=0.0, trim=0.0, density=None,
                      permeability=None, max_points=None):
    """Sounding (and ullage) table of a tank at an attitude.

    For each sounding s (m along the pipe from its foot), the free surface is the plane of
    normal k(heel, trim) through the pipe point at z = foot + s; the table gives the fluid
    under it. At the upright attitude the rows come from the kernel's vectorised
    :func:`~trihydro.hydro.kernel.upright_table` on the tank's solid; inclined rows from the
    tank's own free-surface kernel. ``level`` is the body z where the surface crosses the
    pipe; ``fill`` is the percentage of the capacity.

    Parameters
    ----------
    tank : Tank
    soundings : array_like, shape (S,), optional
        Default 0 to the pipe height in steps of ``step`` (the pipe height included).
        Soundings off the pipe (below 0, above its height) are an error.
    max_points : int, optional
        Most default soundings (:data:`trihydro.limits.MAX_POINTS`), checked before the
        list is made.
    heel, trim : float
        Degrees (heel > 0 starboard down, trim > 0 bow down).
    density, permeability : optional
        Overrides of the tank's.

    Returns
    -------
    list of dict, keys :data:`CALIBRATION_KEYS` (plus ``free_surface`` {point, normal}).
    """
    rho = tank.rho(density)
    mu = tank.permeability if permeability is None else float(permeability)
    H = tank.pipe_height
    if soundings is None:
        if not (step > 0 and math.isfinite(step)):
            raise TrihydroError("calibration: the step must be positive (got %g)" % step)
        from ..limits import check_count
        check_count(H / step + 1, 'tank "%s": soundings 0 to %.6g m in steps of %g m'
                    % (tank.name, H, step), max_points)
        n = int(math.floor(H / step + 1e-9))
        soundings = [round(step * i, 12) for i in range(n + 1)]
        if H - soundings[-1] > 1e-9:
            soundings.append(H)
        else:
            soundings[-1] = H
    s = np.asarray(soundings, float)
    slack = 1e-9 * max(1.0, H)
    bad = ~np.isfinite(s) | (s < -slack) | (s > H + slack)
    if bad.any():
        raise TrihydroError('tank "%s": soundings %s lie off the sounding pipe, which runs '
                            "0 to %.6g m from its foot (z %.6g to %.6g m)"
                            % (tank.name, ", ".join("%g" % x for x in s[bad][:5]), H,
                               tank.foot, tank.head))
    s = np.clip(s, 0.0, H)
    k = normal_from_angles(heel, trim)
    _check_pipe_crosses(tank, k, heel, trim)
    states = [None] * len(s)
    if heel == 0 and trim == 0:
        from .kernel import upright_table
        levels = tank.foot + s
        inner = (levels > tank.lo[2]) & (levels < tank.hi[2])
        if inner.any():
            # A tank's form coefficients mean nothing (it starts above the baseline):
            # no note that its C_B exceeds 1.
            with muted(" > 1 at draft "):
                rows = upright_table(tank.solid, levels[inner])
            for i, h in zip(np.nonzero(inner)[0], rows):
                states[i] = fluid_state(tank.name, "partial", k, h.volume, h.cob, rho, mu,
                                        plane=h.plane, area=h.waterplane_area,
                                        centroid=h.cof, it=h.it, il=h.il, ixy=h.ixy)
    for i in range(len(s)):
        if states[i] is None:
            states[i] = tank.state_at_plane(tank.surface_plane(s[i], heel, trim), rho, mu,
                                            segments=False)
    out = []
    scale = 1e-12 * max(1.0, float(np.abs(tank.hi - tank.lo).max()))
    for si, st in zip(s, states):
        # An empty tank has no centre; round-off below 1e-12 of the tank's size is 0.
        g = [None] * 3 if st.status == "empty" else [
            0.0 if abs(float(x)) < scale else float(x) for x in st.cog]
        out.append({
            "sounding": float(si), "ullage": 0.0 if abs(H - si) < 1e-12 * max(H, 1.0)
            else float(H - si), "level": float(tank.foot + si),
            "fill": 100.0 * st.moulded_volume / tank.capacity, "volume": st.volume,
            "mass": st.mass, "lcg": g[0], "tcg": g[1], "vcg": g[2],
            "free_surface_area": st.area, "it": st.it, "il": st.il,
            "fsm_t": st.fsm_t, "fsm_l": st.fsm_l,
            "free_surface": None if st.plane is None else st.plane.as_dict(),
        })
    return out


def _check_pipe_crosses(tank, k, heel, trim):
    """The sounding pipe (along body z) must cross the free surface (normal ``k``): at a
    heel or trim of ±90° it lies in it and every sounding, 0 too, gives one plane (the
    table read 50 % throughout); near it the whole pipe moves the surface by a sliver of
    the tank's depth across it (a note)."""
    sweep = tank.pipe_height * abs(float(k[2]))
    # The depth of the tank's box across the surface (its extent along k, at most).
    depth = float(np.abs(k) @ np.abs(np.asarray(tank.hi) - np.asarray(tank.lo)))
    what = 'tank "%s": at heel %g deg and trim %g deg' % (tank.name, heel, trim)
    if not sweep > 1e-9 * depth:
        raise TrihydroError(
            "%s the sounding pipe (vertical in the tank) lies in the free surface: every "
            "sounding gives the same surface, so a sounding measures nothing; give --heel "
            "and --trim away from 90 deg (cos heel x cos trim = %.3g)"
            % (what, float(k[2])))
    if sweep < 0.05 * depth:
        note(None, "%s the sounding pipe nearly lies in the free surface: its whole "
             "length moves the surface by %.3g m of the tank's %.4g m across it, so the "
             "table spans a sliver of the fills; a sounding means little this close to "
             "90 deg" % (what, sweep, depth))


def max_free_surface_moment(tank, upto=0.98, density=None, permeability=None, n=200):
    """Largest upright ρ_f μ i_T over fills 0..``upto`` (IS Code Part B 3.1.3.2).

    Sampled at ``n`` levels over the tank's height and refined around the largest sample
    by golden-section search on the level. Returns (fsm_t t·m, fill at which it occurs).
    """
    rho = tank.rho(density)
    mu = tank.permeability if permeability is None else float(permeability)
    z = np.linspace(tank.lo[2], tank.hi[2], n + 2)[1:-1]
    kz = np.array([0.0, 0.0, 1.0])

    def at(level):
        st = tank.state_at_plane(Plane([tank.origin[0], tank.origin[1], level], kz), rho, mu,
                                 segments=False)
        return st.fsm_t, st.moulded_volume / tank.capacity

    vals = [at(zz) for zz in z]
    fsm = np.array([v[0] for v in vals])
    fills = np.array([v[1] for v in vals])
    ok = fills < upto
    if not ok.any():
        return 0.0, 0.0
    i = int(np.argmax(np.where(ok, fsm, -np.inf)))
    a = z[max(i - 1, 0)]
    b = z[min(i + 1, len(z) - 1)]
    best = (fsm[i], fills[i])
    g = (math.sqrt(5) - 1) / 2
    for _ in range(40):
        c = b - g * (b - a)
        e = a + g * (b - a)
        fc, fe = at(c), at(e)
        fcv = fc[0] if fc[1] < upto else -np.inf
        fev = fe[0] if fe[1] < upto else -np.inf
        for cand, val in ((fc, fcv), (fe, fev)):
            if val > best[0]:
                best = cand
        if fcv >= fev:
            b = e
        else:
            a = c
    return float(best[0]), float(best[1])
