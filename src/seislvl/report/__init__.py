"""The ``seislvl reproduce`` report: sections in a registry, paper values in one place, an HTML
page from a jinja2 template.

The package exports what a user or a section's author needs: :func:`reproduce` (and
:class:`Report`), the registry of sections, the paper's values with their sources and
tolerances (:mod:`seislvl.report.published`), and the blocks a section is built from
(:mod:`seislvl.report.results`).  The figures (:mod:`seislvl.report.figures`) and the
rendering (:mod:`seislvl.report.render`) are internal to the report; import them from their
modules.
"""

from __future__ import annotations

from seislvl.report.build import Report, reproduce
from seislvl.report.published import (
    PUBLISHED,
    RESONANCE_SIGMA,
    STATEMENTS,
    TABLE1_TILT_DECIMALS,
    PaperStatement,
    PaperValue,
    ladder_value,
    paper_value,
    statement,
    table1_value,
)
from seislvl.report.registry import (
    SECTIONS,
    STAGES,
    Section,
    section,
    section_names,
    select_sections,
)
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
)

__all__ = [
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
    "ladder_value",
    "paper_value",
    "reproduce",
    "section",
    "section_names",
    "select_sections",
    "statement",
    "table1_value",
]
