"""Six-axis rotational seismology (Sect. 5.2): feet rotation, phase velocity, sensors,
calibration errors (Table 3)."""

import dataclasses

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.hp3 import hp3_wavefield
from seislvl.presets import get_preset
from seislvl.rotation import (
    _transverse_axis,
    calibration_monte_carlo,
    fit_phase_velocity,
    lvl_motion_from_sensors,
    rotation_from_feet,
    rotation_from_feet_obspy,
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


def test_feet_rotation_matches_obspy_array_rotation_strain(far):
    """ObsPy's array_rotation_strain on the same three feet: within 1 % RMS."""
    ours = rotation_from_feet(far, geometric_correction=False).rotation_rate
    theirs = rotation_from_feet_obspy(far)
    assert rms(theirs[:2] - ours[:2]) < 0.01 * rms(ours[:2])


def test_near_source_bias_and_geometric_correction(near):
    """1 m from the mole the feet span 20 % of the distance: uncorrected differences give
    about 141 m/s (-6 %) in both bands; the 1/sqrt(r) correction brings it to about
    145 m/s.  The paper, with full simulations (body waves, attenuation), found 131 and
    141 m/s against 160 m/s for its model."""
    c = {}
    for corr in (False, True):
        r = rotation_from_feet(near, geometric_correction=corr)
        c[corr] = [
            fit_phase_velocity(
                r.transverse_rate, r.vertical_acceleration, near.fs_hz, band_hz=b
            ).c_m_s
            for b in ((10, 20), (30, 40))
        ]
    assert all(135 < x < 146 for x in c[False])
    assert all(c[True][i] > c[False][i] for i in range(2))
    assert all(x < 150 for x in c[True])


def test_dispersive_wave_gives_the_band_velocity(far):
    rec = hp3_wavefield(distance_m=300.0, phase_velocity=lambda f: 120.0 + 1.5 * f)
    r = rotation_from_feet(rec, geometric_correction=False)
    for band, mid in (((10, 20), 15), ((30, 40), 35)):
        fit = fit_phase_velocity(
            r.transverse_rate, r.vertical_acceleration, rec.fs_hz, band_hz=band
        )
        assert fit.c_m_s == pytest.approx(120 + 1.5 * mid, rel=0.03)


def test_sensors_recover_the_lvl_motion(near):
    """Six outputs (VBB rotation sensitivity on), decimated to 100 sps, inverted with the
    same transfer matrix: the LVL's vertical acceleration and transverse rotation rate; below
    the LVL resonance they nearly follow the ground: phase velocity 136 m/s in 10-20 Hz for
    the fig13 configuration on stiff vertical ground (kv_g = 1e7 N/m; 137 m/s on rigid
    vertical ground) against 146 m/s from the feet, -7 %.  The difference is the
    horizontal resonance (45 Hz) leaking into the transverse rotation, which the assumed
    six-sensor layout resolves with a lever arm of only a few millimetres (see the README,
    rotational seismology); with the CoG 3 cm above the attachment plane it happened to be
    144 m/s.  At the preset's kv_g = 1e6 N/m the rocking modes sit at 42-45 Hz and the
    estimate drops to 124 m/s: the LVL then does not follow the ground, which Eq. 20 needs."""
    c = dataclasses.replace(get_preset("fig13").config, kv_g=1e7)
    m = lvl_motion_from_sensors(c, near)
    assert m.fs_hz == 100.0 and m.outputs.shape[0] == 6
    rate = _transverse_axis(near) @ m.rotation_rate
    fit = fit_phase_velocity(rate, m.acceleration[2], m.fs_hz, band_hz=(10, 20))
    feet = rotation_from_feet(near)
    ref = fit_phase_velocity(
        feet.transverse_rate, feet.vertical_acceleration, near.fs_hz, band_hz=(10, 20)
    )
    assert fit.c_m_s == pytest.approx(ref.c_m_s, rel=0.08)
    with pytest.raises(ConfigError):
        lvl_motion_from_sensors(c, near, decimate_to_hz=70.0)


def test_calibration_errors_rank_like_the_paper(near):
    """Table 3 errors: the acceleration is recovered to a few 0.1 % (the paper: 0.35 %); the
    largest rotation error sources include the VBB dip and the gains (the paper: "the dip
    angle of the VBBs and the calibration errors of both SPs and VBBs").  The rotation error
    itself is much larger here (about 80-100 % RMS in 10-20 Hz) than the paper's 10 %: the
    default sensor positions are assumptions (Fig. 2 is not available) with 6-12 cm lever
    arms at a single height, which makes the rotation about the transverse (Y) axis the
    least resolved, as the paper says of Y."""
    c = get_preset("fig13").config
    a = calibration_monte_carlo(c, near, draws=30, seed=1, one_at_a_time_draws=8)
    b = calibration_monte_carlo(c, near, draws=30, seed=1, one_at_a_time_draws=8)
    assert np.array_equal(a.rms_ratio[(10.0, 20.0)], b.rms_ratio[(10.0, 20.0)])
    acc = np.median(a.rms_ratio[(10.0, 20.0)][:, 0])
    assert acc < 0.01
    top = a.largest_error_sources(3)
    assert "vbb_dip_deg" in top and ({"vbb_gain", "sp_gain"} & set(top))
    s = a.summary()
    assert set(s["phase_velocity"]) == {"10-20 Hz", "30-40 Hz"}


def test_errors():
    with pytest.raises(ConfigError):
        hp3_wavefield(distance_m=0.1)
    rec = hp3_wavefield(distance_m=5.0, strokes=1)
    r = rotation_from_feet(rec)
    with pytest.raises(ConfigError):
        fit_phase_velocity(
            r.transverse_rate, r.vertical_acceleration, rec.fs_hz, band_hz=(200.0, 300.0)
        )


def test_bad_settings_raise():
    with pytest.raises(ConfigError, match="radial_ratio"):
        hp3_wavefield(radial_ratio=-1.0)
    with pytest.raises(ConfigError, match="phase_velocity"):
        hp3_wavefield(phase_velocity=0.0)
    rec = hp3_wavefield(distance_m=5.0, strokes=1)
    r = rotation_from_feet(rec)
    with pytest.raises(ConfigError, match="order"):
        fit_phase_velocity(r.transverse_rate, r.vertical_acceleration, rec.fs_hz, order=0)
