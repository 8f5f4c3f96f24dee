"""The LVL as an ObsPy response stage, put first in a channel's response (Sects. 5.2, 7).

The normalisation factor ``A0`` is positive and the stage gain carries the sign, as SEED
and StationXML readers expect (ObsPy evaluates ``|A0|``).
"""

from __future__ import annotations

import copy
import math
from typing import Any

from seislvl.errors import ConfigError
from seislvl.response.poles_zeros import LVLPolesZeros, zpk_response

__all__ = ["append_lvl_stage", "lvl_response_stage", "sensitivity_note"]


def lvl_response_stage(
    pz: LVLPolesZeros, *, stage_sequence_number: int = 1, normalization_frequency_hz: float = 1.0
) -> Any:
    """The LVL as an ObsPy ``PolesZerosResponseStage`` (M/S in, M/S out).

    The normalisation factor ``A0 = 1 / |prod(s - z) / prod(s - p)|`` at the normalisation
    frequency is positive; the stage gain ``k / A0`` carries the sign of ``k``, so that
    ``stage_gain * A0 * prod(s - z) / prod(s - p)`` equals ``H(s)`` as SciPy's ``freqs_zpk``
    (``k = A0 * stage_gain``) and ObsPy (which evaluates ``|A0|``) both compute it.  The
    normalisation frequency belongs in the flat band, below the resonances (Sect. 3).  Give
    it a realisation from :func:`minimal_poles_zeros`: far right-half-plane zeros of an
    unreduced one can turn the shape's sign at the normalisation frequency, and the stage
    gain then comes out as -1 for a channel of gain +1.

    Parameters
    ----------
    pz : LVLPolesZeros
        Poles and zeros [rad/s] and gain of the channel (:func:`minimal_poles_zeros`).
    stage_sequence_number : int, default 1
        Number of the stage in the response.
    normalization_frequency_hz : float, default 1.0
        Frequency of ``A0`` [Hz], in the flat band below the resonances.

    Returns
    -------
    obspy.core.inventory.response.PolesZerosResponseStage
        The stage (Laplace, rad/s).

    Raises
    ------
    ConfigError
        If the normalisation frequency is not a positive number.
    """
    from obspy.core.inventory.response import PolesZerosResponseStage

    if not (math.isfinite(normalization_frequency_hz) and normalization_frequency_hz > 0):
        raise ConfigError("normalization_frequency_hz", normalization_frequency_hz, "> 0")
    shape = zpk_response(pz.zeros, pz.poles, 1.0, normalization_frequency_hz)[0]
    a0 = float(1.0 / abs(shape))
    stage_gain = float(pz.gain / a0)
    return PolesZerosResponseStage(
        stage_sequence_number=stage_sequence_number,
        stage_gain=stage_gain,
        stage_gain_frequency=normalization_frequency_hz,
        input_units="M/S",
        output_units="M/S",
        pz_transfer_function_type="LAPLACE (RADIANS/SECOND)",
        normalization_frequency=normalization_frequency_hz,
        zeros=[complex(x) for x in pz.zeros],
        poles=[complex(x) for x in pz.poles],
        normalization_factor=a0,
        name="LVL",
        description=f"SEIS leveling system, {pz.q_text}",
        input_units_description="Ground velocity along the channel axis",
        output_units_description="Velocity at the sensor",
    )


def _same_epoch(a: Any, b: Any) -> bool:
    return a.start_date == b.start_date and a.end_date == b.end_date


def append_lvl_stage(inventory: Any, seed_id: str, stage: Any, *, epoch: Any = None) -> Any:
    """Copy of ``inventory`` with ``stage`` put first in the response of ``seed_id``.

    The other stages are renumbered and the overall sensitivity is recomputed, so the
    response reads ground velocity -> counts through the LVL.

    Parameters
    ----------
    inventory : obspy.Inventory
        The inventory holding the channel (left unchanged).
    seed_id : str
        ``NET.STA.LOC.CHA`` of the channel.
    stage : obspy.core.inventory.response.PolesZerosResponseStage
        From :func:`lvl_response_stage`.
    epoch : obspy.core.inventory.Channel, optional
        Only the epoch of the channel with this one's start and end dates (a file may hold
        several epochs of one channel, each with its own response); default every epoch.

    Returns
    -------
    obspy.Inventory
        The copy.

    Raises
    ------
    ConfigError
        If ``seed_id`` is not in the inventory.
    """
    inv = copy.deepcopy(inventory)
    net, sta, loc, cha = seed_id.split(".")
    chans = [
        c
        for n_ in inv.select(network=net, station=sta, location=loc, channel=cha)
        for s in n_
        for c in s
    ]
    if epoch is not None:
        chans = [c for c in chans if _same_epoch(c, epoch)]
    if not chans:
        raise ConfigError("seed_id", seed_id, "a channel of the inventory")
    # select() returns views on the same objects: modify them in place
    for ch in chans:
        resp = ch.response
        stages = [copy.deepcopy(stage), *resp.response_stages]
        for i, st in enumerate(stages, start=1):
            st.stage_sequence_number = i
        first = resp.response_stages[0] if resp.response_stages else None
        if first is not None:
            stages[0].output_units = first.input_units
            stages[0].input_units = first.input_units
        resp.response_stages = stages
        f = resp.instrument_sensitivity.frequency if resp.instrument_sensitivity else 1.0
        resp.recalculate_overall_sensitivity(f)
    return inv


def sensitivity_note(original: Any, inventory: Any, seed_id: str, *, epoch: Any = None) -> str:
    """How the overall sensitivity written with the LVL stage compares with the channel's
    stated one: ObsPy recomputes it from the stages, which can differ from the stated value
    when the original stages do not multiply to it (InSight's EHU RESP: +0.175 %).

    Parameters
    ----------
    original : obspy.core.inventory.response.Response
        The channel's response as read.
    inventory : obspy.Inventory
        The inventory with the LVL stage (:func:`append_lvl_stage`).
    seed_id : str
        ``NET.STA.LOC.CHA`` of the channel.
    epoch : obspy.core.inventory.Channel, optional
        The epoch that carries the stage (default the first of ``seed_id``).

    Returns
    -------
    str
        One line: the written and the stated sensitivity and their relative difference,
        with that of the original stages alone.
    """
    stated = original.instrument_sensitivity
    net, sta, loc, cha = seed_id.split(".")
    chans = [
        c
        for n_ in inventory.select(network=net, station=sta, location=loc, channel=cha)
        for s in n_
        for c in s
        if epoch is None or _same_epoch(c, epoch)
    ]
    written = chans[0].response.instrument_sensitivity
    if stated is None or written is None or not stated.value:
        return "overall sensitivity: not stated in the original"
    own = copy.deepcopy(original)
    own.recalculate_overall_sensitivity(stated.frequency)
    moved = round(100 * (written.value / stated.value - 1), 3) + 0.0  # no "-0.000"
    alone = round(100 * (own.instrument_sensitivity.value / stated.value - 1), 3) + 0.0
    return (
        f"overall sensitivity {written.value:.6g} at {written.frequency:g} Hz, recomputed from "
        f"the stages: {moved:+.3f} % from the stated {stated.value:.6g} (the original stages "
        f"alone: {alone:+.3f} %)"
    )
