"""Sensors on a described instrument: the outputs of :func:`seislvl.frequency.outputs.
selected_response` (a sensor layout, one sensor, a point) for any instrument of
:mod:`seislvl.model.instrument`, from its platform's motion
(:func:`~seislvl.frequency.instrument_transfer.instrument_response`).

A layout's positions are taken, as for the LVL, from the instrument's centre of gravity
(the LVL's assembly CoG), on the body named ``platform``; each sensor reads the transfer
matrix of Eq. 22 with the VBB terms of Eq. 31
(:func:`~seislvl.frequency.sensors.transfer_matrix_parts`) times the platform's translation
at the centre of gravity and its rotations, on the feet's springs and ``q`` or on a physical
ground's impedances, from rigid ground translation or one foot's.  On the described LVL every
output is :func:`~seislvl.frequency.outputs.selected_response`'s (tested).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError
from seislvl.frequency.instrument_ground import instrument_response_on_ground
from seislvl.frequency.instrument_transfer import centre_of_gravity, instrument_response
from seislvl.frequency.layout import SensorLayout, default_layout
from seislvl.frequency.outputs import output_kind
from seislvl.frequency.sensors import transfer_matrix_parts
from seislvl.frequency.transfer import TransferFunction
from seislvl.ground.site import PhysicalGround
from seislvl.model.instrument import GROUND, Instrument, PointLink

__all__ = ["instrument_output"]


def instrument_output(
    instrument: Instrument,
    freq_hz: ArrayLike,
    *,
    output: str | Sequence[float] = "platform",
    layout: SensorLayout | None = None,
    q: float = math.inf,
    platform: str = "platform",
    ground: PhysicalGround | None = None,
    input: str = "rigid",
) -> TransferFunction:
    """Ground x, y, z -> the chosen output of ``instrument`` (module docstring).

    Parameters
    ----------
    instrument : Instrument
        The description.
    freq_hz : array_like of float
        Frequencies [Hz]; > 0 where the layout's VBBs carry the gravity term of Eq. 31.
    output : str or sequence of float, keyword-only, default "platform"
        ``"platform"`` (its translation at the centre of gravity and rotations),
        ``"sensors"`` (every sensor of ``layout``), a sensor's name, or a point ``x,y,z``
        [m] from the centre of gravity (outputs ``point x/y/z``).
    layout : SensorLayout, keyword-only, optional
        The sensors (default :func:`~seislvl.frequency.layout.default_layout`).
    q : float, keyword-only, default inf
        The ground's quality factor (:func:`instrument_response`).
    platform : str, keyword-only, default "platform"
        The body that carries the sensors.
    ground : PhysicalGround, keyword-only, optional
        A physical ground for the feet, in place of their springs and ``q``
        (:func:`~seislvl.frequency.instrument_ground.instrument_response_on_ground`).
    input : str, keyword-only, default "rigid"
        ``"rigid"`` (inputs ``ground x/y/z``) or ``"footN"`` (inputs ``footN x/y/z``: that
        foot moves, the others stay; the feet are the point links to the ground, in order).

    Returns
    -------
    TransferFunction
        (n_out, 3, n_freq).

    Raises
    ------
    ConfigError
        For an unknown output or input, or 0 Hz with the VBB gravity term.
    SolverError
        At an undamped resonance.
    """
    layout = default_layout() if layout is None else layout
    kind = output_kind(output, layout.names)
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))

    n_feet = sum(1 for k in instrument.links
                 if isinstance(k, PointLink) and GROUND in (k.a, k.b))  # fmt: skip
    feet = [f"foot{j + 1}" for j in range(n_feet)]
    if input != "rigid" and input not in feet:
        raise ConfigError("input", input, f"rigid or one of {', '.join(feet)}")
    inputs = "rigid" if input == "rigid" else "feet"

    def respond(point: NDArray | None) -> TransferFunction:
        try:
            if ground is None:
                tf = instrument_response(instrument, f, q=q, platform=platform,
                                         point_m=point, inputs=inputs)  # fmt: skip
            else:
                tf = instrument_response_on_ground(instrument, ground, f, platform=platform,
                                                   point_m=point, inputs=inputs)  # fmt: skip
        except ConfigError as exc:
            if exc.field != "inputs":
                raise
            raise ConfigError("input", input, exc.allowed) from None
        if inputs == "rigid":
            return tf
        keep = [i for i, name in enumerate(tf.input_names) if name.startswith(input + " ")]
        return TransferFunction(tf.freq_hz, tf.values[:, keep], tf.output_names,
                                tuple(tf.input_names[i] for i in keep))  # fmt: skip

    if kind == "platform":
        return respond(None)
    cog = centre_of_gravity(instrument)
    if kind == "point":
        parts = output.split(",") if isinstance(output, str) else list(output)
        offset = np.array([float(x) for x in parts])
        if not np.all(np.isfinite(offset)):
            raise ConfigError("output", output, "x,y,z: three finite coordinates [m] from the "
                              "centre of gravity")  # fmt: skip
        tf = respond(cog + offset)
        return TransferFunction(f, tf.values[:3], tuple(f"point {c}" for c in "xyz"),
                                tf.input_names)  # fmt: skip
    t0, t2 = transfer_matrix_parts(layout)
    if np.any(t2) and np.any(f == 0):
        raise ConfigError("freq_hz", 0.0, "> 0 with the VBB gravity term")
    tf = respond(cog)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv_w2 = np.where(f > 0, 1.0 / (2 * math.pi * np.where(f > 0, f, 1.0)) ** 2, 0.0)
    values = np.einsum("kj,jif->kif", t0, tf.values)
    values += np.einsum("kj,jif->kif", t2, tf.values) * inv_w2
    names = layout.names
    if kind == "sensor":
        k = names.index(str(output))
        values, names = values[k : k + 1], (str(output),)
    return TransferFunction(f, values, tuple(names), tf.input_names)
