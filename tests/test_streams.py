"""Test and reference Streams as checked arrays: bad data raise clear errors; horizontal
rotation with the one rotation helper."""

import numpy as np
import obspy
import pytest

from seislvl import frames
from seislvl.errors import ConfigError, DataError
from seislvl.model import get_preset
from seislvl.records import check_streams, rotate_horizontal, synthetic_lab_record, turn_horizontal


@pytest.fixture(scope="module")
def hour13():
    return synthetic_lab_record(get_preset("fig13").config, hours=1, rotate_deg=12.0, seed=1)


def _copy(st):
    return st.copy()


def test_bad_data_raise_clear_errors(hour13):
    ref = hour13.reference
    st = _copy(hour13.test)
    st[0].data[100] = np.nan
    with pytest.raises(DataError, match="NaN"):
        check_streams(st)
    st = _copy(hour13.test)
    st[1].data[:] = 5.0
    with pytest.raises(DataError, match="dead"):
        check_streams(st)
    st = _copy(hour13.test)
    top = np.abs(st[2].data).max() * 0.3
    st[2].data = np.clip(st[2].data, -top, top)
    with pytest.raises(DataError, match="clipped"):
        check_streams(st)
    st = _copy(hour13.test)
    st[0].stats.sampling_rate = 100.0
    with pytest.raises(DataError, match="sampling rates"):
        check_streams(st)
    st = _copy(hour13.test)
    st.remove(st[2])
    with pytest.raises(DataError, match="components"):
        check_streams(st)
    low = _copy(ref)
    for tr in low:
        tr.stats.sampling_rate = 100.0
    with pytest.raises(DataError, match="sampling rates"):
        check_streams(hour13.test, low)
    gappy = _copy(hour13.test)
    a = gappy[0].slice(gappy[0].stats.starttime, gappy[0].stats.starttime + 100)
    b = gappy[0].slice(gappy[0].stats.starttime + 200, gappy[0].stats.endtime)
    gappy.remove(gappy[0])
    gappy += obspy.Stream([a, b])
    with pytest.raises(DataError, match="gap"):
        check_streams(gappy)


@pytest.mark.parametrize("angle", [0.0, 12.0, -137.5, 90.0])
def test_turn_horizontal_undoes_a_sensor_turned_with_frames(angle):
    """records.turn_horizontal is seislvl.frames.rotate_horizontal by the opposite angle:
    it undoes a sensor turned by ``angle`` and leaves Z alone, in place or on a copy."""
    data = np.random.default_rng(1).normal(size=(3, 50))
    out = turn_horizontal(data, angle)
    assert out[:2] == pytest.approx(frames.rotate_horizontal(data[:2], -angle), abs=1e-14)
    assert np.array_equal(out[2], data[2])
    turned = data.copy()
    turned[:2] = frames.rotate_horizontal(data[:2], angle)
    assert turn_horizontal(turned, angle) == pytest.approx(data, abs=1e-13)
    same = data.copy()
    assert turn_horizontal(same, angle, in_place=True) is same
    assert same == pytest.approx(out, abs=0)
    with pytest.raises(ConfigError, match="angle_deg"):
        turn_horizontal(data, float("nan"))
    # a vector along +X turned by +90 deg points along +Y (anticlockwise, seen from above)
    assert turn_horizontal(np.array([[1.0], [0.0], [0.0]]), 90.0)[:2, 0] == pytest.approx(
        [0.0, 1.0], abs=1e-15
    )


def test_the_old_name_still_works_and_says_it_is_deprecated():
    data = np.random.default_rng(2).normal(size=(3, 8))
    with pytest.warns(DeprecationWarning, match="turn_horizontal"):
        old = rotate_horizontal(data, 25.0)
    assert np.array_equal(old, turn_horizontal(data, 25.0))
