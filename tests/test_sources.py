"""From record files to the resonances (seislvl.records.sources): how the records are read,
and what the result holds."""

import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

from seislvl.errors import DataError
from seislvl.model import get_preset
from seislvl.records import SourceAnalysis, analyse_sources, read_inventory, write_lab_record


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """A 6-minute synthetic lab record (test and reference MiniSEED)."""
    d = tmp_path_factory.mktemp("lab")
    return write_lab_record(get_preset("fig13").config, d, hours=0.1, seed=4)


def test_a_record_longer_than_the_window_is_read_from_disk_window_by_window(lab):
    test, ref = lab
    config = get_preset("fig13").config
    whole = analyse_sources(config, test, ref, window_s=0)
    windowed = analyse_sources(config, test, ref, window_s=120.0)
    assert whole.analysis.read is None and whole.analysis.track is None
    assert "window" in windowed.analysis.read and windowed.analysis.track is not None
    assert len(windowed.analysis.track.start_times) == 3
    # the same record read both ways gives the same pair within the picks' uncertainty
    for a, b, u in zip(
        whole.analysis.picks.freq_hz,
        windowed.analysis.picks.freq_hz,
        whole.analysis.picks.uncertainty_hz,
        strict=True,
    ):
        assert abs(a - b) <= 3 * u
    d = json.loads(json.dumps(whole.to_dict()))
    assert list(d)[:2] == ["steps", "units"] and d["units"] == "counts" and d["picks"]
    assert str(whole).startswith("band check:")
    plt.close(whole.plot().figure)


def test_without_a_reference_the_psds_the_picks_came_from_are_kept(lab):
    result = analyse_sources(get_preset("fig13").config, lab[0], window_s=0)
    assert isinstance(result, SourceAnalysis)
    assert result.analysis.picks.method == "psd" and result.analysis.psd is not None
    assert result.analysis.psd.segment_s == 20.0


def test_unreadable_inputs_name_their_field(lab, tmp_path):
    bad = tmp_path / "inv.xml"
    bad.write_text("not xml")
    with pytest.raises(DataError, match="inventory"):
        read_inventory(bad)
    with pytest.raises(DataError, match="inventory"):
        analyse_sources(get_preset("fig13").config, lab[0], inventory=bad)
    with pytest.raises(DataError, match="record"):
        analyse_sources(get_preset("fig13").config, tmp_path / "missing.mseed")


def test_dask_and_the_windows_from_disk_give_the_same_numbers(lab):
    """With Dask the record is read at once and its windows tracked on the workers; without,
    it is read window by window from disk.  Both take every Welch segment of the record and
    turn each window by the whole record's rotation: the same picks and the same track, with
    a reference and without."""
    from distributed import Client, LocalCluster

    test, ref = lab
    config = get_preset("fig13").config
    with LocalCluster(n_workers=1, processes=False) as cluster, Client(cluster) as client:
        for reference in (ref, None):
            disk = analyse_sources(config, test, reference, window_s=120.0).analysis
            dask = analyse_sources(config, test, reference, window_s=120.0, dask=client).analysis
            assert "window by window" in disk.read and dask.read is None
            np.testing.assert_allclose(disk.picks.freq_hz, dask.picks.freq_hz, rtol=1e-12)
            np.testing.assert_allclose(disk.track.freq_hz, dask.track.freq_hz, rtol=1e-12)
            assert disk.track.flags == dask.track.flags
