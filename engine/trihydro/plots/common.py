"""Matplotlib plots (headless: the Agg backend)."""
from __future__ import annotations

from ..errors import require

_PYPLOT = []


def _plt():
    """matplotlib.pyplot on the Agg backend (imported and set once)."""
    if not _PYPLOT:
        matplotlib = require("matplotlib", "plotting (--plot)")
        matplotlib.use("Agg")
        _PYPLOT.append(require("matplotlib.pyplot", "plotting (--plot)"))
    return _PYPLOT[0]


def subplots(*args, **kwargs):
    """``pyplot.subplots`` at the resolution the figure is saved at
    (:data:`trihydro.io.files.PLOT_DPI`): tight_layout then measures the text with the
    renderer, and the text caches, that the saved image is drawn with."""
    from ..io.files import PLOT_DPI
    return _plt().subplots(*args, dpi=PLOT_DPI, **kwargs)


def plot_hydrostatics(rows, title=None):
    """Hydrostatic curves against draft, in the style of the seed's fig. 7.

    Parameters
    ----------
    rows : list of dict
        Public hydrostatics rows (``draft``, ``displacement``, ``lcb``, ...).
    """
    d = [r["draft"] for r in rows]
    fig, axes = subplots(2, 3, figsize=(13, 7.5), sharey=True)
    panels = [
        (("displacement", "t"), ("volume", "m³")),
        (("lcb", "m"), ("lcf", "m")),
        (("vcb", "m"), ("kmt", "m")),
        (("waterplane_area", "m²"), ("wetted_area", "m²")),
        (("kml", "m"), ("bml", "m")),
        (("cb", "-"), ("cwp", "-"), ("cm", "-"), ("cp", "-")),
    ]
    for ax, panel in zip(axes.flat, panels):
        for key, unit in panel:
            ax.plot([r[key] for r in rows], d, label="%s [%s]" % (key, unit))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("draft [m]")
    fig.suptitle("Hydrostatic curves" + (" — %s" % title if title else ""))
    fig.tight_layout()
    return fig
