"""Tank benchmark: a GZ curve with actual fluid shift against the same curve without tanks.

Run with ``.venv/bin/python benchmarks/bench_tanks.py``. A Wigley hull of about 100k
triangles carries four tanks of about 5k triangles each (horizontal cylinders, partly
filled). The GZ curve runs over 37 heels (0:90:2.5, free trim) three ways:

- ``solid``: a fixed weight of the same mass at the loading's upright G (no tanks at all);
- ``fsm``: the free-surface correction (G raised by GG_v, fluids solid at the
  equilibrium trim);
- ``shift``: every free surface re-found at every iterate of every heel.

The target (issue 5) is shift ≤ 2 × solid. Figures are medians of several interleaved
runs (``bench_tanks.py N`` for N of them, default 5); the kernel evaluations of the hull
and of the tank group (all four tanks at once; "patched": those that kept the last
classification of the triangles, patched) and the load's gravity calls are counted too.
The results go in docs/tanks.md.
"""
import logging
import os
import platform
import statistics
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "engine"))

from trihydro import Body, Component# noqa: E402
from trihydro.geometry import shapes
from trihydro.stability.loads import FixedWeight  # noqa: E402
from trihydro.loading.fluids import FluidShift  # noqa: E402
from trihydro.loading.resolve import parse_loading  # noqa: E402
from trihydro.stability.gz import gz_curve  # noqa: E402

logging.disable(logging.WARNING)

HEELS = np.arange(0.0, 90.01, 2.5)


def model(nx=256, nz=62, n_tank=64, n_len=40):
    """Wigley 100 m × 10 m × 6.25 m (depth 10 m) and four cylindrical tanks."""
    comps = [Component("hull", "hull", *shapes.wigley(length=100.0, breadth=10.0, draft=6.25,
                                                      depth=10.0, nx=nx, nz=nz))]
    placed = [("T1", (30.0, 0.0, 2.6), 1.6), ("T2", (50.0, 2.0, 3.0), 1.2),
              ("T3", (50.0, -2.0, 3.0), 1.2), ("T4", (70.0, 0.0, 2.8), 1.4)]
    for name, c, r in placed:
        v, f = shapes.cylinder(r, 12.0, axis="x", centre=c, n=n_tank, n_len=n_len)
        comps.append(Component(name, "tank", v, f, density=1.025))
    return Body(comps, source="bench")


def timed(fns, repeat):
    """Median time of each function; the runs are interleaved (a, b, c, a, b, c, ...) so
    that a busy machine slows them alike."""
    for fn in fns:
        fn()                                  # warm up (caches, first-touch)
    ts = [[] for _ in fns]
    for _ in range(repeat):
        for fn, t_list in zip(fns, ts):
            t = time.perf_counter()
            fn()
            t_list.append(time.perf_counter() - t)
    return [statistics.median(t) for t in ts]


def main(repeat=5):
    print("machine: %s, %d cores, Python %s, numpy %s" % (
        platform.platform(), os.cpu_count(), platform.python_version(), np.__version__))
    body = model()
    print("hull %d triangles; tanks %s triangles"
          % (len(body.faces), ", ".join(str(len(t.faces)) for t in body.tanks)))
    cond = {"lightship": {"mass": 1200.0, "cog": [50.0, 0.0, 3.6]},
            "tanks": {"T1": {"fill": 0.5}, "T2": {"fill": 0.3}, "T3": {"fill": 0.7},
                      "T4": {"fill": 0.45}}}
    ld = parse_loading(cond, "bench.json").resolve(body)
    solid = FixedWeight(ld.mass, ld.cog)
    counts = {}

    def run(load, key):
        g = gz_curve(body, load, HEELS)
        grp = getattr(load, "group", None)
        counts[key] = (g.summary["evaluations"], grp.full if grp else 0,
                       grp.cheap if grp else 0, getattr(load, "calls", 0), g)

    fsm = ld.load("fsm")            # (the fixed point on the trim is solved once, here)
    t_solid, t_fsm, t_shift = timed([lambda: run(solid, "solid"), lambda: run(fsm, "fsm"),
                                     lambda: run(FluidShift(ld), "shift")], repeat)
    print("%-8s %9s %7s %11s %11s %12s %8s" % ("method", "time [s]", "ratio", "hull evals",
                                                "tank evals", "(patched)", "G calls"))
    for key, t in (("solid", t_solid), ("fsm", t_fsm), ("shift", t_shift)):
        c = counts[key]
        print("%-8s %9.3f %7.2f %11d %11d %12d %8d" % (key, t, t / t_solid, c[0], c[1] + c[2],
                                                       c[2], c[3]))
    gs, gf, gb = (counts[k][4] for k in ("solid", "fsm", "shift"))
    def gz5(g):
        # By heel, not by index: a listed body's curve also holds its equilibrium heel.
        return next(p.gz for p in g.points if abs(p.heel - 5.0) < 1e-9)

    print("GM0: solid %.4f m, fsm %.4f m, shift %.4f m (GG_v = %.4f m); GZ(5 deg): %.4f, "
          "%.4f, %.4f m" % (gs.summary["gm0"], gf.summary["gm0"], gb.summary["gm0"], ld.ggv,
                            gz5(gs), gz5(gf), gz5(gb)))
    return t_solid, t_fsm, t_shift


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
