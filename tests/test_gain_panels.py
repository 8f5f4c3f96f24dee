"""One gain panel per output (seislvl.plotting.gain_panels)."""

import matplotlib.pyplot as plt
import numpy as np

from seislvl.frequency import selected_response
from seislvl.frequency.outputs import gain_plot_pairs
from seislvl.plotting import plot_gain_panels


def test_six_sensors_six_panels_with_a_measured_curve(fig13):
    tf = selected_response(fig13, np.geomspace(1, 100, 50), output="sensors")
    pairs = gain_plot_pairs(tf)
    measured = {"SP1": (np.array([10.0, 40.0, 80.0]), np.array([1.0, 2.0, 20.0]))}
    fig = plot_gain_panels(tf, pairs, measured=measured, title="sensors")
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in shown] == [f"{o} / {i}" for o, i in pairs]
    assert [len(ax.get_lines()) for ax in shown] == [1, 1, 1, 2, 1, 1]
    np.testing.assert_allclose(shown[0].get_lines()[0].get_ydata(), tf.gain[0, 1])
    plt.close(fig)


def test_unused_panels_are_hidden(fig13):
    tf = selected_response(fig13, np.geomspace(1, 100, 20), output="sensors")
    fig = plot_gain_panels(tf, gain_plot_pairs(tf)[:4], ncols=3)
    assert len(fig.axes) == 6 and sum(ax.get_visible() for ax in fig.axes) == 4
    plt.close(fig)
