"""Where a rational LVL stage cannot follow the model: the ground's hysteretic loss
``(1 + i/Q)`` has no rational form, and the stage's viscous stand-in, matched at each mode's
frequency (:func:`seislvl.response.lvl_state_space`), is approximate where modes overlap."""

from __future__ import annotations

import itertools

from seislvl.model import LVLConfig, eigenmodes

__all__ = ["rational_limit"]


def rational_limit(config: LVLConfig, at_hz: float) -> str:
    """Why a stage failed its verification near ``at_hz``, and what to do, in words.

    Parameters
    ----------
    config : LVLConfig
        The configuration of the stage.
    at_hz : float
        Where the verification found its largest error [Hz].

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
    )
    close = [(f1, f2) for f1, f2 in itertools.pairwise(platform) if f2 - f1 < 2 * f2 / config.q]
    if close:
        names = sorted({f for pair in close for f in pair})
        gap = min(f2 - f1 for f1, f2 in close)
        cause += (
            f": the platform modes at {'/'.join(f'{f:.2f}' for f in names)} Hz are as little as "
            f"{gap:.2f} Hz apart, within two half-power widths (2 f/Q, Q = {config.q:g})"
        )
    if platform and min(abs(f - at_hz) for f in platform) > at_hz / config.q:
        cause += (
            f"; the largest error, at {at_hz:.3g} Hz, lies between resonances, where the "
            "response is small and a small absolute error is a large relative one"
        )
    return (
        cause + ". What to do: accept the stated error (--gain-tol/--phase-tol, gain_tol/"
        "phase_tol_deg) if it is below what the use needs, or use seislvl's own response "
        "(seislvl.response.remove_lvl_response), which is the hysteretic model itself."
    )
