"""A long record without a reference, read window by window from disk (bounded memory).

:func:`psd_from_file` is the PSD-only analysis (Sect. 3.4: the resonances read from the test
sensor's horizontal PSDs) of a record file too long to hold: each window is read by time
span (ObsPy), picked on its own for the track (:func:`~seislvl.records.pick_from_psd`, as
:func:`~seislvl.records.track_resonances` picks the windows of a record in memory) and
reduced to the 3 x 3 Welch cross-spectral matrix of its share of the record's continuous
segments (:func:`~seislvl.records.spectra.window_share`); the whole record's PSDs and picks
come from those matrices averaged with their segment counts, as the reference path does
(:func:`~seislvl.records.relative_transfer_from_files`): the numbers of the record read at
once, to round-off.  Memory grows with one window.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.defaults import PICK_BAND_HZ
from seislvl.errors import DataError
from seislvl.records.files import record_span
from seislvl.records.picking import pick_from_psd, pick_from_psd_spectra
from seislvl.records.picks import ResonancePicks
from seislvl.records.psd import RecordPSD, psd_channels
from seislvl.records.spectra import (
    MIN_SEGMENTS_PSD,
    SUB_WINDOWS,
    unit_scale,
    welch_cross_spectra,
    welch_length,
    welch_segments,
    window_share,
)
from seislvl.records.streams import check_streams
from seislvl.records.tracking import ResonanceTrack, check_window, window_starts

__all__ = ["WindowedPSD", "psd_from_file"]


@dataclass(frozen=True)
class WindowedPSD:
    """:func:`psd_from_file`: the whole record's PSDs and picks, and each window's picks.

    Attributes
    ----------
    psd
        The whole record's PSDs (the windows' Welch estimates averaged with their segment
        counts).
    picks
        The two resonances from the averaged horizontal spectra, their scatter from
        :data:`~seislvl.records.spectra.SUB_WINDOWS` groups of windows (``None`` when not
        picked: ``band_hz=None``).
    track
        Each window's picks (NaN and the reason where a window was left out or its picks
        were flagged; ``None`` when not picked).
    n_segments
        Welch segments averaged over the record.
    """

    psd: RecordPSD
    picks: ResonancePicks | None
    track: ResonanceTrack | None
    n_segments: int


def psd_from_file(
    test_path: str,
    *,
    window_s: float = 3600.0,
    segment_s: float = 20.0,
    band_hz: tuple[float, float] | None = PICK_BAND_HZ,
    units: str = "counts",
) -> WindowedPSD:
    """The PSD-only analysis of a long record file, read one window at a time.

    Parameters
    ----------
    test_path : str
        MiniSEED (or any ObsPy-readable) file of the test sensor, components 1/E/X, 2/N/Y
        and Z.
    window_s : float, default 3600.0
        Window read at a time, and tracked [s].
    segment_s : float, default 20.0
        Welch segment [s].
    band_hz : tuple of float or None, default (20.0, 60.0)
        Band of the picks [Hz]; None for the PSDs alone (no picks, no track).
    units : str, default "counts"
        Units of the samples, kept with the PSDs.

    Returns
    -------
    WindowedPSD
        The whole record's PSDs and picks, and the track.

    Raises
    ------
    ConfigError
        For a window that cannot hold the Welch segments, or a band outside the record's
        frequencies.
    DataError
        If the file cannot be read, or no window can be used.

    Notes
    -----
    A window's spectra take the segments that start in it (the last window's, those to the
    record's end), so the averaged estimate has every segment of the record read at once;
    where the samples just after a window cannot be used (a gap, a fault) it keeps its own.
    The track's windows are picked exactly as :func:`~seislvl.records.track_resonances`
    picks the same windows of the record in memory.
    """
    import obspy

    check_window(window_s, segment_s, reference=False)
    t0, t1, fs_head = record_span(test_path)
    starts = window_starts(t0, t1, window_s)
    delta = 1.0 / fs_head
    n_window, nperseg = round(window_s * fs_head), round(segment_s * fs_head)
    spectra: list[tuple[NDArray[np.complex128], int] | None] = []
    freq, direc, flags = [], [], []
    scale, f, fs, channels = None, None, fs_head, None
    for w, s0 in enumerate(starts):
        last = w == len(starts) - 1  # its share runs to the record's end
        spec, why, picked = None, "", None
        try:
            read = obspy.read(
                str(test_path), starttime=s0,
                endtime=t1 if last else s0 + window_s + (nperseg - 0.5) * delta,
                nearest_sample=False,
            )  # fmt: skip
        except Exception as exc:  # ObsPy raises many types for unreadable files
            why = f"unreadable ({exc})"
        else:
            st = read.slice(s0, s0 + window_s - 0.5 * delta, nearest_sample=False)
            try:
                x, _, fs = check_streams(st)
                welch_length(x.shape[1], fs, segment_s, MIN_SEGMENTS_PSD, "a PSD pick")
                if band_hz is not None:
                    picked = pick_from_psd(st, segment_s=segment_s, band_hz=band_hz)
            except DataError as exc:
                why = str(exc)
            else:
                x = _share(read, x, w * n_window, n_window, nperseg, last)
                if scale is None:  # one exact scale for every window (see unit_scale)
                    scale, channels = unit_scale(x), psd_channels(st)
                f, s = welch_cross_spectra(x * scale, x * scale, fs, nperseg)
                spec = (s, welch_segments(x.shape[1], nperseg))
                if picked is not None and picked.flagged:  # not a measurement
                    why, picked = f"flagged picks ({picked.flag_text()})", None
        spectra.append(spec)
        flags.append(why)
        freq.append(np.full(2, np.nan) if picked is None else picked.freq_hz)
        direc.append(np.full(2, np.nan) if picked is None else picked.direction_deg)
    good = [sp for sp in spectra if sp is not None]
    if not good or scale is None or f is None or channels is None:
        raise DataError("record", flags[0], "at least one usable window")

    def average(parts: list[tuple[NDArray[np.complex128], int]]) -> NDArray[np.complex128]:
        n = sum(k for _, k in parts)
        return sum(s * k for s, k in parts) / n  # type: ignore[return-value]

    whole = average(good)
    picks, track = None, None
    if band_hz is not None:
        k = min(SUB_WINDOWS, len(good))
        groups = [good[j * len(good) // k : (j + 1) * len(good) // k] for j in range(k)]
        parts = [average(g)[:2, :2] for g in groups] if k >= 2 else []
        picks = pick_from_psd_spectra(
            f, whole[:2, :2], fs_hz=fs, band_hz=band_hz, parts=parts, scale=scale
        )
        untracked = max(0.0, float(t1 - (starts[-1] + window_s)))
        track = ResonanceTrack(
            tuple(starts), np.array(freq), np.array(direc), "psd", tuple(flags), untracked
        )
    with np.errstate(over="ignore"):  # a PSD beyond float range is inf, not an error
        p = np.real(np.einsum("iif->if", whole)) * (1 / scale) * (1 / scale)
    psd = RecordPSD(f, p, channels, str(units), float(segment_s), float(fs))
    return WindowedPSD(psd, picks, track, sum(k for _, k in good))


def _share(
    read: Any, window: NDArray, start: int, n_window: int, nperseg: int, last: bool
) -> NDArray:
    """The window's share of the record's continuous Welch segments
    (:func:`~seislvl.records.spectra.window_share`) from the samples read past its end; the
    window's own samples where those cannot be used (a gap or fault just after it)."""
    try:
        x, _, _ = check_streams(read)
    except DataError:
        x = window
    n = x.shape[1] if last else n_window
    return x[:, window_share(start, n, x.shape[1], nperseg)]
