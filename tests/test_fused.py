"""The written-out loops of the batched forward model (``seislvl.ground.fused``): the module is
what its generator writes, and each loop computes what its formulas say, checked lane by lane
against NumPy's dense linear algebra (``numpy.linalg.solve`` and ``cholesky``, with pivoting
where the loops have none)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from seislvl.ground import forward_geometry, fused
from seislvl.ground.fused import LANES, OFFSET, ROW, ROWS, residual, start_pre, start_sort
from seislvl.ground.kernel import projectors

ROOT = Path(__file__).resolve().parents[1]


def _generator():
    spec = importlib.util.spec_from_file_location("gen_fused", ROOT / "tools" / "gen_fused.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _pk(a, b):
    a, b = min(a, b), max(a, b)
    return a * 6 - (a * (a - 1)) // 2 + b - a


def _legs(legs, khg, cg, kvg, lam):
    """Per leg and lane the condensed attachment stiffnesses and their d/dlambda, from the
    leg's 2 x 2 horizontal problem solved by NumPy (the module docstring of
    seislvl.ground.forward): (kh, kv, dkh, dkv), each (3, LANES)."""
    kh, kv, dkh, dkv = (np.empty((3, LANES)) for _ in range(4))
    for i in range(3):
        khp, kvp, m, jt, h = legs[i]
        for ln in range(LANES):
            g, c = khg[i, ln], cg[i, ln]
            a = np.array(
                [[khp + g - lam[ln] * m, (khp - g) * h],
                 [(khp - g) * h, (khp + g) * h * h + c - lam[ln] * jt]]
            )  # fmt: skip
            w1, w2 = khp * np.linalg.solve(a, [1.0, h])
            kh[i, ln] = khp - khp * (w1 + h * w2)
            dkh[i, ln] = -(m * w1**2 + jt * w2**2)
            wz = kvp / (kvp + kvg[i, ln] - lam[ln] * m)
            kv[i, ln] = wz * (kvg[i, ln] - lam[ln] * m)
            dkv[i, ln] = -m * wz**2
    return kh, kv, dkh, dkv


@pytest.fixture(scope="module")
def geometry():
    """Fig. 14's geometry: its three legs differ (the levelled tripod of fig13 has three
    alike, on which a loop that read one leg's constants for all three would pass)."""
    from seislvl.model import get_preset

    geo = forward_geometry(get_preset("fig14").config)
    assert len({tuple(row) for row in geo.legs}) == 3
    return geo


def _ground(rng):
    return (
        10 ** rng.uniform(4, 7, (3, LANES)),
        10 ** rng.uniform(2, 6, (3, LANES)),
        10 ** rng.uniform(5, 8, (3, LANES)),
    )


def _padded(a):
    """``a`` (..., LANES) in an array whose rows are ROW long, as the loops take them."""
    out = np.zeros((*a.shape[:-1], ROW))
    out[..., :LANES] = a
    return out


def test_the_module_is_what_the_generator_writes():
    """``python tools/gen_fused.py`` writes the committed module (edit the generator)."""
    text = (ROOT / "src" / "seislvl" / "ground" / "fused.py").read_text()
    assert text == _generator().source()


@pytest.mark.parametrize("j", range(6))
def test_each_newton_step_is_the_schur_complement_step(geometry, j):
    """The step of mode j on a buffer set up by NumPy, against the step written with NumPy:
    T(lambda) = Y^T (sum k u u^T - lambda) Y, x_j = 1 and T_RR x_R = -T_Rj solved with
    pivoting, lambda moved by (T x)_j / E, E = |Y x|^2 - sum dk (u^T Y x)^2."""
    rng = np.random.default_rng(j)
    khg, cg, kvg = _ground(rng)
    u, legs = geometry.u, geometry.legs
    # start vectors near the identity, eigenvalues where the platform's modes lie
    y = np.eye(6)[:, :, None] + 0.05 * rng.standard_normal((6, 6, LANES))
    lam0 = 10 ** rng.uniform(4.5, 6.5, LANES)
    w = np.einsum("cr,rml->cml", u, y)
    b = np.zeros((ROWS, ROW))

    def put(name, rows):
        b[OFFSET[name] : OFFSET[name] + len(rows), :LANES] = rows

    put("lam", lam0[None])
    put("khg", khg)
    put("kvg", kvg)
    put("cg", cg)
    put("y", y.reshape(36, LANES))
    put("w", w.reshape(54, LANES))
    pairs = [(a, c) for a in range(6) for c in range(a, 6)]
    assert [_pk(a, c) for a, c in pairs] == list(range(21))
    put("gm", np.array([np.einsum("rl,rl->l", y[:, a], y[:, c]) for a, c in pairs]))
    q = np.empty((6, 21, LANES))
    for i in range(3):
        for k, (a, c) in enumerate(pairs):
            q[2 * i, k] = w[3 * i, a] * w[3 * i, c] + w[3 * i + 1, a] * w[3 * i + 1, c]
            q[2 * i + 1, k] = w[3 * i + 2, a] * w[3 * i + 2, c]
    put("q", q.reshape(126, LANES))
    getattr(fused, f"step_{j}")(b.reshape(-1), legs)

    def got(name, n=1):
        return b[OFFSET[name] : OFFSET[name] + n, :LANES]

    kh, kv, dkh, dkv = _legs(legs, khg, cg, kvg, lam0)
    rest = [k for k in range(6) if k != j]
    for ln in range(LANES):
        yl = y[:, :, ln]
        kmat = sum(
            kh[i, ln] * (np.outer(u[3 * i], u[3 * i]) + np.outer(u[3 * i + 1], u[3 * i + 1]))
            + kv[i, ln] * np.outer(u[3 * i + 2], u[3 * i + 2])
            for i in range(3)
        )
        t = yl.T @ (kmat - lam0[ln] * np.eye(6)) @ yl
        x = np.ones(6)
        x[rest] = np.linalg.solve(t[np.ix_(rest, rest)], -t[rest, j])
        zz = yl @ x
        att = u @ zz
        e = zz @ zz
        for i in range(3):
            e -= dkh[i, ln] * (att[3 * i] ** 2 + att[3 * i + 1] ** 2)
            e -= dkv[i, ln] * att[3 * i + 2] ** 2
        new = lam0[ln] + (t @ x)[j] / e
        np.testing.assert_allclose(got("lam")[0, ln], new, rtol=1e-9)
        np.testing.assert_allclose(got("z", 6)[:, ln], zz, rtol=1e-7, atol=1e-9 * abs(zz).max())
        np.testing.assert_allclose(got("d", 9)[:, ln], att, rtol=1e-7, atol=1e-9 * abs(att).max())
        np.testing.assert_allclose(got("ke")[0, ln], e, rtol=1e-9)
        np.testing.assert_allclose(got("step")[0, ln], (new - lam0[ln]) / new, rtol=1e-6)
        np.testing.assert_allclose(got("dk", 6)[0::2, ln], dkh[:, ln], rtol=1e-12)
        np.testing.assert_allclose(got("dk", 6)[1::2, ln], dkv[:, ln], rtol=1e-12)


def test_the_start_is_the_cholesky_transformed_guyan_pencil(geometry):
    """``start_pre``: K(0) and B = I - K'(0) from the condensed legs at lambda = 0, R the
    lower Cholesky factor of B (NumPy's) and C = R^-1 K R^-T (upper triangle)."""
    rng = np.random.default_rng(11)
    khg, cg, kvg = _ground(rng)
    ph, pv = projectors(geometry.u)
    rl, rinv, c = np.zeros(36 * ROW), np.zeros(6 * ROW), np.zeros(36 * ROW)
    flat = [_padded(a).reshape(-1) for a in (khg, kvg, cg)]
    start_pre(*flat, ph, pv, geometry.legs, rl, rinv, c)
    rl, rinv, c = rl.reshape(6, 6, ROW), rinv.reshape(6, ROW), c.reshape(6, 6, ROW)
    kh, kv, dkh, dkv = _legs(geometry.legs, khg, cg, kvg, np.zeros(LANES))
    for ln in range(LANES):
        k = sum(kh[i, ln] * ph[i] + kv[i, ln] * pv[i] for i in range(3))
        b = np.eye(6) - sum(dkh[i, ln] * ph[i] + dkv[i, ln] * pv[i] for i in range(3))
        r = np.linalg.cholesky(b)
        cc = np.linalg.solve(r, np.linalg.solve(r, k).T)
        low = np.tril_indices(6)
        np.testing.assert_allclose(rl[:, :, ln][low], r[low], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(rinv[:, ln], 1 / np.diag(r), rtol=1e-12)
        up = np.triu_indices(6)
        scale = np.abs(cc).max()
        np.testing.assert_allclose(c[:, :, ln][up], cc[up], rtol=1e-9, atol=1e-12 * scale)


def test_the_start_sort_is_a_stable_descending_sort_of_the_horizontal_shares():
    """``start_sort``: each lane's columns of y (and its lam0) in the order of NumPy's stable
    argsort of the shares ``y_x^2 + y_y^2``, the largest first, ties (lanes 0-31, two or
    three equal shares) kept in their order."""
    rng = np.random.default_rng(12)
    y = rng.normal(size=(6, 6, LANES))
    lam0 = rng.uniform(1e3, 1e9, (6, LANES))
    for ln in range(32):  # equal shares: the same first two rows in two or three columns
        cols = rng.choice(6, 2 + ln % 2, replace=False)
        y[:2, cols, ln] = y[:2, cols[:1], ln]
    share = y[0] ** 2 + y[1] ** 2
    order = np.argsort(-share, axis=0, kind="stable")
    yy, ll = _padded(y), _padded(lam0)
    start_sort(yy.reshape(-1), ll.reshape(-1))
    for ln in range(LANES):
        np.testing.assert_array_equal(yy[:, :, ln], y[:, order[:, ln], ln])
        np.testing.assert_array_equal(ll[:, ln], lam0[order[:, ln], ln])
    assert np.all(yy[:, :, LANES:] == 0) and np.all(ll[:, LANES:] == 0)  # padding untouched


def test_the_residual_is_the_condensed_problem_s(geometry):
    """``residual``: ``|T(lambda) z| / (lambda |z|)`` with T(lambda) = sum_i (kh_i u_xy u_xy^T
    + kv_i u_z u_z^T) - lambda from the condensed legs solved by NumPy, for random
    ``lambda`` and ``z``; and, for an eigenvector ``z`` of K(lambda) with eigenvalue ``mu``
    (``numpy.linalg.eigh``), ``|mu - lambda| / lambda``."""
    rng = np.random.default_rng(13)
    khg, cg, kvg = _ground(rng)
    lam = 10 ** rng.uniform(3, 6, LANES)
    z = rng.normal(size=(6, LANES))
    kh, kv, _, _ = _legs(geometry.legs, khg, cg, kvg, lam)
    u = geometry.u

    def t_of(ln):
        k = np.zeros((6, 6))
        for jc in range(9):
            k += (kv if jc % 3 == 2 else kh)[jc // 3, ln] * np.outer(u[jc], u[jc])
        return k - lam[ln] * np.eye(6)

    flat = [_padded(a).reshape(-1) for a in (khg, kvg, cg)]
    res = np.empty(LANES)
    residual(lam, _padded(z).reshape(-1), *flat, geometry.legs, u, res)
    want = [
        np.linalg.norm(t_of(ln) @ z[:, ln]) / (lam[ln] * np.linalg.norm(z[:, ln]))
        for ln in range(LANES)
    ]
    np.testing.assert_allclose(res, want, rtol=1e-10)
    # at a fixed point of T's own eigenproblem the residual is round-off: K(lam) z = mu z with
    # lam = mu is found by fixing lam, taking mu and z, and checking the residual is |mu - lam|
    for ln in range(4):
        mu, vec = np.linalg.eigh(t_of(ln) + lam[ln] * np.eye(6))
        z[:, ln] = vec[:, 0]
        want = abs(mu[0] - lam[ln]) / lam[ln]
        residual(lam, _padded(z).reshape(-1), *flat, geometry.legs, u, res)
        np.testing.assert_allclose(res[ln], want, rtol=1e-9, atol=1e-14)


def test_the_buffer_regions_do_not_overlap():
    """Every region of the Newton steps' buffer has its own rows (the sizes the steps and
    ``refine`` use, as the generator lays them out), and the rows are padded past the lanes
    (a row stride that is not a power of two)."""
    rows = {"lam": 1, "khg": 3, "kvg": 3, "cg": 3, "gm": 21, "q": 126, "y": 36, "w": 54,
            "z": 6, "d": 9, "dk": 6, "ke": 1, "step": 1}  # fmt: skip
    taken = np.zeros(ROWS, dtype=int)
    for name, n in rows.items():
        taken[OFFSET[name] : OFFSET[name] + n] += 1
    assert np.all(taken == 1)
    assert dict(_generator().REGIONS) == rows
    assert ROW > LANES and ROW & (ROW - 1) != 0
    # the packed upper triangle: the generator's index and this test's agree, one slot each
    gen = _generator()
    slots = [_pk(a, b) for a in range(6) for b in range(a, 6)]
    assert slots == [gen._pk(a, b) for a in range(6) for b in range(a, 6)]
    assert sorted(slots) == list(range(21))
    assert _pk(5, 5) == 20
