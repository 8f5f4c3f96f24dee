"""The horizontal resonances among the eigenmodes: which modes a horizontal sensor sees.

The paper names "the two horizontal resonance frequencies" (Sect. 5.1, Table 1, Eq. 18) but
not how to tell them from the other 19 modes.  A horizontal sensor on the platform sees a
mode through two quantities, both computed per mode by :mod:`seislvl.model.modes`:

* its **share** of kinetic energy in the platform's horizontal translation along the
  sensor's axis ``n``, ``a(n) = (n . h)(n . mh)`` (``h`` the platform ux, uy of the
  mass-normalised shape, ``mh`` the same rows of ``M phi``); over all modes the shares along
  any axis sum to exactly 1;
* its **peak**: the resonant gain of the transfer function of Eq. 14 from rigid ground motion
  along ``n`` to the platform's translation along ``n``, in the single-mode approximation.
  Writing the platform motion as the ground's rigid translation plus a relative motion driven
  by the inertia force, mode ``k`` contributes ``phi_k Gamma_k omega^2 / (omega_k^2 (1 +
  i eta_k) - omega^2)`` with the participation ``Gamma_k(n) = phi_k^T M r_n`` (``r_n`` the
  rigid translation along ``n``) and the loss factor ``eta_k = epsilon_k / Q`` (the ground's
  ``(1 + i/Q)`` loss acts on the share ``epsilon_k`` of the mode's strain energy that lies in
  the foot-ground links).  At ``omega_k`` its gain is ``Q |n . phi_k| |Gamma_k(n)| /
  epsilon_k``; :func:`peak_per_q` is that divided by Q, so the rule does not depend on Q.

The peak is the single-mode estimate: where another mode lies within the half-power width
(``f epsilon / Q``) along the same axis, the transfer function's peak is higher (the two
add).  The peak alone is not enough: with loss only in the ground, a mode whose strain sits
in the lossless platform-leg springs has a small ``epsilon`` and can peak very high while it
barely moves the platform.  The rule therefore gates by share and chooses by peak:

1. the first resonance ``p``: among the modes whose total horizontal share ``s = a(x) + a(y)``
   is at least :data:`VISIBILITY_RATIO` of the largest, the one with the highest peak along
   its own azimuth;
2. the second ``q``: with ``n_perp`` perpendicular to ``p``'s azimuth, among the other modes
   whose share across ``p`` is at least :data:`VISIBILITY_RATIO` of the largest such share,
   the one with the highest peak across ``p``.  (If nothing moves across ``p``, the next most
   horizontal mode.)  No mode has both a larger share across ``p`` and a larger peak than
   ``q`` (such a mode would pass the gate and win it);
3. the **margin** of each of the two, along its own azimuth: among the modes outside the
   pair whose share is at least :data:`CONTENDER_SHARE` of the resonance's own, the
   **runner-up** is the one that comes closest to it in share and peak together (the largest
   ``min(share fraction, peak fraction)``); the margin is that runner-up's share and peak as
   fractions of the resonance's.  A runner-up within a factor of two in both
   (:data:`AMBIGUITY_RATIO`) is a third resonance carrying horizontal motion: the pair is
   flagged **ambiguous** and the runner-up is named in :attr:`HorizontalPair.extra`;
4. a pair split by less than :data:`DEGENERATE_REL_GAP` (relative, in ``omega^2``) is
   **degenerate**: its basis is a convention (:mod:`seislvl.model.modes` turns its first mode
   onto +X), so its directions are undefined.  A pair member degenerate with a mode outside
   the pair makes the choice a convention too: flagged ambiguous.

:func:`seislvl.ground.forward.horizontal_modes` applies the same rule, certified, to many
ground parameter sets at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from seislvl.canvas import Plot, new_figure, returns_plot
from seislvl.errors import ConfigError
from seislvl.frames import rotate_horizontal

if TYPE_CHECKING:
    from collections.abc import Iterator

    from matplotlib.axes import Axes

__all__ = [
    "AMBIGUITY_RATIO",
    "CONTENDER_SHARE",
    "DEGENERATE_REL_GAP",
    "VISIBILITY_RATIO",
    "HorizontalPair",
    "degenerate_pairs",
    "horizontal_pair_indices",
    "own_peak_per_q",
    "peak_per_q",
    "share_along",
]

#: Gate of steps 1 and 2: a mode is a candidate when its share is at least this fraction of
#: the largest (a share below half the largest does not make a resonance a sensor picks).
VISIBILITY_RATIO = 0.5
#: A runner-up within this factor of a resonance in both share and peak makes the pair
#: ambiguous ("within a factor of 2").
AMBIGUITY_RATIO = 0.5
#: Modes with less than this fraction of a resonance's share along its azimuth are no
#: contenders for it: their margin is not reported (a tenth of the share is far below the
#: ambiguity limit, and the share sums certify it in the batched solver).
CONTENDER_SHARE = 0.1
#: Relative gap in omega^2 below which two modes are degenerate: well above the solvers'
#: eigenvalue errors (``eps sqrt(lambda_max / lambda)`` for :func:`seislvl.model.eigenmodes`,
#: the two solvers agree to 1e-11 or better, tested), and below the splits the Table 2
#: inertia gives a symmetric tripod (``benchmarks/bench_forward.py`` prints the smallest).
DEGENERATE_REL_GAP = 1e-11


def _along(v: NDArray[np.float64], az_deg: float) -> NDArray[np.float64]:
    """Components of (2, n) horizontal vectors along the axis at ``az_deg`` (the first axis of
    the frame turned by it, :func:`seislvl.frames.rotate_horizontal`)."""
    return rotate_horizontal(v, az_deg)[0]


def degenerate_pairs(freq_hz: NDArray[np.float64]) -> NDArray[np.bool_]:
    """(n, n): True for two different modes split by less than :data:`DEGENERATE_REL_GAP`
    (relative, in omega^2, to the larger)."""
    lam = (2 * np.pi * np.asarray(freq_hz, dtype=float)) ** 2
    close = np.abs(lam[:, None] - lam[None, :]) <= DEGENERATE_REL_GAP * np.maximum(
        lam[:, None], lam[None, :]
    )
    np.fill_diagonal(close, False)
    return close


def share_along(h: NDArray[np.float64], mh: NDArray[np.float64], az_deg: float) -> NDArray:
    """Share of each mode's kinetic energy in platform translation along ``az_deg``, (n,).

    Parameters
    ----------
    h, mh
        (2, n) platform ux, uy rows of the mass-normalised shapes and of ``M @ shapes``.
    az_deg
        Azimuth of the axis from +X [deg].
    """
    return _along(h, az_deg) * _along(mh, az_deg)


def peak_per_q(
    h: NDArray[np.float64],
    gamma: NDArray[np.float64],
    ground_share: NDArray[np.float64],
    az_deg: float,
) -> NDArray[np.float64]:
    """Single-mode resonant gain along ``az_deg`` divided by Q, ``|n.h| |n.Gamma| / eps``, (n,).

    Parameters
    ----------
    h
        (2, n) platform ux, uy of the mass-normalised shapes.
    gamma
        (2, n) participation of each mode in rigid ground translation along X and Y,
        ``phi^T M r_x``, ``phi^T M r_y`` [kg^1/2].
    ground_share
        (n,) share of each mode's strain energy in the lossy foot-ground links (0-1).
    az_deg
        Azimuth of the sensor and of the ground motion from +X [deg].

    Returns
    -------
    ndarray
        ``inf`` for a mode with no strain in the ground that moves along the axis (no loss:
        an undamped resonance), 0 for one that does not move along it.
    """
    num = np.abs(_along(h, az_deg)) * np.abs(_along(gamma, az_deg))
    with np.errstate(divide="ignore", invalid="ignore"):
        out = num / ground_share
    return np.where(num == 0, 0.0, out)


def own_peak_per_q(
    h: NDArray[np.float64], gamma: NDArray[np.float64], ground_share: NDArray[np.float64]
) -> NDArray[np.float64]:
    """:func:`peak_per_q` of each mode along its own azimuth ``n = h / |h|``, (n,):
    ``|h . Gamma| / eps`` (0 for a mode without platform horizontal motion).

    Parameters
    ----------
    h, gamma, ground_share
        As for :func:`peak_per_q`.

    Returns
    -------
    ndarray
        (n,) the peak over Q of each mode.
    """
    num = np.abs((h * gamma).sum(axis=0))
    with np.errstate(divide="ignore", invalid="ignore"):
        out = num / ground_share
    return np.where(num == 0, 0.0, out)


def _ratio(a: float, b: float) -> float:
    """``a / b`` for peaks that may be infinite (two undamped resonances are equal)."""
    if math.isinf(a) and math.isinf(b):
        return 1.0
    if b == 0:
        return math.inf if a > 0 else 1.0
    return a / b


@dataclass(frozen=True)
class HorizontalPair:
    """The two horizontal resonances among the modes, with their margin.

    Iterating gives the two indices (``i, j = pair``), lower frequency first.

    Attributes
    ----------
    indices
        The pair's mode indices, lower frequency first.
    margin
        (2, 2): for each of the two (in the order of ``indices``), its runner-up's share and
        peak as fractions of its own, along its azimuth; NaN where no mode outside the pair
        has :data:`CONTENDER_SHARE` of its share.
    runner_up
        (2,) the runner-ups' indices, -1 where there is none.
    ambiguous
        A runner-up is within a factor of two in share and peak (three resonances carry
        horizontal motion), or a pair member is degenerate with a mode outside the pair.
    degenerate
        The two are degenerate (split below :data:`DEGENERATE_REL_GAP`): no direction.
    extra
        Indices of the modes that make the pair ambiguous (the third resonance).
    frequencies_hz
        The pair's frequencies [Hz], lower first.
    first
        Which of the two is the first resonance (step 1), whose azimuth fixes the axis
        across which the second was chosen.
    """

    indices: tuple[int, int]
    margin: NDArray[np.float64]
    runner_up: tuple[int, int]
    ambiguous: bool
    degenerate: bool
    extra: tuple[int, ...]
    frequencies_hz: tuple[float, float]
    first: int

    def __iter__(self) -> Iterator[int]:
        return iter(self.indices)

    @property
    def reason(self) -> str:
        """Why the pair is flagged, in one sentence ('' when it is not)."""
        parts, named = [], set()
        for k, r, (fs, fp) in zip(self.indices, self.runner_up, self.margin, strict=True):
            if r >= 0 and min(fs, fp) >= AMBIGUITY_RATIO:
                named.add(r)
                parts.append(
                    f"mode {r + 1} reaches {_floor3(fs)} of mode {k + 1}'s share and "
                    f"{_floor3(fp)} of its peak along its azimuth (a third resonance within a "
                    "factor of 2)"
                )
        twins = [k + 1 for k in self.extra if k not in named]
        if twins:
            word = "mode" if len(twins) == 1 else "modes"
            parts.append(f"{word} {', '.join(map(str, twins))} degenerate with a mode of the pair")
        text = "; ".join(parts)
        if self.degenerate:
            text = (text + "; " if text else "") + (
                "the two are degenerate: their directions are undefined"
            )
        return text

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view (indices from 0; ``None`` where a margin has no runner-up)."""
        return {
            "indices": list(self.indices),
            "first": self.first,
            "frequencies_hz": list(self.frequencies_hz),
            "margin": [
                [None if math.isnan(x) else float(x) for x in row] for row in self.margin.tolist()
            ],
            "runner_up": [None if r < 0 else r for r in self.runner_up],
            "ambiguous": self.ambiguous,
            "degenerate": self.degenerate,
            "extra": list(self.extra),
            "reason": self.reason,
        }

    def format_text(self) -> str:
        """One line per resonance with its margin, and the flag with its reason."""
        lines = []
        for k, r, (fs, fp), f in zip(
            self.indices, self.runner_up, self.margin, self.frequencies_hz, strict=True
        ):
            if r < 0:
                tail = "no other mode has a tenth of its share along its azimuth"
            else:
                tail = (
                    f"runner-up mode {r + 1}: {_floor3(fs)} of its share, {_floor3(fp)} of its peak"
                )
            lines.append(f"mode {k + 1} at {f:.2f} Hz: {tail}")
        if self.ambiguous or self.degenerate:
            lines.append(("ambiguous: " if self.ambiguous else "") + self.reason)
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    @returns_plot
    def plot(self, ax: Axes | None = None) -> Plot:
        """The pair's margins as bars (share and peak fractions of each runner-up), the
        ambiguity limit dashed; returns the Plot."""

        if ax is None:
            ax = new_figure((4.5, 3.0)).subplots()
        x = np.arange(2)
        m = np.nan_to_num(self.margin, nan=0.0, posinf=10.0)
        ax.bar(x - 0.18, m[:, 0], 0.36, label="share fraction")
        ax.bar(x + 0.18, m[:, 1], 0.36, label="peak fraction")
        for k in np.flatnonzero(np.isnan(self.margin[:, 0])):
            ax.text(k, 0.02, "no contender", ha="center", fontsize="x-small")
        ax.axhline(AMBIGUITY_RATIO, color="k", ls="--", lw=0.8, label="ambiguous above")
        ax.set_xticks(x, [f"mode {k + 1}" for k in self.indices])
        ax.set_ylabel("runner-up / resonance")
        ax.set_title("ambiguous" if self.ambiguous else "unambiguous", fontsize="small")
        ax.legend(fontsize="x-small")
        return ax


def _floor3(x: float) -> str:
    """A fraction to three decimals, rounded down: 0.4996 prints as 0.499, not as the 0.500
    that would read as the ambiguity limit reached."""
    return "inf" if math.isinf(x) else f"{math.floor(x * 1000.0) / 1000.0:.3f}"


def _unit_azimuth(h: NDArray[np.float64], k: int) -> float:
    return math.degrees(math.atan2(float(h[1, k]), float(h[0, k])))


def _runner_up(
    k: int, pair: tuple[int, int], h: NDArray, mh: NDArray, gamma: NDArray, eps: NDArray
) -> tuple[int, float, float]:
    """Runner-up of resonance ``k`` along its azimuth: index, share and peak fractions."""
    az = _unit_azimuth(h, k)
    a = share_along(h, mh, az)
    peak = peak_per_q(h, gamma, eps, az)
    best, best_key, fs, fp = -1, -math.inf, math.nan, math.nan
    for j in range(a.size):
        if j in pair or not a[j] >= CONTENDER_SHARE * a[k]:
            continue
        sj, pj = float(a[j] / a[k]), _ratio(float(peak[j]), float(peak[k]))
        key = min(sj, pj)
        if key > best_key:
            best, best_key, fs, fp = j, key, sj, pj
    return best, fs, fp


def _argmax_in(mask: NDArray[np.bool_], first: NDArray, second: NDArray) -> int:
    """Index of the largest ``first`` among ``mask`` (ties by ``second``)."""
    cand = np.flatnonzero(mask)
    return int(cand[np.lexsort((-second[cand], -first[cand]))[0]])


def horizontal_pair_indices(
    freq_hz: NDArray[np.float64],
    h: NDArray[np.float64],
    mh: NDArray[np.float64],
    gamma: NDArray[np.float64] | None = None,
    ground_share: NDArray[np.float64] | None = None,
) -> HorizontalPair:
    """The rule that names the two horizontal resonances among the modes (module docstring).

    Parameters
    ----------
    freq_hz
        (n,) eigenfrequencies [Hz], ascending.
    h, mh
        (2, n) platform horizontal translation (ux, uy) of the mass-normalised shapes and the
        same rows of ``M @ shapes`` (see :meth:`seislvl.model.modes.Modes.horizontal_shares`).
    gamma
        (2, n) participation in rigid ground translation along X and Y (see
        :meth:`seislvl.model.modes.Modes.participation`); default ``mh`` (the platform's part
        only).
    ground_share
        (n,) share of each mode's strain energy in the lossy foot-ground links; default 1
        (all strain lossy).

    Returns
    -------
    HorizontalPair
        Iterates as the two indices, lower frequency first.

    Raises
    ------
    ConfigError
        With fewer than two modes or arrays of mismatched shapes.
    """
    f = np.asarray(freq_hz, dtype=float)
    n = f.size
    gamma = mh if gamma is None else np.asarray(gamma, dtype=float)
    eps = np.ones(n) if ground_share is None else np.asarray(ground_share, dtype=float)
    if n < 2:
        raise ConfigError("modes", n, "at least two modes for a horizontal pair")
    for name, arr, shape in (("h", h, (2, n)), ("mh", mh, (2, n)), ("gamma", gamma, (2, n))):
        if np.shape(arr) != shape:
            raise ConfigError(name, np.shape(arr), f"shape {shape}")
    if eps.shape != (n,):
        raise ConfigError("ground_share", eps.shape, f"shape ({n},)")
    for name, arr in (("freq_hz", f), ("h", h), ("mh", mh), ("gamma", gamma)):
        if not np.all(np.isfinite(arr)):
            raise ConfigError(name, "a non-finite value", "finite values")
    if np.any(f < 0) or np.any(np.diff(f) < 0):
        raise ConfigError("freq_hz", "unsorted or negative", "ascending values >= 0")
    if not np.all((eps >= 0) & (eps <= 1)):
        raise ConfigError("ground_share", "a value outside 0-1", "shares from 0 to 1")
    s = (h * mh).sum(axis=0)
    own = own_peak_per_q(h, gamma, eps)
    p = _argmax_in(s >= VISIBILITY_RATIO * float(np.max(s)), own, s)
    az = _unit_azimuth(h, p)
    b = share_along(h, mh, az + 90.0)
    b[p] = -np.inf
    top = float(np.max(b))
    if not top > 1e-12:  # nothing moves across p: take the next most horizontal mode
        s2 = s.copy()
        s2[p] = -np.inf
        q = int(np.argmax(s2))
    else:
        across = peak_per_q(h, gamma, eps, az + 90.0)
        q = _argmax_in(b >= VISIBILITY_RATIO * top, across, b)
    pair = (min(p, q), max(p, q))
    runners, margin, extra = [], np.full((2, 2), np.nan), []
    for slot, k in enumerate(pair):
        r, fs, fp = _runner_up(k, pair, h, mh, gamma, eps)
        runners.append(r)
        margin[slot] = fs, fp
        if r >= 0 and min(fs, fp) >= AMBIGUITY_RATIO and r not in extra:
            extra.append(r)
    close = degenerate_pairs(f)
    degenerate = bool(close[pair[0], pair[1]])
    for k in pair:
        for j in np.flatnonzero(close[k]):
            if int(j) not in pair and int(j) not in extra:
                extra.append(int(j))
    return HorizontalPair(
        indices=pair,
        margin=margin,
        runner_up=(runners[0], runners[1]),
        ambiguous=bool(extra),
        degenerate=degenerate,
        extra=tuple(extra),
        frequencies_hz=(float(f[pair[0]]), float(f[pair[1]])),
        first=p,
    )
