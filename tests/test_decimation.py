"""SEIS decimation (Sect. 6): the FIR stages of a response and decimation with them or by
picking samples only."""

import dataclasses

import numpy as np
import obspy
import pytest
import scipy.signal

from seislvl.errors import ConfigError
from seislvl.model import eigenmodes, get_preset
from seislvl.response import (
    apply_lvl_response,
    decimate_like_seis,
    fir_stages,
    read_channel_response,
)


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


def test_fir_decimation_is_the_filter_then_every_nth_sample(sp_response):
    """upfirdn evaluates the causal FIR at the kept samples only: the same numbers as the
    whole filtered series picked every fifth sample, for lengths that are and are not
    multiples of the factor, on several channels at once."""
    ((taps, factor, rate),) = fir_stages(sp_response)
    for n in (5000, 5003):
        x = np.random.default_rng(n).normal(size=(2, n))
        got, fs = decimate_like_seis(x, rate, sp_response)
        ref = scipy.signal.lfilter(taps / taps.sum(), [1.0], x, axis=-1)[..., ::factor]
        assert fs == rate / factor and got.shape == ref.shape == (2, -(-n // factor))
        assert np.abs(got - ref).max() < 1e-12 * np.abs(ref).max()
        picked, _ = decimate_like_seis(x, rate, sp_response, antialias=False)
        assert np.array_equal(picked, x[..., ::factor])
