"""The Monte Carlo uncertainty of an inversion run from its two halves (Sect. 5.1.2, Eq. 19).

A Monte Carlo inversion (:func:`seislvl.ground.monte_carlo`) of a finite number of draws gives
a minimum chi2 and a trade-off curve ``A/kh_g + B/C_g = 1`` that would move in a run with
another seed.  :func:`split_half` estimates by how much from the run itself: the statistics
are recomputed on two random halves of the kept draws, and half their difference is the
uncertainty.
"""

from __future__ import annotations

import numpy as np

from seislvl.ground.inversion import fit_trade_off
from seislvl.ground.monte_carlo import MonteCarloResult

__all__ = ["MIN_HALF_ACCEPTED", "split_half"]

#: Accepted draws a half needs for its trade-off fit (:func:`seislvl.ground.fit_trade_off`).
MIN_HALF_ACCEPTED = 3


def split_half(result: MonteCarloResult) -> dict[str, float | None]:
    """Monte Carlo uncertainty of chi2_min and of the trade-off curve's A and B.

    Parameters
    ----------
    result
        A Monte Carlo run with shared ground parameters (``kh_g`` of shape (n,)).

    Returns
    -------
    dict
        ``"chi2_min"``, ``"A_n_m"`` [N/m] and ``"B_n_m_rad"`` [N m/rad]: half the absolute
        difference between the values of the two halves (the even and the odd kept draws,
        each a random half of the run since the draws are independent).  None where the run
        has fewer than ``2 * MIN_HALF_ACCEPTED`` kept draws or is per foot, and A, B None
        where a half has fewer than :data:`MIN_HALF_ACCEPTED` accepted draws.

    Notes
    -----
    Each half is treated as the full run is: its own minimum ``chi2_min``, acceptance
    ``chi2 <= chi2_min + delta_chi2`` and likelihood weights ``exp(-(chi2 - chi2_min)/2)``
    in the weighted least-squares fit of Eq. 19.  For a statistic whose spread falls as one
    over the square root of the sample size, two halves ``x1, x2`` differ by
    ``N(0, 2 sigma_half^2)`` and ``E|x1 - x2| / 2 = sqrt(2/pi) sigma_full``: the estimate is
    the full run's standard deviation to within that factor.  For the minimum of the draws
    (exponentially distributed near the minimum) it is the full run's standard deviation.
    """
    out: dict[str, float | None] = {"chi2_min": None, "A_n_m": None, "B_n_m_rad": None}
    if result.chi2.size < 2 * MIN_HALF_ACCEPTED or result.kh_g.ndim != 1:
        return out
    halves = []
    for k in (0, 1):
        c2 = result.chi2[k::2]
        lo = float(c2.min())
        acc = c2 <= lo + result.delta_chi2
        t = None
        if acc.sum() >= MIN_HALF_ACCEPTED:
            t = fit_trade_off(
                result.kh_g[k::2][acc], result.c_g[k::2][acc], np.exp(-0.5 * (c2[acc] - lo))
            )
        halves.append((lo, t))
    out["chi2_min"] = abs(halves[0][0] - halves[1][0]) / 2
    t1, t2 = halves[0][1], halves[1][1]
    if t1 is not None and t2 is not None:
        out["A_n_m"] = abs(t1.a_n_m - t2.a_n_m) / 2
        out["B_n_m_rad"] = abs(t1.b_n_m_rad - t2.b_n_m_rad) / 2
    return out
