"""Figures of the frequency and response stages: transfer-function gains (Figs. 13-15) and the
condition number of the six-sensor transfer matrix.

Every function draws on ``ax`` (or a new figure when ``ax`` is None) and returns the Axes.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes

from seislvl.frequency import TransferFunction
from seislvl.plotting.common import new_axes

__all__ = ["plot_condition_number", "plot_transfer_gain"]


def plot_transfer_gain(
    tf: TransferFunction,
    pairs: Sequence[tuple[str, str]],
    *,
    ax: Axes | None = None,
    measured: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    offset_decades: float = 0.0,
    title: str | None = None,
) -> Axes:
    """Gain of selected (output, input) pairs against frequency (Figs. 13-15).

    Parameters
    ----------
    tf
        A :class:`seislvl.frequency.transfer.TransferFunction`.
    pairs
        ``(output name, input name)`` to draw, e.g. ``[("platform x", "ground x")]``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).
    measured
        Optional measured curves keyed by output name: ``(freq_hz, gain)``, drawn in blue
        beneath the model (red), as in the paper.
    offset_decades
        Shift each successive curve down by this many decades (the paper separates the x and
        y curves this way); 0 draws them on top of each other.
    title : str, optional
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = new_axes(ax)
    for k, (out, inp) in enumerate(pairs):
        scale = 10.0 ** (-offset_decades * k)
        if measured and out in measured:
            f_m, g_m = measured[out]
            ax.loglog(f_m, np.asarray(g_m) * scale, color="tab:blue", lw=1, label=f"measured {out}")
        ax.loglog(
            tf.freq_hz,
            np.abs(tf.get(out, inp)) * scale,
            color="tab:red",
            ls="-" if k == 0 else "--",
            label=f"model {out} / {inp}",
        )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("gain" + (" (curves offset)" if offset_decades else ""))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small")
    if title:
        ax.set_title(title, fontsize="small")
    return ax


def plot_condition_number(
    freq_hz: np.ndarray, cond: np.ndarray, *, ax: Axes | None = None, label: str | None = None
) -> Axes:
    """Condition number of the 6 x 6 transfer matrix against frequency.

    Parameters
    ----------
    freq_hz : ndarray of float
        (n,) frequencies [Hz].
    cond : ndarray of float
        (n,) condition numbers (:func:`seislvl.frequency.condition_number`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).
    label : str, optional
        Legend label of the curve.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = new_axes(ax)
    ax.loglog(freq_hz, cond, label=label)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("condition number of T")
    ax.grid(True, which="both", alpha=0.3)
    if label:
        ax.legend(fontsize="small")
    return ax
