"""Synthesize -> invert -> recover, many times: the joint inversion's intervals cover the truth
as often as they say (a coverage test), and its misfit treats an unlabeled pair of
resonances as unlabeled."""

from __future__ import annotations

import numpy as np
from scipy.stats import binom

from seislvl import preset_config
from seislvl.frequency.damped_modes import damped_modes
from seislvl.frequency.joint import JointData, joint_inversion
from seislvl.frequency.joint_data import joint_chi2
from seislvl.ground.ground_priors import GroundPriors, ParameterPrior
from seislvl.ground.site import PhysicalGround, with_ground_fields

LVL = preset_config("mars-nominal")
TRIALS = 200
FIXED = {"poisson": 0.3, "density_kg_m3": 1400.0, "xi": 0.02}
PRIORS = GroundPriors({"vs_m_s": ParameterPrior("uniform", 40.0, 120.0),
                       **{k: ParameterPrior("fixed", v, v) for k, v in FIXED.items()}})  # fmt: skip


def test_the_intervals_cover_the_truth_as_often_as_they_say():
    """200 grounds drawn from the prior (Vs uniform 40-120 m/s); each one's damped pair from
    damped_modes (not the inversion's batched forward model), noise of 0.5 Hz on both
    frequencies and 10 % on both Q; inverted with 6000 draws.  The 95 % and 68 % intervals
    must hold the truth within the binomial's 0.1-99.9 % points of such counts (179-198 and
    115-156 of 200), every trial reporting intervals (measured: 193 and 128)."""
    rng = np.random.default_rng(2024)
    vs = PRIORS.priors["vs_m_s"].draw(rng, TRIALS)
    inside95 = inside68 = 0
    for trial, v in enumerate(vs):
        modes = damped_modes(LVL, with_ground_fields(PhysicalGround(), vs_m_s=float(v),
                                                     **FIXED), check=False).modes  # fmt: skip
        f = np.array([m.freq_hz for m in modes]) + 0.5 * rng.standard_normal(2)
        q_true = np.array([m.q for m in modes])
        q = q_true * (1 + 0.1 * rng.standard_normal(2))
        data = JointData(tuple(f), (0.5, 0.5), tuple(q), tuple(0.1 * q_true))
        r = joint_inversion(LVL, data, PRIORS, draws=6000, seed=trial, check=False)
        s = r.summary["vs_m_s"]
        assert s is not None, f"trial {trial}: ESS {r.ess:.0f}"
        inside95 += s[0] <= v <= s[4]
        inside68 += s[1] <= v <= s[3]
    lo95, hi95 = binom.ppf([0.001, 0.999], TRIALS, 0.95)
    lo68, hi68 = binom.ppf([0.001, 0.999], TRIALS, 0.68)
    assert lo95 <= inside95 <= hi95, inside95
    assert lo68 <= inside68 <= hi68, inside68


def test_an_unlabeled_pair_is_fitted_in_either_order():
    """Two data on a pair split by many sigma: the sorted chi2 of Eq. 18 plus 2 ln 2.  On a
    degenerate pair the misfit does not depend on which datum is called which; one datum is
    fitted by either mode."""
    f = np.array([[30.0, 40.0], [35.0, 35.0]])
    q = np.array([[20.0, 30.0], [25.0, 25.0]])
    data = JointData((30.3, 39.6), (0.3, 0.3), (22.0, 28.0), (2.0, 2.0))
    sorted_chi2 = (0.3 / 0.3) ** 2 + (0.4 / 0.3) ** 2 + 1.0 + 1.0
    got = joint_chi2(f, q, data)
    np.testing.assert_allclose(got[0], sorted_chi2 + 2 * np.log(2), rtol=1e-12)
    swapped = JointData((35.2, 34.9), (0.3, 0.5), (24.0, 27.0), (2.0, 3.0))
    again = JointData((34.9, 35.2), (0.5, 0.3), (27.0, 24.0), (3.0, 2.0))
    np.testing.assert_allclose(joint_chi2(f, q, swapped)[1], joint_chi2(f, q, again)[1])
    one = JointData((39.6,), (0.3,))
    np.testing.assert_allclose(joint_chi2(f, None, one)[0], (0.4 / 0.3) ** 2 + 2 * np.log(2),
                               rtol=1e-9)  # fmt: skip
