"""The geophone base plate (:mod:`seislvl.model.geophone_plate`) on a physical ground: the
ground stiffness its horizontal resonance needs to sit near the "about 100 Hz" the paper
quotes from Bagaini and Barajas-Olalde (2007), and whether that stiffness is physical.

Each spike's springs are the foot-impedance library's static springs
(:func:`~seislvl.ground.foundation.static_foot_stiffness`).  The library has no laterally
loaded spike: its cone model carries only vertical load, and leaves the cone's horizontal
and rocking resistance out.  So a spike is taken two ways, which bracket it
(:data:`SPIKE_MODELS`):

* ``"surface"``: its top as a surface disk of its diameter, no shaft (the least horizontal
  stiffness a spike in contact can have);
* ``"sunk"``: a cylinder of its diameter sunk its whole length, side wall in full contact
  (Gazetas's embedment factors, applied past their ``D/a <= 2``: flagged; more wall than a
  tapered spike has, so the most it can have).

With the legs rigid every spring is the ground's and proportional to ``G = rho Vs^2``, so
every frequency is proportional to Vs and to ``1 / sqrt(mass)``: the Vs a frequency needs is
found by a root search (:func:`vs_for_horizontal_hz`) and the scaling is tested, not
assumed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import Plot, as_plot, returns_plot
from seislvl.errors import ConfigError, SolverError
from seislvl.ground.foundation import FootGeometry, foot_impedance
from seislvl.ground.impedance import HalfSpace
from seislvl.model.geophone_plate import (
    MASS_KG,
    PUBLISHED_HZ,
    SPIKE_DIAMETER_M,
    SPIKE_LENGTH_M,
    geophone_plate_instrument,
)
from seislvl.model.instrument_modes import InstrumentModes, instrument_modes

__all__ = [
    "DENSITY_KG_M3",
    "POISSON",
    "SPIKE_MODELS",
    "PlateResonances",
    "plate_on_ground",
    "plate_resonances",
    "plate_springs",
    "spike_foot",
    "vs_for_horizontal_hz",
]

#: The two spike models that bracket a spike (module docstring).
SPIKE_MODELS = ("surface", "sunk")
#: The ground's density [kg/m^3] and Poisson's ratio where none is given (a dry sand,
#: as the paper's Sect. 5.1.1 takes: density 1300-1500 kg/m^3; nu 0.3 as for the tripod).
DENSITY_KG_M3 = 1400.0
POISSON = 0.3
_VS_RANGE = (1.0, 5000.0)


def spike_foot(model: str) -> FootGeometry:
    """A spike as the foot-impedance library's foot, by ``model`` (:data:`SPIKE_MODELS`)."""
    if model not in SPIKE_MODELS:
        raise ConfigError("spike_model", model, f"one of {', '.join(SPIKE_MODELS)}")
    depth = SPIKE_LENGTH_M if model == "sunk" else 0.0
    return FootGeometry(SPIKE_DIAMETER_M / 2, embedment_m=depth)


def plate_springs(ground: HalfSpace, spike_model: str = "surface") -> dict[str, float]:
    """A spike's static springs on ``ground``, as ``spike_model`` [N/m, N m/rad]."""
    return _springs(ground, spike_model)[0]


def _springs(ground: HalfSpace, model: str) -> tuple[dict[str, float], tuple[str, ...]]:
    z = foot_impedance(ground, spike_foot(model), [0.0])
    k = {m: float(z.radiation[i, 0].real) for i, m in enumerate(("horizontal", "vertical",
                                                                   "rocking"))}  # fmt: skip
    return k, tuple(z.flags)


def plate_on_ground(vs_m_s: float, *, spike_model: str = "surface",
                    density_kg_m3: float = DENSITY_KG_M3, poisson: float = POISSON,
                    mass_kg: float = MASS_KG) -> InstrumentModes:  # fmt: skip
    """The plate's modes on a half-space of ``vs_m_s`` [m/s], its spikes as ``spike_model``.

    Raises
    ------
    ConfigError
        For Vs outside 1 to 5000 m/s, an unknown spike model, or a bad ground or mass.
    """
    _check_vs(vs_m_s)
    k, _ = _springs(HalfSpace(density_kg_m3, float(vs_m_s), poisson), spike_model)
    return instrument_modes(geophone_plate_instrument(k["horizontal"], k["vertical"],
                                                      k["rocking"], mass_kg=mass_kg))  # fmt: skip


def _check_vs(vs: Any) -> None:
    if (
        isinstance(vs, bool)
        or not isinstance(vs, int | float | np.floating)
        or not (_VS_RANGE[0] <= vs <= _VS_RANGE[1])
    ):
        raise ConfigError("vs_m_s", vs, f"{_VS_RANGE[0]:g} to {_VS_RANGE[1]:g} m/s")


def _horizontal_hz(modes: InstrumentModes) -> float:
    pair = modes.horizontal_resonances("platform")
    if pair.indices is None or len(pair.indices) < 1:
        raise SolverError(f"the plate has no horizontal pair: {pair.reason}")
    return float(modes.frequencies_hz[pair.indices[0]])


def vs_for_horizontal_hz(target_hz: float = PUBLISHED_HZ, *, spike_model: str = "surface",
                         density_kg_m3: float = DENSITY_KG_M3, poisson: float = POISSON,
                         mass_kg: float = MASS_KG) -> float:  # fmt: skip
    """The Vs [m/s] at which the plate's lower horizontal resonance is at ``target_hz``.

    Raises
    ------
    ConfigError
        For a target that is not positive and finite, or one that needs Vs outside 1 to
        5000 m/s.
    """
    good = isinstance(target_hz, int | float) and not isinstance(target_hz, bool)
    if not (good and math.isfinite(target_hz) and target_hz > 0):
        raise ConfigError("target_hz", target_hz, "a positive finite frequency [Hz]")

    def gap(log_vs: float) -> float:
        vs = min(max(math.exp(log_vs), _VS_RANGE[0]), _VS_RANGE[1])  # round-off of exp(log)
        modes = plate_on_ground(vs, spike_model=spike_model,
                                density_kg_m3=density_kg_m3, poisson=poisson,
                                mass_kg=mass_kg)  # fmt: skip
        return math.log(_horizontal_hz(modes) / target_hz)

    lo, hi = (math.log(v) for v in _VS_RANGE)
    if gap(lo) > 0 or gap(hi) < 0:
        raise ConfigError("target_hz", target_hz, "a frequency the plate reaches for Vs "
                          f"{_VS_RANGE[0]:g} to {_VS_RANGE[1]:g} m/s")  # fmt: skip
    return math.exp(scipy.optimize.brentq(gap, lo, hi, xtol=1e-12, rtol=1e-12))


@dataclass(frozen=True)
class PlateResonances:
    """The plate's horizontal resonance against Vs, for each spike model.

    Attributes
    ----------
    vs_m_s
        (n,) shear-wave speeds [m/s].
    horizontal_hz
        {spike model: (n,) the lower horizontal resonance [Hz]}.
    vs_for_published
        {spike model: the Vs [m/s] that puts it at :data:`PUBLISHED_HZ`}.
    flags
        {spike model: the foot-impedance library's flags on that spike}.
    mass_kg
        The plate's mass [kg].
    """

    vs_m_s: NDArray[np.float64]
    horizontal_hz: dict[str, NDArray[np.float64]]
    vs_for_published: dict[str, float]
    flags: dict[str, tuple[str, ...]]
    mass_kg: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view."""
        return {"vs_m_s": self.vs_m_s.tolist(), "mass_kg": self.mass_kg,
                "published_hz": PUBLISHED_HZ,
                "horizontal_hz": {k: v.tolist() for k, v in self.horizontal_hz.items()},
                "vs_for_published": dict(self.vs_for_published),
                "flags": {k: list(v) for k, v in self.flags.items()}}  # fmt: skip

    def format_text(self) -> str:
        """One line per Vs and the Vs each spike model needs for the published resonance."""
        lines = [f"geophone plate ({self.mass_kg:g} kg): lower horizontal resonance [Hz]"]
        for j, v in enumerate(self.vs_m_s):
            cells = ", ".join(f"{m} {self.horizontal_hz[m][j]:.1f}" for m in SPIKE_MODELS)
            lines.append(f"Vs {v:6.1f} m/s: {cells}")
        for m in SPIKE_MODELS:
            note = f" ({'; '.join(self.flags[m])})" if self.flags[m] else ""
            lines.append(f"{PUBLISHED_HZ:g} Hz needs Vs {self.vs_for_published[m]:.1f} m/s "
                         f"with the {m} spike{note}")  # fmt: skip
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """The horizontal resonance against Vs per spike model, and the published 100 Hz;
        returns the Plot."""
        from seislvl.canvas import new_figure

        if ax is None:
            ax = new_figure((5.0, 3.5)).subplots()
        for m in SPIKE_MODELS:
            ax.loglog(self.vs_m_s, self.horizontal_hz[m], "o-", label=f"{m} spike")
        ax.axhline(PUBLISHED_HZ, color="grey", lw=0.8, label="the published resonance")
        ax.set_xlabel("Vs [m/s]")
        ax.set_ylabel("horizontal resonance [Hz]")
        ax.legend(fontsize="small")
        return as_plot(ax)


def plate_resonances(vs_m_s: ArrayLike, *, mass_kg: float = MASS_KG,
                     density_kg_m3: float = DENSITY_KG_M3,
                     poisson: float = POISSON) -> PlateResonances:  # fmt: skip
    """The plate's lower horizontal resonance on half-spaces of each ``vs_m_s``, for both
    spike models, and the Vs each needs for :data:`PUBLISHED_HZ`.

    Raises
    ------
    ConfigError
        For Vs outside 1 to 5000 m/s.
    """
    vs = np.atleast_1d(np.asarray(vs_m_s, dtype=float))
    for v in vs:
        _check_vs(float(v))
    kw = {"density_kg_m3": density_kg_m3, "poisson": poisson, "mass_kg": mass_kg}
    hz = {m: np.array([_horizontal_hz(plate_on_ground(float(v), spike_model=m, **kw))
                       for v in vs]) for m in SPIKE_MODELS}  # fmt: skip
    need = {m: vs_for_horizontal_hz(PUBLISHED_HZ, spike_model=m, **kw) for m in SPIKE_MODELS}
    flags = {
        m: _springs(HalfSpace(density_kg_m3, float(vs[0]), poisson), m)[1] for m in SPIKE_MODELS
    }
    return PlateResonances(vs, hz, need, flags, float(mass_kg))
