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
refined modes (with a loss all six platform modes are refined, the three outside the
pair's rule by one Newton step) and, to leading order
(``c^2 / D``, its real and imaginary parts each times ``1 + x^2 / 2`` for the next term;
where ``|x| > 1/2`` the 2 x 2 problem's bound ``(|D| + |c|) (1 / lambda_a + 1 / c_aa)``),
over the legs' own modes with their top held (two horizontal and one vertical per leg),
which stand in for the 21-DOF problem's leg modes.  What those leave is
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

from seislvl.ground.lanes import JIT_OPTIONS, LANES, fmax, fmin, leg_weights

__all__ = ["LANES_SOURCE_SHA256", "LOSS_COLUMNS", "mode_loss", "mode_views", "pair_loss"]

_START = 1e-3  # bound on the start's relative error (seislvl.ground.certificate)

#: SHA-256 of ``lanes.py``, whose functions and constants this module's compiled function
#: holds (see :data:`seislvl.ground.certificate.LANES_SOURCE_SHA256`).
LANES_SOURCE_SHA256 = "6af02537a74a459a4a4ce06d7b4e74eb21d1ad0ce3355f73f2f73bcd4646d5f2"

#: Columns of the loss factors: per foot (``3 i + k``) ``kh_g``, ``C_g``, ``kv_g``, then the
#: platform-leg springs.
LOSS_COLUMNS = ("kh_g", "c_g", "kv_g") * 3 + ("structure",)


@numba.njit(inline="always", **JIT_OPTIONS)
def _leg_force(
    khp, kvp, im, h, e_top, e_foot, e_tilt, e_v, khg, cg, kvg, w_foot, w_tilt, wz, w_top, dx,
    dy, dz,
):  # fmt: skip
    """``f = K_eta phi`` of a pair member on one leg (the leg's ``khp``, ``kvp``, ``1 / m``,
    ``h``; the loss factors of its top spring, foot, torque and vertical link; the ground's
    values; the member's leg weights and attachment displacement ``dx, dy, dz``): its (u,
    tilt) components per unit horizontal attachment displacement, the squared horizontal
    attachment displacement and the vertical part of ``f^T M^-1 f``.  It takes scalars: a
    helper compiled inline that takes arrays leaves Numba's reference counting of them in
    the loop, calls that keep the loop from vectorising."""
    top = e_top * khp * w_top
    foot = e_foot * khg * w_foot
    tilt = e_tilt * cg * w_tilt
    hh = dx**2 + dy**2
    fz = e_v * kvg * wz - e_top * kvp * (1.0 - wz)
    return foot - top, tilt - (top + foot) * h, hh, fz * fz * im * dz**2


@numba.njit(**JIT_OPTIONS)
def mode_views(dd, out, wk):
    """The flat views :func:`mode_loss` takes as ``flat``, of its arrays ``dd``, ``out`` and
    ``wk``."""
    cross, legc, legm = out[3], out[4], out[5]
    wts, vec, pdd, pw, deta, coef = wk[0], wk[1], wk[2], wk[3], wk[6], wk[8]
    return (
        legm.reshape(legm.size),
        vec.reshape(vec.size),
        wts.reshape(wts.size),
        deta.reshape(deta.size),
        pw.reshape(pw.size),
        coef.reshape(coef.size),
        legc.reshape(legc.size),
        dd.reshape(dd.size),
        cross.reshape(cross.size),
        pdd.reshape(pdd.size),
    )


@numba.njit(**JIT_OPTIONS)
def mode_loss(lam, ke, dd, pq, nref, u, legs, khg, kvg, cg, eta, out, wk, flat):
    """The loss of each of the ``nref`` refined modes, and between the pair ``pq`` (2, LANES)
    and the others.

    ``lam``, ``ke``, ``dd`` are :func:`seislvl.ground.refine.newton_refine`'s eigenvalues,
    kinetic energies and attachment displacements, ``u`` the attachment rows
    (:attr:`seislvl.ground.forward.ForwardGeometry.u`), ``eta`` (10, LANES) the loss factors
    in the order of :data:`LOSS_COLUMNS`.  ``out`` is ``(cself, share, fnorm, cross, legc,
    legm)``: (6, LANES) each mode's ``c_aa`` (mass-normalised); per pair member (first axis
    2) the ground's share of its strain energy, its ``f^T M^-1 f`` (mass-normalised),
    (2, 6, LANES) ``|c_ak|`` with every refined mode (zero for itself) and (2, 3, 4, LANES)
    ``c_ak^2`` with the legs' own modes with their top held (per leg the lower and the upper
    horizontal one, both directions, and the vertical one; the fourth row the leg's part of
    ``f^T M^-1 f``, not normalised); and (3, 3, 2, LANES) those modes' eigenvalues and
    ``c_kk`` (module docstring).  ``wk`` holds the workspaces
    ``(wts, vec, pdd, pw, pke, plam, deta, rke, coef)``: (6, 3, 3, LANES), (3, 4, LANES),
    (2, 9, LANES), (2, 3, 4, LANES), (2, LANES), (2, LANES), (9, LANES), (6, LANES) and
    (2, 11, LANES); ``flat`` the flat views (:func:`mode_views`) of ``legm``, ``vec``,
    ``wts``, ``deta``, ``pw``, ``coef``, ``legc``, ``dd``, ``cross`` and ``pdd``, made once
    by the caller (reshaping the 4-D arrays in each call took a measurable part of it).

    A link's loss enters through ``eta_e - eta_s`` (``eta_s`` the platform-leg springs'):
    between two modes the strain energies of all links sum to zero, so the loss-weighted sum
    is that of the ground's links with those differences (exactly zero where every link has
    the structure's loss factor), and a mode's own is that plus ``eta_s lambda E``.  The
    pair members' attachment displacements and energies are gathered into ``wk`` first, so
    that every loop runs across the lanes; their leg weights are computed again from their
    eigenvalues (the same arithmetic as the refined modes': the same values, without a
    gather), and the per-member factors of the couplings once per member, not per mode."""
    cself, share, fnorm, _, legc, _ = out
    wts, vec, pdd, pw, pke, plam, deta, rke, coef = wk
    # the loops that write several rows of one array write them through its flat view, at
    # constant offsets from a row of their own (the compiler then proves the stores apart;
    # through the rows of a multi-dimensional array the loops ran about six times slower)
    legm_f, vec_f, wts_f, deta_f, pw_f, coef_f, legc_f, dd_f, cross_f, pdd_f = flat
    for ln in range(LANES):  # each ground link's loss factor less the structure's
        for e in range(9):
            deta_f[e * LANES + ln] = eta[e, ln] - eta[9, ln]
    for i in range(3):  # the legs' own modes, top held: (u, tilt) whitened by diag(m, J)
        khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
        sm = math.sqrt(m)
        sj = math.sqrt(jt)
        im = 1.0 / m
        ij = 1.0 / jt
        ism = 1.0 / sm
        isj = 1.0 / sj
        ov = i * 4 * LANES  # vec[i, k]: ov + k * LANES
        om = i * 6 * LANES  # legm[i, k, c]: om + (2 k + c) * LANES
        for ln in range(LANES):
            g = khg[i, ln]
            c = cg[i, ln]
            k11 = (khp + g) * im
            k22 = ((khp + g) * h * h + c) * ij
            k12 = (khp - g) * h * (ism * isj)
            half = 0.5 * (k11 + k22)
            dif = 0.5 * (k11 - k22)
            rad = math.sqrt(dif * dif + k12 * k12)
            # eigenvector of the lower eigenvalue half - rad, by the half-angle
            cos2 = -dif / rad if rad > 0.0 else 1.0
            cs = math.sqrt(fmax(0.5 * (1.0 + cos2), 0.0))
            sn = math.copysign(math.sqrt(fmax(0.5 * (1.0 - cos2), 0.0)), -k12)
            p0 = cs * ism  # lower mode (u, tilt), mass-normalised
            p1 = sn * isj
            p2 = -sn * ism  # upper mode
            p3 = cs * isj
            vec_f[ov + ln] = p0
            vec_f[ov + LANES + ln] = p1
            vec_f[ov + 2 * LANES + ln] = p2
            vec_f[ov + 3 * LANES + ln] = p3
            legm_f[om + ln] = half - rad
            legm_f[om + 2 * LANES + ln] = half + rad
            legm_f[om + 4 * LANES + ln] = (kvp + kvg[i, ln]) * im
            for k in range(2):
                pu = p0 if k == 0 else p2
                pt = p1 if k == 0 else p3
                top = pu + h * pt
                foot = pu - h * pt
                legm_f[om + (2 * k + 1) * LANES + ln] = (
                    eta[9, ln] * khp * top * top
                    + eta[3 * i, ln] * g * foot * foot
                    + eta[3 * i + 1, ln] * c * pt * pt
                )
            legm_f[om + 5 * LANES + ln] = (eta[9, ln] * kvp + eta[3 * i + 2, ln] * kvg[i, ln]) * im
    for j in range(nref):
        for i in range(3):
            khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
            ow = (j * 3 + i) * 3 * LANES  # wts[j, i, k]: ow + k * LANES
            for ln in range(LANES):
                w1, w2 = leg_weights(khp, m, jt, h, khg[i, ln], cg[i, ln], lam[j, ln])
                wts_f[ow + ln] = w1 - h * w2  # the foot
                wts_f[ow + LANES + ln] = w2  # the tilt
                wts_f[ow + 2 * LANES + ln] = kvp / (kvp + kvg[i, ln] - lam[j, ln] * m)
    # each mode's own loss: the ground's strain energy (twice) weighted by its links' loss
    # factors less the structure's, and the structure's on all of lambda E
    for j in range(nref):
        for ln in range(LANES):
            la = 0.0
            for i in range(3):
                hh = dd[j, 3 * i, ln] ** 2 + dd[j, 3 * i + 1, ln] ** 2
                t_h = khg[i, ln] * wts[j, i, 0, ln] ** 2 * hh
                t_c = cg[i, ln] * wts[j, i, 1, ln] ** 2 * hh
                t_v = kvg[i, ln] * (wts[j, i, 2, ln] * dd[j, 3 * i + 2, ln]) ** 2
                la += deta[3 * i, ln] * t_h + deta[3 * i + 1, ln] * t_c
                la += deta[3 * i + 2, ln] * t_v
            cself[j, ln] = (la + eta[9, ln] * lam[j, ln] * ke[j, ln]) / ke[j, ln]
    for j in range(nref):
        for ln in range(LANES):
            rke[j, ln] = 1.0 / math.sqrt(ke[j, ln])
    # gather the pair members' attachment displacements and energies
    for ln in range(LANES):
        for slot in range(2):
            a = pq[slot, ln]
            pke[slot, ln] = ke[a, ln]
            plam[slot, ln] = lam[a, ln]
            for c in range(9):
                pdd[slot, c, ln] = dd[a, c, ln]
    for slot in range(2):
        # the member's leg weights (as wts's), through pw's flat view
        for i in range(3):
            khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
            ow = ((slot * 3) + i) * 4 * LANES  # pw[slot, i, k]: ow + k * LANES
            for ln in range(LANES):
                w1, w2 = leg_weights(khp, m, jt, h, khg[i, ln], cg[i, ln], plam[slot, ln])
                pw_f[ow + ln] = w1 - h * w2
                pw_f[ow + LANES + ln] = w2
                pw_f[ow + 2 * LANES + ln] = kvp / (kvp + kvg[i, ln] - plam[slot, ln] * m)
                pw_f[ow + 3 * LANES + ln] = 1.0 - (w1 + h * w2)
        # the ground's share of the member's strain energy
        for ln in range(LANES):
            ga = 0.0
            for i in range(3):
                hh = pdd[slot, 3 * i, ln] ** 2 + pdd[slot, 3 * i + 1, ln] ** 2
                ga += (
                    khg[i, ln] * pw[slot, i, 0, ln] ** 2 + cg[i, ln] * pw[slot, i, 1, ln] ** 2
                ) * hh
                ga += kvg[i, ln] * (pw[slot, i, 2, ln] * pdd[slot, 3 * i + 2, ln]) ** 2
            share[slot, ln] = ga / (plam[slot, ln] * pke[slot, ln])
        # the member's factors of its couplings (coef[slot, 3 i + c] per leg and link,
        # coef[slot, 9] its 1 / sqrt(E), coef[slot, 10] its 1 / E), through coef's flat view
        oc = slot * 11 * LANES  # coef[slot, c]: oc + c * LANES
        for ln in range(LANES):
            for i in range(3):
                coef_f[oc + 3 * i * LANES + ln] = deta[3 * i, ln] * khg[i, ln] * pw[slot, i, 0, ln]
                coef_f[oc + (3 * i + 1) * LANES + ln] = (
                    deta[3 * i + 1, ln] * cg[i, ln] * pw[slot, i, 1, ln]
                )
                coef_f[oc + (3 * i + 2) * LANES + ln] = (
                    deta[3 * i + 2, ln] * kvg[i, ln] * pw[slot, i, 2, ln] * pdd[slot, 3 * i + 2, ln]
                )
            coef_f[oc + 9 * LANES + ln] = 1.0 / math.sqrt(pke[slot, ln])
            coef_f[oc + 10 * LANES + ln] = 1.0 / pke[slot, ln]
    # each member's coupling to each mode, the loss-weighted strain energy between the two:
    # both members in one loop, which reads each mode's rows once
    for k in range(nref):
        od = k * 9 * LANES  # dd[k, c] and wts[k, i, c]: od + c * LANES, od + (3 i + c) * LANES
        ox = k * LANES  # cross[slot, k]: ox + slot * 6 * LANES
        for ln in range(LANES):
            l0 = 0.0
            l1 = 0.0
            for i in range(3):
                ox_ = dd_f[od + 3 * i * LANES + ln]
                oy_ = dd_f[od + (3 * i + 1) * LANES + ln]
                oz_ = dd_f[od + (3 * i + 2) * LANES + ln]
                wf = wts_f[od + 3 * i * LANES + ln]
                wt = wts_f[od + (3 * i + 1) * LANES + ln]
                wz = wts_f[od + (3 * i + 2) * LANES + ln] * oz_
                hh = pdd_f[3 * i * LANES + ln] * ox_ + pdd_f[(3 * i + 1) * LANES + ln] * oy_
                t = coef_f[3 * i * LANES + ln] * wf + coef_f[(3 * i + 1) * LANES + ln] * wt
                l0 += t * hh + coef_f[(3 * i + 2) * LANES + ln] * wz
                hh = pdd_f[(9 + 3 * i) * LANES + ln] * ox_
                hh += pdd_f[(10 + 3 * i) * LANES + ln] * oy_
                t = coef_f[(11 + 3 * i) * LANES + ln] * wf
                t += coef_f[(12 + 3 * i) * LANES + ln] * wt
                l1 += t * hh + coef_f[(13 + 3 * i) * LANES + ln] * wz
            c0 = abs(l0) * coef_f[9 * LANES + ln] * rke[k, ln]
            c1 = abs(l1) * coef_f[20 * LANES + ln] * rke[k, ln]
            cross_f[ox + ln] = 0.0 if k == pq[0, ln] else c0
            cross_f[ox + 6 * LANES + ln] = 0.0 if k == pq[1, ln] else c1
    for slot in range(2):
        # f = K_eta phi: its norm through M^-1, on the platform (in the coordinates of ``u``,
        # M_p = I) and on each leg, and its projections on the legs' own modes
        for ln in range(LANES):
            fnorm[slot, ln] = 0.0
        for r in range(6):
            for ln in range(LANES):
                fs = 0.0
                for i in range(3):
                    hu = pdd[slot, 3 * i, ln] * u[3 * i, r]
                    hu += pdd[slot, 3 * i + 1, ln] * u[3 * i + 1, r]
                    fs += legs[i, 0] * pw[slot, i, 3, ln] * hu
                    fs += (
                        legs[i, 1]
                        * (1.0 - pw[slot, i, 2, ln])
                        * pdd[slot, 3 * i + 2, ln]
                        * u[3 * i + 2, r]
                    )
                fnorm[slot, ln] += (eta[9, ln] * fs) ** 2
        for i in range(3):  # each leg: (u, tilt) per horizontal direction, and vertically
            khp, kvp, m, jt, h = legs[i, 0], legs[i, 1], legs[i, 2], legs[i, 3], legs[i, 4]
            im = 1.0 / m
            ij = 1.0 / jt
            # legc[slot, i, 3] (its part of f^T M^-1 f) written with the rest, through legc's
            # flat view (its rows as views of their own, or fnorm's row, would be stores the
            # compiler cannot prove apart, and the loop would not be vectorised)
            ol = (slot * 3 + i) * 4 * LANES  # legc[slot, i, k]: ol + k * LANES
            for ln in range(LANES):
                fu, ft, hh, vz = _leg_force(
                    khp, kvp, im, h, eta[9, ln], eta[3 * i, ln], eta[3 * i + 1, ln],
                    eta[3 * i + 2, ln], khg[i, ln], cg[i, ln], kvg[i, ln], pw[slot, i, 0, ln],
                    pw[slot, i, 1, ln], pw[slot, i, 2, ln], pw[slot, i, 3, ln],
                    pdd[slot, 3 * i, ln], pdd[slot, 3 * i + 1, ln], pdd[slot, 3 * i + 2, ln],
                )  # fmt: skip
                ike = coef[slot, 10, ln]
                p = fu * vec[i, 0, ln] + ft * vec[i, 1, ln]
                legc_f[ol + ln] = p * p * hh * ike
                p = fu * vec[i, 2, ln] + ft * vec[i, 3, ln]
                legc_f[ol + LANES + ln] = p * p * hh * ike
                legc_f[ol + 2 * LANES + ln] = vz * ike
                legc_f[ol + 3 * LANES + ln] = (fu * fu * im + ft * ft * ij) * hh + vz
        lg = legc[slot]
        for ln in range(LANES):
            f = fnorm[slot, ln] + lg[0, 3, ln]
            f += lg[1, 3, ln]
            f += lg[2, 3, ln]
            fnorm[slot, ln] = f * coef[slot, 10, ln]


@numba.njit(inline="always", **JIT_OPTIONS)
def _near(la, lk, ca, ck, c, ila, ica):
    """The change of mode ``a``'s Q, relative, by its coupling ``c`` to mode ``k`` (the 2 x 2
    problem of the two, module docstring), in real arithmetic and branch-free (the lanes
    vectorise); ``ila``, ``ica`` are ``1 / la``, ``1 / ca``."""
    wr = 0.5 * (la - lk)
    wi = 0.5 * (ca - ck)
    w2 = wr * wr + wi * wi
    iw2 = 1.0 / fmax(w2, 1e-300)
    # q = c^2 / w, z = 1 - c^2 / w^2 = 1 - q / w
    c2 = c * c
    qr = c2 * wr * iw2
    qi = -c2 * wi * iw2
    zr = 1.0 - (qr * wr + qi * wi) * iw2
    zi = -(qi * wr - qr * wi) * iw2
    # the principal square root of z, the stable branch of each sign of Re z
    r = math.sqrt(zr * zr + zi * zi)
    t = math.sqrt(0.5 * (r + abs(zr)))
    o = abs(zi) / fmax(2.0 * t, 1e-300)
    pos = zr >= 0.0
    sr = t if pos else o
    si = math.copysign(o if pos else t, zi)
    # delta = -q / (1 + sqrt(z))
    dr = 1.0 + sr
    id2 = 1.0 / (dr * dr + si * si)
    er = (qr * dr + qi * si) * id2
    ei = (qi * dr - qr * si) * id2
    near = abs(er) * ila + abs(ei) * ica
    # an exactly degenerate pair: the 2 x 2 problem moves c_aa by +-c
    near = c * ila + c * ica if w2 == 0.0 else near
    return 0.0 if c == 0.0 else near


@numba.njit(inline="always", **JIT_OPTIONS)
def _leading(la, lk, ca, ck, c2, ila, ica):
    """:func:`_near` to leading order for a mode far from ``a`` (``c2 = c_ak^2``): the real
    and imaginary parts of ``c^2 / D`` with a margin for the next term, and ``x^2``; where
    ``|x| > 1/2`` the 2 x 2 problem's bound (:func:`_strong`) takes its place."""
    dr = la - lk
    di = ca - ck
    d2 = fmax(dr * dr + di * di, 1e-300)
    f = c2 / d2
    x2 = 4.0 * f
    return f * (abs(dr) * ila + abs(di) * ica) * (1.0 + 0.5 * x2), x2


@numba.njit(inline="always", **JIT_OPTIONS)
def _strong(la, lk, ca, ck, c2, ila, ica):
    """The 2 x 2 problem's bound in place of :func:`_leading` where ``|x| > 1/2``:
    ``(|D| + |c|) (1 / lambda_a + 1 / c_aa)``."""
    dr = la - lk
    di = ca - ck
    m = math.sqrt(fmax(dr * dr + di * di, 1e-300)) + math.sqrt(c2)
    return m * ila + m * ica


@numba.njit(inline="always", **JIT_OPTIONS)
def _far(rest, gap, la, ca, top):
    """Bound on the relative change of Q by the modes left unrefined, whose ``sum c_ak^2`` is
    ``rest`` and whose eigenvalues are ``gap`` or more from ``la``; ``top`` the largest loss
    factor (module docstring)."""
    real = 2.0 * rest / gap / la
    imag = (rest * (ca + top * (la + gap)) / (gap * gap) + 2.0 * rest * rest / gap**3) / ca
    bounded = gap > 0.0 and math.sqrt(rest) <= 0.25 * gap
    return real + imag if bounded else math.inf


@numba.njit(**JIT_OPTIONS)
def pair_loss(lam, lam0, pq, nref, poles, eta, modes, res, wk):
    """Modal loss of the pair ``pq`` (2, LANES) of each lane from :func:`mode_loss`'s
    ``modes``; ``lam0`` the start's eigenvalues, ``poles`` (6, LANES) the legs' own modes
    with their top held (per leg the lower horizontal and the vertical eigenvalue,
    :func:`seislvl.ground.lanes.leg_poles`, as the certificate computed them).  Writes
    ``res`` (5, LANES): the ground's share of each mode's strain energy (``pq[0]``,
    ``pq[1]``), their loss factors ``eta`` and the estimate of the relative change of their
    Q by their coupling to the other modes (the larger of the two; module docstring).  Each
    pair member's values are gathered into ``wk`` first, so that the rest runs branch-free
    across the lanes; the 2 x 2 bound of a strongly coupled leg mode (its two square roots)
    is computed only in a block that has one, on the lanes the leading-order pass marked.
    ``wk`` is ``(top, gap, va, acc)``: (LANES), (LANES), (5, LANES) and (3, LANES)."""
    cself, share, fnorm, cross, legc, legm = modes
    top, gap, va, acc = wk
    # the rows of va and acc written in one loop through their flat views (mode_loss)
    va_f = va.reshape(va.size)
    acc_f = acc.reshape(acc.size)
    for ln in range(LANES):
        top[ln] = 0.0
        res[4, ln] = 0.0
    for k in range(10):
        for ln in range(LANES):
            top[ln] = fmax(top[ln], eta[k, ln])
    for slot in range(2):
        for ln in range(LANES):  # gather the pair member's values
            a = pq[slot, ln]
            va[0, ln] = lam[a, ln]
            va[1, ln] = cself[a, ln]
            va[2, ln] = fnorm[slot, ln]
            res[slot, ln] = share[slot, ln]
        for ln in range(LANES):
            la = va_f[ln]
            ca = va_f[LANES + ln]
            res[2 + slot, ln] = ca / la
            va_f[3 * LANES + ln] = 1.0 / la
            va_f[4 * LANES + ln] = 1.0 / fmax(ca, 1e-300)
            acc_f[ln] = 0.0
            acc_f[LANES + ln] = va_f[2 * LANES + ln] - ca * ca
            gap[ln] = math.inf
        for k in range(nref, 6):
            for ln in range(LANES):
                la = va_f[ln]
                gap[ln] = fmin(gap[ln], abs(la - lam0[k, ln]) - _START * lam0[k, ln])
        for k in range(nref):
            for ln in range(LANES):
                c = cross[slot, k, ln]
                near = _near(
                    va_f[ln], lam[k, ln], va_f[LANES + ln], cself[k, ln], c,
                    va_f[3 * LANES + ln], va_f[4 * LANES + ln],
                )  # fmt: skip
                acc_f[ln] += near
                acc_f[LANES + ln] -= c * c
        for i in range(3):
            for ln in range(LANES):
                la = va_f[ln]
                # half the distance to the legs' own modes with their top held (as the
                # certificate takes them)
                hor = poles[2 * i, ln]
                ver = poles[2 * i + 1, ln]
                gap[ln] = fmin(fmin(gap[ln], 0.5 * abs(la - hor)), 0.5 * abs(la - ver))
            for k in range(3):
                strong = 0
                for ln in range(LANES):
                    c2 = legc[slot, i, k, ln]
                    lead, x2 = _leading(
                        va_f[ln], legm[i, k, 0, ln], va_f[LANES + ln], legm[i, k, 1, ln], c2,
                        va_f[3 * LANES + ln], va_f[4 * LANES + ln],
                    )  # fmt: skip
                    weak = not x2 > 0.25
                    acc_f[ln] += lead if weak else 0.0
                    acc_f[LANES + ln] -= c2
                    acc_f[2 * LANES + ln] = 0.0 if weak else 1.0  # which lanes take the bound
                    strong += 0 if weak else 1
                if strong == 0:
                    continue
                # the lanes where |x| > 1/2 (as the pass above decided them): the 2 x 2 bound,
                # added where the lead was not (the same sum in the same order: the other
                # lanes add zero)
                for ln in range(LANES):
                    bound = _strong(
                        va_f[ln], legm[i, k, 0, ln], va_f[LANES + ln], legm[i, k, 1, ln],
                        legc[slot, i, k, ln], va_f[3 * LANES + ln], va_f[4 * LANES + ln],
                    )  # fmt: skip
                    acc_f[ln] += bound if acc_f[2 * LANES + ln] != 0.0 else 0.0
        for ln in range(LANES):
            la = va_f[ln]
            ca = va_f[LANES + ln]
            est = acc_f[ln] + _far(fmax(acc_f[LANES + ln], 0.0), gap[ln], la, ca, top[ln])
            # lossless: exactly so without a lossy link, else not bounded
            est = est if ca > 0.0 else (0.0 if top[ln] == 0.0 else math.inf)
            res[4, ln] = fmax(res[4, ln], est)
