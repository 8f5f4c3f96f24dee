"""A record's PSDs as a result (seislvl.records.psd): Welch's estimate against its analytic
limits, and figures that draw the curves they are given."""

import json
import warnings

import matplotlib.pyplot as plt
import numpy as np
import obspy
import pytest
import scipy.signal

from seislvl.errors import ConfigError, SeislvlDeprecationWarning
from seislvl.model import get_preset
from seislvl.plotting import plot_horizontal_psd
from seislvl.records import RecordPSD, analyse_records, record_psd, synthetic_lab_record


def _stream(data, fs):
    return obspy.Stream(
        [
            obspy.Trace(np.asarray(x, float), header={"channel": f"HH{c}", "sampling_rate": fs})
            for x, c in zip(data, "ENZ", strict=True)
        ]
    )


def test_white_noise_has_the_flat_one_sided_level_and_parseval_holds():
    """Unit-variance white noise at fs: the one-sided PSD is 2 sigma^2 / fs, and the PSD
    integrates to the variance (for a sine of amplitude A, A^2/2, at its frequency)."""
    fs, n = 100.0, 200_000
    rng = np.random.default_rng(3)
    t = np.arange(n) / fs
    data = [
        rng.standard_normal(n),
        2.0 * rng.standard_normal(n),
        3.0 * np.sin(2 * np.pi * 12.5 * t) + 0.01 * rng.standard_normal(n),
    ]
    psd = record_psd(_stream(data, fs), segment_s=10.0)
    assert psd.channels == ("HHE", "HHN", "HHZ") and psd.freq_hz[-1] == psd.nyquist_hz == 50.0
    inner = slice(1, -1)
    assert np.median(psd.psd[0, inner]) == pytest.approx(2 / fs, rel=0.05)
    assert np.median(psd.psd[1, inner]) == pytest.approx(4 * 2 / fs, rel=0.05)
    df = psd.freq_hz[1] - psd.freq_hz[0]
    for p, x in zip(psd.psd, data, strict=True):
        assert p.sum() * df == pytest.approx(np.var(x), rel=0.02)
    assert psd.psd[2].sum() * df == pytest.approx(3.0**2 / 2, rel=0.01)
    assert psd.to_dict()["largest"]["HHZ"]["freq_hz"] == pytest.approx(12.5, abs=df)
    assert "HHZ" in str(psd) and json.dumps(psd.to_dict())


def test_psd_scales_as_the_square_of_the_record_without_underflow():
    fs, n = 50.0, 20_000
    rng = np.random.default_rng(0)
    data = rng.standard_normal((3, n))
    base = record_psd(_stream(data, fs), segment_s=20.0).psd
    tiny = record_psd(_stream(data * 1e-150, fs), segment_s=20.0).psd
    assert np.all(tiny > 0)
    np.testing.assert_allclose(tiny, base * 1e-300, rtol=1e-12)


def test_a_segment_outside_the_record_is_refused():
    st = _stream(np.zeros((3, 100)) + np.arange(100), 10.0)
    for bad in (0.5, 11.0):
        with pytest.raises(ConfigError, match="segment_s"):
            record_psd(st, segment_s=bad)


def test_figures_draw_the_curves_they_hold_and_compute_nothing(monkeypatch):
    rec = synthetic_lab_record(get_preset("fig13").config, hours=0.05, seed=2)
    analysis = analyse_records(get_preset("fig13").config, rec.test, None, segment_s=10.0)
    assert isinstance(analysis.psd, RecordPSD) and analysis.picks.method == "psd"

    def no_welch(*args, **kwargs):
        raise AssertionError("a figure recomputed a spectrum")

    monkeypatch.setattr(scipy.signal, "welch", no_welch)
    monkeypatch.setattr(scipy.signal, "csd", no_welch)
    plot = analysis.plot()
    lines = plot.ax.get_lines()
    np.testing.assert_array_equal(lines[0].get_ydata(), analysis.psd.psd[0])
    drawn = {round(float(ln.get_xdata()[0]), 6) for ln in lines[3:]}
    assert {round(float(f), 6) for f in analysis.picks.freq_hz} <= drawn
    plt.close(plot.figure)
    with pytest.raises(ConfigError, match="segment_s"):
        plot_horizontal_psd(analysis.psd, segment_s=5.0)


def test_a_stream_still_plots_with_a_warning():
    rec = synthetic_lab_record(get_preset("fig13").config, hours=0.02, seed=0)
    with pytest.warns(SeislvlDeprecationWarning, match="record_psd"):
        ax = plot_horizontal_psd(rec.test, segment_s=5.0, units="m/s")
    assert len(ax.get_lines()) == 3 and "m/s" in ax.get_ylabel()
    plt.close(ax.figure)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        plt.close(record_psd(rec.test, segment_s=5.0).plot().figure)
