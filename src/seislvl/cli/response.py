"""``seislvl response``: append the LVL stage to a channel's instrument response."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from seislvl.cli.common import (
    FINITE,
    add_command,
    add_config_args,
    add_data_arg,
    add_json_arg,
    config_from_args,
    data_file,
    number,
    refuse,
    renamed_fields,
)
from seislvl.cli.emit import CommandOutput, Written

__all__ = ["register", "run"]

_FIELDS = {"seed_id": "--channel", "sensor": "--sensor", "time": "--time"}


def register(subparsers: Any) -> None:
    """Add ``seislvl response`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "response",
        help="append the LVL stage to a channel's response",
        description="Append the LVL as the first stage (minimal poles and zeros, the sensor "
        "axis from the channel's azimuth and dip) to one channel's response; the file is read "
        "back with ObsPy and written only if it is within --gain-tol / --phase-tol of the "
        "model (2 % / 2 deg).",
        example="seislvl response --inventory XB.ELYSE.03.BH_inventory.xml "
        "--channel XB.ELYSE.03.BHU -o bhu_lvl.xml",
        handler=run,
        outputs={"output": "file"},
    )
    add_config_args(p)
    p.add_argument(
        "--inventory",
        type=Path,
        required=True,
        metavar="FILE",
        help="StationXML or RESP file, required (a bare name is also looked up in the data folder)",
    )
    add_data_arg(p)
    p.add_argument(
        "--channel",
        metavar="NET.STA.LOC.CHA",
        help="the channel (default: the file's only channel)",
    )
    p.add_argument(
        "--sensor",
        help="sensor of the layout the channel records (default: VBB U/V/W from the channel "
        "code; e.g. SP1 for the vertical SP, EHU on InSight)",
    )
    p.add_argument(
        "--ignore-orientation",
        action="store_true",
        help="keep the layout's sensor axis instead of the inventory's azimuth and dip "
        "(default: the inventory's)",
    )
    p.add_argument(
        "--x-azimuth",
        type=FINITE,
        help="geographic azimuth of the LVL +X axis [deg], to place the inventory's azimuths "
        "in the LVL frame (default 0)",
    )
    p.add_argument(
        "--gain-tol",
        type=number(0.001, 50.0, what="[%]"),
        default=2.0,
        help="largest gain error of the stage read back against the model [%%] (default 2)",
    )
    p.add_argument(
        "--phase-tol",
        type=number(0.01, 90.0, what="[deg]"),
        default=2.0,
        help="largest phase error [deg] (default 2)",
    )
    p.add_argument(
        "--time",
        metavar="T",
        help="the channel epoch in force at this UTC time (a file may hold several, each with "
        "its own response; default the first); only that epoch gets the LVL stage",
    )
    p.add_argument(
        "--fit",
        choices=("auto", "state-space", "refit"),
        default="auto",
        help="the stage's zeros and gain: the viscous stand-in's state space, or refitted to "
        "the hysteretic model with its poles kept; auto (default) refits only where the state "
        "space is outside --gain-tol/--phase-tol (overlapping modes: fig14, table1-5)",
    )
    add_json_arg(p, "the stage and its verification")
    p.add_argument(
        "-o", "--output", required=True, metavar="OUT.xml", help="StationXML to write, required"
    )


def run(args: argparse.Namespace) -> CommandOutput:
    """The LVL stage appended to the channel's response, written and verified."""
    from seislvl.response import lvl_channel_export, read_channel_response, write_lvl_inventory

    if args.x_azimuth is not None and args.ignore_orientation:
        raise refuse(
            "--x-azimuth", args.x_azimuth, "only with the inventory's orientation (not with "
            "--ignore-orientation)",
        )  # fmt: skip
    config = config_from_args(args)
    with renamed_fields(_FIELDS):
        cr = read_channel_response(data_file(args.inventory, args), args.channel, time=args.time)
        export = lvl_channel_export(
            config,
            cr,
            sensor=args.sensor,
            use_orientation=not args.ignore_orientation,
            x_azimuth_deg=0.0 if args.x_azimuth is None else args.x_azimuth,
            fit=args.fit.replace("-", " "),
            gain_tol=args.gain_tol / 100,
            phase_tol_deg=args.phase_tol,
        )
    with renamed_fields({"gain_tol": "--gain-tol", "phase_tol_deg": "--phase-tol"}):
        check = write_lvl_inventory(
            export, args.output, gain_tol=args.gain_tol / 100, phase_tol_deg=args.phase_tol
        )
    lines = [*export.format_text().splitlines(), check.format_text()]
    return CommandOutput(
        data={"output": str(args.output), **export.to_dict(), "verification": check.to_dict()},
        lines=lines,
        written=[Written(args.output, f"StationXML, {cr.seed_id} with the LVL stage")],
    )
