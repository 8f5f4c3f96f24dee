"""Calibration errors of the six sensors (Sect. 5.2, Table 3, Figs. 24-26)."""

import dataclasses
import json
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import default_layout
from seislvl.model import get_preset
from seislvl.rotation import (
    CALIBRATION_ERRORS,
    calibration_monte_carlo,
    hp3_wavefield,
    perturb_layout,
)


@pytest.fixture(scope="module")
def near():
    return hp3_wavefield(distance_m=1.0)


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


def _azimuth(axis):
    return math.degrees(math.atan2(axis[1], axis[0]))


def test_perturb_layout_without_errors_changes_nothing():
    lay = default_layout()
    same = perturb_layout(lay, np.random.default_rng(0), errors={})
    for a, b in zip(lay.sensors, same.sensors, strict=True):
        assert np.allclose(a.axis, b.axis, atol=1e-15) and a.position_m == b.position_m
        assert a.gain == b.gain and a.inertia_ratio == b.inertia_ratio


def test_perturb_layout_turns_the_axes_as_asked():
    """An azimuth error alone turns each axis about the vertical (dip kept); a dip error
    alone tilts it in its vertical plane (azimuth kept); both keep unit axes."""
    lay = default_layout()
    az = perturb_layout(lay, np.random.default_rng(1), errors={"vbb_azimuth_deg": 5.0})
    dip = perturb_layout(lay, np.random.default_rng(1), errors={"vbb_dip_deg": 5.0})
    for s, a, d in zip(lay.sensors, az.sensors, dip.sensors, strict=True):
        assert np.linalg.norm(a.axis) == pytest.approx(1.0)
        assert np.linalg.norm(d.axis) == pytest.approx(1.0)
        assert a.axis[2] == pytest.approx(s.axis[2], abs=1e-12)
        if s.is_pendulum:
            turn = (_azimuth(a.axis) - _azimuth(s.axis) + 180) % 360 - 180
            assert 0 < abs(turn) < 25
            assert _azimuth(d.axis) == pytest.approx(_azimuth(s.axis), abs=1e-9)
            assert d.axis[2] != pytest.approx(s.axis[2], abs=1e-6)
        else:
            assert np.allclose(a.axis, s.axis) and np.allclose(d.axis, s.axis)


def test_calibration_result_protocol(near):
    """to_dict (the summary) is JSON without NaN, also for a dispersive wavefield; the text
    gives the errors and the largest sources; plot draws one Fig. 26 panel."""
    import matplotlib.pyplot as plt

    c = get_preset("fig13").config
    r = calibration_monte_carlo(c, near, draws=4, seed=2, one_at_a_time_draws=1)
    d = r.to_dict()
    assert d == r.summary() and d["draws"] == 4 and d["fs_hz"] == 100.0
    json.dumps(d, allow_nan=False)
    text = str(r)
    assert text == r.format_text() and "largest rotation error sources" in text
    assert "10-20 Hz: phase velocity (ground motion)" in text
    ax = r.plot().ax
    assert "10-20 Hz, platform motion (4 draws)" in ax.get_title() and ax.patches
    ax = r.plot(band=(30, 40), frame="ground").ax
    assert "30-40 Hz, ground motion" in ax.get_title()
    with pytest.raises(ConfigError, match="band"):
        r.plot(band=(1.0, 2.0))
    plt.close("all")
    rec = hp3_wavefield(distance_m=5.0, strokes=1, phase_velocity=lambda f: 140.0 + f)
    s = calibration_monte_carlo(c, rec, draws=2, one_at_a_time_draws=1).to_dict()
    json.dumps(s, allow_nan=False)
    assert s["phase_velocity"]["10-20 Hz"]["true"] is None


def test_calibration_refuses_bad_settings(near):
    c = get_preset("fig13").config
    with pytest.raises(ConfigError, match="draws"):
        calibration_monte_carlo(c, near, draws=0)
    with pytest.raises(ConfigError, match="phase_bands"):
        calibration_monte_carlo(c, near, draws=1, phase_bands=[(30.0, 60.0)])
    with pytest.raises(ConfigError, match="decimate_to_hz"):
        calibration_monte_carlo(c, dataclasses.replace(near, fs_hz=250.0), draws=1)
    assert set(CALIBRATION_ERRORS) >= {"vbb_dip_deg", "sp_gain"}
