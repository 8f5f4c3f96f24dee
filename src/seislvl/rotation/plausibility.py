"""Physical plausibility of the phase velocities of a record (Sect. 5.2, Eqs. 20 and 22).

Eq. 22 is six equations in six unknowns: any six records, a channel with its sign flipped or
three channels in nm/s^2 beside three in m/s^2 included, invert to *some* platform motion,
and Eq. 20 turns it into *some* velocity (0.7 m/s for a flipped SP2, 1.8 m/s for mixed units,
where the true one is 150 m/s).  So a velocity is marked reliable only when it passes these
checks, each of which names its value and its limit when it fails:

1. **channels**: no channel constant for :data:`MAX_FLAT_FRACTION` of the record or more in
   one run (stuck or dead), none clipped (:data:`MAX_CLIPPED_FRACTION` of its samples or
   more equal to its largest or smallest value);
2. **units**: the six channels' RMS in the band within a ratio of :data:`MAX_RMS_RATIO`;
3. **rigid body**: the share of the six band-passed outputs that no rigid translation of the
   platform explains at most :data:`MAX_RIGID_RESIDUAL`;
4. **range**: ``c`` within :data:`PLAUSIBLE_C_M_S`.

Why (3) is not the residual of Eq. 22 itself: the transfer matrix is square and invertible,
so its least-squares residual is zero for any six records.  The redundancy lies in the
translation: the three VBBs and the three SPs each span the three axes, and on a rigid
platform they differ only by the rotation's share, about ``omega * 7 cm / c`` in the default
layout.  The residual is that of the least-squares fit of the translation columns of ``T``
(:func:`seislvl.frequency.sensors.transfer_matrix_parts`) to the band-passed outputs, relative to
them; the channel whose removal brings it under the limit is named.

Checks 1-3 are about the six channels (the six-sensor and the ground-frame velocities, which
both come from Eq. 22 inverted); check 4 is about each velocity, the feet's included.
Units common to all six channels change none of them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError
from seislvl.frequency import SensorLayout, default_layout
from seislvl.frequency.sensors import transfer_matrix_parts
from seislvl.rotation.phase_velocity import PhaseVelocityFit, band_pass
from seislvl.rotation.phase_velocity_paths import PhaseVelocities

__all__ = [
    "MAX_CLIPPED_FRACTION",
    "MAX_FLAT_FRACTION",
    "MAX_RIGID_RESIDUAL",
    "MAX_RMS_RATIO",
    "PLAUSIBLE_C_M_S",
    "CheckedFit",
    "Plausibility",
    "check_outputs",
    "check_phase_velocities",
    "velocity_problem",
]

#: The phase velocities a surface wave can have at the landing site [m/s]: from well below
#: the slowest regolith (the paper's 110-164 m/s shear velocity, Sect. 6; loose dry sand
#: near 40 m/s; a Rayleigh wave is about 0.9 of the shear velocity) to above the shear
#: velocity of any rock (4-5 km/s), which a Rayleigh wave cannot exceed.
PLAUSIBLE_C_M_S = (20.0, 10_000.0)
#: Largest share of the band-passed outputs that no rigid translation may explain.  On a rigid
#: platform it is the rotation's share, about ``omega * 7 cm / c`` (synthetic HP3 records,
#: default layout, any source azimuth: at most 0.17 for 150 m/s in 5-45 Hz, 0.02 in the
#: Fig. 24 geometry at 30-40 Hz), plus incoherent noise (about 1 / SNR); one channel's sign
#: flipped gives 0.32-0.85 there and mixed units 0.66-0.74.  It also refuses waves slower
#: than about ``omega_high * 0.07 m / 0.3`` (60 m/s at 40 Hz, 30 m/s at 20 Hz), whose
#: wavelength is no longer long against the sensors' spacing (the paper: 1/30-1/15 of it).
MAX_RIGID_RESIDUAL = 0.3
#: Largest ratio of the six channels' RMS in the band.  One rigid platform moves them all;
#: a horizontal SP at right angles to a noise-free wave saw 2.4e4 less than the largest
#: channel (synthetic records), while mixed units come in powers of 1e3 (1e6: um/s^2, 1e9:
#: nm/s^2 beside m/s^2); mm/s^2 is left to the rigid-body check.
MAX_RMS_RATIO = 1e5
#: A run of equal samples this long, as a share of the record, makes a channel stuck or dead.
MAX_FLAT_FRACTION = 0.05
#: Samples equal to a channel's largest or smallest value, as a share of the record, that make
#: it clipped: a sampled signal reaches its peak once or twice (on the synthetic HP3 record,
#: clipping at 60 % of the peak leaves 18-22 of 1000 samples there, at 90 % 3-4).
MAX_CLIPPED_FRACTION = 0.01


def _longest_run(x: NDArray[np.float64]) -> tuple[int, int]:
    """Length and start of the longest run of equal consecutive samples."""
    edges = np.concatenate(([-1], np.flatnonzero(np.diff(x) != 0), [x.size - 1]))
    lengths = np.diff(edges)
    k = int(np.argmax(lengths))
    return int(lengths[k]), int(edges[k] + 1)


def _channel_problem(name: str, x: NDArray[np.float64], fs_hz: float) -> str | None:
    """Why one channel is stuck or clipped, or None."""
    n = x.size
    run, start = _longest_run(x)
    if run >= MAX_FLAT_FRACTION * n:
        return (
            f"{name} is constant for {100 * run / n:.0f} % of the record ({run} samples equal "
            f"to {x[start]:.3g} m/s^2 from {start / fs_hz:.3g} s; limit "
            f"{100 * MAX_FLAT_FRACTION:g} % in one run): a stuck or dead channel"
        )
    lo, hi = float(x.min()), float(x.max())
    clipped = int(np.count_nonzero(x == hi) + np.count_nonzero(x == lo))
    if clipped >= max(3, MAX_CLIPPED_FRACTION * n):
        return (
            f"{name} is clipped: {100 * clipped / n:.2g} % of its samples sit at its extremes "
            f"{lo:.3g} / {hi:.3g} m/s^2 (limit {100 * MAX_CLIPPED_FRACTION:g} %)"
        )
    return None


def _translation_residual(t0: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """RMS residual of the least-squares translation fit, relative to the RMS of ``y``."""
    a = np.linalg.lstsq(t0, y, rcond=None)[0]
    total = float(np.sum(y * y))
    return math.sqrt(float(np.sum((y - t0 @ a) ** 2)) / total) if total > 0 else math.nan


@dataclass(frozen=True)
class Plausibility:
    """The checks on six sensor outputs in one band (see the module docstring).

    Attributes
    ----------
    band_hz
        The band of the fits [Hz].
    names
        The six channels, as named in the reasons (sensor and SEED id when known).
    rms_m_s2
        Each channel's RMS in the band [m/s^2, or the records' unit].
    rigid_residual
        Share of the band-passed outputs that no rigid translation explains (NaN without
        signal in the band).
    without
        The same residual without each channel in turn, (6,).
    channel_problems
        Stuck or clipped channels, in words.
    """

    band_hz: tuple[float, float]
    names: tuple[str, ...]
    rms_m_s2: tuple[float, ...]
    rigid_residual: float
    without: tuple[float, ...]
    channel_problems: tuple[str, ...] = ()

    @property
    def rms_ratio(self) -> float:
        """Largest over smallest channel RMS in the band (inf when one has none)."""
        hi, lo = max(self.rms_m_s2), min(self.rms_m_s2)
        return hi / lo if lo > 0 else math.inf

    @property
    def problems(self) -> tuple[str, ...]:
        """Each failing check on the six channels, in words (empty when they pass)."""
        out = list(self.channel_problems)
        lo, hi = self.band_hz
        if not self.rms_ratio <= MAX_RMS_RATIO:
            k_hi, k_lo = int(np.argmax(self.rms_m_s2)), int(np.argmin(self.rms_m_s2))
            out.append(
                f"channel RMS ratio {self.rms_ratio:.2g} > {MAX_RMS_RATIO:.0e} in {lo:g}-{hi:g} "
                f"Hz ({self.names[k_hi]} {self.rms_m_s2[k_hi]:.3g}, {self.names[k_lo]} "
                f"{self.rms_m_s2[k_lo]:.3g}): mixed units (1e9: nm/s^2 beside m/s^2) or a "
                "dead channel"
            )
        if not self.rigid_residual <= MAX_RIGID_RESIDUAL:
            text = (
                f"rigid-body residual {self.rigid_residual:.2g} > {MAX_RIGID_RESIDUAL:g}: the "
                "six channels do not move as one rigid platform (a flipped sign, wrong gain or "
                "axis, mixed units, noise, or a wavelength under about 1 m)"
            )
            k = int(np.nanargmin(self.without)) if np.any(np.isfinite(self.without)) else -1
            if k >= 0 and self.without[k] <= min(MAX_RIGID_RESIDUAL, self.rigid_residual / 2):
                text += (
                    f"; without {self.names[k]} it is {self.without[k]:.2g}: that channel "
                    "disagrees with the other five"
                )
            out.append(text)
        return tuple(out)

    @property
    def problem(self) -> str | None:
        """:attr:`problems` joined by ``"; "``, or None."""
        return "; ".join(self.problems) or None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the values, the limits and ``passed`` / ``problem``."""
        finite = lambda v: float(v) if math.isfinite(v) else None  # noqa: E731
        return {
            "band_hz": [float(b) for b in self.band_hz],
            "channels": list(self.names),
            "rms_m_s2": [float(v) for v in self.rms_m_s2],
            "rms_ratio": finite(self.rms_ratio),
            "max_rms_ratio": MAX_RMS_RATIO,
            "rigid_residual": finite(self.rigid_residual),
            "rigid_residual_without": [finite(v) for v in self.without],
            "max_rigid_residual": MAX_RIGID_RESIDUAL,
            "plausible_c_m_s": list(PLAUSIBLE_C_M_S),
            "passed": self.problem is None,
            "problem": self.problem,
        }

    def format_text(self) -> str:
        """One line: the values against their limits, then passed or the failing checks."""
        lo, hi = self.band_hz
        head = (
            f"plausibility of the channels ({lo:g}-{hi:g} Hz): rigid-body residual "
            f"{self.rigid_residual:.2g} (limit {MAX_RIGID_RESIDUAL:g}), channel RMS ratio "
            f"{self.rms_ratio:.3g} (limit {MAX_RMS_RATIO:.0e}), no stuck or clipped channel"
        )
        problem = self.problem
        verdict = "passed" if problem is None else f"failed: {problem}"
        return (
            f"{head}: {verdict} (each velocity is checked against "
            f"{PLAUSIBLE_C_M_S[0]:g}-{PLAUSIBLE_C_M_S[1]:g} m/s in its own line)"
        )

    def __str__(self) -> str:
        return self.format_text()


def check_outputs(
    outputs: ArrayLike,
    fs_hz: float,
    band_hz: tuple[float, float],
    *,
    layout: SensorLayout | None = None,
    names: Sequence[str] | None = None,
) -> Plausibility:
    """Check six sensor outputs for stuck or clipped channels, mixed units and rigid motion.

    Parameters
    ----------
    outputs : array_like of float
        (6, n) sensor outputs in ``layout``'s order [m/s^2].
    fs_hz : float
        Their sampling rate [Hz].
    band_hz : (float, float)
        The band of the fits [Hz] (:func:`seislvl.rotation.band_pass`).
    layout : SensorLayout or None, default None
        The six sensors (:func:`seislvl.frequency.default_layout` if None).
    names : sequence of str or None, default None
        How the channels are named in the reasons (default the layout's sensor names).

    Returns
    -------
    Plausibility
        The values; :attr:`Plausibility.problem` says which checks fail.

    Raises
    ------
    ConfigError
        For outputs that are not (6, n >= 16) finite samples, names that are not six, or a
        band outside (0, Nyquist).

    References
    ----------
    .. [1] Fayon, L. et al. (2018), Space Sci. Rev. 214:119 (Sect. 5.2, Eqs. 20 and 22).

    Examples
    --------
    >>> from seislvl import preset_config
    >>> from seislvl.rotation import hp3_wavefield, lvl_motion_from_sensors
    >>> m = lvl_motion_from_sensors(preset_config("fig13"), hp3_wavefield(seed=1))
    >>> check_outputs(m.outputs, m.fs_hz, (30.0, 40.0)).problem is None
    True
    >>> flipped = m.outputs * [[1], [1], [1], [1], [-1], [1]]  # SP2's sign
    >>> print(check_outputs(flipped, m.fs_hz, (30.0, 40.0)).problem)  # doctest: +ELLIPSIS
    rigid-body residual 0.85 > 0.3: ...; without SP2 it is 0.025: that channel disagrees ...
    """
    layout = default_layout() if layout is None else layout
    y = np.asarray(outputs, dtype=float)
    if y.ndim != 2 or y.shape[0] != 6 or y.shape[1] < 16 or len(layout.sensors) != 6:
        raise ConfigError("outputs", y.shape, "(6, n >= 16): one row per sensor of the layout")
    if not np.all(np.isfinite(y)):
        raise ConfigError("outputs", "NaN or inf samples", "finite samples")
    label = tuple(layout.names if names is None else names)
    if len(label) != 6:
        raise ConfigError("names", label, "six channel names")
    band = (float(band_hz[0]), float(band_hz[1]))
    yb = band_pass(y, fs_hz, band)
    t0 = transfer_matrix_parts(layout)[0][:, :3]
    keep = [[j for j in range(6) if j != k] for k in range(6)]
    return Plausibility(
        band,
        label,
        tuple(float(v) for v in np.sqrt(np.mean(yb * yb, axis=-1))),
        _translation_residual(t0, yb),
        tuple(_translation_residual(t0[rows], yb[rows]) for rows in keep),
        tuple(p for k in range(6) if (p := _channel_problem(label[k], y[k], fs_hz))),
    )


def velocity_problem(c_m_s: float, *, negative: bool = False) -> str | None:
    """Why ``c`` is outside :data:`PLAUSIBLE_C_M_S`, in words, or None.

    A negative ``c`` is left to :attr:`seislvl.rotation.PhaseVelocityFit.problem`, which says
    what its sign means, unless ``negative`` is true (a channel check failed: the sign then
    means nothing).
    """
    lo, hi = PLAUSIBLE_C_M_S
    if (c_m_s > 0 or negative) and not lo <= c_m_s <= hi:
        return (
            f"c = {c_m_s:.3g} m/s is outside the physical range {lo:g}-{hi:g} m/s (regolith "
            "to rock)"
        )
    return None


@dataclass(frozen=True)
class CheckedFit(PhaseVelocityFit):
    """A :class:`seislvl.rotation.PhaseVelocityFit` with the plausibility checks' verdict.

    Attributes
    ----------
    check_problem
        The failing checks, in words, or None; it comes before the fit's own problem.
    """

    check_problem: str | None = None

    @property
    def problem(self) -> str | None:
        """The failing checks, else the fit's own problem (sign, correlation), or None."""
        return self.check_problem or super().problem


def _checked(fit: PhaseVelocityFit, channels: Sequence[str]) -> CheckedFit:
    """``fit`` with the failing channel checks and range check; a range check alone does not
    hide a negative c's own reason."""
    own = {f.name: getattr(fit, f.name) for f in fields(PhaseVelocityFit)}
    c_range = velocity_problem(fit.c_m_s, negative=bool(channels))
    found = [*channels, c_range] if c_range else list(channels)
    return CheckedFit(**own, check_problem="; ".join(found) or None)


def check_phase_velocities(pv: PhaseVelocities, checks: Plausibility | None) -> PhaseVelocities:
    """The fits of ``pv`` marked not reliable where a plausibility check fails.

    The six-sensor and ground-frame fits take the failing channel checks of ``checks`` (None:
    none made) and the range check; the feet's fit the range check.

    Parameters
    ----------
    pv : PhaseVelocities
        The fits of one record.
    checks : Plausibility or None
        :func:`check_outputs` on the six outputs that were inverted.

    Returns
    -------
    PhaseVelocities
        ``pv`` with :class:`CheckedFit` fits.
    """
    channels = () if checks is None else checks.problems
    feet = None if pv.feet is None else _checked(pv.feet, ())
    return replace(
        pv, sensors=_checked(pv.sensors, channels), ground=_checked(pv.ground, channels), feet=feet
    )
