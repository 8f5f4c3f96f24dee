"""The Monte Carlo uncertainty of a statistic of few random draws, by bootstrap (Sect. 5.2,
Figs. 24-26: the medians and percentiles of the calibration-error draws).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError

__all__ = ["BOOTSTRAP_RESAMPLES", "bootstrap_error"]

#: Default number of bootstrap resamples.
BOOTSTRAP_RESAMPLES = 300


def bootstrap_error(
    values: ArrayLike,
    statistic: Callable[..., Any],
    *,
    resamples: int = BOOTSTRAP_RESAMPLES,
    seed: int | None = 0,
) -> NDArray[np.float64]:
    """Standard deviation of ``statistic(values, axis=0)`` over bootstrap resamples.

    Parameters
    ----------
    values
        The draws along axis 0, (n, ...) with n >= 2.
    statistic
        ``statistic(x, axis=k)`` reduces axis ``k`` (``np.median``, ``np.mean``, or a
        percentile function with that signature); it may add trailing axes.
    resamples
        Number of resamples of n draws with replacement (>= 2).
    seed
        Seed of the resampling (the default makes the result reproducible).

    Returns
    -------
    ndarray
        The standard deviation, shaped as ``statistic(values, axis=0)``.

    Raises
    ------
    ConfigError
        For fewer than two draws, non-finite draws or fewer than two resamples.

    Notes
    -----
    The bootstrap (Efron 1979) treats the draws as the distribution they came from; the
    spread of the statistic over resamples estimates its sampling spread.  For the mean of
    n draws of standard deviation sigma it tends to ``sigma / sqrt(n)``; for the median of
    normal draws to ``sqrt(pi / 2) sigma / sqrt(n)``.
    """
    v = np.asarray(values, dtype=float)
    if v.ndim < 1 or v.shape[0] < 2:
        raise ConfigError("values", v.shape, "at least two draws along axis 0")
    if not np.all(np.isfinite(v)):  # one NaN draw would make every resample NaN
        raise ConfigError("values", "non-finite draws", "finite values")
    if int(resamples) < 2:
        raise ConfigError("resamples", resamples, ">= 2")
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, v.shape[0], (int(resamples), v.shape[0]))
    return np.asarray(np.std(statistic(v[idx], axis=1), axis=0), dtype=float)
