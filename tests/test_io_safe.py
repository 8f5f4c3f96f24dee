"""Checked, atomic outputs (seislvl.io_safe)."""

import os

import pytest

from seislvl.errors import DataError
from seislvl.io_safe import atomic_write_text, check_output_path


@pytest.mark.parametrize("special", ["/dev/null", "/dev/full"])
def test_special_files_are_refused_and_kept(special):
    """Renaming a file onto a device would replace the device node: refused, and the
    device is still a device afterwards."""
    if not os.path.exists(special):
        pytest.fail(f"{special} missing on this machine")
    with pytest.raises(DataError, match="regular file"):
        check_output_path(special, "--csv")
    with pytest.raises(DataError, match="regular file"):
        atomic_write_text(special, "x", "--csv")
    assert not os.path.isfile(special)


def test_a_fifo_is_refused(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(DataError, match="regular file"):
        check_output_path(fifo)


def test_a_link_is_written_through(tmp_path):
    """Writing to a symbolic link replaces its target's contents and keeps the link."""
    target = tmp_path / "real.txt"
    target.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    atomic_write_text(link, "new")
    assert link.is_symlink() and target.read_text() == "new"
