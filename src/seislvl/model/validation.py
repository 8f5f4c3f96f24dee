"""The step-by-step validation of Sect. 4.2 (Fig. 10) and its analytic limits.

The paper releases one degree of freedom at a time on the translation-only model (12 DOF),
then adds the rotations (21 DOF):

a. every stiffness infinite except ``kh_g`` = 0: two zero-frequency horizontal modes;
b. ``kv_g`` = 1e6 N/m with a total mass of 5.3 kg: a vertical mode at
   ``f = sqrt(3 k / M) / (2 pi)`` = 119.7 Hz (Eqs. 15-16);
c. ``kv_p`` released to 3.3e6 N/m: the vertical mode drops to the two-springs-in-series value,
   104.9 Hz, and the feet's vertical modes appear;
d. ``kh_p`` = 7.9e5 N/m ("mean extraction"): the feet's horizontal modes come down from
   infinity; two zero modes remain;
e. ``kh_g`` = 1e5 N/m: no zero-frequency mode is left;
f. rotations added: 21 modes.

Infinite stiffnesses are rigid constraints here (:mod:`seislvl.model.matrices`), so a step has as
many modes as it has free DOF: step (a) has exactly the two zero modes, where the paper's
large-number stiffnesses left "one additional mode ... smaller than 5e5 Hz".

The 5.3 kg assembly is the shaker configuration of Sect. 3.2 (legs at an intermediate
length): the ladder uses the Table 2 inertia scaled by 5.3/9.082 and legs at half stroke
(105 mm).  Step (f) needs a ground torque, which the paper does not give for Fig. 10; the
Fig. 12 value ``C_g`` = 5.73e3 N m/rad is used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from seislvl.canvas import Plot, returns_plot
from seislvl.model.config import LVLConfig
from seislvl.model.modes import Modes, eigenmodes

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "LADDER_MASS_KG",
    "LadderStep",
    "ladder_base",
    "scaled_mass",
    "series_stiffness",
    "validation_ladder",
    "vertical_frequency_hz",
]

#: Total mass of the validation example (Sect. 4.2, Eq. 16) [kg].
LADDER_MASS_KG = 5.3
_INF = math.inf


def vertical_frequency_hz(k_per_foot: float, mass_kg: float) -> float:
    """Vertical frequency of a rigid mass on three equal springs, Eqs. 15-16 [Hz]."""
    return math.sqrt(3.0 * k_per_foot / mass_kg) / (2.0 * math.pi)


def series_stiffness(*k: float) -> float:
    """Stiffness of springs in series, ``1 / sum(1/k_i)``."""
    return 1.0 / sum(1.0 / x for x in k)


def scaled_mass(config: LVLConfig, mass_kg: float) -> LVLConfig:
    """Change the total mass, scaling the total inertia by the same factor.

    This is a change of the platform's density at fixed geometry (Fig. 12a varies the
    mass "without a change of any other parameters").
    """
    factor = mass_kg / config.total_mass_kg
    inertia = tuple(tuple(factor * x for x in row) for row in config.total_inertia_kg_m2)
    return replace(config, total_mass_kg=mass_kg, total_inertia_kg_m2=inertia)


@dataclass(frozen=True)
class LadderStep:
    """One step of the Fig. 10 validation ladder.

    Attributes
    ----------
    key
        ``"a"`` ... ``"f"`` as in Fig. 10.
    description
        What the step releases.
    config, rotations
        The configuration and model solved.
    modes
        The eigenmodes.
    expected_zero_modes
        How many zero-frequency modes the paper's reasoning predicts.
    analytic_hz
        Analytic frequency of the platform's vertical mode (Eq. 16, massless legs), or None.
    paper_hz
        The value printed in the paper for it (119.7, 104.9 Hz), or None.
    """

    key: str
    description: str
    config: LVLConfig
    rotations: bool
    modes: Modes
    expected_zero_modes: int
    analytic_hz: float | None = None
    paper_hz: float | None = None

    @property
    def n_zero_modes(self) -> int:
        """Number of modes at exactly 0 Hz."""
        return int(np.count_nonzero(self.modes.frequencies_hz == 0.0))

    @property
    def vertical_mode_hz(self) -> float | None:
        """Frequency of the mode with the most platform vertical kinetic energy."""
        share = self.modes.share("platform", ("uz",))
        if not share.size or share.max() < 0.5:
            return None
        return float(self.modes.frequencies_hz[int(np.argmax(share))])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: what the step releases, its modes and the expected values."""
        return {
            "key": self.key,
            "description": self.description,
            "rotations": self.rotations,
            "frequencies_hz": self.modes.frequencies_hz.tolist(),
            "labels": list(self.modes.labels),
            "n_zero_modes": self.n_zero_modes,
            "expected_zero_modes": self.expected_zero_modes,
            "vertical_mode_hz": self.vertical_mode_hz,
            "analytic_hz": self.analytic_hz,
            "paper_hz": self.paper_hz,
        }

    def format_text(self) -> str:
        """Two lines: the step and its counts, then the vertical mode against Eq. 16."""
        n = len(self.modes)
        lines = [
            f"({self.key}) {self.description}: {n} modes, {self.n_zero_modes} at 0 Hz "
            f"(expected {self.expected_zero_modes})"
        ]
        vertical = self.vertical_mode_hz
        if vertical is not None:
            line = f"    platform vertical mode {vertical:.2f} Hz"
            if self.analytic_hz is not None:
                line += f", Eq. 16 {self.analytic_hz:.2f} Hz"
            if self.paper_hz is not None:
                line += f", paper {self.paper_hz:g} Hz"
            lines.append(line)
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The step's frequencies against mode number (one panel of Fig. 10,
        :func:`seislvl.plotting.plot_modes`); returns the Plot."""
        from seislvl.plotting import plot_modes

        return plot_modes(self.modes, ax=ax, title=f"({self.key}) {self.description}")


def ladder_base(*, leg_length_m: float = 0.105) -> LVLConfig:
    """Base configuration of the ladder: 5.3 kg, Table 2 inertia scaled, equal legs."""
    return scaled_mass(LVLConfig(leg_lengths_m=(leg_length_m,) * 3), LADDER_MASS_KG)


def validation_ladder(*, base: LVLConfig | None = None) -> tuple[LadderStep, ...]:
    """Run the six steps of Fig. 10.

    Parameters
    ----------
    base
        Mass, inertia and geometry to use (default :func:`ladder_base`).  Its stiffnesses are
        replaced step by step.

    Returns
    -------
    tuple of LadderStep
        Steps a-f.
    """
    base = ladder_base() if base is None else base
    kv_g, kv_p, kh_p, kh_g, c_g = 1.0e6, 3.3e6, 7.9e5, 1.0e5, 5.73e3
    mass = base.total_mass_kg
    steps_def = [
        (
            "a",
            "all stiffnesses rigid except kh_g = 0",
            {"kv_p": _INF, "kh_p": _INF, "kv_g": _INF, "kh_g": 0.0, "c_g": _INF},
            False,
            2,
            None,
            None,
        ),
        (
            "b",
            "kv_g = 1e6 N/m released",
            {"kv_g": kv_g},
            False,
            2,
            vertical_frequency_hz(kv_g, mass),
            119.7,
        ),
        (
            "c",
            "kv_p = 3.3e6 N/m released",
            {"kv_p": kv_p},
            False,
            2,
            vertical_frequency_hz(series_stiffness(kv_p, kv_g), mass),
            104.9,
        ),
        ("d", "kh_p = 7.9e5 N/m released", {"kh_p": kh_p}, False, 2, None, None),
        ("e", "kh_g = 1e5 N/m", {"kh_g": kh_g}, False, 0, None, None),
        ("f", "rotations added (C_g = 5.73e3 N m/rad)", {"c_g": c_g}, True, 0, None, None),
    ]
    steps = []
    config = base
    for key, text, changes, rotations, zeros, analytic, paper in steps_def:
        config = replace(config, **changes)
        steps.append(
            LadderStep(
                key,
                text,
                config,
                rotations,
                eigenmodes(config, rotations=rotations),
                zeros,
                analytic,
                paper,
            )
        )
    return tuple(steps)
