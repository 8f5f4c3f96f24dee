"""The power spectral densities of a three-component record (Welch), as a result that figures
draw from (Sects. 3.3-3.4: the resonances are read from the horizontal PSDs)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.signal
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import ConfigError
from seislvl.records.spectra import unit_scale
from seislvl.records.streams import check_streams

__all__ = ["RecordPSD", "psd_channels", "record_psd"]


@dataclass(frozen=True, eq=False)
class RecordPSD:
    """One-sided PSDs of the components 1/E/X, 2/N/Y and Z up to the Nyquist frequency.

    Attributes
    ----------
    freq_hz
        Frequencies [Hz], 0 to the Nyquist frequency.
    psd
        ``(3, n_freq)`` PSDs in ``units^2/Hz``, components 1, 2, Z.
    channels
        The channel codes of the three components.
    units
        Units of the samples (``"counts"``, ``"m/s"``).
    segment_s, fs_hz
        Welch segment [s] and sampling rate [Hz].
    """

    freq_hz: NDArray[np.float64]
    psd: NDArray[np.float64]
    channels: tuple[str, str, str]
    units: str
    segment_s: float
    fs_hz: float

    @property
    def nyquist_hz(self) -> float:
        """Half the sampling rate [Hz]."""
        return self.fs_hz / 2

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the settings and, per channel, the frequency and value of the largest
        PSD (the curves themselves stay in the arrays)."""
        peaks = {}
        for ch, p in zip(self.channels, self.psd, strict=True):
            k = int(np.argmax(p[1:])) + 1 if p.size > 1 else 0
            peaks[ch] = {"freq_hz": float(self.freq_hz[k]), "psd": float(p[k])}
        return {
            "units": self.units,
            "segment_s": self.segment_s,
            "fs_hz": self.fs_hz,
            "n_freq": int(self.freq_hz.size),
            "largest": peaks,
        }

    def format_text(self) -> str:
        """One line: the estimate and each channel's largest PSD."""
        d = self.to_dict()
        parts = [f"{ch} {v['psd']:.3g} at {v['freq_hz']:.2f} Hz" for ch, v in d["largest"].items()]
        return (
            f"PSD ({self.segment_s:g} s Welch segments, {self.fs_hz:g} sps): largest "
            + ", ".join(parts)
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(
        self,
        ax: Any = None,
        *,
        picks: Any = None,
        predicted_hz: Sequence[float] | None = None,
    ) -> Plot:
        """The three PSDs with the picks and the predicted resonances
        (:func:`seislvl.plotting.plot_horizontal_psd`); returns the Plot."""
        from seislvl.plotting import plot_horizontal_psd

        return plot_horizontal_psd(self, picks, predicted_hz=predicted_hz, ax=ax)


def record_psd(stream: Any, *, segment_s: float = 20.0, units: str = "counts") -> RecordPSD:
    """The Welch PSDs (Hann window, half overlap) of a three-component record.

    Parameters
    ----------
    stream : obspy.Stream
        Components 1/E/X, 2/N/Y and Z, one trace each (:func:`check_streams`).
    segment_s : float, default 20.0
        Welch segment [s]; at most the record's length and at least 16 samples.
    units : str, default "counts"
        Units of the samples, kept for the figure's axis.

    Returns
    -------
    RecordPSD
        The PSDs, 0 Hz to the Nyquist frequency.

    Raises
    ------
    DataError
        For records that cannot be used (:func:`check_streams`).
    ConfigError
        For a segment outside 16 samples to the record's length.

    Examples
    --------
    >>> from seislvl import preset_config
    >>> from seislvl.records import record_psd, synthetic_lab_record
    >>> rec = synthetic_lab_record(preset_config("fig13"), hours=0.05, seed=1)
    >>> psd = record_psd(rec.test, segment_s=10.0)
    >>> psd.psd.shape[0], float(psd.freq_hz[-1]) == psd.nyquist_hz
    (3, True)
    """
    data, _, fs = check_streams(stream)
    n = data.shape[1]
    nperseg = round(segment_s * fs)
    if not 16 <= nperseg <= n:
        raise ConfigError("segment_s", segment_s, f"16 samples to the record length ({n / fs:g} s)")
    scale = unit_scale(data)  # exact power of two: no under- or overflow in the spectra
    f, p = scipy.signal.welch(data * scale, fs=fs, nperseg=nperseg, axis=-1)
    with np.errstate(over="ignore"):
        p = p * (1 / scale) * (1 / scale)
    channels = psd_channels(stream)
    return RecordPSD(f, p, channels, str(units), float(segment_s), float(fs))  # type: ignore[arg-type]


def psd_channels(stream: Any) -> tuple[str, str, str]:
    """The channel codes of a three-component record's components 1, 2 and Z (the first
    trace's code ending in 1/E/X, 2/N/Y and Z), as :class:`RecordPSD` names them."""
    names: dict[str, str] = {}
    for tr in stream:
        c = tr.stats.channel[-1:].upper()
        names["1" if c in "1EX" else "2" if c in "2NY" else c] = tr.stats.channel
    return tuple(names.get(k, k) for k in ("1", "2", "Z"))  # type: ignore[return-value]
