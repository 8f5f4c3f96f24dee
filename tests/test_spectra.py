"""Welch cross-spectral matrices: chunked as one call, turned with the test sensor, on data
brought to unit scale; records too short for the estimate are refused."""

import numpy as np
import pytest
import scipy.signal

from seislvl.errors import DataError
from seislvl.model import get_preset
from seislvl.records import (
    pick_from_psd,
    pick_from_transfer,
    relative_transfer,
    synthetic_lab_record,
    turn_horizontal,
)
from seislvl.records.spectra import (
    SEGMENTS_PER_CHUNK,
    CrossSpectra,
    cross_spectra,
    welch_cross_spectra,
)


@pytest.fixture(scope="module")
def quarter13():
    return synthetic_lab_record(get_preset("fig13").config, hours=0.25, rotate_deg=10, seed=1)


def _scaled(st, factor):
    out = st.copy()
    for tr in out:
        tr.data = tr.data * factor
    return out


def test_picks_do_not_depend_on_the_amplitude_scale(quarter13):
    """Records scaled by 1e-200 or 1e200 give the same picks (the spectra are computed on
    data brought to unit scale by an exact power of two) instead of band-edge or SVD
    failures."""
    ref = pick_from_transfer(relative_transfer(quarter13.test, quarter13.reference))
    psd = pick_from_psd(quarter13.test)
    for factor in (1e-200, 1e200):
        tf = relative_transfer(_scaled(quarter13.test, factor), quarter13.reference)
        assert pick_from_transfer(tf).freq_hz == pytest.approx(ref.freq_hz, abs=1e-9)
        assert pick_from_psd(_scaled(quarter13.test, factor)).freq_hz == pytest.approx(
            psd.freq_hz, abs=1e-9
        )
    tf = relative_transfer(_scaled(quarter13.test, 1e-200), quarter13.reference)
    assert np.abs(tf.h1).max() < 1e-150  # the gain keeps its scale


def test_short_records_are_refused_with_the_length_they_need(quarter13):
    """25 s or 60 s with 20 s Welch segments cannot give a transfer function (1 and 5
    segments; the 3 x 3 reference matrix is singular or the coherence meaningless): refused
    with the length needed, not a LinAlgError or a pick claiming 0.015 Hz."""
    t0 = quarter13.test[0].stats.starttime
    for seconds in (25, 60):
        test = quarter13.test.slice(t0, t0 + seconds)
        ref = quarter13.reference.slice(t0, t0 + seconds)
        with pytest.raises(DataError, match=r"record length.*>= 90 s"):
            relative_transfer(test, ref)


def test_chunked_welch_is_one_call():
    """More than three chunks of SEGMENTS_PER_CHUNK segments give SciPy's csd of the whole
    record, to round-off."""
    rng = np.random.default_rng(0)
    nperseg = 32
    x = rng.normal(size=(2, (nperseg // 2) * (3 * SEGMENTS_PER_CHUNK + 7)))
    f, s = welch_cross_spectra(x, x[::-1], 100.0, nperseg)
    f1, s1 = scipy.signal.csd(x[:, None], x[::-1][None, :], fs=100.0, nperseg=nperseg, axis=-1)
    assert np.array_equal(f, f1) and s.shape == (2, 2, f.size)
    assert np.abs(s - s1).max() <= 1e-15 * np.abs(s1).max()


def test_turned_spectra_are_the_spectra_of_the_turned_record():
    """CrossSpectra.rotated turns the test sensor as turn_horizontal turns its samples."""
    rng = np.random.default_rng(1)
    t, r = rng.normal(size=(3, 4000)), rng.normal(size=(3, 4000))
    a = cross_spectra(t, r, 50.0, 200).rotated(33.0)
    b = cross_spectra(turn_horizontal(t, 33.0), r, 50.0, 200)
    for name in ("s_rr", "s_rt", "s_tt"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.abs(x - y).max() < 1e-12 * np.abs(y).max()
    assert a.n_segments == b.n_segments == 39 and np.array_equal(
        a.s_tr, np.conj(a.s_rt.swapaxes(0, 1))
    )


def test_windows_are_averaged_with_their_segment_counts():
    rng = np.random.default_rng(2)
    one = cross_spectra(rng.normal(size=(3, 2000)), rng.normal(size=(3, 2000)), 50.0, 200)
    two = cross_spectra(rng.normal(size=(3, 6000)), rng.normal(size=(3, 6000)), 50.0, 200)
    mean = CrossSpectra.average([one, two])
    n1, n2 = one.n_segments, two.n_segments
    assert mean.n_segments == n1 + n2 == 19 + 59
    assert mean.s_tt == pytest.approx((n1 * one.s_tt + n2 * two.s_tt) / (n1 + n2), rel=1e-12)
    with pytest.raises(DataError, match="spectra"):
        CrossSpectra.average([])
