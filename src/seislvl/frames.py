"""Rotations of horizontal frames about the vertical: the one helper for them.

Every turn of a sensor, a record or a mode shape about the vertical axis goes through
:func:`rotation_about_vertical` (SciPy's :class:`~scipy.spatial.transform.Rotation`), so that
the sign convention is stated once: a positive angle turns the frame anticlockwise seen from
above, from +X towards +Y.  :func:`rotate_horizontal` gives the components of a horizontal
vector (or of records, time on the last axis) in a frame turned by the angle: a sensor
turned by ``a`` reads ``(c x + s y, -s x + c y)``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from seislvl.errors import ConfigError

__all__ = ["rotate_horizontal", "rotation_about_vertical"]


def rotation_about_vertical(angle_deg: float) -> NDArray[np.float64]:
    """(3, 3) matrix turning vectors anticlockwise about +Z by ``angle_deg``.

    Raises
    ------
    ConfigError
        For a non-finite angle.
    """
    if not math.isfinite(angle_deg):
        raise ConfigError("angle_deg", angle_deg, "a finite angle [deg]")
    return Rotation.from_euler("z", angle_deg, degrees=True).as_matrix()


def rotate_horizontal(xy: ArrayLike, angle_deg: float) -> NDArray[np.float64]:
    """Components of horizontal vectors in a frame turned anticlockwise by ``angle_deg``.

    Parameters
    ----------
    xy
        (2, ...) the X and Y components (records: (2, n)).
    angle_deg
        Angle of the new frame's first axis from +X, anticlockwise [deg].

    Returns
    -------
    ndarray
        (2, ...) the components along the turned axes (the inverse of turning the vectors).
    """
    v = np.asarray(xy, dtype=float)
    if v.shape[:1] != (2,):
        raise ConfigError("xy", v.shape, "(2, ...): X and Y components")
    m = rotation_about_vertical(angle_deg)[:2, :2]
    return np.tensordot(m.T, v, axes=1)
