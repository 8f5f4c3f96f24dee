"""The pair's quality factors from the batched forward model (seislvl.ground.link_loss,
seislvl.ground.loss_lanes): each link's share of the mode's strain energy times its loss
factor, checked against the complex eigenvalues of the 21-DOF model with K_e (1 + i eta_e)
(Sect. 4.1's hysteretic loss, one factor per link)."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from seislvl.errors import ConfigError
from seislvl.ground import LinkLoss, forward_geometry, horizontal_frequencies, horizontal_modes
from seislvl.ground.forward import Q_COUPLING_LIMIT
from seislvl.ground.link_loss import Q_SAFETY, modal_loss
from seislvl.model import eigenmodes, mass_matrix
from seislvl.model.matrices import link_rows, link_stiffness


def _draws(rng, n):
    return tuple(10 ** rng.uniform(lo, hi, (n, 3)) for lo, hi in ((4, 7), (2, 6), (5, 8)))


def _complex_eigenvalues(config, q_kh, q_c, q_kv, q_s):
    """The 21-DOF problem with every link's stiffness times (1 + i / Q) (scipy.linalg.eig of
    the assembled complex stiffness and the mass matrix, an independent path): the
    quality factors Re / Im of the eigenvalues whose vectors overlap most (mass-weighted)
    with the undamped pair's, lower and upper."""
    w = np.where(np.isfinite(link_stiffness(config)), link_stiffness(config), 0.0)
    eta = np.zeros((3, 10))
    eta[:, :3] = 1 / q_s
    eta[:, 3:5] = 1 / np.asarray(q_kh)[:, None]
    eta[:, 5] = 1 / np.asarray(q_kv)
    eta[:, 8:] = 1 / np.asarray(q_c)[:, None]
    b = link_rows(config)
    k = (b.T * (w * (1 + 1j * eta.ravel()))) @ b
    m = mass_matrix(config)
    lam, vec = scipy.linalg.eig(k, m)
    modes = eigenmodes(config)
    phi = modes.shapes[:, list(modes.horizontal_resonances().indices)]
    norm = np.sqrt(np.abs(np.einsum("ik,ij,jk->k", vec.conj(), m, vec)))
    overlap = np.abs(phi.T @ m @ vec) / norm
    mu = lam[np.argmax(overlap, axis=1)]
    return mu.real / mu.imag


def test_quality_factors_against_the_complex_eigenvalues(fig13):
    """Per-foot grounds over the prior ranges, a Q per link kind and foot (10-100) and a
    structural Q (30-300): where a draw is not flagged, its Q is within Q_COUPLING_LIMIT of
    Re(lambda) / Im(lambda) of the complex 21-DOF eigenvalue, and everywhere the estimate
    q_coupling is above the measured change (measured: median 2e-4, the largest unflagged
    3e-3, the change at most 0.4 of the estimate)."""
    rng = np.random.default_rng(1)
    n = 120
    kh, cg, kv = _draws(rng, n)
    q_kh, q_c, q_kv = (rng.uniform(10, 100, (n, 3)) for _ in range(3))
    q_s = rng.uniform(30, 300, n)
    r = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, loss=LinkLoss(q_kh, q_c, q_kv, q_s))
    err = np.empty((n, 2))
    for j in range(n):
        c = replace(fig13, kh_g=tuple(kh[j]), c_g=tuple(cg[j]), kv_g=tuple(kv[j]))
        q_ref = _complex_eigenvalues(c, q_kh[j], q_c[j], q_kv[j], q_s[j])
        err[j] = np.abs(r.quality_factor[j] / q_ref - 1)
    worst = err.max(axis=1)
    assert np.all(worst <= r.q_coupling), np.max(worst / r.q_coupling)
    ok = ~r.q_coupled
    assert ok.mean() > 0.9
    assert np.all(worst[ok] <= Q_COUPLING_LIMIT), worst[ok].max()
    assert np.median(err) < 1e-3


def test_one_ground_q_is_q_over_the_ground_share(fig13):
    """The paper's loss, one Q on the ground (Sect. 4.1): each mode's Q is Q / ground_share
    (Modes.ground_share), the share the 21-DOF modes give, and Q scales with the ground's."""
    rng = np.random.default_rng(2)
    kh, cg, kv = _draws(rng, 40)
    r = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, loss=LinkLoss.ground(33.0))
    np.testing.assert_allclose(r.quality_factor * r.ground_share, 33.0, rtol=1e-12)
    r2 = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, loss=LinkLoss.ground(66.0))
    np.testing.assert_allclose(r2.quality_factor, 2 * r.quality_factor, rtol=1e-12)
    for j in range(10):
        m = eigenmodes(replace(fig13, kh_g=tuple(kh[j]), c_g=tuple(cg[j]), kv_g=tuple(kv[j])))
        idx = list(m.horizontal_resonances().indices)
        np.testing.assert_allclose(r.ground_share[j], m.ground_share[idx], rtol=1e-9)


def test_structural_loss_alone(fig13):
    """Only the legs lossy: Q = Q_s / (1 - ground share)."""
    rng = np.random.default_rng(3)
    kh, cg, kv = _draws(rng, 20)
    r = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, loss=LinkLoss(structure_q=50.0))
    np.testing.assert_allclose(r.quality_factor * (1 - r.ground_share), 50.0, rtol=1e-9)


def test_the_21_dof_path_gives_the_kernels_numbers(fig13):
    """modal_loss (the draws the 21-DOF solver answers) against the kernel: the shares and
    loss factors from the full mode shapes agree with the condensed legs', and its own
    estimate (every other mode's 2 x 2 problem) bounds its error against the complex
    eigenvalues."""
    rng = np.random.default_rng(4)
    kh, cg, kv = _draws(rng, 12)
    loss = LinkLoss(rng.uniform(10, 100, (12, 3)), 20.0, 40.0, 80.0)
    r = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, loss=loss)
    eta = loss.loss_factors(12)
    for j in range(12):
        c = replace(fig13, kh_g=tuple(kh[j]), c_g=tuple(cg[j]), kv_g=tuple(kv[j]))
        m = eigenmodes(c)
        out = modal_loss(m, c, tuple(m.horizontal_resonances().indices), eta[j])
        np.testing.assert_allclose(out[:2], r.ground_share[j], rtol=1e-9)
        np.testing.assert_allclose(1 / out[2:4], r.quality_factor[j], rtol=1e-9)
        assert Q_SAFETY * out[4] >= 0.0
        q_ref = _complex_eigenvalues(c, *(1 / eta[j, k:9:3] for k in range(3)), 1 / eta[j, 9])
        assert np.max(np.abs(1 / out[2:4] / q_ref - 1)) <= Q_SAFETY * out[4]


def test_shared_feet_with_per_foot_loss_against_the_complex_eigenvalues(fig13):
    """Feet alike but a Q per foot: fig13's pair is split by 1e-10 to 1e-3 (its geometry is
    not exactly three-fold) and the loss, which breaks the symmetry, mixes the two modes.
    Compared as a set (which damped mode is the lower is not defined where the pair is
    split by less than its loss), each Q is within the estimate of the complex eigenvalues,
    and within Q_COUPLING_LIMIT where not flagged (measured: 0.6 of the estimate here, 0.73
    on benchmarks/bench_link_loss.py's 300 such draws, 2.9 times the bare estimate)."""
    rng = np.random.default_rng(21)
    n = 60
    kh, cg, kv = (x[:, 0] for x in _draws(rng, n))
    q_kh, q_c, q_kv = (rng.uniform(5, 200, (n, 3)) for _ in range(3))
    q_s = rng.uniform(5, 200, n)
    r = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, loss=LinkLoss(q_kh, q_c, q_kv, q_s))
    for j in range(n):
        c = replace(fig13, kh_g=(kh[j],) * 3, c_g=(cg[j],) * 3, kv_g=(kv[j],) * 3)
        q_ref = _complex_eigenvalues(c, q_kh[j], q_c[j], q_kv[j], q_s[j])
        err = np.max(np.abs(np.sort(r.quality_factor[j]) / np.sort(q_ref) - 1))
        assert err <= r.q_coupling[j]
        assert r.q_coupled[j] or err <= Q_COUPLING_LIMIT


def test_an_exactly_degenerate_pair_with_a_loss(fig13):
    """An axisymmetric platform on feet alike: the pair is exactly degenerate, its two Q are
    equal (one ground Q: the loss is isotropic in the pair's plane) and the estimate is
    finite (the 2 x 2 problem of a degenerate pair moves c_aa by +-c_ab)."""
    c = replace(fig13, total_inertia_kg_m2=((0.24, 0, 0), (0, 0.24, 0), (0, 0, 0.108)))
    kh, cg, kv = 1406772.5608916406, 740.2313807125182, 20749000.319059823
    r = horizontal_modes(c, kh_g=[kh], c_g=[cg], kv_g=[kv], loss=LinkLoss.ground(30.0))
    assert r.degenerate[0]
    np.testing.assert_allclose(r.quality_factor[0, 0], r.quality_factor[0, 1], rtol=1e-9)
    assert np.isfinite(r.q_coupling[0])
    draw = replace(c, kh_g=(kh,) * 3, c_g=(cg,) * 3, kv_g=(kv,) * 3)
    q_ref = _complex_eigenvalues(draw, [30.0] * 3, [30.0] * 3, [30.0] * 3, math.inf)
    assert np.max(np.abs(r.quality_factor[0] / q_ref - 1)) <= r.q_coupling[0]


def test_draws_the_21_dof_solver_answers_get_their_own_q(fig13, monkeypatch):
    """Every draw sent to the 21-DOF solver (the kernel's codes forced to fail): the same
    shares and Q as the kernel's, so the fallback uses each draw's own ground."""
    import seislvl.ground.kernel as kernel

    rng = np.random.default_rng(7)
    kh, cg, kv = _draws(rng, 8)
    loss = LinkLoss(20.0, 40.0, 60.0, 200.0)
    direct = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, loss=loss)
    real = kernel.certified_pairs

    def failing(*args, **kwargs):
        out, code = real(*args, **kwargs)
        return out, np.ones_like(code)

    monkeypatch.setattr(kernel, "certified_pairs", failing)
    fallback = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, loss=loss)
    assert fallback.n_fallback == 8
    np.testing.assert_allclose(fallback.ground_share, direct.ground_share, rtol=1e-8)
    np.testing.assert_allclose(fallback.quality_factor, direct.quality_factor, rtol=1e-8)
    assert np.all(fallback.ground_share <= 1)


def test_a_lossless_draw_has_q_inf_and_nothing_to_flag(fig13):
    """The first draw without a lossy link: its Q is inf (null in JSON), exactly so; the
    second's is finite."""
    r = horizontal_modes(
        fig13, kh_g=[3e5, 1e6], c_g=[3e4, 1e5], kv_g=[1e6, 1e7],
        loss=LinkLoss(kh_g_q=[math.inf, 30.0]),
    )  # fmt: skip
    assert np.all(np.isinf(r.quality_factor[0])) and np.all(np.isfinite(r.quality_factor[1]))
    assert r.q_coupling[0] == 0 and not r.q_coupled[0]
    row = json.loads(json.dumps(r.to_dict(), allow_nan=False))["quality_factor"][0]
    assert row == [None, None]


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.floats(5.0, 500.0), min_size=3, max_size=3),
    st.floats(5.0, 1e4),
    st.integers(0, 2**31),
)
def test_a_modes_loss_lies_between_its_links(fig13_geometry, qs, q_s, seed):
    """The loss factor is a weighted mean of the links' (shares >= 0, summing to 1): 1/Q
    lies between the smallest and the largest 1/Q_e."""
    rng = np.random.default_rng(seed)
    kh, cg, kv = _draws(rng, 4)
    r = horizontal_modes(
        fig13_geometry, kh_g=kh, c_g=cg, kv_g=kv, loss=LinkLoss(*qs, structure_q=q_s)
    )
    eta = 1 / np.array([*qs, q_s])
    assert np.all(1 / r.quality_factor >= eta.min() * (1 - 1e-12))
    assert np.all(1 / r.quality_factor <= eta.max() * (1 + 1e-12))
    assert np.all((r.ground_share >= 0) & (r.ground_share <= 1))


@pytest.fixture(scope="module")
def fig13_geometry():
    from seislvl.model import get_preset

    return forward_geometry(get_preset("fig13").config)


def test_frequencies_unchanged_and_fields_none_without_loss(fig13):
    rng = np.random.default_rng(6)
    kh, cg, kv = _draws(rng, 50)
    bare = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, margins=False)
    assert bare.quality_factor is None and bare.ground_share is None and bare.q_coupled is None
    lossy = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, margins=False, loss=LinkLoss(c_g_q=9))
    f = horizontal_frequencies(fig13, kh_g=kh, c_g=cg, kv_g=kv)
    np.testing.assert_allclose(lossy.horizontal_frequencies_hz, f, rtol=1e-12)
    np.testing.assert_allclose(bare.horizontal_frequencies_hz, f, rtol=0)
    d = lossy.to_dict()
    json.dumps(d, allow_nan=False)
    assert len(d["quality_factor"]) == 50 and "n_q_coupled" in d
    assert "Q" in lossy.format_text()


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"kh_g_q": -1.0}, "kh_g_q"),
        ({"c_g_q": math.nan}, "c_g_q"),
        ({"kv_g_q": np.ones((5, 2))}, "kv_g_q"),
        ({"structure_q": np.ones((7, 3))}, "structure_q"),
        ({"kh_g_q": "soft"}, "kh_g_q"),
        ({"kh_g_q": "30"}, "kh_g_q"),
        ({"c_g_q": True}, "c_g_q"),
        ({"kv_g_q": None}, "kv_g_q"),
        ({"kv_g_q": 0.5}, "kv_g_q"),
        ({}, "loss"),
    ],
)
def test_bad_quality_factors_are_refused(fig13, kwargs, field):
    """Refused with the field named, when the loss is built or used."""
    with pytest.raises(ConfigError, match=field):
        horizontal_modes(
            fig13, kh_g=[1e5] * 7, c_g=[1e3] * 7, kv_g=[1e6] * 7, loss=LinkLoss(**kwargs)
        )


def test_a_loss_that_is_not_a_linkloss_is_refused(fig13):
    with pytest.raises(ConfigError, match="loss"):
        horizontal_modes(fig13, kh_g=[1e5], c_g=[1e3], kv_g=[1e6], loss=33.0)
