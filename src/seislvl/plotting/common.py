"""What every figure function shares: the Axes to draw on, the colour of each curve, log-axis
ticks that do not run into each other, and the smoothing of comb-like spectra for display."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.axes import Axes
from matplotlib.axis import Axis
from matplotlib.ticker import FuncFormatter, Locator, LogLocator, MaxNLocator, NullFormatter
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import new_figure

__all__ = [
    "CURVE_COLOURS",
    "CURVE_STYLES",
    "MAX_TICK_LABELS",
    "SparseLogLocator",
    "curve_colour",
    "curve_style",
    "log_bin_rms",
    "log_tick_text",
    "new_axes",
    "tidy_log_ticks",
]

#: Colours of successive curves, in Matplotlib's ``tab10`` order: the k-th curve of a figure
#: (and its measured counterpart) is always drawn in ``CURVE_COLOURS[k % 10]``.
CURVE_COLOURS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:gray",
    "tab:olive",
    "tab:cyan",
)

#: Line styles of successive curves, cycled with :data:`CURVE_COLOURS` (two curves that
#: coincide still show both: a dashed line over a solid one).
CURVE_STYLES = ("-", "--", "-.", ":")

#: Most labelled ticks on a log axis (:func:`tidy_log_ticks`).
MAX_TICK_LABELS = 5

#: Mantissas tried in turn for the labelled ticks of a log axis: decades only, then 1-2-5,
#: then 1-2-3-5 (for an axis spanning less than a decade).
_MANTISSAS = ((1.0,), (1.0, 2.0, 5.0), (1.0, 2.0, 3.0, 5.0))


def new_axes(ax: Axes | None, figsize: tuple[float, float] = (6.0, 4.0)) -> Axes:
    """``ax`` itself, or the Axes of a new figure of ``figsize`` [in] when it is None.

    Every figure function of :mod:`seislvl.plotting` draws on what this returns, so that it
    can fill a panel of a larger figure or stand alone.
    """
    if ax is None:
        ax = new_figure(figsize).subplots()
    return ax


def curve_colour(k: int) -> str:
    """The colour of the ``k``-th curve (0-based) of a figure: :data:`CURVE_COLOURS`, cycled.

    Parameters
    ----------
    k : int
        The curve's place in the figure, from 0.

    Returns
    -------
    str
        A Matplotlib colour name.
    """
    return CURVE_COLOURS[int(k) % len(CURVE_COLOURS)]


def curve_style(k: int) -> dict[str, str]:
    """Colour and line style of the ``k``-th curve (0-based) of a figure, as keyword
    arguments of ``Axes.plot``: :data:`CURVE_COLOURS` and :data:`CURVE_STYLES`, cycled.

    Parameters
    ----------
    k : int
        The curve's place in the figure, from 0.

    Returns
    -------
    dict
        ``{"color": ..., "ls": ...}``.
    """
    return {"color": curve_colour(k), "ls": CURVE_STYLES[int(k) % len(CURVE_STYLES)]}


class SparseLogLocator(Locator):
    """Ticks of a log axis, at most ``max_labels`` of them within the view: every n-th decade
    on a wide axis, 1-2-5 or 1-2-3-5 times a power of ten on an axis of about a decade or
    less, and evenly spaced round values on one much narrower than that.

    Parameters
    ----------
    max_labels : int
        Most ticks within the view limits.
    """

    def __init__(self, max_labels: int = MAX_TICK_LABELS) -> None:
        self.max_labels = max(2, int(max_labels))

    def __call__(self) -> list[float]:
        """The ticks of the axis's current view (:meth:`tick_values` of its limits)."""
        lo, hi = self.axis.get_view_interval()
        return self.tick_values(lo, hi)

    def tick_values(self, vmin: float, vmax: float) -> list[float]:
        """The ticks between ``vmin`` and ``vmax``.

        Parameters
        ----------
        vmin, vmax : float
            The view limits (both > 0; no tick otherwise).

        Returns
        -------
        list of float
            The ticks, increasing.
        """
        lo, hi = sorted((float(vmin), float(vmax)))
        if not (lo > 0 and math.isfinite(hi)):
            return []
        first, last = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
        best: list[float] = []
        for mantissas in _MANTISSAS:
            ticks = [
                m * 10.0**k
                for k in range(first, last + 1)
                for m in mantissas
                if lo * (1 - 1e-9) <= m * 10.0**k <= hi * (1 + 1e-9)
            ]
            if len(ticks) > self.max_labels:
                if mantissas == (1.0,):  # a wide axis: every n-th decade
                    stride = math.ceil(len(ticks) / self.max_labels)
                    return [t for t in ticks if round(math.log10(t)) % stride == 0]
                break  # too many: the sparser set found before
            if len(ticks) >= 2:
                best = ticks
            if len(ticks) >= 3:
                return ticks
        if best:
            return best
        # much less than a decade: round values as on a linear axis
        return [float(t) for t in MaxNLocator(self.max_labels - 1).tick_values(lo, hi)]


def log_tick_text(value: float, pos: int | None = None) -> str:
    """A log-axis tick label: a plain number from 0.001 to 9999, else ``m x 10^k``.

    Parameters
    ----------
    value : float
        The tick's value.
    pos : int, optional
        Its position (unused: a :class:`matplotlib.ticker.FuncFormatter` passes it).

    Returns
    -------
    str
        The label (empty for a value that is not positive).
    """
    if value <= 0 or not math.isfinite(value):
        return ""
    if 1e-3 <= value < 1e4:
        return f"{value:.4g}"
    k = math.floor(math.log10(value) + 1e-9)
    m = value / 10.0**k
    return f"$10^{{{k}}}$" if abs(m - 1) < 1e-6 else f"${m:.3g}\\times10^{{{k}}}$"


def _tidy_axis(axis: Axis, max_labels: int) -> None:
    axis.set_major_locator(SparseLogLocator(max_labels))
    axis.set_major_formatter(FuncFormatter(log_tick_text))
    axis.set_minor_locator(LogLocator(subs="auto", numticks=12))
    axis.set_minor_formatter(NullFormatter())


def tidy_log_ticks(ax: Axes, which: str = "both", max_labels: int = MAX_TICK_LABELS) -> None:
    """Label at most ``max_labels`` ticks of each log axis of ``ax`` (:class:`SparseLogLocator`),
    as plain numbers where they are short, and none of the minor ticks: Matplotlib's own log
    formatter labels minor ticks on an axis of less than a decade, which then overlap.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes (linear axes are left alone).
    which : {"both", "x", "y"}
        The axes to tidy.
    max_labels : int
        Most labelled ticks per axis.
    """
    if which in ("both", "x") and ax.get_xscale() == "log":
        _tidy_axis(ax.xaxis, max_labels)
    if which in ("both", "y") and ax.get_yscale() == "log":
        _tidy_axis(ax.yaxis, max_labels)


def log_bin_rms(
    freq_hz: ArrayLike, amplitude: ArrayLike, *, per_decade: int = 20
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """An amplitude spectrum averaged for display in bins of equal log width: the RMS of the
    amplitudes in each bin, at the geometric mean of its frequencies.

    A finite record's spectrum is comb-like (its zeros fall between the harmonics of the
    record length); one curve of it fills a band of several decades on a log axis and
    several of them cannot be told apart.  This is drawing, not analysis: the spectra the
    package computes are not changed.

    Parameters
    ----------
    freq_hz : array_like of float
        (n,) frequencies [Hz], > 0.
    amplitude : array_like of float
        (..., n) amplitudes on those frequencies.
    per_decade : int
        Bins per decade.

    Returns
    -------
    freq_hz, amplitude : ndarray of float
        (m,) bin frequencies [Hz] and (..., m) RMS amplitudes (empty bins left out).
    """
    f = np.asarray(freq_hz, dtype=float)
    a = np.asarray(amplitude, dtype=float)
    keep = f > 0
    f, a = f[keep], a[..., keep]
    if f.size == 0:
        return f, a
    edges = np.log10(f.min()) + np.arange(0, np.log10(f.max() / f.min()) * per_decade + 2) / float(
        per_decade
    )
    index = np.digitize(np.log10(f), edges) - 1
    bins = np.unique(index)
    centres = np.array([np.exp(np.mean(np.log(f[index == b]))) for b in bins])
    rms = np.stack([np.sqrt(np.mean(a[..., index == b] ** 2, axis=-1)) for b in bins], axis=-1)
    return centres, rms
