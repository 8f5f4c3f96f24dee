"""Long records analysed window by window from disk (bounded memory): with a reference
(:func:`analyse_record_files`, the transfer function) and without (:func:`analyse_psd_file`,
the test sensor's PSDs); :func:`longer_than` tells when a file needs it."""

from __future__ import annotations

from seislvl.defaults import PICK_BAND_HZ
from seislvl.model import LVLConfig
from seislvl.records.analysis import ResonanceAnalysis, config_band_check
from seislvl.records.files import record_span, relative_transfer_from_files
from seislvl.records.picking import pick_from_transfer
from seislvl.records.psd_files import psd_from_file

__all__ = ["analyse_psd_file", "analyse_record_files", "longer_than"]


def longer_than(path: str, window_s: float) -> bool:
    """True if the record file ``path`` lasts longer than ``window_s`` (read from its
    headers only)."""
    t0, t1, _ = record_span(str(path))
    return t1 - t0 > window_s


def analyse_record_files(
    config: LVLConfig,
    test_path: str,
    reference_path: str,
    *,
    band_hz: tuple[float, float] = PICK_BAND_HZ,
    segment_s: float = 20.0,
    window_s: float = 3600.0,
    force: bool = False,
    model: str = "the model",
) -> ResonanceAnalysis:
    """:func:`analyse_records` for a test and a reference file too long to hold: read window
    by window from disk, so memory stays at one window
    (:func:`seislvl.records.relative_transfer_from_files`); the whole record's
    picks come from the windows' averaged cross-spectra and each window is tracked.

    Parameters
    ----------
    config : LVLConfig
        The configuration whose predicted resonances the band is checked against.
    test_path, reference_path : str
        Files of the test and the reference sensor (MiniSEED or any ObsPy-readable format).
    band_hz, segment_s, window_s, force, model
        As for :func:`analyse_records`.

    Returns
    -------
    ResonanceAnalysis
        As :func:`analyse_records`, with ``read`` saying how the files were read.

    Raises
    ------
    ConfigError
        As :func:`analyse_records`.
    DataError
        If the test file cannot be read.
    """
    _, _, fs = record_span(str(test_path))
    check = config_band_check(config, band_hz, fs, model)
    if not check.can_pick and not force:  # the test sensor's PSDs show why
        return ResonanceAnalysis(check, None)
    band = check.band_hz
    w = relative_transfer_from_files(
        str(test_path), str(reference_path), window_s=window_s, segment_s=segment_s
    )
    picks = pick_from_transfer(w.transfer, band_hz=band)
    read = f"window by window from disk ({window_s:g} s windows)"
    track = w.track(band_hz=band)
    return ResonanceAnalysis(check, picks, w.transfer, track, w.angle_deg, read, window_s)


def analyse_psd_file(
    config: LVLConfig,
    test_path: str,
    *,
    band_hz: tuple[float, float] = PICK_BAND_HZ,
    segment_s: float = 20.0,
    window_s: float = 3600.0,
    force: bool = False,
    model: str = "the model",
    units: str = "counts",
) -> ResonanceAnalysis:
    """:func:`~seislvl.records.analyse_records` without a reference, for a test file too
    long to hold: read window by window from disk
    (:func:`seislvl.records.psd_files.psd_from_file`), so memory stays at one window; the
    whole record's PSDs and picks come from the windows' averaged spectra and each window
    is tracked.

    Parameters
    ----------
    config : LVLConfig
        The configuration whose predicted resonances the band is checked against.
    test_path : str
        File of the test sensor (MiniSEED or any ObsPy-readable format).
    band_hz, segment_s, window_s, force, model
        As for :func:`~seislvl.records.analyse_records`.
    units : str, default "counts"
        Units of the samples, kept with the PSDs.

    Returns
    -------
    ResonanceAnalysis
        As :func:`~seislvl.records.analyse_records`, with ``read`` saying how the file was
        read and ``psd`` the whole record's PSDs.

    Raises
    ------
    ConfigError
        As :func:`~seislvl.records.analyse_records`.
    DataError
        If the file cannot be read or no window can be used.
    """
    _, _, fs = record_span(str(test_path))
    check = config_band_check(config, band_hz, fs, model)
    band = check.band_hz if check.can_pick or force else None  # None: the PSDs alone
    w = psd_from_file(
        str(test_path), window_s=window_s, segment_s=segment_s, band_hz=band, units=units
    )
    if not check.can_pick and not force:  # the test sensor's PSDs show why
        return ResonanceAnalysis(check, None, psd=w.psd)
    read = f"window by window from disk ({window_s:g} s windows)"
    return ResonanceAnalysis(check, w.picks, None, w.track, None, read, window_s, psd=w.psd)
