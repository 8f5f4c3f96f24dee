"""The frequency of a resonance peak, located between the points of a frequency grid
(Figs. 13-15: the model's peaks against Table 1).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable

import numpy as np
import scipy.optimize
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError, SolverError

__all__ = ["PEAK_XTOL_HZ", "refined_peak"]

#: Default absolute tolerance of :func:`refined_peak` on the peak frequency [Hz].
PEAK_XTOL_HZ = 1e-6


def refined_peak(
    freq_hz: ArrayLike,
    gain: ArrayLike,
    evaluate: Callable[[NDArray[np.float64]], ArrayLike],
    *,
    xtol_hz: float = PEAK_XTOL_HZ,
) -> float:
    """The frequency of the gain maximum, refined between the grid points around it.

    Parameters
    ----------
    freq_hz
        Increasing frequency grid [Hz], (n,) with n >= 2.
    gain
        The gain on that grid, (n,).
    evaluate
        ``evaluate(f)`` returns the gain at the frequencies ``f`` (an array), e.g. the
        magnitude of :func:`seislvl.frequency.frequency_response` there.
    xtol_hz
        Absolute tolerance on the returned frequency [Hz].

    Returns
    -------
    float
        The frequency of the maximum [Hz], within ``xtol_hz`` of the true maximum of
        ``evaluate`` in the two grid steps around the grid's largest gain.

    Raises
    ------
    ConfigError
        If the grid is not increasing, does not match the gain's shape, has fewer than two
        points or non-finite gains, or if ``xtol_hz`` is not positive.
    SolverError
        If ``evaluate`` returns a non-finite gain.

    Warns
    -----
    UserWarning
        When the grid's largest gain is at its first or last point: the value returned is
        then the edge, not a peak.

    Notes
    -----
    The grid's maximum brackets the peak of a unimodal resonance within one step either
    side; a bounded Brent search (``scipy.optimize.minimize_scalar``) on ``-evaluate`` over
    that bracket then locates it.  For the hysteretic damping of Eq. 14 the gain of a
    single resonance, ``|1 + i/Q| / |1 + i/Q - (f/f0)^2|``, peaks exactly at ``f0``.  Near the
    flat top the gain's rounding limits any location to about ``sqrt(eps)`` (1.5e-8) times
    the width of the peak, whatever ``xtol_hz``.
    """
    f = np.asarray(freq_hz, dtype=float)
    g = np.asarray(gain, dtype=float)
    if f.ndim != 1 or f.size < 2 or g.shape != f.shape or not np.all(np.diff(f) > 0):
        raise ConfigError("freq_hz", f.shape, "an increasing grid of >= 2 points, as gain")
    if not np.all(np.isfinite(g)):
        raise ConfigError("gain", "non-finite values", "finite gains")
    if not xtol_hz > 0:
        raise ConfigError("xtol_hz", xtol_hz, "> 0")
    k = int(np.argmax(g))
    lo, hi = float(f[max(k - 1, 0)]), float(f[min(k + 1, f.size - 1)])

    if k in (0, f.size - 1):  # no maximum inside the grid: the edge is not a peak
        warnings.warn(
            f"refined_peak: the gain is largest at the grid's edge, {f[k]:g} Hz; no peak "
            f"inside {f[0]:g}-{f[-1]:g} Hz",
            stacklevel=2,
        )

    def minus(x: float) -> float:
        value = float(np.asarray(evaluate(np.array([x])), dtype=float).ravel()[0])
        if not math.isfinite(value):
            raise SolverError(f"refined_peak: evaluate({x:g} Hz) gave {value}, not a gain")
        return -value

    res = scipy.optimize.minimize_scalar(
        minus, bounds=(lo, hi), method="bounded", options={"xatol": xtol_hz}
    )
    # the bracket's ends are candidates too (a peak at the grid's edge)
    best = min((float(res.x), lo, hi), key=minus)
    return best
