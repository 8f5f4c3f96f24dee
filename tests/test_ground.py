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
from seislvl.report.published import as_printed, paper_value

#: Sect. 5.1.1's inputs of Eq. 17, as the report reads them from the one store of paper values.
NU = float(paper_value("poulos_davis.nu").value)
RADIUS_M = float(paper_value("poulos_davis.radius").value) / 100.0  # printed in cm
RHO = np.array(paper_value("poulos_davis.density").value)
SPEED = np.array(paper_value("poulos_davis.speed").value)
E_PAPER_PA = np.array(paper_value("poulos_davis.youngs_modulus").value) * 1e6  # printed in MPa


def test_ratio_is_the_papers_1548_for_3cm_and_nu_0p22():
    """Eq. 17: k_h / C = 12 (1 - nu)^2 / ((7 - 8 nu) a^2), "about 1548 rad/m^2" for a = 3 cm
    and nu = 0.22 (Sect. 5.1.1), within the printed precision."""
    ratio = paper_value("poulos_davis.ratio")
    assert ratio.agrees(stiffness_ratio(NU, radius_m=RADIUS_M))
    p = plate_stiffness(2e7, NU, radius_m=RADIUS_M)
    assert p.kh_n_m / p.c_n_m_rad == pytest.approx(stiffness_ratio(NU, radius_m=RADIUS_M))


def test_paper_E_range_comes_from_the_p_modulus_relation():
    """The paper's 13.8-35.3 MPa from rho 1300-1500 kg/m^3 and 110-164 m/s (Sect. 5.1.1)
    needs E = rho V^2 (1+nu)(1-2nu)/(1-nu); the shear-wave relation the paper's words name
    gives 2 (1 - nu) / (1 - 2 nu) = 2.79 times more, 38-98 MPa, which does not agree."""
    paper = paper_value("poulos_davis.youngs_modulus")
    e = youngs_modulus_from_p_modulus_relation(RHO, SPEED, NU) / 1e6
    assert paper.agrees(tuple(e))
    e_s = youngs_modulus_from_vs(RHO, SPEED, NU) / 1e6
    assert not paper.agrees(tuple(e_s))
    assert e_s / e == pytest.approx(2 * (1 - NU) / (1 - 2 * NU), rel=1e-12)


def test_paper_kh_and_c_ranges_as_the_report_compares_them():
    """Eq. 17 with E from the paper's density and wave speed (13.8-35.3 MPa, Sect. 5.1.1),
    a = 3 cm, nu = 0.22, as the report computes it: kh_g 8.1e5-2.1e6 N/m agrees with the
    printed 8e5-2e6.  C_g is 521-1337 N m/rad: the lower end agrees with 5e2, the upper differs
    from 1.4e3 by more than its printed precision (+-50), and the report marks the range
    "differs".  The reason it gives: the paper's own printed upper E, 35.3 MPa, gives a C_g
    (1335 N m/rad) that prints as 1.3e3, not 1.4e3 (a rounding in the paper)."""
    e = youngs_modulus_from_p_modulus_relation(RHO, SPEED, NU)
    p = plate_stiffness(e, NU, radius_m=RADIUS_M)
    assert paper_value("poulos_davis.kh_g").agrees(tuple(p.kh_n_m))
    c_paper = paper_value("poulos_davis.c_g")
    assert not c_paper.agrees(tuple(p.c_n_m_rad))
    (lo, hi), (tol_lo, tol_hi) = c_paper.value, c_paper.tolerance
    assert abs(p.c_n_m_rad[0] - lo) <= tol_lo
    assert abs(p.c_n_m_rad[1] - hi) > tol_hi
    from_printed_e = plate_stiffness(E_PAPER_PA[1], NU, radius_m=RADIUS_M).c_n_m_rad
    assert as_printed(float(from_printed_e), c_paper.printed_parts[1]) == "1.3e3"
    assert not c_paper.agrees((lo, float(from_printed_e)))


@pytest.mark.parametrize("nu", [0.0, 0.1, 0.22, 0.35, 0.49])
def test_inverse_round_trip(nu):
    p = plate_stiffness(3e7, nu, radius_m=0.025)
    m = moduli_from_plate(p.kh_n_m, p.c_n_m_rad, radius_m=0.025)
    assert m.nu == pytest.approx(nu, abs=1e-9)
    assert m.youngs_modulus_pa == pytest.approx(3e7, rel=1e-9)


def test_stiffnesses_are_the_rigid_disk_results_in_shear_modulus_form():
    """Cross-check of Eq. 17 (and of the vertical stiffness, which the paper does not print)
    against the rigid circular foundation on a half-space in its shear-modulus form
    (Poulos & Davis 1974; e.g. Richart, Hall & Woods 1970): vertical 4 G a / (1 - nu), sliding
    32 (1 - nu) G a / (7 - 8 nu), rocking 8 G a^3 / (3 (1 - nu)), with G = E / (2 (1 + nu))."""
    e, a = 3.0e7, 0.03
    for nu in (0.0, 0.22, 0.45):
        g = e / (2 * (1 + nu))
        p = plate_stiffness(e, nu, radius_m=a)
        assert p.kv_n_m == pytest.approx(4 * g * a / (1 - nu), rel=1e-12)
        assert p.kh_n_m == pytest.approx(32 * (1 - nu) * g * a / (7 - 8 * nu), rel=1e-12)
        assert p.c_n_m_rad == pytest.approx(8 * g * a**3 / (3 * (1 - nu)), rel=1e-12)


def test_stiffnesses_scale_as_an_elastic_half_space():
    """Dimensional analysis of a rigid disk on a linear half-space: every translational
    stiffness is E a times a function of nu, the rocking one E a^3 times one; rocking over
    vertical is then a pure geometric factor, 2 a^2 / 3, whatever E and nu."""
    base = plate_stiffness(1e7, 0.3, radius_m=0.02)
    twice_e = plate_stiffness(2e7, 0.3, radius_m=0.02)
    twice_a = plate_stiffness(1e7, 0.3, radius_m=0.04)
    for name in ("kh_n_m", "kv_n_m", "c_n_m_rad"):
        assert getattr(twice_e, name) == pytest.approx(2 * getattr(base, name), rel=1e-12)
    assert twice_a.kh_n_m == pytest.approx(2 * base.kh_n_m, rel=1e-12)
    assert twice_a.kv_n_m == pytest.approx(2 * base.kv_n_m, rel=1e-12)
    assert twice_a.c_n_m_rad == pytest.approx(8 * base.c_n_m_rad, rel=1e-12)
    for nu in (0.0, 0.25, 0.49):
        p = plate_stiffness(5e6, nu, radius_m=0.03)
        assert p.c_n_m_rad / p.kv_n_m == pytest.approx(2 * 0.03**2 / 3, rel=1e-12)


def test_inverse_without_solution():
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


def test_plate_stiffness_keeps_its_inputs_and_follows_the_result_protocol():
    """The stiffnesses carry E, nu and the radius that made them (Eq. 17), print one
    labelled line per number, give strict JSON and draw (the result protocol)."""
    import json

    import matplotlib.pyplot as plt

    from seislvl.canvas import Plot
    from seislvl.ground import foot_stiffness

    p = plate_stiffness(2e7, 0.22, radius_m=0.03)
    assert (p.youngs_modulus_pa, p.nu, p.radius_m, p.modulus_from) == (2e7, 0.22, 0.03, "given")
    d = json.loads(json.dumps(p.to_dict(), allow_nan=False))
    assert d["kh_over_c_rad_m2"] == pytest.approx(stiffness_ratio(0.22, radius_m=0.03), rel=1e-12)
    assert len(str(p).splitlines()) == len(d) and "[N m/rad]" in str(p)
    drawn = p.plot()
    assert isinstance(drawn, Plot) and len(drawn.lines) == 3
    plt.close(drawn.figure)
    many = plate_stiffness(np.array([1e7, 2e7, 4e7]), 0.22)
    assert json.loads(json.dumps(many.to_dict()))["kh_g_n_m"][2] == pytest.approx(
        4 * many.to_dict()["kh_g_n_m"][0], rel=1e-12
    )  # linear in E
    vs = foot_stiffness(density_kg_m3=1300.0, vs_m_s=110.0)
    assert vs.modulus_from == "vs" and "E_from_vs_pa" in vs.to_dict()
    assert vs.youngs_modulus_pa == pytest.approx(youngs_modulus_from_vs(1300.0, 110.0, 0.22))
    pm = foot_stiffness(density_kg_m3=1300.0, p_modulus_speed_m_s=110.0)
    assert pm.youngs_modulus_pa == pytest.approx(
        youngs_modulus_from_p_modulus_relation(1300.0, 110.0, 0.22)
    )
    for bad in (
        {},
        {"youngs_modulus_pa": 2e7, "density_kg_m3": 1300.0},
        {"density_kg_m3": 1300.0},
        {"density_kg_m3": 1300.0, "vs_m_s": 110.0, "p_modulus_speed_m_s": 110.0},
    ):
        with pytest.raises(ConfigError):
            foot_stiffness(**bad)
