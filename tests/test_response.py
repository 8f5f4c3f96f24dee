"""The LVL in the instrument response: poles and zeros, StationXML export, FIR decimation,
response removal.  Tests with the real InSight files skip when ../shared is absent."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import scipy.signal

from seislvl.errors import ConfigError
from seislvl.modes import eigenmodes
from seislvl.presets import get_preset
from seislvl.response import (
    append_lvl_stage,
    apply_lvl_response,
    channel_lvl_response,
    decimate_like_seis,
    fir_stages,
    ground_to_counts,
    lvl_poles_zeros,
    lvl_response_stage,
    read_channel_response,
    remove_lvl_response,
)

obspy = pytest.importorskip("obspy")

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data" / "insight"
STATIONXML = SHARED / "XB.ELYSE.03.BH_inventory.xml"
RESP = SHARED / "RESP.XB.ELYSE.65.EHU"
needs_shared = pytest.mark.skipif(not STATIONXML.exists(), reason="shared InSight data absent")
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
    st = lvl_response_stage(lvl_poles_zeros(fig13, sensor="VBB U"))
    assert st.stage_gain == pytest.approx(1.0, abs=2e-3)
    assert st.input_units == st.output_units == "M/S"


@needs_shared
def test_stationxml_export_matches_product_within_2pct_2deg(fig13, tmp_path):
    """ObsPy's evaluation of the response with the LVL stage equals seislvl's LVL transfer
    function times the original response within 2 % and 2 degrees, 0.1-45 Hz (Fig. 13
    preset), also after a StationXML write/read round trip."""
    cr = read_channel_response(STATIONXML, "XB.ELYSE.03.BHU")
    stage = lvl_response_stage(lvl_poles_zeros(fig13, sensor="VBB U"))
    inv = append_lvl_stage(cr.inventory, cr.seed_id, stage)
    path = tmp_path / "with_lvl.xml"
    inv.write(str(path), format="STATIONXML")
    back = read_channel_response(path, "XB.ELYSE.03.BHU")
    assert len(back.response.response_stages) == len(cr.response.response_stages) + 1
    assert back.response.response_stages[0].name == "LVL"
    expected = ground_to_counts(fig13, cr.response, F_BAND, sensor="VBB U")
    got = back.response.get_evalresp_response_for_frequencies(F_BAND, output="VEL")
    ratio = got / expected
    assert np.abs(np.abs(ratio) - 1).max() < 0.02
    assert np.abs(np.degrees(np.angle(ratio))).max() < 2.0
    # the original inventory is untouched
    assert len(cr.inventory.select(channel="BHU")[0][0][0].response.response_stages) == 6


@needs_shared
def test_read_channel_errors():
    with pytest.raises(ConfigError, match="seed_id"):
        read_channel_response(STATIONXML)  # three channels: must say which
    with pytest.raises(ConfigError, match="seed_id"):
        read_channel_response(STATIONXML, "XB.ELYSE.03.BHZ")
    with pytest.raises(ConfigError, match="inventory file"):
        read_channel_response(Path(__file__))
    cr = read_channel_response(STATIONXML, "XB.ELYSE.03.BHV")
    with pytest.raises(ConfigError, match="seed_id"):
        append_lvl_stage(cr.inventory, "XB.ELYSE.03.BHZ", None)


@pytest.fixture
def sp_response():
    if not RESP.exists():
        pytest.skip("shared InSight data absent")
    return read_channel_response(RESP).response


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
    recorded = apply_lvl_response(ground, fig13, sensor="SP1")
    corrected = remove_lvl_response(recorded, fig13, sensor="SP1")
    sos = scipy.signal.butter(6, [1.0, 30.0], btype="band", fs=fs, output="sos")
    a = scipy.signal.sosfiltfilt(sos, ground[0].data)[2000:-2000]
    b = scipy.signal.sosfiltfilt(sos, corrected[0].data)[2000:-2000]
    raw = scipy.signal.sosfiltfilt(sos, recorded[0].data)[2000:-2000]
    assert np.sqrt(np.mean((a - b) ** 2)) < 0.01 * np.sqrt(np.mean(a**2))
    assert np.sqrt(np.mean((a - raw) ** 2)) > 0.05 * np.sqrt(np.mean(a**2))  # the LVL did act
    with pytest.raises(ConfigError):
        remove_lvl_response(recorded, fig13, sensor="SP1", water_level=1.5)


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


@needs_shared
def test_symmetric_fir_stages_are_expanded_like_obspy():
    """StationXML stores half of a symmetric (ODD) FIR; the expanded filter has ObsPy's
    frequency response for each decimation stage of the VBB channel."""
    cr = read_channel_response(STATIONXML, "XB.ELYSE.03.BHU")
    stages = fir_stages(cr.response)
    assert [(t.size, q) for t, q, _ in stages] == [(241, 5), (241, 5), (121, 2)]
    f = np.linspace(0.1, 9.0, 40)
    for number, (taps, _, rate) in zip((4, 5, 6), stages, strict=True):
        ob = cr.response.get_evalresp_response_for_frequencies(
            f, output="DEF", start_stage=number, end_stage=number
        )
        _, h = scipy.signal.freqz(taps / taps.sum(), worN=f, fs=rate)
        assert np.abs(h) == pytest.approx(np.abs(ob), abs=1e-6)
