"""``seislvl instruments``: the instruments that ship, with their sources, and their
descriptions written as TOML to edit."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from seislvl.cli.common import (
    add_command,
    add_config_args,
    add_json_arg,
    config_from_args,
    refuse,
)
from seislvl.cli.emit import CommandOutput, Written

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl instruments`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "instruments",
        help="list the instruments (bodies and springs) and write their descriptions",
        description="List the instruments that ship, each with its source; with --write, "
        "write one as a TOML description (its bodies and links) to edit and pass to "
        "`seislvl modes --instrument FILE.toml`. The LVL's are built on the configuration "
        "(--preset/--config/--set: its legs and its ground), the geophone plate and the "
        "lander on their ground preset.",
        example="seislvl instruments --write insight-lvl lvl.toml --preset fig13",
        handler=run,
    )
    add_config_args(p)
    p.add_argument(
        "--write",
        nargs=2,
        metavar=("NAME", "FILE.toml"),
        help="write instrument NAME's description to FILE.toml (default: none)",
    )
    add_json_arg(p, "the instruments and their sources")


def run(args: argparse.Namespace) -> CommandOutput:
    """The instruments and their sources; with ``--write``, one written as TOML."""
    from seislvl.frequency.instrument_registry import SHIPPED, get_shipped, uses_configuration
    from seislvl.model.instrument import save_instrument
    from seislvl.model.instruments import INSTRUMENTS

    given = [(o, v) for o, v in (("--preset", args.preset), ("--config", args.config),
                                  ("--set", args.set[0] if args.set else None)) if v]  # fmt: skip
    config = config_from_args(args)
    if given and (args.write is None or not uses_configuration(args.write[0])):
        raise refuse(given[0][0], given[0][1], "only with --write NAME of an instrument built "
                     f"on the configuration ({', '.join(INSTRUMENTS)})")  # fmt: skip
    out = CommandOutput(
        data=[{"name": s.name, "source": s.source} for s in SHIPPED.values()],
        lines=[f"{s.name:24s} {s.source}" for s in SHIPPED.values()],
    )
    if args.write is not None:
        name, path = args.write
        instrument = get_shipped(name, config)
        save_instrument(instrument, path)
        out.written.append(Written(Path(path), f"instrument {name}"))
    return out
