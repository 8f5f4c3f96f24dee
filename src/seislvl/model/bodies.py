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

import functools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import ConfigError
from seislvl.model.geometry import leg_axis_xy

__all__ = ["LVLBodies", "bodies_from_key"]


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


_EYE3 = np.eye(3)


def _parallel_axis(mass: float, r: NDArray[np.float64]) -> NDArray[np.float64]:
    return mass * (np.dot(r, r) * _EYE3 - np.outer(r, r))


def _positive_definite(a: NDArray[np.float64]) -> bool:
    try:
        np.linalg.cholesky(a)
    except np.linalg.LinAlgError:
        return False
    return True


@functools.lru_cache(maxsize=1024)
def bodies_from_key(key: tuple) -> LVLBodies:
    """Lay out the platform and legs of a geometry (cached).

    :func:`seislvl.model.config.lvl_bodies` calls it with a configuration's
    :attr:`~seislvl.model.config.LVLConfig.geometry_key`.

    Parameters
    ----------
    key
        ``(total_mass_kg, total_inertia_kg_m2, leg_lengths_m, leg_circle_radius_m,
        cg_height_m, leg_tube_radius_m, leg_masses_kg)`` as the configuration holds them.

    Returns
    -------
    LVLBodies
        Read-only arrays.

    Raises
    ------
    ConfigError
        If the platform inertia left after removing the legs (Eq. 11) is not positive definite.
    """
    total_mass, total_inertia, leg_lengths, radius, cg_height, r_tube, leg_masses = key
    lengths = np.array(leg_lengths)
    masses = np.array(leg_masses)
    xy = leg_axis_xy(radius)
    z_top = -cg_height
    attachment = np.column_stack([xy, np.full(3, z_top)])
    foot = np.column_stack([xy, z_top - lengths])
    leg_cg = np.column_stack([xy, z_top - lengths / 2])
    leg_tilt_j = masses * (3 * r_tube**2 + lengths**2) / 12.0

    platform_mass = total_mass - masses.sum()
    platform_cg = -(masses @ leg_cg) / platform_mass
    # Eq. 11: total inertia less each leg's own inertia and parallel-axis term, less the
    # platform's own parallel-axis term.
    own = np.diag([leg_tilt_j.sum(), leg_tilt_j.sum(), (masses * r_tube**2 / 2).sum()])
    legs = (masses @ np.einsum("ij,ij->i", leg_cg, leg_cg)) * _EYE3 - (leg_cg.T * masses) @ leg_cg
    j_p = np.array(total_inertia, dtype=float) - own - legs
    j_p -= _parallel_axis(platform_mass, platform_cg)
    j_p = 0.5 * (j_p + j_p.T)
    if not _positive_definite(j_p):
        raise ConfigError(
            "total_inertia_kg_m2/leg_masses_kg",
            total_inertia,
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
    return bodies
