"""Benchmark of the stability solvers (a script, not a timed test).

    .venv/bin/python benchmarks/bench_stability.py [--quick]

- a GZ curve from 0° to 90° in steps of 2.5° (37 heels), free trim, on Wigley hulls of
  about 10k, 100k and 1M triangles and on the DTC reference hull (116k triangles) when
  ``../shared/reference-hulls/DTC-scaled.stl.gz`` is present;
- a KN grid of 10 displacements × 37 heels on the 100k Wigley hull;
- one free-floating equilibrium (list and trim) on each.

Times are the best of ``--repeat`` runs after a warm-up (the body's tree and prefix sums
are built once, outside the timing, as a CLI run would build them once per model).
``tri/s`` is triangles × kernel evaluations / time: the kernel's throughput inside the
solver; ``evals/heel`` is the kernel evaluations per heel.
"""
from __future__ import annotations

import argparse
import gzip
import os
import platform
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "engine"))

import numpy as np  # noqa: E402

from trihydro import Body, Component, load# noqa: E402
from trihydro.geometry import shapes
from trihydro.stability.equilibrium import equilibrium  # noqa: E402
from trihydro.stability.gz import gz_curve_mass  # noqa: E402
from trihydro.stability.kn import kn_curves  # noqa: E402

DTC = os.path.join(os.path.dirname(ROOT), "shared", "reference-hulls", "DTC-scaled.stl.gz")
HEELS = np.arange(0.0, 90.0 + 1e-9, 2.5)


def best(fn, repeat):
    fn()                                           # warm-up
    times = []
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def wigley(nx, nz):
    return Body([Component("wigley", "hull", *shapes.wigley(nx=nx, nz=nz))],
                source="wigley %dx%d" % (nx, nz))


def dtc():
    if not os.path.exists(DTC):
        return None
    with tempfile.NamedTemporaryFile(suffix=".stl", delete=False) as fh:
        fh.write(gzip.open(DTC).read())
    try:
        b = load(fh.name)
        b.source = "DTC-scaled"
        return b
    finally:
        os.unlink(fh.name)


def load_case(body, draft):
    """Mass at an upright draft and G on the centreline at LCB, GM = 5 % of the breadth."""
    from trihydro.hydro.kernel import hydrostatics
    h = hydrostatics(body, draft=draft)
    kg = h.kmt - 0.05 * h.bwl
    return h.displacement, np.array([h.lcb, 0.0, kg])


def report(name, body, repeat):
    n = len(body.faces)
    draft = body.lo[2] + (0.244 / 0.572 if "DTC" in name else 6.25 / 10.0) * (
        body.hi[2] - body.lo[2])
    m, G = load_case(body, draft)
    t, r = best(lambda: gz_curve_mass(body, m, G, HEELS), repeat)
    ev = r.summary["evaluations"]
    print("%-18s %9d  GZ 37 heels %8.3f s  %5.2f evals/heel  %6.2e tri/s  GZmax %.4f m"
          % (name, n, t, ev / len(HEELS), n * ev / t, r.summary["gz_max"]))
    Gl = G + np.array([-0.02 * body.length, 0.01 * (body.hi[1] - body.lo[1]), 0.0])
    te, e = best(lambda: equilibrium(body, m, Gl), repeat)
    print("%-18s %9s  equilibrium %8.3f s  %2d iterations, %3d evaluations, heel %.3f, "
          "trim %.3f deg" % ("", "", te, e.iterations, e.evaluations, e.heel, e.trim))
    return t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="skip the 1M-triangle hull")
    args = ap.parse_args(argv)
    print("trihydro stability benchmark: Python %s, numpy %s, %s, %d cores"
          % (platform.python_version(), np.__version__, platform.system(), os.cpu_count()))
    sizes = [("wigley 10k", 60, 26), ("wigley 100k", 200, 78)]
    if not args.quick:
        sizes.append(("wigley 1M", 625, 250))
    bodies = {}
    for name, nx, nz in sizes:
        t0 = time.perf_counter()
        bodies[name] = wigley(nx, nz)
        tb = time.perf_counter() - t0
        report(name, bodies[name], args.repeat if "1M" not in name else 1)
        print("%-18s %9s  (model build %.2f s, not in the times above)" % ("", "", tb))
    d = dtc()
    if d is not None:
        report("DTC-scaled", d, args.repeat)
    else:
        print("DTC-scaled: %s not present, skipped" % DTC)
    body = bodies["wigley 100k"]
    vmax = body.volume()
    masses = np.linspace(0.2, 0.7, 10) * 1.025 * vmax
    t, kn = best(lambda: kn_curves(body, masses, HEELS), 1)
    print("%-18s %9d  KN 10 x 37     %8.3f s  (%.4f s per displacement)"
          % ("wigley 100k", len(body.faces), t, t / len(masses)))


if __name__ == "__main__":
    main()
