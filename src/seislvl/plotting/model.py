"""Figures of the model stage: modes, the validation ladder, mode shapes and parameter sweeps
(Figs. 10, 11, 12 and 16).

Every function takes result objects, draws on ``ax`` (or a new figure when ``ax`` is None) and
returns the Axes (or the Figure for multi-panel plots).  Nothing here computes physics.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

from seislvl.canvas import new_figure
from seislvl.model import SWEEP_PARAMETERS, LadderStep, LVLConfig, Modes, Sweep, lvl_bodies
from seislvl.plotting.common import new_axes

__all__ = [
    "MODE_KINDS",
    "ZERO_LABEL",
    "ZERO_MARKER",
    "mode_kind",
    "mode_legend_handles",
    "plot_ladder",
    "plot_mode_shape",
    "plot_modes",
    "plot_sweep",
]

#: Kinds of mode, each in its own colour: kind -> (what the mode's label holds, any of them;
#: the first kind that matches is the mode's), in legend order.
MODE_KINDS = {
    "platform horizontal translation": (
        ("horizontal translation", "translation X", "translation Y"),
        "tab:blue",
    ),
    "platform vertical translation": (("translation Z",), "tab:green"),
    "platform rocking": (("rocking",), "tab:purple"),
    "platform yaw": (("yaw",), "tab:brown"),
    "leg horizontal": (("horizontal",), "tab:orange"),
    "leg vertical": (("vertical",), "tab:gray"),
    "leg tilt": (("tilt",), "tab:olive"),
}
#: Colour of a mode whose label matches no kind.
OTHER_COLOUR = "k"
#: How a 0 Hz mode is drawn: on the bottom edge of the log axis, which cannot show 0 Hz.
ZERO_MARKER = {"marker": "v", "ms": 8, "mfc": "none", "mew": 1.4, "ls": ""}
#: Its legend entry.
ZERO_LABEL = "0 Hz mode (on the axis edge: off the log scale)"


def mode_kind(label: str) -> str | None:
    """The kind of a mode from its label.

    Parameters
    ----------
    label : str
        The mode's label (:attr:`seislvl.model.Modes.labels`).

    Returns
    -------
    str or None
        A key of :data:`MODE_KINDS`, or None when none matches.
    """
    for kind, (keys, _) in MODE_KINDS.items():
        if any(key in label for key in keys):
            return kind
    return None


def _colour(label: str) -> str:
    kind = mode_kind(label)
    return OTHER_COLOUR if kind is None else MODE_KINDS[kind][1]


def mode_legend_handles(labels: Sequence[str], zero: bool) -> list[Line2D]:
    """Legend entries for the kinds of the modes ``labels`` (in :data:`MODE_KINDS` order),
    and the 0 Hz marker when ``zero``.

    Parameters
    ----------
    labels : sequence of str
        The labels of the modes drawn.
    zero : bool
        Whether a 0 Hz mode is drawn (:data:`ZERO_MARKER`).

    Returns
    -------
    list of matplotlib.lines.Line2D
        Handles for ``legend(handles=...)``.
    """
    kinds = {mode_kind(lab) for lab in labels}
    handles = [
        Line2D([], [], marker="o", ls="", color=colour, label=kind)
        for kind, (_, colour) in MODE_KINDS.items()
        if kind in kinds
    ]
    if None in kinds:
        handles.append(Line2D([], [], marker="o", ls="", color=OTHER_COLOUR, label="other"))
    if zero:
        handles.append(Line2D([], [], color="k", label=ZERO_LABEL, **ZERO_MARKER))
    return handles


def plot_modes(
    modes: Modes, *, ax: Axes | None = None, title: str | None = None, legend: bool = True
) -> Axes:
    """Frequencies of all modes against mode number (Figs. 10 and 11a).

    A log axis cannot show 0 Hz: zero-frequency modes are drawn as open down-pointing
    triangles on the bottom edge of the axes (:data:`ZERO_MARKER`), whatever its limits,
    and the legend says so; an axes holding only such modes says that in its middle.

    Parameters
    ----------
    modes : Modes
        From :func:`seislvl.eigenmodes`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure when ``None``).
    title : str, optional
        Title of the axes.
    legend : bool
        Draw a legend of the kinds of mode shown (:func:`mode_legend_handles`).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = new_axes(ax)
    f = modes.frequencies_hz
    number = np.arange(1, f.size + 1)
    for k, (freq, label) in enumerate(zip(f, modes.labels, strict=True)):
        if freq > 0:
            ax.plot(number[k], freq, "o", color=_colour(label))
        else:  # x in data, y in axes coordinates: the bottom edge
            ax.plot(number[k], 0.0, color=_colour(label), transform=ax.get_xaxis_transform(),
                    clip_on=False, zorder=3, **ZERO_MARKER)  # fmt: skip
    ax.set_yscale("log")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlim(0.5, f.size + 0.5)
    if f.size and not np.any(f > 0):
        ax.text(0.5, 0.5, f"all {f.size} modes at 0 Hz", transform=ax.transAxes,
                ha="center", va="center", fontsize="small")  # fmt: skip
    ax.set_xlabel("mode number")
    ax.set_ylabel("frequency [Hz]")
    if legend:
        handles = mode_legend_handles(modes.labels, bool(np.any(f == 0)))
        ax.legend(handles=handles, fontsize="x-small", loc="upper left")
    if title:
        ax.set_title(title, fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def plot_ladder(steps: Sequence[LadderStep], *, fig: Figure | None = None) -> Figure:
    """The validation ladder of Fig. 10: one panel per step, on one frequency axis, with one
    legend for all panels beneath them (0 Hz modes on the bottom edge, :func:`plot_modes`).

    Parameters
    ----------
    steps : sequence of LadderStep
        From :func:`seislvl.model.validation_ladder`.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (a new one when ``None``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    if fig is None:
        fig = new_figure((11, 7.0))
    axes = fig.subplots(2, 3, sharey=True).ravel()
    for k, (ax, step) in enumerate(zip(axes, steps, strict=False)):
        plot_modes(step.modes, ax=ax, title=f"({step.key}) {step.description}", legend=False)
        if k % 3:
            ax.set_ylabel("")
    for ax in axes[len(steps) :]:
        ax.set_visible(False)
    labels = [lab for step in steps for lab in step.modes.labels]
    zero = any(np.any(step.modes.frequencies_hz == 0) for step in steps)
    fig.legend(handles=mode_legend_handles(labels, zero), loc="outside lower center",
               ncols=4, fontsize="small")  # fmt: skip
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
