"""The six SEIS sensors on the LVL and the 6 x 6 transfer matrix (Sect. 5.2, Eq. 22, Appendix).

Each sensor measures, at its proof mass ``r_k`` and along its axis ``n_k``, the LVL
acceleration ``a`` (at the assembly centre of gravity) plus the rotational part
``alpha x r_k`` (Eq. 22).  The VBBs are pendulums and also sense rotation about their pivot
``pi_k`` (Appendix, Eq. 31):

    out_k = n_k . (a + alpha x r_k) + kappa D (alpha . pi_k) - g cos(alpha_k) (theta . pi_k)

with ``kappa = (J - m D^2) / (m D^2)`` (about 1.06 for the VBBs: J = 2.56e-4 kg m^2,
D = 0.0256 m, m = 0.19 kg), ``alpha_k`` the angle of the pendulum arm with the vertical and
``g`` Mars gravity.  With ``theta = -alpha / omega^2`` the outputs are ``T(f) @ [a, alpha]``:
the transfer matrix ``T`` (6 sensors x [ax, ay, az, alpha_x, alpha_y, alpha_z]) depends on
frequency only through the gravity term, which the paper neglects above 7 Hz.  The SPs have no
rotation sensitivity (Table 3).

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
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError
from seislvl.frequency.transfer import (
    InputKind,
    TransferFunction,
    frequency_response,
    platform_output_operator,
)
from seislvl.model import LEG_AZIMUTHS_DEG, LVLConfig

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
    "condition_number",
    "default_layout",
    "layout_from_dict",
    "layout_from_inventory",
    "layout_to_dict",
    "layout_variants",
    "load_layout",
    "recover_motion",
    "rotation_lever_arms",
    "save_layout",
    "sensor_response",
    "transfer_matrix",
    "transfer_matrix_parts",
    "vbb_inertia_ratio",
    "with_channel_orientation",
]

#: Mars surface gravity [m/s^2].
MARS_GRAVITY_M_S2 = 3.721
#: VBB pendulum inertia about the pivot, arm and mobile mass (Appendix) [kg m^2, m, kg].
VBB_INERTIA_KG_M2 = 2.56e-4
VBB_ARM_M = 0.0256
VBB_MASS_KG = 0.19
_UP = np.array([0.0, 0.0, 1.0])


def vbb_inertia_ratio(
    inertia_kg_m2: float = VBB_INERTIA_KG_M2, arm_m: float = VBB_ARM_M, mass_kg: float = VBB_MASS_KG
) -> float:
    """``(J - m D^2) / (m D^2)`` of Eq. 31 (about 1.06 for the VBBs)."""
    md2 = mass_kg * arm_m**2
    return (inertia_kg_m2 - md2) / md2


def axis_from_azimuth_dip(
    azimuth_deg: float, dip_deg: float, *, x_azimuth_deg: float = 0.0
) -> NDArray[np.float64]:
    """Unit vector in the LVL frame from a SEED azimuth and dip.

    Parameters
    ----------
    azimuth_deg
        Clockwise from north [deg] (SEED).
    dip_deg
        Positive downwards [deg] (SEED); the VBBs have about -30 (axes pointing up).
    x_azimuth_deg
        Geographic azimuth of the LVL's +X axis (the LVL frame is right-handed with Z up, so
        +Y is 90 degrees anticlockwise of +X seen from the top).
    """
    a = math.radians(x_azimuth_deg - azimuth_deg)  # anticlockwise angle from +X
    d = math.radians(dip_deg)
    return np.array([math.cos(d) * math.cos(a), math.cos(d) * math.sin(a), -math.sin(d)])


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
        if pos.shape != (3,) or not np.all(np.isfinite(pos)):
            raise ConfigError(f"{self.name}.position_m", self.position_m, "three finite numbers")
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


#: Radius of the VBB proof masses (half-way to the ring, Sect. 2) and of the SPs (on the ring
#: circle, 21.65 cm apart, Sect. 2) [m].
VBB_RADIUS_M = 0.0625
SP_RADIUS_M = 0.125
_VBB_SOURCE = (
    "Sect. 2: half-way to the ring, 120 deg apart; Appendix: J, m, D; assumptions: azimuth "
    "between the legs, height of the CoG, inverted pendulum leaning inwards"
)


def _vbb(name: str, azimuth_deg: float, axis: NDArray[np.float64], source: str) -> Sensor:
    a = math.radians(azimuth_deg)
    pos = (VBB_RADIUS_M * math.cos(a), VBB_RADIUS_M * math.sin(a), 0.0)
    return Sensor(name, pos, tuple(axis), vbb_inertia_ratio(), VBB_ARM_M, source=source)


def default_layout() -> SensorLayout:
    """The default positions and axes of the six sensors (see the module docstring)."""
    sensors = []
    for name, az in (("VBB U", 60.0), ("VBB V", 180.0), ("VBB W", 300.0)):
        a, e = math.radians(az), math.radians(30.0)
        axis = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
        sensors.append(_vbb(name, az, axis, _VBB_SOURCE + "; axis dip -30 deg (SEED)"))
    # (name, leg it sits by, axis): horizontal axes along +X and at 120 deg
    sps = (
        ("SP1", 3, (0.0, 0.0, 1.0)),
        ("SP2", 1, (1.0, 0.0, 0.0)),
        ("SP3", 2, (math.cos(math.radians(120)), math.sin(math.radians(120)), 0.0)),
    )
    for name, leg, axis in sps:
        a = math.radians(LEG_AZIMUTHS_DEG[leg - 1] - 30.0)
        pos = (SP_RADIUS_M * math.cos(a), SP_RADIUS_M * math.sin(a), 0.0)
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


def transfer_matrix_parts(layout: SensorLayout) -> tuple[NDArray, NDArray]:
    """``T(f) = T0 + T2 / omega^2``: the constant part and the VBB gravity-tilt part, (n, 6)."""
    t0 = np.zeros((len(layout.sensors), 6))
    t2 = np.zeros_like(t0)
    for k, s in enumerate(layout.sensors):
        n, r = np.array(s.axis), np.array(s.position_m)
        t0[k, 0:3] = n
        t0[k, 3:6] = np.cross(r, n)
        if layout.rotation_sensitivity and s.is_pendulum:
            pivot = s.pivot
            t0[k, 3:6] += s.inertia_ratio * s.arm_m * pivot
            t2[k, 3:6] = layout.gravity_m_s2 * float(s.arm @ _UP) * pivot
        t0[k] *= s.gain
        t2[k] *= s.gain
    return t0, t2


def transfer_matrix(layout: SensorLayout, freq_hz: ArrayLike) -> NDArray[np.float64]:
    """The 6 x 6 transfer matrix of Eq. 22 with the VBB terms of Eq. 31.

    ``outputs = T @ [a_x, a_y, a_z, alpha_x, alpha_y, alpha_z]`` with ``a`` the acceleration
    of the LVL at the assembly CoG [m/s^2] and ``alpha`` its angular acceleration [rad/s^2];
    outputs are in m/s^2 along each sensor axis, times the sensor's gain.

    Returns
    -------
    ndarray, shape (n_sensors, 6, n_freq)

    Raises
    ------
    ConfigError
        At 0 Hz when the gravity term is on (it grows as 1/f^2).
    """
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ConfigError("freq_hz", freq_hz, "a 1-D array of finite values >= 0")
    t0, t2 = transfer_matrix_parts(layout)
    if not np.any(t2):
        return np.repeat(t0[:, :, None], f.size, axis=2)
    omega2 = (2 * np.pi * f) ** 2
    if np.any(omega2 == 0):
        raise ConfigError("freq_hz", 0.0, "> 0 with the VBB gravity term")
    return t0[:, :, None] + t2[:, :, None] / omega2


def recover_motion(t: NDArray[np.float64], outputs: ArrayLike) -> NDArray[np.complex128]:
    """Invert Eq. 22: LVL ``[a, alpha]`` from six sensor outputs, frequency by frequency.

    Parameters
    ----------
    t
        (6, 6, n_freq) transfer matrix.
    outputs
        (6, n_freq) or (6, n_in, n_freq) sensor outputs (spectra).

    Returns
    -------
    ndarray
        (6, n_freq) or (6, n_in, n_freq): the LVL acceleration and angular acceleration.
    """
    y = np.asarray(outputs)
    tt = np.moveaxis(t, -1, 0)  # (n_freq, 6, 6)
    if y.ndim == 2:
        return np.linalg.solve(tt, np.moveaxis(y, -1, 0)[..., None])[..., 0].T
    x = np.linalg.solve(tt, np.moveaxis(y, -1, 0))  # (n_freq, 6, n_in)
    return np.moveaxis(x, 0, -1)


def condition_number(t: NDArray[np.float64]) -> NDArray[np.float64]:
    """2-norm condition number of the transfer matrix at each frequency, (n_freq,)."""
    return np.linalg.cond(np.moveaxis(t, -1, 0))


def sensor_response(
    config: LVLConfig,
    freq_hz: ArrayLike,
    *,
    layout: SensorLayout | None = None,
    inputs: InputKind = "rigid",
    method: str = "modal",
) -> TransferFunction:
    """Full chain ground motion -> LVL -> the six sensors.

    The LVL transfer function (:func:`seislvl.frequency.transfer.frequency_response`, platform
    translation at the CoG and rotation) times the sensor transfer matrix.  Outputs are
    sensor accelerations per ground acceleration (dimensionless: the same ratio holds for
    velocity or displacement), so a sensor along X on a rigid platform reads 1 at low
    frequency.

    Returns
    -------
    TransferFunction
        ``values`` (6 sensors, n_in, n_freq).
    """
    layout = default_layout() if layout is None else layout
    t0, t2 = transfer_matrix_parts(layout)
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    n = len(layout.sensors)
    tilted = np.flatnonzero(np.any(t2 != 0, axis=1))  # the VBBs, with the gravity term on
    if tilted.size and np.any(f == 0):
        raise ConfigError("freq_hz", 0.0, "> 0 with the VBB gravity term")
    op = platform_output_operator(config)
    ops = np.vstack([t0 @ op, t2[tilted] @ op])
    h = frequency_response(config, f, inputs=inputs, outputs=ops, method=method)  # type: ignore[arg-type]
    values = h.values[:n]
    if tilted.size:
        values[tilted] += h.values[n:] / ((2 * np.pi * f) ** 2)
    return TransferFunction(h.freq_hz, values, layout.names, h.input_names)


_SENSOR_FIELDS = (
    "name",
    "position_m",
    "axis",
    "inertia_ratio",
    "arm_m",
    "gain",
    "arm_direction",
    "source",
)


def layout_to_dict(layout: SensorLayout) -> dict[str, Any]:
    """Plain data for TOML: every field of every sensor (``arm_direction`` written out)."""
    sensors = []
    for s in layout.sensors:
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
        "gravity_m_s2": layout.gravity_m_s2,
        "rotation_sensitivity": layout.rotation_sensitivity,
        "sensor": sensors,
    }


def _typed(where: str, value: Any, kind: type | tuple[type, ...], allowed: str) -> Any:
    if isinstance(value, bool) and kind is not bool:
        raise ConfigError(where, value, allowed)
    if not isinstance(value, kind):
        raise ConfigError(where, value, allowed)
    return value


def _vector(where: str, value: Any) -> tuple[float, float, float]:
    if not (isinstance(value, list | tuple) and len(value) == 3):
        raise ConfigError(where, value, "three numbers")
    return tuple(float(_typed(where, x, int | float, "three numbers")) for x in value)


def layout_from_dict(data: Mapping[str, Any]) -> SensorLayout:
    """Build a layout from plain data (as :func:`layout_to_dict` writes); strict types.

    Raises
    ------
    ConfigError
        For an unknown key, a value of the wrong type or an invalid value.
    """
    for key in data:
        if key not in ("gravity_m_s2", "rotation_sensitivity", "sensor"):
            raise ConfigError(str(key), data[key], "gravity_m_s2, rotation_sensitivity, sensor")
    rows = data.get("sensor")
    if not isinstance(rows, list) or not rows:
        raise ConfigError("sensor", rows, "a list of [[sensor]] tables")
    sensors = []
    for k, row in enumerate(rows):
        if not isinstance(row, Mapping):
            raise ConfigError(f"sensor[{k}]", row, "a table")
        for key in row:
            if key not in _SENSOR_FIELDS:
                raise ConfigError(f"sensor[{k}].{key}", row[key], ", ".join(_SENSOR_FIELDS))
        for key in ("name", "position_m", "axis"):
            if key not in row:
                raise ConfigError(f"sensor[{k}].{key}", None, "present")
        where = f"sensor[{k}]"
        arm = row.get("arm_direction")
        sensors.append(
            Sensor(
                _typed(f"{where}.name", row["name"], str, "a string"),
                _vector(f"{where}.position_m", row["position_m"]),
                _vector(f"{where}.axis", row["axis"]),
                float(
                    _typed(
                        f"{where}.inertia_ratio",
                        row.get("inertia_ratio", 0.0),
                        int | float,
                        "a number >= 0",
                    )
                ),
                float(
                    _typed(f"{where}.arm_m", row.get("arm_m", 0.0), int | float, "a number >= 0")
                ),
                float(_typed(f"{where}.gain", row.get("gain", 1.0), int | float, "a number > 0")),
                None if arm is None else _vector(f"{where}.arm_direction", arm),
                _typed(f"{where}.source", row.get("source", ""), str, "a string"),
            )
        )
    return SensorLayout(
        tuple(sensors),
        float(
            _typed(
                "gravity_m_s2",
                data.get("gravity_m_s2", MARS_GRAVITY_M_S2),
                int | float,
                "a number >= 0",
            )
        ),
        _typed("rotation_sensitivity", data.get("rotation_sensitivity", True), bool, "true/false"),
    )


def save_layout(layout: SensorLayout, path: str | Path) -> None:
    """Write a layout as TOML (exact round trip with :func:`load_layout`), under a temporary
    name renamed into place (:func:`seislvl.io_safe.atomic_write_text`)."""
    import tomli_w

    from seislvl.io_safe import atomic_write_text

    atomic_write_text(path, tomli_w.dumps(layout_to_dict(layout)), "layout file")


def load_layout(path: str | Path) -> SensorLayout:
    """Read a TOML layout written by :func:`save_layout` or by hand.

    Raises
    ------
    ConfigError
        For a file that cannot be read, is not UTF-8 TOML, or holds an invalid layout.
    """
    import tomllib

    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError("layout file", str(path), f"valid UTF-8 TOML ({exc})") from None
    except OSError as exc:
        raise ConfigError("layout file", str(path), f"a readable file ({exc.strerror})") from None
    return layout_from_dict(data)


def rotation_lever_arms(layout: SensorLayout, freq_hz: float = 15.0) -> NDArray[np.float64]:
    """Effective lever arm of the layout for each rotation axis [m], (3,) for X, Y, Z.

    ``1 / ||row of T^-1||`` for the three angular-acceleration rows of the inverse transfer
    matrix (Eq. 22 with Eq. 31) at ``freq_hz``: the angular acceleration error per unit of
    sensor-output error is one over it.  A rotation error of the order of
    ``(output error) / (lever arm)`` follows: with Table 3's calibration errors about 2 mm
    divided by it.

    Raises
    ------
    ConfigError
        If the layout does not have exactly six sensors or the matrix is singular.
    """
    if len(layout.sensors) != 6:
        raise ConfigError("sensors", len(layout.sensors), "exactly six for Eq. 22")
    t = transfer_matrix(layout, [freq_hz])[:, :, 0]
    try:
        inv = np.linalg.inv(t)
    except np.linalg.LinAlgError:
        raise ConfigError("layout", layout.names, "a non-singular transfer matrix") from None
    return 1.0 / np.linalg.norm(inv[3:6], axis=1)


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
            a = math.radians(leg_az - 30.0)
            target = (SP_RADIUS_M * math.cos(a), SP_RADIUS_M * math.sin(a))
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
