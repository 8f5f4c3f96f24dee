"""The ``seislvl`` command line: the parser built from the registry of commands, and the one
error boundary.

Invalid input is reported as one line on standard error (``seislvl: error: FIELD: invalid
value VALUE; allowed: RANGE``) with exit code 2, and nothing is written: every number is
checked (finite, in range) when the command line is parsed, every output path before
anything is computed, and every file is written under a temporary name and renamed into
place (:mod:`seislvl.io_safe`).  Every error the package raises on purpose
(:class:`~seislvl.errors.SeislvlError`: a bad setting, unusable data, a numerical step that
failed or could not be certified), a file that cannot be read or written, text that is not
UTF-8 and lack of memory end as one line and exit code 2.  Anything else is a bug: one line
``seislvl: internal error: ...`` asking for a report, exit code 1, and the traceback with
``--debug``.  Warnings raised on the way are shown only when the command succeeds.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
import warnings
from collections.abc import Sequence

import numpy as np

from seislvl import __version__
from seislvl.cli import (
    calibration,
    config,
    fetch,
    ground,
    hp3,
    instruments,
    invert,
    layout,
    level,
    modes,
    presets,
    reproduce,
    resonance,
    response,
    rotation,
    sweep,
    synth_noise,
    tf,
    tilt,
)
from seislvl.cli.common import Parser
from seislvl.cli.emit import emit
from seislvl.errors import SeislvlDeprecationWarning, SeislvlError
from seislvl.io_safe import check_output_dir, check_output_path, check_plot_path

__all__ = ["COMMANDS", "build_parser", "main"]

#: The command modules, in the order of ``seislvl -h``; each has ``register(subparsers)``.
COMMANDS = (
    presets,
    instruments,
    modes,
    sweep,
    config,
    tilt,
    level,
    tf,
    response,
    invert,
    ground,
    synth_noise,
    resonance,
    hp3,
    rotation,
    calibration,
    layout,
    fetch,
    reproduce,
)

_OPTION = {"plot": "--plot", "csv": "--csv", "output": "--output"}


def build_parser() -> argparse.ArgumentParser:
    """The ``seislvl`` parser, with one sub-command per module of :data:`COMMANDS`."""
    p = Parser(
        prog="seislvl",
        description="The SEIS leveling-system (LVL) model of Fayon et al. (2018).",
        epilog="Example: seislvl modes --preset fig13 (seislvl COMMAND -h for each command)",
    )
    p.add_argument("--version", action="version", version=f"seislvl {__version__}")
    p.add_argument(
        "--debug",
        action="store_true",
        help="print the traceback of an internal error (a bug) instead of one line; "
        "allowed anywhere on the command line",
    )
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in COMMANDS:
        command.register(sub)
    return p


def _check_outputs(args: argparse.Namespace) -> None:
    """Check every output path of the command before anything is computed (and make the
    checked ones :class:`~pathlib.Path`)."""
    for name, kind in getattr(args, "outputs", {}).items():
        value = getattr(args, name, None)
        if value is None:
            continue
        field = _OPTION[name]
        if kind == "plot":
            path = check_plot_path(value, field)
        elif kind == "file":
            path = check_output_path(value, field)
        else:
            path = check_output_dir(value, field)
        setattr(args, name, path)


def _error_line(exc: BaseException) -> str:
    """One line for an error that ends the command."""
    if isinstance(exc, SeislvlError):
        text = str(exc)
    elif isinstance(exc, OSError):
        where = exc.filename if exc.filename is not None else "file"
        text = f"{where}: {exc.strerror or exc}"
        if exc.filename2 is not None:
            text = f"{where} -> {exc.filename2}: {exc.strerror or exc}"
    elif isinstance(exc, UnicodeDecodeError):
        text = f"input text: not UTF-8 ({exc.reason} at byte {exc.start})"
    elif isinstance(exc, MemoryError):
        text = f"not enough memory ({exc or 'allocation failed'}); ask for fewer points or draws"
    else:
        text = f"{type(exc).__name__}: {exc}"
    return "seislvl: error: " + " ".join(text.split())


_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _show(caught: list[warnings.WarningMessage]) -> None:
    """Print the warnings a successful command raised, once each, on standard error, one
    line each: the package's own (a ``UserWarning`` it raises on purpose) as
    ``seislvl: warning: MESSAGE``, any other (NumPy's floating-point warnings included,
    wherever raised) with its category and where it was raised."""
    seen = set()
    for w in caught:
        message = " ".join(str(w.message).split())
        inside = os.path.abspath(w.filename).startswith(_PACKAGE + os.sep)
        ours = inside and issubclass(w.category, UserWarning)
        if issubclass(w.category, SeislvlDeprecationWarning) or ours:
            text = f"seislvl: warning: {message}\n"
        else:
            where = f"{os.path.basename(w.filename)}:{w.lineno}"
            text = f"seislvl: warning: {w.category.__name__}: {message} (at {where})\n"
        if text not in seen:
            seen.add(text)
            sys.stderr.write(text)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    0 on success.  2 for what the package refuses on purpose (any
    :class:`~seislvl.errors.SeislvlError`: :class:`~seislvl.errors.ConfigError` for a bad
    setting, :class:`~seislvl.errors.DataError` for unusable data, files or network,
    :class:`~seislvl.errors.SolverError` for a numerical step that failed or could not be
    certified), for a file that cannot be read or written, text that is not UTF-8 and lack
    of memory: one line ``seislvl: error: ...`` on standard error, never a traceback.  1 for
    anything else, which is a bug: one line asking for a report, and the traceback when
    ``--debug`` is given.  Warnings are shown only when the command succeeds.
    """
    arguments = sys.argv[1:] if argv is None else list(argv)
    if not arguments:  # bare `seislvl`: the commands, then the one-line error
        build_parser().print_help()
        print(
            "seislvl: error: a command is required (listed above; seislvl COMMAND -h)",
            file=sys.stderr,
        )
        return 2
    # --debug may stand anywhere on the line; it is taken out before parsing
    debug = "--debug" in arguments
    arguments = [a for a in arguments if a != "--debug"]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SeislvlDeprecationWarning)  # an old name: always said
        try:
            args = build_parser().parse_args(invert.legacy_argv(arguments))
            _check_outputs(args)
            with np.errstate(over="warn", invalid="warn", divide="warn"):
                code = emit(args.handler(args), args)
        except BrokenPipeError:  # output piped into `head` and friends
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 0
        except KeyboardInterrupt:
            print("seislvl: interrupted", file=sys.stderr)
            return 130
        except (SeislvlError, OSError, UnicodeError, MemoryError) as exc:
            print(_error_line(exc), file=sys.stderr)
            return 2
        except Exception as exc:  # a bug: one line, its own exit code, the traceback on demand
            if debug:
                traceback.print_exc(file=sys.stderr)
            print(
                f"seislvl: internal error: {type(exc).__name__}: {' '.join(str(exc).split())} "
                "(a bug: please report it with the command line"
                + ("" if debug else "; --debug shows the traceback")
                + ")",
                file=sys.stderr,
            )
            return 1
    if code == 0:
        _show(caught)
    return code
