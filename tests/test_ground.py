"""Poulos & Davis (1974) plate stiffnesses, Eq. 17, and the paper's numbers (Sect. 5.1.1)."""

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.ground import (
    moduli_from_plate,
    plate_stiffness,
    stiffness_ratio,
    youngs_modulus_from_p_modulus_relation,
    youngs_modulus_from_vs,
)


def test_ratio_is_1548_for_3cm_and_nu_0p22():
    assert stiffness_ratio(0.22, radius_m=0.03) == pytest.approx(1548, abs=0.5)
    p = plate_stiffness(2e7, 0.22)
    assert p.kh_n_m / p.c_n_m_rad == pytest.approx(stiffness_ratio(0.22))


def test_paper_E_range_comes_from_the_p_modulus_relation():
    """13.8-35.3 MPa from rho 1300-1500 kg/m^3 and 110-164 m/s needs
    E = rho V^2 (1+nu)(1-2nu)/(1-nu); the shear-wave relation gives 38-98 MPa."""
    e = youngs_modulus_from_p_modulus_relation([1300, 1500], [110, 164], 0.22)
    assert e / 1e6 == pytest.approx([13.8, 35.3], abs=0.05)
    e_s = youngs_modulus_from_vs([1300, 1500], [110, 164], 0.22)
    assert e_s / 1e6 == pytest.approx([38.4, 98.4], abs=0.05)


def test_paper_kh_and_c_ranges():
    """With a = 3 cm and nu = 0.22: kh_g 8e5-2e6 N/m and C_g 5e2-1.4e3 N m/rad (printed to
    one or two digits)."""
    p = plate_stiffness(np.array([13.8e6, 35.3e6]), 0.22, radius_m=0.03)
    assert p.kh_n_m == pytest.approx([8e5, 2e6], rel=0.05)
    assert p.c_n_m_rad == pytest.approx([5e2, 1.4e3], rel=0.06)


@pytest.mark.parametrize("nu", [0.0, 0.1, 0.22, 0.35, 0.49])
def test_inverse_round_trip(nu):
    p = plate_stiffness(3e7, nu, radius_m=0.025)
    m = moduli_from_plate(p.kh_n_m, p.c_n_m_rad, radius_m=0.025)
    assert m.nu == pytest.approx(nu, abs=1e-9)
    assert m.youngs_modulus_pa == pytest.approx(3e7, rel=1e-9)


def test_vertical_stiffness_and_inverse_without_solution():
    p = plate_stiffness(1e7, 0.25, radius_m=0.03)
    assert p.kv_n_m == pytest.approx(2 * 1e7 * 0.03 / (1 - 0.25**2))
    with pytest.raises(ConfigError, match="no elastic half-space"):
        moduli_from_plate(3.15e5, 3.7e4)  # the Fig. 13 fit: ratio 0.008, far from 1-1.71


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"youngs_modulus_pa": -1, "nu": 0.2}, "youngs"),
        ({"youngs_modulus_pa": 1e7, "nu": 0.5}, "nu"),
        ({"youngs_modulus_pa": 1e7, "nu": np.nan}, "nu"),
    ],
)
def test_validation(kw, field):
    with pytest.raises(ConfigError, match=field):
        plate_stiffness(**kw)
