"""Benchmark of one damage case against an intact GZ curve (a script, not a timed test).

    .venv/bin/python benchmarks/bench_damage.py [--repeat 3] [--matrix]

On the trimaran sample and on the DTC reference hull (116k triangles; skipped when
``../shared/reference-hulls/DTC-scaled.stl.gz`` is absent), each with six box compartments
inside the main hull: one damage case (two adjacent compartments, lost buoyancy) = the
damaged free-floating equilibrium + the damaged GZ curve 0°–60° in steps of 2.5°, free
trim (with the added-weight GZ and RM at every point and the floodwater per space), timed
against the intact GZ curve over the same heels for the same load. Goal: ≤ 2× the intact
curve. The compartment checks (closed, no overlaps) run once per model, in the warm-up.

``--matrix``: a two-compartment damage matrix of 100 cases (14 double-bottom compartments
of the trimaran: 14 singles and the first 86 of their 91 pairs) through ``trihydro damage
--workers N``, the batch runner's process pool, with 1 and 2 workers, whole processes.
"""
from __future__ import annotations

import argparse
import gzip
import itertools
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "engine"))

import numpy as np  # noqa: E402

from trihydro import Body, Component, FixedWeight, damage, load  # noqa: E402
from trihydro.damage.model import winding_numbers  # noqa: E402
from trihydro.geometry.shapes import box  # noqa: E402
from trihydro.hydro.kernel import hydrostatics  # noqa: E402
from trihydro.stability.equilibrium import solve_equilibrium  # noqa: E402
from trihydro.stability.gz import gz_curve  # noqa: E402

DTC = os.path.join(os.path.dirname(ROOT), "shared", "reference-hulls", "DTC-scaled.stl.gz")
HEELS = np.arange(0.0, 60.0 + 1e-9, 2.5)


def best(fn, repeat):
    fn()                                           # warm-up
    times = []
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def with_compartments(body, x0, x1, half_breadth, z0, z1, n=6):
    """The body plus n box compartments side by side between x0 and x1 (each checked
    to lie inside the hulls by the winding number of its corners)."""
    comps = list(body.components)
    xs = np.linspace(x0, x1, n + 1)
    tris = body.tris
    for i in range(n):
        v, f = box(xs[i + 1] - xs[i], 2 * half_breadth, z1 - z0, origin=(xs[i], 0.0, z0))
        w = winding_numbers(v, tris)
        if np.any(w < 0.5):
            raise SystemExit("bench_damage: compartment %d is not inside the hull" % (i + 1))
        comps.append(Component("C%d" % (i + 1), "compartment", v, f, permeability=0.95))
    return Body(comps, source=body.source, meta=body.meta)


def trimaran():
    b = load(os.path.join(ROOT, "samples", "trimaran.3dm"))
    # Double-bottom compartments under the ballast tank (which spans z 2.0-5.2 m).
    b = with_compartments(b, 20.0, 50.0, 1.2, 0.6, 1.9)
    return b, FixedWeight(1400.0, (35.78, 0.0, 7.5))


def dtc():
    if not os.path.exists(DTC):
        return None
    with tempfile.NamedTemporaryFile(suffix=".stl", delete=False) as fh:
        fh.write(gzip.open(DTC).read())
    try:
        b = load(fh.name)
    finally:
        os.unlink(fh.name)
    b.source = "DTC-scaled"
    L = b.hi[0] - b.lo[0]
    draft = 14.5 / 59.407
    h = hydrostatics(b, draft=draft)
    kg = h.kmt - 0.05 * h.bwl
    b = with_compartments(b, b.lo[0] + 0.3 * L, b.lo[0] + 0.65 * L, 0.25 * h.bwl, 0.05, 0.4)
    return b, FixedWeight(h.displacement, (h.lcb, 0.0, kg))


def report(name, body, load, repeat):
    n = len(body.faces)
    ti, gi = best(lambda: gz_curve(body, load, HEELS), repeat)
    case = {"name": "C3+C4", "compartments": ["C3", "C4"]}
    intact = solve_equilibrium(body, load)
    td, r = best(lambda: damage.solve(body, load, case, heels=HEELS, intact=intact), repeat)
    eq = r["equilibrium"]
    print("%-12s %7d tri  intact GZ %2d heels %7.3f s  damage case %7.3f s  ratio %.2f  "
          "(damaged T %.4f m, heel %.3f, trim %.3f deg, GM %.4f m, %d GZ evaluations)"
          % (name, n, len(HEELS), ti, td, td / ti, eq["draft"], eq["heel"], eq["trim"],
             r["gm"], r.gz.summary["evaluations"]))
    return ti, td


def matrix(workers=(1, 2)):
    """100 cases of a two-compartment matrix through ``trihydro damage --workers N``."""
    from trihydro.service.transport import payload_of
    b = load(os.path.join(ROOT, "samples", "trimaran.3dm"))
    b = with_compartments(b, 19.0, 51.0, 1.2, 0.6, 1.9, n=14)
    names = ["C%d" % (i + 1) for i in range(14)]
    sets = [[n] for n in names] + [list(p) for p in itertools.combinations(names, 2)]
    sets = sets[:100]
    with tempfile.TemporaryDirectory() as tmp:
        model = os.path.join(tmp, "trimaran14.json")
        with open(model, "w") as fh:
            json.dump(payload_of(b), fh)
        cases = os.path.join(tmp, "cases.toml")
        with open(cases, "w") as fh:
            for s in sets:
                fh.write('[[case]]\nname = "%s"\ncompartments = [%s]\n\n'
                         % ("+".join(s), ", ".join('"%s"' % n for n in s)))
        env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "engine"))
        base = [sys.executable, "-m", "trihydro.cli", "-q", "damage", model, "--cases", cases,
                "--mass", "1400", "--cog", "35.78,0,7.5", "--criteria", "marpol",
                "--format", "json"]
        out = {}
        for w in workers:
            t = time.perf_counter()
            r = subprocess.run(base + ["--workers", str(w), "-o",
                                       os.path.join(tmp, "r%d.json" % w)],
                               env=env, capture_output=True, text=True)
            out[w] = time.perf_counter() - t
            if r.returncode not in (0, 1):          # 1: some case failed its criteria
                raise SystemExit("bench_damage --matrix: %s" % r.stderr[-2000:])
        same = (open(os.path.join(tmp, "r1.json")).read()
                == open(os.path.join(tmp, "r2.json")).read()) if 1 in out and 2 in out else None
    print("damage matrix, %d cases of 1 and 2 compartments (trimaran, 14 compartments), "
          "whole process:" % len(sets))
    for w, t in out.items():
        print("  --workers %d: %6.2f s  (%.3f s a case)" % (w, t, t / len(sets)))
    if 1 in out and 2 in out:
        print("  speed-up 1 -> 2 workers: %.2fx; results identical: %s"
              % (out[1] / out[2], same))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--matrix", action="store_true",
                    help="also the 100-case matrix through the batch runner")
    args = ap.parse_args(argv)
    print("trihydro damage benchmark: Python %s, numpy %s, %s, %d cores"
          % (platform.python_version(), np.__version__, platform.system(), os.cpu_count()))
    b, ld = trimaran()
    report("trimaran", b, ld, args.repeat)
    d = dtc()
    if d is None:
        print("DTC-scaled: %s not present, skipped" % DTC)
    else:
        report("DTC-scaled", d[0], d[1], args.repeat)
    if args.matrix:
        matrix()


if __name__ == "__main__":
    main()
