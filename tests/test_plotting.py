"""Plots take result objects and an optional Axes, and return what they drew on."""

import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from seislvl.modes import eigenmodes
from seislvl.plotting import plot_ladder, plot_mode_shape, plot_modes, plot_sweep
from seislvl.sweeps import sweep
from seislvl.validation import validation_ladder


def test_plot_modes_on_given_axes(fig13):
    fig, ax = plt.subplots()
    assert plot_modes(eigenmodes(fig13), ax=ax, title="t") is ax
    assert len(ax.lines) == 21
    plt.close(fig)


def test_plot_modes_new_figure_with_zero_modes():
    step = validation_ladder()[0]
    ax = plot_modes(step.modes)
    assert isinstance(ax, Axes) and len(ax.lines) == 2
    plt.close(ax.figure)


def test_plot_ladder_and_shape_and_sweep(fig13):
    fig = plot_ladder(validation_ladder())
    assert isinstance(fig, Figure) and len(fig.axes) == 6
    plt.close(fig)
    modes = eigenmodes(fig13)
    ax = plot_mode_shape(fig13, modes, modes.horizontal_pair()[0])
    assert "Hz" in ax.get_title() and len(ax.patches) >= 1
    plt.close(ax.figure)
    ax = plot_sweep(sweep(fig13, "c_g", n=4), measured_hz=[45.4])
    assert ax.get_xscale() == "log"
    plt.close(ax.figure)
