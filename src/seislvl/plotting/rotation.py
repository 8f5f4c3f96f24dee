"""Figures of rotational seismology (Sect. 5.2, Figs. 23-26): records against time, the Eq. 20
fit, the calibration-error spectra, traces and phase-velocity histograms, and the layout
sensitivity.

Every function takes result objects, draws on ``ax`` (or a new figure when ``ax`` is None) and
returns the Axes (or the Figure for multi-panel plots).  Nothing here computes physics.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.ticker
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from seislvl.canvas import new_figure
from seislvl.defaults import PHASE_BAND_HZ
from seislvl.errors import ConfigError
from seislvl.plotting.common import log_bin_rms, new_axes, tidy_log_ticks

__all__ = [
    "ERROR_BAND_PERCENTILES",
    "SPECTRUM_BINS_PER_DECADE",
    "plot_calibration_spectra",
    "plot_calibration_traces",
    "plot_layout_sensitivity",
    "plot_motion",
    "plot_phase_velocity_histogram",
    "plot_phase_velocity_histograms",
    "plot_rotation_fit",
    "plot_time_series",
]

#: Bins per decade in which the Fig. 24 spectra are averaged for display.
SPECTRUM_BINS_PER_DECADE = 20
#: Percentiles of the draws' error spectra shaded in Fig. 24 [%].
ERROR_BAND_PERCENTILES = (5.0, 95.0)
#: Colour of the calibration error in Figs. 24-25's spectra.
ERROR_COLOUR = "tab:red"


def plot_motion(
    motion: object,
    quantity: str = "rotation_rate",
    *,
    title: str,
    prefix: str = "",
    ax: Axes | None = None,
) -> Axes:
    """The rotation rate (or, with ``quantity="acceleration"``, the acceleration) of a
    motion about X, Y and Z against time: an :class:`seislvl.rotation.LVLMotion` or a
    :class:`seislvl.rotation.GroundMotion` (anything with ``fs_hz`` and those two (3, n)
    records).  ``prefix`` starts the axis label (``"ground "``).

    Parameters
    ----------
    motion : LVLMotion or GroundMotion
        The recovered motion.
    quantity : {"rotation_rate", "acceleration"}, default "rotation_rate"
        What is drawn ([rad/s] or [m/s^2]).
    title : str
        Title of the axes.
    prefix : str, default ""
        Start of the axis label.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ConfigError
        For another ``quantity``.
    """
    units = {"rotation_rate": "rotation rate [rad/s]", "acceleration": "acceleration [m/s^2]"}
    if quantity not in units:
        raise ConfigError("quantity", quantity, "rotation_rate or acceleration")
    return plot_time_series(
        getattr(motion, quantity),
        motion.fs_hz,
        labels=("X", "Y", "Z"),
        ylabel=f"{prefix}{units[quantity]}",
        title=title,
        ax=ax,
    )


def plot_time_series(
    traces: np.ndarray,
    fs_hz: float,
    *,
    labels: Sequence[str] | None = None,
    ylabel: str = "",
    title: str | None = None,
    ax: Axes | None = None,
) -> Axes:
    """Records against time, one line per row of ``traces`` ((k, n) or (n,)), sampled at
    ``fs_hz`` [Hz] from t = 0: the feet's ground motion, the rotation rates from the feet,
    from the six sensors or of the ground.

    Parameters
    ----------
    traces : ndarray of float
        (k, n) or (n,) records.
    fs_hz : float
        Their sampling rate [Hz].
    labels : sequence of str, optional
        Legend label of each row.
    ylabel : str, default ""
        Label of the vertical axis (with the unit).
    title : str, optional
        Title of the axes.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = new_axes(ax, (7, 3.5))
    y = np.atleast_2d(np.asarray(traces, dtype=float))
    t = np.arange(y.shape[-1]) / fs_hz
    names = list(labels) if labels is not None else [None] * y.shape[0]
    if len(names) != y.shape[0]:
        raise ConfigError("labels", len(names), f"one per trace ({y.shape[0]})")
    for row, name in zip(y, names, strict=True):
        ax.plot(t, row, lw=0.7, label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize="small")
    if labels is not None:
        ax.legend(fontsize="x-small", loc="upper right")
    ax.grid(True, alpha=0.3)
    return ax


def plot_rotation_fit(
    rotation_rate: np.ndarray,
    vertical_acceleration: np.ndarray,
    fs_hz: float,
    fit: object,
    *,
    ax: Axes | None = None,
) -> Axes:
    """Fig. 23 (lower): band-passed rotation rate and vertical acceleration / c.

    ``fit`` is a :class:`seislvl.rotation.phase_velocity.PhaseVelocityFit`; the records are
    band-passed as it was (its ``band_hz`` and ``order``, 5 by default).

    Parameters
    ----------
    rotation_rate : ndarray of float
        (n,) transverse rotation rate [rad/s].
    vertical_acceleration : ndarray of float
        (n,) vertical acceleration [m/s^2].
    fs_hz : float
        Their sampling rate [Hz].
    fit : PhaseVelocityFit
        The fit of Eq. 20 to draw.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    import scipy.signal

    ax = new_axes(ax, (7, 3.5))
    order = getattr(fit, "order", 5)
    sos = scipy.signal.butter(order, fit.band_hz, btype="band", fs=fs_hz, output="sos")
    t = np.arange(np.size(rotation_rate)) / fs_hz
    ax.plot(
        t,
        scipy.signal.sosfiltfilt(sos, rotation_rate),
        "k",
        lw=0.8,
        label="transverse rotation rate",
    )
    ax.plot(
        t,
        scipy.signal.sosfiltfilt(sos, vertical_acceleration) / fit.c_m_s,
        color="0.6",
        lw=0.8,
        ls="--",
        label=f"vertical acceleration / {fit.c_m_s:.0f} m/s",
    )
    ax.set_xlabel("time [s]")
    ax.set_ylabel("rad/s")
    ax.set_title(f"{fit.band_hz[0]:g}-{fit.band_hz[1]:g} Hz", fontsize="small")
    ax.legend(fontsize="x-small")
    return ax


#: Attribute suffix and name of each frame of the calibration Monte Carlo's phase velocities.
_FRAMES = {"platform": ("", "platform"), "ground": ("_ground", "ground")}


def plot_phase_velocity_histogram(
    result: object,
    band: tuple[float, float],
    *,
    ax: Axes | None = None,
    frame: str = "platform",
) -> Axes:
    """Fig. 26, one panel: phase velocities fitted in ``band`` under random calibration
    errors (:class:`seislvl.rotation.calibration.CalibrationResult`), with the true velocity
    of the wavefield, the value without calibration errors and the p5-p95 range.

    ``frame`` is ``"platform"`` (Eq. 20 on the platform motion, as the paper) or
    ``"ground"`` (the LVL's response removed).

    Parameters
    ----------
    result : CalibrationResult
        From :func:`seislvl.rotation.calibration_monte_carlo`.
    band : tuple of float
        One of the result's bands [Hz].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).
    frame : {"platform", "ground"}, default "platform"
        The motion the velocities were fitted on.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ConfigError
        For another frame or a band the result has not.
    """
    if frame not in _FRAMES:
        raise ConfigError("frame", frame, "platform or ground")
    suffix, label = _FRAMES[frame]
    values = getattr(result, f"phase_velocity{suffix}")
    band = (float(band[0]), float(band[1]))
    if band not in values:
        raise ConfigError("band", band, ", ".join(f"{b[0]:g}-{b[1]:g} Hz" for b in values))
    ax = new_axes(ax, (4.0, 3.2))
    v = values[band]
    lo, hi = np.percentile(v, [5, 95])
    ax.hist(v[(v > lo - (hi - lo)) & (v < hi + (hi - lo))], bins=30, color="tab:blue")
    true = getattr(result, "true_phase_velocity", float("nan"))
    if np.isfinite(true):
        ax.axvline(true, color="k", lw=1.2, label=f"true {true:g} m/s")
    nominal = getattr(result, f"nominal_phase_velocity{suffix}", {}).get(band)
    if nominal is not None:
        ax.axvline(nominal, color="tab:red", ls="--", lw=1.0, label=f"no error {nominal:.0f}")
    ax.axvspan(lo, hi, color="0.85", zorder=0, label="p5-p95")
    ax.set_xlabel("phase velocity [m/s]")
    ax.set_ylabel("count")
    ax.set_title(f"{band[0]:g}-{band[1]:g} Hz, {label} motion ({v.size} draws)", fontsize="small")
    ax.legend(fontsize="x-small")
    return ax


def plot_phase_velocity_histograms(
    result: object, *, fig: Figure | None = None, frame: str = "platform"
) -> Figure:
    """Fig. 26: phase velocities fitted under random calibration errors, one panel per band
    (:func:`plot_phase_velocity_histogram`).

    ``frame`` is ``"platform"`` (Eq. 20 on the platform motion, as the paper), ``"ground"``
    (the LVL's response removed) or ``"both"`` (two rows).

    Parameters
    ----------
    result : CalibrationResult
        From :func:`seislvl.rotation.calibration_monte_carlo`.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (a new one when ``None``).
    frame : {"platform", "ground", "both"}, default "platform"
        The motion the velocities were fitted on.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.

    Raises
    ------
    ConfigError
        For another frame.
    """
    if frame not in (*_FRAMES, "both"):
        raise ConfigError("frame", frame, "platform, ground or both")
    rows = list(_FRAMES) if frame == "both" else [frame]
    bands = list(result.phase_velocity)
    if fig is None:
        fig = new_figure((4 * len(bands), 3.2 * len(rows)))
    axes = np.atleast_2d(fig.subplots(len(rows), len(bands)))
    for name, row in zip(rows, axes, strict=True):
        for ax, b in zip(row, bands, strict=True):
            plot_phase_velocity_histogram(result, b, ax=ax, frame=name)
    return fig


def plot_calibration_spectra(result: object, *, fig: Figure | None = None) -> Figure:
    """Fig. 24: Fourier amplitude spectra of the vertical acceleration, the transverse and the
    vertical rotation rate (one panel each), and of their calibration errors.

    Each spectrum is ``|DFT| / fs`` (the Fourier amplitude, in the quantity's unit per Hz)
    averaged for display over :data:`SPECTRUM_BINS_PER_DECADE` bins per decade
    (:func:`seislvl.plotting.common.log_bin_rms`): the raw spectra are comb-like and would
    fill bands of decades.  A panel holds the signal, the median error over the draws and,
    shaded, their :data:`ERROR_BAND_PERCENTILES` percentiles; one legend for the three
    panels sits beneath them.

    Parameters
    ----------
    result : CalibrationResult
        From :func:`seislvl.rotation.calibration_monte_carlo`.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (a new one when ``None``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if fig is None:
        fig = new_figure((13, 4.2))
    axes = fig.subplots(1, 3)
    names = ("(A) vertical acceleration", "(B) transverse rotation rate",
             "(C) vertical rotation rate")  # fmt: skip
    units = (r"m s$^{-2}$ Hz$^{-1}$", r"rad s$^{-1}$ Hz$^{-1}$", r"rad s$^{-1}$ Hz$^{-1}$")
    f = result.freq_hz
    sel = (f > 1.0) & (f < result.fs_hz / 2)
    dt = 1.0 / result.fs_hz
    n_draws = len(result.error_spectra)
    lo, hi = ERROR_BAND_PERCENTILES
    per = SPECTRUM_BINS_PER_DECADE
    for k, ax in enumerate(axes):
        fb, signal = log_bin_rms(f[sel], dt * result.signal_spectrum[k, sel], per_decade=per)
        _, errors = log_bin_rms(f[sel], dt * result.error_spectra[:, k, sel], per_decade=per)
        band = np.percentile(errors, (lo, hi), axis=0)
        ax.fill_between(fb, band[0], band[1], color=ERROR_COLOUR, alpha=0.25, lw=0)
        ax.loglog(fb, np.median(errors, axis=0), color=ERROR_COLOUR, lw=1.3)
        ax.loglog(fb, signal, color="k", lw=1.6)
        ax.set_title(names[k], fontsize="small")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"Fourier amplitude [{units[k]}]")
        ax.grid(True, which="both", alpha=0.3)
        tidy_log_ticks(ax)
    handles = [
        Line2D([], [], color="k", lw=1.6, label="signal"),
        Line2D([], [], color=ERROR_COLOUR, lw=1.3,
               label=f"calibration error, median of {n_draws} draws"),
        Patch(color=ERROR_COLOUR, alpha=0.25, label=f"{lo:g}-{hi:g} % of the draws"),
    ]  # fmt: skip
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize="small",
               title=f"RMS over 1/{per:g} decade", title_fontsize="small")  # fmt: skip
    return fig


def plot_calibration_traces(
    result: object, *, band_hz: tuple[float, float] = PHASE_BAND_HZ, fig: Figure | None = None
) -> Figure:
    """Fig. 25: band-passed vertical acceleration and transverse rotation rate with the
    calibration noise (estimate minus truth) of the kept draws, and the rate computed from the
    acceleration and the phase velocity without calibration errors.

    Parameters
    ----------
    result : CalibrationResult
        From :func:`seislvl.rotation.calibration_monte_carlo` (with kept traces).
    band_hz : tuple of float, default (30.0, 40.0)
        The band-pass [Hz].
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (a new one when ``None``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    import scipy.signal

    if fig is None:
        fig = new_figure((8, 5))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    fs = result.fs_hz
    sos = scipy.signal.butter(5, band_hz, btype="band", fs=fs, output="sos")
    truth = scipy.signal.sosfiltfilt(sos, result.truth)
    t = np.arange(truth.shape[-1]) / fs
    for est in result.traces:
        noise = scipy.signal.sosfiltfilt(sos, est) - truth
        ax1.plot(t, noise[0], color="tab:green", lw=0.3, alpha=0.6)
        ax2.plot(t, noise[1], color="tab:red", lw=0.3, alpha=0.6)
    ax1.plot(t, truth[0], color="tab:green", lw=0.9, label="vertical acceleration")
    ax2.plot(t, truth[1], color="tab:red", lw=0.9, label="transverse rotation rate")
    c = result.nominal_phase_velocity.get(tuple(band_hz))
    if c is not None:
        ax2.plot(
            t, truth[0] / c, color="tab:green", ls="--", lw=0.8, label=f"acceleration / {c:.0f} m/s"
        )
    ax1.set_ylabel("m/s^2")
    ax2.set_ylabel("rad/s")
    ax2.set_xlabel("time [s]")
    for ax in (ax1, ax2):
        ax.legend(fontsize="x-small", loc="upper right")
    ax1.set_title(
        f"{band_hz[0]:g}-{band_hz[1]:g} Hz, {fs:g} sps; thin: calibration noise of "
        f"{len(result.traces)} draws",
        fontsize="small",
    )
    return fig


def plot_layout_sensitivity(rows: Sequence[dict], *, ax: Axes | None = None) -> Axes:
    """Median transverse-rotation error of the calibration Monte Carlo for layout variants
    (one unstated quantity changed at a time), with the paper's 10 % marked."""
    ax = new_axes(ax, (8, 3.8))
    names = [r["variant"] for r in rows]
    y = np.arange(len(rows))
    for k, (band, colour) in enumerate((("10-20 Hz", "tab:blue"), ("30-40 Hz", "tab:orange"))):
        v = [100 * r["rotation_error"][band] if r["rotation_error"] else np.nan for r in rows]
        ax.barh(y + 0.2 * (k - 0.5) * 2, v, height=0.38, color=colour, label=band)
    ax.axvline(10.0, color="k", ls="--", lw=1, label="paper: about 10 %")
    ax.set_yticks(y, names, fontsize="small")
    ax.set_xscale("log")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    for k, r in enumerate(rows):
        if not r["rotation_error"]:
            ax.text(0.01, k, "singular transfer matrix", transform=ax.get_yaxis_transform(),
                    va="center", fontsize="x-small")  # fmt: skip
    ax.set_xlabel("median transverse-rotation RMS error [%]")
    ax.invert_yaxis()
    ax.legend(fontsize="x-small")
    return ax
