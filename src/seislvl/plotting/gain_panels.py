"""Gains of many outputs, one panel each: e.g. the six SEIS sensors on the LVL (Eq. 22 with Eq.
31), whose curves would hide one another on one axis.  Nothing here computes physics.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from seislvl.canvas import new_figure
from seislvl.frequency import TransferFunction

__all__ = ["plot_gain_panels"]


def plot_gain_panels(
    tf: TransferFunction,
    pairs: Sequence[tuple[str, str]],
    *,
    fig: Figure | None = None,
    ncols: int = 3,
    measured: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    title: str | None = None,
) -> Figure:
    """Gain against frequency of each ``(output, input)`` pair, one log-log panel per pair.

    Parameters
    ----------
    tf
        A :class:`seislvl.frequency.transfer.TransferFunction`.
    pairs
        ``(output name, input name)`` to draw, e.g. each sensor with its main input
        (:func:`seislvl.frequency.outputs.gain_plot_pairs`).
    fig
        Figure to draw on (a new one if None).
    ncols
        Panels per row.
    measured
        Optional measured curves keyed by output name: ``(freq_hz, gain)``, drawn in blue
        beneath the model (red), as in the paper.
    title
        Figure title.

    Returns
    -------
    Figure
    """
    n = max(1, len(pairs))
    ncols = max(1, min(ncols, n))
    nrows = math.ceil(n / ncols)
    if fig is None:
        fig = new_figure((3.2 * ncols, 2.6 * nrows))
    axes = fig.subplots(nrows, ncols, sharex=True, squeeze=False).ravel()
    for ax, (out, inp) in zip(axes, pairs, strict=False):
        if measured and out in measured:
            f_m, g_m = measured[out]
            ax.loglog(f_m, g_m, color="tab:blue", lw=1, label="measured")
        ax.loglog(tf.freq_hz, np.abs(tf.get(out, inp)), color="tab:red", label="model")
        ax.set_title(f"{out} / {inp}", fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
        if measured and out in measured:
            ax.legend(fontsize="x-small")
    for ax in axes[len(pairs) :]:
        ax.set_visible(False)
    for ax in axes[(nrows - 1) * ncols :]:
        ax.set_xlabel("frequency [Hz]")
    for ax in axes[::ncols]:
        ax.set_ylabel("gain")
    if title:
        fig.suptitle(title, fontsize="small")
    return fig
