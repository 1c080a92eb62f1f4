"""What every figure shares: matplotlib imported lazily (Figures on the Agg canvas, no pyplot: headless
and without global state), the file formats, units and argument checks."""

from __future__ import annotations

from typing import Any

from .. import _checks

__all__ = ["COLORS", "ENERGY", "FORMATS", "MOMENTUM", "add_3d", "check_samples", "figure"]

#: the file formats a figure is saved in
FORMATS = ("png", "pdf", "svg")
MOMENTUM = r"kg m$^2$/s"
ENERGY = "J"
COLORS = ("C0", "C1", "C2", "C3")


def _missing(error: ImportError) -> ImportError:
    return ImportError("plots need matplotlib: pip install 'divecore[plot]'")


def figure(**kwargs: Any):
    """A new Figure on the Agg canvas (no pyplot)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as error:  # pragma: no cover - exercised only without matplotlib
        raise _missing(error) from error
    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def add_3d(fig, *args: Any):
    """A 3-D subplot (registers mplot3d's projection first)."""
    try:
        import mpl_toolkits.mplot3d  # noqa: F401 (importing it registers the 3-D projection)
    except ImportError as error:  # pragma: no cover
        raise _missing(error) from error
    return fig.add_subplot(*args, projection="3d")


def check_samples(samples: Any, name: str = "samples", low: int = 3) -> int:
    """A whole number of samples in [low, 10^7]."""
    return _checks.whole(name, samples, low, 10**7)
