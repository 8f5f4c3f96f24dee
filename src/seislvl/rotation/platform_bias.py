"""The bias of Eq. 20 on the platform's motion: below its rocking modes the LVL tilts more
than the ground (Sect. 5.2).

A platform on springs, driven through its feet by the ground's tilt, follows it with the
transmissibility of a base-driven oscillator, ``1 / (1 - (f / f_r)^2)`` below its rocking mode
``f_r`` (light damping).  Eq. 20 divides the vertical acceleration by the rotation rate, so on
the platform's motion it gives ``c (1 - (f / f_r)^2)``: low by ``(f / f_r)^2``.  With the
rocking pair of fig13 (kv_g = 1e6 N/m) that is 12 % at 15 Hz (:func:`platform_bias`); the
law is checked against the six-sensor inversion at two kv_g (tests).  The ground
frame removes the LVL's response and has no such bias.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from seislvl.errors import ConfigError
from seislvl.model import LVLConfig, eigenmodes

__all__ = ["MAX_PLATFORM_BIAS", "ROCKING_SHARE_MIN", "PlatformBias", "platform_bias"]

#: Largest predicted bias of the platform-frame velocity that is still reported as a phase
#: velocity: the paper's +-5 % spread of the phase velocity (Sect. 5.2, Table 3).
MAX_PLATFORM_BIAS = 0.05
#: Share of a mode's kinetic energy in the platform's rocking (rotations about X and Y) that
#: makes it a rocking mode (fig13: 0.95-1.0 for the rocking pair, below 0.05 for the others).
ROCKING_SHARE_MIN = 0.5


@dataclass(frozen=True)
class PlatformBias:
    """The predicted bias of Eq. 20 on the platform's motion in one band.

    Attributes
    ----------
    band_hz
        The band [Hz].
    rocking_hz
        The platform's rocking modes below 1 kHz, lowest first [Hz] (rocking share of the
        kinetic energy at least :data:`ROCKING_SHARE_MIN`).
    bias
        ``c_platform / c - 1`` at the band's centre, ``-(f_c / f_r)^2`` with ``f_r`` the
        geometric mean of the two lowest rocking modes (NaN when a rocking mode lies in or
        below the band: the law does not hold there).
    """

    band_hz: tuple[float, float]
    rocking_hz: tuple[float, ...]
    bias: float

    @property
    def rocking_ref_hz(self) -> float:
        """``f_r``: the geometric mean of the two lowest rocking modes (or the only one)."""
        if not self.rocking_hz:
            return math.inf
        return math.sqrt(self.rocking_hz[0] * self.rocking_hz[min(1, len(self.rocking_hz) - 1)])

    @property
    def problem(self) -> str | None:
        """Why the platform-frame velocity is not a phase velocity, or None: a rocking mode
        in or below the band, or a predicted bias beyond :data:`MAX_PLATFORM_BIAS`."""
        lo, hi = self.band_hz
        if self.rocking_hz and self.rocking_hz[0] <= hi:
            return (
                f"the LVL's rocking mode at {self.rocking_hz[0]:.1f} Hz lies in or below the "
                f"band {lo:g}-{hi:g} Hz: the platform does not follow the ground's tilt (use "
                "the ground frame)"
            )
        if abs(self.bias) > MAX_PLATFORM_BIAS:
            return (
                f"biased by {100 * self.bias:+.0f} % by the LVL's rocking modes at "
                + "/".join(f"{f:.1f}" for f in self.rocking_hz[:2])
                + f" Hz (-(f/f_r)^2 at the band centre; more than {100 * MAX_PLATFORM_BIAS:g} "
                "%: use the ground frame)"
            )
        return None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the band, the rocking modes, the bias (None where undefined) and the
        problem."""
        return {
            "band_hz": list(self.band_hz),
            "rocking_hz": list(self.rocking_hz),
            "bias": self.bias if math.isfinite(self.bias) else None,
            "problem": self.problem,
        }

    def format_text(self) -> str:
        """One line: the bias and the modes behind it."""
        modes = "/".join(f"{f:.1f}" for f in self.rocking_hz[:2]) or "none below 1 kHz"
        bias = f"{100 * self.bias:+.1f} %" if math.isfinite(self.bias) else "undefined"
        return f"platform-frame bias {bias} (rocking modes {modes} Hz)"

    def __str__(self) -> str:
        return self.format_text()


def platform_bias(config: LVLConfig, band_hz: tuple[float, float]) -> PlatformBias:
    """Predict the bias of Eq. 20 on the platform's motion from the LVL's rocking modes.

    Parameters
    ----------
    config : LVLConfig
        The LVL configuration.
    band_hz : tuple of float
        The band of the fit [Hz], ``0 < low < high``.

    Returns
    -------
    PlatformBias
        The rocking modes and the predicted relative bias at the band's centre.

    Raises
    ------
    ConfigError
        For a band that is not ``0 < low < high``.

    Notes
    -----
    The transmissibility of a base-driven oscillator below its resonance, ``1 / (1 - r^2)``
    with ``r = f / f_r``, applied to the tilt in Eq. 20 (Sect. 5.2): ``c_platform = c
    (1 - r^2)``.  The vertical mode (well above the rocking pair) is left out.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    >>> from seislvl import preset_config
    >>> from seislvl.rotation import platform_bias
    >>> b = platform_bias(preset_config("fig13"), (10.0, 20.0))
    >>> [round(f, 1) for f in b.rocking_hz[:2]], round(100 * b.bias)
    ([42.5, 44.7], -12)
    """
    lo, hi = (float(b) for b in band_hz)
    if not 0 < lo < hi:
        raise ConfigError("band_hz", band_hz, "0 < low < high [Hz]")
    m = eigenmodes(config)
    rocking = m.share("platform", ("rx", "ry"))
    modes = tuple(
        float(f)
        for f, s in zip(m.frequencies_hz, rocking, strict=True)
        if s >= ROCKING_SHARE_MIN and f < 1e3
    )
    result = PlatformBias((lo, hi), modes, math.nan)
    f_r = result.rocking_ref_hz
    if modes and modes[0] <= hi:
        return result
    bias = -((0.5 * (lo + hi) / f_r) ** 2) if math.isfinite(f_r) else 0.0
    return PlatformBias((lo, hi), modes, bias)
