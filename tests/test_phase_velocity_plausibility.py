"""Physical plausibility of the phase velocities of six recorded channels
(seislvl.rotation.plausibility, Sect. 5.2, Eqs. 20 and 22).

Eq. 22 inverts any six records: before the checks, the Fig. 24 record with SP2's sign
flipped gave 0.3 m/s on the platform and 0.7 m/s in the ground frame, and with the VBBs in
nm/s^2 beside SPs in m/s^2 0.7 and 1.8 m/s, the ground-frame ones marked reliable; the true
phase velocity is 150 m/s."""

import math
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seislvl.errors import ConfigError
from seislvl.frequency import default_layout
from seislvl.model import get_preset
from seislvl.rotation import (
    hp3_wavefield,
    lvl_motion_from_sensors,
    phase_velocities_from_records,
    six_sensor_stream,
)
from seislvl.rotation.plausibility import (
    MAX_RIGID_RESIDUAL,
    MAX_RMS_RATIO,
    PLAUSIBLE_C_M_S,
    CheckedFit,
    check_outputs,
    velocity_problem,
)

BAND_HZ = (30.0, 40.0)  # the default band
SP2 = 4  # its row in the default layout (VBB U, V, W, SP1, SP2, SP3)


@pytest.fixture(scope="module")
def config():
    return get_preset("fig13").config


@pytest.fixture(scope="module")
def fig24(config):
    """The six outputs of the Fig. 24 record (150 m/s, source 1.13 m away at 180 deg)."""
    m = lvl_motion_from_sensors(config, hp3_wavefield(seed=1))
    return m.outputs, m.fs_hz


@pytest.fixture(scope="module")
def base(config, fig24):
    """Its phase velocities as recorded."""
    return analyse(config, *fig24).phase_velocities


def analyse(config, outputs, fs_hz, band_hz=BAND_HZ):
    """`seislvl rotation` on the six outputs written as a MiniSEED file (no hp3.json: the
    Fig. 24 source azimuth)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "six.mseed"
        six_sensor_stream(outputs, fs_hz).write(str(path), format="MSEED", encoding="FLOAT64")
        return phase_velocities_from_records(config, path, band_hz=band_hz)


def test_a_flipped_sp2_is_not_reliable_and_named(config, fig24):
    y, fs = fig24
    flipped = y.copy()
    flipped[SP2] *= -1
    result = analyse(config, flipped, fs)
    pv = result.phase_velocities
    assert pv.ground.c_m_s == pytest.approx(0.68, abs=0.05)  # what was marked reliable
    assert pv.sensors.c_m_s == pytest.approx(0.27, abs=0.05)
    assert not pv.ground.reliable and not pv.sensors.reliable
    problem = pv.ground_problem
    assert problem.startswith(f"rigid-body residual 0.85 > {MAX_RIGID_RESIDUAL:g}")
    assert "without SP2 (XX.LVL.65.HHV) it is 0.025" in problem
    assert "c = 0.679 m/s is outside the physical range 20-10000 m/s" in problem
    assert pv.platform_problem.startswith("rigid-body residual 0.85")
    d = result.to_dict()
    assert d["ground"]["reliable"] is False and d["ground"]["problem"] == problem
    assert d["sensors"]["reliable"] is False
    assert d["plausibility"]["passed"] is False
    assert d["plausibility"]["rigid_residual"] == pytest.approx(0.85, abs=0.01)
    assert f"(not a phase velocity: {problem})" in result.format_text()


def test_mixed_units_are_not_reliable_and_named(config, fig24):
    y, fs = fig24
    mixed = y.copy()
    mixed[:3] *= 1e9  # the VBBs in nm/s^2
    pv = analyse(config, mixed, fs).phase_velocities
    assert pv.ground.c_m_s == pytest.approx(1.8, abs=0.1)
    assert pv.sensors.c_m_s == pytest.approx(0.71, abs=0.05)
    assert not pv.ground.reliable and not pv.sensors.reliable
    problem = pv.ground_problem
    assert problem.startswith(f"channel RMS ratio 1.9e+09 > {MAX_RMS_RATIO:.0e} in 30-40 Hz")
    assert "mixed units" in problem and "rigid-body residual 0.72" in problem


def test_the_good_records_stay_reliable(config, fig24):
    """The Fig. 24 record, and a plane wave from 50 m whose ground-frame velocity is the true
    150 m/s within its error bar in both bands of Fig. 23."""
    y, fs = fig24
    result = analyse(config, y, fs)
    assert result.plausibility.problem is None and result.phase_velocities.ground.reliable
    assert result.phase_velocities.ground.c_m_s == pytest.approx(150.0, rel=0.06)
    assert ": passed (each velocity is checked" in result.plausibility.format_text()
    m = lvl_motion_from_sensors(config, hp3_wavefield(distance_m=50.0, seed=2))
    for band in ((10.0, 20.0), (30.0, 40.0)):
        ground = analyse(config, m.outputs, m.fs_hz, band).phase_velocities.ground
        assert ground.reliable and isinstance(ground, CheckedFit)
        assert abs(ground.c_m_s - 150.0) <= ground.c_err_m_s


@pytest.mark.parametrize(
    ("kind", "words"),
    [("stuck", "is constant for 90 % of the record"), ("clipped", "is clipped: 22 %")],
)
def test_a_stuck_or_clipped_channel_is_named_not_the_azimuth(config, fig24, kind, words):
    """Such a channel once gave c < 0 with "check the source azimuth"; the reason now names
    the channel first."""
    y, fs = fig24
    bad = y.copy()
    if kind == "stuck":
        bad[SP2, 100:] = bad[SP2, 100]
    else:
        lim = 0.05 * np.abs(bad[SP2]).max()
        bad[SP2] = np.clip(bad[SP2], -lim, lim)
    pv = analyse(config, bad, fs).phase_velocities
    for problem in (pv.ground_problem, pv.platform_problem):
        assert problem.startswith(f"SP2 (XX.LVL.65.HHV) {words}")
        assert "azimuth" not in problem
    for row in (0, 5):  # VBB U and SP3 stuck gave c < 0 before
        stuck = y.copy()
        stuck[row, 100:] = stuck[row, 100]
        problem = analyse(config, stuck, fs).phase_velocities.ground_problem
        assert " is constant for 90 %" in problem and "azimuth" not in problem


@settings(
    max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    exponent=st.floats(-6.0, 6.0, allow_nan=False),
    channel=st.integers(0, 5),
)
def test_common_units_change_nothing_and_one_flipped_sign_is_caught(
    config, fig24, base, exponent, channel
):
    """All six channels scaled by one positive factor: the same c and flags (units common to
    all channels are fine); one channel's sign flipped as well: not reliable."""
    y, fs = fig24
    k = 10.0**exponent
    scaled = analyse(config, k * y, fs).phase_velocities
    for a, b in ((base.ground, scaled.ground), (base.sensors, scaled.sensors)):
        assert b.c_m_s == pytest.approx(a.c_m_s, rel=1e-9)
    assert (scaled.ground_problem, scaled.platform_problem is None) == (
        base.ground_problem,
        base.platform_problem is None,
    )
    assert base.ground.reliable
    sign = np.ones((6, 1))
    sign[channel] = -1.0
    flipped = analyse(config, k * sign * y, fs).phase_velocities
    assert not flipped.ground.reliable and not flipped.sensors.reliable
    assert flipped.ground_problem.startswith("rigid-body residual")


def test_check_outputs_values_and_refusals(fig24):
    y, fs = fig24
    checks = check_outputs(y, fs, BAND_HZ)
    assert checks.names == default_layout().names and checks.problems == ()
    assert checks.rigid_residual == pytest.approx(0.021, abs=0.005)
    assert 1 < checks.rms_ratio < 3 and len(checks.without) == 6
    d = checks.to_dict()
    assert d["passed"] and d["max_rms_ratio"] == MAX_RMS_RATIO
    assert d["plausible_c_m_s"] == list(PLAUSIBLE_C_M_S)
    quiet = y.copy()
    quiet[3] *= 1e-7  # SP1 with almost no signal
    assert "dead channel" in check_outputs(quiet, fs, BAND_HZ).problem
    for bad in (y[:5], y[:, :8], np.where(np.arange(y.shape[1]) == 3, np.nan, y)):
        with pytest.raises(ConfigError, match="outputs"):
            check_outputs(bad, fs, BAND_HZ)
    with pytest.raises(ConfigError, match="names"):
        check_outputs(y, fs, BAND_HZ, names=["a", "b"])
    with pytest.raises(ConfigError, match="band_hz"):
        check_outputs(y, fs, (30.0, 60.0))


def test_velocity_range():
    lo, hi = PLAUSIBLE_C_M_S
    assert velocity_problem(150.0) is None and velocity_problem(lo) is None
    assert velocity_problem(hi) is None
    assert "outside the physical range 20-10000 m/s" in velocity_problem(0.7)
    assert "c = 2e+04 m/s" in velocity_problem(2e4)
    assert velocity_problem(-3.0) is None  # left to the fit's own reason (its sign)
    assert "c = -3 m/s" in velocity_problem(-3.0, negative=True)
    assert not math.isnan(lo) and lo < 110 < hi  # the paper's slowest regolith (Sect. 6)
