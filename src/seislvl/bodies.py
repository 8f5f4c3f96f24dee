"""Rigid bodies of the model: platform and three legs, about the assembly centre of gravity.

Sect. 4.1 of the paper takes the assembly centre of gravity (CoG) as the origin.  Each leg is
a vertical solid cylinder of length ``L_i`` hanging from its attachment point on the ring;
its CoG is at mid-length.  The platform carries the rest of the mass; its CoG follows from
the assembly CoG being at the origin.

Inertia bookkeeping (Eqs. 11-13): the platform inertia about its own CoG is the total inertia
about the assembly CoG less, for each leg, the leg's own inertia plus its parallel-axis term
``m_i (|r_i|^2 I - r_i r_i^T)``, and less the platform's own parallel-axis term (the platform
CoG is slightly off the origin).  The leg's own inertia is that of a solid cylinder,
``m (3 r^2 + L^2) / 12`` about a horizontal axis through its centre.  The paper prints
Eq. 12 with a factor 4 (consistent with coordinates measured as half-distances) and Eq. 13
with ``2/3 m H^2``, which is neither the centre (``1/12 m L^2``) nor the end (``1/3 m L^2``)
form of a cylinder for ``H`` the full or half length; the standard forms are used here.  The
legs weigh 0.05-0.1 kg against 9 kg, so the choice moves the platform modes by well under
0.1 % (``tests/test_bodies.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from seislvl.config import LVLConfig
from seislvl.errors import ConfigError
from seislvl.geometry import leg_axis_xy

__all__ = ["LVLBodies", "lvl_bodies"]


@dataclass(frozen=True)
class LVLBodies:
    """Masses, centres of gravity, inertias and spring points of the four bodies.

    All positions are relative to the assembly CoG, shape (3,) or (3 legs, 3) [m].

    Attributes
    ----------
    platform_mass_kg
        ``M_p = M_tot - sum(m_i)`` (Table 2 note).
    platform_cg_m
        Platform centre of gravity.
    platform_inertia_kg_m2
        Platform inertia about its own CoG, (3, 3) (Eq. 11).
    leg_masses_kg
        (3,).
    leg_cg_m
        Leg centres of gravity, (3, 3).
    leg_tilt_inertia_kg_m2
        Each leg's inertia about a horizontal axis through its CoG, (3,) (Eq. 13).
    attachment_m
        Platform-leg spring points ``P_i`` (top of each leg), (3, 3).
    foot_m
        Foot-ground spring points ``S_i`` (foot tips), (3, 3).
    """

    platform_mass_kg: float
    platform_cg_m: NDArray[np.float64]
    platform_inertia_kg_m2: NDArray[np.float64]
    leg_masses_kg: NDArray[np.float64]
    leg_cg_m: NDArray[np.float64]
    leg_tilt_inertia_kg_m2: NDArray[np.float64]
    attachment_m: NDArray[np.float64]
    foot_m: NDArray[np.float64]


def _parallel_axis(mass: float, r: NDArray[np.float64]) -> NDArray[np.float64]:
    return mass * (np.dot(r, r) * np.eye(3) - np.outer(r, r))


def lvl_bodies(config: LVLConfig) -> LVLBodies:
    """Lay out the platform and legs of ``config`` (cached on the configuration).

    Parameters
    ----------
    config
        The LVL configuration.

    Returns
    -------
    LVLBodies

    Raises
    ------
    ConfigError
        If the platform inertia left after removing the legs (Eq. 11) is not positive definite.
    """
    cached = config._cache.get("bodies")
    if cached is not None:
        return cached
    lengths = np.array(config.leg_lengths_m)
    masses = np.array(config.effective_leg_masses_kg)
    xy = leg_axis_xy(config.leg_circle_radius_m)
    z_top = -config.cg_height_m
    attachment = np.column_stack([xy, np.full(3, z_top)])
    foot = np.column_stack([xy, z_top - lengths])
    leg_cg = np.column_stack([xy, z_top - lengths / 2])
    r_tube = config.leg_tube_radius_m
    leg_tilt_j = masses * (3 * r_tube**2 + lengths**2) / 12.0

    platform_mass = config.total_mass_kg - masses.sum()
    platform_cg = -(masses[:, None] * leg_cg).sum(axis=0) / platform_mass
    j_p = config.inertia_matrix.copy()
    for i in range(3):
        j_leg = np.diag([leg_tilt_j[i], leg_tilt_j[i], masses[i] * r_tube**2 / 2])
        j_p -= j_leg + _parallel_axis(masses[i], leg_cg[i])
    j_p -= _parallel_axis(platform_mass, platform_cg)
    j_p = 0.5 * (j_p + j_p.T)
    if np.min(np.linalg.eigvalsh(j_p)) <= 0:
        raise ConfigError(
            "total_inertia_kg_m2",
            config.total_inertia_kg_m2,
            "large enough that the platform inertia left after removing the legs (Eq. 11) "
            "is positive definite",
        )
    bodies = LVLBodies(
        platform_mass_kg=float(platform_mass),
        platform_cg_m=platform_cg,
        platform_inertia_kg_m2=j_p,
        leg_masses_kg=masses,
        leg_cg_m=leg_cg,
        leg_tilt_inertia_kg_m2=leg_tilt_j,
        attachment_m=attachment,
        foot_m=foot,
    )
    for arr in (platform_cg, j_p, masses, leg_cg, leg_tilt_j, attachment, foot):
        arr.flags.writeable = False
    config._cache["bodies"] = bodies
    return bodies
