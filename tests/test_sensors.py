"""The transfer matrix of Eq. 22 (with Eq. 31), the sensor chain and the lever arms."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency import (
    condition_number,
    default_layout,
    recover_motion,
    sensor_response,
    transfer_matrix,
)

F = np.array([0.5, 5.0, 20.0, 45.0])


def test_rigid_motion_recovered_to_machine_precision():
    t = transfer_matrix(default_layout(), F)
    rng = np.random.default_rng(1)
    x = rng.normal(size=(6, F.size)) + 1j * rng.normal(size=(6, F.size))
    y = np.einsum("sjf,jf->sf", t, x)
    assert np.abs(recover_motion(t, y) - x).max() < 1e-10 * np.abs(x).max()
    y3 = np.einsum("sjf,jif->sif", t, x[:, None, :].repeat(2, axis=1))
    assert recover_motion(t, y3).shape == (6, 2, F.size)


def test_pure_translation_reads_the_axis_projection():
    lay = dataclasses.replace(default_layout(), rotation_sensitivity=False)
    t = transfer_matrix(lay, F)
    for k, s in enumerate(lay.sensors):
        assert np.allclose(t[k, :3, 0], s.axis)
        assert np.allclose(t[k, 3:, 0], np.cross(s.position_m, s.axis))


#: The VBB pendulum of the Appendix (below Eq. 31): J about the pivot, mobile mass m, pivot
#: to centre of gravity D.
VBB_J_KG_M2, VBB_M_KG, VBB_D_M = 2.56e-4, 0.190, 0.0256


def _about_line(axis, point):
    """Rigid-body input (a at the CoG, alpha) of a unit angular acceleration about the line
    through ``point`` along ``axis``: every point x accelerates by alpha x (x - point)."""
    alpha = np.asarray(axis, dtype=float)
    return np.concatenate([np.cross(alpha, -np.asarray(point, dtype=float)), alpha])


def test_vbb_rotation_response_is_that_of_a_physical_pendulum():
    """Eq. 31's inertial terms against the mechanics of a rigid pendulum (Appendix), gravity
    off: turned about its own pivot line a pendulum reads J / (m D) per unit angular
    acceleration (52.6 mm from the Appendix's J, m and D); turned about the parallel line
    through its centre of percussion, J / (m D) from the pivot along the arm, it reads
    nothing; about the line through its centre of gravity, only the non-point term
    (J - m D^2) / (m D) remains.  A point mass at the centre of gravity (Eq. 31's terms off)
    reads the acceleration of its position only: D, D - J / (m D) and 0."""
    j, m, d = VBB_J_KG_M2, VBB_M_KG, VBB_D_M
    on = dataclasses.replace(default_layout(), gravity_m_s2=0.0)
    off = dataclasses.replace(on, rotation_sensitivity=False)
    t_on, t_off = transfer_matrix(on, [10.0])[..., 0], transfer_matrix(off, [10.0])[..., 0]
    vbbs = [k for k, s in enumerate(on.sensors) if s.is_pendulum]
    assert len(vbbs) == 3
    for k in vbbs:
        s = on.sensors[k]
        g_point = np.array(s.position_m)
        pivot_point = g_point - s.arm_m * s.arm
        percussion = pivot_point + j / (m * d) * s.arm
        cases = ((pivot_point, j / (m * d), d), (percussion, 0.0, d - j / (m * d)),
                 (g_point, (j - m * d * d) / (m * d), 0.0))  # fmt: skip
        for point, pendulum, point_mass in cases:
            x = _about_line(s.pivot, point)
            assert t_on[k] @ x == pytest.approx(pendulum, abs=1e-12)
            assert t_off[k] @ x == pytest.approx(point_mass, abs=1e-12)
    assert np.allclose(t_on[3:], t_off[3:])  # the SPs have no rotation sensitivity (Table 3)


def test_vbb_gravity_term_is_the_tilt_of_gravity_on_the_axis():
    """Eq. 31's last term, -g0 cos(alpha) Omega_F, computed another way: a tilt theta about
    any horizontal axis turns the sensing axis n, and the specific force along it changes by
    g up . (R(theta) n - n), found here by turning n with SciPy; a harmonic tilt is
    theta = -alpha / omega^2, so the term falls as 1/f^2 (VBB rows only, as in the
    Appendix)."""
    from scipy.spatial.transform import Rotation

    lay = default_layout()
    g = lay.gravity_m_s2
    f = np.array([1.0, 10.0, 100.0])
    diff = transfer_matrix(lay, f) - transfer_matrix(dataclasses.replace(lay, gravity_m_s2=0.0), f)
    up = np.array([0.0, 0.0, 1.0])
    h = 1e-6
    for k, s in enumerate(lay.sensors):
        if not s.is_pendulum:
            assert np.all(diff[k] == 0.0)
            continue
        n = np.array(s.axis)
        for j, e in enumerate(np.eye(3)):
            turned = [Rotation.from_rotvec(sign * h * e).apply(n) for sign in (1, -1)]
            dg = g * up @ (turned[0] - turned[1]) / (2 * h)  # per radian of tilt
            expected = -dg / (2 * np.pi * f) ** 2
            assert diff[k, 3 + j] == pytest.approx(expected, abs=1e-9 * g)
        assert np.all(diff[k, :3] == 0.0)


def test_vbb_rotation_terms_are_the_papers_numbers():
    """Appendix: "(J - mD^2)/(mD^2) is about 1.06" from J = 2.56e-4 kg m^2, D = 0.0256 m,
    m = 190 g; "the ratio of the second term to acceleration is D omega / (c sin alpha) = 2 %
    for 10 Hz and c = 150 m/s": the VBB rows' inertial term, for a plane wave whose
    rotation rate is a_z / c about the pendulum's pivot (angular acceleration omega a_z / c),
    against their reading of a_z (sin alpha, the axis 30 deg above horizontal)."""
    j, m, d = VBB_J_KG_M2, VBB_M_KG, VBB_D_M
    on = dataclasses.replace(default_layout(), gravity_m_s2=0.0)
    off = dataclasses.replace(on, rotation_sensitivity=False)
    omega, c = 2 * np.pi * 10.0, 150.0
    t_on, t_off = transfer_matrix(on, [10.0])[..., 0], transfer_matrix(off, [10.0])[..., 0]
    for k, s in enumerate(on.sensors):
        if not s.is_pendulum:
            continue
        assert s.inertia_ratio == pytest.approx((j - m * d * d) / (m * d * d), rel=1e-12)
        assert round(s.inertia_ratio, 2) == 1.06
        inertial = (t_on[k] - t_off[k])[3:] @ s.pivot * omega / c
        reading_of_az = t_on[k, 2]
        assert reading_of_az == pytest.approx(math.sin(math.radians(30)), abs=0.01)
        assert round(100 * abs(inertial / reading_of_az)) == 2  # "2 %", one digit
    with pytest.raises(ConfigError):
        transfer_matrix(default_layout(), [0.0])
    assert transfer_matrix(on, [0.0]).shape == (6, 6, 1)


def test_sensor_chain_low_frequency_and_resonance(fig13):
    """Rigid ground motion along a sensor axis reads 1 at low frequency; the horizontal
    sensors see the resonance."""
    lay = default_layout()
    r = sensor_response(fig13, [0.05, 44.77], layout=lay)
    for k, s in enumerate(lay.sensors):
        assert r.values[k, :, 0] @ np.array(s.axis) == pytest.approx(1.0, abs=1e-4)
    assert r.gain[4, 0, 1] > 10  # SP2 along X at the resonance
    assert r.gain[3, 2, 1] < 2  # SP1 (vertical) sees no horizontal resonance vertically


def test_lever_arms_of_the_default_layout():
    """The default layout (issue of the paper's unstated layout): the transverse (Y) rotation
    is sensed with a lever arm of 2.4 mm only, X 82 mm and Z 68 mm; cond(T) ~ 670 at 15 Hz.
    The VBB's Eq. 31 term (1.06 x 25.6 mm) nearly cancels the 31 mm of its own r x n."""
    from seislvl.frequency import rotation_lever_arms

    lay = default_layout()
    arms = rotation_lever_arms(lay) * 1e3
    assert arms == pytest.approx([81.8, 2.41, 67.7], abs=0.1)
    assert 600 < condition_number(transfer_matrix(lay, [15.0]))[0] < 750
    vbb = lay.sensors[0]
    assert vbb.percussion_distance_m == pytest.approx(0.0526, abs=2e-4)


def test_layout_variants_scale_as_one_over_the_lever_arm(fig13):
    """Rotation error x lever arm about the transverse axis is about the same (~2 mm) for
    every non-singular variant, across a factor of 15 in lever arm: the error comes from the
    sensor-output errors of Table 3 divided by the lever arm."""
    from seislvl.rotation import hp3_wavefield, layout_sensitivity

    rows = layout_sensitivity(fig13, hp3_wavefield(), draws=12)
    ok = [r for r in rows if not r["singular"]]
    assert {r["variant"] for r in rows if r["singular"]} == {"vertical SP by leg 1"}
    products = [r["rotation_error"]["10-20 Hz"] * r["lever_arm_mm"][1] for r in ok]
    arms = [r["lever_arm_mm"][1] for r in ok]
    assert max(arms) / min(arms) > 10
    assert max(products) / min(products) < 2.0
    assert 1.0 < np.median(products) < 3.5  # mm
