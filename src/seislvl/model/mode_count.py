"""How many modes lie below a frequency over a parameter's range (the paper's "only two
modes below 50 Hz", Sect. 5.1), with the value where the count changes."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.model.config import LVLConfig
from seislvl.model.modes import eigenmodes
from seislvl.model.sweeps import SWEEP_PARAMETERS, check_sweep_parameter, swept_config

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["ModeCountRange", "mode_count_range"]


@dataclass(frozen=True)
class ModeCountRange:
    """Where along a parameter exactly ``count`` modes lie below ``freq_hz``.

    Attributes
    ----------
    parameter, freq_hz, count
        What was asked.
    lower, upper
        Bounds of the interval of the searched range where the count holds (refined by
        bisection); ``None`` if it never holds; ``upper`` is the end of the searched range
        when the count still holds there.
    """

    parameter: str
    freq_hz: float
    count: int
    lower: float | None
    upper: float | None

    @property
    def found(self) -> bool:
        """Whether the count holds anywhere in the searched range."""
        return self.lower is not None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (``None`` bounds where the count never holds)."""
        return {
            "parameter": self.parameter,
            "freq_hz": self.freq_hz,
            "count": self.count,
            "lower": self.lower,
            "upper": self.upper,
        }

    def format_text(self) -> str:
        """One line: where exactly ``count`` modes lie below ``freq_hz``."""
        unit = SWEEP_PARAMETERS[self.parameter][0]
        head = f"exactly {self.count} modes below {self.freq_hz:g} Hz"
        if self.lower is None or self.upper is None:
            return f"{head}: nowhere in the searched range of {self.parameter}"
        return f"{head}: {self.parameter} from {self.lower:.4g} to {self.upper:.4g} {unit}"

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The interval as a shaded band on the parameter axis; returns the Plot."""

        if ax is None:
            ax = new_figure((6.0, 2.0)).subplots()
        if SWEEP_PARAMETERS[self.parameter][3]:
            ax.set_xscale("log")
        if self.lower is not None and self.upper is not None:
            ax.axvspan(self.lower, self.upper, color="tab:green", alpha=0.4)
            ax.set_xlim(self.lower / 10, self.upper * 10)
        ax.set_yticks([])
        ax.set_xlabel(f"{self.parameter} [{SWEEP_PARAMETERS[self.parameter][0]}]")
        ax.set_title(self.format_text(), fontsize="small")
        return ax


def _count(config: LVLConfig, parameter: str, value: float, freq_hz: float) -> int:
    return eigenmodes(swept_config(config, parameter, value)).count_below(freq_hz)


def mode_count_range(
    config: LVLConfig,
    parameter: str = "kv_g",
    *,
    freq_hz: float = 50.0,
    count: int = 2,
    lo: float = 1e4,
    hi: float = 1e12,
    n: int = 81,
) -> ModeCountRange:
    """Find the range of ``parameter`` where exactly ``count`` modes lie below ``freq_hz``.

    Tests the statement of Sect. 5.1 that only two modes lie below 50 Hz.  A logarithmic
    grid locates the first interval where the count holds; its ends are refined by bisection
    to 0.1 % of the value.

    Parameters
    ----------
    config : LVLConfig
        The configuration; only ``parameter`` changes.
    parameter : str, default "kv_g"
        One of :data:`seislvl.model.sweeps.SWEEP_PARAMETERS`.
    freq_hz : float, default 50.0
        The frequency the modes are counted below [Hz].
    count : int, default 2
        The number of modes wanted below ``freq_hz``.
    lo, hi : float
        Range of the grid, in the parameter's unit (default 1e4-1e12).
    n : int, default 81
        Points of the logarithmic grid.

    Returns
    -------
    ModeCountRange
    """
    check_sweep_parameter(parameter)
    grid = np.geomspace(lo, hi, n)
    ok = np.array([_count(config, parameter, v, freq_hz) == count for v in grid])
    if not ok.any():
        return ModeCountRange(parameter, freq_hz, count, None, None)
    first = int(np.argmax(ok))
    last = first
    while last + 1 < n and ok[last + 1]:
        last += 1

    def refine(bad: float, good: float) -> float:
        while abs(math.log(good / bad)) > 1e-3:
            mid = math.sqrt(bad * good)
            if _count(config, parameter, mid, freq_hz) == count:
                good = mid
            else:
                bad = mid
        return good

    lower = float(grid[0]) if first == 0 else refine(grid[first - 1], grid[first])
    upper = float(grid[-1]) if last == n - 1 else refine(grid[last + 1], grid[last])
    return ModeCountRange(parameter, freq_hz, count, lower, upper)
