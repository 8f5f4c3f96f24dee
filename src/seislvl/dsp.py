"""Filtering in the frequency domain, without wrap-around: the one FFT helper of the package.

Every filter, derivative, integral and transfer function applied to a record goes through
:func:`fft_apply`: the record is zero-padded to at least twice its length
(:func:`padded_length`, a fast length from ``scipy.fft.next_fast_len``) so that the product
of spectra is a linear, not a circular, convolution over the samples that are kept, then
trimmed back.  A response whose impulse response is longer than the record still reaches
past the end of the padding; such filters should be given a longer record, not a shorter
pad.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.fft
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError

__all__ = ["derivative", "fft_apply", "integrate", "padded_length", "rfft_grid"]


def padded_length(n: int) -> int:
    """FFT length for a record of ``n`` samples: a fast length >= ``2 n``.

    Raises
    ------
    ConfigError
        For ``n < 1``.
    """
    if not (isinstance(n, int | np.integer) and n >= 1):
        raise ConfigError("n", n, "an integer >= 1")
    return int(scipy.fft.next_fast_len(2 * int(n), real=True))


def rfft_grid(n: int, fs_hz: float) -> tuple[int, NDArray[np.float64]]:
    """``(nfft, freq_hz)`` of :func:`padded_length` for ``n`` samples at ``fs_hz``."""
    if not (np.isfinite(fs_hz) and fs_hz > 0):
        raise ConfigError("fs_hz", fs_hz, "> 0")
    nfft = padded_length(n)
    return nfft, np.fft.rfftfreq(nfft, 1.0 / fs_hz)


def fft_apply(
    x: ArrayLike,
    fs_hz: float,
    response: Callable[[NDArray[np.float64], NDArray[np.complex128]], ArrayLike],
) -> NDArray[np.float64]:
    """Apply a frequency-domain operation to records along their last axis.

    Parameters
    ----------
    x
        (..., n) real records.
    fs_hz
        Their sampling rate [Hz].
    response
        ``response(freq_hz, spectrum) -> spectrum`` on the padded grid: ``spectrum`` is
        (..., n_freq); the result may have other leading axes (a transfer matrix applied
        with ``einsum``), its last axis is the frequency.

    Returns
    -------
    ndarray
        (..., n) real, the first ``n`` samples of the inverse transform.
    """
    arr = np.asarray(x, dtype=float)
    n = arr.shape[-1]
    nfft, f = rfft_grid(n, fs_hz)
    out = np.asarray(response(f, np.fft.rfft(arr, nfft, axis=-1)))
    return np.fft.irfft(out, nfft, axis=-1)[..., :n]


def derivative(x: ArrayLike, fs_hz: float, order: int = 1) -> NDArray[np.float64]:
    """Spectral time derivative of ``order`` along the last axis."""
    return fft_apply(x, fs_hz, lambda f, s: s * (2j * np.pi * f) ** order)


def integrate(x: ArrayLike, fs_hz: float) -> NDArray[np.float64]:
    """Spectral time integral along the last axis, without its mean (the DC bin is zero)."""

    def step(f: NDArray, s: NDArray) -> NDArray:
        w = 2j * np.pi * f
        w[0] = np.inf
        return s / w

    return fft_apply(x, fs_hz, step)
