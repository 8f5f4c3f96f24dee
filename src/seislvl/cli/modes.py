"""``seislvl modes``: all eigenmodes of a configuration."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import add_command, add_config_args, add_json_arg, config_from_args
from seislvl.cli.emit import CommandOutput

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl modes`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "modes",
        help="all eigenmodes of a configuration",
        description="Every eigenmode of the 21-DOF model (Sect. 4): frequency, label, the "
        "platform's share of the kinetic energy and of its horizontal translation, and the "
        "azimuth of that translation; the horizontal resonances are starred.",
        example="seislvl modes --preset fig14 --set kh_g=2e5",
        handler=run,
    )
    add_config_args(p)
    p.add_argument(
        "--translation-only",
        action="store_true",
        help="the 12-DOF translation-only model of Sect. 4.2 (default: with rotations)",
    )
    add_json_arg(p, "the modes")


def run(args: argparse.Namespace) -> CommandOutput:
    """Every eigenmode of the configuration, the horizontal pair starred."""
    from seislvl.model import eigenmodes

    return CommandOutput.of(eigenmodes(config_from_args(args), rotations=not args.translation_only))
