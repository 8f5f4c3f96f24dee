"""One channel of the instrument response read from StationXML or RESP, and the LVL's
transfer function along its sensor."""

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

from seislvl.errors import ConfigError, DataError
from seislvl.response import (
    append_lvl_stage,
    channel_lvl_response,
    read_channel_response,
    sensor_for_channel,
)


def test_read_channel_errors(vbb_inventory_path):
    with pytest.raises(ConfigError, match="seed_id"):
        read_channel_response(vbb_inventory_path)  # three channels: must say which
    with pytest.raises(ConfigError, match="seed_id"):
        read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHZ")
    with pytest.raises(DataError, match="inventory file"):
        read_channel_response(Path(__file__))
    cr = read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHV")
    with pytest.raises(ConfigError, match="seed_id"):
        append_lvl_stage(cr.inventory, "XB.ELYSE.03.BHZ", None)


def test_channel_json_text_and_plot(vbb_inventory_path, sp_resp_path):
    cr = read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHU")
    d = json.loads(json.dumps(cr.to_dict()))
    assert d["seed_id"] == "XB.ELYSE.03.BHU" and d["azimuth_deg"] == cr.channel.azimuth
    assert d["n_stages"] == len(cr.response.response_stages) and d["sensitivity"] > 0
    assert str(cr).startswith("XB.ELYSE.03.BHU: azimuth") and "sensitivity" in str(cr)
    ax = cr.plot().ax
    assert len(ax.get_lines()) == 1 and ax.get_lines()[0].get_xdata()[-1] == pytest.approx(5.0)
    plt.close(ax.figure)
    resp = read_channel_response(sp_resp_path)
    assert "no azimuth/dip" in str(resp)


def test_sensor_of_a_channel_code():
    assert sensor_for_channel("BHU") == "VBB U" and sensor_for_channel("LHW") == "VBB W"
    assert sensor_for_channel("EHU") is None and sensor_for_channel("BHZ") is None


def test_channel_response_leaves_out_the_gravity_term(fig13):
    """The stage's convention leaves out the VBB gravity-tilt term: the gain is 1 in the
    flat band, and for rigid ground motion the term changes it by less than 1e-4."""
    f = np.geomspace(0.01, 60.0, 50)
    plain = channel_lvl_response(fig13, f, sensor="VBB U")
    tilt = channel_lvl_response(fig13, f, sensor="VBB U", gravity=True)
    assert plain[:10] == pytest.approx(np.ones(10), abs=1e-3)
    assert 0 < np.abs(tilt / plain - 1).max() < 1e-4
