"""Figures of the frequency and response stages: transfer-function gains and the condition
number of the six-sensor transfer matrix."""

import matplotlib.pyplot as plt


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

    from seislvl.errors import DataError
    from seislvl.frequency import load_measured_gain

    bad = tmp_path / "bad.csv"
    bad.write_text("1,2,3\n")
    with pytest.raises(DataError):
        load_measured_gain(str(bad))
    bad.write_text("0,1\n1,2\n")
    with pytest.raises(DataError, match="frequencies"):
        load_measured_gain(str(bad))


def _overlaps(boxes):
    """Pairs of tick-label boxes that overlap (in display pixels)."""
    return [
        (a, b)
        for k, a in enumerate(boxes)
        for b in boxes[k + 1 :]
        if a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1
    ]


def _label_boxes(ax, which):
    """Display boxes of the drawn, non-empty tick labels of one axis of ``ax``."""
    axis = ax.xaxis if which == "x" else ax.yaxis
    lo, hi = sorted(ax.get_xlim() if which == "x" else ax.get_ylim())
    renderer = ax.figure.canvas.get_renderer()
    boxes = []
    for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
        label = tick.label1
        if label.get_visible() and label.get_text() and lo <= tick.get_loc() <= hi:
            boxes.append(label.get_window_extent(renderer))
    return boxes


def test_each_curve_has_its_own_colour(fig13):
    """x and y were both drawn in red: the y curve could not be seen under x."""
    import numpy as np

    from seislvl.frequency import frequency_response
    from seislvl.plotting import plot_transfer_gain

    tf = frequency_response(fig13, np.geomspace(1, 100, 100))
    pairs = [("platform x", "ground x"), ("platform y", "ground y")]
    ax = plot_transfer_gain(tf, pairs, measured={"platform y": (np.array([10.0, 40.0]),) * 2})
    model = [ln for ln in ax.lines if ln.get_label().startswith("model")]
    measured = [ln for ln in ax.lines if ln.get_label().startswith("measured")]
    assert len({ln.get_color() for ln in model}) == 2
    # a measured curve takes the colour of its output's model curve
    assert measured[0].get_color() == model[1].get_color()
    again = plot_transfer_gain(tf, pairs)  # a stable cycle: the same colours every time
    assert [ln.get_color() for ln in again.lines] == [ln.get_color() for ln in model]
    plt.close("all")


def test_gain_and_phase_panels_share_the_frequency_axis(fig13):
    import numpy as np

    from seislvl.frequency import frequency_response
    from seislvl.plotting import plot_transfer_gain_phase

    tf = frequency_response(fig13, np.geomspace(1, 100, 100))
    pairs = [("platform x", "ground x"), ("platform y", "ground y")]
    fig = plot_transfer_gain_phase(tf, pairs, title="t")
    gain, phase = fig.axes
    assert gain.get_yscale() == "log" and phase.get_xscale() == "log"
    assert phase.get_ylabel() == "phase [deg]" and phase.get_xlabel() == "frequency [Hz]"
    assert gain.get_shared_x_axes().joined(gain, phase)
    np.testing.assert_allclose(phase.lines[1].get_ydata(), tf.phase_deg[1, 1])
    assert [ln.get_color() for ln in gain.lines] == [ln.get_color() for ln in phase.lines]
    plt.close(fig)


def test_log_tick_labels_do_not_overlap(fig13):
    """A measured curve over 20-60 Hz: Matplotlib labelled 2, 3, 4, 6 x 10^1 on both axes,
    which ran into each other in a narrow panel."""
    import numpy as np

    from seislvl.frequency import frequency_response
    from seislvl.plotting import plot_gain_panels, plot_transfer_gain_phase

    tf = frequency_response(fig13, np.geomspace(20, 60, 200))
    f_m = np.array([20.0, 30.0, 40.0, 45.0, 50.0, 60.0])
    measured = {"platform x": (f_m, np.array([1.2, 2.0, 8.0, 30.0, 6.0, 1.5]))}
    pairs = [("platform x", "ground x"), ("platform y", "ground y")]
    figs = [
        plot_transfer_gain_phase(tf, pairs, measured=measured, figsize=(3.2, 4.0)),
        plot_gain_panels(tf, pairs * 3, measured=measured),
    ]
    for fig in figs:
        fig.canvas.draw()
        for ax in fig.axes:
            if not ax.get_visible():
                continue
            for which in "xy":
                boxes = _label_boxes(ax, which)
                assert not _overlaps(boxes), (which, [b.bounds for b in boxes])
                assert len(boxes) <= 6
        plt.close(fig)
