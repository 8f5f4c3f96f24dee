"""The ``seislvl reproduce`` report: sections in a registry, paper values in one place, an HTML
page from a jinja2 template."""

from __future__ import annotations

from seislvl.report.build import LIBRARIES, Report, reproduce, run_metadata
from seislvl.report.published import (
    PUBLISHED,
    RESONANCE_SIGMA,
    STATEMENTS,
    TABLE1_TILT_DECIMALS,
    PaperStatement,
    PaperValue,
    half_unit,
    ladder_value,
    paper_value,
    statement,
    table1_value,
)
from seislvl.report.registry import SECTIONS, STAGES, Section, section_names, select_sections
from seislvl.report.results import (
    Check,
    Comparison,
    Context,
    FigureSpec,
    Heading,
    Paragraph,
    RealDataUse,
    SectionResult,
    Settings,
    Table,
    percent,
)

__all__ = [
    "LIBRARIES",
    "PUBLISHED",
    "RESONANCE_SIGMA",
    "SECTIONS",
    "STAGES",
    "STATEMENTS",
    "TABLE1_TILT_DECIMALS",
    "Check",
    "Comparison",
    "Context",
    "FigureSpec",
    "Heading",
    "PaperStatement",
    "PaperValue",
    "Paragraph",
    "RealDataUse",
    "Report",
    "Section",
    "SectionResult",
    "Settings",
    "Table",
    "half_unit",
    "ladder_value",
    "paper_value",
    "percent",
    "reproduce",
    "run_metadata",
    "section_names",
    "select_sections",
    "statement",
    "table1_value",
]
