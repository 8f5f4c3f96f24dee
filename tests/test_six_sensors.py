"""LVL motion from the six sensors (Sect. 5.2, Eq. 22 inverted) and six-channel MiniSEED."""

import dataclasses
import json

import numpy as np
import pytest

from seislvl.dsp import derivative
from seislvl.errors import ConfigError, DataError
from seislvl.model import get_preset
from seislvl.rotation import (
    decimate_records,
    fit_phase_velocity,
    hp3_wavefield,
    lvl_motion_from_sensors,
    platform_bias,
    rotation_from_feet,
    through_feet,
    transverse_axis,
)


def _modes(config):
    from seislvl.model import eigenmodes

    m = eigenmodes(config)
    return m.frequencies_hz, m.labels


def rms(x):
    return float(np.sqrt(np.mean(np.asarray(x) ** 2)))


@pytest.fixture(scope="module")
def near():
    return hp3_wavefield(distance_m=1.0)


@pytest.mark.parametrize("kv_g", [1e6, 1e7])
def test_sensors_recover_the_lvl_motion(near, kv_g):
    """Six outputs (VBB rotation sensitivity on), decimated to 100 sps, inverted with the
    same transfer matrix (Eq. 22): the LVL's vertical acceleration and transverse rotation
    rate.  Eq. 20 on them is compared with the same fit on the plane through the feet
    (Eq. 21, without the 1/sqrt(r) correction: the rigid motion the feet impose), 10-20 Hz.

    They differ because of the LVL, not the inversion (which has no calibration error here):
    below its rocking modes f_r the platform rotates more than the ground, by the
    transmissibility of a base-driven oscillator, 1 / (1 - (f/f_r)^2), so Eq. 20 gives
    c (1 - (f/f_r)^2).  The difference lies between that law at the band's edges and, at the
    band's centre, follows it within 15 % (f_r the geometric mean of the two rocking modes of
    the eigenmodes); removing the LVL's response to rigid ground motion (Eq. 14 with the feet
    inputs: the ground frame) gives the feet's velocity within the README's 0.5 %."""
    from seislvl.rotation import ground_motion_from_platform

    c = dataclasses.replace(get_preset("fig13").config, kv_g=kv_g)
    m = lvl_motion_from_sensors(c, near)
    assert m.fs_hz == 100.0 and m.outputs.shape[0] == 6
    t = transverse_axis(near)
    fit = fit_phase_velocity(t @ m.rotation_rate, m.acceleration[2], m.fs_hz, band_hz=(10, 20))
    feet = rotation_from_feet(near, geometric_correction=False)
    ref = fit_phase_velocity(
        feet.transverse_rate, feet.vertical_acceleration, near.fs_hz, band_hz=(10, 20)
    )
    rocking = [f for f, lab in zip(*_modes(c), strict=True) if "rocking" in lab]
    f_r = float(np.sqrt(rocking[0] * rocking[1]))
    difference = fit.c_m_s / ref.c_m_s - 1
    assert -((20 / f_r) ** 2) < difference < -((10 / f_r) ** 2)
    assert difference == pytest.approx(-((15 / f_r) ** 2), rel=0.15)
    assert difference == pytest.approx(platform_bias(c, (10, 20)).bias, rel=0.15)
    g = ground_motion_from_platform(c, m.acceleration, m.rotation_rate, m.fs_hz)
    ground = fit_phase_velocity(t @ g.rotation_rate, g.acceleration[2], g.fs_hz, band_hz=(10, 20))
    assert ground.c_m_s == pytest.approx(ref.c_m_s, rel=0.005)
    with pytest.raises(ConfigError):
        lvl_motion_from_sensors(c, near, decimate_to_hz=70.0)


def test_six_channel_record_recovers_the_rotation_it_was_made_with(near, tmp_path):
    """The six outputs written as MiniSEED (InSight-like codes), read back and inverted,
    give the LVL's own rotation rate (from the model's transfer function, decimated the same
    way) to 1 % in 5-45 Hz, and the rotation rates go out as ?J? channels."""
    import obspy
    import scipy.signal

    from seislvl.dsp import integrate
    from seislvl.frequency import default_layout, frequency_response
    from seislvl.rotation import lvl_motion_from_outputs, rotation_stream, six_sensor_stream
    from seislvl.rotation.six_sensors import outputs_from_stream

    c = get_preset("fig13").config
    m = lvl_motion_from_sensors(c, near)
    path = tmp_path / "six.mseed"
    six_sensor_stream(m.outputs, m.fs_hz).write(str(path), format="MSEED", encoding="FLOAT64")
    y, fs = outputs_from_stream(obspy.read(str(path)), default_layout())
    got = lvl_motion_from_outputs(y, fs)
    truth = through_feet(near, lambda f: frequency_response(c, f, inputs="feet").values)
    truth = scipy.signal.decimate(truth, 5, ftype="fir", zero_phase=True, axis=-1)
    sos = scipy.signal.butter(4, [5.0, 45.0], btype="band", fs=fs, output="sos")
    want = scipy.signal.sosfiltfilt(sos, integrate(truth[3:], fs))
    have = scipy.signal.sosfiltfilt(sos, got.rotation_rate)
    for k in range(3):
        assert rms(have[k] - want[k]) < 0.01 * rms(want[1])
    out = rotation_stream(got)
    assert [t.stats.channel for t in out] == ["HJ1", "HJ2", "HJZ"]
    st = obspy.read(str(path))
    st.remove(st.select(location="65", channel="HHU")[0])
    with pytest.raises(DataError, match="SP1"):
        outputs_from_stream(st, default_layout())


def test_six_channel_record_with_a_gap_is_refused(near):
    """A six-channel record merged across a gap (masked samples) is refused, not inverted
    with the mask dropped."""
    from seislvl.frequency import default_layout
    from seislvl.rotation import six_sensor_stream
    from seislvl.rotation.six_sensors import outputs_from_stream

    m = lvl_motion_from_sensors(get_preset("fig13").config, near)
    st = six_sensor_stream(m.outputs, m.fs_hz)
    t0 = st[0].stats.starttime
    gappy = st.slice(t0, t0 + 3) + st.slice(t0 + 4, t0 + 9)
    gappy.merge()
    with pytest.raises(DataError, match="gaps"):
        outputs_from_stream(gappy, default_layout())


def test_through_feet_of_the_identity_is_the_feet_acceleration(near):
    """With the identity as transfer function the feet's ground acceleration comes out:
    the spectral second derivative of the displacement (seislvl.dsp)."""
    out = through_feet(near, lambda f: np.repeat(np.eye(9)[:, :, None], f.size, axis=2))
    want = derivative(near.displacement.reshape(9, -1), near.fs_hz, order=2)
    assert out.shape == want.shape
    assert np.abs(out - want).max() < 1e-9 * np.abs(want).max()


def test_decimate_records():
    y = np.random.default_rng(0).normal(size=(2, 1000))
    down, fs = decimate_records(y, 500.0, 100.0)
    assert down.shape == (2, 200) and fs == 100.0
    same, fs = decimate_records(y, 500.0, None)
    assert same is not None and np.array_equal(same, y) and fs == 500.0
    for bad in (70.0, 1000.0, 0.0, -100.0):
        with pytest.raises(ConfigError, match="decimate_to_hz"):
            decimate_records(y, 500.0, bad)


def test_lvl_motion_protocol(near):
    import matplotlib.pyplot as plt

    m = lvl_motion_from_sensors(get_preset("fig13").config, near)
    d = m.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["fs_hz"] == 100.0 and d["samples"] == m.acceleration.shape[-1]
    assert len(d["rms_rotation_rate_rad_s"]) == 3 and len(d["rms_outputs_m_s2"]) == 6
    assert "Eq. 22" in str(m) and str(m) == m.format_text()
    ax = m.plot().ax
    assert len(ax.lines) == 3 and "rad/s" in ax.get_ylabel()
    ax = m.plot(quantity="acceleration").ax
    assert "m/s^2" in ax.get_ylabel()
    with pytest.raises(ConfigError, match="quantity"):
        m.plot(quantity="velocity")
    plt.close("all")


def test_channel_names_give_the_sensor_and_its_seed_id(near):
    """The reasons of the plausibility checks name a channel by its sensor and SEED id, in
    the layout's order whatever the stream's."""
    from seislvl.frequency import default_layout
    from seislvl.rotation import six_sensor_stream
    from seislvl.rotation.six_sensors import channel_names

    m = lvl_motion_from_sensors(get_preset("fig13").config, near)
    st = six_sensor_stream(m.outputs, m.fs_hz, network="XB", station="ELYSE")
    st.traces.reverse()
    names = channel_names(st, default_layout())
    assert names[0] == "VBB U (XB.ELYSE.02.HHU)" and names[4] == "SP2 (XB.ELYSE.65.HHV)"
    st.remove(st.select(location="65", channel="HHW")[0])
    with pytest.raises(DataError, match="SP3"):
        channel_names(st, default_layout())
