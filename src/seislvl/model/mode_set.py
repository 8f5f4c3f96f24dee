"""The result of a modal solve: :class:`Modes` (Sect. 4.2), its labels, shares, directions,
participations and the horizontal pair.  The solvers are in :mod:`seislvl.model.modes`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, returns_plot
from seislvl.errors import SeislvlError
from seislvl.model.horizontal import (
    HorizontalPair,
    horizontal_pair_indices,
    own_peak_per_q,
    peak_per_q,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["Modes"]


@dataclass(frozen=True)
class Modes:
    """Eigenmodes of one configuration, sorted by frequency.

    Attributes
    ----------
    frequencies_hz
        (n_modes,), >= 0; rigid-body modes are exactly 0.
    shapes
        (n_dof, n_modes), mass-normalised (``shapes.T @ M @ shapes = I``), in the order of
        ``dof_names``; each column's largest component is positive.
    dof_names
        Names of the DOF (see :data:`seislvl.model.matrices.DOF_NAMES`).
    labels
        One label per mode.
    energy
        (n_dof, n_modes) share of each mode's kinetic energy per DOF (columns sum to 1).
    mass_shapes
        (n_dof, n_modes) ``M @ shapes`` (``energy = shapes * mass_shapes``).
    ground_share
        (n_modes,) share of each mode's strain energy in the foot-ground links, whose forces
        carry the ground's loss ``(1 + i/Q)`` (Sect. 4.1): the mode's loss factor is
        ``ground_share / Q``.  0 for rigid-body modes.
    degenerate
        (n_modes,) True for the modes of a pair split by less than
        :data:`seislvl.model.horizontal.DEGENERATE_REL_GAP`: their basis is a convention and
        their directions are undefined.
    """

    frequencies_hz: NDArray[np.float64]
    shapes: NDArray[np.float64]
    dof_names: tuple[str, ...]
    labels: tuple[str, ...]
    energy: NDArray[np.float64]
    mass_shapes: NDArray[np.float64]
    ground_share: NDArray[np.float64]
    degenerate: NDArray[np.bool_]

    def __len__(self) -> int:
        return self.frequencies_hz.size

    def share(self, prefix: str, comps: tuple[str, ...] | None = None) -> NDArray[np.float64]:
        """Share of each mode's kinetic energy in the degrees of freedom whose names start
        with ``prefix`` (``"platform"``, ``"leg1"`` ...), optionally only the components
        ``comps`` (``("ux", "uy")``), (n_modes,)."""
        rows = [
            j
            for j, name in enumerate(self.dof_names)
            if name.startswith(prefix) and (comps is None or name.split()[1] in comps)
        ]
        return self.energy[rows].sum(axis=0) if rows else np.zeros(len(self))

    @property
    def platform_share(self) -> NDArray[np.float64]:
        """Platform's share of each mode's kinetic energy, (n_modes,)."""
        return self.share("platform")

    @property
    def platform_horizontal_share(self) -> NDArray[np.float64]:
        """Share of kinetic energy in the platform's horizontal translation, (n_modes,)."""
        return self.share("platform", ("ux", "uy"))

    @property
    def direction_deg(self) -> NDArray[np.float64]:
        """Azimuth of the platform's horizontal translation (0-180 deg from +X), (n_modes,).

        NaN for modes without platform horizontal motion and for degenerate modes (their
        direction is undefined, see :attr:`degenerate`).
        """
        ix, iy = self.dof_names.index("platform ux"), self.dof_names.index("platform uy")
        ux, uy = self.shapes[ix], self.shapes[iy]
        sign = np.where(ux != 0, np.sign(ux), 1.0)  # an axis, not a vector: fold to ux >= 0
        az = np.degrees(np.arctan2(sign * uy, sign * ux))
        az = np.where(np.abs(az) < 1e-9, 0.0, az) % 180.0  # -1e-18 deg is 0, not 180
        return np.where((self.platform_horizontal_share > 1e-6) & ~self.degenerate, az, np.nan)

    def horizontal_shares(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Platform horizontal translation of each mode and its share of kinetic energy.

        Returns
        -------
        h, mh : ndarray, shape (2, n_modes)
            Rows ``platform ux, uy`` of the mass-normalised shapes and of ``M @ shapes``;
            ``h * mh`` summed over the rows is :attr:`platform_horizontal_share`, and along any
            horizontal unit vector ``n`` the share ``(n @ h) * (n @ mh)`` sums to exactly 1
            over all modes.
        """
        rows = [self.dof_names.index("platform ux"), self.dof_names.index("platform uy")]
        return self.shapes[rows], self.mass_shapes[rows]

    def participation(self) -> NDArray[np.float64]:
        """Participation of each mode in rigid ground translation along X and Y, (2, n_modes).

        ``Gamma_k = phi_k^T M r`` with ``r`` the translation of every body by 1 m along X (Y)
        [kg^1/2]: the sum of the ``ux`` (``uy``) rows of :attr:`mass_shapes`.  For a ground
        moving rigidly along ``n`` the inertia force drives mode ``k`` with ``n . Gamma_k``.
        """
        x = [j for j, name in enumerate(self.dof_names) if name.endswith(" ux")]
        y = [j for j, name in enumerate(self.dof_names) if name.endswith(" uy")]
        return np.array([self.mass_shapes[x].sum(axis=0), self.mass_shapes[y].sum(axis=0)])

    def peak_per_q(self, az_deg: float) -> NDArray[np.float64]:
        """Single-mode resonant gain of each mode along ``az_deg`` divided by the ground's Q,
        (n_modes,): platform translation along the azimuth per rigid ground translation
        along it, at the mode's frequency (:func:`seislvl.model.horizontal.peak_per_q`)."""
        h, _ = self.horizontal_shares()
        return peak_per_q(h, self.participation(), self.ground_share, az_deg)

    def horizontal_resonances(self) -> HorizontalPair:
        """The two horizontal resonances with their margin and flags
        (:func:`seislvl.model.horizontal.horizontal_pair_indices`).

        Raises
        ------
        SeislvlError
            With fewer than two modes.
        """
        if len(self) < 2:
            raise SeislvlError("fewer than two modes: no horizontal pair")
        h, mh = self.horizontal_shares()
        return horizontal_pair_indices(
            self.frequencies_hz, h, mh, self.participation(), self.ground_share
        )

    def horizontal_pair(self) -> tuple[int, int]:
        """Indices of the two horizontal resonances, lower frequency first (the rule of
        :func:`seislvl.model.horizontal.horizontal_pair_indices`; its margin and flags:
        :meth:`horizontal_resonances`).

        Raises
        ------
        SeislvlError
            With fewer than two modes.
        """
        return self.horizontal_resonances().indices

    @property
    def horizontal_frequencies_hz(self) -> NDArray[np.float64]:
        """Frequencies of :meth:`horizontal_pair` [Hz], shape (2,)."""
        return self.frequencies_hz[list(self.horizontal_pair())]

    def count_below(self, freq_hz: float) -> int:
        """Number of modes with frequency below ``freq_hz`` (rigid-body modes included)."""
        return int(np.count_nonzero(self.frequencies_hz < freq_hz))

    def own_peak_per_q(self) -> NDArray[np.float64]:
        """Each mode's :meth:`peak_per_q` along its own azimuth, (n_modes,) (0 without
        platform horizontal motion; :func:`seislvl.model.horizontal.own_peak_per_q`)."""
        h, _ = self.horizontal_shares()
        return own_peak_per_q(h, self.participation(), self.ground_share)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: frequencies, labels, shares, directions, each mode's peak per
        unit Q along its azimuth, and the pair with its margin (``horizontal_resonances``).

        ``horizontal_direction_deg`` is None for a mode without horizontal platform motion or
        a degenerate one (:attr:`direction_deg` is NaN), and ``peak_per_q`` None where it is
        infinite (no ground loss); a ``null_values`` entry then says so."""
        d = self.direction_deg
        peak = self.own_peak_per_q()
        out = {
            "frequencies_hz": self.frequencies_hz.tolist(),
            "labels": list(self.labels),
            "platform_share": self.platform_share.tolist(),
            "horizontal_share": self.platform_horizontal_share.tolist(),
            "horizontal_direction_deg": [None if np.isnan(x) else float(x) for x in d],
            "ground_share": self.ground_share.tolist(),
            "peak_per_q": [None if math.isinf(x) else float(x) for x in peak],
            "degenerate": self.degenerate.tolist(),
            "horizontal_pair": [],
            "horizontal_resonances": None,
        }
        if len(self) >= 2:
            pair = self.horizontal_resonances()
            out["horizontal_pair"] = list(pair.indices)
            out["horizontal_resonances"] = pair.to_dict()
        nulls = {
            "horizontal_direction_deg": (
                "null for a mode without horizontal platform motion, or a degenerate one"
            ),
            "peak_per_q": "null where it is infinite (no ground loss)",
        }
        said = {k: v for k, v in nulls.items() if None in out[k]}
        pair = out["horizontal_resonances"]
        if pair is not None and None in pair["runner_up"]:
            said["horizontal_resonances.margin"] = (
                "null where a resonance has no runner-up mode to be compared with"
            )
            said["horizontal_resonances.runner_up"] = "null: no runner-up mode"
        if said:  # a reader of the JSON sees what a null means
            out["null_values"] = said
        return out

    def format_text(self) -> str:
        """The table the command line prints: every mode's frequency, label, platform and
        horizontal shares, azimuth and peak per unit Q, the pair marked ``*`` and a third
        resonance ``+``, then the pair's margin."""
        pair = self.horizontal_resonances() if len(self) >= 2 else None
        marked = () if pair is None else pair.indices
        extra = () if pair is None else pair.extra
        direction = self.direction_deg
        peak = self.own_peak_per_q()
        width = max([30, *(len(label) for label in self.labels)])
        lines = [
            f"{'mode':>4} {'f [Hz]':>10}  {'label':{width}s} {'platform':>8} {'horiz.':>7} "
            f"{'azimuth':>8} {'peak/Q':>7}"
        ]
        for k, (f, label, share, hshare) in enumerate(
            zip(
                self.frequencies_hz,
                self.labels,
                self.platform_share,
                self.platform_horizontal_share,
                strict=True,
            )
        ):
            az = "" if np.isnan(direction[k]) or hshare < 0.01 else f"{direction[k]:.1f}"
            gain = "" if hshare < 0.01 else f"{peak[k]:.3f}"
            mark = " *" if k in marked else (" +" if k in extra else "")
            lines.append(
                f"{k + 1:4d} {f:10.2f}  {label:{width}s} {share:8.3f} {hshare:7.3f} {az:>8} "
                f"{gain:>7}{mark}"
            )
        lines.append(
            "* the horizontal resonances, + a third one within a factor of 2 (rule: "
            "seislvl.model.horizontal); platform: platform share of kinetic energy; horiz.: "
            "share in platform horizontal translation; azimuth of that translation from +X "
            "[deg]; peak/Q: resonant gain along it per unit ground Q (single mode, Eq. 14)"
        )
        if pair is not None:
            lines.append(pair.format_text())
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """Frequencies against mode number (Figs. 10 and 11a,
        :func:`seislvl.plotting.plot_modes`); returns the Plot."""
        from seislvl.plotting import plot_modes

        return plot_modes(self, ax=ax)
