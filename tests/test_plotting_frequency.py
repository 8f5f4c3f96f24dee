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
