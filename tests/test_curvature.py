"""The bias of Eq. 20 from sampling a near source's wavefield at the feet
(seislvl.rotation.curvature), and the error bars that include it."""

import json

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.model import get_preset
from seislvl.rotation import hp3_wavefield, rotation_from_feet
from seislvl.rotation.curvature import curvature_bias
from seislvl.rotation.phase_velocity import fit_phase_velocity
from seislvl.rotation.phase_velocity_paths import phase_velocities_from_hp3


@pytest.fixture(scope="module")
def fig24():
    return hp3_wavefield()  # 150 m/s, the mole 1.13 m from the centre (Fig. 24)


@pytest.mark.parametrize("band", [(30.0, 40.0), (10.0, 20.0)])
@pytest.mark.parametrize("correct", [True, False])
def test_the_closed_form_is_the_time_domain_estimator(fig24, band, correct):
    """The bias in closed form (one frequency at a time) against Eq. 21 and the least-squares
    fit of Eq. 20 on the synthetic hammering record: the same velocity within 0.05 %."""
    rot = rotation_from_feet(fig24, geometric_correction=correct)
    fit = fit_phase_velocity(rot.transverse_rate, rot.vertical_acceleration, 500.0, band_hz=band)
    b = curvature_bias(fig24.feet_xy, fig24.source_xy, band, 150.0, geometric_correction=correct)
    assert fit.c_m_s == pytest.approx(150.0 * (1 + b.feet), rel=5e-4)
    assert b.distance_m == pytest.approx(1.128, abs=1e-3)


def test_far_away_only_the_finite_differences_are_left(fig24):
    """A source 1 km away (a plane wave across the tripod): the bias is -(k R)^2 / 8 of three
    feet on a circle of radius R, averaged over the band, within 5 %; the spreading
    correction no longer matters."""
    u = fig24.source_xy / np.linalg.norm(fig24.source_xy)
    band, c, radius = (30.0, 40.0), 150.0, 0.125
    b = curvature_bias(fig24.feet_xy, 1000.0 * u, band, c)
    f = np.geomspace(*band, 9)
    expected = float(np.mean(-((2 * np.pi * f / c * radius) ** 2) / 8))
    assert b.feet == pytest.approx(expected, rel=0.05)
    assert b.plane == pytest.approx(b.feet, abs=1e-4)


def test_the_bias_falls_with_the_distance(fig24):
    """Near the source the curvature dominates, and it falls as the source moves away; the
    spreading correction removes about half of it at 1.13 m (+2.7 % against +5.5 %)."""
    u = fig24.source_xy / np.linalg.norm(fig24.source_xy)
    near = [curvature_bias(fig24.feet_xy, d * u, (30.0, 40.0), 150.0) for d in (1.128, 2.5, 5)]
    assert near[0].feet == pytest.approx(0.027, abs=0.001)
    assert near[0].plane == pytest.approx(0.055, abs=0.001)
    assert near[0].plane > near[1].plane > near[2].plane > 0


def test_the_error_bars_include_it_and_cover_the_truth(fig24):
    """The Fig. 24 record at 150 m/s: the ground frame 158.3 and the feet 154.0 m/s; their
    error bars, with the bias, reach the true value (the fits' alone did not)."""
    pv = phase_velocities_from_hp3(get_preset("fig13").config, fig24)
    for c, err, fit_err in (
        (pv.ground.c_m_s, pv.ground_error_m_s, pv.ground.c_err_m_s),
        (pv.feet.c_m_s, pv.feet_error_m_s, pv.feet.c_err_m_s),
    ):
        assert abs(c - 150.0) <= err and abs(c - 150.0) > 2 * fit_err
    d = json.loads(json.dumps(pv.to_dict()))
    assert d["feet"]["c_err_m_s"] == pytest.approx(pv.feet_error_m_s)
    assert d["feet"]["c_err_fit_m_s"] == pytest.approx(pv.feet.c_err_m_s)
    assert d["curvature_bias"]["feet"] == pytest.approx(pv.curvature.feet)
    assert "wavefront-curvature bias, +2.7 %" in str(pv)


def test_bad_geometry_is_refused(fig24):
    with pytest.raises(ConfigError, match="feet_xy"):
        curvature_bias([[0, 0], [0.1, 0], [0.2, 0]], [1.0, 0.0], (30, 40), 150.0)
    with pytest.raises(ConfigError, match="c_m_s"):
        curvature_bias(fig24.feet_xy, fig24.source_xy, (30, 40), -1.0)
    with pytest.raises(ConfigError, match="source_xy"):
        curvature_bias(fig24.feet_xy, [0.0, 0.0], (30, 40), 150.0)
    with pytest.raises(ConfigError, match="n_freq"):
        curvature_bias(fig24.feet_xy, fig24.source_xy, (30, 40), 150.0, n_freq=0)
