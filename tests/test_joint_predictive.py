"""The posterior-predictive transfer function of a joint inversion
(seislvl.frequency.joint_predictive): the static limit, the peak where the posterior puts the
resonance, with the height its Q gives, and a refusal without a posterior."""

import numpy as np
import pytest

from seislvl import preset_config
from seislvl.errors import ConfigError, DataError
from seislvl.frequency.joint import JointData, joint_inversion
from seislvl.frequency.joint_predictive import predictive_transfer
from seislvl.ground.ground_priors import PRIOR_PRESETS

LVL = preset_config("mars-nominal")
DATA = JointData((31.6, 31.7), (0.2, 0.2), (20.0, 20.0), (4.0, 4.0))


@pytest.fixture(scope="module")
def result():
    return joint_inversion(LVL, DATA, PRIOR_PRESETS["insight"], draws=20_000)


def test_the_band_peaks_where_and_as_high_as_the_posterior_says(result):
    """Below the resonance the platform follows the ground (gain 1 within 1 % at 1 Hz, in
    every quantile); the median gain peaks inside the posterior-predictive 95 % range of the
    lower frequency, and its height is the base-driven oscillator's ``sqrt(1 + Q^2)`` of the
    median Q within 15 %; the bands are ordered."""
    f = np.linspace(1.0, 60.0, 600)
    band = predictive_transfer(LVL, result, f, samples=30, seed=1)
    np.testing.assert_allclose(band.gain[:, 0], 1.0, atol=0.01)
    assert np.all(np.diff(band.gain, axis=0) >= 0)
    pred = result.predictive()
    k = int(np.argmax(band.gain[2]))
    assert pred["freq_hz"][0][0] <= f[k] <= pred["freq_hz"][0][4]
    q = pred["q"][0][2]
    assert abs(band.gain[2, k] / np.sqrt(1 + q**2) - 1) < 0.15
    assert "median peak" in str(band)
    again = predictive_transfer(LVL, result, f, samples=30, seed=1)
    np.testing.assert_array_equal(again.gain, band.gain)


def test_no_posterior_no_band(result):
    """Too few effective samples (a few hundred draws on sharp data): refused by name; bad
    counts and frequencies too."""
    sharp = JointData((31.6, 31.7), (0.01, 0.01))
    thin = joint_inversion(LVL, sharp, PRIOR_PRESETS["insight"], draws=300)
    with pytest.raises(DataError, match="result"):
        predictive_transfer(LVL, thin, [10.0, 20.0])
    with pytest.raises(ConfigError, match="samples"):
        predictive_transfer(LVL, result, [10.0, 20.0], samples=1)
    with pytest.raises(ConfigError, match="freq_hz"):
        predictive_transfer(LVL, result, [10.0, -1.0])
