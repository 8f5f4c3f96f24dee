"""The batched damped pair (seislvl.frequency.joint_forward) against damped_modes, one ground
at a time: frequencies, Q and directions, on feet alike and feet that differ."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import seislvl.frequency.joint_forward as jf
from seislvl import preset_config
from seislvl.errors import ConfigError
from seislvl.frequency.damped_modes import damped_modes
from seislvl.frequency.physical import spring_config
from seislvl.ground.ground_priors import PRIOR_PRESETS
from seislvl.ground.site import PhysicalGround, with_ground_fields
from seislvl.model import eigenmodes

LVL = preset_config("mars-nominal")
NAMES = ("vs_m_s", "poisson", "density_kg_m3", "xi", "structure_q")


@pytest.mark.parametrize("preset", sorted(PRIOR_PRESETS))
def test_the_batched_pair_is_damped_modes_on_prior_draws(preset):
    """Twelve draws of each prior preset (material damping and the legs' Q included): the
    frequencies within 1e-6 and the Q within 1e-5 of damped_modes (the table's reading,
    module docstring), and the undamped start the spring model's pair."""
    priors = PRIOR_PRESETS[preset]
    draws = priors.draw(np.random.default_rng(5), 12)
    forward = jf.pair_forward(LVL, priors.base)
    pred = jf.predict_pair(forward, **{k: draws[k] for k in NAMES})
    assert pred.converged.all()
    check = jf.check_against_damped_modes(forward, draws, np.arange(12))
    assert check["max_rel_freq"] < 1e-6 and check["max_rel_q"] < 1e-5
    k = 3
    ground = with_ground_fields(priors.base, **{p: float(draws[p][k]) for p in NAMES})
    static = eigenmodes(spring_config(LVL, ground)).horizontal_frequencies_hz
    np.testing.assert_allclose(np.sort(pred.undamped_hz[k]), np.sort(static), rtol=1e-6)


def test_feet_alike_give_a_degenerate_pair_and_feet_that_differ_its_directions():
    """Three-fold symmetry: with the feet alike the two resonances coincide (frequency to
    1e-6, Q to 1e-4: the nominal LVL itself splits them by 3e-7 and 3e-5, as damped_modes
    finds too).  With foot 1 sunk 1 cm the pair splits; the batched directions are those of
    damped_modes (to 1e-3 deg) and the two are perpendicular for this light damping."""
    base = PhysicalGround()
    draws = {"vs_m_s": np.array([63.0, 90.0]), "poisson": np.array([0.3, 0.25]),
             "density_kg_m3": np.array([1400.0, 1600.0]), "xi": np.array([0.02, 0.0]),
             "structure_q": np.array([100.0, math.inf])}  # fmt: skip
    pred = jf.predict_pair(jf.pair_forward(LVL, base), **draws)
    np.testing.assert_allclose(pred.freq_hz[:, 1], pred.freq_hz[:, 0], rtol=1e-6)
    np.testing.assert_allclose(pred.q[:, 1], pred.q[:, 0], rtol=1e-4)  # the LVL's own 3e-5
    tilted = dataclasses.replace(base, embedment_m=(0.01, 0.0, 0.0))
    forward = jf.pair_forward(LVL, tilted)
    pred = jf.predict_pair(forward, **draws)
    assert (np.diff(pred.freq_hz, axis=1) > 0.01 * pred.freq_hz[:, :1]).all()
    for k in range(2):
        ground = with_ground_fields(tilted, **{p: float(draws[p][k]) for p in NAMES})
        modes = damped_modes(LVL, ground, check=False).modes[:2]
        np.testing.assert_allclose(pred.freq_hz[k], [m.freq_hz for m in modes], rtol=1e-6)
        np.testing.assert_allclose(pred.q[k], [m.q for m in modes], rtol=1e-5)
        for got, m in zip(pred.azimuth_deg[k], modes, strict=True):
            assert abs((got - m.azimuth_deg + 90) % 180 - 90) < 1e-3
        assert abs((pred.azimuth_deg[k, 1] - pred.azimuth_deg[k, 0]) % 180 - 90) < 1.0


def test_chunks_give_the_same_answer(monkeypatch):
    """Solved in chunks of 7 or all at once: the same numbers (each ground is solved on its
    own)."""
    priors = PRIOR_PRESETS["insight"]
    draws = priors.draw(np.random.default_rng(1), 30)
    forward = jf.pair_forward(LVL, priors.base)
    whole = jf.predict_pair(forward, **{k: draws[k] for k in NAMES})
    monkeypatch.setattr(jf, "CHUNK", 7)
    parts = jf.predict_pair(forward, **{k: draws[k] for k in NAMES})
    np.testing.assert_allclose(parts.freq_hz, whole.freq_hz, rtol=1e-12)
    np.testing.assert_allclose(parts.q, whole.q, rtol=1e-9)


def test_a_layer_is_refused_by_name():
    """Cut-offs that move with nu cannot be tabulated: refused naming layer_depth_m."""
    with pytest.raises(ConfigError, match="layer_depth_m"):
        jf.pair_forward(LVL, with_ground_fields(PhysicalGround(), layer_depth_m=1.0))


def test_a_poisson_ratio_outside_the_tables_is_refused_by_name():
    """nu below 0 or above 0.49 (a ground the half-space allows but the tables do not hold):
    refused naming poisson, not read at the table's edge."""
    forward = jf.pair_forward(LVL, PhysicalGround())
    for nu in (-0.1, 0.495):
        with pytest.raises(ConfigError, match="poisson"):
            jf.predict_pair(forward, vs_m_s=[63.0], poisson=[nu], density_kg_m3=[1400.0],
                            xi=[0.0], structure_q=[math.inf])  # fmt: skip
