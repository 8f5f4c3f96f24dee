"""Damped modes on a physical ground, whatever the structure: the result objects and the
fixed point that follows each mode (:func:`follow_damped_mode`, :func:`follow_modes`), shared
by the LVL's :func:`seislvl.frequency.damped_modes.damped_modes` and a described
instrument's :func:`seislvl.frequency.instrument_ground.instrument_damped_modes`.

A system gives ``m`` and ``ks`` (free coordinates), ``kg`` (per foot and channel),
``basis``, ``stiffness(z)`` and ``feet(z)`` for the ground's impedances ``z``
(:func:`seislvl.frequency.physical.feet_impedances`).  Each mode is the fixed point
``Re lambda(omega) = omega^2`` of ``K(omega) phi = lambda M phi``, with
``Q = Re lambda / Im lambda`` and the damping budget of the energy lost per cycle.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import SolverError
from seislvl.frequency.physical import feet_impedances
from seislvl.ground.site import PhysicalGround

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "DEGENERATE_REL",
    "MAC_MIN",
    "NO_DIRECTION",
    "Q_RESONANT",
    "DampedMode",
    "DampedModes",
    "finish_modes",
    "follow_damped_mode",
    "follow_modes",
]

#: Below this Q a mode is overdamped: it makes no peak in the transfer function (flagged).
Q_RESONANT = 2.0
#: Smallest mass-weighted MAC between successive iterates of a followed mode.
MAC_MIN = 0.9
_BUDGET = ("radiation", "material", "structure")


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
        Direction of the platform's horizontal motion, 0-180 deg from X; NaN (``None`` in
        JSON, ``n/a`` in text) where it is undefined: a mode without horizontal motion of
        the platform (round-off only), or one of a degenerate pair.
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
            "azimuth_deg": None if math.isnan(self.azimuth_deg) else self.azimuth_deg,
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
    half_power_checked
        Whether the half-power check was made.
    """

    modes: tuple[DampedMode, ...]
    ground: PhysicalGround
    flags: tuple[str, ...]
    half_power_checked: bool = True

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
        check = ("checked by the half-power width" if self.half_power_checked
                 else "not checked by the half-power width")  # fmt: skip
        out: dict[str, Any] = {
            "method": "complex eigenvalues of K(omega) phi = lambda M phi at Re lambda = "
            f"omega^2 (fixed point); Q = Re lambda / Im lambda; {check}",
            "ground": ground,
            "modes": [m.to_dict() for m in self.modes],
            "flags": list(self.flags),
        }
        said = {}
        if any(not math.isfinite(m.q) for m in self.modes):
            said["modes.q"] = "null where Q is infinite (no loss: nothing radiates or damps)"
            said["modes.budget"] = "null where Q is infinite (no energy is lost)"
        if any(math.isnan(m.q_half_power) for m in self.modes):
            said["modes.q_half_power"] = (
                "null where the half-power check was not made or found no -3 dB points"
            )
        if any(math.isnan(m.azimuth_deg) for m in self.modes):
            said["modes.azimuth_deg"] = ("null for a mode without horizontal platform motion, "
                                         "or one of a degenerate pair")  # fmt: skip
        if said:
            out["null_values"] = said
        return out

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
            az = "n/a" if math.isnan(m.azimuth_deg) else f"{m.azimuth_deg:.1f}"
            lines.append(f"{m.freq_hz:9.4g} {m.q:8.4g} {hp:>9} {az:>8}  {shares}  {m.label}")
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
#: as one degenerate plane (and :func:`follow_modes` gives them no direction).
DEGENERATE_REL = 1e-8
#: A mode whose platform translation in the horizontal plane is below this share of its
#: largest coordinate has no direction (it is round-off: a vertical or a yaw mode).
NO_DIRECTION = 1e-8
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


def finish_modes(modes: list[DampedMode], ground: PhysicalGround, flags: list[str], *,
                 checked: bool = True) -> DampedModes:  # fmt: skip
    """The modes by frequency, an overdamped one (Q below :data:`Q_RESONANT`) flagged, as
    :class:`DampedModes` (``checked``: whether the half-power check was made)."""
    modes.sort(key=lambda m: m.freq_hz)
    for m in modes:
        if m.q < Q_RESONANT:
            flags.append(f"{m.freq_hz:.4g} Hz ({m.label}): Q {m.q:.3g} below {Q_RESONANT:g}, "
                         "overdamped: no resonance peak there")  # fmt: skip
    return DampedModes(tuple(modes), ground, tuple(dict.fromkeys(flags)), checked)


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
        hx, hy = q_full[horizontal[0]].real, q_full[horizontal[1]].real
        if math.hypot(hx, hy) <= NO_DIRECTION * np.max(np.abs(q_full)):
            az = math.nan  # no horizontal motion of the platform but round-off
        else:
            az = math.degrees(math.atan2(hy, hx)) % 180.0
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
    lams = [g[1] for g in found]
    for i in range(len(modes)):
        for j in range(i + 1, len(modes)):
            if abs(lams[i] - lams[j]) <= DEGENERATE_REL * abs(lams[i]):
                for k in (i, j):
                    modes[k] = dataclasses.replace(modes[k], azimuth_deg=math.nan)
                flags.append(f"{modes[i].freq_hz:.4g} Hz: modes {modes[i].label} and "
                             f"{modes[j].label} are degenerate: their directions are "
                             "undefined")  # fmt: skip
    return modes
