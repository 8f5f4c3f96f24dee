"""The ground's physical properties from the resonances: a joint Monte Carlo inversion of the
frequencies and their Q for Vs, Poisson's ratio (or Vp), density, the ground's damping and the
legs' Q, with priors (:mod:`seislvl.ground.ground_priors`).

Eq. 18's chi2, extended to the Q and the directions with a sigma per datum
(:func:`~seislvl.frequency.joint_data.joint_chi2`: a missing datum is left out, never set to
zero, and which datum is which mode is not assumed).  The draws come from the priors, so a
draw's posterior weight is its likelihood ``exp(-chi2 / 2)``.

The draws stream through in chunks of :data:`CHUNK_DRAWS`, each with its own child of the
seed's ``SeedSequence`` and both stages of its own (:func:`~seislvl.frequency.joint_chunks.
joint_chunk`), in this process or on Dask with the same result.  (1) Every draw: the feet's
static impedances (:mod:`seislvl.ground.foundation`; proportional to ``G = rho Vs^2`` at a
given Poisson's ratio, read from a table over nu) as the springs of the certified batched
forward model (:func:`~seislvl.ground.forward.horizontal_frequencies`): the frequencies,
about 0.1 % above the damped ones (the rocking impedance softens with frequency).  (2) The
draws within :data:`CANDIDATE_CHI2` of the chunk's best stage-1 chi2, then every draw whose
stage-1 chi2 alone is within it of the chunk's best full chi2 (at most a share of
``max_exact``, drawn at random if more, each solved draw then standing for its share of those
left out, said): the damped pair on the physical ground, its frequencies, Q and directions,
and the chi2 above.  On a half-space the pair comes from the batched
:func:`~seislvl.frequency.joint_forward.predict_pair`, compared with
:func:`~seislvl.frequency.damped_modes.damped_modes` on eight of the draws (a difference above
:data:`CHECK_TOL` is flagged); on a layer each draw is solved by damped_modes.  The summaries
are weighted quantiles of these.

Convergence: the effective sample size of the weights, ``(sum w)^2 / sum w^2``; below
:data:`MIN_ESS` no interval is reported (more draws are needed, or the MCMC of
:mod:`seislvl.frequency.joint_mcmc`).  Identifiability
(:func:`~seislvl.frequency.joint_summary.summarize`): each parameter's posterior 68 % width
against its prior's; below half of it the data constrain the parameter, and the text says by
how much.  The static springs depend on ``G`` and nu only, so Vs and density trade off along
``rho Vs^2`` unless the radiation (``rho Vs``) and the Q separate them: their weighted
correlation is stated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray
from scipy.stats import chi2 as chi2_dist

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import ConfigError, SolverError
from seislvl.frequency.joint_chunks import CANDIDATE_CHI2, chunk_setup, joint_chunk
from seislvl.frequency.joint_data import JointData, directions_used
from seislvl.frequency.joint_forward import (
    check_against_damped_modes,
    check_flag,
    pair_forward,
)
from seislvl.frequency.joint_summary import (
    QUANTILES,
    corner_plot,
    predictive_lines,
    predictive_quantiles,
    summarize,
    summary_lines,
    vs_posterior_plot,
)
from seislvl.ground.forward import forward_geometry
from seislvl.ground.ground_priors import GroundPriors, range_flags, shear_modulus
from seislvl.progress import progress_bar

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from seislvl.model import LVLConfig

__all__ = [
    "CANDIDATE_CHI2",
    "MIN_ESS",
    "JointData",
    "JointResult",
    "joint_inversion",
    "joint_result",
]

#: Fewest effective draws for which intervals are reported.
MIN_ESS = 50.0
#: Draws per chunk of the Monte Carlo.
CHUNK_DRAWS = 100_000
#: Draws of the priors for their widths.
PRIOR_WIDTH_DRAWS = 20_000


@dataclass(frozen=True)
class JointResult:
    """A joint inversion (:func:`joint_inversion`).

    Attributes
    ----------
    data, priors
        What was inverted, and with which priors.
    samples
        Parameter -> (n_exact,) values of the exactly evaluated draws (and ``G_pa``).
    chi2, weights
        (n_exact,) their chi2 and normalised weights.
    ess
        Effective sample size of the weights.
    summary
        Parameter -> quantiles 2.5, 16, 50, 84, 97.5 % (``None`` below :data:`MIN_ESS`).
    prior_width
        Parameter -> the prior's 68 % width (84th less 16th percentile).
    statements
        The identifiability statement, one sentence per parameter, and the trade-off.
    best
        The best draw: its parameters, frequencies [Hz] and Q.
    n_draws, n_candidates
        Stage-1 draws, and how many were within :data:`CANDIDATE_CHI2`.
    flags
        What limits the result.
    predicted_hz, predicted_q
        (n_exact, 2) each exactly solved draw's frequencies and Q.
    check
        The batched forward model against damped_modes on a sample of the candidates (the
        best four and four at random): their number and largest relative differences of
        frequency and Q; ``None`` on a layered ground (every candidate solved by
        damped_modes).
    """

    data: JointData
    priors: GroundPriors
    samples: dict[str, NDArray[np.float64]]
    chi2: NDArray[np.float64]
    weights: NDArray[np.float64]
    ess: float
    summary: dict[str, tuple[float, ...] | None]
    prior_width: dict[str, float]
    statements: tuple[str, ...]
    best: dict[str, Any]
    n_draws: int
    n_candidates: int
    flags: tuple[str, ...]
    check: dict[str, Any] | None = None
    predicted_hz: NDArray[np.float64] | None = None
    predicted_q: NDArray[np.float64] | None = None

    def predictive(self) -> dict[str, list[tuple[float, ...]]]:
        """The posterior-predictive quantiles (:data:`~seislvl.frequency.joint_summary.
        QUANTILES`) of the two frequencies and their Q, to set against the data."""
        return predictive_quantiles(self.predicted_hz, self.predicted_q, self.weights)

    def corner(self, *, truth: dict[str, float] | None = None, fig: Any = None) -> Plot:
        """The corner plot of the free parameters (:func:`~seislvl.frequency.joint_summary.
        corner_plot`), weighted."""
        return corner_plot(self.samples, self.priors.columns(self.priors.free),
                           weights=self.weights, truth=truth,
                           log=self.priors.columns(self.priors.log_uniform), fig=fig)  # fmt: skip

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (the samples are left out: ``samples`` holds them)."""
        return {
            "data": self.data.to_dict(),
            "priors": {"name": self.priors.name, "source": self.priors.source,
                       "lines": self.priors.describe()},
            "ess": self.ess,
            "summary": {k: None if v is None else list(v) for k, v in self.summary.items()},
            "quantiles": list(QUANTILES),
            "prior_width_68": self.prior_width,
            "statements": list(self.statements),
            "best": self.best,
            "n_draws": self.n_draws,
            "n_candidates": self.n_candidates,
            "n_exact": int(self.chi2.size),
            "check": self.check,
            "predictive": None if self.predicted_hz is None or self.ess < MIN_ESS
            else self.predictive(),
            "flags": list(self.flags),
        }  # fmt: skip

    def format_text(self) -> str:
        """The data, the priors, each parameter's median and intervals, the statements."""
        d = self.data
        lines = [f"joint inversion of f = {', '.join(f'{f:g}' for f in d.freq_hz)} Hz "
                 f"(sigma {', '.join(f'{s:g}' for s in d.sigma_hz)})"
                 + ("" if d.q is None else f" and Q = {', '.join(f'{q:g}' for q in d.q)}")
                 + f"; priors {self.priors.name}: {self.priors.source}"]  # fmt: skip
        lines += [f"  {line}" for line in self.priors.describe()]
        lines.append(f"{self.n_draws} draws, {self.n_candidates} within chi2 "
                     f"{CANDIDATE_CHI2:g} of the best, {self.chi2.size} solved exactly; "
                     f"effective sample size {self.ess:.0f}")  # fmt: skip
        lines += summary_lines(self.summary, f"effective sample size below {MIN_ESS:g}")
        if self.predicted_hz is not None and self.ess >= MIN_ESS:
            lines += predictive_lines(self.predictive(), self.data)
        b = self.best
        lines.append(f"best: chi2 {b['chi2']:.3g}, f {', '.join(f'{x:.4g}' for x in b['freq_hz'])}"
                     f" Hz, Q {', '.join(f'{x:.3g}' for x in b['q'])}")  # fmt: skip
        lines += list(self.statements)
        lines += [f"note: {f}" for f in self.flags]
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The posterior of Vs (histogram; per foot where Vs was drawn per foot), its 68 %
        interval shaded; returns the Plot."""
        return vs_posterior_plot(ax, self.samples, self.weights, self.summary)


def _run_chunks(setup: Any, seeds: list, sizes: list[int], caps: list[int], dask: Any,
                progress: bool | None) -> list[dict[str, Any]]:  # fmt: skip
    """Every chunk, in this process or on Dask, in submission order (the same result)."""
    bar = progress_bar(total=sum(sizes), progress=progress, unit="draw", unit_scale=True,
                       desc="joint Monte Carlo")  # fmt: skip
    parts: list[dict[str, Any]] = []
    if dask is None:
        for s, n, c in zip(seeds, sizes, caps, strict=True):
            parts.append(joint_chunk(setup, s, n, c))
            bar.update(n)
    else:
        from seislvl.scale import dask_client

        with dask_client(dask) as client:
            from distributed import as_completed

            shared = client.scatter(setup, broadcast=True)
            futures = client.map(joint_chunk, [shared] * len(sizes), seeds, sizes, caps,
                                 pure=False)  # fmt: skip
            size_of = {fut.key: n for fut, n in zip(futures, sizes, strict=True)}
            for fut in as_completed(futures):
                bar.update(size_of[fut.key])
            parts = client.gather(futures)
    bar.close()
    return parts


def joint_inversion(
    config: LVLConfig,
    data: JointData,
    priors: GroundPriors,
    *,
    draws: int = 20_000,
    seed: int | None = 0,
    max_exact: int | None = None,
    check: bool = True,
    dask: str | Any | None = None,
    progress: bool | None = None,
) -> JointResult:
    """Invert the resonances for the ground's physical properties (module docstring).

    Parameters
    ----------
    config : LVLConfig
        The LVL (its springs and q are replaced by the drawn grounds).
    data : JointData
        The frequencies, and optionally their Q, with their uncertainties.
    priors : GroundPriors
        The priors (:data:`seislvl.ground.ground_priors.PRIOR_PRESETS` or a TOML file).
    draws : int, keyword-only, default 20000
        Draws from the priors, 100 to 1e9, in chunks of :data:`CHUNK_DRAWS` (each with its
        own child of the seed's ``SeedSequence``; the memory is that of a chunk and of the
        draws solved).
    seed : int or None, keyword-only, default 0
        Seed of the draws; the same seed gives the same result.
    max_exact : int or None, keyword-only
        Most draws solved on the physical ground, 10 to 1e6; default 100000 on a half-space
        (the batched :func:`~seislvl.frequency.joint_forward.predict_pair`, about 0.2 ms
        each) and 1500 on a layer (:func:`~seislvl.frequency.damped_modes.damped_modes`,
        about 6 ms each).
    check : bool, keyword-only, default True
        Compare the batched pair with damped_modes on eight candidates (about 50 ms); off,
        the result says it was not checked.
    dask : str or distributed.Client or None, keyword-only
        Run the chunks on Dask: ``"local"``, ``"local:N"`` or a scheduler's address
        (:func:`seislvl.scale.dask_client`); the same draws as in this process, their chi2
        within 1e-10 (a worker's linear algebra may sum in another order).
    progress : bool or None, keyword-only
        Progress bar over the draws; default: on when standard error is a terminal.

    Returns
    -------
    JointResult

    Raises
    ------
    ConfigError
        For invalid counts, or a configuration the batched forward model does not take.
    SolverError
        If no candidate draw can be solved exactly (those that cannot are left out and
        counted in the flags).
    """

    if not (isinstance(draws, int) and 100 <= draws <= 10**9):
        raise ConfigError("draws", draws, "an integer, 100 to 1e9")
    if max_exact is not None and not (isinstance(max_exact, int) and 10 <= max_exact <= 10**6):
        raise ConfigError("max_exact", max_exact, "an integer, 10 to 1e6, or None")
    use_dir, flags = directions_used(data, priors)
    flags += range_flags(priors)
    setup = chunk_setup(config, forward_geometry(config), data, priors, use_dir)
    cap = max_exact if max_exact is not None else (100_000 if setup.batched else 1500)
    sizes = [min(CHUNK_DRAWS, draws - k) for k in range(0, draws, CHUNK_DRAWS)]
    children = np.random.SeedSequence(seed).spawn(len(sizes) + 1)
    caps = [max(1, math.ceil(cap * n / draws)) for n in sizes]
    parts = _run_chunks(setup, children[:-1], sizes, caps, dask, progress)
    cat = {
        k: np.concatenate([c[k] for c in parts])
        for k in ("chi2", "f", "q", "az", "converged", "exact", "stands_for")
    }
    params = {k: np.concatenate([c["params"][k] for c in parts]) for k in parts[0]["params"]}
    chi2, f_ex, q_ex = cat["chi2"], cat["f"], cat["q"]
    n_near, n_solved = sum(c["n_near"] for c in parts), int(chi2.size)
    if n_solved < n_near:
        flags.append(f"{n_near} draws could weigh (their frequency chi2 within "
                     f"{CANDIDATE_CHI2:g} of the best); {n_solved} of them, at random, were "
                     "solved, each standing for its share")  # fmt: skip
    checked = None
    n_exact = int(cat["exact"].sum())
    if setup.batched and n_exact:
        flags.append(f"{n_exact} of the {n_solved} draws solved were not certified by the "
                     "batched pair (its modes mixing with a third one) and were solved by "
                     "damped_modes")  # fmt: skip
    if not setup.batched:
        flags.append("a layered ground: each candidate solved with damped_modes, one by one")
    elif check:
        rng = np.random.default_rng(children[-1])
        order = np.argsort(np.where(np.isfinite(chi2), chi2, np.inf))
        sample = np.unique(np.r_[order[:4], rng.choice(chi2.size, min(4, chi2.size), False)])
        sample = sample[cat["converged"][sample] & ~cat["exact"][sample]]
        if sample.size:
            checked = check_against_damped_modes(pair_forward(config, priors.base), params,
                                                 sample)  # fmt: skip
        flags += check_flag(checked)
    else:
        flags.append("the batched pair was not compared with damped_modes (check=False)")
    return joint_result(data, priors, params, chi2, f_ex, q_ex, cat["stands_for"],
                        n_draws=draws, n_near=n_near, flags=flags, check=checked,
                        seed=children[-1])  # fmt: skip


def joint_result(data: JointData, priors: GroundPriors, params: dict[str, NDArray],
                 chi2: NDArray, f_ex: NDArray, q_ex: NDArray, stands_for: NDArray, *,
                 n_draws: int, n_near: int, flags: list[str], check: dict[str, Any] | None,
                 seed: Any) -> JointResult:  # fmt: skip
    """The :class:`JointResult` of draws solved exactly: ``params`` (parameter -> values,
    with ``G_pa``), their ``chi2``, frequencies ``f_ex`` and Q ``q_ex`` (n, 2), each
    standing for ``stands_for`` draws; the weights ``exp(-chi2 / 2)``, the effective sample
    size, the summaries and statements against the priors (drawn from ``seed``), the best
    draw and the flags (a draw without a solution is left out and counted).

    Raises
    ------
    SolverError
        If no draw could be solved.
    """
    flags = list(flags)
    failed = ~np.isfinite(chi2)
    if failed.all():
        raise SolverError("joint inversion: no candidate draw could be solved exactly")
    if failed.any():
        flags.append(f"{int(failed.sum())} of the {chi2.size} candidates had no damped pair "
                     "(their iteration did not converge): left out")  # fmt: skip
        chi2 = np.where(failed, np.inf, chi2)
    w = np.exp(-(chi2 - chi2.min()) / 2) * stands_for
    w = w / w.sum()
    ess = float(1.0 / np.sum(w**2))
    samples = priors.flatten({name: params[name] for name in (*priors.free, "poisson", "G_pa")})
    names = priors.columns((*dict.fromkeys((*priors.free, "poisson")), "G_pa"))
    prior = priors.draw(np.random.default_rng(seed), PRIOR_WIDTH_DRAWS)
    prior = priors.flatten({**prior, "G_pa": shear_modulus(prior)})
    summary, prior_width, statements = summarize(samples, w, prior, names, report=ess >= MIN_ESS)
    if ess < MIN_ESS:
        flags.append(f"effective sample size {ess:.0f} below {MIN_ESS:g}: no interval is "
                     "reported; draw more")  # fmt: skip
    n_data = len(data.freq_hz) + (0 if data.q is None else int(np.isfinite(data.q).sum()))
    if chi2.min() > chi2_dist.ppf(0.999, n_data):
        flags.append(f"the best draw's chi2 {chi2.min():.3g} for {n_data} data is beyond "
                     "their 99.9 % point: the priors do not reach the data, and the "
                     "intervals describe the priors' edge, not the ground")  # fmt: skip
    b = int(np.argmin(chi2))
    best = {name: float(samples[name][b]) for name in names if name in samples}
    best.update(chi2=float(chi2[b]), freq_hz=f_ex[b].tolist(), q=q_ex[b].tolist())
    return JointResult(data, priors, samples, chi2, w, ess, summary, prior_width,
                       tuple(statements), best, n_draws, n_near, tuple(flags), check, f_ex,
                       q_ex)  # fmt: skip
