"""21-DOF mass and stiffness matrices (Eqs. 1-10): structure, linearity, rigid links."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.model import (
    DOF_NAMES,
    N_DOF,
    PRESETS,
    LVLConfig,
    constraint_matrix,
    eigenmodes,
    ground_stiffness_basis,
    lvl_bodies,
    mass_matrix,
    stiffness_matrix,
)
from seislvl.model.matrices import structural_stiffness


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_mass_spd_and_stiffness_psd(name):
    c = PRESETS[name].config
    m, k = mass_matrix(c), stiffness_matrix(c)
    assert m.shape == k.shape == (21, 21)
    assert np.array_equal(m, m.T)
    assert np.allclose(k, k.T, rtol=0, atol=1e-9 * np.abs(k).max())
    assert np.linalg.eigvalsh(m).min() > 0
    assert np.linalg.eigvalsh(k).min() > -1e-9 * np.abs(k).max()


def test_translation_only_is_12_dof():
    c = LVLConfig()
    assert mass_matrix(c, rotations=False).shape == (12, 12)
    assert stiffness_matrix(c, rotations=False).shape == (12, 12)
    assert len(DOF_NAMES) == N_DOF == 21


def test_ground_part_is_linear_in_each_foot_parameter():
    c = LVLConfig(kv_g=(1e6, 2e6, 3e6), kh_g=(1e5, 2e5, 4e5), c_g=(1e3, 5e3, 7e4))
    g = ground_stiffness_basis(c)
    assert g.shape == (3, 3, 21, 21)
    params = np.array([c.kv_g, c.kh_g, c.c_g]).T  # (foot, parameter)
    expected = structural_stiffness(c) + np.einsum("fp,fpij->ij", params, g)
    assert np.allclose(stiffness_matrix(c), expected, rtol=1e-13, atol=1e-6)
    # the basis depends only on geometry, not on the ground values
    d = dataclasses.replace(c, kh_g=9e5)
    assert np.array_equal(ground_stiffness_basis(d), g)


def test_ground_torque_acts_on_leg_tilts_only():
    """Eq. 10: C_g resists each leg's tilt perpendicular to the vertical."""
    g = ground_stiffness_basis(LVLConfig())
    for foot in range(3):
        s = 6 + 5 * foot
        nz = np.argwhere(g[foot, 2] != 0)
        assert {tuple(x) for x in nz} == {(s + 3, s + 3), (s + 4, s + 4)}


def _rigid_motion(c, translation, rotation):
    """Generalised coordinates of a rigid motion of the whole assembly."""
    b = lvl_bodies(c)
    t, w = np.asarray(translation, float), np.asarray(rotation, float)
    q = np.zeros(21)
    q[0:3] = t + np.cross(w, b.platform_cg_m)
    q[3:6] = w
    for i in range(3):
        s = 6 + 5 * i
        q[s : s + 3] = t + np.cross(w, b.leg_cg_m[i])
        q[s + 3 : s + 5] = w[:2]
    return q


@pytest.mark.parametrize(
    ("translation", "rotation"),
    [
        ((1, 0, 0), (0, 0, 0)),
        ((0, 1, 0), (0, 0, 0)),
        ((0, 0, 1), (0, 0, 0)),
        ((0, 0, 0), (1, 0, 0)),
        ((0, 0, 0), (0, 1, 0)),
        ((0, 0, 0), (0, 0, 1)),
    ],
)
def test_rigid_motions_strain_no_platform_leg_spring(translation, rotation):
    """Structural springs (Eq. 7) store no energy under a rigid motion of the assembly: the leg
    axes are vertical, so a yaw moves the attachment points of platform and leg alike even
    though the legs cannot spin."""
    c = LVLConfig(leg_lengths_m=(0.08, 0.1, 0.13), kr_p=(1e3, 2e3, 5e3))
    q = _rigid_motion(c, translation, rotation)
    k = structural_stiffness(c)
    assert np.abs(k @ q).max() < 1e-9 * np.abs(k).max()


def test_horizontal_ground_springs_resist_translation():
    c = LVLConfig()
    q = _rigid_motion(c, (1, 0, 0), (0, 0, 0))
    g = ground_stiffness_basis(c)
    assert q @ g[:, 1].sum(0) @ q == pytest.approx(3.0)  # three unit springs, unit displacement
    assert q @ g[:, 0].sum(0) @ q == pytest.approx(0.0, abs=1e-15)


def test_infinite_stiffness_is_a_constraint_not_a_number():
    c = LVLConfig(kv_p=math.inf, kh_g=math.inf)
    k = stiffness_matrix(c)
    assert np.all(np.isfinite(k))
    cons = constraint_matrix(c)
    assert cons.shape == (3 + 6, 21)
    assert constraint_matrix(LVLConfig()).shape == (0, 21)
    assert len(eigenmodes(c)) == 21 - 9


@pytest.mark.parametrize("field", ["kv_p", "kh_p", "kr_p", "kv_g", "kh_g", "c_g"])
def test_rigid_link_is_the_limit_of_stiff_springs(field):
    """A rigid link equals the limit of ever stiffer springs for the low modes."""
    c = PRESETS["fig13"].config
    rigid = eigenmodes(dataclasses.replace(c, **{field: math.inf})).frequencies_hz[:6]
    stiff = eigenmodes(dataclasses.replace(c, **{field: 1e11})).frequencies_hz[:6]
    assert np.allclose(stiff, rigid, rtol=1e-4)
