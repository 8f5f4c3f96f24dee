"""What a joint inversion says of its parameters (seislvl.frequency.joint_summary): weighted
quantiles, and the power-law combinations the data constrain best and least."""

import numpy as np

from seislvl.frequency.joint_summary import QUANTILES, combinations, weighted_quantiles


def test_weighted_quantiles_are_numpy_s_for_equal_and_integer_weights():
    """Equal weights: numpy's quantiles (interpolated) within a sample spacing; integer
    weights: the same as repeating each sample that many times."""
    rng = np.random.default_rng(0)
    x = rng.normal(size=20001)
    q = weighted_quantiles(x)
    np.testing.assert_allclose(q, np.quantile(x, QUANTILES), atol=2e-3)
    w = rng.integers(1, 4, 300).astype(float)
    y = rng.normal(size=300)
    repeated = weighted_quantiles(np.repeat(y, w.astype(int)))
    np.testing.assert_allclose(weighted_quantiles(y, w), repeated, atol=0.05)


def test_the_constrained_combination_is_found_in_physical_units():
    """Priors: log Vs and log rho independent with unit spread; posterior: Vs rho^0.5 (the
    square root of G) fixed to 1 %, the other direction as the prior.  The best combination
    is Vs^1 rho^0.5 to +-1 %, the least one lies along the trade-off (within a factor of
    about e), and the statements say so."""
    rng = np.random.default_rng(1)
    n = 200_000
    prior = {"vs_m_s": np.exp(rng.normal(4, 1, n)), "density_kg_m3": np.exp(rng.normal(7, 1, n))}
    b = rng.normal(0, 1, n)  # ln rho, as the prior
    a = rng.normal(0, 0.01, n) - 0.5 * b  # ln Vs: ln(Vs rho^0.5) = a + 0.5 b to 1 %
    samples = {"vs_m_s": np.exp(4 + a), "density_kg_m3": np.exp(7 + b)}
    best, least = combinations(samples, None, prior, ("vs_m_s", "density_kg_m3"))
    assert best.startswith("the combination the data constrain best: vs_m_s^1 density_kg_m3^0.5")
    assert "to +-1 % (68 %" in best
    assert least.startswith("the combination the data constrain least: vs_m_s^-0.5 density_kg_m3^1")
    assert "a factor 3" in least
