"""The natural modes of a described instrument (:mod:`seislvl.model.instrument`), from the
general assembler (:mod:`seislvl.model.assembly`): frequencies, shapes and where each mode's
kinetic energy lies, by body and degree of freedom.

The rigid links are eliminated on the null space of their constraints (as
:mod:`seislvl.model.reduction` does for the LVL), and the generalised symmetric eigenproblem
``K phi = omega^2 M phi`` is solved there (:func:`scipy.linalg.eigh`).  A mode's kinetic
energy share of degree of freedom ``i`` is ``phi_i (M phi)_i`` (mass-normalised: they sum
to 1).  Each mode is named by the body and the degree of freedom that hold most of its
energy.

The horizontal pair rule of the LVL (:func:`seislvl.model.horizontal.horizontal_pair_indices`)
is written in what it needs of the modes, and that generalises: the horizontal translation
(``ux``, ``uy``) of the body that carries the sensors (the platform: by default the body
named ``"platform"``) in the shapes and in ``M phi``, each mode's participation in rigid
ground translation (``phi^T M r``, ``r`` every body's ``ux`` or ``uy`` by 1), and its strain
energy share in the links that carry the ground's loss (``phi^T K_ground phi / omega^2``).
:meth:`InstrumentModes.horizontal_resonances` applies it so; on the described LVL it names the
pair :meth:`seislvl.model.modes.Modes.horizontal_resonances` names.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from seislvl.canvas import Plot, as_plot, returns_plot
from seislvl.errors import ConfigError
from seislvl.model.assembly import AssembledInstrument, assemble
from seislvl.model.horizontal import HorizontalPair, horizontal_pair_indices
from seislvl.model.instrument import Instrument
from seislvl.model.reduction import constrained_reduction

__all__ = ["InstrumentModes", "instrument_modes"]


@dataclass(frozen=True)
class InstrumentModes:
    """The modes of an instrument.

    Attributes
    ----------
    name
        The instrument's name.
    dof_names
        ``"body dof"`` of each row of the shapes.
    frequencies_hz
        (n_modes,) natural frequencies, ascending.
    shapes
        (n_dof, n_modes) mass-normalised shapes (``phi^T M phi = 1``).
    energy
        (n_modes, n_dof) each mode's kinetic energy share per degree of freedom (rows sum
        to 1).
    bodies
        The bodies' names, in order.
    mass_shapes
        (n_dof, n_modes) ``M @ shapes``.
    ground_share
        (n_modes,) each mode's share of strain energy in the links that carry the ground's
        loss (0 for a rigid-body mode).
    """

    name: str
    dof_names: tuple[str, ...]
    frequencies_hz: NDArray[np.float64]
    shapes: NDArray[np.float64]
    energy: NDArray[np.float64]
    bodies: tuple[str, ...]
    mass_shapes: NDArray[np.float64]
    ground_share: NDArray[np.float64]

    def participation(self) -> NDArray[np.float64]:
        """(2, n_modes) each mode's participation in rigid ground translation along X and Y,
        ``phi^T M r`` (the sums of the ``ux`` and ``uy`` rows of :attr:`mass_shapes`)."""
        x = [j for j, d in enumerate(self.dof_names) if d.endswith(" ux")]
        y = [j for j, d in enumerate(self.dof_names) if d.endswith(" uy")]
        return np.array([self.mass_shapes[x].sum(axis=0), self.mass_shapes[y].sum(axis=0)])

    def horizontal_pair(self, platform: str = "platform") -> tuple[int, int]:
        """Indices of the two horizontal resonances of ``platform``, lower first
        (:meth:`horizontal_resonances`)."""
        return self.horizontal_resonances(platform).indices

    def horizontal_resonances(self, platform: str = "platform") -> HorizontalPair:
        """The two horizontal resonances of the body ``platform`` (module docstring).

        Raises
        ------
        ConfigError
            If ``platform`` is not a body that keeps ``ux`` and ``uy``.
        """
        names = (f"{platform} ux", f"{platform} uy")
        if not all(n in self.dof_names for n in names):
            raise ConfigError("platform", platform, "a body of the instrument that keeps ux "
                              "and uy")  # fmt: skip
        rows = [self.dof_names.index(n) for n in names]
        return horizontal_pair_indices(self.frequencies_hz, self.shapes[rows],
                                       self.mass_shapes[rows], self.participation(),
                                       self.ground_share)  # fmt: skip

    def body_shares(self) -> NDArray[np.float64]:
        """(n_modes, n_bodies) each mode's kinetic energy share per body."""
        owner = [d.rsplit(" ", 1)[0] for d in self.dof_names]
        return np.stack([self.energy[:, [o == b for o in owner]].sum(axis=1)
                         for b in self.bodies], axis=1)  # fmt: skip

    def dominant(self, mode: int) -> tuple[str, float]:
        """The degree of freedom holding most of ``mode``'s energy, and its share."""
        k = int(np.argmax(self.energy[mode]))
        return self.dof_names[k], float(self.energy[mode, k])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: per mode its frequency, the dominant degree of freedom and each
        body's share."""
        shares = self.body_shares()
        modes = []
        for j, f in enumerate(self.frequencies_hz):
            dof, share = self.dominant(j)
            modes.append({"freq_hz": float(f), "dominant": dof, "dominant_share": share,
                          "body_shares": dict(zip(self.bodies, map(float, shares[j]),
                                                  strict=True))})  # fmt: skip
        out = {"instrument": self.name, "dof_names": list(self.dof_names), "modes": modes}
        pair = self._pair()
        if isinstance(pair, str):
            out["horizontal_pair"] = {"reason": pair}
        else:
            out["horizontal_pair"] = {"indices": list(pair.indices), "freq_hz": [
                float(self.frequencies_hz[i]) for i in pair.indices],
                "ambiguous": pair.ambiguous, "degenerate": pair.degenerate}  # fmt: skip
        return out

    def _pair(self) -> HorizontalPair | str:
        """The pair of a body named ``"platform"``, or why there is none."""
        try:
            return self.horizontal_resonances()
        except ConfigError as exc:  # no platform keeping ux, uy; or too few modes
            return str(exc)

    def format_text(self) -> str:
        """One line per mode: frequency, dominant degree of freedom and its share, and the
        bodies' shares."""
        shares = self.body_shares()
        lines = [f"{self.name}: {len(self.frequencies_hz)} modes ({len(self.dof_names)} DOF)"]
        for j, f in enumerate(self.frequencies_hz):
            dof, share = self.dominant(j)
            parts = ", ".join(
                f"{b} {100 * s:.0f} %"
                for b, s in zip(self.bodies, shares[j], strict=True)
                if s >= 0.01
            )
            lines.append(f"{j + 1:3d} {f:11.4f} Hz  {dof:14s} {100 * share:5.1f} %   {parts}")
        pair = self._pair()
        if isinstance(pair, str):
            lines.append(f"no horizontal pair: {pair}")
        else:
            i, j = pair.indices
            flag = (" (degenerate)" if pair.degenerate else "") + (
                " (ambiguous: a third resonance is close)" if pair.ambiguous else ""
            )
            lines.append(f"horizontal pair of the platform: modes {i + 1} and {j + 1}, "
                         f"{self.frequencies_hz[i]:.4f} and {self.frequencies_hz[j]:.4f} Hz"
                         + flag)  # fmt: skip
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Any = None) -> Plot:
        """Each mode's frequency (log axis) against its index, coloured by the body that
        holds most of its energy; returns the Plot."""
        from seislvl.canvas import new_figure

        if ax is None:
            ax = new_figure((5.0, 3.5)).subplots()
        shares = self.body_shares()
        top = np.argmax(shares, axis=1)
        for b, name in enumerate(self.bodies):
            sel = top == b
            if sel.any():
                ax.semilogy(np.flatnonzero(sel) + 1, self.frequencies_hz[sel], "o", label=name)
        ax.set_xlabel("mode")
        ax.set_ylabel("frequency [Hz]")
        ax.set_title(self.name)
        ax.legend(title="most energy in")
        return as_plot(ax)


def _exact_eigenvalues(a: AssembledInstrument, basis: NDArray, m_r: NDArray,
                       n: int) -> NDArray[np.float64]:  # fmt: skip
    """The eigenvalues as the squared singular values of ``sqrt(W) B N L^-T`` (``K = B^T W
    B`` over the finite links, ``N^T M N = L L^T``), ascending: each to about
    ``eps sqrt(lambda_max / lambda)`` instead of the generalised eigensolver's
    ``eps lambda_max / lambda``, so that a pair degenerate by symmetry stays within the
    rule's degeneracy limit however stiff the other links are."""
    keep = np.isfinite(a.weights) & (a.weights > 0)
    rows = np.sqrt(a.weights[keep])[:, None] * (a.rows[keep] @ basis)
    chol = np.linalg.cholesky(m_r)
    op = scipy.linalg.solve_triangular(chol, rows.T, lower=True).T  # rows @ L^-T
    sig = np.linalg.svd(op, compute_uv=False) if op.size else np.zeros(0)
    lam = np.zeros(n)
    k = min(n, sig.size)
    lam[n - k :] = np.sort(sig[:k] ** 2)
    return lam


def instrument_modes(instrument: Instrument | AssembledInstrument) -> InstrumentModes:
    """The natural modes of ``instrument`` (module docstring).

    Parameters
    ----------
    instrument : Instrument or AssembledInstrument
        The description (assembled here) or its matrices.

    Returns
    -------
    InstrumentModes

    Raises
    ------
    ConfigError
        For a description the assembler refuses.
    """
    a = instrument if isinstance(instrument, AssembledInstrument) else assemble(instrument)
    basis = constrained_reduction(a.constraints).basis
    m_r = basis.T @ a.m @ basis
    lam, v = scipy.linalg.eigh(basis.T @ a.k @ basis, m_r)
    lam = _exact_eigenvalues(a, basis, m_r, lam.size)
    shapes = basis @ v
    m_phi = a.m @ shapes
    energy = (shapes * m_phi).T
    freq = np.sqrt(np.maximum(lam, 0.0)) / (2 * math.pi)
    strain = np.einsum("im,ij,jm->m", shapes, a.k, shapes)
    lossy = np.einsum("im,ij,jm->m", shapes, a.stiffness(ground=True), shapes)
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(strain > 0, np.clip(lossy / strain, 0.0, 1.0), 0.0)
    return InstrumentModes(a.instrument.name, a.dof_names, freq, shapes, energy,
                           tuple(b.name for b in a.instrument.bodies), m_phi, share)  # fmt: skip
