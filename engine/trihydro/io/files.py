"""Output files: the one writer (:mod:`trihydro.fileio`) and figures through it.

Every command's table, CSV or JSON (``-o``), plot (``--plot``), .3dm drawing and results
file is written by :func:`write_output` or :func:`output_file`; the rules (standard
output for ``-``, devices and FIFOs written directly, symbolic links followed, atomic
replacement, the umask's mode, no temporary left on SIGINT/SIGTERM) are in
:mod:`trihydro.fileio`.
"""
from __future__ import annotations

import io
import os

from ..errors import require
from ..fileio import (STDOUT, Terminated, check_output, clean_stale, output_file,  # noqa: F401
                      same_file, write_output)

#: Formats ``--plot`` accepts (matplotlib's, by extension).
PLOT_FORMATS = ("png", "svg", "pdf", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp",
                "svgz")


def check_plot_path(path, inputs=()):
    """Refuse early a ``--plot`` path that cannot be written or has an unknown format."""
    check_output(path, "--plot", inputs=inputs, allow_stdout=False, extensions=PLOT_FORMATS)


#: Resolution of raster plots (dots per inch); the plots are drawn at it (plots.common).
PLOT_DPI = 130


def save_figure(fig, path, what="--plot"):
    """Save a matplotlib figure through :func:`write_output`; the format follows the
    extension (one of :data:`PLOT_FORMATS`), cropped to what is drawn with a margin of
    ``savefig.pad_inches`` (matplotlib's ``bbox_inches="tight"``)."""
    ext = os.path.splitext(os.fspath(path))[1].lstrip(".").lower() or "png"
    if ext not in PLOT_FORMATS:
        check_plot_path(path)
    data = _png_cropped(fig, PLOT_DPI) if ext == "png" else None
    if data is None:
        buf = io.BytesIO()
        fig.savefig(buf, format=ext, dpi=PLOT_DPI, bbox_inches=tight_box(fig))
        data = buf.getvalue()
    return write_output(path, data, what=what)


def tight_box(fig):
    """Where ``bbox_inches="tight"`` crops ``fig`` (inches, ``savefig.pad_inches`` round
    it), for ``savefig(bbox_inches=...)``, without the layout pass savefig makes for it.

    savefig finds the tight box by drawing the whole figure once with drawing switched
    off, and makes that pass as well for any figure with a layout engine, which
    tight_layout leaves behind as a placeholder. Here the box is measured with the
    figure's own Agg renderer, whose text metrics tight_layout has cached, and the
    placeholder is dropped (the layout is done): the figure is then drawn once, for the
    file. A figure with a live layout engine (constrained) or a canvas not Agg's gets
    ``"tight"``: savefig's own pass.
    """
    matplotlib = require("matplotlib", "plotting (--plot)")
    FigureCanvasAgg = require("matplotlib.backends.backend_agg", "plotting (--plot)"
                              ).FigureCanvasAgg
    PlaceHolderLayoutEngine = require("matplotlib.layout_engine", "plotting (--plot)"
                                      ).PlaceHolderLayoutEngine
    engine = fig.get_layout_engine()
    if not isinstance(fig.canvas, FigureCanvasAgg) or not (
            engine is None or isinstance(engine, PlaceHolderLayoutEngine)):
        return "tight"
    fig.set_layout_engine(None)
    box = fig.get_tightbbox(fig.canvas.get_renderer())
    return box.padded(matplotlib.rcParams["savefig.pad_inches"])


def _png_cropped(fig, dpi):
    """The figure as PNG bytes, drawn once and cropped to its drawn pixels plus
    ``savefig.pad_inches``; None when matplotlib's own tight box is needed.

    ``bbox_inches="tight"`` lays the whole figure out once more (a draw pass) to find a
    box that the plot's tight_layout has already fitted inside the canvas; the pixels
    give that box at the cost of a scan. Anything drawn on the canvas's edge may have
    been cut there (tight_layout could not fit it): then None, and the tight box
    (:func:`tight_box`) enlarges the canvas to hold it. So does a figure whose background
    is not opaque.
    """
    import numpy as np
    matplotlib = require("matplotlib", "plotting (--plot)")
    FigureCanvasAgg = require("matplotlib.backends.backend_agg", "plotting (--plot)"
                              ).FigureCanvasAgg
    Image = require("PIL.Image", "plotting (--plot)", extra="plot")
    PngImagePlugin = require("PIL.PngImagePlugin", "plotting (--plot)", extra="plot")
    face = require("matplotlib.colors", "plotting (--plot)").to_rgba(fig.get_facecolor())
    rc = matplotlib.rcParams
    if face[3] != 1.0 or rc["savefig.facecolor"] != "auto" or rc["savefig.transparent"]:
        return None
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    old = fig.dpi
    try:
        fig.set_dpi(dpi)
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
        # Opaque background: the image is its RGB (a quarter less to encode and store).
        rgb = rgba[..., :3]
        ink = (rgb != np.round(np.array(face[:3]) * 255).astype(np.uint8)).any(axis=2)
        if ink[0].any() or ink[-1].any() or ink[:, 0].any() or ink[:, -1].any():
            return None
        rows, cols = np.flatnonzero(ink.any(axis=1)), np.flatnonzero(ink.any(axis=0))
        if not rows.size:
            return None
        pad = int(round(rc["savefig.pad_inches"] * dpi))
        r0, r1 = max(rows[0] - pad, 0), min(rows[-1] + 1 + pad, rgb.shape[0])
        c0, c1 = max(cols[0] - pad, 0), min(cols[-1] + 1 + pad, rgb.shape[1])
        im = Image.fromarray(np.ascontiguousarray(rgb[r0:r1, c0:c1]))
        info = PngImagePlugin.PngInfo()
        info.add_text("Software", "Matplotlib version%s, https://matplotlib.org/"
                      % matplotlib.__version__)
        buf = io.BytesIO()
        im.save(buf, format="png", dpi=(dpi, dpi), pnginfo=info)
        return buf.getvalue()
    finally:
        fig.set_dpi(old)
