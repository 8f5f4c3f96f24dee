"""Sensitivity studies of Figs. 12 and 16."""

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.presets import get_preset
from seislvl.sweeps import default_sweep_values, mode_count_range, sweep, swept_config


@pytest.fixture(scope="module")
def fig12():
    return get_preset("fig12").config


def test_fig12a_frequencies_fall_with_mass(fig12):
    """Fig. 12a: both horizontal frequencies decrease as the mass grows (5-12 kg)."""
    s = sweep(fig12, "mass", n=15)
    assert np.all(np.diff(s.horizontal_hz, axis=0) < 0)


def test_mass_scaling_is_close_to_inverse_square_root(fig12):
    """The legs' 0.16 kg stays fixed, so f ~ M^-1/2 holds to about 1 % over 5-12 kg."""
    s = sweep(fig12, "mass", [5.0, 12.0])
    ratio = s.horizontal_hz[0] / s.horizontal_hz[1]
    assert ratio == pytest.approx([np.sqrt(12 / 5)] * 2, rel=0.015)


def test_fig12b_frequencies_fall_with_leg_length(fig12):
    """Fig. 12b: both decrease as the legs extend (softer kh_p, longer lever on C_g)."""
    s = sweep(fig12, "leg-length", n=15)
    assert np.all(np.diff(s.horizontal_hz, axis=0) < 0)


def test_fig16_kh_g_and_c_g_raise_the_frequencies(fig12):
    """Fig. 16: an increase of kh_g or C_g considerably increases both frequencies."""
    for param in ("kh_g", "c_g"):
        s = sweep(fig12, param, n=25)
        h = s.horizontal_hz
        assert np.all(np.diff(h[:, 0]) > -1e-9), param
        assert h[-1, 0] > 2 * h[0, 0], param


def test_fig16_kv_g_effect_differs_from_the_paper(fig12):
    """Fig. 16 shows no effect of kv_g over six decades.  In this model kv_g sets the rocking
    modes, which cross the horizontal pair near 1e6 N/m: there the horizontal frequencies move
    by up to 15 % (Fig. 12 set, 36.5-44.1 Hz on a 241-point grid), while on either side of the
    crossing (<= 1e5 and >= 1e7 N/m) they stay within 0.5 %."""
    s = sweep(fig12, "kv_g", np.geomspace(1e4, 1e10, 25))
    h = s.horizontal_hz[:, 0]
    assert np.ptp(h) / h.max() > 0.05
    low, high = h[s.values <= 1e5], h[s.values >= 1e7]
    assert np.ptp(low) / low.max() < 0.005 and np.ptp(high) / high.max() < 0.005


def test_mode_count_range_on_a_count_that_always_holds(fig12):
    r = mode_count_range(fig12, "kv_g", freq_hz=1e8, count=21, n=5)
    assert r.lower == pytest.approx(1e4) and r.upper == pytest.approx(1e12)


def test_sweep_rejects_unknown_parameter(fig12):
    with pytest.raises(ConfigError, match="parameter"):
        sweep(fig12, "stiffness")
    with pytest.raises(ConfigError):
        default_sweep_values("kh_g", n=1)
    with pytest.raises(ConfigError):
        sweep(fig12, "kh_g", [])
    with pytest.raises(ConfigError, match="leg_lengths_m"):
        swept_config(fig12, "leg-length", 0.2)


def test_sweep_to_dict(fig12):
    d = sweep(fig12, "c_g", n=3).to_dict()
    assert d["parameter"] == "c_g" and d["unit"] == "N m/rad"
    assert len(d["values"]) == len(d["horizontal_hz"]) == 3
