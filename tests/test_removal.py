"""The LVL applied to and removed from records in the frequency domain."""

import numpy as np
import obspy
import pytest
import scipy.signal

from seislvl.errors import ConfigError
from seislvl.model import eigenmodes
from seislvl.response import apply_lvl_response, channel_lvl_response, remove_lvl_response


def test_remove_lvl_response_round_trip(fig13):
    """Ground motion through the model, then corrected: the input comes back within 1 % RMS
    below the resonance (band-passed 1-30 Hz)."""
    fs, n = 200.0, 200 * 60
    rng = np.random.default_rng(7)
    ground = obspy.Stream([obspy.Trace(rng.normal(size=n), header={"sampling_rate": fs})])
    recorded = apply_lvl_response(ground, fig13, sensor="SP2")
    corrected = remove_lvl_response(recorded, fig13, sensor="SP2")
    sos = scipy.signal.butter(6, [1.0, 30.0], btype="band", fs=fs, output="sos")
    a = scipy.signal.sosfiltfilt(sos, ground[0].data)[2000:-2000]
    b = scipy.signal.sosfiltfilt(sos, corrected[0].data)[2000:-2000]
    raw = scipy.signal.sosfiltfilt(sos, recorded[0].data)[2000:-2000]
    assert np.sqrt(np.mean((a - b) ** 2)) < 0.01 * np.sqrt(np.mean(a**2))
    assert np.sqrt(np.mean((a - raw) ** 2)) > 0.05 * np.sqrt(np.mean(a**2))  # the LVL did act
    assert "apply_lvl_response(sensor='SP2')" in recorded[0].stats.processing[-1]
    note = corrected[0].stats.processing[-1]
    f1 = eigenmodes(fig13).horizontal_frequencies_hz[0]
    assert "remove_lvl_response(sensor='SP2', water_level=0.001)" in note and f"{f1:.2f}" in note
    assert len(corrected[0].stats.processing) == 2 and not ground[0].stats.get("processing")
    with pytest.raises(ConfigError):
        remove_lvl_response(recorded, fig13, sensor="SP2", water_level=1.5)


def test_the_lvl_filter_does_not_wrap_around(fig13):
    """An impulse 1 s before the end of a 20 s record, through the LVL: the ringing after
    it does not reach the start of the record (the FFT is zero-padded to twice the length),
    which keeps only the hysteretic loss's acausal tail (below 1e-6); an unpadded FFT put
    the ringing there at 1e-3 of the peak.  Removal undoes the response there too."""
    fs, n = 200.0, 4000
    x = np.zeros(n)
    x[-200] = 1.0
    st = obspy.Stream([obspy.Trace(x, header={"sampling_rate": fs})])
    out = apply_lvl_response(st, fig13, sensor="SP2")[0].data
    peak = np.abs(out).max()
    assert np.abs(out[:1000]).max() < 1e-6 * peak and np.abs(out[-190:]).max() > 1e-3 * peak
    f = np.fft.rfftfreq(n, 1 / fs)
    f[0] = f[1] * 1e-3
    h = channel_lvl_response(fig13, f, sensor="SP2")
    circular = np.fft.irfft(np.fft.rfft(x) * h, n)
    assert np.abs(circular[:20]).max() > 1e-3 * peak
    back = remove_lvl_response(apply_lvl_response(st, fig13, sensor="SP2"), fig13, sensor="SP2")
    assert np.abs(back[0].data[:1000]).max() < 1e-6
