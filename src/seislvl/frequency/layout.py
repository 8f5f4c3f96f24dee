"""The six SEIS sensors on the LVL: positions, axes, pendulum arms and their files (Sect. 2,
Appendix).

Default layout (Sect. 2, Fig. 2; positions relative to the assembly CoG, LVL frame of
:mod:`seislvl.model.geometry`).  Every number is a named field of :class:`Sensor` with its source
(``Sensor.source``); ``seislvl layout -o FILE.toml`` writes it for editing:

* VBB U, V, W: proof masses half-way from the ring centre to the ring (r = 0.0625 m, Sect. 2)
  at 120 degrees from each other (Sect. 2); placed between the legs (azimuths 60, 180, 300
  degrees from +X, U-V-W anticlockwise as the real channels' azimuths 135/15/255 are:
  assumption), at the height of the assembly CoG (assumption), each axis pointing radially
  outwards and 30 degrees above the horizontal (SEED dip -29.2 to -29.7 for the real VBBs).
  The VBBs use gravity to lower their eigenfrequency (Appendix), so they are inverted
  pendulums: the arm points up, perpendicular to the axis, leaning towards the sphere centre
  (assumption: the direction is not public).  Eq. 31 with ``(J - mD^2)/(mD^2)`` = 1.06 and
  D = 25.6 mm (Appendix).
* SP1, SP2, SP3: as the channels are named on InSight, SP1 (?HU) is the vertical SP and SP2,
  SP3 (?HV, ?HW) are horizontal with axes 120 degrees apart (Table 1 footnote).  Each sits
  just outside the ring on the 0.125 m circle, 30 degrees clockwise ("to the right", seen from
  the top) of a leg (Sect. 2; 21.65 cm apart = 0.125 m x sqrt 3).  Assumptions: SP1 by leg 3,
  SP2 by leg 1 with its axis along +X, SP3 by leg 2 with its axis at 120 degrees, all at the
  height of the CoG.  The symmetric alternatives (both horizontal axes tangential, or both
  radial) make the transfer matrix exactly singular whatever the assignment, so the real
  axes cannot be symmetric in that way; this choice is not singular.

How much the six-sensor results depend on each of these assumptions is in the report
(``seislvl reproduce``, Sect. 5.2 layout sensitivity).

Orientations can be read from a StationXML inventory instead (:func:`layout_from_inventory`).
Layouts are written to and read from TOML by :mod:`seislvl.frequency.layout_files`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import ConfigError
from seislvl.frames import rotation_about_vertical
from seislvl.frequency.sensor_axes import (
    MARS_GRAVITY_M_S2,
    VBB_ARM_M,
    VBB_INERTIA_KG_M2,
    VBB_MASS_KG,
    axis_from_azimuth_dip,
    vbb_inertia_ratio,
)
from seislvl.model import LEG_AZIMUTHS_DEG

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "MARS_GRAVITY_M_S2",
    "SP_RADIUS_M",
    "VBB_ARM_M",
    "VBB_INERTIA_KG_M2",
    "VBB_MASS_KG",
    "VBB_RADIUS_M",
    "Sensor",
    "SensorLayout",
    "axis_from_azimuth_dip",
    "default_layout",
    "layout_from_inventory",
    "layout_variants",
    "vbb_inertia_ratio",
    "with_channel_orientation",
]

_UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Sensor:
    """One sensing axis of SEIS.

    Attributes
    ----------
    name
        E.g. ``"VBB U"``, ``"SP1"``.
    position_m
        Proof-mass centre of gravity relative to the assembly CoG, LVL frame [m].
    axis
        Sensitivity direction (normalised on construction).
    inertia_ratio
        ``(J - m D^2)/(m D^2)`` for a pendulum (VBB, Eq. 31); 0 for a sensor without rotation
        sensitivity (SP, Table 3).
    arm_m
        Pendulum arm ``D`` from pivot to centre of gravity [m]; 0 for the SPs.
    gain
        Relative gain (1 nominal; calibration errors of Table 3 perturb it).
    arm_direction
        For a pendulum: unit vector from pivot to centre of gravity, perpendicular to the
        axis.  ``None`` (default): the up direction made normal to the axis, an inverted
        pendulum whose arm leans away from the axis' horizontal direction.
    source
        Where the numbers come from ("Sect. 2 ...", "assumption: ...").
    """

    name: str
    position_m: tuple[float, float, float]
    axis: tuple[float, float, float]
    inertia_ratio: float = 0.0
    arm_m: float = 0.0
    gain: float = 1.0
    arm_direction: tuple[float, float, float] | None = None
    source: str = ""

    def __post_init__(self) -> None:
        pos = np.asarray(self.position_m, dtype=float)
        ax = np.asarray(self.axis, dtype=float)
        if pos.shape != (3,) or not (np.all(np.isfinite(pos)) and np.abs(pos).max() <= 10.0):
            raise ConfigError(  # 10 m: any seismometer on any stand, as POINT_MAX_M
                f"{self.name}.position_m", self.position_m, "three finite numbers within 10 m"
            )
        norm = float(np.linalg.norm(ax)) if ax.shape == (3,) else 0.0
        if not (norm > 0 and math.isfinite(norm)):
            raise ConfigError(f"{self.name}.axis", self.axis, "a finite non-zero 3-vector")
        for name in ("inertia_ratio", "arm_m"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ConfigError(f"{self.name}.{name}", getattr(self, name), ">= 0 and finite")
        if not (math.isfinite(self.gain) and self.gain > 0):
            raise ConfigError(f"{self.name}.gain", self.gain, "> 0 and finite")
        object.__setattr__(self, "position_m", tuple(float(x) for x in pos))
        object.__setattr__(self, "axis", tuple(float(x) for x in ax / norm))
        if not isinstance(self.source, str):
            raise ConfigError(f"{self.name}.source", self.source, "a string")
        if self.arm_direction is not None:
            arm = np.asarray(self.arm_direction, dtype=float)
            a_norm = float(np.linalg.norm(arm)) if arm.shape == (3,) else 0.0
            if not (a_norm > 0 and math.isfinite(a_norm)):
                raise ConfigError(
                    f"{self.name}.arm_direction", self.arm_direction, "a finite non-zero 3-vector"
                )
            arm = arm / a_norm
            if abs(float(arm @ (ax / norm))) > 1e-6:
                raise ConfigError(
                    f"{self.name}.arm_direction",
                    self.arm_direction,
                    "perpendicular to the axis (|arm . axis| <= 1e-6)",
                )
            object.__setattr__(self, "arm_direction", tuple(float(x) for x in arm))

    @property
    def is_pendulum(self) -> bool:
        """True for a sensor with rotation sensitivity (the VBBs)."""
        return self.arm_m > 0

    @property
    def arm(self) -> NDArray[np.float64]:
        """Unit vector from pivot to centre of gravity (:attr:`arm_direction`, or the up
        direction made normal to the axis); its angle with the vertical is ``alpha`` of
        Eq. 31."""
        if self.arm_direction is not None:
            return np.array(self.arm_direction)
        n = np.array(self.axis)
        p = _UP - (_UP @ n) * n
        norm = np.linalg.norm(p)
        if norm < 1e-12:
            raise ConfigError(f"{self.name}.axis", self.axis, "not vertical for a pendulum")
        return p / norm

    @property
    def arm_vertical_cosine(self) -> float:
        """``cos(alpha)`` of Eq. 31: the vertical component of :attr:`arm`."""
        return float(self.arm @ _UP)

    @property
    def pivot(self) -> NDArray[np.float64]:
        """Pivot direction ``pi = p x n``, so that rotation about it moves the mass along n."""
        return np.cross(self.arm, np.array(self.axis))

    @property
    def percussion_distance_m(self) -> float:
        """Distance from the pivot to the centre of percussion, ``J/(mD) = (1 + ratio) D``
        (52.6 mm for the VBBs); 0 for the SPs."""
        return (1.0 + self.inertia_ratio) * self.arm_m if self.is_pendulum else 0.0


@dataclass(frozen=True)
class SensorLayout:
    """The six sensors and the physics of their outputs.

    Attributes
    ----------
    sensors
        Six :class:`Sensor` (default order VBB U, V, W, SP1, SP2, SP3).
    gravity_m_s2
        Local gravity for the tilt term of Eq. 31 (Mars: 3.721).
    rotation_sensitivity
        Include the VBB rotation terms of Eq. 31 (both the inertial and the gravity one).
    """

    sensors: tuple[Sensor, ...]
    gravity_m_s2: float = MARS_GRAVITY_M_S2
    rotation_sensitivity: bool = True
    _names: tuple[str, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.sensors or not all(isinstance(s, Sensor) for s in self.sensors):
            raise ConfigError("sensors", self.sensors, "a non-empty sequence of Sensor")
        object.__setattr__(self, "sensors", tuple(self.sensors))
        names = tuple(s.name for s in self.sensors)
        if len(set(names)) != len(names):
            raise ConfigError("sensors", names, "distinct names")
        if not (math.isfinite(self.gravity_m_s2) and self.gravity_m_s2 >= 0):
            raise ConfigError("gravity_m_s2", self.gravity_m_s2, ">= 0 and finite")
        object.__setattr__(self, "_names", names)

    @property
    def names(self) -> tuple[str, ...]:
        """Sensor names, in order."""
        return self._names

    def sensor(self, name: str) -> Sensor:
        """A sensor by name (raises :class:`ConfigError` if unknown)."""
        if name not in self._names:
            raise ConfigError("sensor", name, f"one of {', '.join(self._names)}")
        return self.sensors[self._names.index(name)]

    def with_sensor(self, sensor: Sensor) -> SensorLayout:
        """Copy with the sensor of the same name replaced."""
        self.sensor(sensor.name)
        return replace(
            self, sensors=tuple(sensor if s.name == sensor.name else s for s in self.sensors)
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON and TOML: every field of every sensor (``arm_direction``
        written out); :func:`seislvl.frequency.layout_from_dict` reads it back."""
        sensors = []
        for s in self.sensors:
            d = {
                "name": s.name,
                "position_m": list(s.position_m),
                "axis": list(s.axis),
                "inertia_ratio": s.inertia_ratio,
                "arm_m": s.arm_m,
                "gain": s.gain,
                "source": s.source,
            }
            if s.is_pendulum:
                d["arm_direction"] = s.arm.tolist()
            sensors.append(d)
        return {
            "gravity_m_s2": self.gravity_m_s2,
            "rotation_sensitivity": self.rotation_sensitivity,
            "sensor": sensors,
        }

    def format_text(self) -> str:
        """One line per sensor (position [mm] from the CoG, axis, pendulum arm, source) and
        the physics of the outputs."""
        lines = [f"{'sensor':7s} {'position [mm]':>24s} {'axis':>22s} {'arm':>22s}  source"]
        for sn in self.sensors:
            pos = ", ".join(f"{1e3 * x:6.1f}" for x in sn.position_m)
            axis = ", ".join(f"{x:6.3f}" for x in sn.axis)
            arm = ", ".join(f"{x:6.3f}" for x in sn.arm) if sn.is_pendulum else "-"
            lines.append(f"{sn.name:7s} {pos:>24s} {axis:>22s} {arm:>22s}  {sn.source}")
        lines.append(
            f"gravity {self.gravity_m_s2} m/s^2, VBB rotation terms (Eq. 31) "
            f"{'on' if self.rotation_sensitivity else 'off'}"
        )
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """Top view: each sensor at its position [mm] with the horizontal part of its axis
        (an arrow; a vertical axis shows as a ring); returns the Plot."""
        ax = new_figure((4.5, 4.5)).subplots() if ax is None else ax
        for sn in self.sensors:
            x, y = 1e3 * sn.position_m[0], 1e3 * sn.position_m[1]
            ax.plot([x], [y], "o", color="0.3")
            ax.annotate(
                "", xy=(x + 30 * sn.axis[0], y + 30 * sn.axis[1]), xytext=(x, y),
                arrowprops={"arrowstyle": "->"},
            )  # fmt: skip
            if abs(sn.axis[2]) > 0.5:
                ax.plot([x], [y], "o", mfc="none", ms=12, color="tab:red")
            ax.annotate(sn.name, (x, y), textcoords="offset points", xytext=(4, -10))
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm] (leg 1)")
        ax.set_ylabel("y [mm]")
        ax.set_title("sensors seen from above (axes: arrows; vertical: rings)", fontsize="small")
        ax.grid(True, alpha=0.3)
        return ax


#: Radius of the VBB proof masses (half-way to the ring, Sect. 2) and of the SPs (on the ring
#: circle, 21.65 cm apart, Sect. 2) [m].
VBB_RADIUS_M = 0.0625
SP_RADIUS_M = 0.125
_VBB_SOURCE = (
    "Sect. 2: half-way to the ring, 120 deg apart; Appendix: J, m, D; assumptions: azimuth "
    "between the legs, height of the CoG, inverted pendulum leaning inwards"
)


def _on_circle(radius_m: float, azimuth_deg: float) -> tuple[float, float, float]:
    """The point at ``radius_m`` from the CoG at ``azimuth_deg`` from +X, at the CoG's height."""
    x, y, z = rotation_about_vertical(azimuth_deg) @ np.array([radius_m, 0.0, 0.0])
    return (float(x), float(y), float(z))


def _vbb(name: str, azimuth_deg: float, axis: NDArray[np.float64], source: str) -> Sensor:
    pos = _on_circle(VBB_RADIUS_M, azimuth_deg)
    return Sensor(name, pos, tuple(axis), vbb_inertia_ratio(), VBB_ARM_M, source=source)


def default_layout() -> SensorLayout:
    """The default positions and axes of the six sensors (see the module docstring)."""
    sensors = []
    e = math.radians(30.0)  # axes 30 deg above the horizontal, pointing outwards
    for name, az in (("VBB U", 60.0), ("VBB V", 180.0), ("VBB W", 300.0)):
        axis = rotation_about_vertical(az) @ np.array([math.cos(e), 0.0, math.sin(e)])
        sensors.append(_vbb(name, az, axis, _VBB_SOURCE + "; axis dip -30 deg (SEED)"))
    # (name, leg it sits by, axis): horizontal axes along +X and at 120 deg
    sps = (
        ("SP1", 3, (0.0, 0.0, 1.0)),
        ("SP2", 1, (1.0, 0.0, 0.0)),
        ("SP3", 2, tuple(float(x) for x in rotation_about_vertical(120.0) @ [1.0, 0.0, 0.0])),
    )
    for name, leg, axis in sps:
        pos = _on_circle(SP_RADIUS_M, LEG_AZIMUTHS_DEG[leg - 1] - 30.0)
        kind = "vertical" if axis[2] else "horizontal"
        src = (
            f"InSight channels: {name} {kind}; Sect. 2: on the 0.125 m circle to the right of "
            f"a leg; assumptions: by leg {leg}, height of the CoG"
            + ("" if axis[2] else ", axis azimuth (Table 1 footnote: the two 120 deg apart)")
        )
        sensors.append(Sensor(name, pos, axis, source=src))
    return SensorLayout(tuple(sensors))


def with_channel_orientation(
    layout: SensorLayout,
    name: str,
    azimuth_deg: float,
    dip_deg: float,
    *,
    x_azimuth_deg: float = 0.0,
) -> SensorLayout:
    """Copy of ``layout`` with the axis of sensor ``name`` set from a SEED azimuth and dip.

    A VBB proof mass is put half-way to the ring (0.0625 m) along the horizontal direction of
    its new axis, as in the default layout; an SP keeps its position.  The sensor's gain is
    kept.

    Parameters
    ----------
    layout
        Layout to modify.
    name
        Sensor of ``layout`` (e.g. ``"VBB U"``).
    azimuth_deg, dip_deg
        SEED azimuth (clockwise from north) and dip (positive downwards) [deg].
    x_azimuth_deg
        Geographic azimuth of the LVL's +X axis [deg].

    Raises
    ------
    ConfigError
        If the sensor is unknown or the angles are not finite.
    """
    old = layout.sensor(name)
    if not (math.isfinite(azimuth_deg) and math.isfinite(dip_deg) and abs(dip_deg) <= 90):
        raise ConfigError(
            f"{name} azimuth/dip", (azimuth_deg, dip_deg), "finite, dip within -90..90 deg"
        )
    axis = axis_from_azimuth_dip(azimuth_deg, dip_deg, x_azimuth_deg=x_azimuth_deg)
    if old.is_pendulum:
        az = math.degrees(math.atan2(axis[1], axis[0]))
        src = f"azimuth and dip from the inventory; {_VBB_SOURCE}"
        new = replace(_vbb(name, az, axis, src), gain=old.gain, arm_direction=None)
    else:
        new = replace(old, axis=tuple(axis))
    return layout.with_sensor(new)


def layout_from_inventory(
    inventory: object,
    *,
    channels: Sequence[str] = ("BHU", "BHV", "BHW"),
    names: Sequence[str] = ("VBB U", "VBB V", "VBB W"),
    x_azimuth_deg: float = 0.0,
    base: SensorLayout | None = None,
) -> SensorLayout:
    """Replace VBB orientations by those of an ObsPy ``Inventory`` (azimuth, dip).

    Each VBB proof mass is put half-way to the ring (0.0625 m) along the horizontal direction
    of its axis, as in the default layout (:func:`with_channel_orientation`).

    Parameters
    ----------
    inventory
        An :class:`obspy.Inventory` holding the channels.
    channels
        Channel codes to use, in the order of ``names``.
    names
        Sensors of ``base`` to replace.
    x_azimuth_deg
        Geographic azimuth of the LVL's +X axis.
    base
        Layout to modify (default :func:`default_layout`).

    Raises
    ------
    ConfigError
        If a channel is missing or has no orientation.
    """
    layout = default_layout() if base is None else base
    for code, name in zip(channels, names, strict=True):
        found = inventory.select(channel=code)  # type: ignore[attr-defined]
        chans = [c for net in found for sta in net for c in sta]
        if not chans:
            raise ConfigError("channel", code, "a channel present in the inventory")
        ch = chans[0]
        if ch.azimuth is None or ch.dip is None:
            raise ConfigError(f"{code}.azimuth/dip", (ch.azimuth, ch.dip), "numbers")
        layout = with_channel_orientation(
            layout, name, float(ch.azimuth), float(ch.dip), x_azimuth_deg=x_azimuth_deg
        )
    return layout


def layout_variants(base: SensorLayout | None = None) -> dict[str, SensorLayout]:
    """The default layout with one unstated quantity changed at a time (Sect. 5.2).

    The quantities the sources do not give (see the module docstring): the direction of the
    VBB pendulum arms, the heights of the proof masses relative to the CoG, and which SP sits
    by which leg.  Used by the report to show how much the six-sensor results depend on each.

    Returns
    -------
    dict
        Name -> layout; ``"default"`` first.
    """
    base = default_layout() if base is None else base
    out = {"default": base}

    def moved(kind: str, dz: float) -> SensorLayout:
        return replace(
            base,
            sensors=tuple(
                replace(s, position_m=(s.position_m[0], s.position_m[1], s.position_m[2] + dz))
                if s.is_pendulum == (kind == "VBB")
                else s
                for s in base.sensors
            ),
        )

    def flipped(s: Sensor) -> Sensor:
        if not s.is_pendulum:
            return s
        n = np.array(s.axis)
        h = np.array([n[0], n[1], 0.0])
        return replace(s, axis=tuple(n - 2 * h), arm_direction=None)

    out["VBB axes inwards (arms lean outwards)"] = replace(
        base, sensors=tuple(flipped(s) for s in base.sensors)
    )
    for dz in (0.05, -0.05):
        out[f"VBB masses {100 * dz:+.0f} cm"] = moved("VBB", dz)
        out[f"SP masses {100 * dz:+.0f} cm"] = moved("SP", dz)
    sps = [s for s in base.sensors if not s.is_pendulum]
    if len(sps) == 3:
        vertical = next(s for s in sps if abs(s.axis[2]) > 0.99)
        spots = [s.position_m for s in sps]
        for leg_az, leg in zip(LEG_AZIMUTHS_DEG, (1, 2, 3), strict=True):
            target = _on_circle(SP_RADIUS_M, leg_az - 30.0)
            spot = min(spots, key=lambda p: math.hypot(p[0] - target[0], p[1] - target[1]))
            if spot == vertical.position_m:
                continue
            # the vertical SP and the horizontal one at that spot change places
            other = next(s for s in sps if s.position_m == spot)
            swap = {vertical.name: replace(vertical, position_m=spot),
                    other.name: replace(other, position_m=vertical.position_m)}  # fmt: skip
            out[f"vertical SP by leg {leg}"] = replace(
                base, sensors=tuple(swap.get(s.name, s) for s in base.sensors)
            )
    out["Eq. 31 rotation terms off"] = replace(base, rotation_sensitivity=False)
    return out
