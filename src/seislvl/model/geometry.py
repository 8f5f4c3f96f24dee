"""Geometry of the LVL tripod: leg positions, ground tilt, levelling.

Conventions (Figs. 1, 2 and 9 of the paper): X and Y horizontal in the SEIS frame, Z up.
Leg 1 lies on the +X axis; the legs are numbered clockwise seen from the top, so leg 2 is at
azimuth -120 degrees and leg 3 at +120 degrees from +X (counted counter-clockwise), the design
being symmetric about the X axis (the +/-Y symmetry of Sect. 3.3.1).  The platform stays
level and each foot tip sits ``L_i`` below the common plane of the attachment points.

Ground tilt is the slope of the plane through the three foot tips: ``tilt_x = atan(dz/dx)``
and ``tilt_y = atan(dz/dy)``, positive when the ground rises towards +X (+Y).  With these
conventions Table 1's tilt columns follow from its leg lengths (a shorter leg means higher
ground under that foot).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import ConfigError
from seislvl.model.table2 import LEG_LENGTH_MAX_M, LEG_LENGTH_MIN_M

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "LEG_AZIMUTHS_DEG",
    "MAX_GROUND_TILT_DEG",
    "GroundTilt",
    "ground_tilt",
    "leg_axis_xy",
    "level_leg_lengths",
]

#: Azimuths of legs 1, 2, 3 from +X, counter-clockwise, in degrees (clockwise numbering).
LEG_AZIMUTHS_DEG = (0.0, -120.0, 120.0)
#: Largest ground slope the LVL is designed to level (Sect. 2) [deg].
MAX_GROUND_TILT_DEG = 15.0


_UNIT_XY = np.column_stack(
    [np.cos(np.deg2rad(LEG_AZIMUTHS_DEG)), np.sin(np.deg2rad(LEG_AZIMUTHS_DEG))]
)


def leg_axis_xy(radius_m: float = 0.125) -> NDArray[np.float64]:
    """Horizontal positions of the three leg axes, shape (3, 2) [m]."""
    return radius_m * _UNIT_XY


@dataclass(frozen=True)
class GroundTilt:
    """Slope of the ground plane under the three feet.

    Attributes
    ----------
    tilt_x_deg, tilt_y_deg
        ``atan`` of the slope along X and along Y [deg] (Table 1 columns).
    total_deg
        Angle between the ground plane and the horizontal [deg].
    downhill_azimuth_deg
        Azimuth (from +X, counter-clockwise) of steepest descent [deg]; NaN on flat ground.
    """

    tilt_x_deg: float
    tilt_y_deg: float
    total_deg: float
    downhill_azimuth_deg: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: the Table 1 columns and the total tilt (``seislvl tilt --json``)."""
        return {
            "tilt_x_deg": self.tilt_x_deg,
            "tilt_y_deg": self.tilt_y_deg,
            "total_deg": self.total_deg,
        }

    def format_text(self) -> str:
        """One line, as ``seislvl tilt`` prints it."""
        return (
            f"tilt X {self.tilt_x_deg:.2f} deg, tilt Y {self.tilt_y_deg:.2f} deg, "
            f"total {self.total_deg:.2f} deg"
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """Top view: the leg axes (leg 1 on +X) and an arrow down the slope, its length the
        tilt over the 15 degree design limit; returns the Plot."""

        if ax is None:
            ax = new_figure((4.5, 4.5)).subplots()
        xy = leg_axis_xy(1.0)
        ax.plot(xy[:, 0], xy[:, 1], "o", color="tab:blue")
        for i, (x, y) in enumerate(xy, start=1):
            ax.annotate(f"leg {i}", (x, y), textcoords="offset points", xytext=(4, 4))
        if math.isfinite(self.downhill_azimuth_deg):
            a = math.radians(self.downhill_azimuth_deg)
            r = self.total_deg / MAX_GROUND_TILT_DEG
            ax.arrow(
                0,
                0,
                r * math.cos(a),
                r * math.sin(a),
                width=0.02,
                length_includes_head=True,
                color="tab:red",
            )
        ax.set_aspect("equal")
        ax.set_xlim(-1.5, 1.5)
        ax.set_ylim(-1.5, 1.5)
        ax.set_xlabel("X")
        ax.set_ylabel("Y")
        ax.set_title(f"downhill: {self.format_text()}", fontsize="small")
        return ax


def ground_tilt(leg_lengths_m: Sequence[float], *, radius_m: float = 0.125) -> GroundTilt:
    """Ground tilt implied by three leg lengths on a level platform.

    Parameters
    ----------
    leg_lengths_m
        Lengths of legs 1, 2, 3 [m] (foot tip to ring attachment, Table 1).
    radius_m
        Radius of the leg-axis circle [m].

    Returns
    -------
    GroundTilt

    Raises
    ------
    ConfigError
        If not three finite lengths within the actuator's stroke (0.0755-0.1345 m, Sect. 2),
        as :func:`level_leg_lengths` and the configuration check them; a value that fits
        once divided by 1000 gets a hint about units.
    """
    lengths = np.asarray(leg_lengths_m, dtype=float)
    if lengths.shape != (3,) or not np.all(np.isfinite(lengths)):
        raise ConfigError("leg_lengths_m", leg_lengths_m, "three finite lengths in metres")
    for i, length in enumerate(lengths):
        if not (LEG_LENGTH_MIN_M - 1e-12 <= length <= LEG_LENGTH_MAX_M + 1e-12):
            hint = ""
            if LEG_LENGTH_MIN_M <= length / 1000 <= LEG_LENGTH_MAX_M:
                hint = f"; lengths are in metres: {length:g} looks like millimetres"
            raise ConfigError(
                f"leg_lengths_m[{i}]",
                float(length),
                f"{LEG_LENGTH_MIN_M} to {LEG_LENGTH_MAX_M} m (the actuator's 59 mm stroke)" + hint,
            )
    xy = leg_axis_xy(radius_m)
    # Foot heights relative to the attachment plane are -L_i; fit z = a x + b y + c.
    a, b, _ = np.linalg.solve(np.column_stack([xy, np.ones(3)]), -lengths)
    scale = float(np.max(np.abs(lengths))) or 1.0
    a = 0.0 if abs(a) < 1e-12 * scale / radius_m else float(a)  # round-off on flat ground
    b = 0.0 if abs(b) < 1e-12 * scale / radius_m else float(b)
    slope = math.hypot(a, b)
    downhill = math.degrees(math.atan2(-b, -a)) if slope > 0 else math.nan
    return GroundTilt(
        tilt_x_deg=math.degrees(math.atan(a)),
        tilt_y_deg=math.degrees(math.atan(b)),
        total_deg=math.degrees(math.atan(slope)),
        downhill_azimuth_deg=downhill,
    )


def level_leg_lengths(
    tilt_x_deg: float,
    tilt_y_deg: float,
    *,
    radius_m: float = 0.125,
    shortest_m: float = LEG_LENGTH_MIN_M,
) -> tuple[float, float, float]:
    """Return the leg lengths that keep the platform level on a given ground slope.

    The uphill leg is set to ``shortest_m`` (default fully retracted, the lowest deployment,
    as planned on Mars) and the others are extended to reach the ground.

    Parameters
    ----------
    tilt_x_deg, tilt_y_deg : float
        Ground slope along X and Y as in :func:`ground_tilt` [deg].
    radius_m : float, default 0.125
        Radius of the leg-axis circle [m].
    shortest_m : float, default 0.0755
        Length of the shortest (uphill) leg [m].

    Returns
    -------
    tuple of float
        Lengths of legs 1, 2, 3 [m].

    Raises
    ------
    ConfigError
        If a tilt is not finite within +-90 degrees, the slope exceeds 15 degrees (the LVL's
        design limit, Sect. 2), ``shortest_m`` is outside the actuator's 75.5-134.5 mm, or a
        leg would leave that range.

    Notes
    -----
    The inverse of :func:`ground_tilt`: the tilt columns of Table 1 are the slopes under the
    feet of a level platform, the leg axes on the 0.125 m circle of the ring (Sect. 2).

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    Table 1 row 2 (15 degrees along X) in millimetres:

    >>> from seislvl import level_leg_lengths
    >>> [round(length * 1e3, 1) for length in level_leg_lengths(15.0, 0.0)]
    [75.5, 125.7, 125.7]
    """
    for name, value in (("tilt_x_deg", tilt_x_deg), ("tilt_y_deg", tilt_y_deg)):
        if not (math.isfinite(value) and abs(value) < 90):
            raise ConfigError(name, value, "finite, between -90 and 90 degrees")
    a = math.tan(math.radians(tilt_x_deg))
    b = math.tan(math.radians(tilt_y_deg))
    total = math.degrees(math.atan(math.hypot(a, b)))
    if total > MAX_GROUND_TILT_DEG + 1e-9:
        raise ConfigError(
            "ground tilt", round(total, 6), f"<= {MAX_GROUND_TILT_DEG} degrees (Sect. 2)"
        )
    if not (LEG_LENGTH_MIN_M <= shortest_m <= LEG_LENGTH_MAX_M):
        raise ConfigError("shortest_m", shortest_m, f"{LEG_LENGTH_MIN_M} to {LEG_LENGTH_MAX_M} m")
    xy = leg_axis_xy(radius_m)
    height = xy @ np.array([a, b])  # ground height under each foot, up to a constant
    lengths = shortest_m + (height.max() - height)
    if lengths.max() > LEG_LENGTH_MAX_M + 1e-12:
        raise ConfigError(
            "leg length",
            round(float(lengths.max()), 6),
            f"<= {LEG_LENGTH_MAX_M} m: the slope needs more than the actuator's stroke",
        )
    return (float(lengths[0]), float(lengths[1]), float(lengths[2]))
