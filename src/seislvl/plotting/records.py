"""Figures of resonances measured in records (Sects. 3.3-3.4, Fig. 8): relative transfer
functions, PSDs with the picks, and resonance tracks.

Every function draws on ``ax`` (or a new figure when ``ax`` is None) and returns the Axes (or
the Figure for multi-panel plots).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from seislvl.canvas import new_figure
from seislvl.plotting.common import new_axes

__all__ = [
    "PHASE_MIN_COHERENCE",
    "plot_horizontal_psd",
    "plot_record",
    "plot_relative_transfer",
    "plot_track",
]

#: Least coherence at which :func:`plot_relative_transfer` draws the phase: below it the
#: phase is that of the noise (NaN, not drawn).
PHASE_MIN_COHERENCE = 0.5


def plot_relative_transfer(
    tf: object, picks: object | None = None, *, fig: Figure | None = None
) -> Figure:
    """Gain, phase and coherence of a measured reference -> test transfer function
    (:class:`seislvl.records.RelativeTransfer`), with the resonance picks.

    The phase is drawn only where the coherence of its component is at least
    :data:`PHASE_MIN_COHERENCE` (0.5): elsewhere it is NaN, not drawn, since there the
    phase of the noise fills the panel with +-180 deg wraps (above about 50 Hz in the lab
    records).  The threshold is drawn on the coherence panel and named in the phase
    panel's legend.

    Parameters
    ----------
    tf : RelativeTransfer
        The measured transfer function (:func:`seislvl.records.relative_transfer`).
    picks : ResonancePicks, optional
        Picks drawn as vertical lines.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (a new one when ``None``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    if fig is None:
        fig = new_figure((7, 7))
    ax_g, ax_p, ax_c = fig.subplots(3, 1, sharex=True)
    names = ("1 (X)", "2 (Y)", "Z")
    for i, name in enumerate(names):
        h = tf.h1[i, i]
        coherent = np.asarray(tf.coherence[i]) >= PHASE_MIN_COHERENCE
        ax_g.semilogy(tf.freq_hz, np.abs(h), lw=0.8, label=name)
        ax_p.plot(tf.freq_hz, np.where(coherent, np.degrees(np.angle(h)), np.nan), lw=0.6,
                  label=name)  # fmt: skip
        ax_c.plot(tf.freq_hz, tf.coherence[i], lw=0.6)
    ax_c.axhline(PHASE_MIN_COHERENCE, color="0.4", ls="--", lw=0.8,
                 label=f"{PHASE_MIN_COHERENCE:g}: phase shown above")  # fmt: skip
    if picks is not None:
        for i, f in enumerate(picks.freq_hz):
            for ax in (ax_g, ax_p, ax_c):
                label = "picked resonance" if i == 0 and ax is ax_g else None
                ax.axvline(f, color="k", ls=":", lw=0.8, label=label)
    ax_g.set_ylabel("gain |H1|")
    ax_g.legend(fontsize="small")
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_ylim(-190, 190)
    ax_p.set_yticks((-180, -90, 0, 90, 180))
    ax_p.legend(fontsize="x-small", title_fontsize="x-small", loc="lower left", ncols=3,
                title=f"phase drawn where coherence >= {PHASE_MIN_COHERENCE:g}")  # fmt: skip
    ax_c.set_ylabel("coherence")
    ax_c.set_ylim(0, 1.05)
    ax_c.legend(fontsize="x-small", loc="lower left")
    ax_c.set_xlabel("frequency [Hz]")
    for ax in (ax_g, ax_p, ax_c):
        ax.grid(True, alpha=0.3)
    return fig


def plot_horizontal_psd(
    psd: object,
    picks: object | None = None,
    *,
    segment_s: float | None = None,
    units: str | None = None,
    predicted_hz: Sequence[float] | None = None,
    ax: Axes | None = None,
) -> Axes:
    """PSDs of the test sensor's three components up to the Nyquist frequency, with the
    resonance picks and the model's predicted resonances.

    Parameters
    ----------
    psd : RecordPSD
        The PSDs (:func:`seislvl.records.record_psd`): the figure draws them, it computes
        nothing.  An :class:`obspy.Stream` is still taken (its PSDs computed by
        :func:`~seislvl.records.record_psd` with ``segment_s`` and ``units``) until the next
        release, with a :class:`~seislvl.errors.SeislvlDeprecationWarning`.
    picks : ResonancePicks, optional
        Picks drawn as vertical lines.
    segment_s, units
        Only with a Stream (deprecated): Welch segment [s] (default 20) and units of the
        samples (default ``"counts"``).
    predicted_hz
        The model's horizontal resonances: drawn as dashed lines when below the Nyquist
        frequency, else named in a note as out of this record's band (Sect. 6).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ConfigError
        For ``segment_s`` or ``units`` given with a RecordPSD (it holds its own).
    """
    import warnings

    from seislvl.errors import ConfigError, SeislvlDeprecationWarning
    from seislvl.records import RecordPSD, record_psd

    if not isinstance(psd, RecordPSD):
        warnings.warn(
            "plot_horizontal_psd(stream) is deprecated: pass "
            "seislvl.records.record_psd(stream, segment_s=..., units=...)",
            SeislvlDeprecationWarning,
            stacklevel=2,
        )
        psd = record_psd(
            psd,
            segment_s=20.0 if segment_s is None else segment_s,
            units="counts" if units is None else units,
        )
    else:
        for name, value in (("segment_s", segment_s), ("units", units)):
            if value is not None:
                raise ConfigError(name, value, "only with a Stream: a RecordPSD holds its own")
    ax = new_axes(ax)
    for p, ch in zip(psd.psd, psd.channels, strict=True):
        ax.semilogy(psd.freq_hz, p, lw=0.8, label=ch)
    units = psd.units
    for i, f0 in enumerate(getattr(picks, "freq_hz", ())):
        ax.axvline(f0, color="k", ls=":", lw=0.8, label="picked resonance" if i == 0 else None)
    nyq = psd.nyquist_hz
    if predicted_hz is not None:
        inside = [f0 for f0 in predicted_hz if f0 <= nyq]
        outside = [f0 for f0 in predicted_hz if f0 > nyq]
        for i, f0 in enumerate(inside):
            ax.axvline(f0, color="tab:red", ls="--", lw=1.0,
                       label="predicted LVL resonance" if i == 0 else None)  # fmt: skip
        if outside:
            ax.text(
                0.98, 0.95,
                "predicted LVL resonances "
                + "/".join(f"{f0:.1f}" for f0 in outside)
                + f" Hz:\nabove the Nyquist frequency ({nyq:g} Hz), not in this record",
                transform=ax.transAxes, ha="right", va="top", fontsize="small",
                color="tab:red",
            )  # fmt: skip
    ax.set_xlim(0, nyq)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"PSD [({units})^2/Hz]" if "/" in units else f"PSD [{units}^2/Hz]")
    ax.legend(fontsize="small", loc="lower left")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def plot_track(track: object, *, ax: Axes | None = None) -> Axes:
    """Resonance frequency against time (:class:`seislvl.records.ResonanceTrack`)."""
    ax = new_axes(ax)
    t0 = track.start_times[0]
    hours = np.array([(t - t0) / 3600.0 for t in track.start_times])
    for k, marker in ((0, "o"), (1, "s")):
        scatter = track.scatter_hz[k]
        spread = f"scatter {scatter:.2f} Hz" if np.isfinite(scatter) else "no scatter"
        ax.plot(hours, track.freq_hz[:, k], marker, ms=4, label=f"resonance {k + 1} ({spread})")
    picked = np.isfinite(track.freq_hz).any(axis=1)
    flagged = [fl for fl in getattr(track, "flags", ()) if fl]
    if not picked.any():  # nothing to draw: say why instead of empty axes
        reason = flagged[0] if flagged else "no picks"
        ax.text(0.5, 0.5, f"no window could be picked ({hours.size} windows)\n{reason}",
                transform=ax.transAxes, ha="center", va="center", wrap=True)  # fmt: skip
        ax.set_xlim(hours.min() - 0.5, hours.max() + 0.5)
    ax.set_xlabel(f"hours after {t0}")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax


def plot_record(stream: object, *, units: str = "counts", ax: Axes | None = None) -> Axes:
    """The three components of a record against time since its start.

    Parameters
    ----------
    stream : obspy.Stream
        Components 1/E/X, 2/N/Y and Z, one trace each.
    units : str, default "counts"
        Units of the samples, for the axis.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    DataError
        For records that cannot be used (:func:`seislvl.records.check_streams`).
    """
    from seislvl.records import check_streams

    data, _, fs = check_streams(stream)
    ax = new_axes(ax)
    t = np.arange(data.shape[1]) / fs
    channels = {tr.stats.channel[-1:].upper(): tr.stats.channel for tr in stream}  # type: ignore[attr-defined]
    for x, keys in zip(data, ("1EX", "2NY", "Z"), strict=True):
        label = next((channels[k] for k in keys if k in channels), keys[0])
        ax.plot(t, x, lw=0.5, label=label)
    start = stream[0].stats.starttime  # type: ignore[index]
    ax.set_xlabel(f"time since {start} [s]")
    ax.set_ylabel(units)
    ax.legend(fontsize="small", loc="upper right")
    ax.grid(True, alpha=0.3)
    return ax
