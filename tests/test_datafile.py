"""The one reader of TOML/JSON input files (trihydro.datafile): what it returns, and every
failure as one line naming the file (and, for syntax errors, the line and column)."""
import os

import pytest

from trihydro.cli.main import main
from trihydro.datafile import (SYNTAX_JSON_AT_LINE, SYNTAX_TOML_AFTER, read_data,
                               read_table)
from trihydro.errors import TrihydroError


def write(tmp_path, name, text, mode="w"):
    p = tmp_path / name
    if mode == "wb":
        p.write_bytes(text)
    else:
        p.write_text(text, encoding="utf-8")
    return p


def error(path, *args):
    with pytest.raises(TrihydroError) as e:
        read_data(path, *args)
    msg = str(e.value)
    assert "\n" not in msg
    return msg


def test_reads_toml_and_json_alike(tmp_path):
    t = write(tmp_path, "a.toml", '[meta]\nname = "x"\n[[case]]\nmass = 2.5\n')
    j = write(tmp_path, "a.JSON", '{"meta": {"name": "x"}, "case": [{"mass": 2.5}]}')
    dt, dj = read_data(t), read_data(j)
    assert dt.data == dj.data == {"meta": {"name": "x"}, "case": [{"mass": 2.5}]}
    assert (dt.name, dt.fmt, dj.name, dj.fmt) == ("a.toml", "toml", "a.JSON", "json")
    assert dt.text == t.read_text()
    assert read_table(str(j)) == dj.data
    data, name, text, fmt = read_data(os.fspath(t))     # a plain tuple too
    assert (name, fmt) == ("a.toml", "toml")


def test_missing_and_unreadable(tmp_path):
    gone = tmp_path / "gone.toml"
    assert error(gone) == "%s: no such file" % gone
    d = tmp_path / "dir.json"
    d.mkdir()
    assert error(d).startswith("dir.json: cannot read the file (")


def test_not_utf8(tmp_path):
    p = write(tmp_path, "latin.toml", b'name = "Sch\xf6n"\n', "wb")
    assert error(p) == "latin.toml: not UTF-8 text (invalid start byte)"


def test_a_byte_order_mark_is_not_text(tmp_path):
    """Windows editors (Notepad) start UTF-8 files with a BOM: TOML and JSON alike read
    as without it, and the lines are counted the same."""
    t = write(tmp_path, "bom.toml", b'\xef\xbb\xbf[meta]\nname = "x"\n', "wb")
    j = write(tmp_path, "bom.json", b'\xef\xbb\xbf{"meta": {"name": "x"}}', "wb")
    assert read_data(t).data == read_data(j).data == {"meta": {"name": "x"}}
    bad = write(tmp_path, "bad.toml", b'\xef\xbb\xbf[meta]\nname = \n', "wb")
    assert "line 2" in error(bad)


def test_unknown_extension(tmp_path):
    assert error(write(tmp_path, "a.yaml", "x: 1"), "jobs file") == (
        "a.yaml: unknown jobs file type '.yaml' (use .toml or .json)")
    assert error(write(tmp_path, "noext", "x = 1")) == (
        "noext: unknown file type '(no extension)' (use .toml or .json)")


def test_toml_syntax_error_line_and_column(tmp_path):
    # Line 3, column 5: the second "=" ("y = = 2").
    p = write(tmp_path, "bad.toml", "[a]\nx = 1\ny = = 2\n")
    assert error(p) == "bad.toml, line 3: TOML syntax error at column 5: Invalid value"


def test_json_syntax_error_line_and_column(tmp_path):
    # Line 2, column 12: the second comma ('  {"id": 1,,}').
    p = write(tmp_path, "bad.json", '{"a": [\n  {"id": 1,,}\n]}')
    assert error(p) == ("bad.json, line 2: JSON syntax error at column 12: Expecting "
                        "property name enclosed in double quotes")


def test_the_older_wordings(tmp_path):
    t = write(tmp_path, "bad.toml", "[a]\nx = 1\ny = = 2\n")
    assert error(t, "file", {"syntax_toml": SYNTAX_TOML_AFTER}) == (
        "bad.toml: TOML syntax error: Invalid value (at line 3, column 5)")
    j = write(tmp_path, "bad.json", '{"a": [\n  {"id": 1,,}\n]}')
    assert error(j, "file", {"syntax_json": SYNTAX_JSON_AT_LINE}) == (
        "bad.json: JSON syntax error at line 2, column 12: Expecting property name "
        "enclosed in double quotes")
    gone = tmp_path / "gone.json"
    assert error(gone, "file", {"missing": "{name}: cannot read the file ({reason})"}) == (
        "gone.json: cannot read the file (No such file or directory)")


@pytest.mark.parametrize("name,text", [
    ("deep.json", '{"a": ' + "[" * 100000 + "]" * 100000 + "}"),
    ("deep.toml", "a = " + "[" * 100000 + "]" * 100000 + "\n"),
])
def test_nested_too_deeply(tmp_path, name, text):
    kind = name.split(".")[1].upper()
    assert error(write(tmp_path, name, text)) == "%s: %s nested too deeply" % (name, kind)


@pytest.mark.parametrize("text,top", [("[1, 2]", "an array"), ("3.5", "a number"),
                                      ('"x"', "a string"), ("null", "null")])
def test_top_level_not_a_table(tmp_path, text, top):
    assert error(write(tmp_path, "list.json", text)) == (
        "list.json: the top level must be a table (a JSON object), not %s" % top)


def test_the_cli_prints_one_line(tmp_path, capsys):
    jobs = write(tmp_path, "jobs.toml", '[[case]]\nname = "a"\ncommand = = 1\n')
    assert main(["batch", str(jobs), "-o", str(tmp_path / "out.jsonl")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == ("trihydro: error: jobs.toml, line 3: TOML syntax error at column 11: "
                   "Invalid value")


def test_tolerance_and_mapping_files_too(tmp_path):
    from trihydro.io.compare import load_tolerances
    from trihydro.io.theirs.generic import read_mapping
    tol = write(tmp_path, "tol.toml", "[tolerance.draft]\nrelative = = 0.01\n")
    with pytest.raises(TrihydroError) as e:
        load_tolerances(str(tol))
    assert str(e.value) == "tol.toml, line 2: TOML syntax error at column 12: Invalid value"
    # A JSON mapping whose top is an array is one error line (no AttributeError).
    m = write(tmp_path, "map.json", '[["Tiefgang", "draft"]]')
    with pytest.raises(TrihydroError) as e:
        read_mapping(str(m))
    assert str(e.value) == ("map.json: the top level must be a table (a JSON object), "
                            "not an array")


@pytest.mark.parametrize("name,text", [
    ("big.json", '{"lightship": {"mass": 1%s, "cog": [1, 0, 1]}}' % ("0" * 5000)),
    ("big.toml", "[lightship]\nmass = 1%s\ncog = [1, 0, 1]\n" % ("0" * 5000)),
])
def test_an_integer_beyond_pythons_4300_digits_is_one_line(tmp_path, capsys, name, text):
    # Python refuses to convert more than 4300 digits (a ValueError, not a syntax error).
    from trihydro.geometry import shapes
    from trihydro import Body, Component
    import json
    model = tmp_path / "box.json"
    model.write_text(json.dumps(Body([Component("h", "hull", *shapes.box(10, 4, 3))])
                                .to_payload()))
    p = write(tmp_path, name, text)
    assert main(["loading", str(model), "--loading", str(p), "--no-cache"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("trihydro: error: big.")
    assert ("must be finite" in err), err
    # The model payload too: a face index of 5001 digits.
    pay = json.loads(model.read_text())
    text = json.dumps(pay).replace("[0, ", "[1%s, " % ("0" * 5000), 1)
    model.write_text(text)
    assert main(["hydrostatics", str(model), "--draft", "1", "--no-cache"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("trihydro: error: box.json: components[0]")
