"""Phase velocity from rotation and acceleration (Sect. 5.2, Eq. 20, Fig. 23).

For a plane Rayleigh wave the rotation rate about the transverse axis is the vertical
acceleration divided by the phase velocity, ``Omega_t = a_z / c`` (Eq. 20).
:func:`fit_phase_velocity` fits ``1 / c`` by least squares after a zero-phase 5th-order
Butterworth band-pass (Fig. 23: 10-20 and 30-40 Hz).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.defaults import PHASE_BAND_HZ
from seislvl.errors import ConfigError

__all__ = ["MIN_CORRELATION", "PhaseVelocityFit", "band_pass", "fit_phase_velocity"]


def band_pass(
    x: ArrayLike, fs_hz: float, band_hz: tuple[float, float], *, order: int = 5
) -> NDArray[np.float64]:
    """Zero-phase Butterworth band-pass along the last axis (the filter of Eq. 20's fits).

    Parameters
    ----------
    x
        (..., n) records.
    fs_hz
        Their sampling rate [Hz].
    band_hz
        ``(low, high)`` corners [Hz], ``0 < low < high < fs_hz / 2``.
    order
        Butterworth order, 1 to 10 (applied forwards and backwards).

    Raises
    ------
    ConfigError
        For an order or a band out of range.
    """
    if not (isinstance(order, int) and 1 <= order <= 10):
        raise ConfigError("order", order, "an integer from 1 to 10")
    if not (math.isfinite(fs_hz) and fs_hz > 0):
        raise ConfigError("fs_hz", fs_hz, "> 0")
    lo, hi = band_hz
    if not (0 < lo < hi < fs_hz / 2):
        raise ConfigError("band_hz", band_hz, f"0 < low < high < {fs_hz / 2:g} Hz")
    sos = scipy.signal.butter(order, [lo, hi], btype="band", fs=fs_hz, output="sos")
    return scipy.signal.sosfiltfilt(sos, np.asarray(x, dtype=float), axis=-1)


#: Below this correlation of rotation rate and acceleration a fit of Eq. 20 is flagged.
MIN_CORRELATION = 0.7


@dataclass(frozen=True)
class PhaseVelocityFit:
    """Least-squares fit of Eq. 20 in one band.

    Attributes
    ----------
    c_m_s, c_err_m_s
        Phase velocity and its standard error [m/s] (from the residuals, with ``2 B T``
        independent samples for a band of width B over a record of T seconds).
    band_hz
        The band-pass [Hz].
    order
        Its Butterworth order.
    fs_hz
        Sampling rate of the fitted records [Hz] (NaN when not kept).
    rotation_rate, vertical_acceleration
        The records that were fitted, before the band-pass, (n,) [rad/s, m/s^2]; None when
        not kept.  Used by :meth:`plot`.
    correlation
        Correlation coefficient of the band-passed rotation rate and acceleration (NaN when
        not computed).  Eq. 20 makes them proportional: a small one means it does not hold
        in the band, and ``c`` is then not a phase velocity.
    """

    c_m_s: float
    c_err_m_s: float
    band_hz: tuple[float, float]
    order: int = 5
    fs_hz: float = math.nan
    rotation_rate: NDArray[np.float64] | None = field(default=None, compare=False, repr=False)
    vertical_acceleration: NDArray[np.float64] | None = field(
        default=None, compare=False, repr=False
    )
    correlation: float = math.nan

    @property
    def problem(self) -> str | None:
        """Why ``c`` cannot be taken as a phase velocity, or None.

        Negative ``c`` (the rotation is opposite to Eq. 20's sign: the transverse axis or
        the source azimuth is wrong), or a correlation below :data:`MIN_CORRELATION` (the
        rotation rate is not proportional to the acceleration in this band)."""
        if not self.c_m_s > 0:
            return (
                "c < 0: the rotation has the opposite sign to Eq. 20 (check the source "
                "azimuth / transverse axis)"
            )
        if math.isfinite(self.correlation) and abs(self.correlation) < MIN_CORRELATION:
            return (
                f"correlation {self.correlation:.2f} < {MIN_CORRELATION}: the rotation rate is "
                "not proportional to the acceleration in this band (Eq. 20 does not hold)"
            )
        return None

    @property
    def reliable(self) -> bool:
        """True when :attr:`problem` is None."""
        return self.problem is None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the velocity, its error, the band and the record's rate and length."""
        return {
            "c_m_s": float(self.c_m_s),
            "c_err_m_s": float(self.c_err_m_s),
            "band_hz": [float(b) for b in self.band_hz],
            "order": int(self.order),
            "fs_hz": float(self.fs_hz) if math.isfinite(self.fs_hz) else None,
            "samples": None if self.rotation_rate is None else int(self.rotation_rate.size),
            "correlation": float(self.correlation) if math.isfinite(self.correlation) else None,
            "reliable": self.reliable,
            "problem": self.problem,
        }

    def format_text(self) -> str:
        """``Eq. 20, 30-40 Hz: c = 154.0 +- 0.3 m/s``."""
        lo, hi = self.band_hz
        return f"Eq. 20, {lo:g}-{hi:g} Hz: c = {self.value_text()}"

    def value_text(self) -> str:
        """``154.0 +- 0.31 m/s``, with ``(not a phase velocity: ...)`` when unreliable."""
        text = f"{self.c_m_s:.1f} +- {self.c_err_m_s:.2g} m/s"
        return text if self.reliable else f"{text} (not a phase velocity: {self.problem})"

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """Fig. 23 (lower): the band-passed rotation rate and vertical acceleration / c
        (:func:`seislvl.plotting.plot_rotation_fit`); returns the Plot.

        Raises
        ------
        ConfigError
            If the fit does not keep its records.
        """
        from seislvl.plotting import plot_rotation_fit

        if self.rotation_rate is None or self.vertical_acceleration is None:
            raise ConfigError("PhaseVelocityFit", "no records kept", "a fit_phase_velocity result")
        return plot_rotation_fit(
            self.rotation_rate, self.vertical_acceleration, self.fs_hz, self, ax=ax
        )


def fit_phase_velocity(
    rotation_rate: ArrayLike,
    vertical_acceleration: ArrayLike,
    fs_hz: float,
    *,
    band_hz: tuple[float, float] = PHASE_BAND_HZ,
    order: int = 5,
) -> PhaseVelocityFit:
    """Fit the phase velocity ``c`` of ``rotation_rate = vertical_acceleration / c`` (Eq. 20).

    Both records first pass a zero-phase Butterworth band-pass (:func:`band_pass`).

    Parameters
    ----------
    rotation_rate : array_like of float
        (n,) rotation rate about the transverse axis [rad/s].
    vertical_acceleration : array_like of float
        (n,) vertical acceleration [m/s^2].
    fs_hz : float
        Their sampling rate [Hz].
    band_hz : tuple of float, default (30.0, 40.0)
        Corners of the band-pass [Hz], ``0 < low < high < fs_hz / 2``.
    order : int, default 5
        Butterworth order, 1 to 10.

    Returns
    -------
    PhaseVelocityFit
        ``c_m_s`` and its standard error [m/s], the correlation of the band-passed records
        and the records themselves; :attr:`~PhaseVelocityFit.reliable` tells whether Eq. 20
        holds in the band.

    Raises
    ------
    ConfigError
        For a band outside (0, Nyquist), an order out of range, records of unequal shape,
        or a signal without energy (or without rotation correlated with it) in the band.

    Notes
    -----
    Eq. 20 (Sect. 5.2, after Bernauer et al. 2009 as cited there), fitted by least squares as
    in Fig. 23, with the paper's 5th-order Butterworth bands of 10-20 Hz and 30-40 Hz.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    The HP3 wavefield of Fig. 24, a 150 m/s Rayleigh wave seen across the feet 1.1 m away:

    >>> from seislvl.rotation import fit_phase_velocity, hp3_wavefield, rotation_from_feet
    >>> record = hp3_wavefield()
    >>> rot = rotation_from_feet(record)
    >>> fit = fit_phase_velocity(rot.transverse_rate, rot.vertical_acceleration, record.fs_hz)
    >>> round(fit.c_m_s), fit.band_hz, fit.reliable
    (154, (30.0, 40.0), True)
    """
    rate = np.asarray(rotation_rate, dtype=float)
    acc = np.asarray(vertical_acceleration, dtype=float)
    if rate.ndim != 1 or rate.shape != acc.shape:
        raise ConfigError("rotation_rate", (rate.shape, acc.shape), "two records of equal length")
    lo, hi = band_hz
    r = band_pass(rate, fs_hz, band_hz, order=order)
    a = band_pass(acc, fs_hz, band_hz, order=order)
    aa = float(a @ a)
    if aa == 0:
        raise ConfigError("vertical_acceleration", "no energy in the band", "a signal")
    s = float(r @ a) / aa
    if s == 0:
        raise ConfigError("rotation_rate", "uncorrelated with the acceleration", "a signal")
    res = r - s * a
    n_eff = max(2.0, 2 * (hi - lo) * a.size / fs_hz)
    s_err = math.sqrt(float(res @ res) / aa / (n_eff - 1))
    rr = float(r @ r)
    corr = float(r @ a) / math.sqrt(aa * rr) if rr > 0 else math.nan
    return PhaseVelocityFit(
        1.0 / s, abs(s_err / s**2), (float(lo), float(hi)), order, float(fs_hz), rate, acc, corr
    )
