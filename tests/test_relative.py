"""The reference -> test transfer function (Welch H1, H2, PSD ratio, coherence) and the
alignment of the test sensor (Sect. 3.3)."""

import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

from seislvl.model import get_preset
from seislvl.records import (
    RelativeTransfer,
    pick_from_transfer,
    relative_transfer,
    synthetic_lab_record,
)


@pytest.fixture(scope="module")
def hour13():
    return synthetic_lab_record(get_preset("fig13").config, hours=1, rotate_deg=12.0, seed=1)


def test_h1_h2_and_psd_ratio_agree_where_coherent(hour13):
    tf = relative_transfer(hour13.test, hour13.reference)
    band = (tf.freq_hz > 2) & (tf.freq_hz < 30)
    h1 = np.abs(tf.h1[0, 0, band])
    assert np.abs(tf.h2[0, 0, band]) == pytest.approx(h1, rel=0.05)
    assert tf.psd_ratio[0, band] == pytest.approx(h1, rel=0.05)


def test_relative_transfer_json_text_and_plots(hour13):
    tf = relative_transfer(hour13.test, hour13.reference)
    d = json.loads(json.dumps(tf.to_dict()))
    assert len(d["freq_hz"]) == tf.freq_hz.size
    assert np.array(d["h1_gain"]).shape == tf.h1.shape and d["n_parts"] == len(tf.parts) == 4
    assert np.array(d["coherence"]) == pytest.approx(tf.coherence)
    text = str(tf)
    assert text == tf.format_text() and len(text.splitlines()) == 4
    assert f"{tf.n_segments} segments" in text and "component 1 (X): |H1| peaks at 45" in text
    fig = tf.plot(picks=pick_from_transfer(tf)).figure
    assert len(fig.axes) == 3
    plt.close(fig)
    fig, ax = plt.subplots()
    assert tf.plot(ax).ax is ax and len(ax.get_lines()) == 3
    plt.close(fig)


def test_alignment_is_the_synthetic_rotation_in_the_frames_convention(hour13):
    """The synthetic test sensor is turned by +12 degrees with seislvl.frames; the angle
    found has the same sign, and without alignment the cross-coupling of the horizontals
    below the resonances is large."""
    tf = relative_transfer(hour13.test, hour13.reference)
    angle = tf.rotation_deg
    raw = relative_transfer(hour13.test, hour13.reference, align=False)
    zero = raw.rotation_deg
    # README (Checks): one synthetic hour finds the rotation "to 0.004 degree"
    assert zero == 0.0 and angle == pytest.approx(12.0, abs=0.004)
    low = (tf.freq_hz > 2) & (tf.freq_hz < 15)
    assert np.abs(tf.h1[0, 1, low]).max() < 0.02
    assert np.median(np.abs(raw.h1[0, 1, low])) == pytest.approx(np.sin(np.radians(12)), rel=0.05)


def test_relative_transfer_is_one_result_and_the_old_unpacking_warns(hour13):
    """One result type: the transfer function carries the rotation applied to the test
    sensor (also in its JSON); ``tf, angle = relative_transfer(...)`` still unpacks for one
    release, with a warning."""
    from seislvl.errors import SeislvlDeprecationWarning

    tf = relative_transfer(hour13.test, hour13.reference)
    assert isinstance(tf, RelativeTransfer) and tf.to_dict()["rotation_deg"] == tf.rotation_deg
    assert relative_transfer(hour13.test, hour13.reference, align=False).rotation_deg == 0.0
    with pytest.warns(SeislvlDeprecationWarning, match="rotation_deg"):
        old, angle = tf
    assert old is tf and angle == tf.rotation_deg
