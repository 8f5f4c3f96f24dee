"""One channel of the instrument response: read from StationXML or RESP (ObsPy), and the
LVL's transfer function along the channel's sensor (Sects. 2, 5.2).

For one channel the LVL transfer function is single-input single-output: ground motion
along the channel's axis (rigid ground motion, the same under the three feet) to the
sensor's output (:func:`channel_lvl_response`, from
:func:`seislvl.frequency.sensor_response`).  Cross-axis terms are left out of a response
stage by construction.  :func:`ground_to_counts` multiplies it by the instrument response.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import ConfigError, DataError
from seislvl.frequency import SensorLayout, default_layout, sensor_response
from seislvl.io_safe import check_input_file
from seislvl.model import LVLConfig

__all__ = [
    "VBB_BAND_CODES",
    "ChannelResponse",
    "channel_lvl_response",
    "ground_to_counts",
    "layout_without_gravity",
    "read_channel_response",
    "sensor_for_channel",
]

#: SEED band codes of the VBB channels (U/V/W orientation codes).
VBB_BAND_CODES = "BHMLS"


@dataclass(frozen=True)
class ChannelResponse:
    """A channel read from StationXML or RESP.

    Attributes
    ----------
    seed_id
        ``NET.STA.LOC.CHA``.
    channel
        The :class:`obspy.core.inventory.Channel` (azimuth, dip, sample rate, response).
    inventory
        The whole inventory the channel came from.
    """

    seed_id: str
    channel: Any
    inventory: Any

    @property
    def response(self) -> Any:
        """The channel's :class:`obspy.core.inventory.response.Response`."""
        return self.channel.response

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: orientation, rate, stages and overall sensitivity."""
        ch = self.channel
        sens = self.response.instrument_sensitivity

        def num(x: Any) -> float | None:
            return None if x is None else float(x)

        return {
            "seed_id": self.seed_id,
            "azimuth_deg": num(ch.azimuth),
            "dip_deg": num(ch.dip),
            "sample_rate_hz": num(ch.sample_rate),
            "n_stages": len(self.response.response_stages),
            "sensitivity": None if sens is None else num(sens.value),
            "sensitivity_frequency_hz": None if sens is None else num(sens.frequency),
            "input_units": None if sens is None else sens.input_units,
            "output_units": None if sens is None else sens.output_units,
        }

    def format_text(self) -> str:
        """One line: the channel, its orientation and its sensitivity."""
        d = self.to_dict()
        orient = (
            "no azimuth/dip"
            if d["azimuth_deg"] is None or d["dip_deg"] is None
            else f"azimuth {d['azimuth_deg']:g} deg, dip {d['dip_deg']:g} deg"
        )
        sens = (
            "no overall sensitivity"
            if d["sensitivity"] is None
            else f"sensitivity {d['sensitivity']:.6g} {d['output_units']}/{d['input_units']} "
            f"at {d['sensitivity_frequency_hz']:g} Hz"
        )
        return f"{self.seed_id}: {orient}, {d['n_stages']} stages, {sens}"

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None, *, freq_hz: ArrayLike | None = None) -> Plot:
        """Gain of the whole response to ground velocity (ObsPy's evaluation), by
        :func:`seislvl.plotting.plot_transfer_gain`; returns the Plot.

        ``freq_hz`` defaults to 0.01 Hz up to the channel's Nyquist frequency (50 Hz when
        the file gives no rate).
        """
        from seislvl.frequency import TransferFunction
        from seislvl.plotting import plot_transfer_gain

        if freq_hz is None:
            rate = self.channel.sample_rate
            freq_hz = np.geomspace(0.01, 0.5 * float(rate) if rate else 50.0, 400)
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        h = self.response.get_evalresp_response_for_frequencies(f, output="VEL")
        tf = TransferFunction(f, h[None, None, :], (self.seed_id,), ("ground velocity",))
        return plot_transfer_gain(
            tf, [(self.seed_id, "ground velocity")], ax=ax, title=self.format_text()
        )


def read_channel_response(
    path: str | Path, seed_id: str | None = None, *, time: Any = None
) -> ChannelResponse:
    """Read one channel's response from a StationXML or RESP file with ObsPy.

    Parameters
    ----------
    path
        StationXML or SEED RESP file (format detected by ObsPy).
    seed_id
        ``NET.STA.LOC.CHA``; may be omitted when the file holds one channel.
    time
        Anything ``obspy.UTCDateTime`` reads: the channel epoch in force then (a file may
        hold several, each with its own response); default the file's first epoch.

    Raises
    ------
    ConfigError
        If the channel is not (uniquely) there.
    DataError
        If the file cannot be read, or the channel has no response, no stages or no overall
        sensitivity.
    """
    import obspy

    check_input_file(path, "inventory file")  # a FIFO would block ObsPy
    try:
        inv = obspy.read_inventory(str(path))
    except Exception as exc:  # ObsPy raises many types for unreadable files
        raise DataError("inventory file", str(path), f"a StationXML or RESP file ({exc})") from None
    found = []
    for net in inv:
        for sta in net:
            for ch in sta:
                sid = f"{net.code}.{sta.code}.{ch.location_code}.{ch.code}"
                if seed_id is None or sid == seed_id:
                    found.append((sid, ch))
    if seed_id is None and len({sid for sid, _ in found}) > 1:
        raise ConfigError("seed_id", None, f"one of {', '.join(sorted({s for s, _ in found}))}")
    if not found:
        raise ConfigError("seed_id", seed_id, f"a channel of {path}")
    if time is not None:
        try:
            t = obspy.UTCDateTime(time)
        except Exception as exc:  # ObsPy raises several types for bad times
            raise ConfigError("time", time, f"a time ObsPy reads ({exc})") from None
        found = [(sid, ch) for sid, ch in found
                 if ch.start_date <= t and (ch.end_date is None or t <= ch.end_date)]  # fmt: skip
        if not found:
            raise ConfigError("time", str(t), f"a time within an epoch of {seed_id or path}")
    sid, ch = found[0]
    _check_response(sid, ch)
    return ChannelResponse(sid, ch, inv)


def _check_response(sid: str, channel: Any) -> None:
    """Refuse a channel whose response cannot carry the LVL stage: none, no stages, or no
    overall sensitivity (a truncated RESP file)."""
    response = getattr(channel, "response", None)
    if response is None:
        raise DataError(sid, "no response", "a channel with its instrument response")
    if not response.response_stages:
        raise DataError(sid, "a response without stages", "a response with its stages")
    sens = response.instrument_sensitivity
    if sens is None or not sens.value:
        raise DataError(
            sid, "no overall sensitivity", "a complete response (the file may be truncated)"
        )


def sensor_for_channel(code: str) -> str | None:
    """The default-layout sensor of a SEED channel code: ``"VBB U"`` for ``BHU`` etc.

    Returns ``None`` when the code does not name a VBB (the SPs must be given explicitly:
    on InSight ``EHU`` is the vertical SP, ``EHV``/``EHW`` the horizontal ones).
    """
    if len(code) == 3 and code[-1] in "UVW" and code[0] in VBB_BAND_CODES:
        return f"VBB {code[-1]}"
    return None


def layout_without_gravity(layout: SensorLayout | None) -> SensorLayout:
    """``layout`` (default :func:`seislvl.frequency.default_layout`) with the VBB
    gravity-tilt term of Eq. 31 switched off, as in the response stage."""
    lay = default_layout() if layout is None else layout
    return replace(lay, gravity_m_s2=0.0)


def channel_lvl_response(
    config: LVLConfig,
    freq_hz: ArrayLike,
    *,
    sensor: str,
    layout: SensorLayout | None = None,
    gravity: bool = False,
) -> NDArray[np.complex128]:
    """LVL transfer function of one channel: ground motion along the sensor's axis to the
    sensor's output (hysteretic Q), dimensionless, shape (n_freq,).

    ``gravity=False`` (default) leaves out the VBB gravity-tilt term, as the response stage
    does.

    Parameters
    ----------
    config : LVLConfig
        The LVL configuration (its ``q`` sets the attenuation).
    freq_hz : array_like of float
        Frequencies [Hz].
    sensor : str
        Sensor of ``layout`` (e.g. ``"SP1"``, ``"VBB U"``).
    layout : SensorLayout, optional
        Sensor layout (default :func:`seislvl.frequency.default_layout`).
    gravity : bool, default False
        Keep the VBB gravity-tilt term of Eq. 31.

    Returns
    -------
    ndarray of complex
        (n_freq,) sensor output per ground motion along its axis.
    """
    lay = default_layout() if layout is None else layout
    if not gravity:
        lay = layout_without_gravity(lay)
    k = lay.names.index(lay.sensor(sensor).name)
    h = sensor_response(config, freq_hz, layout=lay)
    return np.einsum("if,i->f", h.values[k], np.array(lay.sensors[k].axis))


def ground_to_counts(
    config: LVLConfig,
    response: Any,
    freq_hz: ArrayLike,
    *,
    sensor: str,
    layout: SensorLayout | None = None,
    output: str = "VEL",
) -> NDArray[np.complex128]:
    """Ground motion -> counts: seislvl's LVL transfer function times the instrument response.

    ``output`` is the ground-motion quantity of ObsPy's evaluation (``"DISP"``, ``"VEL"``,
    ``"ACC"``); the LVL ratio is the same for all three.

    Parameters
    ----------
    config : LVLConfig
        The LVL configuration.
    response : obspy.core.inventory.response.Response
        The channel's instrument response.
    freq_hz : array_like of float
        Frequencies [Hz].
    sensor : str
        Sensor of ``layout`` the channel records.
    layout : SensorLayout, optional
        Sensor layout (default :func:`seislvl.frequency.default_layout`).
    output : {"DISP", "VEL", "ACC"}, default "VEL"
        Ground-motion quantity of the evaluation.

    Returns
    -------
    ndarray of complex
        (n_freq,) counts per unit of ground motion along the sensor's axis.
    """
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    inst = response.get_evalresp_response_for_frequencies(f, output=output)
    return channel_lvl_response(config, f, sensor=sensor, layout=layout) * inst
