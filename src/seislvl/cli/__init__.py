"""The ``seislvl`` command line: one module per command (``register(subparsers)`` and a handler
that returns a :class:`seislvl.cli.emit.CommandOutput`), the parser and the one error boundary in
:mod:`seislvl.cli.app`, the shared options in :mod:`seislvl.cli.common` and the one output
path in :mod:`seislvl.cli.emit`."""

from __future__ import annotations

from seislvl.cli.app import main
from seislvl.cli.common import FREQ_MAX_HZ
from seislvl.cli.synth_noise import SYNTH_MAX_SAMPLES
from seislvl.cli.tf import TF_MAX_POINTS

__all__ = [
    "FREQ_MAX_HZ",
    "SYNTH_MAX_SAMPLES",
    "TF_MAX_POINTS",
    "main",
]
