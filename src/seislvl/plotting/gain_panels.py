"""Gains (and phases) of many outputs, one panel each: e.g. the six SEIS sensors on the LVL (Eq.
22 with Eq. 31), whose curves would hide one another on one axis.  Nothing here computes
physics.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from seislvl.canvas import new_figure
from seislvl.frequency import TransferFunction
from seislvl.plotting.common import curve_colour, tidy_log_ticks
from seislvl.plotting.frequency import plot_transfer_phase

__all__ = ["plot_gain_panels"]


def plot_gain_panels(
    tf: TransferFunction,
    pairs: Sequence[tuple[str, str]],
    *,
    fig: Figure | None = None,
    ncols: int = 3,
    measured: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    title: str | None = None,
    phase: bool = False,
) -> Figure:
    """Gain against frequency of each ``(output, input)`` pair, one log-log panel per pair,
    each pair in its own colour (:func:`seislvl.plotting.common.curve_colour`).

    Parameters
    ----------
    tf
        A :class:`seislvl.frequency.transfer.TransferFunction`.
    pairs
        ``(output name, input name)`` to draw, e.g. each sensor with its main input
        (:func:`seislvl.frequency.outputs.gain_plot_pairs`); the panel's title names both.
    fig
        Figure to draw on (a new one if None).
    ncols
        Panels per row.
    measured
        Optional measured curves keyed by output name: ``(freq_hz, gain)``, drawn broad and
        light beneath the model, in its colour.
    title
        Figure title.
    phase
        Also draw the phase [deg] of each pair in a panel under its gain, on the same
        frequency axis.

    Returns
    -------
    Figure
    """
    n = max(1, len(pairs))
    ncols = max(1, min(ncols, n))
    nrows = math.ceil(n / ncols)
    rows = 2 * nrows if phase else nrows
    if fig is None:
        fig = new_figure((3.2 * ncols, (3.6 if phase else 2.6) * nrows))
    grid = fig.subplots(
        rows, ncols, sharex=True, squeeze=False,
        gridspec_kw={"height_ratios": (2, 1) * nrows} if phase else None,
    )  # fmt: skip
    axes = grid[::2].ravel() if phase else grid.ravel()
    phases = grid[1::2].ravel() if phase else np.array([], dtype=object)
    for k, (ax, (out, inp)) in enumerate(zip(axes, pairs, strict=False)):
        colour = curve_colour(k)
        if measured and out in measured:
            f_m, g_m = measured[out]
            ax.loglog(f_m, g_m, color=colour, lw=3.5, alpha=0.35, label="measured", zorder=1)
        ax.loglog(tf.freq_hz, np.abs(tf.get(out, inp)), color=colour, lw=1.3, label="model")
        ax.set_title(f"{out} / {inp}", fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
        tidy_log_ticks(ax)
        if measured and out in measured:
            ax.legend(fontsize="x-small")
        if phase:
            plot_transfer_phase(tf, [(out, inp)], ax=phases[k])
            phases[k].lines[-1].set_color(colour)
            phases[k].set_xlabel("")
            phases[k].set_ylabel("")
    for ax in [*axes[len(pairs) :], *phases[len(pairs) :]]:
        ax.set_visible(False)
    bottom = phases if phase else axes
    for ax in bottom[(nrows - 1) * ncols :]:
        ax.set_xlabel("frequency [Hz]")
    for ax in axes[::ncols]:
        ax.set_ylabel("gain")
    for ax in phases[::ncols]:
        ax.set_ylabel("phase [deg]")
    if title:
        fig.suptitle(title, fontsize="small")
    return fig
