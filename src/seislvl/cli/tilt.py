"""``seislvl tilt``: the ground tilt from three leg lengths."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import FINITE, add_command, add_json_arg, refuse
from seislvl.cli.emit import CommandOutput

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl tilt`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "tilt",
        help="ground tilt from three leg lengths [m]",
        description="The ground slope under a levelled platform from its three leg lengths, "
        "each within the actuators' stroke (0.0755-0.1345 m; millimetres get a hint).",
        example="seislvl tilt 0.0788 0.1333 0.11",
        handler=run,
    )
    p.add_argument(
        "lengths", type=FINITE, nargs="*", metavar="L", help="the three leg lengths 1, 2, 3 [m]"
    )
    add_json_arg(p, "the tilt")


def run(args: argparse.Namespace) -> CommandOutput:
    """The ground tilt under the three leg lengths."""
    if len(args.lengths) != 3:
        raise refuse(
            "L", " ".join(f"{x:g}" for x in args.lengths) or "none", "three leg lengths [m]"
        )
    from seislvl.model import ground_tilt

    return CommandOutput.of(ground_tilt(args.lengths))
