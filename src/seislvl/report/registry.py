"""The registry of report sections, in report order, grouped by stage of the data flow.

``reproduce(..., sections=[...])`` and ``seislvl reproduce --section NAME`` select from
:data:`SECTIONS` by name (:func:`select_sections`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from seislvl.defaults import ON_REQUEST_SECTIONS
from seislvl.errors import ConfigError
from seislvl.report.results import Context, SectionResult
from seislvl.report.sections import (
    assumptions_section,
    calibration_section,
    decimation_section,
    fig11_section,
    ground_section,
    insight_forecast_section,
    instrument_section,
    inversion_section,
    ladder_section,
    layout_section,
    other_instruments_section,
    phase_velocity_section,
    predicted_q_section,
    resonance_section,
    sweeps_section,
    table1_section,
    transfer_matrix_section,
    transfer_section,
)

__all__ = ["SECTIONS", "STAGES", "Section", "section", "section_names", "select_sections"]

#: The stages, in report order (the table of contents groups the sections by them).
STAGES = ("model", "frequency and response", "ground", "records", "rotation")


@dataclass(frozen=True)
class Section:
    """One registered section.

    Attributes
    ----------
    name
        Name for ``sections=[...]`` and ``--section``.
    stage
        One of :data:`STAGES`.
    run
        ``Context -> SectionResult``.
    summary
        One line: what it reproduces.
    self_contained
        It shares no cached result with another section, so it may run in the helper process
        while the others compute.
    uses_kernel
        It calls the compiled forward kernel (:mod:`seislvl.ground.kernel`): with an empty
        cache the kernel compiles in a process of its own while the other sections run
        (:mod:`seislvl.ground.warm`), and this section runs after them.
    """

    name: str
    stage: str
    run: Callable[[Context], SectionResult]
    summary: str
    self_contained: bool = False
    uses_kernel: bool = False


#: Every section, in report order.
SECTIONS: tuple[Section, ...] = (
    Section("table1", "model", table1_section, "Table 1: tilts and resonances of every row"),
    Section("ladder", "model", ladder_section, "Fig. 10 validation ladder, Eqs. 15-16"),
    Section("fig11", "model", fig11_section, "Fig. 11: the modes"),
    Section("sweeps", "model", sweeps_section, "Figs. 12 and 16: sweeps"),
    Section(
        "assumptions",
        "model",
        assumptions_section,
        "Sect. 5.1 two modes below 50 Hz, CoG height, kh_p (Sect. 4.1)",
    ),
    Section(
        "transfer",
        "frequency and response",
        transfer_section,
        "Figs. 13-15: gain and phase of the fits",
    ),
    Section(
        "transfer-matrix",
        "frequency and response",
        transfer_matrix_section,
        "Eq. 22: condition number and singular frequencies",
    ),
    Section(
        "decimation",
        "frequency and response",
        decimation_section,
        "Sect. 6: SEIS decimation of a resonance above 50 Hz",
    ),
    Section("ground", "ground", ground_section, "Sect. 5.1.1: Poulos & Davis (Eq. 17)"),
    Section(
        "inversion",
        "ground",
        inversion_section,
        "Sect. 5.1.2: Table 1 inversions, Fig. 21",
        uses_kernel=True,
    ),
    Section(
        "predicted-q",
        "ground",
        predicted_q_section,
        "Predicted Q: resonances and damping from the ground's properties",
    ),
    Section(
        "insight-forecast",
        "ground",
        insight_forecast_section,
        "The resonances and Q the InSight priors predict, at 100 sps",
        uses_kernel=True,
    ),
    Section(
        "other-instruments",
        "ground",
        other_instruments_section,
        "Other instruments: the assembler, the LSA, a field tripod, a lander",
    ),
    Section(
        "instrument",
        "ground",
        instrument_section,
        "One described instrument (--instrument): its modes, pair and transfer function",
    ),
    Section(
        "resonance",
        "records",
        resonance_section,
        "Sects. 3.3-3.4, Fig. 8: picks from synthetic lab hours",
        self_contained=True,
    ),
    Section(
        "phase-velocity",
        "rotation",
        phase_velocity_section,
        "Sect. 5.2, Fig. 23: Eq. 20 phase velocities",
    ),
    Section(
        "calibration", "rotation", calibration_section, "Table 3, Figs. 24-26: calibration errors"
    ),
    Section(
        "layout-sensitivity",
        "rotation",
        layout_section,
        "Sect. 5.2: rotation error per layout variant",
    ),
)


def section_names() -> tuple[str, ...]:
    """The section names, in report order."""
    return tuple(s.name for s in SECTIONS)


def section(name: str) -> Section:
    """One section by name.

    Raises
    ------
    ConfigError
        For an unknown name (the message lists the valid names).
    """
    return select_sections([name])[0]


def select_sections(names: Iterable[str] | None = None) -> tuple[Section, ...]:
    """The sections named (when ``names`` is None, all but those built only on request,
    :data:`seislvl.defaults.ON_REQUEST_SECTIONS`), in report order, each once.

    Raises
    ------
    ConfigError
        For an unknown name or an empty selection; the message lists the valid names.
    """
    if names is None:
        return tuple(s for s in SECTIONS if s.name not in ON_REQUEST_SECTIONS)
    if isinstance(names, str):
        names = [names]
    wanted = list(names)
    valid = section_names()
    unknown = [n for n in wanted if n not in valid]
    if unknown or not wanted:
        raise ConfigError(
            "section", unknown[0] if unknown else wanted, "one or more of " + ", ".join(valid)
        )
    return tuple(s for s in SECTIONS if s.name in wanted)
