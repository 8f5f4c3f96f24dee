"""Figures (matplotlib): one function per figure of the paper, each taking ``ax``/``fig``,
in one module per stage of the data flow (model, frequency, ground, records, rotation)."""

from __future__ import annotations

from seislvl.plotting.common import new_axes
from seislvl.plotting.frequency import (
    plot_condition_number,
    plot_transfer_gain,
    plot_transfer_gain_phase,
    plot_transfer_phase,
)
from seislvl.plotting.gain_panels import (
    plot_gain_panels,
)
from seislvl.plotting.ground import plot_trade_off
from seislvl.plotting.model import plot_ladder, plot_mode_shape, plot_modes, plot_sweep
from seislvl.plotting.records import (
    plot_horizontal_psd,
    plot_record,
    plot_relative_transfer,
    plot_track,
)
from seislvl.plotting.rotation import (
    plot_calibration_spectra,
    plot_calibration_traces,
    plot_layout_sensitivity,
    plot_motion,
    plot_phase_velocity_histogram,
    plot_phase_velocity_histograms,
    plot_rotation_fit,
    plot_time_series,
)

__all__ = [
    "new_axes",
    "plot_calibration_spectra",
    "plot_calibration_traces",
    "plot_condition_number",
    "plot_gain_panels",
    "plot_horizontal_psd",
    "plot_ladder",
    "plot_layout_sensitivity",
    "plot_mode_shape",
    "plot_modes",
    "plot_motion",
    "plot_phase_velocity_histogram",
    "plot_phase_velocity_histograms",
    "plot_record",
    "plot_relative_transfer",
    "plot_rotation_fit",
    "plot_sweep",
    "plot_time_series",
    "plot_track",
    "plot_trade_off",
    "plot_transfer_gain",
    "plot_transfer_gain_phase",
    "plot_transfer_phase",
]
