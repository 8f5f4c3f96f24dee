"""Elastic ground under a foot: Poulos & Davis (1974) rigid circular plate (Eq. 17).

For a rigid circular plate of radius ``a`` on an elastic half-space (Young's modulus ``E``,
Poisson ratio ``nu``):

    k_h = 16 (1 - nu) E a / ((7 - 8 nu)(1 + nu))      horizontal
    C   = 4 E a^3 / (3 (1 - nu^2))                    rocking (the ground torque C_g)
    k_v = 2 E a / (1 - nu^2)                          vertical
    k_h / C = 12 (1 - nu)^2 / ((7 - 8 nu) a^2)        (1548 rad/m^2 for a = 3 cm, nu = 0.22)

Moduli from a density and a wave speed, each relation named for what it is:

* :func:`youngs_modulus_from_vs`: ``E = 2 rho Vs^2 (1 + nu)`` (shear-wave speed);
* :func:`youngs_modulus_from_p_modulus_relation`:
  ``E = rho V^2 (1 + nu)(1 - 2 nu)/(1 - nu)``, i.e. ``rho V^2`` taken as the P-wave modulus.

Sect. 5.1.1 quotes E = 13.8-35.3 MPa for rho = 1300-1500 kg/m^3 and a "shear wave velocity"
of 110-164 m/s: those numbers come out of the second relation (with nu = 0.22), not of the
shear-wave one, which gives 38-98 MPa.  The paper's kh_g (8e5-2e6 N/m) and C_g
(5e2-1.4e3 N m/rad) ranges follow from its E range with a = 3 cm, nu = 0.22.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.defaults import FOOT_DISK_RADIUS_M
from seislvl.errors import ConfigError

__all__ = [
    "FOOT_DISK_RADIUS_M",
    "GroundModuli",
    "PlateStiffness",
    "moduli_from_plate",
    "plate_stiffness",
    "stiffness_ratio",
    "youngs_modulus_from_p_modulus_relation",
    "youngs_modulus_from_vs",
]


def _check(
    name: str,
    value: ArrayLike,
    lo: float,
    hi: float,
    *,
    lo_open: bool = True,
    hi_open: bool = False,
) -> NDArray[np.float64]:
    arr = np.asarray(value, dtype=float)
    ok = np.isfinite(arr) & ((arr > lo) if lo_open else (arr >= lo))
    ok &= (arr < hi) if hi_open else (arr <= hi)
    if not np.all(ok):
        bad = arr[~ok].ravel()[0] if arr.ndim else float(arr)
        lb = "(" if lo_open else "["
        ub = ")" if hi_open else "]"
        raise ConfigError(name, float(bad), f"{lb}{lo}, {hi}{ub}")
    return arr


def _nu(nu: ArrayLike) -> NDArray[np.float64]:
    return _check("nu", nu, -1.0, 0.5, hi_open=True)


@dataclass(frozen=True)
class PlateStiffness:
    """Stiffnesses of a rigid circular plate on an elastic half-space (Eq. 17).

    Attributes
    ----------
    kh_n_m, c_n_m_rad, kv_n_m
        Horizontal stiffness [N/m], rocking stiffness (the ground torque C_g) [N m/rad],
        vertical stiffness [N/m]; arrays if the inputs were.
    """

    kh_n_m: NDArray[np.float64] | float
    c_n_m_rad: NDArray[np.float64] | float
    kv_n_m: NDArray[np.float64] | float


def plate_stiffness(
    youngs_modulus_pa: ArrayLike, nu: ArrayLike, *, radius_m: float = FOOT_DISK_RADIUS_M
) -> PlateStiffness:
    """``k_h``, ``C`` and ``k_v`` of Eq. 17 from E and nu.

    Raises
    ------
    ConfigError
        For E <= 0, nu outside (-1, 0.5) or radius <= 0.
    """
    e = _check("youngs_modulus_pa", youngs_modulus_pa, 0.0, math.inf, hi_open=True)
    v = _nu(nu)
    a = float(_check("radius_m", radius_m, 0.0, math.inf, hi_open=True))
    kh = 16 * (1 - v) * e * a / ((7 - 8 * v) * (1 + v))
    c = 4 * e * a**3 / (3 * (1 - v**2))
    kv = 2 * e * a / (1 - v**2)
    if kh.ndim == 0:
        return PlateStiffness(float(kh), float(c), float(kv))
    return PlateStiffness(kh, c, kv)


def stiffness_ratio(nu: ArrayLike, *, radius_m: float = FOOT_DISK_RADIUS_M) -> NDArray | float:
    """``k_h / C = 12 (1 - nu)^2 / ((7 - 8 nu) a^2)`` [rad/m^2] (Eq. 17)."""
    v = _nu(nu)
    a = float(_check("radius_m", radius_m, 0.0, math.inf, hi_open=True))
    r = 12 * (1 - v) ** 2 / ((7 - 8 * v) * a**2)
    return float(r) if r.ndim == 0 else r


@dataclass(frozen=True)
class GroundModuli:
    """Young's modulus [Pa] and Poisson ratio recovered from a plate's k_h and C."""

    youngs_modulus_pa: float
    nu: float


def moduli_from_plate(
    kh_n_m: float, c_n_m_rad: float, *, radius_m: float = FOOT_DISK_RADIUS_M
) -> GroundModuli:
    """Invert Eq. 17: E and nu from the horizontal and rocking stiffness of one foot.

    ``k_h a^2 / C = 12 (1 - nu)^2 / (7 - 8 nu)`` fixes nu; it runs from 12/7 (nu = 0) down
    to 1 (nu -> 0.5), so only ``1 < k_h a^2 / C <= 12/7`` has a solution with 0 <= nu < 0.5.

    Raises
    ------
    ConfigError
        If no Poisson ratio in [0, 0.5) matches (the message gives the ratio and the range).
    """
    kh = float(_check("kh_n_m", kh_n_m, 0.0, math.inf, hi_open=True))
    c = float(_check("c_n_m_rad", c_n_m_rad, 0.0, math.inf, hi_open=True))
    a = float(_check("radius_m", radius_m, 0.0, math.inf, hi_open=True))
    r = kh * a * a / c
    if 12.0 / 7.0 < r <= 12.0 / 7.0 * (1 + 1e-12):  # nu = 0 up to round-off
        r = 12.0 / 7.0
    if not (1.0 < r <= 12.0 / 7.0):
        raise ConfigError(
            "kh_g a^2 / C_g",
            r,
            "1 to 12/7 = 1.714 (Eq. 17 with 0 <= nu < 0.5); no elastic half-space matches",
        )
    # 12 nu^2 + (8 r - 24) nu + (12 - 7 r) = 0, smaller root
    b, cc = 8 * r - 24, 12 - 7 * r
    nu = max((-b - math.sqrt(max(b * b - 48 * cc, 0.0))) / 24, 0.0)
    e = 3 * c * (1 - nu**2) / (4 * a**3)
    return GroundModuli(e, nu)


def youngs_modulus_from_vs(density_kg_m3: ArrayLike, vs_m_s: ArrayLike, nu: ArrayLike):
    """``E = 2 rho Vs^2 (1 + nu)`` from the shear-wave speed [Pa]."""
    rho = _check("density_kg_m3", density_kg_m3, 0.0, math.inf, hi_open=True)
    vs = _check("vs_m_s", vs_m_s, 0.0, math.inf, hi_open=True)
    out = 2 * rho * vs**2 * (1 + _nu(nu))
    return float(out) if np.ndim(out) == 0 else out


def youngs_modulus_from_p_modulus_relation(
    density_kg_m3: ArrayLike, speed_m_s: ArrayLike, nu: ArrayLike
):
    """``E = rho V^2 (1 + nu)(1 - 2 nu)/(1 - nu)``: ``rho V^2`` as the P-wave modulus [Pa].

    This is the relation that reproduces the paper's 13.8-35.3 MPa (Sect. 5.1.1).
    """
    rho = _check("density_kg_m3", density_kg_m3, 0.0, math.inf, hi_open=True)
    v = _check("speed_m_s", speed_m_s, 0.0, math.inf, hi_open=True)
    n = _nu(nu)
    out = rho * v**2 * (1 + n) * (1 - 2 * n) / (1 - n)
    return float(out) if np.ndim(out) == 0 else out
