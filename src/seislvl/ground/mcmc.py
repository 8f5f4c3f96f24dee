"""Bayesian sampling of the ground parameters with emcee (Sect. 5.1.2).

The posterior of the Monte Carlo inversion (the Gaussian likelihood of Eq. 18 on both
horizontal frequencies), sampled in (log10 kh_g, log10 C_g) with the log-uniform priors of
:class:`seislvl.ground.inversion.Priors`, or directly in (log10 E, nu) for a foot disk through
the Poulos & Davis stiffnesses of Eq. 17 (:func:`seislvl.ground.plate.plate_stiffness`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.defaults import SIGMA_FREQ_HZ
from seislvl.errors import ConfigError
from seislvl.ground.forward import forward_geometry, horizontal_frequencies
from seislvl.ground.inversion import Priors, chi2
from seislvl.ground.plate import FOOT_DISK_RADIUS_M, plate_stiffness
from seislvl.model import LVLConfig
from seislvl.progress import show_progress

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["MIN_AUTOCORR_TIMES", "MCMCResult", "mcmc"]

#: Autocorrelation times the kept chain must hold to count as converged (emcee's guide:
#: about 50).
MIN_AUTOCORR_TIMES = 50


@dataclass(frozen=True)
class MCMCResult:
    """emcee samples of the posterior.

    Attributes
    ----------
    parameters
        Names of the sampled parameters (e.g. ``log10_kh_g``, ``log10_c_g`` or
        ``log10_E``, ``nu``).
    samples
        (n_samples, n_parameters) after burn-in and thinning.
    log_prob
        (n_samples,).
    acceptance_fraction
        Mean acceptance of the walkers.
    derived
        Derived quantities per sample, e.g. ``kh_g`` and ``c_g`` for the (E, nu) sampling.
    autocorr_steps
        emcee's integrated autocorrelation time [steps], the largest over the parameters
        (NaN where it could not be estimated).
    n_steps
        Steps per walker of the whole chain.
    """

    parameters: tuple[str, ...]
    samples: NDArray
    log_prob: NDArray
    acceptance_fraction: float
    derived: dict[str, NDArray]
    autocorr_steps: float = math.nan
    n_steps: int = 0

    @property
    def converged(self) -> bool:
        """Whether the chain is longer than :data:`MIN_AUTOCORR_TIMES` autocorrelation times
        (emcee's recommendation, as :mod:`seislvl.frequency.joint_mcmc` asks)."""
        return bool(math.isfinite(self.autocorr_steps)
                    and self.n_steps > MIN_AUTOCORR_TIMES * self.autocorr_steps)  # fmt: skip

    def quantiles(self, q: Sequence[float] = (0.05, 0.5, 0.95)) -> dict[str, list[float]]:
        """Quantiles of every parameter and derived quantity."""
        out = {
            p: np.quantile(self.samples[:, i], q).tolist() for i, p in enumerate(self.parameters)
        }
        out.update({k: np.quantile(v, q).tolist() for k, v in self.derived.items()})
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view, what the command line prints: the sampled parameters, the
        acceptance and the 5/50/95 % quantiles."""
        return {
            "method": "mcmc",
            "parameters": list(self.parameters),
            "acceptance_fraction": self.acceptance_fraction,
            "autocorrelation_steps": (self.autocorr_steps if math.isfinite(self.autocorr_steps)
                                      else None),
            "n_steps": self.n_steps,
            "converged": self.converged,
            "quantiles_5_50_95": self.quantiles(),
        }  # fmt: skip

    def format_text(self) -> str:
        """The number of samples, the acceptance and every quantity's 5/50/95 % quantiles."""
        lines = [
            f"emcee, {self.samples.shape[0]} samples, acceptance "
            f"{self.acceptance_fraction:.2f}; 5/50/95 % quantiles:"
        ]
        for k, q in self.quantiles().items():
            lines.append(f"  {k:12s} " + "  ".join(f"{x:.4g}" for x in q))
        tau = self.autocorr_steps
        if not self.converged:
            lines.append(
                f"not converged: {self.n_steps} steps against an autocorrelation time of "
                f"{tau:.3g} steps (more than {MIN_AUTOCORR_TIMES} times it are needed): these "
                "quantiles are not an estimate (run more steps)"
                if math.isfinite(tau) else "not converged: no autocorrelation time could be "
                "estimated (run more steps)"
            )  # fmt: skip
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The samples in the plane of the two sampled parameters, coloured by log
        probability; returns the Plot."""

        if ax is None:
            ax = new_figure((5.5, 4.5)).subplots()
        sc = ax.scatter(
            self.samples[:, 0], self.samples[:, 1], c=self.log_prob, s=3, cmap="viridis"
        )
        ax.figure.colorbar(sc, ax=ax, label="log probability")
        ax.set_xlabel(self.parameters[0])
        ax.set_ylabel(self.parameters[1])
        ax.set_title(
            f"emcee: {self.samples.shape[0]} samples, acceptance {self.acceptance_fraction:.2f}",
            fontsize="small",
        )
        return ax


def mcmc(
    config: LVLConfig | None,
    data_hz: Sequence[float],
    *,
    sigma_hz: float = SIGMA_FREQ_HZ,
    parameters: str = "kh_c",
    radius_m: float = FOOT_DISK_RADIUS_M,
    nu_range: tuple[float, float] = (0.1, 0.4),
    log10_e_range: tuple[float, float] = (5.0, 10.0),
    priors: Priors | None = None,
    n_walkers: int = 32,
    n_steps: int = 3000,
    burn: int = 1000,
    thin: int = 5,
    seed: int | None = 0,
    progress: bool | None = None,
    forward: Callable[[NDArray, NDArray], NDArray] | None = None,
) -> MCMCResult:
    """Sample the posterior of the ground parameters with emcee (Sect. 5.1.2).

    ``parameters="kh_c"``: (log10 kh_g, log10 C_g), uniform within the prior ranges (the
    log-uniform priors of :func:`~seislvl.ground.monte_carlo.monte_carlo`).
    ``parameters="E_nu"``: (log10 E, nu) with kh_g and C_g from Eq. 17 for a foot disk of
    ``radius_m``, nu uniform in ``nu_range``.  The same Gaussian likelihood as Eq. 18.

    Parameters
    ----------
    config : LVLConfig
        LVL configuration (mass, legs, ``kv_g``, which must be the same under the three
        feet).
    data_hz : sequence of float
        The two measured horizontal resonance frequencies [Hz].
    sigma_hz : float, default 0.3
        Measurement uncertainty [Hz] (Sect. 3.4).
    parameters : {"kh_c", "E_nu"}, default "kh_c"
        What is sampled (see above).
    radius_m : float, default 0.03
        Foot disk radius [m] of Eq. 17 (``"E_nu"`` only).
    nu_range : tuple of float, default (0.1, 0.4)
        Uniform prior of Poisson's ratio (``"E_nu"``; the 0.1-0.4 of Sect. 5.1.2).
    log10_e_range : tuple of float, default (5.0, 10.0)
        Uniform prior of log10 of Young's modulus [log10 Pa] (``"E_nu"``).
    priors : Priors, optional
        Ranges of kh_g [N/m] and C_g [N m/rad] (``"kh_c"``); default
        :class:`~seislvl.ground.inversion.Priors`.
    n_walkers : int, default 32
        Walkers of the ensemble, >= 4.
    n_steps : int, default 3000
        Steps per walker.
    burn : int, default 1000
        Steps discarded at the start, < ``n_steps``.
    thin : int, default 5
        Keep every ``thin``-th step, >= 1.
    seed : int or None, default 0
        Seed of the starting positions and of the sampler.
    progress : bool or None, optional
        Progress bar; default: on when standard error is a terminal.
    forward : callable, optional
        ``(kh_g, c_g) -> (N, 2)`` frequencies [Hz] (``inf`` where no pair), in place of the
        LVL's batched forward model of ``config`` (which may then be None): a described
        instrument's (:func:`seislvl.ground.instrument_inversion.instrument_mcmc`).

    Returns
    -------
    MCMCResult
        The thinned samples after burn-in, their log probability, the mean acceptance and
        ``kh_g``, ``c_g`` (and ``E_pa``) per sample.

    Raises
    ------
    ConfigError
        For an unknown parameterisation, a sigma <= 0, data that are not two finite
        frequencies > 0, a ``nu_range`` outside [0, 0.5), inconsistent chain settings, a
        ``kv_g`` that differs between the feet, or a configuration the batched solver does
        not take.

    Notes
    -----
    The log probability is ``-chi2 / 2`` with chi2 of Eq. 18 summed over both frequencies,
    ``-inf`` outside the priors; the frequencies come from the batched forward model
    (:func:`seislvl.ground.forward.horizontal_frequencies`) and the sampler is emcee's
    affine-invariant ensemble [2]_.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.
    .. [2] Foreman-Mackey, D., Hogg, D. W., Lang, D. & Goodman, J. (2013). emcee: The MCMC
       Hammer. Publ. Astron. Soc. Pac. 125:306.

    Examples
    --------
    A short chain (the defaults run 3000 steps of 32 walkers):

    >>> from seislvl import ground, preset_config
    >>> result = ground.mcmc(
    ...     preset_config("fig13"), (45.4, 45.4), n_walkers=8, n_steps=60, burn=20, progress=False
    ... )
    >>> result.parameters, result.samples.shape
    (('log10_kh_g', 'log10_c_g'), (64, 2))
    """
    import emcee

    if parameters not in ("kh_c", "E_nu"):
        raise ConfigError("parameters", parameters, "'kh_c' or 'E_nu'")
    if not (math.isfinite(sigma_hz) and sigma_hz > 0):
        raise ConfigError("sigma_hz", sigma_hz, "> 0")
    data_check = np.asarray(data_hz, dtype=float)
    if data_check.shape != (2,) or not np.all(np.isfinite(data_check) & (data_check > 0)):
        raise ConfigError("data_hz", data_hz, "two finite frequencies > 0")
    if not (0 <= nu_range[0] < nu_range[1] < 0.5):
        raise ConfigError("nu_range", nu_range, "0 <= min < max < 0.5")
    if burn >= n_steps or n_walkers < 4 or thin < 1:
        raise ConfigError(
            "n_steps/burn/n_walkers/thin",
            (n_steps, burn, n_walkers, thin),
            "burn < n_steps, n_walkers >= 4, thin >= 1",
        )
    data = np.sort(np.asarray(data_hz, dtype=float))
    priors = Priors() if priors is None else priors
    if forward is None:
        if config is None:
            raise ConfigError("config", None, "an LVL configuration, or a forward model")
        geo = forward_geometry(config)
        if len(set(config.kv_g)) != 1:
            raise ConfigError(
                "kv_g", config.kv_g, "the same under the three feet (the sampler draws one ground)"
            )
        kv = config.kv_g[0]

        def forward(kh: NDArray, cg: NDArray) -> NDArray:
            return horizontal_frequencies(geo, kh_g=kh, c_g=cg, kv_g=np.full(kh.size, kv))

    if parameters == "kh_c":
        lo = np.log10([priors.kh_g[0], priors.c_g[0]])
        hi = np.log10([priors.kh_g[1], priors.c_g[1]])
        names = ("log10_kh_g", "log10_c_g")
    else:
        lo = np.array([log10_e_range[0], nu_range[0]])
        hi = np.array([log10_e_range[1], nu_range[1]])
        names = ("log10_E", "nu")

    def to_ground(theta: NDArray) -> tuple[NDArray, NDArray]:
        if parameters == "kh_c":
            return 10.0 ** theta[:, 0], 10.0 ** theta[:, 1]
        p = plate_stiffness(10.0 ** theta[:, 0], theta[:, 1], radius_m=radius_m)
        return np.asarray(p.kh_n_m), np.asarray(p.c_n_m_rad)

    def log_prob(theta: NDArray) -> NDArray:
        theta = np.atleast_2d(theta)
        inside = np.all((theta >= lo) & (theta <= hi), axis=1)
        out = np.full(theta.shape[0], -np.inf)
        if inside.any():
            kh, cg = to_ground(theta[inside])
            c2 = chi2(forward(kh, cg), data, sigma_hz)
            out[inside] = np.where(np.isfinite(c2), -0.5 * c2, -np.inf)
        return out

    rng = np.random.default_rng(seed)
    start = lo + (hi - lo) * rng.uniform(0.05, 0.95, (n_walkers, 2))
    sampler = emcee.EnsembleSampler(n_walkers, 2, log_prob, vectorize=True)
    sampler.random_state = np.random.RandomState(int(rng.integers(2**31))).get_state()
    sampler.run_mcmc(start, n_steps, progress=show_progress(progress))
    samples = sampler.get_chain(discard=burn, thin=thin, flat=True)
    lp = sampler.get_log_prob(discard=burn, thin=thin, flat=True)
    kh, cg = to_ground(samples)
    derived = {"kh_g": kh, "c_g": cg}
    if parameters == "E_nu":
        derived["E_pa"] = 10.0 ** samples[:, 0]
    tau = sampler.get_autocorr_time(tol=0, quiet=True)
    tau_max = float(np.max(tau)) if np.all(np.isfinite(tau)) else math.nan
    return MCMCResult(names, samples, lp, float(np.mean(sampler.acceptance_fraction)), derived,
                      tau_max, n_steps)  # fmt: skip
