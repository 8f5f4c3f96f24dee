"""Figures of the model stage: modes, the validation ladder, mode shapes and parameter sweeps
(Figs. 10, 11, 12 and 16).

Every function takes result objects, draws on ``ax`` (or a new figure when ``ax`` is None) and
returns the Axes (or the Figure for multi-panel plots).  Nothing here computes physics.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from seislvl.canvas import new_figure
from seislvl.model import SWEEP_PARAMETERS, LadderStep, LVLConfig, Modes, Sweep, lvl_bodies
from seislvl.plotting.common import new_axes

__all__ = ["plot_ladder", "plot_mode_shape", "plot_modes", "plot_sweep"]

#: Colour of each kind of mode (matched as a substring of the mode's label).
_KIND_COLOURS = {
    "horizontal translation": "tab:blue",
    "translation X": "tab:blue",
    "translation Y": "tab:orange",
    "translation Z": "tab:green",
    "rocking": "tab:purple",
    "yaw": "tab:brown",
    "leg": "tab:gray",
}


def _colour(label: str) -> str:
    for key, colour in _KIND_COLOURS.items():
        if key in label:
            return colour
    return _KIND_COLOURS["leg"]


def plot_modes(modes: Modes, *, ax: Axes | None = None, title: str | None = None) -> Axes:
    """Frequencies of all modes against mode number (Figs. 10 and 11a).

    Zero-frequency modes are drawn at the bottom of the log axis as open markers.

    Parameters
    ----------
    modes : Modes
        From :func:`seislvl.eigenmodes`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).
    title : str, optional
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = new_axes(ax)
    f = modes.frequencies_hz
    number = np.arange(1, f.size + 1)
    positive = f[f > 0]
    floor = positive.min() / 3 if positive.size else 1.0
    for k, (freq, label) in enumerate(zip(f, modes.labels, strict=True)):
        if freq > 0:
            ax.plot(number[k], freq, "o", color=_colour(label))
        else:
            ax.plot(number[k], floor, "o", mfc="none", color=_colour(label))
    ax.set_yscale("log")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    if np.any(f == 0):
        ax.text(0.02, 0.02, "open markers: 0 Hz", transform=ax.transAxes, fontsize="x-small")
    ax.set_xlabel("mode number")
    ax.set_ylabel("frequency [Hz]")
    handles = [
        plt.Line2D([], [], marker="o", ls="", color=c, label=k) for k, c in _KIND_COLOURS.items()
    ]
    ax.legend(handles=handles, fontsize="x-small", loc="lower right")
    if title:
        ax.set_title(title, fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def plot_ladder(steps: Sequence[LadderStep], *, fig: Figure | None = None) -> Figure:
    """The validation ladder of Fig. 10: one panel per step."""
    if fig is None:
        fig = new_figure((11, 6.5))
    axes = fig.subplots(2, 3).ravel()
    for ax, step in zip(axes, steps, strict=False):
        plot_modes(step.modes, ax=ax, title=f"({step.key}) {step.description}")
    return fig


def plot_mode_shape(config: LVLConfig, modes: Modes, index: int, *, ax: Axes | None = None) -> Axes:
    """Top view of one mode: horizontal motion of the platform and leg centres (Fig. 11b-c).

    Arrows start at each body's centre of gravity; lengths are scaled to the plot.

    Parameters
    ----------
    config : LVLConfig
        The configuration the modes are of (body positions).
    modes : Modes
        From :func:`seislvl.eigenmodes`.
    index : int
        The mode, 0-based in ``modes``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = new_axes(ax, (5.0, 5.0))
    b = lvl_bodies(config)
    names = modes.dof_names
    phi = modes.shapes[:, index]
    points = {"platform": b.platform_cg_m}
    points.update({f"leg{i + 1}": b.leg_cg_m[i] for i in range(3)})
    vectors = {}
    for body in points:
        ux = phi[names.index(f"{body} ux")] if f"{body} ux" in names else 0.0
        uy = phi[names.index(f"{body} uy")] if f"{body} uy" in names else 0.0
        vectors[body] = np.array([ux, uy])
    scale = max(np.linalg.norm(v) for v in vectors.values()) or 1.0
    length = 0.6 * config.leg_circle_radius_m
    theta = np.linspace(0, 2 * np.pi, 200)
    r = config.leg_circle_radius_m
    ax.plot(r * np.cos(theta), r * np.sin(theta), color="0.7", lw=1)
    for body, p in points.items():
        v = vectors[body] / scale * length
        colour = "tab:red" if body == "platform" else "tab:blue"
        ax.plot(p[0], p[1], "o", color=colour)
        ax.annotate(body, p[:2], textcoords="offset points", xytext=(4, 4), fontsize="small")
        if np.linalg.norm(v) > 1e-3 * length:
            ax.arrow(p[0], p[1], v[0], v[1], color=colour, width=0.002, length_includes_head=True)
    ax.set_aspect("equal")
    lim = 1.8 * r
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    f = modes.frequencies_hz[index]
    ax.set_title(f"mode {index + 1}: {f:.2f} Hz, {modes.labels[index]}", fontsize="small")
    return ax


def plot_sweep(
    result: Sweep,
    *,
    ax: Axes | None = None,
    all_modes_below_hz: float | None = 100.0,
    measured_hz: Sequence[float] | None = None,
) -> Axes:
    """Horizontal-mode frequencies against the swept parameter (Figs. 12 and 16).

    Parameters
    ----------
    result
        A :class:`seislvl.model.sweeps.Sweep`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).
    all_modes_below_hz
        Also draw, faintly, every other mode below this frequency (None: none).
    measured_hz
        Optional measured frequencies drawn as horizontal lines.
    """
    ax = new_axes(ax)
    x = result.values
    if all_modes_below_hz is not None:
        f = np.where(result.frequencies_hz < all_modes_below_hz, result.frequencies_hz, np.nan)
        ax.plot(x, f, color="0.8", lw=0.8, zorder=1)
    # a branch switch (Sweep.branch_switch) is drawn as a gap, never joined by a line
    cut = np.flatnonzero(result.branch_switch) + 1
    xs = np.insert(np.asarray(x, dtype=float), cut, np.nan)
    h = np.insert(result.horizontal_frequencies_hz, cut, np.nan, axis=0)
    ax.plot(xs, h[:, 0], "-", color="tab:blue", label="horizontal resonance 1")
    ax.plot(xs, h[:, 1], "--", color="tab:red", label="horizontal resonance 2")
    for k in cut:
        ax.axvline(
            np.sqrt(x[k - 1] * x[k])
            if SWEEP_PARAMETERS[result.parameter][3]
            else 0.5 * (x[k - 1] + x[k]),
            color="0.4",
            ls=":",
            lw=1,
        )
    if cut.size:
        ax.text(
            0.02,
            0.02,
            "dotted: the pair passes to another branch (veering)",
            transform=ax.transAxes,
            fontsize="x-small",
            color="0.3",
        )
    for f in measured_hz or ():
        ax.axhline(f, color="k", ls=":", lw=1)
    if SWEEP_PARAMETERS[result.parameter][3]:  # stiffnesses: logarithmic grid
        ax.set_xscale("log")
    ax.set_xlabel(f"{result.parameter} [{result.unit}]")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    return ax
