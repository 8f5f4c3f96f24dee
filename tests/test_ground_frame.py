"""The ground's rigid-body motion from the platform's (Sect. 5.2, Eqs. 14 and 20)."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from seislvl.errors import ConfigError
from seislvl.model import get_preset, leg_axis_xy
from seislvl.rotation import (
    GroundMotion,
    fit_phase_velocity,
    ground_motion_from_platform,
    hp3_wavefield,
    lvl_motion_from_sensors,
    rotation_from_feet,
    transverse_axis,
)
from seislvl.rotation.ground_frame import platform_rigid_response, rigid_feet_operator

BANDS = ((10.0, 20.0), (30.0, 40.0))


@pytest.fixture(scope="module")
def fig13():
    return get_preset("fig13").config


def test_rigid_operator_is_the_small_angle_limit_of_a_rotation():
    """Each foot moves by ``a + alpha x r``: equal to (R(theta) - I) r / theta of SciPy's
    rotation for theta -> 0, about each axis and a skew one."""
    feet = leg_axis_xy(0.125)
    g = rigid_feet_operator(feet)
    r3 = np.column_stack([feet, np.zeros(3)])
    for axis in np.eye(3).tolist() + [[0.3, -0.5, 0.8]]:
        axis = np.array(axis) / np.linalg.norm(axis)
        theta = 1e-7
        moved = Rotation.from_rotvec(theta * axis).apply(r3)
        expect = ((moved - r3) / theta).reshape(9)
        assert g @ np.concatenate([np.zeros(3), axis]) == pytest.approx(expect, abs=1e-7)
    # a translation moves every foot alike
    assert g @ np.array([1.0, 2.0, 3.0, 0, 0, 0]) == pytest.approx(np.tile([1.0, 2.0, 3.0], 3))


def test_platform_follows_rigid_ground_far_below_its_modes(fig13):
    """At 0.05 Hz the platform moves with the ground: rotation per rotation is the identity
    and ground translation gives platform translation, to 1e-4 (Eq. 14's quasi-static limit).
    """
    h = platform_rigid_response(fig13, [0.05]).values[..., 0]
    assert np.abs(h[3:, 3:] - np.eye(3)).max() < 1e-4
    assert np.abs(h[:3, :3] - np.eye(3)).max() < 1e-4
    assert np.abs(h[3:, :3]).max() < 1e-4


@pytest.mark.parametrize("kv_g", [1e6, 1e7])
def test_six_sensors_then_ground_frame_equal_the_feet_plane_fit(fig13, kv_g):
    """Six sensors (no calibration error) -> platform motion -> LVL response removed: the
    phase velocity equals Eq. 21's plane fit through the feet (without the 1/sqrt(r)
    correction) to 0.5 % in both Fig. 23 bands, while the platform's own estimate is off by
    up to 60 % at 30-40 Hz, next to the rocking modes (42.5/44.7 Hz at kv_g = 1e6 N/m)."""
    config = dataclasses.replace(fig13, kv_g=(kv_g,) * 3)
    rec = hp3_wavefield()
    m = lvl_motion_from_sensors(config, rec)
    g = ground_motion_from_platform(config, m.acceleration, m.rotation_rate, m.fs_hz)
    assert isinstance(g, GroundMotion) and g.excluded_hz.size == 0 and g.max_condition < 100
    feet = rotation_from_feet(rec, geometric_correction=False)
    t = transverse_axis(rec)
    off = []
    for b in BANDS:
        ref = fit_phase_velocity(feet.transverse_rate, feet.vertical_acceleration, rec.fs_hz,
                                 band_hz=b).c_m_s  # fmt: skip
        got = fit_phase_velocity(t @ g.rotation_rate, g.acceleration[2], g.fs_hz, band_hz=b)
        lvl = fit_phase_velocity(t @ m.rotation_rate, m.acceleration[2], m.fs_hz, band_hz=b)
        assert got.c_m_s == pytest.approx(ref, rel=5e-3)
        off.append(abs(lvl.c_m_s / ref - 1))
    if kv_g == 1e6:
        assert off[1] > 0.5  # the platform rocks in 30-40 Hz
    assert off[0] < 0.15


def test_far_field_plane_wave_recovers_the_true_velocity(fig13):
    """300 m from the source the wave is plane: the ground-frame estimate gives 150 m/s
    within 1.5 % in both bands; the remaining +5.8 % near the source (1.128 m, Fig. 24) is
    the wavefront's curvature across the feet, not the LVL."""
    rec = hp3_wavefield(distance_m=300.0)
    m = lvl_motion_from_sensors(fig13, rec)
    g = ground_motion_from_platform(fig13, m.acceleration, m.rotation_rate, m.fs_hz)
    t = transverse_axis(rec)
    for b in BANDS:
        c = fit_phase_velocity(t @ g.rotation_rate, g.acceleration[2], g.fs_hz, band_hz=b)
        assert c.c_m_s == pytest.approx(150.0, rel=0.015)


def test_ill_conditioned_bins_are_left_out_and_reported(fig13):
    """A condition limit below the response's own leaves bins out, says which, and the
    text form names them; the limit at 1e3 keeps every bin of fig13 up to 50 Hz."""
    rec = hp3_wavefield()
    m = lvl_motion_from_sensors(fig13, rec)
    g = ground_motion_from_platform(
        fig13, m.acceleration, m.rotation_rate, m.fs_hz, max_condition=3.0
    )
    assert g.excluded_hz.size > 0 and g.max_condition <= 3.0
    lo, hi = g.excluded_hz.min(), g.excluded_hz.max()
    assert 30.0 < lo and hi <= 50.0  # around the rocking and horizontal modes
    assert "left out" in str(g) and g.to_dict()["excluded_bins"] == g.excluded_hz.size
    full = ground_motion_from_platform(fig13, m.acceleration, m.rotation_rate, m.fs_hz)
    assert "left out" not in str(full) and full.to_dict()["excluded_range_hz"] is None


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"fs_hz": 0.0}, "fs_hz"),
        ({"fs_hz": math.nan}, "fs_hz"),
        ({"max_condition": 0.5}, "max_condition"),
        ({"min_freq_hz": 60.0}, "min_freq_hz"),
        ({"feet_xy": [[0, 0], [1, 0], [2, 0]]}, "feet_xy"),
        ({"feet_xy": [[0, 0], [1, 0]]}, "feet_xy"),
    ],
)
def test_bad_input_names_the_field(fig13, kwargs, field):
    a = np.zeros((3, 64))
    args = {"fs_hz": 100.0, **kwargs}
    with pytest.raises(ConfigError, match=field):
        ground_motion_from_platform(fig13, a, a, **args)


def test_bad_traces_are_refused(fig13):
    a = np.zeros((3, 64))
    with pytest.raises(ConfigError, match="acceleration"):
        ground_motion_from_platform(fig13, a[:2], a[:2], 100.0)
    b = a.copy()
    b[0, 3] = np.nan
    with pytest.raises(ConfigError, match="finite"):
        ground_motion_from_platform(fig13, b, a, 100.0)


def test_paper_case_phase_velocity_spread(fig13):
    """The paper's case (Table 3 errors, Fig. 24 geometry, fig13 at kv_g = 1e6 N/m) with the
    one layout variant whose transverse-rotation error is the paper's (VBB axes inwards:
    6.5 % / 2.8 %, paper about 10 %), 60 draws, seed 0.

    Measured, ground frame: p5-p50-p95 143 / 157 / 176 m/s at 10-20 Hz and 151 / 158 /
    167 m/s at 30-40 Hz; without calibration errors 158.7 / 158.3 m/s.  About that no-error
    estimate the spread is -10 / +11 % and -5 / +6 % (paper, Fig. 26: +-5 %).  Against the
    true 150 m/s it is -5 / +17 % and +1 / +11 %: the no-error estimate itself is +5.8 %
    high, the wavefront's curvature across the feet 1.13 m from the source (Eq. 21 through
    the feet gives the same 158.7 m/s; the paper, with Kedar et al.'s wavefield, found 141 /
    131 m/s against a Rayleigh pole of 160 m/s).  So the +-10 % of the true value holds in
    neither band, and the spread about the no-error value holds +-11 % / +-6 %.  The platform
    frame of the paper gives 139.9 / 61.2 m/s without errors: at 30-40 Hz the rocking modes
    make it useless."""
    from seislvl.frequency import layout_variants
    from seislvl.rotation import calibration_monte_carlo

    rec = hp3_wavefield()
    lay = layout_variants()["VBB axes inwards (arms lean outwards)"]
    r = calibration_monte_carlo(fig13, rec, layout=lay, draws=60, seed=0, one_at_a_time_draws=1)
    s = r.summary()
    feet = rotation_from_feet(rec, geometric_correction=False)
    pairs = zip(s["phase_velocity_ground"].items(), BANDS, (0.12, 0.07), strict=True)
    for (band, v), b, lim in pairs:
        ref = fit_phase_velocity(feet.transverse_rate, feet.vertical_acceleration, rec.fs_hz,
                                 band_hz=b).c_m_s  # fmt: skip
        assert v["nominal"] == pytest.approx(ref, rel=5e-3)
        assert v["nominal"] / 150.0 - 1 == pytest.approx(0.058, abs=0.01)
        lo, hi = v["p5_p95_relative_to_nominal"]
        assert -lim < lo < 0 < hi < lim, band
    assert s["phase_velocity"]["30-40 Hz"]["nominal"] < 0.5 * 150.0
    assert np.median(r.rms_ratio[(10.0, 20.0)][:, 1]) < 0.2  # the paper's ~10 %, within x2


def test_ground_motion_protocol(fig13):
    """to_dict is JSON without NaN (no bin inverted: no condition number), the text is
    format_text, plot draws the three axes."""
    import json

    import matplotlib.pyplot as plt

    rec = hp3_wavefield()
    m = lvl_motion_from_sensors(fig13, rec)
    g = ground_motion_from_platform(fig13, m.acceleration, m.rotation_rate, m.fs_hz)
    json.dumps(g.to_dict(), allow_nan=False)
    assert str(g) == g.format_text() and "largest condition number" in str(g)
    ax = g.plot().ax
    assert len(ax.lines) == 3 and "ground rotation rate" in ax.get_ylabel()
    assert "m/s^2" in g.plot(quantity="acceleration").ax.get_ylabel()
    with pytest.raises(ConfigError, match="quantity"):
        g.plot(quantity="jerk")
    plt.close("all")
    empty = dataclasses.replace(g, max_condition=math.nan, excluded_hz=np.array([10.0, 20.0]))
    d = empty.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["max_condition"] is None and d["excluded_range_hz"] == [10.0, 20.0]
