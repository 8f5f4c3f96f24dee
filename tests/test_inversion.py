"""What the inversions share (Sect. 5.1.2): the misfit of Eq. 18, the priors and the trade-off
curve of Eq. 19."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.ground import Priors, TradeOff, chi2, direction_chi2, fit_trade_off
from seislvl.model import Result


def test_chi2_is_eq18_over_both_frequencies():
    model = np.array([[45.0, 46.0], [46.0, 45.0]])
    assert chi2(model, (45.3, 45.7), 0.3) == pytest.approx([2.0, 2.0])


def test_fit_trade_off_recovers_exact_curve():
    kh = np.geomspace(4e5, 1e7, 50)
    a, b = 3e5, 1800.0
    cg = b / (1 - a / kh)
    t = fit_trade_off(kh, cg)
    assert t.a_n_m == pytest.approx(a, rel=1e-9) and t.b_n_m_rad == pytest.approx(b, rel=1e-9)
    with pytest.raises(ConfigError):
        fit_trade_off(kh[:2], cg[:2])


def test_direction_chi2_takes_axes_modulo_180():
    assert direction_chi2(np.array([[179.0, 10.0]]), (1.0, 190.0), 1.0) == pytest.approx([4.0])


def test_priors_are_checked():
    with pytest.raises(ConfigError, match="prior"):
        Priors(kh_g=(1e6, 1e5))
    assert Priors(kv_g=(1e5, 1e8)).kv_g == (1e5, 1e8)


def test_trade_off_follows_the_result_protocol():
    t = TradeOff(3e5, 1800.0, 1e3, 20.0, 50)
    assert isinstance(t, Result)
    d = t.to_dict()
    assert d == {"A_n_m": 3e5, "A_err": 1e3, "B_n_m_rad": 1800.0, "B_err": 20.0, "n_points": 50}
    assert str(t) == t.format_text() and "A = 3e+05 +- 1e+03 N/m" in str(t)
    ax = t.plot().ax
    (line,) = ax.get_lines()
    kh, cg = line.get_data()
    assert np.allclose(t.residual(kh, cg), 0.0, atol=1e-12)
    plt.close(ax.figure)


def test_direction_chi2_of_a_degenerate_pair_takes_the_nearest_perpendicular_axes():
    """A degenerate pair has no direction (NaN): any two perpendicular axes are its modes, so
    its chi2 is that of the perpendicular pair nearest the data, e^2 / (2 sigma^2) with
    e = d1 - (d2 - 90) folded into [-90, 90): 0 for perpendicular data, whatever their
    azimuth."""
    model = np.array([[np.nan, np.nan], [10.0, 100.0]])
    assert direction_chi2(model, [33.0, 123.0], 5.0) == pytest.approx([0.0, 2 * 23**2 / 25])
    e = (20.0 - (150.0 - 90.0) + 90.0) % 180.0 - 90.0  # -40
    assert direction_chi2(model[:1], [20.0, 150.0], 4.0)[0] == pytest.approx(e**2 / 32)
