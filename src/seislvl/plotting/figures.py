"""Figures in the style of the paper (Figs. 10, 11, 12 and 16).

Every function takes result objects, draws on ``ax`` (or a new figure when ``ax`` is None) and
returns the Axes (or the Figure for multi-panel plots).  Nothing here computes physics.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from seislvl.frequency import TransferFunction
from seislvl.model import SWEEP_PARAMETERS, LadderStep, LVLConfig, Modes, Sweep, lvl_bodies

__all__ = [
    "plot_calibration_spectra",
    "plot_calibration_traces",
    "plot_condition_number",
    "plot_horizontal_psd",
    "plot_ladder",
    "plot_layout_sensitivity",
    "plot_mode_shape",
    "plot_modes",
    "plot_phase_velocity_histograms",
    "plot_relative_transfer",
    "plot_rotation_fit",
    "plot_sweep",
    "plot_track",
    "plot_trade_off",
    "plot_transfer_gain",
]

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


def _new_ax(ax: Axes | None, figsize: tuple[float, float] = (6.0, 4.0)) -> Axes:
    if ax is None:
        _, ax = plt.subplots(figsize=figsize, layout="constrained")
    return ax


def plot_modes(modes: Modes, *, ax: Axes | None = None, title: str | None = None) -> Axes:
    """Frequencies of all modes against mode number (Figs. 10 and 11a).

    Zero-frequency modes are drawn at the bottom of the log axis as open markers.
    """
    ax = _new_ax(ax)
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
        fig = plt.figure(figsize=(11, 6.5), layout="constrained")
    axes = fig.subplots(2, 3).ravel()
    for ax, step in zip(axes, steps, strict=False):
        plot_modes(step.modes, ax=ax, title=f"({step.key}) {step.description}")
    return fig


def plot_mode_shape(config: LVLConfig, modes: Modes, index: int, *, ax: Axes | None = None) -> Axes:
    """Top view of one mode: horizontal motion of the platform and leg centres (Fig. 11b-c).

    Arrows start at each body's centre of gravity; lengths are scaled to the plot.
    """
    ax = _new_ax(ax, (5.0, 5.0))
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
    all_modes_below_hz
        Also draw, faintly, every other mode below this frequency (None: none).
    measured_hz
        Optional measured frequencies drawn as horizontal lines.
    """
    ax = _new_ax(ax)
    x = result.values
    if all_modes_below_hz is not None:
        f = np.where(result.frequencies_hz < all_modes_below_hz, result.frequencies_hz, np.nan)
        ax.plot(x, f, color="0.8", lw=0.8, zorder=1)
    # a branch switch (Sweep.branch_switch) is drawn as a gap, never joined by a line
    cut = np.flatnonzero(result.branch_switch) + 1
    xs = np.insert(np.asarray(x, dtype=float), cut, np.nan)
    h = np.insert(result.horizontal_hz, cut, np.nan, axis=0)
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


def plot_transfer_gain(
    tf: TransferFunction,
    pairs: Sequence[tuple[str, str]],
    *,
    ax: Axes | None = None,
    measured: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    offset_decades: float = 0.0,
    title: str | None = None,
) -> Axes:
    """Gain of selected (output, input) pairs against frequency (Figs. 13-15).

    Parameters
    ----------
    tf
        A :class:`seislvl.frequency.transfer.TransferFunction`.
    pairs
        ``(output name, input name)`` to draw, e.g. ``[("platform x", "ground x")]``.
    measured
        Optional measured curves keyed by output name: ``(freq_hz, gain)``, drawn in blue
        beneath the model (red), as in the paper.
    offset_decades
        Shift each successive curve down by this many decades (the paper separates the x and
        y curves this way); 0 draws them on top of each other.
    """
    ax = _new_ax(ax)
    for k, (out, inp) in enumerate(pairs):
        scale = 10.0 ** (-offset_decades * k)
        if measured and out in measured:
            f_m, g_m = measured[out]
            ax.loglog(f_m, np.asarray(g_m) * scale, color="tab:blue", lw=1, label=f"measured {out}")
        ax.loglog(
            tf.freq_hz,
            np.abs(tf.get(out, inp)) * scale,
            color="tab:red",
            ls="-" if k == 0 else "--",
            label=f"model {out} / {inp}",
        )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("gain" + (" (curves offset)" if offset_decades else ""))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small")
    if title:
        ax.set_title(title, fontsize="small")
    return ax


def plot_condition_number(
    freq_hz: np.ndarray, cond: np.ndarray, *, ax: Axes | None = None, label: str | None = None
) -> Axes:
    """Condition number of the 6 x 6 transfer matrix against frequency."""
    ax = _new_ax(ax)
    ax.loglog(freq_hz, cond, label=label)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("condition number of T")
    ax.grid(True, which="both", alpha=0.3)
    if label:
        ax.legend(fontsize="small")
    return ax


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
        A :class:`seislvl.ground.inversion.MonteCarloResult` (shared parameters).
    published
        ``{label: (kh_g, C_g)}`` drawn as stars.
    """
    ax = _new_ax(ax, (6.0, 4.5))
    kh, cg, c2 = np.asarray(result.kh_g), np.asarray(result.c_g), np.asarray(result.chi2)
    if kh.ndim != 1:
        raise ValueError("plot_trade_off needs shared (not per-foot) parameters")
    if kh.size == 0:
        ax.text(
            0.5, 0.5, "no draw kept (all chi2 above keep_chi2)", ha="center", transform=ax.transAxes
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


def plot_relative_transfer(
    tf: object, picks: object | None = None, *, fig: Figure | None = None
) -> Figure:
    """Gain, phase and coherence of a measured reference -> test transfer function
    (:class:`seislvl.records.RelativeTransfer`), with the resonance picks."""
    if fig is None:
        fig = plt.figure(figsize=(7, 7), layout="constrained")
    ax_g, ax_p, ax_c = fig.subplots(3, 1, sharex=True)
    names = ("1 (X)", "2 (Y)", "Z")
    for i, name in enumerate(names):
        h = tf.h1[i, i]
        ax_g.semilogy(tf.freq_hz, np.abs(h), lw=0.8, label=name)
        ax_p.plot(tf.freq_hz, np.degrees(np.angle(h)), lw=0.6)
        ax_c.plot(tf.freq_hz, tf.coherence[i], lw=0.6)
    if picks is not None:
        for f in picks.freq_hz:
            for ax in (ax_g, ax_p, ax_c):
                ax.axvline(f, color="k", ls=":", lw=0.8)
    ax_g.set_ylabel("gain |H1|")
    ax_g.legend(fontsize="small")
    ax_p.set_ylabel("phase [deg]")
    ax_c.set_ylabel("coherence")
    ax_c.set_xlabel("frequency [Hz]")
    for ax in (ax_g, ax_p, ax_c):
        ax.grid(True, alpha=0.3)
    return fig


def plot_horizontal_psd(
    test: object,
    picks: object | None = None,
    *,
    segment_s: float = 20.0,
    units: str = "counts",
    predicted_hz: Sequence[float] | None = None,
    ax: Axes | None = None,
) -> Axes:
    """PSDs of the test sensor's three components (Welch) up to the Nyquist frequency, with
    the resonance picks and the model's predicted resonances.

    Parameters
    ----------
    units
        Units of the samples (``"counts"``, ``"m/s"``): the axis reads ``units^2/Hz``.
    predicted_hz
        The model's horizontal resonances: drawn as dashed lines when below the Nyquist
        frequency, else named in a note as out of this record's band (Sect. 6).
    """
    import scipy.signal

    from seislvl.records import check_streams

    data, _, fs = check_streams(test)
    ax = _new_ax(ax)
    names = {}
    for tr in test:  # type: ignore[attr-defined]
        c = tr.stats.channel[-1:].upper()
        names["1" if c in "1EX" else "2" if c in "2NY" else c] = tr.stats.channel
    for x, key in zip(data, ("1", "2", "Z"), strict=True):
        f, p = scipy.signal.welch(x, fs=fs, nperseg=int(segment_s * fs))
        ax.semilogy(f, p, lw=0.8, label=names.get(key, key))
    for f0 in getattr(picks, "freq_hz", ()):
        ax.axvline(f0, color="k", ls=":", lw=0.8)
    nyq = fs / 2
    if predicted_hz is not None:
        inside = [f0 for f0 in predicted_hz if f0 <= nyq]
        outside = [f0 for f0 in predicted_hz if f0 > nyq]
        for i, f0 in enumerate(inside):
            ax.axvline(f0, color="tab:red", ls="--", lw=1.0,
                       label="predicted LVL resonance" if i == 0 else None)  # fmt: skip
        if outside:
            ax.text(
                0.98, 0.95,
                "predicted LVL resonances "
                + "/".join(f"{f0:.1f}" for f0 in outside)
                + f" Hz:\nabove the Nyquist frequency ({nyq:g} Hz), not in this record",
                transform=ax.transAxes, ha="right", va="top", fontsize="small",
                color="tab:red",
            )  # fmt: skip
    ax.set_xlim(0, nyq)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"PSD [({units})^2/Hz]" if "/" in units else f"PSD [{units}^2/Hz]")
    ax.legend(fontsize="small", loc="lower left")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def plot_track(track: object, *, ax: Axes | None = None) -> Axes:
    """Resonance frequency against time (:class:`seislvl.records.ResonanceTrack`)."""
    ax = _new_ax(ax)
    t0 = track.start_times[0]
    hours = np.array([(t - t0) / 3600.0 for t in track.start_times])
    for k, marker in ((0, "o"), (1, "s")):
        ax.plot(
            hours,
            track.freq_hz[:, k],
            marker,
            ms=4,
            label=f"resonance {k + 1} (scatter {track.scatter_hz[k]:.2f} Hz)",
        )
    ax.set_xlabel(f"hours after {t0}")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax


def plot_rotation_fit(
    rotation_rate: np.ndarray,
    vertical_acceleration: np.ndarray,
    fs_hz: float,
    fit: object,
    *,
    ax: Axes | None = None,
) -> Axes:
    """Fig. 23 (lower): band-passed rotation rate and vertical acceleration / c."""
    import scipy.signal

    ax = _new_ax(ax, (7, 3.5))
    sos = scipy.signal.butter(5, fit.band_hz, btype="band", fs=fs_hz, output="sos")
    t = np.arange(rotation_rate.size) / fs_hz
    ax.plot(
        t,
        scipy.signal.sosfiltfilt(sos, rotation_rate),
        "k",
        lw=0.8,
        label="transverse rotation rate",
    )
    ax.plot(
        t,
        scipy.signal.sosfiltfilt(sos, vertical_acceleration) / fit.c_m_s,
        color="0.6",
        lw=0.8,
        ls="--",
        label=f"vertical acceleration / {fit.c_m_s:.0f} m/s",
    )
    ax.set_xlabel("time [s]")
    ax.set_ylabel("rad/s")
    ax.set_title(f"{fit.band_hz[0]:g}-{fit.band_hz[1]:g} Hz", fontsize="small")
    ax.legend(fontsize="x-small")
    return ax


def plot_phase_velocity_histograms(
    result: object, *, fig: Figure | None = None, frame: str = "platform"
) -> Figure:
    """Fig. 26: phase velocities fitted under random calibration errors, one panel per band,
    with the true velocity of the wavefield and the value without calibration errors.

    ``frame`` is ``"platform"`` (Eq. 20 on the platform motion, as the paper), ``"ground"``
    (the LVL's response removed) or ``"both"`` (two rows).
    """
    frames = {"platform": ("", "platform"), "ground": ("_ground", "ground")}
    if frame not in (*frames, "both"):
        raise ValueError(f"frame: {frame!r}, allowed: platform, ground, both")
    rows = list(frames.values()) if frame == "both" else [frames[frame]]
    bands = list(result.phase_velocity)
    if fig is None:
        fig = plt.figure(figsize=(4 * len(bands), 3.2 * len(rows)), layout="constrained")
    axes = np.atleast_2d(fig.subplots(len(rows), len(bands)))
    true = getattr(result, "true_phase_velocity", float("nan"))
    for (suffix, label), row in zip(rows, axes, strict=True):
        values = getattr(result, f"phase_velocity{suffix}")
        nominals = getattr(result, f"nominal_phase_velocity{suffix}", {})
        for ax, b in zip(row, bands, strict=True):
            v = values[b]
            lo, hi = np.percentile(v, [5, 95])
            ax.hist(v[(v > lo - (hi - lo)) & (v < hi + (hi - lo))], bins=30, color="tab:blue")
            if np.isfinite(true):
                ax.axvline(true, color="k", lw=1.2, label=f"true {true:g} m/s")
            nominal = nominals.get(b)
            if nominal is not None:
                ax.axvline(
                    nominal, color="tab:red", ls="--", lw=1.0, label=f"no error {nominal:.0f}"
                )
            ax.axvspan(lo, hi, color="0.85", zorder=0, label="p5-p95")
            ax.set_xlabel("phase velocity [m/s]")
            ax.set_ylabel("count")
            ax.set_title(f"{b[0]:g}-{b[1]:g} Hz, {label} motion ({v.size} draws)", fontsize="small")
            ax.legend(fontsize="x-small")
    return fig


def plot_calibration_spectra(result: object, *, fig: Figure | None = None) -> Figure:
    """Fig. 24: signal (thick) and calibration-error (thin) amplitude spectra of the
    vertical acceleration, the transverse and the vertical rotation rate."""
    if fig is None:
        fig = plt.figure(figsize=(13, 3.6), layout="constrained")
    axes = fig.subplots(1, 3)
    names = ("(A) vertical acceleration", "(B) transverse rotation", "(C) vertical rotation")
    units = ("m/s^2 / Hz", "rad/s / Hz", "rad/s / Hz")
    f = result.freq_hz
    sel = (f > 1.0) & (f < result.fs_hz / 2)
    for k, ax in enumerate(axes):
        for e in result.error_spectra[:50, k]:
            ax.loglog(f[sel], e[sel], color="0.6", lw=0.4)
        ax.loglog(f[sel], result.signal_spectrum[k, sel], color="k", lw=1.6, label="signal")
        ax.set_title(names[k], fontsize="small")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude [{units[k]}]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(["calibration error"], fontsize="x-small")
    return fig


def plot_calibration_traces(
    result: object, *, band_hz: tuple[float, float] = (30.0, 40.0), fig: Figure | None = None
) -> Figure:
    """Fig. 25: band-passed vertical acceleration and transverse rotation rate with the
    calibration noise (estimate minus truth) of the kept draws, and the rate computed from the
    acceleration and the phase velocity without calibration errors."""
    import scipy.signal

    if fig is None:
        fig = plt.figure(figsize=(8, 5), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    fs = result.fs_hz
    sos = scipy.signal.butter(5, band_hz, btype="band", fs=fs, output="sos")
    truth = scipy.signal.sosfiltfilt(sos, result.truth)
    t = np.arange(truth.shape[-1]) / fs
    for est in result.traces:
        noise = scipy.signal.sosfiltfilt(sos, est) - truth
        ax1.plot(t, noise[0], color="tab:green", lw=0.3, alpha=0.6)
        ax2.plot(t, noise[1], color="tab:red", lw=0.3, alpha=0.6)
    ax1.plot(t, truth[0], color="tab:green", lw=0.9, label="vertical acceleration")
    ax2.plot(t, truth[1], color="tab:red", lw=0.9, label="transverse rotation rate")
    c = result.nominal_phase_velocity.get(tuple(band_hz))
    if c is not None:
        ax2.plot(
            t, truth[0] / c, color="tab:green", ls="--", lw=0.8, label=f"acceleration / {c:.0f} m/s"
        )
    ax1.set_ylabel("m/s^2")
    ax2.set_ylabel("rad/s")
    ax2.set_xlabel("time [s]")
    for ax in (ax1, ax2):
        ax.legend(fontsize="x-small", loc="upper right")
    ax1.set_title(
        f"{band_hz[0]:g}-{band_hz[1]:g} Hz, {fs:g} sps; thin: calibration noise of "
        f"{len(result.traces)} draws",
        fontsize="small",
    )
    return fig


def plot_layout_sensitivity(rows: Sequence[dict], *, ax: Axes | None = None) -> Axes:
    """Median transverse-rotation error of the calibration Monte Carlo for layout variants
    (one unstated quantity changed at a time), with the paper's 10 % marked."""
    ax = _new_ax(ax, (8, 3.8))
    names = [r["variant"] for r in rows]
    y = np.arange(len(rows))
    for k, (band, colour) in enumerate((("10-20 Hz", "tab:blue"), ("30-40 Hz", "tab:orange"))):
        v = [100 * r["rotation_error"][band] if r["rotation_error"] else np.nan for r in rows]
        ax.barh(y + 0.2 * (k - 0.5) * 2, v, height=0.38, color=colour, label=band)
    ax.axvline(10.0, color="k", ls="--", lw=1, label="paper: about 10 %")
    ax.set_yticks(y, names, fontsize="small")
    ax.set_xscale("log")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    for k, r in enumerate(rows):
        if not r["rotation_error"]:
            ax.text(0.01, k, "singular transfer matrix", transform=ax.get_yaxis_transform(),
                    va="center", fontsize="x-small")  # fmt: skip
    ax.set_xlabel("median transverse-rotation RMS error [%]")
    ax.invert_yaxis()
    ax.legend(fontsize="x-small")
    return ax
