"""The ground's physical properties from a described instrument's resonances: the joint
inversion of :func:`seislvl.frequency.joint.joint_inversion` (Vs, Poisson's ratio or Vp,
density, damping, the legs' Q, with priors) for any instrument of
:mod:`seislvl.model.instrument`.

The LVL's joint inversion runs on its batched forward model; a description has none, so
every draw of the priors is solved by the general path,
:func:`~seislvl.frequency.instrument_ground.instrument_damped_modes` (its feet on the drawn
ground, under its own :attr:`~seislvl.model.instrument.Instrument.foot` where it has one):
about 10 ms a draw here, so a few thousand draws, not the LVL's millions.  The misfit
(:func:`~seislvl.frequency.joint_data.joint_chi2`: the frequencies and, where given, their
Q), the weights, the effective sample size, the summaries, the identifiability statements
and the flags are the LVL's (:func:`~seislvl.frequency.joint.joint_result`), and so is the
result (:class:`~seislvl.frequency.joint.JointResult`).  Directions are not fitted (a
described instrument's pair may be degenerate, without one), and a draw whose pair cannot be
followed carries no weight and is counted.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from seislvl.defaults import INSTRUMENT_GROUND_DRAWS
from seislvl.errors import ConfigError, SolverError
from seislvl.frequency.instrument_ground import instrument_damped_modes
from seislvl.frequency.joint import JointResult, joint_result
from seislvl.frequency.joint_chunks import CANDIDATE_CHI2
from seislvl.frequency.joint_data import JointData, joint_chi2
from seislvl.frequency.joint_fields import ground_values
from seislvl.ground.ground_priors import GroundPriors, range_flags, shear_modulus
from seislvl.ground.site import with_ground_fields
from seislvl.model.instrument import Instrument
from seislvl.progress import progress_bar

__all__ = ["instrument_joint_inversion"]


def _pair(instrument: Instrument, ground: object, platform: str) -> tuple[NDArray, NDArray]:
    """The damped pair's frequencies [Hz] and Q, ``inf`` where it cannot be followed."""
    try:
        modes = instrument_damped_modes(instrument, ground, platform=platform).modes  # type: ignore[arg-type]
    except SolverError:  # no fixed point: no weight (a ConfigError is the input's: raised)
        return np.full(2, np.inf), np.full(2, np.inf)
    if len(modes) != 2:
        return np.full(2, np.inf), np.full(2, np.inf)
    return np.array([m.freq_hz for m in modes]), np.array([m.q for m in modes])


def instrument_joint_inversion(
    instrument: Instrument,
    data: JointData,
    priors: GroundPriors,
    *,
    draws: int = INSTRUMENT_GROUND_DRAWS,
    seed: int | None = 0,
    platform: str = "platform",
    progress: bool | None = None,
) -> JointResult:
    """Invert ``instrument``'s resonances for the ground (module docstring).

    Parameters
    ----------
    instrument : Instrument
        The description; its feet's springs are replaced by each drawn ground's impedances.
    data : JointData
        The two frequencies and optionally their Q, with their uncertainties; no
        directions.
    priors : GroundPriors
        The priors (:data:`seislvl.ground.ground_priors.PRIOR_PRESETS` or a TOML file).
    draws : int, keyword-only, default 2000
        Draws from the priors, each solved exactly, 100 to 100000.
    seed : int or None, keyword-only, default 0
        Seed of the draws; the same seed gives the same result.
    platform : str, keyword-only, default "platform"
        The body whose pair is compared with the data.
    progress : bool or None, keyword-only
        Progress bar over the draws; default: on when standard error is a terminal.

    Returns
    -------
    JointResult
        Every draw solved (``n_candidates`` those within
        :data:`~seislvl.frequency.joint_chunks.CANDIDATE_CHI2` of the best), ``check``
        None.

    Raises
    ------
    ConfigError
        For a draw count out of range, data with directions, or feet the physical ground
        cannot be put under (say, three feet that differ under an instrument of four),
        raised as it is rather than counted as draws without a pair.
    SolverError
        If no draw has a pair.
    """
    if isinstance(draws, bool) or not (isinstance(draws, int) and 100 <= draws <= 100_000):
        raise ConfigError("draws", draws, "an integer, 100 to 100000")
    if data.azimuth_deg is not None:
        raise ConfigError("azimuth_deg", data.azimuth_deg, "none for a described instrument "
                          "(its pair may be degenerate, without a direction)")  # fmt: skip
    children = np.random.SeedSequence(seed).spawn(2)
    params = priors.draw(np.random.default_rng(children[0]), draws)
    params["G_pa"] = shear_modulus(params)
    f = np.full((draws, 2), np.inf)
    q = np.full((draws, 2), np.inf)
    bar = progress_bar(total=draws, progress=progress, unit="draw", desc="ground")
    for k in range(draws):
        ground = with_ground_fields(priors.base, **ground_values(params, k))
        f[k], q[k] = _pair(instrument, ground, platform)
        bar.update(1)
    bar.close()
    chi2 = joint_chi2(f, q, data)
    flags = [f"every draw solved by the general path (instrument {instrument.name}: its "
             "damped pair, one draw at a time)", *range_flags(priors)]  # fmt: skip
    near = int(np.count_nonzero(chi2 <= np.min(chi2) + CANDIDATE_CHI2))
    return joint_result(data, priors, params, chi2, f, q, np.ones(draws), n_draws=draws,
                        n_near=near, flags=flags, check=None, seed=children[1])  # fmt: skip
