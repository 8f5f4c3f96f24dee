"""What the commands share: checked number types, the shared options (``--config/--preset/--set``,
``--layout``, ``--data``, ``--json``, ``--plot``, ``--seed``), how a command is registered, and
how options become a configuration, a layout and file names.

Every number on the command line is checked when it is parsed (finite, in range): a refused
value is one line naming the option, the value and the allowed range.  An option that the
command would not use in the way it is combined is refused (:func:`refuse`), never ignored.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import re
import warnings
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from seislvl.errors import ConfigError, DataError, SeislvlDeprecationWarning, SeislvlError

if TYPE_CHECKING:
    from seislvl.model import LVLConfig

__all__ = [
    "DISTANCE",
    "FINITE",
    "FREQ",
    "FREQ_MAX_HZ",
    "MAX_DRAWS",
    "POSITIVE",
    "RADIUS",
    "SPEED",
    "STIFF",
    "Parser",
    "UsageError",
    "add_command",
    "add_config_args",
    "add_data_arg",
    "add_json_arg",
    "add_layout_arg",
    "add_plot_arg",
    "add_seed_arg",
    "compact",
    "config_from_args",
    "data_file",
    "layout_from_args",
    "model_name",
    "number",
    "refuse",
    "renamed_fields",
]

#: Highest frequency accepted on the command line [Hz] (far above every LVL mode and every
#: InSight sampling rate; the model has no meaning there, and omega^2 stays well scaled).
FREQ_MAX_HZ = 1e4
#: Most draws of the Monte Carlo inversions.
MAX_DRAWS = 100_000_000


class UsageError(SeislvlError):
    """A command line that cannot be parsed (unknown option, missing value, bad choice)."""


class Parser(argparse.ArgumentParser):
    """An argument parser that raises :class:`UsageError` instead of exiting, so that the
    one error boundary (:func:`seislvl.cli.app.main`) reports it."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # "-1e4" and "-1.5E-2" are negative numbers, not options (argparse's own pattern
        # knows only "-1" and "-1.5")
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(message)


_NEGATIVE_NUMBER = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


def number(
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    integer: bool = False,
    what: str = "",
) -> Callable[[str], float]:
    """An argparse type: a finite number (an integer if ``integer``) in ``[lo, hi]``.

    ``lo_open`` makes the lower bound strict; ``what`` (a unit such as ``[Hz]``) ends the
    allowed range in messages.  A refused value gives one line naming the option (argparse
    adds ``argument --NAME:``), the value and the allowed range.  The parser carries
    ``integer`` and ``unit`` attributes (read by the help checks).
    """
    parts = ["an integer" if integer else "a finite number"]
    if lo is not None:
        parts.append(f"{'>' if lo_open else '>='} {lo:g}")
    if hi is not None:
        parts.append(f"<= {hi:g}")
    allowed = " ".join(parts[:1]) + (" " + " and ".join(parts[1:]) if parts[1:] else "")
    allowed += f" {what}" if what else ""

    def parse(text: str) -> float:
        value: float | int
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            try:  # an integer may be written 1e6
                value = float(text)
            except ValueError:
                value = math.nan
            if integer and math.isfinite(value) and value.is_integer():
                value = int(value)
        ok = isinstance(value, int) if integer else math.isfinite(value)
        if ok and lo is not None:
            ok = value > lo if lo_open else value >= lo
        if ok and hi is not None:
            ok = value <= hi
        if not ok:
            raise argparse.ArgumentTypeError(f"invalid value {text!r}; allowed: {allowed}")
        return value

    parse.__name__ = "number"
    parse.integer = integer  # type: ignore[attr-defined]
    parse.unit = what  # type: ignore[attr-defined]
    return parse


FINITE = number()
POSITIVE = number(0, lo_open=True)
FREQ = number(0, FREQ_MAX_HZ, what="[Hz]")
SEED = number(0, 2**63 - 1, integer=True)
STIFF = number(0, 1e12, lo_open=True)
RADIUS = number(1e-4, 1, what="[m]")  # a foot disk: 0.1 mm to 1 m
DISTANCE = number(0, 1e3, lo_open=True, what="[m]")
SPEED = number(0, 1e5, lo_open=True, what="[m/s]")


class DeprecatedAlias(argparse.Action):
    """An option also reachable by an old name, which still works for one release and
    warns (the warning is shown when the command succeeds)."""

    def __init__(self, *args: Any, old: str, new: str, **kwargs: Any) -> None:
        self.old, self.new = old, new
        super().__init__(*args, **kwargs)

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        if option_string == self.old:
            warnings.warn(
                f"{self.old} is deprecated here: use {self.new} (the same option)",
                SeislvlDeprecationWarning,
                stacklevel=2,
            )
        setattr(namespace, self.dest, values)


def compact(x: float) -> str:
    """A number in its shortest plain or exponent form: ``1e6``, ``2e5``, ``0.03``, ``150``."""
    plain = f"{x:g}"
    mantissa, _, exponent = f"{x:.6e}".partition("e")
    short = f"{float(mantissa):g}e{int(exponent)}"
    if "e" in plain or len(short) < len(plain):
        return short
    return plain


def add_command(
    subparsers: Any,
    name: str,
    *,
    help: str,
    description: str,
    example: str,
    handler: Callable[[argparse.Namespace], Any],
    outputs: Mapping[str, str] | None = None,
) -> argparse.ArgumentParser:
    """Add command ``name`` with its one-line ``help`` (the command list), ``description``
    and ``Example:`` line (``seislvl NAME -h``); ``handler(args)`` returns the
    :class:`seislvl.cli.emit.CommandOutput`.  ``outputs`` maps option destinations to the kind of
    path they name (``"plot"``, ``"file"`` or ``"dir"``), checked before anything is
    computed."""
    p = subparsers.add_parser(
        name, help=help, description=description, epilog=f"Example: {example}"
    )
    p.set_defaults(handler=handler, outputs=dict(outputs or {}))
    return p


def add_seed_arg(p: argparse.ArgumentParser) -> None:
    """``--seed``: the seed of every random draw (default 0)."""
    p.add_argument(
        "--seed",
        type=SEED,
        default=0,
        help="seed of the random numbers, an integer >= 0 (default 0: the same output on "
        "every run)",
    )


def add_layout_arg(p: argparse.ArgumentParser, *, inventory: bool = True) -> None:
    """``--layout FILE.toml``: a six-sensor layout instead of the built-in one; with
    ``inventory``, also ``--inventory FILE.xml`` and ``--x-azimuth DEG``: the VBB U/V/W
    azimuths and dips of a StationXML file on top of it."""
    p.add_argument(
        "--layout",
        type=Path,
        metavar="FILE.toml",
        help="six-sensor layout (default: the built-in one; `seislvl layout -o FILE` writes it)",
    )
    if not inventory:
        return
    p.add_argument(
        "--inventory",
        dest="layout_inventory",
        type=Path,
        metavar="FILE.xml",
        help="StationXML: the VBB U/V/W azimuths and dips of BHU/BHV/BHW replace the layout's "
        "(default: none; a bare name is also looked up in the data folder)",
    )
    p.add_argument(
        "--x-azimuth",
        dest="layout_x_azimuth",
        type=FINITE,
        metavar="DEG",
        help="with --inventory: geographic azimuth of the LVL +X axis [deg] (default 0)",
    )


def add_config_args(p: argparse.ArgumentParser) -> None:
    """``--preset NAME`` or ``--config FILE.toml``, and ``--set FIELD=VALUE`` (repeatable)."""
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--preset", help="preset name (see `seislvl presets`; default fig13 unless --config)"
    )
    g.add_argument(
        "--config", type=Path, metavar="FILE.toml", help="configuration file (TOML; default: "
        "the preset)",
    )  # fmt: skip
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="replace a field, in its SI unit: kh_g=2e5 or one value per leg, "
        "kh_g=1e5,2e5,3e5 (repeatable; default: none)",
    )


def add_data_arg(p: argparse.ArgumentParser) -> None:
    """``--data DIR``: the folder where bare InSight file names are looked up."""
    p.add_argument(
        "--data",
        type=Path,
        metavar="DIR",
        help="folder with the InSight files (default: $SEISLVL_DATA, then the repository's "
        "../shared/data/insight)",
    )


def add_json_arg(p: argparse.ArgumentParser | Any, what: str = "the result") -> None:
    """``--json``: print ``what`` as JSON instead of text (``p`` may be a group)."""
    p.add_argument(
        "--json",
        action="store_true",
        help=f"print {what} as JSON instead of text (default: text)",
    )


def add_plot_arg(p: argparse.ArgumentParser, what: str = "") -> None:
    """``--plot FILE``: the figure ``what`` describes, format from the extension."""
    p.add_argument(
        "--plot",
        metavar="FILE.png",
        help=(what + "; " if what else "")
        + "figure file, the format from its extension (.png if none) (default: no figure)",
    )


def refuse(option: str, value: object, allowed: str) -> ConfigError:
    """The error for an option that would not be used as combined: ``raise refuse(...)``."""
    if isinstance(value, Path):
        value = str(value)
    return ConfigError(option, value, allowed)


@contextlib.contextmanager
def renamed_fields(names: Mapping[str, str]) -> Iterator[None]:
    """Re-raise a :class:`ConfigError` or :class:`DataError` whose field is a library
    parameter (``fmin_hz``) under the option that set it (``--fmin``)."""
    try:
        yield
    except (ConfigError, DataError) as exc:
        if exc.field not in names:
            raise
        raise type(exc)(names[exc.field], exc.value, exc.allowed) from None


def data_file(path: Path | str, args: argparse.Namespace) -> Path:
    """``path`` as given if it exists (or names a folder), else a bare file name looked up
    in the data folder (``--data``, ``$SEISLVL_DATA``, ../shared/data/insight)."""
    from seislvl.data import data_file as lookup

    p = Path(path)
    if p.exists() or p.parent != Path("."):
        return p
    try:
        return lookup(p.name, getattr(args, "data", None))
    except DataError as exc:  # neither here nor in the data folder: the user's file is missing
        raise DataError(
            str(path),
            "no such file",
            f"an existing file (not in {Path.cwd()}; a bare name is also looked up in the data "
            f"folder: {exc.allowed if exc.value is None else exc.value})",
        ) from None


def _set_items(args: argparse.Namespace) -> list[tuple[str, str]]:
    items = []
    for item in args.set:
        name, sep, value = item.partition("=")
        if not sep:
            raise UsageError(f"--set expects FIELD=VALUE, got {item!r}")
        items.append((name.strip(), value))
    return items


def config_from_args(args: argparse.Namespace) -> LVLConfig:
    """The configuration of ``--config FILE`` or ``--preset NAME`` (default fig13), with every
    ``--set FIELD=VALUE`` applied (``ground.FIELD`` ones are the physical ground's:
    :func:`ground_from_args`)."""
    from seislvl.model import get_preset, parse_field_value, with_fields

    if args.config is not None:
        from seislvl.ground.site import load_model  # only for a file: the package costs time

        config, ground = load_model(args.config)
        if ground is not None and not hasattr(args, "ground"):
            raise refuse("--config", args.config, "a file without a [ground] table here (a "
                         "physical ground is used by modes, tf and sweep)")  # fmt: skip
    else:
        config = get_preset("fig13" if args.preset is None else args.preset).config
    changes = {
        name: parse_field_value(name, value)
        for name, value in _set_items(args)
        if not name.startswith("ground.")
    }
    return with_fields(config, **changes) if changes else config


def add_ground_arg(
    p: argparse.ArgumentParser, default: str = "the springs, or the [ground] table of --config"
) -> None:
    """``--ground NAME|FILE.toml``: a physical ground in place of the springs and Q."""
    from seislvl.defaults import GROUND_PRESET_NAMES

    p.add_argument(
        "--ground",
        metavar="NAME|FILE.toml",
        help="a physical ground in place of kh_g, kv_g, c_g and q: a preset ("
        + ", ".join(GROUND_PRESET_NAMES)
        + f") or a TOML file; --set ground.FIELD=VALUE changes it (default: {default})",
    )


def ground_lines(ground: Any, freq_hz: Any) -> list[str]:
    """What a result on a physical ground rests on, over ``freq_hz``: the ground, its
    impedances' flags and where a formula is outside its stated range."""
    from seislvl.frequency.physical import feet_impedances

    _, _, flags, valid = feet_impedances(ground, freq_hz)
    lines = [f"physical ground: {ground.describe()}", *(f"note: {f}" for f in flags)]
    if not valid.all():
        bad = freq_hz[~valid]
        lines.append(f"note: outside a formula's stated range at {bad.size} of {valid.size} "
                     f"frequencies ({bad.min():g}-{bad.max():g} Hz)")  # fmt: skip
    return lines


def ground_from_args(args: argparse.Namespace) -> Any:
    """The physical ground of ``--ground`` (or the ``[ground]`` table of ``--config``) with
    every ``--set ground.FIELD=VALUE`` applied; ``None`` for the spring model."""
    ground_sets = [(n, v) for n, v in _set_items(args) if n.startswith("ground.")]
    if args.config is None and args.ground is None and not ground_sets:
        return None  # the spring model: nothing of the ground package is loaded
    from seislvl.ground.ground_presets import ground_from_text
    from seislvl.ground.site import GROUND_FIELDS, load_model, with_ground_fields

    ground = None
    if args.config is not None:
        ground = load_model(args.config)[1]
    if args.ground is not None:
        if ground is not None:
            raise refuse("--ground", args.ground, "not with a --config file that has a "
                         "[ground] table")  # fmt: skip
        ground = ground_from_text(args.ground)[0]
    changes: dict[str, Any] = {}
    for name, value in _set_items(args):
        if not name.startswith("ground."):
            continue
        field = name.removeprefix("ground.")
        if field not in (*GROUND_FIELDS, "vp_m_s"):
            raise ConfigError(name, value, f"ground.FIELD with FIELD one of "
                              f"{', '.join((*GROUND_FIELDS, 'vp_m_s'))}")  # fmt: skip
        try:
            numbers = [float(part) for part in value.split(",")]
        except ValueError:
            raise ConfigError(name, value, "a number or three comma-separated numbers") from None
        changes[field] = numbers[0] if len(numbers) == 1 else numbers
    if changes:
        if ground is None:
            raise refuse("--set", f"ground.{next(iter(changes))}", "ground.FIELD only with "
                         "--ground (or a --config file with a [ground] table)")  # fmt: skip
        ground = with_ground_fields(ground, **changes)
    return ground


def model_name(args: argparse.Namespace) -> str:
    """How the configuration of the command line is named in statements."""
    if getattr(args, "config", None) is not None:
        name = f"configuration {args.config}"
    else:
        name = f"preset {args.preset or 'fig13'}"
    return name + (" (with --set)" if args.set else "")


def layout_from_args(args: argparse.Namespace) -> Any:
    """The sensor layout: ``--layout FILE.toml`` or the default one."""
    from seislvl.frequency import default_layout, load_layout

    path = getattr(args, "layout", None)
    layout = default_layout() if path is None else load_layout(path)
    inventory = getattr(args, "layout_inventory", None)
    x_azimuth = getattr(args, "layout_x_azimuth", None)
    if inventory is None:
        if x_azimuth is not None:
            raise refuse("--x-azimuth", x_azimuth, "only with --inventory FILE.xml")
        return layout
    from seislvl.frequency import layout_from_inventory_file

    with renamed_fields({"inventory_path": "--inventory", "x_azimuth_deg": "--x-azimuth"}):
        return layout_from_inventory_file(
            data_file(inventory, args),
            x_azimuth_deg=0.0 if x_azimuth is None else x_azimuth,
            base=layout,
        )


def instrument_from_args(args: argparse.Namespace, config: LVLConfig) -> Any:
    """The instrument of ``--instrument NAME|FILE.toml``: a shipped name (the LVL's built on
    the configuration, the others on their ground preset), or a description file; of the
    configuration, an instrument not built on it takes only its ``q`` (``--set`` of anything
    else is refused: the description holds its springs)."""
    from seislvl.frequency.instrument_registry import shipped_from_text, uses_configuration

    if not uses_configuration(args.instrument):
        unused = [s for s in args.set if s.split("=", 1)[0].strip() != "q"]
        if unused:
            raise refuse("--set", unused[0], f"only q=... with --instrument {args.instrument} "
                         "(its description holds its springs)")  # fmt: skip
    return shipped_from_text(args.instrument, config)
