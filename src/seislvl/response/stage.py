"""The LVL in the instrument response: ObsPy responses, poles and zeros, StationXML, FIR
decimation and response removal.

The paper's goal is to put the LVL into the SEIS "dataless" response (Sect. 5.2, 7).  For one
channel the LVL transfer function is single-input single-output: ground motion along the
channel's axis (rigid ground motion, the same under the three feet) to the sensor's output
(:func:`channel_lvl_response`, from :func:`seislvl.frequency.sensors.sensor_response`).  Cross-axis
terms are left out of a response stage by construction.

Poles and zeros (:func:`lvl_poles_zeros`) come from the model itself, not from a fit: the
hysteretic loss ``(1 + i/Q)`` of the ground springs, which has no rational representation, is
replaced by its viscous equivalent at the lower horizontal eigenfrequency ``w_h``: a dashpot
``K_g / (Q w_h)`` in parallel with each ground spring (equal loss at ``w_h``, damping ratio
``1/(2Q)`` times the ground's share of the modal strain energy).  The state-space model of the
21-DOF system then gives the poles (its eigenvalues) and the transmission zeros (generalised
eigenvalues of the Rosenbrock pencil), exactly, for every mode.  The VBB gravity-tilt term of
Eq. 31, which grows as 1/f^2, is not part of the stage (the paper neglects it above 7 Hz; for
rigid ground motion it stays below 1e-4 of the output).

The exported stage is a minimal realisation (:func:`minimal_poles_zeros`): pole-zero pairs
that nearly cancel (modes the channel barely sees) are removed, and the numerically infinite
zeros of the singular pencil (beyond 1e7 rad/s, some in the right half-plane) are absorbed
into the gain.  The normalisation factor ``A0`` is positive and the stage gain carries the
sign, as SEED and StationXML readers expect (ObsPy evaluates ``|A0|``).  One function,
:func:`lvl_channel_export`, builds the stage for a channel, with the channel's orientation
from the inventory, and :func:`write_lvl_inventory` reads the file back and evaluates it with
ObsPy against the model before keeping it.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError
from seislvl.frequency import (
    SensorLayout,
    default_layout,
    sensor_response,
    transfer_matrix,
    with_channel_orientation,
)
from seislvl.frequency.transfer import ground_forcing, platform_output_operator
from seislvl.model import (
    LVLConfig,
    constraint_matrix,
    eigenmodes,
    ground_stiffness,
    mass_matrix,
    structural_stiffness,
)

__all__ = [
    "ChannelResponse",
    "LVLExport",
    "LVLPolesZeros",
    "append_lvl_stage",
    "apply_lvl_response",
    "channel_lvl_response",
    "decimate_like_seis",
    "fetch_inventory",
    "fetch_waveforms",
    "fir_stages",
    "ground_to_counts",
    "lvl_channel_export",
    "lvl_poles_zeros",
    "lvl_response_stage",
    "minimal_poles_zeros",
    "read_channel_response",
    "remove_lvl_response",
    "sensor_for_channel",
    "verify_lvl_response",
    "write_lvl_inventory",
]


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


def read_channel_response(path: str | Path, seed_id: str | None = None) -> ChannelResponse:
    """Read one channel's response from a StationXML or RESP file with ObsPy.

    Parameters
    ----------
    path
        StationXML or SEED RESP file (format detected by ObsPy).
    seed_id
        ``NET.STA.LOC.CHA``; may be omitted when the file holds one channel.

    Raises
    ------
    ConfigError
        If the file cannot be read or the channel is not (uniquely) there.
    """
    import obspy

    try:
        inv = obspy.read_inventory(str(path))
    except Exception as exc:  # ObsPy raises many types for unreadable files
        raise ConfigError(
            "inventory file", str(path), f"a StationXML or RESP file ({exc})"
        ) from None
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
    sid, ch = found[0]
    return ChannelResponse(sid, ch, inv)


def _fdsn_client(data_centre: str, timeout_s: float) -> Any:
    from obspy.clients.fdsn import Client

    if not (math.isfinite(timeout_s) and timeout_s > 0):
        raise ConfigError("timeout_s", timeout_s, "> 0 seconds")
    try:
        return Client(data_centre, timeout=timeout_s)
    except Exception as exc:  # unknown name, unreachable host, bad URL
        raise ConfigError(
            "FDSN data centre", data_centre, f"a reachable FDSN service ({_one_line(exc)})"
        ) from None


def _one_line(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"[:300]


def fetch_inventory(
    *,
    network: str = "XB",
    station: str = "ELYSE",
    location: str = "03",
    channel: str = "BH?",
    data_centre: str = "IPGP",
    timeout_s: float = 60.0,
) -> Any:
    """Fetch channel metadata with responses from an FDSN data centre (needs network access).

    The InSight SEIS products (network XB, station ELYSE) are served by IPGP and IRIS, with
    ObsPy's FDSN client (``obspy.clients.fdsn.Client.get_stations``, ``level="response"``).

    Raises
    ------
    ConfigError
        If the data centre cannot be reached or has no such channel (one line).
    """
    client = _fdsn_client(data_centre, timeout_s)
    try:
        return client.get_stations(
            network=network, station=station, location=location, channel=channel, level="response"
        )
    except Exception as exc:  # connection, HTTP and 'no data' errors all end here
        raise ConfigError(
            "FDSN request",
            f"{data_centre}: {network}.{station}.{location}.{channel}",
            f"a reachable data centre serving that channel ({_one_line(exc)})",
        ) from None


def fetch_waveforms(
    starttime: Any,
    endtime: Any,
    *,
    network: str = "XB",
    station: str = "ELYSE",
    location: str = "03",
    channel: str = "BH?",
    data_centre: str = "IPGP",
    timeout_s: float = 60.0,
) -> Any:
    """Fetch raw waveforms (counts) from an FDSN data centre (needs network access).

    ``starttime``/``endtime`` are anything ``obspy.UTCDateTime`` reads (e.g. the S0173a record
    of the shared data: 2019-05-22T23:19:27 to 2019-05-23T02:24:23).

    Raises
    ------
    ConfigError
        For unreadable times, an unreachable data centre or no data (one line).
    """
    import obspy

    try:
        t1, t2 = obspy.UTCDateTime(starttime), obspy.UTCDateTime(endtime)
    except Exception as exc:  # ObsPy raises several types for bad times
        raise ConfigError("start/end", (starttime, endtime), f"times ({_one_line(exc)})") from None
    if not t2 > t1:
        raise ConfigError("start/end", (str(t1), str(t2)), "end after start")
    client = _fdsn_client(data_centre, timeout_s)
    try:
        return client.get_waveforms(network, station, location, channel, t1, t2)
    except Exception as exc:  # connection, HTTP and 'no data' errors all end here
        raise ConfigError(
            "FDSN request",
            f"{data_centre}: {network}.{station}.{location}.{channel} {t1} - {t2}",
            f"a reachable data centre serving that data ({_one_line(exc)})",
        ) from None


def _layout_without_gravity(layout: SensorLayout | None) -> SensorLayout:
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
    """
    lay = default_layout() if layout is None else layout
    if not gravity:
        lay = _layout_without_gravity(lay)
    k = lay.names.index(lay.sensor(sensor).name)
    h = sensor_response(config, freq_hz, layout=lay)
    return np.einsum("if,i->f", h.values[k], np.array(lay.sensors[k].axis))


@dataclass(frozen=True)
class LVLPolesZeros:
    """Rational (viscous-equivalent) LVL transfer function ``H(s) = k prod(s - z)/prod(s - p)``
    in the Laplace variable ``s`` [rad/s].

    Attributes
    ----------
    zeros, poles
        Complex, in conjugate pairs [rad/s].
    gain
        ``k`` (real).
    reference_hz
        Frequency where the viscous damping equals the hysteretic loss (lower horizontal mode).
    """

    zeros: NDArray[np.complex128]
    poles: NDArray[np.complex128]
    gain: float
    reference_hz: float

    def evaluate(self, freq_hz: ArrayLike) -> NDArray[np.complex128]:
        """``H(2 pi i f)``, (n_freq,)."""
        s = 2j * np.pi * np.atleast_1d(np.asarray(freq_hz, dtype=float))
        num = np.prod(s[:, None] - self.zeros[None, :], axis=1) if self.zeros.size else 1.0
        den = np.prod(s[:, None] - self.poles[None, :], axis=1)
        return self.gain * num / den


def _state_space(config: LVLConfig, sensor_row: NDArray, axis: NDArray, w_ref: float):
    if any(np.isinf(x) for x in (*config.kh_g, *config.kv_g)):
        raise ConfigError(
            "kh_g/kv_g", (config.kh_g, config.kv_g), "finite for a pole-zero representation"
        )
    c = constraint_matrix(config)
    basis = scipy.linalg.null_space(c) if c.shape[0] else np.eye(21)
    m = basis.T @ mass_matrix(config) @ basis
    kg = ground_stiffness(config)
    k = basis.T @ (structural_stiffness(config) + kg) @ basis
    loss = 0.0 if np.isinf(config.q) else 1.0 / (config.q * w_ref)
    damp = loss * (basis.T @ kg @ basis)
    force = ground_forcing(config) @ np.tile(np.eye(3), (3, 1)) @ axis  # (21,)
    b0 = basis.T @ force
    b1 = loss * b0
    n = m.shape[0]
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ damp]])
    b = np.concatenate([minv @ b1, minv @ (b0 - damp @ minv @ b1)])
    cc = np.concatenate([sensor_row @ basis, np.zeros(n)])
    return a, b, cc


def lvl_poles_zeros(
    config: LVLConfig,
    *,
    sensor: str,
    layout: SensorLayout | None = None,
    cancel_rtol: float = 1e-7,
) -> LVLPolesZeros:
    """Poles and zeros of one channel's LVL transfer function (viscous equivalent of Q).

    Parameters
    ----------
    config
        The LVL configuration (finite ground stiffnesses).
    sensor
        Sensor name of ``layout`` (e.g. ``"SP1"``, ``"VBB U"``).
    layout
        Sensor layout (default :func:`seislvl.frequency.sensors.default_layout`).
    cancel_rtol
        Pole-zero pairs closer than this (relative) cancel: modes the channel does not see.

    Returns
    -------
    LVLPolesZeros
    """
    lay = _layout_without_gravity(layout)
    s_obj = lay.sensor(sensor)
    k_idx = lay.names.index(s_obj.name)
    t = transfer_matrix(lay, [1.0])[k_idx, :, 0]  # gravity off: constant
    row = t @ platform_output_operator(config)
    axis = np.array(s_obj.axis)
    w_ref = 2 * np.pi * float(eigenmodes(config).horizontal_frequencies_hz[0])
    a, b, cc = _state_space(config, row, axis, w_ref)
    poles = np.linalg.eigvals(a)
    n = a.shape[0]
    pencil_a = np.block([[a, b[:, None]], [cc[None, :], np.zeros((1, 1))]])
    pencil_b = np.zeros((n + 1, n + 1))
    pencil_b[:n, :n] = np.eye(n)
    alpha, beta = scipy.linalg.eig(pencil_a, pencil_b, right=False, homogeneous_eigvals=True)
    finite = np.abs(beta) > 1e-12 * np.abs(alpha)
    zeros = alpha[finite] / beta[finite]
    # eigenvalues of the singular pencil far beyond every pole are numerically infinite
    zeros = zeros[np.abs(zeros) < 1e3 * np.abs(poles).max()]
    # cancel pole-zero pairs (modes this channel neither excites nor sees)
    poles_left, zeros_left = list(poles), []
    for z in zeros:
        d = np.abs(np.array(poles_left) - z) if poles_left else np.array([])
        j = int(np.argmin(d)) if d.size else -1
        if j >= 0 and d[j] <= cancel_rtol * max(abs(z), 1.0):
            poles_left.pop(j)
        else:
            zeros_left.append(z)
    p, z = np.array(poles_left), np.array(zeros_left)
    s0 = 2j * np.pi * 1.0
    exact = cc @ np.linalg.solve(s0 * np.eye(n) - a, b)
    ratio = np.prod(s0 - z) / np.prod(s0 - p) if z.size else 1.0 / np.prod(s0 - p)
    gain = exact / ratio
    return LVLPolesZeros(z, p, float(gain.real), w_ref / (2 * np.pi))


def minimal_poles_zeros(
    pz: LVLPolesZeros,
    *,
    band_hz: tuple[float, float],
    cancel_tol: float = 3e-3,
    far_factor: float = 100.0,
) -> LVLPolesZeros:
    """A minimal pole-zero realisation of ``pz`` for the band ``band_hz``.

    Two reductions, both bounded on the ``j omega`` axis:

    * a zero within ``cancel_tol * |Re p|`` of a pole ``p`` cancels it: on the imaginary axis
      ``|s - z| / |s - p|`` then stays within ``cancel_tol`` of 1 (``|s - p| >= |Re p|``);
      these are modes the channel barely excites or sees;
    * a pole or zero beyond ``far_factor`` times the band's upper angular frequency is
      replaced by its value at ``s = 0`` (``s - x -> -x``, absorbed into the gain), changing
      the band by about ``1 / far_factor`` at most.  This removes the numerically infinite
      zeros of the Rosenbrock pencil (near 1e8 rad/s, some in the right half-plane).

    Parameters
    ----------
    pz
        Poles and zeros from :func:`lvl_poles_zeros`.
    band_hz
        ``(low, high)`` frequencies the stage is used over [Hz].
    cancel_tol, far_factor
        The two thresholds above.

    Returns
    -------
    LVLPolesZeros
        The reduced realisation; :func:`verify_lvl_response` checks it against the model.
    """
    if not (0 < band_hz[0] < band_hz[1] and math.isfinite(band_hz[1])):
        raise ConfigError("band_hz", band_hz, "0 < low < high, finite")
    if not (0 <= cancel_tol < 0.05):
        raise ConfigError("cancel_tol", cancel_tol, "0 <= cancel_tol < 0.05")
    if not far_factor >= 10:
        raise ConfigError("far_factor", far_factor, ">= 10")
    zeros, poles = list(pz.zeros), list(pz.poles)
    while zeros and poles:
        d = np.array([[abs(p - z) / max(abs(p.real), 1e-300) for p in poles] for z in zeros])
        i, j = np.unravel_index(int(np.argmin(d)), d.shape)
        if d[i, j] > cancel_tol:
            break
        zeros.pop(int(i))
        poles.pop(int(j))
    w_far = far_factor * 2 * np.pi * band_hz[1]
    gain = complex(pz.gain)
    far_z = [z for z in zeros if abs(z) > w_far]
    far_p = [p for p in poles if abs(p) > w_far]
    gain *= np.prod([-z for z in far_z]) / np.prod([-p for p in far_p])
    zeros = [z for z in zeros if abs(z) <= w_far]
    poles = [p for p in poles if abs(p) <= w_far]
    if abs(gain.imag) > 1e-6 * abs(gain):  # far singularities come in conjugate pairs
        raise ConfigError("far singularities", gain, "conjugate pairs (a real gain)")
    return LVLPolesZeros(
        np.array(zeros, dtype=complex), np.array(poles, dtype=complex), gain.real, pz.reference_hz
    )


def lvl_response_stage(
    pz: LVLPolesZeros, *, stage_sequence_number: int = 1, normalization_frequency_hz: float = 1.0
) -> Any:
    """The LVL as an ObsPy ``PolesZerosResponseStage`` (M/S in, M/S out).

    The normalisation factor ``A0 = 1 / |prod(s - z) / prod(s - p)|`` at the normalisation
    frequency is positive; the stage gain ``k / A0`` carries the sign of ``k``, so that
    ``stage_gain * A0 * prod(s - z) / prod(s - p)`` equals ``H(s)`` as SciPy's ``freqs_zpk``
    (``k = A0 * stage_gain``) and ObsPy (which evaluates ``|A0|``) both compute it.  The
    normalisation frequency belongs in the flat band, below the resonances (Sect. 3).  Give
    it a realisation from :func:`minimal_poles_zeros`: the unreduced one has right-half-plane
    zeros near 1e8 rad/s that turn the shape's sign at the normalisation frequency, and the
    stage gain then comes out as -1 for a channel of gain +1.

    Raises
    ------
    ConfigError
        If the normalisation frequency is not a positive number.
    """
    from obspy.core.inventory.response import PolesZerosResponseStage

    if not (math.isfinite(normalization_frequency_hz) and normalization_frequency_hz > 0):
        raise ConfigError("normalization_frequency_hz", normalization_frequency_hz, "> 0")
    s = 2j * np.pi * normalization_frequency_hz
    shape = np.prod(s - pz.zeros) / np.prod(s - pz.poles)
    a0 = float(1.0 / abs(shape))
    stage_gain = float(pz.gain / a0)
    return PolesZerosResponseStage(
        stage_sequence_number=stage_sequence_number,
        stage_gain=stage_gain,
        stage_gain_frequency=normalization_frequency_hz,
        input_units="M/S",
        output_units="M/S",
        pz_transfer_function_type="LAPLACE (RADIANS/SECOND)",
        normalization_frequency=normalization_frequency_hz,
        zeros=[complex(x) for x in pz.zeros],
        poles=[complex(x) for x in pz.poles],
        normalization_factor=a0,
        name="LVL",
        description=f"SEIS leveling system, viscous equivalent of Q at {pz.reference_hz:.2f} Hz",
        input_units_description="Ground velocity along the channel axis",
        output_units_description="Velocity at the sensor",
    )


def append_lvl_stage(inventory: Any, seed_id: str, stage: Any) -> Any:
    """Copy of ``inventory`` with ``stage`` put first in the response of ``seed_id``.

    The other stages are renumbered and the overall sensitivity is recomputed, so the
    response reads ground velocity -> counts through the LVL.

    Raises
    ------
    ConfigError
        If ``seed_id`` is not in the inventory.
    """
    inv = copy.deepcopy(inventory)
    net, sta, loc, cha = seed_id.split(".")
    chans = [
        c
        for n_ in inv.select(network=net, station=sta, location=loc, channel=cha)
        for s in n_
        for c in s
    ]
    if not chans:
        raise ConfigError("seed_id", seed_id, "a channel of the inventory")
    # select() returns views on the same objects: modify them in place
    for ch in chans:
        resp = ch.response
        stages = [copy.deepcopy(stage), *resp.response_stages]
        for i, st in enumerate(stages, start=1):
            st.stage_sequence_number = i
        first = resp.response_stages[0] if resp.response_stages else None
        if first is not None:
            stages[0].output_units = first.input_units
            stages[0].input_units = first.input_units
        resp.response_stages = stages
        f = resp.instrument_sensitivity.frequency if resp.instrument_sensitivity else 1.0
        resp.recalculate_overall_sensitivity(f)
    return inv


_VBB_BANDS = "BHMLS"  # SEED band codes of the VBB channels (U/V/W orientation codes)


def sensor_for_channel(code: str) -> str | None:
    """The default-layout sensor of a SEED channel code: ``"VBB U"`` for ``BHU`` etc.

    Returns ``None`` when the code does not name a VBB (the SPs must be given explicitly:
    on InSight ``EHU`` is the vertical SP, ``EHV``/``EHW`` the horizontal ones).
    """
    if len(code) == 3 and code[-1] in "UVW" and code[0] in _VBB_BANDS:
        return f"VBB {code[-1]}"
    return None


@dataclass(frozen=True)
class LVLExport:
    """The LVL stage of one channel, ready to be written (:func:`lvl_channel_export`).

    Attributes
    ----------
    seed_id
        ``NET.STA.LOC.CHA``.
    sensor
        Sensor of ``layout`` the stage models.
    layout
        The layout used (with the channel's orientation from the inventory by default).
    orientation
        Where the sensor's axis came from, in words.
    config
        The LVL configuration.
    poles_zeros
        The minimal realisation written into the stage.
    full_size
        ``(n_poles, n_zeros)`` of the state-space realisation before reduction.
    stage
        The ObsPy ``PolesZerosResponseStage``.
    inventory
        Copy of the channel's inventory with the stage first in its response.
    original_response
        The channel's response without the LVL.
    band_hz
        Band the stage is checked over [Hz].
    """

    seed_id: str
    sensor: str
    layout: SensorLayout
    orientation: str
    config: LVLConfig
    poles_zeros: LVLPolesZeros
    full_size: tuple[int, int]
    stage: Any
    inventory: Any
    original_response: Any
    band_hz: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        """Summary for JSON output."""
        st = self.stage
        return {
            "seed_id": self.seed_id,
            "sensor": self.sensor,
            "orientation": self.orientation,
            "n_poles": len(st.poles),
            "n_zeros": len(st.zeros),
            "full_n_poles_zeros": list(self.full_size),
            "normalization_factor": st.normalization_factor,
            "normalization_frequency_hz": st.normalization_frequency,
            "stage_gain": st.stage_gain,
            "band_hz": list(self.band_hz),
            "max_singularity_rad_s": float(
                np.abs(np.concatenate([self.poles_zeros.poles, self.poles_zeros.zeros])).max()
            ),
        }


def lvl_channel_export(
    config: LVLConfig,
    channel: ChannelResponse,
    *,
    sensor: str | None = None,
    layout: SensorLayout | None = None,
    use_orientation: bool = True,
    x_azimuth_deg: float = 0.0,
    band_hz: tuple[float, float] | None = None,
) -> LVLExport:
    """The LVL response stage of a channel (Sect. 5.2, 7): one path for the command line and
    the library.

    Parameters
    ----------
    config
        LVL configuration (finite ground stiffnesses).
    channel
        From :func:`read_channel_response`.
    sensor
        Sensor of the layout; default from the channel code (:func:`sensor_for_channel`).
    layout
        Base layout (default :func:`seislvl.frequency.sensors.default_layout`).
    use_orientation
        Take the sensor's axis from the channel's azimuth and dip (default).  A file without
        them (a RESP file) keeps the layout's axis, and ``orientation`` says so.
    x_azimuth_deg
        Geographic azimuth of the LVL's +X axis [deg].
    band_hz
        Band of the stage [Hz]; default 0.01 Hz to 1.25 times the upper horizontal
        resonance (above it the viscous equivalent of Q drifts from the hysteretic model).

    Returns
    -------
    LVLExport

    Raises
    ------
    ConfigError
        If the sensor cannot be told from the channel code, or for invalid values.
    """
    code = channel.seed_id.split(".")[-1]
    if sensor is None:
        sensor = sensor_for_channel(code)
        if sensor is None:
            raise ConfigError(
                "sensor",
                None,
                f"a sensor name for {channel.seed_id} (only VBB U/V/W codes are recognised; "
                "give e.g. SP1, the vertical SP)",
            )
    lay = default_layout() if layout is None else layout
    lay.sensor(sensor)  # unknown names raise here
    ch = channel.channel
    if not use_orientation:
        orientation = "the layout's axis (inventory orientation not used)"
    elif ch.azimuth is None or ch.dip is None:
        orientation = "the layout's axis (the file gives no azimuth/dip)"
    else:
        lay = with_channel_orientation(
            lay, sensor, float(ch.azimuth), float(ch.dip), x_azimuth_deg=x_azimuth_deg
        )
        orientation = (
            f"inventory azimuth {float(ch.azimuth):g} deg, dip {float(ch.dip):g} deg "
            f"(LVL +X at azimuth {x_azimuth_deg:g} deg)"
        )
    f_h = eigenmodes(config).horizontal_frequencies_hz
    if band_hz is None:
        band_hz = (0.01, 1.25 * float(f_h[1]))
    band_hz = (float(band_hz[0]), float(band_hz[1]))
    full = lvl_poles_zeros(config, sensor=sensor, layout=lay)
    pz = minimal_poles_zeros(full, band_hz=band_hz)
    sens = channel.response.instrument_sensitivity
    f_norm = float(sens.frequency) if sens is not None and sens.frequency else 1.0
    if not (band_hz[0] <= f_norm <= 0.1 * float(f_h[0])):
        f_norm = 0.1 * float(f_h[0])  # flat band: a decade below the lower resonance
    stage = lvl_response_stage(pz, normalization_frequency_hz=f_norm)
    inv = append_lvl_stage(channel.inventory, channel.seed_id, stage)
    return LVLExport(
        channel.seed_id,
        sensor,
        lay,
        orientation,
        config,
        pz,
        (len(full.poles), len(full.zeros)),
        stage,
        inv,
        channel.response,
        band_hz,
    )


def _stage_response(stage: Any) -> Any:
    """A one-stage ObsPy ``Response`` (its sensitivity is the stage's, so evalresp's
    sensitivity check agrees)."""
    from obspy.core.inventory.response import InstrumentSensitivity, Response

    sens = InstrumentSensitivity(
        value=abs(stage.stage_gain),
        frequency=stage.stage_gain_frequency,
        input_units=stage.input_units,
        output_units=stage.output_units,
    )
    return Response(instrument_sensitivity=sens, response_stages=[copy.deepcopy(stage)])


def verify_lvl_response(
    export: LVLExport,
    response: Any,
    *,
    n_freq: int = 400,
    gain_tol: float = 0.02,
    phase_tol_deg: float = 2.0,
) -> dict[str, Any]:
    """Compare a response holding the LVL stage with the model over the export's band.

    Three evaluations against seislvl's hysteretic LVL transfer function
    (:func:`channel_lvl_response`): ObsPy's evaluation of the whole response divided by the
    original response (``get_evalresp_response_for_frequencies``), ObsPy's evaluation of
    the LVL stage alone, and SciPy's ``freqs_zpk`` with ``k = A0 * stage_gain``.

    Returns
    -------
    dict
        ``max_gain_error`` (fraction), ``max_phase_error_deg`` and the frequency of each
        for every evaluation, and ``ok`` (all within the tolerances).
    """
    f = np.geomspace(*export.band_hz, n_freq)
    model = channel_lvl_response(export.config, f, sensor=export.sensor, layout=export.layout)
    original = export.original_response.get_evalresp_response_for_frequencies(f, output="VEL")
    whole = response.get_evalresp_response_for_frequencies(f, output="VEL") / original
    stage = response.response_stages[0]
    alone = _stage_response(stage).get_evalresp_response_for_frequencies(f, output="VEL")
    k = stage.normalization_factor * stage.stage_gain
    _, zpk = scipy.signal.freqs_zpk(
        np.array(stage.zeros, dtype=complex), np.array(stage.poles, dtype=complex), k, 2 * np.pi * f
    )
    out: dict[str, Any] = {"band_hz": list(export.band_hz), "ok": True}
    for name, h in (("obspy_response", whole), ("obspy_stage", alone), ("scipy_freqs_zpk", zpk)):
        ratio = h / model
        g = np.abs(np.abs(ratio) - 1)
        ph = np.abs(np.degrees(np.angle(ratio)))
        out[name] = {
            "max_gain_error": float(g.max()),
            "at_hz": float(f[np.argmax(g)]),
            "max_phase_error_deg": float(ph.max()),
            "phase_at_hz": float(f[np.argmax(ph)]),
        }
        out["ok"] &= bool(g.max() <= gain_tol and ph.max() <= phase_tol_deg)
    return out


def write_lvl_inventory(
    export: LVLExport,
    path: str | Path,
    *,
    gain_tol: float = 0.02,
    phase_tol_deg: float = 2.0,
) -> dict[str, Any]:
    """Write the inventory with the LVL stage as StationXML, only if it reads back right.

    The file is written next to ``path`` under a temporary name, read back with ObsPy and
    evaluated (:func:`verify_lvl_response`); it replaces ``path`` only when every
    evaluation is within ``gain_tol`` and ``phase_tol_deg`` over the export's band.

    Returns
    -------
    dict
        The verification.

    Raises
    ------
    ConfigError
        With the numbers, if the file read back differs from the model (nothing is
        written).
    DataError
        If ``path`` cannot be written (nothing is written).
    """
    from seislvl.io_safe import atomic_path

    with atomic_path(Path(path), "output") as tmp:  # renamed into place only if it reads back
        export.inventory.write(str(tmp), format="STATIONXML")
        back = read_channel_response(tmp, export.seed_id)
        check = verify_lvl_response(
            export, back.response, gain_tol=gain_tol, phase_tol_deg=phase_tol_deg
        )
        if not check["ok"]:
            worst = max(
                (check[k] for k in ("obspy_response", "obspy_stage", "scipy_freqs_zpk")),
                key=lambda c: c["max_gain_error"] / gain_tol + c["max_phase_error_deg"],
            )
            raise ConfigError(
                "LVL stage read back",
                f"{100 * worst['max_gain_error']:.2f} % at {worst['at_hz']:.3g} Hz, "
                f"{worst['max_phase_error_deg']:.2f} deg at {worst['phase_at_hz']:.3g} Hz",
                f"within {100 * gain_tol:g} % and {phase_tol_deg:g} deg of the model over "
                f"{export.band_hz[0]:g}-{export.band_hz[1]:g} Hz; nothing written",
            )
    return check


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
    """
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    inst = response.get_evalresp_response_for_frequencies(f, output=output)
    return channel_lvl_response(config, f, sensor=sensor, layout=layout) * inst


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
        ``True``: each FIR is applied (causally, as on board) before keeping every n-th
        sample; ``False``: samples are only picked, so energy above the new Nyquist aliases.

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
        if antialias:
            x = scipy.signal.lfilter(taps / taps.sum(), [1.0], x, axis=-1)
        x = x[..., ::factor]
        fs = fs / factor
    return x, fs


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
    note = (
        f"seislvl {_version()}: "
        + (f"remove_lvl_response(sensor={sensor!r}, water_level={water_level:g})" if invert
           else f"apply_lvl_response(sensor={sensor!r})")
        + f": LVL with horizontal modes at {f_h[0]:.2f}/{f_h[1]:.2f} Hz, "
        + ("divided out" if invert else "applied")
        + " in the frequency domain"
    )  # fmt: skip
    for tr in st:
        n = tr.stats.npts
        nfft = int(2 ** np.ceil(np.log2(2 * n)))
        freqs = np.fft.rfftfreq(nfft, d=tr.stats.delta)
        freqs[0] = freqs[1] * 1e-3  # the LVL is 1 at DC
        h = channel_lvl_response(config, freqs, sensor=sensor, layout=layout)
        if invert:
            floor = water_level * np.abs(h).max()
            mag = np.maximum(np.abs(h), floor)
            h = mag * np.exp(1j * np.angle(h))
            h = 1.0 / h
        spec = np.fft.rfft(tr.data.astype(float), nfft) * h
        tr.data = np.fft.irfft(spec, nfft)[:n]
        tr.stats.setdefault("processing", []).append(note)
    return st


def _version() -> str:
    from seislvl import __version__

    return __version__


def apply_lvl_response(
    stream: Any, config: LVLConfig, *, sensor: str, layout: SensorLayout | None = None
) -> Any:
    """Ground-motion Stream -> what the sensor records on the LVL (frequency domain)."""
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
