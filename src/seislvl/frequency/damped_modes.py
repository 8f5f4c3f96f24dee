"""Resonances with their Q on a physical ground: complex modes of the frequency-dependent
problem, checked against the half-power width of the transfer function's peak.

For each mode (by default the horizontal pair of Sect. 5.1) the nonlinear eigenproblem

    ``K(omega) phi = lambda M phi``,  ``Re lambda = omega^2``,

(:mod:`seislvl.frequency.physical`: the feet's impedances at ``omega``) is solved by fixed
point: start from the undamped mode of the static springs (:func:`~seislvl.model.eigenmodes`
of :func:`~seislvl.frequency.physical.spring_config`), solve the complex eigenproblem with
the impedances at the current frequency, follow the eigenvector that matches the previous
one best (mass-weighted MAC) and repeat until the frequency changes by less than ``tol``
(relative).  The resonance frequency is ``sqrt(Re lambda) / 2 pi`` and
``Q = Re lambda / Im lambda`` (the loss factor's inverse; for a light, viscous damping it is
``1 / (2 zeta)``).

The damping budget splits the energy lost per cycle in the converged shape,
``Im(phi^H K phi)``, into the ground's radiation (the imaginary part of the elastic
impedances), the ground's material damping (the rest of the feet's imaginary part) and the
legs' structural loss (``1/Q_s`` on the platform-leg springs).

The half-power check computes the transfer function from ground motion along the mode's
azimuth to the platform's motion along it, on a fine grid around the peak, and takes
``Q = f_peak / (f_2 - f_1)`` at the -3 dB points.  For ``Q`` above about 5 the two agree to
a few per cent (tested); a disagreement above :data:`HALF_POWER_TOL` is flagged.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import ConfigError
from seislvl.frequency.damped_follow import (
    DEGENERATE_REL,
    MAC_MIN,
    NO_DIRECTION,
    Q_RESONANT,
    DampedMode,
    DampedModes,
    finish_modes,
    follow_damped_mode,
    follow_modes,
)
from seislvl.frequency.physical import (
    ground_system,
    physical_values,
    spring_config,
)
from seislvl.ground.site import PhysicalGround
from seislvl.model import LVLConfig, eigenmodes

if TYPE_CHECKING:
    pass

__all__ = [
    "DEGENERATE_REL",
    "HALF_POWER_TOL",
    "MAC_MIN",
    "NO_DIRECTION",
    "Q_RESONANT",
    "DampedMode",
    "DampedModes",
    "damped_modes",
    "finish_modes",
    "follow_damped_mode",
    "follow_modes",
]

#: Relative disagreement of the half-power Q and the eigenvalue's Q that is flagged.
HALF_POWER_TOL = 0.05
#: Frequencies of the half-power check's coarse pass (+-4 widths) and of each fine one.
_COARSE, _FINE = 41, 11


def _gain2(config: LVLConfig, ground: PhysicalGround, f: NDArray, az: NDArray) -> NDArray:
    """``|H|^2`` of ground -> platform along ``az`` [deg] at ``f``, by direct solves."""
    out = np.zeros((2, 21))
    out[0, 0] = out[1, 1] = 1.0
    h = physical_values(config, ground, f, inputs="rigid", outputs=out, method="direct")
    c, s = np.cos(np.radians(az)), np.sin(np.radians(az))
    return np.abs(c * (c * h[0, 0] + s * h[0, 1]) + s * (c * h[1, 0] + s * h[1, 1])) ** 2


def _half_power(config: LVLConfig, ground: PhysicalGround, peaks: list[tuple[float, float, float]]
                ) -> list[float]:  # fmt: skip
    """``f_peak / (f_2 - f_1)`` of ground -> platform along each mode's azimuth, for
    ``peaks`` of (frequency [Hz], Q, azimuth [deg]): a coarse pass of :data:`_COARSE`
    frequencies over +-4 expected widths, then :data:`_FINE` across one coarse step around
    the peak and each -3 dB point (the parabola's peak and the interpolated crossings are
    then good to about 1e-3 of the width); every mode's frequencies in one batch per pass."""
    coarse = []
    for f0, q, _ in peaks:
        width = max(f0 / max(q, 1.0), 1e-6 * f0)
        coarse.append(np.linspace(max(f0 - 4 * width, 1e-3 * f0), f0 + 4 * width, _COARSE))
    az = np.concatenate([np.full(_COARSE, p[2]) for p in peaks])
    g = _gain2(config, ground, np.concatenate(coarse), az).reshape(len(peaks), _COARSE)
    fine, where = [], []
    for k, f in enumerate(coarse):
        i = int(np.argmax(g[k]))
        below = g[k] < g[k, i] / 2
        lo, hi = np.flatnonzero(below[:i]), np.flatnonzero(below[i:])
        if i in (0, _COARSE - 1) or lo.size == 0 or hi.size == 0:
            where.append(None)
            continue
        centres = (f[i], 0.5 * (f[lo[-1]] + f[lo[-1] + 1]), 0.5 * (f[i + hi[0] - 1] + f[i + hi[0]]))
        step = f[1] - f[0]
        where.append(len(fine))
        fine.extend(np.linspace(c - step, c + step, _FINE) for c in centres)
    if not fine:
        return [math.nan] * len(peaks)
    az_fine = np.concatenate([np.full(_FINE, peaks[k][2]) for k, w in enumerate(where)
                              if w is not None for _ in range(3)])  # fmt: skip
    gf = _gain2(config, ground, np.concatenate(fine), az_fine).reshape(-1, _FINE)
    out = []
    for w in where:
        if w is None:
            out.append(math.nan)
            continue
        (fp, gp), (f1, g1), (f2, g2) = [(fine[w + j], gf[w + j]) for j in range(3)]
        i = int(np.clip(np.argmax(gp), 1, _FINE - 2))
        y0, y1, y2 = gp[i - 1], gp[i], gp[i + 1]
        shift = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
        peak_f, half = fp[i] + shift * (fp[1] - fp[0]), (y1 - 0.25 * (y0 - y2) * shift) / 2
        rising, falling = np.flatnonzero(g1 >= half), np.flatnonzero(g2 < half)
        if rising.size == 0 or falling.size == 0 or rising[0] == 0 or falling[0] == 0:
            out.append(math.nan)
            continue
        a, b = rising[0], falling[0]
        lo_f = np.interp(half, [g1[a - 1], g1[a]], [f1[a - 1], f1[a]])
        hi_f = np.interp(half, [g2[b], g2[b - 1]], [f2[b], f2[b - 1]])
        out.append(float(peak_f / (hi_f - lo_f)))
    return out


def damped_modes(
    config: LVLConfig,
    ground: PhysicalGround,
    *,
    which: Literal["horizontal", "all"] = "horizontal",
    check: bool = True,
    tol: float = 1e-10,
    max_iter: int = 60,
) -> DampedModes:
    """The resonances of the LVL on a physical ground, with their Q and damping budget.

    Parameters
    ----------
    config : LVLConfig
        The LVL; its ground springs and ``q`` are replaced by ``ground``.
    ground : PhysicalGround
        The ground and the feet.
    which : {"horizontal", "all"}, keyword-only
        The horizontal pair (Sect. 5.1; default) or every mode.
    check : bool, keyword-only, default True
        Compute the half-power Q of each resonance (module docstring) and flag a
        disagreement above :data:`HALF_POWER_TOL`.
    tol : float, keyword-only, default 1e-10
        Relative change of frequency at which the fixed point stops.
    max_iter : int, keyword-only, default 60
        Most iterations per mode.

    Returns
    -------
    DampedModes

    Raises
    ------
    ConfigError
        For an unknown ``which`` or a ``tol`` outside 1e-14 to 1e-3.
    SolverError
        If a mode's iteration does not converge.

    Notes
    -----
    Eq. 14 with the impedances of :func:`seislvl.ground.foundation.foot_impedance`; the
    modes of Sect. 4.2 are its undamped, static-spring limit.

    Examples
    --------
    >>> from seislvl import preset_config
    >>> from seislvl.ground.site import PhysicalGround
    >>> modes = damped_modes(preset_config("fig13"), PhysicalGround(), check=False)
    >>> [round(float(f), 1) for f in modes.frequencies_hz]  # [Hz]
    [26.6, 26.6]
    """
    if which not in ("horizontal", "all"):
        raise ConfigError("which", which, "'horizontal' or 'all'")
    if not (isinstance(tol, float | int) and 1e-14 <= tol <= 1e-3):
        raise ConfigError("tol", tol, "1e-14 to 1e-3")
    springs = spring_config(config, ground)
    undamped = eigenmodes(springs)
    pair = undamped.horizontal_resonances()
    if which == "horizontal":
        targets = list(pair.indices)
    else:
        targets = [k for k in range(len(undamped)) if undamped.frequencies_hz[k] > 0]
    system = ground_system(config, ground, "rigid")
    basis = system.basis
    flags: list[str] = []
    if which == "horizontal" and (pair.ambiguous or pair.degenerate):
        why = "degenerate (no direction)" if pair.degenerate else "ambiguous (a third "
        why += "" if pair.degenerate else "resonance carries horizontal motion)"
        flags.append(f"the undamped horizontal pair is {why}")
    starts = [(float(undamped.frequencies_hz[k]), basis.T @ undamped.shapes[:, k],
               undamped.labels[k]) for k in targets]  # fmt: skip
    modes = follow_modes(system, ground, starts, (0, 1), tol=tol, max_iter=max_iter,
                         flags=flags)  # fmt: skip
    if check:
        checked = [k for k, m in enumerate(modes) if math.isfinite(m.q)]
        # a mode without a direction is driven along X (its peak may then not show: n/a)
        peaks = [(modes[k].freq_hz, modes[k].q, 0.0 if math.isnan(modes[k].azimuth_deg)
                  else modes[k].azimuth_deg) for k in checked]  # fmt: skip
        for k, hp in zip(checked, _half_power(config, ground, peaks) if peaks else [], strict=True):
            modes[k] = dataclasses.replace(modes[k], q_half_power=hp)
            if math.isfinite(hp) and abs(hp / modes[k].q - 1) > HALF_POWER_TOL:
                flags.append(f"{modes[k].freq_hz:.4g} Hz: the half-power Q {hp:.3g} differs "
                             f"from the eigenvalue's {modes[k].q:.3g} by more than "
                             f"{HALF_POWER_TOL:.0%}")  # fmt: skip
    return finish_modes(modes, ground, flags, checked=check)
