"""The peak of a resonance between grid points (seislvl.frequency.refined_peak), against
analytic single-resonance responses."""

import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import refined_peak
from seislvl.frequency.peaks import PEAK_XTOL_HZ
from seislvl.model import get_preset
from seislvl.response import channel_lvl_response

F0 = 40.1234567


def _hysteretic(f, q=30.0):
    """Eq. 14's damping: |1 + i/Q| / |1 + i/Q - (f/f0)^2| peaks exactly at f0."""
    return np.abs((1 + 1j / q) / (1 + 1j / q - (f / F0) ** 2))


def _viscous(f, zeta=0.05):
    """|1 / (1 - r^2 + 2 i zeta r)| peaks at f0 sqrt(1 - 2 zeta^2)."""
    r = f / F0
    return 1 / np.abs(1 - r**2 + 2j * zeta * r)


def _lorentzian(f, gamma=0.4):
    return 1 / ((f - F0) ** 2 + gamma**2)


@pytest.mark.parametrize(
    ("gain", "peak"),
    [
        (_hysteretic, F0),
        (_viscous, F0 * math.sqrt(1 - 2 * 0.05**2)),
        (_lorentzian, F0),
    ],
)
def test_recovers_analytic_peaks_far_below_the_grid_step(gain, peak):
    f = np.linspace(5.0, 100.0, 300)  # a step of 0.32 Hz
    found = refined_peak(f, gain(f), gain)
    assert abs(found - peak) < 2 * PEAK_XTOL_HZ
    assert abs(f[np.argmax(gain(f))] - peak) > 100 * PEAK_XTOL_HZ  # the grid alone is coarse
    # near a flat maximum the gain's rounding limits any location to ~sqrt(eps) x the width
    fine = refined_peak(f, gain(f), gain, xtol_hz=1e-9)
    assert abs(fine - peak) < 2e-7


def test_a_peak_at_the_grids_edge_stays_there():
    f = np.linspace(5.0, 30.0, 50)  # the gain still rises at 30 Hz
    with pytest.warns(UserWarning, match="grid's edge, 30 Hz; no peak inside 5-30 Hz"):
        assert refined_peak(f, _hysteretic(f), _hysteretic) == pytest.approx(30.0, abs=1e-6)


def test_a_non_finite_gain_is_refused():
    from seislvl.errors import SolverError

    f = np.linspace(5.0, 30.0, 50)
    with pytest.raises(SolverError, match="not a gain"):
        refined_peak(f, _hysteretic(f), lambda x: np.full(np.shape(x), np.nan))


def test_fig15_sp2_peak_matches_a_dense_grid():
    """On a model response: the refined peak of a 300-point grid against a 1 mHz grid."""
    config = get_preset("fig15").config

    def gain(ff):
        return np.abs(channel_lvl_response(config, ff, sensor="SP2"))

    f = np.linspace(5.0, 100.0, 300)
    pk = refined_peak(f, gain(f), gain)
    dense = np.arange(pk - 0.5, pk + 0.5, 1e-3)
    assert pk == pytest.approx(dense[np.argmax(gain(dense))], abs=1e-3)


def test_bad_input_is_refused():
    f = np.linspace(5.0, 100.0, 10)
    for args in (
        (f[::-1], _lorentzian(f)),
        (f, _lorentzian(f)[:-1]),
        (f[:1], _lorentzian(f[:1])),
        (f, np.full(f.size, np.nan)),
    ):
        with pytest.raises(ConfigError):
            refined_peak(*args, _lorentzian)
    with pytest.raises(ConfigError):
        refined_peak(f, _lorentzian(f), _lorentzian, xtol_hz=0.0)
