"""The joint inversion by MCMC (seislvl.frequency.joint_mcmc): it agrees with the Monte Carlo
of seislvl.frequency.joint on a case both can do, refuses to report from a chain that has not
converged, repeats with its seed, and its priors' densities are those the draws follow."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from seislvl import preset_config
from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.frequency.damped_modes import damped_modes
from seislvl.frequency.joint import JointData, joint_inversion
from seislvl.frequency.joint_mcmc import joint_mcmc
from seislvl.ground.ground_priors import PRIOR_PRESETS, GroundPriors, ParameterPrior
from seislvl.ground.site import PhysicalGround, with_ground_fields

LVL = preset_config("mars-nominal")
TRUTH = {"vs_m_s": 70.0, "poisson": 0.3, "density_kg_m3": 1400.0, "xi": 0.02}


@pytest.fixture(scope="module")
def one_parameter():
    """Vs free (uniform 40-120 m/s), the rest fixed at the truth; data: the truth's damped
    pair (damped_modes), sigma 0.5 Hz and Q +-10 %."""
    modes = damped_modes(LVL, with_ground_fields(PhysicalGround(), **TRUTH), check=False)
    f = tuple(m.freq_hz for m in modes.modes)
    q = tuple(m.q for m in modes.modes)
    data = JointData(f, (0.5, 0.5), q, tuple(0.1 * x for x in q))
    fixed = {k: ParameterPrior("fixed", v, v) for k, v in TRUTH.items() if k != "vs_m_s"}
    priors = GroundPriors({"vs_m_s": ParameterPrior("uniform", 40.0, 120.0), **fixed})
    return data, priors


def test_mcmc_and_monte_carlo_agree(one_parameter):
    """The same posterior two ways: the chain's median of Vs within a tenth of the 68 %
    width of the Monte Carlo's, and the 68 % widths within 15 %; both cover the truth."""
    data, priors = one_parameter
    mc = joint_inversion(LVL, data, priors, draws=40_000, seed=1)
    chain = joint_mcmc(LVL, data, priors, walkers=16, steps=4000, seed=1, progress=False)
    assert chain.converged and mc.ess > 1000
    a, b = mc.summary["vs_m_s"], chain.summary["vs_m_s"]
    width = a[3] - a[1]
    assert abs(a[2] - b[2]) < 0.1 * width
    assert abs((b[3] - b[1]) / width - 1) < 0.15
    for q in (a, b):
        assert q[0] < TRUTH["vs_m_s"] < q[4]
    assert chain.check["max_rel_freq"] < 1e-6
    assert chain.ess["vs_m_s"] > 500 and chain.tau["vs_m_s"] * 50 < chain.steps
    pred = chain.predictive()
    for k in range(2):  # the posterior-predictive frequencies bracket the data
        assert pred["freq_hz"][k][0] < data.freq_hz[k] < pred["freq_hz"][k][4]


def test_a_chain_too_short_reports_no_interval_and_repeats_with_its_seed():
    """500 steps on the InSight priors (five parameters, tau of hundreds of steps): not
    converged, no interval, the flag saying how many steps the test needs; the same seed
    gives the same chain."""
    data = JointData((31.6, 31.7), (0.2, 0.2), (20.0, 20.0), (4.0, 4.0))
    runs = [joint_mcmc(LVL, data, PRIOR_PRESETS["insight"], walkers=12, steps=500, seed=3,
                       progress=False) for _ in range(2)]  # fmt: skip
    r = runs[0]
    assert not r.converged and all(v is None for v in r.summary.values())
    assert any("not converged in 500 steps" in f for f in r.flags)
    assert "not reported" in r.format_text()
    np.testing.assert_array_equal(runs[0].samples["vs_m_s"], runs[1].samples["vs_m_s"])
    json.dumps(r.to_dict(), allow_nan=False)


def test_bad_chains_are_refused_by_name():
    """Too few walkers, too few steps, a layered base: ConfigError naming the field."""
    data = JointData((31.6, 31.7), (0.2, 0.2))
    priors = PRIOR_PRESETS["insight"]
    for kwargs, field in (({"walkers": 6}, "walkers"), ({"steps": 100}, "steps")):
        with pytest.raises(ConfigError, match=field):
            joint_mcmc(LVL, data, priors, progress=False, **kwargs)
    import dataclasses

    layered = dataclasses.replace(priors, base=with_ground_fields(priors.base, layer_depth_m=2.0))
    with pytest.raises(ConfigError, match="layer_depth_m"):
        joint_mcmc(LVL, data, layered, progress=False)


@pytest.mark.parametrize(
    "prior",
    [ParameterPrior("uniform", 2.0, 5.0), ParameterPrior("log-uniform", 10.0, 1e4),
     ParameterPrior("normal", 2.0, 9.0, mean=5.0, sigma=1.5),
     ParameterPrior("split-normal", 20.0, 300.0, mean=63.0, sigma=7.0, sigma_high=11.0)],
)  # fmt: skip
def test_the_log_density_is_the_density_of_the_draws(prior):
    """A histogram of 400000 draws against exp(log_density), normalised over the range:
    within 4 % in every bin holding 1 % of the draws (binomial spread 0.5 %)."""
    x = prior.draw(np.random.default_rng(0), 400_000)
    edges = np.quantile(x, np.linspace(0, 1, 41))
    counts, _ = np.histogram(x, edges)
    grid = np.linspace(prior.low, prior.high, 200_001)
    pdf = np.exp(prior.log_density(grid))
    cdf = np.concatenate([[0], np.cumsum((pdf[1:] + pdf[:-1]) / 2 * np.diff(grid))])
    expected = np.diff(np.interp(edges, grid, cdf / cdf[-1])) * x.size
    np.testing.assert_allclose(counts, expected, rtol=0.04)


@settings(max_examples=40, deadline=None)
@given(low=st.floats(-1e3, 1e3), span=st.floats(1e-3, 1e3), x=st.floats(-3e3, 3e3))
def test_outside_its_range_a_prior_has_no_density(low, span, x):
    """Every kind: -inf outside low-high, finite inside."""
    for prior in (ParameterPrior("uniform", low, low + span),
                  ParameterPrior("normal", low, low + span, mean=low, sigma=span)):  # fmt: skip
        value = float(prior.log_density(np.array([x]))[0])
        inside = low <= x <= low + span
        assert math.isfinite(value) == inside


def test_the_command_line_runs_the_chain_and_draws_the_corner(tmp_path, capsys):
    """seislvl invert ground --sampler mcmc: the chain's text, JSON without NaN, the posterior
    and corner figures; --draws with mcmc refused by name (exit 2, one line)."""
    png = tmp_path / "post.png"
    code = main(["invert", "ground", "--ground-prior", "insight", "--fx", "31.6", "--fy", "31.7",
                 "--sampler", "mcmc", "--steps", "500", "--walkers", "12", "--json",
                 "--plot", str(png)])  # fmt: skip
    out = capsys.readouterr().out
    assert code == 0
    doc = json.loads(out[: out.rindex("}") + 1])
    assert doc["method"] == "mcmc" and doc["converged"] is False
    assert png.exists() and (tmp_path / "post_corner.png").exists()
    code = main(["invert", "ground", "--fx", "31.6", "--fy", "31.7", "--sampler", "mcmc",
                 "--draws", "1000"])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and "--draws" in err and len(err.strip().splitlines()) == 1


def test_the_sampler_options_of_the_other_sampler_are_refused(capsys):
    """--walkers or --steps with the Monte Carlo, --draws with the chain: refused by name
    (exit 2, one line), never silently ignored."""
    base = ["invert", "ground", "--fx", "31.6", "--fy", "31.7"]
    for extra, name in ((["--walkers", "16"], "--walkers"), (["--steps", "600"], "--steps"),
                        (["--sampler", "mcmc", "--max-exact", "100"], "--max-exact")):  # fmt: skip
        code = main([*base, *extra])
        err = capsys.readouterr().err
        assert code == 2 and name in err and len(err.strip().splitlines()) == 1


def test_a_chain_on_an_uncertified_forward_model_says_so(monkeypatch):
    """Where the batched pair differs from damped_modes on the chain's check beyond
    CHECK_TOL, the chain's flags say it is not certified."""
    import seislvl.frequency.joint_mcmc as jm

    monkeypatch.setattr(
        jm,
        "check_against_damped_modes",
        lambda *a, **k: {"n": 4, "max_rel_freq": 1e-3, "max_rel_q": 1e-2},
    )
    data = JointData((31.6, 31.7), (0.2, 0.2))
    r = joint_mcmc(LVL, data, PRIOR_PRESETS["insight"], walkers=12, steps=500, progress=False)
    assert any("not certified" in f for f in r.flags)
