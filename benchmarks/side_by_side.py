"""Two revisions' benchmarks side by side, in one run (nothing in the kernel may get slower).

    python benchmarks/side_by_side.py [--base REV] [--runs 3] [SCRIPT ...]

Exports ``--base`` (default: the last commit before the engine moved into layer
subpackages) with ``git archive`` into a temporary folder, and runs each benchmark script
of the kernel's figures (default ``bench_kernel.py``, ``bench_stability.py``,
``bench_tanks.py``) there and in this working tree, alternating which goes first, ``--runs``
times. Each revision runs its own copy of the script on its own engine. The optional
reference hulls are found beside both (``../shared``).

Output lines are paired by their text with the numbers taken out; for each pair the
medians over the runs of every number are printed for both revisions, with head/base.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The last commit with the flat engine/trihydro/*.py layout (before 04d3009).
BASE = "c927fe4"
SCRIPTS = ("bench_kernel.py", "bench_stability.py", "bench_tanks.py")
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def export(rev, into):
    """``git archive`` of ``rev`` unpacked into ``into``."""
    os.makedirs(into)
    archive = subprocess.run(["git", "-C", ROOT, "archive", rev], check=True,
                             capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", into], input=archive, check=True)


def run_script(tree, script):
    """Standard output of ``python benchmarks/SCRIPT`` in ``tree``, and its wall time."""
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, os.path.join("benchmarks", script)], cwd=tree,
                          capture_output=True, text=True)
    if done.returncode:
        sys.exit("%s in %s failed:\n%s" % (script, tree, done.stderr[-2000:]))
    return done.stdout, time.perf_counter() - t0


def lines_with_numbers(text):
    """``[(key, numbers, line)]``: each line with at least one number; the key is the line
    with its numbers replaced by ``#`` and an ordinal for repeated ones."""
    out, seen = [], {}
    for line in text.splitlines():
        nums = [float(x) for x in NUMBER.findall(line)]
        if not nums or line.startswith("machine"):
            continue
        sk = " ".join(NUMBER.sub("#", line).split())
        seen[sk] = seen.get(sk, 0) + 1
        out.append(((sk, seen[sk]), nums, line.strip()))
    return out


def medians(outputs):
    """Per key, the median of each number over the runs, and the first run's line."""
    table, lines = {}, {}
    for text in outputs:
        for key, nums, line in lines_with_numbers(text):
            table.setdefault(key, []).append(nums)
            lines.setdefault(key, line)
    return {k: ([statistics.median(col) for col in zip(*v)], lines[k])
            for k, v in table.items() if len({len(n) for n in v}) == 1}


def fmt(x):
    return ("%.4g" % x) if x else "0"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scripts", nargs="*", default=list(SCRIPTS))
    p.add_argument("--base", default=BASE, help="the revision to compare against "
                   "(default %(default)s, before the layer subpackages)")
    p.add_argument("--runs", type=int, default=3)
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        base = os.path.join(tmp, "base")
        export(a.base, base)
        shared = os.path.join(os.path.dirname(ROOT), "shared")
        if os.path.isdir(shared):
            os.symlink(shared, os.path.join(tmp, "shared"))
        head_rev = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"],
                                  capture_output=True, text=True).stdout.strip()
        print("base %s against head %s, %d runs each, alternating; %d cores, Python %s"
              % (a.base, head_rev, a.runs, os.cpu_count(), sys.version.split()[0]))
        print("load average at the start: %.2f %.2f %.2f" % os.getloadavg())
        for script in a.scripts:
            outs = {"base": [], "head": []}
            walls = {"base": [], "head": []}
            for i in range(a.runs):
                order = ("base", "head") if i % 2 == 0 else ("head", "base")
                for who in order:
                    text, wall = run_script(base if who == "base" else ROOT, script)
                    outs[who].append(text)
                    walls[who].append(wall)
            mb, mh = medians(outs["base"]), medians(outs["head"])
            print("\n== %s (whole script: base %.1f s, head %.1f s, medians)"
                  % (script, statistics.median(walls["base"]),
                     statistics.median(walls["head"])))
            for key in [k for k in mh if k in mb]:
                (b, _), (h, line) = mb[key], mh[key]
                if len(b) != len(h):
                    continue
                print("  " + line)
                print("    base      " + "  ".join(fmt(x) for x in b))
                print("    head      " + "  ".join(fmt(x) for x in h))
                print("    head/base " + "  ".join(
                    ("%.2f" % (y / x)) if x else "-" for x, y in zip(b, h)))
            for key in [k for k in mh if k not in mb]:
                print("  (head only) " + mh[key][1])
        print("\nload average at the end: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
