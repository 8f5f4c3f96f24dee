"""The six SEIS sensors and the transfer matrix of Eq. 22 (with Eq. 31)."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import (
    Sensor,
    SensorLayout,
    axis_from_azimuth_dip,
    condition_number,
    default_layout,
    layout_from_inventory,
    recover_motion,
    sensor_response,
    transfer_matrix,
    vbb_inertia_ratio,
)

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


def test_rigid_motion_recovered_to_machine_precision():
    t = transfer_matrix(default_layout(), F)
    rng = np.random.default_rng(1)
    x = rng.normal(size=(6, F.size)) + 1j * rng.normal(size=(6, F.size))
    y = np.einsum("sjf,jf->sf", t, x)
    assert np.abs(recover_motion(t, y) - x).max() < 1e-10 * np.abs(x).max()
    y3 = np.einsum("sjf,jif->sif", t, x[:, None, :].repeat(2, axis=1))
    assert recover_motion(t, y3).shape == (6, 2, F.size)


def test_pure_translation_reads_the_axis_projection():
    lay = dataclasses.replace(default_layout(), rotation_sensitivity=False)
    t = transfer_matrix(lay, F)
    for k, s in enumerate(lay.sensors):
        assert np.allclose(t[k, :3, 0], s.axis)
        assert np.allclose(t[k, 3:, 0], np.cross(s.position_m, s.axis))


def test_vbb_rotation_terms_of_eq31():
    """The inertial term kappa D is constant, the gravity term falls as 1/f^2; at 10 Hz and
    c = 150 m/s the inertial term is about 2 % of the acceleration (Appendix)."""
    on, off = default_layout(), dataclasses.replace(default_layout(), rotation_sensitivity=False)
    f = np.array([1.0, 10.0, 100.0])
    d = transfer_matrix(on, f) - transfer_matrix(off, f)
    u = on.sensors[0]
    inertial = u.inertia_ratio * u.arm_m * u.pivot
    gravity = 3.721 * math.cos(math.radians(30)) / (2 * np.pi * f) ** 2
    for j in range(3):
        assert np.allclose(d[0, 3 + j], inertial[j] + gravity * u.pivot[j], atol=1e-15)
    assert np.allclose(d[3:], 0.0)
    omega, c = 2 * np.pi * 10, 150.0
    ratio = u.arm_m * omega / (c * math.sin(math.radians(30)))
    assert ratio == pytest.approx(0.02, abs=0.002)
    with pytest.raises(ConfigError):
        transfer_matrix(on, [0.0])
    assert transfer_matrix(dataclasses.replace(on, gravity_m_s2=0.0), [0.0]).shape == (6, 6, 1)


def test_sensor_chain_low_frequency_and_resonance(fig13):
    """Rigid ground motion along a sensor axis reads 1 at low frequency; the horizontal
    sensors see the resonance."""
    lay = default_layout()
    r = sensor_response(fig13, [0.05, 44.77], layout=lay)
    for k, s in enumerate(lay.sensors):
        assert r.values[k, :, 0] @ np.array(s.axis) == pytest.approx(1.0, abs=1e-4)
    assert r.gain[4, 0, 1] > 10  # SP2 along X at the resonance
    assert r.gain[3, 2, 1] < 2  # SP1 (vertical) sees no horizontal resonance vertically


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


def test_lever_arms_of_the_default_layout():
    """The default layout (issue of the paper's unstated layout): the transverse (Y) rotation
    is sensed with a lever arm of 2.4 mm only, X 82 mm and Z 68 mm; cond(T) ~ 670 at 15 Hz.
    The VBB's Eq. 31 term (1.06 x 25.6 mm) nearly cancels the 31 mm of its own r x n."""
    from seislvl.frequency import condition_number, rotation_lever_arms

    lay = default_layout()
    arms = rotation_lever_arms(lay) * 1e3
    assert arms == pytest.approx([81.8, 2.41, 67.7], abs=0.1)
    assert 600 < condition_number(transfer_matrix(lay, [15.0]))[0] < 750
    vbb = lay.sensors[0]
    assert vbb.percussion_distance_m == pytest.approx(0.0526, abs=2e-4)


def test_layout_variants_scale_as_one_over_the_lever_arm(fig13):
    """Rotation error x lever arm about the transverse axis is about the same (~2 mm) for
    every non-singular variant, across a factor of 15 in lever arm: the error comes from the
    sensor-output errors of Table 3 divided by the lever arm."""
    from seislvl.rotation import hp3_wavefield, layout_sensitivity

    rows = layout_sensitivity(fig13, hp3_wavefield(), draws=12)
    ok = [r for r in rows if not r["singular"]]
    assert {r["variant"] for r in rows if r["singular"]} == {"vertical SP by leg 1"}
    products = [r["rotation_error"]["10-20 Hz"] * r["lever_arm_mm"][1] for r in ok]
    arms = [r["lever_arm_mm"][1] for r in ok]
    assert max(arms) / min(arms) > 10
    assert max(products) / min(products) < 2.0
    assert 1.0 < np.median(products) < 3.5  # mm
