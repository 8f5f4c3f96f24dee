"""Synthetic HP3 hammering wavefield at the LVL feet (Sect. 5.2, Figs. 23-26).

This stands in for the Kedar et al. (2017) simulations used by the paper, which are not
available: a point source on the surface emits Rayleigh waves with phase velocity ``c(f)``
(default 150 m/s, optionally dispersive), cylindrical spreading ``1/sqrt(r)``, optional
attenuation ``exp(-pi f r / (Q c))``, vertical displacement and a radial component of
ellipticity ``radial_ratio`` 90 degrees out of phase (retrograde), and a source time function
of repeated hammer strokes (Ricker pulses).  There are no body waves and no near-field terms,
so the near-source bias of the paper's Fig. 23 (131/141 m/s against 160 m/s) comes here only
from spreading across the array and from attenuation.

Geometry (Fig. 24 caption): HP3 at azimuth 8 degrees from the SEIS centre, feet at -172, 68
and -52 degrees in that frame, i.e. leg 1 points towards the mole (the paper's frame is the
LVL frame turned by -172 degrees).  In the LVL frame the source lies on the +X axis at
``distance_m`` (default 1.0 m, for which the feet are seen from HP3 within +-5.8 degrees of
the centre, close to the caption's 8 +- 5.8 degrees); feet 2 and 3 are equidistant from it, as
in the simulations the paper used.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import ConfigError
from seislvl.geometry import leg_axis_xy

__all__ = ["HP3Record", "hp3_wavefield", "read_hp3", "write_hp3"]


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
        return np.arange(self.displacement.shape[-1]) / self.fs_hz

    @property
    def propagation_azimuth_deg(self) -> float:
        """Azimuth (from +X, anticlockwise) of propagation from the source to the centre."""
        d = -self.source_xy
        return math.degrees(math.atan2(d[1], d[0]))


def _ricker(t: NDArray, f0: float) -> NDArray:
    a = (math.pi * f0 * t) ** 2
    return (1 - 2 * a) * np.exp(-a)


def hp3_wavefield(
    *,
    distance_m: float = 1.0,
    azimuth_deg: float = 0.0,
    phase_velocity: float | Callable = 150.0,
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
    """Rayleigh waves from a hammering mole, at the three feet (see the module docstring).

    Parameters
    ----------
    distance_m, azimuth_deg
        Source position from the LVL centre (azimuth from +X, anticlockwise) [m, deg].
    phase_velocity
        Constant [m/s] or a function ``c(f_hz)`` for a dispersive wave.
    q
        Attenuation quality factor of the surface waves (inf: none).
    radial_ratio
        Horizontal/vertical amplitude ratio (Rayleigh ellipticity).
    peak_hz, strokes, interval_s
        Ricker pulses of peak frequency ``peak_hz`` every ``interval_s`` seconds, with a small
        random jitter of the stroke times (the hammering is not synchronised with sampling).
    fs_hz
        Sampling rate.
    amplitude_m
        Vertical displacement amplitude at 1 m [m].

    Raises
    ------
    ConfigError
        For a source inside the tripod or non-positive parameters.
    """
    feet = leg_axis_xy(leg_circle_radius_m)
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
    a = math.radians(azimuth_deg)
    src = distance_m * np.array([math.cos(a), math.sin(a)])
    duration = strokes * interval_s + 1.0
    n = int(duration * fs_hz)
    t = np.arange(n) / fs_hz
    stf = np.zeros(n)
    for k in range(strokes):
        t0 = 0.5 + k * interval_s + rng.uniform(0, 1.0 / fs_hz)
        stf += _ricker(t - t0, peak_hz)
    nfft = int(2 ** math.ceil(math.log2(2 * n)))
    f = np.fft.rfftfreq(nfft, 1.0 / fs_hz)
    spec = np.fft.rfft(stf, nfft)
    c = (
        phase_velocity(np.maximum(f, 1e-3))
        if callable(phase_velocity)
        else np.full(f.size, float(phase_velocity))
    )
    out = np.zeros((3, 3, n))
    for i in range(3):
        vec = feet[i] - src
        r = float(np.hypot(*vec))
        radial = vec / r
        k_r = 2 * np.pi * f * r / c
        att = np.exp(-np.pi * f * r / (q * c)) if math.isfinite(q) else 1.0
        g = amplitude_m / math.sqrt(r) * att * np.exp(-1j * k_r)
        uz = np.fft.irfft(spec * g, nfft)[:n]
        ur = np.fft.irfft(spec * g * (-1j) * radial_ratio, nfft)[:n]
        out[i, 0], out[i, 1], out[i, 2] = ur * radial[0], ur * radial[1], uz
    return HP3Record(fs_hz, out, feet, src, phase_velocity)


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
    """Read what :func:`write_hp3` wrote.

    Raises
    ------
    ConfigError
        If the files are missing or incomplete.
    """
    import json
    from pathlib import Path

    import obspy

    d = Path(directory)
    try:
        meta = json.loads((d / "hp3.json").read_text())
        st = obspy.read(str(d / "hp3_feet.mseed"))
    except (OSError, ValueError) as exc:
        raise ConfigError("HP3 record", str(d), f"hp3.json and hp3_feet.mseed ({exc})") from None
    data = []
    for i in range(3):
        for comp in "12Z":
            sel = st.select(station=f"F{i + 1}", component=comp)
            if len(sel) != 1:
                raise ConfigError(
                    "HP3 record", f"F{i + 1} {comp}", "one trace per foot and component"
                )
            data.append(sel[0].data.astype(float))
    n = min(x.size for x in data)
    disp = np.array([x[:n] for x in data]).reshape(3, 3, n)
    return HP3Record(
        float(meta["fs_hz"]),
        disp,
        np.array(meta["feet_xy_m"]),
        np.array(meta["source_xy_m"]),
        meta.get("phase_velocity_m_s") or float("nan"),
    )
