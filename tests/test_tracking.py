"""Resonances tracked over consecutive windows of a long record (Sect. 3.3.1), in process
and on Dask."""

import json

import matplotlib.pyplot as plt
import numpy as np
import obspy
import pytest

from seislvl.errors import ConfigError
from seislvl.model import get_preset
from seislvl.records import ResonanceTrack, synthetic_lab_record, track_resonances
from seislvl.records.tracking import window_starts


@pytest.fixture(scope="module")
def hour13():
    return synthetic_lab_record(get_preset("fig13").config, hours=1, rotate_deg=12.0, seed=1)


@pytest.fixture(scope="module")
def hour14():
    return synthetic_lab_record(get_preset("fig14").config, hours=1, rotate_deg=-25.0, seed=2)


def test_tracking_hour_windows_scatter(hour14):
    track = track_resonances(hour14.test, hour14.reference, window_s=600)
    assert track.freq_hz.shape == (6, 2) and all(f == "" for f in track.flags)
    assert np.all(track.scatter_hz < 0.3)
    psd = track_resonances(hour14.test, window_s=1200, progress=False)
    assert psd.method == "psd" and np.all(np.isfinite(psd.freq_hz))


def test_tracking_flags_bad_windows(hour14):
    test = hour14.test.copy()
    test[0].data[: (600 * 200)] = 0.0  # first window dead on component 1
    track = track_resonances(test, hour14.reference, window_s=600)
    assert "dead" in track.flags[0] and np.all(np.isnan(track.freq_hz[0]))
    assert np.all(np.isfinite(track.freq_hz[1:]))


def test_tracking_on_dask_gives_the_same_picks(hour14):
    from conftest import require

    require("distributed")
    local = track_resonances(hour14.test, hour14.reference, window_s=1200, progress=False)
    remote = track_resonances(
        hour14.test, hour14.reference, window_s=1200, progress=False, dask="local:2"
    )
    assert np.array_equal(local.freq_hz, remote.freq_hz)


def test_tracking_rejects_a_reversed_band(hour14):
    with pytest.raises(ConfigError, match="band_hz"):
        track_resonances(hour14.test, window_s=600, band_hz=(60.0, 20.0))


def test_flagged_windows_are_nan_with_the_reason(hour13):
    tr = track_resonances(hour13.test, window_s=900.0, band_hz=(30.0, 44.0), progress=False)
    assert np.all(np.isnan(tr.freq_hz))
    assert all("band edge" in fl for fl in tr.flags)
    assert np.all(np.isnan(tr.scatter_hz))


def test_track_json_text_and_plot():
    """NaN windows become null in the command line's JSON; the line counts the flagged
    windows; the plot has one series per resonance."""
    t0 = obspy.UTCDateTime("2018-01-01")
    track = ResonanceTrack(
        (t0, t0 + 600, t0 + 1200),
        np.array([[45.1, 45.3], [np.nan, np.nan], [45.2, 45.2]]),
        np.array([[10.0, 100.0], [np.nan, np.nan], [12.0, 102.0]]),
        "psd",
        ("", "XX.LVL.00.HH1: gap", ""),
    )
    d = json.loads(json.dumps(track.to_dict()))
    assert d["freq_hz"][1] == [None, None] and d["start_times"][1] == str(t0 + 600)
    assert d["scatter_hz"] == pytest.approx([0.05, 0.05]) and d["flags"][1].endswith("gap")
    assert str(track) == track.format_text()
    assert str(track).startswith(
        "3 windows (1 flagged, set to NaN; psd picks): scatter 0.05/0.05 Hz"
    )
    ax = track.plot().ax
    assert len(ax.get_lines()) == 2
    plt.close(ax.figure)


def test_window_starts():
    t0 = obspy.UTCDateTime("2018-01-01")
    assert window_starts(t0, t0 + 3600, 600) == [t0 + 600 * k for k in range(6)]
    assert len(window_starts(t0, t0 + 3599.5, 600)) == 5
    for bad in (0.0, -1.0, float("inf"), 4000.0):
        with pytest.raises(ConfigError, match="window_s"):
            window_starts(t0, t0 + 3600, bad)
