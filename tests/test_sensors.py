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


def test_vbb_rotation_terms_of_eq31():
    """The inertial term kappa D is constant, the gravity term falls as 1/f^2; at 10 Hz and
    c = 150 m/s the inertial term is about 2 % of the acceleration (Appendix)."""
    on, off = default_layout(), dataclasses.replace(default_layout(), rotation_sensitivity=False)
    f = np.array([1.0, 10.0, 100.0])
    d = transfer_matrix(on, f) - transfer_matrix(off, f)
    u = on.sensors[0]
    inertial = u.inertia_ratio * u.arm_m * u.pivot
    gravity = 3.721 * math.cos(math.radians(30)) / (2 * np.pi * f) ** 2
    for j in range(3):
        assert np.allclose(d[0, 3 + j], inertial[j] + gravity * u.pivot[j], atol=1e-15)
    assert np.allclose(d[3:], 0.0)
    omega, c = 2 * np.pi * 10, 150.0
    ratio = u.arm_m * omega / (c * math.sin(math.radians(30)))
    assert ratio == pytest.approx(0.02, abs=0.002)
    with pytest.raises(ConfigError):
        transfer_matrix(on, [0.0])
    assert transfer_matrix(dataclasses.replace(on, gravity_m_s2=0.0), [0.0]).shape == (6, 6, 1)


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
