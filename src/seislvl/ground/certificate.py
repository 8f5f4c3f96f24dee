"""Compiled certificate of the batched forward model: the rule and its proof, lane by lane.

:func:`identify_pair` applies the rule of :func:`seislvl.model.modes.horizontal_pair_indices`
to the refined modes of each draw and certifies that no unrefined mode can change its
answer (the share sums, the gaps and the margins of the "Certificate" section of
:mod:`seislvl.ground.forward`).  The lanes are laid out as in :mod:`seislvl.ground.lanes`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from seislvl.ground.lanes import CONVERGED, JIT_OPTIONS, LANES
from seislvl.model import VISIBILITY_RATIO

__all__ = ["LANES_SOURCE_SHA256", "identify_pair"]

#: SHA-256 of ``lanes.py``, whose constants this module's compiled functions hold.  Numba's
#: disk cache is invalidated only by a change to the file of the cached function itself, so
#: a change to ``lanes.py`` must change this line too (``tests/test_kernel.py`` checks it).
LANES_SOURCE_SHA256 = "d4cee8330d5f6e7f9fa7cd0303eff85d98b40750ab053eb7175a60202e3f5ee3"

_EPS = 2.220446049250313e-16
_DISTINCT = 1e-6  # smallest relative gap between refined eigenvalues
_MARGIN = 1e-6  # floor of the margin on shares
_TIE_F = 1e-7  # margin on the frequency distances of step 3, relative to f_p
_TOP_MIN = 1e-3  # below this, the rule's branch "nothing moves across p": not certified
_START = 1e-3  # bound on the start's relative error, for the gaps to unrefined modes
_DEGENERATE = 1e-7  # seislvl.model.modes re-aligns modes closer than this (relative)
_HORIZONTAL = 0.1  # ... if both have at least this horizontal share
#: its relative gaps are off ours by up to ~2.6 eps lambda_max / lambda (measured): a pair
#: within _FUZZ times that of _DEGENERATE is not certified
_FUZZ = 8.0


@numba.njit(**JIT_OPTIONS)
def _lambda_max(legs, khg, kvg, cg, ln):
    """An upper estimate of the 21-DOF problem's largest eigenvalue (the legs' own modes)."""
    big = 0.0
    for i in range(3):
        khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
        g = khp + khg[i, ln]
        big = max(big, g / m + (g * h * h + cg[i, ln]) / jt, (kvp + kvg[i, ln]) / m)
    return big


@numba.njit(**JIT_OPTIONS)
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


@numba.njit(**JIT_OPTIONS)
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
def identify_pair(lam, lam0, nref, s, hx, hy, ke, z, dd, dks, step, legs, khg, kvg, cg, pq, code):
    """The rule of seislvl.model.modes.horizontal_pair_indices on the six refined modes of each
    lane, and its certificate: ``pq`` (2, LANES) the pair (mode indices), ``code`` 0 where
    certified, else the failed condition (1 convergence, 2 distinctness, 3 first resonance,
    4 visibility threshold, 5 nearest-frequency tie, 6 nothing across p)."""
    for ln in range(LANES):
        pq[0, ln] = 0
        pq[1, ln] = 1
        code[ln] = 0
        worst = 0.0
        for j in range(nref):
            a = abs(step[j, ln])
            moved = abs(lam[j, ln] - lam0[j, ln])
            if not (a < CONVERGED and lam[j, ln] > 0.0 and ke[j, ln] > 0.0):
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
