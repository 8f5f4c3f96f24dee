"""How large a synthetic lab record may be (seislvl.records.lab_size): the bound on its samples
and the room on its disk, refused naming the field, the value and the allowed range."""

from collections import namedtuple

import pytest

from seislvl.errors import ConfigError
from seislvl.records import (
    LAB_RECORD_BYTES_PER_SAMPLE,
    LAB_RECORD_MAX_SAMPLES,
    check_lab_record_size,
    lab_size,
)

Usage = namedtuple("Usage", "total used free")


def test_a_record_that_fits_gives_its_size(tmp_path, monkeypatch):
    need = check_lab_record_size(tmp_path, hours=0.25, fs_hz=200.0)
    assert need == 0.25 * 3600 * 200 * LAB_RECORD_BYTES_PER_SAMPLE
    # the longest record, 48 h at 200 sps, is allowed on a disk with room for it
    monkeypatch.setattr(lab_size.shutil, "disk_usage", lambda path: Usage(2**50, 0, 2**50))
    longest = LAB_RECORD_MAX_SAMPLES / (3600 * 200.0)
    assert longest == 48.0
    assert check_lab_record_size(tmp_path, hours=longest, fs_hz=200.0) == pytest.approx(
        1.58 * 2**30, rel=0.01
    )
    with pytest.raises(ConfigError, match="hours"):
        check_lab_record_size(tmp_path, hours=48.001, fs_hz=200.0)


def test_too_many_samples_name_hours_its_value_and_the_longest(tmp_path):
    with pytest.raises(ConfigError) as err:
        check_lab_record_size(tmp_path, hours=1000.0, fs_hz=200.0)
    e = err.value
    assert e.field == "hours" and e.value == 1000.0
    assert e.allowed == (
        "<= 48 h at fs_hz 200 (3.5e+07 samples per channel, about 1.6 GiB of MiniSEED; "
        "1000 h would write about 32.9 GiB)"
    )
    with pytest.raises(ConfigError) as err:  # the bound is on samples: 10x the hours at 20 sps
        check_lab_record_size(tmp_path, hours=481.0, fs_hz=20.0, rate_name="--fs")
    assert err.value.allowed.startswith("<= 480 h at --fs 20 ")


def test_fewer_than_two_samples_are_refused(tmp_path):
    with pytest.raises(ConfigError) as err:
        check_lab_record_size(tmp_path, hours=1e-9, fs_hz=200.0)
    assert err.value.field == "hours" and err.value.value == 1e-9
    assert err.value.allowed == "at least two samples at fs_hz 200"


def test_a_disk_without_room_names_the_directory(tmp_path, monkeypatch):
    target = tmp_path / "new" / "deeper"  # not made yet: its nearest existing folder's disk
    seen = []

    def usage(path):
        seen.append(path)
        return Usage(total=2**40, used=2**40 - 2**20, free=2**20)

    monkeypatch.setattr(lab_size.shutil, "disk_usage", usage)
    with pytest.raises(ConfigError) as err:
        check_lab_record_size(target, hours=0.25, fs_hz=200.0)
    assert seen == [tmp_path]
    e = err.value
    assert e.field == "directory" and e.value == str(target)
    assert e.allowed == "a folder with room for 0.00821 GiB (0.000977 GiB free)"


def test_a_file_system_that_stores_nothing_is_refused():
    with pytest.raises(ConfigError) as err:
        check_lab_record_size("/proc/seislvl-rec", hours=0.01, fs_hz=200.0)
    assert err.value.field == "directory" and err.value.value == "/proc/seislvl-rec"
    assert "stores nothing" in err.value.allowed
