"""Transfer functions of a described instrument (:mod:`seislvl.model.instrument`): rigid
ground translation -> the platform's motion, from the general assembler's matrices.

Each link's relative displacement is ``B q + E u`` for a rigid ground translation ``u``
(:attr:`~seislvl.model.assembly.AssembledInstrument.ground_rows`), so with ``W`` the links'
stiffnesses, the ones that carry the ground's loss scaled by ``(1 + i/Q)`` (Sect. 4.1's
hysteretic loss), the equations of motion are

    ``(B^T W B - omega^2 M) q = -B^T W E u``,

and the rigid links are constraints ``B_r q = -E_r u``, solved on their null space
(:func:`seislvl.model.constrained_reduction`).  The outputs are the translation of a point
of the platform (default: the instrument's centre of gravity, the LVL's assembly CoG) and
the platform's rotations, as :func:`seislvl.frequency.transfer.frequency_response` gives them
for the LVL (Eq. 14), which this reproduces for the described LVL.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError, SolverError
from seislvl.frequency.transfer import TransferFunction, input_names
from seislvl.model import Q_MIN, constrained_reduction
from seislvl.model.assembly import AssembledInstrument, assemble
from seislvl.model.instrument import DOFS, GROUND, Instrument, PointLink

__all__ = [
    "SINGULAR",
    "centre_of_gravity",
    "ground_inputs",
    "instrument_response",
    "platform_operator",
]

#: Smallest ratio of the reduced dynamic matrix's singular values below which a frequency is
#: an undamped resonance (the solve would return round-off).
SINGULAR = 1e-13


def platform_operator(a: AssembledInstrument, platform: str = "platform",
                      point_m: ArrayLike | None = None) -> NDArray[np.float64]:  # fmt: skip
    """(6, n_dof): the translation of ``point_m`` (default the centre of gravity) carried by
    ``platform``, and its rotations.

    Raises
    ------
    ConfigError
        For a ``platform`` that is not a body, or a point that is not 3 finite numbers.
    """
    if platform not in [b.name for b in a.instrument.bodies]:
        raise ConfigError("platform", platform, "the body whose motion is the output, one of "
                          f"{[b.name for b in a.instrument.bodies]}")  # fmt: skip
    if point_m is None:
        point = centre_of_gravity(a.instrument)
    else:
        point = np.asarray(point_m, dtype=float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise ConfigError("point_m", point_m, "3 finite coordinates [m]")
    body = a.instrument.body(platform)
    start = a.dof_names.index(f"{platform} {body.dofs[0]}")
    op = np.zeros((6, a.m.shape[0]))
    r = point - np.asarray(body.cg_m)
    for j, dof in enumerate(body.dofs):
        k = DOFS.index(dof)
        col = np.eye(3)[k] if k < 3 else np.cross(np.eye(3)[k - 3], r)
        op[:3, start + j] = col
        if k >= 3:
            op[k, start + j] = 1.0
    return op


def centre_of_gravity(instrument: Instrument) -> NDArray[np.float64]:
    """The instrument's centre of gravity [m] (the LVL's assembly CoG), in its frame."""
    masses = np.array([b.mass_kg for b in instrument.bodies])
    return masses @ np.array([b.cg_m for b in instrument.bodies]) / masses.sum()


def ground_inputs(
    a: AssembledInstrument, inputs: str = "rigid"
) -> tuple[NDArray[np.float64], tuple[str, ...]]:
    """How each link row moves with the inputs: ``"rigid"``, the ground's x, y, z under
    every foot (``a.ground_rows``), or ``"feet"``, each foot's x, y, z (``foot1 x`` ...: the
    point links to the ground, in their order); (n_rows, n_in) and the inputs' names.

    Raises
    ------
    ConfigError
        For another ``inputs``.
    """
    if inputs == "rigid":
        return a.ground_rows, input_names("rigid")
    if inputs != "feet":
        raise ConfigError("inputs", inputs, "'rigid' or 'feet'")
    feet = [k.name for k in a.instrument.links
            if isinstance(k, PointLink) and GROUND in (k.a, k.b)]  # fmt: skip
    e = np.zeros((a.rows.shape[0], 3 * len(feet)))
    names = np.array(a.link_names)
    for j, name in enumerate(feet):
        mine = names == name
        e[mine, 3 * j : 3 * j + 3] = a.ground_rows[mine]
    return e, tuple(f"foot{j + 1} {c}" for j in range(len(feet)) for c in "xyz")


def instrument_response(
    instrument: Instrument | AssembledInstrument,
    freq_hz: ArrayLike,
    *,
    q: float = math.inf,
    platform: str = "platform",
    point_m: ArrayLike | None = None,
    inputs: str = "rigid",
) -> TransferFunction:
    """The transfer function ground x, y, z -> platform x, y, z, rx, ry, rz (module
    docstring).

    Parameters
    ----------
    instrument : Instrument or AssembledInstrument
        The description (assembled here) or its matrices.
    freq_hz : array_like of float
        Frequencies [Hz], >= 0.
    q : float, keyword-only, default inf
        The ground's quality factor (the links with ``ground_loss`` scaled by ``1 + i/Q``),
        at least :data:`seislvl.model.Q_MIN`.
    platform : str, keyword-only, default "platform"
        The body whose motion is the output.
    point_m : array_like of float, keyword-only, optional
        The point whose translation is output [m]; default the instrument's centre of
        gravity.
    inputs : {"rigid", "feet"}, keyword-only, default "rigid"
        The ground's x, y, z under every foot, or each foot's (:func:`ground_inputs`).

    Returns
    -------
    TransferFunction
        ``values`` (6, n_in, n_freq) [m/m, rad/m]; outputs ``"<platform> x"`` ...
        ``"<platform> rz"``.

    Raises
    ------
    ConfigError
        For invalid frequencies, Q, platform or point, or inputs that rigid links to the
        ground cannot follow (two rigid feet moving apart).
    SolverError
        At an undamped resonance (``K - omega^2 M`` singular).
    """
    a = instrument if isinstance(instrument, AssembledInstrument) else assemble(instrument)
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f) & (f >= 0)):
        raise ConfigError("freq_hz", "array", "finite frequencies >= 0 Hz")
    if isinstance(q, bool) or not (isinstance(q, int | float) and q >= Q_MIN):
        raise ConfigError("q", q, f">= {Q_MIN:g} (inf: no loss)")
    op = platform_operator(a, platform, point_m)
    loss = 1.0 + (0.0 if math.isinf(q) else 1.0 / q) * 1j
    finite = np.isfinite(a.weights)
    w = np.where(a.ground_loss, loss, 1.0) * np.where(finite, a.weights, 0.0)
    k = (a.rows.T * w) @ a.rows
    e, in_names = ground_inputs(a, inputs)
    force = -(a.rows.T * w) @ e  # (n_dof, n_in)
    red = constrained_reduction(a.rows[~finite], -e[~finite])
    n, p = red.basis, red.particular
    miss = a.rows[~finite] @ p + e[~finite]  # the rigid links' stretch the inputs ask for
    if miss.size and np.max(np.abs(miss)) > 1e-9 * max(1.0, float(np.max(np.abs(e)))):
        raise ConfigError("inputs", inputs, "inputs the rigid links can follow (rigid links "
                          "to the ground at feet that move apart would have to stretch: give "
                          "them a finite stiffness, or move the ground rigidly)")  # fmt: skip
    names = tuple(f"{platform} {c}" for c in ("x", "y", "z", "rx", "ry", "rz"))
    out = np.empty((6, e.shape[1], f.size), dtype=complex)
    if n.shape[1] == 0:  # every motion held by rigid links: it moves with the ground
        out[:] = (op @ p)[:, :, None]
        return TransferFunction(f, out, names, in_names)
    for i, fi in enumerate(f):
        dyn = k - (2 * math.pi * fi) ** 2 * a.m
        lhs = n.T @ dyn @ n
        rhs = n.T @ (force - dyn @ p)
        s = np.linalg.svd(lhs, compute_uv=False)
        if not s[-1] > SINGULAR * s[0]:
            raise SolverError(f"K - omega^2 M is singular at {fi:g} Hz (an undamped "
                              "resonance): give the ground a finite Q") from None  # fmt: skip
        z = np.linalg.solve(lhs, rhs)
        out[:, :, i] = op @ (p + n @ z)
    return TransferFunction(f, out, names, in_names)
