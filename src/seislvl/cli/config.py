"""``seislvl config``: print or write a configuration as TOML."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import add_command, add_config_args, config_from_args
from seislvl.cli.emit import CommandOutput, Written
from seislvl.io_safe import atomic_write_text

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl config`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "config",
        help="print or write a configuration as TOML",
        description="The configuration (a preset or a file, with --set applied) as TOML, to "
        "edit and pass back with --config.",
        example="seislvl config --preset fig14 --set q=40 -o fig14.toml",
        handler=run,
        outputs={"output": "file"},
    )
    add_config_args(p)
    p.add_argument("-o", "--output", metavar="FILE.toml", help="write it there (default: print it)")


def run(args: argparse.Namespace) -> CommandOutput:
    """The configuration as TOML, printed or written to ``-o``."""
    import tomli_w

    from seislvl.model import config_to_dict

    text = tomli_w.dumps(config_to_dict(config_from_args(args)))
    if args.output is None:
        return CommandOutput(lines=[text.rstrip("\n")])
    atomic_write_text(args.output, text, "--output")
    return CommandOutput(written=[Written(args.output, "the configuration as TOML")])
