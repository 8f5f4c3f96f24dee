"""Where the transfer matrix of Eq. 22 is singular (seislvl.frequency.singular): T(f) loses
rank there and nowhere near it."""

import dataclasses
import json

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import (
    condition_number,
    default_layout,
    layout_variants,
    singular_frequencies,
    transfer_matrix,
)
from seislvl.frequency.sensors import transfer_matrix_parts
from seislvl.frequency.singular import MOTION_NAMES


def _svd_ratios(layout, f_hz):
    t = np.moveaxis(transfer_matrix(layout, np.atleast_1d(f_hz)), 2, 0)
    s = np.linalg.svd(t, compute_uv=False)
    return s[:, -1] / s[:, 0]


def _svd_ratio(layout, f_hz):
    return float(_svd_ratios(layout, f_hz)[0])


_EVERYWHERE = "vertical SP by leg 1"  # the vertical SP and SP1 then share a sensing line


@pytest.mark.parametrize("name", [n for n in layout_variants() if n != _EVERYWHERE])
def test_t_is_singular_there_and_not_beside(name):
    """At every frequency found the smallest singular value of T(f) vanishes against the
    largest (to rounding), while 5 % either side T has full rank; and on a log grid from 0.01
    to 100 Hz T loses rank only next to a frequency found (no root is missed)."""
    lay = layout_variants()[name]
    found = singular_frequencies(lay)
    grid = np.geomspace(0.01, 100.0, 4001)
    ratio = _svd_ratios(lay, grid)
    local_min = (ratio[1:-1] < ratio[:-2]) & (ratio[1:-1] < ratio[2:]) & (ratio[1:-1] < 1e-4)
    for f in grid[1:-1][local_min]:
        assert any(abs(f / d.freq_hz - 1) < 0.01 for d in found), (name, f)
    for d in found:
        assert _svd_ratio(lay, d.freq_hz) < 1e-10
        assert min(_svd_ratio(lay, d.freq_hz * k) for k in (0.95, 1.05)) > 1e-5
        t = transfer_matrix(lay, [d.freq_hz])[:, :, 0]
        assert np.linalg.norm(t @ np.array(d.null_vector)) < 1e-10 * d.largest_singular_value
        assert d.omega2_s2 == pytest.approx((2 * np.pi * d.freq_hz) ** 2, rel=1e-12)


def test_default_layout_rotation_about_y_cancels_in_the_vbb_rows():
    """The spike of cond(T) near 4.4 Hz: no SP senses rotation about Y, and in the VBB rows the
    inertial and gravity-tilt terms of Eq. 31 cancel at omega^2 = -T2/T0."""
    lay = default_layout()
    (s,) = singular_frequencies(lay)
    assert s.null_motion == MOTION_NAMES[4] == "angular acceleration about Y"
    assert s.null_share > 0.999 and s.column_vanishes
    assert s.sensors_blind == ("SP1", "SP2", "SP3")
    assert set(s.sensors_seeing) == {"VBB U", "VBB V", "VBB W"}
    t0, t2 = transfer_matrix_parts(lay)
    expected = np.sqrt(-t2[:3, 4] / t0[:3, 4]) / (2 * np.pi)
    assert np.allclose(expected, s.freq_hz, rtol=1e-9)
    assert s.freq_hz == pytest.approx(4.40, abs=0.01)
    for r, n in zip(s.blind_positions_m, s.blind_axes, strict=True):  # r x n has no Y part
        assert abs(np.cross(r, n)[1]) < 1e-12
    f = np.array([s.freq_hz * 0.9, s.freq_hz, s.freq_hz * 1.1])
    cond = condition_number(transfer_matrix(lay, f))
    assert cond[1] > 1e3 * max(cond[0], cond[2])
    json.dumps(s.to_dict())


def test_a_layout_singular_everywhere_is_refused():
    """T without full rank at any frequency has every mu as a root of det: refused, not
    reported as one frequency."""
    lay = layout_variants()[_EVERYWHERE]
    assert max(_svd_ratio(lay, f) for f in (0.3, 3.0, 30.0)) < 1e-12
    with pytest.raises(ConfigError, match="every frequency"):
        singular_frequencies(lay)


def test_no_singular_frequency_without_the_gravity_term():
    """Without Eq. 31's terms T is constant: no frequency-dependent singularity."""
    lay = dataclasses.replace(default_layout(), rotation_sensitivity=False)
    assert singular_frequencies(lay) == []
    sub = dataclasses.replace(default_layout(), sensors=default_layout().sensors[:5])
    with pytest.warns(UserWarning, match="5 sensors has no 6 x 6 transfer matrix"):
        assert singular_frequencies(sub) == []
