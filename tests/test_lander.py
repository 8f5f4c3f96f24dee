"""The lander-sized instrument (seislvl.model.lander, seislvl.frequency.lander): on rigid
legs every spring is the ground's, so every mode scales as Vs (the trend of Murdoch et al.
2018: the lander's modes rise with the ground's stiffness); the decoupled vertical and yaw
modes against their closed forms; the sway and rocking pairs degenerate by symmetry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.frequency.lander import lander_modes, lander_on_ground
from seislvl.ground.foundation import FootGeometry, static_foot_stiffness
from seislvl.ground.impedance import HalfSpace
from seislvl.model.lander import DECK_RADIUS_M, FOOTPAD_RADIUS_M, MASS_KG


def test_every_mode_scales_as_vs():
    """Doubling Vs doubles every frequency (1e-9): the springs are all proportional to
    G = rho Vs^2 on rigid legs, and they rise monotonically with the ground's stiffness."""
    r = lander_modes([31.5, 63.0, 126.0])
    np.testing.assert_allclose(r.frequencies_hz[1] / r.frequencies_hz[0], 2.0, rtol=1e-9)
    np.testing.assert_allclose(r.frequencies_hz[2] / r.frequencies_hz[1], 2.0, rtol=1e-9)
    assert r.to_dict()["vs_m_s"] == [31.5, 63.0, 126.0] and "Vs" in str(r)
    assert r.plot().ax.get_ylabel() == "lander mode [Hz]"
    with pytest.raises(ConfigError, match="vs_m_s"):
        lander_modes([0.1])


def test_vertical_and_yaw_have_their_closed_forms():
    """The centre of gravity above the feet's centroid decouples the vertical mode,
    sqrt(3 kv / M), and the yaw, sqrt(3 kh R^2 / Jz) (no torsion spring at the footpads;
    each over 2 pi), to 1e-9; the two sway and the two rocking modes
    are degenerate pairs (threefold symmetry)."""
    vs = 63.0
    k = static_foot_stiffness(HalfSpace(1400.0, vs, 0.3), FootGeometry(FOOTPAD_RADIUS_M))
    m = lander_on_ground(vs)
    names = [m.dominant(j)[0] for j in range(6)]
    f = dict(zip(names, m.frequencies_hz, strict=True))
    jz = MASS_KG * DECK_RADIUS_M**2 / 2
    vertical = math.sqrt(3 * k["vertical"] / MASS_KG) / (2 * math.pi)
    yaw = math.sqrt(3 * k["horizontal"] * DECK_RADIUS_M**2 / jz) / (2 * math.pi)
    assert f["platform uz"] == pytest.approx(vertical, rel=1e-9)
    assert f["platform rz"] == pytest.approx(yaw, rel=1e-9)
    fr = m.frequencies_hz
    assert abs(fr[1] / fr[0] - 1) < 1e-9 and abs(fr[5] / fr[4] - 1) < 1e-9
