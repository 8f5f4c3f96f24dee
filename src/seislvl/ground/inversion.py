"""Ground inversion: horizontal resonance frequencies -> kh_g and C_g (Sect. 5.1.2).

* :func:`seislvl.ground.monte_carlo.monte_carlo`: the paper's method: N log-uniform random
  draws of the ground parameters, ``chi2 = sum (f_model - f_data)^2 / sigma^2`` over both
  horizontal frequencies (Eq. 18, sigma = 0.3 Hz), the best fits, the accepted set
  (``chi2 <= chi2_min + delta``) with likelihood weights ``exp(-chi2/2)``, and the trade-off
  curve ``A/kh_g + B/C_g = 1`` (Eq. 19) fitted to the accepted solutions.  Draws are processed
  in chunks (bounded memory), each chunk with its own child of one ``SeedSequence``, so a seed
  gives the same result in-process and on Dask (``dask="local"`` or a scheduler address).
* :func:`seislvl.ground.mcmc.mcmc`: Bayesian sampling of the same posterior with emcee, in
  (log10 kh_g, log10 C_g) or directly in (log10 E, nu) for a foot radius through Eq. 17.

The measured pair is sorted and compared with the model's lower and upper horizontal mode
(the paper's f_x, f_y need not be the lower/upper ones; sorting makes the comparison
independent of which axis a mode is closer to).

Why a trade-off: each leg acts as three compliances in series,
``1/k = 1/kh_p + 1/kh_g + L^2/C_g`` (:mod:`seislvl.model.modes` tests), so one frequency fixes
``1/kh_g + L^2/C_g``: a curve ``A/kh_g + B/C_g = 1`` with ``B ~ A L^2``.  Two nearly equal
frequencies of a symmetric tripod carry the same information twice; they cannot separate
kh_g from C_g.

This module holds what both methods share: the priors, the misfit of Eq. 18 and the
trade-off curve of Eq. 19.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.stats
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.defaults import PRIOR_C_G, PRIOR_KH_G
from seislvl.errors import ConfigError

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "DELTA_CHI2_95",
    "SPAN_SHORTFALL",
    "CurveCheck",
    "Priors",
    "TradeOff",
    "chi2",
    "direction_chi2",
    "fit_trade_off",
]

#: 95 % region of a chi2 with two degrees of freedom (``scipy.stats.chi2.ppf(0.95, 2)``,
#: 5.99): the joint confidence region of the two parameters (kh_g, C_g).
DELTA_CHI2_95 = float(scipy.stats.chi2.ppf(0.95, 2))


@dataclass(frozen=True)
class Priors:
    """Log-uniform prior ranges (min, max) [N/m, N m/rad]; ``kv_g=None`` keeps the
    configuration's value."""

    kh_g: tuple[float, float] = PRIOR_KH_G
    c_g: tuple[float, float] = PRIOR_C_G
    kv_g: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        for name in ("kh_g", "c_g", "kv_g"):
            rng = getattr(self, name)
            if rng is None:
                continue
            lo, hi = (float(x) for x in rng)
            if not (0 < lo < hi < math.inf):
                raise ConfigError(f"prior {name}", rng, "0 < min < max < inf")
            object.__setattr__(self, name, (lo, hi))


def chi2(model_hz: NDArray, data_hz: Sequence[float], sigma_hz: float) -> NDArray:
    """Eq. 18 summed over both horizontal frequencies (both sides sorted), (N,).

    Parameters
    ----------
    model_hz : ndarray of float
        (N, 2) model frequencies [Hz].
    data_hz : sequence of float
        The two measured frequencies [Hz].
    sigma_hz : float
        Their uncertainty [Hz] (0.3 Hz, Sect. 3.4).

    Returns
    -------
    ndarray of float
        (N,) chi2 of each model pair.
    """
    d = np.sort(np.asarray(data_hz, dtype=float))
    return (((np.sort(model_hz, axis=-1) - d) / sigma_hz) ** 2).sum(axis=-1)


def direction_chi2(model_deg: NDArray, data_deg: Sequence[float], sigma_deg: float) -> NDArray:
    """chi2 of mode azimuths, differences taken modulo 180 degrees (an axis), (N,).

    A model pair without directions (NaN: a degenerate pair, any two perpendicular axes are
    its modes) is given the perpendicular pair of axes nearest to the data: with
    ``e = data_1 - (data_2 - 90)`` folded into [-90, 90), chi2 ``= e^2 / (2 sigma^2)``.

    Parameters
    ----------
    model_deg : ndarray of float
        (N, 2) model azimuths [deg] (NaN for a degenerate pair).
    data_deg : sequence of float
        The two measured azimuths [deg], in the order of the frequencies.
    sigma_deg : float
        Their uncertainty [deg].

    Returns
    -------
    ndarray of float
        (N,) chi2 of each model pair.
    """
    model = np.asarray(model_deg, dtype=float)
    data = np.asarray(data_deg, dtype=float)
    d = np.abs(model - data) % 180.0
    d = np.minimum(d, 180.0 - d)
    c2 = ((d / sigma_deg) ** 2).sum(axis=-1)
    free = np.isnan(model).any(axis=-1)
    if np.any(free):
        e = (data[0] - data[1] + 90.0 + 90.0) % 180.0 - 90.0
        c2 = np.where(free, e**2 / (2.0 * sigma_deg**2), c2)
    return c2


@dataclass(frozen=True)
class TradeOff:
    """The curve ``A/kh_g + B/C_g = 1`` (Eq. 19) with 1-sigma uncertainties.

    Attributes
    ----------
    a_n_m, b_n_m_rad
        A [N/m] and B [N m/rad].
    a_err, b_err
        Standard errors from the least-squares fit.
    n_points
        Number of solutions fitted.
    """

    a_n_m: float
    b_n_m_rad: float
    a_err: float
    b_err: float
    n_points: int

    def c_g(self, kh_g: NDArray) -> NDArray:
        """C_g on the curve for given kh_g (NaN where kh_g <= A)."""
        kh = np.asarray(kh_g, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.b_n_m_rad / (1.0 - self.a_n_m / kh)
        return np.where(kh > self.a_n_m, out, np.nan)

    def residual(self, kh_g: float, c_g: float) -> float:
        """``A/kh_g + B/C_g - 1``: 0 on the curve, negative on the stiff side."""
        return self.a_n_m / kh_g + self.b_n_m_rad / c_g - 1.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (the ``trade_off`` entry of an inversion's summary)."""
        return {
            "A_n_m": self.a_n_m,
            "A_err": self.a_err,
            "B_n_m_rad": self.b_n_m_rad,
            "B_err": self.b_err,
            "n_points": self.n_points,
        }

    def format_text(self) -> str:
        """The curve with its 1-sigma errors, one line."""
        return (
            f"trade-off A/kh_g + B/C_g = 1: A = {self.a_n_m:.4g} +- {self.a_err:.2g} N/m, "
            f"B = {self.b_n_m_rad:.4g} +- {self.b_err:.2g} N m/rad"
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None, *, kh_range: tuple[float, float] | None = None) -> Plot:
        """The curve C_g(kh_g) on logarithmic axes (Fig. 21); returns the Plot.

        Parameters
        ----------
        ax
            Axes to draw on (a new figure when ``None``).
        kh_range
            kh_g range [N/m]; default from just above A to 100 A.
        """

        if ax is None:
            ax = new_figure((6.0, 4.5)).subplots()
        lo, hi = (1.001 * self.a_n_m, 100 * self.a_n_m) if kh_range is None else kh_range
        x = np.geomspace(max(lo, 1.001 * self.a_n_m), hi, 300)
        ax.plot(x, self.c_g(x), "r-", lw=1.5, label=self.format_text())
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("kh_g [N/m]")
        ax.set_ylabel("C_g [N m/rad]")
        ax.legend(fontsize="x-small")
        return ax


def fit_trade_off(kh_g: NDArray, c_g: NDArray, weights: NDArray | None = None) -> TradeOff:
    """Least-squares fit of ``A x + B y = 1`` with ``x = 1/kh_g``, ``y = 1/C_g`` (Eq. 19).

    Parameters
    ----------
    kh_g : ndarray of float
        (n,) horizontal ground stiffnesses of the solutions [N/m].
    c_g : ndarray of float
        (n,) their ground torques [N m/rad].
    weights : ndarray of float, optional
        (n,) least-squares weights (e.g. the likelihoods ``exp(-chi2/2)``); default equal.

    Returns
    -------
    TradeOff
        ``A`` [N/m] and ``B`` [N m/rad] with their standard errors.

    Raises
    ------
    ConfigError
        With fewer than three solutions.
    """
    kh = np.asarray(kh_g, dtype=float).ravel()
    cg = np.asarray(c_g, dtype=float).ravel()
    if kh.size < 3:
        raise ConfigError("solutions", kh.size, ">= 3 to fit the trade-off curve")
    w = np.ones_like(kh) if weights is None else np.sqrt(np.asarray(weights, float).ravel())
    x = np.column_stack([1 / kh, 1 / cg]) * w[:, None]
    y = w
    coef, *_ = np.linalg.lstsq(x, y, rcond=None)
    resid = y - x @ coef
    dof = max(kh.size - 2, 1)
    cov = np.linalg.pinv(x.T @ x) * float(resid @ resid) / dof
    err = np.sqrt(np.maximum(np.diag(cov), 0.0))
    return TradeOff(float(coef[0]), float(coef[1]), float(err[0]), float(err[1]), int(kh.size))


#: Mean shortfall of a uniform sample's range plus two standard deviations, in units of
#: ``span / (n - 1)`` (see :class:`CurveCheck`).
SPAN_SHORTFALL = 2.0 + 2.0 * math.sqrt(2.0)


@dataclass(frozen=True)
class CurveCheck:
    """Whether the accepted draws follow one trade-off curve ``A/kh_g + B/C_g = 1`` (Eq. 19)
    and spread along it, with a tolerance from the sample itself.

    The range of ``n`` draws falls short of the range ``W`` of the distribution they come
    from by ``2 W / (n + 1)`` on average, with a standard deviation of about
    ``sqrt(2) W / (n + 1)`` (order statistics of a uniform sample), so the span is tested
    against ``min_span_decades`` with the mean shortfall and two standard deviations allowed:
    the verdict does not flip with the number of draws.

    Attributes
    ----------
    n_accepted
        Accepted draws.
    worst_residual
        ``max |A/kh_g + B/C_g - 1|`` over them (NaN without a curve).
    span_decades
        ``log10`` span of their ``kh_g``.
    span_shortfall
        ``(2 + 2 sqrt(2)) span / (n - 1)``: how far the sample's span may fall short of its
        distribution's (mean and two standard deviations, ``W`` estimated by
        ``span (n + 1) / (n - 1)``) [decades].
    max_residual, min_span_decades
        The limits: on one curve, and spread along it rather than a point.
    """

    n_accepted: int
    worst_residual: float
    span_decades: float
    span_shortfall: float
    max_residual: float = 0.1
    min_span_decades: float = 0.3

    @property
    def on_curve(self) -> bool:
        """Every accepted draw within ``max_residual`` of the fitted curve."""
        return bool(self.worst_residual < self.max_residual)

    @property
    def spread(self) -> bool:
        """The span reaches ``min_span_decades`` within the sample's shortfall."""
        return bool(self.span_decades + self.span_shortfall >= self.min_span_decades)

    @property
    def holds(self) -> bool:
        """On one curve and spread along it."""
        return self.on_curve and self.spread

    @property
    def reason(self) -> str:
        """What fails, with the numbers ('' when it holds)."""
        parts = []
        if not self.on_curve:
            parts.append(
                f"an accepted draw lies {100 * self.worst_residual:.1f} % off the fitted curve "
                f"(limit {100 * self.max_residual:g} %)"
            )
        if not self.spread:
            parts.append(
                f"the {self.n_accepted} accepted draws span {self.span_decades:.3f} decades of "
                f"kh_g, short of {self.min_span_decades:g} by more than the "
                f"{self.span_shortfall:.3f} a sample of that size may miss: a point, not a curve"
            )
        return "; ".join(parts)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record."""
        return {
            "n_accepted": self.n_accepted,
            "worst_residual": self.worst_residual,
            "span_decades": self.span_decades,
            "span_shortfall": self.span_shortfall,
            "holds": self.holds,
            "reason": self.reason,
        }
