"""``seislvl tf``: the transfer function ground -> LVL (-> sensors)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from seislvl.cli.common import (
    FREQ,
    DeprecatedAlias,
    add_command,
    add_config_args,
    add_ground_arg,
    add_json_arg,
    add_layout_arg,
    add_plot_arg,
    config_from_args,
    ground_from_args,
    ground_lines,
    instrument_from_args,
    layout_from_args,
    model_name,
    number,
    refuse,
    renamed_fields,
)
from seislvl.cli.emit import CommandOutput, Table
from seislvl.defaults import TF_INPUTS
from seislvl.errors import ConfigError

if TYPE_CHECKING:
    from seislvl.frequency import TransferFunction

__all__ = ["PICKED_INPUT_NOTE", "TF_MAX_POINTS", "register", "run"]

#: Most frequencies of ``seislvl tf --n`` (measured working memory: about 1.3 kB per frequency
#: for the platform, 2.4 kB from the feet: 1.2-2.3 GiB at 1e6).
TF_MAX_POINTS = 1_000_000

_FIELDS = {
    "fmin_hz/fmax_hz": "--fmin/--fmax",
    "output": "--response",
    "input": "--input",
    "inputs": "--input",
}


def register(subparsers: Any) -> None:
    """Add ``seislvl tf`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "tf",
        help="transfer function ground -> LVL (-> sensors)",
        description="Gain and phase from ground motion to the platform (translation of the "
        "assembly CoG and rotation, Eq. 14; rotations in rad/m), to the six SEIS sensors "
        "(Eq. 22 with Eq. 31), to one sensor or to a point of the platform. Without --json "
        "or --csv: the peak gain of each output.",
        example="seislvl tf --response sensors --n 500 --plot sensors.png",
        handler=run,
        outputs={"plot": "plot", "csv": "file"},
    )
    add_config_args(p)
    add_ground_arg(p)
    p.add_argument(
        "--input",
        default="rigid",
        choices=list(TF_INPUTS),
        help="ground motion: the same under all feet (rigid), or under one foot only "
        "(default rigid)",
    )
    p.add_argument(
        "--response",
        "--output",
        dest="response",
        default="platform",
        action=DeprecatedAlias,
        old="--output",
        new="--response",
        help="where the response is taken: platform, sensors (all six), a sensor name (e.g. "
        "SP1, 'VBB U') or a point x,y,z of the platform from the assembly CoG [m] (default "
        "platform; --output is its old name, deprecated: elsewhere --output is a path)",
    )
    p.add_argument("--fmin", type=FREQ, default=0.1, help="lowest frequency [Hz] (default 0.1)")
    p.add_argument("--fmax", type=FREQ, default=100.0, help="highest frequency [Hz] (default 100)")
    p.add_argument(
        "--n",
        type=number(2, TF_MAX_POINTS, integer=True),
        default=2000,
        help="number of frequencies, log-spaced from fmin > 0, linear from 0 (default 2000)",
    )
    g = p.add_mutually_exclusive_group()
    add_json_arg(g, "the gains and phases")
    g.add_argument(
        "--csv",
        metavar="FILE",
        help="write the gains and phases [deg] as CSV, one column per output and input "
        "(default: none)",
    )
    add_plot_arg(
        p,
        "the gains over the phases (every sensor with --response sensors, each against the "
        "input it responds to most)",
    )
    p.add_argument(
        "--measured",
        type=Path,
        metavar="CSV",
        help="measured gain to draw with --plot: CSV of frequency [Hz], gain (default: none)",
    )
    add_layout_arg(p)
    p.add_argument(
        "--instrument",
        metavar="NAME|FILE.toml",
        help="the transfer function of a described instrument (see `seislvl instruments`; a "
        "shipped name is built on the configuration): ground x, y, z -> its platform's "
        "translation at its centre of gravity and rotations, a point or the layout's sensors "
        "(--response, positions from its centre of gravity), with the configuration's Q on "
        "the links that carry the ground's loss (default: the LVL's model)",
    )


#: The note a figure of sensor outputs carries: each sensor is drawn against one input.
PICKED_INPUT_NOTE = "each sensor against the ground input it responds to most (its largest gain)"


def _figure(tf: TransferFunction, measured: tuple | None) -> Any:
    """Gain over phase of each pair :func:`~seislvl.frequency.outputs.gain_plot_pairs` picks:
    the horizontal gains of the platform or a point, or each sensor against the input it
    responds to most (named in the panel titles and said in the figure's title)."""
    from seislvl.frequency.outputs import gain_plot_pairs
    from seislvl.plotting import plot_gain_panels, plot_transfer_gain_phase

    pairs = gain_plot_pairs(tf)
    curves = None if measured is None else {pairs[0][0]: measured}
    picked = all(out.split()[-1] not in ("x", "y", "z") for out, _ in pairs)
    note = f"{PICKED_INPUT_NOTE}; every input: --csv" if picked else None
    if len(pairs) > 2:  # the six sensors: one panel each
        return plot_gain_panels(tf, pairs, measured=curves, title=note, phase=True)
    return plot_transfer_gain_phase(tf, pairs, measured=curves, title=note)


def _reads_sensors(output: str) -> bool:
    """True unless ``output`` names the platform or a point (a name is checked later against
    the layout's sensors)."""
    from seislvl.frequency.outputs import output_kind

    try:
        return output_kind(output, ()) == "sensors"
    except ConfigError:
        return True


def run(args: argparse.Namespace) -> CommandOutput:
    """The selected transfer function: the peak of each gain, ``--json``, ``--csv`` and
    ``--plot``."""
    from seislvl.frequency import frequency_grid, load_measured_gain, selected_response
    from seislvl.frequency.outputs import gain_phase_columns

    if args.measured is not None and args.plot is None:
        raise refuse("--measured", args.measured, "only with --plot (it is drawn, not fitted)")
    if args.layout is not None and not _reads_sensors(args.response):
        raise refuse("--layout", args.layout, "only with --response sensors or a sensor name")
    measured = None if args.measured is None else load_measured_gain(str(args.measured))
    layout = layout_from_args(args)
    config, ground = config_from_args(args), ground_from_args(args)
    with renamed_fields(_FIELDS):
        freq = frequency_grid(args.fmin, args.fmax, args.n)
        if args.instrument is not None:
            tf, ground, title = _instrument_response(args, config, ground, layout, freq)
        else:
            title = f"LVL: {model_name(args)}"
            tf = selected_response(
                config, freq, output=args.response, input=args.input, layout=layout,
                ground=ground,
            )  # fmt: skip
    out = CommandOutput.of(
        tf,
        table=None if args.csv is None else Table(*gain_phase_columns(tf)),
        plots=[("", lambda: _figure(tf, measured))],
    )
    if ground is not None:
        out.lines = [title, *ground_lines(ground, tf.freq_hz), *out.lines]
    elif args.instrument is not None:
        out.lines = [title, *out.lines]
    return out


def _instrument_response(args: argparse.Namespace, config: Any, ground: Any, layout: Any,
                         freq: Any) -> tuple[TransferFunction, Any, str]:  # fmt: skip
    """``--instrument``: the described instrument's response to rigid ground motion, at its
    platform, a point or the layout's sensors, on its springs or on a physical ground (a
    shipped lander, plate or tripod on its own feet)
    (:func:`seislvl.frequency.instrument_sensors.instrument_output`); the response, the
    ground used and the title of its lines."""
    from seislvl.frequency.instrument_sensors import instrument_output

    instrument = instrument_from_args(args, config)
    if ground is not None:
        from seislvl.frequency.instrument_ground import ground_under

        ground = ground_under(instrument, ground)  # its own feet, where it has them
    tf = instrument_output(instrument, freq, output=args.response, layout=layout, q=config.q,
                           ground=ground, input=args.input or "rigid")  # fmt: skip
    if ground is not None:
        return tf, ground, f"instrument {instrument.name} on its feet's impedances"
    return tf, ground, (f"instrument {instrument.name}: Q {config.q:g} on the links carrying "
                        "the ground's loss (the configuration's: --set q=... sets it, "
                        "--ground puts it on a physical ground)")  # fmt: skip
