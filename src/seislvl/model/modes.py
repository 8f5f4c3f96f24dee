"""Eigenmodes of the LVL model: frequencies, mass-normalised shapes and labels (Sect. 4.2).

The generalised eigenproblem ``K phi = omega^2 M phi`` (Eq. 14 without damping) is solved on
the null space of the rigid-link constraints
(:func:`seislvl.model.matrices.constraint_matrix`).  :func:`eigenmodes` uses the springs'
factored form ``K = B^T W B`` (:func:`seislvl.model.matrices.link_rows`): with
``M = L L^T``, the squared singular values of ``sqrt(W) B L^-T`` are the eigenvalues and its
right singular vectors the shapes.  With the ground torque ``C_g`` up to 1e6 N m/rad the leg
tilt modes reach ~30 kHz, ``lambda_max / lambda ~ 1e7``, and a symmetric eigensolver on
``L^-1 K L^-T`` is off by ``eps lambda_max``: 1e-9 relative on a platform frequency and
``eps lambda_max / gap`` on a shape: more than a degree on the direction of a pair split by
4e-9 (tested).  The singular values are good to about ``eps sqrt(lambda_max / lambda)`` (they agree
with the batched solver's condensed problem to 1e-11 or better, tested), and so are the shapes'
directions to that over the gap (within 1e-3 degrees of 50-digit arithmetic for a pair split
by 1e-9, tested).  :func:`solve_modes` solves given matrices with
:func:`scipy.linalg.eigh`.

Each mode gets a label from where its kinetic energy sits (platform translation X/Y/Z, rocking
about X/Y, yaw, or a leg's horizontal, vertical or tilt motion), the platform's share of the
modal kinetic energy, the azimuth of its platform horizontal motion, the share of its strain
energy in the lossy foot-ground links and its participation in rigid ground translation; the
last two give the peak a horizontal sensor sees (:mod:`seislvl.model.horizontal`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from seislvl.errors import ConfigError, SeislvlError, SolverError
from seislvl.frames import rotate_horizontal
from seislvl.model.config import LVLConfig
from seislvl.model.horizontal import (
    HorizontalPair,
    degenerate_pairs,
    horizontal_pair_indices,
    own_peak_per_q,
    peak_per_q,
)
from seislvl.model.labels import mode_labels
from seislvl.model.matrices import (
    constraint_matrix,
    dof_indices,
    dof_names,
    ground_link_mask,
    link_rows,
    link_stiffness,
    mass_matrix,
)
from seislvl.model.reduction import constrained_reduction

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "Modes",
    "eigenmodes",
    "solve_link_modes",
    "solve_modes",
]

_ZERO_TOL = 1e-13  # |eigenvalue| below this fraction of the largest: round-off, set to 0
_HORIZONTAL = 0.1  # a degenerate pair is turned onto +X if both have this horizontal share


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
        unit Q along its azimuth, and the pair with its margin (``horizontal_resonances``)."""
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

    def plot(self, ax: Axes | None = None) -> Axes:
        """Frequencies against mode number (Figs. 10 and 11a,
        :func:`seislvl.plotting.plot_modes`); returns the Axes."""
        from seislvl.plotting import plot_modes

        return plot_modes(self, ax=ax)


def _align_degenerate(
    close: NDArray[np.bool_], phi: NDArray, m: NDArray, names: tuple[str, ...]
) -> None:
    """Fix the basis of degenerate pairs with platform horizontal motion by a convention (their
    directions are reported undefined): the first mode of the pair gets no platform uy.
    ``close``: (n - 1,) mode ``k`` degenerate with mode ``k + 1``."""
    ix, iy = names.index("platform ux"), names.index("platform uy")
    if not close.any():
        return
    horizontal = m[ix, ix] * phi[ix] ** 2 + m[iy, iy] * phi[iy] ** 2 > _HORIZONTAL
    candidates = np.flatnonzero(close & horizontal[:-1] & horizontal[1:])
    for k in candidates:
        if k > 0 and close[k - 1] and k - 1 in candidates:
            continue  # already paired with the previous mode
        h = phi[[ix, iy]][:, [k, k + 1]]
        # the pair's plane turned about the vertical so that its first mode has no uy
        a = math.degrees(math.atan2(-h[1, 0], h[1, 1]))
        phi[:, [k, k + 1]] = rotate_horizontal(phi[:, [k, k + 1]].T, a).T


def _finish(
    lam: NDArray,
    phi: NDArray,
    m: NDArray,
    strain_ground: Callable[[NDArray], NDArray],
    names: tuple[str, ...],
) -> Modes:
    """Zero the round-off eigenvalues, fix degenerate bases and signs, label;
    ``strain_ground(phi)`` gives twice each mode's strain energy in the lossy links."""
    n_modes = lam.size
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    lam = np.where(lam < _ZERO_TOL * scale, 0.0, lam)
    freqs = np.sqrt(lam) / (2.0 * np.pi)
    close = degenerate_pairs(freqs)
    _align_degenerate(np.diagonal(close, 1), phi, m, names)
    big = np.argmax(np.abs(phi), axis=0)
    phi *= np.sign(phi[big, np.arange(n_modes)])
    m_phi = m @ phi
    energy = phi * m_phi
    degenerate = close.any(axis=1)
    labels = mode_labels(names, energy, phi, degenerate)
    ground = strain_ground(phi)
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(lam > 0, ground / lam, 0.0)
    return Modes(freqs, phi, names, labels, energy, m_phi, np.clip(share, 0.0, 1.0), degenerate)


def _empty(names: tuple[str, ...], n_dof: int) -> Modes:
    empty = np.zeros((n_dof, 0))
    return Modes(np.zeros(0), empty, names, (), empty, empty, np.zeros(0), np.zeros(0, bool))


def solve_modes(
    m: NDArray[np.float64],
    k: NDArray[np.float64],
    c: NDArray[np.float64] | None = None,
    *,
    names: tuple[str, ...],
    ground: NDArray[np.float64] | None = None,
) -> Modes:
    """Solve ``K phi = omega^2 M phi`` subject to ``C phi = 0`` with :func:`scipy.linalg.eigh`.

    Parameters
    ----------
    m, k
        Mass and stiffness matrices, (n, n), symmetric; ``m`` positive definite.
    c
        Constraint rows (n_c, n) or ``None``.
    names
        DOF names, length n.
    ground
        The lossy part of ``k`` (the foot-ground links, (n, n)) for
        :attr:`Modes.ground_share`; ``None``: all of ``k`` is lossy.

    Returns
    -------
    Modes
        ``n - rank(C)`` modes.  Its eigenvalues are good to ``eps lambda_max`` (see the
        module docstring); :func:`eigenmodes` is more accurate.

    Raises
    ------
    SolverError
        If the eigensolver fails, or an eigenvalue is negative beyond round-off (``K`` not
        positive semi-definite).
    """
    if c is not None and c.shape[0]:
        red = constrained_reduction(c)  # rigid links: the free coordinates (Eqs. 1-13)
        basis, mr, kr = red.basis, red.reduce(m), red.reduce(k)
    else:
        basis, mr, kr = None, m, k
    if mr.shape[0] == 0:
        return _empty(names, m.shape[0])
    try:
        lam, psi = scipy.linalg.eigh(kr, mr, check_finite=False)
    except np.linalg.LinAlgError as exc:
        raise SolverError(
            f"eigenmodes: the eigenproblem K phi = w^2 M phi failed ({exc})"
        ) from None
    phi = psi if basis is None else basis @ psi
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    if lam[0] < -_ZERO_TOL * scale:
        raise SolverError(f"stiffness matrix is not positive semi-definite (eigenvalue {lam[0]})")
    lossy = k if ground is None else ground
    return _finish(lam, phi, m, lambda p: np.einsum("im,ij,jm->m", p, lossy, p), names)


def solve_link_modes(
    m: NDArray[np.float64],
    rows: NDArray[np.float64],
    weights: NDArray[np.float64],
    c: NDArray[np.float64] | None = None,
    *,
    names: tuple[str, ...],
    lossy: NDArray[np.bool_] | None = None,
) -> Modes:
    """Solve ``B^T W B phi = omega^2 M phi`` subject to ``C phi = 0`` by a singular value
    decomposition (see the module docstring).

    Parameters
    ----------
    m
        Mass matrix, (n, n), symmetric positive definite.
    rows, weights
        The links: ``B`` (n_links, n) and their stiffnesses ``W`` (n_links,), finite and
        >= 0 (rigid links belong in ``c``).
    c
        Constraint rows (n_c, n) or ``None``.
    names
        DOF names, length n.
    lossy
        (n_links,) the links whose forces carry the ground's loss, for
        :attr:`Modes.ground_share`; ``None``: all.

    Returns
    -------
    Modes
        ``n - rank(C)`` modes.

    Raises
    ------
    ConfigError
        For stiffnesses that are not finite and >= 0, or mis-shaped links.
    SolverError
        If the mass matrix cannot be factored or the SVD fails.
    """
    if rows.ndim != 2 or weights.shape != (rows.shape[0],) or rows.shape[1] != m.shape[0]:
        raise ConfigError(
            "rows/weights", (rows.shape, weights.shape), "(n_links, n) and (n_links,)"
        )
    if not np.all(np.isfinite(weights) & (weights >= 0)):
        raise ConfigError("weights", "a negative or non-finite stiffness", "finite and >= 0")
    if lossy is not None and np.shape(lossy) != weights.shape:
        raise ConfigError("lossy", np.shape(lossy), f"shape {weights.shape}")
    keep = weights > 0
    a = np.sqrt(weights[keep])[:, None] * rows[keep]
    if c is not None and c.shape[0]:
        basis = constrained_reduction(c).basis
        a, mr = a @ basis, basis.T @ m @ basis
    else:
        basis, mr = None, m
    r = mr.shape[0]
    if r == 0:
        return _empty(names, m.shape[0])
    try:
        lower = np.linalg.cholesky(mr)
        g = scipy.linalg.solve_triangular(lower, a.T, lower=True, check_finite=False).T
        _, sigma, vt = scipy.linalg.svd(g, full_matrices=True, check_finite=False)
    except np.linalg.LinAlgError as exc:
        raise SolverError(
            f"eigenmodes: the factored stiffness could not be solved ({exc})"
        ) from None
    lam = np.zeros(r)
    lam[: sigma.size] = sigma**2
    order = np.argsort(lam, kind="stable")
    psi = scipy.linalg.solve_triangular(lower.T, vt.T[:, order], lower=False, check_finite=False)
    phi = psi if basis is None else basis @ psi
    mask = np.ones(weights.size, dtype=bool) if lossy is None else lossy
    ground_rows = np.sqrt(weights[keep & mask])[:, None] * rows[keep & mask]
    return _finish(lam[order], phi, m, lambda p: ((ground_rows @ p) ** 2).sum(axis=0), names)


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
        21 (or 12) modes less one per rigid-link constraint, solved by
        :func:`solve_link_modes` (eigenvalues to ~``eps sqrt(lambda_max / lambda)``).

    Notes
    -----
    Eq. 14 of the paper solves the same problem with Matlab's ``eig``;
    ``stiffness_matrix(config) = B^T W B`` over the finite links.
    """
    w = link_stiffness(config)
    finite = np.isfinite(w)
    cols = dof_indices(rotations=rotations)
    return solve_link_modes(
        mass_matrix(config, rotations=rotations),
        link_rows(config)[:, cols],
        np.where(finite, w, 0.0),
        constraint_matrix(config, rotations=rotations),
        names=dof_names(rotations=rotations),
        lossy=ground_link_mask(),
    )
