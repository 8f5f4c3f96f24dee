"""Defaults shared by the library and the command line, each defined once with its source.

Library functions take them as keyword defaults and the command line shows them in its help,
so that a default cannot differ between the two.  This module imports nothing, so that the
command line can read it without loading the numerical packages.
"""

from __future__ import annotations

__all__ = [
    "ACTUATOR_STROKE_M",
    "CALIBRATION_BANDS_HZ",
    "CALIBRATION_DRAWS",
    "DEFAULT_GROUND",
    "FIG24_AZIMUTH_DEG",
    "FIG24_FOOT_SPREAD_DEG",
    "FOOT_DISK_RADIUS_M",
    "GROUND_PRESET_NAMES",
    "INSTRUMENT_DRAWS",
    "INSTRUMENT_GROUND_DRAWS",
    "INSTRUMENT_MCMC_STEPS",
    "LAB_RECORD_BYTES_PER_SAMPLE",
    "LAB_RECORD_MAX_SAMPLES",
    "LEG_LENGTH_MAX_M",
    "LEG_LENGTH_MIN_M",
    "MAX_LAYOUT_CONDITION",
    "MCMC_STEPS",
    "MC_DRAWS",
    "ON_REQUEST_SECTIONS",
    "PHASE_BANDS_HZ",
    "PHASE_BAND_HZ",
    "PICK_BAND_HZ",
    "PICK_INVERSION_DRAWS",
    "POISSON_RATIO",
    "PRIOR_C_G",
    "PRIOR_KH_G",
    "REPORT_SECTIONS",
    "SIGMA_DIRECTION_DEG",
    "SIGMA_FREQ_HZ",
    "SURFACE_WAVE_SPEED_M_S",
    "SWEEP_PARAMETERS",
    "TF_INPUTS",
    "format_band",
]

#: The band in which the two horizontal resonances are picked [Hz]: the 35-50 Hz of the
#: paper's resonances (Sect. 3.3, Fig. 8; Table 1) with room for softer and stiffer ground
#: on either side.  A record sampled too slowly for the band is cut at its Nyquist frequency,
#: and the cut is said (:func:`seislvl.records.check_band`, Sect. 6).
PICK_BAND_HZ: tuple[float, float] = (20.0, 60.0)

#: The two band-passes of the Eq. 20 phase-velocity fits [Hz]: 10-20 Hz and 30-40 Hz, 5th
#: order Butterworth (Sect. 5.2, Figs. 23-26).
PHASE_BANDS_HZ: tuple[tuple[float, float], tuple[float, float]] = ((10.0, 20.0), (30.0, 40.0))

#: The band-pass of a single phase-velocity fit [Hz]: the paper's 30-40 Hz (Fig. 25).
PHASE_BAND_HZ: tuple[float, float] = PHASE_BANDS_HZ[1]

#: The bands of the calibration Monte Carlo (Table 3, Fig. 26): the two of Eq. 20.
CALIBRATION_BANDS_HZ: tuple[tuple[float, float], ...] = PHASE_BANDS_HZ


#: Azimuth of HP3 in the LVL frame (leg 1 on +X): opposite foot 1 (Fig. 24 caption: HP3 at
#: 8 deg, foot 1 at -172 deg) [deg].
FIG24_AZIMUTH_DEG = 180.0

#: Half the angle under which HP3 sees the two feet on its side (Fig. 24: 13.8 - 8 = 8 - 2.2)
#: [deg].
FIG24_FOOT_SPREAD_DEG = 5.8


#: Uncertainty of a measured resonance frequency in Eq. 18 [Hz]: "0.3 Hz as discussed in
#: Sect. 3.4" (Sect. 5.1.2).
SIGMA_FREQ_HZ = 0.3

#: Uncertainty of a measured mode azimuth [deg]: not in the paper, a chosen default; give the
#: measurement's own (``invert mc --sigma-dir``).
SIGMA_DIRECTION_DEG = 5.0

#: Monte Carlo draws of the ground inversion: "one million times" (Sect. 5.1.2, Fig. 21).
MC_DRAWS = 1_000_000

#: Monte Carlo draws of a described instrument's inversion (``invert mc --instrument``): the
#: exact solver per draw, a few milliseconds each, so about ten seconds.
INSTRUMENT_DRAWS = 3000

#: emcee steps per walker of ``invert mcmc`` (a third burn-in), and with ``--instrument``
#: (16 walkers, the exact solver per sample: about half a minute).
MCMC_STEPS = 3000
INSTRUMENT_MCMC_STEPS = 600

#: Draws of a described instrument's ground inversion (``invert ground --instrument``): each
#: solved by the general path, about 10 ms a draw, so about twenty seconds.
INSTRUMENT_GROUND_DRAWS = 2000

#: Monte Carlo draws of the inversion of a record's picks (``resonance --invert``): a fifth
#: of the paper's, to keep a record's analysis short (the tests fit the shared-ground
#: trade-off of Eq. 19 from 2e4 draws).
PICK_INVERSION_DRAWS = 200_000

#: Log-uniform prior of the horizontal ground stiffness kh_g [N/m].  The paper does not give
#: its ranges (Sect. 5.1.2); this one holds the fitted values of Figs. 13-15 and the Poulos &
#: Davis range of Sect. 5.1.1 with at least a factor of 5 to spare on either side.
PRIOR_KH_G: tuple[float, float] = (1e4, 1e7)

#: Log-uniform prior of the ground torque stiffness C_g [N m/rad], chosen as
#: :data:`PRIOR_KH_G` (Figs. 13-15 and Sect. 5.1.1 inside it with a factor of 5 to spare).
PRIOR_C_G: tuple[float, float] = (1e2, 1e6)

#: Radius of the SEIS foot disk (60 mm diameter, Sect. 5.1.1, Fig. 17) [m].
FOOT_DISK_RADIUS_M = 0.03

#: Poisson's ratio of the regolith simulant (Sect. 5.1.1: nu = 0.22 with a = 3 cm).
POISSON_RATIO = 0.22

#: Surface-wave phase velocity of the HP3 wavefield [m/s]: "about 150 m/s for the surface
#: materials" (Sect. 5.2).
SURFACE_WAVE_SPEED_M_S = 150.0

#: Draws of the calibration Monte Carlo: "200 random values of the transfer function"
#: (Fig. 24 caption).
CALIBRATION_DRAWS = 200

#: Most samples per channel of a synthetic lab record (hours x 3600 x fs_hz, ``synth-noise``):
#: 48 h at 200 sps.  It is written hour by hour (memory stays near 0.5 GiB); the bound is the
#: disk.
LAB_RECORD_MAX_SAMPLES = 34_560_000

#: MiniSEED of a synthetic lab record per sample per channel: two files, three channels,
#: 8-byte samples and the record headers [bytes].
LAB_RECORD_BYTES_PER_SAMPLE = 49


#: Fully retracted leg length, foot tip to ring attachment (Table 1, rows 1-2) [m].
LEG_LENGTH_MIN_M = 0.0755
#: Actuator stroke (Sect. 2: "extracted and retracted up to 59 mm") [m].
ACTUATOR_STROKE_M = 0.059
#: Fully extracted leg length: 75.5 mm + 59 mm [m].
LEG_LENGTH_MAX_M = LEG_LENGTH_MIN_M + ACTUATOR_STROKE_M

#: The physical grounds of :mod:`seislvl.ground.ground_presets` (named here so that the
#: command line lists them without importing the ground physics).
GROUND_PRESET_NAMES = ("insight", "insight-prelanding", "mojave", "lunar", "lab-floor")
#: The physical ground used where one is needed and none is named (the InSight site).
DEFAULT_GROUND = "insight"

#: Parameters :func:`seislvl.model.sweep` knows: unit, default range and whether the default
#: grid is logarithmic (the ranges of Figs. 12 and 16, widened to the stiffness decades the
#: ground inversion explores).
SWEEP_PARAMETERS: dict[str, tuple[str, float, float, bool]] = {
    "mass": ("kg", 5.0, 12.0, False),
    "leg-length": ("m", LEG_LENGTH_MIN_M, LEG_LENGTH_MAX_M, False),
    "kh_g": ("N/m", 1e4, 1e8, True),
    "kv_g": ("N/m", 1e4, 1e10, True),
    "c_g": ("N m/rad", 1e2, 1e7, True),
    "cg-height": ("m", -0.02, 0.1, False),
}

#: The ground inputs of ``seislvl tf --input`` (:func:`seislvl.frequency.selected_response`):
#: the same motion under all feet, or under one foot only.
TF_INPUTS = ("rigid", "foot1", "foot2", "foot3")

#: The report's sections in report order (:func:`seislvl.report.section_names`, which is
#: tested to give these), for the command line's help without loading the report.
REPORT_SECTIONS = (
    "table1", "ladder", "fig11", "sweeps", "assumptions", "transfer", "transfer-matrix",
    "decimation", "ground", "inversion", "predicted-q", "insight-forecast", "other-instruments",
    "instrument", "resonance",
    "phase-velocity", "calibration",
    "layout-sensitivity",
)  # fmt: skip

#: Sections built only when asked for (``--section NAME`` or ``--instrument``), not in the
#: default report: "instrument" describes one instrument the user names.
ON_REQUEST_SECTIONS = ("instrument",)


#: Largest condition number of a layout's 6 x 6 matrix (Eq. 22) at 15 Hz that the calibration
#: Monte Carlo runs without ``force`` (the default layout: 673): an error of the outputs is
#: amplified up to that factor in the recovered motion.
MAX_LAYOUT_CONDITION = 1e6


def format_band(band_hz: tuple[float, float]) -> str:
    """``"20 60"``: a band as the command line's ``--band FMIN FMAX`` takes it."""
    return f"{band_hz[0]:g} {band_hz[1]:g}"
