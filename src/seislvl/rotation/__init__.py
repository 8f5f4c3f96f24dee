"""Six-axis rotational seismology (Sect. 5.2): HP3 wavefields, rotation from the feet, the phase
velocity of Eq. 20 (also of a record on disk), the six sensors inverted, the ground frame,
calibration errors (Table 3) and the bootstrap uncertainty of their statistics.
"""

from __future__ import annotations

from seislvl.rotation.beside import RecordGeometry, record_geometry
from seislvl.rotation.bootstrap import BOOTSTRAP_RESAMPLES, bootstrap_error
from seislvl.rotation.calibration import (
    CALIBRATION_ERRORS,
    CalibrationResult,
    calibration_monte_carlo,
    perturb_layout,
)
from seislvl.rotation.feet import (
    FeetRotation,
    rotation_from_feet,
    rotation_from_feet_obspy,
    transverse_axis,
)
from seislvl.rotation.from_records import (
    ROTATION_FRAMES,
    RecordPhaseVelocities,
    phase_velocities_from_records,
)
from seislvl.rotation.ground_frame import MAX_CONDITION, GroundMotion, ground_motion_from_platform
from seislvl.rotation.hp3 import (
    FEET_MATCH_TOL_M,
    FIG24_AZIMUTH_DEG,
    FIG24_FOOT_SPREAD_DEG,
    HP3Record,
    check_feet,
    fig24_distance_m,
    hp3_wavefield,
    plane_love_wave,
    read_hp3,
    write_hp3,
)
from seislvl.rotation.layout_sensitivity import layout_sensitivity
from seislvl.rotation.phase_velocity import PhaseVelocityFit, fit_phase_velocity
from seislvl.rotation.phase_velocity_paths import (
    PhaseVelocities,
    phase_velocities_from_hp3,
    phase_velocities_from_six_channels,
    transverse_axis_from_azimuth,
)
from seislvl.rotation.platform_bias import (
    MAX_PLATFORM_BIAS,
    ROCKING_SHARE_MIN,
    PlatformBias,
    platform_bias,
)
from seislvl.rotation.six_sensors import (
    MIN_INVERSION_FREQ_HZ,
    SP_LOCATIONS,
    VBB_LOCATIONS,
    LVLMotion,
    decimate_records,
    lvl_motion_from_outputs,
    lvl_motion_from_sensors,
    rotation_stream,
    six_sensor_stream,
    through_feet,
)

__all__ = [
    "BOOTSTRAP_RESAMPLES",
    "CALIBRATION_ERRORS",
    "FEET_MATCH_TOL_M",
    "FIG24_AZIMUTH_DEG",
    "FIG24_FOOT_SPREAD_DEG",
    "MAX_CONDITION",
    "MAX_PLATFORM_BIAS",
    "MIN_INVERSION_FREQ_HZ",
    "ROCKING_SHARE_MIN",
    "ROTATION_FRAMES",
    "SP_LOCATIONS",
    "VBB_LOCATIONS",
    "CalibrationResult",
    "FeetRotation",
    "GroundMotion",
    "HP3Record",
    "LVLMotion",
    "PhaseVelocities",
    "PhaseVelocityFit",
    "PlatformBias",
    "RecordGeometry",
    "RecordPhaseVelocities",
    "bootstrap_error",
    "calibration_monte_carlo",
    "check_feet",
    "decimate_records",
    "fig24_distance_m",
    "fit_phase_velocity",
    "ground_motion_from_platform",
    "hp3_wavefield",
    "layout_sensitivity",
    "lvl_motion_from_outputs",
    "lvl_motion_from_sensors",
    "perturb_layout",
    "phase_velocities_from_hp3",
    "phase_velocities_from_records",
    "phase_velocities_from_six_channels",
    "plane_love_wave",
    "platform_bias",
    "read_hp3",
    "record_geometry",
    "rotation_from_feet",
    "rotation_from_feet_obspy",
    "rotation_stream",
    "six_sensor_stream",
    "through_feet",
    "transverse_axis",
    "transverse_axis_from_azimuth",
    "write_hp3",
]
