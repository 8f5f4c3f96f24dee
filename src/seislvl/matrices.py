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

import math

import numpy as np
from numpy.typing import NDArray

from seislvl.bodies import lvl_bodies
from seislvl.config import LVLConfig

__all__ = [
    "DOF_NAMES",
    "N_DOF",
    "TRANSLATION_DOFS",
    "constraint_matrix",
    "dof_indices",
    "dof_names",
    "ground_stiffness_basis",
    "mass_matrix",
    "point_transform",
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
_VERTICAL = np.array([0.0, 0.0, 1.0])


def _leg_slice(i: int) -> slice:
    return slice(6 + 5 * i, 11 + 5 * i)


def dof_indices(*, rotations: bool = True) -> NDArray[np.intp]:
    """Indices into the 21 DOF kept by the model (all, or the 12 translations)."""
    return np.arange(N_DOF) if rotations else np.array(TRANSLATION_DOFS)


def dof_names(*, rotations: bool = True) -> tuple[str, ...]:
    """Names of the DOF kept by the model, in matrix order."""
    return tuple(DOF_NAMES[i] for i in dof_indices(rotations=rotations))


def _skew(r: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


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
    return np.hstack([np.eye(3), -_skew(np.asarray(r, dtype=float))[:, :n_rot]])


def _spring_operators(config: LVLConfig) -> tuple[list, list]:
    """Relative-displacement operators B (3 x 21) of the platform-leg and foot-ground springs."""
    cached = config._cache.get("operators")
    if cached is not None:
        return cached
    b = lvl_bodies(config)
    top, foot = [], []
    for i in range(3):
        leg = _leg_slice(i)
        op = np.zeros((3, N_DOF))
        op[:, _PLATFORM] = point_transform(b.attachment_m[i] - b.platform_cg_m)
        op[:, leg] = -point_transform(b.attachment_m[i] - b.leg_cg_m[i], n_rot=2)
        top.append(op)
        op = np.zeros((3, N_DOF))
        op[:, leg] = point_transform(b.foot_m[i] - b.leg_cg_m[i], n_rot=2)
        foot.append(op)
    config._cache["operators"] = (top, foot)
    return top, foot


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
    b = lvl_bodies(config)
    m = np.zeros((N_DOF, N_DOF))
    m[0:3, 0:3] = b.platform_mass_kg * np.eye(3)
    m[3:6, 3:6] = b.platform_inertia_kg_m2
    for i in range(3):
        s = 6 + 5 * i
        m[s : s + 3, s : s + 3] = b.leg_masses_kg[i] * np.eye(3)
        m[s + 3, s + 3] = m[s + 4, s + 4] = b.leg_tilt_inertia_kg_m2[i]
    return _restrict(m, rotations)


def _add_spring(k: NDArray[np.float64], op: NDArray[np.float64], kh: float, kv: float) -> None:
    if kh and math.isfinite(kh):
        k += kh * (op[0:1].T @ op[0:1] + op[1:2].T @ op[1:2])
    if kv and math.isfinite(kv):
        k += kv * (op[2:3].T @ op[2:3])


def _tilt_operator(i: int) -> NDArray[np.float64]:
    """Relative tilt (rx, ry) of platform and leg ``i``, shape (2, 21)."""
    op = np.zeros((2, N_DOF))
    s = 6 + 5 * i
    op[0, 3], op[1, 4] = 1.0, 1.0
    op[0, s + 3], op[1, s + 4] = -1.0, -1.0
    return op


def structural_stiffness(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Stiffness of the three platform-leg links (Eqs. 2 and 7), finite parts only [N/m].

    Includes the optional platform-leg tilt stiffness ``kr_p`` (zero in the paper's model).

    Returns
    -------
    ndarray, shape (21, 21) or (12, 12)
    """
    top, _ = _spring_operators(config)
    k = np.zeros((N_DOF, N_DOF))
    for i in range(3):
        _add_spring(k, top[i], config.effective_kh_p[i], config.kv_p[i])
        kr = config.kr_p[i]
        if kr and math.isfinite(kr):
            op = _tilt_operator(i)
            k += kr * (op.T @ op)
    return _restrict(k, rotations)


def ground_stiffness_basis(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Unit ground-stiffness matrices, one per foot and parameter (Eqs. 5, 10).

    ``K_ground = sum_i kv_g[i] G[i, 0] + kh_g[i] G[i, 1] + c_g[i] G[i, 2]``.

    Returns
    -------
    ndarray, shape (3 feet, 3 parameters [kv_g, kh_g, c_g], n, n)
        With ``n`` = 21 (or 12 without rotations, where the ``c_g`` matrices are zero).
    """
    cached = config._cache.get("ground_basis")
    if cached is None:
        _, foot = _spring_operators(config)
        cached = np.zeros((3, 3, N_DOF, N_DOF))
        for i in range(3):
            op = foot[i]
            cached[i, 0] = op[2:3].T @ op[2:3]
            cached[i, 1] = op[0:1].T @ op[0:1] + op[1:2].T @ op[1:2]
            s = 6 + 5 * i
            cached[i, 2, s + 3, s + 3] = cached[i, 2, s + 4, s + 4] = 1.0
        cached.flags.writeable = False
        config._cache["ground_basis"] = cached
    if rotations:
        return cached
    idx = np.array(TRANSLATION_DOFS)
    return cached[:, :, idx][:, :, :, idx]


def stiffness_matrix(config: LVLConfig, *, rotations: bool = True) -> NDArray[np.float64]:
    """Stiffness matrix [K] of the model (Eqs. 2-10), finite springs only [N/m, N m/rad].

    Springs with infinite stiffness are rigid links: they appear in
    :func:`constraint_matrix`, not here.

    Returns
    -------
    ndarray, shape (21, 21) or (12, 12)
        Symmetric positive semi-definite.
    """
    k = structural_stiffness(config)
    _, foot = _spring_operators(config)
    for i in range(3):
        _add_spring(k, foot[i], config.kh_g[i], config.kv_g[i])
        c = config.c_g[i]
        if c and math.isfinite(c):
            s = 6 + 5 * i
            k[s + 3, s + 3] += c
            k[s + 4, s + 4] += c
    return _restrict(k, rotations)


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
    top, foot = _spring_operators(config)
    rows = []
    for i in range(3):
        for op, kh, kv in (
            (top[i], config.effective_kh_p[i], config.kv_p[i]),
            (foot[i], config.kh_g[i], config.kv_g[i]),
        ):
            if kh == math.inf:
                rows.extend([op[0], op[1]])
            if kv == math.inf:
                rows.append(op[2])
        if rotations and config.kr_p[i] == math.inf:
            rows.extend(_tilt_operator(i))
        if rotations and config.c_g[i] == math.inf:
            s = 6 + 5 * i
            for c in (3, 4):
                row = np.zeros(N_DOF)
                row[s + c] = 1.0
                rows.append(row)
    c = np.array(rows).reshape(-1, N_DOF)
    if not rotations:
        c = c[:, np.array(TRANSLATION_DOFS)]
    return c[np.any(c != 0, axis=1)]
