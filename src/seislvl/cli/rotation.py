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
from seislvl.errors import ConfigError
from seislvl.io_safe import atomic_path

__all__ = ["register", "run"]

_FIELDS = {"band_hz": "--band"}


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
        "written with -o. The phase velocity of Eq. 20 is fitted on the platform motion and "
        "with the LVL response removed (ground).",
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
        help="with -o: which rotation to write, the platform's (Eq. 22 inverted) or the "
        "ground's (the LVL's mechanical response of the configuration removed) (default "
        "platform)",
    )
    add_data_arg(p)
    add_config_args(p)
    add_layout_arg(p)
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


def _layout(args: argparse.Namespace) -> tuple[Any, str]:
    """The layout (with the inventory's VBB orientations) and how it was made, in words."""
    import obspy

    from seislvl.frequency import layout_from_inventory

    layout = layout_from_args(args)
    orientation = "default layout" if args.layout is None else f"layout {args.layout}"
    if args.inventory is None:
        return layout, orientation
    path = data_file(args.inventory, args)
    try:
        inv = obspy.read_inventory(str(path))
    except Exception as exc:  # ObsPy raises many types for unreadable files
        raise ConfigError("--inventory", str(path), f"a StationXML file ({exc})") from None
    x_azimuth = 0.0 if args.x_azimuth is None else args.x_azimuth
    layout = layout_from_inventory(inv, x_azimuth_deg=x_azimuth, base=layout)
    orientation += (
        f", VBB U/V/W azimuths and dips from {path.name} (LVL +X at azimuth {x_azimuth:g} deg)"
    )
    return layout, orientation


def _write_rotation(args: argparse.Namespace, pv: Any, stream: Any) -> Written:
    from seislvl.rotation import LVLMotion, rotation_stream

    frame = args.frame or "platform"
    motion = pv.motion
    if frame == "ground":
        g = pv.ground_motion
        motion = LVLMotion(motion.fs_hz, g.acceleration, g.rotation_rate, motion.outputs)
    rot = rotation_stream(motion, network=stream[0].stats.network, station=stream[0].stats.station)
    with atomic_path(args.output, "--output") as tmp:
        rot.write(str(tmp), format="MSEED", encoding="FLOAT64")
    return Written(args.output, f"{frame} rotation rates about X, Y, Z [rad/s] (?J1, ?J2, ?JZ)")


def run(args: argparse.Namespace) -> CommandOutput:
    """Phase velocities from an HP3 directory or six recorded channels (and, with
    ``-o``, the rotation rates)."""
    from seislvl.frequency import inversion_quality
    from seislvl.records import read_record
    from seislvl.rotation import (
        check_feet,
        phase_velocities_from_hp3,
        phase_velocities_from_six_channels,
        read_hp3,
        record_geometry,
    )

    six_channels = args.records.is_file()
    _check(args, six_channels)
    layout, orientation = _layout(args)
    band = (args.band[0], args.band[1])
    quality = inversion_quality(layout)
    out: dict[str, Any] = {"band_hz": list(band), "sensor_orientation": orientation}
    written, plots = [], []
    if six_channels:
        with renamed_fields({"record": "RECORDS"}):
            stream = read_record(args.records)
        beside = record_geometry(args.records)  # the hp3.json `seislvl hp3` wrote, if any
        azimuth, azimuth_from = _source_azimuth(args, beside)
        config = config_from_args(args)
        if beside is not None:  # the LVL response is removed at the configuration's feet
            check_feet(config, beside.feet_xy_m, what=str(beside.path))
        with renamed_fields(_FIELDS):
            pv = phase_velocities_from_six_channels(
                config, stream, layout=layout, band_hz=band,
                source_azimuth_deg=azimuth,
            )  # fmt: skip
        out["source_azimuth_deg"] = azimuth
        out["source_azimuth_from"] = azimuth_from
        out.update(pv.to_dict())
        out["frame_written"] = (args.frame or "platform") if args.output is not None else None
        head = f"sensor orientations: {orientation}; six channels at {pv.motion.fs_hz:g} sps"
        if args.output is not None:
            written.append(_write_rotation(args, pv, stream))
    else:
        rec = read_hp3(str(args.records))
        with renamed_fields(_FIELDS):
            pv = phase_velocities_from_hp3(
                config_from_args(args), rec, layout=layout, band_hz=band,
                geometric_correction=not args.no_correction,
            )  # fmt: skip
        out.update(pv.to_dict())
        head = f"sensor orientations: {orientation}"
        plots.append(("", lambda: pv.plot().figure))
    out["inversion"] = quality.to_dict()
    if written:
        out["wrote"] = str(args.output)
    lines = [head, *pv.format_text().splitlines(), quality.format_text()]
    return CommandOutput(data=out, lines=lines, plots=plots, written=written)


def _source_azimuth(args: argparse.Namespace, beside: Any) -> tuple[float, str]:
    """The source azimuth [deg] and where it came from: ``--source-azimuth``, the
    ``hp3.json`` that ``seislvl hp3`` wrote beside the record, or the Fig. 24 default."""
    if args.source_azimuth is not None:
        return float(args.source_azimuth), "--source-azimuth"
    if beside is not None:
        return beside.source_azimuth_deg, str(beside.path)
    return FIG24_AZIMUTH_DEG, "default (Fig. 24)"
