"""The answer of the batched forward model: the two horizontal modes of N parameter sets
(:func:`seislvl.ground.forward.horizontal_modes`), with their margins, flags, ground shares
and, given the links' loss, their quality factors; and the compiled solver's columns it is
made of (:class:`PairColumns`, :func:`seislvl.ground.kernel.certified_pairs`)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import SeislvlDeprecationWarning

__all__ = ["Q_COUPLING_LIMIT", "HorizontalModes", "PairColumns"]

if TYPE_CHECKING:
    from matplotlib.axes import Axes

#: Estimated relative change of a mode's Q by the loss's coupling to the other modes above
#: which the draw's Q is flagged (:attr:`HorizontalModes.q_coupled`): its first-order Q is
#: then not certified to this precision.
Q_COUPLING_LIMIT = 1e-2


@dataclass(frozen=True)
class HorizontalModes:
    """The two horizontal platform modes of N parameter sets, with their margins.

    Attributes
    ----------
    horizontal_frequencies_hz
        (N, 2) lower and upper frequency [Hz] (``freq_hz`` was its old name: it still works
        for one release and warns).
    direction_deg
        (N, 2) azimuth of their platform translation from +X, in [0, 180) degrees, as
        :attr:`seislvl.model.modes.Modes.direction_deg`; NaN for a degenerate pair.
    margin
        (N, 2, 2) for the lower and the upper resonance, the share and peak fractions of its
        runner-up (:class:`seislvl.model.horizontal.HorizontalPair`); NaN where no other mode
        has a tenth of its share.
    ambiguous
        (N,) a third resonance within a factor of 2 in share and peak (or a pair member
        degenerate with another mode): the pair is the rule's choice among three.
    degenerate
        (N,) the pair is degenerate: its directions are undefined.
    n_fallback
        Draws whose certificate failed and that the 21-DOF solver solved instead.
    ground_share
        (N, 2) the ground's share of each mode's strain energy, as
        :attr:`seislvl.model.modes.Modes.ground_share` (its loss factor with one ground Q
        is ``ground_share / Q``), or None if no loss was given.
    quality_factor
        (N, 2) each mode's Q with the links' :class:`~seislvl.ground.link_loss.LinkLoss`
        (the modal strain energy method, :mod:`seislvl.ground.loss_lanes`), or None if no
        loss was given.
    q_coupling
        (N,) estimated relative change of the pair's Q by the loss's coupling of each mode
        to the others (:mod:`seislvl.ground.loss_lanes`; the larger of the two), or None.
    """

    horizontal_frequencies_hz: NDArray[np.float64]
    direction_deg: NDArray[np.float64]
    margin: NDArray[np.float64]
    ambiguous: NDArray[np.bool_]
    degenerate: NDArray[np.bool_]
    n_fallback: int = 0
    ground_share: NDArray[np.float64] | None = None
    quality_factor: NDArray[np.float64] | None = None
    q_coupling: NDArray[np.float64] | None = None

    @property
    def q_coupled(self) -> NDArray[np.bool_] | None:
        """(N,) draws whose Q the loss's coupling of the modes may change by more than
        :data:`Q_COUPLING_LIMIT` (relative; or that the estimate cannot bound), or None
        without a loss."""
        return None if self.q_coupling is None else ~(self.q_coupling <= Q_COUPLING_LIMIT)

    @property
    def freq_hz(self) -> NDArray[np.float64]:
        """The old name of :attr:`horizontal_frequencies_hz` (it warns)."""
        warnings.warn(
            "HorizontalModes.freq_hz is deprecated: use horizontal_frequencies_hz",
            SeislvlDeprecationWarning,
            stacklevel=2,
        )
        return self.horizontal_frequencies_hz

    def __len__(self) -> int:
        return int(self.horizontal_frequencies_hz.shape[0])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view: every draw's frequencies, azimuths, margins and flags (``None``
        for an undefined azimuth or a margin without a runner-up), the fallbacks, and with a
        loss the shares, Q (``None`` for a lossless mode's infinite Q) and estimates
        (``None`` where the estimate cannot bound the change: infinite)."""

        def plain(a: NDArray) -> list:
            return np.where(np.isfinite(a), a, None).tolist()

        loss = {}
        if self.quality_factor is not None:
            loss = {
                "ground_share": plain(self.ground_share),
                "n_q_coupled": int(self.q_coupled.sum()),
                "quality_factor": plain(self.quality_factor),
                "q_coupling": plain(self.q_coupling),
            }
        return {
            "n_draws": len(self),
            "n_fallback": self.n_fallback,
            "n_ambiguous": int(self.ambiguous.sum()),
            "n_degenerate": int(self.degenerate.sum()),
            "horizontal_frequencies_hz": self.horizontal_frequencies_hz.tolist(),
            "direction_deg": plain(self.direction_deg),
            "margin": plain(self.margin),
            "ambiguous": self.ambiguous.tolist(),
            "degenerate": self.degenerate.tolist(),
            **loss,
        }

    def format_text(self) -> str:
        """The number of draws, fallbacks and flagged pairs and the range of each frequency."""
        lines = [
            f"horizontal modes of {len(self)} ground parameter sets "
            f"({self.n_fallback} solved by the 21-DOF solver; {int(self.ambiguous.sum())} "
            f"ambiguous, a third resonance within a factor of 2; {int(self.degenerate.sum())} "
            "degenerate, no direction)"
        ]
        if len(self):
            for k, name in enumerate(("lower", "upper")):
                f = self.horizontal_frequencies_hz[:, k]
                lines.append(
                    f"  {name}: {np.min(f):.3f}-{np.max(f):.3f} Hz (median {np.median(f):.3f})"
                )
                if self.quality_factor is not None:
                    q = self.quality_factor[:, k]
                    lines.append(
                        f"    Q {np.min(q):.4g}-{np.max(q):.4g} (median {np.median(q):.4g})"
                    )
            if self.quality_factor is not None:
                lines.append(
                    f"  {int(self.q_coupled.sum())} draws whose Q the modes' coupling may "
                    f"change by more than {Q_COUPLING_LIMIT:g} (modal strain energy, first order)"
                )
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """Upper against lower frequency of every draw, coloured by the lower mode's azimuth,
        ambiguous pairs ringed; returns the Plot."""

        if ax is None:
            ax = new_figure((5.0, 4.5)).subplots()
        sc = ax.scatter(
            self.horizontal_frequencies_hz[:, 0],
            self.horizontal_frequencies_hz[:, 1],
            c=self.direction_deg[:, 0],
            s=4,
            cmap="twilight",
            vmin=0.0,
            vmax=180.0,
            plotnonfinite=True,
        )
        if self.ambiguous.any():
            ax.scatter(
                self.horizontal_frequencies_hz[self.ambiguous, 0],
                self.horizontal_frequencies_hz[self.ambiguous, 1],
                s=16,
                facecolors="none",
                edgecolors="k",
                linewidths=0.5,
                label="ambiguous (a third resonance)",
            )
            ax.legend(fontsize="x-small")
        ax.figure.colorbar(sc, ax=ax, label="azimuth of the lower mode [deg]")
        ax.set_xlabel("lower horizontal frequency [Hz]")
        ax.set_ylabel("upper horizontal frequency [Hz]")
        ax.set_title(
            f"{len(self)} draws, {self.n_fallback} fallbacks, "
            f"{int(self.ambiguous.sum())} ambiguous",
            fontsize="small",
        )
        ax.grid(True, alpha=0.3)
        return ax


class PairColumns(NamedTuple):
    """What :func:`seislvl.ground.kernel.certified_pairs` returns per draw, each field an
    array of its own (C-contiguous: the result's fields are these arrays, not strided copies
    of one table).  A field not written has no rows: all but the frequencies where
    ``frequencies_only``, the three of the modal loss without a loss (margins not computed
    are NaN)."""

    #: (N, 2) lower and upper frequency [Hz].
    frequency_hz: NDArray[np.float64]
    #: (N, 2) their azimuths [deg] (NaN for a degenerate pair).
    direction_deg: NDArray[np.float64]
    #: (N, 4) the share and peak fractions of the lower and of the upper resonance's
    #: runner-up (NaN without one).
    margin: NDArray[np.float64]
    #: (N,) the flags (1 ambiguous, 2 degenerate), as floats (NaN where not certified).
    flags: NDArray[np.float64]
    #: (N, 2) with a loss, the ground's share of the lower and the upper mode's strain
    #: energy (:mod:`seislvl.ground.loss_lanes`).
    ground_share: NDArray[np.float64]
    #: (N, 2) with a loss, their loss factors (1 / Q).
    loss_factor: NDArray[np.float64]
    #: (N,) with a loss, the estimated relative change of their Q by the loss's coupling of
    #: the modes (the larger of the two).
    q_change: NDArray[np.float64]

    def stacked(self) -> NDArray[np.float64]:
        """The fields side by side, (N, 14) in the order above (NaN for a field without
        rows)."""
        n = self.frequency_hz.shape[0]
        out = np.full((n, 14), np.nan)
        out[:, :2] = self.frequency_hz
        fields = (
            (2, self.direction_deg),
            (4, self.margin),
            (9, self.ground_share),
            (11, self.loss_factor),
        )
        for lo, field in fields:
            if field.shape[0]:
                out[:, lo : lo + field.shape[1]] = field
        if self.flags.shape[0]:
            out[:, 8] = self.flags
        if self.q_change.shape[0]:
            out[:, 13] = self.q_change
        return out
