"""``seislvl rotation``: rotation and phase velocity from HP3 records or six SEIS channels (Sect.
5.2, Eqs. 20-22)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from seislvl.cli.common import (
    FINITE,
    FREQ,
    add_command,
    add_config_args,
    add_data_arg,
    add_json_arg,
    add_layout_arg,
    add_plot_arg,
    config_from_args,
    data_file,
    layout_from_args,
    refuse,
    renamed_fields,
)
from seislvl.cli.emit import CommandOutput, Written
from seislvl.defaults import FIG24_AZIMUTH_DEG, PHASE_BAND_HZ, format_band

__all__ = ["register", "run"]

#: Library parameters -> the options (or argument) that set them, in messages.
_FIELDS = {
    "band_hz": "--band",
    "path": "RECORDS",
    "inventory_path": "--inventory",
    "rotation_path": "--output",
}

#: The plausibility checks of :mod:`seislvl.rotation.plausibility`, for the help (the parser
#: loads no numerical package, so the limits are written out; a test holds them to the
#: library's constants).
PLAUSIBILITY_HELP = (
    "A velocity is marked reliable only if it is physically plausible: no channel stuck (one "
    "run of equal samples over 5 % of the record) or clipped (1 % of its samples at its "
    "extremes); the six channels' RMS in the band within a ratio of 1e+05 (mixed units: "
    "nm/s^2 beside m/s^2 is 1e9); the six channels moving as one rigid platform (a rigid-body "
    "residual, the share of the band-passed outputs that no rigid translation explains, of at "
    "most 0.3: a flipped sign gives 0.3-0.9, a rigid platform about omega * 7 cm / c, so waves "
    "slower than about 60 m/s at 40 Hz fail too); and c within 20-10000 m/s (regolith to "
    "rock). A failing check is named with its value and limit (problem in --json); the "
    "command still succeeds."
)


def register(subparsers: Any) -> None:
    """Add ``seislvl rotation`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "rotation",
        help="rotation and phase velocity from HP3 records or six SEIS channels",
        description="RECORDS is a directory written by `seislvl hp3` (ground motion at the "
        "feet: rotation from the feet and from the modelled six sensors), or a MiniSEED file "
        "with the six SEIS channels (VBB U/V/W at location 0x, SP1-SP3 as ?HU/?HV/?HW at "
        "6x, in m/s^2): Eq. 22 is inverted with the layout and the rotation rates can be "
        "written with -o. The phase velocity of Eq. 20 is fitted in the ground frame (the "
        "LVL response removed) and on the platform motion, which is marked not a phase "
        "velocity when the LVL's rocking modes bias it by more than 5 % (-(f/f_r)^2 at the "
        "band centre) or lie in the band; its error bar includes that bias. " + PLAUSIBILITY_HELP,
        example="seislvl rotation hp3/six_sensors.mseed -o rot.mseed",
        handler=run,
        outputs={"output": "file", "plot": "plot"},
    )
    p.add_argument(
        "records", type=Path, help="`seislvl hp3` directory or six-channel MiniSEED file"
    )
    p.add_argument(
        "--band",
        type=FREQ,
        nargs=2,
        default=list(PHASE_BAND_HZ),
        metavar=("FMIN", "FMAX"),
        help=f"band-pass of the fits [Hz] (default {format_band(PHASE_BAND_HZ)})",
    )
    p.add_argument(
        "--no-correction",
        action="store_true",
        help="HP3 directories: no 1/sqrt(r) geometric-spreading correction of the feet "
        "(default: corrected, Eq. 21)",
    )
    p.add_argument(
        "--inventory",
        type=Path,
        metavar="FILE.xml",
        help="StationXML: take the VBB U/V/W azimuths and dips from it (Eq. 22 inverted with "
        "them; default: the layout's)",
    )
    p.add_argument(
        "--x-azimuth",
        type=FINITE,
        help="with --inventory: geographic azimuth of the LVL +X axis [deg] (default 0)",
    )
    p.add_argument(
        "--source-azimuth",
        type=FINITE,
        help="six-channel records: source azimuth from +X [deg], for the transverse axis "
        "(default: the source of an hp3.json beside the record, else "
        f"{FIG24_AZIMUTH_DEG:g}, HP3 in the Fig. 24 geometry)",
    )
    p.add_argument(
        "-o",
        "--output",
        metavar="ROT.mseed",
        help="six-channel records: write the rotation rates (?J1, ?J2, ?JZ) as MiniSEED "
        "(default: none)",
    )
    p.add_argument(
        "--frame",
        choices=("platform", "ground"),
        help="with -o: which rotation to write, the ground's (the LVL's mechanical response "
        "of the configuration removed) or the platform's (Eq. 22 inverted; biased by the "
        "LVL's rocking modes) (default ground)",
    )
    add_data_arg(p)
    add_config_args(p)
    add_layout_arg(p, inventory=False)
    add_json_arg(p, "the phase velocities")
    add_plot_arg(p, "HP3 directories: the fit from the feet (Fig. 23)")


def _check(args: argparse.Namespace, six_channels: bool) -> None:
    """Refuse the options this kind of record would not use."""
    if args.x_azimuth is not None and args.inventory is None:
        raise refuse("--x-azimuth", args.x_azimuth, "only with --inventory FILE.xml")
    if args.data is not None and args.inventory is None:
        raise refuse("--data", args.data, "only with --inventory (where it is looked up)")
    if args.frame is not None and args.output is None:
        raise refuse("--frame", args.frame, "only with -o ROT.mseed")
    if six_channels:
        if args.no_correction:
            raise refuse("--no-correction", True, "only with an HP3 directory (the feet)")
        if args.plot is not None:
            raise refuse("--plot", args.plot, "only with an HP3 directory (the feet's fit)")
        return
    for option, value in (("--output", args.output), ("--source-azimuth", args.source_azimuth)):
        if value is not None:
            raise refuse(option, value, "only with a six-channel MiniSEED record (not a folder)")


def run(args: argparse.Namespace) -> CommandOutput:
    """Phase velocities from an HP3 directory or six recorded channels (and, with
    ``-o``, the rotation rates)."""
    from seislvl.rotation import phase_velocities_from_records

    _check(args, args.records.is_file())
    inventory = None if args.inventory is None else data_file(args.inventory, args)
    with renamed_fields(_FIELDS):
        result = phase_velocities_from_records(
            config_from_args(args), args.records, layout=layout_from_args(args),
            layout_name="default layout" if args.layout is None else f"layout {args.layout}",
            band_hz=(args.band[0], args.band[1]), source_azimuth_deg=args.source_azimuth,
            source_azimuth_from="--source-azimuth", geometric_correction=not args.no_correction,
            inventory_path=inventory, x_azimuth_deg=args.x_azimuth, rotation_path=args.output,
            frame=args.frame or "ground",
        )  # fmt: skip
    written = []
    if result.rotation_path is not None:
        what = f"{result.frame_written} rotation rates about X, Y, Z [rad/s] (?J1, ?J2, ?JZ)"
        written.append(Written(result.rotation_path, what))
    return CommandOutput.of(result, written=written)
