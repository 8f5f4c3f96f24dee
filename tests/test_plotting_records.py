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
