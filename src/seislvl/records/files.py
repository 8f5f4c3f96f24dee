"""Long records read window by window from disk (bounded memory).

:func:`relative_transfer_from_files` is :func:`~seislvl.records.relative_transfer` of a test
and a reference file read one window at a time (ObsPy, by time span): each window is
checked and reduced to its 3 x 3 Welch cross-spectral matrices, and the whole record's
estimate averages them with their segment counts, so memory grows with one window and time
linearly with the record.  A faulty window is left out with its reason.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from seislvl.canvas import Plot, returns_plot
from seislvl.defaults import PICK_BAND_HZ
from seislvl.errors import DataError
from seislvl.records.picking import pick_from_transfer
from seislvl.records.relative import (
    ALIGNMENT_BAND_HZ,
    RelativeTransfer,
    angle_from_spectra,
    spectra_with_parts,
    transfer_from_spectra,
)
from seislvl.records.spectra import (
    MIN_SEGMENTS_TRANSFER,
    SUB_WINDOWS,
    CrossSpectra,
    cross_spectra,
    unit_scale,
    welch_length,
    window_share,
)
from seislvl.records.streams import check_streams
from seislvl.records.tracking import ResonanceTrack, check_window, window_starts

__all__ = ["WindowedTransfer", "record_span", "relative_transfer_from_files"]


@dataclass(frozen=True)
class WindowedTransfer:
    """:func:`relative_transfer_from_files`: the whole record and each window.

    Attributes
    ----------
    transfer
        The whole record's estimate (the windows' cross-spectra averaged with their segment
        counts, after one alignment of the test sensor); its ``parts`` are four groups of
        windows, for the scatter of the picks.
    angle_deg
        The test sensor's rotation found on the whole record.
    start_times
        Start of each window.
    windows
        Per window: its estimate (aligned with the whole record's angle), or ``None``.
    flags
        Per window: empty, or why it was left out (gap, dead channel, ...).
    untracked_s
        The end of the record after the last whole window [s] (in the whole-record
        estimate, not in the track).
    """

    transfer: RelativeTransfer
    angle_deg: float
    start_times: tuple[Any, ...]
    windows: tuple[RelativeTransfer | None, ...]
    flags: tuple[str, ...]
    untracked_s: float = 0.0

    def track(
        self, *, band_hz: tuple[float, float] = PICK_BAND_HZ, min_coherence: float = 0.5
    ) -> ResonanceTrack:
        """Picks in each window; faulty windows and flagged picks get NaN and the reason."""
        freq, direc, flags = [], [], []
        for w, flag in zip(self.windows, self.flags, strict=True):
            p, why = None, flag
            if w is not None:
                try:
                    p = pick_from_transfer(w, band_hz=band_hz, min_coherence=min_coherence)
                except DataError as exc:
                    why = str(exc)
                else:
                    why = "" if p.reliable else f"flagged picks ({p.flag_text()})"
            ok = p is not None and p.reliable
            freq.append(p.freq_hz if ok else np.full(2, np.nan))
            direc.append(p.direction_deg if ok else np.full(2, np.nan))
            flags.append(why)
        return ResonanceTrack(
            self.start_times, np.array(freq), np.array(direc), "transfer", tuple(flags),
            self.untracked_s,
        )  # fmt: skip

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: the rotation, the windows and why any was left out."""
        return {
            "rotation_deg": self.angle_deg,
            "start_times": [str(t) for t in self.start_times],
            "windows_used": sum(1 for w in self.windows if w is not None),
            "flags": list(self.flags),
            "n_segments": self.transfer.n_segments,
        }

    def format_text(self) -> str:
        """Two lines: the windows read and left out, and the test sensor's rotation."""
        used = sum(1 for w in self.windows if w is not None)
        left = [f"{t}: {fl}" for t, fl in zip(self.start_times, self.flags, strict=True) if fl]
        head = f"{len(self.windows)} windows read from disk, {used} used"
        if left:
            head += "; left out: " + "; ".join(left)
        return head + f"\ntest sensor rotated {self.angle_deg:.2f} deg from the reference"

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None, *, band_hz: tuple[float, float] = PICK_BAND_HZ) -> Plot:
        """The picks of each window against time (:meth:`track`, drawn by
        :func:`seislvl.plotting.plot_track`); returns the Plot."""
        return self.track(band_hz=band_hz).plot(ax=ax)


def record_span(path: str) -> tuple[Any, Any, float]:
    """Start, end (after the last sample) and sampling rate of a record file, from its
    headers only.

    Raises
    ------
    DataError
        If the file is missing, not a regular file, or ObsPy cannot read it.
    """
    import obspy

    from seislvl.io_safe import check_input_file

    check_input_file(path, "record")  # a missing file, a FIFO: said as such
    try:
        head = obspy.read(str(path), headonly=True)
    except Exception as exc:  # ObsPy raises many types for unreadable files
        reason = " ".join(str(exc).split())[:200]
        raise DataError("record", str(path), f"a file ObsPy reads ({reason})") from None
    t0 = min(tr.stats.starttime for tr in head)
    t1 = max(tr.stats.endtime for tr in head) + head[0].stats.delta
    return t0, t1, float(head[0].stats.sampling_rate)


def relative_transfer_from_files(
    test_path: str,
    reference_path: str,
    *,
    window_s: float = 3600.0,
    segment_s: float = 20.0,
    align: bool = True,
) -> WindowedTransfer:
    """:func:`~seislvl.records.relative_transfer` of a long record read window by window
    from disk.

    Each window is read by time span (ObsPy), checked
    (:func:`~seislvl.records.check_streams`) and reduced to its 3 x 3 Welch cross-spectral
    matrices of its share of the record's continuous Welch segments (those that start in
    it, read into the next window where they straddle the boundary,
    :func:`~seislvl.records.spectra.window_share`); the whole record's estimate averages
    them with their segment counts, so it is the estimate of the record read at once (to
    round-off), while memory grows with one window, not with the record, and time linearly
    with it.  The
    test sensor's rotation is found once from the summed spectra and applied to them
    (``S_tt -> R S_tt R^T``, ``S_rt -> S_rt R^T``).  A faulty window (a gap, a dead or
    clipped channel, a mismatch) is left out with its reason, and the rest goes on.

    Parameters
    ----------
    test_path, reference_path : str
        MiniSEED (or any ObsPy-readable) files of the test and the reference sensor.
    window_s : float, default 3600.0
        Window read at a time [s].
    segment_s : float, default 20.0
        Welch segment [s].
    align : bool, default True
        Find and undo the test sensor's rotation about the vertical.

    Returns
    -------
    WindowedTransfer
        The whole record's transfer function, the windows' and the rotation [deg].

    Raises
    ------
    ConfigError
        If no window can be used, or the window is not positive or longer than the record.
    DataError
        If the test file cannot be read.
    """
    import obspy

    check_window(window_s, segment_s, reference=True)
    t0, t1, fs_head = record_span(test_path)
    starts = window_starts(t0, t1, window_s)
    delta = 1.0 / fs_head
    n_window, nperseg_head = round(window_s * fs_head), round(segment_s * fs_head)
    spectra: list[CrossSpectra | None] = []  # each window's share of the record's segments
    own: list[tuple[CrossSpectra, tuple[CrossSpectra, ...]] | None] = []  # its own, and parts
    flags: list[str] = []
    scale: tuple[float, float] | None = None
    for w, s0 in enumerate(starts):
        last = w == len(starts) - 1  # its share runs to the record's end
        end = t1 if last else s0 + window_s + (nperseg_head - 0.5) * delta
        try:
            tr_ = obspy.read(str(test_path), starttime=s0, endtime=end, nearest_sample=False)
            rr_ = obspy.read(str(reference_path), starttime=s0, endtime=end, nearest_sample=False)
        except Exception as exc:  # ObsPy raises many types for unreadable files
            spectra.append(None)
            own.append(None)
            flags.append(f"unreadable ({exc})")
            continue
        s1 = s0 + window_s - 0.5 * delta
        tw = tr_.slice(s0, s1, nearest_sample=False)
        rw = rr_.slice(s0, s1, nearest_sample=False)
        try:
            x, y, fs = check_streams(tw, rw)
            nperseg = welch_length(
                x.shape[1], fs, segment_s, MIN_SEGMENTS_TRANSFER, "a transfer function"
            )
        except DataError as exc:
            spectra.append(None)
            own.append(None)
            flags.append(str(exc))
            continue
        try:  # the window's share of the record's continuous segments (window_share)
            xe, ye, _ = check_streams(tr_, rr_)
        except DataError:  # a fault just after the window: its own samples
            xe, ye = x, y
        share = window_share(w * n_window, xe.shape[1] if last else n_window, xe.shape[1], nperseg)
        if scale is None:  # one exact scale for every window (see unit_scale)
            scale = (unit_scale(x), unit_scale(y))
        xs, ys = xe[:, share] * scale[0], ye[:, share] * scale[1]
        spectra.append(cross_spectra(xs, ys, fs, nperseg))
        own.append(spectra_with_parts(x * scale[0], y * scale[1], fs, nperseg))
        flags.append("")
    good = [sp for sp in spectra if sp is not None]
    if not good or scale is None:
        raise DataError("record", flags[0], "at least one usable window")
    whole = CrossSpectra.average(good)
    angle = 0.0
    if align:
        angle = angle_from_spectra(
            whole.freq_hz,
            whole.s_tt[:2, :2],
            whole.s_tr[:2, :2],
            whole.s_rr[:2, :2],
            whole.fs_hz,
            ALIGNMENT_BAND_HZ,
        )
    g = scale[1] / scale[0]

    def finish(sp: CrossSpectra) -> RelativeTransfer:
        return transfer_from_spectra(sp.rotated(angle), g)

    def finish_own(sp: tuple[CrossSpectra, tuple[CrossSpectra, ...]]) -> RelativeTransfer:
        return replace(finish(sp[0]), parts=tuple(finish(p) for p in sp[1]), rotation_deg=angle)

    # each window as relative_transfer estimates it alone, turned by the whole record's angle
    windows = tuple(None if sp is None else finish_own(sp) for sp in own)
    k = min(SUB_WINDOWS, len(good))
    groups = [good[j * len(good) // k : (j + 1) * len(good) // k] for j in range(k)]
    parts = tuple(finish(CrossSpectra.average(grp)) for grp in groups) if k >= 2 else ()
    transfer = replace(finish(whole), parts=parts)
    untracked = max(0.0, float(t1 - (starts[-1] + window_s)))
    return WindowedTransfer(transfer, angle, tuple(starts), windows, tuple(flags), untracked)
