"""The ground's physical properties from the resonances: a joint Monte Carlo inversion of the
frequencies and their Q for Vs, Poisson's ratio (or Vp), density, the ground's damping and the
legs' Q, with priors (:mod:`seislvl.ground.ground_priors`).

Eq. 18's chi2, extended to the Q and to a sigma per datum:

    ``chi2 = sum_i ((f_i - F_i) / sigma_i)^2 + sum_i ((q_i - Q_i) / sigma_q,i)^2``

over the data given (a missing Q is left out, never set to zero), both sides sorted by
frequency.  The draws come from the priors, so a draw's posterior weight is its likelihood
``exp(-chi2 / 2)``.

Two stages.  (1) Every draw: the feet's static impedances (:mod:`seislvl.ground.foundation`;
proportional to ``G = rho Vs^2`` at a given Poisson's ratio, read from a table over nu) as the
springs of the certified batched forward model (:func:`~seislvl.ground.forward.
horizontal_frequencies`): the frequencies, about 0.1 % above the damped ones (the rocking
impedance softens with frequency).  (2) The draws within :data:`CANDIDATE_CHI2` of the best
stage-1 chi2, then every draw whose stage-1 chi2 alone is within :data:`CANDIDATE_CHI2` of the
best full chi2 (at most ``max_exact``, drawn at random if more, said): the damped pair on the
physical ground, its exact frequencies and Q, and the chi2 above.  On a half-space the pair
comes from the batched :func:`~seislvl.frequency.joint_forward.predict_pair`, compared with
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

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import ConfigError, SolverError
from seislvl.frequency.damped_modes import damped_modes
from seislvl.frequency.joint_data import JointData, joint_chi2
from seislvl.frequency.joint_forward import (
    check_against_damped_modes,
    pair_forward,
    predict_pair,
)
from seislvl.frequency.joint_summary import (
    QUANTILES,
    corner_plot,
    predictive_lines,
    predictive_quantiles,
    summarize,
)
from seislvl.ground.forward import forward_geometry, horizontal_frequencies
from seislvl.ground.foundation import static_foot_stiffness
from seislvl.ground.ground_priors import GroundPriors
from seislvl.ground.impedance import HalfSpace
from seislvl.ground.site import with_ground_fields

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from seislvl.model import LVLConfig

__all__ = [
    "CANDIDATE_CHI2",
    "MIN_ESS",
    "JointData",
    "JointResult",
    "joint_inversion",
]

#: Stage-1 draws within this chi2 of the best go to the exact stage (their weight beyond it
#: is below exp(-15) of the best's, with the ~0.1 % frequency offset of stage 1 allowed for).
CANDIDATE_CHI2 = 30.0
#: Fewest effective draws for which intervals are reported.
MIN_ESS = 50.0
#: Relative frequency difference (and ten times it for Q) between the batched forward model
#: and damped_modes, on the sample checked, above which the result is flagged.
CHECK_TOL = 1e-5
_GROUND = ("vs_m_s", "poisson", "density_kg_m3", "xi", "structure_q")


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
        return corner_plot(self.samples, self.priors.free, weights=self.weights, truth=truth,
                           log=self.priors.log_uniform, fig=fig)  # fmt: skip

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
        for name, q in self.summary.items():
            if q is None:
                lines.append(f"{name:14s} not reported (effective sample size below "
                             f"{MIN_ESS:g})")  # fmt: skip
                continue
            lines.append(f"{name:14s} median {q[2]:.4g}, 68 % {q[1]:.4g}-{q[3]:.4g}, "
                         f"95 % {q[0]:.4g}-{q[4]:.4g}")  # fmt: skip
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
        """The weighted posterior of Vs (histogram), its 68 % interval shaded; returns the
        Plot."""
        ax = new_figure((5.0, 3.4)).subplots() if ax is None else ax
        vs = self.samples["vs_m_s"]
        ax.hist(vs, bins=40, weights=self.weights, color="C0", alpha=0.7, label="posterior")
        q = self.summary.get("vs_m_s")
        if q is not None:
            ax.axvspan(q[1], q[3], color="C1", alpha=0.2, label="68 %")
            ax.axvline(q[2], color="C1", label="median")
        ax.set_xlabel("Vs [m/s]")
        ax.set_ylabel("weight")
        ax.legend(fontsize="small")
        return ax


def _static_springs(priors: GroundPriors, g: NDArray, nu: NDArray) -> tuple[NDArray, ...]:
    """(n, 3) horizontal, rocking and vertical static springs of each foot: ``G`` times the
    foot's stiffness per unit ``G``, interpolated over nu on a table of 401 values (the
    stiffnesses are smooth in nu: rational in the disk's, logarithmic in the cone's)."""
    grid = np.linspace(nu.min(), nu.max(), 401) if nu.max() > nu.min() else nu[:1]
    kh, kr, kv = (np.empty((g.size, 3)) for _ in range(3))
    base = priors.base
    for i in range(3):
        table = np.array([[s["horizontal"], s["rocking"], s["vertical"]] for s in (
            static_foot_stiffness(HalfSpace(1.0, 1.0, float(v)), base.foot(i),
                                  layer_depth_m=base.layer_depth_m[i]) for v in grid)])  # fmt: skip
        for out, col in ((kh, 0), (kr, 1), (kv, 2)):
            out[:, i] = g * (np.interp(nu, grid, table[:, col]) if grid.size > 1
                             else table[0, col])  # fmt: skip
    return kh, kr, kv


def _candidates(chi_1: NDArray, best: float, cap: int, rng: np.random.Generator,
                flags: list[str]) -> tuple[NDArray, int]:  # fmt: skip
    """The draws whose stage-1 chi2 is within :data:`CANDIDATE_CHI2` of ``best``, at most
    ``cap`` of them (at random, said in ``flags``)."""
    near = np.flatnonzero(chi_1 <= best + CANDIDATE_CHI2)
    if near.size <= cap:
        return near, int(near.size)
    note = (f"{near.size} draws were within chi2 {CANDIDATE_CHI2:g} of the best; {cap} of "
            "them, at random, were solved exactly")  # fmt: skip
    if note not in flags:
        flags.append(note)
    return np.sort(rng.choice(near, cap, replace=False)), int(near.size)


def _solve_batched(forward: Any, p: dict[str, NDArray], pick: NDArray) -> tuple[NDArray, ...]:
    pred = predict_pair(forward, **{k: p[k][pick] for k in _GROUND})
    return pred.freq_hz, pred.q, pred.azimuth_deg, pred.converged


def _solve_each(config: LVLConfig, priors: GroundPriors, p: dict[str, NDArray],
                pick: NDArray) -> tuple[NDArray, NDArray, NDArray]:  # fmt: skip
    f_ex, q_ex, az = (np.full((pick.size, 2), np.nan) for _ in range(3))
    for n, k in enumerate(pick):
        ground = with_ground_fields(priors.base, **{name: float(p[name][k]) for name in _GROUND})
        try:
            modes = damped_modes(config, ground, check=False).modes
        except SolverError:  # counted and left out, never a weight
            continue
        f_ex[n], q_ex[n] = [m.freq_hz for m in modes[:2]], [m.q for m in modes[:2]]
        az[n] = [m.azimuth_deg for m in modes[:2]]
    return f_ex, q_ex, az


def joint_inversion(
    config: LVLConfig,
    data: JointData,
    priors: GroundPriors,
    *,
    draws: int = 20_000,
    seed: int | None = 0,
    max_exact: int | None = None,
    check: bool = True,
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
        Stage-1 draws from the priors, 100 to 1e7.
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

    if not (isinstance(draws, int) and 100 <= draws <= 10_000_000):
        raise ConfigError("draws", draws, "an integer, 100 to 1e7")
    if max_exact is not None and not (isinstance(max_exact, int) and 10 <= max_exact <= 10**6):
        raise ConfigError("max_exact", max_exact, "an integer, 10 to 1e6, or None")
    rng = np.random.default_rng(seed)
    p = priors.draw(rng, draws)
    g = p["density_kg_m3"] * p["vs_m_s"] ** 2
    kh, kr, kv = _static_springs(priors, g, p["poisson"])
    f1 = horizontal_frequencies(forward_geometry(config), kh_g=kh, c_g=kr, kv_g=kv)
    chi_1 = joint_chi2(np.sort(f1, axis=1), None, data)
    flags: list[str] = []
    use_dir = data.azimuth_deg is not None and len(
        {(priors.base.foot(i), priors.base.layer_depth_m[i]) for i in range(3)}) > 1  # fmt: skip
    if data.azimuth_deg is not None and not use_dir:
        flags.append("directions not used: with the feet alike the model's horizontal pair "
                     "is degenerate and has no direction (Sect. 5.1)")  # fmt: skip
    batched = not any(math.isfinite(h) for h in priors.base.layer_depth_m)
    cap = max_exact if max_exact is not None else (100_000 if batched else 1500)
    pick, n_near = _candidates(chi_1, np.nanmin(chi_1), cap, rng, flags)
    if batched:
        forward = pair_forward(config, priors.base)
        f_ex, q_ex, az_ex, conv = _solve_batched(forward, p, pick)
        chi2 = joint_chi2(f_ex, q_ex, data, az_ex if use_dir else None)
        best = float(np.nanmin(chi2)) if np.isfinite(chi2).any() else math.inf
        # a draw whose frequencies alone are within CANDIDATE_CHI2 of the best full chi2
        # may still weigh (the first bound is on the best frequency chi2): take those too
        wider = np.flatnonzero(chi_1 <= best + CANDIDATE_CHI2) if math.isfinite(best) \
            else pick  # fmt: skip
        extra = np.setdiff1d(wider, pick)
        n_near = max(n_near, int(wider.size))
        if extra.size > cap - pick.size:
            extra = np.sort(rng.choice(extra, cap - pick.size, replace=False))
            flags.append(
                f"{wider.size} draws could weigh (their frequency chi2 within "
                f"{CANDIDATE_CHI2:g} of the best chi2); {cap} of them were solved"
            )
        if extra.size:
            more = _solve_batched(forward, p, extra)
            pick = np.concatenate([pick, extra])
            f_ex, q_ex, az_ex = (
                np.vstack([x, y]) for x, y in zip((f_ex, q_ex, az_ex), more[:3], strict=True)
            )
            conv = np.r_[conv, more[3]]
            chi2 = joint_chi2(f_ex, q_ex, data, az_ex if use_dir else None)
        order = np.argsort(np.where(np.isfinite(chi2), chi2, np.inf))
        sample = np.unique(np.r_[order[:4], rng.choice(pick.size, min(4, pick.size), False)])
        sample = sample[conv[sample]] if check else sample[:0]
        if not check:
            flags.append("the batched pair was not compared with damped_modes (check=False)")
        checked = check_against_damped_modes(forward, p, pick[sample]) if sample.size else None
        if checked is not None and (checked["max_rel_freq"] > CHECK_TOL
                                    or checked["max_rel_q"] > 10 * CHECK_TOL):  # fmt: skip
            flags.append(f"the batched forward model differs from damped_modes by "
                         f"{checked['max_rel_freq']:.2g} (frequency) and "
                         f"{checked['max_rel_q']:.2g} (Q) on {checked['n']} draws: not "
                         "certified")  # fmt: skip
    else:
        flags.append("a layered ground: each candidate solved with damped_modes (about 6 ms)")
        f_ex, q_ex, az_ex = _solve_each(config, priors, p, pick)
        chi2 = joint_chi2(f_ex, q_ex, data, az_ex if use_dir else None)
        checked = None
    failed = ~np.isfinite(chi2)
    if failed.all():
        raise SolverError("joint inversion: no candidate draw could be solved exactly")
    if failed.any():
        flags.append(f"{int(failed.sum())} of the {pick.size} candidates had no damped pair "
                     "(their iteration did not converge): left out")  # fmt: skip
        chi2 = np.where(failed, np.inf, chi2)
    w = np.exp(-(chi2 - chi2.min()) / 2)
    w = w / w.sum()
    ess = float(1.0 / np.sum(w**2))
    samples = {name: p[name][pick] for name in (*priors.free, "poisson")}
    samples["G_pa"] = g[pick]
    names = (*dict.fromkeys((*priors.free, "poisson")), "G_pa")
    summary, prior_width, statements = summarize(
        samples, w, {**p, "G_pa": g}, names, report=ess >= MIN_ESS
    )
    if ess < MIN_ESS:
        flags.append(f"effective sample size {ess:.0f} below {MIN_ESS:g}: no interval is "
                     "reported; draw more")  # fmt: skip
    n_data = len(data.freq_hz) + (0 if data.q is None else int(np.isfinite(data.q).sum()))
    if chi2.min() > chi2_dist.ppf(0.999, n_data):
        flags.append(f"the best draw's chi2 {chi2.min():.3g} for {n_data} data is beyond "
                     "their 99.9 % point: the priors do not reach the data, and the "
                     "intervals describe the priors' edge, not the ground")  # fmt: skip
    b = int(np.argmin(chi2))
    best = {name: float(p[name][pick[b]]) for name in (*priors.free, "poisson")}
    best.update(chi2=float(chi2[b]), freq_hz=f_ex[b].tolist(), q=q_ex[b].tolist())
    return JointResult(data, priors, samples, chi2, w, ess, summary, prior_width,
                       tuple(statements), best, draws, n_near, tuple(flags), checked, f_ex,
                       q_ex)  # fmt: skip
