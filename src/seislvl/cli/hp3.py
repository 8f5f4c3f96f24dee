"""``seislvl hp3``: synthetic HP3 Rayleigh waves at the LVL feet, and the six sensor outputs
(Sect. 5.2, Fig. 24)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from seislvl.cli.common import (
    DISTANCE,
    FINITE,
    SPEED,
    DeprecatedAlias,
    add_command,
    add_config_args,
    add_layout_arg,
    add_seed_arg,
    config_from_args,
    layout_from_args,
)
from seislvl.cli.emit import CommandOutput, Written
from seislvl.defaults import FIG24_AZIMUTH_DEG, FIG24_FOOT_SPREAD_DEG, SURFACE_WAVE_SPEED_M_S
from seislvl.io_safe import atomic_dir

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl hp3`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "hp3",
        help="synthetic HP3 Rayleigh waves at the LVL feet",
        description="Rayleigh waves from the HP3 mole at the three feet (DIR/hp3_feet.mseed, "
        "the geometry in DIR/hp3.json) and the six sensor outputs they give through the LVL "
        "model (DIR/six_sensors.mseed, input of `seislvl rotation`); other files in DIR are "
        "kept.",
        example="seislvl hp3 --distance 50 --seed 2 -o hp3",
        handler=run,
        outputs={"output": "dir"},
    )
    p.add_argument(
        "--distance",
        type=DISTANCE,
        help="source distance from the LVL centre [m] (default: the Fig. 24 geometry on the "
        "configuration's leg circle, HP3 seeing feet 2 and 3 "
        f"{FIG24_FOOT_SPREAD_DEG:g} deg off foot 1)",
    )
    p.add_argument(
        "--source-azimuth",
        "--azimuth",
        dest="source_azimuth",
        type=FINITE,
        action=DeprecatedAlias,
        old="--azimuth",
        new="--source-azimuth",
        default=FIG24_AZIMUTH_DEG,
        help=f"source azimuth from +X [deg] (default {FIG24_AZIMUTH_DEG:g}: opposite foot 1, "
        "Fig. 24; --azimuth is its old name, deprecated)",
    )
    p.add_argument(
        "--c",
        type=SPEED,
        default=SURFACE_WAVE_SPEED_M_S,
        help=f"phase velocity [m/s] (default {SURFACE_WAVE_SPEED_M_S:g})",
    )
    add_seed_arg(p)
    p.add_argument(
        "-o", "--output", required=True, metavar="DIR", help="folder to write into, required"
    )
    add_config_args(p)
    add_layout_arg(p)


def run(args: argparse.Namespace) -> CommandOutput:
    """The HP3 wavefield and the six sensor outputs, written into ``-o DIR``."""
    from seislvl.rotation import (
        hp3_wavefield,
        lvl_motion_from_sensors,
        six_sensor_stream,
        write_hp3,
    )

    config, layout = config_from_args(args), layout_from_args(args)
    rec = hp3_wavefield(
        distance_m=args.distance,
        azimuth_deg=args.source_azimuth,
        phase_velocity=args.c,
        seed=args.seed,
        leg_circle_radius_m=config.leg_circle_radius_m,  # the feet of the LVL it drives
    )
    motion = lvl_motion_from_sensors(config, rec, layout=layout)
    with atomic_dir(args.output, "--output") as tmp:
        names = [Path(p).name for p in write_hp3(rec, str(tmp))]
        six_sensor_stream(motion.outputs, motion.fs_hz).write(
            str(tmp / "six_sensors.mseed"), format="MSEED", encoding="FLOAT64"
        )
    mseed, meta = (args.output / name for name in names)
    return CommandOutput(
        lines=rec.format_text().splitlines(),
        written=[
            Written(mseed, "ground displacement at the three feet [m]"),
            Written(meta, "the geometry (feet, source, phase velocity)"),
            Written(
                args.output / "six_sensors.mseed",
                f"the six sensor outputs [m/s^2] at {motion.fs_hz:g} sps through the LVL model "
                "(VBB U/V/W at location 02, SP1-SP3 as ?HU/?HV/?HW at 65)",
            ),
        ],
    )
