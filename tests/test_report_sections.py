"""Section helpers: where the Eq. 22 matrix is singular and why, the Fig. 14 difference, peak
refinement and the Monte Carlo uncertainties (seislvl.report.sections)."""

import dataclasses

import numpy as np
import pytest

from seislvl.frequency import (
    condition_number,
    default_layout,
    transfer_matrix,
    transfer_matrix_parts,
)
from seislvl.ground import monte_carlo
from seislvl.model import TABLE1, get_preset
from seislvl.report import Context, Settings
from seislvl.report.sections import (
    bootstrap_error,
    fig14_difference,
    fig14_explanation,
    refined_peak,
    singular_frequencies,
    split_half,
)


def test_eq22_is_singular_where_rotation_about_y_cancels():
    """The spike of cond(T) near 4.4 Hz: no SP senses rotation about Y, and in the VBB rows
    the inertial and gravity-tilt terms of Eq. 31 cancel."""
    lay = default_layout()
    (s,) = singular_frequencies(lay)
    assert s["null_motion"] == "angular acceleration about Y" and s["null_share"] > 0.999
    assert s["sensors_blind"] == ["SP1", "SP2", "SP3"]
    t0, t2 = transfer_matrix_parts(lay)
    expected = np.sqrt(-t2[:3, 4] / t0[:3, 4]) / (2 * np.pi)
    assert np.allclose(expected, s["freq_hz"], rtol=1e-9)
    assert s["freq_hz"] == pytest.approx(4.40, abs=0.01)
    f = np.array([s["freq_hz"] * 0.9, s["freq_hz"], s["freq_hz"] * 1.1])
    cond = condition_number(transfer_matrix(lay, f))
    assert cond[1] > 1e3 * max(cond[0], cond[2])  # the spike
    no_gravity = dataclasses.replace(lay, rotation_sensitivity=False)
    assert singular_frequencies(no_gravity) == []


def test_fig14_difference_from_the_model():
    d = fig14_difference(Context(Settings.for_mode(True)))
    low, high = sorted((TABLE1[4].fx_hz, TABLE1[4].fy_hz))
    assert len(d["orderings_hz"]) == 6
    assert d["best_lower_hz"] < low - 5  # no ordering reaches the measurement
    assert d["scale_for_lower"] > 1.5 and d["upper_at_scale_hz"] > high + 2
    text = fig14_explanation(d)
    assert "leg 3" in text and f"{d['best_lower_hz']:.1f}" in text


def test_refined_peak():
    def gain(f):
        return 1.0 / np.hypot(1 - (f / 40.123) ** 2, 1 / 30 * f / 40.123)

    f = np.linspace(5, 100, 300)
    assert refined_peak(f, gain(f), gain) == pytest.approx(40.123, abs=(f[1] - f[0]) / 20)


def test_monte_carlo_uncertainties():
    row = TABLE1[0]
    res = monte_carlo(
        get_preset("table1-1").config, (row.fx_hz, row.fy_hz), draws=20_000, seed=1, progress=False
    )
    mc = split_half(res)
    assert all(v is not None and v >= 0 for v in mc.values())
    assert mc["A_n_m"] < 0.05 * res.trade_off.a_n_m  # small against the value itself
    rng = np.random.default_rng(0)
    assert np.all(bootstrap_error(np.ones((30, 3)), np.median) == 0)
    x = rng.normal(size=(400, 2))
    err = bootstrap_error(x, np.median)
    assert err.shape == (2,) and np.all((0.03 < err) & (err < 0.1))  # ~1.25/sqrt(400)
