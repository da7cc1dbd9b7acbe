"""The command line's cache of loaded models (trihydro.io.modelcache): a hit gives the same
output byte for byte, everything a load depends on is in the key, and a cache that is
corrupt, foreign, off or full is passed over or trimmed."""
import os
import shutil

import numpy as np
import pytest

from conftest import ROOT, run_cli, run_subprocess
from trihydro.io import loaders, modelcache
from trihydro.io.meshfiles import STL_RECORD

SEMISUB = os.path.join(ROOT, "samples", "semisub.stl")     # its load logs a note
GZ = ["gz", "--mass", "20000", "--cog", "0,0,14", "--heel", "0:30:10", "--fixed-trim"]


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """The cache on, in a folder of this test, storing every load however quick; and a
    count of the loads that really ran."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("TRIHYDRO_CACHE", "on")
    monkeypatch.setenv("TRIHYDRO_CACHE_DIR", str(folder))
    monkeypatch.setattr(modelcache, "MIN_SECONDS", 0.0)
    calls = []
    real = loaders.load

    def counted(*a, **kw):
        calls.append(a[0])
        return real(*a, **kw)
    monkeypatch.setattr(loaders, "load", counted)
    yield folder, calls
    modelcache.flush()


def entries(folder):
    modelcache.flush()
    return sorted(p for p in os.listdir(folder) if p.endswith(".pickle")) \
        if os.path.isdir(folder) else []


def model_copy(tmp_path, name="semisub.stl"):
    p = tmp_path / name
    shutil.copy(SEMISUB, p)
    return str(p)


def test_a_hit_gives_the_same_output_byte_for_byte(cache, tmp_path):
    folder, calls = cache
    model = model_copy(tmp_path)
    fresh = run_cli(GZ[0], model, "--no-cache", *GZ[1:])
    assert fresh.returncode == 0 and "touch over" in fresh.stderr
    assert entries(folder) == [] and len(calls) == 1
    first = run_cli(GZ[0], model, *GZ[1:])             # loads and stores
    assert len(calls) == 2 and len(entries(folder)) == 1
    hit = run_cli(GZ[0], model, *GZ[1:])               # from the cache
    assert len(calls) == 2
    for r in (first, hit):
        assert (r.returncode, r.stdout, r.stderr) == (0, fresh.stdout, fresh.stderr)
    quiet = run_cli("-q", GZ[0], model, *GZ[1:])       # the replayed notes obey -q
    assert len(calls) == 2 and quiet.stderr == ""
    assert quiet.stdout == run_cli("-q", GZ[0], model, "--no-cache", *GZ[1:]).stdout
    assert len(calls) == 3
    # Another command on the same model and options shares the entry.
    h = run_cli("hydrostatics", model, "--drafts", "10:20:5")
    assert h.returncode == 0 and len(calls) == 3
    assert h.stdout == run_cli("hydrostatics", model, "--no-cache",
                               "--drafts", "10:20:5").stdout


def test_everything_a_load_depends_on_is_in_the_key(cache, tmp_path, monkeypatch):
    folder, calls = cache
    model = model_copy(tmp_path)
    assert run_cli("hydrostatics", model, "--drafts", "10").returncode == 0
    assert len(entries(folder)) == 1
    # Other options, another path to the same bytes, other bytes, another engine.
    assert run_cli("hydrostatics", model, "--drafts", "10", "--units", "m").returncode == 0
    assert len(entries(folder)) == 2
    other = model_copy(tmp_path, "other.stl")
    assert run_cli("hydrostatics", other, "--drafts", "10").returncode == 0
    assert len(entries(folder)) == 3
    records = np.fromfile(other, STL_RECORD, offset=84)     # the same size, raised 0.5 m
    records["vertices"][:, :, 2] += np.float32(0.5)
    with open(other, "r+b") as fh:
        fh.seek(84)
        fh.write(records.tobytes())
    before = run_cli("hydrostatics", other, "--no-cache", "--drafts", "10")
    after = run_cli("hydrostatics", other, "--drafts", "10")
    assert after.stdout == before.stdout and len(entries(folder)) == 4
    n = len(calls)
    monkeypatch.setattr(modelcache, "engine_fingerprint", lambda: "another engine")
    assert run_cli("hydrostatics", model, "--drafts", "10").returncode == 0
    assert len(calls) == n + 1 and len(entries(folder)) == 5


def test_the_engine_fingerprint_follows_its_sources(tmp_path, monkeypatch):
    a = modelcache.engine_fingerprint()
    assert a == modelcache.engine_fingerprint()
    src = os.path.join(ROOT, "engine", "trihydro", "units.py")
    st = os.stat(src)
    try:
        os.utime(src, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000_000))
        assert modelcache.engine_fingerprint() != a
    finally:
        os.utime(src, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert modelcache.engine_fingerprint() == a


def test_errors_are_not_stored(cache, tmp_path):
    folder, calls = cache
    bad = tmp_path / "nan.stl"
    bad.write_text("solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
                   "   vertex 1 0 nan\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid x\n")
    for _ in range(2):
        r = run_cli("hydrostatics", str(bad), "--drafts", "1")
        assert r.returncode == 2 and "NaN" in r.stderr
    assert len(calls) == 2 and entries(folder) == []


def test_a_corrupt_entry_is_loaded_again_and_replaced(cache, tmp_path):
    folder, calls = cache
    model = model_copy(tmp_path)
    good = run_cli("hydrostatics", model, "--drafts", "10")
    (name,) = entries(folder)
    for junk in (b"", b"not a pickle", b"\x80\x05N."):         # empty, garbage, None
        with open(folder / name, "wb") as fh:
            fh.write(junk)
        r = run_cli("hydrostatics", model, "--drafts", "10")
        assert (r.stdout, r.stderr) == (good.stdout, good.stderr)
        assert entries(folder) == [name]
    assert len(calls) == 4
    assert run_cli("hydrostatics", model, "--drafts", "10").stdout == good.stdout
    assert len(calls) == 4


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
def test_a_folder_others_may_write_to_is_not_trusted(cache, tmp_path, monkeypatch):
    folder, calls = cache
    monkeypatch.setattr(modelcache, "_UNTRUSTED", set())
    model = model_copy(tmp_path)
    run_cli("hydrostatics", model, "--drafts", "10")
    assert os.stat(folder).st_mode & 0o777 == 0o700 & ~_umask()
    os.chmod(folder, 0o777)
    try:
        said = "cache of loaded models in %s is not used: others may write to it (mode 777)" \
            % folder
        for k in range(2):
            r = run_cli("hydrostatics", model, "--drafts", "10")
            assert r.returncode == 0
            assert (said in r.stderr) == (k == 0)       # once per process
        assert len(calls) == 3          # neither read nor written
        assert len(entries(folder)) == 1
    finally:
        os.chmod(folder, 0o700)


def _umask():
    m = os.umask(0o022)
    os.umask(m)
    return m


def test_off_by_environment_or_option(cache, tmp_path, monkeypatch):
    folder, calls = cache
    model = model_copy(tmp_path)
    assert run_cli("hydrostatics", model, "--no-cache", "--drafts", "10").returncode == 0
    for off in ("off", "0", "no", "False"):
        monkeypatch.setenv("TRIHYDRO_CACHE", off)
        assert run_cli("hydrostatics", model, "--drafts", "10").returncode == 0
    assert len(calls) == 5 and not os.path.exists(folder)


def test_the_cache_folder():
    env = {"TRIHYDRO_CACHE_DIR": "/x/y"}
    assert modelcache.cache_dir(env) == "/x/y"
    if os.name == "posix":
        assert modelcache.cache_dir({"XDG_CACHE_HOME": "/c"}) == "/c/trihydro"
        assert modelcache.cache_dir({}) == os.path.join(os.path.expanduser("~"), ".cache",
                                                        "trihydro")
    assert modelcache.enabled({}) and modelcache.enabled({"TRIHYDRO_CACHE": "on"})
    assert not modelcache.enabled({"TRIHYDRO_CACHE": " OFF "})


def test_prune_keeps_the_most_recently_used(tmp_path):
    folder = tmp_path
    for k in range(5):
        p = folder / ("%d.pickle" % k)
        p.write_bytes(b"x" * 100)
        os.utime(p, (1000.0 + k, 1000.0 + k))
    (folder / "3.pickle").touch()           # used just now
    stale = folder / ".abc.tmp"
    stale.write_bytes(b"x")
    os.utime(stale, (1000.0, 1000.0))
    fresh = folder / ".def.tmp"             # another process still writing
    fresh.write_bytes(b"x")
    modelcache.prune(str(folder), max_bytes=250)
    assert sorted(os.listdir(folder)) == [".def.tmp", "3.pickle", "4.pickle"]


def test_two_processes_share_the_cache(tmp_path):
    """The real thing: a first command stores (its writer thread finishes before the
    process ends), a second one reads (and marks the entry used); the same output."""
    model = model_copy(tmp_path)
    folder = tmp_path / "c"
    env = {"TRIHYDRO_CACHE": "on", "TRIHYDRO_CACHE_DIR": str(folder),
           "TRIHYDRO_CACHE_MIN_SECONDS": "0"}
    args = ["hydrostatics", model, "--drafts", "10"]
    first = run_subprocess(*args, env=env)
    assert first.returncode == 0 and "touch over" in first.stderr, first.stderr
    (name,) = os.listdir(folder)
    assert name.endswith(".pickle")
    os.utime(folder / name, (1000.0, 1000.0))
    second = run_subprocess(*args, env=env)
    assert (second.stdout, second.stderr) == (first.stdout, first.stderr)
    assert os.listdir(folder) == [name] and os.stat(folder / name).st_mtime > 1000.0


def test_the_digest_reads_regular_files_only(tmp_path):
    model = model_copy(tmp_path)
    with open(model, "rb") as fh:
        data = fh.read()
    import hashlib
    assert modelcache.file_digest(model) == (len(data), hashlib.sha1(data).hexdigest())
    assert modelcache.file_digest(str(tmp_path / "missing.stl")) is None
    assert modelcache.file_digest(str(tmp_path)) is None            # a folder
    if hasattr(os, "mkfifo"):
        fifo = tmp_path / "pipe.stl"
        os.mkfifo(fifo)
        assert modelcache.file_digest(str(fifo)) is None     # neither opened nor read


def test_the_batch_runner_does_not_fill_the_cache(cache, monkeypatch):
    """A batch loads each model once itself; its shipped copies and generated variants
    would only fill the cache."""
    folder, calls = cache
    monkeypatch.setenv("TRIHYDRO_CACHE_MIN_SECONDS", "0")      # its pool's processes too
    from trihydro.batch import Case, run
    cases = [Case("c%d" % i, "hydrostatics", {"model": SEMISUB, "drafts": "10"})
             for i in range(2)]
    assert all(r["ok"] for r in run(cases, workers=2))
    assert not os.path.exists(folder)


def test_the_readers_versions_are_the_installed_ones():
    from importlib.metadata import version
    assert modelcache._reader_version(".3dm") == ("rhino3dm", version("rhino3dm"))
    for ext in (".obj", ".ply", ".off"):
        assert modelcache._reader_version(ext) == ("trimesh", version("trimesh"))
    assert modelcache._reader_version(".stl") is None       # numpy's own reader


def test_a_body_too_big_for_an_entry_is_not_stored(cache, tmp_path, monkeypatch):
    folder, calls = cache
    model = model_copy(tmp_path)
    body = loaders.load(model)
    size = modelcache.array_bytes(body)
    import pickle
    assert 0.9 < size / len(pickle.dumps(body, protocol=pickle.HIGHEST_PROTOCOL)) <= 1.0
    monkeypatch.setattr(modelcache, "MAX_ENTRY_BYTES", size - 1)
    assert run_cli("hydrostatics", model, "--drafts", "10").returncode == 0
    assert entries(folder) == []
    monkeypatch.setattr(modelcache, "MAX_ENTRY_BYTES", size)
    assert run_cli("hydrostatics", model, "--drafts", "10").returncode == 0
    assert len(entries(folder)) == 1


def test_a_load_quicker_than_the_threshold_is_not_stored(cache, tmp_path, monkeypatch):
    folder, calls = cache
    monkeypatch.setattr(modelcache, "MIN_SECONDS", 1e9)
    model = model_copy(tmp_path)
    assert run_cli("hydrostatics", model, "--drafts", "10").returncode == 0
    assert entries(folder) == []
    monkeypatch.setenv("TRIHYDRO_CACHE_MIN_SECONDS", "0")      # the variable wins
    assert run_cli("hydrostatics", model, "--drafts", "10").returncode == 0
    assert len(entries(folder)) == 1
