"""StationXML export of the LVL stage, verified against the model before it is written.
Tests with the real InSight files find them as the package does (SEISLVL_DATA, then
../shared/data/insight); under CI=true a missing file fails them."""

import dataclasses
import json

import matplotlib.pyplot as plt
import numpy as np
import obspy
import pytest
import scipy.signal

from seislvl.errors import SolverError
from seislvl.model import eigenmodes
from seislvl.response import (
    VERIFIED_BY,
    LVLPolesZeros,
    append_lvl_stage,
    channel_lvl_response,
    ground_to_counts,
    lvl_channel_export,
    lvl_response_stage,
    read_channel_response,
    verify_lvl_response,
    write_lvl_inventory,
)

CHANNELS = [
    ("vbb_inventory", "XB.ELYSE.03.BHU", None),
    ("vbb_inventory", "XB.ELYSE.03.BHV", None),
    ("vbb_inventory", "XB.ELYSE.03.BHW", None),
    ("sp_resp", None, "SP1"),  # EHU: SP1 is the vertical SP on InSight
    ("sp_resp", None, "SP2"),  # the same response through a horizontal SP's LVL path
]


@pytest.mark.parametrize(("role", "seed_id", "sensor"), CHANNELS)
def test_stationxml_export_matches_product_within_2pct_2deg(fig13, tmp_path, role, seed_id, sensor):
    """Every channel of the shared VBB inventory and the SP RESP file: the written file, read
    back, evaluates (ObsPy, and SciPy's freqs_zpk with k = A0 * stage gain) to seislvl's LVL
    transfer function times the original response within 2 % and 2 degrees over the stage's
    band; A0 > 0, no pole or zero far outside the band, the inventory's orientation used."""
    from conftest import insight_path

    cr = read_channel_response(insight_path(role), seed_id)
    ex = lvl_channel_export(fig13, cr, sensor=sensor)
    path = tmp_path / "with_lvl.xml"
    check = write_lvl_inventory(ex, path)
    assert check.ok and check.to_dict()["ok"]
    back = read_channel_response(path, cr.seed_id)
    stages = back.response.response_stages
    assert len(stages) == len(cr.response.response_stages) + 1
    st = stages[0]
    assert st.name == "LVL"
    assert st.normalization_factor > 0
    assert st.stage_gain == pytest.approx(1.0, abs=2e-3)
    assert st.normalization_frequency <= 0.1 * eigenmodes(fig13).horizontal_frequencies_hz[0]
    w_top = 2 * np.pi * ex.band_hz[1]
    assert np.abs(np.array(st.zeros + st.poles)).max() < 100 * w_top
    assert len(st.poles) <= 15 and len(st.zeros) < len(st.poles)
    f = np.geomspace(ex.band_hz[0], ex.band_hz[1], 300)
    expected = ground_to_counts(fig13, cr.response, f, sensor=ex.sensor, layout=ex.layout)
    got = back.response.get_evalresp_response_for_frequencies(f, output="VEL")
    ratio = got / expected
    assert np.abs(np.abs(ratio) - 1).max() < 0.02
    assert np.abs(np.degrees(np.angle(ratio))).max() < 2.0
    k = st.normalization_factor * st.stage_gain
    _, h = scipy.signal.freqs_zpk(st.zeros, st.poles, k, 2 * np.pi * f)
    ratio = h / channel_lvl_response(fig13, f, sensor=ex.sensor, layout=ex.layout)
    assert np.abs(np.abs(ratio) - 1).max() < 0.02
    assert np.abs(np.degrees(np.angle(ratio))).max() < 2.0
    if seed_id is not None:  # StationXML has azimuth and dip: the sensor axis follows them
        ch = cr.channel
        assert f"azimuth {ch.azimuth:g}" in ex.orientation
        from seislvl.frequency import axis_from_azimuth_dip

        assert ex.layout.sensor(ex.sensor).axis == pytest.approx(
            axis_from_azimuth_dip(ch.azimuth, ch.dip), abs=1e-12
        )
    else:
        assert "no azimuth/dip" in ex.orientation
    # the original inventory is untouched
    assert len(cr.response.response_stages) == len(stages) - 1


def test_library_and_orientation_paths_agree(fig13, vbb_inventory_path):
    """The README path (layout_from_inventory, then the export) and the command line's path
    (the channel's own azimuth and dip) give the same stage."""
    from seislvl.frequency import layout_from_inventory

    cr = read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHU")
    a = lvl_channel_export(fig13, cr)
    lay = layout_from_inventory(obspy.read_inventory(str(vbb_inventory_path)))
    b = lvl_channel_export(fig13, cr, layout=lay, use_orientation=False)
    assert a.stage.normalization_factor == pytest.approx(b.stage.normalization_factor, rel=1e-9)
    assert np.sort_complex(a.poles_zeros.zeros) == pytest.approx(
        np.sort_complex(b.poles_zeros.zeros), rel=1e-9
    )


def test_remove_response_with_the_export_keeps_the_polarity(
    fig13, tmp_path, vbb_inventory_path, vbb_record_path
):
    """ObsPy's remove_response on the S0173a BHU record with the exported file correlates
    +1 with the original inventory's result (the LVL is 1 in the record's 0.1-4 Hz band)."""
    cr = read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHU")
    path = tmp_path / "bhu_lvl.xml"
    write_lvl_inventory(lvl_channel_export(fig13, cr), path)
    tr = obspy.read(str(vbb_record_path)).select(channel="BHU")[0]
    tr.trim(tr.stats.starttime, tr.stats.starttime + 3600)
    pre = (0.05, 0.1, 3.0, 4.0)
    a = tr.copy().remove_response(cr.inventory, output="VEL", pre_filt=pre)
    b = tr.copy().remove_response(obspy.read_inventory(str(path)), output="VEL", pre_filt=pre)
    assert np.corrcoef(a.data, b.data)[0, 1] > 0.999


def test_write_refuses_a_stage_that_does_not_read_back_right(fig13, tmp_path, sp_resp_path):
    """A stage differing from the model (here the polarity flipped) is refused with the
    numbers and nothing is written; a low Q, where the viscous equivalent of the hysteretic
    loss is poor near the resonances, is refused too."""
    cr = read_channel_response(sp_resp_path)
    ex = lvl_channel_export(fig13, cr, sensor="SP1")
    pz = ex.poles_zeros
    flipped = lvl_response_stage(LVLPolesZeros(pz.zeros, pz.poles, -pz.gain, pz.reference_hz))
    bad = dataclasses.replace(ex, inventory=append_lvl_stage(cr.inventory, cr.seed_id, flipped))
    out = tmp_path / "bad.xml"
    with pytest.raises(SolverError, match=r"LVL stage read back.*180\.00 deg"):
        write_lvl_inventory(bad, out)
    assert not out.exists() and list(tmp_path.iterdir()) == []
    low_q = dataclasses.replace(fig13, q=5.0)  # on a horizontal SP, which sees the resonance
    with pytest.raises(SolverError, match="nothing written"):
        write_lvl_inventory(lvl_channel_export(low_q, cr, sensor="SP2"), out)
    assert not out.exists()


def test_export_json_text_and_plot(fig13, sp_resp_path):
    cr = read_channel_response(sp_resp_path)
    ex = lvl_channel_export(fig13, cr, sensor="SP2")
    d = json.loads(json.dumps(ex.to_dict()))
    assert d["n_poles"] == len(ex.stage.poles) and d["sensor"] == "SP2"
    text = str(ex)
    assert text == ex.format_text() and text.startswith(f"{cr.seed_id} with an LVL stage (SP2")
    assert text.splitlines()[1] == f"orientation: {ex.orientation}"
    ax = ex.plot(n_freq=200).ax
    stage, model = (line.get_ydata() for line in ax.get_lines())
    assert np.abs(stage / model - 1).max() < 0.02  # the stage on the model, as verified
    plt.close(ax.figure)
    check = verify_lvl_response(ex, ex.inventory.select(station="ELYSE")[0][0][0].response)
    assert check.ok and all(k in check.to_dict() for k in VERIFIED_BY)


def test_the_verification_is_a_result_with_its_ratios(fig13, sp_resp_path, tmp_path):
    """write_lvl_inventory returns a ResponseCheck: the ratio of each evaluation to the
    model, the worst errors, strict JSON, one line of text and a plot; indexing it as the
    dict it used to be still works and warns."""
    import json

    import matplotlib.pyplot as plt

    from seislvl.canvas import Plot
    from seislvl.errors import SeislvlDeprecationWarning
    from seislvl.response import ResponseCheck

    cr = read_channel_response(sp_resp_path)
    check = write_lvl_inventory(lvl_channel_export(fig13, cr, sensor="SP1"), tmp_path / "sp.xml")
    assert isinstance(check, ResponseCheck) and check.ok
    d = json.loads(json.dumps(check.to_dict(), allow_nan=False))
    for name in VERIFIED_BY:
        e = check.errors(name)
        assert d[name] == e and e["max_gain_error"] <= check.gain_tol
        g = np.abs(np.abs(check.ratios[name]) - 1)
        assert e["max_gain_error"] == g.max() and e["at_hz"] == check.freq_hz[np.argmax(g)]
    assert check.worst() in [check.errors(n) for n in VERIFIED_BY]
    assert "verified" in str(check) and len(str(check).splitlines()) == 1
    drawn = check.plot()
    assert isinstance(drawn, Plot) and len(drawn.lines) == len(VERIFIED_BY) + 2
    plt.close(drawn.figure)
    with pytest.warns(SeislvlDeprecationWarning, match="ResponseCheck"):
        assert check["ok"] is True


def test_only_the_chosen_epoch_of_a_channel_gets_the_stage(tmp_path):
    """The SP RESP file holds 9 epochs of EHU, each with its own response: the stage goes
    into one (the first, or the one in force at ``time``), the others are written unchanged
    (their sensitivities too: an 8.8 % shift of two of them when every epoch got the stage),
    and the output says so."""
    import obspy
    from conftest import insight_path

    from seislvl import preset_config
    from seislvl.errors import ConfigError

    path = insight_path("sp_resp")
    original = [c for n in obspy.read_inventory(str(path)) for s in n for c in s]
    for time, expected in ((None, original[0]), ("2019-05-23T00:00:00", original[-1])):
        cr = read_channel_response(path, None, time=time)
        export = lvl_channel_export(preset_config("fig13"), cr, sensor="SP1")
        out = tmp_path / "ehu.xml"
        assert write_lvl_inventory(export, out).ok
        written = [c for n in obspy.read_inventory(str(out)) for s in n for c in s]
        assert len(written) == len(original) == 9
        for before, after in zip(original, written, strict=True):
            chosen = before.start_date == expected.start_date
            assert (after.response.response_stages[0].name == "LVL") is chosen
            if not chosen:
                assert after.response.instrument_sensitivity.value == pytest.approx(
                    before.response.instrument_sensitivity.value, rel=1e-12
                )
        assert "(1 of its 9 epochs)" in str(export) and "written unchanged" in str(export)
    with pytest.raises(ConfigError, match="time"):
        read_channel_response(path, None, time="2010-01-01")
