"""The LVL as a rational transfer function: its poles and zeros from the 21-DOF state-space
model (Sects. 4, 5.2, 7).

The hysteretic loss ``(1 + i/Q)`` of the ground springs has no rational representation; it
is replaced by its viscous equivalent mode by mode: in the undamped modes, the damping of
mode ``i`` is the ground's stiffness over ``Q w_i`` (equal loss at the mode's own frequency,
damping ratio ``1/(2Q)`` times the ground's share of its strain energy), so that every
resonance keeps its height and width (:func:`lvl_state_space`).  The
state-space model of the system then gives the poles (its eigenvalues) and the transmission
zeros (generalised eigenvalues of the Rosenbrock pencil), exactly, for every mode.  The VBB
gravity-tilt term of Eq. 31, which grows as 1/f^2, is left out (the paper neglects it above
7 Hz; for rigid ground motion it stays below 1e-4 of the output).

:func:`minimal_poles_zeros` reduces the realisation for a band: pole-zero pairs that nearly
cancel (modes the channel barely sees) are removed, and the poles and zeros far beyond the
band (the legs' modes) are absorbed into the gain.
Evaluation is SciPy's ``freqs_zpk``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import ConfigError, SolverError
from seislvl.frequency import SensorLayout, transfer_matrix
from seislvl.frequency.transfer import ground_forcing, platform_output_operator
from seislvl.model import (
    LVLConfig,
    constrained_reduction,
    constraint_matrix,
    eigenmodes,
    ground_stiffness,
    mass_matrix,
)
from seislvl.model.matrices import structural_stiffness
from seislvl.response.channel import layout_without_gravity

__all__ = [
    "LVLPolesZeros",
    "lvl_poles_zeros",
    "lvl_state_space",
    "minimal_poles_zeros",
    "transmission_zeros",
    "zpk_response",
]


def zpk_response(
    zeros: ArrayLike, poles: ArrayLike, gain: float, freq_hz: ArrayLike
) -> NDArray[np.complex128]:
    """``gain * prod(s - z) / prod(s - p)`` at ``s = 2 pi i f`` (SciPy's ``freqs_zpk``),
    (n_freq,).

    Parameters
    ----------
    zeros, poles : array_like of complex
        Zeros and poles [rad/s].
    gain : float
        The gain ``k``.
    freq_hz : array_like of float
        Frequencies [Hz].

    Returns
    -------
    ndarray of complex
        (n_freq,) the response.
    """
    w = 2 * np.pi * np.atleast_1d(np.asarray(freq_hz, dtype=float))
    z = np.asarray(zeros, dtype=complex)
    p = np.asarray(poles, dtype=complex)
    return scipy.signal.freqs_zpk(z, p, gain, worN=w)[1]


@dataclass(frozen=True)
class LVLPolesZeros:
    """Rational (viscous-equivalent) LVL transfer function ``H(s) = k prod(s - z)/prod(s - p)``
    in the Laplace variable ``s`` [rad/s].

    Attributes
    ----------
    zeros, poles
        Complex, in conjugate pairs [rad/s].
    gain
        ``k`` (real).
    reference_hz
        The lower horizontal resonance [Hz]: where the single-reference dashpots match the
        hysteretic loss (``damping="reference"``).
    damping
        The viscous stand-in for Q (:func:`lvl_state_space`): ``"modal"``, matched at each
        mode's own frequency, or ``"reference"``.
    fit
        Where the zeros and gain come from: ``"state space"`` (the stand-in's own), or, from
        :func:`~seislvl.response.refit.refit_zeros`, a least-squares fit to the hysteretic
        model over a band, in words.
    """

    zeros: NDArray[np.complex128]
    poles: NDArray[np.complex128]
    gain: float
    reference_hz: float
    damping: str = "modal"
    fit: str = "state space"

    @property
    def q_text(self) -> str:
        """How the hysteretic Q is represented, in words."""
        if self.damping == "modal":
            text = "viscous equivalent of Q at each mode's frequency"
        else:
            text = f"viscous equivalent of Q at {self.reference_hz:.2f} Hz"
        return text if self.fit == "state space" else f"{text}; {self.fit}"

    def evaluate(self, freq_hz: ArrayLike) -> NDArray[np.complex128]:
        """``H(2 pi i f)``, (n_freq,) (:func:`zpk_response`)."""
        return zpk_response(self.zeros, self.poles, self.gain, freq_hz)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: zeros and poles as ``[re, im]`` [rad/s], the gain and the
        reference frequency."""

        def pairs(x: NDArray) -> list[list[float]]:
            return [[float(v.real), float(v.imag)] for v in x]

        return {
            "zeros_rad_s": pairs(self.zeros),
            "poles_rad_s": pairs(self.poles),
            "gain": self.gain,
            "reference_hz": self.reference_hz,
            "damping": self.damping,
            "fit": self.fit,
        }

    def format_text(self) -> str:
        """The counts, the gain, and the poles as frequencies and damping ratios."""
        lines = [
            f"{len(self.poles)} poles, {len(self.zeros)} zeros, gain {self.gain:.6g} "
            f"({self.q_text})"
        ]
        for p in sorted(self.poles, key=abs):
            if p.imag >= 0:
                lines.append(
                    f"pole {abs(p) / (2 * np.pi):10.4g} Hz, damping ratio {-p.real / abs(p):.3g}"
                )
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None, *, freq_hz: ArrayLike | None = None) -> Plot:
        """Gain of ``H`` by :func:`seislvl.plotting.plot_transfer_gain` (default: 100 times
        below to 3 times above the reference frequency); returns the Plot."""
        from seislvl.frequency import TransferFunction
        from seislvl.plotting import plot_transfer_gain

        if freq_hz is None:
            freq_hz = np.geomspace(0.01 * self.reference_hz, 3.0 * self.reference_hz, 600)
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        name = "LVL poles and zeros"
        tf = TransferFunction(f, self.evaluate(f)[None, None, :], (name,), ("ground",))
        return plot_transfer_gain(
            tf, [(name, "ground")], ax=ax, title=self.format_text().split("\n")[0]
        )


def lvl_state_space(
    config: LVLConfig,
    sensor_row: NDArray,
    axis: NDArray,
    w_ref: float,
    *,
    damping: str = "modal",
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """State-space model ``x' = A x + b u``, ``y = c x`` of one channel.

    Input ``u``: rigid ground displacement along ``axis``; output ``y``: the sensor's
    reading (``sensor_row`` (21,) maps the degrees of freedom to it).  The constraints are
    eliminated with their null-space basis, and the hysteretic loss ``(1 + i/Q)`` of the
    ground springs (which also acts on the ground motion) is replaced by a viscous one:

    * ``damping="modal"`` (default): in the undamped modes ``phi_i`` (``M``-normalised),
      row ``i`` of the damping is ``phi_i^T K_g phi_j / (Q w_i)``, equal to the hysteretic
      loss at each mode's own frequency ``w_i``, so every resonance keeps its height and
      width whatever the spread of the modes (fig14's run from 28 to 45 Hz);
    * ``damping="reference"``: dashpots ``K_g / (Q w_ref)`` beside the ground springs, exact
      only at ``w_ref`` (the loss of a mode at ``w`` is scaled by ``w / w_ref``).

    Parameters
    ----------
    config : LVLConfig
        The LVL configuration (finite ground stiffnesses).
    sensor_row : ndarray of float
        (21,) the sensor's reading per degree of freedom.
    axis : ndarray of float
        (3,) unit direction of the rigid ground displacement.
    w_ref : float
        With ``damping="reference"``: where the dashpots match the hysteretic loss [rad/s].
    damping : {"modal", "reference"}, default "modal"
        The viscous equivalent, as above.

    Returns
    -------
    (A, b, c)
        ``(2 m, 2 m)``, ``(2 m,)`` and ``(2 m,)`` for ``m`` free degrees of freedom.

    Raises
    ------
    ConfigError
        If a ground stiffness is infinite (no pole-zero representation), or for an unknown
        ``damping``.
    """
    if any(np.isinf(x) for x in (*config.kh_g, *config.kv_g)):
        raise ConfigError(
            "kh_g/kv_g", (config.kh_g, config.kv_g), "finite for a pole-zero representation"
        )
    if damping not in ("modal", "reference"):
        raise ConfigError("damping", damping, "'modal' or 'reference'")
    red = constrained_reduction(constraint_matrix(config))
    basis = red.basis
    m = red.reduce(mass_matrix(config))
    kg = red.reduce(ground_stiffness(config))
    k = red.reduce(structural_stiffness(config)) + kg
    force = ground_forcing(config) @ np.tile(np.eye(3), (3, 1)) @ axis  # (21,)
    b0 = red.project(force)
    w2, phi = scipy.linalg.eigh(k, m)  # phi^T m phi = I
    w = np.sqrt(np.clip(w2, 0.0, None))
    q = math.inf if np.isinf(config.q) else float(config.q)
    if damping == "modal":
        scale = (1.0 / (q * np.where(w > 0, w, 1.0)))[:, None]
    else:
        scale = np.full((w.size, 1), 1.0 / (q * w_ref))
    c_m = scale * (phi.T @ kg @ phi)  # row i: the loss of mode i at its own frequency
    f0 = phi.T @ b0
    f1 = scale[:, 0] * f0
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(w2), -c_m]])
    b = np.concatenate([f1, f0 - c_m @ f1])
    cc = np.concatenate([sensor_row @ basis @ phi, np.zeros(n)])
    return a, b, cc


def transmission_zeros(
    a: NDArray[np.float64],
    b: NDArray[np.float64],
    c: NDArray[np.float64],
    d: float = 0.0,
    *,
    limit: float,
) -> NDArray[np.complex128]:
    """The transmission zeros of ``x' = A x + b u``, ``y = c x + d u``: the finite generalised
    eigenvalues of the Rosenbrock pencil ``[[A, b], [c, d]] - s [[I, 0], [0, 0]]``.

    Parameters
    ----------
    a, b, c, d
        ``(n, n)``, ``(n,)``, ``(n,)`` and the direct term.
    limit
        Eigenvalues beyond this modulus [rad/s] are numerically infinite (the singular
        pencil's) and are dropped.

    Returns
    -------
    ndarray of complex
        The zeros [rad/s].
    """
    n = a.shape[0]
    pencil_a = np.block([[a, b[:, None]], [c[None, :], np.full((1, 1), d)]])
    pencil_b = np.zeros((n + 1, n + 1))
    pencil_b[:n, :n] = np.eye(n)
    alpha, beta = scipy.linalg.eig(pencil_a, pencil_b, right=False, homogeneous_eigvals=True)
    finite = np.abs(beta) > 1e-12 * np.abs(alpha)
    zeros = alpha[finite] / beta[finite]
    return zeros[np.abs(zeros) < limit]


def lvl_poles_zeros(
    config: LVLConfig,
    *,
    sensor: str,
    layout: SensorLayout | None = None,
    cancel_rtol: float = 1e-7,
    damping: str = "modal",
) -> LVLPolesZeros:
    """Poles and zeros of one channel's LVL transfer function (viscous equivalent of Q).

    Parameters
    ----------
    config
        The LVL configuration (finite ground stiffnesses).
    sensor
        Sensor name of ``layout`` (e.g. ``"SP1"``, ``"VBB U"``).
    layout
        Sensor layout (default :func:`seislvl.frequency.default_layout`).
    cancel_rtol
        Pole-zero pairs closer than this (relative) cancel: modes the channel does not see.
    damping
        The viscous stand-in for Q, ``"modal"`` (default) or ``"reference"``
        (:func:`lvl_state_space`).

    Returns
    -------
    LVLPolesZeros
    """
    lay = layout_without_gravity(layout)
    s_obj = lay.sensor(sensor)
    k_idx = lay.names.index(s_obj.name)
    t = transfer_matrix(lay, [1.0])[k_idx, :, 0]  # gravity off: constant
    row = t @ platform_output_operator(config)
    axis = np.array(s_obj.axis)
    w_ref = 2 * np.pi * float(eigenmodes(config).horizontal_frequencies_hz[0])
    a, b, cc = lvl_state_space(config, row, axis, w_ref, damping=damping)
    poles = np.linalg.eigvals(a)
    n = a.shape[0]
    zeros = transmission_zeros(a, b, cc, limit=1e3 * np.abs(poles).max())
    # cancel pole-zero pairs (modes this channel neither excites nor sees)
    poles_left, zeros_left = list(poles), []
    for z in zeros:
        d = np.abs(np.array(poles_left) - z) if poles_left else np.array([])
        j = int(np.argmin(d)) if d.size else -1
        if j >= 0 and d[j] <= cancel_rtol * max(abs(z), 1.0):
            poles_left.pop(j)
        else:
            zeros_left.append(z)
    p, z = np.array(poles_left), np.array(zeros_left)
    s0 = 2j * np.pi * 1.0  # the gain: the exact state-space response at 1 Hz
    exact = cc @ np.linalg.solve(s0 * np.eye(n) - a, b)
    gain = exact / zpk_response(z, p, 1.0, 1.0)[0]
    return LVLPolesZeros(z, p, float(gain.real), w_ref / (2 * np.pi), damping)


def minimal_poles_zeros(
    pz: LVLPolesZeros,
    *,
    band_hz: tuple[float, float],
    cancel_tol: float = 3e-3,
    far_factor: float = 100.0,
) -> LVLPolesZeros:
    """A minimal pole-zero realisation of ``pz`` for the band ``band_hz``.

    Two reductions, both bounded on the ``j omega`` axis:

    * a zero within ``cancel_tol * |Re p|`` of a pole ``p`` cancels it: on the imaginary axis
      ``|s - z| / |s - p|`` then stays within ``cancel_tol`` of 1 (``|s - p| >= |Re p|``);
      these are modes the channel barely excites or sees;
    * a pole or zero beyond ``far_factor`` times the band's upper angular frequency is
      replaced by its value at ``s = 0`` (``s - x -> -x``, absorbed into the gain), changing
      the band by about ``1 / far_factor`` at most.  This removes the legs' modes and any
      numerically infinite zeros of the Rosenbrock pencil (some in the right half-plane).

    Parameters
    ----------
    pz
        Poles and zeros from :func:`lvl_poles_zeros`.
    band_hz
        ``(low, high)`` frequencies the stage is used over [Hz].
    cancel_tol, far_factor
        The two thresholds above.

    Returns
    -------
    LVLPolesZeros
        The reduced realisation; :func:`~seislvl.response.verify_lvl_response` checks it
        against the model.

    Raises
    ------
    ConfigError
        For a band or threshold outside its range.
    SolverError
        If the far poles and zeros do not come in conjugate pairs (their product, folded
        into the gain, would not be real).
    """
    if not (0 < band_hz[0] < band_hz[1] and math.isfinite(band_hz[1])):
        raise ConfigError("band_hz", band_hz, "0 < low < high, finite")
    if not (0 <= cancel_tol < 0.05):
        raise ConfigError("cancel_tol", cancel_tol, "0 <= cancel_tol < 0.05")
    if not far_factor >= 10:
        raise ConfigError("far_factor", far_factor, ">= 10")
    zeros, poles = list(pz.zeros), list(pz.poles)
    while zeros and poles:
        d = np.array([[abs(p - z) / max(abs(p.real), 1e-300) for p in poles] for z in zeros])
        i, j = np.unravel_index(int(np.argmin(d)), d.shape)
        if d[i, j] > cancel_tol:
            break
        zeros.pop(int(i))
        poles.pop(int(j))
    w_far = far_factor * 2 * np.pi * band_hz[1]
    gain = complex(pz.gain)
    far_z = [z for z in zeros if abs(z) > w_far]
    far_p = [p for p in poles if abs(p) > w_far]
    gain *= np.prod([-z for z in far_z]) / np.prod([-p for p in far_p])
    zeros = [z for z in zeros if abs(z) <= w_far]
    poles = [p for p in poles if abs(p) <= w_far]
    if abs(gain.imag) > 1e-6 * abs(gain):  # far singularities come in conjugate pairs
        raise SolverError(
            f"far singularities: not in conjugate pairs (complex gain {gain:.6g}); the "
            "poles and zeros of the state space are not those of a real system"
        )
    return LVLPolesZeros(
        np.array(zeros, dtype=complex), np.array(poles, dtype=complex), gain.real,
        pz.reference_hz, pz.damping, pz.fit,
    )  # fmt: skip
