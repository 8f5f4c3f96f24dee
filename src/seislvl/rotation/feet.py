"""Rotation from the three feet (Sect. 5.2, Eq. 21).

* :func:`rotation_from_feet`: the transverse rotation rate by finite differences of the
  vertical ground velocity between the feet (Eq. 21; a plane fitted through the three feet),
  optionally corrected for the 1/sqrt(r) geometric spreading across the tripod, and the
  vertical velocity as the mean of the feet.
* :func:`rotation_from_feet_obspy` computes the same with ObsPy's ``array_rotation_strain``
  (Spudich et al.) for a cross-check.
* :func:`transverse_axis`: the axis about which a Rayleigh wave rotates the ground.

Sign conventions: the rotation-rate vector is ``(dv_z/dy, -dv_z/dx, 0)`` (free surface), and
the transverse axis is ``z x p`` with ``p`` the propagation direction, so that for a plane
Rayleigh wave the transverse rotation rate equals ``+a_z / c`` (Eq. 20).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.dsp import derivative
from seislvl.errors import ConfigError
from seislvl.frames import rotation_about_vertical
from seislvl.rotation.hp3 import HP3Record

__all__ = ["FeetRotation", "rotation_from_feet", "rotation_from_feet_obspy", "transverse_axis"]


def _rms(x: NDArray) -> list[float]:
    return np.sqrt(np.mean(np.square(x), axis=-1)).tolist()


@dataclass(frozen=True)
class FeetRotation:
    """Rotation and translation at the LVL centre from the three feet (Eq. 21).

    Attributes
    ----------
    fs_hz
        Sampling rate [Hz].
    vertical_velocity, vertical_acceleration
        Mean of the feet, (n,) [m/s, m/s^2].
    rotation_rate
        (3, n) ``(dv_z/dy, -dv_z/dx, (dv_y/dx - dv_x/dy) / 2)`` [rad/s]: the two tilts from
        the vertical motion (free surface) and the rotation about the vertical from the
        horizontal motion.
    transverse_rate
        (n,) rotation rate about the transverse axis ``z x p`` [rad/s] (Eq. 21).
    """

    fs_hz: float
    vertical_velocity: NDArray[np.float64]
    vertical_acceleration: NDArray[np.float64]
    rotation_rate: NDArray[np.float64]
    transverse_rate: NDArray[np.float64]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (RMS values, no traces)."""
        return {
            "fs_hz": float(self.fs_hz),
            "samples": int(self.transverse_rate.size),
            "rms_rotation_rate_rad_s": _rms(self.rotation_rate),
            "rms_transverse_rate_rad_s": float(_rms(self.transverse_rate)),
            "rms_vertical_acceleration_m_s2": float(_rms(self.vertical_acceleration)),
        }

    def format_text(self) -> str:
        """One line per quantity: the RMS rotation rates and vertical acceleration."""
        d = self.to_dict()
        x, y, z = d["rms_rotation_rate_rad_s"]
        return "\n".join(
            [
                f"rotation from the feet (Eq. 21): {d['samples']} samples at {self.fs_hz:g} sps",
                f"  RMS rotation rate about X / Y / Z: {x:.3g} / {y:.3g} / {z:.3g} rad/s",
                f"  RMS transverse rotation rate: {d['rms_transverse_rate_rad_s']:.3g} rad/s",
                f"  RMS vertical acceleration: {d['rms_vertical_acceleration_m_s2']:.3g} m/s^2",
            ]
        )

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """The three rotation rates against time
        (:func:`seislvl.plotting.plot_time_series`); returns the Plot."""
        from seislvl.plotting import plot_time_series

        return plot_time_series(
            self.rotation_rate,
            self.fs_hz,
            labels=("about X", "about Y", "about Z"),
            ylabel="rotation rate [rad/s]",
            title="rotation from the feet (Eq. 21)",
            ax=ax,
        )


def transverse_axis(record: HP3Record) -> NDArray[np.float64]:
    """Unit transverse axis ``z x p`` of a record (``p`` from the source to the centre).

    It is the second axis of the frame turned to the propagation azimuth
    (:func:`seislvl.frames.rotation_about_vertical`).

    Raises
    ------
    ConfigError
        If the source lies at the LVL centre (no propagation direction).
    """
    if not np.linalg.norm(record.source_xy) > 0:
        raise ConfigError("source_xy", record.source_xy.tolist(), "a source off the LVL centre")
    return rotation_about_vertical(record.propagation_azimuth_deg)[:, 1]


def _feet_plane(feet_xy: NDArray) -> NDArray:
    """(3, 3) rows ``(1, x_i, y_i)``: a plane through the feet, value and gradient.

    Raises
    ------
    ConfigError
        If the three feet are collinear.
    """
    a = np.column_stack([np.ones(3), feet_xy])
    if not abs(np.linalg.det(a)) > 1e-9 * max(1.0, float(np.abs(a).max()) ** 2):
        raise ConfigError("feet_xy", np.asarray(feet_xy).tolist(), "three feet not on one line")
    return a


def rotation_from_feet(record: HP3Record, *, geometric_correction: bool = True) -> FeetRotation:
    """Compute the transverse rotation rate by finite differences between the feet (Eq. 21).

    ``geometric_correction`` scales each foot's vertical velocity by ``sqrt(r_i / r_0)`` (the
    paper's correction of the 1/sqrt(d) spreading, ``r_0`` the source-centre distance) before
    the differences, so that the gradient is the phase gradient.  The rotation about the
    vertical comes from a plane fitted through the feet's horizontal velocities, without that
    correction (Love-type motion; it equals ObsPy's ``array_rotation_strain`` ``ts_w3``).

    Parameters
    ----------
    record : HP3Record
        Ground displacement at the three feet [m] with their positions and the source's
        (e.g. :func:`~seislvl.rotation.hp3_wavefield`).
    geometric_correction : bool, default True
        Correct the vertical velocities for the spreading before the differences.

    Returns
    -------
    FeetRotation
        The rotation rate (3, n) [rad/s], its transverse component (n,) [rad/s] and the
        mean vertical velocity [m/s] and acceleration [m/s^2] of the feet.

    Raises
    ------
    ConfigError
        If the three feet are collinear, or the source lies at the LVL centre (no transverse
        axis).

    Notes
    -----
    Eq. 21, ``Omega_eta = dv_z/dx ~ Delta v_z / Delta x``, as the gradient of a plane through
    the three feet, with the vertical velocity the mean of the feet (Sect. 5.2); for a plane
    Rayleigh wave the transverse rate is ``a_z / c`` (Eq. 20).

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    The Fig. 24 wavefield at 150 m/s: acceleration over rotation rate is close to 150 m/s.

    >>> from seislvl.rotation import hp3_wavefield, rotation_from_feet
    >>> rot = rotation_from_feet(hp3_wavefield())
    >>> rate, acc = rot.transverse_rate, rot.vertical_acceleration
    >>> round(float(1 / ((rate @ acc) / (acc @ acc))))  # [m/s]
    154
    """
    fs = record.fs_hz
    a = _feet_plane(record.feet_xy)
    v = derivative(record.displacement, fs)  # (3 feet, 3 comps, n)
    vz = v[:, 2]
    if geometric_correction:
        r = np.linalg.norm(record.feet_xy - record.source_xy, axis=1)
        vz = vz * np.sqrt(r / np.linalg.norm(record.source_xy))[:, None]
    coef = np.linalg.solve(a, vz)  # rows: value at centre, d/dx, d/dy
    gx = np.linalg.solve(a, v[:, 0])  # v_x: centre, d/dx, d/dy
    gy = np.linalg.solve(a, v[:, 1])
    rot = np.array([coef[2], -coef[1], 0.5 * (gy[1] - gx[2])])
    v_mean = v[:, 2].mean(axis=0)
    return FeetRotation(fs, v_mean, derivative(v_mean, fs), rot, transverse_axis(record) @ rot)


def rotation_from_feet_obspy(record: HP3Record, *, vp_over_vs: float = 2.0) -> NDArray[np.float64]:
    """Rotation rate (3, n) from ObsPy's ``array_rotation_strain`` on the three feet.

    Velocities go in, rotation rates come out; the free-surface condition uses the given
    Vp/Vs.  A cross-check of :func:`rotation_from_feet` (without the geometric correction).

    Raises
    ------
    ConfigError
        For a non-positive or non-finite ``vp_over_vs``.
    """
    from obspy.signal.array_analysis import array_rotation_strain

    if not (math.isfinite(vp_over_vs) and vp_over_vs > 0):
        raise ConfigError("vp_over_vs", vp_over_vs, "> 0 and finite")
    v = derivative(record.displacement, record.fs_hz)  # (3 feet, 3 comps, n)
    coords = np.column_stack([record.feet_xy, np.zeros(3)])
    out = array_rotation_strain(
        np.arange(3), v[:, 0].T, v[:, 1].T, v[:, 2].T, vp_over_vs, 1.0, coords, 1e-12
    )
    return np.array([out["ts_w1"], out["ts_w2"], out["ts_w3"]])
