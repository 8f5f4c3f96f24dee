"""Plots take result objects and an optional Axes, and return what they drew on."""

import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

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


def test_plot_transfer_gain_with_measured_and_condition(fig13, tmp_path):
    import numpy as np

    from seislvl.frequency import (
        condition_number,
        default_layout,
        frequency_response,
        load_measured_gain,
        transfer_matrix,
    )
    from seislvl.plotting import plot_condition_number, plot_transfer_gain

    path = tmp_path / "m.csv"
    path.write_text("# measured\n10, 1.1\n45, 30\n")
    f_m, g_m = load_measured_gain(str(path))
    tf = frequency_response(fig13, np.linspace(5, 80, 200))
    ax = plot_transfer_gain(
        tf,
        [("platform x", "ground x"), ("platform y", "ground y")],
        measured={"platform x": (f_m, g_m)},
        offset_decades=1,
    )
    assert len(ax.lines) == 3 and ax.get_yscale() == "log"
    plt.close(ax.figure)
    f = np.geomspace(1, 100, 20)
    ax = plot_condition_number(
        f, condition_number(transfer_matrix(default_layout(), f)), label="default"
    )
    assert len(ax.lines) == 1
    plt.close(ax.figure)


def test_load_measured_gain_errors(tmp_path):
    import pytest

    from seislvl.errors import ConfigError
    from seislvl.frequency import load_measured_gain

    bad = tmp_path / "bad.csv"
    bad.write_text("1,2,3\n")
    with pytest.raises(ConfigError):
        load_measured_gain(str(bad))
    bad.write_text("0,1\n1,2\n")
    with pytest.raises(ConfigError, match="frequencies"):
        load_measured_gain(str(bad))
