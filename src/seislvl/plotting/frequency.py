"""Figures of the frequency and response stages: transfer-function gains and phases (Figs.
13-15) and the condition number of the six-sensor transfer matrix.

Every function draws on ``ax`` (or a new figure when ``ax`` is None) and returns the Axes, or
the Figure for the two panels of :func:`plot_transfer_gain_phase`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from seislvl.canvas import new_figure
from seislvl.frequency import TransferFunction
from seislvl.plotting.common import curve_colour, curve_style, new_axes, tidy_log_ticks

__all__ = [
    "PHASE_TICKS_DEG",
    "plot_condition_number",
    "plot_transfer_gain",
    "plot_transfer_gain_phase",
    "plot_transfer_phase",
]

#: Ticks of a phase axis [deg]: the phase is wrapped to -180..180 deg.
PHASE_TICKS_DEG = (-180.0, -90.0, 0.0, 90.0, 180.0)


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

    Each pair is drawn in its own colour and line style
    (:func:`seislvl.plotting.common.curve_style`, in the order of ``pairs``), and the log
    axes are labelled sparsely (:func:`seislvl.plotting.common.tidy_log_ticks`).

    Parameters
    ----------
    tf
        A :class:`seislvl.frequency.transfer.TransferFunction`.
    pairs
        ``(output name, input name)`` to draw, e.g. ``[("platform x", "ground x")]``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).
    measured
        Optional measured curves keyed by output name: ``(freq_hz, gain)``, drawn broad and
        light beneath the model curve of that output, in its colour.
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
    drawn: set[str] = set()
    for k, (out, inp) in enumerate(pairs):
        scale = 10.0 ** (-offset_decades * k)
        colour = curve_colour(k)
        if measured and out in measured and out not in drawn:
            drawn.add(out)
            f_m, g_m = measured[out]
            ax.loglog(f_m, np.asarray(g_m) * scale, color=colour, lw=3.5, alpha=0.35,
                      label=f"measured {out}", zorder=1)  # fmt: skip
        ax.loglog(
            tf.freq_hz,
            np.abs(tf.get(out, inp)) * scale,
            **curve_style(k),
            lw=1.3,
            label=f"model {out} / {inp}",
            zorder=2,
        )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("gain" + (" (curves offset)" if offset_decades else ""))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small")
    tidy_log_ticks(ax)
    if title:
        ax.set_title(title, fontsize="small")
    return ax


def plot_transfer_phase(
    tf: TransferFunction, pairs: Sequence[tuple[str, str]], *, ax: Axes | None = None
) -> Axes:
    """Phase [deg] of selected (output, input) pairs against frequency (log axis), each pair
    in the colour and line style :func:`plot_transfer_gain` gives it.

    Parameters
    ----------
    tf
        A :class:`seislvl.frequency.transfer.TransferFunction`.
    pairs
        ``(output name, input name)`` to draw.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = new_axes(ax)
    for k, (out, inp) in enumerate(pairs):
        phase = np.degrees(np.angle(tf.get(out, inp)))
        ax.semilogx(tf.freq_hz, phase, **curve_style(k), lw=1.3, label=f"{out} / {inp}")
    ax.set_ylim(PHASE_TICKS_DEG[0] - 10, PHASE_TICKS_DEG[-1] + 10)
    ax.set_yticks(PHASE_TICKS_DEG)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("phase [deg]")
    ax.grid(True, which="both", alpha=0.3)
    tidy_log_ticks(ax, "x")
    return ax


def plot_transfer_gain_phase(
    tf: TransferFunction,
    pairs: Sequence[tuple[str, str]],
    *,
    fig: Figure | None = None,
    measured: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    title: str | None = None,
    figsize: tuple[float, float] = (6.4, 5.6),
) -> Figure:
    """Gain (:func:`plot_transfer_gain`) over phase (:func:`plot_transfer_phase`) of selected
    (output, input) pairs, on one frequency axis, each pair in its own colour.

    Parameters
    ----------
    tf
        A :class:`seislvl.frequency.transfer.TransferFunction`.
    pairs
        ``(output name, input name)`` to draw.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (a new one of ``figsize`` when ``None``).
    measured
        Optional measured gains keyed by output name: ``(freq_hz, gain)``.
    title : str, optional
        Title above the gain panel.
    figsize : tuple of float
        Size of a new figure [in].

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on: the gain panel first, the phase panel under it.
    """
    if fig is None:
        fig = new_figure(figsize)
    ax_g, ax_p = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": (2, 1)})
    plot_transfer_gain(tf, pairs, ax=ax_g, measured=measured, title=title)
    ax_g.set_xlabel("")
    plot_transfer_phase(tf, pairs, ax=ax_p)
    return fig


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
    tidy_log_ticks(ax)
    if label:
        ax.legend(fontsize="small")
    return ax
