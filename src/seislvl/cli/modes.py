"""``seislvl modes``: all eigenmodes of a configuration, or the resonances with their Q on a
physical ground."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import (
    add_command,
    add_config_args,
    add_ground_arg,
    add_json_arg,
    config_from_args,
    ground_from_args,
    instrument_from_args,
    model_name,
    refuse,
)
from seislvl.cli.emit import CommandOutput

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl modes`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "modes",
        help="all eigenmodes of a configuration (with --ground: frequencies and Q)",
        description="Every eigenmode of the 21-DOF model (Sect. 4): frequency, label, the "
        "platform's share of the kinetic energy and of its horizontal translation, and the "
        "azimuth of that translation; the horizontal resonances are starred. With --ground: "
        "the horizontal resonances on that physical ground, each with its Q (complex "
        "eigenvalues of the frequency-dependent problem, checked by the half-power width) and "
        "the shares of radiation, ground and structural damping.",
        example="seislvl modes --preset fig14 --set kh_g=2e5",
        handler=run,
    )
    add_config_args(p)
    add_ground_arg(p)
    p.add_argument(
        "--all",
        action="store_true",
        help="with --ground: every mode, not only the horizontal pair (default: the pair)",
    )
    p.add_argument(
        "--instrument",
        metavar="NAME|FILE.toml",
        help="the modes of a described instrument (see `seislvl instruments`: a shipped "
        "name, built on the configuration, or a TOML description): each mode's frequency and "
        "where its kinetic energy lies; with --ground, its resonances and Q on its feet's "
        "impedances (a shipped lander, plate or tripod on its own feet, a file on the "
        "ground's foot) (default: the LVL's 21-DOF model)",
    )
    p.add_argument(
        "--translation-only",
        action="store_true",
        help="the 12-DOF translation-only model of Sect. 4.2 (default: with rotations)",
    )
    add_json_arg(p, "the modes")


def run(args: argparse.Namespace) -> CommandOutput:
    """Every eigenmode of the configuration, the horizontal pair starred; or, on a physical
    ground, the resonances with their Q."""
    config = config_from_args(args)
    ground = ground_from_args(args)
    if args.instrument is not None:
        return _instrument(args, config, ground)
    if ground is None:
        if args.all:
            raise refuse("--all", True, "only with --ground (every mode is listed without it)")
        from seislvl.model import eigenmodes

        return CommandOutput.of(eigenmodes(config, rotations=not args.translation_only))
    if args.translation_only:
        raise refuse("--translation-only", True, "not with --ground (the physical ground "
                     "acts on the rotations)")  # fmt: skip
    from seislvl.frequency.damped_modes import damped_modes

    out = CommandOutput.of(
        damped_modes(config, ground, which="all" if args.all else "horizontal"), plots=()
    )
    out.lines = [f"LVL: {model_name(args)}", *out.lines]
    return out


def _instrument(args: argparse.Namespace, config: Any, ground: Any) -> CommandOutput:
    """The modes of ``--instrument`` (a shipped name built on ``config``, or a file); with
    ``--ground``, its resonances with their Q on that physical ground
    (:func:`seislvl.frequency.instrument_ground.instrument_damped_modes`)."""
    if args.translation_only:
        raise refuse("--translation-only", True, "not with --instrument (a described "
                     "instrument keeps the degrees of freedom its bodies name)")  # fmt: skip
    instrument = instrument_from_args(args, config)
    if ground is None:
        if args.all:
            raise refuse("--all", True, "only with --ground (every mode is listed without it)")
        from seislvl.model.instrument_modes import instrument_modes

        return CommandOutput.of(instrument_modes(instrument))
    from seislvl.frequency.instrument_ground import instrument_damped_modes

    out = CommandOutput.of(instrument_damped_modes(
        instrument, ground, which="all" if args.all else "horizontal"), plots=())  # fmt: skip
    out.lines = [f"instrument {instrument.name} on its feet's impedances", *out.lines]
    return out
