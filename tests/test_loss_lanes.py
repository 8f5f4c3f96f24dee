"""The compiled modal loss across the lanes (seislvl.ground.loss_lanes) against its module
docstring's formulas written again in NumPy (complex arithmetic for the 2 x 2 problem, one
lane at a time), and a physical limit: a loss factor the same on every link (a loss
proportional to the stiffness) couples no modes."""

import math

import numpy as np
import pytest

from seislvl.ground import LinkLoss, forward_geometry, horizontal_modes
from seislvl.ground.lanes import LANES
from seislvl.ground.loss_lanes import pair_loss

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
    strong = rng.uniform(size=LANES) < strong_share
    a = pq[0, strong], np.flatnonzero(strong)
    legm[0, 0, 0, strong] = lam[a] * 1.001  # next to the pair's lower mode
    legm[0, 0, 1, strong] = cself[a]  # with its c_aa: D real, 1e-3 lambda
    legc[0, 0, 0, strong] = (lam[a] * 0.01) ** 2  # c = 1e-2 lambda, |x| = 20
    members = cself[pq, np.arange(LANES)]
    fnorm = members**2 + (cross**2).sum(axis=1) + legc[:, :, :3].sum(axis=(1, 2))
    fnorm += members**2 * 10 ** rng.uniform(-8, -4, (2, LANES))
    poles = lam.max(axis=0) * 10 ** rng.uniform(0.5, 2, (6, LANES))
    modes = (cself, share, fnorm, cross, legc, legm)
    return lam, lam0, pq, poles, eta, tuple(np.ascontiguousarray(m) for m in modes)


@pytest.mark.parametrize("nref", [3, 6])
@pytest.mark.parametrize("strong_share", [0.0, 0.3])
@pytest.mark.parametrize("seed", [0, 1])
def test_pair_loss_against_its_formulas(seed, strong_share, nref):
    """Every row of pair_loss, lane by lane, against the NumPy reference, with the far modes
    unrefined (nref 3) or none (6); with lanes whose leg mode is strongly coupled (|x| >
    1/2: the 2 x 2 bound) and without (the compiled code then skips that bound's loop)."""
    rng = np.random.default_rng(seed)
    lam, lam0, pq, poles, eta, modes = _inputs(rng, strong_share=strong_share)
    wk = (np.empty(LANES), np.empty(LANES), np.empty((5, LANES)), np.empty((2, LANES)))
    res = np.empty((5, LANES))
    pair_loss(lam, lam0, pq, nref, poles, eta, modes, res, wk)
    ref = _reference(lam, lam0, pq, nref, poles, eta, modes)
    assert np.all(np.isfinite(ref))  # every term enters the comparison
    np.testing.assert_allclose(res, ref, rtol=1e-12, atol=0)
    # the 2 x 2 bound is taken on the strongly coupled lanes, and only there
    cself, legc, legm = modes[0], modes[4], modes[5]
    a = pq[0], np.arange(LANES)
    d2 = (lam[a] - legm[0, 0, 0]) ** 2 + (cself[a] - legm[0, 0, 1]) ** 2
    strong = 4 * legc[0, 0, 0] / d2 > 0.25
    assert strong.sum() == (0 if strong_share == 0 else np.count_nonzero(strong))
    if strong_share:
        assert 10 < strong.sum() < LANES - 10
        assert np.all(res[4, strong] >= np.sqrt(legc[0, 0, 0, strong]) / lam[a][strong])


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
