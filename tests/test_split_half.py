"""The Monte Carlo uncertainty of an inversion run from its two halves (seislvl.ground.split_half),
on synthetic runs whose spread from run to run is known by repeating them."""

import math

import numpy as np
import pytest

from seislvl.ground import MonteCarloResult, fit_trade_off, monte_carlo, split_half
from seislvl.model import TABLE1, get_preset

A_TRUE, B_TRUE = 2.0e5, 3.0e3  # N/m, N m/rad


def _run(rng, n=2000, noise=0.02):
    """A synthetic kept sample: draws on the curve A/kh + B/C = 1 (Eq. 19) with a relative
    scatter, and chi2 uniform in [0, 1] (all accepted, weights between exp(-1/2) and 1)."""
    x = rng.uniform(0.1, 0.9, n) / A_TRUE  # 1/kh
    y = (1 - A_TRUE * x) / B_TRUE * (1 + noise * rng.normal(size=n))  # 1/C
    c2 = rng.uniform(0.0, 1.0, n)
    return MonteCarloResult(
        data_hz=(40.0, 41.0),
        sigma_hz=0.3,
        n_draws=n,
        seed=None,
        per_foot=False,
        kh_g=1 / x,
        c_g=1 / y,
        kv_g=np.full(n, 1e6),
        horizontal_frequencies_hz=np.zeros((n, 2)),
        chi2=c2,
        chi2_min=float(c2.min()),
        best={},
    )


def test_split_half_matches_the_run_to_run_spread():
    """Over many independent runs: the mean split-half estimate of A and B is sqrt(2/pi) times
    the standard deviation of the full-run values (normal statistics whose variance falls as
    1/n), and that of chi2_min is the standard deviation of the full run's minimum (the
    minimum of n uniform draws is nearly exponential)."""
    rng = np.random.default_rng(11)
    full, est = [], []
    for _ in range(300):
        r = _run(rng)
        t = fit_trade_off(r.kh_g, r.c_g, r.weights)
        full.append((r.chi2_min, t.a_n_m, t.b_n_m_rad))
        s = split_half(r)
        est.append((s["chi2_min"], s["A_n_m"], s["B_n_m_rad"]))
    full, est = np.array(full), np.array(est, dtype=float)
    sd = full.std(axis=0, ddof=1)
    assert est[:, 0].mean() / sd[0] == pytest.approx(1.0, rel=0.2)
    for k in (1, 2):
        assert est[:, k].mean() / sd[k] == pytest.approx(math.sqrt(2 / math.pi), rel=0.15)
    assert abs(full[:, 1].mean() / A_TRUE - 1) < 0.01  # the fit itself is unbiased


def test_too_few_draws_or_per_foot_give_none():
    rng = np.random.default_rng(0)
    small = _run(rng, n=5)
    assert split_half(small) == {"chi2_min": None, "A_n_m": None, "B_n_m_rad": None}
    r = _run(rng, n=100)
    per_foot = MonteCarloResult(**{**r.__dict__, "kh_g": np.tile(r.kh_g[:, None], (1, 3))})
    assert split_half(per_foot)["A_n_m"] is None


def test_on_a_table1_inversion():
    """On the inversion of Table 1 row 1: small against the values themselves."""
    row = TABLE1[0]
    res = monte_carlo(
        get_preset("table1-1").config, (row.fx_hz, row.fy_hz), draws=20_000, seed=1, progress=False
    )
    mc = split_half(res)
    assert all(v is not None and v >= 0 for v in mc.values())
    assert mc["A_n_m"] < 0.05 * res.trade_off.a_n_m
