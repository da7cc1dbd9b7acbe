"""The booklet's damage chapter on the damage barge sample: every case's tables, figure
and verdicts, its numbers the damage solver's own, in the HTML, the PDF and the XLSX."""
import os
import subprocess

import numpy as np
import pytest

from conftest import ROOT
from trihydro.cli.main import main

MODEL = os.path.join(ROOT, "samples", "damage_barge.json")
LOADING = os.path.join(ROOT, "samples", "damage", "barge_loading.toml")
CASES = os.path.join(ROOT, "samples", "damage", "barge_cases.toml")
HEELS = tuple(float(h) for h in range(0, 61, 5))


@pytest.fixture(scope="module")
def booklet():
    import trihydro
    from trihydro.report.booklet import BookletOptions, build_booklet
    body = trihydro.load(MODEL)
    opt = BookletOptions(heels=HEELS, kn_masses=(5000.0,), lkg_displacements=(5000.0,),
                         lkg_tol=0.05, drafts=(3.0, 4.0, 5.0), damage_cases=CASES,
                         damage_criteria="marpol", damage_method="added-weight",
                         damage_stages=2, damage_heels=HEELS)
    return body, build_booklet(body, [LOADING], opt)


@pytest.fixture(scope="module")
def files(booklet, tmp_path_factory):
    from trihydro.report.render import write_booklet
    d = tmp_path_factory.mktemp("damage_booklet")
    out = {}
    for ext in ("html", "pdf", "xlsx"):
        out[ext] = str(d / ("booklet." + ext))
        write_booklet(booklet[1], out[ext])
    return out


def test_every_case_is_the_solvers_own(booklet):
    from trihydro import damage
    from trihydro.damage.cases import read_cases
    from trihydro.geometry.plane import Plane
    from trihydro.hydro.references import perpendiculars
    body, bk = booklet
    cf = read_cases(CASES)
    assert [d.name for d in bk.damage] == [c.name for c in cf.cases]
    ap, fp, _ = perpendiculars(body, say=False)
    for d, case in zip(bk.damage, cf.cases):
        ref = damage.solve(body, LOADING, case, criteria="marpol", method="added-weight",
                           stages=2, heels=HEELS, openings=cf.openings)
        eq, s = ref["equilibrium"], d.summary
        assert s["draft"] == eq["draft"] and s["gm"] == ref["gm"]
        assert s["draft_ap"] == eq["draft_ap"] and s["draft_fp"] == eq["draft_fp"]
        pl = Plane(eq["waterplane"]["point"], eq["waterplane"]["normal"])
        assert s["draft_ap"] == pl.draft_at(ap) and s["draft_fp"] == pl.draft_at(fp)
        assert s["verdict"] == {True: "pass", False: "FAIL"}[ref["passed"]]
        crit = [t for t in d.tables if t["id"].endswith("_criteria")][0]
        assert [r["id"] for r in crit["rows"]] == [c["id"] for c in ref["criteria"]]
        assert [r["actual"] for r in crit["rows"]] == [c["actual"] for c in ref["criteria"]]
        fl = [t for t in d.tables if t["id"].endswith("_flooded")][0]
        assert [r["space"] for r in fl["rows"]] == [f["name"] for f in ref["flooded"]]
        gz = [t for t in d.tables if t["id"].endswith("_gz")][0]
        by = {p["heel"]: p for p in ref["gz"]["points"]}
        te = ref["gz"]["theta_e"]
        assert gz["rows"][0]["heel"] == te and gz["rows"][0]["at"] == "θe"
        for r in gz["rows"]:
            p = by[r["heel"]]
            assert r["gz"] == p["gz"] and r["rm"] == p["rm"] and r["rm_aw"] == p["rm_aw"]
        assert [r["heel"] for r in gz["rows"][1:]] == [h for h in
                                                        (0, 5, 10, 15, 20, 25, 30, 40, 50, 60)
                                                        if h > te + 1e-9]
        st = [t for t in d.tables if t["id"].endswith("_stages")][0]
        assert len(st["rows"]) == 2 and st["rows"][1]["stage"] == "2 of 2"
        for row, sr in zip(st["rows"], ref["stages"]):       # judged (marpol: reported)
            assert row["verdict"] == {True: "pass", False: "FAIL"}[sr["passed"]]
            assert row["range"] == [c["actual"] for c in sr["criteria"]
                                    if c["id"] == "stage_range"][0]
        op = [t for t in d.tables if t["id"].endswith("_openings")][0]
        assert [r["opening"] for r in op["rows"]] == [o.name for o in cf.openings]
    summ = [s for s in bk.sections if s["id"] == "damage"][0]["tables"][0]
    assert [r["case"] for r in summ["rows"]] == [c.name for c in cf.cases]
    assert {r["verdict"] for r in summ["rows"]} == {"pass", "FAIL"}


def test_html_has_the_chapter(booklet, files):
    _, bk = booklet
    html = open(files["html"], encoding="utf-8").read()
    assert "10. Damage stability" in html and "Summary of the damage cases" in html
    assert html.count("<svg") == 3 + len(bk.conditions) + len(bk.damage)
    for d in bk.damage:
        assert ("case %s: damaged equilibrium" % d.name) in html
        for r in d.result["criteria"]:
            assert r["description"] in html
    assert "intermediate stages (added weight)" in html
    assert "UNDER WATER" in html        # the ER door, at the ER case's equilibrium
    # The earlier chapters are all still there.
    for head in ("Particulars", "Hydrostatic tables", "Loading conditions", "Limiting KG",
                 "Downflooding points"):
        assert head in html


def test_pdf_and_a_damage_page(booklet, files, tmp_path):
    from PIL import Image
    _, bk = booklet
    text = subprocess.run(["pdftotext", "-layout", files["pdf"], "-"], check=True,
                          stdout=subprocess.PIPE).stdout.decode("utf-8")
    assert "10. Damage stability" in text
    pages = [p for p in text.split("\f") if p.strip()]
    for i, d in enumerate(bk.damage, 1):
        assert "10.%d" % i in text and d.name in text
    first = [i for i, p in enumerate(pages, 1) if "10.1 " in p][0]
    subprocess.run(["pdftoppm", "-r", "40", "-png", "-f", str(first), "-l", str(first),
                    files["pdf"], str(tmp_path / "pg")], check=True)
    png = [p for p in os.listdir(str(tmp_path)) if p.startswith("pg")][0]
    im = np.asarray(Image.open(str(tmp_path / png)).convert("L"), dtype=float)
    assert (im < 128).mean() > 0.005
    assert all("trihydro 0.1.0" in p for p in pages)


def test_xlsx_has_the_damage_tables(booklet, files):
    import openpyxl
    _, bk = booklet
    wb = openpyxl.load_workbook(files["xlsx"])
    assert "damage_summary" in wb.sheetnames and "d1_gz" in wb.sheetnames
    assert len(wb.sheetnames) == 1 + len(bk.tables())
    ws = wb["damage_summary"]
    head = [c.value for c in ws[2]]
    for i, d in enumerate(bk.damage):
        row = [x.value for x in ws[3 + i]]
        assert row[head.index("case")] == d.name
        assert row[head.index("GM_T [m]")] == pytest.approx(d.result["gm"], rel=1e-15)
        assert row[head.index("T AP [m]")] == pytest.approx(
            d.result["equilibrium"]["draft_ap"], rel=1e-15)


def test_report_damage_cli(capsys, tmp_path):
    out = tmp_path / "b.html"
    rc = main(["-q", "report", MODEL, "--loading", LOADING, "--damage-cases", CASES,
               "--damage-criteria", "marpol", "--heel", "0:60:10", "--damage-heel", "0:60:10",
               "--kn-masses", "5000", "--lkg-displacements", "5000", "--lkg-tol", "0.1",
               "--drafts", "3,4,5", "-o", str(out)])
    err = capsys.readouterr().err
    assert rc == 0 and "damage case WB1P: pass" in err and "damage case ER: FAIL" in err
    assert "10. Damage stability" in out.read_text(encoding="utf-8")
    rc = main(["report", MODEL, "--loading", LOADING, "--damage-criteria", "marpol",
               "-o", str(out)])
    assert rc == 2 and "need --damage-cases" in capsys.readouterr().err
