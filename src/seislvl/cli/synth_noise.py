"""``seislvl synth-noise``: a synthetic lab record, ambient noise through the LVL (Sect. 3.3)."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import (
    FINITE,
    FREQ_MAX_HZ,
    POSITIVE,
    add_command,
    add_config_args,
    add_seed_arg,
    config_from_args,
    number,
    renamed_fields,
)
from seislvl.cli.emit import CommandOutput, Written
from seislvl.defaults import LAB_RECORD_BYTES_PER_SAMPLE, LAB_RECORD_MAX_SAMPLES
from seislvl.io_safe import atomic_dir

__all__ = ["SYNTH_BYTES_PER_SAMPLE", "SYNTH_MAX_SAMPLES", "register", "run"]

#: Most samples per channel of ``seislvl synth-noise`` (``--hours`` x 3600 x ``--fs``): 48 h
#: at 200 sps (:data:`seislvl.defaults.LAB_RECORD_MAX_SAMPLES`).
SYNTH_MAX_SAMPLES = LAB_RECORD_MAX_SAMPLES
#: MiniSEED written by ``synth-noise`` per sample per channel [bytes]
#: (:data:`seislvl.defaults.LAB_RECORD_BYTES_PER_SAMPLE`).
SYNTH_BYTES_PER_SAMPLE = LAB_RECORD_BYTES_PER_SAMPLE
#: Library parameters -> the options that set them, in messages.
_FIELDS = {"hours": "--hours", "directory": "--output"}


def register(subparsers: Any) -> None:
    """Add ``seislvl synth-noise`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "synth-noise",
        help="synthetic lab record: ambient noise through the LVL",
        description="A synthetic lab record: coloured ambient noise recorded by a reference "
        "sensor on the ground (DIR/REF.mseed) and, through the LVL model, by a test sensor on "
        "the platform (DIR/LVL.mseed), written hour by hour; other files in DIR are kept.",
        example="seislvl synth-noise --preset fig14 --hours 0.25 --rotate 10 -o rec",
        handler=run,
        outputs={"output": "dir"},
    )
    add_config_args(p)
    p.add_argument(
        "--hours",
        type=POSITIVE,
        default=1.0,
        help=f"record length [h] (default 1); at most {SYNTH_MAX_SAMPLES:.3g} samples per "
        f"channel (48 h at 200 sps; about {SYNTH_BYTES_PER_SAMPLE} bytes of MiniSEED per "
        "sample)",
    )
    p.add_argument(
        "--fs",
        type=number(0, FREQ_MAX_HZ, lo_open=True, what="[Hz]"),
        default=200.0,
        help="sampling rate [Hz] (default 200)",
    )
    p.add_argument(
        "--rotate",
        type=FINITE,
        default=0.0,
        help="rotation of the test sensor about the vertical [deg] (default 0)",
    )
    add_seed_arg(p)
    p.add_argument(
        "-o", "--output", required=True, metavar="DIR", help="folder to write into, required"
    )


def run(args: argparse.Namespace) -> CommandOutput:
    """The synthetic lab record, written into ``-o DIR``."""
    from seislvl.records import check_lab_record_size, write_lab_record

    with renamed_fields(_FIELDS):
        check_lab_record_size(args.output, hours=args.hours, fs_hz=args.fs, rate_name="--fs")
    config = config_from_args(args)
    with atomic_dir(args.output, "--output") as tmp:
        names = [
            p.name
            for p in write_lab_record(
                config, tmp, hours=args.hours, fs_hz=args.fs, rotate_deg=args.rotate,
                seed=args.seed,
            )
        ]  # fmt: skip
    test, ref = (args.output / name for name in names)
    return CommandOutput(
        lines=[
            f"synthetic lab record: {args.hours:g} h at {args.fs:g} sps, test sensor rotated "
            f"{args.rotate:g} deg"
        ],
        written=[
            Written(test, "the test sensor on the LVL"),
            Written(ref, "the reference sensor on the ground"),
        ],
    )
