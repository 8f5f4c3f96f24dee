"""How far a published ground fit is from its Table 1 measurement, and what it would take to
reach it (Sects. 4.2 and 5.1, Figs. 13-15).

The paper fits per-leg ground values (kh_g, C_g) to each measured pair of horizontal
resonances (Table 1).  When a fit does not reproduce its pair in this model, two questions
locate the gap: whether another assignment of the published per-leg pairs to the legs would
(:func:`leg_assignment_pairs`), and by what common factor all ground values would have to be
scaled for one mode to reach the measurement (:func:`ground_scale_for_mode`).
:func:`fit_gap` answers both for a preset.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import ConfigError, SolverError
from seislvl.model.config import LVLConfig
from seislvl.model.modes import eigenmodes
from seislvl.model.presets import get_preset
from seislvl.model.validation import series_stiffness

__all__ = [
    "SCALE_SEARCH_MAX",
    "FitGap",
    "fit_gap",
    "ground_scale_for_mode",
    "leg_assignment_pairs",
    "leg_compliances",
    "scaled_ground",
]

#: Largest factor (and smallest, its inverse) :func:`ground_scale_for_mode` searches.
SCALE_SEARCH_MAX = 1e3


def scaled_ground(config: LVLConfig, factor: float) -> LVLConfig:
    """``config`` with the ground's horizontal stiffness kh_g and rotational stiffness C_g
    of every leg multiplied by ``factor`` (kv_g and the platform's springs unchanged)."""
    return replace(
        config,
        kh_g=tuple(factor * x for x in config.kh_g),
        c_g=tuple(factor * x for x in config.c_g),
    )


def leg_assignment_pairs(config: LVLConfig) -> dict[str, NDArray[np.float64]]:
    """The horizontal pair for every assignment of the per-leg ground values to the legs.

    Parameters
    ----------
    config
        A configuration with per-leg ground values (kh_g, C_g).

    Returns
    -------
    dict
        ``"abc"`` -> (2,) horizontal frequencies [Hz] (sorted), where leg 1 carries the
        (kh_g, C_g) pair of leg ``a``, leg 2 that of leg ``b`` and leg 3 that of leg ``c``;
        ``"123"`` is ``config`` itself.  Six entries.

    Notes
    -----
    Each leg is three compliances in series, ``1/k = 1/kh_p + 1/kh_g + L^2/C_g`` (Eqs. 1-10
    with Table 2's leg laws), so exchanging ground values between legs of different lengths
    changes the pair: the test of whether a leg numbering other than the paper's would
    reproduce the measurement.
    """
    out = {}
    for perm in itertools.permutations(range(3)):
        c = replace(
            config,
            kh_g=tuple(config.kh_g[i] for i in perm),
            c_g=tuple(config.c_g[i] for i in perm),
        )
        out["".join(str(i + 1) for i in perm)] = eigenmodes(c).horizontal_frequencies_hz
    return out


def ground_scale_for_mode(
    config: LVLConfig, target_hz: float, *, mode: int = 0, rtol: float = 1e-6
) -> float:
    """The common factor on every kh_g and C_g that puts one horizontal mode at ``target_hz``.

    Parameters
    ----------
    config
        The configuration to scale (:func:`scaled_ground`).
    target_hz
        Wanted frequency of the mode [Hz].
    mode
        0: the lower horizontal mode, 1: the upper one.
    rtol
        Relative tolerance on the factor.

    Returns
    -------
    float
        The factor ``s`` with ``f_mode(scaled_ground(config, s)) = target_hz``.

    Raises
    ------
    ConfigError
        For a target that is not a positive finite frequency or a mode other than 0 or 1.
    SolverError
        If no factor in [1/:data:`SCALE_SEARCH_MAX`, :data:`SCALE_SEARCH_MAX`] reaches the
        target (the platform's own springs bound the frequency when the ground is stiff).

    Notes
    -----
    The horizontal frequencies rise monotonically with the ground's stiffness (Fig. 16), so
    the root is bracketed by doubling (or halving) the factor from 1 and then located by
    Brent's method.  When the ground is the only compliance (rigid platform springs) the
    frequencies scale as ``sqrt(s)`` and the factor is ``(target / f)^2``.
    """
    if not (math.isfinite(target_hz) and target_hz > 0):
        raise ConfigError("target_hz", target_hz, "a positive finite frequency")
    if mode not in (0, 1):
        raise ConfigError("mode", mode, "0 (lower) or 1 (upper)")

    def miss(s: float) -> float:
        return float(eigenmodes(scaled_ground(config, s)).horizontal_frequencies_hz[mode]) - (
            target_hz
        )

    lo = hi = 1.0
    m0 = miss(1.0)
    if m0 == 0.0:
        return 1.0
    step = 2.0 if m0 < 0 else 0.5
    while True:
        s = (hi if step > 1 else lo) * step
        if not (1.0 / SCALE_SEARCH_MAX <= s <= SCALE_SEARCH_MAX):
            raise SolverError(
                f"no ground scale in [{1 / SCALE_SEARCH_MAX:g}, {SCALE_SEARCH_MAX:g}] puts "
                f"horizontal mode {mode} at {target_hz:g} Hz"
            )
        if step > 1:
            lo, hi = hi, s
        else:
            lo, hi = s, lo
        if (miss(s) > 0) == (step > 1):
            break
    import scipy.optimize

    return float(scipy.optimize.brentq(miss, lo, hi, rtol=rtol, xtol=rtol * lo))


@dataclass(frozen=True)
class FitGap:
    """A published fit against its Table 1 measurement (:func:`fit_gap`).

    Attributes
    ----------
    preset
        The preset carrying the published fit.
    row
        Its Table 1 row.
    measured_hz
        The measured pair, sorted (low, high) [Hz].
    model_hz
        The fit's pair in this model [Hz].
    orderings_hz
        :func:`leg_assignment_pairs` of the fit.
    best_lower_hz
        The highest lower mode over those assignments [Hz].
    best_ordering
        The assignment that gives it.
    scale_for_lower
        :func:`ground_scale_for_mode` for the measured lower frequency.
    upper_at_scale_hz
        The upper mode at that factor [Hz].
    kh_g_n_m, c_g_n_m_rad
        The published per-leg values [N/m, N m/rad].
    leg_compliance_m_n
        Each leg's series compliance ``1/kh_p + 1/kh_g + L^2/C_g`` [m/N].
    ground_compliance_m_n
        Its ground part ``1/kh_g + L^2/C_g`` [m/N].
    """

    preset: str
    row: int
    measured_hz: tuple[float, float]
    model_hz: tuple[float, float]
    orderings_hz: dict[str, tuple[float, float]]
    best_lower_hz: float
    best_ordering: str
    scale_for_lower: float
    upper_at_scale_hz: float
    kh_g_n_m: tuple[float, ...]
    c_g_n_m_rad: tuple[float, ...]
    leg_compliance_m_n: tuple[float, ...]
    ground_compliance_m_n: tuple[float, ...]

    @property
    def softest_leg(self) -> int:
        """The leg (1-3) with the largest series compliance."""
        return int(np.argmax(self.leg_compliance_m_n)) + 1

    @property
    def softest_ground_share(self) -> float:
        """The ground's share of the softest leg's compliance."""
        i = self.softest_leg - 1
        return self.ground_compliance_m_n[i] / self.leg_compliance_m_n[i]

    @property
    def compliance_ratio(self) -> float:
        """The softest leg's compliance over the stiffest one's."""
        return max(self.leg_compliance_m_n) / min(self.leg_compliance_m_n)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record."""
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out["orderings_hz"] = {k: list(v) for k, v in self.orderings_hz.items()}
        for k in ("measured_hz", "model_hz", "kh_g_n_m", "c_g_n_m_rad", "leg_compliance_m_n",
                  "ground_compliance_m_n"):  # fmt: skip
            out[k] = list(out[k])
        out["softest_leg"] = self.softest_leg
        out["softest_ground_share"] = self.softest_ground_share
        return out


def leg_compliances(config: LVLConfig) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Each leg's horizontal series compliance, whole and the ground's part [m/N].

    Parameters
    ----------
    config : LVLConfig
        The configuration.

    Returns
    -------
    (legs, ground) : tuple of tuple of float
        ``1/kh_p + 1/kh_g + L^2/C_g`` and ``1/kh_g + L^2/C_g`` per leg (the ground torque
        C_g acts at the leg's lever L, a translational stiffness C_g / L^2).

    Notes
    -----
    The series law of the leg (Eqs. 1-10 for one leg with the platform held): with equal
    legs and the CoG in the attachment plane the horizontal pair is
    ``sqrt(3 / (m c_leg)) / 2 pi`` (tested against the eigenmodes).  ``kh_p`` is the
    platform-leg stiffness in use (:attr:`seislvl.model.LVLConfig.effective_kh_p`).
    """
    springs = tuple(
        (kh, cg / length**2)
        for kh, cg, length in zip(config.kh_g, config.c_g, config.leg_lengths_m, strict=True)
    )
    ground = tuple(float(1 / series_stiffness(*k)) for k in springs)
    legs = tuple(
        float(1 / series_stiffness(kp, *k))
        for kp, k in zip(config.effective_kh_p, springs, strict=True)
    )
    return legs, ground


def fit_gap(name: str) -> FitGap:
    """How a preset's published fit stands against its Table 1 measurement.

    Parameters
    ----------
    name
        A preset that carries a measurement (``"fig13"``, ``"fig14"``, ``"fig15"``).

    Returns
    -------
    FitGap

    Raises
    ------
    ConfigError
        For a preset without a Table 1 measurement.
    SolverError
        If no ground scale reaches the measured lower mode (:func:`ground_scale_for_mode`).

    Notes
    -----
    The measured pair is compared sorted, as in Eq. 18.  The leg compliances are the series
    law of :func:`leg_assignment_pairs` with the platform-leg stiffness in use
    (:attr:`seislvl.model.LVLConfig.effective_kh_p`).
    """
    preset = get_preset(name)
    row = preset.measured
    if row is None:
        raise ConfigError("preset", name, "a preset fitted to a Table 1 row (fig13-fig15)")
    c = preset.config
    low, high = sorted((row.fx_hz, row.fy_hz))
    orders = leg_assignment_pairs(c)
    best = max(orders, key=lambda k: orders[k][0])
    factor = ground_scale_for_mode(c, low, mode=0)
    upper = float(eigenmodes(scaled_ground(c, factor)).horizontal_frequencies_hz[1])
    legs, ground = leg_compliances(c)
    return FitGap(
        preset=name,
        row=row.number,
        measured_hz=(float(low), float(high)),
        model_hz=(float(orders["123"][0]), float(orders["123"][1])),
        orderings_hz={k: (float(v[0]), float(v[1])) for k, v in orders.items()},
        best_lower_hz=float(orders[best][0]),
        best_ordering=best,
        scale_for_lower=factor,
        upper_at_scale_hz=upper,
        kh_g_n_m=tuple(float(x) for x in c.kh_g),
        c_g_n_m_rad=tuple(float(x) for x in c.c_g),
        leg_compliance_m_n=tuple(float(x) for x in legs),
        ground_compliance_m_n=tuple(float(x) for x in ground),
    )
