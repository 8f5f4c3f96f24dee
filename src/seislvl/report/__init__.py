"""The ``seislvl reproduce`` report."""

from __future__ import annotations

from seislvl.report.build import (
    Report,
    reproduce,
)

__all__ = [
    "Report",
    "reproduce",
]
