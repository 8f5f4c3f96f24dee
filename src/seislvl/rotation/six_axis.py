"""Six-axis rotational seismology with SEIS (Sect. 5.2, Eqs. 20-22, Table 3, Figs. 23-26).

* :func:`rotation_from_feet`: the transverse rotation rate by finite differences of the
  vertical ground velocity between the feet (Eq. 21; a plane fitted through the three feet),
  optionally corrected for the 1/sqrt(r) geometric spreading across the tripod, and the
  vertical velocity as the mean of the feet.  :func:`rotation_from_feet_obspy` computes the
  same with ObsPy's ``array_rotation_strain`` (Spudich et al.) for a cross-check.
* :func:`lvl_motion_from_sensors`: ground motion under each foot -> LVL response -> the six
  sensor outputs (VBB rotation sensitivity on) -> decimation to 100 sps -> the inverse of the
  transfer matrix (Eq. 22) -> LVL acceleration and rotation rate.
* :func:`fit_phase_velocity`: Eq. 20, ``rotation rate = vertical acceleration / c``, fitted by
  least squares after a zero-phase 5th-order Butterworth band-pass (Fig. 23: 10-20 and
  30-40 Hz).
* :func:`calibration_monte_carlo`: Table 3's calibration errors drawn at random, the
  perturbed transfer matrix applied to the true LVL motion and inverted with the nominal one:
  error spectra, RMS error ratios and phase-velocity histograms (Figs. 24-26), plus a
  one-at-a-time analysis naming the largest error sources.

Sign conventions: the rotation-rate vector is ``(dv_z/dy, -dv_z/dx, 0)`` (free surface), and
the transverse axis is ``z x p`` with ``p`` the propagation direction, so that for a plane
Rayleigh wave the transverse rotation rate equals ``+a_z / c``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.signal
from numpy.typing import NDArray

from seislvl.errors import ConfigError
from seislvl.frequency import (
    Sensor,
    SensorLayout,
    default_layout,
    frequency_response,
    sensor_response,
    transfer_matrix,
)
from seislvl.model import LVLConfig
from seislvl.rotation.ground_frame import platform_rigid_response, solve_rigid
from seislvl.rotation.hp3 import HP3Record

__all__ = [
    "CALIBRATION_ERRORS",
    "MIN_INVERSION_FREQ_HZ",
    "SP_LOCATIONS",
    "VBB_LOCATIONS",
    "CalibrationResult",
    "FeetRotation",
    "LVLMotion",
    "PhaseVelocityFit",
    "calibration_monte_carlo",
    "fit_phase_velocity",
    "layout_sensitivity",
    "lvl_motion_from_outputs",
    "lvl_motion_from_sensors",
    "outputs_from_stream",
    "rotation_from_feet",
    "rotation_from_feet_obspy",
    "rotation_stream",
    "six_sensor_stream",
    "transverse_axis",
]

#: Table 3 (one standard deviation): positions [m], azimuth and dip [deg], gain and VBB
#: rotation sensitivity [fraction].
CALIBRATION_ERRORS = {
    "vbb_position_m": 500e-6,
    "sp_position_m": 250e-6,
    "vbb_azimuth_deg": 0.05,
    "sp_azimuth_deg": 0.05,
    "vbb_dip_deg": 0.1,
    "sp_dip_deg": 0.05,
    "vbb_gain": 0.0025,
    "sp_gain": 0.0025,
    "vbb_rotation_sensitivity": 0.05,
}


def _derivative(x: NDArray, fs: float, order: int = 1) -> NDArray:
    """Spectral time derivative along the last axis (zero-padded)."""
    n = x.shape[-1]
    nfft = int(2 ** math.ceil(math.log2(2 * n)))
    f = np.fft.rfftfreq(nfft, 1.0 / fs)
    return np.fft.irfft(np.fft.rfft(x, nfft) * (2j * np.pi * f) ** order, nfft)[..., :n]


def _integrate(x: NDArray, fs: float) -> NDArray:
    n = x.shape[-1]
    nfft = int(2 ** math.ceil(math.log2(2 * n)))
    f = np.fft.rfftfreq(nfft, 1.0 / fs)
    w = 2j * np.pi * f
    w[0] = np.inf
    return np.fft.irfft(np.fft.rfft(x, nfft) / w, nfft)[..., :n]


@dataclass(frozen=True)
class FeetRotation:
    """Rotation and translation at the LVL centre from the three feet.

    Attributes
    ----------
    fs_hz
        Sampling rate.
    vertical_velocity, vertical_acceleration
        Mean of the feet, (n,) [m/s, m/s^2].
    rotation_rate
        (3, n) ``(dv_z/dy, -dv_z/dx, (dv_y/dx - dv_x/dy) / 2)`` [rad/s]: the two tilts from
        the vertical motion (free surface) and the rotation about the vertical from the
        horizontal motion.
    transverse_rate
        (n,) rotation rate about the transverse axis ``z x p`` [rad/s] (Eq. 21).
    """

    fs_hz: float
    vertical_velocity: NDArray[np.float64]
    vertical_acceleration: NDArray[np.float64]
    rotation_rate: NDArray[np.float64]
    transverse_rate: NDArray[np.float64]


def transverse_axis(record: HP3Record) -> NDArray:
    """Unit transverse axis ``z x p`` of a record (``p`` from the source to the centre)."""
    p = -record.source_xy / np.linalg.norm(record.source_xy)
    return np.array([-p[1], p[0], 0.0])  # z x p


def rotation_from_feet(record: HP3Record, *, geometric_correction: bool = True) -> FeetRotation:
    """Transverse rotation rate by finite differences between the feet (Eq. 21).

    ``geometric_correction`` scales each foot's vertical velocity by ``sqrt(r_i / r_0)`` (the
    paper's correction of the 1/sqrt(d) spreading, ``r_0`` the source-centre distance) before
    the differences, so that the gradient is the phase gradient.  The rotation about the
    vertical comes from a plane fitted through the feet's horizontal velocities, without that
    correction (Love-type motion; it equals ObsPy's ``array_rotation_strain`` ``ts_w3``).

    Raises
    ------
    ConfigError
        If the three feet are collinear.
    """
    fs = record.fs_hz
    vz = _derivative(record.displacement[:, 2], fs)  # (3, n)
    if geometric_correction:
        r = np.linalg.norm(record.feet_xy - record.source_xy, axis=1)
        vz = vz * np.sqrt(r / np.linalg.norm(record.source_xy))[:, None]
    a = np.column_stack([np.ones(3), record.feet_xy])
    if not abs(np.linalg.det(a)) > 1e-9 * max(1.0, float(np.abs(a).max()) ** 2):
        raise ConfigError("feet_xy", record.feet_xy.tolist(), "three feet not on one line")
    coef = np.linalg.solve(a, vz)  # rows: value at centre, d/dx, d/dy
    vh = _derivative(record.displacement[:, :2], fs)  # (3 feet, 2, n)
    gx = np.linalg.solve(a, vh[:, 0])  # v_x: centre, d/dx, d/dy
    gy = np.linalg.solve(a, vh[:, 1])
    rot = np.array([coef[2], -coef[1], 0.5 * (gy[1] - gx[2])])
    v_mean = _derivative(record.displacement[:, 2], fs).mean(axis=0)
    return FeetRotation(fs, v_mean, _derivative(v_mean, fs), rot, transverse_axis(record) @ rot)


def rotation_from_feet_obspy(record: HP3Record, *, vp_over_vs: float = 2.0) -> NDArray:
    """Rotation rate (3, n) from ObsPy's ``array_rotation_strain`` on the three feet
    (velocities in, rotation rates out; free-surface condition with the given Vp/Vs)."""
    from obspy.signal.array_analysis import array_rotation_strain

    v = _derivative(record.displacement, record.fs_hz)  # (3 feet, 3 comps, n)
    coords = np.column_stack([record.feet_xy, np.zeros(3)])
    out = array_rotation_strain(
        np.arange(3), v[:, 0].T, v[:, 1].T, v[:, 2].T, vp_over_vs, 1.0, coords, 1e-12
    )
    return np.array([out["ts_w1"], out["ts_w2"], out["ts_w3"]])


@dataclass(frozen=True)
class PhaseVelocityFit:
    """Least-squares fit of Eq. 20 in one band.

    Attributes
    ----------
    c_m_s, c_err_m_s
        Phase velocity and its standard error (from the residuals, with ``2 B T``
        independent samples for a band of width B over a record of T seconds).
    band_hz
        The band-pass.
    """

    c_m_s: float
    c_err_m_s: float
    band_hz: tuple[float, float]


def fit_phase_velocity(
    rotation_rate: NDArray,
    vertical_acceleration: NDArray,
    fs_hz: float,
    *,
    band_hz: tuple[float, float] = (30.0, 40.0),
    order: int = 5,
) -> PhaseVelocityFit:
    """Fit ``rotation_rate = vertical_acceleration / c`` (Eq. 20) after a zero-phase
    Butterworth band-pass.

    Raises
    ------
    ConfigError
        For a band outside (0, Nyquist) or a signal without energy in it.
    """
    lo, hi = band_hz
    if not (isinstance(order, int) and 1 <= order <= 10):
        raise ConfigError("order", order, "an integer from 1 to 10")
    if not (0 < lo < hi < fs_hz / 2):
        raise ConfigError("band_hz", band_hz, f"0 < low < high < {fs_hz / 2:g} Hz")
    sos = scipy.signal.butter(order, [lo, hi], btype="band", fs=fs_hz, output="sos")
    r = scipy.signal.sosfiltfilt(sos, rotation_rate)
    a = scipy.signal.sosfiltfilt(sos, vertical_acceleration)
    aa = float(a @ a)
    if aa == 0:
        raise ConfigError("vertical_acceleration", "no energy in the band", "a signal")
    s = float(r @ a) / aa
    res = r - s * a
    n_eff = max(2.0, 2 * (hi - lo) * a.size / fs_hz)
    s_err = math.sqrt(float(res @ res) / aa / (n_eff - 1))
    c = 1.0 / s
    return PhaseVelocityFit(c, abs(s_err / s**2), (float(lo), float(hi)))


@dataclass(frozen=True)
class LVLMotion:
    """LVL acceleration and rotation rate recovered from the six sensors.

    Attributes
    ----------
    fs_hz
        Sampling rate after decimation.
    acceleration
        (3, n) at the assembly CoG [m/s^2].
    rotation_rate
        (3, n) [rad/s].
    outputs
        (6, n) the sensor outputs that were inverted.
    """

    fs_hz: float
    acceleration: NDArray[np.float64]
    rotation_rate: NDArray[np.float64]
    outputs: NDArray[np.float64]


def _through_feet(record: HP3Record, transfer: Any) -> NDArray:
    """Apply ``transfer(freq_hz) -> (n_out, 9, n_freq)`` to the feet's ground acceleration:
    (n_out, n) at the record's rate."""
    d = record.displacement.reshape(9, -1)
    n = d.shape[-1]
    nfft = int(2 ** math.ceil(math.log2(2 * n)))
    f = np.fft.rfftfreq(nfft, 1.0 / record.fs_hz)
    f[0] = f[1] * 1e-3
    acc = np.fft.rfft(d, nfft) * (2j * np.pi * f) ** 2
    return np.fft.irfft(np.einsum("sif,if->sf", transfer(f), acc), nfft)[:, :n]


def _sensor_outputs(config: LVLConfig, record: HP3Record, layout: SensorLayout) -> NDArray:
    """The six outputs (acceleration along each axis) at the record's rate, (6, n)."""
    return _through_feet(
        record, lambda f: sensor_response(config, f, layout=layout, inputs="feet").values
    )


#: Below this frequency the six-sensor inversion is not attempted: the VBB gravity term of
#: Eq. 31 grows as 1/f^2 and makes the transfer matrix singular (cond ~ 1e17 near 0 Hz); the
#: paper itself finds rotation analysis possible only above 5-10 Hz (Sect. 5.2) [Hz].
MIN_INVERSION_FREQ_HZ = 1.0


def _invert(
    outputs: NDArray, layout: SensorLayout, fs: float, min_freq_hz: float
) -> tuple[NDArray, NDArray]:
    n = outputs.shape[-1]
    nfft = int(2 ** math.ceil(math.log2(2 * n)))
    f = np.fft.rfftfreq(nfft, 1.0 / fs)
    keep = f >= min_freq_hz
    x = np.zeros((6, f.size), dtype=complex)
    t = transfer_matrix(layout, f[keep])
    spec = np.fft.rfft(outputs, nfft)[:, keep]
    x[:, keep] = np.linalg.solve(np.moveaxis(t, -1, 0), spec.T[..., None])[..., 0].T
    motion = np.fft.irfft(x, nfft)[:, :n]
    return motion[:3], _integrate(motion[3:], fs)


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
    (500 -> 100 sps); ``None`` keeps the record's rate.  Frequencies below ``min_freq_hz``
    are not inverted (set to zero, see :data:`MIN_INVERSION_FREQ_HZ`).

    Raises
    ------
    ConfigError
        If the decimation factor is not an integer.
    """
    layout = default_layout() if layout is None else layout
    y = _sensor_outputs(config, record, layout)
    fs = record.fs_hz
    if decimate_to_hz is not None:
        q = fs / decimate_to_hz
        if abs(q - round(q)) > 1e-9 or q < 1:
            raise ConfigError("decimate_to_hz", decimate_to_hz, f"{fs:g} / an integer")
        if round(q) > 1:
            y = scipy.signal.decimate(y, round(q), ftype="fir", zero_phase=True, axis=-1)
            fs = decimate_to_hz
    return lvl_motion_from_outputs(y, fs, layout=layout, min_freq_hz=min_freq_hz)


def lvl_motion_from_outputs(
    outputs: NDArray,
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
        The six sensors (default :func:`seislvl.frequency.sensors.default_layout`).
    min_freq_hz
        Frequencies below it are not inverted (:data:`MIN_INVERSION_FREQ_HZ`).

    Raises
    ------
    ConfigError
        For a wrong shape, non-finite samples or an invalid ``min_freq_hz``.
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
    acc, rate = _invert(y, layout, fs_hz, min_freq_hz)
    return LVLMotion(float(fs_hz), acc, rate, y)


#: Location codes of the InSight VBB (02: 20 sps, 03: 10 sps) and SP (65: 100 sps, 67: 20 sps)
#: channels; six-sensor records are matched to the layout by them and by the component.
VBB_LOCATIONS = ("00", "01", "02", "03", "04", "05", "06", "07", "08", "09")
SP_LOCATIONS = ("60", "61", "62", "63", "64", "65", "66", "67", "68", "69")
_SENSOR_OF = {("VBB", "U"): "VBB U", ("VBB", "V"): "VBB V", ("VBB", "W"): "VBB W",
              ("SP", "U"): "SP1", ("SP", "V"): "SP2", ("SP", "W"): "SP3"}  # fmt: skip


def six_sensor_stream(
    outputs: NDArray, fs_hz: float, *, network: str = "XX", station: str = "LVL"
) -> Any:
    """Six sensor outputs as an ObsPy Stream with InSight-like codes: VBB U/V/W at location
    02 (``?HU``/``?HV``/``?HW``), SP1/SP2/SP3 at location 65 (the same components), in
    m/s^2, in the default layout's order."""
    import obspy

    band = "H" if fs_hz >= 80 else "B"
    traces = []
    for k, (loc, comp) in enumerate([("02", c) for c in "UVW"] + [("65", c) for c in "UVW"]):
        hdr = {"network": network, "station": station, "location": loc,
               "channel": f"{band}H{comp}", "sampling_rate": fs_hz}  # fmt: skip
        traces.append(obspy.Trace(np.asarray(outputs[k], dtype=float).copy(), header=hdr))
    return obspy.Stream(traces)


def outputs_from_stream(stream: Any, layout: SensorLayout) -> tuple[NDArray, float]:
    """Six sensor outputs (6, n) in ``layout``'s order from a Stream, and their rate.

    Channels are matched by location code (VBB: 0x, SP: 6x, as on InSight) and component
    (U, V, W; SP1 is the vertical SP ?HU).

    Raises
    ------
    DataError
        For a missing or duplicated channel, unequal rates, start times or lengths, gaps or
        non-finite samples.
    """
    from seislvl.errors import DataError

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
    trs = [found[n] for n in layout.names]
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
    return y, rate


def rotation_stream(motion: LVLMotion, *, network: str = "XX", station: str = "LVL") -> Any:
    """The recovered rotation rates as MiniSEED-ready traces with the SEED rotation instrument
    code J: ``?J1``, ``?J2``, ``?JZ`` about the LVL's X, Y and Z axes [rad/s], location 00."""
    import obspy

    band = "H" if motion.fs_hz >= 80 else "B"
    return obspy.Stream(
        [
            obspy.Trace(
                motion.rotation_rate[k].copy(),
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


def _perturb(
    layout: SensorLayout, rng: np.random.Generator, errors: dict[str, float]
) -> SensorLayout:
    sensors = []
    for s in layout.sensors:
        kind = "vbb" if s.is_pendulum else "sp"
        pos = np.array(s.position_m) + rng.normal(0, errors.get(f"{kind}_position_m", 0.0), 3)
        n = np.array(s.axis)
        daz = math.radians(rng.normal(0, errors.get(f"{kind}_azimuth_deg", 0.0)))
        rz = np.array(
            [[math.cos(daz), -math.sin(daz), 0], [math.sin(daz), math.cos(daz), 0], [0, 0, 1]]
        )
        n = rz @ n
        ddip = math.radians(rng.normal(0, errors.get(f"{kind}_dip_deg", 0.0)))
        h = np.cross([0.0, 0.0, 1.0], n)
        if np.linalg.norm(h) < 1e-9:  # vertical sensor: tilt about an arbitrary horizontal
            h = np.array([1.0, 0.0, 0.0])
        h /= np.linalg.norm(h)
        n = (
            n * math.cos(ddip)
            + np.cross(h, n) * math.sin(ddip)
            + h * (h @ n) * (1 - math.cos(ddip))
        )
        gain = s.gain * (1 + rng.normal(0, errors.get(f"{kind}_gain", 0.0)))
        ratio = s.inertia_ratio * (
            1 + rng.normal(0, errors.get("vbb_rotation_sensitivity", 0.0)) if s.is_pendulum else 1.0
        )
        sensors.append(Sensor(s.name, tuple(pos), tuple(n), ratio, s.arm_m, gain))
    return dataclasses.replace(layout, sensors=tuple(sensors))


@dataclass(frozen=True)
class CalibrationResult:
    """Calibration-error Monte Carlo (Table 3, Figs. 24-26).

    The three quantities, in this order everywhere: the vertical acceleration at the LVL
    centre [m/s^2], the rotation rate about the transverse axis and about the vertical
    [rad/s].

    Attributes
    ----------
    freq_hz
        (n_freq,) of the error spectra.
    signal_spectrum
        (3, n_freq) amplitude spectra of the three quantities.
    error_spectra
        (n_draws, 3, n_freq) amplitude spectra of their errors.
    rms_ratio
        ``{band: (n_draws, 3)}`` RMS error / RMS signal, band-passed like the phase-velocity
        fits; the vertical rotation's error is divided by the transverse rotation's RMS
        (a Rayleigh wave hardly rotates about the vertical, so its own RMS is near zero).
    phase_velocity
        ``{band: (n_draws,) fitted c}`` for each band: Eq. 20 on the estimated platform
        motion, as the paper does.
    one_at_a_time
        ``{error name: (3,) median RMS ratio}`` in the first band with only that error on.
    nominal_phase_velocity
        ``{band: c}`` fitted on the true LVL motion (no calibration error): where the
        histograms centre.
    true_phase_velocity
        Phase velocity of the wavefield (NaN when it is a function of frequency).
    fs_hz
        Rate of ``truth`` and ``traces`` (100 sps after decimation).
    truth
        (3, n) the true quantities.
    traces
        (n_kept, 3, n) the estimated quantities of the first draws (Fig. 25).
    phase_velocity_ground, nominal_phase_velocity_ground
        The same with the LVL's mechanical response removed from each estimate
        (:mod:`seislvl.rotation.ground_frame`): Eq. 20 on the ground's rigid-body motion.
    """

    freq_hz: NDArray
    signal_spectrum: NDArray
    error_spectra: NDArray
    rms_ratio: dict[tuple[float, float], NDArray]
    phase_velocity: dict[tuple[float, float], NDArray]
    one_at_a_time: dict[str, NDArray]
    nominal_phase_velocity: dict[tuple[float, float], float]
    true_phase_velocity: float
    fs_hz: float
    truth: NDArray
    traces: NDArray
    phase_velocity_ground: dict[tuple[float, float], NDArray]
    nominal_phase_velocity_ground: dict[tuple[float, float], float]

    def largest_error_sources(self, k: int = 3) -> list[str]:
        """The ``k`` error types with the largest rotation RMS ratio alone (first band)."""
        return sorted(self.one_at_a_time, key=lambda e: -self.one_at_a_time[e][1])[:k]

    def summary(self) -> dict[str, Any]:
        """JSON-ready: medians and 95th percentiles of the RMS ratios, the phase-velocity
        percentiles (also relative to the true velocity) and the largest error sources."""

        def pv(v: NDArray, nominal: float) -> dict[str, Any]:
            p5, p50, p95 = (float(x) for x in np.percentile(v, [5, 50, 95]))
            true = self.true_phase_velocity
            rel = [p5 / true - 1, p95 / true - 1] if math.isfinite(true) else [None, None]
            return {
                "median": p50,
                "p5": p5,
                "p95": p95,
                "nominal": nominal,
                "true": true if math.isfinite(true) else None,
                "p5_p95_relative_to_true": rel,
                "p5_p95_relative_to_nominal": [p5 / nominal - 1, p95 / nominal - 1],
            }

        return {
            "quantities": ["vertical acceleration", "transverse rotation", "vertical rotation"],
            "rms_ratio_median": {
                f"{b[0]:g}-{b[1]:g} Hz": np.median(v, axis=0).tolist()
                for b, v in self.rms_ratio.items()
            },
            "rms_ratio_p95": {
                f"{b[0]:g}-{b[1]:g} Hz": np.percentile(v, 95, axis=0).tolist()
                for b, v in self.rms_ratio.items()
            },
            "phase_velocity": {
                f"{b[0]:g}-{b[1]:g} Hz": pv(v, self.nominal_phase_velocity[b])
                for b, v in self.phase_velocity.items()
            },
            "phase_velocity_ground": {
                f"{b[0]:g}-{b[1]:g} Hz": pv(v, self.nominal_phase_velocity_ground[b])
                for b, v in self.phase_velocity_ground.items()
            },
            "one_at_a_time": {k: v.tolist() for k, v in self.one_at_a_time.items()},
            "largest_error_sources": self.largest_error_sources(),
        }


def calibration_monte_carlo(
    config: LVLConfig,
    record: HP3Record,
    *,
    layout: SensorLayout | None = None,
    draws: int = 200,
    seed: int | None = 0,
    errors: dict[str, float] | None = None,
    phase_bands: Sequence[tuple[float, float]] = ((10.0, 20.0), (30.0, 40.0)),
    one_at_a_time_draws: int = 40,
    min_freq_hz: float = MIN_INVERSION_FREQ_HZ,
) -> CalibrationResult:
    """Monte Carlo of Table 3's calibration errors on the recovery of LVL motion.

    The true sensor outputs come from a perturbed layout; they are inverted with the nominal
    transfer matrix.  All at 100 sps after decimation, as recorded.  Frequencies below
    ``min_freq_hz`` are left out of the inversion (and so of the errors), where the VBB
    gravity term makes the matrix singular.  The seed defaults to 0.

    Each estimate gives two phase velocities per band: Eq. 20 on the platform motion (the
    paper's) and on the ground's rigid-body motion after removing the LVL's response with
    the nominal ``config`` (:func:`seislvl.rotation.ground_frame.solve_rigid`).
    """
    layout = default_layout() if layout is None else layout
    errors = dict(CALIBRATION_ERRORS if errors is None else errors)
    if draws < 1:
        raise ConfigError("draws", draws, ">= 1")
    rng = np.random.default_rng(seed)
    fs = record.fs_hz
    # true LVL motion (a, alpha) from the model, at the record's rate, then decimated
    x_true = _through_feet(record, lambda f: frequency_response(config, f, inputs="feet").values)
    q = round(fs / 100.0)
    if q > 1:
        x_true = scipy.signal.decimate(x_true, q, ftype="fir", zero_phase=True, axis=-1)
        fs = fs / q
    m = x_true.shape[-1]
    mfft = int(2 ** math.ceil(math.log2(2 * m)))
    ff = np.fft.rfftfreq(mfft, 1.0 / fs)
    keep = ff >= min_freq_hz
    if not (math.isfinite(min_freq_hz) and 0 < min_freq_hz < fs / 2):
        raise ConfigError("min_freq_hz", min_freq_hz, f"0 < value < {fs / 2:g} Hz")
    xs = np.fft.rfft(x_true, mfft)
    xs[:, ~keep] = 0.0  # the truth and the estimate cover the same band
    t_nom = np.moveaxis(transfer_matrix(layout, ff[keep]), -1, 0)
    tvec = transverse_axis(record)
    h_rigid = platform_rigid_response(config, ff[keep], feet_xy=record.feet_xy).values

    def to_ground(x_spec: NDArray) -> NDArray:
        g = np.zeros_like(x_spec)
        g[:, keep] = solve_rigid(h_rigid, x_spec[:, keep])[0]
        return g

    sos = {b: scipy.signal.butter(5, b, btype="band", fs=fs, output="sos") for b in phase_bands}

    def quantities(x_spec: NDArray) -> NDArray:
        x_t = np.fft.irfft(x_spec, mfft)[:, :m]
        rate = _integrate(x_t[3:], fs)
        return np.array([x_t[2], tvec @ rate, rate[2]])

    truth = quantities(xs)
    spec = lambda v: np.abs(np.fft.rfft(v, mfft, axis=-1))  # noqa: E731
    signal = spec(truth)

    def one_draw(err: dict[str, float]) -> tuple[NDArray, dict, NDArray, NDArray]:
        t_true = np.moveaxis(transfer_matrix(_perturb(layout, rng, err), ff[keep]), -1, 0)
        y = np.einsum("fij,jf->if", t_true, xs[:, keep])
        x_est = np.zeros_like(xs)
        x_est[:, keep] = np.linalg.solve(t_nom, y.T[..., None])[..., 0].T
        est = quantities(x_est)
        e = spec(est - truth)
        ratios = {}
        for b, sb in sos.items():
            num = scipy.signal.sosfiltfilt(sb, est - truth)
            den = scipy.signal.sosfiltfilt(sb, truth)
            den[2] = den[1]  # a Rayleigh wave hardly rotates about the vertical: compare
            ratios[b] = np.sqrt((num**2).sum(axis=1) / (den**2).sum(axis=1))  # with Omega_t
        return e, ratios, est, quantities(to_ground(x_est))

    err_spectra = []
    kept = []
    rms: dict[tuple[float, float], list] = {b: [] for b in phase_bands}
    fits: dict[tuple[float, float], list] = {b: [] for b in phase_bands}
    fits_ground: dict[tuple[float, float], list] = {b: [] for b in phase_bands}
    for k in range(draws):
        e, r, est, est_ground = one_draw(errors)
        err_spectra.append(e)
        if k < _KEPT_TRACES:
            kept.append(est)
        for b in phase_bands:
            rms[b].append(r[b])
            fits[b].append(fit_phase_velocity(est[1], est[0], fs, band_hz=b).c_m_s)
            fits_ground[b].append(
                fit_phase_velocity(est_ground[1], est_ground[0], fs, band_hz=b).c_m_s
            )
    first = phase_bands[0]
    single = {}
    for name in errors:
        only = {k: (v if k == name else 0.0) for k, v in errors.items()}
        single[name] = np.median(
            [one_draw(only)[1][first] for _ in range(one_at_a_time_draws)], axis=0
        )
    nominal = {b: fit_phase_velocity(truth[1], truth[0], fs, band_hz=b).c_m_s for b in phase_bands}
    g_truth = quantities(to_ground(xs))
    nominal_ground = {
        b: fit_phase_velocity(g_truth[1], g_truth[0], fs, band_hz=b).c_m_s for b in phase_bands
    }
    c = record.phase_velocity
    return CalibrationResult(
        ff,
        signal,
        np.array(err_spectra),
        {b: np.array(v) for b, v in rms.items()},
        {b: np.array(v) for b, v in fits.items()},
        single,
        nominal,
        float(c) if not callable(c) else math.nan,
        float(fs),
        truth,
        np.array(kept),
        {b: np.array(v) for b, v in fits_ground.items()},
        nominal_ground,
    )


#: Estimated traces of this many draws are kept for Fig. 25.
_KEPT_TRACES = 20


def layout_sensitivity(
    config: LVLConfig,
    record: HP3Record,
    *,
    layouts: dict[str, SensorLayout] | None = None,
    draws: int = 40,
    seed: int | None = 0,
) -> list[dict[str, Any]]:
    """The calibration Monte Carlo for each layout variant (Sect. 5.2).

    Parameters
    ----------
    layouts
        Name -> layout; default :func:`seislvl.frequency.sensors.layout_variants` (the default
        layout with one unstated quantity changed at a time).
    draws, seed
        Per variant (seed 0 by default: every variant sees the same error draws).

    Returns
    -------
    list of dict
        Per variant: ``variant``, ``cond_T`` and ``lever_arm_mm`` (X, Y, Z) at 15 Hz,
        ``rotation_error`` and ``acceleration_error`` (median RMS ratios per band), the
        phase-velocity ``p5``/``p95`` per band, and ``singular`` with ``rotation_error`` None
        where the transfer matrix cannot be inverted.
    """
    from seislvl.frequency import condition_number, layout_variants, rotation_lever_arms

    layouts = layout_variants() if layouts is None else layouts
    rows = []
    for name, layout in layouts.items():
        cond = float(condition_number(transfer_matrix(layout, [15.0]))[0])
        row: dict[str, Any] = {"variant": name, "cond_T": cond, "singular": not cond < 1e10}
        if row["singular"]:
            row.update(lever_arm_mm=None, rotation_error=None, acceleration_error=None)
            rows.append(row)
            continue
        res = calibration_monte_carlo(
            config, record, layout=layout, draws=draws, seed=seed, one_at_a_time_draws=1
        )
        summ = res.summary()
        row["lever_arm_mm"] = (rotation_lever_arms(layout) * 1e3).tolist()
        row["rotation_error"] = {b: v[1] for b, v in summ["rms_ratio_median"].items()}
        row["acceleration_error"] = {b: v[0] for b, v in summ["rms_ratio_median"].items()}
        row["phase_velocity_p5_p95"] = {
            b: [v["p5"], v["p95"]] for b, v in summ["phase_velocity"].items()
        }
        row["ground_phase_velocity_p5_p95"] = {
            b: [v["p5"], v["p95"]] for b, v in summ["phase_velocity_ground"].items()
        }
        rows.append(row)
    return rows
