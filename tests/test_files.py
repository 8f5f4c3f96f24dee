"""Long records read window by window from disk (bounded memory)."""

import json

import matplotlib.pyplot as plt
import numpy as np
import obspy
import pytest

from seislvl.errors import ConfigError, DataError
from seislvl.model import get_preset
from seislvl.records import (
    WindowedTransfer,
    pick_from_transfer,
    record_span,
    relative_transfer,
    relative_transfer_from_files,
    write_lab_record,
)


def test_long_records_read_window_by_window(tmp_path):
    """relative_transfer_from_files reads a record window by window from disk (bounded
    memory): its whole-record picks equal the in-memory estimate's within their
    uncertainty, the rotation is found as well, and a gap in one window flags only that
    window (the rest is picked) instead of aborting."""
    from seislvl.records import relative_transfer_from_files, write_lab_record

    c = get_preset("fig13").config
    test, ref = write_lab_record(c, tmp_path, hours=0.5, rotate_deg=12, seed=5)
    w = relative_transfer_from_files(str(test), str(ref), window_s=300)
    mem = relative_transfer(obspy.read(str(test)), obspy.read(str(ref)))
    angle = mem.rotation_deg
    a, b = pick_from_transfer(w.transfer), pick_from_transfer(mem)
    assert w.angle_deg == pytest.approx(angle, abs=0.01) == pytest.approx(12.0, abs=0.05)
    assert np.all(np.abs(a.freq_hz - b.freq_hz) < a.uncertainty_hz)
    assert "sub-windows" in a.uncertainty_note and len(w.windows) == 6
    st = obspy.read(str(test))
    t0 = st[0].stats.starttime
    gappy = st.slice(t0, t0 + 400) + st.slice(t0 + 410, t0 + 1800)
    gappy.write(str(tmp_path / "gap.mseed"), format="MSEED", encoding="FLOAT64")
    g = relative_transfer_from_files(str(tmp_path / "gap.mseed"), str(ref), window_s=300)
    track = g.track()
    assert "gap" in track.flags[1] and np.all(np.isnan(track.freq_hz[1]))
    assert np.all(np.isfinite(track.freq_hz[[0, 2, 3, 4, 5]]))


def test_windowed_transfer_json_text_plot_and_errors(tmp_path):
    test, ref = write_lab_record(get_preset("fig13").config, tmp_path, hours=0.1, seed=6)
    w = relative_transfer_from_files(str(test), str(ref), window_s=120)
    assert isinstance(w, WindowedTransfer) and len(w.windows) == 3
    d = json.loads(json.dumps(w.to_dict()))
    assert d["windows_used"] == 3 and d["flags"] == ["", "", ""]
    # every segment of the record read at once: (360 s - 20 s) / 10 s + 1 = 35, the 3 x 11
    # inside the windows and the 2 across their boundaries
    assert d["n_segments"] == w.transfer.n_segments == 35
    assert str(w).startswith("3 windows read from disk, 3 used\ntest sensor rotated")
    ax = w.plot().ax
    assert len(ax.get_lines()) == 2
    plt.close(ax.figure)
    t0, t1, fs = record_span(str(test))
    assert (t1 - t0, fs) == (360.0, 200.0)
    for bad in (0.0, float("nan")):
        with pytest.raises(ConfigError, match="window_s"):
            relative_transfer_from_files(str(test), str(ref), window_s=bad)
    with pytest.raises(ConfigError, match="window_s"):
        relative_transfer_from_files(str(test), str(ref), window_s=400)
    with pytest.raises(DataError, match="record"):
        record_span(str(tmp_path / "missing.mseed"))
