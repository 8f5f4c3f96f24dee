"""Six-axis rotational seismology (Sect. 5.2): feet rotation, phase velocity, sensors,
calibration errors (Table 3)."""

import dataclasses

import numpy as np
import pytest

from seislvl.errors import ConfigError, DataError
from seislvl.model import get_preset
from seislvl.rotation import (
    calibration_monte_carlo,
    fig24_distance_m,
    fit_phase_velocity,
    hp3_wavefield,
    lvl_motion_from_sensors,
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


def test_feet_rotation_matches_obspy_array_rotation_strain(far):
    """ObsPy's array_rotation_strain on the same three feet: within 1 % RMS."""
    ours = rotation_from_feet(far, geometric_correction=False).rotation_rate
    theirs = rotation_from_feet_obspy(far)
    assert rms(theirs[:2] - ours[:2]) < 0.01 * rms(ours[:2])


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


def test_fig24_geometry():
    """Fig. 24 caption: HP3 at 8 deg, feet at -172, 68, -52 deg: foot 1 is opposite the mole
    and HP3 sees feet 2 and 3 5.8 deg either side of the line through foot 1."""
    rec = hp3_wavefield()
    d = rec.feet_xy - rec.source_xy
    az = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    assert az[0] == pytest.approx(0.0, abs=1e-9)
    assert sorted(np.abs(az[1:])) == pytest.approx([5.8, 5.8], abs=1e-9)
    r = np.linalg.norm(d, axis=1)
    assert r[0] > r[1] == pytest.approx(r[2])
    assert np.linalg.norm(rec.source_xy) == pytest.approx(fig24_distance_m())
    assert 1.1 < fig24_distance_m() < 1.2  # Brinkman et al. 2022: about 1.2 m


@pytest.mark.parametrize("azimuth", [0.0, 37.0, 150.0])
def test_vertical_rotation_from_the_feet_on_a_plane_love_wave(azimuth):
    """All three rotations from the feet: the rotation about the vertical comes from the
    feet's horizontal motion, omega_z = (dv_y/dx - dv_x/dy) / 2, which for a plane Love wave
    (10 Hz, 150 m/s) is -a_t / (2 c).  Within 5 % of that and equal to ObsPy's
    array_rotation_strain (ts_w3) to round-off."""
    rec = plane_love_wave(azimuth_deg=azimuth, phase_velocity=150.0, freq_hz=10.0)
    ours = rotation_from_feet(rec, geometric_correction=False).rotation_rate[2]
    theirs = rotation_from_feet_obspy(rec)[2]
    p = np.radians(azimuth)
    t_hat = np.array([-np.sin(p), np.cos(p)])
    acc = np.gradient(np.gradient(rec.displacement[:, :2].mean(axis=0), axis=-1), axis=-1)
    a_t = t_hat @ acc * rec.fs_hz**2
    expected = -0.5 * a_t / 150.0
    assert rms(ours - expected) < 0.05 * rms(expected)
    assert rms(ours - theirs) < 1e-12 * rms(theirs)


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
    rate = transverse_axis(near) @ m.rotation_rate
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


def test_calibration_leaves_out_the_near_zero_bins_and_reports_all_three(near):
    """Below 1 Hz the VBB gravity term makes T singular (cond ~ 1e17 at the first bin): those
    bins are not inverted; inverting them raises the low-frequency errors of the vertical
    acceleration and of the vertical-axis rotation by orders of magnitude.
    The result carries the vertical-axis rotation too, the velocity without calibration
    errors, the true velocity and kept traces for Fig. 25."""
    from seislvl.frequency import condition_number, default_layout, transfer_matrix

    assert condition_number(transfer_matrix(default_layout(), [1e-3]))[0] > 1e8
    c = get_preset("fig13").config
    r = calibration_monte_carlo(c, near, draws=6, seed=3, one_at_a_time_draws=2)
    assert r.error_spectra.shape[1] == 3 and np.all(np.isfinite(r.error_spectra))
    below = r.freq_hz < 1.0
    every = calibration_monte_carlo(
        c, near, draws=6, seed=3, one_at_a_time_draws=2, min_freq_hz=0.011
    )
    for k in (0, 2):  # vertical acceleration and vertical-axis rotation
        assert every.error_spectra[:, k, below].max() > 20 * r.error_spectra[:, k, below].max()
    assert r.traces.shape == (6, 3, r.truth.shape[-1]) and r.true_phase_velocity == 150.0
    s = r.summary()
    import json

    json.dumps(s, allow_nan=False)
    for v in s["phase_velocity"].values():
        assert v["p5"] <= v["median"] <= v["p95"] and v["true"] == 150.0
    assert set(s["quantities"]) >= {"vertical rotation"}


def test_six_channel_record_recovers_the_rotation_it_was_made_with(near, tmp_path):
    """The six outputs written as MiniSEED (InSight-like codes), read back and inverted,
    give the LVL's own rotation rate (from the model's transfer function, decimated the same
    way) to 1 % in 5-45 Hz, and the rotation rates go out as ?J? channels."""
    import obspy
    import scipy.signal

    from seislvl.frequency import default_layout, frequency_response
    from seislvl.rotation.six_axis import (
        _through_feet,
        lvl_motion_from_outputs,
        outputs_from_stream,
        rotation_stream,
        six_sensor_stream,
    )

    c = get_preset("fig13").config
    m = lvl_motion_from_sensors(c, near)
    path = tmp_path / "six.mseed"
    six_sensor_stream(m.outputs, m.fs_hz).write(str(path), format="MSEED", encoding="FLOAT64")
    y, fs = outputs_from_stream(obspy.read(str(path)), default_layout())
    got = lvl_motion_from_outputs(y, fs)
    truth = _through_feet(near, lambda f: frequency_response(c, f, inputs="feet").values)
    truth = scipy.signal.decimate(truth, 5, ftype="fir", zero_phase=True, axis=-1)
    sos = scipy.signal.butter(4, [5.0, 45.0], btype="band", fs=fs, output="sos")
    from seislvl.rotation.six_axis import _integrate

    want = scipy.signal.sosfiltfilt(sos, _integrate(truth[3:], fs))
    have = scipy.signal.sosfiltfilt(sos, got.rotation_rate)
    for k in range(3):
        assert rms(have[k] - want[k]) < 0.01 * rms(want[1])
    out = rotation_stream(got)
    assert [t.stats.channel for t in out] == ["HJ1", "HJ2", "HJZ"]
    st = obspy.read(str(path))
    st.remove(st.select(location="65", channel="HHU")[0])
    with pytest.raises(DataError, match="SP1"):
        outputs_from_stream(st, default_layout())


def test_read_hp3_checks_the_geometry_against_the_records(tmp_path):
    """The records are the truth for the timing: a JSON rate that disagrees with the
    MiniSEED, a trace starting 10 ms late, a dead foot, unequal lengths, a missing key,
    fs_hz = 0 and collinear feet are each refused with one message naming the problem
    (they gave 291/674 m/s, -44.6 m/s, 4.5e8 m/s or tracebacks)."""
    import json

    import obspy

    from seislvl.rotation import read_hp3, write_hp3

    good = tmp_path / "good"
    write_hp3(hp3_wavefield(), str(good))
    assert read_hp3(str(good)).displacement.shape[:2] == (3, 3)

    def variant(name, edit_meta=None, edit_stream=None):
        d = tmp_path / name
        write_hp3(hp3_wavefield(), str(d))
        if edit_meta:
            meta = json.loads((d / "hp3.json").read_text())
            edit_meta(meta)
            (d / "hp3.json").write_text(json.dumps(meta))
        if edit_stream:
            st = obspy.read(str(d / "hp3_feet.mseed"))
            edit_stream(st)
            st.write(str(d / "hp3_feet.mseed"), format="MSEED", encoding="FLOAT64")
        return str(d)

    def late(st):
        st[4].stats.starttime += 0.01

    def dead(st):
        for tr in st.select(station="F2"):
            tr.data = np.zeros_like(tr.data)

    def short(st):
        st[0].data = st[0].data[:-10]

    cases = {
        "rate": (lambda m: m.update(fs_hz=1000.0), None, "sampling rate"),
        "late": (None, late, "start times"),
        "dead": (None, dead, "F2"),
        "short": (None, short, "lengths"),
        "key": (lambda m: m.pop("feet_xy_m"), None, "feet_xy_m"),
        "zero": (lambda m: m.update(fs_hz=0), None, "fs_hz"),
        "line": (lambda m: m.update(feet_xy_m=[[0, 0], [1, 0], [2, 0]]), None, "one line"),
    }
    for name, (meta, stream, words) in cases.items():
        with pytest.raises(DataError, match=words):
            read_hp3(variant(name, meta, stream))


def test_six_channel_record_with_a_gap_is_refused(near):
    """A six-channel record merged across a gap (masked samples) is refused, not inverted
    with the mask dropped."""
    from seislvl.frequency import default_layout
    from seislvl.rotation import outputs_from_stream, six_sensor_stream

    m = lvl_motion_from_sensors(get_preset("fig13").config, near)
    st = six_sensor_stream(m.outputs, m.fs_hz)
    t0 = st[0].stats.starttime
    gappy = st.slice(t0, t0 + 3) + st.slice(t0 + 4, t0 + 9)
    gappy.merge()
    with pytest.raises(DataError, match="gaps"):
        outputs_from_stream(gappy, default_layout())
