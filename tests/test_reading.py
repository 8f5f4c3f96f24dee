"""Records read from disk (:func:`seislvl.records.read_record`): a file or an SDS archive,
with a bad setting and unusable data told apart (ConfigError / DataError)."""

import obspy
import pytest

from seislvl.errors import ConfigError, DataError
from seislvl.model import get_preset
from seislvl.records import read_record, synthetic_lab_record


@pytest.fixture(scope="module")
def rec():
    return synthetic_lab_record(get_preset("fig13").config, hours=0.02, seed=5)


def test_a_file_reads_back_and_an_unreadable_one_is_data_error(rec, tmp_path):
    rec.test.write(str(tmp_path / "t.mseed"), format="MSEED", encoding="FLOAT64")
    st = read_record(tmp_path / "t.mseed")
    assert [tr.id for tr in st] == [tr.id for tr in rec.test]
    (tmp_path / "bad.mseed").write_text("not a record")
    with pytest.raises(DataError, match=r"record.*bad\.mseed.*a file ObsPy reads"):
        read_record(tmp_path / "bad.mseed")
    with pytest.raises(DataError, match="missing"):
        read_record(tmp_path / "missing.mseed")
    with pytest.raises(ConfigError, match="start/end"):
        read_record(tmp_path / "t.mseed", start="2018-01-01")


def test_an_sds_archive_needs_an_id_and_two_times(rec, tmp_path):
    for tr in rec.test:
        s = tr.stats
        d = tmp_path / f"{s.starttime.year}" / s.network / s.station / f"{s.channel}.D"
        d.mkdir(parents=True, exist_ok=True)
        tr.write(str(d / f"{tr.id}.D.{s.starttime.year}.{s.starttime.julday:03d}"), format="MSEED")
    t0 = rec.test[0].stats.starttime
    st = read_record("XX.LVL.00.HH?", sds_root=tmp_path, start=str(t0), end=str(t0 + 30))
    assert len(st) == 3 and isinstance(st, obspy.Stream)
    with pytest.raises(ConfigError, match="start/end"):
        read_record("XX.LVL.00.HH?", sds_root=tmp_path, start=str(t0))
    with pytest.raises(ConfigError, match="seed_id"):
        read_record("XX.LVL.HH?", sds_root=tmp_path, start=str(t0), end=str(t0 + 30))
    with pytest.raises(ConfigError, match="start/end"):
        read_record("XX.LVL.00.HH?", sds_root=tmp_path, start="yesterday", end="today")
    with pytest.raises(DataError, match="channels with data"):
        read_record("XX.NONE.00.HH?", sds_root=tmp_path, start=str(t0), end=str(t0 + 30))
