"""The ground under a described instrument (seislvl.frequency.instrument_joint,
`seislvl invert ground --instrument`): every draw is the general path's damped pair (on the
described LVL, damped_modes' for the same grounds); a synthetic plate's ground comes back
inside its 95 % intervals; the same seed gives the same result; what it cannot take is
refused by name."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from seislvl.cli import main
from seislvl.errors import ConfigError
from seislvl.frequency.damped_modes import damped_modes
from seislvl.frequency.instrument_ground import instrument_damped_modes
from seislvl.frequency.instrument_joint import instrument_joint_inversion
from seislvl.frequency.instrument_registry import get_shipped
from seislvl.frequency.joint_data import JointData
from seislvl.frequency.joint_fields import ground_values
from seislvl.ground.ground_priors import get_prior_preset
from seislvl.ground.site import with_ground_fields
from seislvl.model import get_preset
from seislvl.model.lvl_instrument import lvl_instrument

PRIORS = get_prior_preset("insight")


def test_each_draw_is_damped_modes_pair_on_the_described_lvl():
    """The draws are the priors' for the seed's first child; the first four draws' pair
    frequencies and Q are damped_modes' on the same grounds (1e-8)."""
    cfg = get_preset("fig13").config
    r = instrument_joint_inversion(lvl_instrument(cfg), JointData((27.0, 27.0), (1.0, 1.0)),
                                   PRIORS, draws=100, seed=4, progress=False)  # fmt: skip
    params = PRIORS.draw(np.random.default_rng(np.random.SeedSequence(4).spawn(2)[0]), 100)
    for k in range(4):
        ground = with_ground_fields(PRIORS.base, **ground_values(params, k))
        ref = damped_modes(cfg, ground, check=False).modes
        np.testing.assert_allclose(r.predicted_hz[k], [m.freq_hz for m in ref], rtol=1e-8)
        np.testing.assert_allclose(r.predicted_q[k], [m.q for m in ref], rtol=1e-6)


def test_a_synthetic_plates_ground_comes_back():
    """Synthesize -> invert -> recover: the plate on Vs 66 m/s, nu 0.3, 1400 kg/m^3 and
    xi 0.02; its damped pair and Q as data (sigma 2 Hz, 3 in Q); Vs, density and xi inside
    their 95 % intervals, the shear modulus constrained; the same seed gives the same."""
    plate = get_shipped("geophone-plate", get_preset("fig13").config)
    truth = {"vs_m_s": 66.0, "poisson": 0.3, "density_kg_m3": 1400.0, "xi": 0.02,
             "structure_q": math.inf}  # fmt: skip
    modes = instrument_damped_modes(plate, with_ground_fields(PRIORS.base, **truth)).modes
    data = JointData(tuple(m.freq_hz for m in modes), (2.0, 2.0), tuple(m.q for m in modes),
                     (3.0, 3.0))  # fmt: skip
    r = instrument_joint_inversion(plate, data, PRIORS, draws=1500, seed=0, progress=False)
    for name in ("vs_m_s", "density_kg_m3", "xi"):
        lo, hi = r.summary[name][0], r.summary[name][4]
        assert lo <= truth[name] <= hi, (name, r.summary[name])
    assert any(s.startswith("G_pa is constrained") for s in r.statements)
    assert json.dumps(r.to_dict(), allow_nan=False)
    again = instrument_joint_inversion(plate, data, PRIORS, draws=100, seed=0, progress=False)
    twice = instrument_joint_inversion(plate, data, PRIORS, draws=100, seed=0, progress=False)
    np.testing.assert_array_equal(again.chi2, twice.chi2)


def test_what_it_cannot_take_is_refused(capsys):
    """Directions, a draw count out of range; on the command line --sampler mcmc, --dask
    and more than 1e5 draws: one line naming them, exit 2."""
    plate = get_shipped("geophone-plate", get_preset("fig13").config)
    with pytest.raises(ConfigError, match="azimuth"):
        instrument_joint_inversion(plate, JointData((78.0, 78.0), (1.0, 1.0), None, None,
                                                    (0.0, 90.0), (5.0, 5.0)), PRIORS)  # fmt: skip
    with pytest.raises(ConfigError, match="draws"):
        instrument_joint_inversion(plate, JointData((78.0, 78.0), (1.0, 1.0)), PRIORS, draws=50)
    base = ["invert", "ground", "--instrument", "geophone-plate", "--fx", "78", "--fy", "78"]
    for extra in (["--sampler", "mcmc"], ["--dask"], ["--draws", "200000"]):
        assert main([*base, *extra]) == 2
        err = capsys.readouterr().err
        assert extra[0] in err and len(err.strip().splitlines()) == 1


def test_the_posterior_predictive_gain_of_an_instrument():
    """predictive_transfer(instrument=...) on the described LVL picks the same posterior
    samples as the LVL's and gives the same gain band (1e-8: the LVL's Eq. 14 against the
    assembler's direct solve on the same impedances)."""
    from seislvl.frequency.joint_predictive import predictive_transfer

    cfg = get_preset("fig13").config
    lvl = lvl_instrument(cfg)
    r = instrument_joint_inversion(lvl, JointData((27.0, 27.0), (5.0, 5.0)), PRIORS,
                                   draws=150, seed=1, progress=False)  # fmt: skip
    assert r.ess >= 50
    f = np.linspace(5.0, 60.0, 40)
    mine = predictive_transfer(None, r, f, instrument=lvl, samples=6)
    ref = predictive_transfer(cfg, r, f, samples=6)
    np.testing.assert_allclose(mine.gain, ref.gain, rtol=1e-8)


def test_feet_the_ground_cannot_go_under_are_refused_not_counted():
    """Per-foot priors (three feet that differ) under an instrument of four feet: the
    ConfigError of the feet's mapping is raised, not hidden as draws without a pair."""
    import dataclasses

    plate = get_shipped("geophone-plate", get_preset("fig13").config)
    four = dataclasses.replace(plate, links=(*plate.links, dataclasses.replace(
        plate.links[0], name="spike4", point_m=(0.0, 0.0, 0.0))))  # fmt: skip
    per_foot = dataclasses.replace(PRIORS, per_foot=("vs_m_s",))
    with pytest.raises(ConfigError, match="ground"):
        instrument_joint_inversion(four, JointData((78.0, 78.0), (2.0, 2.0)), per_foot,
                                   draws=100, progress=False)  # fmt: skip
