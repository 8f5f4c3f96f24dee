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
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import ConfigError, SolverError
from seislvl.frequency.physical import (
    feet_impedances,
    ground_system,
    physical_values,
    spring_config,
)
from seislvl.ground.site import PhysicalGround
from seislvl.model import LVLConfig, eigenmodes

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "DEGENERATE_REL",
    "HALF_POWER_TOL",
    "MAC_MIN",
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
#: Below this Q a mode is overdamped: it makes no peak in the transfer function (flagged).
Q_RESONANT = 2.0
#: Smallest mass-weighted MAC between successive iterates of a followed mode.
MAC_MIN = 0.9
_BUDGET = ("radiation", "material", "structure")
#: Frequencies of the half-power check's coarse pass (+-4 widths) and of each fine one.
_COARSE, _FINE = 41, 11


@dataclass(frozen=True)
class DampedMode:
    """One resonance with its damping.

    Attributes
    ----------
    freq_hz, q
        ``sqrt(Re lambda) / 2 pi`` [Hz] and ``Re lambda / Im lambda``.
    q_half_power
        ``f_peak / (f_2 - f_1)`` of the transfer function's peak; NaN where the check was not
        made or no -3 dB points were found on the grid.
    label
        The undamped mode's label.
    azimuth_deg
        Direction of the platform's horizontal motion, 0-180 deg from X.
    budget
        Shares of the energy lost per cycle: ``radiation``, ``material``, ``structure``
        (all zero, and ``None`` in :meth:`to_dict`, where nothing is lost: ``Q`` infinite).
    ground_strain_share
        Share of the mode's strain energy in the foot-ground links.
    iterations, mac
        Fixed-point iterations and the last MAC between iterates.
    """

    freq_hz: float
    q: float
    q_half_power: float
    label: str
    azimuth_deg: float
    budget: dict[str, float]
    ground_strain_share: float
    iterations: int
    mac: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready; an infinite Q (no loss) and a NaN half-power Q are ``None``."""
        hp = self.q_half_power
        return {
            "freq_hz": self.freq_hz,
            "q": self.q if math.isfinite(self.q) else None,
            "q_half_power": None if math.isnan(hp) else hp,
            "label": self.label,
            "azimuth_deg": self.azimuth_deg,
            "budget": {k: (v if math.isfinite(self.q) else None) for k, v in self.budget.items()},
            "ground_strain_share": self.ground_strain_share,
            "iterations": self.iterations,
            "mac": self.mac,
        }


@dataclass(frozen=True)
class DampedModes:
    """Resonances with their Q on a physical ground (:func:`damped_modes`).

    Attributes
    ----------
    modes
        The resonances, by frequency.
    ground
        The physical ground.
    flags
        What the numbers rest on (the impedances' flags) and what could not be certified.
    """

    modes: tuple[DampedMode, ...]
    ground: PhysicalGround
    flags: tuple[str, ...]

    @property
    def frequencies_hz(self) -> NDArray[np.float64]:
        """(n,) frequencies [Hz]."""
        return np.array([m.freq_hz for m in self.modes])

    @property
    def q(self) -> NDArray[np.float64]:
        """(n,) quality factors."""
        return np.array([m.q for m in self.modes])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view."""
        from seislvl.ground.site import ground_to_dict

        ground = {k: _json(v) for k, v in ground_to_dict(self.ground).items()}
        return {
            "method": "complex eigenvalues of K(omega) phi = lambda M phi at Re lambda = "
            "omega^2 (fixed point); Q = Re lambda / Im lambda; checked by the half-power width",
            "ground": ground,
            "modes": [m.to_dict() for m in self.modes],
            "flags": list(self.flags),
        }

    def format_text(self) -> str:
        """A table: frequency, Q, half-power Q, azimuth and the damping budget."""
        lines = [f"physical ground: {self.ground.describe()}"]
        lines.append(
            f"{'f [Hz]':>9} {'Q':>8} {'Q(-3 dB)':>9} {'az [deg]':>8}  radiation material "
            "structure  label"
        )
        for m in self.modes:
            hp = "n/a" if math.isnan(m.q_half_power) else f"{m.q_half_power:.4g}"
            shares = "  ".join(f"{100 * m.budget[k]:7.1f}%" if math.isfinite(m.q) else
                               f"{'n/a':>8}" for k in _BUDGET)  # fmt: skip
            lines.append(
                f"{m.freq_hz:9.4g} {m.q:8.4g} {hp:>9} {m.azimuth_deg:8.1f}  {shares}  {m.label}"
            )
        lines.extend(f"note: {flag}" for flag in self.flags)
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The damping budget of each resonance as stacked bars, its Q on top; returns the
        Plot."""
        ax = new_figure((5.0, 3.4)).subplots() if ax is None else ax
        x = np.arange(len(self.modes))
        bottom = np.zeros(x.size)
        for key in _BUDGET:
            share = np.array([m.budget[key] for m in self.modes])
            ax.bar(x, share, bottom=bottom, label=key)
            bottom += share
        for i, m in enumerate(self.modes):
            ax.text(i, 1.02, f"Q {m.q:.3g}", ha="center", fontsize="small")
        ax.set_xticks(x, [f"{m.freq_hz:.4g} Hz" for m in self.modes])
        ax.set_ylim(0, 1.15)
        ax.set_ylabel("share of the energy lost per cycle")
        ax.legend(fontsize="small", loc="lower right")
        return ax


def _json(v: Any) -> Any:
    if isinstance(v, list):
        return [_json(x) for x in v]
    return None if isinstance(v, float) and math.isinf(v) else v


def follow_damped_mode(
    system: Any, ground: PhysicalGround, f0: float, start: NDArray, tol: float, max_iter: int
) -> tuple[float, complex, NDArray, int, float]:
    """Fixed point of ``Re lambda(omega) = omega^2`` for the mode that starts as ``start``
    (free coordinates of ``system``, which gives ``m`` and ``stiffness(z)`` for the feet's
    impedances ``z``): frequency [Hz], ``lambda``, the vector, iterations and the last MAC.
    Where the best match has degenerate twins (eigenvalues within :data:`DEGENERATE_REL`,
    as an exactly symmetric instrument's pair), the mode followed is the previous one's
    projection on their plane, and the MAC is that projection's share."""
    m = system.m
    chol = np.linalg.cholesky(m)  # M = L L^T: a standard eigenproblem in L^T phi
    l_inv = np.linalg.inv(chol)
    f, y, mac = f0, chol.T @ start.astype(complex), 1.0
    y = y / np.linalg.norm(y)
    for it in range(1, max_iter + 1):
        z = feet_impedances(ground, np.array([f]))[0]
        lam, vecs = np.linalg.eig(l_inv @ system.stiffness(z)[0] @ l_inv.T)
        vecs = vecs / np.linalg.norm(vecs, axis=0)
        overlap = np.abs(y.conj() @ vecs) ** 2  # the mass-weighted MAC
        k = int(np.argmax(overlap))
        mac = float(overlap[k])
        twins = np.flatnonzero(np.abs(lam - lam[k]) <= DEGENERATE_REL * abs(lam[k]))
        if twins.size > 1:  # any vector of a degenerate plane is a mode: keep the closest
            plane = vecs[:, twins]
            proj = plane @ np.linalg.lstsq(plane, y, rcond=None)[0]
            mac = float(np.linalg.norm(proj) ** 2)
            y = proj / np.linalg.norm(proj)
        else:
            y = vecs[:, k]
        v = l_inv.T @ y
        if not lam[k].real > 0:
            raise SolverError(f"damped mode near {f0:.4g} Hz: eigenvalue {lam[k]:.4g} not > 0")
        f_new = math.sqrt(lam[k].real) / (2 * math.pi)
        # the eigensolver resolves lambda to about eps |lambda|_max: a mode far below the
        # stiffest ones (a very soft ground) cannot be fixed to better than that
        floor = _ROUND_OFF * np.abs(lam).max() / lam[k].real
        if abs(f_new - f) <= max(tol, floor) * f:
            return f_new, complex(lam[k]), v, it, mac
        f = f_new
    raise SolverError(f"damped mode near {f0:.4g} Hz: no fixed point in {max_iter} iterations "
                      "(the frequency keeps moving by more than tol)")  # fmt: skip


#: Relative gap of two complex eigenvalues below which :func:`follow_damped_mode` takes them
#: as one degenerate plane.
DEGENERATE_REL = 1e-8
#: Multiple of the machine epsilon times the largest eigenvalue taken as the eigensolver's
#: resolution of a mode's eigenvalue.
_ROUND_OFF = 100 * np.finfo(float).eps


def _same(lam_a: complex, v_a: NDArray, lam_b: complex, v_b: NDArray, m: NDArray) -> bool:
    """Whether two converged modes are one: the same eigenvalue and a mass-weighted MAC above
    :data:`MAC_MIN`."""
    if abs(lam_a - lam_b) > 1e-8 * abs(lam_b):
        return False
    mac = abs(np.vdot(v_a, m @ v_b)) ** 2
    return bool(mac > MAC_MIN * abs(np.vdot(v_a, m @ v_a) * np.vdot(v_b, m @ v_b)))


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
        peaks = [(modes[k].freq_hz, modes[k].q, modes[k].azimuth_deg) for k in checked]
        for k, hp in zip(checked, _half_power(config, ground, peaks) if peaks else [], strict=True):
            modes[k] = dataclasses.replace(modes[k], q_half_power=hp)
            if math.isfinite(hp) and abs(hp / modes[k].q - 1) > HALF_POWER_TOL:
                flags.append(f"{modes[k].freq_hz:.4g} Hz: the half-power Q {hp:.3g} differs "
                             f"from the eigenvalue's {modes[k].q:.3g} by more than "
                             f"{HALF_POWER_TOL:.0%}")  # fmt: skip
    return finish_modes(modes, ground, flags)


def finish_modes(modes: list[DampedMode], ground: PhysicalGround,
                 flags: list[str]) -> DampedModes:  # fmt: skip
    """The modes by frequency, an overdamped one (Q below :data:`Q_RESONANT`) flagged, as
    :class:`DampedModes`."""
    modes.sort(key=lambda m: m.freq_hz)
    for m in modes:
        if m.q < Q_RESONANT:
            flags.append(f"{m.freq_hz:.4g} Hz ({m.label}): Q {m.q:.2g} below {Q_RESONANT:g}, "
                         "overdamped: no resonance peak there")  # fmt: skip
    return DampedModes(tuple(modes), ground, tuple(dict.fromkeys(flags)))


def follow_modes(system: Any, ground: PhysicalGround,
                 starts: list[tuple[float, NDArray, str]], horizontal: tuple[int, int], *,
                 tol: float, max_iter: int, flags: list[str]) -> list[DampedMode]:  # fmt: skip
    """Each start ``(frequency [Hz], free coordinates, label)`` followed to its damped mode
    (:func:`follow_damped_mode`), with its Q, damping budget, ground strain share and the
    azimuth of the coordinates ``horizontal`` (x, y) of ``system.basis @ v``.  ``system``
    gives ``m``, ``ks``, ``kg`` (per foot and channel), ``basis``, ``stiffness(z)`` and
    ``feet(z)`` (the ground's impedances under each of its feet).  What cannot be certified
    (a low MAC between iterates, two starts converging to one mode, kept once) and the
    impedances' flags are appended to ``flags``; returns the modes, unsorted."""
    found: list[tuple[float, complex, NDArray, int, float, str]] = []
    for f0, start, label in starts:
        f, lam, v, its, mac = follow_damped_mode(system, ground, f0, start, tol, max_iter)
        if mac < MAC_MIN:
            flags.append(f"mode {label} at {f:.4g} Hz: MAC {mac:.3f} between iterates, below "
                         f"{MAC_MIN} (not certified)")  # fmt: skip
        twin = next((g for g in found if _same(g[1], g[2], lam, v, system.m)), None)
        if twin is not None:  # two undamped modes led to one damped mode: keep it once
            flags.append(f"mode {label}: its iteration converged to the damped mode of "
                         f"{twin[5]} at {f:.4g} Hz; its own damped mode was not found (not "
                         "certified)")  # fmt: skip
            continue
        found.append((f, lam, v, its, mac, label))
    modes = []
    for f, lam, v, its, mac, label in found:
        q_full = system.basis @ v
        q_full = q_full * np.exp(-1j * np.angle(q_full[np.argmax(np.abs(q_full))]))
        az = math.degrees(math.atan2(q_full[horizontal[1]].real,
                                     q_full[horizontal[0]].real)) % 180.0  # fmt: skip
        z_ground, z_elastic, foot_flags, valid = feet_impedances(ground, np.array([f]))
        flags.extend(flag for flag in foot_flags if flag not in flags)
        outside = f"{f:.4g} Hz: an impedance formula is used outside its stated range there"
        if not valid[0] and outside not in flags:
            flags.append(outside)
        e = np.einsum("i,pfij,j->pf", v.conj(), system.kg, v).real  # (feet, 3) >= 0
        z_tot, z_el = system.feet(z_ground), system.feet(z_elastic)
        lost = {
            "radiation": float((z_el[:, :, 0].imag * e).sum()),
            "material": float(((z_tot - z_el)[:, :, 0].imag * e).sum()),
            "structure": float((v.conj() @ system.ks.imag @ v).real),
        }
        total = sum(lost.values())
        stored = float((v.conj() @ system.stiffness(z_ground)[0] @ v).real)
        # no loss anywhere (every part's dissipation exactly zero): Q is infinite, whatever
        # round-off is left in Im lambda
        q = lam.real / lam.imag if lam.imag > 0 and total > 0 else math.inf
        modes.append(DampedMode(
            freq_hz=f, q=q, q_half_power=math.nan, label=label, azimuth_deg=az,
            budget={k: (v_ / total if total > 0 else 0.0) for k, v_ in lost.items()},
            ground_strain_share=float((z_tot[:, :, 0].real * e).sum() / stored),
            iterations=its, mac=mac,
        ))  # fmt: skip
    return modes
