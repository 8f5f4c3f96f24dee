"""From records to resonances and ground (seislvl.records.analysis): the band check, picks,
tracking, the window-by-window path, and the gate before the inversion."""

import pytest

from seislvl.errors import ConfigError, DataError
from seislvl.model import eigenmodes, get_preset
from seislvl.records import (
    analyse_record_files,
    analyse_records,
    invert_picks,
    synthetic_lab_record,
)
from seislvl.records.analysis_files import longer_than


@pytest.fixture(scope="module")
def fig14():
    return get_preset("fig14").config


@pytest.fixture(scope="module")
def record(fig14):
    return synthetic_lab_record(fig14, hours=0.25, rotate_deg=10.0, seed=1)


def test_picks_rotation_and_track_with_a_reference(fig14, record):
    a = analyse_records(fig14, record.test, record.reference, window_s=300.0, model="preset fig14")
    model = eigenmodes(fig14).horizontal_frequencies_hz
    assert a.band_check.can_pick and "preset fig14" in a.band_check.statement
    assert a.picks.method == "transfer" and a.picks.freq_hz == pytest.approx(model, abs=0.3)
    assert a.rotation_deg == pytest.approx(10.0, abs=1.0) and a.transfer is not None
    assert len(a.track.start_times) == 3 and a.read is None
    d = a.to_dict()
    assert set(d) == {"band_check", "picks", "rotation_deg", "track"}
    assert len(d["track"]["freq_hz"]) == 3 and d["track"] == a.track.to_dict()
    text = a.format_text().splitlines()
    assert text[0] == f"band check: {a.band_check.statement}" and str(a) == a.format_text()
    assert text[1].startswith("test sensor rotated") and text[2].startswith("resonance ")
    assert text[-1].startswith("3 windows of 300 s, 0 flagged (set to NaN): scatter ")


def test_psd_picks_without_a_reference_and_no_tracking(fig14, record):
    a = analyse_records(fig14, record.test, window_s=0)
    assert a.picks.method == "psd" and a.rotation_deg is None and a.track is None
    assert a.transfer is None and set(a.to_dict()) == {"band_check", "picks"}


def test_resonances_above_nyquist_are_not_picked_unless_forced(fig14):
    """At 50 sps the 26-30 Hz resonances of Fig. 14 lie above the 25 Hz Nyquist frequency."""
    rec = synthetic_lab_record(fig14, hours=0.05, fs_hz=50.0, seed=2)
    a = analyse_records(fig14, rec.test, rec.reference, band_hz=(5.0, 20.0), window_s=0)
    assert a.picks is None and not a.band_check.can_pick
    assert a.to_dict()["picks"] is None
    with pytest.raises(DataError, match="picks"):
        invert_picks(fig14, a)
    forced = analyse_records(
        fig14, rec.test, rec.reference, band_hz=(5.0, 20.0), window_s=0, force=True
    )
    assert forced.picks is not None
    refused = invert_picks(fig14, forced, draws=1000, progress=False)
    assert refused.refused and "cannot be in this record" in refused.to_dict()["refused"]
    assert str(refused).startswith("inversion refused: ")
    done = invert_picks(fig14, forced, draws=1000, force=True, progress=False).to_dict()
    assert "chi2_min" in done and any("Nyquist" in r for r in done["forced_despite"])


def test_dask_needs_tracking(fig14, record):
    with pytest.raises(ConfigError, match="dask"):
        analyse_records(fig14, record.test, window_s=0, dask="local")
    with pytest.raises(ConfigError, match="dask"):
        analyse_records(fig14, record.test, window_s=1e5, dask="local")


def test_flagged_picks_are_refused_unless_forced(fig14, record):
    """A band cutting a resonance flags its pick at the band edge."""
    a = analyse_records(fig14, record.test, record.reference, band_hz=(20.0, 29.0), window_s=0)
    assert a.picks.flagged
    refused = invert_picks(fig14, a, draws=1000, progress=False)
    assert "flagged picks" in refused.to_dict()["refused"] and refused.result is None
    inv = invert_picks(fig14, a, draws=1000, force=True, progress=False)
    forced = inv.to_dict()
    assert forced["n_draws"] == 1000 and forced["forced_despite"][0].startswith("flagged")
    assert inv.forced and inv.result.n_draws == 1000
    assert "inversion forced (--force) despite: flagged" in str(inv)
    drawn = inv.plot()  # Fig. 21 of the forced inversion
    assert drawn.ax.get_xscale() == "log" and refused.plot().ax.texts
    good = analyse_records(fig14, record.test, record.reference, window_s=0)
    out = invert_picks(fig14, good, draws=2000, seed=3, progress=False).to_dict()
    assert "forced_despite" not in out and out["seed"] == 3 and out["n_draws"] == 2000


def test_files_read_window_by_window_match_the_record_in_memory(fig14, record, tmp_path):
    test, ref = tmp_path / "LVL.mseed", tmp_path / "REF.mseed"
    record.test.write(str(test), format="MSEED", encoding="FLOAT64")
    record.reference.write(str(ref), format="MSEED", encoding="FLOAT64")
    assert longer_than(str(test), 300.0) and not longer_than(str(test), 900.0)
    w = analyse_record_files(fig14, str(test), str(ref), window_s=300.0)
    m = analyse_records(fig14, record.test, record.reference, window_s=300.0)
    assert w.read == "window by window from disk (300 s windows)"
    assert w.picks.freq_hz == pytest.approx(m.picks.freq_hz, abs=0.1)
    assert w.rotation_deg == pytest.approx(m.rotation_deg, abs=0.5)
    assert len(w.track.start_times) == 3 and "read" in w.to_dict()
