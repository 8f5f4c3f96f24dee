"""Synthetic ambient-noise records of a lab LVL measurement (Sect. 3.3), for end-to-end tests.

Ground motion (three components, coloured Gaussian noise) is recorded by a reference sensor
on the ground and, through the LVL transfer function of the model (rigid ground motion ->
platform translation at the assembly CoG,
:func:`seislvl.frequency.transfer.frequency_response`), by a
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

from seislvl.errors import ConfigError
from seislvl.frequency import frequency_response
from seislvl.model import LVLConfig

__all__ = [
    "HISTORY_S",
    "SyntheticRecord",
    "coloured_noise",
    "lab_record_blocks",
    "synthetic_lab_record",
    "write_lab_record",
]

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


def _check(hours: float, fs_hz: float, self_noise: float, rotate_deg: float,
           vertical_scale: float) -> None:  # fmt: skip
    if not (math.isfinite(hours) and hours > 0 and math.isfinite(fs_hz) and fs_hz > 0):
        raise ConfigError("hours/fs_hz", (hours, fs_hz), "finite and > 0")
    if not (math.isfinite(self_noise) and self_noise >= 0 and math.isfinite(rotate_deg)):
        raise ConfigError(
            "self_noise/rotate_deg", (self_noise, rotate_deg), "self_noise >= 0, finite angle"
        )
    if not (vertical_scale >= 0 and math.isfinite(vertical_scale)):
        raise ConfigError("vertical_scale", vertical_scale, ">= 0 and finite")
    if hours * 3600 * fs_hz < 16:
        raise ConfigError("hours", hours, f">= {16 / (3600 * fs_hz):.3g} h (16 samples)")


#: Samples of history each block of :func:`lab_record_blocks` filters with and discards:
#: the LVL's impulse response (Q / (pi f) ~ 0.2-0.5 s for the presets) and the noise colouring
#: (1 / (2 pi corner) = 0.16 s) have died out after it many times over, so the blocks join
#: without a seam and the FFT filter does not wrap around [s].
HISTORY_S = 20.0


def lab_record_blocks(
    config: LVLConfig,
    *,
    hours: float = 1.0,
    fs_hz: float = 200.0,
    rotate_deg: float = 0.0,
    self_noise: float = 0.02,
    slope: float = -1.0,
    corner_hz: float = 1.0,
    vertical_scale: float = 1.0,
    seed: int | None = 0,
    block_s: float = 3600.0,
):
    """Generate a synthetic lab record block by block (bounded memory), test and reference.

    White Gaussian noise is drawn sample after sample from one generator; each block is
    filtered in the frequency domain with :data:`HISTORY_S` of the previous samples in
    front (overlap-discard), by the noise colouring ``(1 + (f/corner)^2)^(slope/2)`` for the
    ground and by that times the LVL transfer function (rigid ground motion -> platform
    translation at the CoG) for the platform.  The result does not depend on ``block_s``
    beyond round-off.  The colouring is normalised to unit variance from its spectrum.

    Yields
    ------
    (test, reference) : ndarray, shape (3, n_block) each
        Components 1, 2, Z.
    """
    _check(hours, fs_hz, self_noise, rotate_deg, vertical_scale)
    if not (math.isfinite(block_s) and block_s > 0):
        raise ConfigError("block_s", block_s, "> 0")
    import scipy.fft

    # one generator per channel and noise source, so that the samples do not depend on how
    # the record is cut into blocks
    gens = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(9)]

    def draw(first: int, m: int) -> NDArray[np.float64]:
        return np.array([g.normal(size=m) for g in gens[first : first + 3]])

    n_total = round(hours * 3600 * fs_hz)
    block = max(16, min(n_total, round(block_s * fs_hz)))
    hist = round(HISTORY_S * fs_hz)
    nfft = scipy.fft.next_fast_len(block + 2 * hist, real=True)
    f = np.fft.rfftfreq(nfft, 1.0 / fs_hz)
    colour = (1.0 + (f / corner_hz) ** 2) ** (slope / 2.0)
    power = (
        colour[0] ** 2
        + 2 * float(np.sum(colour[1:] ** 2))
        - (colour[-1] ** 2 if nfft % 2 == 0 else 0)
    )
    colour /= math.sqrt(power / nfft)  # unit variance for unit white noise (Parseval)
    lvl = frequency_response(config, np.where(f > 0, f, f[1] * 1e-3)).values[:3]
    vscale = np.array([1.0, 1.0, vertical_scale])[:, None]
    a = math.radians(rotate_deg)
    c, s = math.cos(a), math.sin(a)
    # white noise from HISTORY_S before the block to HISTORY_S after it: the LVL response
    # needs the past, the zero-phase colouring the past and the future
    buffer = draw(0, hist)
    done = 0
    while done < n_total:
        m = min(block, n_total - done)
        if buffer.shape[1] < m + 2 * hist:
            buffer = np.concatenate([buffer, draw(0, m + 2 * hist - buffer.shape[1])], axis=1)
        white = buffer[:, : m + 2 * hist]
        buffer = buffer[:, m:]
        spec = np.fft.rfft(white, nfft, axis=-1) * colour * vscale
        ground = np.fft.irfft(spec, nfft, axis=-1)[:, hist : hist + m]
        platform = np.fft.irfft(np.einsum("oif,if->of", lvl, spec), nfft, axis=-1)
        platform = platform[:, hist : hist + m]
        test = platform
        # a sensor rotated by a reads the motion projected on its rotated axes
        test[0], test[1] = c * platform[0] + s * platform[1], -s * platform[0] + c * platform[1]
        test += self_noise * draw(3, m)
        ref = ground + self_noise * draw(6, m)
        yield test, ref
        done += m


def write_lab_record(
    config: LVLConfig,
    directory: str | Path,
    *,
    hours: float = 1.0,
    fs_hz: float = 200.0,
    rotate_deg: float = 0.0,
    seed: int | None = 0,
    starttime: str = "2018-01-01T00:00:00",
    block_s: float = 3600.0,
    **kwargs: float,
) -> tuple[Path, Path]:
    """Write a synthetic lab record as ``LVL.mseed`` and ``REF.mseed``, block by block.

    Memory stays at a few blocks whatever the duration (24 h at 200 sps: one hour at a
    time).  Each file is written under a temporary name and renamed into place when
    complete, so an interrupted run leaves the previous files or none, never a half record.

    Returns
    -------
    (Path, Path)
        The test and reference files.
    """
    import os

    import obspy

    d = Path(directory)
    if d.exists() and not d.is_dir():
        raise ConfigError("output", str(d), "a directory (it is a file)")
    d.mkdir(parents=True, exist_ok=True)
    paths = (d / "LVL.mseed", d / "REF.mseed")
    parts = tuple(p.with_name(f".{p.name}.part") for p in paths)
    t = obspy.UTCDateTime(starttime)
    try:
        with open(parts[0], "wb") as ft, open(parts[1], "wb") as fr:
            blocks = lab_record_blocks(
                config, hours=hours, fs_hz=fs_hz, rotate_deg=rotate_deg, seed=seed,
                block_s=block_s, **kwargs,
            )  # fmt: skip
            for test, ref in blocks:
                for data, fh, station in ((test, ft, "LVL"), (ref, fr, "REF")):
                    _stream(data, fs_hz, station, t).write(fh, format="MSEED", encoding="FLOAT64")
                t += test.shape[1] / fs_hz
        for part, path in zip(parts, paths, strict=True):
            os.replace(part, path)
    finally:
        for part in parts:
            part.unlink(missing_ok=True)
    return paths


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

    blocks = list(
        lab_record_blocks(
            config,
            hours=hours,
            fs_hz=fs_hz,
            rotate_deg=rotate_deg,
            self_noise=self_noise,
            slope=slope,
            vertical_scale=vertical_scale,
            seed=seed,
            block_s=hours * 3600,
        )
    )
    test = np.concatenate([b[0] for b in blocks], axis=1)
    ref = np.concatenate([b[1] for b in blocks], axis=1)
    start = obspy.UTCDateTime(starttime)
    return SyntheticRecord(
        _stream(test, fs_hz, "LVL", start),
        _stream(ref, fs_hz, "REF", start),
        float(rotate_deg),
        config,
    )
