"""The bias of Eq. 20 from sampling a near source's wavefield at the feet (an HP3 record,
Sect. 5.2): the wavefront's curvature and the finite differences across the tripod.

Eq. 20, ``c = a_z / Omega``, holds for a plane wave.  The HP3 mole hammers about a metre
from the LVL (Fig. 24): its Rayleigh waves spread cylindrically (amplitude ``1/sqrt(r)``,
phase ``k r``), and the feet sample the curved wavefront.  This module evaluates the
estimators on that wavefield, at each frequency of the band, in closed form:

* the feet (Eq. 21): the vertical velocity's plane through the three feet gives the
  transverse rotation rate (after the paper's ``sqrt(r_i / r_0)`` correction of the
  spreading, if applied), and the feet's mean the vertical acceleration;
* the rigid plane under the feet without that correction, which is what the LVL itself
  follows and what the ground-frame (and platform-frame) estimates measure.

With ``V_i`` the complex vertical velocity at foot ``i``, the least-squares fit of
``Omega = a_z / c`` to band-passed records of one frequency is
``c = |A|^2 / Re(R conj(A))`` (``A`` the acceleration, ``R`` the rotation rate), so the bias
is that ``c`` over the true one, minus one, averaged over the band.  The known source
position and the fitted ``c`` set ``k``.  For a far source (a plane wave) what is left is
the finite-difference bias of three feet on a circle of radius ``R``: the feet's mean falls
as ``1 - (k R)^2 / 4`` and the plane's slope as ``1 - (k R)^2 / 8``, so the bias tends to
``-(k R)^2 / 8`` (-0.4 % at 35 Hz and 150 m/s for the LVL's 0.125 m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seislvl.errors import ConfigError

__all__ = ["CurvatureBias", "curvature_bias"]


@dataclass(frozen=True)
class CurvatureBias:
    """The relative bias of Eq. 20 from the wavefront's curvature (:func:`curvature_bias`).

    Attributes
    ----------
    band_hz
        The band it is averaged over [Hz].
    distance_m
        Source to LVL centre [m].
    feet
        Of the velocity from the feet (with or without the spreading correction, as
        ``geometric_correction``).
    plane
        Of a rigid plane through the feet without the correction: the ground frame's and the
        platform's estimate.
    geometric_correction
        Whether ``feet`` is for corrected feet.
    """

    band_hz: tuple[float, float]
    distance_m: float
    feet: float
    plane: float
    geometric_correction: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view."""
        return {
            "band_hz": list(self.band_hz),
            "distance_m": self.distance_m,
            "feet": self.feet,
            "plane": self.plane,
            "geometric_correction": self.geometric_correction,
        }


def curvature_bias(
    feet_xy: ArrayLike,
    source_xy: ArrayLike,
    band_hz: tuple[float, float],
    c_m_s: float,
    *,
    geometric_correction: bool = True,
    n_freq: int = 9,
) -> CurvatureBias:
    """The wavefront-curvature bias of Eq. 20 from the feet and from the rigid plane under
    them, for a cylindrical Rayleigh wave from ``source_xy``.

    Parameters
    ----------
    feet_xy : array_like
        (3, 2) foot positions about the LVL centre [m].
    source_xy : array_like
        (2,) source position [m].
    band_hz : tuple of float
        The fitting band [Hz]; the bias is averaged over ``n_freq`` log-spaced frequencies.
    c_m_s : float
        The phase velocity that sets the wavenumber ``2 pi f / c`` [m/s] (the fitted one).
    geometric_correction : bool, default True
        The feet's velocities are corrected for the ``1/sqrt(r)`` spreading (Eq. 21).
    n_freq : int, default 9
        Frequencies of the average.

    Returns
    -------
    CurvatureBias
        ``feet`` and ``plane``: estimate over truth, minus one.

    Raises
    ------
    ConfigError
        For collinear feet, a source at the centre or under a foot, a non-positive
        velocity or a bad band.
    """
    feet = np.asarray(feet_xy, dtype=float)
    src = np.asarray(source_xy, dtype=float)
    if feet.shape != (3, 2) or src.shape != (2,):
        raise ConfigError("feet_xy/source_xy", (feet.shape, src.shape), "(3, 2) and (2,)")
    if not (math.isfinite(c_m_s) and c_m_s > 0):
        raise ConfigError("c_m_s", c_m_s, "> 0, finite")
    if not (0 < band_hz[0] < band_hz[1] and math.isfinite(band_hz[1])):
        raise ConfigError("band_hz", band_hz, "0 < low < high, finite")
    if isinstance(n_freq, bool) or not isinstance(n_freq, int) or n_freq < 1:
        raise ConfigError("n_freq", n_freq, "an integer >= 1")
    r0 = float(np.linalg.norm(src))
    r = np.linalg.norm(feet - src, axis=1)
    if r0 == 0 or np.any(r == 0):
        raise ConfigError("source_xy", src.tolist(), "away from the centre and the feet")
    plane = np.column_stack([np.ones(3), feet])
    if abs(np.linalg.det(plane)) < 1e-12:
        raise ConfigError("feet_xy", feet.tolist(), "three feet not in a line")
    axis = np.array([src[1], -src[0]]) / r0  # z x p, p = -src / r0 (away from the source)
    freqs = np.geomspace(band_hz[0], band_hz[1], int(n_freq))

    def fitted(correct: bool) -> float:
        out = []
        for f in freqs:
            w, k = 2 * np.pi * f, 2 * np.pi * f / c_m_s
            v = 1j * w * np.exp(-1j * k * r) / np.sqrt(r)  # vertical velocity at the feet
            vc = v * np.sqrt(r / r0) if correct else v
            _, ddx, ddy = np.linalg.solve(plane, vc)
            rate = axis @ np.array([ddy, -ddx])
            acc = 1j * w * v.mean()
            out.append(abs(acc) ** 2 / (rate * np.conj(acc)).real / c_m_s - 1)
        return float(np.mean(out))

    return CurvatureBias(
        (float(band_hz[0]), float(band_hz[1])),
        r0,
        fitted(geometric_correction),
        fitted(False),
        bool(geometric_correction),
    )
