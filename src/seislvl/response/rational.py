"""Where a rational LVL stage cannot follow the model: the ground's hysteretic loss
``(1 + i/Q)`` has no rational form, and the stage's viscous stand-in, matched at each mode's
frequency (:func:`seislvl.response.lvl_state_space`), is approximate where modes overlap;
refitting its zeros (:mod:`seislvl.response.refit`) keeps its poles, so a residue of that
remains."""

from __future__ import annotations

import itertools
import math

from seislvl.model import LVLConfig, eigenmodes

__all__ = ["LOW_Q", "rational_limit"]

#: Below this Q the refusal names the loss angle as a cause (the presets' Q is 40-60; at
#: Q = 10 fig14 misses by 3-5 %, at Q = 5 fig13 by 5-6 %).
LOW_Q = 20.0


def rational_limit(config: LVLConfig, at_hz: float, *, refit: str = "not tried") -> str:
    """Why a stage failed its verification near ``at_hz``, and what to do, in words.

    Parameters
    ----------
    config : LVLConfig
        The configuration of the stage.
    at_hz : float
        Where the verification found its largest error [Hz].
    refit : {"not tried", "used", "worse"}, default "not tried"
        Whether the stage's zeros were refitted to the hysteretic model
        (:func:`seislvl.response.refit.refit_zeros`): not tried, used, or tried and further
        from the model than the state space's.

    Returns
    -------
    str
        The cause (the modes near ``at_hz`` that overlap, with their spacing against the
        half-power width ``f / Q``) and the remedy.
    """
    modes = eigenmodes(config)
    platform = sorted(
        float(f)
        for f, s in zip(modes.frequencies_hz, modes.platform_share, strict=True)
        if s > 0.5 and f < 2 * at_hz
    )
    cause = (
        "Why: the stage stands in for the ground's hysteretic (1 + i/Q) by a viscous loss "
        "matched at each mode's own frequency, which a rational response can hold only "
        "approximately where modes overlap"
        + {
            "not tried": "",
            "used": "; its zeros were refitted to the model, its poles kept",
            "worse": "; its zeros refitted to the model (poles kept) came no closer",
        }[refit]
    )
    close = [(f1, f2) for f1, f2 in itertools.pairwise(platform) if f2 - f1 < 2 * f2 / config.q]
    if close and config.q >= LOW_Q:  # at a low Q every pair is "close": the loss angle says it
        names = sorted({f for pair in close for f in pair})
        gap = min(f2 - f1 for f1, f2 in close)
        cause += (
            f": the platform modes at {'/'.join(f'{f:.2f}' for f in names)} Hz are as little as "
            f"{gap:.2f} Hz apart, within two half-power widths (2 f/Q, Q = {config.q:g})"
        )
    if config.q < LOW_Q:
        cause += (
            f"; with Q = {config.q:g} the hysteretic loss angle, atan(1/Q) = "
            f"{math.degrees(math.atan(1 / config.q)):.1f} deg at every frequency, is one that "
            "viscous poles match only near each resonance"
        )
    if platform and min(abs(f - at_hz) for f in platform) > at_hz / config.q:
        cause += (
            f"; the largest error, at {at_hz:.3g} Hz, lies between resonances, where the "
            "response is small and a small absolute error is a large relative one"
        )
    hint = "refit its zeros (--fit refit, fit='refit'), " if refit == "not tried" else ""
    return (
        cause + f". What to do: {hint}accept the stated error (--gain-tol/--phase-tol, "
        "gain_tol/phase_tol_deg) if it is below what the use needs, or use seislvl's own "
        "response (seislvl.response.remove_lvl_response), which is the hysteretic model itself."
    )
