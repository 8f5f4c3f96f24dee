"""``seislvl level``: the leg lengths that level the platform on a slope."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import FINITE, add_command, add_json_arg
from seislvl.cli.emit import CommandOutput

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl level`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "level",
        help="leg lengths that level the platform on a slope",
        description="The three leg lengths that level the platform on a ground sloping by "
        "the given angles (an error beyond 15 degrees or the actuators' stroke).",
        example="seislvl level --tilt-x 10 --tilt-y 5",
        handler=run,
    )
    p.add_argument(
        "--tilt-x", type=FINITE, required=True, help="ground slope along X [deg], required"
    )
    p.add_argument(
        "--tilt-y", type=FINITE, default=0.0, help="ground slope along Y [deg] (default 0)"
    )
    add_json_arg(p, "the leg lengths")


def run(args: argparse.Namespace) -> CommandOutput:
    """The leg lengths that level the platform."""
    from seislvl.model import level_leg_lengths

    lengths = level_leg_lengths(args.tilt_x, args.tilt_y)
    return CommandOutput(
        data={"leg_lengths_m": list(lengths)},
        lines=["leg lengths [m]: " + ", ".join(f"{x:.4f}" for x in lengths)],
    )
