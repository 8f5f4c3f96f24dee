"""Measuring the LVL resonances in records (Sect. 3.3-3.4, Fig. 8).

* :func:`check_streams`: the test (and reference) Streams as arrays, with clear errors for
  mismatched rates, start times, lengths or components, gaps, dead channels, NaNs and clipping.
* :func:`relative_transfer`: reference -> test transfer function by Welch cross-spectra
  (H1 = S_rt/S_rr, H2 = S_tt/S_tr, and the PSD ratio the paper uses), coherence and phase
  (SciPy's ``csd``/``welch``).
* :func:`alignment_angle`: the rotation of the test sensor about the vertical that minimises
  the incoherent power between reference and test (Sect. 3.3.1).
* :func:`pick_from_transfer` and :func:`pick_from_psd`: the two horizontal resonances and
  their directions, from the 2 x 2 horizontal transfer matrix restricted to the coherent band,
  or, without a reference (as on Mars), from the test sensor's 2 x 2 horizontal PSD matrix
  (Sect. 3.4).  Every pick carries its quality (prominence over the band's background,
  half-power width, distance to the band edges, coherence with the reference) and is flagged
  when it sits at a band edge, is not prominent or not coherent.
* :func:`check_band`: before picking, the band against the record's Nyquist frequency and
  the model's predicted resonances; says in words when the resonances cannot be in the record
  (Sect. 6: the SEIS FIR removes them, plain decimation would alias them).
* :func:`prepare_record`: raw U/V/W channels rotated to Z/N/E with the inventory (ObsPy),
  optionally with the instrument response removed, saying what was done and the units.

Picking: at every frequency the symmetric part of the 2 x 2 matrix is diagonalised; the first
resonance is the largest eigen-gain and its eigenvector's azimuth; the second is the peak of
the gain along the perpendicular direction.  Peaks are refined by a parabola through the
three highest bins; the uncertainty is the spectral resolution over sqrt(12) combined with
the half-width of the parabola's vertex shift.  PSD picks are made on the raw horizontal
co-spectral matrix (the paper reads the peaks from the horizontal PSDs alone).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import scipy.optimize
import scipy.signal
from numpy.typing import NDArray

from seislvl.errors import ConfigError

__all__ = [
    "BandCheck",
    "PreparedRecord",
    "RelativeTransfer",
    "ResonancePicks",
    "ResonanceTrack",
    "WindowedTransfer",
    "alignment_angle",
    "check_band",
    "check_streams",
    "pick_from_psd",
    "pick_from_transfer",
    "prepare_record",
    "record_span",
    "relative_transfer",
    "relative_transfer_from_files",
    "rotate_horizontal",
    "track_resonances",
]

_HORIZONTAL = (("1", "E", "X"), ("2", "N", "Y"))


def _component(tr: Any) -> str:
    return tr.stats.channel[-1:].upper()


def check_streams(test: Any, reference: Any | None = None) -> tuple[NDArray, NDArray | None, float]:
    """Validate the Streams and return (test (3, n), reference (3, n) or None, rate).

    Components: ``1``/``E``/``X``, ``2``/``N``/``Y`` and ``Z``, one trace each.

    Raises
    ------
    ConfigError
        Naming the problem: gaps (with their times; split the record or merge it first),
        missing/duplicate components, different sampling rates, start times or lengths,
        dead (constant) channels, NaNs, or clipped channels (more than 0.1 % of the
        samples at the channel's extreme value).
    """

    def arrays(st: Any, label: str) -> tuple[NDArray, float, Any]:
        gaps = st.get_gaps()
        if gaps:
            g = gaps[0]
            raise ConfigError(
                f"{label} stream",
                f"{len(gaps)} gap(s), first {g[0]}.{g[1]}.{g[2]}.{g[3]} {g[4]} - {g[5]}",
                "continuous traces (split or merge)",
            )
        found = {}
        for tr in st:
            comp = _component(tr)
            key = "1" if comp in _HORIZONTAL[0] else "2" if comp in _HORIZONTAL[1] else comp
            if key in found:
                raise ConfigError(f"{label} component", comp, "one trace per component")
            found[key] = tr
        missing = [c for c in ("1", "2", "Z") if c not in found]
        if missing:
            hint = (
                " (raw U/V/W channels: rotate them with the inventory, --inventory FILE)"
                if {"U", "V", "W"} <= set(found)
                else ""
            )
            raise ConfigError(f"{label} components", sorted(found), "1/E, 2/N and Z" + hint)
        trs = [found[c] for c in ("1", "2", "Z")]
        rates = {float(tr.stats.sampling_rate) for tr in trs}
        starts = [tr.stats.starttime for tr in trs]
        lengths = {tr.stats.npts for tr in trs}
        if len(rates) > 1:
            raise ConfigError(f"{label} sampling rates", sorted(rates), "equal on all components")
        fs = rates.pop()
        if max(starts) - min(starts) > 0.5 / fs:
            raise ConfigError(
                f"{label} start times", [str(s) for s in starts], "within half a sample"
            )
        if len(lengths) > 1:
            raise ConfigError(f"{label} lengths", sorted(lengths), "equal on all components")
        data = np.array([np.asarray(tr.data, dtype=float) for tr in trs])
        for tr, x in zip(trs, data, strict=True):
            sid = tr.id
            if not np.all(np.isfinite(x)):
                raise ConfigError(sid, "NaN or inf samples", "finite samples")
            if np.ptp(x) == 0:
                raise ConfigError(sid, "constant (dead) channel", "a live channel")
            extreme = np.abs(x).max()
            if np.count_nonzero(np.abs(x) == extreme) > max(3, 1e-3 * x.size):
                raise ConfigError(sid, f"clipped at {extreme:g}", "unclipped data")
        return data, fs, starts[0]

    t, fs, t0 = arrays(test, "test")
    if reference is None:
        return t, None, fs
    r, fs_r, r0 = arrays(reference, "reference")
    if r.shape == t.shape and np.array_equal(r, t):
        raise ConfigError("reference", "identical to the test record", "a separate sensor")
    if fs_r != fs:
        raise ConfigError("sampling rates", (fs, fs_r), "the same for test and reference")
    if abs(r0 - t0) > 0.5 / fs:
        raise ConfigError("start times", (str(t0), str(r0)), "the same for test and reference")
    if r.shape != t.shape:
        raise ConfigError("lengths", (t.shape[1], r.shape[1]), "the same for test and reference")
    return t, r, fs


def rotate_horizontal(data: NDArray, angle_deg: float, *, in_place: bool = False) -> NDArray:
    """Rotate components 1, 2 of (3, n) data by ``angle_deg`` about the vertical (undoing a
    sensor rotated by that angle); ``in_place`` overwrites ``data`` (one component of
    temporary memory instead of a copy of all three)."""
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    out = data if in_place else data.copy()
    first = c * data[0] - s * data[1]
    out[1] = s * data[0] + c * data[1]
    out[0] = first
    return out


@dataclass(frozen=True)
class RelativeTransfer:
    """Reference -> test transfer functions (Welch).

    Attributes
    ----------
    freq_hz
        (n_freq,).
    h1, h2
        (3 test, 3 reference, n_freq) complex: ``S_rt / S_rr`` and ``S_tt / S_tr``.
    psd_ratio
        (3, n_freq) ``sqrt(S_tt / S_rr)`` component by component (the paper's estimate).
    coherence
        (3, n_freq) magnitude-squared coherence of each test component with the reference's.
    n_segments
        Number of averaged Welch segments.
    parts
        The same estimate in up to :data:`SUB_WINDOWS` contiguous parts of the record (for
        the scatter of the picks); empty when the record is too short.
    """

    freq_hz: NDArray[np.float64]
    h1: NDArray[np.complex128]
    h2: NDArray[np.complex128]
    psd_ratio: NDArray[np.float64]
    coherence: NDArray[np.float64]
    n_segments: int
    parts: tuple[RelativeTransfer, ...] = ()

    def sub_picks(self, band_hz: tuple[float, float], min_coherence: float) -> list[ResonancePicks]:
        """Unflagged picks of the parts (see :func:`pick_from_transfer`)."""
        out = []
        for part in self.parts:
            try:
                p = pick_from_transfer(part, band_hz=band_hz, min_coherence=min_coherence)
            except ConfigError:
                continue
            if not p.flagged:
                out.append(p)
        return out

    @property
    def phase_deg(self) -> NDArray[np.float64]:
        """Phase of the diagonal of H1 [deg], (3, n_freq)."""
        return np.degrees(np.angle(np.einsum("iif->if", self.h1)))


#: Welch segments a transfer-function estimate needs (3 x 3 cross-spectral matrices and their
#: coherence): with fewer the matrix S_rr is singular or the coherence is meaningless.
MIN_SEGMENTS_TRANSFER = 8
#: Segments a PSD pick needs.
MIN_SEGMENTS_PSD = 4
#: Sub-windows whose picks' scatter enters the stated uncertainty (when the record is long
#: enough for each to hold the minimum number of segments).
SUB_WINDOWS = 4


def _unit_scale(x: NDArray) -> float:
    """A power of two that brings the largest sample near 1: spectra of records scaled by
    1e-200 or 1e200 then neither underflow nor overflow, and the scale is exact."""
    m = float(np.max(np.abs(x)))
    return 2.0 ** -math.frexp(m)[1] if m > 0 and math.isfinite(m) else 1.0


def _welch_length(n: int, fs: float, segment_s: float, minimum: int, what: str) -> int:
    """Samples per Welch segment, after checking that ``n`` samples hold ``minimum``
    segments (half overlap); the error names the length the estimate needs."""
    nperseg = round(segment_s * fs)
    if nperseg < 16 or nperseg > n:
        raise ConfigError("segment_s", segment_s, f"16 samples to the record length ({n / fs:g} s)")
    n_seg = _segments(n, nperseg)
    if n_seg < minimum:
        raise ConfigError(
            "record length",
            f"{n / fs:g} s ({n_seg} Welch segments of {segment_s:g} s)",
            f">= {(minimum + 1) * segment_s / 2:g} s for {what} ({minimum} segments), "
            "or shorter Welch segments (segment_s)",
        )
    return nperseg


def _segments(n: int, nperseg: int) -> int:
    return max(0, (n - nperseg) // (nperseg // 2) + 1) if n >= nperseg else 0


#: Welch segments per chunk of :func:`_spectra` (bounds the memory of long records).
_SEGMENTS_PER_CHUNK = 128


def _spectra(x: NDArray, y: NDArray, fs: float, nperseg: int) -> tuple[NDArray, NDArray]:
    """Cross-spectral matrix S[i, j] = csd(x_i, y_j), (n_x, n_y, n_freq).

    SciPy's Welch estimate (Hann window, half overlap, mean of the segments), computed over
    chunks of :data:`_SEGMENTS_PER_CHUNK` segments and averaged with their counts: the same
    number as one call on the whole record, in memory that does not grow with its length.
    """
    n = x.shape[-1]
    hop = nperseg - nperseg // 2
    n_seg = (n - nperseg) // hop + 1
    total, f = None, None
    for k0 in range(0, n_seg, _SEGMENTS_PER_CHUNK):
        k = min(_SEGMENTS_PER_CHUNK, n_seg - k0)
        i0, i1 = k0 * hop, (k0 + k - 1) * hop + nperseg
        f, s = scipy.signal.csd(
            x[:, None, i0:i1], y[None, :, i0:i1], fs=fs, nperseg=nperseg, axis=-1
        )
        total = s * k if total is None else total + s * k
    return f, total / n_seg


def relative_transfer(
    test: Any, reference: Any, *, segment_s: float = 20.0, align: bool = True
) -> tuple[RelativeTransfer, float]:
    """Transfer function of the LVL from a reference on the ground to a test sensor on it.

    Parameters
    ----------
    test, reference
        ObsPy Streams (components 1/E, 2/N, Z), same rate, start and length.
    segment_s
        Welch segment length [s] (resolution 1/segment_s; 20 s gives 0.05 Hz).
    align
        First rotate the test horizontals by :func:`alignment_angle`.

    Returns
    -------
    (RelativeTransfer, rotation angle [deg] applied to the test sensor's horizontals)
    """
    t, r, fs = check_streams(test, reference)
    nperseg = _welch_length(t.shape[1], fs, segment_s, MIN_SEGMENTS_TRANSFER, "a transfer function")
    a, b = _unit_scale(t), _unit_scale(r)  # exact powers of two, undone below
    t *= a  # check_streams returned fresh arrays: scale them in place
    r *= b
    angle = alignment_angle(t, r, fs, nperseg=nperseg) if align else 0.0
    t = rotate_horizontal(t, angle, in_place=True)
    g = b / a  # undo the scales: H = H' b / a
    n = t.shape[1]
    need = (MIN_SEGMENTS_TRANSFER + 1) * nperseg // 2
    k = min(SUB_WINDOWS, n // need)
    cuts = [(j * n // k, (j + 1) * n // k) for j in range(k)] if k >= 2 else []
    parts = tuple(_transfer(t[:, i:j], r[:, i:j], fs, nperseg, g) for i, j in cuts)
    return replace(_transfer(t, r, fs, nperseg, g), parts=parts), angle


def _transfer(t: NDArray, r: NDArray, fs: float, nperseg: int, g: float) -> RelativeTransfer:
    """H1, H2, PSD ratio and coherence of aligned (3, n) test and reference arrays; ``g``
    undoes the amplitude scales."""
    f, s_rr = _spectra(r, r, fs, nperseg)
    _, s_rt = _spectra(r, t, fs, nperseg)  # (ref, test, f): E[R* T]
    _, s_tt = _spectra(t, t, fs, nperseg)
    return _finish(f, s_rr, s_rt, s_tt, _segments(t.shape[1], nperseg), g)


def _finish(
    f: NDArray, s_rr: NDArray, s_rt: NDArray, s_tt: NDArray, n_seg: int, g: float
) -> RelativeTransfer:
    """The transfer functions from the (3, 3, n_freq) spectral matrices."""
    # H1: T = H R  ->  S_rt[j, i] = sum_k H[i, k] S_rr[j, k]  ->  H = S_tr S_rr^-1
    s_tr = np.conj(np.transpose(s_rt, (1, 0, 2)))
    try:
        inv_rr = np.linalg.inv(np.moveaxis(s_rr, -1, 0))
        inv_rt = np.linalg.inv(np.moveaxis(s_rt, -1, 0))
    except np.linalg.LinAlgError:
        raise ConfigError(
            "reference", "cross-spectral matrix singular", "three independent components"
        ) from None
    h1 = np.einsum("ikf,kjf->ijf", s_tr, np.moveaxis(inv_rr, 0, -1))
    h2 = np.einsum("ikf,kjf->ijf", s_tt, np.moveaxis(inv_rt, 0, -1))
    diag_tt = np.einsum("iif->if", s_tt).real
    diag_rr = np.einsum("iif->if", s_rr).real
    diag_rt = np.einsum("iif->if", s_rt)
    with np.errstate(divide="ignore", invalid="ignore"):
        coh = np.nan_to_num(np.abs(diag_rt) ** 2 / (diag_rr * diag_tt))
        ratio = np.sqrt(diag_tt / diag_rr) * g
    return RelativeTransfer(f, h1 * g, h2 * g, ratio, coh, n_seg)


def alignment_angle(
    t: NDArray, r: NDArray, fs: float, *, nperseg: int, band_hz: tuple[float, float] = (1.0, 15.0)
) -> float:
    """Angle [deg] by which the test horizontals are rotated relative to the reference,
    minimising the incoherent power of the test horizontals in ``band_hz`` (where the LVL
    moves with the ground)."""
    f, s_tt = _spectra(t[:2], t[:2], fs, nperseg)
    _, s_tr = _spectra(t[:2], r[:2], fs, nperseg)
    _, s_rr = _spectra(r[:2], r[:2], fs, nperseg)
    return _angle_from_spectra(f, s_tt, s_tr, s_rr, fs, band_hz)


def _angle_from_spectra(
    f: NDArray, s_tt: NDArray, s_tr: NDArray, s_rr: NDArray, fs: float, band_hz: tuple
) -> float:
    """:func:`alignment_angle` from the horizontal (2, 2, n_freq) spectral matrices."""
    band = (f >= band_hz[0]) & (f <= band_hz[1])
    if not band.any():
        raise ConfigError("band_hz", band_hz, f"within 0-{fs / 2:g} Hz")
    s_tt, s_tr, s_rr = s_tt[..., band], s_tr[..., band], s_rr[..., band]

    def incoherent(theta_deg: float) -> float:
        a = math.radians(theta_deg)
        rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        stt = np.einsum("ij,jkf,lk->ilf", rot, s_tt, rot)
        str_ = np.einsum("ij,jkf->ikf", rot, s_tr)
        total = 0.0
        for i in range(2):
            total += float(np.sum(stt[i, i].real - np.abs(str_[i, i]) ** 2 / s_rr[i, i].real))
        return total

    grid = np.arange(-180.0, 180.0, 5.0)
    start = grid[int(np.argmin([incoherent(x) for x in grid]))]
    res = scipy.optimize.minimize_scalar(
        incoherent, bounds=(start - 5, start + 5), method="bounded", options={"xatol": 1e-3}
    )
    theta = float(res.x)
    # the incoherent power cannot tell theta from theta + 180 (both horizontals flip sign):
    # keep the angle for which test and reference are in phase below the resonances
    a = math.radians(theta)
    co = (
        math.cos(a) * s_tr[0, 0]
        - math.sin(a) * s_tr[1, 0]
        + math.sin(a) * s_tr[0, 1]
        + math.cos(a) * s_tr[1, 1]
    )
    if float(np.sum(co.real)) < 0:
        theta += 180.0
    return float((theta + 180.0) % 360.0 - 180.0)


#: A pick is flagged below this prominence (peak over the median of the band).
MIN_PROMINENCE = 3.0
#: A pick is flagged below this coherence with the reference (transfer picks).
MIN_PICK_COHERENCE = 0.5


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
        ``"low prominence"``, ``"low coherence"``, ``"no half-power width"``.
    """

    freq_hz: NDArray[np.float64]
    direction_deg: NDArray[np.float64]
    amplitude: NDArray[np.float64]
    uncertainty_hz: NDArray[np.float64]
    method: str
    band_hz: tuple[float, float] = (math.nan, math.nan)
    prominence: NDArray[np.float64] = field(default_factory=lambda: np.full(2, np.nan))
    width_hz: NDArray[np.float64] = field(default_factory=lambda: np.full(2, np.nan))
    edge_distance_hz: NDArray[np.float64] = field(default_factory=lambda: np.full(2, np.nan))
    coherence: NDArray[np.float64] = field(default_factory=lambda: np.full(2, np.nan))
    flags: tuple[tuple[str, ...], ...] = ((), ())
    uncertainty_note: str = "spectral resolution"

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
            "statement": self.statement(),
        }


def _quality(
    f: NDArray, g: NDArray, f_pick: float, coherence: float
) -> tuple[float, float, float, tuple[str, ...]]:
    """Prominence, half-power width, edge distance and flags of one pick on curve ``g``."""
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
    quality = [_quality(f, g, p[0], c) for (p, _, g), c in zip(picks, coh_out, strict=True)]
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
    )


def pick_from_transfer(
    tf: RelativeTransfer,
    *,
    band_hz: tuple[float, float] = (20.0, 60.0),
    min_coherence: float = 0.5,
) -> ResonancePicks:
    """The two horizontal resonances from the 2 x 2 horizontal block of H1.

    Only frequencies in ``band_hz`` where both horizontal coherences exceed
    ``min_coherence`` are used.

    Raises
    ------
    ConfigError
        If no frequency of the band is coherent enough.
    """
    sel = (tf.freq_hz >= band_hz[0]) & (tf.freq_hz <= band_hz[1])
    sel &= (tf.coherence[0] >= min_coherence) & (tf.coherence[1] >= min_coherence)
    if sel.sum() < 5:
        raise ConfigError(
            "band_hz/min_coherence",
            (band_hz, min_coherence),
            "a band with at least 5 coherent frequencies",
        )
    idx = np.flatnonzero(sel)
    idx = np.arange(idx[0], idx[-1] + 1)  # contiguous range for peak fitting
    picks = _pick_2x2(tf.freq_hz[idx], tf.h1[:2, :2, idx], "transfer", tf.coherence[:2, idx])
    return _with_scatter(picks, list(tf.sub_picks(band_hz, min_coherence)))


def pick_from_psd(
    test: Any,
    *,
    segment_s: float = 20.0,
    band_hz: tuple[float, float] = (20.0, 60.0),
) -> ResonancePicks:
    """The two horizontal resonances from the test sensor alone (no reference, Sect. 3.4).

    The 2 x 2 horizontal co-spectral matrix is picked as in :func:`pick_from_transfer`, as
    the paper reads the peaks from the raw horizontal PSDs.  No background is divided out:
    next to the resonances the LVL response has deep anti-resonances and falls steeply
    above them, and both a local (running-median) and a power-law background lift the small
    rocking peaks of a soft-ground configuration above the resonances.  The ambient-noise
    slope biases the picks by far less than the 0.3 Hz scatter (Sect. 3.4).
    """
    t, _, fs = check_streams(test)
    nperseg = _welch_length(t.shape[1], fs, segment_s, MIN_SEGMENTS_PSD, "a PSD pick")
    a = _unit_scale(t[:2])
    picks = _psd_picks(t[:2] * a, fs, nperseg, band_hz)
    parts = _sub_picks(
        t[:2] * a, nperseg, MIN_SEGMENTS_PSD, lambda x: _psd_picks(x, fs, nperseg, band_hz)
    )
    with np.errstate(over="ignore"):  # a PSD beyond float range is inf, not an error
        amplitude = picks.amplitude * (1 / a) * (1 / a)
    return _with_scatter(replace(picks, amplitude=amplitude), parts)


def _psd_picks(
    t2: NDArray, fs: float, nperseg: int, band_hz: tuple[float, float]
) -> ResonancePicks:
    f, s = _spectra(t2, t2, fs, nperseg)
    sel = (f >= band_hz[0]) & (f <= min(band_hz[1], fs / 2))
    if sel.sum() < 5:
        raise ConfigError("band_hz", band_hz, f"a band inside 0-{fs / 2:g} Hz")
    return _pick_2x2(f[sel], np.real(s[..., sel]), "psd")  # co-spectrum: real directions


def _sub_picks(x: NDArray, nperseg: int, min_segments: int, pick: Any) -> list[ResonancePicks]:
    """Picks in up to :data:`SUB_WINDOWS` contiguous parts of the record, each long enough for
    ``min_segments`` Welch segments; parts that cannot be picked are left out."""
    n = x.shape[-1]
    need = (min_segments + 1) * nperseg // 2
    k = min(SUB_WINDOWS, n // max(need, 1))
    out = []
    if k < 2:
        return out
    for j in range(k):
        part = x[..., j * n // k : (j + 1) * n // k]
        try:
            p = pick(part)
        except ConfigError:
            continue
        if not p.flagged:
            out.append(p)
    return out


def _with_scatter(picks: ResonancePicks, parts: list[ResonancePicks]) -> ResonancePicks:
    """Add the sub-windows' scatter to the stated uncertainty: the spectral-resolution term
    of the full record combined with the standard error of the sub-window picks; with fewer
    than two usable sub-windows the uncertainty is the resolution term alone, and a flag
    says so."""
    if len(parts) < 2:
        note = "uncertainty from the resolution only (record too short for sub-windows)"
        return replace(picks, uncertainty_note=note)
    f = np.array([p.freq_hz for p in parts])
    sem = np.std(f, axis=0, ddof=1) / math.sqrt(len(parts))
    unc = np.hypot(picks.uncertainty_hz, sem)
    note = f"resolution and the scatter of {len(parts)} sub-windows"
    return replace(picks, uncertainty_hz=unc, uncertainty_note=note)


@dataclass(frozen=True)
class ResonanceTrack:
    """Resonance picks in consecutive windows of a long record.

    Attributes
    ----------
    start_times
        Window start times (ObsPy ``UTCDateTime``), one per window.
    freq_hz, direction_deg
        (n_windows, 2) picks; NaN where a window could not be picked.
    method
        ``"transfer"`` (with a reference) or ``"psd"``.
    flags
        One message per window: empty when picked, else why not (gap, dead channel, ...).
    """

    start_times: tuple[Any, ...]
    freq_hz: NDArray[np.float64]
    direction_deg: NDArray[np.float64]
    method: str
    flags: tuple[str, ...]

    @property
    def scatter_hz(self) -> NDArray[np.float64]:
        """Standard deviation of each resonance over the picked windows, (2,); NaN where
        fewer than two windows were picked."""
        ok = np.isfinite(self.freq_hz)
        out = np.full(self.freq_hz.shape[1], np.nan)
        for k in range(out.size):
            if ok[:, k].sum() >= 2:
                out[k] = float(np.std(self.freq_hz[ok[:, k], k]))
        return out


def _pick_window(
    test: Any, reference: Any | None, segment_s: float, band_hz: tuple[float, float]
) -> tuple[NDArray, NDArray, str]:
    try:
        if reference is None:
            p = pick_from_psd(test, segment_s=segment_s, band_hz=band_hz)
        else:
            tf, _ = relative_transfer(test, reference, segment_s=segment_s)
            p = pick_from_transfer(tf, band_hz=band_hz)
    except ConfigError as exc:
        return np.full(2, np.nan), np.full(2, np.nan), str(exc)
    if p.flagged:  # a band-edge or weak pick is not a measurement
        return np.full(2, np.nan), np.full(2, np.nan), f"flagged picks ({p.flag_text()})"
    return p.freq_hz, p.direction_deg, ""


def _pick_scattered(
    window: tuple[Any, Any | None], segment_s: float, band_hz: tuple[float, float]
) -> tuple[NDArray, NDArray, str]:
    return _pick_window(window[0], window[1], segment_s, band_hz)


def track_resonances(
    test: Any,
    reference: Any | None = None,
    *,
    window_s: float = 3600.0,
    segment_s: float = 20.0,
    band_hz: tuple[float, float] = (20.0, 60.0),
    progress: bool | None = None,
    dask: str | Any | None = None,
) -> ResonanceTrack:
    """Pick the resonances in consecutive windows of a long record (Sect. 3.3.1: 0.3 Hz
    scatter over 42 hourly windows).

    A window that cannot be picked (a gap, a dead or clipped channel, no coherent band) or
    whose picks are flagged (at a band edge, low prominence or coherence, see
    :class:`ResonancePicks`) gets NaN and the reason, never a silent number.  ``dask`` runs
    the windows on Dask workers (``"local"`` or a scheduler address), with the same result.
    """
    import sys

    from tqdm.auto import tqdm

    if not window_s > 0:
        raise ConfigError("window_s", window_s, "> 0")
    if not (0 < band_hz[0] < band_hz[1]):  # else every window would only be flagged
        raise ConfigError("band_hz", band_hz, "0 < low < high")
    t0 = max(tr.stats.starttime for tr in test)
    t1 = min(tr.stats.endtime for tr in test) + test[0].stats.delta  # end of the last sample
    starts = []
    t = t0
    while t + window_s <= t1 + 1e-6:
        starts.append(t)
        t += window_s
    if not starts:
        raise ConfigError("window_s", window_s, f"<= the record length ({t1 - t0:g} s)")

    def cut(st: Any, s: Any) -> Any:
        return st.slice(s, s + window_s - 0.5 * st[0].stats.delta, nearest_sample=False)

    windows = [(cut(test, s), None if reference is None else cut(reference, s)) for s in starts]
    if progress is None:
        progress = sys.stderr.isatty()
    results = []
    if dask is None:
        for tw, rw in tqdm(windows, disable=not progress, desc="windows"):
            results.append(_pick_window(tw, rw, segment_s, band_hz))
    else:
        from seislvl.scale import dask_client

        with dask_client(dask) as client:
            data = client.scatter(windows)  # ship the samples once, not inside the graph
            futures = [
                client.submit(_pick_scattered, w, segment_s, band_hz, pure=False) for w in data
            ]
            results = client.gather(futures)
    return ResonanceTrack(
        tuple(starts),
        np.array([r[0] for r in results]),
        np.array([r[1] for r in results]),
        "psd" if reference is None else "transfer",
        tuple(r[2] for r in results),
    )


@dataclass(frozen=True)
class BandCheck:
    """The picking band against the record and the model (:func:`check_band`).

    Attributes
    ----------
    band_hz
        The requested band.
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
        return {
            "band_hz": list(self.band_hz),
            "nyquist_hz": self.nyquist_hz,
            "predicted_hz": list(self.predicted_hz),
            "can_pick": self.can_pick,
            "in_band": self.in_band,
            "statement": self.statement,
        }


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
    p = tuple(float(x) for x in np.sort(np.asarray(predicted_hz, dtype=float)))
    pred = f"{model} puts the LVL horizontal resonances at {p[0]:.2f} and {p[1]:.2f} Hz"
    in_band = lo <= p[0] and p[1] <= hi
    if p[0] > nyq:
        statement = (
            f"{pred}, above this record's Nyquist frequency of {nyq:g} Hz ({fs_hz:g} sps): "
            "the resonances cannot be in this record. The SEIS FIR decimation removes energy "
            "above the Nyquist frequency, and decimating without it would alias the "
            "resonances to other frequencies (Sect. 6); a peak found below "
            f"{nyq:g} Hz is not an LVL resonance. Use data sampled above {2 * p[1]:.0f} sps "
            "(e.g. the 100 sps SP channels for resonances below 50 Hz)."
        )
        return BandCheck((lo, hi), nyq, p, False, statement, in_band)  # type: ignore[arg-type]
    if lo >= nyq:
        raise ConfigError(
            "--band",
            (lo, hi),
            f"0 < FMIN < FMAX with FMIN below this record's Nyquist frequency ({nyq:g} Hz)",
        )
    notes = [pred]
    if p[1] > nyq:
        notes.append(f"the upper one is above this record's Nyquist frequency {nyq:g} Hz")
    if hi > nyq:
        notes.append(f"the band is cut at the Nyquist frequency, {lo:g}-{nyq:g} Hz")
    if not in_band:
        notes.append(
            f"the band {lo:g}-{hi:g} Hz does not contain both: picks there may not be the LVL's"
        )
    return BandCheck(
        (lo, min(hi, nyq)),
        nyq,
        p,
        True,
        "; ".join(notes) + ".",
        in_band,  # type: ignore[arg-type]
    )


@dataclass(frozen=True)
class PreparedRecord:
    """A record made ready for picking (:func:`prepare_record`).

    Attributes
    ----------
    stream
        The Stream (Z/N/E after rotation).
    units
        Units of the samples: ``"counts"`` or ``"m/s"``.
    steps
        What was done, in words, in order.
    """

    stream: Any
    units: str
    steps: tuple[str, ...]


def _has_uvw(st: Any) -> bool:
    comps = {_component(tr) for tr in st}
    return {"U", "V", "W"} <= comps


def prepare_record(
    stream: Any,
    inventory: Any | None = None,
    *,
    remove_response: bool = False,
    pre_filt_fraction: float = 0.8,
) -> PreparedRecord:
    """Rotate raw U/V/W channels to Z/N/E with the inventory, optionally removing the
    instrument response (ObsPy).

    The VBB U/V/W sensitivities differ (up to 5 % on InSight), so counts are not rotated as
    they are: each channel is first divided by its overall sensitivity
    (``Stream.remove_sensitivity``, flat band), or, with ``remove_response``, corrected for
    its whole response (``Stream.remove_response(output="VEL")`` with a cosine pre-filter
    from 0.005 to ``pre_filt_fraction`` of the Nyquist frequency).  Then
    ``Stream.rotate("->ZNE", inventory=..., components=("UVW",))`` uses the channels'
    azimuths and dips.  Streams already in Z/N/E (or 1/2/Z) only get the response step.

    Returns
    -------
    PreparedRecord

    Raises
    ------
    ConfigError
        If U/V/W channels come without an inventory, or ObsPy cannot apply it (channel not
        in the inventory, no response or orientation).
    """
    steps: list[str] = []
    units = "counts"
    uvw = _has_uvw(stream)
    if inventory is None:
        if uvw:
            raise ConfigError(
                "--inventory",
                None,
                "a StationXML file with the U/V/W azimuths, dips and responses, to rotate "
                "the raw U/V/W channels to Z/N/E",
            )
        if remove_response:
            raise ConfigError("--remove-response", True, "used with --inventory")
        return PreparedRecord(stream, units, ())  # nothing to do: no copy of a long record
    st = stream.copy()
    if not 0 < pre_filt_fraction < 1:
        raise ConfigError("pre_filt_fraction", pre_filt_fraction, "0 < fraction < 1")
    try:
        if remove_response:
            nyq = 0.5 * min(tr.stats.sampling_rate for tr in st)
            pre = (0.0025 * nyq, 0.005 * nyq, pre_filt_fraction * nyq, 0.95 * nyq)
            st.detrend("demean")
            st.remove_response(inventory=inventory, output="VEL", pre_filt=pre)
            steps.append(
                "instrument response removed with the inventory (ObsPy remove_response, "
                f"output velocity, pre-filter {pre[1]:.3g}-{pre[2]:.3g} Hz)"
            )
        else:
            sens = {}
            for tr in st:
                sens[tr.stats.channel] = inventory.get_response(
                    tr.id, tr.stats.starttime
                ).instrument_sensitivity.value
            st.remove_sensitivity(inventory)
            spread = (max(sens.values()) / min(sens.values()) - 1) * 100
            steps.append(
                "each channel divided by its sensitivity from the inventory (flat band; the "
                f"sensitivities differ by up to {spread:.1f} %)"
            )
        units = "m/s"
        if uvw:
            st.rotate("->ZNE", inventory=inventory, components=("UVW",))
            steps.append(
                "U/V/W rotated to Z/N/E with the inventory's azimuths and dips (ObsPy "
                'Stream.rotate("->ZNE"))'
            )
    except ConfigError:
        raise
    except Exception as exc:  # ObsPy raises many types for a mismatched inventory
        raise ConfigError(
            "--inventory",
            " ".join(str(exc).split())[:200],
            "an inventory with the record's channels, their responses and orientations",
        ) from None
    return PreparedRecord(st, units, tuple(steps))


def _rotation3(angle_deg: float) -> NDArray:
    a = math.radians(angle_deg)
    return np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0, 0, 1]])


@dataclass(frozen=True)
class WindowedTransfer:
    """:func:`relative_transfer_from_files`: the whole record and each window.

    Attributes
    ----------
    transfer
        The whole record's estimate (the windows' cross-spectra averaged with their segment
        counts, after one alignment of the test sensor); its ``parts`` are four groups of
        windows, for the scatter of the picks.
    angle_deg
        The test sensor's rotation found on the whole record.
    start_times
        Start of each window.
    windows
        Per window: its estimate (aligned with the whole record's angle), or ``None``.
    flags
        Per window: empty, or why it was left out (gap, dead channel, ...).
    """

    transfer: RelativeTransfer
    angle_deg: float
    start_times: tuple[Any, ...]
    windows: tuple[RelativeTransfer | None, ...]
    flags: tuple[str, ...]

    def track(
        self, *, band_hz: tuple[float, float] = (20.0, 60.0), min_coherence: float = 0.5
    ) -> ResonanceTrack:
        """Picks in each window; faulty windows and flagged picks get NaN and the reason."""
        freq, direc, flags = [], [], []
        for w, flag in zip(self.windows, self.flags, strict=True):
            p, why = None, flag
            if w is not None:
                try:
                    p = pick_from_transfer(w, band_hz=band_hz, min_coherence=min_coherence)
                except ConfigError as exc:
                    why = str(exc)
                else:
                    why = "" if p.reliable else f"flagged picks ({p.flag_text()})"
            ok = p is not None and p.reliable
            freq.append(p.freq_hz if ok else np.full(2, np.nan))
            direc.append(p.direction_deg if ok else np.full(2, np.nan))
            flags.append(why)
        return ResonanceTrack(
            self.start_times, np.array(freq), np.array(direc), "transfer", tuple(flags)
        )


def record_span(path: str) -> tuple[Any, Any, float]:
    """Start, end (after the last sample) and sampling rate of a record file, from its
    headers only.

    Raises
    ------
    DataError
        If ObsPy cannot read the file.
    """
    import obspy

    from seislvl.errors import DataError

    try:
        head = obspy.read(str(path), headonly=True)
    except Exception as exc:  # ObsPy raises many types for unreadable files
        raise DataError("record", str(path), f"a readable MiniSEED file ({exc})") from None
    t0 = min(tr.stats.starttime for tr in head)
    t1 = max(tr.stats.endtime for tr in head) + head[0].stats.delta
    return t0, t1, float(head[0].stats.sampling_rate)


def relative_transfer_from_files(
    test_path: str,
    reference_path: str,
    *,
    window_s: float = 3600.0,
    segment_s: float = 20.0,
    align: bool = True,
) -> WindowedTransfer:
    """:func:`relative_transfer` of a long record read window by window from disk.

    Each window is read by time span (ObsPy), checked (:func:`check_streams`) and reduced to
    its 3 x 3 Welch cross-spectral matrices; the whole record's estimate averages them with
    their segment counts, so memory grows with one window, not with the record, and time
    linearly with it.  The test sensor's rotation is found once from the summed spectra and
    applied to them (``S_tt -> R S_tt R^T``, ``S_rt -> S_rt R^T``).  A faulty window (a
    gap, a dead or clipped channel, a mismatch) is left out with its reason, and the rest
    goes on.

    Raises
    ------
    ConfigError
        If no window can be used, or the test file cannot be read.
    """
    import obspy

    if not (math.isfinite(window_s) and window_s > 0):
        raise ConfigError("window_s", window_s, "> 0")
    t0, t1, fs_head = record_span(test_path)
    delta = 1.0 / fs_head
    starts, t = [], t0
    while t + window_s <= t1 + 1e-6:
        starts.append(t)
        t += window_s
    if not starts:
        raise ConfigError("window_s", window_s, f"<= the record length ({t1 - t0:g} s)")
    spectra: list[tuple | None] = []
    flags: list[str] = []
    scale: tuple[float, float] | None = None
    for s0 in starts:
        s1 = s0 + window_s - 0.5 * delta
        try:
            tw = obspy.read(str(test_path), starttime=s0, endtime=s1, nearest_sample=False)
            rw = obspy.read(str(reference_path), starttime=s0, endtime=s1, nearest_sample=False)
        except Exception as exc:  # ObsPy raises many types for unreadable files
            spectra.append(None)
            flags.append(f"unreadable ({exc})")
            continue
        try:
            x, y, fs = check_streams(tw, rw)
            nperseg = _welch_length(
                x.shape[1], fs, segment_s, MIN_SEGMENTS_TRANSFER, "a transfer function"
            )
        except ConfigError as exc:
            spectra.append(None)
            flags.append(str(exc))
            continue
        if scale is None:
            scale = (_unit_scale(x), _unit_scale(y))
        x *= scale[0]
        y *= scale[1]
        f, s_rr = _spectra(y, y, fs, nperseg)
        _, s_rt = _spectra(y, x, fs, nperseg)
        _, s_tt = _spectra(x, x, fs, nperseg)
        spectra.append((s_rr, s_rt, s_tt, _segments(x.shape[1], nperseg), f, fs))
        flags.append("")
    good = [sp for sp in spectra if sp is not None]
    if not good or scale is None:
        raise ConfigError("record", flags[0], "at least one usable window")
    f, fs = good[0][4], good[0][5]

    def mean(group: list[tuple]) -> tuple[NDArray, NDArray, NDArray, int]:
        n = sum(sp[3] for sp in group)
        return (*(sum(sp[m] * sp[3] for sp in group) / n for m in range(3)), n)

    s_rr, s_rt, s_tt, n_tot = mean(good)
    angle = 0.0
    if align:
        s_tr = np.conj(np.transpose(s_rt, (1, 0, 2)))
        angle = _angle_from_spectra(f, s_tt[:2, :2], s_tr[:2, :2], s_rr[:2, :2], fs, (1.0, 15.0))
    rot = _rotation3(angle)
    g = scale[1] / scale[0]

    def finish(rr: NDArray, rt: NDArray, tt: NDArray, n: int) -> RelativeTransfer:
        # the test horizontals turned by the angle: t' = R t
        tt2 = np.einsum("ij,jkf,lk->ilf", rot, tt, rot)
        rt2 = np.einsum("jkf,lk->jlf", rt, rot)
        return _finish(f, rr, rt2, tt2, n, g)

    windows = tuple(None if sp is None else finish(*sp[:4]) for sp in spectra)
    k = min(SUB_WINDOWS, len(good))
    groups = [good[j * len(good) // k : (j + 1) * len(good) // k] for j in range(k)]
    parts = tuple(finish(*mean(grp)) for grp in groups) if k >= 2 else ()
    whole = replace(finish(s_rr, s_rt, s_tt, n_tot), parts=parts)
    return WindowedTransfer(whole, angle, tuple(starts), windows, tuple(flags))
