"""Monte Carlo inversion (Sect. 5.1.2, Fig. 21): seeds, chunks, trade-off curve, coverage,
per-foot non-uniqueness, mode directions, Dask, and the result protocol."""

import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.ground import Priors, chi2, horizontal_frequencies, monte_carlo
from seislvl.model import Result, get_preset


def test_same_seed_same_result_and_chunking_bounded(fig13):
    a = monte_carlo(fig13, (45.4, 45.4), draws=30_000, seed=3, chunk_size=7_000, progress=False)
    b = monte_carlo(fig13, (45.4, 45.4), draws=30_000, seed=3, chunk_size=7_000, progress=False)
    assert np.array_equal(a.chi2, b.chi2)
    assert all(np.array_equal(a.best[k], b.best[k]) for k in a.best)
    c = monte_carlo(fig13, (45.4, 45.4), draws=30_000, seed=4, chunk_size=7_000, progress=False)
    assert not np.array_equal(a.chi2, c.chi2)
    assert a.n_draws == 30_000 and a.chi2.size < 30_000  # only draws below keep_chi2 are kept


@pytest.mark.parametrize("name", ["table1-1", "table1-6"])
def test_flat_configurations_reach_chi2_below_one(name):
    """Table 1 rows 1 and 6 (flat): the model fits both frequencies, chi2_min < 1."""
    preset = get_preset(name)
    row = preset.measured
    r = monte_carlo(preset.config, (row.fx_hz, row.fy_hz), draws=100_000, seed=0, progress=False)
    assert r.chi2_min < 1.0
    best = horizontal_frequencies(
        preset.config, kh_g=r.best["kh_g"], c_g=r.best["c_g"], kv_g=r.best["kv_g"]
    )
    assert chi2(best, (row.fx_hz, row.fy_hz), 0.3)[0] == pytest.approx(r.chi2_min)


def test_trade_off_curve_follows_the_series_law(fig13):
    """Accepted solutions lie on A/kh_g + B/C_g = 1 with B/A close to L^2 (each leg's
    kh_g and C_g act as compliances 1/kh_g + L^2/C_g in series)."""
    r = monte_carlo(fig13, (45.4, 45.4), draws=200_000, seed=1, progress=False)
    t = r.trade_off
    acc = r.accepted
    res = t.residual(r.kh_g[acc], r.c_g[acc])
    assert np.median(np.abs(res)) < 0.03
    assert t.b_n_m_rad / t.a_n_m == pytest.approx(0.0755**2, rel=0.15)
    assert t.a_err < 0.05 * t.a_n_m


def test_synthetic_recovery_coverage_over_seeds(fig13):
    """Truth -> frequencies + N(0, 0.3 Hz) -> Monte Carlo: the truth lies in the 95 %
    region (chi2 <= chi2_min + 5.99) for most seeds (binomial: >= 8 of 10 expected)."""
    truth_kh, truth_cg = 4e5, 2e4
    f_true = horizontal_frequencies(fig13, kh_g=[truth_kh], c_g=[truth_cg], kv_g=[1e7])[0]
    inside = 0
    for seed in range(10):
        rng = np.random.default_rng(100 + seed)
        data = f_true + rng.normal(0, 0.3, 2)
        r = monte_carlo(
            fig13,
            data,
            draws=40_000,
            seed=seed,
            progress=False,
            priors=Priors(kh_g=(1e5, 3e6), c_g=(3e3, 3e5)),
        )
        c2_truth = chi2(np.array([f_true]), data, 0.3)[0]
        inside += r.contains(c2_truth)
    assert inside >= 8


def test_per_foot_inversion_is_non_unique(fig13):
    """Six unknowns from two frequencies: the accepted per-foot values spread over decades."""
    r = monte_carlo(fig13, (45.4, 45.4), draws=60_000, seed=2, per_foot=True, progress=False)
    acc = r.accepted
    assert acc.sum() > 10
    assert r.kh_g.shape[1] == 3 and r.trade_off is None
    spread = np.ptp(np.log10(r.kh_g[acc]), axis=0)
    assert np.all(spread > 0.5)


def test_bad_input(fig13):
    for kwargs in ({"data_hz": (45.4,)}, {"data_hz": (45.4, -1)}, {"sigma_hz": 0.0}, {"draws": 0}):
        args = {"data_hz": (45.4, 45.4), **kwargs}
        with pytest.raises(ConfigError):
            monte_carlo(fig13, args.pop("data_hz"), progress=False, **args)
    with pytest.raises(ConfigError, match="prior"):
        Priors(kh_g=(1e6, 1e5))


def test_dask_local_cluster_gives_the_in_process_result(fig13):
    """Two worker processes, same seed: the in-process result, bit for bit (every process
    runs the kernel as loaded from Numba's cache; a first call compiles it in a process of
    its own, ``tests/test_warm.py``)."""
    from conftest import require

    require("distributed")
    kw = {"draws": 40_000, "seed": 9, "chunk_size": 10_000, "progress": False}
    local = monte_carlo(fig13, (45.4, 45.4), **kw)
    remote = monte_carlo(fig13, (45.4, 45.4), dask="local:2", **kw)
    assert np.array_equal(local.kh_g, remote.kh_g) and np.array_equal(local.c_g, remote.c_g)
    np.testing.assert_array_equal(local.chi2, remote.chi2)
    assert local.chi2_min == remote.chi2_min


def test_mode_directions_narrow_the_per_foot_inversion():
    """Per foot, two frequencies leave the feet interchangeable; adding the two mode
    azimuths (as a tilted, unevenly coupled LVL shows them, Sect. 3.3.1) shrinks the
    accepted set."""
    from seislvl.ground import horizontal_modes

    c = get_preset("fig14").config
    truth = horizontal_modes(c, kh_g=[c.kh_g], c_g=[c.c_g], kv_g=[c.kv_g])
    f, d = truth.horizontal_frequencies_hz[0], truth.direction_deg[0]
    kw = {
        "draws": 60_000,
        "seed": 5,
        "per_foot": True,
        "progress": False,
        "priors": Priors(kh_g=(3e4, 3e6), c_g=(3e3, 3e5)),
    }
    plain = monte_carlo(c, f, **kw)
    with_dir = monte_carlo(c, f, directions_deg=d, sigma_direction_deg=5.0, **kw)
    assert with_dir.accepted.sum() < 0.7 * plain.accepted.sum()
    with pytest.raises(ConfigError):
        monte_carlo(c, f, directions_deg=(10.0,), **kw)


def test_result_protocol_shared_and_per_foot(fig13):
    """to_dict is the JSON summary (and summary() the same), format_text the command line's
    text, plot the Fig. 21 scatter (shared) or one colour per foot."""
    r = monte_carlo(fig13, (45.4, 45.4), draws=20_000, seed=1, progress=False)
    assert isinstance(r, Result)
    d = r.to_dict()
    assert d == r.summary() and json.loads(json.dumps(d)) == d
    assert d["n_accepted"] == int(r.accepted.sum()) and "trade_off" in d
    assert "directions_deg" not in d
    text = str(r)
    assert text == r.format_text()
    assert text.startswith("20000 draws, data 45.40/45.40 Hz") and "trade-off A/kh_g" in text
    ax = r.plot().ax
    assert ax.get_xlabel() == "kh_g [N/m]" and ax.get_lines()  # the fitted curve
    plt.close(ax.figure)
    p = monte_carlo(
        fig13,
        (45.4, 45.4),
        draws=5_000,
        seed=1,
        per_foot=True,
        progress=False,
        directions_deg=(10.0, 100.0),
    )
    d = p.to_dict()
    assert d["directions_deg"] == [10.0, 100.0] and d["sigma_direction_deg"] == 5.0
    assert "azimuths 10/100 +- 5 deg" in p.format_text()
    ax = p.plot().ax
    assert len(ax.collections) == 6  # kept and accepted draws of each foot
    plt.close(ax.figure)


def test_a_misfit_is_said_not_hidden():
    """Frequencies no drawn ground can give: no draw is kept, ``fits_data`` is False and
    the text says the model does not fit, instead of '0 accepted' of a best point; a good
    fit says it fits and names the trade-off curve."""
    from seislvl.ground import monte_carlo
    from seislvl.model import get_preset

    c = get_preset("table1-3").config
    bad = monte_carlo(c, (9000.0, 9000.0), draws=2000, seed=0, progress=False)
    text = bad.format_text()
    assert not bad.to_dict()["fits_data"] and "does not fit these frequencies" in text
    assert "no draw kept" in text and "0 accepted" not in text
    good = monte_carlo(c, (34.8, 34.0), draws=20000, seed=0, progress=False)
    assert good.to_dict()["fits_data"] and "does not fit" not in good.format_text()
    assert "the data fix the curve" in good.format_text()


def test_curve_check_shortfall_is_the_order_statistics_of_a_uniform_sample():
    """The span of n uniform draws falls short of the distribution's by 2 W / (n + 1) on
    average, with a standard deviation of sqrt(2) W / (n + 1) (checked on 20,000 samples of
    48); CurveCheck allows the mean and two standard deviations, estimated from the sample's
    own range R as (2 + 2 sqrt(2)) R / (n - 1), which covers the shortfall of about 95 % of
    the samples."""
    from seislvl.ground import CurveCheck

    rng = np.random.default_rng(1)
    n, width = 48, 0.33
    x = rng.uniform(0, width, (20_000, n))
    r = np.ptp(x, axis=1)
    assert np.mean(width - r) == pytest.approx(2 * width / (n + 1), rel=0.02)
    assert np.std(width - r) == pytest.approx(np.sqrt(2) * width / (n + 1), rel=0.05)
    allowed = (2 + 2 * np.sqrt(2)) * r / (n - 1)
    assert 0.93 < np.mean(width - r <= allowed) < 0.98
    short = CurveCheck(n, 0.03, 0.25, 0.25 * (2 + 2 * np.sqrt(2)) / (n - 1))
    assert not short.holds and "a point, not a curve" in short.reason
    off = CurveCheck(n, 0.2, 1.0, 0.04)
    assert not off.holds and "20.0 % off the fitted curve" in off.reason


def test_curve_check_refuses_per_foot_runs(fig13):
    from seislvl.errors import ConfigError

    r = monte_carlo(fig13, (45.0, 46.0), draws=2000, per_foot=True, progress=False)
    with pytest.raises(ConfigError, match="shared ground parameters"):
        r.curve_check()


def test_the_text_and_json_state_the_limits_the_run_used(fig13):
    """The keep limit and the acceptance width are the run's own, in the text and the JSON
    (a far-off datum keeps nothing: the text names the limit that was used)."""
    import scipy.stats

    from seislvl.ground import DELTA_CHI2_95, KEEP_CHI2

    assert DELTA_CHI2_95 == scipy.stats.chi2.ppf(0.95, 2)
    r = monte_carlo(fig13, (200.0, 201.0), draws=2_000, seed=0, keep_chi2=7.5, progress=False)
    assert r.chi2.size == 0 and "keep limit of 7.5" in r.format_text()
    d = r.to_dict()
    assert d["keep_chi2"] == 7.5 and d["delta_chi2"] == DELTA_CHI2_95
    r = monte_carlo(fig13, (45.4, 45.4), draws=2_000, seed=0, progress=False)
    assert r.keep_chi2 == KEEP_CHI2 and np.all(r.chi2 <= KEEP_CHI2)
    assert r.fit_limit == scipy.stats.chi2.ppf(0.95, 2)


@pytest.mark.parametrize("keep", [0.0, -1.0, float("nan")])
def test_a_keep_limit_that_keeps_nothing_is_refused(fig13, keep):
    with pytest.raises(ConfigError, match="keep_chi2"):
        monte_carlo(fig13, (45.4, 45.4), draws=100, keep_chi2=keep, progress=False)
