"""Phase velocity from rotation and acceleration (Sect. 5.2, Eq. 20, Fig. 23)."""

import json
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.rotation import PhaseVelocityFit, fit_phase_velocity, hp3_wavefield, rotation_from_feet
from seislvl.rotation.phase_velocity import band_pass


@pytest.fixture(scope="module")
def far():
    return hp3_wavefield(distance_m=300.0)


def test_dispersive_wave_gives_the_band_velocity(far):
    rec = hp3_wavefield(distance_m=300.0, phase_velocity=lambda f: 120.0 + 1.5 * f)
    r = rotation_from_feet(rec, geometric_correction=False)
    for band, mid in (((10, 20), 15), ((30, 40), 35)):
        fit = fit_phase_velocity(
            r.transverse_rate, r.vertical_acceleration, rec.fs_hz, band_hz=band
        )
        assert fit.c_m_s == pytest.approx(120 + 1.5 * mid, rel=0.03)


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


def test_band_pass_keeps_the_band_and_removes_the_rest():
    fs = 500.0
    t = np.arange(5000) / fs
    inside, outside = np.sin(2 * np.pi * 35.0 * t), np.sin(2 * np.pi * 5.0 * t)
    y = band_pass(np.array([inside, outside]), fs, (30.0, 40.0))
    mid = slice(1000, 4000)
    assert np.abs(y[0, mid] - inside[mid]).max() < 0.05
    assert np.abs(y[1, mid]).max() < 1e-3
    with pytest.raises(ConfigError, match="band_hz"):
        band_pass(inside, fs, (30.0, 300.0))


def test_uncorrelated_or_unequal_records_are_refused(far):
    r = rotation_from_feet(far)
    with pytest.raises(ConfigError, match="rotation_rate"):
        fit_phase_velocity(np.zeros_like(r.transverse_rate), r.vertical_acceleration, far.fs_hz)
    with pytest.raises(ConfigError, match="rotation_rate"):
        fit_phase_velocity(r.transverse_rate[:-1], r.vertical_acceleration, far.fs_hz)


def test_phase_velocity_fit_protocol(far):
    """The fit keeps its records (for Fig. 23), gives JSON without them and one line of
    text; a fit built without records cannot plot."""
    import matplotlib.pyplot as plt

    r = rotation_from_feet(far, geometric_correction=False)
    fit = fit_phase_velocity(r.transverse_rate, r.vertical_acceleration, far.fs_hz)
    d = fit.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["c_m_s"] == pytest.approx(150.0, rel=0.02) and d["band_hz"] == [30.0, 40.0]
    assert d["samples"] == r.transverse_rate.size and d["fs_hz"] == far.fs_hz
    assert str(fit).startswith("Eq. 20, 30-40 Hz: c = 149") and str(fit) == fit.format_text()
    ax = fit.plot().ax
    assert len(ax.lines) == 2 and ax.get_title() == "30-40 Hz"
    plt.close(ax.figure)
    bare = PhaseVelocityFit(150.0, 1.0, (30.0, 40.0))
    assert bare.to_dict()["samples"] is None and bare.to_dict()["fs_hz"] is None
    assert math.isnan(bare.fs_hz) and bare.order == 5
    with pytest.raises(ConfigError, match="no records"):
        bare.plot()


def test_a_fit_that_is_not_a_phase_velocity_is_flagged():
    """Eq. 20's sign reversed gives c < 0, and a rotation unrelated to the acceleration a
    small correlation: both are flagged with the reason, in the text and the JSON; a
    proportional pair is reliable."""
    import json

    rng = np.random.default_rng(0)
    fs = 100.0
    a = rng.normal(size=4000)
    good = fit_phase_velocity(a / 150.0, a, fs, band_hz=(10.0, 20.0))
    assert good.reliable and good.correlation == pytest.approx(1.0)
    assert good.c_m_s == pytest.approx(150.0)
    flipped = fit_phase_velocity(-a / 150.0, a, fs, band_hz=(10.0, 20.0))
    assert not flipped.reliable and "c < 0" in flipped.problem
    noise = fit_phase_velocity(a / 150.0 + rng.normal(size=a.size) / 20.0, a, fs,
                               band_hz=(10.0, 20.0))  # fmt: skip
    assert noise.c_m_s > 0 and abs(noise.correlation) < 0.7 and not noise.reliable
    assert "not a phase velocity" in noise.format_text()
    d = json.loads(json.dumps(noise.to_dict(), allow_nan=False))
    assert d["reliable"] is False and "correlation" in d["problem"]
