"""The six SEIS sensors on the LVL: the default layout (Sect. 2), sensor checks, SEED
orientations, the inventory and the layout variants."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frames import rotation_about_vertical
from seislvl.frequency import (
    SP_RADIUS_M,
    VBB_RADIUS_M,
    Sensor,
    SensorLayout,
    axis_from_azimuth_dip,
    condition_number,
    default_layout,
    layout_from_inventory,
    layout_variants,
    transfer_matrix,
    with_channel_orientation,
)
from seislvl.frequency.layout import vbb_inertia_ratio
from seislvl.model import LEG_AZIMUTHS_DEG

F = np.array([0.5, 5.0, 20.0, 45.0])


def test_vbb_inertia_ratio_is_1p06():
    """Appendix: J = 2.56e-4 kg m^2, D = 0.0256 m, m = 190 g give (J - mD^2)/(mD^2) ~ 1.06."""
    assert vbb_inertia_ratio() == pytest.approx(1.06, abs=0.005)


def test_default_layout_geometry():
    """Sect. 2: VBB masses half-way to the ring at 120 deg, axes 30 deg from horizontal; SPs
    21.65 cm apart at 120 deg; named as the InSight channels: SP1 vertical, SP2/SP3
    horizontal 120 deg apart (Table 1 footnote)."""
    lay = default_layout()
    assert lay.names == ("VBB U", "VBB V", "VBB W", "SP1", "SP2", "SP3")
    vbb = np.array([s.position_m for s in lay.sensors[:3]])
    assert np.allclose(np.hypot(vbb[:, 0], vbb[:, 1]), 0.0625)
    for s in lay.sensors[:3]:
        assert math.degrees(math.asin(s.axis[2])) == pytest.approx(30.0)
        assert float(s.arm @ [0, 0, 1]) == pytest.approx(math.cos(math.radians(30)))
    sp = np.array([s.position_m for s in lay.sensors[3:]])
    d = np.linalg.norm(sp[:, None] - sp[None], axis=-1)
    assert d[np.triu_indices(3, 1)] == pytest.approx([0.2165] * 3, abs=1e-4)
    sp1, sp2, sp3 = (np.array(s.axis) for s in lay.sensors[3:])
    assert math.degrees(math.acos(sp2 @ sp3)) == pytest.approx(120.0)
    assert sp1 == pytest.approx([0, 0, 1])
    assert all(s.source for s in lay.sensors)


def test_sensor_validation():
    with pytest.raises(ConfigError, match="axis"):
        Sensor("x", (0, 0, 0), (0, 0, 0))
    with pytest.raises(ConfigError, match="gain"):
        Sensor("x", (0, 0, 0), (1, 0, 0), gain=0.0)
    with pytest.raises(ConfigError, match="distinct"):
        SensorLayout((Sensor("a", (0, 0, 0), (1, 0, 0)),) * 2)
    with pytest.raises(ConfigError, match="sensor"):
        default_layout().sensor("VBB X")
    with pytest.raises(ConfigError, match="vertical"):
        Sensor("p", (0, 0, 0), (0, 0, 1), arm_m=0.02, inertia_ratio=1.0).pivot  # noqa: B018


def test_axis_from_azimuth_dip():
    assert axis_from_azimuth_dip(0.0, 0.0) == pytest.approx([1, 0, 0])  # north = +X
    assert axis_from_azimuth_dip(90.0, 0.0) == pytest.approx([0, -1, 0])  # east = -Y (Z up)
    assert axis_from_azimuth_dip(0.0, 90.0) == pytest.approx([0, 0, -1])  # dip down
    assert axis_from_azimuth_dip(90.0, 0.0, x_azimuth_deg=90.0) == pytest.approx([1, 0, 0])


def test_real_vbb_orientations_give_well_conditioned_translation(vbb_inventory_path):
    """The real U/V/W azimuths and dips (135.1/-29.4, 15.0/-29.2, 255.0/-29.7) span the
    three translations well: condition number of the VBB translation block about 1.26."""
    import obspy

    lay = layout_from_inventory(obspy.read_inventory(str(vbb_inventory_path)))
    u = lay.sensor("VBB U")
    assert u.axis == pytest.approx(axis_from_azimuth_dip(135.1, -29.4), abs=1e-12)
    t = transfer_matrix(lay, F)
    assert np.linalg.cond(t[:3, :3, 0]) < 1.5
    assert np.all(np.isfinite(condition_number(t)))
    with pytest.raises(ConfigError, match="channel"):
        layout_from_inventory(
            obspy.read_inventory(str(vbb_inventory_path)), channels=("BHZ", "BHV", "BHW")
        )


def test_default_positions_are_turned_about_the_vertical():
    """VBBs at 60/180/300 deg on the 6.25 cm circle, SPs 30 deg clockwise of a leg on the
    12.5 cm circle: the +X point turned by seislvl.frames."""
    lay = default_layout()
    for s, az in zip(lay.sensors[:3], (60.0, 180.0, 300.0), strict=True):
        expected = rotation_about_vertical(az) @ [VBB_RADIUS_M, 0.0, 0.0]
        assert s.position_m == pytest.approx(expected, abs=1e-15)
    for s, leg in zip(lay.sensors[3:], (3, 1, 2), strict=True):
        expected = rotation_about_vertical(LEG_AZIMUTHS_DEG[leg - 1] - 30.0) @ [SP_RADIUS_M, 0, 0]
        assert s.position_m == pytest.approx(expected, abs=1e-15)


def test_axis_from_azimuth_dip_turns_with_the_lvl_frame():
    """Turning the LVL's +X by x_azimuth turns every axis the other way about the vertical."""
    for az, dip, x_az in ((135.1, -29.4, 0.0), (15.0, -29.2, 40.0), (255.0, 60.0, -75.0)):
        a = axis_from_azimuth_dip(az, dip, x_azimuth_deg=x_az)
        b = rotation_about_vertical(x_az) @ axis_from_azimuth_dip(az, dip)
        assert a == pytest.approx(b, abs=1e-15) and np.linalg.norm(a) == pytest.approx(1.0)
        assert math.degrees(math.asin(-a[2])) == pytest.approx(dip)


def test_with_channel_orientation_moves_a_vbb_along_its_axis():
    lay = with_channel_orientation(default_layout(), "VBB U", 90.0, -30.0)
    u = lay.sensor("VBB U")
    assert u.axis == pytest.approx(axis_from_azimuth_dip(90.0, -30.0), abs=1e-15)
    assert u.position_m == pytest.approx((0.0, -VBB_RADIUS_M, 0.0), abs=1e-15)  # east = -Y
    sp = with_channel_orientation(default_layout(), "SP2", 45.0, 0.0).sensor("SP2")
    assert sp.position_m == default_layout().sensor("SP2").position_m
    with pytest.raises(ConfigError):
        with_channel_orientation(default_layout(), "VBB U", math.nan, 0.0)


def test_layout_variants_change_one_quantity_each():
    variants = layout_variants()
    base = variants["default"]
    assert next(iter(variants)) == "default"
    assert variants["Eq. 31 rotation terms off"] == dataclasses.replace(
        base, rotation_sensitivity=False
    )
    up = variants["VBB masses +5 cm"]
    for a, b in zip(base.sensors, up.sensors, strict=True):
        dz = 0.05 if a.is_pendulum else 0.0
        assert b.position_m == pytest.approx(np.add(a.position_m, (0, 0, dz)))
    swapped = [k for k in variants if k.startswith("vertical SP by leg")]
    assert swapped == ["vertical SP by leg 1", "vertical SP by leg 2"]
    lay = variants["vertical SP by leg 1"]
    assert lay.sensor("SP1").position_m == base.sensor("SP2").position_m
    assert lay.sensor("SP2").position_m == base.sensor("SP1").position_m


def test_sensor_layout_follows_the_result_protocol(tmp_path):
    """A layout prints its table (what ``seislvl layout`` shows), gives the TOML/JSON view
    that loads back to the same layout, and draws its sensors from above."""
    import json

    import matplotlib.pyplot as plt

    from seislvl.canvas import Plot
    from seislvl.frequency import default_layout, layout_from_dict

    lay = default_layout()
    text = str(lay)
    assert text == lay.format_text() and len(text.splitlines()) == len(lay.sensors) + 2
    assert all(name in text for name in lay.names)
    back = layout_from_dict(json.loads(json.dumps(lay.to_dict())))
    assert back.to_dict() == lay.to_dict() and back.names == lay.names
    drawn = lay.plot()
    assert isinstance(drawn, Plot) and len(drawn.lines) >= len(lay.sensors)
    plt.close(drawn.figure)
