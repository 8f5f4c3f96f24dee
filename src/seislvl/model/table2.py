"""Numbers of Table 2 and the leg-length laws between its ends (Sects. 2 and 4.1).

* Table 2: total mass 9.082 kg, total inertia matrix about the assembly centre of gravity,
  leg masses 0.052-0.098 kg, ``kv_p`` = 3.3e6 N/m, ``kh_p`` = 4-12.5e5 N/m.
* Sect. 2: three linear-actuator legs with a stroke of 59 mm; Table 1 gives leg lengths
  (foot tip to the attachment point on the ring) from 75.5 mm (fully retracted) so the
  longest leg is 75.5 + 59 = 134.5 mm.

Leg mass and platform-leg horizontal stiffness versus extraction
----------------------------------------------------------------
The paper says the extracted length sets each leg's mass and ``kh_p`` (Sect. 4.1) and gives
the ranges of Table 2, but not the law.  :func:`leg_mass_from_length` and
:func:`kh_p_from_length` interpolate linearly in the extraction ``e = L - 75.5 mm`` between the
fully retracted (0.052 kg, 12.5e5 N/m) and fully extracted (0.098 kg, 4e5 N/m) ends: the
simplest law that honours both published ends.  Check against Sect. 4.2, which quotes
``kh_p`` = 7.9e5 N/m for "a mean extraction": the linear law gives 7.9e5 N/m at an extraction
of 31.9 mm (L = 107.4 mm, 54 % of the stroke); at exactly half the stroke (29.5 mm) it gives
8.25e5 N/m, 4.4 % above the quoted value.  A law linear in compliance (1/k) would give
6.06e5 N/m at half stroke, much further off, so the linear-stiffness law is the one kept.
"""

from __future__ import annotations

import math

from seislvl.defaults import ACTUATOR_STROKE_M, LEG_LENGTH_MAX_M, LEG_LENGTH_MIN_M
from seislvl.errors import ConfigError

__all__ = [
    "ACTUATOR_STROKE_M",
    "KH_P_EXTRACTED_N_M",
    "KH_P_RETRACTED_N_M",
    "LEG_LENGTH_MAX_M",
    "LEG_LENGTH_MIN_M",
    "LEG_MASS_EXTRACTED_KG",
    "LEG_MASS_RETRACTED_KG",
    "TABLE2_INERTIA_KG_M2",
    "TABLE2_KV_P_N_M",
    "TABLE2_TOTAL_MASS_KG",
    "check_leg_length",
    "kh_p_from_length",
    "leg_mass_from_length",
]

# The leg-length range (Table 1, Sect. 2) is defined in seislvl.defaults, which the command
# line reads without loading the model.
#: Leg mass, fully retracted and fully extracted (Table 2 range) [kg].
LEG_MASS_RETRACTED_KG = 0.052
LEG_MASS_EXTRACTED_KG = 0.098
#: Platform-leg horizontal stiffness, retracted and extracted (Table 2 range) [N/m].
KH_P_RETRACTED_N_M = 12.5e5
KH_P_EXTRACTED_N_M = 4.0e5
#: Platform-leg vertical stiffness (Table 2; "provided by the engineering team", Sect. 5.1) [N/m].
TABLE2_KV_P_N_M = 3.3e6
#: Total mass (Table 2) [kg].
TABLE2_TOTAL_MASS_KG = 9.082
#: Total inertia matrix about the assembly centre of gravity (Table 2) [kg m^2].
TABLE2_INERTIA_KG_M2 = (
    (0.237, -0.012, -0.002),
    (-0.012, 0.244, -0.001),
    (-0.002, -0.001, 0.108),
)

_LENGTH_TOL_M = 1e-12


def check_leg_length(length_m: float, name: str) -> float:
    """``length_m`` as a float if it lies within the actuator's stroke (Sect. 2).

    Parameters
    ----------
    length_m
        Leg length from foot tip to ring attachment [m].
    name
        Field named in the error.

    Raises
    ------
    ConfigError
        If the length is not finite or outside 0.0755-0.1345 m (1e-12 m of slack).
    """
    value = float(length_m)
    if not (
        math.isfinite(value)
        and LEG_LENGTH_MIN_M - _LENGTH_TOL_M <= value <= LEG_LENGTH_MAX_M + _LENGTH_TOL_M
    ):
        raise ConfigError(
            name,
            length_m,
            f"{LEG_LENGTH_MIN_M} to {LEG_LENGTH_MAX_M} m (the actuator's 59 mm stroke)",
        )
    return value


def _extraction_fraction(length_m: float, name: str) -> float:
    value = check_leg_length(length_m, name)
    return min(max((value - LEG_LENGTH_MIN_M) / ACTUATOR_STROKE_M, 0.0), 1.0)


def leg_mass_from_length(length_m: float) -> float:
    """Mass of one leg [kg] for a leg length [m], linear in the extraction.

    Parameters
    ----------
    length_m
        Leg length from foot tip to ring attachment, 0.0755-0.1345 m.

    Returns
    -------
    float
        0.052 kg fully retracted to 0.098 kg fully extracted (Table 2).

    Raises
    ------
    ConfigError
        If the length is outside the actuator's range.
    """
    x = _extraction_fraction(length_m, "leg_length_m")
    return LEG_MASS_RETRACTED_KG + x * (LEG_MASS_EXTRACTED_KG - LEG_MASS_RETRACTED_KG)


def kh_p_from_length(length_m: float) -> float:
    """Platform-leg horizontal stiffness [N/m] for a leg length [m], linear in the extraction.

    Parameters
    ----------
    length_m
        Leg length from foot tip to ring attachment, 0.0755-0.1345 m.

    Returns
    -------
    float
        12.5e5 N/m fully retracted to 4e5 N/m fully extracted (Table 2).

    Raises
    ------
    ConfigError
        If the length is outside the actuator's range.

    Notes
    -----
    Sect. 4.2 quotes 7.9e5 N/m for "a mean extraction"; this law reaches it at L = 107.4 mm
    and gives 8.25e5 N/m at half stroke (see the module docstring).
    """
    x = _extraction_fraction(length_m, "leg_length_m")
    return KH_P_RETRACTED_N_M + x * (KH_P_EXTRACTED_N_M - KH_P_RETRACTED_N_M)
