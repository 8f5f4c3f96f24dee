"""Ground inversion: horizontal resonance frequencies -> kh_g and C_g (Sect. 5.1.2).

* :func:`monte_carlo`: the paper's method: N log-uniform random draws of the ground parameters,
  ``chi2 = sum (f_model - f_data)^2 / sigma^2`` over both horizontal frequencies (Eq. 18,
  sigma = 0.3 Hz), the best fits, the accepted set (``chi2 <= chi2_min + delta``) with
  likelihood weights ``exp(-chi2/2)``, and the trade-off curve ``A/kh_g + B/C_g = 1``
  (Eq. 19) fitted to the accepted solutions.  Draws are processed in chunks (bounded memory),
  each chunk with its own child of one ``SeedSequence``, so a seed gives the same result
  in-process and on Dask (``dask="local"`` or a scheduler address).
* :func:`mcmc`: Bayesian sampling of the same posterior with emcee, in (log10 kh_g,
  log10 C_g) or directly in (log10 E, nu) for a foot radius through Eq. 17.

The measured pair is sorted and compared with the model's lower and upper horizontal mode
(the paper's f_x, f_y need not be the lower/upper ones; sorting makes the comparison
independent of which axis a mode is closer to).

Why a trade-off: each leg acts as three compliances in series,
``1/k = 1/kh_p + 1/kh_g + L^2/C_g`` (:mod:`seislvl.model.modes` tests), so one frequency fixes
``1/kh_g + L^2/C_g``: a curve ``A/kh_g + B/C_g = 1`` with ``B ~ A L^2``.  Two nearly equal
frequencies of a symmetric tripod carry the same information twice; they cannot separate
kh_g from C_g.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import ConfigError
from seislvl.ground.forward import (
    ForwardGeometry,
    forward_geometry,
    horizontal_frequencies,
    horizontal_modes,
)
from seislvl.ground.plate import FOOT_DISK_RADIUS_M, plate_stiffness
from seislvl.model import LVLConfig

__all__ = [
    "MCMCResult",
    "MonteCarloResult",
    "Priors",
    "TradeOff",
    "chi2",
    "direction_chi2",
    "fit_trade_off",
    "mcmc",
    "monte_carlo",
]

#: 95 % region of a chi2 with two degrees of freedom.
DELTA_CHI2_95 = 5.991


@dataclass(frozen=True)
class Priors:
    """Log-uniform prior ranges (min, max) [N/m, N m/rad]; ``kv_g=None`` keeps the
    configuration's value."""

    kh_g: tuple[float, float] = (1e4, 1e7)
    c_g: tuple[float, float] = (1e2, 1e6)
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
    """Eq. 18 summed over both horizontal frequencies (both sides sorted), (N,)."""
    d = np.sort(np.asarray(data_hz, dtype=float))
    return (((np.sort(model_hz, axis=-1) - d) / sigma_hz) ** 2).sum(axis=-1)


def _draw(
    rng: np.random.Generator, n: int, priors: Priors, per_foot: bool, kv_default: NDArray
) -> dict[str, NDArray]:
    shape = (n, 3) if per_foot else (n,)

    def log_uniform(lo_hi: tuple[float, float]) -> NDArray:
        lo, hi = np.log10(lo_hi)
        return 10.0 ** rng.uniform(lo, hi, shape)

    out = {"kh_g": log_uniform(priors.kh_g), "c_g": log_uniform(priors.c_g)}
    out["kv_g"] = (
        log_uniform(priors.kv_g)
        if priors.kv_g
        else np.broadcast_to(kv_default if per_foot else kv_default[0], shape).copy()
    )
    return out


def direction_chi2(model_deg: NDArray, data_deg: Sequence[float], sigma_deg: float) -> NDArray:
    """chi2 of mode azimuths, differences taken modulo 180 degrees (an axis), (N,)."""
    d = np.abs(np.asarray(model_deg) - np.asarray(data_deg, dtype=float)) % 180.0
    d = np.minimum(d, 180.0 - d)
    return ((d / sigma_deg) ** 2).sum(axis=-1)


def _chunk(
    geo: ForwardGeometry,
    seed: np.random.SeedSequence,
    n: int,
    priors: Priors,
    per_foot: bool,
    kv_default: NDArray,
    data: tuple[float, float],
    sigma: float,
    keep_chi2: float,
    directions: tuple[float, float] | None = None,
    sigma_dir: float = 5.0,
) -> dict[str, NDArray]:
    rng = np.random.default_rng(seed)
    p = _draw(rng, n, priors, per_foot, kv_default)
    modes = horizontal_modes(geo, p["kh_g"], p["c_g"], p["kv_g"])
    f = modes.freq_hz
    c2 = chi2(f, data, sigma)
    c2[~np.isfinite(c2)] = np.inf  # a draw the solver could not converge on is never accepted
    if directions is not None:
        c2 = c2 + direction_chi2(modes.direction_deg, directions, sigma_dir)
    keep = c2 <= keep_chi2
    best = int(np.argmin(c2))
    out = {k: v[keep] for k, v in p.items()}
    out["freq_hz"] = f[keep]
    out["chi2"] = c2[keep]
    out["best"] = np.array([c2[best]])
    out["best_params"] = np.concatenate(
        [np.atleast_1d(p[k][best]).ravel() for k in ("kh_g", "c_g", "kv_g")]
    )
    return out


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


def fit_trade_off(kh_g: NDArray, c_g: NDArray, weights: NDArray | None = None) -> TradeOff:
    """Least-squares fit of ``A x + B y = 1`` with ``x = 1/kh_g``, ``y = 1/C_g`` (Eq. 19).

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


@dataclass(frozen=True)
class MonteCarloResult:
    """Monte Carlo inversion (Sect. 5.1.2, Fig. 21).

    Attributes
    ----------
    data_hz, sigma_hz
        Measured pair (sorted) and its uncertainty.
    n_draws, seed, per_foot
        What was run.
    kh_g, c_g, kv_g
        Kept draws (chi2 below ``keep_chi2``): (n,) or (n, 3) per foot.
    freq_hz
        (n, 2) their model frequencies.
    chi2
        (n,).
    chi2_min
        Over all draws.
    best
        Parameters of the best draw: ``{"kh_g", "c_g", "kv_g"}``.
    delta_chi2
        Acceptance: ``chi2 <= chi2_min + delta_chi2`` (95 % for two parameters).
    trade_off
        Eq. 19 fitted to the accepted shared-parameter solutions (None per foot).
    """

    data_hz: tuple[float, float]
    sigma_hz: float
    n_draws: int
    seed: int | None
    per_foot: bool
    kh_g: NDArray
    c_g: NDArray
    kv_g: NDArray
    freq_hz: NDArray
    chi2: NDArray
    chi2_min: float
    best: dict[str, Any]
    delta_chi2: float = DELTA_CHI2_95
    trade_off: TradeOff | None = field(default=None)

    @property
    def accepted(self) -> NDArray[np.bool_]:
        """Mask of the kept draws inside the acceptance region."""
        return self.chi2 <= self.chi2_min + self.delta_chi2

    @property
    def weights(self) -> NDArray:
        """Likelihood weights ``exp(-(chi2 - chi2_min)/2)`` of the kept draws."""
        return np.exp(-0.5 * (self.chi2 - self.chi2_min))

    def contains(self, chi2_value: float) -> bool:
        """Whether a parameter set with this chi2 lies in the acceptance region."""
        return chi2_value <= self.chi2_min + self.delta_chi2

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary."""
        acc = self.accepted
        out: dict[str, Any] = {
            "data_hz": list(self.data_hz),
            "sigma_hz": self.sigma_hz,
            "n_draws": self.n_draws,
            "seed": self.seed,
            "per_foot": self.per_foot,
            "chi2_min": self.chi2_min,
            "best": {k: np.asarray(v).tolist() for k, v in self.best.items()},
            "n_accepted": int(acc.sum()),
        }
        for name in ("kh_g", "c_g"):
            if acc.any():
                v = np.log10(getattr(self, name)[acc])
                out[f"accepted_log10_{name}_range"] = [float(np.min(v)), float(np.max(v))]
            else:  # every draw above keep_chi2
                out[f"accepted_log10_{name}_range"] = None
        if self.trade_off is not None:
            t = self.trade_off
            out["trade_off"] = {
                "A_n_m": t.a_n_m,
                "A_err": t.a_err,
                "B_n_m_rad": t.b_n_m_rad,
                "B_err": t.b_err,
                "n_points": t.n_points,
            }
        return out


def _progress(total: int, enabled: bool | None):
    if enabled is None:
        enabled = sys.stderr.isatty()
    from tqdm.auto import tqdm

    return tqdm(total=total, unit="draw", unit_scale=True, disable=not enabled, desc="Monte Carlo")


def monte_carlo(
    config: LVLConfig,
    data_hz: Sequence[float],
    *,
    sigma_hz: float = 0.3,
    draws: int = 1_000_000,
    seed: int | None = 0,
    priors: Priors | None = None,
    per_foot: bool = False,
    chunk_size: int = 200_000,
    keep_chi2: float = 50.0,
    progress: bool | None = None,
    dask: str | Any | None = None,
    directions_deg: Sequence[float] | None = None,
    sigma_direction_deg: float = 5.0,
) -> MonteCarloResult:
    """Monte Carlo inversion of the two horizontal frequencies (Eq. 18, Fig. 21).

    Parameters
    ----------
    config
        LVL configuration (mass, legs, ``kv_g`` unless ``priors.kv_g`` is set).
    data_hz
        The two measured horizontal resonance frequencies [Hz].
    sigma_hz
        Measurement uncertainty (0.3 Hz, Sect. 3.4).
    draws
        Number of random parameter sets.
    seed
        Seed of the ``SeedSequence``; the same seed gives the same result with or without Dask.
    priors
        Log-uniform ranges (defaults kh_g 1e4-1e7 N/m, C_g 1e2-1e6 N m/rad).
    per_foot
        Draw kh_g and C_g (and kv_g if ranged) independently for each foot (six unknowns).
    chunk_size
        Draws per chunk; memory is about 200 bytes per draw of a chunk.
    keep_chi2
        Draws with chi2 above this are discarded (bounded memory); the acceptance region is
        decided afterwards from the overall minimum.
    progress
        Progress bar (tqdm); default: on when standard error is a terminal.
    dask
        ``None`` (in process), ``"local"`` (a ``dask.distributed.LocalCluster``), a
        scheduler address, or a ``distributed.Client``.
    directions_deg
        Optional measured azimuths (from +X, modulo 180) of the two modes, in the order of
        ``data_hz``; they add ``(angle difference / sigma_direction_deg)^2`` to chi2.  The
        mode directions are what can break the symmetry between the feet in a per-foot
        inversion (Sect. 3.3.1: the modes "do or do not align with X and Y").
    sigma_direction_deg
        Uncertainty of the azimuths [deg].

    Returns
    -------
    MonteCarloResult

    Raises
    ------
    ConfigError
        For invalid data, sigma, draws or chunk size.
    """
    data = np.asarray(data_hz, dtype=float)
    if data.shape != (2,) or not np.all(np.isfinite(data)) or np.any(data <= 0):
        raise ConfigError("data_hz", data_hz, "two finite frequencies > 0")
    if not (math.isfinite(sigma_hz) and sigma_hz > 0):
        raise ConfigError("sigma_hz", sigma_hz, "> 0")
    if int(draws) < 1:
        raise ConfigError("draws", draws, ">= 1")
    if int(chunk_size) < 1:
        raise ConfigError("chunk_size", chunk_size, ">= 1")
    priors = Priors() if priors is None else priors
    draws, chunk_size = int(draws), int(chunk_size)
    geo = forward_geometry(config)
    kv_default = np.array(config.kv_g)
    sizes = [min(chunk_size, draws - i) for i in range(0, draws, chunk_size)]
    seeds = np.random.SeedSequence(seed).spawn(len(sizes))
    order = np.argsort(data)
    d = (float(data[order[0]]), float(data[order[1]]))
    dirs = None
    if directions_deg is not None:
        dd = np.asarray(directions_deg, dtype=float)
        if dd.shape != (2,) or not np.all(np.isfinite(dd)):
            raise ConfigError("directions_deg", directions_deg, "two finite azimuths [deg]")
        if not (math.isfinite(sigma_direction_deg) and sigma_direction_deg > 0):
            raise ConfigError("sigma_direction_deg", sigma_direction_deg, "> 0")
        dirs = (float(dd[order[0]] % 180), float(dd[order[1]] % 180))
    args = (
        priors,
        per_foot,
        kv_default,
        d,
        float(sigma_hz),
        float(keep_chi2),
        dirs,
        float(sigma_direction_deg),
    )
    bar = _progress(draws, progress)
    parts: list[dict[str, NDArray]] = []
    if dask is None:
        for s, n in zip(seeds, sizes, strict=True):
            parts.append(_chunk(geo, s, n, *args))
            bar.update(n)
    else:
        from seislvl.scale import dask_client

        with dask_client(dask) as client:
            from distributed import as_completed

            futures = client.map(
                _chunk,
                [geo] * len(sizes),
                seeds,
                sizes,
                *[[a] * len(sizes) for a in args],
                pure=False,
            )
            size_of = {f.key: n for f, n in zip(futures, sizes, strict=True)}
            for fut in as_completed(futures):
                bar.update(size_of[fut.key])
            parts = client.gather(futures)  # in submission order: same result as in process
    bar.close()
    cat = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    best_chunk = int(np.argmin(cat["best"]))
    bp = parts[best_chunk]["best_params"]
    width = 3 if per_foot else 1
    best = {"kh_g": bp[:width], "c_g": bp[width : 2 * width], "kv_g": bp[2 * width :]}
    chi2_min = float(cat["best"][best_chunk])
    result = MonteCarloResult(
        data_hz=d,
        sigma_hz=float(sigma_hz),
        n_draws=draws,
        seed=seed,
        per_foot=per_foot,
        kh_g=cat["kh_g"],
        c_g=cat["c_g"],
        kv_g=cat["kv_g"],
        freq_hz=cat["freq_hz"],
        chi2=cat["chi2"],
        chi2_min=chi2_min,
        best=best,
    )
    acc = result.accepted
    if not per_foot and acc.sum() >= 3:
        trade = fit_trade_off(result.kh_g[acc], result.c_g[acc], result.weights[acc])
        result = MonteCarloResult(**{**result.__dict__, "trade_off": trade})
    return result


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
    """

    parameters: tuple[str, ...]
    samples: NDArray
    log_prob: NDArray
    acceptance_fraction: float
    derived: dict[str, NDArray]

    def quantiles(self, q: Sequence[float] = (0.05, 0.5, 0.95)) -> dict[str, list[float]]:
        """Quantiles of every parameter and derived quantity."""
        out = {
            p: np.quantile(self.samples[:, i], q).tolist() for i, p in enumerate(self.parameters)
        }
        out.update({k: np.quantile(v, q).tolist() for k, v in self.derived.items()})
        return out


def mcmc(
    config: LVLConfig,
    data_hz: Sequence[float],
    *,
    sigma_hz: float = 0.3,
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
) -> MCMCResult:
    """Sample the posterior with emcee.

    ``parameters="kh_c"``: (log10 kh_g, log10 C_g), uniform within the prior ranges (the
    log-uniform priors of :func:`monte_carlo`).  ``parameters="E_nu"``: (log10 E, nu) with
    kh_g and C_g from Eq. 17 for a foot disk of ``radius_m``, nu uniform in ``nu_range``.
    The same Gaussian likelihood as Eq. 18.

    Raises
    ------
    ConfigError
        For an unknown parameterisation or bad settings.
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
    geo = forward_geometry(config)
    kv = config.kv_g[0]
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
            f = horizontal_frequencies(geo, kh, cg, np.full(kh.size, kv))
            out[inside] = -0.5 * chi2(f, data, sigma_hz)
        return out

    rng = np.random.default_rng(seed)
    start = lo + (hi - lo) * rng.uniform(0.05, 0.95, (n_walkers, 2))
    sampler = emcee.EnsembleSampler(n_walkers, 2, log_prob, vectorize=True)
    sampler.random_state = np.random.RandomState(int(rng.integers(2**31))).get_state()
    if progress is None:
        progress = sys.stderr.isatty()
    sampler.run_mcmc(start, n_steps, progress=progress)
    samples = sampler.get_chain(discard=burn, thin=thin, flat=True)
    lp = sampler.get_log_prob(discard=burn, thin=thin, flat=True)
    kh, cg = to_ground(samples)
    derived = {"kh_g": kh, "c_g": cg}
    if parameters == "E_nu":
        derived["E_pa"] = 10.0 ** samples[:, 0]
    return MCMCResult(names, samples, lp, float(np.mean(sampler.acceptance_fraction)), derived)
