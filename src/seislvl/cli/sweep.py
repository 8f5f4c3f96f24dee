"""``seislvl sweep``: the horizontal frequencies against one parameter (Figs. 12, 16)."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from seislvl.cli.common import (
    FINITE,
    add_command,
    add_config_args,
    add_json_arg,
    add_plot_arg,
    config_from_args,
    number,
    refuse,
)
from seislvl.cli.emit import CommandOutput
from seislvl.defaults import SWEEP_PARAMETERS

__all__ = ["SWEEP_MAX_POINTS", "register", "run"]

#: Most points of ``seislvl sweep --n`` (one eigenvalue problem each).
SWEEP_MAX_POINTS = 10_000


def _ranges() -> str:
    return ", ".join(
        f"{name} {lo:g}-{hi:g} {unit}{' log' if log else ''}"
        for name, (unit, lo, hi, log) in SWEEP_PARAMETERS.items()
    )


def register(subparsers: Any) -> None:
    """Add ``seislvl sweep`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "sweep",
        help="horizontal frequencies against one parameter",
        description="The two horizontal resonances (and every mode) along one parameter "
        f"of the configuration; the default ranges: {_ranges()} (log: log-spaced). Steps "
        "where the pair passes to another branch are marked.",
        example="seislvl sweep kh_g --min 1e4 --max 1e7 --n 31 --plot sweep.png",
        handler=run,
        outputs={"plot": "plot"},
    )
    p.add_argument(
        "parameter",
        choices=list(SWEEP_PARAMETERS),
        help="the parameter swept: " + ", ".join(SWEEP_PARAMETERS),
    )
    add_config_args(p)
    units = "[the parameter's unit: kg, m, N/m or N m/rad]"
    p.add_argument(
        "--min", type=FINITE, help=f"first value {units} (default: the parameter's range)"
    )
    p.add_argument(
        "--max", type=FINITE, help=f"last value {units} (default: the parameter's range)"
    )
    p.add_argument(
        "--n",
        type=number(2, SWEEP_MAX_POINTS, integer=True),
        default=21,
        help=f"number of values, 2 to {SWEEP_MAX_POINTS} (default 21)",
    )
    add_json_arg(p, "the sweep")
    add_plot_arg(p, "frequencies against the parameter")


def _values(args: argparse.Namespace) -> np.ndarray:
    from seislvl.model.sweeps import default_sweep_values

    values = default_sweep_values(args.parameter, n=args.n)
    if args.min is None and args.max is None:
        return values
    lo = float(values[0] if args.min is None else args.min)
    hi = float(values[-1] if args.max is None else args.max)
    log = SWEEP_PARAMETERS[args.parameter][3]
    if lo == hi:
        raise refuse("--min/--max", (lo, hi), "two different values")
    if log and (lo <= 0 or hi <= 0):
        raise refuse("--min/--max", (lo, hi), f"> 0 for {args.parameter} (log-spaced)")
    return np.geomspace(lo, hi, args.n) if log else np.linspace(lo, hi, args.n)


def run(args: argparse.Namespace) -> CommandOutput:
    """The modes along the swept parameter (Figs. 12, 16)."""
    from seislvl.model import sweep

    return CommandOutput.of(sweep(config_from_args(args), args.parameter, _values(args)))
