"""Figures of resonances in records (Sects. 3.3-3.4): relative transfer functions and
resonance tracks."""

from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from seislvl.plotting import plot_relative_transfer, plot_track


def test_plot_relative_transfer_with_picks():
    f = np.linspace(1, 50, 100)
    h1 = np.ones((3, 3, f.size), dtype=complex)
    tf = SimpleNamespace(freq_hz=f, h1=h1, coherence=np.ones((3, f.size)))
    fig = plot_relative_transfer(tf, SimpleNamespace(freq_hz=[10.0, 20.0]))
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    assert len(fig.axes[0].lines) == 3 + 2  # three components and two picks
    plt.close(fig)


def test_plot_track_in_hours():
    track = SimpleNamespace(
        start_times=[0.0, 3600.0, 7200.0],
        freq_hz=np.array([[45.0, 47.0], [45.2, 47.1], [45.1, 46.9]]),
        scatter_hz=np.array([0.1, 0.1]),
    )
    ax = plot_track(track)
    assert len(ax.lines) == 2 and list(ax.lines[0].get_xdata()) == [0.0, 1.0, 2.0]
    plt.close(ax.figure)


def test_phase_is_not_drawn_where_the_coherence_is_low():
    """Above about 50 Hz the measured phase is +-180 deg wrap noise: it is masked (NaN) where
    the coherence is below PHASE_MIN_COHERENCE, and the legend says so."""
    from seislvl.plotting.records import PHASE_MIN_COHERENCE

    f = np.linspace(1, 100, 200)
    rng = np.random.default_rng(0)
    h1 = np.exp(1j * rng.uniform(-np.pi, np.pi, (3, 3, f.size)))
    coherence = np.where(f < 50, 0.99, 0.1) * np.ones((3, 1))
    coherence[2, f < 10] = PHASE_MIN_COHERENCE  # at the threshold: still drawn
    tf = SimpleNamespace(freq_hz=f, h1=h1, coherence=coherence)
    fig = plot_relative_transfer(tf)
    phase = fig.axes[1]
    for i, line in enumerate(phase.lines[:3]):
        y = np.asarray(line.get_ydata(), dtype=float)
        assert np.isnan(y[f >= 50]).all()
        np.testing.assert_allclose(y[f < 50], np.degrees(np.angle(h1[i, i, f < 50])))
    title = phase.get_legend().get_title().get_text()
    assert f"coherence >= {PHASE_MIN_COHERENCE:g}" in title
    coh = fig.axes[2]
    assert any(ln.get_ydata()[0] == PHASE_MIN_COHERENCE for ln in coh.lines[3:])
    plt.close(fig)


def test_the_picks_are_labelled_on_the_psd_and_transfer_figures():
    """The dotted pick lines carry a legend entry, once, on the PSD and on the transfer
    function's gain panel."""
    from seislvl.model import get_preset
    from seislvl.records import analyse_records, synthetic_lab_record

    config = get_preset("fig14").config
    rec = synthetic_lab_record(config, hours=0.1, seed=3)
    for reference in (None, rec.reference):
        a = analyse_records(config, rec.test, reference, window_s=0)
        drawn = a.plot()
        labels = [t.get_text() for ax in drawn.figure.axes if ax.get_legend()
                  for t in ax.get_legend().get_texts()]  # fmt: skip
        assert labels.count("picked resonance") == 1, reference is None
        plt.close(drawn.figure)
