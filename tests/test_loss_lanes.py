"""The compiled modal loss across the lanes (seislvl.ground.loss_lanes) against its module
docstring's formulas written again in NumPy (complex arithmetic for the 2 x 2 problem, one
lane at a time), and a physical limit: a loss factor the same on every link (a loss
proportional to the stiffness) couples no modes."""

import math
from dataclasses import replace

import numpy as np
import pytest
from kernel_blocks import ground_block, start_workspace

from seislvl.ground import LinkLoss, forward_geometry, horizontal_modes
from seislvl.ground.kernel import projectors
from seislvl.ground.lanes import LANES, guyan_start
from seislvl.ground.loss_lanes import mode_loss, mode_views, pair_loss
from seislvl.ground.refine import newton_refine
from seislvl.model import eigenmodes, get_preset
from seislvl.model.matrices import ground_link_mask, link_rows, link_stiffness

_START = 1e-3  # the start's relative error that the far modes' gap allows for (the module's)


def _near(la, lk, ca, ck, c):
    """The 2 x 2 problem's change of mode a's Q, relative (module docstring), in complex
    arithmetic with the principal square root."""
    if c == 0.0:
        return 0.0
    w = complex(la - lk, ca - ck) / 2
    if w == 0:
        return c / la + c / ca
    x = c / w
    delta = -w * x**2 / (1 + np.sqrt(1 - x**2 + 0j))
    return abs(delta.real) / la + abs(delta.imag) / ca


def _reference(lam, lam0, pq, nref, poles, eta, modes):
    """The five rows pair_loss writes, lane by lane."""
    cself, share, fnorm, cross, legc, legm = modes
    res = np.zeros((5, LANES))
    for ln in range(LANES):
        top = eta[:, ln].max()
        for slot in range(2):
            a = pq[slot, ln]
            la, ca = lam[a, ln], cself[a, ln]
            res[slot, ln] = share[slot, ln]
            res[2 + slot, ln] = ca / la
            rest = fnorm[slot, ln] - ca**2
            gap = math.inf
            for k in range(nref, 6):
                gap = min(gap, abs(la - lam0[k, ln]) - _START * lam0[k, ln])
            acc = 0.0
            for k in range(nref):
                c = cross[slot, k, ln]
                acc += _near(la, lam[k, ln], ca, cself[k, ln], c)
                rest -= c**2
            for i in range(3):
                hor, ver = poles[2 * i, ln], poles[2 * i + 1, ln]
                gap = min(gap, 0.5 * abs(la - hor), 0.5 * abs(la - ver))
                for k in range(3):
                    c2 = legc[slot, i, k, ln]
                    d = complex(la - legm[i, k, 0, ln], ca - legm[i, k, 1, ln])
                    d2 = max(abs(d) ** 2, 1e-300)
                    x2 = 4 * c2 / d2
                    if x2 > 0.25:  # the 2 x 2 bound: |D| + |c| on both parts
                        acc += (math.sqrt(d2) + math.sqrt(c2)) * (1 / la + 1 / ca)
                    else:
                        acc += c2 / d2 * (abs(d.real) / la + abs(d.imag) / ca) * (1 + x2 / 2)
                    rest -= c2
            rest = max(rest, 0.0)
            if gap > 0 and math.sqrt(rest) <= gap / 4:
                far = 2 * rest / (gap * la)
                far += (rest * (ca + top * (la + gap)) / gap**2 + 2 * rest**2 / gap**3) / ca
            else:
                far = math.inf
            est = acc + far if ca > 0 else (0.0 if top == 0 else math.inf)
            res[4, ln] = max(res[4, ln], est)
    return res


def _inputs(rng, *, strong_share):
    """Synthetic modes of one block: eigenvalues 1e4-1e6 (the upper three 3-10 times the
    largest of the lower), c_aa a few per cent of them, couplings from small to comparable
    with the gaps, the legs' poles and the rest of f^T M^-1 f such that the far bound is
    finite, and on
    ``strong_share`` of the lanes a leg mode next to the pair's lower mode with a coupling
    past |x| = 1/2."""
    lo = 10 ** rng.uniform(4, 6, (3, LANES))
    lam = np.concatenate([lo, lo.max(axis=0) * rng.uniform(3, 10, (3, LANES))])
    lam0 = lam * (1 + rng.uniform(-1e-4, 1e-4, lam.shape))
    first = rng.integers(0, 3, LANES)
    pq = np.stack([first, (first + rng.integers(1, 3, LANES)) % 3]).astype(np.int64)
    eta = rng.uniform(0.0, 0.05, (10, LANES))
    cself = lam * rng.uniform(0.005, 0.05, lam.shape)
    share = rng.uniform(0, 1, (2, LANES))
    cross = lam[None] * 10 ** rng.uniform(-6, -1.5, (2, 6, LANES))
    cross[0, pq[0], np.arange(LANES)] = 0.0
    cross[1, pq[1], np.arange(LANES)] = 0.0
    legm = np.empty((3, 3, 2, LANES))
    legm[..., 0, :] = lam.max(axis=0) * 10 ** rng.uniform(0.5, 2, (3, 3, LANES))
    legm[..., 1, :] = legm[..., 0, :] * rng.uniform(0.0, 0.05, (3, 3, LANES))
    legc = lam.max(axis=0) ** 2 * 10 ** rng.uniform(-8, -4, (2, 3, 4, LANES))
    # on the lanes drawn, one (member, leg, leg mode) each: a leg mode next to the member
    # with its c_aa (D real, 1e-3 lambda) and c = 1e-2 lambda (|x| = 20)
    planted = np.zeros((2, 3, 3, LANES), dtype=bool)
    for ln in np.flatnonzero(rng.uniform(size=LANES) < strong_share):
        slot, i, k = rng.integers(0, 2), rng.integers(0, 3), rng.integers(0, 3)
        a = pq[slot, ln]
        legm[i, k, 0, ln] = lam[a, ln] * 1.001
        legm[i, k, 1, ln] = cself[a, ln]
        legc[slot, i, k, ln] = (lam[a, ln] * 0.01) ** 2
        planted[slot, i, k, ln] = True
    # lane 0: a leg mode at |x| = 1/2 exactly (powers of two), which takes the lead, not the
    # bound (the bound is for |x| > 1/2)
    a = pq[0, 0]
    lam[a, 0], cself[a, 0] = 1024.0, 32.0
    legm[1, 2, 0, 0], legm[1, 2, 1, 0] = 1088.0, 32.0
    legc[0, 1, 2, 0] = 256.0  # x^2 = 4 c^2 / D^2 = 4 * 256 / 64^2
    planted[:, :, :, 0] = False
    members = cself[pq, np.arange(LANES)]
    fnorm = members**2 + (cross**2).sum(axis=1) + legc[:, :, :3].sum(axis=(1, 2))
    fnorm += members**2 * 10 ** rng.uniform(-8, -4, (2, LANES))
    poles = lam.max(axis=0) * 10 ** rng.uniform(0.5, 2, (6, LANES))
    modes = (cself, share, fnorm, cross, legc, legm)
    return lam, lam0, pq, poles, eta, tuple(np.ascontiguousarray(m) for m in modes), planted


@pytest.mark.parametrize("nref", [3, 6])
@pytest.mark.parametrize("strong_share", [0.0, 0.3])
@pytest.mark.parametrize("seed", [0, 1])
def test_pair_loss_against_its_formulas(seed, strong_share, nref):
    """Every row of pair_loss, lane by lane, against the NumPy reference, with the far modes
    unrefined (nref 3) or none (6); with lanes whose leg mode is strongly coupled (|x| >
    1/2: the 2 x 2 bound) and without (the compiled code then skips that bound's loop)."""
    rng = np.random.default_rng(seed)
    lam, lam0, pq, poles, eta, modes, planted = _inputs(rng, strong_share=strong_share)
    wk = (np.empty(LANES), np.empty(LANES), np.empty((5, LANES)), np.empty((3, LANES)))
    res = np.empty((5, LANES))
    pair_loss(lam, lam0, pq, nref, poles, eta, modes, res, wk)
    ref = _reference(lam, lam0, pq, nref, poles, eta, modes)
    assert np.all(np.isfinite(ref))  # every term enters the comparison
    np.testing.assert_allclose(res, ref, rtol=1e-12, atol=0)
    # the strongly coupled leg modes, planted at every kind of (member, leg, mode)
    cself, legc, legm = modes[0], modes[4], modes[5]
    la, ca = lam[pq, np.arange(LANES)], cself[pq, np.arange(LANES)]  # (2, LANES)
    d2 = (la[:, None, None] - legm[None, :, :, 0]) ** 2
    d2 += (ca[:, None, None] - legm[None, :, :, 1]) ** 2
    x2 = 4 * legc[:, :, :3] / d2
    strong = x2 > 0.25
    assert np.all(strong[planted])  # the planted ones, and any a planted mode is near too
    assert strong.any() == bool(strong_share)
    assert x2[0, 1, 2, 0] == 0.25  # the lane at the threshold
    if strong_share:
        assert 10 < planted.any(axis=(0, 1, 2)).sum() < LANES - 10
        assert all(planted[slot].any() for slot in range(2))  # both members
        assert all(planted[:, :, k].any() for k in range(3))  # every kind of leg mode


def test_one_loss_factor_on_every_link_couples_no_modes(fig13):
    """K (1 + i eta) with one eta on every link is K times a number: the modes stay those of
    K, each with Q = 1 / eta exactly, and the loss couples none of them (no draw flagged)."""
    rng = np.random.default_rng(3)
    kh, cg, kv = (10 ** rng.uniform(lo, hi, (2000, 3)) for lo, hi in ((4, 7), (2, 6), (5, 8)))
    geo = forward_geometry(fig13)
    loss = LinkLoss(kh_g_q=40.0, c_g_q=40.0, kv_g_q=40.0, structure_q=40.0)
    r = horizontal_modes(geo, kh_g=kh, c_g=cg, kv_g=kv, loss=loss, margins=False)
    np.testing.assert_allclose(r.quality_factor, 40.0, rtol=1e-11)
    # the estimate bounds the couplings to the legs' modes with their top held, which are
    # not modes of the whole: what it gives here is that approximation, not a coupling
    assert np.all(r.q_coupling < 1e-4), np.max(r.q_coupling)
    assert not np.any(r.q_coupled)


def test_mode_loss_against_the_21_dof_modes():
    """mode_loss on one block of converged modes (Fig. 14's three different legs, per-foot
    grounds, a loss factor per link and foot and a lossy structure, different in every
    lane) against the 21-DOF model (eigenmodes, mass-normalised): with C = D^T diag(w eta) D
    over every link (D = B Phi, link_rows and link_stiffness), each mode's c_aa, the pair
    members' |c_ak| with every other platform mode, their ground share of the strain energy
    and f^T M^-1 f = sum over all 21 modes of c_ak^2, the platform modes matched by their
    eigenvalues."""
    config = get_preset("fig14").config
    geo = forward_geometry(config)
    ph, pv = projectors(geo.u)
    rng = np.random.default_rng(12)
    khg, kvg, cg = ground_block(rng)
    eta = np.ascontiguousarray(rng.uniform(0.005, 0.1, (10, LANES)))
    w = start_workspace()
    y, lam0 = w["y"], w["lam0"]
    guyan_start(ph, pv, khg, kvg, cg, geo.legs, 6, False, y, lam0, w["wk"], w["jw"], w["jw32"])
    lam, ke, dd = w["out"][0], w["out"][4], w["out"][6]
    newton_refine(geo.u, khg, kvg, cg, geo.legs, y, lam0, 6, 3, *w["out"], w["buf"])
    pq = np.stack([rng.integers(0, 3, LANES), rng.integers(3, 6, LANES)]).astype(np.int64)
    out = (
        np.empty((6, LANES)),
        np.empty((2, LANES)),
        np.empty((2, LANES)),
        np.empty((2, 6, LANES)),
        np.empty((2, 3, 4, LANES)),
        np.empty((3, 3, 2, LANES)),
    )
    wk = (
        np.empty((6, 3, 3, LANES)),
        np.empty((3, 4, LANES)),
        np.empty((2, 9, LANES)),
        np.empty((2, 3, 4, LANES)),
        *(np.empty((2, LANES)) for _ in range(2)),
        np.empty((9, LANES)),
        np.empty((6, LANES)),
        np.empty((2, 11, LANES)),
    )
    kh3, cg3, kv3 = khg[:, :LANES].copy(), cg[:, :LANES].copy(), kvg[:, :LANES].copy()
    mode_loss(
        lam, ke, dd, pq, 6, geo.u, geo.legs, kh3, kv3, cg3, eta, out, wk, mode_views(dd, out, wk)
    )
    cself, share, fnorm, cross = out[:4]
    b = link_rows(config)
    ground = ground_link_mask()
    for ln in range(0, LANES, 8):
        draw = replace(
            config, kh_g=tuple(kh3[:, ln]), c_g=tuple(cg3[:, ln]), kv_g=tuple(kv3[:, ln])
        )
        m = eigenmodes(draw)
        w = link_stiffness(draw)
        w = np.where(np.isfinite(w), w, 0.0)
        e = eta[:, ln]
        per_link = np.empty((3, 10))  # link_rows' order per leg: top x y z, foot x y z, kr_p, C_g
        per_link[:, :3] = e[9]
        per_link[:, 3:5] = e[0:9:3, None]
        per_link[:, 5] = e[2:9:3]
        per_link[:, 6:8] = 0.0
        per_link[:, 8:] = e[1:9:3, None]
        d = b @ m.shapes
        c = d.T @ ((w * per_link.ravel())[:, None] * d)
        lam21 = (2 * np.pi * m.frequencies_hz) ** 2
        idx = [int(np.argmin(np.abs(lam21 / lam[j, ln] - 1))) for j in range(6)]
        np.testing.assert_allclose(lam21[idx], lam[:, ln], rtol=1e-9)
        np.testing.assert_allclose(cself[:, ln], np.diag(c)[idx], rtol=1e-8)
        for slot in range(2):
            a = idx[pq[slot, ln]]
            scale = np.sqrt(c[a, a] * np.diag(c)[idx])
            want = np.abs(c[a, idx])
            want[pq[slot, ln]] = 0.0
            np.testing.assert_allclose(cross[slot, :, ln], want, rtol=1e-6, atol=1e-9 * scale.max())
            np.testing.assert_allclose(fnorm[slot, ln], np.sum(c[a] ** 2), rtol=1e-8)
            g = w[ground] @ d[ground, a] ** 2 / lam21[a]
            np.testing.assert_allclose(share[slot, ln], g, rtol=1e-8)
