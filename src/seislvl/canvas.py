"""Where the package's figures are created: through pyplot for the user, detached for files.

Every figure the package makes starts in :func:`new_figure`.  Called by a user (a script, a
notebook), it is a pyplot figure on whatever backend the user runs, so that it shows inline
or in a window as any Matplotlib figure would.  Inside :func:`detached_figures` (the report,
which writes PNG files) it is a plain :class:`matplotlib.figure.Figure` with its own Agg
canvas, unknown to pyplot: nothing is shown, nothing needs closing, and the global backend
is never switched (the package never calls ``matplotlib.use``).
"""

from __future__ import annotations

import contextvars
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from matplotlib.figure import Figure

__all__ = ["detached_figures", "new_figure"]

_DETACHED: contextvars.ContextVar[bool] = contextvars.ContextVar("detached", default=False)


def new_figure(figsize: tuple[float, float], **kwargs: Any) -> Figure:
    """A new figure of ``figsize`` [in] with the constrained layout.

    Parameters
    ----------
    figsize
        Width and height [in].
    **kwargs
        Passed to :class:`~matplotlib.figure.Figure` (or :func:`matplotlib.pyplot.figure`).

    Returns
    -------
    matplotlib.figure.Figure
        A pyplot figure, or inside :func:`detached_figures` a figure with its own canvas.
    """
    kwargs.setdefault("layout", "constrained")
    if _DETACHED.get():
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        fig = Figure(figsize=figsize, **kwargs)
        FigureCanvasAgg(fig)
        return fig
    import matplotlib.pyplot as plt

    return plt.figure(figsize=figsize, **kwargs)


@contextmanager
def detached_figures() -> Iterator[None]:
    """Within the block, :func:`new_figure` makes figures unknown to pyplot (for files)."""
    token = _DETACHED.set(True)
    try:
        yield
    finally:
        _DETACHED.reset(token)
