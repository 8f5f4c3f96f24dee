"""Where the sensor transfer matrix of Eq. 22 is singular, and why (Sect. 5.2, Eq. 31).

With the VBB rotation sensitivity of Eq. 31 the matrix is ``T(f) = T0 + T2 / omega^2``
(:func:`seislvl.frequency.sensors.transfer_matrix_parts`): a constant part (sensing axes, lever arms
and pendulum inertia) and a gravity-tilt part that falls as ``1/omega^2``.  ``det T = 0`` is a
generalised eigenproblem in ``mu = 1 / omega^2``, and each real positive ``mu`` is a frequency
where one combination of LVL motions produces no output at all.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from seislvl.errors import ConfigError
from seislvl.frequency.layout import SensorLayout
from seislvl.frequency.sensors import transfer_matrix_parts

__all__ = ["MOTION_NAMES", "SINGULAR_RTOL", "SingularFrequency", "singular_frequencies"]

#: The six LVL motions of Eq. 22, in the order of the matrix's columns.
MOTION_NAMES = (
    "acceleration along X",
    "acceleration along Y",
    "acceleration along Z",
    "angular acceleration about X",
    "angular acceleration about Y",
    "angular acceleration about Z",
)

#: Entries of T below this (relative to the largest of T0 and T2) count as zero.
_ZERO = 1e-12
#: Relative imaginary part below which an eigenvalue mu counts as real.
_REAL = 1e-9
#: A root counts where the smallest singular value of T is below this, relative to the
#: largest.
SINGULAR_RTOL = 1e-8
#: Eigenvalues ``mu ||T2|| / ||T0||`` above this are numerically infinite (T2 is singular: the
#: SPs and the translation columns have no gravity term) and are dropped: ``1/sqrt(eps)``.
_INFINITE = 1.0 / math.sqrt(np.finfo(float).eps)
#: Frequencies at which a layout is tested for a T singular everywhere [Hz].
_GENERIC_HZ = (1.7, 13.3, 71.9)


@dataclass(frozen=True)
class SingularFrequency:
    """One frequency where ``T(f)`` of Eq. 22 is singular.

    Attributes
    ----------
    freq_hz, omega2_s2
        The frequency [Hz] and ``omega^2`` [s^-2].
    null_vector
        The unit motion (six columns of Eq. 22) that ``T`` maps to zero there.
    null_motion
        The name of its largest component (:data:`MOTION_NAMES`).
    null_share
        That component's share of the null vector's squared norm.
    sensors_blind
        The sensors whose row has neither a constant nor a gravity term in that column: they
        do not sense the motion at any frequency.
    sensors_all
        Every sensor, in row order.
    blind_positions_m, blind_axes
        Position and sensing axis of each blind sensor.
    gravity_over_inertial_s2
        ``-T2[i, k] / T0[i, k]`` for each sensing row ``i`` of that column ``k`` [s^-2]: where
        they are all equal, the whole column vanishes at ``omega^2`` equal to that ratio.
    smallest_singular_value, largest_singular_value
        Of ``T`` at this frequency (same unit as ``T``).
    """

    freq_hz: float
    omega2_s2: float
    null_vector: tuple[float, ...]
    null_motion: str
    null_share: float
    sensors_blind: tuple[str, ...]
    sensors_all: tuple[str, ...]
    blind_positions_m: tuple[tuple[float, float, float], ...]
    blind_axes: tuple[tuple[float, float, float], ...]
    gravity_over_inertial_s2: tuple[float, ...]
    smallest_singular_value: float
    largest_singular_value: float

    @property
    def sensors_seeing(self) -> tuple[str, ...]:
        """The sensors that do sense the null motion (through both terms)."""
        return tuple(s for s in self.sensors_all if s not in self.sensors_blind)

    @property
    def column_vanishes(self) -> bool:
        """Whether every sensing row has the same gravity-over-inertial ratio (to 1e-6), so
        that the null motion's whole column of ``T`` vanishes."""
        r = np.array(self.gravity_over_inertial_s2)
        return bool(r.size and np.allclose(r, r[0], rtol=1e-6))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record."""
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        for k in ("null_vector", "sensors_blind", "sensors_all", "gravity_over_inertial_s2"):
            out[k] = list(out[k])
        for k in ("blind_positions_m", "blind_axes"):
            out[k] = [list(v) for v in out[k]]
        return out


def singular_frequencies(layout: SensorLayout) -> list[SingularFrequency]:
    """Frequencies where the Eq. 22 matrix ``T0 + T2 / omega^2`` is singular, and why.

    Parameters
    ----------
    layout
        Six sensors (:func:`seislvl.frequency.default_layout` and its variants).

    Returns
    -------
    list of SingularFrequency
        By increasing frequency; empty when ``T`` has no gravity term (Eq. 31 off), when the
        layout does not have six sensors (with a warning), or when no real positive ``mu``
        exists.

    Raises
    ------
    ConfigError
        If ``T`` is singular at every frequency (e.g. two sensors sensing the same motion):
        no motion can be inverted, and every ``mu`` solves ``det = 0``.

    Notes
    -----
    ``det(T0 + mu T2) = 0`` is solved as the generalised eigenproblem ``T0 v = mu (-T2) v``
    (``scipy.linalg.eigvals``); infinite eigenvalues (``T2`` is singular: the SPs and the
    translation columns have no gravity term), which QZ returns as infinite or as finite
    values near ``1/eps`` times ``||T0|| / ||T2||``, and complex ones are dropped.  At each root the
    null vector is the right singular vector of the smallest singular value of ``T``.  In
    the VBB rows the inertial term of Eq. 31 (lever arm and pendulum inertia) is constant and
    the gravity-tilt term ``g (arm . up) theta`` falls as ``1/omega^2`` for a rotation
    ``theta = -alpha / omega^2``; with opposite signs they cancel at ``omega^2 =
    -T2[i, k] / T0[i, k]``.
    """
    t0, t2 = transfer_matrix_parts(layout)
    if t0.shape != (6, 6):  # no square Eq. 22 to invert: nothing to find, and it is said
        warnings.warn(
            f"singular_frequencies: a layout of {t0.shape[0]} sensors has no 6 x 6 transfer "
            "matrix (Eq. 22); no singular frequency is sought",
            stacklevel=2,
        )
        return []
    if not np.any(t2):  # without Eq. 31's gravity term T does not depend on frequency
        return []
    scale = max(np.abs(t0).max(), np.abs(t2).max())
    zero = _ZERO * scale

    def ratio(s: np.ndarray) -> float:
        return float(s[-1] / s[0])

    generic = [
        ratio(np.linalg.svd(t0 + t2 / (2 * math.pi * f) ** 2, compute_uv=False))
        for f in _GENERIC_HZ
    ]
    if max(generic) < SINGULAR_RTOL:
        raise ConfigError(
            "layout",
            f"T singular at every frequency (smallest/largest singular value {max(generic):.1e})",
            "six sensors whose matrix T of Eq. 22 has full rank at some frequency",
        )
    out = []
    big = _INFINITE * np.linalg.norm(t0, 2) / np.linalg.norm(t2, 2)
    for m in scipy.linalg.eigvals(t0, -t2):
        if not (np.isfinite(m) and abs(m.imag) < _REAL * abs(m) and 0 < m.real < big):
            continue
        w2 = 1.0 / float(m.real)
        _, s, vh = np.linalg.svd(t0 + t2 / w2)
        if ratio(s) >= SINGULAR_RTOL:
            continue
        v = vh[-1] / np.linalg.norm(vh[-1])
        k = int(np.argmax(np.abs(v)))
        blind = [i for i in range(6) if abs(t0[i, k]) < zero and abs(t2[i, k]) < zero]
        sensors = layout.sensors
        out.append(
            SingularFrequency(
                freq_hz=math.sqrt(w2) / (2 * math.pi),
                omega2_s2=w2,
                null_vector=tuple(float(x) for x in v * np.sign(v[k])),
                null_motion=MOTION_NAMES[k],
                null_share=float(v[k] ** 2),
                sensors_blind=tuple(sensors[i].name for i in blind),
                sensors_all=tuple(x.name for x in sensors),
                blind_positions_m=tuple(
                    tuple(float(c) for c in sensors[i].position_m)
                    for i in blind  # type: ignore[misc]
                ),
                blind_axes=tuple(tuple(float(c) for c in sensors[i].axis) for i in blind),  # type: ignore[misc]
                gravity_over_inertial_s2=tuple(
                    float(-t2[i, k] / t0[i, k]) for i in range(6) if abs(t0[i, k]) > zero
                ),
                smallest_singular_value=float(s[-1]),
                largest_singular_value=float(s[0]),
            )
        )
    return sorted(out, key=lambda d: d.freq_hz)
