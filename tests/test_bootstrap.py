"""The bootstrap uncertainty of a statistic of few draws (seislvl.rotation.bootstrap_error), on
seeded normal samples of known standard deviation."""

import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.rotation import bootstrap_error

SIGMA = 2.0


def test_standard_error_of_the_mean():
    """sigma / sqrt(n) for the mean of n draws."""
    x = np.random.default_rng(3).normal(0.0, SIGMA, size=(400, 3))
    err = bootstrap_error(x, np.mean)
    assert err.shape == (3,)
    assert err == pytest.approx(np.full(3, SIGMA / math.sqrt(400)), rel=0.15)


def test_median_error_matches_the_spread_of_medians_over_samples():
    """For normal draws the median's standard error is sqrt(pi/2) sigma / sqrt(n); the
    bootstrap of one sample estimates it, and on average over samples it matches the spread
    of the medians themselves."""
    rng = np.random.default_rng(5)
    n = 201
    samples = rng.normal(0.0, SIGMA, size=(200, n))
    boot = np.array([bootstrap_error(s, np.median, seed=k) for k, s in enumerate(samples)])
    spread = np.median(samples, axis=1).std(ddof=1)
    theory = math.sqrt(math.pi / 2) * SIGMA / math.sqrt(n)
    assert spread == pytest.approx(theory, rel=0.15)
    assert boot.mean() == pytest.approx(theory, rel=0.15)


def test_percentiles_constant_draws_and_seed():
    x = np.random.default_rng(1).normal(size=(60, 2))

    def pct(v, axis):
        return np.moveaxis(np.percentile(v, [5, 50, 95], axis=axis), 0, -1)

    e = bootstrap_error(x, pct)
    assert e.shape == (2, 3) and np.all(e > 0)
    assert np.array_equal(e, bootstrap_error(x, pct))  # seeded: reproducible
    assert not np.array_equal(e, bootstrap_error(x, pct, seed=1))
    assert np.all(bootstrap_error(np.ones((30, 3)), np.median) == 0)


def test_bad_input_is_refused():
    with pytest.raises(ConfigError):
        bootstrap_error(np.ones(1), np.median)
    with pytest.raises(ConfigError):
        bootstrap_error(np.ones(10), np.median, resamples=1)


def test_non_finite_draws_are_refused():
    with pytest.raises(ConfigError, match="non-finite"):
        bootstrap_error(np.array([1.0, np.nan, 2.0]), np.mean)
