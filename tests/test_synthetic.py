"""Synthetic lab records (Sect. 3.3): coloured ground noise without wrap-around, the LVL
applied block by block, the rotated test sensor, MiniSEED round trip."""

import dataclasses
import itertools
import json

import matplotlib.pyplot as plt
import numpy as np
import obspy
import pytest
import scipy.signal

from seislvl import frames
from seislvl.errors import ConfigError
from seislvl.model import eigenmodes, get_preset
from seislvl.records import (
    coloured_noise,
    pick_from_transfer,
    relative_transfer,
    synthetic_lab_record,
)
from seislvl.records.synthetic import colour_spectrum, lab_record_blocks


def test_mars_like_100_sps_and_miniseed_round_trip(tmp_path):
    c = dataclasses.replace(get_preset("fig15").config)
    rec = synthetic_lab_record(c, hours=0.5, fs_hz=100.0, seed=4)
    test_path, ref_path = rec.write(tmp_path)
    test, ref = obspy.read(str(test_path)), obspy.read(str(ref_path))
    assert test[0].stats.channel == "HH1" and test[0].stats.sampling_rate == 100.0
    tf = relative_transfer(test, ref)
    picks = pick_from_transfer(tf, band_hz=(20.0, 49.0))
    assert picks.freq_hz == pytest.approx(eigenmodes(c).horizontal_frequencies_hz, abs=0.3)
    with pytest.raises(ConfigError):
        synthetic_lab_record(c, hours=-1)


def test_lab_records_are_made_block_by_block_without_seams(tmp_path):
    """The synthetic record does not depend on how it is cut into blocks (the FFT filter has
    HISTORY_S of past and future around each block, so it neither wraps around nor leaves a
    seam): 100 s and 360 s blocks agree to 1e-4 of the signal (the hysteretic loss's
    acausal tail), and the files written block by block read back as the in-memory record."""
    import obspy

    from seislvl.records import write_lab_record
    from seislvl.records.synthetic import lab_record_blocks

    c = get_preset("fig13").config

    def whole(block_s):
        parts = list(lab_record_blocks(c, hours=0.1, block_s=block_s, seed=3))
        return np.concatenate([p[0] for p in parts], axis=1)

    a, b = whole(100.0), whole(360.0)
    assert np.abs(a - b).max() < 1e-4 * np.abs(a).max()
    test, _ = write_lab_record(c, tmp_path, hours=0.1, block_s=100.0, seed=3)
    st = obspy.read(str(test))
    assert len(st) == 3 and st[0].stats.npts == a.shape[1]
    mem = synthetic_lab_record(c, hours=0.1, seed=3)
    assert np.abs(st.select(component="1")[0].data - mem.test[0].data).max() < 1e-4
    assert not list(tmp_path.glob(".*.part"))


def test_coloured_noise_does_not_wrap_around():
    """Over 4000 realisations the first and last of 256 samples are uncorrelated (|r| < 0.1,
    six standard errors), while neighbours correlate as the spectrum makes them (0.94 for a
    1 Hz corner at 100 sps).  The circular filter it replaces made the first and the last
    sample neighbours (r = 0.94 as well)."""
    x = coloured_noise(256, 100.0, rng=np.random.default_rng(0), channels=4000)
    assert abs(np.corrcoef(x[:, 0], x[:, -1])[0, 1]) < 0.1
    assert np.corrcoef(x[:, 0], x[:, 1])[0, 1] > 0.9
    assert np.corrcoef(x[:, -2], x[:, -1])[0, 1] > 0.9
    white = np.random.default_rng(0).normal(size=(4000, 256))
    f = np.fft.rfftfreq(256, 0.01)
    circular = np.fft.irfft(np.fft.rfft(white) * colour_spectrum(f), 256)
    assert np.corrcoef(circular[:, 0], circular[:, -1])[0, 1] > 0.9


@pytest.mark.parametrize("slope", [0.0, -1.0, -2.0])
def test_coloured_noise_has_unit_variance_and_its_spectrum(slope):
    """Unit variance per channel; the Welch PSD follows (1 + (f/corner)^2)^slope, which
    spans six decades for slope -2, within 10 % from 0.5 to 40 Hz (the PSD over the shape,
    averaged in eight bands of equal log width, relative to its mean; over ten seeds the
    largest deviation is 5 %)."""
    x = coloured_noise(2**16, 100.0, rng=np.random.default_rng(3), slope=slope, channels=8)
    assert x.shape == (8, 2**16)
    assert x.std(axis=-1) == pytest.approx(np.ones(8), rel=1e-12)
    f, p = scipy.signal.welch(x, fs=100.0, nperseg=1024, axis=-1)
    p = p.mean(axis=0)
    band = (f >= 0.5) & (f <= 40.0)
    shape = colour_spectrum(f[band], slope=slope) ** 2
    ratio = p[band] / shape
    edges = np.geomspace(0.5, 40.0, 9)
    fb = f[band]
    means = [ratio[(fb >= lo) & (fb <= hi)].mean() for lo, hi in itertools.pairwise(edges)]
    assert np.abs(np.array(means) / ratio.mean() - 1).max() < 0.1
    with pytest.raises(ConfigError):
        coloured_noise(8, 100.0, rng=np.random.default_rng(0))
    with pytest.raises(ConfigError, match="corner_hz"):
        coloured_noise(64, 100.0, rng=np.random.default_rng(0), corner_hz=0.0)


def test_the_test_sensor_is_turned_with_the_frames_helper():
    """Turning the synthetic test sensor by 30 degrees gives seislvl.frames'
    rotate_horizontal of the unturned horizontals; Z and the reference are unchanged."""
    c = get_preset("fig13").config
    kw = {"hours": 0.01, "self_noise": 0.0, "seed": 2}
    a_test, a_ref = next(lab_record_blocks(c, rotate_deg=0.0, **kw))
    b_test, b_ref = next(lab_record_blocks(c, rotate_deg=30.0, **kw))
    scale = np.abs(a_test).max()
    assert np.abs(b_test[:2] - frames.rotate_horizontal(a_test[:2], 30.0)).max() < 1e-12 * scale
    assert np.array_equal(b_test[2], a_test[2]) and np.array_equal(b_ref, a_ref)


def test_synthetic_record_json_text_and_plot():
    c = dataclasses.replace(get_preset("fig13").config)
    rec = synthetic_lab_record(c, hours=0.02, rotate_deg=7.5, seed=1)
    d = json.loads(json.dumps(rec.to_dict()))
    assert d["test"] == ["XX.LVL.00.HH1", "XX.LVL.00.HH2", "XX.LVL.00.HHZ"]
    assert d["reference"][0] == "XX.REF.00.HH1" and d["fs_hz"] == 200.0
    assert d["duration_s"] == pytest.approx(72.0) and d["rotation_deg"] == 7.5
    assert d["config"]["q"] == pytest.approx(c.q)
    assert str(rec) == rec.format_text() and "turned 7.5 deg" in str(rec)
    ax = rec.plot().ax  # the test sensor's components against time
    assert len(ax.get_lines()) == 3
    assert np.array_equal(ax.get_lines()[2].get_ydata(), rec.test.select(component="Z")[0].data)
    plt.close(ax.figure)
