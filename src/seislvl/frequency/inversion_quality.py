"""How well a sensor layout resolves the LVL's motion: the six-sensor inversion of Eq. 22.

Two numbers sum it up at one frequency: the effective lever arm about each axis
(:func:`seislvl.frequency.sensors.rotation_lever_arms`), which turns a sensor-output error
into a rotation error, and the condition number of the 6 x 6 transfer matrix (Eq. 22 with
the VBB terms of Eq. 31).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.frequency.layout import SensorLayout
from seislvl.frequency.sensors import (
    condition_number,
    rotation_lever_arms,
    transfer_matrix,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["QUALITY_FREQ_HZ", "InversionQuality", "inversion_quality"]

#: Frequency at which the inversion is summed up [Hz]: inside the 10-40 Hz bands of the
#: rotation analysis (Sect. 5.2), where the VBB gravity term of Eq. 31 is small.
QUALITY_FREQ_HZ = 15.0


@dataclass(frozen=True)
class InversionQuality:
    """The six-sensor inversion of one layout at one frequency (a
    :class:`seislvl.model.Result`).

    Attributes
    ----------
    freq_hz
        The frequency [Hz].
    lever_arm_m
        (3,) effective lever arm about X, Y, Z [m].
    cond
        Condition number of the transfer matrix T.
    """

    freq_hz: float
    lever_arm_m: NDArray[np.float64]
    cond: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``lever_arm_mm`` (X, Y, Z), ``cond_T``, ``at_hz``."""
        return {
            "lever_arm_mm": (self.lever_arm_m * 1e3).tolist(),
            "cond_T": self.cond,
            "at_hz": self.freq_hz,
        }

    def format_text(self) -> str:
        """One line: the three lever arms and cond(T)."""
        arms = self.lever_arm_m * 1e3
        return (
            f"six-sensor inversion at {self.freq_hz:g} Hz: lever arm about X {arms[0]:.1f} mm, "
            f"Y {arms[1]:.1f} mm, Z {arms[2]:.1f} mm; cond(T) {self.cond:.3g} (a rotation "
            "error is about the sensor-output error divided by the lever arm)"
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The lever arm about each axis [mm] as bars, cond(T) in the title; returns the
        Axes."""

        if ax is None:
            ax = new_figure((4.0, 3.0)).subplots()
        ax.bar(["X", "Y", "Z"], self.lever_arm_m * 1e3, color="tab:blue")
        ax.set_ylabel("lever arm [mm]")
        ax.set_xlabel("rotation axis")
        ax.set_title(f"{self.freq_hz:g} Hz, cond(T) {self.cond:.3g}", fontsize="small")
        return ax


def inversion_quality(layout: SensorLayout, freq_hz: float = QUALITY_FREQ_HZ) -> InversionQuality:
    """Lever arms and condition number of the six-sensor inversion of ``layout`` (Eq. 22).

    Raises
    ------
    ConfigError
        If the layout does not have six sensors or its transfer matrix is singular.
    """
    arms = rotation_lever_arms(layout, freq_hz)
    cond = float(condition_number(transfer_matrix(layout, [freq_hz]))[0])
    return InversionQuality(float(freq_hz), np.asarray(arms, dtype=float), cond)
