"""Raw U/V/W records rotated to Z/N/E with the inventory, optionally without the response."""

import json

import matplotlib.pyplot as plt
import numpy as np
import obspy
import pytest

from seislvl.errors import ConfigError, DataError
from seislvl.model import get_preset
from seislvl.records import PreparedRecord, check_streams, prepare_record, synthetic_lab_record


def test_prepare_real_uvw_record(vbb_inventory_path, vbb_record_path):
    """The raw S0173a U/V/W counts: divided by each channel's sensitivity and rotated to
    Z/N/E with the inventory (ObsPy), or with the whole response removed."""
    from seislvl.records import prepare_record

    inv = obspy.read_inventory(str(vbb_inventory_path))
    st = obspy.read(str(vbb_record_path))
    st.trim(st[0].stats.starttime, st[0].stats.starttime + 1200)
    with pytest.raises(ConfigError, match="--inventory"):
        prepare_record(st)
    with pytest.raises(DataError, match="U/V/W"):
        check_streams(st)  # raw U/V/W cannot be picked as they are
    pr = prepare_record(st, inv)
    assert sorted(tr.stats.channel for tr in pr.stream) == ["BHE", "BHN", "BHZ"]
    assert pr.units == "m/s" and "4.9 %" in pr.steps[0] and "rotated" in pr.steps[1]
    data, _, fs = check_streams(pr.stream)
    assert fs == 10.0 and np.std(data[2]) < 1e-6  # m/s, not counts
    # the same as rotating by hand with ObsPy
    manual = st.copy().remove_sensitivity(inv)
    manual.rotate("->ZNE", inventory=inv, components=("UVW",))
    assert pr.stream.select(channel="BHN")[0].data == pytest.approx(
        manual.select(channel="BHN")[0].data
    )
    full = prepare_record(st, inv, remove_response=True)
    assert "remove_response" in full.steps[0] and full.units == "m/s"


def test_prepared_record_json_text_and_plot():
    """A 1/2/Z record without an inventory is used as it is (no copy, no step); the steps
    print as the command line's ``done:`` lines."""
    rec = synthetic_lab_record(get_preset("fig13").config, hours=0.02, seed=0)
    pr = prepare_record(rec.test)
    assert pr.stream is rec.test and pr.steps == () and str(pr) == ""
    assert json.loads(json.dumps(pr.to_dict())) == {"steps": [], "units": "counts"}
    done = PreparedRecord(rec.test, "m/s", ("one", "two"))
    assert str(done) == "done: one\ndone: two" and done.to_dict()["units"] == "m/s"
    ax = done.plot().ax  # the record against time, in its units
    assert len(ax.get_lines()) == 3 and ax.get_ylabel() == "m/s"
    plt.close(ax.figure)
    psd = done.psd(segment_s=5.0)
    assert psd.units == "m/s" and psd.segment_s == 5.0
    ax = psd.plot().ax
    assert len(ax.get_lines()) == 3 and "m/s" in ax.get_ylabel()
    plt.close(ax.figure)
    with pytest.raises(ConfigError, match="--remove-response"):
        prepare_record(rec.test, remove_response=True)
    assert np.isfinite(check_streams(pr.stream)[0]).all()
