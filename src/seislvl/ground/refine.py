"""Compiled Newton refinement of the batched forward model's start modes.

:func:`newton_refine` refines each of the first ``nref`` start modes of
:func:`seislvl.ground.lanes.guyan_start` by Newton steps on the condensed 6 x 6 problem
``T(lambda) = K(lambda) - lambda`` in the start basis (the module docstring of
:mod:`seislvl.ground.forward`); the steps themselves are the generated loops of
:mod:`seislvl.ground.fused`, which read and write one buffer, whose rows this module
fills and reads.  The lanes are laid out as in :mod:`seislvl.ground.lanes`.
"""

from __future__ import annotations

import numba
import numpy as np

from seislvl.ground.fused import (
    OFFSET,
    ROW,
    ROWS,
    step_0,
    step_1,
    step_2,
    step_3,
    step_4,
    step_5,
)
from seislvl.ground.lanes import CONVERGED, JIT_OPTIONS, LANES, MAX_STEPS, fmax

__all__ = [
    "BUFFER_SIZE",
    "FUSED_SOURCE_SHA256",
    "LANES_SOURCE_SHA256",
    "newton_refine",
    "refine_modes",
]

#: SHA-256 of ``lanes.py`` and of ``fused.py``, whose constants and functions this
#: module's compiled function holds (see :data:`seislvl.ground.certificate.LANES_SOURCE_SHA256`).
LANES_SOURCE_SHA256 = "6af02537a74a459a4a4ce06d7b4e74eb21d1ad0ce3355f73f2f73bcd4646d5f2"
FUSED_SOURCE_SHA256 = "c4f9c8e8d296df9d0a206308c5caf6e3d4d588ab81228b06fde1a48f0283b564"

#: Doubles of the buffer :func:`newton_refine` takes (``ROWS`` rows of ``ROW``).
BUFFER_SIZE = ROWS * ROW

_LAM = OFFSET["lam"]
_KHG = OFFSET["khg"]
_KVG = OFFSET["kvg"]
_CG = OFFSET["cg"]
_GM = OFFSET["gm"]
_Q = OFFSET["q"]
_Y = OFFSET["y"]
_W = OFFSET["w"]
_Z = OFFSET["z"]
_D = OFFSET["d"]
_DK = OFFSET["dk"]
_KE = OFFSET["ke"]
_STEP = OFFSET["step"]


@numba.njit(**JIT_OPTIONS)
def _pk(a, b):
    """Index of (a, b), a <= b, in a packed upper triangle of a 6 x 6 matrix."""
    return a * 6 - (a * (a - 1)) // 2 + b - a


@numba.njit(**JIT_OPTIONS)
def _step(j, buf, legs):
    """The generated Newton step of mode ``j``."""
    if j == 0:
        step_0(buf, legs)
    elif j == 1:
        step_1(buf, legs)
    elif j == 2:
        step_2(buf, legs)
    elif j == 3:
        step_3(buf, legs)
    elif j == 4:
        step_4(buf, legs)
    else:
        step_5(buf, legs)


@numba.njit(**JIT_OPTIONS)
def newton_refine(
    u, khg, kvg, cg, legs, y, lam0, nref, min_steps, lam, s, hx, hy, ke, z, dd, dks, step, buf
):  # fmt: skip
    """``min_steps`` Newton steps (more where needed, up to
    :data:`~seislvl.ground.lanes.MAX_STEPS`) on each of the first ``nref`` start modes ``y``
    (6, 6, LANES) with eigenvalues ``lam0`` (6, LANES).  The last step's size bounds the
    error the certificate allows for; a third step makes it round-off.

    Each step solves the Schur complement of the mode's pivot in ``Y^T T(lambda) Y`` (no
    pivoting: it is dominated by its diagonal, the start's eigenvalue gaps), ``T_RR x_R =
    -T_Rj`` with ``x_j = 1``, and moves ``lambda`` by ``(T x)_j / E``,
    ``E = x^T G x - z^T K' z`` (``z = Y x``, ``G = Y^T Y``).  ``buf`` is the steps' buffer
    (:data:`BUFFER_SIZE` doubles, :mod:`seislvl.ground.fused`).

    Outputs, per mode (first axis) and lane: ``lam``, the share ``s``, the platform
    translation ``hx, hy`` of ``z``, its kinetic energy ``ke``, the vector ``z`` (6, 6, LANES),
    its displacements at the attachments ``dd`` (6, 9, LANES), the legs' ``dk/dlambda``
    ``dks`` (6, 6, LANES: per leg horizontal, vertical) and the last relative Newton step
    ``step``."""
    b = buf.reshape((ROWS, ROW))
    for i in range(3):  # one row of b per loop: the loops writing several were not vectorised
        for ln in range(LANES):
            b[_KHG + i, ln] = khg[i, ln]
        for ln in range(LANES):
            b[_KVG + i, ln] = kvg[i, ln]
        for ln in range(LANES):
            b[_CG + i, ln] = cg[i, ln]
    for r in range(6):
        for m in range(6):
            for ln in range(LANES):
                b[_Y + r * 6 + m, ln] = y[r, m, ln]
    # W = Y^T u (the attachments' displacements per basis vector); packed upper triangles
    # (index _pk(a, b), a <= b) of G = Y^T Y and, per leg, of Y^T (u_x u_x^T + u_y u_y^T) Y
    # and Y^T u_z u_z^T Y, so that Y^T T(lambda) Y = sum k q - lambda G
    for jc in range(9):
        u0, u1, u2, u3, u4, u5 = u[jc, 0], u[jc, 1], u[jc, 2], u[jc, 3], u[jc, 4], u[jc, 5]
        for m in range(6):
            for ln in range(LANES):
                sm = 0.0
                sm += u0 * y[0, m, ln]
                sm += u1 * y[1, m, ln]
                sm += u2 * y[2, m, ln]
                sm += u3 * y[3, m, ln]
                sm += u4 * y[4, m, ln]
                sm += u5 * y[5, m, ln]
                b[_W + jc * 6 + m, ln] = sm
    for a in range(6):
        for c in range(a, 6):
            k = _pk(a, c)
            for ln in range(LANES):
                sm = 0.0
                for r in range(6):
                    sm += y[r, a, ln] * y[r, c, ln]
                b[_GM + k, ln] = sm
            for i in range(3):
                wa = _W + 3 * i * 6 + a
                wc = _W + 3 * i * 6 + c
                qh = _Q + 2 * i * 21 + k
                for ln in range(LANES):
                    b[qh, ln] = b[wa, ln] * b[wc, ln] + b[wa + 6, ln] * b[wc + 6, ln]
                for ln in range(LANES):
                    b[qh + 21, ln] = b[wa + 12, ln] * b[wc + 12, ln]
    refine_modes(
        legs, lam0, 0, nref, min_steps, MAX_STEPS, lam, s, hx, hy, ke, z, dd, dks, step, buf
    )


@numba.njit(**JIT_OPTIONS)
def refine_modes(
    legs, lam0, first, last, min_steps, max_steps, lam, s, hx, hy, ke, z, dd, dks, step, buf,
    vectors=True,
):  # fmt: skip
    """Newton steps on the start modes ``first`` to ``last - 1`` of the buffer ``buf`` that
    :func:`newton_refine` set up: ``min_steps`` or more, up to ``max_steps`` (more only where a
    lane of the block has not converged); outputs as :func:`newton_refine`'s, where
    ``vectors`` is False only ``lam``, ``ke`` and ``dd`` (all the modal loss reads of the
    modes refined for it alone)."""
    b = buf.reshape((ROWS, ROW))
    for j in range(first, last):
        for ln in range(LANES):
            b[_LAM, ln] = lam0[j, ln]
            b[_STEP, ln] = np.inf  # no step yet: the convergence check takes one
        for it in range(max_steps):
            if it >= min_steps:  # another step only where a lane of the block has not converged
                worst = 0.0
                for ln in range(LANES):
                    worst = fmax(worst, abs(b[_STEP, ln]))
                if worst < CONVERGED:
                    break
            _step(j, buf, legs)
        # the mode's vector z = Y x (of the last step)
        for ln in range(LANES):
            lam[j, ln] = b[_LAM, ln]
            ke[j, ln] = b[_KE, ln]
        for c in range(9):
            for ln in range(LANES):
                dd[j, c, ln] = b[_D + c, ln]
        if not vectors:
            continue
        for ln in range(LANES):
            step[j, ln] = b[_STEP, ln]
            hx[j, ln] = b[_Z, ln]
            hy[j, ln] = b[_Z + 1, ln]
            s[j, ln] = (b[_Z, ln] ** 2 + b[_Z + 1, ln] ** 2) / b[_KE, ln]
        for r in range(6):
            for ln in range(LANES):
                z[j, r, ln] = b[_Z + r, ln]
        for c in range(6):
            for ln in range(LANES):
                dks[j, c, ln] = b[_DK + c, ln]
