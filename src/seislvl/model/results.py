"""The protocol every result object of the model, frequency and ground stages follows.

A result (eigenmodes, a sweep, a validation step, a transfer function, a batch of horizontal
modes, an inversion) answers three questions the same way:

* ``to_dict()``: plain JSON-ready data (lists, floats, strings, ``None``), what the command
  line prints with ``--json``;
* ``format_text()`` (and ``str(result)``): a readable summary, what the command line prints
  without ``--json``;
* ``plot(ax=None)``: draws the result on a Matplotlib ``Axes`` (a new figure when ``None``)
  with the functions of :mod:`seislvl.plotting`, imported when called, and returns a
  :class:`seislvl.canvas.Plot` (the figure, the axes drawn on and their lines), however many
  panels it draws.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from seislvl.canvas import Plot

__all__ = ["Result"]


@runtime_checkable
class Result(Protocol):
    """What a result object provides (see the module docstring)."""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view."""
        ...

    def format_text(self) -> str:
        """Readable summary (also ``str(result)``)."""
        ...

    def plot(self, ax: Axes | None = None) -> Plot:
        """Draw the result; returns the Plot."""
        ...
