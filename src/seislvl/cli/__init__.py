"""The ``seislvl`` command line."""

from __future__ import annotations

from seislvl.cli.commands import (
    FREQ_MAX_HZ,
    SYNTH_MAX_SAMPLES,
    TF_MAX_POINTS,
    main,
)

__all__ = [
    "FREQ_MAX_HZ",
    "SYNTH_MAX_SAMPLES",
    "TF_MAX_POINTS",
    "main",
]
