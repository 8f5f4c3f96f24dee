"""Mass and stiffness matrices of the 21-degree-of-freedom LVL model (Sect. 4.1, Eqs. 1-10).

Degrees of freedom (``DOF_NAMES``), all about each body's own centre of gravity:

* platform: translations ``ux, uy, uz`` and rotations ``rx, ry, rz`` (indices 0-5);
* leg ``i`` (1-3): translations ``ux, uy, uz`` and tilts ``rx, ry`` (no rotation about the
  vertical, Sect. 4.1), indices ``6 + 5 (i - 1)`` to ``10 + 5 (i - 1)``.

The displacement of a point ``P`` of a body is ``u + theta x r_P`` (Eqs. 3 and 6), written
``T(r_P) q`` with ``T = [I, -[r_P]_x]``.  Each spring between a platform point and a leg point
(top of the leg, Eq. 7) or between a foot tip and the ground (Eq. 5 with its anisotropic
correction) stores ``1/2 d^T (k_h (I - n n^T) + k_v n n^T) d`` with ``d`` the relative
displacement and ``n`` the vertical, so its stiffness is ``B^T K_s B``.  The ground torque of
Eq. 10 adds ``C_g`` on the two tilts of each leg.  Origin: the assembly centre of gravity.

The stiffness is split into a structural part (platform-leg springs) and a ground part that
is linear in each foot's ``kv_g``, ``kh_g`` and ``c_g`` (:func:`ground_stiffness_basis`), so
later code can scale it by (1 + i/Q) or evaluate many ground parameter sets at once.

Infinite stiffnesses (``math.inf``) are not put into ``K``: they become rows of
:func:`constraint_matrix` (the relative displacement along the rigid direction is zero), and
the eigenproblem is solved on the null space of the constraints, so rigid links do not ruin the
conditioning the way a huge finite number would.

``rotations=False`` gives the translation-only model of the validation of Sect. 4.2 (12 DOF:
all rotations held at zero).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import NDArray

from seislvl.model.bodies import bodies_from_key
from seislvl.model.config import LVLConfig

__all__ = [
    "DOF_NAMES",
    "N_DOF",
    "TRANSLATION_DOFS",
    "constraint_ground_input",
    "constraint_matrix",
    "dof_indices",
    "dof_names",
    "foot_operator",
    "ground_link_mask",
    "ground_stiffness",
    "ground_stiffness_basis",
    "link_rows",
    "link_stiffness",
    "mass_matrix",
    "point_transform",
    "point_transforms",
    "stiffness_matrix",
    "structural_stiffness",
]

N_DOF = 21
DOF_NAMES: tuple[str, ...] = (
    "platform ux",
    "platform uy",
    "platform uz",
    "platform rx",
    "platform ry",
    "platform rz",
) + tuple(f"leg{i} {c}" for i in (1, 2, 3) for c in ("ux", "uy", "uz", "rx", "ry"))
#: Indices of the 12 translational DOF (the translation-only model of Sect. 4.2).
TRANSLATION_DOFS: tuple[int, ...] = (0, 1, 2) + tuple(
    6 + 5 * i + c for i in range(3) for c in range(3)
)
_PLATFORM = slice(0, 6)


def dof_indices(*, rotations: bool = True) -> NDArray[np.intp]:
    """Indices into the 21 DOF kept by the model (all, or the 12 translations)."""
    return np.arange(N_DOF) if rotations else np.array(TRANSLATION_DOFS)


def dof_names(*, rotations: bool = True) -> tuple[str, ...]:
    """Names of the DOF kept by the model, in matrix order."""
    return tuple(DOF_NAMES[i] for i in dof_indices(rotations=rotations))


def point_transform(r: NDArray[np.float64], *, n_rot: int = 3) -> NDArray[np.float64]:
    """``T = [I, -[r]_x]`` mapping a body's (u, theta) to the displacement of point ``r``.

    Parameters
    ----------
    r
        Point relative to the body's centre of gravity [m], shape (3,).
    n_rot
        Number of rotation DOF of the body (3 for the platform, 2 for a leg: rx, ry).

    Returns
    -------
    ndarray, shape (3, 3 + n_rot)
    """
    return point_transforms(np.asarray(r, dtype=float)[None, :])[0, :, : 3 + n_rot]


def point_transforms(r: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`point_transform` for many points at once: (n, 3) -> (n, 3, 6)."""
    x, y, z = r[:, 0], r[:, 1], r[:, 2]
    t = np.zeros((r.shape[0], 3, 6))
    t[:, 0, 0] = t[:, 1, 1] = t[:, 2, 2] = 1.0
    # -[r]_x: theta x r = -r x theta
    t[:, 0, 4], t[:, 0, 5] = z, -y
    t[:, 1, 3], t[:, 1, 5] = -z, x
    t[:, 2, 3], t[:, 2, 4] = y, -x
    return t


# Rows of the link operator, ten per leg: platform-leg spring (x, y, z), foot-ground spring
# (x, y, z), relative tilt of platform and leg (x, y), leg tilt against the ground (x, y).
_ROWS_PER_LEG = 10
_TOP, _FOOT, _REL_TILT, _GROUND_TILT = slice(0, 3), slice(3, 6), slice(6, 8), slice(8, 10)


def link_rows(config: LVLConfig) -> NDArray[np.float64]:
    """The link operator ``B``: relative displacement or rotation of every link, (30, 21).

    Ten rows per leg (legs 1-3): the platform-leg spring at the top of the leg (x, y, z,
    Eq. 7), the foot-ground spring at the foot tip (x, y, z, Eq. 5), the relative tilt of
    platform and leg (x, y; stiffness ``kr_p``) and the leg's tilt against the ground (x, y;
    ``C_g``, Eq. 10).  With ``W`` = :func:`link_stiffness` the stiffness matrix is
    ``K = B^T W B`` over the finite links; the rigid ones are rows of
    :func:`constraint_matrix`.

    Returns
    -------
    ndarray, shape (30, 21)
        Read-only (cached by geometry).
    """
    return _link_rows_cached(config.geometry_key)


@functools.lru_cache(maxsize=1024)
def _link_rows_cached(key: tuple) -> NDArray[np.float64]:
    b = bodies_from_key(key)
    rows = np.zeros((3, _ROWS_PER_LEG, N_DOF))
    top_p = point_transforms(b.attachment_m - b.platform_cg_m)  # (3, 3, 6)
    top_leg = point_transforms(b.attachment_m - b.leg_cg_m)[:, :, :5]
    foot_leg = point_transforms(b.foot_m - b.leg_cg_m)[:, :, :5]
    rows[:, _TOP, _PLATFORM] = top_p
    rows[:, 6, 3] = rows[:, 7, 4] = 1.0
    for i in range(3):
        s = 6 + 5 * i
        rows[i, _TOP, s : s + 5] = -top_leg[i]
        rows[i, _FOOT, s : s + 5] = foot_leg[i]
        rows[i, 6, s + 3] = rows[i, 7, s + 4] = -1.0
        rows[i, 8, s + 3] = rows[i, 9, s + 4] = 1.0
    rows = rows.reshape(3 * _ROWS_PER_LEG, N_DOF)
    rows.flags.writeable = False
    return rows


def link_stiffness(config: LVLConfig) -> NDArray[np.float64]:
    """Stiffness of each row of :func:`link_rows`, shape (30,).

    Per leg: ``kh_p, kh_p, kv_p, kh_g, kh_g, kv_g, kr_p, kr_p, C_g, C_g`` (Table 2 symbols;
    ``kh_p`` as :attr:`~seislvl.model.config.LVLConfig.effective_kh_p`); ``0`` for no link,
    ``math.inf`` for a rigid one.
    """
    w = np.empty((3, _ROWS_PER_LEG))
    w[:, 0] = w[:, 1] = config.effective_kh_p
    w[:, 2] = config.kv_p
    w[:, 3] = w[:, 4] = config.kh_g
    w[:, 5] = config.kv_g
    w[:, 6] = w[:, 7] = config.kr_p
    w[:, 8] = w[:, 9] = config.c_g
    return w.ravel()


def ground_link_mask() -> NDArray[np.bool_]:
    """Which rows of :func:`link_rows` are foot-ground links (springs and torques), (30,).

    These are the links whose elastic forces carry the ground's loss ``(1 + i/Q)`` (Sect. 4.1);
    the platform-leg links are lossless.
    """
    mask = np.zeros((3, _ROWS_PER_LEG), dtype=bool)
    mask[:, _FOOT] = mask[:, _GROUND_TILT] = True
    return mask.ravel()


def _assemble(rows: NDArray[np.float64], weights: NDArray[np.float64]) -> NDArray[np.float64]:
    finite = np.where(np.isfinite(weights), weights, 0.0)
    keep = finite != 0
    r = rows[keep]
    return (r.T * finite[keep]) @ r


def _restrict(matrix: NDArray[np.float64], rotations: bool) -> NDArray[np.float64]:
    if rotations:
        return matrix
    idx = np.array(TRANSLATION_DOFS)
    return matrix[np.ix_(idx, idx)]


def mass_matrix(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Mass matrix [M] of the model (Eqs. 1, 4, 8, 9).

    Parameters
    ----------
    config
        The LVL configuration.
    rotations
        ``False`` for the 12-DOF translation-only model (Sect. 4.2, Fig. 10 a-e).

    Returns
    -------
    ndarray, shape (21, 21) or (12, 12)
        Block diagonal: ``M_p I``, the platform inertia about its CoG, and for each leg
        ``m_i I`` and its tilt inertia [kg, kg m^2].
    """
    return _restrict(_mass_matrix_cached(config.geometry_key).copy(), rotations)


@functools.lru_cache(maxsize=256)
def _mass_matrix_cached(key: tuple) -> NDArray[np.float64]:
    b = bodies_from_key(key)
    m = np.zeros((N_DOF, N_DOF))
    m[0:3, 0:3] = b.platform_mass_kg * np.eye(3)
    m[3:6, 3:6] = b.platform_inertia_kg_m2
    for i in range(3):
        s = 6 + 5 * i
        m[s : s + 3, s : s + 3] = b.leg_masses_kg[i] * np.eye(3)
        m[s + 3, s + 3] = m[s + 4, s + 4] = b.leg_tilt_inertia_kg_m2[i]
    m.flags.writeable = False
    return m


def structural_stiffness(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Stiffness of the three platform-leg links (Eqs. 2 and 7), finite parts only [N/m].

    Includes the optional platform-leg tilt stiffness ``kr_p`` (zero in the paper's model).

    Returns
    -------
    ndarray, shape (21, 21) or (12, 12)
    """
    w = link_stiffness(config).reshape(3, _ROWS_PER_LEG)
    w[:, _FOOT] = w[:, _GROUND_TILT] = 0.0
    return _restrict(_assemble(link_rows(config), w.ravel()), rotations)


def ground_stiffness_basis(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Unit ground-stiffness matrices, one per foot and parameter (Eqs. 5, 10).

    ``K_ground = sum_i kv_g[i] G[i, 0] + kh_g[i] G[i, 1] + c_g[i] G[i, 2]``.

    Returns
    -------
    ndarray, shape (3 feet, 3 parameters [kv_g, kh_g, c_g], n, n)
        With ``n`` = 21 (or 12 without rotations, where the ``c_g`` matrices are zero).
    """
    cached = _ground_basis_cached(config.geometry_key)
    if rotations:
        return cached
    idx = np.array(TRANSLATION_DOFS)
    return cached[:, :, idx][:, :, :, idx]


@functools.lru_cache(maxsize=256)
def _ground_basis_cached(key: tuple) -> NDArray[np.float64]:
    rows = _link_rows_cached(key).reshape(3, _ROWS_PER_LEG, N_DOF)
    basis = np.zeros((3, 3, N_DOF, N_DOF))
    for i in range(3):
        for p, sel in enumerate((slice(5, 6), slice(3, 5), _GROUND_TILT)):
            r = rows[i, sel]
            basis[i, p] = r.T @ r
    basis.flags.writeable = False
    return basis


def ground_stiffness(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Ground part of [K]: the foot-ground springs and torques, finite parts only.

    ``stiffness_matrix = structural_stiffness + ground_stiffness``; transfer functions scale
    this part by (1 + i/Q) (Sect. 4.1).
    """
    w = link_stiffness(config).reshape(3, _ROWS_PER_LEG)
    w[:, _TOP] = w[:, _REL_TILT] = 0.0
    return _restrict(_assemble(link_rows(config), w.ravel()), rotations)


def foot_operator(config: LVLConfig) -> NDArray[np.float64]:
    """Displacement of each foot tip from the 21 DOF, shape (3 feet, 3 [x, y, z], 21)."""
    return link_rows(config).reshape(3, _ROWS_PER_LEG, N_DOF)[:, _FOOT]


def stiffness_matrix(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Stiffness matrix [K] of the model (Eqs. 2-10), finite springs only [N/m, N m/rad].

    Springs with infinite stiffness are rigid links: they appear in
    :func:`constraint_matrix`, not here.

    Returns
    -------
    ndarray, shape (21, 21) or (12, 12)
        Symmetric positive semi-definite.
    """
    return _restrict(_assemble(link_rows(config), link_stiffness(config)), rotations)


def constraint_matrix(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Rigid links (infinite stiffnesses) as linear constraints ``C q = 0``.

    A rigid horizontal (vertical) link forbids relative displacement along X and Y (along Z)
    at the spring's points; a rigid ground torque forbids the leg's tilts; a rigid ``kr_p``
    forbids relative tilt of leg and platform.

    Returns
    -------
    ndarray, shape (n_constraints, 21) or (n_constraints, 12)
        Zero rows when every stiffness is finite.
    """
    rigid = link_stiffness(config) == math.inf
    n = N_DOF if rotations else len(TRANSLATION_DOFS)
    if not rigid.any():
        return np.zeros((0, n))
    c = link_rows(config)[rigid]
    if not rotations:
        c = c[:, np.array(TRANSLATION_DOFS)]
    return c[np.any(c != 0, axis=1)]


def constraint_ground_input(config: LVLConfig) -> NDArray[np.float64]:
    """Right-hand side of the rigid links under ground motion: ``C q = G d``.

    ``d`` holds the ground displacement under each foot, ``(foot1 x, y, z, foot2 x, ...)``.
    A rigid foot-ground link makes the foot follow the ground along that direction; rigid
    structural links and a rigid ground torque (the ground does not rotate) have zero
    right-hand side.

    Returns
    -------
    ndarray, shape (n_constraints, 9)
        Rows in the order of :func:`constraint_matrix` (21-DOF model).
    """
    rigid = link_stiffness(config) == math.inf
    g = np.zeros((3, _ROWS_PER_LEG, 9))
    for i in range(3):
        for c in range(3):
            g[i, 3 + c, 3 * i + c] = 1.0
    return g.reshape(3 * _ROWS_PER_LEG, 9)[rigid]
