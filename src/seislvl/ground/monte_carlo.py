"""Monte Carlo inversion of the horizontal resonances (Sect. 5.1.2, Eq. 18, Fig. 21).

N log-uniform random draws of the ground parameters, ``chi2 = sum (f_model - f_data)^2 / sigma^2``
over both horizontal frequencies (Eq. 18, sigma = 0.3 Hz), the best fits, the accepted set
(``chi2 <= chi2_min + delta``, delta = 5.99: 95 % for two parameters) with likelihood weights
``exp(-chi2/2)``, and the trade-off curve ``A/kh_g + B/C_g = 1`` (Eq. 19) fitted to the accepted
solutions.  Draws are processed in chunks (bounded memory), each with its own child of one
``SeedSequence``, so a seed gives the same result in-process and on Dask (``dask="local"`` or a
scheduler address).  The frequencies come from the certified batched forward model
(:func:`seislvl.ground.forward.horizontal_modes`); priors, misfit and curve from
:mod:`seislvl.ground.inversion`.

Where the feet differ, a draw often has a third resonance carrying horizontal motion within a
factor of 2 of one of the pair in share and peak (flagged ambiguous by
:func:`seislvl.model.horizontal.horizontal_pair_indices`: about two thirds of per-foot draws over
the default priors, a few per thousand with shared feet).  Its misfit compares the data with the
rule's pair, as for any draw; the result marks these draws (:attr:`MonteCarloResult.ambiguous`)
and counts the accepted ones, so that an estimate resting on them is read as one choice among
the resonances a sensor would see.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.defaults import MC_DRAWS, SIGMA_DIRECTION_DEG, SIGMA_FREQ_HZ
from seislvl.deprecation import renamed_attribute
from seislvl.errors import ConfigError
from seislvl.ground.forward import ForwardGeometry, forward_geometry, horizontal_modes
from seislvl.ground.inversion import (
    DELTA_CHI2_95,
    SPAN_SHORTFALL,
    CurveCheck,
    Priors,
    TradeOff,
    chi2,
    direction_chi2,
    fit_trade_off,
)
from seislvl.model import LVLConfig
from seislvl.progress import progress_bar

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["KEEP_CHI2", "MonteCarloResult", "draw_springs", "monte_carlo"]

#: Draws with chi2 above this are not kept (memory: only the near ones matter); far above the
#: acceptance region (chi2_min + :data:`~seislvl.ground.inversion.DELTA_CHI2_95`) of a fit.
KEEP_CHI2 = 50.0


def draw_springs(rng: np.random.Generator, n: int, priors: Priors, per_foot: bool,
                 kv_default: NDArray) -> dict[str, NDArray]:  # fmt: skip
    """``n`` log-uniform draws of kh_g, C_g (and kv_g where ranged, else ``kv_default``)."""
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
    p = draw_springs(rng, n, priors, per_foot, kv_default)
    modes = horizontal_modes(geo, kh_g=p["kh_g"], c_g=p["c_g"], kv_g=p["kv_g"])
    f = modes.horizontal_frequencies_hz
    c2 = chi2(f, data, sigma)
    c2[~np.isfinite(c2)] = np.inf  # a draw the solver could not converge on is never accepted
    if directions is not None:
        c2 = c2 + direction_chi2(modes.direction_deg, directions, sigma_dir)
    keep = c2 <= keep_chi2
    best = int(np.argmin(c2))
    out = {k: v[keep] for k, v in p.items()}
    out["freq_hz"] = f[keep]
    out["chi2"] = c2[keep]
    out["ambiguous"] = modes.ambiguous[keep]
    out["best"] = np.array([c2[best]])
    out["best_ambiguous"] = modes.ambiguous[[best]]
    out["best_params"] = np.concatenate(
        [np.atleast_1d(p[k][best]).ravel() for k in ("kh_g", "c_g", "kv_g")]
    )
    return out


@dataclass(frozen=True)
class MonteCarloResult:
    """Monte Carlo inversion (Sect. 5.1.2, Fig. 21).

    Attributes
    ----------
    data_hz, sigma_hz, n_draws, seed, per_foot
        What was run: the measured pair (sorted) and its uncertainty [Hz], draws, seed, per foot.
    kh_g, c_g, kv_g, keep_chi2
        Kept draws (chi2 below ``keep_chi2``): (n,) or (n, 3) per foot [N/m, N m/rad, N/m].
    horizontal_frequencies_hz, chi2
        (n, 2) their model pairs [Hz] (old name ``freq_hz``, warns) and (n,) chi2 (Eq. 18).
    chi2_min, delta_chi2
        Over all draws; acceptance ``chi2 <= chi2_min + delta_chi2`` (95 % for two parameters).
    best
        Parameters of the best draw: ``{"kh_g", "c_g", "kv_g"}``.
    trade_off
        Eq. 19 fitted to the accepted shared-parameter solutions (None per foot).
    directions_deg, sigma_direction_deg
        Measured mode azimuths (order of ``data_hz``, modulo 180) and their uncertainty [deg],
        where they were fitted too; else ``None``.
    ambiguous, best_ambiguous
        (n,) the kept draws whose pair is ambiguous (a third horizontal resonance within a
        factor of 2, see the module docstring), and whether the best draw's is.
    """

    data_hz: tuple[float, float]
    sigma_hz: float
    n_draws: int
    seed: int | None
    per_foot: bool
    kh_g: NDArray
    c_g: NDArray
    kv_g: NDArray
    horizontal_frequencies_hz: NDArray
    chi2: NDArray
    chi2_min: float
    best: dict[str, Any]
    delta_chi2: float = DELTA_CHI2_95
    keep_chi2: float = math.inf
    trade_off: TradeOff | None = field(default=None)
    directions_deg: tuple[float, float] | None = None
    sigma_direction_deg: float | None = None
    ambiguous: NDArray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    best_ambiguous: bool = False

    @property
    def freq_hz(self) -> NDArray:
        """The old name of :attr:`horizontal_frequencies_hz` (it warns)."""
        return renamed_attribute(self, "freq_hz", "horizontal_frequencies_hz")

    @property
    def accepted(self) -> NDArray[np.bool_]:
        """Mask of the kept draws inside the acceptance region."""
        return self.chi2 <= self.chi2_min + self.delta_chi2

    @property
    def weights(self) -> NDArray:
        """Likelihood weights ``exp(-(chi2 - chi2_min)/2)`` of the kept draws."""
        return np.exp(-0.5 * (self.chi2 - self.chi2_min))

    @property
    def fit_limit(self) -> float:
        """95 % point of chi2 for the data (``scipy.stats.chi2.ppf``, 2 degrees of freedom, 4
        with the two azimuths); ``chi2_min`` above it: the model does not fit."""
        import scipy.stats

        n_data = 2 if self.directions_deg is None else 4
        return float(scipy.stats.chi2.ppf(0.95, n_data))

    def curve_check(
        self, *, max_residual: float = 0.1, min_span_decades: float = 0.3
    ) -> CurveCheck:
        """Whether the accepted draws follow the Eq. 19 curve and spread along it
        (:class:`CurveCheck`; shared ground parameters only).

        Raises
        ------
        ConfigError
            Per foot (no single curve) or with fewer than three accepted draws (no curve).
        """
        acc = self.accepted
        n = int(acc.sum())
        if self.per_foot or self.trade_off is None or n < 2:
            raise ConfigError(
                "monte_carlo", "per foot" if self.per_foot else f"{n} accepted draws",
                "shared ground parameters with a fitted trade-off curve (>= 3 accepted draws)",
            )  # fmt: skip
        resid = self.trade_off.residual(self.kh_g[acc], self.c_g[acc])
        span = float(np.ptp(np.log10(self.kh_g[acc])))
        return CurveCheck(
            n, float(np.max(np.abs(resid))), span, SPAN_SHORTFALL * span / (n - 1), max_residual,
            min_span_decades,
        )  # fmt: skip

    def contains(self, chi2_value: float) -> bool:
        """Whether a parameter set with this chi2 lies in the acceptance region."""
        return chi2_value <= self.chi2_min + self.delta_chi2

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary (the same as :meth:`to_dict`)."""
        return self.to_dict()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: the run, the best draw, the accepted ranges, the Eq. 19 curve."""
        acc = self.accepted
        out: dict[str, Any] = {
            "data_hz": list(self.data_hz),
            "sigma_hz": self.sigma_hz,
            "n_draws": self.n_draws,
            "seed": self.seed,
            "per_foot": self.per_foot,
            "chi2_min": self.chi2_min,
            "delta_chi2": self.delta_chi2,
            "keep_chi2": self.keep_chi2,
            "best": {k: np.asarray(v).tolist() for k, v in self.best.items()},
            "n_accepted": int(acc.sum()),
            "n_accepted_ambiguous": int(self.ambiguous[acc].sum()),
            "best_ambiguous": self.best_ambiguous,
            "fits_data": bool(self.chi2_min <= self.fit_limit),
        }
        for name in ("kh_g", "c_g"):
            if acc.any():
                v = np.log10(getattr(self, name)[acc])
                out[f"accepted_log10_{name}_range"] = [float(np.min(v)), float(np.max(v))]
            else:  # every draw above keep_chi2
                out[f"accepted_log10_{name}_range"] = None
        if self.trade_off is not None:
            out["trade_off"] = self.trade_off.to_dict()
        if self.directions_deg is not None:
            out["directions_deg"] = list(self.directions_deg)
            out["sigma_direction_deg"] = self.sigma_direction_deg
        return out

    def format_text(self) -> str:
        """What the command line prints: the data, chi2_min and the accepted count, the best
        draw, the trade-off curve and the accepted kh_g span."""
        d = self.to_dict()
        directions = (
            ""
            if self.directions_deg is None
            else f", azimuths {self.directions_deg[0]:g}/{self.directions_deg[1]:g} "
            f"+- {self.sigma_direction_deg:g} deg"
        )
        lines = [
            f"{self.n_draws} draws, data {self.data_hz[0]:.2f}/{self.data_hz[1]:.2f} Hz, "
            f"sigma {self.sigma_hz} Hz{directions}: chi2_min = {self.chi2_min:.3g}, "
            + (
                f"{d['n_accepted']} accepted (chi2 <= chi2_min + {self.delta_chi2:.4g})"
                if d["n_accepted"]
                else f"no draw kept (each had chi2 above the keep limit of {self.keep_chi2:g})"
            )
        ]
        best = ", ".join(
            f"{k} = " + "/".join(f"{x:.3g}" for x in np.atleast_1d(v)) for k, v in self.best.items()
        )
        lines.append(f"best: {best}" + (" (an ambiguous pair)" if self.best_ambiguous else ""))
        if d["n_accepted_ambiguous"]:
            verb = "has" if d["n_accepted_ambiguous"] == 1 else "have"
            lines.append(
                f"{d['n_accepted_ambiguous']} of the {d['n_accepted']} accepted draws {verb} an "
                "ambiguous pair (a third horizontal resonance within a factor of 2 in share and "
                "peak): their chi2 compares the data with the rule's pair, one choice among "
                "the resonances a sensor would see (seislvl modes names the third)"
            )
        if self.trade_off is not None:
            lines.append(self.trade_off.format_text())
        misfit = "frequencies" if self.directions_deg is None else "frequencies and azimuths"
        if not d["fits_data"]:
            tail = (
                "the accepted draws are only the least bad of the drawn ranges, not an estimate"
                if d["n_accepted"]
                else "no draw comes near the data over the drawn ranges"
            )
            lines.append(
                f"the model does not fit these {misfit}: chi2_min {self.chi2_min:.3g} > "
                f"{self.fit_limit:.4g} (95 % of chi2 for the data); {tail}"
            )
        if d["accepted_log10_kh_g_range"] is not None:
            lo, hi = d["accepted_log10_kh_g_range"]
            tail = (
                "the data fix the curve, not the point on it"
                if self.trade_off is not None
                else "the data do not fix kh_g"
            )
            lines.append(f"accepted kh_g spans 10^{lo:.2f}-10^{hi:.2f} N/m: {tail}")
            if d["n_accepted"] < 20:
                lines.append(
                    f"only {d['n_accepted']} accepted draws: the region is sampled too thinly "
                    "to describe it (draw more)"
                )
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """Fig. 21: C_g against kh_g of the kept draws with the trade-off curve
        (:func:`seislvl.plotting.plot_trade_off`); per foot, every foot's kept draws in its
        own colour, the accepted ones filled.  Returns the :class:`~seislvl.canvas.Plot`."""
        if not self.per_foot:
            from seislvl.plotting import plot_trade_off

            return plot_trade_off(self, ax=ax)

        if ax is None:
            ax = new_figure((6.0, 4.5)).subplots()
        acc = self.accepted
        for foot, colour in enumerate(("tab:blue", "tab:orange", "tab:green")):
            kh, cg = self.kh_g[:, foot], self.c_g[:, foot]
            ax.scatter(kh[~acc], cg[~acc], s=2, color=colour, alpha=0.15)
            ax.scatter(kh[acc], cg[acc], s=4, color=colour, label=f"foot {foot + 1} accepted")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("kh_g [N/m]")
        ax.set_ylabel("C_g [N m/rad]")
        ax.set_title(f"per-foot Monte Carlo: {int(acc.sum())} accepted", fontsize="small")
        ax.legend(fontsize="x-small")
        return ax


def monte_carlo(
    config: LVLConfig,
    data_hz: Sequence[float],
    *,
    sigma_hz: float = SIGMA_FREQ_HZ,
    draws: int = MC_DRAWS,
    seed: int | None = 0,
    priors: Priors | None = None,
    per_foot: bool = False,
    chunk_size: int = 200_000,
    keep_chi2: float = KEEP_CHI2,
    progress: bool | None = None,
    dask: str | Any | None = None,
    directions_deg: Sequence[float] | None = None,
    sigma_direction_deg: float = SIGMA_DIRECTION_DEG,
) -> MonteCarloResult:
    """Invert the two horizontal resonance frequencies for the ground (Eq. 18, Fig. 21).

    Eq. 18 over both frequencies, the 95 % region and Eq. 19 (see the module docstring).

    Parameters
    ----------
    config : LVLConfig
        LVL configuration (mass, legs, ``kv_g`` unless ``priors.kv_g`` is set).
    data_hz : sequence of float
        The two measured horizontal resonance frequencies [Hz].
    sigma_hz : float, default 0.3
        Measurement uncertainty [Hz] (Sect. 3.4).
    draws : int, default 1000000
        Number of random parameter sets (the paper's one million, Sect. 5.1.2).
    seed : int or None, default 0
        Seed of the ``SeedSequence``; the same seed gives the same result with or without Dask.
    priors : Priors, optional
        Log-uniform ranges (defaults kh_g 1e4-1e7 N/m, C_g 1e2-1e6 N m/rad).
    per_foot : bool, default False
        Draw kh_g and C_g (and kv_g if ranged) independently for each foot (six unknowns).
    chunk_size : int, default 200000
        Draws per chunk; memory is about 200 bytes per draw of a chunk.
    keep_chi2 : float, default 50
        Draws above this chi2 are discarded (memory); acceptance is decided afterwards.
    progress : bool or None, optional
        Progress bar (tqdm); default: on when standard error is a terminal.
    dask : str or distributed.Client or None, optional
        ``None`` (in process), ``"local"`` (a ``LocalCluster``), a scheduler address or a client.
    directions_deg : sequence of float, optional
        Measured azimuths of the two modes (from +X, modulo 180) [deg], in the order of
        ``data_hz``; they add ``(difference / sigma_direction_deg)^2`` to chi2 and can break
        the symmetry between the feet of a per-foot inversion (Sect. 3.3.1).
    sigma_direction_deg : float, default 5
        Uncertainty of the azimuths [deg].

    Returns
    -------
    MonteCarloResult
        The kept draws, the best one, the acceptance region and the Eq. 19 curve.

    Raises
    ------
    ConfigError
        For invalid data, sigma, draws, chunk size, keep limit or azimuths, or a configuration the
        batched solver does not take (``kr_p`` not 0, infinite platform-leg stiffness).

    References
    ----------
    .. [1] Fayon, L. et al. (2018), Space Sci. Rev. 214:119 (Sect. 5.1.2, Eqs. 18-19).

    Examples
    --------
    >>> from seislvl import ground, preset_config
    >>> result = ground.monte_carlo(preset_config("fig13"), (45.4, 45.4), draws=2000)
    >>> result.chi2_min < result.fit_limit  # the model fits Table 1 row 1
    True
    """
    data = np.asarray(data_hz, dtype=float)
    if data.shape != (2,) or not np.all(np.isfinite(data)) or np.any(data <= 0):
        raise ConfigError("data_hz", data_hz, "two finite frequencies > 0")
    if not (math.isfinite(sigma_hz) and sigma_hz > 0):
        raise ConfigError("sigma_hz", sigma_hz, "> 0")
    if int(draws) < 1 or int(chunk_size) < 1:
        raise ConfigError("draws/chunk_size", (draws, chunk_size), ">= 1 each")
    if not keep_chi2 > 0:  # NaN or <= 0 would keep nothing without a word
        raise ConfigError("keep_chi2", keep_chi2, "> 0 (inf keeps every draw)")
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
    bar = progress_bar(
        total=draws, progress=progress, unit="draw", unit_scale=True, desc="Monte Carlo"
    )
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
    best_ambiguous = bool(parts[best_chunk]["best_ambiguous"][0])
    result = MonteCarloResult(
        data_hz=d,
        sigma_hz=float(sigma_hz),
        n_draws=draws,
        seed=seed,
        per_foot=per_foot,
        kh_g=cat["kh_g"],
        c_g=cat["c_g"],
        kv_g=cat["kv_g"],
        horizontal_frequencies_hz=cat["freq_hz"],
        chi2=cat["chi2"],
        chi2_min=chi2_min,
        best=best,
        directions_deg=dirs,
        sigma_direction_deg=None if dirs is None else float(sigma_direction_deg),
        ambiguous=cat["ambiguous"],
        best_ambiguous=best_ambiguous,
        keep_chi2=float(keep_chi2),
    )
    acc = result.accepted
    if not per_foot and acc.sum() >= 3:
        trade = fit_trade_off(result.kh_g[acc], result.c_g[acc], result.weights[acc])
        result = MonteCarloResult(**{**result.__dict__, "trade_off": trade})
    return result
