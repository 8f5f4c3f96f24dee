"""Batched forward model: the two horizontal resonances for many ground parameter sets.

The inversion of Sect. 5.1 needs the two horizontal platform resonances of the 21-DOF model
(Sect. 4.1, Eqs. 1-13) for very many ground parameter sets.  This module gives exactly what
:meth:`seislvl.model.modes.Modes.horizontal_pair` gives (the rule of
:func:`seislvl.model.modes.horizontal_pair_indices`), for N draws at once, and certifies each
answer;
a draw whose certificate fails is solved again with the 21-DOF solver
(:func:`seislvl.model.modes.eigenmodes`).

Exact condensation of the legs
------------------------------
The mass matrix (Eqs. 1, 4, 8, 9, 11-13) is block diagonal by body and only the legs' springs
depend on the ground (Eqs. 5, 10).  Each leg is joined to the platform by one point spring
(Eqs. 7-9, no moment) and stands on the ground by one point spring and the torque ``C_g``, so
it can be eliminated exactly: its (ux, theta_y), (uy, theta_x) and uz leave, at the attachment
point, a horizontal and a vertical spring whose stiffness depends on ``lambda = omega^2``,

    k_h(lambda) = kh_p - kh_p^2 v^T A(lambda)^-1 v,   v = (1, L/2),
    A = kh_p v v^T + kh_g w w^T + diag(0, C_g) - lambda diag(m, J),   w = (1, -L/2),
    k_v(lambda) = kv_p - kv_p^2 / (kv_p + kv_g - lambda m),

with ``dk/dlambda = -`` (the leg's kinetic energy per unit attachment displacement, squared;
Hellmann-Feynman).  With ``M_p = L L^T`` the platform block of the mass matrix and ``u_ic``
the rows of ``T(r_i) L^-T`` (attachment ``i``, component ``c``), the 21-DOF eigenproblem is the
exact, symmetric, nonlinear 6 x 6 problem

    T(lambda) y = (K(lambda) - lambda I) y = 0,   K(lambda) = sum_ic k_ic(lambda) u_ic u_ic^T,

whose solutions are the 21 modes; ``phi_platform = L^-T y`` and the mode's kinetic energy is
``E = y.y - y^T K'(lambda) y`` (platform plus legs).

Algorithm (per draw, the draws laid out across SIMD lanes)
-----------------------------------------------------------
1. Start: the problem linearised at ``lambda = 0`` (a Guyan pencil),
   ``K(0) y = lambda (I - K'(0)) y``, solved by Cholesky and a few sweeps of cyclic Jacobi:
   six eigenpairs within ~1e-4 in ``lambda`` of the six platform modes, and a basis ``Y`` in
   which ``T(lambda)`` is nearly diagonal.  ``y^T (I - K'(0)) y = 1``, so a start mode's
   horizontal share is ``|y_xy|^2``; the modes are sorted by it.
2. Refinement of the three most horizontal start modes: Newton steps on ``lambda`` (two, more
   in a block where one has not converged), each with one inverse iteration
   ``T(lambda) z = alpha Y^-T e_j`` solved in the basis ``Y`` through the Schur complement of
   the mode's own (nearly singular) pivot, so that nearly degenerate modes keep their
   identity.  The step is ``alpha / E`` (the derivative of ``y^T T(lambda) y`` is ``-E``); two
   steps reach the round-off of ``T`` (~1e-14 relative, free of the leg-tilt stiffness,
   which the condensation removes).
3. The rule of :func:`seislvl.model.modes.horizontal_pair_indices` on the refined modes: the
   share of
   kinetic energy in platform horizontal translation ``s = |y_xy|^2 / E`` (the platform's
   translations and rotations are uncoupled in ``M_p``); ``p = argmax s``;
   ``b = (n_perp . y_xy)^2 / E`` across ``p``'s azimuth; ``q`` the mode nearest to ``p`` in
   frequency among those with ``b >= VISIBILITY_RATIO max b``.
4. The draws whose certificate (below) fails, ~0.3 % over the prior ranges, are solved again
   from a start with twice the Jacobi sweeps, refining all six platform modes; the few that
   still fail are solved with :func:`seislvl.model.modes.eigenmodes`.

Certificate
-----------
The shares of all 21 modes sum to exactly 2 (``sum_modes h h^T = M_p^-1 I`` on the platform's
horizontal translations), and along any horizontal unit vector to exactly 1.  With ``R`` the
refined modes, no other mode can have ``s > 2 - sum_R s`` nor ``b > 1 - sum_R b``.  A draw is
certified when

* every refined mode has converged (Newton's last step below 1e-9 relative), within 1e-3 of
  its start value where some modes are left unrefined, and the refined
  eigenvalues are distinct (relative gap >= 1e-6, unrefined modes taken at their start values
  less 1e-3), but for one pair degenerate to well below the 1e-7 at which
  :mod:`seislvl.model.modes` re-aligns a pair (``_align_degenerate``): that pair's two vectors must
  be distinct (``I - K'``-orthogonal) and are re-aligned the same way when both are clearly
  horizontal in any basis of their plane, or bounded by their plane's largest share when
  neither is; a pair within ``8 eps lambda_max / lambda`` of that threshold (the 21-DOF
  solver's own error on the gap, measured <= 2.6 times this scale) is not certified;
* the eigen-residual ``|T(lambda) z| / (lambda |z|)`` of each returned mode is below 1e-10;
* ``s_p`` exceeds the next refined share and ``2 - sum_R s`` by a margin ``delta`` (or both
  ``p`` and the runner-up exceed the rest by ``delta`` and each, taken as the first
  resonance, names the other); ``1 - sum_R b < VISIBILITY_RATIO max b - delta``; no refined
  ``b`` is within ``delta`` of the threshold; and the nearest candidate is nearer than the
  next by 1e-7 ``f_p``.

``delta = 1e-6 + 10 (eps lambda_max + |step|) / g + 12 (eps lambda_max + |step|) / g_pair``
(``g`` the smallest gap between the refined eigenvalues but the closest pair's, to the
unrefined start values, and half that to the legs' own modes with their top held;
``g_pair`` the closest pair's gap when it is not re-aligned; ``lambda_max`` a bound on the
largest eigenvalue of the 21-DOF problem): it covers the refined shares' error and the
21-DOF solver's own round-off on its shapes, so a certified draw names the same pair as
:meth:`seislvl.model.modes.Modes.horizontal_pair`.  The uncertified draws (a few per 1e5 per-foot
draws, ~6 per 1e4 shared-foot draws on a symmetric tripod, whose two translations are
degenerate to ~1e-7) are solved with :func:`seislvl.model.modes.eigenmodes`; their number is
:attr:`HorizontalModes.n_fallback`.

The kernels are compiled with Numba on first use and cached on disk (``cache=True``).
Requires finite platform-leg stiffnesses and ``kr_p = 0`` (the paper's joint).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from seislvl.errors import ConfigError
from seislvl.model import (
    VISIBILITY_RATIO,
    LVLConfig,
    eigenmodes,
    lvl_bodies,
    mass_matrix,
    point_transforms,
)

__all__ = [
    "ForwardGeometry",
    "HorizontalModes",
    "forward_geometry",
    "horizontal_frequencies",
    "horizontal_modes",
]


@dataclass(frozen=True)
class ForwardGeometry:
    """Everything of a configuration the batched solver needs but the ground parameters.

    Attributes
    ----------
    u
        (9, 6) platform displacement rows at the attachments, ``T(r_i) L^-T`` with
        ``M_p = L L^T`` (legs 1-3 x components x, y, z).
    p_h
        (2, 6) rows of ``L^-T`` giving the platform's x and y translation.
    platform_mass_kg
        Platform mass.
    legs
        (3, 5): per leg ``kh_p, kv_p, m, J_tilt, L/2``.
    config
        The configuration (for the draws solved with the full 21-DOF solver).
    """

    u: NDArray[np.float64]
    p_h: NDArray[np.float64]
    platform_mass_kg: float
    legs: NDArray[np.float64]
    config: LVLConfig


def forward_geometry(config: LVLConfig) -> ForwardGeometry:
    """Precompute the ground-independent part of ``config`` for :func:`horizontal_modes`.

    Raises
    ------
    ConfigError
        If a platform-leg stiffness is infinite or ``kr_p`` is not zero.
    """
    if any(x != 0 for x in config.kr_p):
        raise ConfigError("kr_p", config.kr_p, "0 for the batched solver (the paper's joint)")
    for name, values in (("kh_p", config.effective_kh_p), ("kv_p", config.kv_p)):
        if not all(math.isfinite(x) and x > 0 for x in values):
            raise ConfigError(name, values, "finite and > 0 for the batched solver")
    b = lvl_bodies(config)
    t = point_transforms(b.attachment_m - b.platform_cg_m).reshape(9, 6)
    m_pp = mass_matrix(config)[:6, :6]
    l_inv = np.linalg.inv(np.linalg.cholesky(m_pp))
    legs = np.column_stack(
        [
            config.effective_kh_p,
            config.kv_p,
            b.leg_masses_kg,
            b.leg_tilt_inertia_kg_m2,
            np.array(config.leg_lengths_m) / 2,
        ]
    )
    return ForwardGeometry(
        u=np.ascontiguousarray(t @ l_inv.T),
        p_h=np.ascontiguousarray(l_inv.T[0:2]),
        platform_mass_kg=float(b.platform_mass_kg),
        legs=np.ascontiguousarray(legs),
        config=config,
    )


# ---------------------------------------------------------------------------------------------
# Compiled kernel.  Every array's last axis runs over _W draws ("lanes") and every loop over
# lanes is innermost and branch-free, so that the compiler vectorises across draws.

_W = 128  # draws per SIMD block
_EPS = 2.220446049250313e-16
_JIT = {"cache": True, "error_model": "numpy", "fastmath": {"contract"}}
_CONVERGED = 1e-9  # relative size of the last Newton step
_DISTINCT = 1e-6  # smallest relative gap between refined eigenvalues
_RESIDUAL = 1e-10  # eigen-residual of a returned mode, relative
_MARGIN = 1e-6  # floor of the margin on shares
_TIE_F = 1e-7  # margin on the frequency distances of step 3, relative to f_p
_TOP_MIN = 1e-3  # below this, the rule's branch "nothing moves across p": not certified
_SWEEPS = 3  # Jacobi sweeps of the start (twice as many for the draws refined again)
_START = 1e-3  # bound on the start's relative error, for the gaps to unrefined modes
_MAX_STEPS = 4  # Newton steps per mode (two, more where a lane has not converged)
_DEGENERATE = 1e-7  # seislvl.model.modes re-aligns modes closer than this (relative)
_HORIZONTAL = 0.1  # ... if both have at least this horizontal share
#: its relative gaps are off ours by up to ~2.6 eps lambda_max / lambda (measured): a pair
#: within _FUZZ times that of _DEGENERATE is not certified
_FUZZ = 8.0


@numba.njit(**_JIT)
def _coefficients(lam, legs, khg, kvg, cg, kh, kv, dkh, dkv):
    """Condensed attachment stiffnesses k_h, k_v of each leg at ``lam`` and d/dlambda."""
    for i in range(3):
        khp = legs[i, 0]
        kvp = legs[i, 1]
        m = legs[i, 2]
        jt = legs[i, 3]
        h = legs[i, 4]
        for ln in range(_W):
            g = khg[i, ln]
            a11 = khp + g - lam[ln] * m
            a12 = (khp - g) * h
            a22 = (khp + g) * h * h + cg[i, ln] - lam[ln] * jt
            f = khp / (a11 * a22 - a12 * a12)
            w1 = (a22 - a12 * h) * f
            w2 = (a11 * h - a12) * f
            kh[i, ln] = khp - khp * (w1 + h * w2)
            dkh[i, ln] = -(m * w1 * w1 + jt * w2 * w2)
            az = kvg[i, ln] - lam[ln] * m
            wz = kvp / (kvp + az)
            kv[i, ln] = wz * az
            dkv[i, ln] = -m * wz * wz


@numba.njit(**_JIT)
def _jacobi(a, v, sweeps, cs, sn, tp):
    """Cyclic Jacobi on the symmetric (6, 6, _W) ``a`` (upper triangle used): its diagonal
    becomes the eigenvalues, ``v`` the eigenvectors (columns)."""
    for r in range(6):
        for c in range(6):
            for ln in range(_W):
                v[r, c, ln] = 1.0 if r == c else 0.0
    for _ in range(sweeps):
        for p in range(5):
            for q in range(p + 1, 6):
                for ln in range(_W):
                    apq = a[p, q, ln]
                    d = a[q, q, ln] - a[p, p, ln]
                    t = (2.0 * apq * math.copysign(1.0, d)) / (
                        abs(d) + math.sqrt(d * d + 4.0 * apq * apq) + 1e-300
                    )
                    c = 1.0 / math.sqrt(1.0 + t * t)
                    cs[ln] = c
                    sn[ln] = t * c
                    tp[ln] = t * apq
                for r in range(6):
                    if r != p and r != q:
                        # a[r, p] and a[r, q] from the upper triangle
                        rp0, rp1 = (r, p) if r < p else (p, r)
                        rq0, rq1 = (r, q) if r < q else (q, r)
                        for ln in range(_W):
                            arp = a[rp0, rp1, ln]
                            arq = a[rq0, rq1, ln]
                            a[rp0, rp1, ln] = cs[ln] * arp - sn[ln] * arq
                            a[rq0, rq1, ln] = sn[ln] * arp + cs[ln] * arq
                for ln in range(_W):
                    a[p, p, ln] -= tp[ln]
                    a[q, q, ln] += tp[ln]
                    a[p, q, ln] = 0.0
                for r in range(6):
                    for ln in range(_W):
                        vrp = v[r, p, ln]
                        vrq = v[r, q, ln]
                        v[r, p, ln] = cs[ln] * vrp - sn[ln] * vrq
                        v[r, q, ln] = sn[ln] * vrp + cs[ln] * vrq


@numba.njit(**_JIT)
def _start(ph, pv, khg, kvg, cg, legs, sweeps, y, lam0, wk):
    """Guyan pencil K(0) y = lambda (I - K'(0)) y: eigenvalues ``lam0`` (6, _W) and
    eigenvectors ``y`` (6, 6, _W), ``y^T (I - K'(0)) y = I``."""
    kmat, bmat, rl, rinv, x, v, kh, kv, dkh, dkv, zero, acc, aj, vj, cs, sn, tp = wk
    for ln in range(_W):
        zero[ln] = 0.0
    _coefficients(zero, legs, khg, kvg, cg, kh, kv, dkh, dkv)
    for r in range(6):
        for c in range(r, 6):
            for ln in range(_W):
                acc[ln] = 0.0
                x[0, 0, ln] = 1.0 if r == c else 0.0
            for i in range(3):
                a = ph[i, r, c]
                b = pv[i, r, c]
                for ln in range(_W):
                    acc[ln] += kh[i, ln] * a + kv[i, ln] * b
                    x[0, 0, ln] -= dkh[i, ln] * a + dkv[i, ln] * b
            for ln in range(_W):
                kmat[r, c, ln] = acc[ln]
                kmat[c, r, ln] = acc[ln]
                bmat[r, c, ln] = x[0, 0, ln]
                bmat[c, r, ln] = x[0, 0, ln]
    # Cholesky I - K'(0) = R R^T
    for j in range(6):
        for ln in range(_W):
            acc[ln] = bmat[j, j, ln]
        for k in range(j):
            for ln in range(_W):
                acc[ln] -= rl[j, k, ln] * rl[j, k, ln]
        for ln in range(_W):
            d = math.sqrt(acc[ln])
            rl[j, j, ln] = d
            rinv[j, ln] = 1.0 / d
        for i in range(j + 1, 6):
            for ln in range(_W):
                acc[ln] = bmat[i, j, ln]
            for k in range(j):
                for ln in range(_W):
                    acc[ln] -= rl[i, k, ln] * rl[j, k, ln]
            for ln in range(_W):
                rl[i, j, ln] = acc[ln] * rinv[j, ln]
    # x = R^-1 K, then C = R^-1 x^T (symmetric; its upper triangle into bmat, then mirrored)
    for c in range(6):
        for i in range(6):
            for ln in range(_W):
                acc[ln] = kmat[i, c, ln]
            for k in range(i):
                for ln in range(_W):
                    acc[ln] -= rl[i, k, ln] * x[k, c, ln]
            for ln in range(_W):
                x[i, c, ln] = acc[ln] * rinv[i, ln]
    for c in range(6):
        for i in range(c + 1):
            for ln in range(_W):
                acc[ln] = x[c, i, ln]
            for k in range(i):
                for ln in range(_W):
                    acc[ln] -= rl[i, k, ln] * bmat[k, c, ln]
            for ln in range(_W):
                bmat[i, c, ln] = acc[ln] * rinv[i, ln]
    for c in range(6):
        for i in range(c + 1):
            for ln in range(_W):
                aj[i, c, ln] = bmat[i, c, ln]
    _jacobi(aj, vj, sweeps, cs, sn, tp)
    for m in range(6):
        for ln in range(_W):
            lam0[m, ln] = aj[m, m, ln]
        for r in range(6):
            for ln in range(_W):
                v[r, m, ln] = vj[r, m, ln]
    # y = R^-T v
    for m in range(6):
        for i in range(5, -1, -1):
            for ln in range(_W):
                acc[ln] = v[i, m, ln]
            for k in range(i + 1, 6):
                for ln in range(_W):
                    acc[ln] -= rl[k, i, ln] * y[k, m, ln]
            for ln in range(_W):
                y[i, m, ln] = acc[ln] * rinv[i, ln]
    # most horizontal first (y^T (I - K'(0)) y = 1: the share is y_x^2 + y_y^2), by a
    # branch-free sorting network
    for m in range(6):
        for ln in range(_W):
            x[0, m, ln] = y[0, m, ln] ** 2 + y[1, m, ln] ** 2
    for sweep in range(5):
        for m in range(5 - sweep):
            for ln in range(_W):
                swap = x[0, m + 1, ln] > x[0, m, ln]
                a = x[0, m, ln]
                b = x[0, m + 1, ln]
                x[0, m, ln] = b if swap else a
                x[0, m + 1, ln] = a if swap else b
                a = lam0[m, ln]
                b = lam0[m + 1, ln]
                lam0[m, ln] = b if swap else a
                lam0[m + 1, ln] = a if swap else b
                for r in range(6):
                    a = y[r, m, ln]
                    b = y[r, m + 1, ln]
                    y[r, m, ln] = b if swap else a
                    y[r, m + 1, ln] = a if swap else b


@numba.njit(**_JIT)
def _pk(a, b):
    """Index of (a, b), a <= b, in a packed upper triangle of a 6 x 6 matrix."""
    return a * 6 - (a * (a - 1)) // 2 + b - a


@numba.njit(**_JIT)
def _refine(u, khg, kvg, cg, legs, y, lam0, nref, lam, s, hx, hy, ke, z, dd, dks, step, wk):
    """Two Newton steps (more where needed) on each of the first ``nref`` start modes (see
    the module docstring).

    Outputs, per mode (first axis) and lane: ``lam``, the share ``s``, the platform
    translation ``hx, hy`` of ``z``, its kinetic energy ``ke``, the vector ``z`` (6, 6, _W),
    its displacements at the attachments ``dd`` (6, 9, _W), the legs' ``dk/dlambda``
    ``dks`` (6, 6, _W: per leg horizontal, vertical) and the last relative Newton step
    ``step``."""
    w, q, gm, t, aug, pinv, x, lamc, kh, kv, dkh, dkv, acc, d, zv, fl = wk
    # w = Y^T u (the attachments' displacements per basis vector); packed upper triangles
    # (index _pk(a, b), a <= b) of G = Y^T Y and, per leg, of Y^T (u_x u_x^T + u_y u_y^T) Y
    # and Y^T u_z u_z^T Y, so that Y^T T(lambda) Y = sum k q - lambda G
    for jc in range(9):
        for m in range(6):
            for ln in range(_W):
                acc[ln] = 0.0
            for r in range(6):
                c = u[jc, r]
                if c != 0.0:
                    for ln in range(_W):
                        acc[ln] += c * y[r, m, ln]
            for ln in range(_W):
                w[jc, m, ln] = acc[ln]
    for a in range(6):
        for b in range(a, 6):
            k = _pk(a, b)
            for ln in range(_W):
                acc[ln] = 0.0
            for r in range(6):
                for ln in range(_W):
                    acc[ln] += y[r, a, ln] * y[r, b, ln]
            for ln in range(_W):
                gm[k, ln] = acc[ln]
            for i in range(3):
                for ln in range(_W):
                    hxa = w[3 * i, a, ln] * w[3 * i, b, ln]
                    q[2 * i, k, ln] = hxa + w[3 * i + 1, a, ln] * w[3 * i + 1, b, ln]
                    q[2 * i + 1, k, ln] = w[3 * i + 2, a, ln] * w[3 * i + 2, b, ln]
    for j in range(nref):
        for ln in range(_W):
            lamc[ln] = lam0[j, ln]
        for it in range(_MAX_STEPS):
            if it >= 2:  # a third step only where a lane of the block has not converged
                worst = 0.0
                for ln in range(_W):
                    worst = max(worst, abs(step[j, ln]))
                if worst < _CONVERGED:
                    break
            _coefficients(lamc, legs, khg, kvg, cg, kh, kv, dkh, dkv)
            for k in range(21):
                for ln in range(_W):
                    acc[ln] = -lamc[ln] * gm[k, ln]
                for i in range(3):
                    for ln in range(_W):
                        acc[ln] += kh[i, ln] * q[2 * i, k, ln] + kv[i, ln] * q[2 * i + 1, k, ln]
                for ln in range(_W):
                    t[k, ln] = acc[ln]
            # Schur complement of mode j's pivot: solve T_RR x_R = -T_Rj (no pivoting: T_RR
            # is dominated by its diagonal, the start's eigenvalue gaps)
            for k1 in range(5):
                a1 = k1 + (k1 >= j)
                for k2 in range(5):
                    a2 = k2 + (k2 >= j)
                    k = _pk(min(a1, a2), max(a1, a2))
                    for ln in range(_W):
                        aug[k1, k2, ln] = t[k, ln]
                k = _pk(min(a1, j), max(a1, j))
                for ln in range(_W):
                    aug[k1, 5, ln] = -t[k, ln]
            for k in range(5):
                for ln in range(_W):
                    pinv[k, ln] = 1.0 / aug[k, k, ln]
                for i in range(k + 1, 5):
                    for ln in range(_W):
                        fl[ln] = aug[i, k, ln] * pinv[k, ln]
                    for c in range(k + 1, 6):
                        for ln in range(_W):
                            aug[i, c, ln] -= fl[ln] * aug[k, c, ln]
            for k in range(4, -1, -1):
                a1 = k + (k >= j)
                for ln in range(_W):
                    acc[ln] = aug[k, 5, ln]
                for c in range(k + 1, 5):
                    a2 = c + (c >= j)
                    for ln in range(_W):
                        acc[ln] -= aug[k, c, ln] * x[a2, ln]
                for ln in range(_W):
                    x[a1, ln] = acc[ln] * pinv[k, ln]
            for ln in range(_W):
                x[j, ln] = 1.0
            # alpha = (T x)_j, zz = x^T G x, d = w x; Newton step alpha / E, E = zz - z^T K' z
            for ln in range(_W):
                acc[ln] = 0.0
                fl[ln] = 0.0
            for a in range(6):
                k = _pk(min(a, j), max(a, j))
                for ln in range(_W):
                    acc[ln] += t[k, ln] * x[a, ln]
                for b in range(a, 6):
                    k = _pk(a, b)
                    f = 1.0 if a == b else 2.0
                    for ln in range(_W):
                        fl[ln] += f * gm[k, ln] * x[a, ln] * x[b, ln]
            for jc in range(9):
                for ln in range(_W):
                    d[jc, ln] = 0.0
                for m in range(6):
                    for ln in range(_W):
                        d[jc, ln] += w[jc, m, ln] * x[m, ln]
            for ln in range(_W):
                e = fl[ln]
                for i in range(3):
                    e -= dkh[i, ln] * (d[3 * i, ln] ** 2 + d[3 * i + 1, ln] ** 2)
                    e -= dkv[i, ln] * d[3 * i + 2, ln] ** 2
                inc = acc[ln] / e
                lamc[ln] += inc
                ke[j, ln] = e
                step[j, ln] = inc / lamc[ln]
        # the mode's vector z = Y x
        for r in range(6):
            for ln in range(_W):
                zv[r, ln] = 0.0
            for m in range(6):
                for ln in range(_W):
                    zv[r, ln] += y[r, m, ln] * x[m, ln]
        for ln in range(_W):
            lam[j, ln] = lamc[ln]
            hx[j, ln] = zv[0, ln]
            hy[j, ln] = zv[1, ln]
            s[j, ln] = (zv[0, ln] ** 2 + zv[1, ln] ** 2) / ke[j, ln]
        for r in range(6):
            for ln in range(_W):
                z[j, r, ln] = zv[r, ln]
        for c in range(9):
            for ln in range(_W):
                dd[j, c, ln] = d[c, ln]
        for i in range(3):
            for ln in range(_W):
                dks[j, 2 * i, ln] = dkh[i, ln]
                dks[j, 2 * i + 1, ln] = dkv[i, ln]


@numba.njit(**_JIT)
def _lambda_max(legs, khg, kvg, cg, ln):
    """An upper estimate of the 21-DOF problem's largest eigenvalue (the legs' own modes)."""
    big = 0.0
    for i in range(3):
        khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
        g = khp + khg[i, ln]
        big = max(big, g / m + (g * h * h + cg[i, ln]) / jt, (kvp + kvg[i, ln]) / m)
    return big


@numba.njit(**_JIT)
def _leg_gap(legs, khg, kvg, cg, lam, nref, ln):
    """Smallest distance of the refined eigenvalues to the legs' own modes with their top
    held (the poles of the condensed stiffnesses, near which the 21-DOF problem's leg modes
    lie)."""
    gap = np.inf
    for i in range(3):
        khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
        g = khg[i, ln]
        a11 = (khp + g) / m
        a22 = ((khp + g) * h * h + cg[i, ln]) / jt
        a12 = (khp - g) * h
        det = a11 * a22 - a12 * a12 / (m * jt)
        half = 0.5 * (a11 + a22)
        low = det / (half + math.sqrt(max(half * half - det, 0.0)))
        vert = (kvp + kvg[i, ln]) / m
        for j in range(nref):
            gap = min(gap, abs(lam[j, ln] - low), abs(lam[j, ln] - vert))
    return gap


@numba.njit(**_JIT)
def _anchored(p, nref, lam, hx, hy, ke, delta, ln):
    """Steps 2-3 of the rule with first resonance ``p``: the second one and the code."""
    nrm = math.sqrt(hx[p, ln] ** 2 + hy[p, ln] ** 2)
    nx = -hy[p, ln] / nrm
    ny = hx[p, ln] / nrm
    top = 0.0
    total = 0.0
    for j in range(nref):
        if j != p:
            bj = (nx * hx[j, ln] + ny * hy[j, ln]) ** 2 / ke[j, ln]
            total += bj
            top = max(top, bj)
    if not top > _TOP_MIN:
        return -1, 6
    thr = VISIBILITY_RATIO * top
    if not 1.0 - total < thr - delta:  # no unrefined mode is visible across p
        return -1, 4
    fp = math.sqrt(lam[p, ln])
    q = -1
    dq = np.inf
    d2 = np.inf
    for j in range(nref):
        if j != p:
            bj = (nx * hx[j, ln] + ny * hy[j, ln]) ** 2 / ke[j, ln]
            if not abs(bj - thr) > delta:
                return -1, 4
            if bj >= thr:
                dist = abs(math.sqrt(lam[j, ln]) - fp)
                if dist < dq:
                    d2 = dq
                    dq = dist
                    q = j
                elif dist < d2:
                    d2 = dist
    if not d2 - dq > _TIE_F * fp:
        return -1, 5
    return q, 0


@numba.njit(**_JIT)
def _align(i, j, s, hx, hy, ke, z, dd, dks, ln):
    """Nearly degenerate modes i, j (lam_i <= lam_j): an orthonormal basis of their plane
    with no platform uy in the first vector, as seislvl.model.modes fixes such pairs; returns the
    eigenvalues of the pair's horizontal-share matrix (any basis' shares lie between them),
    or NaN if the two are not distinct modes."""
    bij = 0.0
    for r in range(6):
        bij += z[i, r, ln] * z[j, r, ln]
    for c in range(9):
        bij -= dks[i, c // 3 * 2 + (c % 3 == 2), ln] * dd[i, c, ln] * dd[j, c, ln]
    ki = ke[i, ln]
    kj = ke[j, ln]
    if not abs(bij) < 0.5 * math.sqrt(ki * kj):
        return np.nan, np.nan
    # B-orthonormal basis (B = I - K'), platform translation components only
    si = 1.0 / math.sqrt(ki)
    sj = 1.0 / math.sqrt(kj - bij * bij / ki)
    xi = hx[i, ln] * si
    yi = hy[i, ln] * si
    xj = (hx[j, ln] - bij / ki * hx[i, ln]) * sj
    yj = (hy[j, ln] - bij / ki * hy[i, ln]) * sj
    h11 = xi * xi + yi * yi
    h22 = xj * xj + yj * yj
    h12 = xi * xj + yi * yj
    mid = 0.5 * (h11 + h22)
    rad = math.sqrt(0.25 * (h11 - h22) ** 2 + h12 * h12)
    r = math.sqrt(yi * yi + yj * yj)
    c = yj / r
    sn = -yi / r
    hx[i, ln] = c * xi + sn * xj
    hy[i, ln] = 0.0
    hx[j, ln] = -sn * xi + c * xj
    hy[j, ln] = -sn * yi + c * yj
    ke[i, ln] = 1.0
    ke[j, ln] = 1.0
    s[i, ln] = hx[i, ln] ** 2
    s[j, ln] = hx[j, ln] ** 2 + hy[j, ln] ** 2
    return mid - rad, mid + rad


@numba.njit(**_JIT)
def _identify(lam, lam0, nref, s, hx, hy, ke, z, dd, dks, step, legs, khg, kvg, cg, pq, code):
    """The rule of seislvl.model.modes.horizontal_pair_indices on the six refined modes of each
    lane, and its certificate: ``pq`` (2, _W) the pair (mode indices), ``code`` 0 where
    certified, else the failed condition (1 convergence, 2 distinctness, 3 first resonance,
    4 visibility threshold, 5 nearest-frequency tie, 6 nothing across p)."""
    for ln in range(_W):
        pq[0, ln] = 0
        pq[1, ln] = 1
        code[ln] = 0
        worst = 0.0
        for j in range(nref):
            a = abs(step[j, ln])
            moved = abs(lam[j, ln] - lam0[j, ln])
            if not (a < _CONVERGED and lam[j, ln] > 0.0 and ke[j, ln] > 0.0):
                code[ln] = 1
            if nref < 6 and not moved <= _START * lam0[j, ln]:
                code[ln] = 1  # a start this far off: the unrefined start values are in doubt
            worst = max(worst, a * lam[j, ln])
        if code[ln] != 0:
            continue
        # the closest pair of refined eigenvalues and the smallest gap between the others
        di = 0
        dj = 1
        for i in range(nref):
            for j in range(i + 1, nref):
                if abs(lam[i, ln] - lam[j, ln]) < abs(lam[di, ln] - lam[dj, ln]):
                    di = i
                    dj = j
        if lam[dj, ln] < lam[di, ln]:
            di, dj = dj, di
        gap = np.inf
        for i in range(nref):
            for j in range(i + 1, nref):
                if not ((i == di and j == dj) or (i == dj and j == di)):
                    gap = min(gap, abs(lam[i, ln] - lam[j, ln]))
        # unrefined modes: at their start values, within ~1e-4 (relative)
        for i in range(nref):
            for j in range(nref, 6):
                gap = min(gap, max(abs(lam[i, ln] - lam0[j, ln]) - _START * lam0[j, ln], 0.0))
        gap = min(gap, 0.5 * _leg_gap(legs, khg, kvg, cg, lam, nref, ln))
        big = _EPS * _lambda_max(legs, khg, kvg, cg, ln) + worst  # eigenvalue error scale
        pair_gap = lam[dj, ln] - lam[di, ln]
        if not gap / lam[dj, ln] >= _DISTINCT:  # a second close pair: not handled
            code[ln] = 2
            continue
        delta = _MARGIN + 10.0 * big / gap
        # seislvl.model.modes re-aligns a pair closer than _DEGENERATE (relative, by its own
        # eigenvalues, ~ big / lambda off ours); a pair not re-aligned keeps its shapes, mixed
        # by up to ~ big / gap in its plane
        gr = pair_gap / lam[dj, ln]
        fuzz = _FUZZ * big / lam[dj, ln]
        degenerate = gr < _DEGENERATE - fuzz
        if not degenerate and not gr > _DEGENERATE + fuzz:
            code[ln] = 8
            continue
        aligned = False
        h_hi = 0.0
        if degenerate:
            h_lo, h_hi = _align(di, dj, s, hx, hy, ke, z, dd, dks, ln)
            # seislvl.model.modes re-aligns the pair if both shares exceed _HORIZONTAL (in its
            # basis;
            # any basis' shares lie in [h_lo, h_hi])
            aligned = h_lo > _HORIZONTAL + 0.01
            if not (aligned or h_hi < _HORIZONTAL - 0.01):
                code[ln] = 9
                continue
        else:
            delta += 12.0 * big / pair_gap
        # 1. the most horizontal mode
        p = 0
        total = 0.0
        for j in range(nref):
            total += s[j, ln]
            if s[j, ln] > s[p, ln]:
                p = j
        runner = -1
        for j in range(nref):
            if j != p and (runner < 0 or s[j, ln] > s[runner, ln]):
                runner = j
        rest = 2.0 - total  # bound on any unrefined mode's share
        for j in range(nref):
            if j != p and j != runner:
                rest = max(rest, s[j, ln])
        arbitrary = degenerate and not aligned  # the pair's basis is the solver's choice
        if arbitrary:
            if p == di or p == dj or not s[p, ln] - h_hi > delta:
                code[ln] = 3
                continue
            rest = max(rest, h_hi)
        if s[p, ln] - max(rest, s[runner, ln]) > delta:
            q, c = _anchored(p, nref, lam, hx, hy, ke, delta, ln)
            if c != 0:
                code[ln] = c
                continue
        elif s[runner, ln] - rest > delta and not (arbitrary and (runner == di or runner == dj)):
            # p and the runner-up are too close to rank, but each names the other
            q1, c1 = _anchored(p, nref, lam, hx, hy, ke, delta, ln)
            q2, c2 = _anchored(runner, nref, lam, hx, hy, ke, delta, ln)
            if c1 != 0 or c2 != 0 or q1 != runner or q2 != p:
                code[ln] = 3
                continue
            q = runner
        else:
            code[ln] = 3
            continue
        if arbitrary:
            # the pair's modes are below the visibility threshold in any basis
            nrm = math.sqrt(hx[p, ln] ** 2 + hy[p, ln] ** 2)
            bq = (hx[p, ln] * hy[q, ln] - hy[p, ln] * hx[q, ln]) ** 2 / (nrm * nrm * ke[q, ln])
            if q == di or q == dj or not VISIBILITY_RATIO * bq - h_hi > delta:
                code[ln] = 4
                continue
        if lam[q, ln] < lam[p, ln]:
            pq[0, ln] = q
            pq[1, ln] = p
        else:
            pq[0, ln] = p
            pq[1, ln] = q


@numba.njit(**_JIT)
def _residual(u, legs, khg, kvg, cg, lam, z, pq, slot, res, wk):
    """Eigen-residual |T(lambda) z| / (lambda |z|) of mode ``pq[slot]`` of each lane."""
    lamg, zg, kh, kv, dkh, dkv, acc = wk
    for ln in range(_W):
        m = pq[slot, ln]
        lamg[ln] = lam[m, ln]
        for r in range(6):
            zg[r, ln] = z[m, r, ln]
    _coefficients(lamg, legs, khg, kvg, cg, kh, kv, dkh, dkv)
    for r in range(6):
        for ln in range(_W):
            acc[r, ln] = -lamg[ln] * zg[r, ln]
    for jc in range(9):
        i = jc // 3
        for ln in range(_W):
            dot = 0.0
            for r in range(6):
                dot += u[jc, r] * zg[r, ln]
            k = kv[i, ln] if jc % 3 == 2 else kh[i, ln]
            for r in range(6):
                acc[r, ln] += k * dot * u[jc, r]
    for ln in range(_W):
        num = 0.0
        den = 0.0
        for r in range(6):
            num += acc[r, ln] ** 2
            den += zg[r, ln] ** 2
        res[ln] = math.sqrt(num / den) / lamg[ln]


@numba.njit(cache=True, parallel=True, error_model="numpy", fastmath={"contract"})
def _kernel(u, ph, pv, legs, kh_g, kv_g, c_g, todo, nref, sweeps, out, code_out, nchunks):
    """The draws ``todo`` in blocks of _W lanes, ``nchunks`` chunks of blocks in parallel:
    start (``sweeps`` Jacobi sweeps), refinement of ``nref`` modes, the rule, its certificate
    and the returned modes' eigen-residuals.  Writes ``out[j]`` (lower and upper frequency
    [Hz], their azimuths [deg]; NaN where not certified) and ``code_out[j]`` (0: certified,
    7: eigen-residual, else as :func:`_identify`)."""
    n = todo.shape[0]
    nblocks = (n + _W - 1) // _W
    for chunk in numba.prange(nchunks):
        khg = np.empty((3, _W))
        kvg = np.empty((3, _W))
        cg = np.empty((3, _W))
        y = np.empty((6, 6, _W))
        lam0 = np.empty((6, _W))
        lam = np.empty((6, _W))
        s = np.empty((6, _W))
        hx = np.empty((6, _W))
        hy = np.empty((6, _W))
        ke = np.empty((6, _W))
        z = np.empty((6, 6, _W))
        step = np.empty((6, _W))
        dd = np.empty((6, 9, _W))
        dks = np.empty((6, 6, _W))
        pq = np.empty((2, _W), dtype=np.int64)
        code = np.empty(_W, dtype=np.int64)
        kh = np.empty((3, _W))
        kv = np.empty((3, _W))
        dkh = np.empty((3, _W))
        dkv = np.empty((3, _W))
        acc = np.empty(_W)
        wk_start = (
            np.empty((6, 6, _W)),
            np.empty((6, 6, _W)),
            np.zeros((6, 6, _W)),
            np.empty((6, _W)),
            np.empty((6, 6, _W)),
            np.empty((6, 6, _W)),
            kh,
            kv,
            dkh,
            dkv,
            np.empty(_W),
            acc,
            np.empty((6, 6, _W)),
            np.empty((6, 6, _W)),
            np.empty(_W),
            np.empty(_W),
            np.empty(_W),
        )
        wk_refine = (
            np.empty((9, 6, _W)),
            np.empty((6, 21, _W)),
            np.empty((21, _W)),
            np.empty((21, _W)),
            np.empty((5, 6, _W)),
            np.empty((5, _W)),
            np.empty((6, _W)),
            np.empty(_W),
            kh,
            kv,
            dkh,
            dkv,
            acc,
            np.empty((9, _W)),
            np.empty((6, _W)),
            np.empty(_W),
        )
        wk_res = (np.empty(_W), np.empty((6, _W)), kh, kv, dkh, dkv, np.empty((6, _W)))
        res0 = np.empty(_W)
        res1 = np.empty(_W)
        for blk in range(chunk * nblocks // nchunks, (chunk + 1) * nblocks // nchunks):
            base = blk * _W
            for i in range(3):
                for ln in range(_W):
                    j = todo[min(base + ln, n - 1)]
                    khg[i, ln] = kh_g[j, i]
                    kvg[i, ln] = kv_g[j, i]
                    cg[i, ln] = c_g[j, i]
            _start(ph, pv, khg, kvg, cg, legs, sweeps, y, lam0, wk_start)
            _refine(
                u,
                khg,
                kvg,
                cg,
                legs,
                y,
                lam0,
                nref,
                lam,
                s,
                hx,
                hy,
                ke,
                z,
                dd,
                dks,
                step,
                wk_refine,
            )
            _identify(
                lam, lam0, nref, s, hx, hy, ke, z, dd, dks, step, legs, khg, kvg, cg, pq, code
            )
            _residual(u, legs, khg, kvg, cg, lam, z, pq, 0, res0, wk_res)
            _residual(u, legs, khg, kvg, cg, lam, z, pq, 1, res1, wk_res)
            for ln in range(min(_W, n - base)):
                j = todo[base + ln]
                c = code[ln]
                if c == 0 and not (res0[ln] < _RESIDUAL and res1[ln] < _RESIDUAL):
                    c = 7
                code_out[j] = c
                if c != 0:
                    for k in range(4):
                        out[j, k] = np.nan
                    continue
                for slot in range(2):
                    m = pq[slot, ln]
                    out[j, slot] = math.sqrt(lam[m, ln]) / (2.0 * math.pi)
                    ux = hx[m, ln]
                    uy = hy[m, ln]
                    if ux < 0.0 or (ux == 0.0 and uy < 0.0):
                        ux = -ux
                        uy = -uy
                    az = math.degrees(math.atan2(uy, ux))
                    if abs(az) < 1e-9:
                        az = 0.0
                    out[j, 2 + slot] = az % 180.0


def _per_foot(name: str, values: ArrayLike, n: int | None) -> NDArray[np.float64]:
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 1:
        arr = np.repeat(arr[:, None], 3, axis=1)
    elif arr.ndim == 0:
        arr = np.full((1 if n is None else n, 3), float(arr))
    if arr.ndim != 2 or arr.shape[1] != 3 or (n is not None and arr.shape[0] != n):
        raise ConfigError(name, arr.shape, f"(N,) or (N, 3) with N = {n}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        bad = arr[~(np.isfinite(arr) & (arr > 0))].ravel()[0]
        raise ConfigError(name, float(bad), "finite and > 0")
    return np.ascontiguousarray(arr)


def _projectors(u: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per leg, ``u_x u_x^T + u_y u_y^T`` and ``u_z u_z^T`` (3, 6, 6)."""
    rows = u.reshape(3, 3, 6)
    ph = np.einsum("ia,ib->iab", rows[:, 0], rows[:, 0])
    ph += np.einsum("ia,ib->iab", rows[:, 1], rows[:, 1])
    pv = np.einsum("ia,ib->iab", rows[:, 2], rows[:, 2])
    return np.ascontiguousarray(ph), np.ascontiguousarray(pv)


def horizontal_frequencies(
    geometry: ForwardGeometry | LVLConfig,
    kh_g: ArrayLike,
    c_g: ArrayLike,
    kv_g: ArrayLike,
) -> NDArray[np.float64]:
    """The two horizontal platform frequencies for N ground parameter sets.

    Parameters
    ----------
    geometry
        :func:`forward_geometry` of a configuration (or the configuration itself).
    kh_g, c_g, kv_g
        (N,) values shared by the three feet, or (N, 3) per foot [N/m, N m/rad, N/m]; a
        scalar ``kv_g`` is used for every draw.

    Returns
    -------
    ndarray, shape (N, 2)
        Lower and upper horizontal frequency [Hz], as
        ``eigenmodes(config).horizontal_frequencies_hz`` (see :func:`horizontal_modes`).

    Raises
    ------
    ConfigError
        For non-positive, non-finite or mis-shaped parameters.
    """
    return horizontal_modes(geometry, kh_g, c_g, kv_g).freq_hz


@dataclass(frozen=True)
class HorizontalModes:
    """The two horizontal platform modes of N parameter sets.

    Attributes
    ----------
    freq_hz
        (N, 2) lower and upper frequency [Hz].
    direction_deg
        (N, 2) azimuth of their platform translation from +X, in [0, 180) degrees, as
        :attr:`seislvl.model.modes.Modes.direction_deg`.
    n_fallback
        Draws whose certificate failed and that the 21-DOF solver solved instead.
    """

    freq_hz: NDArray[np.float64]
    direction_deg: NDArray[np.float64]
    n_fallback: int = 0


def _compiled(
    geo: ForwardGeometry, kh: NDArray, cg: NDArray, kv: NDArray
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The compiled solver alone: (N, 4) frequencies and azimuths (NaN where not certified)
    and the certificate's code per draw (0: certified)."""
    n = kh.shape[0]
    out = np.empty((n, 4))
    code = np.zeros(n, dtype=np.int64)
    ph, pv = _projectors(geo.u)
    todo = np.arange(n)
    # the three most horizontal start modes, then, where needed, all six from a finer start
    for nref, sweeps in ((3, _SWEEPS), (6, 2 * _SWEEPS)):
        if todo.size:
            nchunks = max(1, min(-(-todo.size // _W), 32 * numba.get_num_threads()))
            with numba.parallel_chunksize(1):  # chunks handed out as threads free up
                _kernel(geo.u, ph, pv, geo.legs, kh, kv, cg, todo, nref, sweeps, out, code, nchunks)
            todo = np.flatnonzero(code)
    return out, code


def horizontal_modes(
    geometry: ForwardGeometry | LVLConfig, kh_g: ArrayLike, c_g: ArrayLike, kv_g: ArrayLike
) -> HorizontalModes:
    """Frequencies and directions of the two horizontal modes of N ground parameter sets.

    The pair is the one :meth:`seislvl.model.modes.Modes.horizontal_pair` names.  Each draw's answer
    is certified (eigen-residuals and the share sums, see the module docstring); the draws
    that fail are solved with :func:`seislvl.model.modes.eigenmodes`.

    Parameters
    ----------
    geometry
        :func:`forward_geometry` of a configuration (or the configuration itself).
    kh_g, c_g, kv_g
        (N,) values shared by the three feet, or (N, 3) per foot [N/m, N m/rad, N/m]; a
        scalar ``kv_g`` is used for every draw.

    Returns
    -------
    HorizontalModes

    Raises
    ------
    ConfigError
        For non-positive, non-finite or mis-shaped parameters.
    """
    geo = forward_geometry(geometry) if isinstance(geometry, LVLConfig) else geometry
    kh = _per_foot("kh_g", kh_g, None)
    n = kh.shape[0]
    cg = _per_foot("c_g", c_g, n)
    kv = _per_foot("kv_g", kv_g, n)
    out, code = _compiled(geo, kh, cg, kv)
    failed = np.flatnonzero(code != 0)
    for j in failed:
        m = eigenmodes(replace(geo.config, kh_g=tuple(kh[j]), c_g=tuple(cg[j]), kv_g=tuple(kv[j])))
        pair = list(m.horizontal_pair())
        out[j, :2] = m.frequencies_hz[pair]
        out[j, 2:] = m.direction_deg[pair]
    return HorizontalModes(out[:, :2].copy(), out[:, 2:].copy(), int(failed.size))
