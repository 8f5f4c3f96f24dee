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
import numpy as np

from seislvl.ground.fused import (
    JIT_OPTIONS,
    LANES,
    ROW,
    residual,
    start_pre,
    start_sort,
)

__all__ = [
    "CONVERGED",
    "FUSED_SOURCE_SHA256",
    "JIT_OPTIONS",
    "LANES",
    "MAX_STEPS",
    "ROW",
    "aligned_empty",
    "azimuth_deg",
    "closest_pairs",
    "eigen_residual",
    "fmax",
    "fmin",
    "guyan_start",
    "leg_poles",
    "leg_weights",
    "participation",
]

#: SHA-256 of ``fused.py``, whose functions and constants this module's compiled functions
#: hold (see :data:`seislvl.ground.certificate.LANES_SOURCE_SHA256`).
FUSED_SOURCE_SHA256 = "c4f9c8e8d296df9d0a206308c5caf6e3d4d588ab81228b06fde1a48f0283b564"
#: Relative size of the last Newton step below which a mode has converged.
CONVERGED = 1e-9
#: Newton steps per mode (two, more where a lane has not converged).
MAX_STEPS = 4


@numba.njit(**JIT_OPTIONS)
def aligned_empty(shape, dtype):
    """``np.empty(shape, dtype)`` whose data start on a 64-byte boundary (a cache line).

    Numba aligns an array to 32 bytes only: an array that starts mid-line has every 64-byte
    vector load across its lanes span two cache lines (rows of
    :data:`LANES` or :data:`ROW` doubles keep the alignment of the first).  On a buffer 32
    bytes off a line the Newton step takes about half as long again
    (``benchmarks/bench_forward.py --alignment`` measures it); every array of the kernel's
    blocks is taken from here."""
    n = 1
    for size in shape:
        n *= size
    raw = np.empty(n + 64, dtype)  # 64 elements: at least a line for any item size
    off = ((-raw.ctypes.data) % 64) // raw.itemsize  # Numba's 32-byte alignment: a multiple
    return raw[off : off + n].reshape(shape)


@numba.njit(inline="always", **JIT_OPTIONS)
def fmax(a, b):
    """``max(a, b)`` as Python takes it (``b`` where ``b > a``, else ``a``), inlined: Numba's
    builtin ``max`` is a call, which keeps the loop around it from vectorising."""
    return b if b > a else a


@numba.njit(inline="always", **JIT_OPTIONS)
def fmin(a, b):
    """``min(a, b)`` as Python takes it (``b`` where ``b < a``, else ``a``), inlined (see
    :func:`fmax`)."""
    return b if b < a else a


@numba.njit(inline="always", **JIT_OPTIONS)
def leg_weights(khp, m, jt, h, g, c, lam):
    """A leg's horizontal translation and tilt per unit attachment displacement at ``lam``,
    ``(w1, w2) = kh_p A^-1 v`` (module docstring of :mod:`seislvl.ground.forward`)."""
    a11 = khp + g - lam * m
    a12 = (khp - g) * h
    a22 = (khp + g) * h * h + c - lam * jt
    f = khp / (a11 * a22 - a12 * a12)
    return (a22 - a12 * h) * f, (a11 * h - a12) * f


@numba.njit(inline="always", **JIT_OPTIONS)
def leg_poles(khp, kvp, m, jt, h, g, c, kvg):
    """A leg's own modes with its top held (the poles of its condensed stiffnesses, near
    which the 21-DOF problem's leg modes lie): the lower horizontal (translation and tilt)
    and the vertical eigenvalue."""
    a11 = (khp + g) / m
    a22 = ((khp + g) * h * h + c) / jt
    a12 = (khp - g) * h
    det = a11 * a22 - a12 * a12 / (m * jt)
    half = 0.5 * (a11 + a22)
    return det / (half + math.sqrt(fmax(half * half - det, 0.0))), (kvp + kvg) / m


#: Cephes' ``atan`` (Moshier, ``atan.c``): the rational approximation on [0, 0.66] after
#: the reduction by tan(3 pi / 8) and 0.66, relative error 1.8e-16 in double precision.
_ATAN_P = (
    -8.750608600031904122785e-1,
    -1.615753718733365076637e1,
    -7.500855792314704667340e1,
    -1.228866684490136173410e2,
    -6.485021904942025371773e1,
)
_ATAN_Q = (
    2.485846490142306297962e1,
    1.650270098316988542046e2,
    4.328810604912902668951e2,
    4.853903996359136964868e2,
    1.945506571482613964425e2,
)
_MOREBITS = 6.123233995736765886130e-17  # pi / 2 less its double


@numba.njit(inline="always", **JIT_OPTIONS)
def azimuth_deg(ux, uy):
    """The azimuth in [0, 180) degrees of the direction (ux, uy) (sign free), as
    ``math.degrees(math.atan2(uy, ux))`` of the representative with ``ux > 0`` (or ``ux = 0,
    uy > 0``) taken into [0, 180), and 0 where that is within 1e-9 degrees of 0.  Branch-free
    (the lanes vectorise; libm's ``atan2`` is a scalar call per draw, and a loop with a call
    is not vectorised): Cephes' ``atan`` on ``min(|ux|, |uy|) / max(|ux|, |uy|)``, its
    reductions and octants as selects."""
    ax = abs(ux)
    ay = abs(uy)
    big = fmax(ax, ay)
    t = fmin(ax, ay) / big if big > 0.0 else 0.0  # in [0, 1]
    # t <= 0.66: atan(t); above: pi/4 + atan((t - 1) / (t + 1))
    hi = t > 0.66
    x = (t - 1.0) / (t + 1.0) if hi else t
    z = x * x
    p = (((_ATAN_P[0] * z + _ATAN_P[1]) * z + _ATAN_P[2]) * z + _ATAN_P[3]) * z + _ATAN_P[4]
    q = ((((z + _ATAN_Q[0]) * z + _ATAN_Q[1]) * z + _ATAN_Q[2]) * z + _ATAN_Q[3]) * z
    q += _ATAN_Q[4]
    a = x * (z * p / q) + x
    a = (0.25 * math.pi + (a + 0.5 * _MOREBITS)) if hi else a
    # the octant: |uy| > |ux| is pi/2 - a
    a = (0.5 * math.pi - a + _MOREBITS) if ay > ax else a
    # the sign: ux and uy of the same sign is the first quadrant, else the fourth
    neg = (ux < 0.0) != (uy < 0.0) and ax != 0.0 and ay != 0.0
    deg = a * (180.0 / math.pi)
    deg = 0.0 if deg < 1e-9 else deg
    return 180.0 - deg if neg and deg != 0.0 else deg


@numba.njit(**JIT_OPTIONS)
def closest_pairs(lam, nref, pair):
    """The two closest of the first ``nref`` eigenvalues of each lane, across the lanes:
    ``pair = (di, dj, gap, top)`` (LANES each) their indices (lower first; the first pair
    of the closest in the order (0, 1), (0, 2), ..., (1, 2), ...), ``lam[dj] - lam[di]``
    and ``lam[dj]``.  Each is an array of its own: a loop that writes several rows of one
    array is not vectorised."""
    di, dj, gap, top = pair
    for ln in range(LANES):
        a = lam[0, ln]
        b = lam[1, ln]
        low = b < a
        di[ln] = 1 if low else 0
        dj[ln] = 0 if low else 1
        gap[ln] = abs(a - b)
        top[ln] = fmax(a, b)
    for i in range(nref):
        for j in range(i + 1, nref):
            if i == 0 and j == 1:
                continue
            for ln in range(LANES):
                a = lam[i, ln]
                b = lam[j, ln]
                d = abs(a - b)
                closer = d < gap[ln]
                low = b < a
                di[ln] = (j if low else i) if closer else di[ln]
                dj[ln] = (i if low else j) if closer else dj[ln]
                gap[ln] = d if closer else gap[ln]
                top[ln] = fmax(a, b) if closer else top[ln]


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
    draws (:func:`seislvl.ground.fused.start_pre` and
    :func:`~seislvl.ground.fused.start_sort` read and write the rows flat).  ``wk`` is
    ``(c, rl, rinv, v, acc)``: C = R^-1 K R^-T (6, 6, ROW, upper triangle), the Cholesky
    factor R (6, 6, ROW, lower triangle) and its inverse diagonal (6, ROW), the Jacobi's
    eigenvectors (6, 6, ROW) and a scratch row (LANES).  The modes are sorted most
    horizontal first.

    The Jacobi runs in float64 on the workspace ``jw`` or, where ``single``, in float32 on
    ``jw32`` (each ``(a, v, cs, sn, tp)``): about twice as fast, and enough where the feet
    differ (the Newton steps that follow are float64 and work in any basis), but it resolves
    a nearly degenerate pair's plane only to float32's 1e-7, which the pairs of feet alike
    need (:func:`seislvl.ground.kernel.certified_pairs`)."""
    bmat, rl, rinv, v, acc = wk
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
    # most horizontal first (y^T (I - K'(0)) y = 1: the share is y_x^2 + y_y^2)
    start_sort(y.reshape(36 * ROW), lam0.reshape(6 * ROW))


@numba.njit(**JIT_OPTIONS)
def participation(lam, hx, hy, dd, legs, khg, kvg, cg, sqrt_mp, nref, gx, gy, gnd):
    """What a horizontal sensor sees of each refined mode, from its condensed legs.

    At the mode's ``lam`` each leg answers an attachment displacement ``a`` with translation
    ``w1 a`` and tilt ``w2 a`` (horizontal; ``(w1, w2) = kh_p A^-1 v``, see
    :func:`leg_weights`) and vertical translation ``wz a_z``; the foot moves by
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
    """Eigen-residual |T(lambda) z| / (lambda |z|) of mode ``pq[slot]`` of each lane: the
    modes gathered into ``wk = (lamg, zg)`` ((LANES), (6, ROW)), then
    :func:`seislvl.ground.fused.residual` (``khg``, ``kvg``, ``cg`` (3, ROW))."""
    lamg, zg = wk
    for ln in range(LANES):
        m = pq[slot, ln]
        lamg[ln] = lam[m, ln]
        for r in range(6):
            zg[r, ln] = z[m, r, ln]
    residual(
        lamg, zg.reshape(6 * ROW), khg.reshape(3 * ROW), kvg.reshape(3 * ROW),
        cg.reshape(3 * ROW), legs, u, res,
    )  # fmt: skip
