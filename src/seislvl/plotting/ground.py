"""Figures of the ground inversion (Sect. 5.1, Fig. 21).

Every function draws on ``ax`` (or a new figure when ``ax`` is None) and returns the Axes.
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes

from seislvl.errors import ConfigError
from seislvl.plotting.common import new_axes

__all__ = ["plot_trade_off"]


def plot_trade_off(
    result: object,
    *,
    ax: Axes | None = None,
    published: dict[str, tuple[float, float]] | None = None,
    max_points: int = 20000,
) -> Axes:
    """Fig. 21: C_g against kh_g of the kept draws, coloured by chi2, with the fitted
    trade-off curve (Eq. 19) and optional published fits as markers.

    Parameters
    ----------
    result
        A :class:`seislvl.ground.MonteCarloResult` (shared parameters).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).
    published
        ``{label: (kh_g, C_g)}`` drawn as stars.
    max_points : int, default 20000
        Most kept draws drawn: those of lowest chi2.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = new_axes(ax, (6.0, 4.5))
    kh, cg, c2 = np.asarray(result.kh_g), np.asarray(result.c_g), np.asarray(result.chi2)
    if kh.ndim != 1:
        raise ConfigError("result", "per-foot parameters", "shared parameters (one per draw)")
    if kh.size == 0:
        ax.text(
            0.5,
            0.5,
            f"no draw kept (all chi2 above {result.keep_chi2:g})",
            ha="center",
            transform=ax.transAxes,
        )
        return ax
    order = np.argsort(-c2)[-max_points:]  # best on top
    sc = ax.scatter(
        kh[order],
        cg[order],
        c=c2[order],
        s=4,
        cmap="viridis_r",
        vmin=0,
        vmax=min(float(c2.max()), 20.0),
    )
    ax.figure.colorbar(sc, ax=ax, label="chi2")
    t = result.trade_off
    if t is not None:
        x = np.geomspace(max(kh.min(), 1.001 * t.a_n_m), kh.max(), 300)
        ax.plot(
            x,
            t.c_g(x),
            "r-",
            lw=1.5,
            label=f"A/kh + B/C = 1: A = {t.a_n_m:.3g} N/m, B = {t.b_n_m_rad:.3g} N m/rad",
        )
    for label, (k, c) in (published or {}).items():
        ax.plot(k, c, "*", ms=12, mec="k", mfc="orange", label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(cg.min() / 1.3, cg.max() * 1.3)
    ax.set_xlabel("kh_g [N/m]")
    ax.set_ylabel("C_g [N m/rad]")
    ax.legend(fontsize="x-small")
    return ax
