"""The HP3 feet and the LVL's feet come from one configuration (Fig. 24 geometry).

Ground motion taken under feet other than the model's would be applied at the wrong points
without a word: the rotation about a horizontal axis is the difference of vertical motion
across the feet, so a 0.125 m record driving a 0.15 m tripod changes Eq. 20's rotation by the
ratio of the lever arms.  Every path that drives the model with a record refuses the mismatch.
"""

import dataclasses
import json

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.model import get_preset, leg_axis_xy
from seislvl.rotation import (
    FEET_MATCH_TOL_M,
    calibration_monte_carlo,
    check_feet,
    hp3_wavefield,
    lvl_motion_from_sensors,
)


@pytest.fixture(scope="module")
def wide():
    return dataclasses.replace(get_preset("fig13").config, leg_circle_radius_m=0.15)


def test_check_feet_accepts_the_configurations_feet_and_refuses_others(wide):
    check_feet(wide, leg_axis_xy(0.15))
    check_feet(wide, leg_axis_xy(0.15) + 0.5 * FEET_MATCH_TOL_M)
    with pytest.raises(ConfigError, match=r"leg_circle_radius_m.*\[0\.125, 0\.125, 0\.125\]"):
        check_feet(wide, leg_axis_xy(0.125))
    with pytest.raises(ConfigError, match="leg_circle_radius_m"):
        check_feet(wide, leg_axis_xy(0.15) + 2 * FEET_MATCH_TOL_M)
    with pytest.raises(ConfigError, match="leg_circle_radius_m"):
        check_feet(wide, leg_axis_xy(0.15)[:2])


def test_the_model_is_driven_only_at_its_own_feet(wide):
    rec = hp3_wavefield(seed=1, strokes=1, fs_hz=200.0)  # feet at the default 0.125 m
    with pytest.raises(ConfigError, match="leg_circle_radius_m"):
        lvl_motion_from_sensors(wide, rec)
    with pytest.raises(ConfigError, match="leg_circle_radius_m"):
        calibration_monte_carlo(wide, rec, draws=1, one_at_a_time_draws=1)
    same = hp3_wavefield(seed=1, strokes=1, fs_hz=200.0, leg_circle_radius_m=0.15)
    motion = lvl_motion_from_sensors(wide, same)
    assert np.all(np.isfinite(motion.outputs))


def test_hp3_command_builds_the_feet_of_the_configuration(tmp_path, capsys):
    """`seislvl hp3 --set leg_circle_radius_m=0.15` puts the HP3 feet at 0.15 m, and the
    `rotation` command refuses its six-channel record with another configuration."""
    out = tmp_path / "wide"
    args = ["hp3", "--set", "leg_circle_radius_m=0.15", "--distance", "3", "-o", str(out)]
    assert main(args) == 0
    feet = np.array(json.loads((out / "hp3.json").read_text())["feet_xy_m"])
    np.testing.assert_allclose(np.hypot(*feet.T), 0.15, rtol=0, atol=1e-12)
    capsys.readouterr()
    assert main(["rotation", str(out / "six_sensors.mseed")]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "leg_circle_radius_m" in err[0] and "0.15" in err[0]
    assert (
        main(["rotation", str(out / "six_sensors.mseed"), "--set", "leg_circle_radius_m=0.15"]) == 0
    )


def test_the_geometry_beside_a_record_is_read_by_the_library(tmp_path):
    """``record_geometry``: None without an hp3.json, the source azimuth and feet with one,
    DataError for a file that is not what ``seislvl hp3`` writes."""
    from seislvl.errors import DataError
    from seislvl.rotation import record_geometry

    record = tmp_path / "six_sensors.mseed"
    assert record_geometry(record) is None
    meta = tmp_path / "hp3.json"
    feet = leg_axis_xy(0.125).tolist()
    meta.write_text(json.dumps({"source_xy_m": [0.0, 2.0], "feet_xy_m": feet}))
    g = record_geometry(record)
    assert g.source_azimuth_deg == 90.0 and g.feet_xy_m.shape == (3, 2) and g.path == meta
    for bad in (
        "{",
        json.dumps({"feet_xy_m": feet}),
        json.dumps({"source_xy_m": [0, "x"], "feet_xy_m": feet}),
    ):
        meta.write_text(bad)
        with pytest.raises(DataError, match=r"hp3\.json"):
            record_geometry(record)
