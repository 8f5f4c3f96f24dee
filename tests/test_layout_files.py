"""Sensor layouts as TOML files: exact round trip, strict types."""

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import default_layout, layout_from_dict, layout_to_dict, transfer_matrix

F = np.array([0.5, 5.0, 20.0, 45.0])


def test_layout_toml_round_trip_is_exact(tmp_path):
    from seislvl.frequency import load_layout, save_layout

    lay = default_layout()
    save_layout(lay, tmp_path / "lay.toml")
    back = load_layout(tmp_path / "lay.toml")
    assert back.names == lay.names
    for a, b in zip(lay.sensors, back.sensors, strict=True):
        assert a.position_m == b.position_m and a.axis == b.axis and a.source == b.source
        assert a.inertia_ratio == b.inertia_ratio and a.is_pendulum == b.is_pendulum
        assert not a.is_pendulum or np.array_equal(a.arm, b.arm)
    assert np.array_equal(transfer_matrix(lay, F), transfer_matrix(back, F))


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ('[[sensor]]\nname = "A"\nposition_m = [0, 0, "x"]\naxis = [1, 0, 0]\n', "position_m"),
        (
            '[[sensor]]\nname = "A"\nposition_m = [0, 0, 0]\naxis = [1, 0, 0]\ngain = true\n',
            "gain",
        ),
        ('[[sensor]]\nname = "A"\nposition_m = [0, 0, 0]\naxis = [0, 0, 0]\n', "axis"),
        ('[[sensor]]\nname = "A"\nposition_m = [0, 0, 0]\naxis = [1, 0, 0]\nmass = 1\n', "mass"),
        (
            'rotation_sensitivity = "yes"\n[[sensor]]\nname = "A"\nposition_m = [0, 0, 0]\n'
            "axis = [1, 0, 0]\n",
            "rotation_sensitivity",
        ),
        (
            '[[sensor]]\nname = "A"\nposition_m = [0, 0, 0]\naxis = [1, 0, 0]\narm_m = 0.02\n'
            "inertia_ratio = 1.0\narm_direction = [1, 0, 0]\n",
            "arm_direction",
        ),
        ("gravity_m_s2 = 3.7\n", "sensor"),
    ],
)
def test_layout_file_with_a_bad_field_names_it(tmp_path, text, field):
    """Strict types: a string, a boolean for a number or an arm along the axis is refused
    with the field's name."""
    from seislvl.frequency import load_layout

    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=field):
        load_layout(path)
    path.write_bytes(b"\xff\xfe not utf-8")
    with pytest.raises(ConfigError, match="layout file"):
        load_layout(path)


def test_plain_data_round_trip():
    lay = default_layout()
    d = layout_to_dict(lay)
    assert set(d) == {"gravity_m_s2", "rotation_sensitivity", "sensor"}
    back = layout_from_dict(d)
    assert layout_to_dict(back) == d and back.names == lay.names
    assert np.array_equal(transfer_matrix(back, F), transfer_matrix(lay, F))
    with pytest.raises(ConfigError, match="gravity"):
        layout_from_dict({**d, "gravity": 3.7})
