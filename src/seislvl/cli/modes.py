"""``seislvl modes``: all eigenmodes of a configuration."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from seislvl.cli.common import add_command, add_config_args, add_json_arg, config_from_args
from seislvl.cli.emit import Result
from seislvl.model import Modes, eigenmodes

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


def _lines(modes: Modes) -> list[str]:
    pair = modes.horizontal_pair() if len(modes) >= 2 else ()
    direction = modes.direction_deg
    width = max([30, *(len(label) for label in modes.labels)])
    lines = [
        f"{'mode':>4} {'f [Hz]':>10}  {'label':{width}s} {'platform':>8} {'horiz.':>7} "
        f"{'azimuth':>8}"
    ]
    rows = zip(
        modes.frequencies_hz,
        modes.labels,
        modes.platform_share,
        modes.platform_horizontal_share,
        strict=True,
    )
    for k, (f, label, share, hshare) in enumerate(rows):
        az = "" if np.isnan(direction[k]) or hshare < 0.01 else f"{direction[k]:.1f}"
        mark = " *" if k in pair else ""
        lines.append(
            f"{k + 1:4d} {f:10.2f}  {label:{width}s} {share:8.3f} {hshare:7.3f} {az:>8}{mark}"
        )
    lines.append(
        "* the horizontal resonances (rule: seislvl.model.modes.horizontal_pair_indices); "
        "platform: platform share of kinetic energy; horiz.: share in platform horizontal "
        "translation; azimuth of that translation from +X [deg]"
    )
    return lines


def run(args: argparse.Namespace) -> Result:
    """Every eigenmode of the configuration, the horizontal pair starred."""
    modes = eigenmodes(config_from_args(args), rotations=not args.translation_only)
    return Result(data=modes.to_dict(), lines=_lines(modes))
