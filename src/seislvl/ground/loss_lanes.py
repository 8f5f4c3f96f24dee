"""Compiled modal loss of the batched forward model's pair: each element's strain energy
times its loss factor, lane by lane.

With hysteretic loss each link's stiffness is ``k_e (1 + i eta_e)``; to first order in the
loss factors a mode's eigenvalue becomes ``lambda (1 + i eta)`` with
``eta = sum_e eta_e U_e / U`` (``U_e`` the mode's strain energy in link ``e``, ``U`` the
total), and its quality factor is ``1 / eta`` (the modal strain energy method; Ungar & Kerwin
1962, Johnson & Kienholz 1982).  The links are each foot's horizontal spring ``kh_g``, its
torque ``C_g`` and its vertical spring ``kv_g`` (Eqs. 5, 10) and the platform-leg springs
(Eqs. 7-9), whose energy is the rest of ``U = lambda E / 2``.  The energies come from the
condensed legs as in :func:`seislvl.ground.lanes.participation`; the lanes are laid out as
in :mod:`seislvl.ground.lanes`.

The first-order value holds while the loss couples each mode weakly to the others.  With
``c_ak`` twice the loss-weighted strain energy between the mass-normalised modes ``a`` and
``k`` (``c_aa = eta_a lambda_a``), the 2 x 2 problem ``diag(lambda) + i C`` of the two
moves ``a``'s first-order eigenvalue by ``delta = -w x^2 / (1 + sqrt(1 - x^2))``,
``w = ((lambda_a - lambda_k) + i (c_aa - c_kk)) / 2``, ``x = c_ak / w``, and its Q by about
``|Re delta| / lambda_a + |Im delta| / c_aa`` (relative).  That is summed over the other
refined modes (a loss is solved with all six platform modes refined) and, to leading order
(``c^2 / D``), over the legs' own modes with their top held (two horizontal and one
vertical per leg), which stand in for the 21-DOF problem's leg modes.  What those leave is
taken together: the sum of ``c_ak^2`` over all modes is ``f^T M^-1 f`` with
``f = K_eta phi_a`` (from the condensed legs), so the rest is that less the refined and the
legs' modes' (``rest``), and with ``g`` the smallest gap to the legs' modes (half the
distance to their top-held poles, as the certificate takes them) it is bounded by the
leading terms
``2 rest / (g lambda_a) + rest (c_aa + eta_max (lambda_a + g)) / (g^2 c_aa)`` and the
next, ``2 rest^2 / (g^3 c_aa)``, where ``sqrt(rest) <= g / 4`` (else no bound: infinite).
The larger sum over the pair is the reported estimate of the relative change of the pair's
Q (:attr:`seislvl.ground.forward.HorizontalModes.q_coupling`, times
:data:`seislvl.ground.link_loss.Q_SAFETY`).  A lossless mode (``c_aa = 0``) has none where
the draw has no lossy link, and an unbounded one (infinite) where it has.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from seislvl.ground.lanes import JIT_OPTIONS, LANES, leg_poles, leg_weights

__all__ = ["LANES_SOURCE_SHA256", "LOSS_COLUMNS", "mode_loss", "pair_loss"]

_START = 1e-3  # bound on the start's relative error (seislvl.ground.certificate)

#: SHA-256 of ``lanes.py``, whose functions and constants this module's compiled function
#: holds (see :data:`seislvl.ground.certificate.LANES_SOURCE_SHA256`).
LANES_SOURCE_SHA256 = "dc9d5a5195b775cea3c067dfbbafef68f78c450340cf47c00e451ee31867514a"

#: Columns of the loss factors: per foot (``3 i + k``) ``kh_g``, ``C_g``, ``kv_g``, then the
#: platform-leg springs.
LOSS_COLUMNS = ("kh_g", "c_g", "kv_g") * 3 + ("structure",)


@numba.njit(**JIT_OPTIONS)
def mode_loss(lam, ke, dd, nref, u, legs, khg, kvg, cg, eta, out, wk):
    """The loss of each of the ``nref`` refined modes, and between them.

    ``lam``, ``ke``, ``dd`` are :func:`seislvl.ground.lanes.newton_refine`'s eigenvalues,
    kinetic energies and attachment displacements, ``u`` the attachment rows
    (:attr:`seislvl.ground.forward.ForwardGeometry.u`), ``eta`` (10, LANES) the loss factors
    in the order of :data:`LOSS_COLUMNS`.  ``out`` is ``(share, cself, fnorm, cross, legc,
    legm)``: per mode the ground's share of its strain energy, ``c_aa`` and ``f^T M^-1 f``
    (both mass-normalised), (6, 6, LANES) ``|c_ak|``, (6, 3, 3, LANES) ``c_ak^2`` with the
    legs' own modes with their top held (per leg the lower and the upper horizontal one,
    both directions, and the vertical one) and (3, 3, 2, LANES) those modes' eigenvalues and
    ``c_kk`` (module docstring)."""
    share, cself, fnorm, cross, legc, legm = out
    wts, gacc, lacc, f, vec = wk
    for i in range(3):  # the legs' own modes, top held: (u, tilt) whitened by diag(m, J)
        khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
        sm = math.sqrt(m)
        sj = math.sqrt(jt)
        for ln in range(LANES):
            g = khg[i, ln]
            c = cg[i, ln]
            k11 = (khp + g) / m
            k22 = ((khp + g) * h * h + c) / jt
            k12 = (khp - g) * h / (sm * sj)
            half = 0.5 * (k11 + k22)
            dif = 0.5 * (k11 - k22)
            rad = math.sqrt(dif * dif + k12 * k12)
            # eigenvector of the lower eigenvalue half - rad, by the half-angle
            cos2 = -dif / rad if rad > 0.0 else 1.0
            cs = math.sqrt(max(0.5 * (1.0 + cos2), 0.0))
            sn = math.copysign(math.sqrt(max(0.5 * (1.0 - cos2), 0.0)), -k12)
            vec[i, 0, ln] = cs / sm  # lower mode (u, tilt), mass-normalised
            vec[i, 1, ln] = sn / sj
            vec[i, 2, ln] = -sn / sm  # upper mode
            vec[i, 3, ln] = cs / sj
            legm[i, 0, 0, ln] = half - rad
            legm[i, 1, 0, ln] = half + rad
            legm[i, 2, 0, ln] = (kvp + kvg[i, ln]) / m
            for k in range(2):
                pu = vec[i, 2 * k, ln]
                pt = vec[i, 2 * k + 1, ln]
                top = pu + h * pt
                foot = pu - h * pt
                legm[i, k, 1, ln] = (
                    eta[9, ln] * khp * top * top
                    + eta[3 * i, ln] * g * foot * foot
                    + eta[3 * i + 1, ln] * c * pt * pt
                )
            legm[i, 2, 1, ln] = (eta[9, ln] * kvp + eta[3 * i + 2, ln] * kvg[i, ln]) / m
    for j in range(nref):
        for i in range(3):
            khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
            for ln in range(LANES):
                w1, w2 = leg_weights(khp, m, jt, h, khg[i, ln], cg[i, ln], lam[j, ln])
                wts[j, i, 0, ln] = w1 - h * w2  # the foot
                wts[j, i, 1, ln] = w2  # the tilt
                wts[j, i, 2, ln] = kvp / (kvp + kvg[i, ln] - lam[j, ln] * m)
                wts[j, i, 3, ln] = 1.0 - (w1 + h * w2)  # the top spring's extension
    for j in range(nref):
        for k in range(j, nref):
            for ln in range(LANES):
                gacc[ln] = 0.0
                lacc[ln] = 0.0
            for i in range(3):
                for ln in range(LANES):
                    hh = dd[j, 3 * i, ln] * dd[k, 3 * i, ln]
                    hh += dd[j, 3 * i + 1, ln] * dd[k, 3 * i + 1, ln]
                    t_h = khg[i, ln] * wts[j, i, 0, ln] * wts[k, i, 0, ln] * hh
                    t_c = cg[i, ln] * wts[j, i, 1, ln] * wts[k, i, 1, ln] * hh
                    t_v = kvg[i, ln] * wts[j, i, 2, ln] * wts[k, i, 2, ln]
                    t_v *= dd[j, 3 * i + 2, ln] * dd[k, 3 * i + 2, ln]
                    gacc[ln] += t_h + t_c + t_v
                    lacc[ln] += eta[3 * i, ln] * t_h + eta[3 * i + 1, ln] * t_c
                    lacc[ln] += eta[3 * i + 2, ln] * t_v
            for ln in range(LANES):
                e_s = eta[9, ln]
                if k == j:
                    total = lam[j, ln] * ke[j, ln]
                    share[j, ln] = gacc[ln] / total
                    cself[j, ln] = (lacc[ln] + e_s * (total - gacc[ln])) / ke[j, ln]
                else:
                    # the structural part is minus the ground's: the total strain energy
                    # between two modes is lambda times their mass product, zero
                    c = abs(lacc[ln] - e_s * gacc[ln]) / math.sqrt(ke[j, ln] * ke[k, ln])
                    cross[j, k, ln] = c
                    cross[k, j, ln] = c
    for j in range(nref):
        for ln in range(LANES):
            fnorm[j, ln] = 0.0
        for r in range(6):  # the platform, in the coordinates of ``u`` (M_p = I)
            for ln in range(LANES):
                f[ln] = 0.0
            for i in range(3):
                khp = legs[i, 0]
                kvp = legs[i, 1]
                ux = u[3 * i, r]
                uy = u[3 * i + 1, r]
                uz = u[3 * i + 2, r]
                for ln in range(LANES):
                    hu = dd[j, 3 * i, ln] * ux + dd[j, 3 * i + 1, ln] * uy
                    f[ln] += khp * wts[j, i, 3, ln] * hu
                    f[ln] += kvp * (1.0 - wts[j, i, 2, ln]) * dd[j, 3 * i + 2, ln] * uz
            for ln in range(LANES):
                fnorm[j, ln] += (eta[9, ln] * f[ln]) ** 2
        for i in range(3):  # each leg: (u, tilt) per horizontal direction, and vertically
            khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
            for ln in range(LANES):
                top = eta[9, ln] * khp * wts[j, i, 3, ln]
                foot = eta[3 * i, ln] * khg[i, ln] * wts[j, i, 0, ln]
                tilt = eta[3 * i + 1, ln] * cg[i, ln] * wts[j, i, 1, ln]
                fu = foot - top
                ft = tilt - (top + foot) * h
                hh = dd[j, 3 * i, ln] ** 2 + dd[j, 3 * i + 1, ln] ** 2
                wz = wts[j, i, 2, ln]
                fz = eta[3 * i + 2, ln] * kvg[i, ln] * wz - eta[9, ln] * kvp * (1.0 - wz)
                fnorm[j, ln] += (fu * fu / m + ft * ft / jt) * hh
                fnorm[j, ln] += fz * fz / m * dd[j, 3 * i + 2, ln] ** 2
                for k in range(2):
                    p = fu * vec[i, 2 * k, ln] + ft * vec[i, 2 * k + 1, ln]
                    legc[j, i, k, ln] = p * p * hh / ke[j, ln]
                legc[j, i, 2, ln] = fz * fz / m * dd[j, 3 * i + 2, ln] ** 2 / ke[j, ln]
        for ln in range(LANES):
            fnorm[j, ln] /= ke[j, ln]


@numba.njit(**JIT_OPTIONS)
def _near(la, lk, ca, ck, c):
    """The change of mode ``a``'s Q, relative, by its coupling ``c`` to mode ``k`` (the 2 x 2
    problem of the two, module docstring)."""
    if c == 0.0:
        return 0.0
    w = 0.5 * complex(la - lk, ca - ck)
    if w == 0.0:  # an exactly degenerate pair: the 2 x 2 problem moves c_aa by +-c
        return c / la + c / ca
    x = c / w
    delta = -w * x * x / (1.0 + np.sqrt(1.0 - x * x))
    return abs(delta.real) / la + abs(delta.imag) / ca


@numba.njit(**JIT_OPTIONS)
def _leading(la, lk, ca, ck, c2):
    """:func:`_near` to leading order for a mode far from ``a`` (``c2 = c_ak^2``): the real
    and imaginary parts of ``c^2 / D`` with a margin for the next term, or the 2 x 2
    problem's bound where ``|x| > 1/2``."""
    dr = la - lk
    di = ca - ck
    d2 = dr * dr + di * di
    x2 = 4.0 * c2 / max(d2, 1e-300)
    if x2 > 0.25:
        m = math.sqrt(d2) + math.sqrt(c2)
        return m / la + m / ca
    return c2 / d2 * (abs(dr) / la + abs(di) / ca) * (1.0 + 0.5 * x2)


@numba.njit(**JIT_OPTIONS)
def _far(rest, gap, la, ca, eta, ln):
    """Bound on the relative change of Q by the modes left unrefined, whose ``sum c_ak^2`` is
    ``rest`` and whose eigenvalues are ``gap`` or more from ``la`` (module docstring)."""
    if not (gap > 0.0 and math.sqrt(rest) <= 0.25 * gap):
        return math.inf
    top = 0.0
    for k in range(10):
        top = max(top, eta[k, ln])
    real = 2.0 * rest / gap / la
    imag = (rest * (ca + top * (la + gap)) / gap**2 + 2.0 * rest * rest / gap**3) / ca
    return real + imag


@numba.njit(**JIT_OPTIONS)
def _far_gap(la, lam0, nref, legs, khg, kvg, cg, ln):
    """Smallest distance of ``la`` to the modes left unrefined: the unrefined start modes
    (less the start's error) and half the distance to the legs' own modes with their top
    held (as the certificate takes them)."""
    gap = math.inf
    for k in range(nref, 6):
        gap = min(gap, abs(la - lam0[k, ln]) - _START * lam0[k, ln])
    for i in range(3):
        khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
        hor, ver = leg_poles(khp, kvp, m, jt, h, khg[i, ln], cg[i, ln], kvg[i, ln])
        gap = min(gap, 0.5 * abs(la - hor), 0.5 * abs(la - ver))
    return gap


@numba.njit(**JIT_OPTIONS)
def pair_loss(lam, lam0, pq, nref, legs, khg, kvg, cg, eta, modes, res):
    """Modal loss of the pair ``pq`` (2, LANES) of each lane from :func:`mode_loss`'s
    ``modes``; ``lam0`` the start's eigenvalues.  Writes ``res`` (5, LANES): the ground's
    share of each mode's strain energy (``pq[0]``, ``pq[1]``), their loss factors ``eta``
    and the estimate of the relative change of their Q by their coupling to the other modes
    (the larger of the two; module docstring)."""
    share, cself, fnorm, cross, legc, legm = modes
    for ln in range(LANES):
        worst = 0.0
        top = 0.0
        for k in range(10):
            top = max(top, eta[k, ln])
        for slot in range(2):
            a = pq[slot, ln]
            la = lam[a, ln]
            ca = cself[a, ln]
            res[slot, ln] = share[a, ln]
            res[2 + slot, ln] = ca / la
            if not ca > 0.0:  # lossless: exactly so without a lossy link, else not bounded
                worst = max(worst, 0.0 if top == 0.0 else math.inf)
                continue
            near = 0.0
            rest = fnorm[a, ln] - ca * ca
            for k in range(nref):
                if k != a:
                    c = cross[a, k, ln]
                    near += _near(la, lam[k, ln], ca, cself[k, ln], c)
                    rest -= c * c
            for i in range(3):
                for k in range(3):
                    c2 = legc[a, i, k, ln]
                    near += _leading(la, legm[i, k, 0, ln], ca, legm[i, k, 1, ln], c2)
                    rest -= c2
            gap = _far_gap(la, lam0, nref, legs, khg, kvg, cg, ln)
            worst = max(worst, near + _far(max(rest, 0.0), gap, la, ca, eta, ln))
        res[4, ln] = worst
