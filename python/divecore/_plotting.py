"""matplotlib, imported lazily: Figures on the Agg canvas without pyplot (headless-safe)."""

from __future__ import annotations

__all__ = ["_add_3d", "_figure"]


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
