"""Phase velocities of a record on disk (seislvl.rotation.from_records, Sect. 5.2, Eqs. 20-22):
an HP3 directory or six recorded channels, the source azimuth they are analysed with, the
layout from a StationXML file, and the rotation rates of the platform or the ground."""

import shutil

import numpy as np
import pytest

from seislvl.canvas import Plot
from seislvl.errors import ConfigError, DataError
from seislvl.frequency import default_layout, layout_from_inventory, layout_from_inventory_file
from seislvl.model import Result, get_preset, with_fields
from seislvl.rotation import (
    FIG24_AZIMUTH_DEG,
    RecordPhaseVelocities,
    hp3_wavefield,
    lvl_motion_from_sensors,
    phase_velocities_from_hp3,
    phase_velocities_from_records,
    read_hp3,
    six_sensor_stream,
    write_hp3,
)

BAND_HZ = (10.0, 20.0)


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    """An HP3 directory with its source at 90 deg and the six channels beside its hp3.json,
    and the same six channels alone in another folder."""
    config = get_preset("fig13").config
    folder = tmp_path_factory.mktemp("hp3")
    rec = hp3_wavefield(azimuth_deg=90.0, seed=1)
    write_hp3(rec, str(folder))
    motion = lvl_motion_from_sensors(config, rec)
    six = folder / "six_sensors.mseed"
    six_sensor_stream(motion.outputs, motion.fs_hz).write(
        str(six), format="MSEED", encoding="FLOAT64"
    )
    lone = tmp_path_factory.mktemp("lone") / "six_sensors.mseed"
    shutil.copy(six, lone)
    return config, folder, six, lone


def test_an_hp3_directory_gives_the_feet_and_the_modelled_sensors(records):
    config, folder, _, _ = records
    result = phase_velocities_from_records(config, folder, band_hz=BAND_HZ)
    direct = phase_velocities_from_hp3(config, read_hp3(str(folder)), band_hz=BAND_HZ)
    assert isinstance(result, RecordPhaseVelocities) and isinstance(result, Result)
    assert not result.six_channels and result.source_azimuth_from is None
    assert result.phase_velocities.feet.c_m_s == pytest.approx(direct.feet.c_m_s, rel=1e-12)
    d = result.to_dict()
    assert list(d) == ["band_hz", "sensor_orientation", "ground", "feet", "sensors",
                       "curvature_bias", "plausibility", "inversion"]  # fmt: skip
    assert d["band_hz"] == [10.0, 20.0] and d["sensor_orientation"] == "default layout"
    assert d["plausibility"]["passed"] and d["feet"]["reliable"] and d["ground"]["reliable"]
    lines = result.format_text().splitlines()
    assert lines[0] == "sensor orientations: default layout"
    assert lines[1].startswith("band 10-20 Hz: phase velocity in the ground frame")
    assert lines[-2].startswith("plausibility of the channels (10-20 Hz): rigid-body residual")
    assert ": passed (each velocity is checked" in lines[-2]
    assert lines[-1].startswith("six-sensor inversion at")
    import matplotlib.pyplot as plt

    plot = result.plot()
    assert isinstance(plot, Plot) and "10-20 Hz" in plot.ax.get_title()
    plt.close(plot.figure)
    uncorrected = phase_velocities_from_records(
        config, folder, band_hz=BAND_HZ, geometric_correction=False
    )
    assert uncorrected.phase_velocities.feet.c_m_s != result.phase_velocities.feet.c_m_s


def test_the_source_azimuth_given_then_beside_the_record_then_fig24(records):
    config, _, six, lone = records
    beside = phase_velocities_from_records(config, six, band_hz=BAND_HZ)
    assert beside.phase_velocities.source_azimuth_deg == 90.0
    assert beside.source_azimuth_from == str(six.with_name("hp3.json"))
    given = phase_velocities_from_records(
        config, six, band_hz=BAND_HZ, source_azimuth_deg=180, source_azimuth_from="--az"
    )
    assert given.phase_velocities.source_azimuth_deg == 180.0
    assert given.source_azimuth_from == "--az"
    alone = phase_velocities_from_records(config, lone, band_hz=BAND_HZ)
    assert alone.phase_velocities.source_azimuth_deg == FIG24_AZIMUTH_DEG
    assert alone.source_azimuth_from == "default (Fig. 24)"
    # the source azimuth sets the transverse axis: the true one gives the 150 m/s of the record
    assert beside.phase_velocities.ground.c_m_s == pytest.approx(150.0, rel=0.05)
    assert given.phase_velocities.sensors.c_m_s > 3 * beside.phase_velocities.sensors.c_m_s
    d = beside.to_dict()
    assert list(d)[:4] == ["band_hz", "sensor_orientation", "source_azimuth_deg",
                           "source_azimuth_from"]  # fmt: skip
    assert list(d)[4:] == [
        "ground",
        "sensors",
        "curvature_bias",
        "plausibility",
        "frame_written",
        "inversion",
    ]
    assert d["plausibility"]["channels"][4] == "SP2 (XX.LVL.65.HHV)"
    # a source azimuth 90 deg off: the channels pass their checks and c (2.7 km/s in the
    # ground frame) is within the physical range, so nothing here can tell; the azimuth must
    # be right (from hp3.json or --source-azimuth)
    assert given.plausibility.problem is None
    assert given.phase_velocities.ground.c_m_s > 10 * beside.phase_velocities.ground.c_m_s
    assert d["frame_written"] is None and "wrote" not in d
    assert beside.format_text().startswith(
        "sensor orientations: default layout; six channels at 100 sps\n"
    )


def test_the_record_feet_must_be_the_configuration_feet(records):
    config, _, six, lone = records
    wider = with_fields(config, leg_circle_radius_m=0.3)
    with pytest.raises(ConfigError, match="leg_circle_radius_m") as err:
        phase_velocities_from_records(wider, six, band_hz=BAND_HZ)
    assert "hp3.json" in str(err.value)
    assert phase_velocities_from_records(wider, lone, band_hz=BAND_HZ).six_channels  # no feet


def test_ground_and_platform_rotation_streams(records, tmp_path):
    import obspy

    config, _, six, _ = records
    result = phase_velocities_from_records(config, six, band_hz=BAND_HZ)
    pv = result.phase_velocities
    platform = result.rotation_stream(frame="platform")
    ground = result.rotation_stream()  # the default frame
    assert [t.stats.channel for t in ground] == ["HJ1", "HJ2", "HJZ"]
    assert {(t.stats.network, t.stats.station, t.stats.location) for t in ground} == {
        ("XX", "LVL", "00")
    }
    np.testing.assert_array_equal(np.stack([t.data for t in platform]), pv.motion.rotation_rate)
    np.testing.assert_array_equal(
        np.stack([t.data for t in ground]), pv.ground_motion.rotation_rate
    )
    g, p = ground[1].data, platform[1].data  # the LVL's rocking modes are in the platform's
    assert 0.05 < np.sqrt(np.mean((g - p) ** 2) / np.mean(p**2)) < 3
    with pytest.raises(ConfigError, match="frame"):
        result.rotation_stream(frame="sky")
    out = tmp_path / "rot.mseed"
    written = phase_velocities_from_records(
        config, six, band_hz=BAND_HZ, rotation_path=out, frame="ground"
    )
    assert written.rotation_path == out and written.frame_written == "ground"
    d = written.to_dict()
    assert d["frame_written"] == "ground" and d["wrote"] == str(out)
    assert list(d)[-3:] == ["frame_written", "inversion", "wrote"]
    np.testing.assert_array_equal(obspy.read(str(out))[1].data, g)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rot.mseed"]  # no temporary left
    with pytest.raises(DataError, match="rotation_path"):
        result.write_rotation(tmp_path, frame="platform")  # a folder, not a file


def test_options_the_record_does_not_use_are_refused(records):
    config, folder, six, _ = records
    with pytest.raises(ConfigError, match="source_azimuth_deg"):
        phase_velocities_from_records(config, folder, source_azimuth_deg=90.0)
    with pytest.raises(ConfigError, match="geometric_correction"):
        phase_velocities_from_records(config, six, geometric_correction=False)
    with pytest.raises(ConfigError, match="x_azimuth_deg"):
        phase_velocities_from_records(config, six, x_azimuth_deg=10.0)
    with pytest.raises(ConfigError, match="frame"):
        phase_velocities_from_records(config, six, frame="sky")


def test_an_unreadable_record_names_the_path(records, tmp_path):
    config, _, _, _ = records
    bad = tmp_path / "bad.mseed"
    bad.write_text("not MiniSEED\n")
    with pytest.raises(DataError) as err:
        phase_velocities_from_records(config, bad)
    assert err.value.field == "path" and err.value.value == str(bad)
    with pytest.raises(DataError, match="HP3 record"):
        phase_velocities_from_records(config, tmp_path / "missing")


def test_layout_from_an_inventory_file(records, vbb_inventory_path, tmp_path):
    import obspy

    config, folder, _, _ = records
    layout = layout_from_inventory_file(vbb_inventory_path, x_azimuth_deg=15.0)
    same = layout_from_inventory(obspy.read_inventory(str(vbb_inventory_path)), x_azimuth_deg=15.0)
    assert layout == same and layout != default_layout()
    unreadable = tmp_path / "no.xml"
    unreadable.write_text("<not-stationxml/>\n")
    for path in (unreadable, tmp_path / "missing.xml"):
        with pytest.raises(DataError) as err:
            layout_from_inventory_file(path)
        assert err.value.field == "inventory_path" and err.value.value == str(path)
    result = phase_velocities_from_records(
        config, folder, band_hz=BAND_HZ, layout_name="layout L", inventory_path=vbb_inventory_path,
        x_azimuth_deg=15.0,
    )  # fmt: skip
    assert result.sensor_orientation == (
        f"layout L, VBB U/V/W azimuths and dips from {vbb_inventory_path.name} (LVL +X at "
        "azimuth 15 deg)"
    )
    default = phase_velocities_from_records(config, folder, band_hz=BAND_HZ)
    assert result.inversion.to_dict()["lever_arm_mm"] != default.inversion.to_dict()["lever_arm_mm"]


def test_a_dead_channel_and_a_band_below_the_inversion_are_refused(records, tmp_path):
    """A constant channel would be inverted as no motion (c of 57 m/s from a dead SP1 was
    once marked reliable), and below 1 Hz the inversion leaves every bin out."""
    import obspy

    from seislvl.errors import DataError
    from seislvl.rotation import phase_velocities_from_six_channels

    config, _, six, _ = records
    st = obspy.read(str(six))
    dead = st.copy()
    dead[3].data[:] = 0.0
    from seislvl.frequency import default_layout

    with pytest.raises(DataError, match="a constant \\(dead\\) channel"):
        phase_velocities_from_six_channels(config, dead, layout=default_layout())
    with pytest.raises(ConfigError, match=r"low >= 1 Hz"):
        phase_velocities_from_six_channels(config, st, layout=default_layout(), band_hz=(0.5, 0.9))
    from seislvl.rotation import hp3_wavefield, phase_velocities_from_hp3

    with pytest.raises(ConfigError, match=r"1 <= low < high"):  # the HP3 path inverts too
        phase_velocities_from_hp3(config, hp3_wavefield(seed=1), band_hz=(0.5, 0.9))


def test_the_six_channels_beside_their_hp3_json_carry_the_curvature_bias(records):
    """The six channels with the hp3.json beside them know the source's distance: their
    ground-frame error bar includes the wavefield-sampling bias as the folder's does (the
    bias is evaluated at each path's own fitted c, so they agree within 0.5 %); alone, with
    no distance, they carry none."""
    config, folder, _, alone = records
    files = phase_velocities_from_records(config, folder / "six_sensors.mseed", band_hz=BAND_HZ)
    whole = phase_velocities_from_records(config, folder, band_hz=BAND_HZ)
    pv, ref = files.phase_velocities, whole.phase_velocities
    assert pv.curvature is not None and pv.curvature.plane == pytest.approx(
        ref.curvature.plane, abs=0.005
    )
    assert pv.ground_error_m_s == pytest.approx(ref.ground_error_m_s, rel=0.05)
    bare = phase_velocities_from_records(
        config, alone, band_hz=BAND_HZ, source_azimuth_deg=90.0
    ).phase_velocities
    assert bare.curvature is None and bare.ground_error_m_s == bare.ground.c_err_m_s
