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


def _zero_markers(ax):
    """The lines of ``ax`` drawn in axes coordinates along y (at the axis edge)."""
    return [ln for ln in ax.lines if ln.get_transform() == ax.get_xaxis_transform()]


def test_zero_hz_modes_sit_on_the_axis_edge_not_at_a_frequency():
    """Step (a) has only 0 Hz modes: they were drawn at 1 Hz on the log axis (and others at
    a third of the lowest mode), as if they had that frequency."""
    steps = validation_ladder()
    for step in steps:
        ax = plot_modes(step.modes)
        zeros = _zero_markers(ax)
        assert len(zeros) == step.n_zero_modes
        assert all(ln.get_ydata()[0] == 0.0 and not ln.get_clip_on() for ln in zeros)
        drawn = [ln.get_ydata()[0] for ln in ax.lines if ln not in zeros]
        positive = step.modes.frequencies_hz[step.modes.frequencies_hz > 0]
        assert sorted(drawn) == sorted(positive)  # every other mode at its own frequency
        if step.n_zero_modes:
            labels = [t.get_text() for t in ax.get_legend().get_texts()]
            assert any("0 Hz" in t for t in labels)
        plt.close(ax.figure)


def test_every_kind_of_mode_has_its_own_colour():
    """'horizontal translation' and 'translation X' were both tab:blue."""
    from seislvl.plotting.model import MODE_KINDS

    colours = [c for _, c in MODE_KINDS.values()]
    assert len(set(colours)) == len(colours)
    fig = plot_ladder(validation_ladder())
    (legend,) = fig.legends
    handles = legend.legend_handles
    kinds = [h for h in handles if h.get_marker() == "o"]
    assert len({h.get_color() for h in kinds}) == len(kinds) >= 5
    assert any("0 Hz" in t.get_text() for t in legend.get_texts())
    assert all(ax.get_legend() is None for ax in fig.axes)  # one legend, hiding no data
    plt.close(fig)
