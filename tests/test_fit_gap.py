"""A published fit against its Table 1 pair: leg assignments and the common ground scale
(seislvl.model.fit_gap), checked against the series law of the leg."""

import dataclasses
import json
import math

import pytest

from seislvl.errors import ConfigError, SolverError
from seislvl.model import (
    TABLE1,
    eigenmodes,
    fit_gap,
    get_preset,
    ground_scale_for_mode,
    leg_assignment_pairs,
    leg_compliances,
    scaled_ground,
)


def _series_hz(c, scale=1.0):
    """f = sqrt(3 k / m) / 2 pi with 1/k = 1/kh_p + (1/kh_g + L^2/C_g) / scale (equal legs)."""
    k = 1 / (1 / c.kh_p[0] + (1 / c.kh_g[0] + c.leg_lengths_m[0] ** 2 / c.c_g[0]) / scale)
    return math.sqrt(3 * k / c.total_mass_kg) / (2 * math.pi)


def test_ground_scale_follows_the_series_law(series_tripod):
    """The factor that puts the pair at a target solves the series law for the ground's part of
    the leg compliance: 1/k_target - 1/kh_p = (1/kh_g + L^2/C_g) / s."""
    c = series_tripod
    f0 = eigenmodes(c).horizontal_frequencies_hz[0]
    assert f0 == pytest.approx(_series_hz(c), rel=1e-4)
    for target in (0.7 * f0, 1.3 * f0):
        k_t = c.total_mass_kg * (2 * math.pi * target) ** 2 / 3
        ground = 1 / c.kh_g[0] + c.leg_lengths_m[0] ** 2 / c.c_g[0]
        expected = ground / (1 / k_t - 1 / c.kh_p[0])
        s = ground_scale_for_mode(c, target)
        assert s == pytest.approx(expected, rel=1e-3)
        assert eigenmodes(scaled_ground(c, s)).horizontal_frequencies_hz[0] == pytest.approx(
            target, rel=1e-5
        )


def test_ground_scale_is_the_frequency_ratio_squared_when_only_the_ground_bends(series_tripod):
    """With a rigid platform-leg link every stiffness scales: f goes as sqrt(s)."""
    c = dataclasses.replace(series_tripod, kh_p=math.inf)
    f0 = eigenmodes(c).horizontal_frequencies_hz[0]
    assert ground_scale_for_mode(c, 2.0 * f0) == pytest.approx(4.0, rel=1e-5)
    assert ground_scale_for_mode(c, 0.5 * f0) == pytest.approx(0.25, rel=1e-5)
    assert ground_scale_for_mode(c, f0) == pytest.approx(1.0, abs=1e-5)


def test_ground_scale_refuses_what_it_cannot_reach(series_tripod):
    limit = math.sqrt(3 * series_tripod.kh_p[0] / series_tripod.total_mass_kg) / (2 * math.pi)
    with pytest.raises(SolverError):  # above the rigid-ground limit of the platform springs
        ground_scale_for_mode(series_tripod, 1.01 * limit)
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(ConfigError):
            ground_scale_for_mode(series_tripod, bad)
    with pytest.raises(ConfigError):
        ground_scale_for_mode(series_tripod, 40.0, mode=2)


def test_leg_compliances_give_the_eigenmodes_and_their_limits(series_tripod):
    """Equal legs, CoG in the attachment plane: the pair is sqrt(3 / (m c_leg)) / 2 pi by the
    eigen solver; a rigid platform link leaves the ground alone, an infinite ground torque
    leaves 1/kh_g, and a ground s times stiffer is s times less compliant."""
    c = series_tripod
    legs, ground = leg_compliances(c)
    f0 = eigenmodes(c).horizontal_frequencies_hz[0]
    assert math.sqrt(3 / (c.total_mass_kg * legs[0])) / (2 * math.pi) == pytest.approx(f0, rel=1e-4)
    rigid_link = leg_compliances(dataclasses.replace(c, kh_p=math.inf))
    assert rigid_link[0] == pytest.approx(ground, rel=1e-12) == rigid_link[1]
    no_torque = leg_compliances(dataclasses.replace(c, c_g=math.inf))[1]
    assert no_torque == pytest.approx(tuple(1 / k for k in c.kh_g), rel=1e-12)
    fig14 = get_preset("fig14").config
    s = 2.5
    assert leg_compliances(scaled_ground(fig14, s))[1] == pytest.approx(
        tuple(x / s for x in leg_compliances(fig14)[1]), rel=1e-12
    )


def test_leg_assignments_are_equivalent_on_a_symmetric_tripod(series_tripod):
    """Equal legs and isotropic inertia: exchanging the legs' ground values is a rotation or a
    mirror image of the tripod, so every assignment gives the same pair; with unequal leg
    lengths (the fig14 fit) they differ."""
    c = dataclasses.replace(series_tripod, kh_g=(1e5, 3e5, 6e5), c_g=(5e3, 2e4, 4e4))
    pairs = leg_assignment_pairs(c)
    assert sorted(pairs) == ["123", "132", "213", "231", "312", "321"]
    ref = pairs["123"]
    assert ref == pytest.approx(eigenmodes(c).horizontal_frequencies_hz, rel=1e-12)
    for p in pairs.values():
        assert p == pytest.approx(ref, rel=1e-6)
    fig14 = leg_assignment_pairs(get_preset("fig14").config)
    lows = [p[0] for p in fig14.values()]
    assert max(lows) - min(lows) > 0.1


def test_fit_gap_of_fig14():
    """Table 1 row 5 against the published Fig. 14 fit: the numbers the report explains with."""
    g = fit_gap("fig14")
    row = TABLE1[4]
    c = get_preset("fig14").config
    assert g.row == row.number and g.measured_hz == tuple(sorted((row.fx_hz, row.fy_hz)))
    assert g.model_hz == pytest.approx(eigenmodes(c).horizontal_frequencies_hz, rel=1e-12)
    assert g.best_lower_hz == max(p[0] for p in g.orderings_hz.values())
    scaled = eigenmodes(scaled_ground(c, g.scale_for_lower)).horizontal_frequencies_hz
    assert scaled[0] == pytest.approx(g.measured_hz[0], abs=1e-4)
    assert scaled[1] == pytest.approx(g.upper_at_scale_hz, rel=1e-12)
    assert (g.leg_compliance_m_n, g.ground_compliance_m_n) == leg_compliances(c)
    assert g.softest_leg == 3  # its C_g of 1.1e4 N m/rad is the smallest by far
    assert 0 < g.softest_ground_share < 1 and g.compliance_ratio > 1
    json.dumps(g.to_dict())


def test_fit_gap_needs_a_measured_preset():
    with pytest.raises(ConfigError):
        fit_gap("fig12")
    assert fit_gap("fig13").scale_for_lower == pytest.approx(1.0, abs=0.05)
