"""Resonances tracked over consecutive windows of a long record (Sect. 3.3.1: a 0.3 Hz
scatter over 42 hourly windows), in process or on Dask workers."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.defaults import PICK_BAND_HZ
from seislvl.errors import ConfigError, DataError
from seislvl.progress import progress_bar, show_progress
from seislvl.records.picking import pick_from_psd, pick_from_transfer
from seislvl.records.relative import relative_transfer
from seislvl.records.spectra import MIN_SEGMENTS_PSD, MIN_SEGMENTS_TRANSFER

__all__ = [
    "ResonanceTrack",
    "check_window",
    "track_resonances",
    "window_starts",
]


@dataclass(frozen=True)
class ResonanceTrack:
    """Resonance picks in consecutive windows of a long record.

    Attributes
    ----------
    start_times
        Window start times (ObsPy ``UTCDateTime``), one per window.
    freq_hz, direction_deg
        (n_windows, 2) picks; NaN where a window could not be picked.
    method
        ``"transfer"`` (with a reference) or ``"psd"``.
    flags
        One message per window: empty when picked, else why not (gap, dead channel, ...).
    untracked_s
        The end of the record after the last whole window [s]: not tracked (the whole
        record's picks include it).
    """

    start_times: tuple[Any, ...]
    freq_hz: NDArray[np.float64]
    direction_deg: NDArray[np.float64]
    method: str
    flags: tuple[str, ...]
    untracked_s: float = 0.0

    @property
    def scatter_hz(self) -> NDArray[np.float64]:
        """Standard deviation of each resonance over the picked windows, (2,); NaN where
        fewer than two windows were picked."""
        ok = np.isfinite(self.freq_hz)
        out = np.full(self.freq_hz.shape[1], np.nan)
        for k in range(out.size):
            if ok[:, k].sum() >= 2:
                out[k] = float(np.std(self.freq_hz[ok[:, k], k]))
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (the command line's ``track``; NaN as null)."""

        def clean(a: NDArray) -> list:
            return np.where(np.isnan(a), None, a).tolist()

        return {
            "start_times": [str(t) for t in self.start_times],
            "freq_hz": clean(self.freq_hz),
            "scatter_hz": clean(self.scatter_hz),
            "flags": list(self.flags),
            "untracked_s": self.untracked_s,
        }

    def format_text(self) -> str:
        """One line: the windows, how many are flagged, and the scatter."""
        n_bad = sum(1 for fl in self.flags if fl)
        spread = (
            "scatter " + "/".join(f"{x:.2f}" for x in self.scatter_hz) + " Hz"
            if np.all(np.isfinite(self.scatter_hz))
            else "scatter n/a (fewer than two windows picked)"
        )
        return (
            f"{len(self.start_times)} windows ({n_bad} flagged, set to NaN; {self.method} "
            f"picks): {spread}"
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """Frequency against time (:func:`seislvl.plotting.plot_track`); returns the Plot."""
        from seislvl.plotting import plot_track

        return plot_track(self, ax=ax)


def window_starts(t0: Any, t1: Any, window_s: float) -> list[Any]:
    """Start times of the whole windows of ``window_s`` seconds from ``t0`` to ``t1`` (the
    end of the last sample).

    Parameters
    ----------
    t0, t1 : obspy.UTCDateTime
        Start of the record and end of its last sample.
    window_s : float
        Window length [s].

    Returns
    -------
    list of obspy.UTCDateTime
        The start of each whole window.

    Raises
    ------
    ConfigError
        If ``window_s`` is not positive or longer than the record.
    """
    if not (math.isfinite(window_s) and window_s > 0):
        raise ConfigError("window_s", window_s, "> 0")
    starts, t = [], t0
    while t + window_s <= t1 + 1e-6:
        starts.append(t)
        t += window_s
    if not starts:
        raise ConfigError("window_s", window_s, f"<= the record length ({t1 - t0:g} s)")
    return starts


def _pick_window(
    window: tuple[Any, Any | None],
    segment_s: float,
    band_hz: tuple[float, float],
    rotation_deg: float | None = None,
) -> tuple[NDArray, NDArray, str]:
    """Picks of one (test, reference or None) window, or NaN and the reason."""
    test, reference = window
    try:
        if reference is None:
            p = pick_from_psd(test, segment_s=segment_s, band_hz=band_hz)
        else:
            tf = relative_transfer(test, reference, segment_s=segment_s, rotation_deg=rotation_deg)
            p = pick_from_transfer(tf, band_hz=band_hz)
    except DataError as exc:
        return np.full(2, np.nan), np.full(2, np.nan), str(exc)
    if p.flagged:  # a band-edge or weak pick is not a measurement
        return np.full(2, np.nan), np.full(2, np.nan), f"flagged picks ({p.flag_text()})"
    return p.freq_hz, p.direction_deg, ""


def check_window(window_s: float, segment_s: float, *, reference: bool) -> None:
    """Refuse a tracking window that cannot hold the Welch segments a pick needs
    (:data:`~seislvl.records.spectra.MIN_SEGMENTS_TRANSFER` with a reference,
    :data:`~seislvl.records.spectra.MIN_SEGMENTS_PSD` without): every window of it would only
    be flagged, and a long record would be cut into millions of them.

    Raises
    ------
    ConfigError
        For a window that is not finite and positive, or is shorter than the segments.
    """
    minimum = MIN_SEGMENTS_TRANSFER if reference else MIN_SEGMENTS_PSD
    need = (minimum + 1) * segment_s / 2
    if not (math.isfinite(window_s) and window_s >= need):
        raise ConfigError(
            "window_s",
            window_s,
            f">= {need:g} s ({minimum} half-overlapping Welch segments of {segment_s:g} s), "
            "or 0 for no tracking",
        )


def track_resonances(
    test: Any,
    reference: Any | None = None,
    *,
    window_s: float = 3600.0,
    segment_s: float = 20.0,
    band_hz: tuple[float, float] = PICK_BAND_HZ,
    progress: bool | None = None,
    dask: str | Any | None = None,
    rotation_deg: float | None = None,
) -> ResonanceTrack:
    """Pick the resonances in consecutive windows of a long record (Sect. 3.3.1: 0.3 Hz
    scatter over 42 hourly windows).

    A window that cannot be picked (a gap, a dead or clipped channel, no coherent band) or
    whose picks are flagged (at a band edge, low prominence or coherence, see
    :class:`~seislvl.records.ResonancePicks`) gets NaN and the reason, never a silent
    number.

    Parameters
    ----------
    test, reference
        ObsPy Streams; without a reference the windows are picked from the test PSDs.
    window_s, segment_s
        Window and Welch segment lengths [s].
    band_hz
        Band of the picks [Hz].
    progress
        Show a progress bar (default: when stderr is a terminal).
    dask
        Run the windows on Dask workers (``"local"`` or a scheduler address), with the same
        result.
    rotation_deg
        With a reference: the test sensor's rotation [deg] found on the whole record, applied
        to every window (:func:`~seislvl.records.relative_transfer`); default: each window
        finds its own.  :func:`~seislvl.records.analyse_records` passes the whole record's,
        as the record read from disk uses it, so that both give the same track.

    Raises
    ------
    ConfigError
        For a non-positive or too long window, or a band that is not ``0 < low < high``.
    """
    check_window(window_s, segment_s, reference=reference is not None)
    if not (0 < band_hz[0] < band_hz[1]):  # else every window would only be flagged
        raise ConfigError("band_hz", band_hz, "0 < low < high")
    t0 = max(tr.stats.starttime for tr in test)
    t1 = min(tr.stats.endtime for tr in test) + test[0].stats.delta  # end of the last sample
    starts = window_starts(t0, t1, window_s)

    def cut(st: Any, s: Any) -> Any:
        return st.slice(s, s + window_s - 0.5 * st[0].stats.delta, nearest_sample=False)

    windows = [(cut(test, s), None if reference is None else cut(reference, s)) for s in starts]
    progress = show_progress(progress)
    results = []
    if dask is None:
        for w in progress_bar(windows, progress=progress, desc="windows"):
            results.append(_pick_window(w, segment_s, band_hz, rotation_deg))
    else:
        from seislvl.scale import dask_client

        with dask_client(dask) as client:
            data = client.scatter(windows)  # ship the samples once, not inside the graph
            futures = [
                client.submit(_pick_window, w, segment_s, band_hz, rotation_deg, pure=False)
                for w in data
            ]
            results = client.gather(futures)
    return ResonanceTrack(
        tuple(starts),
        np.array([r[0] for r in results]),
        np.array([r[1] for r in results]),
        "psd" if reference is None else "transfer",
        tuple(r[2] for r in results),
        max(0.0, float(t1 - (starts[-1] + window_s))),
    )
