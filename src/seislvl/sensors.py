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
:mod:`seislvl.geometry`).  Where the text gives no number the choice is stated:

* VBB U, V, W: proof masses half-way from the ring centre to the ring (r = 0.0625 m), at the
  height of the assembly CoG, at 120 degrees from each other; placed between the legs
  (azimuths 60, 180, 300 degrees from +X, an assumption), each axis pointing radially outwards
  and 30 degrees above the horizontal (SEED dip -30, as the real -29.2 to -29.7).  The pivot is
  horizontal, perpendicular to the axis; the arm is perpendicular to both, tilted 30 degrees
  from the vertical.
* SP1, SP2, SPZ: just outside the ring on the 0.125 m circle (21.65 cm apart = 0.125 m x
  sqrt 3), each 30 degrees clockwise ("to the right", seen from the top) of legs 1, 2, 3 (the
  30 degrees are an assumption), at the CoG height.  SP1 and SP2 horizontal with axes 120
  degrees apart (SP1 along +X, SP2 at 120 degrees), SPZ vertical.

Orientations can be read from a StationXML inventory instead (:func:`layout_from_inventory`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.config import LVLConfig
from seislvl.errors import ConfigError
from seislvl.geometry import LEG_AZIMUTHS_DEG
from seislvl.transfer import (
    InputKind,
    TransferFunction,
    frequency_response,
    platform_output_operator,
)

__all__ = [
    "MARS_GRAVITY_M_S2",
    "VBB_ARM_M",
    "VBB_INERTIA_KG_M2",
    "VBB_MASS_KG",
    "Sensor",
    "SensorLayout",
    "axis_from_azimuth_dip",
    "condition_number",
    "default_layout",
    "layout_from_inventory",
    "recover_motion",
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
    """

    name: str
    position_m: tuple[float, float, float]
    axis: tuple[float, float, float]
    inertia_ratio: float = 0.0
    arm_m: float = 0.0
    gain: float = 1.0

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

    @property
    def is_pendulum(self) -> bool:
        """True for a sensor with rotation sensitivity (the VBBs)."""
        return self.arm_m > 0

    @property
    def arm_direction(self) -> NDArray[np.float64]:
        """Unit vector from pivot to centre of gravity: the up direction made normal to the
        axis (an inverted pendulum); its angle with the vertical is ``alpha`` of Eq. 31."""
        n = np.array(self.axis)
        p = _UP - (_UP @ n) * n
        norm = np.linalg.norm(p)
        if norm < 1e-12:
            raise ConfigError(f"{self.name}.axis", self.axis, "not vertical for a pendulum")
        return p / norm

    @property
    def pivot(self) -> NDArray[np.float64]:
        """Pivot direction ``pi = p x n``, so that rotation about it moves the mass along n."""
        return np.cross(self.arm_direction, np.array(self.axis))


@dataclass(frozen=True)
class SensorLayout:
    """The six sensors and the physics of their outputs.

    Attributes
    ----------
    sensors
        Six :class:`Sensor` (default order VBB U, V, W, SP1, SP2, SPZ).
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


def _vbb(name: str, azimuth_deg: float, axis: NDArray[np.float64]) -> Sensor:
    a = math.radians(azimuth_deg)
    pos = (0.0625 * math.cos(a), 0.0625 * math.sin(a), 0.0)
    return Sensor(name, pos, tuple(axis), vbb_inertia_ratio(), VBB_ARM_M)


def default_layout() -> SensorLayout:
    """The default positions and axes of the six sensors (see the module docstring)."""
    sensors = []
    for name, az in (("VBB U", 60.0), ("VBB V", 180.0), ("VBB W", 300.0)):
        a, e = math.radians(az), math.radians(30.0)
        sensors.append(
            _vbb(
                name,
                az,
                np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)]),
            )
        )
    sp_axes = {"SP1": (1.0, 0.0, 0.0),
               "SP2": (math.cos(math.radians(120)), math.sin(math.radians(120)), 0.0),
               "SPZ": (0.0, 0.0, 1.0)}  # fmt: skip
    for (name, axis), leg_az in zip(sp_axes.items(), LEG_AZIMUTHS_DEG, strict=True):
        a = math.radians(leg_az - 30.0)
        sensors.append(Sensor(name, (0.125 * math.cos(a), 0.125 * math.sin(a), 0.0), axis))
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
        new = replace(_vbb(name, az, axis), gain=old.gain)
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
            t2[k, 3:6] = layout.gravity_m_s2 * float(s.arm_direction @ _UP) * pivot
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

    The LVL transfer function (:func:`seislvl.transfer.frequency_response`, platform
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
