"""Scale benchmark: big models from file to results, time and peak memory (issue 10).

Run with ``make bench`` or ``.venv/bin/python benchmarks/bench_scale.py [--big]
[--numpy-hugepages]``. For UV spheres of about 100k and 1M triangles (and 5M with
``--big``) written as binary STL, each case runs in a fresh subprocess, numpy started as
the ``trihydro`` command starts it (no huge-page advice; ``--numpy-hugepages``: numpy's own
choice, for the library called from elsewhere), and reports:

- ``read``: the binary STL read (numpy, welded on float32 bits);
- ``checks``: the mesh checks of one component (weld, degenerate and coincident faces,
  edges, winding, shells and their nesting);
- ``body``: the merged solid (Morton order, moment prefix sums, tree, contacts, and the
  check for surfaces that cross, whose share is also given alone as ``crossing``);
- ``63 drafts`` and ``37 heels`` (a GZ curve, fixed trim);
- peak RSS (VmHWM of ``/proc/self/status``, else ``resource.getrusage``), and per
  triangle the peak beyond the loaded arrays (``B/tri``: the run's peak RSS less the RSS
  after the imports and the bytes of the loaded vertex and face arrays) and, for the
  record, beyond the read's own peak (``read``, which holds the file's bytes and the
  triangle soup, so it hides what the read needs).

Then the end-to-end wall time of ``trihydro gz`` (37 heels) and ``trihydro hydrostatics``
(63 drafts) on the 116k-triangle DTC ASCII STL when ../shared/reference-hulls has it, with
the engine's bytecode compiled once before the timed runs (as ``pip install`` compiles it:
a user never waits for the compiler; ``PYTHONDONTWRITEBYTECODE`` is overridden for them):
without the cache of loaded models, on a first run that stores the model in it, and on
the later runs that read it (:mod:`trihydro.io.modelcache`).
"""
import gzip
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ENGINE = os.path.join(os.path.dirname(HERE), "engine")
DTC = os.path.join(os.path.dirname(os.path.dirname(HERE)), "shared", "reference-hulls",
                   "DTC-scaled.stl.gz")

CHILD = r"""
import json, logging, resource, sys, time, tracemalloc
sys.path.insert(0, %(engine)r)
logging.disable(logging.WARNING)
import numpy as np
def _status(key):
    # /proc/self/status: VmHWM (the peak) and VmRSS (now) of this program alone; the
    # ru_maxrss of a child starts from its parent's at the fork.
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith(key + ":"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0
def rss():
    return _status("VmHWM")
def rss_now():
    return _status("VmRSS")
clock = time.perf_counter
cpu = time.process_time
t0, c0 = clock(), cpu()
from trihydro.io.meshfiles import read_stl
from trihydro.hydro.body import Body, Component
from trihydro.hydro.kernel import upright_table
from trihydro.stability.gz import gz_curve_mass
t1, c1 = clock(), cpu()
imports = rss_now()
(name, v, f), = read_stl(%(path)r)
loaded = v.nbytes + f.nbytes
t2, c2 = clock(), cpu()
base = rss()
tracemalloc.start()
c = Component(name, "hull", v, f, welded=True)
t3, c3 = clock(), cpu()
cross = []
_orig = Body._crossings
def _timed(self, hulls):
    a, b = clock(), cpu()
    _orig(self, hulls)
    cross.extend([clock() - a, cpu() - b])
Body._crossings = _timed
checks_peak = tracemalloc.get_traced_memory()[1]
tracemalloc.stop()
b = Body([c], source=name)
t4, c4 = clock(), cpu()
rows = upright_table(b, np.linspace(0.2, 4.8, 63))
t5, c5 = clock(), cpu()
g = gz_curve_mass(b, float(rows[40].displacement), (0.0, 0.0, 1.0),
                  np.arange(0.0, 90.01, 2.5), fixed_trim="equilibrium")
t6, c6 = clock(), cpu()
print(json.dumps({"T": int(len(f)), "read": [t2 - t1, c2 - c1], "checks": [t3 - t2, c3 - c2],
                  "body": [t4 - t3, c4 - c3], "crossing": cross, "drafts": [t5 - t4, c5 - c4],
                  "gz": [t6 - t5, c6 - c5], "base": base, "peak": rss(),
                  "imports": imports, "loaded": loaded,
                  "checks_peak": checks_peak}))
"""

def sphere_stl(path, n):
    """A UV sphere of radius 2.5 m centred at z = 2.5 (≈ n² triangles) as binary STL."""
    sys.path.insert(0, ENGINE)
    from trihydro.geometry import shapes
    from trihydro.io.meshfiles import STL_RECORD
    v, f = shapes.sphere(2.5, (0.0, 0.0, 2.5), n=n)
    rec = np.zeros(len(f), STL_RECORD)
    rec["vertices"] = v[f].astype(np.float32)
    with open(path, "wb") as fh:
        fh.write(b"trihydro bench_scale".ljust(80, b" "))
        fh.write(np.uint32(len(f)).tobytes())
        fh.write(rec.tobytes())
    return len(f)


def child_env(numpy_hugepages=False):
    """The environment of a case: numpy started as the ``trihydro`` command starts it
    (``NUMPY_MADVISE_HUGEPAGE=0``, see :func:`trihydro.cli.main.no_hugepage_advice`),
    or with numpy's own choice (``--numpy-hugepages``)."""
    env = dict(os.environ)
    if numpy_hugepages:
        env.pop("NUMPY_MADVISE_HUGEPAGE", None)
    else:
        env.setdefault("NUMPY_MADVISE_HUGEPAGE", "0")
    return env


def run_case(path, numpy_hugepages=False):
    out = subprocess.run([sys.executable, "-c", CHILD % {"engine": ENGINE, "path": path}],
                         capture_output=True, text=True, check=True,
                         env=child_env(numpy_hugepages))
    return json.loads(out.stdout.strip().splitlines()[-1])


def cli_wall(args, pycache, cache, repeat=3, numpy_hugepages=False):
    """{mode: (best wall, median wall, best CPU)} seconds of ``trihydro ARGS`` as a whole
    process; the CPU (user + system of the child) is the better guide on a shared machine.
    The engine's bytecode goes to ``pycache``, written by an untimed first run. The modes
    of the cache of loaded models (folder ``cache``): ``off`` (``--no-cache``), ``first``
    (the cache emptied before each run: the load plus storing it) and ``cached`` (read
    from it)."""
    import resource
    env = dict(os.environ, PYTHONPATH=ENGINE, PYTHONPYCACHEPREFIX=pycache,
               TRIHYDRO_CACHE="on", TRIHYDRO_CACHE_DIR=cache)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    if numpy_hugepages:
        env["NUMPY_MADVISE_HUGEPAGE"] = "1"     # the command would turn it off otherwise

    def run(extra=()):
        subprocess.run([sys.executable, "-m", "trihydro.cli"] + args + list(extra), env=env,
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    run(["--no-cache"])
    out = {}
    for mode in ("off", "first", "cached"):
        best, cpus = [], []
        for _ in range(repeat):
            if mode == "first":
                shutil.rmtree(cache, ignore_errors=True)
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            run(["--no-cache"] if mode == "off" else [])
            best.append(time.perf_counter() - t)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
        out[mode] = (min(best), sorted(best)[len(best) // 2], min(cpus))
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    sizes = [(100_000, 316), (1_000_000, 1000)]
    if "--big" in argv:
        sizes.append((5_000_000, 2236))
    hugepages = "--numpy-hugepages" in argv
    print("machine: %s, %d cores, Python %s, numpy %s; load average %s"
          % (platform.platform(), os.cpu_count() or 0, platform.python_version(), np.__version__,
             " ".join("%.2f" % x for x in os.getloadavg())))
    print("numpy's huge-page advice: %s" % ("numpy's choice (--numpy-hugepages)" if hugepages
                                            else "off, as the trihydro command runs"))
    tmp = tempfile.mkdtemp(prefix="trihydro-bench-")
    try:
        print("wall (cpu) seconds; peak RSS; bytes per triangle of the whole run beyond the "
              "loaded arrays (B/tri) and beyond the read's peak (read), and of the mesh checks "
              "alone (tracemalloc)")
        print("%9s %13s %13s %13s %13s %13s %13s %8s %7s %7s %7s" % (
            "triangles", "read", "checks", "body", "(crossing)", "63 drafts", "37 heels",
            "peak MB", "B/tri", "read", "checks"))
        for _, n in sizes:
            path = os.path.join(tmp, "sphere%d.stl" % n)
            T = sphere_stl(path, n)
            r = run_case(path, hugepages)
            cols = " ".join("%5.2f (%5.2f)" % tuple(r[k])
                            for k in ("read", "checks", "body", "crossing", "drafts", "gz"))
            print("%9d %s %8.0f %7.0f %7.0f %7.0f" % (
                T, cols, r["peak"] / 1e6, (r["peak"] - r["imports"] - r["loaded"]) / T,
                (r["peak"] - r["base"]) / T, r["checks_peak"] / T))
            os.remove(path)
        if os.path.exists(DTC):
            stl = os.path.join(tmp, "DTC.stl")
            with gzip.open(DTC, "rb") as src, open(stl, "wb") as dst:
                shutil.copyfileobj(src, dst)
            pycache = os.path.join(tmp, "pycache")
            cache = os.path.join(tmp, "model-cache")
            gz = cli_wall(["gz", stl, "--mass", "0.8", "--cog", "3,0,0.2", "--heel", "0:90:2.5",
                           "--fixed-trim"], pycache, cache, numpy_hugepages=hugepages)
            hy = cli_wall(["hydrostatics", stl, "--drafts", "0.05:0.36:0.005"], pycache, cache,
                          numpy_hugepages=hugepages)
            print("DTC (116k triangles, ASCII STL), end to end, best wall (median; best CPU) s:")
            print("%-46s %-22s %s" % ("", "trihydro gz (37 heels)",
                                      "trihydro hydrostatics (63 drafts)"))
            for mode, what in (("off", "without the cache (--no-cache)"),
                               ("first", "first run (the load stored in the cache)"),
                               ("cached", "later runs (the load from the cache)")):
                print("%-46s %-22s %s" % (what, "%.2f (%.2f; %.2f)" % gz[mode],
                                          "%.2f (%.2f; %.2f)" % hy[mode]))
        print("load average at the end: %s" % " ".join("%.2f" % x for x in os.getloadavg()))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
