"""``seislvl resonance``: the LVL resonances from a test (and a reference) record (Sects.
3.3-3.4)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from seislvl.cli.common import (
    FREQ,
    MAX_DRAWS,
    POSITIVE,
    add_command,
    add_config_args,
    add_data_arg,
    add_json_arg,
    add_plot_arg,
    compact,
    config_from_args,
    data_file,
    model_name,
    number,
    refuse,
    renamed_fields,
)
from seislvl.cli.emit import CommandOutput
from seislvl.defaults import PICK_BAND_HZ, PICK_INVERSION_DRAWS, format_band

__all__ = ["register", "run"]

#: Library fields named by the options that set them.
_FIELDS = {
    "dask": "--dask",
    "window_s": "--window",
    "inventory": "--inventory",
    "start/end": "--start/--end",
    "seed_id": "TEST/--reference",
}


def register(subparsers: Any) -> None:
    """Add ``seislvl resonance`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "resonance",
        help="LVL resonances from a test (and reference) record",
        description="Pick the two horizontal resonances: from the test/reference transfer "
        "function, or from the test sensor's PSDs without a reference; a record longer than "
        "--window is also tracked window by window (a test and a reference file are then "
        "read window by window from disk). The band is first checked against the record's "
        "Nyquist frequency and the resonances the configuration predicts: when they cannot "
        "be in the record, nothing is picked (exit 2) unless --force. Every pick carries its "
        "quality; --invert passes unflagged picks to the inversion.",
        example="seislvl resonance rec/LVL.mseed --reference rec/REF.mseed --window 300 "
        "--plot tf.png",
        handler=run,
        outputs={"plot": "plot"},
    )
    p.add_argument("test", help="MiniSEED of the sensor on the LVL (or NET.STA.LOC.CHA with --sds)")
    p.add_argument(
        "--reference",
        help="MiniSEED of a sensor on the ground, or NET.STA.LOC.CHA with --sds (default: "
        "none, picks from the test sensor's PSDs)",
    )
    p.add_argument(
        "--sds", type=Path, metavar="ROOT", help="read from an SDS archive (default: files)"
    )
    p.add_argument("--start", help="with --sds: start time, ISO 8601 (default: none)")
    p.add_argument("--end", help="with --sds: end time, ISO 8601 (default: none)")
    p.add_argument(
        "--window",
        type=number(0, what="[s]"),
        default=3600.0,
        help="window length for tracking long records [s]; 0 for no tracking (default 3600)",
    )
    p.add_argument("--segment", type=POSITIVE, default=20.0, help="Welch segment [s] (default 20)")
    p.add_argument(
        "--band",
        type=FREQ,
        nargs=2,
        default=list(PICK_BAND_HZ),
        metavar=("FMIN", "FMAX"),
        help=f"picking band [Hz] (default {format_band(PICK_BAND_HZ)})",
    )
    p.add_argument(
        "--inventory",
        type=Path,
        metavar="FILE.xml",
        help="StationXML: rotate raw U/V/W channels to Z/N/E (ObsPy), after dividing by each "
        "channel's sensitivity (default: none; needed for U/V/W records)",
    )
    p.add_argument(
        "--remove-response",
        action="store_true",
        help="with --inventory: remove the whole instrument response (velocity) instead "
        "(default: the sensitivity only)",
    )
    add_data_arg(p)
    p.add_argument(
        "--dask",
        nargs="?",
        const="local",
        metavar="local|ADDRESS",
        help="track the windows on Dask workers, local ones when given bare or a scheduler "
        "ADDRESS (default: no Dask)",
    )
    p.add_argument(
        "--invert",
        action="store_true",
        help="pass the picks to the inversion (default: picks only)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="pick although the resonances cannot be in the record, and invert flagged "
        "picks (default: refuse both)",
    )
    p.add_argument(
        "--draws",
        type=number(1, MAX_DRAWS, integer=True),
        help=f"with --invert: number of draws (default {compact(PICK_INVERSION_DRAWS)}; "
        "100000 with --ground-prior)",
    )
    p.add_argument(
        "--ground-prior",
        metavar="NAME|FILE.toml",
        help="with --invert: invert the picks for the ground's Vs, nu, density and damping "
        "(the joint inversion, seislvl invert ground) with these priors: insight, sect511, "
        "none or a TOML file (default: the springs of Eq. 18)",
    )
    p.add_argument(
        "--sigma-deg",
        type=number(1e-3, 90.0, lo_open=True),
        metavar="S",
        help="with --ground-prior: uncertainty of the picks' directions [deg], which are then "
        "fitted where the feet differ (components 1 and 2 must be the LVL's x and y; "
        "default: directions not used)",
    )
    add_config_args(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar (default: shown)")
    add_json_arg(p, "the picks, their quality and the track")
    add_plot_arg(
        p,
        "the transfer function (or PSDs) with the picks; FILE_track.png: frequency against time",
    )


def _check(args: argparse.Namespace) -> None:
    """Refuse the options this command line would not use."""
    if args.sds is None:
        for option, value in (("--start", args.start), ("--end", args.end)):
            if value is not None:
                raise refuse(option, value, "only with --sds ROOT")
    if args.remove_response and args.inventory is None:
        raise refuse("--remove-response", True, "only with --inventory FILE.xml")
    for option, value in (("--draws", args.draws), ("--ground-prior", args.ground_prior)):
        if value is not None and not args.invert:
            raise refuse(option, value, "only with --invert")
    if args.sigma_deg is not None and args.ground_prior is None:
        raise refuse("--sigma-deg", args.sigma_deg, "only with --ground-prior")
    if args.draws is not None and args.ground_prior is not None and args.draws < 100:
        raise refuse("--draws", args.draws, "at least 100 with --ground-prior")


def run(args: argparse.Namespace) -> CommandOutput:
    """Band check, picks, tracking and, with ``--invert``, the gated inversion; exit
    code 2 with the output when nothing can be picked or the inversion is refused."""
    from seislvl.records import analyse_sources, invert_picks

    _check(args)
    config = config_from_args(args)
    progress = False if args.quiet else None
    sds = args.sds is not None
    with renamed_fields(_FIELDS):
        result = analyse_sources(
            config,
            args.test if sds else data_file(args.test, args),
            None if not args.reference else args.reference if sds
            else data_file(args.reference, args),
            sds_root=args.sds, start=args.start, end=args.end,
            inventory=None if args.inventory is None else data_file(args.inventory, args),
            remove_response=args.remove_response, band_hz=(args.band[0], args.band[1]),
            segment_s=args.segment, window_s=args.window, force=args.force,
            model=model_name(args), progress=progress, dask=args.dask,
        )  # fmt: skip
    analysis = result.analysis
    out = result.to_dict()
    lines = result.format_text().splitlines()
    plots = [("", lambda: result.plot().figure)]
    if analysis.track is not None:
        plots.append(("_track", lambda: analysis.track.plot().figure))
    if analysis.picks is None:
        message = f"seislvl: no picks: {analysis.band_check.statement}"
        return CommandOutput(data=out, lines=lines, plots=plots, code=2, message=message)
    if not args.invert:
        return CommandOutput(data=out, lines=lines, plots=plots)
    if args.ground_prior is not None:
        from seislvl.ground.ground_priors import priors_from_text
        from seislvl.records.ground_picks import invert_picks_for_ground

        inversion: Any = invert_picks_for_ground(
            config, analysis, priors_from_text(args.ground_prior),
            draws=args.draws or 100_000, sigma_deg=args.sigma_deg, force=args.force,
            progress=progress,
        )  # fmt: skip
        return _inverted(inversion, out, lines, plots)
    draws = PICK_INVERSION_DRAWS if args.draws is None else args.draws
    model = model_name(args)
    if args.preset is None and args.config is None:
        model += " (the default: --preset or --config for the LVL that was recorded)"
    inversion = invert_picks(
        config, analysis, draws=draws, force=args.force, progress=progress, model=model
    )
    return _inverted(inversion, out, lines, plots)


def _inverted(inversion: Any, out: dict[str, Any], lines: list[str],
              plots: list[Any]) -> CommandOutput:  # fmt: skip
    """The output of an inversion of the picks, or of its refusal (exit code 2)."""
    out["inversion"] = inversion.to_dict()
    if inversion.refused:
        message = (
            f"seislvl: error: --invert: refused: {'; '.join(inversion.reasons)}; allowed: "
            "unflagged picks (or --force)"
        )
        return CommandOutput(data=out, lines=lines, plots=plots, code=2, message=message)
    lines += inversion.format_text().splitlines()
    return CommandOutput(data=out, lines=lines, plots=plots)
