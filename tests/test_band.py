"""The picking band against the record's Nyquist frequency and the model (Sects. 3.4, 6)."""

import json

import matplotlib.pyplot as plt
import pytest

from seislvl.errors import ConfigError, SeislvlDeprecationWarning
from seislvl.records import BandCheck, check_band, record_psd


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


def test_band_check_json_text_and_plot():
    """The command line's band_check JSON and line; the plot is the record's PSDs with the
    predicted resonances named as above the Nyquist frequency."""
    from seislvl.model import get_preset
    from seislvl.records import synthetic_lab_record

    c = check_band((20.0, 60.0), 100.0, (44.76, 44.78), model="preset fig13")
    assert isinstance(c, BandCheck)
    assert json.loads(json.dumps(c.to_dict())) == {
        "band_hz": [20.0, 50.0],
        "nyquist_hz": 50.0,
        "predicted_hz": [44.76, 44.78],
        "can_pick": True,
        "in_band": True,
        "statement": c.statement,
    }
    assert str(c) == c.format_text() == f"band check: {c.statement}"
    rec = synthetic_lab_record(get_preset("fig13").config, hours=0.05, fs_hz=10.0, seed=0)
    low = check_band((1.0, 4.0), 10.0, (44.76, 44.78))
    ax = low.plot(psd=record_psd(rec.test)).ax
    assert len(ax.get_lines()) == 3
    assert any("above the Nyquist frequency (5 Hz)" in t.get_text() for t in ax.texts)
    plt.close(ax.figure)
    bare = low.plot().ax  # without the record: the band, the Nyquist frequency, the modes
    assert [ln.get_xdata()[0] for ln in bare.get_lines()] == [44.76, 44.78, 5.0]
    plt.close(bare.figure)
    with pytest.warns(SeislvlDeprecationWarning, match="psd="):
        plt.close(low.plot(record=rec.test).figure)
