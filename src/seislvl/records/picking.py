"""The two horizontal resonances and their directions, with the quality of each pick
(Sect. 3.4, Fig. 8).

* :func:`pick_from_transfer`: from the 2 x 2 horizontal block of the transfer function H1,
  restricted to the band where the test sensor is coherent with the reference;
* :func:`pick_from_psd`: without a reference (as on Mars), from the test sensor's 2 x 2
  horizontal co-spectral matrix (the paper reads the peaks from the raw horizontal PSDs).

At every frequency the 2 x 2 matrix's largest singular value is found; the first resonance
is where it peaks, along its singular vector; the second is the peak of the gain along the
perpendicular direction.  Peaks are refined by a parabola through the three highest bins;
the uncertainty is the spectral resolution over sqrt(12) combined with the half-width of the
parabola's vertex shift, and with the scatter of the picks in up to four sub-windows of the
record.  A sub-window that cannot be picked (no coherent band, a flagged pick) is left out
with its reason, counted and warned about; when more than half of them are left out, both
picks are flagged "unstable in sub-windows", since the scatter of the survivors would
understate the uncertainty.  Every pick carries its quality (prominence over the band's
background, half-power width, distance to the band edges, coherence with the reference) and
is flagged when it sits at a band edge, is not prominent or not coherent.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.defaults import PICK_BAND_HZ
from seislvl.errors import ConfigError, DataError
from seislvl.records.relative import RelativeTransfer
from seislvl.records.spectra import (
    MIN_SEGMENTS_PSD,
    SUB_WINDOWS,
    unit_scale,
    welch_cross_spectra,
    welch_length,
)
from seislvl.records.streams import check_streams

__all__ = [
    "MAX_SUB_WINDOWS_LEFT_OUT",
    "MIN_PICK_COHERENCE",
    "MIN_PROMINENCE",
    "ResonancePicks",
    "pick_from_psd",
    "pick_from_transfer",
    "pick_quality",
]

#: A pick is flagged below this prominence (peak over the median of the band).
MIN_PROMINENCE = 3.0
#: A pick is flagged below this coherence with the reference (transfer picks).
MIN_PICK_COHERENCE = 0.5
#: Picks are flagged "unstable in sub-windows" when more than this fraction of the
#: sub-windows cannot be picked: the scatter of the rest would understate the uncertainty.
MAX_SUB_WINDOWS_LEFT_OUT = 0.5


def _nan2() -> NDArray[np.float64]:
    return np.full(2, np.nan)


@dataclass(frozen=True)
class ResonancePicks:
    """Two horizontal resonances and the quality of each pick.

    Attributes
    ----------
    freq_hz
        (2,) lower and upper resonance frequency.
    direction_deg
        (2,) azimuth of the motion from the X (component 1) axis, in [0, 180).  The second
        direction is perpendicular to the first by construction.
    amplitude
        (2,) gain (transfer function) or PSD at the peaks.
    uncertainty_hz
        (2,) estimated uncertainty of the frequencies.
    method
        ``"transfer"`` or ``"psd"``.
    band_hz
        The band the picks were made in.
    prominence
        (2,) peak over the median of its gain curve in the band (the background).
    width_hz
        (2,) half-power full width; NaN when the peak does not fall to half power inside
        the band.
    edge_distance_hz
        (2,) distance of the pick to the nearer band edge.
    coherence
        (2,) coherence of the two horizontal components with the reference at the pick,
        weighted by the squared direction cosines of the pick's motion; NaN without a
        reference.
    flags
        One tuple of reasons per pick (empty: a good pick): ``"band edge"``,
        ``"low prominence"``, ``"low coherence"``, ``"no half-power width"``,
        ``"unstable in sub-windows"``.
    uncertainty_note
        What the uncertainty is made of.
    sub_windows
        How many sub-windows the record was cut into for the scatter (0: too short).
    sub_windows_left_out
        The reason for each sub-window that could not be picked or whose picks were
        flagged; these count against the scatter estimate (see
        :data:`MAX_SUB_WINDOWS_LEFT_OUT`).
    curve_freq_hz, curves
        (n,) frequencies of the band and (2, n) the gain (or PSD) along each pick's
        direction there: the curves the peaks were read from.
    """

    freq_hz: NDArray[np.float64]
    direction_deg: NDArray[np.float64]
    amplitude: NDArray[np.float64]
    uncertainty_hz: NDArray[np.float64]
    method: str
    band_hz: tuple[float, float] = (math.nan, math.nan)
    prominence: NDArray[np.float64] = field(default_factory=_nan2)
    width_hz: NDArray[np.float64] = field(default_factory=_nan2)
    edge_distance_hz: NDArray[np.float64] = field(default_factory=_nan2)
    coherence: NDArray[np.float64] = field(default_factory=_nan2)
    flags: tuple[tuple[str, ...], ...] = ((), ())
    uncertainty_note: str = "spectral resolution"
    sub_windows: int = 0
    sub_windows_left_out: tuple[str, ...] = ()
    curve_freq_hz: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    curves: NDArray[np.float64] = field(default_factory=lambda: np.zeros((2, 0)))

    @property
    def flagged(self) -> bool:
        """True if either pick has a flag."""
        return any(self.flags)

    @property
    def reliable(self) -> bool:
        """False if either pick is flagged: then there is no reliable resonance."""
        return not self.flagged

    def statement(self) -> str:
        """One line: the picks with their uncertainty, or "no reliable resonance" and why."""
        if self.flagged:
            return f"no reliable resonance in {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz: " + (
                self.flag_text()
            )
        return (
            "resonances "
            + ", ".join(
                f"{f:.2f} +- {u:.2f} Hz (azimuth {d:.0f} deg)"
                for f, u, d in zip(
                    self.freq_hz, self.uncertainty_hz, self.direction_deg, strict=True
                )
            )
            + f" (uncertainty: {self.uncertainty_note})"
        )

    def flag_text(self) -> str:
        """The flags in words (empty when none)."""
        return "; ".join(
            f"{f:.2f} Hz: {', '.join(fl)}"
            for f, fl in zip(self.freq_hz, self.flags, strict=True)
            if fl
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (the command line's ``picks``)."""

        def clean(a: NDArray) -> list[float | None]:
            return [None if not np.isfinite(x) else float(x) for x in a]

        return {
            "method": self.method,
            "freq_hz": self.freq_hz.tolist(),
            "direction_deg": self.direction_deg.tolist(),
            "amplitude": self.amplitude.tolist(),
            "uncertainty_hz": self.uncertainty_hz.tolist(),
            "band_hz": clean(np.array(self.band_hz)),
            "quality": {
                "prominence": clean(self.prominence),
                "width_hz": clean(self.width_hz),
                "edge_distance_hz": clean(self.edge_distance_hz),
                "coherence": clean(self.coherence),
                "min_prominence": MIN_PROMINENCE,
                "min_coherence": MIN_PICK_COHERENCE,
            },
            "flags": [list(fl) for fl in self.flags],
            "flagged": self.flagged,
            "reliable": self.reliable,
            "uncertainty_note": self.uncertainty_note,
            "sub_windows": self.sub_windows,
            "sub_windows_left_out": list(self.sub_windows_left_out),
            "statement": self.statement(),
        }

    def format_text(self) -> str:
        """One line per resonance: frequency, uncertainty, direction and quality, and
        ``FLAGGED`` with the reasons."""
        lines = []
        for k in range(2):
            width = self.width_hz[k]
            quality = (
                f"prominence {self.prominence[k]:.1f}, width "
                + (f"{width:.2f} Hz" if np.isfinite(width) else "open")
                + f", {self.edge_distance_hz[k]:.2f} Hz from the band edge"
                + (f", coherence {self.coherence[k]:.2f}" if np.isfinite(self.coherence[k]) else "")
            )
            flag = f"  FLAGGED: {', '.join(self.flags[k])}" if self.flags[k] else ""
            lines.append(
                f"resonance {self.freq_hz[k]:7.2f} +- {self.uncertainty_hz[k]:.2f} Hz, "
                f"direction {self.direction_deg[k]:6.1f} deg ({self.method}; {quality}){flag}"
            )
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    def plot(self, ax: Any = None) -> Any:
        """The gain (or PSD) along each pick's direction in the band, the curves the peaks
        were read from, by :func:`seislvl.plotting.plot_transfer_gain`; returns the Axes.

        Raises
        ------
        ConfigError
            For picks made without their curves.
        """
        from seislvl.frequency import TransferFunction
        from seislvl.plotting import plot_transfer_gain

        if self.curve_freq_hz.size == 0:
            raise ConfigError("picks", "no curves", "picks from pick_from_transfer/psd")
        outputs = tuple(
            f"{f:.2f} Hz, azimuth {d:.0f} deg"
            for f, d in zip(self.freq_hz, self.direction_deg, strict=True)
        )
        source = "ground" if self.method == "transfer" else "PSD"
        tf = TransferFunction(
            self.curve_freq_hz, self.curves[:, None, :].astype(complex), outputs, (source,)
        )
        return plot_transfer_gain(tf, [(o, source) for o in outputs], ax=ax, title=self.statement())


def pick_quality(
    f: NDArray, g: NDArray, f_pick: float, coherence: float
) -> tuple[float, float, float, tuple[str, ...]]:
    """Prominence, half-power width, edge distance and flags of one pick on curve ``g``.

    Parameters
    ----------
    f, g
        The band's frequencies [Hz] and the gain (or PSD) along the pick's direction.
    f_pick
        The picked frequency [Hz].
    coherence
        Coherence with the reference at the pick (NaN without one).

    Returns
    -------
    (prominence, width [Hz], edge distance [Hz], flags)
        See :class:`ResonancePicks`; the thresholds are :data:`MIN_PROMINENCE` and
        :data:`MIN_PICK_COHERENCE`.
    """
    k = int(np.argmin(np.abs(f - f_pick)))
    df = float(f[1] - f[0])
    peak = float(g[k])
    lo = k
    while lo > 0 and g[lo] > peak / 2:
        lo -= 1
    hi = k
    while hi < g.size - 1 and g[hi] > peak / 2:
        hi += 1
    closed = g[lo] <= peak / 2 and g[hi] <= peak / 2
    width = float((hi - lo) * df) if closed else math.nan
    outside = np.ones(g.size, bool)
    outside[lo : hi + 1] = False
    background = float(np.median(g[outside])) if outside.sum() >= 3 else float(np.median(g))
    prominence = peak / background if background > 0 else math.inf
    edge = float(min(f_pick - f[0], f[-1] - f_pick))
    flags = []
    if edge < 2 * df:
        flags.append("band edge")
    elif not closed:
        flags.append("no half-power width")
    if not prominence >= MIN_PROMINENCE:
        flags.append("low prominence")
    if np.isfinite(coherence) and coherence < MIN_PICK_COHERENCE:
        flags.append("low coherence")
    return prominence, width, edge, tuple(flags)


def _peak(f: NDArray, g: NDArray) -> tuple[float, float, float]:
    """Frequency, height and uncertainty of the highest peak of ``g`` (parabolic vertex)."""
    k = int(np.argmax(g))
    df = float(f[1] - f[0])
    if 0 < k < g.size - 1:
        y0, y1, y2 = g[k - 1], g[k], g[k + 1]
        den = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        shift = float(np.clip(shift, -0.5, 0.5))
    else:
        shift = 0.0
    unc = math.hypot(df / math.sqrt(12.0), 0.5 * abs(shift) * df)
    return float(f[k] + shift * df), float(g[k]), unc


def _pick_2x2(
    f: NDArray, m: NDArray, method: str, coherence: NDArray | None = None
) -> ResonancePicks:
    """Picks from a (2, 2, n_freq) transfer or spectral matrix (already restricted to a band):
    the first direction is the top singular vector where the largest singular value peaks.
    ``coherence`` (2, n_freq) of the horizontals with the reference, if any."""
    mm = np.moveaxis(m, -1, 0)
    sv = np.linalg.svd(mm, compute_uv=False)[:, 0]
    k = int(np.argmax(sv))
    e = np.linalg.svd(mm[k])[2][0].conj()
    e = np.real(e * np.exp(-1j * np.angle(e[np.argmax(np.abs(e))])))
    e1 = e / np.linalg.norm(e)
    e2 = np.array([-e1[1], e1[0]])
    g1 = np.abs(np.einsum("i,ijf,j->f", e1, m, e1))
    g2 = np.abs(np.einsum("i,ijf,j->f", e2, m, e2))
    p1, p2 = _peak(f, g1), _peak(f, g2)
    d1 = math.degrees(math.atan2(e1[1], e1[0])) % 180.0
    d2 = (d1 + 90.0) % 180.0
    picks = sorted([(p1, d1, g1), (p2, d2, g2)], key=lambda x: x[0][0])
    coh_out = np.full(2, np.nan)
    if coherence is not None:
        # the coherence of the component the mode moves, weighted by its direction cosines
        # (a mode along component 2 leaves component 1 with little coherent signal)
        coh_out = np.array(
            [
                float(
                    np.array([math.cos(math.radians(d)) ** 2, math.sin(math.radians(d)) ** 2])
                    @ coherence[:, int(np.argmin(np.abs(f - p[0])))]
                )
                for p, d, _ in picks
            ]
        )
    quality = [pick_quality(f, g, p[0], c) for (p, _, g), c in zip(picks, coh_out, strict=True)]
    return ResonancePicks(
        np.array([p[0][0] for p in picks]),
        np.array([p[1] for p in picks]),
        np.array([p[0][1] for p in picks]),
        np.array([p[0][2] for p in picks]),
        method,
        (float(f[0]), float(f[-1])),
        np.array([q[0] for q in quality]),
        np.array([q[1] for q in quality]),
        np.array([q[2] for q in quality]),
        coh_out,
        tuple(q[3] for q in quality),
        curve_freq_hz=np.asarray(f, dtype=float),
        curves=np.array([p[2] for p in picks]),
    )


def _transfer_picks(
    tf: RelativeTransfer, band_hz: tuple[float, float], min_coherence: float
) -> ResonancePicks:
    sel = (tf.freq_hz >= band_hz[0]) & (tf.freq_hz <= band_hz[1])
    sel &= (tf.coherence[0] >= min_coherence) & (tf.coherence[1] >= min_coherence)
    if sel.sum() < 5:
        raise DataError(
            "band_hz/min_coherence",
            (band_hz, min_coherence),
            "a band with at least 5 coherent frequencies",
        )
    idx = np.flatnonzero(sel)
    idx = np.arange(idx[0], idx[-1] + 1)  # contiguous range for peak fitting
    return _pick_2x2(tf.freq_hz[idx], tf.h1[:2, :2, idx], "transfer", tf.coherence[:2, idx])


def pick_from_transfer(
    tf: RelativeTransfer,
    *,
    band_hz: tuple[float, float] = PICK_BAND_HZ,
    min_coherence: float = 0.5,
) -> ResonancePicks:
    """The two horizontal resonances from the 2 x 2 horizontal block of H1.

    Only frequencies in ``band_hz`` where both horizontal coherences exceed
    ``min_coherence`` are used.  The parts of ``tf`` (sub-windows of the record) are picked
    the same way; the scatter of their unflagged picks enters the uncertainty.

    Raises
    ------
    ConfigError
        If no frequency of the band is coherent enough.
    """
    picks = _transfer_picks(tf, band_hz, min_coherence)
    parts = [_try_pick(lambda part=part: _transfer_picks(part, band_hz, min_coherence))
             for part in tf.parts]  # fmt: skip
    return _with_scatter(picks, parts)


def pick_from_psd(
    test: Any,
    *,
    segment_s: float = 20.0,
    band_hz: tuple[float, float] = PICK_BAND_HZ,
) -> ResonancePicks:
    """The two horizontal resonances from the test sensor alone (no reference, Sect. 3.4).

    The 2 x 2 horizontal co-spectral matrix is picked as in :func:`pick_from_transfer`, as
    the paper reads the peaks from the raw horizontal PSDs.  No background is divided out:
    next to the resonances the LVL response has deep anti-resonances and falls steeply
    above them, and both a local (running-median) and a power-law background lift the small
    rocking peaks of a soft-ground configuration above the resonances.  The ambient-noise
    slope biases the picks by far less than the 0.3 Hz scatter (Sect. 3.4).

    Raises
    ------
    ConfigError
        For bad records, a record too short for
        :data:`~seislvl.records.spectra.MIN_SEGMENTS_PSD` segments, or a band outside the
        record's frequencies.
    """
    t, _, fs = check_streams(test)
    nperseg = welch_length(t.shape[1], fs, segment_s, MIN_SEGMENTS_PSD, "a PSD pick")
    a = unit_scale(t[:2])
    picks = _psd_picks(t[:2] * a, fs, nperseg, band_hz)
    parts = _sub_picks(
        t[:2] * a, nperseg, MIN_SEGMENTS_PSD, lambda x: _psd_picks(x, fs, nperseg, band_hz)
    )
    with np.errstate(over="ignore"):  # a PSD beyond float range is inf, not an error
        amplitude = picks.amplitude * (1 / a) * (1 / a)
        curves = picks.curves * (1 / a) * (1 / a)
    return _with_scatter(replace(picks, amplitude=amplitude, curves=curves), parts)


def _psd_picks(
    t2: NDArray, fs: float, nperseg: int, band_hz: tuple[float, float]
) -> ResonancePicks:
    f, s = welch_cross_spectra(t2, t2, fs, nperseg)
    sel = (f >= band_hz[0]) & (f <= min(band_hz[1], fs / 2))
    if sel.sum() < 5:
        raise ConfigError("band_hz", band_hz, f"a band inside 0-{fs / 2:g} Hz")
    return _pick_2x2(f[sel], np.real(s[..., sel]), "psd")  # co-spectrum: real directions


def _try_pick(pick: Callable[[], ResonancePicks]) -> ResonancePicks | str:
    """The picks of one sub-window, or the reason they cannot be used: unusable data
    (:class:`~seislvl.errors.DataError`, e.g. no coherent band) or flagged picks.  Bad
    settings and bugs are not caught: they are the same in every sub-window."""
    try:
        p = pick()
    except DataError as exc:
        return str(exc)
    return f"flagged picks ({p.flag_text()})" if p.flagged else p


def _sub_picks(
    x: NDArray, nperseg: int, min_segments: int, pick: Callable[[NDArray], ResonancePicks]
) -> list[ResonancePicks | str]:
    """Picks in up to :data:`SUB_WINDOWS` contiguous parts of the record, each long enough for
    ``min_segments`` Welch segments; a part that cannot be picked gives its reason instead."""
    n = x.shape[-1]
    need = (min_segments + 1) * nperseg // 2
    k = min(SUB_WINDOWS, n // max(need, 1))
    if k < 2:
        return []
    return [_try_pick(lambda j=j: pick(x[..., j * n // k : (j + 1) * n // k])) for j in range(k)]


def _with_scatter(picks: ResonancePicks, parts: list[ResonancePicks | str]) -> ResonancePicks:
    """Add the sub-windows' scatter to the stated uncertainty: the spectral-resolution term
    of the full record combined with the standard error of the sub-window picks.

    Sub-windows left out (their reasons in ``parts``) are counted: the note names them, a
    warning lists them, and when more than :data:`MAX_SUB_WINDOWS_LEFT_OUT` of them are
    left out both picks are flagged "unstable in sub-windows".  With no sub-windows (a
    record too short to cut) or fewer than two usable ones, the uncertainty is the
    resolution term alone and the note says why."""
    used = [p for p in parts if isinstance(p, ResonancePicks)]
    left = tuple(p for p in parts if isinstance(p, str))
    picks = replace(picks, sub_windows=len(parts), sub_windows_left_out=left)
    if not parts:
        note = "uncertainty from the resolution only (record too short for sub-windows)"
        return replace(picks, uncertainty_note=note)
    if left:
        warnings.warn(
            f"{len(left)} of {len(parts)} sub-windows left out of the pick scatter: "
            + "; ".join(left),
            stacklevel=3,
        )
    if len(left) > MAX_SUB_WINDOWS_LEFT_OUT * len(parts):
        flag = "unstable in sub-windows"
        picks = replace(picks, flags=tuple((*fl, flag) for fl in picks.flags))
    if len(used) < 2:
        note = (
            f"uncertainty from the resolution only ({len(used)} of {len(parts)} sub-windows "
            "could be picked)"
        )
        return replace(picks, uncertainty_note=note)
    f = np.array([p.freq_hz for p in used])
    sem = np.std(f, axis=0, ddof=1) / math.sqrt(len(used))
    unc = np.hypot(picks.uncertainty_hz, sem)
    note = f"resolution and the scatter of {len(used)} sub-windows"
    if left:
        note += f" ({len(left)} of {len(parts)} left out)"
    return replace(picks, uncertainty_hz=unc, uncertainty_note=note)
