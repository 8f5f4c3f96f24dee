"""Resonance picks from records (Sect. 3.4, Fig. 8): synthetic lab hours end to end, the
quality of each pick, records without a resonance, the stated uncertainty."""

import json

import numpy as np
import pytest

from seislvl.errors import DataError
from seislvl.ground import monte_carlo
from seislvl.model import eigenmodes, get_preset
from seislvl.records import (
    pick_from_psd,
    pick_from_transfer,
    relative_transfer,
    synthetic_lab_record,
)
from seislvl.report.published import paper_value


@pytest.fixture(scope="module")
def hour13():
    return synthetic_lab_record(get_preset("fig13").config, hours=1, rotate_deg=12.0, seed=1)


@pytest.fixture(scope="module")
def hour14():
    return synthetic_lab_record(get_preset("fig14").config, hours=1, rotate_deg=-25.0, seed=2)


@pytest.fixture(scope="module")
def quarter13():
    return synthetic_lab_record(get_preset("fig13").config, hours=0.25, rotate_deg=10, seed=1)


@pytest.mark.parametrize("which", ["hour13", "hour14"])
def test_end_to_end_recovers_model_frequencies_rotation_and_psd_picks(which, request):
    """One synthetic hour (200 sps): the two resonances within 0.3 Hz of the model's, the
    test sensor's rotation within 0.004 degree (the README's claim for one hour), and the
    PSD-only picks (no reference) within the paper's largest PSD-transfer deviation of the
    transfer-function picks (0.3 Hz, Sect. 3.4, Fig. 8)."""
    rec = request.getfixturevalue(which)
    tf = relative_transfer(rec.test, rec.reference)
    angle = tf.rotation_deg
    picks = pick_from_transfer(tf)
    model = eigenmodes(rec.config).horizontal_frequencies_hz
    assert picks.freq_hz == pytest.approx(model, abs=0.3)
    assert angle == pytest.approx(rec.rotation_deg, abs=0.004)  # README: "to 0.004 degree"
    psd = pick_from_psd(rec.test)
    fig8 = float(paper_value("fig8.psd_minus_tf_max_hz").value)  # the paper's largest, 0.3 Hz
    assert np.all(np.abs(psd.freq_hz - picks.freq_hz) <= fig8)
    assert np.all(np.abs(psd.freq_hz - picks.freq_hz) <= 0.1)  # README: "within 0.1 Hz"
    assert np.all(tf.coherence[:2, (tf.freq_hz > 1) & (tf.freq_hz < 20)] > 0.95)


def test_directions_of_a_split_pair(hour14):
    """Fig. 14's tilted configuration: modes not along X and Y; the picked azimuths match the
    model's within a few degrees (in the reference frame, after alignment)."""
    tf = relative_transfer(hour14.test, hour14.reference)
    picks = pick_from_transfer(tf)
    m = eigenmodes(hour14.config)
    model_dir = m.direction_deg[list(m.horizontal_pair())]
    d = np.abs(picks.direction_deg - model_dir) % 180
    assert np.all(np.minimum(d, 180 - d) < 5.0)


def test_found_frequencies_feed_the_inversion(hour13):
    """The picks of the Fig. 13 hour, inverted, give a trade-off curve on which the preset's
    own ground parameters lie (within the 95 % region)."""
    tf = relative_transfer(hour13.test, hour13.reference)
    picks = pick_from_transfer(tf)
    c = hour13.config
    r = monte_carlo(c, picks.freq_hz, draws=60_000, seed=0, progress=False)
    assert abs(r.trade_off.residual(c.kh_g[0], c.c_g[0])) < 0.02


def test_picks_carry_their_quality(hour13):
    """Good picks: prominent, narrow, away from the edges, coherent; a band cut just above
    the first resonance flags the second pick at the band edge."""
    tf = relative_transfer(hour13.test, hour13.reference)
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
    swapped = pick_from_transfer(relative_transfer(quarter13.reference, quarter13.test))
    assert not swapped.reliable and swapped.statement().startswith("no reliable resonance")
    with pytest.raises(DataError, match="identical to the test record"):
        relative_transfer(quarter13.test, quarter13.test.copy())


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
        p = pick_from_transfer(relative_transfer(rec.test, rec.reference))
        assert p.reliable and "sub-windows" in p.uncertainty_note
        z.append((p.freq_hz - model) / p.uncertainty_hz)
    z = np.abs(np.array(z))
    assert (z < 2).mean() >= 0.75 and z.max() < 4


def test_picks_text_json_curves_and_plot(hour13):
    """The picks print as the command line's lines, serialise to JSON, keep the curves they
    were read from (each peaking at its pick, PSD curves in the record's units) and draw
    them."""
    import matplotlib.pyplot as plt

    tf = relative_transfer(hour13.test, hour13.reference)
    p = pick_from_transfer(tf)
    assert json.loads(json.dumps(p.to_dict()))["freq_hz"] == pytest.approx(p.freq_hz.tolist())
    text = str(p)
    # two resonances, and the line saying their directions are undetermined (0.02 Hz apart)
    assert text == p.format_text() and len(text.splitlines()) == 3
    assert f"resonance {p.freq_hz[0]:7.2f} +- {p.uncertainty_hz[0]:.2f} Hz" in text
    assert "coherence" in text and "FLAGGED" not in text
    df = float(tf.freq_hz[1] - tf.freq_hz[0])
    assert p.curves.shape == (2, p.curve_freq_hz.size)
    for k in range(2):
        assert p.curve_freq_hz[np.argmax(p.curves[k])] == pytest.approx(p.freq_hz[k], abs=df)
        assert p.curves[k].max() == pytest.approx(p.amplitude[k], rel=1e-12)
    ax = p.plot().ax
    assert len(ax.get_lines()) == 2
    plt.close(ax.figure)
    q = pick_from_psd(hour13.test, band_hz=(30.0, 44.0))
    assert "FLAGGED: band edge" in str(q) and "coherence" not in str(q)
    for k in range(2):
        assert q.curves[k].max() == pytest.approx(q.amplitude[k], rel=1e-12)


def test_directions_of_overlapping_resonances_are_said_undetermined():
    """fig13's pair lies 0.02 Hz apart in the model, far within its half-power width (about
    1 Hz at Q 33): the picked directions are noise and the picks say so, in the text, the
    statement and the JSON; fig14's pair (28 and 34 Hz) keeps its directions."""
    from seislvl.model import get_preset
    from seislvl.records import synthetic_lab_record

    for name, undetermined in (("fig13", True), ("fig14", False)):
        rec = synthetic_lab_record(get_preset(name).config, hours=0.1, seed=2)
        p = pick_from_psd(rec.test)
        assert (p.direction_problem is not None) is undetermined, name
        if undetermined:
            assert (
                "directions undetermined" in str(p) and "directions undetermined" in p.statement()
            )
            assert p.to_dict()["direction_problem"].startswith("directions undetermined")
        assert p.reliable  # the frequencies stay measurements
