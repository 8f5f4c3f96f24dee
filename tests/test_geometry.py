"""Ground tilt from leg lengths and the inverse (Table 1 tilt columns, Sect. 2)."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from seislvl.errors import ConfigError
from seislvl.model import TABLE1, ground_tilt, leg_axis_xy, level_leg_lengths


@pytest.mark.parametrize("row", TABLE1, ids=lambda r: f"row{r.number}")
def test_table1_tilts_within_0p2_degree(row):
    """Table 1 prints tilts to 0.1 degree; the plane through the feet reproduces them."""
    t = ground_tilt(row.leg_lengths_m)
    assert t.tilt_x_deg == pytest.approx(row.tilt_x_deg, abs=0.2)
    assert t.tilt_y_deg == pytest.approx(row.tilt_y_deg, abs=0.2)


def test_fifteen_degrees_is_50p2_mm_over_1p5_r():
    lengths = level_leg_lengths(15.0, 0.0)
    assert lengths[0] == pytest.approx(0.0755)
    assert lengths[1] - lengths[0] == pytest.approx(1.5 * 0.125 * math.tan(math.radians(15)))
    assert lengths[1] == pytest.approx(0.1257, abs=5e-5)  # Table 1 row 2
    assert lengths[1] == lengths[2]


def test_leg_layout_clockwise_from_x():
    xy = leg_axis_xy(0.125)
    assert xy[0] == pytest.approx([0.125, 0.0])
    assert xy[1, 1] < 0 < xy[2, 1]  # leg 2 at -120 deg: clockwise seen from the top
    assert xy[1, 0] == pytest.approx(xy[2, 0])


def test_mirror_symmetry_flips_tilt_y():
    a = ground_tilt((0.08, 0.11, 0.09))
    b = ground_tilt((0.08, 0.09, 0.11))
    assert b.tilt_y_deg == pytest.approx(-a.tilt_y_deg)
    assert b.tilt_x_deg == pytest.approx(a.tilt_x_deg)


def test_equal_legs_are_flat():
    t = ground_tilt((0.1, 0.1, 0.1))
    assert t.tilt_x_deg == 0.0 and t.tilt_y_deg == 0.0 and math.isnan(t.downhill_azimuth_deg)


@given(
    r=st.floats(0.0, 15.0 - 1e-6),
    az=st.floats(-180.0, 180.0),
)
def test_level_then_tilt_round_trip(r, az):
    slope = math.tan(math.radians(r))
    tx = math.degrees(math.atan(slope * math.cos(math.radians(az))))
    ty = math.degrees(math.atan(slope * math.sin(math.radians(az))))
    lengths = level_leg_lengths(tx, ty)
    assert min(lengths) == pytest.approx(0.0755)
    t = ground_tilt(lengths)
    assert t.tilt_x_deg == pytest.approx(tx, abs=1e-9)
    assert t.tilt_y_deg == pytest.approx(ty, abs=1e-9)


@pytest.mark.parametrize(("tx", "ty"), [(15.5, 0.0), (11.0, 11.0), (math.nan, 0.0), (0.0, 95.0)])
def test_level_rejects_beyond_design(tx, ty):
    with pytest.raises(ConfigError):
        level_leg_lengths(tx, ty)


def test_level_rejects_stroke_overrun():
    with pytest.raises(ConfigError, match="stroke"):
        level_leg_lengths(14.0, 0.0, shortest_m=0.12)


def test_tilt_rejects_bad_input():
    with pytest.raises(ConfigError):
        ground_tilt((0.1, 0.1))
    with pytest.raises(ConfigError):
        ground_tilt((0.1, math.nan, 0.1))


def test_ground_tilt_result_protocol():
    import json

    import matplotlib.pyplot as plt

    from seislvl.model import Result

    t = ground_tilt(TABLE1[1].leg_lengths_m)
    assert isinstance(t, Result)
    assert t.to_dict() == {
        "tilt_x_deg": t.tilt_x_deg,
        "tilt_y_deg": t.tilt_y_deg,
        "total_deg": t.total_deg,
    }
    assert json.loads(json.dumps(t.to_dict())) == t.to_dict()
    assert str(t) == "tilt X 14.99 deg, tilt Y 0.00 deg, total 14.99 deg"  # Table 1: 15
    ax = t.plot().ax
    assert len(ax.patches) == 1  # the arrow down the slope
    plt.close(ax.figure)
    flat = ground_tilt((0.0755,) * 3)
    ax = flat.plot().ax
    assert not ax.patches  # no downhill direction on flat ground
    plt.close(ax.figure)
