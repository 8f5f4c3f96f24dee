"""Resonances from records (Sect. 3.3-3.4): synthetic lab hours end to end, bad data."""

import dataclasses

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.ground import monte_carlo
from seislvl.model import eigenmodes, get_preset
from seislvl.records import (
    check_streams,
    pick_from_psd,
    pick_from_transfer,
    relative_transfer,
    synthetic_lab_record,
    track_resonances,
)

obspy = pytest.importorskip("obspy")


@pytest.fixture(scope="module")
def hour13():
    return synthetic_lab_record(get_preset("fig13").config, hours=1, rotate_deg=12.0, seed=1)


@pytest.fixture(scope="module")
def hour14():
    return synthetic_lab_record(get_preset("fig14").config, hours=1, rotate_deg=-25.0, seed=2)


@pytest.mark.parametrize("which", ["hour13", "hour14"])
def test_end_to_end_recovers_model_frequencies_rotation_and_psd_picks(which, request):
    """One synthetic hour (200 sps): the two resonances within 0.3 Hz of the model's, the
    test sensor's rotation within 1 degree, and the PSD-only picks (no reference) within
    0.3 Hz of the transfer-function picks (the paper's Fig. 8 agreement)."""
    rec = request.getfixturevalue(which)
    tf, angle = relative_transfer(rec.test, rec.reference)
    picks = pick_from_transfer(tf)
    model = eigenmodes(rec.config).horizontal_frequencies_hz
    assert picks.freq_hz == pytest.approx(model, abs=0.3)
    assert angle == pytest.approx(rec.rotation_deg, abs=1.0)
    psd = pick_from_psd(rec.test)
    assert psd.freq_hz == pytest.approx(picks.freq_hz, abs=0.3)
    assert np.all(tf.coherence[:2, (tf.freq_hz > 1) & (tf.freq_hz < 20)] > 0.95)


def test_directions_of_a_split_pair(hour14):
    """Fig. 14's tilted configuration: modes not along X and Y; the picked azimuths match the
    model's within a few degrees (in the reference frame, after alignment)."""
    tf, _ = relative_transfer(hour14.test, hour14.reference)
    picks = pick_from_transfer(tf)
    m = eigenmodes(hour14.config)
    model_dir = m.direction_deg[list(m.horizontal_pair())]
    d = np.abs(picks.direction_deg - model_dir) % 180
    assert np.all(np.minimum(d, 180 - d) < 5.0)


def test_h1_h2_and_psd_ratio_agree_where_coherent(hour13):
    tf, _ = relative_transfer(hour13.test, hour13.reference)
    band = (tf.freq_hz > 2) & (tf.freq_hz < 30)
    h1 = np.abs(tf.h1[0, 0, band])
    assert np.abs(tf.h2[0, 0, band]) == pytest.approx(h1, rel=0.05)
    assert tf.psd_ratio[0, band] == pytest.approx(h1, rel=0.05)


def test_found_frequencies_feed_the_inversion(hour13):
    """The picks of the Fig. 13 hour, inverted, give a trade-off curve on which the preset's
    own ground parameters lie (within the 95 % region)."""
    tf, _ = relative_transfer(hour13.test, hour13.reference)
    picks = pick_from_transfer(tf)
    c = hour13.config
    r = monte_carlo(c, picks.freq_hz, draws=60_000, seed=0, progress=False)
    assert abs(r.trade_off.residual(c.kh_g[0], c.c_g[0])) < 0.02


def test_tracking_hour_windows_scatter(hour14):
    track = track_resonances(hour14.test, hour14.reference, window_s=600)
    assert track.freq_hz.shape == (6, 2) and all(f == "" for f in track.flags)
    assert np.all(track.scatter_hz < 0.3)
    psd = track_resonances(hour14.test, window_s=1200, progress=False)
    assert psd.method == "psd" and np.all(np.isfinite(psd.freq_hz))


def test_tracking_flags_bad_windows(hour14):
    test = hour14.test.copy()
    test[0].data[: (600 * 200)] = 0.0  # first window dead on component 1
    track = track_resonances(test, hour14.reference, window_s=600)
    assert "dead" in track.flags[0] and np.all(np.isnan(track.freq_hz[0]))
    assert np.all(np.isfinite(track.freq_hz[1:]))


def _copy(st):
    return st.copy()


def test_bad_data_raise_clear_errors(hour13):
    ref = hour13.reference
    st = _copy(hour13.test)
    st[0].data[100] = np.nan
    with pytest.raises(ConfigError, match="NaN"):
        check_streams(st)
    st = _copy(hour13.test)
    st[1].data[:] = 5.0
    with pytest.raises(ConfigError, match="dead"):
        check_streams(st)
    st = _copy(hour13.test)
    top = np.abs(st[2].data).max() * 0.3
    st[2].data = np.clip(st[2].data, -top, top)
    with pytest.raises(ConfigError, match="clipped"):
        check_streams(st)
    st = _copy(hour13.test)
    st[0].stats.sampling_rate = 100.0
    with pytest.raises(ConfigError, match="sampling rates"):
        check_streams(st)
    st = _copy(hour13.test)
    st.remove(st[2])
    with pytest.raises(ConfigError, match="components"):
        check_streams(st)
    low = _copy(ref)
    for tr in low:
        tr.stats.sampling_rate = 100.0
    with pytest.raises(ConfigError, match="sampling rates"):
        check_streams(hour13.test, low)
    gappy = _copy(hour13.test)
    a = gappy[0].slice(gappy[0].stats.starttime, gappy[0].stats.starttime + 100)
    b = gappy[0].slice(gappy[0].stats.starttime + 200, gappy[0].stats.endtime)
    gappy.remove(gappy[0])
    gappy += obspy.Stream([a, b])
    with pytest.raises(ConfigError, match="gap"):
        check_streams(gappy)


def test_mars_like_100_sps_and_miniseed_round_trip(tmp_path):
    c = dataclasses.replace(get_preset("fig15").config)
    rec = synthetic_lab_record(c, hours=0.5, fs_hz=100.0, seed=4)
    test_path, ref_path = rec.write(tmp_path)
    test, ref = obspy.read(str(test_path)), obspy.read(str(ref_path))
    assert test[0].stats.channel == "HH1" and test[0].stats.sampling_rate == 100.0
    tf, _ = relative_transfer(test, ref)
    picks = pick_from_transfer(tf, band_hz=(20.0, 49.0))
    assert picks.freq_hz == pytest.approx(eigenmodes(c).horizontal_frequencies_hz, abs=0.3)
    with pytest.raises(ConfigError):
        synthetic_lab_record(c, hours=-1)


def test_tracking_on_dask_gives_the_same_picks(hour14):
    pytest.importorskip("distributed")
    local = track_resonances(hour14.test, hour14.reference, window_s=1200, progress=False)
    remote = track_resonances(
        hour14.test, hour14.reference, window_s=1200, progress=False, dask="local:2"
    )
    assert np.array_equal(local.freq_hz, remote.freq_hz)


def test_tracking_rejects_a_reversed_band(hour14):
    with pytest.raises(ConfigError, match="band_hz"):
        track_resonances(hour14.test, window_s=600, band_hz=(60.0, 20.0))


def test_picks_carry_their_quality(hour13):
    """Good picks: prominent, narrow, away from the edges, coherent; a band cut just above
    the first resonance flags the second pick at the band edge."""
    tf, _ = relative_transfer(hour13.test, hour13.reference)
    p = pick_from_transfer(tf)
    assert not p.flagged and p.flag_text() == ""
    assert np.all(p.prominence > 5) and np.all(p.coherence > 0.9)
    assert np.all(p.width_hz < 5) and np.all(p.edge_distance_hz > 10)
    d = p.to_dict()
    assert d["flagged"] is False and len(d["quality"]["prominence"]) == 2
    q = pick_from_psd(hour13.test, band_hz=(30.0, 44.0))
    assert q.flagged and any("band edge" in fl for fl in q.flags)
    assert min(q.edge_distance_hz) < 0.2
    assert "band edge" in q.flag_text()


def test_check_band_against_nyquist_and_model():
    from seislvl.records import check_band

    c = check_band((1.0, 4.0), 10.0, (44.76, 44.78), model="preset fig13")
    assert not c.can_pick
    for words in ("cannot be in this record", "Nyquist frequency of 5 Hz", "FIR", "alias",
                  "Sect. 6", "preset fig13", "44.76"):  # fmt: skip
        assert words in c.statement
    c = check_band((20.0, 60.0), 100.0, (44.76, 44.78))
    assert c.can_pick and c.in_band and c.band_hz == (20.0, 50.0)
    assert "cut at the Nyquist" in c.statement
    c = check_band((1.0, 4.0), 100.0, (44.76, 44.78))
    assert c.can_pick and not c.in_band and "does not contain" in c.statement
    with pytest.raises(ConfigError, match="--band"):
        check_band((4.0, 1.0), 100.0, (44.76, 44.78))
    with pytest.raises(ConfigError, match=r"--band.*Nyquist frequency \(50 Hz\)"):
        check_band((60.0, 80.0), 100.0, (44.76, 44.78))


def test_flagged_windows_are_nan_with_the_reason(hour13):
    tr = track_resonances(hour13.test, window_s=900.0, band_hz=(30.0, 44.0), progress=False)
    assert np.all(np.isnan(tr.freq_hz))
    assert all("band edge" in fl for fl in tr.flags)
    assert np.all(np.isnan(tr.scatter_hz))


def test_prepare_real_uvw_record(vbb_inventory_path, vbb_record_path):
    """The raw S0173a U/V/W counts: divided by each channel's sensitivity and rotated to
    Z/N/E with the inventory (ObsPy), or with the whole response removed."""
    from seislvl.records import prepare_record

    inv = obspy.read_inventory(str(vbb_inventory_path))
    st = obspy.read(str(vbb_record_path))
    st.trim(st[0].stats.starttime, st[0].stats.starttime + 1200)
    with pytest.raises(ConfigError, match="--inventory"):
        prepare_record(st)
    with pytest.raises(ConfigError, match="U/V/W"):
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


@pytest.fixture(scope="module")
def quarter13():
    return synthetic_lab_record(get_preset("fig13").config, hours=0.25, rotate_deg=10, seed=1)


def _scaled(st, factor):
    out = st.copy()
    for tr in out:
        tr.data = tr.data * factor
    return out


def test_records_without_a_resonance_say_so(quarter13):
    """White noise (no LVL), a swapped reference and an identical reference give no numbers:
    'no reliable resonance' with the reason, or a refusal naming the reference."""
    rng = np.random.default_rng(0)
    white = quarter13.test.copy()
    for tr in white:
        tr.data = rng.normal(size=tr.data.size)
    p = pick_from_psd(white)
    assert not p.reliable and p.statement().startswith("no reliable resonance")
    assert p.to_dict()["reliable"] is False
    swapped = pick_from_transfer(relative_transfer(quarter13.reference, quarter13.test)[0])
    assert not swapped.reliable and swapped.statement().startswith("no reliable resonance")
    with pytest.raises(ConfigError, match="identical to the test record"):
        relative_transfer(quarter13.test, quarter13.test.copy())


def test_picks_do_not_depend_on_the_amplitude_scale(quarter13):
    """Records scaled by 1e-200 or 1e200 give the same picks (the spectra are computed on
    data brought to unit scale by an exact power of two) instead of band-edge or SVD
    failures."""
    ref = pick_from_transfer(relative_transfer(quarter13.test, quarter13.reference)[0])
    psd = pick_from_psd(quarter13.test)
    for factor in (1e-200, 1e200):
        tf, _ = relative_transfer(_scaled(quarter13.test, factor), quarter13.reference)
        assert pick_from_transfer(tf).freq_hz == pytest.approx(ref.freq_hz, abs=1e-9)
        assert pick_from_psd(_scaled(quarter13.test, factor)).freq_hz == pytest.approx(
            psd.freq_hz, abs=1e-9
        )
    tf, _ = relative_transfer(_scaled(quarter13.test, 1e-200), quarter13.reference)
    assert np.abs(tf.h1).max() < 1e-150  # the gain keeps its scale


def test_short_records_are_refused_with_the_length_they_need(quarter13):
    """25 s or 60 s with 20 s Welch segments cannot give a transfer function (1 and 5
    segments; the 3 x 3 reference matrix is singular or the coherence meaningless): refused
    with the length needed, not a LinAlgError or a pick claiming 0.015 Hz."""
    t0 = quarter13.test[0].stats.starttime
    for seconds in (25, 60):
        test = quarter13.test.slice(t0, t0 + seconds)
        ref = quarter13.reference.slice(t0, t0 + seconds)
        with pytest.raises(ConfigError, match=r"record length.*>= 90 s"):
            relative_transfer(test, ref)


@pytest.mark.parametrize("name", ["fig13", "fig14"])
def test_stated_uncertainty_covers_the_model(name):
    """The stated uncertainty combines the spectral resolution with the scatter of four
    sub-windows; over 8 synthetic 15-minute records the model's frequencies lie within
    2 sigma of the transfer-function picks in at least 75 % of the cases (about 86 % is what
    a standard error from four sub-windows gives), within 4 sigma in all.  The resolution
    alone (0.015 Hz) put clean picks up to 10 sigma away."""
    c = get_preset(name).config
    model = eigenmodes(c).horizontal_frequencies_hz
    z = []
    for seed in range(8):
        rec = synthetic_lab_record(c, hours=0.25, seed=seed, rotate_deg=10)
        p = pick_from_transfer(relative_transfer(rec.test, rec.reference)[0])
        assert p.reliable and "sub-windows" in p.uncertainty_note
        z.append((p.freq_hz - model) / p.uncertainty_hz)
    z = np.abs(np.array(z))
    assert (z < 2).mean() >= 0.75 and z.max() < 4


def test_lab_records_are_made_block_by_block_without_seams(tmp_path):
    """The synthetic record does not depend on how it is cut into blocks (the FFT filter has
    HISTORY_S of past and future around each block, so it neither wraps around nor leaves a
    seam): 100 s and 360 s blocks agree to 1e-4 of the signal (the hysteretic loss's
    acausal tail), and the files written block by block read back as the in-memory record."""
    import obspy

    from seislvl.records import lab_record_blocks, write_lab_record

    c = get_preset("fig13").config

    def whole(block_s):
        parts = list(lab_record_blocks(c, hours=0.1, block_s=block_s, seed=3))
        return np.concatenate([p[0] for p in parts], axis=1)

    a, b = whole(100.0), whole(360.0)
    assert np.abs(a - b).max() < 1e-4 * np.abs(a).max()
    test, _ = write_lab_record(c, tmp_path, hours=0.1, block_s=100.0, seed=3)
    st = obspy.read(str(test))
    assert len(st) == 3 and st[0].stats.npts == a.shape[1]
    mem = synthetic_lab_record(c, hours=0.1, seed=3)
    assert np.abs(st.select(component="1")[0].data - mem.test[0].data).max() < 1e-4
    assert not list(tmp_path.glob(".*.part"))


def test_long_records_read_window_by_window(tmp_path):
    """relative_transfer_from_files reads a record window by window from disk (bounded
    memory): its whole-record picks equal the in-memory estimate's within their
    uncertainty, the rotation is found as well, and a gap in one window flags only that
    window (the rest is picked) instead of aborting."""
    import obspy

    from seislvl.records import relative_transfer_from_files, write_lab_record

    c = get_preset("fig13").config
    test, ref = write_lab_record(c, tmp_path, hours=0.5, rotate_deg=12, seed=5)
    w = relative_transfer_from_files(str(test), str(ref), window_s=300)
    mem, angle = relative_transfer(obspy.read(str(test)), obspy.read(str(ref)))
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
