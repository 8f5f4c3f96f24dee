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
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from seislvl.errors import ConfigError, SolverError
from seislvl.frames import rotate_horizontal
from seislvl.model.config import LVLConfig
from seislvl.model.horizontal import (
    degenerate_pairs,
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
from seislvl.model.mode_set import Modes
from seislvl.model.reduction import constrained_reduction

if TYPE_CHECKING:
    pass

__all__ = [
    "Modes",
    "eigenmodes",
    "solve_link_modes",
    "solve_modes",
]

_ZERO_TOL = 1e-13  # |eigenvalue| below this fraction of the largest: round-off, set to 0
_HORIZONTAL = 0.1  # a degenerate pair is turned onto +X if both have this horizontal share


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
    """Compute the eigenmodes of the LVL model for one configuration.

    Parameters
    ----------
    config : LVLConfig
        The LVL configuration (masses [kg], lengths [m], stiffnesses [N/m, N m/rad]); its
        ``q`` does not enter (undamped modes).
    rotations : bool, default True
        ``True``: the 21-DOF model (Sect. 4.1); ``False``: the 12-DOF translation-only model
        of the first validation steps (Sect. 4.2, Fig. 10 a-e).

    Returns
    -------
    Modes
        21 (or 12) modes less one per rigid-link constraint, by increasing frequency [Hz],
        with mass-normalised shapes and labels; solved by :func:`solve_link_modes`
        (eigenvalues to ~``eps sqrt(lambda_max / lambda)``).

    Raises
    ------
    ConfigError
        For stiffnesses the solver cannot take (not finite and >= 0 after the rigid links
        are taken out).
    SolverError
        If the mass matrix cannot be factored or the singular value decomposition fails.

    Notes
    -----
    The undamped problem ``K phi = omega^2 M phi`` with the 21 x 21 mass and stiffness
    matrices of Eqs. 1-13 (Sect. 4.1; the modes of Sect. 4.2, Figs. 10-11), whose eigenvector
    basis ``[P]`` and eigenvalues ``[Omega^2]`` the response of Eq. 14 is written in (the
    paper uses Matlab's ``eig``).  ``stiffness_matrix(config) = B^T W B`` over the finite
    links; rigid links (``math.inf``) are eliminated as constraints.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    The horizontal pair of Fig. 13 against the 45.4 Hz of Table 1 row 1:

    >>> from seislvl import eigenmodes, preset_config
    >>> modes = eigenmodes(preset_config("fig13"))
    >>> len(modes)
    21
    >>> [round(float(f), 1) for f in modes.horizontal_frequencies_hz]  # [Hz]
    [45.2, 45.2]
    >>> len(eigenmodes(preset_config("fig13"), rotations=False))  # Fig. 10 a-e
    12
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
