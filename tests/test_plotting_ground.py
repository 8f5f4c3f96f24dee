"""Figure of the ground inversion (Fig. 21): the C_g / kh_g trade-off of the kept draws."""

from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.plotting import plot_trade_off


def _result(kh, cg, chi2):
    return SimpleNamespace(kh_g=kh, c_g=cg, chi2=chi2, trade_off=None, keep_chi2=50.0)


def test_plot_trade_off_draws_the_kept_draws_with_published_fits():
    rng = np.random.default_rng(0)
    kh = 10 ** rng.uniform(5, 7, 50)
    res = _result(kh, 10 ** rng.uniform(3, 5, 50), rng.uniform(0, 5, 50))
    ax = plot_trade_off(res, published={"paper": (1e6, 1e4)})
    assert len(ax.collections) == 1 and len(ax.lines) == 1
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    plt.close("all")


def test_plot_trade_off_without_draws_says_so_and_refuses_per_foot_results():
    ax = plot_trade_off(_result(np.array([]), np.array([]), np.array([])))
    assert "no draw kept" in ax.texts[0].get_text()
    plt.close(ax.figure)
    with pytest.raises(ConfigError, match="shared"):
        plot_trade_off(_result(np.ones((4, 3)), np.ones((4, 3)), np.ones(4)))
