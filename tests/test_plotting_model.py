"""Figures of the model stage take result objects and an optional Axes, and return what they
drew on."""

import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

import seislvl.plotting
from seislvl.model import eigenmodes, sweep, validation_ladder
from seislvl.plotting import plot_ladder, plot_mode_shape, plot_modes, plot_sweep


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


def test_the_package_keeps_its_names():
    """Every figure function exported before the module was split by stage still is."""
    before = """plot_calibration_spectra plot_calibration_traces plot_condition_number
    plot_horizontal_psd plot_ladder plot_layout_sensitivity plot_mode_shape plot_modes
    plot_phase_velocity_histograms plot_relative_transfer plot_rotation_fit plot_sweep
    plot_track plot_trade_off plot_transfer_gain""".split()
    assert set(before) <= set(seislvl.plotting.__all__)
    assert all(callable(getattr(seislvl.plotting, n)) for n in seislvl.plotting.__all__)
