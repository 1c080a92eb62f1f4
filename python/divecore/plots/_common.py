"""matplotlib, imported lazily: Figures on the Agg canvas without pyplot (headless-safe)."""

from __future__ import annotations

import math

__all__ = ["FORMATS", "SHAPES", "_add_3d", "_figure"]

#: the rest shapes (alpha_l, alpha_r) by arm code (U up = pi, D down = 0), left letter first
SHAPES = {"UU": (math.pi, math.pi), "DU": (0.0, math.pi), "UD": (math.pi, 0.0), "DD": (0.0, 0.0)}
#: the file formats a figure is saved in
FORMATS = ("png", "pdf", "svg")


def _figure(**kwargs):
    """A new Figure on the Agg canvas (no pyplot)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as error:  # pragma: no cover - exercised only without matplotlib
        raise ImportError("plots need matplotlib: pip install 'divecore[plot]'") from error
    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def _add_3d(fig, *args):
    """A 3-D subplot (registers mplot3d's projection first)."""
    try:
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3-D projection)
    except ImportError as error:  # pragma: no cover
        raise ImportError("plots need matplotlib: pip install 'divecore[plot]'") from error
    return fig.add_subplot(*args, projection="3d")
