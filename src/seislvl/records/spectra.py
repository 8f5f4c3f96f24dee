"""Welch cross-spectral matrices of test and reference records (Sect. 3.3).

The estimates of the LVL transfer function and the PSD picks are built on SciPy's Welch
cross-spectra (Hann window, half overlap, mean of the segments):

* :func:`welch_length` checks that a record holds enough segments for the estimate and
  names the length it would need;
* :func:`welch_cross_spectra` is ``scipy.signal.csd`` of every pair of components, computed
  over chunks of :data:`SEGMENTS_PER_CHUNK` segments so that memory does not grow with the
  record's length;
* :class:`CrossSpectra` holds the 3 x 3 matrices ``S_rr``, ``S_rt``, ``S_tt`` of one record
  (or one window), and is averaged over windows with their segment counts and turned with
  the test sensor.

The samples are brought near unit scale by an exact power of two (:func:`unit_scale`)
before any spectrum, so records scaled by 1e-200 or 1e200 neither underflow nor overflow.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.signal
from numpy.typing import NDArray

from seislvl.errors import ConfigError, DataError
from seislvl.frames import rotation_about_vertical

__all__ = [
    "MIN_SEGMENTS_PSD",
    "MIN_SEGMENTS_TRANSFER",
    "SEGMENTS_PER_CHUNK",
    "SUB_WINDOWS",
    "CrossSpectra",
    "cross_spectra",
    "unit_scale",
    "welch_cross_spectra",
    "welch_length",
    "welch_segments",
    "window_share",
]

#: Welch segments a transfer-function estimate needs (3 x 3 cross-spectral matrices and their
#: coherence): with fewer the matrix S_rr is singular or the coherence is meaningless.
MIN_SEGMENTS_TRANSFER = 8
#: Segments a PSD pick needs.
MIN_SEGMENTS_PSD = 4
#: Sub-windows whose picks' scatter enters the stated uncertainty (when the record is long
#: enough for each to hold the minimum number of segments).
SUB_WINDOWS = 4
#: Welch segments per chunk of :func:`welch_cross_spectra` (bounds the memory of long
#: records).
SEGMENTS_PER_CHUNK = 128


def unit_scale(x: NDArray) -> float:
    """A power of two that brings the largest sample near 1.

    Spectra of records scaled by 1e-200 or 1e200 then neither underflow nor overflow, and
    the scale is exact (undone without round-off).  1 for an all-zero or non-finite array.
    """
    m = float(np.max(np.abs(x)))
    return 2.0 ** -math.frexp(m)[1] if m > 0 and math.isfinite(m) else 1.0


def welch_segments(n: int, nperseg: int) -> int:
    """Number of half-overlapping Welch segments of ``nperseg`` samples in ``n`` samples."""
    return max(0, (n - nperseg) // (nperseg // 2) + 1) if n >= nperseg else 0


def window_share(start: int, n_window: int, n_read: int, nperseg: int) -> slice:
    """The samples of one window that hold its share of a continuous record's Welch segments.

    The record's segments start every ``hop = nperseg - nperseg // 2`` samples from its first
    (:func:`welch_cross_spectra`); a window's share is those that start inside it, read into
    the next window where they straddle the boundary.  Estimated window by window on these
    slices and averaged with their segment counts, the spectra are the whole record's.

    Parameters
    ----------
    start : int
        Index of the window's first sample in the record.
    n_window : int
        Samples in the window.
    n_read : int
        Samples read from ``start`` (the window and up to ``nperseg`` beyond it).
    nperseg : int
        Samples per Welch segment.

    Returns
    -------
    slice
        Of the samples read: from the first segment starting in the window to the end of the
        last; empty when no whole segment starts in it.
    """
    hop = nperseg - nperseg // 2
    first = -(-start // hop) * hop - start  # the first segment start at or after ``start``
    last = min(n_window - 1, n_read - nperseg)  # a segment starting here still ends in time
    if last < first:
        return slice(first, first)
    return slice(first, first + (last - first) // hop * hop + nperseg)


def welch_length(n: int, fs: float, segment_s: float, minimum: int, what: str) -> int:
    """Samples per Welch segment, after checking that ``n`` samples hold ``minimum``
    segments (half overlap).

    Parameters
    ----------
    n, fs
        Samples in the record and its rate [Hz].
    segment_s
        Segment length [s].
    minimum
        Segments the estimate needs (:data:`MIN_SEGMENTS_TRANSFER`, :data:`MIN_SEGMENTS_PSD`).
    what
        The estimate, in words, for the error.

    Raises
    ------
    ConfigError
        For a segment outside 16 samples to the record's length.
    DataError
        For a record too short for ``minimum`` segments; the message names the length the
        estimate needs.
    """
    nperseg = round(segment_s * fs)
    if nperseg < 16 or nperseg > n:
        raise ConfigError("segment_s", segment_s, f"16 samples to the record length ({n / fs:g} s)")
    n_seg = welch_segments(n, nperseg)
    if n_seg < minimum:
        raise DataError(
            "record length",
            f"{n / fs:g} s ({n_seg} Welch segments of {segment_s:g} s)",
            f">= {(minimum + 1) * segment_s / 2:g} s for {what} ({minimum} segments), "
            "or shorter Welch segments (segment_s)",
        )
    return nperseg


def welch_cross_spectra(
    x: NDArray, y: NDArray, fs: float, nperseg: int
) -> tuple[NDArray[np.float64], NDArray[np.complex128]]:
    """Cross-spectral matrix ``S[i, j] = csd(x_i, y_j)``, (n_x, n_y, n_freq), and its
    frequencies.

    SciPy's Welch estimate (Hann window, half overlap, mean of the segments), computed over
    chunks of :data:`SEGMENTS_PER_CHUNK` segments and averaged with their counts: the same
    number as one call on the whole record, in memory that does not grow with its length.

    Parameters
    ----------
    x, y : ndarray of float
        (n_x, n) and (n_y, n) records.
    fs : float
        Their sampling rate [Hz].
    nperseg : int
        Samples per Welch segment.

    Returns
    -------
    f, s : ndarray
        (n_freq,) frequencies [Hz] and the (n_x, n_y, n_freq) cross-spectral densities
        [units^2/Hz].
    """
    n = x.shape[-1]
    hop = nperseg - nperseg // 2
    n_seg = (n - nperseg) // hop + 1
    total, f = None, None
    for k0 in range(0, n_seg, SEGMENTS_PER_CHUNK):
        k = min(SEGMENTS_PER_CHUNK, n_seg - k0)
        i0, i1 = k0 * hop, (k0 + k - 1) * hop + nperseg
        f, s = scipy.signal.csd(
            x[:, None, i0:i1], y[None, :, i0:i1], fs=fs, nperseg=nperseg, axis=-1
        )
        total = s * k if total is None else total + s * k
    return f, total / n_seg


@dataclass(frozen=True)
class CrossSpectra:
    """Welch cross-spectral matrices of a test record ``t`` and a reference ``r``.

    Attributes
    ----------
    freq_hz
        (n_freq,).
    s_rr, s_rt, s_tt
        (3, 3, n_freq) complex: ``E[R_i* R_j]``, ``E[R_i* T_j]`` (reference index first) and
        ``E[T_i* T_j]``.
    n_segments
        Welch segments averaged.
    fs_hz
        Sampling rate of the records.
    """

    freq_hz: NDArray[np.float64]
    s_rr: NDArray[np.complex128]
    s_rt: NDArray[np.complex128]
    s_tt: NDArray[np.complex128]
    n_segments: int
    fs_hz: float

    @property
    def s_tr(self) -> NDArray[np.complex128]:
        """``E[T_i* R_j]``, (3, 3, n_freq): the conjugate transpose of ``s_rt``."""
        return np.conj(np.transpose(self.s_rt, (1, 0, 2)))

    def rotated(self, angle_deg: float) -> CrossSpectra:
        """The spectra with the test horizontals turned by ``angle_deg`` as
        :func:`seislvl.records.turn_horizontal` turns the samples (``t' = R t``:
        ``S_tt -> R S_tt R^T``, ``S_rt -> S_rt R^T``)."""
        rot = rotation_about_vertical(angle_deg)
        tt = np.einsum("ij,jkf,lk->ilf", rot, self.s_tt, rot)
        rt = np.einsum("jkf,lk->jlf", self.s_rt, rot)
        return CrossSpectra(self.freq_hz, self.s_rr, rt, tt, self.n_segments, self.fs_hz)

    @staticmethod
    def average(parts: Sequence[CrossSpectra]) -> CrossSpectra:
        """The mean of the spectra of several windows, weighted by their segment counts
        (the estimate of the windows taken together).

        Raises
        ------
        ConfigError
            For no part.
        """
        if not parts:
            raise DataError("spectra", 0, "at least one window")
        n = sum(p.n_segments for p in parts)
        rr, rt, tt = (sum(getattr(p, m) * p.n_segments for p in parts) / n
                      for m in ("s_rr", "s_rt", "s_tt"))  # fmt: skip
        return CrossSpectra(parts[0].freq_hz, rr, rt, tt, n, parts[0].fs_hz)


def cross_spectra(t: NDArray, r: NDArray, fs: float, nperseg: int) -> CrossSpectra:
    """The :class:`CrossSpectra` of (3, n) test and reference arrays (Welch segments of
    ``nperseg`` samples).

    Parameters
    ----------
    t, r : ndarray of float
        (3, n) test and reference records, components 1, 2, Z.
    fs : float
        Their sampling rate [Hz].
    nperseg : int
        Samples per Welch segment.

    Returns
    -------
    CrossSpectra
        The test, cross and reference spectral matrices and their segment count.
    """
    f, s_rr = welch_cross_spectra(r, r, fs, nperseg)
    _, s_rt = welch_cross_spectra(r, t, fs, nperseg)  # (ref, test, f): E[R* T]
    _, s_tt = welch_cross_spectra(t, t, fs, nperseg)
    return CrossSpectra(f, s_rr, s_rt, s_tt, welch_segments(t.shape[1], nperseg), float(fs))
