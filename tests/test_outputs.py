"""Transfer-function outputs and inputs (seislvl.frequency.outputs): platform, sensors, a point;
rigid or one-foot ground motion; the views seislvl tf prints, writes and draws."""

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import default_layout, frequency_grid, peak_gains, selected_response
from seislvl.frequency.outputs import gain_phase_columns, gain_plot_pairs, output_kind
from seislvl.frequency.transfer import PLATFORM_OUTPUTS

FREQ = np.geomspace(1.0, 100.0, 60)


def test_frequency_grid_is_log_spaced_from_a_positive_start_and_linear_from_zero():
    f = frequency_grid(0.1, 100.0, 4)
    assert f == pytest.approx([0.1, 1.0, 10.0, 100.0])
    assert frequency_grid(0.0, 30.0, 4) == pytest.approx([0.0, 10.0, 20.0, 30.0])


@pytest.mark.parametrize(
    ("fmin", "fmax", "n"), [(10.0, 1.0, 5), (1.0, 1.0, 5), (-1.0, 1.0, 5), (0.0, np.inf, 5),
                            (0.0, 1.0, 1)],
)  # fmt: skip
def test_frequency_grid_refuses_bad_ranges(fmin, fmax, n):
    with pytest.raises(ConfigError):
        frequency_grid(fmin, fmax, n)


def test_output_kind():
    names = default_layout().names
    assert output_kind("platform", names) == "platform"
    assert output_kind("sensors", names) == "sensors"
    assert output_kind("VBB U", names) == "sensor"
    assert output_kind("0.05,0,0", names) == "point"
    assert output_kind((0.0, 0.0, 0.01), names) == "point"
    for bad in ("nowhere", "1,2", "a,b,c", ""):
        with pytest.raises(ConfigError, match="output"):
            output_kind(bad, names)


def test_platform_sensors_and_one_sensor(fig13):
    tf = selected_response(fig13, FREQ)
    assert tf.values.shape == (6, 3, FREQ.size) and tf.output_names == PLATFORM_OUTPUTS
    assert tf.input_names == ("ground x", "ground y", "ground z")
    sensors = selected_response(fig13, FREQ, output="sensors")
    assert sensors.output_names == default_layout().names
    sp1 = selected_response(fig13, FREQ, output="SP1")
    assert sp1.output_names == ("SP1",)
    np.testing.assert_allclose(sp1.values[0], sensors.values[3])


def test_a_point_at_the_cog_moves_as_the_platform_translation(fig13):
    point = selected_response(fig13, FREQ, output="0,0,0")
    platform = selected_response(fig13, FREQ)
    assert point.output_names == ("point x", "point y", "point z")
    np.testing.assert_allclose(point.values, platform.values[:3], rtol=1e-9, atol=1e-12)


def test_the_three_feet_add_up_to_the_rigid_ground_motion(fig13):
    """The model is linear: moving every foot alike is the sum of moving each alone."""
    rigid = selected_response(fig13, FREQ)
    feet = [selected_response(fig13, FREQ, input=f"foot{k}") for k in (1, 2, 3)]
    assert feet[1].input_names == ("foot2 x", "foot2 y", "foot2 z")
    total = sum(tf.values for tf in feet)
    np.testing.assert_allclose(total, rigid.values, rtol=1e-7, atol=1e-9)


def test_bad_outputs_and_inputs_are_refused(fig13):
    with pytest.raises(ConfigError, match="input"):
        selected_response(fig13, FREQ, input="foot4")
    with pytest.raises(ConfigError, match=r"output.*x,y,z in metres"):
        selected_response(fig13, FREQ, output="0,0,11")
    with pytest.raises(ConfigError, match="output"):
        selected_response(fig13, FREQ, output="SP9")


def test_peak_gains_and_the_table(fig13):
    tf = selected_response(fig13, frequency_grid(0.1, 100.0, 2000))
    peaks = peak_gains(tf)
    assert [p.output for p in peaks] == list(tf.output_names)
    x = peaks[0]
    assert x.input == "ground x" and 44 < x.freq_hz < 47 and x.gain == tf.gain.max(axis=(1, 2))[0]
    header, table = gain_phase_columns(tf)
    assert table.shape == (2000, 1 + 2 * 6 * 3) and header[0] == "freq_hz"
    assert header[1:3] == ["gain platform x / ground x", "phase_deg platform x / ground x"]
    np.testing.assert_allclose(table[:, 1], tf.gain[0, 0])
    np.testing.assert_allclose(table[:, 2], tf.phase_deg[0, 0])


def test_plot_pairs_horizontal_gains_or_every_sensor(fig13):
    assert gain_plot_pairs(selected_response(fig13, FREQ)) == [
        ("platform x", "ground x"),
        ("platform y", "ground y"),
    ]
    foot = selected_response(fig13, FREQ, output="0.05,0,0", input="foot2")
    assert gain_plot_pairs(foot) == [("point x", "foot2 x"), ("point y", "foot2 y")]
    pairs = gain_plot_pairs(selected_response(fig13, FREQ, output="sensors"))
    assert [o for o, _ in pairs] == list(default_layout().names)
    assert dict(pairs)["SP1"] == "ground z"  # SP1 is the vertical SP
    assert dict(pairs)["SP2"] != "ground z"
