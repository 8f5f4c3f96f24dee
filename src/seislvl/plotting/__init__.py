"""Figures (matplotlib): one function per figure of the paper, each taking ``ax``/``fig``."""

from __future__ import annotations

from seislvl.plotting.figures import (
    plot_calibration_spectra,
    plot_calibration_traces,
    plot_condition_number,
    plot_horizontal_psd,
    plot_ladder,
    plot_layout_sensitivity,
    plot_mode_shape,
    plot_modes,
    plot_phase_velocity_histograms,
    plot_relative_transfer,
    plot_rotation_fit,
    plot_sweep,
    plot_track,
    plot_trade_off,
    plot_transfer_gain,
)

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
