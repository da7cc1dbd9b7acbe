"""The stability booklet of the trimaran's two sample conditions, checked as a person
would: the HTML against its contents, rendered by headless Chromium (a screenshot), the
PDF's pages (pdftoppm) and text (pdftotext), and the XLSX's numbers against the engine."""
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

from conftest import ROOT
from trihydro.cli.main import main

MODEL = os.path.join(ROOT, "samples", "trimaran.3dm")
CONDITIONS = [os.path.join(ROOT, "samples", "loading", n)
              for n in ("trimaran_ballast.toml", "trimaran_departure.toml")]
WEATHER = os.path.join(ROOT, "samples", "loading", "trimaran_weather.toml")


@pytest.fixture(scope="module")
def booklet():
    import trihydro
    from trihydro.report.booklet import BookletOptions, build_booklet
    body = trihydro.load(MODEL)
    opt = BookletOptions(heels=tuple(float(h) for h in range(0, 91, 3)), weather=WEATHER,
                         downflooding=(("vent", (20.0, 4.0, 9.0)),
                                       ("hatch", (50.0, -8.0, 8.0))),
                         kn_masses=(1400.0, 1700.0), lkg_displacements=(1500.0,),
                         lkg_tol=0.02, drafts=(3.0, 3.3, 3.6, 3.9))
    bars = []
    bk = build_booklet(body, CONDITIONS, opt, progress=lambda total: bars.append(
        _Bar(total)) or bars[-1])
    bk.test_bars = bars
    return body, bk


class _Bar:
    """A tqdm-like bar that counts."""

    def __init__(self, total):
        self.total, self.n, self.closed = total, 0, False

    def update(self, n=1):
        self.n += n

    def close(self):
        self.closed = True


def test_the_progress_bar_counts_every_step_once(booklet):
    # Two conditions, one limiting-KG displacement, hydrostatics, KN, tanks, figures.
    bar, = booklet[1].test_bars
    assert bar.total == bar.n == 2 + 1 + 4 and bar.closed


def test_each_openings_angle_is_the_curves_own(booklet):
    # The downflooding table's angle of each opening is solved on the condition's curve,
    # as θf is, not interpolated between its heels 3 deg apart (which differed from the
    # θf of the criteria on the same page).
    for c in booklet[1].conditions:
        tf = c.gz.summary["theta_f"]
        assert c.gz.summary["theta_f_point"] == "hatch" and 0.0 < tf < 90.0
        assert c.flood_angles["hatch"] == tf and c.flood_angles["vent"] is None


@pytest.fixture(scope="module")
def files(booklet, tmp_path_factory):
    from trihydro.report.render import write_booklet
    d = tmp_path_factory.mktemp("booklet")
    out = {}
    for ext in ("html", "pdf", "xlsx"):
        out[ext] = str(d / ("booklet." + ext))
        write_booklet(booklet[1], out[ext])
    return out


def _chromium():
    for n in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(n):
            return shutil.which(n)
    raise AssertionError("Chromium is needed by the booklet tests (make test installs it)")


def test_html_holds_every_condition_and_criterion(booklet, files):
    _, bk = booklet
    html = open(files["html"], encoding="utf-8").read()
    assert "<script" not in html and "src=\"http" not in html and "<link" not in html
    assert html.count("<svg") == 3 + len(bk.conditions)    # hydrostatics, KN, LKG, GZ each
    assert "trihydro 0.1.0" in html and "units: m, m²" in html
    assert "-0.0000" not in html and "−0.0000" not in html    # the TCG of -1e-17 m: 0.0000
    for c in bk.conditions:
        assert c.name in html
        for r in c.results:
            assert r.id in html and r.description.replace("'", "&#39;") in html
        assert "%.4f" % c.summary["gm"] in html
    for head in ("Particulars", "Calculation method", "Hydrostatic tables", "KN cross curves",
                 "Tank capacity and sounding tables", "Summary of the loading conditions",
                 "Limiting KG", "Downflooding points"):
        assert head in html
    # GZ at the ten standard heels for each condition.
    for c in bk.conditions:
        gz = [t for t in c.tables if t["id"].endswith("_gz")][0]
        assert [r["heel"] for r in gz["rows"]] == [0, 5, 10, 15, 20, 25, 30, 40, 50, 60]


def test_html_renders_in_chromium(files, tmp_path):
    from PIL import Image
    shot = tmp_path / "page.png"
    subprocess.run([_chromium(), "--headless", "--no-sandbox", "--disable-gpu",
                    "--disable-background-networking", "--hide-scrollbars",
                    "--user-data-dir=" + str(tmp_path / "profile"),
                    "--window-size=1280,1600", "--screenshot=" + str(shot),
                    "file://" + files["html"]], check=True, timeout=120,
                   stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    im = np.asarray(Image.open(str(shot)).convert("L"), dtype=float)
    assert im.shape == (1600, 1280)
    # Not blank: text and tables make dark pixels across the page.
    dark = im < 128
    assert dark.mean() > 0.01 and dark[:400].any() and dark[1200:].any()


def test_pdf_pages_and_text(booklet, files, tmp_path):
    _, bk = booklet
    text = subprocess.run(["pdftotext", "-layout", files["pdf"], "-"], check=True,
                          stdout=subprocess.PIPE).stdout.decode("utf-8")
    for c in bk.conditions:
        assert c.name in text
        for r in c.results:
            assert r.id in text
    pages = text.count("\f")
    assert 5 <= pages < 40
    # Every page carries the program, its version, the date and the units.
    body_pages = [p for p in text.split("\f") if p.strip()]
    assert all("trihydro 0.1.0" in p and "m·rad" in p for p in body_pages)
    subprocess.run(["pdftoppm", "-r", "40", "-png", "-f", "1", "-l", "2", files["pdf"],
                    str(tmp_path / "pg")], check=True)
    pngs = sorted(p for p in os.listdir(str(tmp_path)) if p.startswith("pg"))
    assert len(pngs) == 2


def test_xlsx_numbers_match_the_engine(booklet, files):
    import openpyxl
    from trihydro.hydro.kernel import upright_table
    body, bk = booklet
    wb = openpyxl.load_workbook(files["xlsx"])
    assert "summary" in wb.sheetnames and "hydrostatics" in wb.sheetnames
    ws = wb["summary"]
    head = [c.value for c in ws[2]]
    assert head[1] == "Δ [t]" and head[0] == "condition"
    for i, c in enumerate(bk.conditions):
        row = [x.value for x in ws[3 + i]]
        assert row[0] == c.name
        # openpyxl writes 16 significant digits.
        assert isinstance(row[1], float)
        assert row[1] == pytest.approx(c.equilibrium.displacement, rel=1e-15)
        assert row[head.index("GM_T = KM_T − KG_v [m]")] == pytest.approx(
            c.gz.summary["gm_upright"], rel=1e-15)
        assert row[head.index("GM0 (GZ slope) [m]")] == pytest.approx(
            c.gz.summary["gm0"], rel=1e-15)
    ws = wb["hydrostatics"]
    rows = list(ws.iter_rows(min_row=3, values_only=True))
    hs = upright_table(body, [r[0] for r in rows])
    for r, h in zip(rows, hs):
        assert r[1] == pytest.approx(h.displacement, rel=1e-15)
        assert r[3] == pytest.approx(h.lcb, rel=1e-15) and r[9] == pytest.approx(h.kmt, rel=1e-15)
    # One sheet per table, each with units in its header row.
    assert len(wb.sheetnames) == 1 + len(bk.tables())
    assert "KM_T [m]" in [c.value for c in wb["hydrostatics"][2]]


def test_report_cli_errors(capsys):
    assert main(["report", MODEL, "--loading", CONDITIONS[0], "-o", "booklet.docx"]) == 2
    assert "html, .pdf or .xlsx" in capsys.readouterr().err


def test_booklet_numbers_never_show_a_negative_zero():
    from trihydro.report.render import fmt_number
    assert fmt_number(-2.7e-16) == "0.0000" and fmt_number(-0.00004) == "0.0000"
    assert fmt_number(-0.0001) == "-0.0001" and fmt_number(-150.004) == "-150.00"
    assert fmt_number(None) == "–" and fmt_number(1e5) == "100000.0"


def test_an_xlsx_booklet_draws_no_figures(tmp_path, capsys):
    """An XLSX booklet has no figures, so none are drawn (nor matplotlib imported for
    them); a booklet built so cannot be written as HTML or PDF, and says why."""
    import types

    import openpyxl
    from trihydro import TrihydroError
    from trihydro.report import figures
    from trihydro.report.render import needs_figures, write_booklet
    assert needs_figures("b.html") and needs_figures("b.PDF") and not needs_figures("b.XLSX")
    drawn = []
    orig = figures.svg
    figures.svg = lambda fig: drawn.append(fig) or orig(fig)
    try:
        out = tmp_path / "c.xlsx"
        assert main(["report", MODEL, "--loading", CONDITIONS[0], "--heel", "0:90:10",
                     "--lkg-displacements", "1500", "-o", str(out)]) == 0
        assert not drawn
        assert "summary" in openpyxl.load_workbook(str(out)).sheetnames
    finally:
        figures.svg = orig
    capsys.readouterr()
    for ext in ("html", "pdf"):
        with pytest.raises(TrihydroError, match="built without its figures"):
            write_booklet(types.SimpleNamespace(figures=None), str(tmp_path / ("b." + ext)))
    assert not list(tmp_path.glob("b.*"))


def test_report_refuses_kg_per_m3_and_writing_over_an_input(tmp_path, capsys):
    cond = tmp_path / "cond.html"
    cond.write_text(open(CONDITIONS[0]).read())
    before = cond.read_text()
    assert main(["report", MODEL, "--loading", CONDITIONS[1], "--loading", str(cond),
                 "-o", str(cond)]) == 2
    assert ("-o %s is the loading condition file: refusing to write over an input" % cond
            in capsys.readouterr().err)
    assert cond.read_text() == before
    assert main(["report", MODEL, "--loading", CONDITIONS[0], "--rho", "1025",
                 "-o", str(tmp_path / "b.html")]) == 2
    assert "not kg/m³ (give --rho 1.025)" in capsys.readouterr().err
    assert main(["report", MODEL, "--loading", CONDITIONS[0], "--lkg-tol", "1e-300",
                 "-o", str(tmp_path / "b.html")]) == 2
    err = capsys.readouterr().err
    assert "--lkg-tol 1e-300: below 1e-06 m, finer than any KG means" in err


def test_report_checks_each_loading_item_cog(tmp_path, capsys):
    """An item's CoG in mm, with a plausible total, names the item's line (F29)."""
    it = tmp_path / "item.toml"
    it.write_text("[lightship]\nmass = 1400\ncog = [36, 0, 5]\n\n[items.crane]\nmass = 1\n"
                  "cog = [36000, 0, 12000]\n")
    assert main(["report", MODEL, "--loading", str(it), "-o", str(tmp_path / "b.html")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("trihydro: error: item.toml, line 7: [items.crane] the centre of "
                          "gravity (36000, 0, 12000) m lies "), err
    assert "is it in mm? (in metres it would be (36, 0, 12))" in err


def test_report_checks_each_condition_and_honours_heel(tmp_path, capsys):
    """A condition's CoG in mm and a 1 t light ship are errors that name the condition;
    --heel is the range the criteria are judged on (a curve to 10 deg is refused, as by
    limiting-kg)."""
    out = str(tmp_path / "b.xlsx")
    mm = tmp_path / "mm.toml"
    mm.write_text("[lightship]\nmass = 1400\ncog = [36000, 0, 5000]\n")
    assert main(["report", MODEL, "--loading", str(mm), "-o", out]) == 2
    err = capsys.readouterr().err
    assert err.startswith("trihydro: error: mm.toml: the centre of gravity of the condition "
                          "(36000, 0, 5000) m lies ")
    assert "is it in mm? (in metres it would be (36, 0, 5))" in err
    one = tmp_path / "one.toml"
    one.write_text("[lightship]\nmass = 1\ncog = [36, 0, 5]\n")
    assert main(["report", MODEL, "--loading", CONDITIONS[0], "--loading", str(one),
                 "-o", out]) == 2
    err = capsys.readouterr().err
    assert err.startswith('trihydro: error: one.toml: condition "one": its mass 1 t is ')
    assert "too small to float meaningfully" in err and "draft" not in err
    assert main(["report", MODEL, "--loading", CONDITIONS[0], "--heel", "0:10:1",
                 "-o", out]) == 2
    assert ('the GZ curve stops at 10° (--heel): criterion "area_0_30" of is2008.toml '
            "needs 30°" in capsys.readouterr().err)
    assert not os.path.exists(out)


def test_default_table_masses_of_a_small_craft_are_not_rounded_to_zero():
    from trihydro.report.booklet import _round_mass
    assert _round_mass(4.2371) == 4.24 and _round_mass(0.8123) == 0.812
    assert _round_mass(1512.3) == 1510.0 and _round_mass(123.4) == 120.0


def _one_condition_booklet(weather, loading):
    import trihydro
    from trihydro.report.booklet import BookletOptions, build_booklet
    opt = BookletOptions(heels=tuple(float(h) for h in range(0, 91, 5)), weather=weather,
                         kn_masses=(1400.0,), lkg_displacements=(1500.0,), lkg_tol=0.05,
                         drafts=(3.0, 3.3), figures=False)
    return build_booklet(trihydro.load(MODEL), [loading], opt).conditions[0]


def test_booklet_of_one_condition_gives_the_weather_numbers_of_criteria():
    """The weather file's [ship] displacement and kg apply in the booklet as in `criteria`
    (one code path): the same φ0, areas, inputs and override notes."""
    import json
    from conftest import run_cli as run
    example = os.path.join(ROOT, "engine", "trihydro", "data", "weather_example.toml")
    c = _one_condition_booklet(example, CONDITIONS[1])
    r = run("criteria", MODEL, "--loading", CONDITIONS[1], "--weather", example,
            "--heel", "0:90:5", "--format", "json")
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    mine = c.results.weather.as_dict()
    for k in ("lw1", "lw2", "phi0", "phi1", "phi2", "area_a", "area_b", "k", "r", "s", "T"):
        assert mine[k] == got["weather"][k], k
    assert mine["inputs"]["displacement"] == {"value": 1400.0,
                                              "source": "file weather_example.toml"}
    assert mine["inputs"]["kg"]["value"] == 7.5
    assert mine["notes"] == got["weather"]["notes"]
    assert any("[ship] displacement = 1400 overrides 1689.71 from the condition" in n
               for n in c.notes)
    by = {x["id"]: x["actual"] for x in got["results"]}
    assert {x.id: x.actual for x in c.results} == by


def test_booklet_of_several_conditions_refuses_one_condition_s_weather_values(tmp_path):
    """Δ, KG, d ... of one condition cannot be every condition's: an error naming the file
    and the keys; the ship's own values (wind, bilge) are taken."""
    from conftest import run_cli as run
    w = tmp_path / "w.toml"
    w.write_text('[wind]\narea = 900.0\nlever = 6.0\n[ship]\nbilge = "keels"\n'
                 'bilge_keel_area = 20.0\ndisplacement = 1400.0\nkg = 7.5\n')
    out = tmp_path / "b.xlsx"
    r = run("report", MODEL, "--loading", CONDITIONS[0], "--loading", CONDITIONS[1],
            "--weather", w, "-o", out)
    assert r.returncode == 2
    assert r.stderr == ("trihydro: error: w.toml: [ship] displacement, kg describe one "
                        "loading condition, and this booklet has 2: remove them (each "
                        "condition's own are taken from its hydrostatics), or make a "
                        "booklet of that one condition\n")
    assert not out.exists()


def test_booklet_tables_print_the_fluids_the_equilibrium_used(booklet):
    """fsm_trim = "equilibrium": the item, free-surface and equilibrium tables and the
    summary print the LCG, ΣFSM and KG_v the equilibrium was computed with (those of
    `criteria --format json`'s load), not the fluids level."""
    import json
    from conftest import run_cli as run
    r = run("criteria", MODEL, "--loading", CONDITIONS[1], "--heel", "0:90:5",
            "--format", "json")
    assert r.returncode == 0, r.stderr
    load = json.loads(r.stdout)["load"]
    assert load["fsm_trim"] == "equilibrium" and load["trim"] > 0.1
    c = booklet[1].conditions[1]
    tabs = {t["id"]: t for t in c.tables}
    total, = [x for x in tabs["c2_items"]["rows"] if x["item"] == "total"]
    assert total["lcg"] == load["lcg"] and total["fsm"] == load["fsm"]
    tank, = [x for x in tabs["c2_fs"]["rows"] if x["tank"] == "Ballast tank"]
    assert tank["fsm"] == load["fsm"]
    assert tabs["c2_fs"]["title"].endswith(
        "fluids at the equilibrium's trim %.4f deg)" % load["trim"])
    assert "KG_v = KG + GG_v = %.4f m" % load["kg_v"] in tabs["c2_fs"]["note"]
    eq = {x["quantity"]: x["value"] for x in tabs["c2_eq"]["rows"]}
    assert eq["LCG / TCG / KG (fluids solid)"] == "%.4f / %.4f / %.4f" % (
        load["lcg"], load["tcg"], load["kg"])
    assert eq["free-surface correction GG_v"] == load["ggv"]
    assert (c.summary["lcg"], c.summary["kg_v"]) == (load["lcg"], load["kg_v"])


INJECT = ('[meta]\nname = "=1+2"\n[lightship]\nmass = 4000\ncog = [40, 0, 4]\n'
          '[items."=HYPERLINK(\\"http://x\\",\\"click\\")"]\nmass = 5\ncog = [30, 0, 6]\n'
          '[items."@SUM(1)"]\nmass = 1\ncog = [30, 0, 6]\n')
#: A quick model for the tests of the booklet's form (a payload, 80 x 16 x 8 m barge).
BARGE = os.path.join(ROOT, "samples", "damage_barge.json")


def test_xlsx_text_beginning_with_an_equals_sign_is_text_not_a_formula(tmp_path, capsys):
    """A condition named "=1+2" and items "=HYPERLINK(...)", "@SUM(1)" stay their literal
    text in the workbook (openpyxl alone would write them as live formulas), and no cell
    of any sheet is a formula; numbers stay numbers."""
    import openpyxl
    cond = tmp_path / "inj.toml"
    cond.write_text(INJECT)
    out = tmp_path / "inj.xlsx"
    assert main(["report", BARGE, "--loading", str(cond), "--heel", "0:90:10",
                 "--lkg-displacements", "4500", "-o", str(out)]) == 0
    capsys.readouterr()
    wb = openpyxl.load_workbook(str(out))
    texts, numbers = [], 0
    for ws in wb:
        for row in ws.iter_rows():
            for c in row:
                assert c.data_type != "f", (ws.title, c.coordinate, c.value)
                if isinstance(c.value, str):
                    texts.append(c.value)
                    assert c.data_type == "s"
                elif isinstance(c.value, (int, float)):
                    numbers += 1
    assert "=1+2" in texts and '=HYPERLINK("http://x","click")' in texts
    assert "@SUM(1)" in texts and "=1+2: righting levers (free trim)" in texts
    assert numbers > 100
    items = next(ws for ws in wb if ws.title.endswith("_items"))
    assert items["A4"].value == '=HYPERLINK("http://x","click")' and items["A4"].quotePrefix


def _listed_booklet_and_criteria(tmp_path, capsys, name, tcg):
    """(XLSX path, stderr, criteria JSON) of the trimaran's light ship with its G at TCG
    ``tcg`` (> 0 lists it to port): its booklet (heels 0:90:5, limiting KG at 1500 t)
    and `trihydro criteria` at the same heels."""
    import json
    cond = tmp_path / ("%s.toml" % name)
    cond.write_text('[meta]\nname = "%s"\n[lightship]\nmass = 1400\n'
                    'cog = [35.78, %r, 7.5]\n' % (name, tcg))
    out = tmp_path / ("%s.xlsx" % name)
    assert main(["report", MODEL, "--loading", str(cond), "--heel", "0:90:5",
                 "--lkg-displacements", "1500", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert main(["criteria", MODEL, "--loading", str(cond), "--heel", "0:90:5", "--format",
                 "json"]) == 0
    return out, err, json.loads(capsys.readouterr().out)


def test_a_listed_condition_s_gms_are_each_named_and_agree_with_criteria(tmp_path, capsys):
    """A condition listing 10.9 deg: the booklet prints GM_T upright = KM_T − KG_v (the
    criteria JSON's gm_upright) and GM0, the GZ slope at the list that the criteria judge
    (its gm0), each under its own name; not the equilibrium's GM along the heeled normal
    (4.2042 m, which was printed as "GM_T corrected" beside a criteria GM0 of 3.9116 m)."""
    import openpyxl
    out, err, data = _listed_booklet_and_criteria(tmp_path, capsys, "listed", -0.8)
    summ = data["summary"]
    crit = {x["id"]: x for x in data["results"]}
    assert summ["list_angle"] == pytest.approx(10.9425, abs=1e-4)
    assert "GM_T upright %.4f m, GM0 %.4f m)" % (summ["gm_upright"], summ["gm0"]) in err
    wb = openpyxl.load_workbook(str(out))
    eq = {row[0]: row[1] for row in wb["c1_eq"].iter_rows(min_row=3, values_only=True)}
    km, kgv = eq["KM_T upright (0° heel, this Δ)"], eq["KG_v = KG + GG_v"]
    gm, gm0 = (eq["GM_T upright, corrected = KM_T − KG_v"],
               eq["GM0 = slope of GZ at the equilibrium heel (criteria)"])
    assert kgv == 7.5 and abs(km - kgv - gm) < 1e-8
    assert gm == pytest.approx(summ["gm_upright"], rel=1e-15)
    assert gm0 == pytest.approx(summ["gm0"], rel=1e-15) == crit["gm0"]["actual"]
    assert round(gm, 4) == 6.7138 and round(gm0, 4) == 3.9116
    ws = wb["summary"]
    head, row = [c.value for c in ws[2]], [c.value for c in ws[3]]
    assert row[head.index("GM_T = KM_T − KG_v [m]")] == gm
    assert row[head.index("GM0 (GZ slope) [m]")] == gm0
    assert row[head.index("KM_T upright [m]")] == km
    assert 4.2042 not in [round(v, 4) for v in eq.values() if isinstance(v, float)]


def test_a_condition_listing_to_port_is_read_to_port_as_criteria_reads_it(tmp_path, capsys):
    """The booklet computes a port-listed condition's curve on the side of the list, as
    `trihydro criteria` does (to_list_side): its criteria equal the command's, and its GZ
    table gives heel, GZ and KN to port as magnitudes (righting > 0), as the figure does."""
    import openpyxl
    out, err, data = _listed_booklet_and_criteria(tmp_path, capsys, "port", 0.8)
    assert "the curve is computed on the side of the list" in err
    assert data["summary"]["list_side"] == "port"
    want = {x["id"]: x["actual"] for x in data["results"]}
    wb = openpyxl.load_workbook(str(out))
    got = {row[0]: row[3] for row in wb["c1_criteria"].iter_rows(min_row=3, values_only=True)}
    for k, v in want.items():
        assert got[k] == (None if v is None else pytest.approx(v, rel=1e-12)), k
    assert got["gz_30"] == pytest.approx(1.3888, abs=1e-4)
    assert "heeled to port" in wb["c1_gz"]["A1"].value
    rows = {row[0]: row for row in wb["c1_gz"].iter_rows(min_row=3, values_only=True)}
    curve = dict(zip(data["curve"]["heel"], data["curve"]["gz"]))
    assert rows[30][1] == pytest.approx(got["gz_30"], rel=1e-12) and rows[0][1] < 0
    assert rows[30][1] == pytest.approx(-curve[-30.0], rel=1e-12)     # body axes: < 0


def test_one_condition_booklet_s_limiting_kg_leaves_out_that_condition_s_values():
    """A booklet of one condition judges it with the weather file's [ship] draught, L_wl,
    B, Δ and KG (as `criteria`), but its limiting-KG chapter, judged at every trial
    displacement, does not apply them there (`limiting-kg` refuses them): it leaves them
    out, with a note naming the file and the keys."""
    import trihydro
    from trihydro.report.booklet import BookletOptions, build_booklet
    from trihydro.stability.criteria.files import read_file
    from trihydro.stability.limiting_kg import LimitingKGOptions, limiting_kg_point
    example = os.path.join(ROOT, "engine", "trihydro", "data", "weather_example.toml")
    body = trihydro.load(MODEL)
    heels = tuple(float(h) for h in range(0, 91, 5))
    opt = BookletOptions(heels=heels, weather=example, kn_masses=(1400.0,),
                         lkg_displacements=(1500.0,), lkg_tol=0.05, drafts=(3.0, 3.3),
                         figures=False)
    bk = build_booklet(body, [CONDITIONS[1]], opt)
    assert ("limiting KG: weather_example.toml: [ship] length_wl, breadth, draft, "
            "displacement, kg describe the loading condition: the limiting-KG chapter "
            "leaves them out (each trial displacement's own are taken from its "
            "hydrostatics)") in bk.notes
    ship = read_file(example)
    for k in ("length_wl", "breadth", "draft", "displacement", "kg"):
        del ship["ship"][k]
    lkg = [t for t in bk.tables() if t["id"] == "limiting_kg"][0]["rows"][0]
    hs = sorted(set(heels) | {0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0})
    ref = limiting_kg_point(body, 1500.0, 0.0, None, LimitingKGOptions(
        heels=tuple(hs), weather=ship, tol=0.05, x_ref=bk.conditions[0].equilibrium.x_ref))
    assert lkg["kg"] == ref.kg and lkg["governing"] == ref.governing


@pytest.mark.parametrize("sig", ["SIGTERM", "SIGINT"])
def test_a_signal_while_chromium_prints_leaves_no_work_folder(tmp_path, sig):
    """SIGTERM or SIGINT during the PDF stage: the old PDF stays, the hidden work folder
    (Chromium's profile, megabytes) is removed, Chromium is ended, and no traceback (a
    stand-in Chromium that never finishes holds the stage open)."""
    import signal
    import sys
    import time
    fake = tmp_path / "bin" / "chromium"
    fake.parent.mkdir()
    fake.write_text("#!/bin/sh\necho $$ > %s\nexec sleep 600\n" % (tmp_path / "child.pid"))
    fake.chmod(0o755)
    out = tmp_path / "out"
    out.mkdir()
    pdf = out / "b.pdf"
    pdf.write_text("the old PDF\n")
    env = dict(os.environ, PATH="%s:%s" % (fake.parent, os.environ.get("PATH", "")),
               PYTHONPATH=os.path.join(ROOT, "engine"), TRIHYDRO_CACHE="off")
    script = ("import signal, sys\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n"
              "from trihydro.cli.main import main\nsys.exit(main(sys.argv[1:]))\n")
    barge = os.path.join(ROOT, "samples", "damage_barge.json")     # a payload: quick
    ld = os.path.join(ROOT, "samples", "damage", "barge_loading.toml")
    proc = subprocess.Popen([sys.executable, "-c", script, "report", barge, "--loading", ld,
                             "--heel", "0:90:10", "--lkg-displacements", "5000", "-o",
                             str(pdf)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    try:
        deadline = time.time() + 120
        while not (tmp_path / "child.pid").exists() and time.time() < deadline:
            time.sleep(0.05)
        work = [n for n in os.listdir(str(out)) if n != "b.pdf"]
        child = int((tmp_path / "child.pid").read_text())
        proc.send_signal(getattr(signal, sig))
        proc.wait(30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    ended = _ended(child)
    assert len(work) == 1 and work[0].startswith(".b.pdf.%d." % proc.pid), work
    err = proc.stderr.read().decode()
    assert proc.returncode != 0 and "Traceback" not in err.split("KeyboardInterrupt")[0]
    if sig == "SIGTERM":
        assert proc.returncode == 128 + signal.SIGTERM and "Traceback" not in err
    assert os.listdir(str(out)) == ["b.pdf"] and pdf.read_text() == "the old PDF\n"
    assert ended, "the Chromium stand-in outlived the report"


def _ended(pid):
    """Whether process ``pid`` ends within 5 s (else it is killed: no leftover)."""
    import signal
    import time
    for _ in range(100):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    os.kill(pid, signal.SIGKILL)
    return False


def test_the_same_loading_file_twice_is_an_error_naming_it(tmp_path):
    """Two identical conditions in one booklet are a mistake: an error naming the file
    (through a link too), before any work."""
    from conftest import run_cli as run
    link = tmp_path / "again.toml"
    link.symlink_to(CONDITIONS[0])
    out = tmp_path / "b.xlsx"
    for second in (CONDITIONS[0], str(link)):
        r = run("report", MODEL, "--loading", CONDITIONS[0], "--loading", CONDITIONS[1],
                "--loading", second, "-o", out)
        assert r.returncode == 2 and r.stderr == (
            "trihydro: error: report: --loading %s is given twice (as %s and %s): give each "
            "loading condition once\n" % (second, CONDITIONS[0], second))
    assert not out.exists()


def _box_booklet(tmp_path, tcg, figures=False, heels=range(0, 61, 5)):
    """A booklet of one condition of a 40 × 10 × 6 m box at 1230 t (T = 3 m, KG 3.2 m,
    GM 1.078 m): G at TCG ``tcg`` (> 0 lists it to port). Small and quick."""
    import trihydro  # noqa: F401  (the engine on the path)
    from conftest import make_body
    from trihydro.geometry.shapes import box
    from trihydro.report.booklet import BookletOptions, build_booklet
    p = tmp_path / ("box%+g.toml" % tcg)
    p.write_text('[meta]\nname = "A"\n[lightship]\nmass = 1230\ncog = [20.0, %r, 3.2]\n'
                 % float(tcg))
    opt = BookletOptions(heels=tuple(float(h) for h in heels), kn_masses=(1230.0,),
                         lkg_displacements=(1230.0,), lkg_tol=0.05, drafts=(3.0,),
                         figures=figures)
    return build_booklet(make_body(box(40.0, 10.0, 6.0)), [str(p)], opt)


def _gz_table(bk):
    return next(t for t in bk.conditions[0].tables if t["id"].endswith("_gz"))


def test_a_port_listed_condition_s_area_column_is_under_its_printed_gz(tmp_path):
    """The GZ table of a condition listing to port prints heel, GZ and KN to port as
    magnitudes; its "area from 0°" was the negative of the area under that GZ column
    (+0.0241 m·rad to 30° printed -0.0241). It is the printed column's area, as `gz`
    prints it, and the mirrored condition, listing to starboard, gives the same table."""
    from trihydro.report.booklet import STANDARD_HEELS
    port, stbd = (_box_booklet(tmp_path, t, heels=STANDARD_HEELS) for t in (0.3, -0.3))
    assert port.conditions[0].gz.side < 0 < stbd.conditions[0].gz.side
    tp, ts = _gz_table(port), _gz_table(stbd)
    assert "heeled to port" in tp["title"]
    h = np.array([r["heel"] for r in tp["rows"]])
    gz = np.array([r["gz"] for r in tp["rows"]])
    area = np.array([r["dynamic"] for r in tp["rows"]])
    assert list(h) == [0, 5, 10, 15, 20, 25, 30, 40, 50, 60]
    trap = np.concatenate(([0.0], np.cumsum(0.5 * (gz[1:] + gz[:-1]) * np.diff(h))))
    # The curve has one heel more than the column, the list angle: its trapezoids differ
    # from the column's by a little; on the curve's own points they are exact.
    assert area == pytest.approx(np.radians(trap), abs=2e-4)
    hc, gc = port.conditions[0].gz.side_curve()
    exact = np.concatenate(([0.0], np.cumsum(0.5 * (gc[1:] + gc[:-1]) * np.diff(hc))))
    assert area == pytest.approx(np.radians(np.interp(h, hc, exact)), abs=1e-12)
    assert gz[0] < 0 < area[-1] and area[1] < 0         # the list's negative lobe first
    assert round(area[6], 4) == 0.0241
    assert [r["heel"] for r in ts["rows"]] == list(h)
    for a, b in zip(tp["rows"], ts["rows"]):
        for k in ("gz", "kn", "trim", "draft", "dynamic"):
            assert a[k] == pytest.approx(b[k], rel=1e-12, abs=1e-12), (a["heel"], k)


def test_a_listed_condition_s_gz_figure_draws_gm_and_the_areas_from_the_list(
        tmp_path, monkeypatch):
    """The booklet's GZ figure drew GM's tangent from 0° and shaded "area 0–30°" from 0°
    (the negative lobe of the list in it); the criteria read both from the list angle φe,
    as `gz --plot` draws them: the figure now uses that drawing."""
    from trihydro.report import figures
    bk = _box_booklet(tmp_path, 0.3, heels=range(0, 61, 1))
    c = bk.conditions[0]
    phe = abs(c.gz.summary["list_angle"])
    crit = {r.id: r for r in c.results}
    assert crit["area_0_30"].details["from_deg"] == phe > 14.0
    drawn = []
    monkeypatch.setattr(figures, "svg", lambda fig: drawn.append(fig) or "<svg/>")
    assert figures.gz_svgs([c]) == ["<svg/>"]
    ax = drawn[0].axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    tangent, = [ln for ln in ax.get_lines() if ln.get_label().startswith("GM = ")]
    assert tangent.get_xdata()[0] == phe and abs(tangent.get_ydata()[0]) < 1e-9
    assert tangent.get_label() == "GM = %.3f m at the list %.2f°" % (c.gz.summary["gm0"], phe)
    want = "area %.4g-30° = %.4f m·rad" % (phe, crit["area_0_30"].actual)
    assert want in labels, labels
    green, = [col for col in ax.collections if col.get_label() == want]
    xs = green.get_paths()[0].vertices[:, 0]
    assert xs.min() == pytest.approx(phe, abs=1e-12) and xs.max() == pytest.approx(30.0)
    import matplotlib.pyplot as plt
    plt.close(drawn[0])


def test_the_xlsx_booklet_writes_round_off_as_zero_as_every_output_does(tmp_path):
    """The XLSX kept round-off such as a trim of -3e-17° (a KN of 3.4e-20 m) in full,
    where the HTML, the tables and the JSON print 0 (values below 1e-12 of the body's
    size, angles below 1e-12°): it is snapped the same way, and no -0.0 is written."""
    import openpyxl
    from trihydro.report.render import write_booklet
    bk = _box_booklet(tmp_path, 0.3)
    raw = {r["heel"]: r for r in _gz_table(bk)["rows"]}
    assert 0.0 < abs(raw[10.0]["trim"]) < 1e-12          # the round-off is there
    assert math.copysign(1.0, raw[0.0]["kn"]) < 0 == raw[0.0]["kn"]     # and a -0.0
    out = tmp_path / "box.xlsx"
    write_booklet(bk, str(out))
    wb = openpyxl.load_workbook(str(out))
    head = [c.value for c in wb["c1_gz"][2]]
    rows = {r[0]: r for r in wb["c1_gz"].iter_rows(min_row=3, values_only=True)}
    assert rows[10][head.index("trim [deg]")] == 0.0
    assert math.copysign(1.0, rows[0][head.index("KN [m]")]) > 0
    assert rows[60][head.index("GZ [m]")] == raw[60.0]["gz"]        # data in full
    tiny = [(ws.title, c.coordinate, c.value) for ws in wb for row in ws.iter_rows()
            for c in row if isinstance(c.value, float)
            and (0.0 < abs(c.value) < 1e-12 or math.copysign(1.0, c.value) < 0 == c.value)]
    assert tiny == []


def test_an_open_boat_s_booklet_ends_its_curves_at_the_rim(tmp_path):
    # An open 40 x 10 x 6 m box (no deck) at T = 3 m: its rim goes under at
    # atan((6 - 3)/5) = 31 deg upright-wall-sided; the booklet's KN table stopped it
    # with an open-edge error at 35 deg. Its GZ curve ends at the rim, its KN cells
    # beyond are empty, its criteria judged (those past the rim fail).
    import math as m
    from conftest import make_body
    from trihydro.geometry.shapes import box
    from trihydro.report.booklet import BookletOptions, build_booklet
    v, f = box(40.0, 10.0, 6.0)
    f = f[~np.all(v[f][:, :, 2] == 6.0, axis=1)]
    p = tmp_path / "open.toml"
    p.write_text('[meta]\nname = "A"\n[lightship]\nmass = 1230\ncog = [20.0, 0.0, 3.2]\n')
    opt = BookletOptions(heels=tuple(float(h) for h in range(0, 61, 5)), kn_masses=(1230.0,),
                         lkg_displacements=(1230.0,), lkg_tol=0.05, drafts=(3.0,),
                         figures=False)
    bk = build_booklet(make_body((v, f), name="open"), [str(p)], opt)
    c = bk.conditions[0]
    rim = m.degrees(m.atan(3.0 / 5.0))
    assert abs(c.gz.summary["theta_f"] - rim) <= 1e-9
    assert c.gz.summary["theta_f_point"] == 'open edges of "open"'
    kn = next(t for t in bk.tables() if t["id"] == "kn")["rows"][0]
    assert kn["kn_30"] is not None and kn["kn_40"] is None and kn["kn_90"] is None
    crit = {r["id"]: r["verdict"] for r in
            next(t for t in c.tables if t["id"].endswith("_criteria"))["rows"]}
    assert crit["area_0_30"] == "pass"
    assert all(crit[k] in ("pass", "FAIL") for k in ("area_0_40", "area_30_40", "gz_30",
                                                    "angle_gz_max", "gm0")), crit


def test_the_default_hydrostatic_table_runs_on_a_round_step():
    # The booklet's default drafts were 13 equal parts of the conditions' range (2.12,
    # 2.33, ... m); a table is drawn up on a round step (findingsI F9).
    from trihydro.report.booklet import _round_range
    for lo, hi in ((1.98, 4.12), (0.05, 0.3), (0.8, 7.0), (10.3, 14.9)):
        d = _round_range(lo, hi, 13)
        step = d[1] - d[0]
        mant = step / 10.0 ** np.floor(np.log10(step))
        assert any(abs(mant - m) < 1e-9 for m in (1.0, 2.0, 2.5, 5.0)), (lo, hi, step)
        assert np.allclose(np.diff(d), step) and lo - 1e-9 <= d[0] and d[-1] <= hi + 1e-9
        assert d[0] - step < lo and d[-1] + step > hi and 7 <= len(d) <= 13


def test_the_intact_chapter_gives_trim_by_the_stern_as_the_damage_chapter_does(booklet,
                                                                              files):
    # The intact chapter printed T_FP - T_AP (> 0 by the bow), the damage chapter and the
    # command line trim by the stern (findingsI F7).
    for c in booklet[1].conditions:
        eq = next(t for t in c.tables if t["id"].endswith("_eq"))
        rows = {r["quantity"].split(" (")[0]: r["value"] for r in eq["rows"]}
        assert rows["trim by the stern T_AP − T_FP"] == pytest.approx(
            rows["draft at AP"] - rows["draft at FP"], abs=1e-12)
        assert c.summary["trim_by_stern_m"] == rows["trim by the stern T_AP − T_FP"]
    html = open(files["html"], encoding="utf-8").read()
    assert html.count("trim by the stern ") >= len(booklet[1].conditions)
    assert "by the bow)" not in html
