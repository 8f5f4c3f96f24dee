"""A described instrument (:mod:`seislvl.model.instrument`) on a physical ground: its feet's
springs from the foot-impedance library, and its resonances with their Q from the
frequency-dependent impedances, as :mod:`seislvl.frequency.physical` and
:func:`seislvl.frequency.damped_modes.damped_modes` give them for the LVL.

The feet
--------
A description with its own :attr:`~seislvl.model.instrument.Instrument.foot` (the shipped
lander, geophone plate and field tripod) stands on that foot, not on the ground's
(:func:`ground_under`); one without stands on the ground's.  A foot is a point link to the
ground (its horizontal and vertical springs) with, where there is one, its tilt link to the
ground (the rocking spring): the tilt link whose name is
the point link's followed by a space and more (``"spike1 rocking"`` for ``"spike1"``), else
the only tilt link to the ground on the same body (the LVL's ``ground_tilt1`` on ``leg1``,
which also holds ``foot1``).  Feet are taken in the order of their point links.  Three feet
take the physical ground's three (:class:`~seislvl.ground.site.PhysicalGround` is per foot);
any other number take its one foot, which must then be the same under all three.  A tilt
link to the ground with a stiffness about z (torsion) is refused: the impedances used are
the vertical, horizontal and rocking ones (:func:`~seislvl.frequency.physical.feet_impedances`).

The equations
-------------
At each frequency the stiffness on the free coordinates ``z`` of the rigid links
(``q = N z``) is

    ``K(omega) = N^T K_s (1 + i/Q_s) N + sum_feet,c Z_c(omega) N^T B_c^T B_c N``,

``K_s`` the links not to the ground with the structural loss ``1/Q_s``
(:attr:`~seislvl.ground.site.PhysicalGround.structure_q`), and ``B_c`` the rows of the
foot's links along its channel ``c`` (vertical, horizontal, rocking) from the assembler.
The rows are told apart by assembling once with marker stiffnesses (1, 2 and 3).  Each mode
is the fixed point ``Re lambda(omega) = omega^2`` of
:func:`~seislvl.frequency.damped_modes.follow_damped_mode`, started from the undamped mode of
the feet's static springs, with ``Q = Re lambda / Im lambda`` and the damping budget of
:func:`~seislvl.frequency.damped_modes.damped_modes`.  On the described LVL this gives what
``damped_modes`` gives (tested), through the general assembler instead of Eqs. 1-13.  The
half-power check of ``damped_modes`` is not made here (``q_half_power`` is NaN).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError, SolverError
from seislvl.frequency.damped_follow import DampedModes, finish_modes, follow_modes
from seislvl.frequency.instrument_transfer import SINGULAR, ground_inputs, platform_operator
from seislvl.frequency.physical import feet_impedances
from seislvl.frequency.transfer import TransferFunction
from seislvl.ground.foundation import FootGeometry
from seislvl.ground.site import PhysicalGround
from seislvl.model import constrained_reduction
from seislvl.model.assembly import AssembledInstrument, assemble
from seislvl.model.instrument import GROUND, Instrument, PointLink, TiltLink
from seislvl.model.instrument_modes import instrument_modes

__all__ = [
    "InstrumentGroundSystem",
    "ground_under",
    "instrument_damped_modes",
    "instrument_feet",
    "instrument_ground_system",
    "instrument_on_ground",
    "instrument_response_on_ground",
    "with_feet",
]

#: The channels of a foot, in the order of :func:`~seislvl.frequency.physical.feet_impedances`.
_CHANNELS = ("vertical", "horizontal", "rocking")
#: Marker stiffnesses that tell a foot's rows apart (horizontal, vertical, rocking).
_MARK = {"horizontal": 1.0, "vertical": 2.0, "rocking": 3.0}


def instrument_feet(instrument: Instrument) -> tuple[tuple[str, str | None], ...]:
    """The feet (module docstring): per foot, its point link's name and its tilt link's
    (None without one).

    Raises
    ------
    ConfigError
        For a description without point links to the ground, a tilt link to the ground
        that belongs to no foot or to several, or one with torsion.
    """
    points = [k for k in instrument.links if isinstance(k, PointLink) and GROUND in (k.a, k.b)]
    tilts = [k for k in instrument.links if isinstance(k, TiltLink) and GROUND in (k.a, k.b)]
    if not points:
        raise ConfigError("instrument", instrument.name, "a description with point links to "
                          "the ground (its feet)")  # fmt: skip

    def body(link: PointLink | TiltLink) -> str:
        return link.b if link.a == GROUND else link.a

    owner: dict[str, str] = {}
    for t in tilts:
        if t.k_rz != 0:
            raise ConfigError(f"links.{t.name}.k_rz", t.k_rz, "0 on a physical ground (the "
                              "feet's torsion is not modelled)")  # fmt: skip
        named = [p.name for p in points if t.name.startswith(p.name + " ")]
        same = [p.name for p in points if body(p) == body(t)]
        found = named if named else same
        if len(found) != 1:
            raise ConfigError(f"links.{t.name}", t.name, "a tilt link to the ground named "
                              "after its foot's point link, or the only one on that foot's "
                              "body")  # fmt: skip
        if found[0] in owner:
            raise ConfigError(f"links.{t.name}", t.name, f"one tilt link per foot "
                              f"({found[0]} has {owner[found[0]]})")  # fmt: skip
        owner[found[0]] = t.name
    return tuple((p.name, owner.get(p.name)) for p in points)


def with_feet(ground: PhysicalGround, foot: FootGeometry) -> PhysicalGround:
    """``ground`` with ``foot`` under all three feet (its material and layer kept)."""
    return dataclasses.replace(ground, radius_m=(foot.radius_m,) * 3,
                               embedment_m=(foot.embedment_m,) * 3,
                               cone_length_m=(foot.cone_length_m,) * 3,
                               cone_diameter_m=(foot.cone_diameter_m,) * 3)  # fmt: skip


def ground_under(instrument: Instrument, ground: PhysicalGround) -> PhysicalGround:
    """``ground`` with the instrument's own feet (:attr:`~seislvl.model.instrument.
    Instrument.foot`) under all three, or ``ground`` as it is where it has none.

    Raises
    ------
    ConfigError
        For a foot the foot-impedance library does not take (naming its field).
    """
    f = instrument.foot
    if f is None:
        return ground
    foot = FootGeometry(f.radius_m, embedment_m=f.embedment_m, cone_length_m=f.cone_length_m,
                        cone_diameter_m=f.cone_diameter_m)  # fmt: skip
    return with_feet(ground, foot)


def _foot_of(ground: PhysicalGround, n_feet: int) -> list[int]:
    if n_feet == 3:
        return [0, 1, 2]
    if ground.feet_differ:
        raise ConfigError("ground", ground.describe(), "the same ground and foot under "
                          f"all three with {n_feet} feet (they may differ for three)")  # fmt: skip
    return [0] * n_feet


def _static(ground: PhysicalGround, feet: list[int]) -> list[dict[str, float]]:
    z, _, _, _ = feet_impedances(ground, np.zeros(1))
    return [{c: float(z[i, j, 0].real) for j, c in enumerate(_CHANNELS)} for i in feet]


def _replaced(instrument: Instrument, springs: list[dict[str, float]]) -> Instrument:
    """``instrument`` with each foot's links set to ``springs`` (per foot, by channel)."""
    feet = instrument_feet(instrument)
    links = list(instrument.links)
    where = {k.name: i for i, k in enumerate(links)}
    for (point, tilt), k in zip(feet, springs, strict=True):
        links[where[point]] = dataclasses.replace(links[where[point]], k_h=k["horizontal"],
                                                  k_v=k["vertical"])  # fmt: skip
        if tilt is not None:
            links[where[tilt]] = dataclasses.replace(links[where[tilt]], k_rx=k["rocking"],
                                                     k_ry=k["rocking"])  # fmt: skip
    return dataclasses.replace(instrument, links=tuple(links))


def instrument_on_ground(instrument: Instrument, ground: PhysicalGround) -> Instrument:
    """``instrument`` with each foot's springs the static impedances of ``ground``'s foot
    (module docstring): the spring model the physical ground reduces to at 0 Hz."""
    feet = instrument_feet(instrument)
    ground = ground_under(instrument, ground)
    return _replaced(instrument, _static(ground, _foot_of(ground, len(feet))))


@dataclass(frozen=True)
class InstrumentGroundSystem:
    """A described instrument's matrices on a physical ground, on the free coordinates.

    Attributes
    ----------
    instrument
        :func:`instrument_on_ground` of the description.
    basis
        ``N`` (n_dof, r) of the rigid links.
    m, ks
        ``N^T M N`` and ``N^T K_s (1 + i/Q_s) N`` (r, r).
    kg
        (n_feet, 3 [vertical, horizontal, rocking], r, r): the unit ground matrices of the
        instrument's feet.
    fg
        (n_feet, 3, r, n_in): their unit forcings by the inputs.
    which
        (n_feet,) the physical ground's foot under each of the instrument's.
    input_names
        The inputs (:func:`~seislvl.frequency.instrument_transfer.ground_inputs`).
    assembled
        The description assembled with marker stiffnesses (its ``m``, dof names, bodies).
    """

    instrument: Instrument
    basis: NDArray[np.float64]
    m: NDArray[np.float64]
    ks: NDArray[np.complex128]
    kg: NDArray[np.float64]
    fg: NDArray[np.float64]
    which: tuple[int, ...]
    input_names: tuple[str, ...]
    assembled: AssembledInstrument

    def feet(self, z: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """The physical ground's impedances ``z`` (3, 3, n_freq) under each of the
        instrument's feet: (n_feet, 3, n_freq)."""
        return z[list(self.which)]

    def stiffness(self, z: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """``K(omega)`` for the feet's impedances ``z`` (3, 3, n_freq): (n_freq, r, r)."""
        r, n = self.m.shape[0], 3 * len(self.which)
        k = self.feet(z).reshape(n, -1).T @ self.kg.reshape(n, r * r)
        return (k + self.ks.reshape(1, -1)).reshape(-1, r, r)

    def forcing(self, z: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """The right-hand side per unit input: (n_freq, r, n_in)."""
        return np.einsum("pcf,pcij->fij", self.feet(z), self.fg)


def instrument_ground_system(instrument: Instrument, ground: PhysicalGround,
                             inputs: str = "rigid") -> InstrumentGroundSystem:  # fmt: skip
    """Assemble :class:`InstrumentGroundSystem` (module docstring) for ``inputs``
    (``"rigid"`` or ``"feet"``, :func:`~seislvl.frequency.instrument_transfer.ground_inputs`),
    on ``ground`` under the instrument's own feet where it has them (:func:`ground_under`)."""
    feet = instrument_feet(instrument)
    ground = ground_under(instrument, ground)
    which = _foot_of(ground, len(feet))
    marked = assemble(_replaced(instrument, [dict(_MARK)] * len(feet)))
    on_ground = instrument_on_ground(instrument, ground)
    basis = constrained_reduction(marked.constraints).basis
    rows = marked.rows @ basis
    foot_of_link = {}
    for i, (point, tilt) in enumerate(feet):
        foot_of_link[point] = i
        if tilt is not None:
            foot_of_link[tilt] = i
    r = basis.shape[1]
    e_in, names = ground_inputs(marked, inputs)
    kg = np.zeros((len(feet), 3, r, r))
    fg = np.zeros((len(feet), 3, r, e_in.shape[1]))
    ks = np.zeros((r, r), dtype=complex)
    loss = 1.0 + (0.0 if ground.structure_q == math.inf else 1.0 / ground.structure_q) * 1j
    for row, e, w, name in zip(rows, e_in, marked.weights, marked.link_names, strict=True):
        if not (math.isfinite(w) and w != 0):
            continue
        if name in foot_of_link:
            foot, ch = foot_of_link[name], _CHANNELS.index(next(c for c, v in _MARK.items()
                                                                if v == w))  # fmt: skip
            kg[foot, ch] += np.outer(row, row)
            fg[foot, ch] -= np.outer(row, e)
        else:
            ks += w * loss * np.outer(row, row)
    return InstrumentGroundSystem(on_ground, basis, basis.T @ marked.m @ basis, ks, kg, fg,
                                  tuple(which), names, marked)  # fmt: skip


def instrument_response_on_ground(
    instrument: Instrument,
    ground: PhysicalGround,
    freq_hz: ArrayLike,
    *,
    platform: str = "platform",
    point_m: ArrayLike | None = None,
    inputs: str = "rigid",
) -> TransferFunction:
    """Ground x, y, z (or each foot's, ``inputs="feet"``) -> ``instrument``'s platform x, y,
    z, rx, ry, rz on ``ground``'s impedances, solved directly at each frequency (module
    docstring; outputs and inputs as
    :func:`~seislvl.frequency.instrument_transfer.instrument_response`).

    Raises
    ------
    ConfigError
        For feet the module cannot map, bad frequencies, platform or point.
    SolverError
        Where the dynamic matrix is singular (no loss at a resonance).
    """
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f) & (f >= 0)):
        raise ConfigError("freq_hz", "array", "finite frequencies >= 0 Hz")
    ground = ground_under(instrument, ground)
    system = instrument_ground_system(instrument, ground, inputs)
    op = platform_operator(system.assembled, platform, point_m) @ system.basis
    z_tot = feet_impedances(ground, f)[0]
    k = system.stiffness(z_tot)
    rhs = system.forcing(z_tot)
    out = np.empty((6, rhs.shape[2], f.size), dtype=complex)
    for i, fi in enumerate(f):
        lhs = k[i] - (2 * math.pi * fi) ** 2 * system.m
        s = np.linalg.svd(lhs, compute_uv=False)
        if not s[-1] > SINGULAR * s[0]:
            raise SolverError(f"the dynamic matrix is singular at {fi:g} Hz")
        out[:, :, i] = op @ np.linalg.solve(lhs, rhs[i])
    names = tuple(f"{platform} {c}" for c in ("x", "y", "z", "rx", "ry", "rz"))
    return TransferFunction(f, out, names, system.input_names)


def instrument_damped_modes(
    instrument: Instrument,
    ground: PhysicalGround,
    *,
    which: Literal["horizontal", "all"] = "horizontal",
    platform: str = "platform",
    tol: float = 1e-10,
    max_iter: int = 60,
) -> DampedModes:
    """The resonances of ``instrument`` on ``ground`` with their Q and damping budget
    (module docstring).

    Parameters
    ----------
    instrument : Instrument
        The description; its feet's springs are replaced by ``ground``'s impedances.
    ground : PhysicalGround
        The ground and the feet.
    which : {"horizontal", "all"}, keyword-only
        The horizontal pair of ``platform`` (default) or every mode.
    platform : str, keyword-only, default "platform"
        The body whose pair is followed and whose azimuth is given.
    tol, max_iter : keyword-only
        As :func:`~seislvl.frequency.damped_modes.damped_modes`.

    Returns
    -------
    DampedModes
        ``q_half_power`` NaN (not checked here).

    Raises
    ------
    ConfigError
        For feet the module cannot map (:func:`instrument_feet`), an unknown ``which``, a
        ``tol`` outside 1e-14 to 1e-3 or a ``platform`` without ``ux`` and ``uy``.
    SolverError
        If a mode's iteration does not converge.
    """
    if which not in ("horizontal", "all"):
        raise ConfigError("which", which, "'horizontal' or 'all'")
    if not (isinstance(tol, float | int) and 1e-14 <= tol <= 1e-3):
        raise ConfigError("tol", tol, "1e-14 to 1e-3")
    ground = ground_under(instrument, ground)
    system = instrument_ground_system(instrument, ground)
    undamped = instrument_modes(system.instrument)
    pair = undamped.horizontal_resonances(platform)
    targets = (list(pair.indices) if which == "horizontal"
               else [k for k, f in enumerate(undamped.frequencies_hz) if f > 0])  # fmt: skip
    flags: list[str] = [
        "Q from the complex eigenvalue alone: the half-power check is not "
        "made for a described instrument"
    ]
    if which == "horizontal" and (pair.ambiguous or pair.degenerate):
        flags.append(f"the undamped horizontal pair is flagged: {pair.reason}")
    horizontal = (undamped.dof_names.index(f"{platform} ux"),
                  undamped.dof_names.index(f"{platform} uy"))  # fmt: skip
    starts = [(float(undamped.frequencies_hz[k]),
               np.linalg.lstsq(system.basis, undamped.shapes[:, k], rcond=None)[0],
               f"{k + 1}: {undamped.dominant(k)[0]}") for k in targets]  # fmt: skip
    modes = follow_modes(system, ground, starts, horizontal, tol=tol, max_iter=max_iter,
                         flags=flags)  # fmt: skip
    return finish_modes(modes, ground, flags, checked=False)
