"""The six-sensor inversion summed up (seislvl.frequency.inversion_quality, Eq. 22)."""

from dataclasses import replace

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import (
    QUALITY_FREQ_HZ,
    condition_number,
    default_layout,
    inversion_quality,
    rotation_lever_arms,
    transfer_matrix,
)


def test_default_layout_lever_arms_and_condition_number():
    layout = default_layout()
    q = inversion_quality(layout)
    assert q.freq_hz == QUALITY_FREQ_HZ == 15.0
    np.testing.assert_allclose(q.lever_arm_m, rotation_lever_arms(layout, 15.0))
    assert q.cond == pytest.approx(condition_number(transfer_matrix(layout, [15.0]))[0])
    # the VBBs sit close to the CoG: the rotation about Y is resolved over 2.4 mm only
    assert q.lever_arm_m[1] * 1e3 == pytest.approx(2.41, abs=0.05)
    d = q.to_dict()
    assert set(d) == {"lever_arm_mm", "cond_T", "at_hz"} and d["at_hz"] == 15.0
    assert d["lever_arm_mm"] == pytest.approx((q.lever_arm_m * 1e3).tolist())
    assert "lever arm about X" in str(q) and f"{q.cond:.3g}" in str(q)


def test_other_frequency_and_a_short_layout():
    layout = default_layout()
    assert inversion_quality(layout, 30.0).freq_hz == 30.0
    with pytest.raises(ConfigError, match="six"):
        inversion_quality(replace(layout, sensors=layout.sensors[:5]))


def test_follows_the_result_protocol():
    import matplotlib.pyplot as plt

    from seislvl.model import Result

    q = inversion_quality(default_layout())
    assert isinstance(q, Result) and str(q) == q.format_text()
    ax = q.plot().ax
    heights = [bar.get_height() for bar in ax.patches]
    assert heights == pytest.approx((q.lever_arm_m * 1e3).tolist())
    assert f"{q.cond:.3g}" in ax.get_title()
    plt.close(ax.figure)
