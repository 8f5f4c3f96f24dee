"""Synthetic ambient-noise records of a lab LVL measurement (Sect. 3.3), for end-to-end tests.

Ground motion (three components, coloured Gaussian noise) is recorded by a reference sensor
on the ground and, through the LVL transfer function of the model (rigid ground motion ->
platform translation at the assembly CoG, :func:`seislvl.transfer.frequency_response`), by a
test sensor on the platform, optionally rotated about the vertical by a known angle; both
sensors add independent self-noise.  Channels follow SEED conventions for sensors not aligned
with north/east: component ``1`` along the LVL's X axis (the reference's), ``2`` along Y,
``Z`` up; band code ``H`` (>= 80 sps), instrument ``H``; network ``XX``, stations ``REF``
(ground) and ``LVL`` (platform).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from seislvl.config import LVLConfig
from seislvl.errors import ConfigError
from seislvl.transfer import frequency_response

__all__ = ["SyntheticRecord", "coloured_noise", "synthetic_lab_record"]

COMPONENTS = ("1", "2", "Z")


def coloured_noise(
    n: int,
    fs_hz: float,
    *,
    rng: np.random.Generator,
    slope: float = -1.0,
    corner_hz: float = 1.0,
    channels: int = 3,
) -> NDArray[np.float64]:
    """Gaussian noise with an amplitude spectrum ``(1 + (f/corner)^2)^(slope/2)``.

    ``slope = 0`` is white; -1 a pink-like fall-off above the corner (ambient noise rich at
    low frequency).  Unit variance per channel.

    Returns
    -------
    ndarray, shape (channels, n)
    """
    if n < 16 or not (fs_hz > 0):
        raise ConfigError("n/fs_hz", (n, fs_hz), "n >= 16 and fs_hz > 0")
    spec = np.fft.rfft(rng.normal(size=(channels, n)), axis=-1)
    f = np.fft.rfftfreq(n, 1.0 / fs_hz)
    spec *= (1.0 + (f / corner_hz) ** 2) ** (slope / 2.0)
    x = np.fft.irfft(spec, n, axis=-1)
    return x / x.std(axis=-1, keepdims=True)


@dataclass(frozen=True)
class SyntheticRecord:
    """A synthetic measurement.

    Attributes
    ----------
    test, reference
        ObsPy Streams (components 1, 2, Z) of the sensor on the LVL and on the ground.
    rotation_deg
        Angle of the test sensor's component 1 from the LVL's X axis (anticlockwise).
    config
        The configuration whose transfer function was applied.
    """

    test: object
    reference: object
    rotation_deg: float
    config: LVLConfig

    def write(self, directory: str | Path) -> tuple[Path, Path]:
        """Write both Streams as MiniSEED (``LVL.mseed``, ``REF.mseed``) in ``directory``."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        paths = (d / "LVL.mseed", d / "REF.mseed")
        for st, p in zip((self.test, self.reference), paths, strict=True):
            st.write(str(p), format="MSEED", encoding="FLOAT64")
        return paths


def _stream(data: NDArray, fs: float, station: str, start: object) -> object:
    import obspy

    return obspy.Stream(
        [
            obspy.Trace(
                np.ascontiguousarray(data[i]),
                header={
                    "network": "XX",
                    "station": station,
                    "location": "00",
                    "channel": f"HH{c}",
                    "sampling_rate": fs,
                    "starttime": start,
                },
            )
            for i, c in enumerate(COMPONENTS)
        ]
    )


def synthetic_lab_record(
    config: LVLConfig,
    *,
    hours: float = 1.0,
    fs_hz: float = 200.0,
    rotate_deg: float = 0.0,
    self_noise: float = 0.02,
    slope: float = -1.0,
    vertical_scale: float = 1.0,
    seed: int | None = 0,
    starttime: str = "2018-01-01T00:00:00",
) -> SyntheticRecord:
    """Ambient noise through the LVL model to a test sensor, and a reference on the ground.

    Parameters
    ----------
    config
        Configuration whose transfer function (with its Q) shapes the test record.
    hours, fs_hz
        Duration and sampling rate (200 sps as at MPS; 100 sps for Mars-like data).
    rotate_deg
        Misalignment of the test sensor about the vertical [deg].
    self_noise
        Standard deviation of each sensor's independent white self-noise, relative to the
        ground noise.
    slope
        Spectral slope of the ground noise (see :func:`coloured_noise`).
    vertical_scale
        Amplitude of the vertical ground noise relative to the horizontal (1: isotropic).
    seed
        Random seed.

    Raises
    ------
    ConfigError
        For non-positive durations or rates or negative noise.
    """
    import obspy

    if not (hours > 0 and fs_hz > 0 and self_noise >= 0 and math.isfinite(rotate_deg)):
        raise ConfigError(
            "hours/fs_hz/self_noise/rotate_deg",
            (hours, fs_hz, self_noise, rotate_deg),
            "hours > 0, fs_hz > 0, self_noise >= 0, finite angle",
        )
    rng = np.random.default_rng(seed)
    n = round(hours * 3600 * fs_hz)
    if not (vertical_scale >= 0 and math.isfinite(vertical_scale)):
        raise ConfigError("vertical_scale", vertical_scale, ">= 0 and finite")
    ground = coloured_noise(n, fs_hz, rng=rng, slope=slope)
    ground[2] *= vertical_scale
    nfft = int(2 ** math.ceil(math.log2(n)))
    f = np.fft.rfftfreq(nfft, 1.0 / fs_hz)
    f[0] = f[1] * 1e-3
    h = frequency_response(config, f).values[:3]  # (3 outputs, 3 inputs, n_freq)
    spec = np.fft.rfft(ground, nfft, axis=-1)
    platform = np.fft.irfft(np.einsum("oif,if->of", h, spec), nfft, axis=-1)[:, :n]
    a = math.radians(rotate_deg)
    c, s = math.cos(a), math.sin(a)
    test = platform.copy()
    # a sensor rotated by a reads the motion projected on its rotated axes
    test[0] = c * platform[0] + s * platform[1]
    test[1] = -s * platform[0] + c * platform[1]
    test += self_noise * rng.normal(size=test.shape)
    ref = ground + self_noise * rng.normal(size=ground.shape)
    start = obspy.UTCDateTime(starttime)
    return SyntheticRecord(
        _stream(test, fs_hz, "LVL", start),
        _stream(ref, fs_hz, "REF", start),
        float(rotate_deg),
        config,
    )
