"""Figures for files, made without pyplot: the library never sets the user's matplotlib
backend (a notebook keeps its inline plots) and its figures never appear in a notebook or
pile up in pyplot's registry. Rendered by Agg when saved, as pyplot's Agg backend would.
matplotlib is imported by the first figure, not with this module: a run whose figures are
drawn in another process (aspjax/commands/figure_worker.py) never loads it."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def figure(figsize=None, dpi=None) -> Figure:
    """A figure of its own, with an Agg canvas (``canvas.draw()``, ``buffer_rgba()`` work)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def subplots(nrows: int = 1, ncols: int = 1, *, figsize=None, dpi=None, **kwargs):
    """``pyplot.subplots`` without pyplot: ``(figure, axes)``; nothing to close afterwards."""
    fig = figure(figsize, dpi)
    return fig, fig.subplots(nrows, ncols, **kwargs)
