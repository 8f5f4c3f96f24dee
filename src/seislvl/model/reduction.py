"""Rigid links as constraints: the reduction of the model to its free coordinates.

The equations of motion of Sect. 4.1 (Eqs. 1-13) hold for the 21 coordinates ``q`` of the
platform and the legs.  A link of infinite stiffness (``math.inf`` in
:class:`seislvl.model.config.LVLConfig`) is not a spring but a constraint: the relative
displacement along the rigid direction is zero, or follows the ground for a rigid foot-ground
link.  :func:`seislvl.model.matrices.constraint_matrix` and
:func:`seislvl.model.matrices.constraint_ground_input` write them as

    C q = G d,

with ``d`` the ground displacement under the feet.  Every solution is

    q = P d + N z,

with ``N`` an orthonormal basis of the null space of ``C`` (``C N = 0``), ``z`` the free
coordinates, and ``P = C^+ G`` the least-norm particular solution (``C P = G``).  Putting this
into ``M q'' + K q = F d`` and projecting on ``N`` (the rigid links do no virtual work) gives
the reduced system

    (N^T M N) z'' + (N^T K N) z = N^T (F - K P) d - (N^T M P) d'',

whose mass matrix is positive definite and whose stiffness keeps the conditioning of the finite
springs: a rigid link costs one coordinate instead of a huge number in ``K``.  The eigenmodes
(:func:`seislvl.model.modes.solve_modes`), the transfer functions
(:func:`seislvl.frequency.transfer.frequency_response`) and the poles and zeros of the
instrument response are all solved in these coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError

__all__ = ["ConstrainedReduction", "constrained_reduction"]


@dataclass(frozen=True)
class ConstrainedReduction:
    """The free coordinates of a constrained model: ``q = P d + N z``.

    Attributes
    ----------
    basis
        ``N``, (n_dof, n_free): orthonormal columns spanning the null space of ``C``; the
        identity when there is no constraint.
    particular
        ``P``, (n_dof, n_in): least-norm solution of ``C P = G`` (zeros without constraints,
        no columns without ground input).
    """

    basis: NDArray[np.float64]
    particular: NDArray[np.float64]

    @property
    def n_free(self) -> int:
        """Number of free coordinates ``z`` (degrees of freedom less independent constraints)."""
        return int(self.basis.shape[1])

    def reduce(self, matrix: ArrayLike) -> NDArray:
        """``N^T A N``: a mass, stiffness or damping matrix in the free coordinates.

        Parameters
        ----------
        matrix
            (n_dof, n_dof), real or complex.

        Returns
        -------
        ndarray, shape (n_free, n_free)
        """
        a = np.asarray(matrix)
        return self.basis.T @ a @ self.basis

    def project(self, vectors: ArrayLike) -> NDArray:
        """``N^T f``: generalised forces (columns) on the free coordinates, (n_free, ...)."""
        return self.basis.T @ np.asarray(vectors)

    def expand(self, z: ArrayLike, d: ArrayLike | None = None) -> NDArray:
        """``q = N z (+ P d)``: the 21 (or 12) coordinates from the free ones.

        Parameters
        ----------
        z
            (n_free, ...) free coordinates.
        d
            (n_in, ...) ground displacements, or ``None`` for the homogeneous part alone.
        """
        q = self.basis @ np.asarray(z)
        return q if d is None else q + self.particular @ np.asarray(d)


def constrained_reduction(
    constraints: ArrayLike, ground_input: ArrayLike | None = None
) -> ConstrainedReduction:
    """Free coordinates of ``C q = G d`` (see the module docstring).

    Parameters
    ----------
    constraints
        ``C``, (n_constraints, n_dof), e.g. :func:`seislvl.model.matrices.constraint_matrix`;
        zero rows for a model without rigid links.
    ground_input
        ``G``, (n_constraints, n_in), e.g. :func:`seislvl.model.matrices.constraint_ground_input`
        (or that times an input map); ``None`` for homogeneous constraints.

    Returns
    -------
    ConstrainedReduction
        ``N`` from :func:`scipy.linalg.null_space` (SVD, so dependent constraint rows are
        harmless) and ``P = pinv(C) G``.

    Raises
    ------
    ConfigError
        If the shapes do not match.
    """
    c = np.asarray(constraints, dtype=float)
    if c.ndim != 2:
        raise ConfigError("constraints", c.shape, "an (n_constraints, n_dof) matrix")
    n_dof = c.shape[1]
    g = np.zeros((c.shape[0], 0)) if ground_input is None else np.asarray(ground_input, float)
    if g.ndim != 2 or g.shape[0] != c.shape[0]:
        raise ConfigError(
            "ground_input", g.shape, f"an ({c.shape[0]}, n_in) matrix, one row per constraint"
        )
    if c.shape[0]:
        basis = scipy.linalg.null_space(c)
        particular = np.linalg.pinv(c) @ g
    else:
        basis, particular = np.eye(n_dof), np.zeros((n_dof, g.shape[1]))
    return ConstrainedReduction(basis, particular)
