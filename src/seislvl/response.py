"""The LVL in the instrument response: ObsPy responses, poles and zeros, StationXML, FIR
decimation and response removal.

The paper's goal is to put the LVL into the SEIS "dataless" response (Sect. 5.2, 7).  For one
channel the LVL transfer function is single-input single-output: ground motion along the
channel's axis (rigid ground motion, the same under the three feet) to the sensor's output
(:func:`channel_lvl_response`, from :func:`seislvl.sensors.sensor_response`).  Cross-axis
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
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from seislvl.config import LVLConfig
from seislvl.errors import ConfigError
from seislvl.matrices import (
    constraint_matrix,
    ground_stiffness,
    mass_matrix,
    structural_stiffness,
)
from seislvl.modes import eigenmodes
from seislvl.sensors import SensorLayout, default_layout, sensor_response, transfer_matrix
from seislvl.transfer import _forcing, platform_output_operator

__all__ = [
    "ChannelResponse",
    "LVLPolesZeros",
    "append_lvl_stage",
    "apply_lvl_response",
    "channel_lvl_response",
    "decimate_like_seis",
    "fetch_inventory",
    "fir_stages",
    "ground_to_counts",
    "lvl_poles_zeros",
    "lvl_response_stage",
    "read_channel_response",
    "remove_lvl_response",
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

    The InSight SEIS products (network XB, station ELYSE) are served by IPGP and IRIS.

    Raises
    ------
    ConfigError
        If the data centre cannot be reached or has no such channel.
    """
    from obspy.clients.fdsn import Client

    try:
        client = Client(data_centre, timeout=timeout_s)
        return client.get_stations(
            network=network, station=station, location=location, channel=channel, level="response"
        )
    except Exception as exc:  # connection, HTTP and 'no data' errors all end here
        raise ConfigError(
            "FDSN request",
            f"{data_centre}: {network}.{station}.{location}.{channel}",
            f"a reachable data centre serving that channel ({type(exc).__name__}: {exc})",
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
    force = _forcing(config) @ np.tile(np.eye(3), (3, 1)) @ axis  # (21,)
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
        Sensor layout (default :func:`seislvl.sensors.default_layout`).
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


def lvl_response_stage(
    pz: LVLPolesZeros, *, stage_sequence_number: int = 1, normalization_frequency_hz: float = 1.0
) -> Any:
    """The LVL as an ObsPy ``PolesZerosResponseStage`` (M/S in, M/S out).

    ``stage_gain`` is ``|H|`` at the normalisation frequency (signed as ``Re H``, +1 for the
    LVL at low frequency) and ``normalization_factor`` ``A0 = k / stage_gain``, so that
    ``|A0 prod(s - z)/prod(s - p)| = 1`` there, as StationXML expects.  A right-half-plane
    zero (the sensors off the centre see rotation) makes ``A0`` negative.
    """
    from obspy.core.inventory.response import PolesZerosResponseStage

    s = 2j * np.pi * normalization_frequency_hz
    shape = np.prod(s - pz.zeros) / np.prod(s - pz.poles)
    h = pz.gain * shape
    stage_gain = float(abs(h) if h.real >= 0 else -abs(h))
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
        normalization_factor=float(pz.gain / stage_gain),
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
    return st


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
        A corrected copy.
    """
    if not 0 <= water_level < 1:
        raise ConfigError("water_level", water_level, "0 <= water_level < 1")
    return _apply(stream, config, sensor, layout, True, water_level)
