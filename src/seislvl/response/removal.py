"""The LVL applied to, or removed from, records in the frequency domain
(:func:`seislvl.dsp.fft_apply`: zero-padded, no wrap-around).  Each trace's
``stats.processing`` records the operation, as ObsPy's own processing does."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.dsp import fft_apply
from seislvl.errors import ConfigError
from seislvl.frequency import SensorLayout
from seislvl.model import LVLConfig, eigenmodes
from seislvl.response.channel import channel_lvl_response

__all__ = ["apply_lvl_response", "remove_lvl_response"]


def _lvl_operator(
    config: LVLConfig,
    sensor: str,
    layout: SensorLayout | None,
    invert: bool,
    water_level: float,
) -> Any:
    """The ``response(freq_hz, spectrum)`` of :func:`seislvl.dsp.fft_apply` that applies the
    channel's LVL transfer function, or divides by it with a water level."""

    def response(freq_hz: NDArray, spectrum: NDArray) -> NDArray:
        f = freq_hz.copy()
        f[0] = f[1] * 1e-3  # the LVL is 1 at DC
        h = channel_lvl_response(config, f, sensor=sensor, layout=layout)
        if invert:
            floor = water_level * np.abs(h).max()
            mag = np.maximum(np.abs(h), floor)
            h = 1.0 / (mag * np.exp(1j * np.angle(h)))
        return spectrum * h

    return response


def _apply(
    stream: Any,
    config: LVLConfig,
    sensor: str,
    layout: SensorLayout | None,
    invert: bool,
    water_level: float,
) -> Any:
    st = stream.copy()
    f_h = eigenmodes(config).horizontal_frequencies_hz
    call = (
        f"remove_lvl_response(sensor={sensor!r}, water_level={water_level:g})"
        if invert
        else f"apply_lvl_response(sensor={sensor!r})"
    )
    note = (
        f"seislvl {_version()}: {call}: LVL with horizontal modes at "
        f"{f_h[0]:.2f}/{f_h[1]:.2f} Hz, {'divided out' if invert else 'applied'} in the "
        "frequency domain"
    )
    operator = _lvl_operator(config, sensor, layout, invert, water_level)
    for tr in st:
        tr.data = fft_apply(tr.data, float(tr.stats.sampling_rate), operator)
        tr.stats.setdefault("processing", []).append(note)
    return st


def _version() -> str:
    from seislvl import __version__

    return __version__


def apply_lvl_response(
    stream: Any, config: LVLConfig, *, sensor: str, layout: SensorLayout | None = None
) -> Any:
    """Ground-motion Stream -> what the sensor records on the LVL (frequency domain).

    Parameters
    ----------
    stream
        ObsPy Stream of ground motion along the sensor's axis (any of displacement,
        velocity or acceleration: the LVL ratio is the same).
    config
        The LVL configuration.
    sensor
        Sensor of ``layout`` (e.g. ``"SP2"``).
    layout
        Sensor layout (default :func:`seislvl.frequency.default_layout`).

    Returns
    -------
    obspy.Stream
        A copy; each trace's ``stats.processing`` records the operation.
    """
    return _apply(stream, config, sensor, layout, False, 0.0)


def remove_lvl_response(
    stream: Any,
    config: LVLConfig,
    *,
    sensor: str,
    layout: SensorLayout | None = None,
    water_level: float = 1e-3,
) -> Any:
    """Correct a Stream for the LVL: divide by the channel's LVL transfer function.

    Parameters
    ----------
    stream : obspy.Stream
        The record of the channel (one or more traces, already in ground units).
    config : LVLConfig
        The LVL configuration.
    sensor : str
        Sensor of ``layout`` the channel records (e.g. ``"SP1"``).
    layout : SensorLayout, optional
        Sensor layout (default :func:`seislvl.frequency.default_layout`).
    water_level
        Fraction of the largest gain below which ``|H|`` is clipped before dividing, so
        frequencies the LVL suppresses are not blown up.

    Returns
    -------
    obspy.Stream
        A corrected copy; each trace's ``stats.processing`` records the correction (sensor,
        water level, the configuration's horizontal modes), as ObsPy's own processing does.
    """
    if not 0 <= water_level < 1:
        raise ConfigError("water_level", water_level, "0 <= water_level < 1")
    return _apply(stream, config, sensor, layout, True, water_level)
