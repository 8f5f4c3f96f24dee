"""``seislvl fetch``: download InSight metadata (and waveforms) over FDSN."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import add_command, number, refuse
from seislvl.cli.emit import CommandOutput, Written
from seislvl.io_safe import atomic_path

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl fetch`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "fetch",
        help="download InSight metadata (and waveforms) over FDSN",
        description="Download the channels' StationXML with responses (and, with "
        "--start/--end, the raw waveforms) over FDSN with ObsPy into DIR, named as in the "
        "shared data; then use --data DIR. Without network: one error line, exit 2.",
        example="seislvl fetch --channel 'BH?' --start 2019-05-22T23:19:27 "
        "--end 2019-05-23T02:24:23 -o insight",
        handler=run,
        outputs={"output": "dir"},
    )
    p.add_argument("--network", default="XB", help="network code (default XB)")
    p.add_argument("--station", default="ELYSE", help="station code (default ELYSE)")
    p.add_argument("--location", default="03", help="location code (default 03)")
    p.add_argument("--channel", default="BH?", help="channel code, wildcards allowed (default BH?)")
    p.add_argument(
        "--data-centre",
        default="IPGP",
        help="FDSN data centre: IPGP, IRIS or a URL (default IPGP)",
    )
    p.add_argument(
        "--timeout",
        type=number(0, 3600, lo_open=True, what="[s]"),
        default=60.0,
        help="time allowed per request [s] (default 60)",
    )
    p.add_argument(
        "--start",
        help="also fetch the raw waveforms from this time, ISO 8601, with --end (default: "
        "metadata only)",
    )
    p.add_argument(
        "--end", help="end time of the waveforms, ISO 8601, with --start (default: none)"
    )
    p.add_argument(
        "-o", "--output", required=True, metavar="DIR", help="folder to write into, required"
    )


def run(args: argparse.Namespace) -> CommandOutput:
    """The inventory (and waveforms) downloaded into ``-o DIR``."""
    from seislvl.data import DATA_ENV
    from seislvl.response import fetch_inventory, fetch_waveforms

    if (args.start is None) != (args.end is None):
        raise refuse("--start/--end", (args.start, args.end), "both or neither")
    where = dict(
        network=args.network,
        station=args.station,
        location=args.location,
        channel=args.channel,
        data_centre=args.data_centre,
        timeout_s=args.timeout,
    )
    stem = f"{args.network}.{args.station}.{args.location}.{args.channel.rstrip('?*')}"
    inv = fetch_inventory(**where)
    args.output.mkdir(parents=True, exist_ok=True)
    xml = args.output / f"{stem}_inventory.xml"
    with atomic_path(xml, "--output") as tmp:
        inv.write(str(tmp), format="STATIONXML")
    n = sum(len(sta) for net in inv for sta in net)
    written = [Written(xml, f"{n} channel(s) with responses from {args.data_centre}")]
    if args.start is not None:
        st = fetch_waveforms(args.start, args.end, **where)
        mseed = args.output / f"{stem}_raw.mseed"
        with atomic_path(mseed, "--output") as tmp:
            st.write(str(tmp), format="MSEED")
        samples = sum(tr.stats.npts for tr in st)
        written.append(Written(mseed, f"{len(st)} trace(s), {samples} samples"))
    return CommandOutput(
        lines=[f"use it with --data {args.output} or {DATA_ENV}={args.output}"], written=written
    )
