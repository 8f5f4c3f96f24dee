"""SEIS decimation (Sect. 6): the FIR stages of a response and a time series decimated as
the acquisition does, with the anti-alias FIRs or by picking samples only (which aliases
energy above the new Nyquist frequency)."""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError

__all__ = ["decimate_like_seis", "fir_stages"]


def fir_stages(response: Any) -> list[tuple[NDArray[np.float64], int, float]]:
    """The digital filters of a response with their decimation.

    Returns
    -------
    list of (coefficients, decimation factor, input sample rate)
        For every FIR or digital coefficients stage with a numerator of more than one tap,
        in stage order; single-tap (gain-only) stages are skipped.
    """
    out = []
    for st in response.response_stages:
        coeffs = getattr(st, "coefficients", None) or getattr(st, "numerator", None)
        if coeffs is None or getattr(st, "denominator", None):
            continue
        taps = np.array([float(getattr(c, "real", c)) for c in coeffs])
        symmetry = getattr(st, "symmetry", "NONE")  # StationXML stores half of a symmetric FIR
        if symmetry == "ODD":
            taps = np.concatenate([taps, taps[-2::-1]])
        elif symmetry == "EVEN":
            taps = np.concatenate([taps, taps[::-1]])
        if taps.size <= 1:
            continue
        out.append((taps, int(st.decimation_factor or 1), float(st.decimation_input_sample_rate)))
    return out


def decimate_like_seis(
    data: ArrayLike, fs_hz: float, response: Any, *, antialias: bool = True
) -> tuple[NDArray[np.float64], float]:
    """Decimate a time series as the SEIS acquisition does (Sect. 6).

    Parameters
    ----------
    data
        Samples at ``fs_hz`` (time on the last axis).
    fs_hz
        Must equal the input rate of the first FIR stage (500 sps for SEIS).
    response
        ObsPy response holding the FIR stages (e.g. ``RESP.XB.ELYSE.65.EHU``).
    antialias
        ``True``: each FIR is applied (causally, as on board) while keeping every n-th
        sample (``scipy.signal.upfirdn``, the filter evaluated only at the kept samples);
        ``False``: samples are only picked, so energy above the new Nyquist aliases.

    Returns
    -------
    (samples, new rate)

    Raises
    ------
    ConfigError
        If the rate does not match the filters.
    """
    x = np.asarray(data, dtype=float)
    stages = fir_stages(response)
    if not stages:
        raise ConfigError("response", "no FIR stage", "a response with FIR decimation stages")
    if abs(stages[0][2] - fs_hz) > 1e-9 * fs_hz:
        raise ConfigError("fs_hz", fs_hz, f"{stages[0][2]} (the first FIR stage's input rate)")
    fs = fs_hz
    for taps, factor, rate in stages:
        if abs(rate - fs) > 1e-9 * fs:
            raise ConfigError("fs_hz", fs, f"{rate} at this stage")
        n_out = -(-x.shape[-1] // factor)  # the samples kept: 0, factor, 2 factor, ...
        if antialias:  # causal FIR at the input rate, every factor-th output kept
            x = scipy.signal.upfirdn(taps / taps.sum(), x, up=1, down=factor, axis=-1)
            x = x[..., :n_out]
        else:
            x = x[..., ::factor]
        fs = fs / factor
    return x, fs
