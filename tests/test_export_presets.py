"""The LVL stage exports for every preset on the three VBB channels and on SP1
(seislvl.response: the viscous stand-in for Q matched mode by mode, its zeros refitted to the
hysteretic model where modes overlap, seislvl.response.refit)."""

import dataclasses

import numpy as np
import pytest
from conftest import insight_path
from hypothesis import given, settings
from hypothesis import strategies as st

from seislvl.errors import ConfigError, SolverError
from seislvl.model import PRESETS, eigenmodes, get_preset
from seislvl.response import (
    channel_lvl_response,
    lvl_channel_export,
    read_channel_response,
    write_lvl_inventory,
    zpk_response,
)
from seislvl.response.poles_zeros import lvl_state_space
from seislvl.response.refit import fit_numerator, real_modal_form, stage_errors

#: The exports whose state-space stage misses the hysteretic model by more than 2 % / 2 deg
#: (README): both have three platform modes within two half-power widths of each other.
#: Their zeros are refitted (fit="auto").
OVERLAPPING = {("fig14", "BHV"), ("table1-5", "BHW")}


def _channel(channel):
    if channel == "EHU":
        return read_channel_response(insight_path("sp_resp"), None), "SP1"
    return read_channel_response(insight_path("vbb_inventory"), f"XB.ELYSE.03.{channel}"), None


@pytest.mark.parametrize("channel", ["BHU", "BHV", "BHW", "EHU"])
def test_every_preset_exports_on_every_channel(channel, tmp_path):
    """Every preset's stage is written and verified within 2 % / 2 deg; the zeros are refitted
    exactly where the state space alone is outside those limits."""
    cr, sensor = _channel(channel)
    refitted = set()
    for name, preset in PRESETS.items():
        export = lvl_channel_export(preset.config, cr, sensor=sensor)
        check = write_lvl_inventory(export, tmp_path / f"{name}.xml")
        assert check.ok and (tmp_path / f"{name}.xml").exists(), name
        if export.refit == "used":
            refitted.add((name, channel))
            assert export.poles_zeros.fit.startswith("zeros and gain fitted")
            alone = lvl_channel_export(preset.config, cr, sensor=sensor, fit="state space")
            where = {"sensor": alone.sensor, "layout": alone.layout, "band_hz": alone.band_hz}
            gain_err, phase_err = stage_errors(alone.poles_zeros, preset.config, **where)
            assert gain_err > 0.02 or phase_err > 2.0
            # the refit keeps the stand-in's poles: the resonances and their widths
            np.testing.assert_allclose(
                np.sort_complex(export.poles_zeros.poles),
                np.sort_complex(alone.poles_zeros.poles),
            )
        else:
            assert export.refit == "not tried" and export.poles_zeros.fit == "state space"
    assert refitted == {f for f in OVERLAPPING if f[1] == channel}


def test_refit_follows_the_model_above_the_band_too():
    """fig14 on BHV: fitted from 0.01 Hz to 1.5 times the highest pole, the refitted stage
    stays within 2 % of the hysteretic model from the band's top to 4 times it, where the
    state space's viscous stand-in drifts (the loss of a dashpot grows with frequency)."""
    cr, _ = _channel("BHV")
    config = get_preset("fig14").config
    errs = {}
    for fit in ("refit", "state space"):
        ex = lvl_channel_export(config, cr, fit=fit)
        f = np.geomspace(ex.band_hz[1], 4 * ex.band_hz[1], 60)
        model = channel_lvl_response(config, f, sensor=ex.sensor, layout=ex.layout)
        errs[fit] = float(np.abs(np.abs(ex.poles_zeros.evaluate(f) / model) - 1).max())
    assert errs["refit"] < 0.02 < errs["state space"]


@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    n_modes=st.integers(1, 6),
    gain=st.floats(1e-3, 1e6),
)
def test_fit_numerator_recovers_a_rational_response(seed, n_modes, gain):
    """A response that is rational with the given poles is fitted exactly: its zeros and gain
    come back (round trip, evaluated by SciPy's freqs_zpk)."""
    rng = np.random.default_rng(seed)
    w = 2 * np.pi * rng.uniform(1.0, 80.0, n_modes)
    zeta = rng.uniform(0.002, 0.2, n_modes)
    upper = -zeta * w + 1j * w * np.sqrt(1 - zeta**2)
    poles = np.concatenate([upper, upper.conj()])
    wz = 2 * np.pi * rng.uniform(1.0, 80.0, n_modes - 1)
    zu = -rng.uniform(-0.05, 0.05, n_modes - 1) * wz + 1j * wz
    zeros = np.concatenate([zu, zu.conj(), [-rng.uniform(10.0, 1e3)]])
    f = np.geomspace(0.01, 300.0, 400)
    h = zpk_response(zeros, poles, gain, f)
    z, k = fit_numerator(poles, f, h)
    assert k == pytest.approx(gain, rel=1e-6)
    np.testing.assert_allclose(
        zpk_response(z, poles, k, f), h, rtol=1e-5, atol=1e-6 * np.abs(h).max()
    )


def test_real_modal_form_refuses_unpaired_poles():
    with pytest.raises(ConfigError, match="conjugate pairs"):
        real_modal_form(np.array([-1 + 10j, -2 + 5j]))


def test_low_q_is_refused_with_the_loss_angle(tmp_path):
    """Q = 5 on fig13: neither the state space (6.3 %) nor the refit holds the loss angle
    atan(1/Q) = 11.3 deg at every frequency; the refusal says so, and does not suggest the
    refit it already tried."""
    cr, _ = _channel("BHU")
    config = dataclasses.replace(get_preset("fig13").config, q=5.0)
    export = lvl_channel_export(config, cr)
    assert export.refit == "worse" and export.poles_zeros.fit == "state space"
    with pytest.raises(SolverError) as info:
        write_lvl_inventory(export, tmp_path / "q5.xml")
    text = str(info.value)
    assert "11.3 deg" in text and "came no closer" in text and "--fit refit" not in text
    assert not (tmp_path / "q5.xml").exists()


def test_state_space_alone_is_refused_with_the_refit_as_remedy(tmp_path):
    """fig14 on BHV with fit="state space": 5.2 % off; the refusal names the overlapping
    modes and suggests the refit."""
    cr, _ = _channel("BHV")
    export = lvl_channel_export(get_preset("fig14").config, cr, fit="state space")
    with pytest.raises(SolverError) as info:
        write_lvl_inventory(export, tmp_path / "x.xml")
    text = str(info.value)
    assert "Why:" in text and "half-power widths" in text and "--fit refit" in text
    assert float(text.split("read back: ")[1].split(" %")[0]) == pytest.approx(5.2, abs=0.05)
    with pytest.raises(ConfigError, match="fit"):
        lvl_channel_export(get_preset("fig14").config, cr, fit="vector")
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ConfigError, match="gain_tol"):
            lvl_channel_export(get_preset("fig14").config, cr, gain_tol=bad)
    with pytest.raises(ConfigError, match="phase_tol_deg"):
        lvl_channel_export(get_preset("fig14").config, cr, phase_tol_deg=0.0)
    with pytest.raises(ConfigError, match="h: "):
        fit_numerator(np.array([-1 + 10j, -1 - 10j]), np.array([1.0, 2.0]), np.zeros(2))


def test_each_mode_is_damped_as_the_hysteretic_loss_at_its_own_frequency():
    """The poles of the modal stand-in: each platform mode's damping ratio is 1/(2Q) times
    the ground's share of its strain energy (the loss of (1 + i/Q) at the mode's frequency),
    for fig14's spread modes (28-45 Hz); the single-reference dashpots scale it by f / f_ref."""
    c = get_preset("fig14").config
    m = eigenmodes(c)
    row = np.zeros(21)
    row[0] = 1.0
    axis = np.array([1.0, 0.0, 0.0])
    w_ref = 2 * np.pi * m.horizontal_frequencies_hz[0]
    for damping, scale in (
        ("modal", lambda f: 1.0),
        ("reference", lambda f: f / (w_ref / 2 / np.pi)),
    ):
        a, _, _ = lvl_state_space(c, row, axis, w_ref, damping=damping)
        poles = np.linalg.eigvals(a)
        for f, g, p in zip(m.frequencies_hz, m.ground_share, m.platform_share, strict=True):
            if f > 60 or p < 0.5:
                continue
            pole = poles[np.argmin(np.abs(np.abs(poles) - 2 * np.pi * f))]
            zeta = -pole.real / abs(pole)
            assert zeta == pytest.approx(g / (2 * c.q) * scale(f), rel=0.03), (damping, f)
