"""Eigenmodes of the LVL model: frequencies, mass-normalised shapes and labels (Sect. 4.2).

The generalised eigenproblem ``K phi = omega^2 M phi`` is solved with
:func:`scipy.linalg.eigh` on the null space of the rigid-link constraints
(:func:`seislvl.model.matrices.constraint_matrix`).  Each mode gets a label from where its kinetic
energy sits (platform translation X/Y/Z, rocking about X/Y, yaw, or a leg's horizontal,
vertical or tilt motion), the platform's share of the modal kinetic energy, and, for modes with
platform horizontal motion, the azimuth of that motion.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from seislvl.errors import SeislvlError
from seislvl.frames import rotate_horizontal
from seislvl.model.config import LVLConfig
from seislvl.model.matrices import constraint_matrix, dof_names, mass_matrix, stiffness_matrix
from seislvl.model.reduction import constrained_reduction

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "VISIBILITY_RATIO",
    "Modes",
    "eigenmodes",
    "horizontal_pair_indices",
    "solve_modes",
]

_ZERO_TOL = 1e-13  # |eigenvalue| below this fraction of the largest: round-off, set to 0
_DEGENERATE_TOL = 1e-7
_AXIS_TOL_DEG = 1.0  # a mode within this of X or Y is labelled by the axis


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
    """

    frequencies_hz: NDArray[np.float64]
    shapes: NDArray[np.float64]
    dof_names: tuple[str, ...]
    labels: tuple[str, ...]
    energy: NDArray[np.float64]
    mass_shapes: NDArray[np.float64]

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

        NaN for modes without platform horizontal motion.
        """
        ix, iy = self.dof_names.index("platform ux"), self.dof_names.index("platform uy")
        ux, uy = self.shapes[ix], self.shapes[iy]
        sign = np.where(ux != 0, np.sign(ux), 1.0)  # an axis, not a vector: fold to ux >= 0
        az = np.degrees(np.arctan2(sign * uy, sign * ux))
        az = np.where(np.abs(az) < 1e-9, 0.0, az) % 180.0  # -1e-18 deg is 0, not 180
        return np.where(self.platform_horizontal_share > 1e-6, az, np.nan)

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

    def horizontal_pair(self) -> tuple[int, int]:
        """Indices of the two horizontal resonances, lower frequency first.

        The rule of :func:`horizontal_pair_indices` (see there): the most horizontal mode,
        and the mode of the perpendicular coupled system that is nearest to it in frequency
        among that system's clearly horizontal modes.

        Raises
        ------
        SeislvlError
            With fewer than two modes.
        """
        if len(self) < 2:
            raise SeislvlError("fewer than two modes: no horizontal pair")
        h, mh = self.horizontal_shares()
        return horizontal_pair_indices(self.frequencies_hz, h, mh)

    @property
    def horizontal_frequencies_hz(self) -> NDArray[np.float64]:
        """Frequencies of :meth:`horizontal_pair` [Hz], shape (2,)."""
        return self.frequencies_hz[list(self.horizontal_pair())]

    def count_below(self, freq_hz: float) -> int:
        """Number of modes with frequency below ``freq_hz`` (rigid-body modes included)."""
        return int(np.count_nonzero(self.frequencies_hz < freq_hz))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: frequencies, labels, platform shares and directions."""
        d = self.direction_deg
        return {
            "frequencies_hz": self.frequencies_hz.tolist(),
            "labels": list(self.labels),
            "platform_share": self.platform_share.tolist(),
            "horizontal_share": self.platform_horizontal_share.tolist(),
            "horizontal_direction_deg": [None if np.isnan(x) else float(x) for x in d],
            "horizontal_pair": list(self.horizontal_pair()) if len(self) >= 2 else [],
        }

    def format_text(self) -> str:
        """The table the command line prints: every mode's frequency, label, platform and
        horizontal shares and azimuth, the horizontal pair marked ``*``."""
        pair = self.horizontal_pair() if len(self) >= 2 else ()
        direction = self.direction_deg
        width = max([30, *(len(label) for label in self.labels)])
        lines = [
            f"{'mode':>4} {'f [Hz]':>10}  {'label':{width}s} {'platform':>8} {'horiz.':>7} "
            f"{'azimuth':>8}"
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
            mark = " *" if k in pair else ""
            lines.append(
                f"{k + 1:4d} {f:10.2f}  {label:{width}s} {share:8.3f} {hshare:7.3f} {az:>8}{mark}"
            )
        lines.append(
            "* the horizontal resonances (rule: seislvl.model.modes.horizontal_pair_indices); "
            "platform: platform share of kinetic energy; horiz.: share in platform horizontal "
            "translation; azimuth of that translation from +X [deg]"
        )
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format_text()

    def plot(self, ax: Axes | None = None) -> Axes:
        """Frequencies against mode number (Figs. 10 and 11a,
        :func:`seislvl.plotting.plot_modes`); returns the Axes."""
        from seislvl.plotting import plot_modes

        return plot_modes(self, ax=ax)


#: A mode of the second coupled system counts as one of its horizontal resonances when its
#: horizontal share across the first resonance's direction is at least this fraction of the
#: largest such share (its peak in a horizontal sensor is at least half as high).
VISIBILITY_RATIO = 0.5


def horizontal_pair_indices(
    freq_hz: NDArray[np.float64], h: NDArray[np.float64], mh: NDArray[np.float64]
) -> tuple[int, int]:
    """The rule that names the two horizontal resonances among the modes.

    Parameters
    ----------
    freq_hz
        (n,) eigenfrequencies.
    h, mh
        (2, n) platform horizontal translation (ux, uy) of the mass-normalised shapes and the
        same rows of ``M @ shapes`` (see :meth:`Modes.horizontal_shares`).

    Returns
    -------
    (int, int)
        Indices of the pair, lower frequency first.

    Notes
    -----
    A horizontal sensor on the platform sees a mode in proportion to its share of kinetic
    energy in platform horizontal translation, ``s = h . mh`` (the shares of all modes sum to
    exactly 2, one per horizontal direction).  The rule:

    1. the first resonance ``p`` is the mode with the largest share; its azimuth fixes the
       first horizontal axis ``n``;
    2. every other mode's share across that axis, ``b = (n_perp . h)(n_perp . mh)``, measures
       how much it belongs to the perpendicular coupled system (on a symmetric tripod:
       translation along ``n_perp`` with rocking about ``n``);
    3. the second resonance is, among the modes with ``b >= VISIBILITY_RATIO * max(b)``, the
       one nearest in frequency to ``p``.

    Where the centre of gravity lies above the legs' attachment plane, translation and
    rocking hybridise (veering, Sect. 5.1) and each coupled system has two branches of
    comparable share.  Step 3 then takes the partner of ``p`` on the same branch (the
    near-degenerate mode of the other system) instead of the other system's most horizontal
    mode on the other branch, so a symmetric tripod's pair stays a pair.  Away from veering,
    step 3 picks the most horizontal mode of the other system, as a ranking by share would.
    """
    s = (h * mh).sum(axis=0)
    p = int(np.argmax(s))
    az_deg = math.degrees(math.atan2(float(h[1, p]), float(h[0, p])))
    # components across p's axis: the second axis of the frame turned to p's azimuth
    b = rotate_horizontal(h, az_deg)[1] * rotate_horizontal(mh, az_deg)[1]
    b[p] = -np.inf
    top = float(np.max(b))
    if not top > 1e-12:  # nothing moves across p's axis: take the next most horizontal mode
        s2 = s.copy()
        s2[p] = -np.inf
        q = int(np.argmax(s2))
    else:
        cand = np.flatnonzero(b >= VISIBILITY_RATIO * top)
        dist = np.abs(freq_hz[cand] - freq_hz[p])
        q = int(cand[np.lexsort((-b[cand], dist))[0]])
    return (min(p, q), max(p, q))


_KINDS = {"ux": 0, "uy": 0, "uz": 1, "rx": 2, "ry": 2, "rz": 3}
_KIND_NAMES = ("horizontal", "vertical", "tilt", "yaw")


@functools.lru_cache(maxsize=8)
def _dof_groups(names: tuple[str, ...]) -> tuple[tuple[str, ...], NDArray[np.float64], dict]:
    """Bodies, a (bodies x 4 kinds, n_dof) grouping matrix and each DOF's index by name."""
    bodies = tuple(dict.fromkeys(name.split()[0] for name in names))
    group = np.zeros((4 * len(bodies), len(names)))
    for j, name in enumerate(names):
        body, comp = name.split()
        group[4 * bodies.index(body) + _KINDS[comp], j] = 1.0
    return bodies, group, {name: j for j, name in enumerate(names)}


def _labels(names: tuple[str, ...], energy: NDArray, phi: NDArray) -> tuple[str, ...]:
    bodies, group, index = _dof_groups(names)
    n = energy.shape[1]
    e = (group @ energy).reshape(len(bodies), 4, n)  # (body, kind, mode)
    body_of = np.argmax(e.sum(axis=1), axis=0)
    kind_of = np.argmax(e[body_of, :, np.arange(n)], axis=1)

    def axis(a: str, b: str) -> list[str]:
        """'X', 'Y' or 'azimuth N deg' of the horizontal vector (phi[a], phi[b])."""
        ja, jb = index.get(f"platform {a}"), index.get(f"platform {b}")
        if ja is None or jb is None:
            return ["X" if jb is None else "Y"] * n
        out = []
        for x, y in zip(phi[ja].tolist(), phi[jb].tolist(), strict=True):
            az = math.degrees(math.atan2(y, x)) % 180.0
            if min(az, 180.0 - az) <= _AXIS_TOL_DEG:
                out.append("X")
            elif abs(az - 90.0) <= _AXIS_TOL_DEG:
                out.append("Y")
            else:
                out.append(f"azimuth {az:.0f} deg")
        return out

    trans, rock = axis("ux", "uy"), axis("rx", "ry")
    labels = []
    for mode, (b, kind) in enumerate(zip(body_of.tolist(), kind_of.tolist(), strict=True)):
        body = bodies[b]
        if body != "platform":
            labels.append(f"{body[:3]} {body[3:]} {_KIND_NAMES[kind]}")
        elif kind == 0:
            t = trans[mode]
            labels.append(
                f"platform translation {t}"
                if len(t) == 1
                else f"platform horizontal translation, {t}"
            )
        elif kind == 1:
            labels.append("platform translation Z")
        elif kind == 2:
            r = rock[mode]
            labels.append(
                f"platform rocking about {r}" if len(r) == 1 else f"platform rocking, axis {r}"
            )
        else:
            labels.append("platform yaw")
    return tuple(labels)


def _align_degenerate(lam: NDArray, phi: NDArray, m: NDArray, names: tuple[str, ...]) -> None:
    """Fix the basis of exactly degenerate pairs with platform horizontal motion: the first
    mode of the pair gets no platform uy motion."""
    _, _, index = _dof_groups(names)
    ix, iy = index["platform ux"], index["platform uy"]
    floor = 1e-12 * max(float(np.max(np.abs(lam))), 1e-300)
    close = np.diff(lam) <= _DEGENERATE_TOL * np.maximum(np.abs(lam[:-1]), floor)
    if not close.any():
        return
    horizontal = m[ix, ix] * phi[ix] ** 2 + m[iy, iy] * phi[iy] ** 2 > 0.1  # energy share
    candidates = np.flatnonzero(close & horizontal[:-1] & horizontal[1:])
    for k in candidates:
        if k > 0 and close[k - 1] and k - 1 in candidates:
            continue  # already paired with the previous mode
        h = phi[[ix, iy]][:, [k, k + 1]]
        # the pair's plane turned about the vertical so that its first mode has no uy
        a = math.degrees(math.atan2(-h[1, 0], h[1, 1]))
        phi[:, [k, k + 1]] = rotate_horizontal(phi[:, [k, k + 1]].T, a).T


def solve_modes(
    m: NDArray[np.float64],
    k: NDArray[np.float64],
    c: NDArray[np.float64] | None = None,
    *,
    names: tuple[str, ...],
) -> Modes:
    """Solve ``K phi = omega^2 M phi`` subject to ``C phi = 0``.

    Parameters
    ----------
    m, k
        Mass and stiffness matrices, (n, n), symmetric; ``m`` positive definite.
    c
        Constraint rows (n_c, n) or ``None``.
    names
        DOF names, length n.

    Returns
    -------
    Modes
        ``n - rank(C)`` modes.

    Raises
    ------
    SeislvlError
        If an eigenvalue is negative beyond round-off (``K`` not positive semi-definite).
    """
    if c is not None and c.shape[0]:
        red = constrained_reduction(c)  # rigid links: the free coordinates (Eqs. 1-13)
        basis, mr, kr = red.basis, red.reduce(m), red.reduce(k)
    else:
        basis, mr, kr = None, m, k
    n_modes = mr.shape[0]
    if n_modes == 0:
        empty = np.zeros((m.shape[0], 0))
        return Modes(np.zeros(0), empty, names, (), empty, empty)
    lam, psi = scipy.linalg.eigh(kr, mr, check_finite=False)
    phi = psi if basis is None else basis @ psi
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    if lam[0] < -_ZERO_TOL * scale:
        raise SeislvlError(f"stiffness matrix is not positive semi-definite (eigenvalue {lam[0]})")
    lam = np.where(lam < _ZERO_TOL * scale, 0.0, lam)
    _align_degenerate(lam, phi, m, names)
    big = np.argmax(np.abs(phi), axis=0)
    phi *= np.sign(phi[big, np.arange(n_modes)])
    m_phi = m @ phi
    energy = phi * m_phi
    freqs = np.sqrt(lam) / (2.0 * np.pi)
    labels = _labels(names, energy, phi)
    return Modes(freqs, phi, names, labels, energy, m_phi)


def eigenmodes(config: LVLConfig, *, rotations: bool = True) -> Modes:
    """Eigenmodes of the LVL model for one configuration.

    Parameters
    ----------
    config
        The LVL configuration.
    rotations
        ``True``: the 21-DOF model (Sect. 4.1); ``False``: the 12-DOF translation-only model
        of the first validation steps (Sect. 4.2, Fig. 10 a-e).

    Returns
    -------
    Modes
        21 (or 12) modes less one per rigid-link constraint.

    Notes
    -----
    Eq. 14 of the paper solves the same problem with Matlab's ``eig``.
    """
    return solve_modes(
        mass_matrix(config, rotations=rotations),
        stiffness_matrix(config, rotations=rotations),
        constraint_matrix(config, rotations=rotations),
        names=dof_names(rotations=rotations),
    )
