"""The ground's rigid-body motion under the tripod, from the platform's (Sect. 5.2, Eq. 14).

Eq. 20 holds for the ground: ``rotation rate = vertical acceleration / c`` for a plane
Rayleigh wave.  The six sensors measure the platform (Eq. 22), which follows the ground only
well below the LVL resonances: at the paper's ``kv_g = 1e6 N/m`` the fig13 assembly rocks at
42.5/44.7 Hz, so in the 30-40 Hz band of Fig. 23 the platform rotates about 2.5 times as much
as the ground and Eq. 20 on platform quantities gives 61 m/s for a 150 m/s wave.  The paper's
platform quantities are kept as they are (:mod:`seislvl.rotation.six_sensors`); this module
removes the LVL's mechanical response, which the model knows, so that Eq. 20 sees the ground.

A rigid motion of the ground surface under the tripod, translation ``a`` and rotation
``alpha`` about the tripod centre, moves foot ``i`` at ``r_i`` (in the ground plane) by
``a + alpha x r_i``: :func:`rigid_feet_operator` is that (9, 6) map, and
``H_rigid = H_feet . G`` (:func:`platform_rigid_response`) the platform's response to it.
:func:`ground_motion_from_platform` solves ``H_rigid`` frequency by frequency.  The ground
under three feet also strains; with three equal feet the platform does not respond to the
strain part (it is orthogonal to every rigid motion), so the result equals the plane fit of
Eq. 21 through the feet (tested).  Near a resonance of the assembly that the damping
``config.q`` does not hold, ``H_rigid`` is ill-conditioned: bins with a condition number above
``max_condition`` are left out and reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.dsp import fft_apply
from seislvl.errors import ConfigError
from seislvl.frequency import TransferFunction, frequency_response
from seislvl.model import LVLConfig, leg_axis_xy

__all__ = [
    "GROUND_NAMES",
    "MAX_CONDITION",
    "GroundMotion",
    "ground_motion_from_platform",
    "platform_rigid_response",
    "rigid_feet_operator",
    "solve_rigid",
]

#: Names of the six rigid-body ground quantities (translations, then rotations about the
#: tripod centre).
GROUND_NAMES = ("ground x", "ground y", "ground z", "ground rx", "ground ry", "ground rz")

#: Bins where the platform's response to rigid ground motion has a larger condition number
#: are not inverted: the inverse would amplify the sensor errors that much.  At 1e3 the fig13
#: assembly keeps every bin up to 50 Hz (largest 22, at its 42.5 Hz rocking mode).
MAX_CONDITION = 1.0e3


def rigid_feet_operator(feet_xy: ArrayLike) -> NDArray[np.float64]:
    """Feet motion (9: foot 1 x, y, z, foot 2 ...) from rigid ground motion (6), ``G``.

    Parameters
    ----------
    feet_xy
        (3, 2) foot positions relative to the tripod centre [m], in the ground plane.

    Returns
    -------
    ndarray
        (9, 6): ``u_i = a + alpha x r_i`` with ``r_i = (x_i, y_i, 0)``.

    Raises
    ------
    ConfigError
        For a shape other than (3, 2), non-finite positions or collinear feet.
    """
    xy = np.asarray(feet_xy, dtype=float)
    if xy.shape != (3, 2) or not np.all(np.isfinite(xy)):
        raise ConfigError("feet_xy", np.shape(xy), "(3, 2) finite positions [m]")
    a = np.column_stack([np.ones(3), xy])
    if not abs(np.linalg.det(a)) > 1e-9 * max(1.0, float(np.abs(a).max()) ** 2):
        raise ConfigError("feet_xy", xy.tolist(), "three feet not on one line")
    g = np.zeros((9, 6))
    for i, (x, y) in enumerate(xy):
        g[3 * i : 3 * i + 3, :3] = np.eye(3)
        # alpha x r for r = (x, y, 0): (-alpha_z y, alpha_z x, alpha_x y - alpha_y x)
        g[3 * i : 3 * i + 3, 3:] = [[0.0, 0.0, -y], [0.0, 0.0, x], [y, -x, 0.0]]
    return g


def platform_rigid_response(
    config: LVLConfig, freq_hz: ArrayLike, *, feet_xy: ArrayLike | None = None
) -> TransferFunction:
    """Platform motion (Eq. 14, 6 outputs) per rigid ground motion (6 inputs).

    Parameters
    ----------
    config
        The LVL configuration.
    freq_hz
        Frequencies [Hz], >= 0.
    feet_xy
        (3, 2) foot positions [m]; default the leg axes on ``config.leg_circle_radius_m``.

    Returns
    -------
    TransferFunction
        ``values`` (6, 6, n_freq); inputs :data:`GROUND_NAMES` (rotations in rad per rad).
    """
    xy = leg_axis_xy(config.leg_circle_radius_m) if feet_xy is None else feet_xy
    h = frequency_response(config, freq_hz, inputs="feet")
    values = np.einsum("oif,ij->ojf", h.values, rigid_feet_operator(xy))
    return TransferFunction(h.freq_hz, values, h.output_names, GROUND_NAMES)


@dataclass(frozen=True)
class GroundMotion:
    """Rigid-body ground motion under the tripod, recovered from the platform's.

    Attributes
    ----------
    fs_hz
        Sampling rate [Hz].
    acceleration
        (3, n) ground acceleration at the tripod centre [m/s^2].
    rotation_rate
        (3, n) ground rotation rate [rad/s].
    max_condition
        Largest condition number of ``H_rigid`` among the bins that were inverted.
    excluded_hz
        Frequencies of the bins left out (condition number above the limit), (k,).
    """

    fs_hz: float
    acceleration: NDArray[np.float64]
    rotation_rate: NDArray[np.float64]
    max_condition: float
    excluded_hz: NDArray[np.float64]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (no traces; a largest condition number without any bin
        inverted is None)."""
        return {
            "fs_hz": float(self.fs_hz),
            "samples": int(self.acceleration.shape[-1]),
            "max_condition": (
                float(self.max_condition) if math.isfinite(self.max_condition) else None
            ),
            "excluded_bins": int(self.excluded_hz.size),
            "excluded_range_hz": (
                [float(self.excluded_hz.min()), float(self.excluded_hz.max())]
                if self.excluded_hz.size
                else None
            ),
        }

    def format_text(self) -> str:
        """One line: length, rate, largest condition number and the bins left out."""
        out = (
            f"ground motion from the platform: {self.acceleration.shape[-1]} samples at "
            f"{self.fs_hz:g} sps, largest condition number {self.max_condition:.3g}"
        )
        if self.excluded_hz.size:
            out += (
                f"; {self.excluded_hz.size} bins left out ({self.excluded_hz.min():.2f}-"
                f"{self.excluded_hz.max():.2f} Hz, condition number above the limit)"
            )
        return out

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None, *, quantity: str = "rotation_rate") -> Plot:
        """The ground's rotation rate (or, with ``quantity="acceleration"``, acceleration)
        about each axis against time (:func:`seislvl.plotting.plot_motion`).

        Raises
        ------
        ConfigError
            For another ``quantity``.
        """
        from seislvl.plotting import plot_motion

        return plot_motion(
            self, quantity, title="ground motion (LVL response removed)", prefix="ground ", ax=ax
        )


def solve_rigid(
    h_rigid: NDArray, spectrum: NDArray, *, max_condition: float = MAX_CONDITION
) -> tuple[NDArray, NDArray, NDArray]:
    """Solve ``H_rigid x = y`` bin by bin.

    Parameters
    ----------
    h_rigid
        (6, 6, n_freq) from :func:`platform_rigid_response`.
    spectrum
        (6, n_freq) platform spectra: acceleration and angular acceleration (any common time
        derivative order works, the map is the same for all six).
    max_condition
        Bins above it are set to zero.

    Returns
    -------
    ground, keep, cond
        (6, n_freq) ground spectra, (n_freq,) the bins inverted, (n_freq,) condition numbers.
    """
    m = np.moveaxis(np.asarray(h_rigid), -1, 0)
    cond = np.linalg.cond(m)
    keep = np.isfinite(cond) & (cond <= max_condition)
    out = np.zeros(np.shape(spectrum), dtype=complex)
    if keep.any():
        out[:, keep] = np.linalg.solve(m[keep], np.asarray(spectrum)[:, keep].T[..., None])[
            ..., 0
        ].T
    return out, keep, cond


def ground_motion_from_platform(
    config: LVLConfig,
    acceleration: ArrayLike,
    rotation_rate: ArrayLike,
    fs_hz: float,
    *,
    feet_xy: ArrayLike | None = None,
    max_condition: float = MAX_CONDITION,
    min_freq_hz: float = 0.0,
) -> GroundMotion:
    """Remove the LVL's mechanical response from platform motion.

    Parameters
    ----------
    config
        The LVL configuration whose response is removed (its ground stiffnesses and ``q``).
    acceleration, rotation_rate
        (3, n) platform acceleration [m/s^2] and rotation rate [rad/s], e.g. an
        :class:`seislvl.rotation.six_sensors.LVLMotion`'s.
    fs_hz
        Their sampling rate [Hz].
    feet_xy
        (3, 2) foot positions [m]; default the leg axes of ``config``.
    max_condition
        Bins whose ``H_rigid`` is worse conditioned are not inverted (:data:`MAX_CONDITION`).
    min_freq_hz
        Bins below it are not inverted either (they are zero in a six-sensor inversion).

    Returns
    -------
    GroundMotion

    Raises
    ------
    ConfigError
        For wrong shapes, non-finite samples or limits out of range.

    Notes
    -----
    Eq. 14 with the feet inputs of the model, restricted to rigid ground motion.  The rotation
    rate is turned into an angular acceleration (times ``i omega``) so that all six platform
    quantities share one time-derivative order before the solve, and back after it.
    """
    a = np.asarray(acceleration, dtype=float)
    r = np.asarray(rotation_rate, dtype=float)
    if a.ndim != 2 or a.shape[0] != 3 or r.shape != a.shape or a.shape[1] < 16:
        raise ConfigError("acceleration/rotation_rate", (a.shape, r.shape), "(3, n >= 16) each")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(r))):
        raise ConfigError("acceleration/rotation_rate", "NaN or inf samples", "finite samples")
    if not (math.isfinite(fs_hz) and fs_hz > 0):
        raise ConfigError("fs_hz", fs_hz, "> 0")
    if not (math.isfinite(max_condition) and max_condition >= 1):
        raise ConfigError("max_condition", max_condition, ">= 1")
    if not (math.isfinite(min_freq_hz) and 0 <= min_freq_hz < fs_hz / 2):
        raise ConfigError("min_freq_hz", min_freq_hz, f"0 <= value < {fs_hz / 2:g} Hz")
    found: dict[str, NDArray] = {}

    def response(f: NDArray, spectrum: NDArray) -> NDArray:
        # angular acceleration (times i omega) so that the six share one derivative order
        iw = 2j * np.pi * f
        spec = spectrum.copy()
        spec[3:] *= iw
        band = f > min_freq_hz
        h = platform_rigid_response(config, f[band], feet_xy=feet_xy).values
        g, keep, cond = solve_rigid(h, spec[:, band], max_condition=max_condition)
        ground = np.zeros_like(spec)
        ground[:, band] = g
        ground[3:, band] /= iw[band]
        found.update(cond=cond[keep], excluded=f[band][~keep])
        return ground

    out = fft_apply(np.concatenate([a, r]), fs_hz, response)
    kept_cond = found["cond"]
    return GroundMotion(
        float(fs_hz),
        out[:3],
        out[3:],
        float(kept_cond.max()) if kept_cond.size else math.nan,
        found["excluded"],
    )
