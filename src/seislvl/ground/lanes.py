"""Compiled lanes of the batched forward model: the condensed 6 x 6 problem of each draw.

The algorithm is described in :mod:`seislvl.ground.forward` (and
``../shared/design/forward-kernel.md``).  Every array's last axis runs over :data:`LANES` draws
(some arrays' rows are :data:`ROW` long, padded past the lanes: :mod:`seislvl.ground.fused`)
and every loop over lanes is innermost, or holds only short loops of fixed length, which the
compiler unrolls, and is branch-free, so that the compiler vectorises across draws (a sum over
six rows kept in a register that way, instead of in an array of lanes, saves a load and a store
per term).  A longer body over the rows of arrays is not vectorised (the compiler's run-time
aliasing checks give up): the loops that gain from one, the Newton step and the start's
pencil, are written out on flat arrays at fixed offsets in :mod:`seislvl.ground.fused`.  This
module holds the condensed attachment stiffnesses of the legs, the start (the Guyan pencil
solved by Cholesky and cyclic Jacobi), what a horizontal sensor sees of each refined mode (its
participation in rigid ground translation and its strain energy in the foot-ground links) and
the eigen-residual of a returned mode; :mod:`seislvl.ground.refine` refines the start modes,
:mod:`seislvl.ground.pair_plane` resolves a close pair's plane,
:mod:`seislvl.ground.certificate` applies the rule and its certificate,
:mod:`seislvl.ground.kernel` drives the blocks in parallel.

The functions are compiled with Numba on first use and cached on disk (``cache=True``).
"""

from __future__ import annotations

import math

import numba

from seislvl.ground.fused import (
    JIT_OPTIONS,
    LANES,
    ROW,
    start_pre,
)

__all__ = [
    "CONVERGED",
    "FUSED_SOURCE_SHA256",
    "JIT_OPTIONS",
    "LANES",
    "MAX_STEPS",
    "ROW",
    "closest_pair",
    "eigen_residual",
    "guyan_start",
    "leg_poles",
    "leg_weights",
    "participation",
]

#: SHA-256 of ``fused.py``, whose functions and constants this module's compiled functions
#: hold (see :data:`seislvl.ground.certificate.LANES_SOURCE_SHA256`).
FUSED_SOURCE_SHA256 = "942d6bd72b5debf580ba0718110e494916ae1f6c391793589d126babbdb2d52d"
#: Relative size of the last Newton step below which a mode has converged.
CONVERGED = 1e-9
#: Newton steps per mode (two, more where a lane has not converged).
MAX_STEPS = 4


@numba.njit(**JIT_OPTIONS)
def leg_weights(khp, m, jt, h, g, c, lam):
    """A leg's horizontal translation and tilt per unit attachment displacement at ``lam``,
    ``(w1, w2) = kh_p A^-1 v`` (module docstring of :mod:`seislvl.ground.forward`)."""
    a11 = khp + g - lam * m
    a12 = (khp - g) * h
    a22 = (khp + g) * h * h + c - lam * jt
    f = khp / (a11 * a22 - a12 * a12)
    return (a22 - a12 * h) * f, (a11 * h - a12) * f


@numba.njit(**JIT_OPTIONS)
def leg_poles(khp, kvp, m, jt, h, g, c, kvg):
    """A leg's own modes with its top held (the poles of its condensed stiffnesses, near
    which the 21-DOF problem's leg modes lie): the lower horizontal (translation and tilt)
    and the vertical eigenvalue."""
    a11 = (khp + g) / m
    a22 = ((khp + g) * h * h + c) / jt
    a12 = (khp - g) * h
    det = a11 * a22 - a12 * a12 / (m * jt)
    half = 0.5 * (a11 + a22)
    return det / (half + math.sqrt(max(half * half - det, 0.0))), (kvp + kvg) / m


@numba.njit(**JIT_OPTIONS)
def closest_pair(lam, nref, ln):
    """The two closest of the first ``nref`` eigenvalues of lane ``ln`` (lower first)."""
    di = 0
    dj = 1
    for i in range(nref):
        for j in range(i + 1, nref):
            if abs(lam[i, ln] - lam[j, ln]) < abs(lam[di, ln] - lam[dj, ln]):
                di = i
                dj = j
    return (dj, di) if lam[dj, ln] < lam[di, ln] else (di, dj)


@numba.njit(**JIT_OPTIONS)
def _coefficients(lam, legs, khg, kvg, cg, kh, kv, dkh, dkv):
    """Condensed attachment stiffnesses k_h, k_v of each leg at ``lam`` and d/dlambda."""
    for i in range(3):
        khp = legs[i, 0]
        kvp = legs[i, 1]
        m = legs[i, 2]
        jt = legs[i, 3]
        h = legs[i, 4]
        for ln in range(LANES):
            w1, w2 = leg_weights(khp, m, jt, h, khg[i, ln], cg[i, ln], lam[ln])
            kh[i, ln] = khp - khp * (w1 + h * w2)
            dkh[i, ln] = -(m * w1 * w1 + jt * w2 * w2)
            az = kvg[i, ln] - lam[ln] * m
            wz = kvp / (kvp + az)
            kv[i, ln] = wz * az
            dkv[i, ln] = -m * wz * wz


@numba.njit(**JIT_OPTIONS)
def _jacobi(a, v, sweeps, cs, sn, tp):
    """Cyclic Jacobi on the symmetric (6, 6, LANES) ``a`` (upper triangle used): its diagonal
    becomes the eigenvalues, ``v`` the eigenvectors (columns).  It runs in the precision of
    ``a`` (``v``, ``cs``, ``sn``, ``tp`` alike), float64 or float32 (:func:`guyan_start`)."""
    one = a.dtype.type(1.0)
    zero = a.dtype.type(0.0)
    four = a.dtype.type(4.0)
    tiny = a.dtype.type(1e-30)
    for r in range(6):
        for c in range(6):
            for ln in range(LANES):
                v[r, c, ln] = one if r == c else zero
    for _ in range(sweeps):
        for p in range(5):
            for q in range(p + 1, 6):
                for ln in range(LANES):
                    apq = a[p, q, ln]
                    d = a[q, q, ln] - a[p, p, ln]
                    # tan of the angle, the smaller root: 2 apq sign(d) / (|d| + sqrt(...))
                    root = math.sqrt(d * d + four * apq * apq) + tiny
                    t = (apq + apq) / (d + root if d >= zero else d - root)
                    c = one / math.sqrt(one + t * t)
                    cs[ln] = c
                    sn[ln] = t * c
                    tp[ln] = t * apq
                for r in range(6):
                    if r != p and r != q:
                        # a[r, p] and a[r, q] from the upper triangle
                        rp0, rp1 = (r, p) if r < p else (p, r)
                        rq0, rq1 = (r, q) if r < q else (q, r)
                        for ln in range(LANES):
                            arp = a[rp0, rp1, ln]
                            arq = a[rq0, rq1, ln]
                            a[rp0, rp1, ln] = cs[ln] * arp - sn[ln] * arq
                            a[rq0, rq1, ln] = sn[ln] * arp + cs[ln] * arq
                for ln in range(LANES):
                    a[p, p, ln] -= tp[ln]
                    a[q, q, ln] += tp[ln]
                    a[p, q, ln] = zero
                for r in range(6):
                    for ln in range(LANES):
                        vrp = v[r, p, ln]
                        vrq = v[r, q, ln]
                        v[r, p, ln] = cs[ln] * vrp - sn[ln] * vrq
                        v[r, q, ln] = sn[ln] * vrp + cs[ln] * vrq


@numba.njit(**JIT_OPTIONS)
def _eigen(c, sweeps, lam, v, jw):
    """Eigenvalues ``lam`` (6, LANES) and eigenvectors ``v`` (6, 6, LANES, float64) of the
    symmetric ``c`` (upper triangle used) by :func:`_jacobi` in the precision of the
    workspace ``jw = (a, v, cs, sn, tp)``."""
    aj, vj, cs, sn, tp = jw
    for col in range(6):
        for i in range(col + 1):
            for ln in range(LANES):
                aj[i, col, ln] = c[i, col, ln]
    _jacobi(aj, vj, sweeps, cs, sn, tp)
    for m in range(6):
        for ln in range(LANES):
            lam[m, ln] = aj[m, m, ln]
        for r in range(6):
            for ln in range(LANES):
                v[r, m, ln] = vj[r, m, ln]


@numba.njit(**JIT_OPTIONS)
def guyan_start(ph, pv, khg, kvg, cg, legs, sweeps, single, y, lam0, wk, jw, jw32):
    """Guyan pencil K(0) y = lambda (I - K'(0)) y: eigenvalues ``lam0`` (6, ROW) and
    eigenvectors ``y`` (6, 6, ROW), ``y^T (I - K'(0)) y = I`` (to the Jacobi's precision),
    from the ground's ``khg``, ``kvg``, ``cg`` (3, ROW) and the legs' projectors ``ph``, ``pv``
    (3, 6, 6; :func:`seislvl.ground.kernel.projectors`); the first LANES of each row are the
    draws (:func:`seislvl.ground.fused.start_pre` reads and writes the rows flat).  ``wk`` is
    ``(c, rl, rinv, v, x, acc)``: C = R^-1 K R^-T (6, 6, ROW, upper triangle), the Cholesky
    factor R (6, 6, ROW, lower triangle) and its inverse diagonal (6, ROW), the Jacobi's
    eigenvectors (6, 6, ROW) and scratch (6, 6, LANES) and (LANES).

    The Jacobi runs in float64 on the workspace ``jw`` or, where ``single``, in float32 on
    ``jw32`` (each ``(a, v, cs, sn, tp)``): about twice as fast, and enough where the feet
    differ (the Newton steps that follow are float64 and work in any basis), but it resolves
    a nearly degenerate pair's plane only to float32's 1e-7, which the pairs of feet alike
    need (:func:`seislvl.ground.kernel.certified_pairs`)."""
    bmat, rl, rinv, v, x, acc = wk
    start_pre(
        khg.reshape(3 * ROW), kvg.reshape(3 * ROW), cg.reshape(3 * ROW), ph, pv, legs,
        rl.reshape(36 * ROW), rinv.reshape(6 * ROW), bmat.reshape(36 * ROW),
    )  # fmt: skip
    if single:
        _eigen(bmat, sweeps, lam0, v, jw32)
    else:
        _eigen(bmat, sweeps, lam0, v, jw)
    # y = R^-T v
    for m in range(6):
        for i in range(5, -1, -1):
            for ln in range(LANES):
                acc[ln] = v[i, m, ln]
            for k in range(i + 1, 6):
                for ln in range(LANES):
                    acc[ln] -= rl[k, i, ln] * y[k, m, ln]
            for ln in range(LANES):
                y[i, m, ln] = acc[ln] * rinv[i, ln]
    # most horizontal first (y^T (I - K'(0)) y = 1: the share is y_x^2 + y_y^2), by a
    # branch-free sorting network
    for m in range(6):
        for ln in range(LANES):
            x[0, m, ln] = y[0, m, ln] ** 2 + y[1, m, ln] ** 2
    for sweep in range(5):
        for m in range(5 - sweep):
            for ln in range(LANES):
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


@numba.njit(**JIT_OPTIONS)
def participation(lam, hx, hy, dd, legs, khg, kvg, cg, sqrt_mp, nref, gx, gy, gnd):
    """What a horizontal sensor sees of each refined mode, from its condensed legs.

    At the mode's ``lam`` each leg answers an attachment displacement ``a`` with translation
    ``w1 a`` and tilt ``w2 a`` (horizontal; ``(w1, w2) = kh_p A^-1 v``, see
    :func:`_coefficients`) and vertical translation ``wz a_z``; the foot moves by
    ``(w1 - L/2 w2) a``.  Outputs per mode (unnormalised, as ``z``): ``gx, gy`` the
    participation in rigid ground translation ``sqrt(M_p) z_xy + sum_i m_i w1_i a_i,xy``
    (``phi^T M r`` times ``sqrt(E)``) and ``gnd`` twice the strain energy in the foot-ground
    links, ``sum_i (kh_g (w1 - L/2 w2)^2 + C_g w2^2) |a_i,xy|^2 + kv_g wz^2 a_i,z^2`` (times
    ``E``)."""
    for j in range(nref):
        for ln in range(LANES):
            gx[j, ln] = sqrt_mp * hx[j, ln]
            gy[j, ln] = sqrt_mp * hy[j, ln]
            gnd[j, ln] = 0.0
        for i in range(3):
            khp = legs[i, 0]
            kvp = legs[i, 1]
            m = legs[i, 2]
            jt = legs[i, 3]
            h = legs[i, 4]
            for ln in range(LANES):
                g = khg[i, ln]
                w1, w2 = leg_weights(khp, m, jt, h, g, cg[i, ln], lam[j, ln])
                wz = kvp / (kvp + kvg[i, ln] - lam[j, ln] * m)
                ax = dd[j, 3 * i, ln]
                ay = dd[j, 3 * i + 1, ln]
                az = dd[j, 3 * i + 2, ln]
                gx[j, ln] += m * w1 * ax
                gy[j, ln] += m * w1 * ay
                foot = w1 - h * w2
                gnd[j, ln] += (g * foot * foot + cg[i, ln] * w2 * w2) * (ax * ax + ay * ay)
                gnd[j, ln] += kvg[i, ln] * wz * wz * az * az


@numba.njit(**JIT_OPTIONS)
def eigen_residual(u, legs, khg, kvg, cg, lam, z, pq, slot, res, wk):
    """Eigen-residual |T(lambda) z| / (lambda |z|) of mode ``pq[slot]`` of each lane."""
    lamg, zg, kh, kv, dkh, dkv, acc = wk
    for ln in range(LANES):
        m = pq[slot, ln]
        lamg[ln] = lam[m, ln]
        for r in range(6):
            zg[r, ln] = z[m, r, ln]
    _coefficients(lamg, legs, khg, kvg, cg, kh, kv, dkh, dkv)
    for r in range(6):
        for ln in range(LANES):
            acc[r, ln] = -lamg[ln] * zg[r, ln]
    for jc in range(9):
        i = jc // 3
        for ln in range(LANES):
            dot = 0.0
            for r in range(6):
                dot += u[jc, r] * zg[r, ln]
            k = kv[i, ln] if jc % 3 == 2 else kh[i, ln]
            for r in range(6):
                acc[r, ln] += k * dot * u[jc, r]
    for ln in range(LANES):
        num = 0.0
        den = 0.0
        for r in range(6):
            num += acc[r, ln] ** 2
            den += zg[r, ln] ** 2
        res[ln] = math.sqrt(num / den) / lamg[ln]
