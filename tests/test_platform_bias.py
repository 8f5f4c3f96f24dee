"""The bias of Eq. 20 on the platform's motion from the LVL's rocking modes
(seislvl.rotation.platform_bias), and how it marks the platform-frame estimate."""

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from seislvl.errors import ConfigError
from seislvl.model import eigenmodes, get_preset
from seislvl.rotation import (
    MAX_PLATFORM_BIAS,
    hp3_wavefield,
    phase_velocities_from_hp3,
    platform_bias,
)


@pytest.fixture(scope="module")
def fig13():
    return get_preset("fig13").config


def test_the_rocking_pair_of_fig13_biases_both_default_bands(fig13):
    """fig13 rocks at 42.5/44.7 Hz: -(f_c / f_r)^2 is -12 % at 15 Hz and -64 % at 35 Hz (the
    README's numbers); both exceed the 5 % limit, and a rocking mode inside the band is named."""
    low = platform_bias(fig13, (10.0, 20.0))
    high = platform_bias(fig13, (30.0, 40.0))
    assert [round(f, 1) for f in low.rocking_hz[:2]] == [42.5, 44.7]
    assert round(100 * low.bias) == -12 and round(100 * high.bias) == -64
    assert "-12 %" in low.problem and "ground frame" in low.problem
    inside = platform_bias(fig13, (40.0, 45.0))
    assert math.isnan(inside.bias) and "42.5 Hz lies in or below the band" in inside.problem
    assert inside.to_dict()["bias"] is None


def test_a_stiff_ground_moves_the_rocking_modes_up_and_the_estimate_is_kept(fig13):
    stiff = dataclasses.replace(fig13, kv_g=1e9)
    b = platform_bias(stiff, (10.0, 20.0))
    assert b.rocking_hz[0] > 80 and abs(b.bias) < MAX_PLATFORM_BIAS and b.problem is None
    pv = phase_velocities_from_hp3(stiff, hp3_wavefield(seed=1), band_hz=(10.0, 20.0))
    d = pv.to_dict()["sensors"]
    assert d["reliable"] and d["problem"] is None
    # the error bar holds the predicted bias: hypot(fit error, bias x c)
    assert d["c_err_m_s"] == pytest.approx(math.hypot(d["c_err_fit_m_s"], b.bias * d["c_m_s"]))
    # the ground frame and the platform differ by the predicted bias (the removed response)
    assert pv.sensors.c_m_s / pv.ground.c_m_s - 1 == pytest.approx(b.bias, abs=0.01)


def test_the_default_band_is_not_a_phase_velocity_on_the_platform(fig13):
    """The six-sensor platform estimate in 30-40 Hz (about 61 m/s for a 150 m/s wave) is not
    marked reliable; the ground frame, first in the text, is."""
    pv = phase_velocities_from_hp3(fig13, hp3_wavefield(seed=1))
    d = pv.to_dict()
    assert not d["sensors"]["reliable"] and "rocking" in d["sensors"]["problem"]
    assert d["ground"]["reliable"]
    assert next(iter(d)) == "ground"
    assert "in the ground frame" in pv.format_text().split(";")[0]


@settings(max_examples=25, deadline=None)
@given(st.floats(0.5, 15.0), st.floats(1.01, 3.0))
def test_the_bias_scales_as_the_square_of_frequency_and_grows_with_it(lo, ratio):
    """A band twice as high is four times as biased (the square law), and a higher band is
    never less biased; a band reaching a rocking mode has no bias to state."""
    c = get_preset("fig13").config
    hi = lo * ratio
    b = platform_bias(c, (lo, hi))
    double = platform_bias(c, (2 * lo, 2 * hi))
    if b.rocking_hz[0] <= 2 * hi:
        assert math.isnan(double.bias) or double.bias < b.bias
        return
    assert double.bias == pytest.approx(4 * b.bias, rel=1e-12)
    assert platform_bias(c, (1.1 * lo, 1.1 * hi)).bias < b.bias < 0


def test_bands_and_rocking_modes(fig13):
    for bad in ((0.0, 10.0), (20.0, 10.0), (-1.0, 5.0)):
        with pytest.raises(ConfigError, match="band_hz"):
            platform_bias(fig13, bad)
    m = eigenmodes(fig13)  # the modes the labels call rocking (named from the shapes)
    labelled = [float(f) for f, lab in zip(m.frequencies_hz, m.labels, strict=True)
                if "rocking" in lab and f < 1e3]  # fmt: skip
    assert platform_bias(fig13, (1.0, 2.0)).rocking_hz == pytest.approx(labelled, rel=1e-12)
