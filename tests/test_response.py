"""The LVL in the instrument response: poles and zeros, StationXML export, FIR decimation,
response removal.  Tests with the real InSight files find them as the package does
(SEISLVL_DATA, then ../shared/data/insight); under CI=true a missing file fails them."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import scipy.signal

from seislvl.errors import ConfigError
from seislvl.model import eigenmodes, get_preset
from seislvl.response import (
    LVLPolesZeros,
    append_lvl_stage,
    apply_lvl_response,
    channel_lvl_response,
    decimate_like_seis,
    fir_stages,
    ground_to_counts,
    lvl_channel_export,
    lvl_poles_zeros,
    lvl_response_stage,
    minimal_poles_zeros,
    read_channel_response,
    remove_lvl_response,
    write_lvl_inventory,
)

obspy = pytest.importorskip("obspy")

F_BAND = np.geomspace(0.1, 45.0, 300)


@pytest.mark.parametrize("sensor", ["SP1", "SP2", "SP3", "VBB U", "VBB W"])
def test_poles_zeros_reproduce_the_hysteretic_model(fig13, sensor):
    """The viscous equivalent of Q at the horizontal mode stays within 1 % in gain and 1 deg in
    phase of the hysteretic model from 0.1 to 45 Hz (Fig. 13 preset)."""
    pz = lvl_poles_zeros(fig13, sensor=sensor)
    ratio = pz.evaluate(F_BAND) / channel_lvl_response(fig13, F_BAND, sensor=sensor)
    assert np.abs(np.abs(ratio) - 1).max() < 0.01
    assert np.abs(np.degrees(np.angle(ratio))).max() < 1.0
    assert np.all(pz.poles.real < 0)  # stable
    assert pz.reference_hz == pytest.approx(eigenmodes(fig13).horizontal_frequencies_hz[0])
    # conjugate symmetry (a real system)
    assert np.allclose(np.sort_complex(pz.poles), np.sort_complex(pz.poles.conj()))


def test_stage_is_unit_at_low_frequency(fig13):
    pz = minimal_poles_zeros(lvl_poles_zeros(fig13, sensor="VBB U"), band_hz=(0.01, 56.0))
    st = lvl_response_stage(pz)
    assert st.stage_gain == pytest.approx(1.0, abs=2e-3)
    assert st.normalization_factor > 0
    assert st.input_units == st.output_units == "M/S"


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
    assert check["ok"]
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
    import obspy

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
    import obspy

    cr = read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHU")
    path = tmp_path / "bhu_lvl.xml"
    write_lvl_inventory(lvl_channel_export(fig13, cr), path)
    tr = obspy.read(str(vbb_record_path)).select(channel="BHU")[0]
    tr.trim(tr.stats.starttime, tr.stats.starttime + 3600)
    pre = (0.05, 0.1, 3.0, 4.0)
    a = tr.copy().remove_response(cr.inventory, output="VEL", pre_filt=pre)
    b = tr.copy().remove_response(obspy.read_inventory(str(path)), output="VEL", pre_filt=pre)
    assert np.corrcoef(a.data, b.data)[0, 1] > 0.999


def test_negative_gain_is_carried_by_the_stage_gain(fig13):
    """A polarity-inverting LVL (k < 0): A0 stays positive and the stage gain is negative, so
    ObsPy (which evaluates |A0|) and freqs_zpk both give -1 x the magnitude model."""
    import obspy
    from obspy.core.inventory.response import InstrumentSensitivity, Response

    pz = minimal_poles_zeros(lvl_poles_zeros(fig13, sensor="SP1"), band_hz=(0.01, 56.0))
    neg = LVLPolesZeros(pz.zeros, pz.poles, -pz.gain, pz.reference_hz)
    st = lvl_response_stage(neg)
    assert st.normalization_factor > 0 and st.stage_gain < 0
    resp = Response(
        instrument_sensitivity=InstrumentSensitivity(1.0, 1.0, "M/S", "M/S"),
        response_stages=[st],
    )
    f = np.geomspace(0.1, 50.0, 100)
    got = resp.get_evalresp_response_for_frequencies(f, output="VEL")
    assert got == pytest.approx(-pz.evaluate(f), rel=1e-6)
    assert obspy is not None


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
    with pytest.raises(ConfigError, match=r"LVL stage read back.*180\.00 deg"):
        write_lvl_inventory(bad, out)
    assert not out.exists() and list(tmp_path.iterdir()) == []
    low_q = dataclasses.replace(fig13, q=5.0)  # on a horizontal SP, which sees the resonance
    with pytest.raises(ConfigError, match="nothing written"):
        write_lvl_inventory(lvl_channel_export(low_q, cr, sensor="SP2"), out)
    assert not out.exists()


def test_minimal_realisation_removes_spurious_zeros(fig13):
    """The state-space zeros include numerically infinite ones (beyond 1e7 rad/s, one in the
    right half-plane) and near-cancelling pairs; the minimal realisation drops them and still
    matches the model within 1 % / 1.5 deg up to 50 Hz."""
    full = lvl_poles_zeros(fig13, sensor="VBB U")
    assert np.abs(full.zeros).max() > 1e7
    pz = minimal_poles_zeros(full, band_hz=(0.01, 56.0))
    assert np.abs(pz.zeros).max() < 2e4 and np.all(pz.zeros.real < 0)
    assert len(pz.poles) < len(full.poles)
    f = np.geomspace(0.1, 50.0, 300)
    ratio = pz.evaluate(f) / channel_lvl_response(fig13, f, sensor="VBB U")
    assert np.abs(np.abs(ratio) - 1).max() < 0.01
    assert np.abs(np.degrees(np.angle(ratio))).max() < 1.5
    with pytest.raises(ConfigError, match="band_hz"):
        minimal_poles_zeros(full, band_hz=(10.0, 1.0))


def test_read_channel_errors(vbb_inventory_path):
    with pytest.raises(ConfigError, match="seed_id"):
        read_channel_response(vbb_inventory_path)  # three channels: must say which
    with pytest.raises(ConfigError, match="seed_id"):
        read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHZ")
    with pytest.raises(ConfigError, match="inventory file"):
        read_channel_response(Path(__file__))
    cr = read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHV")
    with pytest.raises(ConfigError, match="seed_id"):
        append_lvl_stage(cr.inventory, "XB.ELYSE.03.BHZ", None)


@pytest.fixture
def sp_response(sp_resp_path):
    return read_channel_response(sp_resp_path).response


def test_resp_fir_stage_is_241_taps_500_to_100(sp_response):
    stages = fir_stages(sp_response)
    assert [(t.size, f, r) for t, f, r in stages] == [(241, 5, 500.0)]


def test_resonance_above_nyquist_lost_or_aliased(sp_response):
    """Sect. 6: an LVL resonance above the 50 Hz Nyquist of 100 sps data is removed by the
    anti-alias FIR, or folds back to 100 - f when samples are only picked."""
    c = dataclasses.replace(get_preset("fig13").config, kh_g=1.5e6, c_g=2e5, q=60.0)
    f_res = eigenmodes(c).horizontal_frequencies_hz[0]
    assert 55.0 < f_res < 95.0
    fs, n = 500.0, 500 * 120
    rng = np.random.default_rng(3)
    ground = obspy.Stream([obspy.Trace(rng.normal(size=n), header={"sampling_rate": fs})])
    on_lvl = apply_lvl_response(ground, c, sensor="SP2")[0].data
    kept, fs2 = decimate_like_seis(on_lvl, fs, sp_response)
    picked, _ = decimate_like_seis(on_lvl, fs, sp_response, antialias=False)
    f, p_kept = scipy.signal.welch(kept, fs2, nperseg=1024)
    _, p_picked = scipy.signal.welch(picked, fs2, nperseg=1024)
    alias = np.argmin(np.abs(f - (100.0 - f_res)))
    band = (f > 5) & (f < 40)
    assert f[band][np.argmax(p_picked[band])] == pytest.approx(100.0 - f_res, abs=1.0)
    assert p_picked[alias] > 30 * np.median(p_picked[band])
    assert p_kept[alias] < 3 * np.median(p_kept[band])
    with pytest.raises(ConfigError, match="fs_hz"):
        decimate_like_seis(on_lvl, 200.0, sp_response)


def test_remove_lvl_response_round_trip(fig13):
    """Ground motion through the model, then corrected: the input comes back within 1 % RMS
    below the resonance (band-passed 1-30 Hz)."""
    fs, n = 200.0, 200 * 60
    rng = np.random.default_rng(7)
    ground = obspy.Stream([obspy.Trace(rng.normal(size=n), header={"sampling_rate": fs})])
    recorded = apply_lvl_response(ground, fig13, sensor="SP2")
    corrected = remove_lvl_response(recorded, fig13, sensor="SP2")
    sos = scipy.signal.butter(6, [1.0, 30.0], btype="band", fs=fs, output="sos")
    a = scipy.signal.sosfiltfilt(sos, ground[0].data)[2000:-2000]
    b = scipy.signal.sosfiltfilt(sos, corrected[0].data)[2000:-2000]
    raw = scipy.signal.sosfiltfilt(sos, recorded[0].data)[2000:-2000]
    assert np.sqrt(np.mean((a - b) ** 2)) < 0.01 * np.sqrt(np.mean(a**2))
    assert np.sqrt(np.mean((a - raw) ** 2)) > 0.05 * np.sqrt(np.mean(a**2))  # the LVL did act
    assert "apply_lvl_response(sensor='SP2')" in recorded[0].stats.processing[-1]
    note = corrected[0].stats.processing[-1]
    f1 = eigenmodes(fig13).horizontal_frequencies_hz[0]
    assert "remove_lvl_response(sensor='SP2', water_level=0.001)" in note and f"{f1:.2f}" in note
    assert len(corrected[0].stats.processing) == 2 and not ground[0].stats.get("processing")
    with pytest.raises(ConfigError):
        remove_lvl_response(recorded, fig13, sensor="SP2", water_level=1.5)


def test_fetch_inventory_asks_the_data_centre(monkeypatch):
    """The FDSN request carries the channel and asks for responses; failures become
    ConfigError (no network is used: the client is replaced)."""
    import obspy.clients.fdsn

    from seislvl.response import fetch_inventory

    calls = {}

    class FakeClient:
        def __init__(self, base_url, timeout):
            calls["init"] = (base_url, timeout)

        def get_stations(self, **kwargs):
            calls["query"] = kwargs
            return "inventory"

    monkeypatch.setattr(obspy.clients.fdsn, "Client", FakeClient)
    assert fetch_inventory(channel="BHU") == "inventory"
    assert calls["init"][0] == "IPGP"
    assert calls["query"] == {
        "network": "XB",
        "station": "ELYSE",
        "location": "03",
        "channel": "BHU",
        "level": "response",
    }

    class Unreachable(FakeClient):
        def get_stations(self, **kwargs):
            raise ConnectionError("no route to host")

    monkeypatch.setattr(obspy.clients.fdsn, "Client", Unreachable)
    with pytest.raises(ConfigError, match="FDSN request"):
        fetch_inventory()


def test_symmetric_fir_stages_are_expanded_like_obspy(vbb_inventory_path):
    """StationXML stores half of a symmetric (ODD) FIR; the expanded filter has ObsPy's
    frequency response for each decimation stage of the VBB channel."""
    cr = read_channel_response(vbb_inventory_path, "XB.ELYSE.03.BHU")
    stages = fir_stages(cr.response)
    assert [(t.size, q) for t, q, _ in stages] == [(241, 5), (241, 5), (121, 2)]
    f = np.linspace(0.1, 9.0, 40)
    for number, (taps, _, rate) in zip((4, 5, 6), stages, strict=True):
        ob = cr.response.get_evalresp_response_for_frequencies(
            f, output="DEF", start_stage=number, end_stage=number
        )
        _, h = scipy.signal.freqz(taps / taps.sum(), worN=f, fs=rate)
        assert np.abs(h) == pytest.approx(np.abs(ob), abs=1e-6)
