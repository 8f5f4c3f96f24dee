"""The physical constants of the SEIS sensors and their axes from SEED orientations
(Appendix, Eq. 31; SEED azimuth and dip)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from seislvl.frames import rotation_about_vertical

__all__ = [
    "MARS_GRAVITY_M_S2",
    "VBB_ARM_M",
    "VBB_INERTIA_KG_M2",
    "VBB_MASS_KG",
    "axis_from_azimuth_dip",
    "vbb_inertia_ratio",
]

#: Mars surface gravity [m/s^2].
MARS_GRAVITY_M_S2 = 3.721
#: VBB pendulum inertia about the pivot, arm and mobile mass (Appendix) [kg m^2, m, kg].
VBB_INERTIA_KG_M2 = 2.56e-4
VBB_ARM_M = 0.0256
VBB_MASS_KG = 0.19


def vbb_inertia_ratio(
    inertia_kg_m2: float = VBB_INERTIA_KG_M2, arm_m: float = VBB_ARM_M, mass_kg: float = VBB_MASS_KG
) -> float:
    """``(J - m D^2) / (m D^2)`` of Eq. 31 (about 1.06 for the VBBs).

    Parameters
    ----------
    inertia_kg_m2 : float, default 2.56e-4
        Pendulum inertia ``J`` about the pivot [kg m^2].
    arm_m : float, default 0.0256
        Distance ``D`` from the pivot to the centre of gravity [m].
    mass_kg : float, default 0.19
        Mobile mass ``m`` [kg].

    Returns
    -------
    float
        The ratio (dimensionless).
    """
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
    d = math.radians(dip_deg)
    # the axis at azimuth +X with the dip, turned anticlockwise by x_azimuth - azimuth
    return rotation_about_vertical(x_azimuth_deg - azimuth_deg) @ np.array(
        [math.cos(d), 0.0, -math.sin(d)]
    )
