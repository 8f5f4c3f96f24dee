"""Rotation from the three feet (Sect. 5.2, Eq. 21) and its ObsPy cross-check."""

import dataclasses
import importlib
import json

import numpy as np
import pytest

import seislvl.rotation
from seislvl.errors import ConfigError
from seislvl.rotation import (
    fit_phase_velocity,
    hp3_wavefield,
    plane_love_wave,
    rotation_from_feet,
    rotation_from_feet_obspy,
    transverse_axis,
)


def rms(x):
    return float(np.sqrt(np.mean(np.asarray(x) ** 2)))


@pytest.fixture(scope="module")
def far():
    return hp3_wavefield(distance_m=300.0)


@pytest.fixture(scope="module")
def near():
    return hp3_wavefield(distance_m=1.0)


@pytest.mark.parametrize("band", [(10.0, 20.0), (30.0, 40.0)])
def test_plane_wave_far_from_the_source_gives_c_within_2pct(far, band):
    """Eq. 20 on a nearly plane Rayleigh wave (300 m away): c = 150 m/s within 2 %."""
    r = rotation_from_feet(far, geometric_correction=False)
    fit = fit_phase_velocity(r.transverse_rate, r.vertical_acceleration, far.fs_hz, band_hz=band)
    assert fit.c_m_s == pytest.approx(150.0, rel=0.02)
    assert fit.c_err_m_s < 0.02 * fit.c_m_s


@pytest.mark.parametrize("azimuth", [180.0, 135.0])
def test_feet_rotation_matches_obspy_array_rotation_strain(azimuth):
    """ObsPy's array_rotation_strain (Spudich et al. 1995) on the same three feet gives the
    same three rotation rates to round-off, as the README says: every component within 1e-12
    of the rotation's RMS (a plane fit through three points is exact in both), on Rayleigh
    waves from -X (one tilt only) and from 135 deg (both tilts)."""
    rec = hp3_wavefield(distance_m=300.0, azimuth_deg=azimuth)
    ours = rotation_from_feet(rec, geometric_correction=False).rotation_rate
    theirs = rotation_from_feet_obspy(rec)
    scale = rms(ours)
    for k in range(3):
        assert rms(theirs[k] - ours[k]) < 1e-12 * scale


def test_near_source_bias_and_geometric_correction(near):
    """1.13 m from the mole (the Fig. 24 geometry: foot 1 opposite HP3, feet 2 and 3 on its
    side) the feet span 20 % of the distance: uncorrected differences give about 159 m/s
    (+6 %) in both bands; the 1/sqrt(r) correction brings it to about 154 m/s.  With the
    tripod turned round (foot 1 towards the mole) the bias changes sign: 141 and 146 m/s.
    The paper, with full simulations (body waves, attenuation), found 131 and 141 m/s against
    160 m/s for its model."""

    def velocities(record, corr):
        r = rotation_from_feet(record, geometric_correction=corr)
        return [
            fit_phase_velocity(
                r.transverse_rate, r.vertical_acceleration, record.fs_hz, band_hz=b
            ).c_m_s
            for b in ((10, 20), (30, 40))
        ]

    c = {corr: velocities(near, corr) for corr in (False, True)}
    assert all(155 < x < 162 for x in c[False])
    assert all(150 < c[True][i] < c[False][i] for i in range(2))
    turned = hp3_wavefield(distance_m=1.0, azimuth_deg=0.0)
    t = {corr: velocities(turned, corr) for corr in (False, True)}
    assert all(135 < x < 146 for x in t[False])
    assert all(t[False][i] < t[True][i] < 150 for i in range(2))


@pytest.mark.parametrize("azimuth", [0.0, 37.0, 150.0])
def test_vertical_rotation_from_the_feet_on_a_plane_love_wave(azimuth):
    """All three rotations from the feet: the rotation about the vertical comes from the
    feet's horizontal motion, omega_z = (dv_y/dx - dv_x/dy) / 2, which for a plane Love wave
    (10 Hz, 150 m/s) is -a_t / (2 c).  Within 1.5 % of that (as the README states; 1.44 %
    at azimuth 0) and equal to ObsPy's array_rotation_strain (ts_w3) to round-off."""
    rec = plane_love_wave(azimuth_deg=azimuth, phase_velocity=150.0, freq_hz=10.0)
    ours = rotation_from_feet(rec, geometric_correction=False).rotation_rate[2]
    theirs = rotation_from_feet_obspy(rec)[2]
    p = np.radians(azimuth)
    t_hat = np.array([-np.sin(p), np.cos(p)])
    acc = np.gradient(np.gradient(rec.displacement[:, :2].mean(axis=0), axis=-1), axis=-1)
    a_t = t_hat @ acc * rec.fs_hz**2
    expected = -0.5 * a_t / 150.0
    assert rms(ours - expected) < 0.015 * rms(expected)
    assert rms(ours - theirs) < 1e-12 * rms(theirs)


@pytest.mark.parametrize("azimuth", [0.0, 37.0, 180.0, 251.0])
def test_transverse_axis_is_z_cross_p(azimuth):
    rec = hp3_wavefield(distance_m=5.0, azimuth_deg=azimuth, strokes=1)
    p = -rec.source_xy / np.linalg.norm(rec.source_xy)
    assert transverse_axis(rec) == pytest.approx(np.cross([0, 0, 1], [*p, 0]), abs=1e-12)


def test_degenerate_geometry_is_refused(far):
    with pytest.raises(ConfigError, match="source_xy"):
        transverse_axis(dataclasses.replace(far, source_xy=np.zeros(2)))
    line = np.array([[0.0, 0.0], [0.1, 0.0], [0.2, 0.0]])
    with pytest.raises(ConfigError, match="one line"):
        rotation_from_feet(dataclasses.replace(far, feet_xy=line))
    with pytest.raises(ConfigError, match="vp_over_vs"):
        rotation_from_feet_obspy(far, vp_over_vs=0.0)


def test_feet_rotation_protocol(far):
    import matplotlib.pyplot as plt

    r = rotation_from_feet(far)
    d = r.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["samples"] == far.displacement.shape[-1] and len(d["rms_rotation_rate_rad_s"]) == 3
    assert d["rms_transverse_rate_rad_s"] == pytest.approx(rms(r.transverse_rate))
    assert "Eq. 21" in str(r) and str(r) == r.format_text()
    ax = r.plot().ax
    assert len(ax.lines) == 3 and "rad/s" in ax.get_ylabel()
    plt.close(ax.figure)


def test_the_package_keeps_its_names():
    """Every name the package exported before its modules were split is still exported, or
    importable from its module."""
    before = """CALIBRATION_ERRORS FIG24_AZIMUTH_DEG FIG24_FOOT_SPREAD_DEG GROUND_NAMES
    MAX_CONDITION MIN_INVERSION_FREQ_HZ SP_LOCATIONS VBB_LOCATIONS CalibrationResult FeetRotation
    GroundMotion HP3Record LVLMotion PhaseVelocityFit calibration_monte_carlo fig24_distance_m
    fit_phase_velocity ground_motion_from_platform hp3_wavefield layout_sensitivity
    lvl_motion_from_outputs lvl_motion_from_sensors outputs_from_stream plane_love_wave
    platform_rigid_response read_hp3 rigid_feet_operator rotation_from_feet
    rotation_from_feet_obspy rotation_stream six_sensor_stream solve_rigid transverse_axis
    write_hp3""".split()
    # the numerical pieces left the package's namespace for their modules' (README, "Where
    # names live")
    moved = {
        "GROUND_NAMES": "ground_frame",
        "platform_rigid_response": "ground_frame",
        "rigid_feet_operator": "ground_frame",
        "solve_rigid": "ground_frame",
        "outputs_from_stream": "six_sensors",
    }
    assert set(before) - set(moved) <= set(seislvl.rotation.__all__)
    assert not set(moved) & set(seislvl.rotation.__all__)
    for name, module in moved.items():
        assert hasattr(importlib.import_module(f"seislvl.rotation.{module}"), name)
    assert all(hasattr(seislvl.rotation, name) for name in seislvl.rotation.__all__)
