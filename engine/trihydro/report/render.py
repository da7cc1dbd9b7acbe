"""The booklet as HTML (jinja2), PDF (Chromium's print-to-PDF of that HTML) and XLSX
(openpyxl)."""
from __future__ import annotations

import math
import os
import shutil
import subprocess

from ..errors import TrihydroError, require

TEMPLATE = "booklet.html.j2"
CHROMIUM = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def fmt_number(v):
    """Booklet number format: '-' for None, 4 decimals below 100, fewer above."""
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return "–"
        a = abs(v)
        t = "%.1f" % v if a >= 1e4 else "%.2f" % v if a >= 100 else "%.4f" % v
        # Never a negative zero: round-off such as -1e-15 prints as 0.0000.
        return t[1:] if t.startswith("-") and float(t) == 0.0 else t
    return str(v)


def _cls(v):
    if isinstance(v, str) and v in ("pass", "FAIL"):
        return v
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return "n"
    return ""


def needs_figures(path):
    """Whether a booklet written to ``path`` shows figures (HTML and PDF do, XLSX not)."""
    return os.path.splitext(str(path))[1].lower() != ".xlsx"


def render_html(booklet):
    """One self-contained HTML file: inline SVG figures, print CSS, no external files."""
    if booklet.figures is None:
        raise TrihydroError("report: this booklet was built without its figures "
                            "(BookletOptions(figures=False)): it can be written as .xlsx "
                            "only")
    jinja2 = require("jinja2", "the HTML booklet")
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(os.path.join(os.path.dirname(__file__), "templates")),
        autoescape=jinja2.select_autoescape(["html", "j2"]), trim_blocks=False)
    env.filters["num"] = fmt_number
    env.filters["cls"] = _cls
    return env.get_template(TEMPLATE).render(b=booklet)


def chromium():
    """The Chromium executable, or an error that says how to install it."""
    for name in CHROMIUM:
        p = shutil.which(name)
        if p:
            return p
    raise TrihydroError("report: the PDF is printed by Chromium, which is not installed "
                        "(Debian: apt-get install chromium)")


def chromium_flags():
    return ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
            "--no-first-run", "--disable-extensions", "--hide-scrollbars"]


def html_to_pdf(html, path, timeout=180):
    """Print HTML text to ``path`` with headless Chromium (atomic: a temporary file, then a
    rename)."""
    from ..fileio import temporary_folder, write_output
    exe = chromium()
    # A hidden work folder beside the output, removed on SIGINT/SIGTERM/SIGHUP too (it
    # holds Chromium's profile, megabytes); Chromium is ended with the process.
    with temporary_folder(path) as tmp:
        src = os.path.join(tmp, "booklet.html")
        out = os.path.join(tmp, "booklet.pdf")
        with open(src, "w", encoding="utf-8") as f:
            f.write(html)
        cmd = [exe] + chromium_flags() + ["--no-pdf-header-footer",
                                          "--print-to-pdf-no-header",
                                          "--user-data-dir=" + os.path.join(tmp, "profile"),
                                          "--print-to-pdf=" + out, "file://" + src]
        try:
            proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  timeout=timeout)
        except subprocess.TimeoutExpired:
            raise TrihydroError("report: Chromium did not print the PDF within %d s" % timeout)
        if not os.path.exists(out) or os.path.getsize(out) == 0:
            tail = proc.stderr.decode("utf-8", "replace").strip().splitlines()[-3:]
            raise TrihydroError("report: Chromium wrote no PDF (exit %d): %s"
                                % (proc.returncode, " | ".join(tail)))
        with open(out, "rb") as fh:
            write_output(path, fh.read())


def _sheet_name(title, used):
    bad = '[]:*?/\\'
    s = "".join("_" if ch in bad else ch for ch in title)[:31]
    base, i = s, 2
    while s in used:
        suffix = " %d" % i
        s = base[:31 - len(suffix)] + suffix
        i += 1
    used.add(s)
    return s


def _append(ws, values):
    """Append a row; every text cell is a string, never a formula.

    openpyxl stores any text that begins with "=" as a live formula: a condition named
    "=1+2" would show 3, an item "=HYPERLINK(...)" a link. A text cell is typed "s" and
    quote-prefixed, so Excel shows (and keeps on editing) the literal text.
    """
    ws.append(values)
    for cell in ws[ws.max_row]:
        if isinstance(cell.value, str):
            cell.data_type = "s"
            if cell.value[:1] in ("=", "+", "-", "@"):
                cell.quotePrefix = True


def write_xlsx(booklet, path):
    """One sheet per table: a title row, a header row with units, numbers as numbers.

    The numbers are written in full, round-off below 1e-12 of the body's size snapped to
    0 (and no -0.0), as every other output prints it (:func:`trihydro.io.output.snap`)."""
    from ..io.output import snap, snap_scales
    openpyxl = require("openpyxl", "the XLSX booklet")
    Font = require("openpyxl.styles", "the XLSX booklet").Font
    wb = openpyxl.Workbook()
    wb.remove(wb.active)
    used = set()
    info = wb.create_sheet(_sheet_name("Booklet", used))
    for r in (("title", booklet.title), ("program", booklet.program), ("date", booklet.date),
              ("units", booklet.units), ("criteria", booklet.criteria),
              ("conditions", ", ".join(c.name for c in booklet.conditions))):
        _append(info, list(r))
    for t in booklet.tables():
        ws = wb.create_sheet(_sheet_name(t["id"], used))
        _append(ws, [t["title"]])
        ws["A1"].font = Font(bold=True)
        _append(ws, [label + (" [%s]" % unit if unit else "")
                     for _, label, unit in t["columns"]])
        for c in ws[2]:
            c.font = Font(bold=True)
        scales = snap_scales(t["rows"])
        for row in t["rows"]:
            out = []
            for key, _, _ in t["columns"]:
                v = row.get(key)
                if isinstance(v, float) and not math.isfinite(v):
                    v = None
                out.append(snap(v, key, booklet.size, scales))
            _append(ws, out)
        if t.get("note"):
            ws.append([])
            _append(ws, [t["note"]])
    # Through the one writer (a hidden temporary removed on a signal, links followed).
    from ..fileio import output_file
    with output_file(path) as tmp:
        wb.save(tmp)


def write_booklet(booklet, path):
    """Write ``path`` as .html, .pdf or .xlsx (by its extension)."""
    from ..io.output import write_atomic
    ext = os.path.splitext(str(path))[1].lower()
    if ext in (".html", ".htm"):
        write_atomic(path, render_html(booklet))
    elif ext == ".pdf":
        html_to_pdf(render_html(booklet), path)
    elif ext == ".xlsx":
        write_xlsx(booklet, path)
    else:
        raise TrihydroError("report: -o %s: the booklet is written as .html, .pdf or .xlsx"
                            % path)
