"""The Monte Carlo inversion of a described instrument (seislvl.ground.instrument_inversion,
`seislvl invert mc --instrument`): on the described LVL it sees monte_carlo's draws and
agrees with the batched kernel draw for draw (two independent solvers); a synthetic geophone
plate's springs come back; seeds reproduce; bad descriptions and options are refused by
name."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.ground import Priors, monte_carlo
from seislvl.ground.instrument_inversion import instrument_monte_carlo
from seislvl.model import get_preset
from seislvl.model.geophone_plate import geophone_plate_instrument
from seislvl.model.instrument import Body, Instrument, PointLink
from seislvl.model.instrument_modes import instrument_modes
from seislvl.model.lvl_instrument import lvl_instrument


def test_the_described_lvl_agrees_with_the_batched_kernel_draw_for_draw():
    """With monte_carlo's priors and seed, the same draws (the kept kh_g, C_g identical); the
    assembler's pairs within
    1e-9 of the certified kernel's, chi2 within 1e-6, the same accepted set and trade-off."""
    cfg = get_preset("fig13").config
    mine = instrument_monte_carlo(lvl_instrument(cfg), (45.4, 45.4), draws=1500,
                                  priors=Priors(), progress=False).result  # fmt: skip
    ref = monte_carlo(cfg, (45.4, 45.4), draws=1500, progress=False)
    np.testing.assert_array_equal(mine.kh_g, ref.kh_g)
    np.testing.assert_array_equal(mine.c_g, ref.c_g)
    np.testing.assert_allclose(mine.horizontal_frequencies_hz, ref.horizontal_frequencies_hz,
                               rtol=1e-9)  # fmt: skip
    np.testing.assert_allclose(mine.chi2, ref.chi2, rtol=1e-6, atol=1e-6)
    np.testing.assert_array_equal(mine.accepted, ref.accepted)
    assert mine.trade_off.a_n_m == pytest.approx(ref.trade_off.a_n_m, rel=1e-6)
    assert mine.trade_off.b_n_m_rad == pytest.approx(ref.trade_off.b_n_m_rad, rel=1e-6)


def test_a_synthetic_plates_springs_come_back():
    """Synthesize -> invert -> recover: a plate on kh 2e5 N/m, C 30 N m/rad, kv 5e5 N/m;
    its pair as data; the accepted kh_g span holds the truth and the best draw fits within
    the acceptance region."""
    truth = geophone_plate_instrument(2e5, 5e5, 30.0)
    m = instrument_modes(truth)
    f = m.frequencies_hz[list(m.horizontal_resonances().indices)]
    res = instrument_monte_carlo(truth, f, draws=1500, seed=3, sigma_hz=1.0,
                                 priors=Priors(kh_g=(1e4, 1e7), c_g=(1.0, 1e3)),
                                 progress=False)  # fmt: skip
    r = res.result
    acc = r.accepted
    assert acc.sum() >= 5 and res.n_unpaired == 0
    assert r.kh_g[acc].min() <= 2e5 <= r.kh_g[acc].max()
    assert r.chi2_min <= r.fit_limit
    assert json.dumps(res.to_dict(), allow_nan=False) and "instrument geophone-plate" in str(res)


def test_the_same_seed_gives_the_same_result():
    """Seed 5 twice: identical kept draws and chi2; seed 6: other draws."""
    inst = geophone_plate_instrument(2e5, 5e5, 30.0)
    a = instrument_monte_carlo(inst, (150.0, 150.0), draws=200, seed=5, progress=False)
    b = instrument_monte_carlo(inst, (150.0, 150.0), draws=200, seed=5, progress=False)
    c = instrument_monte_carlo(inst, (150.0, 150.0), draws=200, seed=6, progress=False)
    np.testing.assert_array_equal(a.result.chi2, b.result.chi2)
    assert a.result.best["kh_g"][0] != c.result.best["kh_g"][0]


def test_bad_descriptions_and_arguments_are_refused_by_name():
    """No point link to the ground; ground links with different k_v and no kv_g prior; a
    platform that is no body; bad data and draws: ConfigError naming each."""
    plate = geophone_plate_instrument(2e5, 5e5, 30.0)
    links = list(plate.links)
    links[0] = dataclasses.replace(links[0], k_v=7e5)
    uneven = dataclasses.replace(plate, links=tuple(links))
    eye = ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    bodies = (Body("platform", 1.0, (0, 0, 0), eye), Body("b", 1.0, (0, 0, 1), eye))
    floating = Instrument(bodies, (PointLink("l", "platform", "b", (0, 0, 0.5), 1.0, 1.0),), "x")
    for call, field in (
        (lambda: instrument_monte_carlo(uneven, (150, 150), draws=5), "kv_g prior"),
        (lambda: instrument_monte_carlo(plate, (150, 150), draws=5, platform="deck"), "platform"),
        (lambda: instrument_monte_carlo(plate, (150, -1), draws=5), "data_hz"),
        (lambda: instrument_monte_carlo(plate, (150, 150), draws=0), "draws"),
        (lambda: instrument_monte_carlo(floating, (150, 150), draws=5), "instrument"),
    ):
        with pytest.raises(ConfigError, match=field):
            call()
    ok = instrument_monte_carlo(uneven, (150, 150), draws=5, priors=Priors(kv_g=(1e5, 1e7)),
                                progress=False)  # fmt: skip
    assert ok.result.n_draws == 5


def test_invert_mc_takes_an_instrument(capsys):
    """`seislvl invert mc --instrument NAME` runs (JSON without NaN); the options it does
    not take end in one line with exit code 2."""
    argv = ["invert", "mc", "--instrument", "geophone-plate", "--fx", "150", "--fy", "150",
            "--draws", "100", "--quiet"]  # fmt: skip
    assert main([*argv, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["instrument"] == "geophone-plate" and doc["n_draws"] == 100
    for extra in (["--per-foot"], ["--directions", "0", "90"], ["--dask"]):
        assert main([*argv, *extra]) == 2
        err = capsys.readouterr().err
        assert extra[0] in err and len(err.strip().splitlines()) == 1


def test_default_priors_are_centred_on_the_description_and_edges_are_flagged():
    """By default each drawn spring's prior spans a hundred times below and above the
    description's own value (the plate's 5.75 N m/rad rocking is inside, where the LVL's
    1e2-1e6 N m/rad would leave it out); accepted draws at a prior's end are flagged."""
    from seislvl.ground.instrument_inversion import PRIOR_SPAN, instrument_priors

    truth = geophone_plate_instrument(4.7e5, 5.4e5, 5.75)
    p = instrument_priors(truth)
    assert p.kh_g == pytest.approx((4.7e5 / PRIOR_SPAN, 4.7e5 * PRIOR_SPAN))
    assert p.c_g[0] < 5.75 < p.c_g[1] and p.kv_g is None
    m = instrument_modes(truth)
    f = m.frequencies_hz[list(m.horizontal_resonances().indices)]
    narrow = Priors(kh_g=(1e5, 3e5), c_g=p.c_g)
    res = instrument_monte_carlo(truth, f, draws=300, priors=narrow, progress=False)
    assert any("high end" in flag for flag in res.flags)  # kh_g, or C_g making up for it
    assert res.to_dict()["prior_flags"] == list(res.flags) and "note:" in str(res)


def test_the_mcmc_of_an_instrument_says_whether_it_converged(capsys):
    """instrument_mcmc samples (log10 kh_g, log10 C_g) of the plate around its own springs;
    a short chain is reported as not converged (fewer than 50 autocorrelation times), in the
    text and in the JSON; the same seed gives the same samples; `invert mcmc --instrument`
    refuses --parameters E_nu by name."""
    from seislvl.ground.instrument_inversion import instrument_mcmc

    plate = geophone_plate_instrument(4.7e5, 5.4e5, 5.75)
    m = instrument_modes(plate)
    f = m.frequencies_hz[list(m.horizontal_resonances().indices)]
    a = instrument_mcmc(plate, f, n_walkers=8, n_steps=40, seed=2, progress=False)
    b = instrument_mcmc(plate, f, n_walkers=8, n_steps=40, seed=2, progress=False)
    np.testing.assert_array_equal(a.samples, b.samples)
    assert a.parameters == ("log10_kh_g", "log10_c_g") and not a.converged
    assert "not converged" in str(a) and a.to_dict()["converged"] is False
    assert np.all(np.isfinite(a.log_prob))
    argv = ["invert", "mcmc", "--instrument", "geophone-plate", "--fx", "154.6", "--fy",
            "154.6", "--parameters", "E_nu"]  # fmt: skip
    assert main(argv) == 2
    assert "--parameters" in capsys.readouterr().err


def test_the_lvls_mcmc_reports_its_convergence():
    """The LVL's own emcee posterior now carries its autocorrelation time and the verdict;
    a chain of 60 steps is not converged, and the summary says so."""
    from seislvl.ground import mcmc

    r = mcmc(get_preset("fig13").config, (45.4, 45.4), n_walkers=8, n_steps=60, burn=20,
             progress=False)  # fmt: skip
    assert r.n_steps == 60 and not r.converged and "not converged" in str(r)
    assert json.dumps(r.to_dict(), allow_nan=False)
