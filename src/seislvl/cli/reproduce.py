"""``seislvl reproduce``: regenerate the paper's results as a report."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import add_command, add_data_arg
from seislvl.cli.emit import CommandOutput, Written
from seislvl.defaults import REPORT_SECTIONS

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl reproduce`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "reproduce",
        help="regenerate the paper's results as a report",
        description="Regenerate the paper's model results into DIR: index.html, "
        "results.json and the figures; a 'Real InSight data' table lists which sections ran "
        "on the real files and which were skipped, and why. DIR is replaced as a whole and "
        "must be empty or a previous report.",
        example="seislvl reproduce --quick --section ground -o report",
        handler=run,
        outputs={"output": "dir"},
    )
    p.add_argument(
        "-o",
        "--output",
        default="seislvl-report",
        metavar="DIR",
        help="report folder (default seislvl-report)",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="coarser sweeps, fewer draws, shorter records (default: the full report)",
    )
    p.add_argument(
        "--section",
        action="extend",
        nargs="+",
        metavar="NAME",
        help="build only this section (repeat for several; default all): "
        + ", ".join(REPORT_SECTIONS),
    )
    p.add_argument(
        "--instrument",
        metavar="NAME|FILE.toml",
        help="describe this instrument in the section 'instrument' (see `seislvl "
        "instruments`: a shipped name, the LVL's on preset fig13, or a TOML description), "
        "then the default and only section (default: no instrument; the section, asked for "
        "alone, describes insight-lvl)",
    )
    p.add_argument(
        "--quiet",
        action="store_true",
        help="no elapsed-time bars while the sections run (they are drawn only on a terminal)",
    )
    add_data_arg(p)


def run(args: argparse.Namespace) -> CommandOutput:
    """The report, built by :func:`seislvl.report.reproduce`."""
    from seislvl.report import reproduce

    instrument = None
    if args.instrument is not None:
        from seislvl.frequency.instrument_registry import shipped_from_text
        from seislvl.model import get_preset
        from seislvl.report.sections.instrument import DEFAULT_PRESET

        instrument = shipped_from_text(args.instrument, get_preset(DEFAULT_PRESET).config)
    rep = reproduce(
        args.output,
        quick=args.quick,
        data=args.data,
        sections=args.section,
        progress=False if args.quiet else None,
        instrument=instrument,
    )
    return CommandOutput(
        written=[
            Written(rep.index_html, "the report"),
            Written(rep.out_dir / "results.json", "the report's numbers"),
            *(Written(f, "figure") for f in sorted(rep.out_dir.glob("*.png"))),
        ]
    )
