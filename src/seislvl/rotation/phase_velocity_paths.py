"""Phase velocity of Rayleigh waves from the LVL's rotation and vertical acceleration (Eq. 20),
along each path a record allows (Sect. 5.2).

- from the feet: finite differences of the ground motion between the three feet (Eq. 21;
  HP3 records only, :func:`seislvl.rotation.feet.rotation_from_feet`);
- from the six sensors: Eq. 22 (with Eq. 31) inverted for the platform's acceleration and
  rotation rate;
- in the ground frame: the same with the LVL's mechanical response of the configuration
  removed (:func:`seislvl.rotation.ground_frame.ground_motion_from_platform`).

The rotation is projected on the transverse axis ``z x p`` (``p`` the propagation direction,
from the source towards the LVL centre).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.defaults import PHASE_BAND_HZ
from seislvl.errors import ConfigError
from seislvl.frequency import SensorLayout
from seislvl.model import LVLConfig
from seislvl.rotation.curvature import CurvatureBias, curvature_bias
from seislvl.rotation.feet import rotation_from_feet, transverse_axis
from seislvl.rotation.ground_frame import GroundMotion, ground_motion_from_platform
from seislvl.rotation.hp3 import HP3Record
from seislvl.rotation.phase_velocity import PhaseVelocityFit, fit_phase_velocity
from seislvl.rotation.platform_bias import PlatformBias, platform_bias
from seislvl.rotation.six_sensors import (
    MIN_INVERSION_FREQ_HZ,
    LVLMotion,
    lvl_motion_from_outputs,
    lvl_motion_from_sensors,
    outputs_from_stream,
)

__all__ = [
    "PhaseVelocities",
    "phase_velocities_from_hp3",
    "phase_velocities_from_six_channels",
    "transverse_axis_from_azimuth",
]


@dataclass(frozen=True)
class PhaseVelocities:
    """Eq. 20 fitted along each path of one record (a :class:`seislvl.model.Result`).

    Attributes
    ----------
    band_hz
        The band-pass of the fits [Hz].
    sensors
        From the six sensors (platform motion).
    ground
        With the LVL response removed (ground motion).
    motion
        The platform motion recovered from the six sensors.
    ground_motion
        The ground motion recovered from it.
    feet
        From the feet (HP3 records; ``None`` for six recorded channels).
    source_azimuth_deg
        The source azimuth the transverse axis was taken from (six recorded channels;
        ``None`` for HP3 records, which know their source).
    platform
        The predicted bias of the platform-frame (six-sensor) velocity from the LVL's
        rocking modes (:func:`seislvl.rotation.platform_bias`).
    curvature
        The wavefront-curvature bias of each estimate for the record's known source
        (:func:`seislvl.rotation.curvature.curvature_bias`; HP3 records, ``None`` for six
        recorded channels, whose source distance is not known).
    """

    band_hz: tuple[float, float]
    sensors: PhaseVelocityFit
    ground: PhaseVelocityFit
    motion: LVLMotion
    ground_motion: GroundMotion
    feet: PhaseVelocityFit | None = None
    source_azimuth_deg: float | None = None
    platform: PlatformBias | None = None
    curvature: CurvatureBias | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``feet`` (when known), ``sensors`` and ``ground``, each with
        ``c_m_s`` and ``c_err_m_s``; ``sensors`` with its rate, ``ground`` with
        :meth:`seislvl.rotation.ground_frame.GroundMotion.to_dict`."""
        out: dict[str, Any] = {}

        def fit(f: PhaseVelocityFit) -> dict[str, Any]:
            return {"c_m_s": f.c_m_s, "c_err_m_s": f.c_err_m_s, "reliable": f.reliable,
                    "problem": f.problem}  # fmt: skip

        problem = self.ground_problem
        out["ground"] = {**fit(self.ground), **self.ground_motion.to_dict(),
                         "c_err_m_s": self.ground_error_m_s,
                         "c_err_fit_m_s": self.ground.c_err_m_s,
                         "reliable": problem is None, "problem": problem}  # fmt: skip
        if self.feet is not None:
            out["feet"] = {**fit(self.feet), "c_err_m_s": self.feet_error_m_s,
                           "c_err_fit_m_s": self.feet.c_err_m_s}  # fmt: skip
        platform = self.platform_problem
        bias = None if self.platform is None else self.platform.to_dict()
        err = self.platform_error_m_s
        out["sensors"] = {
            **fit(self.sensors),
            "c_err_m_s": err if math.isfinite(err) else None,
            "c_err_fit_m_s": self.sensors.c_err_m_s,
            "fs_hz": self.motion.fs_hz,
            "reliable": platform is None,
            "problem": platform,
            "bias": bias,
        }
        if self.curvature is not None:
            out["curvature_bias"] = self.curvature.to_dict()
        return out

    @property
    def platform_problem(self) -> str | None:
        """Why the platform-frame (six-sensor) velocity is not a phase velocity, or None: the
        fit's own problem, or the LVL's rocking modes in or near the band
        (:attr:`seislvl.rotation.PlatformBias.problem`)."""
        if self.sensors.problem is not None:
            return self.sensors.problem
        return None if self.platform is None else self.platform.problem

    @property
    def platform_error_m_s(self) -> float:
        """The platform-frame velocity's error bar [m/s]: the fit's, and the predicted bias
        (:attr:`seislvl.rotation.PlatformBias.bias`) times the velocity, in quadrature
        (infinite where the bias is undefined: a rocking mode in the band)."""
        if self.platform is None:
            return self.sensors.c_err_m_s
        if not math.isfinite(self.platform.bias):
            return math.inf
        return math.hypot(self.sensors.c_err_m_s, self.platform.bias * self.sensors.c_m_s)

    @property
    def feet_error_m_s(self) -> float:
        """The feet's velocity's error bar [m/s]: the fit's and the wavefront-curvature
        bias (:attr:`curvature`) times the velocity, in quadrature."""
        if self.feet is None:
            return math.nan
        bias = 0.0 if self.curvature is None else self.curvature.feet
        return math.hypot(self.feet.c_err_m_s, bias * self.feet.c_m_s)

    @property
    def ground_error_m_s(self) -> float:
        """The ground-frame velocity's error bar [m/s]: the fit's and the curvature bias of
        the rigid plane under the feet (:attr:`curvature`) times the velocity, in
        quadrature."""
        bias = 0.0 if self.curvature is None else self.curvature.plane
        return math.hypot(self.ground.c_err_m_s, bias * self.ground.c_m_s)

    def _bias_text(self, which: str) -> str:
        if self.curvature is None:
            return ""
        b = getattr(self.curvature, which)
        return f" (the error bar includes the wavefront-curvature bias, {100 * b:+.1f} %)"

    @property
    def ground_problem(self) -> str | None:
        """Why the ground-frame velocity is not a phase velocity, or None: the fit's own
        problem, or bins of the band that the LVL-response removal left out (their
        condition number was above the limit)."""
        if self.ground.problem is not None:
            return self.ground.problem
        lo, hi = self.band_hz
        gap = self.ground_motion.excluded_hz
        gap = gap[(gap >= lo) & (gap <= hi)]
        if gap.size:
            return (
                f"{gap.size} bins of the band ({gap.min():.2f}-{gap.max():.2f} Hz) were left out "
                "of the LVL-response removal (ill-conditioned)"
            )
        return None

    def format_text(self) -> str:
        """The velocity along each path, then the ground-frame inversion in one line."""
        lo, hi = self.band_hz
        feet = ""
        if self.feet is not None:
            f = self.feet
            value = f"{f.c_m_s:.1f} +- {self.feet_error_m_s:.2g} m/s{self._bias_text('feet')}"
            if not f.reliable:
                value += f" (not a phase velocity: {f.problem})"
            feet = f"from the feet {value}, "
        source = (
            ""
            if self.source_azimuth_deg is None
            else f", source azimuth {self.source_azimuth_deg:g} deg"
        )
        s, g = self.sensors, self.ground
        problem = self.ground_problem
        ground_text = (
            f"{g.c_m_s:.1f} +- {self.ground_error_m_s:.2g} m/s"
            + (self._bias_text("plane"))
            + ("" if problem is None else f" (not a phase velocity: {problem})")
        )
        platform = self.platform_problem
        err = self.platform_error_m_s
        platform_text = f"{s.c_m_s:.1f} +- {err:.2g} m/s" + (
            "" if platform is None else f" (not a phase velocity: {platform})"
        )
        return (
            f"band {lo:g}-{hi:g} Hz: phase velocity in the ground frame (six sensors at "
            f"{self.motion.fs_hz:g} sps{source}, the LVL response removed) {ground_text}; "
            f"{feet}on the platform (LVL response not removed) {platform_text}\n"
            f"{self.ground_motion.format_text()}"
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """Fig. 23 (lower) for the feet's fit, or the six sensors' fit without feet
        (:meth:`seislvl.rotation.phase_velocity.PhaseVelocityFit.plot`); returns the Plot."""
        return (self.feet if self.feet is not None else self.sensors).plot(ax=ax)


def transverse_axis_from_azimuth(source_azimuth_deg: float) -> NDArray[np.float64]:
    """Unit transverse axis ``z x p`` [LVL frame] for a source at ``source_azimuth_deg``
    from +X (anticlockwise), ``p`` pointing from the source towards the LVL centre.

    Raises
    ------
    ConfigError
        For an angle that is not finite.
    """
    if not math.isfinite(source_azimuth_deg):
        raise ConfigError("source_azimuth_deg", source_azimuth_deg, "a finite angle [deg]")
    a = math.radians(source_azimuth_deg)
    return np.array([math.sin(a), -math.cos(a), 0.0])


def phase_velocities_from_hp3(
    config: LVLConfig,
    record: HP3Record,
    *,
    layout: SensorLayout | None = None,
    band_hz: tuple[float, float] = PHASE_BAND_HZ,
    geometric_correction: bool = True,
) -> PhaseVelocities:
    """Eq. 20 from the feet, from the modelled six sensors and in the ground frame, for
    ground motion at the three feet (an HP3 record).

    Parameters
    ----------
    config
        The LVL the sensors sit on, and whose response is removed for the ground frame.
    record
        Ground motion at the feet (:func:`seislvl.rotation.hp3.hp3_wavefield`).
    layout
        The six sensors (default layout if None).
    band_hz
        Band-pass of the fits [Hz].
    geometric_correction
        Correct the feet's vertical motion for the 1/sqrt(r) spreading (Eq. 21).

    Raises
    ------
    ConfigError
        For a band outside the records' (0, Nyquist) or without energy.
    """
    band = (float(band_hz[0]), float(band_hz[1]))
    nyquist = min(record.fs_hz, 100.0) / 2  # the six sensors are read at 100 sps
    if not MIN_INVERSION_FREQ_HZ <= band[0] < band[1] < nyquist:
        raise ConfigError(
            "band_hz", band, f"{MIN_INVERSION_FREQ_HZ:g} <= low < high < {nyquist:g} Hz (the "
            "six-sensor inversion's lower limit; the six sensors at 100 sps)",
        )  # fmt: skip
    feet = rotation_from_feet(record, geometric_correction=geometric_correction)
    fit_feet = fit_phase_velocity(
        feet.transverse_rate, feet.vertical_acceleration, record.fs_hz, band_hz=band
    )
    motion = lvl_motion_from_sensors(config, record, layout=layout)
    axis = transverse_axis(record)
    fit_sensors = fit_phase_velocity(
        axis @ motion.rotation_rate, motion.acceleration[2], motion.fs_hz, band_hz=band
    )
    ground = ground_motion_from_platform(
        config, motion.acceleration, motion.rotation_rate, motion.fs_hz, feet_xy=record.feet_xy
    )
    fit_ground = fit_phase_velocity(
        axis @ ground.rotation_rate, ground.acceleration[2], ground.fs_hz, band_hz=band
    )
    curvature = curvature_bias(
        record.feet_xy, record.source_xy, band, fit_feet.c_m_s,
        geometric_correction=geometric_correction,
    ) if math.isfinite(fit_feet.c_m_s) and fit_feet.c_m_s > 0 else None  # fmt: skip
    return PhaseVelocities(
        band, fit_sensors, fit_ground, motion, ground, fit_feet,
        platform=platform_bias(config, band), curvature=curvature,
    )  # fmt: skip


def phase_velocities_from_six_channels(
    config: LVLConfig,
    stream: Any,
    *,
    layout: SensorLayout,
    band_hz: tuple[float, float] = PHASE_BAND_HZ,
    source_azimuth_deg: float = 180.0,
) -> PhaseVelocities:
    """Eq. 20 from six recorded SEIS channels (Eq. 22 inverted) and in the ground frame.

    Parameters
    ----------
    config
        The LVL configuration whose response is removed for the ground frame.
    stream
        ObsPy Stream with the six channels (VBB U/V/W at location 0x, SP1-SP3 as
        ?HU/?HV/?HW at 6x, in m/s^2; :func:`seislvl.rotation.six_sensors.outputs_from_stream`).
    layout
        The six sensors, matching the channels.
    band_hz
        Band-pass of the fits [Hz].
    source_azimuth_deg
        Azimuth of the source from +X [deg], for the transverse axis (180: HP3 in the Fig. 24
        geometry).

    Raises
    ------
    DataError
        For missing, duplicated or misaligned channels.
    ConfigError
        For a band outside (0, Nyquist) or without energy, or an angle that is not finite.
    """
    band = (float(band_hz[0]), float(band_hz[1]))
    if not band[0] >= MIN_INVERSION_FREQ_HZ:  # below it the inversion leaves the bins out
        raise ConfigError(
            "band_hz", band, f"low >= {MIN_INVERSION_FREQ_HZ:g} Hz (the six-sensor inversion's "
            "lower limit: the VBB gravity term makes T singular below it)",
        )  # fmt: skip
    axis = transverse_axis_from_azimuth(source_azimuth_deg)
    y, fs = outputs_from_stream(stream, layout)
    motion = lvl_motion_from_outputs(y, fs, layout=layout)
    fit_sensors = fit_phase_velocity(
        axis @ motion.rotation_rate, motion.acceleration[2], fs, band_hz=band
    )
    ground = ground_motion_from_platform(
        config, motion.acceleration, motion.rotation_rate, fs, min_freq_hz=MIN_INVERSION_FREQ_HZ
    )
    fit_ground = fit_phase_velocity(
        axis @ ground.rotation_rate, ground.acceleration[2], fs, band_hz=band
    )
    return PhaseVelocities(
        band, fit_sensors, fit_ground, motion, ground,
        source_azimuth_deg=float(source_azimuth_deg), platform=platform_bias(config, band),
    )  # fmt: skip
