"""Compiled certificate of the batched forward model: the rule and its proof, lane by lane.

:func:`identify_pair` applies the rule of
:func:`seislvl.model.horizontal.horizontal_pair_indices` to the refined modes of each draw and
certifies that neither an unrefined mode nor this solver's own error can change its answer
(the share sums, the gaps and the margins of the "Certificate" section of
:mod:`seislvl.ground.forward`).  The lanes are laid out as in :mod:`seislvl.ground.lanes`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from seislvl.ground.lanes import CONVERGED, JIT_OPTIONS, LANES, aligned_empty, fmax, fmin, leg_poles

__all__ = ["LANES_SOURCE_SHA256", "RULE_CONSTANTS", "identify_pair", "pair_workspace"]

#: SHA-256 of ``lanes.py``, whose constants this module's compiled functions hold.  Numba's
#: disk cache is invalidated only by a change to the file of the cached function itself, so
#: a change to ``lanes.py`` must change this line too (``tests/test_kernel.py`` checks it).
LANES_SOURCE_SHA256 = "6af02537a74a459a4a4ce06d7b4e74eb21d1ad0ce3355f73f2f73bcd4646d5f2"

_EPS = 2.220446049250313e-16
_DISTINCT = 1e-6  # smallest relative gap between refined eigenvalues
_MARGIN = 1e-9  # floor of the margin on shares (this solver's errors are ~1e-12)
_TOP_MIN = 1e-3  # below this, the rule's branch "nothing moves across p": not certified
_START = 1e-3  # bound on the start's relative error, for the gaps to unrefined modes
#: The rule's constants (:mod:`seislvl.model.horizontal`), written out here: the compiled
#: functions hold them, and Numba's disk cache notices a change to this file only, so a change
#: of the rule must change these lines too (``tests/test_kernel.py`` checks them).
RULE_CONSTANTS = {
    "VISIBILITY_RATIO": 0.5,
    "AMBIGUITY_RATIO": 0.5,
    "CONTENDER_SHARE": 0.1,
    "DEGENERATE_REL_GAP": 1e-11,
}
_VISIBILITY = RULE_CONSTANTS["VISIBILITY_RATIO"]
_AMBIGUITY = RULE_CONSTANTS["AMBIGUITY_RATIO"]
_CONTENDER = RULE_CONSTANTS["CONTENDER_SHARE"]
_DEGENERATE = RULE_CONSTANTS["DEGENERATE_REL_GAP"]  # relative, in omega^2
_HORIZONTAL = 0.1  # seislvl.model.modes turns a degenerate pair onto +X if both have this
#: round-off of the condensed problem T(lambda), in units of eps lambda (its entries are of the
#: size of the platform's eigenvalues, free of the leg-tilt stiffness)
_ROUND = 64.0
#: a pair within _FUZZ times this solver's eigenvalue error of _DEGENERATE is not certified
_FUZZ = 8.0


@numba.njit(**JIT_OPTIONS)
def _leg_poles(legs, khg, kvg, cg, poles):
    """The legs' own modes with their top held (the poles of the condensed stiffnesses, near
    which the 21-DOF problem's leg modes lie), by lanes: ``poles`` (6, LANES), per leg the
    lower horizontal (translation and tilt) and the vertical eigenvalue."""
    for i in range(3):
        khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
        for ln in range(LANES):
            hor, ver = leg_poles(khp, kvp, m, jt, h, khg[i, ln], cg[i, ln], kvg[i, ln])
            poles[2 * i, ln] = hor
            poles[2 * i + 1, ln] = ver


@numba.njit(inline="always", **JIT_OPTIONS)
def _rel(share, delta):
    """Relative error of a peak (and of a share) whose share along the axis is ``share``."""
    return 2.0 * delta * (1.0 + 1.0 / fmax(share, 1e-300))


@numba.njit(inline="always", **JIT_OPTIONS)
def _along(j, nx, ny, pw, hx, hy, ike, gx, gy, ln):
    """Share of mode ``j`` along the unit vector (nx, ny) and its peak per unit Q there (up to
    the common factor ``1 / sqrt(M_p)``)."""
    ph = nx * hx[j, ln] + ny * hy[j, ln]
    pg = nx * gx[j, ln] + ny * gy[j, ln]
    return ph * ph * ike[j, ln], pw[j, ln] * abs(ph) * abs(pg)


@numba.njit(**JIT_OPTIONS)
def _across_values(p, nref, pw, hx, hy, ike, gx, gy, sa, sp, ln):
    """Share ``sa[p, j, ln]`` and peak ``sp[p, j, ln]`` of each mode j across ``p``'s azimuth
    (:func:`_along` on the unit vector normal to it) of lane ``ln``."""
    nrm = math.sqrt(hx[p, ln] ** 2 + hy[p, ln] ** 2)
    nx = -hy[p, ln] / nrm
    ny = hx[p, ln] / nrm
    for j in range(nref):
        a, pk = _along(j, nx, ny, pw, hx, hy, ike, gx, gy, ln)
        sa[p, j, ln] = a
        sp[p, j, ln] = pk


@numba.njit(**JIT_OPTIONS)
def _across_lanes(nref, pw, hx, hy, ike, gx, gy, sa, sp, nx, ny):
    """:func:`_across_values` of every refined mode ``p`` on every lane, across the lanes (the
    same arithmetic, vectorised)."""
    for p in range(nref):
        for ln in range(LANES):
            nrm = math.sqrt(hx[p, ln] ** 2 + hy[p, ln] ** 2)
            nx[ln] = -hy[p, ln] / nrm
            ny[ln] = hx[p, ln] / nrm
        for j in range(nref):
            for ln in range(LANES):
                ph = nx[ln] * hx[j, ln] + ny[ln] * hy[j, ln]
                pg = nx[ln] * gx[j, ln] + ny[ln] * gy[j, ln]
                sa[p, j, ln] = ph * ph * ike[j, ln]
                sp[p, j, ln] = pw[j, ln] * abs(ph) * abs(pg)


@numba.njit(**JIT_OPTIONS)
def _across(p, nref, s1, s2, h_hi, sa, sp, delta, ln):
    """Step 2 of the rule across ``p``'s azimuth: the mode with the highest peak among those
    whose share is at least VISIBILITY_RATIO of the largest; the modes ``s1``, ``s2`` (a
    degenerate pair in the solver's basis, -1 if none) are left out if their largest share
    ``h_hi`` in any basis is below the gate.  ``sa``, ``sp`` are the shares and peaks across
    (:func:`_across_values`).  Returns the mode and the code (0, or 4 a share near the gate,
    5 a tie of peaks, 6 nothing across)."""
    top = 0.0
    total = 0.0
    for j in range(nref):
        a = sa[p, j, ln]
        total += a
        if j != p:
            top = fmax(top, a)
    if not top > _TOP_MIN:
        return -1, 6
    thr = _VISIBILITY * top
    if not (1.0 - total < thr - 2.0 * delta and h_hi < thr - 2.0 * delta):
        return -1, 4  # an unrefined mode (or the degenerate pair) could pass the gate
    q = -1
    pk1 = -1.0
    r1 = 0.0
    pk2 = -1.0
    r2 = 0.0
    for j in range(nref):
        if j == p or j == s1 or j == s2:
            continue
        a = sa[p, j, ln]
        pk = sp[p, j, ln]
        if not abs(a - thr) > 2.0 * delta:
            return -1, 4
        if a >= thr:
            r = _rel(a, delta)
            if pk > pk1:
                pk2, r2 = pk1, r1
                q, pk1, r1 = j, pk, r
            elif pk > pk2:
                pk2, r2 = pk, r
    if pk2 >= 0.0 and not pk1 * (1.0 - r1) > pk2 * (1.0 + r2):
        return -1, 5
    return q, 0


@numba.njit(**JIT_OPTIONS)
def _margin(k, p, q, nref, s1, s2, h_hi, pw, hx, hy, ike, gx, gy, delta, out, ln):
    """The margin of resonance ``k`` of the pair (p, q) along its own azimuth: the runner-up's
    share and peak fractions into ``out`` (NaN without a contender) and its index (-1); code
    0, or 10 where an unrefined mode, the degenerate pair ``s1``, ``s2``, a contender limit,
    a tie of runner-ups or the ambiguity limit is within the error."""
    nrm = math.sqrt(hx[k, ln] ** 2 + hy[k, ln] ** 2)
    nx = hx[k, ln] / nrm
    ny = hy[k, ln] / nrm
    ak, pk = _along(k, nx, ny, pw, hx, hy, ike, gx, gy, ln)
    if not pk > 0.0:
        return -1, 10
    rk = _rel(ak, delta)
    floor = _CONTENDER * ak
    total = 0.0
    for j in range(nref):
        a, _ = _along(j, nx, ny, pw, hx, hy, ike, gx, gy, ln)
        total += a
    if not (1.0 - total < floor - 2.0 * delta and h_hi < floor - 2.0 * delta):
        return -1, 10  # an unrefined mode (or the degenerate pair) could be a contender
    best = -1
    key1 = -1.0
    tol1 = 0.0
    key2 = -1.0
    tol2 = 0.0
    out[0] = np.nan
    out[1] = np.nan
    for j in range(nref):
        if j == p or j == q or j == s1 or j == s2:
            continue
        a, pj = _along(j, nx, ny, pw, hx, hy, ike, gx, gy, ln)
        if not abs(a - floor) > 2.0 * delta:
            return -1, 10
        if a < floor:
            continue
        fs = a / ak
        fp = pj / pk
        key = fmin(fs, fp)
        tol = key * (_rel(a, delta) + rk)
        if key > key1:
            key2, tol2 = key1, tol1
            best, key1, tol1 = j, key, tol
            out[0] = fs
            out[1] = fp
        elif key > key2:
            key2, tol2 = key, tol
    if key2 >= 0.0 and not key1 - tol1 > key2 + tol2:
        return -1, 10
    if best >= 0 and not abs(key1 - _AMBIGUITY) > tol1:
        return -1, 10
    return best, 0


@numba.njit(**JIT_OPTIONS)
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


@numba.njit(**JIT_OPTIONS)
def _checks(lam, lam0, nref, ke, step, gnd, poles, code, pre, pair):
    """The per-lane conditions of :func:`identify_pair` before the rule, across the lanes:
    ``code`` 1 (convergence), else 2 (distinctness), 8 (at the degeneracy limit) or 0;
    ``pair = (di, dj)`` the closest pair of refined modes (lower first,
    :func:`~seislvl.ground.lanes.closest_pairs`); ``pre = (worst, top, gap, lo, hi, delta,
    degen)`` the largest ``|step| lam``, the largest ``lam``, the smallest gap to the other
    modes, ``lam`` of the pair's lower and upper member, the error ``delta`` of the shares
    and whether the pair is degenerate (1.0 or 0.0).  Each is an array of its own (LANES):
    a loop that writes several rows of one array is not vectorised."""
    worst, top, gap, lo, hi, delta, degen = pre
    di, dj = pair
    for ln in range(LANES):
        code[ln] = 0
        worst[ln] = 0.0
        top[ln] = 0.0
    for j in range(nref):
        for ln in range(LANES):
            a = abs(step[j, ln])
            moved = abs(lam[j, ln] - lam0[j, ln])
            ok = a < CONVERGED and lam[j, ln] > 0.0 and ke[j, ln] > 0.0 and gnd[j, ln] > 0.0
            # a start this far off: the unrefined start values are in doubt
            ok = ok and (nref == 6 or moved <= _START * lam0[j, ln])
            code[ln] = code[ln] if ok else 1
            worst[ln] = fmax(worst[ln], a * lam[j, ln])
            top[ln] = fmax(top[ln], lam[j, ln])
    # the closest pair of refined eigenvalues (closest_pairs: the first of the closest)
    for ln in range(LANES):
        di[ln] = 0
        dj[ln] = 1
        lo[ln] = abs(lam[0, ln] - lam[1, ln])
    for i in range(nref):
        for j in range(i + 1, nref):
            for ln in range(LANES):
                d = abs(lam[i, ln] - lam[j, ln])
                closer = d < lo[ln]
                lo[ln] = d if closer else lo[ln]
                di[ln] = i if closer else di[ln]
                dj[ln] = j if closer else dj[ln]
    for ln in range(LANES):
        gap[ln] = np.inf
    # the smallest gap between the others, to the unrefined modes (at their start values,
    # within ~1e-4 relative) and to the legs' own modes
    for i in range(nref):
        for j in range(i + 1, nref):
            for ln in range(LANES):
                same = (i == di[ln] and j == dj[ln]) or (i == dj[ln] and j == di[ln])
                d = abs(lam[i, ln] - lam[j, ln])
                gap[ln] = gap[ln] if same else fmin(gap[ln], d)
        for j in range(nref, 6):
            for ln in range(LANES):
                d = fmax(abs(lam[i, ln] - lam0[j, ln]) - _START * lam0[j, ln], 0.0)
                gap[ln] = fmin(gap[ln], d)
    for ln in range(LANES):
        lo[ln] = np.inf
    for i in range(6):
        for j in range(nref):
            for ln in range(LANES):
                lo[ln] = fmin(lo[ln], abs(lam[j, ln] - poles[i, ln]))
    for ln in range(LANES):
        gap[ln] = fmin(gap[ln], 0.5 * lo[ln])
    for ln in range(LANES):  # the pair's members, lower first
        i = di[ln]
        j = dj[ln]
        li = lam[i, ln]
        lj = lam[j, ln]
        swap = lj < li
        di[ln] = j if swap else i
        dj[ln] = i if swap else j
        lo[ln] = lj if swap else li
        hi[ln] = li if swap else lj
    for ln in range(LANES):
        # this solver's error: the last Newton step and the round-off of T(lambda), of the
        # size of the largest refined eigenvalue, but within the closest pair's plane (in
        # the start basis, where T is nearly diagonal) of the size of the pair's own
        big = _ROUND * _EPS * top[ln] + worst[ln]
        big_pair = _ROUND * _EPS * hi[ln] + worst[ln]
        pair_gap = hi[ln] - lo[ln]
        distinct = gap[ln] / hi[ln] >= _DISTINCT  # else a second close pair: not handled
        dl = _MARGIN + 10.0 * big / gap[ln]
        # the rule's degeneracy limit, decided on this solver's eigenvalues
        gr = pair_gap / hi[ln]
        fuzz = _FUZZ * big_pair / hi[ln]
        degenerate = gr < _DEGENERATE - fuzz
        decided = degenerate or gr > _DEGENERATE + fuzz
        delta[ln] = dl if degenerate else dl + 12.0 * big_pair / pair_gap
        degen[ln] = 1.0 if degenerate else 0.0
        c = code[ln]
        c = c if c != 0 else (0 if distinct else 2)
        code[ln] = c if c != 0 else (0 if decided else 8)


@numba.njit(**JIT_OPTIONS)
def pair_workspace():
    """The workspaces of :func:`identify_pair`: ``(out, ike, pw, poles, sa, nxs, nys, sp, pre,
    cpair)``: a margin's (2,); per mode 1 / E and lam / G, and the legs' poles (6, LANES);
    every mode's share across every refined mode's azimuth (6, 6, LANES), the azimuths' x
    and y (LANES each) and every mode's peak across them (6, 6, LANES); ``_checks``' worst,
    top, gap, lo, hi, delta and degen, and the closest pair (LANES each: each its own
    array)."""
    pre = (
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
    )
    cpair = (aligned_empty((LANES,), np.int64), aligned_empty((LANES,), np.int64))
    return (
        aligned_empty((2,), np.float64),
        aligned_empty((6, LANES), np.float64),
        aligned_empty((6, LANES), np.float64),
        aligned_empty((6, LANES), np.float64),
        aligned_empty((6, 6, LANES), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((6, 6, LANES), np.float64),
        pre,
        cpair,
    )


@numba.njit(**JIT_OPTIONS)
def identify_pair(
    lam, lam0, nref, s, hx, hy, ke, z, dd, dks, step, gx, gy, gnd, legs, khg, kvg, cg,
    margins, pq, code, margin, flags, wk,
):  # fmt: skip
    """The rule of seislvl.model.horizontal.horizontal_pair_indices on the refined modes of each
    lane, and its certificate: ``pq`` (2, LANES) the pair (mode indices, lower first), ``code``
    0 where certified, else the failed condition (1 convergence, 2 distinctness, 3 first
    resonance, 4 the gate across it, 5 a tie of peaks across it, 6 nothing across it, 8 a
    pair at the degeneracy limit, 9 a degenerate pair whose basis matters, 10 a margin),
    ``margin`` (4, LANES) the share and peak fractions of the lower and the upper
    resonance's runner-up (NaN without one), ``flags`` bit 1 ambiguous, bit 2 degenerate.
    With ``margins`` False the margins are neither computed nor certified (they do not
    change the pair, only what is said of it): ``margin`` stays NaN and bit 1 of ``flags``
    says only that a pair member is degenerate with another mode.  ``wk`` holds the
    workspaces (:func:`pair_workspace`: allocated once by the caller, not per block)."""
    out, ike, pw, poles, sa, nxs, nys, sp, pre, cpair = wk
    # per mode, 1 / E and lam / G (a share is h^2 / E, a peak lam |h| |Gamma| / G), by lanes
    for j in range(nref):
        for ln in range(LANES):
            ike[j, ln] = 1.0 / ke[j, ln]
            pw[j, ln] = lam[j, ln] / gnd[j, ln]
    _leg_poles(legs, khg, kvg, cg, poles)
    # every mode's share and peak across every refined mode's azimuth (step 2 of the rule;
    # recomputed for a lane whose degenerate pair _align turns)
    _across_lanes(nref, pw, hx, hy, ike, gx, gy, sa, sp, nxs, nys)
    _checks(lam, lam0, nref, ke, step, gnd, poles, code, pre, cpair)
    for ln in range(LANES):
        pq[0, ln] = 0
        pq[1, ln] = 1
        flags[ln] = 0
        for c in range(4):
            margin[c, ln] = np.nan
        if code[ln] != 0:
            continue
        di = cpair[0][ln]
        dj = cpair[1][ln]
        delta = pre[5][ln]
        degenerate = pre[6][ln] != 0.0
        aligned = False
        h_hi = 0.0
        if degenerate:
            h_lo, h_hi = _align(di, dj, s, hx, hy, ke, z, dd, dks, ln)
            ike[di, ln] = 1.0 / ke[di, ln]
            ike[dj, ln] = 1.0 / ke[dj, ln]
            # seislvl.model.modes turns the pair onto +X if both shares exceed _HORIZONTAL in
            # its basis (any basis' shares lie in [h_lo, h_hi])
            aligned = h_lo > _HORIZONTAL + 0.01
            if not (aligned or h_hi < _HORIZONTAL - 0.01):
                code[ln] = 9
                continue
        # a degenerate pair in the solver's own basis must be too small to matter anywhere
        s1 = di if degenerate and not aligned else -1
        s2 = dj if degenerate and not aligned else -1
        # 1. gate by total share, the highest peak along the mode's own azimuth
        total = 0.0
        smax = 0.0
        for j in range(nref):
            total += s[j, ln]
            smax = fmax(smax, s[j, ln])
        thr = _VISIBILITY * smax
        if not (2.0 - total < thr - 2.0 * delta and h_hi < thr - 2.0 * delta):
            code[ln] = 3
            continue
        p = -1
        pk1 = -1.0
        r1 = 0.0
        p2 = -1
        pk2 = -1.0
        r2 = 0.0
        for j in range(nref):
            if j == s1 or j == s2:
                continue
            if not abs(s[j, ln] - thr) > 2.0 * delta:
                code[ln] = 3
                break
            if s[j, ln] >= thr:
                pk = pw[j, ln] * abs(hx[j, ln] * gx[j, ln] + hy[j, ln] * gy[j, ln])
                r = _rel(s[j, ln], delta)
                if pk > pk1:
                    p2, pk2, r2 = p, pk1, r1
                    p, pk1, r1 = j, pk, r
                elif pk > pk2:
                    p2, pk2, r2 = j, pk, r
        if code[ln] != 0:
            continue
        if degenerate:  # _align turned the pair: its shares and peaks across change
            for k in range(nref):
                _across_values(k, nref, pw, hx, hy, ike, gx, gy, sa, sp, ln)
        q, c = _across(p, nref, s1, s2, h_hi, sa, sp, delta, ln)
        if p2 >= 0 and not pk1 * (1.0 - r1) > pk2 * (1.0 + r2):
            # p and the next are too close to rank, but each names the other
            q2, c2 = _across(p2, nref, s1, s2, h_hi, sa, sp, delta, ln)
            if c != 0 or c2 != 0 or q != p2 or q2 != p:
                code[ln] = 3
                continue
        elif c != 0:
            code[ln] = c
            continue
        lo, hi = (q, p) if lam[q, ln] < lam[p, ln] else (p, q)
        pq[0, ln] = lo
        pq[1, ln] = hi
        # 3. the margins along each resonance's own azimuth
        ambiguous = False
        for slot in range(2 if margins else 0):
            k = lo if slot == 0 else hi
            r, c = _margin(k, p, q, nref, s1, s2, h_hi, pw, hx, hy, ike, gx, gy, delta, out, ln)
            if c != 0:
                code[ln] = c
                break
            margin[2 * slot, ln] = out[0]
            margin[2 * slot + 1, ln] = out[1]
            if r >= 0 and fmin(out[0], out[1]) >= _AMBIGUITY:
                ambiguous = True
        if code[ln] != 0:
            continue
        # 4. degeneracy: of the pair (no direction), or of one of it with another mode
        if degenerate and aligned:
            in_p = di == p or di == q
            in_q = dj == p or dj == q
            if in_p and in_q:
                flags[ln] |= 2
            elif in_p or in_q:
                ambiguous = True
        if ambiguous:
            flags[ln] |= 1
