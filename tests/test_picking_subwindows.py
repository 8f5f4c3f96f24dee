"""Sub-windows left out of a pick's scatter are counted, with their reasons (Sect. 3.3.1: the
scatter of the hourly picks is the measurement's uncertainty).

Dropping the sub-windows that cannot be picked before the scatter is computed keeps only the
survivors: the uncertainty then describes the easy part of the record.  The picks name every
sub-window left out, warn, and are flagged when more than half are gone.  Only unusable data
is skipped: a bad setting fails the whole pick.
"""

import dataclasses
import warnings

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.model import get_preset
from seislvl.records import (
    MAX_SUB_WINDOWS_LEFT_OUT,
    pick_from_psd,
    pick_from_transfer,
    relative_transfer,
    synthetic_lab_record,
)


@pytest.fixture(scope="module")
def tf13():
    rec = synthetic_lab_record(get_preset("fig13").config, hours=0.5, rotate_deg=10.0, seed=4)
    tf = relative_transfer(rec.test, rec.reference)
    assert len(tf.parts) == 4
    return tf, rec


def _deaf(part):
    """A sub-window whose test sensor is not coherent with the reference anywhere."""
    return dataclasses.replace(part, coherence=np.zeros_like(part.coherence))


def test_all_sub_windows_used_when_all_can_be_picked(tf13):
    tf, _ = tf13
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no sub-window left out: no warning
        p = pick_from_transfer(tf)
    assert p.reliable and p.sub_windows == 4 and p.sub_windows_left_out == ()
    assert p.uncertainty_note == "resolution and the scatter of 4 sub-windows"


def test_one_left_out_is_named_warned_and_the_scatter_uses_the_rest(tf13):
    tf, _ = tf13
    parts = (_deaf(tf.parts[0]), *tf.parts[1:])
    with pytest.warns(UserWarning, match=r"1 of 4 sub-windows left out.*coheren"):
        p = pick_from_transfer(dataclasses.replace(tf, parts=parts))
    assert p.reliable and p.sub_windows == 4 and len(p.sub_windows_left_out) == 1
    assert "coherent" in p.sub_windows_left_out[0]
    assert p.uncertainty_note.endswith("(1 of 4 left out)")
    d = p.to_dict()
    assert d["sub_windows"] == 4 and d["sub_windows_left_out"] == list(p.sub_windows_left_out)
    # the scatter is that of the three survivors
    full = pick_from_transfer(dataclasses.replace(tf, parts=()))  # the resolution term
    assert "too short" in full.uncertainty_note
    three = [pick_from_transfer(dataclasses.replace(q, parts=())) for q in tf.parts[1:]]
    f = np.array([q.freq_hz for q in three])
    expected = np.hypot(full.uncertainty_hz, np.std(f, axis=0, ddof=1) / np.sqrt(3))
    np.testing.assert_allclose(p.uncertainty_hz, expected, rtol=1e-12)


def test_more_than_half_left_out_flags_the_picks(tf13):
    tf, _ = tf13
    assert MAX_SUB_WINDOWS_LEFT_OUT == 0.5
    half = (_deaf(tf.parts[0]), _deaf(tf.parts[1]), *tf.parts[2:])
    with pytest.warns(UserWarning):
        p = pick_from_transfer(dataclasses.replace(tf, parts=half))
    assert p.reliable  # two of four: not more than half
    most = (*(_deaf(q) for q in tf.parts[:3]), tf.parts[3])
    with pytest.warns(UserWarning, match="3 of 4"):
        p = pick_from_transfer(dataclasses.replace(tf, parts=most))
    assert not p.reliable
    assert all("unstable in sub-windows" in fl for fl in p.flags)
    assert "1 of 4 sub-windows could be picked" in p.uncertainty_note
    assert "no reliable resonance" in p.statement()


def test_a_bad_setting_is_not_skipped_as_a_quiet_window(tf13):
    """A band outside the record fails the pick itself, not the sub-windows one by one."""
    _, rec = tf13
    with pytest.raises(ConfigError, match="band_hz"):
        pick_from_psd(rec.test, band_hz=(150.0, 160.0))
    p = pick_from_psd(rec.test)
    assert p.sub_windows >= 2 and "too short" not in p.uncertainty_note
