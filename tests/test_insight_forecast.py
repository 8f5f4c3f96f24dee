"""Report section "InSight forecast": the resonances and Q the InSight priors predict, at the
100 sps of SEIS's streams, from the batched damped pair, checked against damped_modes."""

import numpy as np
import pytest

from seislvl.frequency.damped_modes import damped_modes
from seislvl.ground.ground_priors import PRIOR_PRESETS
from seislvl.ground.site import with_ground_fields
from seislvl.model import preset_config
from seislvl.report import Context, Settings
from seislvl.report.sections.insight_forecast import (
    FORECAST_SEED,
    QUICK_DRAWS,
    SAMPLING_HZ,
    insight_forecast_section,
)


@pytest.fixture(scope="module")
def section():
    return insight_forecast_section(Context(Settings.for_mode(True)))


def test_the_forecast_is_the_prior_pushed_through_damped_modes(section):
    """The quantiles are ordered; the batched pair agrees with damped_modes on its sample
    (1e-6); and the same seed's first draws, solved one by one with damped_modes, fall inside
    the forecast's 95 % range as often as 95 % allows (at least 24 of the first 30)."""
    r = section.results["forecast"]
    assert r["draws"] == QUICK_DRAWS and r["converged"] == QUICK_DRAWS
    for name in ("lower", "upper"):
        for key in ("freq_hz", "q"):
            assert np.all(np.diff(r["resonances"][name][key]) > 0)
    assert r["check"]["max_rel_freq"] < 1e-6 and r["check"]["max_rel_q"] < 1e-5
    priors = PRIOR_PRESETS["insight"]
    draws = priors.draw(np.random.default_rng(FORECAST_SEED), 30)
    lo, hi = r["resonances"]["lower"]["freq_hz"][0], r["resonances"]["lower"]["freq_hz"][4]
    config = preset_config("mars-nominal")
    inside = 0
    for k in range(30):
        ground = with_ground_fields(
            priors.base,
            **{
                p: float(draws[p][k])
                for p in ("vs_m_s", "poisson", "density_kg_m3", "xi", "structure_q")
            },
        )
        f = damped_modes(config, ground, check=False).modes[0].freq_hz
        inside += lo <= f <= hi
    assert inside >= 24


def test_the_nyquist_share_and_the_degenerate_pair(section):
    """The share below the Nyquist frequency of 100 sps is that of the upper resonance's
    quantiles (here every draw: the 97.5 % point lies below it); with the feet alike the
    pair is split by less than 1e-5 of its frequency (the LVL's own asymmetry)."""
    r = section.results["forecast"]
    assert r["sampling_hz"] == SAMPLING_HZ
    top = r["resonances"]["upper"]["freq_hz"][4]
    assert (top < SAMPLING_HZ / 2) == (r["share_below_nyquist"] > 0.975)
    assert r["largest_split"] < 1e-5
    assert section.figures and section.figures[0].name == "insight_forecast"


def test_the_q_spread_is_the_ground_damping_s(section):
    """The rank correlations the text states: log Q falls with the ground's material damping
    xi (more loss, lower Q), the strongest of the drawn parameters over the InSight priors."""
    rho = section.results["forecast"]["q_rank_correlation"]
    assert set(rho) == set(PRIOR_PRESETS["insight"].free)
    assert rho["xi"] < -0.5 and all(abs(v) < abs(rho["xi"]) for k, v in rho.items() if k != "xi")
