"""Test and reference records as checked arrays (Sect. 3.3).

:func:`check_streams` turns ObsPy Streams of components ``1``/``E``/``X``, ``2``/``N``/``Y``
and ``Z`` into (3, n) arrays, with errors that name the problem: gaps, missing or duplicated
components, mismatched rates, start times or lengths, dead channels, NaNs and clipping.
:func:`turn_horizontal` turns the horizontal components of such an array about the
vertical (the sign convention is :mod:`seislvl.frames`'s).
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import DataError, SeislvlDeprecationWarning
from seislvl.frames import rotation_about_vertical

__all__ = [
    "HORIZONTAL_CODES",
    "channel_component",
    "check_streams",
    "rotate_horizontal",
    "turn_horizontal",
]

#: Component codes of the first and the second horizontal axis (SEED: ``1``/``2`` for
#: sensors not aligned with north/east, ``E``/``N`` for aligned ones, ``X``/``Y``).
HORIZONTAL_CODES = (("1", "E", "X"), ("2", "N", "Y"))


def channel_component(trace: Any) -> str:
    """The component code of an ObsPy Trace: the last letter of its channel, upper case."""
    return trace.stats.channel[-1:].upper()


def _arrays(st: Any, label: str) -> tuple[NDArray, float, Any]:
    """(3, n) samples of components 1, 2, Z of one Stream, its rate and start time."""
    gaps = st.get_gaps()
    if gaps:
        g = gaps[0]
        raise DataError(
            f"{label} stream",
            f"{len(gaps)} gap(s), first {g[0]}.{g[1]}.{g[2]}.{g[3]} {g[4]} - {g[5]}",
            "continuous traces (split or merge)",
        )
    found = {}
    for tr in st:
        comp = channel_component(tr)
        key = "1" if comp in HORIZONTAL_CODES[0] else "2" if comp in HORIZONTAL_CODES[1] else comp
        if key in found:
            raise DataError(f"{label} component", comp, "one trace per component")
        found[key] = tr
    missing = [c for c in ("1", "2", "Z") if c not in found]
    if missing:
        hint = (
            " (raw U/V/W channels: rotate them with the inventory, --inventory FILE)"
            if {"U", "V", "W"} <= set(found)
            else ""
        )
        raise DataError(f"{label} components", sorted(found), "1/E, 2/N and Z" + hint)
    trs = [found[c] for c in ("1", "2", "Z")]
    rates = {float(tr.stats.sampling_rate) for tr in trs}
    starts = [tr.stats.starttime for tr in trs]
    lengths = {tr.stats.npts for tr in trs}
    if len(rates) > 1:
        raise DataError(f"{label} sampling rates", sorted(rates), "equal on all components")
    fs = rates.pop()
    if max(starts) - min(starts) > 0.5 / fs:
        raise DataError(f"{label} start times", [str(s) for s in starts], "within half a sample")
    if len(lengths) > 1:
        raise DataError(f"{label} lengths", sorted(lengths), "equal on all components")
    data = np.array([np.asarray(tr.data, dtype=float) for tr in trs])
    for tr, x in zip(trs, data, strict=True):
        sid = tr.id
        if not np.all(np.isfinite(x)):
            raise DataError(sid, "NaN or inf samples", "finite samples")
        if np.ptp(x) == 0:
            raise DataError(sid, "constant (dead) channel", "a live channel")
        extreme = np.abs(x).max()
        if np.count_nonzero(np.abs(x) == extreme) > max(3, 1e-3 * x.size):
            raise DataError(sid, f"clipped at {extreme:g}", "unclipped data")
    return data, fs, starts[0]


def check_streams(test: Any, reference: Any | None = None) -> tuple[NDArray, NDArray | None, float]:
    """Validate the Streams and return (test (3, n), reference (3, n) or None, rate).

    Components: ``1``/``E``/``X``, ``2``/``N``/``Y`` and ``Z``, one trace each.  The arrays
    are fresh copies of the samples (callers may scale them in place).

    Raises
    ------
    DataError
        Naming the problem: gaps (with their times; split the record or merge it first),
        missing/duplicate components, different sampling rates, start times or lengths,
        dead (constant) channels, NaNs, or clipped channels (more than 0.1 % of the
        samples at the channel's extreme value).
    """
    t, fs, t0 = _arrays(test, "test")
    if reference is None:
        return t, None, fs
    r, fs_r, r0 = _arrays(reference, "reference")
    if r.shape == t.shape and np.array_equal(r, t):
        raise DataError("reference", "identical to the test record", "a separate sensor")
    if fs_r != fs:
        raise DataError("sampling rates", (fs, fs_r), "the same for test and reference")
    if abs(r0 - t0) > 0.5 / fs:
        raise DataError("start times", (str(t0), str(r0)), "the same for test and reference")
    if r.shape != t.shape:
        raise DataError("lengths", (t.shape[1], r.shape[1]), "the same for test and reference")
    return t, r, fs


def turn_horizontal(data: NDArray, angle_deg: float, *, in_place: bool = False) -> NDArray:
    """Turn the horizontal vectors of (3, n) data anticlockwise by ``angle_deg`` about the
    vertical (an active rotation of the motion; the frame stays).

    It is the opposite of :func:`seislvl.frames.rotate_horizontal`, which gives the
    components in a turned frame (a passive rotation); hence its own name.

    This undoes a sensor turned by ``angle_deg``: the result is the motion in the frame the
    sensor would have had unturned.  The matrix is
    :func:`seislvl.frames.rotation_about_vertical`'s; the same as
    ``seislvl.frames.rotate_horizontal(data[:2], -angle_deg)``.

    Parameters
    ----------
    data
        (3, n) components 1, 2, Z (Z is left as it is).
    angle_deg
        Angle [deg], anticlockwise seen from above.
    in_place
        Overwrite ``data`` (one component of temporary memory instead of a copy of all
        three).

    Returns
    -------
    ndarray
        (3, n); ``data`` itself when ``in_place``.
    """
    m = rotation_about_vertical(angle_deg)
    out = data if in_place else data.copy()
    first = m[0, 0] * data[0] + m[0, 1] * data[1]
    out[1] = m[1, 0] * data[0] + m[1, 1] * data[1]
    out[0] = first
    return out


def rotate_horizontal(data: NDArray, angle_deg: float, *, in_place: bool = False) -> NDArray:
    """Deprecated name of :func:`turn_horizontal` (it read as
    :func:`seislvl.frames.rotate_horizontal`, which turns the frame, the opposite sense).

    .. deprecated:: 0.2
        Use :func:`turn_horizontal`; this name goes in the next release.

    Parameters
    ----------
    data, angle_deg, in_place
        As for :func:`turn_horizontal`.

    Returns
    -------
    ndarray
        As :func:`turn_horizontal`.
    """
    warnings.warn(
        "seislvl.records.rotate_horizontal is deprecated: use seislvl.records.turn_horizontal "
        "(the same operation; seislvl.frames.rotate_horizontal turns the frame instead)",
        SeislvlDeprecationWarning,
        stacklevel=2,
    )
    return turn_horizontal(data, angle_deg, in_place=in_place)
