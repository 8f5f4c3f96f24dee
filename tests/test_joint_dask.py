"""The joint Monte Carlo in chunks, in this process or on Dask: the same seed gives the same
draws, weights and summaries either way, and the chunks' sampling of a capped stage keeps
the weights honest."""

import numpy as np

from seislvl import preset_config
from seislvl.frequency.joint import CHUNK_DRAWS, JointData, joint_inversion
from seislvl.ground.ground_priors import PRIOR_PRESETS

LVL = preset_config("mars-nominal")
DATA = JointData((31.6, 31.7), (0.2, 0.2), (20.0, 20.0), (4.0, 4.0))


def test_dask_gives_the_local_result():
    """Three chunks (2.5 chunk lengths of draws) on two local Dask workers: the same draws
    solved, bit for bit, and the same candidates; their chi2, weights and summaries within
    1e-10 (the damped pair's linear algebra may sum in another order in a worker process
    with one thread: 2e-13 of the chi2 was measured)."""
    draws = int(2.5 * CHUNK_DRAWS)
    here = joint_inversion(LVL, DATA, PRIOR_PRESETS["insight"], draws=draws, seed=5,
                           max_exact=3000)  # fmt: skip
    there = joint_inversion(LVL, DATA, PRIOR_PRESETS["insight"], draws=draws, seed=5,
                            max_exact=3000, dask="local:2")  # fmt: skip
    for name in here.samples:
        np.testing.assert_array_equal(here.samples[name], there.samples[name])
    np.testing.assert_allclose(here.chi2, there.chi2, rtol=1e-10)
    # a weight exp(-chi2 / 2) far down the tail moves by chi2 / 2 times the chi2's rounding
    np.testing.assert_allclose(here.weights, there.weights, rtol=1e-10, atol=1e-15)
    assert here.n_candidates == there.n_candidates and here.summary.keys() == there.summary.keys()
    for name, q in here.summary.items():
        np.testing.assert_allclose(q, there.summary[name], rtol=1e-10)


def test_a_capped_stage_weighs_each_solved_draw_for_its_share():
    """With the exact stage capped at a tenth of the draws that could weigh, each solved draw
    stands for ten: the medians move by less than a quarter of the 68 % width, and the
    capped run says how many were solved."""
    full = joint_inversion(LVL, DATA, PRIOR_PRESETS["insight"], draws=60_000, seed=2)
    capped = joint_inversion(LVL, DATA, PRIOR_PRESETS["insight"], draws=60_000, seed=2,
                             max_exact=full.n_candidates // 10)  # fmt: skip
    assert capped.chi2.size <= full.n_candidates // 10 + 1
    assert any("at random, were solved" in f for f in capped.flags)
    for name in ("vs_m_s", "xi"):
        a, b = full.summary[name], capped.summary[name]
        assert abs(a[2] - b[2]) < 0.25 * (a[3] - a[1])
