"""The report's sections, one module per stage of the data flow: the mechanical model, frequency
responses and the instrument, the ground, records, rotation (and the layout it depends on).
Each section is a function ``Context -> SectionResult`` (:mod:`seislvl.report.results`) that
assembles what the library computes; :mod:`seislvl.report.registry` lists them in report
order."""

from __future__ import annotations

from seislvl.report.sections.assumptions import assumptions_section
from seislvl.report.sections.frequency import (
    decimation_section,
    transfer_matrix_section,
    transfer_section,
)
from seislvl.report.sections.gaps import fig14_gap, fit_gap_cause, fit_gap_reason
from seislvl.report.sections.ground import ground_section, inversion_section
from seislvl.report.sections.insight_forecast import insight_forecast_section
from seislvl.report.sections.instrument import instrument_section
from seislvl.report.sections.layout import layout_section
from seislvl.report.sections.model import (
    FITTED,
    fig11_section,
    ladder_section,
    sweeps_section,
    table1_preset,
    table1_section,
)
from seislvl.report.sections.other_instruments import other_instruments_section
from seislvl.report.sections.predicted_q import predicted_q_section
from seislvl.report.sections.records import LAB_RECORDS, lab_hour, resonance_section
from seislvl.report.sections.rotation import (
    BANDS,
    calibration_section,
    phase_velocity_section,
)

__all__ = [
    "BANDS",
    "FITTED",
    "LAB_RECORDS",
    "assumptions_section",
    "calibration_section",
    "decimation_section",
    "fig11_section",
    "fig14_gap",
    "fit_gap_cause",
    "fit_gap_reason",
    "ground_section",
    "insight_forecast_section",
    "instrument_section",
    "inversion_section",
    "lab_hour",
    "ladder_section",
    "layout_section",
    "other_instruments_section",
    "phase_velocity_section",
    "predicted_q_section",
    "resonance_section",
    "sweeps_section",
    "table1_preset",
    "table1_section",
    "transfer_matrix_section",
    "transfer_section",
]
