"""Where the package's figures are created, and what a result's ``plot()`` returns.

Every result's ``plot(ax=None)`` returns a :class:`Plot`: the figure, the axes drawn on and
the lines (as python-control's ``ControlPlot``), whatever the number of panels and whether
an ``ax`` was given.

Every figure the package makes starts in :func:`new_figure`.  Called by a user (a script, a
notebook), it is a pyplot figure on whatever backend the user runs, so that it shows inline
or in a window as any Matplotlib figure would.  Inside :func:`detached_figures` (the report,
which writes PNG files) it is a plain :class:`matplotlib.figure.Figure` with its own Agg
canvas, unknown to pyplot: nothing is shown, nothing needs closing, and the global backend
is never switched (the package never calls ``matplotlib.use``).
"""

from __future__ import annotations

import contextvars
import functools
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

from seislvl.errors import SeislvlDeprecationWarning

if TYPE_CHECKING:  # Matplotlib is imported when something is drawn, not with the package
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

__all__ = ["Plot", "as_plot", "detached_figures", "new_figure", "returns_plot"]

_F = TypeVar("_F", bound=Callable[..., Any])


@dataclass(frozen=True, eq=False)
class Plot:
    """What a result's ``plot()`` returns: the figure, the axes drawn on, their lines.

    Attributes
    ----------
    figure
        The figure drawn on (the one of the ``ax`` given, or a new one).
    axes
        The axes drawn on, in panel order: one for a single panel.

    Notes
    -----
    Until the next release a :class:`Plot` also answers as its first axes (``ax``) did,
    when ``plot()`` returned an :class:`~matplotlib.axes.Axes`, with a
    :class:`~seislvl.errors.SeislvlDeprecationWarning`: use ``.ax``.
    """

    figure: Figure
    axes: tuple[Axes, ...]

    @property
    def ax(self) -> Axes:
        """The first (or only) axes."""
        return self.axes[0]

    @property
    def lines(self) -> tuple[Line2D, ...]:
        """Every line drawn, axes by axes."""
        return tuple(line for a in self.axes for line in a.get_lines())

    def savefig(self, path: Any, **kwargs: Any) -> None:
        """:meth:`matplotlib.figure.Figure.savefig` of the figure."""
        self.figure.savefig(path, **kwargs)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):  # private and display hooks (IPython's _repr_*_): not Axes API
            raise AttributeError(name)
        warnings.warn(
            f"plot() returns a seislvl.canvas.Plot: use .ax.{name} (its first axes) "
            f"instead of .{name}",
            SeislvlDeprecationWarning,
            stacklevel=2,
        )
        return getattr(self.axes[0], name)


def as_plot(drawn: Plot | Axes | Figure) -> Plot:
    """The :class:`Plot` of what a drawing function returned (an Axes or a Figure).

    Raises
    ------
    TypeError
        For anything else (a bug in the caller).
    """
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    if isinstance(drawn, Plot):
        return drawn
    if isinstance(drawn, Axes):
        return Plot(drawn.figure, (drawn,))
    if isinstance(drawn, Figure):
        return Plot(drawn, tuple(drawn.axes))
    raise TypeError(f"not a drawing: {type(drawn).__name__}")


def returns_plot(method: _F) -> _F:
    """Decorate a result's ``plot`` so that it returns a :class:`Plot`."""

    @functools.wraps(method)
    def plot(*args: Any, **kwargs: Any) -> Plot:
        return as_plot(method(*args, **kwargs))

    return plot  # type: ignore[return-value]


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
        from matplotlib.figure import Figure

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
