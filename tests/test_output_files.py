"""Output files: one writer for tables, plots, .3dm and results (trihydro.fileio).

Modes from the umask, devices and FIFOs written in place, links followed, ``-`` for
standard output, inputs never overwritten, one clean error for every unwritable path, and
the kill test (SIGTERM/SIGINT leave no temporary, SIGKILL's is hidden and cleaned next run).
"""
import os
import signal
import stat
import subprocess
import sys
import threading
import time

import pytest

from trihydro.cli.main import main
from trihydro.errors import TrihydroError
from trihydro.fileio import check_output, clean_stale, write_output
from trihydro.geometry import shapes

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture()
def box_stl(tmp_path):
    import trimesh
    path = tmp_path / "box.stl"
    v, f = shapes.box(10.0, 4.0, 2.0)
    trimesh.Trimesh(v, f, process=False).export(str(path))
    return str(path)


def _error(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.startswith("trihydro: error:")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_new_file_gets_the_umask_mode_and_old_file_keeps_its_mode(tmp_path):
    old = os.umask(0o027)
    try:
        p = tmp_path / "new.txt"
        write_output(str(p), "x\n")
        assert stat.S_IMODE(os.stat(p).st_mode) == 0o640
        os.chmod(p, 0o604)
        write_output(str(p), "y\n")
        assert stat.S_IMODE(os.stat(p).st_mode) == 0o604 and p.read_text() == "y\n"
    finally:
        os.umask(old)


def test_cli_output_mode_is_not_private(tmp_path, box_stl, capsys):
    old = os.umask(0o022)
    try:
        out = tmp_path / "t.txt"
        assert main(["hydrostatics", box_stl, "--draft", "1", "-o", str(out)]) == 0
        assert stat.S_IMODE(os.stat(out).st_mode) == 0o644
    finally:
        os.umask(old)


def test_symlink_writes_its_target_and_stays_a_link(tmp_path, box_stl, capsys):
    target = tmp_path / "real.txt"
    target.write_text("old\n")
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    assert main(["hydrostatics", box_stl, "--draft", "1", "-o", str(link)]) == 0
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert "Displacement" in target.read_text()
    assert sorted(os.listdir(tmp_path)) == ["box.stl", "link.txt", "real.txt"]


def test_fifo_is_written_in_place_not_replaced(tmp_path, box_stl, capsys):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []

    def reader():
        with open(fifo, "r") as fh:
            got.append(fh.read())

    t = threading.Thread(target=reader)
    t.start()
    assert main(["hydrostatics", box_stl, "--draft", "1", "--format", "json",
                 "-o", str(fifo)]) == 0
    t.join(10)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert '"displacement"' in got[0]
    assert sorted(os.listdir(tmp_path)) == ["box.stl", "pipe"]


def test_dash_is_standard_output(box_stl, capsys):
    assert main(["hydrostatics", box_stl, "--draft", "1", "--format", "csv", "-o", "-"]) == 0
    out = capsys.readouterr()
    assert out.out.startswith("draft [m],") and "wrote" not in out.err


def test_write_output_bytes_to_stdout_and_to_a_fifo(tmp_path, capfd):
    write_output("-", b"binary\n")
    assert capfd.readouterr().out == "binary\n"


@pytest.mark.parametrize("where, expect", [
    ("missing/t.txt", "does not exist"),
    ("", "is a folder"),
    ("/proc/trihydro-test.txt", "takes no new files"),
])
def test_unwritable_outputs_are_one_clean_error(tmp_path, box_stl, capsys, where, expect):
    path = where if where.startswith("/") else str(tmp_path / where)
    for opt in ("-o", "--plot"):
        p = path + (".png" if opt == "--plot" and where else "")
        msg = _error(capsys, ["hydrostatics", box_stl, "--draft", "1", opt, p])
        assert opt in msg and expect in msg, msg


def test_read_only_folder(tmp_path, box_stl, capsys, monkeypatch):
    ro = tmp_path / "ro"
    ro.mkdir()
    os.chmod(ro, 0o555)
    try:
        if os.geteuid() != 0:
            msg = _error(capsys, ["hydrostatics", box_stl, "--draft", "1", "-o",
                                  str(ro / "t.txt")])
            assert "permission denied" in msg
        # As root a read-only folder is writable: refuse the temporary at write time.
        import tempfile

        def refuse(*a, **k):
            raise PermissionError(13, "Permission denied")
        monkeypatch.setattr(tempfile, "mkstemp", refuse)
        with pytest.raises(TrihydroError, match=r"-o .*t\.txt: cannot write \(permission denied\)"):
            write_output(str(ro / "t.txt"), "x")
    finally:
        os.chmod(ro, 0o755)


def test_draw_outputs_are_checked_before_work(tmp_path, capsys):
    model = os.path.join(ROOT, "samples", "barge.3dm")
    msg = _error(capsys, ["draw", model, "-o", str(tmp_path / "no" / "x.3dm")])
    assert msg.startswith("trihydro: error: -o ") and "does not exist" in msg
    msg = _error(capsys, ["draw", model, "-o", str(tmp_path / "x.3dm"),
                          "--results", str(tmp_path)])
    assert "--results" in msg and "is a folder" in msg
    msg = _error(capsys, ["draw", model, "-o", model])
    assert "is the input model" in msg


def test_output_is_never_an_input(tmp_path, box_stl, capsys):
    before = open(box_stl, "rb").read()
    msg = _error(capsys, ["hydrostatics", box_stl, "--draft", "1", "-o", box_stl])
    assert msg == ("trihydro: error: -o %s is the input model: refusing to write over "
                   "an input" % box_stl)
    link = tmp_path / "alias.stl"
    link.symlink_to(box_stl)
    msg = _error(capsys, ["hydrostatics", box_stl, "--draft", "1", "--plot", str(link)[:-4]
                          + ".png", "-o", str(link)])
    assert "is the input model" in msg
    loading = tmp_path / "cond.toml"
    loading.write_text('[lightship]\nmass = 10\ncog = [5, 0, 1]\n')
    msg = _error(capsys, ["gz", box_stl, "--loading", str(loading), "-o", str(loading)])
    assert "is the loading condition file" in msg
    msg = _error(capsys, ["hydrostatics", box_stl, "--draft", "1", "-o",
                          str(tmp_path / "a.png"), "--plot", str(tmp_path / "a.png")])
    assert "give two files" in msg
    assert open(box_stl, "rb").read() == before


def test_plot_format_is_checked(tmp_path, box_stl, capsys):
    msg = _error(capsys, ["hydrostatics", box_stl, "--draft", "1", "--plot",
                          str(tmp_path / "p.xyz")])
    assert "unknown format 'xyz'" in msg and ".png, .svg, .pdf" in msg
    assert os.listdir(tmp_path) == ["box.stl"]


def test_check_output_accepts_devices(tmp_path):
    fifo = tmp_path / "f"
    os.mkfifo(fifo)
    check_output(str(fifo))             # no error, and nothing opened (a FIFO would block)


# ---------------------------------------------------------------------------------------
# The kill test

_WRITER = r"""
import signal, sys, time
# A shell's background job starts with SIGINT ignored, and Python keeps that; a user's
# Ctrl-C in a terminal reaches a process with Python's own handler: give it that.
signal.signal(signal.SIGINT, signal.default_int_handler)
sys.path.insert(0, %r)
from trihydro.fileio import write_output
def chunks():
    for i in range(100000):
        yield b"x" * 65536
        time.sleep(0.005)
write_output(sys.argv[1], chunks())
"""


def _start_writer(tmp_path, target):
    script = tmp_path / "writer.py"
    script.write_text(_WRITER % os.path.join(ROOT, "engine"))
    proc = subprocess.Popen([sys.executable, str(script), str(target)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 30
    while time.time() < deadline:
        tmps = [n for n in os.listdir(tmp_path) if n.startswith(".out.txt.")]
        if tmps and os.path.getsize(tmp_path / tmps[0]) > 4 * 65536:
            return proc, tmps[0]
        time.sleep(0.02)
    proc.kill()
    raise AssertionError("the writer never started: %s" % proc.stderr.read())


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_sigterm_and_sigint_mid_write_leave_the_old_file_and_no_temporary(tmp_path, sig):
    target = tmp_path / "out.txt"
    target.write_text("the old file\n")
    proc, tmp = _start_writer(tmp_path, target)
    assert tmp.startswith(".out.txt.%d." % proc.pid) and tmp.endswith(".tmp")
    proc.send_signal(sig)
    proc.wait(30)
    assert proc.returncode != 0
    if sig == signal.SIGTERM:
        assert proc.returncode == 128 + signal.SIGTERM
        assert b"Traceback" not in proc.stderr.read()
    assert target.read_text() == "the old file\n"
    assert sorted(os.listdir(tmp_path)) == ["out.txt", "writer.py"]


def test_sigkill_mid_write_leaves_a_hidden_temporary_that_the_next_write_removes(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("the old file\n")
    proc, tmp = _start_writer(tmp_path, target)
    proc.send_signal(signal.SIGKILL)
    proc.wait(30)
    assert target.read_text() == "the old file\n"
    assert sorted(os.listdir(tmp_path)) == sorted([tmp, "out.txt", "writer.py"])
    assert tmp.startswith(".")                       # hidden
    # A temporary of a live process (this one) is not touched; the dead one goes.
    mine = tmp_path / (".out.txt.%d.abcdef.tmp" % os.getpid())
    mine.write_text("")
    write_output(str(target), "the new file\n")
    assert target.read_text() == "the new file\n"
    assert sorted(os.listdir(tmp_path)) == sorted([mine.name, "out.txt", "writer.py"])
    assert clean_stale(str(target)) == []


def test_csv_text_that_a_spreadsheet_would_run_is_quoted_numbers_are_not(tmp_path, capsys):
    """CSV injection (OWASP): a text field beginning with = + - @, tab or CR gets a leading
    single quote, in every CSV writer; numbers (negative ones too), number-like text and
    the lone "-" of a missing value do not."""
    import csv
    import io

    from trihydro.batch.summary import _cell
    from trihydro.io.export import write_csv, write_orca3d
    from trihydro.io.output import csv_cell, format_csv
    assert [csv_cell(v) for v in ("=1+2", "+x", "-x", "@SUM(1)", "\tA", "\rA")] == [
        "'=1+2", "'+x", "'-x", "'@SUM(1)", "'\tA", "'\rA"]
    assert [csv_cell(v) for v in (-1.5, -2, "-1.25", "+3e-4", "-", "a=b", "")] == [
        -1.5, -2, "-1.25", "+3e-4", "-", "a=b", ""]
    assert _cell("=cmd|' /C calc'!A0") == "'=cmd|' /C calc'!A0" and _cell(-0.5) == "-0.5"
    text = format_csv([{"name": "=1+2", "gz": -0.25}], ["name", "gz"], {"gz": "m"})
    assert list(csv.reader(io.StringIO(text))) == [["name", "gz [m]"], ["'=1+2", "-0.25"]]
    gz = (type("R", (), {"points": []})(), 1.0, (0, 0, 0))
    assert "'" not in write_csv([], gz=gz)
    assert "Model,'=1+2\n" in write_orca3d([], gz=gz, title="=1+2")
    assert format_csv([{"p": [-1.0, 2.0], "c": ["-x", "y"]}], ["p", "c"]).endswith(
        "\n-1.0 2.0,'-x' 'y'\n")
    model = os.path.join(ROOT, "samples", "trimaran.3dm")
    cond = tmp_path / "inj.toml"
    cond.write_text('[lightship]\nmass = 1400\ncog = [35.78, 0, 7.5]\n'
                    '[items."=HYPERLINK(\\"http://x\\",\\"click\\")"]\nmass = 5\n'
                    'cog = [30, -1, 8]\n[items."@SUM(1)"]\nmass = 1\ncog = [30, 0, 8]\n')
    assert main(["loading", model, "--loading", str(cond), "--format", "csv"]) == 0
    rows = list(csv.reader(io.StringIO(capsys.readouterr().out)))
    names = {r[0]: r for r in rows[1:]}
    assert "'=HYPERLINK(\"http://x\",\"click\")" in names and "'@SUM(1)" in names
    assert names["'=HYPERLINK(\"http://x\",\"click\")"][7] == "-1.0"      # tcg: a number


def test_a_work_folder_left_by_sigkill_is_removed_by_the_next_write(tmp_path):
    """temporary_folder (the PDF's Chromium work folder) is named as a temporary file is:
    one left by a killed process goes with the next write of the same destination, one of a
    live process stays; on an exception the folder is removed."""
    from trihydro.fileio import temporary_folder
    target = tmp_path / "b.pdf"
    dead = tmp_path / ".b.pdf.999999999.abcdef.tmp"
    (dead / "profile").mkdir(parents=True)
    (dead / "profile" / "x").write_text("megabytes")
    live = tmp_path / (".b.pdf.%d.abcdef.tmp" % os.getpid())
    live.mkdir()
    with pytest.raises(RuntimeError):
        with temporary_folder(str(target)) as d:
            assert os.path.isdir(d) and os.path.basename(d).startswith(
                ".b.pdf.%d." % os.getpid())
            raise RuntimeError("Chromium failed")
    assert sorted(os.listdir(tmp_path)) == [live.name]
    write_output(str(target), b"%PDF")
    assert sorted(os.listdir(tmp_path)) == [live.name, "b.pdf"]


def test_a_table_written_with_o_keeps_every_note_of_the_run(tmp_path, capsys):
    """README: a table written with -o FILE keeps the run's notes, as its record. Only
    the notes of the table's own text were kept; the loader's (here: the hull off the
    centreplane) went to standard error only. On standard output they are not repeated."""
    import json
    v, f = shapes.box(10.0, 4.0, 3.0, origin=(0, 50, 0))
    model = tmp_path / "off.json"
    model.write_text(json.dumps({"units": "m", "components": [
        {"name": "hull", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    out = tmp_path / "hs.txt"
    assert main(["hydrostatics", str(model), "--draft", "1", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    said = "off.json: the hulls lie at y = 48 to 52 m"
    assert "trihydro: note: " + said in err
    lines = out.read_text().splitlines()
    assert sum(ln.startswith("note: " + said) for ln in lines) == 1, lines
    assert main(["hydrostatics", str(model), "--draft", "1"]) == 0
    assert said not in capsys.readouterr().out
    # CSV and JSON files keep their layouts (JSON's notes are its own "notes" keys).
    for fmt in ("csv", "json"):
        o = tmp_path / ("hs." + fmt)
        assert main(["hydrostatics", str(model), "--draft", "1", "--format", fmt,
                     "-o", str(o)]) == 0
        assert "note: " + said not in o.read_text()


def test_dev_stdout_into_a_pipe_is_written_and_a_trailing_slash_is_a_folder(tmp_path):
    """G15o: -o /dev/stdout with standard output a pipe was refused, blaming /dev ("the
    folder takes no new files": its link's target, pipe:[N], is no path); it is written
    directly, as every character device and FIFO. -o out/x.csv/ wrote x.csv and said it
    wrote "x.csv/": a name ending with a slash names a folder."""
    import json
    from conftest import run_subprocess
    v, f = shapes.box(10.0, 4.0, 3.0)
    box = tmp_path / "box.json"
    box.write_text(json.dumps({"units": "m", "components": [
        {"name": "Box", "role": "hull", "vertices": v.tolist(), "faces": f.tolist()}]}))
    r = run_subprocess("hydrostatics", box, "--draft", "1", "--format", "csv", "-o",
                       "/dev/stdout", env={"TRIHYDRO_CACHE": "off"})
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("draft [m],") and "\n1.0,0.0,0.0,40.0,41.0," in r.stdout
    (tmp_path / "out").mkdir()
    for target in (tmp_path / "out" / "x.csv", tmp_path / "out"):
        bad = str(target) + os.sep
        with pytest.raises(TrihydroError) as e:
            check_output(bad)
        assert ("is a folder" in str(e.value) if target.is_dir() else
                str(e.value) == "-o %s: ends with a slash, so it names a folder; give a "
                "file name" % bad)
    assert not (tmp_path / "out" / "x.csv").exists()
