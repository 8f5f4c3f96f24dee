"""``seislvl calibration``: the calibration-error Monte Carlo of Table 3 (Sect. 5.2, Fig. 26)."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import (
    DISTANCE,
    add_command,
    add_config_args,
    add_json_arg,
    add_layout_arg,
    add_plot_arg,
    add_seed_arg,
    config_from_args,
    layout_from_args,
    number,
)
from seislvl.cli.emit import CommandOutput
from seislvl.defaults import CALIBRATION_DRAWS, MAX_LAYOUT_CONDITION

__all__ = ["MAX_CALIBRATION_DRAWS", "register", "run"]

#: Most draws of the calibration Monte Carlo (each one inverts a whole record).
MAX_CALIBRATION_DRAWS = 100_000


def register(subparsers: Any) -> None:
    """Add ``seislvl calibration`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "calibration",
        help="calibration-error Monte Carlo (Table 3)",
        description="Draw Table 3's calibration errors of the six sensors, recover the LVL "
        "motion of an HP3 record with each draw, and give the RMS error ratios, the spread "
        "of the phase velocity (platform and ground motion, Fig. 26) and the largest error "
        "sources.",
        example="seislvl calibration --draws 50 --plot cal.png",
        handler=run,
        outputs={"plot": "plot"},
    )
    p.add_argument(
        "--draws",
        type=number(1, MAX_CALIBRATION_DRAWS, integer=True),
        default=CALIBRATION_DRAWS,
        help=f"number of draws, at most {MAX_CALIBRATION_DRAWS} (default {CALIBRATION_DRAWS})",
    )
    p.add_argument(
        "--distance",
        type=DISTANCE,
        help="HP3 distance [m] (default 1.128, the Fig. 24 geometry)",
    )
    add_seed_arg(p)
    add_config_args(p)
    add_layout_arg(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar (default: shown)")
    p.add_argument(
        "--force",
        action="store_true",
        help=f"run a layout whose cond(T) at 15 Hz exceeds {MAX_LAYOUT_CONDITION:g} (default: "
        "refused)",
    )
    add_json_arg(p, "the summary")
    add_plot_arg(p, "the phase-velocity histograms (Fig. 26)")


def run(args: argparse.Namespace) -> CommandOutput:
    """The calibration-error Monte Carlo and its summary."""
    from seislvl.frequency import inversion_quality
    from seislvl.plotting import plot_phase_velocity_histograms
    from seislvl.rotation import calibration_monte_carlo, hp3_wavefield

    layout = layout_from_args(args)
    quality = inversion_quality(layout)
    rec = hp3_wavefield(distance_m=args.distance, seed=args.seed)
    res = calibration_monte_carlo(
        config_from_args(args), rec, layout=layout, draws=args.draws, seed=args.seed,
        progress=False if args.quiet else None, force=args.force,
    )  # fmt: skip
    return CommandOutput.of(
        res,
        data={**res.to_dict(), "inversion": quality.to_dict()},
        lines=[*res.format_text().splitlines(), quality.format_text()],
        plots=[("", lambda: plot_phase_velocity_histograms(res))],
    )
