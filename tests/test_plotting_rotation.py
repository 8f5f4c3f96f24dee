"""Figures of rotational seismology (Sect. 5.2, Figs. 23-26) take result objects and an
optional Axes or Figure, and return what they drew on."""

from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from seislvl.errors import ConfigError
from seislvl.model import get_preset
from seislvl.plotting import (
    plot_calibration_spectra,
    plot_calibration_traces,
    plot_layout_sensitivity,
    plot_phase_velocity_histogram,
    plot_phase_velocity_histograms,
    plot_rotation_fit,
    plot_time_series,
)
from seislvl.rotation import calibration_monte_carlo, hp3_wavefield


@pytest.fixture(scope="module")
def calibration():
    rec = hp3_wavefield(distance_m=1.0)
    return calibration_monte_carlo(
        get_preset("fig13").config, rec, draws=3, seed=0, one_at_a_time_draws=1
    )


def test_plot_time_series():
    _, ax = plt.subplots()
    x = np.sin(np.arange(200)[None, :] / np.array([[5.0], [7.0]]))
    assert plot_time_series(x, 100.0, labels=("a", "b"), ylabel="m", ax=ax) is ax
    assert len(ax.lines) == 2 and ax.lines[0].get_xdata()[-1] == pytest.approx(1.99)
    assert ax.get_legend() is not None
    single = plot_time_series(x[0], 100.0)
    assert len(single.lines) == 1 and single.get_legend() is None
    with pytest.raises(ConfigError, match="labels"):
        plot_time_series(x, 100.0, labels=("a",))
    plt.close("all")


def test_plot_rotation_fit_uses_the_fit_band():
    t = np.arange(2000) / 500.0
    acc = np.sin(2 * np.pi * 35.0 * t)
    fit = SimpleNamespace(band_hz=(30.0, 40.0), c_m_s=150.0)
    ax = plot_rotation_fit(acc / 150.0, acc, 500.0, fit)
    assert len(ax.lines) == 2 and ax.get_title() == "30-40 Hz"
    mid = slice(500, 1500)
    a, b = ax.lines[0].get_ydata()[mid], ax.lines[1].get_ydata()[mid]
    assert np.abs(a - b).max() < 1e-3 * np.abs(a).max()
    plt.close(ax.figure)


def test_phase_velocity_histograms(calibration):
    fig = plot_phase_velocity_histograms(calibration, frame="both")
    assert isinstance(fig, Figure) and len(fig.axes) == 4
    titles = [ax.get_title() for ax in fig.axes]
    assert any("ground motion" in t for t in titles) and any("platform" in t for t in titles)
    plt.close(fig)
    ax = plot_phase_velocity_histogram(calibration, (10, 20), frame="ground")
    labels = [h.get_label() for h in ax.get_legend().legend_handles]
    assert "true 150 m/s" in labels and any(lab.startswith("no error") for lab in labels)
    plt.close(ax.figure)
    with pytest.raises(ConfigError, match="frame"):
        plot_phase_velocity_histograms(calibration, frame="sky")
    with pytest.raises(ConfigError, match="frame"):
        plot_phase_velocity_histogram(calibration, (10, 20), frame="both")


def test_calibration_spectra_and_traces(calibration):
    fig = plot_calibration_spectra(calibration)
    assert len(fig.axes) == 3 and all(ax.get_xscale() == "log" for ax in fig.axes)
    plt.close(fig)
    fig = plot_calibration_traces(calibration)
    ax1, ax2 = fig.axes
    assert len(ax1.lines) == len(calibration.traces) + 1
    assert len(ax2.lines) == len(calibration.traces) + 2  # with acceleration / c
    plt.close(fig)


def test_calibration_spectra_can_be_read(calibration):
    """Fig. 24 drew 50 comb-like error spectra in grey and the signal in black, each filling a
    band of decades: now per panel the signal and the draws' median error, smoothed in
    log-spaced bins, the draws' spread as a band, in distinct colours, units in SI, and one
    legend outside the panels."""
    from matplotlib.collections import PolyCollection

    from seislvl.plotting.rotation import SPECTRUM_BINS_PER_DECADE

    fig = plot_calibration_spectra(calibration)
    f = calibration.freq_hz
    shown = f[(f > 1.0) & (f < calibration.fs_hz / 2)]
    most = np.ceil(np.log10(shown.max() / shown.min()) * SPECTRUM_BINS_PER_DECADE) + 1
    for ax in fig.axes:
        assert ax.get_yscale() == "log" and ax.get_legend() is None
        assert len(ax.lines) == 2 and all(len(ln.get_xdata()) <= most for ln in ax.lines)
        assert len({ln.get_color() for ln in ax.lines}) == 2
        assert len([c for c in ax.collections if isinstance(c, PolyCollection)]) == 1
        assert "Hz$^{-1}$" in ax.get_ylabel() and "/ Hz" not in ax.get_ylabel()
    (legend,) = fig.legends
    texts = [t.get_text() for t in legend.get_texts()]
    assert any("median" in t for t in texts) and any("signal" in t for t in texts)
    plt.close(fig)


def test_layout_sensitivity_marks_singular_variants():
    rows = [
        {"variant": "default", "rotation_error": {"10-20 Hz": 0.9, "30-40 Hz": 0.4}},
        {"variant": "singular one", "rotation_error": None},
    ]
    ax = plot_layout_sensitivity(rows)
    assert [t.get_text() for t in ax.get_yticklabels()] == ["default", "singular one"]
    assert any("singular" in t.get_text() for t in ax.texts)
    assert len(ax.patches) == 4
    plt.close(ax.figure)
