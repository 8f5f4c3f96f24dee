"""Bayesian sampling of the ground parameters with emcee (Sect. 5.1.2)."""

import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.ground import horizontal_frequencies, mcmc
from seislvl.model import Result


def test_mcmc_kh_c_and_E_nu(fig13):
    """emcee samples the same posterior; in (E, nu) the frequencies pin E (Eq. 17 fixes
    kh_g/C_g through nu) while nu stays spread over its 0.1-0.4 prior."""
    m = mcmc(fig13, (45.4, 45.4), n_steps=800, burn=300, seed=0, progress=False)
    assert 0.1 < m.acceptance_fraction < 0.9
    f = horizontal_frequencies(
        fig13, kh_g=m.derived["kh_g"][:200], c_g=m.derived["c_g"][:200], kv_g=1e7
    )
    assert np.median(np.abs(f - 45.4)) < 0.6
    e = mcmc(fig13, (45.4, 45.4), parameters="E_nu", n_steps=800, burn=300, seed=0, progress=False)
    q = e.quantiles()
    assert q["E_pa"][2] / q["E_pa"][0] < 1.5  # E within +-20 %
    assert q["nu"][2] - q["nu"][0] > 0.15  # nu unconstrained
    with pytest.raises(ConfigError):
        mcmc(fig13, (45.4, 45.4), parameters="E")


def test_mcmc_bad_input(fig13):
    for kw in ({"sigma_hz": 0.0}, {"nu_range": (0.3, 0.6)}):
        with pytest.raises(ConfigError):
            mcmc(fig13, (45.4, 45.4), parameters="E_nu", progress=False, **kw)
    with pytest.raises(ConfigError, match="data_hz"):
        mcmc(fig13, (45.4, -1.0), progress=False)


def test_result_protocol(fig13):
    m = mcmc(fig13, (45.4, 45.4), n_walkers=8, n_steps=60, burn=20, seed=0, progress=False)
    assert isinstance(m, Result)
    d = m.to_dict()
    assert json.loads(json.dumps(d)) == d
    assert d["method"] == "mcmc" and d["parameters"] == ["log10_kh_g", "log10_c_g"]
    assert set(d["quantiles_5_50_95"]) == {"log10_kh_g", "log10_c_g", "kh_g", "c_g"}
    text = str(m)
    assert text.startswith(f"emcee, {m.samples.shape[0]} samples") and "log10_c_g" in text
    ax = m.plot().ax
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("log10_kh_g", "log10_c_g")
    plt.close(ax.figure)


@pytest.mark.parametrize("parameters", ["kh_c", "E_nu"])
def test_mcmc_chains_follow_the_seed(fig13, parameters):
    """The seed fixes the whole chain (Sect. 5.1.2 sampling; README: "the same seed gives the
    same draws"): the walkers' start and emcee's stretch moves both come from it, so the same
    seed gives identical samples and log-probabilities, and another seed other ones."""
    kw = {"parameters": parameters, "n_walkers": 8, "n_steps": 30, "burn": 10, "progress": False}
    a = mcmc(fig13, (45.4, 45.4), seed=7, **kw)
    b = mcmc(fig13, (45.4, 45.4), seed=7, **kw)
    c = mcmc(fig13, (45.4, 45.4), seed=8, **kw)
    assert np.array_equal(a.samples, b.samples) and np.array_equal(a.log_prob, b.log_prob)
    assert a.acceptance_fraction == b.acceptance_fraction
    for k in a.derived:
        assert np.array_equal(a.derived[k], b.derived[k])
    assert a.samples.shape == c.samples.shape
    assert not np.any(np.all(a.samples == c.samples, axis=1))  # no sample shared


def test_unequal_vertical_ground_is_refused_not_replaced(fig13):
    """The sampler draws one ground for the three feet: a kv_g that differs between the feet
    is refused by name instead of being replaced by foot 1's."""
    import dataclasses

    uneven = dataclasses.replace(fig13, kv_g=(1e6, 2e6, 1e6))
    with pytest.raises(ConfigError, match=r"kv_g.*same under the three feet"):
        mcmc(uneven, (45.4, 45.4), n_steps=20, burn=5, seed=0, progress=False)
