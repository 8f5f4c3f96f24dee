"""Batched forward model: the same pair as the 21-DOF solver's rule, certified, and errors."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.ground.forward import (
    forward_geometry,
    horizontal_frequencies,
    horizontal_modes,
)
from seislvl.ground.kernel import certified_pairs
from seislvl.model import (
    LEG_LENGTH_MAX_M,
    LEG_LENGTH_MIN_M,
    PRESETS,
    TABLE2_INERTIA_KG_M2,
    TABLE2_TOTAL_MASS_KG,
    LVLConfig,
    eigenmodes,
)
from seislvl.model.matrices import link_rows, link_stiffness, mass_matrix

EPS = np.finfo(float).eps


def _reference(c, kh, cg, kv):
    """The 21-DOF solver's pair (frequencies, directions, margins, flags) and its own
    round-off on them.

    Its eigenvalues (singular values of the factored stiffness) are off by about
    ``eps sqrt(lambda_max / lambda)`` relative (leg tilt modes reach ~30 kHz where C_g is
    stiff), and its shapes by that over the relative gap to the nearest other eigenvalue, so
    a direction [rad] of a nearly degenerate pair."""
    m = eigenmodes(dataclasses.replace(c, kh_g=tuple(kh), c_g=tuple(cg), kv_g=tuple(kv)))
    pair = m.horizontal_resonances()
    idx = list(pair.indices)
    lam = (2 * np.pi * m.frequencies_hz) ** 2
    scale = EPS * np.sqrt(lam.max() / lam[idx].min())
    gaps = [np.min(np.abs(np.delete(lam, j) - lam[j])) / lam[j] for j in idx]
    ang = 64 * scale / min(gaps)
    flags = int(pair.ambiguous) | 2 * int(pair.degenerate)
    return m.frequencies_hz[idx], m.direction_deg[idx], pair.margin, flags, 64 * scale, ang


def _svd_eigenvalues(c):
    """Eigenvalues to ~1e-14 relative: ``K = B^T W B`` (springs between points), so they are
    the squared singular values of ``sqrt(W) B L^-T`` (``M = L L^T``)."""
    w = link_stiffness(c)
    keep = w > 0
    a = np.sqrt(w[keep])[:, None] * link_rows(c)[keep]
    lower = np.linalg.cholesky(mass_matrix(c))
    g = np.linalg.solve(lower, a.T).T
    return np.sort(np.linalg.svd(g, compute_uv=False) ** 2)


def _compare(c, kh, cg, kv, res, i, svd=False):
    """Assert that draw ``i`` of ``res`` is the 21-DOF solver's pair: frequencies,
    directions, margins and flags."""
    f, d, margin, flags, rel, ang = _reference(c, kh, cg, kv)
    if svd:  # the exact eigenvalues, nearest to the reference's pair
        lam = _svd_eigenvalues(
            dataclasses.replace(c, kh_g=tuple(kh), c_g=tuple(cg), kv_g=tuple(kv))
        )
        exact = np.sqrt(lam[[np.argmin(np.abs(lam - (2 * np.pi * x) ** 2)) for x in f]])
        np.testing.assert_allclose(
            res.horizontal_frequencies_hz[i], exact / (2 * np.pi), rtol=1e-11
        )
    np.testing.assert_allclose(res.horizontal_frequencies_hz[i], f, rtol=max(1e-11, rel))
    assert np.array_equal(np.isnan(res.direction_deg[i]), np.isnan(d))
    delta = np.abs(res.direction_deg[i] - d)[~np.isnan(d)]
    assert np.all(np.minimum(delta, 180 - delta) <= max(1e-6, np.degrees(ang)))
    assert np.array_equal(np.isnan(res.margin[i]), np.isnan(margin))
    np.testing.assert_allclose(
        np.nan_to_num(res.margin[i]), np.nan_to_num(margin), rtol=1e-6, atol=1e-9
    )
    assert int(res.ambiguous[i]) | 2 * int(res.degenerate[i]) == flags


def _draws(rng, n):
    kh = 10 ** rng.uniform(4, 7, (n, 3))
    cg = 10 ** rng.uniform(2, 6, (n, 3))
    kv = 10 ** rng.uniform(5, 8, (n, 3))
    return kh, cg, kv


@pytest.mark.parametrize("name", ["fig13", "fig14", "table1-2", "table1-5", "mars-nominal"])
def test_matches_the_single_configuration_solver(name):
    """Random per-foot ground parameters over the prior ranges: the batched solver names the
    same pair as eigenmodes(...).horizontal_pair(), at the exact eigenvalues (1e-11) and within
    the 21-DOF solver's own round-off of its frequencies and directions."""
    c = PRESETS[name].config
    kh, cg, kv = _draws(np.random.default_rng(11), 150)
    res = horizontal_modes(forward_geometry(c), kh_g=kh, c_g=cg, kv_g=kv)
    for i in range(kh.shape[0]):
        _compare(c, kh[i], cg[i], kv[i], res, i, svd=res.n_fallback == 0)


def test_shared_parameters_and_scalar_kv(fig13):
    """Shared-foot draws on a symmetric tripod: the two translations are split by as little as
    3e-11 (relative), and the pair, its directions (36.93 / 126.93 degrees, the Table 2
    inertia axes), margins and flags still follow the 21-DOF solver's, within its round-off."""
    rng = np.random.default_rng(5)
    kh, cg = 10 ** rng.uniform(4, 7, 200), 10 ** rng.uniform(2, 6, 200)
    res = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=1e7)
    for i in range(200):
        _compare(fig13, [kh[i]] * 3, [cg[i]] * 3, [1e7] * 3, res, i)
    f = horizontal_frequencies(fig13, kh_g=kh, c_g=cg, kv_g=1e7)
    np.testing.assert_array_equal(f, res.horizontal_frequencies_hz)
    assert not res.degenerate.any()
    np.testing.assert_allclose(
        np.sort(res.direction_deg, axis=1), [[36.93, 126.93]] * 200, atol=0.01
    )


def test_preset_values(fig13):
    f = horizontal_frequencies(fig13, kh_g=[3.15e5], c_g=[3.7e4], kv_g=[fig13.kv_g[0]])
    assert f[0] == pytest.approx(eigenmodes(fig13).horizontal_frequencies_hz, rel=1e-10)


def test_errors(fig13):
    with pytest.raises(ConfigError, match="kh_g"):
        horizontal_frequencies(fig13, kh_g=[-1.0], c_g=[1e3], kv_g=[1e7])
    with pytest.raises(ConfigError, match="c_g"):
        horizontal_frequencies(fig13, kh_g=[1e5, 1e5], c_g=[1e3], kv_g=[1e7])
    with pytest.raises(ConfigError, match="kv_g"):
        horizontal_frequencies(fig13, kh_g=[1e5], c_g=[1e3], kv_g=[np.inf])
    with pytest.raises(ConfigError, match="kr_p"):
        forward_geometry(LVLConfig(kr_p=1e3))
    with pytest.raises(ConfigError, match="kv_p"):
        forward_geometry(LVLConfig(kv_p=np.inf))


def test_empty_batch(fig13):
    res = horizontal_modes(
        fig13, kh_g=np.zeros((0, 3)) + 1, c_g=np.ones((0, 3)), kv_g=np.ones((0, 3))
    )
    assert res.horizontal_frequencies_hz.shape == (0, 2) and res.n_fallback == 0


def test_directions_match_the_single_configuration_solver():
    """Mode azimuths (for the per-foot inversion) equal Modes.direction_deg, modulo 180."""
    c = PRESETS["fig14"].config
    rng = np.random.default_rng(2)
    kh, cg = 10 ** rng.uniform(4.5, 6.5, (40, 3)), 10 ** rng.uniform(3, 5, (40, 3))
    res = horizontal_modes(c, kh_g=kh, c_g=cg, kv_g=5.5e5)
    for i in range(40):
        m = eigenmodes(dataclasses.replace(c, kh_g=tuple(kh[i]), c_g=tuple(cg[i])))
        j = list(m.horizontal_pair())
        d = np.abs(res.direction_deg[i] - m.direction_deg[j])
        assert np.all(np.minimum(d, 180 - d) < 1e-5)


def test_cluster_of_three_nearly_equal_modes():
    """Three modes within 0.5 % (31.50, 31.66, 31.66 Hz): the refinement keeps each mode's
    identity and the answer is the 21-DOF solver's."""
    c = PRESETS["table1-5"].config
    kh, cg, kv = 138755.26617518, 36193.62674437, 121834.1090358
    res = horizontal_modes(c, kh_g=[kh], c_g=[cg], kv_g=[kv])
    _compare(c, [kh] * 3, [cg] * 3, [kv] * 3, res, 0)


#: A fig14 draw with shared feet whose Newton refinement does not converge within its steps
#: (4 of 1e6 such draws): per-foot kh_g, C_g, kv_g.
_UNCERTIFIED = ([5642281.970861313] * 3, [78457.78916945189] * 3, [789068.2770849898] * 3)


def _kernel_alone(config, **options):
    """certified_pairs on the one draw of _UNCERTIFIED."""
    geo = forward_geometry(config)
    arrays = (np.array([x]) for x in _UNCERTIFIED)
    return certified_pairs(
        geo.u, geo.legs, *arrays, platform_mass_kg=geo.platform_mass_kg, **options
    )


def test_uncertified_draw_falls_back_to_the_full_solver():
    """A draw whose Newton refinement does not converge within its steps (fig14 geometry,
    shared feet; 4 of 1e6 such draws) is not certified: the 21-DOF solver answers it."""
    c = PRESETS["fig14"].config
    kh, cg, kv = _UNCERTIFIED
    _, code = _kernel_alone(c)
    assert code[0] == 1
    res = horizontal_modes(c, kh_g=[kh], c_g=[cg], kv_g=[kv])
    assert res.n_fallback == 1
    _compare(c, kh, cg, kv, res, 0)


def test_frequencies_only_on_an_uncertified_draw():
    """``frequencies_only`` on the draw above that the kernel cannot certify (code 1): NaN
    frequencies and no other field written, and ``horizontal_frequencies`` takes its pair
    from the 21-DOF solver, as ``horizontal_modes`` does."""
    c = PRESETS["fig14"].config
    kh, cg, kv = _UNCERTIFIED
    cols, code = _kernel_alone(c, margins=False, frequencies_only=True)
    assert code[0] == 1 and np.all(np.isnan(cols.frequency_hz))
    assert [f.shape[0] for f in cols[1:]] == [0] * 6
    freqs = horizontal_frequencies(c, kh_g=[kh], c_g=[cg], kv_g=[kv])
    modes = horizontal_modes(c, kh_g=[kh], c_g=[cg], kv_g=[kv])
    assert np.all(np.isfinite(freqs))
    np.testing.assert_array_equal(freqs, modes.horizontal_frequencies_hz)


def test_centre_of_gravity_above_the_legs():
    """With the centre of gravity 0-3 cm above the attachment plane translation and rocking
    veer (Sect. 5.1): the rule's pair is still matched."""
    rng = np.random.default_rng(7)
    for _ in range(8):
        c = LVLConfig(
            cg_height_m=rng.uniform(0, 0.03),
            leg_lengths_m=tuple(rng.uniform(LEG_LENGTH_MIN_M, LEG_LENGTH_MAX_M, 3)),
        )
        kh, cg, kv = _draws(rng, 40)
        res = horizontal_modes(c, kh_g=kh, c_g=cg, kv_g=kv)
        for i in range(40):
            _compare(c, kh[i], cg[i], kv[i], res, i)


@pytest.mark.slow
def test_30k_random_geometries_and_per_foot_draws():
    """300 random geometries (leg lengths within the stroke, total mass 5-12 kg with the
    Table 2 inertia scaled alike) x 100 per-foot draws over the full prior ranges
    (log-uniform kh_g 1e4-1e7 N/m, C_g 1e2-1e6 N m/rad, kv_g 1e5-1e8 N/m): every pair, margin
    and flag is the 21-DOF solver's, and fallbacks are rare."""
    rng = np.random.default_rng(2018)
    n_fallback = 0
    for _ in range(300):
        mass = rng.uniform(5, 12)
        c = LVLConfig(
            total_mass_kg=mass,
            total_inertia_kg_m2=tuple(
                tuple(x * mass / TABLE2_TOTAL_MASS_KG for x in row) for row in TABLE2_INERTIA_KG_M2
            ),
            leg_lengths_m=tuple(rng.uniform(LEG_LENGTH_MIN_M, LEG_LENGTH_MAX_M, 3)),
        )
        kh, cg, kv = _draws(rng, 100)
        res = horizontal_modes(forward_geometry(c), kh_g=kh, c_g=cg, kv_g=kv)
        n_fallback += res.n_fallback
        for i in range(100):
            _compare(c, kh[i], cg[i], kv[i], res, i)
    print(f"fallbacks: {n_fallback} of 30000")
    assert n_fallback <= 1  # below 10 per 1e6 over 1e6 draws: benchmarks/bench_forward.py


def test_horizontal_modes_result_protocol(fig13):
    import json

    import matplotlib.pyplot as plt

    from seislvl.model import Result

    rng = np.random.default_rng(3)
    kh, cg, kv = _draws(rng, 20)
    res = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv)
    assert isinstance(res, Result) and len(res) == 20
    d = res.to_dict()
    assert json.loads(json.dumps(d)) == d
    assert d["n_draws"] == 20 and np.array_equal(
        d["horizontal_frequencies_hz"], res.horizontal_frequencies_hz
    )
    assert d["n_ambiguous"] == int(res.ambiguous.sum()) and len(d["margin"]) == 20
    json.dumps(d, allow_nan=False)
    text = str(res)
    assert text.startswith(f"horizontal modes of 20 ground parameter sets ({res.n_fallback} ")
    assert f"{int(res.ambiguous.sum())} ambiguous" in text
    assert f"lower: {res.horizontal_frequencies_hz[:, 0].min():.3f}-" in text
    ax = res.plot().ax
    assert ax.get_xlabel() == "lower horizontal frequency [Hz]"
    plt.close(ax.figure)
    empty = horizontal_modes(fig13, kh_g=np.ones((0, 3)), c_g=np.ones((0, 3)), kv_g=np.ones((0, 3)))
    assert str(empty).count("\n") == 0


def _exact_directions(c, freq_hz):
    """Azimuths [deg] of the modes nearest ``freq_hz``, from the 21-DOF eigenproblem solved in
    50-digit arithmetic (mpmath) on the same matrices: the reference for near-degenerate
    pairs, whose directions double precision resolves only to ~eps/gap."""
    import mpmath as mp

    with mp.workdps(50):
        w = link_stiffness(c)
        keep = (w > 0) & np.isfinite(w)
        rows, weights = link_rows(c)[keep], w[keep]
        k = mp.matrix(21, 21)
        for r in range(rows.shape[0]):
            nz = np.flatnonzero(rows[r])
            for i in nz:
                for j in nz:
                    k[int(i), int(j)] += mp.mpf(weights[r]) * rows[r, i] * rows[r, j]
        lower = mp.cholesky(mp.matrix(mass_matrix(c).tolist()))
        inv = mp.inverse(lower)
        a = inv * k * inv.T
        e, q = mp.eigsy((a + a.T) / 2)
        phi = inv.T * q
        lam = np.array([float(x) for x in e])
        out = []
        for f in freq_hz:
            j = int(np.argmin(np.abs(lam - (2 * np.pi * f) ** 2)))
            ux, uy = float(phi[0, j]), float(phi[1, j])
            out.append(math.degrees(math.atan2(math.copysign(1, ux) * uy, abs(ux))) % 180)
    return np.array(out)


def test_directions_of_near_degenerate_pairs_are_the_exact_ones(fig13):
    """Shared-foot draws on the symmetric tripod split the pair by 1e-9 to 1e-6 (relative, in
    omega^2): the batched solver's directions (condensed problem) are within 1e-5 degrees of
    the 50-digit reference, and the 21-DOF solver's that the uncertified draws fall back to
    (singular values of the factored stiffness) within 1e-3 degrees, 1e-4 where the pair is
    split by more than 1e-8.  A symmetric eigensolver on the assembled matrices
    (``solve_modes``) is off by eps lambda_max / gap: more than a degree on the pair split by
    4e-9 here (the previous 1e-7 alignment threshold also turned such pairs onto 0 / 90
    degrees)."""
    from seislvl.model import constraint_matrix, dof_names, ground_stiffness, stiffness_matrix
    from seislvl.model.modes import solve_modes

    rng = np.random.default_rng(5)
    n = 4000
    kh, cg, kv = 10 ** rng.uniform(4, 7, n), 10 ** rng.uniform(2, 6, n), 10 ** rng.uniform(5, 8, n)
    res = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv)
    split = 1 - (res.horizontal_frequencies_hz[:, 0] / res.horizontal_frequencies_hz[:, 1]) ** 2
    picks = [np.flatnonzero((split >= lo) & (split < 10 * lo))[0] for lo in (1e-9, 1e-8, 1e-7)]
    for i in picks:
        c = dataclasses.replace(fig13, kh_g=(kh[i],) * 3, c_g=(cg[i],) * 3, kv_g=(kv[i],) * 3)
        exact = _exact_directions(c, res.horizontal_frequencies_hz[i])
        m = eigenmodes(c)
        fallback = m.direction_deg[list(m.horizontal_pair())]
        for got, tol in (
            (res.direction_deg[i], 1e-5),
            (fallback, 1e-3 if split[i] < 1e-8 else 1e-4),
        ):
            d = np.abs(got - exact)
            assert np.all(np.minimum(d, 180 - d) < tol), (split[i], got, exact)
        if split[i] < 1e-8:
            mats = (mass_matrix(c), stiffness_matrix(c), constraint_matrix(c))
            e = solve_modes(*mats, names=dof_names(), ground=ground_stiffness(c))
            d = np.abs(e.direction_deg[list(e.horizontal_pair())] - exact)
            assert split[i] == pytest.approx(4.4e-9, rel=0.01)
            assert np.all(np.minimum(d, 180 - d) > 1.0)


def test_directions_of_close_per_foot_pairs_are_the_exact_ones(fig13):
    """Per-foot draws split a pair by 1e-6 to 1e-4 now and then (no symmetry holds it): each
    Newton vector is solved at the eigenvalue before its last update, which mixed such a
    pair's members by the last step over the split (against the 50-digit reference: up to
    3.7e-7 degrees on the three closest pairs of these 3e5 draws, 1.3e-4 degrees at a split
    of 4e-6 in 1e6 draws), unseen by the eigen-residual.  Taken from the null vectors of the
    pair's plane (seislvl.ground.pair_plane) they are within 1e-8 degrees (about 4e-10)."""
    from seislvl.ground.pair_plane import CLOSE_PAIR

    rng = np.random.default_rng(1)
    kh, cg, kv = _draws(rng, 300_000)
    res = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, margins=False)
    f = res.horizontal_frequencies_hz
    split = 1 - (f[:, 0] / f[:, 1]) ** 2
    closest = np.argsort(np.nan_to_num(split, nan=1.0))[:3]
    assert np.all((split[closest] > CLOSE_PAIR[0]) & (split[closest] < 1e-4)), split[closest]
    for i in closest:
        c = dataclasses.replace(fig13, kh_g=tuple(kh[i]), c_g=tuple(cg[i]), kv_g=tuple(kv[i]))
        exact = _exact_directions(c, f[i])
        d = np.abs(res.direction_deg[i] - exact)
        assert np.all(np.minimum(d, 180 - d) < 1e-8), (split[i], res.direction_deg[i], exact)


@pytest.mark.parametrize("name", ["fig13", "fig14"])
def test_directions_of_close_pairs_of_feet_alike_are_the_exact_ones(name):
    """Feet alike keep the Newton vectors (seislvl.ground.pair_plane): on the symmetric tripod
    (fig13) the start basis resolves a pair split by 1e-7 to 1e-4, and under the tilted
    geometry (fig14) the closest pairs of 2e5 draws (split about 5e-5) are resolved as well:
    the closest pair in the range and those nearest a split of 1e-5 and 1e-4 are within 1e-6
    degrees of the 50-digit reference."""
    from seislvl.ground.pair_plane import CLOSE_PAIR

    c0 = PRESETS[name].config
    rng = np.random.default_rng(3)
    n = 200_000
    kh, cg, kv = 10 ** rng.uniform(4, 7, n), 10 ** rng.uniform(2, 6, n), 10 ** rng.uniform(5, 8, n)
    res = horizontal_modes(c0, kh_g=kh, c_g=cg, kv_g=kv, margins=False)
    f = res.horizontal_frequencies_hz
    split = 1 - (f[:, 0] / f[:, 1]) ** 2
    inside = np.flatnonzero((split > CLOSE_PAIR[0]) & (split < CLOSE_PAIR[1]))
    near = [inside[np.argmin(np.abs(np.log(split[inside] / x)))] for x in (1e-5, 1e-4)]
    for i in {inside[np.argmin(split[inside])], *near}:
        c = dataclasses.replace(c0, kh_g=(kh[i],) * 3, c_g=(cg[i],) * 3, kv_g=(kv[i],) * 3)
        exact = _exact_directions(c, f[i])
        d = np.abs(res.direction_deg[i] - exact)
        assert np.all(np.minimum(d, 180 - d) < 1e-6), (split[i], res.direction_deg[i], exact)


def test_feet_nearly_alike_on_the_symmetric_tripod_keep_their_directions(fig13):
    """Per-foot draws whose feet differ by one ulp keep the symmetric tripod's pair split by
    1e-10 to 1e-7, which a float32 start does not resolve and the close-pair step does not
    reach: such draws go to the float64 second pass (code 11 after the first), so their
    directions are the 21-DOF solver's within its own accuracy at that split (0.05 degrees;
    from the float32 start half of them were certified up to 0.9 degrees off)."""
    rng = np.random.default_rng(11)
    n = 4000
    kh, cg, kv = (np.repeat(10 ** rng.uniform(lo, hi, (n, 1)), 3, axis=1) for lo, hi in (
        (4, 7), (2, 6), (5, 8)))  # fmt: skip
    kh[:, 2] = np.nextafter(kh[:, 2], np.inf)
    res = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv, margins=False)
    f = res.horizontal_frequencies_hz
    split = 1 - (f[:, 0] / f[:, 1]) ** 2
    close = np.flatnonzero(split < 1e-7)
    assert close.size > 100
    for i in close[:30]:
        c = dataclasses.replace(fig13, kh_g=tuple(kh[i]), c_g=tuple(cg[i]), kv_g=tuple(kv[i]))
        m = eigenmodes(c)
        d = np.abs(res.direction_deg[i] - m.direction_deg[list(m.horizontal_pair())])
        assert np.all(np.minimum(d, 180 - d) < 0.05), (split[i], res.direction_deg[i])


def test_ground_parameters_are_keyword_only_and_positional_use_warns(fig13):
    """One order for the ground triple: by name.  The positional form of the last release
    still gives the same answer, with a warning."""
    from seislvl.errors import SeislvlDeprecationWarning

    new = horizontal_frequencies(fig13, kh_g=[3.15e5], c_g=[3.7e4], kv_g=[1e7])
    with pytest.warns(SeislvlDeprecationWarning, match="kh_g=, c_g=, kv_g= by keyword"):
        old = horizontal_frequencies(fig13, [3.15e5], [3.7e4], [1e7])
    assert np.array_equal(new, old)
    with pytest.warns(SeislvlDeprecationWarning, match="kh_g=, c_g= by keyword"):
        mixed = horizontal_modes(fig13, [3.15e5], [3.7e4], kv_g=[1e7])
    assert np.array_equal(mixed.horizontal_frequencies_hz, new)


def test_the_old_name_of_the_pair_warns(fig13):
    from seislvl.errors import SeislvlDeprecationWarning

    res = horizontal_modes(fig13, kh_g=[3.15e5], c_g=[3.7e4], kv_g=[1e7])
    with pytest.warns(SeislvlDeprecationWarning, match="horizontal_frequencies_hz"):
        assert res.freq_hz is res.horizontal_frequencies_hz


def test_frequencies_alone_are_the_certified_pair(fig13):
    """horizontal_frequencies certifies the pair without the margins (they do not change
    it): the same frequencies as horizontal_modes to round-off, and each an exact eigenvalue
    (singular values of the factored stiffness) to 1e-11."""
    c = PRESETS["fig14"].config
    kh, cg, kv = _draws(np.random.default_rng(23), 3000)
    geo = forward_geometry(c)
    f = horizontal_frequencies(geo, kh_g=kh, c_g=cg, kv_g=kv)
    res = horizontal_modes(geo, kh_g=kh, c_g=cg, kv_g=kv)
    np.testing.assert_allclose(f, res.horizontal_frequencies_hz, rtol=1e-12)
    for i in range(0, 3000, 15):
        lam = _svd_eigenvalues(
            dataclasses.replace(c, kh_g=tuple(kh[i]), c_g=tuple(cg[i]), kv_g=tuple(kv[i]))
        )
        got = (2 * np.pi * f[i]) ** 2
        assert np.all(np.min(np.abs(lam[None, :] - got[:, None]), axis=1) <= 1e-11 * got)


def test_each_draw_is_solved_as_alone_in_a_mixed_batch(fig13):
    """Draws whose feet are alike start from a float64 Jacobi, the others from a float32 one
    (seislvl.ground.kernel.certified_pairs): in a batch that mixes them, interleaved, every
    draw's result is bit for bit the one it gets in a batch of its own kind."""
    geo = forward_geometry(fig13)
    rng = np.random.default_rng(8)
    kh, cg, kv = _draws(rng, 1500)
    shared = [np.repeat(a[:, :1], 3, axis=1) for a in _draws(rng, 1500)]
    mixed = [np.empty((3000, 3)) for _ in range(3)]
    for m, a, b in zip(mixed, (kh, cg, kv), shared, strict=True):
        m[0::2] = a
        m[1::2] = b

    def solve(h, c, v):
        args = [np.ascontiguousarray(x) for x in (h, c, v)]
        out, code = certified_pairs(geo.u, geo.legs, *args, platform_mass_kg=geo.platform_mass_kg)
        return out.stacked(), code

    out, code = solve(*mixed)
    for sl, arrays in ((slice(0, None, 2), (kh, cg, kv)), (slice(1, None, 2), shared)):
        alone, alone_code = solve(*arrays)
        assert np.array_equal(code[sl], alone_code)
        assert np.array_equal(out[sl], alone, equal_nan=True)


def test_shared_feet_near_the_degenerate_gap_are_certified(fig13):
    """1e5 shared-foot draws on the symmetric tripod: the pair is split by as little as 1e-10
    (relative, in omega^2); hardly any draw falls back (none per 1e6 on this seed's
    benchmark), and the most nearly degenerate pairs are the exact eigenvalues and the 21-DOF
    solver's pair."""
    rng = np.random.default_rng(0)
    n = 100_000
    kh, cg, kv = 10 ** rng.uniform(4, 7, n), 10 ** rng.uniform(2, 6, n), 10 ** rng.uniform(5, 8, n)
    res = horizontal_modes(fig13, kh_g=kh, c_g=cg, kv_g=kv)
    assert res.n_fallback <= 1
    f = horizontal_frequencies(fig13, kh_g=kh, c_g=cg, kv_g=kv)
    np.testing.assert_allclose(f, res.horizontal_frequencies_hz, rtol=1e-12)
    split = 1 - (f[:, 0] / f[:, 1]) ** 2
    closest = np.argsort(split)[:12]
    assert split[closest[0]] < 1e-9
    for i in closest:
        _compare(fig13, [kh[i]] * 3, [cg[i]] * 3, [kv[i]] * 3, res, i, svd=True)


def test_the_exactness_check_runs_and_agrees():
    """benchmarks/check_exact.py (the README's exactness figures on 1e6 draws) on a few
    thousand draws: every frequency within 1e-11 of the exact eigenvalues, exit code 0, and
    the four geometry and draw kinds reported."""
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "benchmarks" / "check_exact.py"
    out = subprocess.run(
        [sys.executable, str(script), "--draws", "3000", "--seed", "4"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    rows = [line.split() for line in out.stdout.splitlines()[1:]]
    assert [r[:2] for r in rows] == [
        ["fig13", "per-foot"],
        ["fig13", "shared"],
        ["fig14", "per-foot"],
        ["fig14", "shared"],
    ]
    for r in rows:
        assert float(r[2]) < 1e-11 and r[3] == "0"
    bad = subprocess.run(
        [sys.executable, str(script), "--draws", "0"], capture_output=True, text=True
    )
    assert bad.returncode == 2 and "--draws must be a whole number >= 1, got '0'" in bad.stderr
    assert "Traceback" not in bad.stderr
