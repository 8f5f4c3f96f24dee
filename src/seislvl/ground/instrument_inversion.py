"""The Monte Carlo inversion of Sect. 5.1.2 (Eq. 18, Fig. 21) for a described instrument
(:mod:`seislvl.model.instrument`): the ground springs of any seismometer on any stand from its
two horizontal resonances.

The batched forward model (:mod:`seislvl.ground.forward`) is specialised to the LVL's three
legs; a description is solved draw by draw by the general path instead, the assembler and
its modes (:func:`seislvl.model.instrument_modes.instrument_modes`) with the generalised pair
rule on the body named ``platform`` (``InstrumentModes.horizontal_resonances``), a few
milliseconds per draw.  The drawn springs are shared by every link to the ground: ``kh_g``
is the ``k_h`` of each point link to the ground, ``C_g`` the tilt stiffness (``k_rx`` and
``k_ry``) of each tilt link to the ground, and ``kv_g`` (where its prior is given) each point
link's ``k_v``; without a ``kv_g`` prior the links keep their own ``k_v``, which must then be
one value.  The draws are those of :func:`seislvl.ground.monte_carlo.monte_carlo` for the same
seed (one chunk of :data:`CHUNK_DRAWS`), so on the described LVL the two inversions see the
same draws and agree draw for draw (tested), one through the batched kernel and one through
the assembler.  A draw whose pair the rule cannot name is never accepted and is counted.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot
from seislvl.defaults import INSTRUMENT_DRAWS, INSTRUMENT_MCMC_STEPS, SIGMA_FREQ_HZ
from seislvl.errors import ConfigError, SeislvlError
from seislvl.ground.inversion import DELTA_CHI2_95, Priors, chi2, fit_trade_off
from seislvl.ground.mcmc import MCMCResult, mcmc
from seislvl.ground.monte_carlo import KEEP_CHI2, MonteCarloResult, draw_springs
from seislvl.model.instrument import GROUND, Instrument, PointLink, TiltLink
from seislvl.model.instrument_modes import instrument_modes
from seislvl.progress import progress_bar

__all__ = [
    "CHUNK_DRAWS",
    "EDGE_SHARE",
    "INSTRUMENT_DRAWS",
    "INSTRUMENT_MCMC_STEPS",
    "PRIOR_SPAN",
    "InstrumentInversion",
    "instrument_mcmc",
    "instrument_monte_carlo",
    "instrument_priors",
]

#: The chunk size of the draws' seeding, that of :func:`seislvl.ground.monte_carlo.monte_carlo`.
CHUNK_DRAWS = 200_000


def _ground_links(instrument: Instrument) -> tuple[list[int], list[int]]:
    point = [i for i, k in enumerate(instrument.links)
             if isinstance(k, PointLink) and GROUND in (k.a, k.b)]  # fmt: skip
    tilt = [i for i, k in enumerate(instrument.links)
            if isinstance(k, TiltLink) and GROUND in (k.a, k.b)]  # fmt: skip
    if not point:
        raise ConfigError("instrument", instrument.name, "a description with point links to "
                          "the ground (the springs the inversion draws)")  # fmt: skip
    return point, tilt


def _with_springs(instrument: Instrument, point: list[int], tilt: list[int], kh: float,
                  c: float, kv: float | None) -> Instrument:  # fmt: skip
    links = list(instrument.links)
    for i in point:
        links[i] = dataclasses.replace(links[i], k_h=kh, k_v=links[i].k_v if kv is None else kv)
    for i in tilt:
        links[i] = dataclasses.replace(links[i], k_rx=c, k_ry=c)
    return dataclasses.replace(instrument, links=tuple(links))


def _pair(instrument: Instrument, platform: str) -> tuple[NDArray, bool] | None:
    try:
        modes = instrument_modes(instrument)
        pair = modes.horizontal_resonances(platform)
    except SeislvlError:
        return None
    return np.sort(modes.frequencies_hz[list(pair.indices)]), bool(pair.ambiguous)


#: The default prior of each drawn spring: this factor below and above the description's own
#: value (four decades, as the LVL's default kh_g prior spans three and C_g's four).
PRIOR_SPAN = 100.0
#: The share of a prior's log-width at either end where accepted draws are flagged: the data
#: may want values the prior leaves out.
EDGE_SHARE = 0.02


def instrument_priors(instrument: Instrument, *, kh_g: tuple[float, float] | None = None,
                      c_g: tuple[float, float] | None = None,
                      kv_g: tuple[float, float] | None = None) -> Priors:  # fmt: skip
    """Priors for :func:`instrument_monte_carlo`: the ranges given, and for kh_g and C_g not
    given, :data:`PRIOR_SPAN` below and above the description's own value (the geometric
    mean over its links to the ground; the LVL's default range where that value is 0 or
    infinite, or where it has no tilt link to the ground).

    Raises
    ------
    ConfigError
        For a description without point links to the ground, or a range that is not
        ``0 < min < max < inf``.
    """
    point, tilt = _ground_links(instrument)
    base = Priors()

    def around(values: list[float], default: tuple[float, float]) -> tuple[float, float]:
        good = [v for v in values if 0 < v < math.inf]
        if not good or len(good) != len(values):
            return default
        mid = math.exp(sum(math.log(v) for v in good) / len(good))
        return (mid / PRIOR_SPAN, mid * PRIOR_SPAN)

    own_kh = [instrument.links[i].k_h for i in point]
    own_c = [instrument.links[i].k_rx for i in tilt]
    c_default = around(own_c, base.c_g) if tilt else base.c_g
    return Priors(kh_g=kh_g or around(own_kh, base.kh_g), c_g=c_g or c_default, kv_g=kv_g)


def _edge_flags(result: MonteCarloResult, priors: Priors) -> tuple[str, ...]:
    acc = result.accepted
    if not acc.any():
        return ()
    out = []
    for name, values, (lo, hi) in (("kh_g", result.kh_g[acc], priors.kh_g),
                                   ("C_g", result.c_g[acc], priors.c_g)):  # fmt: skip
        width = math.log(hi / lo)
        low = math.log(values.min() / lo) <= EDGE_SHARE * width
        high = math.log(hi / values.max()) <= EDGE_SHARE * width
        for hit, end, value in ((low, "low", lo), (high, "high", hi)):
            if hit:
                out.append(f"accepted {name} draws reach the prior's {end} end ({value:.3g}): "
                           "the data may want values the prior leaves out (widen it)")  # fmt: skip
    return tuple(out)


def _pairs(instrument: Instrument, kh: NDArray, cg: NDArray, kv: NDArray | None,
           platform: str, bar: Any = None) -> tuple[NDArray, NDArray]:  # fmt: skip
    """(N, 2) each draw's pair [Hz] (``inf`` where the rule names none) and (N,) whether it
    is ambiguous."""
    point, tilt = _ground_links(instrument)
    freq = np.full((kh.size, 2), np.inf)
    ambiguous = np.zeros(kh.size, dtype=bool)
    for j in range(kh.size):
        got = _pair(_with_springs(instrument, point, tilt, float(kh[j]), float(cg[j]),
                                  None if kv is None else float(kv[j])), platform)  # fmt: skip
        if got is not None:
            freq[j], ambiguous[j] = got
        if bar is not None:
            bar.update(1)
    return freq, ambiguous


def instrument_mcmc(
    instrument: Instrument,
    data_hz: Sequence[float],
    *,
    sigma_hz: float = SIGMA_FREQ_HZ,
    priors: Priors | None = None,
    n_walkers: int = 16,
    n_steps: int = INSTRUMENT_MCMC_STEPS,
    burn: int | None = None,
    thin: int = 5,
    seed: int | None = 0,
    platform: str = "platform",
    progress: bool | None = None,
) -> MCMCResult:
    """The emcee posterior of (log10 kh_g, log10 C_g) of a described instrument's links to
    the ground (:func:`seislvl.ground.mcmc.mcmc` with the general solver per sample; the
    springs as :func:`instrument_monte_carlo` draws them, kv_g the description's own).

    ``burn`` defaults to a third of ``n_steps``; the other parameters are those of
    :func:`seislvl.ground.mcmc.mcmc` (``priors`` default :func:`instrument_priors`).  The
    result says whether the chain is long enough (:attr:`MCMCResult.converged`).

    Raises
    ------
    ConfigError
        As :func:`seislvl.ground.mcmc.mcmc`, and for a description without point links to
        the ground or a ``platform`` that is not one of its bodies.
    """
    if platform not in {b.name for b in instrument.bodies}:
        raise ConfigError("platform", platform, f"one of {[b.name for b in instrument.bodies]}")
    priors = instrument_priors(instrument) if priors is None else priors
    if priors.kv_g is not None:
        raise ConfigError("prior kv_g", priors.kv_g, "none: the sampler draws kh_g and C_g "
                          "(kv_g stays the description's own)")  # fmt: skip

    def forward(kh: NDArray, cg: NDArray) -> NDArray:
        return _pairs(instrument, kh, cg, None, platform)[0]

    return mcmc(None, data_hz, sigma_hz=sigma_hz, priors=priors, n_walkers=n_walkers,
                n_steps=n_steps, burn=n_steps // 3 if burn is None else burn, thin=thin,
                seed=seed, progress=progress, forward=forward)  # fmt: skip


@dataclass(frozen=True)
class InstrumentInversion:
    """A described instrument's Monte Carlo inversion.

    Attributes
    ----------
    instrument
        The description's name.
    result
        The inversion (:class:`~seislvl.ground.monte_carlo.MonteCarloResult`: the kept
        draws, the best, the acceptance region, Eq. 19's curve).
    n_point_links, n_tilt_links
        How many links to the ground carry the drawn springs.
    n_unpaired
        Draws whose pair the rule could not name (never accepted).
    priors
        The priors drawn from (:func:`instrument_priors`).
    flags
        Accepted draws at a prior's end (:data:`EDGE_SHARE`).
    """

    instrument: str
    result: MonteCarloResult
    n_point_links: int
    n_tilt_links: int
    n_unpaired: int
    priors: Priors = field(default_factory=Priors)
    flags: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: the inversion's, with the instrument and its links."""
        return {"instrument": self.instrument, "n_point_links": self.n_point_links,
                "n_tilt_links": self.n_tilt_links, "n_unpaired": self.n_unpaired,
                "priors": {"kh_g": list(self.priors.kh_g), "c_g": list(self.priors.c_g),
                           "kv_g": None if self.priors.kv_g is None
                           else list(self.priors.kv_g)},
                "prior_flags": list(self.flags), **self.result.to_dict()}  # fmt: skip

    def format_text(self) -> str:
        """The instrument, its drawn links, the unpaired draws, then the inversion's text."""
        head = (
            f"instrument {self.instrument}: kh_g on {self.n_point_links} point links to "
            f"the ground, C_g on {self.n_tilt_links} tilt links; {self.n_unpaired} of "
            f"{self.result.n_draws} draws without a nameable pair (never accepted)"
        )
        (kh0, kh1), (c0, c1) = self.priors.kh_g, self.priors.c_g
        prior = f"priors: kh_g {kh0:.3g}-{kh1:.3g} N/m, C_g {c0:.3g}-{c1:.3g} N m/rad (log-uniform)"
        notes = [f"note: {f}" for f in self.flags]
        return "\n".join([head, prior, self.result.format_text(), *notes])

    def __str__(self) -> str:
        return self.format_text()

    def plot(self, ax: Any = None) -> Plot:
        """Fig. 21's plane for this instrument (:meth:`MonteCarloResult.plot`)."""
        return self.result.plot(ax=ax)


def instrument_monte_carlo(
    instrument: Instrument,
    data_hz: Sequence[float],
    *,
    sigma_hz: float = SIGMA_FREQ_HZ,
    draws: int = INSTRUMENT_DRAWS,
    seed: int | None = 0,
    priors: Priors | None = None,
    platform: str = "platform",
    keep_chi2: float = KEEP_CHI2,
    progress: bool | None = None,
) -> InstrumentInversion:
    """Invert two horizontal resonances for the ground springs of ``instrument`` (module
    docstring; Eq. 18 and Fig. 21 as :func:`seislvl.ground.monte_carlo.monte_carlo`).

    Parameters
    ----------
    instrument : Instrument
        The description; its links to the ground carry the drawn springs.
    data_hz : sequence of float
        The two measured horizontal resonances [Hz].
    sigma_hz : float, default 0.3
        Their uncertainty [Hz] (Sect. 3.4).
    draws : int, default 3000
        Log-uniform draws of the priors.
    seed : int or None, default 0
        Seed of the ``SeedSequence`` (the same draws as ``monte_carlo``'s for that seed).
    priors : Priors, optional
        kh_g, C_g (and kv_g) ranges; default :func:`instrument_priors` (a hundred times
        below and above the description's own springs).
    platform : str, default "platform"
        The body whose pair is compared with the data.
    keep_chi2 : float, default 50
        Draws above this chi2 are not kept.
    progress : bool or None, optional
        Progress bar (tqdm); default on when standard error is a terminal.

    Returns
    -------
    InstrumentInversion

    Raises
    ------
    ConfigError
        For bad data, sigma or draws; a description without point links to the ground, or
        whose ground links differ in ``k_v`` without a ``kv_g`` prior; a ``platform`` that is
        not one of its bodies.
    """
    data = np.asarray(data_hz, dtype=float)
    if data.shape != (2,) or not np.all(np.isfinite(data)) or np.any(data <= 0):
        raise ConfigError("data_hz", data_hz, "two finite frequencies > 0")
    if not (math.isfinite(sigma_hz) and sigma_hz > 0):
        raise ConfigError("sigma_hz", sigma_hz, "> 0")
    if isinstance(draws, bool) or int(draws) < 1:
        raise ConfigError("draws", draws, ">= 1")
    if not keep_chi2 > 0:
        raise ConfigError("keep_chi2", keep_chi2, "> 0 (inf keeps every draw)")
    if platform not in {b.name for b in instrument.bodies}:
        raise ConfigError("platform", platform, f"one of {[b.name for b in instrument.bodies]}")
    priors = instrument_priors(instrument) if priors is None else priors
    point, tilt = _ground_links(instrument)
    own_kv = {instrument.links[i].k_v for i in point}
    if priors.kv_g is None and len(own_kv) != 1:
        raise ConfigError("kv_g prior", None, "a range (--kv-range): the description's links "
                          f"to the ground differ in k_v ({sorted(own_kv)})")  # fmt: skip
    draws = int(draws)
    sizes = [min(CHUNK_DRAWS, draws - i) for i in range(0, draws, CHUNK_DRAWS)]
    seeds = np.random.SeedSequence(seed).spawn(len(sizes))
    kv0 = np.array([next(iter(own_kv))] * 3) if priors.kv_g is None else np.zeros(3)
    p = {k: np.concatenate([v[k] for v in (
        draw_springs(np.random.default_rng(s), n, priors, False, kv0)
        for s, n in zip(seeds, sizes, strict=True))]) for k in ("kh_g", "c_g", "kv_g")}  # fmt: skip
    bar = progress_bar(total=draws, progress=progress, unit="draw", desc="Monte Carlo")
    freq, ambiguous = _pairs(instrument, p["kh_g"], p["c_g"],
                             None if priors.kv_g is None else p["kv_g"], platform, bar)  # fmt: skip
    bar.close()
    order = np.sort(data)
    c2 = chi2(freq, (float(order[0]), float(order[1])), float(sigma_hz))
    c2[~np.isfinite(c2)] = np.inf
    best = int(np.argmin(c2))
    keep = c2 <= keep_chi2
    result = MonteCarloResult(
        data_hz=(float(order[0]), float(order[1])), sigma_hz=float(sigma_hz), n_draws=draws,
        seed=seed, per_foot=False, kh_g=p["kh_g"][keep], c_g=p["c_g"][keep],
        kv_g=p["kv_g"][keep], horizontal_frequencies_hz=freq[keep], chi2=c2[keep],
        chi2_min=float(c2[best]),
        best={k: p[k][[best]] for k in ("kh_g", "c_g", "kv_g")},
        delta_chi2=DELTA_CHI2_95, keep_chi2=float(keep_chi2), ambiguous=ambiguous[keep],
        best_ambiguous=bool(ambiguous[best]),
    )  # fmt: skip
    acc = result.accepted
    if acc.sum() >= 3:
        trade = fit_trade_off(result.kh_g[acc], result.c_g[acc], result.weights[acc])
        result = dataclasses.replace(result, trade_off=trade)
    n_unpaired = int(np.count_nonzero(~np.isfinite(freq[:, 0])))
    return InstrumentInversion(instrument.name, result, len(point), len(tilt), n_unpaired,
                               priors, _edge_flags(result, priors))  # fmt: skip
