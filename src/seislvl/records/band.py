"""The picking band against the record and the model, before picking (Sects. 3.4, 6).

:func:`check_band` compares a band with the record's Nyquist frequency and the model's
predicted horizontal resonances and says in words when the resonances cannot be in the
record: the SEIS FIR decimation removes energy above the Nyquist frequency, and decimating
without it would alias the resonances (Sect. 6).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import ConfigError

__all__ = ["BandCheck", "check_band"]


@dataclass(frozen=True)
class BandCheck:
    """The picking band against the record and the model (:func:`check_band`).

    Attributes
    ----------
    band_hz
        The band to pick in (the requested one, cut at the Nyquist frequency).
    nyquist_hz
        Half the record's sampling rate.
    predicted_hz
        The model's two horizontal resonances.
    can_pick
        False when the resonances cannot be in the record or the band is unusable.
    statement
        The finding in plain words.
    in_band
        True when both predicted resonances lie inside the band.
    """

    band_hz: tuple[float, float]
    nyquist_hz: float
    predicted_hz: tuple[float, float]
    can_pick: bool
    statement: str
    in_band: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (the command line's ``band_check``)."""
        return {
            "band_hz": list(self.band_hz),
            "nyquist_hz": self.nyquist_hz,
            "predicted_hz": list(self.predicted_hz),
            "can_pick": self.can_pick,
            "in_band": self.in_band,
            "statement": self.statement,
        }

    def format_text(self) -> str:
        """The line the command line prints."""
        return f"band check: {self.statement}"

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None, *, psd: Any = None, record: Any = None) -> Plot:
        """The predicted resonances against the record's band: dashed lines below the Nyquist
        frequency, else named as out of the record's band, over the record's PSDs when
        given (:func:`seislvl.plotting.plot_horizontal_psd`); the picking band shaded.

        Parameters
        ----------
        ax
            Matplotlib Axes to draw on (default: a new figure).
        psd : RecordPSD, optional
            The PSDs of the record the band was checked for
            (:func:`seislvl.records.record_psd`); without them only the band and the
            predicted resonances are drawn.
        record : obspy.Stream, optional
            Deprecated (until the next release, with a warning): the record, whose PSDs
            are then computed here with 20 s segments; pass ``psd``.

        Returns
        -------
        Plot
        """
        from seislvl.plotting import plot_horizontal_psd
        from seislvl.plotting.common import new_axes

        if record is not None:
            import warnings

            from seislvl.errors import SeislvlDeprecationWarning
            from seislvl.records.psd import record_psd

            warnings.warn(
                "BandCheck.plot(record=stream) is deprecated: pass "
                "psd=seislvl.records.record_psd(stream)",
                SeislvlDeprecationWarning,
                stacklevel=3,
            )
            psd = record_psd(record)
        if psd is not None:
            ax = plot_horizontal_psd(psd, predicted_hz=self.predicted_hz, ax=ax)
        else:
            ax = new_axes(ax)
            for i, f0 in enumerate(self.predicted_hz):
                ax.axvline(f0, color="tab:red", ls="--", lw=1.0,
                           label="predicted LVL resonance" if i == 0 else None)  # fmt: skip
            ax.set_xlim(0, max(self.nyquist_hz, *self.predicted_hz) * 1.05)
            ax.axvline(self.nyquist_hz, color="k", lw=1.0, label="Nyquist frequency")
            ax.set_xlabel("frequency [Hz]")
            ax.legend(fontsize="small")
        ax.axvspan(*self.band_hz, color="tab:green", alpha=0.1, label="picking band")
        return ax


def check_band(
    band_hz: tuple[float, float],
    fs_hz: float,
    predicted_hz: tuple[float, float] | NDArray,
    *,
    model: str = "the model",
) -> BandCheck:
    """Compare a picking band with the record's Nyquist frequency and the model's predicted
    horizontal resonances, before picking (Sects. 3.4, 6).

    Parameters
    ----------
    band_hz
        ``(low, high)`` [Hz].
    fs_hz
        The record's sampling rate [Hz].
    predicted_hz
        The two horizontal eigenfrequencies of the configuration (:func:`seislvl.eigenmodes`).
    model
        How to name the configuration in the statement (e.g. ``"preset fig13"``).

    Returns
    -------
    BandCheck
        ``can_pick`` is False, with the reason, when the predicted resonances lie above the
        Nyquist frequency (the record cannot hold them: the SEIS FIR removes them, and plain
        decimation would alias them, Sect. 6).  A band reaching above the Nyquist frequency
        is cut there.

    Raises
    ------
    ConfigError
        If the band is not ``0 < low < high`` with ``low`` below the Nyquist frequency, or
        the rate is not positive.
    """
    lo, hi = float(band_hz[0]), float(band_hz[1])
    if not (math.isfinite(fs_hz) and fs_hz > 0):
        raise ConfigError("sampling rate", fs_hz, "> 0 Hz")
    if not (0 < lo < hi and math.isfinite(hi)):
        raise ConfigError("--band", (lo, hi), "0 < FMIN < FMAX [Hz]")
    nyq = fs_hz / 2
    p0, p1 = (float(x) for x in np.sort(np.asarray(predicted_hz, dtype=float)))
    pred = f"{model} puts the LVL horizontal resonances at {p0:.2f} and {p1:.2f} Hz"
    in_band = lo <= p0 and p1 <= hi
    if p0 > nyq:
        statement = (
            f"{pred}, above this record's Nyquist frequency of {nyq:g} Hz ({fs_hz:g} sps): "
            "the resonances cannot be in this record. The SEIS FIR decimation removes energy "
            "above the Nyquist frequency, and decimating without it would alias the "
            "resonances to other frequencies (Sect. 6); a peak found below "
            f"{nyq:g} Hz is not an LVL resonance. Use data sampled above {2 * p1:.0f} sps "
            "(e.g. the 100 sps SP channels for resonances below 50 Hz)."
        )
        return BandCheck((lo, hi), nyq, (p0, p1), False, statement, in_band)
    if lo >= nyq:
        raise ConfigError(
            "--band",
            (lo, hi),
            f"0 < FMIN < FMAX with FMIN below this record's Nyquist frequency ({nyq:g} Hz)",
        )
    notes = [pred]
    if p1 > nyq:
        notes.append(f"the upper one is above this record's Nyquist frequency {nyq:g} Hz")
    if hi > nyq:
        notes.append(f"the band is cut at the Nyquist frequency, {lo:g}-{nyq:g} Hz")
    if not in_band:
        notes.append(
            f"the band {lo:g}-{hi:g} Hz does not contain both: picks there may not be the LVL's"
        )
    return BandCheck((lo, min(hi, nyq)), nyq, (p0, p1), True, "; ".join(notes) + ".", in_band)
