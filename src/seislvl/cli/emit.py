"""The one way a command's result reaches the user: :func:`emit`.

A command's handler computes and returns a :class:`CommandOutput`; :func:`emit` writes the table
(``--csv``) and the figures (``--plot``), prints the text, or the JSON (``--json``), and then
one ``wrote FILE`` line per file written, the handler's files first (on standard error with
``--json``, so that standard output stays one JSON document).  JSON is strict: a NaN or
infinity is written as ``null`` and a top-level ``null_values`` entry says where.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from seislvl.errors import ConfigError
from seislvl.io_safe import atomic_path, save_figure

__all__ = ["CommandOutput", "Table", "Written", "emit", "json_safe", "print_json"]


@dataclass(frozen=True)
class Written:
    """A file a command wrote, and what it holds (printed as ``wrote PATH: WHAT``)."""

    path: Path
    what: str = ""

    def __str__(self) -> str:
        return f"wrote {self.path}" + (f": {self.what}" if self.what else "")


@dataclass(frozen=True)
class Table:
    """A table for ``--csv``: column names and an (n_rows, n_columns) array."""

    header: Sequence[str]
    values: np.ndarray


@dataclass
class CommandOutput:
    """What a command hands to :func:`emit`.

    Attributes
    ----------
    data
        The JSON document of ``--json``, or a function that returns it (called only with
        ``--json``, for documents that are costly to build).
    lines
        The text printed without ``--json``.
    table
        The table of ``--csv`` (commands that have one).
    plots
        ``(suffix, draw)``: each ``draw()`` returns a matplotlib Figure, saved as the
        ``--plot`` file with ``suffix`` added to its stem (``""`` for the file itself).
    written
        Files the handler wrote itself.
    code
        Exit code.
    message
        A line for standard error after the output (a command that ends with exit code 2
        but still has output: no picks, a refused inversion).
    """

    data: Any = None
    lines: Sequence[str] = ()
    table: Table | None = None
    plots: Sequence[tuple[str, Callable[[], Any]]] = ()
    written: list[Written] = field(default_factory=list)
    code: int = 0
    message: str | None = None

    @classmethod
    def of(cls, result: Any, **fields: Any) -> CommandOutput:
        """The view of a library result that follows :class:`seislvl.model.CommandOutput`: its
        ``to_dict()`` for ``--json``, its ``format_text()`` for the text and its ``plot()``
        for ``--plot``; ``fields`` replace or add to them."""
        view = cls(
            data=result.to_dict,
            lines=result.format_text().splitlines(),
            plots=[("", lambda: result.plot().figure)],
        )
        for name, value in fields.items():
            setattr(view, name, value)
        return view


def json_safe(data: Any, path: str, bad: dict[str, dict[str, int]]) -> Any:
    """``data`` with numpy types made plain and NaN/inf made ``None`` (counted in ``bad``
    under their dotted ``path``)."""
    if isinstance(data, dict):
        return {k: json_safe(v, f"{path}.{k}" if path else str(k), bad) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [json_safe(v, path, bad) for v in data]
    if isinstance(data, np.ndarray):
        return json_safe(data.tolist(), path, bad)
    if isinstance(data, bool | np.bool_):
        return bool(data)
    if isinstance(data, np.integer):
        return int(data)
    if isinstance(data, float | np.floating):
        x = float(data)
        if math.isfinite(x):
            return x
        kind = "NaN" if math.isnan(x) else ("inf" if x > 0 else "-inf")
        counts = bad.setdefault(path or "(top level)", {})
        counts[kind] = counts.get(kind, 0) + 1
        return None
    if isinstance(data, Path):
        return str(data)
    return data


def print_json(data: object) -> None:
    """Print ``data`` as strict JSON: a NaN or infinity becomes ``null``, and a top-level
    ``null_values`` entry says where and what it was (``json.dumps(allow_nan=False)``)."""
    bad: dict[str, dict[str, int]] = {}
    safe = json_safe(data, "", bad)
    if bad and isinstance(safe, dict):
        said = safe.get("null_values")  # what the result says of its own nulls, kept
        safe["null_values"] = {
            **(said if isinstance(said, dict) else {}),
            **{
                where: "written as null: " + ", ".join(f"{n} {k}" for k, n in counts.items())
                for where, counts in bad.items()
            },
        }
    print(json.dumps(safe, indent=1, allow_nan=False))


def _write_table(table: Table, path: Path) -> Written:
    with atomic_path(path, "--csv") as tmp:
        np.savetxt(tmp, table.values, delimiter=",", header=",".join(table.header), comments="")
    return Written(path)


def _save_plots(result: CommandOutput, path: Path) -> list[Written]:
    import matplotlib.pyplot as plt

    if not result.plots:  # the handler refuses --plot where it draws nothing
        raise ConfigError("--plot", str(path), "a command that draws a figure")
    out = []
    for suffix, draw in result.plots:
        target = path if not suffix else path.with_name(path.stem + suffix + path.suffix)
        fig = draw()
        try:
            out.append(Written(save_figure(fig, target, "--plot", dpi=120)))
        finally:
            plt.close(fig)
    return out


def emit(result: CommandOutput, args: argparse.Namespace) -> int:
    """Write the table and figures the options ask for, print the result, then one ``wrote
    FILE`` line per file written; returns the exit code.

    Options read from ``args`` (where the command has them): ``--csv`` (the result's
    table), ``--plot`` (its figures), ``--json`` (its data instead of its text).
    """
    written = list(result.written)
    csv = getattr(args, "csv", None)
    if csv is not None:
        if result.table is None:
            raise ConfigError("--csv", str(csv), "a command that writes a table")
        written.append(_write_table(result.table, Path(csv)))
    plot = getattr(args, "plot", None)
    if plot is not None:
        written += _save_plots(result, Path(plot))
    as_json = bool(getattr(args, "json", False))
    if as_json:
        print_json(result.data() if callable(result.data) else result.data)
    else:
        for line in result.lines:
            print(line)
    for w in written:
        print(w, file=sys.stderr if as_json else sys.stdout)
    if result.message:
        print(result.message, file=sys.stderr)
    return result.code
