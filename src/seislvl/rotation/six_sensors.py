"""LVL motion from the six SEIS sensors (Sect. 5.2, Eq. 22 inverted, with Eq. 31).

* :func:`through_feet`: a transfer function of the feet inputs applied to a record's ground
  motion (the model's platform response, or the six sensor outputs).
* :func:`lvl_motion_from_sensors`: ground motion under each foot -> LVL response -> the six
  sensor outputs (VBB rotation sensitivity on) -> decimation to 100 sps -> the inverse of the
  transfer matrix (Eq. 22) -> LVL acceleration and rotation rate.
* :func:`lvl_motion_from_outputs`: the inversion alone, on six recorded outputs.
* MiniSEED: :func:`six_sensor_stream` writes six outputs with InSight-like channel codes,
  :func:`outputs_from_stream` reads them back in a layout's order (:func:`channel_names`
  names them), and :func:`rotation_stream` gives the recovered rotation rates as ``?J?``
  channels.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.dsp import fft_apply, integrate
from seislvl.errors import ConfigError, DataError
from seislvl.frequency import SensorLayout, default_layout, sensor_response, transfer_matrix
from seislvl.model import LVLConfig
from seislvl.rotation.hp3 import HP3Record, check_feet

__all__ = [
    "MIN_INVERSION_FREQ_HZ",
    "SP_LOCATIONS",
    "VBB_LOCATIONS",
    "LVLMotion",
    "channel_names",
    "decimate_records",
    "lvl_motion_from_outputs",
    "lvl_motion_from_sensors",
    "outputs_from_stream",
    "rotation_stream",
    "six_sensor_stream",
    "through_feet",
]

#: Below this frequency the six-sensor inversion is not attempted: the VBB gravity term of
#: Eq. 31 grows as 1/f^2 and makes the transfer matrix singular (cond ~ 1e17 near 0 Hz); the
#: paper itself finds rotation analysis possible only above 5-10 Hz (Sect. 5.2) [Hz].
MIN_INVERSION_FREQ_HZ = 1.0

#: Location codes of the InSight VBB (02: 20 sps, 03: 10 sps) and SP (65: 100 sps, 67: 20 sps)
#: channels; six-sensor records are matched to the layout by them and by the component.
VBB_LOCATIONS = ("00", "01", "02", "03", "04", "05", "06", "07", "08", "09")
SP_LOCATIONS = ("60", "61", "62", "63", "64", "65", "66", "67", "68", "69")
_SENSOR_OF = {("VBB", "U"): "VBB U", ("VBB", "V"): "VBB V", ("VBB", "W"): "VBB W",
              ("SP", "U"): "SP1", ("SP", "V"): "SP2", ("SP", "W"): "SP3"}  # fmt: skip


@dataclass(frozen=True)
class LVLMotion:
    """LVL acceleration and rotation rate recovered from the six sensors.

    Attributes
    ----------
    fs_hz
        Sampling rate after decimation [Hz].
    acceleration
        (3, n) at the assembly CoG [m/s^2].
    rotation_rate
        (3, n) [rad/s].
    outputs
        (6, n) the sensor outputs that were inverted [m/s^2].
    """

    fs_hz: float
    acceleration: NDArray[np.float64]
    rotation_rate: NDArray[np.float64]
    outputs: NDArray[np.float64]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: rate, length and RMS values per axis (no traces)."""
        rms = lambda x: np.sqrt(np.mean(np.square(x), axis=-1)).tolist()  # noqa: E731
        return {
            "fs_hz": float(self.fs_hz),
            "samples": int(self.acceleration.shape[-1]),
            "rms_acceleration_m_s2": rms(self.acceleration),
            "rms_rotation_rate_rad_s": rms(self.rotation_rate),
            "rms_outputs_m_s2": rms(self.outputs),
        }

    def format_text(self) -> str:
        """The RMS acceleration and rotation rate about each axis."""
        d = self.to_dict()
        acc = " / ".join(f"{v:.3g}" for v in d["rms_acceleration_m_s2"])
        rate = " / ".join(f"{v:.3g}" for v in d["rms_rotation_rate_rad_s"])
        return "\n".join(
            [
                f"LVL motion from the six sensors (Eq. 22): {d['samples']} samples at "
                f"{self.fs_hz:g} sps",
                f"  RMS acceleration X / Y / Z: {acc} m/s^2",
                f"  RMS rotation rate X / Y / Z: {rate} rad/s",
            ]
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None, *, quantity: str = "rotation_rate") -> Plot:
        """The rotation rate (or, with ``quantity="acceleration"``, the acceleration) about
        each axis against time (:func:`seislvl.plotting.plot_motion`).

        Raises
        ------
        ConfigError
            For another ``quantity``.
        """
        from seislvl.plotting import plot_motion

        return plot_motion(
            self, quantity, title="LVL motion from the six sensors", prefix="", ax=ax
        )


def through_feet(
    record: HP3Record, transfer: Callable[[NDArray[np.float64]], ArrayLike]
) -> NDArray[np.float64]:
    """A transfer function of the feet inputs applied to the feet's ground acceleration.

    Parameters
    ----------
    record
        Ground displacement under the three feet.
    transfer
        ``transfer(freq_hz) -> (n_out, 9, n_freq)`` per ground acceleration of foot 1 x, y,
        z, foot 2 ... (the ``inputs="feet"`` of :func:`seislvl.frequency.frequency_response`
        and :func:`seislvl.frequency.sensor_response`).  The 0 Hz bin is evaluated at a
        thousandth of the first bin, where such responses are finite.

    Returns
    -------
    ndarray
        (n_out, n) at the record's rate (:func:`seislvl.dsp.fft_apply`).
    """

    def response(f: NDArray, spectrum: NDArray) -> NDArray:
        f = f.copy()
        if f.size > 1:
            f[0] = f[1] * 1e-3
        acc = spectrum * (2j * np.pi * f) ** 2
        return np.einsum("sif,if->sf", np.asarray(transfer(f)), acc)

    return fft_apply(record.displacement.reshape(9, -1), record.fs_hz, response)


def decimate_records(
    records: ArrayLike, fs_hz: float, to_hz: float | None
) -> tuple[NDArray[np.float64], float]:
    """Zero-phase FIR anti-alias filter and decimation to ``to_hz`` (500 -> 100 sps).

    ``None`` (or ``to_hz == fs_hz``) keeps the records as they are.

    Parameters
    ----------
    records : array_like of float
        (..., n) records, decimated along the last axis.
    fs_hz : float
        Their sampling rate [Hz].
    to_hz : float or None
        The new rate [Hz]; ``None`` keeps ``fs_hz``.

    Returns
    -------
    records, fs_hz
        (..., n / q) and the new rate.

    Raises
    ------
    ConfigError
        If ``fs_hz / to_hz`` is not an integer >= 1.
    """
    y = np.asarray(records, dtype=float)
    if to_hz is None:
        return y, float(fs_hz)
    q = fs_hz / to_hz if to_hz > 0 else math.nan
    if not (math.isfinite(q) and q >= 1 and abs(q - round(q)) <= 1e-9):
        raise ConfigError("decimate_to_hz", to_hz, f"{fs_hz:g} / an integer")
    if round(q) == 1:
        return y, float(fs_hz)
    return scipy.signal.decimate(y, round(q), ftype="fir", zero_phase=True, axis=-1), float(to_hz)


def lvl_motion_from_sensors(
    config: LVLConfig,
    record: HP3Record,
    *,
    layout: SensorLayout | None = None,
    decimate_to_hz: float | None = 100.0,
    min_freq_hz: float = MIN_INVERSION_FREQ_HZ,
) -> LVLMotion:
    """Ground motion under the feet -> six sensor outputs -> (decimation) -> Eq. 22 inverted.

    The decimation is a zero-phase FIR anti-alias filter and a factor ``fs / decimate_to_hz``
    (500 -> 100 sps, :func:`decimate_records`); ``None`` keeps the record's rate.  Frequencies
    below ``min_freq_hz`` are not inverted (set to zero, see :data:`MIN_INVERSION_FREQ_HZ`).

    Parameters
    ----------
    config : LVLConfig
        The LVL configuration driven at its feet.
    record : HP3Record
        Ground displacement under the feet [m] (:func:`~seislvl.rotation.hp3_wavefield`).
    layout : SensorLayout, optional
        The six sensors (default :func:`seislvl.frequency.default_layout`).
    decimate_to_hz : float or None, default 100.0
        Rate of the sensor outputs [Hz] (the SEIS 100 sps, Sect. 6); ``None`` keeps the
        record's.
    min_freq_hz : float
        Lowest frequency inverted [Hz] (:data:`MIN_INVERSION_FREQ_HZ`).

    Returns
    -------
    LVLMotion
        The acceleration [m/s^2] and rotation rate [rad/s] recovered, and the outputs.

    Raises
    ------
    ConfigError
        If the decimation factor is not an integer, or the record's feet are not the
        configuration's (:func:`~seislvl.rotation.hp3.check_feet`).
    """
    check_feet(config, record.feet_xy)
    layout = default_layout() if layout is None else layout
    y = through_feet(
        record, lambda f: sensor_response(config, f, layout=layout, inputs="feet").values
    )
    y, fs = decimate_records(y, record.fs_hz, decimate_to_hz)
    return lvl_motion_from_outputs(y, fs, layout=layout, min_freq_hz=min_freq_hz)


def lvl_motion_from_outputs(
    outputs: ArrayLike,
    fs_hz: float,
    *,
    layout: SensorLayout | None = None,
    min_freq_hz: float = MIN_INVERSION_FREQ_HZ,
) -> LVLMotion:
    """Eq. 22 (with Eq. 31) inverted on six recorded sensor outputs.

    Parameters
    ----------
    outputs
        (6, n) accelerations along the sensor axes [m/s^2], in the order of ``layout``.
    fs_hz
        Their sampling rate.
    layout
        The six sensors (default :func:`seislvl.frequency.default_layout`).
    min_freq_hz
        Frequencies below it are not inverted (:data:`MIN_INVERSION_FREQ_HZ`).

    Raises
    ------
    ConfigError
        For a wrong shape, non-finite samples or an invalid ``min_freq_hz``.

    Notes
    -----
    The transfer matrix is solved bin by bin on the padded grid of
    :func:`seislvl.dsp.fft_apply`; the angular acceleration is then integrated
    (:func:`seislvl.dsp.integrate`) to the rotation rate.
    """
    layout = default_layout() if layout is None else layout
    y = np.asarray(outputs, dtype=float)
    if y.ndim != 2 or len(layout.sensors) != 6 or y.shape[0] != 6 or y.shape[1] < 16:
        raise ConfigError("outputs", y.shape, "(6, n >= 16): one row per sensor of the layout")
    if not np.all(np.isfinite(y)):
        raise ConfigError("outputs", "NaN or inf samples", "finite samples")
    if not (math.isfinite(fs_hz) and fs_hz > 0):
        raise ConfigError("fs_hz", fs_hz, "> 0")
    if not (math.isfinite(min_freq_hz) and 0 < min_freq_hz < fs_hz / 2):
        raise ConfigError("min_freq_hz", min_freq_hz, f"0 < value < {fs_hz / 2:g} Hz")

    def invert(f: NDArray, spectrum: NDArray) -> NDArray:
        keep = f >= min_freq_hz
        x = np.zeros((6, f.size), dtype=complex)
        t = np.moveaxis(transfer_matrix(layout, f[keep]), -1, 0)
        x[:, keep] = np.linalg.solve(t, spectrum[:, keep].T[..., None])[..., 0].T
        return x

    motion = fft_apply(y, fs_hz, invert)
    return LVLMotion(float(fs_hz), motion[:3], integrate(motion[3:], fs_hz), y)


def six_sensor_stream(
    outputs: ArrayLike, fs_hz: float, *, network: str = "XX", station: str = "LVL"
) -> Any:
    """Six sensor outputs as an ObsPy Stream with InSight-like codes.

    VBB U/V/W at location 02 (``?HU``/``?HV``/``?HW``), SP1/SP2/SP3 at location 65 (the same
    components), in m/s^2, in the default layout's order; band code H at 80 sps and above,
    else B.

    Parameters
    ----------
    outputs : array_like of float
        (6, n) sensor outputs [m/s^2], VBB U, V, W, SP1, SP2, SP3.
    fs_hz : float
        Sampling rate [Hz].
    network, station : str
        SEED network and station codes (default ``XX``, ``LVL``).

    Returns
    -------
    obspy.Stream
        Six traces.
    """
    import obspy

    band = "H" if fs_hz >= 80 else "B"
    y = np.asarray(outputs, dtype=float)
    traces = []
    for k, (loc, comp) in enumerate([("02", c) for c in "UVW"] + [("65", c) for c in "UVW"]):
        hdr = {"network": network, "station": station, "location": loc,
               "channel": f"{band}H{comp}", "sampling_rate": fs_hz}  # fmt: skip
        traces.append(obspy.Trace(y[k].copy(), header=hdr))
    return obspy.Stream(traces)


def _matched_traces(stream: Any, layout: SensorLayout) -> list[Any]:
    """The traces of ``layout``'s sensors, in its order (see :func:`outputs_from_stream`)."""
    found: dict[str, Any] = {}
    for tr in stream:
        loc, comp = tr.stats.location, tr.stats.channel[-1:]
        kind = "VBB" if loc in VBB_LOCATIONS else "SP" if loc in SP_LOCATIONS else None
        name = _SENSOR_OF.get((kind, comp)) if kind else None
        if name is None:
            continue
        if name in found:
            raise DataError(f"{tr.id}", "a second trace", "one trace per sensor (merge gaps first)")
        found[name] = tr
    missing = [n for n in layout.names if n not in found]
    if missing:
        raise DataError(
            "record",
            f"no channel for {', '.join(missing)}",
            "VBB U/V/W at location 0x and SP U/V/W at 6x",
        )
    return [found[n] for n in layout.names]


def channel_names(stream: Any, layout: SensorLayout) -> tuple[str, ...]:
    """``"SP2 (XX.LVL.65.HHV)"``: each sensor of ``layout`` with the SEED id of its trace.

    Raises
    ------
    DataError
        For a missing or duplicated channel (as :func:`outputs_from_stream`).
    """
    return tuple(
        f"{name} ({tr.id})"
        for name, tr in zip(layout.names, _matched_traces(stream, layout), strict=True)
    )


def outputs_from_stream(stream: Any, layout: SensorLayout) -> tuple[NDArray[np.float64], float]:
    """Six sensor outputs (6, n) in ``layout``'s order from a Stream, and their rate.

    Channels are matched by location code (VBB: 0x, SP: 6x, as on InSight) and component
    (U, V, W; SP1 is the vertical SP ?HU).

    Raises
    ------
    DataError
        For a missing or duplicated channel, unequal rates, start times or lengths, gaps or
        non-finite samples.
    """
    trs = _matched_traces(stream, layout)
    fs = {float(t.stats.sampling_rate) for t in trs}
    starts = {float(t.stats.starttime.timestamp) for t in trs}
    lengths = {t.stats.npts for t in trs}
    if len(fs) != 1:
        raise DataError("sampling_rate", sorted(fs), "the same for the six channels")
    rate = fs.pop()
    if max(starts) - min(starts) > 0.5 / rate or len(lengths) != 1:
        raise DataError("start/length", (sorted(starts), sorted(lengths)), "aligned traces")
    if any(np.ma.isMaskedArray(t.data) for t in trs):
        raise DataError("record", "gaps (masked traces)", "complete, finite traces")
    y = np.array([np.asarray(t.data, dtype=float) for t in trs])
    if not np.all(np.isfinite(y)):
        raise DataError("record", "gaps or non-finite samples", "complete, finite traces")
    for t, row in zip(trs, y, strict=True):  # a dead sensor would be inverted as no motion
        if np.ptp(row) == 0:
            raise DataError(t.id, "a constant (dead) channel", "six live channels")
    return y, rate


def rotation_stream(motion: LVLMotion, *, network: str = "XX", station: str = "LVL") -> Any:
    """The recovered rotation rates as MiniSEED-ready traces with the SEED rotation instrument
    code J: ``?J1``, ``?J2``, ``?JZ`` about the LVL's X, Y and Z axes [rad/s], location 00.

    Parameters
    ----------
    motion : LVLMotion
        From :func:`lvl_motion_from_sensors` or :func:`lvl_motion_from_outputs`.
    network, station : str
        SEED network and station codes (default ``XX``, ``LVL``).

    Returns
    -------
    obspy.Stream
        Three traces [rad/s].
    """
    import obspy

    band = "H" if motion.fs_hz >= 80 else "B"
    return obspy.Stream(
        [
            obspy.Trace(
                np.asarray(motion.rotation_rate[k], dtype=float).copy(),
                header={
                    "network": network,
                    "station": station,
                    "location": "00",
                    "channel": f"{band}J{comp}",
                    "sampling_rate": motion.fs_hz,
                },
            )
            for k, comp in enumerate("12Z")
        ]
    )
