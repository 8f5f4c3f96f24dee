"""Synthetic HP3 hammering wavefield at the LVL feet (Sect. 5.2, Figs. 23-26).

This stands in for the Kedar et al. (2017) simulations used by the paper, which are not
available: a point source on the surface emits Rayleigh waves with phase velocity ``c(f)``
(default 150 m/s, optionally dispersive), cylindrical spreading ``1/sqrt(r)``, optional
attenuation ``exp(-pi f r / (Q c))``, vertical displacement and a radial component of
ellipticity ``radial_ratio`` 90 degrees out of phase (retrograde), and a source time function
of repeated hammer strokes (Ricker pulses).  There are no body waves and no near-field terms,
so the near-source bias of the paper's Fig. 23 (131/141 m/s against 160 m/s) comes here only
from spreading across the array and from attenuation.

Geometry (Fig. 24 caption): HP3 at azimuth 8 degrees from the SEIS centre, the feet at -172,
68 and -52 degrees, and the feet seen from HP3 at 8, 13.8 and 2.2 degrees.  So foot 1 lies
exactly opposite the mole and feet 2 and 3 at +-60 degrees from the mole's direction, on its
side.  In the LVL frame (leg 1 on +X) the default source therefore lies on the -X axis
(``azimuth_deg`` = 180), and its default distance is the one at which feet 2 and 3 are seen
5.8 degrees off the line through foot 1, ``R cos 60 + R sin 60 / tan 5.8 deg`` = 1.128 m for
the 0.125 m leg circle (:func:`fig24_distance_m`; Brinkman et al. 2022 give about 1.2 m for the
deployed instruments).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.defaults import FIG24_AZIMUTH_DEG, FIG24_FOOT_SPREAD_DEG, SURFACE_WAVE_SPEED_M_S
from seislvl.dsp import fft_apply
from seislvl.errors import ConfigError
from seislvl.frames import rotation_about_vertical
from seislvl.model import leg_axis_xy

__all__ = [
    "FEET_MATCH_TOL_M",
    "FIG24_AZIMUTH_DEG",
    "FIG24_FOOT_SPREAD_DEG",
    "HP3Record",
    "check_feet",
    "fig24_distance_m",
    "hp3_wavefield",
    "plane_love_wave",
    "read_hp3",
    "write_hp3",
]

#: A record's feet and the configuration's may differ by this much [m]: far below the
#: millimetre lever arms that matter here, far above the round-off of a JSON round trip.
FEET_MATCH_TOL_M = 1e-6


def check_feet(config: Any, feet_xy: NDArray[np.float64], *, what: str = "record") -> None:
    """Refuse ground motion recorded under feet other than the configuration's.

    The LVL model is driven at its own feet (``leg_axis_xy(config.leg_circle_radius_m)``);
    ground motion computed or recorded at other positions would be applied at the wrong
    points without a word.

    Parameters
    ----------
    config
        The :class:`~seislvl.model.LVLConfig` that will be driven.
    feet_xy
        (3, 2) positions of the feet under which the ground motion was taken [m].
    what
        Names the record in the message.

    Raises
    ------
    ConfigError
        If a foot is more than :data:`FEET_MATCH_TOL_M` from the configuration's.
    """
    model = leg_axis_xy(config.leg_circle_radius_m)
    feet = np.asarray(feet_xy, dtype=float)
    if feet.shape != (3, 2) or not np.all(np.abs(feet - model) <= FEET_MATCH_TOL_M):
        radius = np.hypot(*feet.T) if feet.shape == (3, 2) else feet
        raise ConfigError(
            "leg_circle_radius_m",
            config.leg_circle_radius_m,
            f"the radius of the {what}'s feet (at {np.round(radius, 6).tolist()} m from the "
            f"centre, feet within {FEET_MATCH_TOL_M:g} m of the model's); build the record "
            "with the same configuration",
        )


def fig24_distance_m(leg_circle_radius_m: float = 0.125) -> float:
    """Distance of HP3 from the SEIS centre implied by the Fig. 24 caption [m].

    Feet 2 and 3 sit at +-60 degrees from the mole's direction on a circle of radius ``R``;
    HP3 sees them 5.8 degrees off the line through foot 1, so the distance is
    ``R cos 60 + R sin 60 / tan 5.8 deg``.
    """
    r = leg_circle_radius_m
    return r * math.cos(math.radians(60)) + r * math.sin(math.radians(60)) / math.tan(
        math.radians(FIG24_FOOT_SPREAD_DEG)
    )


@dataclass(frozen=True)
class HP3Record:
    """Ground motion at the three feet.

    Attributes
    ----------
    fs_hz
        Sampling rate (500 sps, the SEIS acquisition before decimation).
    displacement
        (3 feet, 3 [x, y, z], n) ground displacement in the LVL frame [m].
    feet_xy
        (3, 2) foot positions relative to the LVL centre [m].
    source_xy
        (2,) source position [m].
    phase_velocity
        Phase velocity used, a constant [m/s] or a callable of frequency.
    """

    fs_hz: float
    displacement: NDArray[np.float64]
    feet_xy: NDArray[np.float64]
    source_xy: NDArray[np.float64]
    phase_velocity: float | Callable

    @property
    def time_s(self) -> NDArray[np.float64]:
        """(n,) sample times [s]."""
        return np.arange(self.displacement.shape[-1]) / self.fs_hz

    @property
    def propagation_azimuth_deg(self) -> float:
        """Azimuth (from +X, anticlockwise) of propagation from the source to the centre."""
        d = -self.source_xy
        return math.degrees(math.atan2(d[1], d[0]))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready geometry and amplitudes (no traces; an unknown or dispersive phase
        velocity is None)."""
        c = self.phase_velocity
        c = float(c) if not callable(c) and math.isfinite(c) else None
        return {
            "fs_hz": float(self.fs_hz),
            "samples": int(self.displacement.shape[-1]),
            "duration_s": self.displacement.shape[-1] / self.fs_hz,
            "feet_xy_m": self.feet_xy.tolist(),
            "source_xy_m": self.source_xy.tolist(),
            "source_distance_m": float(np.linalg.norm(self.source_xy)),
            "propagation_azimuth_deg": round(self.propagation_azimuth_deg, 9) + 0.0,
            "phase_velocity_m_s": c,
            "dispersive": callable(self.phase_velocity),
            "peak_displacement_m": np.abs(self.displacement).max(axis=-1).tolist(),
        }

    def format_text(self) -> str:
        """The record's length, geometry, phase velocity and peak vertical motion."""
        d = self.to_dict()
        c = d["phase_velocity_m_s"]
        c_text = "dispersive" if d["dispersive"] else "unknown" if c is None else f"{c:g} m/s"
        peaks = " / ".join(f"{p[2]:.3g}" for p in d["peak_displacement_m"])
        return "\n".join(
            [
                f"ground motion at the three feet: {d['samples']} samples at "
                f"{self.fs_hz:g} sps ({d['duration_s']:g} s)",
                f"  source {d['source_distance_m']:.3f} m from the centre at azimuth "
                f"{(d['propagation_azimuth_deg'] + 180.0) % 360.0:.1f} deg (waves travel "
                f"towards {d['propagation_azimuth_deg']:.1f} deg); phase velocity {c_text}",
                f"  peak vertical displacement, feet 1 / 2 / 3: {peaks} m",
            ]
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """The vertical displacement of the three feet against time
        (:func:`seislvl.plotting.plot_time_series`); returns the Plot."""
        from seislvl.plotting import plot_time_series

        return plot_time_series(
            self.displacement[:, 2],
            self.fs_hz,
            labels=("foot 1", "foot 2", "foot 3"),
            ylabel="vertical displacement [m]",
            title="ground motion at the feet",
            ax=ax,
        )


def _ricker(t: NDArray, f0: float) -> NDArray:
    a = (math.pi * f0 * t) ** 2
    return (1 - 2 * a) * np.exp(-a)


def hp3_wavefield(
    *,
    distance_m: float | None = None,
    azimuth_deg: float = FIG24_AZIMUTH_DEG,
    phase_velocity: float | Callable = SURFACE_WAVE_SPEED_M_S,
    q: float = math.inf,
    radial_ratio: float = 0.68,
    peak_hz: float = 25.0,
    strokes: int = 3,
    interval_s: float = 3.0,
    fs_hz: float = 500.0,
    leg_circle_radius_m: float = 0.125,
    seed: int | None = 0,
    amplitude_m: float = 1e-9,
) -> HP3Record:
    """Simulate Rayleigh waves from the hammering HP3 mole at the three feet (Sect. 5.2).

    Parameters
    ----------
    distance_m : float or None, optional
        Source distance from the LVL centre [m]; default the Fig. 24 geometry
        (:func:`fig24_distance_m`, 1.128 m for the 0.125 m leg circle).
    azimuth_deg : float, default 180.0
        Source azimuth from +X, anticlockwise [deg] (:data:`FIG24_AZIMUTH_DEG`).
    phase_velocity : float or callable, default 150.0
        Constant [m/s] or a function ``c(f_hz)`` [m/s] for a dispersive wave.
    q : float, default inf
        Attenuation quality factor of the surface waves (inf: none).
    radial_ratio : float, default 0.68
        Horizontal/vertical amplitude ratio (Rayleigh ellipticity).
    peak_hz : float, default 25.0
        Peak frequency of the Ricker pulse of a stroke [Hz].
    strokes : int, default 3
        Number of hammer strokes.
    interval_s : float, default 3.0
        Time between strokes [s], with a small jitter (hammering is not synchronised with sampling).
    fs_hz : float, default 500.0
        Sampling rate [Hz] (the SEIS acquisition before decimation).
    leg_circle_radius_m : float, default 0.125
        Radius of the circle of the feet [m] (the configuration's ``leg_circle_radius_m``).
    seed : int or None, default 0
        Seed of the stroke-time jitter.
    amplitude_m : float, default 1e-9
        Vertical displacement amplitude at 1 m [m].

    Returns
    -------
    HP3Record
        Ground displacement (3 feet, x/y/z, n samples) [m] in the LVL frame, the feet and
        source positions [m] and the phase velocity; ``strokes * interval_s + 1`` s long.

    Raises
    ------
    ConfigError
        For a source inside the tripod, non-finite positions, or non-positive rates, stroke
        counts, intervals, frequencies, Q, amplitudes or phase velocity.

    Notes
    -----
    A stand-in for the Kedar et al. (2017) simulations of Sect. 5.2 (module docstring):
    cylindrical spreading ``1/sqrt(r)``, attenuation ``exp(-pi f r / (Q c))`` and the
    geometry of Fig. 24, whose waves the feet sample for the rotation of Eq. 21.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    >>> from seislvl.rotation import hp3_wavefield
    >>> record = hp3_wavefield()  # Fig. 24: HP3 opposite foot 1, 150 m/s
    >>> record.displacement.shape, record.fs_hz
    ((3, 3, 5000), 500.0)
    """
    feet = leg_axis_xy(leg_circle_radius_m)
    if distance_m is None:
        distance_m = fig24_distance_m(leg_circle_radius_m)
    if not (math.isfinite(distance_m) and math.isfinite(azimuth_deg)):
        raise ConfigError("distance_m/azimuth_deg", (distance_m, azimuth_deg), "finite values")
    if not distance_m > 2 * leg_circle_radius_m:
        raise ConfigError(
            "distance_m", distance_m, f"> {2 * leg_circle_radius_m} m (outside the feet)"
        )
    if not (fs_hz > 0 and strokes >= 1 and interval_s > 0 and peak_hz > 0 and q > 0):
        raise ConfigError(
            "fs_hz/strokes/interval_s/peak_hz/q",
            (fs_hz, strokes, interval_s, peak_hz, q),
            "positive values",
        )
    if not (radial_ratio >= 0 and math.isfinite(radial_ratio)):
        raise ConfigError("radial_ratio", radial_ratio, ">= 0 and finite")
    if not (amplitude_m > 0 and math.isfinite(amplitude_m)):
        raise ConfigError("amplitude_m", amplitude_m, "> 0 and finite")
    if not callable(phase_velocity) and not (phase_velocity > 0 and math.isfinite(phase_velocity)):
        raise ConfigError("phase_velocity", phase_velocity, "> 0 m/s or a function of f")
    rng = np.random.default_rng(seed)
    src = distance_m * rotation_about_vertical(azimuth_deg)[:2, 0]
    duration = strokes * interval_s + 1.0
    n = int(duration * fs_hz)
    t = np.arange(n) / fs_hz
    stf = np.zeros(n)
    for k in range(strokes):
        t0 = 0.5 + k * interval_s + rng.uniform(0, 1.0 / fs_hz)
        stf += _ricker(t - t0, peak_hz)
    r = np.linalg.norm(feet - src, axis=1)  # (3,) foot distances
    radial = (feet - src) / r[:, None]

    def propagate(f: NDArray, spectrum: NDArray) -> NDArray:
        """(3 feet, [vertical, radial], n_freq): spreading, attenuation and delay."""
        c = (
            np.asarray(phase_velocity(np.maximum(f, 1e-3)), dtype=float)
            if callable(phase_velocity)
            else np.full(f.size, float(phase_velocity))
        )
        att = np.exp(-np.pi * f * r[:, None] / (q * c)) if math.isfinite(q) else 1.0
        g = amplitude_m / np.sqrt(r)[:, None] * att * np.exp(-2j * np.pi * f * r[:, None] / c)
        return np.stack([spectrum * g, spectrum * g * (-1j) * radial_ratio], axis=1)

    u = fft_apply(stf, fs_hz, propagate)  # (3 feet, 2, n)
    out = np.zeros((3, 3, n))
    out[:, 0], out[:, 1] = u[:, 1] * radial[:, :1], u[:, 1] * radial[:, 1:]
    out[:, 2] = u[:, 0]
    return HP3Record(fs_hz, out, feet, src, phase_velocity)


def plane_love_wave(
    *,
    azimuth_deg: float = 0.0,
    phase_velocity: float = 150.0,
    freq_hz: float = 10.0,
    cycles: float = 20.0,
    fs_hz: float = 500.0,
    leg_circle_radius_m: float = 0.125,
    amplitude_m: float = 1e-9,
) -> HP3Record:
    """A plane Love wave (horizontal motion transverse to propagation) at the three feet.

    ``omega_z = (dv_y/dx - dv_x/dy) / 2 = -a_t / (2 c)``, ``a_t`` the acceleration along ``z x p``:
    it checks the feet's vertical-axis rotation against ObsPy's ``array_rotation_strain``.

    Parameters
    ----------
    azimuth_deg, phase_velocity, freq_hz, cycles : float
        A tapered sine of ``cycles`` periods at ``freq_hz`` [Hz] travels along ``azimuth_deg``
        (from +X, anticlockwise) [deg] with ``phase_velocity`` [m/s].
    fs_hz, leg_circle_radius_m, amplitude_m : float
        Sampling rate [Hz], radius of the feet's circle [m] and displacement amplitude [m].

    Raises
    ------
    ConfigError
        For non-positive or non-finite parameters.
    """
    for name, v in (
        ("phase_velocity", phase_velocity),
        ("freq_hz", freq_hz),
        ("cycles", cycles),
        ("fs_hz", fs_hz),
        ("amplitude_m", amplitude_m),
    ):
        if not (math.isfinite(v) and v > 0):
            raise ConfigError(name, v, "> 0 and finite")
    if not freq_hz < fs_hz / 2:
        raise ConfigError("freq_hz", freq_hz, f"< {fs_hz / 2:g} Hz (Nyquist)")
    if not math.isfinite(azimuth_deg):
        raise ConfigError("azimuth_deg", azimuth_deg, "a finite angle [deg]")
    feet = leg_axis_xy(leg_circle_radius_m)
    # the frame turned to the propagation azimuth: p its first axis, z x p its second
    turned = rotation_about_vertical(azimuth_deg)[:2, :2]
    p, t_hat = turned[:, 0], turned[:, 1]
    dur = cycles / freq_hz
    n = int((dur + 1.0) * fs_hz)
    t = np.arange(n) / fs_hz
    out = np.zeros((3, 3, n))
    for i in range(3):
        tau = t - 0.5 - float(feet[i] @ p) / phase_velocity
        win = np.where((tau >= 0) & (tau <= dur), np.sin(np.pi * np.clip(tau, 0, dur) / dur), 0)
        u = amplitude_m * win**2 * np.sin(2 * np.pi * freq_hz * tau)
        out[i, 0], out[i, 1] = u * t_hat[0], u * t_hat[1]
    src = -1e6 * p  # far away, opposite the propagation direction
    return HP3Record(fs_hz, out, feet, src, float(phase_velocity))


def write_hp3(record: HP3Record, directory: str) -> tuple[str, str]:
    """Write the feet's ground motion as MiniSEED (stations F1-F3, components 1, 2, Z in the
    LVL frame) and the geometry as JSON; returns the two paths."""
    import json
    from pathlib import Path

    import obspy

    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    st = obspy.Stream()
    for i in range(3):
        for j, comp in enumerate("12Z"):
            st.append(
                obspy.Trace(
                    record.displacement[i, j].copy(),
                    header={
                        "network": "XX",
                        "station": f"F{i + 1}",
                        "location": "00",
                        "channel": f"HH{comp}",
                        "sampling_rate": record.fs_hz,
                    },
                )
            )
    mseed, meta = d / "hp3_feet.mseed", d / "hp3.json"
    st.write(str(mseed), format="MSEED", encoding="FLOAT64")
    c = record.phase_velocity
    meta.write_text(
        json.dumps(
            {
                "fs_hz": record.fs_hz,
                "feet_xy_m": record.feet_xy.tolist(),
                "source_xy_m": record.source_xy.tolist(),
                "phase_velocity_m_s": c if not callable(c) else None,
                "units": "ground displacement [m], LVL frame",
            },
            indent=1,
        )
    )
    return str(mseed), str(meta)


def read_hp3(directory: str) -> HP3Record:
    """Read what :func:`write_hp3` wrote, checking the geometry against the records.

    The MiniSEED traces are the truth for the timing: their sampling rate must equal the
    JSON's ``fs_hz``, all nine must start together (within half a sample) and have the same
    length (nothing is cut silently), be finite, and no foot may be dead (all three
    components constant); the three feet must not be collinear.

    Raises
    ------
    DataError
        Naming what is missing or inconsistent.
    """
    import json
    from pathlib import Path

    import obspy

    from seislvl.errors import DataError

    d = Path(directory)
    try:
        meta = json.loads((d / "hp3.json").read_text(encoding="utf-8"))
        st = obspy.read(str(d / "hp3_feet.mseed"))
    except (OSError, ValueError, TypeError) as exc:
        raise DataError("HP3 record", str(d), f"hp3.json and hp3_feet.mseed ({exc})") from None
    if not isinstance(meta, dict):
        raise DataError("hp3.json", type(meta).__name__, "a JSON object")
    for key in ("fs_hz", "feet_xy_m", "source_xy_m"):
        if key not in meta:
            raise DataError(f"hp3.json {key}", "missing", "present (as write_hp3 writes it)")
    try:
        fs = float(meta["fs_hz"])
        feet = np.asarray(meta["feet_xy_m"], dtype=float)
        src = np.asarray(meta["source_xy_m"], dtype=float)
    except (TypeError, ValueError):
        raise DataError("hp3.json", "non-numeric geometry", "numbers") from None
    if not (math.isfinite(fs) and fs > 0):
        raise DataError("hp3.json fs_hz", meta["fs_hz"], "> 0")
    if feet.shape != (3, 2) or not np.all(np.isfinite(feet)):
        raise DataError("hp3.json feet_xy_m", meta["feet_xy_m"], "three finite (x, y) pairs")
    if src.shape != (2,) or not np.all(np.isfinite(src)):
        raise DataError("hp3.json source_xy_m", meta["source_xy_m"], "a finite (x, y)")
    u, v = feet[1] - feet[0], feet[2] - feet[0]
    area = 0.5 * abs(float(u[0] * v[1] - u[1] * v[0]))
    if not area > 1e-6 * max(float(np.ptp(feet)), 1e-12) ** 2:
        raise DataError("hp3.json feet_xy_m", feet.tolist(), "three feet not on one line")
    traces = []
    for i in range(3):
        for comp in "12Z":
            sel = st.select(station=f"F{i + 1}", component=comp)
            if len(sel) != 1:
                raise DataError(
                    "HP3 record", f"F{i + 1} {comp}: {len(sel)} traces", "one trace per foot"
                )
            traces.append(sel[0])
    rates = {float(tr.stats.sampling_rate) for tr in traces}
    if rates != {fs}:
        raise DataError(
            "HP3 record sampling rate", sorted(rates), f"{fs:g} sps as hp3.json says, on all"
        )
    starts = [tr.stats.starttime for tr in traces]
    if max(starts) - min(starts) > 0.5 / fs:
        raise DataError(
            "HP3 record start times", f"{min(starts)} to {max(starts)}", "within half a sample"
        )
    lengths = {tr.stats.npts for tr in traces}
    if len(lengths) != 1:
        raise DataError("HP3 record lengths", sorted(lengths), "equal on the nine traces")
    disp = np.array([np.asarray(tr.data, dtype=float) for tr in traces]).reshape(3, 3, -1)
    if not np.all(np.isfinite(disp)):
        raise DataError("HP3 record", "NaN or inf samples", "finite samples")
    for i in range(3):
        if np.all(np.ptp(disp[i], axis=-1) == 0):
            raise DataError(f"HP3 record F{i + 1}", "dead foot (constant)", "a live foot")
    return HP3Record(fs, disp, feet, src, meta.get("phase_velocity_m_s") or float("nan"))
