"""``seislvl layout``: the six-sensor layout, its sources and its inversion (Eq. 22)."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import add_command, add_json_arg, add_layout_arg, layout_from_args
from seislvl.cli.emit import CommandOutput, Written
from seislvl.io_safe import atomic_write_text

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl layout`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "layout",
        help="the six-sensor layout: positions, axes, sources, lever arms; write it as TOML",
        description="Print the sensor layout (default, or --layout FILE) with the source of "
        "every number, the lever arm of the six-sensor inversion about each axis and "
        "cond(T); -o writes it as TOML to edit and pass back with --layout.",
        example="seislvl layout -o my_layout.toml",
        handler=run,
        outputs={"output": "file"},
    )
    add_layout_arg(p)
    p.add_argument(
        "-o", "--output", metavar="FILE.toml", help="write the layout as TOML (default: none)"
    )
    add_json_arg(p, "the layout and its inversion")


def run(args: argparse.Namespace) -> CommandOutput:
    """The layout, its sources and its inversion (and, with ``-o``, the TOML file)."""
    import tomli_w

    from seislvl.frequency import inversion_quality, layout_to_dict

    layout = layout_from_args(args)
    quality = inversion_quality(layout)
    written = []
    if args.output is not None:
        atomic_write_text(args.output, tomli_w.dumps(layout_to_dict(layout)), "--output")
        written.append(Written(args.output, "the layout as TOML (pass it back with --layout)"))
    return CommandOutput(
        data={**layout_to_dict(layout), "inversion": quality.to_dict()},
        lines=[*layout.format_text().splitlines(), quality.format_text()],
        written=written,
    )
