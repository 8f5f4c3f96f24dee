"""The LVL transfer function from a reference on the ground to a test sensor on it
(Sect. 3.3, Fig. 8).

* :func:`relative_transfer`: reference -> test transfer functions by Welch cross-spectra
  (H1 = S_tr S_rr^-1, H2 = S_tt S_rt^-1, and the component-by-component PSD ratio the paper
  uses), with the coherence and the phase;
* :func:`alignment_angle`: the rotation of the test sensor about the vertical that
  minimises the incoherent power between reference and test (Sect. 3.3.1).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import scipy.optimize
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import ConfigError, DataError, SeislvlDeprecationWarning
from seislvl.frames import rotation_about_vertical
from seislvl.records.spectra import (
    MIN_SEGMENTS_TRANSFER,
    SUB_WINDOWS,
    CrossSpectra,
    cross_spectra,
    unit_scale,
    welch_cross_spectra,
    welch_length,
)
from seislvl.records.streams import check_streams, turn_horizontal

__all__ = [
    "ALIGNMENT_BAND_HZ",
    "RelativeTransfer",
    "alignment_angle",
    "angle_from_spectra",
    "relative_transfer",
    "transfer_from_spectra",
]

#: Band where the LVL moves with the ground, used to align the test sensor [Hz].
ALIGNMENT_BAND_HZ = (1.0, 15.0)
_COMPONENTS = ("1 (X)", "2 (Y)", "Z")


@dataclass(frozen=True)
class RelativeTransfer:
    """Reference -> test transfer functions (Welch).

    Attributes
    ----------
    freq_hz
        (n_freq,).
    h1, h2
        (3 test, 3 reference, n_freq) complex: ``S_tr S_rr^-1`` and ``S_tt S_rt^-1``.
    psd_ratio
        (3, n_freq) ``sqrt(S_tt / S_rr)`` component by component (the paper's estimate).
    coherence
        (3, n_freq) magnitude-squared coherence of each test component with the reference's.
    n_segments
        Number of averaged Welch segments.
    parts
        The same estimate in up to :data:`~seislvl.records.spectra.SUB_WINDOWS` contiguous
        parts of the record (for the scatter of the picks); empty when the record is too
        short.
    rotation_deg
        The angle [deg] by which the test sensor's horizontals were turned onto the
        reference's before the estimate (:func:`alignment_angle`; 0 without alignment).
    """

    freq_hz: NDArray[np.float64]
    h1: NDArray[np.complex128]
    h2: NDArray[np.complex128]
    psd_ratio: NDArray[np.float64]
    coherence: NDArray[np.float64]
    n_segments: int
    parts: tuple[RelativeTransfer, ...] = ()
    rotation_deg: float = 0.0

    def __iter__(self) -> Iterator[Any]:
        """``tf, angle = relative_transfer(...)``, the form of the last release: it still
        unpacks (into the transfer function and :attr:`rotation_deg`), and warns."""
        warnings.warn(
            "relative_transfer returns one RelativeTransfer: use tf = relative_transfer(...) "
            "and tf.rotation_deg",
            SeislvlDeprecationWarning,
            stacklevel=2,
        )
        return iter((self, self.rotation_deg))

    @property
    def phase_deg(self) -> NDArray[np.float64]:
        """Phase of the diagonal of H1 [deg], (3, n_freq)."""
        return np.degrees(np.angle(np.einsum("iif->if", self.h1)))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: gain and phase of H1, gain of H2, PSD ratio and coherence."""
        return {
            "freq_hz": self.freq_hz.tolist(),
            "components": ["1", "2", "Z"],
            "h1_gain": np.abs(self.h1).tolist(),
            "h1_phase_deg": np.degrees(np.angle(self.h1)).tolist(),
            "h2_gain": np.abs(self.h2).tolist(),
            "psd_ratio": self.psd_ratio.tolist(),
            "coherence": self.coherence.tolist(),
            "n_segments": self.n_segments,
            "n_parts": len(self.parts),
            "rotation_deg": self.rotation_deg,
        }

    def format_text(self) -> str:
        """A summary: the grid, the segments and the peak of each diagonal gain."""
        f = self.freq_hz
        df = float(f[1] - f[0]) if f.size > 1 else math.nan
        lines = [
            f"reference -> test transfer function (Welch): {f.size} frequencies "
            f"{f[0]:g}-{f[-1]:g} Hz every {df:.3g} Hz, {self.n_segments} segments, "
            f"{len(self.parts)} parts"
        ]
        for i, name in enumerate(_COMPONENTS):
            g = np.abs(self.h1[i, i])
            k = int(np.argmax(g))
            lines.append(
                f"component {name}: |H1| peaks at {f[k]:.2f} Hz ({g[k]:.3g}), coherence there "
                f"{self.coherence[i, k]:.2f}"
            )
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None, *, picks: Any = None) -> Plot:
        """Draw the estimate with :mod:`seislvl.plotting`.

        Without ``ax``: gain, phase and coherence in three panels with the ``picks``
        (:func:`seislvl.plotting.plot_relative_transfer`), returning the Figure.  With
        ``ax``: the gains of the diagonal of H1 on it
        (:func:`seislvl.plotting.plot_transfer_gain`), returning the Axes.
        """
        from seislvl.frequency import TransferFunction
        from seislvl.plotting import plot_relative_transfer, plot_transfer_gain

        if ax is None:
            return plot_relative_transfer(self, picks)
        names = tuple(f"test {c}" for c in _COMPONENTS), tuple(f"ground {c}" for c in _COMPONENTS)
        tf = TransferFunction(self.freq_hz, self.h1, *names)
        pairs = [(names[0][i], names[1][i]) for i in range(3)]
        return plot_transfer_gain(tf, pairs, ax=ax, title="measured H1 (Welch)")


def transfer_from_spectra(spectra: CrossSpectra, gain: float = 1.0) -> RelativeTransfer:
    """H1, H2, PSD ratio and coherence from the 3 x 3 cross-spectral matrices.

    Parameters
    ----------
    spectra
        Of the test and the reference records.
    gain
        Factor undoing the amplitude scales of the records (``b / a`` for a test record
        scaled by ``a`` and a reference by ``b``).

    Raises
    ------
    DataError
        If the reference's (or the cross-) spectral matrix is singular.
    """
    f, s_rr, s_rt, s_tt = spectra.freq_hz, spectra.s_rr, spectra.s_rt, spectra.s_tt
    # SciPy's csd(x, y) is E[X* Y], so S_rt[j, i] = E[R_j* T_i] and S_tr = E[T* R] = S_rt^H.
    # H1: T = H R  ->  S_rt[j, i] = sum_k S_rr[j, k] H[i, k], i.e. S_rt = S_rr H^T, and
    # S_tr S_rr^-1 = conj(H): H1 is its conjugate.  H2 likewise: S_tt S_rt^-1 = conj(H).
    s_tr = spectra.s_tr
    try:
        inv_rr = np.linalg.inv(np.moveaxis(s_rr, -1, 0))
        inv_rt = np.linalg.inv(np.moveaxis(s_rt, -1, 0))
    except np.linalg.LinAlgError:
        raise DataError(
            "reference", "cross-spectral matrix singular", "three independent components"
        ) from None
    h1 = np.conj(np.einsum("ikf,kjf->ijf", s_tr, np.moveaxis(inv_rr, 0, -1)))
    h2 = np.conj(np.einsum("ikf,kjf->ijf", s_tt, np.moveaxis(inv_rt, 0, -1)))
    diag_tt = np.einsum("iif->if", s_tt).real
    diag_rr = np.einsum("iif->if", s_rr).real
    diag_rt = np.einsum("iif->if", s_rt)
    with np.errstate(divide="ignore", invalid="ignore"):
        coh = np.nan_to_num(np.abs(diag_rt) ** 2 / (diag_rr * diag_tt))
        ratio = np.sqrt(diag_tt / diag_rr) * gain
    return RelativeTransfer(f, h1 * gain, h2 * gain, ratio, coh, spectra.n_segments)


def relative_transfer(
    test: Any,
    reference: Any,
    *,
    segment_s: float = 20.0,
    align: bool = True,
    rotation_deg: float | None = None,
) -> RelativeTransfer:
    """Transfer function of the LVL from a reference on the ground to a test sensor on it.

    Parameters
    ----------
    test, reference
        ObsPy Streams (components 1/E, 2/N, Z), same rate, start and length.
    segment_s
        Welch segment length [s] (resolution 1/segment_s; 20 s gives 0.05 Hz).
    align
        First rotate the test horizontals by :func:`alignment_angle`.
    rotation_deg
        Rotate them by this angle [deg] instead (found on a longer record: a window of a
        tracked record takes the whole record's, as when it is read from disk).

    Returns
    -------
    RelativeTransfer
        With the rotation applied to the test sensor's horizontals (``rotation_deg``).

    Raises
    ------
    ConfigError
        For bad records (:func:`~seislvl.records.check_streams`), a record too short for
        :data:`~seislvl.records.spectra.MIN_SEGMENTS_TRANSFER` segments, or a singular
        reference.
    """
    t, r, fs = check_streams(test, reference)
    nperseg = welch_length(t.shape[1], fs, segment_s, MIN_SEGMENTS_TRANSFER, "a transfer function")
    a, b = unit_scale(t), unit_scale(r)  # exact powers of two, undone below
    t *= a  # check_streams returned fresh arrays: scale them in place
    r *= b
    if rotation_deg is not None:
        angle = float(rotation_deg)
    else:
        angle = alignment_angle(t, r, fs, nperseg=nperseg) if align else 0.0
    t = turn_horizontal(t, angle, in_place=True)
    g = b / a  # undo the scales: H = H' b / a
    whole_sp, parts_sp = spectra_with_parts(t, r, fs, nperseg)
    parts = tuple(transfer_from_spectra(sp, g) for sp in parts_sp)
    whole = transfer_from_spectra(whole_sp, g)
    return replace(whole, parts=parts, rotation_deg=float(angle))


def spectra_with_parts(
    t: NDArray, r: NDArray, fs: float, nperseg: int
) -> tuple[CrossSpectra, tuple[CrossSpectra, ...]]:
    """The :class:`~seislvl.records.spectra.CrossSpectra` of (3, n) test and reference
    samples, and those of up to :data:`~seislvl.records.spectra.SUB_WINDOWS` contiguous
    parts of them, each long enough for
    :data:`~seislvl.records.spectra.MIN_SEGMENTS_TRANSFER` segments (none when fewer than
    two fit): the estimate of :func:`relative_transfer` and the parts its scatter comes
    from."""
    n = t.shape[1]
    need = (MIN_SEGMENTS_TRANSFER + 1) * nperseg // 2
    k = min(SUB_WINDOWS, n // need)
    cuts = [(j * n // k, (j + 1) * n // k) for j in range(k)] if k >= 2 else []
    parts = tuple(cross_spectra(t[:, i:j], r[:, i:j], fs, nperseg) for i, j in cuts)
    return cross_spectra(t, r, fs, nperseg), parts


def alignment_angle(
    t: NDArray,
    r: NDArray,
    fs: float,
    *,
    nperseg: int,
    band_hz: tuple[float, float] = ALIGNMENT_BAND_HZ,
) -> float:
    """Angle [deg] by which the test horizontals are rotated relative to the reference,
    minimising the incoherent power of the test horizontals in ``band_hz`` (where the LVL
    moves with the ground).

    Parameters
    ----------
    t, r
        (3, n) test and reference samples (components 1, 2, Z).
    fs
        Their rate [Hz].
    nperseg
        Welch segment [samples].
    band_hz
        Band of the fit [Hz].
    """
    f, s_tt = welch_cross_spectra(t[:2], t[:2], fs, nperseg)
    _, s_tr = welch_cross_spectra(t[:2], r[:2], fs, nperseg)
    _, s_rr = welch_cross_spectra(r[:2], r[:2], fs, nperseg)
    return angle_from_spectra(f, s_tt, s_tr, s_rr, fs, band_hz)


def angle_from_spectra(
    f: NDArray,
    s_tt: NDArray,
    s_tr: NDArray,
    s_rr: NDArray,
    fs: float,
    band_hz: tuple[float, float] = ALIGNMENT_BAND_HZ,
) -> float:
    """:func:`alignment_angle` from the horizontal (2, 2, n_freq) spectral matrices.

    The incoherent power cannot tell ``theta`` from ``theta + 180`` (both horizontals flip
    sign): the angle kept is the one for which test and reference are in phase below the
    resonances.  Returns the angle in [-180, 180).

    Parameters
    ----------
    f : ndarray of float
        (n_freq,) frequencies [Hz].
    s_tt, s_tr, s_rr : ndarray of complex
        (2, 2, n_freq) test, test-reference and reference horizontal spectral matrices.
    fs : float
        Sampling rate of the records [Hz].
    band_hz : tuple of float
        Band the angle is found in [Hz] (:data:`ALIGNMENT_BAND_HZ`, below the resonances).

    Returns
    -------
    float
        The test sensor's rotation from the reference [deg], in [-180, 180).

    Raises
    ------
    ConfigError
        If no frequency lies in ``band_hz``.
    """
    band = (f >= band_hz[0]) & (f <= band_hz[1])
    if not band.any():
        raise ConfigError("band_hz", band_hz, f"within 0-{fs / 2:g} Hz")
    s_tt, s_tr, s_rr = s_tt[..., band], s_tr[..., band], s_rr[..., band]

    def incoherent(theta_deg: float) -> float:
        rot = rotation_about_vertical(theta_deg)[:2, :2]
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
    rot = rotation_about_vertical(theta)[:2, :2]
    co = np.einsum("ij,jif->f", rot, s_tr)  # trace of R S_tr: in phase when positive
    if float(np.sum(co.real)) < 0:
        theta += 180.0
    return float((theta + 180.0) % 360.0 - 180.0)
