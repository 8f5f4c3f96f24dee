"""Phase velocity along each path of a record (seislvl.rotation.phase_velocity_paths, Eqs.
20-22)."""

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import default_layout
from seislvl.rotation import (
    hp3_wavefield,
    phase_velocities_from_hp3,
    phase_velocities_from_six_channels,
    six_sensor_stream,
    transverse_axis,
    transverse_axis_from_azimuth,
)


@pytest.fixture(scope="module")
def from_hp3():
    from seislvl.model import get_preset

    config = get_preset("fig13").config
    rec = hp3_wavefield(distance_m=50.0, seed=2)
    return config, rec, phase_velocities_from_hp3(config, rec, band_hz=(10.0, 20.0))


def test_the_feet_recover_the_phase_velocity(from_hp3):
    _, rec, pv = from_hp3
    assert pv.feet.c_m_s == pytest.approx(150.0, rel=0.03)
    assert pv.band_hz == (10.0, 20.0) and pv.feet.fs_hz == rec.fs_hz
    assert 0.8 * 150 < pv.sensors.c_m_s < 1.05 * 150
    d = pv.to_dict()
    assert list(d) == ["ground", "feet", "sensors", "curvature_bias"]
    assert d["sensors"]["fs_hz"] == 100.0
    assert {"c_m_s", "c_err_m_s", "max_condition", "samples"} <= set(d["ground"])


def test_six_recorded_channels_give_the_modelled_sensors_path(from_hp3):
    config, _, pv = from_hp3
    st = six_sensor_stream(pv.motion.outputs, pv.motion.fs_hz)
    six = phase_velocities_from_six_channels(
        config, st, layout=default_layout(), band_hz=(10.0, 20.0), source_azimuth_deg=180.0
    )
    assert six.feet is None and "feet" not in six.to_dict()
    assert six.sensors.c_m_s == pytest.approx(pv.sensors.c_m_s, rel=1e-6)
    assert six.ground.c_m_s == pytest.approx(pv.ground.c_m_s, rel=1e-6)


def test_transverse_axis_from_the_source_azimuth():
    rec = hp3_wavefield(distance_m=5.0, azimuth_deg=180.0, seed=0)
    np.testing.assert_allclose(
        transverse_axis_from_azimuth(180.0), transverse_axis(rec), atol=1e-12
    )
    np.testing.assert_allclose(transverse_axis_from_azimuth(90.0), [1.0, 0.0, 0.0], atol=1e-12)
    with pytest.raises(ConfigError, match="source_azimuth_deg"):
        transverse_axis_from_azimuth(float("nan"))


def test_a_band_above_nyquist_is_refused(from_hp3):
    config, rec, _ = from_hp3
    with pytest.raises(ConfigError, match="band_hz"):
        phase_velocities_from_hp3(config, rec, band_hz=(10.0, 400.0))


def test_follows_the_result_protocol(from_hp3):
    import matplotlib.pyplot as plt

    from seislvl.model import Result

    _, _, pv = from_hp3
    assert isinstance(pv, Result)
    text = pv.format_text()
    assert text.startswith("band 10-20 Hz: phase velocity in the ground frame")
    assert f"{pv.sensors.c_m_s:.1f}" in text and "ground motion from the platform" in text
    ax = pv.plot().ax  # the feet's fit (Fig. 23)
    assert "10-20 Hz" in ax.get_title()
    plt.close(ax.figure)


def test_band_above_the_sensors_nyquist_is_refused_with_their_limit():
    """The six sensors are read at 100 sps: a band past 50 Hz is refused naming 50 Hz, not
    the 250 Hz of the 500 sps feet record."""
    from seislvl.errors import ConfigError
    from seislvl.model import get_preset
    from seislvl.rotation import hp3_wavefield
    from seislvl.rotation.phase_velocity_paths import phase_velocities_from_hp3

    with pytest.raises(ConfigError, match="< 50 Hz"):
        phase_velocities_from_hp3(get_preset("fig13").config, hp3_wavefield(), band_hz=(30, 300))


def test_ground_velocity_with_left_out_bins_in_the_band_is_flagged():
    """Bins of the fitted band that the LVL-response removal left out (here by a condition
    limit of 3, which drops 36.5-50 Hz for fig13) make the ground-frame velocity
    unreliable, with the reason; with every bin kept it is reliable."""
    import dataclasses

    from seislvl.model import get_preset
    from seislvl.rotation import ground_motion_from_platform
    from seislvl.rotation.phase_velocity_paths import phase_velocities_from_hp3

    config = get_preset("fig13").config
    pv = phase_velocities_from_hp3(config, hp3_wavefield(), band_hz=(30.0, 40.0))
    assert pv.ground_problem is None and pv.to_dict()["ground"]["reliable"]
    m = pv.motion
    gapped = ground_motion_from_platform(
        config, m.acceleration, m.rotation_rate, m.fs_hz, max_condition=3.0
    )
    bad = dataclasses.replace(pv, ground_motion=gapped)
    assert "left out" in bad.ground_problem and not bad.to_dict()["ground"]["reliable"]
    assert "not a phase velocity" in bad.format_text()
