"""Compiled directions of a close pair in the batched forward model: each member from the pair's
own plane, lane by lane.

Each Newton step of :func:`seislvl.ground.refine.newton_refine` solves the mode's vector at the
eigenvalue before that step's update, so a mode's mixture with a partner ``g`` away (relative,
in omega^2) is off by about the last step over ``g``, for instance 1e-6 rad (1e-4 degrees) on a
pair split by 4e-6; the eigen-residual does not show it (the mixture's residual is that times
``g``), and the certificate allows for it in the shares, not in the directions.
:func:`resolve_close_pair` takes such a pair's directions from the null vectors of the 2 x 2
condensed problem of its plane at each member's own eigenvalue instead, for the draws whose
feet differ (:func:`seislvl.ground.kernel.certified_pairs`; tested within 1e-8 degrees of
50-digit arithmetic). Where the feet are alike the Newton vectors are kept: on the symmetric
tripod the start basis already resolves the pair, whose split falls in :data:`CLOSE_PAIR` for
most draws, so that resolving every such lane would cost much of the kernel's time for nothing;
under a tilted geometry the pairs of feet alike stay within 1e-6 degrees (both tested). A
pair split by less than the range after a float32 start is left to the float64 second pass
(:func:`seislvl.ground.kernel.certified_pairs`).  The lanes are laid out as in
:mod:`seislvl.ground.lanes`.
"""

from __future__ import annotations

import math

import numba

from seislvl.ground.lanes import JIT_OPTIONS, LANES, leg_weights

__all__ = ["CLOSE_PAIR", "LANES_SOURCE_SHA256", "resolve_close_pair"]

#: SHA-256 of ``lanes.py``, whose functions and constants this module's compiled functions
#: hold (see :data:`seislvl.ground.certificate.LANES_SOURCE_SHA256`).
LANES_SOURCE_SHA256 = "6af02537a74a459a4a4ce06d7b4e74eb21d1ad0ce3355f73f2f73bcd4646d5f2"

#: Relative gaps (in omega^2) of the closest refined pair within which
#: :func:`resolve_close_pair` takes their directions from their plane.  Below it the null
#: vector's own round-off over the gap grows past what the start basis gives where symmetry
#: makes such a split (feet alike on the symmetric tripod, split by 1e-10 to 1e-7: within
#: 1e-5 degrees, tested; the certificate aligns a degenerate pair); per-foot draws come that
#: close about never (``benchmarks/bench_forward.py`` prints the smallest split).  Above it
#: the Newton vectors are as good: their error falls as the gap grows.
CLOSE_PAIR = (1e-7, 1e-3)


@numba.njit(**JIT_OPTIONS)
def _plane_form(legs, khg, kvg, cg, lam, z, dd, i, j, ln, dks, m):
    """The condensed ``T(lam)`` between modes ``i`` and ``j`` of lane ``ln`` (2 x 2, as
    ``(a11, a12, a22)``), and the legs' ``dk/dlambda`` at ``lam`` into ``dks[m]``."""
    a11 = 0.0
    a12 = 0.0
    a22 = 0.0
    for r in range(6):
        a11 -= lam * z[i, r, ln] * z[i, r, ln]
        a12 -= lam * z[i, r, ln] * z[j, r, ln]
        a22 -= lam * z[j, r, ln] * z[j, r, ln]
    for leg in range(3):
        khp, kvp, mass, jt, h = legs[leg, 0], legs[leg, 1], legs[leg, 2], legs[leg, 3], legs[leg, 4]
        w1, w2 = leg_weights(khp, mass, jt, h, khg[leg, ln], cg[leg, ln], lam)
        kh = khp - khp * (w1 + h * w2)
        az = kvg[leg, ln] - lam * mass
        wz = kvp / (kvp + az)
        kv = wz * az
        dks[m, 2 * leg, ln] = -(mass * w1 * w1 + jt * w2 * w2)
        dks[m, 2 * leg + 1, ln] = -mass * wz * wz
        for c in range(3):
            k = 3 * leg + c
            kc = kv if c == 2 else kh
            a11 += kc * dd[i, k, ln] * dd[i, k, ln]
            a12 += kc * dd[i, k, ln] * dd[j, k, ln]
            a22 += kc * dd[j, k, ln] * dd[j, k, ln]
    return a11, a12, a22


@numba.njit(**JIT_OPTIONS)
def resolve_close_pair(legs, khg, kvg, cg, lam, pair, s, hx, hy, ke, z, dd, dks):
    """The directions of the closest refined pair where it is close, from its own plane.

    Where the closest refined pair's relative gap lies within :data:`CLOSE_PAIR`, each
    member's vector is replaced by the null vector of the 2 x 2 ``Z^T T(lambda_m) Z`` of the
    pair's plane ``Z`` at its own eigenvalue (module docstring), which is off by the
    eigenvalue's and ``T``'s round-off over the gap (about 1e-14 / g) instead of the last
    Newton step over it.  ``z``, ``dd`` (the attachment displacements), ``hx``, ``hy``,
    ``ke``, ``s`` and ``dks`` are updated for the two modes.  Lane by lane: such pairs are
    rare where the feet differ (about 4 in 1e4 draws over the prior ranges), so only the
    lanes that hold one do the work."""
    lo_gap, hi_gap = CLOSE_PAIR
    pdi, pdj, pgap, ptop = pair
    for ln in range(LANES):
        di = pdi[ln]
        dj = pdj[ln]
        gap = pgap[ln] / ptop[ln]
        if not (lo_gap < gap < hi_gap):
            continue
        # each member: the null vector of its 2 x 2 form, from the partner's row, turned
        # towards the member's own vector
        _, b12, b22 = _plane_form(legs, khg, kvg, cg, lam[di, ln], z, dd, di, dj, ln, dks, di)
        a11, a12, _ = _plane_form(legs, khg, kvg, cg, lam[dj, ln], z, dd, di, dj, ln, dks, dj)
        ni = math.copysign(math.sqrt(b22 * b22 + b12 * b12), b22)
        nj = math.copysign(math.sqrt(a12 * a12 + a11 * a11), a11)
        y1i, y2i = b22 / ni, -b12 / ni
        y1j, y2j = -a12 / nj, a11 / nj
        for r in range(6):
            zi = z[di, r, ln]
            zj = z[dj, r, ln]
            z[di, r, ln] = y1i * zi + y2i * zj
            z[dj, r, ln] = y1j * zi + y2j * zj
        for c in range(9):
            ai = dd[di, c, ln]
            aj = dd[dj, c, ln]
            dd[di, c, ln] = y1i * ai + y2i * aj
            dd[dj, c, ln] = y1j * ai + y2j * aj
        for m in (di, dj):
            e = 0.0
            for r in range(6):
                e += z[m, r, ln] * z[m, r, ln]
            for leg in range(3):
                hh = dd[m, 3 * leg, ln] ** 2 + dd[m, 3 * leg + 1, ln] ** 2
                e -= (
                    dks[m, 2 * leg, ln] * hh + dks[m, 2 * leg + 1, ln] * dd[m, 3 * leg + 2, ln] ** 2
                )
            ke[m, ln] = e
            hx[m, ln] = z[m, 0, ln]
            hy[m, ln] = z[m, 1, ln]
            s[m, ln] = (hx[m, ln] ** 2 + hy[m, ln] ** 2) / e
