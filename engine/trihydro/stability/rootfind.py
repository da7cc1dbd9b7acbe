"""The one root finder of the stability layer: Illinois false position on a bracket.

A heel's trim (:mod:`trihydro.stability.gz`), an angle on a GZ curve
(:func:`trihydro.stability.search.refine`) and a heel equilibrium
(:func:`trihydro.stability.equilibrium.heel_equilibria`) are each the zero of a function
whose every value is an exact solve, started from a nearby solution: the solver's state
travels with the bracket.
"""
from __future__ import annotations


def illinois(fn, a, fa, sa, b, fb, sb, done, max_iter, narrow=0.0, chain=False):
    """Illinois false position on [a, b], f(a) and f(b) of opposite signs.

    Each trial t = (a f(b) − b f(a)) / (f(b) − f(a)) is evaluated by
    ``fn(t, state) -> (f(t), state)``, started from the state of the nearer end (or, with
    ``chain``, the last trial's), and replaces the end whose f has its sign; an end kept
    twice running has its f halved (the Illinois step, which keeps the convergence
    superlinear).

    Parameters
    ----------
    fn : callable
    a, b : float
        The bracket's ends; ``fa``, ``fb`` f there; ``sa``, ``sb`` the states there.
    done : callable
        ``done(t, f, a, b)`` (the bracket before the trial replaces an end): stop, found.
    max_iter : int
    narrow : float
        Stop, not found, once the bracket (after the trial) is narrower than this.
    chain : bool
        Start each trial from the last trial's state instead of the nearer end's.

    Returns
    -------
    (t, f, state, trials, found)
        The last trial, its f and state, the number of trials and whether ``done`` held.
    """
    t, ft, st, last = b, fb, sb, 0
    for k in range(1, max_iter + 1):
        t = (a * fb - b * fa) / (fb - fa)
        ft, st = fn(t, st if chain else (sa if abs(t - a) < abs(t - b) else sb))
        if done(t, ft, a, b):
            return t, ft, st, k, True
        if (ft > 0) == (fb > 0):
            b, fb, sb = t, ft, st
            if last == -1:
                fa *= 0.5
            last = -1
        else:
            a, fa, sa = t, ft, st
            if last == 1:
                fb *= 0.5
            last = 1
        if abs(b - a) < narrow:
            return t, ft, st, k, False
    return t, ft, st, max_iter, False
