"""What every figure function shares: the Axes to draw on."""

from __future__ import annotations

from matplotlib.axes import Axes

from seislvl.canvas import new_figure

__all__ = ["new_axes"]


def new_axes(ax: Axes | None, figsize: tuple[float, float] = (6.0, 4.0)) -> Axes:
    """``ax`` itself, or the Axes of a new figure of ``figsize`` [in] when it is None.

    Every figure function of :mod:`seislvl.plotting` draws on what this returns, so that it
    can fill a panel of a larger figure or stand alone.
    """
    if ax is None:
        ax = new_figure(figsize).subplots()
    return ax
