"""The zeros and gain of an LVL stage refitted to the hysteretic model, its poles kept.

The viscous stand-in for the ground's ``(1 + i/Q)`` (:func:`~seislvl.response.lvl_state_space`)
gives each resonance its height and width, but where platform modes overlap within a few
half-power widths (fig14's sand, Table 1 case 5) the interference between them, which the
hysteretic loss sets, is off by up to about 5 % in gain.  The poles (the resonances and their
widths) stay those of the stand-in; the numerator is refitted: with the poles in real modal
form ``x' = A x + b u``, the output row ``c`` is the linear least-squares solution of
``c (s I - A)^-1 b = H(s)`` weighted by ``1 / |H|`` (relative error), on frequencies from the
band's low end to 1.5 times the highest pole.  This is the residue step of vector fitting
(Gustavsen and Semlyen 1999) without its pole relocation; fitting beyond the band keeps the
stage right above it too (the poles beyond the band would otherwise take arbitrary residues).
The zeros are the transmission zeros of ``(A, b, c)``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import ConfigError
from seislvl.frequency import SensorLayout
from seislvl.model import LVLConfig
from seislvl.response.channel import channel_lvl_response
from seislvl.response.poles_zeros import LVLPolesZeros, transmission_zeros, zpk_response
from seislvl.response.verify import ResponseCheck

__all__ = ["FIT_TOP_FACTOR", "fit_numerator", "real_modal_form", "refit_zeros", "stage_errors"]

#: The fit runs from the band's low end to this factor times the highest pole's frequency.
FIT_TOP_FACTOR = 1.5


def real_modal_form(poles: NDArray[np.complex128]) -> tuple[NDArray, NDArray]:
    """A real state-space ``(A, b)`` with the given poles: a ``1 x 1`` block per real pole and
    ``[[sigma, omega], [-omega, sigma]]`` with ``b = (2, 0)`` per conjugate pair.

    Parameters
    ----------
    poles : ndarray of complex
        Poles in conjugate pairs [rad/s].

    Returns
    -------
    (A, b)
        ``(n, n)`` and ``(n,)``, ``n = len(poles)``.

    Raises
    ------
    ConfigError
        If the complex poles are not in conjugate pairs.
    """
    p = np.asarray(poles, dtype=complex)
    real = np.abs(p.imag) <= 1e-9 * np.abs(p)
    upper = p[~real & (p.imag > 0)]
    if 2 * upper.size + int(real.sum()) != p.size:
        raise ConfigError("poles", p.size, "complex poles in conjugate pairs")
    n = p.size
    a = np.zeros((n, n))
    b = np.zeros(n)
    i = 0
    for x in p[real].real:
        a[i, i], b[i] = x, 1.0
        i += 1
    for x in upper:
        a[i : i + 2, i : i + 2] = [[x.real, x.imag], [-x.imag, x.real]]
        b[i] = 2.0
        i += 2
    return a, b


def fit_numerator(
    poles: NDArray[np.complex128], freq_hz: NDArray[np.float64], h: NDArray[np.complex128]
) -> tuple[NDArray[np.complex128], float]:
    """Zeros and gain of ``k prod(s - z) / prod(s - p)`` fitted to ``h`` with the poles given
    (one zero fewer than poles), by weighted linear least squares (relative error).

    Parameters
    ----------
    poles : ndarray of complex
        Poles in conjugate pairs [rad/s].
    freq_hz : ndarray of float
        Frequencies of ``h`` [Hz].
    h : ndarray of complex
        The response to fit (no zero on the samples).

    Returns
    -------
    (zeros, gain)
        The zeros [rad/s], in conjugate pairs, and the real gain ``k``.
    """
    a, b = real_modal_form(poles)
    n = a.shape[0]
    f = np.asarray(freq_hz, dtype=float)
    h = np.asarray(h, dtype=complex)
    if f.shape != h.shape or not (np.all(np.isfinite(h)) and np.all(h != 0)):
        raise ConfigError("h", "zero, non-finite or mis-shaped", "a finite, non-zero response")
    s = 2j * np.pi * f
    rhs = np.broadcast_to(b[:, None], (f.size, n, 1))
    rows = np.linalg.solve(s[:, None, None] * np.eye(n) - a, rhs)[..., 0] / h[:, None]
    c, *_ = np.linalg.lstsq(
        np.vstack([rows.real, rows.imag]),
        np.concatenate([np.ones(f.size), np.zeros(f.size)]),
        rcond=None,
    )
    zeros = _conjugate_pairs(transmission_zeros(a, b, c, limit=1e3 * float(np.abs(poles).max())))
    s0 = s[0]
    exact = c @ np.linalg.solve(s0 * np.eye(n) - a, b)
    return zeros, float((exact / zpk_response(zeros, poles, 1.0, f[0])[0]).real)


def refit_zeros(
    pz: LVLPolesZeros,
    config: LVLConfig,
    *,
    sensor: str,
    layout: SensorLayout,
    band_hz: tuple[float, float],
    n_freq: int = 800,
) -> LVLPolesZeros:
    """``pz`` with its zeros and gain fitted to the hysteretic model, its poles kept.

    Parameters
    ----------
    pz : LVLPolesZeros
        The stage to refit (:func:`~seislvl.response.minimal_poles_zeros`).
    config : LVLConfig
        The configuration whose hysteretic response (:func:`channel_lvl_response`) is fitted.
    sensor : str
        Sensor of ``layout``.
    layout : SensorLayout
        The layout (with the channel's orientation).
    band_hz : tuple of float
        The stage's band [Hz]; the fit runs from its low end to :data:`FIT_TOP_FACTOR` times
        the highest pole (or the band's top, if higher).
    n_freq : int, default 800
        Log-spaced frequencies of the fit.

    Returns
    -------
    LVLPolesZeros
        The same poles, refitted zeros and gain; ``fit`` says so.

    Raises
    ------
    ConfigError
        For fewer than two frequencies per real unknown.

    Notes
    -----
    The output row ``c`` minimises ``sum_f |c x(f) / H(f) - 1|^2`` with
    ``x(f) = (2 pi i f I - A)^-1 b`` (real and imaginary parts stacked, so ``c`` is real);
    the direct term stays 0, as in the stand-in (one zero fewer than poles).  The poles are
    the stand-in's: those of the LVL's modes with the viscous equivalent of Q at each mode's
    frequency (Sects. 4, 5.2).

    References
    ----------
    .. [1] Gustavsen, B., Semlyen, A. (1999). Rational approximation of frequency domain
       responses by vector fitting. IEEE Trans. Power Delivery 14(3), 1052-1061.
    """
    if n_freq < pz.poles.size:
        raise ConfigError("n_freq", n_freq, f">= {pz.poles.size} (one per real unknown)")
    top = max(float(band_hz[1]), FIT_TOP_FACTOR * float(np.abs(pz.poles).max()) / (2 * np.pi))
    f = np.geomspace(float(band_hz[0]), top, n_freq)
    h = channel_lvl_response(config, f, sensor=sensor, layout=layout)
    zeros, gain = fit_numerator(pz.poles, f, h)
    fit = (
        f"zeros and gain fitted to the hysteretic model over {f[0]:g}-{top:.4g} Hz "
        "(least squares, poles kept)"
    )
    return LVLPolesZeros(zeros, pz.poles, gain, pz.reference_hz, pz.damping, fit)


def _conjugate_pairs(z: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """The zeros of a real system, made exact conjugate pairs (real where ``|Im| <= 1e-9
    |z|``): each upper-half zero and its conjugate."""
    real = np.abs(z.imag) <= 1e-9 * np.abs(z)
    upper = z[~real & (z.imag > 0)]
    if 2 * upper.size + int(real.sum()) != z.size:
        return z  # not pairable: left as computed (the verification judges the stage)
    return np.concatenate([z[real].real.astype(complex), upper, upper.conj()])


def stage_errors(
    pz: LVLPolesZeros,
    config: LVLConfig,
    *,
    sensor: str,
    layout: SensorLayout,
    band_hz: tuple[float, float],
    n_freq: int = 400,
) -> tuple[float, float]:
    """The largest relative gain error and phase error [deg] of ``pz`` against the
    hysteretic model over ``band_hz`` (``n_freq`` log-spaced frequencies, as
    :func:`~seislvl.response.verify_lvl_response` samples it)."""
    f = np.geomspace(float(band_hz[0]), float(band_hz[1]), n_freq)
    ratio = pz.evaluate(f) / channel_lvl_response(config, f, sensor=sensor, layout=layout)
    band = (float(band_hz[0]), float(band_hz[1]))
    e = ResponseCheck(band, math.inf, math.inf, f, {"stage": ratio}).errors("stage")
    return e["max_gain_error"], e["max_phase_error_deg"]
