"""Bodies of the model: mass and inertia bookkeeping (Eqs. 11-13)."""

import dataclasses

import numpy as np
import pytest

from seislvl.model import (
    PRESETS,
    LVLConfig,
    constraint_matrix,
    dof_names,
    lvl_bodies,
    mass_matrix,
    stiffness_matrix,
)
from seislvl.model.modes import solve_modes


def _parallel(m, r):
    return m * (np.dot(r, r) * np.eye(3) - np.outer(r, r))


@pytest.mark.parametrize("name", ["fig13", "fig14", "mars-nominal"])
def test_total_mass_centre_and_inertia_are_recovered(name):
    c = PRESETS[name].config
    b = lvl_bodies(c)
    assert b.platform_mass_kg + b.leg_masses_kg.sum() == pytest.approx(c.total_mass_kg)
    # the assembly CoG is the origin
    moment = b.platform_mass_kg * b.platform_cg_m + (b.leg_masses_kg[:, None] * b.leg_cg_m).sum(0)
    assert np.allclose(moment, 0.0, atol=1e-15)
    total = b.platform_inertia_kg_m2 + _parallel(b.platform_mass_kg, b.platform_cg_m)
    for i in range(3):
        m, L = b.leg_masses_kg[i], c.leg_lengths_m[i]
        r = c.leg_tube_radius_m
        j = np.diag([m * (3 * r**2 + L**2) / 12] * 2 + [m * r**2 / 2])
        total = total + j + _parallel(m, b.leg_cg_m[i])
    assert np.allclose(total, c.inertia_matrix, atol=1e-15)


def test_geometry_of_spring_points():
    c = LVLConfig(leg_lengths_m=(0.08, 0.1, 0.12), cg_height_m=0.04)
    b = lvl_bodies(c)
    assert np.allclose(b.attachment_m[:, 2], -0.04)
    assert np.allclose(b.foot_m[:, 2], -0.04 - np.array(c.leg_lengths_m))
    assert np.allclose(np.hypot(b.foot_m[:, 0], b.foot_m[:, 1]), 0.125)
    assert np.allclose(b.leg_cg_m, 0.5 * (b.attachment_m + b.foot_m))


def test_leg_inertia_convention_hardly_matters():
    """Eq. 13 prints 2/3 m H^2 for the leg's own inertia; with H = L that is 8 times the
    centre-of-cylinder value used here.  Swapping it in moves the two horizontal platform modes
    by less than 0.1 % (legs weigh 52-98 g against 9 kg)."""
    c = PRESETS["fig13"].config
    base = solve_modes(mass_matrix(c), stiffness_matrix(c), constraint_matrix(c), names=dof_names())
    m = mass_matrix(c)
    b = lvl_bodies(c)
    for i in range(3):
        s = 6 + 5 * i
        paper = 2.0 / 3.0 * b.leg_masses_kg[i] * c.leg_lengths_m[i] ** 2
        m[s + 3, s + 3] = m[s + 4, s + 4] = paper
    alt = solve_modes(m, stiffness_matrix(c), constraint_matrix(c), names=dof_names())
    rel = np.abs(alt.horizontal_frequencies_hz / base.horizontal_frequencies_hz - 1)
    assert np.all(rel < 1e-3)


def test_bodies_cached_and_read_only():
    c = LVLConfig()
    assert lvl_bodies(c) is lvl_bodies(c)
    with pytest.raises(ValueError):
        lvl_bodies(c).platform_inertia_kg_m2[0, 0] = 1.0
    d = dataclasses.replace(c, leg_lengths_m=(0.1, 0.1, 0.1))
    assert lvl_bodies(d) is not lvl_bodies(c)
