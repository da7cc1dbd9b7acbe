"""The batch runner: jobs files, the process pool and Dask, results, resume, failures."""
import concurrent.futures as cf
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from trihydro.batch import Case, expand_jobs, read_jobs, run
from trihydro.batch import summary
from trihydro.cli.main import main
from trihydro.errors import TrihydroError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WIGLEY = os.path.join(ROOT, "samples", "wigley.stl")
BARGE = os.path.join(ROOT, "samples", "barge.stl")
ENV = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "engine"))


def gz_cases(n=24):
    """n GZ cases over two models, masses and KGs."""
    cases = []
    for i in range(n):
        if i % 2:
            model, mass, cog = WIGLEY, 2400 + 20 * i, "50,0,%g" % (3.6 + 0.05 * i)
        else:
            model, mass, cog = BARGE, 1500 + 10 * i, "30,0,%g" % (3.0 + 0.05 * i)
        cases.append(Case("c%02d" % i, "gz", {"model": model, "mass": mass, "cog": cog,
                                              "heel": "0:60:30"}))
    return cases


def strip(records):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in records]


def write_jobs(tmp_path, text, name="jobs.toml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_a_case_gives_the_commands_own_json(capsys):
    c = Case("one", "gz", {"model": WIGLEY, "mass": 2700, "cog": "50,0,4", "heel": "0:60:10"})
    rec, = run([c], workers=1)
    assert rec["ok"] and rec["case"] == "one" and rec["command"] == "gz"
    assert main(["gz", WIGLEY, "--mass", "2700", "--cog", "50,0,4", "--heel", "0:60:10",
                 "--format", "json"]) == 0
    direct = json.loads(capsys.readouterr().out)
    assert rec["result"] == direct            # the same bits as a single run
    assert rec["seconds"] > 0


@pytest.fixture(scope="module")
def ref12():
    """12 GZ cases (6 on each model) and their records with one worker."""
    cases = gz_cases(12)
    return cases, run(cases, workers=1)


def test_one_and_two_workers_and_a_thread_pool_give_identical_records(ref12):
    cases, one = ref12
    two = run(cases, workers=2)
    assert [r["case"] for r in one] == [c.name for c in cases]   # submission order
    assert all(r["ok"] for r in one)
    assert strip(one) == strip(two)
    with cf.ThreadPoolExecutor(2) as ex:                 # any concurrent.futures executor
        assert strip(run(cases, executor=ex)) == strip(one)


class _Counting(cf.ThreadPoolExecutor):
    """A thread pool that counts its tasks and can make the chunked ones die."""

    def __init__(self, die=False):
        cf.ThreadPoolExecutor.__init__(self, 2)
        self.tasks, self.die = [], die

    def submit(self, fn, *args, **kw):
        self.tasks.append(fn.__name__)
        if self.die and fn.__name__ == "run_tasks":
            f = cf.Future()
            f.set_exception(cf.process.BrokenProcessPool("killed"))
            return f
        return cf.ThreadPoolExecutor.submit(self, fn, *args, **kw)


def test_chunks_of_cases_give_the_same_records_and_die_together(ref12):
    """Cases in chunks of 3 (never two models in one task): the same records in the same
    order; a chunk whose worker dies fails each of its cases with the reason."""
    import concurrent.futures.process  # noqa: F401  (cf.process)
    cases, one = ref12
    cases = sorted(cases, key=lambda c: c.options["model"])     # 6 of each model
    ref = {r["case"]: r for r in strip(one)}
    with _Counting() as ex:
        got = run(cases, executor=ex, chunk=3)
    assert strip(got) == [ref[c.name] for c in cases]
    # 2 loads, then per model 3 + 3 cases: four tasks, each a chunk
    assert ex.tasks.count("load_task") == 2
    assert ex.tasks.count("run_tasks") == 4 and ex.tasks.count("run_task") == 0
    with _Counting(die=True) as ex:
        got = run(cases, executor=ex, chunk=3)
    assert [r["case"] for r in got] == [c.name for c in cases]
    assert not any(r["ok"] for r in got)
    assert all("BrokenProcessPool" in r["error"] for r in got)


@pytest.mark.slow
@pytest.mark.skipif(sys.version_info < (3, 10), reason="Dask needs Python 3.10")
def test_a_dask_local_cluster_gives_identical_records(ref12):
    """What ``--scheduler local-dask`` starts: a LocalCluster of 2 processes, with the
    worker settings that keep Dask's own threads off the cases' CPU time."""
    import os

    import dask

    from trihydro.batch import executors
    cases, ref = ref12
    with executors.make("local-dask", 2) as dx:
        assert len(dx.client.scheduler_info()["workers"]) == 2
        settings = dx.client.run(lambda: (
            os.environ.get("MALLOC_TRIM_THRESHOLD_"),
            dask.config.get("distributed.worker.profile.enabled"),
            dask.config.get("distributed.admin.tick.interval")))
        got = run(cases, executor=dx.executor)
        chunked = run(cases, executor=dx.executor, chunk=4)
    assert list(settings.values()) == [(None, False, "1s")] * 2
    assert strip(got) == strip(ref)
    assert strip(chunked) == strip(ref)


def test_bad_cases_are_reported_and_the_rest_finish(tmp_path):
    broken = tmp_path / "broken.stl"
    broken.write_text("solid x\nfacet normal 0 0 1\nendsolid\n")
    cases = gz_cases(4) + [
        Case("sinks", "gz", {"model": WIGLEY, "mass": 1e6, "cog": "50,0,4"}),
        Case("bad-model", "gz", {"model": str(broken), "mass": 10, "cog": "0,0,0"})]
    out = tmp_path / "r.jsonl"
    recs = run(cases, workers=2, output=str(out))
    assert [r["case"] for r in recs] == [c.name for c in cases]
    assert all(r["ok"] for r in recs[:4])
    bad = {r["case"]: r for r in recs[4:]}
    assert not bad["sinks"]["ok"] and "sink" in bad["sinks"]["error"]
    assert not bad["bad-model"]["ok"] and "broken.stl" in bad["bad-model"]["error"]
    assert "\n" not in bad["sinks"]["error"]
    lines = out.read_text().splitlines()
    assert [json.loads(x)["case"] for x in lines] == [c.name for c in cases]


def test_a_worker_that_dies_fails_its_case_and_the_batch_goes_on():
    cases = gz_cases(5)
    cases.insert(2, Case("die", "gz", {"model": WIGLEY, "mass": 2700, "cog": "50,0,4"}))
    recs = run(cases, workers=2, runner="batch_killer")
    by = {r["case"]: r for r in recs}
    assert not by["die"]["ok"] and "worker process died" in by["die"]["error"]
    assert all(by[c.name]["ok"] for c in cases if c.name != "die")
    assert [r["case"] for r in recs] == [c.name for c in cases]


def test_validation_lists_every_problem_before_anything_runs(tmp_path):
    jobs = write_jobs(tmp_path, """
[defaults]
command = "gz"
mass = 2700
cog = "50,0,4"

[[case]]
name = "fine"
model = "%s"

[[case]]
name = "typo"
model = "%s"
heels = "0:30:5"

[[case]]
name = "lost1"
model = "nowhere.stl"

[[case]]
name = "lost2"
model = "nowhere.stl"

[[case]]
name = "nocmd"
command = "gzz"
model = "%s"
""" % (WIGLEY, WIGLEY, WIGLEY))
    out = tmp_path / "r.jsonl"
    with pytest.raises(TrihydroError) as e:
        run(read_jobs(jobs), output=str(out))
    msg = str(e.value)
    assert "nothing was run" in msg
    assert 'case "typo": unknown option \'heels\' for gz' in msg
    assert msg.count("nowhere.stl: no such file") == 1 and "cases lost1, lost2" in msg
    assert 'case "nocmd": unknown command \'gzz\'' in msg
    assert not out.exists()


def test_the_cli_reports_validation_errors_in_one_error(tmp_path, capsys):
    jobs = write_jobs(tmp_path, '[[case]]\nname = "a"\ncommand = "gz"\nmodel = "%s"\n'
                                'mass = 2700\ncog = "50,0,4"\nbogus = 1\n' % WIGLEY)
    assert main(["batch", jobs]) == 2
    err = capsys.readouterr().err
    assert err.startswith("trihydro: error: 1 problem in the cases")
    assert "unknown option 'bogus'" in err and "Traceback" not in err


def test_a_jobs_syntax_error_names_its_line(tmp_path):
    jobs = write_jobs(tmp_path, '[defaults]\ncommand = "gz"\nheel = 0:60\n')
    with pytest.raises(TrihydroError, match=r"jobs.toml, line 3: TOML syntax error"):
        read_jobs(jobs)
    j = write_jobs(tmp_path, '{"case": [\n{"name": 1,}\n]}', name="jobs.json")
    with pytest.raises(TrihydroError, match=r"jobs.json, line 2: JSON syntax error"):
        read_jobs(j)


def test_sweeps_expand_to_the_cartesian_product(tmp_path):
    cases = expand_jobs({"defaults": {"command": "gz", "heel": "0:60:5"},
                         "case": [{"name": "x", "model": "a.3dm", "mass": 1}],
                         "sweep": {"model": ["m1.3dm", "m2.3dm"], "mass": [1, 2, 3],
                                   "cog": "0,0,1"}}, base=str(tmp_path))
    assert len(cases) == 1 + 6
    assert cases[1].name == "model=m1-mass=1" and cases[-1].name == "model=m2-mass=3"
    assert all(c.options["heel"] == "0:60:5" and c.command == "gz" for c in cases)
    named = expand_jobs({"defaults": {"command": "gz"},
                         "sweep": {"name": "v{n:03d}-{model}", "model": ["a/b.3dm", "c.stl"]}})
    assert [c.name for c in named] == ["v001-b", "v002-c"]
    with pytest.raises(TrihydroError, match="more than the limit"):
        expand_jobs({"defaults": {"command": "gz"}, "sweep": {"a": list(range(1000)),
                                                              "b": list(range(2000))}})
    with pytest.raises(TrihydroError, match="unique"):
        expand_jobs({"defaults": {"command": "gz"}, "case": [{"name": "a"}, {"name": "a"}]})


def test_relative_paths_are_from_the_jobs_file_and_inputs_are_shipped(tmp_path):
    (tmp_path / "sub").mkdir()
    import shutil
    shutil.copy(WIGLEY, tmp_path / "sub" / "w.stl")
    (tmp_path / "sub" / "df.csv").write_text("60,-4,6.5\n")
    jobs = write_jobs(tmp_path / "sub", '[[case]]\nname = "a"\ncommand = "gz"\n'
                                        'model = "w.stl"\nmass = 2700\ncog = "50,0,4"\n'
                                        'downflooding_file = "df.csv"\nheel = "0:60:10"\n')
    rec, = run(read_jobs(jobs), workers=1)
    assert rec["ok"], rec
    assert rec["result"]["summary"]["theta_f"] is not None   # the opening was read


def _start_sweep(tmp_path, heel, cases, workers, records):
    """(process, jobs, results path) of `trihydro batch` over ``cases`` GZ curves of the
    Wigley hull at heels ``heel`` on ``workers`` workers, in its own session, once its
    results hold ``records`` lines (or after 120 s)."""
    lines = ['[defaults]\ncommand = "gz"\nheel = "%s"\nmodel = "%s"\n' % (heel, WIGLEY),
             '[sweep]\nmass = [%s]\ncog = "50,0,4"\n' % ", ".join(str(2300 + 20 * i)
                                                              for i in range(cases))]
    jobs = write_jobs(tmp_path, "".join(lines))
    out = tmp_path / "r.jsonl"
    p = subprocess.Popen([sys.executable, "-m", "trihydro.cli", "batch", jobs, "-o", str(out),
                          "--workers", str(workers)], env=ENV, start_new_session=True,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while time.time() - t0 < 120:
        if out.exists() and len(out.read_text().splitlines()) >= records:
            break
        time.sleep(0.05)
    return p, jobs, out


def test_resume_after_a_kill_neither_recomputes_nor_duplicates(tmp_path):
    p, jobs, out = _start_sweep(tmp_path, "0:90:2", 10, 1, 2)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    before = {json.loads(x)["case"]: json.loads(x) for x in out.read_text().splitlines()
              if x.endswith("}")}
    assert 2 <= len(before) < 10
    assert main(["batch", jobs, "-o", str(out), "--resume", "--workers", "2"]) == 0
    after = [json.loads(x) for x in out.read_text().splitlines()]
    names = [c.name for c in read_jobs(jobs)]
    assert [r["case"] for r in after] == names            # all, once, in order
    for r in after:
        if r["case"] in before:
            assert r == before[r["case"]]                 # kept, not recomputed
    assert all(r["ok"] for r in after)


def _children(pid):
    """The process ids whose parent is ``pid`` (Linux /proc)."""
    kids = []
    for d in os.listdir("/proc"):
        try:
            with open("/proc/%s/stat" % d) as fh:
                if int(fh.read().rsplit(")", 1)[1].split()[1]) == pid:
                    kids.append(int(d))
        except (OSError, ValueError, IndexError):
            pass
    return kids


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs /proc")
def test_workers_end_when_the_batch_is_killed(tmp_path):
    """SIGKILL of the batch alone (not its process group): its pool's workers, which
    would be reparented and sleep forever, notice and end."""
    p, _, _ = _start_sweep(tmp_path, "0:90:1", 40, 2, 1)
    try:
        workers = _children(p.pid)
        assert workers, "no worker processes"
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
        t0 = time.time()
        while time.time() - t0 < 20 and any(_alive(w) for w in workers):
            time.sleep(0.1)
        assert not [w for w in workers if _alive(w)], "workers outlived the batch"
    finally:
        try:
            os.killpg(p.pid, signal.SIGKILL)       # whatever is left of this test's batch
        except OSError:
            pass


def _alive(pid):
    """True while ``pid`` runs (a zombie, reaped by init, counts as ended)."""
    try:
        with open("/proc/%d/stat" % pid) as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def test_summary_csv_and_parquet(tmp_path):
    cases = gz_cases(4)
    recs = run(cases, workers=1)
    csv_path = tmp_path / "s.csv"
    summary.write(recs, str(csv_path), cases)
    import csv
    rows = list(csv.DictReader(open(csv_path)))
    assert [r["case"] for r in rows] == [c.name for c in cases]
    assert float(rows[1]["gm0"]) == recs[1]["result"]["summary"]["gm0"]
    assert rows[1]["opt.mass"] == str(cases[1].options["mass"])
    import pyarrow.parquet as pq       # in the [test] extra: a hard dependency here
    summary.write(recs, str(tmp_path / "s.parquet"), cases)
    t = pq.read_table(str(tmp_path / "s.parquet")).to_pydict()
    assert t["gm0"][2] == recs[2]["result"]["summary"]["gm0"]
    with pytest.raises(TrihydroError, match="use a .csv or .parquet"):
        summary.write(recs, str(tmp_path / "s.txt"), cases)


def test_an_unreachable_scheduler_is_a_quick_clear_error(tmp_path, capsys):
    jobs = write_jobs(tmp_path, '[[case]]\nname = "a"\ncommand = "gz"\nmodel = "%s"\n'
                                'mass = 2700\ncog = "50,0,4"\n' % WIGLEY)
    t0 = time.time()
    assert main(["batch", jobs, "--scheduler", "tcp://127.0.0.1:9", "--timeout", "0.5"]) == 2
    assert time.time() - t0 < 20
    err = capsys.readouterr().err
    assert err.startswith("trihydro: error: ")
    assert ("cannot reach the Dask scheduler at tcp://127.0.0.1:9" in err
            or "needs Python 3.10" in err)
    assert "Traceback" not in err


def test_a_missing_dask_names_the_extra(monkeypatch):
    from trihydro.batch import executors
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(TrihydroError, match=r'needs (Dask: pip install "trihydro\[dask\]"|'
                                            r'Dask, which needs Python 3.10)'):
        with executors.make("local-dask", 1):
            pass


def test_the_cli_writes_jsonl_and_a_summary(tmp_path, capsys):
    jobs = write_jobs(tmp_path, '[defaults]\ncommand = "hydrostatics"\nmodel = "%s"\n'
                                '[sweep]\ndraft = [2.0, 2.5]\n' % BARGE)
    out = tmp_path / "r.jsonl"
    assert main(["batch", jobs, "-o", str(out), "--workers", "1",
                 "--summary", str(tmp_path / "s.csv")]) == 0
    recs = [json.loads(x) for x in out.read_text().splitlines()]
    assert [r["case"] for r in recs] == ["draft=2.0", "draft=2.5"]
    assert recs[0]["result"]["rows"][0]["draft"] == 2.0
    assert "2 cases, 2 ok, 0 failed" in capsys.readouterr().err
    assert main(["batch", jobs, "--list"]) == 0
    assert "draft=2.5\thydrostatics" in capsys.readouterr().out


def _gm_of(body, item):
    """A pure function of one body and an item, for map_body."""
    from trihydro.stability.equilibrium import solve_equilibrium
    from trihydro.stability.loads import FixedWeight
    mass, kg = item
    x = float(body.vertices[:, 0].mean())
    return solve_equilibrium(body, FixedWeight(mass, [x, 0.0, kg])).gmt


def test_map_body_ships_the_body_once_and_keeps_the_order():
    from trihydro import load
    from trihydro.batch import map_body
    body = load(WIGLEY)
    items = [(2500.0 + 50 * i, 3.5 + 0.1 * i) for i in range(6)]
    got = map_body(_gm_of, body, items, workers=2)
    assert got == [_gm_of(body, it) for it in items]
    with cf.ThreadPoolExecutor(2) as ex:
        assert map_body(_gm_of, body, items, executor=ex) == got


def test_jobs_text_round_trips(tmp_path):
    from trihydro.batch import jobs_text
    cases = [Case("a b", "gz", {"model": "m.3dm", "mass": 1.5, "cog": [1, 0, 2.5],
                                "fixed_trim": True, "heel": "0:60:5"}, params={"beam": 9.0}),
             Case("c", "hydrostatics", {"model": 'we"ird.stl', "draft": 2})]
    p = tmp_path / "j.toml"
    p.write_text(jobs_text(cases, defaults={"rho": 1.025}))
    back = read_jobs(str(p))
    assert [(c.name, c.command, c.params) for c in back] == [
        ("a b", "gz", {"beam": 9.0}), ("c", "hydrostatics", {})]
    assert back[0].options == dict(cases[0].options, rho=1.025)
    assert back[1].options["model"] == 'we"ird.stl'


def test_damage_cases_through_the_runner_equal_the_serial_run(tmp_path, capsys):
    """``damage --workers 2`` sends its cases through the batch runner: the same JSON."""
    s = os.path.join(ROOT, "samples")
    base = ["damage", os.path.join(s, "damage_barge.json"),
            "--loading", os.path.join(s, "damage", "barge_loading.toml"),
            "--cases", os.path.join(s, "damage", "barge_cases.toml"), "--criteria", "marpol",
            "--heel", "0:40:10", "--format", "json"]
    assert main(base) in (0, 1)
    serial = json.loads(capsys.readouterr().out)
    assert main(base + ["--workers", "2"]) in (0, 1)
    assert json.loads(capsys.readouterr().out) == serial
    assert len(serial["cases"]) >= 2


def test_outputs_are_checked_before_anything_runs(tmp_path, capsys):
    import shutil
    shutil.copy(WIGLEY, tmp_path / "w.stl")
    jobs = write_jobs(tmp_path, '[[case]]\nname = "a"\ncommand = "gz"\nmodel = "w.stl"\n'
                                'mass = 2700\ncog = "50,0,4"\n')
    before = (tmp_path / "w.stl").read_bytes()
    assert main(["batch", jobs, "-o", str(tmp_path / "w.stl")]) == 2
    assert "that is an input of case \"a\"" in capsys.readouterr().err
    assert (tmp_path / "w.stl").read_bytes() == before        # the model is untouched
    for bad, msg in ((str(tmp_path / "s.txt"), "use a .csv or .parquet"),
                     (str(tmp_path / "no" / "s.csv"), "does not exist")):
        assert main(["batch", jobs, "-o", str(tmp_path / "r.jsonl"), "--summary", bad]) == 2
        assert msg in capsys.readouterr().err
        assert not (tmp_path / "r.jsonl").exists()             # nothing ran


def test_named_criteria_pass_through_and_files_are_shipped(tmp_path):
    """``--criteria FILE|NAME``: a bundled name stays a name; a file is shipped."""
    import shutil
    s = os.path.join(ROOT, "samples")
    for f in ("damage_barge.json",):
        shutil.copy(os.path.join(s, f), tmp_path / f)
    shutil.copytree(os.path.join(s, "damage"), tmp_path / "damage")
    jobs = write_jobs(tmp_path, '[defaults]\ncommand = "damage"\nmodel = "damage_barge.json"\n'
                                'loading = "damage/barge_loading.toml"\n'
                                'cases = "damage/barge_cases.toml"\nheel = "0:40:20"\n'
                                '[sweep]\ncriteria = ["marpol", "icll"]\n')
    recs = run(read_jobs(jobs), workers=1)
    assert all(r["ok"] for r in recs), recs
    assert [r["result"]["criteria"] for r in recs] == ["marpol", "icll"]


def test_limiting_kg_through_the_runner_equals_the_serial_run(capsys):
    """``limiting-kg --workers 2``: its (displacement, trim) points through the runner."""
    base = ["limiting-kg", BARGE, "--displacements", "1500,2500", "--trim", "0,0.5",
            "--heel", "0:60:5", "--tol", "0.01", "--format", "json"]
    assert main(base) == 0
    serial = json.loads(capsys.readouterr().out)
    assert main(base + ["--workers", "2"]) == 0
    assert json.loads(capsys.readouterr().out) == serial
    assert [(r["displacement"], r["trim"]) for r in serial["rows"]] == [
        (1500.0, 0.0), (1500.0, 0.5), (2500.0, 0.0), (2500.0, 0.5)]


def test_resume_refuses_a_file_that_is_not_these_results(tmp_path, capsys):
    """--resume rewrites -o: a file that is not the results of this jobs file is an
    error that says what it is, and the file is left untouched."""
    jobs = write_jobs(tmp_path, '[[case]]\nname = "a"\ncommand = "gz"\nmodel = "%s"\n'
                                'mass = 2700\ncog = "50,0,4"\nheel = "0:60:30"\n' % WIGLEY)
    loading = tmp_path / "ls.json"
    loading.write_text('{\n  "lightship": {"mass": 2700, "cog": [50, 0, 4]}\n}\n')
    for content, what in ((b"garbage\n", "line 1 is not JSON"),
                          (b"\xff\xfe\x00binary", "bytes that are not UTF-8 text"),
                          (loading.read_bytes(), "one JSON document, perhaps an input file"),
                          (b'{"case": "zz", "ok": true, "command": "gz"}\n',
                           'line 1 is the record of case "zz", which the jobs file does not'),
                          (b'{"case": "a", "ok": true, "command": "kn"}\n',
                           'line 1 is a record of case "a" by command kn, not gz'),
                          (b'{"case": "a", "ok": true, "command": "gz"}\n[1]\n',
                           "line 2 is not a record of a case"),
                          (b'{"case": "a", "ok": true, "command": "gz"}\nnope',
                           "its last line is not a record")):
        out = tmp_path / "r.jsonl"
        out.write_bytes(content)
        assert main(["batch", jobs, "-o", str(out), "--resume", "--workers", "1"]) == 2
        err = capsys.readouterr().err
        assert err.startswith("trihydro: error: --resume: -o %s is not the results file of "
                              "these cases (" % out), err
        assert what in err and err.endswith("; it was left untouched\n"), err
        assert out.read_bytes() == content
    # A record torn by a kill is recomputed, as is an empty file.
    for content in (b'{"case": "a", "ok": true, "comm', b""):
        out.write_bytes(content)
        assert main(["-q", "batch", jobs, "-o", str(out), "--resume", "--workers", "1"]) == 0
        rec, = [json.loads(x) for x in out.read_text().splitlines()]
        assert rec["case"] == "a" and rec["ok"]


def test_nested_batch_bad_plots_and_too_many_workers_are_refused(tmp_path, capsys):
    jobs = write_jobs(tmp_path, '[[case]]\nname = "a"\ncommand = "batch"\nmodel = "%s"\n'
                                '[[case]]\nname = "b"\ncommand = "gz"\nmodel = "%s"\n'
                                'mass = 2700\ncog = "50,0,4"\nplot = "b.bmp"\n'
                      % (WIGLEY, WIGLEY))
    for extra in (["--list"], []):
        assert main(["batch", jobs] + extra) == 2
        err = capsys.readouterr().err
        assert 'case "a": a case cannot be a batch (give its cases in this jobs file)' in err
        # (a plot is taken from the jobs file's folder, as every relative path)
        assert 'case "b": --plot %s: unknown format \'bmp\'' % (tmp_path / "b.bmp") in err
        assert "Traceback" not in err
    one = write_jobs(tmp_path, '[[case]]\nname = "a"\ncommand = "gz"\nmodel = "%s"\n'
                               'mass = 2700\ncog = "50,0,4"\n' % WIGLEY, name="one.toml")
    assert main(["batch", one, "--workers", "100000"]) == 2
    assert ("trihydro: error: --workers 100000: more than 256 worker processes (each loads "
            "the model); give at most 256\n") == capsys.readouterr().err
    assert main(["limiting-kg", WIGLEY, "--displacements", "2700", "--workers", "1000"]) == 2
    assert "--workers 1000: more than 256 worker processes" in capsys.readouterr().err


def test_cases_writing_one_file_are_refused_before_anything_runs(tmp_path, capsys):
    """Two cases' plots on one file, a case's plot on the batch's -o, --summary or jobs
    file, or on another case's input: one would overwrite the other."""
    loading = tmp_path / "ls.json"
    loading.write_text('{\n  "lightship": {"mass": 2700, "cog": [50, 0, 4]}\n}\n')
    head = '[defaults]\ncommand = "gz"\nmodel = "%s"\nheel = "0:60:30"\n' % WIGLEY
    case = '[[case]]\nname = "%s"\nmass = 2700\ncog = "50,0,4"\nplot = "%s"\n'
    same = str(tmp_path / "same.png")
    jobs = write_jobs(tmp_path, head + case % ("a", same) + case % ("b", same))
    out = tmp_path / "r.jsonl"
    for extra in (["--list"], ["-o", str(out)]):
        assert main(["batch", jobs] + extra) == 2
        err = capsys.readouterr().err
        assert ('case "b": --plot %s is also the --plot of case "a": give each case a file '
                'of its own' % same) in err, err
    assert not out.exists() and not os.path.exists(same)
    png = str(tmp_path / "r.png")
    jobs = write_jobs(tmp_path, head + case % ("a", png), name="one.toml")
    for extra in (["--list", "-o", png], ["-o", png]):
        assert main(["batch", jobs] + extra) == 2
        assert ('case "a": --plot %s is also the batch\'s -o: give the case a file of its '
                'own' % png) in capsys.readouterr().err
    assert not os.path.exists(png)
    jobs = write_jobs(tmp_path, head + case % ("a", str(tmp_path / "s.csv")), name="s.toml")
    assert main(["batch", jobs, "-o", str(out), "--summary", str(tmp_path / "s.csv")]) == 2
    assert "is also the batch's --summary" in capsys.readouterr().err
    crit = tmp_path / "c.png"                      # an input file of case "b"
    crit.write_text("not a picture\n")
    jobs = write_jobs(tmp_path, head + case % ("a", crit) + '[[case]]\nname = "b"\n'
                      'command = "criteria"\nmass = 2700\ncog = "50,0,4"\ncriteria = "%s"\n'
                      % crit, name="in.toml")
    assert main(["batch", jobs, "-o", str(out)]) == 2
    # (case "b" would fail on that input too: its command's own checks run up front)
    assert ('trihydro: error: 2 problems in the cases, nothing was run:\n  case "b": c.png: '
            "unknown file type '.png' (use .toml or .json)\n  case \"a\": --plot "
            '%s is an input of case "b": refusing to write over an input\n' % crit
            ) == capsys.readouterr().err
    assert crit.read_text() == "not a picture\n" and not out.exists()


def test_a_cases_own_limits_apply_in_the_worker():
    """A case's max_solves (and max_points) is its command line's, not the batch's."""
    c = Case("few", "gz", {"model": WIGLEY, "mass": 2700, "cog": "50,0,4", "heel": "0:60:30",
                           "max_solves": 2})
    rec, = run([c], workers=1)
    assert not rec["ok"] and rec["error"].endswith(
        "3 solves on a model of %s triangles, more than the limit of 2 (raise it with "
        "--max-solves N)" % rec["error"].split("on a model of ")[1].split()[0]), rec


def test_a_report_case_writes_the_booklet_its_output_names(tmp_path, capsys):
    """A report has no JSON of its own: the case names its booklet (``output``), which is
    checked as the other files the cases write."""
    model = os.path.join(ROOT, "samples", "damage_barge.json")     # a payload: quick
    loading = os.path.join(ROOT, "samples", "damage", "barge_loading.toml")
    case = ('[[case]]\nname = "%s"\ncommand = "report"\nmodel = "%s"\nloading = "%s"\n'
            'heel = "0:60:10"\n' % ("%s", model, loading))
    html = tmp_path / "r.html"
    jobs = write_jobs(tmp_path, case % "r" + 'output = "%s"\n' % html)
    out = tmp_path / "res.jsonl"
    assert main(["-q", "batch", jobs, "-o", str(out), "--workers", "1"]) == 0
    rec, = [json.loads(x) for x in out.read_text().splitlines()]
    assert rec["ok"] and rec["result"] == {"output": str(html)}, rec
    assert html.read_text().lstrip().lower().startswith("<!doctype html")
    two = write_jobs(tmp_path, (case % "a" + 'output = "%s"\n' % html)
                     + (case % "b" + 'output = "%s"\n' % html), name="two.toml")
    assert main(["batch", two, "--list"]) == 2
    assert ('case "b": -o %s is also the -o of case "a": give each case a file of its own'
            % html) in capsys.readouterr().err
    none = write_jobs(tmp_path, case % "n", name="none.toml")
    assert main(["batch", none, "--list"]) == 2
    assert ('case "n": the following arguments are required: -o/--output'
            in capsys.readouterr().err)


def test_option_conflicts_are_found_before_any_case_runs(tmp_path, capsys):
    """The command's own checks before it loads its model (options that exclude each
    other, a value it parses itself) are the batch's: --list says them, nothing runs."""
    s = os.path.join(ROOT, "samples")
    ld = tmp_path / "ls.toml"
    ld.write_text("[lightship]\nmass = 2700\ncog = [50, 0, 4]\n")
    head = '[defaults]\ncommand = "gz"\nmodel = "%s"\nheel = "0:60:30"\n' % WIGLEY
    jobs = write_jobs(tmp_path, head
                      + '[[case]]\nname = "ok"\nmass = 2700\ncog = "50,0,4"\n'
                      + '[[case]]\nname = "z"\nmass = 2700\ncog = "50,0,4"\n'
                        'loading = "ls.toml"\n'
                      + '[[case]]\nname = "w"\nmass = 2700\ncog = "50,0,4"\n'
                        'fixed_trim = "yes"\n'
                      + '[[case]]\nname = "c"\ncommand = "criteria"\nmass = 2700\n'
                        'cog = "50,0,4"\nfixed_trim = "no"\n'
                      + '[[case]]\nname = "d"\ncommand = "damage"\nmodel = "%s"\n'
                        'cases = "%s"\nmass = 2700\n'
                        % (os.path.join(s, "damage_barge.json"),
                           os.path.join(s, "damage", "barge_cases.toml")))
    out = tmp_path / "r.jsonl"
    for extra in (["--list"], ["-o", str(out)]):
        assert main(["batch", jobs] + extra) == 2
        err = capsys.readouterr().err
        assert err.startswith("trihydro: error: 4 problems in the cases"), err
        assert ('case "z": --loading gives the mass and centre of gravity: leave out --mass'
                in err)
        assert ("case \"w\": --fixed-trim 'yes': expected a trim in degrees (or nothing, for "
                "the equilibrium trim)") in err
        assert "case \"c\": --fixed-trim 'no'" in err
        assert 'case "d": damage: give both --mass and --cog (or --loading FILE)' in err
        assert "Traceback" not in err and 'case "ok"' not in err
    assert not out.exists()
    # The same checks on the command line, before the model is read.
    assert main(["gz", os.path.join(str(tmp_path), "none.stl"), "--mass", "1",
                 "--cog", "1,0,1", "--fixed-trim", "yes"]) == 2
    assert "--fixed-trim 'yes'" in capsys.readouterr().err


def test_relative_outputs_are_taken_from_the_jobs_files_folder(tmp_path, monkeypatch,
                                                               capsys):
    """plot and output, as every relative path of a case, are relative to the jobs file,
    and the collision checks hold on the paths so resolved."""
    sub = tmp_path / "jobs"
    sub.mkdir()
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    head = '[defaults]\ncommand = "gz"\nmodel = "%s"\nheel = "0:60:30"\n' % WIGLEY
    case = '[[case]]\nname = "%s"\nmass = 2700\ncog = "50,0,4"\nplot = "%s"\n'
    jobs = write_jobs(sub, head + case % ("a", "a.png"))
    assert main(["-q", "batch", jobs, "-o", str(tmp_path / "r.jsonl"), "--workers", "1"]) == 0
    assert (sub / "a.png").is_file() and not (elsewhere / "a.png").exists()
    # The batch's -o is the current folder's; a case's plot of that name, the jobs file's.
    assert main(["-q", "batch", jobs, "-o", "a.png", "--workers", "1"]) == 0
    assert (elsewhere / "a.png").read_text().startswith('{"case": "a"')
    assert main(["batch", jobs, "--list", "-o", str(sub / "a.png")]) == 2
    assert ('case "a": --plot %s is also the batch\'s -o' % (sub / "a.png")
            in capsys.readouterr().err)
    two = write_jobs(sub, head + case % ("a", "x.png") + case % ("b", str(sub / "x.png")),
                     name="two.toml")
    assert main(["batch", two, "--list"]) == 2
    assert ('case "b": --plot %s is also the --plot of case "a"' % (sub / "x.png")
            in capsys.readouterr().err)


def test_a_compare_case_names_their_file(tmp_path, capsys):
    """compare's positional THEIRS is the case's ``theirs`` (a file or a list), read
    from the jobs file's folder and checked before any case runs."""
    model = os.path.join(ROOT, "samples", "barge.stl")
    assert main(["-q", "export", model, "--as", "maxsurf", "--drafts", "1:3:1", "-o",
                 str(tmp_path / "ours.txt")]) == 0
    case = '[[case]]\nname = "%s"\ncommand = "compare"\nmodel = "%s"\ntheirs = "%s"\n'
    jobs = write_jobs(tmp_path, case % ("c", model, "ours.txt"))
    out = tmp_path / "res.jsonl"
    assert main(["-q", "batch", jobs, "-o", str(out), "--workers", "1"]) == 0
    rec, = [json.loads(x) for x in out.read_text().splitlines()]
    assert rec["ok"] and rec["result"]["passed"] is True, rec
    bad = write_jobs(tmp_path, case % ("m", model, "nothere.txt"), name="bad.toml")
    assert main(["batch", bad, "--list"]) == 2
    assert 'case "m": theirs nothere.txt: no such file' in capsys.readouterr().err
    none = write_jobs(tmp_path, '[[case]]\nname = "n"\ncommand = "compare"\nmodel = "%s"\n'
                      % model, name="none.toml")
    assert main(["batch", none, "--list"]) == 2
    assert 'case "n": no theirs (the THEIRS of compare)' in capsys.readouterr().err


def test_a_table_as_an_option_value_is_refused_before_any_run(tmp_path, capsys):
    """``draft = {a = 1}`` has no command-line form: --list names the case and the key
    (it listed ``--draft={'a': 1}``, refused only when run)."""
    jobs = write_jobs(tmp_path, '[[case]]\nname = "t"\ncommand = "hydrostatics"\n'
                                'model = "%s"\ndraft = {a = 1}\n'
                                '[[case]]\nname = "n"\ncommand = "hydrostatics"\n'
                                'model = "%s"\ndraft = [[1, 2]]\n' % (WIGLEY, WIGLEY))
    out = tmp_path / "r.jsonl"
    for extra in (["--list"], ["-o", str(out)]):
        assert main(["batch", jobs] + extra) == 2
        err = capsys.readouterr().err
        assert err.startswith("trihydro: error: 2 problems in the cases"), err
        assert ('case "t": option \'draft\' = {"a": 1}: a table is no option value (give a '
                "number, a string, true or false, or a list of numbers or strings)") in err
        assert 'case "n": option \'draft\' = [[1, 2]]: a list in a list is no option' in err
    assert not out.exists()
