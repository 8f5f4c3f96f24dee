"""A long record without a reference, read window by window from disk
(seislvl.records.psd_files, seislvl.records.analysis_files.analyse_psd_file)."""

import numpy as np
import pytest

from seislvl.model import get_preset
from seislvl.records import analyse_psd_file, analyse_records, analyse_sources, record_psd
from seislvl.records.psd_files import psd_from_file


@pytest.fixture(scope="module")
def fig14():
    return get_preset("fig14").config


@pytest.fixture(scope="module")
def on_disk(fig14, tmp_path_factory):
    from seislvl.records import synthetic_lab_record

    record = synthetic_lab_record(fig14, hours=0.25, rotate_deg=10.0, seed=1)
    path = tmp_path_factory.mktemp("psd") / "LVL.mseed"
    record.test.write(str(path), format="MSEED", encoding="FLOAT64")
    return record, path


def test_windows_from_disk_track_as_the_record_in_memory(fig14, on_disk):
    """Each window is picked as the in-memory tracking picks it, and the whole record's
    spectra take every segment of the record read at once (those across window boundaries
    too): the same track, the same picks and the same PSDs, to round-off."""
    record, path = on_disk
    w = analyse_psd_file(fig14, str(path), window_s=300.0)
    m = analyse_records(fig14, record.test, None, window_s=300.0)
    assert w.read == "window by window from disk (300 s windows)" and w.picks.method == "psd"
    np.testing.assert_array_equal(w.track.freq_hz, m.track.freq_hz)
    np.testing.assert_array_equal(w.track.direction_deg, m.track.direction_deg)
    assert w.track.flags == m.track.flags and w.track.method == "psd"
    np.testing.assert_allclose(w.picks.freq_hz, m.picks.freq_hz, rtol=1e-12)
    # the scatter term comes from groups of whole windows, in memory from quarters of the
    # record: the uncertainties differ by the choice of parts, not by the estimate
    assert w.picks.uncertainty_note.startswith("resolution and the scatter of")
    assert w.picks.uncertainty_hz == pytest.approx(m.picks.uncertainty_hz, rel=0.5)
    whole = record_psd(record.test)  # the record read at once
    np.testing.assert_allclose(w.psd.psd, whole.psd, rtol=1e-9)
    assert w.psd.channels == whole.channels and w.psd.fs_hz == whole.fs_hz


def test_the_psd_diagonal_is_welchs_psd(on_disk):
    """One window that is the whole record: the averaged spectra's diagonal is SciPy's Welch
    PSD of the same samples (the estimator of record_psd)."""
    record, path = on_disk
    t0, t1 = record.test[0].stats.starttime, record.test[0].stats.endtime
    w = psd_from_file(str(path), window_s=t1 - t0 + record.test[0].stats.delta, band_hz=None)
    assert w.picks is None and w.track is None
    np.testing.assert_allclose(w.psd.psd, record_psd(record.test).psd, rtol=1e-9)


def test_analyse_sources_streams_a_long_record_without_a_reference(fig14, on_disk):
    _, path = on_disk
    a = analyse_sources(fig14, path, window_s=300.0).analysis
    assert "window by window" in a.read and a.psd is not None and a.track is not None
    whole = analyse_sources(fig14, path, window_s=0).analysis
    assert whole.read is None


def test_a_band_the_record_cannot_hold_keeps_the_psds_and_picks_nothing(on_disk):
    """fig13's resonances at 20 sps (Nyquist 10 Hz) cannot be picked: the PSDs show why."""
    record, path = on_disk
    decimated = record.test.copy().decimate(10, no_filter=True)
    slow = path.with_name("slow.mseed")
    decimated.write(str(slow), format="MSEED", encoding="FLOAT64")
    a = analyse_psd_file(get_preset("fig13").config, str(slow), window_s=300.0)
    assert a.picks is None and a.psd is not None and not a.band_check.can_pick


def test_the_untracked_end_of_the_record_is_said(fig14, on_disk):
    """A 900 s record in 250 s windows: three windows, and the last 150 s not tracked, said
    in the text and the JSON on both paths (from disk and in memory)."""
    record, path = on_disk
    for a in (
        analyse_psd_file(fig14, str(path), window_s=250.0),
        analyse_records(fig14, record.test, None, window_s=250.0),
    ):
        assert len(a.track.start_times) == 3
        assert a.track.untracked_s == pytest.approx(150.0, abs=0.05)
        assert a.to_dict()["track"]["untracked_s"] == pytest.approx(150.0, abs=0.05)
        assert "the last 150 s of the record, shorter than a window, are not tracked" in str(a)
