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

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.defaults import FOOT_DISK_RADIUS_M, POISSON_RATIO
from seislvl.errors import ConfigError

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "FOOT_DISK_RADIUS_M",
    "GroundModuli",
    "PlateStiffness",
    "foot_stiffness",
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


#: What each number of :meth:`PlateStiffness.to_dict` is, with its unit (the text output).
_LABELS = {
    "E_from_vs_pa": "Young's modulus from 2 rho Vs^2 (1 + nu) [Pa]",
    "E_from_p_modulus_relation_pa": "Young's modulus from rho V^2 as the P-wave modulus [Pa]",
    "E_pa": "Young's modulus used [Pa]",
    "nu": "Poisson's ratio",
    "radius_m": "foot (disk) radius [m]",
    "kh_g_n_m": "horizontal stiffness of one foot kh_g (Eq. 17) [N/m]",
    "c_g_n_m_rad": "torque stiffness of one foot C_g (Eq. 17) [N m/rad]",
    "kv_g_n_m": "vertical stiffness of one foot kv_g [N/m]",
    "kh_over_c_rad_m2": "kh_g / C_g [rad/m^2]",
}


def _plain(x: NDArray[np.float64] | float) -> float | list[float]:
    return float(x) if np.ndim(x) == 0 else np.asarray(x, dtype=float).tolist()


@dataclass(frozen=True)
class PlateStiffness:
    """Stiffnesses of a rigid circular plate on an elastic half-space (Eq. 17), with the
    ground and the plate they were computed for.

    Attributes
    ----------
    kh_n_m, c_n_m_rad, kv_n_m
        Horizontal stiffness [N/m], rocking stiffness (the ground torque C_g) [N m/rad],
        vertical stiffness [N/m]; arrays if the inputs were.
    youngs_modulus_pa, nu, radius_m
        Young's modulus [Pa], Poisson's ratio and the plate radius [m] that made them.
    modulus_from
        How Young's modulus was obtained: ``"given"``, ``"vs"``
        (:func:`youngs_modulus_from_vs`) or ``"p_modulus_relation"``
        (:func:`youngs_modulus_from_p_modulus_relation`).
    """

    kh_n_m: NDArray[np.float64] | float
    c_n_m_rad: NDArray[np.float64] | float
    kv_n_m: NDArray[np.float64] | float
    youngs_modulus_pa: NDArray[np.float64] | float = math.nan
    nu: NDArray[np.float64] | float = math.nan
    radius_m: float = math.nan
    modulus_from: str = "given"

    def to_dict(self) -> dict[str, float | list[float]]:
        """JSON-ready view (``seislvl ground --json``): the inputs and the stiffnesses."""
        out: dict[str, float | list[float]] = {}
        if self.modulus_from != "given":
            out[f"E_from_{self.modulus_from}_pa"] = _plain(self.youngs_modulus_pa)
        out.update(
            {
                "E_pa": _plain(self.youngs_modulus_pa),
                "nu": _plain(self.nu),
                "radius_m": float(self.radius_m),
                "kh_g_n_m": _plain(self.kh_n_m),
                "c_g_n_m_rad": _plain(self.c_n_m_rad),
                "kv_g_n_m": _plain(self.kv_n_m),
                "kh_over_c_rad_m2": _plain(np.asarray(self.kh_n_m) / np.asarray(self.c_n_m_rad)),
            }
        )
        return out

    def format_text(self) -> str:
        """One labelled line per number, with its unit."""
        return "\n".join(
            f"{_LABELS[k]:58s} " + (f"{v:.5g}" if isinstance(v, float) else
                                   ", ".join(f"{x:.5g}" for x in v))
            for k, v in self.to_dict().items()
        )  # fmt: skip

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """kh_g, kv_g [N/m] and C_g [N m/rad] against Young's modulus, log-log (one point
        each for a single modulus); returns the Plot."""
        ax = new_figure((5.0, 3.5)).subplots() if ax is None else ax
        e = np.atleast_1d(np.asarray(self.youngs_modulus_pa, dtype=float))
        for value, label in (
            (self.kh_n_m, "kh_g [N/m]"),
            (self.kv_n_m, "kv_g [N/m]"),
            (self.c_n_m_rad, "C_g [N m/rad]"),
        ):
            ax.loglog(e, np.broadcast_to(np.atleast_1d(value), e.shape), "o-", label=label)
        ax.set_xlabel("Young's modulus E [Pa]")
        ax.set_ylabel("stiffness of one foot")
        ax.set_title(f"Eq. 17, a = {self.radius_m * 1e3:g} mm", fontsize="small")
        ax.legend(fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
        return ax


def plate_stiffness(
    youngs_modulus_pa: ArrayLike, nu: ArrayLike, *, radius_m: float = FOOT_DISK_RADIUS_M
) -> PlateStiffness:
    """Compute the stiffnesses of a rigid circular foot on an elastic half-space (Eq. 17).

    Parameters
    ----------
    youngs_modulus_pa : float or array_like of float
        Young's modulus E of the ground [Pa], > 0.
    nu : float or array_like of float
        Poisson's ratio, in (-1, 0.5); broadcast against ``youngs_modulus_pa``.
    radius_m : float, default 0.03
        Radius ``a`` of the foot disk [m] (:data:`FOOT_DISK_RADIUS_M`, the 3 cm of Sect. 5.1.1).

    Returns
    -------
    PlateStiffness
        ``kh_n_m`` [N/m], ``c_n_m_rad`` (the ground torque ``C_g``) [N m/rad] and ``kv_n_m``
        [N/m], floats for scalar inputs, arrays otherwise, with the inputs that made them.

    Raises
    ------
    ConfigError
        For E <= 0, nu outside (-1, 0.5) or radius <= 0.

    See Also
    --------
    foot_stiffness : The same from a density and a wave speed.
    moduli_from_plate : The inverse, E and nu from ``k_h`` and ``C``.

    Notes
    -----
    Eq. 17 (Sect. 5.1.1), after Poulos & Davis [2]_:

    ``k_h = 16 (1 - nu) E a / ((7 - 8 nu)(1 + nu))`` and ``C = 4 E a^3 / (3 (1 - nu^2))``;
    the vertical ``k_v = 2 E a / (1 - nu^2)`` of the same plate is not in Eq. 17.  With
    a = 3 cm and nu = 0.22 the paper's E of 13.8-35.3 MPa gives its ``kh_g`` of 8e5-2e6 N/m
    and ``C_g`` of 5e2-1.4e3 N m/rad, and ``k_h / C`` = 1548 rad/m^2.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.
    .. [2] Poulos, H. G. & Davis, E. H. (1974). Elastic Solutions for Soil and Rock
       Mechanics. Wiley, New York.

    Examples
    --------
    The lower end of the range of Sect. 5.1.1:

    >>> from seislvl.ground import plate_stiffness
    >>> p = plate_stiffness(13.8e6, 0.22, radius_m=0.03)
    >>> round(p.kh_n_m, -3), round(p.c_n_m_rad), round(p.kh_n_m / p.c_n_m_rad)
    (808000.0, 522, 1548)
    """
    e = _check("youngs_modulus_pa", youngs_modulus_pa, 0.0, math.inf, hi_open=True)
    v = _nu(nu)
    a = float(_check("radius_m", radius_m, 0.0, math.inf, hi_open=True))
    kh = 16 * (1 - v) * e * a / ((7 - 8 * v) * (1 + v))
    c = 4 * e * a**3 / (3 * (1 - v**2))
    kv = 2 * e * a / (1 - v**2)
    if kh.ndim == 0:
        return PlateStiffness(float(kh), float(c), float(kv), float(e), float(v), a)
    return PlateStiffness(kh, c, kv, e, v, a)


def foot_stiffness(
    *,
    nu: float = POISSON_RATIO,
    youngs_modulus_pa: float | None = None,
    density_kg_m3: float | None = None,
    vs_m_s: float | None = None,
    p_modulus_speed_m_s: float | None = None,
    radius_m: float = FOOT_DISK_RADIUS_M,
) -> PlateStiffness:
    """The stiffnesses of one foot (Eq. 17) from Young's modulus, or from a density and a
    wave speed (Sect. 5.1.1).

    Parameters
    ----------
    nu
        Poisson's ratio.
    youngs_modulus_pa
        Young's modulus [Pa]; or give ``density_kg_m3`` with one of the speeds.
    density_kg_m3
        Density [kg/m^3].
    vs_m_s
        Shear-wave speed [m/s]: ``E = 2 rho Vs^2 (1 + nu)``.
    p_modulus_speed_m_s
        Speed V [m/s] with ``rho V^2`` the P-wave modulus (the relation behind the paper's
        13.8-35.3 MPa).
    radius_m
        Foot disk radius [m].

    Returns
    -------
    PlateStiffness
        With the modulus used and how it was obtained.

    Raises
    ------
    ConfigError
        Unless exactly one of ``youngs_modulus_pa``, ``density_kg_m3`` with ``vs_m_s``, or
        ``density_kg_m3`` with ``p_modulus_speed_m_s`` is given, or for values out of range.
    """
    given = youngs_modulus_pa is not None
    speeds = [x is not None for x in (vs_m_s, p_modulus_speed_m_s)]
    if given and (density_kg_m3 is not None or any(speeds)):
        raise ConfigError(
            "youngs_modulus_pa", youngs_modulus_pa, "alone: not with a density or a speed"
        )
    if given:
        e, source = float(youngs_modulus_pa), "given"  # type: ignore[arg-type]
    elif density_kg_m3 is not None and sum(speeds) == 1:
        if vs_m_s is not None:
            e, source = youngs_modulus_from_vs(density_kg_m3, vs_m_s, nu), "vs"
        else:
            e = youngs_modulus_from_p_modulus_relation(density_kg_m3, p_modulus_speed_m_s, nu)
            source = "p_modulus_relation"
    else:
        raise ConfigError(
            "youngs_modulus_pa/density_kg_m3",
            (youngs_modulus_pa, density_kg_m3),
            "Young's modulus, or a density with one speed (vs_m_s or p_modulus_speed_m_s)",
        )
    return dataclasses.replace(plate_stiffness(e, nu, radius_m=radius_m), modulus_from=source)


def stiffness_ratio(nu: ArrayLike, *, radius_m: float = FOOT_DISK_RADIUS_M) -> NDArray | float:
    """Return ``k_h / C = 12 (1 - nu)^2 / ((7 - 8 nu) a^2)`` [rad/m^2] (Eq. 17).

    Parameters
    ----------
    nu : float or array_like of float
        Poisson's ratio, in (-1, 0.5).
    radius_m : float, default 0.03
        Foot disk radius ``a`` [m].

    Returns
    -------
    float or ndarray
        The ratio [rad/m^2] (1548 for a = 3 cm, nu = 0.22, Sect. 5.1.1).

    Raises
    ------
    ConfigError
        For nu outside (-1, 0.5) or radius <= 0.
    """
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

    Parameters
    ----------
    kh_n_m : float
        Horizontal stiffness of the foot [N/m], > 0.
    c_n_m_rad : float
        Rocking stiffness (ground torque ``C_g``) of the foot [N m/rad], > 0.
    radius_m : float, default 0.03
        Foot disk radius ``a`` [m].

    Returns
    -------
    GroundModuli
        Young's modulus [Pa] and Poisson's ratio.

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
    """Return Young's modulus ``E = 2 rho Vs^2 (1 + nu)`` from the shear-wave speed [Pa].

    Parameters
    ----------
    density_kg_m3 : float or array_like of float
        Density rho [kg/m^3], > 0.
    vs_m_s : float or array_like of float
        Shear-wave speed [m/s], > 0.
    nu : float or array_like of float
        Poisson's ratio, in (-1, 0.5).

    Returns
    -------
    float or ndarray
        Young's modulus [Pa].

    Raises
    ------
    ConfigError
        For a density or speed <= 0, or nu outside (-1, 0.5).
    """
    rho = _check("density_kg_m3", density_kg_m3, 0.0, math.inf, hi_open=True)
    vs = _check("vs_m_s", vs_m_s, 0.0, math.inf, hi_open=True)
    out = 2 * rho * vs**2 * (1 + _nu(nu))
    return float(out) if np.ndim(out) == 0 else out


def youngs_modulus_from_p_modulus_relation(
    density_kg_m3: ArrayLike, speed_m_s: ArrayLike, nu: ArrayLike
):
    """Return ``E = rho V^2 (1 + nu)(1 - 2 nu)/(1 - nu)``: ``rho V^2`` as the P-wave modulus.

    This is the relation that reproduces the paper's 13.8-35.3 MPa (Sect. 5.1.1).

    Parameters
    ----------
    density_kg_m3 : float or array_like of float
        Density rho [kg/m^3], > 0.
    speed_m_s : float or array_like of float
        Wave speed V [m/s], > 0.
    nu : float or array_like of float
        Poisson's ratio, in (-1, 0.5).

    Returns
    -------
    float or ndarray
        Young's modulus [Pa].

    Raises
    ------
    ConfigError
        For a density or speed <= 0, or nu outside (-1, 0.5).
    """
    rho = _check("density_kg_m3", density_kg_m3, 0.0, math.inf, hi_open=True)
    v = _check("speed_m_s", speed_m_s, 0.0, math.inf, hi_open=True)
    n = _nu(nu)
    out = rho * v**2 * (1 + n) * (1 - 2 * n) / (1 - n)
    return float(out) if np.ndim(out) == 0 else out
