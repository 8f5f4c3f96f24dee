"""Synthetic ambient-noise records of a lab LVL measurement (Sect. 3.3), for end-to-end tests.

Ground motion (three components, coloured Gaussian noise) is recorded by a reference sensor
on the ground and, through the LVL transfer function of the model (rigid ground motion ->
platform translation at the assembly CoG, :func:`seislvl.frequency.transfer.frequency_response`),
by a test sensor on the platform, optionally rotated about the vertical by a known angle; both
sensors add independent self-noise.  Channels ``HH1`` (LVL X), ``HH2`` (Y), ``HHZ`` (up) of
network ``XX``, stations ``REF`` (ground) and ``LVL`` (platform).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.dsp import fft_apply, rfft_grid
from seislvl.errors import ConfigError
from seislvl.frames import rotate_horizontal
from seislvl.frequency import frequency_response
from seislvl.model import LVLConfig, config_to_dict
from seislvl.records.lab_size import warn_above_nyquist

__all__ = [
    "COLOUR_TIME_CONSTANTS",
    "HISTORY_S",
    "SYNTHETIC_COMPONENTS",
    "SyntheticRecord",
    "colour_spectrum",
    "coloured_noise",
    "lab_record_blocks",
    "synthetic_lab_record",
    "write_lab_record",
]

#: Component codes of the synthetic channels: 1 along the LVL's X axis, 2 along Y, Z up.
SYNTHETIC_COMPONENTS = ("1", "2", "Z")


def colour_spectrum(
    freq_hz: NDArray[np.float64], *, slope: float = -1.0, corner_hz: float = 1.0
) -> NDArray[np.float64]:
    """Return the amplitude spectrum of the ground noise, ``(1 + (f/corner)^2)^(slope/2)``.

    Parameters
    ----------
    freq_hz : ndarray of float
        Frequencies [Hz].
    slope, corner_hz : float
        Spectral slope above the corner (default -1; 0: white) and the corner [Hz] (default 1).

    Returns
    -------
    ndarray of float
        The amplitude (dimensionless, 1 at 0 Hz), shaped as ``freq_hz``.
    """
    return (1.0 + (freq_hz / corner_hz) ** 2) ** (slope / 2.0)


#: Time constants ``1 / (2 pi corner)`` of noise drawn before and after a coloured record and
#: discarded: the colouring's impulse response decays as ``exp(-2 pi corner |t|)``, to
#: ``exp(-20)`` = 2e-9 of its peak over this span.
COLOUR_TIME_CONSTANTS = 20.0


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
    low frequency).  Unit variance per channel.  White noise is drawn for
    :data:`COLOUR_TIME_CONSTANTS` time constants before and after the record, filtered with
    :func:`seislvl.dsp.fft_apply` (zero-padded: a linear, not a circular, convolution) and
    cut away, so the filter does not wrap around: the end of the record does not leak into
    its start, and the first and last samples are as independent as the spectrum makes
    samples that far apart.

    Parameters
    ----------
    n : int
        Samples per channel, >= 16.
    fs_hz : float
        Sampling rate [Hz].
    rng : numpy.random.Generator
        Source of the white noise.
    slope, corner_hz : float
        As for :func:`colour_spectrum`.
    channels : int, default 3
        Number of independent channels.

    Returns
    -------
    ndarray, shape (channels, n)
        Unit-variance noise per channel.

    Raises
    ------
    ConfigError
        For ``n < 16``, a non-positive rate or corner, or a non-finite slope.
    """
    if n < 16 or not (fs_hz > 0 and math.isfinite(fs_hz)):
        raise ConfigError("n/fs_hz", (n, fs_hz), "n >= 16 and fs_hz > 0")
    if not (corner_hz > 0 and math.isfinite(corner_hz) and math.isfinite(slope)):
        raise ConfigError("corner_hz/slope", (corner_hz, slope), "corner_hz > 0, finite slope")
    hist = 0 if slope == 0 else math.ceil(COLOUR_TIME_CONSTANTS * fs_hz / (2 * math.pi * corner_hz))
    white = rng.normal(size=(channels, n + 2 * hist))
    x = fft_apply(
        white, fs_hz, lambda f, s: s * colour_spectrum(f, slope=slope, corner_hz=corner_hz)
    )[:, hist : hist + n]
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

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: the channels, rate, span, rotation and configuration."""
        tr = self.test[0]  # type: ignore[index]
        return {
            "test": [t.id for t in self.test],  # type: ignore[attr-defined]
            "reference": [t.id for t in self.reference],  # type: ignore[attr-defined]
            "fs_hz": float(tr.stats.sampling_rate),
            "starttime": str(tr.stats.starttime),
            "duration_s": tr.stats.npts * tr.stats.delta,
            "rotation_deg": self.rotation_deg,
            "config": config_to_dict(self.config),
        }

    def format_text(self) -> str:
        """One line: the channels, the rate, the duration and the rotation."""
        d = self.to_dict()
        return (
            f"synthetic lab record: {d['duration_s'] / 3600:g} h at {d['fs_hz']:g} sps from "
            f"{d['starttime']}, test {'/'.join(d['test'])} turned {self.rotation_deg:g} deg, "
            f"reference {'/'.join(d['reference'])}"
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """The test sensor's components against time (:func:`seislvl.plotting.plot_record`;
        the PSDs: :func:`seislvl.records.record_psd`); returns the Plot."""
        from seislvl.plotting import plot_record

        return plot_record(self.test, ax=ax)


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
            for i, c in enumerate(SYNTHETIC_COMPONENTS)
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


#: History each block of :func:`lab_record_blocks` filters with and discards, on each side:
#: the LVL's impulse response (Q / (pi f) ~ 0.2-0.5 s for the presets) and the noise colouring
#: (1 / (2 pi corner) = 0.16 s) have died out after it many times over, so the blocks join
#: without a seam and the FFT filter does not wrap around [s].  A corner below 0.16 Hz
#: lengthens it to :data:`COLOUR_TIME_CONSTANTS` time constants of the colouring.
HISTORY_S = 20.0


#: Frequencies per call of :func:`seislvl.frequency.frequency_response` when the LVL is
#: evaluated on an FFT grid: its working memory grows with the number of frequencies (about
#: 0.5 kB each), the result only by 144 bytes each.
RESPONSE_CHUNK = 65536


def _lvl_on_grid(config: LVLConfig, freq_hz: NDArray[np.float64]) -> NDArray[np.complex128]:
    """Rigid ground motion -> platform translation at the CoG, (3, 3, n_freq), evaluated
    :data:`RESPONSE_CHUNK` frequencies at a time."""
    parts = [
        frequency_response(config, freq_hz[i : i + RESPONSE_CHUNK]).values[:3]
        for i in range(0, freq_hz.size, RESPONSE_CHUNK)
    ]
    return np.concatenate(parts, axis=-1)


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
) -> Iterator[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Generate a synthetic lab record block by block (bounded memory), test and reference.

    White Gaussian noise is drawn sample after sample from one generator per channel; each
    block is filtered in the frequency domain (:func:`seislvl.dsp.fft_apply`) together with
    :data:`HISTORY_S` of white noise before and after it, which is then discarded
    (overlap-discard), by the noise colouring ``(1 + (f/corner)^2)^(slope/2)``
    (:func:`colour_spectrum`) for the ground and by that times the LVL transfer function
    (rigid ground motion -> platform translation at the CoG) for the platform.  The result
    does not depend on ``block_s`` beyond round-off.  The colouring is normalised to unit
    variance from its spectrum.  The test sensor's horizontals are turned by
    ``rotate_deg`` with :func:`seislvl.frames.rotate_horizontal`.

    Parameters
    ----------
    config, hours, fs_hz, rotate_deg, self_noise, slope
        As for :func:`synthetic_lab_record`.
    corner_hz : float, default 1.0
        Corner frequency of the noise colouring [Hz].
    vertical_scale, seed
        As for :func:`synthetic_lab_record`.
    block_s : float, default 3600.0
        Length of a block [s].

    Yields
    ------
    (test, reference) : ndarray, shape (3, n_block) each
        Components 1, 2, Z.

    Raises
    ------
    ConfigError
        As :func:`synthetic_lab_record`, and for a non-positive block, corner or a
        non-finite slope.
    """
    _check(hours, fs_hz, self_noise, rotate_deg, vertical_scale)
    warn_above_nyquist(config, fs_hz)
    if not (math.isfinite(block_s) and block_s > 0):
        raise ConfigError("block_s", block_s, "> 0")
    if not (corner_hz > 0 and math.isfinite(corner_hz) and math.isfinite(slope)):
        raise ConfigError("corner_hz/slope", (corner_hz, slope), "corner_hz > 0, finite slope")
    # one generator per channel and noise source, so that the samples do not depend on how
    # the record is cut into blocks
    gens = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(9)]

    def draw(first: int, m: int) -> NDArray[np.float64]:
        return np.array([g.normal(size=m) for g in gens[first : first + 3]])

    n_total = round(hours * 3600 * fs_hz)
    block = max(16, min(n_total, round(block_s * fs_hz)))
    hist_s = max(HISTORY_S, COLOUR_TIME_CONSTANTS / (2 * math.pi * corner_hz))
    hist = round(hist_s * fs_hz)
    # every block is filtered on the same padded grid (the last one padded with zeros)
    n_pad = block + 2 * hist
    nfft, f = rfft_grid(n_pad, fs_hz)
    colour = colour_spectrum(f, slope=slope, corner_hz=corner_hz)
    power = (
        colour[0] ** 2
        + 2 * float(np.sum(colour[1:] ** 2))
        - (colour[-1] ** 2 if nfft % 2 == 0 else 0)
    )
    colour /= math.sqrt(power / nfft)  # unit variance for unit white noise (Parseval)
    colour = colour * np.array([1.0, 1.0, vertical_scale])[:, None]
    lvl = _lvl_on_grid(config, np.where(f > 0, f, f[1] * 1e-3))

    def ground_and_platform(freq: NDArray, spectrum: NDArray) -> NDArray:
        ground = spectrum * colour
        return np.concatenate([ground, np.einsum("oif,if->of", lvl, ground)])

    # white noise from the history before the block to the history after it: the LVL
    # response needs the past, the zero-phase colouring the past and the future
    buffer = draw(0, hist)
    done = 0
    while done < n_total:
        m = min(block, n_total - done)
        if buffer.shape[1] < m + 2 * hist:
            buffer = np.concatenate([buffer, draw(0, m + 2 * hist - buffer.shape[1])], axis=1)
        white = np.zeros((3, n_pad))
        white[:, : m + 2 * hist] = buffer[:, : m + 2 * hist]
        buffer = buffer[:, m:]
        both = fft_apply(white, fs_hz, ground_and_platform)[:, hist : hist + m]
        ground, platform = both[:3], both[3:]
        # a sensor turned by rotate_deg reads the motion projected on its turned axes
        test = platform
        test[:2] = rotate_horizontal(platform[:2], rotate_deg)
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

    Parameters
    ----------
    config
        As for :func:`synthetic_lab_record`.
    directory : str or pathlib.Path
        Folder of the two files (created if needed).
    hours, fs_hz, rotate_deg, seed, starttime
        As for :func:`synthetic_lab_record`.
    block_s : float, default 3600.0
        Length of a block [s] (the memory used).
    **kwargs : float
        ``self_noise``, ``slope``, ``corner_hz``, ``vertical_scale`` (:func:`lab_record_blocks`).

    Returns
    -------
    (Path, Path)
        The test and reference files.

    Raises
    ------
    ConfigError
        If ``directory`` is a file, or as :func:`lab_record_blocks`.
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
    """Simulate a lab measurement (Sect. 3.3): ambient noise on the ground and through the LVL.

    Parameters
    ----------
    config : LVLConfig
        Configuration whose transfer function (with its Q) shapes the test record.
    hours, fs_hz : float
        Duration [h] and sampling rate [Hz] (200 sps as at MPS; 100 sps for Mars-like data).
    rotate_deg : float, default 0.0
        Misalignment of the test sensor about the vertical [deg].
    self_noise : float, default 0.02
        Standard deviation of each sensor's white self-noise, relative to the ground noise.
    slope : float, default -1.0
        Spectral slope of the ground noise (see :func:`coloured_noise`).
    vertical_scale : float, default 1.0
        Amplitude of the vertical ground noise relative to the horizontal (1: isotropic).
    seed : int or None, default 0
        Random seed.
    starttime : str, default "2018-01-01T00:00:00"
        Start time of the traces (UTC, as ``obspy.UTCDateTime`` reads it).

    Returns
    -------
    SyntheticRecord
        Streams ``test`` and ``reference`` (components 1, 2, Z; unit-variance ground noise).

    Raises
    ------
    ConfigError
        For non-positive or non-finite durations or rates, negative noise or vertical scale,
        a non-finite angle, or a record shorter than 16 samples.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    >>> from seislvl import preset_config
    >>> from seislvl.records import synthetic_lab_record
    >>> record = synthetic_lab_record(preset_config("fig13"), hours=0.1)  # 6 min at 200 sps
    >>> [tr.id for tr in record.test], record.test[0].stats.npts
    (['XX.LVL.00.HH1', 'XX.LVL.00.HH2', 'XX.LVL.00.HHZ'], 72000)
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
